# DAgger of the env's expert (AT-DEA) into a single-agent policy through SlungLoad-v1's
# filtered command interface, collected in shielded envs (agents/imitation.py), with the
# integral of the payload error in the observation (env.error_integral) and a
# mirror-equivariant actor (ppo.mirror_equivariant). Imitation only: no PPO update.
# python scripts/train_ppo.py --config configs/training/dagger_track.yaml --out runs/dagger_track
# Shipped as agents/pretrained/dagger_track.zip (round 9); docs/training-notes.md.
algo: ppo
env:
  env_id: SlungLoad-v1
  action_mode: feedforward
  thrust_scale_n: 2.0
  episode_length_s: 20.0
  tracking:                   # more fast Lissajous draws than the default mix
    weights:
      waypoints: 0.25
      lissajous: 0.65
      hover: 0.1
    lissajous:
      period_s: [3.0, 8.0]
  domain_randomization:
    payload_mass_kg:
    - 0.3
    - 0.36
    rotor_efficiency:
    - 0.95
    - 1.0
    noise_scale:
    - 0.0
    - 0.5
    wind_speed_m_s:
    - 0.0
    - 1.0
    gust_std_m_s:
    - 0.0
    - 0.5
  observation: formation_rates
  shield: true
  reward_weights:
    alive: 4.0
  command_rate: filtered      # the action low-passed (60 ms), its rate sent with the command
  command_filter_s: 0.06
  error_integral: true        # the integral of the payload error: AT-DEA's integral state
ppo:
  learning_rate: 0.0001
  n_steps: 2048
  batch_size: 1024
  n_epochs: 10
  gamma: 0.998
  gae_lambda: 0.995
  target_kl: 0.01
  net_arch:
  - 256
  - 256
  log_std_init: -2.5
  mirror_equivariant: true      # one per-vehicle actor on both mirrored views (agents/mirror_policy.py)
bc:
  rounds: 10
  steps_per_round: 40000
  collect_envs: 4
  beta: 0.7
  epochs: 15
  batch_size: 512
  hide_last_action: true       # the last action is the filter's state: a clone would copy it
  learning_rate: 0.001
train:
  total_timesteps: 1            # DAgger only: PPO fine-tuning a clone made it worse
  n_envs: 4
  vec_env: dummy
  seed: 1
  eval_freq: 0
  checkpoint_freq: 0
