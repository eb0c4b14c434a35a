// The node in space through ROS (space.test): targets stamped in a rotated and translated world frame, 3-D round
// trips through ~predict over a range of advances, reach to press then ~contact, clicked points with and without the
// command, the bad requests of space, and ~workspace's solid of revolution. argv[1..6] are the launch file's world
// transform (x y z [m], roll pitch yaw [rad]), checked here against tf's.
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include <geometry_msgs/PointStamped.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>
#include <gtest/gtest.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "mscr_planner/Contact.h"
#include "mscr_planner/FieldCommand.h"
#include "mscr_planner/Predict.h"
#include "mscr_planner/Reach.h"
#include "mscr_planner/Workspace.h"

namespace {

using mscr_planner::Contact;
using mscr_planner::FieldCommand;
using mscr_planner::Predict;
using mscr_planner::Reach;
using mscr_planner::Workspace;

double g_world[6]; // the launch file's x, y, z [m], roll, pitch, yaw [rad] of mscr_base in test_world

const double kTipTolerance = 1e-6;   // [m] the core's reach tolerance
const double kForceTolerance = 1e-6; // [N]
const double kAdvanceMax = 0.02;     // [m] space.test's ~advance_max
const double kMaxField = 0.08;       // [T] config/default.yaml
const char *const kCommanding = "/mscr_planner_commanding";

double norm(double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); }

class PlannerSpace : public ::testing::Test {
protected:
  static void SetUpTestCase()
  {
    for (const char *name :
         {"/mscr_planner/reach", "/mscr_planner/contact", "/mscr_planner/predict", "/mscr_planner_commanding/reach"})
      ASSERT_TRUE(ros::service::waitForService(name, ros::Duration(60.0))) << name << " never appeared";
  }

  void SetUp() override
  {
    reach_ = nh_.serviceClient<Reach>("/mscr_planner/reach", true);
    contact_ = nh_.serviceClient<Contact>("/mscr_planner/contact", true);
    predict_ = nh_.serviceClient<Predict>("/mscr_planner/predict", true);
  }

  Predict::Response predict(double strength, double angle, double azimuth, double advance)
  {
    Predict srv;
    srv.request.field_strength = strength;
    srv.request.field_angle = angle;
    srv.request.field_azimuth = azimuth;
    srv.request.advance = advance;
    EXPECT_TRUE(predict_.call(srv)) << "~predict did not answer";
    return srv.response;
  }

  Reach::Response reach(const geometry_msgs::PointStamped &target, double press = 0.0, bool fix = false,
                        double advance = 0.0, const std::string &node = "/mscr_planner")
  {
    Reach srv;
    srv.request.target = target;
    srv.request.press_force = press;
    srv.request.fix_advance = fix;
    srv.request.advance = advance;
    EXPECT_TRUE(node == "/mscr_planner" ? reach_.call(srv) : ros::service::call(node + "/reach", srv))
        << "~reach did not answer";
    return srv.response;
  }

  static geometry_msgs::PointStamped point(double x, double y, double z, const std::string &frame = "mscr_base")
  {
    geometry_msgs::PointStamped p;
    p.header.frame_id = frame;
    p.point.x = x;
    p.point.y = y;
    p.point.z = z;
    return p;
  }

  // After a refusal the node must still serve: a reach to a tip the forward solve puts there succeeds.
  void expectStillServing()
  {
    const Predict::Response p = predict(0.03, 2.0, 0.4, 0.005);
    ASSERT_TRUE(p.success) << p.message;
    const Reach::Response r = reach(point(p.tip.x, p.tip.y, p.tip.z));
    EXPECT_TRUE(r.success) << r.message;
  }

  // Every point of a centreline lies in the bending plane of azimuth (spanned by +x and (0, cos a, sin a)).
  static void expectInPlane(const nav_msgs::Path &path, double azimuth)
  {
    for (const auto &pose : path.poses) {
      const geometry_msgs::Point &q = pose.pose.position;
      EXPECT_NEAR(-q.y * std::sin(azimuth) + q.z * std::cos(azimuth), 0.0, 1e-12);
    }
  }

  ros::NodeHandle nh_;
  ros::ServiceClient reach_, contact_, predict_;
};

// The launch file's transform is the one tf serves (x, y, z and roll, pitch, yaw about fixed axes), and a target sent
// in test_world gets exactly the answer of the transformed point sent in mscr_base.
TEST_F(PlannerSpace, TargetInAnotherFrameIsTransformed)
{
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  geometry_msgs::TransformStamped to_base, to_world;
  ASSERT_NO_THROW(to_base = buffer.lookupTransform("mscr_base", "test_world", ros::Time(0), ros::Duration(10.0)));
  ASSERT_NO_THROW(to_world = buffer.lookupTransform("test_world", "mscr_base", ros::Time(0), ros::Duration(10.0)));

  // A tip that the forward solve puts there, out of the x-y plane and advanced.
  const Predict::Response p = predict(0.03, 2.2, 0.9, 0.008);
  ASSERT_TRUE(p.success) << p.message;
  ASSERT_GT(std::fabs(p.tip.z), 1e-3);

  // Its coordinates in test_world from the launch file's numbers: p_world = Rz(yaw) Ry(pitch) Rx(roll) p + t.
  const double cr = std::cos(g_world[3]), sr = std::sin(g_world[3]), cp = std::cos(g_world[4]),
               sp = std::sin(g_world[4]), cy = std::cos(g_world[5]), sy = std::sin(g_world[5]);
  const double R[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                          {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                          {-sp, cp * sr, cp * cr}};
  const double pb[3] = {p.tip.x, p.tip.y, p.tip.z};
  double pw[3];
  for (int i = 0; i < 3; ++i)
    pw[i] = R[i][0] * pb[0] + R[i][1] * pb[1] + R[i][2] * pb[2] + g_world[i];
  geometry_msgs::PointStamped in_world;
  tf2::doTransform(point(pb[0], pb[1], pb[2]), in_world, to_world);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR((&in_world.point.x)[i], pw[i], 1e-12) << "coordinate " << i;

  // The target in test_world, stamped now and at 0 (the latest).
  in_world.header.frame_id = "test_world";
  in_world.header.stamp = ros::Time::now();
  const Reach::Response a = reach(in_world);
  ASSERT_TRUE(a.success) << a.message;
  in_world.header.stamp = ros::Time(0);
  const Reach::Response a0 = reach(in_world);
  ASSERT_TRUE(a0.success) << a0.message;
  // The same point transformed here with the same transform, sent in mscr_base.
  geometry_msgs::PointStamped back;
  tf2::doTransform(in_world, back, to_base);
  back.header.frame_id = "mscr_base";
  const Reach::Response b = reach(back);
  ASSERT_TRUE(b.success) << b.message;
  for (const Reach::Response *r : {&a, &a0}) {
    EXPECT_EQ(r->target_in_frame.header.frame_id, "mscr_base");
    EXPECT_EQ(r->target_in_frame.point.x, back.point.x);
    EXPECT_EQ(r->target_in_frame.point.y, back.point.y);
    EXPECT_EQ(r->target_in_frame.point.z, back.point.z);
    EXPECT_EQ(r->field_strength, b.field_strength);
    EXPECT_EQ(r->field_angle, b.field_angle);
    EXPECT_EQ(r->field_azimuth, b.field_azimuth);
    EXPECT_EQ(r->advance, b.advance);
    EXPECT_EQ(r->tip.x, b.tip.x);
    EXPECT_EQ(r->tip.y, b.tip.y);
    EXPECT_EQ(r->tip.z, b.tip.z);
    EXPECT_EQ(r->distance, b.distance);
    EXPECT_EQ(r->centerline.header.frame_id, "mscr_base"); // answers stay in frame_id
    ASSERT_EQ(r->centerline.poses.size(), b.centerline.poses.size());
    EXPECT_EQ(r->centerline.poses.back().pose.position.z, b.centerline.poses.back().pose.position.z);
  }
  // And it is the original point, to the rounding of two transforms, reached.
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR((&back.point.x)[i], pb[i], 1e-12);
  EXPECT_LE(norm(a.tip.x - pb[0], a.tip.y - pb[1], a.tip.z - pb[2]), kTipTolerance);
}

// Random fields, azimuths and advances: ~predict's tip is reached over the range of advances, and ~predict at the
// answer's field, azimuth and advance lands on the target; at a fixed advance the reach finds no larger field.
TEST_F(PlannerSpace, RoundTripsInSpace)
{
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 12);
  int reached = 0;
  for (int i = 0; i < 12; ++i) {
    // Fields up to 75 mT: a tip that only fields near max_field reach, at one advance, is a thin target over the range
    // (the sampled search over the advances missed one of these; the curve of solutions finds it).
    const double b = 0.005 + 0.070 * gsl_rng_uniform(rng), psi = M_PI * (2.0 * gsl_rng_uniform(rng) - 1.0);
    const double alpha = M_PI * (2.0 * gsl_rng_uniform(rng) - 1.0), s = kAdvanceMax * gsl_rng_uniform(rng);
    const Predict::Response p = predict(b, psi, alpha, s);
    if (p.status == Predict::Response::SOLVER_FAILED) continue; // no ramp to that field
    ASSERT_TRUE(p.success) << p.message;
    if (!p.stable) continue; // an unstable state is no target a ramp reaches
    EXPECT_NEAR(norm(p.field.x, p.field.y, p.field.z), b, 1e-15);
    EXPECT_NEAR(p.field.y * std::sin(alpha) - p.field.z * std::cos(alpha), 0.0, 1e-15);
    expectInPlane(p.centerline, alpha);
    const geometry_msgs::Point &end = p.centerline.poses.back().pose.position;
    EXPECT_NEAR(norm(end.x - p.tip.x, end.y - p.tip.y, end.z - p.tip.z), 0.0, 1e-12);

    const Reach::Response r = reach(point(p.tip.x, p.tip.y, p.tip.z));
    ASSERT_TRUE(r.success) << "case " << i << ": " << r.message;
    ++reached;
    EXPECT_GE(r.advance, 0.0);
    EXPECT_LE(r.advance, kAdvanceMax);
    EXPECT_LE(r.field_strength, kMaxField);
    EXPECT_LE(r.distance, kTipTolerance);
    expectInPlane(r.centerline, r.field_azimuth);
    const geometry_msgs::Point &tip = r.centerline.poses.back().pose.position;
    EXPECT_LE(norm(tip.x - p.tip.x, tip.y - p.tip.y, tip.z - p.tip.z), 2.0 * kTipTolerance) << r.message;
    const Predict::Response check = predict(r.field_strength, r.field_angle, r.field_azimuth, r.advance);
    ASSERT_TRUE(check.success) << check.message;
    EXPECT_LE(norm(check.tip.x - p.tip.x, check.tip.y - p.tip.y, check.tip.z - p.tip.z), 2.0 * kTipTolerance)
        << "case " << i << ": " << r.message;

    const Reach::Response fixed = reach(point(p.tip.x, p.tip.y, p.tip.z), 0.0, true, s);
    ASSERT_TRUE(fixed.success) << fixed.message;
    EXPECT_EQ(fixed.advance, s);
    EXPECT_LE(fixed.field_strength, b + 1e-4) << fixed.message;
  }
  EXPECT_GE(reached, 6);
  gsl_rng_free(rng);
}

// Reach to press: the answer's B2 is where ~contact from that reach presses with the force, in the bending plane;
// the field controller is told B2 in 3-D with the advance. A force the target's fields cannot give is
// FORCE_UNATTAINABLE with the best force, which ~contact from the same field confirms.
TEST_F(PlannerSpace, ReachToPressThenContact)
{
  const double alpha = 0.6, force = 0.2;
  const geometry_msgs::PointStamped target = point(0.0192, 0.0212 * std::cos(alpha), 0.0212 * std::sin(alpha));
  const Reach::Response r = reach(target, force);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.field_azimuth, alpha, 1e-12);
  EXPECT_NEAR(r.press_force, force, kForceTolerance);
  EXPECT_GE(r.press_field_strength, r.field_strength);
  EXPECT_LE(r.press_field_strength, kMaxField);
  Contact srv;
  srv.request.force = force;
  srv.request.from_last_reach = true;
  ASSERT_TRUE(contact_.call(srv));
  const Contact::Response &c = srv.response;
  ASSERT_TRUE(c.success) << c.message;
  EXPECT_NEAR(c.force, force, kForceTolerance);
  EXPECT_NEAR(c.field_strength, r.press_field_strength, 1e-9);
  EXPECT_EQ(c.field_azimuth, r.field_azimuth);
  EXPECT_EQ(c.advance, r.advance);
  EXPECT_NEAR(norm(c.contact_force.x, c.contact_force.y, c.contact_force.z), c.force, 1e-12);
  EXPECT_NEAR(-c.contact_force.y * std::sin(alpha) + c.contact_force.z * std::cos(alpha), 0.0, 1e-12);
  EXPECT_LE(norm(c.tip.x - target.point.x, c.tip.y - target.point.y, c.tip.z - target.point.z), 2.0 * kTipTolerance);
  expectInPlane(c.centerline, alpha);
  FieldCommand::ConstPtr command =
      ros::topic::waitForMessage<FieldCommand>("/mscr_planner/field_command", nh_, ros::Duration(10.0));
  ASSERT_TRUE(command != nullptr);
  EXPECT_EQ(command->strength, c.field_strength);
  EXPECT_EQ(command->azimuth, c.field_azimuth);
  EXPECT_EQ(command->advance, c.advance);
  EXPECT_NEAR(command->field.x, c.field.x, 1e-15);
  EXPECT_NEAR(command->field.z, c.field.z, 1e-15);

  // A tip that needs nearly max_field at the clamp's advance leaves too little field for the band's largest force.
  const Predict::Response p = predict(kMaxField - 0.002, M_PI - 0.5, -1.1, 0.0);
  ASSERT_TRUE(p.success) << p.message;
  const Reach::Response u = reach(point(p.tip.x, p.tip.y, p.tip.z), 0.4, true, 0.0);
  EXPECT_FALSE(u.success);
  ASSERT_EQ(u.status, Reach::Response::FORCE_UNATTAINABLE) << u.message;
  EXPECT_LT(u.press_force, 0.4);
  EXPECT_LE(u.press_field_strength, kMaxField);
  EXPECT_NE(u.message.find("largest"), std::string::npos) << u.message;
  Contact own;
  own.request.force = 0.4;
  own.request.field_strength = u.field_strength;
  own.request.field_angle = u.field_angle;
  own.request.field_azimuth = u.field_azimuth;
  own.request.advance = u.advance;
  ASSERT_TRUE(contact_.call(own));
  EXPECT_EQ(own.response.status, Contact::Response::FORCE_UNATTAINABLE) << own.response.message;
  EXPECT_NEAR(own.response.force, u.press_force, kForceTolerance);
  expectStillServing();
}

// Bad input of space: a status with a clear message, never a crash, and the node keeps serving.
TEST_F(PlannerSpace, BadRequestsInSpaceAreRefused)
{
  geometry_msgs::PointStamped t = point(0.0192, 0.01, 0.01);
  Reach::Response r;
  t.point.z = std::nan("");
  r = reach(t);
  EXPECT_EQ(r.status, Reach::Response::INVALID_REQUEST) << r.message;
  expectStillServing();
  t.point.z = -INFINITY;
  r = reach(t);
  EXPECT_EQ(r.status, Reach::Response::INVALID_REQUEST) << r.message;
  expectStillServing();
  t.point.z = 0.01;

  t.header.frame_id = "no_such_frame";
  r = reach(t);
  EXPECT_EQ(r.status, Reach::Response::TRANSFORM_FAILED) << r.message;
  EXPECT_NE(r.message.find("no_such_frame"), std::string::npos) << r.message;
  expectStillServing();

  t.header.frame_id = "test_world";
  t.header.stamp = ros::Time::now() + ros::Duration(1e6);
  r = reach(t);
  EXPECT_EQ(r.status, Reach::Response::TRANSFORM_FAILED) << r.message;
  EXPECT_NE(r.message.find("ahead"), std::string::npos) << r.message;
  expectStillServing();
  t.header.frame_id = "mscr_base";
  t.header.stamp = ros::Time(0);

  for (double advance : {-0.001, kAdvanceMax + 0.001, double(NAN)}) {
    r = reach(t, 0.0, true, advance);
    EXPECT_EQ(r.status, Reach::Response::INVALID_REQUEST) << advance << ": " << r.message;
    EXPECT_NE(r.message.find("advance"), std::string::npos) << r.message;
    const Predict::Response p = predict(0.02, 1.0, 0.0, advance);
    EXPECT_EQ(p.status, Predict::Response::INVALID_REQUEST) << p.message;
    Contact c;
    c.request.force = 0.2;
    c.request.field_strength = 0.02;
    c.request.field_angle = 2.0;
    c.request.advance = advance;
    ASSERT_TRUE(contact_.call(c));
    EXPECT_EQ(c.response.status, Contact::Response::INVALID_REQUEST) << c.response.message;
    expectStillServing();
  }
  for (double press : {-0.2, double(NAN), double(INFINITY)}) {
    r = reach(t, press);
    EXPECT_EQ(r.status, Reach::Response::INVALID_REQUEST) << press << ": " << r.message;
    expectStillServing();
  }
  r = reach(t, 0.05); // below the band
  EXPECT_EQ(r.status, Reach::Response::FORCE_OUT_OF_BAND) << r.message;
  const Predict::Response p = predict(0.02, 1.0, INFINITY, 0.0);
  EXPECT_EQ(p.status, Predict::Response::INVALID_REQUEST) << p.message;
  expectStillServing();
}

// Collects the messages of a latched topic.
template <class M> struct Collector {
  std::mutex mutex;
  std::vector<typename M::ConstPtr> got;
  void take(const typename M::ConstPtr &m)
  {
    std::lock_guard<std::mutex> lock(mutex);
    got.push_back(m);
  }
  size_t size()
  {
    std::lock_guard<std::mutex> lock(mutex);
    return got.size();
  }
};

// Publish p on topic once its subscriber (the node) is connected, then wait until the node's centreline ends within
// the reach tolerance of the point; returns that centreline.
nav_msgs::Path::ConstPtr clickAndWait(ros::NodeHandle &nh, const std::string &topic, const std::string &node,
                                      const geometry_msgs::PointStamped &p, const geometry_msgs::Point &in_base)
{
  Collector<nav_msgs::Path> paths;
  ros::Subscriber s = nh.subscribe<nav_msgs::Path>(node + "/centerline", 10, &Collector<nav_msgs::Path>::take, &paths);
  ros::Publisher pub = nh.advertise<geometry_msgs::PointStamped>(topic, 1);
  for (int i = 0; i < 100 && pub.getNumSubscribers() == 0; ++i)
    ros::WallDuration(0.05).sleep();
  EXPECT_GT(pub.getNumSubscribers(), 0u) << node << " does not subscribe to " << topic;
  pub.publish(p);
  for (int i = 0; i < 200; ++i) {
    ros::WallDuration(0.05).sleep();
    std::lock_guard<std::mutex> lock(paths.mutex);
    for (const auto &path : paths.got) {
      if (path->poses.empty()) continue;
      const geometry_msgs::Point &e = path->poses.back().pose.position;
      if (norm(e.x - in_base.x, e.y - in_base.y, e.z - in_base.z) <= 2.0 * kTipTolerance) return path;
    }
  }
  return nullptr;
}

// A clicked point (in test_world, as rviz would send it) is planned and shown; by default it is not commanded. A node
// with ~command_on_click commands the same field that ~reach answers for the point.
TEST_F(PlannerSpace, ClickedPointsPreviewAndCommand)
{
  ros::AsyncSpinner spinner(2);
  spinner.start();
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  geometry_msgs::TransformStamped to_world;
  ASSERT_NO_THROW(to_world = buffer.lookupTransform("test_world", "mscr_base", ros::Time(0), ros::Duration(10.0)));
  const Predict::Response p = predict(0.025, 2.4, -0.7, 0.012);
  ASSERT_TRUE(p.success) << p.message;
  geometry_msgs::PointStamped click;
  tf2::doTransform(point(p.tip.x, p.tip.y, p.tip.z), click, to_world);
  click.header.frame_id = "test_world";
  click.header.stamp = ros::Time(0);

  for (const std::string &node : {std::string("/mscr_planner"), std::string(kCommanding)}) {
    const bool commanding = node == kCommanding;
    Collector<FieldCommand> commands;
    ros::Subscriber s =
        nh_.subscribe<FieldCommand>(node + "/field_command", 10, &Collector<FieldCommand>::take, &commands);
    ros::WallDuration(1.0).sleep(); // a latched command, if any, arrives now
    const size_t before = commands.size();
    const nav_msgs::Path::ConstPtr path =
        clickAndWait(nh_, commanding ? "/clicked_point_commanded" : "/clicked_point", node, click, p.tip);
    ASSERT_TRUE(path != nullptr) << node << " published no centreline to the clicked point";
    EXPECT_EQ(path->header.frame_id, "mscr_base");
    ros::WallDuration(1.0).sleep();
    if (!commanding) {
      EXPECT_EQ(commands.size(), before) << "a click must not command the field by default";
      continue;
    }
    ASSERT_EQ(commands.size(), before + 1) << "one command per click with ~command_on_click";
    const FieldCommand::ConstPtr command = commands.got.back();
    const Reach::Response r = reach(click, 0.0, false, 0.0, node);
    ASSERT_TRUE(r.success) << r.message;
    EXPECT_EQ(command->strength, r.field_strength);
    EXPECT_EQ(command->angle, r.field_angle);
    EXPECT_EQ(command->azimuth, r.field_azimuth);
    EXPECT_EQ(command->advance, r.advance);
    EXPECT_GT(r.advance, 0.0); // reached with the catheter advanced
  }
}

// Twice the signed first moment integral y dA of the polygons, times pi: the volume of their solid of revolution
// about x (Pappus), computed here from the float32 vertices.
double revolutionVolume(const std::vector<geometry_msgs::Polygon> &polygons)
{
  double moment = 0.0;
  for (const auto &poly : polygons) {
    const size_t n = poly.points.size();
    for (size_t i = 0; i < n; ++i) {
      const geometry_msgs::Point32 &a = poly.points[i], &b = poly.points[(i + 1) % n];
      moment += (double(a.x) * b.y - double(b.x) * a.y) * (double(a.y) + b.y);
    }
  }
  return 2.0 * M_PI * moment / 6.0;
}

// Inside the polygons (even-odd) and the distance to their nearest edge [m].
void locate(const std::vector<geometry_msgs::Polygon> &polygons, double x, double y, bool *inside, double *distance)
{
  *inside = false;
  *distance = INFINITY;
  for (const auto &poly : polygons) {
    const size_t n = poly.points.size();
    for (size_t i = 0; i < n; ++i) {
      const double ax = poly.points[i].x, ay = poly.points[i].y;
      const double bx = poly.points[(i + 1) % n].x, by = poly.points[(i + 1) % n].y;
      if ((ay <= y) != (by <= y) && x < ax + (y - ay) / (by - ay) * (bx - ax)) *inside = !*inside;
      const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
      const double u = l2 > 0.0 ? std::fmax(0.0, std::fmin(1.0, ((x - ax) * dx + (y - ay) * dy) / l2)) : 0.0;
      *distance = std::fmin(*distance, std::hypot(x - ax - u * dx, y - ay - u * dy));
    }
  }
}

// ~workspace over the range of advances: the section's volume by Pappus from its own vertices, the section holds the
// single advance's half of the planar map, and random tips of ~predict over the range and every azimuth lie in it.
TEST_F(PlannerSpace, WorkspaceReportsTheSolid)
{
  ros::ServiceClient client = nh_.serviceClient<Workspace>("/mscr_planner/workspace");
  Workspace w;
  const ros::WallTime start = ros::WallTime::now();
  do {
    ASSERT_TRUE(client.call(w));
    if (w.response.status == Workspace::Response::NOT_READY) ros::WallDuration(0.5).sleep();
  } while (w.response.status == Workspace::Response::NOT_READY && (ros::WallTime::now() - start).toSec() < 200.0);
  const Workspace::Response &a = w.response;
  ASSERT_TRUE(a.success) << a.message;
  EXPECT_EQ(a.advance_min, 0.0);
  EXPECT_EQ(a.advance_max, kAdvanceMax);
  ASSERT_FALSE(a.reachable_sections.empty());
  for (const auto &poly : a.reachable_sections)
    for (const auto &q : poly.points) {
      EXPECT_GE(q.y, 0.0f);
      EXPECT_EQ(q.z, 0.0f);
    }
  EXPECT_NEAR(revolutionVolume(a.reachable_sections), a.reachable_volume, 1e-5 * a.reachable_volume);
  EXPECT_NEAR(revolutionVolume(a.force_capable_sections), a.force_capable_volume, 1e-5 * a.reachable_volume);
  EXPECT_GT(a.force_capable_volume, 0.0);
  EXPECT_LT(a.force_capable_volume, a.reachable_volume);
  // The range holds advance 0, whose section is half the planar map (of the rod at advance_min) to 1 %.
  EXPECT_GE(a.reachable_section_area, 0.99 * 0.5 * a.reachable_area);
  EXPECT_NE(a.message.find("mm^3"), std::string::npos) << a.message;

  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 5);
  for (int i = 0; i < 30; ++i) {
    const double b = kMaxField * gsl_rng_uniform(rng), psi = M_PI * (2.0 * gsl_rng_uniform(rng) - 1.0);
    const double alpha = M_PI * (2.0 * gsl_rng_uniform(rng) - 1.0), s = kAdvanceMax * gsl_rng_uniform(rng);
    const Predict::Response p = predict(b, psi, alpha, s);
    // The ramp from zero does not converge at some fields near the axis (psi near pi): a failure, not a tip.
    if (p.status == Predict::Response::SOLVER_FAILED) continue;
    ASSERT_TRUE(p.success) << p.message;
    if (!p.stable) continue;
    bool inside;
    double distance;
    locate(a.reachable_sections, p.tip.x, std::hypot(p.tip.y, p.tip.z), &inside, &distance);
    EXPECT_TRUE(inside || distance <= 2.0 * a.outline_accuracy)
        << "tip (" << p.tip.x << ", " << p.tip.y << ", " << p.tip.z << ") m at " << b << " T, " << psi << " rad, "
        << alpha << " rad, " << s << " m is " << distance << " m outside the section";
  }
  gsl_rng_free(rng);

  // rviz shows the solids as their sections turned about +x.
  visualization_msgs::MarkerArrayConstPtr markers = ros::topic::waitForMessage<visualization_msgs::MarkerArray>(
      "/mscr_planner/workspace_markers", nh_, ros::Duration(10.0));
  ASSERT_TRUE(markers != nullptr);
  size_t solid = 0;
  for (const auto &m : markers->markers)
    if (m.ns == "reachable_solid") ++solid;
  EXPECT_EQ(solid, 12 * a.reachable_sections.size());
}

} // namespace

int main(int argc, char **argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_planner_space");
  gsl_set_error_handler_off();
  if (argc < 7) {
    fprintf(stderr, "usage: test_planner_space X Y Z ROLL PITCH YAW\n");
    return 2;
  }
  for (int i = 0; i < 6; ++i)
    g_world[i] = std::atof(argv[1 + i]);
  return RUN_ALL_TESTS();
}
