# Stage 3 of the pure-RL tracking chain (per vehicle): from stage 2, the hover policy's
# misleading inputs dropped (a set closed under the mirrored view) and formation-relative
# body rates. README.md here.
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
  # The inputs dropped in the single-agent stage 3 (ppo_track_stage3.yaml): yaw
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
