# eight_coils: an 8-coil system of the OctoMag / CardioMag class
# An example navigation system of the mscr_planner project (BSD-3-Clause), in the multipole (MPEM) calibration
# format of ETH's mag_manip: one dipole (B_Coeff of order 1, T m^3/A) per coil, made by scripts/make_systems.py
# (see docs/system.md). Not the calibration of any real system: point the planner at your own system's file.
System_Name: eight_coils_example
Coil_List:
  - coil_1
  - coil_2
  - coil_3
  - coil_4
  - coil_5
  - coil_6
  - coil_7
  - coil_8
coil_1:
  Source_List:
    - dipole
  dipole:
    A_Coeff: ~
    B_Coeff: [1.6875e-06]
    Source_Direction: [0.707106781187, 0, 0.707106781187]
    Source_Position: [-0.106066017178, 0, -0.106066017178]
coil_2:
  Source_List:
    - dipole
  dipole:
    A_Coeff: ~
    B_Coeff: [1.6875e-06]
    Source_Direction: [0.664463024389, 0.664463024389, -0.342020143326]
    Source_Position: [-0.0996694536583, -0.0996694536583, 0.0513030214989]
coil_3:
  Source_List:
    - dipole
  dipole:
    A_Coeff: ~
    B_Coeff: [1.6875e-06]
    Source_Direction: [0, 0.707106781187, 0.707106781187]
    Source_Position: [0, -0.106066017178, -0.106066017178]
coil_4:
  Source_List:
    - dipole
  dipole:
    A_Coeff: ~
    B_Coeff: [1.6875e-06]
    Source_Direction: [-0.664463024389, 0.664463024389, -0.342020143326]
    Source_Position: [0.0996694536583, -0.0996694536583, 0.0513030214989]
coil_5:
  Source_List:
    - dipole
  dipole:
    A_Coeff: ~
    B_Coeff: [1.6875e-06]
    Source_Direction: [-0.707106781187, 0, 0.707106781187]
    Source_Position: [0.106066017178, 0, -0.106066017178]
coil_6:
  Source_List:
    - dipole
  dipole:
    A_Coeff: ~
    B_Coeff: [1.6875e-06]
    Source_Direction: [-0.664463024389, -0.664463024389, -0.342020143326]
    Source_Position: [0.0996694536583, 0.0996694536583, 0.0513030214989]
coil_7:
  Source_List:
    - dipole
  dipole:
    A_Coeff: ~
    B_Coeff: [1.6875e-06]
    Source_Direction: [0, -0.707106781187, 0.707106781187]
    Source_Position: [0, 0.106066017178, -0.106066017178]
coil_8:
  Source_List:
    - dipole
  dipole:
    A_Coeff: ~
    B_Coeff: [1.6875e-06]
    Source_Direction: [0.664463024389, -0.664463024389, -0.342020143326]
    Source_Position: [-0.0996694536583, 0.0996694536583, 0.0513030214989]
Workspace_Dimensions: [[-0.05, 0.05], [-0.05, 0.05], [-0.05, 0.05]]
#%limits
# eight_coils_limits: 16 A per coil
# An example navigation system of the mscr_planner project (BSD-3-Clause), in the multipole (MPEM) calibration
# format of ETH's mag_manip: one dipole (B_Coeff of order 1, T m^3/A) per coil, made by scripts/make_systems.py
# (see docs/system.md). Not the calibration of any real system: point the planner at your own system's file.
system_name: eight_coils_example
num_electromagnets: 8
max_currents: [16, 16, 16, 16, 16, 16, 16, 16]
