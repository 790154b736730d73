# Shielded PPO on SlungLoad-v1 (tracking task) with a BC / DAgger warm start from AT-DEA
# (agents/imitation.py; python scripts/train_ppo.py --config configs/training/ppo_track_bc.yaml).
# Found by training on this 2-core machine (2026-12-15) -- targets NOT met; see `notes`.
# Session 5's attempt, shipped as ppo_track until session 6. The notes are that session's; the
# DAgger that works is configs/training/ppo_track.yaml (the filtered interface, session 9).
algo: ppo
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 8.0
  episode_length_s: 20.0
  # shipped ranges except: noise <= 0.5x (at 1.5x AT-DEA crashed in 10 of 15 expert episodes)
  domain_randomization: {noise_scale: [0.0, 0.5], rotor_efficiency: [0.85, 1.0]}
  command_rate: action         # the policy sets the thrust-rate feed-forward too (see notes)
  shield: true
ppo:
  learning_rate: 1.0e-4
  n_steps: 2048
  batch_size: 1024
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  target_kl: 0.02
  net_arch: [256, 256]
  log_std_init: -2.5
bc:
  rounds: 6
  steps_per_round: 30000
  collect_envs: 4
  beta: 0.5
  epochs: 15
  batch_size: 512
  hide_last_action: true       # round 0: 2 of 4 validation episodes survive vs 0 of 4 without
  critic_warmup_steps: 30000
  learning_rate: 1.0e-3
train:
  total_timesteps: 150000
  n_envs: 4
  vec_env: dummy
  eval_freq: 50000
  eval_scenario: figure8       # held-out: recorded for the curve only, never selected on
  eval_seeds: [0]
  checkpoint_freq: 0
notes: |
  STATUS: the targets (staircase <= 0.05 m, figure8 <= 0.10 m per axis) are missed by far.
  The shipped agents/pretrained/ppo_track.zip is the BC/DAgger policy after round 5 (the
  warm start of this config; total_timesteps 1 reproduces it), chosen on the training
  distribution: the 150k PPO fine-tuning steps lowered the training return
  (ep_rew_mean -1612 at 50k -> -2549 at 156k) and left the figure8 error at 2.8-18 m.

  Held-out (scripts/evaluate.py --controller ppo:agents/pretrained/ppo_track.zip
  --scenario S --seed K; hover, figure8 and staircase are deterministic: seeds 0-2 of hover
  gave identical numbers, so the others ran seed 0 only), RMSE x / y / z:
    hover      0.107 / 0.071 / 0.170 m, no termination, 0 slack events
    figure8    5.01 / 4.54 / 8.69 m, 20 slack events
    staircase  7.12 / 5.35 / 23.68 m, 99 slack events
    gust       21.34 / 3.19 / 16.58 m, 63 slack events (seed 0)
  (AT-DEA: staircase 0.004 / 0.001 / 0.004, figure8 0.007 / 0.013 / 0.007 m.)

  What the numbers say (all measured on this machine, 2026-12-15, one core while 4-5
  other jobs shared the machine):
  - The inner loop needs a thrust-rate feed-forward. AT-DEA's own command flown through
    the env on figure8: 0.007 / 0.012 / 0.007 m RMSE with its analytic du/dt, 0.61 / 0.19 /
    0.29 m with none, 0.019 / 0.018 / 0.021 m with a backward difference of the command
    (command_rate: finite_difference) -- but that one crashed AT-DEA on `gust` (excessive
    tilt at 45 s) and in 3 of 6 randomised episodes. With command_rate: action (six more
    action entries set du/dt around the feed-forward's analytic rate) AT-DEA's labels
    reproduce AT-DEA exactly (0.0068 / 0.012 / 0.0075 m on figure8; test in
    tests/envs/test_tracking_env.py), so that is the mode cloned here.
  - The formation feed-forward needs the UAVs' formation acceleration m_i L_i ddq_i: without
    it AT-DEA's command is up to 7 N (std 4.8 N in y) off the action origin on figure8.
  - BC / DAgger curve (training distribution: mean RMS position error of 4 episodes, env
    seeds 1000-1003; held-out figure8 seed 0 only recorded), wall = training time:
      round  samples  bc_mse   validation  crashed  figure8 x / y / z (m)   wall
        0     30k     0.00017   0.753 m     2 of 4   14.9 / 6.1 / 18.6       112 s
        1     60k     0.00020   0.769 m     2 of 4    2.9 / 4.1 / 10.3       175 s
        2     90k     0.00038   0.500 m     0 of 4   15.3 / 3.6 / 14.0       240 s
        3    120k     0.00068   0.425 m     0 of 4    3.2 / 2.8 / 22.9       316 s
        4    150k     0.00144   0.645 m     2 of 4    3.1 / 4.8 /  2.9       401 s
        5    180k     0.00239   0.505 m     1 of 4    5.0 / 4.5 /  8.7       485 s
    The fit on the expert's own states is tight (bc_mse 1.7e-4 in action units, ~0.1 N),
    yet the closed loop drifts: the cloned policy has no access to AT-DEA's internal state
    (adaptation, filters) and the DAgger labels on the learner's off-path states grow
    (bc_mse rises each round). Without hide_last_action the policy copies its previous
    action (round 0: all 4 validation episodes crashed).
  - PPO fine-tuning from round 5 (critic frozen-actor warm-up 30k steps, lr 1e-4, std
    0.08): figure8 2.5 m (50k, 565 s), 18.4 m (100k, 653 s), 12.9 m (150k, 782 s),
    4.6 m (156k, 790 s); hard-limit violations of the applied command: 20 steps (model
    tension < 0) in 155,648 shielded steps, 0 shield fallbacks, 12,004 corrections.
  - Pure RL, same env and PPO config, no BC (`--no-bc`; curve in
    agents/pretrained/ppo_track_summary.json, "pure_rl"): figure8 15.4 / 9.2 / 1.1 m at 100k
    (192 s), 5.6 / 3.3 / 2.3 m at 200k (473 s), 14.7 / 12.6 / 12.9 m at 300k (818 s, the
    wall budget of BC + fine-tuning: 790 s; stopped there); ep_rew_mean -710 -> -695 (its
    episodes end early by crashing); 6 hard-limit steps in 300k shielded steps.
  Tried and rejected: full randomisation (expert crashes), thrust_scale_n 4 (the expert's
  command is clipped 33 % of the time on figure8), 50k-sample rounds without hiding the
  last action, per-step DAgger mixing with the backward-difference rate (23 of 25 mixed
  episodes crashed: alternating sources make the differenced rate jump).
  What the curves suggest: the warm start reaches 0.4-0.5 m on the training distribution in
  8 min; closing the gap needs a policy with memory (or AT-DEA's adaptive state in the
  observation), many more DAgger samples on the hard end of the distribution (periods
  3-5 s), and a PPO fine-tuning with a pre-trained critic and a much smaller step; the
  residual mode (zero = AT-DEA) is the route that starts at AT-DEA's accuracy.
