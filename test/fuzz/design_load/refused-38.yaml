design: [0.2, 0]
elements: 0
