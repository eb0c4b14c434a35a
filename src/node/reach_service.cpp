#include <cmath>
#include <new>

#include "converter.h"
#include "format.h"
#include "mscr/mscr_goal.h"
#include "mscr/mscr_status.h"
#include "services.h"
#include "status_table.h"

namespace mscr_planner
{

ReachService::ReachService(ros::NodeHandle& nh, Registry& registry, NodeCore& core, WorkspaceService& workspace,
                           const NodeParameters& parameters)
    : core_(core),
      workspace_(workspace),
      click_press_force_(parameters.click_press_force),
      command_on_click_(parameters.command_on_click)
{
  server_ = registry.service(nh.advertiseService("reach", &ReachService::serveReach, this));
  if (parameters.clicked_point_topic.empty()) return;
  // Clicks are solved on a kit of their own, outside the core's mutex, which they take only to publish: a flood of
  // them leaves the services the core objects.
  click_kit_.reset(mscr_catheter_alloc(core.rod.get(), &core.shaft, core.advance_max));
  if (!click_kit_) throw std::bad_alloc();
  // A queue of one on a callback queue of their own, served by one thread: while a click is planned, newer clicks
  // replace the pending one, and the services' threads never wait behind clicks.
  ros::SubscribeOptions options = ros::SubscribeOptions::create<geometry_msgs::PointStamped>(
      parameters.clicked_point_topic, 1, boost::bind(&ReachService::serveClick, this, boost::placeholders::_1), ros::VoidPtr(),
      &click_queue_);
  clicked_sub_ = registry.subscription<geometry_msgs::PointStamped>(ros::NodeHandle().subscribe(options));
  click_spinner_.reset(new ros::AsyncSpinner(1, &click_queue_));
  click_spinner_->start();
}

ReachService::~ReachService()
{
  if (click_spinner_) click_spinner_->stop();
}

bool ReachService::serveReach(Reach::Request& request, Reach::Response& response)
{
  return guarded("~reach", response, [&] { reach(request, response, true, core_.kit.get()); });
}

void ReachService::serveClick(const geometry_msgs::PointStamped::ConstPtr& point)
{
  Reach::Request request;
  request.target = *point;
  request.press_force = click_press_force_;
  Reach::Response response;
  guarded("the clicked point", response, [&] { reach(request, response, command_on_click_, click_kit_.get()); });
  if (response.success)
    ROS_INFO("mscr_planner: clicked point%s: %s", command_on_click_ ? " (commanded)" : " (preview, not commanded)",
             response.message.c_str());
  else
    ROS_WARN("mscr_planner: clicked point: %s", response.message.c_str());
}

void ReachService::reach(const Reach::Request& request, Reach::Response& response, bool command, mscr_catheter* kit)
{
  const double press = request.press_force;
  response.success = false;
  response.model = core_.rod3 ? "rod3" : "uniform";
  geometry_msgs::PointStamped in_frame;
  if (!core_.goalInFrame(request.target, press, request.fix_advance, request.advance, &in_frame, &response.status,
                         &response.message))
    return;
  response.target_in_frame = in_frame;
  const geometry_msgs::Point& target = in_frame.point;
  // The coils' limit and the answer's currents are the clamp's: placed before the solve, outside the mutex (the
  // ideal system needs no placement).
  ClampPlacement clamp;
  if (!core_.system->place(&clamp, &response.message)) {
    response.status = Reach::Response::TRANSFORM_FAILED;
    return;
  }
  const FieldLimitPtr limit = core_.system->limit(clamp);
  const double lo = request.fix_advance ? request.advance : core_.advance_min;
  const double hi = request.fix_advance ? request.advance : core_.advance_max;
  // With a system of coils, the 3-D rod in their field (reach3_service.h).
  if (core_.rod3) {
    core_.rod3->reach(target, press, lo, hi, clamp, limit.get(), command, response);
    return;
  }

  // The core's mutex guards its kit; another kit is the caller's alone, and the mutex is taken only to publish.
  std::unique_lock<std::mutex> lock(core_.mutex, std::defer_lock);
  if (kit == core_.kit.get()) lock.lock();
  // The core decides between the planar reach, seeded by the workspace map of the rod at advance_min when it is
  // finished, and the reach in space.
  WorkspaceService::MapState map_state;
  const std::shared_ptr<const mscr_workspace_map> map = workspace_.readyMap(&map_state);
  mscr_goal_spec spec;
  mscr_goal_spec_default(&spec, &core_.design->material);
  spec.space.reach = core_.reach_spec;
  spec.space.reach.field_limit = limit.get();
  spec.space.advance_min = lo;
  spec.space.advance_max = hi;
  spec.space.shaft = core_.shaft;
  spec.space.press_force = press;
  spec.map = map.get();
  spec.map_advance = core_.advance_min;
  const double xyz[3] = {target.x, target.y, target.z};
  mscr_goal_result out = {};
  char why[512] = "";
  const mscr_status st = mscr_goal_reach(kit, xyz, &spec, &core_.params, &out, why, sizeof why);
  if (!lock.owns_lock()) lock.lock();
  const mscr_space_reach_result& r = out.reach;
  const bool planar = out.planar != 0;
  const bool have_map = planar && map && !map->inert;
  const char* guess = "reach in space";
  if (planar) {
    guess = "built-in first guesses";
    if (out.guess == MSCR_REACH_GUESS_MAP)
      guess = "first guess from the workspace map";
    else if (out.guess == MSCR_REACH_GUESS_MAP_RETRIED)
      guess = "built-in first guesses after the map's nearest sample missed";
    else if (map_state == WorkspaceService::MapState::kComputing)
      guess = "built-in first guesses, no workspace map yet";
    else if (map_state == WorkspaceService::MapState::kOff)
      guess = "built-in first guesses, the workspace map is off";
    else if (map_state == WorkspaceService::MapState::kFailed)
      guess = "built-in first guesses, the workspace map failed";
  }
  if (st != MSCR_OK && st != MSCR_EUNREACHABLE && st != MSCR_EUNATTAINABLE && st != MSCR_ECURRENT) {
    response.status = serviceStatus(st);
    response.message = format("reach of (%g, %g, %g) m failed: %s", target.x, target.y, target.z,
                              why[0] ? why : mscr_strerror(st));
    return;
  }
  response.field_strength = r.field;
  response.field_angle = r.field_angle;
  response.field_azimuth = r.azimuth;
  response.advance = r.advance;
  response.field = fieldVector(r.field, r.field_angle, r.azimuth);
  response.tip_angle = r.tip_angle;
  response.tip = pointMsg(r.tip);
  response.uniform_tip = response.tip;
  response.distance = r.distance;
  response.press_field_strength = r.press_field;
  response.press_force = r.press_force;
  // The currents of the answer's field (of the nearest feasible tip, or of the largest force within the coils).
  CoilCurrents currents;
  std::string warning;
  uint8_t currents_status = Reach::Response::OK;
  std::string currents_why;
  const bool have_currents =
      core_.fieldCurrents(clamp, r.field, r.field_angle, r.azimuth, &currents, &currents_status, &currents_why,
                          &warning);
  response.coil_names = currents.coil_names;
  response.currents = currents.currents;
  const std::string where = lo == hi ? format("at the advance %g m", lo) : format("over the advances [%g, %g] m", lo, hi);
  if (st == MSCR_EUNREACHABLE) {
    response.status = serviceStatus(st);
    std::string map_says;
    if (have_map) {
      const int inside = mscr_workspace_map_contains(map.get(), target.x, target.y);
      const double outside_by = mscr_workspace_map_boundary_distance(map.get(), target.x, target.y);
      if (!inside)
        map_says = format("; the workspace map puts (%g, %g) m %.3g m outside its boundary", target.x, target.y,
                          outside_by);
      else
        map_says = format("; the workspace map puts (%g, %g) m inside, %.3g m from its boundary (outlines accurate "
                          "to %.3g m)",
                          target.x, target.y, outside_by, map->cell);
    }
    response.message = format("target (%g, %g, %g) m is outside the workspace up to max_field %g T %s: the nearest "
                              "reachable tip is (%.6g, %.6g, %.6g) m, %.3g m away, at %.6g T, %.6g rad, azimuth %.6g "
                              "rad, advance %.6g m (%s)%s",
                              target.x, target.y, target.z, core_.reach_spec.max_field, where.c_str(), r.tip[0],
                              r.tip[1], r.tip[2], r.distance, r.field, r.field_angle, r.azimuth, r.advance, guess,
                              map_says.c_str());
    return;
  }
  if (st == MSCR_ECURRENT) {
    response.status = serviceStatus(st);
    const double cap = mscr_field_cap(limit.get(), core_.reach_spec.max_field, r.field_angle, r.azimuth);
    if (!r.reachable)
      response.message = format("target (%g, %g, %g) m is reached %s only by fields beyond the coils of '%s' at the "
                                "clamp: the nearest feasible tip is (%.6g, %.6g, %.6g) m, %.3g m away, at %.6g T, "
                                "%.6g rad, azimuth %.6g rad, advance %.6g m (the largest feasible field along it is "
                                "%.6g T); nothing was commanded",
                                target.x, target.y, target.z, where.c_str(), mscr_system_name(&core_.system->system()),
                                r.tip[0], r.tip[1], r.tip[2], r.distance, r.field, r.field_angle, r.azimuth,
                                r.advance, cap);
    else
      response.message = format("target (%g, %g, %g) m is reached %s but presses with %g N only beyond the coils of "
                                "'%s' at the clamp: the largest force within them is %.6g N at %.6g T (from %.6g T, "
                                "%.6g rad, azimuth %.6g rad, advance %.6g m; the largest feasible field along it is "
                                "%.6g T); nothing was commanded",
                                target.x, target.y, target.z, where.c_str(), press,
                                mscr_system_name(&core_.system->system()), r.press_force, r.press_field, r.field,
                                r.field_angle, r.azimuth, r.advance, cap);
    return;
  }
  if (st == MSCR_EUNATTAINABLE) {
    response.status = serviceStatus(st);
    response.message = format("target (%g, %g, %g) m is reached %s but no answer presses with %g N up to max_field %g "
                              "T: the largest force available is %.6g N at %.6g T (from %.6g T, %.6g rad, azimuth "
                              "%.6g rad, advance %.6g m)",
                              target.x, target.y, target.z, where.c_str(), press, core_.reach_spec.max_field,
                              r.press_force, r.press_field, r.field, r.field_angle, r.azimuth, r.advance);
    return;
  }
  // The answer's state is the kit's free state, at the answer's advance: for the centreline and for ~contact.
  const mscr_state& answer = *kit->free_state;
  // A field the coils cannot make is not commanded, and the answer is not the start of ~contact.
  if (!have_currents) {
    response.status = currents_status;
    response.message = currents_why;
    return;
  }
  if (command) {
    NodeCore::LastReach& last = core_.last_reach;
    if (last.state->n_elements != answer.n_elements) {
      StatePtr resized(mscr_state_alloc(answer.n_elements));
      if (!resized) {
        response.status = Reach::Response::SOLVER_FAILED;
        response.message = "out of memory for the state of the reach";
        return;
      }
      last.state = std::move(resized);
    }
    mscr_state_copy(last.state.get(), &answer);
    last.advance = r.advance;
    last.azimuth = r.azimuth;
    last.have = true;
  }
  response.status = Reach::Response::OK;
  response.success = true;
  const std::string pressing =
      press > 0.0 ? format("; ~contact presses with %g N at %.6g T", r.press_force, r.press_field) : std::string();
  if (planar && lo == 0.0)
    response.message = format("tip on (%.6g, %.6g) m within %.2g m at %.6g T, %.6g rad (%s)", r.tip[0], r.tip[1],
                              r.distance, r.field, r.field_angle, guess);
  else
    response.message = format("tip on (%.6g, %.6g, %.6g) m within %.2g m at %.6g T, %.6g rad, azimuth %.6g rad, "
                              "advance %.6g m (%s %s)%s",
                              r.tip[0], r.tip[1], r.tip[2], r.distance, r.field, r.field_angle, r.azimuth, r.advance,
                              guess, where.c_str(), pressing.c_str());
  if (!warning.empty()) response.message += "; warning: " + warning;
  const std_msgs::Header h = core_.header();
  core_.publishCenterline(*kit->rod, answer, r.azimuth, h, response.centerline);
  core_.markers.showTarget(h, target);
  core_.publishField(h, r.field, r.field_angle, r.azimuth, r.advance, command, &currents, &clamp);
  response.direct_safe = core_.tracker.directMove(pathPoint(r.field, r.field_angle, r.azimuth, r.advance),
                                                  &response.direct_message);
}

}  // namespace mscr_planner
