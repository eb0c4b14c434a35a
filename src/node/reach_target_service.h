// ~reach_target: the action ReachTarget, the closed loop from measured tips (docs/loop.md). Each move is planned by
// the core's path planner (mscr_path_plan_compute) as a safe path from the commanded state to the target, on the
// model corrected by the estimate (ModelEstimator: the rod's A M scaled by the ratio, the field offset subtracted
// from the commands), played by ~execute (its own actionlib client), and followed by a measured tip taken after the
// move settled (~tip_measurement), which updates the estimate (~model_estimate) before the next correction.
#ifndef MSCR_PLANNER_NODE_REACH_TARGET_SERVICE_H
#define MSCR_PLANNER_NODE_REACH_TARGET_SERVICE_H

#include <deque>
#include <memory>
#include <mutex>
#include <string>

#include <actionlib/client/simple_action_client.h>
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>

#include "master_watch.h"
#include "model_estimator.h"
#include "mscr_planner/ExecuteFieldTrajectoryAction.h"
#include "mscr_planner/FieldTrajectory.h"
#include "mscr_planner/ReachTargetAction.h"
#include "node_core.h"

namespace mscr_planner
{

// [s] How long after the end of a move a measurement must have been taken to count as settled (the quasi-static
// catheter follows the last command at once; the margin covers the stamps' rounding and the tracker's own delay
// being stamped at the time it measured).
const double kLoopSettleTime = 0.05;
// [s] The default measurement timeout of a goal.
const double kLoopMeasurementTimeout = 2.0;
// Corrections without a new smallest error before the loop says it is not converging.
const unsigned kLoopStallCorrections = 3;
// Settled measurements averaged after each move: the tracker's noise is independent from one measurement to the
// next (the simulator's is), so the mean of n has 1 / sqrt(n) of its deviation; 10 take 0.2 s at 50 Hz.
const unsigned kLoopSamples = 10;

// The commanded trajectory of a plan made on the corrected model: every waypoint's field minus the estimated offset,
// the first waypoint the commanded start exactly (start_field [T], start_advance [m]), and each segment's time
// stretched where the commanded fields would turn or change faster than the rate limits allow (their least time
// times (1 + 1e-6)).
FieldTrajectory commandedTrajectory(const std_msgs::Header& header, const mscr_path_track& track,
                                    const double offset[3], const double start_field[3], double start_advance,
                                    const mscr_path_spec& spec);

class ReachTargetService
{
public:
  // Advertises ~reach_target and ~model_estimate (latched) and subscribes to ~tip_measurement. Throws
  // std::bad_alloc.
  ReachTargetService(ros::NodeHandle& nh, Registry& registry, NodeCore& core);
  ~ReachTargetService();

  ReachTargetService(const ReachTargetService&) = delete;
  ReachTargetService& operator=(const ReachTargetService&) = delete;

private:
  using Server = actionlib::SimpleActionServer<ReachTargetAction>;
  using ExecuteClient = actionlib::SimpleActionClient<ExecuteFieldTrajectoryAction>;

  void serveGoal(const ReachTargetGoalConstPtr& goal);
  void serveTipMeasurement(const geometry_msgs::PointStamped::ConstPtr& tip);
  // Plan the next move to target [m] on the corrected model from the commanded state: the commanded trajectory in
  // *trajectory, its end's commanded field and advance in end_field, *end_advance. false with *status and *why.
  bool planMove(const double target[3], FieldTrajectory* trajectory, double end_field[3], double* end_advance,
                uint8_t* status, std::string* why);
  // Play it by ~execute; false with *why (PREEMPTED in *status when this goal was cancelled on the way).
  bool execute(const FieldTrajectory& trajectory, uint8_t* status, std::string* why);
  // Wait for kLoopSamples measured tips stamped at or after since, each within timeout [s] of wall time of the one
  // before, and give their mean (stamped as the last); false when they did not come or the goal was cancelled.
  bool waitMeasurement(const ros::Time& since, double timeout, geometry_msgs::PointStamped* tip);
  void publishEstimate();

  NodeCore& core_;
  std::mutex estimate_mutex_;  // guards the estimator and the corrected rod (the action's thread and the publisher)
  ModelEstimator estimator_;
  RodPtr corrected_;  // the node's rod with A M scaled by the estimate's ratio

  std::mutex measurement_mutex_;
  std::deque<geometry_msgs::PointStamped> tips_;  // the newest measured tips, oldest first

  ros::Subscriber tip_sub_;
  ros::Publisher estimate_pub_;
  std::unique_ptr<ExecuteClient> execute_client_;
  std::unique_ptr<Server> server_;
};

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_REACH_TARGET_SERVICE_H
