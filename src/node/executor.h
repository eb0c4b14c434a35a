// The trajectory executor's rules and timing, without ROS: whether a trajectory of fields may be played from the
// catheter's commanded state (its start, its limits, its stability re-checked with the core's follower), and what is
// commanded at each tick of the stream (the field vector and the advance interpolated linearly in time between the
// waypoints, with the predicted tip). Time is an argument, so that the stream is tested without a clock or a master;
// ~execute (execute_service.cpp) owns the clock and the topics.
#ifndef MSCR_PLANNER_NODE_EXECUTOR_H
#define MSCR_PLANNER_NODE_EXECUTOR_H

#include <cstddef>
#include <string>
#include <vector>

#include "mscr/mscr_params.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_rod.h"

namespace mscr_planner
{

// One waypoint of a trajectory, as FieldWaypoint carries it.
struct TrajectoryPoint {
  double time;      // [s] from the start
  double field[3];  // [T] in the clamp's frame
  double advance;   // [m]
};

// What the stream commands at a time.
struct TrajectoryCommand {
  size_t waypoint;  // the last waypoint at or before the time (the segment it interpolates starts there)
  double time;      // [s] from the start, clamped to [0, duration]
  double field[3];  // [T]
  double advance;   // [m]
  double tip[3];    // [m] the predicted tip, interpolated linearly in time between the waypoints' followed tips
};

// A trajectory's first waypoint is the commanded state when its field is within this of the state's field vector
// [T] and its advance within kStartAdvanceTolerance [m]: the state's field is a (strength, angle, azimuth) turned into
// a vector, the waypoint's a vector, so the two agree to rounding, not to the bit.
const double kStartFieldTolerance = 1e-9;
const double kStartAdvanceTolerance = 1e-9;
// A segment keeps within the rate limits when its time is at least its least time under them (its mean rates of
// |B|, of the field's direction and of the advance), less this fraction of it, and less kTimeRounding [s], the
// nanosecond of a ROS duration on both of its ends. The fraction is the core's resolution: it times a leg by the
// chords of 64 pieces and interpolates a waypoint's time within a piece, and a chord shortens the turn of a curved
// leg by (d / 64)^2 / 24 of it for a leg that turns the direction by d, at most 4e-4 for d up to 2 pi (6.6e-5 is
// seen on the azimuth route of the turn through the axis); 1e-3 keeps the core's plans and refuses anything faster.
const double kRateTolerance = 1e-3;
const double kTimeRounding = 2e-9;

class TrajectoryExecutor
{
public:
  // For the plain rod `plain` (not owned; it outlives the executor) with the node's path spec (the rate limits and
  // the shaft) and solver parameters, the advances [advance_min, advance_max] [m] and max_field [T].
  TrajectoryExecutor(const mscr_rod* plain, const mscr_path_spec& spec, const mscr_params& params,
                     double advance_min, double advance_max, double max_field);

  // Check `waypoints` for a stream from `start` (the commanded state) and keep them: "" when accepted, else the
  // sentence that refuses it and nothing is kept: no waypoint; a time that is not finite, negative or decreasing; a
  // field that is not finite or above max_field; an advance outside the range; a first waypoint that is not the
  // start (within the tolerances above); a segment faster than the rate limits allow (its mean rate of |B|, of the
  // field's direction and of the advance); or a state that loses stability in 3-D on the way, the field and the
  // advance interpolated linearly between waypoints as the stream plays them (the core's mscr_path_follow along a
  // line leg per segment, from the start's equilibrium). Throws std::bad_alloc.
  std::string load(const std::vector<TrajectoryPoint>& waypoints, const mscr_path_start& start);

  bool loaded() const { return !points_.empty(); }
  size_t waypoints() const { return points_.size(); }
  // [s] the last waypoint's time.
  double duration() const { return points_.empty() ? 0.0 : points_.back().time; }

  // The stream at rate [Hz]: commands at k / rate for k = 0, 1, ..., and a last one at duration() exactly (unless a
  // tick falls on it): commandCount of them, the k-th at commandTime(k).
  size_t commandCount(double rate) const;
  double commandTime(size_t k, double rate) const;
  // What is commanded at time t [s] (clamped to [0, duration()]).
  TrajectoryCommand commandAt(double t) const;

  // The equilibrium where a stream that stopped at time t [s] holds the catheter: the followed state of the end
  // when t >= duration(), of a waypoint when t is its time, else followed (mscr_path_follow) from the waypoint
  // before t along its segment to the field commanded at t. false with *why when that follow fails.
  bool stateAt(double t, mscr_path_start* state, std::string* why) const;

private:
  struct Followed {
    mscr_path_point at;  // psi and alpha in the state's bending plane
    double tip_angle;    // [rad]
    double tip[3];       // [m]
  };
  // Follow from `from` along the line to `to`; "" with *end, else why not (the snap in words).
  std::string follow(const mscr_path_start& from, const double to[3], double to_advance, Followed* end) const;

  const mscr_rod* plain_;
  mscr_path_spec spec_;
  mscr_params params_;
  double advance_min_, advance_max_, max_field_;
  std::vector<TrajectoryPoint> points_;
  std::vector<Followed> states_;  // the followed equilibrium at each waypoint
};

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_EXECUTOR_H
