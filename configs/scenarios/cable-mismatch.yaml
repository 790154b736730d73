description: figure-eight with true cable lengths 1.05 m and 0.95 m (model 1.0 m)
reference: {name: figure8}
mismatch: {cable_length_m: [1.05, 0.95]}
