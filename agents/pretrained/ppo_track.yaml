algo: ppo
env:
  env_id: SlungLoad-v1
  scenario: hover
  action_mode: feedforward
  thrust_scale_n: 2.0
  residual_scale_n: 2.0
  base_controller: null
  episode_length_s: 20.0
  randomization: null
  reward_weights:
    alive: 4.0
  shield: true
  shield_penalty_per_n: 0.0
  tracking:
    weights:
      waypoints: 0.3
      lissajous: 0.6
      hover: 0.1
  domain_randomization:
    payload_mass_kg:
    - 0.3
    - 0.36
    rotor_efficiency:
    - 0.95
    - 1.0
    noise_scale:
    - 0.0
    - 0.5
    wind_speed_m_s:
    - 0.0
    - 1.0
    gust_std_m_s:
    - 0.0
    - 0.5
  expert: false
  command_rate: reference
  rate_scale_n_s: 40.0
  observation: formation
ppo:
  learning_rate: 0.0001
  lr_schedule: constant
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: 0.01
  net_arch:
  - 64
  - 64
  activation: tanh
  log_std_init: -0.5
  use_sde: false
  sde_sample_freq: -1
  zero_init_action: false
  init_from: runs/ppo_track_stage1/checkpoints/model_800000_steps.zip
  critic_warmup_steps: 0
train:
  total_timesteps: 400000
  n_envs: 4
  vec_env: dummy
  seed: 1
  normalize_obs: true
  normalize_reward: true
  clip_obs: 10.0
  eval_freq: 200000
  eval_scenario: figure8
  eval_seeds:
  - 0
  checkpoint_freq: 200000
  device: cpu
bc: null
lagrangian: null
notes: "STATUS: better than every earlier ppo_track by one to two orders of magnitude,\
  \ but the bars\nof issue 11 are NOT met. Held-out (python scripts/evaluate.py --controller\n\
  ppo:agents/pretrained/ppo_track.zip --scenario S --seed 0), RMSE x / y / z:\n  staircase\
  \  0.0319 / 0.0241 / 0.0588 m, 0 slack   (bar <= 0.05: z misses by 0.009 m)\n  figure8\
  \    0.833 / 2.238 / 0.411 m, 12 slack     (bar <= 0.10: missed)\n  hover      0.0454\
  \ / 0.0536 / 0.0621 m, 0 slack, no termination (met)\n(The BC/DAgger ppo_track it\
  \ replaces, configs/training/ppo_track_bc.yaml: staircase 7.1 /\n5.4 / 23.7 m, figure8\
  \ 5.0 / 4.5 / 8.7 m. Gust and seeds 0-2: results/comparison.)\nThe chain, each stage\
  \ started from the previous one's weights (agents/warm_start.py):\n  hover     \
  \ configs/training/ppo_shielded_hover.yaml, 1.1M steps, 570 s (shipped as\n    \
  \         agents/pretrained/ppo_shielded_hover.zip)\n  stage 1    configs/training/ppo_track_stage1.yaml,\
  \ 800k steps, 1,458 s\n  stage 2    this config, 400k steps, 577 s\n  total    \
  \  2,605 s = 43 min of training (<= 90 min), two trainings sharing the 2 cores.\n\
  Checkpoint chosen on the training distribution of this config (python\nscripts/tracking_curve.py\
  \ --config configs/training/ppo_track.yaml --run runs/ppo_track\n--episodes 6; stage\
  \ 1: --run runs/ppo_track_stage1 --steps 400000 600000; the hover\npolicy: this\
  \ config with init_from ppo_shielded_hover, --steps 0), RMS true payload error\n\
  over 6 episodes (env seeds 1000-1005, 20 s), crashes:\n  hover policy     0.764\
  \ m, 2 crashed   (feed-forward alone: 1.007 m, 6 crashed)\n  stage 1, 400k    0.767\
  \ m, 2 crashed\n  stage 1, 600k    0.749 m, 2 crashed\n  stage 1, 800k    0.736\
  \ m, 2 crashed   (= stage 2 at 0)\n  stage 2, 200k    0.688 m, 2 crashed\n  stage\
  \ 2, 400k    0.670 m, 2 crashed   <- shipped\n  stage 2, 600k    0.710 m, 2 crashed\n\
  \  stage 2, 800k    0.711 m, 2 crashed   (the run was stopped after this checkpoint)\n\
  The three Lissajous episodes stay at 0.9-1.2 m; the waypoint and hover ones at 0.13-0.56\
  \ m.\nHeld-out figure8 during training (recorded, never selected on), x / y / z\
  \ m by steps and\nwall time: stage 1 5.73 / 6.17 / 0.43 at 200k (342 s), 0.42 /\
  \ 0.80 / 0.30 at 400k (764 s),\n1.73 / 1.72 / 0.62 at 600k, 1.96 / 2.54 / 1.16 at\
  \ 800k (1,458 s); stage 2 2.09 / 2.44 / 0.57\nat 200k (373 s), 0.83 / 2.24 / 0.41\
  \ at 400k (577 s), 2.74 / 20.6 / 9.0 at 600k, 9.5 / 2.9 /\n0.8 at 800k.\n0 hard-limit\
  \ violations of the applied command in both stages (1.2M shielded steps).\nWhy stage\
  \ 1 is set this way (all measured, docs/agents.md \"Tracking policies from a hover\n\
  warm start\"): from-scratch PPO did not learn the task (episodes stalled at ~1,050\
  \ of 2,000\nsteps); the hover policy, unchanged, flies the staircase at 0.028 /\
  \ 0.038 / 0.041 m on the\nformation-relative observation (0.128 / 0.103 / 0.088\
  \ m on the absolute one); adapting\nthe observation statistics rescaled the copied\
  \ inputs (return -33 % in 100k steps with the\nweights frozen), so they are kept\
  \ fixed. Stage 2 (20 s episodes, Lissajous 0.6 of the\ndraws, wind <= 1 m/s, gusts\
  \ <= 0.5 m/s): on stage 1's distribution the Lissajous episodes\nwere the worst\
  \ (0.9-1.2 m) and the gusts made the return noisy.\nWhat the curves suggest: the\
  \ warm start carries hover and rest-to-rest moves; no stage\nlearnt the fast Lissajous\
  \ regime, where the hover policy itself leaves the bound\n(scripts/hover_policy_on_tracking.py).\
  \ The staircase z error (0.059 m) is larger than the\nwarm start's (0.041 m): fine-tuning\
  \ on the Lissajous-heavy mix traded some of it.\n"
