#include "planner_node.h"

#include <algorithm>
#include <cmath>
#include <new>
#include <utility>

#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "converter.h"
#include "format.h"
#include "mscr/mscr_contact.h"
#include "mscr/mscr_design.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_status.h"
#include "mscr_planner/FieldCommand.h"
#include "mscr_planner/FieldTrajectory.h"

namespace mscr_planner
{

namespace
{

// rviz only: the target sphere is this fraction of the rod length across, and the field arrow is this fraction of
// the rod length long at max_field; its length grows with the square root of the strength, so that the direction of
// a weak field (a few mT, as most reaches need) still shows beside the clamp.
const double kTargetMarkerScale = 0.05;
const double kFieldArrowScale = 0.5;
// rviz only: the outlines of the workspace map are drawn this fraction of the rod length wide (0.09 mm for 30 mm),
// thin beside the crescent of about 1 mm that the default design reaches.
const double kOutlineWidthScale = 0.003;
// rviz only: the solids of revolution are drawn as their section at this many azimuths, 30 degrees apart.
const int kSolidOutlines = 12;
// rviz only: a planned path shows the field at this many of its waypoints at most, and its tip track is drawn this
// fraction of the rod length wide (0.3 mm for 30 mm).
const size_t kPathArrows = 16;
const double kTrackWidthScale = 0.01;

// The workspace map runs on one thread (one core), so that the services keep the other core of a two-core machine
// while it is computed.
const unsigned kMapThreads = 1;
// [s] How often the node asks the ROS master whether it still knows the node (one small XML-RPC call on loopback):
// after a restart of the master, services and latched topics are found again within this period.
const double kMasterCheckPeriod = 1.0;

bool finite(double x) { return std::isfinite(x); }

mscr_path_point pathPoint(double field, double field_angle, double azimuth, double advance)
{
  mscr_path_point p;
  p.field = field;
  p.field_angle = field_angle;
  p.azimuth = azimuth;
  p.advance = advance;
  return p;
}

// From `at` in the equilibrium of this tip angle (NAN: the ramp state).
mscr_path_start pathStart(const mscr_path_point& at, double tip_angle)
{
  mscr_path_start s;
  s.at = at;
  s.tip_angle = tip_angle;
  return s;
}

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
  shaft_ = parameters.shaft;
  advance_min_ = parameters.advance_min;
  advance_max_ = parameters.advance_max;
  transform_timeout_ = parameters.transform_timeout;
  click_press_force_ = parameters.click_press_force;
  command_on_click_ = parameters.command_on_click;
  path_spec_ = parameters.path;
  current_ = pathPoint(0.0, 0.0, 0.0, advance_min_);
  current_tip_angle_ = NAN;  // the straight rod of no field, its ramp state
  const bool map_enabled = parameters.workspace_map;
  map_spec_ = parameters.map;
  map_spec_.threads = kMapThreads;
  map_spec_.cancel = &map_cancel_;
  mscr_reach_spec_default(&reach_spec_);
  reach_spec_.max_field = design_->max_field;
  char why[256] = "";
  if (map_enabled) {
    // The map's thread gets rods of its own, so that it shares no core object with the services.
    mscr_rod* at_min = nullptr;
    if (mscr_rod_advance(rod_.get(), &shaft_, advance_min_, &at_min, why, sizeof why) != MSCR_OK)
      throw std::bad_alloc();  // the range was checked with the parameters: only memory can be missing
    map_rod_.reset(at_min);
    if (advance_max_ > advance_min_) {
      map_base_rod_.reset(mscr_rod_clone(rod_.get()));
      if (!map_base_rod_) throw std::bad_alloc();
    }
  }
  if (prepare(work_, advance_min_) != MSCR_OK) throw std::bad_alloc();
  last_reach_.reset(mscr_state_alloc(work_.rod->n_elements));
  if (!last_reach_) throw std::bad_alloc();
  markers_.markers.resize(kMarkerCount);
  for (size_t i = 0; i < markers_.markers.size(); ++i) {
    markers_.markers[i].header.frame_id = frame_id_;
    markers_.markers[i].ns = i == kTargetMarker ? "target" : "field";
    markers_.markers[i].action = visualization_msgs::Marker::DELETE;
  }
  // The listener fills the buffer from its own thread, so that a request may wait for a transform.
  tf_listener_.reset(new tf2_ros::TransformListener(tf_buffer_));

  centerline_pub_ = nh_.advertise<nav_msgs::Path>("centerline", 1, true);
  field_command_pub_ = nh_.advertise<FieldCommand>("field_command", 1, true);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  reach_server_ = nh_.advertiseService("reach", &PlannerNode::reach, this);
  contact_server_ = nh_.advertiseService("contact", &PlannerNode::contact, this);
  predict_server_ = nh_.advertiseService("predict", &PlannerNode::predict, this);
  workspace_markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("workspace_markers", 1, true);
  workspace_server_ = nh_.advertiseService("workspace", &PlannerNode::workspace, this);
  field_trajectory_pub_ = nh_.advertise<FieldTrajectory>("field_trajectory", 1, true);
  tip_track_pub_ = nh_.advertise<nav_msgs::Path>("tip_track", 1, true);
  current_state_pub_ = nh_.advertise<FieldCommand>("current_state", 1, true);
  path_markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("path_markers", 1, true);
  current_state_pub_.publish(currentState(header()));
  plan_server_ = nh_.advertiseService("plan", &PlannerNode::planPath, this);
  field_state_sub_ = nh_.subscribe("field_state", 10, &PlannerNode::fieldState, this);
  if (!parameters.clicked_point_topic.empty())
    clicked_sub_ = ros::NodeHandle().subscribe(parameters.clicked_point_topic, 10, &PlannerNode::clicked, this);
  // The service asked about first is ~reach; roscpp's own services and /rosout are registered again with the rest.
  const std::string name = ros::this_node::getName();
  std::vector<std::pair<std::string, std::string>> subscriptions = {
      {field_state_sub_.getTopic(), ros::message_traits::datatype<FieldCommand>()}};
  if (clicked_sub_)
    subscriptions.push_back({clicked_sub_.getTopic(), ros::message_traits::datatype<geometry_msgs::PointStamped>()});
  master_watch_.reset(new MasterWatch(
      nh_,
      {{centerline_pub_.getTopic(), ros::message_traits::datatype<nav_msgs::Path>()},
       {field_command_pub_.getTopic(), ros::message_traits::datatype<FieldCommand>()},
       {markers_pub_.getTopic(), ros::message_traits::datatype<visualization_msgs::MarkerArray>()},
       {workspace_markers_pub_.getTopic(), ros::message_traits::datatype<visualization_msgs::MarkerArray>()},
       {field_trajectory_pub_.getTopic(), ros::message_traits::datatype<FieldTrajectory>()},
       {tip_track_pub_.getTopic(), ros::message_traits::datatype<nav_msgs::Path>()},
       {current_state_pub_.getTopic(), ros::message_traits::datatype<FieldCommand>()},
       {path_markers_pub_.getTopic(), ros::message_traits::datatype<visualization_msgs::MarkerArray>()},
       {"/rosout", "rosgraph_msgs/Log"}},
      subscriptions,
      {reach_server_.getService(), contact_server_.getService(), predict_server_.getService(),
       workspace_server_.getService(), plan_server_.getService(), name + "/get_loggers", name + "/set_logger_level"},
      ros::WallDuration(kMasterCheckPeriod)));
  ROS_INFO("mscr_planner: %zu voxels, K = %zu, max_field %g T, force band [%g, %g] N, advances [%g, %g] m%s, "
           "frame '%s', clicked points %s",
           design_->n_voxels, rod_->n_elements, design_->max_field, design_->force_min, design_->force_max,
           advance_min_, advance_max_, shaft_.rigid ? " (rigid shaft)" : "", frame_id_.c_str(),
           parameters.clicked_point_topic.empty()
               ? "ignored"
               : ("on " + clicked_sub_.getTopic() + (command_on_click_ ? " (commanded)" : " (previewed)")).c_str());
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

mscr_status PlannerNode::prepare(AdvancedRod& a, double advance)
{
  if (a.rod && a.advance == advance) return MSCR_OK;
  a.advance = -1.0;
  mscr_rod* rod = nullptr;
  const mscr_status st = mscr_rod_advance(rod_.get(), &shaft_, advance, &rod, nullptr, 0);
  a.rod.reset(rod);
  if (st != MSCR_OK) return st;
  const size_t k = rod->n_elements;
  a.scratch.reset(mscr_scratch_alloc(k));
  a.step1.reset(mscr_state_alloc(k));
  a.step2.reset(mscr_state_alloc(k));
  if (!a.scratch || !a.step1 || !a.step2) {
    a.rod.reset();
    return MSCR_ENOMEM;
  }
  a.advance = advance;
  return MSCR_OK;
}

std::string PlannerNode::checkAdvance(const char* what, double advance) const
{
  if (!finite(advance)) return format("%s must be finite (got %g m)", what, advance);
  if (advance < advance_min_ || advance > advance_max_)
    return format("%s %g m is outside the node's range of advances [%g, %g] m (~advance_min, ~advance_max)", what,
                  advance, advance_min_, advance_max_);
  return "";
}

void PlannerNode::computeWorkspaceMap()
{
  Workspace::Response response;
  std::shared_ptr<const mscr_workspace_map> owned;
  visualization_msgs::MarkerArray markers;
  try {
    const ros::WallTime start = ros::WallTime::now();
    mscr_workspace_map* map = nullptr;
    char why[512] = "";
    const mscr_status st = mscr_workspace_map_compute(map_rod_.get(), &map_spec_, &params_, &map, why, sizeof why);
    if (st == MSCR_ECANCELED) return;  // the node is shutting down
    owned.reset(map, CoreDeleter());
    // The solid in space: the planar map's section for a single advance, a map over the range otherwise.
    std::unique_ptr<mscr_space_map, CoreDeleter> solid;
    mscr_status space_st = MSCR_OK;
    if (st == MSCR_OK) {
      mscr_space_map* sm = nullptr;
      if (map_base_rod_) {
        mscr_space_map_spec ss;
        mscr_space_map_spec_default(&ss, &design_->material);
        ss.map = map_spec_;
        ss.advance_min = advance_min_;
        ss.advance_max = advance_max_;
        ss.shaft = shaft_;
        space_st = mscr_space_map_compute(map_base_rod_.get(), &ss, &params_, &sm, why, sizeof why);
        if (space_st == MSCR_ECANCELED) return;
      } else {
        space_st = mscr_space_map_of_planar(map, &sm, why, sizeof why);
      }
      solid.reset(sm);
    }
    response.compute_time = (ros::WallTime::now() - start).toSec();
    response.max_field = map_spec_.max_field;
    response.force_min = map_spec_.force_min;
    response.advance_min = advance_min_;
    response.advance_max = advance_max_;
    if (st == MSCR_OK && space_st != MSCR_OK) {
      response.status = Workspace::Response::SOLVER_FAILED;
      response.message = std::string("the workspace map in space failed: ") + (why[0] ? why : mscr_strerror(space_st));
    } else if (st != MSCR_OK) {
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
      // An outline that lies below the axis is cut away whole: it leaves no section (and no marker).
      std::vector<const mscr_polygon*> reachable_sections, force_capable_sections;
      for (size_t i = 0; i < solid->n_reachable; ++i)
        if (solid->reachable[i].n_points >= 4) reachable_sections.push_back(&solid->reachable[i]);
      for (size_t i = 0; i < solid->n_force_capable; ++i)
        if (solid->force_capable[i].n_points >= 4) force_capable_sections.push_back(&solid->force_capable[i]);
      for (const mscr_polygon* section : reachable_sections)
        response.reachable_sections.push_back(polygonMsg(*section));
      for (const mscr_polygon* section : force_capable_sections)
        response.force_capable_sections.push_back(polygonMsg(*section));
      response.reachable_section_area = solid->reachable_area;
      response.force_capable_section_area = solid->force_capable_area;
      response.reachable_volume = solid->reachable_volume;
      response.force_capable_volume = solid->force_capable_volume;
      if (map->inert) {
        response.message = "the design cannot bend: the tip stays at the unloaded tip, a set of no area";
      } else {
        response.message = format("reachable set %.6g mm^2 (boundary of %zu points), force >= %g N on %.6g mm^2 "
                                  "(%zu outlines), grid %g mT x %g deg up to %g T, computed in %.2f s",
                                  1e6 * map->reachable_area, response.reachable_boundary.polygon.points.size(),
                                  map->spec.force_min, 1e6 * map->force_capable_area, map->n_force_capable,
                                  1e3 * map->field_step, map->angle_step * 180.0 / M_PI, map->spec.max_field,
                                  response.compute_time);
        response.message += format("; in space over the advances [%g, %g] m: %.6g mm^3 reachable, %.6g mm^3 "
                                   "force-capable (sections %.6g and %.6g mm^2)",
                                   advance_min_, advance_max_, 1e9 * solid->reachable_volume,
                                   1e9 * solid->force_capable_volume, 1e6 * solid->reachable_area,
                                   1e6 * solid->force_capable_area);
        const double width = kOutlineWidthScale * map_rod_->length;
        if (map->boundary.n_points > 0)
          markers.markers.push_back(outlineMarker(h, map->boundary, "reachable", 0, width, 0.9f, 0.9f, 0.9f));
        for (size_t i = 0; i < map->n_force_capable; ++i)
          markers.markers.push_back(
              outlineMarker(h, map->force_capable[i], "force_capable", static_cast<int>(i), width, 1.0f, 0.6f, 0.0f));
        // The solids of revolution as their section turned about +x to kSolidOutlines azimuths.
        for (int k = 0; k < kSolidOutlines; ++k) {
          const double azimuth = 2.0 * M_PI * k / kSolidOutlines;
          const size_t nr = reachable_sections.size(), nf = force_capable_sections.size();
          for (size_t i = 0; i < nr; ++i)
            markers.markers.push_back(outlineMarker(h, *reachable_sections[i], "reachable_solid",
                                                    static_cast<int>(k * nr + i), width, 0.7f, 0.7f, 0.75f, 0.5f,
                                                    azimuth));
          for (size_t i = 0; i < nf; ++i)
            markers.markers.push_back(outlineMarker(h, *force_capable_sections[i], "force_capable_solid",
                                                    static_cast<int>(k * nf + i), width, 1.0f, 0.6f, 0.0f, 0.5f,
                                                    azimuth));
        }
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

void PlannerNode::publishCenterline(const mscr_rod& rod, const mscr_state& state, double azimuth,
                                    const std_msgs::Header& header, nav_msgs::Path& path)
{
  centerlineToPath(rod, state, azimuth, header, scratch_xyz_, path);
  centerline_pub_.publish(path);
}

void PlannerNode::publishField(const std_msgs::Header& header, double strength, double angle, double azimuth,
                               double advance, bool command)
{
  if (command) field_command_pub_.publish(fieldCommand(header, strength, angle, azimuth, advance));
  markers_.markers[kFieldMarker] = fieldMarker(header, fieldVector(strength, angle, azimuth),
                                               kFieldArrowScale * rod_->length * std::sqrt(strength / design_->max_field));
  markers_pub_.publish(markers_);
}

bool PlannerNode::predict(Predict::Request& request, Predict::Response& response)
{
  const double b = request.field_strength, psi = request.field_angle, alpha = request.field_azimuth;
  response.success = false;
  response.field_azimuth = alpha;
  response.advance = request.advance;
  if (!finite(b) || !finite(psi) || !finite(alpha)) {
    response.status = Predict::Response::INVALID_REQUEST;
    response.message = format("field_strength, field_angle and field_azimuth must be finite (got %g T, %g rad, %g rad)",
                              b, psi, alpha);
    return true;
  }
  const std::string bad_advance = checkAdvance("advance", request.advance);
  if (!bad_advance.empty()) {
    response.status = Predict::Response::INVALID_REQUEST;
    response.message = bad_advance;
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
  std::lock_guard<std::mutex> lock(core_mutex_);
  mscr_status st = prepare(work_, request.advance);
  if (st == MSCR_OK) st = mscr_shape_solve(work_.rod.get(), b, psi, &params_, work_.scratch.get(), work_.step1.get());
  if (st != MSCR_OK) {
    response.status = st == MSCR_EINVAL ? Predict::Response::INVALID_REQUEST
                                        : st == MSCR_EFIELD ? Predict::Response::FIELD_LIMIT
                                                            : Predict::Response::SOLVER_FAILED;
    response.message = format("no equilibrium at %g T, %g rad: %s", b, psi, mscr_strerror(st));
    return true;
  }
  const mscr_state& s = *work_.step1;
  response.field = fieldVector(b, psi, alpha);
  response.status = Predict::Response::OK;
  response.success = true;
  response.tip_angle = s.tip_angle;
  response.stable = s.stable != 0;
  response.stable_in_plane = s.stable_in_plane != 0;
  response.stable_out_of_plane = s.stable_out_of_plane == 1;
  double tip[3];
  mscr_space_from_plane(s.tip_x, s.tip_y, alpha, tip);
  response.tip = pointMsg(tip);
  publishCenterline(*work_.rod, s, alpha, header(), response.centerline);
  const char* verdict = s.stable ? ""
                        : !s.stable_in_plane ? " (unstable equilibrium)"
                                             : " (unstable out of the plane: the rod would swing about the axis)";
  if (alpha == 0.0 && request.advance == 0.0)
    response.message = format("tip at (%.6g, %.6g) m, tip angle %.6g rad%s", response.tip.x, response.tip.y,
                              s.tip_angle, verdict);
  else
    response.message = format("tip at (%.6g, %.6g, %.6g) m, tip angle %.6g rad in the plane of azimuth %.6g rad, "
                              "advance %.6g m%s",
                              response.tip.x, response.tip.y, response.tip.z, s.tip_angle, alpha, request.advance,
                              verdict);
  return true;
}

bool PlannerNode::targetInFrame(const geometry_msgs::PointStamped& target, geometry_msgs::PointStamped* out,
                                std::string* why)
{
  const std::string& frame = target.header.frame_id;
  if (frame.empty() || frame == frame_id_) {
    *out = target;
    out->header.frame_id = frame_id_;
    return true;
  }
  // tf2 waits for data at the stamp up to the timeout: a stamp farther ahead than that can never be had (a static
  // transform would be had at any stamp, which would hide a client's clock error).
  const ros::Time now = ros::Time::now();
  if (!target.header.stamp.isZero() && target.header.stamp > now + ros::Duration(transform_timeout_)) {
    *why = format("target is stamped %.6g s ahead of the node's clock, beyond ~transform_timeout %g s: no transform "
                  "from '%s' to '%s' can be had for it (stamp 0 means the latest)",
                  (target.header.stamp - now).toSec(), transform_timeout_, frame.c_str(), frame_id_.c_str());
    return false;
  }
  try {
    tf_buffer_.transform(target, *out, frame_id_, ros::Duration(transform_timeout_));
  } catch (const tf2::TransformException& e) {
    std::string reason = e.what();
    for (char& c : reason)
      if (c == '\n') c = ' ';
    *why = format("no transform from '%s' to '%s' within ~transform_timeout %g s: %s", frame.c_str(),
                  frame_id_.c_str(), transform_timeout_, reason.c_str());
    return false;
  }
  const geometry_msgs::Point& p = out->point;
  if (!finite(p.x) || !finite(p.y) || !finite(p.z)) {
    *why = format("the transform into '%s' gave a target that is not finite (%g, %g, %g m)", frame_id_.c_str(), p.x,
                  p.y, p.z);
    return false;
  }
  return true;
}

std::string PlannerNode::checkGoal(const geometry_msgs::Point& given, double press, bool fix_advance, double advance,
                                   uint8_t* status) const
{
  *status = Reach::Response::INVALID_REQUEST;
  if (!finite(given.x) || !finite(given.y) || !finite(given.z))
    return format("target must be finite (got %g, %g, %g m)", given.x, given.y, given.z);
  if (!finite(press) || press < 0.0)
    return format("press_force must be finite and not negative (got %g N; 0 means no press)", press);
  if (press > 0.0 && !(press >= design_->force_min && press <= design_->force_max)) {
    *status = Reach::Response::FORCE_OUT_OF_BAND;
    return format("press_force %g N is outside the safety band [%g, %g] N (perforation above, no lesion below; 0 "
                  "means no press)",
                  press, design_->force_min, design_->force_max);
  }
  if (fix_advance) return checkAdvance("advance", advance);
  return std::string();
}

void PlannerNode::plan(const Reach::Request& request, Reach::Response& response, bool command)
{
  const double press = request.press_force;
  response.success = false;
  uint8_t bad_status;
  const std::string bad =
      checkGoal(request.target.point, press, request.fix_advance, request.advance, &bad_status);
  if (!bad.empty()) {
    response.status = bad_status;
    response.message = bad;
    return;
  }
  geometry_msgs::PointStamped in_frame;
  std::string why_not;
  if (!targetInFrame(request.target, &in_frame, &why_not)) {
    response.status = Reach::Response::TRANSFORM_FAILED;
    response.message = why_not;
    return;
  }
  response.target_in_frame = in_frame;
  const geometry_msgs::Point& target = in_frame.point;
  const double lo = request.fix_advance ? request.advance : advance_min_;
  const double hi = request.fix_advance ? request.advance : advance_max_;

  std::lock_guard<std::mutex> lock(core_mutex_);
  // A target in the x-y plane at the map's advance, without a press, is the planar reach seeded by the workspace map
  // (when it is finished); anything else is the reach in space, which takes no map.
  MapState map_state;
  const std::shared_ptr<const mscr_workspace_map> map = readyMap(&map_state);
  const bool planar = target.z == 0.0 && press == 0.0 && lo == hi && lo == advance_min_;
  const bool have_map = planar && map && !map->inert;
  mscr_space_reach_result r = {};
  mscr_reach_result planar_r = {};
  char why[512] = "";
  mscr_status st = MSCR_OK;
  if (planar) {
    st = prepare(work_, lo);
    if (st == MSCR_OK)
      st = mscr_reach_with_map(work_.rod.get(), have_map ? map.get() : nullptr, target.x, target.y, &reach_spec_,
                               &params_, work_.scratch.get(), &planar_r, work_.step1.get());
    r.reachable = st == MSCR_OK;
    r.field = planar_r.field;
    r.field_angle = planar_r.field_angle;
    r.azimuth = 0.0;
    r.advance = lo;
    r.tip[0] = planar_r.tip_x;
    r.tip[1] = planar_r.tip_y;
    r.tip[2] = 0.0;
    r.tip_angle = planar_r.tip_angle;
    r.distance = planar_r.distance;
  } else {
    mscr_space_reach_spec spec;
    mscr_space_reach_spec_default(&spec, &design_->material);
    spec.reach = reach_spec_;
    spec.advance_min = lo;
    spec.advance_max = hi;
    spec.shaft = shaft_;
    spec.press_force = press;
    const double xyz[3] = {target.x, target.y, target.z};
    st = mscr_space_reach(rod_.get(), xyz, &spec, &params_, &r, why, sizeof why);
  }
  const char* guess = "reach in space";
  if (planar) {
    guess = "built-in first guesses";
    if (planar_r.guess == MSCR_REACH_GUESS_MAP)
      guess = "first guess from the workspace map";
    else if (planar_r.guess == MSCR_REACH_GUESS_MAP_RETRIED)
      guess = "built-in first guesses after the map's nearest sample missed";
    else if (map_state == MapState::kComputing)
      guess = "built-in first guesses, no workspace map yet";
    else if (map_state == MapState::kOff)
      guess = "built-in first guesses, the workspace map is off";
    else if (map_state == MapState::kFailed)
      guess = "built-in first guesses, the workspace map failed";
  }
  if (st != MSCR_OK && st != MSCR_EUNREACHABLE && st != MSCR_EUNATTAINABLE) {
    response.status = st == MSCR_EINVAL ? Reach::Response::INVALID_REQUEST : Reach::Response::SOLVER_FAILED;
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
  response.distance = r.distance;
  response.press_field_strength = r.press_field;
  response.press_force = r.press_force;
  const std::string where = lo == hi ? format("at the advance %g m", lo) : format("over the advances [%g, %g] m", lo, hi);
  if (st == MSCR_EUNREACHABLE) {
    response.status = Reach::Response::UNREACHABLE;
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
                              target.x, target.y, target.z, reach_spec_.max_field, where.c_str(), r.tip[0], r.tip[1],
                              r.tip[2], r.distance, r.field, r.field_angle, r.azimuth, r.advance, guess,
                              map_says.c_str());
    return;
  }
  if (st == MSCR_EUNATTAINABLE) {
    response.status = Reach::Response::FORCE_UNATTAINABLE;
    response.message = format("target (%g, %g, %g) m is reached %s but no answer presses with %g N up to max_field %g "
                              "T: the largest force available is %.6g N at %.6g T (from %.6g T, %.6g rad, azimuth "
                              "%.6g rad, advance %.6g m)",
                              target.x, target.y, target.z, where.c_str(), press, reach_spec_.max_field,
                              r.press_force, r.press_field, r.field, r.field_angle, r.azimuth, r.advance);
    return;
  }
  // The state of the answer, for its centreline and for ~contact: the planar reach left it in work_.step1; the reach
  // in space reports the field and the advance, whose ramp from zero is that state.
  if (!planar) {
    st = prepare(work_, r.advance);
    if (st == MSCR_OK)
      st = mscr_shape_solve(work_.rod.get(), r.field, r.field_angle, &params_, work_.scratch.get(), work_.step1.get());
    if (st != MSCR_OK) {
      response.status = Reach::Response::SOLVER_FAILED;
      response.message = format("reach of (%g, %g, %g) m: the answer's shape at %g T, %g rad could not be solved: %s",
                                target.x, target.y, target.z, r.field, r.field_angle, mscr_strerror(st));
      return;
    }
  }
  if (command) {
    if (last_reach_->n_elements != work_.step1->n_elements) {
      StatePtr resized(mscr_state_alloc(work_.step1->n_elements));
      if (!resized) {
        response.status = Reach::Response::SOLVER_FAILED;
        response.message = "out of memory for the state of the reach";
        return;
      }
      last_reach_ = std::move(resized);
    }
    mscr_state_copy(last_reach_.get(), work_.step1.get());
    last_reach_advance_ = r.advance;
    last_reach_azimuth_ = r.azimuth;
    have_last_reach_ = true;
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
  const std_msgs::Header h = header();
  publishCenterline(*work_.rod, *work_.step1, r.azimuth, h, response.centerline);
  markers_.markers[kTargetMarker] = targetMarker(h, target, kTargetMarkerScale * rod_->length);
  publishField(h, r.field, r.field_angle, r.azimuth, r.advance, command);
  directMove(pathPoint(r.field, r.field_angle, r.azimuth, r.advance), response);
}

bool PlannerNode::reach(Reach::Request& request, Reach::Response& response)
{
  plan(request, response, true);
  return true;
}

void PlannerNode::clicked(const geometry_msgs::PointStamped::ConstPtr& point)
{
  Reach::Request request;
  request.target = *point;
  request.press_force = click_press_force_;
  Reach::Response response;
  plan(request, response, command_on_click_);
  if (response.success)
    ROS_INFO("mscr_planner: clicked point%s: %s", command_on_click_ ? " (commanded)" : " (preview, not commanded)",
             response.message.c_str());
  else
    ROS_WARN("mscr_planner: clicked point: %s", response.message.c_str());
}

bool PlannerNode::contact(Contact::Request& request, Contact::Response& response)
{
  const double force = request.force;
  // The step-1 field is not used, and so not checked, when the contact starts from the last reach.
  const bool own = !request.from_last_reach;
  const double b1 = own ? request.field_strength : 0.0;
  const double psi = own ? request.field_angle : 0.0;
  const double alpha = own ? request.field_azimuth : 0.0;
  const double advance = own ? request.advance : advance_min_;
  response.success = false;
  if (!finite(force) || !finite(b1) || !finite(psi) || !finite(alpha)) {
    response.status = Contact::Response::INVALID_REQUEST;
    response.message = format("force, field_strength, field_angle and field_azimuth must be finite (got %g N, %g T, "
                              "%g rad, %g rad)",
                              force, b1, psi, alpha);
    return true;
  }
  if (!(force >= design_->force_min && force <= design_->force_max)) {
    response.status = Contact::Response::FORCE_OUT_OF_BAND;
    response.message = format("force %g N is outside the safety band [%g, %g] N (perforation above, no lesion below)",
                              force, design_->force_min, design_->force_max);
    return true;
  }
  const std::string bad_advance = checkAdvance("advance", advance);
  if (own && !bad_advance.empty()) {
    response.status = Contact::Response::INVALID_REQUEST;
    response.message = bad_advance;
    return true;
  }
  std::lock_guard<std::mutex> lock(core_mutex_);
  const mscr_state* start = nullptr;
  double azimuth = alpha;
  if (request.from_last_reach) {
    if (!have_last_reach_) {
      response.status = Contact::Response::NO_REACH_STATE;
      response.message = "no successful reach yet: call ~reach first or give the step-1 field (from_last_reach false)";
      return true;
    }
    if (prepare(work_, last_reach_advance_) != MSCR_OK) {
      response.status = Contact::Response::SOLVER_FAILED;
      response.message = "out of memory for the rod of the last reach";
      return true;
    }
    start = last_reach_.get();
    azimuth = last_reach_azimuth_;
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
    mscr_status st = prepare(work_, advance);
    if (st == MSCR_OK) st = mscr_shape_solve(work_.rod.get(), b1, psi, &params_, work_.scratch.get(), work_.step1.get());
    if (st != MSCR_OK) {
      response.status = st == MSCR_EFIELD ? Contact::Response::FIELD_LIMIT : Contact::Response::SOLVER_FAILED;
      response.message = format("no step-1 equilibrium at %g T, %g rad: %s", b1, psi, mscr_strerror(st));
      return true;
    }
    start = work_.step1.get();
  }
  response.step1_field_strength = start->field;
  response.field_angle = start->field_angle;
  response.field_azimuth = azimuth;
  response.advance = work_.advance;
  mscr_force_result r;
  const mscr_status st = mscr_force(work_.rod.get(), start, force, design_->max_field, &params_, work_.scratch.get(),
                                    &r, work_.step2.get());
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
  response.field = fieldVector(r.field2, start->field_angle, azimuth);
  double f[3], tip[3];
  mscr_space_from_plane(r.force_x, r.force_y, azimuth, f);
  mscr_space_from_plane(start->tip_x, start->tip_y, azimuth, tip);
  response.contact_force = vector3Msg(f);
  response.force = r.force;
  response.tip = pointMsg(tip);
  if (st == MSCR_EUNATTAINABLE) {
    response.status = Contact::Response::FORCE_UNATTAINABLE;
    response.message = format("force %g N is not attainable from %g T up to max_field %g T: the largest available is "
                              "%.6g N at %.6g T",
                              force, start->field, design_->max_field, r.force, r.field2);
    return true;
  }
  response.status = Contact::Response::OK;
  response.success = true;
  if (azimuth == 0.0 && work_.advance == 0.0)
    response.message = format("%.6g N on the tip at %.6g T, %.6g rad (from %.6g T)", r.force, r.field2,
                              start->field_angle, start->field);
  else
    response.message = format("%.6g N on the tip at %.6g T, %.6g rad, azimuth %.6g rad, advance %.6g m (from %.6g T)",
                              r.force, r.field2, start->field_angle, azimuth, work_.advance, start->field);
  const std_msgs::Header h = header();
  publishCenterline(*work_.rod, *work_.step2, azimuth, h, response.centerline);
  publishField(h, r.field2, start->field_angle, azimuth, work_.advance, true);
  return true;
}

namespace
{

// The variant of a route in words ("" for the plain one), as `mscr path` writes it.
std::string variantText(mscr_route route, unsigned v)
{
  std::string out;
  if (v & 1) out = route == MSCR_ROUTE_AZIMUTH ? "goal as (-psi, alpha + pi)" : "to zero field";
  if (v & 6) out += std::string(out.empty() ? "" : ", ") + (v & 2 ? "advance first" : "advance last");
  return out;
}

// What happened to a route that is not safe, as a clause: where and how it snaps, or where it arrives instead.
std::string unsafeText(const mscr_path_plan& plan)
{
  const mscr_path_snap& s = plan.track->snap;
  if (s.kind != MSCR_SNAP_NONE)
    return format("it snaps (%s) at %.4g s, at the field (%.6g, %.6g, %.6g) T, from the tip (%.6g, %.6g, %.6g) m",
                  mscr_snap_kind_name(s.kind), s.time, s.field_vector[0], s.field_vector[1], s.field_vector[2],
                  s.before.tip[0], s.before.tip[1], s.before.tip[2]);
  const double* a = plan.arrival_tip;
  const double* g = plan.goal_tip;
  return format("it arrives on another equilibrium, the tip at (%.6g, %.6g, %.6g) m, %.3g m from the goal's",
                a[0], a[1], a[2], std::sqrt((a[0] - g[0]) * (a[0] - g[0]) + (a[1] - g[1]) * (a[1] - g[1]) +
                                            (a[2] - g[2]) * (a[2] - g[2])));
}

// The status of a path request that gave no plan.
uint8_t pathFailure(mscr_status st)
{
  switch (st) {
    case MSCR_EUNREACHABLE:
      return Plan::Response::UNREACHABLE;
    case MSCR_EUNATTAINABLE:
      return Plan::Response::FORCE_UNATTAINABLE;
    case MSCR_EINVAL:
      return Plan::Response::INVALID_REQUEST;
    case MSCR_EFIELD:
      return Plan::Response::FIELD_LIMIT;
    default:
      return Plan::Response::SOLVER_FAILED;
  }
}

}  // namespace

FieldCommand PlannerNode::currentState(const std_msgs::Header& header) const
{
  return fieldCommand(header, current_.field, current_.field_angle, current_.azimuth, current_.advance);
}

void PlannerNode::setCurrentState(const mscr_path_point& at, double tip_angle)
{
  current_ = at;
  current_tip_angle_ = tip_angle;
  current_state_pub_.publish(currentState(header()));
}

void PlannerNode::directMove(const mscr_path_point& to, Reach::Response& response)
{
  const mscr_path_start start = pathStart(current_, current_tip_angle_);
  mscr_path_goal goal = {};
  goal.by_target = 0;
  goal.at = to;
  mscr_path_plan* raw = nullptr;
  char why[512] = "";
  const mscr_status st = mscr_path_plan_compute(rod_.get(), &start, &goal, MSCR_ROUTE_DIRECT, &path_spec_, &params_,
                                                &raw, why, sizeof why);
  const PlanPtr plan(raw);
  response.direct_safe = st == MSCR_OK;
  const std::string from = format("from the current state (%.6g T, %.6g rad, azimuth %.6g rad, advance %.6g m)",
                                  current_.field, current_.field_angle, current_.azimuth, current_.advance);
  if (!plan)
    response.direct_message = format("the direct move %s could not be followed: %s", from.c_str(),
                                     why[0] ? why : mscr_strerror(st));
  else if (st == MSCR_OK)
    response.direct_message = format("the direct move %s is safe: %.4g s under the rate limits", from.c_str(),
                                     plan->track->duration);
  else
    response.direct_message = format("the direct move %s is not safe: %s (~plan finds a safe route)", from.c_str(),
                                     unsafeText(*plan).c_str());
}

void PlannerNode::fieldState(const FieldCommand::ConstPtr& applied)
{
  const geometry_msgs::Vector3& f = applied->field;
  const double b[3] = {f.x, f.y, f.z};
  const double strength = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  std::string bad;
  if (!finite(b[0]) || !finite(b[1]) || !finite(b[2]))
    bad = format("its field must be finite (got %g, %g, %g T)", b[0], b[1], b[2]);
  else if (strength > design_->max_field)
    bad = format("its field of %g T is above max_field %g T", strength, design_->max_field);
  else
    bad = checkAdvance("its advance", applied->advance);
  if (!bad.empty()) {
    ROS_WARN("mscr_planner: ~field_state ignored, the current state is kept: %s", bad.c_str());
    return;
  }
  mscr_path_point to = pathPoint(0.0, 0.0, 0.0, applied->advance);
  mscr_space_field_of_vector(b, &to.field, &to.field_angle, &to.azimuth);
  std::lock_guard<std::mutex> lock(core_mutex_);
  // Which equilibrium the rod is in: the one followed from the previous state along the straight line to the field
  // applied (what a controller that steps the field does), when it stays stable all the way; otherwise the rod
  // snapped, or the way there is unknown, and the ramp state of the field is the best guess.
  const mscr_path_start start = pathStart(current_, current_tip_angle_);
  mscr_path_leg leg;
  leg.kind = MSCR_LEG_LINE;
  leg.to = to;
  mscr_path_track* raw = nullptr;
  char why[512] = "";
  const mscr_status st = mscr_path_follow(rod_.get(), &start, &leg, 1, &path_spec_, &params_, &raw, why, sizeof why);
  const TrackPtr track(raw);
  unsafe_markers_.clear();
  if (st == MSCR_OK && track->snap.kind == MSCR_SNAP_NONE && track->n_waypoints > 0) {
    const mscr_path_waypoint& end = track->waypoints[track->n_waypoints - 1];
    setCurrentState(end.at, end.tip_angle);
    return;
  }
  setCurrentState(to, NAN);
  if (st != MSCR_OK)
    ROS_WARN("mscr_planner: ~field_state: the state could not be followed from the previous one (%s): taken as the "
             "ramp state of %g T, %g rad, azimuth %g rad",
             why[0] ? why : mscr_strerror(st), to.field, to.field_angle, to.azimuth);
  else
    ROS_WARN("mscr_planner: ~field_state: the rod snapped (%s) on the straight way from the previous state at %g T: "
             "taken as the ramp state of %g T, %g rad, azimuth %g rad",
             mscr_snap_kind_name(track->snap.kind), track->snap.at.field, to.field, to.field_angle, to.azimuth);
}

void PlannerNode::publishPathMarkers(const std_msgs::Header& h, const mscr_path_plan& plan,
                                     const nav_msgs::Path& tip_track)
{
  const double length = rod_->length;
  std::vector<visualization_msgs::Marker>& out = plan.safe ? safe_markers_ : unsafe_markers_;
  out.clear();
  if (plan.safe) {
    out.push_back(lineMarker(h, "tip_track", 0, tip_track, kTrackWidthScale * length, 1.0f, 0.8f, 0.1f, 1.0f));
    // The field along the way: an arrow at the tip of evenly spaced waypoints (the first and the last included),
    // its length as the field arrow's of ~markers at a third of the scale.
    const mscr_path_track& t = *plan.track;
    const size_t n = t.n_waypoints;
    const size_t arrows = std::min<size_t>(n, kPathArrows);
    for (size_t i = 0; i < arrows; ++i) {
      const size_t k = arrows > 1 ? i * (n - 1) / (arrows - 1) : 0;
      const mscr_path_waypoint& w = t.waypoints[k];
      const geometry_msgs::Vector3 field = fieldVector(w.at.field, w.at.field_angle, w.at.azimuth);
      out.push_back(arrowMarker(h, "field_waypoints", static_cast<int>(i), pointMsg(w.tip), field,
                                kFieldArrowScale / 3.0 * length * std::sqrt(w.at.field / design_->max_field), 0.2f,
                                0.5f, 1.0f, 0.8f));
    }
  } else {
    out.push_back(lineMarker(h, "unsafe_track", 0, tip_track, kTrackWidthScale * length, 0.9f, 0.1f, 0.1f, 1.0f));
    if (plan.track->snap.kind != MSCR_SNAP_NONE) {
      geometry_msgs::Point at = pointMsg(plan.track->snap.before.tip);
      visualization_msgs::Marker snap = targetMarker(h, at, kTargetMarkerScale * length);
      snap.ns = "snap";
      snap.color.r = 0.9f;
      snap.color.g = 0.0f;
      snap.color.b = 0.6f;
      out.push_back(snap);
    }
  }
  visualization_msgs::MarkerArray all;
  visualization_msgs::Marker clear;
  clear.header = h;
  clear.action = visualization_msgs::Marker::DELETEALL;
  all.markers.push_back(clear);
  all.markers.insert(all.markers.end(), safe_markers_.begin(), safe_markers_.end());
  all.markers.insert(all.markers.end(), unsafe_markers_.begin(), unsafe_markers_.end());
  path_markers_pub_.publish(all);
}

bool PlannerNode::planPath(Plan::Request& request, Plan::Response& response)
{
  response.success = false;
  response.safe = false;
  response.start_tip_angle = NAN;
  uint8_t bad_status;
  const std::string bad =
      checkGoal(request.target.point, request.press_force, request.fix_advance, request.advance, &bad_status);
  if (!bad.empty()) {
    response.status = bad_status;
    response.message = bad;
    return true;
  }
  mscr_route route = MSCR_ROUTE_AUTO;
  char why[512] = "";
  if (!request.route.empty() && mscr_route_parse(request.route.c_str(), &route, why, sizeof why) != MSCR_OK) {
    response.status = Plan::Response::INVALID_REQUEST;
    response.message = format("route: %s", why);
    return true;
  }
  geometry_msgs::PointStamped in_frame;
  std::string why_not;
  if (!targetInFrame(request.target, &in_frame, &why_not)) {
    response.status = Plan::Response::TRANSFORM_FAILED;
    response.message = why_not;
    return true;
  }
  response.target_in_frame = in_frame;
  const geometry_msgs::Point& target = in_frame.point;

  std::lock_guard<std::mutex> lock(core_mutex_);
  const std_msgs::Header h = header();
  response.start = currentState(h);
  response.start_tip_angle = current_tip_angle_;
  const mscr_path_start start = pathStart(current_, current_tip_angle_);
  mscr_path_goal goal = {};
  goal.by_target = 1;
  goal.target[0] = target.x;
  goal.target[1] = target.y;
  goal.target[2] = target.z;
  goal.press_force = request.press_force;
  goal.advance_min = request.fix_advance ? request.advance : advance_min_;
  goal.advance_max = request.fix_advance ? request.advance : advance_max_;
  mscr_path_plan* raw = nullptr;
  const mscr_status st =
      mscr_path_plan_compute(rod_.get(), &start, &goal, route, &path_spec_, &params_, &raw, why, sizeof why);
  const PlanPtr plan(raw);
  if (!plan || (st != MSCR_OK && st != MSCR_EUNSAFE)) {
    response.status = pathFailure(st);
    response.message = format("no path to (%g, %g, %g) m: %s", target.x, target.y, target.z,
                              why[0] ? why : mscr_strerror(st));
    return true;
  }
  const mscr_path_track& track = *plan->track;
  response.route = mscr_route_name(plan->route);
  response.variant = variantText(plan->route, plan->variant);
  response.safe = plan->safe != 0;
  response.duration = track.duration;
  response.trajectory = fieldTrajectory(h, track);
  response.tip_track = tipTrack(h, track);
  response.goal_field_strength = plan->goal.field;
  response.goal_field_angle = plan->goal.field_angle;
  response.goal_field_azimuth = plan->goal.azimuth;
  response.goal_advance = plan->goal.advance;
  response.goal_field = fieldVector(plan->goal.field, plan->goal.field_angle, plan->goal.azimuth);
  response.goal_tip = pointMsg(plan->goal_tip);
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
  const std::string goal_text =
      format("to %.6g T, %.6g rad, azimuth %.6g rad, advance %.6g m", plan->goal.field, plan->goal.field_angle,
             plan->goal.azimuth, plan->goal.advance);
  publishPathMarkers(h, *plan, response.tip_track);
  if (st != MSCR_OK) {
    response.status = Plan::Response::UNSAFE_PATH;
    response.message =
        route == MSCR_ROUTE_AUTO
            ? format("no route %s is safe; the best, %s%s: %s", goal_text.c_str(), response.route.c_str(),
                     variant.c_str(), unsafeText(*plan).c_str())
            : format("the route %s%s %s is not safe: %s", response.route.c_str(), variant.c_str(), goal_text.c_str(),
                     unsafeText(*plan).c_str());
    return true;
  }
  response.status = Plan::Response::OK;
  response.success = true;
  response.message = format("safe path by the %s route%s %s: %.4g s, %zu waypoints, the tip arriving at (%.6g, %.6g, "
                            "%.6g) m",
                            response.route.c_str(), variant.c_str(), goal_text.c_str(), track.duration,
                            track.n_waypoints, plan->arrival_tip[0], plan->arrival_tip[1], plan->arrival_tip[2]);
  field_trajectory_pub_.publish(response.trajectory);
  tip_track_pub_.publish(response.tip_track);
  if (track.n_waypoints > 0) {
    const mscr_path_waypoint& end = track.waypoints[track.n_waypoints - 1];
    setCurrentState(end.at, end.tip_angle);
  }
  return true;
}

}  // namespace mscr_planner
