// The simulated catheter of mscr_sim_node without ROS (no master): the model's scaling laws against independent
// solves of the unscaled rod and the small-deflection closed form, the field offset, the snap of the direct turn
// through the rod's axis against the safe plan of the same turn, the landing rule, the refusals, and the tracker's
// noise and delay.
#include <cmath>
#include <string>
#include <vector>

#include <gsl/gsl_errno.h>
#include <gtest/gtest.h>

#include "measurement.h"
#include "mscr/mscr_design.h"
#include "mscr/mscr_equilibria.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_state.h"
#include "sim_catheter.h"

using mscr_sim::DelayLine;
using mscr_sim::SimCatheter;
using mscr_sim::SimModel;
using mscr_sim::SnapEvent;
using mscr_sim::TipNoise;

namespace
{

const double kPi = 3.14159265358979323846;
const double kDeg = kPi / 180.0;
const double kField = 0.05;              // [T] the turn of the README's `mscr path` example
const double kArrivalTolerance = 20e-6;  // [m] the path planner's arrival check
// [m] Two solves of one equilibrium (the follower's continuation, a fresh ramp) agree to Newton's tolerance; the
// scaled products b AM / EI differ from the unscaled ones by rounding only.
const double kSameState = 1e-9;

double distance(const double a[3], const double b[3])
{
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

class Sim : public ::testing::Test
{
protected:
  void SetUp() override
  {
    char why[256] = "";
    ASSERT_EQ(mscr_design_load(MSCR_DEFAULT_DESIGN, &design_, why, sizeof why), MSCR_OK) << why;
    mscr_params_default(&params_);
    params_.elements = design_->elements;
    params_.scheme = mscr_design_scheme(design_, MSCR_SCHEME_NAVIGATION);  // the node's choice
    params_.max_field = design_->max_field;
    ASSERT_EQ(
        mscr_rod_from_design(&design_->material, design_->phi, design_->n_voxels, &params_, &rod_, why, sizeof why),
        MSCR_OK)
        << why;
    // A uniform rod of the same material: every element 0.2 of particles.
    const std::vector<double> uniform(design_->n_voxels, 0.2);
    ASSERT_EQ(mscr_rod_from_design(&design_->material, uniform.data(), uniform.size(), &params_, &uniform_, why,
                                   sizeof why),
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
    mscr_rod_free(uniform_);
    mscr_rod_free(rod_);
    mscr_design_free(design_);
  }

  SimCatheter sim(const mscr_rod* rod, const SimModel& model = SimModel()) const
  {
    return SimCatheter(*rod, spec_, params_, model, 0.0, 0.02, design_->max_field);
  }
  // [m] The tip of the unscaled rod's ramp state at field [T], field_angle [rad] (in the x-y plane).
  void rampTip(const mscr_rod* rod, double field, double field_angle, double tip[3])
  {
    tip[0] = tip[1] = tip[2] = NAN;  // what a failed solve leaves
    mscr_params p = params_;
    p.max_field = 1.0;  // the scaled fields of the laws may pass the design's limit
    ASSERT_EQ(mscr_shape_solve(rod, field, field_angle, &p, scratch_, state_), MSCR_OK);
    tip[0] = state_->tip_x;
    tip[1] = state_->tip_y;
    tip[2] = 0.0;
  }
  static void commandPolar(SimCatheter& c, double field, double angle, std::vector<SnapEvent>* snaps)
  {
    double b[3];
    mscr_space_field_vector(field, angle, 0.0, b);
    ASSERT_EQ(c.command(b, 0.0, snaps), "");
  }

  mscr_design* design_ = nullptr;
  mscr_params params_;
  mscr_rod* rod_ = nullptr;
  mscr_rod* uniform_ = nullptr;
  mscr_path_spec spec_;
  mscr_scratch* scratch_ = nullptr;
  mscr_state* state_ = nullptr;
};

TEST_F(Sim, ScalingMultipliesEveryStiffnessAndMomentAndDividesTheCompliance)
{
  mscr_rod* scaled = mscr_rod_clone(rod_);
  ASSERT_TRUE(scaled);
  mscr_shaft shaft = spec_.shaft;
  mscr_sim::scaleRodModel(scaled, &shaft, 1.2, 0.9);
  EXPECT_EQ(shaft.shear_modulus, 1.2 * spec_.shaft.shear_modulus);
  EXPECT_EQ(shaft.diameter, spec_.shaft.diameter);
  size_t rigid = 0;
  for (size_t i = 0; i < rod_->n_elements; ++i) {
    EXPECT_EQ(scaled->stiffness[i], 1.2 * rod_->stiffness[i]) << i;
    EXPECT_EQ(scaled->bending[i], 1.2 * rod_->bending[i]) << i;
    EXPECT_EQ(scaled->compliance[i], rod_->compliance[i] / 1.2) << i;
    EXPECT_EQ(scaled->moment[i], 0.9 * rod_->moment[i]) << i;
    EXPECT_EQ(scaled->rigid[i], rod_->rigid[i]) << i;
    if (rod_->rigid[i]) {
      ++rigid;
      EXPECT_TRUE(std::isinf(scaled->bending[i]));
      EXPECT_EQ(scaled->compliance[i], 0.0);
    } else {
      // The compliance's definition, l_i ds / bending[i], holds for the scaled joint.
      EXPECT_NEAR(scaled->compliance[i], rod_->ds * rod_->ds / scaled->bending[i], 1e-15 * scaled->compliance[i]);
    }
  }
  EXPECT_GT(rigid, 0u);  // the default design has rigid magnets: the rule for them was exercised
  mscr_rod_free(scaled);
}

TEST_F(Sim, MagnetizationScaledAtAFieldIsTheUnscaledRodAtTheScaledField)
{
  for (const double s : {0.9, 1.25}) {
    for (const double angle : {60.0 * kDeg, 150.0 * kDeg}) {
      SimModel model;
      model.magnetization_scale = s;
      SimCatheter c = sim(uniform_, model);
      std::vector<SnapEvent> snaps;
      commandPolar(c, 0.03, angle, &snaps);
      EXPECT_TRUE(snaps.empty());
      double expected[3];
      rampTip(uniform_, s * 0.03, angle, expected);
      EXPECT_LT(distance(c.tip(), expected), kSameState) << "s " << s << ", angle " << angle;
    }
  }
}

TEST_F(Sim, StiffnessScaledAtAScaledFieldIsTheUnscaledRodAtTheField)
{
  for (const double s : {0.8, 1.2}) {
    for (const double angle : {60.0 * kDeg, 150.0 * kDeg}) {
      SimModel model;
      model.stiffness_scale = s;
      SimCatheter c = sim(uniform_, model);
      std::vector<SnapEvent> snaps;
      commandPolar(c, s * 0.03, angle, &snaps);
      EXPECT_TRUE(snaps.empty());
      double expected[3];
      rampTip(uniform_, 0.03, angle, expected);
      EXPECT_LT(distance(c.tip(), expected), kSameState) << "s " << s << ", angle " << angle;
    }
  }
}

TEST_F(Sim, BothScalesAgainstTheSmallDeflectionClosedForm)
{
  // A small field across the uniform rod (psi = 90 deg): EI theta'' = -AM B, the tip deflected by AM B L^3 / (3 EI).
  // The neglected terms are of relative order theta_tip^2 (theta_tip = AM B L^2 / (2 EI), about 0.01 here) and the
  // discretisation's 1/K^2; 2e-3 of the deflection bounds both.
  const double b = 1e-4, ei = uniform_->stiffness[0], am = uniform_->moment[0], length = uniform_->length;
  for (const double ks : {0.8, 1.0, 1.2}) {
    for (const double ms : {0.9, 1.0, 1.1}) {
      SimModel model;
      model.stiffness_scale = ks;
      model.magnetization_scale = ms;
      SimCatheter c = sim(uniform_, model);
      std::vector<SnapEvent> snaps;
      commandPolar(c, b, 90.0 * kDeg, &snaps);
      const double deflection = ms * am * b * length * length * length / (3.0 * ks * ei);
      EXPECT_NEAR(c.tip()[1], deflection, 2e-3 * deflection) << "stiffness " << ks << ", magnetization " << ms;
      EXPECT_LT(std::fabs(ms * am * b * length * length / (2.0 * ks * ei)), 0.02);
    }
  }
}

TEST_F(Sim, TheFieldOffsetIsAddedToEveryCommand)
{
  SimModel model;
  model.field_offset[0] = 0.001;
  model.field_offset[1] = -0.002;
  model.field_offset[2] = 0.0005;
  SimCatheter offset = sim(rod_, model), plain = sim(rod_);
  std::vector<SnapEvent> snaps;
  const double b[3] = {-0.02, 0.03, 0.0};
  const double applied[3] = {b[0] + model.field_offset[0], b[1] + model.field_offset[1], b[2] + model.field_offset[2]};
  ASSERT_EQ(offset.command(b, 0.0, &snaps), "");
  ASSERT_EQ(plain.command(applied, 0.0, &snaps), "");
  EXPECT_TRUE(snaps.empty());
  EXPECT_LT(distance(offset.tip(), plain.tip()), 1e-15);
  double back[3];
  mscr_space_field_vector(offset.state().at.field, offset.state().at.field_angle, offset.state().at.azimuth, back);
  EXPECT_LT(distance(back, applied), 1e-15);
  EXPECT_GT(std::fabs(offset.tip()[2]), 1e-5);  // the offset's z took the rod out of the x-y plane
}

TEST_F(Sim, TheDirectTurnThroughTheAxisSnapsAndLandsOnTheGoalsStableState)
{
  SimCatheter c = sim(rod_);
  std::vector<SnapEvent> snaps;
  commandPolar(c, kField, 150.0 * kDeg, &snaps);
  ASSERT_TRUE(snaps.empty());
  // The direct route commanded in 20 steps: the field vector interpolated from 150 deg to -150 deg, through the axis.
  double from[3], to[3];
  mscr_space_field_vector(kField, 150.0 * kDeg, 0.0, from);
  mscr_space_field_vector(kField, -150.0 * kDeg, 0.0, to);
  const int steps = 20;
  for (int i = 1; i <= steps; ++i) {
    const double u = double(i) / steps;
    const double b[3] = {from[0] + u * (to[0] - from[0]), from[1] + u * (to[1] - from[1]), 0.0};
    ASSERT_EQ(c.command(b, 0.0, &snaps), "") << "step " << i;
  }
  ASSERT_EQ(snaps.size(), 1u);
  EXPECT_EQ(c.snapCount(), 1u);
  const SnapEvent& snap = snaps[0];
  EXPECT_EQ(snap.kind, MSCR_SNAP_OUT_OF_PLANE);
  EXPECT_FALSE(snap.ramp_fallback);
  // Where the field crosses the axis, within 1 deg.
  EXPECT_LT(std::fabs(std::atan2(snap.field_vector[1], -snap.field_vector[0])), 1.0 * kDeg);
  // Bent up before (the tip above the axis), landed below it: the state swung half a turn about the axis.
  EXPECT_GT(snap.tip_before[1], 0.005);
  EXPECT_LT(snap.tip_after[1], -0.005);
  // It ends in the goal field's ramp state, which is stable in 3-D.
  double goal[3];
  rampTip(rod_, kField, -150.0 * kDeg, goal);
  EXPECT_TRUE(state_->stable_in_plane && state_->stable_out_of_plane == 1);
  EXPECT_LT(distance(c.tip(), goal), kArrivalTolerance);
  EXPECT_NEAR(c.shape().tip_angle, c.state().tip_angle, 1e-12);
  EXPECT_TRUE(c.shape().stable_in_plane && c.shape().stable_out_of_plane == 1);
}

TEST_F(Sim, TheScaledRodBucklesAtEulersFieldOfItsScaledModel)
{
  // The field raised along -x in steps of 0.5 mT: the straight uniform rod loses its stability in the plane (a fold
  // of the follower's kind) at pi^2/4 EI / (A M L^2) of the scaled EI and A M, and buckles upward (ties go to the ramp
  // state, which the core buckles upward at psi = pi). The second-order scheme's K = 100 is within 1e-4 of the
  // continuum's field, and the bisection within 1e-5 of a step.
  const double ks = 1.2, ms = 0.9, ei = ks * uniform_->stiffness[0], am = ms * uniform_->moment[0];
  const double euler = kPi * kPi / 4.0 * ei / (am * uniform_->length * uniform_->length);
  ASSERT_LT(euler, 0.9 * design_->max_field);
  SimModel model;
  model.stiffness_scale = ks;
  model.magnetization_scale = ms;
  SimCatheter c = sim(uniform_, model);
  std::vector<SnapEvent> snaps;
  for (double b = 0.0005; b < euler + 0.002; b += 0.0005) {
    const double field[3] = {-b, 0.0, 0.0};
    ASSERT_EQ(c.command(field, 0.0, &snaps), "") << b;
  }
  ASSERT_EQ(snaps.size(), 1u);
  EXPECT_EQ(snaps[0].kind, MSCR_SNAP_FOLD);
  EXPECT_NEAR(-snaps[0].field_vector[0], euler, 1e-3 * euler);
  EXPECT_EQ(snaps[0].tip_before[1], 0.0);
  EXPECT_GT(snaps[0].tip_angle_after, 0.0);
  EXPECT_GT(c.tip()[1], 0.0);
  EXPECT_TRUE(c.shape().stable_in_plane && c.shape().stable_out_of_plane == 1);
}

TEST_F(Sim, TheSafePlanOfTheSameTurnDoesNotSnap)
{
  mscr_path_start start;
  start.at.field = kField;
  start.at.field_angle = 150.0 * kDeg;
  start.at.azimuth = 0.0;
  start.at.advance = 0.0;
  start.tip_angle = NAN;
  mscr_path_goal goal{};
  goal.by_target = 0;
  goal.at = start.at;
  goal.at.field_angle = -150.0 * kDeg;
  mscr_path_plan* plan = nullptr;
  char why[512] = "";
  ASSERT_EQ(mscr_path_plan_compute(rod_, &start, &goal, MSCR_ROUTE_AUTO, &spec_, &params_, &plan, why, sizeof why),
            MSCR_OK)
      << why;
  ASSERT_TRUE(plan->safe);
  SimCatheter c = sim(rod_);
  std::vector<SnapEvent> snaps;
  commandPolar(c, kField, 150.0 * kDeg, &snaps);
  for (size_t i = 0; i < plan->track->n_waypoints; ++i)
    ASSERT_EQ(c.command(plan->track->waypoints[i].field_vector, plan->track->waypoints[i].at.advance, &snaps), "")
        << "waypoint " << i;
  EXPECT_TRUE(snaps.empty());
  EXPECT_EQ(c.snapCount(), 0u);
  EXPECT_LT(distance(c.tip(), plan->arrival_tip), kArrivalTolerance);
  EXPECT_LT(distance(c.tip(), plan->goal_tip), kArrivalTolerance);
  mscr_path_plan_free(plan);
}

TEST(Landing, TheRuleOnATableOfEquilibria)
{
  // tip angle, stable in the plane, out of it, ramp
  auto eq = [](double t, int in, int out, int ramp) {
    mscr_equilibrium e{};
    e.tip_angle = t;
    e.stable_in_plane = in;
    e.stable_out_of_plane = out;
    e.ramp = ramp;
    return e;
  };
  const std::vector<mscr_equilibrium> table = {eq(-2.6, 1, 1, 1), eq(-1.0, 0, 1, 0), eq(0.5, 1, 1, 0),
                                               eq(2.5, 1, 0, 0), eq(3.5, 1, 1, 0)};
  const size_t n = table.size();
  // Out of the plane: the mirror of 2.5 is -2.5, nearest -2.6 (the state at 2.5 itself is unstable out of the plane).
  EXPECT_EQ(mscr_sim::landingIndex(table.data(), n, MSCR_SNAP_OUT_OF_PLANE, 2.5, 1.0), 0u);
  // A fold moving up from 1.2: the nearest stable one beyond it is 3.5, although 0.5 is nearer.
  EXPECT_EQ(mscr_sim::landingIndex(table.data(), n, MSCR_SNAP_FOLD, 1.2, 1.0), 4u);
  // Moving down from 1.2: 0.5. Direction unknown: the nearest, 0.5.
  EXPECT_EQ(mscr_sim::landingIndex(table.data(), n, MSCR_SNAP_FOLD, 1.2, -1.0), 2u);
  EXPECT_EQ(mscr_sim::landingIndex(table.data(), n, MSCR_SNAP_FOLD, 1.2, 0.0), 2u);
  // Nothing stable beyond 3.6 going up: the nearest of all, 3.5.
  EXPECT_EQ(mscr_sim::landingIndex(table.data(), n, MSCR_SNAP_FOLD, 3.6, 1.0), 4u);
  // A tie goes to the ramp state.
  const std::vector<mscr_equilibrium> tie = {eq(-1.0, 1, 1, 0), eq(1.0, 1, 1, 1)};
  EXPECT_EQ(mscr_sim::landingIndex(tie.data(), 2, MSCR_SNAP_FOLD, 0.0, 0.0), 1u);
  // Nothing stable in 3-D: n.
  const std::vector<mscr_equilibrium> none = {eq(-1.0, 0, 1, 1), eq(1.0, 1, 0, 0)};
  EXPECT_EQ(mscr_sim::landingIndex(none.data(), 2, MSCR_SNAP_OUT_OF_PLANE, 1.0, 0.0), 2u);
}

TEST_F(Sim, StartsStraightAndRefusesBadCommandsKeepingItsState)
{
  SimCatheter c = sim(rod_);
  EXPECT_NEAR(c.tip()[0], rod_->length, 1e-15);
  EXPECT_EQ(c.tip()[1], 0.0);
  std::vector<SnapEvent> snaps;
  commandPolar(c, 0.02, 90.0 * kDeg, &snaps);
  const double tip[3] = {c.tip()[0], c.tip()[1], c.tip()[2]};
  const double nan_field[3] = {NAN, 0.0, 0.0}, strong[3] = {0.0, 0.081, 0.0}, fine[3] = {0.0, 0.03, 0.0};
  EXPECT_NE(c.command(nan_field, 0.0, &snaps).find("finite"), std::string::npos);
  EXPECT_NE(c.command(strong, 0.0, &snaps).find("above"), std::string::npos);
  EXPECT_NE(c.command(fine, 0.03, &snaps).find("range"), std::string::npos);
  EXPECT_NE(c.command(fine, -0.001, &snaps).find("range"), std::string::npos);
  EXPECT_EQ(distance(c.tip(), tip), 0.0);
  EXPECT_TRUE(snaps.empty());
  // An advance within the range moves the tip out along x by it, at no field.
  const double zero[3] = {0.0, 0.0, 0.0};
  ASSERT_EQ(c.command(zero, 0.01, &snaps), "");
  EXPECT_NEAR(c.tip()[0], rod_->length + 0.01, 1e-12);
}

TEST(TipNoise, ItsStatisticsAndItsSeed)
{
  const double sigma = 1e-4;
  const int n = 20000;
  TipNoise noise(sigma, 7);
  double sum = 0.0, squares = 0.0;
  std::vector<double> first;
  for (int i = 0; i < n; ++i) {
    double tip[3] = {0.01, 0.02, 0.0};
    noise.add(tip);
    const double d[3] = {tip[0] - 0.01, tip[1] - 0.02, tip[2]};
    for (double x : d) {
      sum += x;
      squares += x * x;
    }
    if (i < 10) first.push_back(d[0]);
  }
  const double m = 3.0 * n, mean = sum / m, sd = std::sqrt(squares / m - mean * mean);
  // The mean's standard error is sigma / sqrt(m), the sample deviation's sigma / sqrt(2 m): 5 of each.
  EXPECT_LT(std::fabs(mean), 5.0 * sigma / std::sqrt(m));
  EXPECT_LT(std::fabs(sd - sigma), 5.0 * sigma / std::sqrt(2.0 * m));
  // The same seed repeats the sequence; another seed does not.
  TipNoise again(sigma, 7), other(sigma, 8);
  for (int i = 0; i < 10; ++i) {
    double a[3] = {0.01, 0.02, 0.0}, b[3] = {0.01, 0.02, 0.0};
    again.add(a);
    other.add(b);
    EXPECT_EQ(a[0] - 0.01, first[i]);
    EXPECT_NE(b[0] - 0.01, first[i]);
  }
  TipNoise none(0.0, 7);
  double tip[3] = {0.01, 0.02, 0.0};
  none.add(tip);
  EXPECT_EQ(tip[0], 0.01);
  EXPECT_EQ(tip[1], 0.02);
  EXPECT_EQ(tip[2], 0.0);
}

TEST(DelayLine, AStateIsMeasuredLatencyAfterItBegan)
{
  DelayLine<int> line(0.5);
  EXPECT_EQ(line.due(10.0), nullptr);
  line.push(0.0, 1);
  line.push(1.0, 2);
  EXPECT_EQ(line.due(0.4), nullptr);
  ASSERT_NE(line.due(0.5), nullptr);
  EXPECT_EQ(*line.due(0.5), 1);
  EXPECT_EQ(*line.due(1.49), 1);
  EXPECT_EQ(*line.due(1.5), 2);
  EXPECT_EQ(line.dueTime(), 1.0);
  EXPECT_EQ(line.size(), 1u);  // the older state was dropped
  DelayLine<int> none(0.0);
  none.push(3.0, 5);
  EXPECT_EQ(*none.due(3.0), 5);
}

}  // namespace

int main(int argc, char** argv)
{
  gsl_set_error_handler_off();  // the core reports GSL failures as statuses
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
