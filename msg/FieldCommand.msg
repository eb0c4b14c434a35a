# The uniform field a field controller should apply (REP 103: SI units, radians), expressed in the planner's frame_id.
# Published on ~field_command after every successful ~reach (the step-1 field B1) and ~contact (the step-2 field B2).
std_msgs/Header header
geometry_msgs/Vector3 field  # [T] B = strength (cos angle, sin angle cos azimuth, sin angle sin azimuth)
float64 strength             # [T] |B|
float64 angle                # [rad] field direction psi in the bending plane, from +x, counter-clockwise positive
float64 azimuth              # [rad] azimuth of the bending plane about +x, from the x-y plane
float64 advance              # [m] how far the catheter's shaft is advanced beyond the clamp
