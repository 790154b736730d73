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
  target_kl: 0.02
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch: [64, 64]
  log_std_init: -1.5
train:
  total_timesteps: 4000000
  n_envs: 2
  seed: 0
  eval_freq: 200000
  eval_scenario: hover
  eval_seeds: [0]
  checkpoint_freq: 500000
notes: |
  Measured (seed 0; 2 env copies x 2 agents; niced on the core left by another training job):
  closed-loop hover RMSE per axis (m) by agent-steps (2 per env step) and training wall time
    200k  100 s  0.759 0.974 0.775   ep_rew -105
    400k  196 s  0.386 1.043 0.583   ep_rew  136
    600k  369 s  0.408 0.203 0.256   ep_rew  218   (agents/pretrained/marl_hover.zip)
    800k  555 s  0.451 0.371 0.304   ep_rew  278
    1.0M  673 s  0.348 0.448 0.443   ep_rew  318   (stopped here)
  The return was still rising; hover < 0.1 m was NOT reached in this budget. 0 hard-limit
  violations. Same PPO settings as ppo_shielded_hover.yaml (per agent 3 actions).
