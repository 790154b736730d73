algo: ppo
env:
  env_id: SlungLoad-v1
  scenario: hover
  action_mode: feedforward
  thrust_scale_n: 2.0
  residual_scale_n: 2.0
  base_controller: null
  episode_length_s: 20.0
  randomization: null
  reward_weights:
    alive: 4.0
  shield: true
  shield_penalty_per_n: 0.0
  tracking:
    weights:
      waypoints: 0.25
      lissajous: 0.65
      hover: 0.1
    lissajous:
      period_s:
      - 3.0
      - 8.0
  domain_randomization:
    payload_mass_kg:
    - 0.3
    - 0.36
    rotor_efficiency:
    - 0.95
    - 1.0
    noise_scale:
    - 0.0
    - 0.5
    wind_speed_m_s:
    - 0.0
    - 1.0
    gust_std_m_s:
    - 0.0
    - 0.5
  expert: false
  command_rate: filtered
  rate_scale_n_s: 40.0
  command_filter_s: 0.06
  observation: formation_rates
  error_integral: true
ppo:
  learning_rate: 0.0001
  lr_schedule: constant
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: 0.01
  net_arch:
  - 256
  - 256
  activation: tanh
  log_std_init: -2.5
  use_sde: false
  sde_sample_freq: -1
  zero_init_action: false
  init_from: null
  init_drop_inputs: []
  critic_warmup_steps: 0
  mirror_equivariant: true
train:
  total_timesteps: 1
  n_envs: 4
  vec_env: dummy
  seed: 1
  normalize_obs: true
  normalize_reward: true
  clip_obs: 10.0
  eval_freq: 0
  eval_scenario: hover
  eval_seeds:
  - 0
  checkpoint_freq: 0
  device: cpu
bc:
  rounds: 10
  steps_per_round: 40000
  collect_envs: 4
  beta: 0.7
  epochs: 15
  batch_size: 512
  learning_rate: 0.001
  critic_warmup_steps: 0
  hide_last_action: true
  cosine_lr: false
lagrangian: null
notes: '(filled after the held-out evaluation)

  '
