/* Planning with a navigation system loaded against the ideal system, on one thread, with the shipped examples
 * (config/systems/, the clamp at the centre): the planar reach of targets spread over the workspace (the tips of
 * 5 to 30 mT at 20 to 160 degrees), and paths planned from the straight rod to the answers' fields (also with a
 * current slew limit of 20 A/s on the 8-coil system, whose timing asks the backward model at every piece's ends). Prints the median
 * time per call of each, the ratio to the ideal system's (target: within 1.5x) and how many answers each gave.
 * Usage: bench_system_planning [repeats] (default 3; the median over targets x repeats). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "mscr/mscr_clock.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_reach.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_system.h"

enum { N_FIELDS = 6, N_ANGLES = 8, N_TARGETS = N_FIELDS * N_ANGLES, N_PATHS = 12 };

static mscr_system *load(const char *name) { return bench_example_system(name, 1, "bench_system_planning"); }

static double median(double *t, int n)
{
  qsort(t, (size_t)n, sizeof *t, bench_ascending);
  return t[n / 2];
}

typedef struct {
  double reach_us, path_ms;
  int reached, beyond, paths_ok;
} figures;

static figures run(const mscr_rod *rod, const mscr_material *m, const mscr_params *p, mscr_scratch *w,
                   const double (*targets)[2], const mscr_system *sys, double current_rate, int repeats)
{
  figures out = {0};
  const double centre[3] = {0.0, 0.0, 0.0};
  mscr_field_limit *limit = sys ? mscr_field_limit_at(sys, centre) : NULL;
  mscr_reach_spec spec;
  mscr_reach_spec_default(&spec);
  spec.field_limit = limit;
  double *t = malloc((size_t)(N_TARGETS * repeats) * sizeof *t);
  mscr_reach_result answers[N_TARGETS];
  int n = 0;
  for (int r = 0; r < repeats; r++)
    for (int i = 0; i < N_TARGETS; i++) {
      const double t0 = mscr_clock_seconds();
      const mscr_status st = mscr_reach(rod, targets[i][0], targets[i][1], &spec, p, w, &answers[i], NULL);
      t[n++] = mscr_clock_seconds() - t0;
      if (r == 0) {
        out.reached += st == MSCR_OK;
        out.beyond += st == MSCR_ECURRENT;
      }
    }
  out.reach_us = 1e6 * median(t, n);
  /* Paths from the straight rod to the first N_PATHS answers' fields (feasible by construction). */
  mscr_path_spec ps;
  mscr_path_spec_default(&ps, m);
  ps.system = sys;
  ps.max_current_rate = current_rate;
  const mscr_path_start start = {.at = {.field = 0.0, .field_angle = 0.0, .azimuth = 0.0, .advance = 0.0},
                                 .tip_angle = NAN};
  n = 0;
  for (int r = 0; r < repeats; r++)
    for (int i = 0; i < N_PATHS; i++) {
      const int k = (i * N_TARGETS) / N_PATHS;
      const mscr_path_goal goal = {.by_target = 0,
                                   .at = {.field = answers[k].field, .field_angle = answers[k].field_angle}};
      mscr_path_plan *plan = NULL;
      const double t0 = mscr_clock_seconds();
      const mscr_status st = mscr_path_plan_compute(rod, &start, &goal, MSCR_ROUTE_AUTO, &ps, p, &plan, NULL, 0);
      t[n++] = mscr_clock_seconds() - t0;
      if (r == 0) out.paths_ok += st == MSCR_OK;
      mscr_path_plan_free(plan);
    }
  out.path_ms = 1e3 * median(t, n);
  free(t);
  mscr_field_limit_free(limit);
  return out;
}

int main(int argc, char **argv)
{
  const int repeats = argc > 1 ? atoi(argv[1]) : 3;
  if (repeats < 1) {
    fprintf(stderr, "usage: bench_system_planning [repeats >= 1]\n");
    return 2;
  }
  mscr_material m;
  mscr_params p;
  mscr_rod *rod = bench_default_rod(100, &m, &p);
  mscr_scratch *w = rod ? mscr_scratch_alloc(rod->n_elements) : NULL;
  mscr_state *st = rod ? mscr_state_alloc(rod->n_elements) : NULL;
  mscr_system *three = load("three_coils"), *eight = load("eight_coils");
  if (!rod || !w || !st || !three || !eight) return 1;
  double targets[N_TARGETS][2];
  for (int a = 0; a < N_ANGLES; a++)
    for (int f = 0; f < N_FIELDS; f++) {
      mscr_shape_solve(rod, 0.005 * (f + 1), (20.0 + 20.0 * a) * M_PI / 180.0, &p, w, st);
      targets[a * N_FIELDS + f][0] = st->tip_x;
      targets[a * N_FIELDS + f][1] = st->tip_y;
    }
  printf("planning with a navigation system (K = %zu, the clamp at the centre, one thread, median of %d x %d "
         "reaches and %d x %d paths)\n",
         rod->n_elements, N_TARGETS, repeats, N_PATHS, repeats);
  const figures ideal = run(rod, &m, &p, w, (const double (*)[2])targets, NULL, INFINITY, repeats);
  printf("  %-12s reach %8.1f us (%2d reached)               path %7.2f ms (%2d safe)\n", "ideal", ideal.reach_us,
         ideal.reached, ideal.path_ms, ideal.paths_ok);
  const struct {
    const char *name;
    const mscr_system *s;
    double current_rate; /* [A/s] */
  } systems[] = {{"three_coils", three, INFINITY}, {"eight_coils", eight, INFINITY}, {"8, 20 A/s", eight, 20.0}};
  for (size_t k = 0; k < sizeof systems / sizeof systems[0]; k++) {
    const figures f =
        run(rod, &m, &p, w, (const double (*)[2])targets, systems[k].s, systems[k].current_rate, repeats);
    printf("  %-12s reach %8.1f us (%2d reached, %2d beyond) x%.2f   path %7.2f ms (%2d safe) x%.2f\n",
           systems[k].name, f.reach_us, f.reached, f.beyond, f.reach_us / ideal.reach_us, f.path_ms, f.paths_ok,
           f.path_ms / ideal.path_ms);
  }
  mscr_system_free(eight);
  mscr_system_free(three);
  mscr_state_free(st);
  mscr_scratch_free(w);
  mscr_rod_free(rod);
  return 0;
}
