design: [0.2, 0, 1]
elements: 100
