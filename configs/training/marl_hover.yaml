# Shared-parameter per-vehicle PPO on the PettingZoo env (agents/marl.py), shielded.
# Timesteps are agent-steps: 2 per env step. Same env settings as ppo_shielded_hover.yaml.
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
  total_timesteps: 3000000     # agent-steps; hover < 0.1 m from 1.2-1.4M on (notes)
  n_envs: 2
  vec_env: dummy   # benchmarks/bench_marl_vec.py: dummy x2 940-1180 env steps/s, subproc 560-630
  seed: 0
  eval_freq: 200000
  eval_scenario: hover
  eval_seeds: [0]
  checkpoint_freq: 500000
notes: |
  Measured 2026-12-13 (python scripts/train_marl.py [--seed 1]); two seeds trained at once,
  one per core. Closed-loop hover RMSE per axis (m) of the deterministic shared policy with the
  shield (run_closed_loop, 20 s, 0.2 m offset per axis), by agent-steps (2 per env step) and
  training wall time without evaluations:
    this config (linear lr decay), seed 0 -> agents/pretrained/marl_hover.zip
      0.4M   152 s  0.553 0.277 0.850   ep_rew 123
      0.8M   298 s  0.059 0.122 0.098   ep_rew 474
      1.2M   494 s  0.049 0.129 0.087   ep_rew 555
      1.4M   590 s  0.046 0.054 0.063   ep_rew 609   <- < 0.1 m on every axis after 9.8 min
      2.0M   875 s  0.042 0.060 0.046   ep_rew 647
      2.4M  1040 s  0.040 0.053 0.058   ep_rew 664
      3.0M  1299 s  0.041 0.059 0.052   ep_rew 684   (final; < 0.1 m at every eval from 1.4M)
    seed 1: 0.8M 296 s (0.070 0.297 0.347); 1.2M 490 s (0.055 0.076 0.057) <- < 0.1 m, and at
      every eval after; 3.0M 1282 s (0.041 0.049 0.048).
  Hard-limit violations of the applied command: 0 in 1.5M env steps per seed (shield
  corrections 0: the policy keeps inside the limits itself).
  Constant lr 3e-4, 4.0M agent-steps: seed 0 < 0.1 m from 1.2M (465 s) to the end, final
  (0.049 0.070 0.040); seed 1 < 0.1 m from 2.0M, but 0.32-0.58 m at the 3.0M and 4.0M evals.
  The decisive fix (before it, this config stalled at 0.27-0.49 m z after 3.0M agent-steps):
  SuperSuit's SB3 wrapper reported time-limit ends as terminal; agents/marl.py now flags them
  as TimeLimit.truncated so PPO bootstraps the value there, as it does in single-agent PPO.
