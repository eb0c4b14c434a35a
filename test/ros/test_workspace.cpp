// The workspace map through ROS: ~workspace answers NOT_READY while the map is computed in the background and ~reach
// answers meanwhile; once finished, the boundary and areas are the core's map of the same grid, computed here, every
// tip that ~predict gives lies inside the boundary, the outlines arrive on the latched ~workspace_markers, ~reach
// starts from the map and says when a target lies outside it. argv[1] is the design file the launch file loaded.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <random>
#include <string>

#include <geometry_msgs/Polygon.h>
#include <gtest/gtest.h>
#include <gsl/gsl_errno.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include "mscr/mscr_design.h"
#include "mscr/mscr_reach.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_workspace_map.h"
#include "mscr_planner/Predict.h"
#include "mscr_planner/Reach.h"
#include "mscr_planner/Workspace.h"

namespace
{

using mscr_planner::Predict;
using mscr_planner::Reach;
using mscr_planner::Workspace;

extern "C" char** environ;

std::string g_design_file;
std::string g_node_executable;  // mscr_planner_node, beside this test's executable

const char* const kNode = "/mscr_planner";
const char* const kNodeWithoutMap = "/mscr_planner_nomap";
const char* const kInertNode = "/mscr_planner_inert";
// The reach tolerance of the core (mscr_reach_spec_default).
const double kTipTolerance = 1e-6;  // [m]
// geometry_msgs/Polygon holds float32: a vertex of at most a few cm is rounded by less than this.
const double kFloat32Rounding = 1e-8;  // [m]
// The core locates the smallest field of a valley of near-equal tips after dropping the field by up to this much
// (VALLEY_FIELD in src/core/planning/reach.c); two searches started from different guesses may stop anywhere within it.
const double kValleyField = 1e-4;  // [T]
// How long the node may take to finish the map on a busy machine.
const double kMapTimeout = 240.0;  // [s]

// Signed area of a polygon whose last point connects to the first (the shoelace formula).
double shoelace(const geometry_msgs::Polygon& p)
{
  double twice = 0.0;
  for (size_t i = 0, n = p.points.size(); i < n; ++i) {
    const geometry_msgs::Point32& a = p.points[i];
    const geometry_msgs::Point32& b = p.points[(i + 1) % n];
    twice += static_cast<double>(a.x) * b.y - static_cast<double>(b.x) * a.y;
  }
  return 0.5 * twice;
}

// Even-odd rule, the last point connecting to the first.
bool insidePolygon(const geometry_msgs::Polygon& p, double x, double y)
{
  bool inside = false;
  for (size_t i = 0, n = p.points.size(); i < n; ++i) {
    const double x0 = p.points[i].x, y0 = p.points[i].y;
    const double x1 = p.points[(i + 1) % n].x, y1 = p.points[(i + 1) % n].y;
    if ((y0 > y) != (y1 > y) && x < x0 + (y - y0) * (x1 - x0) / (y1 - y0)) inside = !inside;
  }
  return inside;
}

double segmentDistance(double x, double y, double x0, double y0, double x1, double y1)
{
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  const double t = len2 > 0.0 ? std::fmax(0.0, std::fmin(1.0, ((x - x0) * dx + (y - y0) * dy) / len2)) : 0.0;
  return std::hypot(x - (x0 + t * dx), y - (y0 + t * dy));
}

double distanceToPolygon(const geometry_msgs::Polygon& p, double x, double y)
{
  double best = INFINITY;
  for (size_t i = 0, n = p.points.size(); i < n; ++i) {
    const geometry_msgs::Point32& a = p.points[i];
    const geometry_msgs::Point32& b = p.points[(i + 1) % n];
    best = std::fmin(best, segmentDistance(x, y, a.x, a.y, b.x, b.y));
  }
  return best;
}

// The longest edge of a core polygon (first vertex repeated as the last).
double longestEdge(const mscr_polygon& p)
{
  double longest = 0.0;
  for (size_t i = 0; i + 1 < p.n_points; ++i)
    longest = std::fmax(longest, std::hypot(p.xy[2 * i + 2] - p.xy[2 * i], p.xy[2 * i + 3] - p.xy[2 * i + 1]));
  return longest;
}

class PlannerWorkspace : public ::testing::Test
{
protected:
  static void SetUpTestCase()
  {
    for (const std::string node : {kNode, kNodeWithoutMap, kInertNode})
      for (const char* service : {"/reach", "/predict", "/workspace"})
        ASSERT_TRUE(ros::service::waitForService(node + service, ros::Duration(60.0))) << node << service;
  }

  static void TearDownTestCase()
  {
    mscr_workspace_map_free(core_map_);
    core_map_ = nullptr;
  }

  void SetUp() override
  {
    reach_ = nh_.serviceClient<Reach>(std::string(kNode) + "/reach", true);
    predict_ = nh_.serviceClient<Predict>(std::string(kNode) + "/predict", true);
    workspace_ = nh_.serviceClient<Workspace>(std::string(kNode) + "/workspace", true);
    char why[256] = "";
    ASSERT_EQ(mscr_design_load(g_design_file.c_str(), &design_, why, sizeof why), MSCR_OK) << why;
    mscr_params_default(&params_);
    params_.elements = design_->elements;
    // The node's scheme, by the same rule (the design's key, else the navigation answers' default).
    params_.scheme = mscr_design_scheme(design_, MSCR_SCHEME_NAVIGATION);
    params_.max_field = design_->max_field;
    ASSERT_EQ(mscr_rod_from_design(&design_->material, design_->phi, design_->n_voxels, &params_, &rod_, why, sizeof why),
              MSCR_OK)
        << why;
    solver_ = mscr_scratch_alloc(rod_->n_elements);
    ASSERT_TRUE(solver_ != nullptr);
  }

  void TearDown() override
  {
    mscr_scratch_free(solver_);
    mscr_rod_free(rod_);
    mscr_design_free(design_);
  }

  Reach::Response reach(ros::ServiceClient& client, double x, double y)
  {
    Reach srv;
    srv.request.target.point.x = x;
    srv.request.target.point.y = y;
    EXPECT_TRUE(client.call(srv)) << "~reach did not answer";
    return srv.response;
  }
  Reach::Response reach(double x, double y) { return reach(reach_, x, y); }

  Predict::Response predict(double strength, double angle)
  {
    Predict srv;
    srv.request.field_strength = strength;
    srv.request.field_angle = angle;
    EXPECT_TRUE(predict_.call(srv)) << "~predict did not answer";
    return srv.response;
  }

  Workspace::Response workspace()
  {
    Workspace srv;
    EXPECT_TRUE(workspace_.call(srv)) << "~workspace did not answer";
    return srv.response;
  }

  // The node's finished map (polling ~workspace while it answers NOT_READY).
  Workspace::Response finishedMap()
  {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(kMapTimeout);
    Workspace::Response w = workspace();
    while (w.status == Workspace::Response::NOT_READY && ros::WallTime::now() < deadline) {
      ros::WallDuration(0.1).sleep();
      w = workspace();
    }
    return w;
  }

  // The core's map of the grid the node was given (its private parameters on the master), computed here once.
  const mscr_workspace_map* coreMap()
  {
    if (core_map_) return core_map_;
    mscr_workspace_map_spec spec;
    mscr_workspace_map_spec_default(&spec);
    spec.max_field = design_->max_field;
    spec.force_min = design_->force_min;
    EXPECT_TRUE(ros::param::get(std::string(kNode) + "/workspace_field_step", spec.field_step));
    EXPECT_TRUE(ros::param::get(std::string(kNode) + "/workspace_angle_step", spec.angle_step));
    char why[256] = "";
    EXPECT_EQ(mscr_workspace_map_compute(rod_, &spec, &params_, &core_map_, why, sizeof why), MSCR_OK) << why;
    return core_map_;
  }

  // After a refusal the node must still serve: a reach to a tip the forward solve puts there succeeds.
  void expectStillServing()
  {
    const Predict::Response p = predict(0.03, 2.0);
    ASSERT_TRUE(p.success) << p.message;
    const Reach::Response r = reach(p.tip.x, p.tip.y);
    EXPECT_TRUE(r.success) << r.message;
  }

  static mscr_workspace_map* core_map_;
  ros::NodeHandle nh_;
  ros::ServiceClient reach_, predict_, workspace_;
  mscr_design* design_ = nullptr;
  mscr_params params_;
  mscr_rod* rod_ = nullptr;
  mscr_scratch* solver_ = nullptr;
};

mscr_workspace_map* PlannerWorkspace::core_map_ = nullptr;

// A planner node started by the test itself (the design's parameters set on the master first), so that its map is
// certainly still being computed when the first requests go out, whenever the case runs. Stopped by SIGINT, as
// roslaunch stops a node.
class OwnNode
{
public:
  OwnNode(const std::string& name, const mscr_design& design, double field_step, double angle_step) : ns_("/" + name)
  {
    XmlRpc::XmlRpcValue phi;
    phi.setSize(static_cast<int>(design.n_voxels));
    for (size_t i = 0; i < design.n_voxels; ++i) phi[static_cast<int>(i)] = design.phi[i];
    ros::param::set(ns_ + "/design", phi);
    ros::param::set(ns_ + "/length", design.material.length);
    ros::param::set(ns_ + "/diameter", design.material.diameter);
    ros::param::set(ns_ + "/matrix_shear_modulus", design.material.matrix_shear_modulus);
    ros::param::set(ns_ + "/particle_magnetization", design.material.particle_magnetization);
    ros::param::set(ns_ + "/elements", static_cast<int>(design.elements));
    ros::param::set(ns_ + "/max_field", design.max_field);
    ros::param::set(ns_ + "/force_min", design.force_min);
    ros::param::set(ns_ + "/force_max", design.force_max);
    ros::param::set(ns_ + "/workspace_field_step", field_step);
    ros::param::set(ns_ + "/workspace_angle_step", angle_step);
    std::string name_arg = "__name:=" + name;
    char* argv[] = {const_cast<char*>(g_node_executable.c_str()), const_cast<char*>(name_arg.c_str()), nullptr};
    spawned_ = posix_spawn(&pid_, g_node_executable.c_str(), nullptr, nullptr, argv, environ) == 0;
  }
  ~OwnNode()
  {
    if (spawned_) {
      kill(pid_, SIGINT);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
    ros::param::del(ns_);
  }
  OwnNode(const OwnNode&) = delete;
  OwnNode& operator=(const OwnNode&) = delete;

  bool spawned() const { return spawned_; }
  const std::string& ns() const { return ns_; }

private:
  std::string ns_;
  pid_t pid_ = 0;
  bool spawned_ = false;
};

TEST_F(PlannerWorkspace, FirstReachDoesNotWaitForTheMap)
{
  // The launch file's finer grid (a few seconds of map); a name of its own at each run of the case.
  static int runs = 0;
  double field_step = 0.0, angle_step = 0.0;
  ASSERT_TRUE(ros::param::get(std::string(kNode) + "/workspace_field_step", field_step));
  ASSERT_TRUE(ros::param::get(std::string(kNode) + "/workspace_angle_step", angle_step));
  OwnNode own("mscr_planner_first_reach_" + std::to_string(++runs), *design_, field_step, angle_step);
  ASSERT_TRUE(own.spawned()) << g_node_executable;
  ASSERT_TRUE(ros::service::waitForService(own.ns() + "/workspace", ros::Duration(60.0)));
  ASSERT_TRUE(ros::service::waitForService(own.ns() + "/predict", ros::Duration(60.0)));
  reach_ = nh_.serviceClient<Reach>(own.ns() + "/reach", true);
  predict_ = nh_.serviceClient<Predict>(own.ns() + "/predict", true);
  workspace_ = nh_.serviceClient<Workspace>(own.ns() + "/workspace", true);

  const Workspace::Response before = workspace();
  ASSERT_EQ(before.status, Workspace::Response::NOT_READY)
      << "the map was finished before the first request, so this test cannot show that ~reach does not wait for "
         "it: " << before.message;
  EXPECT_FALSE(before.success);
  EXPECT_NE(before.message.find("being computed"), std::string::npos) << before.message;

  // The paper's step-1 target. How long the reach takes beside the map is measured in bench/ros_bench.py.
  Reach::Response r = reach(0.0192, 0.0212);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_LE(r.distance, kTipTolerance);
  EXPECT_NE(r.message.find("no workspace map yet"), std::string::npos) << r.message;
  // Still computing after the reach answered: the reach did not wait for the map.
  const Workspace::Response during = workspace();
  EXPECT_EQ(during.status, Workspace::Response::NOT_READY) << during.message;

  // A bad request while the map is computed is refused, and the node keeps serving.
  r = reach(std::nan(""), 0.01);
  EXPECT_EQ(r.status, Reach::Response::INVALID_REQUEST) << r.message;
  expectStillServing();

  const Workspace::Response done = finishedMap();
  ASSERT_EQ(done.status, Workspace::Response::OK) << done.message;
}

TEST_F(PlannerWorkspace, BoundaryAndAreasAreTheCoreMap)
{
  const Workspace::Response w = finishedMap();
  ASSERT_EQ(w.status, Workspace::Response::OK) << w.message;
  EXPECT_TRUE(w.success);
  const mscr_workspace_map* map = coreMap();
  ASSERT_TRUE(map != nullptr);
  ASSERT_FALSE(map->inert);

  EXPECT_EQ(w.reachable_boundary.header.frame_id, "mscr_base");
  EXPECT_GT(w.reachable_boundary.header.stamp.toSec(), 0.0);
  EXPECT_DOUBLE_EQ(w.max_field, design_->max_field);
  EXPECT_DOUBLE_EQ(w.force_min, design_->force_min);
  EXPECT_DOUBLE_EQ(w.field_step, map->field_step);
  EXPECT_DOUBLE_EQ(w.angle_step, map->angle_step);
  EXPECT_DOUBLE_EQ(w.outline_accuracy, map->cell);
  EXPECT_FALSE(w.inert);
  EXPECT_GT(w.compute_time, 0.0);

  // The core's map does not depend on the number of threads: the node's (one thread) and this one are the same.
  EXPECT_DOUBLE_EQ(w.reachable_area, map->reachable_area);
  EXPECT_DOUBLE_EQ(w.force_capable_area, map->force_capable_area);
  // The reachable set has area; the force-capable set is a non-empty part of it (the paper's optimum).
  EXPECT_GT(w.reachable_area, 0.0);
  EXPECT_GT(w.force_capable_area, 0.0);
  EXPECT_LT(w.force_capable_area, w.reachable_area);

  // The boundary: the core's closed polygon without its repeated last vertex, the gap from the last point back to
  // the first no longer than its other edges, and the area it encloses the map's.
  const geometry_msgs::Polygon& boundary = w.reachable_boundary.polygon;
  ASSERT_GE(map->boundary.n_points, 4u);
  ASSERT_EQ(boundary.points.size(), map->boundary.n_points - 1);
  for (size_t i = 0; i < boundary.points.size(); ++i) {
    EXPECT_NEAR(boundary.points[i].x, map->boundary.xy[2 * i], kFloat32Rounding) << "vertex " << i;
    EXPECT_NEAR(boundary.points[i].y, map->boundary.xy[2 * i + 1], kFloat32Rounding) << "vertex " << i;
    EXPECT_EQ(boundary.points[i].z, 0.0f);
  }
  const geometry_msgs::Point32& first = boundary.points.front();
  const geometry_msgs::Point32& last = boundary.points.back();
  EXPECT_LE(std::hypot(first.x - last.x, first.y - last.y), longestEdge(map->boundary) + kFloat32Rounding);
  EXPECT_NEAR(shoelace(boundary), w.reachable_area, 1e-6 * w.reachable_area);

  // The force-capable outlines: counter-clockwise outlines and clockwise holes whose signed areas add up.
  ASSERT_EQ(w.force_capable_boundaries.size(), map->n_force_capable);
  double signed_area = 0.0;
  for (size_t k = 0; k < map->n_force_capable; ++k) {
    ASSERT_EQ(w.force_capable_boundaries[k].points.size(), map->force_capable[k].n_points - 1) << "outline " << k;
    EXPECT_NEAR(shoelace(w.force_capable_boundaries[k]), map->force_capable[k].area,
                1e-6 * std::fabs(map->force_capable[k].area))
        << "outline " << k;
    signed_area += shoelace(w.force_capable_boundaries[k]);
  }
  EXPECT_NEAR(signed_area, w.force_capable_area, 1e-6 * w.force_capable_area);
}

TEST_F(PlannerWorkspace, EveryPredictedTipLiesInsideTheBoundary)
{
  const Workspace::Response w = finishedMap();
  ASSERT_EQ(w.status, Workspace::Response::OK) << w.message;
  // Tips of the quasi-static branch at fields the grid does not contain. A sliver of the set between raster nodes
  // holds no inside node, so a tip may lie up to a node diagonal beyond the traced outline (the core's own test
  // allows the same sqrt(2) node spacings).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> strength(0.0, design_->max_field), angle(-M_PI, M_PI);
  int tips = 0;
  for (int i = 0; i < 60; ++i) {
    const double b = strength(rng), psi = angle(rng);
    const Predict::Response p = predict(b, psi);
    if (!p.success) continue;
    ++tips;
    const bool inside = insidePolygon(w.reachable_boundary.polygon, p.tip.x, p.tip.y);
    const double d = distanceToPolygon(w.reachable_boundary.polygon, p.tip.x, p.tip.y);
    EXPECT_TRUE(inside || d <= std::sqrt(2.0) * w.outline_accuracy)
        << "tip (" << p.tip.x << ", " << p.tip.y << ") m of " << b << " T, " << psi << " rad is " << d
        << " m outside the boundary";
  }
  EXPECT_GE(tips, 50);
}

TEST_F(PlannerWorkspace, MarkersAreLatched)
{
  const Workspace::Response w = finishedMap();
  ASSERT_EQ(w.status, Workspace::Response::OK) << w.message;
  const mscr_workspace_map* map = coreMap();
  ASSERT_TRUE(map != nullptr);
  // Subscribed only now, after the map was published: the topic is latched.
  visualization_msgs::MarkerArrayConstPtr markers = ros::topic::waitForMessage<visualization_msgs::MarkerArray>(
      std::string(kNode) + "/workspace_markers", nh_, ros::Duration(10.0));
  ASSERT_TRUE(markers != nullptr);
  // The planar outlines first, then the solids of revolution: their sections turned about +x to 12 azimuths, 30
  // degrees apart, each point at its section vertex's distance from the axis.
  ASSERT_GE(markers->markers.size(), 1 + map->n_force_capable);
  size_t solid = 0;
  for (size_t i = 1 + map->n_force_capable; i < markers->markers.size(); ++i) {
    const visualization_msgs::Marker& m = markers->markers[i];
    EXPECT_TRUE(m.ns == "reachable_solid" || m.ns == "force_capable_solid") << m.ns;
    solid += m.ns == "reachable_solid";
    for (const geometry_msgs::Point& q : m.points)
      EXPECT_GE(std::hypot(q.y, q.z), 0.0);
  }
  EXPECT_EQ(solid % 12, 0u);
  EXPECT_GT(solid, 0u);
  for (const visualization_msgs::Marker& m : markers->markers) {
    EXPECT_EQ(m.header.frame_id, "mscr_base");
    EXPECT_EQ(m.type, visualization_msgs::Marker::LINE_STRIP);
    EXPECT_EQ(m.action, visualization_msgs::Marker::ADD);
    EXPECT_GT(m.scale.x, 0.0);
    EXPECT_GT(m.color.a, 0.0f);
    ASSERT_GE(m.points.size(), 4u);
    // A closed strip: it ends where it starts.
    EXPECT_EQ(m.points.front().x, m.points.back().x);
    EXPECT_EQ(m.points.front().y, m.points.back().y);
  }
  const visualization_msgs::Marker& outline = markers->markers.front();
  EXPECT_EQ(outline.ns, "reachable");
  ASSERT_EQ(outline.points.size(), map->boundary.n_points);
  for (size_t i = 0; i < outline.points.size(); ++i) {
    EXPECT_EQ(outline.points[i].x, map->boundary.xy[2 * i]) << "point " << i;
    EXPECT_EQ(outline.points[i].y, map->boundary.xy[2 * i + 1]) << "point " << i;
  }
  for (size_t k = 0; k < map->n_force_capable; ++k) {
    EXPECT_EQ(markers->markers[1 + k].ns, "force_capable");
    EXPECT_EQ(markers->markers[1 + k].points.size(), map->force_capable[k].n_points);
  }
}

TEST_F(PlannerWorkspace, ReachStartsFromTheMap)
{
  ASSERT_EQ(finishedMap().status, Workspace::Response::OK);
  const double fields[][2] = {{0.02, 1.0}, {0.045, M_PI - 0.3}, {0.06, -2.0}, {0.01, 0.5}, {0.07, 2.5}, {0.03, -1.0}};
  for (const auto& f : fields) {
    const Predict::Response p = predict(f[0], f[1]);
    ASSERT_TRUE(p.success) << p.message;
    const Reach::Response r = reach(p.tip.x, p.tip.y);
    ASSERT_TRUE(r.success) << r.message;
    EXPECT_LE(r.distance, kTipTolerance);
    EXPECT_NE(r.message.find("workspace map"), std::string::npos) << r.message;
    EXPECT_EQ(r.message.find("no workspace map yet"), std::string::npos) << r.message;
    // The field it answers, applied from zero, puts the tip on the target.
    const Predict::Response back = predict(r.field_strength, r.field_angle);
    ASSERT_TRUE(back.success) << back.message;
    EXPECT_NEAR(back.tip.x, p.tip.x, kTipTolerance);
    EXPECT_NEAR(back.tip.y, p.tip.y, kTipTolerance);
    // The smallest field is not lost by starting from the map: the core's own first guesses find no smaller one.
    mscr_reach_spec spec;
    mscr_reach_spec_default(&spec);
    spec.max_field = design_->max_field;
    mscr_reach_result own;
    ASSERT_EQ(mscr_reach(rod_, p.tip.x, p.tip.y, &spec, &params_, solver_, &own, nullptr), MSCR_OK);
    EXPECT_LE(r.field_strength, own.field + kValleyField) << f[0] << " T, " << f[1] << " rad";
  }
}

TEST_F(PlannerWorkspace, ReachOutsideTheMapSaysSo)
{
  const Workspace::Response w = finishedMap();
  ASSERT_EQ(w.status, Workspace::Response::OK) << w.message;
  const mscr_workspace_map* map = coreMap();
  ASSERT_TRUE(map != nullptr);
  // Inside the circle of the rod but far from the crescent it sweeps, and just beyond its outer edge.
  const double targets[][2] = {{0.5 * design_->material.length, 0.0}, {0.0, 0.025}};
  for (const auto& t : targets) {
    ASSERT_FALSE(mscr_workspace_map_contains(map, t[0], t[1])) << t[0] << ", " << t[1];
    const double outside_by = mscr_workspace_map_boundary_distance(map, t[0], t[1]);
    const Reach::Response r = reach(t[0], t[1]);
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.status, Reach::Response::UNREACHABLE) << r.message;
    EXPECT_NE(r.message.find("outside its boundary"), std::string::npos) << r.message;
    // No reachable tip is nearer the target than the boundary of the set (to the outline's accuracy), and the tip
    // answered is one of the set.
    EXPECT_GE(r.distance, outside_by - 2.0 * map->cell) << r.message;
    EXPECT_TRUE(mscr_workspace_map_contains(map, r.tip.x, r.tip.y) ||
                mscr_workspace_map_boundary_distance(map, r.tip.x, r.tip.y) <= 2.0 * map->cell)
        << "tip (" << r.tip.x << ", " << r.tip.y << ") m";
    expectStillServing();
  }
  // Refusals with the map in use leave the node serving.
  Reach::Response r = reach(INFINITY, 0.01);
  EXPECT_EQ(r.status, Reach::Response::INVALID_REQUEST) << r.message;
  expectStillServing();
}

TEST_F(PlannerWorkspace, WithoutTheMap)
{
  ros::ServiceClient reach_off = nh_.serviceClient<Reach>(std::string(kNodeWithoutMap) + "/reach");
  ros::ServiceClient workspace_off = nh_.serviceClient<Workspace>(std::string(kNodeWithoutMap) + "/workspace");
  Workspace w;
  ASSERT_TRUE(workspace_off.call(w));
  EXPECT_EQ(w.response.status, Workspace::Response::NOT_READY) << w.response.message;
  EXPECT_NE(w.response.message.find("off"), std::string::npos) << w.response.message;
  // ~reach is the core's reach with its built-in first guesses, called here the same way.
  const Reach::Response r = reach(reach_off, 0.0192, 0.0212);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NE(r.message.find("built-in first guesses"), std::string::npos) << r.message;
  mscr_reach_spec spec;
  mscr_reach_spec_default(&spec);
  spec.max_field = design_->max_field;
  mscr_reach_result own;
  ASSERT_EQ(mscr_reach(rod_, 0.0192, 0.0212, &spec, &params_, solver_, &own, nullptr), MSCR_OK);
  EXPECT_NEAR(r.field_strength, own.field, 1e-12);
  EXPECT_NEAR(r.field_angle, own.field_angle, 1e-12);
}

TEST_F(PlannerWorkspace, InertDesignGivesAnEmptyMap)
{
  ros::ServiceClient reach_inert = nh_.serviceClient<Reach>(std::string(kInertNode) + "/reach");
  ros::ServiceClient workspace_inert = nh_.serviceClient<Workspace>(std::string(kInertNode) + "/workspace");
  Workspace w;
  ASSERT_TRUE(workspace_inert.call(w));
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(kMapTimeout);
  while (w.response.status == Workspace::Response::NOT_READY && ros::WallTime::now() < deadline) {
    ros::WallDuration(0.1).sleep();
    ASSERT_TRUE(workspace_inert.call(w));
  }
  ASSERT_EQ(w.response.status, Workspace::Response::OK) << w.response.message;
  EXPECT_TRUE(w.response.success);
  EXPECT_TRUE(w.response.inert);
  EXPECT_NE(w.response.message.find("cannot bend"), std::string::npos) << w.response.message;
  EXPECT_EQ(w.response.reachable_area, 0.0);
  EXPECT_EQ(w.response.force_capable_area, 0.0);
  EXPECT_TRUE(w.response.reachable_boundary.polygon.points.empty());
  EXPECT_TRUE(w.response.force_capable_boundaries.empty());
  EXPECT_EQ(w.response.reachable_boundary.header.frame_id, "mscr_base");
  visualization_msgs::MarkerArrayConstPtr markers = ros::topic::waitForMessage<visualization_msgs::MarkerArray>(
      std::string(kInertNode) + "/workspace_markers", nh_, ros::Duration(10.0));
  ASSERT_TRUE(markers != nullptr);
  EXPECT_TRUE(markers->markers.empty());
  // The straight rod's tip is its only reachable point; anything else is unreachable, and no map is quoted.
  Reach::Response r = reach(reach_inert, design_->material.length, 0.0);
  EXPECT_TRUE(r.success) << r.message;
  r = reach(reach_inert, 0.02, 0.01);
  EXPECT_EQ(r.status, Reach::Response::UNREACHABLE) << r.message;
  EXPECT_NEAR(r.distance, std::hypot(design_->material.length - 0.02, 0.01), kTipTolerance);
  EXPECT_EQ(r.message.find("workspace map puts"), std::string::npos) << r.message;
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_planner_workspace");
  gsl_set_error_handler_off();
  if (argc < 2) {
    fprintf(stderr, "usage: test_planner_workspace DESIGN_FILE\n");
    return 2;
  }
  g_design_file = argv[1];
  const std::string self = argv[0];
  g_node_executable = self.substr(0, self.find_last_of('/') + 1) + "mscr_planner_node";
  return RUN_ALL_TESTS();
}
