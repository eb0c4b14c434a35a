#include "uniform_check.h"

#include <cmath>
#include <exception>
#include <new>
#include <utility>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <diagnostic_msgs/KeyValue.h>

#include "format.h"
#include "mscr/mscr_clock.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_status.h"
#include "system.h"

namespace mscr_planner
{

namespace
{

// The check's thread runs at this niceness (Linux: per thread), so that on a loaded machine the services and the
// stream, whose latency counts, come first; a check is advice, published when there is time for it.
const int kCheckNiceness = 10;

void addValue(diagnostic_msgs::DiagnosticStatus* s, const char* key, const std::string& value)
{
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  s->values.push_back(kv);
}

// Every digit: a reader compares the numbers, not their rounding.
void addNumber(diagnostic_msgs::DiagnosticStatus* s, const char* key, double value)
{
  addValue(s, key, format("%.17g", value));
}

void addVector(diagnostic_msgs::DiagnosticStatus* s, const char* x, const char* y, const char* z, const double v[3])
{
  addNumber(s, x, v[0]);
  addNumber(s, y, v[1]);
  addNumber(s, z, v[2]);
}

}  // namespace

UniformChecker::UniformChecker(const mscr_system& system, const std::string& system_frame, const mscr_rod& plain,
                               const mscr_shaft& shaft, double advance_max, const mscr_params& params,
                               double tolerance)
    : system_(system), system_frame_(system_frame), params_(params), tolerance_(tolerance)
{
  // The node's kit was made of the same arguments: only memory can be missing.
  kit_.reset(mscr_catheter_alloc(&plain, &shaft, advance_max));
  if (!kit_) throw std::bad_alloc();
  work_ = mscr_rod3_work_alloc(kit_->capacity);
  if (!work_) throw std::bad_alloc();
}

UniformChecker::~UniformChecker()
{
  mscr_state3_free(state_);
  mscr_rod3_work_free(work_);
}

diagnostic_msgs::DiagnosticStatus UniformChecker::check(const UniformCheckCommand& c)
{
  diagnostic_msgs::DiagnosticStatus out;
  out.hardware_id = mscr_system_name(&system_);
  const double* clamp = c.clamp.position;
  const bool inside = mscr_system_in_workspace(&system_, clamp) != 0;
  char why[512] = "";
  if (mscr_catheter_set_advance(kit_.get(), c.advance, why, sizeof why) != MSCR_OK) {
    // The node commands only advances of its range, which is the kit's.
    out.level = diagnostic_msgs::DiagnosticStatus::ERROR;
    out.message = format("the rod at the commanded advance cannot be had: %s", why);
    const double unknown[3] = {NAN, NAN, NAN};
    addValues(&out, NAN, unknown, unknown, unknown, inside, c, -1, NAN);
    return out;
  }
  const mscr_rod& rod = *kit_->rod;
  const size_t points = mscr_space_centerline_points(&rod);
  if (!state_ || state_->n_elements != rod.n_elements || state_->n_points != points) {
    mscr_state3_free(state_);
    state_ = mscr_state3_alloc(rod.n_elements, points);
    if (!state_) throw std::bad_alloc();
  }

  // The field the currents make along the catheter, and at the clamp (the origin of its frame).
  mscr_field3_system in_system;
  mscr_field3_system_set(&in_system, &system_, clamp, c.clamp.rotation, c.currents.data());
  const mscr_field3 field = {mscr_field3_system_eval, &in_system};
  const double origin[3] = {0.0, 0.0, 0.0};
  double b[3], g[9];
  const bool defined = mscr_field3_system_eval(&in_system, origin, b, g) == 0;

  // The uniform model of the node's answers: the planar equilibrium ramped from zero in the field at the clamp,
  // turned into its bending plane.
  double strength = NAN, angle = NAN, azimuth = NAN;
  double uniform_tip[3] = {NAN, NAN, NAN};
  mscr_status uniform = MSCR_EFIELD;
  if (defined) {
    mscr_space_field_of_vector(b, &strength, &angle, &azimuth);
    uniform = mscr_shape_solve(&rod, strength, angle, &params_, kit_->scratch, kit_->free_state);
    const mscr_state& planar = *kit_->free_state;
    if (uniform == MSCR_OK) mscr_space_from_plane(planar.tip_x, planar.tip_y, azimuth, uniform_tip);
  }

  // The 3-D rod in the field that changes along it, from the straight rod with the field ramped from zero: the same
  // history as the uniform answer's, so that the two tips differ by the model alone and not by a branch.
  char why3[512] = "";
  const double t0 = mscr_clock_seconds();
  const mscr_status solved =
      mscr_rod3_solve(&rod, &field, nullptr, nullptr, &params_, work_, state_, why3, sizeof why3);
  const double solve_time = mscr_clock_seconds() - t0;
  double tip[3] = {NAN, NAN, NAN};
  if (solved == MSCR_OK)
    for (int k = 0; k < 3; ++k)
      tip[k] = state_->tip[k];
  const double error = std::sqrt((tip[0] - uniform_tip[0]) * (tip[0] - uniform_tip[0]) +
                                 (tip[1] - uniform_tip[1]) * (tip[1] - uniform_tip[1]) +
                                 (tip[2] - uniform_tip[2]) * (tip[2] - uniform_tip[2]));

  if (!defined) {
    out.level = diagnostic_msgs::DiagnosticStatus::ERROR;
    out.message = format("the field of '%s' is not defined at the clamp, (%g, %g, %g) m in '%s': the uniform model's "
                         "error is unknown",
                         out.hardware_id.c_str(), clamp[0], clamp[1], clamp[2], system_frame_.c_str());
  } else if (solved != MSCR_OK) {
    out.level = diagnostic_msgs::DiagnosticStatus::ERROR;
    // A fold on the way (the 3-D rod snaps before the full field) is one of these: the state at the field is not
    // known, nor is the error.
    out.message = format("the 3-D rod in the field of '%s' was not solved for the commanded currents (%s): %s; the "
                         "uniform model's error is unknown",
                         out.hardware_id.c_str(), mscr_strerror(solved), why3[0] ? why3 : mscr_strerror(solved));
  } else if (uniform != MSCR_OK) {
    out.level = diagnostic_msgs::DiagnosticStatus::ERROR;
    out.message = format("the uniform model was not solved for the field at the clamp, %.6g T at %.6g rad: %s; its "
                         "error is unknown",
                         strength, angle, mscr_strerror(uniform));
  } else if (error > tolerance_) {
    out.level = diagnostic_msgs::DiagnosticStatus::WARN;
    out.message = format("the uniform model misses the tip by %.3g mm, beyond ~uniform_tolerance %.3g mm, in the "
                         "field of '%s' (%.6g T at the clamp)",
                         1e3 * error, 1e3 * tolerance_, out.hardware_id.c_str(), strength);
  } else {
    out.level = diagnostic_msgs::DiagnosticStatus::OK;
    out.message = format("the uniform model's tip is within %.3g mm of the 3-D rod's (~uniform_tolerance %.3g mm), in "
                         "the field of '%s' (%.6g T at the clamp)",
                         1e3 * error, 1e3 * tolerance_, out.hardware_id.c_str(), strength);
  }
  if (!inside) {
    if (out.level == diagnostic_msgs::DiagnosticStatus::OK) out.level = diagnostic_msgs::DiagnosticStatus::WARN;
    out.message += "; " + outsideWorkspace(system_, system_frame_, clamp);
  }

  const double unknown[3] = {NAN, NAN, NAN};
  // The full Hessian's verdict, when the solver gives one.
  addValues(&out, error, tip, uniform_tip, defined ? b : unknown, inside, c, solved == MSCR_OK ? state_->stable : -1,
            solve_time);
  return out;
}

void UniformChecker::addValues(diagnostic_msgs::DiagnosticStatus* out, double error, const double tip[3],
                               const double uniform_tip[3], const double field[3], bool inside,
                               const UniformCheckCommand& c, int stable, double solve_time) const
{
  addNumber(out, "uniform_error_m", error);
  addVector(out, "tip_x_m", "tip_y_m", "tip_z_m", tip);
  addVector(out, "uniform_tip_x_m", "uniform_tip_y_m", "uniform_tip_z_m", uniform_tip);
  addVector(out, "field_x_T", "field_y_T", "field_z_T", field);
  addValue(out, "in_workspace", inside ? "true" : "false");
  addNumber(out, "uniform_tolerance_m", tolerance_);
  addNumber(out, "advance_m", c.advance);
  addVector(out, "clamp_x_m", "clamp_y_m", "clamp_z_m", c.clamp.position);
  addValue(out, "stable", stable == 1 ? "true" : stable == 0 ? "false" : "not computed");
  addNumber(out, "solve_time_s", solve_time);
}

UniformCheck::UniformCheck(ros::NodeHandle& nh, Registry& registry, const NavigationSystem& system,
                           const std::string& name, const mscr_rod& plain, const mscr_shaft& shaft,
                           double advance_max, const mscr_params& params, double tolerance)
    : name_(name)
{
  if (system.ideal()) return;
  checker_.reset(new UniformChecker(system.system(), system.frame(), plain, shaft, advance_max, params, tolerance));
  // The standard topic, shared with every other node's diagnostics: not latched, as diagnostics are not.
  diagnostics_pub_ = registry.advertise<diagnostic_msgs::DiagnosticArray>(nh, "/diagnostics", 10, false);
  thread_ = std::thread(&UniformCheck::run, this);
}

UniformCheck::~UniformCheck()
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void UniformCheck::commanded(const std_msgs::Header& header, const ClampPlacement& clamp,
                             const CoilCurrents& currents, double advance)
{
  if (!checker_) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.header = header;
    pending_.clamp = clamp;
    pending_.currents = currents.currents;
    pending_.advance = advance;
    have_pending_ = true;
  }
  wake_.notify_one();
}

void UniformCheck::run()
{
  // Where the system refuses it, the thread keeps the node's priority: nothing else changes.
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kCheckNiceness);
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || have_pending_; });
    if (stop_) return;
    // Taken, not copied: nothing is allocated with the lock held.
    UniformCheckCommand command;
    std::swap(command, pending_);
    have_pending_ = false;
    lock.unlock();
    try {
      diagnostic_msgs::DiagnosticArray array;
      array.header = command.header;
      array.status.push_back(checker_->check(command));
      array.status.back().name = name_;
      diagnostics_pub_.publish(array);
    } catch (const std::exception& e) {  // memory: this check is lost, the node serves on
      ROS_WARN_THROTTLE(1.0, "mscr_planner: the uniform model's error was not checked: %s", e.what());
    }
    lock.lock();
  }
}

}  // namespace mscr_planner
