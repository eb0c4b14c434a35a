/* The forward model: the field and gradient of multipole sources, summed over the coils (docs/system.md).
 *
 * A source at s with unit axis z and coefficients c_n is a term of the scalar potential, B = -grad psi, with
 * psi = c_n |r|^-(n+1) P_n(u) (exterior) or c_n |r|^n P_n(u) (interior), r = p - s, u = z . r/|r|. Written as
 * B = f_r r^ + f_z z, the gradient follows by the chain rule through |r|, r^ and u; it is symmetric with zero trace
 * because psi is harmonic, which the tests check rather than assume. */
#include <math.h>
#include <string.h>

#include "system_private.h"

/* The field and gradient at the source itself (|r| = 0): an interior term is a polynomial field, finite there (the
 * n = 1 term is the uniform -c_1 z, the n = 2 term has the gradient -c_2 (3 z z^T - I), higher terms vanish); an
 * exterior term is singular. */
static void source_at_centre(const mscr_system_source *src, double scale, double b[3], double g[3][3])
{
  const double *z = src->direction;
  if (src->exterior) {
    for (int i = 0; i < 3; i++) {
      b[i] = NAN;
      if (g)
        for (int j = 0; j < 3; j++) g[i][j] = NAN;
    }
    return;
  }
  if (src->order >= 1)
    for (int i = 0; i < 3; i++) b[i] -= scale * src->coeff[0] * z[i];
  if (g && src->order >= 2) {
    const double c = scale * src->coeff[1];
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) g[i][j] -= c * (3.0 * z[i] * z[j] - (i == j ? 1.0 : 0.0));
  }
}

void mscr_system_source_add(const mscr_system_source *src, const double p[3], double scale, double b[3],
                            double g[3][3])
{
  const double r[3] = {p[0] - src->position[0], p[1] - src->position[1], p[2] - src->position[2]};
  const double rho = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  if (rho == 0.0) {
    source_at_centre(src, scale, b, g);
    return;
  }
  const double *z = src->direction;
  const double rh[3] = {r[0] / rho, r[1] / rho, r[2] / rho};
  double u = z[0] * rh[0] + z[1] * rh[1] + z[2] * rh[2];
  /* Rounding may put u a hair outside [-1, 1], where the polynomials are not what the geometry means. */
  if (u > 1.0) u = 1.0;
  if (u < -1.0) u = -1.0;
  /* P_n, P_n' and P_n'' by the three-term recurrence and its derivatives, P'_{n+1} = P'_{n-1} + (2n+1) P_n and
   * P''_{n+1} = P''_{n-1} + (2n+1) P'_n, which hold at u = +-1 too (unlike the form with 1/(1-u^2)). */
  double p0 = 1.0, d0 = 0.0, e0 = 0.0; /* P_{n-1} and derivatives */
  double p1 = u, d1 = 1.0, e1 = 0.0;   /* P_n */
  /* |r|^alpha with alpha = -(n+2) (exterior) or n-1 (interior), for n = 1. */
  const double step = src->exterior ? 1.0 / rho : rho;
  double power = src->exterior ? step * step * step : 1.0;
  double fr = 0.0, fz = 0.0, frho_r = 0.0, frho_z = 0.0, fu_r = 0.0, fu_z = 0.0;
  for (size_t n = 1; n <= src->order; n++) {
    const double c = src->coeff[n - 1];
    if (c != 0.0) {
      const double nn = (double)n;
      const double k1 = src->exterior ? -(nn + 1.0) : nn;
      const double alpha = src->exterior ? -(nn + 2.0) : nn - 1.0;
      const double c2 = scale * c * power;
      const double f_r = c2 * (u * d1 - k1 * p1);
      const double f_z = -c2 * d1;
      const double f_ru = c2 * (d1 + u * e1 - k1 * d1);
      const double f_zu = -c2 * e1;
      fr += f_r;
      fz += f_z;
      frho_r += alpha * f_r;
      frho_z += alpha * f_z;
      fu_r += f_ru;
      fu_z += f_zu;
    }
    /* Advance to n + 1. */
    const double nn = (double)n;
    const double p2 = ((2.0 * nn + 1.0) * u * p1 - nn * p0) / (nn + 1.0);
    const double d2 = d0 + (2.0 * nn + 1.0) * p1;
    const double e2 = e0 + (2.0 * nn + 1.0) * d1;
    p0 = p1, d0 = d1, e0 = e1;
    p1 = p2, d1 = d2, e1 = e2;
    power *= step;
  }
  for (int i = 0; i < 3; i++) b[i] += fr * rh[i] + fz * z[i];
  if (!g) return;
  /* dB_i/dp_j = [rr (a f_r - u f_ru - f_r) + r z f_ru + f_r I + z r (a f_z - u f_zu) + z z f_zu]_ij / |r|, where a f
   * is |r| df/d|r| (each term is a power of |r|). */
  const double crr = (frho_r - u * fu_r - fr) / rho;
  const double crz = fu_r / rho;
  const double czr = (frho_z - u * fu_z) / rho;
  const double czz = fu_z / rho;
  const double cid = fr / rho;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      g[i][j] += crr * rh[i] * rh[j] + crz * rh[i] * z[j] + czr * z[i] * rh[j] + czz * z[i] * z[j] +
                 (i == j ? cid : 0.0);
}

/* The coil's field and gradient at p, times scale, added into b and g. */
static void coil_add(const mscr_system_coil *c, const double p[3], double scale, double b[3], double g[3][3])
{
  for (size_t k = 0; k < c->n_sources; k++) mscr_system_source_add(&c->sources[k], p, scale, b, g);
}

/* The five rows [dBx/dx, dBx/dy, dBx/dz, dBy/dy, dBy/dz] of a gradient. */
static void pack_gradient(double g[3][3], double out[5])
{
  out[0] = g[0][0];
  out[1] = g[0][1];
  out[2] = g[0][2];
  out[3] = g[1][1];
  out[4] = g[1][2];
}

void mscr_system_field(const mscr_system *s, const double p[3], const double *currents, double b[3], double g[5])
{
  double bb[3] = {0.0, 0.0, 0.0};
  double gg[3][3] = {{0.0}};
  if (!s->ideal) {
    for (size_t k = 0; k < s->n_offsets; k++) coil_add(&s->offsets[k], p, 1.0, bb, g ? gg : NULL);
    for (size_t k = 0; k < s->n_coils; k++) coil_add(&s->coils[k], p, currents[k], bb, g ? gg : NULL);
  }
  memcpy(b, bb, sizeof bb);
  if (g) pack_gradient(gg, g);
}

int mscr_system_actuation8(const mscr_system *s, const double p[3], double *a8, double off8[MSCR_SYSTEM_ROWS])
{
  const size_t n = s->n_coils;
  int finite = 1;
  for (size_t k = 0; k < n; k++) {
    double b[3] = {0.0, 0.0, 0.0};
    double g[3][3] = {{0.0}};
    coil_add(&s->coils[k], p, 1.0, b, g);
    double g5[5];
    pack_gradient(g, g5);
    for (int i = 0; i < 3; i++) a8[i * n + k] = b[i];
    for (int i = 0; i < 5; i++) a8[(3 + i) * n + k] = g5[i];
    for (int i = 0; i < 3; i++) finite &= isfinite(b[i]);
    for (int i = 0; i < 5; i++) finite &= isfinite(g5[i]);
  }
  double b[3] = {0.0, 0.0, 0.0};
  double g[3][3] = {{0.0}};
  for (size_t k = 0; k < s->n_offsets; k++) coil_add(&s->offsets[k], p, 1.0, b, g);
  for (int i = 0; i < 3; i++) off8[i] = b[i];
  pack_gradient(g, off8 + 3);
  for (int i = 0; i < MSCR_SYSTEM_ROWS; i++) finite &= isfinite(off8[i]);
  return finite ? 0 : -1;
}

void mscr_system_actuation(const mscr_system *s, const double p[3], double *a, double *ag, double b_off[3],
                           double g_off[5])
{
  const size_t n = s->n_coils;
  for (size_t k = 0; k < n; k++) {
    double b[3] = {0.0, 0.0, 0.0};
    double g[3][3] = {{0.0}};
    coil_add(&s->coils[k], p, 1.0, b, ag ? g : NULL);
    for (int i = 0; i < 3; i++) a[i * n + k] = b[i];
    if (ag) {
      double g5[5];
      pack_gradient(g, g5);
      for (int i = 0; i < 5; i++) ag[i * n + k] = g5[i];
    }
  }
  double b[3] = {0.0, 0.0, 0.0};
  double g[3][3] = {{0.0}};
  if (!s->ideal)
    for (size_t k = 0; k < s->n_offsets; k++) coil_add(&s->offsets[k], p, 1.0, b, g_off ? g : NULL);
  memcpy(b_off, b, sizeof b);
  if (g_off) pack_gradient(g, g_off);
}
