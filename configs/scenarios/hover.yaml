description: hold (0, 0, 1.5) for 20 s from a 0.2 m offset on each axis
reference: {name: hover}
initial_offset_m: [0.2, 0.2, 0.2]
