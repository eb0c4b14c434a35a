#include "planner_node.h"

#include <cmath>
#include <new>
#include <utility>

#include "converter.h"
#include "format.h"
#include "mscr/mscr_contact.h"
#include "mscr/mscr_design.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_status.h"
#include "mscr_planner/FieldCommand.h"

namespace mscr_planner
{

namespace
{

// rviz only: the target sphere is this fraction of the rod length across, and the field arrow is this fraction of
// the rod length long at max_field.
const double kTargetMarkerScale = 0.05;
const double kFieldArrowScale = 0.5;
// rviz only: the outlines of the workspace map are drawn this fraction of the rod length wide (0.09 mm for 30 mm),
// thin beside the crescent of about 1 mm that the default design reaches.
const double kOutlineWidthScale = 0.003;

// The workspace map runs on one thread (one core), so that the services keep the other core of a two-core machine
// while it is computed.
const unsigned kMapThreads = 1;
// [s] How often the node asks the ROS master whether it still knows the node (one small XML-RPC call on loopback):
// after a restart of the master, services and latched topics are found again within this period.
const double kMasterCheckPeriod = 1.0;

bool finite(double x) { return std::isfinite(x); }

}  // namespace

PlannerNode::PlannerNode(const ros::NodeHandle& private_nh) : nh_(private_nh)
{
  // One call for the whole namespace: the master answers with the mapping of every parameter below it (none: invalid).
  XmlRpc::XmlRpcValue values;
  if (!nh_.getParam(nh_.getNamespace(), values)) values = XmlRpc::XmlRpcValue();
  NodeParameters parameters = checkParameters(values);
  design_ = std::move(parameters.design);
  rod_ = std::move(parameters.rod);
  params_ = parameters.params;
  frame_id_ = parameters.frame_id;
  const bool map_enabled = parameters.workspace_map;
  map_spec_ = parameters.map;
  map_spec_.threads = kMapThreads;
  map_spec_.cancel = &map_cancel_;
  mscr_reach_spec_default(&reach_spec_);
  reach_spec_.max_field = design_->max_field;
  if (map_enabled) {
    // The map's thread gets a rod of its own, so that it shares no core object with the services.
    map_rod_.reset(mscr_rod_clone(rod_.get()));
    if (!map_rod_) throw std::bad_alloc();
  }
  const size_t k = rod_->n_elements;
  workspace_.reset(mscr_scratch_alloc(k));
  for (StatePtr* s : {&predict_state_, &reach_state_, &last_reach_, &step1_state_, &contact_state_})
    s->reset(mscr_state_alloc(k));
  if (!workspace_ || !predict_state_ || !reach_state_ || !last_reach_ || !step1_state_ || !contact_state_)
    throw std::bad_alloc();
  scratch_xy_.resize(2 * (k + 1));
  markers_.markers.resize(kMarkerCount);
  for (size_t i = 0; i < markers_.markers.size(); ++i) {
    markers_.markers[i].header.frame_id = frame_id_;
    markers_.markers[i].ns = i == kTargetMarker ? "target" : "field";
    markers_.markers[i].action = visualization_msgs::Marker::DELETE;
  }

  centerline_pub_ = nh_.advertise<nav_msgs::Path>("centerline", 1, true);
  field_command_pub_ = nh_.advertise<FieldCommand>("field_command", 1, true);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  reach_server_ = nh_.advertiseService("reach", &PlannerNode::reach, this);
  contact_server_ = nh_.advertiseService("contact", &PlannerNode::contact, this);
  predict_server_ = nh_.advertiseService("predict", &PlannerNode::predict, this);
  workspace_markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("workspace_markers", 1, true);
  workspace_server_ = nh_.advertiseService("workspace", &PlannerNode::workspace, this);
  // The service asked about first is ~reach; roscpp's own services and /rosout are registered again with the rest.
  const std::string name = ros::this_node::getName();
  master_watch_.reset(new MasterWatch(
      nh_,
      {{centerline_pub_.getTopic(), ros::message_traits::datatype<nav_msgs::Path>()},
       {field_command_pub_.getTopic(), ros::message_traits::datatype<FieldCommand>()},
       {markers_pub_.getTopic(), ros::message_traits::datatype<visualization_msgs::MarkerArray>()},
       {workspace_markers_pub_.getTopic(), ros::message_traits::datatype<visualization_msgs::MarkerArray>()},
       {"/rosout", "rosgraph_msgs/Log"}},
      {reach_server_.getService(), contact_server_.getService(), predict_server_.getService(),
       workspace_server_.getService(), name + "/get_loggers", name + "/set_logger_level"},
      ros::WallDuration(kMasterCheckPeriod)));
  ROS_INFO("mscr_planner: %zu voxels, K = %zu, max_field %g T, force band [%g, %g] N, frame '%s'",
           design_->n_voxels, k, design_->max_field, design_->force_min, design_->force_max, frame_id_.c_str());
  // Last, so that nothing can throw once the thread runs (a joinable thread must not be destroyed).
  if (map_enabled) {
    map_state_ = MapState::kComputing;
    map_started_ = ros::WallTime::now();
    map_thread_ = std::thread(&PlannerNode::computeWorkspaceMap, this);
  }
}

PlannerNode::~PlannerNode()
{
  __atomic_store_n(&map_cancel_, 1, __ATOMIC_RELEASE);
  if (map_thread_.joinable()) map_thread_.join();
}

void PlannerNode::computeWorkspaceMap()
{
  Workspace::Response response;
  std::shared_ptr<const mscr_workspace_map> owned;
  visualization_msgs::MarkerArray markers;
  try {
    const ros::WallTime start = ros::WallTime::now();
    mscr_workspace_map* map = nullptr;
    char why[256] = "";
    const mscr_status st = mscr_workspace_map_compute(map_rod_.get(), &map_spec_, &params_, &map, why, sizeof why);
    if (st == MSCR_ECANCELED) return;  // the node is shutting down
    owned.reset(map, CoreDeleter());
    response.compute_time = (ros::WallTime::now() - start).toSec();
    response.max_field = map_spec_.max_field;
    response.force_min = map_spec_.force_min;
    if (st != MSCR_OK) {
      response.status = Workspace::Response::SOLVER_FAILED;
      response.message = std::string("the workspace map failed: ") + (why[0] ? why : mscr_strerror(st));
    } else {
      const std_msgs::Header h = header();
      response.status = Workspace::Response::OK;
      response.success = true;
      response.reachable_boundary.header = h;
      response.reachable_boundary.polygon = polygonMsg(map->boundary);
      for (size_t i = 0; i < map->n_force_capable; ++i)
        response.force_capable_boundaries.push_back(polygonMsg(map->force_capable[i]));
      response.reachable_area = map->reachable_area;
      response.force_capable_area = map->force_capable_area;
      response.field_step = map->field_step;
      response.angle_step = map->angle_step;
      response.outline_accuracy = map->cell;
      response.inert = map->inert != 0;
      if (map->inert) {
        response.message = "the design cannot bend: the tip stays at the unloaded tip, a set of no area";
      } else {
        response.message = format("reachable set %.6g mm^2 (boundary of %zu points), force >= %g N on %.6g mm^2 "
                                  "(%zu outlines), grid %g mT x %g deg up to %g T, computed in %.2f s",
                                  1e6 * map->reachable_area, response.reachable_boundary.polygon.points.size(),
                                  map->spec.force_min, 1e6 * map->force_capable_area, map->n_force_capable,
                                  1e3 * map->field_step, map->angle_step * 180.0 / M_PI, map->spec.max_field,
                                  response.compute_time);
        const double width = kOutlineWidthScale * map_rod_->length;
        if (map->boundary.n_points > 0)
          markers.markers.push_back(outlineMarker(h, map->boundary, "reachable", 0, width, 0.9f, 0.9f, 0.9f));
        for (size_t i = 0; i < map->n_force_capable; ++i)
          markers.markers.push_back(
              outlineMarker(h, map->force_capable[i], "force_capable", static_cast<int>(i), width, 1.0f, 0.6f, 0.0f));
      }
    }
  } catch (const std::exception& e) {  // no memory for the messages: the map is reported as failed, not lost silently
    response = Workspace::Response();
    response.status = Workspace::Response::SOLVER_FAILED;
    response.message = std::string("the workspace map failed: ") + e.what();
    owned.reset();
  }
  const bool ok = response.status == Workspace::Response::OK;
  {
    std::lock_guard<std::mutex> lock(map_mutex_);
    map_ = ok ? owned : nullptr;
    map_response_ = response;
    map_state_ = ok ? MapState::kReady : MapState::kFailed;
  }
  if (!ros::ok()) return;  // shutting down: nobody to tell
  if (ok) {
    workspace_markers_pub_.publish(markers);
    ROS_INFO("mscr_planner: workspace map: %s", response.message.c_str());
  } else {
    ROS_ERROR("mscr_planner: %s; ~reach keeps its built-in first guesses", response.message.c_str());
  }
}

std::shared_ptr<const mscr_workspace_map> PlannerNode::readyMap(MapState* state)
{
  std::lock_guard<std::mutex> lock(map_mutex_);
  *state = map_state_;
  return map_state_ == MapState::kReady ? map_ : nullptr;
}

bool PlannerNode::workspace(Workspace::Request&, Workspace::Response& response)
{
  std::lock_guard<std::mutex> lock(map_mutex_);
  switch (map_state_) {
    case MapState::kReady:
    case MapState::kFailed:
      response = map_response_;
      return true;
    case MapState::kComputing:
      response.message = format("the workspace map is being computed (for %.2f s so far): ask again shortly",
                                (ros::WallTime::now() - map_started_).toSec());
      break;
    case MapState::kOff:
      response.message = "the workspace map is off (~workspace_map is false)";
      break;
  }
  response.status = Workspace::Response::NOT_READY;
  response.success = false;
  response.max_field = map_spec_.max_field;
  response.force_min = map_spec_.force_min;
  return true;
}

std_msgs::Header PlannerNode::header() const
{
  std_msgs::Header h;
  h.stamp = ros::Time::now();
  h.frame_id = frame_id_;
  return h;
}

void PlannerNode::publishCenterline(const mscr_state& state, const std_msgs::Header& header, nav_msgs::Path& path)
{
  centerlineToPath(state, rod_->ds, header, scratch_xy_, path);
  centerline_pub_.publish(path);
}

void PlannerNode::publishFieldCommand(const std_msgs::Header& header, double strength, double angle)
{
  field_command_pub_.publish(fieldCommand(header, strength, angle));
  markers_.markers[kFieldMarker] =
      fieldMarker(header, strength, angle, kFieldArrowScale * rod_->length * strength / design_->max_field);
  markers_pub_.publish(markers_);
}

bool PlannerNode::predict(Predict::Request& request, Predict::Response& response)
{
  std::lock_guard<std::mutex> lock(core_mutex_);
  const double b = request.field_strength, psi = request.field_angle;
  response.success = false;
  if (!finite(b) || !finite(psi)) {
    response.status = Predict::Response::INVALID_REQUEST;
    response.message = format("field_strength and field_angle must be finite (got %g T, %g rad)", b, psi);
    return true;
  }
  if (b < 0.0) {
    response.status = Predict::Response::INVALID_REQUEST;
    response.message = format("field_strength must not be negative (got %g T): turn field_angle by pi instead", b);
    return true;
  }
  if (b > design_->max_field) {
    response.status = Predict::Response::FIELD_LIMIT;
    response.message = format("field_strength %g T is above max_field %g T", b, design_->max_field);
    return true;
  }
  const mscr_status st = mscr_shape_solve(rod_.get(), b, psi, &params_, workspace_.get(), predict_state_.get());
  if (st != MSCR_OK) {
    response.status = st == MSCR_EINVAL ? Predict::Response::INVALID_REQUEST
                                        : st == MSCR_EFIELD ? Predict::Response::FIELD_LIMIT
                                                            : Predict::Response::SOLVER_FAILED;
    response.message = format("no equilibrium at %g T, %g rad: %s", b, psi, mscr_strerror(st));
    return true;
  }
  const mscr_state& s = *predict_state_;
  response.field = fieldVector(b, psi);
  response.status = Predict::Response::OK;
  response.success = true;
  response.tip_angle = s.tip_angle;
  response.tip = tipPoint(s);
  response.stable = s.stable != 0;
  response.message = format("tip at (%.6g, %.6g) m, tip angle %.6g rad%s", s.tip_x, s.tip_y, s.tip_angle,
                            s.stable ? "" : " (unstable equilibrium)");
  publishCenterline(s, header(), response.centerline);
  return true;
}

bool PlannerNode::reach(Reach::Request& request, Reach::Response& response)
{
  std::lock_guard<std::mutex> lock(core_mutex_);
  const geometry_msgs::Point& target = request.target.point;
  response.success = false;
  if (!finite(target.x) || !finite(target.y) || !finite(target.z)) {
    response.status = Reach::Response::INVALID_REQUEST;
    response.message = format("target must be finite (got %g, %g, %g m)", target.x, target.y, target.z);
    return true;
  }
  const std::string& frame = request.target.header.frame_id;
  if (!frame.empty() && frame != frame_id_) {
    response.status = Reach::Response::FRAME_MISMATCH;
    response.message = "target is in frame '" + frame + "' but the planner works in '" + frame_id_ +
                       "': transform it first (or leave frame_id empty)";
    return true;
  }
  // With the map, the core seeds the reach with the map's nearest sample (and its retry rule); without it (still
  // computing, off, failed, or a rod that cannot bend) it uses its built-in first guesses.
  MapState map_state;
  const std::shared_ptr<const mscr_workspace_map> map = readyMap(&map_state);
  const bool have_map = map && !map->inert;
  mscr_reach_result r = {};
  const mscr_status st = mscr_reach_with_map(rod_.get(), have_map ? map.get() : nullptr, target.x, target.y,
                                             &reach_spec_, &params_, workspace_.get(), &r, reach_state_.get());
  const char* guess = "built-in first guesses";
  if (r.guess == MSCR_REACH_GUESS_MAP)
    guess = "first guess from the workspace map";
  else if (r.guess == MSCR_REACH_GUESS_MAP_RETRIED)
    guess = "built-in first guesses after the map's nearest sample missed";
  else if (map_state == MapState::kComputing)
    guess = "built-in first guesses, no workspace map yet";
  else if (map_state == MapState::kOff)
    guess = "built-in first guesses, the workspace map is off";
  else if (map_state == MapState::kFailed)
    guess = "built-in first guesses, the workspace map failed";
  if (st != MSCR_OK && st != MSCR_EUNREACHABLE) {
    response.status = st == MSCR_EINVAL ? Reach::Response::INVALID_REQUEST : Reach::Response::SOLVER_FAILED;
    response.message = format("reach of (%g, %g) m failed: %s", target.x, target.y, mscr_strerror(st));
    return true;
  }
  response.field_strength = r.field;
  response.field_angle = r.field_angle;
  response.field = fieldVector(r.field, r.field_angle);
  response.tip_angle = r.tip_angle;
  response.tip.x = r.tip_x;
  response.tip.y = r.tip_y;
  response.tip.z = 0.0;
  response.distance = std::hypot(r.distance, target.z);
  if (st == MSCR_EUNREACHABLE || std::fabs(target.z) > reach_spec_.tolerance) {
    response.status = Reach::Response::UNREACHABLE;
    const int inside = have_map ? mscr_workspace_map_contains(map.get(), target.x, target.y) : 0;
    const double outside_by = have_map ? mscr_workspace_map_boundary_distance(map.get(), target.x, target.y) : NAN;
    std::string map_says;
    if (have_map && !inside)
      map_says = format("; the workspace map puts (%g, %g) m %.3g m outside its boundary", target.x, target.y,
                        outside_by);
    else if (have_map)
      map_says = format("; the workspace map puts (%g, %g) m inside, %.3g m from its boundary (outlines accurate to "
                        "%.3g m)",
                        target.x, target.y, outside_by, map->cell);
    response.message = format("target (%g, %g, %g) m is outside the workspace up to max_field %g T%s: the nearest "
                              "reachable tip is (%.6g, %.6g) m, %.3g m away, at %.6g T, %.6g rad (%s)%s",
                              target.x, target.y, target.z, reach_spec_.max_field,
                              std::fabs(target.z) > reach_spec_.tolerance ? " (the rod bends in the plane z = 0)" : "",
                              r.tip_x, r.tip_y, response.distance, r.field, r.field_angle, guess, map_says.c_str());
    return true;
  }
  mscr_state_copy(last_reach_.get(), reach_state_.get());
  have_last_reach_ = true;
  response.status = Reach::Response::OK;
  response.success = true;
  response.message = format("tip on (%.6g, %.6g) m within %.2g m at %.6g T, %.6g rad (%s)", r.tip_x, r.tip_y,
                            r.distance, r.field, r.field_angle, guess);
  const std_msgs::Header h = header();
  publishCenterline(*last_reach_, h, response.centerline);
  markers_.markers[kTargetMarker] = targetMarker(h, target, kTargetMarkerScale * rod_->length);
  publishFieldCommand(h, r.field, r.field_angle);
  return true;
}

bool PlannerNode::contact(Contact::Request& request, Contact::Response& response)
{
  std::lock_guard<std::mutex> lock(core_mutex_);
  const double force = request.force;
  // The step-1 field is not used, and so not checked, when the contact starts from the last reach.
  const double b1 = request.from_last_reach ? 0.0 : request.field_strength;
  const double psi = request.from_last_reach ? 0.0 : request.field_angle;
  response.success = false;
  if (!finite(force) || !finite(b1) || !finite(psi)) {
    response.status = Contact::Response::INVALID_REQUEST;
    response.message = format("force, field_strength and field_angle must be finite (got %g N, %g T, %g rad)", force,
                              b1, psi);
    return true;
  }
  if (!(force >= design_->force_min && force <= design_->force_max)) {
    response.status = Contact::Response::FORCE_OUT_OF_BAND;
    response.message = format("force %g N is outside the safety band [%g, %g] N (perforation above, no lesion below)",
                              force, design_->force_min, design_->force_max);
    return true;
  }
  const mscr_state* start = nullptr;
  if (request.from_last_reach) {
    if (!have_last_reach_) {
      response.status = Contact::Response::NO_REACH_STATE;
      response.message = "no successful reach yet: call ~reach first or give the step-1 field (from_last_reach false)";
      return true;
    }
    start = last_reach_.get();
  } else {
    if (b1 < 0.0) {
      response.status = Contact::Response::INVALID_REQUEST;
      response.message = format("field_strength must not be negative (got %g T): turn field_angle by pi instead", b1);
      return true;
    }
    if (b1 > design_->max_field) {
      response.status = Contact::Response::FIELD_LIMIT;
      response.message = format("field_strength %g T is above max_field %g T", b1, design_->max_field);
      return true;
    }
    const mscr_status st = mscr_shape_solve(rod_.get(), b1, psi, &params_, workspace_.get(), step1_state_.get());
    if (st != MSCR_OK) {
      response.status = st == MSCR_EFIELD ? Contact::Response::FIELD_LIMIT : Contact::Response::SOLVER_FAILED;
      response.message = format("no step-1 equilibrium at %g T, %g rad: %s", b1, psi, mscr_strerror(st));
      return true;
    }
    start = step1_state_.get();
  }
  response.step1_field_strength = start->field;
  response.field_angle = start->field_angle;
  mscr_force_result r;
  const mscr_status st = mscr_force(rod_.get(), start, force, design_->max_field, &params_, workspace_.get(), &r,
                                    contact_state_.get());
  if (st != MSCR_OK && st != MSCR_EUNATTAINABLE) {
    // A straight step-1 rod (no field, or a field along the rod) cannot be pressed sideways: a request outside the
    // domain of ~contact, not a failure of the solver.
    response.status = st == MSCR_EINVAL || st == MSCR_ESINGULAR ? Contact::Response::INVALID_REQUEST
                                                                 : Contact::Response::SOLVER_FAILED;
    response.message = format("contact from %g T, %g rad failed: %s", start->field, start->field_angle,
                              mscr_strerror(st));
    return true;
  }
  response.field_strength = r.field2;
  response.field = fieldVector(r.field2, start->field_angle);
  response.contact_force.x = r.force_x;
  response.contact_force.y = r.force_y;
  response.contact_force.z = 0.0;
  response.force = r.force;
  response.tip.x = start->tip_x;
  response.tip.y = start->tip_y;
  response.tip.z = 0.0;
  if (st == MSCR_EUNATTAINABLE) {
    response.status = Contact::Response::FORCE_UNATTAINABLE;
    response.message = format("force %g N is not attainable from %g T up to max_field %g T: the largest available is "
                              "%.6g N at %.6g T",
                              force, start->field, design_->max_field, r.force, r.field2);
    return true;
  }
  response.status = Contact::Response::OK;
  response.success = true;
  response.message = format("%.6g N on the tip at %.6g T, %.6g rad (from %.6g T)", r.force, r.field2,
                            start->field_angle, start->field);
  const std_msgs::Header h = header();
  publishCenterline(*contact_state_, h, response.centerline);
  publishFieldCommand(h, r.field2, start->field_angle);
  return true;
}

}  // namespace mscr_planner
