/* The uniform model's error in the example systems: over a grid of clamp positions and fields at the clamp, the
 * distance between the 3-D tip in the coils' real field and the uniform answer for the field at the clamp (the
 * planar solve rotated into the field's plane), and how much of it the field's variation alone makes (the 3-D solve
 * with the gradient force left out). Fields the coils cannot make within their limits are skipped and counted.
 *
 *   bench_uniform_error [strength_mT ...]     (default 10 20 30)
 *
 * The grid: the clamp at x in {-30, -15, 0} mm and y, z in {-15, 0, 15} mm of the system's frame, leaving along +x;
 * field angles psi in {30, 60, 90, 120, 150} deg and bending planes alpha every 60 deg. The default design, K = 100,
 * second-order scheme. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "mscr/mscr_currents.h"
#include "mscr/mscr_rod3.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"

/* A field without its gradient: the variation along the rod alone, no magnetic force. */
static int without_gradient(void *context, const double p[3], double b[3], double g[9])
{
  const int bad = mscr_field3_system_eval(context, p, b, g);
  memset(g, 0, 9 * sizeof *g);
  return bad;
}

static double dist3(const double a[3], const double b[3])
{
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

#define GRID_MAX 4096

int main(int argc, char **argv)
{
  double strengths[16] = {0.010, 0.020, 0.030};
  int n_strengths = 3;
  if (argc > 1) {
    n_strengths = 0;
    for (int i = 1; i < argc && n_strengths < 16; i++) {
      const double mt = atof(argv[i]);
      if (!(mt > 0.0 && mt <= 80.0)) {
        fprintf(stderr, "bench_uniform_error: a strength must be in (0, 80] mT (got %s)\n", argv[i]);
        return 2;
      }
      strengths[n_strengths++] = 1e-3 * mt;
    }
  }
  mscr_material m;
  mscr_params p;
  mscr_rod *rod = bench_navigation_rod(100, &m, &p);
  if (!rod) return 1;
  p.check_out_of_plane = 0;
  const size_t n = rod->n_elements, np = mscr_space_centerline_points(rod);
  mscr_rod3_work *w = mscr_rod3_work_alloc(n);
  mscr_state3 *s3 = mscr_state3_alloc(n, np);
  mscr_scratch *scratch = mscr_scratch_alloc(n);
  mscr_state *planar = mscr_state_alloc(n);
  static double err[GRID_MAX], var[GRID_MAX];
  const char *names[2] = {"three_coils", "eight_coils"};
  printf("The uniform model's tip error [mm] (median, 90th percentile, max) over clamp positions and field "
         "directions;\n'variation' is the 3-D tip without the gradient force against the uniform tip.\n");
  for (int sys = 0; sys < 2; sys++) {
    mscr_system *s = bench_example_system(names[sys], 1, "bench_uniform_error");
    if (!s) return 1;
    printf("%s:\n", names[sys]);
    for (int q = 0; q < n_strengths; q++) {
      int count = 0, skipped = 0, failed = 0;
      for (int ix = 0; ix < 3; ix++)
        for (int iy = 0; iy < 3; iy++)
          for (int iz = 0; iz < 3; iz++)
            for (int ip = 1; ip <= 5; ip++)
              for (int ia = 0; ia < 6; ia++) {
                const double clamp[3] = {-0.03 + 0.015 * ix, -0.015 + 0.015 * iy, -0.015 + 0.015 * iz};
                const double psi = ip * M_PI / 6.0, alpha = ia * M_PI / 3.0;
                double b[3], currents[MSCR_SYSTEM_COILS_MAX];
                mscr_space_field_vector(strengths[q], psi, alpha, b);
                if (mscr_system_currents(s, clamp, b, 0, currents, NULL, NULL, 0) != MSCR_OK) {
                  skipped++;
                  continue;
                }
                mscr_field3_system fs;
                mscr_field3_system_set(&fs, s, clamp, NULL, currents);
                const mscr_field3 f = {mscr_field3_system_eval, &fs}, fv = {without_gradient, &fs};
                if (mscr_shape_solve(rod, strengths[q], psi, &p, scratch, planar) != MSCR_OK ||
                    mscr_rod3_solve(rod, &f, NULL, NULL, &p, w, s3, NULL, 0) != MSCR_OK) {
                  failed++;
                  continue;
                }
                double uniform[3];
                mscr_space_from_plane(planar->tip_x, planar->tip_y, alpha, uniform);
                const double e = dist3(uniform, s3->tip);
                if (mscr_rod3_solve(rod, &fv, NULL, NULL, &p, w, s3, NULL, 0) != MSCR_OK) {
                  failed++;
                  continue;
                }
                if (count < GRID_MAX) {
                  err[count] = e;
                  var[count] = dist3(uniform, s3->tip);
                  count++;
                }
              }
      if (count == 0) {
        printf("  %4.0f mT: no field of the grid within the limits (%d skipped)\n", 1e3 * strengths[q], skipped);
        continue;
      }
      qsort(err, (size_t)count, sizeof *err, bench_ascending);
      qsort(var, (size_t)count, sizeof *var, bench_ascending);
      printf("  %4.0f mT: error %6.3f %6.3f %6.3f   variation %6.3f %6.3f %6.3f   (%d states, %d beyond the "
             "limits, %d failed; min error %.3f)\n",
             1e3 * strengths[q], 1e3 * err[count / 2], 1e3 * err[(9 * count) / 10], 1e3 * err[count - 1],
             1e3 * var[count / 2], 1e3 * var[(9 * count) / 10], 1e3 * var[count - 1], count, skipped, failed,
             1e3 * err[0]);
    }
    mscr_system_free(s);
  }
  mscr_state_free(planar);
  mscr_scratch_free(scratch);
  mscr_state3_free(s3);
  mscr_rod3_work_free(w);
  mscr_rod_free(rod);
  return 0;
}
