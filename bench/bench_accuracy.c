/* Accuracy of the two schemes against the continuum limit: the tip's distance from it at K = 25 (20 for a design of
 * 10 voxels), 50, 100, 200 and 400, the largest and the median over fields 5 to 80 mT and field angles 0 to 180 deg
 * (steps of 15 deg) where the state is stable. The limit is the second-order scheme's Richardson extrapolation from
 * K = 800 and 1600, X = X_1600 + (X_1600 - X_800) / 3; it is checked against the paper's own, first-order,
 * extrapolation 2 X_1600 - X_800, which the program prints too. This is the table of docs/model.md.
 * Usage: bench_accuracy [design PHI,...]: the default design, then the uniform 0.2 rod (one voxel). */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_design.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_shape.h"

typedef struct {
  double x, y;
  int ok;
} tip;

static tip solve(const double *phi, size_t n_voxels, size_t k, mscr_scheme scheme, double b, double psi)
{
  mscr_material m;
  mscr_material_default(&m);
  mscr_params p;
  mscr_params_default(&p);
  p.elements = k;
  p.scheme = scheme;
  p.check_out_of_plane = 0;
  tip t = {NAN, NAN, 0};
  mscr_rod *rod = NULL;
  if (mscr_rod_from_design(&m, phi, n_voxels, &p, &rod, NULL, 0) != MSCR_OK) return t;
  mscr_scratch *w = mscr_scratch_alloc(k);
  mscr_state *s = mscr_state_alloc(k);
  if (w && s && mscr_shape_solve(rod, b, psi, &p, w, s) == MSCR_OK && s->stable_in_plane)
    t = (tip){s->tip_x, s->tip_y, 1};
  mscr_state_free(s);
  mscr_scratch_free(w);
  mscr_rod_free(rod);
  return t;
}

static int by_value(const void *a, const void *b)
{
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

#define N_K 5
#define N_FIELDS 6
#define N_ANGLES 13
#define N_CASES (N_FIELDS * N_ANGLES)

static void table(const char *name, const double *phi, size_t n_voxels)
{
  const size_t ks[N_K] = {n_voxels == 1 ? 25 : 20, 50, 100, 200, 400};
  const double fields[N_FIELDS] = {0.005, 0.01, 0.02, 0.04, 0.06, 0.08};
  static double err[2][N_K][N_CASES];
  size_t n = 0;
  double limits_apart = 0.0, length = 0.0;
  mscr_material m;
  mscr_material_default(&m);
  length = m.length;
  for (size_t f = 0; f < N_FIELDS; f++)
    for (int a = 0; a < N_ANGLES; a++) {
      const double b = fields[f], psi = (double)(15 * a) * M_PI / 180.0;
      const tip l800 = solve(phi, n_voxels, 800, MSCR_SCHEME_SECOND_ORDER, b, psi);
      const tip l1600 = solve(phi, n_voxels, 1600, MSCR_SCHEME_SECOND_ORDER, b, psi);
      const tip p800 = solve(phi, n_voxels, 800, MSCR_SCHEME_PAPER, b, psi);
      const tip p1600 = solve(phi, n_voxels, 1600, MSCR_SCHEME_PAPER, b, psi);
      if (!l800.ok || !l1600.ok || !p800.ok || !p1600.ok) continue;
      const double lx = l1600.x + (l1600.x - l800.x) / 3.0, ly = l1600.y + (l1600.y - l800.y) / 3.0;
      const double px = 2.0 * p1600.x - p800.x, py = 2.0 * p1600.y - p800.y;
      int all = 1;
      double e[2][N_K];
      for (size_t s = 0; s < 2 && all; s++)
        for (size_t j = 0; j < N_K && all; j++) {
          const tip t = solve(phi, n_voxels, ks[j], s ? MSCR_SCHEME_SECOND_ORDER : MSCR_SCHEME_PAPER, b, psi);
          all = t.ok;
          e[s][j] = hypot(t.x - lx, t.y - ly);
        }
      if (!all) continue;
      for (size_t s = 0; s < 2; s++)
        for (size_t j = 0; j < N_K; j++) err[s][j][n] = e[s][j];
      limits_apart = fmax(limits_apart, hypot(px - lx, py - ly));
      n++;
    }
  printf("%s: %zu stable states (5 to 80 mT, 0 to 180 deg); tip distance from the continuum limit [um], max (median)\n",
         name, n);
  printf("  %-14s", "K");
  for (size_t j = 0; j < N_K; j++) printf(" %17zu", ks[j]);
  printf("\n");
  for (size_t s = 0; s < 2; s++) {
    printf("  %-14s", s ? "second-order" : "paper");
    for (size_t j = 0; j < N_K; j++) {
      qsort(err[s][j], n, sizeof(double), by_value);
      printf("   %7.2f (%6.2f)", 1e6 * err[s][j][n - 1], 1e6 * err[s][j][n / 2]);
    }
    printf("\n");
  }
  printf("  the two extrapolated limits (second order from K = 800, 1600; paper's first order from the same) agree "
         "to %.3f um (%.1e L)\n",
         1e6 * limits_apart, limits_apart / length);
}

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  if (argc > 2 && strcmp(argv[1], "design") == 0) {
    double *phi = NULL;
    size_t n = 0;
    char why[256];
    if (mscr_design_parse_phi(argv[2], &phi, &n, why, sizeof why) != MSCR_OK) {
      fprintf(stderr, "bench_accuracy: %s\n", why);
      return 2;
    }
    table(argv[2], phi, n);
    free(phi);
    return 0;
  }
  if (argc > 1) {
    fprintf(stderr, "usage: bench_accuracy [design PHI,...]\n");
    return 2;
  }
  table("default design [0.2,0,1,1,1,0,1,0,1,1]", mscr_design_default_phi, MSCR_DESIGN_DEFAULT_VOXELS);
  const double uniform[1] = {0.2};
  table("uniform rod phi = 0.2", uniform, 1);
  return 0;
}
