# marl_track, stage 2: per-vehicle shielded PPO (one shared policy) on the SlungLoad-v1
# PettingZoo env, continued from stage 1's 1.2M-agent-step checkpoint on a Lissajous-heavy
# reference mix with 20 s episodes and milder wind (configs/training/marl_track_stage1.yaml first):
# python scripts/train_marl.py --config configs/training/marl_track_stage2.yaml --out runs/marl_track_stage2
# Trained on this 2-core machine (2026-12-15, session 6), shipped as marl_track until stage 3
# (configs/training/marl_track_stage3.yaml) replaced it; its 400k result (total_timesteps) is
# stage 3's start. The notes below are that session's.
algo: marl
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 2.0
  episode_length_s: 20.0
  tracking: {weights: {waypoints: 0.3, lissajous: 0.6, hover: 0.1}}
  domain_randomization: {payload_mass_kg: [0.30, 0.36], rotor_efficiency: [0.95, 1.0], noise_scale: [0.0, 0.5], wind_speed_m_s: [0.0, 1.0], gust_std_m_s: [0.0, 0.5]}
  command_rate: reference
  observation: formation
  shield: true
  reward_weights: {alive: 4.0}
ppo:
  init_from: runs/marl_track_stage1/checkpoints/model_1200000_steps.zip
  learning_rate: 1.0e-4
  target_kl: 0.01
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch: [64, 64]
train:
  total_timesteps: 400000      # agent-steps; the shipped model (constant lr: the run's 400k checkpoint)
  n_envs: 2
  vec_env: dummy
  seed: 1
  eval_freq: 200000
  eval_scenario: figure8       # held-out: recorded for the curve only, never selected on
  eval_seeds: [0]
  checkpoint_freq: 200000
notes: |
  STATUS: marl_track meets the staircase bar and misses the figure-eight bar by far.
  Held-out (python scripts/evaluate.py --controller marl:agents/pretrained/marl_track.zip
  --scenario S --seed 0; deterministic scenarios), RMSE x / y / z:
    staircase  0.0486 / 0.0596 / 0.0311 m   (bar <= 0.08: met)
    figure8    14.60 / 34.11 / 0.90 m        (bar <= 0.15: missed; it leaves the 3 m bound)
    hover      0.0439 / 0.0547 / 0.0428 m
  The chain, each stage started from the previous one's weights (agents/warm_start.py):
    hover      configs/training/marl_hover.yaml, 3.0M agent-steps, 1,299 s (shipped as
               agents/pretrained/marl_hover.zip)
    stage 1    configs/training/marl_track_stage1.yaml, 1.2M agent-steps, 1,531 s
    stage 2    this config, 400k agent-steps, 375 s
    total      3,205 s = 53 min of training (<= 90 min), two trainings sharing the 2 cores.
  Checkpoint chosen on the training distribution of this config (python
  scripts/tracking_curve.py --config configs/training/marl_track_stage2.yaml --run runs/marl_track_stage2
  --episodes 6; stage 1's checkpoints with --run runs/marl_track_stage1 --steps ...), RMS
  true payload error over 6 episodes (env seeds 1000-1005, 20 s), crashes:
    stage 1, 800k   0.741 m, 2 crashed
    stage 1, 1.2M   0.714 m, 1 crashed   (= stage 2 at 0)
    stage 2, 200k   0.732 m, 1 crashed
    stage 2, 400k   0.679 m, 0 crashed   <- shipped
  The three Lissajous episodes of the six stay at 0.83-1.0 m; the waypoint and hover ones
  at 0.15-0.32 m. Held-out figure8 during training (recorded, never selected on), by
  agent-steps and wall time: stage 1 2.5 / 5.0 / 1.0 m at 200k (225 s), 1.9 / 3.4 / 1.5 m
  at 800k (1,062 s), 10.2 / 4.3 / 1.9 m at 1.2M (1,531 s); stage 2 9.3 / 5.1 / 1.1 m at
  200k, 14.6 / 34.1 / 0.9 m at 400k.
  0 hard-limit violations of the applied command in both stages (1.6M shielded agent-steps).
  Why stage 2 differs from stage 1 (20 s episodes, Lissajous 0.6 of the draws, wind <= 1
  m/s, gusts <= 0.5 m/s): on stage 1's distribution the Lissajous episodes were the worst
  (0.9-1.2 m) and the gusts made the return noisy; the 10 s episodes gave 4-7 s at full
  speed after the 3-6 s ramp. The run was stopped at 560k agent-steps to free a core; its
  config is constant-lr, so total_timesteps 400000 reproduces the 400k checkpoint.
  What the curves suggest: the warm start carries hover and rest-to-rest moves, but no
  stage learnt the fast Lissajous regime, where the hover policy itself leaves the bound
  (scripts/hover_policy_on_tracking.py, docs/agents.md); more samples of that regime, or a
  formation reference that includes the cables' swing, are the next things to try.
