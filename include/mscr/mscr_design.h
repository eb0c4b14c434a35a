/* A catheter design and its file: the voxels' volume fractions, the material, and the navigation limits.
 * The same YAML file is read by the `mscr` tool (through this module) and by the ROS node (as private parameters). */
#ifndef MSCR_DESIGN_H
#define MSCR_DESIGN_H

#include <stddef.h>

#include "mscr/mscr_material.h"
#include "mscr/mscr_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The paper's optimum [0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1], the built-in default design. */
#define MSCR_DESIGN_DEFAULT_VOXELS 10
extern const double mscr_design_default_phi[MSCR_DESIGN_DEFAULT_VOXELS];

typedef struct {
  size_t n_voxels;        /* number of voxels */
  double *phi;            /* [1] volume fraction of each voxel, clamp first */
  mscr_material material; /* length, diameter, moduli */
  size_t elements;        /* K */
  double max_field;       /* [T] */
  double force_min;       /* [N] */
  double force_max;       /* [N] */
} mscr_design;

/* A design of n_voxels voxels, all phi = 0, with the default material, K = 100, 0.08 T, 0.1 N and 0.4 N;
 * NULL when out of memory or n_voxels = 0. */
mscr_design *mscr_design_alloc(size_t n_voxels);

/* The built-in default design (the paper's optimum). */
mscr_design *mscr_design_alloc_default(void);

void mscr_design_free(mscr_design *d);

/* MSCR_OK when every value is valid (each phi valid, material positive, K a positive multiple of the voxel count,
 * 0 < max_field, 0 < force_min <= force_max); otherwise MSCR_EINVAL with a sentence naming the bad value. */
mscr_status mscr_design_check(const mscr_design *d, char *why, size_t why_size);

/* Parse a comma-separated list of volume fractions ("0.2,0,1,1") into a newly allocated array (*phi, freed with
 * free()) of *n_voxels values. MSCR_EINVAL, with the bad item named, for an empty list, a non-number, NaN/inf or a
 * value that is not a valid volume fraction. */
mscr_status mscr_design_parse_phi(const char *text, double **phi, size_t *n_voxels, char *why, size_t why_size);

/* The same for a set of allowed values (a --phi-set), whose entries the sentences call values, not voxels. */
mscr_status mscr_design_parse_phi_set(const char *text, double **values, size_t *n_values, char *why, size_t why_size);

/* Read a design file (YAML: a flat mapping with keys design, length, diameter, matrix_shear_modulus,
 * particle_magnetization, elements, max_field, force_min, force_max; design is required, the others default).
 * Unknown keys are refused, so a typo is not silently ignored. MSCR_EIO when unreadable, MSCR_EFORMAT or MSCR_EINVAL
 * with the line and key in why. */
mscr_status mscr_design_load(const char *path, mscr_design **design, char *why, size_t why_size);

/* Write a design file that mscr_design_load and the node read back unchanged (values printed with round-trip
 * precision). Written to a temporary file beside path and renamed, so a failure leaves nothing half-written. */
mscr_status mscr_design_save(const char *path, const mscr_design *d, char *why, size_t why_size);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_DESIGN_H */
