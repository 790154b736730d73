# Shielded single-agent PPO on SlungLoad-v0, hover (agents/ppo.py):
# python scripts/train_ppo.py --config configs/training/ppo_shielded_hover.yaml
# Shipped as agents/pretrained/ppo_shielded_hover.zip; curve: docs/training-notes.md.
algo: ppo
env:
  scenario: hover
  action_mode: thrust
  thrust_scale_n: 2.0          # N per unit action; 3 N with std 0.6 drifted out of bounds
  episode_length_s: 5.0        # 1000 steps at 200 Hz
  randomization: {initial_offset_m: [0.3, 0.3, 0.3]}   # on top of the scenario's 0.2 m
  shield: true
ppo:
  learning_rate: 3.0e-4
  target_kl: 0.02              # without it approx_kl reached 0.1-0.5 and the return fell
  n_steps: 2048                # x 4 envs = 8192 samples per update
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998                 # 2.5 s horizon: the y pendulum mode is ~2 s
  gae_lambda: 0.995            # 0.95 at 200 Hz credits only ~0.1 s
  net_arch: [64, 64]
  log_std_init: -1.5           # std 0.22 -> 0.45 N of exploration
train:
  total_timesteps: 1100000
  n_envs: 4
  vec_env: dummy               # measured: dummy x4 2180 steps/s, subproc x4 1580, subproc x2 1170
  seed: 0
  eval_freq: 100000
  eval_scenario: hover
  eval_seeds: [0]
  checkpoint_freq: 250000
