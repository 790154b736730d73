# Shielded PPO on the tracking task, no teacher anywhere (agents/ppo.py), fine-tuned from the
# pick of a chain of resumed PPO runs from the RL-trained hover policy (ppo_track_chain.zip,
# experiments/thrust_gain_compensation; ppo_shielded_hover is itself shielded PPO from a random
# network): an asymmetric actor-critic (the critic also sees the true payload mass, cable
# lengths, rotor efficiencies, wind and episode progress: agents/asymmetric.py), a reward under
# which surviving pays, a training-only 1 m bound on the payload error, the full task from the
# first step (agents/curriculum.py), each UAV's command divided by its own thrust-gain
# estimate, a share of calm nominal-plant episodes, a shield without the cable-angle band rows
# (experiments/shield_band), and fast figure-eights on half the training episodes
# (experiments/acceleration_cap), on the native vector env, at a learning rate of 3e-5.
# ppo_track is its final model (4.0M steps).
# The one-command recipe from the hover policy: experiments/fast_figure_eights/ppo_track_from_hover.yaml.
# python scripts/train_ppo.py --config configs/training/ppo_track.yaml --out runs/ppo_track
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
  shield_config: {cbf: false}  # the shield keeps the hard limits and the tension rows; the
                                # cable-angle band is left to the policy (experiments/shield_band)
  tracking:                     # training only (validation flies the task's): figure-eights of
                                # period 3-6 s, 17.5 % of draws at >= 6 m/s^2 (the task's 1.3 %)
    weights: {waypoints: 0.3, lissajous: 0.5, hover: 0.2}
    lissajous: {period_s: [3.0, 6.0], frequency_ratios: [2], amplitude_xy_m: [0.5, 1.8]}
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
  init_from: experiments/thrust_gain_compensation/results/ppo_track_chain.zip
  critic_warmup_steps: 100000   # the copied critic adjusts before the actor moves
  learning_rate: 0.00003        # at 1e-4 the validation drifted after 2M steps into shield
                                # fallbacks (experiments/acceleration_cap)
  target_kl: 0.01
  n_steps: 256                  # x 32 envs = 8192 samples per update
  batch_size: 2048
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch: [64, 64]            # the start policy's
  log_std_init: -1.5
  privileged_critic: true
curriculum:
  start_level: 1.0             # the start policy flies the full task
  step: 0.1
  window: 32
  success_rate: 0.8
  success_error_m: 0.25
train:
  total_timesteps: 4000000
  n_envs: 32
  vec_env: native
  seed: 0
  eval_freq: 500000
  eval_draws: 8
  eval_draw_seed: 900000
  checkpoint_freq: 500000
