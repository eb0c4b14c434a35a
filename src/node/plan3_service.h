// ~plan in the coils' real field: with a navigation system of coils (~system_calibration) and ~uniform_model false,
// the plan is the core's 3-D rule (mscr_rod3_plan_compute): the goal is the 3-D reach's field with currents for the
// target, each of the uniform planner's routes is followed in 3-D in the field the coils make along the rod with the
// full Hessian's verdict, and the route is chosen by the 3-D verdicts. The reply keeps the uniform reply's fields,
// with the 3-D rod's verdicts, tips and snap, and the uniform model's verdict and goal tip beside them.
// The ideal system, or ~uniform_model true, keeps the uniform plan of plan_service.cpp.
#ifndef MSCR_PLANNER_NODE_PLAN3_SERVICE_H
#define MSCR_PLANNER_NODE_PLAN3_SERVICE_H

#include <mutex>

#include <geometry_msgs/Point.h>
#include <std_msgs/Header.h>

#include "mscr/mscr_path.h"
#include "mscr_planner/Plan.h"
#include "system.h"

namespace mscr_planner
{

class NodeCore;

// Plan with the 3-D rule from start to the target [m] (in frame_id, checked by the caller) on route, with spec (the
// node's, its system and clamp set from clamp), at one advance: request's fixed advance when given, else the start's.
// Call with lock holding the core's mutex: it is released while the core plans (seconds with eight coils, so that the
// other services and ~field_state are served meanwhile) and held again on return; a current state changed meanwhile
// (~field_state, ~execute) makes a plan stale: SOLVER_FAILED, nothing published, plan again (a refusal keeps its own
// status). Fills the reply's plan fields (status, message, route, verdicts, trajectory,
// tracks, goal, snap, model, uniform_safe, uniform_goal_tip, routes_3d) but start, start_tip_angle and
// target_in_frame, shows the plan on the markers, and returns true when the plan is safe in 3-D: then *end is the
// chosen route's last waypoint (its point and the uniform model's tip angle), for the current state.
bool planRod3(NodeCore& core, std::unique_lock<std::mutex>& lock, const Plan::Request& request,
              const geometry_msgs::Point& target, mscr_route route, const mscr_path_spec& spec,
              const mscr_path_start& start, const ClampPlacement& clamp, const std_msgs::Header& header,
              Plan::Response& response, mscr_path_waypoint* end);

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_PLAN3_SERVICE_H
