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
  error_integral: true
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
  mirror_equivariant: true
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
notes: "STATUS: meets every ppo_track bar of issue 11. Held-out, evaluated once after\
  \ the choice\nbelow (results/comparison, mean of seeds 0-2; python scripts/evaluate.py\
  \ --compare\nppo_track=ppo:agents/pretrained/ppo_track.zip --seeds 0 1 2 --out results/comparison\n\
  --workers 2 --update, 299 s beside a training), RMSE x / y / z, session 10's ppo_track\n\
  (no integral, a plain MLP actor) in brackets:\n  staircase  0.003 / 0.006 / 0.006\
  \ m  (0.021 / 0.022 / 0.034)  bar <= 0.05: met\n  figure8    0.029 / 0.013 / 0.010\
  \ m  (0.192 / 0.159 / 0.251)  bar <= 0.10: met\n  gust       0.075 / 0.083 / 0.092\
  \ m  (0.100 / 0.084 / 0.071)  bar <= 0.15: met\n  hover      0.046 / 0.047 / 0.048\
  \ m  (0.042 / 0.050 / 0.055)\n  no slack event and no termination on hover, staircase,\
  \ figure8: met\n  noise 0.003 / 0.005 / 0.005 (0.023 / 0.018 / 0.032), heavy 0.020\
  \ / 0.015 / 0.091\n  (0.120 / 0.056 / 0.303), gust-heavy 0.206 / 0.092 / 0.302 (0.179\
  \ / 0.115 / 0.382),\n  cable-mismatch 0.025 / 0.012 / 0.020 (0.571 / 0.336 / 0.531),\
  \ all without a slack event;\n  rotor-loss 22.3 / 4.2 / 1.1 m with 240 slack events:\
  \ it loses the load (session 10's\n  flew 0.206 / 0.100 / 0.596 without one). Rotor-loss's\
  \ 85 % rotor lies outside this\n  config's draws (95-100 %), and the choice below\
  \ looked at no rotor loss.\nWhat changed (session 11): env.error_integral appends\
  \ the integral of the payload\nposition error, which equals minus AT-DEA's own integral\
  \ state (the DEA's payload channels\nhave integral action): without it the expert's\
  \ command depends on a history the clone\ncannot see. The fit error stopped growing\
  \ with the data (bc_mse 0.0002 over all rounds,\nwas 0.00028 -> 0.00083) and the\
  \ rounds stopped jumping. ppo.mirror_equivariant makes the\nactor one per-vehicle\
  \ network on both mirrored views (agents/mirror_policy.py).\nDAgger curve (bc_curve\
  \ in agents/pretrained/ppo_track_summary.json; wall = collection and\nfitting, other\
  \ trainings and evaluations sharing the 2 cores; validation = mean of 4\nepisodes'\
  \ RMS on THIS config's distribution, env seeds 1000-1003):\n  round    0     1 \
  \    2     3     4     5     6     7     8     9\n  samples 40k   80k  120k  160k\
  \  200k  240k  280k  320k  360k  400k\n  valid. 0.110 0.097 0.096 0.093 0.093 0.092\
  \ 0.093 0.094 0.093 0.092 m  <- 9 shipped\n  wall s  104   199   280   372   474\
  \   591   715   847   997  1161\nSafety: 400,000 shielded env steps collected, 0\
  \ hard-limit violations of the applied\ncommand, 0 shield fallbacks, 0 corrections.\n\
  Choice rule (fixed before any candidate was flown): every run's three rounds of\
  \ lowest\nvalidation, and session 10's shipped model, flown on three training-side\
  \ distributions,\n12 episodes each (pooled RMS, scripts/tracking_curve.py's fly,\
  \ each candidate through its\nown interface and observation): D1 = session 9's ppo_track\
  \ distribution (Lissajous\nperiods 3-12 s, weights 0.3 / 0.6 / 0.1, this config's\
  \ randomisation; env seeds\n1000-1011), D2 = the same with Lissajous draws only,\
  \ periods 3-6 s (2000-2011), D3 = D1\nwith wind up to 2 m/s and gusts up to 1.5\
  \ m/s (4000-4011); shipped: the lowest mean of\nthe three with 0 crashed. D1 / D2\
  \ / D3 (m):\n  AT-DEA's own command through the same interface (reference)  0.088\
  \ / 0.084 / 0.098\n  session 10's ppo_track                                    \
  \   0.113 / 0.118 / 0.127\n  THIS config: round 9 / 5 / 4       0.089 / 0.087 /\
  \ 0.104, 0.089 / 0.088 / 0.106,\n                                     0.089 / 0.090\
  \ / 0.110                 <- 9 shipped\n  - mirror_equivariant (plain MLP actor,\
  \ error_integral; 809 s):\n    round 8 / 6 / 4                  0.091 / 0.089 /\
  \ 0.101, 0.091 / 0.090 / 0.103,\n                                     0.091 / 0.093\
  \ / 0.118\n  mirror_equivariant without error_integral, wind <= 2 m/s and gusts\
  \ <= 1.5 m/s in the\n  draws (bc_mse grew to 0.003; rounds jumped 0.15-0.70 m):\n\
  \    Lissajous 3-8 s at 0.65, 10 rounds, 1,283 s: round 4 / 3 / 7  0.128 / 0.127\
  \ / 0.149,\n      0.126 / 0.136 / 0.159, 0.177 / 0.140 / 0.323 (1 crashed)\n   \
  \ weights 0.3 / 0.6 / 0.1, 8 rounds, 934 s:   round 3 / 7 / 6  0.116 / 0.125 / 0.138,\n\
  \      0.169 / 0.191 / 0.219, 0.193 / 0.217 / 0.220\nThe shipped round and the plain-MLP\
  \ run's best differ by 0.3 % on the mean: the integral\nmade the difference, the\
  \ mirror-equivariant actor hardly any on this rule.\nSession 10's results on this\
  \ config's earlier versions, the pure-RL and BC+PPO runs and\nwhat was tried and\
  \ dropped are in agents/pretrained/ppo_track_summary.json (\"previous\")\nand in\
  \ docs/agents.md.\n"
