/* Step 1: the free-tip equilibrium in a uniform field, on the quasi-static branch reached by ramping the field from
 * zero at a fixed direction. */
#ifndef MSCR_SHAPE_H
#define MSCR_SHAPE_H

#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_status.h"
#include "mscr/mscr_scratch.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Ramp the field from 0 to `field` [T] at direction `field_angle` [rad] and store the equilibrium in out.
 * At field_angle = pi exactly the straight rod stays an equilibrium; past the buckling field the state is the bent one
 * with theta > 0 (the limit field_angle -> pi from below). When the branch folds (snap-through), the state jumps to
 * the stable equilibrium the rod snaps to, as a slowly rising field would make it.
 * MSCR_EINVAL for a NaN, infinite or negative field, a non-finite angle, or a state of another size;
 * MSCR_EFIELD above p->max_field; MSCR_EMAXITER if the continuation fails (out then holds the last equilibrium). */
mscr_status mscr_shape_solve(const mscr_rod *rod, double field, double field_angle, const mscr_params *p,
                             mscr_scratch *w, mscr_state *out);

/* One continuation step: from the step-1 equilibrium `from`, solve at the neighbouring field (field, field_angle).
 * Cheaper than mscr_shape_solve when the field changes little; the result is on the same branch as long as that
 * branch does not fold in between (in which case MSCR_EFOLD is returned and out is untouched).
 * from and out may be the same state. Refusals as mscr_shape_solve (MSCR_EFIELD above p->max_field, MSCR_EINVAL for a
 * NaN, infinite or negative field), and MSCR_EINVAL for a from that is pinned or of another size. */
mscr_status mscr_shape_continue(const mscr_rod *rod, const mscr_state *from, double field, double field_angle,
                                const mscr_params *p, mscr_scratch *w, mscr_state *out);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_SHAPE_H */
