design:
length: 0.03
