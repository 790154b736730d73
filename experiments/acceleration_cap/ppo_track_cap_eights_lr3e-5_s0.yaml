# ppo_track_cap_eights.yaml at a learning rate of 3e-5, 4.0M steps, seed 0 (experiments/acceleration_cap/README.md).
# python scripts/train_ppo.py --config experiments/acceleration_cap/ppo_track_cap_eights_lr3e-5_s0.yaml --out runs/ppo_track_cap_eights_lr3e-5_s0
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
  tracking:                     # training only: validation flies the task's distribution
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
  learning_rate: 0.00003        # at 1e-4 the cap-eights run drifted after 2M steps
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
