#include "sim_catheter.h"

#include <cmath>
#include <new>
#include <stdexcept>

#include "format.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_status.h"

namespace mscr_sim
{

namespace
{

const double kPi = 3.14159265358979323846;

struct TrackDeleter {
  void operator()(mscr_path_track* t) const { mscr_path_track_free(t); }
};

using mscr_planner::format;

double norm3(const double v[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// The angle a - b in (-pi, pi].
double angleBetween(double a, double b)
{
  double d = std::remainder(a - b, 2.0 * kPi);
  if (d <= -kPi) d += 2.0 * kPi;
  return d;
}

}  // namespace

void scaleRodModel(mscr_rod* rod, mscr_shaft* shaft, double stiffness_scale, double magnetization_scale)
{
  for (size_t i = 0; i < rod->n_elements; ++i) {
    rod->stiffness[i] *= stiffness_scale;  // INFINITY (a rigid element) stays INFINITY
    rod->bending[i] *= stiffness_scale;
    rod->compliance[i] /= stiffness_scale;  // 0 (a rigid joint) stays 0
    rod->moment[i] *= magnetization_scale;
  }
  shaft->shear_modulus *= stiffness_scale;
}

size_t landingIndex(const mscr_equilibrium* equilibria, size_t n, mscr_snap_kind kind, double tip_angle_before,
                    double direction)
{
  const bool swing = kind == MSCR_SNAP_OUT_OF_PLANE;
  const double aim = swing ? -tip_angle_before : tip_angle_before;
  size_t best = n;
  double best_gap = INFINITY;
  for (int pass = 0; pass < 2 && best == n; ++pass) {
    // A fold first looks beyond the lost state in the direction it moved; the second pass takes any candidate.
    const bool ahead_only = !swing && direction != 0.0 && pass == 0;
    for (size_t i = 0; i < n; ++i) {
      const mscr_equilibrium& e = equilibria[i];
      if (!e.stable_in_plane || !e.stable_out_of_plane) continue;
      if (ahead_only && (e.tip_angle - tip_angle_before) * direction <= 0.0) continue;
      const double gap = std::fabs(e.tip_angle - aim);
      if (gap < best_gap || (gap == best_gap && e.ramp)) {
        best = i;
        best_gap = gap;
      }
    }
  }
  return best;
}

SimCatheter::SimCatheter(const mscr_rod& plain, const mscr_path_spec& spec, const mscr_params& params,
                         const SimModel& model, double advance_min, double advance_max, double max_field)
    : plain_(mscr_rod_clone(&plain)),
      spec_(spec),
      params_(params),
      model_(model),
      advance_min_(advance_min),
      advance_max_(advance_max),
      max_field_(max_field),
      tip_{0.0, 0.0, 0.0},
      equilibria_(MSCR_EQUILIBRIA_MAX)
{
  if (!plain_) throw std::bad_alloc();
  if (!(model.stiffness_scale > 0.0 && std::isfinite(model.stiffness_scale) && model.magnetization_scale > 0.0 &&
        std::isfinite(model.magnetization_scale)))
    throw std::invalid_argument("the stiffness and magnetization scales must be positive and finite");
  if (!(std::isfinite(advance_min) && advance_min >= 0.0 && advance_max >= advance_min && std::isfinite(max_field) &&
        max_field > 0.0))
    throw std::invalid_argument("the advances must be 0 <= advance_min <= advance_max and max_field positive");
  scaleRodModel(plain_.get(), &spec_.shaft, model.stiffness_scale, model.magnetization_scale);
  params_.max_field = max_field + norm3(model.field_offset);
  char why[256] = "";
  if (mscr_catheter_check(plain_.get(), &spec_.shaft, advance_max, why, sizeof why) != MSCR_OK)
    throw std::invalid_argument(why);
  kit_.reset(mscr_catheter_alloc(plain_.get(), &spec_.shaft, advance_max));
  if (!kit_) throw std::bad_alloc();
  state_.at.field = 0.0;
  state_.at.field_angle = 0.0;
  state_.at.azimuth = 0.0;
  state_.at.advance = advance_min;
  state_.tip_angle = NAN;  // the straight rod of zero field, its ramp state
  const std::string failed = settle();
  if (!failed.empty()) throw std::invalid_argument(failed);
}

std::string SimCatheter::settle()
{
  char why[256] = "";
  mscr_status st = mscr_catheter_set_advance(kit_.get(), state_.at.advance, why, sizeof why);
  if (st != MSCR_OK) return why;
  const mscr_path_point& at = state_.at;
  if (std::isnan(state_.tip_angle))
    st = mscr_shape_solve(kit_->rod, at.field, at.field_angle, &params_, kit_->scratch, kit_->free_state);
  else
    st = mscr_equilibrium_state(kit_->rod, at.field, at.field_angle, state_.tip_angle, &params_, kit_->scratch,
                                kit_->free_state);
  if (st != MSCR_OK) return mscr_strerror(st);
  mscr_space_from_plane(kit_->free_state->tip_x, kit_->free_state->tip_y, at.azimuth, tip_);
  return "";
}

std::string SimCatheter::land(const mscr_path_snap& snap, double previous_tip_angle, SnapEvent* event)
{
  event->kind = snap.kind;
  event->at = snap.at;
  for (int k = 0; k < 3; ++k) {
    event->field_vector[k] = snap.field_vector[k];
    event->tip_before[k] = snap.before.tip[k];
  }
  // The tip angles in the plane of the snap's field: the other description of the same plane flips their sign.
  const double flip = std::fabs(angleBetween(snap.at.azimuth, snap.before.at.azimuth)) > 0.5 * kPi ? -1.0 : 1.0;
  const double before = flip * snap.before.tip_angle;
  const double direction =
      std::isfinite(previous_tip_angle) ? (before > flip * previous_tip_angle) - (before < flip * previous_tip_angle)
                                        : 0.0;
  event->tip_angle_before = before;

  char why[256] = "";
  mscr_status st = mscr_catheter_set_advance(kit_.get(), snap.at.advance, why, sizeof why);
  if (st != MSCR_OK) return why;
  mscr_equilibria_spec es;
  mscr_equilibria_spec_default(&es);
  size_t count = 0;
  st = mscr_equilibria(kit_->rod, snap.at.field, snap.at.field_angle, &es, &params_, kit_->scratch,
                       equilibria_.data(), equilibria_.size(), &count, kit_->pinned_state);
  if (st != MSCR_OK)
    return format("the equilibria at the snap's field (%g T, %g rad) could not be found: %s", snap.at.field,
                    snap.at.field_angle, mscr_strerror(st));
  const size_t i = landingIndex(equilibria_.data(), count, snap.kind, before, direction);
  state_.at = snap.at;
  if (i < count) {
    state_.tip_angle = equilibria_[i].tip_angle;
  } else {
    state_.tip_angle = NAN;  // none is stable in 3-D: the ramp state of the field is the best guess
    event->ramp_fallback = true;
  }
  const std::string failed = settle();
  if (!failed.empty()) return failed;
  state_.tip_angle = kit_->free_state->tip_angle;
  event->tip_angle_after = state_.tip_angle;
  for (int k = 0; k < 3; ++k)
    event->tip_after[k] = tip_[k];
  ++snap_count_;
  return "";
}

std::string SimCatheter::command(const double field[3], double advance, std::vector<SnapEvent>* snaps)
{
  if (!std::isfinite(field[0]) || !std::isfinite(field[1]) || !std::isfinite(field[2]))
    return format("the commanded field must be finite (got %g, %g, %g T)", field[0], field[1], field[2]);
  const double strength = norm3(field);
  if (strength > max_field_) return format("the commanded field of %g T is above %g T", strength, max_field_);
  if (!(std::isfinite(advance) && advance >= advance_min_ && advance <= advance_max_))
    return format("the commanded advance %g m is outside the simulator's range [%g, %g] m", advance, advance_min_,
                    advance_max_);
  double applied[3];
  for (int k = 0; k < 3; ++k)
    applied[k] = field[k] + model_.field_offset[k];
  mscr_path_leg leg;
  leg.kind = MSCR_LEG_LINE;
  leg.to.advance = advance;
  mscr_space_field_of_vector(applied, &leg.to.field, &leg.to.field_angle, &leg.to.azimuth);
  for (int snapped = 0; snapped <= kSnapsPerCommandMax; ++snapped) {
    mscr_path_track* raw = nullptr;
    char why[512] = "";
    const mscr_status st = mscr_path_follow(plain_.get(), &state_, &leg, 1, &spec_, &params_, &raw, why, sizeof why);
    const std::unique_ptr<mscr_path_track, TrackDeleter> track(raw);
    if (st != MSCR_OK)
      return format("the way to the field (%g, %g, %g) T could not be followed: %s", applied[0], applied[1],
                      applied[2], why[0] ? why : mscr_strerror(st));
    const size_t n = track->n_waypoints;
    if (track->snap.kind == MSCR_SNAP_NONE) {
      if (n == 0) return "the follower returned no state";
      const mscr_path_waypoint& end = track->waypoints[n - 1];
      state_.at = end.at;
      state_.tip_angle = end.tip_angle;
      return settle();
    }
    if (snapped == kSnapsPerCommandMax) break;
    const double previous = n >= 2 ? track->waypoints[n - 2].tip_angle : state_.tip_angle;
    SnapEvent event;
    const std::string failed = land(track->snap, previous, &event);
    if (!failed.empty()) return "after a snap: " + failed;
    snaps->push_back(event);
  }
  return format("more than %d snaps on the way to the field (%g, %g, %g) T: the simulator stopped where the last one "
                  "landed",
                  kSnapsPerCommandMax, applied[0], applied[1], applied[2]);
}

}  // namespace mscr_sim
