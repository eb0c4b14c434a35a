/* The out-of-plane block of the lifted 3-D energy and its stability verdict (see out_of_plane.h for the expansion). */
#include "out_of_plane.h"

#include <math.h>
#include <string.h>

/* g(d) = (d / 2) cot(d / 2) = (d / 2) (1 + cos d) / sin d, even and smooth at 0: its series below 0.05, where the
 * next term, d^10 / 47900160, is below 1e-20. */
static double half_cot(double d, double c, double s)
{
  const double x = d * d;
  if (x < 0.0025) return 1.0 - x * (1.0 / 12.0 + x * (1.0 / 720.0 + x * (1.0 / 30240.0 + x / 1209600.0)));
  return 0.5 * d * (1.0 + c) / s;
}

size_t mscr_out_of_plane_hessian(const mscr_rod *rod, const double *theta, double b, const mscr_direction *dir,
                                 double fx, double fy, double *diag, double *off, double *mode, double *pin)
{
  const size_t k = rod->n_elements;
  const double ds = rod->ds;
  long cur = -1; /* current link; -1 while the elements are rigidly attached to the clamp */
  size_t n = 0;
  double prev = 0.0;         /* angle of the element before the joint (the clamp's for the first) */
  double ct = 1.0, st = 0.0; /* its cosine and sine, turned to the element's own (mscr_turn_to) */
  unsigned run = MSCR_TURN_RUN;
  for (size_t i = 0; i < k; i++) {
    const double th = theta[i], len = mscr_rod_element_length(rod, i);
    const double pc = ct, ps = st;
    mscr_turn_to(th, prev - th, &ct, &st, &run);
    if (!rod->rigid[i]) {
      const double d = th - prev, c = ct * pc + st * ps, s = st * pc - ct * ps, g = half_cot(d, c, s);
      const double ei = rod->bending[i], gj = (2.0 / 3.0) * ei;
      /* Linear forms of p, q and k_x in (u_{i-1}, v_{i-1}, u_i, v_i). */
      const double lp[4] = {-1.0, 0.0, c, -s};
      const double lq[4] = {0.0, -1.0, s, c};
      double lk[4], h[4][4];
      for (int r = 0; r < 4; r++)
        lk[r] = g * lp[r] + 0.5 * d * lq[r];
      for (int r = 0; r < 4; r++)
        for (int col = 0; col < 4; col++)
          h[r][col] = (ei * g * (lp[r] * lp[col] + lq[r] * lq[col]) + (gj - ei) * lk[r] * lk[col]) / len;
      /* EI Delta c_z / l, c_z = -(u_{i-1} (s u_i + c v_i) - v_{i-1} (c u_i - s v_i)) / 2: the joint's bending moment
       * times the second-order rotation about z. */
      const double m = ei * d / len;
      const double x[2][2] = {{-0.5 * s * m, -0.5 * c * m}, {0.5 * c * m, -0.5 * s * m}};
      for (int r = 0; r < 2; r++)
        for (int col = 0; col < 2; col++) {
          h[r][2 + col] += x[r][col];
          h[2 + col][r] += x[r][col];
        }
      const int coupled = cur >= 0;
      if (coupled) {
        diag[3 * cur] += h[0][0];
        diag[3 * cur + 1] += h[0][1];
        diag[3 * cur + 2] += h[1][1];
      }
      cur = (long)n++;
      diag[3 * cur] = h[2][2];
      diag[3 * cur + 1] = h[2][3];
      diag[3 * cur + 2] = h[3][3];
      off[4 * cur] = coupled ? h[0][2] : 0.0;
      off[4 * cur + 1] = coupled ? h[0][3] : 0.0;
      off[4 * cur + 2] = coupled ? h[1][2] : 0.0;
      off[4 * cur + 3] = coupled ? h[1][3] : 0.0;
      if (mode) {
        mode[2 * cur] = ct - 1.0;
        mode[2 * cur + 1] = -st;
      }
      if (pin) {
        pin[2 * cur] = 0.0;
        pin[2 * cur + 1] = 0.0;
      }
    }
    prev = th;
    if (cur < 0) continue;
    /* g . t and g . n times the element's length: the moment acts on ds, the tip's force on every element. */
    const double along = rod->moment[i] * b * (dir->c * ct + dir->s * st) * ds + (fx * ct + fy * st) * len;
    const double across = rod->moment[i] * b * (dir->s * ct - dir->c * st) * ds + (fy * ct - fx * st) * len;
    diag[3 * cur + 2] += along;
    diag[3 * cur + 1] -= 0.5 * across;
    if (pin) pin[2 * cur + 1] += len;
  }
  return n;
}

/* Inertia of the symmetric 2 x 2 matrix (a, b; b, d): the number of negative eigenvalues, or -1 when singular. */
static int inertia2(double a, double b, double d)
{
  const double det = a * d - b * b, tr = a + d;
  if (!(det != 0.0) || !isfinite(det)) return -1;
  if (det < 0.0) return 1;
  return tr > 0.0 ? 0 : 2;
}

/* Factor the block tridiagonal matrix with diagonal shift sigma in place: diag becomes the pivots P_j and off the
 * multipliers L_j = O_j^T P_{j-1}^{-1} (stored as (l00, l01, l10, l11)). Returns the number of negative eigenvalues
 * (Sylvester: the inertia is the sum of the pivots'), or -1 when a pivot is singular; *min_pivot is the smallest
 * eigenvalue of the pivots. */
static long factor_blocks(double *diag, double *off, size_t n, double sigma, double *min_pivot)
{
  long negative = 0;
  double lo = INFINITY;
  for (size_t j = 0; j < n; j++) {
    double *p = diag + 3 * j;
    p[0] += sigma;
    p[2] += sigma;
    if (j > 0) {
      const double *q = diag + 3 * (j - 1);
      const double det = q[0] * q[2] - q[1] * q[1];
      /* P^-1 = (q2, -q1; -q1, q0) / det; O = (o00, o01; o10, o11) with rows link j - 1, columns link j. */
      const double i00 = q[2] / det, i01 = -q[1] / det, i11 = q[0] / det;
      double *o = off + 4 * j;
      /* L = O^T P^-1. */
      const double l00 = o[0] * i00 + o[2] * i01, l01 = o[0] * i01 + o[2] * i11;
      const double l10 = o[1] * i00 + o[3] * i01, l11 = o[1] * i01 + o[3] * i11;
      /* P_j = D_j - L O. */
      p[0] -= l00 * o[0] + l01 * o[2];
      p[1] -= l00 * o[1] + l01 * o[3];
      p[2] -= l10 * o[1] + l11 * o[3];
      o[0] = l00;
      o[1] = l01;
      o[2] = l10;
      o[3] = l11;
    }
    const int neg = inertia2(p[0], p[1], p[2]);
    if (neg < 0) return -1;
    negative += neg;
    const double half = 0.5 * (p[0] + p[2]), r = hypot(0.5 * (p[0] - p[2]), p[1]);
    if (half - r < lo) lo = half - r;
  }
  *min_pivot = lo;
  return negative;
}

/* Solve (L P L^T) z = rhs in place with the factors of factor_blocks. */
static void solve_blocks(const double *diag, const double *off, size_t n, double *z)
{
  for (size_t j = 1; j < n; j++) {
    const double *l = off + 4 * j;
    z[2 * j] -= l[0] * z[2 * j - 2] + l[1] * z[2 * j - 1];
    z[2 * j + 1] -= l[2] * z[2 * j - 2] + l[3] * z[2 * j - 1];
  }
  for (size_t j = 0; j < n; j++) {
    const double *p = diag + 3 * j;
    const double det = p[0] * p[2] - p[1] * p[1];
    const double a = z[2 * j], c = z[2 * j + 1];
    z[2 * j] = (p[2] * a - p[1] * c) / det;
    z[2 * j + 1] = (p[0] * c - p[1] * a) / det;
  }
  for (size_t j = n - 1; j-- > 0;) {
    const double *l = off + 4 * (j + 1);
    z[2 * j] -= l[0] * z[2 * j + 2] + l[2] * z[2 * j + 3];
    z[2 * j + 1] -= l[1] * z[2 * j + 2] + l[3] * z[2 * j + 3];
  }
}

int mscr_out_of_plane_stability(const mscr_rod *rod, const double *theta, double b, const mscr_direction *dir,
                                double fx, double fy, int pinned, double *work, double *min_pivot)
{
  const size_t k = rod->n_elements;
  double *diag = work, *off = diag + 3 * k, *mode = off + 4 * k, *pin = mode + 2 * k, *z = pin + 2 * k;
  double *diag2 = z + 2 * k, *off2 = diag2 + 3 * k;
  const size_t n = mscr_out_of_plane_hessian(rod, theta, b, dir, fx, fy, diag, off, mode, pinned ? pin : NULL);
  *min_pivot = INFINITY;
  if (n == 0) return 1;
  /* A field along the axis (sin psi = 0 exactly) makes the rotation of a free rod about the axis an exact symmetry:
   * a zero eigenvalue along `mode`, neutral rather than unstable (the straight rod has no such mode: it is 0 there).
   * Then the block is stable when shifting it up by a tiny sigma leaves no negative eigenvalue and shifting it down
   * leaves only that one. */
  double mode_size = 0.0;
  for (size_t j = 0; j < 2 * n; j++)
    mode_size = fmax(mode_size, fabs(mode[j]));
  if (!pinned && dir->s == 0.0 && b != 0.0 && mode_size > MSCR_OUT_OF_PLANE_MODE_MIN) {
    /* The scale is the magnetic portion's: a shaft element can be far shorter than ds (an advance below one element),
     * and the joint at its clamp as much stiffer, without any eigenvalue of the block growing with it. The shaft's
     * joints are never rigid, so its elements are the first links. */
    double scale = 0.0;
    for (size_t j = rod->n_shaft < n ? rod->n_shaft : 0; j < n; j++)
      scale = fmax(scale, fmax(fabs(diag[3 * j]), fabs(diag[3 * j + 2])));
    const double sigma = MSCR_OUT_OF_PLANE_SHIFT * scale;
    memcpy(diag2, diag, 3 * n * sizeof *diag);
    memcpy(off2, off, 4 * n * sizeof *off);
    double lo_down;
    const long up = factor_blocks(diag, off, n, sigma, min_pivot);
    const long down = factor_blocks(diag2, off2, n, -sigma, &lo_down);
    /* The pivots of H + sigma are those of H shifted, to within the shift; report them unshifted. */
    *min_pivot -= sigma;
    return up == 0 && down >= 0 && down <= 1;
  }
  const long negative = factor_blocks(diag, off, n, 0.0, min_pivot);
  if (negative < 0) return 0;
  if (!pinned) return negative == 0;
  /* The tip's z held: on the tangent space sum v = 0. Haynsworth, as for the in-plane pin: inertia of the bordered
   * matrix = inertia(H) + inertia(-c^T H^-1 c), and the restriction is positive definite iff that has exactly one
   * negative eigenvalue. */
  if (negative > 1) return 0;
  memcpy(z, pin, 2 * n * sizeof *z);
  solve_blocks(diag, off, n, z);
  double s = 0.0;
  for (size_t j = 0; j < 2 * n; j++)
    s += pin[j] * z[j];
  if (!(s != 0.0) || !isfinite(s)) return 0;
  return negative + (s > 0.0 ? 1 : 0) == 1;
}
