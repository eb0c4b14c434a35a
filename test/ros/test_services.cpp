// The node's services and topics through ROS: answers checked against the forward solve (through ~predict) and
// against the core called here directly, the centreline Path, and every refusal, each followed by a request that
// must still succeed. argv[1] is the design file the launch file loaded, read here with the core's own loader.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <gsl/gsl_errno.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>

#include "mscr/mscr_contact.h"
#include "mscr/mscr_design.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_scratch.h"
#include "mscr_planner/Contact.h"
#include "mscr_planner/FieldCommand.h"
#include "mscr_planner/Predict.h"
#include "mscr_planner/Reach.h"

namespace
{

using mscr_planner::Contact;
using mscr_planner::FieldCommand;
using mscr_planner::Predict;
using mscr_planner::Reach;

std::string g_design_file;
// A second node of the same design that no case asks to reach (services.test).
const char* const kNodeWithoutReach = "/mscr_planner_without_reach";

// The reach tolerance of the core (mscr_reach_spec_default): the tip lands within 1e-6 m of the target.
const double kTipTolerance = 1e-6;  // [m]
// Field vectors and Path points are computed from the same doubles on both sides; only rounding separates them.
const double kExact = 1e-12;
// mscr_force locates B2 to 1e-9 N in R; re-solving step 2 here at the B2 it returned reproduces R to the Newton
// tolerance of the solver, far below this.
const double kForceTolerance = 1e-6;  // [N]

class PlannerServices : public ::testing::Test
{
protected:
  static void SetUpTestCase()
  {
    ros::NodeHandle nh;
    for (const char* name : {"/mscr_planner/reach", "/mscr_planner/contact", "/mscr_planner/predict"})
      ASSERT_TRUE(ros::service::waitForService(name, ros::Duration(60.0))) << name << " never appeared";
  }

  void SetUp() override
  {
    reach_ = nh_.serviceClient<Reach>("/mscr_planner/reach", true);
    contact_ = nh_.serviceClient<Contact>("/mscr_planner/contact", true);
    predict_ = nh_.serviceClient<Predict>("/mscr_planner/predict", true);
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
    workspace_ = mscr_scratch_alloc(rod_->n_elements);
    step1_ = mscr_state_alloc(rod_->n_elements);
    step2_ = mscr_state_alloc(rod_->n_elements);
    ASSERT_TRUE(workspace_ && step1_ && step2_);
  }

  void TearDown() override
  {
    mscr_state_free(step2_);
    mscr_state_free(step1_);
    mscr_scratch_free(workspace_);
    mscr_rod_free(rod_);
    mscr_design_free(design_);
  }

  Predict::Response predict(double strength, double angle)
  {
    Predict srv;
    srv.request.field_strength = strength;
    srv.request.field_angle = angle;
    EXPECT_TRUE(predict_.call(srv)) << "~predict did not answer";
    return srv.response;
  }

  Reach::Response reach(double x, double y, double z = 0.0, const std::string& frame = "")
  {
    Reach srv;
    srv.request.target.header.frame_id = frame;
    srv.request.target.point.x = x;
    srv.request.target.point.y = y;
    srv.request.target.point.z = z;
    EXPECT_TRUE(reach_.call(srv)) << "~reach did not answer";
    return srv.response;
  }

  // A contact from the step-1 field given.
  Contact::Response contact(double force, double strength, double angle, ros::ServiceClient* client = nullptr)
  {
    Contact srv;
    srv.request.force = force;
    srv.request.from_last_reach = false;
    srv.request.field_strength = strength;
    srv.request.field_angle = angle;
    EXPECT_TRUE((client ? *client : contact_).call(srv)) << "~contact did not answer";
    return srv.response;
  }

  // A contact from the node's last successful reach (the step-1 field of the request is then ignored).
  Contact::Response contactFromLastReach(double force, ros::ServiceClient* client = nullptr, double ignored = 0.0)
  {
    Contact srv;
    srv.request.force = force;
    srv.request.from_last_reach = true;
    srv.request.field_strength = ignored;
    srv.request.field_angle = ignored;
    EXPECT_TRUE((client ? *client : contact_).call(srv)) << "~contact did not answer";
    return srv.response;
  }

  // After a refusal the node must still serve: a reach to a tip the forward solve puts there succeeds.
  void expectStillServing()
  {
    const Predict::Response p = predict(0.03, 2.0);
    ASSERT_TRUE(p.success) << p.message;
    const Reach::Response r = reach(p.tip.x, p.tip.y);
    EXPECT_TRUE(r.success) << r.message;
    EXPECT_EQ(r.status, Reach::Response::OK);
  }

  void expectPath(const nav_msgs::Path& path, const geometry_msgs::Point& tip, double tip_angle)
  {
    ASSERT_EQ(path.poses.size(), rod_->n_elements + 1);
    EXPECT_EQ(path.header.frame_id, "mscr_base");
    EXPECT_EQ(path.poses.front().header.frame_id, "mscr_base");
    EXPECT_NEAR(path.poses.front().pose.position.x, 0.0, kExact);
    EXPECT_NEAR(path.poses.front().pose.position.y, 0.0, kExact);
    EXPECT_NEAR(path.poses.back().pose.position.x, tip.x, kExact);
    EXPECT_NEAR(path.poses.back().pose.position.y, tip.y, kExact);
    // The rod is inextensible: consecutive points are one element length apart.
    for (size_t j = 1; j < path.poses.size(); ++j) {
      const geometry_msgs::Point& a = path.poses[j - 1].pose.position;
      const geometry_msgs::Point& b = path.poses[j].pose.position;
      EXPECT_NEAR(std::hypot(b.x - a.x, b.y - a.y), rod_->ds, 1e-12) << "segment " << j;
    }
    // The clamp holds the rod along +x; the last pose points along the tip's tangent.
    const geometry_msgs::Quaternion& q0 = path.poses.front().pose.orientation;
    EXPECT_NEAR(q0.w, 1.0, kExact);
    EXPECT_NEAR(q0.z, 0.0, kExact);
    const geometry_msgs::Quaternion& q = path.poses.back().pose.orientation;
    EXPECT_NEAR(q.x, 0.0, kExact);
    EXPECT_NEAR(q.y, 0.0, kExact);
    EXPECT_NEAR(std::atan2(2.0 * q.w * q.z, 1.0 - 2.0 * q.z * q.z), std::remainder(tip_angle, 2.0 * M_PI), 1e-9);
  }

  void expectField(const geometry_msgs::Vector3& field, double strength, double angle)
  {
    EXPECT_NEAR(field.x, strength * std::cos(angle), kExact);
    EXPECT_NEAR(field.y, strength * std::sin(angle), kExact);
    EXPECT_EQ(field.z, 0.0);
  }

  ros::NodeHandle nh_;
  ros::ServiceClient reach_, contact_, predict_;
  mscr_design* design_ = nullptr;
  mscr_params params_;
  mscr_rod* rod_ = nullptr;
  mscr_scratch* workspace_ = nullptr;
  mscr_state* step1_ = nullptr;
  mscr_state* step2_ = nullptr;
};

// On a node of its own that is never asked to reach (kNodeWithoutReach), so that the case holds in any order.
TEST_F(PlannerServices, ContactBeforeAnyReachIsRefused)
{
  ASSERT_TRUE(ros::service::waitForService(std::string(kNodeWithoutReach) + "/contact", ros::Duration(60.0)));
  ros::ServiceClient fresh = nh_.serviceClient<Contact>(std::string(kNodeWithoutReach) + "/contact");
  Contact::Response c = contactFromLastReach(0.2, &fresh);
  EXPECT_FALSE(c.success);
  EXPECT_EQ(c.status, Contact::Response::NO_REACH_STATE) << c.message;
  EXPECT_NE(c.message.find("reach"), std::string::npos) << c.message;
  // It still serves a contact from a step-1 field given (which is not a reach: the next refusal is the same).
  c = contact(0.2, 0.01, 150.0 * M_PI / 180.0, &fresh);
  EXPECT_TRUE(c.success) << c.message;
  c = contactFromLastReach(0.2, &fresh);
  EXPECT_EQ(c.status, Contact::Response::NO_REACH_STATE) << c.message;
}

// The field (0, 0) is an ordinary step-1 field, the straight rod, not "the last reach": pressed along its axis it has
// no answer, and the request is refused as out of the domain of ~contact, whether or not the node has reached before.
TEST_F(PlannerServices, ContactFromTheStraightRodIsRefused)
{
  expectStillServing();  // leaves a successful reach behind, which must not be used
  const Contact::Response c = contact(0.2, 0.0, 0.0);
  EXPECT_FALSE(c.success);
  EXPECT_EQ(c.status, Contact::Response::INVALID_REQUEST) << c.message;
  EXPECT_NE(c.message.find("straight"), std::string::npos) << c.message;
  EXPECT_EQ(c.step1_field_strength, 0.0);
  expectStillServing();
}

TEST_F(PlannerServices, ReachFieldPredictsTheSameTip)
{
  // Targets the forward solve puts the tip on, at several fields and directions.
  const double fields[][2] = {{0.02, 1.0}, {0.045, M_PI - 0.3}, {0.06, -2.0}, {0.01, 0.5}};
  for (const auto& f : fields) {
    const Predict::Response p = predict(f[0], f[1]);
    ASSERT_TRUE(p.success) << p.message;
    const Reach::Response r = reach(p.tip.x, p.tip.y);
    ASSERT_TRUE(r.success) << r.message;
    EXPECT_EQ(r.status, Reach::Response::OK);
    EXPECT_LE(r.field_strength, design_->max_field);
    EXPECT_LE(r.distance, kTipTolerance);
    EXPECT_NEAR(r.tip.x, p.tip.x, kTipTolerance);
    EXPECT_NEAR(r.tip.y, p.tip.y, kTipTolerance);
    expectField(r.field, r.field_strength, r.field_angle);
    expectPath(r.centerline, r.tip, r.tip_angle);
    // The field it answers, applied from zero, puts the tip on the target.
    const Predict::Response back = predict(r.field_strength, r.field_angle);
    ASSERT_TRUE(back.success) << back.message;
    EXPECT_NEAR(back.tip.x, p.tip.x, kTipTolerance);
    EXPECT_NEAR(back.tip.y, p.tip.y, kTipTolerance);
    EXPECT_NEAR(back.tip_angle, r.tip_angle, 1e-9);
  }
}

TEST_F(PlannerServices, PredictPathAndLatchedTopic)
{
  const Predict::Response p = predict(0.045, M_PI);
  ASSERT_TRUE(p.success) << p.message;
  EXPECT_EQ(p.status, Predict::Response::OK);
  expectField(p.field, 0.045, M_PI);
  expectPath(p.centerline, p.tip, p.tip_angle);
  // Against the core: the same step-1 solve here gives the same tip.
  ASSERT_EQ(mscr_shape_solve(rod_, 0.045, M_PI, &params_, workspace_, step1_), MSCR_OK);
  EXPECT_NEAR(p.tip.x, step1_->tip_x, kExact);
  EXPECT_NEAR(p.tip.y, step1_->tip_y, kExact);
  EXPECT_EQ(p.stable, step1_->stable != 0);

  // A late subscriber gets the last shape on the latched ~centerline.
  nav_msgs::PathConstPtr latched =
      ros::topic::waitForMessage<nav_msgs::Path>("/mscr_planner/centerline", nh_, ros::Duration(10.0));
  ASSERT_TRUE(latched != nullptr);
  expectPath(*latched, p.tip, p.tip_angle);
}

TEST_F(PlannerServices, ContactForceMatchesTheCore)
{
  // A weak field bends the rod little, leaving field to press with: 0.2 N is within reach of max_field from here.
  const Predict::Response p = predict(0.01, 150.0 * M_PI / 180.0);
  ASSERT_TRUE(p.success) << p.message;
  const Reach::Response r = reach(p.tip.x, p.tip.y);
  ASSERT_TRUE(r.success) << r.message;

  const double wanted = 0.2;  // [N]
  const Contact::Response c = contactFromLastReach(wanted);
  ASSERT_TRUE(c.success) << c.message;
  EXPECT_EQ(c.status, Contact::Response::OK);
  EXPECT_NEAR(c.force, wanted, kForceTolerance);
  EXPECT_NEAR(std::hypot(c.contact_force.x, c.contact_force.y), c.force, kExact);
  EXPECT_NEAR(c.step1_field_strength, r.field_strength, kExact);
  EXPECT_NEAR(c.field_angle, r.field_angle, kExact);
  EXPECT_GE(c.field_strength, r.field_strength);
  EXPECT_LE(c.field_strength, design_->max_field);
  expectField(c.field, c.field_strength, c.field_angle);
  // The tip stays pinned where the reach put it.
  EXPECT_NEAR(c.tip.x, r.tip.x, kExact);
  EXPECT_NEAR(c.tip.y, r.tip.y, kExact);
  ASSERT_EQ(c.centerline.poses.size(), rod_->n_elements + 1);
  EXPECT_NEAR(c.centerline.poses.back().pose.position.x, r.tip.x, kTipTolerance);
  EXPECT_NEAR(c.centerline.poses.back().pose.position.y, r.tip.y, kTipTolerance);

  // The core, called here at the returned B1 and B2, gives the same force.
  ASSERT_EQ(mscr_shape_solve(rod_, r.field_strength, r.field_angle, &params_, workspace_, step1_), MSCR_OK);
  ASSERT_EQ(mscr_contact_solve(rod_, step1_, c.field_strength, &params_, workspace_, step2_), MSCR_OK);
  EXPECT_NEAR(mscr_contact_force(step2_), wanted, kForceTolerance);
  EXPECT_NEAR(step2_->force_x, c.contact_force.x, kForceTolerance);
  EXPECT_NEAR(step2_->force_y, c.contact_force.y, kForceTolerance);

  // With from_last_reach the field given is ignored; giving the step-1 field explicitly is the same request.
  const Contact::Response ignoring = contactFromLastReach(wanted, nullptr, std::nan(""));
  ASSERT_TRUE(ignoring.success) << ignoring.message;
  EXPECT_EQ(ignoring.field_strength, c.field_strength);
  const Contact::Response same = contact(wanted, r.field_strength, r.field_angle);
  ASSERT_TRUE(same.success) << same.message;
  EXPECT_NEAR(same.field_strength, c.field_strength, 1e-9);

  // The field controller is told the step-2 field.
  FieldCommand::ConstPtr command =
      ros::topic::waitForMessage<FieldCommand>("/mscr_planner/field_command", nh_, ros::Duration(10.0));
  ASSERT_TRUE(command != nullptr);
  EXPECT_EQ(command->header.frame_id, "mscr_base");
  EXPECT_NEAR(command->strength, same.field_strength, kExact);
  EXPECT_NEAR(command->angle, same.field_angle, kExact);
  expectField(command->field, command->strength, command->angle);
}

TEST_F(PlannerServices, BadReachRequestsAreRefused)
{
  Reach::Response r = reach(std::nan(""), 0.01);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, Reach::Response::INVALID_REQUEST) << r.message;
  expectStillServing();

  r = reach(0.01, INFINITY);
  EXPECT_EQ(r.status, Reach::Response::INVALID_REQUEST) << r.message;
  expectStillServing();

  r = reach(0.01, 0.02, std::nan(""));
  EXPECT_EQ(r.status, Reach::Response::INVALID_REQUEST) << r.message;
  expectStillServing();

  // A frame that tf does not know: refused after ~transform_timeout, with the reason.
  const ros::WallTime asked = ros::WallTime::now();
  r = reach(0.01, 0.02, 0.0, "no_such_frame");
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, Reach::Response::TRANSFORM_FAILED) << r.message;
  EXPECT_NE(r.message.find("no_such_frame"), std::string::npos) << r.message;
  EXPECT_LT((ros::WallTime::now() - asked).toSec(), 5.0);
  expectStillServing();

  // The rod is design_->material.length long: a target farther than that from the clamp cannot be reached.
  const double far = 2.0 * design_->material.length;
  r = reach(far, 0.0);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, Reach::Response::UNREACHABLE) << r.message;
  EXPECT_GE(r.distance, far - design_->material.length - kTipTolerance);
  EXPECT_LE(std::hypot(r.tip.x, r.tip.y), design_->material.length + kTipTolerance);
  EXPECT_TRUE(r.centerline.poses.empty());
  expectStillServing();

}

TEST_F(PlannerServices, BadContactRequestsAreRefused)
{
  expectStillServing();  // leaves a successful reach behind
  const double below = 0.5 * design_->force_min, above = 1.5 * design_->force_max;
  for (double force : {below, above, 0.0, -0.2}) {
    const Contact::Response c = contactFromLastReach(force);
    EXPECT_FALSE(c.success);
    EXPECT_EQ(c.status, Contact::Response::FORCE_OUT_OF_BAND) << force << " N: " << c.message;
    expectStillServing();
  }

  Contact::Response c = contactFromLastReach(std::nan(""));
  EXPECT_EQ(c.status, Contact::Response::INVALID_REQUEST) << c.message;
  expectStillServing();

  c = contact(0.2, 1.5 * design_->max_field, M_PI);
  EXPECT_EQ(c.status, Contact::Response::FIELD_LIMIT) << c.message;
  expectStillServing();

  c = contact(0.2, -0.01, M_PI);
  EXPECT_EQ(c.status, Contact::Response::INVALID_REQUEST) << c.message;
  expectStillServing();

  // Starting a few mT below max_field leaves too little field to press with the largest force of the band; the
  // answer carries the largest force available, which the core confirms at max_field.
  const double b1 = design_->max_field - 0.002;
  c = contact(design_->force_max, b1, M_PI - 0.5);
  EXPECT_FALSE(c.success);
  ASSERT_EQ(c.status, Contact::Response::FORCE_UNATTAINABLE) << c.message;
  EXPECT_LT(c.force, design_->force_max);
  EXPECT_GE(c.force, 0.0);
  EXPECT_LE(c.field_strength, design_->max_field);
  EXPECT_NE(c.message.find("largest"), std::string::npos) << c.message;
  ASSERT_EQ(mscr_shape_solve(rod_, b1, M_PI - 0.5, &params_, workspace_, step1_), MSCR_OK);
  ASSERT_EQ(mscr_contact_solve(rod_, step1_, c.field_strength, &params_, workspace_, step2_), MSCR_OK);
  EXPECT_NEAR(mscr_contact_force(step2_), c.force, kForceTolerance);
  expectStillServing();
}

TEST_F(PlannerServices, BadPredictRequestsAreRefused)
{
  Predict::Response p = predict(INFINITY, 0.0);
  EXPECT_FALSE(p.success);
  EXPECT_EQ(p.status, Predict::Response::INVALID_REQUEST) << p.message;
  expectStillServing();

  p = predict(0.01, std::nan(""));
  EXPECT_EQ(p.status, Predict::Response::INVALID_REQUEST) << p.message;
  expectStillServing();

  p = predict(-0.01, 0.0);
  EXPECT_EQ(p.status, Predict::Response::INVALID_REQUEST) << p.message;
  expectStillServing();

  p = predict(design_->max_field + 1e-6, 1.0);
  EXPECT_FALSE(p.success);
  EXPECT_EQ(p.status, Predict::Response::FIELD_LIMIT) << p.message;
  EXPECT_TRUE(p.centerline.poses.empty());
  expectStillServing();

  // max_field itself is allowed.
  p = predict(design_->max_field, 1.0);
  EXPECT_TRUE(p.success) << p.message;
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_planner_services");
  gsl_set_error_handler_off();
  if (argc < 2) {
    fprintf(stderr, "usage: test_planner_services DESIGN_FILE\n");
    return 2;
  }
  g_design_file = argv[1];
  return RUN_ALL_TESTS();
}
