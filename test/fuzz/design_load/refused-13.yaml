design: [0.2, , 1]
