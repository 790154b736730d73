# DAgger of the env's expert (AT-DEA) into one policy shared by both vehicles, through
# SlungLoad-v1's filtered command interface, collected in shielded envs (agents/imitation.py,
# algo marl: both agents' mirrored views of every state, each labelled with its half of
# AT-DEA's command). Imitation only: no PPO update.
# python scripts/train_marl.py --config configs/training/dagger_marl_track.yaml --out runs/dagger_marl_track
# Shipped as agents/pretrained/dagger_marl_track.zip (round 3); docs/training-notes.md.
algo: marl
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 2.0
  episode_length_s: 20.0
  tracking:
    weights: {waypoints: 0.3, lissajous: 0.6, hover: 0.1}
  domain_randomization: {payload_mass_kg: [0.30, 0.36], rotor_efficiency: [0.95, 1.0], noise_scale: [0.0, 0.5], wind_speed_m_s: [0.0, 1.0], gust_std_m_s: [0.0, 0.5]}
  observation: formation_rates
  shield: true
  reward_weights: {alive: 4.0}
  command_rate: filtered      # the action low-passed (60 ms), its rate sent with the command
  command_filter_s: 0.06
ppo:                          # the network (and PPO's settings, were it fine-tuned)
  learning_rate: 1.0e-4
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  target_kl: 0.01
  net_arch: [256, 256]
  log_std_init: -2.5
bc:
  rounds: 4
  steps_per_round: 40000      # env steps; 80,000 samples per round (both agents' views)
  collect_envs: 4
  beta: 0.7
  epochs: 15
  batch_size: 512
  hide_last_action: true      # the last action is the filter's state: a clone would copy it
  learning_rate: 0.001
train:
  total_timesteps: 1          # DAgger only (PPO fine-tuning made dagger_track's clone worse)
  n_envs: 2
  vec_env: dummy
  seed: 1
  eval_freq: 0
  checkpoint_freq: 0
