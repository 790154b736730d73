# Stage 3 of the pure-RL tracking chain (single agent): from stage 2, the hover policy's
# misleading inputs dropped (ppo.init_drop_inputs) and formation-relative body rates.
# README.md here.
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
