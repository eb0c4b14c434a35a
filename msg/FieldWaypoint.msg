# One waypoint of a FieldTrajectory: the field and the advance to be applied at time_from_start after the
# trajectory's header.stamp (the field controller interpolates linearly between waypoints; they are at most one tip
# step apart, ~tip_step of the core's path spec).
duration time_from_start      # [s] from the start of the trajectory
geometry_msgs/Vector3 field   # [T] B in the trajectory's frame_id
float64 advance               # [m] how far the catheter's shaft is advanced beyond the clamp
float64[] currents            # [A] the navigation system's coil currents that make `field` at the clamp, in the order
                              # of the plan's coil_names (empty for the ideal system)
