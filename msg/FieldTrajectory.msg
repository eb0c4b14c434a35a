# A path of fields and advances from the current state to a goal, timed under the node's rate limits (~max_field_rate,
# ~max_turn_rate, ~max_advance_rate). Published latched on ~field_trajectory after every successful ~plan; the first
# waypoint is the current state, the last the goal.
std_msgs/Header header
FieldWaypoint[] waypoints
