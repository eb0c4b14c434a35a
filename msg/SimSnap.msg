# A snap of the simulated catheter of mscr_sim_node, published on its ~snap: on the way to a commanded field its
# equilibrium lost its stability, and it jumped to the stable state it lands in at that field (docs/sim.md).
std_msgs/Header header          # the time the command that caused it was applied; frame: the clamp's (~frame_id)
string kind                     # "fold" (in the bending plane) or "out_of_plane" (about the clamp's axis)
geometry_msgs/Vector3 field     # [T] the first field found unstable on the way, the simulator's offset included
float64 azimuth                 # [rad] the bending plane of the tip angles below, about +x from the x-y plane
float64 advance                 # [m]
geometry_msgs/Point tip_before  # [m] the last stable state's tip on the followed branch
float64 tip_angle_before        # [rad]
geometry_msgs/Point tip_after   # [m] the tip of the state it lands in
float64 tip_angle_after         # [rad]
bool ramp_fallback              # no equilibrium at that field is stable in 3-D: the field's ramp state was taken
uint32 count                    # snaps since the simulator started
