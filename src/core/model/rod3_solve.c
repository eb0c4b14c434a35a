/* Steps 1 and 2 of the rod in 3-D: shooting from the clamp over the moment and the force its joint carries, Newton on
 * the tip's conditions, and continuation in the field.
 *
 * Joint i sits at p_i, the start of element i. S_i, the moment about p_i of every load beyond it, and N_i, their
 * force, satisfy S_i = S_{i+1} + tau_i + (x_i - p_i) x f_i + (p_{i+1} - p_i) x N_{i+1} and N_i = N_{i+1} + f_i, with
 * tau_i = AM_i ds t_i x B(x_i) and f_i = AM_i ds G(x_i)^T t_i; at the tip S = 0 and N = F (zero for a free tip). The
 * joint's spring balances S_i: with k_i the rotation vector of R_{i-1}^T R_i and C_i = diag(GJ, EI, EI) / l_i,
 * the energy's gradient in a rotation of element i is R_{i-1} J_r(k_i)^{-1} C_i k_i (J_r the right Jacobian of
 * SO(3)), so stationarity is C_i k_i = J_r(k_i) R_{i-1}^T S_i. Given (S_0, N_0), the sweep from the clamp solves that
 * for each k_i in turn (a 3 x 3 Newton, exact in the plane where it is linear), places the element and subtracts its
 * loads. Six unknowns meet six conditions at the tip: (S_n, N_n) = 0 in step 1, S_n = 0 and p_n = the pin in step 2
 * (then F = N_n). */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_space.h"
#include "rod3_work.h"
#include "why.h"

mscr_rod3_work *mscr_rod3_work_alloc(size_t n_elements)
{
  if (n_elements == 0 || n_elements > MSCR_ELEMENTS_MAX) return NULL;
  mscr_rod3_work *w = calloc(1, sizeof *w);
  if (!w) return NULL;
  const size_t n = n_elements;
  w->n = n;
  w->rot = malloc(9 * n * sizeof *w->rot);
  w->pts = malloc(3 * (n + 1) * sizeof *w->pts);
  w->prev_rot = malloc(9 * n * sizeof *w->prev_rot);
  w->pts_trial = malloc(3 * (n + 1) * sizeof *w->pts_trial);
  w->joint = malloc(3 * n * sizeof *w->joint);
  w->joint_trial = malloc(3 * n * sizeof *w->joint_trial);
  w->joint_saved = malloc(3 * n * sizeof *w->joint_saved);
  w->hessian = malloc(9 * n * n * sizeof *w->hessian);
  w->verdict = malloc(MSCR_ROD3_VERDICT_WORK(n) * sizeof *w->verdict);
  if (!w->rot || !w->pts || !w->prev_rot || !w->pts_trial || !w->joint || !w->joint_trial || !w->joint_saved ||
      !w->hessian || !w->verdict) {
    mscr_rod3_work_free(w);
    return NULL;
  }
  return w;
}

void mscr_rod3_work_free(mscr_rod3_work *w)
{
  if (!w) return;
  free(w->rot);
  free(w->pts);
  free(w->prev_rot);
  free(w->pts_trial);
  free(w->joint);
  free(w->joint_trial);
  free(w->joint_saved);
  free(w->hessian);
  free(w->verdict);
  free(w);
}

/* The field of a continuation: (1 - s) from + s to, from absent meaning zero. */
typedef struct {
  const mscr_field3 *to, *from;
  double s;
  double bad[3]; /* the last point where a field was undefined */
  int undefined;
} blend;

static int blend_eval(blend *f, const double x[3], double b[3], double g[9])
{
  if (f->to->eval(f->to->context, x, b, g) != 0) goto undefined;
  if (f->s != 1.0) {
    double b0[3] = {0, 0, 0}, g0[9] = {0};
    if (f->from && f->from->eval(f->from->context, x, b0, g0) != 0) goto undefined;
    for (int i = 0; i < 3; i++)
      b[i] = (1.0 - f->s) * b0[i] + f->s * b[i];
    for (int i = 0; i < 9; i++)
      g[i] = (1.0 - f->s) * g0[i] + f->s * g[i];
  }
  for (int i = 0; i < 3; i++)
    if (!isfinite(b[i])) goto undefined;
  for (int i = 0; i < 9; i++)
    if (!isfinite(g[i])) goto undefined;
  return 0;
undefined:
  memcpy(f->bad, x, sizeof f->bad);
  f->undefined = 1;
  return 1;
}

/* Gaussian elimination with partial pivoting on an n x n system (n <= 6), in place; 0 when singular. *det (may be
 * NULL) receives the matrix's determinant. */
static int solve_small_det(double *a, double *rhs, int n, double *det)
{
  double d = 1.0;
  for (int col = 0; col < n; col++) {
    int piv = col;
    for (int r = col + 1; r < n; r++)
      if (fabs(a[r * n + col]) > fabs(a[piv * n + col])) piv = r;
    if (!(fabs(a[piv * n + col]) > 0.0) || !isfinite(a[piv * n + col])) return 0;
    d *= a[piv * n + col];
    if (piv != col) {
      d = -d;
      for (int q = 0; q < n; q++) {
        const double t = a[col * n + q];
        a[col * n + q] = a[piv * n + q];
        a[piv * n + q] = t;
      }
      const double t = rhs[col];
      rhs[col] = rhs[piv];
      rhs[piv] = t;
    }
    for (int r = col + 1; r < n; r++) {
      const double f = a[r * n + col] / a[col * n + col];
      for (int q = col; q < n; q++)
        a[r * n + q] -= f * a[col * n + q];
      rhs[r] -= f * rhs[col];
    }
  }
  for (int r = n - 1; r >= 0; r--) {
    double s = rhs[r];
    for (int q = r + 1; q < n; q++)
      s -= a[r * n + q] * rhs[q];
    rhs[r] = s / a[r * n + r];
  }
  if (det) *det = d;
  return 1;
}

static int solve_small(double *a, double *rhs, int n) { return solve_small_det(a, rhs, n, NULL); }

/* sin t / t, (1 - cos t) / t^2 and (t - sin t) / t^3 of t^2, with their series below t = 0.05, and alpha' / t and
 * beta' / t for the last two. */
static void joint_coefficients(double t2, double *alpha, double *beta, double *dalpha, double *dbeta)
{
  if (t2 < 0.0025) {
    *alpha = 0.5 - t2 * (1.0 / 24.0 - t2 * (1.0 / 720.0 - t2 / 40320.0));
    *beta = 1.0 / 6.0 - t2 * (1.0 / 120.0 - t2 * (1.0 / 5040.0 - t2 / 362880.0));
    *dalpha = -1.0 / 12.0 + t2 * (1.0 / 180.0 - t2 * (1.0 / 6720.0 - t2 / 453600.0));
    *dbeta = -1.0 / 60.0 + t2 * (1.0 / 1260.0 - t2 * (1.0 / 60480.0 - t2 / 4989600.0));
    return;
  }
  const double t = sqrt(t2), s = sin(t), c1 = 2.0 * sin(0.5 * t) * sin(0.5 * t); /* 1 - cos t */
  *alpha = c1 / t2;
  *beta = (t - s) / (t2 * t);
  *dalpha = (t * s - 2.0 * c1) / (t2 * t2);
  *dbeta = c1 / (t2 * t2) - 3.0 * (t - s) / (t2 * t2 * t);
}

/* Solve C k = J_r(k) m for k, C = diag(cx, cb, cb), starting from *k (in place). J_r(k) m = m - alpha k x m +
 * beta k x (k x m). Returns 0, or 1 when Newton does not settle. */
static int joint_solve(double cx, double cb, const double m[3], double k[3])
{
  for (int it = 0; it < 12; it++) {
    const double t2 = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
    double a, b, da, db;
    joint_coefficients(t2, &a, &b, &da, &db);
    double km[3], kkm[3];
    mscr_cross(k, m, km);
    mscr_cross(k, km, kkm);
    const double kdm = k[0] * m[0] + k[1] * m[1] + k[2] * m[2];
    double h[3], jac[9];
    const double c[3] = {cx, cb, cb};
    for (int r = 0; r < 3; r++)
      h[r] = c[r] * k[r] - (m[r] - a * km[r] + b * kkm[r]);
    /* d(J_r m)/dk = a [m] - (k x m) (a'/t) k^T + b (k m^T + (k . m) I - 2 m k^T) + (k x (k x m)) (b'/t) k^T. */
    double hm[9];
    mscr_hat(m, hm);
    for (int r = 0; r < 3; r++)
      for (int q = 0; q < 3; q++) {
        const double d = a * hm[3 * r + q] - km[r] * da * k[q] +
                         b * (k[r] * m[q] + (r == q ? kdm : 0.0) - 2.0 * m[r] * k[q]) + kkm[r] * db * k[q];
        jac[3 * r + q] = (r == q ? c[r] : 0.0) - d;
      }
    double dk[3] = {h[0], h[1], h[2]};
    if (!solve_small(jac, dk, 3)) return 1;
    double size = 0.0, step = 0.0;
    for (int r = 0; r < 3; r++) {
      k[r] -= dk[r];
      size += k[r] * k[r];
      step += dk[r] * dk[r];
    }
    /* Quadratic convergence: after a step below 3e-14 of k, the next would be at rounding. */
    if (step <= 1e-27 * size || step == 0.0) return 0;
  }
  return 1;
}

/* The problem being shot: the rod, the field, and what the tip must satisfy. */
typedef struct {
  const mscr_rod *rod;
  blend *field;
  int pinned;
  double target[3];    /* the pin */
  double moment_scale; /* [N m] EI / L of the stiffest joint: a moment that bends the rod by a radian */
  double force_scale;  /* [N] moment_scale / L */
  double length;       /* [m] of the whole rod */
} problem;

/* The sweep from the clamp for z = (S_0, N_0): rotations into rot (9 n), element ends into pts (3 (n + 1): p_0, then
 * the end of each element), joint rotation vectors into joint (read as the first guesses, written back) and the
 * scaled residual (6). Returns 0, 1 when the field is undefined at an element or a joint does not settle. */
static int sweep(const problem *pb, const double z[6], double *rot, double *pts, double *joint, double r[6],
                 double tip_force[3])
{
  const mscr_rod *rod = pb->rod;
  const size_t n = rod->n_elements;
  double s[3] = {z[0], z[1], z[2]}, nf[3] = {z[3], z[4], z[5]};
  double p[3] = {rod->offset, 0.0, 0.0};
  static const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double *prev = identity;
  memcpy(pts, p, sizeof p);
  for (size_t i = 0; i < n; i++) {
    double *ri = rot + 9 * i, *k = joint + 3 * i;
    const double len = mscr_rod_element_length(rod, i);
    if (rod->rigid[i]) {
      memcpy(ri, prev, 9 * sizeof *ri);
      k[0] = k[1] = k[2] = 0.0;
    } else {
      /* m = R_{i-1}^T S. */
      const double m[3] = {prev[0] * s[0] + prev[3] * s[1] + prev[6] * s[2],
                           prev[1] * s[0] + prev[4] * s[1] + prev[7] * s[2],
                           prev[2] * s[0] + prev[5] * s[1] + prev[8] * s[2]};
      const double cb = rod->bending[i] / len, cx = (2.0 / 3.0) * cb;
      if (!(k[0] == k[0])) k[0] = k[1] = k[2] = 0.0;
      if (joint_solve(cx, cb, m, k) != 0) return 1;
      double e[9];
      mscr_rot_exp(k, e);
      mscr_mat3_mul(prev, e, ri);
    }
    const double t[3] = {ri[0], ri[3], ri[6]};
    const double x[3] = {p[0] + 0.5 * len * t[0], p[1] + 0.5 * len * t[1], p[2] + 0.5 * len * t[2]};
    const double am = rod->moment[i] * rod->ds;
    double pn[3] = {p[0] + len * t[0], p[1] + len * t[1], p[2] + len * t[2]};
    if (am != 0.0) {
      double b[3], g[9];
      if (blend_eval(pb->field, x, b, g) != 0) return 1;
      double tau[3], f[3], arm[3], c1[3], c2[3];
      mscr_cross(t, b, tau);
      for (int a = 0; a < 3; a++)
        f[a] = am * (g[a] * t[0] + g[3 + a] * t[1] + g[6 + a] * t[2]);
      for (int a = 0; a < 3; a++) {
        tau[a] *= am;
        nf[a] -= f[a];
        arm[a] = 0.5 * len * t[a];
      }
      mscr_cross(arm, f, c1);
      const double step[3] = {len * t[0], len * t[1], len * t[2]};
      mscr_cross(step, nf, c2);
      for (int a = 0; a < 3; a++)
        s[a] -= tau[a] + c1[a] + c2[a];
    } else {
      const double step[3] = {len * t[0], len * t[1], len * t[2]};
      double c2[3];
      mscr_cross(step, nf, c2);
      for (int a = 0; a < 3; a++)
        s[a] -= c2[a];
    }
    memcpy(p, pn, sizeof p);
    memcpy(pts + 3 * (i + 1), p, sizeof p);
    prev = ri;
  }
  for (int a = 0; a < 3; a++) {
    r[a] = s[a] / pb->moment_scale;
    r[3 + a] = pb->pinned ? (p[a] - pb->target[a]) / pb->length : nf[a] / pb->force_scale;
    if (!isfinite(r[a]) || !isfinite(r[3 + a])) return 1;
  }
  if (tip_force) memcpy(tip_force, nf, 3 * sizeof *tip_force);
  return 0;
}

static double norm6(const double r[6])
{
  double m = 0.0;
  for (int a = 0; a < 6; a++)
    m = fmax(m, fabs(r[a]));
  return m;
}

/* Newton on z with a forward-difference Jacobian and a backtracking line search. Returns 0 when converged (the sweep
 * of the answer left in w), 1 otherwise; *iterations counts the Newton steps and *det (may be NULL) receives the
 * determinant of the last Jacobian, NaN when none was needed. jac0 (may be NULL): the Jacobian of the first step, one
 * the caller has (the start's, for a step from it: a chord step, which saves the six sweeps of a fresh one). */
static int newton(const problem *pb, double z[6], const mscr_params *p, mscr_rod3_work *w, unsigned *iterations,
                  double *det, const double *jac0)
{
  if (det) *det = NAN;
  const size_t n = pb->rod->n_elements;
  const double scale[6] = {pb->moment_scale, pb->moment_scale, pb->moment_scale,
                           pb->force_scale,  pb->force_scale,  pb->force_scale};
  double r[6];
  if (sweep(pb, z, w->rot, w->pts, w->joint, r, NULL) != 0) return 1;
  double res = norm6(r);
  /* Chord steps with jac0 while they contract tenfold a step; they converge only linearly, so a chord answer goes on
   * to a thousandth of the tolerance (a sweep a step), where a Newton answer stops at the tolerance. */
  int chord = jac0 != NULL, chord_last = 0;
  for (unsigned it = 0; it < p->newton_max_iter; it++) {
    if (res <= p->newton_tol && !(chord_last && res > 1e-3 * p->newton_tol)) return 0;
    const int use_chord = chord;
    double jac[36], dz[6], d = NAN;
    if (use_chord) memcpy(jac, jac0, sizeof jac);
    for (int j = 0; j < 6 && !use_chord; j++) {
      double zj[6], rj[6];
      memcpy(zj, z, sizeof zj);
      const double h = 1e-7 * (scale[j] + fabs(z[j]));
      zj[j] += h;
      memcpy(w->joint_trial, w->joint, 3 * n * sizeof *w->joint);
      if (sweep(pb, zj, w->prev_rot, w->pts_trial, w->joint_trial, rj, NULL) != 0) return 1;
      for (int a = 0; a < 6; a++)
        jac[6 * a + j] = (rj[a] - r[a]) / (zj[j] - z[j]);
    }
    for (int a = 0; a < 6; a++)
      dz[a] = -r[a];
    if (!solve_small_det(jac, dz, 6, &d)) return 1;
    if (!use_chord && det) *det = d;
    (*iterations)++;
    double lambda = 1.0;
    int accepted = 0;
    const double before = res;
    for (int ls = 0; ls < 8; ls++) {
      double zt[6], rt[6];
      for (int a = 0; a < 6; a++)
        zt[a] = z[a] + lambda * dz[a];
      memcpy(w->joint_trial, w->joint, 3 * n * sizeof *w->joint);
      if (sweep(pb, zt, w->rot, w->pts, w->joint_trial, rt, NULL) == 0 && norm6(rt) < res) {
        memcpy(z, zt, sizeof zt);
        memcpy(r, rt, sizeof rt);
        memcpy(w->joint, w->joint_trial, 3 * n * sizeof *w->joint);
        res = norm6(rt);
        accepted = 1;
        break;
      }
      if (use_chord) break; /* a chord step that does not help: Newton's from here */
      lambda *= 0.5;
    }
    chord_last = use_chord && accepted;
    if (use_chord && (!accepted || res > 0.1 * before)) chord = 0;
    if (!accepted && use_chord) {
      /* The sweep of z again, for Newton's step from it. */
      if (sweep(pb, z, w->rot, w->pts, w->joint, r, NULL) != 0) return 1;
      continue;
    }
    if (!accepted) {
      /* Rounding: the residual no longer falls. Accept when it is already within a hundred times the tolerance. */
      if (sweep(pb, z, w->rot, w->pts, w->joint, r, NULL) != 0) return 1;
      return res <= 100.0 * p->newton_tol ? 0 : 1;
    }
  }
  if (sweep(pb, z, w->rot, w->pts, w->joint, r, NULL) != 0) return 1;
  return norm6(r) <= p->newton_tol ? 0 : 1;
}

/* The shooting's Jacobian at z (forward differences) into jac, and the sign of its determinant, 0 when it is singular
 * or a sweep fails: the reference against which the continuation watches for folds. Leaves w->joint as it found it. */
static int jacobian_at(const problem *pb, const double z[6], mscr_rod3_work *w, double jac[36])
{
  const size_t n = pb->rod->n_elements;
  const double scale[6] = {pb->moment_scale, pb->moment_scale, pb->moment_scale,
                           pb->force_scale,  pb->force_scale,  pb->force_scale};
  double r[6], lu[36], rhs[6] = {0, 0, 0, 0, 0, 0}, det = 0.0;
  memcpy(w->joint_trial, w->joint, 3 * n * sizeof *w->joint);
  if (sweep(pb, z, w->prev_rot, w->pts_trial, w->joint_trial, r, NULL) != 0) return 0;
  for (int j = 0; j < 6; j++) {
    double zj[6], rj[6];
    memcpy(zj, z, sizeof zj);
    zj[j] += 1e-7 * (scale[j] + fabs(z[j]));
    memcpy(w->joint_trial, w->joint, 3 * n * sizeof *w->joint);
    if (sweep(pb, zj, w->prev_rot, w->pts_trial, w->joint_trial, rj, NULL) != 0) return 0;
    for (int a = 0; a < 6; a++)
      jac[6 * a + j] = (rj[a] - r[a]) / (zj[j] - z[j]);
  }
  memcpy(lu, jac, sizeof lu);
  if (!solve_small_det(lu, rhs, 6, &det) || !isfinite(det) || det == 0.0) return 0;
  return det > 0.0 ? 1 : -1;
}

/* The largest rotation angle between the element orientations a and b. */
static double largest_turn(const double *a, const double *b, size_t n)
{
  double worst = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double *x = a + 9 * i, *y = b + 9 * i;
    /* cos of the angle of x^T y: (tr(x^T y) - 1) / 2. */
    double tr = 0.0;
    for (int q = 0; q < 9; q++)
      tr += x[q] * y[q];
    const double c = fmin(1.0, fmax(-1.0, 0.5 * (tr - 1.0)));
    /* acos loses accuracy near 1, but only large turns matter here. */
    worst = fmax(worst, acos(c));
  }
  return worst;
}

/* (S_0, N_0) of a state in the field: the moments and forces of its loads, summed from the tip. */
static int unknowns_of(const problem *pb, const mscr_state3 *st, const double tip_force[3], double z[6])
{
  const mscr_rod *rod = pb->rod;
  const size_t n = rod->n_elements, j0 = rod->offset > 0.0 ? 1 : 0;
  const double *p0 = st->point + 3 * j0;
  double s[3] = {0, 0, 0}, nf[3];
  memcpy(nf, tip_force, sizeof nf);
  /* S_0 = sum_i tau_i + (x_i - p_0) x f_i + (tip - p_0) x F. */
  const double *tip = st->point + 3 * (j0 + n);
  double arm[3] = {tip[0] - p0[0], tip[1] - p0[1], tip[2] - p0[2]}, c[3];
  mscr_cross(arm, nf, c);
  memcpy(s, c, sizeof s);
  for (size_t i = 0; i < n; i++) {
    const double am = rod->moment[i] * rod->ds;
    if (am == 0.0) continue;
    const double *ri = st->rotation + 9 * i, *a = st->point + 3 * (j0 + i);
    const double len = mscr_rod_element_length(rod, i);
    const double t[3] = {ri[0], ri[3], ri[6]};
    const double x[3] = {a[0] + 0.5 * len * t[0], a[1] + 0.5 * len * t[1], a[2] + 0.5 * len * t[2]};
    double b[3], g[9], tau[3], f[3];
    if (blend_eval(pb->field, x, b, g) != 0) return 1;
    mscr_cross(t, b, tau);
    for (int q = 0; q < 3; q++)
      f[q] = am * (g[q] * t[0] + g[3 + q] * t[1] + g[6 + q] * t[2]);
    const double xa[3] = {x[0] - p0[0], x[1] - p0[1], x[2] - p0[2]};
    mscr_cross(xa, f, c);
    for (int q = 0; q < 3; q++) {
      s[q] += am * tau[q] + c[q];
      nf[q] += f[q];
    }
  }
  memcpy(z, s, 3 * sizeof *z);
  memcpy(z + 3, nf, 3 * sizeof *z);
  return 0;
}

/* The joints' rotation vectors of a state, the sweep's first guesses. */
static void joints_of(const mscr_rod *rod, const mscr_state3 *st, double *joint)
{
  static const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double *prev = identity;
  for (size_t i = 0; i < rod->n_elements; i++) {
    const double *ri = st->rotation + 9 * i;
    double q[9];
    /* prev^T ri */
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        q[3 * a + b] = prev[a] * ri[b] + prev[3 + a] * ri[3 + b] + prev[6 + a] * ri[6 + b];
    mscr_rot_log(q, joint + 3 * i);
    prev = ri;
  }
}

/* Write the sweep in w (its rotations, points and unknowns) into the state. */
static void store(const problem *pb, const double z[6], const double *rot, const double *pts, double s_reached,
                  mscr_state3 *out)
{
  const mscr_rod *rod = pb->rod;
  const size_t n = rod->n_elements, j0 = rod->offset > 0.0 ? 1 : 0;
  memcpy(out->rotation, rot, 9 * n * sizeof *rot);
  out->point[0] = out->point[1] = out->point[2] = 0.0;
  memcpy(out->point + 3 * j0, pts, 3 * (n + 1) * sizeof *pts);
  memcpy(out->tip, pts + 3 * n, sizeof out->tip);
  const double *last = rot + 9 * (n - 1);
  out->tip_tangent[0] = last[0];
  out->tip_tangent[1] = last[3];
  out->tip_tangent[2] = last[6];
  memcpy(out->clamp_moment, z, sizeof out->clamp_moment);
  memcpy(out->clamp_force, z + 3, sizeof out->clamp_force);
  out->scale = s_reached;
  out->pinned = pb->pinned;
}

static mscr_status check_sizes(const mscr_rod *rod, const mscr_field3 *f, const mscr_state3 *from,
                               const mscr_rod3_work *w, const mscr_state3 *out, const mscr_params *p, char *why,
                               size_t why_size)
{
  if (!rod || !f || !f->eval || !w || !out || !p)
    return mscr_why(MSCR_EINVAL, why, why_size, "a rod, a field, a work and a state are required");
  const size_t n = rod->n_elements, points = mscr_space_centerline_points(rod);
  if (w->n < n) return mscr_why(MSCR_EINVAL, why, why_size, "the work serves %zu elements, the rod has %zu", w->n, n);
  if (out->n_elements != n || out->n_points != points || (from && (from->n_elements != n || from->n_points != points)))
    return mscr_why(MSCR_EINVAL, why, why_size, "a state's size differs from the rod's (%zu elements, %zu points)", n,
                    points);
  return mscr_params_check(p, why, why_size);
}

static mscr_status solve(const mscr_rod *rod, const mscr_field3 *f, const mscr_state3 *from,
                         const mscr_field3 *from_field, int pinned, const mscr_params *p, mscr_rod3_work *w,
                         mscr_state3 *out, char *why, size_t why_size)
{
  const size_t n = rod->n_elements;
  blend field = {f, from ? (from_field ? from_field : f) : NULL, 0.0, {0, 0, 0}, 0};
  problem pb = {rod, &field, pinned, {0, 0, 0}, 0.0, 0.0, 0.0};
  double stiff = 0.0;
  for (size_t i = 0; i < n; i++)
    if (isfinite(rod->bending[i])) stiff = fmax(stiff, rod->bending[i]);
  pb.length = mscr_rod_unloaded_tip(rod);
  if (!(stiff > 0.0)) stiff = 1.0;
  pb.moment_scale = stiff / pb.length;
  pb.force_scale = pb.moment_scale / pb.length;

  /* Until the first equilibrium is stored, out holds the start: from (at scale 0 of the continuation) or the straight
   * rod, so that a refusal below leaves the last equilibrium reached there. */
  if (from && from != out) mscr_state3_copy(out, from);
  if (!from) mscr_state3_straight(rod, out);
  out->scale = 0.0;
  /* The start: (s, z) and the joints' guesses. */
  double z[6] = {0, 0, 0, 0, 0, 0};
  unsigned iterations = from ? from->iterations : 0, steps = from ? from->steps : 0;
  if (from) {
    const double *tf = from->pinned ? from->force : (const double[3]){0, 0, 0};
    field.s = 0.0;
    if (unknowns_of(&pb, from, tf, z) != 0)
      return mscr_why(MSCR_EFIELD, why, why_size, "the field is not defined at (%g, %g, %g) m of the clamp's frame",
                      field.bad[0], field.bad[1], field.bad[2]);
    joints_of(rod, from, w->joint);
    if (pinned) {
      const size_t j0 = rod->offset > 0.0 ? 1 : 0;
      memcpy(pb.target, from->point + 3 * (j0 + n), sizeof pb.target);
    }
  } else {
    for (size_t i = 0; i < 3 * n; i++)
      w->joint[i] = 0.0;
    if (pinned) return mscr_why(MSCR_EINVAL, why, why_size, "step 2 starts from a state");
  }
  /* The field's change over the continuation, at the clamp, sets the steps. */
  double change;
  {
    double b1[3], g1[9], b0[3] = {0, 0, 0}, g0[9];
    const double x0[3] = {rod->offset, 0.0, 0.0};
    if (f->eval(f->context, x0, b1, g1) != 0 || (field.from && field.from->eval(field.from->context, x0, b0, g0) != 0))
      return mscr_why(MSCR_EFIELD, why, why_size, "the field is not defined at the clamp (%g, 0, 0) m", x0[0]);
    change =
        sqrt((b1[0] - b0[0]) * (b1[0] - b0[0]) + (b1[1] - b0[1]) * (b1[1] - b0[1]) + (b1[2] - b0[2]) * (b1[2] - b0[2]));
    if (!isfinite(change))
      return mscr_why(MSCR_EFIELD, why, why_size, "the field is not finite at the clamp (%g, 0, 0) m", x0[0]);
  }
  double ds_max = change > 0.0 ? fmin(1.0, p->step_max / change) : 1.0;
  double ds = change > 0.0 ? fmin(ds_max, p->step_initial / change) : 1.0;
  /* The smallest step: step_min of the field's change, but no finer than 1e-7 of the whole continuation, which
   * places a fold to 1e-7 of the field and bounds the work of a continuation that cannot go on. */
  const double ds_min = change > 0.0 ? fmin(0.5, fmax(1e-7, p->step_min / change)) : 1e-7;
  double s = 0.0, s_prev = 0.0, z_prev[6];
  memcpy(z_prev, z, sizeof z);
  int have_prev = 0;
  /* The accepted state: its rotations in out (the first sweep at s = 0 fills it). */
  {
    field.s = 0.0;
    double r[6];
    if (from) {
      if (newton(&pb, z, p, w, &iterations, NULL, NULL) != 0) {
        /* From a state that is not quite an equilibrium of its own field: the solve starts there anyway. */
        if (sweep(&pb, z, w->rot, w->pts, w->joint, r, NULL) != 0)
          return mscr_why(MSCR_EFIELD, why, why_size, "the field is not defined at (%g, %g, %g) m of the clamp's frame",
                          field.bad[0], field.bad[1], field.bad[2]);
      }
    } else if (sweep(&pb, z, w->rot, w->pts, w->joint, r, NULL) != 0) {
      return mscr_why(MSCR_EFIELD, why, why_size, "the field is not defined at (%g, %g, %g) m of the clamp's frame",
                      field.bad[0], field.bad[1], field.bad[2]);
    }
    store(&pb, z, w->rot, w->pts, 0.0, out);
  }
  double *joint_saved = w->joint_saved;
  memcpy(joint_saved, w->joint, 3 * n * sizeof *joint_saved);
  unsigned tries = 0;
  /* The reference sign. From the unloaded rod in step 1 it is +1: there the tip's moment is S_0 - (p_n - p_0) x N_0
   * and its force N_0, a block-triangular map with identity blocks. Otherwise the start's Jacobian, which also serves
   * Newton's first step. */
  double jac0[36];
  int det_sign = 1, have_jac0 = 0, folded = 0;
  if (from || pinned) {
    det_sign = jacobian_at(&pb, z, w, jac0);
    /* Not in step 2: its contact force is sensitive enough that the chord's path to the tolerance shows in it, at
     * 2e-9 of it, against 4e-10 by Newton's. */
    have_jac0 = det_sign != 0 && !pinned;
  }
  while (s < 1.0) {
    if (++tries > p->continuation_max_steps) break;
    const double s_next = fmin(1.0, s + ds);
    double zt[6];
    /* Secant predictor from the last two accepted states. */
    for (int a = 0; a < 6; a++)
      zt[a] = have_prev && s > s_prev ? z[a] + (z[a] - z_prev[a]) * (s_next - s) / (s - s_prev) : z[a];
    field.s = s_next;
    memcpy(w->joint, joint_saved, 3 * n * sizeof *w->joint);
    unsigned it = 0;
    double det = NAN;
    int ok = newton(&pb, zt, p, w, &it, &det, have_jac0 ? jac0 : NULL) == 0;
    have_jac0 = 0;
    iterations += it;
    if (ok && largest_turn(out->rotation, w->rot, n) > p->angle_step_max) ok = 0;
    /* A fold of the branch makes the shooting's Jacobian singular: its determinant changes sign across it. A step
     * that crosses one has landed on another branch (Newton from the predictor can converge there): refused, so that
     * the steps shrink onto the fold. */
    const int turned = ok && det_sign != 0 && isfinite(det) && det != 0.0 && (det > 0.0 ? 1 : -1) != det_sign;
    if (turned) {
      ok = 0;
      folded = 1;
    }
    if (!ok) {
      ds *= 0.5;
      if (ds < ds_min) break;
      continue;
    }
    if (isfinite(det) && det != 0.0) det_sign = det > 0.0 ? 1 : -1;
    folded = 0;
    memcpy(z_prev, z, sizeof z);
    s_prev = s;
    have_prev = 1;
    memcpy(z, zt, sizeof z);
    s = s_next;
    steps++;
    store(&pb, z, w->rot, w->pts, s, out);
    memcpy(joint_saved, w->joint, 3 * n * sizeof *joint_saved);
    if (it <= 3) ds = fmin(ds_max, 2.0 * ds);
  }
  out->iterations = iterations;
  out->steps = steps;
  if (pinned) {
    double r[6], tf[3];
    field.s = out->scale;
    memcpy(w->joint, joint_saved, 3 * n * sizeof *w->joint);
    if (sweep(&pb, z, w->rot, w->pts, w->joint, r, tf) == 0) memcpy(out->force, tf, sizeof out->force);
  } else {
    out->force[0] = out->force[1] = out->force[2] = 0.0;
  }
  out->stable = -1;
  out->min_eigen = NAN;
  if (s < 1.0) {
    if (field.undefined)
      return mscr_why(MSCR_EFIELD, why, why_size,
                      "the field is not defined at (%g, %g, %g) m of the clamp's frame, where the rod went at %.3g of "
                      "the field",
                      field.bad[0], field.bad[1], field.bad[2], out->scale);
    if (folded)
      return mscr_why(MSCR_EFOLD, why, why_size,
                      "the branch folds at %.6g of the field: the rod snaps there, and the state before the fold is "
                      "the answer",
                      out->scale);
    return mscr_why(MSCR_EMAXITER, why, why_size, "the continuation stopped at %.3g of the field", out->scale);
  }
  if (p->check_out_of_plane) {
    double lo = NAN;
    out->stable = mscr_rod3_stability(rod, f, out, w, &lo);
    out->min_eigen = lo;
    if (out->stable < 0)
      return mscr_why(MSCR_EFIELD, why, why_size,
                      "the field is not defined near the rod, where its stability is "
                      "judged");
  }
  return MSCR_OK;
}

mscr_status mscr_rod3_solve(const mscr_rod *rod, const mscr_field3 *f, const mscr_state3 *from,
                            const mscr_field3 *from_field, const mscr_params *p, mscr_rod3_work *w, mscr_state3 *out,
                            char *why, size_t why_size)
{
  const mscr_status st = check_sizes(rod, f, from, w, out, p, why, why_size);
  if (st != MSCR_OK) return st;
  if (from && from->pinned)
    return mscr_why(MSCR_EINVAL, why, why_size, "step 1 starts from a free tip, not a pinned state");
  return solve(rod, f, from, from_field, 0, p, w, out, why, why_size);
}

mscr_status mscr_rod3_contact(const mscr_rod *rod, const mscr_field3 *f, const mscr_state3 *from,
                              const mscr_field3 *from_field, const mscr_params *p, mscr_rod3_work *w, mscr_state3 *out,
                              char *why, size_t why_size)
{
  const mscr_status st = check_sizes(rod, f, from, w, out, p, why, why_size);
  if (st != MSCR_OK) return st;
  if (!from) return mscr_why(MSCR_EINVAL, why, why_size, "step 2 starts from a state, whose tip it pins");
  return solve(rod, f, from, from_field, 1, p, w, out, why, why_size);
}
