#include "system.h"

#include <cmath>
#include <new>
#include <vector>

#include "format.h"
#include "status_table.h"

namespace mscr_planner
{

SystemPtr loadSystem(const NodeParameters& p)
{
  if (p.system_calibration.empty()) {
    // The design's field limit, checked with the design: only memory can be missing.
    SystemPtr ideal(mscr_system_ideal(p.design->max_field));
    if (!ideal) throw std::bad_alloc();
    return ideal;
  }
  mscr_system* loaded = nullptr;
  char why[1024] = "";
  const mscr_status st = mscr_system_load(p.system_calibration.c_str(),
                                          p.system_limits.empty() ? nullptr : p.system_limits.c_str(), &loaded, why,
                                          sizeof why);
  SystemPtr system(loaded);
  if (st == MSCR_ENOMEM) throw std::bad_alloc();
  if (st != MSCR_OK || !system) {
    // The core's sentence names the file at fault; the parameter named is the one that gave it.
    const std::string text = why[0] ? why : mscr_strerror(st);
    const bool limits_at_fault = !p.system_limits.empty() && text.find(p.system_limits) != std::string::npos &&
                                 text.find(p.system_calibration) == std::string::npos;
    throw ParameterError(std::string("mscr_planner: bad parameter ~") +
                         (limits_at_fault ? "system_limits" : "system_calibration") + ": " + text);
  }
  return system;
}

NavigationSystem::NavigationSystem(ros::NodeHandle& nh, Registry& registry, SystemPtr system,
                                   const std::string& system_frame, const std::string& clamp_frame,
                                   double transform_timeout, tf2_ros::Buffer& tf)
    : system_(std::move(system)),
      system_frame_(system_frame),
      clamp_frame_(clamp_frame),
      transform_timeout_(transform_timeout),
      tf_(tf)
{
  // The ideal system has no coils: the topic is not even advertised, so that nothing changes for it.
  if (!ideal()) coil_currents_pub_ = registry.advertise<CoilCurrents>(nh, "coil_currents", 1, true);
}

std::string NavigationSystem::describe() const
{
  if (ideal()) return "ideal";
  const size_t n = mscr_system_coil_count(system_.get());
  return format("'%s' (%zu coil%s, frame '%s')", mscr_system_name(system_.get()), n, n == 1 ? "" : "s",
                system_frame_.c_str());
}

bool NavigationSystem::place(ClampPlacement* clamp, std::string* why) const
{
  *clamp = ClampPlacement();
  if (ideal() || system_frame_ == clamp_frame_) return true;
  geometry_msgs::TransformStamped t;
  try {
    t = tf_.lookupTransform(system_frame_, clamp_frame_, ros::Time(0), ros::Duration(transform_timeout_));
  } catch (const std::exception& e) {  // tf2's TransformException
    std::string reason = e.what();
    for (char& c : reason)
      if (c == '\n') c = ' ';
    *why = format("the clamp cannot be placed in the navigation system: no transform from '%s' to '%s' within "
                  "~transform_timeout %g s (%s), so the coil currents of the field are unknown; nothing was "
                  "commanded",
                  clamp_frame_.c_str(), system_frame_.c_str(), transform_timeout_, reason.c_str());
    return false;
  }
  const geometry_msgs::Vector3& v = t.transform.translation;
  const geometry_msgs::Quaternion& q = t.transform.rotation;
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || !(n > 0.0) || !std::isfinite(n)) {
    *why = format("the transform from '%s' to '%s' is not finite: the clamp cannot be placed in the navigation "
                  "system; nothing was commanded",
                  clamp_frame_.c_str(), system_frame_.c_str());
    return false;
  }
  const double x = q.x / n, y = q.y / n, z = q.z / n, w = q.w / n;
  const double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
                       2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                       2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
  clamp->position[0] = v.x;
  clamp->position[1] = v.y;
  clamp->position[2] = v.z;
  for (int k = 0; k < 9; ++k)
    clamp->rotation[k] = r[k];
  return true;
}

bool NavigationSystem::currents(const ClampPlacement& clamp, const double b[3], CoilCurrents* out, uint8_t* status,
                                std::string* why, std::string* warning) const
{
  *out = CoilCurrents();
  warning->clear();
  if (ideal()) return true;
  const mscr_system* s = system_.get();
  const double* r = clamp.rotation;
  const double* p = clamp.position;
  const double in_system[3] = {r[0] * b[0] + r[1] * b[1] + r[2] * b[2], r[3] * b[0] + r[4] * b[1] + r[5] * b[2],
                               r[6] * b[0] + r[7] * b[1] + r[8] * b[2]};
  const size_t n = mscr_system_coil_count(s);
  std::vector<double> currents(n);
  double max_field = NAN;
  char text[512] = "";
  const mscr_status st = mscr_system_currents(s, p, in_system, 0, currents.data(), &max_field, text, sizeof text);
  const double strength = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  if (st == MSCR_ECURRENT) {
    *status = serviceStatus(st);
    *why = format("the field of %.6g T is beyond the coils of '%s' at the clamp, (%g, %g, %g) m in '%s': the largest "
                  "feasible field along it is %.6g T; nothing was commanded",
                  strength, mscr_system_name(s), p[0], p[1], p[2], system_frame_.c_str(), max_field);
    return false;
  }
  if (st != MSCR_OK) {
    *status = serviceStatus(st);
    *why = format("no coil currents of '%s' make the field at the clamp, (%g, %g, %g) m in '%s': %s; nothing was "
                  "commanded",
                  mscr_system_name(s), p[0], p[1], p[2], system_frame_.c_str(), text[0] ? text : mscr_strerror(st));
    return false;
  }
  *warning = workspaceWarning(clamp);
  out->coil_names.reserve(n);
  for (size_t k = 0; k < n; ++k)
    out->coil_names.push_back(mscr_system_coil_name(s, k));
  out->currents = currents;
  return true;
}

std::string outsideWorkspace(const mscr_system& s, const std::string& system_frame, const double p[3])
{
  if (mscr_system_is_ideal(&s) || mscr_system_in_workspace(&s, p)) return std::string();
  double lo[3], hi[3];
  mscr_system_workspace(&s, lo, hi);
  return format("the clamp, (%g, %g, %g) m in '%s', is outside the workspace of '%s', [%g, %g] x [%g, %g] x "
                "[%g, %g] m: its calibration is extrapolated there",
                p[0], p[1], p[2], system_frame.c_str(), mscr_system_name(&s), lo[0], hi[0], lo[1], hi[1], lo[2],
                hi[2]);
}

std::string NavigationSystem::workspaceWarning(const ClampPlacement& clamp) const
{
  return outsideWorkspace(*system_, system_frame_, clamp.position);
}

FieldLimitPtr NavigationSystem::limit(const ClampPlacement& clamp) const
{
  if (ideal()) return FieldLimitPtr();
  FieldLimitPtr l(mscr_field_limit_at_pose(system_.get(), clamp.position, clamp.rotation));
  // place() gives a finite placement: only memory can be missing.
  if (!l) throw std::bad_alloc();
  return l;
}

void NavigationSystem::publish(const std_msgs::Header& header, CoilCurrents& currents)
{
  if (ideal()) return;
  currents.header = header;
  coil_currents_pub_.publish(currents);
}

}  // namespace mscr_planner
