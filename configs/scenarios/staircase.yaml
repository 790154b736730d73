description: 8-waypoint staircase, 2 s C4 moves and 6 s holds (65 s, 13,000 cycles)
reference: {name: staircase}
