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
      waypoints: 0.3
      lissajous: 0.6
      hover: 0.1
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
  command_rate: reference
  rate_scale_n_s: 40.0
  observation: formation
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
  - 64
  - 64
  activation: tanh
  log_std_init: -0.5
  use_sde: false
  sde_sample_freq: -1
  zero_init_action: false
  init_from: runs/ppo_track_stage1/checkpoints/model_800000_steps.zip
  critic_warmup_steps: 0
train:
  total_timesteps: 400000
  n_envs: 4
  vec_env: dummy
  seed: 1
  normalize_obs: true
  normalize_reward: true
  clip_obs: 10.0
  eval_freq: 200000
  eval_scenario: figure8
  eval_seeds:
  - 0
  checkpoint_freq: 200000
  device: cpu
bc: null
lagrangian: null
notes: ''
