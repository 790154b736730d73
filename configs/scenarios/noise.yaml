description: staircase with state-measurement noise
reference: {name: staircase}
disturbances:
  noise: {position_m: 0.003, velocity_m_s: 0.01, cable_dir: 0.002, cable_rate_rad_s: 0.01,
          body_rate_rad_s: 0.01, tension_n: 0.05, accelerometer_m_s2: 0.1}
