length: 0.03
