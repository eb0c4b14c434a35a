// The navigation system of the node: the coils of ~system_calibration with the limits of ~system_limits (or the
// ideal system when no calibration is given), where the clamp sits in the system's frame (~system_frame, by tf), and
// the coil currents published on ~coil_currents beside every FieldCommand. The models are the core's (mscr_system.h).
#ifndef MSCR_PLANNER_NODE_SYSTEM_H
#define MSCR_PLANNER_NODE_SYSTEM_H

#include <cstdint>
#include <string>

#include <ros/ros.h>
#include <tf2_ros/buffer.h>

#include "master_watch.h"
#include "mscr/mscr_system.h"
#include "mscr_planner/CoilCurrents.h"
#include "parameters.h"

namespace mscr_planner
{

// The system that the checked parameters name: the calibration and limits files read by the core, or the ideal system
// of the design's max_field when ~system_calibration is empty. Throws ParameterError with the file's one-line error
// (a file that cannot be read, or a key that is missing or wrong), std::bad_alloc when memory runs out.
SystemPtr loadSystem(const NodeParameters& parameters);

// The sentence that says a clamp at p [m] in system_frame lies outside the calibration's workspace of s, "" inside it
// (and for the ideal system).
std::string outsideWorkspace(const mscr_system& s, const std::string& system_frame, const double p[3]);

// Where the clamp sits in the system's frame: the origin of frame_id and its axes.
struct ClampPlacement {
  double position[3] = {0.0, 0.0, 0.0};                              // [m] in system_frame
  double rotation[9] = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};  // frame_id to system_frame, row-major
};

class NavigationSystem
{
public:
  // Takes the system (loadSystem) and, for electromagnets, advertises ~coil_currents through registry; tf is the
  // node's buffer, which outlives this object.
  NavigationSystem(ros::NodeHandle& nh, Registry& registry, SystemPtr system, const std::string& system_frame,
                   const std::string& clamp_frame, double transform_timeout, tf2_ros::Buffer& tf);

  bool ideal() const { return mscr_system_is_ideal(system_.get()) != 0; }
  const mscr_system& system() const { return *system_; }
  const std::string& frame() const { return system_frame_; }
  // "'OctoMag' (8 coils, frame 'mns')" or "ideal", for the node's startup line.
  std::string describe() const;

  // The clamp placed in the system's frame by tf, waiting up to the transform timeout (the latest transform). The
  // ideal system needs no placement: true. Otherwise false with the sentence that says why in *why (the service
  // status TRANSFORM_FAILED). Call without the core's mutex.
  bool place(ClampPlacement* clamp, std::string* why) const;

  // The coil currents that make the field b [T], given in frame_id, at the clamp: b is turned into the system's frame
  // and the core's backward model is asked for currents at the clamp's position. true with *currents filled (its
  // header is set when published) and, when the clamp lies outside the calibration's workspace, the sentence that
  // says so in *warning ("" otherwise). false with *status (CURRENT_LIMIT when the coils cannot make b within their
  // limits, with the largest feasible field along it in *why; INVALID_REQUEST when the system has no answer at the
  // clamp, a field undefined there or coils that cannot make every direction) and *why. The ideal system: true, with
  // *currents empty.
  bool currents(const ClampPlacement& clamp, const double b[3], CoilCurrents* currents, uint8_t* status,
                std::string* why, std::string* warning) const;

  // outsideWorkspace of the clamp.
  std::string workspaceWarning(const ClampPlacement& clamp) const;

  // The system's field limit at the clamp, its directions in frame_id (the clamp's): what the node's solves take
  // instead of |B| <= max_field. nullptr for the ideal system. Throws std::bad_alloc when memory runs out.
  FieldLimitPtr limit(const ClampPlacement& clamp) const;

  // Publish currents on ~coil_currents with header; nothing for the ideal system.
  void publish(const std_msgs::Header& header, CoilCurrents& currents);

private:
  SystemPtr system_;
  const std::string system_frame_, clamp_frame_;
  const double transform_timeout_;  // [s]
  tf2_ros::Buffer& tf_;
  ros::Publisher coil_currents_pub_;
};

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_SYSTEM_H
