# configs/training/residual_track.yaml (PPO fine-tuning of dagger_residual_track, no teacher)
# with the tracking reward terms at 10 x their defaults, learning rate 3e-5 (the recipe's).
# python scripts/train_ppo.py --config experiments/residual_precision/residual_track_precision.yaml --out runs/residual_track_precision
algo: ppo
env:
  env_id: SlungLoad-v1
  action_mode: residual
  base_controller: at-dea
  residual_scale_n: 2.0
  episode_length_s: 20.0
  observation: formation
  error_integral: true
  external_force: true
  tracking: {weights: {waypoints: 0.45, lissajous: 0.35, hover: 0.2}, lissajous: {period_s: [3.0, 8.0], amplitude_xy_m: [0.4, 1.8]}, hover: {initial_offset_m: 0.05}}
  domain_randomization: {initial_offset_m: [0.05, 0.05, 0.05], noise_scale: [0.0, 1.0], nominal_fraction: 0.7}
  shield: true
  reward_weights: {tracking_per_m: 20.0, tracking_per_m_s: 2.0}  # 10 x the defaults: mm of error count
ppo:
  init_from: dagger_residual_track
  net_arch: [256, 256]          # the source's
  mirror_equivariant: true      # the source's per-vehicle network on both mirrored views
  privileged_critic: true
  critic_warmup_steps: 200000   # the critic learns before the copied actor moves
  learning_rate: 0.00003
  target_kl: 0.01
  n_steps: 256                  # x 32 envs = 8192 samples per update
  batch_size: 2048
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
train:
  total_timesteps: 2000000
  n_envs: 32
  vec_env: native
  seed: 0
  eval_freq: 250000
  eval_draws: 12
  eval_draw_seed: 900000
  checkpoint_freq: 250000
