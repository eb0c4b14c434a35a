# Test limits file for the 3-coil example (config/systems/three_coils.yaml): 100 A per coil, enough for the 3-D rod
# to press with 0.1 N at the clamp of reach3.test, where the example's own 35 A fall short.
max_currents: [100, 100, 100]
