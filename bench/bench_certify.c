/* bench_certify: designs per second of the exhaustive search on a random sample of the paper's space 6^10
 * (0, 0.1, 0.2, 0.3, 0.4, 1 over 10 voxels, K = 100), with 1 and with 2 threads, and the projected wall time of the
 * whole space on this machine: every design scored in full, then with the floor of mscr certify --prune (the 10th
 * best score of a GA run with seed 1 on the same space).
 *
 * usage: bench_certify [BLOCKS [BLOCK_LEN [SEED]]]   (default 40 blocks of 16 consecutive designs, seed 1)
 *
 * The sample is BLOCKS runs of BLOCK_LEN consecutive indices starting at uniformly drawn indices, scored through
 * mscr_certify_run exactly as mscr certify scores them; both thread counts score the same designs and must agree,
 * and the pruned run must keep every design of the full run's top list that scores at or above the floor. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>

#include "mscr/mscr_certify.h"
#include "mscr/mscr_clock.h"
#include "mscr/mscr_design.h"

static double cpu_s(void)
{
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Wall and CPU seconds to score every block with the given thread count. */
static int run(const mscr_certify_space *s, int threads, const uint64_t *start, size_t n_blocks, size_t len,
               mscr_certify_tally *t, double *wall, double *cpu)
{
  mscr_certify_workers *w = mscr_certify_workers_alloc(s, threads);
  if (!w) return -1;
  mscr_certify_tally_clear(t);
  const double w0 = mscr_clock_seconds(), c0 = cpu_s();
  for (size_t b = 0; b < n_blocks; ++b)
    if (mscr_certify_run(s, w, start[b], start[b] + len, t) != MSCR_OK) {
      mscr_certify_workers_free(w);
      return -1;
    }
  *wall = mscr_clock_seconds() - w0;
  *cpu = cpu_s() - c0;
  mscr_certify_workers_free(w);
  return 0;
}

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  const size_t n_blocks = argc > 1 ? (size_t)strtoul(argv[1], NULL, 10) : 40;
  const size_t len = argc > 2 ? (size_t)strtoul(argv[2], NULL, 10) : 16;
  const unsigned long seed = argc > 3 ? strtoul(argv[3], NULL, 10) : 1;
  if (n_blocks == 0 || len == 0) {
    fprintf(stderr, "bench_certify: BLOCKS and BLOCK_LEN must be positive\n");
    return 2;
  }
  mscr_certify_space s;
  char why[256];
  if (mscr_certify_space_init(&s, mscr_material_phi_set, MSCR_MATERIAL_PHI_SET_SIZE, MSCR_DESIGN_DEFAULT_VOXELS, why,
                              sizeof why) != MSCR_OK) {
    fprintf(stderr, "bench_certify: %s\n", why);
    return 1;
  }
  const uint64_t total = mscr_certify_total(&s);
  uint64_t *start = malloc(n_blocks * sizeof *start);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  mscr_certify_tally *t1 = mscr_certify_tally_alloc(s.top_n), *t2 = mscr_certify_tally_alloc(s.top_n);
  mscr_certify_tally *full = mscr_certify_tally_alloc(s.top_n); /* the full run's tally, to compare with */
  if (!start || !rng || !t1 || !t2 || !full) return 1;
  gsl_rng_set(rng, seed);
  for (size_t b = 0; b < n_blocks; ++b) {
    /* Two draws make a uniform index below 2^62, reduced into the space (6^10 is far below 2^32, so the bias of the
     * reduction is negligible). */
    const uint64_t r = ((uint64_t)gsl_rng_get(rng) << 31) ^ (uint64_t)gsl_rng_get(rng);
    start[b] = r % (total - len);
  }
  const size_t n = n_blocks * len;
  printf("sample: %zu designs (%zu blocks of %zu) of %" PRIu64 ", seed %lu\n", n, n_blocks, len, total, seed);
  int ok = 1;
  for (int pruned = 0; pruned < 2; ++pruned) {
    if (pruned) {
      mscr_ga_params ga;
      mscr_ga_params_default(&ga);
      size_t scored = 0;
      const double g0 = mscr_clock_seconds();
      if (mscr_certify_floor_from_ga(&s, &ga, &s.floor, &scored, why, sizeof why) != MSCR_OK) {
        fprintf(stderr, "bench_certify: %s\n", why);
        return 1;
      }
      printf("\nwith the floor %.4f deg (GA run: %zu designs, %.2f s wall on all cores, not in the rates below)\n",
             s.floor * 180.0 / M_PI, scored, mscr_clock_seconds() - g0);
    } else {
      printf("\nevery design scored in full\n");
    }
    double wall1, cpu1, wall2, cpu2;
    if (run(&s, 1, start, n_blocks, len, t1, &wall1, &cpu1) || run(&s, 2, start, n_blocks, len, t2, &wall2, &cpu2)) {
      fprintf(stderr, "bench_certify: the run failed\n");
      return 1;
    }
    const int same = t1->feasible == t2->feasible && t1->failed == t2->failed && t1->top_len == t2->top_len &&
                     t1->below_floor == t2->below_floor &&
                     memcmp(t1->top, t2->top, t1->top_len * sizeof *t1->top) == 0 &&
                     memcmp(t1->histogram, t2->histogram, sizeof t1->histogram) == 0;
    ok = ok && same;
    const double rate1 = (double)n / wall1, rate2 = (double)n / wall2;
    printf("  scored in full %" PRIu64 ", below the floor %" PRIu64 ", feasible %" PRIu64 ", failed %" PRIu64 "\n",
           t1->evaluated, t1->below_floor, t1->feasible, t1->failed);
    printf("  1 thread : %.3f s wall, %.3f s CPU, %.1f designs/s, %.3f ms CPU per design\n", wall1, cpu1, rate1,
           1e3 * cpu1 / (double)n);
    printf("  2 threads: %.3f s wall, %.3f s CPU, %.1f designs/s, speed-up %.2f\n", wall2, cpu2, rate2, rate2 / rate1);
    printf("  1 and 2 threads agree: %s\n", same ? "yes" : "NO");
    printf("  projected wall time of %" PRIu64 " designs: %.2f h on 1 core, %.2f h on 2 threads\n", total,
           (double)total / rate1 / 3600.0, (double)total / rate2 / 3600.0);
    if (!pruned) {
      mscr_certify_tally_merge(full, t1);
      if (t1->top_len > 0)
        printf("  best of the sample: index %" PRIu64 ", %.4f deg\n", t1->top[0].index,
               t1->top[0].score * 180.0 / M_PI);
    } else {
      /* Every entry of the full top list at or above the floor must be in the pruned one, at the same place. */
      size_t k = 0;
      while (k < full->top_len && full->top[k].score >= s.floor) {
        if (k >= t1->top_len || memcmp(&full->top[k], &t1->top[k], sizeof t1->top[k]) != 0) ok = 0;
        k++;
      }
      printf("  the %zu designs of the full run's top list at or above the floor are kept: %s\n", k, ok ? "yes" : "NO");
    }
  }
  free(start);
  gsl_rng_free(rng);
  mscr_certify_tally_free(t1);
  mscr_certify_tally_free(t2);
  mscr_certify_tally_free(full);
  return ok ? 0 : 1;
}
