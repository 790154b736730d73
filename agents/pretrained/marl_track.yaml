algo: marl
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
  init_from: runs/marl_track_stage1/checkpoints/model_1200000_steps.zip
  critic_warmup_steps: 0
train:
  total_timesteps: 400000
  n_envs: 2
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
notes: "STATUS: marl_track meets the staircase bar and misses the figure-eight bar\
  \ by far.\nHeld-out (python scripts/evaluate.py --controller marl:agents/pretrained/marl_track.zip\n\
  --scenario S --seed 0; deterministic scenarios), RMSE x / y / z:\n  staircase  0.0486\
  \ / 0.0596 / 0.0311 m   (bar <= 0.08: met)\n  figure8    14.60 / 34.11 / 0.90 m\
  \        (bar <= 0.15: missed; it leaves the 3 m bound)\n  hover      0.0439 / 0.0547\
  \ / 0.0428 m\nThe chain, each stage started from the previous one's weights (agents/warm_start.py):\n\
  \  hover      configs/training/marl_hover.yaml, 3.0M agent-steps, 1,299 s (shipped\
  \ as\n             agents/pretrained/marl_hover.zip)\n  stage 1    configs/training/marl_track_stage1.yaml,\
  \ 1.2M agent-steps, 1,531 s\n  stage 2    this config, 400k agent-steps, 375 s\n\
  \  total      3,205 s = 53 min of training (<= 90 min), two trainings sharing the\
  \ 2 cores.\nCheckpoint chosen on the training distribution of this config (python\n\
  scripts/tracking_curve.py --config configs/training/marl_track.yaml --run runs/marl_track\n\
  --episodes 6; stage 1's checkpoints with --run runs/marl_track_stage1 --steps ...),\
  \ RMS\ntrue payload error over 6 episodes (env seeds 1000-1005, 20 s), crashes:\n\
  \  stage 1, 800k   0.741 m, 2 crashed\n  stage 1, 1.2M   0.714 m, 1 crashed   (=\
  \ stage 2 at 0)\n  stage 2, 200k   0.732 m, 1 crashed\n  stage 2, 400k   0.679 m,\
  \ 0 crashed   <- shipped\nThe three Lissajous episodes of the six stay at 0.83-1.0\
  \ m; the waypoint and hover ones\nat 0.15-0.32 m. Held-out figure8 during training\
  \ (recorded, never selected on), by\nagent-steps and wall time: stage 1 2.5 / 5.0\
  \ / 1.0 m at 200k (225 s), 1.9 / 3.4 / 1.5 m\nat 800k (1,062 s), 10.2 / 4.3 / 1.9\
  \ m at 1.2M (1,531 s); stage 2 9.3 / 5.1 / 1.1 m at\n200k, 14.6 / 34.1 / 0.9 m at\
  \ 400k.\n0 hard-limit violations of the applied command in both stages (1.6M shielded\
  \ agent-steps).\nWhy stage 2 differs from stage 1 (20 s episodes, Lissajous 0.6\
  \ of the draws, wind <= 1\nm/s, gusts <= 0.5 m/s): on stage 1's distribution the\
  \ Lissajous episodes were the worst\n(0.9-1.2 m) and the gusts made the return noisy;\
  \ the 10 s episodes gave 4-7 s at full\nspeed after the 3-6 s ramp. The run was\
  \ stopped at 560k agent-steps to free a core; its\nconfig is constant-lr, so total_timesteps\
  \ 400000 reproduces the 400k checkpoint.\nWhat the curves suggest: the warm start\
  \ carries hover and rest-to-rest moves, but no\nstage learnt the fast Lissajous\
  \ regime, where the hover policy itself leaves the bound\n(scripts/hover_policy_on_tracking.py,\
  \ docs/agents.md); more samples of that regime, or a\nformation reference that includes\
  \ the cables' swing, are the next things to try.\n"
