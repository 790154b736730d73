# Residual PPO on top of AT-DEA on the gust scenario (agents/ppo.py), shielded.
# u = u_AT-DEA + residual_scale_n * a. Evaluated on the full gust scenario (staircase + wind).
algo: ppo
env:
  scenario: gust
  action_mode: residual
  residual_scale_n: 0.5
  base_controller: at-dea
  episode_length_s: 65.0
  shield: true
ppo:
  learning_rate: 1.0e-4
  target_kl: 0.02
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch: [64, 64]
  log_std_init: -2.0
train:
  total_timesteps: 300000
  n_envs: 4
  vec_env: dummy
  seed: 0
  eval_freq: 100000
  eval_scenario: gust
  eval_seeds: [0]
  checkpoint_freq: 100000
notes: |
  Measured (seed 0, 4 envs, niced beside another training job): gust-scenario RMSE per axis
  (m), closed loop with the shield, vs AT-DEA alone 0.0581 / 0.0715 / 0.0691:
    100k  167 s  0.0579 0.0713 0.0686
    200k  305 s  0.0598 0.0711 0.0679
    303k  396 s  0.0601 0.0714 0.0672   (agents/pretrained/residual_gust.zip)
  No meaningful improvement over AT-DEA (within +-3 % per axis, x slightly worse); the
  training return fell slowly. 0 hard-limit violations; the shield corrected 4,492 of
  303,104 commands.
