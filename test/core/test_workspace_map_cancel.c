/* Cancelling a workspace map: a flag set before the call stops it before any solve; a flag set from another thread
 * while the map is computed stops it with MSCR_ECANCELED and no map, at several moments (within the first column and
 * some columns later, with one thread and two); a flag left at zero changes nothing, and the finished map does not
 * keep the caller's flag. Under ASan's leak checker or valgrind, memory left behind by a cancelled path fails it. */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_errno.h>

#include "mscr/mscr_design.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_workspace_map.h"
#include "mscr_test.h"

static mscr_params params;

static mscr_rod *default_rod(void)
{
  mscr_material m;
  mscr_material_default(&m);
  mscr_rod *rod = NULL;
  char why[256];
  if (mscr_rod_from_design(&m, mscr_design_default_phi, MSCR_DESIGN_DEFAULT_VOXELS, &params, &rod, why, sizeof why) !=
      MSCR_OK) {
    fprintf(stderr, "rod: %s\n", why);
    exit(2);
  }
  return rod;
}

typedef struct {
  volatile int *flag;
  long delay_ns;
} canceller;

static void *cancel_later(void *arg)
{
  const canceller *c = arg;
  const struct timespec delay = {c->delay_ns / 1000000000L, c->delay_ns % 1000000000L};
  nanosleep(&delay, NULL);
  __atomic_store_n(c->flag, 1, __ATOMIC_RELEASE);
  return NULL;
}

/* A flag raised before the call: nothing is computed. */
static void test_cancelled_before(const mscr_rod *rod)
{
  volatile int flag = 1;
  mscr_workspace_map_spec s;
  mscr_workspace_map_spec_default(&s);
  s.cancel = &flag;
  mscr_workspace_map *map = (mscr_workspace_map *)&flag; /* must be overwritten with NULL */
  char why[256] = "";
  CHECK_STATUS(mscr_workspace_map_compute(rod, &s, &params, &map, why, sizeof why), MSCR_ECANCELED);
  CHECK(map == NULL);
  CHECK_MSG(strstr(why, "cancelled") != NULL, "why: %s", why);
  CHECK_MSG(strstr(mscr_strerror(MSCR_ECANCELED), "cancelled") != NULL, "%s", mscr_strerror(MSCR_ECANCELED));
}

/* A grid of 0.25 mT x 0.25 deg (230,000 samples, about ten seconds of computing) cancelled from another thread after
 * delay_ns: the call must come back cancelled, which it can only do by stopping long before the map is finished. */
static void test_cancelled_during(const mscr_rod *rod, long delay_ns, unsigned threads)
{
  volatile int flag = 0;
  mscr_workspace_map_spec s;
  mscr_workspace_map_spec_default(&s);
  s.field_step = 0.25e-3;
  s.angle_step = 0.25 * M_PI / 180.0;
  s.threads = threads;
  s.cancel = &flag;
  canceller c = {.flag = &flag, .delay_ns = delay_ns};
  pthread_t t;
  CHECK(pthread_create(&t, NULL, cancel_later, &c) == 0);
  mscr_workspace_map *map = NULL;
  char why[256] = "";
  CHECK_STATUS(mscr_workspace_map_compute(rod, &s, &params, &map, why, sizeof why), MSCR_ECANCELED);
  CHECK_MSG(map == NULL, "a cancelled computation returned a map (delay %ld ns, %u threads)", delay_ns, threads);
  pthread_join(t, NULL);
  mscr_workspace_map_free(map);
}

/* A flag that stays zero: the same map as without one, and the map does not keep the pointer. */
static void test_flag_left_down(const mscr_rod *rod)
{
  volatile int flag = 0;
  mscr_workspace_map_spec s;
  mscr_workspace_map_spec_default(&s);
  s.field_step = 4e-3;
  s.angle_step = 4.0 * M_PI / 180.0;
  mscr_workspace_map *plain = NULL, *watched = NULL;
  char why[256] = "";
  CHECK_STATUS(mscr_workspace_map_compute(rod, &s, &params, &plain, why, sizeof why), MSCR_OK);
  s.cancel = &flag;
  CHECK_STATUS(mscr_workspace_map_compute(rod, &s, &params, &watched, why, sizeof why), MSCR_OK);
  CHECK(plain != NULL && watched != NULL);
  if (plain && watched) {
    CHECK(watched->spec.cancel == NULL);
    CHECK(plain->reachable_area == watched->reachable_area);
    CHECK(plain->force_capable_area == watched->force_capable_area);
    CHECK(plain->boundary.n_points == watched->boundary.n_points);
    const size_t n = plain->n_fields * plain->n_angles;
    int same = 1;
    for (size_t i = 0; i < n; i++)
      same = same && plain->samples[i].tip_x == watched->samples[i].tip_x &&
             plain->samples[i].tip_y == watched->samples[i].tip_y;
    CHECK_MSG(same, "the samples differ with a flag that stays zero");
  }
  mscr_workspace_map_free(plain);
  mscr_workspace_map_free(watched);
}

int main(void)
{
  gsl_set_error_handler_off();
  mscr_params_default(&params);
  mscr_rod *rod = default_rod();
  test_cancelled_before(rod);
  test_flag_left_down(rod);
  /* Right at the start, within the first column, and some columns later. */
  const long delays_ns[] = {0, 5000000L, 50000000L, 300000000L};
  for (size_t i = 0; i < sizeof delays_ns / sizeof delays_ns[0]; i++) {
    test_cancelled_during(rod, delays_ns[i], 1);
    test_cancelled_during(rod, delays_ns[i], 2);
  }
  mscr_rod_free(rod);
  return mscr_test_report("test_workspace_map_cancel");
}
