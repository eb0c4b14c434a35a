/* Reach: the uniform field (B1, psi) whose free-tip equilibrium puts the tip on a target point. */
#ifndef MSCR_REACH_H
#define MSCR_REACH_H

#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_status.h"
#include "mscr/mscr_system.h"
#include "mscr/mscr_workspace_map.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Where the first guesses of a reach came from. */
typedef enum {
  MSCR_REACH_GUESS_BUILTIN = 0, /* the built-in coarse picture of the workspace */
  MSCR_REACH_GUESS_SEEDS,       /* the caller's seeds (mscr_reach_spec.seeds) */
  MSCR_REACH_GUESS_MAP,         /* the workspace map's sample nearest the target (mscr_reach_with_map) */
  MSCR_REACH_GUESS_MAP_RETRIED  /* that sample missed, and the built-in guesses gave the answer */
} mscr_reach_guess;

typedef struct {
  int reachable;      /* 1 when the tip lands on the target within tolerance */
  double field;       /* [T] B1 (of the solution, or of the nearest reachable tip) */
  double field_angle; /* [rad] psi in (-pi, pi] */
  double tip_x;       /* [m] the tip reached (the target, or the nearest reachable point) */
  double tip_y;       /* [m] */
  double tip_angle;   /* [rad] */
  double distance;    /* [m] from the tip to the target */
  mscr_reach_guess guess; /* where the first guess of this answer came from */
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
  double map_retry_margin; /* [1] mscr_reach_with_map only: when the map's nearest sample misses the target, the
                              built-in first guesses are tried too if the map puts the target inside the reachable set
                              or within this many raster node spacings (map->cell) of its boundary, where that sample
                              may lie on the wrong side of an edge of the set. Default 2: the outline's accuracy
                              (mscr_workspace_map.h) is about 1.5 node spacings. At least 0. */
  const mscr_field_limit *field_limit; /* the navigation system's field limit at the clamp (mscr_field_limit_at_pose,
                              its directions in the clamp's frame), or NULL (default): |B1| <= max_field alone. With
                              a limit a field also keeps B1 <= the limit along its direction (mscr_field_cap): an
                              answer beyond it is no answer. Not copied. */
  double limit_azimuth;    /* [rad] the azimuth of the bending plane in which the planar reach works, for the limit's
                              direction (cos psi, sin psi cos alpha, sin psi sin alpha). Default 0 (the x-y plane);
                              the reach in space sets it to the target's. Finite. */
} mscr_reach_spec;

/* [1] the planner keeps this relative margin below the navigation system's largest field along a direction: the
 * backward model (mscr_system_currents) holds the current limits strictly, and a field exactly on the linear
 * programme's bound may lie a rounding error beyond them. */
#define MSCR_FIELD_CAP_MARGIN 1e-9

/* [T] the largest field the planner may use along the field angle psi [rad] in the bending plane of azimuth alpha
 * [rad]: max_field without a limit (limit NULL), else min(max_field, (1 - MSCR_FIELD_CAP_MARGIN)
 * mscr_field_limit_along(limit, direction)), 0 where the limit is undefined (NaN). The one rule of every planning
 * function that takes a field limit. */
double mscr_field_cap(const mscr_field_limit *limit, double max_field, double field_angle, double azimuth);

void mscr_reach_spec_default(mscr_reach_spec *s);

/* MSCR_OK when mscr_reach takes the spec: a finite, positive tolerance and max_field, a finite map_retry_margin >= 0,
 * seeds (when n_seeds > 0) that are not NULL and each finite with a field >= 0, and max_field at most p->max_field.
 * Otherwise MSCR_EINVAL (MSCR_EFIELD for the field limit alone) with a sentence naming the bad member. mscr_reach and
 * mscr_reach_with_map refuse with the same statuses. */
mscr_status mscr_reach_spec_check(const mscr_reach_spec *s, const mscr_params *p, char *why, size_t why_size);

/* Find (B1, psi) with B1 <= s->max_field whose step-1 tip lands on (target_x, target_y) [m]; among several, the one
 * with the smallest B1. The state of the answer goes to `state` when not NULL.
 * With s->field_limit, a solution whose B1 is above mscr_field_cap along its direction is no answer: the smallest
 * feasible one among the candidates stands (the search itself runs up to max_field, and each candidate's solution is
 * then held to the limit); a candidate beyond it offers, as its nearest feasible tip, the tip of its field cut to the
 * cap along its direction.
 * MSCR_OK when reachable; MSCR_EUNREACHABLE when not, with result holding the nearest reachable tip and its field;
 * MSCR_ECURRENT when the target is reached only by fields beyond the limit, with result holding the nearest feasible
 * tip found (reachable 0), as for MSCR_EUNREACHABLE;
 * MSCR_EINVAL or MSCR_EFIELD for a spec that mscr_reach_spec_check refuses; MSCR_EINVAL for a non-finite target, a
 * NULL argument, a scratch too small or a state of another size. */
mscr_status mscr_reach(const mscr_rod *rod, double target_x, double target_y, const mscr_reach_spec *s,
                       const mscr_params *p, mscr_scratch *w, mscr_reach_result *result, mscr_state *state);

/* mscr_reach with the workspace map of the rod's design (any grid, any K; map may be NULL) for its first guess: the
 * map's sample nearest the target seeds the search. When that misses and the map puts the target inside the
 * reachable set or within s->map_retry_margin node spacings of its boundary, the built-in first guesses are tried
 * as well and the better answer is kept: a hit over a miss, else the nearer tip. Farther out the nearest tip found
 * from the map's sample stands. Without a map, or with an inert one or one without samples, this is mscr_reach with
 * the built-in guesses. s->seeds is ignored (and not checked). result->guess says which guesses gave the answer.
 * Statuses as mscr_reach's. */
mscr_status mscr_reach_with_map(const mscr_rod *rod, const mscr_workspace_map *map, double target_x, double target_y,
                                const mscr_reach_spec *s, const mscr_params *p, mscr_scratch *w,
                                mscr_reach_result *result, mscr_state *state);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_REACH_H */
