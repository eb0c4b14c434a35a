/* States of the rod in 3-D: allocation, copies, the straight rod and planar states rotated into 3-D. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_rod3.h"
#include "mscr/mscr_space.h"

mscr_state3 *mscr_state3_alloc(size_t n_elements, size_t n_points)
{
  if (n_elements == 0 || n_points < n_elements + 1 || n_elements > ((size_t)-1) / 9 / sizeof(double)) return NULL;
  mscr_state3 *s = calloc(1, sizeof *s);
  if (!s) return NULL;
  s->rotation = malloc(9 * n_elements * sizeof *s->rotation);
  s->point = malloc(3 * n_points * sizeof *s->point);
  if (!s->rotation || !s->point) {
    mscr_state3_free(s);
    return NULL;
  }
  s->n_elements = n_elements;
  s->n_points = n_points;
  for (size_t i = 0; i < n_elements; i++) {
    double *r = s->rotation + 9 * i;
    memset(r, 0, 9 * sizeof *r);
    r[0] = r[4] = r[8] = 1.0;
  }
  memset(s->point, 0, 3 * n_points * sizeof *s->point);
  s->tip_tangent[0] = 1.0;
  s->stable = -1;
  s->min_eigen = NAN;
  return s;
}

void mscr_state3_free(mscr_state3 *s)
{
  if (!s) return;
  free(s->rotation);
  free(s->point);
  free(s);
}

mscr_status mscr_state3_copy(mscr_state3 *dst, const mscr_state3 *src)
{
  if (!dst || !src || dst->n_elements != src->n_elements || dst->n_points != src->n_points) return MSCR_EINVAL;
  if (dst == src) return MSCR_OK;
  double *rot = dst->rotation, *pt = dst->point;
  memcpy(rot, src->rotation, 9 * src->n_elements * sizeof *rot);
  memcpy(pt, src->point, 3 * src->n_points * sizeof *pt);
  *dst = *src;
  dst->rotation = rot;
  dst->point = pt;
  return MSCR_OK;
}

void mscr_state3_straight(const mscr_rod *rod, mscr_state3 *s)
{
  const size_t n = rod->n_elements;
  double x = 0.0;
  size_t j = 0;
  s->point[0] = s->point[1] = s->point[2] = 0.0;
  if (rod->offset > 0.0) {
    x = rod->offset;
    j++;
    s->point[3] = x;
    s->point[4] = s->point[5] = 0.0;
  }
  for (size_t i = 0; i < n; i++) {
    double *r = s->rotation + 9 * i;
    memset(r, 0, 9 * sizeof *r);
    r[0] = r[4] = r[8] = 1.0;
    x += mscr_rod_element_length(rod, i);
    double *q = s->point + 3 * (j + 1 + i);
    q[0] = x;
    q[1] = q[2] = 0.0;
  }
  memset(s->tip, 0, sizeof s->tip);
  s->tip[0] = x;
  memset(s->tip_tangent, 0, sizeof s->tip_tangent);
  s->tip_tangent[0] = 1.0;
  memset(s->clamp_moment, 0, sizeof s->clamp_moment);
  memset(s->clamp_force, 0, sizeof s->clamp_force);
  memset(s->force, 0, sizeof s->force);
  s->scale = 0.0;
  s->pinned = 0;
  s->stable = -1;
  s->min_eigen = NAN;
  s->iterations = s->steps = 0;
}

void mscr_state3_from_planar(const mscr_rod *rod, const mscr_state *planar, double azimuth, mscr_state3 *s)
{
  const size_t n = rod->n_elements;
  const double ca = cos(azimuth), sa = sin(azimuth);
  /* Rx(alpha) Rz(theta) Rx(-alpha): the planar element turned about the clamp's axis, its section's axes turned with
   * it, so that the straight rod is the identity (no twist at the clamp). */
  for (size_t i = 0; i < n; i++) {
    const double c = cos(planar->theta[i]), sn = sin(planar->theta[i]);
    double *r = s->rotation + 9 * i;
    r[0] = c;
    r[1] = -sn * ca;
    r[2] = -sn * sa;
    r[3] = ca * sn;
    r[4] = ca * ca * c + sa * sa;
    r[5] = ca * sa * (c - 1.0);
    r[6] = sa * sn;
    r[7] = ca * sa * (c - 1.0);
    r[8] = sa * sa * c + ca * ca;
  }
  mscr_space_centerline(rod, planar, azimuth, s->point);
  const double *tip = s->point + 3 * (s->n_points - 1);
  memcpy(s->tip, tip, sizeof s->tip);
  const double *last = s->rotation + 9 * (n - 1);
  s->tip_tangent[0] = last[0];
  s->tip_tangent[1] = last[3];
  s->tip_tangent[2] = last[6];
  mscr_space_from_plane(planar->force_x, planar->force_y, azimuth, s->force);
  /* What the clamp's joint carries is the shooting's, unknown here. */
  memset(s->clamp_moment, 0, sizeof s->clamp_moment);
  memset(s->clamp_force, 0, sizeof s->clamp_force);
  s->scale = 1.0;
  s->pinned = planar->pinned;
  s->stable = planar->stable;
  s->min_eigen = NAN;
  s->iterations = planar->iterations;
  s->steps = planar->steps;
}
