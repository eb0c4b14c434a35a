design:
