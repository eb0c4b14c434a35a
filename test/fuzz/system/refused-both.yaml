System_Name: x
Coil_List: [a]
a: {Source_List: [S], S: {A_Coeff: [1], B_Coeff: [1], Source_Direction: [1,0,0], Source_Position: [0,0,0]}}
