design: [0.2, 0]
max_field: 0x10
