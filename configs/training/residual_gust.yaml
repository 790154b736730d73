# Residual PPO on top of AT-DEA on the gust scenario (agents/ppo.py), shielded:
# u = u_AT-DEA + residual_scale_n * a, evaluated on the full gust scenario (staircase + wind).
# python scripts/train_ppo.py --config configs/training/residual_gust.yaml
# Shipped as agents/pretrained/residual_gust.zip; curve: docs/training-notes.md.
algo: ppo
env:
  scenario: gust
  action_mode: residual
  residual_scale_n: 0.5
  base_controller: at-dea
  episode_length_s: 65.0
  shield: true
ppo:
  learning_rate: 1.0e-4
  target_kl: 0.02
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch: [64, 64]
  log_std_init: -2.0
train:
  total_timesteps: 300000
  n_envs: 4
  vec_env: dummy
  seed: 0
  eval_freq: 100000
  eval_scenario: gust
  eval_seeds: [0]
  checkpoint_freq: 100000
