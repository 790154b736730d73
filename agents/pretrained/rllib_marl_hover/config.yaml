algo: rllib-marl
env:
  env_id: SlungLoad-v0
  scenario: hover
  action_mode: thrust
  thrust_scale_n: 2.0
  residual_scale_n: 2.0
  base_controller: null
  episode_length_s: 5.0
  randomization:
    initial_offset_m:
    - 0.3
    - 0.3
    - 0.3
  reward_weights: null
  shield: true
  shield_penalty_per_n: 0.0
  tracking: null
  domain_randomization: true
  expert: false
  command_rate: finite_difference
  rate_scale_n_s: 40.0
  observation: absolute
ppo:
  learning_rate: 0.0003
  lr_schedule: linear
  train_batch_size: 4096
  minibatch_size: 1024
  num_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  clip_param: 0.2
  vf_clip_param: 10.0
  vf_loss_coeff: 0.5
  entropy_coeff: 0.0
  use_kl_loss: false
  kl_coeff: 0.2
  kl_target: 0.01
  grad_clip: 0.5
  net_arch:
  - 64
  - 64
  activation: tanh
  log_std_init: -1.5
  reward_scale: 0.01
train:
  total_env_steps: 1600000
  num_env_runners: 2
  num_envs_per_env_runner: 4
  seed: 0
  normalize_obs: true
  clip_obs: 10.0
  eval_freq: 100000
  eval_scenario: hover
  eval_seeds:
  - 0
  checkpoint_freq: 200000
  torch_threads: 1
notes: "The shipped agents/pretrained/rllib_marl_hover is the FINAL policy of one\
  \ from-scratch run\nof this config, unchanged (python scripts/train_rllib.py --out\
  \ runs/rllib_marl_hover;\n2026-12-15 09:47-10:40 UTC, 2 env runners x 4 PettingZoo\
  \ envs, local Ray, with an SB3\ntraining and evaluations on the same 2 cores for\
  \ the first 35 min). Closed-loop hover\nRMSE per axis (m) of the exported deterministic\
  \ shared policy with the shield\n(slung_env.evaluation.evaluate, 20 s, 0.2 m offset\
  \ per axis), by env steps (2 agent-steps\neach) and training wall time without evaluations:\n\
  \  0.1M   215 s  13.83 48.87 4.778\n  0.2M   506 s  5.291 3.753 0.313\n  0.4M  \
  \ 910 s  0.290 2.111 2.495\n  0.5M  1086 s  0.060 0.180 0.259\n  0.7M  1449 s  0.063\
  \ 0.088 0.232\n  0.8M  1690 s  0.063 0.192 0.107\n  0.9M  1908 s  0.063 0.140 0.149\n\
  \  1.0M  2124 s  0.060 0.093 0.061   <- < 0.1 m on every axis after 35 min\n  1.1M\
  \  2289 s  0.060 0.093 0.059\n  1.2M  2450 s  0.052 0.099 0.062\n  1.3M  2632 s\
  \  0.052 0.086 0.047\n  1.4M  2763 s  0.053 0.070 0.044\n  1.5M  2857 s  0.053 0.070\
  \ 0.050\n  1.6M  2955 s  0.051 0.089 0.049   (final: shipped)\n< 0.1 m on every\
  \ axis at every evaluation from 1.0M to the end. Median 545 env steps/s of\niteration\
  \ wall time (sampling and learning). The RLlib trainer does not count hard-limit\n\
  violations (the shield projects every command, as in the SB3 runs).\nEarlier runs,\
  \ same day: the first shipped policy came from a 1.0M run resumed to 1.6M (the\n\
  resume restarted the lr ramp at ~1.1e-4): < 0.1 m only at 1.3M (0.079 / 0.054 /\
  \ 0.074), x\n0.11-0.13 m after 1.4M. Longer episodes, one from-scratch run each,\
  \ were far worse:\n20 s (aborted at 0.67M: 7.26 / 0.63 / 1.06 at 0.6M) and 10 s\
  \ (1.6M, 2,759 s, final\n0.136 / 17.21 / 1.878; the policy learnt to stay in bounds\
  \ far from the target, entropy\n-1.11 -> -1.68 against -0.67 -> -0.89 at 5 s). So\
  \ the episodes stay 5 s.\n"
