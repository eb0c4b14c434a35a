// The node's current-state tracker without ROS (no master): where it starts, the states the field controller reports
// (followed continuously, or taken as the ramp state after a snap), what it refuses, and the direct move it judges,
// against the core's own solves of the same states.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "mscr/mscr_design.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_state.h"
#include "state_tracker.h"

using mscr_planner::StateTracker;
using mscr_planner::pathPoint;

namespace
{

const double kPi = 3.14159265358979323846;
const double kDeg = kPi / 180.0;
const double kField = 0.05;  // [T]

class Tracker : public ::testing::Test
{
protected:
  void SetUp() override
  {
    char why[256] = "";
    ASSERT_EQ(mscr_design_load(MSCR_DEFAULT_DESIGN, &design_, why, sizeof why), MSCR_OK) << why;
    mscr_params_default(&params_);
    params_.elements = design_->elements;
    params_.max_field = design_->max_field;
    ASSERT_EQ(
        mscr_rod_from_design(&design_->material, design_->phi, design_->n_voxels, &params_, &rod_, why, sizeof why),
        MSCR_OK)
        << why;
    mscr_path_spec_default(&spec_, &design_->material);
    mscr_design_shaft(design_, &spec_.shaft);
    scratch_ = mscr_scratch_alloc(rod_->n_elements);
    state_ = mscr_state_alloc(rod_->n_elements);
    ASSERT_TRUE(scratch_ && state_);
  }
  void TearDown() override
  {
    mscr_state_free(state_);
    mscr_scratch_free(scratch_);
    mscr_rod_free(rod_);
    mscr_design_free(design_);
  }

  StateTracker tracker(double advance_min = 0.0, double advance_max = 0.02) const
  {
    return StateTracker(rod_, spec_, params_, advance_min, advance_max, design_->max_field);
  }
  // The field vector of strength at psi in the bending plane of azimuth.
  static void field(double strength, double psi, double azimuth, double b[3])
  {
    mscr_space_field_vector(strength, psi, azimuth, b);
  }
  // The tip angle of the ramp state of a field in the plane, solved here.
  double rampTipAngle(double strength, double psi)
  {
    EXPECT_EQ(mscr_shape_solve(rod_, strength, psi, &params_, scratch_, state_), MSCR_OK);
    return state_->tip_angle;
  }

  mscr_design* design_ = nullptr;
  mscr_params params_;
  mscr_rod* rod_ = nullptr;
  mscr_path_spec spec_;
  mscr_scratch* scratch_ = nullptr;
  mscr_state* state_ = nullptr;
};

TEST_F(Tracker, StartsStraightAtTheFirstAdvance)
{
  const StateTracker t = tracker(0.004, 0.02);
  EXPECT_EQ(t.current().field, 0.0);
  EXPECT_EQ(t.current().advance, 0.004);
  EXPECT_TRUE(std::isnan(t.tipAngle()));
  EXPECT_EQ(t.start().at.advance, 0.004);
}

// From the straight rod at zero field, the straight line to a field keeps its direction and raises its strength: the
// state followed there is the ramp state, whose tip angle the core gives.
TEST_F(Tracker, AppliedFieldIsFollowedFromTheLastState)
{
  StateTracker t = tracker();
  double b[3];
  field(0.03, 100 * kDeg, 0.0, b);
  std::string warning;
  EXPECT_EQ(t.apply(b, 0.0, &warning), "");
  EXPECT_EQ(warning, "");
  EXPECT_NEAR(t.current().field, 0.03, 1e-15);
  EXPECT_NEAR(t.current().field_angle, 100 * kDeg, 1e-12);
  EXPECT_NEAR(std::remainder(t.tipAngle() - rampTipAngle(0.03, 100 * kDeg), 2 * kPi), 0.0, 1e-6);
}

// Across the rod's axis the followed state snaps: the tracker cannot tell where the rod went and takes the ramp state.
TEST_F(Tracker, SnapLeavesTheRampState)
{
  StateTracker t = tracker();
  double b[3];
  std::string warning;
  field(kField, 150 * kDeg, 0.0, b);
  ASSERT_EQ(t.apply(b, 0.0, &warning), "");
  EXPECT_EQ(warning, "");
  field(kField, -150 * kDeg, 0.0, b);
  ASSERT_EQ(t.apply(b, 0.0, &warning), "");
  EXPECT_NE(warning.find("snapped"), std::string::npos) << warning;
  EXPECT_TRUE(std::isnan(t.tipAngle()));
  EXPECT_NEAR(t.current().field, kField, 1e-15);
}

TEST_F(Tracker, BadReportsAreRefusedAndTheStateKept)
{
  StateTracker t = tracker();
  double b[3];
  std::string warning;
  field(0.03, 100 * kDeg, 0.0, b);
  ASSERT_EQ(t.apply(b, 0.0, &warning), "");
  const mscr_path_point before = t.current();
  const double tip_before = t.tipAngle();
  const double nan_field[3] = {NAN, 0.0, 0.0};
  EXPECT_NE(t.apply(nan_field, 0.0, &warning).find("finite"), std::string::npos);
  const double strong[3] = {0.0, 2.0 * design_->max_field, 0.0};
  EXPECT_NE(t.apply(strong, 0.0, &warning).find("max_field"), std::string::npos);
  EXPECT_NE(t.apply(b, 0.03, &warning).find("outside the node's range"), std::string::npos);
  EXPECT_NE(t.apply(b, NAN, &warning).find("finite"), std::string::npos);
  EXPECT_EQ(t.current().field, before.field);
  EXPECT_EQ(t.current().field_angle, before.field_angle);
  EXPECT_EQ(t.current().advance, before.advance);
  EXPECT_EQ(t.tipAngle(), tip_before);
}

TEST_F(Tracker, ArriveSetsTheState)
{
  StateTracker t = tracker();
  t.arrive(pathPoint(0.02, 1.0, 0.5, 0.01), 0.7);
  EXPECT_EQ(t.current().field, 0.02);
  EXPECT_EQ(t.current().field_angle, 1.0);
  EXPECT_EQ(t.current().azimuth, 0.5);
  EXPECT_EQ(t.current().advance, 0.01);
  EXPECT_EQ(t.tipAngle(), 0.7);
  EXPECT_EQ(t.start().tip_angle, 0.7);
}

// The commanded state, ~execute's start: zero field at the first advance, then each field applied and each stream's
// end reached; a published plan (arrive) moves only the current state.
TEST_F(Tracker, CommandedStateFollowsAppliedAndReachedNotPlanned)
{
  StateTracker t = tracker(0.004, 0.02);
  EXPECT_EQ(t.commanded().at.field, 0.0);
  EXPECT_EQ(t.commanded().at.advance, 0.004);
  EXPECT_TRUE(std::isnan(t.commanded().tip_angle));
  double b[3];
  field(0.03, 100 * kDeg, 0.0, b);
  std::string warning;
  ASSERT_EQ(t.apply(b, 0.004, &warning), "");
  EXPECT_EQ(t.commanded().at.field, t.current().field);
  EXPECT_EQ(t.commanded().tip_angle, t.tipAngle());
  const mscr_path_start applied = t.commanded();
  t.arrive(pathPoint(0.02, 1.0, 0.5, 0.01), 0.7);
  EXPECT_EQ(t.current().field, 0.02);
  EXPECT_EQ(t.commanded().at.field, applied.at.field);
  EXPECT_EQ(t.commanded().at.field_angle, applied.at.field_angle);
  EXPECT_EQ(t.commanded().tip_angle, applied.tip_angle);
  t.reached(pathPoint(0.025, 1.2, 0.3, 0.008), 0.9);
  EXPECT_EQ(t.commanded().at.field, 0.025);
  EXPECT_EQ(t.commanded().at.advance, 0.008);
  EXPECT_EQ(t.commanded().tip_angle, 0.9);
  EXPECT_EQ(t.current().field, 0.025);
  EXPECT_EQ(t.tipAngle(), 0.9);
}

// The direct move from the rod bent up at 150 deg to the ramp state of -150 deg turns the field through the rod's
// axis and snaps out of the plane; a small step stays safe.
TEST_F(Tracker, DirectMoveThroughTheAxisIsUnsafe)
{
  StateTracker t = tracker();
  double b[3];
  std::string warning, message;
  field(kField, 150 * kDeg, 0.0, b);
  ASSERT_EQ(t.apply(b, 0.0, &warning), "");
  EXPECT_FALSE(t.directMove(pathPoint(kField, -150 * kDeg, 0.0, 0.0), &message));
  EXPECT_NE(message.find("out_of_plane"), std::string::npos) << message;
  EXPECT_TRUE(t.directMove(pathPoint(0.052, 145 * kDeg, 0.0, 0.0), &message)) << message;
  EXPECT_NE(message.find("is safe"), std::string::npos) << message;
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
