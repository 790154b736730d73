description: staircase with 1.5 m/s mean wind and 1.5 m/s gusts (0.5 s correlation)
reference: {name: staircase}
disturbances:
  wind: {mean_m_s: [1.5, 0.5, 0.0], gust_std_m_s: 1.5, gust_time_constant_s: 0.5}
