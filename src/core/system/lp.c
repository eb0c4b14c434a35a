/* The small dense programmes of the navigation system (lp.h): at most 8 rows and 33 columns, so that a dense tableau
 * on the stack is both the simplest and the fastest form. */
#include "lp.h"

#include <float.h>
#include <math.h>
#include <string.h>


/* A reduced cost below this (rows scaled to order one, currents to [-1, 1]) is taken as zero: the optimum is then
 * reached to about this relative precision. */
#define LP_COST_TOL 1e-11
/* Tableau entries below this are not pivots: dividing by them would amplify rounding beyond the answer's precision. */
#define LP_PIVOT_TOL 1e-10
/* Phase one ends feasible when the artificial variables sum to at most this (in the scaled rows). */
#define LP_FEASIBLE_TOL 1e-10
/* Pivots (and bound flips) of one solve; Bland's rule ends far below this on these sizes, unless rounding cycles. */
#define LP_ITERATIONS_MAX 2000

/* Variables of the tableau: the structural ones, then one artificial per row. */
#define LP_VARS (MSCR_LP_COLS + MSCR_LP_ROWS)

typedef struct {
  size_t m, nv;                      /* rows, variables (structural and artificial) */
  double t[MSCR_LP_ROWS][LP_VARS];   /* B^-1 [E, S] */
  double beta[MSCR_LP_ROWS];         /* the values of the basic variables */
  size_t basis[MSCR_LP_ROWS];        /* the variable basic in each row */
  unsigned char basic[LP_VARS];      /* 1 for a basic variable */
  double x[LP_VARS];                 /* the values of the nonbasic variables (at a bound) */
  double lo[LP_VARS], hi[LP_VARS];   /* bounds */
  double cost[LP_VARS];              /* the objective being maximised */
} tableau;

/* Run the simplex on the tableau with its cost until optimal; 0, or -1 at the cap or when unbounded. */
static int simplex(tableau *tb)
{
  for (int iter = 0; iter < LP_ITERATIONS_MAX; iter++) {
    /* Bland's rule: the first improving variable enters, so that degenerate pivots cannot cycle. */
    size_t enter = tb->nv;
    double sigma = 0.0;
    for (size_t j = 0; j < tb->nv && enter == tb->nv; j++) {
      if (tb->basic[j] || !(tb->hi[j] > tb->lo[j])) continue;
      double d = tb->cost[j];
      for (size_t i = 0; i < tb->m; i++) d -= tb->cost[tb->basis[i]] * tb->t[i][j];
      const int at_lower = tb->x[j] == tb->lo[j];
      if (at_lower && d > LP_COST_TOL) enter = j, sigma = 1.0;
      if (!at_lower && d < -LP_COST_TOL) enter = j, sigma = -1.0;
    }
    if (enter == tb->nv) return 0;
    const size_t j = enter;
    double theta = tb->hi[j] - tb->lo[j];
    size_t leave = tb->m;
    int leave_to_lower = 0;
    for (size_t i = 0; i < tb->m; i++) {
      const double g = sigma * tb->t[i][j];
      const size_t b = tb->basis[i];
      double limit;
      int to_lower;
      if (g > LP_PIVOT_TOL) {
        limit = (tb->beta[i] - tb->lo[b]) / g;
        to_lower = 1;
      } else if (g < -LP_PIVOT_TOL && isfinite(tb->hi[b])) {
        limit = (tb->hi[b] - tb->beta[i]) / -g;
        to_lower = 0;
      } else {
        continue;
      }
      if (limit < 0.0) limit = 0.0;
      if (limit < theta || (limit == theta && leave < tb->m && b < tb->basis[leave])) {
        theta = limit;
        leave = i;
        leave_to_lower = to_lower;
      }
    }
    if (!isfinite(theta)) return -1;
    for (size_t i = 0; i < tb->m; i++) tb->beta[i] -= theta * sigma * tb->t[i][j];
    const double entering_value = tb->x[j] + sigma * theta;
    if (leave == tb->m) {
      /* The entering variable reaches its other bound first: a bound flip, no pivot. */
      tb->x[j] = sigma > 0 ? tb->hi[j] : tb->lo[j];
      continue;
    }
    const size_t out = tb->basis[leave];
    const double pivot = tb->t[leave][j];
    for (size_t k = 0; k < tb->nv; k++) tb->t[leave][k] /= pivot;
    for (size_t i = 0; i < tb->m; i++) {
      if (i == leave) continue;
      const double factor = tb->t[i][j];
      if (factor == 0.0) continue;
      for (size_t k = 0; k < tb->nv; k++) tb->t[i][k] -= factor * tb->t[leave][k];
      tb->t[i][j] = 0.0;
    }
    tb->basis[leave] = j;
    tb->basic[j] = 1;
    tb->basic[out] = 0;
    tb->x[out] = leave_to_lower ? tb->lo[out] : tb->hi[out];
    tb->beta[leave] = entering_value;
  }
  return -1;
}

mscr_lp_result mscr_lp_solve(const mscr_lp *p, double *x, unsigned char *at_bound)
{
  tableau tb;
  const size_t m = p->m, n = p->n;
  tb.m = m;
  tb.nv = n + m;
  memset(tb.t, 0, sizeof tb.t);
  memset(tb.basic, 0, sizeof tb.basic);
  for (size_t j = 0; j < n; j++) {
    tb.lo[j] = p->lo[j];
    tb.hi[j] = p->hi[j];
    tb.x[j] = p->lo[j];
    tb.cost[j] = 0.0;
  }
  /* Phase one: artificial variables make the start feasible; their sum is driven to zero. */
  for (size_t i = 0; i < m; i++) {
    double r = p->f[i];
    for (size_t j = 0; j < n; j++) r -= p->e[i][j] * tb.x[j];
    const double s = r >= 0.0 ? 1.0 : -1.0;
    for (size_t j = 0; j < n; j++) tb.t[i][j] = s * p->e[i][j];
    const size_t a = n + i;
    tb.t[i][a] = 1.0;
    tb.lo[a] = 0.0;
    tb.hi[a] = INFINITY;
    tb.cost[a] = -1.0;
    tb.x[a] = 0.0;
    tb.basis[i] = a;
    tb.basic[a] = 1;
    tb.beta[i] = fabs(r);
  }
  if (simplex(&tb) != 0) return MSCR_LP_FAILED;
  double infeasibility = 0.0;
  for (size_t i = 0; i < m; i++)
    if (tb.basis[i] >= n) infeasibility += fabs(tb.beta[i]);
  if (infeasibility > LP_FEASIBLE_TOL) return MSCR_LP_INFEASIBLE;
  /* Phase two: the artificial variables stay at zero (a basic one is a degenerate row, held by its bounds). */
  int has_cost = 0;
  for (size_t j = 0; j < n; j++) {
    tb.cost[j] = p->c[j];
    has_cost |= p->c[j] != 0.0;
  }
  for (size_t i = 0; i < m; i++) {
    tb.cost[n + i] = 0.0;
    tb.hi[n + i] = 0.0;
  }
  if (has_cost && simplex(&tb) != 0) return MSCR_LP_FAILED;
  for (size_t j = 0; j < n; j++) {
    x[j] = tb.x[j];
    if (at_bound) at_bound[j] = !tb.basic[j];
  }
  for (size_t i = 0; i < m; i++) {
    const size_t b = tb.basis[i];
    if (b >= n) continue;
    /* A basic variable may sit a rounding error outside its bounds. */
    double v = tb.beta[i];
    if (v < tb.lo[b]) v = tb.lo[b];
    if (v > tb.hi[b]) v = tb.hi[b];
    x[b] = v;
  }
  return MSCR_LP_OPTIMAL;
}

/* Sweeps of the one-sided Jacobi SVD; it converges quadratically, in well under ten sweeps on these sizes. */
#define SVD_SWEEPS_MAX 60

/* The thin SVD of the rows x cols matrix u (row-major, rows >= cols, cols <= MSCR_LP_ROWS) in place by one-sided
 * Jacobi rotations: u becomes U (orthonormal columns, or zero ones for zero singular values), v (cols x cols) V, s
 * the singular values (unsorted). Written here rather than taken from GSL: it has no error path at all, so that no
 * input can reach GSL's error handler, and it is exact to rounding on these small matrices. */
static void jacobi_svd(size_t rows, size_t cols, double *u, double *v, double *s)
{
  for (size_t i = 0; i < cols; i++)
    for (size_t j = 0; j < cols; j++) v[i * cols + j] = i == j ? 1.0 : 0.0;
  for (int sweep = 0; sweep < SVD_SWEEPS_MAX; sweep++) {
    int rotated = 0;
    for (size_t p = 0; p + 1 < cols; p++)
      for (size_t q = p + 1; q < cols; q++) {
        double alpha = 0.0, beta = 0.0, gamma = 0.0;
        for (size_t i = 0; i < rows; i++) {
          alpha += u[i * cols + p] * u[i * cols + p];
          beta += u[i * cols + q] * u[i * cols + q];
          gamma += u[i * cols + p] * u[i * cols + q];
        }
        if (!(fabs(gamma) > DBL_EPSILON * sqrt(alpha * beta))) continue;
        rotated = 1;
        const double zeta = (beta - alpha) / (2.0 * gamma);
        const double t = (zeta >= 0.0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
        const double c = 1.0 / sqrt(1.0 + t * t), sn = c * t;
        for (size_t i = 0; i < rows; i++) {
          const double a = u[i * cols + p], b = u[i * cols + q];
          u[i * cols + p] = c * a - sn * b;
          u[i * cols + q] = sn * a + c * b;
        }
        for (size_t i = 0; i < cols; i++) {
          const double a = v[i * cols + p], b = v[i * cols + q];
          v[i * cols + p] = c * a - sn * b;
          v[i * cols + q] = sn * a + c * b;
        }
      }
    if (!rotated) break;
  }
  for (size_t j = 0; j < cols; j++) {
    double norm = 0.0;
    for (size_t i = 0; i < rows; i++) norm += u[i * cols + j] * u[i * cols + j];
    norm = sqrt(norm);
    s[j] = norm;
    for (size_t i = 0; i < rows; i++) u[i * cols + j] = norm > 0.0 ? u[i * cols + j] / norm : 0.0;
  }
}

size_t mscr_lp_min_norm(size_t r, size_t k, const double *m, const double *c, double *y, double rank_tol)
{
  if (k == 0) return 0;
  /* The SVD of M itself, or of its transpose, so that it has at least as many rows as columns. */
  const int transposed = r < k;
  const size_t rows = transposed ? k : r, cols = transposed ? r : k;
  double ub[MSCR_LP_ROWS * MSCR_LP_COLS], vb[MSCR_LP_ROWS * MSCR_LP_ROWS], sb[MSCR_LP_ROWS];
  for (size_t i = 0; i < r; i++)
    for (size_t j = 0; j < k; j++) {
      if (transposed)
        ub[j * cols + i] = m[i * k + j];
      else
        ub[i * cols + j] = m[i * k + j];
    }
  jacobi_svd(rows, cols, ub, vb, sb);
  double largest = 0.0;
  for (size_t q = 0; q < cols; q++) largest = fmax(largest, sb[q]);
  /* M = U S V^T (or M^T = U S V^T): y = V S^+ U^T c (or y = U S^+ V^T c). */
  const double cutoff = rank_tol * largest;
  size_t rank = 0;
  double coef[MSCR_LP_ROWS];
  for (size_t q = 0; q < cols; q++) {
    coef[q] = 0.0;
    if (!(sb[q] > cutoff) || sb[q] == 0.0) continue;
    rank++;
    double dot = 0.0;
    if (transposed)
      for (size_t i = 0; i < r; i++) dot += vb[i * cols + q] * c[i];
    else
      for (size_t i = 0; i < r; i++) dot += ub[i * cols + q] * c[i];
    coef[q] = dot / sb[q];
  }
  for (size_t j = 0; j < k; j++) {
    double sum = 0.0;
    if (transposed)
      for (size_t q = 0; q < cols; q++) sum += ub[j * cols + q] * coef[q];
    else
      for (size_t q = 0; q < cols; q++) sum += vb[j * cols + q] * coef[q];
    y[j] = sum;
  }
  return rank;
}

/* Singular values of A_F below this times the largest are dropped in the subproblems. */
#define QP_RANK_TOL 1e-12
/* A step shorter than this (relative to the currents' scale) is the subproblem's optimum. */
#define QP_STEP_TOL 1e-13
/* A multiplier of the wrong sign by less than this (relative) is taken as zero. */
#define QP_MULTIPLIER_TOL 1e-11

int mscr_lp_least_norm(size_t m, size_t n, const double *a, const double *c, const double *lo, const double *hi,
                       double *x, const unsigned char *at_bound)
{
  unsigned char held[MSCR_LP_COLS];
  double scale = 0.0;
  for (size_t k = 0; k < n; k++) {
    held[k] = at_bound[k];
    if (held[k]) x[k] = fabs(x[k] - lo[k]) <= fabs(x[k] - hi[k]) ? lo[k] : hi[k];
    if (isfinite(lo[k])) scale = fmax(scale, fabs(lo[k]));
    if (isfinite(hi[k])) scale = fmax(scale, fabs(hi[k]));
  }
  for (size_t k = 0; k < n; k++) scale = fmax(scale, fabs(x[k]));
  if (!(scale > 0.0)) scale = 1.0;
  const int cap = (int)(20 * n + 20);
  for (int iter = 0; iter < cap; iter++) {
    size_t free_index[MSCR_LP_COLS], nf = 0;
    for (size_t k = 0; k < n; k++)
      if (!held[k]) free_index[nf++] = k;
    double af[MSCR_LP_ROWS * MSCR_LP_COLS], cf[MSCR_LP_ROWS], y[MSCR_LP_COLS];
    for (size_t i = 0; i < m; i++) {
      cf[i] = c[i];
      for (size_t k = 0; k < n; k++)
        if (held[k]) cf[i] -= a[i * n + k] * x[k];
      for (size_t q = 0; q < nf; q++) af[i * nf + q] = a[i * n + free_index[q]];
    }
    mscr_lp_min_norm(m, nf, af, cf, y, QP_RANK_TOL);
    double step = 0.0;
    for (size_t q = 0; q < nf; q++) step = fmax(step, fabs(y[q] - x[free_index[q]]));
    if (step <= QP_STEP_TOL * scale) {
      for (size_t q = 0; q < nf; q++) x[free_index[q]] = y[q];
      /* The multipliers of the rows: y = A_F^T lambda; a held bound is right when the currents would rather go
       * beyond it, (A^T lambda)_k - x_k >= 0 at the upper bound and <= 0 at the lower. */
      double aft[MSCR_LP_COLS * MSCR_LP_ROWS], lambda[MSCR_LP_ROWS];
      for (size_t q = 0; q < nf; q++)
        for (size_t i = 0; i < m; i++) aft[q * m + i] = af[i * nf + q];
      if (nf > 0)
        mscr_lp_min_norm(nf, m, aft, y, lambda, QP_RANK_TOL);
      else
        for (size_t i = 0; i < m; i++) lambda[i] = 0.0;
      size_t worst = n;
      double worst_violation = QP_MULTIPLIER_TOL * scale;
      for (size_t k = 0; k < n; k++) {
        if (!held[k]) continue;
        double g = -x[k];
        for (size_t i = 0; i < m; i++) g += a[i * n + k] * lambda[i];
        const double violation = x[k] == hi[k] ? -g : g;
        if (violation > worst_violation) {
          worst_violation = violation;
          worst = k;
        }
      }
      if (worst == n) return 0;
      held[worst] = 0;
      continue;
    }
    double alpha = 1.0, block_at = 0.0;
    size_t block = n;
    for (size_t q = 0; q < nf; q++) {
      const size_t k = free_index[q];
      const double p = y[q] - x[k];
      double limit = INFINITY;
      if (p > 0.0 && isfinite(hi[k])) limit = (hi[k] - x[k]) / p;
      if (p < 0.0 && isfinite(lo[k])) limit = (lo[k] - x[k]) / p;
      if (limit < 0.0) limit = 0.0;
      if (limit < alpha) {
        alpha = limit;
        block = k;
        block_at = p > 0.0 ? hi[k] : lo[k];
      }
    }
    for (size_t q = 0; q < nf; q++) {
      const size_t k = free_index[q];
      x[k] = block == n ? y[q] : x[k] + alpha * (y[q] - x[k]);
    }
    if (block < n) {
      x[block] = block_at;
      held[block] = 1;
    }
  }
  return 1;
}
