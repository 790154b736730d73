# Safe-RL comparison, wide-exploration variant, run (a) with the QP shield.
# The same as configs/training/saferl_shield.yaml except thrust_scale_n 8 (N per unit action) and
# log_std_init 0 (std 1 -> 8 N of exploration), 150k steps, evaluations every 25k: at the hover
# config's 2 N x 0.22 the policy never reaches a hard limit, here it does (ppo_shielded_hover
# notes). configs/training/saferl_wide_*.yaml differ ONLY in env.shield and lagrangian.
# Train: python scripts/train_ppo.py --config THIS --out runs/saferl_wide_shield
algo: ppo
env:
  scenario: hover
  action_mode: thrust
  thrust_scale_n: 8.0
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
  log_std_init: 0.0
train:
  total_timesteps: 150000
  n_envs: 4
  vec_env: dummy
  seed: 0
  eval_freq: 25000
  eval_scenario: hover
  eval_seeds: [0]
  checkpoint_freq: 0
