# Safe-RL comparison on hover, wide exploration (8 N per unit, std 1), run (a): with the shield.
# The three configs of a regime differ only in env.shield and the lagrangian section
# (ppo_shielded_hover.yaml's settings otherwise). README.md here: commands and result.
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
