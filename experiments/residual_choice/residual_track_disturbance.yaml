# Residual PPO on AT-DEA trained on the disturbance mix itself (small steps: learning rate
# 3e-5, 1 N per unit). README.md here: command and result.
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
