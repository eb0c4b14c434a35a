# Test design file: a uniform tolerance of zero (the uniform model would always be warned about). The node must
# refuse it at startup.
design: [0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1]   # particle volume fraction of each voxel, clamp first; 1 = rigid magnet
diameter: 0.003              # [m] rod diameter
matrix_shear_modulus: 400000.0   # [Pa] shear modulus G0 of the polymer matrix
particle_magnetization: 640000.0 # [A/m] remanent magnetisation M0 of the particles
elements: 100                # finite-difference elements K (a multiple of the voxel count)
max_field: 0.08              # [T] largest field the navigation system may command
force_min: 0.1               # [N] lower edge of the clinical contact force band
force_max: 0.4               # [N] upper edge of the clinical contact force band
length: 0.03                 # [m]
uniform_tolerance: 0.0     # [m]
