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

#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "mscr/mscr_design.h"
#include "mscr/mscr_force.h"
#include "mscr/mscr_reach.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_workspace_map.h"
#include "master_watch.h"
#include "parameters.h"
#include "mscr_planner/Contact.h"
#include "mscr_planner/FieldCommand.h"
#include "mscr_planner/Plan.h"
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
  // A rod advanced by `advance` [m] with its solver scratch and states, rebuilt only when the advance changes.
  struct AdvancedRod {
    double advance = -1.0;  // [m] the advance of rod; negative before the first build
    RodPtr rod;
    ScratchPtr scratch;
    StatePtr step1;  // a free-tip state of rod
    StatePtr step2;  // a pinned state of rod
  };
  // Make a hold the rod at advance (checked against the range by the caller); MSCR_ENOMEM when memory runs out.
  mscr_status prepare(AdvancedRod& a, double advance);

  bool reach(Reach::Request& request, Reach::Response& response);
  bool contact(Contact::Request& request, Contact::Response& response);
  bool predict(Predict::Request& request, Predict::Response& response);
  bool workspace(Workspace::Request& request, Workspace::Response& response);
  // ~plan: a path of fields from the current state to reach's answer for the target; a safe one is published on
  // ~field_trajectory and ~tip_track and its end becomes the current state.
  bool planPath(Plan::Request& request, Plan::Response& response);
  // ~field_state: the field and advance the field controller applied become the current state (see current_).
  void fieldState(const FieldCommand::ConstPtr& applied);
  // A point published by rviz's Publish Point tool: planned like a ~reach with ~click_press_force; its centreline and
  // markers are published, and its field only with ~command_on_click.
  void clicked(const geometry_msgs::PointStamped::ConstPtr& point);

  // ~reach and the clicks: plan the request; command: publish the field on ~field_command and make the answer the
  // start of ~contact from_last_reach.
  void plan(const Reach::Request& request, Reach::Response& response, bool command);
  // "" when a goal of ~reach or ~plan may be planned (a finite target, a press force of 0 or in the band, a fixed
  // advance in the range), else the sentence that says why not, with *status (the values are the same in every
  // service).
  std::string checkGoal(const geometry_msgs::Point& target, double press, bool fix_advance, double advance,
                        uint8_t* status) const;
  // The target in frame_id_ (tf2 when stamped in another frame, waiting up to transform_timeout_), finite; false with
  // the reason in *why (status TRANSFORM_FAILED) when it cannot be had. Called without core_mutex_.
  bool targetInFrame(const geometry_msgs::PointStamped& target, geometry_msgs::PointStamped* out, std::string* why);
  // Whether the direct move from the current state to the field and advance `to` (reach's answer) is safe, in
  // response's direct_safe and direct_message; called with core_mutex_ held.
  void directMove(const mscr_path_point& to, Reach::Response& response);
  // The current state as a FieldCommand (~current_state, the start of ~plan); called with core_mutex_ held.
  FieldCommand currentState(const std_msgs::Header& header) const;
  // Make the end of a track the current state and publish it; called with core_mutex_ held.
  void setCurrentState(const mscr_path_point& at, double tip_angle);
  // Replace the markers of the safe (or unsafe) plan on ~path_markers and publish them all; called with core_mutex_
  // held.
  void publishPathMarkers(const std_msgs::Header& header, const mscr_path_plan& plan,
                          const nav_msgs::Path& tip_track);
  // "" when advance [m] lies in the node's range, else the sentence that says why not (what names it).
  std::string checkAdvance(const char* what, double advance) const;

  // The body of the background thread: computes the map with map_rod_ and its own solver objects, then the section in
  // space over the range of advances, makes them available to ~reach and ~workspace and publishes them on
  // ~workspace_markers. Touches no other core object.
  void computeWorkspaceMap();

  // Fill a Path with the shape of state of rod in the plane of azimuth and publish it on ~centerline; called with
  // core_mutex_ held.
  void publishCenterline(const mscr_rod& rod, const mscr_state& state, double azimuth, const std_msgs::Header& header,
                         nav_msgs::Path& path);
  // Publish the commanded field on ~field_command (when command) and as an arrow on ~markers.
  void publishField(const std_msgs::Header& header, double strength, double angle, double azimuth, double advance,
                    bool command);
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
  RodPtr rod_;  // the design's rod, not advanced
  mscr_shaft shaft_;
  double advance_min_ = 0.0, advance_max_ = 0.0;  // [m] the advances the node plans with
  AdvancedRod work_;                              // the rod of the request being answered
  StatePtr last_reach_;  // step-1 state of the last commanded reach, the default start of ~contact
  double last_reach_advance_ = 0.0;  // [m] its advance
  double last_reach_azimuth_ = 0.0;  // [rad] its bending plane
  bool have_last_reach_ = false;
  std::vector<double> scratch_xyz_;

  // The current state of the catheter, the start of ~plan and of the direct move of ~reach: at startup zero field at
  // ~advance_min; then the end of the last trajectory published on ~field_trajectory, or the field the controller
  // reported on ~field_state. Which equilibrium: the tip angle in the bending plane of current_.azimuth of the state
  // followed there continuously (the end of the trajectory, or the state followed from the previous one along the
  // straight line to the reported field); NAN when that is unknown (the followed state snapped), meaning the ramp
  // state of the field. Guarded by core_mutex_.
  mscr_path_point current_ = {};
  double current_tip_angle_ = 0.0;  // [rad]
  mscr_path_spec path_spec_;        // the rate limits (~max_*_rate) and the core's other defaults
  // The markers of ~path_markers: the last safe plan's, the last unsafe plan's (until ~field_state reports a state).
  std::vector<visualization_msgs::Marker> safe_markers_, unsafe_markers_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  double transform_timeout_ = 0.2;  // [s]
  double click_press_force_ = 0.0;  // [N]
  bool command_on_click_ = false;
  ros::Subscriber clicked_sub_;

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
  RodPtr map_rod_;       // the rod at advance_min_, of the planar map
  RodPtr map_base_rod_;  // the plain rod, for the section over a range of advances (null for a single advance)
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
  ros::ServiceServer plan_server_;
  ros::Publisher field_trajectory_pub_;
  ros::Publisher tip_track_pub_;
  ros::Publisher current_state_pub_;
  ros::Publisher path_markers_pub_;
  ros::Subscriber field_state_sub_;
  ros::Publisher centerline_pub_;
  ros::Publisher field_command_pub_;
  ros::Publisher markers_pub_;
  ros::Publisher workspace_markers_pub_;
  // Registers the publishers and services again with a master that was restarted.
  std::unique_ptr<MasterWatch> master_watch_;
};

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_PLANNER_NODE_H
