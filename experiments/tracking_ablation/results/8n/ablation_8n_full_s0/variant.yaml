algo: ppo
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 8.0
  episode_length_s: 20.0
  observation: formation_rates
  error_integral: true
  command_rate: reference
  shield: true
  reward_weights:
    alive: 3.0
    effort: 0.8
    smoothness: 1.6
  termination:
    max_position_error_m: 1.0
ppo:
  init_from: ppo_shielded_hover
  init_drop_inputs:
  - uav_x_axis_0
  - uav_x_axis_1
  - uav_body_rate_0[2]
  - uav_body_rate_1[2]
  - tension_0
  - tension_1
  critic_warmup_steps: 100000
  learning_rate: 0.0001
  target_kl: 0.01
  n_steps: 256
  batch_size: 2048
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch:
  - 64
  - 64
  log_std_init: -1.5
  privileged_critic: true
curriculum:
  start_level: 0.0
  step: 0.1
  window: 32
  success_rate: 0.8
  success_error_m: 0.25
train:
  total_timesteps: 19000000
  n_envs: 32
  vec_env: native
  seed: 0
  eval_freq: 250000
  eval_draws: 8
  eval_draw_seed: 900000
  checkpoint_freq: 500000
