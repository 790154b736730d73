# MAPPO on the tracking task, shielded, no teacher anywhere: one actor network shared by both
# vehicles, each acting on its own (mirrored) observation, the PettingZoo agent's
# (agents/mirror_policy.py; NumpyActor.vehicle_actors runs it per vehicle), and a centralised
# critic on the joint observation (the PettingZoo state()) plus the privileged state: true
# payload mass, cable lengths, rotor efficiencies, wind, episode progress (agents/asymmetric.py);
# one PPO ratio for the joint action (agents/ppo.py on the native vector env). Fine-tuned from
# the MAPPO policy trained from the RL-trained per-vehicle hover policy (marl_hover, itself
# shielded per-vehicle PPO from a random network; experiments/acceleration_cap/results/
# mappo_track_from_hover.yaml), with a shield without the cable-angle band rows
# (experiments/shield_band), at a learning rate of 3e-5 (experiments/acceleration_cap).
# mappo_track is its 2.0M checkpoint.
# python scripts/train_ppo.py --config configs/training/mappo_track.yaml --out runs/mappo_track
algo: ppo
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 8.0           # every draw holdable: up to +6.5 N at rest on a UAV at 75 %
                                # with a 0.5 kg payload (experiments/tracking_action_authority)
  episode_length_s: 20.0
  observation: formation_rates  # flying on the formation reads like hovering to a hover policy
  error_integral: true
  command_rate: reference       # the reference's thrust rate, the action unfiltered
  thrust_gain_compensation: true  # each UAV's command / its own thrust-gain estimate
  shield: true
  shield_config: {cbf: false}  # the shield keeps the hard limits and the tension rows; the
                                # cable-angle band is left to the policy (experiments/shield_band)
  reward_weights:
    alive: 3.0                  # > 2 / m x 1 m: a step within 1 m of the reference pays
    effort: 0.8                 # 16 x the defaults: the same cost per N^2 as at 2 N per unit
    smoothness: 1.6
  termination:
    max_position_error_m: 1.0   # training only (evaluation: the task's 3 m): no surviving far off
ppo:
  init_from: experiments/acceleration_cap/results/mappo_track_from_hover.zip
  critic_warmup_steps: 100000   # the copied critic adjusts before the actor moves
  learning_rate: 0.00003        # at 1e-4 the validation RMSE drifted up over 8M steps
  target_kl: 0.01
  n_steps: 256                  # x 32 envs = 8192 samples per update
  batch_size: 2048
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch: [64, 64]            # the hover policy's
  log_std_init: -1.5
  privileged_critic: true
  mirror_equivariant: true
curriculum:
  start_level: 1.0             # the start policy flies the full task
  step: 0.1
  window: 32
  success_rate: 0.8
  success_error_m: 0.25
train:
  total_timesteps: 2000000     # the pick among a 4.0M-step run's checkpoints (experiments/acceleration_cap)
  n_envs: 32
  vec_env: native
  seed: 0
  eval_freq: 500000
  eval_draws: 8
  eval_draw_seed: 900000
  checkpoint_freq: 500000
