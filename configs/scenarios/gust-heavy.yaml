description: staircase with gusts and a 0.45 kg payload (model 0.32 kg)
reference: {name: staircase}
disturbances:
  wind: {mean_m_s: [1.5, 0.5, 0.0], gust_std_m_s: 1.5, gust_time_constant_s: 0.5}
mismatch: {payload_mass_kg: 0.45}
