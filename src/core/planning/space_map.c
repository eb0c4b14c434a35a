/* Maps in space: the sections of the reachable and force-capable solids over a range of advances, from workspace
 * maps at spread advances joined by faces in (B1, psi), (B1, s) and (psi, s); volumes by Pappus. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "mscr/mscr_space.h"
#include "why.h"
#include "workspace_map_kit.h"

/* Most advances one map in space computes. */
enum { ADVANCES_MAX = 64, RASTER_PAD = 3 };

void mscr_space_map_spec_default(mscr_space_map_spec *s, const mscr_material *m)
{
  mscr_workspace_map_spec_default(&s->map);
  s->advance_min = 0.0;
  s->advance_max = 0.0;
  s->n_advances = 11;
  mscr_shaft_default(&s->shaft, m);
}

mscr_status mscr_space_map_spec_check(const mscr_space_map_spec *s, const mscr_params *p, char *why, size_t why_size)
{
  mscr_status st;
  if (!s || !p) return mscr_why(MSCR_EINVAL, why, why_size, "no spec or no parameters given");
  if (!isfinite(s->advance_min) || !isfinite(s->advance_max) || s->advance_min < 0.0 || s->advance_max < s->advance_min)
    return mscr_why(MSCR_EINVAL, why, why_size, "the advance range must satisfy 0 <= min <= max (got %g, %g m)",
                    s->advance_min, s->advance_max);
  if (s->advance_max != s->advance_min && (s->n_advances < 2 || s->n_advances > ADVANCES_MAX))
    return mscr_why(MSCR_EINVAL, why, why_size, "n_advances must be in [2, %d] (got %u)", ADVANCES_MAX, s->n_advances);
  if ((st = mscr_shaft_check(&s->shaft, why, why_size)) != MSCR_OK) return st;
  /* A navigation system's limit depends on the bending plane's azimuth: the section of a solid of revolution does
   * not hold it. */
  if (s->map.field_limit)
    return mscr_why(MSCR_EINVAL, why, why_size,
                    "a map in space takes no field limit (the limit of a navigation system is not symmetric about the "
                    "clamp's axis)");
  return mscr_workspace_map_spec_check(&s->map, p, why, why_size);
}

double mscr_space_revolution_volume(const mscr_polygon *polygons, size_t n)
{
  /* integral y dA over a polygon = (1/6) sum (x_i y_{i+1} - x_{i+1} y_i) (y_i + y_{i+1}), signed like its area. */
  double moment = 0.0;
  for (size_t k = 0; k < n; k++) {
    const double *xy = polygons[k].xy;
    for (size_t i = 0; i + 1 < polygons[k].n_points; i++) {
      const double x0 = xy[2 * i], y0 = xy[2 * i + 1], x1 = xy[2 * i + 2], y1 = xy[2 * i + 3];
      moment += (x0 * y1 - x1 * y0) * (y0 + y1);
    }
  }
  return 2.0 * M_PI * moment / 6.0;
}

/* src clipped to the half-plane y >= 0 into dst (Sutherland-Hodgman: exact for any polygon against a half-plane; a
 * polygon cut in two keeps a zero-width bridge along y = 0, which adds no area and no moment). dst->xy is newly
 * allocated (src and dst may be the same polygon: its old points are freed). Returns 0 when out of memory. */
static int clip_upper(const mscr_polygon *src, mscr_polygon *dst)
{
  const size_t n = src->n_points > 0 ? src->n_points - 1 : 0; /* distinct vertices */
  double *out = malloc((2 * n + 2) * 2 * sizeof *out);
  if (!out) return 0;
  size_t m = 0;
  for (size_t i = 0; i < n; i++) {
    const double *a = src->xy + 2 * i, *b = src->xy + 2 * ((i + 1) % n);
    const int ina = a[1] >= 0.0, inb = b[1] >= 0.0;
    if (ina) {
      out[2 * m] = a[0];
      out[2 * m + 1] = a[1];
      m++;
    }
    if (ina != inb) {
      const double u = a[1] / (a[1] - b[1]);
      out[2 * m] = a[0] + u * (b[0] - a[0]);
      out[2 * m + 1] = 0.0;
      m++;
    }
  }
  if (m > 0) {
    out[2 * m] = out[0];
    out[2 * m + 1] = out[1];
    m++;
  }
  if (src == dst) free(dst->xy);
  dst->xy = out;
  dst->n_points = m;
  dst->area = m >= 4 ? mscr_outline_area(out, m) : 0.0;
  return 1;
}

double mscr_space_upper_volume(const mscr_polygon *polygons, size_t n)
{
  double volume = 0.0;
  for (size_t k = 0; k < n; k++) {
    mscr_polygon half;
    if (!clip_upper(&polygons[k], &half)) return NAN;
    volume += mscr_space_revolution_volume(&half, 1);
    free(half.xy);
  }
  return volume;
}

/* A sample's tip as a raster vertex with its force as value; 0 when the sample is not part of the map. */
static int vertex_of(const mscr_workspace_map_sample *s, mscr_outline_vertex *v)
{
  if (s->status != MSCR_OK || !isfinite(s->tip_x)) return 0;
  v->x = s->tip_x;
  v->y = s->tip_y;
  v->value = s->force;
  return 1;
}

/* Barycentric slack of a node on a face's edge, as mscr_outline_raster_triangle's. */
static const double FACE_SLACK = 1e-12;

/* mscr_outline_raster_triangle for the faces between advances, which are large: each row is filled over the interval
 * where the three barycentric coordinates, linear in x along the row, are at least -FACE_SLACK, and the value is
 * interpolated linearly along it, instead of testing every node of the bounding box. The same nodes up to the
 * rounding of the coordinates at the edges (nodes within about 1e-12 of the triangle's size from an edge). */
static void raster_face(mscr_outline_raster *g, const mscr_outline_vertex *a, const mscr_outline_vertex *b,
                        const mscr_outline_vertex *c)
{
  const mscr_outline_vertex *v[3] = {a, b, c};
  double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
  for (int k = 0; k < 3; k++) {
    mscr_outline_raster_vertex(g, v[k]);
    lo_x = fmin(lo_x, v[k]->x);
    hi_x = fmax(hi_x, v[k]->x);
    lo_y = fmin(lo_y, v[k]->y);
    hi_y = fmax(hi_y, v[k]->y);
  }
  /* l1 = p1 + q1 x and l2 = p2 + q2 x along the row y, l0 = 1 - l1 - l2, with the determinant's sign. */
  const double ab_x = b->x - a->x, ab_y = b->y - a->y, ac_x = c->x - a->x, ac_y = c->y - a->y;
  const double area2 = ab_x * ac_y - ac_x * ab_y;
  if (!(fabs(area2) > 0.0) || !isfinite(area2)) return;
  const double q1 = ac_y / area2, q2 = -ab_y / area2, q[3] = {-(q1 + q2), q1, q2};
  const int with_value = isfinite(a->value) && isfinite(b->value) && isfinite(c->value);
  const double row_lo = ceil((lo_y - g->y0) / g->h), row_hi = floor((hi_y - g->y0) / g->h);
  const double col_lo = fmax(ceil((lo_x - g->x0) / g->h), 0.0);
  const double col_hi = fmin(floor((hi_x - g->x0) / g->h), (double)g->nx - 1.0);
  for (double row = fmax(row_lo, 0.0); row <= row_hi && row < (double)g->ny; row += 1.0) {
    const double y = g->y0 + row * g->h;
    const double p1 = -a->x * q1 - ac_x * (y - a->y) / area2, p2 = -a->x * q2 + ab_x * (y - a->y) / area2;
    const double p[3] = {1.0 - p1 - p2, p1, p2};
    double from = lo_x, to = hi_x;
    int empty = 0;
    for (int k = 0; k < 3; k++) {
      if (q[k] == 0.0) {
        empty = empty || p[k] < -FACE_SLACK;
      } else if (q[k] > 0.0) {
        from = fmax(from, (-FACE_SLACK - p[k]) / q[k]);
      } else {
        to = fmin(to, (-FACE_SLACK - p[k]) / q[k]);
      }
    }
    if (empty || !(to >= from)) continue;
    const double first = fmax(ceil((from - g->x0) / g->h), col_lo), last = fmin(floor((to - g->x0) / g->h), col_hi);
    const double v0 = p[0] * a->value + p[1] * b->value + p[2] * c->value,
                 v1 = q[0] * a->value + q[1] * b->value + q[2] * c->value;
    for (double col = first; col <= last; col += 1.0) {
      const size_t n = (size_t)row * g->nx + (size_t)col;
      const double value = v0 + v1 * (g->x0 + col * g->h);
      g->in[n] = 1;
      if (with_value && value > g->value[n]) g->value[n] = value;
    }
  }
}

/* Rasterise the quadrilateral a, b, c, d of samples when its four edges join states of one branch. */
static void raster_quad(mscr_outline_raster *r, const mscr_workspace_map_sample *q[4], const int edge_ok[4],
                        double continuity)
{
  mscr_outline_vertex v[4];
  for (int i = 0; i < 4; i++)
    if (!vertex_of(q[i], &v[i])) return;
  for (int i = 0; i < 4; i++)
    if (!edge_ok[i] || fabs(q[i]->tip_angle - q[(i + 1) % 4]->tip_angle) > continuity) return;
  raster_face(r, &v[0], &v[1], &v[2]);
  raster_face(r, &v[0], &v[2], &v[3]);
}

/* Mark the nodes inside the polygons (even-odd, so holes stay out) and give them value when it is larger: a scanline
 * fill, each row crossing the polygons' edges. Returns 0 when out of memory. */
static int raster_polygons(mscr_outline_raster *r, const mscr_polygon *polys, size_t n, double value)
{
  size_t edges = 0;
  for (size_t k = 0; k < n; k++)
    edges += polys[k].n_points;
  double *cross = malloc((edges + 1) * sizeof *cross);
  if (!cross) return 0;
  for (size_t j = 0; j < r->ny; j++) {
    const double y = r->y0 + r->h * (double)j;
    size_t m = 0;
    for (size_t k = 0; k < n; k++)
      for (size_t i = 0; i + 1 < polys[k].n_points; i++) {
        const double *a = polys[k].xy + 2 * i, *b = a + 2;
        if ((a[1] <= y) != (b[1] <= y)) cross[m++] = a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
      }
    /* Insertion sort: a row crosses few edges. */
    for (size_t i = 1; i < m; i++)
      for (size_t q = i; q > 0 && cross[q - 1] > cross[q]; q--) {
        const double t = cross[q];
        cross[q] = cross[q - 1];
        cross[q - 1] = t;
      }
    for (size_t i = 0; i + 1 < m; i += 2) {
      const double lo = ceil((cross[i] - r->x0) / r->h), hi = floor((cross[i + 1] - r->x0) / r->h);
      for (double x = fmax(lo, 0.0); x <= hi && x < (double)r->nx; x += 1.0) {
        const size_t at = j * r->nx + (size_t)x;
        r->in[at] = 1;
        if (value > r->value[at]) r->value[at] = value;
      }
    }
  }
  free(cross);
  return 1;
}

/* Copies of the polygons, clipped to y >= 0, into *out; 0 when out of memory. */
static int clipped_copy(const mscr_polygon *polys, size_t n, mscr_polygon **out, size_t *n_out)
{
  *out = NULL;
  *n_out = 0;
  if (n == 0) return 1;
  mscr_polygon *c = calloc(n, sizeof *c);
  if (!c) return 0;
  for (size_t k = 0; k < n; k++)
    if (!clip_upper(&polys[k], &c[k])) {
      mscr_outline_polygons_free(c, n);
      return 0;
    }
  *out = c;
  *n_out = n;
  return 1;
}

/* The planar map's outlines cut at the axis into m, with its raster's accuracy; 0 when out of memory. */
static int section_of_planar(const mscr_workspace_map *planar, mscr_space_map *m)
{
  m->cell = planar->cell;
  return clipped_copy(planar->reachable, planar->n_reachable, &m->reachable, &m->n_reachable) &&
         clipped_copy(planar->force_capable, planar->n_force_capable, &m->force_capable, &m->n_force_capable);
}

/* The areas and the volumes of m's outlines. */
static void measure_section(mscr_space_map *m)
{
  for (size_t k = 0; k < m->n_reachable; k++)
    m->reachable_area += m->reachable[k].area;
  for (size_t k = 0; k < m->n_force_capable; k++)
    m->force_capable_area += m->force_capable[k].area;
  m->reachable_volume = mscr_space_revolution_volume(m->reachable, m->n_reachable);
  m->force_capable_volume = mscr_space_revolution_volume(m->force_capable, m->n_force_capable);
}

mscr_status mscr_space_map_of_planar(const mscr_workspace_map *planar, mscr_space_map **out, char *why, size_t why_size)
{
  if (!planar || !out) return mscr_why(MSCR_EINVAL, why, why_size, "a NULL argument");
  *out = NULL;
  mscr_space_map *m = calloc(1, sizeof *m);
  if (!m || !section_of_planar(planar, m)) {
    mscr_space_map_free(m);
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory for the outlines");
  }
  m->n_advances = 1;
  m->step1_failures = planar->step1_failures;
  measure_section(m);
  *out = m;
  return MSCR_OK;
}

void mscr_space_map_free(mscr_space_map *m)
{
  if (!m) return;
  mscr_outline_polygons_free(m->reachable, m->n_reachable);
  mscr_outline_polygons_free(m->force_capable, m->n_force_capable);
  free(m);
}

/* [m] advance j of n >= 2 over the spec's range (increasing in j). */
static double advance_at(const mscr_space_map_spec *s, size_t j, size_t n)
{
  return s->advance_min + (s->advance_max - s->advance_min) * (double)j / (double)(n - 1);
}

/* The threads of s: spec.threads, or the OpenMP default, and at most n; 1 without OpenMP. */
static int threads_of(const mscr_space_map_spec *s, size_t n)
{
  int t = 1;
#ifdef _OPENMP
  t = s->map.threads > 0 ? (int)s->map.threads : omp_get_max_threads();
#endif
  (void)s;
  return (size_t)t > n ? (int)n : t;
}

/* The maps of the n >= 2 advances into maps[]. Each map is computed by one thread alone on its own map worker (a
 * catheter kit moved from advance to advance) and the threads take the advances one at a time from the longest rod
 * down, the most costly first: that balances the threads better than sharing the columns of each map in turn, whose
 * last columns and outlines leave a thread idle eleven times over. A map does not depend on the thread that computes
 * it, so the section does not depend on the number of threads. */
static mscr_status compute_maps(const mscr_rod *rod, const mscr_space_map_spec *s, const mscr_params *p, size_t n,
                                mscr_workspace_map **maps, char *why, size_t why_size)
{
  const int n_threads = threads_of(s, n);
  mscr_status st[ADVANCES_MAX];
  char whys[ADVANCES_MAX][256];
  for (size_t j = 0; j < n; j++) {
    st[j] = MSCR_OK;
    whys[j][0] = '\0';
  }
#ifdef _OPENMP
#pragma omp parallel num_threads(n_threads) if (n_threads > 1)
#endif
  {
    mscr_map_kit *k = mscr_map_kit_alloc(rod, &s->shaft, s->advance_max, &s->map);
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
    for (size_t i = 0; i < n; i++) {
      const size_t j = n - 1 - i;
      if (!k)
        st[j] = mscr_why(MSCR_ENOMEM, whys[j], sizeof whys[j], "out of memory for a map's solvers");
      else if (!(s->map.cancel && *s->map.cancel))
        st[j] = mscr_map_kit_compute(k, advance_at(s, j, n), &s->map, p, &maps[j], whys[j], sizeof whys[j]);
      else
        st[j] = mscr_why(MSCR_ECANCELED, whys[j], sizeof whys[j], "the map was cancelled before it was finished");
    }
    mscr_map_kit_free(k);
  }
  for (size_t j = 0; j < n; j++)
    if (st[j] != MSCR_OK) return mscr_why(st[j], why, why_size, "%s", whys[j]);
  return MSCR_OK;
}

/* Advance j's set and the faces between it and advance j + 1 into r. 0 when out of memory. */
static int raster_advance(mscr_outline_raster *r, mscr_workspace_map *const *maps, size_t j, size_t n,
                          const mscr_space_map_spec *s)
{
  /* Each advance's own set, from its map's refined outlines; the force-capable part carries the force level. */
  const mscr_workspace_map *mj = maps[j], *mk = j + 1 < n ? maps[j + 1] : NULL;
  if (!raster_polygons(r, mj->reachable, mj->n_reachable, -INFINITY) ||
      !raster_polygons(r, mj->force_capable, mj->n_force_capable, s->map.force_min))
    return 0;
  if (!mk) return 1;
  /* Between this advance and the next: the faces in (B1, s) and (psi, s). */
  const double cont = s->map.continuity_angle;
  const size_t na = mj->n_angles, nf = mj->n_fields;
  for (size_t a = 0; a < na; a++)
    for (size_t f = 0; f < nf; f++) {
      const mscr_workspace_map_sample *q0 = &mj->samples[a * nf + f];
      if (f + 1 < nf) {
        const mscr_workspace_map_sample *q[4] = {q0, &mj->samples[a * nf + f + 1], &mk->samples[a * nf + f + 1],
                                                 &mk->samples[a * nf + f]};
        const int ok[4] = {!q[1]->snapped, 1, !q[2]->snapped, 1};
        raster_quad(r, q, ok, cont);
      }
      if (a + 1 < na) {
        const mscr_workspace_map_sample *q[4] = {q0, &mj->samples[(a + 1) * nf + f], &mk->samples[(a + 1) * nf + f],
                                                 &mk->samples[a * nf + f]};
        const int ok[4] = {1, 1, 1, 1};
        raster_quad(r, q, ok, cont);
      }
    }
  return 1;
}

/* Fill r with every advance's set and faces. The advances are shared among the threads, each filling a raster of its
 * own, merged at the end: a node is in when it is in any of them, with the largest value. Every fill marks nodes and
 * raises values, in any order, so the raster is the one a single thread fills. 0 when out of memory. */
static int raster_advances(mscr_outline_raster *r, mscr_workspace_map *const *maps, size_t n,
                           const mscr_space_map_spec *s)
{
  const int n_threads = threads_of(s, n);
  int ok = 1;
#ifdef _OPENMP
#pragma omp parallel num_threads(n_threads) if (n_threads > 1) reduction(&& : ok)
#endif
  {
    int t = 0;
#ifdef _OPENMP
    t = omp_get_thread_num();
#endif
    mscr_outline_raster *own = t == 0 ? r : mscr_outline_raster_alloc(r->nx, r->ny);
    if (own) {
      own->x0 = r->x0;
      own->y0 = r->y0;
      own->h = r->h;
    }
    ok = own != NULL;
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
    for (size_t j = 0; j < n; j++)
      if (own && !raster_advance(own, maps, j, n, s)) ok = 0;
    if (own && own != r) {
#ifdef _OPENMP
#pragma omp critical(mscr_space_raster_merge)
#endif
      for (size_t i = 0; i < r->nx * r->ny; i++) {
        r->in[i] |= own->in[i];
        if (own->value[i] > r->value[i]) r->value[i] = own->value[i];
      }
      mscr_outline_raster_free(own);
    }
  }
  return ok;
}

/* The advances of s: one for a point, else n_advances. */
static size_t advances_of(const mscr_space_map_spec *s)
{
  return s->advance_max == s->advance_min ? 1 : s->n_advances;
}

double mscr_space_map_work(const mscr_space_map_spec *s, const mscr_rod *plain)
{
  const size_t n = advances_of(s);
  double work = 0.0;
  for (size_t j = 0; j < n; j++) {
    const size_t k = mscr_rod_elements_at(plain, &s->shaft, n == 1 ? s->advance_min : advance_at(s, j, n));
    if (k == SIZE_MAX) return INFINITY;
    work += mscr_workspace_map_work(&s->map, k);
  }
  return work;
}

mscr_status mscr_space_map_work_check(const mscr_space_map_spec *s, const mscr_rod *plain, char *why,
                                      size_t why_size)
{
  /* The longest rod's map is the largest: its own bound first. */
  const size_t longest = mscr_rod_elements_at(plain, &s->shaft, s->advance_max);
  const double work = longest == SIZE_MAX ? INFINITY : mscr_workspace_map_work(&s->map, longest);
  if (work > MSCR_WORKSPACE_MAP_WORK_MAX)
    return mscr_why(MSCR_EINVAL, why, why_size,
                    "the map at the advance of %g m (%zu elements) is %.3g element-samples of work, above the bound of "
                    "%.3g (MSCR_WORKSPACE_MAP_WORK_MAX)",
                    s->advance_max, longest, work, MSCR_WORKSPACE_MAP_WORK_MAX);
  const double total = mscr_space_map_work(s, plain);
  if (total > MSCR_SPACE_MAP_WORK_MAX)
    return mscr_why(MSCR_EINVAL, why, why_size,
                    "the maps of the %zu advances over [%g, %g] m are %.3g element-samples of work together, above the "
                    "bound of %.3g (MSCR_SPACE_MAP_WORK_MAX)",
                    advances_of(s), s->advance_min, s->advance_max, total, MSCR_SPACE_MAP_WORK_MAX);
  return MSCR_OK;
}

mscr_status mscr_space_map_compute(const mscr_rod *rod, const mscr_space_map_spec *s, const mscr_params *p,
                                   mscr_space_map **out, char *why, size_t why_size)
{
  mscr_status st;
  if (!rod || !s || !p || !out) return mscr_why(MSCR_EINVAL, why, why_size, "a NULL argument");
  *out = NULL;
  if ((st = mscr_space_map_spec_check(s, p, why, why_size)) != MSCR_OK) return st;
  if ((st = mscr_space_map_work_check(s, rod, why, why_size)) != MSCR_OK) return st;
  const int point = s->advance_max == s->advance_min;
  const size_t n = point ? 1 : s->n_advances;
  mscr_workspace_map *maps[ADVANCES_MAX] = {NULL};
  mscr_space_map *m = calloc(1, sizeof *m);
  mscr_outline_raster *r = NULL;
  if (!m) return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
  m->n_advances = n;
  if (point) {
    mscr_rod *adv = NULL;
    if ((st = mscr_rod_advance(rod, &s->shaft, s->advance_min, &adv, why, why_size)) != MSCR_OK) goto fail;
    st = mscr_workspace_map_compute(adv, &s->map, p, &maps[0], why, why_size);
    mscr_rod_free(adv);
  } else {
    st = compute_maps(rod, s, p, n, maps, why, why_size);
  }
  if (st != MSCR_OK) goto fail;
  for (size_t j = 0; j < n; j++)
    m->step1_failures += maps[j]->step1_failures;
  if (point) {
    /* One advance: the planar map's own outlines, cut at the axis. */
    if (!section_of_planar(maps[0], m)) goto nomem;
    goto measure;
  }
  /* The raster spans the tips with y above -RASTER_PAD nodes; everything below is cut off at y = 0 afterwards. */
  double x_lo = INFINITY, x_hi = -INFINITY, y_hi = 0.0;
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < maps[j]->n_angles * maps[j]->n_fields; i++) {
      const mscr_workspace_map_sample *q = &maps[j]->samples[i];
      if (q->status != MSCR_OK || !isfinite(q->tip_x)) continue;
      x_lo = fmin(x_lo, q->tip_x);
      x_hi = fmax(x_hi, q->tip_x);
      y_hi = fmax(y_hi, q->tip_y);
    }
  if (!(x_hi >= x_lo)) x_lo = x_hi = rod->length;
  const double extent = fmax(fmax(x_hi - x_lo, y_hi), 1e-3 * rod->length);
  const double h = extent / (double)(s->map.raster_size - 1);
  const size_t nx = (size_t)ceil((x_hi - x_lo) / h) + 1 + 2 * RASTER_PAD;
  const size_t ny = (size_t)ceil(y_hi / h) + 1 + 2 * RASTER_PAD;
  if (!(r = mscr_outline_raster_alloc(nx, ny))) {
    st = mscr_why(MSCR_ENOMEM, why, why_size, "out of memory for the raster");
    goto fail;
  }
  r->x0 = x_lo - RASTER_PAD * h;
  r->y0 = -RASTER_PAD * h;
  r->h = h;
  m->cell = h;
  if (!raster_advances(r, maps, n, s)) goto nomem;
  /* Outlines close along the raster's border: its bottom rows lie below y = 0, where the clip cuts anyway. */
  for (size_t i = 0; i < nx; i++)
    r->in[i] = 0;
  const double tol = s->map.outline_tolerance * h;
  if ((st = mscr_outline_trace(r, 0, 0.0, tol, &m->reachable, &m->n_reachable)) != MSCR_OK ||
      (st = mscr_outline_trace(r, 1, s->map.force_min, tol, &m->force_capable, &m->n_force_capable)) != MSCR_OK) {
    mscr_why(st, why, why_size, "out of memory for the outlines");
    goto fail;
  }
  for (size_t k = 0; k < m->n_reachable; k++)
    if (!clip_upper(&m->reachable[k], &m->reachable[k])) goto nomem;
  for (size_t k = 0; k < m->n_force_capable; k++)
    if (!clip_upper(&m->force_capable[k], &m->force_capable[k])) goto nomem;
measure:
  measure_section(m);
  mscr_outline_raster_free(r);
  for (size_t j = 0; j < n; j++)
    mscr_workspace_map_free(maps[j]);
  *out = m;
  return MSCR_OK;
nomem:
  st = mscr_why(MSCR_ENOMEM, why, why_size, "out of memory for the outlines");
fail:
  mscr_outline_raster_free(r);
  for (size_t j = 0; j < n; j++)
    mscr_workspace_map_free(maps[j]);
  mscr_space_map_free(m);
  return st;
}
