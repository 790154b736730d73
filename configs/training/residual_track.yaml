# residual_track (the shipped agents/pretrained/residual_track.zip): a residual on AT-DEA,
# u = u_AT-DEA + residual_scale_n * a, trained by DAgger of a privileged teacher: AT-DEA
# built with each episode's true payload mass and cable lengths, its command cancelling the
# last step's wind force and divided by each vehicle's rotor efficiency (env.expert_model
# "true_rotors_wind"; the label is the residual that turns AT-DEA's command into the
# teacher's). The student sees what the teacher is told only through its observation:
# tensions and cable angles relative to the formation, the payload-error integral and the
# low-passed force the nominal model does not explain on each body (env.external_force:
# a gust, a weak rotor or a heavier load shows there, a manoeuvre does not).
# Collected in shielded envs (agents/imitation.py) on the disturbance mix, 70 % of the
# episodes nominal (domain_randomization.nominal_fraction) so that the residual learns to
# stay at zero on a nominal plant; more and faster Lissajous draws than the default; the
# vehicles' x axes (yaw) hidden from it (bc.hide_inputs):
# python scripts/train_ppo.py --config configs/training/residual_track.yaml --out runs/residual_track
# 12 rounds of 40k shielded env steps, 1,607 s beside another training (2026-12-22,
# session 14); the shipped model is round 9, at 1,221 s (the choice: notes).
algo: ppo
env:
  env_id: SlungLoad-v1
  action_mode: residual
  base_controller: at-dea
  residual_scale_n: 2.0        # a 0.5 kg load needs ~0.9 N more per vehicle: no clipping
  episode_length_s: 20.0
  observation: formation
  error_integral: true
  expert_model: "true_rotors_wind"
  external_force: true
  tracking: {weights: {waypoints: 0.45, lissajous: 0.35, hover: 0.2}, lissajous: {period_s: [3.0, 8.0], amplitude_xy_m: [0.4, 1.8]}, hover: {initial_offset_m: 0.05}}
  # the shipped ranges (mass 0.25-0.5 kg, cables x0.94-1.06, wind <= 2 m/s, gusts <= 1.5 m/s,
  # one rotor at 75-100 %) except initial offsets 0.05 m and noise <= 1x; 70 % nominal
  domain_randomization: {initial_offset_m: [0.05, 0.05, 0.05], noise_scale: [0.0, 1.0], nominal_fraction: 0.7}
  shield: true
ppo:
  net_arch: [256, 256]
  log_std_init: -2.5
  zero_init_action: true
  mirror_equivariant: true     # one per-vehicle network on both mirrored views
bc:
  rounds: 12
  steps_per_round: 40000
  collect_envs: 4
  beta: 0.7
  epochs: 15
  batch_size: 512
  learning_rate: 0.001
  hide_last_action: true       # the last action is the previous residual: a clone would copy it
  hide_inputs: [uav_x_axis_0, uav_x_axis_1]   # yaw: thrust vectors do not depend on it
train:
  total_timesteps: 1           # DAgger only
  n_envs: 4
  vec_env: dummy
  seed: 1
  eval_freq: 0
  checkpoint_freq: 0
notes: |
  STATUS: the residual_track bars of issue 11 are met. Held-out (seeds 0-2, mean RMSE over axes
  and seeds; `python scripts/evaluate.py --compare at-dea residual_track=ppo:agents/pretrained/residual_track.zip
  --seeds 0 1 2 --out results/comparison --workers 2 --update`, 213 s), AT-DEA ->
  residual_track: gust 0.0641 -> 0.0433, gust-heavy 0.0673 -> 0.0350, heavy 0.0242 ->
  0.0075, rotor-loss 0.0281 -> 0.0135, cable-mismatch 0.0109 -> 0.0138; over the five
  0.0389 -> 0.0226 m, -41.9 % (bar -15 %). Staircase 0.0028 -> 0.0029 (1.02x, bar 1.10x),
  figure8 0.0091 -> 0.0095 m (1.04x, bar 1.10x); hover 0.0458 -> 0.0458, noise 0.0038 ->
  0.0054 (1.42x: the force estimate passes some sensor noise). No slack event and no
  termination. Session 13's model (shipped before): five -12.1 %, figure8 1.12x.

  What changed from session 13 (run G): the student sees env.external_force, the low-passed
  force the nominal model does not explain on the payload and on each UAV (from the
  accelerometers, motor states, tensions and cable directions; slung_env/envs/external_force.py),
  and the teacher is "true_rotors_wind": session 13's "true" teacher (true payload mass and
  cable lengths) that also cancels the last step's wind force and divides its command by each
  vehicle's rotor efficiency. A memoryless student could not tell a gust or a weak rotor from
  a manoeuvre by the tracking error; the force estimate shows the one and not the other. And
  12 DAgger rounds instead of 8.

  Choice (scripts/residual_choice.py, --sets configs/training/residual_track_disturbance.yaml,
  session 12's rule, unchanged; all numbers in agents/pretrained/residual_track_summary.json):
  per run the three rounds of lowest validation; M = the disturbance mix, N = the same
  references on the nominal plant, N2 = nominal fast Lissajous (periods 3-6 s); pass = M
  crashes <= AT-DEA's (1 of 12) and N, N2 <= 1.10 x AT-DEA's (0.0108 / 0.00684 m); shipped:
  the lowest M that passes. AT-DEA on M: 0.1669 m; session 13's pick 0.1129.
  Session 14's runs (M of the three rounds; which pass):
    I: session 13's config + external_force + teacher true_rotors_wind
                                                  M 0.0666-0.0693, none (N2 1.24-1.40x)
    J: the same with teacher true_wind            M 0.1019-0.1040, none (N2 1.13-1.29x)
    K: I with nominal_fraction 0.85               M 0.0687-0.0836, round 5 passes
    K2: K with train.seed 2                       M 0.0712-0.0724, none (N2 1.14-1.19x)
    L: THIS (I with 12 rounds; rounds 0-7 are I's) M 0.0666-0.0775, rounds 9 and 11 pass
  Shipped: L round 9, M 0.06666 (0 crashes), N 0.01085, N2 0.0064 (0.94x). Runner-up K
  round 5 (M 0.0707). N2 is where the runs differ: on a nominal plant the students send
  residuals of ~0.01 N RMS that cost AT-DEA a few mm; seeds and rounds move N2 by +-15 %.

  Curve (validation = 4 training-distribution episodes, seeds 1000-1003; wall = collection
  + fitting, beside another training or the choice): round 0 0.0561 m at 80 s, 1 0.0508 at
  155 s, 2 0.0530, 3 0.0533, 4 0.0509, 5 0.0497, 6 0.0506, 7 0.0486 at 896 s, 8 0.0493,
  9 0.0488 at 1,221 s (shipped; held-out above), 10 0.0498, 11 0.0483 at 1,607 s; bc_mse
  1.3-2.2e-4. Session 13's config validated at 0.0709-0.0770. Safety: 480,000 shielded
  collection steps, 0 hard-limit violations of the applied command, 0 shield fallbacks,
  322 corrections.

  Disclosure: the held-out set has now been flown for five picks (session 12 twice, session
  13 twice, this one once, after the rule had picked it), and session 12's model was flown
  on the held-out figure-eight to find which inputs leave the data. Not tried: a student
  whose nominal residual is exactly zero by construction; cable-mismatch (the same path
  with longer and shorter cables, 1.27x) stays worse than AT-DEA.
