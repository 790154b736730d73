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
  Resumed from the 1.0M checkpoint (python scripts/train_marl.py --out runs/marl_a --resume
  runs/marl_a/checkpoints/model_1000000_steps.zip --timesteps 3000000), machine otherwise idle:
    1.2M   756 s  0.145 0.134 0.289   ep_rew 330
    1.4M   830 s  0.247 0.938 0.518   ep_rew 314
    1.6M   915 s  0.111 0.164 0.344   ep_rew 345
    1.8M   987 s  0.106 0.149 0.342   ep_rew 392
    2.0M  1059 s  0.084 0.103 0.396   ep_rew 389
    2.2M  1136 s  0.076 0.125 0.462   ep_rew 406
    2.4M  1221 s  0.122 0.140 0.270   ep_rew 407
    2.6M  1311 s  0.090 0.101 0.491   ep_rew 322
    2.8M  1397 s  0.062 0.126 0.312   ep_rew 398
    3.0M  1477 s  0.071 0.141 0.348   ep_rew 339
  x and y come down to ~0.07-0.14 m but z stalls at 0.27-0.49 m: hover < 0.1 m was NOT
  reached in 3.0M agent-steps (25 min); the shipped marl_hover.zip is the 600k model. 0 hard-limit
  violations. Same PPO settings as ppo_shielded_hover.yaml (per agent 3 actions).
