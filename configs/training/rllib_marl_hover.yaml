# One PPO policy shared by both UAVs on the PettingZoo env, trained on Ray RLlib's new API
# stack (agents/rllib; python scripts/train_rllib.py). Env settings as marl_hover.yaml.
# Budgets are env steps (2 agent-steps each). Shipped as agents/pretrained/rllib_marl_hover
# (the exported actor); curve: docs/training-notes.md.
algo: rllib-marl
env:
  scenario: hover
  action_mode: thrust
  thrust_scale_n: 2.0
  episode_length_s: 5.0           # 10 s and 20 s learnt far worse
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
  total_env_steps: 1600000     # the shipped policy is this run's final one
  num_env_runners: 2
  num_envs_per_env_runner: 4   # batched inference: see docs/benchmarks.md (training and RLlib)
  seed: 0
  eval_freq: 100000
  eval_scenario: hover
  eval_seeds: [0]
  checkpoint_freq: 200000
