/* The design score of the paper: the largest step-1 tip angle whose step-2 contact force lies in the clinical band. */
#ifndef MSCR_SCORE_H
#define MSCR_SCORE_H

#include <stddef.h>

#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_status.h"
#include "mscr/mscr_scratch.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The revision of the solver arithmetic behind mscr_score: raised whenever a change of the solvers alters the
 * score of some design, if only in its last digits. A certify checkpoint records it, so that a run is never resumed
 * with scores of another revision. */
#define MSCR_SCORE_REVISION 2

typedef struct {
  double field2;      /* [T] step-2 field B2. Default 0.08. */
  double field_angle; /* [rad] field direction psi of both steps. Default pi. */
  double force_min;   /* [N] lower edge of the contact force band. Default 0.1. */
  double force_max;   /* [N] upper edge of the contact force band. Default 0.4. */
  double edge_tol;    /* [T] the feasible band's edges in B1 are located to this. Default 1e-6. */
  double grid_step;   /* [T] spacing of the B1 sweep that brackets the band edges before they are refined.
                         Default 2e-3. */
} mscr_score_spec;

typedef struct {
  int feasible;       /* 1 when some B1 in [0, B2] gives force_min <= R <= force_max */
  double score;       /* [rad] largest step-1 tip angle over the feasible B1; 0 when infeasible */
  double field1;      /* [T] the B1 that attains it (0 when infeasible) */
  double force;       /* [N] the contact force R at that B1 (0 when infeasible) */
  unsigned contact_solves; /* step-2 solves (one per B1 evaluated) */
  unsigned contact_folds;  /* of these, branches that ended at a fold before B2 (infeasible B1) */
  unsigned contact_failures; /* of these, solves that did not converge (counted infeasible) */
  int reswept;     /* 1 when the warm-started sweep's answer failed the check from its own B1's ramp and the sweep
                      was repeated with the ramp alone */
  int below_floor; /* mscr_score_above only: 1 when the score was proven to be below the floor and not computed
                      (feasible, score, field1 and force are then 0) */
} mscr_score_result;

/* Fill s with the paper's values documented above. */
void mscr_score_spec_default(mscr_score_spec *s);

/* MSCR_OK when the spec is finite and consistent (0 < force_min <= force_max, 0 < field2, steps > 0) and field2 is
 * within p->max_field; otherwise MSCR_EFIELD (a finite field2 above p->max_field) or MSCR_EINVAL, with a sentence in
 * why. */
mscr_status mscr_score_spec_check(const mscr_score_spec *s, const mscr_params *p, char *why, size_t why_size);

/* Score a rod. An infeasible design is a result (feasible = 0, MSCR_OK), not an error. A B1 whose step-2 branch
 * folds before B2 is infeasible, as is B1 = 0 at psi = pi (a straight rod has no tip angle to offer).
 * B1 is swept downward from B2 on a grid of spacing grid_step; every change of feasibility between grid points is
 * refined to edge_tol. When the step-1 tip angle rises monotonically with B1 (checked on the traced branch), nothing
 * below the highest feasible B1 can score more and the sweep stops there; otherwise every grid point is visited.
 * MSCR_EINVAL or MSCR_EFIELD for what mscr_score_spec_check refuses, a NULL argument or a scratch too small;
 * a solver status when the branch cannot be traced. Every failure puts a sentence in why (when not NULL). */
mscr_status mscr_score(const mscr_rod *rod, const mscr_score_spec *s, const mscr_params *p, mscr_scratch *w,
                       mscr_score_result *result, char *why, size_t why_size);

/* A bound on |theta_L| of every step-1 equilibrium at any field up to b [T], in any direction: the scheme turns
 * joint i by ds^2 / EI_i * b * sum_{q >= i} AM_q sin(psi - theta_q), and |sin| <= 1, so |theta_L| <= b sum_i
 * ds^2 / EI_i sum_{q >= i} AM_q. It needs no solve, holds on every branch, stable or not, and is reached in the
 * limit of small fields perpendicular to the rod. */
double mscr_score_tip_angle_bound(const mscr_rod *rod, double b);

/* As mscr_score, but stop as soon as the score is proven to be below floor [rad]; then below_floor = 1 and nothing
 * else is reported. Two bounds, both exact consequences of the scheme:
 *  - before any solve: the scheme turns joint i by ds^2 / EI_i * b * sum_{q >= i} AM_q sin(psi - theta_q), so no
 *    step-1 state at a field up to B2 has a tip angle above B2 sum_i ds^2 / EI_i sum_{q >= i} AM_q;
 *  - the monotone sweep's own: when the traced tip angle never decreases as B1 rises, no B1 below a sampled one
 *    scores more than its tip angle, so the sweep stops at the first grid point whose angle is below the floor
 *    (after the edge search between it and the grid point above, which may still hold a feasible edge above the
 *    floor). A stop is only trusted when the sweep with the ramp alone (mscr_score's fallback) stops too; otherwise
 *    mscr_score decides.
 * A result that is not below the floor is mscr_score's, bit for bit: the same samples in the same order. On a
 * branch whose tip angle is not monotone only the first bound applies. floor = -INFINITY is mscr_score.
 * Statuses and sentences as mscr_score, and MSCR_EINVAL for a NaN floor. */
mscr_status mscr_score_above(const mscr_rod *rod, const mscr_score_spec *s, double floor, const mscr_params *p,
                             mscr_scratch *w, mscr_score_result *result, char *why, size_t why_size);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_SCORE_H */
