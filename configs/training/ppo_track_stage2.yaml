# ppo_track, stage 2: shielded PPO on SlungLoad-v1 (feed-forward actions, formation-relative
# observation) continued from stage 1's 800k-step checkpoint on a Lissajous-heavy reference mix
# with 20 s episodes and milder wind (configs/training/ppo_track_stage1.yaml first):
# python scripts/train_ppo.py --config configs/training/ppo_track_stage2.yaml --out runs/ppo_track_stage2
# Trained on this 2-core machine (2026-12-15, session 6), shipped as ppo_track until stage 3
# (configs/training/ppo_track_stage3.yaml) replaced it; its 400k-step result (total_timesteps) is
# stage 3's start. The notes below are that session's.
algo: ppo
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
  init_from: runs/ppo_track_stage1/checkpoints/model_800000_steps.zip
  learning_rate: 1.0e-4
  target_kl: 0.01
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch: [64, 64]
train:
  total_timesteps: 400000      # the shipped model (constant lr: the run's 400k checkpoint)
  n_envs: 4
  vec_env: dummy
  seed: 1
  eval_freq: 200000
  eval_scenario: figure8       # held-out: recorded for the curve only, never selected on
  eval_seeds: [0]
  checkpoint_freq: 200000
notes: |
  STATUS: better than every earlier ppo_track by one to two orders of magnitude, but the bars
  of issue 11 are NOT met. Held-out (python scripts/evaluate.py --controller
  ppo:agents/pretrained/ppo_track.zip --scenario S --seed 0), RMSE x / y / z:
    staircase  0.0319 / 0.0241 / 0.0588 m, 0 slack   (bar <= 0.05: z misses by 0.009 m)
    figure8    0.833 / 2.238 / 0.411 m, 12 slack     (bar <= 0.10: missed)
    hover      0.0454 / 0.0536 / 0.0621 m, 0 slack, no termination (met)
  (The BC/DAgger ppo_track it replaces, configs/training/ppo_track_bc.yaml: staircase 7.1 /
  5.4 / 23.7 m, figure8 5.0 / 4.5 / 8.7 m. Gust and seeds 0-2: results/comparison.)
  The chain, each stage started from the previous one's weights (agents/warm_start.py):
    hover      configs/training/ppo_shielded_hover.yaml, 1.1M steps, 570 s (shipped as
               agents/pretrained/ppo_shielded_hover.zip)
    stage 1    configs/training/ppo_track_stage1.yaml, 800k steps, 1,458 s
    stage 2    this config, 400k steps, 577 s
    total      2,605 s = 43 min of training (<= 90 min), two trainings sharing the 2 cores.
  Checkpoint chosen on the training distribution of this config (python
  scripts/tracking_curve.py --config configs/training/ppo_track_stage2.yaml --run runs/ppo_track_stage2
  --episodes 6; stage 1: --run runs/ppo_track_stage1 --steps 400000 600000; the hover
  policy: this config with init_from ppo_shielded_hover, --steps 0), RMS true payload error
  over 6 episodes (env seeds 1000-1005, 20 s), crashes:
    hover policy     0.764 m, 2 crashed   (feed-forward alone: 1.007 m, 6 crashed)
    stage 1, 400k    0.767 m, 2 crashed
    stage 1, 600k    0.749 m, 2 crashed
    stage 1, 800k    0.736 m, 2 crashed   (= stage 2 at 0)
    stage 2, 200k    0.688 m, 2 crashed
    stage 2, 400k    0.670 m, 2 crashed   <- shipped
    stage 2, 600k    0.710 m, 2 crashed
    stage 2, 800k    0.711 m, 2 crashed   (the run was stopped after this checkpoint)
  The three Lissajous episodes stay at 0.9-1.2 m; the waypoint and hover ones at 0.13-0.56 m.
  Held-out figure8 during training (recorded, never selected on), x / y / z m by steps and
  wall time: stage 1 5.73 / 6.17 / 0.43 at 200k (342 s), 0.42 / 0.80 / 0.30 at 400k (764 s),
  1.73 / 1.72 / 0.62 at 600k, 1.96 / 2.54 / 1.16 at 800k (1,458 s); stage 2 2.09 / 2.44 / 0.57
  at 200k (373 s), 0.83 / 2.24 / 0.41 at 400k (577 s), 2.74 / 20.6 / 9.0 at 600k, 9.5 / 2.9 /
  0.8 at 800k.
  0 hard-limit violations of the applied command in both stages (1.2M shielded steps).
  Why stage 1 is set this way (all measured, docs/agents.md "Tracking policies from a hover
  warm start"): from-scratch PPO did not learn the task (episodes stalled at ~1,050 of 2,000
  steps); the hover policy, unchanged, flies the staircase at 0.028 / 0.038 / 0.041 m on the
  formation-relative observation (0.128 / 0.103 / 0.088 m on the absolute one); adapting
  the observation statistics rescaled the copied inputs (return -33 % in 100k steps with the
  weights frozen), so they are kept fixed. Stage 2 (20 s episodes, Lissajous 0.6 of the
  draws, wind <= 1 m/s, gusts <= 0.5 m/s): on stage 1's distribution the Lissajous episodes
  were the worst (0.9-1.2 m) and the gusts made the return noisy.
  What the curves suggest: the warm start carries hover and rest-to-rest moves; no stage
  learnt the fast Lissajous regime, where the hover policy itself leaves the bound
  (scripts/hover_policy_on_tracking.py). The staircase z error (0.059 m) is larger than the
  warm start's (0.041 m): fine-tuning on the Lissajous-heavy mix traded some of it.
