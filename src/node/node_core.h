// What the node's rooms share: the checked parameters, the catheter kit and the other core objects with the mutex
// that guards them, the current state, the rules every goal of ~reach and ~plan is checked by, the tf buffer, and the
// topics that several services publish on (~centerline, ~field_command, the markers).
#ifndef MSCR_PLANNER_NODE_NODE_CORE_H
#define MSCR_PLANNER_NODE_NODE_CORE_H

#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <geometry_msgs/PointStamped.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "format.h"
#include "markers.h"
#include "master_watch.h"
#include "mscr/mscr_catheter.h"
#include "mscr/mscr_reach.h"
#include "mscr_planner/FieldCommand.h"
#include "mscr_planner/FieldTrajectory.h"
#include "parameters.h"
#include "reach3_service.h"
#include "state_tracker.h"
#include "system.h"
#include "uniform_check.h"

namespace mscr_planner
{

class NodeCore
{
public:
  // Takes the checked parameters and their system (loadSystem), allocates the kit at ~advance_min and advertises
  // ~centerline, ~field_command, the markers and, with a system of coils, ~coil_currents through registry. Throws
  // std::bad_alloc.
  NodeCore(ros::NodeHandle& nh, Registry& registry, NodeParameters& parameters);

  const std::string frame_id;
  const DesignPtr design;
  const RodPtr rod;  // the design's rod, not advanced
  const mscr_params params;
  const mscr_shaft shaft;
  const double advance_min, advance_max;  // [m] the advances the node plans with
  const double transform_timeout;         // [s]
  mscr_reach_spec reach_spec;             // the core's defaults with the design's max_field

  // Guards every member below, so that the services may be served from several threads. A computation run in
  // another thread must take it or own its objects (a kit serves one call at a time).
  std::mutex mutex;
  CatheterPtr kit;  // the rod of the request being answered, with its scratch and states
  // The step-1 state of the last commanded reach, the default start of ~contact.
  struct LastReach {
    StatePtr state;
    double advance = 0.0;  // [m]
    double azimuth = 0.0;  // [rad] its bending plane
    bool have = false;
  } last_reach;
  StateTracker tracker;
  Markers markers;
  // The coils that make the field (the ideal system when ~system_calibration is empty) and ~coil_currents. Read only
  // after the constructor: its calls need no mutex.
  std::unique_ptr<NavigationSystem> system;
  // The uniform-field model's error on /diagnostics, checked for every field commanded with currents (nothing for the
  // ideal system). After system, so that its thread stops before the system goes.
  std::unique_ptr<UniformCheck> uniform_check;
  // ~reach and ~contact in the coils' real field (the 3-D rod): with a system of coils and ~uniform_model false, else
  // null (the uniform answers).
  std::unique_ptr<Reach3> rod3;

  std_msgs::Header header() const;
  // "" when advance [m] lies in the node's range, else the sentence that says why not (what names it).
  std::string checkAdvance(const char* what, double advance) const;
  // Whether a goal of ~reach or ~plan may be planned: a finite target in a frame named without NUL bytes, a press
  // force of 0 or in the band, a fixed advance in the range, and the target had in frame_id (tf2 when stamped in
  // another frame, waiting up to transform_timeout; a stamp too far ahead is refused), finite, in *in_frame.
  // Otherwise false with *status (the values are the same in every service; TRANSFORM_FAILED when the transform
  // cannot be had) and the sentence that says why in *why. Call without the mutex.
  bool goalInFrame(const geometry_msgs::PointStamped& target, double press, bool fix_advance, double advance,
                   geometry_msgs::PointStamped* in_frame, uint8_t* status, std::string* why);
  // The kit moved to advance (checked against the range by the caller).
  mscr_status moveKit(double advance);
  // The shape of state of rod in the plane of azimuth, in path and on ~centerline.
  void publishCenterline(const mscr_rod& rod, const mscr_state& state, double azimuth, const std_msgs::Header& header,
                         nav_msgs::Path& path);
  // The shape of a 3-D state, in path and on ~centerline.
  void publishCenterline3(const mscr_state3& state, const std_msgs::Header& header, nav_msgs::Path& path);
  // The field on ~field_command (when command) and as the arrow of ~markers; with command and currents (the
  // system's currents of that field at clamp, NavigationSystem::currents), the currents on ~coil_currents with the
  // same header and their uniform-model check (uniform_check).
  void publishField(const std_msgs::Header& header, double strength, double angle, double azimuth, double advance,
                    bool command, CoilCurrents* currents = nullptr, const ClampPlacement* clamp = nullptr);
  // The coil currents of the field (strength [T], angle, azimuth [rad] in frame_id) at the clamp, placed by clamp
  // (system->place): NavigationSystem::currents, whose *status, *why and *warning it passes on.
  bool fieldCurrents(const ClampPlacement& clamp, double strength, double angle, double azimuth,
                     CoilCurrents* currents, uint8_t* status, std::string* why, std::string* warning) const;

  // ~execute's stream. While one runs, publishField with command calls stop_stream first, which stops the stream
  // (its last field published as held) and returns once it has stopped, so that a single command of ~reach,
  // ~contact or a click never interleaves with a stream on ~field_command: the single command wins. Set by
  // ExecuteService before the spinner starts and cleared by it; empty without one.
  std::function<void()> stop_stream;
  // One command of the stream on ~field_command (and with currents at clamp, their message on ~coil_currents and
  // their uniform-model check), no marker.
  void publishCommand(const FieldCommand& command, CoilCurrents* currents = nullptr,
                      const ClampPlacement* clamp = nullptr);
  // ~plan's execute: send the trajectory to ~execute as a goal of its own (cancellable there like any other); false
  // with *why when it cannot be sent. Set by ExecuteService; empty without one.
  std::function<bool(const FieldTrajectory& trajectory, std::string* why)> execute_trajectory;
  // ~current_state (latched): the one handle of it, shared by ~plan, ~field_state and ~execute, so that every state
  // goes out through the same latched publisher and a late subscriber gets the newest.
  ros::Publisher current_state_pub;

private:
  std::string checkGoal(const geometry_msgs::PointStamped& target, double press, bool fix_advance, double advance,
                        uint8_t* status) const;
  bool targetInFrame(const geometry_msgs::PointStamped& target, geometry_msgs::PointStamped* out, std::string* why);

  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher centerline_pub_, field_command_pub_;
  std::vector<double> scratch_xyz_;
};

// "" when a string field of a request holds no NUL byte, else the sentence that refuses it: a string is taken whole or
// refused, never cut where the core would stop reading it.
std::string checkWhole(const char* field, const std::string& value);

// Serve a request: whatever the handler throws (no memory, a conversion out of range) becomes status SOLVER_FAILED
// and a message, so that no input makes a service error or takes the node down.
template <class Response, class Handler>
bool guarded(const char* service, Response& response, Handler&& handler)
{
  try {
    handler();
  } catch (const std::exception& e) {
    response = Response();
    response.status = Response::SOLVER_FAILED;
    response.message = format("%s failed: %s", service, e.what());
  }
  return true;
}

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_NODE_CORE_H
