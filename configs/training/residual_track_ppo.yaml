# residual_track, first attempt (2026-12-15, session 4): residual PPO on AT-DEA on SlungLoad-v1
# (random tracking references + domain randomisation), shielded: u = u_AT-DEA +
# residual_scale_n * a. The bar of issue 11 is NOT met (see notes). Its model was
# agents/pretrained/residual_track.zip until session 12; the shipped one is now
# configs/training/residual_track.yaml's (DAgger of a privileged teacher).
# python scripts/train_ppo.py --config configs/training/residual_track_ppo.yaml --out runs/residual_track_ppo
algo: ppo
env:
  env_id: SlungLoad-v1
  action_mode: residual
  base_controller: at-dea
  residual_scale_n: 1.5
  episode_length_s: 20.0
  reward_weights: {tracking_per_m: 5.0, tracking_per_m_s: 0.5}
  shield: true
ppo:
  learning_rate: 3.0e-4
  n_steps: 1024
  batch_size: 1024
  n_epochs: 10
  gamma: 0.98
  gae_lambda: 0.9
  target_kl: 0.02
  net_arch: [128, 128]
  log_std_init: -2.5
  zero_init_action: true
train:
  total_timesteps: 196608       # 48 PPO updates: the shipped model (see notes); the run went to 1.2M
  n_envs: 4
  vec_env: dummy
  seed: 0
  eval_freq: 0                 # no held-out evaluation during training (curve: training distribution)
  checkpoint_freq: 100000
notes: |
  STATUS (session 4; "shipped" below means shipped until session 12): the bar of issue 11 is NOT met: on the training distribution every checkpoint of
  residual PPO is worse than AT-DEA alone, and held-out it is worse too (table in
  docs/agents.md, "residual_track"): over gust, gust-heavy, heavy, rotor-loss and
  cable-mismatch (seeds 0-2) mean RMSE 0.0436 m vs AT-DEA 0.0389 m (+12.0 %; bar -15 %),
  staircase 0.0054 vs 0.0028 m (+93 %), figure8 0.0172 vs 0.0091 m (+90 %; bar +10 %). The shipped agents/pretrained/residual_track.zip is the
  200k-step checkpoint of the 1.2M-step run below, the best of that run on the training
  distribution (chosen there, never on configs/scenarios); total_timesteps 196608 (48
  updates) reproduces its parameters (its observation statistics also saw the start of
  the 49th rollout).

  Curve (training distribution only: RMS of the true payload position error over all steps
  of 8 episodes, env seeds 1000-1007, 20 s, deterministic policy, shield on; AT-DEA = zero
  residual in the same env; `python scripts/tracking_curve.py --config
  configs/training/residual_track_ppo.yaml --run runs/residual_track --episodes 8`; csv/json in
  results/residual_track/training_curve.csv, agents/pretrained/residual_track_summary.json). Wall = checkpoint time
  since the start of training, on a machine with load 5-8 from other jobs:
    policy      steps     wall     RMSE     crashed (of 8)
    AT-DEA         0        0 s    0.1922 m    1
    residual     200k     568 s    0.1962 m    1   (shipped)
    residual     400k    1012 s    0.2014 m    1
    residual     600k    1290 s    0.2046 m    1
    residual     800k    1576 s    0.2067 m    1
    residual    1000k    1873 s    0.2024 m    1
    residual    1.2M     2239 s    0.2064 m    1
  Per episode the error grew by -0.1 .. +7 % at 200k and +4 .. +20 % at 1.2M (no episode
  improved by more than 0.1 %): the residual does not learn a correction; it drifts away from AT-DEA while the PPO return rises through 480k steps and
  then falls (ep_rew_mean 3 at 122k, 288 at 479k, -280 at 1.19M; its size is set by the
  episode lengths, i.e. the alive bonus, and the first episodes' crashes, not by the
  tracking error). The training distribution is hard for AT-DEA itself (0.10-0.29 m per
  episode: initial offsets up to 0.3 m per axis, random references, full noise range, one
  of the 8 episodes crashes with or without the residual).

  Safety: 1,200,128 shielded steps, 0 hard-limit violations of the applied command (the
  monitor of agents/common.py as fixed in this branch: thrust, tilt, model tension < 0 and
  > T_max at the measured state read as the shield reads it), 0 shield fallbacks, 6,981
  corrections (0.58 %). The 303k-step pilot (same config) ran with the old monitor and
  counted 6 "tension < 0" steps: the sensor-noise artefact explained in docs/agents.md.

  Tried: one 303k-step pilot (same config; ep_rew_mean rose -632 -> 182, not evaluated on
  the curve before the long run because of the deadline) and the 1.2M-step run. Not tried
  (no time): reward = tracking only (the swing term, 1 per rad summed over both cables,
  competes with position error), a smaller residual_scale_n (1.5 N here; residual_gust
  used 0.5 N with the same null result), observations that reveal the disturbance
  (tension error against the model, accelerometer, AT-DEA's integrators), a policy with
  memory, a lower learning rate / target_kl (the pilot's approx_kl was 0.013-0.024 per update
  against target_kl 0.02). What the curve suggests: at lr 3e-4 the policy moves away
  from AT-DEA faster than the advantage signal (a few % of a 0.2 m error, under random
  references and gusts) can steer it; the first 200k steps are already worse, so the next
  try should start with a much smaller step (lr 3e-5, target_kl 0.005) and a tracking-only
  reward, and check the curve at 50k steps before going long.
