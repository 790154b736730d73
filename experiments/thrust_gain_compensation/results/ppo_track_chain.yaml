algo: ppo
env:
  env_id: SlungLoad-v1
  base_controller: null
  shield: true
  shield_penalty_per_n: 0.0
  scenario: hover
  episode_length_s: 20.0
  action_mode: feedforward
  thrust_scale_n: 8.0
  residual_scale_n: 2.0
  reward_weights:
    alive: 3.0
    effort: 0.8
    smoothness: 1.6
  cost_weights: null
  termination:
    max_position_error_m: 1.0
  randomization: null
  command_rate: reference
  rate_scale_n_s: 40.0
  command_filter_s: 0.06
  thrust_gain_compensation: true
  observation: formation_rates
  error_integral: true
  external_force: false
  tracking: null
  domain_randomization:
    nominal_fraction: 0.3
  expert: false
  expert_model: nominal
ppo:
  learning_rate: 0.0001
  lr_schedule: constant
  n_steps: 256
  batch_size: 2048
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: 0.01
  net_arch:
  - 64
  - 64
  activation: tanh
  log_std_init: -1.5
  use_sde: false
  sde_sample_freq: -1
  zero_init_action: false
  init_from: ppo_shielded_hover
  init_drop_inputs:
  - uav_x_axis_0
  - uav_x_axis_1
  - uav_body_rate_0[2]
  - uav_body_rate_1[2]
  - tension_0
  - tension_1
  critic_warmup_steps: 100000
  mirror_equivariant: false
  privileged_critic: true
train:
  total_timesteps: 26000000
  n_envs: 32
  vec_env: native
  seed: 0
  normalize_obs: true
  normalize_reward: true
  clip_obs: 10.0
  eval_freq: 500000
  eval_scenario: hover
  eval_seeds:
  - 0
  eval_draws: 8
  eval_draw_seed: 900000
  checkpoint_freq: 500000
  device: cpu
bc: null
lagrangian: null
curriculum:
  start_level: 0.0
  step: 0.1
  window: 32
  success_rate: 0.8
  success_error_m: 0.25
notes: ''
