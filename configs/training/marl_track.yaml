# marl_track (the shipped agents/pretrained/marl_track.zip): DAgger of the env's expert (AT-DEA)
# into one policy shared by both vehicles, through SlungLoad-v1's filtered command interface,
# collected in shielded envs (agents/imitation.py, algo marl: both agents' mirrored views of
# every state, each labelled with its half of AT-DEA's command):
# python scripts/train_marl.py --config configs/training/marl_track.yaml --out runs/marl_track
# No warm start: 4 rounds of 40k shielded env steps, 383 s (beside other jobs on the 2 cores;
# 2026-12-22, session 10). The pure-RL chain it replaces (hover policy, stages 1-3, 74 min)
# ends in configs/training/marl_track_stage3.yaml. The bars of issue 11 are NOT all met: see
# notes.
algo: marl
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 2.0
  episode_length_s: 20.0
  tracking:
    weights: {waypoints: 0.3, lissajous: 0.6, hover: 0.1}
  domain_randomization: {payload_mass_kg: [0.30, 0.36], rotor_efficiency: [0.95, 1.0], noise_scale: [0.0, 0.5], wind_speed_m_s: [0.0, 1.0], gust_std_m_s: [0.0, 0.5]}
  observation: formation_rates
  shield: true
  reward_weights: {alive: 4.0}
  command_rate: filtered      # the action low-passed (60 ms), its rate sent with the command
  command_filter_s: 0.06
ppo:                          # the network (and PPO's settings, were it fine-tuned)
  learning_rate: 1.0e-4
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  target_kl: 0.01
  net_arch: [256, 256]
  log_std_init: -2.5
bc:
  rounds: 4
  steps_per_round: 40000      # env steps; 80,000 samples per round (both agents' views)
  collect_envs: 4
  beta: 0.7
  epochs: 15
  batch_size: 512
  hide_last_action: true      # the last action is the filter's state: a clone would copy it
  learning_rate: 0.001
train:
  total_timesteps: 1          # DAgger only (PPO fine-tuning made ppo_track's clone worse)
  n_envs: 2
  vec_env: dummy
  seed: 1
  eval_freq: 0
  checkpoint_freq: 0
notes: |
  STATUS: meets both marl_track bars of issue 11 (staircase, figure8); worse than the PPO
  chain it replaces under gusts and on rotor-loss. Held-out, evaluated once after the choice
  below (results/comparison, mean of seeds 0-2; python scripts/evaluate.py --compare
  marl_track=marl:agents/pretrained/marl_track.zip --seeds 0 1 2 --out results/comparison
  --workers 2 --update, 292 s), RMSE x / y / z, the PPO-chain stage 3 it replaces
  (configs/training/marl_track_stage3.yaml) in brackets:
    staircase  0.022 / 0.023 / 0.051 m, 0 slack  (0.013 / 0.067 / 0.043)  bar <= 0.08: met
    figure8    0.030 / 0.050 / 0.097 m, 0 slack  (1.67 / 2.71 / 0.48, 51 slack)
               bar <= 0.15: met
    hover      0.045 / 0.049 / 0.060 m, 0 slack  (0.041 / 0.056 / 0.068)
    noise 0.024 / 0.016 / 0.034 (0.015 / 0.083 / 0.038), heavy 0.075 / 0.148 / 0.379
    (0.019 / 0.157 / 0.682), cable-mismatch 0.322 / 0.053 / 0.298, 0 slack (0.176 / 0.339 /
    0.420);
    gust 0.864 / 0.127 / 0.228 m (0.199 / 0.333 / 0.197): x drifts 0.43-1.63 m by seed;
    gust-heavy 4.05 / 0.24 / 1.36 m, 79 slack (0.347 / 0.550 / 1.063, 41 slack);
    rotor-loss 28.8 / 5.7 / 1.2 m, 177 slack (5.59 / 2.25 / 1.66, 225 slack).
    The gust scenarios' mean wind (1.58 m/s) and gusts (1.5 m/s) lie outside this config's
    draws (<= 1 m/s, <= 0.5 m/s), as rotor-loss's 85 % rotor does (95-100 %); the drift is
    along x, the cables' plane, which the mirror flips between the two agents.
  DAgger curve (bc_curve in agents/pretrained/marl_track_summary.json; samples = both
  agents' views; validation = mean of 4 episodes' RMS, this distribution, env seeds
  1000-1003; wall = collection and fitting, beside other jobs):
    round    0      1      2      3
    samples 80k   160k   240k   320k
    valid. 0.160  0.254  0.247  0.113 m  <- shipped
    wall s   60    143    267    383
  Rounds 4-7 of the same run (rounds: 8) gave 0.202 / 0.130 / 0.116 / 0.122 m.
  Safety: 160,000 shielded env steps collected, 0 hard-limit violations of the applied
  command, 0 shield fallbacks, 0 corrections.
  Choice rule (fixed before looking; the same as ppo_track's, configs/training/ppo_track.yaml):
  every run's three rounds of lowest validation and the shipped PPO-chain marl_track, flown
  12 episodes on each of D1 (session 9's ppo_track distribution, env seeds 1000-1011) and D2
  (Lissajous only, periods 3-6 s, env seeds 2000-2011); shipped: the lowest mean, 0 crashed.
  D1 / D2 (m):
    PPO-chain marl_track (stage 3, reference rate)                     0.254 / 0.410
    this config (rounds: 8): round 3 / 7 / 6       0.106 / 0.114, 0.110 / 0.122, 0.113 / 0.125
    ppo_track's session-10 distribution, 10 rounds, bc.cosine_lr: round 4 / 9 / 6
                                                   0.115 / 0.132, 0.134 / 0.149, 0.154 / 0.141
    the same without bc.cosine_lr: round 3 / 4 / 8  0.115 / 0.131, 0.124 / 0.135, 0.158 / 0.171
  This config with rounds: 4 is the first 4 rounds of that 8-round run: a rerun of this
  config (368 s) gave bit-identical weights and normaliser to the shipped round 3.
  Training wall time 383 s (bar <= 90 min); the PPO chain took 74 min.
