/* The promise of mscr_scratch.h: with the scratch and the states allocated beforehand, no solve allocates. This
 * program is linked with -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc (see CMakeLists.txt), so that every call of
 * those in the core library comes through the counters below; the solves run while counting, on designs that fold,
 * buckle and snap, at K = 100 and 400, and every one must leave the counters at zero. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>

#include "mscr/mscr_catheter.h"
#include "mscr/mscr_contact.h"
#include "mscr/mscr_equilibria.h"
#include "mscr/mscr_force.h"
#include "mscr/mscr_goal.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_reach.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_currents.h"
#include "mscr/mscr_rod3.h"
#include "mscr/mscr_score.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_system.h"
#include "mscr/mscr_workspace_map.h"
#include "mscr_test.h"

void *__real_malloc(size_t size);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t size);
void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t size);

static int counting;
static unsigned long allocations;

void *__wrap_malloc(size_t size)
{
  if (counting) allocations++;
  return __real_malloc(size);
}

void *__wrap_calloc(size_t n, size_t size)
{
  if (counting) allocations++;
  return __real_calloc(n, size);
}

void *__wrap_realloc(void *p, size_t size)
{
  if (counting) allocations++;
  return __real_realloc(p, size);
}

static void count_start(void)
{
  allocations = 0;
  counting = 1;
}

static unsigned long count_stop(void)
{
  counting = 0;
  return allocations;
}

/* Run `call`, expecting status `expected`, and check that it allocated nothing. */
#define CHECK_NO_ALLOC(call, expected)                                                                                 \
  do {                                                                                                                 \
    count_start();                                                                                                     \
    const mscr_status st_ = (call);                                                                                    \
    const unsigned long n_ = count_stop();                                                                             \
    CHECK_MSG(st_ == (expected), "%s returned %s, expected %s (K = %zu)", #call, mscr_strerror(st_),                   \
              mscr_strerror(expected), k);                                                                             \
    CHECK_MSG(n_ == 0, "%s allocated %lu times (K = %zu)", #call, n_, k);                                              \
  } while (0)

static const double OPTIMUM[10] = MSCR_TEST_DEFAULT_DESIGN;
static const double TIP_MAGNET[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
static const double UNIFORM[10] = {0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2};

/* The counters see the core's own allocations: without this, a broken wrap would pass every check below. */
static void test_counters_work(void)
{
  count_start();
  mscr_state *s = mscr_state_alloc(10);
  mscr_scratch *w = mscr_scratch_alloc(10);
  const unsigned long n = count_stop();
  CHECK_MSG(s && w && n >= 3, "the counters saw %lu allocations of a state and a scratch", n);
  mscr_state_free(s);
  mscr_scratch_free(w);
}

static void test_design(const double *phi, size_t k)
{
  mscr_material m;
  mscr_material_default(&m);
  mscr_params p;
  mscr_params_default(&p);
  p.elements = k;
  mscr_rod *rod = NULL;
  if (mscr_rod_from_design(&m, phi, 10, &p, &rod, NULL, 0) != MSCR_OK) exit(2);
  mscr_scratch *w = mscr_scratch_alloc(k);
  mscr_state *s1 = mscr_state_alloc(k), *s2 = mscr_state_alloc(k), *s3 = mscr_state_alloc(k);
  if (!w || !s1 || !s2 || !s3) exit(2);

  /* Step 1: psi = pi (buckling), an oblique field, a continuation step; step 2 from there. */
  CHECK_NO_ALLOC(mscr_shape_solve(rod, 0.08, M_PI, &p, w, s1), MSCR_OK);
  CHECK_NO_ALLOC(mscr_shape_solve(rod, 0.05, 2.0, &p, w, s1), MSCR_OK);
  CHECK_NO_ALLOC(mscr_shape_continue(rod, s1, 0.0505, 2.0, &p, w, s2), MSCR_OK);
  /* Every equilibrium at a field, the ramp's state into s2. */
  mscr_equilibria_spec es;
  mscr_equilibria_spec_default(&es);
  mscr_equilibrium eq[MSCR_EQUILIBRIA_MAX];
  size_t n_eq = 0;
  CHECK_NO_ALLOC(mscr_equilibria(rod, 0.05, 2.5, &es, &p, w, eq, MSCR_EQUILIBRIA_MAX, &n_eq, s2), MSCR_OK);
  CHECK_NO_ALLOC(mscr_equilibrium_state(rod, 0.05, 2.5, eq[0].tip_angle, &p, w, s2), MSCR_OK);
  CHECK_NO_ALLOC(mscr_contact_solve(rod, s1, 0.07, &p, w, s2), MSCR_OK);
  /* Force: one attainable, one not. */
  CHECK_NO_ALLOC(mscr_force(rod, s1, 1e-3, 0.08, &p, w, &(mscr_force_result){0}, s2), MSCR_OK);
  CHECK_NO_ALLOC(mscr_force(rod, s1, 100.0, 0.08, &p, w, &(mscr_force_result){0}, s2), MSCR_EUNATTAINABLE);
  /* Score, and the floored score above and below its own value. */
  mscr_score_spec ss;
  mscr_score_spec_default(&ss);
  mscr_score_result sr;
  CHECK_NO_ALLOC(mscr_score(rod, &ss, &p, w, &sr, NULL, 0), MSCR_OK);
  CHECK_NO_ALLOC(mscr_score_above(rod, &ss, sr.score + 0.1, &p, w, &sr, NULL, 0), MSCR_OK);
  CHECK_NO_ALLOC(mscr_score_above(rod, &ss, -1.0, &p, w, &sr, NULL, 0), MSCR_OK);
  /* Reach: a forward solve's tip with the built-in first guesses and with a seed, the mirror image below the axis,
   * and a target out of reach. */
  mscr_reach_spec rs;
  mscr_reach_spec_default(&rs);
  mscr_reach_result rr;
  if (mscr_shape_solve(rod, 0.03, 2.5, &p, w, s1) != MSCR_OK) exit(2);
  const double tx = s1->tip_x, ty = s1->tip_y;
  CHECK_NO_ALLOC(mscr_reach(rod, tx, ty, &rs, &p, w, &rr, s2), MSCR_OK);
  CHECK_NO_ALLOC(mscr_reach(rod, tx, -ty, &rs, &p, w, &rr, s2), MSCR_OK);
  CHECK_NO_ALLOC(mscr_reach(rod, 0.0, 0.1, &rs, &p, w, &rr, NULL), MSCR_EUNREACHABLE);
  const mscr_reach_seed seed = {.field = 0.03, .field_angle = 2.4, .tip_angle = s1->tip_angle};
  rs.seeds = &seed;
  rs.n_seeds = 1;
  CHECK_NO_ALLOC(mscr_reach(rod, tx, ty, &rs, &p, w, &rr, s2), MSCR_OK);
  /* Reach with a coarse map, computed beforehand: a hit, and a miss that tries the built-in guesses as well. */
  mscr_workspace_map_spec ms;
  mscr_workspace_map_spec_default(&ms);
  ms.field_step = 8e-3;
  ms.angle_step = 10.0 * M_PI / 180.0;
  mscr_workspace_map *map = NULL;
  if (mscr_workspace_map_compute(rod, &ms, &p, &map, NULL, 0) != MSCR_OK) exit(2);
  mscr_reach_spec_default(&rs);
  CHECK_NO_ALLOC(mscr_reach_with_map(rod, map, tx, ty, &rs, &p, w, &rr, s2), MSCR_OK);
  rs.map_retry_margin = 1e9;
  CHECK_NO_ALLOC(mscr_reach_with_map(rod, map, 0.0, 0.1, &rs, &p, w, &rr, s2), MSCR_EUNREACHABLE);
  /* A planar goal on a kit that is moved back from another advance to the map's. */
  mscr_goal_spec gs;
  mscr_goal_spec_default(&gs, &m);
  gs.map = map;
  mscr_catheter *kit = mscr_catheter_alloc(rod, &gs.space.shaft, 0.01);
  if (!kit || mscr_catheter_set_advance(kit, 0.005, NULL, 0) != MSCR_OK) exit(2);
  mscr_goal_result gr;
  CHECK_NO_ALLOC(mscr_goal_reach(kit, (const double[3]){tx, ty, 0.0}, &gs, &p, &gr, NULL, 0), MSCR_OK);
  mscr_catheter_free(kit);
  mscr_workspace_map_free(map);

  mscr_state_free(s1);
  mscr_state_free(s2);
  mscr_state_free(s3);
  mscr_scratch_free(w);
  mscr_rod_free(rod);
}

/* The catheter kit moves between advances, up and down, soft and rigid shafts, in place; a solve on its rod, with its
 * scratch and states, allocates nothing either. */
static void test_catheter(size_t k)
{
  mscr_material m;
  mscr_material_default(&m);
  mscr_params p;
  mscr_params_default(&p);
  p.elements = k;
  mscr_rod *rod = NULL;
  if (mscr_rod_from_design(&m, OPTIMUM, 10, &p, &rod, NULL, 0) != MSCR_OK) exit(2);
  for (int rigid = 0; rigid <= 1; rigid++) {
    mscr_shaft shaft;
    mscr_shaft_default(&shaft, &m);
    shaft.rigid = rigid;
    mscr_catheter *c = mscr_catheter_alloc(rod, &shaft, 0.02);
    if (!c) exit(2);
    const double advances[] = {0.02, 1e-3, 0.0, 7.5e-3, 0.02, 4e-4};
    for (size_t i = 0; i < sizeof advances / sizeof advances[0]; i++) {
      CHECK_NO_ALLOC(mscr_catheter_set_advance(c, advances[i], NULL, 0), MSCR_OK);
      CHECK_NO_ALLOC(mscr_shape_solve(c->rod, 0.04, 2.0, &p, c->scratch, c->free_state), MSCR_OK);
      CHECK_NO_ALLOC(mscr_contact_solve(c->rod, c->free_state, 0.06, &p, c->scratch, c->pinned_state), MSCR_OK);
    }
    CHECK_NO_ALLOC(mscr_catheter_set_advance(c, 0.03, NULL, 0), MSCR_EINVAL);
    /* The direct move's verdict on the kit: safe, through the axis (a snap), and advancing. */
    mscr_path_spec ps;
    mscr_path_spec_default(&ps, &m);
    ps.shaft = shaft;
    mscr_path_direct_result d;
    const mscr_path_start from = {.at = {.field = 0.05, .field_angle = 2.6, .azimuth = 0.0, .advance = 0.0},
                                  .tip_angle = NAN};
    const mscr_path_point near = {.field = 0.04, .field_angle = 2.4, .azimuth = 0.3, .advance = 0.0};
    const mscr_path_point across = {.field = 0.05, .field_angle = -2.6, .azimuth = 0.0, .advance = 0.0};
    const mscr_path_point out = {.field = 0.03, .field_angle = 2.0, .azimuth = 0.0, .advance = 0.01};
    CHECK_NO_ALLOC(mscr_path_direct_check(c, &from, &near, &ps, &p, &d, NULL, 0), MSCR_OK);
    CHECK_NO_ALLOC(mscr_path_direct_check(c, &from, &across, &ps, &p, &d, NULL, 0), MSCR_EUNSAFE);
    count_start();
    const mscr_status sa = mscr_path_direct_check(c, &from, &out, &ps, &p, &d, NULL, 0);
    CHECK_MSG(count_stop() == 0 && (sa == MSCR_OK || sa == MSCR_EUNSAFE), "advancing: %s", mscr_strerror(sa));
    mscr_catheter_free(c);
  }
  mscr_rod_free(rod);
}

/* The example three-coil system of the source tree (the build passes this file by its absolute path, three levels
 * below the root), without limits. */
static mscr_system *three_coils(void)
{
  char path[1200], why[256] = "";
  snprintf(path, sizeof path, "%s", __FILE__);
  for (int up = 0; up < 3; ++up) {
    char *slash = strrchr(path, '/');
    if (slash) *slash = '\0';
  }
  strncat(path, "/config/systems/three_coils.yaml", sizeof path - strlen(path) - 1);
  mscr_system *s = NULL;
  if (mscr_system_load(path, NULL, &s, why, sizeof why) != MSCR_OK) {
    fprintf(stderr, "test_scratch: %s\n", why);
    exit(2);
  }
  return s;
}

/* A field that is not defined anywhere beyond x = 10 mm: the solve stops there with MSCR_EFIELD. */
static int nan_beyond(void *context, const double p[3], double b[3], double g[9])
{
  const double *b0 = context;
  memcpy(b, b0, 3 * sizeof *b);
  memset(g, 0, 9 * sizeof *g);
  if (p[0] > 0.01) b[1] = NAN;
  return 0;
}

/* The 3-D solvers with their work and states allocated beforehand: step 1 from zero in a uniform field and in the
 * coils' field, warm started to 1 % more current, step 2 from there and from a pinned state, on the plain rod and on
 * an advanced one, with the verdict (the default) and a field that turns NaN on the way. */
static void test_rod3(size_t k)
{
  mscr_material m;
  mscr_material_default(&m);
  mscr_params p;
  mscr_params_default(&p);
  p.elements = k;
  p.scheme = MSCR_SCHEME_SECOND_ORDER;
  mscr_rod *plain = NULL, *soft = NULL;
  mscr_shaft shaft;
  mscr_shaft_default(&shaft, &m);
  if (mscr_rod_from_design(&m, OPTIMUM, 10, &p, &plain, NULL, 0) != MSCR_OK ||
      mscr_rod_advance(plain, &shaft, 0.005, &soft, NULL, 0) != MSCR_OK)
    exit(2);
  mscr_system *sys = three_coils();
  const double clamp[3] = {-0.015, 0.0, 0.0};
  double b[3], currents[3];
  mscr_space_field_vector(0.02, 100.0 * M_PI / 180.0, 0.3, b);
  if (mscr_system_currents(sys, clamp, b, 0, currents, NULL, NULL, 0) != MSCR_OK) exit(2);
  mscr_field3_system coils, coils_up, coils_pressed, coils_more;
  mscr_field3_system_set(&coils, sys, clamp, NULL, currents);
  coils_up = coils_pressed = coils_more = coils;
  for (int c = 0; c < 3; c++) {
    coils_up.currents[c] *= 1.01;
    coils_pressed.currents[c] *= 1.3;
    coils_more.currents[c] *= 1.4;
  }
  mscr_field3_uniform uniform = {{b[0], b[1], b[2]}};
  const mscr_field3 fu = {mscr_field3_uniform_eval, &uniform}, fc = {mscr_field3_system_eval, &coils},
                    fc_up = {mscr_field3_system_eval, &coils_up},
                    fc_pressed = {mscr_field3_system_eval, &coils_pressed},
                    fc_more = {mscr_field3_system_eval, &coils_more}, fnan = {nan_beyond, b};
  const mscr_rod *rods[2] = {plain, soft};
  for (int r = 0; r < 2; r++) {
    const mscr_rod *rod = rods[r];
    const size_t n = rod->n_elements, np = mscr_space_centerline_points(rod);
    mscr_rod3_work *w = mscr_rod3_work_alloc(n);
    mscr_state3 *s1 = mscr_state3_alloc(n, np), *s2 = mscr_state3_alloc(n, np), *s3 = mscr_state3_alloc(n, np);
    if (!w || !s1 || !s2 || !s3) exit(2);
    char why[256];
    CHECK_NO_ALLOC(mscr_rod3_solve(rod, &fu, NULL, NULL, &p, w, s1, why, sizeof why), MSCR_OK);
    CHECK_NO_ALLOC(mscr_rod3_solve(rod, &fc, NULL, NULL, &p, w, s1, why, sizeof why), MSCR_OK);
    CHECK_NO_ALLOC(mscr_rod3_solve(rod, &fc_up, s1, &fc, &p, w, s2, why, sizeof why), MSCR_OK);
    CHECK_NO_ALLOC(mscr_rod3_contact(rod, &fc_pressed, s1, &fc, &p, w, s3, why, sizeof why), MSCR_OK);
    CHECK_NO_ALLOC(mscr_rod3_contact(rod, &fc_more, s3, &fc_pressed, &p, w, s3, why, sizeof why), MSCR_OK);
    CHECK_NO_ALLOC(mscr_rod3_solve(rod, &fnan, NULL, NULL, &p, w, s2, why, sizeof why), MSCR_EFIELD);
    mscr_state3_free(s1);
    mscr_state3_free(s2);
    mscr_state3_free(s3);
    mscr_rod3_work_free(w);
  }
  mscr_system_free(sys);
  mscr_rod_free(soft);
  mscr_rod_free(plain);
}

int main(void)
{
  gsl_set_error_handler_off();
  test_counters_work();
  test_catheter(100);
  test_catheter(400);
  test_rod3(100);
  test_rod3(400);
  for (size_t k = 100; k <= 400; k *= 4) {
    test_design(OPTIMUM, k);
    test_design(TIP_MAGNET, k);
    test_design(UNIFORM, k);
  }
  return mscr_test_report("test_scratch");
}
