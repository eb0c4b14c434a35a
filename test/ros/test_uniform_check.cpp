// The uniform-field check without a master (UniformChecker, src/node/uniform_check.cpp), on the package's 3-coil
// example and the default design: every level and its key-values, against answers known without the checker (the
// straight rod in no field, the planar solve of the field asked of the backward model) and each error path on purpose.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gsl/gsl_errno.h>
#include <gtest/gtest.h>

#include "default_values.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_system.h"
#include "parameters.h"
#include "uniform_check.h"

namespace {

using diagnostic_msgs::DiagnosticStatus;
using mscr_planner::UniformCheckCommand;
using mscr_planner::UniformChecker;

const double kTolerance = 5e-4; // [m] the node's default

struct Fixture {
  mscr_planner::NodeParameters p = mscr_planner::checkParameters(defaultDesignValues());
  mscr_planner::SystemPtr system;
  Fixture()
  {
    mscr_system *s = nullptr;
    char why[512] = "";
    EXPECT_EQ(mscr_system_load(MSCR_THREE_COILS, nullptr, &s, why, sizeof why), MSCR_OK) << why;
    system.reset(s);
  }
};

std::map<std::string, std::string> valuesOf(const DiagnosticStatus &s)
{
  std::map<std::string, std::string> out;
  for (const auto &kv : s.values)
    out[kv.key] = kv.value;
  return out;
}

double number(const std::map<std::string, std::string> &v, const std::string &key)
{
  const auto it = v.find(key);
  EXPECT_NE(it, v.end()) << key;
  return it == v.end() ? NAN : std::stod(it->second);
}

// The currents that make b [T] (in the clamp's frame, the identity rotation) at the clamp.
std::vector<double> currentsOf(const mscr_system &s, const double clamp[3], const double b[3])
{
  std::vector<double> i(mscr_system_coil_count(&s));
  double cap = NAN;
  char why[512] = "";
  EXPECT_EQ(mscr_system_currents(&s, clamp, b, 0, i.data(), &cap, why, sizeof why), MSCR_OK) << why;
  return i;
}

UniformCheckCommand commandAt(const double clamp[3], const std::vector<double> &currents)
{
  UniformCheckCommand c;
  for (int k = 0; k < 3; ++k)
    c.clamp.position[k] = clamp[k];
  c.currents = currents;
  return c;
}

double tipDistance(const std::map<std::string, std::string> &v)
{
  double d2 = 0.0;
  for (const char *a : {"x", "y", "z"}) {
    const double e = number(v, std::string("tip_") + a + "_m") - number(v, std::string("uniform_tip_") + a + "_m");
    d2 += e * e;
  }
  return std::sqrt(d2);
}

// No current, no field: both models leave the rod straight along the clamp's +x, and the error is zero.
TEST(UniformChecker, NoFieldLeavesBothRodsStraight)
{
  Fixture f;
  UniformChecker checker(*f.system, "mns", *f.p.rod, f.p.shaft, f.p.advance_max, f.p.params, kTolerance);
  const double clamp[3] = {0.004, -0.006, 0.005};
  const DiagnosticStatus s = checker.check(commandAt(clamp, std::vector<double>(3, 0.0)));
  const auto v = valuesOf(s);
  EXPECT_EQ(s.level, DiagnosticStatus::OK) << s.message;
  EXPECT_EQ(s.hardware_id, "three_coils_example");
  const double length = f.p.rod->length;
  EXPECT_NEAR(number(v, "tip_x_m"), length, 1e-12 * length);
  EXPECT_NEAR(number(v, "uniform_tip_x_m"), length, 1e-12 * length);
  for (const char *key : {"tip_y_m", "tip_z_m", "uniform_tip_y_m", "uniform_tip_z_m", "field_x_T", "field_y_T",
                          "field_z_T"})
    EXPECT_EQ(number(v, key), 0.0) << key;
  EXPECT_LE(number(v, "uniform_error_m"), 1e-12 * length);
  EXPECT_EQ(v.at("in_workspace"), "true");
}

// 20 mT at 150 degrees asked of the backward model: the field at the clamp is that field, the uniform tip is the
// planar solve of it, the error is the tips' distance, and the level follows the tolerance.
TEST(UniformChecker, TheErrorOfTwentyMillitesla)
{
  Fixture f;
  const double clamp[3] = {0.004, -0.006, 0.005};
  double b[3];
  mscr_space_field_vector(0.020, 150.0 * M_PI / 180.0, 0.4, b);
  const std::vector<double> currents = currentsOf(*f.system, clamp, b);
  double error = NAN;
  for (const double tolerance : {1e-6, 0.1}) {
    UniformChecker checker(*f.system, "mns", *f.p.rod, f.p.shaft, f.p.advance_max, f.p.params, tolerance);
    const DiagnosticStatus s = checker.check(commandAt(clamp, currents));
    const auto v = valuesOf(s);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(number(v, std::string("field_") + "xyz"[k] + "_T"), b[k], 1e-12);
    EXPECT_NEAR(number(v, "uniform_error_m"), tipDistance(v), 1e-15);
    EXPECT_EQ(number(v, "uniform_tolerance_m"), tolerance);
    if (std::isnan(error))
      error = number(v, "uniform_error_m");
    else
      EXPECT_EQ(number(v, "uniform_error_m"), error); // the tolerance does not change the figure
    EXPECT_GT(error, 1e-6) << "the coils' field changes along the rod";
    EXPECT_EQ(s.level, error > tolerance ? DiagnosticStatus::WARN : DiagnosticStatus::OK) << s.message;
    EXPECT_NE(s.message.find(error > tolerance ? "beyond ~uniform_tolerance" : "within"), std::string::npos)
        << s.message;
    // The planar model asked directly, turned into the plane of azimuth 0.4 rad.
    mscr_catheter *kit = mscr_catheter_alloc(f.p.rod.get(), &f.p.shaft, f.p.advance_max);
    ASSERT_NE(kit, nullptr);
    ASSERT_EQ(mscr_shape_solve(kit->rod, 0.020, 150.0 * M_PI / 180.0, &f.p.params, kit->scratch, kit->free_state),
              MSCR_OK);
    double tip[3];
    mscr_space_from_plane(kit->free_state->tip_x, kit->free_state->tip_y, 0.4, tip);
    mscr_catheter_free(kit);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(number(v, std::string("uniform_tip_") + "xyz"[k] + "_m"), tip[k], 1e-9);
  }
}

// The clamp outside the workspace ([-6, 6] cm on each axis): WARN whatever the error, with in_workspace false.
TEST(UniformChecker, OutsideTheWorkspaceWarns)
{
  Fixture f;
  UniformChecker checker(*f.system, "mns", *f.p.rod, f.p.shaft, f.p.advance_max, f.p.params, 0.1);
  const double clamp[3] = {0.08, 0.0, 0.0};
  double b[3];
  mscr_space_field_vector(0.010, 2.0, 0.0, b);
  const DiagnosticStatus s = checker.check(commandAt(clamp, currentsOf(*f.system, clamp, b)));
  const auto v = valuesOf(s);
  EXPECT_EQ(s.level, DiagnosticStatus::WARN) << s.message;
  EXPECT_EQ(v.at("in_workspace"), "false");
  EXPECT_LT(number(v, "uniform_error_m"), 0.1);
  EXPECT_NE(s.message.find("is outside the workspace of 'three_coils_example', [-0.06, 0.06]"), std::string::npos)
      << s.message;
}

// Currents that are not numbers make no field: ERROR with the reason, the error NaN.
TEST(UniformChecker, AnUndefinedFieldIsAnError)
{
  Fixture f;
  UniformChecker checker(*f.system, "mns", *f.p.rod, f.p.shaft, f.p.advance_max, f.p.params, kTolerance);
  const double clamp[3] = {0.0, 0.0, 0.0};
  const DiagnosticStatus s = checker.check(commandAt(clamp, {NAN, 0.0, 0.0}));
  EXPECT_EQ(s.level, DiagnosticStatus::ERROR);
  EXPECT_NE(s.message.find("is not defined at the clamp"), std::string::npos) << s.message;
  EXPECT_TRUE(std::isnan(number(valuesOf(s), "uniform_error_m")));
}

// An advance beyond the kit's range: ERROR naming it, nothing solved.
TEST(UniformChecker, AnAdvanceOutOfRangeIsAnError)
{
  Fixture f;
  UniformChecker checker(*f.system, "mns", *f.p.rod, f.p.shaft, f.p.advance_max, f.p.params, kTolerance);
  const double clamp[3] = {0.0, 0.0, 0.0};
  UniformCheckCommand c = commandAt(clamp, std::vector<double>(3, 0.0));
  c.advance = f.p.advance_max + 0.01;
  const DiagnosticStatus s = checker.check(c);
  EXPECT_EQ(s.level, DiagnosticStatus::ERROR);
  EXPECT_NE(s.message.find("the rod at the commanded advance cannot be had"), std::string::npos) << s.message;
  const auto v = valuesOf(s);
  EXPECT_TRUE(std::isnan(number(v, "uniform_error_m")));
  EXPECT_EQ(v.at("stable"), "not computed");
}

} // namespace

int main(int argc, char **argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  gsl_set_error_handler_off();
  return RUN_ALL_TESTS();
}
