/* The energy of the rod in 3-D (mscr_rod3.h): the joints' springs, the magnets in the field and the wall's force on a
 * pinned tip. */
#include <math.h>

#include "rod3_hessian.h"

double mscr_rod3_energy(const mscr_rod *rod, const mscr_field3 *f, const mscr_state3 *s)
{
  const size_t n = rod->n_elements;
  static const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double p[3] = {rod->offset, 0.0, 0.0}, energy = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double *r = s->rotation + 9 * i, *prev = i > 0 ? r - 9 : identity, len = mscr_rod_element_length(rod, i);
    if (!rod->rigid[i]) {
      /* k = log(R_{i-1}^T R_i), in the body frame of element i - 1. */
      double q[9], k[3];
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
          q[3 * a + b] = prev[a] * r[b] + prev[3 + a] * r[3 + b] + prev[6 + a] * r[6 + b];
      mscr_rot_log(q, k);
      const double ei = rod->bending[i], gj = (2.0 / 3.0) * ei;
      energy += (ei * (k[1] * k[1] + k[2] * k[2]) + gj * k[0] * k[0]) / (2.0 * len);
    }
    const double t[3] = {r[0], r[3], r[6]};
    const double x[3] = {p[0] + 0.5 * len * t[0], p[1] + 0.5 * len * t[1], p[2] + 0.5 * len * t[2]};
    double b[3], g[9];
    if (mscr_rod3_field_at(f, x, b, g)) return NAN;
    energy -= rod->moment[i] * rod->ds * (t[0] * b[0] + t[1] * b[1] + t[2] * b[2]);
    for (int a = 0; a < 3; a++)
      p[a] += len * t[a];
  }
  if (s->pinned) energy -= s->force[0] * p[0] + s->force[1] * p[1] + s->force[2] * p[2];
  return energy;
}
