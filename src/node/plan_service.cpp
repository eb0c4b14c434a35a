#include <cmath>
#include <cstring>
#include <mutex>

#include "converter.h"
#include "format.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_status.h"
#include "mscr_planner/FieldTrajectory.h"
#include "plan3_service.h"
#include "services.h"
#include "status_table.h"

namespace mscr_planner
{

PlanService::PlanService(ros::NodeHandle& nh, Registry& registry, NodeCore& core) : core_(core)
{
  field_trajectory_pub_ = registry.advertise<FieldTrajectory>(nh, "field_trajectory", 1, true);
  tip_track_pub_ = registry.advertise<nav_msgs::Path>(nh, "tip_track", 1, true);
  current_state_pub_ = core_.current_state_pub;  // the one handle of it, which ~execute publishes on too
  publishCurrentState();
  server_ = registry.service(nh.advertiseService("plan", &PlanService::servePlan, this));
  field_state_sub_ =
      registry.subscription<FieldCommand>(nh.subscribe("field_state", 10, &PlanService::serveFieldState, this));
}

void PlanService::publishCurrentState()
{
  const mscr_path_point& at = core_.tracker.current();
  current_state_pub_.publish(fieldCommand(core_.header(), at.field, at.field_angle, at.azimuth, at.advance));
}

void PlanService::serveFieldState(const FieldCommand::ConstPtr& applied)
{
  try {
    const double b[3] = {applied->field.x, applied->field.y, applied->field.z};
    std::lock_guard<std::mutex> lock(core_.mutex);
    std::string warning;
    const std::string bad = core_.tracker.apply(b, applied->advance, &warning);
    if (!bad.empty()) {
      ROS_WARN("mscr_planner: ~field_state ignored, the current state is kept: %s", bad.c_str());
      return;
    }
    core_.markers.forgetUnsafePath();
    publishCurrentState();
    if (!warning.empty()) ROS_WARN("mscr_planner: ~field_state: %s", warning.c_str());
  } catch (const std::exception& e) {
    ROS_WARN("mscr_planner: ~field_state could not be taken: %s", e.what());
  }
}

bool PlanService::servePlan(Plan::Request& request, Plan::Response& response)
{
  return guarded("~plan", response, [&] {
    response.success = false;
    response.safe = false;
    response.start_tip_angle = NAN;
    response.snap_time = NAN;
    response.model = core_.rod3 ? "rod3" : "uniform";
    mscr_route route = MSCR_ROUTE_AUTO;
    char why[512] = "";
    response.message = checkWhole("route", request.route);
    if (response.message.empty() && !request.route.empty() &&
        mscr_route_parse(request.route.c_str(), &route, why, sizeof why) != MSCR_OK)
      response.message = format("route: %s", why);
    if (!response.message.empty()) {
      response.status = Plan::Response::INVALID_REQUEST;
      return;
    }
    geometry_msgs::PointStamped in_frame;
    if (!core_.goalInFrame(request.target, request.press_force, request.fix_advance, request.advance, &in_frame,
                           &response.status, &response.message))
      return;
    response.target_in_frame = in_frame;
    const geometry_msgs::Point& target = in_frame.point;
    // The coils' limits and the waypoints' currents are the clamp's: placed before the plan, outside the mutex.
    ClampPlacement clamp;
    if (!core_.system->place(&clamp, &response.message)) {
      response.status = Plan::Response::TRANSFORM_FAILED;
      return;
    }

    std::unique_lock<std::mutex> lock(core_.mutex);
    mscr_path_spec spec = core_.tracker.spec();
    if (!core_.system->ideal()) {
      spec.system = &core_.system->system();
      std::memcpy(spec.clamp, clamp.position, sizeof spec.clamp);
      std::memcpy(spec.clamp_rotation, clamp.rotation, sizeof spec.clamp_rotation);
    }
    const std_msgs::Header h = core_.header();
    const mscr_path_point& at = core_.tracker.current();
    response.start = fieldCommand(h, at.field, at.field_angle, at.azimuth, at.advance);
    response.start_tip_angle = core_.tracker.tipAngle();
    const mscr_path_start start = core_.tracker.start();
    if (core_.rod3) {
      // A system of coils with ~uniform_model false: the 3-D rule (plan3_service.h), computed without the mutex.
      mscr_path_waypoint end;
      if (planRod3(core_, lock, request, target, route, spec, start, clamp, h, response, &end))
        commitPlan(request, response, end);
      return;
    }
    mscr_path_goal goal = {};
    goal.by_target = 1;
    goal.target[0] = target.x;
    goal.target[1] = target.y;
    goal.target[2] = target.z;
    goal.press_force = request.press_force;
    goal.advance_min = request.fix_advance ? request.advance : core_.advance_min;
    goal.advance_max = request.fix_advance ? request.advance : core_.advance_max;
    mscr_path_plan* raw = nullptr;
    const mscr_status st =
        mscr_path_plan_compute(core_.rod.get(), &start, &goal, route, &spec, &core_.params, &raw, why, sizeof why);
    const PlanPtr plan(raw);
    if (!plan || (st != MSCR_OK && st != MSCR_EUNSAFE)) {
      response.status = serviceStatus(st);
      response.message = format("no path to (%g, %g, %g) m: %s", target.x, target.y, target.z,
                                why[0] ? why : mscr_strerror(st));
      return;
    }
    const mscr_path_track& track = *plan->track;
    char variant_words[128];
    response.route = mscr_route_name(plan->route);
    response.variant = mscr_route_variant_name(plan->route, plan->variant, variant_words, sizeof variant_words);
    response.safe = plan->safe != 0;
    response.uniform_safe = response.safe;
    response.duration = track.duration;
    response.trajectory = fieldTrajectory(h, track);
    response.tip_track = tipTrack(h, track);
    response.goal_field_strength = plan->goal.field;
    response.goal_field_angle = plan->goal.field_angle;
    response.goal_field_azimuth = plan->goal.azimuth;
    response.goal_advance = plan->goal.advance;
    response.goal_field = fieldVector(plan->goal.field, plan->goal.field_angle, plan->goal.azimuth);
    {
      CoilCurrents currents;
      std::string warning, currents_why;
      uint8_t currents_status = Plan::Response::OK;
      core_.fieldCurrents(clamp, plan->goal.field, plan->goal.field_angle, plan->goal.azimuth, &currents,
                          &currents_status, &currents_why, &warning);
      response.coil_names = currents.coil_names;
      response.goal_currents = currents.currents;
    }
    response.goal_tip = pointMsg(plan->goal_tip);
    response.uniform_goal_tip = response.goal_tip;
    response.arrival_tip = pointMsg(plan->arrival_tip);
    response.distance = plan->reach_distance;
    response.press_field_strength = plan->press_field;
    response.has_snap = track.snap.kind != MSCR_SNAP_NONE;
    response.snap_time = response.has_snap ? track.snap.time : NAN;
    response.snap_kind = response.has_snap ? mscr_snap_kind_name(track.snap.kind) : "";
    if (response.has_snap) {
      response.snap_field = vector3Msg(track.snap.field_vector);
      response.snap_tip = pointMsg(track.snap.before.tip);
    }
    const std::string variant = response.variant.empty() ? "" : " (" + response.variant + ")";
    char unsafe[512];
    mscr_path_unsafe_text(&track.snap, plan->arrival_tip, plan->goal_tip, unsafe, sizeof unsafe);
    const std::string goal_text =
        format("to %.6g T, %.6g rad, azimuth %.6g rad, advance %.6g m", plan->goal.field, plan->goal.field_angle,
               plan->goal.azimuth, plan->goal.advance);
    core_.markers.showPath(h, *plan, response.tip_track);
    if (st != MSCR_OK) {
      response.status = serviceStatus(st);
      response.message =
          route == MSCR_ROUTE_AUTO
              ? format("no route %s is safe; the best, %s%s: %s", goal_text.c_str(), response.route.c_str(),
                       variant.c_str(), unsafe)
              : format("the route %s%s %s is not safe: %s", response.route.c_str(), variant.c_str(),
                       goal_text.c_str(), unsafe);
      return;
    }
    response.status = Plan::Response::OK;
    response.success = true;
    response.message = format("safe path by the %s route%s %s: %.4g s, %zu waypoints, the tip arriving at (%.6g, "
                              "%.6g, %.6g) m",
                              response.route.c_str(), variant.c_str(), goal_text.c_str(), track.duration,
                              track.n_waypoints, plan->arrival_tip[0], plan->arrival_tip[1], plan->arrival_tip[2]);
    if (track.n_waypoints > 0) {
      commitPlan(request, response, track.waypoints[track.n_waypoints - 1]);
    } else {
      field_trajectory_pub_.publish(response.trajectory);
      tip_track_pub_.publish(response.tip_track);
      if (request.execute) executePlan(response);
    }
  });
}

void PlanService::commitPlan(const Plan::Request& request, Plan::Response& response, const mscr_path_waypoint& end)
{
  field_trajectory_pub_.publish(response.trajectory);
  tip_track_pub_.publish(response.tip_track);
  core_.tracker.arrive(end.at, end.tip_angle);
  publishCurrentState();
  if (request.execute) executePlan(response);
}

void PlanService::executePlan(Plan::Response& response)
{
  std::string why = "the node has no ~execute";
  if (core_.execute_trajectory && core_.execute_trajectory(response.trajectory, &why))
    response.message += "; sent to ~execute";
  else
    response.message += "; not executed: " + why;
}

}  // namespace mscr_planner
