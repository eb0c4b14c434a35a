# The uniform field a field controller should apply (REP 103: SI units, radians), expressed in the planner's frame_id.
# Published on ~field_command after every successful ~reach (the step-1 field B1) and ~contact (the step-2 field B2).
std_msgs/Header header
geometry_msgs/Vector3 field  # [T] B = strength (cos angle, sin angle, 0)
float64 strength             # [T] |B|
float64 angle                # [rad] field direction psi, from +x, counter-clockwise positive
