/* The backward model and the feasible field set: the currents that make a field at a point within the limits, and
 * the largest field along a direction (docs/system.md).
 *
 * Everything works on the actuation frozen at the point: m rows (the field, or the field and the gradient) of N
 * columns, the offsets' values, and the limits. The currents of least norm come from the SVD when they keep the
 * limits, and otherwise from an active-set quadratic programme started at a feasible vertex of the current box found
 * by the simplex; the box alone makes the largest field a linear programme, and the power limit makes it convex,
 * solved by a search on the field (regula falsi) with the least power as the test. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lp.h"
#include "system_private.h"
#include "why.h"

/* Singular values below this times the largest make the rows rank-deficient: the coils cannot make every field (and
 * gradient) there, and the minimum-norm currents would be the noise of the calibration. */
#define CURRENTS_RANK_TOL 1e-10
/* A part of a direction or of the offset outside the coils' span below this (relative to their size) is rounding:
 * without limits, the field along it is then as feasible as the span. */
#define UNLIMITED_SPAN_TOL 1e-9
/* The searches of the power limit stop when their bracket is this narrow relative to its scale, or the power this
 * near its limit (relative). */
#define POWER_SEARCH_TOL 1e-12
/* Iterations of each search of the power limit (a bisection would reach the tolerance in some 40). */
#define POWER_SEARCH_MAX 200

/* The actuation frozen at one point. */
typedef struct {
  size_t m, n;                                      /* rows (3 or 8), coils */
  double a[MSCR_SYSTEM_ROWS * MSCR_SYSTEM_COILS_MAX]; /* m x n row-major [T/A], [T/(m A)] */
  double off[MSCR_SYSTEM_ROWS];                     /* the offsets' field (and gradient) */
  int has_limits;
  mscr_system_limits limits;
} frozen;

struct mscr_field_limit {
  int ideal;
  double max_field; /* [T] for the ideal system */
  int undefined;    /* the field is undefined at the point */
  double rotation[9]; /* the limit's frame to the system's, row-major (the identity for mscr_field_limit_at) */
  frozen f;
};

/* Freeze the first m rows of the actuation at p; -1 when the field is undefined there. */
static int freeze(const mscr_system *s, const double p[3], size_t m, frozen *f)
{
  double a8[MSCR_SYSTEM_ROWS * MSCR_SYSTEM_COILS_MAX];
  const size_t n = s->n_coils;
  const int st = mscr_system_actuation8(s, p, a8, f->off);
  f->m = m;
  f->n = n;
  memcpy(f->a, a8, m * n * sizeof *a8);
  f->has_limits = s->has_limits;
  mscr_system_limits_of(s, &f->limits);
  return st;
}

static double power_of(const frozen *f, const double *currents)
{
  double p = 0.0;
  for (size_t k = 0; k < f->n; k++) p += f->limits.resistance[k] * currents[k] * currents[k];
  return p;
}

/* 1 when the currents keep every limit of f. Strictly: the programmes below put a current on its limit exactly. */
static int within_limits(const frozen *f, const double *currents)
{
  if (!f->has_limits) return 1;
  for (size_t k = 0; k < f->n; k++)
    if (!(fabs(currents[k]) <= f->limits.max_current[k])) return 0;
  return !f->limits.has_power || power_of(f, currents) <= f->limits.max_power;
}

/* The largest |coefficient| of row i, over the currents' columns scaled by their limits, and extra: the scale that
 * brings the row to order one. */
static double row_scale(const frozen *f, size_t i, double extra)
{
  double scale = fabs(extra);
  for (size_t k = 0; k < f->n; k++) scale = fmax(scale, fabs(f->a[i * f->n + k] * f->limits.max_current[k]));
  return scale > 0.0 ? scale : 1.0;
}

/* Currents I within the box with A I = c, from the simplex's phase one in currents scaled to [-1, 1]; at_bound marks
 * the currents held at a limit. 0, or -1 when no currents in the box make c. */
static int feasible_start(const frozen *f, const double *c, double *currents, unsigned char *at_bound)
{
  mscr_lp lp;
  lp.m = f->m;
  lp.n = f->n;
  for (size_t i = 0; i < f->m; i++) {
    const double scale = row_scale(f, i, 0.0);
    for (size_t k = 0; k < f->n; k++) lp.e[i][k] = f->a[i * f->n + k] * f->limits.max_current[k] / scale;
    lp.f[i] = c[i] / scale;
  }
  for (size_t k = 0; k < f->n; k++) {
    lp.lo[k] = -1.0;
    lp.hi[k] = 1.0;
    lp.c[k] = 0.0;
  }
  double x[MSCR_LP_COLS];
  if (mscr_lp_solve(&lp, x, at_bound) != MSCR_LP_OPTIMAL) return -1;
  for (size_t k = 0; k < f->n; k++) currents[k] = x[k] * f->limits.max_current[k];
  return 0;
}

/* The currents of least weighted norm sum w_k I_k^2 (w NULL: all 1) with A I = c in the box, from the feasible
 * currents given (overwritten) with their at_bound flags. The weights are taken into the variables, J = sqrt(w) I,
 * so that the programme is the plain least-norm one. */
static void least_norm(const frozen *f, const double *c, const double *w, double *currents,
                       const unsigned char *at_bound)
{
  const size_t m = f->m, n = f->n;
  /* Zeroed: the compiler cannot see that every used entry is set below. */
  double a[MSCR_SYSTEM_ROWS * MSCR_SYSTEM_COILS_MAX] = {0}, cs[MSCR_SYSTEM_ROWS] = {0};
  double lo[MSCR_LP_COLS] = {0}, hi[MSCR_LP_COLS] = {0}, x[MSCR_LP_COLS] = {0}, root[MSCR_LP_COLS];
  for (size_t k = 0; k < n; k++) {
    root[k] = w ? sqrt(w[k]) : 1.0;
    hi[k] = f->limits.max_current[k] * root[k];
    lo[k] = -hi[k];
    x[k] = currents[k] * root[k];
  }
  for (size_t i = 0; i < m; i++) {
    const double scale = row_scale(f, i, 0.0);
    for (size_t k = 0; k < n; k++) a[i * n + k] = f->a[i * n + k] / (scale * root[k]);
    cs[i] = c[i] / scale;
  }
  mscr_lp_least_norm(m, n, a, cs, lo, hi, x, at_bound);
  /* Back from the scaled variables; a current the programme put on its limit stays on it exactly (the division
   * may land an ulp beyond). */
  for (size_t k = 0; k < n; k++) {
    const double limit = f->limits.max_current[k];
    currents[k] = fmin(fmax(x[k] / root[k], -limit), limit);
  }
}

/* The flags of the currents at a limit. */
static void flags_at_limits(const frozen *f, const double *currents, unsigned char *at_bound)
{
  for (size_t k = 0; k < f->n; k++) at_bound[k] = fabs(currents[k]) == f->limits.max_current[k];
}

/* The least power that makes c within the box, with its currents, from feasible ones (overwritten). */
static double least_power(const frozen *f, const double *c, double *currents)
{
  unsigned char at_bound[MSCR_LP_COLS];
  flags_at_limits(f, currents, at_bound);
  least_norm(f, c, f->limits.resistance, currents, at_bound);
  return power_of(f, currents);
}

/* f(x) <= 0 where x is feasible: the excess of the power over its limit, as a function of a parameter. */
typedef double (*excess_fn)(void *ctx, double x);

/* The feasible end of a bracket [x_ok, x_bad] (f(x_ok) <= 0 < f(x_bad), in either order) narrowed onto the root of
 * the monotone f by the Illinois variant of regula falsi (superlinear, and never losing the bracket), until it is
 * narrower than x_tol or f(x_ok) is within f_tol of zero. An infinite f(x_bad) (a point the box cannot make) takes a
 * bisection step. */
static double illinois(excess_fn fn, void *ctx, double x_ok, double f_ok, double x_bad, double f_bad, double x_tol,
                       double f_tol)
{
  int side = 0;
  for (int i = 0; i < POWER_SEARCH_MAX && fabs(x_bad - x_ok) > x_tol && f_ok < -f_tol; i++) {
    double x = 0.5 * (x_ok + x_bad);
    if (isfinite(f_bad) && f_bad > f_ok) {
      const double secant = x_ok - f_ok * (x_bad - x_ok) / (f_bad - f_ok);
      if ((secant - x_ok) * (secant - x_bad) < 0.0) x = secant;
    }
    const double fx = fn(ctx, x);
    if (fx <= 0.0) {
      x_ok = x, f_ok = fx;
      if (side < 0) f_bad *= 0.5;
      side = -1;
    } else {
      x_bad = x, f_bad = fx;
      if (side > 0) f_ok *= 0.5;
      side = 1;
    }
  }
  return x_ok;
}

/* The least-norm search with the power binding: the currents of |I|^2 + mu sum R I^2 within the box for one mu. */
typedef struct {
  const frozen *f;
  const double *c;
  double best[MSCR_LP_COLS]; /* the feasible currents of the feasible end so far */
} mu_search;

static double power_excess_at_mu(void *ctx, double mu)
{
  mu_search *m = ctx;
  const frozen *f = m->f;
  double w[MSCR_LP_COLS], trial[MSCR_LP_COLS];
  unsigned char at_bound[MSCR_LP_COLS];
  for (size_t k = 0; k < f->n; k++) w[k] = 1.0 + mu * f->limits.resistance[k];
  memcpy(trial, m->best, f->n * sizeof *trial);
  flags_at_limits(f, trial, at_bound);
  least_norm(f, m->c, w, trial, at_bound);
  const double excess = power_of(f, trial) - f->limits.max_power;
  if (excess <= 0.0) memcpy(m->best, trial, f->n * sizeof *trial);
  return excess;
}

/* The currents that make c within every limit, of least norm: 0, or -1 when there are none. currents holds feasible
 * currents of the box on entry (from feasible_start) and the answer on return. */
static int within_power(const frozen *f, const double *c, double *currents, const unsigned char *box_at_bound)
{
  least_norm(f, c, NULL, currents, box_at_bound);
  const double p_max = f->limits.max_power;
  if (!f->limits.has_power || power_of(f, currents) <= p_max) return 0;
  const double excess_at_zero = power_of(f, currents) - p_max;
  /* The least power first: when even it is above the limit, nothing is feasible. */
  mu_search m = {f, c, {0}};
  memcpy(m.best, currents, f->n * sizeof *currents);
  if (least_power(f, c, m.best) > p_max) return -1;
  /* The least norm with the power limit binding is the least of |I|^2 + mu sum R I^2 for the mu where the power
   * meets the limit; the power falls as mu grows (the parametric programme's monotony): mu is bracketed from
   * 1 / max R up by factors of 4 (the least-power currents stand for mu = infinity), then narrowed. */
  double r_max = 0.0;
  for (size_t k = 0; k < f->n; k++) r_max = fmax(r_max, f->limits.resistance[k]);
  double mu_bad = 0.0, f_bad = excess_at_zero, mu_ok = 1.0 / r_max, f_ok = 0.0;
  int bracketed = 0;
  for (int i = 0; i < POWER_SEARCH_MAX && !bracketed; i++) {
    f_ok = power_excess_at_mu(&m, mu_ok);
    if (f_ok <= 0.0)
      bracketed = 1;
    else
      mu_bad = mu_ok, f_bad = f_ok, mu_ok *= 4.0;
  }
  if (bracketed)
    illinois(power_excess_at_mu, &m, mu_ok, f_ok, mu_bad, f_bad, POWER_SEARCH_TOL * mu_ok, POWER_SEARCH_TOL * p_max);
  memcpy(currents, m.best, f->n * sizeof *currents);
  return 0;
}

/* The largest (sign +1) or smallest (-1) t >= 0 with t d feasible in the box, by the simplex in currents scaled to
 * [-1, 1] and t scaled by the largest field a row can make; NaN when no t >= 0 is. */
static double box_extreme(const frozen *f, const double *d, double sign)
{
  double t_scale = 0.0;
  for (size_t i = 0; i < f->m; i++) {
    double row = 0.0;
    for (size_t k = 0; k < f->n; k++) row += fabs(f->a[i * f->n + k]) * f->limits.max_current[k];
    row += fabs(f->off[i]);
    t_scale = fmax(t_scale, row);
  }
  if (!(t_scale > 0.0)) t_scale = 1.0;
  mscr_lp lp;
  const size_t n = f->n;
  lp.m = f->m;
  lp.n = n + 1;
  for (size_t i = 0; i < f->m; i++) {
    const double scale = row_scale(f, i, d[i] * t_scale);
    for (size_t k = 0; k < n; k++) lp.e[i][k] = f->a[i * n + k] * f->limits.max_current[k] / scale;
    lp.e[i][n] = -d[i] * t_scale / scale;
    lp.f[i] = -f->off[i] / scale;
  }
  for (size_t k = 0; k < n; k++) {
    lp.lo[k] = -1.0;
    lp.hi[k] = 1.0;
    lp.c[k] = 0.0;
  }
  lp.lo[n] = 0.0;
  lp.hi[n] = INFINITY;
  lp.c[n] = sign;
  double x[MSCR_LP_COLS];
  if (mscr_lp_solve(&lp, x, NULL) != MSCR_LP_OPTIMAL) return NAN;
  return x[n] * t_scale;
}

/* The largest t >= 0 with t d feasible without limits: every t when the rows span d and the offset, one t when the
 * line meets their span once, none otherwise. */
static double unlimited_extreme(const frozen *f, const double *d)
{
  const size_t m = f->m, n = f->n;
  double y[MSCR_LP_COLS], pd[MSCR_SYSTEM_ROWS], po[MSCR_SYSTEM_ROWS];
  const size_t rank = mscr_lp_min_norm(m, n, f->a, d, y, CURRENTS_RANK_TOL);
  if (rank == m) return INFINITY;
  /* The parts of d and of the offset outside the rows' span. */
  double rd[MSCR_SYSTEM_ROWS], ro[MSCR_SYSTEM_ROWS], dd = 0.0, scale = 0.0;
  for (size_t i = 0; i < m; i++) {
    pd[i] = 0.0;
    for (size_t k = 0; k < n; k++) pd[i] += f->a[i * n + k] * y[k];
  }
  mscr_lp_min_norm(m, n, f->a, f->off, y, CURRENTS_RANK_TOL);
  for (size_t i = 0; i < m; i++) {
    po[i] = 0.0;
    for (size_t k = 0; k < n; k++) po[i] += f->a[i * n + k] * y[k];
    rd[i] = d[i] - pd[i];
    ro[i] = f->off[i] - po[i];
    dd += rd[i] * rd[i];
    scale = fmax(scale, fmax(fabs(d[i]), fabs(f->off[i])));
  }
  const double tol = UNLIMITED_SPAN_TOL * (scale > 0.0 ? scale : 1.0);
  double ro_norm = 0.0;
  for (size_t i = 0; i < m; i++) ro_norm = fmax(ro_norm, fabs(ro[i]));
  if (sqrt(dd) <= tol) return ro_norm <= tol ? INFINITY : 0.0;
  double t = 0.0;
  for (size_t i = 0; i < m; i++) t += rd[i] * ro[i];
  t /= dd;
  double miss = 0.0;
  for (size_t i = 0; i < m; i++) miss = fmax(miss, fabs(t * rd[i] - ro[i]));
  return t >= 0.0 && miss <= tol ? t : 0.0;
}

/* The least power along a direction, one t after another: the answer at one t starts the next. */
typedef struct {
  const frozen *f;
  const double *d;
  int have;                 /* cur holds the least-power currents at t */
  double t;
  double cur[MSCR_LP_COLS];
} along_search;

/* The least power that makes t d within the box (INFINITY when the box cannot make it), with its currents kept. The
 * start: the last answer with its limits held and its free currents moved by the minimum-norm change that makes
 * t d, when that stays in the box (the searches move t a little at a time); otherwise a vertex from the simplex. */
static double least_power_at(along_search *a, double t)
{
  const frozen *f = a->f;
  const size_t m = f->m, n = f->n;
  double c[MSCR_SYSTEM_ROWS], start[MSCR_LP_COLS];
  unsigned char at_bound[MSCR_LP_COLS];
  for (size_t i = 0; i < m; i++) c[i] = t * a->d[i] - f->off[i];
  int warm = 0;
  if (a->have) {
    double af[MSCR_SYSTEM_ROWS * MSCR_SYSTEM_COILS_MAX] = {0}, shift[MSCR_SYSTEM_ROWS] = {0}, delta[MSCR_LP_COLS];
    size_t free_index[MSCR_LP_COLS], nf = 0;
    flags_at_limits(f, a->cur, at_bound);
    for (size_t k = 0; k < n; k++)
      if (!at_bound[k]) free_index[nf++] = k;
    for (size_t i = 0; i < m; i++) {
      shift[i] = (t - a->t) * a->d[i];
      for (size_t q = 0; q < nf; q++) af[i * nf + q] = f->a[i * n + free_index[q]];
    }
    if (mscr_lp_min_norm(m, nf, af, shift, delta, CURRENTS_RANK_TOL) == m) {
      memcpy(start, a->cur, n * sizeof *start);
      warm = 1;
      for (size_t q = 0; q < nf; q++) {
        const size_t k = free_index[q];
        start[k] += delta[q];
        warm &= fabs(start[k]) <= f->limits.max_current[k];
      }
    }
  }
  if (!warm && feasible_start(f, c, start, at_bound) != 0) return INFINITY;
  least_norm(f, c, f->limits.resistance, start, at_bound);
  memcpy(a->cur, start, n * sizeof *start);
  a->t = t;
  a->have = 1;
  return power_of(f, start);
}

static double power_excess_at_t(void *ctx, double t)
{
  along_search *a = ctx;
  return least_power_at(a, t) - a->f->limits.max_power;
}

/* The largest t >= 0 with t d (m values, unit field part) feasible within every limit of f; 0 when none is. */
static double extreme_along(const frozen *f, const double *d)
{
  if (!f->has_limits) return unlimited_extreme(f, d);
  const double t_hi = box_extreme(f, d, 1.0);
  if (isnan(t_hi)) return 0.0;
  if (!f->limits.has_power) return t_hi;
  const double p_max = f->limits.max_power;
  along_search s = {f, d, 0, 0.0, {0}};
  const double excess_hi = least_power_at(&s, t_hi) - p_max;
  if (excess_hi <= 0.0) return t_hi;
  /* The least power at t d is convex in t on the box's interval [t_lo, t_hi]: the feasible t are an interval, whose
   * upper end is narrowed onto from a feasible point. */
  double t_lo = box_extreme(f, d, -1.0);
  if (isnan(t_lo)) t_lo = 0.0;
  double feasible = t_lo, excess = least_power_at(&s, t_lo) - p_max;
  if (excess > 0.0) {
    /* Golden-section search for the least power's minimum over [t_lo, t_hi] (convex, hence unimodal), stopped at
     * the first feasible point. */
    const double ratio = 0.5 * (sqrt(5.0) - 1.0);
    double a = t_lo, b = t_hi;
    double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
    double f1 = least_power_at(&s, x1) - p_max, f2 = least_power_at(&s, x2) - p_max;
    for (int i = 0; i < POWER_SEARCH_MAX && b - a > POWER_SEARCH_TOL * t_hi && excess > 0.0; i++) {
      if (f1 <= 0.0) {
        feasible = x1, excess = f1;
      } else if (f2 <= 0.0) {
        feasible = x2, excess = f2;
      } else if (f1 < f2) {
        b = x2, x2 = x1, f2 = f1;
        x1 = b - ratio * (b - a);
        f1 = least_power_at(&s, x1) - p_max;
      } else {
        a = x1, x1 = x2, f1 = f2;
        x2 = a + ratio * (b - a);
        f2 = least_power_at(&s, x2) - p_max;
      }
    }
    if (excess > 0.0) return 0.0;
  }
  return illinois(power_excess_at_t, &s, feasible, excess, t_hi, excess_hi, POWER_SEARCH_TOL * t_hi,
                  POWER_SEARCH_TOL * p_max);
}

/* d as a unit vector in u (m values, the gradient part zero); 0, or -1 for a d that is zero or not finite. */
static int unit_direction(const double d[3], size_t m, double *u)
{
  const double norm = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(norm > 0.0) || !isfinite(norm)) return -1;
  for (size_t i = 0; i < m; i++) u[i] = i < 3 ? d[i] / norm : 0.0;
  return 0;
}

static int finite3(const double v[3]) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }

double mscr_system_max_field_along(const mscr_system *s, const double p[3], const double d[3])
{
  double u[MSCR_SYSTEM_ROWS];
  if (!finite3(p) || unit_direction(d, 3, u) != 0) return NAN;
  if (s->ideal) return s->max_field;
  frozen f;
  if (freeze(s, p, 3, &f) != 0) return NAN;
  return extreme_along(&f, u);
}

mscr_status mscr_system_currents(const mscr_system *s, const double p[3], const double b[3], int zero_gradient,
                                 double *currents, double *max_field, char *why, size_t why_size)
{
  if (!p || !finite3(p)) return mscr_why(MSCR_EINVAL, why, why_size, "the point must be finite");
  if (!b || !finite3(b)) return mscr_why(MSCR_EINVAL, why, why_size, "the field must be finite");
  const double magnitude = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  if (s->ideal) {
    if (zero_gradient)
      return mscr_why(MSCR_EINVAL, why, why_size, "the ideal system has no coils to set a zero gradient with");
    if (max_field) *max_field = s->max_field;
    if (magnitude > s->max_field)
      return mscr_why(MSCR_EFIELD, why, why_size, "the field %g mT is above the ideal system's max_field %g mT",
                      magnitude * 1e3, s->max_field * 1e3);
    return MSCR_OK;
  }
  if (zero_gradient && s->n_coils < 8)
    return mscr_why(MSCR_EINVAL, why, why_size,
                    "a zero gradient needs at least 8 coils (the field and five gradient rows); %s has %zu",
                    s->name, s->n_coils);
  const size_t m = zero_gradient ? 8 : 3;
  frozen f;
  if (freeze(s, p, m, &f) != 0)
    return mscr_why(MSCR_EINVAL, why, why_size,
                    "the field of %s is undefined at (%g, %g, %g) m: a source of the calibration lies there", s->name,
                    p[0], p[1], p[2]);
  double c[MSCR_SYSTEM_ROWS];
  for (size_t i = 0; i < m; i++) c[i] = (i < 3 ? b[i] : 0.0) - f.off[i];
  double i0[MSCR_LP_COLS];
  const size_t rank = mscr_lp_min_norm(m, f.n, f.a, c, i0, CURRENTS_RANK_TOL);
  if (rank < m)
    return mscr_why(MSCR_EINVAL, why, why_size,
                    "the coils of %s cannot make every field%s at (%g, %g, %g) m: their %zu rows have rank %zu",
                    s->name, zero_gradient ? " and gradient" : "", p[0], p[1], p[2], m, rank);
  /* The largest field along b's direction (0 for b = 0: the direction is then the question itself). */
  double u[MSCR_SYSTEM_ROWS];
  double limit = 0.0;
  if (magnitude > 0.0) {
    unit_direction(b, m, u);
    if (max_field || !within_limits(&f, i0)) limit = extreme_along(&f, u);
  }
  if (within_limits(&f, i0)) {
    memcpy(currents, i0, f.n * sizeof *currents);
    if (max_field) *max_field = limit;
    return MSCR_OK;
  }
  double start[MSCR_LP_COLS];
  unsigned char at_bound[MSCR_LP_COLS];
  if (feasible_start(&f, c, start, at_bound) == 0 && within_power(&f, c, start, at_bound) == 0) {
    memcpy(currents, start, f.n * sizeof *currents);
    if (max_field) *max_field = limit;
    return MSCR_OK;
  }
  if (max_field) *max_field = limit;
  if (magnitude == 0.0)
    return mscr_why(MSCR_ECURRENT, why, why_size,
                    "%s cannot cancel its offset field at (%g, %g, %g) m within its current limits", s->name, p[0],
                    p[1], p[2]);
  return mscr_why(MSCR_ECURRENT, why, why_size,
                  "the field %g mT along (%.4f, %.4f, %.4f)%s at (%g, %g, %g) m is beyond the current limits of %s: "
                  "at most %g mT in that direction",
                  magnitude * 1e3, u[0], u[1], u[2], zero_gradient ? " with zero gradient" : "", p[0], p[1], p[2],
                  s->name, limit * 1e3);
}

mscr_field_limit *mscr_field_limit_at(const mscr_system *s, const double p[3])
{
  static const double identity[9] = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  return mscr_field_limit_at_pose(s, p, identity);
}

mscr_field_limit *mscr_field_limit_at_pose(const mscr_system *s, const double p[3], const double rotation[9])
{
  if (!p || !finite3(p) || !rotation) return NULL;
  for (int k = 0; k < 9; k++)
    if (!isfinite(rotation[k])) return NULL;
  mscr_field_limit *l = calloc(1, sizeof *l);
  if (!l) return NULL;
  l->ideal = s->ideal;
  l->max_field = s->max_field;
  memcpy(l->rotation, rotation, sizeof l->rotation);
  if (!s->ideal) l->undefined = freeze(s, p, 3, &l->f) != 0;
  return l;
}

void mscr_field_limit_free(mscr_field_limit *l) { free(l); }

double mscr_field_limit_along(const mscr_field_limit *l, const double d[3])
{
  double u[MSCR_SYSTEM_ROWS];
  if (!d || unit_direction(d, 3, u) != 0) return NAN;
  if (l->ideal) return l->max_field;
  if (l->undefined) return NAN;
  /* The direction in the system's frame: a rotation keeps it a unit vector to rounding, and the identity leaves it
   * exactly as it is (the same value as mscr_system_max_field_along). */
  const double *r = l->rotation;
  const double v[3] = {r[0] * u[0] + r[1] * u[1] + r[2] * u[2], r[3] * u[0] + r[4] * u[1] + r[5] * u[2],
                       r[6] * u[0] + r[7] * u[1] + r[8] * u[2]};
  u[0] = v[0];
  u[1] = v[1];
  u[2] = v[2];
  return extreme_along(&l->f, u);
}

mscr_status mscr_system_check_currents(const mscr_system *s, const double *currents, char *why, size_t why_size)
{
  if (!s) return mscr_why(MSCR_EINVAL, why, why_size, "missing system");
  if (s->ideal || s->n_coils == 0) return MSCR_OK;
  if (!currents) return mscr_why(MSCR_EINVAL, why, why_size, "missing currents");
  double power = 0.0;
  for (size_t k = 0; k < s->n_coils; ++k) {
    if (!isfinite(currents[k]))
      return mscr_why(MSCR_EINVAL, why, why_size, "the current of %s is not finite", mscr_system_coil_name(s, k));
    const double limit = mscr_system_max_current(s, k);
    if (fabs(currents[k]) > limit)
      return mscr_why(MSCR_ECURRENT, why, why_size, "the current %g A of %s is beyond its limit %g A", currents[k],
                      mscr_system_coil_name(s, k), limit);
    power += mscr_system_coil_resistance(s, k) * currents[k] * currents[k];
  }
  const double max_power = mscr_system_max_power(s);
  if (isfinite(max_power) && power > max_power)
    return mscr_why(MSCR_ECURRENT, why, why_size, "the currents take %g W, beyond the power limit %g W of '%s'", power,
                    max_power, s->name);
  return MSCR_OK;
}
