design: [0.2, 0]
lenght: 0.03
