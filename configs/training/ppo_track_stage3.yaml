# ppo_track, stage 3 (shipped as agents/pretrained/ppo_track.zip in sessions 7-8, until the
# DAgger clone of configs/training/ppo_track.yaml replaced it; the pure-RL chain's best
# policy, kept for the comparison there): shielded PPO on SlungLoad-v1 continued from stage 2
# (configs/training/ppo_track_stage2.yaml) with the hover policy's misleading inputs dropped
# and the body rates made formation-relative (see notes):
# python scripts/train_ppo.py --config configs/training/ppo_track_stage3.yaml --out runs/ppo_track_stage3
# The chain: ppo_shielded_hover.yaml -> ppo_track_stage1.yaml -> ppo_track_stage2.yaml -> this.
# Trained on this 2-core machine (2026-12-15). The bars of issue 11 are NOT all met: see notes.
algo: ppo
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
  init_from: runs/ppo_track_stage2/model.zip
  # Inputs the hover policy learnt under statistics that mislead on the tracking task:
  # yaw (body x axes, body yaw rate: ~constant while hovering, so normalised to the +-10
  # clip on a moving formation; yaw does not enter thrust-vector control) and the
  # tensions (a heavier payload raises them; the hover policy, trained at one mass, read
  # that as climbing and cut thrust: 2 of 3 Lissajous curve episodes sank to the ground).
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
  total_timesteps: 1400000       # trained as 600k, then --resume of its 600k checkpoint to 1.4M
  n_envs: 4
  vec_env: dummy
  seed: 1
  eval_freq: 0                   # no held-out evaluation during training
  checkpoint_freq: 100000
notes: |
  STATUS: the best ppo_track so far on its training distribution and on 6 of the 9
  scripted scenarios, but the bars of issue 11 are NOT all met. Held-out, evaluated once
  after the choice below (results/comparison, mean of seeds 0-2; python
  scripts/evaluate.py --compare ppo_track=ppo:agents/pretrained/ppo_track.zip --seeds 0 1 2
  --out results/comparison --workers 2 --update), RMSE x / y / z, stage 2 (the ppo_track
  this replaces) in brackets:
    staircase  0.024 / 0.019 / 0.034 m, 0 slack  (0.032 / 0.024 / 0.059)  bar <= 0.05: met
    hover      0.051 / 0.051 / 0.056 m, 0 slack  (0.045 / 0.054 / 0.062)  no termination: met
    gust       0.246 / 0.176 / 0.113 m, 0 slack  (0.445 / 0.288 / 0.325)  bar <= 0.15: x, y miss
    figure8    3.035 / 2.983 / 0.862 m, 111 slack (0.833 / 2.238 / 0.411) bar <= 0.10: missed
    heavy 0.302 / 0.186 / 0.484 (0.652 / 0.431 / 1.719), gust-heavy 0.757 / 0.383 / 0.621
    (1.345 / 1.094 / 1.683), noise 0.020 / 0.016 / 0.036 (0.036 / 0.025 / 0.057), no slack
    on these three now; cable-mismatch (a figure eight) 1.57 / 3.67 / 1.12 and rotor-loss
    11.4 / 9.7 / 1.5 m, worse than stage 2's (2.69 / 2.16 / 1.16, 0.60 / 3.78 / 1.71).
  What changed, and why (measured with the shipped hover and stage-2 policies flown
  unchanged; feed-forward mode, command_rate reference, no randomisation):
  - The warm start kept the hover run's observation statistics fixed. Inputs that hardly
    move while hovering then read as huge on the tracking task: along a slow figure eight
    (period 8 s) flown by the feed-forward alone, the body x axes sit at 5-10 standard
    deviations and the body yaw rate at 2-10 (the reference acceleration at the +-10 clip,
    which the warm start already zeroed). Yaw does not enter thrust-vector control, so
    ppo.init_drop_inputs removes those inputs.
  - On a moving formation the thrust axes must turn (up to ~1.6 rad/s on the figure eight)
    and the hover policy damps every body rate it sees. observation: formation_rates reads
    the body rates relative to the formation's turn rate. Stage 2's policy on that slow
    figure eight: 0.080 / 0.154 / 0.184 m as trained, 0.072 / 0.072 / 0.046 with yaw
    dropped, 0.019 / 0.023 / 0.043 with both (the feed-forward alone: 0.001 / 0.014 /
    0.113 m over 40 s; on the 4 s figure eight it sags to the ground at 14.8 s).
  - The tensions: the hover policy was trained at one payload mass, where a tension above
    hover means climbing; with the randomised mass (0.30-0.36 kg) it cut thrust and 2 of the
    3 Lissajous curve episodes sank to the ground (env seed 1000: z error -0.45 m at 1 s,
    -1.56 m at 5 s). Dropped too: the same episodes finished, 0.43-0.55 m error at 19 s.
  Zero-shot on this config's training distribution (6 episodes, env seeds 1000-1005):
  stage 2 as shipped 0.670 m with 2 crashed; yaw dropped 0.783 m, 2 crashed; yaw dropped
  and formation_rates 0.747 m, 2 crashed; also the tensions dropped 0.342 m, 0 crashed.
  Curve (python scripts/tracking_curve.py --config configs/training/ppo_track_stage3.yaml --run
  runs/ppo_track_stage3 --episodes 6; agents/pretrained/ppo_track_summary.json until session 8,
  now in git history), RMS true payload
  error over all steps, 0 crashed at every point; wall = training time since the start,
  two trainings (and these evaluations) sharing the 2 cores:
    steps     0     200k   400k   600k   800k   1.0M   1.2M   1.3M   1.4M
    wall s    0      270    519    799   1068   1418   1754   1909   2126
    RMSE m  0.342  0.332  0.284  0.239  0.208  0.217  0.178  0.171  0.154  <- shipped
  The run: 600k steps (799 s), then --resume of the 600k checkpoint with --timesteps 1.4M
  (the curve was still falling); the shipped model is the 1.4M checkpoint (chosen on this
  curve, the last and lowest; never on configs/scenarios). Stage 3 took 2,133 s; the chain
  hover 570 s + stage 1 1,458 s + stage 2 577 s + stage 3 2,133 s = 4,738 s = 79 min
  (<= 90 min). 1,409,024 shielded steps, 0 hard-limit violations of the applied command,
  0 shield fallbacks, 742 corrections; 350 episodes, 4 crashed (ground contact 2, out of
  bounds 1, UAV collision 1).
  Tried beside it (2026-12-15, same machine):
  - the same fixes from the hover policy, a new stage 1 (ppo_track_stage1.yaml with
    formation_rates and the same drops, 800k steps, 969 s) and a new stage 2 from it (this
    config's env): 0.288 m at stage 1's 800k, 0.257 / 0.253 / 0.246 / 0.224 / 0.214 / 0.207 m
    at 100k-600k of stage 2 (969 s); stopped there, above this run at the same wall time;
  - this config with the tensions kept (yaw dropped, formation_rates): 0.747 / 0.760 /
    0.753 m at 0 / 100k / 200k, 2 crashed each: stopped; with the yaw inputs dropped only
    (formation observation; ep_rew fell for 280k steps: stopped); with yaw dropped and the
    shipped randomisation ranges (mass 0.25-0.5 kg, wind <= 2 m/s, gusts <= 1.5 m/s;
    episodes shortened from 1,220 to 880 steps in 190k: stopped);
  - BC/DAgger of AT-DEA on the formation observation with the reference rate (6 rounds,
    400 s): training-distribution error 0.63 -> 0.14 m, but staircase 0.64 / 0.30 / 0.69 m
    (looked at once, not used for any choice): not pursued.
  What the curves suggest: the fast figure eight (4 s period, 6.9 m/s^2 in y, at the
  training draws' 7 m/s^2 cap) stays out of reach; its error is larger after this stage
  than after stage 2 while the training error halved. The per-vehicle policy (marl_track)
  was retrained with these fixes in session 8 (configs/training/marl_track_stage3.yaml).
  Tried after it (session 8, 2026-12-15; every choice on training distributions):
  - The figure eight on seed 0 (slung_env.evaluation.evaluate, a diagnostic, no choice
    made on it): tracked within 0.1 m for 6 s after the ramp, then the first shield
    correction above 5 N at 10.7 s (cable-angle and tilt rows; up to 41.5 N later) and the
    first slack cable at 11.4 s. The deterministic actions flip sign every ~0.25 s by
    +-0.4 before that. In the env without the shield the same policy flies all 20 s, but
    at 0.37 / 0.82 / 0.15 m: the shield's step corrections end the flight, the policy
    alone is not accurate there either.
  - Fast Lissajous alone (this env with tracking {weights: lissajous only, period_s [3, 5],
    amplitude_xy_m [0.4, 1.8]}, 8 episodes): the feed-forward alone 1.02 m, 8 of 8 crashed;
    this policy 0.303 m, 0 crashed.
  - A stage 4 from this policy on a harder mix (Lissajous periods 3-8 s, wind <= 2 m/s,
    gusts <= 1.5 m/s), 400k steps, 439 s: on that mix 0.253 m at the start, then 0.271 /
    0.252 / 0.261 / 0.258 m (100k-400k, 8 episodes): no gain.
  - Stage 3 again from stage 2 on that harder mix with env.shield_penalty_per_n 0.2:
    0.469 / 0.435 / 0.411 m at 0 / 400k / 800k (1,013 s) on that mix, where this policy
    flies 0.253 m: stopped.
  - This run continued with --resume to 1.8M steps (323 s more): 0.168 / 0.159 / 0.157 /
    0.150 m at 1.5M-1.8M (6 episodes); on 12 episodes (env seeds 1000-1011) 0.1432 m at
    1.4M and 0.1425 m at 1.8M: no real gain, not shipped.
