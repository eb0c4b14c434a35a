design:
  - 0.7
