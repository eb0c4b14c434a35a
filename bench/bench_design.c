/* The paper's design optimisation at its settings: wall time of a full default run (target <= 5 s on two cores), and
 * for seeds 1..N (default 10) the generations, the unique designs solved, the best score and the rule that stopped
 * the run. Usage: bench_design [seeds [threads]]  (threads 0 = all cores). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <gsl/gsl_errno.h>

#include "mscr/mscr_clock.h"
#include "mscr/mscr_ga.h"

#define RAD_TO_DEG (180.0 / M_PI)
#define BENCH_SEEDS_DEFAULT 10
/* The paper's optimum scores 161 deg on its B1 grid; the score with an exact band edge gives 161.6 deg. */
#define BENCH_PAPER_SCORE_DEG 161.0

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  const long seeds = argc > 1 ? strtol(argv[1], NULL, 10) : BENCH_SEEDS_DEFAULT;
  const long threads = argc > 2 ? strtol(argv[2], NULL, 10) : 0;
  if (seeds < 1 || threads < 0) {
    fprintf(stderr, "usage: bench_design [seeds >= 1 [threads >= 0]]\n");
    return 2;
  }

  mscr_ga_params ga;
  mscr_material m;
  mscr_params p;
  mscr_score_spec s;
  mscr_ga_params_default(&ga);
  mscr_material_default(&m);
  mscr_params_default(&p);
  mscr_score_spec_default(&s);
  ga.threads = (unsigned)threads;
  mscr_ga_result *r = mscr_ga_result_alloc(ga.n_voxels, ga.generations_max);
  if (!r) return 1;

  printf("seed  generations  stop_rule    unique  cache_hits  best_gen  score_deg  b1_mT    wall_s  cpu_s  design\n");
  double total = 0.0, worst = 0.0;
  long at_paper = 0;
  for (long seed = 1; seed <= seeds; ++seed) {
    ga.seed = (unsigned long)seed;
    mscr_score_result best;
    char why[256];
    const double t0 = mscr_clock_seconds();
    const clock_t c0 = clock();
    mscr_status st = mscr_ga_optimize_design(&ga, &m, &p, &s, NULL, NULL, r, &best, why, sizeof why);
    const double dt = mscr_clock_seconds() - t0;
    /* CPU time of all threads: on a loaded machine the wall time says little, this says what the run costs. */
    const double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
    if (st != MSCR_OK) {
      fprintf(stderr, "seed %ld: %s\n", seed, why);
      mscr_ga_result_free(r);
      return 1;
    }
    total += dt;
    if (dt > worst) worst = dt;
    if (best.score * RAD_TO_DEG >= BENCH_PAPER_SCORE_DEG) ++at_paper;
    printf("%4ld  %11zu  %-11s  %6zu  %10zu  %8zu  %9.3f  %7.3f  %6.2f  %5.2f  [", seed, r->generations,
           mscr_ga_stop_name(r->stop_rule), r->unique_designs, r->cache_hits, r->best_generation,
           best.score * RAD_TO_DEG, best.field1 * 1e3, dt, cpu);
    for (size_t i = 0; i < ga.n_voxels; ++i) printf("%s%g", i ? "," : "", r->best_phi[i]);
    printf("]%s\n", r->failed_designs ? " (some designs failed to solve)" : "");
  }
  printf("mean wall time %.2f s, worst %.2f s over %ld seeds; %ld of %ld reach the paper's %.0f deg or more\n",
         total / (double)seeds, worst, seeds, at_paper, seeds, BENCH_PAPER_SCORE_DEG);
  mscr_ga_result_free(r);
  return 0;
}
