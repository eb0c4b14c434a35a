#include "plan3_service.h"

#include <cmath>
#include <cstring>
#include <memory>

#include "converter.h"
#include "format.h"
#include "mscr/mscr_currents.h"
#include "mscr/mscr_status.h"
#include "node_core.h"
#include "status_table.h"

namespace mscr_planner
{
namespace
{

struct Rod3PlanDeleter {
  void operator()(mscr_rod3_plan* p) const { mscr_rod3_plan_free(p); }
};
using Rod3PlanPtr = std::unique_ptr<mscr_rod3_plan, Rod3PlanDeleter>;

// Where the 3-D rod lost stability on the chosen route, in the reply's terms: the core's time and field at the clamp
// of its snap (mscr_rod3_route.snap_time and snap_field).
struct Snap3 {
  bool snapped = false;
  bool fold = false;
  double time = NAN;            // [s]
  double field[3] = {0, 0, 0};  // [T] at the clamp, in frame_id
};

Snap3 snap3(const mscr_rod3_plan& r3)
{
  Snap3 out;
  const mscr_rod3_route& r = r3.routes[r3.chosen];
  const size_t n = r3.plan->track->n_waypoints, k = r.track.snap_leg;
  if (!r.track.snapped || r.track.reached == 0 || k == 0 || n == 0) return out;
  out.snapped = true;
  out.fold = r.track.fold != 0;
  out.time = r.snap_time;
  for (int a = 0; a < 3; ++a) out.field[a] = r.snap_field[a];
  return out;
}

// Why the chosen route is not safe in 3-D.
std::string unsafeText(const mscr_rod3_plan& r3, const Snap3& snap)
{
  const mscr_rod3_route& r = r3.routes[r3.chosen];
  if (r.track.reached == 0) return "the 3-D rod has no equilibrium at the start's currents";
  if (snap.snapped)
    return format("the 3-D rod %s at %.4g s, field (%.6g, %.6g, %.6g) T at the clamp, tip before (%.6g, %.6g, "
                  "%.6g) m (the full Hessian's verdict)",
                  snap.fold ? "reaches the end of its branch (a fold)" : "loses stability", snap.time,
                  snap.field[0], snap.field[1], snap.field[2], r3.end_tip[0], r3.end_tip[1], r3.end_tip[2]);
  if (r3.plan->track->snap.kind != MSCR_SNAP_NONE) return "it snaps in the uniform model";
  return format("the 3-D rod arrives at (%.6g, %.6g, %.6g) m, not at the goal's 3-D equilibrium (%.6g, %.6g, %.6g) m",
                r3.end_tip[0], r3.end_tip[1], r3.end_tip[2], r3.goal_tip[0], r3.goal_tip[1], r3.goal_tip[2]);
}

// Whether two starts are the same state (a NaN tip angle, the ramp state, equals itself).
bool sameStart(const mscr_path_start& a, const mscr_path_start& b)
{
  const bool tip = a.tip_angle == b.tip_angle || (std::isnan(a.tip_angle) && std::isnan(b.tip_angle));
  return tip && a.at.field == b.at.field && a.at.field_angle == b.at.field_angle && a.at.azimuth == b.at.azimuth &&
         a.at.advance == b.at.advance;
}

}  // namespace

bool planRod3(NodeCore& core, std::unique_lock<std::mutex>& lock, const Plan::Request& request,
              const geometry_msgs::Point& target, mscr_route route, const mscr_path_spec& spec,
              const mscr_path_start& start, const ClampPlacement& clamp, const std_msgs::Header& header,
              Plan::Response& response, mscr_path_waypoint* end)
{
  // The 3-D follow does not move the shaft: the goal at the start's advance unless one is fixed (then the core
  // refuses any other, in its own words).
  mscr_path_goal goal = {};
  goal.by_target = 1;
  goal.target[0] = target.x;
  goal.target[1] = target.y;
  goal.target[2] = target.z;
  goal.advance_min = goal.advance_max = request.fix_advance ? request.advance : start.at.advance;
  char why[512] = "";
  mscr_rod3_plan* raw = nullptr;
  lock.unlock();  // the rod and the parameters are read only; the plan's work is its own
  const mscr_status st =
      mscr_rod3_plan_compute(core.rod.get(), &start, &goal, route, &spec, &core.params, &raw, why, sizeof why);
  const Rod3PlanPtr r3(raw);
  lock.lock();
  if (!r3 || !r3->plan || (st != MSCR_OK && st != MSCR_EUNSAFE)) {
    response.status = serviceStatus(st == MSCR_OK ? MSCR_EINVAL : st);
    response.message = format("no path to (%g, %g, %g) m in the coils' field: %s", target.x, target.y, target.z,
                              why[0] ? why : mscr_strerror(st));
    return false;
  }
  if (!sameStart(core.tracker.start(), start)) {
    response.status = Plan::Response::SOLVER_FAILED;
    response.message = "the current state changed while the plan was computed (~field_state or ~execute): plan again";
    return false;
  }
  const mscr_path_plan& plan = *r3->plan;
  const mscr_path_track& track = *plan.track;
  const mscr_rod3_route& chosen = r3->routes[r3->chosen];
  char variant_words[128];
  response.route = mscr_route_name(plan.route);
  response.variant = mscr_route_variant_name(plan.route, plan.variant, variant_words, sizeof variant_words);
  response.safe = r3->safe != 0;
  response.uniform_safe = plan.safe != 0;
  response.duration = track.duration;
  response.trajectory = fieldTrajectory(header, track);
  // The predicted tips are the 3-D rod's, for the waypoints it reached.
  response.tip_track = tipTrack(header, track);
  const size_t reached = chosen.track.reached < track.n_waypoints ? chosen.track.reached : track.n_waypoints;
  response.tip_track.poses.resize(reached);
  for (size_t k = 0; k < reached; ++k) response.tip_track.poses[k].pose.position = pointMsg(r3->tips + 3 * k);
  response.goal_field_strength = plan.goal.field;
  response.goal_field_angle = plan.goal.field_angle;
  response.goal_field_azimuth = plan.goal.azimuth;
  response.goal_advance = plan.goal.advance;
  response.goal_field = fieldVector(plan.goal.field, plan.goal.field_angle, plan.goal.azimuth);
  {
    CoilCurrents currents;
    std::string warning, currents_why;
    uint8_t currents_status = Plan::Response::OK;
    core.fieldCurrents(clamp, plan.goal.field, plan.goal.field_angle, plan.goal.azimuth, &currents,
                       &currents_status, &currents_why, &warning);
    response.coil_names = currents.coil_names;
    response.goal_currents = currents.currents;
  }
  response.goal_tip = pointMsg(r3->goal_tip);
  response.uniform_goal_tip = pointMsg(r3->uniform_goal_tip);
  response.arrival_tip = pointMsg(r3->end_tip);
  response.distance = r3->reach_distance;
  response.press_field_strength = NAN;
  const Snap3 snap = snap3(*r3);
  response.has_snap = snap.snapped;
  response.snap_time = snap.time;
  response.snap_kind = snap.snapped ? (snap.fold ? "fold" : "unstable") : "";
  if (snap.snapped) {
    response.snap_field = vector3Msg(snap.field);
    response.snap_tip = pointMsg(r3->end_tip);
  }
  for (size_t k = 0; k < r3->n_routes; ++k) {
    const mscr_rod3_route& r = r3->routes[k];
    response.routes_3d.push_back(format("%s: uniform %s, 3-D %s", mscr_route_name(r.route),
                                        r.planar_safe ? "safe" : "unsafe", r.safe ? "safe" : "unsafe"));
  }
  {
    // The markers by the 3-D verdict.
    mscr_path_plan shown = plan;
    shown.safe = r3->safe;
    core.markers.showPath(header, shown, response.tip_track);
  }
  const std::string variant = response.variant.empty() ? "" : " (" + response.variant + ")";
  const std::string goal_text =
      format("to %.6g T, %.6g rad, azimuth %.6g rad, advance %.6g m", plan.goal.field, plan.goal.field_angle,
             plan.goal.azimuth, plan.goal.advance);
  const std::string press_text = request.press_force > 0.0 ? "; the press is left to ~contact" : "";
  if (st != MSCR_OK) {
    response.status = serviceStatus(st);
    response.success = false;
    const std::string unsafe = unsafeText(*r3, snap);
    response.message =
        route == MSCR_ROUTE_AUTO
            ? format("no route %s is safe in the coils' field; the best, %s%s: %s%s", goal_text.c_str(),
                     response.route.c_str(), variant.c_str(), unsafe.c_str(), press_text.c_str())
            : format("the route %s%s %s is not safe in the coils' field: %s%s", response.route.c_str(),
                     variant.c_str(), goal_text.c_str(), unsafe.c_str(), press_text.c_str());
    return false;
  }
  response.status = Plan::Response::OK;
  response.success = true;
  response.message = format("safe path in the coils' field by the %s route%s %s (%s in the uniform model): %.4g s, "
                            "%zu waypoints, the 3-D tip arriving at (%.6g, %.6g, %.6g) m%s",
                            response.route.c_str(), variant.c_str(), goal_text.c_str(),
                            plan.safe ? "safe" : "unsafe", track.duration, track.n_waypoints, r3->end_tip[0],
                            r3->end_tip[1], r3->end_tip[2], press_text.c_str());
  if (track.n_waypoints > 0) *end = track.waypoints[track.n_waypoints - 1];
  return track.n_waypoints > 0;
}

}  // namespace mscr_planner
