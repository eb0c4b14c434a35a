/* A case where the uniform model misses: the example three-coil system, the default design (K = 100, second order),
 * the clamp at (-15, 3, 0) mm of the system's frame leaving along +x, and a target that the 3-D rod reaches at 20 mT.
 * The uniform model's reach answers with a field at the clamp; its currents, in the coils' real field, put the tip
 * elsewhere; the 3-D reach with currents hits the target. Prints the figures, and with --svg FILE draws the three
 * centrelines seen from above (x, y) and from the side (x, z).
 *
 *   bench_rod3_case [--svg FILE] */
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

static double dist3(const double a[3], const double b[3])
{
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/* The 3-D centreline of the currents (n points) into xyz. */
static int centreline(const mscr_rod *rod, const mscr_field3_system *fs, const mscr_params *p, mscr_rod3_work *w,
                      mscr_state3 *s, double *xyz)
{
  const mscr_field3 f = {mscr_field3_system_eval, (void *)fs};
  if (mscr_rod3_solve(rod, &f, NULL, NULL, p, w, s, NULL, 0) != MSCR_OK) return 0;
  memcpy(xyz, s->point, 3 * s->n_points * sizeof *xyz);
  return 1;
}

static void polyline(FILE *out, const double *xyz, size_t n, int a, int b, double x0, double y0, double scale,
                     const char *colour, const char *dash)
{
  fprintf(out, "<polyline fill='none' stroke='%s' stroke-width='2' %s points='", colour, dash);
  for (size_t i = 0; i < n; i++)
    fprintf(out, "%.2f,%.2f ", x0 + scale * 1e3 * xyz[3 * i + a], y0 - scale * 1e3 * xyz[3 * i + b]);
  fprintf(out, "'/>\n");
}

int main(int argc, char **argv)
{
  const char *svg = NULL;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--svg") == 0 && i + 1 < argc)
      svg = argv[++i];
    else {
      fprintf(stderr, "bench_rod3_case: unknown argument %s (usage: bench_rod3_case [--svg FILE])\n", argv[i]);
      return 2;
    }
  }
  mscr_material m;
  mscr_params p;
  mscr_rod *rod = bench_navigation_rod(100, &m, &p);
  if (!rod) return 1;
  mscr_system *s = bench_example_system("three_coils", 1, "bench_rod3_case");
  if (!s) return 1;
  const size_t n = rod->n_elements, np = mscr_space_centerline_points(rod);
  mscr_rod3_work *w = mscr_rod3_work_alloc(n);
  mscr_state3 *st = mscr_state3_alloc(n, np);
  mscr_scratch *sc = mscr_scratch_alloc(n);
  mscr_state *planar = mscr_state_alloc(n);
  double *real_uniform = malloc(3 * np * sizeof *real_uniform), *model_uniform = malloc(3 * np * sizeof *real_uniform),
         *hit = malloc(3 * np * sizeof *hit);
  if (!w || !st || !sc || !planar || !real_uniform || !model_uniform || !hit) return 1;

  mscr_rod3_reach_spec spec;
  mscr_rod3_reach_spec_default(&spec, &m);
  spec.system = s;
  spec.clamp[0] = -0.015;
  spec.clamp[1] = 0.003;
  mscr_field_limit *limit = mscr_field_limit_at_pose(s, spec.clamp, spec.rotation);
  spec.space.reach.field_limit = limit;
  /* The target: the 3-D tip of 20 mT at psi = 86 deg in the plane alpha = 17 deg at the clamp. */
  double b[3], currents[MSCR_SYSTEM_COILS_MAX], target[3];
  mscr_space_field_vector(0.02, 1.5, 0.3, b);
  if (mscr_system_currents(s, spec.clamp, b, 0, currents, NULL, NULL, 0) != MSCR_OK) return 1;
  mscr_field3_system fs;
  mscr_field3_system_set(&fs, s, spec.clamp, NULL, currents);
  if (!centreline(rod, &fs, &p, w, st, hit)) return 1;
  memcpy(target, st->tip, sizeof target);

  mscr_rod3_reach_result r;
  char why[512] = "";
  const mscr_status status = mscr_rod3_reach(rod, target, &spec, &p, &r, why, sizeof why);
  if (status != MSCR_OK) {
    fprintf(stderr, "bench_rod3_case: the 3-D reach failed: %s\n", why);
    return 1;
  }
  /* The uniform answer: its model's centreline, and its currents' real one. */
  double strength, psi, alpha, uc[MSCR_SYSTEM_COILS_MAX];
  mscr_space_field_of_vector(r.uniform_field_vector, &strength, &psi, &alpha);
  if (mscr_shape_solve(rod, strength, psi, &p, sc, planar) != MSCR_OK) return 1;
  mscr_space_centerline(rod, planar, alpha, model_uniform);
  if (mscr_system_currents(s, spec.clamp, r.uniform_field_vector, 0, uc, NULL, NULL, 0) != MSCR_OK) return 1;
  mscr_field3_system fu;
  mscr_field3_system_set(&fu, s, spec.clamp, NULL, uc);
  if (!centreline(rod, &fu, &p, w, st, real_uniform)) return 1;
  mscr_field3_system_set(&fs, s, spec.clamp, NULL, r.currents);
  if (!centreline(rod, &fs, &p, w, st, hit)) return 1;

  printf("target (clamp frame) %.3f %.3f %.3f mm\n", 1e3 * target[0], 1e3 * target[1], 1e3 * target[2]);
  printf("uniform model: field %.3f %.3f %.3f mT, currents %.2f %.2f %.2f A; its tip in its model %.4f mm from the "
         "target, in the real field %.3f mm\n",
         1e3 * r.uniform_field_vector[0], 1e3 * r.uniform_field_vector[1], 1e3 * r.uniform_field_vector[2], uc[0],
         uc[1], uc[2], 1e3 * dist3(model_uniform + 3 * (np - 1), target),
         1e3 * dist3(real_uniform + 3 * (np - 1), target));
  printf("3-D reach: field %.3f %.3f %.3f mT, currents %.2f %.2f %.2f A; tip %.2g mm from the target (%u solves); "
         "stable %d\n",
         1e3 * r.field_vector[0], 1e3 * r.field_vector[1], 1e3 * r.field_vector[2], r.currents[0], r.currents[1],
         r.currents[2], 1e3 * r.distance, r.solves, r.stable);
  if (svg) {
    FILE *out = fopen(svg, "w");
    if (!out) {
      fprintf(stderr, "bench_rod3_case: cannot write %s\n", svg);
      return 1;
    }
    const double scale = 14.0; /* px per mm */
    fprintf(out, "<svg xmlns='http://www.w3.org/2000/svg' width='980' height='520' font-family='sans-serif' "
                 "font-size='14'>\n<rect width='980' height='520' fill='white'/>\n");
    const char *titles[2] = {"from above: x (mm) right, y (mm) up", "from the side: x (mm) right, z (mm) up"};
    for (int panel = 0; panel < 2; panel++) {
      const double x0 = 40 + panel * 480, y0 = 440;
      fprintf(out, "<text x='%.0f' y='30'>%s</text>\n", x0, titles[panel]);
      fprintf(out, "<line x1='%.0f' y1='%.0f' x2='%.0f' y2='%.0f' stroke='#999'/>\n", x0, y0, x0 + 30 * scale, y0);
      fprintf(out, "<line x1='%.0f' y1='%.0f' x2='%.0f' y2='%.0f' stroke='#999'/>\n", x0, y0, x0, y0 - 28 * scale);
      for (int t = 0; t <= 30; t += 10)
        fprintf(out, "<text x='%.0f' y='%.0f'>%d</text>\n", x0 + t * scale - 6, y0 + 18, t);
      for (int t = 10; t <= 20; t += 10)
        fprintf(out, "<text x='%.0f' y='%.0f'>%d</text>\n", x0 - 24, y0 - t * scale + 5, t);
      const int b_axis = panel == 0 ? 1 : 2;
      polyline(out, model_uniform, np, 0, b_axis, x0, y0, scale, "#1f77b4", "stroke-dasharray='6,4'");
      polyline(out, real_uniform, np, 0, b_axis, x0, y0, scale, "#d62728", "");
      polyline(out, hit, np, 0, b_axis, x0, y0, scale, "#2ca02c", "");
      fprintf(out, "<circle cx='%.2f' cy='%.2f' r='5' fill='none' stroke='black' stroke-width='1.5'/>\n",
              x0 + scale * 1e3 * target[0], y0 - scale * 1e3 * target[b_axis]);
    }
    fprintf(out, "<text x='40' y='480' fill='#1f77b4'>- - the uniform model's answer, as that model predicts it "
                 "(on the target)</text>\n");
    fprintf(out, "<text x='40' y='498' fill='#d62728'>the same currents in the coils' real field: %.2f mm off</text>\n",
            1e3 * dist3(real_uniform + 3 * (np - 1), target));
    fprintf(out, "<text x='40' y='516' fill='#2ca02c'>the 3-D reach with currents: on the target (circle)</text>\n");
    fprintf(out, "</svg>\n");
    fclose(out);
  }
  mscr_field_limit_free(limit);
  free(hit);
  free(model_uniform);
  free(real_uniform);
  mscr_state_free(planar);
  mscr_scratch_free(sc);
  mscr_state3_free(st);
  mscr_rod3_work_free(w);
  mscr_system_free(s);
  mscr_rod_free(rod);
  return 0;
}
