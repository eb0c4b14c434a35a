/* The discretised rod: K equal elements, each with its bending stiffness and magnetic moment per length. */
#ifndef MSCR_ROD_H
#define MSCR_ROD_H

#include <stddef.h>

#include "mscr/mscr_material.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  size_t n_elements;        /* K */
  size_t n_voxels;          /* number of design voxels; each spans K / n_voxels elements */
  double length;            /* [m] L */
  double ds;                /* [m] element length L / K */
  double *phi;              /* [1] volume fraction of each voxel, n_voxels values */
  double *stiffness;        /* [N m^2] EI_i of element i (0-based, element i + 1 of the paper); it sets the joint
                               between element i - 1 (the clamp for i = 0) and element i. INFINITY when rigid. */
  double *compliance;       /* [1/N] ds^2 / EI_i: the change of angle at joint i per newton of shear load carried
                               there (0 at a rigid joint). Derived from stiffness and ds by mscr_rod_set_design. */
  double *moment;           /* [N/T] AM_i = A M_i of element i: magnetic moment per unit length */
  unsigned char *rigid;     /* 1 where joint i is rigid: theta_i = theta_{i-1} exactly */
} mscr_rod;

/* A rod of n_voxels voxels and n_elements elements, every element unmagnetised and of zero stiffness until
 * mscr_rod_set_design fills it; NULL when out of memory, a size is 0 or n_elements is not a multiple of n_voxels.
 * Every mscr_*_alloc takes only what fixes the object's size and returns NULL on failure. */
mscr_rod *mscr_rod_alloc(size_t n_voxels, size_t n_elements);

/* Discretise a design of n_voxels volume fractions phi with K = p->elements elements: mscr_rod_alloc followed by
 * mscr_rod_set_design, with every input checked. Fails with MSCR_EINVAL (and a sentence in why) for an invalid
 * material, a phi that is not a valid volume fraction, no voxels, or K not a positive multiple of n_voxels;
 * MSCR_ENOMEM when out of memory. *rod is NULL on failure. */
mscr_status mscr_rod_from_design(const mscr_material *material, const double *phi, size_t n_voxels,
                                 const mscr_params *p, mscr_rod **rod, char *why, size_t why_size);

/* A deep copy of rod (its own arrays); NULL when out of memory or rod is NULL. */
mscr_rod *mscr_rod_clone(const mscr_rod *rod);

/* Refill an existing rod (from mscr_rod_alloc or mscr_rod_from_design with the same n_voxels and p->elements) with the design phi and the
 * given material, exactly as mscr_rod_alloc builds it, without allocating: the way to score many designs on one rod.
 * MSCR_EINVAL when the sizes do not match or a phi is not a valid volume fraction (the rod is then unchanged). */
mscr_status mscr_rod_set_design(mscr_rod *rod, const mscr_material *material, const double *phi,
                                const mscr_params *p);

/* Free a rod; NULL is a no-op. */
void mscr_rod_free(mscr_rod *rod);

/* Nonzero when the rod cannot bend at all or carries no magnetic moment (every joint rigid, or every element
 * unmagnetised): then every field leaves it straight. */
int mscr_rod_is_inert(const mscr_rod *rod);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_ROD_H */
