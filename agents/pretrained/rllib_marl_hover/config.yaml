algo: rllib-marl
env:
  env_id: SlungLoad-v0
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
  tracking: null
  domain_randomization: true
  expert: false
  command_rate: finite_difference
  rate_scale_n_s: 40.0
ppo:
  learning_rate: 0.0003
  lr_schedule: linear
  train_batch_size: 4096
  minibatch_size: 1024
  num_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  clip_param: 0.2
  vf_clip_param: 10.0
  vf_loss_coeff: 0.5
  entropy_coeff: 0.0
  use_kl_loss: false
  kl_coeff: 0.2
  kl_target: 0.01
  grad_clip: 0.5
  net_arch:
  - 64
  - 64
  activation: tanh
  log_std_init: -1.5
  reward_scale: 0.01
train:
  total_env_steps: 1600000
  num_env_runners: 2
  num_envs_per_env_runner: 4
  seed: 0
  normalize_obs: true
  clip_obs: 10.0
  eval_freq: 100000
  eval_scenario: hover
  eval_seeds:
  - 0
  checkpoint_freq: 200000
  torch_threads: 1
notes: ''
