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
  rounds: 8
  steps_per_round: 40000
  collect_envs: 4
  beta: 0.7
  epochs: 15
  batch_size: 512
  learning_rate: 0.001
  critic_warmup_steps: 0
  hide_last_action: true
lagrangian: null
notes: "STATUS: the best ppo_track found on its training distribution, and better\
  \ than the stage 3\nit replaces on 5 of the 9 scripted scenarios (gust, figure8,\
  \ heavy, gust-heavy,\ncable-mismatch; worse on staircase, hover, noise and rotor-loss).\
  \ The bars of issue 11 are\nNOT all met (figure8). Held-out, evaluated once\nafter\
  \ the choice below (results/comparison, mean of seeds 0-2; python scripts/evaluate.py\n\
  --compare ppo_track=ppo:agents/pretrained/ppo_track.zip --seeds 0 1 2 --out\nresults/comparison\
  \ --workers 2 --update, 276 s), RMSE x / y / z, the pure-RL stage 3 it\nreplaces\
  \ (configs/training/ppo_track_stage3.yaml) in brackets:\n  staircase  0.044 / 0.025\
  \ / 0.034 m, 0 slack  (0.024 / 0.019 / 0.034)  bar <= 0.05: met\n  hover      0.073\
  \ / 0.047 / 0.050 m, 0 slack  (0.051 / 0.051 / 0.056)  no termination: met\n  gust\
  \       0.123 / 0.085 / 0.097 m, 0 slack  (0.246 / 0.176 / 0.113)  bar <= 0.15:\
  \ met\n  figure8    0.197 / 0.215 / 0.271 m, 0 slack  (3.04 / 2.98 / 0.86, 111 slack)\n\
  \             bar <= 0.10: missed by 2-2.7x; no termination or slack: met\n  heavy\
  \ 0.047 / 0.062 / 0.217 (0.302 / 0.186 / 0.484), gust-heavy 0.191 / 0.124 / 0.371\n\
  \  (0.757 / 0.383 / 0.621), noise 0.039 / 0.022 / 0.031 (0.020 / 0.016 / 0.036),\n\
  \  cable-mismatch 0.267 / 0.216 / 0.318 with 21 slack events (1.57 / 3.67 / 1.12,\
  \ 45\n  slack); rotor-loss 58.8 / 20.3 / 3.4 m, 183 slack (11.4 / 9.7 / 1.5): it\
  \ leaves the\n  bound. Its training draws keep both rotors at 95-100 %; rotor-loss\
  \ flies 85 %.\nWhy this interface (measured with python scripts/expert_ceiling.py\
  \ --config THIS or the\nstage-3 config, AT-DEA's own command sent as the action,\
  \ feed-forward mode, 2 N per unit,\nshielded, seed 0): with command_rate reference\
  \ (stage 3's) AT-DEA flies figure8 at\n0.141 / 0.109 / 0.089 m (25 % of the steps\
  \ clipped: an oscillation grows after 13 s);\nwith finite_difference 0.018 / 0.017\
  \ / 0.020; with its own rate (action) 0.006 / 0.011 /\n0.007; through this filter\
  \ (60 ms) 0.008 / 0.011 / 0.008 m. gust: 0.062 / 0.068 / 0.067\n(reference), 0.063\
  \ / 0.067 / 0.069 (filter). Training distribution (4 episodes): 0.02-0.09\nm per\
  \ axis with either.\nDAgger curve on this config's training distribution (wall =\
  \ collection and fitting, with\nanother training sharing the 2 cores; validation\
  \ = mean of 4 episodes' RMS, env seeds\n1000-1003; \"12 ep\" = pooled RMS of 12\
  \ episodes, env seeds 1000-1011, tracking_curve.fly):\n  round  expert p  samples\
  \  bc_mse   validation  12 ep (crashed)  wall\n    0     1.0       40k     0.00029\
  \   0.168 m    0.278 m (1)       69 s\n    1     0.7       80k     0.00022   0.144\
  \      0.137 (0)        131 s\n    2     0.49     120k     0.00025   0.128     \
  \ 0.132 (0)        173 s\n    3     0.34     160k     0.00025   0.132      0.132\
  \ (0)        259 s\n    4     0.24     200k     0.00037   0.267      0.255 (0) \
  \       330 s\n    5     0.17     240k     0.00047   0.148      0.136 (0)      \
  \  389 s\n    6     0.12     280k     0.00054   0.142      0.123 (0)        460\
  \ s\n    7     0.08     320k     0.00062   0.136      0.121 (0)        524 s  <-\
  \ shipped\nSafety: 320,000 shielded env steps collected, 0 hard-limit violations\
  \ of the applied\ncommand, 0 shield fallbacks, 0 corrections (agents/pretrained/ppo_track_summary.json).\n\
  Choice rule (fixed before looking): the lowest 12-episode RMSE with 0 crashed, over\
  \ every\ncandidate below, on that distribution (stage 3's, in its own interface\
  \ for stage 3):\n  stage 3 as shipped in session 8 (reference rate)            \
  \        0.143 m\n  stage 3 through this filter, zero-shot / continued with PPO\
  \ 600k    0.160 / 0.147 m\n  a first DAgger run ([128, 128], 6 rounds of 30k, beta\
  \ 0.5): rounds\n    0-5 0.412 (2 crashed) / 0.236 / 0.126 / 0.184 / 0.137 / 0.132\
  \ m\n  that run's round 5 + 600k steps of PPO (critic warm-up 60k, lr 3e-5):\n \
  \   0.237 / 0.310 / 0.292 m at 200k / 400k / 600k (the return fell too)\n  this\
  \ run's rounds (table above); best: round 7, 0.121 m.\nPure RL on the same interface\
  \ and budget (the first DAgger run's config with --no-bc, PPO\nfrom a random network):\
  \ 0.936 / 0.973 / 0.956 m at 200k / 400k / 606k steps (201 / 429 /\n651 s), 12 of\
  \ 12 episodes crashed at every checkpoint.\nTried and dropped (this session; diagnostics\
  \ on training distributions):\n- This config on the shipped randomisation ranges\
  \ (mass 0.25-0.5 kg, one rotor at 75-100 %,\n  wind <= 2 m/s, gusts <= 1.5 m/s,\
  \ cables +-6 %; noise <= 1x): AT-DEA itself crashed in 8\n  of its 15 round-0 episodes\
  \ (ground contact 6, tilt 2); validation 0.778 / 0.605 /\n  0.617 m after rounds\
  \ 0-2: stopped.\n- DAgger from stage 3 itself (its weights and statistics kept,\
  \ reference rate): validation\n  1.72 / 1.08 m after rounds 0 / 1 (3 and 4 of 4\
  \ crashed), bc_mse rising 0.025 -> 0.094.\n  The labels come from an AT-DEA that\
  \ runs in the shadow of the learner: its extension\n  state (mu, dmu) integrates\
  \ its own commands, not the ones flown.\n- Re-syncing that state to the flown command\
  \ each cycle (mu = q.u + m L |w|^2) breaks\n  AT-DEA itself: 4 of 4 fast Lissajous\
  \ episodes crashed, 1 of 4 with the dmu dt advance\n  added (the others 0.13-0.67\
  \ m in x), and figure8 left the bound at 7.5 s / 9.2 s.\n- Stage 3 with a 3 s leaky\
  \ integral of the payload error fed through its own position\n  gain, zero-shot\
  \ on windy waypoints (wind 1-2 m/s, gusts 1-1.5, 8 episodes): 0.358 m\n  without,\
  \ 0.340 / 0.468 / 1.161 m (7 crashed) at gains 0.5 / 1 / 2 per s.\n- An EMA (0.5)\
  \ on stage 3's actions on fast Lissajous (periods 3-5 s): 0.322 against\n  0.320\
  \ m; the shield never corrected by more than 5 N there, shielded = unshielded.\n\
  - command_rate finite_difference for stage 3: 0.368 m zero-shot on its distribution,\
  \ and\n  400k steps of PPO in it crashed most training episodes (length ~850 of\
  \ 4000 steps).\n"
