# Tracking reference distribution (design §13; slung_env.scenarios.tracking). Ranges are
# [low, high], drawn uniformly; every draw is checked against `envelope` along its whole path.
weights: {waypoints: 0.4, lissajous: 0.4, hover: 0.2}
duration_s: 20.0               # every reference lasts at least this (the episode length)
waypoints:
  count: [2, 8]                # the sequence stops early once it fills duration_s
  xy_m: [-1.5, 1.5]
  z_m: [1.0, 2.5]
  peak_acceleration_m_s2: [1.0, 5.0]   # per move; sets its duration with the move length
  min_move_s: 2.0              # 1.0 rejected 56 % of the draws (see notes)
  hold_s: [0.0, 4.0]
lissajous:
  amplitude_xy_m: [0.0, 1.8]
  amplitude_z_m: [0.0, 0.3]
  period_s: [3.0, 12.0]
  frequency_ratios: [1, 2]     # ellipse, figure-eight
  center_xy_m: [-0.3, 0.3]
  center_z_m: [1.3, 2.2]       # with |Az| <= 0.3 the path stays in z [1.0, 2.5]
  ramp_s: [3.0, 6.0]
  peak_acceleration_m_s2: 7.0  # caps each amplitude at a / W^2 (the paper's 8 reaches 6.9)
hover:
  xy_m: [-1.5, 1.5]
  z_m: [1.0, 2.5]
  initial_offset_m: 0.3
envelope:                      # design §13
  thrust_fraction: 0.85
  tilt_max_deg: 35.0
  cable_angle_margin_deg: 3.0
  check_rate_hz: 50.0
max_attempts: 200
held_out_distance_m: 0.05      # closer than this to a configs/scenarios reference: redrawn
notes: |
  Rejection rates of this config, `python -m slung_env.scenarios.tracking --draws 2000
  --seed 0` (2026-12-14): waypoints 18.4 % (cable_angle_max 180, cable_angle_min 119,
  tilt 57 of 1027 draws), lissajous 3.5 % (cable angle 50, tilt 2 of 800), hover 0 %;
  none held out. 1.9 ms per accepted draw with rejections, while two other test jobs ran.
  Reshaped once: with min_move_s 1.0 the waypoint family rejected 56 % (short hops at
  5 m/s^2 need jerk and snap that tilt the thrust past 35 deg and swing the cables); with
  2.0 s (the staircase's move time) 19 %. Lateral acceleration along x (the cables' plane)
  is what binds: ~4 m/s^2 already takes cable 1 to 67 deg.
