# Safe-RL comparison (issue 11 deliverable 5), run (a) with the QP shield.
# configs/training/saferl_{shield,noshield,lagrangian}.yaml differ ONLY in env.shield and the
# lagrangian section; the rest is ppo_shielded_hover.yaml's settings with a 400k-step budget (all three had to finish in ~75 min on a shared machine)
# and no checkpoints. Train: python scripts/train_ppo.py --config THIS --out runs/saferl_shield
# Table and plot: python scripts/saferl_table.py (results/saferl/, README "Safe RL").
algo: ppo
env:
  scenario: hover
  action_mode: thrust
  thrust_scale_n: 2.0
  episode_length_s: 5.0
  randomization: {initial_offset_m: [0.3, 0.3, 0.3]}
  shield: true
ppo:
  learning_rate: 3.0e-4
  target_kl: 0.02
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch: [64, 64]
  log_std_init: -1.5
train:
  total_timesteps: 400000
  n_envs: 4
  vec_env: dummy
  seed: 0
  eval_freq: 50000
  eval_scenario: hover
  eval_seeds: [0]
  checkpoint_freq: 0
