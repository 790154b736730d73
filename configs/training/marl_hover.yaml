# One PPO policy shared by both vehicles on the PettingZoo env (agents/marl.py), shielded.
# Timesteps are agent-steps: 2 per env step. Same env settings as ppo_shielded_hover.yaml.
# python scripts/train_marl.py --config configs/training/marl_hover.yaml
# Shipped as agents/pretrained/marl_hover.zip; curve: docs/training-notes.md.
algo: marl
env:
  scenario: hover
  action_mode: thrust
  thrust_scale_n: 2.0
  episode_length_s: 5.0
  randomization: {initial_offset_m: [0.3, 0.3, 0.3]}
  shield: true
ppo:
  learning_rate: 3.0e-4
  lr_schedule: linear         # constant: seed 1 relapsed to 0.3-0.5 m at 3.0M and 4.0M
  target_kl: 0.02
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch: [64, 64]
  log_std_init: -1.5
train:
  total_timesteps: 3000000     # agent-steps; hover < 0.1 m from 1.2-1.4M on
  n_envs: 2
  vec_env: dummy   # benchmarks/bench_marl_vec.py: dummy x2 940-1180 env steps/s, subproc 560-630
  seed: 0
  eval_freq: 200000
  eval_scenario: hover
  eval_seeds: [0]
  checkpoint_freq: 500000
