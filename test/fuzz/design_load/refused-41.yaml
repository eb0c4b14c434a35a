design: [0.2, 0]
force_min: 0.5
force_max: 0.4
