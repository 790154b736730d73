algo: ppo
env:
  env_id: SlungLoad-v1
  scenario: hover
  action_mode: residual
  thrust_scale_n: 10.0
  residual_scale_n: 1.5
  base_controller: at-dea
  episode_length_s: 20.0
  randomization: null
  reward_weights:
    tracking_per_m: 5.0
    tracking_per_m_s: 0.5
  shield: true
  shield_penalty_per_n: 0.0
  tracking: null
  domain_randomization: true
  expert: false
  command_rate: finite_difference
  rate_scale_n_s: 40.0
ppo:
  learning_rate: 0.0003
  lr_schedule: constant
  n_steps: 1024
  batch_size: 1024
  n_epochs: 10
  gamma: 0.98
  gae_lambda: 0.9
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: 0.02
  net_arch:
  - 128
  - 128
  activation: tanh
  log_std_init: -2.5
  use_sde: false
  sde_sample_freq: -1
  zero_init_action: true
train:
  total_timesteps: 196608
  n_envs: 4
  vec_env: dummy
  seed: 0
  normalize_obs: true
  normalize_reward: true
  clip_obs: 10.0
  eval_freq: 0
  eval_scenario: hover
  eval_seeds:
  - 0
  checkpoint_freq: 100000
  device: cpu
bc: null
notes: "STATUS: the bar of issue 11 is NOT met: on the training distribution every\
  \ checkpoint of\nresidual PPO is worse than AT-DEA alone, and held-out it is worse\
  \ too (table in\ndocs/agents.md, \"residual_track\"): over gust, gust-heavy, heavy,\
  \ rotor-loss and\ncable-mismatch (seeds 0-2) mean RMSE 0.0436 m vs AT-DEA 0.0389\
  \ m (+12.0 %; bar -15 %),\nstaircase 0.0054 vs 0.0028 m (+93 %), figure8 0.0172\
  \ vs 0.0091 m (+90 %; bar +10 %). The shipped agents/pretrained/residual_track.zip\
  \ is the\n200k-step checkpoint of the 1.2M-step run below, the best of that run\
  \ on the training\ndistribution (chosen there, never on configs/scenarios); total_timesteps\
  \ 196608 (48\nupdates) reproduces its parameters (its observation statistics also\
  \ saw the start of\nthe 49th rollout).\n\nCurve (training distribution only: RMS\
  \ of the true payload position error over all steps\nof 8 episodes, env seeds 1000-1007,\
  \ 20 s, deterministic policy, shield on; AT-DEA = zero\nresidual in the same env;\
  \ `python scripts/tracking_curve.py --config\nconfigs/training/residual_track.yaml\
  \ --run runs/residual_track --episodes 8`; csv/json in\nresults/residual_track/training_curve.csv,\
  \ agents/pretrained/residual_track_summary.json). Wall = checkpoint time\nsince\
  \ the start of training, on a machine with load 5-8 from other jobs:\n  policy \
  \     steps     wall     RMSE     crashed (of 8)\n  AT-DEA         0        0 s\
  \    0.1922 m    1\n  residual     200k     568 s    0.1962 m    1   (shipped)\n\
  \  residual     400k    1012 s    0.2014 m    1\n  residual     600k    1290 s \
  \   0.2046 m    1\n  residual     800k    1576 s    0.2067 m    1\n  residual  \
  \  1000k    1873 s    0.2024 m    1\n  residual    1.2M     2239 s    0.2064 m \
  \   1\nPer episode the error grew by -0.1 .. +7 % at 200k and +4 .. +20 % at 1.2M\
  \ (no episode\nimproved by more than 0.1 %): the residual does not learn a correction;\
  \ it drifts away from AT-DEA while the PPO return rises through 480k steps and\n\
  then falls (ep_rew_mean 3 at 122k, 288 at 479k, -280 at 1.19M; its size is set by\
  \ the\nepisode lengths, i.e. the alive bonus, and the first episodes' crashes, not\
  \ by the\ntracking error). The training distribution is hard for AT-DEA itself (0.10-0.29\
  \ m per\nepisode: initial offsets up to 0.3 m per axis, random references, full\
  \ noise range, one\nof the 8 episodes crashes with or without the residual).\n\n\
  Safety: 1,200,128 shielded steps, 0 hard-limit violations of the applied command\
  \ (the\nmonitor of agents/common.py as fixed in this branch: thrust, tilt, model\
  \ tension < 0 and\n> T_max at the measured state read as the shield reads it), 0\
  \ shield fallbacks, 6,981\ncorrections (0.58 %). The 303k-step pilot (same config)\
  \ ran with the old monitor and\ncounted 6 \"tension < 0\" steps: the sensor-noise\
  \ artefact explained in docs/agents.md.\n\nTried: one 303k-step pilot (same config;\
  \ ep_rew_mean rose -632 -> 182, not evaluated on\nthe curve before the long run\
  \ because of the deadline) and the 1.2M-step run. Not tried\n(no time): reward =\
  \ tracking only (the swing term, 1 per rad summed over both cables,\ncompetes with\
  \ position error), a smaller residual_scale_n (1.5 N here; residual_gust\nused 0.5\
  \ N with the same null result), observations that reveal the disturbance\n(tension\
  \ error against the model, accelerometer, AT-DEA's integrators), a policy with\n\
  memory, a lower learning rate / target_kl (the pilot's approx_kl was 0.013-0.024\
  \ per update\nagainst target_kl 0.02). What the curve suggests: at lr 3e-4 the policy\
  \ moves away\nfrom AT-DEA faster than the advantage signal (a few % of a 0.2 m error,\
  \ under random\nreferences and gusts) can steer it; the first 200k steps are already\
  \ worse, so the next\ntry should start with a much smaller step (lr 3e-5, target_kl\
  \ 0.005) and a tracking-only\nreward, and check the curve at 50k steps before going\
  \ long.\n"
