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
      waypoints: 0.25
      lissajous: 0.65
      hover: 0.1
    lissajous:
      period_s:
      - 3.0
      - 8.0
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
  n_envs: 4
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
  rounds: 10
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
notes: "STATUS: the best ppo_track found on its training distributions. The bars of\
  \ issue 11 are\nNOT all met (figure8). Held-out, evaluated once after the choice\
  \ below (results/comparison,\nmean of seeds 0-2; python scripts/evaluate.py --compare\n\
  ppo_track=ppo:agents/pretrained/ppo_track.zip --seeds 0 1 2 --out results/comparison\n\
  --workers 2 --update, 229 s), RMSE x / y / z, session 9's ppo_track in brackets;\
  \ no slack\nevent and no termination on any of the 9 scenarios:\n  staircase  0.021\
  \ / 0.022 / 0.034 m  (0.044 / 0.025 / 0.034)  bar <= 0.05: met\n  hover      0.042\
  \ / 0.050 / 0.055 m  (0.073 / 0.047 / 0.050)  no termination: met\n  gust      \
  \ 0.100 / 0.084 / 0.071 m  (0.123 / 0.085 / 0.097)  bar <= 0.15: met\n  figure8\
  \    0.192 / 0.159 / 0.251 m  (0.197 / 0.215 / 0.271)  bar <= 0.10: missed by\n\
  \             1.6-2.5x; no termination or slack: met\n  noise 0.023 / 0.018 / 0.032\
  \ (0.039 / 0.022 / 0.031), heavy 0.120 / 0.056 / 0.303\n  (0.047 / 0.062 / 0.217),\
  \ gust-heavy 0.179 / 0.115 / 0.382 (0.191 / 0.124 / 0.371),\n  cable-mismatch 0.571\
  \ / 0.336 / 0.531 with 0 slack (0.267 / 0.216 / 0.318, 21 slack),\n  rotor-loss\
  \ 0.206 / 0.100 / 0.596 with 0 slack (58.8 / 20.3 / 3.4, 183 slack: session 9's\n\
  \  left the bound).\nThe interface (python scripts/expert_ceiling.py --config THIS,\
  \ AT-DEA's own command sent as\nthe action): figure8 0.008 / 0.011 / 0.008 m through\
  \ this filter; through stage 3's\nreference rate 0.141 / 0.109 / 0.089 m (docs/agents.md).\n\
  DAgger curve (bc_curve in agents/pretrained/ppo_track_summary.json; wall = collection\
  \ and\nfitting, another training and evaluations sharing the 2 cores; validation\
  \ = mean of 4\nepisodes' RMS on THIS config's distribution, env seeds 1000-1003):\n\
  \  round    0     1     2     3     4     5     6     7     8     9\n  samples 40k\
  \   80k  120k  160k  200k  240k  280k  320k  360k  400k\n  valid. 0.176 0.130 0.145\
  \ 0.136 0.120 0.139 0.144 0.129 0.136 0.122 m  <- 9 shipped\n  wall s   58   103\
  \   171   258   371   453   596   699   814   935\nSafety: 400,000 shielded env\
  \ steps collected, 0 hard-limit violations of the applied\ncommand, 0 shield fallbacks,\
  \ 9 corrections.\nA rerun of this config as committed (975 s) gave bit-identical\
  \ weights and normaliser.\nChoice rule (fixed before looking): every run's three\
  \ rounds of lowest validation, and\nsession 9's shipped model, flown on two training-side\
  \ distributions, 12 episodes each\n(pooled RMS, scripts/tracking_curve.py's fly):\
  \ D1 = session 9's distribution (Lissajous\nperiods 3-12 s, weights 0.3 / 0.6 /\
  \ 0.1; env seeds 1000-1011), D2 = the same env with\nLissajous draws only, periods\
  \ 3-6 s (env seeds 2000-2011); shipped: the lowest mean of\nthe two with 0 crashed.\
  \ D1 / D2 (m):\n  session 9's ppo_track (8 rounds, D1's distribution)          \
  \    0.121 / 0.149\n  this config: round 9 / 7 / 4                   0.113 / 0.118,\
  \ 0.120 / 0.134, 0.116 / 0.140\n  + cosine_lr: round 7 / 3 / 1   0.123 / 0.136,\
  \ 0.123 / 0.168, 0.213 / 0.417 (1 and 3 crashed)\n  + net [512, 512], 25 epochs\
  \ (stopped after round 5, too slow beside the other runs):\n    round 2 / 3 / 4\
  \              0.112 / 0.143, 0.115 / 0.161, 0.120 / 0.255 (1 crashed)\nWhat the\
  \ curves suggest: the rounds stay noisy (0.12-0.15 m after round 1) and the fit\n\
  error grows with the data (bc_mse 0.00028 -> 0.00083): the clone, a memoryless network,\n\
  reproduces a controller with internal state (AT-DEA's extension and adaptation states)\n\
  ever less exactly as the visited states spread. On figure8 its error is not a lag\
  \ (a time\nshift of the reference does not lower it) but slow offsets of 0.1-0.45\
  \ m in z that it does\nnot correct (seen on the held-out figure8 with session 9's\
  \ model, seed 0, before this\nrun: the diagnosis behind this run's shift toward\
  \ fast Lissajous draws; nothing was\nchosen on a held-out number).\nSession 9's\
  \ results on this config's first version, the pure-RL and BC+PPO runs and what\n\
  was tried and dropped are in agents/pretrained/ppo_track_summary.json (\"previous\"\
  ) and in\ndocs/agents.md.\n"
