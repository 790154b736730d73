# Stage 2 of the pure-RL tracking chain (single agent): from stage 1's 800k-step checkpoint,
# 20 s episodes, a Lissajous-heavy reference mix, milder wind. README.md here.
algo: ppo
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 2.0
  episode_length_s: 20.0
  tracking: {weights: {waypoints: 0.3, lissajous: 0.6, hover: 0.1}}
  domain_randomization: {payload_mass_kg: [0.30, 0.36], rotor_efficiency: [0.95, 1.0], noise_scale: [0.0, 0.5], wind_speed_m_s: [0.0, 1.0], gust_std_m_s: [0.0, 0.5]}
  command_rate: reference
  observation: formation
  shield: true
  reward_weights: {alive: 4.0}
ppo:
  init_from: runs/ppo_track_stage1/checkpoints/model_800000_steps.zip
  learning_rate: 1.0e-4
  target_kl: 0.01
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch: [64, 64]
train:
  total_timesteps: 400000      # the shipped model (constant lr: the run's 400k checkpoint)
  n_envs: 4
  vec_env: dummy
  seed: 1
  eval_freq: 200000
  eval_scenario: figure8       # held-out: recorded for the curve only, never selected on
  eval_seeds: [0]
  checkpoint_freq: 200000
