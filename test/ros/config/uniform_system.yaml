# An exactly uniform system for the 3-D ~plan test (plan3.test): each coil an interior order-1 source whose field is
# -c z per ampere everywhere, without a gradient; with c = -1 mT/A the currents are the field in mT along x, y and z.
System_Name: Uniform
Coil_List:
  - Coil_x
  - Coil_y
  - Coil_z
Coil_x:
  Source_List:
    - Src_0
  Src_0:
    A_Coeff:
      - -0.001
    B_Coeff: ~
    Source_Direction:
      - 1
      - 0
      - 0
    Source_Position:
      - 0
      - 0
      - 0
Coil_y:
  Source_List:
    - Src_0
  Src_0:
    A_Coeff:
      - -0.001
    B_Coeff: ~
    Source_Direction:
      - 0
      - 1
      - 0
    Source_Position:
      - 0
      - 0
      - 0
Coil_z:
  Source_List:
    - Src_0
  Src_0:
    A_Coeff:
      - -0.001
    B_Coeff: ~
    Source_Direction:
      - 0
      - 0
      - 1
    Source_Position:
      - 0
      - 0
      - 0
Workspace_Dimensions: [[-0.05, 0.05], [-0.05, 0.05], [-0.05, 0.05]]
