---
# a comment line
elements: 30   # K

design:
  - 0.1
  # a comment inside the list
  - 1

  - 0.4 # last
length: 2.5e-2
max_field: .05
