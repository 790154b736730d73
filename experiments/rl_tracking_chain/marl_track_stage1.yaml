# Stage 1 of the pure-RL tracking chain (one policy shared by both vehicles): shielded PPO on
# the SlungLoad-v1 PettingZoo env from the shipped per-vehicle hover policy (ppo.init_from).
# Stage 2 starts from this run's 1.2M-agent-step checkpoint. README.md here.
algo: marl
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 2.0
  episode_length_s: 10.0
  # shipped ranges except: milder mass / rotor loss / noise (a zero action crashes in 2-6 s at
  # the full ranges; notes of marl_track_stage2.yaml)
  domain_randomization: {payload_mass_kg: [0.30, 0.36], rotor_efficiency: [0.95, 1.0], noise_scale: [0.0, 0.5]}
  command_rate: reference
  observation: formation
  shield: true
  reward_weights: {alive: 4.0}
ppo:
  init_from: marl_hover
  learning_rate: 1.0e-4
  lr_schedule: linear
  critic_warmup_steps: 100000
  target_kl: 0.01
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch: [64, 64]
train:
  total_timesteps: 3000000     # agent-steps (2 per env step)
  n_envs: 2
  vec_env: dummy
  seed: 0
  eval_freq: 200000
  eval_scenario: figure8       # held-out: recorded for the curve only, never selected on
  eval_seeds: [0]
  checkpoint_freq: 200000
