// The estimator of the model's mismatch without ROS: its forward model against the scaled rod of the simulator
// (scaleRodModel: only the ratio of the scales matters), its convergence on a catheter 20 % stiffer, 10 % weaker and in
// a field offset by 1 mT (the truth: that rod's own solves), with and without the tracker's noise, its bounds, and
// its refusals.
#include <cmath>
#include <stdexcept>
#include <string>

#include <gsl/gsl_errno.h>
#include <gtest/gtest.h>

#include "measurement.h"
#include "model_estimator.h"
#include "mscr/mscr_catheter.h"
#include "mscr/mscr_design.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "sim_catheter.h"

using mscr_planner::EstimatorSpec;
using mscr_planner::MismatchEstimate;
using mscr_planner::ModelEstimator;

namespace
{

const double kPi = 3.14159265358979323846;
const double kStiffness = 1.2, kMagnetization = 0.9;  // the simulated catheter of the closed loop's figures
const double kOffset[3] = {0.0, 1e-3, 0.0};          // [T]
const double kAdvanceMax = 0.02;                      // [m]

double distance(const double a[3], const double b[3])
{
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

class Estimator : public ::testing::Test
{
protected:
  void SetUp() override
  {
    char why[256] = "";
    ASSERT_EQ(mscr_design_load(MSCR_DEFAULT_DESIGN, &design_, why, sizeof why), MSCR_OK) << why;
    mscr_params_default(&params_);
    params_.elements = design_->elements;
    params_.scheme = MSCR_SCHEME_SECOND_ORDER;
    params_.max_field = design_->max_field;
    ASSERT_EQ(
        mscr_rod_from_design(&design_->material, design_->phi, design_->n_voxels, &params_, &rod_, why, sizeof why),
        MSCR_OK)
        << why;
    mscr_path_spec spec;
    mscr_path_spec_default(&spec, &design_->material);
    mscr_design_shaft(design_, &spec.shaft);
    shaft_ = spec.shaft;
    // The true catheter: the simulator's scaling of the same rod, solved on its own kit.
    mscr_rod* scaled = mscr_rod_clone(rod_);
    ASSERT_TRUE(scaled);
    mscr_shaft scaled_shaft = shaft_;
    mscr_sim::scaleRodModel(scaled, &scaled_shaft, kStiffness, kMagnetization);
    truth_ = mscr_catheter_alloc(scaled, &scaled_shaft, kAdvanceMax);
    mscr_rod_free(scaled);
    ASSERT_TRUE(truth_);
  }
  void TearDown() override
  {
    mscr_catheter_free(truth_);
    mscr_rod_free(rod_);
    mscr_design_free(design_);
  }
  // [m] The true catheter's tip (its ramp state) under the commanded field [T] at advance [m]: the offset added.
  void trueTip(const double field[3], double advance, double tip[3])
  {
    double b[3] = {field[0] + kOffset[0], field[1] + kOffset[1], field[2] + kOffset[2]};
    double strength, angle, azimuth;
    mscr_space_field_of_vector(b, &strength, &angle, &azimuth);
    char why[256] = "";
    ASSERT_EQ(mscr_catheter_set_advance(truth_, advance, why, sizeof why), MSCR_OK) << why;
    mscr_params p = params_;
    p.max_field = 1.0;
    ASSERT_EQ(mscr_shape_solve(truth_->rod, strength, angle, &p, truth_->scratch, truth_->free_state), MSCR_OK);
    mscr_space_from_plane(truth_->free_state->tip_x, truth_->free_state->tip_y, azimuth, tip);
  }
  // The i-th of a spread of commanded fields: strengths 8 to 20 mT, field angles 20 to 120 deg, planes about the axis.
  static void field(int i, double b[3], double* advance)
  {
    const double strength = 0.008 + 0.012 * std::fmod(0.37 * i, 1.0);
    const double angle = (20.0 + 100.0 * std::fmod(0.61 * i + 0.2, 1.0)) * kPi / 180.0;
    const double azimuth = (-60.0 + 120.0 * std::fmod(0.73 * i + 0.5, 1.0)) * kPi / 180.0;
    mscr_space_field_vector(strength, angle, azimuth, b);
    *advance = kAdvanceMax * std::fmod(0.29 * i, 1.0);
  }

  mscr_design* design_ = nullptr;
  mscr_params params_;
  mscr_rod* rod_ = nullptr;
  mscr_shaft shaft_;
  mscr_catheter* truth_ = nullptr;
};

// The header's claim: the catheter of EI s and A M m in a field offset by b0 is the model under r (B + b0), r = m / s.
TEST_F(Estimator, PredictIsTheScaledRodThroughTheRatio)
{
  ModelEstimator estimator(*rod_, shaft_, kAdvanceMax, params_, EstimatorSpec());
  MismatchEstimate e;
  e.ratio = kMagnetization / kStiffness;
  for (int k = 0; k < 3; ++k) e.field_offset[k] = kOffset[k];
  for (int i = 0; i < 6; ++i) {
    double b[3], advance, predicted[3], truth[3];
    field(i, b, &advance);
    ASSERT_EQ(estimator.predict(e, b, advance, predicted), "");
    trueTip(b, advance, truth);
    EXPECT_LT(distance(predicted, truth), 1e-9) << "field " << i;
  }
  // And the model itself misses the true catheter by millimetres: there is something to correct.
  double b[3], advance, predicted[3], truth[3];
  field(1, b, &advance);
  ASSERT_EQ(estimator.predict(MismatchEstimate(), b, advance, predicted), "");
  trueTip(b, advance, truth);
  EXPECT_GT(distance(predicted, truth), 1e-3);
}

// Exact measurements at spread fields: the estimate converges to the true ratio and offset, and it then predicts a
// field it never saw.
TEST_F(Estimator, ConvergesToTheTrueRatioAndOffset)
{
  EstimatorSpec spec;
  spec.tip_sigma = 1e-5;
  ModelEstimator estimator(*rod_, shaft_, kAdvanceMax, params_, spec);
  double largest_before = 0.0;
  for (int i = 0; i < 12; ++i) {
    double b[3], advance, truth[3], before, after;
    field(i, b, &advance);
    trueTip(b, advance, truth);
    ASSERT_EQ(estimator.update(b, advance, truth, &before, &after), "") << "field " << i;
    largest_before = std::fmax(largest_before, before);
    EXPECT_LE(after, before + 1e-9) << "field " << i;
  }
  EXPECT_GT(largest_before, 1e-3);
  EXPECT_EQ(estimator.measurements(), 12u);
  const MismatchEstimate& e = estimator.estimate();
  EXPECT_NEAR(e.ratio, kMagnetization / kStiffness, 2e-3);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(e.field_offset[k], kOffset[k], 5e-5) << "component " << k;
  double b[3], advance, predicted[3], truth[3];
  field(20, b, &advance);
  ASSERT_EQ(estimator.predict(e, b, advance, predicted), "");
  trueTip(b, advance, truth);
  EXPECT_LT(distance(predicted, truth), 2e-5);
  // Its covariance shrank from the prior's.
  EXPECT_LT(estimator.covariance()[0], 1e-2 * spec.ratio_sigma * spec.ratio_sigma);
  estimator.reset();
  EXPECT_EQ(estimator.estimate().ratio, 1.0);
  EXPECT_EQ(estimator.measurements(), 0u);
}

// The tracker's noise of 0.1 mm (the simulator's own, seeded): the estimate still lands near the truth, and one
// measurement alone already removes most of the miss at its own field.
TEST_F(Estimator, ConvergesUnderTheTrackersNoise)
{
  mscr_sim::TipNoise noise(1e-4, 7);
  ModelEstimator estimator(*rod_, shaft_, kAdvanceMax, params_, EstimatorSpec());
  int large_misses = 0;
  for (int i = 0; i < 20; ++i) {
    double b[3], advance, truth[3], before, after;
    field(i, b, &advance);
    trueTip(b, advance, truth);
    noise.add(truth);
    ASSERT_EQ(estimator.update(b, advance, truth, &before, &after), "") << "field " << i;
    if (before > 2e-3) {
      EXPECT_LT(after, 0.2 * before) << "field " << i;
      ++large_misses;
    }
  }
  EXPECT_GE(large_misses, 1);
  const MismatchEstimate& e = estimator.estimate();
  EXPECT_NEAR(e.ratio, kMagnetization / kStiffness, 0.02);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(e.field_offset[k], kOffset[k], 3e-4) << "component " << k;
}

// A tip the model cannot explain (a centimetre off, as in a contact) moves the estimate only within its bounds.
TEST_F(Estimator, KeepsWithinItsBounds)
{
  EstimatorSpec spec;
  ModelEstimator estimator(*rod_, shaft_, kAdvanceMax, params_, spec);
  double b[3], advance, tip[3];
  field(2, b, &advance);
  ASSERT_EQ(estimator.predict(MismatchEstimate(), b, advance, tip), "");
  tip[0] -= 0.03;
  ASSERT_EQ(estimator.update(b, advance, tip, nullptr, nullptr), "");
  const MismatchEstimate& e = estimator.estimate();
  EXPECT_GE(e.ratio, spec.ratio_min);
  EXPECT_LE(e.ratio, spec.ratio_max);
  for (int k = 0; k < 3; ++k) EXPECT_LE(std::fabs(e.field_offset[k]), spec.offset_max);
}

TEST_F(Estimator, Refusals)
{
  ModelEstimator estimator(*rod_, shaft_, kAdvanceMax, params_, EstimatorSpec());
  const double b[3] = {0.01, 0.0, 0.0}, bad[3] = {NAN, 0.0, 0.0}, tip[3] = {0.02, 0.0, 0.0};
  EXPECT_EQ(estimator.update(bad, 0.0, tip, nullptr, nullptr), "the field and the measured tip must be finite");
  EXPECT_EQ(estimator.update(b, 0.0, bad, nullptr, nullptr), "the field and the measured tip must be finite");
  EXPECT_NE(estimator.update(b, 2 * kAdvanceMax, tip, nullptr, nullptr), "");  // beyond the kit's advances
  EXPECT_EQ(estimator.measurements(), 0u);
  EXPECT_EQ(estimator.estimate().ratio, 1.0);
  EstimatorSpec spec;
  spec.tip_sigma = 0.0;
  EXPECT_THROW(ModelEstimator(*rod_, shaft_, kAdvanceMax, params_, spec), std::invalid_argument);
  spec = EstimatorSpec();
  spec.ratio_min = 1.5;  // the prior outside the bounds
  EXPECT_THROW(ModelEstimator(*rod_, shaft_, kAdvanceMax, params_, spec), std::invalid_argument);
}

}  // namespace

int main(int argc, char** argv)
{
  gsl_set_error_handler_off();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
