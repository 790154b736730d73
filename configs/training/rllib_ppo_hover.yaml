# Single-agent shielded PPO on Ray RLlib's new API stack (agents/rllib), each env runner
# stepping one native vector env (slung_env.vector) of num_envs_per_env_runner sub-envs.
# Env settings as ppo_shielded_hover.yaml. Not tuned here: the shipped RLlib policy is the
# multi-agent one (rllib_marl_hover.yaml).
algo: rllib-ppo
env:
  scenario: hover
  action_mode: thrust
  thrust_scale_n: 2.0
  episode_length_s: 5.0
  randomization: {initial_offset_m: [0.3, 0.3, 0.3]}
  shield: true
ppo:
  learning_rate: 3.0e-4
  lr_schedule: linear
  train_batch_size: 8192
  minibatch_size: 1024
  num_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  clip_param: 0.2
  use_kl_loss: false
  grad_clip: 0.5
  net_arch: [64, 64]
  log_std_init: -1.5
  reward_scale: 0.01
train:
  total_env_steps: 1100000
  num_env_runners: 2
  num_envs_per_env_runner: 4
  seed: 0
  eval_freq: 100000
  eval_scenario: hover
  eval_seeds: [0]
  checkpoint_freq: 250000
