# residual_track, second attempt (2026-12-15, session 7): residual PPO on AT-DEA trained on
# the disturbance mix itself. NOT shipped: a null result (see notes); the model shipped then
# was configs/training/residual_track_ppo.yaml's.
# python scripts/train_ppo.py --config configs/training/residual_track_disturbance.yaml --out runs/residual_track_disturbance
algo: ppo
env:
  env_id: SlungLoad-v1
  action_mode: residual
  base_controller: at-dea
  residual_scale_n: 1.0
  episode_length_s: 20.0
  observation: formation        # tensions and cable angles relative to the formation: a
                                # heavier payload or a steady wind shows as a deviation
  tracking: {weights: {waypoints: 0.5, lissajous: 0.2, hover: 0.3}, hover: {initial_offset_m: 0.05}}
  # shipped ranges (mass 0.25-0.5 kg, cables x0.94-1.06, wind <= 2 m/s, gusts <= 1.5 m/s,
  # one rotor at 75-100 %) except: initial offsets 0.05 m (0.3 m made the first second's
  # transient the bulk of AT-DEA's error, which a residual cannot change), noise <= 1x
  domain_randomization: {initial_offset_m: [0.05, 0.05, 0.05], noise_scale: [0.0, 1.0]}
  reward_weights: {tracking_per_m: 5.0, tracking_per_m_s: 0.5, swing_per_rad: 0.0, effort: 0.0, smoothness: 0.0, alive: 1.0}
  shield: true
ppo:
  learning_rate: 3.0e-5          # the first attempt (3e-4) drifted away from AT-DEA within 200k
  n_steps: 1024
  batch_size: 1024
  n_epochs: 10
  gamma: 0.98
  gae_lambda: 0.9
  target_kl: 0.005
  net_arch: [128, 128]
  log_std_init: -2.5
  zero_init_action: true
train:
  total_timesteps: 600000
  n_envs: 4
  vec_env: dummy
  seed: 0
  eval_freq: 0
  checkpoint_freq: 100000
notes: |
  STATUS: null result. On its own training distribution the residual is no better than
  AT-DEA alone at any checkpoint (python scripts/tracking_curve.py --config THIS --run
  runs/residual_track_disturbance --episodes 8; RMS true payload error over 8 episodes,
  env seeds 1000-1007, 20 s; results/residual_track/disturbance_mix_training_curve.json).
  Wall = checkpoint time since the start, sharing the 2 cores with another training:
    policy      steps    wall      RMSE      crashed (of 8)
    AT-DEA         0       0 s    0.1796 m    1
    residual     100k    143 s    0.1794 m    1
    residual     200k    310 s    0.1786 m    1   (-0.6 %, the best)
    residual     400k    669 s    0.1787 m    1
    residual     600k   1097 s    0.1811 m    1
  Every episode moved by less than 1 %: with the small steps the policy stays at AT-DEA,
  with the first attempt's larger ones it drifted away and got worse. Neither learnt a
  correction. The -15 % bar of issue 11 is not within reach of this method as set up here.
  Training: 602,112 shielded steps, 1,101 s, 0 hard-limit violations of the applied command,
  0 shield fallbacks, 4,202 corrections; 164 episodes, 27 crashed (excessive tilt 25, ground
  contact 2; AT-DEA itself crashes at the wide ends of the ranges, 1 of the 8 curve episodes).
  Since the curve shows no gain, no held-out evaluation was run and nothing was shipped.
