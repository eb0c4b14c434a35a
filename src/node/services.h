// The node's service adapters: each converts its requests into core calls on the shared NodeCore and converts the
// answers back; none decides what the core decides (which reach, what a status means, what a route is called). Each
// handler is named after the service or topic it serves.
#ifndef MSCR_PLANNER_NODE_SERVICES_H
#define MSCR_PLANNER_NODE_SERVICES_H

#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <geometry_msgs/PointStamped.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "master_watch.h"
#include "mscr/mscr_workspace_map.h"
#include "mscr_planner/Contact.h"
#include "mscr_planner/FieldCommand.h"
#include "mscr_planner/Plan.h"
#include "mscr_planner/Predict.h"
#include "mscr_planner/Reach.h"
#include "mscr_planner/Workspace.h"
#include "node_core.h"

namespace mscr_planner
{

// ~workspace, and the map computed in a background thread at startup: the planar map of the rod at advance_min, then
// the section in space over the range of advances, published on ~workspace_markers. With a system of coils the thread
// first waits (up to 10 s) for the clamp's transform and the planar map is cut at the coils' limit there, with no
// solid in space. ~reach takes its first guesses from the finished map.
class WorkspaceService
{
public:
  enum class MapState { kOff, kComputing, kReady, kFailed };
  WorkspaceService(ros::NodeHandle& nh, Registry& registry, NodeCore& core, const NodeParameters& parameters);
  // Cancels the map when it is still being computed and waits for its thread (a few milliseconds; while it waits for
  // the clamp's transform, up to ~transform_timeout more).
  ~WorkspaceService();
  // Starts the map's thread (when the map is on). Call last: nothing may throw once it runs.
  void start();
  // The finished map, or null while it is computed, when it failed or when it is off; *state says which.
  std::shared_ptr<const mscr_workspace_map> readyMap(MapState* state);

private:
  bool serveWorkspace(Workspace::Request& request, Workspace::Response& response);
  // The body of the thread: reads only its own rods, the parameters and map_spec_, and hands its results over under
  // mutex_.
  void computeWorkspaceMap();

  NodeCore& core_;
  bool enabled_;
  mscr_workspace_map_spec map_spec_;
  mscr_space_map_spec section_spec_;  // the section over the range of advances (its map: map_spec_)
  RodPtr map_rod_;       // the rod at advance_min, of the planar map
  RodPtr map_base_rod_;  // the plain rod, for the section over a range of advances (null for a single advance)
  std::mutex mutex_;
  MapState state_ = MapState::kOff;
  std::shared_ptr<const mscr_workspace_map> map_;
  Workspace::Response response_;  // the answer once the map is finished (or failed)
  ros::WallTime started_;
  // Raised by the destructor: the map's computation reads it before every solve and stops (mscr_workspace_map_spec).
  volatile int cancel_ = 0;
  std::thread thread_;
  ros::ServiceServer server_;
};

// ~reach, and the points published by rviz's Publish Point tool: planned like a ~reach with ~click_press_force; their
// centreline and markers are published, and their field only with ~command_on_click. Clicks have a callback queue and
// a thread of their own and a queue of one: a flood of clicks plans only the newest pending one, and the services keep
// their threads.
class ReachService
{
public:
  ReachService(ros::NodeHandle& nh, Registry& registry, NodeCore& core, WorkspaceService& workspace,
               const NodeParameters& parameters);
  ~ReachService();

private:
  bool serveReach(Reach::Request& request, Reach::Response& response);
  void serveClick(const geometry_msgs::PointStamped::ConstPtr& point);
  // Reach the request's target on kit (the core's, under its mutex, or the clicks' own); command: publish the field
  // on ~field_command and make the answer the start of ~contact from_last_reach.
  void reach(const Reach::Request& request, Reach::Response& response, bool command, mscr_catheter* kit);

  NodeCore& core_;
  WorkspaceService& workspace_;
  double click_press_force_;  // [N]
  bool command_on_click_;
  ros::ServiceServer server_;
  CatheterPtr click_kit_;  // the clicks' own rod, scratch and states
  ros::CallbackQueue click_queue_;
  ros::Subscriber clicked_sub_;
  std::unique_ptr<ros::AsyncSpinner> click_spinner_;
};

// ~predict, the step-1 equilibrium of a field at an advance, and ~contact, the press of the tip with a force from a
// step-1 state (the last commanded reach, or a field given).
class EquilibriumServices
{
public:
  EquilibriumServices(ros::NodeHandle& nh, Registry& registry, NodeCore& core);

private:
  bool servePredict(Predict::Request& request, Predict::Response& response);
  bool serveContact(Contact::Request& request, Contact::Response& response);
  NodeCore& core_;
  ros::ServiceServer predict_server_, contact_server_;
};

// ~plan: a path of fields from the current state to the reach of a target; a safe one is published on
// ~field_trajectory and ~tip_track and its end becomes the current state. With a system of coils and ~uniform_model
// false it is planned by the 3-D rule (plan3_service.h). ~field_state: the field and advance the
// field controller applied become the current state. ~current_state publishes it after every change.
class PlanService
{
public:
  PlanService(ros::NodeHandle& nh, Registry& registry, NodeCore& core);

private:
  bool servePlan(Plan::Request& request, Plan::Response& response);
  void serveFieldState(const FieldCommand::ConstPtr& applied);
  // Publish the tracker's state on ~current_state; called with the core's mutex held.
  void publishCurrentState();
  // A safe plan ending at end: published on ~field_trajectory and ~tip_track, its end the current state, and sent to
  // ~execute when asked; called with the core's mutex held.
  void commitPlan(const Plan::Request& request, Plan::Response& response, const mscr_path_waypoint& end);
  // Send the reply's trajectory to ~execute, the message saying whether it went.
  void executePlan(Plan::Response& response);

  NodeCore& core_;
  ros::ServiceServer server_;
  ros::Publisher field_trajectory_pub_, tip_track_pub_, current_state_pub_;
  ros::Subscriber field_state_sub_;
};

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_SERVICES_H
