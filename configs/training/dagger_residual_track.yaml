# A residual on AT-DEA, u = u_AT-DEA + residual_scale_n * a, trained by DAgger of a
# privileged teacher: AT-DEA built with each episode's true payload mass and cable lengths,
# its command cancelling the last step's wind force and divided by each vehicle's rotor
# efficiency (env.expert_model "true_rotors_wind"; the label is the residual that turns
# AT-DEA's command into the teacher's). The student sees tensions and cable angles relative
# to the formation, the payload-error integral and the low-passed force the nominal model
# does not explain on each body (env.external_force). Collected in shielded envs
# (agents/imitation.py) on the disturbance mix, 70 % of the episodes nominal; the vehicles'
# x axes (yaw) hidden from it (bc.hide_inputs). Imitation only: no PPO update.
# python scripts/train_ppo.py --config configs/training/dagger_residual_track.yaml --out runs/dagger_residual_track
# Shipped as agents/pretrained/dagger_residual_track.zip (round 9); docs/training-notes.md.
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
