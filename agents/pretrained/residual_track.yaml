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
      waypoints: 0.5
      lissajous: 0.2
      hover: 0.3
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
  expert_model: 'true'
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
  rounds: 8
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
notes: "STATUS: the bar of issue 11 is NOT met, but this is the first residual that beats AT-DEA\
  \ on\nthe disturbance mix. Held-out (results/comparison, seeds 0-2, `python scripts/evaluate.py\n\
  --compare at-dea residual_track=ppo:agents/pretrained/residual_track.zip --seeds 0 1 2\n--out results/comparison\
  \ --workers 2 --update`, 187 s), mean RMSE over axes and seeds,\nAT-DEA -> residual_track: gust\
  \ 0.0641 -> 0.0624, gust-heavy 0.0673 -> 0.0578, heavy\n0.0242 -> 0.0108, rotor-loss 0.0281 ->\
  \ 0.0292, cable-mismatch 0.0109 -> 0.0135; over the\nfive 0.0389 -> 0.0347 m, -10.7 % (bar -15\
  \ %, missed by 4.3 points). Staircase 0.0028 ->\n0.0027 (-2 %, bar met); figure8 0.0091 -> 0.0251\
  \ m (+177 %, bar +10 %: missed); hover\n0.0458 -> 0.0450, noise 0.0038 -> 0.0037. No slack event\
  \ and no termination anywhere.\nThe session-4 PPO residual it replaces (configs/training/residual_track_ppo.yaml):\
  \ five\n0.0436 (+12 %), staircase 0.0054, figure8 0.0172.\n\nTeacher: AT-DEA told the episode's\
  \ true payload mass and cable lengths (wind, gusts and\nrotor efficiency stay unknown to it). On\
  \ the choice's mix M (below) it flies 0.1167 m\nagainst AT-DEA's 0.1669 m, and the student 0.1134\
  \ m (it also sees effects of wind and\nrotors through the tensions and the error integral). A teacher\
  \ also told the rotor\nefficiencies (\"true_rotors\") gave students of M 0.092-0.094 m that fly\
  \ a nominal plant 4-6x\nworse than AT-DEA (N 0.043-0.067 m, 2 of 8 crashed): the student cannot\
  \ tell a weak rotor\nfrom a manoeuvre.\n\nChoice (scripts/residual_choice.py; all numbers in agents/pretrained/residual_track_summary.json):\n\
  per run the three rounds of lowest validation; M = the disturbance mix, N = the same\nreferences\
  \ on the nominal plant, N2 = nominal fast Lissajous (periods 3-6 s); pass = M\ncrashes <= AT-DEA's\
  \ (1 of 12) and N, N2 <= 1.10 x AT-DEA's (0.0108 / 0.00684 m); shipped:\nthe lowest M that passes.\
  \ AT-DEA: M 0.1669, N 0.0108, N2 0.00684. Runs (8 rounds of 40k\nsteps each unless said; their\
  \ best M / N):\n  nominal_fraction 0                 M 0.117 / N 0.0134-0.0174   N fails\n  teacher\
  \ true_rotors                M 0.092 / N 0.043-0.067     N fails\n  nominal_fraction 0.4      \
  \         M 0.113 / N 0.0119-0.0129   N fails\n  the same at 1 N per unit           M 0.114 / N\
  \ 0.0116-0.0137   one passes N, fails N2\n  nominal_fraction 0.7 (THIS)        M 0.1115-0.1196\
  \ / N 0.0111-0.0119\n  0.4 with 25 epochs, cosine step    M 0.111 / N 0.0125-0.0265   N fails\n\
  \  0.7, Lissajous 0.65 at 3-8 s, 6 r. M 0.1158-0.1176             pass but for round 1\n  the same,\
  \ formation_rates          M 0.1170-0.1182             all pass\nShipped: round 4 of this run,\
  \ M 0.1134 (1 crash, AT-DEA's own), N 0.01106, N2 0.0065.\nThe rule first had no N2; it picked\
  \ round 1 of this run (M 0.1115, N 0.0111), which lost\nthe load on the held-out figure8 (0.207\
  \ / 0.085 / 0.083 m, 9 slack events; five -10.8 %,\nstaircase 1.01x). N2 was added then, every\
  \ candidate that passed N flown on it, and the\nheld-out evaluated a second time for the new pick:\
  \ the held-out set has been seen twice.\n\nCurve (validation = 4 training-distribution episodes,\
  \ seeds 1000-1003, its own draws;\nwall = collection + fitting): round 0 0.0713 m at 91 s, 1 0.0684\
  \ at 238 s, 2 0.0716,\n3 0.0714, 4 0.0692 at 639 s (shipped), 5 0.0692, 6 0.0689, 7 0.0692 at 1,063\
  \ s; bc_mse\n2-4e-5. Safety: 320,000 shielded collection steps, 0 hard-limit violations of the\
  \ applied\ncommand, 0 shield fallbacks, 503 corrections.\n\nWhat the curves suggest: the gain is\
  \ where the teacher knows something (the heavier\npayload: heavy -56 %, gust-heavy -14 %); gust\
  \ and rotor-loss stay at AT-DEA's level, and\nthe fast figure-eight and the longer/shorter cables\
  \ (cable-mismatch flies the figure-eight)\nare where the residual fires without need. Untried:\
  \ a teacher that also cancels the wind\nforce, a student with memory (rotor efficiency is only\
  \ visible over time), the\nfast-Lissajous distribution with N2 from the start.\n"
