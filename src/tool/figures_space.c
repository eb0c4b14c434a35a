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

/* Axes without ticks whose data ranges [u0, u1] x [v0, v1] (padded) fill the frame at one scale on both axes. */
static void frame_equal(svg_axes *a, svg_canvas *s, double left, double top, double width, double height, double u0,
                        double u1, double v0, double v1)
{
  const double pad = 0.06 * fmax(u1 - u0, v1 - v0);
  u0 -= pad, u1 += pad, v0 -= pad, v1 += pad;
  const double scale = fmax((u1 - u0) / width, (v1 - v0) / height);
  const double cu = 0.5 * (u0 + u1), cv = 0.5 * (v0 + v1);
  *a = (svg_axes){.svg = s,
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
  const double *points3; /* NULL, or a 3-D state's centreline [m] (as many points as the rod's), drawn as the rod
                            with the state dashed beside it as the uniform model's */
} shape_arg;

#define COLOR_UNIFORM "#999999"

static void project(const double p[3], double *u, double *v)
{
  *u = p[0] - OBLIQUE_SCALE * p[2] * cos(OBLIQUE_ANGLE);
  *v = p[1] - OBLIQUE_SCALE * p[2] * sin(OBLIQUE_ANGLE);
}

/* A filled polygon of n points of 3-D [mm], projected. */
static void fill_projected(const svg_axes *a, const double (*p)[3], size_t n, const char *fill, double opacity)
{
  fputs("<path d=\"", a->svg->out);
  for (size_t i = 0; i < n; i++) {
    double u, v;
    project(p[i], &u, &v);
    fprintf(a->svg->out, "%c%.2f %.2f", i ? 'L' : 'M', svg_px(a, u), svg_py(a, v));
  }
  fprintf(a->svg->out, "Z\" fill=\"%s\" fill-opacity=\"%g\" stroke=\"#999999\" stroke-width=\"0.6\"/>\n", fill,
          opacity);
}

/* Room for the *n centreline points of a state of rod (3 *n doubles) and two coordinates of each for two centrelines
 * (4 *n more), in one block to free; NULL with a sentence in why when out of memory. */
static double *centerline_block(const mscr_rod *rod, size_t *n, char *why, size_t why_size)
{
  *n = mscr_space_centerline_points(rod);
  /* And two more coordinates of each for a second centreline (the 3-D one of the shape figure). */
  double *xyz = malloc(7 * *n * sizeof *xyz);
  if (!xyz) snprintf(why, why_size, "out of memory for the figure's %zu points", *n);
  return xyz;
}

static int draw_shape(FILE *out, const void *arg_, char *why, size_t why_size)
{
  const shape_arg *arg = arg_;
  const mscr_rod *rod = arg->rod;
  size_t n;
  double *xyz = centerline_block(rod, &n, why, why_size);
  if (!xyz) return -1;
  double *u = xyz + 3 * n, *v = u + n;   /* the points projected */
  double *u3 = v + n, *v3 = u3 + n;       /* those of points3 */
  const double *p3 = arg->points3;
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
  for (size_t i = 0; p3 && i < n; i++) {
    const double p[3] = {p3[3 * i] * M_TO_MM, p3[3 * i + 1] * M_TO_MM, p3[3 * i + 2] * M_TO_MM};
    lo_x = fmin(lo_x, p[0]);
    hi_x = fmax(hi_x, p[0]);
    project(p, &u3[i], &v3[i]);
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
  for (size_t i = 0; p3 && i < n; i++)
    u0 = fmin(u0, u3[i]), u1 = fmax(u1, u3[i]), v0 = fmin(v0, v3[i]), v1 = fmax(v1, v3[i]);

  svg_canvas s;
  svg_begin(&s, out, SPACE_FIG_WIDTH, SPACE_FIG_HEIGHT);
  svg_axes a;
  const double frame_w = SPACE_FIG_WIDTH - 2.0 * SPACE_FIG_MARGIN - SPACE_FIG_LEGEND,
               frame_h = SPACE_FIG_HEIGHT - 2.0 * SPACE_FIG_MARGIN;
  frame_equal(&a, &s, SPACE_FIG_MARGIN, SPACE_FIG_MARGIN, frame_w, frame_h, u0, u1, v0, v1);
  const mscr_state *st = arg->state;
  double tip[3];
  mscr_space_from_plane(st->tip_x, st->tip_y, arg->azimuth, tip);
  char title[200];
  if (p3) {
    const double *t3 = p3 + 3 * (n - 1);
    snprintf(title, sizeof title, "3-D rod in the coils' field: tip (%.2f, %.2f, %.2f) mm, %.2f mm from the uniform's",
             t3[0] * M_TO_MM, t3[1] * M_TO_MM, t3[2] * M_TO_MM,
             sqrt((t3[0] - tip[0]) * (t3[0] - tip[0]) + (t3[1] - tip[1]) * (t3[1] - tip[1]) +
                  (t3[2] - tip[2]) * (t3[2] - tip[2])) *
                 M_TO_MM);
  } else {
    snprintf(title, sizeof title, "Shape at %g mT, psi %g deg, azimuth %g deg: tip (%.2f, %.2f, %.2f) mm",
             st->field * 1e3, st->field_angle * RAD_TO_DEG, arg->azimuth * RAD_TO_DEG, tip[0] * M_TO_MM,
             tip[1] * M_TO_MM, tip[2] * M_TO_MM);
  }
  svg_text(&s, SPACE_FIG_WIDTH / 2.0, 24.0, 14.0, "middle", title);

  /* The bending plane, then the axes and the clamp. */
  fill_projected(&a, plane, 4, "#dbe9f6", 0.35);
  static const char *const names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; k++) {
    double e[3] = {0.0, 0.0, 0.0}, pu, pv;
    e[k] = axis;
    project(e, &pu, &pv);
    const double ox = svg_px(&a, 0.0), oy = svg_py(&a, 0.0);
    svg_line(&s, ox, oy, svg_px(&a, pu), svg_py(&a, pv), "black", 1.0);
    svg_text(&s, svg_px(&a, pu) + 4.0, svg_py(&a, pv) - 4.0, 13.0, "start", names[k]);
  }
  const double wall[4][3] = {{0.0, -clamp, -clamp}, {0.0, clamp, -clamp}, {0.0, clamp, clamp}, {0.0, -clamp, clamp}};
  fill_projected(&a, wall, 4, "#444444", 0.9);

  /* The shaft: the soft shaft's elements, or the rigid shaft's one segment; then the magnetic portion. */
  const size_t base = rod->offset > 0.0 ? 1 : rod->n_shaft;
  /* With a 3-D centreline the planar state is the uniform model's, drawn dashed beneath it. */
  const double *ru = p3 ? u3 : u, *rv = p3 ? v3 : v;
  if (p3) {
    svg_polyline(&a, u, v, n, COLOR_UNIFORM, 2.0, "5,3");
    svg_marker(&a, u[n - 1], v[n - 1], 3.0, COLOR_UNIFORM);
  }
  if (base > 0) svg_polyline(&a, ru, rv, base + 1, COLOR_SHAFT, 3.0, NULL);
  svg_polyline(&a, ru + base, rv + base, n - base, COLOR_ROD, 2.5, NULL);
  svg_marker(&a, ru[n - 1], rv[n - 1], 4.0, COLOR_ROD);

  const svg_legend_entry legend[] = {
      {p3 ? "3-D rod, coils' field" : "rod (magnetic portion)", COLOR_ROD, NULL, 0},
      {rod->offset > 0.0 ? "rigid shaft" : "soft shaft", COLOR_SHAFT, NULL, 0},
      {"clamp", "#444444", NULL, 1},
      {p3 ? "uniform model's plane" : "bending plane", "#dbe9f6", NULL, 1},
      {"uniform model", COLOR_UNIFORM, "5,3", 0},
  };
  const size_t n_legend = sizeof legend / sizeof legend[0] - (p3 ? 0 : 1);
  svg_legend_at(&s, SPACE_FIG_MARGIN + frame_w + 16.0, SPACE_FIG_MARGIN, legend, n_legend);
  svg_text(&s, SPACE_FIG_MARGIN + frame_w + 16.0, SPACE_FIG_HEIGHT - SPACE_FIG_MARGIN, 11.0, "start",
           "oblique view: z at half length, 45 deg");
  svg_end(&s);
  free(xyz);
  return 0;
}

int fig_space_shape_write(const char *path, const mscr_rod *rod, const mscr_state *state, double azimuth, char *why,
                          size_t why_size)
{
  const shape_arg arg = {.rod = rod, .state = state, .azimuth = azimuth};
  return output_write(path, draw_shape, &arg, why, why_size);
}

int fig_space_shape3_write(const char *path, const mscr_rod *rod, const double *points3, size_t n_points,
                           const mscr_state *uniform, double azimuth, char *why, size_t why_size)
{
  if (n_points != mscr_space_centerline_points(rod)) {
    snprintf(why, why_size, "the 3-D centreline has %zu points, the rod's %zu", n_points,
             mscr_space_centerline_points(rod));
    return -1;
  }
  const shape_arg arg = {.rod = rod, .state = uniform, .azimuth = azimuth, .points3 = points3};
  return output_write(path, draw_shape, &arg, why, why_size);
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
  const fig_equilibria_input *in = arg_;
  size_t n;
  double *xyz = centerline_block(in->rod, &n, why, why_size);
  if (!xyz) return -1;
  const mscr_rod *rod = in->rod;
  double *x = xyz + 3 * n, *y = x + n; /* the points in the bending plane */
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

  svg_canvas s;
  svg_begin(&s, out, SPACE_FIG_WIDTH, SPACE_FIG_HEIGHT);
  svg_axes a;
  const double left = 70.0, frame_w = SPACE_FIG_WIDTH - left - SPACE_FIG_LEGEND - 24.0,
               frame_h = SPACE_FIG_HEIGHT - SPACE_FIG_MARGIN - 64.0;
  char title[200];
  snprintf(title, sizeof title, "%zu equilibria at %g mT, psi %g deg (bending plane at azimuth %g deg)", in->n,
           in->field * 1e3, in->field_angle * RAD_TO_DEG, in->azimuth * RAD_TO_DEG);
  const double pad = 0.05 * fmax(x1 - x0, y1 - y0);
  svg_axes_draw(&a, &s, left, SPACE_FIG_MARGIN, frame_w, frame_h, x0 - pad, x1 + pad, y0 - pad, y1 + pad, 1, "x [mm]",
                "in the bending plane [mm]", title);

  /* The straight rod for reference, the ramp's state, then every tip, the ramp's ringed. */
  const double straight_x[2] = {0.0, total}, straight_y[2] = {0.0, 0.0};
  svg_polyline(&a, straight_x, straight_y, 2, "#bbbbbb", 1.0, "4,3");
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
    svg_polyline(&a, x, y, n, verdict_color(&in->equilibria[k]), 1.2, in->equilibria[k].stable_in_plane ? NULL : "5,3");
  }
  mscr_space_centerline(rod, in->ramp, 0.0, xyz);
  for (size_t i = 0; i < n; i++) {
    x[i] = xyz[3 * i] * M_TO_MM;
    y[i] = xyz[3 * i + 1] * M_TO_MM;
  }
  if (base > 0) svg_polyline(&a, x, y, base + 1, COLOR_SHAFT, 2.5, NULL);
  svg_polyline(&a, x + base, y + base, n - base, "#333333", 1.8, NULL);
  for (size_t k = 0; k < in->n; k++) {
    const mscr_equilibrium *e = &in->equilibria[k];
    if (e->ramp) {
      fprintf(s.out, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"8\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/>\n",
              svg_px(&a, e->tip_x * M_TO_MM), svg_py(&a, e->tip_y * M_TO_MM));
    }
    svg_marker(&a, e->tip_x * M_TO_MM, e->tip_y * M_TO_MM, 4.5, verdict_color(e));
  }
  svg_marker(&a, 0.0, 0.0, 4.0, "black");

  /* The field's direction, as an arrow below the legend. */
  const double ax = left + frame_w + 16.0 + 60.0, ay = SPACE_FIG_MARGIN + 190.0, len = 28.0;
  const double bx = ax + 0.5 * len * cos(in->field_angle), by = ay - 0.5 * len * sin(in->field_angle);
  svg_line(&s, 2.0 * ax - bx, 2.0 * ay - by, bx, by, "#6a3d9a", 2.0);
  for (int side = -1; side <= 1; side += 2) {
    const double back = in->field_angle + M_PI + side * 0.45;
    svg_line(&s, bx, by, bx + 9.0 * cos(back), by - 9.0 * sin(back), "#6a3d9a", 2.0);
  }
  svg_text(&s, ax, ay + 32.0, 11.0, "middle", "field direction");

  const svg_legend_entry legend[] = {
      {"stable in 3-D", COLOR_STABLE, NULL, 1},       {"stable in the plane only", COLOR_IN_PLANE_ONLY, NULL, 1},
      {"unstable (dashed)", COLOR_UNSTABLE, NULL, 1}, {"ramp's state (ringed tip)", "#333333", NULL, 0},
      {"straight rod", "#bbbbbb", "4,3", 0},
  };
  svg_legend_at(&s, left + frame_w + 16.0, SPACE_FIG_MARGIN, legend, sizeof legend / sizeof legend[0]);
  svg_end(&s);
  free(xyz);
  return 0;
}

int fig_space_equilibria_write(const char *path, const fig_equilibria_input *in, char *why, size_t why_size)
{
  return output_write(path, draw_equilibria, in, why, why_size);
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* A field path: its directions on the sphere and the tip's track. */

#define PATH_FIG_WIDTH 1150.0
#define PATH_FIG_HEIGHT 500.0
#define PATH_PANEL 400.0
#define COLOR_SNAP "#d7191c"
#define COLOR_GOAL "#6a3d9a"

/* A polyline of n 3-D points p (x, y, z each, scaled by scale), projected: 0, or -1 when out of memory. */
static int polyline_projected(const svg_axes *a, const double *p, size_t n, double scale, const char *color,
                              double width, const char *dash)
{
  double *u = malloc(2 * (n ? n : 1) * sizeof *u);
  if (!u) return -1;
  double *v = u + (n ? n : 1);
  for (size_t i = 0; i < n; i++) {
    const double q[3] = {p[3 * i] * scale, p[3 * i + 1] * scale, p[3 * i + 2] * scale};
    project(q, &u[i], &v[i]);
  }
  svg_polyline(a, u, v, n, color, width, dash);
  free(u);
  return 0;
}

static void marker_projected(const svg_axes *a, const double p[3], double scale, double r, const char *color, int ring)
{
  const double q[3] = {p[0] * scale, p[1] * scale, p[2] * scale};
  double u, v;
  project(q, &u, &v);
  if (ring)
    fprintf(a->svg->out, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%g\" fill=\"none\" stroke=\"%s\" stroke-width=\"2\"/>\n",
            svg_px(a, u), svg_py(a, v), r, color);
  else
    svg_marker(a, u, v, r, color);
}

static void unit(const double b[3], double d[3])
{
  const double n = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  for (int i = 0; i < 3; i++)
    d[i] = n > 0.0 ? b[i] / n : 0.0;
}

static int draw_path(FILE *out, const void *arg_, char *why, size_t why_size)
{
  const fig_path_input *in = arg_;
  const mscr_path_track *t = in->track;
  const size_t n = t->n_waypoints;
  /* One block for the field directions and the tips of the waypoints. */
  double *dirs = malloc(6 * (n ? n : 1) * sizeof *dirs);
  if (!dirs) {
    snprintf(why, why_size, "out of memory drawing the path");
    return -1;
  }
  double *tips = dirs + 3 * (n ? n : 1);
  /* Directions of the fields along the track; a zero field has none and breaks the line. */
  for (size_t i = 0; i < n; i++) {
    const mscr_path_waypoint *w = &t->waypoints[i];
    unit(w->field_vector, dirs + 3 * i);
    if (w->at.field == 0.0) dirs[3 * i] = dirs[3 * i + 1] = dirs[3 * i + 2] = NAN;
    for (int c = 0; c < 3; c++)
      tips[3 * i + c] = w->tip[c];
  }
  const char *color = in->safe ? COLOR_STABLE : COLOR_IN_PLANE_ONLY;
  svg_canvas s;
  svg_begin(&s, out, PATH_FIG_WIDTH, PATH_FIG_HEIGHT);
  char title[240];
  if (t->snap.kind != MSCR_SNAP_NONE)
    snprintf(title, sizeof title, "Route %s: unsafe, snaps (%s) after %.3g s of %.3g s", in->route,
             mscr_snap_kind_name(t->snap.kind), t->snap.time, t->duration);
  else
    snprintf(title, sizeof title, "Route %s: %s, %.3g s", in->route,
             in->safe ? "safe" : "stable but does not arrive at the goal's equilibrium", t->duration);
  svg_text(&s, PATH_FIG_WIDTH / 2.0, 24.0, 14.0, "middle", title);

  /* Left: the sphere of directions, three great circles and the axis. */
  svg_axes a;
  frame_equal(&a, &s, SPACE_FIG_MARGIN, 50.0, PATH_PANEL, PATH_PANEL, -1.3, 1.3, -1.3, 1.3);
  double circle[3 * 97];
  for (int plane = 0; plane < 3; plane++) {
    for (int j = 0; j <= 96; j++) {
      const double phi = 2.0 * M_PI * j / 96.0, c = cos(phi), sn = sin(phi);
      double *q = circle + 3 * j;
      q[0] = plane == 2 ? 0.0 : c;
      q[1] = plane == 0 ? sn : plane == 2 ? c : 0.0;
      q[2] = plane == 0 ? 0.0 : sn;
    }
    if (polyline_projected(&a, circle, 97, 1.0, "#cccccc", 1.0, plane == 0 ? NULL : "3,3") != 0) goto oom;
  }
  const double axis[6] = {-1.25, 0.0, 0.0, 1.25, 0.0, 0.0};
  if (polyline_projected(&a, axis, 2, 1.0, "black", 1.0, NULL) != 0) goto oom;
  const double far[3] = {-1.0, 0.0, 0.0}, near[3] = {1.0, 0.0, 0.0};
  marker_projected(&a, far, 1.0, 6.0, "black", 1);
  marker_projected(&a, near, 1.0, 3.0, "black", 0);
  svg_text(&s, svg_px(&a, -1.25), svg_py(&a, 0.0) - 8.0, 12.0, "start", "-x: the axis's far side");
  svg_text(&s, svg_px(&a, 1.2), svg_py(&a, 0.0) - 8.0, 12.0, "end", "+x");
  if (polyline_projected(&a, dirs, n, 1.0, color, 2.5, NULL) != 0) goto oom;
  if (n > 0 && !isnan(dirs[0])) marker_projected(&a, dirs, 1.0, 4.0, "black", 0);
  double goal_dir[3];
  unit(in->goal_field, goal_dir);
  marker_projected(&a, goal_dir, 1.0, 7.0, COLOR_GOAL, 1);
  if (t->snap.kind != MSCR_SNAP_NONE) {
    double d[3];
    unit(t->snap.field_vector, d);
    marker_projected(&a, d, 1.0, 5.0, COLOR_SNAP, 0);
  }
  svg_text(&s, SPACE_FIG_MARGIN + PATH_PANEL / 2.0, 50.0 + PATH_PANEL + 22.0, 12.0, "middle",
           "field direction on the unit sphere");

  /* Right: the tip's track [mm], the unloaded rod along +x and the goal's tip. */
  const double rest = in->length * M_TO_MM;
  double u0 = 0.0, u1 = rest, v0 = 0.0, v1 = 0.0;
  for (size_t i = 0; i <= n; i++) {
    const double *q = i < n ? tips + 3 * i : in->goal_tip;
    const double m[3] = {q[0] * M_TO_MM, q[1] * M_TO_MM, q[2] * M_TO_MM};
    double pu, pv;
    project(m, &pu, &pv);
    u0 = fmin(u0, pu), u1 = fmax(u1, pu), v0 = fmin(v0, pv), v1 = fmax(v1, pv);
  }
  svg_axes b;
  const double right = SPACE_FIG_MARGIN + PATH_PANEL + 60.0;
  frame_equal(&b, &s, right, 50.0, PATH_PANEL, PATH_PANEL, u0, u1, v0, v1);
  const double unloaded[6] = {0.0, 0.0, 0.0, rest, 0.0, 0.0};
  if (polyline_projected(&b, unloaded, 2, 1.0, "#bbbbbb", 1.5, "4,3") != 0) goto oom;
  static const char *const names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; k++) {
    double e[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, pu, pv;
    e[3 + k] = 0.25 * rest;
    if (polyline_projected(&b, e, 2, 1.0, "black", 1.0, NULL) != 0) goto oom;
    project(e + 3, &pu, &pv);
    svg_text(&s, svg_px(&b, pu) + 4.0, svg_py(&b, pv) - 4.0, 12.0, "start", names[k]);
  }
  marker_projected(&b, unloaded, 1.0, 4.0, "#444444", 0);
  if (polyline_projected(&b, tips, n, M_TO_MM, color, 2.0, NULL) != 0) goto oom;
  if (n > 0) marker_projected(&b, tips, M_TO_MM, 4.0, "black", 0);
  marker_projected(&b, in->goal_tip, M_TO_MM, 7.0, COLOR_GOAL, 1);
  if (t->snap.kind != MSCR_SNAP_NONE) marker_projected(&b, t->snap.before.tip, M_TO_MM, 5.0, COLOR_SNAP, 0);
  svg_text(&s, right + PATH_PANEL / 2.0, 50.0 + PATH_PANEL + 22.0, 12.0, "middle",
           "tip track (oblique view: z at half length, 45 deg)");

  const svg_legend_entry legend[] = {
      {in->safe ? "followed: safe" : "followed: unsafe", color, NULL, 0},
      {"start", "black", NULL, 1},
      {"goal (ringed)", COLOR_GOAL, NULL, 1},
      {"snap (tip: the one before)", COLOR_SNAP, NULL, 1},
      {"unloaded rod", "#bbbbbb", "4,3", 0},
  };
  svg_legend_at(&s, right + PATH_PANEL + 16.0, 50.0, legend, sizeof legend / sizeof legend[0]);
  svg_end(&s);
  free(dirs);
  return 0;
oom:
  free(dirs);
  snprintf(why, why_size, "out of memory drawing the path");
  return -1;
}

int fig_space_path_write(const char *path, const fig_path_input *in, char *why, size_t why_size)
{
  return output_write(path, draw_path, in, why, why_size);
}
