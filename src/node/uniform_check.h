// The error of the uniform-field model, on /diagnostics. The planner's solvers take the field at the clamp as the
// field along the whole catheter; a navigation system's coils make a field that changes along it. Whenever the node
// commands a field with coil currents, this room solves the 3-D rod in the field those currents really make at the
// clamp's pose (mscr_rod3.h) and the uniform model for the field they make at the clamp, and publishes the distance
// of the two tips as a diagnostic_msgs/DiagnosticStatus: OK within ~uniform_tolerance, WARN beyond it or with the
// clamp outside the calibration's workspace, ERROR when a solve fails. The ideal system (no calibration) has a uniform
// field by definition: nothing is advertised or published for it.
//
// The solves run in a thread of their own at a lower priority (niceness 10), so that a command (a stream of ~execute
// at ~command_rate among them) is never delayed by them: a command that comes while one is checked replaces any command still waiting, and the
// newest is always checked.
#ifndef MSCR_PLANNER_NODE_UNIFORM_CHECK_H
#define MSCR_PLANNER_NODE_UNIFORM_CHECK_H

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <ros/ros.h>
#include <std_msgs/Header.h>

#include "master_watch.h"
#include "mscr/mscr_currents.h"
#include "mscr/mscr_rod3.h"
#include "mscr_planner/CoilCurrents.h"
#include "parameters.h"
#include "system.h"

namespace mscr_planner
{

// One commanded field: the currents at the clamp placed in the system's frame, the rod at the advance [m].
struct UniformCheckCommand {
  std_msgs::Header header;  // the FieldCommand's: its stamp and the clamp's frame
  ClampPlacement clamp;
  std::vector<double> currents;  // [A] in the calibration's coil order
  double advance = 0.0;          // [m]
};

// The check of one command, without ROS: both solves and their comparison on objects allocated once.
class UniformChecker
{
public:
  // For rods of plain on shaft up to advance_max [m] (as the node's kit), solved with params, in system (not ideal),
  // whose frame is named system_frame in the sentences. Throws std::bad_alloc.
  UniformChecker(const mscr_system& system, const std::string& system_frame, const mscr_rod& plain,
                 const mscr_shaft& shaft, double advance_max, const mscr_params& params, double tolerance);
  ~UniformChecker();
  UniformChecker(const UniformChecker&) = delete;
  UniformChecker& operator=(const UniformChecker&) = delete;

  // The status of command c (its name given by the caller): level, message, hardware_id and the key-values of
  // docs/node.md ("The uniform-field model's error"). Throws std::bad_alloc.
  diagnostic_msgs::DiagnosticStatus check(const UniformCheckCommand& c);

private:
  // The key-values of one check (NaN where unknown; stable -1 when not computed).
  void addValues(diagnostic_msgs::DiagnosticStatus* out, double error, const double tip[3],
                 const double uniform_tip[3], const double field[3], bool inside, const UniformCheckCommand& c,
                 int stable, double solve_time) const;

  const mscr_system& system_;
  const std::string system_frame_;
  mscr_params params_;
  const double tolerance_;  // [m]
  CatheterPtr kit_;         // the rod at the command's advance, and the uniform model's scratch and state
  mscr_rod3_work* work_ = nullptr;
  mscr_state3* state_ = nullptr;  // sized to the kit's rod: allocated again only when an advance changes its size
};

class UniformCheck
{
public:
  // With a system of coils, advertises /diagnostics through registry and starts the checking thread; nothing for the
  // ideal system. name is the status's name. Throws std::bad_alloc.
  UniformCheck(ros::NodeHandle& nh, Registry& registry, const NavigationSystem& system, const std::string& name,
               const mscr_rod& plain, const mscr_shaft& shaft, double advance_max, const mscr_params& params,
               double tolerance);
  // Stops the thread (a check under way finishes first).
  ~UniformCheck();
  UniformCheck(const UniformCheck&) = delete;
  UniformCheck& operator=(const UniformCheck&) = delete;

  // A field was commanded with currents at clamp: queue its check and return at once (a no-op for the ideal system).
  void commanded(const std_msgs::Header& header, const ClampPlacement& clamp, const CoilCurrents& currents,
                 double advance);

private:
  void run();

  const std::string name_;
  std::unique_ptr<UniformChecker> checker_;  // null for the ideal system
  ros::Publisher diagnostics_pub_;
  std::mutex mutex_;  // guards the members below
  std::condition_variable wake_;
  UniformCheckCommand pending_;
  bool have_pending_ = false;
  bool stop_ = false;
  std::thread thread_;  // last: started once everything above is made
};

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_UNIFORM_CHECK_H
