// Field paths through the node (paths.test): the turn through the rod's axis from the current state that ~field_state
// reports (auto is safe and arrives, direct snaps out of the plane where the field crosses the axis), a plan in
// another tf frame, the published trajectory and tip track against the reply, ~reach's verdict on the direct move,
// ~field_state as the current state, and bad input. argv[1] is the design file the launch file loaded, read here with
// the core's own loader: the goal's equilibrium is solved in the test.
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include <geometry_msgs/PointStamped.h>
#include <gsl/gsl_errno.h>
#include <gtest/gtest.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "mscr/mscr_design.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_state.h"
#include "mscr_planner/Contact.h"
#include "mscr_planner/FieldCommand.h"
#include "mscr_planner/FieldTrajectory.h"
#include "mscr_planner/Plan.h"
#include "mscr_planner/Reach.h"

namespace {

using mscr_planner::FieldCommand;
using mscr_planner::FieldTrajectory;
using mscr_planner::Plan;
using mscr_planner::Reach;

std::string g_design_file;

const double kPi = 3.14159265358979323846;
const double kDeg = kPi / 180.0;
const double kArrivalTolerance = 20e-6; // [m] the arrival check
const double kField = 0.05;             // [T] the key example: 50 mT turned from 150 deg to -150 deg
const double kMaxField = 0.08;          // [T] config/default.yaml

// Every message of a topic, in order, with a count to wait on.
template <class M> struct Collector {
  std::mutex mutex;
  std::vector<M> messages;
  void take(const typename M::ConstPtr &m)
  {
    std::lock_guard<std::mutex> lock(mutex);
    messages.push_back(*m);
  }
  size_t size()
  {
    std::lock_guard<std::mutex> lock(mutex);
    return messages.size();
  }
  M at(size_t i)
  {
    std::lock_guard<std::mutex> lock(mutex);
    return messages.at(i);
  }
};

geometry_msgs::Vector3 fieldVector(double strength, double angle, double azimuth)
{
  geometry_msgs::Vector3 b;
  b.x = strength * std::cos(angle);
  b.y = strength * std::sin(angle) * std::cos(azimuth);
  b.z = strength * std::sin(angle) * std::sin(azimuth);
  return b;
}

double distance(const geometry_msgs::Point &a, const geometry_msgs::Point &b)
{
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

double distance(const geometry_msgs::Vector3 &a, const geometry_msgs::Vector3 &b)
{
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

class PlannerPaths : public ::testing::Test {
protected:
  static void SetUpTestCase()
  {
    for (const char *name : {"/mscr_planner/plan", "/mscr_planner/reach"})
      ASSERT_TRUE(ros::service::waitForService(name, ros::Duration(60.0))) << name << " never appeared";
  }

  void SetUp() override
  {
    spinner_.start();
    char why[256];
    ASSERT_EQ(mscr_design_load(g_design_file.c_str(), &design_, why, sizeof why), MSCR_OK) << why;
    mscr_params_default(&params_);
    params_.elements = design_->elements;
    // The node's scheme, by the same rule (the design's key, else the navigation answers' default).
    params_.scheme = mscr_design_scheme(design_, MSCR_SCHEME_NAVIGATION);
    params_.max_field = design_->max_field;
    ASSERT_EQ(
        mscr_rod_from_design(&design_->material, design_->phi, design_->n_voxels, &params_, &rod_, why, sizeof why),
        MSCR_OK)
        << why;
    scratch_ = mscr_scratch_alloc(rod_->n_elements);
    state_ = mscr_state_alloc(rod_->n_elements);
    ASSERT_TRUE(scratch_ && state_);
    plan_ = nh_.serviceClient<Plan>("/mscr_planner/plan", true);
    reach_ = nh_.serviceClient<Reach>("/mscr_planner/reach", true);
    // Latched, so that the node gets the last state as soon as it is connected.
    field_state_ = nh_.advertise<FieldCommand>("/mscr_planner/field_state", 1, true);
    current_sub_ =
        nh_.subscribe<FieldCommand>("/mscr_planner/current_state", 100, &Collector<FieldCommand>::take, &current_);
    for (int i = 0; i < 200 && field_state_.getNumSubscribers() == 0; ++i)
      ros::WallDuration(0.05).sleep();
    ASSERT_GT(field_state_.getNumSubscribers(), 0u) << "the node does not subscribe to ~field_state";
  }

  void TearDown() override
  {
    mscr_state_free(state_);
    mscr_scratch_free(scratch_);
    mscr_rod_free(rod_);
    mscr_design_free(design_);
    spinner_.stop();
  }

  // The ramp state's tip of a field in the plane z = 0 (the core, in the test), and its tip angle.
  geometry_msgs::PointStamped rampTip(double strength, double angle, double *tip_angle = nullptr)
  {
    EXPECT_EQ(mscr_shape_solve(rod_, strength, angle, &params_, scratch_, state_), MSCR_OK);
    geometry_msgs::PointStamped p;
    p.header.frame_id = "mscr_base";
    p.point.x = state_->tip_x;
    p.point.y = state_->tip_y;
    if (tip_angle) *tip_angle = state_->tip_angle;
    return p;
  }

  // Report the field (and advance) the controller applied on ~field_state; with expect_taken, wait until the node's
  // ~current_state says so. Returns that message.
  FieldCommand applied(const geometry_msgs::Vector3 &field, double advance = 0.0, bool expect_taken = true)
  {
    FieldCommand c;
    c.header.stamp = ros::Time::now();
    c.header.frame_id = "mscr_base";
    c.field = field;
    c.strength = std::sqrt(field.x * field.x + field.y * field.y + field.z * field.z);
    c.advance = advance;
    const size_t before = current_.size();
    field_state_.publish(c);
    if (!expect_taken) return c;
    for (int i = 0; i < 400; ++i) {
      for (size_t k = before; k < current_.size(); ++k) {
        const FieldCommand m = current_.at(k);
        if (distance(m.field, field) < 1e-12 && m.advance == advance) return m;
      }
      ros::WallDuration(0.025).sleep();
    }
    ADD_FAILURE() << "~current_state never reported the field applied (" << field.x << ", " << field.y << ", "
                  << field.z << ") T";
    return c;
  }

  // The tip angle of a state is that of the ramp state of its field, in the state's own bending plane (its psi and
  // azimuth: (psi, alpha) and (-psi, alpha + pi) are the same field, with the tip angle mirrored).
  void expectRampState(const FieldCommand &start, double tip_angle)
  {
    ASSERT_EQ(mscr_shape_solve(rod_, start.strength, start.angle, &params_, scratch_, state_), MSCR_OK);
    EXPECT_NEAR(std::remainder(tip_angle - state_->tip_angle, 2 * kPi), 0.0, 1e-6)
        << "at " << start.strength << " T, " << start.angle << " rad, azimuth " << start.azimuth << " rad";
  }

  Plan::Response plan(const geometry_msgs::PointStamped &target, const std::string &route = "", double press = 0.0)
  {
    Plan srv;
    srv.request.target = target;
    srv.request.route = route;
    srv.request.press_force = press;
    EXPECT_TRUE(plan_.call(srv)) << "~plan did not answer";
    return srv.response;
  }

  // After a refusal the node must still serve: the key example plans safely.
  void expectStillServing()
  {
    applied(fieldVector(kField, 150 * kDeg, 0.0));
    const Plan::Response r = plan(rampTip(kField, -150 * kDeg));
    EXPECT_EQ(r.status, Plan::Response::OK) << r.message;
  }

  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_{2};
  mscr_design *design_ = nullptr;
  mscr_params params_;
  mscr_rod *rod_ = nullptr;
  mscr_scratch *scratch_ = nullptr;
  mscr_state *state_ = nullptr;
  ros::ServiceClient plan_, reach_;
  ros::Publisher field_state_;
  ros::Subscriber current_sub_;
  Collector<FieldCommand> current_;
  Collector<FieldTrajectory> trajectories_;
  Collector<nav_msgs::Path> tracks_;
};

// The key example: the rod at 50 mT, 150 deg (its ramp state, reported on ~field_state), the goal the ramp state of
// 50 mT at -150 deg given as its tip. The field must cross the rod's axis; auto finds a safe route that arrives on the
// goal's equilibrium (within 20 um of the tip solved here), its trajectory starts at the current state and ends at the
// goal's field, and it is published, its end becoming the current state.
TEST_F(PlannerPaths, AutoTurnsThroughTheAxisSafely)
{
  ros::Subscriber trajectories = nh_.subscribe<FieldTrajectory>("/mscr_planner/field_trajectory", 10,
                                                                &Collector<FieldTrajectory>::take, &trajectories_);
  ros::Subscriber tracks =
      nh_.subscribe<nav_msgs::Path>("/mscr_planner/tip_track", 10, &Collector<nav_msgs::Path>::take, &tracks_);
  const geometry_msgs::Vector3 from = fieldVector(kField, 150 * kDeg, 0.0);
  applied(fieldVector(0.0, 0.0, 0.0)); // then the field ramped from zero at 150 deg: its ramp state, followed
  applied(from);
  const geometry_msgs::PointStamped goal = rampTip(kField, -150 * kDeg);
  const size_t published = trajectories_.size(), states = current_.size();
  const Plan::Response r = plan(goal);
  ASSERT_EQ(r.status, Plan::Response::OK) << r.message;
  EXPECT_TRUE(r.success);
  EXPECT_TRUE(r.safe);
  EXPECT_NE(r.route, "direct");
  EXPECT_NE(r.route, "auto");
  EXPECT_FALSE(r.has_snap);
  EXPECT_TRUE(std::isnan(r.snap_time)) << r.snap_time;  // Plan.srv: NaN without a snap
  EXPECT_EQ(r.snap_kind, "");
  EXPECT_LT(distance(r.arrival_tip, goal.point), kArrivalTolerance) << r.message;
  EXPECT_LT(distance(r.goal_field, fieldVector(kField, -150 * kDeg, 0.0)), 1e-5);
  EXPECT_LT(distance(r.start.field, from), 1e-15);
  // The ramp state of the field reported: the tip angle the core gives for it.
  expectRampState(r.start, r.start_tip_angle);

  const std::vector<mscr_planner::FieldWaypoint> &w = r.trajectory.waypoints;
  ASSERT_GE(w.size(), 2u);
  ASSERT_EQ(r.tip_track.poses.size(), w.size());
  EXPECT_EQ(r.trajectory.header.frame_id, "mscr_base");
  EXPECT_LT(distance(w.front().field, from), 1e-12);
  EXPECT_LT(distance(w.back().field, r.goal_field), 1e-9);
  EXPECT_EQ(w.front().time_from_start.toSec(), 0.0);
  EXPECT_NEAR(w.back().time_from_start.toSec(), r.duration, 1e-6);
  for (size_t k = 1; k < w.size(); ++k) {
    EXPECT_GE(w[k].time_from_start, w[k - 1].time_from_start) << "waypoint " << k;
    // The rate limits: |B| changes no faster than 20 mT/s between waypoints (the core's default).
    const double db = std::fabs(std::hypot(std::hypot(w[k].field.x, w[k].field.y), w[k].field.z) -
                                std::hypot(std::hypot(w[k - 1].field.x, w[k - 1].field.y), w[k - 1].field.z));
    EXPECT_LE(db, 0.02 * (w[k].time_from_start - w[k - 1].time_from_start).toSec() + 1e-9) << "waypoint " << k;
    EXPECT_EQ(r.tip_track.poses[k].header.stamp, r.trajectory.header.stamp + w[k].time_from_start);
  }
  EXPECT_LT(distance(r.tip_track.poses.back().pose.position, r.arrival_tip), 1e-15);

  // Published: every waypoint of ~field_trajectory and every pose of ~tip_track is the reply's.
  for (int i = 0; i < 200 && (trajectories_.size() <= published || tracks_.size() == 0); ++i)
    ros::WallDuration(0.025).sleep();
  ASSERT_GT(trajectories_.size(), published) << "no ~field_trajectory after a safe plan";
  const FieldTrajectory t = trajectories_.at(trajectories_.size() - 1);
  EXPECT_EQ(t.header.stamp, r.trajectory.header.stamp);
  ASSERT_EQ(t.waypoints.size(), w.size());
  for (size_t k = 0; k < w.size(); ++k) {
    EXPECT_EQ(t.waypoints[k].time_from_start, w[k].time_from_start) << "waypoint " << k;
    EXPECT_EQ(t.waypoints[k].field.x, w[k].field.x) << "waypoint " << k;
    EXPECT_EQ(t.waypoints[k].field.y, w[k].field.y) << "waypoint " << k;
    EXPECT_EQ(t.waypoints[k].field.z, w[k].field.z) << "waypoint " << k;
    EXPECT_EQ(t.waypoints[k].advance, w[k].advance) << "waypoint " << k;
  }
  const nav_msgs::Path track = tracks_.at(tracks_.size() - 1);
  ASSERT_EQ(track.poses.size(), r.tip_track.poses.size());
  for (size_t k = 0; k < track.poses.size(); ++k)
    EXPECT_EQ(distance(track.poses[k].pose.position, r.tip_track.poses[k].pose.position), 0.0) << "pose " << k;

  // The end of the trajectory is the current state now: the next plan starts there.
  for (int i = 0; i < 200 && current_.size() <= states; ++i)
    ros::WallDuration(0.025).sleep();
  ASSERT_GT(current_.size(), states);
  EXPECT_LT(distance(current_.at(current_.size() - 1).field, w.back().field), 1e-15);
  const Plan::Response again = plan(goal);
  EXPECT_LT(distance(again.start.field, w.back().field), 1e-15);
  EXPECT_TRUE(std::isfinite(again.start_tip_angle));
}

// The same start and goal on the direct route, forced: the field vector interpolated crosses the axis, and the
// followed state (still bent to the old side) loses stability out of the plane there, within 1 deg of the axis. The
// reply is UNSAFE_PATH with the route and its snap; nothing is published and the current state stays.
TEST_F(PlannerPaths, DirectSnapsOutOfThePlaneAtTheAxis)
{
  const geometry_msgs::Vector3 from = fieldVector(kField, 150 * kDeg, 0.0);
  applied(from);
  const size_t states = current_.size();
  const Plan::Response r = plan(rampTip(kField, -150 * kDeg), "direct");
  ASSERT_EQ(r.status, Plan::Response::UNSAFE_PATH) << r.message;
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.safe);
  EXPECT_EQ(r.route, "direct");
  ASSERT_TRUE(r.has_snap) << r.message;
  EXPECT_EQ(r.snap_kind, "out_of_plane");
  const double b =
      std::sqrt(r.snap_field.x * r.snap_field.x + r.snap_field.y * r.snap_field.y + r.snap_field.z * r.snap_field.z);
  ASSERT_GT(b, 0.0);
  EXPECT_LT(std::acos(-r.snap_field.x / b), 1.0 * kDeg) << "the snap is not where the field crosses the axis";
  EXPECT_GT(r.snap_time, 0.0);
  EXPECT_LT(r.snap_time, r.duration);
  // The trajectory stops at the state before the snap: its tip is the snap's.
  ASSERT_FALSE(r.tip_track.poses.empty());
  EXPECT_LT(distance(r.tip_track.poses.back().pose.position, r.snap_tip), 1e-15);
  EXPECT_NE(r.message.find("out_of_plane"), std::string::npos) << r.message;
  ros::WallDuration(0.3).sleep();
  EXPECT_EQ(current_.size(), states) << "an unsafe plan changed the current state";
  const Plan::Response next = plan(rampTip(kField, -150 * kDeg));
  EXPECT_LT(distance(next.start.field, from), 1e-15);
  EXPECT_EQ(next.status, Plan::Response::OK) << next.message;
}

// A target stamped in the world frame of the launch file (rotated and translated) gets exactly the plan of the point
// it transforms to, sent in mscr_base.
TEST_F(PlannerPaths, TargetInAnotherFrame)
{
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  geometry_msgs::TransformStamped to_world;
  ASSERT_NO_THROW(to_world = buffer.lookupTransform("test_world", "mscr_base", ros::Time(0), ros::Duration(10.0)));
  const geometry_msgs::PointStamped goal = rampTip(kField, -150 * kDeg);
  geometry_msgs::PointStamped in_world;
  tf2::doTransform(goal, in_world, to_world);
  in_world.header.frame_id = "test_world";
  in_world.header.stamp = ros::Time(0);
  ASSERT_GT(distance(in_world.point, goal.point), 1e-3);

  // Both plans start from the same state, the ramp state of 50 mT at 150 deg: reported across the axis from -150 deg,
  // the followed state snaps and the node takes the ramp state (NaN), whatever the state before.
  applied(fieldVector(kField, -150 * kDeg, 0.0));
  applied(fieldVector(kField, 150 * kDeg, 0.0));
  const Plan::Response w = plan(in_world);
  EXPECT_TRUE(std::isnan(w.start_tip_angle));
  ASSERT_EQ(w.status, Plan::Response::OK) << w.message;
  EXPECT_EQ(w.target_in_frame.header.frame_id, "mscr_base");
  EXPECT_LT(distance(w.target_in_frame.point, goal.point), 1e-12);
  EXPECT_LT(distance(w.arrival_tip, goal.point), kArrivalTolerance);

  applied(fieldVector(kField, -150 * kDeg, 0.0));
  applied(fieldVector(kField, 150 * kDeg, 0.0));
  const Plan::Response b = plan(w.target_in_frame);
  EXPECT_TRUE(std::isnan(b.start_tip_angle));
  ASSERT_EQ(b.status, Plan::Response::OK) << b.message;
  EXPECT_EQ(b.route, w.route);
  EXPECT_EQ(b.variant, w.variant);
  EXPECT_EQ(b.duration, w.duration);
  ASSERT_EQ(b.trajectory.waypoints.size(), w.trajectory.waypoints.size());
  for (size_t k = 0; k < b.trajectory.waypoints.size(); ++k) {
    EXPECT_EQ(distance(b.trajectory.waypoints[k].field, w.trajectory.waypoints[k].field), 0.0) << k;
    EXPECT_EQ(b.trajectory.waypoints[k].time_from_start, w.trajectory.waypoints[k].time_from_start) << k;
  }
}

// ~reach says whether the direct move from the current state to its answer is safe: not for the key example, which
// crosses the axis, and yes for a small turn away from it.
TEST_F(PlannerPaths, ReachJudgesTheDirectMove)
{
  applied(fieldVector(kField, 150 * kDeg, 0.0));
  Reach across;
  across.request.target = rampTip(kField, -150 * kDeg);
  ASSERT_TRUE(reach_.call(across));
  ASSERT_TRUE(across.response.success) << across.response.message;
  EXPECT_FALSE(across.response.direct_safe) << across.response.direct_message;
  EXPECT_NE(across.response.direct_message.find("out_of_plane"), std::string::npos) << across.response.direct_message;

  applied(fieldVector(kField, 150 * kDeg, 0.0));
  Reach small;
  small.request.target = rampTip(0.052, 145 * kDeg);
  ASSERT_TRUE(reach_.call(small));
  ASSERT_TRUE(small.response.success) << small.response.message;
  EXPECT_TRUE(small.response.direct_safe) << small.response.direct_message;
  EXPECT_NE(small.response.direct_message.find("is safe"), std::string::npos) << small.response.direct_message;
}

// ~field_state sets the current state: the field applied, in 3-D, with the equilibrium followed from the previous
// state (from the straight rod at zero field along a ramp: the ramp state, whose tip angle the core gives).
TEST_F(PlannerPaths, FieldStateSetsTheCurrentState)
{
  applied(fieldVector(0.0, 0.0, 0.0));
  const double psi = 100 * kDeg, alpha = 0.6;
  const geometry_msgs::Vector3 b = fieldVector(0.03, psi, alpha);
  const FieldCommand taken = applied(b);
  EXPECT_NEAR(taken.strength, 0.03, 1e-15);
  EXPECT_LT(distance(fieldVector(taken.strength, taken.angle, taken.azimuth), b), 1e-15);
  const Plan::Response r = plan(rampTip(kField, -150 * kDeg));
  EXPECT_LT(distance(r.start.field, b), 1e-15);
  ASSERT_FALSE(r.trajectory.waypoints.empty()) << r.message;
  EXPECT_LT(distance(r.trajectory.waypoints.front().field, b), 1e-12);
  expectRampState(r.start, r.start_tip_angle);

  // A field reported across the axis from the last one: the state followed along the straight line snaps on the way,
  // so the node cannot tell where the rod went and takes the ramp state of the field (tip angle NaN).
  applied(fieldVector(kField, 150 * kDeg, 0.0));
  applied(fieldVector(kField, -150 * kDeg, 0.0));
  const Plan::Response across = plan(rampTip(kField, -150 * kDeg));
  EXPECT_TRUE(std::isnan(across.start_tip_angle)) << across.start_tip_angle;
  EXPECT_EQ(across.status, Plan::Response::OK) << across.message;
  EXPECT_LT(distance(across.arrival_tip, rampTip(kField, -150 * kDeg).point), kArrivalTolerance);
}

// A plan to press: the goal is reach's answer to press with 0.2 N, and ~contact from the goal's field (the end of the
// trajectory) presses with 0.2 N at the B2 the plan gave.
TEST_F(PlannerPaths, PlanToPress)
{
  applied(fieldVector(0.0, 0.0, 0.0));
  geometry_msgs::PointStamped target;
  target.header.frame_id = "mscr_base";
  target.point.x = 0.0192; // [m] the paper's step-1 target
  target.point.y = 0.0212;
  // 0.15 N: in the second-order scheme this target is reached with 10.9 mT at 122 deg, where 80 mT presses with at
  // most 0.196 N (0.2 N is attainable only in the paper's scheme, from 10.0 mT at 143 deg).
  const double press = 0.15;
  const Plan::Response r = plan(target, "", press);
  ASSERT_EQ(r.status, Plan::Response::OK) << r.message;
  ASSERT_TRUE(std::isfinite(r.press_field_strength));
  EXPECT_LT(r.distance, 1e-6);
  EXPECT_LT(distance(r.trajectory.waypoints.back().field, r.goal_field), 1e-9);
  mscr_planner::Contact c;
  c.request.force = press;
  c.request.field_strength = r.goal_field_strength;
  c.request.field_angle = r.goal_field_angle;
  c.request.field_azimuth = r.goal_field_azimuth;
  c.request.advance = r.goal_advance;
  ASSERT_TRUE(ros::service::call("/mscr_planner/contact", c));
  ASSERT_TRUE(c.response.success) << c.response.message;
  EXPECT_NEAR(c.response.force, press, 1e-6);
  EXPECT_NEAR(c.response.field_strength, r.press_field_strength, 1e-6);
}

// Bad requests get a status and a message, and the node keeps serving; a bad ~field_state is ignored (the current
// state is kept).
TEST_F(PlannerPaths, BadInputIsRefused)
{
  applied(fieldVector(kField, 150 * kDeg, 0.0));
  const geometry_msgs::PointStamped goal = rampTip(kField, -150 * kDeg);
  Plan::Response r = plan(goal, "sideways");
  EXPECT_EQ(r.status, Plan::Response::INVALID_REQUEST) << r.message;
  EXPECT_NE(r.message.find("sideways"), std::string::npos) << r.message;
  expectStillServing();

  geometry_msgs::PointStamped nan_target = goal;
  nan_target.point.y = std::nan("");
  r = plan(nan_target);
  EXPECT_EQ(r.status, Plan::Response::INVALID_REQUEST) << r.message;
  EXPECT_FALSE(r.success);
  expectStillServing();

  r = plan(goal, "", -0.2);
  EXPECT_EQ(r.status, Plan::Response::INVALID_REQUEST) << r.message;
  r = plan(goal, "", 0.05);
  EXPECT_EQ(r.status, Plan::Response::FORCE_OUT_OF_BAND) << r.message;
  expectStillServing();

  // Beyond the workspace (0.6 mm outside the default design's crescent, as in the workspace test): no goal, no route.
  geometry_msgs::PointStamped outside = goal;
  outside.point.x = 0.0;
  outside.point.y = 0.025;
  r = plan(outside);
  EXPECT_EQ(r.status, Plan::Response::UNREACHABLE) << r.message;
  EXPECT_TRUE(r.trajectory.waypoints.empty());
  expectStillServing();

  geometry_msgs::PointStamped elsewhere = goal;
  elsewhere.header.frame_id = "no_such_frame";
  r = plan(elsewhere);
  EXPECT_EQ(r.status, Plan::Response::TRANSFORM_FAILED) << r.message;
  EXPECT_NE(r.message.find("no_such_frame"), std::string::npos) << r.message;
  expectStillServing();

  // Bad states, then a good one: only the good one becomes the current state. The messages of ~current_state come in
  // order: once the state applied first is reported, none of the earlier plans' is still on its way.
  applied(fieldVector(0.01, 90 * kDeg, 0.0));
  const size_t before = current_.size();
  geometry_msgs::Vector3 nan_field = fieldVector(kField, 150 * kDeg, 0.0);
  nan_field.x = std::nan("");
  applied(nan_field, 0.0, false);
  ros::WallDuration(0.2).sleep();
  applied(fieldVector(2 * kMaxField, 150 * kDeg, 0.0), 0.0, false);
  ros::WallDuration(0.2).sleep();
  applied(fieldVector(kField, 150 * kDeg, 0.0), 0.01, false); // the launch file's range of advances is [0, 0]
  ros::WallDuration(0.2).sleep();
  const geometry_msgs::Vector3 good = fieldVector(0.02, 120 * kDeg, 0.0);
  applied(good);
  for (size_t k = before; k < current_.size(); ++k) {
    const FieldCommand m = current_.at(k);
    EXPECT_LT(distance(m.field, good), 1e-12) << "a bad ~field_state changed the current state (message " << k << ")";
  }
  r = plan(goal);
  EXPECT_LT(distance(r.start.field, good), 1e-15);
  expectStillServing();
}

} // namespace

int main(int argc, char **argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_planner_paths");
  gsl_set_error_handler_off();
  if (argc < 2) {
    fprintf(stderr, "usage: test_planner_paths DESIGN_FILE\n");
    return 2;
  }
  g_design_file = argv[1];
  return RUN_ALL_TESTS();
}
