# PPO from a random network on the tracking task, shielded, no teacher (README.md here): the
# experiments/fast_figure_eights/ppo_track_from_hover.yaml ingredients without the hover-policy start.
# python scripts/train_ppo.py --config experiments/rl_tracking_scratch/ppo_track_scratch.yaml --out runs/ppo_track_scratch
algo: ppo
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 2.0
  episode_length_s: 20.0
  observation: formation_rates
  error_integral: true
  command_rate: reference     # the reference's thrust rate; the action unfiltered (below)
  shield: true
  reward_weights:
    alive: 3.0                # > 2 / m x 1 m: a step within 1 m of the reference pays
  termination:
    max_position_error_m: 1.0 # training only (evaluation: the task's 3 m): no surviving far off
ppo:
  learning_rate: 0.0003
  n_steps: 256                # x 32 envs = 8192 samples per update
  batch_size: 2048
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  target_kl: 0.02
  net_arch: [256, 256]
  log_std_init: -1.5          # std 0.22: 0.45 N of exploration (the hover recipe's)
  zero_init_action: true      # start at the feed-forward: it flies level 0 without a crash
  mirror_equivariant: false
  privileged_critic: true
curriculum:
  start_level: 0.0
  step: 0.1
  window: 32
  success_rate: 0.8
  success_error_m: 0.25
train:
  total_timesteps: 5000000
  n_envs: 32
  vec_env: native
  seed: 0
  eval_freq: 1000000
  eval_draws: 8
  eval_draw_seed: 900000
  checkpoint_freq: 1000000
