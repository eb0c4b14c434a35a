#include "figures_space.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "mscr/mscr_file.h"
#include "mscr/mscr_space.h"
#include "svg.h"

#define M_TO_MM 1e3
#define RAD_TO_DEG (180.0 / M_PI)

/* Canvas and frame [px]. */
#define SPACE_FIG_WIDTH 720.0
#define SPACE_FIG_HEIGHT 520.0
#define SPACE_FIG_MARGIN 40.0
#define SPACE_FIG_LEGEND 200.0

/* The cabinet projection: z drawn at this fraction of its length, at this angle below the x-axis. */
#define OBLIQUE_SCALE 0.5
#define OBLIQUE_ANGLE (M_PI / 4.0)

/* Colours of the verdicts, of the shaft and of the rod. */
#define COLOR_STABLE "#1a9850"
#define COLOR_IN_PLANE_ONLY "#f46d43"
#define COLOR_UNSTABLE "#a50026"
#define COLOR_SHAFT "#888888"
#define COLOR_ROD "#1f78b4"

/* Write the figure that draw makes into path, whole or not at all. */
typedef int (*draw_fn)(FILE *out, const void *arg, char *why, size_t why_size);

static int write_figure(const char *path, draw_fn draw, const void *arg, char *why, size_t why_size)
{
  mscr_file_atomic f;
  if (mscr_file_atomic_open(&f, path, why, why_size) != MSCR_OK) return -1;
  if (draw(f.out, arg, why, why_size) != 0) {
    mscr_file_atomic_abort(&f);
    return -1;
  }
  return mscr_file_atomic_commit(&f, why, why_size) == MSCR_OK ? 0 : -1;
}

/* Axes without ticks whose data ranges [u0, u1] x [v0, v1] (padded) fill the frame at one scale on both axes. */
static void frame_equal(mscr_svg_axes *a, mscr_svg *s, double left, double top, double width, double height, double u0,
                        double u1, double v0, double v1)
{
  const double pad = 0.06 * fmax(u1 - u0, v1 - v0);
  u0 -= pad, u1 += pad, v0 -= pad, v1 += pad;
  const double scale = fmax((u1 - u0) / width, (v1 - v0) / height);
  const double cu = 0.5 * (u0 + u1), cv = 0.5 * (v0 + v1);
  *a = (mscr_svg_axes){.svg = s,
                       .left = left,
                       .top = top,
                       .width = width,
                       .height = height,
                       .x_min = cu - 0.5 * scale * width,
                       .x_max = cu + 0.5 * scale * width,
                       .y_min = cv - 0.5 * scale * height,
                       .y_max = cv + 0.5 * scale * height,
                       .x_tick = 0.0,
                       .y_tick = 0.0};
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* The 3-D view of one state. */

typedef struct {
  const mscr_rod *rod;
  const mscr_state *state;
  double azimuth;
} shape_arg;

static void project(const double p[3], double *u, double *v)
{
  *u = p[0] - OBLIQUE_SCALE * p[2] * cos(OBLIQUE_ANGLE);
  *v = p[1] - OBLIQUE_SCALE * p[2] * sin(OBLIQUE_ANGLE);
}

/* A filled polygon of n points of 3-D [mm], projected. */
static void fill_projected(const mscr_svg_axes *a, const double (*p)[3], size_t n, const char *fill, double opacity)
{
  fputs("<path d=\"", a->svg->out);
  for (size_t i = 0; i < n; i++) {
    double u, v;
    project(p[i], &u, &v);
    fprintf(a->svg->out, "%c%.2f %.2f", i ? 'L' : 'M', mscr_svg_px(a, u), mscr_svg_py(a, v));
  }
  fprintf(a->svg->out, "Z\" fill=\"%s\" fill-opacity=\"%g\" stroke=\"#999999\" stroke-width=\"0.6\"/>\n", fill,
          opacity);
}

static int draw_shape(FILE *out, const void *arg_, char *why, size_t why_size)
{
  const shape_arg *arg = arg_;
  const mscr_rod *rod = arg->rod;
  const size_t n = mscr_space_centerline_points(rod);
  double *xyz = malloc(3 * n * sizeof *xyz), *u = malloc(n * sizeof *u), *v = malloc(n * sizeof *v);
  if (!xyz || !u || !v) {
    free(xyz);
    free(u);
    free(v);
    snprintf(why, why_size, "out of memory drawing the shape");
    return -1;
  }
  mscr_space_centerline(rod, arg->state, arg->azimuth, xyz);
  const double total = (rod->length + rod->advance) * M_TO_MM, axis = 0.45 * total, clamp = 0.04 * total;
  /* The bending plane is drawn over the rod's extent: x from the rod's least to its largest, in-plane out to its
   * farthest point from the axis. */
  double lo_x = 0.0, hi_x = axis, reach = 0.3 * total;
  for (size_t i = 0; i < n; i++) {
    lo_x = fmin(lo_x, xyz[3 * i] * M_TO_MM);
    hi_x = fmax(hi_x, xyz[3 * i] * M_TO_MM);
    reach = fmax(reach, hypot(xyz[3 * i + 1], xyz[3 * i + 2]) * M_TO_MM);
  }
  const double ca = cos(arg->azimuth), sa = sin(arg->azimuth);
  const double plane[4][3] = {{lo_x, -reach * ca, -reach * sa},
                              {hi_x, -reach * ca, -reach * sa},
                              {hi_x, reach * ca, reach * sa},
                              {lo_x, reach * ca, reach * sa}};
  double u0 = -OBLIQUE_SCALE * axis, u1 = axis, v0 = -OBLIQUE_SCALE * axis, v1 = axis;
  for (size_t i = 0; i < n + 4; i++) {
    double p[3], pu, pv;
    for (int c = 0; c < 3; c++)
      p[c] = i < n ? xyz[3 * i + c] * M_TO_MM : plane[i - n][c];
    project(p, &pu, &pv);
    if (i < n) u[i] = pu, v[i] = pv;
    u0 = fmin(u0, pu), u1 = fmax(u1, pu), v0 = fmin(v0, pv), v1 = fmax(v1, pv);
  }

  mscr_svg s;
  mscr_svg_begin(&s, out, SPACE_FIG_WIDTH, SPACE_FIG_HEIGHT);
  mscr_svg_axes a;
  const double frame_w = SPACE_FIG_WIDTH - 2.0 * SPACE_FIG_MARGIN - SPACE_FIG_LEGEND,
               frame_h = SPACE_FIG_HEIGHT - 2.0 * SPACE_FIG_MARGIN;
  frame_equal(&a, &s, SPACE_FIG_MARGIN, SPACE_FIG_MARGIN, frame_w, frame_h, u0, u1, v0, v1);
  const mscr_state *st = arg->state;
  double tip[3];
  mscr_space_from_plane(st->tip_x, st->tip_y, arg->azimuth, tip);
  char title[200];
  snprintf(title, sizeof title, "Shape at %g mT, psi %g deg, azimuth %g deg: tip (%.2f, %.2f, %.2f) mm",
           st->field * 1e3, st->field_angle * RAD_TO_DEG, arg->azimuth * RAD_TO_DEG, tip[0] * M_TO_MM, tip[1] * M_TO_MM,
           tip[2] * M_TO_MM);
  mscr_svg_text(&s, SPACE_FIG_WIDTH / 2.0, 24.0, 14.0, "middle", title);

  /* The bending plane, then the axes and the clamp. */
  fill_projected(&a, plane, 4, "#dbe9f6", 0.35);
  static const char *const names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; k++) {
    double e[3] = {0.0, 0.0, 0.0}, pu, pv;
    e[k] = axis;
    project(e, &pu, &pv);
    const double ox = mscr_svg_px(&a, 0.0), oy = mscr_svg_py(&a, 0.0);
    mscr_svg_line(&s, ox, oy, mscr_svg_px(&a, pu), mscr_svg_py(&a, pv), "black", 1.0);
    mscr_svg_text(&s, mscr_svg_px(&a, pu) + 4.0, mscr_svg_py(&a, pv) - 4.0, 13.0, "start", names[k]);
  }
  const double wall[4][3] = {{0.0, -clamp, -clamp}, {0.0, clamp, -clamp}, {0.0, clamp, clamp}, {0.0, -clamp, clamp}};
  fill_projected(&a, wall, 4, "#444444", 0.9);

  /* The shaft: the soft shaft's elements, or the rigid shaft's one segment; then the magnetic portion. */
  const size_t base = rod->offset > 0.0 ? 1 : rod->n_shaft;
  if (base > 0) mscr_svg_polyline(&a, u, v, base + 1, COLOR_SHAFT, 3.0, NULL);
  mscr_svg_polyline(&a, u + base, v + base, n - base, COLOR_ROD, 2.5, NULL);
  mscr_svg_marker(&a, u[n - 1], v[n - 1], 4.0, COLOR_ROD);

  const mscr_svg_legend_entry legend[] = {
      {"rod (magnetic portion)", COLOR_ROD, NULL, 0},
      {rod->offset > 0.0 ? "rigid shaft" : "soft shaft", COLOR_SHAFT, NULL, 0},
      {"clamp", "#444444", NULL, 1},
      {"bending plane", "#dbe9f6", NULL, 1},
  };
  const size_t n_legend = sizeof legend / sizeof legend[0];
  mscr_svg_legend_at(&s, SPACE_FIG_MARGIN + frame_w + 16.0, SPACE_FIG_MARGIN, legend, n_legend);
  mscr_svg_text(&s, SPACE_FIG_MARGIN + frame_w + 16.0, SPACE_FIG_HEIGHT - SPACE_FIG_MARGIN, 11.0, "start",
                "oblique view: z at half length, 45 deg");
  mscr_svg_end(&s);
  free(xyz);
  free(u);
  free(v);
  return 0;
}

int mscr_fig_space_shape_write(const char *path, const mscr_rod *rod, const mscr_state *state, double azimuth,
                               char *why, size_t why_size)
{
  const shape_arg arg = {.rod = rod, .state = state, .azimuth = azimuth};
  return write_figure(path, draw_shape, &arg, why, why_size);
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* The equilibria of a field in its bending plane. */

static const char *verdict_color(const mscr_equilibrium *e)
{
  if (!e->stable_in_plane) return COLOR_UNSTABLE;
  return e->stable_out_of_plane ? COLOR_STABLE : COLOR_IN_PLANE_ONLY;
}

static int draw_equilibria(FILE *out, const void *arg_, char *why, size_t why_size)
{
  const mscr_fig_equilibria_input *in = arg_;
  const mscr_rod *rod = in->rod;
  const size_t n = mscr_space_centerline_points(rod);
  double *xyz = malloc(3 * n * sizeof *xyz), *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
  if (!xyz || !x || !y) {
    free(xyz);
    free(x);
    free(y);
    snprintf(why, why_size, "out of memory drawing the equilibria");
    return -1;
  }
  /* The ramp's state in the plane's own coordinates (azimuth 0). */
  mscr_space_centerline(rod, in->ramp, 0.0, xyz);
  const double total = (rod->length + rod->advance) * M_TO_MM;
  double x0 = 0.0, x1 = total, y0 = -0.2 * total, y1 = 0.2 * total;
  for (size_t i = 0; i < n; i++) {
    x[i] = xyz[3 * i] * M_TO_MM;
    y[i] = xyz[3 * i + 1] * M_TO_MM;
    x0 = fmin(x0, x[i]), x1 = fmax(x1, x[i]), y0 = fmin(y0, y[i]), y1 = fmax(y1, y[i]);
  }
  for (size_t k = 0; k < in->n; k++) {
    mscr_space_centerline(rod, in->states[k], 0.0, xyz);
    for (size_t i = 0; i < n; i++) {
      const double ex = xyz[3 * i] * M_TO_MM, ey = xyz[3 * i + 1] * M_TO_MM;
      x0 = fmin(x0, ex), x1 = fmax(x1, ex), y0 = fmin(y0, ey), y1 = fmax(y1, ey);
    }
  }

  mscr_svg s;
  mscr_svg_begin(&s, out, SPACE_FIG_WIDTH, SPACE_FIG_HEIGHT);
  mscr_svg_axes a;
  const double left = 70.0, frame_w = SPACE_FIG_WIDTH - left - SPACE_FIG_LEGEND - 24.0,
               frame_h = SPACE_FIG_HEIGHT - SPACE_FIG_MARGIN - 64.0;
  char title[200];
  snprintf(title, sizeof title, "%zu equilibria at %g mT, psi %g deg (bending plane at azimuth %g deg)", in->n,
           in->field * 1e3, in->field_angle * RAD_TO_DEG, in->azimuth * RAD_TO_DEG);
  const double pad = 0.05 * fmax(x1 - x0, y1 - y0);
  mscr_svg_axes_draw(&a, &s, left, SPACE_FIG_MARGIN, frame_w, frame_h, x0 - pad, x1 + pad, y0 - pad, y1 + pad, 1,
                     "x [mm]", "in the bending plane [mm]", title);

  /* The straight rod for reference, the ramp's state, then every tip, the ramp's ringed. */
  const double straight_x[2] = {0.0, total}, straight_y[2] = {0.0, 0.0};
  mscr_svg_polyline(&a, straight_x, straight_y, 2, "#bbbbbb", 1.0, "4,3");
  const size_t base = rod->offset > 0.0 ? 1 : rod->n_shaft;
  /* Every other equilibrium's centreline in its verdict's colour (dashed when unstable in the plane), then the ramp's
   * on top. */
  for (size_t k = 0; k < in->n; k++) {
    if (in->equilibria[k].ramp) continue;
    mscr_space_centerline(rod, in->states[k], 0.0, xyz);
    for (size_t i = 0; i < n; i++) {
      x[i] = xyz[3 * i] * M_TO_MM;
      y[i] = xyz[3 * i + 1] * M_TO_MM;
    }
    mscr_svg_polyline(&a, x, y, n, verdict_color(&in->equilibria[k]), 1.2,
                      in->equilibria[k].stable_in_plane ? NULL : "5,3");
  }
  mscr_space_centerline(rod, in->ramp, 0.0, xyz);
  for (size_t i = 0; i < n; i++) {
    x[i] = xyz[3 * i] * M_TO_MM;
    y[i] = xyz[3 * i + 1] * M_TO_MM;
  }
  if (base > 0) mscr_svg_polyline(&a, x, y, base + 1, COLOR_SHAFT, 2.5, NULL);
  mscr_svg_polyline(&a, x + base, y + base, n - base, "#333333", 1.8, NULL);
  for (size_t k = 0; k < in->n; k++) {
    const mscr_equilibrium *e = &in->equilibria[k];
    if (e->ramp) {
      fprintf(s.out, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"8\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/>\n",
              mscr_svg_px(&a, e->tip_x * M_TO_MM), mscr_svg_py(&a, e->tip_y * M_TO_MM));
    }
    mscr_svg_marker(&a, e->tip_x * M_TO_MM, e->tip_y * M_TO_MM, 4.5, verdict_color(e));
  }
  mscr_svg_marker(&a, 0.0, 0.0, 4.0, "black");

  /* The field's direction, as an arrow below the legend. */
  const double ax = left + frame_w + 16.0 + 60.0, ay = SPACE_FIG_MARGIN + 190.0, len = 28.0;
  const double bx = ax + 0.5 * len * cos(in->field_angle), by = ay - 0.5 * len * sin(in->field_angle);
  mscr_svg_line(&s, 2.0 * ax - bx, 2.0 * ay - by, bx, by, "#6a3d9a", 2.0);
  for (int side = -1; side <= 1; side += 2) {
    const double back = in->field_angle + M_PI + side * 0.45;
    mscr_svg_line(&s, bx, by, bx + 9.0 * cos(back), by - 9.0 * sin(back), "#6a3d9a", 2.0);
  }
  mscr_svg_text(&s, ax, ay + 32.0, 11.0, "middle", "field direction");

  const mscr_svg_legend_entry legend[] = {
      {"stable in 3-D", COLOR_STABLE, NULL, 1},
      {"stable in the plane only", COLOR_IN_PLANE_ONLY, NULL, 1},
      {"unstable (dashed)", COLOR_UNSTABLE, NULL, 1},
      {"ramp's state (ringed tip)", "#333333", NULL, 0},
      {"straight rod", "#bbbbbb", "4,3", 0},
  };
  mscr_svg_legend_at(&s, left + frame_w + 16.0, SPACE_FIG_MARGIN, legend, sizeof legend / sizeof legend[0]);
  mscr_svg_end(&s);
  free(xyz);
  free(x);
  free(y);
  return 0;
}

int mscr_fig_space_equilibria_write(const char *path, const mscr_fig_equilibria_input *in, char *why, size_t why_size)
{
  return write_figure(path, draw_equilibria, in, why, why_size);
}
