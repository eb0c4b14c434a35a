/* Reach: the uniform field (B1, psi) whose free-tip equilibrium puts the tip on a target point. */
#ifndef MSCR_REACH_H
#define MSCR_REACH_H

#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  int reachable;      /* 1 when the tip lands on the target within tolerance */
  double field;       /* [T] B1 (of the solution, or of the nearest reachable tip) */
  double field_angle; /* [rad] psi in (-pi, pi] */
  double tip_x;       /* [m] the tip reached (the target, or the nearest reachable point) */
  double tip_y;       /* [m] */
  double tip_angle;   /* [rad] */
  double distance;    /* [m] from the tip to the target */
} mscr_reach_result;

/* A first guess for reach: a step-1 state near the answer, e.g. a sample of a workspace map. */
typedef struct {
  double field;       /* [T] */
  double field_angle; /* [rad] */
  double tip_angle;   /* [rad] of the step-1 state at that field */
} mscr_reach_seed;

typedef struct {
  double tolerance;   /* [m] the tip must land within this of the target. Default 1e-6. */
  double max_field;   /* [T] largest B1 allowed. Default 0.08. */
  const mscr_reach_seed *seeds; /* first guesses to search from instead of the built-in coarse picture of the
                                   workspace (for instance the samples of a workspace map nearest the target, one
                                   per separate region); NULL (default) for the built-in one. Not copied. */
  size_t n_seeds;     /* number of seeds; 0 (default) for the built-in ones */
} mscr_reach_spec;

void mscr_reach_spec_default(mscr_reach_spec *s);

/* Find (B1, psi) with B1 <= s->max_field whose step-1 tip lands on (target_x, target_y) [m]; among several, the one
 * with the smallest B1. The state of the answer goes to `state` when not NULL.
 * MSCR_OK when reachable; MSCR_EUNREACHABLE when not, with result holding the nearest reachable tip and its field;
 * MSCR_EFIELD for a finite s->max_field above p->max_field; MSCR_EINVAL for non-finite input, a max_field or
 * tolerance that is not positive, or a state of another size. */
mscr_status mscr_reach(const mscr_rod *rod, double target_x, double target_y, const mscr_reach_spec *s,
                       const mscr_params *p, mscr_scratch *w, mscr_reach_result *result, mscr_state *state);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_REACH_H */
