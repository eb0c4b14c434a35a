#include "reach_target_service.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <vector>

#include "converter.h"
#include "format.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_status.h"
#include "mscr_planner/ModelEstimate.h"
#include "sim_catheter.h"

namespace mscr_planner
{
namespace
{

// [s] How often a wait for a measurement looks again.
const double kPoll = 0.002;
// [s] Beyond a trajectory's duration, how long ~execute may take to answer before the move counts as failed.
const double kExecuteMargin = 10.0;

double norm3(const double v[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

double distance(const geometry_msgs::Point& a, const double b[3])
{
  return std::sqrt((a.x - b[0]) * (a.x - b[0]) + (a.y - b[1]) * (a.y - b[1]) + (a.z - b[2]) * (a.z - b[2]));
}

// [rad] The angle between two field vectors (0 when either is zero), as the executor measures a turn.
double turn(const double a[3], const double b[3])
{
  const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  const double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  if (norm3(a) == 0.0 || norm3(b) == 0.0) return 0.0;
  return std::atan2(norm3(c), dot);
}

uint8_t loopStatus(mscr_status st)
{
  switch (st) {
    case MSCR_EFIELD:
    case MSCR_ECURRENT:
      return ReachTargetResult::LIMIT;
    case MSCR_EUNREACHABLE:
    case MSCR_EUNATTAINABLE:
      return ReachTargetResult::UNREACHABLE;
    case MSCR_EUNSAFE:
      return ReachTargetResult::UNSAFE;
    default:
      return ReachTargetResult::UNSAFE;
  }
}

double seconds(std::chrono::steady_clock::time_point since)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

FieldTrajectory commandedTrajectory(const std_msgs::Header& header, const mscr_path_track& track,
                                    const double offset[3], const double start_field[3], double start_advance,
                                    const mscr_path_spec& spec)
{
  FieldTrajectory t;
  t.header = header;
  t.waypoints.resize(std::max<size_t>(track.n_waypoints, 1));
  std::vector<double> fields(3 * t.waypoints.size());
  for (size_t i = 0; i < t.waypoints.size(); ++i) {
    double* b = &fields[3 * i];
    FieldWaypoint& w = t.waypoints[i];
    if (i == 0) {
      std::memcpy(b, start_field, 3 * sizeof(double));
      w.advance = start_advance;
    } else {
      for (int k = 0; k < 3; ++k) b[k] = track.waypoints[i].field_vector[k] - offset[k];
      w.advance = track.waypoints[i].at.advance;
    }
    w.field = vector3Msg(b);
  }
  double time = 0.0;
  for (size_t i = 1; i < t.waypoints.size(); ++i) {
    const double* a = &fields[3 * (i - 1)];
    const double* b = &fields[3 * i];
    const double planned = track.waypoints[i].time - track.waypoints[i - 1].time;
    const double least = std::max({std::fabs(norm3(b) - norm3(a)) / spec.max_field_rate,
                                   turn(a, b) / spec.max_turn_rate,
                                   std::fabs(t.waypoints[i].advance - t.waypoints[i - 1].advance) /
                                       spec.max_advance_rate});
    time += std::max(planned, least * (1.0 + 1e-6));
    t.waypoints[i].time_from_start = ros::Duration(time);
  }
  return t;
}

namespace
{
// The estimator's spec: a mean of kLoopSamples measurements has 1 / sqrt(kLoopSamples) of the tracker's deviation.
EstimatorSpec loopSpec()
{
  EstimatorSpec spec;
  spec.tip_sigma /= std::sqrt(static_cast<double>(kLoopSamples));
  return spec;
}
}  // namespace

ReachTargetService::ReachTargetService(ros::NodeHandle& nh, Registry& registry, NodeCore& core)
    : core_(core), estimator_(*core.rod, core.shaft, core.advance_max, core.params, loopSpec())
{
  corrected_.reset(mscr_rod_clone(core.rod.get()));
  if (!corrected_) throw std::bad_alloc();
  estimate_pub_ = registry.advertise<ModelEstimate>(nh, "model_estimate", 1, true);
  publishEstimate();
  tip_sub_ = registry.subscription<geometry_msgs::PointStamped>(
      nh.subscribe("tip_measurement", 10, &ReachTargetService::serveTipMeasurement, this));
  execute_client_.reset(new ExecuteClient(nh, "execute", false));
  server_.reset(new Server(nh, "reach_target", [this](const ReachTargetGoalConstPtr& g) { serveGoal(g); }, false));
  const std::string action = nh.resolveName("reach_target");
  registry.record(false, action + "/goal", ros::message_traits::datatype<ReachTargetActionGoal>());
  registry.record(false, action + "/cancel", ros::message_traits::datatype<actionlib_msgs::GoalID>());
  registry.record(true, action + "/status", ros::message_traits::datatype<actionlib_msgs::GoalStatusArray>());
  registry.record(true, action + "/result", ros::message_traits::datatype<ReachTargetActionResult>());
  registry.record(true, action + "/feedback", ros::message_traits::datatype<ReachTargetActionFeedback>());
  server_->start();
}

ReachTargetService::~ReachTargetService()
{
  server_.reset();  // joins the action's thread
  execute_client_.reset();
}

void ReachTargetService::serveTipMeasurement(const geometry_msgs::PointStamped::ConstPtr& tip)
{
  // Only tips in the node's frame (or none named) are taken: the loop compares them with the model's.
  if (!tip->header.frame_id.empty() && tip->header.frame_id != core_.frame_id) {
    ROS_WARN_THROTTLE(5.0, "mscr_planner: ~reach_target ignores measured tips in the frame '%s' (not '%s')",
                      tip->header.frame_id.c_str(), core_.frame_id.c_str());
    return;
  }
  if (!std::isfinite(tip->point.x) || !std::isfinite(tip->point.y) || !std::isfinite(tip->point.z)) return;
  std::lock_guard<std::mutex> lock(measurement_mutex_);
  tips_.push_back(*tip);
  while (tips_.size() > 4 * kLoopSamples) tips_.pop_front();
}

bool ReachTargetService::waitMeasurement(const ros::Time& since, double timeout, geometry_msgs::PointStamped* tip)
{
  ros::WallTime until = ros::WallTime::now() + ros::WallDuration(timeout);
  ros::Time last = since;
  unsigned taken = 0;
  double sum[3] = {0.0, 0.0, 0.0};
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(measurement_mutex_);
      for (const geometry_msgs::PointStamped& t : tips_) {
        if (t.header.stamp < last || (taken > 0 && t.header.stamp == last)) continue;
        sum[0] += t.point.x;
        sum[1] += t.point.y;
        sum[2] += t.point.z;
        last = t.header.stamp;
        *tip = t;
        until = ros::WallTime::now() + ros::WallDuration(timeout);
        if (++taken == kLoopSamples) break;
      }
    }
    if (taken == kLoopSamples) {
      tip->point.x = sum[0] / taken;
      tip->point.y = sum[1] / taken;
      tip->point.z = sum[2] / taken;
      return true;
    }
    if (ros::WallTime::now() >= until || server_->isPreemptRequested() || !ros::ok()) return false;
    ros::WallDuration(kPoll).sleep();
  }
}

void ReachTargetService::publishEstimate()
{
  ModelEstimate m;
  m.header = core_.header();
  const MismatchEstimate& e = estimator_.estimate();
  m.ratio = e.ratio;
  m.field_offset = vector3Msg(e.field_offset);
  for (int i = 0; i < 16; ++i) m.covariance[i] = estimator_.covariance()[i];
  m.measurements = estimator_.measurements();
  estimate_pub_.publish(m);
}

bool ReachTargetService::planMove(const double target[3], FieldTrajectory* trajectory, double end_field[3],
                                  double* end_advance, uint8_t* status, std::string* why)
{
  std::lock_guard<std::mutex> estimate_lock(estimate_mutex_);
  const MismatchEstimate e = estimator_.estimate();
  std::lock_guard<std::mutex> lock(core_.mutex);
  const mscr_path_start commanded = core_.tracker.commanded();
  double commanded_field[3];
  mscr_space_field_vector(commanded.at.field, commanded.at.field_angle, commanded.at.azimuth, commanded_field);
  // The start on the corrected model: the field the catheter feels is the commanded one plus the offset.
  double applied[3];
  for (int k = 0; k < 3; ++k) applied[k] = commanded_field[k] + e.field_offset[k];
  mscr_path_start start;
  mscr_space_field_of_vector(applied, &start.at.field, &start.at.field_angle, &start.at.azimuth);
  start.at.advance = commanded.at.advance;
  start.tip_angle = NAN;  // the ramp state, where every plan ends
  mscr_path_goal goal = {};
  goal.by_target = 1;
  std::memcpy(goal.target, target, sizeof goal.target);
  goal.advance_min = core_.advance_min;
  goal.advance_max = core_.advance_max;
  // Commands stay within max_field: the applied fields are planned within it less the offset's length.
  mscr_params params = core_.params;
  params.max_field = core_.params.max_field - norm3(e.field_offset);
  if (start.at.field > params.max_field) {
    *status = ReachTargetResult::LIMIT;
    *why = format("the current state's field, %g T with the estimated offset, is above the loop's limit %g T",
                  start.at.field, params.max_field);
    return false;
  }
  const mscr_path_spec spec = core_.tracker.spec();
  char text[512] = "";
  mscr_path_plan* raw = nullptr;
  const mscr_status st =
      mscr_path_plan_compute(corrected_.get(), &start, &goal, MSCR_ROUTE_AUTO, &spec, &params, &raw, text, sizeof text);
  const PlanPtr plan(raw);
  if (st != MSCR_OK || !plan) {
    *status = loopStatus(st);
    *why = format("no safe path to (%g, %g, %g) m on the corrected model: %s", target[0], target[1], target[2],
                  text[0] ? text : mscr_strerror(st));
    return false;
  }
  *trajectory = commandedTrajectory(core_.header(), *plan->track, e.field_offset, commanded_field,
                                    commanded.at.advance, spec);
  const FieldWaypoint& end = trajectory->waypoints.back();
  end_field[0] = end.field.x;
  end_field[1] = end.field.y;
  end_field[2] = end.field.z;
  *end_advance = end.advance;
  return true;
}

bool ReachTargetService::execute(const FieldTrajectory& trajectory, uint8_t* status, std::string* why)
{
  *status = ReachTargetResult::EXECUTION_FAILED;
  if (!execute_client_->waitForServer(ros::Duration(2.0))) {
    *why = "~execute is not connected";
    return false;
  }
  ExecuteFieldTrajectoryGoal goal;
  goal.trajectory = trajectory;
  execute_client_->sendGoal(goal);
  const double duration = trajectory.waypoints.back().time_from_start.toSec();
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(duration + kExecuteMargin);
  while (!execute_client_->waitForResult(ros::Duration(0.01))) {
    if (server_->isPreemptRequested() || !ros::ok()) {
      execute_client_->cancelGoal();
      execute_client_->waitForResult(ros::Duration(1.0));
      *status = ReachTargetResult::PREEMPTED;
      *why = "cancelled during a move (its field held where it stopped)";
      return false;
    }
    if (ros::WallTime::now() > until) {
      execute_client_->cancelGoal();
      *why = "~execute did not finish the move in time";
      return false;
    }
  }
  const ExecuteFieldTrajectoryResultConstPtr result = execute_client_->getResult();
  if (!result || result->error_code != ExecuteFieldTrajectoryResult::SUCCESSFUL ||
      execute_client_->getState() != actionlib::SimpleClientGoalState::SUCCEEDED) {
    *why = format("~execute did not play the move: %s", result ? result->message.c_str() : "no result");
    if (result && result->message.find("above max_field") != std::string::npos) *status = ReachTargetResult::LIMIT;
    if (result && result->message.find("current") != std::string::npos) *status = ReachTargetResult::LIMIT;
    return false;
  }
  return true;
}

void ReachTargetService::serveGoal(const ReachTargetGoalConstPtr& goal)
{
  ReachTargetResult result;
  result.error = NAN;
  result.open_loop_error = NAN;
  result.corrections = 0;
  auto finish = [&](uint8_t status, const std::string& message) {
    result.status = status;
    result.message = message;
    if (status == ReachTargetResult::REACHED)
      server_->setSucceeded(result, message);
    else if (status == ReachTargetResult::PREEMPTED)
      server_->setPreempted(result, message);
    else
      server_->setAborted(result, message);
  };
  try {
    const double timeout = goal->measurement_timeout == 0.0 ? kLoopMeasurementTimeout : goal->measurement_timeout;
    std::string bad;
    if (!(goal->tolerance > 0.0) || !std::isfinite(goal->tolerance))
      bad = format("tolerance must be positive and finite (got %g m)", goal->tolerance);
    else if (goal->max_corrections < 1)
      bad = "max_corrections must be at least 1";
    else if (!(timeout > 0.0) || !std::isfinite(timeout))
      bad = format("measurement_timeout must be positive and finite, or 0 for %g s (got %g s)",
                   kLoopMeasurementTimeout, goal->measurement_timeout);
    if (!bad.empty()) return finish(ReachTargetResult::INVALID_GOAL, bad);
    geometry_msgs::PointStamped in_frame;
    uint8_t goal_status = 0;
    if (!core_.goalInFrame(goal->target, 0.0, false, 0.0, &in_frame, &goal_status, &bad))
      return finish(ReachTargetResult::INVALID_GOAL, bad);
    const double target[3] = {in_frame.point.x, in_frame.point.y, in_frame.point.z};
    if (goal->reset_estimate) {
      std::lock_guard<std::mutex> lock(estimate_mutex_);
      estimator_.reset();
      corrected_.reset(mscr_rod_clone(core_.rod.get()));
      if (!corrected_) throw std::bad_alloc();
      publishEstimate();
    }

    double best = INFINITY;
    unsigned stalled = 0;
    for (uint32_t move = 0;; ++move) {
      const auto started = std::chrono::steady_clock::now();
      FieldTrajectory trajectory;
      double end_field[3], end_advance;
      uint8_t status = 0;
      std::string why;
      if (!planMove(target, &trajectory, end_field, &end_advance, &status, &why)) return finish(status, why);
      double compute = seconds(started);
      if (!execute(trajectory, &status, &why)) return finish(status, why);
      const ros::Time settled = ros::Time::now() + ros::Duration(kLoopSettleTime);
      geometry_msgs::PointStamped tip;
      if (!waitMeasurement(settled, timeout, &tip)) {
        if (server_->isPreemptRequested()) return finish(ReachTargetResult::PREEMPTED, "cancelled");
        return finish(ReachTargetResult::NO_MEASUREMENT,
                      format("no measured tip on ~tip_measurement within %g s after the move %u settled", timeout,
                             move));
      }
      const double error = distance(tip.point, target);
      result.error = error;
      result.measured_tip = tip;
      result.measured_tip.header.frame_id = core_.frame_id;
      result.errors.push_back(error);
      result.corrections = move;
      if (move == 0) result.open_loop_error = error;
      const auto updating = std::chrono::steady_clock::now();
      ReachTargetFeedback feedback;
      {
        std::lock_guard<std::mutex> lock(estimate_mutex_);
        const double measured[3] = {tip.point.x, tip.point.y, tip.point.z};
        const std::string failed = estimator_.update(end_field, end_advance, measured, nullptr, nullptr);
        if (!failed.empty()) ROS_WARN("mscr_planner: ~reach_target: the estimate was not updated: %s", failed.c_str());
        corrected_.reset(mscr_rod_clone(core_.rod.get()));
        if (!corrected_) throw std::bad_alloc();
        mscr_shaft shaft = core_.shaft;
        mscr_sim::scaleRodModel(corrected_.get(), &shaft, 1.0, estimator_.estimate().ratio);
        feedback.ratio = estimator_.estimate().ratio;
        feedback.field_offset = vector3Msg(estimator_.estimate().field_offset);
        publishEstimate();
      }
      compute += seconds(updating);
      feedback.correction = move;
      feedback.measured_tip = result.measured_tip;
      feedback.error = error;
      feedback.compute_time = compute;
      server_->publishFeedback(feedback);
      if (error <= goal->tolerance)
        return finish(ReachTargetResult::REACHED,
                      format("the measured tip is %g m from the target after %u corrections (open loop %g m)", error,
                             move, result.open_loop_error));
      if (error < best) {
        best = error;
        stalled = 0;
      } else if (++stalled >= kLoopStallCorrections) {
        return finish(ReachTargetResult::NOT_CONVERGING,
                      format("the measured error has not decreased below %g m in %u corrections (now %g m)", best,
                             stalled, error));
      }
      if (move >= goal->max_corrections)
        return finish(ReachTargetResult::MAX_CORRECTIONS,
                      format("the measured tip is still %g m from the target after %u corrections (tolerance %g m)",
                             error, move, goal->tolerance));
      if (server_->isPreemptRequested()) return finish(ReachTargetResult::PREEMPTED, "cancelled between corrections");
    }
  } catch (const std::exception& e) {
    finish(ReachTargetResult::EXECUTION_FAILED, format("~reach_target failed: %s", e.what()));
  }
}

}  // namespace mscr_planner
