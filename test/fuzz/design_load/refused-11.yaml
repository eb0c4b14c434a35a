design: [0.2, nan]
