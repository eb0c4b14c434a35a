design:
- 0.2
- 0
force_max: 0.3
