/* Outline geometry on shapes with known areas and boundaries: a square whose edges lie halfway between nodes (exact
 * area less the four corner cuts of marching squares), a disc whose area converges as the raster refines, an annulus
 * with its hole, two separate squares and their joined boundary, a concave L, a set of values traced at a level, and
 * degenerate input. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "mscr/mscr_outline.h"
#include "mscr_test.h"

/* A raster of nx x ny nodes with node (0, 0) at (x0, y0) and spacing h. */
static mscr_outline_raster *raster(double x0, double y0, double h, size_t nx, size_t ny)
{
  mscr_outline_raster *r = mscr_outline_raster_alloc(nx, ny);
  if (!r) {
    fprintf(stderr, "raster: out of memory\n");
    exit(2);
  }
  r->x0 = x0;
  r->y0 = y0;
  r->h = h;
  return r;
}

static mscr_outline_vertex vertex(double x, double y, double value)
{
  const mscr_outline_vertex v = {.x = x, .y = y, .value = value};
  return v;
}

static void triangle(mscr_outline_raster *r, double ax, double ay, double bx, double by, double cx, double cy)
{
  const mscr_outline_vertex a = vertex(ax, ay, NAN), b = vertex(bx, by, NAN), c = vertex(cx, cy, NAN);
  mscr_outline_raster_triangle(r, &a, &b, &c);
}

/* The rectangle [x0, x1] x [y0, y1] as two triangles, with the value v(x) = x at its corners when valued. */
static void rectangle(mscr_outline_raster *r, double x0, double y0, double x1, double y1, int valued)
{
  const mscr_outline_vertex a = vertex(x0, y0, valued ? x0 : NAN), b = vertex(x1, y0, valued ? x1 : NAN),
                            c = vertex(x1, y1, valued ? x1 : NAN), d = vertex(x0, y1, valued ? x0 : NAN);
  mscr_outline_raster_triangle(r, &a, &b, &c);
  mscr_outline_raster_triangle(r, &a, &c, &d);
}

/* Shapes are drawn this fraction of the node spacing inside the lines halfway between nodes. */
static const double INSET = 0.1;
/* [1] The outline's accuracy in node spacings where a shape's vertices lie anywhere (mscr_outline.h). */
static const double SNAP = 0.5 + M_SQRT1_2;

static size_t trace(const mscr_outline_raster *r, int by_value, double level, double tol, mscr_polygon **p)
{
  size_t n = 0;
  CHECK_STATUS(mscr_outline_trace(r, by_value, level, tol, p, &n), MSCR_OK);
  return n;
}

static int closed(const mscr_polygon *p)
{
  return p->n_points >= 4 && p->xy[0] == p->xy[2 * p->n_points - 2] && p->xy[1] == p->xy[2 * p->n_points - 1];
}

static double total_area(const mscr_polygon *p, size_t n)
{
  double a = 0.0;
  for (size_t i = 0; i < n; i++)
    a += p[i].area;
  return a;
}

/* Largest distance of a vertex from the boundary of the axis-aligned rectangle [x0, x1] x [y0, y1]. */
static double rectangle_offset(const mscr_polygon *p, double x0, double y0, double x1, double y1)
{
  double worst = 0.0;
  for (size_t i = 0; i + 1 < p->n_points; i++) {
    const double x = p->xy[2 * i], y = p->xy[2 * i + 1];
    const double inside = fmin(fmin(x - x0, x1 - x), fmin(y - y0, y1 - y));
    const double dx = fmax(fmax(x0 - x, x - x1), 0.0), dy = fmax(fmax(y0 - y, y - y1), 0.0);
    worst = fmax(worst, inside >= 0.0 ? inside : hypot(dx, dy));
  }
  return worst;
}

/* A square whose edges lie just inside the lines halfway between nodes (so that the nodes nearest to its corners are
 * inside it too): the outline runs along those lines, its corners cut by right triangles of legs h / 2. */
static void test_square(void)
{
  const double h = 0.1, lo = 0.25, hi = 0.75;
  mscr_outline_raster *r = raster(0.0, 0.0, h, 11, 11);
  rectangle(r, lo + INSET * h, lo + INSET * h, hi - INSET * h, hi - INSET * h, 0);
  mscr_polygon *p = NULL;
  const size_t n = trace(r, 0, 0.0, 1e-9, &p);
  CHECK_MSG(n == 1, "%zu outlines", n);
  if (n == 1) {
    CHECK(closed(&p[0]));
    CHECK_NEAR(p[0].area, (hi - lo) * (hi - lo) - 0.5 * h * h, 1e-12);
    CHECK_NEAR(p[0].area, mscr_outline_area(p[0].xy, p[0].n_points), 0.0);
    /* The four sides and the four corner cuts, once simplified: 8 vertices, the first repeated. */
    CHECK_MSG(p[0].n_points == 9, "%zu points", p[0].n_points);
    CHECK(rectangle_offset(&p[0], lo, lo, hi, hi) <= 0.5 * h + 1e-12);
    CHECK(mscr_outline_contains(p, n, 0.5, 0.5) == 1);
    CHECK(mscr_outline_contains(p, n, 0.9, 0.5) == 0);
    CHECK(mscr_outline_contains(p, n, NAN, 0.5) == 0);
    CHECK_NEAR(mscr_outline_distance(p, n, 0.5, 0.5), 0.25, 1e-12);
    CHECK_NEAR(mscr_outline_distance(p, n, 1.0, 0.5), 0.25, 1e-12);
  }
  /* Joining one outline copies it. */
  mscr_polygon b;
  CHECK_STATUS(mscr_outline_join(p, n, 0.0, 0.0, &b), MSCR_OK);
  CHECK(n == 1 && b.n_points == p[0].n_points && b.area == p[0].area && b.xy != p[0].xy);
  free(b.xy);
  mscr_outline_polygons_free(p, n);
  mscr_outline_raster_free(r);
}

/* A disc as a fan of triangles: the outline's vertices lie within (1/2 + 1/sqrt 2) h of the circle (the node nearest
 * to a vertex on the rim may be outside it), and the area converges to the fan's as the raster refines, its error
 * bounded by the perimeter times that distance. */
static void test_disc(void)
{
  enum { FAN = 720 };
  const double c = 0.5, radius = 0.3;
  const double fan_area = 0.5 * FAN * radius * radius * sin(2.0 * M_PI / FAN);
  const double chord_gap = radius * (1.0 - cos(M_PI / FAN));
  double previous = INFINITY;
  for (size_t nodes = 21; nodes <= 1281; nodes = 4 * nodes - 3) {
    const double h = 1.0 / (double)(nodes - 1);
    mscr_outline_raster *r = raster(0.0, 0.0, h, nodes, nodes);
    for (int k = 0; k < FAN; k++) {
      const double a0 = 2.0 * M_PI * k / FAN, a1 = 2.0 * M_PI * (k + 1) / FAN;
      triangle(r, c, c, c + radius * cos(a0), c + radius * sin(a0), c + radius * cos(a1), c + radius * sin(a1));
    }
    mscr_polygon *p = NULL;
    const double tol = 0.25 * h;
    const size_t n = trace(r, 0, 0.0, tol, &p);
    CHECK_MSG(n == 1, "%zu outlines at h = %g", n, h);
    const double err = fabs(total_area(p, n) - fan_area);
    CHECK_MSG(err <= 2.0 * M_PI * radius * (SNAP * h + tol), "area %g against %g at h = %g", total_area(p, n), fan_area,
              h);
    CHECK_MSG(err < previous, "the area error %g does not shrink at h = %g (was %g)", err, h, previous);
    previous = err;
    double worst = 0.0;
    for (size_t i = 0; n == 1 && i + 1 < p[0].n_points; i++)
      worst = fmax(worst, fabs(hypot(p[0].xy[2 * i] - c, p[0].xy[2 * i + 1] - c) - radius));
    CHECK_MSG(worst <= SNAP * h + tol + chord_gap + 1e-12, "a vertex %g off the circle at h = %g", worst, h);
    CHECK(n == 1 && p[0].area > 0.0 && closed(&p[0]));
    mscr_outline_polygons_free(p, n);
    mscr_outline_raster_free(r);
  }
  CHECK_MSG(previous < 1e-3 * M_PI * radius * radius, "finest area error %g", previous);
}

/* An annulus: a counter-clockwise outer outline and a clockwise hole, whose signed areas add up to the ring's; the
 * centre is outside the set (even-odd rule) and as far from the outlines as the inner radius. */
static void test_annulus(void)
{
  enum { SECTORS = 360 };
  const double c = 0.5, r1 = 0.15, r2 = 0.35, h = 1.0 / 400.0;
  mscr_outline_raster *r = raster(0.0, 0.0, h, 401, 401);
  for (int k = 0; k < SECTORS; k++) {
    const double a0 = 2.0 * M_PI * k / SECTORS, a1 = 2.0 * M_PI * (k + 1) / SECTORS;
    const double ix0 = c + r1 * cos(a0), iy0 = c + r1 * sin(a0), ix1 = c + r1 * cos(a1), iy1 = c + r1 * sin(a1);
    const double ox0 = c + r2 * cos(a0), oy0 = c + r2 * sin(a0), ox1 = c + r2 * cos(a1), oy1 = c + r2 * sin(a1);
    triangle(r, ix0, iy0, ox0, oy0, ox1, oy1);
    triangle(r, ix0, iy0, ox1, oy1, ix1, iy1);
  }
  mscr_polygon *p = NULL;
  const double tol = 0.25 * h;
  const size_t n = trace(r, 0, 0.0, tol, &p);
  CHECK_MSG(n == 2, "%zu outlines", n);
  size_t outer = 0, holes = 0;
  for (size_t i = 0; i < n; i++) {
    if (p[i].area > 0.0)
      outer++;
    else
      holes++;
  }
  CHECK_MSG(outer == 1 && holes == 1, "%zu outer outlines, %zu holes", outer, holes);
  const double ring = 0.5 * SECTORS * (r2 * r2 - r1 * r1) * sin(2.0 * M_PI / SECTORS);
  CHECK_NEAR(total_area(p, n), ring, 2.0 * M_PI * (r1 + r2) * (SNAP * h + tol));
  CHECK(mscr_outline_contains(p, n, c, c) == 0);
  CHECK(mscr_outline_contains(p, n, c + 0.5 * (r1 + r2), c) == 1);
  CHECK(mscr_outline_contains(p, n, c + r2 + 0.05, c) == 0);
  CHECK_NEAR(mscr_outline_distance(p, n, c, c), r1, SNAP * h + tol);
  /* The joined boundary leaves the hole out: it is the outer outline alone. */
  mscr_polygon b;
  CHECK_STATUS(mscr_outline_join(p, n, c, c, &b), MSCR_OK);
  for (size_t i = 0; i < n; i++)
    if (p[i].area > 0.0) CHECK(b.n_points == p[i].n_points && b.area == p[i].area);
  free(b.xy);
  mscr_outline_polygons_free(p, n);
  mscr_outline_raster_free(r);
}

/* Two separate squares: two counter-clockwise outlines, and one boundary joining them through a point between them,
 * whose area is their sum and which starts and ends at that point. */
static void test_two_components(void)
{
  const double h = 0.05;
  mscr_outline_raster *r = raster(0.0, 0.0, h, 41, 21);
  const double e = INSET * h;
  rectangle(r, 0.125 + e, 0.125 + e, 0.725 - e, 0.875 - e, 0);
  rectangle(r, 1.225 + e, 0.325 + e, 1.825 - e, 0.675 - e, 0);
  mscr_polygon *p = NULL;
  const size_t n = trace(r, 0, 0.0, 1e-9, &p);
  CHECK_MSG(n == 2, "%zu outlines", n);
  CHECK_NEAR(total_area(p, n), 0.6 * 0.75 + 0.6 * 0.35 - 2.0 * 0.5 * h * h, 1e-12);
  for (size_t i = 0; i < n; i++)
    CHECK(p[i].area > 0.0 && closed(&p[i]));
  CHECK(mscr_outline_contains(p, n, 0.4, 0.5) == 1 && mscr_outline_contains(p, n, 1.5, 0.5) == 1);
  CHECK(mscr_outline_contains(p, n, 1.0, 0.5) == 0);
  CHECK_NEAR(mscr_outline_distance(p, n, 1.0, 0.5), 0.225, 1e-12);
  mscr_polygon b;
  CHECK_STATUS(mscr_outline_join(p, n, 1.0, 0.5, &b), MSCR_OK);
  CHECK(closed(&b) && b.xy[0] == 1.0 && b.xy[1] == 0.5);
  CHECK_MSG(b.n_points == 1 + (p[0].n_points + 1) + (p[1].n_points + 1), "joined boundary of %zu points", b.n_points);
  CHECK_NEAR(b.area, total_area(p, n), 1e-12);
  CHECK_NEAR(b.area, mscr_outline_area(b.xy, b.n_points), 0.0);
  free(b.xy);
  mscr_outline_polygons_free(p, n);
  mscr_outline_raster_free(r);
}

/* A concave L: its notch is outside, and its area is exact less h^2 / 2 (marching squares cuts h^2 / 8 at each of
 * the five convex corners and adds as much at the concave one). */
static void test_concave(void)
{
  const double h = 0.05;
  mscr_outline_raster *r = raster(0.0, 0.0, h, 21, 21);
  const double e = INSET * h;
  rectangle(r, 0.125 + e, 0.125 + e, 0.875 - e, 0.375 - e, 0);
  rectangle(r, 0.125 + e, 0.375 - e, 0.375 - e, 0.875 - e, 0);
  mscr_polygon *p = NULL;
  const size_t n = trace(r, 0, 0.0, 1e-9, &p);
  CHECK_MSG(n == 1, "%zu outlines", n);
  CHECK_NEAR(total_area(p, n), 0.75 * 0.25 + 0.25 * 0.5 - 0.5 * h * h, 1e-12);
  CHECK(mscr_outline_contains(p, n, 0.7, 0.7) == 0);
  CHECK(mscr_outline_contains(p, n, 0.2, 0.7) == 1 && mscr_outline_contains(p, n, 0.7, 0.2) == 1);
  /* Six sides and six corner cuts. */
  CHECK_MSG(n == 1 && p[0].n_points == 13, "%zu points", n ? p[0].n_points : 0);
  mscr_outline_polygons_free(p, n);
  mscr_outline_raster_free(r);
}

/* The part of a square where a linear value v = x reaches a level: the crossing on each grid edge is interpolated,
 * so the cut side lies on x = level exactly. */
static void test_level(void)
{
  const double h = 0.05, level = 0.5;
  mscr_outline_raster *r = raster(0.0, 0.0, h, 21, 21);
  rectangle(r, 0.125 + INSET * h, 0.125 + INSET * h, 0.875 - INSET * h, 0.875 - INSET * h, 1);
  mscr_polygon *p = NULL;
  size_t n = trace(r, 1, level, 1e-9, &p);
  CHECK_MSG(n == 1, "%zu outlines", n);
  double min_x = INFINITY;
  for (size_t i = 0; n == 1 && i + 1 < p[0].n_points; i++)
    min_x = fmin(min_x, p[0].xy[2 * i]);
  CHECK_NEAR(min_x, level, 1e-12);
  CHECK_NEAR(total_area(p, n), (0.875 - level) * 0.75, 0.75 * 2.0 * 0.5 * h);
  CHECK(mscr_outline_contains(p, n, 0.7, 0.5) == 1 && mscr_outline_contains(p, n, 0.3, 0.5) == 0);
  mscr_outline_polygons_free(p, n);
  /* A level above every value leaves nothing. */
  n = trace(r, 1, 2.0, 0.0, &p);
  CHECK(n == 0 && p == NULL);
  mscr_outline_raster_free(r);
}

static size_t marked(const mscr_outline_raster *r)
{
  size_t n = 0;
  for (size_t i = 0; i < r->nx * r->ny; i++)
    n += r->in[i];
  return n;
}

static void test_degenerate(void)
{
  CHECK(mscr_outline_raster_alloc(1, 10) == NULL);
  CHECK(mscr_outline_raster_alloc(10, 0) == NULL);
  CHECK(mscr_outline_raster_alloc((size_t)-1, (size_t)-1) == NULL);
  mscr_outline_raster_free(NULL);
  mscr_outline_polygons_free(NULL, 3);

  const double h = 0.1;
  mscr_outline_raster *r = raster(0.0, 0.0, h, 11, 11);
  mscr_polygon *p = (mscr_polygon *)1;
  size_t n = 7;
  /* Nothing rasterised: no outline. */
  CHECK_STATUS(mscr_outline_trace(r, 0, 0.0, 0.0, &p, &n), MSCR_OK);
  CHECK(p == NULL && n == 0);
  CHECK(mscr_outline_contains(p, n, 0.5, 0.5) == 0);
  CHECK(mscr_outline_distance(p, n, 0.5, 0.5) == INFINITY);
  mscr_polygon b;
  CHECK_STATUS(mscr_outline_join(p, n, 0.0, 0.0, &b), MSCR_OK);
  CHECK(b.n_points == 0 && b.xy == NULL && b.area == 0.0);
  /* Refusals. */
  CHECK_STATUS(mscr_outline_trace(NULL, 0, 0.0, 0.0, &p, &n), MSCR_EINVAL);
  CHECK_STATUS(mscr_outline_trace(r, 0, 0.0, -1.0, &p, &n), MSCR_EINVAL);
  CHECK_STATUS(mscr_outline_trace(r, 0, 0.0, NAN, &p, &n), MSCR_EINVAL);
  CHECK_STATUS(mscr_outline_trace(r, 1, NAN, 0.0, &p, &n), MSCR_EINVAL);
  CHECK_STATUS(mscr_outline_trace(r, 0, 0.0, 0.0, NULL, &n), MSCR_EINVAL);
  CHECK_STATUS(mscr_outline_join(NULL, 2, 0.0, 0.0, &b), MSCR_EINVAL);
  CHECK_STATUS(mscr_outline_join(NULL, 0, 0.0, 0.0, NULL), MSCR_EINVAL);

  /* Triangles wholly off the raster or not finite mark nothing; one with a NaN vertex marks only the nodes nearest
   * to its finite vertices. */
  triangle(r, NAN, NAN, INFINITY, 0.5, 0.6, -INFINITY);
  triangle(r, 5.0, 5.0, 6.0, 5.0, 6.0, 6.0);
  triangle(r, -6.0, -5.0, -5.0, -5.0, -5.0, -6.0);
  CHECK_MSG(marked(r) == 0, "%zu nodes marked", marked(r));
  triangle(r, NAN, 0.5, 0.6, 0.5, 0.6, 0.6);
  CHECK_MSG(marked(r) == 2 && r->in[5 * 11 + 6] && r->in[6 * 11 + 6], "%zu nodes marked", marked(r));
  mscr_outline_raster_free(r);

  /* A zero-area triangle marks only the nodes nearest to its vertices: each alone is a diamond through the midpoints
   * of its four edges (area h^2 / 2). */
  r = raster(0.0, 0.0, h, 11, 11);
  triangle(r, 0.2, 0.2, 0.5, 0.2, 0.8, 0.2);
  CHECK_MSG(marked(r) == 3, "%zu nodes marked by a segment", marked(r));
  n = trace(r, 0, 0.0, 0.0, &p);
  CHECK_MSG(n == 3, "%zu outlines", n);
  for (size_t i = 0; i < n; i++)
    CHECK_NEAR(p[i].area, 0.5 * h * h, 1e-15);
  mscr_outline_polygons_free(p, n);
  mscr_outline_raster_free(r);

  /* A triangle that sticks out of the raster is clipped to it: the outline stays on the raster (every node of its
   * border rows is inside, so the outline runs along them). */
  r = raster(0.0, 0.0, h, 11, 11);
  rectangle(r, -1.0, -1.0, 2.0, 2.0, 0);
  n = trace(r, 0, 0.0, 1e-9, &p);
  CHECK_MSG(n == 0, "a raster with every node inside has no boundary inside it (%zu outlines)", n);
  mscr_outline_polygons_free(p, n);
  mscr_outline_raster_free(r);
}

int main(void)
{
  test_square();
  test_disc();
  test_annulus();
  test_two_components();
  test_concave();
  test_level();
  test_degenerate();
  return mscr_test_report("test_outline");
}
