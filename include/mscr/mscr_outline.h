/* Outline geometry: a set of the plane given as triangles becomes closed polygons, and the polygons answer area,
 * containment and distance queries.
 *
 * The triangles are rasterised onto a square grid of nodes (a node is in the set when it lies in a triangle, or is
 * the node nearest to a triangle's vertex, so that triangles thinner than the node spacing are not lost). Each node
 * may also carry a value (the largest value interpolated onto it by the triangles that cover it). Marching squares
 * traces the boundary between inside and outside nodes, either of the whole set or of its part where the value is
 * at least a level, with the inside to the left of every edge: outlines come out counter-clockwise, holes
 * clockwise. A vertex of an outline lies on a grid edge, at its midpoint against an outside node and where the
 * interpolated value crosses the level between two inside nodes, so within h / 2 of the crossing between the marked
 * nodes for node spacing h. As the node nearest to a triangle's vertex may lie up to h / sqrt 2 outside it, a vertex
 * of the outline lies within (1/2 + 1/sqrt 2) h of the true boundary of the triangles' union. Douglas-Peucker
 * simplification then moves the outline by at most a given tolerance. Boundaries are only traced between nodes of the
 * raster: leave its border nodes outside (pad the raster) so that every outline closes.
 *
 * No function keeps state between calls: the raster and the polygons belong to the caller. */
#ifndef MSCR_OUTLINE_H
#define MSCR_OUTLINE_H

#include <stddef.h>

#include "mscr/mscr_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A closed polygon. */
typedef struct {
  size_t n_points; /* vertices, the first repeated as the last */
  double *xy;      /* [m] x then y of each vertex */
  double area;     /* [m^2] signed: positive for a counter-clockwise outline, negative for a clockwise hole */
} mscr_polygon;

/* The occupancy grid: node (i, j) is at (x0 + i h, y0 + j h), 0 <= i < nx, 0 <= j < ny. */
typedef struct {
  size_t nx, ny;     /* nodes along x and y */
  double x0, y0;     /* [m] position of node (0, 0) */
  double h;          /* [m] node spacing */
  unsigned char *in; /* nx ny flags, row by row (index j nx + i): 1 when the node is in the set */
  double *value;     /* nx ny values: the largest value interpolated onto the node, -INFINITY where no triangle
                        with known values covers it */
} mscr_outline_raster;

/* A vertex of a triangle to rasterise, with the value carried there (NAN when unknown: the triangle then marks its
 * nodes without giving them a value). */
typedef struct {
  double x, y;  /* [m] */
  double value; /* any unit */
} mscr_outline_vertex;

/* A raster of nx by ny nodes, every node outside and without a value; x0, y0 and h are 0 until the caller sets them.
 * NULL when out of memory or a size is below 2. */
mscr_outline_raster *mscr_outline_raster_alloc(size_t nx, size_t ny);

/* Free a raster; NULL is a no-op. */
void mscr_outline_raster_free(mscr_outline_raster *r);

/* Mark the node nearest to v (when it is on the raster) and give it v's value if that is larger. */
void mscr_outline_raster_vertex(mscr_outline_raster *r, const mscr_outline_vertex *v);

/* Mark the nodes of the triangle (a, b, c), its edges included, and the nodes nearest to its vertices; with all
 * three values known, give each node the linear interpolation of them where it is larger than the node's. A
 * degenerate triangle (zero area, or not finite) marks its vertices' nodes only. */
void mscr_outline_raster_triangle(mscr_outline_raster *r, const mscr_outline_vertex *a, const mscr_outline_vertex *b,
                                  const mscr_outline_vertex *c);

/* Trace the boundaries of the set: every node in it (by_value = 0), or every node in it whose value is at least
 * level (by_value = 1). Each closed loop is simplified to within tol [m] (0: only collinear vertices go) and loops
 * of fewer than three distinct vertices are dropped. On MSCR_OK *polygons is a new array of *n_polygons polygons
 * (NULL when there are none; free it with mscr_outline_polygons_free). MSCR_EINVAL for a NULL argument or a
 * negative tol, MSCR_ENOMEM when memory runs out (*polygons is then NULL). */
mscr_status mscr_outline_trace(const mscr_outline_raster *r, int by_value, double level, double tol,
                               mscr_polygon **polygons, size_t *n_polygons);

/* Free n polygons and their array; NULL is a no-op. */
void mscr_outline_polygons_free(mscr_polygon *polygons, size_t n);

/* [m^2] signed area of the closed polygon of n vertices xy (the first repeated as the last): positive when it runs
 * counter-clockwise. */
double mscr_outline_area(const double *xy, size_t n);

/* 1 when (x, y) lies inside an odd number of the n polygons (so holes are outside), 0 otherwise. */
int mscr_outline_contains(const mscr_polygon *polygons, size_t n, double x, double y);

/* [m] distance from (x, y) to the nearest edge of the n polygons; INFINITY when there is none. */
double mscr_outline_distance(const mscr_polygon *polygons, size_t n, double x, double y);

/* [m] distance from (px, py) to the segment from (ax, ay) to (bx, by). */
double mscr_outline_segment_distance(double px, double py, double ax, double ay, double bx, double by);

/* The outer boundary of the n polygons as one closed polygon: a copy of the one counter-clockwise outline when
 * there is one; otherwise the counter-clockwise outlines (holes left out) joined by zero-width cuts through the
 * point (x, y), each entered at its vertex nearest to that point, in the order of the direction of that vertex seen
 * from the point. Its area is the sum of the outlines'. With no counter-clockwise outline, *out has no points.
 * MSCR_ENOMEM when memory runs out, MSCR_EINVAL for a NULL out. */
mscr_status mscr_outline_join(const mscr_polygon *polygons, size_t n, double x, double y, mscr_polygon *out);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_OUTLINE_H */
