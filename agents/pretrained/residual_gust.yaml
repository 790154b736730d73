algo: ppo
env:
  scenario: gust
  action_mode: residual
  thrust_scale_n: 3.0
  residual_scale_n: 0.5
  base_controller: at-dea
  episode_length_s: 65.0
  randomization: null
  reward_weights: null
  shield: true
  shield_penalty_per_n: 0.0
ppo:
  learning_rate: 0.0001
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: 0.02
  net_arch:
  - 64
  - 64
  activation: tanh
  log_std_init: -2.0
  use_sde: false
  sde_sample_freq: -1
train:
  total_timesteps: 300000
  n_envs: 4
  vec_env: dummy
  seed: 0
  normalize_obs: true
  normalize_reward: true
  clip_obs: 10.0
  eval_freq: 100000
  eval_scenario: gust
  eval_seeds:
  - 0
  checkpoint_freq: 100000
  device: cpu
notes: ''
