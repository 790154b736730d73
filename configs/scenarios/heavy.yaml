description: staircase with a 0.45 kg payload while the model assumes 0.32 kg
reference: {name: staircase}
mismatch: {payload_mass_kg: 0.45}
