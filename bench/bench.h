/* What the benchmark programs share: the default design's rod at K elements, and the medians and 90th percentiles
 * they print. Header-only: each program is one file and this header. */
#ifndef MSCR_BENCH_H
#define MSCR_BENCH_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_design.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_system.h"

/* The default design's rod with K = k elements, with the default material and parameters (p->elements = k) written
 * into *m and *p; NULL when it cannot be made. */
static inline mscr_rod *bench_default_rod(size_t k, mscr_material *m, mscr_params *p)
{
  mscr_material_default(m);
  mscr_params_default(p);
  p->elements = k;
  mscr_rod *rod = NULL;
  if (mscr_rod_from_design(m, mscr_design_default_phi, MSCR_DESIGN_DEFAULT_VOXELS, p, &rod, NULL, 0) != MSCR_OK)
    return NULL;
  return rod;
}

/* The default design's rod with K = k elements in the navigation answers' scheme (MSCR_SCHEME_NAVIGATION), the
 * scheme in *p too; otherwise as bench_default_rod. */
static inline mscr_rod *bench_navigation_rod(size_t k, mscr_material *m, mscr_params *p)
{
  mscr_material_default(m);
  mscr_params_default(p);
  p->elements = k;
  p->scheme = MSCR_SCHEME_NAVIGATION;
  mscr_rod *rod = NULL;
  if (mscr_rod_from_design(m, mscr_design_default_phi, MSCR_DESIGN_DEFAULT_VOXELS, p, &rod, NULL, 0) != MSCR_OK)
    return NULL;
  return rod;
}

/* The arguments [count [K]] of a benchmark program: *count (default_count when not given) must be positive, K
 * (default 100) a positive multiple of the default design's 10 voxels. 0 when they are, else prints one line
 * naming program and what is counted and returns 2, the exit status. */
static inline int bench_count_and_k(int argc, char **argv, const char *program, const char *counted, int default_count,
                                    int *count, size_t *k)
{
  *count = argc > 1 ? atoi(argv[1]) : default_count;
  const long k_arg = argc > 2 ? atol(argv[2]) : 100;
  if (*count < 1 || k_arg < 10 || k_arg % 10 != 0) {
    fprintf(stderr, "%s: %s must be positive and K a positive multiple of 10\n", program, counted);
    return 2;
  }
  *k = (size_t)k_arg;
  return 0;
}

static inline int bench_ascending(const void *a, const void *b)
{
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Sort the n times t [s] and print their median and 90th percentile [ms], with how many of the n moves were safe. */
static inline void bench_print_times(const char *what, size_t k, double *t, int n, int safe)
{
  qsort(t, (size_t)n, sizeof *t, bench_ascending);
  printf("  %-58s K=%-4zu median %8.3f ms   p90 %8.3f ms   (%d of %d safe)\n", what, k, 1e3 * t[n / 2],
         1e3 * t[(9 * n) / 10], safe, n);
}

/* The example navigation system config/systems/NAME.yaml of the source tree, with NAME_limits.yaml when with_limits
 * is 1; NULL, after one line on stderr naming program and the file's error, when it cannot be read. The build passes
 * the sources by their absolute paths, so the repository root is two levels above this file. */
static inline mscr_system *bench_example_system(const char *name, int with_limits, const char *program)
{
  char root[1024], cal[1200], lim[1200], why[512] = "";
  snprintf(root, sizeof root, "%s", __FILE__);
  for (int up = 0; up < 2; ++up) {
    char *slash = strrchr(root, '/');
    if (slash)
      *slash = '\0';
    else
      snprintf(root, sizeof root, ".");
  }
  snprintf(cal, sizeof cal, "%s/config/systems/%s.yaml", root, name);
  snprintf(lim, sizeof lim, "%s/config/systems/%s_limits.yaml", root, name);
  mscr_system *s = NULL;
  if (mscr_system_load(cal, with_limits ? lim : NULL, &s, why, sizeof why) != MSCR_OK)
    fprintf(stderr, "%s: %s\n", program, why);
  return s;
}

#endif /* MSCR_BENCH_H */
