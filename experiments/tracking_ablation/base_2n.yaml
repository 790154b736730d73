# The ablation's base: the ppo_track recipe from the hover policy
# (experiments/fast_figure_eights/ppo_track_from_hover.yaml) at 2 N per unit action, the recipe
# the ablation (experiments/tracking_ablation/README.md) was measured on; that recipe is the
# same at 8 N per unit action (experiments/tracking_action_authority).
algo: ppo
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 2.0
  episode_length_s: 20.0
  observation: formation_rates  # flying on the formation reads like hovering to the hover policy
  error_integral: true
  command_rate: reference       # the reference's thrust rate, the action unfiltered
  shield: true
  reward_weights:
    alive: 3.0                  # > 2 / m x 1 m: a step within 1 m of the reference pays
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
  total_timesteps: 8000000     # trained as 4M, then --resume of its 4M model to 8M
  n_envs: 32
  vec_env: native
  seed: 0
  eval_freq: 500000
  eval_draws: 8
  eval_draw_seed: 900000
  checkpoint_freq: 500000
