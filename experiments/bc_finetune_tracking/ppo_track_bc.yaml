# BC / DAgger of AT-DEA on SlungLoad-v1 (reference-rate interface), then shielded PPO
# fine-tuning (agents/imitation.py). README.md here: command and result.
algo: ppo
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 8.0
  episode_length_s: 20.0
  # shipped ranges except: noise <= 0.5x (at 1.5x AT-DEA crashed in 10 of 15 expert episodes)
  domain_randomization: {noise_scale: [0.0, 0.5], rotor_efficiency: [0.85, 1.0]}
  command_rate: action         # the policy sets the thrust-rate feed-forward too (see notes)
  shield: true
ppo:
  learning_rate: 1.0e-4
  n_steps: 2048
  batch_size: 1024
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  target_kl: 0.02
  net_arch: [256, 256]
  log_std_init: -2.5
bc:
  rounds: 6
  steps_per_round: 30000
  collect_envs: 4
  beta: 0.5
  epochs: 15
  batch_size: 512
  hide_last_action: true       # round 0: 2 of 4 validation episodes survive vs 0 of 4 without
  critic_warmup_steps: 30000
  learning_rate: 1.0e-3
train:
  total_timesteps: 150000
  n_envs: 4
  vec_env: dummy
  eval_freq: 50000
  eval_scenario: figure8       # held-out: recorded for the curve only, never selected on
  eval_seeds: [0]
  checkpoint_freq: 0
