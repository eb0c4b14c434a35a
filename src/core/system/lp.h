/* Private: the small dense programmes of the navigation system: a bounded-variable simplex for its linear programmes
 * (feasibility and the largest field along a direction), the least-norm currents within a box (an active-set
 * quadratic programme) and minimum-norm solutions by the SVD. All work in arrays on the stack: nothing allocates. */
#ifndef MSCR_CORE_SYSTEM_LP_H
#define MSCR_CORE_SYSTEM_LP_H

#include <stddef.h>

#include "system_private.h"

/* Rows and columns of the programmes: the field and gradient rows, and the currents with t. */
#define MSCR_LP_ROWS MSCR_SYSTEM_ROWS
#define MSCR_LP_COLS (MSCR_SYSTEM_COILS_MAX + 1)

/* maximise c . x subject to e x = f (m rows), lo <= x <= hi (lo finite, hi finite or INFINITY). Rows are scaled by
 * the caller to coefficients of order one; the tolerances are relative to that. */
typedef struct {
  size_t m, n;
  double e[MSCR_LP_ROWS][MSCR_LP_COLS];
  double f[MSCR_LP_ROWS];
  double lo[MSCR_LP_COLS];
  double hi[MSCR_LP_COLS];
  double c[MSCR_LP_COLS]; /* all zero: feasibility only */
} mscr_lp;

typedef enum {
  MSCR_LP_OPTIMAL = 0, /* x optimal (for c = 0: feasible) */
  MSCR_LP_INFEASIBLE,  /* no x satisfies the constraints (to the tolerance) */
  MSCR_LP_FAILED       /* the iteration cap was reached or the programme is unbounded: x not written */
} mscr_lp_result;

/* Solve; x (n values) is written when MSCR_LP_OPTIMAL. at_bound (may be NULL; n values) is set to 1 for the
 * variables that the solution holds at a bound (the nonbasic ones), 0 for the others. */
mscr_lp_result mscr_lp_solve(const mscr_lp *p, double *x, unsigned char *at_bound);

/* The minimum-norm least-squares solution y (k values) of M y = c, M r x k row-major with min(r, k) <= MSCR_LP_ROWS
 * and max(r, k) <= MSCR_LP_COLS; singular values below rank_tol times the largest are dropped. Returns the rank
 * kept. */
size_t mscr_lp_min_norm(size_t r, size_t k, const double *m, const double *c, double *y, double rank_tol);

/* The least-norm x of (1/2) sum x_k^2 subject to a x = c (m rows, a m x n row-major), lo <= x <= hi, from the
 * feasible start x (overwritten by the answer) whose at_bound flags name the variables held at a bound (from
 * mscr_lp_solve). The primal active-set method: the free variables take the minimum-norm solution with the others
 * held, a bound is freed when its multiplier has the wrong sign, and a step stops at the first bound it meets. Returns
 * 0 at the optimum, 1 when the iteration cap stopped it (x is then feasible, not minimal: the degenerate case where
 * the answer is a single point of the box). */
int mscr_lp_least_norm(size_t m, size_t n, const double *a, const double *c, const double *lo, const double *hi,
                       double *x, const unsigned char *at_bound);

#endif /* MSCR_CORE_SYSTEM_LP_H */
