/* Following a leg of currents in 3-D against the planar truth. A system of three interior sources of order 1 makes a
 * field exactly uniform, -c_1 z per source, so the 3-D follower must agree with the planar model's symmetries: a field
 * that turns within the bending plane from psi = 170 to 190 deg along a straight line of currents crosses the clamp's
 * axis (antiparallel) halfway, and the state bent toward +psi is stable in the plane beyond it but unstable out of it
 * from the crossing on (SPEC, "Beyond the plane"): the follower snaps at 0.5 of the leg, to its resolution, and the
 * state it keeps is stable. A leg that stays on one side ends where a fresh solve of its end field does, without a
 * snap. A track of waypoints snaps on the leg that crosses the axis, where it crosses, and a safe track reaches its
 * waypoints where fresh ramps put the rod. A plan's routes, on the uniform coils, get the planar planner's verdicts in
 * 3-D, and the turn through the axis a safe one. Refusals. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_currents.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_rod3.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_system.h"
#include "mscr_test.h"

static const double OPTIMUM[10] = MSCR_TEST_DEFAULT_DESIGN;

/* Three interior sources of order 1 along the axes: 1 mT/A each, uniform. */
static mscr_system *uniform_coils(void)
{
  static const char *const coil = "%s:\n  Source_List: [d]\n  d:\n    A_Coeff: [-1.0e-3]\n    B_Coeff: ~\n"
                                  "    Source_Direction: [%d, %d, %d]\n    Source_Position: [0, 0, 0]\n";
  char text[2048];
  int n = snprintf(text, sizeof text, "System_Name: Uniform\nCoil_List: [Coil_x, Coil_y, Coil_z]\n");
  n += snprintf(text + n, sizeof text - (size_t)n, coil, "Coil_x", 1, 0, 0);
  n += snprintf(text + n, sizeof text - (size_t)n, coil, "Coil_y", 0, 1, 0);
  n += snprintf(text + n, sizeof text - (size_t)n, coil, "Coil_z", 0, 0, 1);
  n += snprintf(text + n, sizeof text - (size_t)n, "Workspace_Dimensions: [[-1, 1], [-1, 1], [-1, 1]]\n");
  mscr_system *s = NULL;
  char why[512] = "";
  if (mscr_system_parse(text, (size_t)n, "uniform.yaml", NULL, 0, NULL, &s, why, sizeof why) != MSCR_OK) {
    fprintf(stderr, "uniform system: %s\n", why);
    exit(EXIT_FAILURE);
  }
  return s;
}

static double dist3(const double a[3], const double b[3])
{
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

int main(void)
{
  mscr_material m;
  mscr_material_default(&m);
  mscr_params p;
  mscr_params_default(&p);
  p.scheme = MSCR_SCHEME_SECOND_ORDER;
  p.elements = 50;
  mscr_rod *rod = NULL;
  char why[512] = "";
  if (mscr_rod_from_design(&m, OPTIMUM, 10, &p, &rod, why, sizeof why) != MSCR_OK) {
    fprintf(stderr, "%s\n", why);
    return EXIT_FAILURE;
  }
  const size_t n = rod->n_elements, np = mscr_space_centerline_points(rod);
  mscr_rod3_work *w = mscr_rod3_work_alloc(n);
  mscr_state3 *state = mscr_state3_alloc(n, np), *spare = mscr_state3_alloc(n, np), *fresh = mscr_state3_alloc(n, np);
  mscr_scratch *sc = mscr_scratch_alloc(n);
  mscr_state *planar = mscr_state_alloc(n);
  mscr_system *s = uniform_coils();
  const double clamp[3] = {0, 0, 0}, alpha = 0.4, strength = 0.02;

  /* The field at the clamp is -(-1 mT/A) I = 1 mT/A I: currents are the field in mT. */
  double b0[3], b1[3], bh[3];
  mscr_space_field_vector(strength, 170.0 * M_PI / 180.0, alpha, b0);
  mscr_space_field_vector(strength, -170.0 * M_PI / 180.0, alpha, b1);
  mscr_space_field_vector(strength, 120.0 * M_PI / 180.0, alpha, bh);
  double i0[3], i1[3], ih[3];
  for (int k = 0; k < 3; k++) {
    i0[k] = 1e3 * b0[k];
    i1[k] = 1e3 * b1[k];
    ih[k] = 1e3 * bh[k];
  }
  mscr_field3_system f0;
  mscr_field3_system_set(&f0, s, clamp, NULL, i0);
  const mscr_field3 field0 = {mscr_field3_system_eval, &f0};
  {
    double b[3], g[9];
    const double x[3] = {0.01, 0.02, -0.03};
    mscr_field3_system_eval(&f0, x, b, g);
    CHECK_NEAR(dist3(b, b0), 0.0, 1e-15);
  }
  CHECK_STATUS(mscr_rod3_solve(rod, &field0, NULL, NULL, &p, w, state, why, sizeof why), MSCR_OK);
  CHECK(state->stable == 1);

  /* Through the axis: a snap halfway, out of the plane. */
  mscr_rod3_follow_result r;
  const double resolution = 1e-4;
  CHECK_STATUS(mscr_rod3_follow(rod, &f0, i1, 0.05, resolution, &p, w, state, spare, &r, why, sizeof why),
               MSCR_EUNSAFE);
  CHECK(r.snapped && !r.fold);
  CHECK_MSG(r.fraction <= 0.5 + 1e-12 && r.snap_fraction >= 0.5 - 1e-12 && r.snap_fraction - r.fraction <= resolution,
            "snap located in [%.6f, %.6f], the axis is crossed at 0.5", r.fraction, r.snap_fraction);
  /* The state kept is the last stable one. (Its shape is not compared with the planar state: at the snap the
   * out-of-plane mode is nearly neutral, so the state is determined there only to the residual over that eigenvalue,
   * some 1e-9 m.) */
  CHECK(state->stable == 1);
  printf("uniform coils: snap at %.5f of the leg through the axis (%u solves)\n", r.snap_fraction, r.solves);

  /* A leg on one side: no snap, and it ends where a fresh solve does. */
  CHECK_STATUS(mscr_rod3_solve(rod, &field0, NULL, NULL, &p, w, state, why, sizeof why), MSCR_OK);
  CHECK_STATUS(mscr_rod3_follow(rod, &f0, ih, 0.1, resolution, &p, w, state, spare, &r, why, sizeof why), MSCR_OK);
  CHECK(!r.snapped && r.fraction == 1.0);
  mscr_field3_system fh;
  mscr_field3_system_set(&fh, s, clamp, NULL, ih);
  const mscr_field3 fieldh = {mscr_field3_system_eval, &fh};
  CHECK_STATUS(mscr_rod3_solve(rod, &fieldh, NULL, NULL, &p, w, fresh, why, sizeof why), MSCR_OK);
  CHECK_NEAR(dist3(fresh->tip, state->tip), 0.0, 1e-9 * rod->length);

  /* A track: the ramp to 170 deg, then 175 deg, then 190 deg. The second leg crosses the axis where the field's
   * transverse part vanishes, t = sin 5 / (sin 5 + sin 10) of it. */
  {
    const double angles[3] = {170.0, 175.0, 190.0};
    double track[9], tips[9];
    for (int q = 0; q < 3; q++) {
      double bq[3];
      mscr_space_field_vector(strength, angles[q] * M_PI / 180.0, alpha, bq);
      for (int k = 0; k < 3; k++)
        track[3 * q + k] = 1e3 * bq[k];
    }
    mscr_rod3_track_result tr;
    CHECK_STATUS(
        mscr_rod3_follow_track(rod, &f0, track, 3, 0.05, resolution, &p, w, state, spare, tips, &tr, why, sizeof why),
        MSCR_EUNSAFE);
    const double cross = sin(5.0 * M_PI / 180.0) / (sin(5.0 * M_PI / 180.0) + sin(10.0 * M_PI / 180.0));
    /* (It may be told as a fold: at the axis the shooting's Jacobian turns singular, which the continuation does not
     * cross.) */
    CHECK_MSG(tr.snapped && tr.snap_leg == 2 && tr.reached == 2, "snapped %d leg %zu reached %zu", tr.snapped,
              tr.snap_leg, tr.reached);
    CHECK_MSG(fabs(tr.snap_fraction - cross) <= 2.0 * resolution, "snap at %.6f of leg 2, the axis at %.6f",
              tr.snap_fraction, cross);
    /* The waypoint reached before it: a fresh ramp's state there. */
    mscr_field3_system f1;
    mscr_field3_system_set(&f1, s, clamp, NULL, track + 3);
    const mscr_field3 field1 = {mscr_field3_system_eval, &f1};
    CHECK_STATUS(mscr_rod3_solve(rod, &field1, NULL, NULL, &p, w, fresh, why, sizeof why), MSCR_OK);
    CHECK_NEAR(dist3(fresh->tip, tips + 3), 0.0, 1e-9 * rod->length);
    /* A safe track, 170 to 150 to 120 deg: every waypoint reached, the last where a ramp puts the rod. */
    const double safe[3] = {170.0, 150.0, 120.0};
    for (int q = 0; q < 3; q++) {
      double bq[3];
      mscr_space_field_vector(strength, safe[q] * M_PI / 180.0, alpha, bq);
      for (int k = 0; k < 3; k++)
        track[3 * q + k] = 1e3 * bq[k];
    }
    CHECK_STATUS(
        mscr_rod3_follow_track(rod, &f0, track, 3, 0.1, resolution, &p, w, state, spare, tips, &tr, why, sizeof why),
        MSCR_OK);
    CHECK(!tr.snapped && tr.reached == 3);
    mscr_field3_system_set(&f1, s, clamp, NULL, track + 6);
    CHECK_STATUS(mscr_rod3_solve(rod, &field1, NULL, NULL, &p, w, fresh, why, sizeof why), MSCR_OK);
    CHECK_NEAR(dist3(fresh->tip, tips + 6), 0.0, 1e-9 * rod->length);
    CHECK_STATUS(
        mscr_rod3_follow_track(rod, &f0, track, 0, 0.1, resolution, &p, w, state, spare, tips, &tr, why, sizeof why),
        MSCR_EINVAL);
  }

  /* Plans: on exactly uniform coils every route's 3-D verdict is the planar planner's, and the turn through the axis
   * (170 to 190 deg at 20 mT) has a safe route while the direct one snaps. */
  {
    mscr_path_spec ps;
    mscr_path_spec_default(&ps, &m);
    ps.system = s;
    mscr_path_start start = {{strength, 170.0 * M_PI / 180.0, alpha, 0.0}, NAN};
    mscr_path_goal goal;
    memset(&goal, 0, sizeof goal);
    goal.at = (mscr_path_point){strength, -170.0 * M_PI / 180.0, alpha, 0.0};
    mscr_rod3_plan *plan = NULL;
    CHECK_STATUS(mscr_rod3_plan_compute(rod, &start, &goal, MSCR_ROUTE_AUTO, &ps, &p, &plan, why, sizeof why), MSCR_OK);
    if (plan) {
      CHECK(plan->safe && plan->arrived && plan->n_routes == MSCR_ROUTE_COUNT - 1);
      for (size_t r = 0; r < plan->n_routes; r++) {
        CHECK_MSG(plan->routes[r].safe == plan->routes[r].planar_safe, "route %s: 3-D %d, planar %d",
                  mscr_route_name(plan->routes[r].route), plan->routes[r].safe, plan->routes[r].planar_safe);
        /* The direct route snaps in the uniform model past the axis, and its waypoints end there; in 3-D it snaps
         * on the leg past them (numbered as many as they are). */
        if (plan->routes[r].route == MSCR_ROUTE_DIRECT)
          CHECK_MSG(!plan->routes[r].safe && plan->routes[r].track.snapped && plan->routes[r].track.snap_leg > 0 &&
                        plan->routes[r].track.snap_leg == plan->routes[r].track.reached,
                    "direct: snapped %d at %.5f of leg %zu, %zu waypoints reached", plan->routes[r].track.snapped,
                    plan->routes[r].track.snap_fraction, plan->routes[r].track.snap_leg, plan->routes[r].track.reached);
      }
      CHECK_NEAR(dist3(plan->goal_tip, plan->uniform_goal_tip), 0.0, 1e-9 * rod->length);
      CHECK_NEAR(dist3(plan->end_tip, plan->goal_tip), 0.0, ps.arrival_tol);
      printf("uniform coils: the turn through the axis planned by %s in 3-D (%zu routes checked)\n",
             mscr_route_name(plan->routes[plan->chosen].route), plan->n_routes);
    }
    mscr_rod3_plan_free(plan);
    /* At a constant advance of 3 mm the same: the advanced rod is followed. */
    start.at.advance = goal.at.advance = 0.003;
    CHECK_STATUS(mscr_rod3_plan_compute(rod, &start, &goal, MSCR_ROUTE_AUTO, &ps, &p, &plan, why, sizeof why), MSCR_OK);
    if (plan) {
      for (size_t r = 0; r < plan->n_routes; r++)
        CHECK(plan->routes[r].safe == plan->routes[r].planar_safe);
      CHECK_NEAR(dist3(plan->goal_tip, plan->uniform_goal_tip), 0.0, 1e-9 * rod->length);
    }
    mscr_rod3_plan_free(plan);
    plan = NULL;
    start.at.advance = goal.at.advance = 0.0;
    /* A target: the goal is the 3-D reach's field, and the plan arrives on the target (exactly uniform coils: the
     * uniform goal too). The target is where 20 mT at 120 deg in the plane alpha puts the tip. */
    {
      mscr_field3_system ft;
      double bt[3], it[3];
      mscr_space_field_vector(strength, 120.0 * M_PI / 180.0, alpha, bt);
      for (int k = 0; k < 3; k++)
        it[k] = 1e3 * bt[k];
      mscr_field3_system_set(&ft, s, clamp, NULL, it);
      const mscr_field3 fieldt = {mscr_field3_system_eval, &ft};
      CHECK_STATUS(mscr_rod3_solve(rod, &fieldt, NULL, NULL, &p, w, fresh, why, sizeof why), MSCR_OK);
      mscr_path_goal tg;
      memset(&tg, 0, sizeof tg);
      tg.by_target = 1;
      memcpy(tg.target, fresh->tip, sizeof tg.target);
      CHECK_STATUS(mscr_rod3_plan_compute(rod, &start, &tg, MSCR_ROUTE_AUTO, &ps, &p, &plan, why, sizeof why), MSCR_OK);
      if (plan) {
        CHECK(plan->safe && plan->arrived && plan->reach_distance <= ps.arrival_tol);
        CHECK_MSG(dist3(plan->end_tip, tg.target) <= 2.0 * ps.arrival_tol, "the plan ends %.3g m from the target",
                  dist3(plan->end_tip, tg.target));
      }
      mscr_rod3_plan_free(plan);
      plan = NULL;
    }
    /* Refused: the ideal system, and an advance. */
    mscr_system *ideal = mscr_system_ideal(0.08);
    ps.system = ideal;
    CHECK_STATUS(mscr_rod3_plan_compute(rod, &start, &goal, MSCR_ROUTE_AUTO, &ps, &p, &plan, why, sizeof why),
                 MSCR_EINVAL);
    CHECK(plan == NULL);
    ps.system = s;
    goal.at.advance = 0.002;
    CHECK_STATUS(mscr_rod3_plan_compute(rod, &start, &goal, MSCR_ROUTE_AUTO, &ps, &p, &plan, why, sizeof why),
                 MSCR_EINVAL);
    mscr_system_free(ideal);
  }

  /* Refusals. */
  CHECK_STATUS(mscr_rod3_follow(rod, &f0, ih, 0.0, resolution, &p, w, state, spare, &r, why, sizeof why), MSCR_EINVAL);
  const double bad[3] = {NAN, 0, 0};
  CHECK_STATUS(mscr_rod3_follow(rod, &f0, bad, 0.1, resolution, &p, w, state, spare, &r, why, sizeof why), MSCR_EINVAL);

  mscr_system_free(s);
  mscr_state_free(planar);
  mscr_scratch_free(sc);
  mscr_state3_free(fresh);
  mscr_state3_free(spare);
  mscr_state3_free(state);
  mscr_rod3_work_free(w);
  mscr_rod_free(rod);
  return mscr_test_report("test_rod3_follow");
}
