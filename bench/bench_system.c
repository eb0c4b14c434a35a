/* Benchmarks of the navigation system on one thread, with the shipped examples (config/systems/): the forward model
 * per point (8 coils of order 1; target at most 2 us), the backward model with limits (8 coils; target at most
 * 50 us) in its three cases (the minimum-norm currents keep the limits; they do not and the null space is searched;
 * zero gradient), and the largest field along a direction (the linear programme), with A(p) computed for the call
 * or frozen once. Prints the median (and the 90th percentile) over batches, per call.
 * Usage: bench_system [batches]. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "mscr/mscr_clock.h"
#include "mscr/mscr_system.h"

/* Calls per batch: long enough that the clock's resolution does not matter. */
#define CALLS 2000

static void report(const char *what, double *t, int n)
{
  qsort(t, (size_t)n, sizeof *t, bench_ascending);
  printf("  %-62s median %8.3f us   p90 %8.3f us\n", what, 1e6 * t[n / 2], 1e6 * t[(9 * n) / 10]);
}

/* The example `name`, with its limits or without. */
static mscr_system *load(const char *name, int with_limits)
{
  return bench_example_system(name, with_limits, "bench_system");
}

/* CALLS points in the workspace (+-3 cm) and unit directions, fixed; and 99 % of the largest field along each
 * direction at the centre (the search case). */
static double points[CALLS][3], directions[CALLS][3], near_limit[CALLS];

static void fill_inputs(void)
{
  unsigned long x = 12345;
  for (int i = 0; i < CALLS; i++) {
    for (int j = 0; j < 3; j++) {
      x = x * 6364136223846793005ul + 1442695040888963407ul;
      points[i][j] = 0.06 * ((double)(x >> 11) / 9007199254740992.0 - 0.5);
      x = x * 6364136223846793005ul + 1442695040888963407ul;
      directions[i][j] = (double)(x >> 11) / 9007199254740992.0 - 0.5;
    }
    const double n = sqrt(directions[i][0] * directions[i][0] + directions[i][1] * directions[i][1] +
                          directions[i][2] * directions[i][2]);
    for (int j = 0; j < 3; j++) directions[i][j] /= n;
  }
}

/* What each benchmark does per call; the sink keeps the compiler from dropping the work. */
typedef enum {
  FIELD,
  FIELD_GRADIENT,
  ACTUATION,
  CURRENTS,
  CURRENTS_MAX,
  CURRENTS_SEARCH,
  ZERO_GRADIENT,
  ALONG,
  FROZEN
} job;

static double sink;

static int run(const mscr_system *s, job what, double magnitude, int batches, double *t)
{
  const size_t n = mscr_system_coil_count(s);
  double currents[MSCR_SYSTEM_COILS_MAX], a[3 * MSCR_SYSTEM_COILS_MAX], ag[5 * MSCR_SYSTEM_COILS_MAX];
  for (size_t k = 0; k < n; k++) currents[k] = 0.5 * mscr_system_max_current(s, k) * (k % 2 ? -1.0 : 1.0);
  const double centre[3] = {0.0, 0.0, 0.0};
  mscr_field_limit *limit = mscr_field_limit_at(s, centre);
  int refused = 0;
  for (int b = 0; b < batches; b++) {
    const double start = mscr_clock_seconds();
    for (int i = 0; i < CALLS; i++) {
      double field[3], g[5], off[3], goff[5], max_field = 0.0;
      const double *p = points[i], *d = directions[i];
      const double target[3] = {magnitude * d[0], magnitude * d[1], magnitude * d[2]};
      mscr_status st = MSCR_OK;
      switch (what) {
      case FIELD: mscr_system_field(s, p, currents, field, NULL), sink += field[0]; break;
      case FIELD_GRADIENT: mscr_system_field(s, p, currents, field, g), sink += field[0] + g[0]; break;
      case ACTUATION: mscr_system_actuation(s, p, a, ag, off, goff), sink += a[0] + ag[0]; break;
      case CURRENTS: st = mscr_system_currents(s, p, target, 0, currents, NULL, NULL, 0); break;
      case CURRENTS_MAX: st = mscr_system_currents(s, centre, target, 0, currents, &max_field, NULL, 0); break;
      case CURRENTS_SEARCH: {
        const double near[3] = {near_limit[i] * d[0], near_limit[i] * d[1], near_limit[i] * d[2]};
        st = mscr_system_currents(s, centre, near, 0, currents, &max_field, NULL, 0);
        break;
      }
      case ZERO_GRADIENT: st = mscr_system_currents(s, p, target, 1, currents, &max_field, NULL, 0); break;
      case ALONG: sink += mscr_system_max_field_along(s, p, d); break;
      case FROZEN: sink += mscr_field_limit_along(limit, d); break;
      }
      refused += st != MSCR_OK;
      sink += currents[0] + max_field;
    }
    t[b] = (mscr_clock_seconds() - start) / CALLS;
  }
  mscr_field_limit_free(limit);
  return refused;
}

int main(int argc, char **argv)
{
  const int batches = argc > 1 ? atoi(argv[1]) : 30;
  if (batches < 5) {
    fprintf(stderr, "bench_system: batches must be at least 5\n");
    return 2;
  }
  fill_inputs();
  mscr_system *eight = load("eight_coils", 1), *three = load("three_coils", 1), *unlimited = load("eight_coils", 0);
  if (!eight || !three || !unlimited) return 1;
  double *t = malloc((size_t)batches * sizeof *t);
  if (!t) return 1;
  printf("mscr navigation system benchmarks, one thread, %d batches of %d calls (config/systems examples)\n", batches,
         CALLS);
  const double centre[3] = {0.0, 0.0, 0.0}, x[3] = {1.0, 0.0, 0.0};
  const double max_x = mscr_system_max_field_along(eight, centre, x);
  /* How often the minimum-norm currents (of the system without limits) break a limit in the search case. */
  int breaking = 0;
  for (int i = 0; i < CALLS; i++) {
    near_limit[i] = 0.99 * mscr_system_max_field_along(eight, centre, directions[i]);
    const double b[3] = {near_limit[i] * directions[i][0], near_limit[i] * directions[i][1],
                         near_limit[i] * directions[i][2]};
    double currents[MSCR_SYSTEM_COILS_MAX];
    mscr_system_currents(unlimited, centre, b, 0, currents, NULL, NULL, 0);
    int breaks = 0;
    for (size_t k = 0; k < mscr_system_coil_count(eight); k++)
      breaks |= fabs(currents[k]) > mscr_system_max_current(eight, k);
    breaking += breaks;
  }
  struct {
    const char *what;
    mscr_system *s;
    job j;
    double magnitude;
  } rows[] = {
      {"forward: field, 8 coils of order 1 (target <= 2 us)", eight, FIELD, 0.0},
      {"forward: field and gradient, 8 coils", eight, FIELD_GRADIENT, 0.0},
      {"actuation: 3 x 8 and 5 x 8 and the offsets", eight, ACTUATION, 0.0},
      {"backward: 20 mT, 8 coils, within limits (no max_field)", eight, CURRENTS, 0.020},
      {"backward: 20 mT, 8 coils, with max_field (target <= 50 us)", eight, CURRENTS_MAX, 0.020},
      {"backward: 8 coils, min-norm breaks a limit: null-space search", eight, CURRENTS_SEARCH, 0.0},
      {"backward: 20 mT with zero gradient, 8 coils, with max_field", eight, ZERO_GRADIENT, 0.020},
      {"backward: 20 mT, 3 coils, with max_field", three, CURRENTS_MAX, 0.020},
      {"largest field along d, 8 coils (A(p) computed)", eight, ALONG, 0.0},
      {"largest field along d, 8 coils (frozen limit)", eight, FROZEN, 0.0},
      {"largest field along d, 3 coils (frozen limit)", three, FROZEN, 0.0},
  };
  for (size_t r = 0; r < sizeof rows / sizeof rows[0]; r++) {
    /* The search case: 99 % of the largest field at the centre along each direction, where the minimum-norm
     * currents of the example break a limit for most directions. */
    double magnitude = rows[r].magnitude;
    if (rows[r].j == CURRENTS_SEARCH) magnitude = 0.99 * max_x;
    const int refused = run(rows[r].s, rows[r].j, magnitude, batches, t);
    char what[128];
    snprintf(what, sizeof what, "%s%s", rows[r].what, refused ? " [some refused]" : "");
    report(what, t, batches);
  }
  printf("  (largest field along x at the centre of eight_coils: %.2f mT; in the search case the minimum-norm currents "
         "break a limit for %d of %d directions; sink %g)\n",
         max_x * 1e3, breaking, CALLS, sink);
  free(t);
  mscr_system_free(eight);
  mscr_system_free(three);
  mscr_system_free(unlimited);
  return 0;
}
