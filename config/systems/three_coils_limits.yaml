# three_coils_limits: 35 A per coil
# An example navigation system of the mscr_planner project (BSD-3-Clause), in the multipole (MPEM) calibration
# format of ETH's mag_manip: one dipole (B_Coeff of order 1, T m^3/A) per coil, made by scripts/make_systems.py
# (see docs/system.md). Not the calibration of any real system: point the planner at your own system's file.
system_name: three_coils_example
num_electromagnets: 3
max_currents: [35, 35, 35]
