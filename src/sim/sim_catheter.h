// The simulated catheter of mscr_sim_node, without ROS: a rod whose model may differ from the planner's (stiffness
// and magnetisation scaled, an offset on every field), moved quasi-statically by the commanded fields with the core's
// path follower, and jumping to the stable state it lands in where its equilibrium snaps. No physics of its own: the
// follower (mscr_path_follow), the equilibria at a field with both stability verdicts (mscr_equilibria) and the
// shot of a state (mscr_equilibrium_state) are the core's.
#ifndef MSCR_PLANNER_SIM_SIM_CATHETER_H
#define MSCR_PLANNER_SIM_SIM_CATHETER_H

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "mscr/mscr_catheter.h"
#include "mscr/mscr_equilibria.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_rod.h"

namespace mscr_sim
{

// How the simulated catheter differs from the planner's model; the defaults are the planner's model itself.
struct SimModel {
  double stiffness_scale = 1.0;               // [1] multiplies every EI: the magnetic portion's and the shaft's
  double magnetization_scale = 1.0;           // [1] multiplies every A M
  double field_offset[3] = {0.0, 0.0, 0.0};   // [T] added to every commanded field, in the clamp's frame
};

// Scale the model of a plain rod (not advanced) and of its shaft in place: every EI (rod->stiffness and the joints'
// rod->bending) times stiffness_scale, the joints' compliance (l_i ds / bending[i]) divided by it, the shaft's shear
// modulus times it (its EI, 3 G_s pi D_s^4 / 64, is built from it when the rod is advanced), and every A M
// (rod->moment) times magnetization_scale. Rigid joints stay rigid (INFINITY and 0 are kept). Both scales must be
// positive and finite (the sim's parameters check them).
void scaleRodModel(mscr_rod* rod, mscr_shaft* shaft, double stiffness_scale, double magnetization_scale);

// A snap of the simulated catheter: the followed equilibrium lost its stability on the way to a commanded field, and
// the rod jumped to the stable state it lands in at that field.
struct SnapEvent {
  mscr_snap_kind kind = MSCR_SNAP_NONE;  // fold (in the plane) or out_of_plane
  mscr_path_point at{};                 // the first field found unstable (offset included), in the state's plane
  double field_vector[3] = {0.0, 0.0, 0.0};  // [T] that field as a vector
  double tip_before[3] = {0.0, 0.0, 0.0};    // [m] the last stable state on the followed branch
  double tip_angle_before = 0.0;             // [rad] its tip angle in the plane of at.azimuth
  double tip_after[3] = {0.0, 0.0, 0.0};     // [m] the state it lands in, at the field `at`
  double tip_angle_after = 0.0;              // [rad] in the plane of at.azimuth
  bool ramp_fallback = false;  // no equilibrium at `at` is stable in 3-D: it was taken as the ramp state there
};

// Which equilibrium a snap lands in, among the n equilibria at the snap's field (mscr_equilibria, sorted by tip
// angle): the index of the one the lost state's unstable mode carries it to, or n when none is stable in 3-D. Only
// states stable in the plane and out of it are candidates. An out-of-plane loss rotates the state about the clamp's
// axis: half a turn takes a planar state of tip angle t into the same plane with tip angle -t, and it lands in the
// candidate nearest to -tip_angle_before. A fold ends the branch in the plane, and the rod goes on the way its tip
// angle was moving (direction: the sign of that motion, 0 when unknown): the nearest candidate beyond
// tip_angle_before in that direction, or the nearest one when there is none beyond. Ties go to the ramp state.
size_t landingIndex(const mscr_equilibrium* equilibria, size_t n, mscr_snap_kind kind, double tip_angle_before,
                    double direction);

// Most snaps one command may cause before the simulator gives up on it (each snap is followed by the rest of the way).
const int kSnapsPerCommandMax = 8;

class SimCatheter
{
public:
  // For the design's plain rod `plain` (copied, then scaled by the model: scaleRodModel), with the planner's path
  // spec (its shaft scaled likewise; its steps and resolution are the follower's) and solver parameters, over the
  // advances [advance_min, advance_max] [m]; commanded fields up to max_field [T] are taken (the solver's own limit
  // is raised by |field_offset| so that every one of them, offset added, is solved). It starts at zero field at
  // advance_min, straight. Throws std::bad_alloc without memory, std::invalid_argument for a range or model the
  // core refuses.
  SimCatheter(const mscr_rod& plain, const mscr_path_spec& spec, const mscr_params& params, const SimModel& model,
              double advance_min, double advance_max, double max_field);

  // Move to the commanded field [T] (a vector in the clamp's frame; the model's offset is added here) at advance
  // [m]: the equilibrium is followed from the current state along the straight line to it (the field vector and the
  // advance interpolated, what a controller that steps the field does). Where the followed state loses stability the
  // rod lands in the state landingIndex picks at that field, *snaps receives the event, and the rest of the way is
  // followed from there. "" when the command was carried out; otherwise the sentence that says why not (a field
  // that is not finite or above max_field, an advance outside the range, a way the follower cannot follow, more than
  // kSnapsPerCommandMax snaps), and then the state stays the last one reached (before the command, or where it
  // landed after a snap).
  std::string command(const double field[3], double advance, std::vector<SnapEvent>* snaps);

  // Where it is: the applied field (offset included) and advance, and the equilibrium's tip angle in the plane of
  // state().at.azimuth (NAN before the first command: the straight rod of zero field).
  const mscr_path_start& state() const { return state_; }
  // [m] The tip in 3-D, in the clamp's frame.
  const double* tip() const { return tip_; }
  // The rod at the current advance (scaled), and its planar state in the bending plane of state().at.azimuth.
  const mscr_rod& rod() const { return *kit_->rod; }
  const mscr_state& shape() const { return *kit_->free_state; }
  // The scaled plain rod and the path spec the simulator follows with (its shaft scaled).
  const mscr_rod& plainRod() const { return *plain_; }
  const mscr_path_spec& spec() const { return spec_; }
  // Snaps since the start.
  unsigned snapCount() const { return snap_count_; }

private:
  struct Deleter {
    void operator()(mscr_rod* r) const { mscr_rod_free(r); }
    void operator()(mscr_catheter* c) const { mscr_catheter_free(c); }
  };
  // Solve the whole state of state_ on the kit (its shape and tip); the sentence of a failure, else "".
  std::string settle();
  // Land after `snap`, whose last stable state came after `previous_tip_angle` on the way: the event, and the new
  // start at the snap's field.
  std::string land(const mscr_path_snap& snap, double previous_tip_angle, SnapEvent* event);

  std::unique_ptr<mscr_rod, Deleter> plain_;
  std::unique_ptr<mscr_catheter, Deleter> kit_;
  mscr_path_spec spec_;
  mscr_params params_;
  SimModel model_;
  double advance_min_, advance_max_, max_field_;
  mscr_path_start state_;
  double tip_[3];
  unsigned snap_count_ = 0;
  std::vector<mscr_equilibrium> equilibria_;
};

}  // namespace mscr_sim

#endif  // MSCR_PLANNER_SIM_SIM_CATHETER_H
