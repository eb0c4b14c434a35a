/* Benchmarks of the 3-D rod solver on one thread, in the field of the example three-coil system at about 20 mT (the
 * clamp 15 mm behind the system's centre, so that the rod spans it), default design, second-order scheme: one step-1
 * solve warm started from the state of a field 1 % different (the same currents 1 % lower), with the stability verdict
 * and without it (check_out_of_plane = 0); one from zero (the field ramped from nothing); one step 2 (the tip pinned,
 * the currents raised by 30 %). K = 100 and 400. The targets at K = 100: warm started at most 1 ms, from zero at most
 * 20 ms. Prints the median and the 90th percentile of the repeated runs.
 * Usage: bench_rod3 [repeats] (default 50; K = 400 runs a quarter of them). */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "mscr/mscr_clock.h"
#include "mscr/mscr_currents.h"
#include "mscr/mscr_rod3.h"
#include "mscr/mscr_space.h"

static void report(const char *what, size_t k, double *t, int n, const char *target)
{
  qsort(t, (size_t)n, sizeof *t, bench_ascending);
  printf("  %-54s K=%-4zu median %8.3f ms   p90 %8.3f ms%s%s\n", what, k, 1e3 * t[n / 2], 1e3 * t[(9 * n) / 10],
         target ? "   target " : "", target ? target : "");
}

typedef struct {
  const mscr_rod *rod;
  const mscr_field3 *f, *from_field;
  const mscr_state3 *from;
  mscr_params p;
  mscr_rod3_work *w;
  mscr_state3 *out;
  int pinned;
} solve_case;

/* Time n solves of the case into t; the number that did not return MSCR_OK. */
static int time_solves(solve_case *c, double *t, int n)
{
  int failed = 0;
  for (int i = 0; i < n; i++) {
    const double t0 = mscr_clock_seconds();
    const mscr_status st = c->pinned
                               ? mscr_rod3_contact(c->rod, c->f, c->from, c->from_field, &c->p, c->w, c->out, NULL, 0)
                               : mscr_rod3_solve(c->rod, c->f, c->from, c->from_field, &c->p, c->w, c->out, NULL, 0);
    t[i] = mscr_clock_seconds() - t0;
    failed += st != MSCR_OK;
  }
  return failed;
}

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  const int repeats = argc > 1 ? atoi(argv[1]) : 50;
  if (repeats < 1) {
    fprintf(stderr, "bench_rod3: the repetition count must be positive\n");
    return 2;
  }
  mscr_system *sys = bench_example_system("three_coils", 1, "bench_rod3");
  if (!sys) return 1;
  const double clamp[3] = {-0.015, 0.0, 0.0};
  double b[3], currents[3];
  char why[512] = "";
  mscr_space_field_vector(0.02, 100.0 * M_PI / 180.0, 0.3, b);
  if (mscr_system_currents(sys, clamp, b, 0, currents, NULL, why, sizeof why) != MSCR_OK) {
    fprintf(stderr, "bench_rod3: %s\n", why);
    return 1;
  }
  mscr_field3_system coils, coils_before, coils_pressed;
  mscr_field3_system_set(&coils, sys, clamp, NULL, currents);
  coils_before = coils_pressed = coils;
  for (int c = 0; c < 3; c++) {
    coils_before.currents[c] *= 0.99;
    coils_pressed.currents[c] *= 1.3;
  }
  const mscr_field3 f = {mscr_field3_system_eval, &coils}, before = {mscr_field3_system_eval, &coils_before},
                    pressed = {mscr_field3_system_eval, &coils_pressed};
  printf("mscr 3-D rod benchmarks, one thread (default design, second-order scheme, three_coils at 20 mT, currents "
         "%.1f %.1f %.1f A)\n",
         currents[0], currents[1], currents[2]);

  int failures = 0;
  for (size_t k = 100; k <= 400; k *= 4) {
    const int n = k > 100 ? repeats / 4 + 1 : repeats;
    double *t = malloc((size_t)n * sizeof *t);
    mscr_material m;
    mscr_material_default(&m);
    mscr_params p;
    mscr_params_default(&p);
    p.elements = k;
    p.scheme = MSCR_SCHEME_NAVIGATION;
    mscr_rod *rod = NULL;
    if (!t || mscr_rod_from_design(&m, mscr_design_default_phi, MSCR_DESIGN_DEFAULT_VOXELS, &p, &rod, why,
                                   sizeof why) != MSCR_OK) {
      fprintf(stderr, "bench_rod3: %s\n", why);
      return 1;
    }
    const size_t np = mscr_space_centerline_points(rod);
    mscr_rod3_work *w = mscr_rod3_work_alloc(k);
    mscr_state3 *start = mscr_state3_alloc(k, np), *answer = mscr_state3_alloc(k, np), *out = mscr_state3_alloc(k, np);
    if (!w || !start || !answer || !out) return 1;
    /* The states the warm starts and step 2 start from. */
    if (mscr_rod3_solve(rod, &before, NULL, NULL, &p, w, start, why, sizeof why) != MSCR_OK ||
        mscr_rod3_solve(rod, &f, NULL, NULL, &p, w, answer, why, sizeof why) != MSCR_OK) {
      fprintf(stderr, "bench_rod3: K = %zu: %s\n", k, why);
      return 1;
    }
    printf("  (K = %zu: tip at (%.3f, %.3f, %.3f) mm, %u Newton iterations from zero over %u steps)\n", k,
           1e3 * answer->tip[0], 1e3 * answer->tip[1], 1e3 * answer->tip[2], answer->iterations, answer->steps);
    solve_case c = {rod, &f, &before, start, p, w, out, 0};
    const int targets = k == 100;
    failures += time_solves(&c, t, n);
    report("step 1, warm started (currents 1 % up), with verdict", k, t, n, targets ? "<= 1 ms" : NULL);
    c.p.check_out_of_plane = 0;
    failures += time_solves(&c, t, n);
    report("step 1, warm started (currents 1 % up), no verdict", k, t, n, targets ? "<= 1 ms" : NULL);
    c.from = NULL;
    c.from_field = NULL;
    c.p.check_out_of_plane = 1;
    failures += time_solves(&c, t, n);
    report("step 1, from zero, with verdict", k, t, n, targets ? "<= 20 ms" : NULL);
    c.p.check_out_of_plane = 0;
    failures += time_solves(&c, t, n);
    report("step 1, from zero, no verdict", k, t, n, targets ? "<= 20 ms" : NULL);
    c.p.check_out_of_plane = 1;
    c.f = &pressed;
    c.from = answer;
    c.from_field = &f;
    c.pinned = 1;
    failures += time_solves(&c, t, n);
    report("step 2, pinned, currents raised by 30 %, with verdict", k, t, n, NULL);
    mscr_state3_free(start);
    mscr_state3_free(answer);
    mscr_state3_free(out);
    mscr_rod3_work_free(w);
    mscr_rod_free(rod);
    free(t);
  }
  if (failures) printf("  (%d solves did not return MSCR_OK)\n", failures);
  mscr_system_free(sys);
  return failures ? 1 : 0;
}
