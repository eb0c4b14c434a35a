// ~execute: the actionlib action ExecuteFieldTrajectory. A goal's trajectory is checked by the TrajectoryExecutor
// (executor.h) from the commanded state and streamed on ~field_command at ~command_rate from a thread of its own with
// absolute deadlines on the steady clock; feedback after every command; ~tip_measurement compared with the predicted
// tip. A cancel, a new goal or a single command of another service stops the stream at once and holds the last
// field; the commanded state becomes where the stream ended or stopped.
#ifndef MSCR_PLANNER_NODE_EXECUTE_SERVICE_H
#define MSCR_PLANNER_NODE_EXECUTE_SERVICE_H

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>

#include <actionlib/client/simple_action_client.h>
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>

#include "executor.h"
#include "master_watch.h"
#include "mscr_planner/ExecuteFieldTrajectoryAction.h"
#include "node_core.h"

namespace mscr_planner
{

class ExecuteService
{
public:
  // Advertises ~execute and subscribes to ~tip_measurement; sets core.stop_stream and core.execute_trajectory.
  ExecuteService(ros::NodeHandle& nh, Registry& registry, NodeCore& core, const NodeParameters& parameters);
  // Stops a running stream (its field held) and the action server's thread.
  ~ExecuteService();

  ExecuteService(const ExecuteService&) = delete;
  ExecuteService& operator=(const ExecuteService&) = delete;

private:
  using Server = actionlib::SimpleActionServer<ExecuteFieldTrajectoryAction>;
  using Client = actionlib::SimpleActionClient<ExecuteFieldTrajectoryAction>;
  // Why a stream stops before its end.
  enum class Stop { kNone, kPreempted, kCommand, kPathTolerance, kShutdown };

  void serveExecute(const ExecuteFieldTrajectoryGoalConstPtr& goal);
  void servePreempt();
  void serveTipMeasurement(const geometry_msgs::PointStamped::ConstPtr& tip);
  // core.stop_stream: stop a running stream and wait until it has stopped.
  void stopForCommand();
  // Play the loaded trajectory; returns why it stopped, with the time [s] of the last command in *stopped_at and the
  // last command in *last.
  Stop stream(const ExecuteFieldTrajectoryGoal& goal, double* stopped_at, FieldCommand* last, std::string* why);
  // The command message of the stream at c, stamped now.
  FieldCommand commandMessage(const TrajectoryCommand& c) const;
  // The newest measured tip stamped at or after `since`, in *tip; false when none.
  bool measurement(const ros::Time& since, geometry_msgs::PointStamped* tip);
  // One command on ~field_command, with a system of coils its currents at clamp_ on ~coil_currents.
  void publish(const FieldCommand& command, const double field[3]);
  // ~current_state after the commanded state changed; with the core's mutex held.
  void publishCurrentState();

  NodeCore& core_;
  const double rate_;  // [Hz] ~command_rate
  TrajectoryExecutor executor_;  // used by the action's thread only
  ClampPlacement clamp_;         // the clamp in the system's frame, placed for each goal (action's thread only)

  std::mutex stream_mutex_;  // guards the two below
  std::condition_variable stream_cv_;
  bool streaming_ = false;
  Stop stop_ = Stop::kNone;
  bool shutting_down_ = false;

  std::mutex measurement_mutex_;
  geometry_msgs::PointStamped tip_;
  bool have_tip_ = false;

  ros::Subscriber tip_sub_;
  std::unique_ptr<Server> server_;
  std::unique_ptr<Client> client_;  // ~plan's execute sends its goals through it
};

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_EXECUTE_SERVICE_H
