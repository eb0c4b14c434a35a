design: [0.2, 0]
force_min: 0
