/* The shooting kernels: the finite-difference scheme integrated from the tip to the clamp, with forward-mode
 * derivatives, and the stability test of an equilibrium. */
#include <math.h>
#include <string.h>

#include "out_of_plane.h"
#include "solver.h"

void mscr_direction_set(mscr_direction *d, double field_angle)
{
  const double s = sin(field_angle), c = cos(field_angle);
  d->psi = atan2(s, c);
  /* psi = pi to machine precision: keep the problem exactly symmetric so that the straight rod is a root. */
  d->symmetric = (c == -1.0 || (c < 0.0 && fabs(s) < 1e-15));
  if (d->symmetric) {
    d->psi = M_PI;
    d->s = 0.0;
    d->c = -1.0;
  } else {
    d->s = s;
    d->c = c;
  }
}

/* Step 1: EI_i (theta_i - theta_{i-1}) / ds = b sum_{q>=i} AM_q sin(psi - theta_q) ds, integrated from the tip. */
void mscr_shoot1(const mscr_rod *rod, double t, double b, const mscr_direction *dir, unsigned want, double *theta,
                 mscr_shot1 *o)
{
  const size_t k = rod->n_elements;
  const double ds = rod->ds, sp = dir->s, cp = dir->c;
  double th = t, u = 1.0, v = 0.0, w = 0.0;
  double sum = 0.0, su = 0.0, sv = 0.0, sw = 0.0;
  double x = 0.0, y = 0.0, xt = 0.0, yt = 0.0, xb = 0.0, yb = 0.0, xp = 0.0, yp = 0.0;
  /* The shot carries the cosine and sine of psi - theta, which the magnetic sum needs first; a step of the angle
   * turns them (mscr_turn), and those of theta follow from them off that chain. A rigid joint leaves the angle
   * unchanged, so the element behind it reuses them. */
  double c = cos(th), s = sin(th);
  double cos_rel = cp * c + sp * s, sin_rel = sp * c - cp * s;
  unsigned run = 0;
  const size_t ns = rod->n_shaft;
  for (size_t n = k; n-- > ns;) {
    const double am = rod->moment[n];
    if (theta) theta[n] = th;
    x += c;
    y += s;
    sum += am * sin_rel;
    if (want & MSCR_SHOT_T) {
      su -= am * cos_rel * u;
      xt -= s * u;
      yt += c * u;
    }
    if (want & MSCR_SHOT_B) {
      sv -= am * cos_rel * v;
      xb -= s * v;
      yb += c * v;
    }
    if (want & MSCR_SHOT_PSI) {
      sw += am * cos_rel * (1.0 - w);
      xp -= s * w;
      yp += c * w;
    }
    if (!rod->rigid[n]) {
      const double beta = rod->compliance[n];
      const double delta = b * beta * sum;
      th -= delta;
      if (want & MSCR_SHOT_T) u -= b * beta * su;
      if (want & MSCR_SHOT_B) v -= beta * sum + b * beta * sv;
      if (want & MSCR_SHOT_PSI) w -= b * beta * sw;
      if (n > 0) {
        if (run < MSCR_TURN_RUN && delta <= MSCR_TURN_MAX && delta >= -MSCR_TURN_MAX) {
          /* psi - (theta - delta) = (psi - theta) + delta */
          mscr_turn(-delta, &cos_rel, &sin_rel);
          c = cp * cos_rel + sp * sin_rel;
          s = sp * cos_rel - cp * sin_rel;
          run++;
        } else {
          c = cos(th);
          s = sin(th);
          cos_rel = cp * c + sp * s;
          sin_rel = sp * c - cp * s;
          run = 0;
        }
      }
    }
  }
  /* The shaft carries no moment: the magnetic sums stay as they are, and each of its elements, shaft_ds long, turns by
   * the same b beta sum (a circular arc). Its positions weigh shaft_ds / ds of an element. */
  if (ns > 0) {
    const double wgt = rod->shaft_ds / ds;
    for (size_t n = ns; n-- > 0;) {
      if (theta) theta[n] = th;
      x += c * wgt;
      y += s * wgt;
      if (want & MSCR_SHOT_T) {
        xt -= s * u * wgt;
        yt += c * u * wgt;
      }
      if (want & MSCR_SHOT_B) {
        xb -= s * v * wgt;
        yb += c * v * wgt;
      }
      if (want & MSCR_SHOT_PSI) {
        xp -= s * w * wgt;
        yp += c * w * wgt;
      }
      const double beta = rod->compliance[n];
      th -= b * beta * sum;
      if (want & MSCR_SHOT_T) u -= b * beta * su;
      if (want & MSCR_SHOT_B) v -= beta * sum + b * beta * sv;
      if (want & MSCR_SHOT_PSI) w -= b * beta * sw;
      if (n > 0) {
        c = cos(th);
        s = sin(th);
      }
    }
  }
  o->r = th;
  o->r_t = u;
  o->r_b = v;
  o->r_psi = w;
  o->x = x * ds + rod->offset;
  o->y = y * ds;
  o->x_t = xt * ds;
  o->y_t = yt * ds;
  o->x_b = xb * ds;
  o->y_b = yb * ds;
  o->x_psi = xp * ds;
  o->y_psi = yp * ds;
}

/* Step 2: the same with the contact force F on the tip: its moment about element i is Fy X_i - Fx Y_i. */
void mscr_shoot2(const mscr_rod *rod, const double z[3], double b, const mscr_direction *dir, double px, double py,
                 double *theta, double r[3], double jac[9], double rb[3])
{
  const size_t k = rod->n_elements;
  const double ds = rod->ds, sp = dir->s, cp = dir->c;
  const double fx = z[1], fy = z[2], inv_ds = 1.0 / ds;
  const size_t ns = rod->n_shaft;
  double th = z[0];
  double sum = 0.0, xs = 0.0, ys = 0.0;
  /* Tangents with respect to t, Fx, Fy and b: angle, magnetic sum, tail x and y sums. */
  double dth[4] = {1.0, 0.0, 0.0, 0.0}, dsum[4] = {0}, dx[4] = {0}, dy[4] = {0};
  const int nt = rb ? 4 : 3;
  double c = cos(th), s = sin(th);
  unsigned run = 0;
  /* The elements of the magnetic portion are ds long, those of the shaft (n < ns, no moment) shaft_ds. */
  double len = ds;
  for (size_t n = k; n-- > 0;) {
    if (n + 1 == ns) len = rod->shaft_ds;
    const double am = rod->moment[n];
    const double sin_rel = sp * c - cp * s;
    const double cos_rel = cp * c + sp * s;
    if (theta) theta[n] = th;
    sum += am * sin_rel;
    xs += c * len;
    ys += s * len;
    for (int j = 0; j < nt; j++) {
      dsum[j] -= am * cos_rel * dth[j];
      dx[j] -= s * len * dth[j];
      dy[j] += c * len * dth[j];
    }
    if (!rod->rigid[n]) {
      const double beta = rod->compliance[n];
      const double delta = beta * (b * sum + (fy * xs - fx * ys) * inv_ds);
      th -= delta;
      for (int j = 0; j < nt; j++)
        dth[j] -= beta * (b * dsum[j] + (fy * dx[j] - fx * dy[j]) * inv_ds);
      dth[1] -= beta * (-ys * inv_ds);
      dth[2] -= beta * (xs * inv_ds);
      if (rb) dth[3] -= beta * sum;
      if (n > 0) mscr_turn_to(th, delta, &c, &s, &run);
    }
  }
  r[0] = th;
  r[1] = xs + rod->offset - px;
  r[2] = ys - py;
  for (int j = 0; j < 3; j++) {
    jac[0 * 3 + j] = dth[j];
    jac[1 * 3 + j] = dx[j];
    jac[2 * 3 + j] = dy[j];
  }
  if (rb) {
    rb[0] = dth[3];
    rb[1] = dx[3];
    rb[2] = dy[3];
  }
}

double mscr_det3(const double a[9])
{
  return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) + a[2] * (a[3] * a[7] - a[4] * a[6]);
}

int mscr_solve3(const double a_in[9], const double rhs[3], double x[3])
{
  double a[3][4];
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) a[i][j] = a_in[3 * i + j];
    a[i][3] = rhs[i];
  }
  for (int col = 0; col < 3; col++) {
    int piv = col;
    for (int i = col + 1; i < 3; i++)
      if (fabs(a[i][col]) > fabs(a[piv][col])) piv = i;
    if (!(fabs(a[piv][col]) > 0.0) || !isfinite(a[piv][col])) return 0;
    if (piv != col)
      for (int j = 0; j < 4; j++) {
        const double tmp = a[col][j];
        a[col][j] = a[piv][j];
        a[piv][j] = tmp;
      }
    for (int i = col + 1; i < 3; i++) {
      const double f = a[i][col] / a[col][col];
      for (int j = col; j < 4; j++) a[i][j] -= f * a[col][j];
    }
  }
  for (int i = 2; i >= 0; i--) {
    double s = a[i][3];
    for (int j = i + 1; j < 3; j++) s -= a[i][j] * x[j];
    x[i] = s / a[i][i];
  }
  return isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]);
}

/* The energy is sum over flexible joints EI_i / (2 ds) (theta_i - theta_{i-1})^2 - sum AM_i b ds cos(psi - theta_i)
 * - F . r_tip. Its Hessian in the angles of the flexible links (runs of elements joined rigidly) is tridiagonal.
 * Assemble it (diagonal in diag, off-diagonal in off) with the pin's constraint gradients (c1, c2) and the field
 * derivative of the diagonal (z1); theta NULL is the straight rod. Returns the number of links. */
static size_t assemble_hessian(const mscr_rod *rod, const double *theta, double b, const mscr_direction *dir, double fx,
                               double fy, mscr_scratch *w)
{
  const size_t k = rod->n_elements;
  const double ds = rod->ds;
  double *diag = w->diag, *off = w->off, *c1 = w->c1, *c2 = w->c2, *slope = w->z1;
  long cur = -1; /* current link; -1 while the elements are rigidly attached to the clamp */
  size_t n = 0;
  double c = 1.0, s = 0.0;
  unsigned run = MSCR_TURN_RUN;
  const size_t ns = rod->n_shaft;
  const double hs = rod->shaft_ds;
  for (size_t i = 0; i < k; i++) {
    const double len = i < ns ? hs : ds;
    if (theta) mscr_turn_to(theta[i], i > 0 ? theta[i - 1] - theta[i] : 0.0, &c, &s, &run);
    if (!rod->rigid[i]) {
      /* A flexible joint starts a new link; it couples to the previous link, or only to the clamp. */
      const double kj = rod->bending[i] / len;
      const int coupled = cur >= 0;
      if (coupled) diag[cur] += kj;
      cur = (long)n++;
      diag[cur] = kj;
      off[cur] = coupled ? -kj : 0.0;
      c1[cur] = 0.0;
      c2[cur] = 0.0;
      slope[cur] = 0.0;
    }
    if (cur < 0) continue;
    const double along = dir->c * c + dir->s * s; /* cos(psi - theta) */
    diag[cur] += rod->moment[i] * b * ds * along + (fx * c + fy * s) * len;
    slope[cur] += rod->moment[i] * ds * along;
    c1[cur] -= s * len;
    c2[cur] += c * len;
  }
  return n;
}

/* Assemble the Hessian and factor it as LDL^T in place (pivots in diag, multipliers in off). Returns the number of
 * links. */
static size_t factor_hessian(const mscr_rod *rod, const double *theta, double b, const mscr_direction *dir, double fx,
                             double fy, mscr_scratch *w, size_t *negative, int *singular, double *min_pivot)
{
  const size_t n = assemble_hessian(rod, theta, b, dir, fx, fy, w);
  double *diag = w->diag, *off = w->off;
  *negative = 0;
  *singular = 0;
  double dmin = INFINITY;
  for (size_t j = 0; j < n; j++) {
    if (j > 0) {
      const double l = off[j] / diag[j - 1];
      diag[j] -= l * off[j];
      off[j] = l;
    }
    if (diag[j] < dmin) dmin = diag[j];
    if (diag[j] < 0.0) (*negative)++;
    if (diag[j] == 0.0 || !isfinite(diag[j])) *singular = 1;
  }
  *min_pivot = dmin;
  return n;
}

size_t mscr_hessian_negative_pivots(const mscr_rod *rod, const double *theta, double b, const mscr_direction *dir,
                                    mscr_scratch *w)
{
  size_t negative;
  int singular;
  double min_pivot;
  factor_hessian(rod, theta, b, dir, 0.0, 0.0, w, &negative, &singular, &min_pivot);
  return negative;
}

size_t mscr_straight_hessian(const mscr_rod *rod, double b, const mscr_direction *dir, mscr_scratch *w, double *dlogdet)
{
  /* The straight rod's Hessian is K + b D over the links: K the joints' stiffness (tridiagonal), D diagonal with
   * the links' magnetic terms (the field derivative of the diagonal). Its pivots d_j = a_j + b m_j - e_j^2 / d_{j-1}
   * have d_j' = m_j + e_j^2 d_{j-1}' / d_{j-1}^2, and (log |det|)' = sum d_j' / d_j. */
  const size_t n = assemble_hessian(rod, NULL, b, dir, 0.0, 0.0, w);
  const double *diag = w->diag, *off = w->off, *slope = w->z1;
  size_t negative = 0;
  double d_prev = 1.0, s_prev = 0.0, sum = 0.0;
  for (size_t j = 0; j < n; j++) {
    double d = diag[j], sl = slope[j];
    if (j > 0) {
      const double e2 = off[j] * off[j];
      d -= e2 / d_prev;
      sl += e2 * s_prev / (d_prev * d_prev);
    }
    if (d < 0.0) negative++;
    sum += sl / d;
    d_prev = d;
    s_prev = sl;
  }
  if (dlogdet) *dlogdet = sum;
  return negative;
}

int mscr_stability(const mscr_rod *rod, const double *theta, double b, const mscr_direction *dir, double fx, double fy,
                   int pinned, mscr_scratch *w, double *min_pivot)
{
  size_t negative;
  int singular;
  const size_t n = factor_hessian(rod, theta, b, dir, fx, fy, w, &negative, &singular, min_pivot);
  double *diag = w->diag, *off = w->off, *c1 = w->c1, *c2 = w->c2;
  if (n == 0) return 1;
  /* Sylvester: a free state is stable iff every pivot is positive. */
  if (singular) return 0;
  if (!pinned) return negative == 0;
  if (n < 2) return 1; /* one flexible link cannot move with the tip held: nothing to be unstable */
  /* Bordered by the pin's constraints C (2 x n): inertia(M) = inertia(H) + inertia(-C H^-1 C^T) (Haynsworth), and
   * the state is stable on the constraint's tangent space iff M has exactly two negative eigenvalues. */
  double *z1 = w->z1, *z2 = w->z2;
  for (size_t j = 0; j < n; j++) {
    z1[j] = c1[j] - (j > 0 ? off[j] * z1[j - 1] : 0.0);
    z2[j] = c2[j] - (j > 0 ? off[j] * z2[j - 1] : 0.0);
  }
  for (size_t j = 0; j < n; j++) {
    z1[j] /= diag[j];
    z2[j] /= diag[j];
  }
  for (size_t j = n - 1; j-- > 0;) {
    z1[j] -= off[j + 1] * z1[j + 1];
    z2[j] -= off[j + 1] * z2[j + 1];
  }
  double s11 = 0.0, s12 = 0.0, s22 = 0.0;
  for (size_t j = 0; j < n; j++) {
    s11 += c1[j] * z1[j];
    s12 += c1[j] * z2[j];
    s22 += c2[j] * z2[j];
  }
  /* -S = -C H^-1 C^T: its negative eigenvalues are the positive ones of S. */
  const double det = s11 * s22 - s12 * s12, tr = s11 + s22;
  size_t s_positive;
  if (det > 0.0)
    s_positive = tr > 0.0 ? 2 : 0;
  else if (det < 0.0)
    s_positive = 1;
  else
    return 0;
  return negative + s_positive == 2;
}

void mscr_state_finish(const mscr_rod *rod, mscr_state *s, double b, const mscr_direction *dir, double fx, double fy,
                       int pinned, int out_of_plane, mscr_scratch *w)
{
  /* A pinned tip is where the pin is; the caller sets it. */
  if (!pinned) {
    double x = 0.0, y = 0.0, c = 1.0, sn = 0.0;
    unsigned run = MSCR_TURN_RUN;
    const double wgt = rod->n_shaft > 0 ? rod->shaft_ds / rod->ds : 1.0;
    for (size_t i = 0; i < rod->n_elements; i++) {
      mscr_turn_to(s->theta[i], i > 0 ? s->theta[i - 1] - s->theta[i] : 0.0, &c, &sn, &run);
      if (i < rod->n_shaft) {
        x += c * wgt;
        y += sn * wgt;
      } else {
        x += c;
        y += sn;
      }
    }
    s->tip_x = x * rod->ds + rod->offset;
    s->tip_y = y * rod->ds;
  }
  s->field = b;
  s->field_angle = dir->psi;
  s->tip_angle = s->theta[rod->n_elements - 1];
  s->force_x = fx;
  s->force_y = fy;
  s->pinned = pinned;
  s->stable_in_plane = mscr_stability(rod, s->theta, b, dir, fx, fy, pinned, w, &s->min_pivot);
  if (out_of_plane) {
    double pivot;
    s->stable_out_of_plane = mscr_out_of_plane_stability(rod, s->theta, b, dir, fx, fy, pinned, w->lift, &pivot);
  } else {
    s->stable_out_of_plane = -1;
  }
  s->stable = s->stable_in_plane && s->stable_out_of_plane != 0;
}
