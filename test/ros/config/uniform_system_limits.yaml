# 60 A per coil of uniform_system.yaml: 60 mT along each axis.
max_currents: [60, 60, 60]
