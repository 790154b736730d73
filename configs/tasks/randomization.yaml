# Domain randomisation (design §13; slung_env.scenarios.randomization). Ranges are [low, high],
# drawn uniformly and independently per episode; null keeps the nominal value. The disturbed
# scripted scenarios (configs/scenarios) lie inside these ranges (tests/scenarios).
payload_mass_kg: [0.25, 0.50]      # model 0.32; heavy / gust-heavy fly 0.45
cable_length_scale: [0.94, 1.06]   # per cable, times the model length; cable-mismatch 1.05 / 0.95
wind_speed_m_s: [0.0, 2.0]         # horizontal mean, uniform heading; gust scenarios 1.58
gust_std_m_s: [0.0, 1.5]           # gust scenarios 1.5
gust_time_constant_s: [0.3, 1.0]   # gust scenarios 0.5
noise_scale: [0.0, 1.5]            # times noise_unit; the noise scenario is 1.0
noise_unit: {position_m: 0.003, velocity_m_s: 0.01, cable_dir: 0.002, cable_rate_rad_s: 0.01,
             body_rate_rad_s: 0.01, tension_n: 0.05, accelerometer_m_s2: 0.1}
rotor_efficiency: [0.75, 1.0]      # one random UAV; rotor-loss flies 0.85
initial_offset_m: [0.3, 0.3, 0.3]  # half-widths (m); the hover scenario starts 0.2 off
