#include "execute_service.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <pthread.h>
#include <sched.h>
#include <thread>
#include <vector>

#include "converter.h"
#include "format.h"
#include "mscr/mscr_space.h"

namespace mscr_planner
{

namespace
{

// [s] How long a goal tolerance waits, after the last command, for a measured tip stamped at or after it.
const double kGoalMeasurementWait = 0.5;
// [s] How often that wait looks for one.
const double kGoalMeasurementPoll = 0.005;
// The stream's real-time priority (SCHED_FIFO, 1 to 99), while it streams: on a loaded machine a thread of normal
// priority wakes up to several milliseconds late (docs/node.md, "Executing a trajectory").
const int kStreamPriority = 50;

// The calling thread at the stream's real-time priority while it lives, where the system allows it (root or
// CAP_SYS_NICE); otherwise unchanged, with one warning.
class StreamPriority
{
public:
  StreamPriority()
  {
    pthread_getschedparam(pthread_self(), &policy_, &param_);
    sched_param rt = {};
    rt.sched_priority = kStreamPriority;
    const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &rt);
    raised_ = e == 0;
    if (!raised_)
      ROS_WARN_ONCE("mscr_planner: ~execute streams at normal priority (no real-time priority: %s); its commands may "
                    "be late by milliseconds on a loaded machine",
                    std::strerror(e));
  }
  ~StreamPriority()
  {
    if (raised_) pthread_setschedparam(pthread_self(), policy_, &param_);
  }

private:
  int policy_ = SCHED_OTHER;
  sched_param param_ = {};
  bool raised_ = false;
};

double distance(const geometry_msgs::Point& a, const double b[3])
{
  return std::sqrt((a.x - b[0]) * (a.x - b[0]) + (a.y - b[1]) * (a.y - b[1]) + (a.z - b[2]) * (a.z - b[2]));
}

}  // namespace

ExecuteService::ExecuteService(ros::NodeHandle& nh, Registry& registry, NodeCore& core,
                               const NodeParameters& parameters)
    : core_(core),
      rate_(parameters.command_rate),
      executor_(core.rod.get(), core.tracker.spec(), core.params, core.advance_min, core.advance_max,
                core.design->max_field)
{
  tip_sub_ = registry.subscription<geometry_msgs::PointStamped>(
      nh.subscribe("tip_measurement", 10, &ExecuteService::serveTipMeasurement, this));
  server_.reset(new Server(nh, "execute", [this](const ExecuteFieldTrajectoryGoalConstPtr& g) { serveExecute(g); },
                           false));
  server_->registerPreemptCallback([this] { servePreempt(); });
  // actionlib advertises and subscribes by itself: its topics are recorded for the master watch here.
  const std::string action = nh.resolveName("execute");
  registry.record(false, action + "/goal", ros::message_traits::datatype<ExecuteFieldTrajectoryActionGoal>());
  registry.record(false, action + "/cancel", ros::message_traits::datatype<actionlib_msgs::GoalID>());
  registry.record(true, action + "/status", ros::message_traits::datatype<actionlib_msgs::GoalStatusArray>());
  registry.record(true, action + "/result", ros::message_traits::datatype<ExecuteFieldTrajectoryActionResult>());
  registry.record(true, action + "/feedback", ros::message_traits::datatype<ExecuteFieldTrajectoryActionFeedback>());
  client_.reset(new Client(nh, "execute", false));
  core_.stop_stream = [this] { stopForCommand(); };
  core_.execute_trajectory = [this](const FieldTrajectory& trajectory, std::string* why) {
    if (!client_->isServerConnected()) {
      *why = "~execute is not connected yet";
      return false;
    }
    ExecuteFieldTrajectoryGoal goal;
    goal.trajectory = trajectory;
    client_->sendGoal(goal);
    return true;
  };
  server_->start();
}

ExecuteService::~ExecuteService()
{
  core_.stop_stream = nullptr;
  core_.execute_trajectory = nullptr;
  {
    std::lock_guard<std::mutex> lock(stream_mutex_);
    stop_ = Stop::kShutdown;
    shutting_down_ = true;
  }
  stream_cv_.notify_all();
  client_.reset();
  server_.reset();  // joins the action's thread
}

void ExecuteService::servePreempt()
{
  {
    std::lock_guard<std::mutex> lock(stream_mutex_);
    if (stop_ == Stop::kNone) stop_ = Stop::kPreempted;
  }
  stream_cv_.notify_all();
}

void ExecuteService::stopForCommand()
{
  std::unique_lock<std::mutex> lock(stream_mutex_);
  if (!streaming_) return;
  if (stop_ == Stop::kNone) stop_ = Stop::kCommand;
  stream_cv_.notify_all();
  stream_cv_.wait(lock, [this] { return !streaming_; });
}

void ExecuteService::serveTipMeasurement(const geometry_msgs::PointStamped::ConstPtr& tip)
{
  const std::string& frame = tip->header.frame_id;
  if (!frame.empty() && frame != core_.frame_id) {
    ROS_WARN_THROTTLE(5.0, "mscr_planner: ~tip_measurement in '%s' ignored: it must be in '%s'", frame.c_str(),
                      core_.frame_id.c_str());
    return;
  }
  if (!std::isfinite(tip->point.x) || !std::isfinite(tip->point.y) || !std::isfinite(tip->point.z)) {
    ROS_WARN_THROTTLE(5.0, "mscr_planner: ~tip_measurement ignored: it must be finite");
    return;
  }
  std::lock_guard<std::mutex> lock(measurement_mutex_);
  tip_ = *tip;
  tip_.header.frame_id = core_.frame_id;
  if (tip_.header.stamp.isZero()) tip_.header.stamp = ros::Time::now();  // unstamped: when it came
  have_tip_ = true;
}

bool ExecuteService::measurement(const ros::Time& since, geometry_msgs::PointStamped* tip)
{
  std::lock_guard<std::mutex> lock(measurement_mutex_);
  if (!have_tip_ || tip_.header.stamp < since) return false;
  *tip = tip_;
  return true;
}

FieldCommand ExecuteService::commandMessage(const TrajectoryCommand& c) const
{
  FieldCommand m;
  m.header = core_.header();
  m.field = vector3Msg(c.field);
  mscr_space_field_of_vector(c.field, &m.strength, &m.angle, &m.azimuth);
  m.advance = c.advance;
  return m;
}

void ExecuteService::publish(const FieldCommand& command, const double field[3])
{
  if (core_.system->ideal()) {
    core_.publishCommand(command);
    return;
  }
  // The feasible fields of a system of coils are convex (a box or an ellipsoid of currents under a linear model),
  // so the fields between two waypoints within the limits are within them too.
  CoilCurrents currents;
  uint8_t status = 0;
  std::string why, warning;
  if (core_.system->currents(clamp_, field, &currents, &status, &why, &warning)) {
    core_.publishCommand(command, &currents, &clamp_);
  } else {
    core_.publishCommand(command);
    ROS_WARN_THROTTLE(1.0, "mscr_planner: ~execute: no coil currents for a streamed field: %s", why.c_str());
  }
}

void ExecuteService::publishCurrentState()
{
  const mscr_path_point& at = core_.tracker.current();
  core_.current_state_pub.publish(fieldCommand(core_.header(), at.field, at.field_angle, at.azimuth, at.advance));
}

ExecuteService::Stop ExecuteService::stream(const ExecuteFieldTrajectoryGoal& goal, double* stopped_at,
                                            FieldCommand* last, std::string* why)
{
  const size_t n = executor_.commandCount(rate_);
  const StreamPriority priority;
  {
    std::lock_guard<std::mutex> lock(stream_mutex_);
    streaming_ = true;
  }
  // A cancel or a new goal that came while the goal was checked.
  if (server_->isPreemptRequested()) servePreempt();
  const auto t0 = std::chrono::steady_clock::now();
  const ros::Time r0 = core_.header().stamp;
  Stop reason = Stop::kNone;
  bool commanded = false;
  ExecuteFieldTrajectoryFeedback feedback;
  // The stamp and time from start of each command sent: the field in effect at a measurement's stamp is the last
  // one sent before it.
  std::vector<ros::Time> stamps;
  std::vector<double> times;
  stamps.reserve(n);
  times.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    const double t = executor_.commandTime(k, rate_);
    const auto deadline =
        t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(t));
    TrajectoryCommand c;
    {
      std::unique_lock<std::mutex> lock(stream_mutex_);
      stream_cv_.wait_until(lock, deadline, [this] { return stop_ != Stop::kNone; });
      if (stop_ != Stop::kNone) {
        reason = stop_;
        break;
      }
      c = executor_.commandAt(t);
      *last = commandMessage(c);
      publish(*last, c.field);
      commanded = true;
      *stopped_at = t;
    }
    stamps.push_back(last->header.stamp);
    times.push_back(t);
    // The feedback, outside the stream's lock: actionlib's own locks are taken by its callbacks, which take it.
    feedback.waypoint = static_cast<uint32_t>(c.waypoint);
    feedback.time_from_start = ros::Duration(t);
    feedback.command = *last;
    feedback.predicted_tip = pointMsg(c.tip);
    feedback.has_measurement = measurement(r0, &feedback.measured_tip);
    feedback.tip_error = NAN;
    if (feedback.has_measurement) {
      const auto after = std::upper_bound(stamps.begin(), stamps.end(), feedback.measured_tip.header.stamp);
      const double in_effect = after == stamps.begin() ? 0.0 : times[static_cast<size_t>(after - stamps.begin()) - 1];
      const TrajectoryCommand then = executor_.commandAt(in_effect);
      feedback.predicted_at_measurement = pointMsg(then.tip);
      feedback.tip_error = distance(feedback.measured_tip.point, then.tip);
    }
    server_->publishFeedback(feedback);
    if (goal.path_tolerance > 0.0 && feedback.has_measurement && feedback.tip_error > goal.path_tolerance) {
      *why = format("the measured tip (%g, %g, %g) m is %g m from the predicted (%g, %g, %g) m, beyond the path "
                    "tolerance %g m",
                    feedback.measured_tip.point.x, feedback.measured_tip.point.y, feedback.measured_tip.point.z,
                    feedback.tip_error, feedback.predicted_at_measurement.x, feedback.predicted_at_measurement.y,
                    feedback.predicted_at_measurement.z, goal.path_tolerance);
      reason = Stop::kPathTolerance;
      break;
    }
  }
  {
    std::lock_guard<std::mutex> lock(stream_mutex_);
    // Stopped before the end: the last field once more, so that the controller holds it. FieldCommand has no field
    // that marks a hold; the result's message says so.
    if (reason != Stop::kNone && commanded) {
      last->header = core_.header();
      const double b[3] = {last->field.x, last->field.y, last->field.z};
      publish(*last, b);
    }
    streaming_ = false;
  }
  stream_cv_.notify_all();
  return reason;
}

void ExecuteService::serveExecute(const ExecuteFieldTrajectoryGoalConstPtr& goal)
{
  ExecuteFieldTrajectoryResult result;
  try {
    {
      std::lock_guard<std::mutex> lock(stream_mutex_);
      if (shutting_down_) {
        result.error_code = ExecuteFieldTrajectoryResult::INVALID_GOAL;
        result.message = "refused: the node is shutting down";
        server_->setAborted(result, result.message);
        return;
      }
      stop_ = Stop::kNone;
    }
    const FieldTrajectory& trajectory = goal->trajectory;
    std::string bad = checkWhole("trajectory.header.frame_id", trajectory.header.frame_id);
    if (bad.empty() && !trajectory.header.frame_id.empty() && trajectory.header.frame_id != core_.frame_id)
      bad = format("the trajectory is in '%s', not in the node's frame '%s'", trajectory.header.frame_id.c_str(),
                   core_.frame_id.c_str());
    for (const double tolerance : {goal->path_tolerance, goal->goal_tolerance})
      if (bad.empty() && !(std::isfinite(tolerance) && tolerance >= 0.0))
        bad = format("a tolerance must be finite and not negative (got %g m; 0 means none)", tolerance);
    std::vector<TrajectoryPoint> points;
    points.reserve(trajectory.waypoints.size());
    for (const FieldWaypoint& w : trajectory.waypoints)
      points.push_back({w.time_from_start.toSec(), {w.field.x, w.field.y, w.field.z}, w.advance});
    mscr_path_start start;
    {
      std::lock_guard<std::mutex> lock(core_.mutex);
      start = core_.tracker.commanded();
    }
    result.last_command = fieldCommand(core_.header(), start.at.field, start.at.field_angle, start.at.azimuth,
                                       start.at.advance);
    // Checked outside the core's mutex (the follower has objects of its own); the commanded state is checked again
    // before the stream starts.
    if (bad.empty()) bad = executor_.load(points, start);
    // With a system of coils: the clamp placed (tf, outside the mutex) and every waypoint's field within the coils'
    // limits there; the stream sends the currents of each command beside it.
    clamp_ = ClampPlacement();
    if (bad.empty() && !core_.system->ideal() && !core_.system->place(&clamp_, &bad))
      bad = "the clamp cannot be placed in the navigation system's frame: " + bad;
    for (size_t i = 0; bad.empty() && !core_.system->ideal() && i < points.size(); ++i) {
      CoilCurrents currents;
      uint8_t status = 0;
      std::string why_not, warning;
      if (!core_.system->currents(clamp_, points[i].field, &currents, &status, &why_not, &warning))
        bad = format("waypoint %zu breaks the current limits: %s", i, why_not.c_str());
    }
    if (bad.empty()) {
      std::lock_guard<std::mutex> lock(core_.mutex);
      const mscr_path_start now = core_.tracker.commanded();
      if (std::memcmp(&now.at, &start.at, sizeof now.at) != 0 ||
          !(now.tip_angle == start.tip_angle || (std::isnan(now.tip_angle) && std::isnan(start.tip_angle))))
        bad = "the commanded state changed while the trajectory was checked (a ~field_state came)";
    }
    if (!bad.empty()) {
      result.error_code = ExecuteFieldTrajectoryResult::INVALID_GOAL;
      result.message = "refused: " + bad;
      server_->setAborted(result, result.message);
      return;
    }

    double stopped_at = 0.0;
    FieldCommand last = result.last_command;
    std::string why;
    const Stop stop = stream(*goal, &stopped_at, &last, &why);
    result.last_command = last;
    // The commanded state: the equilibrium followed to where the stream ended or stopped.
    mscr_path_start held;
    std::string follow_why;
    const bool followed = executor_.stateAt(stopped_at, &held, &follow_why);
    {
      std::lock_guard<std::mutex> lock(core_.mutex);
      if (followed) {
        core_.tracker.reached(held.at, held.tip_angle);
      } else {
        mscr_path_point at;
        const double b[3] = {last.field.x, last.field.y, last.field.z};
        mscr_space_field_of_vector(b, &at.field, &at.field_angle, &at.azimuth);
        at.advance = last.advance;
        core_.tracker.reached(at, NAN);
        ROS_WARN("mscr_planner: ~execute: the state where the stream stopped could not be followed (%s): taken as "
                 "the ramp state of its field",
                 follow_why.c_str());
      }
      publishCurrentState();
    }
    const TrajectoryCommand at = executor_.commandAt(stopped_at);
    const std::string where =
        format("%.4g s of %.4g s (waypoint %zu of %zu), the field (%.6g, %.6g, %.6g) T at the advance %.6g m",
               stopped_at, executor_.duration(), at.waypoint, executor_.waypoints(), at.field[0], at.field[1],
               at.field[2], at.advance);
    const std::string held_words = " is held (the last command was published once more: FieldCommand has no field "
                                   "that marks a hold)";
    switch (stop) {
    case Stop::kNone:
      break;
    case Stop::kPreempted:
      result.error_code = ExecuteFieldTrajectoryResult::SUCCESSFUL;
      result.message = "cancelled or preempted by a new goal at " + where + held_words;
      server_->setPreempted(result, result.message);
      return;
    case Stop::kCommand:
      result.error_code = ExecuteFieldTrajectoryResult::SUCCESSFUL;
      result.message = "stopped by a single command on ~field_command (~reach, ~contact or a commanded click) at " +
                       where + "; that command followed";
      server_->setPreempted(result, result.message);
      return;
    case Stop::kPathTolerance:
      result.error_code = ExecuteFieldTrajectoryResult::PATH_TOLERANCE_VIOLATED;
      result.message = "stopped at " + where + ": " + why + "; the field" + held_words;
      server_->setAborted(result, result.message);
      return;
    case Stop::kShutdown:
      result.error_code = ExecuteFieldTrajectoryResult::SUCCESSFUL;
      result.message = "stopped by the node's shutdown at " + where;
      server_->setAborted(result, result.message);
      return;
    }
    if (goal->goal_tolerance > 0.0) {
      geometry_msgs::PointStamped tip;
      bool have = false;
      const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(kGoalMeasurementWait);
      const auto stopped = [this] {
        std::lock_guard<std::mutex> lock(stream_mutex_);
        return stop_ != Stop::kNone;
      };
      while (!(have = measurement(last.header.stamp, &tip)) && ros::WallTime::now() < until && !stopped())
        ros::WallDuration(kGoalMeasurementPoll).sleep();
      if (!have && stopped()) {
        // A cancel or a new goal while waiting: the stream had ended; the goal tolerance was not checked.
        result.error_code = ExecuteFieldTrajectoryResult::SUCCESSFUL;
        result.message = format("played to the end (%zu commands at %g Hz), then cancelled or preempted before a "
                                "measured tip came to check the goal tolerance",
                                executor_.commandCount(rate_), rate_);
        server_->setPreempted(result, result.message);
        return;
      }
      if (!have) {
        result.error_code = ExecuteFieldTrajectoryResult::GOAL_TOLERANCE_VIOLATED;
        result.message = format("the trajectory was played to its end (%zu commands at %g Hz), but no tip came on "
                                "~tip_measurement within %g s of its last command to check the goal tolerance %g m",
                                executor_.commandCount(rate_), rate_, kGoalMeasurementWait, goal->goal_tolerance);
        server_->setAborted(result, result.message);
        return;
      }
      const double error = distance(tip.point, at.tip);
      if (error > goal->goal_tolerance) {
        result.error_code = ExecuteFieldTrajectoryResult::GOAL_TOLERANCE_VIOLATED;
        result.message = format("the trajectory was played to its end, but the measured tip (%g, %g, %g) m is %g m "
                                "from the predicted end tip (%g, %g, %g) m, beyond the goal tolerance %g m",
                                tip.point.x, tip.point.y, tip.point.z, error, at.tip[0], at.tip[1], at.tip[2],
                                goal->goal_tolerance);
        server_->setAborted(result, result.message);
        return;
      }
    }
    result.error_code = ExecuteFieldTrajectoryResult::SUCCESSFUL;
    result.message = format("played to the end: %zu commands at %g Hz over %.4g s, the field (%.6g, %.6g, %.6g) T at "
                            "the advance %.6g m, the predicted tip at (%.6g, %.6g, %.6g) m",
                            executor_.commandCount(rate_), rate_, executor_.duration(), at.field[0], at.field[1],
                            at.field[2], at.advance, at.tip[0], at.tip[1], at.tip[2]);
    server_->setSucceeded(result, result.message);
  } catch (const std::exception& e) {
    {
      std::lock_guard<std::mutex> lock(stream_mutex_);
      streaming_ = false;
    }
    stream_cv_.notify_all();
    result.error_code = ExecuteFieldTrajectoryResult::INVALID_GOAL;
    result.message = format("~execute failed: %s", e.what());
    if (server_->isActive()) server_->setAborted(result, result.message);
  }
}

}  // namespace mscr_planner
