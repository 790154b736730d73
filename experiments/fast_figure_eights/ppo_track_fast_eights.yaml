# The fast-figure-eight arm of experiments/fast_figure_eights: ppo_track_from_hover.yaml
# trained from its start (the RL-trained hover policy) with more of the task's fastest
# Lissajous references: Lissajous drawn on half the episodes instead of 0.4, with periods
# 3-9 s instead of 3-12 s, so figure-eights of x period 3-5 s make 8.3 % of the episodes at
# the full level instead of 4.4 %. Everything else, seeds and budget included, is the
# shipped config's (README.md there).
algo: ppo
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 8.0           # every draw holdable: up to +6.5 N at rest on a UAV at 75 %
                                # with a 0.5 kg payload (experiments/tracking_action_authority)
  episode_length_s: 20.0
  observation: formation_rates  # flying on the formation reads like hovering to the hover policy
  error_integral: true
  command_rate: reference       # the reference's thrust rate, the action unfiltered
  thrust_gain_compensation: true  # each UAV's command / its own thrust-gain estimate
  shield: true
  tracking:                     # training only: validation flies the task's distribution
    weights: {waypoints: 0.3, lissajous: 0.5, hover: 0.2}
    lissajous: {period_s: [3.0, 9.0]}
  reward_weights:
    alive: 3.0                  # > 2 / m x 1 m: a step within 1 m of the reference pays
    effort: 0.8                 # 16 x the defaults: the same cost per N^2 as at 2 N per unit
    smoothness: 1.6
  domain_randomization:
    nominal_fraction: 0.3       # calm air on the nominal plant (no wind, gusts or noise), which
                                # full-range draws almost never reach: against a control run,
                                # 13x fewer true slack steps (experiments/thrust_gain_compensation)
  termination:
    max_position_error_m: 1.0   # training only (evaluation: the task's 3 m): no surviving far off
ppo:
  init_from: ppo_shielded_hover
  # inputs whose hover statistics mislead on the tracking task (experiments/rl_tracking_chain):
  # yaw (constant while hovering) and the tensions (one payload mass in hover training)
  init_drop_inputs: [uav_x_axis_0, uav_x_axis_1, "uav_body_rate_0[2]", "uav_body_rate_1[2]", tension_0, tension_1]
  critic_warmup_steps: 100000   # the new critic learns before the copied actor moves
  learning_rate: 0.0001
  target_kl: 0.01
  n_steps: 256                  # x 32 envs = 8192 samples per update
  batch_size: 2048
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch: [64, 64]            # the hover policy's
  log_std_init: -1.5
  privileged_critic: true
curriculum:
  start_level: 0.0
  step: 0.1
  window: 32
  success_rate: 0.8
  success_error_m: 0.25
train:
  total_timesteps: 26000000
  n_envs: 32
  vec_env: native
  seed: 0
  eval_freq: 500000
  eval_draws: 8
  eval_draw_seed: 900000
  checkpoint_freq: 500000
