/* Planning within the navigation system's field limit, against truth: a system of three dipoles on the axes whose
 * actuation at the centre is 2 mT/A times the identity, so that with current limits I_x, I_y, I_z the largest field
 * along a unit direction d is min_k 2 mT/A I_k / |d_k| (the box's closed form). The limit at a pose turns directions;
 * reach without a limit and with one that never binds is the ideal reach to the bit; a target reached only above the
 * limit in every direction is refused with MSCR_ECURRENT and the nearest feasible tip of the field cut to the limit;
 * a limit that binds along the answer's direction only gives a feasible answer (checked by a fresh forward solve) or
 * MSCR_ECURRENT; force's B2 stops exactly at the limit along its direction; the reach in space the same. Paths,
 * with the clamp turned 45 degrees about x so that the box is diagonal in its frame: the great circle between two
 * feasible fields leaves it and is refused at its first field beyond it, the plan routes within it, every waypoint's
 * currents make its field through the forward model (1e-12 T) within the limits, and a current slew limit slows each
 * step to it. A workspace map with a limit is the ideal map cut at the limit along each sample's field angle, sample
 * by sample, its forces from B2 at the limit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_catheter.h"
#include "mscr/mscr_force.h"
#include "mscr/mscr_goal.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_reach.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_system.h"
#include "mscr/mscr_workspace_map.h"
#include "mscr_test.h"

static const double OPTIMUM[10] = MSCR_TEST_DEFAULT_DESIGN;
/* [T/A] the axes system's actuation at the centre. */
static const double GAIN = 2e-3;

static int same(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* The axes system with the current limits ix, iy, iz [A]. */
static mscr_system *axes(double ix, double iy, double iz)
{
  static const char *const coil =
      "%s:\n  Source_List: [d]\n  d:\n    A_Coeff: ~\n    B_Coeff: [1.0e-6]\n    Source_Direction: [%d, %d, %d]\n"
      "    Source_Position: [%g, %g, %g]\n";
  char text[2048], limits[256];
  int n = snprintf(text, sizeof text, "System_Name: Axes\nCoil_List: [Coil_x, Coil_y, Coil_z]\n");
  n += snprintf(text + n, sizeof text - (size_t)n, coil, "Coil_x", 1, 0, 0, -0.1, 0.0, 0.0);
  n += snprintf(text + n, sizeof text - (size_t)n, coil, "Coil_y", 0, 1, 0, 0.0, -0.1, 0.0);
  n += snprintf(text + n, sizeof text - (size_t)n, coil, "Coil_z", 0, 0, 1, 0.0, 0.0, -0.1);
  n += snprintf(text + n, sizeof text - (size_t)n,
                "Workspace_Dimensions: [[-0.05, 0.05], [-0.05, 0.05], [-0.05, 0.05]]\n");
  const int m = snprintf(limits, sizeof limits, "max_currents: [%.17g, %.17g, %.17g]\n", ix, iy, iz);
  mscr_system *s = NULL;
  char why[512] = "";
  if (mscr_system_parse(text, (size_t)n, "axes.yaml", limits, (size_t)m, "axes_limits.yaml", &s, why, sizeof why) !=
      MSCR_OK) {
    fprintf(stderr, "axes system: %s\n", why);
    exit(EXIT_FAILURE);
  }
  return s;
}

/* The box's closed form along the field angle psi in the bending plane of azimuth alpha. */
static double box_limit(const double i[3], double psi, double alpha)
{
  double d[3];
  mscr_space_field_vector(1.0, psi, alpha, d);
  double t = INFINITY;
  for (int k = 0; k < 3; k++)
    if (d[k] != 0.0) t = fmin(t, GAIN * i[k] / fabs(d[k]));
  return (1.0 - MSCR_FIELD_CAP_MARGIN) * t;
}

static const double CENTRE[3] = {0.0, 0.0, 0.0};

static void test_limit_at_pose(void)
{
  mscr_system *s = axes(10.0, 20.0, 30.0);
  /* A quarter turn about z: the clamp's x is the system's y. */
  const double r[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  mscr_field_limit *plain = mscr_field_limit_at(s, CENTRE), *turned = mscr_field_limit_at_pose(s, CENTRE, r);
  CHECK(plain && turned);
  const double dirs[4][3] = {{1, 0, 0}, {0, 1, 0}, {0.3, -0.4, 0.5}, {-1, 2, 0.1}};
  for (int k = 0; k < 4; k++) {
    const double *d = dirs[k];
    const double rd[3] = {-d[1], d[0], d[2]};
    CHECK(same(mscr_field_limit_along(plain, d), mscr_system_max_field_along(s, CENTRE, d)));
    CHECK_NEAR(mscr_field_limit_along(turned, d), mscr_system_max_field_along(s, CENTRE, rd), 1e-15);
  }
  /* Along the clamp's x (the system's y): 2 mT/A * 20 A. */
  CHECK_NEAR(mscr_field_limit_along(turned, dirs[0]), 0.04, 1e-15);
  const double bad[9] = {1, 0, 0, 0, NAN, 0, 0, 0, 1};
  CHECK(mscr_field_limit_at_pose(s, CENTRE, bad) == NULL);
  /* The cap: max_field without a limit, the smaller of both with one. */
  CHECK(same(mscr_field_cap(NULL, 0.08, 0.3, 0.2), 0.08));
  CHECK_NEAR(mscr_field_cap(plain, 0.08, 0.0, 0.0), 0.02 * (1.0 - MSCR_FIELD_CAP_MARGIN), 1e-17);
  CHECK_NEAR(mscr_field_cap(plain, 0.01, 0.0, 0.0), 0.01, 0.0);
  const double ii[3] = {10.0, 20.0, 30.0};
  CHECK_NEAR(mscr_field_cap(plain, 0.08, 1.0, 0.7), box_limit(ii, 1.0, 0.7), 1e-15);
  mscr_field_limit_free(turned);
  mscr_field_limit_free(plain);
  mscr_system_free(s);
}

typedef struct {
  mscr_material m;
  mscr_params p;
  mscr_rod *rod;
  mscr_scratch *w;
  mscr_state *state;
} fixture;

static void open_fixture(fixture *f)
{
  mscr_material_default(&f->m);
  mscr_params_default(&f->p);
  if (mscr_rod_from_design(&f->m, OPTIMUM, 10, &f->p, &f->rod, NULL, 0) != MSCR_OK) exit(EXIT_FAILURE);
  f->w = mscr_scratch_alloc(f->rod->n_elements);
  f->state = mscr_state_alloc(f->rod->n_elements);
  if (!f->w || !f->state) exit(EXIT_FAILURE);
}

static void close_fixture(fixture *f)
{
  mscr_state_free(f->state);
  mscr_scratch_free(f->w);
  mscr_rod_free(f->rod);
}

/* The tip of a fresh ramp at (b, psi) is within tol of the target. */
static int lands(fixture *f, double b, double psi, double tx, double ty, double tol)
{
  mscr_state *st = mscr_state_alloc(f->rod->n_elements);
  const int ok = st && mscr_shape_solve(f->rod, b, psi, &f->p, f->w, st) == MSCR_OK &&
                 hypot(st->tip_x - tx, st->tip_y - ty) <= tol;
  mscr_state_free(st);
  return ok;
}

static void test_reach(fixture *f)
{
  /* The target: the tip at 20 mT and 60 degrees. */
  mscr_state *st = f->state;
  CHECK_STATUS(mscr_shape_solve(f->rod, 0.02, 60.0 * DEG, &f->p, f->w, st), MSCR_OK);
  const double tx = st->tip_x, ty = st->tip_y;
  mscr_reach_spec spec;
  mscr_reach_spec_default(&spec);
  mscr_reach_result ideal, r;
  CHECK_STATUS(mscr_reach(f->rod, tx, ty, &spec, &f->p, f->w, &ideal, NULL), MSCR_OK);
  const double b_star = ideal.field, psi_star = ideal.field_angle;
  CHECK(b_star > 0.005 && b_star <= 0.02 + 1e-6);

  /* A limit that never binds (2 mT/A * 45 A = 90 mT on the axes, more elsewhere): the ideal answer to the bit. */
  mscr_system *wide = axes(45.0, 45.0, 45.0);
  mscr_field_limit *l = mscr_field_limit_at(wide, CENTRE);
  spec.field_limit = l;
  CHECK_STATUS(mscr_reach(f->rod, tx, ty, &spec, &f->p, f->w, &r, NULL), MSCR_OK);
  CHECK(same(r.field, ideal.field) && same(r.field_angle, ideal.field_angle) && same(r.tip_x, ideal.tip_x) &&
        same(r.tip_y, ideal.tip_y) && same(r.distance, ideal.distance));
  mscr_field_limit_free(l);
  mscr_system_free(wide);

  /* A cube whose corner is below B*: every feasible field is below the smallest field that reaches the target. */
  const double i_small = 0.9 * b_star / (sqrt(3.0) * GAIN);
  const double small[3] = {i_small, i_small, i_small};
  mscr_system *cube = axes(i_small, i_small, i_small);
  l = mscr_field_limit_at(cube, CENTRE);
  spec.field_limit = l;
  CHECK_STATUS(mscr_reach(f->rod, tx, ty, &spec, &f->p, f->w, &r, f->state), MSCR_ECURRENT);
  CHECK(!r.reachable && r.distance > spec.tolerance);
  CHECK_MSG(r.field <= box_limit(small, r.field_angle, 0.0) * (1.0 + 1e-12), "%g T above the limit %g T", r.field,
            box_limit(small, r.field_angle, 0.0));
  /* Its tip is the forward solve of its field, and the state is that state. */
  CHECK(lands(f, r.field, r.field_angle, r.tip_x, r.tip_y, 1e-12));
  CHECK_NEAR(f->state->tip_x, r.tip_x, 0.0);
  CHECK_NEAR(hypot(r.tip_x - tx, r.tip_y - ty), r.distance, 1e-15);
  /* The goal (the planar reach through mscr_goal_reach) says the same. */
  mscr_goal_spec g;
  mscr_goal_spec_default(&g, &f->m);
  g.space.reach.field_limit = l;
  mscr_catheter *kit = mscr_catheter_alloc(f->rod, &g.space.shaft, 0.0);
  CHECK(kit != NULL);
  mscr_goal_result out;
  const double target[3] = {tx, ty, 0.0};
  char why[256] = "";
  CHECK_STATUS(mscr_goal_reach(kit, target, &g, &f->p, &out, why, sizeof why), MSCR_ECURRENT);
  CHECK_MSG(out.planar && !out.reach.reachable && same(out.reach.field, r.field),
            "planar %d reachable %d field %.17g vs %.17g", out.planar, out.reach.reachable, out.reach.field, r.field);
  mscr_catheter_free(kit);
  mscr_field_limit_free(l);
  mscr_system_free(cube);

  /* A limit that binds along the answer's direction alone (the y coil short): a feasible answer landing on the
   * target by a fresh ramp, or MSCR_ECURRENT with a feasible nearest tip. */
  const double iy = 0.9 * b_star * fabs(sin(psi_star)) / GAIN;
  const double box[3] = {45.0, iy, 45.0};
  mscr_system *flat = axes(box[0], box[1], box[2]);
  l = mscr_field_limit_at(flat, CENTRE);
  spec.field_limit = l;
  CHECK_NEAR(box_limit(box, psi_star, 0.0), 0.9 * b_star * (1.0 - MSCR_FIELD_CAP_MARGIN), 1e-15);
  const mscr_status s = mscr_reach(f->rod, tx, ty, &spec, &f->p, f->w, &r, NULL);
  CHECK(s == MSCR_OK || s == MSCR_ECURRENT);
  CHECK_MSG(r.field <= box_limit(box, r.field_angle, 0.0) * (1.0 + 1e-12), "%g T above the limit %g T", r.field,
            box_limit(box, r.field_angle, 0.0));
  if (s == MSCR_OK) {
    CHECK(r.reachable && r.field > b_star);
    CHECK(lands(f, r.field, r.field_angle, tx, ty, spec.tolerance));
  }
  printf("reach: ideal %.6g mT at %.3f deg; y coil at %.4g A: %s, %.6g mT at %.3f deg (limit %.6g mT there)\n",
         b_star * 1e3, psi_star / DEG, iy, mscr_strerror(s), r.field * 1e3, r.field_angle / DEG,
         box_limit(box, r.field_angle, 0.0) * 1e3);
  mscr_field_limit_free(l);
  mscr_system_free(flat);
}

static void test_force(fixture *f)
{
  mscr_state *start = mscr_state_alloc(f->rod->n_elements);
  CHECK_STATUS(mscr_shape_solve(f->rod, 0.01, 45.0 * DEG, &f->p, f->w, start), MSCR_OK);
  /* The cap along 45 degrees of a cube of 10 A: 2 mT/A * 10 A / cos 45 = 28.28 mT. */
  mscr_system *cube = axes(10.0, 10.0, 10.0);
  mscr_field_limit *l = mscr_field_limit_at(cube, CENTRE);
  const double ten[3] = {10.0, 10.0, 10.0}, cap = box_limit(ten, 45.0 * DEG, 0.0);
  CHECK_NEAR(cap, 0.02 * sqrt(2.0) * (1.0 - MSCR_FIELD_CAP_MARGIN), 1e-16);
  mscr_force_result at_cap, full, r;
  /* The forces available up to the cap and up to 80 mT, with a force no field makes. */
  CHECK_STATUS(mscr_force(f->rod, start, 100.0, cap, &f->p, f->w, &at_cap, NULL), MSCR_EUNATTAINABLE);
  CHECK_STATUS(mscr_force(f->rod, start, 100.0, 0.08, &f->p, f->w, &full, NULL), MSCR_EUNATTAINABLE);
  CHECK(full.force > at_cap.force);
  /* Between them: beyond the coils, with B2 exactly at the LP's cap and the largest force within it. */
  const double between = 0.5 * (at_cap.force + full.force);
  CHECK_STATUS(mscr_force_within(f->rod, start, between, 0.08, l, 0.0, &f->p, f->w, &r, NULL), MSCR_ECURRENT);
  CHECK_NEAR(r.field2, cap, 1e-15);
  CHECK(same(r.field2, mscr_field_cap(l, 0.08, 45.0 * DEG, 0.0)));
  CHECK(same(r.force, at_cap.force) && !r.attainable);
  /* The coils make that B2: the backward model's currents, which reproduce it through the forward model. */
  double b2[3], currents[3], made[3];
  mscr_space_field_vector(r.field2, 45.0 * DEG, 0.0, b2);
  CHECK_STATUS(mscr_system_currents(cube, CENTRE, b2, 0, currents, NULL, NULL, 0), MSCR_OK);
  mscr_system_field(cube, CENTRE, currents, made, NULL);
  for (int k = 0; k < 3; k++) CHECK_NEAR(made[k], b2[k], 1e-15);
  CHECK(fabs(currents[0]) <= 10.0 && fabs(currents[1]) <= 10.0 && fabs(currents[0]) > 10.0 * (1.0 - 1e-8));
  /* Within the limit: mscr_force's answer to the bit. */
  mscr_force_result plain;
  CHECK_STATUS(mscr_force_within(f->rod, start, 0.5 * at_cap.force, 0.08, l, 0.0, &f->p, f->w, &r, NULL), MSCR_OK);
  CHECK_STATUS(mscr_force(f->rod, start, 0.5 * at_cap.force, 0.08, &f->p, f->w, &plain, NULL), MSCR_OK);
  CHECK(same(r.field2, plain.field2) && same(r.force, plain.force));
  /* Beyond 80 mT too: unattainable, as mscr_force says, not the coils' fault. */
  CHECK_STATUS(mscr_force_within(f->rod, start, 100.0, 0.08, l, 0.0, &f->p, f->w, &r, NULL), MSCR_EUNATTAINABLE);
  CHECK_NEAR(r.field2, cap, 1e-15);
  /* No limit: mscr_force itself. */
  CHECK_STATUS(mscr_force_within(f->rod, start, 100.0, 0.08, NULL, 0.0, &f->p, f->w, &r, NULL), MSCR_EUNATTAINABLE);
  CHECK(same(r.field2, full.field2) && same(r.force, full.force));
  /* A start above the cap (a cube of 2 A: 5.66 mT along 45 degrees). */
  mscr_system *tiny = axes(2.0, 2.0, 2.0);
  mscr_field_limit *lt = mscr_field_limit_at(tiny, CENTRE);
  CHECK_STATUS(mscr_force_within(f->rod, start, 0.01, 0.08, lt, 0.0, &f->p, f->w, &r, NULL), MSCR_ECURRENT);
  CHECK(!r.attainable && r.force == 0.0 && r.field2 < start->field);
  mscr_field_limit_free(lt);
  mscr_system_free(tiny);
  mscr_field_limit_free(l);
  mscr_system_free(cube);
  mscr_state_free(start);
}

static void test_space_reach(fixture *f)
{
  /* A target out of the plane: the tip at 20 mT, 60 degrees, turned 30 degrees about x. */
  CHECK_STATUS(mscr_shape_solve(f->rod, 0.02, 60.0 * DEG, &f->p, f->w, f->state), MSCR_OK);
  double target[3];
  mscr_space_from_plane(f->state->tip_x, f->state->tip_y, 30.0 * DEG, target);
  mscr_space_reach_spec spec;
  mscr_space_reach_spec_default(&spec, &f->m);
  mscr_space_reach_result ideal, r;
  char why[256];
  CHECK_STATUS(mscr_space_reach(f->rod, target, &spec, &f->p, &ideal, why, sizeof why), MSCR_OK);
  mscr_system *wide = axes(45.0, 45.0, 45.0);
  mscr_field_limit *l = mscr_field_limit_at(wide, CENTRE);
  spec.reach.field_limit = l;
  CHECK_STATUS(mscr_space_reach(f->rod, target, &spec, &f->p, &r, why, sizeof why), MSCR_OK);
  CHECK(same(r.field, ideal.field) && same(r.field_angle, ideal.field_angle) && same(r.azimuth, ideal.azimuth));
  mscr_field_limit_free(l);
  mscr_system_free(wide);
  const double i_small = 0.9 * ideal.field / (sqrt(3.0) * GAIN);
  const double small[3] = {i_small, i_small, i_small};
  mscr_system *cube = axes(i_small, i_small, i_small);
  l = mscr_field_limit_at(cube, CENTRE);
  spec.reach.field_limit = l;
  CHECK_STATUS(mscr_space_reach(f->rod, target, &spec, &f->p, &r, why, sizeof why), MSCR_ECURRENT);
  CHECK(!r.reachable && r.field <= box_limit(small, r.field_angle, r.azimuth) * (1.0 + 1e-12));
  CHECK_NEAR(r.azimuth, 30.0 * DEG, 1e-12);
  mscr_field_limit_free(l);
  mscr_system_free(cube);
}

static const mscr_path_point *path_point(mscr_path_point *q, double b, double psi, double alpha)
{
  *q = (mscr_path_point){.field = b, .field_angle = psi, .azimuth = alpha, .advance = 0.0};
  return q;
}

/* Every waypoint's currents make its field at the clamp (turned by r into the system's frame) within the limits. */
static void check_track_currents(const mscr_system *sys, const double r[9], const mscr_path_track *t,
                                 const double limits[3])
{
  CHECK(t->currents != NULL && t->n_coils == 3);
  if (!t->currents) return;
  double worst = 0.0, over = 0.0;
  for (size_t i = 0; i < t->n_waypoints; i++) {
    const double *b = t->waypoints[i].field_vector, *c = t->currents + 3 * i;
    const double in_system[3] = {r[0] * b[0] + r[1] * b[1] + r[2] * b[2], r[3] * b[0] + r[4] * b[1] + r[5] * b[2],
                                 r[6] * b[0] + r[7] * b[1] + r[8] * b[2]};
    double made[3];
    mscr_system_field(sys, CENTRE, c, made, NULL);
    for (int k = 0; k < 3; k++) {
      worst = fmax(worst, fabs(made[k] - in_system[k]));
      over = fmax(over, fabs(c[k]) - limits[k]);
    }
  }
  CHECK_MSG(worst <= 1e-12, "a waypoint's currents make its field to %g T", worst);
  CHECK_MSG(over <= 0.0, "a current %g A beyond its limit", over);
}

static void test_paths(fixture *f)
{
  /* The clamp turned 45 degrees about x: the system's y and z are the clamp's diagonals y +- z. */
  const double c = sqrt(0.5);
  const double r[9] = {1, 0, 0, 0, c, -c, 0, c, c};
  const double limits[3] = {45.0, 3.5, 3.5};
  mscr_system *sys = axes(limits[0], limits[1], limits[2]);
  mscr_path_spec spec;
  mscr_path_spec_default(&spec, &f->m);
  spec.system = sys;
  memcpy(spec.clamp_rotation, r, sizeof r);
  /* From 10 mT at 60 degrees in the x-y plane to the same in the x-z plane: both feasible (6.1 mT along y and z of
   * the system, 7 mT allowed); the great circle between them passes (5, 6.1, 6.1) mT, 8.7 mT along the system's z. */
  const mscr_path_start start = {.at = {.field = 0.01, .field_angle = 60.0 * DEG, .azimuth = 0.0}, .tip_angle = NAN};
  mscr_path_goal goal = {.by_target = 0};
  path_point(&goal.at, 0.01, 60.0 * DEG, 90.0 * DEG);
  mscr_path_plan *plan = NULL;
  char why[512] = "";
  CHECK_STATUS(mscr_path_plan_compute(f->rod, &start, &goal, MSCR_ROUTE_GREAT_CIRCLE, &spec, &f->p, &plan, why,
                                      sizeof why),
               MSCR_ECURRENT);
  CHECK(plan == NULL && strstr(why, "beyond the coils of Axes") != NULL);
  printf("great circle: %s\n", why);
  /* Without the system the same route is a plan. */
  mscr_path_spec ideal = spec;
  ideal.system = NULL;
  CHECK_STATUS(mscr_path_plan_compute(f->rod, &start, &goal, MSCR_ROUTE_GREAT_CIRCLE, &ideal, &f->p, &plan, why,
                                      sizeof why),
               MSCR_OK);
  CHECK(plan && plan->track->currents == NULL && plan->track->n_coils == 0);
  mscr_path_plan_free(plan);
  plan = NULL;
  /* Auto routes within the coils. */
  const mscr_status st =
      mscr_path_plan_compute(f->rod, &start, &goal, MSCR_ROUTE_AUTO, &spec, &f->p, &plan, why, sizeof why);
  CHECK_MSG(st == MSCR_OK && plan, "%s: %s", mscr_strerror(st), why);
  if (plan) {
    CHECK(plan->route != MSCR_ROUTE_GREAT_CIRCLE && plan->safe);
    check_track_currents(sys, r, plan->track, limits);
    for (size_t i = 0; i < plan->n_candidates; i++)
      if (plan->candidates[i].route == MSCR_ROUTE_GREAT_CIRCLE) CHECK(!plan->candidates[i].within_limits);
    printf("auto: %s, %zu waypoints, %.4g s\n", mscr_route_name(plan->route), plan->track->n_waypoints,
           plan->track->duration);
  }
  mscr_path_plan_free(plan);
  plan = NULL;

  /* The current slew: on the direct route each step's largest current change is at most rate x its time (the
   * currents of three coils are linear in the field, and the time of a piece too), and the path is slower. */
  CHECK_STATUS(mscr_path_plan_compute(f->rod, &start, &goal, MSCR_ROUTE_DIRECT, &spec, &f->p, &plan, why, sizeof why),
               MSCR_OK);
  const double fast = plan ? plan->track->duration : NAN;
  mscr_path_plan_free(plan);
  plan = NULL;
  spec.max_current_rate = 2.0;
  CHECK_STATUS(mscr_path_plan_compute(f->rod, &start, &goal, MSCR_ROUTE_DIRECT, &spec, &f->p, &plan, why, sizeof why),
               MSCR_OK);
  if (plan) {
    const mscr_path_track *t = plan->track;
    check_track_currents(sys, r, t, limits);
    double worst = 0.0, total = 0.0;
    for (size_t i = 1; i < t->n_waypoints; i++) {
      double di = 0.0;
      for (int k = 0; k < 3; k++) di = fmax(di, fabs(t->currents[3 * i + k] - t->currents[3 * (i - 1) + k]));
      worst = fmax(worst, di - spec.max_current_rate * (t->waypoints[i].time - t->waypoints[i - 1].time));
    }
    /* The whole change of the slowest coil at 2 A/s bounds the duration from below. */
    for (int k = 0; k < 3; k++)
      total = fmax(total, fabs(t->currents[3 * (t->n_waypoints - 1) + k] - t->currents[k]));
    CHECK_MSG(worst <= 1e-9, "a step changes a current %g A faster than the slew allows", worst);
    CHECK(t->duration >= total / spec.max_current_rate * (1.0 - 1e-12) && t->duration > fast);
    printf("slew: direct %.4g s without, %.4g s at 2 A/s (the largest coil's change %.4g A)\n", fast, t->duration,
           total);
  }
  mscr_path_plan_free(plan);
  plan = NULL;
  /* A start beyond the coils: refused. */
  const mscr_path_start beyond = {.at = {.field = 0.02, .field_angle = 60.0 * DEG, .azimuth = 0.0},
                                  .tip_angle = NAN};
  CHECK_STATUS(mscr_path_plan_compute(f->rod, &beyond, &goal, MSCR_ROUTE_AUTO, &spec, &f->p, &plan, why, sizeof why),
               MSCR_ECURRENT);
  CHECK(plan == NULL && strstr(why, "start field") != NULL);
  /* The follower refuses legs that leave the coils at their first field beyond them. */
  mscr_path_leg leg = {.kind = MSCR_LEG_GREAT_CIRCLE, .to = goal.at};
  mscr_path_track *t = NULL;
  CHECK_STATUS(mscr_path_follow(f->rod, &start, &leg, 1, &spec, &f->p, &t, why, sizeof why), MSCR_ECURRENT);
  CHECK(t == NULL);
  leg.kind = MSCR_LEG_LINE;
  CHECK_STATUS(mscr_path_follow(f->rod, &start, &leg, 1, &spec, &f->p, &t, why, sizeof why), MSCR_OK);
  if (t) check_track_currents(sys, r, t, limits);
  mscr_path_track_free(t);
  mscr_system_free(sys);
}

static void test_workspace_map(fixture *f)
{
  mscr_workspace_map_spec ms;
  mscr_workspace_map_spec_default(&ms);
  ms.field_step = 4e-3;
  ms.angle_step = 4.0 * DEG;
  mscr_workspace_map *ideal = NULL, *cut = NULL;
  CHECK_STATUS(mscr_workspace_map_compute(f->rod, &ms, &f->p, &ideal, NULL, 0), MSCR_OK);
  /* 20 mT along x, 10 mT along y: symmetric about the x-z plane. */
  const double box[3] = {10.0, 5.0, 45.0};
  mscr_system *sys = axes(box[0], box[1], box[2]);
  mscr_field_limit *l = mscr_field_limit_at(sys, CENTRE);
  ms.field_limit = l;
  CHECK_STATUS(mscr_workspace_map_compute(f->rod, &ms, &f->p, &cut, NULL, 0), MSCR_OK);
  CHECK(cut && cut->spec.field_limit == NULL);
  if (ideal && cut) {
    CHECK(cut->n_fields == ideal->n_fields && cut->n_angles == ideal->n_angles);
    size_t kept = 0, dropped = 0, bad = 0, bad_force = 0;
    for (size_t i = 0; i < ideal->n_fields * ideal->n_angles; i++) {
      const mscr_workspace_map_sample *a = &ideal->samples[i], *b = &cut->samples[i];
      const double cap = box_limit(box, a->field_angle, 0.0);
      if (a->field <= fmin(cap, 0.08)) {
        kept++;
        if (!(b->status == a->status && same(b->tip_x, a->tip_x) && same(b->tip_y, a->tip_y) &&
              same(b->tip_angle, a->tip_angle)))
          bad++;
        /* Step 2 stops at the cap: its force is at most the ideal one (raised to 80 mT), reached by the cap. */
        if (isfinite(b->force) && !(b->force_field <= cap * (1.0 + 1e-12) && b->force <= a->force * (1.0 + 1e-9))) {
          if (bad_force++ < 3)
            fprintf(stderr, "sample %.4g mT %.4g deg: force %.6g N at %.6g mT (cap %.6g), ideal %.6g N at %.6g mT\n",
                    a->field * 1e3, a->field_angle / DEG, b->force, b->force_field * 1e3, cap * 1e3, a->force,
                    a->force_field * 1e3);
        }
      } else {
        dropped++;
        if (!(b->status == MSCR_ECURRENT && isnan(b->tip_x) && isnan(b->force))) bad++;
      }
    }
    CHECK_MSG(bad == 0, "%zu samples differ from the ideal map cut at the limit", bad);
    CHECK_MSG(bad_force == 0, "%zu samples' forces are not from B2 within the limit", bad_force);
    CHECK(kept > 0 && dropped > 0 && cut->step1_failures == ideal->step1_failures);
    CHECK(cut->reachable_area < ideal->reachable_area && cut->force_capable_area <= ideal->force_capable_area);
    printf("workspace map: %zu samples kept, %zu cut; reachable area %.4g -> %.4g mm^2, force-capable %.4g -> %.4g "
           "mm^2\n",
           kept, dropped, ideal->reachable_area * 1e6, cut->reachable_area * 1e6, ideal->force_capable_area * 1e6,
           cut->force_capable_area * 1e6);
  }
  mscr_workspace_map_free(cut);
  mscr_workspace_map_free(ideal);
  mscr_field_limit_free(l);
  mscr_system_free(sys);
}

int main(void)
{
  test_limit_at_pose();
  fixture f;
  open_fixture(&f);
  test_reach(&f);
  test_force(&f);
  test_space_reach(&f);
  test_paths(&f);
  test_workspace_map(&f);
  close_fixture(&f);
  return mscr_test_report("test_system_planning");
}
