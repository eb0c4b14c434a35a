/* Scratch memory of the solvers, allocated once per rod size so that no solve allocates. */
#ifndef MSCR_SCRATCH_H
#define MSCR_SCRATCH_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mscr_scratch mscr_scratch;

/* Scratch for rods of up to n_elements elements; NULL when out of memory or n_elements = 0.
 * A workspace is used by one call at a time: give each thread its own. */
mscr_scratch *mscr_scratch_alloc(size_t n_elements);

/* Free a workspace; NULL is a no-op. */
void mscr_scratch_free(mscr_scratch *w);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_SCRATCH_H */
