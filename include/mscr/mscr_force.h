/* Force: the field rise B2 from a step-1 state that presses on the wall with a given contact force. */
#ifndef MSCR_FORCE_H
#define MSCR_FORCE_H

#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_status.h"
#include "mscr/mscr_system.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  int attainable;     /* 1 when R(B2) = the requested force for some B2 in [B1, max_field] */
  double field2;      /* [T] that B2, or the B2 of the largest force available */
  double force;       /* [N] R at field2 */
  double force_x;     /* [N] contact force on the tip */
  double force_y;     /* [N] */
} mscr_force_result;

/* From the step-1 state `start` (B1, psi), find B2 in [B1, max_field] [T] with contact force R(B2) = force [N]
 * (to 1e-9 N). The step-2 state goes to `state` when not NULL.
 * MSCR_OK when attainable; MSCR_EUNATTAINABLE when R stays below it up to max_field or up to a fold of the branch,
 * with result holding the largest R available; MSCR_EFIELD for a finite max_field above p->max_field; MSCR_EINVAL
 * for non-finite input, force <= 0, max_field below B1, or a state of another size. */
mscr_status mscr_force(const mscr_rod *rod, const mscr_state *start, double force, double max_field,
                       const mscr_params *p, mscr_scratch *w, mscr_force_result *result, mscr_state *state);

/* mscr_force within the navigation system's field limit at the clamp: B2 in [B1, cap] with cap = mscr_field_cap(limit,
 * max_field, start->field_angle, azimuth), azimuth [rad] the bending plane's (the step-2 field keeps the step-1
 * direction, so the limit is one number). limit NULL: mscr_force itself. MSCR_ECURRENT when the force is not
 * attained by cap but is by max_field (result and state hold the capped answer: the largest force within the limit),
 * or when B1 itself is above the cap (result zero but field2 = cap); otherwise mscr_force's statuses with the cap for
 * max_field. */
mscr_status mscr_force_within(const mscr_rod *rod, const mscr_state *start, double force, double max_field,
                              const mscr_field_limit *limit, double azimuth, const mscr_params *p, mscr_scratch *w,
                              mscr_force_result *result, mscr_state *state);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_FORCE_H */
