# mscr_planner design file: the built-in default, the paper's optimum design.
# Loaded by the node as its private parameters and by `mscr --design-file`. SI units.
design: [0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1]   # particle volume fraction of each voxel, clamp first; 1 = rigid magnet
length: 0.03                 # [m] length of the magnetic distal portion
diameter: 0.003              # [m] rod diameter
matrix_shear_modulus: 400000.0   # [Pa] shear modulus G0 of the polymer matrix
particle_magnetization: 640000.0 # [A/m] remanent magnetisation M0 of the particles
elements: 100                # finite-difference elements K (a multiple of the voxel count)
max_field: 0.08              # [T] largest field the navigation system may command
force_min: 0.1               # [N] lower edge of the clinical contact force band
force_max: 0.4               # [N] upper edge of the clinical contact force band
# The catheter's advance and its shaft; without these keys the magnetic portion starts at the clamp (the paper):
# advance: 0.006             # [m] shaft length beyond the clamp
# shaft_shear_modulus: 400000.0  # [Pa] shear modulus of the soft shaft (default: the matrix's)
# shaft_diameter: 0.003      # [m] diameter of the soft shaft (default: the rod's)
# shaft_rigid: false         # true: the shaft does not bend and only moves the magnetic portion
