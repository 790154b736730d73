# Shielded single-agent PPO, hover (agents/ppo.py; python scripts/train_ppo.py).
# Defaults found by training on this 2-core machine (2026-12-13); see `notes` for the curve.
algo: ppo
env:
  scenario: hover
  action_mode: thrust
  thrust_scale_n: 2.0          # N per unit action; 3 N with std 0.6 drifted out of bounds
  episode_length_s: 5.0        # 1000 steps at 200 Hz
  randomization: {initial_offset_m: [0.3, 0.3, 0.3]}   # on top of the scenario's 0.2 m
  shield: true
ppo:
  learning_rate: 3.0e-4
  target_kl: 0.02              # without it approx_kl reached 0.1-0.5 and the return fell
  n_steps: 2048                # x 4 envs = 8192 samples per update
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998                 # 2.5 s horizon: the y pendulum mode is ~2 s
  gae_lambda: 0.995            # 0.95 at 200 Hz credits only ~0.1 s
  net_arch: [64, 64]
  log_std_init: -1.5           # std 0.22 -> 0.45 N of exploration
train:
  total_timesteps: 1100000
  n_envs: 4
  vec_env: dummy               # measured: dummy x4 2180 steps/s, subproc x4 1580, subproc x2 1170
  seed: 0
  eval_freq: 100000
  eval_scenario: hover
  eval_seeds: [0]
  checkpoint_freq: 250000
notes: |
  Learning curve of this config (seed 0), closed-loop hover RMSE per axis (m) from
  run_closed_loop + metrics.summarize on the hover scenario (20 s, 0.2 m offset per axis),
  deterministic policy with the shield; wall = training time without evaluations, one core
  (DummyVecEnv, torch 1 thread) while another training job used the second core:
    steps   wall    x      y      z      ep_rew
    100k    58 s   1.419  1.076  0.637   136
    200k    97 s   0.537  0.252  0.276   221
    300k   144 s   0.327  0.373  0.369   290
    400k   199 s   0.955  0.125  0.688   379
    500k   256 s   0.125  0.077  0.164   403
    600k   306 s   0.104  0.063  0.052   469
    700k   361 s   0.047  0.064  0.051   530   <- < 0.1 m on every axis after 6.0 min
    800k   415 s   0.042  0.050  0.050   582
    900k   470 s   0.039  0.053  0.049   620
    1.0M   523 s   0.039  0.051  0.050   607
  Hard-limit violations of the applied command during training (thrust, tilt, model
  tension < 0): 0 in 1.0M steps. Rejected on the way (all worse than doing nothing, the
  return falling while training): gamma 0.99 / lambda 0.95 with std 0.6 or 0.22; gSDE
  (sde_sample_freq 20); no obs normalisation; lr 1e-4 with 2048-sample batches; stronger
  velocity/swing reward terms.
  The same config with --no-shield (one uninterrupted 1.1M-step run, 447 s) gives the same
  curve within 0.001 m at every eval (1.1M: 0.039 0.053 0.050 m), 0 violations: the shield
  corrected no command, and training is deterministic per seed (seed tests in
  tests/agents/test_training_smoke.py). At 2 N per unit action and
  std 0.22 the policy never comes near a hard limit. With wide exploration (thrust_scale_n 8,
  log_std_init 0, 106k steps, both runs diverge) the counts differ: without the shield 39,402
  steps violate a hard limit (tilt 34,210, tension 9,843), with it 0 (53,489 corrections).
