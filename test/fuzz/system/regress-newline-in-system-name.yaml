System_Name: "a\nb"
Coil_List: [c1, Field_Offset, c2]
c1:
  Source_List: [a, b]
  a: {A_Coeff: [0.001, 0.01, 0.1], B_Coeff: ~, Source_Direction: [0, 0, 1], Source_Position: [0, 0, 0]}
  b: {B_Coeff: [1e-6, 1e-8, 1e-10, 1e-12], Source_Direction: [1, 1, 0], Source_Position: [0.2, 0, 0]}
c2:
  Source_List: [a]
  a: {B_Coeff: [-2e-6], Source_Direction: [0, 1, 0], Source_Position: [0, -0.2, 0.1]}
Field_Offset:
  Source_List: [o]
  o: {A_Coeff: [0.002], Source_Direction: [1, 0, 0], Source_Position: [0, 0, 0]}
Workspace_Dimensions: [[-0.05, 0.05], [-0.05, 0.05], [-0.05, 0.05]]
#%limits
max_currents: [10, 20]
