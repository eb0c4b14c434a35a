# Test design file: the default design with numbers written with exponents and as integers, which YAML 1.1
# reads partly as text (3e-2) and partly as integers (400000). The node must accept it as the design file loader does.
design: [0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1]   # particle volume fraction of each voxel, clamp first; 1 = rigid magnet
length: 3e-2
diameter: 3.0E-3
matrix_shear_modulus: 400000
particle_magnetization: 640000.0 # [A/m] remanent magnetisation M0 of the particles
elements: 100                # finite-difference elements K (a multiple of the voxel count)
max_field: 8e-2
force_min: 0.1               # [N] lower edge of the clinical contact force band
force_max: 0.4               # [N] upper edge of the clinical contact force band
