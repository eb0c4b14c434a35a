/* Step 2: the tip pinned where step 1 left it, the field raised at the same direction, and the contact force. */
#ifndef MSCR_CONTACT_H
#define MSCR_CONTACT_H

#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_status.h"
#include "mscr/mscr_scratch.h"

#ifdef __cplusplus
extern "C" {
#endif

/* From the step-1 equilibrium `start` (field B1 at angle psi), pin the tip and follow the branch from B2 = B1 (zero
 * force) up to B2 = field2 [T] >= B1 at the same psi. out receives the pinned state, its contact force on the tip
 * (force_x, force_y) [N] and its stability.
 * MSCR_EINVAL for a non-finite field2, field2 < B1 or a start that is not a step-1 state; MSCR_EFIELD above
 * p->max_field; MSCR_ESINGULAR when start is the straight rod (psi = 0 or pi below buckling), whose axial contact
 * force the inextensible model leaves undetermined; MSCR_EFOLD when the branch ends at a fold before field2: out then holds the last equilibrium before
 * the fold (out->field is the largest B2 reached); MSCR_EMAXITER when the continuation fails. */
mscr_status mscr_contact_solve(const mscr_rod *rod, const mscr_state *start, double field2, const mscr_params *p,
                               mscr_scratch *w, mscr_state *out);

/* One continuation step of a pinned state to a neighbouring field at the same pin and direction (the step-2 analogue
 * of mscr_shape_continue). MSCR_EFOLD (out untouched) when the branch folds in between; MSCR_EINVAL for a NaN,
 * infinite or negative field2 or a start that is not pinned; MSCR_EFIELD above p->max_field. */
mscr_status mscr_contact_continue(const mscr_rod *rod, const mscr_state *from, double field2, const mscr_params *p,
                                  mscr_scratch *w, mscr_state *out);

/* [N] magnitude of the contact force of a state. */
double mscr_contact_force(const mscr_state *state);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_CONTACT_H */
