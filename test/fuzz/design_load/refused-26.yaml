design: [0.2, 0]
  length: 0.03
