/* Benchmarks of the solver core on one thread: a step-1 continuation step, a whole step-1 ramp, a step-2 ramp, a
 * design score and a reach, for K = 100, 400 and 1600, in both schemes side by side (paper, then second-order, runs
 * alternated so that a drift of the machine shows in both). Prints the median (and the 90th percentile) of repeated
 * runs.
 * Usage: bench_core [repeats [out_of_plane]]: out_of_plane 1 adds the out-of-plane verdict to every returned state,
 * as the solvers do by default (0, the default here, times the planar work alone, comparable with earlier versions). */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "mscr/mscr_clock.h"
#include "mscr/mscr_contact.h"
#include "mscr/mscr_design.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_reach.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_score.h"
#include "mscr/mscr_shape.h"

static int by_value(const void *a, const void *b)
{
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static const char *scheme_now = "";

static void report(const char *what, size_t k, double *t, int n)
{
  qsort(t, (size_t)n, sizeof *t, by_value);
  printf("  %-40s K=%-5zu %-12s median %9.2f us   p90 %9.2f us\n", what, k, scheme_now, 1e6 * t[n / 2],
         1e6 * t[(9 * n) / 10]);
}

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  const int repeats = argc > 1 ? atoi(argv[1]) : 200;
  const int with_out_of_plane = argc > 2 && atoi(argv[2]) != 0;
  if (repeats < 10) {
    fprintf(stderr, "bench_core: repeats must be at least 10\n");
    return 2;
  }
  const double tip_magnet[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
  double *t = malloc((size_t)repeats * sizeof *t);
  mscr_material m;
  mscr_material_default(&m);
  printf("mscr core benchmarks, one thread, %d repeats each (default design [0.2,0,1,1,1,0,1,0,1,1])\n", repeats);
  const mscr_scheme schemes[2] = {MSCR_SCHEME_PAPER, MSCR_SCHEME_SECOND_ORDER};
  for (size_t run = 0; run < 6; run++) {
    const size_t k = (size_t)100 << (2 * (run / 2));
    mscr_params p;
    mscr_params_default(&p);
    p.elements = k;
    p.scheme = schemes[run % 2];
    scheme_now = mscr_scheme_name(p.scheme);
    /* The planar solvers' own work, comparable across versions: the out-of-plane verdict that every returned state
     * now carries (about 2.5 us at K = 100, bench_space) is left out unless asked for. */
    p.check_out_of_plane = with_out_of_plane;
    mscr_rod *rod, *soft;
    if (mscr_rod_from_design(&m, mscr_design_default_phi, MSCR_DESIGN_DEFAULT_VOXELS, &p, &rod, NULL, 0) != MSCR_OK ||
        mscr_rod_from_design(&m, tip_magnet, 10, &p, &soft, NULL, 0) != MSCR_OK)
      return 1;
    mscr_scratch *w = mscr_scratch_alloc(k);
    mscr_state *s = mscr_state_alloc(k), *s2 = mscr_state_alloc(k);
    volatile double sink = 0.0;

    /* One continuation step: from the equilibrium at 45 mT to 45.5 mT, psi = 120 deg. */
    mscr_shape_solve(rod, 0.045, 120.0 * M_PI / 180.0, &p, w, s);
    for (int i = 0; i < repeats; i++) {
      const double t0 = mscr_clock_seconds();
      for (int j = 0; j < 20; j++) mscr_shape_continue(rod, s, 0.0455, 120.0 * M_PI / 180.0, &p, w, s2);
      t[i] = (mscr_clock_seconds() - t0) / 20.0;
      sink += s2->tip_angle;
    }
    report("step 1, one continuation step (0.5 mT)", k, t, repeats);

    const double angles[2] = {M_PI, 120.0 * M_PI / 180.0};
    const char *names[2] = {"step 1, ramp 0 -> 80 mT, psi = 180 deg", "step 1, ramp 0 -> 80 mT, psi = 120 deg"};
    for (int a = 0; a < 2; a++) {
      for (int i = 0; i < repeats; i++) {
        const double t0 = mscr_clock_seconds();
        mscr_shape_solve(rod, 0.08, angles[a], &p, w, s);
        t[i] = mscr_clock_seconds() - t0;
        sink += s->tip_angle;
      }
      report(names[a], k, t, repeats);
    }

    mscr_shape_solve(rod, 0.045, M_PI, &p, w, s);
    for (int i = 0; i < repeats; i++) {
      const double t0 = mscr_clock_seconds();
      mscr_contact_solve(rod, s, 0.08, &p, w, s2);
      t[i] = mscr_clock_seconds() - t0;
      sink += s2->force_x;
    }
    report("step 2, ramp 45 -> 80 mT, psi = 180 deg", k, t, repeats);

    mscr_score_spec spec;
    mscr_score_spec_default(&spec);
    mscr_score_result r;
    const int score_repeats = k > 100 ? repeats / 10 + 1 : repeats;
    for (int i = 0; i < score_repeats; i++) {
      const double t0 = mscr_clock_seconds();
      mscr_score(rod, &spec, &p, w, &r, NULL, 0);
      t[i] = mscr_clock_seconds() - t0;
      sink += r.score;
    }
    report("design score, default design", k, t, score_repeats);
    for (int i = 0; i < score_repeats; i++) {
      const double t0 = mscr_clock_seconds();
      mscr_score(soft, &spec, &p, w, &r, NULL, 0);
      t[i] = mscr_clock_seconds() - t0;
      sink += r.score;
    }
    report("design score, tip magnet [0,...,0,1]", k, t, score_repeats);

    /* Reach: targets from forward solves at random fields 5..80 mT, all directions (fixed seed). */
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 7);
    mscr_reach_spec rs;
    mscr_reach_spec_default(&rs);
    int reached = 0;
    for (int i = 0; i < score_repeats; i++) {
      const double b = 0.005 + 0.075 * gsl_rng_uniform(rng), psi = M_PI * (2.0 * gsl_rng_uniform(rng) - 1.0);
      mscr_shape_solve(rod, b, psi, &p, w, s);
      mscr_reach_result rr;
      const double t0 = mscr_clock_seconds();
      reached += mscr_reach(rod, s->tip_x, s->tip_y, &rs, &p, w, &rr, s2) == MSCR_OK;
      t[i] = mscr_clock_seconds() - t0;
    }
    report("reach, random reachable targets", k, t, score_repeats);
    if (reached != score_repeats) printf("  (%d of %d targets reached)\n", reached, score_repeats);
    gsl_rng_free(rng);
    (void)sink;
    mscr_state_free(s);
    mscr_state_free(s2);
    mscr_scratch_free(w);
    mscr_rod_free(rod);
    mscr_rod_free(soft);
  }
  free(t);
  return 0;
}
