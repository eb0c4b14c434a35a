# The estimate of the model's mismatch (docs/loop.md), published latched on ~model_estimate after each update. The
# catheter under the commanded field B is taken to hold the model's equilibrium of the field ratio (B + field_offset):
# in a uniform field the magnetisation and the stiffness enter only through the ratio of their scales.
std_msgs/Header header
float64 ratio                        # [1] (A M scale) / (EI scale); 1 for the model as designed
geometry_msgs/Vector3 field_offset   # [T] added to every commanded field, in header.frame_id
float64[16] covariance               # row-major over (ratio, offset x, y, z) [1, T]
uint32 measurements                  # measured tips taken since the node started or a goal reset the estimate
