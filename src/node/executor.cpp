#include "executor.h"

#include <algorithm>
#include <cmath>
#include <memory>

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

double norm3(const double a[3]) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// [rad] The angle between two field vectors (0 when either is zero: a zero field has no direction).
double turn(const double a[3], const double b[3])
{
  if (norm3(a) == 0.0 || norm3(b) == 0.0) return 0.0;
  const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  return std::atan2(norm3(c), a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}

bool finite3(const double a[3]) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }

}  // namespace

TrajectoryExecutor::TrajectoryExecutor(const mscr_rod* plain, const mscr_path_spec& spec, const mscr_params& params,
                                       double advance_min, double advance_max, double max_field)
    : plain_(plain),
      spec_(spec),
      params_(params),
      advance_min_(advance_min),
      advance_max_(advance_max),
      max_field_(max_field)
{
}

std::string TrajectoryExecutor::follow(const mscr_path_start& from, const double to[3], double to_advance,
                                       Followed* end) const
{
  mscr_path_leg leg;
  leg.kind = MSCR_LEG_LINE;
  leg.to.advance = to_advance;
  mscr_space_field_of_vector(to, &leg.to.field, &leg.to.field_angle, &leg.to.azimuth);
  mscr_path_track* raw = nullptr;
  char why[512] = "";
  const mscr_status st = mscr_path_follow(plain_, &from, &leg, 1, &spec_, &params_, &raw, why, sizeof why);
  const std::unique_ptr<mscr_path_track, TrackDeleter> track(raw);
  if (st == MSCR_ENOMEM) throw std::bad_alloc();
  if (st != MSCR_OK || !track || track->n_waypoints == 0)
    return format("it cannot be followed: %s", why[0] ? why : mscr_strerror(st));
  if (track->snap.kind != MSCR_SNAP_NONE) {
    const mscr_path_waypoint& before = track->snap.before;
    return format("it snaps (%s) at the field (%g, %g, %g) T, from the tip (%g, %g, %g) m",
                  mscr_snap_kind_name(track->snap.kind), track->snap.field_vector[0], track->snap.field_vector[1],
                  track->snap.field_vector[2], before.tip[0], before.tip[1], before.tip[2]);
  }
  const mscr_path_waypoint& last = track->waypoints[track->n_waypoints - 1];
  end->at = last.at;
  end->tip_angle = last.tip_angle;
  std::copy(last.tip, last.tip + 3, end->tip);
  return "";
}

std::string TrajectoryExecutor::load(const std::vector<TrajectoryPoint>& waypoints, const mscr_path_start& start)
{
  points_.clear();
  states_.clear();
  if (waypoints.empty()) return "the trajectory has no waypoint";
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const TrajectoryPoint& w = waypoints[i];
    if (!std::isfinite(w.time) || w.time < 0.0)
      return format("waypoint %zu: its time must be finite and not negative (got %g s)", i, w.time);
    if (i > 0 && w.time < waypoints[i - 1].time)
      return format("waypoint %zu: its time %.9g s is before the previous waypoint's %.9g s", i, w.time,
                    waypoints[i - 1].time);
    if (!finite3(w.field))
      return format("waypoint %zu: its field must be finite (got %g, %g, %g T)", i, w.field[0], w.field[1],
                    w.field[2]);
    // The limit holds to the rounding of a vector's length: the planner's fields are at most max_field in strength.
    if (norm3(w.field) > max_field_ * (1.0 + 1e-12))
      return format("waypoint %zu: its field of %.9g T is above max_field %g T", i, norm3(w.field), max_field_);
    if (!std::isfinite(w.advance) || w.advance < advance_min_ || w.advance > advance_max_)
      return format("waypoint %zu: its advance %g m is outside the node's range of advances [%g, %g] m", i,
                    w.advance, advance_min_, advance_max_);
  }
  double b0[3];
  mscr_space_field_vector(start.at.field, start.at.field_angle, start.at.azimuth, b0);
  const TrajectoryPoint& first = waypoints.front();
  const double d[3] = {first.field[0] - b0[0], first.field[1] - b0[1], first.field[2] - b0[2]};
  if (norm3(d) > kStartFieldTolerance || std::fabs(first.advance - start.at.advance) > kStartAdvanceTolerance)
    return format("it does not start at the commanded state: its first waypoint is (%.9g, %.9g, %.9g) T at the "
                  "advance %.9g m, the state (%.9g, %.9g, %.9g) T at %.9g m (within %g T and %g m)",
                  first.field[0], first.field[1], first.field[2], first.advance, b0[0], b0[1], b0[2],
                  start.at.advance, kStartFieldTolerance, kStartAdvanceTolerance);
  for (size_t i = 1; i < waypoints.size(); ++i) {
    const TrajectoryPoint& a = waypoints[i - 1];
    const TrajectoryPoint& b = waypoints[i];
    const double dt = b.time - a.time;
    const struct {
      const char* what;
      double change, rate;
      const char* unit;
    } rates[] = {{"|B|", std::fabs(norm3(b.field) - norm3(a.field)), spec_.max_field_rate, "T"},
                 {"the field's direction", turn(a.field, b.field), spec_.max_turn_rate, "rad"},
                 {"the advance", std::fabs(b.advance - a.advance), spec_.max_advance_rate, "m"}};
    for (const auto& r : rates) {
      const double least = r.change / r.rate;
      if (dt < least * (1.0 - kRateTolerance) - kTimeRounding)
        return format("waypoints %zu to %zu break the rate limits: %s changes by %.6g %s in %.9g s, which takes at "
                      "least %.9g s at %g %s/s",
                      i - 1, i, r.what, r.change, r.unit, dt, least, r.rate, r.unit);
    }
  }
  // The stability all along, the stream's own interpolation followed segment after segment from the start.
  std::vector<Followed> states(waypoints.size());
  mscr_path_start from = start;
  for (size_t i = 0; i < waypoints.size(); ++i) {
    // The first "segment" goes from the start to the first waypoint (the same state within the tolerances): it
    // gives the start's followed tip.
    const std::string bad = follow(from, waypoints[i].field, waypoints[i].advance, &states[i]);
    if (!bad.empty()) {
      if (i == 0) return "its first waypoint is not the commanded state's equilibrium: " + bad;
      return format("it is not stable all along: between waypoints %zu and %zu (%.6g to %.6g s) %s", i - 1, i,
                    waypoints[i - 1].time, waypoints[i].time, bad.c_str());
    }
    from.at = states[i].at;
    from.tip_angle = states[i].tip_angle;
  }
  points_ = waypoints;
  states_ = std::move(states);
  return "";
}

size_t TrajectoryExecutor::commandCount(double rate) const
{
  if (points_.empty()) return 0;
  const double ticks = std::floor(duration() * rate);
  // The ticks at k / rate up to the end, and the end itself when no tick falls on it.
  const size_t n = static_cast<size_t>(ticks) + 1;
  return static_cast<double>(n - 1) / rate < duration() ? n + 1 : n;
}

double TrajectoryExecutor::commandTime(size_t k, double rate) const
{
  return std::min(static_cast<double>(k) / rate, duration());
}

TrajectoryCommand TrajectoryExecutor::commandAt(double t) const
{
  TrajectoryCommand c = {};
  if (points_.empty()) return c;
  t = std::max(0.0, std::min(t, duration()));
  c.time = t;
  // The last waypoint at or before t.
  const auto after = std::upper_bound(points_.begin(), points_.end(), t,
                                      [](double x, const TrajectoryPoint& p) { return x < p.time; });
  const size_t i = after == points_.begin() ? 0 : static_cast<size_t>(after - points_.begin()) - 1;
  c.waypoint = i;
  const TrajectoryPoint& a = points_[i];
  if (i + 1 == points_.size() || points_[i + 1].time <= a.time) {
    std::copy(a.field, a.field + 3, c.field);
    c.advance = a.advance;
    std::copy(states_[i].tip, states_[i].tip + 3, c.tip);
    return c;
  }
  const TrajectoryPoint& b = points_[i + 1];
  const double u = (t - a.time) / (b.time - a.time);
  for (int k = 0; k < 3; ++k) {
    c.field[k] = a.field[k] + u * (b.field[k] - a.field[k]);
    c.tip[k] = states_[i].tip[k] + u * (states_[i + 1].tip[k] - states_[i].tip[k]);
  }
  c.advance = a.advance + u * (b.advance - a.advance);
  return c;
}

bool TrajectoryExecutor::stateAt(double t, mscr_path_start* state, std::string* why) const
{
  if (points_.empty()) {
    *why = "no trajectory is loaded";
    return false;
  }
  const TrajectoryCommand c = commandAt(t);
  const Followed& before = states_[c.waypoint];
  const TrajectoryPoint& w = points_[c.waypoint];
  if (c.field[0] == w.field[0] && c.field[1] == w.field[1] && c.field[2] == w.field[2] && c.advance == w.advance) {
    state->at = before.at;
    state->tip_angle = before.tip_angle;
    return true;
  }
  mscr_path_start from;
  from.at = before.at;
  from.tip_angle = before.tip_angle;
  Followed end;
  const std::string bad = follow(from, c.field, c.advance, &end);
  if (!bad.empty()) {
    *why = bad;
    return false;
  }
  state->at = end.at;
  state->tip_angle = end.tip_angle;
  return true;
}

}  // namespace mscr_planner
