description: staircase with UAV 1 at 85 % rotor efficiency
reference: {name: staircase}
disturbances:
  rotor_efficiency: [0.85, 1.0]
