// The mscr_planner node: reads and validates its private parameters, keeps the core objects, advertises the
// services and topics, and converts between requests and core calls. The physics is in the core.
#ifndef MSCR_PLANNER_NODE_PLANNER_NODE_H
#define MSCR_PLANNER_NODE_PLANNER_NODE_H

#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include "mscr/mscr_design.h"
#include "mscr/mscr_force.h"
#include "mscr/mscr_reach.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_workspace_map.h"
#include "master_watch.h"
#include "parameters.h"
#include "mscr_planner/Contact.h"
#include "mscr_planner/Predict.h"
#include "mscr_planner/Reach.h"
#include "mscr_planner/Workspace.h"

namespace mscr_planner
{

class PlannerNode
{
public:
  // Reads and validates the parameters (checkParameters), allocates the core objects once, advertises, and starts the
  // workspace map in a background thread. Throws ParameterError. The services may be called from several threads at once.
  explicit PlannerNode(const ros::NodeHandle& private_nh);
  // Cancels the workspace map when it is still being computed and waits for its thread (a few milliseconds).
  ~PlannerNode();

  PlannerNode(const PlannerNode&) = delete;
  PlannerNode& operator=(const PlannerNode&) = delete;

private:
  bool reach(Reach::Request& request, Reach::Response& response);
  bool contact(Contact::Request& request, Contact::Response& response);
  bool predict(Predict::Request& request, Predict::Response& response);
  bool workspace(Workspace::Request& request, Workspace::Response& response);

  // The body of the background thread: computes the map with map_rod_ and its own solver objects, then makes it
  // available to ~reach and ~workspace and publishes it on ~workspace_markers. Touches no other core object.
  void computeWorkspaceMap();

  // Fill a Path with the shape of state and publish it on ~centerline; called with core_mutex_ held.
  void publishCenterline(const mscr_state& state, const std_msgs::Header& header, nav_msgs::Path& path);
  // Publish the commanded field on ~field_command and as an arrow on ~markers.
  void publishFieldCommand(const std_msgs::Header& header, double strength, double angle);
  std_msgs::Header header() const;

  ros::NodeHandle nh_;
  std::string frame_id_;

  // The core objects, allocated once at startup. core_mutex_ guards all of them (and scratch_xy_), so that the
  // services may be served from several threads. A computation run in another thread must take the mutex or own
  // its workspace and states (a workspace serves one call at a time).
  std::mutex core_mutex_;
  DesignPtr design_;
  mscr_params params_;
  mscr_reach_spec reach_spec_;
  RodPtr rod_;
  ScratchPtr workspace_;
  StatePtr predict_state_;  // step-1 answer of ~predict
  StatePtr reach_state_;    // step-1 answer of ~reach being computed
  StatePtr last_reach_;     // step-1 state of the last successful ~reach, the default start of ~contact
  bool have_last_reach_ = false;
  StatePtr step1_state_;    // step-1 state of a ~contact given its own field
  StatePtr contact_state_;  // step-2 answer of ~contact
  std::vector<double> scratch_xy_;

  // What rviz shows besides the centreline: the last reached target and the commanded field. The whole array is
  // republished (latched) on every change, so a late subscriber gets both.
  enum { kTargetMarker, kFieldMarker, kMarkerCount };
  visualization_msgs::MarkerArray markers_;

  // The workspace map. Its thread reads only map_rod_ (a rod of its own) and map_spec_, and hands its results over
  // under map_mutex_; ~reach and ~workspace take a shared reference to the finished map, which never changes.
  enum class MapState { kOff, kComputing, kReady, kFailed };
  // The finished map, or null while it is computed, when it failed or when it is off; *state says which.
  std::shared_ptr<const mscr_workspace_map> readyMap(MapState* state);
  mscr_workspace_map_spec map_spec_;
  RodPtr map_rod_;
  std::mutex map_mutex_;
  MapState map_state_ = MapState::kOff;
  std::shared_ptr<const mscr_workspace_map> map_;
  Workspace::Response map_response_;  // the answer of ~workspace once the map is finished (or failed)
  ros::WallTime map_started_;
  // Raised by the destructor: the map's computation reads it before every solve and stops (mscr_workspace_map_spec).
  volatile int map_cancel_ = 0;
  std::thread map_thread_;

  ros::ServiceServer reach_server_;
  ros::ServiceServer contact_server_;
  ros::ServiceServer predict_server_;
  ros::ServiceServer workspace_server_;
  ros::Publisher centerline_pub_;
  ros::Publisher field_command_pub_;
  ros::Publisher markers_pub_;
  ros::Publisher workspace_markers_pub_;
  // Registers the publishers and services again with a master that was restarted.
  std::unique_ptr<MasterWatch> master_watch_;
};

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_PLANNER_NODE_H
