// The trajectory executor without ROS (no master): the core's own plans are accepted from their start and streamed
// as they were planned (the waypoints' fields at their times, linear between them, the followed tips the plan's), the
// ticks of the stream, the state where a stream stops, and every refusal, each with its sentence.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "executor.h"
#include "mscr/mscr_design.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_space.h"
#include "state_tracker.h"

using mscr_planner::TrajectoryCommand;
using mscr_planner::TrajectoryExecutor;
using mscr_planner::TrajectoryPoint;
using mscr_planner::pathPoint;

namespace
{

const double kPi = 3.14159265358979323846;
const double kDeg = kPi / 180.0;
const double kField = 0.05;  // [T] the key example: 50 mT turned from 150 deg to -150 deg
// [m] Two follows of the same equilibrium agree to Newton's tolerance, far below this.
const double kTipAgreement = 1e-9;

class Executor : public ::testing::Test
{
protected:
  void SetUp() override
  {
    char why[256] = "";
    ASSERT_EQ(mscr_design_load(MSCR_DEFAULT_DESIGN, &design_, why, sizeof why), MSCR_OK) << why;
    mscr_params_default(&params_);
    params_.elements = design_->elements;
    params_.scheme = mscr_design_scheme(design_, MSCR_SCHEME_NAVIGATION);
    params_.max_field = design_->max_field;
    ASSERT_EQ(
        mscr_rod_from_design(&design_->material, design_->phi, design_->n_voxels, &params_, &rod_, why, sizeof why),
        MSCR_OK)
        << why;
    mscr_path_spec_default(&spec_, &design_->material);
    mscr_design_shaft(design_, &spec_.shaft);
  }
  void TearDown() override
  {
    mscr_path_plan_free(plan_);
    mscr_rod_free(rod_);
    mscr_design_free(design_);
  }

  TrajectoryExecutor executor(double advance_max = 0.0) const
  {
    return TrajectoryExecutor(rod_, spec_, params_, 0.0, advance_max, design_->max_field);
  }
  // The core's plan from start to the goal field at goal on route; its waypoints as a trajectory in *points.
  void plan(const mscr_path_start& start, const mscr_path_point& goal, mscr_route route,
            std::vector<TrajectoryPoint>* points)
  {
    mscr_path_goal g = {};
    g.at = goal;
    char why[512] = "";
    const mscr_status st = mscr_path_plan_compute(rod_, &start, &g, route, &spec_, &params_, &plan_, why, sizeof why);
    ASSERT_TRUE(st == MSCR_OK || st == MSCR_EUNSAFE) << why;
    points->clear();
    for (size_t i = 0; i < plan_->track->n_waypoints; ++i) {
      const mscr_path_waypoint& w = plan_->track->waypoints[i];
      points->push_back({w.time, {w.field_vector[0], w.field_vector[1], w.field_vector[2]}, w.at.advance});
    }
  }
  static mscr_path_start rampStart(double field, double psi, double azimuth = 0.0, double advance = 0.0)
  {
    mscr_path_start s;
    s.at = pathPoint(field, psi, azimuth, advance);
    s.tip_angle = NAN;
    return s;
  }

  mscr_design* design_ = nullptr;
  mscr_params params_;
  mscr_rod* rod_ = nullptr;
  mscr_path_spec spec_;
  mscr_path_plan* plan_ = nullptr;
};

// The turn through the axis on auto (the bending plane turned): accepted from its start; at each waypoint's time the
// stream commands that waypoint's field and advance, half-way between two the mean of both, and the predicted tips
// are the plan's own (its follower's, along its own legs) to Newton's tolerance; the stream's end state is the plan's.
TEST_F(Executor, PlansAreStreamedAsPlanned)
{
  const mscr_path_start start = rampStart(kField, 150.0 * kDeg);
  std::vector<TrajectoryPoint> points;
  plan(start, pathPoint(kField, -150.0 * kDeg, 0.0, 0.0), MSCR_ROUTE_AUTO, &points);
  ASSERT_TRUE(plan_->safe);
  ASSERT_GT(points.size(), 20u);
  TrajectoryExecutor ex = executor();
  ASSERT_EQ(ex.load(points, start), "");
  EXPECT_EQ(ex.waypoints(), points.size());
  EXPECT_EQ(ex.duration(), points.back().time);
  for (size_t i = 0; i < points.size(); ++i) {
    const TrajectoryCommand c = ex.commandAt(points[i].time);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.field[k], points[i].field[k], 1e-15) << i;
    EXPECT_EQ(c.advance, points[i].advance);
    const double* tip = plan_->track->waypoints[i].tip;
    EXPECT_LT(std::hypot(std::hypot(c.tip[0] - tip[0], c.tip[1] - tip[1]), c.tip[2] - tip[2]), kTipAgreement) << i;
    if (i + 1 < points.size() && points[i + 1].time > points[i].time) {
      const TrajectoryCommand m = ex.commandAt(0.5 * (points[i].time + points[i + 1].time));
      EXPECT_EQ(m.waypoint, i);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(m.field[k], 0.5 * (points[i].field[k] + points[i + 1].field[k]), 1e-15);
    }
  }
  // Before the start and after the end: the first and the last field.
  EXPECT_EQ(ex.commandAt(-1.0).field[1], points.front().field[1]);
  EXPECT_EQ(ex.commandAt(ex.duration() + 1.0).field[1], points.back().field[1]);
  EXPECT_EQ(ex.commandAt(ex.duration() + 1.0).waypoint, points.size() - 1);
  mscr_path_start end;
  std::string why;
  ASSERT_TRUE(ex.stateAt(ex.duration(), &end, &why)) << why;
  const mscr_path_waypoint& last = plan_->track->waypoints[plan_->track->n_waypoints - 1];
  double b[3], b_end[3];
  mscr_space_field_vector(end.at.field, end.at.field_angle, end.at.azimuth, b_end);
  mscr_space_field_vector(last.at.field, last.at.field_angle, last.at.azimuth, b);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b_end[k], b[k], 1e-15);
  EXPECT_NEAR(end.tip_angle, last.tip_angle, 1e-9);
  EXPECT_NEAR(end.at.azimuth, last.at.azimuth, 1e-12);
}

// Half-way along a segment the stream stops in the equilibrium followed from the waypoint before: its field is the
// one commanded there, and its tip the predicted one to within the segment's own change (at most a tip step).
TEST_F(Executor, StateWhereAStreamStops)
{
  const mscr_path_start start = rampStart(0.0, 0.0);
  std::vector<TrajectoryPoint> points;
  plan(start, pathPoint(0.02, 120.0 * kDeg, 0.0, 0.0), MSCR_ROUTE_AUTO, &points);
  ASSERT_TRUE(plan_->safe);
  TrajectoryExecutor ex = executor();
  ASSERT_EQ(ex.load(points, start), "");
  const size_t i = points.size() / 2;
  const double t = 0.5 * (points[i].time + points[i + 1].time);
  mscr_path_start held;
  std::string why;
  ASSERT_TRUE(ex.stateAt(t, &held, &why)) << why;
  const TrajectoryCommand c = ex.commandAt(t);
  double b[3];
  mscr_space_field_vector(held.at.field, held.at.field_angle, held.at.azimuth, b);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b[k], c.field[k], 1e-15);
  EXPECT_TRUE(std::isfinite(held.tip_angle));
  const double* before = plan_->track->waypoints[i].tip;
  const double* after = plan_->track->waypoints[i + 1].tip;
  EXPECT_GT(held.tip_angle, std::min(plan_->track->waypoints[i].tip_angle, plan_->track->waypoints[i + 1].tip_angle));
  EXPECT_LT(held.tip_angle, std::max(plan_->track->waypoints[i].tip_angle, plan_->track->waypoints[i + 1].tip_angle));
  EXPECT_LE(std::hypot(before[0] - after[0], before[1] - after[1]), spec_.tip_step * (1.0 + 1e-9));
}

// The ticks: every 1 / rate from 0, and the end itself when no tick falls on it.
TEST_F(Executor, Ticks)
{
  const mscr_path_start start = rampStart(0.0, 0.0);
  TrajectoryExecutor ex = executor();
  EXPECT_EQ(ex.commandCount(100.0), 0u);
  // A hold at zero field: no change, any time.
  std::vector<TrajectoryPoint> hold = {{0.0, {0, 0, 0}, 0.0}, {0.0105, {0, 0, 0}, 0.0}};
  ASSERT_EQ(ex.load(hold, start), "");
  ASSERT_EQ(ex.commandCount(100.0), 3u);
  EXPECT_EQ(ex.commandTime(0, 100.0), 0.0);
  EXPECT_EQ(ex.commandTime(1, 100.0), 0.01);
  EXPECT_EQ(ex.commandTime(2, 100.0), 0.0105);
  hold[1].time = 0.03;
  ASSERT_EQ(ex.load(hold, start), "");
  ASSERT_EQ(ex.commandCount(100.0), 4u);
  EXPECT_EQ(ex.commandTime(3, 100.0), 0.03);
  // A single waypoint: one command, at 0.
  hold.resize(1);
  ASSERT_EQ(ex.load(hold, start), "");
  EXPECT_EQ(ex.commandCount(100.0), 1u);
  EXPECT_EQ(ex.commandTime(0, 100.0), 0.0);
}

// Each refusal with its sentence; a refused trajectory leaves nothing loaded.
TEST_F(Executor, Refusals)
{
  const mscr_path_start start = rampStart(kField, 150.0 * kDeg);
  std::vector<TrajectoryPoint> good;
  plan(start, pathPoint(kField, -150.0 * kDeg, 0.0, 0.0), MSCR_ROUTE_AUTO, &good);
  ASSERT_TRUE(plan_->safe);
  TrajectoryExecutor ex = executor();
  const auto refused = [&](const std::vector<TrajectoryPoint>& points, const char* words) {
    ASSERT_EQ(ex.load(good, start), "");
    const std::string why = ex.load(points, start);
    EXPECT_NE(why.find(words), std::string::npos) << "'" << why << "' lacks '" << words << "'";
    EXPECT_FALSE(ex.loaded());
  };
  refused({}, "no waypoint");
  std::vector<TrajectoryPoint> p = good;
  p[0].field[1] += 1e-6;  // 1 uT off the start
  refused(p, "does not start at the commanded state");
  p = good;
  p[3].time = p[2].time - 1e-3;
  refused(p, "before the previous waypoint");
  p = good;
  p[0].time = -0.1;
  refused(p, "not negative");
  p = good;
  p[5].field[2] = NAN;
  refused(p, "must be finite");
  p = good;
  p[5].field[0] = -0.09;  // above max_field 0.08 T
  refused(p, "above max_field");
  p = good;
  p[5].advance = 0.001;  // the range is [0, 0]
  refused(p, "range of advances");
  // Twice as fast as the rate limits allow.
  p = good;
  for (TrajectoryPoint& w : p) w.time *= 0.5;
  refused(p, "break the rate limits");
  // 1 % too fast, beyond the core's resolution of 0.1 %: refused too.
  p = good;
  for (TrajectoryPoint& w : p) w.time /= 1.01;
  refused(p, "break the rate limits");
  // The direct line through the axis, timed under the rate limits, snaps out of the plane where the field crosses
  // the axis: not stable all along.
  p.clear();
  const int n = 60;
  double a[3], b[3];
  mscr_space_field_vector(kField, 150.0 * kDeg, 0.0, a);
  mscr_space_field_vector(kField, -150.0 * kDeg, 0.0, b);
  for (int i = 0; i <= n; ++i) {
    const double u = static_cast<double>(i) / n;
    TrajectoryPoint w = {0.0, {0, 0, 0}, 0.0};
    for (int k = 0; k < 3; ++k) w.field[k] = a[k] + u * (b[k] - a[k]);
    if (i > 0) {
      // Each segment 1 % slower than the rate limits allow.
      const TrajectoryPoint& q = p.back();
      const double turn = std::atan2(q.field[0] * w.field[1] - q.field[1] * w.field[0],
                                     q.field[0] * w.field[0] + q.field[1] * w.field[1]);
      const double change = std::fabs(std::hypot(w.field[0], w.field[1]) - std::hypot(q.field[0], q.field[1]));
      w.time = q.time + 1.01 * std::max(std::fabs(turn) / spec_.max_turn_rate, change / spec_.max_field_rate);
    }
    p.push_back(w);
  }
  refused(p, "not stable all along");
  refused(p, "out_of_plane");
  // The same trajectory from another start is refused for its start first.
  EXPECT_NE(ex.load(good, rampStart(0.0, 0.0)).find("does not start at the commanded state"), std::string::npos);
}

// The core's plans keep within the rate check: auto plans from rest and through the axis, over the advances.
TEST_F(Executor, TheCoresPlansKeepTheRateLimits)
{
  const struct {
    mscr_path_start start;
    mscr_path_point goal;
  } cases[] = {
      {rampStart(0.0, 0.0), pathPoint(0.03, 170.0 * kDeg, 0.4, 0.0)},
      {rampStart(kField, 150.0 * kDeg), pathPoint(kField, -150.0 * kDeg, 0.0, 0.0)},
      {rampStart(0.02, 60.0 * kDeg, 1.0), pathPoint(0.06, -100.0 * kDeg, -0.5, 0.004)},
      {rampStart(0.07, 30.0 * kDeg, 0.0, 0.01), pathPoint(0.01, 179.0 * kDeg, 1.2, 0.0)},
  };
  size_t checked = 0;
  for (const auto& c : cases) {
    std::vector<TrajectoryPoint> points;
    mscr_path_plan_free(plan_);
    plan_ = nullptr;
    plan(c.start, c.goal, MSCR_ROUTE_AUTO, &points);
    if (!plan_->safe) continue;
    TrajectoryExecutor ex = executor(0.02);
    EXPECT_EQ(ex.load(points, c.start), "") << mscr_route_name(plan_->route);
    ++checked;
  }
  EXPECT_GE(checked, 3u);
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
