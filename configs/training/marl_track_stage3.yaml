# marl_track, stage 3 (shipped as agents/pretrained/marl_track.zip in sessions 8-9, until the
# DAgger clone of configs/training/marl_track.yaml replaced it; the pure-RL chain's best
# policy): per-vehicle shielded PPO (one shared policy) on the SlungLoad-v1 PettingZoo env,
# continued from stage 2 (configs/training/marl_track_stage2.yaml) with the fixes of
# ppo_track's stage 3: the hover policy's misleading inputs dropped and the body rates made
# formation-relative:
# python scripts/train_marl.py --config configs/training/marl_track_stage3.yaml --out runs/marl_track_stage3
# The chain: marl_hover.yaml -> marl_track_stage1.yaml -> marl_track_stage2.yaml -> this.
algo: marl
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 2.0
  episode_length_s: 20.0
  tracking: {weights: {waypoints: 0.3, lissajous: 0.6, hover: 0.1}}
  domain_randomization: {payload_mass_kg: [0.30, 0.36], rotor_efficiency: [0.95, 1.0], noise_scale: [0.0, 0.5], wind_speed_m_s: [0.0, 1.0], gust_std_m_s: [0.0, 0.5]}
  command_rate: reference
  observation: formation_rates   # body rates relative to the formation's turn rate too
  shield: true
  reward_weights: {alive: 4.0}
ppo:
  init_from: runs/marl_track_stage2/model.zip
  # The inputs dropped in ppo_track's stage 3 (configs/training/ppo_track_stage3.yaml's notes): yaw
  # (body x axes, body yaw rate) and the tensions. The per-agent observation has the same
  # layout as the single-agent one (each agent's own UAV first after the mirror), so the
  # same names drop both vehicles' entries.
  init_drop_inputs: [uav_x_axis_0, uav_x_axis_1, "uav_body_rate_0[2]", "uav_body_rate_1[2]", tension_0, tension_1]
  critic_warmup_steps: 50000
  learning_rate: 1.0e-4
  target_kl: 0.01
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch: [64, 64]
train:
  total_timesteps: 1600000       # agent-steps
  n_envs: 2
  vec_env: dummy
  seed: 1
  eval_freq: 0                   # no held-out evaluation during training
  checkpoint_freq: 200000
notes: |
  STATUS: marl_track meets the staircase bar and misses the figure-eight bar (much closer
  than stage 2). Held-out, evaluated once after the choice below (results/comparison, mean
  of seeds 0-2; python scripts/evaluate.py --compare
  marl_track=marl:agents/pretrained/marl_track.zip --seeds 0 1 2 --out results/comparison
  --workers 2 --update, 129 s), RMSE x / y / z, stage 2 (the marl_track this replaces) in
  brackets:
    staircase  0.013 / 0.067 / 0.043 m, 0 slack   (0.049 / 0.060 / 0.031)  bar <= 0.08: met
    figure8    1.67 / 2.71 / 0.48 m, 51 slack     (14.6 / 34.1 / 0.90, 114 slack) bar <= 0.15: missed
    hover      0.041 / 0.056 / 0.068 m            (0.044 / 0.055 / 0.043)
    gust       0.199 / 0.333 / 0.197 m            (0.208 / 0.319 / 0.216)
    heavy      0.019 / 0.157 / 0.682 m, 0 slack   (0.231 / 0.548 / 1.561, 312 slack)
    gust-heavy 0.347 / 0.550 / 1.063 m, 41 slack  (10.1 / 4.32 / 1.38, 265 slack)
    noise      0.015 / 0.083 / 0.038 m            (0.061 / 0.063 / 0.025)
    rotor-loss 5.59 / 2.25 / 1.66 m, 225 slack    (20.9 / 19.1 / 1.73, 186 slack)
    cable-mismatch (a figure eight) 0.176 / 0.339 / 0.420 m, 0 slack (5.12 / 8.35 / 1.50, 78 slack)
  What changed: the fixes of ppo_track's stage 3 (configs/training/ppo_track_stage3.yaml's notes),
  applied to stage 2's policy: the yaw inputs and the tensions dropped
  (ppo.init_drop_inputs; the dropped set maps onto itself under the second agent's mirrored
  view, tests/agents/test_tracking_policies.py) and observation formation_rates. Zero-shot
  on this config's training distribution that alone took the error from 0.679 m (stage 2
  as shipped, formation observation) to 0.369 m, 0 crashed.
  Curve (python scripts/tracking_curve.py --config configs/training/marl_track_stage3.yaml --run
  runs/marl_track_stage3 --episodes 6; agents/pretrained/marl_track_summary.json), RMS true
  payload error over all steps, env seeds 1000-1005, 0 crashed at every point; wall =
  training time since the start, another training and these evaluations sharing the cores:
    agent-steps  0      200k   400k   600k   800k   1.0M   1.2M   1.4M   1.6M
    wall s       0       148    309    462    613    778    948   1096   1250
    RMSE m     0.369  0.296  0.280  0.321  0.322  0.325  0.308  0.302  0.298  <- shipped
  The run: 1.6M agent-steps (802,816 env steps of two agents), 1,255 s. Chain: hover
  1,299 s + stage 1 1,531 s + stage 2 375 s + stage 3 1,255 s = 4,460 s = 74 min
  (<= 90 min). 0 hard-limit violations of the applied command, 0 shield fallbacks, 250
  corrections; 200 episodes, 1 ended early (ground contact).
  Choice: beside this run, a candidate stage 3 with the Lissajous periods narrowed to
  3-8 s (more fast draws) and env.shield_penalty_per_n 0.2 (the policy pays for the
  shield's corrections) trained 1.6M agent-steps (1,405 s). Every candidate checkpoint
  was flown on both distributions (6 episodes each, env seeds 1000-1005) and the lowest
  mean of the two was shipped, fixed before looking:
    this run       200k 0.296 / 0.364, 400k 0.280 / 0.339, 1.6M 0.298 / 0.290 (mean 0.294)
    the candidate  400k 0.305 / 0.382, 800k 0.371 / 0.368, 1.2M 0.300 / 0.455,
                   1.6M 0.293 / 0.334 (mean 0.314)
  (this distribution / the candidate's). Never chosen on configs/scenarios.
  What the curves suggest: most of the gain is the dropped inputs (step 0) and the first
  200-400k agent-steps; after that the error is flat within the 6-episode noise. The
  figure eight still ends in slack events, as ppo_track's does: flown through
  slung_env.evaluation.evaluate (seed 0), the first shield correction above 5 N comes at
  12.2 s with the payload still within 0.15 m of the reference (corrections up to 43 N
  follow), and the first slack cable at 14.7 s.
