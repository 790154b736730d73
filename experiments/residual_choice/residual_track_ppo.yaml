# Residual PPO on AT-DEA on SlungLoad-v1 (shipped tracking references and randomisation),
# shielded: u = u_AT-DEA + residual_scale_n * a. README.md here: command and result.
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
