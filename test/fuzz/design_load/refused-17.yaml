design: 0.2
