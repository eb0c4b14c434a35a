# The coil currents of the navigation system that make the field of a FieldCommand at the clamp. Published on
# ~coil_currents beside every ~field_command, with the FieldCommand's header, when a system of coils is loaded
# (~system_calibration); with the ideal system (no calibration, the default) nothing is published.
std_msgs/Header header
string[] coil_names  # the coils in the order of the calibration's Coil_List (offsets are not coils)
float64[] currents   # [A] one per coil: the system's backward model of the field, turned into ~system_frame, at the
                     # clamp (~frame_id's origin placed in ~system_frame by tf)
