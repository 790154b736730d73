# ppo_track (the shipped agents/pretrained/ppo_track.zip): DAgger of the env's expert (AT-DEA)
# through SlungLoad-v1's filtered command interface, collected in shielded envs
# (agents/imitation.py; PPO fine-tuning from it made it worse, see notes):
# python scripts/train_ppo.py --config configs/training/ppo_track.yaml --out runs/ppo_track
# No warm start: 8 rounds of 40k shielded env steps, 524 s (a rerun for the hard-limit
# counts: 570 s, identical weights). The pure-RL chain that this replaces is
# configs/training/ppo_track_stage3.yaml (79 min). Trained on this 2-core machine
# (2026-12-15, session 9). The bars of issue 11 are NOT all met: see notes.
algo: ppo
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 2.0
  episode_length_s: 20.0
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
  observation: formation_rates
  shield: true
  reward_weights:
    alive: 4.0
  command_rate: filtered      # the action low-passed (60 ms), its rate sent with the command
  command_filter_s: 0.06
ppo:
  learning_rate: 0.0001
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  target_kl: 0.01
  net_arch:
  - 256
  - 256
  log_std_init: -2.5
bc:
  rounds: 8
  steps_per_round: 40000
  collect_envs: 4
  beta: 0.7
  epochs: 15
  batch_size: 512
  hide_last_action: true       # the last action is the filter's state: a clone would copy it
  learning_rate: 0.001
train:
  total_timesteps: 1            # DAgger only: PPO fine-tuning from it made it worse (notes)
  n_envs: 4
  vec_env: dummy
  seed: 1
  eval_freq: 0
  checkpoint_freq: 0
notes: |
  STATUS: the best ppo_track found on its training distribution, and better than the stage 3
  it replaces on 5 of the 9 scripted scenarios (gust, figure8, heavy, gust-heavy,
  cable-mismatch; worse on staircase, hover, noise and rotor-loss). The bars of issue 11 are
  NOT all met (figure8). Held-out, evaluated once
  after the choice below (results/comparison, mean of seeds 0-2; python scripts/evaluate.py
  --compare ppo_track=ppo:agents/pretrained/ppo_track.zip --seeds 0 1 2 --out
  results/comparison --workers 2 --update, 276 s), RMSE x / y / z, the pure-RL stage 3 it
  replaces (configs/training/ppo_track_stage3.yaml) in brackets:
    staircase  0.044 / 0.025 / 0.034 m, 0 slack  (0.024 / 0.019 / 0.034)  bar <= 0.05: met
    hover      0.073 / 0.047 / 0.050 m, 0 slack  (0.051 / 0.051 / 0.056)  no termination: met
    gust       0.123 / 0.085 / 0.097 m, 0 slack  (0.246 / 0.176 / 0.113)  bar <= 0.15: met
    figure8    0.197 / 0.215 / 0.271 m, 0 slack  (3.04 / 2.98 / 0.86, 111 slack)
               bar <= 0.10: missed by 2-2.7x; no termination or slack: met
    heavy 0.047 / 0.062 / 0.217 (0.302 / 0.186 / 0.484), gust-heavy 0.191 / 0.124 / 0.371
    (0.757 / 0.383 / 0.621), noise 0.039 / 0.022 / 0.031 (0.020 / 0.016 / 0.036),
    cable-mismatch 0.267 / 0.216 / 0.318 with 21 slack events (1.57 / 3.67 / 1.12, 45
    slack); rotor-loss 58.8 / 20.3 / 3.4 m, 183 slack (11.4 / 9.7 / 1.5): it leaves the
    bound. Its training draws keep both rotors at 95-100 %; rotor-loss flies 85 %.
  Why this interface (measured with python scripts/expert_ceiling.py --config THIS or the
  stage-3 config, AT-DEA's own command sent as the action, feed-forward mode, 2 N per unit,
  shielded, seed 0): with command_rate reference (stage 3's) AT-DEA flies figure8 at
  0.141 / 0.109 / 0.089 m (25 % of the steps clipped: an oscillation grows after 13 s);
  with finite_difference 0.018 / 0.017 / 0.020; with its own rate (action) 0.006 / 0.011 /
  0.007; through this filter (60 ms) 0.008 / 0.011 / 0.008 m. gust: 0.062 / 0.068 / 0.067
  (reference), 0.063 / 0.067 / 0.069 (filter). Training distribution (4 episodes): 0.02-0.09
  m per axis with either.
  DAgger curve on this config's training distribution (wall = collection and fitting, with
  another training sharing the 2 cores; validation = mean of 4 episodes' RMS, env seeds
  1000-1003; "12 ep" = pooled RMS of 12 episodes, env seeds 1000-1011, tracking_curve.fly):
    round  expert p  samples  bc_mse   validation  12 ep (crashed)  wall
      0     1.0       40k     0.00029   0.168 m    0.278 m (1)       69 s
      1     0.7       80k     0.00022   0.144      0.137 (0)        131 s
      2     0.49     120k     0.00025   0.128      0.132 (0)        173 s
      3     0.34     160k     0.00025   0.132      0.132 (0)        259 s
      4     0.24     200k     0.00037   0.267      0.255 (0)        330 s
      5     0.17     240k     0.00047   0.148      0.136 (0)        389 s
      6     0.12     280k     0.00054   0.142      0.123 (0)        460 s
      7     0.08     320k     0.00062   0.136      0.121 (0)        524 s  <- shipped
  Safety: 320,000 shielded env steps collected, 0 hard-limit violations of the applied
  command, 0 shield fallbacks, 0 corrections (agents/pretrained/ppo_track_summary.json).
  Choice rule (fixed before looking): the lowest 12-episode RMSE with 0 crashed, over every
  candidate below, on that distribution (stage 3's, in its own interface for stage 3):
    stage 3 as shipped in session 8 (reference rate)                    0.143 m
    stage 3 through this filter, zero-shot / continued with PPO 600k    0.160 / 0.147 m
    a first DAgger run ([128, 128], 6 rounds of 30k, beta 0.5): rounds
      0-5 0.412 (2 crashed) / 0.236 / 0.126 / 0.184 / 0.137 / 0.132 m
    that run's round 5 + 600k steps of PPO (critic warm-up 60k, lr 3e-5):
      0.237 / 0.310 / 0.292 m at 200k / 400k / 600k (the return fell too)
    this run's rounds (table above); best: round 7, 0.121 m.
  Pure RL on the same interface and budget (the first DAgger run's config with --no-bc, PPO
  from a random network): 0.936 / 0.973 / 0.956 m at 200k / 400k / 606k steps (201 / 429 /
  651 s), 12 of 12 episodes crashed at every checkpoint.
  Tried and dropped (this session; diagnostics on training distributions):
  - This config on the shipped randomisation ranges (mass 0.25-0.5 kg, one rotor at 75-100 %,
    wind <= 2 m/s, gusts <= 1.5 m/s, cables +-6 %; noise <= 1x): AT-DEA itself crashed in 8
    of its 15 round-0 episodes (ground contact 6, tilt 2); validation 0.778 / 0.605 /
    0.617 m after rounds 0-2: stopped.
  - DAgger from stage 3 itself (its weights and statistics kept, reference rate): validation
    1.72 / 1.08 m after rounds 0 / 1 (3 and 4 of 4 crashed), bc_mse rising 0.025 -> 0.094.
    The labels come from an AT-DEA that runs in the shadow of the learner: its extension
    state (mu, dmu) integrates its own commands, not the ones flown.
  - Re-syncing that state to the flown command each cycle (mu = q.u + m L |w|^2) breaks
    AT-DEA itself: 4 of 4 fast Lissajous episodes crashed, 1 of 4 with the dmu dt advance
    added (the others 0.13-0.67 m in x), and figure8 left the bound at 7.5 s / 9.2 s.
  - Stage 3 with a 3 s leaky integral of the payload error fed through its own position
    gain, zero-shot on windy waypoints (wind 1-2 m/s, gusts 1-1.5, 8 episodes): 0.358 m
    without, 0.340 / 0.468 / 1.161 m (7 crashed) at gains 0.5 / 1 / 2 per s.
  - An EMA (0.5) on stage 3's actions on fast Lissajous (periods 3-5 s): 0.322 against
    0.320 m; the shield never corrected by more than 5 N there, shielded = unshielded.
  - command_rate finite_difference for stage 3: 0.368 m zero-shot on its distribution, and
    400k steps of PPO in it crashed most training episodes (length ~850 of 4000 steps).
