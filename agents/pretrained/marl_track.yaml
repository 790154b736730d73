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
  command_rate: filtered
  rate_scale_n_s: 40.0
  command_filter_s: 0.06
  observation: formation_rates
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
  - 256
  - 256
  activation: tanh
  log_std_init: -2.5
  use_sde: false
  sde_sample_freq: -1
  zero_init_action: false
  init_from: null
  init_drop_inputs: []
  critic_warmup_steps: 0
train:
  total_timesteps: 1
  n_envs: 2
  vec_env: dummy
  seed: 1
  normalize_obs: true
  normalize_reward: true
  clip_obs: 10.0
  eval_freq: 0
  eval_scenario: hover
  eval_seeds:
  - 0
  checkpoint_freq: 0
  device: cpu
bc:
  rounds: 4
  steps_per_round: 40000
  collect_envs: 4
  beta: 0.7
  epochs: 15
  batch_size: 512
  learning_rate: 0.001
  critic_warmup_steps: 0
  hide_last_action: true
  cosine_lr: false
lagrangian: null
notes: "STATUS: meets both marl_track bars of issue 11 (staircase, figure8); worse\
  \ than the PPO\nchain it replaces under gusts and on rotor-loss. Held-out, evaluated\
  \ once after the choice\nbelow (results/comparison, mean of seeds 0-2; python scripts/evaluate.py\
  \ --compare\nmarl_track=marl:agents/pretrained/marl_track.zip --seeds 0 1 2 --out\
  \ results/comparison\n--workers 2 --update, 292 s), RMSE x / y / z, the PPO-chain\
  \ stage 3 it replaces\n(configs/training/marl_track_stage3.yaml) in brackets:\n\
  \  staircase  0.022 / 0.023 / 0.051 m, 0 slack  (0.013 / 0.067 / 0.043)  bar <=\
  \ 0.08: met\n  figure8    0.030 / 0.050 / 0.097 m, 0 slack  (1.67 / 2.71 / 0.48,\
  \ 51 slack)\n             bar <= 0.15: met\n  hover      0.045 / 0.049 / 0.060 m,\
  \ 0 slack  (0.041 / 0.056 / 0.068)\n  noise 0.024 / 0.016 / 0.034 (0.015 / 0.083\
  \ / 0.038), heavy 0.075 / 0.148 / 0.379\n  (0.019 / 0.157 / 0.682), cable-mismatch\
  \ 0.322 / 0.053 / 0.298, 0 slack (0.176 / 0.339 /\n  0.420);\n  gust 0.864 / 0.127\
  \ / 0.228 m (0.199 / 0.333 / 0.197): x drifts 0.43-1.63 m by seed;\n  gust-heavy\
  \ 4.05 / 0.24 / 1.36 m, 79 slack (0.347 / 0.550 / 1.063, 41 slack);\n  rotor-loss\
  \ 28.8 / 5.7 / 1.2 m, 177 slack (5.59 / 2.25 / 1.66, 225 slack).\n  The gust scenarios'\
  \ mean wind (1.58 m/s) and gusts (1.5 m/s) lie outside this config's\n  draws (<=\
  \ 1 m/s, <= 0.5 m/s), as rotor-loss's 85 % rotor does (95-100 %); the drift is\n\
  \  along x, the cables' plane, which the mirror flips between the two agents.\n\
  DAgger curve (bc_curve in agents/pretrained/marl_track_summary.json; samples = both\n\
  agents' views; validation = mean of 4 episodes' RMS, this distribution, env seeds\n\
  1000-1003; wall = collection and fitting, beside other jobs):\n  round    0    \
  \  1      2      3\n  samples 80k   160k   240k   320k\n  valid. 0.160  0.254  0.247\
  \  0.113 m  <- shipped\n  wall s   60    143    267    383\nRounds 4-7 of the same\
  \ run (rounds: 8) gave 0.202 / 0.130 / 0.116 / 0.122 m.\nSafety: 160,000 shielded\
  \ env steps collected, 0 hard-limit violations of the applied\ncommand, 0 shield\
  \ fallbacks, 0 corrections.\nChoice rule (fixed before looking; the same as ppo_track's,\
  \ configs/training/ppo_track.yaml):\nevery run's three rounds of lowest validation\
  \ and the shipped PPO-chain marl_track, flown\n12 episodes on each of D1 (session\
  \ 9's ppo_track distribution, env seeds 1000-1011) and D2\n(Lissajous only, periods\
  \ 3-6 s, env seeds 2000-2011); shipped: the lowest mean, 0 crashed.\nD1 / D2 (m):\n\
  \  PPO-chain marl_track (stage 3, reference rate)                     0.254 / 0.410\n\
  \  this config (rounds: 8): round 3 / 7 / 6       0.106 / 0.114, 0.110 / 0.122,\
  \ 0.113 / 0.125\n  ppo_track's session-10 distribution, 10 rounds, bc.cosine_lr:\
  \ round 4 / 9 / 6\n                                                 0.115 / 0.132,\
  \ 0.134 / 0.149, 0.154 / 0.141\n  the same without bc.cosine_lr: round 3 / 4 / 8\
  \  0.115 / 0.131, 0.124 / 0.135, 0.158 / 0.171\nThis config with rounds: 4 is the\
  \ first 4 rounds of that 8-round run: a rerun of this\nconfig (368 s) gave bit-identical\
  \ weights and normaliser to the shipped round 3.\nTraining wall time 383 s (bar\
  \ <= 90 min); the PPO chain took 74 min.\n"
