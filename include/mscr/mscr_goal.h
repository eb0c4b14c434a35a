/* A goal: one rule for reaching a target, shared by the node and the tool.
 *
 * A target in the x-y plane, without a press, at the one advance the workspace map was computed for, is the planar
 * reach (mscr_reach_with_map), seeded by that map when there is one; anything else (a target out of the plane, a
 * press force, a range of advances or another advance) is the reach in space (mscr_space_reach). The front ends
 * decide nothing of this: they fill a goal spec and print the answer. */
#ifndef MSCR_GOAL_H
#define MSCR_GOAL_H

#include <stddef.h>

#include "mscr/mscr_catheter.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_reach.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_status.h"
#include "mscr/mscr_workspace_map.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  mscr_space_reach_spec space;   /* the advance range, press force, shaft and the planar reach spec (space.reach);
                                    the shaft must be the kit's */
  const mscr_workspace_map *map; /* the planar workspace map of the rod at map_advance, or NULL (default). Not
                                    copied. An inert map is the same as none. */
  double map_advance;            /* [m] the advance at which map was computed: the planar reach answers there.
                                    Default 0. */
} mscr_goal_spec;

/* Fill s with the defaults: mscr_space_reach_spec_default for the rod material m, no map, map_advance 0. */
void mscr_goal_spec_default(mscr_goal_spec *s, const mscr_material *m);

/* MSCR_OK when the spec is one mscr_goal_reach takes: a finite map_advance >= 0 and the space spec as
 * mscr_space_reach_spec_check wants it (its planar reach spec as mscr_reach_spec_check wants it, seeds aside: neither
 * reach uses them), for a planar goal as well. Otherwise MSCR_EINVAL (or MSCR_EFIELD for a field limit above
 * p->max_field) with a sentence naming the bad member. */
mscr_status mscr_goal_spec_check(const mscr_goal_spec *s, const mscr_params *p, char *why, size_t why_size);

typedef struct {
  mscr_space_reach_result reach; /* the answer; a planar answer has azimuth 0, z 0, the advance map_advance, the
                                    field vector in the x-y plane, no press (press_field and press_force 0) and
                                    reaches 1 (the one call of mscr_reach_with_map) */
  int planar;                    /* 1: answered by the planar reach (with the map when there is one) */
  mscr_reach_guess guess;        /* planar answers: where the first guess came from (MSCR_REACH_GUESS_BUILTIN for
                                    answers in space) */
} mscr_goal_result;

/* 1 when the goal is answered by the planar reach: target[2] == 0, no press (s->space.press_force == 0) and one
 * advance (advance_min == advance_max) equal to s->map_advance; 0 otherwise. */
int mscr_goal_is_planar(const double target[3], const mscr_goal_spec *s);

/* Reach target [m] with the kit c: by the planar reach with the map when mscr_goal_is_planar, else by the reach in
 * space on the kit (mscr_space_reach_on_kit). The answer is mscr_reach_with_map's (converted) or mscr_space_reach's,
 * to the bit. A planar goal allocates nothing (the kit is moved in place); a goal in space only the search's two small
 * tables of the coarse picture.
 * On MSCR_OK the kit is at out->reach.advance and c->free_state holds the answer's step-1 state (from the planar
 * reach, or a fresh ramp at the answer's field in its bending plane). Statuses as mscr_reach_with_map's and
 * mscr_space_reach's: MSCR_EUNREACHABLE with the nearest tip found, MSCR_EUNATTAINABLE (reached, but no answer
 * presses with the force) with the largest force available, MSCR_ECURRENT (with s->space.reach.field_limit: reached
 * or pressing only beyond the navigation system's limit) with the nearest feasible tip or the largest force within
 * the limit; MSCR_EINVAL or MSCR_EFIELD with a sentence for what
 * mscr_goal_spec_check refuses, a non-finite target, a shaft that is not the kit's, an advance beyond the kit's
 * longest (refused before any search), and what mscr_space_reach refuses (a target on the clamp, in space); the
 * solvers' statuses with a sentence when a search or the answer's state fails. */
mscr_status mscr_goal_reach(mscr_catheter *c, const double target[3], const mscr_goal_spec *s, const mscr_params *p,
                            mscr_goal_result *out, char *why, size_t why_size);

/* The words both front ends print for where a planar reach's first guess came from: "built-in", "seeds", "map" or
 * "map, then built-in" ("unknown" for a value outside the enum). */
const char *mscr_reach_guess_name(mscr_reach_guess g);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_GOAL_H */
