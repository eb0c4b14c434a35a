design: [0.2, 0]]
