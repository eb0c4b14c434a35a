# three_coils: a 3-coil system of the Navion class
# An example navigation system of the mscr_planner project (BSD-3-Clause), in the multipole (MPEM) calibration
# format of ETH's mag_manip: one dipole (B_Coeff of order 1, T m^3/A) per coil, made by scripts/make_systems.py
# (see docs/system.md). Not the calibration of any real system: point the planner at your own system's file.
System_Name: three_coils_example
Coil_List:
  - coil_1
  - coil_2
  - coil_3
coil_1:
  Source_List:
    - dipole
  dipole:
    A_Coeff: ~
    B_Coeff: [4.2734375e-06]
    Source_Direction: [0.466790213249, 0.808504365822, 0.358367949545]
    Source_Position: [-0.116697553312, -0.202126091456, -0.0895919873863]
coil_2:
  Source_List:
    - dipole
  dipole:
    A_Coeff: ~
    B_Coeff: [4.2734375e-06]
    Source_Direction: [-0.933580426497, 0, 0.358367949545]
    Source_Position: [0.233395106624, 0, -0.0895919873863]
coil_3:
  Source_List:
    - dipole
  dipole:
    A_Coeff: ~
    B_Coeff: [4.2734375e-06]
    Source_Direction: [0.466790213249, -0.808504365822, 0.358367949545]
    Source_Position: [-0.116697553312, 0.202126091456, -0.0895919873863]
Workspace_Dimensions: [[-0.06, 0.06], [-0.06, 0.06], [-0.06, 0.06]]
