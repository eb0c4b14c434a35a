// The current state of the catheter, the start of ~plan and of the direct move that ~reach judges. Knows nothing of
// ROS: it takes what the field controller reports (~field_state) or where a published trajectory ends, and answers
// in core structs and sentences, so that it is tested without a master.
#ifndef MSCR_PLANNER_NODE_STATE_TRACKER_H
#define MSCR_PLANNER_NODE_STATE_TRACKER_H

#include <memory>
#include <string>

#include "mscr/mscr_catheter.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_rod.h"

namespace mscr_planner
{

class StateTracker
{
public:
  // For the plain rod `plain` (not owned; it must outlive the tracker) with the path spec (the rate limits and the
  // shaft) and the solver parameters, over the node's advances [advance_min, advance_max] [m], the field limited to
  // max_field [T]. The state starts at zero field at advance_min, in the ramp state (the straight rod). Throws
  // std::bad_alloc when its kit (for the direct move) cannot be made.
  StateTracker(const mscr_rod* plain, const mscr_path_spec& spec, const mscr_params& params, double advance_min,
               double advance_max, double max_field);

  // Where the catheter is: its field, direction, bending plane and advance.
  const mscr_path_point& current() const { return current_; }
  // [rad] Which equilibrium it is in: the tip angle in the bending plane of current().azimuth of the state followed
  // there continuously; NAN when that is unknown (the followed state snapped), meaning the ramp state of the field.
  double tipAngle() const { return tip_angle_; }
  // The current state as the start of a path.
  mscr_path_start start() const;
  // The commanded state: where the field controller was last told or said the catheter is, the start of ~execute.
  // Zero field at advance_min at first, then each field apply() takes and each end (or hold) reached() takes; a plan
  // that is only published (arrive()) leaves it alone, so that it can still be executed from where it starts.
  const mscr_path_start& commanded() const { return commanded_; }
  // The path spec every path from here is planned with (the rate limits, the shaft).
  const mscr_path_spec& spec() const { return spec_; }

  // A trajectory that ends at `at` in the equilibrium of tip_angle [rad] was published: that is the current state.
  void arrive(const mscr_path_point& at, double tip_angle);
  // A trajectory was streamed (~execute) to `at`, in the equilibrium of tip_angle [rad], its end or where it was
  // stopped and held: that is both the current and the commanded state.
  void reached(const mscr_path_point& at, double tip_angle);

  // The field controller applied `field` [T] (a vector in the clamp's frame) at `advance` [m]. "" when it became the
  // current state, in the equilibrium followed from the previous state along the straight line to it (what a
  // controller that steps the field does) when it stays stable all the way, else in its ramp state, and then
  // *warning says why (it snapped, or could not be followed). Otherwise the sentence that says why it was refused
  // (not finite, above max_field, an advance outside the range) and the state is kept.
  std::string apply(const double field[3], double advance, std::string* warning);

  // The direct move from the current state to `to` (the field vector and advance interpolated): safe when it stays
  // stable in 3-D and arrives at the equilibrium of `to`; *message says how it goes (its time, or where and how it
  // snaps). The core's direct check on the tracker's own kit: no plan is made and nothing is allocated.
  bool directMove(const mscr_path_point& to, std::string* message);

private:
  struct KitDeleter {
    void operator()(mscr_catheter* c) const { mscr_catheter_free(c); }
  };
  const mscr_rod* plain_;
  std::unique_ptr<mscr_catheter, KitDeleter> kit_;  // for the direct move, over [0, advance_max]
  mscr_path_spec spec_;
  mscr_params params_;
  double advance_min_, advance_max_, max_field_;
  mscr_path_point current_;
  double tip_angle_;
  mscr_path_start commanded_;
};

// "" when advance [m] lies in the node's range [lo, hi], else the sentence that says why not (what names it).
std::string checkAdvance(const char* what, double advance, double lo, double hi);

// A point of a path: the field [T] at field_angle [rad] in the plane of azimuth [rad], at advance [m].
mscr_path_point pathPoint(double field, double field_angle, double azimuth, double advance);

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_STATE_TRACKER_H
