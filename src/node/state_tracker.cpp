#include "state_tracker.h"

#include <cmath>
#include <memory>
#include <new>

#include "format.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_status.h"

namespace mscr_planner
{

namespace
{

struct TrackDeleter {
  void operator()(mscr_path_track* t) const { mscr_path_track_free(t); }
};

}  // namespace

mscr_path_point pathPoint(double field, double field_angle, double azimuth, double advance)
{
  mscr_path_point p;
  p.field = field;
  p.field_angle = field_angle;
  p.azimuth = azimuth;
  p.advance = advance;
  return p;
}

StateTracker::StateTracker(const mscr_rod* plain, const mscr_path_spec& spec, const mscr_params& params,
                           double advance_min, double advance_max, double max_field)
    : plain_(plain),
      kit_(mscr_catheter_alloc(plain, &spec.shaft, advance_max)),
      spec_(spec),
      params_(params),
      advance_min_(advance_min),
      advance_max_(advance_max),
      max_field_(max_field),
      current_(pathPoint(0.0, 0.0, 0.0, advance_min)),
      tip_angle_(NAN)  // the straight rod of no field, its ramp state
{
  if (!kit_) throw std::bad_alloc();
  commanded_ = start();
}

mscr_path_start StateTracker::start() const
{
  mscr_path_start s;
  s.at = current_;
  s.tip_angle = tip_angle_;
  return s;
}

void StateTracker::arrive(const mscr_path_point& at, double tip_angle)
{
  current_ = at;
  tip_angle_ = tip_angle;
}

void StateTracker::reached(const mscr_path_point& at, double tip_angle)
{
  arrive(at, tip_angle);
  commanded_ = start();
}

std::string checkAdvance(const char* what, double advance, double lo, double hi)
{
  if (!std::isfinite(advance)) return format("%s must be finite (got %g m)", what, advance);
  if (advance < lo || advance > hi)
    return format("%s %g m is outside the node's range of advances [%g, %g] m (~advance_min, ~advance_max)", what,
                  advance, lo, hi);
  return "";
}

std::string StateTracker::apply(const double b[3], double advance, std::string* warning)
{
  warning->clear();
  if (!std::isfinite(b[0]) || !std::isfinite(b[1]) || !std::isfinite(b[2]))
    return format("its field must be finite (got %g, %g, %g T)", b[0], b[1], b[2]);
  const double strength = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  if (strength > max_field_) return format("its field of %g T is above max_field %g T", strength, max_field_);
  const std::string bad = checkAdvance("its advance", advance, advance_min_, advance_max_);
  if (!bad.empty()) return bad;
  mscr_path_point to = pathPoint(0.0, 0.0, 0.0, advance);
  mscr_space_field_of_vector(b, &to.field, &to.field_angle, &to.azimuth);
  // Which equilibrium the rod is in: the one followed from the previous state along the straight line to the field
  // applied, when it stays stable all the way; otherwise the rod snapped, or the way there is unknown, and the ramp
  // state of the field is the best guess.
  const mscr_path_start from = start();
  mscr_path_leg leg;
  leg.kind = MSCR_LEG_LINE;
  leg.to = to;
  mscr_path_track* raw = nullptr;
  char why[512] = "";
  const mscr_status st = mscr_path_follow(plain_, &from, &leg, 1, &spec_, &params_, &raw, why, sizeof why);
  const std::unique_ptr<mscr_path_track, TrackDeleter> track(raw);
  if (st == MSCR_OK && track->snap.kind == MSCR_SNAP_NONE && track->n_waypoints > 0) {
    const mscr_path_waypoint& end = track->waypoints[track->n_waypoints - 1];
    reached(end.at, end.tip_angle);
    return "";
  }
  reached(to, NAN);
  if (st != MSCR_OK)
    *warning = format("the state could not be followed from the previous one (%s): taken as the ramp state of %g T, "
                      "%g rad, azimuth %g rad",
                      why[0] ? why : mscr_strerror(st), to.field, to.field_angle, to.azimuth);
  else
    *warning = format("the rod snapped (%s) on the straight way from the previous state at %g T: taken as the ramp "
                      "state of %g T, %g rad, azimuth %g rad",
                      mscr_snap_kind_name(track->snap.kind), track->snap.at.field, to.field, to.field_angle,
                      to.azimuth);
  return "";
}

bool StateTracker::directMove(const mscr_path_point& to, std::string* message)
{
  const mscr_path_start from = start();
  mscr_path_direct_result out;
  char why[512] = "";
  const mscr_status st = mscr_path_direct_check(kit_.get(), &from, &to, &spec_, &params_, &out, why, sizeof why);
  const std::string where = format("from the current state (%.6g T, %.6g rad, azimuth %.6g rad, advance %.6g m)",
                                   current_.field, current_.field_angle, current_.azimuth, current_.advance);
  if (st == MSCR_OK) {
    *message = format("the direct move %s is safe: %.4g s under the rate limits", where.c_str(), out.duration);
  } else if (st == MSCR_EUNSAFE) {
    char unsafe[512];
    mscr_path_unsafe_text(&out.snap, out.arrival_tip, out.goal_tip, unsafe, sizeof unsafe);
    *message = format("the direct move %s is not safe: %s (~plan finds a safe route)", where.c_str(), unsafe);
  } else {
    *message = format("the direct move %s could not be followed: %s", where.c_str(), why[0] ? why : mscr_strerror(st));
  }
  return st == MSCR_OK;
}

}  // namespace mscr_planner
