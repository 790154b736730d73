# Stage 1 of marl_track: per-vehicle shielded PPO (one shared policy) on SlungLoad-v1 started from the shipped per-vehicle hover policy
# (ppo.init_from; agents/warm_start.py), feed-forward actions around the reference's formation
# thrusts, formation-relative observation (slung_env/envs/formation_observation.py).
# python scripts/train_marl.py --config configs/training/marl_track_stage1.yaml --out runs/marl_track_stage1
# Stage 2 (configs/training/marl_track_stage2.yaml) starts from this run's 1.2M-agent-step checkpoint
# (runs/marl_track_stage1/checkpoints/model_1200000_steps.zip): stop the run there or let it finish.
algo: marl
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 2.0
  episode_length_s: 10.0
  # shipped ranges except: milder mass / rotor loss / noise (a zero action crashes in 2-6 s at
  # the full ranges; notes of marl_track_stage2.yaml)
  domain_randomization: {payload_mass_kg: [0.30, 0.36], rotor_efficiency: [0.95, 1.0], noise_scale: [0.0, 0.5]}
  command_rate: reference
  observation: formation
  shield: true
  reward_weights: {alive: 4.0}
ppo:
  init_from: marl_hover
  learning_rate: 1.0e-4
  lr_schedule: linear
  critic_warmup_steps: 100000
  target_kl: 0.01
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  net_arch: [64, 64]
train:
  total_timesteps: 3000000     # agent-steps (2 per env step)
  n_envs: 2
  vec_env: dummy
  seed: 0
  eval_freq: 200000
  eval_scenario: figure8       # held-out: recorded for the curve only, never selected on
  eval_seeds: [0]
  checkpoint_freq: 200000
notes: |
  Trained on this 2-core machine (2026-12-15, seed 0, with another training on the second
  core); stopped after its 1.2M-agent-step checkpoint (1,531 s), which stage 2 starts from.
  The curves of both stages, the checkpoint choice and the held-out results are in the notes
  of configs/training/marl_track_stage2.yaml. 0 hard-limit violations of the applied command in
  1.2M shielded agent-steps. The first 100k agent-steps train the value function alone.
