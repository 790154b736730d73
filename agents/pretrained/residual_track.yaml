algo: ppo
env:
  env_id: SlungLoad-v1
  scenario: hover
  action_mode: residual
  thrust_scale_n: 10.0
  residual_scale_n: 2.0
  base_controller: at-dea
  episode_length_s: 20.0
  randomization: null
  reward_weights: null
  shield: true
  shield_penalty_per_n: 0.0
  tracking:
    weights:
      waypoints: 0.45
      lissajous: 0.35
      hover: 0.2
    lissajous:
      period_s:
      - 3.0
      - 8.0
      amplitude_xy_m:
      - 0.4
      - 1.8
    hover:
      initial_offset_m: 0.05
  domain_randomization:
    initial_offset_m:
    - 0.05
    - 0.05
    - 0.05
    noise_scale:
    - 0.0
    - 1.0
    nominal_fraction: 0.7
  expert: false
  command_rate: finite_difference
  rate_scale_n_s: 40.0
  command_filter_s: 0.06
  observation: formation
  error_integral: true
  expert_model: true_rotors_wind
  external_force: true
ppo:
  learning_rate: 0.0003
  lr_schedule: constant
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: null
  net_arch:
  - 256
  - 256
  activation: tanh
  log_std_init: -2.5
  use_sde: false
  sde_sample_freq: -1
  zero_init_action: true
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
  rounds: 12
  steps_per_round: 40000
  collect_envs: 4
  beta: 0.7
  epochs: 15
  batch_size: 512
  learning_rate: 0.001
  critic_warmup_steps: 0
  hide_last_action: true
  hide_inputs:
  - uav_x_axis_0
  - uav_x_axis_1
  cosine_lr: false
lagrangian: null
notes: "STATUS: the residual_track bars of issue 11 are met. Held-out (seeds 0-2, mean RMSE over\
  \ axes\nand seeds; `python scripts/evaluate.py --compare at-dea residual_track=ppo:agents/pretrained/residual_track.zip\n\
  --seeds 0 1 2 --out results/comparison --workers 2 --update`, 213 s), AT-DEA ->\nresidual_track:\
  \ gust 0.0641 -> 0.0433, gust-heavy 0.0673 -> 0.0350, heavy 0.0242 ->\n0.0075, rotor-loss 0.0281\
  \ -> 0.0135, cable-mismatch 0.0109 -> 0.0138; over the five\n0.0389 -> 0.0226 m, -41.9 % (bar -15\
  \ %). Staircase 0.0028 -> 0.0029 (1.02x, bar 1.10x),\nfigure8 0.0091 -> 0.0095 m (1.04x, bar 1.10x);\
  \ hover 0.0458 -> 0.0458, noise 0.0038 ->\n0.0054 (1.42x: the force estimate passes some sensor\
  \ noise). No slack event and no\ntermination. Session 13's model (shipped before): five -12.1 %,\
  \ figure8 1.12x.\n\nWhat changed from session 13 (run G): the student sees env.external_force,\
  \ the low-passed\nforce the nominal model does not explain on the payload and on each UAV (from\
  \ the\naccelerometers, motor states, tensions and cable directions; slung_env/envs/external_force.py),\n\
  and the teacher is \"true_rotors_wind\": session 13's \"true\" teacher (true payload mass and\n\
  cable lengths) that also cancels the last step's wind force and divides its command by each\nvehicle's\
  \ rotor efficiency. A memoryless student could not tell a gust or a weak rotor from\na manoeuvre\
  \ by the tracking error; the force estimate shows the one and not the other. And\n12 DAgger rounds\
  \ instead of 8.\n\nChoice (scripts/residual_choice.py, --sets configs/training/residual_track_disturbance.yaml,\n\
  session 12's rule, unchanged; all numbers in agents/pretrained/residual_track_summary.json):\n\
  per run the three rounds of lowest validation; M = the disturbance mix, N = the same\nreferences\
  \ on the nominal plant, N2 = nominal fast Lissajous (periods 3-6 s); pass = M\ncrashes <= AT-DEA's\
  \ (1 of 12) and N, N2 <= 1.10 x AT-DEA's (0.0108 / 0.00684 m); shipped:\nthe lowest M that passes.\
  \ AT-DEA on M: 0.1669 m; session 13's pick 0.1129.\nSession 14's runs (M of the three rounds; which\
  \ pass):\n  I: session 13's config + external_force + teacher true_rotors_wind\n              \
  \                                  M 0.0666-0.0693, none (N2 1.24-1.40x)\n  J: the same with teacher\
  \ true_wind            M 0.1019-0.1040, none (N2 1.13-1.29x)\n  K: I with nominal_fraction 0.85\
  \               M 0.0687-0.0836, round 5 passes\n  K2: K with train.seed 2                    \
  \   M 0.0712-0.0724, none (N2 1.14-1.19x)\n  L: THIS (I with 12 rounds; rounds 0-7 are I's) M 0.0666-0.0775,\
  \ rounds 9 and 11 pass\nShipped: L round 9, M 0.06666 (0 crashes), N 0.01085, N2 0.0064 (0.94x).\
  \ Runner-up K\nround 5 (M 0.0707). N2 is where the runs differ: on a nominal plant the students\
  \ send\nresiduals of ~0.01 N RMS that cost AT-DEA a few mm; seeds and rounds move N2 by +-15 %.\n\
  \nCurve (validation = 4 training-distribution episodes, seeds 1000-1003; wall = collection\n+ fitting,\
  \ beside another training or the choice): round 0 0.0561 m at 80 s, 1 0.0508 at\n155 s, 2 0.0530,\
  \ 3 0.0533, 4 0.0509, 5 0.0497, 6 0.0506, 7 0.0486 at 896 s, 8 0.0493,\n9 0.0488 at 1,221 s (shipped;\
  \ held-out above), 10 0.0498, 11 0.0483 at 1,607 s; bc_mse\n1.3-2.2e-4. Session 13's config validated\
  \ at 0.0709-0.0770. Safety: 480,000 shielded\ncollection steps, 0 hard-limit violations of the\
  \ applied command, 0 shield fallbacks,\n322 corrections.\n\nDisclosure: the held-out set has now\
  \ been flown for five picks (session 12 twice, session\n13 twice, this one once, after the rule\
  \ had picked it), and session 12's model was flown\non the held-out figure-eight to find which\
  \ inputs leave the data. Not tried: a student\nwhose nominal residual is exactly zero by construction;\
  \ cable-mismatch (the same path\nwith longer and shorter cables, 1.27x) stays worse than AT-DEA.\n"
