# One PPO policy shared by both UAVs on the PettingZoo env, trained on Ray RLlib's new API
# stack (agents/rllib; python scripts/train_rllib.py). Env settings as marl_hover.yaml (the
# SB3 MARL run). Budgets are env steps (2 agent-steps each).
algo: rllib-marl
env:
  scenario: hover
  action_mode: thrust
  thrust_scale_n: 2.0
  episode_length_s: 5.0           # 10 s and 20 s learnt far worse (notes, 2nd session)
  randomization: {initial_offset_m: [0.3, 0.3, 0.3]}
  shield: true
ppo:
  learning_rate: 3.0e-4
  lr_schedule: linear
  train_batch_size: 4096       # env steps per iteration (8192 agent samples), as SB3's rollout
  minibatch_size: 1024
  num_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  clip_param: 0.2
  vf_clip_param: 10.0
  use_kl_loss: false
  grad_clip: 0.5
  net_arch: [64, 64]
  log_std_init: -1.5
  reward_scale: 0.01           # step rewards ~0.6 -> discounted returns ~1-3
train:
  total_env_steps: 1600000     # the shipped policy is this run's final one (notes)
  num_env_runners: 2
  num_envs_per_env_runner: 4   # batched inference: see docs/rllib.md (throughput)
  seed: 0
  eval_freq: 100000
  eval_scenario: hover
  eval_seeds: [0]
  checkpoint_freq: 200000
notes: |
  The shipped agents/pretrained/rllib_marl_hover is the FINAL policy of one from-scratch run
  of this config, unchanged (python scripts/train_rllib.py --out runs/rllib_marl_hover;
  2026-12-15 09:47-10:40 UTC, 2 env runners x 4 PettingZoo envs, local Ray, with an SB3
  training and evaluations on the same 2 cores for the first 35 min). Closed-loop hover
  RMSE per axis (m) of the exported deterministic shared policy with the shield
  (slung_env.evaluation.evaluate, 20 s, 0.2 m offset per axis), by env steps (2 agent-steps
  each) and training wall time without evaluations:
    0.1M   215 s  13.83 48.87 4.778
    0.2M   506 s  5.291 3.753 0.313
    0.4M   910 s  0.290 2.111 2.495
    0.5M  1086 s  0.060 0.180 0.259
    0.7M  1449 s  0.063 0.088 0.232
    0.8M  1690 s  0.063 0.192 0.107
    0.9M  1908 s  0.063 0.140 0.149
    1.0M  2124 s  0.060 0.093 0.061   <- < 0.1 m on every axis after 35 min
    1.1M  2289 s  0.060 0.093 0.059
    1.2M  2450 s  0.052 0.099 0.062
    1.3M  2632 s  0.052 0.086 0.047
    1.4M  2763 s  0.053 0.070 0.044
    1.5M  2857 s  0.053 0.070 0.050
    1.6M  2955 s  0.051 0.089 0.049   (final: shipped)
  < 0.1 m on every axis at every evaluation from 1.0M to the end. Median 545 env steps/s of
  iteration wall time (sampling and learning). The RLlib trainer does not count hard-limit
  violations (the shield projects every command, as in the SB3 runs).
  Earlier runs, same day: the first shipped policy came from a 1.0M run resumed to 1.6M (the
  resume restarted the lr ramp at ~1.1e-4): < 0.1 m only at 1.3M (0.079 / 0.054 / 0.074), x
  0.11-0.13 m after 1.4M. Longer episodes, one from-scratch run each, were far worse:
  20 s (aborted at 0.67M: 7.26 / 0.63 / 1.06 at 0.6M) and 10 s (1.6M, 2,759 s, final
  0.136 / 17.21 / 1.878; the policy learnt to stay in bounds far from the target, entropy
  -1.11 -> -1.68 against -0.67 -> -0.89 at 5 s). So the episodes stay 5 s.
