/* Reach with currents against truth. A target made by the 3-D tip of known currents is reached with those currents:
 * for three coils the answer is unique, so the currents come back to what the target's precision allows; for eight
 * coils the answer's currents are the least-norm currents of its field at the clamp (the documented rule) and its
 * tip lands on the target in a fresh 3-D solve. A target that only currents beyond the limits reach is refused with
 * MSCR_ECURRENT and a tip within them; one beyond max_field, or beyond the rod's length, with MSCR_EUNREACHABLE. A
 * press returns currents that are the answer's scaled, whose fresh contact solve presses with the force asked. The
 * uniform model's tip and error are those of a planar solve of the answer's field at the clamp. The ideal system and
 * bad targets are refused. */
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

static mscr_system *example(const char *name, int limits)
{
  char cal[1200], lim[1200], why[512] = "";
  snprintf(cal, sizeof cal, "%s/config/systems/%s.yaml", mscr_test_source_dir(), name);
  snprintf(lim, sizeof lim, "%s/config/systems/%s_limits.yaml", mscr_test_source_dir(), name);
  mscr_system *s = NULL;
  if (mscr_system_load(cal, limits ? lim : NULL, &s, why, sizeof why) != MSCR_OK) {
    fprintf(stderr, "%s: %s\n", name, why);
    exit(EXIT_FAILURE);
  }
  return s;
}

static double dist3(const double a[3], const double b[3])
{
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

typedef struct {
  const mscr_rod *rod;
  mscr_params p;
  mscr_rod3_work *w;
  mscr_state3 *state, *pressed;
} fixture;

/* The 3-D tip of the currents of the clamp field b (clamp frame) at the clamp pose. */
static int tip_of_field(fixture *fx, const mscr_system *s, const double clamp[3], const double rot[9],
                        const double b[3], double *currents, double tip[3])
{
  const double bs[3] = {rot[0] * b[0] + rot[1] * b[1] + rot[2] * b[2], rot[3] * b[0] + rot[4] * b[1] + rot[5] * b[2],
                        rot[6] * b[0] + rot[7] * b[1] + rot[8] * b[2]};
  if (mscr_system_currents(s, clamp, bs, 0, currents, NULL, NULL, 0) != MSCR_OK) return 0;
  mscr_field3_system fs;
  mscr_field3_system_set(&fs, s, clamp, rot, currents);
  const mscr_field3 f = {mscr_field3_system_eval, &fs};
  if (mscr_rod3_solve(fx->rod, &f, NULL, NULL, &fx->p, fx->w, fx->state, NULL, 0) != MSCR_OK) return 0;
  memcpy(tip, fx->state->tip, 3 * sizeof *tip);
  return 1;
}

/* The reach spec in the system s with the clamp at (x, y, 0) m turned by roll_deg about x: the defaults, and the
 * coils' field limit there, which the caller frees. */
static mscr_field_limit *spec_in(mscr_rod3_reach_spec *spec, const mscr_material *m, const mscr_system *s, double x,
                                 double y, double roll_deg)
{
  mscr_rod3_reach_spec_default(spec, m);
  spec->system = s;
  spec->clamp[0] = x;
  spec->clamp[1] = y;
  mscr_rotation_rpy(roll_deg * M_PI / 180.0, 0.0, 0.0, spec->rotation);
  mscr_field_limit *limit = mscr_field_limit_at_pose(s, spec->clamp, spec->rotation);
  spec->space.reach.field_limit = limit;
  return limit;
}

static void check_round_trip(fixture *fx, const char *name, const mscr_material *m, double strength, double psi,
                             double alpha, double roll_deg)
{
  mscr_system *s = example(name, 1);
  const size_t n = mscr_system_coil_count(s);
  mscr_rod3_reach_spec spec;
  mscr_field_limit *limit = spec_in(&spec, m, s, -0.015, 0.003, roll_deg);
  spec.space.reach.tolerance = 1e-9;

  double b[3], truth[MSCR_SYSTEM_COILS_MAX], target[3];
  mscr_space_field_vector(strength, psi, alpha, b);
  CHECK(tip_of_field(fx, s, spec.clamp, spec.rotation, b, truth, target));

  mscr_rod3_reach_result r;
  char why[512] = "";
  CHECK_STATUS(mscr_rod3_reach(fx->rod, target, &spec, &fx->p, &r, why, sizeof why), MSCR_OK);
  CHECK_MSG(r.reachable && r.distance <= 1e-9, "%s: distance %.3g m (%s)", name, r.distance, why);
  CHECK(r.n_currents == n);
  /* A fresh solve of the answer's currents lands on the target. */
  mscr_field3_system fs;
  mscr_field3_system_set(&fs, s, spec.clamp, spec.rotation, r.currents);
  const mscr_field3 f = {mscr_field3_system_eval, &fs};
  CHECK_STATUS(mscr_rod3_solve(fx->rod, &f, NULL, NULL, &fx->p, fx->w, fx->state, NULL, 0), MSCR_OK);
  CHECK_MSG(dist3(fx->state->tip, target) <= 2e-9, "%s: fresh tip %.3g m from the target", name,
            dist3(fx->state->tip, target));
  /* The currents: the rule's. For three coils they are the truth (unique); for more, the least-norm currents of the
   * answer's clamp field. The field at the clamp is b's to what the tip's 1e-9 m allows. */
  double rule[MSCR_SYSTEM_COILS_MAX];
  const double *rt = spec.rotation, *fv = r.field_vector;
  const double bs[3] = {rt[0] * fv[0] + rt[1] * fv[1] + rt[2] * fv[2], rt[3] * fv[0] + rt[4] * fv[1] + rt[5] * fv[2],
                        rt[6] * fv[0] + rt[7] * fv[1] + rt[8] * fv[2]};
  CHECK_STATUS(mscr_system_currents(s, spec.clamp, bs, 0, rule, NULL, NULL, 0), MSCR_OK);
  double worst_rule = 0.0, worst_truth = 0.0;
  for (size_t k = 0; k < n; k++) {
    worst_rule = fmax(worst_rule, fabs(rule[k] - r.currents[k]));
    worst_truth = fmax(worst_truth, fabs(truth[k] - r.currents[k]));
    CHECK(fabs(r.currents[k]) <= mscr_system_max_current(s, k));
  }
  CHECK_MSG(worst_rule <= 1e-9, "%s: currents %.3g A from the rule's", name, worst_rule);
  CHECK_MSG(dist3(r.field_vector, b) <= 1e-8 * strength, "%s: field %.3g T from the truth", name,
            dist3(r.field_vector, b));
  if (n == 3) CHECK_MSG(worst_truth <= 1e-5, "%s: currents %.3g A from the unique ones", name, worst_truth);
  /* The answer's state is that fresh solve, to the last digit, with the answer's verdict. */
  mscr_rod3_reach_result rs;
  mscr_state3 *answer = NULL;
  CHECK_STATUS(mscr_rod3_reach_state(fx->rod, target, &spec, &fx->p, &rs, &answer, why, sizeof why), MSCR_OK);
  CHECK(answer != NULL && memcmp(rs.currents, r.currents, sizeof r.currents) == 0);
  if (answer) {
    CHECK(answer->n_points == fx->state->n_points &&
          memcmp(answer->point, fx->state->point, 3 * answer->n_points * sizeof *answer->point) == 0);
    CHECK(memcmp(answer->tip, r.tip, sizeof r.tip) == 0 && answer->stable == r.stable &&
          answer->stable == fx->state->stable);
  }
  mscr_state3_free(answer);
  /* The uniform model's tip: the planar solve of the answer's field at the clamp. */
  double strength2, psi2, alpha2, ut[3];
  mscr_space_field_of_vector(r.field_vector, &strength2, &psi2, &alpha2);
  mscr_scratch *sc = mscr_scratch_alloc(fx->rod->n_elements);
  mscr_state *planar = mscr_state_alloc(fx->rod->n_elements);
  CHECK_STATUS(mscr_shape_solve(fx->rod, strength2, psi2, &fx->p, sc, planar), MSCR_OK);
  mscr_space_from_plane(planar->tip_x, planar->tip_y, alpha2, ut);
  CHECK_NEAR(dist3(ut, r.uniform_tip), 0.0, 1e-12);
  CHECK_NEAR(r.uniform_error, dist3(r.uniform_tip, r.tip), 1e-15);
  /* The field changes along the rod: the uniform model is off, and its own answer misses the target. */
  CHECK_MSG(r.uniform_error > 1e-5 && r.uniform_miss > 1e-5, "%s: uniform error %.3g m, miss %.3g m", name,
            r.uniform_error, r.uniform_miss);
  printf("%s: 3-D reach in %u solves; the uniform model's tip is %.3f mm off, its answer misses by %.3f mm\n", name,
         r.solves, 1e3 * r.uniform_error, 1e3 * r.uniform_miss);

  /* Press with a force the currents' rise can reach: the answer's currents scaled, and a fresh contact presses so. */
  spec.space.press_force = 0.002;
  CHECK_STATUS(mscr_rod3_reach(fx->rod, target, &spec, &fx->p, &r, why, sizeof why), MSCR_OK);
  CHECK(r.pressable && r.press_scale > 1.0);
  for (size_t k = 0; k < n; k++) {
    CHECK_NEAR(r.press_currents[k], r.press_scale * r.currents[k], 1e-12 * fabs(r.press_currents[k]) + 1e-15);
    CHECK(fabs(r.press_currents[k]) <= mscr_system_max_current(s, k) * (1.0 + 1e-12));
  }
  mscr_field3_system_set(&fs, s, spec.clamp, spec.rotation, r.currents);
  mscr_field3_system fp;
  mscr_field3_system_set(&fp, s, spec.clamp, spec.rotation, r.press_currents);
  const mscr_field3 fpress = {mscr_field3_system_eval, &fp};
  CHECK_STATUS(mscr_rod3_solve(fx->rod, &f, NULL, NULL, &fx->p, fx->w, fx->state, NULL, 0), MSCR_OK);
  CHECK_STATUS(mscr_rod3_contact(fx->rod, &fpress, fx->state, &f, &fx->p, fx->w, fx->pressed, NULL, 0), MSCR_OK);
  const double force =
      sqrt(fx->pressed->force[0] * fx->pressed->force[0] + fx->pressed->force[1] * fx->pressed->force[1] +
           fx->pressed->force[2] * fx->pressed->force[2]);
  CHECK_NEAR(force, 0.002, 1e-8);
  CHECK_NEAR(dist3(fx->pressed->tip, fx->state->tip), 0.0, 1e-12);
  /* A force beyond the limits' reach: unattainable, with the largest force at the largest rise. */
  spec.space.press_force = 10.0;
  CHECK_STATUS(mscr_rod3_reach(fx->rod, target, &spec, &fx->p, &r, why, sizeof why), MSCR_EUNATTAINABLE);
  CHECK(r.reachable && !r.pressable && strstr(why, "N at most") != NULL);
  double top = 0.0;
  for (size_t k = 0; k < n; k++)
    top = fmax(top, fabs(r.press_currents[k]) / mscr_system_max_current(s, k));
  CHECK_NEAR(top, 1.0, 1e-12);

  /* A max_field below the answer's field at the clamp: unreachable within the field limit, as the uniform model
   * (and the planar reach) call a target beyond max_field; the nearest tip within it. */
  spec.space.press_force = 0.0;
  spec.space.reach.max_field = 0.6 * strength;
  mscr_space_reach_result u;
  CHECK_STATUS(mscr_space_reach(fx->rod, target, &spec.space, &fx->p, &u, NULL, 0), MSCR_EUNREACHABLE);
  CHECK_STATUS(mscr_rod3_reach(fx->rod, target, &spec, &fx->p, &r, why, sizeof why), MSCR_EUNREACHABLE);
  CHECK(!r.reachable && r.distance > 1e-6 && strstr(why, "no nearer") != NULL);
  CHECK(sqrt(r.field_vector[0] * r.field_vector[0] + r.field_vector[1] * r.field_vector[1] +
             r.field_vector[2] * r.field_vector[2]) <= 0.6 * strength * (1.0 + 1e-9));
  spec.space.reach.max_field = fx->p.max_field;

  /* mscr_rod3_press's refusals. */
  mscr_rod3_press_result pr;
  CHECK_STATUS(mscr_rod3_press(fx->rod, &fs, fx->state, NAN, &fx->p, fx->w, fx->pressed, &pr, why, sizeof why),
               MSCR_EINVAL);
  CHECK_STATUS(mscr_rod3_press(fx->rod, &fs, fx->state, -1.0, &fx->p, fx->w, fx->pressed, &pr, why, sizeof why),
               MSCR_EINVAL);
  CHECK_STATUS(mscr_rod3_press(fx->rod, &fs, fx->pressed, 0.001, &fx->p, fx->w, fx->state, &pr, why, sizeof why),
               MSCR_EINVAL);

  mscr_field_limit_free(limit);
  mscr_state_free(planar);
  mscr_scratch_free(sc);
  mscr_system_free(s);
}

/* Targets no field reaches, far beyond the rod's length: unreachable (not beyond the limits, which the search meets
 * on its way), with a nearest tip at least the target's distance from the clamp less the rod's length away (the
 * straight rod pointing at it is that near), and that distance finite for a target 1e300 m away. A clamp on a coil's
 * source is refused. */
static void check_out_of_reach(fixture *fx, const mscr_material *m)
{
  mscr_system *s = example("three_coils", 1);
  mscr_rod3_reach_spec spec;
  mscr_field_limit *limit = spec_in(&spec, m, s, -0.015, 0.003, 0.0);
  const double targets[3][3] = {{0.5, 0.0, 0.0}, {0.02, 0.03, 0.0}, {1e300, 1e300, 0.0}};
  for (int t = 0; t < 3; t++) {
    mscr_rod3_reach_result r;
    char why[512] = "";
    const mscr_status st = mscr_rod3_reach(fx->rod, targets[t], &spec, &fx->p, &r, why, sizeof why);
    CHECK_MSG(st == MSCR_EUNREACHABLE, "target %d: status %d (%s)", t, (int)st, why);
    const double origin[3] = {0.0, 0.0, 0.0};
    const double far = hypot(hypot(targets[t][0], targets[t][1]), targets[t][2]);
    CHECK_MSG(!r.reachable && isfinite(r.distance) &&
                  r.distance >= (1.0 - 1e-12) * (far - mscr_rod_unloaded_tip(fx->rod)) &&
                  r.distance >= (1.0 - 1e-12) * (far - dist3(r.tip, origin)),
              "target %d: distance %.17g m, tip %.3g m from the clamp", t, r.distance, dist3(r.tip, origin));
    CHECK_MSG(strstr(why, "inf") == NULL && strstr(why, "no nearer") != NULL, "target %d: %s", t, why);
  }
  /* The clamp on a coil's source (coil_2's dipole, config/systems/three_coils.yaml): no currents make a field there,
   * refused before any solve with the system's sentence. */
  const double source[3] = {0.233395106624, 0.0, -0.0895919873863};
  memcpy(spec.clamp, source, sizeof source);
  mscr_rod3_reach_result r;
  char why[512] = "";
  CHECK_STATUS(mscr_rod3_reach(fx->rod, targets[0], &spec, &fx->p, &r, why, sizeof why), MSCR_EFIELD);
  CHECK_MSG(strstr(why, "at the clamp") != NULL && strstr(why, "undefined") != NULL && r.solves == 0, "%s", why);
  mscr_field_limit_free(limit);
  mscr_system_free(s);
}

/* Over a range of advances the answer's state is that of the rod advanced to the answer's advance; a refusal has
 * none. */
static void check_state_over_range(fixture *fx, const mscr_material *m)
{
  mscr_system *s = example("eight_coils", 1);
  mscr_rod3_reach_spec spec;
  mscr_field_limit *limit = spec_in(&spec, m, s, -0.015, 0.0, 0.0);
  spec.space.advance_max = 0.01;
  double b[3], currents[MSCR_SYSTEM_COILS_MAX], target[3];
  mscr_space_field_vector(0.02, 1.2, 0.4, b);
  CHECK(tip_of_field(fx, s, spec.clamp, spec.rotation, b, currents, target));
  mscr_rod3_reach_result r;
  mscr_state3 *answer = NULL;
  char why[512] = "";
  CHECK_STATUS(mscr_rod3_reach_state(fx->rod, target, &spec, &fx->p, &r, &answer, why, sizeof why), MSCR_OK);
  mscr_rod *adv = NULL;
  CHECK_STATUS(mscr_rod_advance(fx->rod, &spec.space.shaft, r.advance, &adv, NULL, 0), MSCR_OK);
  CHECK(answer && adv && answer->n_points == mscr_space_centerline_points(adv) &&
        memcmp(answer->tip, r.tip, sizeof r.tip) == 0 && dist3(answer->tip, target) <= r.distance);
  printf("over 0 to 10 mm: the answer at the advance %.3g mm, its state of %zu points\n", 1e3 * r.advance,
         answer ? answer->n_points : 0);
  mscr_state3_free(answer);
  mscr_rod_free(adv);
  const double bad[3] = {NAN, 0.0, 0.0};
  mscr_state3 sentinel; /* set to NULL by the refusal */
  answer = &sentinel;
  CHECK_STATUS(mscr_rod3_reach_state(fx->rod, bad, &spec, &fx->p, &r, &answer, why, sizeof why), MSCR_EINVAL);
  CHECK(answer == NULL);
  mscr_field_limit_free(limit);
  mscr_system_free(s);
}

/* A target reached only beyond the limits: made without them, asked with them. */
static void check_beyond_limits(fixture *fx, const mscr_material *m)
{
  mscr_system *free_coils = example("three_coils", 0), *s = example("three_coils", 1);
  mscr_rod3_reach_spec spec;
  mscr_field_limit *limit = spec_in(&spec, m, s, -0.015, 0.0, 0.0);
  double b[3], currents[MSCR_SYSTEM_COILS_MAX], target[3];
  /* 45 mT along z at the clamp: beyond the 35 A of the z coil. */
  mscr_space_field_vector(0.045, M_PI / 2, M_PI / 2, b);
  CHECK(tip_of_field(fx, free_coils, spec.clamp, spec.rotation, b, currents, target));
  CHECK(fabs(currents[2]) > mscr_system_max_current(s, 2));
  mscr_rod3_reach_result r;
  char why[512] = "";
  const mscr_status st = mscr_rod3_reach(fx->rod, target, &spec, &fx->p, &r, why, sizeof why);
  CHECK_MSG(st == MSCR_ECURRENT, "status %d (%s)", (int)st, why);
  CHECK(!r.reachable && r.distance > 1e-6);
  for (size_t k = 0; k < 3; k++)
    CHECK(fabs(r.currents[k]) <= mscr_system_max_current(s, k) * (1.0 + 1e-12));
  mscr_field_limit_free(limit);
  mscr_system_free(s);
  mscr_system_free(free_coils);
}

int main(void)
{
  mscr_material m;
  mscr_material_default(&m);
  fixture fx;
  mscr_params_default(&fx.p);
  fx.p.scheme = MSCR_SCHEME_SECOND_ORDER;
  mscr_rod *rod = NULL;
  char why[512] = "";
  if (mscr_rod_from_design(&m, OPTIMUM, 10, &fx.p, &rod, why, sizeof why) != MSCR_OK) {
    fprintf(stderr, "%s\n", why);
    return EXIT_FAILURE;
  }
  fx.rod = rod;
  const size_t np = mscr_space_centerline_points(rod);
  fx.w = mscr_rod3_work_alloc(rod->n_elements);
  fx.state = mscr_state3_alloc(rod->n_elements, np);
  fx.pressed = mscr_state3_alloc(rod->n_elements, np);

  check_round_trip(&fx, "three_coils", &m, 0.02, 1.5, 0.3, 0.0);
  check_round_trip(&fx, "three_coils", &m, 0.018, 1.2, -0.5, 30.0);
  check_round_trip(&fx, "eight_coils", &m, 0.02, 1.5, 0.3, 0.0);
  check_round_trip(&fx, "eight_coils", &m, 0.025, 2.0, 1.0, -20.0);
  check_beyond_limits(&fx, &m);
  check_out_of_reach(&fx, &m);
  check_state_over_range(&fx, &m);

  /* Refusals. */
  mscr_rod3_reach_spec spec;
  mscr_rod3_reach_spec_default(&spec, &m);
  mscr_rod3_reach_result r;
  const double target[3] = {0.02, 0.02, 0.0}, bad[3] = {NAN, 0.0, 0.0};
  mscr_system *ideal = mscr_system_ideal(0.08);
  spec.system = ideal;
  CHECK_STATUS(mscr_rod3_reach(rod, target, &spec, &fx.p, &r, why, sizeof why), MSCR_EINVAL);
  CHECK(strstr(why, "ideal") != NULL);
  mscr_system *s = example("three_coils", 1);
  spec.system = s;
  CHECK_STATUS(mscr_rod3_reach(rod, bad, &spec, &fx.p, &r, why, sizeof why), MSCR_EINVAL);
  spec.clamp[1] = INFINITY;
  CHECK_STATUS(mscr_rod3_reach(rod, target, &spec, &fx.p, &r, why, sizeof why), MSCR_EINVAL);

  mscr_system_free(s);
  mscr_system_free(ideal);
  mscr_state3_free(fx.pressed);
  mscr_state3_free(fx.state);
  mscr_rod3_work_free(fx.w);
  mscr_rod_free(rod);
  return mscr_test_report("test_rod3_reach");
}
