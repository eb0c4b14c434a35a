/* Private: the advanced rod built in place, for the catheter kit and the solvers' callers that hold several advances
 * at once (the path follower). */
#ifndef MSCR_CORE_ADVANCE_H
#define MSCR_CORE_ADVANCE_H

#include <stddef.h>

#include "mscr/mscr_catheter.h"
#include "mscr/mscr_rod.h"

/* The checks of mscr_rod_advance: MSCR_OK, or MSCR_EINVAL with its sentence. */
mscr_status mscr_rod_advance_check(const mscr_rod *rod, const mscr_shaft *shaft, double s, char *why, size_t why_size);

/* A rod of n_voxels voxels whose arrays hold capacity elements (its members are filled by mscr_rod_fill_advanced);
 * NULL when out of memory or a size is 0. Free it with mscr_rod_free. */
mscr_rod *mscr_rod_alloc_room(size_t n_voxels, size_t capacity);

/* Fill r (arrays of at least mscr_rod_elements_at(rod, shaft, s) elements, n_voxels as rod's) with rod advanced by s,
 * exactly as mscr_rod_advance builds it and without allocating; the arguments as mscr_rod_advance_check accepts
 * them. */
void mscr_rod_fill_advanced(mscr_rod *r, const mscr_rod *rod, const mscr_shaft *shaft, double s);

/* Joints from .. to - 1 of r (bending, compliance, rigid) from its elements' stiffness and lengths, by its scheme:
 * joint i needs elements i - 1 and i. The one place the schemes' springs are written. */
void mscr_rod_joints(mscr_rod *r, size_t from, size_t to);

/* Slot i (< MSCR_CATHETER_SLOTS) of the kit's spare rods filled in place with the rod at advance (in [0, the kit's
 * advance_max]); the kit's own rod and states are left alone. */
mscr_rod *mscr_catheter_slot_rod(mscr_catheter *c, unsigned i, double advance);

#endif /* MSCR_CORE_ADVANCE_H */
