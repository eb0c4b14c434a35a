// ~reach (and reach to press) and ~contact in the coils' real field: with a navigation system of coils
// (~system_calibration) and ~uniform_model false, the answers are the 3-D rod's (mscr_rod3.h) in the field the coils
// make along it, and the unknowns are the coil currents (mscr_currents.h): reach searches the field at the clamp whose
// backward-model currents put the 3-D tip on the target, and the press raises the same currents together (c I,
// c >= 1, within the coils' limits) until the pinned 3-D tip pushes with the force. Beside each answer the uniform
// model's tip for the answer's field at the clamp, and for reach how far the uniform model's own answer misses.
// The ideal system, or ~uniform_model true, keeps the uniform answers of reach_service.cpp and contact_service.cpp.
#ifndef MSCR_PLANNER_NODE_REACH3_SERVICE_H
#define MSCR_PLANNER_NODE_REACH3_SERVICE_H

#include <geometry_msgs/Point.h>

#include "mscr/mscr_currents.h"
#include "mscr/mscr_reach.h"
#include "mscr_planner/Contact.h"
#include "mscr_planner/Reach.h"
#include "system.h"

namespace mscr_planner {

class NodeCore;

class Reach3 {
public:
  // For core's system of coils (not the ideal one); core outlives this object.
  explicit Reach3(NodeCore &core);

  // The 3-D reach of target [m] (in frame_id, checked by the caller) with press [N] (0: none) over the advances
  // [lo, hi] [m], the clamp placed (NavigationSystem::place) and the coils' field limit there (for the uniform start);
  // command: publish the answer's field and currents and make it the start of ~contact from_last_reach. Fills every
  // field of response but target_in_frame. Takes the core's mutex only to publish.
  void reach(const geometry_msgs::Point &target, double press, double lo, double hi, const ClampPlacement &clamp,
             const mscr_field_limit *limit, bool command, Reach::Response &response);

  // The 3-D ~contact of request (its force, advance and field_strength checked by the caller) at the clamp placed:
  // from the last commanded 3-D reach, or from the currents of the step-1 field given at the clamp.
  void contact(const Contact::Request &request, const ClampPlacement &clamp, Contact::Response &response);

private:
  NodeCore &core_;
  // The last commanded 3-D reach (under the core's mutex): the field of its currents at its clamp, and its advance.
  struct Last {
    mscr_field3_system field = {};
    ClampPlacement clamp;
    double advance = 0.0; // [m]
    bool have = false;
  } last_;
};

} // namespace mscr_planner

#endif // MSCR_PLANNER_NODE_REACH3_SERVICE_H
