/* The full Hessian of the 3-D rod's energy and the stability verdict (mscr_rod3.h; the chart in hessian.h).
 *
 * The joint between elements i - 1 and i: Q = R_{i-1}^T R_i becomes exp(-[a]) Q exp([b]) under the perturbations a
 * (of element i - 1's link) and b (of element i's), whose first and second derivatives in (a, b) are linear in the
 * generators [e_k]. Its energy is a function of two quantities linear in Q's entries, c = (tr Q - 1) / 2 = cos theta
 * and v_x = (Q_32 - Q_23) / 2 = sin theta times the axis' x:
 *     E_J = (EI / 2 l) h(c) + ((GJ - EI) / 2 l) phi(c) v_x^2,   h = theta^2,   phi = (theta / sin theta)^2,
 * both smooth in c at theta = 0 (series below 0.05 rad), so that its second derivative follows by the chain rule
 * without expanding the logarithm.
 *
 * The loads, as functions of the tangents t_j = R_j exp([w_j]) e_x (x_i and p_tip are linear in them): their gradient
 * in t_j is -g_j, g_j = AM_j ds B(x_j) + l_j (f_j / 2 + N_{j+1}) with f_i = AM_i ds G(x_i)^T t_i the magnetic force
 * and N_{j+1} = sum_{i > j} f_i + F what the elements beyond j pull with (F on a pinned tip), which meets the second
 * derivative of t_j, R_j [w]^2 e_x; their second derivative in the t's (the field's change along the rod, zero in a
 * uniform field) meets dt_j = T_j w_j, T_j = -R_j [e_x]. For j < k the block of links j and k is -l_j T_j^T W_k with
 * W_k = (AM_k ds G_k^T + l_k S_{k+1} + (l_k / 2) AM_k ds H_k) T_k, S_{k+1} = sum_{i > k} AM_i ds H_i and H_i the
 * Hessian of t_i . B(x): one 3 x 3 product per pair, O(n^2) in all. */
#include "rod3_hessian.h"

#include <math.h>
#include <string.h>

/* The verdict's tolerances. The rotation about the clamp's axis, m_j = R_j^T e_x - e_x per link, is taken as an exact
 * symmetry when its largest component exceeds MODE_MIN (the straight rod has none) and |H m| is within MODE_TOL of
 * the largest diagonal entry of H times |m| (the neutral states of the tests measure at most 1.6e-12, the others at
 * least 2e-4; the window it leaves past the axis, where a state about to swing round it is still called stable, is
 * some 1e-7 rad of the field's direction). A constraint whose part beyond the
 * previous ones is below RANK_TOL of its size is dependent on them (the straight pinned rod cannot move its tip along
 * the axis to first order). */
#define MODE_MIN 1e-8
#define MODE_TOL 1e-10
#define RANK_TOL 1e-12

size_t mscr_rod3_links(const mscr_rod *rod, long *link)
{
  long cur = -1;
  for (size_t i = 0; i < rod->n_elements; i++) {
    if (!rod->rigid[i]) cur++;
    link[i] = cur;
  }
  return (size_t)(cur + 1);
}

/* Functions of the joint's angle theta, as functions of c = cos theta: gam = theta / sin theta, h'' (h' = -2 gam)
 * and the first two derivatives of gam. Their series below 0.05 rad, where the closed forms lose digits to
 * cancellation and the next terms are below 1e-16. */
typedef struct {
  double gam, hpp, g1, g2;
} joint_angle;

static joint_angle joint_angle_of(double theta)
{
  joint_angle j;
  const double t = theta * theta;
  if (t < 0.0025) {
    j.gam = 1.0 + t * (1.0 / 6.0 + t * (7.0 / 360.0 + t * (31.0 / 15120.0 + t * 127.0 / 604800.0)));
    j.hpp = 2.0 / 3.0 + t * (4.0 / 15.0 + t * (4.0 / 63.0 + t * (8.0 / 675.0 + t * 4.0 / 2079.0)));
    j.g1 = -0.5 * j.hpp;
    j.g2 = 4.0 / 15.0 + t * (6.0 / 35.0 + t * (13.0 / 210.0 + t * (1153.0 / 69300.0 + t * 187619.0 / 50450400.0)));
    return j;
  }
  const double s = sin(theta), c = cos(theta), d = s - theta * c, s3 = s * s * s;
  j.gam = theta / s;
  j.hpp = 2.0 * d / s3;
  j.g1 = -d / s3;
  j.g2 = (theta * s * s - 3.0 * c * d) / (s3 * s * s);
  return j;
}

/* c and v_x of a 3 x 3 matrix (the linear functionals above, without the constant). */
static double lin_c(const double m[9]) { return 0.5 * (m[0] + m[4] + m[8]); }
static double lin_v(const double m[9]) { return 0.5 * (m[7] - m[5]); }

/* The joint's Hessian in (a, b) (6 x 6, a first), Q = R_{i-1}^T R_i. */
static void joint_hessian(const double q[9], double ei, double len, double out[6][6])
{
  const double gj = (2.0 / 3.0) * ei;
  const double v[3] = {0.5 * (q[7] - q[5]), 0.5 * (q[2] - q[6]), 0.5 * (q[3] - q[1])};
  const double c = 0.5 * (q[0] + q[4] + q[8] - 1.0);
  const double theta = atan2(sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), c);
  const joint_angle ja = joint_angle_of(theta);
  const double phi = ja.gam * ja.gam, phi1 = 2.0 * ja.gam * ja.g1, phi2 = 2.0 * (ja.g1 * ja.g1 + ja.gam * ja.g2);
  const double bend = ei / (2.0 * len), twist = (gj - ei) / (2.0 * len), vx = v[0];
  const double fc = -2.0 * bend * ja.gam + twist * phi1 * vx * vx, fv = 2.0 * twist * phi * vx;
  const double fcc = bend * ja.hpp + twist * phi2 * vx * vx, fcv = 2.0 * twist * phi1 * vx, fvv = 2.0 * twist * phi;
  /* The generators and the first derivatives of Q: -[e_k] Q for a, Q [e_k] for b. */
  double gen[3][9], dq[6][9], dc[6], dv[6];
  for (int k = 0; k < 3; k++) {
    const double e[3] = {k == 0, k == 1, k == 2};
    mscr_hat(e, gen[k]);
    mscr_mat3_mul(gen[k], q, dq[k]);
    for (int m = 0; m < 9; m++)
      dq[k][m] = -dq[k][m];
    mscr_mat3_mul(q, gen[k], dq[3 + k]);
  }
  for (int p = 0; p < 6; p++) {
    dc[p] = lin_c(dq[p]);
    dv[p] = lin_v(dq[p]);
  }
  for (int p = 0; p < 6; p++)
    for (int r = p; r < 6; r++) {
      /* The second derivative of Q: ([e_p][e_r] + [e_r][e_p]) Q / 2 for two a's, Q ([e_p][e_r] + [e_r][e_p]) / 2 for
       * two b's, -[e_p] Q [e_r] for a and b. */
      double d2[9], m1[9], m2[9];
      if (r < 3 || p >= 3) {
        const double *gp = gen[p % 3], *gr = gen[r % 3];
        double s[9];
        mscr_mat3_mul(gp, gr, m1);
        mscr_mat3_mul(gr, gp, m2);
        for (int m = 0; m < 9; m++)
          s[m] = 0.5 * (m1[m] + m2[m]);
        if (r < 3)
          mscr_mat3_mul(s, q, d2);
        else
          mscr_mat3_mul(q, s, d2);
      } else {
        mscr_mat3_mul(gen[p], q, m1);
        mscr_mat3_mul(m1, gen[r - 3], d2);
        for (int m = 0; m < 9; m++)
          d2[m] = -d2[m];
      }
      const double h = fc * lin_c(d2) + fv * lin_v(d2) + fcc * dc[p] * dc[r] + fcv * (dc[p] * dv[r] + dv[p] * dc[r]) +
                       fvv * dv[p] * dv[r];
      out[p][r] = out[r][p] = h;
    }
}

/* T = -R [e_x]: columns 0, -R e_z, R e_y. */
static void tangent_map(const double r[9], double t[9])
{
  for (int a = 0; a < 3; a++) {
    t[3 * a] = 0.0;
    t[3 * a + 1] = -r[3 * a + 2];
    t[3 * a + 2] = r[3 * a + 1];
  }
}

/* out += scale a^T m b for 3 x 3 matrices. */
static void add_atmb(const double a[9], const double m[9], const double b[9], double scale, double out[9])
{
  double mb[9];
  mscr_mat3_mul(m, b, mb);
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++)
      out[3 * r + c] += scale * (a[r] * mb[c] + a[3 + r] * mb[3 + c] + a[6 + r] * mb[6 + c]);
}

/* h[link a block] (+)= block, and its transpose into (b, a) when a != b. */
static void add_block(double *h, size_t ld, long a, long b, const double block[9])
{
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++) {
      h[(3 * (size_t)a + r) * ld + 3 * (size_t)b + c] += block[3 * r + c];
      if (a != b) h[(3 * (size_t)b + c) * ld + 3 * (size_t)a + r] += block[3 * r + c];
    }
}

long mscr_rod3_hessian(const mscr_rod *rod, const mscr_field3 *f, const mscr_state3 *s, double *hessian,
                       double *scratch)
{
  static const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const size_t k = rod->n_elements;
  double *fb = scratch, *fg = fb + 3 * k, *fh = fg + 9 * k, *force = fh + 9 * k, *wk = force + 3 * k;
  double *linkd = wk + 9 * k;
  size_t n = 0;
  double length = 0.0;
  for (size_t i = 0; i < k; i++) {
    if (!rod->rigid[i]) n++;
    linkd[i] = (double)n - 1.0;
    length += mscr_rod_element_length(rod, i);
  }
  const size_t ld = 3 * n;
  memset(hessian, 0, ld * ld * sizeof *hessian);
  /* The field at the midpoints, its second derivatives where there is a magnet, and the magnetic forces. */
  const double step = MSCR_ROD3_FIELD_STEP * length;
  double p[3] = {rod->offset, 0.0, 0.0};
  for (size_t i = 0; i < k; i++) {
    const double *r = s->rotation + 9 * i, len = mscr_rod_element_length(rod, i), am = rod->moment[i] * rod->ds;
    const double t[3] = {r[0], r[3], r[6]};
    const double x[3] = {p[0] + 0.5 * len * t[0], p[1] + 0.5 * len * t[1], p[2] + 0.5 * len * t[2]};
    double *b = fb + 3 * i, *g = fg + 9 * i, *hm = fh + 9 * i, *fi = force + 3 * i;
    if (mscr_rod3_field_at(f, x, b, g)) return -1;
    memset(hm, 0, 9 * sizeof *hm);
    if (am != 0.0) {
      for (int c = 0; c < 3; c++) {
        double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]}, bp[3], bm[3], gp[9], gm[9];
        xp[c] += step;
        xm[c] -= step;
        if (mscr_rod3_field_at(f, xp, bp, gp) || mscr_rod3_field_at(f, xm, bm, gm)) return -1;
        /* d/dx_c of sum_r t_r dB_r / dx_a. */
        for (int a = 0; a < 3; a++)
          hm[3 * a + c] = am *
                          (t[0] * (gp[a] - gm[a]) + t[1] * (gp[3 + a] - gm[3 + a]) + t[2] * (gp[6 + a] - gm[6 + a])) /
                          (2.0 * step);
      }
      for (int a = 0; a < 3; a++)
        for (int c = a + 1; c < 3; c++)
          hm[3 * a + c] = hm[3 * c + a] = 0.5 * (hm[3 * a + c] + hm[3 * c + a]);
    }
    for (int a = 0; a < 3; a++)
      fi[a] = am * (g[a] * t[0] + g[3 + a] * t[1] + g[6 + a] * t[2]);
    for (int a = 0; a < 3; a++)
      p[a] += len * t[a];
  }
  /* From the tip: the diagonal blocks of the loads and the W_k. */
  double pull[3] = {0.0, 0.0, 0.0}, suffix[9] = {0.0};
  if (s->pinned) memcpy(pull, s->force, sizeof pull);
  for (size_t i = k; i-- > 0;) {
    const double *r = s->rotation + 9 * i, *b = fb + 3 * i, *g = fg + 9 * i, *hm = fh + 9 * i, *fi = force + 3 * i;
    const double len = mscr_rod_element_length(rod, i), am = rod->moment[i] * rod->ds;
    double tm[9], m[9], *w = wk + 9 * i;
    tangent_map(r, tm);
    /* W_i = (am G^T + l S + (l / 2) am H) T_i. */
    for (int a = 0; a < 3; a++)
      for (int c = 0; c < 3; c++)
        m[3 * a + c] = am * g[3 * c + a] + len * (suffix[3 * a + c] + 0.5 * hm[3 * a + c]);
    mscr_mat3_mul(m, tm, w);
    const long li = (long)linkd[i];
    if (li >= 0) {
      double gv[3], gh[3], block[9] = {0.0};
      for (int a = 0; a < 3; a++)
        gv[a] = am * b[a] + len * (0.5 * fi[a] + pull[a]);
      for (int a = 0; a < 3; a++)
        gh[a] = r[a] * gv[0] + r[3 + a] * gv[1] + r[6 + a] * gv[2];
      /* gh_x I - (gh e_x^T + e_x gh^T) / 2. */
      block[0] = 0.0;
      block[4] = block[8] = gh[0];
      block[1] = block[3] = -0.5 * gh[1];
      block[2] = block[6] = -0.5 * gh[2];
      /* -(am l / 2) T^T (G + G^T) T - l^2 T^T (S + am H / 4) T. */
      for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++)
          m[3 * a + c] =
              0.5 * am * len * (g[3 * a + c] + g[3 * c + a]) + len * len * (suffix[3 * a + c] + 0.25 * hm[3 * a + c]);
      add_atmb(tm, m, tm, -1.0, block);
      add_block(hessian, ld, li, li, block);
    }
    for (int a = 0; a < 3; a++)
      pull[a] += fi[a];
    for (int a = 0; a < 9; a++)
      suffix[a] += hm[a];
  }
  /* The pairs j < i: -l_j T_j^T W_i. */
  for (size_t i = 1; i < k; i++) {
    const long li = (long)linkd[i];
    const double *w = wk + 9 * i;
    if (li < 0) continue;
    int zero = 1;
    for (int a = 0; a < 9; a++)
      zero &= w[a] == 0.0;
    if (zero) continue;
    for (size_t j = 0; j < i; j++) {
      const long lj = (long)linkd[j];
      if (lj < 0) continue;
      const double *r = s->rotation + 9 * j, len = mscr_rod_element_length(rod, j);
      /* T_j^T rows: 0, -(R e_z)^T, (R e_y)^T. */
      double block[9];
      for (int c = 0; c < 3; c++) {
        block[c] = 0.0;
        block[3 + c] = len * (r[2] * w[c] + r[5] * w[3 + c] + r[8] * w[6 + c]);
        block[6 + c] = -len * (r[1] * w[c] + r[4] * w[3 + c] + r[7] * w[6 + c]);
      }
      if (lj == li) {
        /* Both in one link: the pair and its transpose on its diagonal block. */
        double sym[9];
        for (int a = 0; a < 3; a++)
          for (int c = 0; c < 3; c++)
            sym[3 * a + c] = block[3 * a + c] + block[3 * c + a];
        add_block(hessian, ld, li, li, sym);
      } else {
        add_block(hessian, ld, lj, li, block);
      }
    }
  }
  /* The joints. */
  for (size_t i = 0; i < k; i++) {
    if (rod->rigid[i]) continue;
    const double *r = s->rotation + 9 * i, *prev = i > 0 ? r - 9 : identity;
    double q[9], hj[6][6];
    for (int a = 0; a < 3; a++)
      for (int c = 0; c < 3; c++)
        q[3 * a + c] = prev[a] * r[c] + prev[3 + a] * r[3 + c] + prev[6 + a] * r[6 + c];
    joint_hessian(q, rod->bending[i], mscr_rod_element_length(rod, i), hj);
    const long lb = (long)linkd[i], la = i > 0 ? (long)linkd[i - 1] : -1;
    double block[9];
    for (int a = 0; a < 3; a++)
      for (int c = 0; c < 3; c++)
        block[3 * a + c] = hj[3 + a][3 + c];
    add_block(hessian, ld, lb, lb, block);
    if (la >= 0) {
      for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++)
          block[3 * a + c] = hj[a][c];
      add_block(hessian, ld, la, la, block);
      for (int a = 0; a < 3; a++)
        for (int c = 0; c < 3; c++)
          block[3 * a + c] = hj[a][3 + c];
      add_block(hessian, ld, la, lb, block);
    }
  }
  return (long)n;
}

/* v (length m, from its first entry) becomes the Householder vector of x = v: P = I - tau v v^T maps x to
 * alpha e_1. Returns tau (0 when x is zero). */
static double householder(double *v, size_t m)
{
  double norm = 0.0;
  for (size_t i = 0; i < m; i++)
    norm = hypot(norm, v[i]);
  if (norm == 0.0) return 0.0;
  const double alpha = v[0] > 0.0 ? -norm : norm;
  v[0] -= alpha;
  /* v^T v = 2 norm (norm + |x_0|). */
  return 1.0 / (norm * (norm + fabs(v[0] + alpha)));
}

/* x -= tau (v . x) v on the entries from `from` (v holds m = size - from entries). */
static void reflect(const double *v, double tau, double *x, size_t from, size_t size)
{
  double d = 0.0;
  for (size_t i = from; i < size; i++)
    d += v[i - from] * x[i];
  d *= tau;
  for (size_t i = from; i < size; i++)
    x[i] -= d * v[i - from];
}

/* The trailing block h[from.., from..] of h (size x size, symmetric, both triangles) becomes that of P h P,
 * P = I - tau v v^T acting on the indices from `from` (v holds size - from entries): it loses v z^T + z v^T with
 * z = y - (tau / 2) (v . y) v, y = tau h v. The rows and columns before `from` are left as they were (stale): only
 * the trailing block is read afterwards. y is scratch of size - from doubles. */
static void reflect_both(double *h, size_t size, const double *v, double tau, size_t from, double *y)
{
  const size_t m = size - from;
  double *t = h + from * size + from;
  for (size_t r = 0; r < m; r++) {
    const double *row = t + r * size;
    double d = 0.0;
    for (size_t i = 0; i < m; i++)
      d += row[i] * v[i];
    y[r] = tau * d;
  }
  double vy = 0.0;
  for (size_t i = 0; i < m; i++)
    vy += v[i] * y[i];
  for (size_t i = 0; i < m; i++)
    y[i] -= 0.5 * tau * vy * v[i];
  for (size_t r = 0; r < m; r++) {
    double *row = t + r * size;
    const double vr = v[r], zr = y[r];
    for (size_t c = 0; c < m; c++)
      row[c] -= vr * y[c] + zr * v[c];
  }
}

/* Cholesky of the m x m symmetric block a (leading dimension ld, lower triangle read and overwritten): 1 when it is
 * positive definite. *min_pivot receives the smallest pivot of its LDL^T (the squares of L's diagonal), or the first
 * that is not positive. Left-looking, four rows by two columns at a time (each row of L already computed is read once
 * for four), and within the envelope: L keeps the lower triangle's leading zeros of every row, so that a banded matrix
 * (the free rod in a uniform field) factors in O(m). first is scratch of m doubles. */
static int cholesky(double *a, size_t m, size_t ld, double *first, double *min_pivot)
{
  for (size_t i = 0; i < m; i++) {
    const double *row = a + i * ld;
    size_t f = 0;
    while (f < i && row[f] == 0.0)
      f++;
    first[i] = (double)f;
  }
  double lo = INFINITY;
  for (size_t i0 = 0; i0 < m; i0 += 4) {
    const size_t rows = m - i0 < 4 ? m - i0 : 4;
    size_t from = i0;
    for (size_t r = 0; r < rows; r++)
      if ((size_t)first[i0 + r] < from) from = (size_t)first[i0 + r];
    double *ri[4];
    for (size_t r = 0; r < 4; r++)
      ri[r] = a + (i0 + (r < rows ? r : 0)) * ld;
    /* The columns j before the block, two at a time: L_rj = (a_rj - sum_q L_rq L_jq) / L_jj. */
    size_t j = from;
    for (; j + 1 < i0; j += 2) {
      const double *rj = a + j * ld, *rk = rj + ld;
      const size_t fj = (size_t)first[j] < (size_t)first[j + 1] ? (size_t)first[j] : (size_t)first[j + 1];
      const size_t q0 = fj > from ? fj : from;
      double s0 = ri[0][j], s1 = ri[1][j], s2 = ri[2][j], s3 = ri[3][j];
      double t0 = ri[0][j + 1], t1 = ri[1][j + 1], t2 = ri[2][j + 1], t3 = ri[3][j + 1];
      for (size_t q = q0; q < j; q++) {
        const double l = rj[q], u = rk[q], x0 = ri[0][q], x1 = ri[1][q], x2 = ri[2][q], x3 = ri[3][q];
        s0 -= x0 * l;
        s1 -= x1 * l;
        s2 -= x2 * l;
        s3 -= x3 * l;
        t0 -= x0 * u;
        t1 -= x1 * u;
        t2 -= x2 * u;
        t3 -= x3 * u;
      }
      const double d = rj[j], e = rk[j], dk = rk[j + 1];
      s0 /= d;
      s1 /= d;
      s2 /= d;
      s3 /= d;
      ri[0][j] = s0;
      ri[0][j + 1] = (t0 - s0 * e) / dk;
      if (rows > 1) {
        ri[1][j] = s1;
        ri[1][j + 1] = (t1 - s1 * e) / dk;
      }
      if (rows > 2) {
        ri[2][j] = s2;
        ri[2][j + 1] = (t2 - s2 * e) / dk;
      }
      if (rows > 3) {
        ri[3][j] = s3;
        ri[3][j + 1] = (t3 - s3 * e) / dk;
      }
    }
    for (; j < i0; j++) {
      const double *rj = a + j * ld;
      const size_t q0 = (size_t)first[j] > from ? (size_t)first[j] : from;
      double s0 = ri[0][j], s1 = ri[1][j], s2 = ri[2][j], s3 = ri[3][j];
      for (size_t q = q0; q < j; q++) {
        const double l = rj[q];
        s0 -= ri[0][q] * l;
        s1 -= ri[1][q] * l;
        s2 -= ri[2][q] * l;
        s3 -= ri[3][q] * l;
      }
      const double d = rj[j];
      ri[0][j] = s0 / d;
      if (rows > 1) ri[1][j] = s1 / d;
      if (rows > 2) ri[2][j] = s2 / d;
      if (rows > 3) ri[3][j] = s3 / d;
    }
    /* The block's own triangle. */
    for (size_t r = 0; r < rows; r++) {
      double *row = ri[r];
      for (size_t c = 0; c <= r; c++) {
        const double *rc = ri[c];
        double sum = row[i0 + c];
        for (size_t q = from; q < i0 + c; q++)
          sum -= row[q] * rc[q];
        if (c < r) {
          row[i0 + c] = sum / rc[i0 + c];
          continue;
        }
        if (!(sum > 0.0)) {
          *min_pivot = sum;
          return 0;
        }
        lo = fmin(lo, sum);
        row[i0 + r] = sqrt(sum);
      }
    }
  }
  *min_pivot = lo;
  return 1;
}

int mscr_rod3_stability(const mscr_rod *rod, const mscr_field3 *f, const mscr_state3 *s, mscr_rod3_work *w,
                        double *min_eigen)
{
  if (min_eigen) *min_eigen = NAN;
  if (!rod || !f || !s || !w || s->n_elements != rod->n_elements || rod->n_elements > w->n) return -1;
  const size_t k = rod->n_elements;
  const long links = mscr_rod3_hessian(rod, f, s, w->hessian, w->verdict);
  if (links < 0) return -1;
  if (links == 0) {
    if (min_eigen) *min_eigen = INFINITY;
    return 1;
  }
  const size_t size = 3 * (size_t)links;
  double *h = w->hessian;
  /* The constraints as columns: the tip's three coordinates when pinned, the rotation about the axis when it is a
   * symmetry; then their QR by reflections, scratch y. The Hessian's scratch is free again. */
  double *con = w->verdict, *mode = con + 4 * size, *y = mode + size;
  size_t nc = 0;
  if (s->pinned) {
    memset(con, 0, 3 * size * sizeof *con);
    long cur = -1;
    for (size_t i = 0; i < k; i++) {
      if (!rod->rigid[i]) cur++;
      if (cur < 0) continue;
      double tm[9];
      tangent_map(s->rotation + 9 * i, tm);
      const double len = mscr_rod_element_length(rod, i);
      for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
          con[r * size + 3 * (size_t)cur + c] += len * tm[3 * r + c];
    }
    nc = 3;
  }
  /* The rotation about the axis, R_j^T e_x - e_x per link, and H along it. */
  double mode_size = 0.0, mm = 0.0;
  {
    long cur = -1;
    for (size_t i = 0; i < k; i++) {
      if (rod->rigid[i]) continue;
      cur++;
      const double *r = s->rotation + 9 * i;
      double *m = mode + 3 * (size_t)cur;
      m[0] = r[0] - 1.0;
      m[1] = r[1];
      m[2] = r[2];
    }
  }
  for (size_t a = 0; a < size; a++) {
    mode_size = fmax(mode_size, fabs(mode[a]));
    mm += mode[a] * mode[a];
  }
  if (mode_size > MODE_MIN) {
    /* The scale is the magnetic portion's, as for the planar verdict: a shaft element far shorter than ds has a
     * joint as much stiffer. The shaft's joints are never rigid, so its elements are the first links. */
    double scale = 0.0, hh = 0.0;
    for (size_t a = 3 * (rod->n_shaft < (size_t)links ? rod->n_shaft : 0); a < size; a++)
      scale = fmax(scale, fabs(h[a * size + a]));
    for (size_t a = 0; a < size; a++) {
      double d = 0.0;
      for (size_t b = 0; b < size; b++)
        d += h[a * size + b] * mode[b];
      hh += d * d;
    }
    int neutral = sqrt(hh) <= MODE_TOL * scale * sqrt(mm);
    if (neutral && s->pinned) {
      /* Neutral on the pin's tangent space only when it keeps the tip (a tip on the axis). */
      double length = 0.0, moved = 0.0;
      for (size_t i = 0; i < k; i++)
        length += mscr_rod_element_length(rod, i);
      for (int r = 0; r < 3; r++) {
        double d = 0.0;
        for (size_t b = 0; b < size; b++)
          d += con[r * size + b] * mode[b];
        moved += d * d;
      }
      neutral = sqrt(moved) <= MODE_TOL * length * sqrt(mm);
    }
    if (neutral) memcpy(con + nc++ * size, mode, size * sizeof *con);
  }
  /* Reflections: the trailing block after `rank` of them is the Hessian on the constraints' null space. */
  size_t rank = 0;
  for (size_t c = 0; c < nc && rank < size; c++) {
    double *v = con + c * size;
    double before = 0.0;
    for (size_t a = 0; a < size; a++)
      before = hypot(before, v[a]);
    for (size_t p = 0; p < rank; p++) {
      const double *u = con + p * size;
      reflect(u + p, y[size + p], v, p, size);
    }
    double after = 0.0;
    for (size_t a = rank; a < size; a++)
      after = hypot(after, v[a]);
    if (!(after > RANK_TOL * before)) continue;
    /* Keep the reflector of this constraint in place of its column, from index rank. */
    double *u = con + rank * size;
    memmove(u + rank, v + rank, (size - rank) * sizeof *u);
    const double tau = householder(u + rank, size - rank);
    y[size + rank] = tau;
    reflect_both(h, size, u + rank, tau, rank, y);
    rank++;
  }
  if (rank == size) {
    if (min_eigen) *min_eigen = INFINITY;
    return 1;
  }
  double pivot;
  const int stable = cholesky(h + rank * size + rank, size - rank, size, y, &pivot);
  if (min_eigen) *min_eigen = pivot;
  return stable;
}
