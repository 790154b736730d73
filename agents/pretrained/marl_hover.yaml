algo: marl
env:
  scenario: hover
  action_mode: thrust
  thrust_scale_n: 2.0
  residual_scale_n: 2.0
  base_controller: null
  episode_length_s: 5.0
  randomization:
    initial_offset_m:
    - 0.3
    - 0.3
    - 0.3
  reward_weights: null
  shield: true
  shield_penalty_per_n: 0.0
ppo:
  learning_rate: 0.0003
  lr_schedule: linear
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
  log_std_init: -1.5
  use_sde: false
  sde_sample_freq: -1
train:
  total_timesteps: 3000000
  n_envs: 2
  vec_env: subproc
  seed: 0
  normalize_obs: true
  normalize_reward: true
  clip_obs: 10.0
  eval_freq: 200000
  eval_scenario: hover
  eval_seeds:
  - 0
  checkpoint_freq: 500000
  device: cpu
notes: ''
