description: figure-eight x=1.5 sin(pi t/2), y=0.7 sin(pi t), 4 s ramp + 4 periods
reference: {name: figure8}
