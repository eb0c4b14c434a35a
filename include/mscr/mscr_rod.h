/* The discretised rod: K equal elements, each with its bending stiffness and magnetic moment per length, and, when the
 * catheter is advanced, the free shaft between the clamp and the magnetic portion. */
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
  size_t n_elements;    /* all elements: the shaft's n_shaft, then the magnetic portion's K */
  size_t n_voxels;      /* number of design voxels; each spans K / n_voxels elements */
  double length;        /* [m] L, the magnetic portion */
  double ds;            /* [m] element length L / K of the magnetic portion */
  size_t n_shaft;       /* the leading elements 0 .. n_shaft - 1 that belong to a soft shaft (0 without one) */
  double shaft_ds;      /* [m] length of each shaft element, advance / n_shaft (0 without a soft shaft) */
  double advance;       /* [m] s: how far the shaft reaches beyond the clamp (0: the paper's rod) */
  double offset;        /* [m] x of the magnetic portion's base when a rigid shaft is advanced (= advance);
                           0 otherwise */
  mscr_scheme scheme;   /* the discretisation the joints below follow (mscr_params.scheme of the design) */
  double *phi;          /* [1] volume fraction of each voxel, n_voxels values */
  double *stiffness;    /* [N m^2] EI_i of element i (0-based, element i + 1 of the paper); INFINITY when rigid */
  double *bending;      /* [N m^2] joint i's spring, between element i - 1 (the clamp for i = 0) and element i, as
                           the EI of element i: the spring constant is bending[i] / l_i, l_i the element's length
                           (ds, or shaft_ds on the shaft). The paper's scheme: EI_i. The second-order scheme: the two
                           half elements in series, l_i / (l_{i-1} / (2 EI_{i-1}) + l_i / (2 EI_i)), and 2 EI_0 at
                           the clamp. INFINITY at a rigid joint. */
  double *compliance;   /* [1/N] l_i ds / bending[i]: the change of angle at joint i per newton of shear load carried
                           there, times ds (0 at a rigid joint). */
  double *moment;       /* [N/T] AM_i = A M_i of element i: magnetic moment per unit length */
  unsigned char *rigid; /* 1 where joint i is rigid: theta_i = theta_{i-1} exactly. The paper's scheme: element i is
                           a rigid magnet. The second-order scheme: elements i - 1 and i both are (element 0 alone at
                           the clamp). */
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

/* The catheter's non-magnetic shaft, which leaves the clamp along +x when the catheter is advanced. */
typedef struct {
  double shear_modulus; /* [Pa] G_s. Default: the matrix's G0 (the unfilled matrix). */
  double diameter;      /* [m] D_s. Default: the rod's diameter. */
  int rigid;            /* 1: the shaft does not bend, and advancing it only translates the magnetic portion along
                           +x. Default 0. */
} mscr_shaft;

/* Fill s with the defaults documented above, for the rod material m. */
void mscr_shaft_default(mscr_shaft *s, const mscr_material *m);

/* MSCR_OK when the shaft's modulus and diameter are finite and positive; otherwise MSCR_EINVAL with a sentence. */
mscr_status mscr_shaft_check(const mscr_shaft *s, char *why, size_t why_size);

/* 1 when a and b are the same shaft: the same modulus and diameter, both rigid or both soft. */
int mscr_shaft_equal(const mscr_shaft *a, const mscr_shaft *b);

/* Largest advance [m] a rod takes: 100 times its magnetic portion's length. */
#define MSCR_ADVANCE_MAX_LENGTHS 100.0

/* The most elements a rod (the plain rod's K and the shaft's) may have: mscr_rod_advance, the catheter kit and every
 * entry point that advances a rod refuse more. The default rod (K = 100 over 30 mm) takes advances up to 570 mm; an
 * advance of 20 mm makes 167 elements. */
#define MSCR_ELEMENTS_MAX 2000

/* The shortest element of a soft shaft, as a fraction of the magnetic portion's element length ds: an advance below
 * MSCR_SHAFT_ELEMENT_MIN ds is the plain rod (advance 0), so that answers are continuous in the advance. Its joint at
 * the clamp is ds / length times stiffer than the portion's; the solvers' verdicts stay those of the plain rod down
 * to about 1e-150 ds (test/core/test_catheter.c), where the squares of that stiffness overflow (and a subnormal
 * advance failed outright). 1e-12 ds is far above that and moves the tip by no more than rounding does. */
#define MSCR_SHAFT_ELEMENT_MIN 1e-12

/* The elements of the plain rod `plain` advanced by `advance` [m] on `shaft`, as mscr_rod_advance builds it: K, and
 * for a soft shaft advanced by at least MSCR_SHAFT_ELEMENT_MIN ds, ceil(advance / ds) more (the one place this count
 * is computed). SIZE_MAX for a NULL argument or an advance that is not finite. */
size_t mscr_rod_elements_at(const mscr_rod *plain, const mscr_shaft *shaft, double advance);

/* The rod `rod` (a plain one, without an advance) advanced by s [m] on the shaft: a soft shaft puts
 * n = ceil(s / ds) elements of length s / n (at most ds, so about the magnetic portion's element length) with no
 * magnetic moment and the stiffness 3 G_s pi D_s^4 / 64 between the clamp and the magnetic portion; a rigid shaft
 * translates the magnetic portion by s along +x. s = 0, and on a soft shaft any s below MSCR_SHAFT_ELEMENT_MIN ds,
 * gives a copy of rod (advance 0). *out is a new rod (free it with mscr_rod_free); MSCR_EINVAL with a sentence for a
 * rod that is already advanced, an s that is negative, not finite or above MSCR_ADVANCE_MAX_LENGTHS rod lengths, a
 * rod of more than MSCR_ELEMENTS_MAX elements (the sentence names the advance, the count and the bound), or a shaft
 * that mscr_shaft_check refuses; MSCR_ENOMEM. */
mscr_status mscr_rod_advance(const mscr_rod *rod, const mscr_shaft *shaft, double s, mscr_rod **out, char *why,
                             size_t why_size);

/* [m] x of the unloaded tip: the magnetic portion's length, behind the advance. */
static inline double mscr_rod_unloaded_tip(const mscr_rod *rod)
{
  return rod->offset + (double)rod->n_shaft * rod->shaft_ds + rod->length;
}

/* [m] length of element i. */
static inline double mscr_rod_element_length(const mscr_rod *rod, size_t i)
{
  return i < rod->n_shaft ? rod->shaft_ds : rod->ds;
}

/* Refill an existing rod (from mscr_rod_alloc or mscr_rod_from_design with the same n_voxels and p->elements) with the
 * design phi and the given material, exactly as mscr_rod_alloc builds it, without allocating: the way to score many
 * designs on one rod. MSCR_EINVAL when the sizes do not match or a phi is not a valid volume fraction (the rod is then
 * unchanged). */
mscr_status mscr_rod_set_design(mscr_rod *rod, const mscr_material *material, const double *phi, const mscr_params *p);

/* Free a rod; NULL is a no-op. */
void mscr_rod_free(mscr_rod *rod);

/* Nonzero when the rod cannot bend at all or carries no magnetic moment (every joint rigid, or every element
 * unmagnetised): then every field leaves it straight. */
int mscr_rod_is_inert(const mscr_rod *rod);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_ROD_H */
