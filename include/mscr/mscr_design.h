/* A catheter design and its file: the voxels' volume fractions, the material, and the navigation limits.
 * The same YAML file is read by the `mscr` tool (through this module) and by the ROS node (as private parameters). */
#ifndef MSCR_DESIGN_H
#define MSCR_DESIGN_H

#include <stddef.h>

#include "mscr/mscr_material.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The paper's optimum [0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1], the built-in default design. */
#define MSCR_DESIGN_DEFAULT_VOXELS 10
extern const double mscr_design_default_phi[MSCR_DESIGN_DEFAULT_VOXELS];

typedef struct {
  size_t n_voxels;            /* number of voxels */
  double *phi;                /* [1] volume fraction of each voxel, clamp first */
  mscr_material material;     /* length, diameter, moduli */
  size_t elements;            /* K */
  double max_field;           /* [T] */
  double force_min;           /* [N] */
  double force_max;           /* [N] */
  double advance;             /* [m] s >= 0: the shaft's length beyond the clamp (mscr_rod_advance); 0, the paper */
  double shaft_shear_modulus; /* [Pa] G_s of a soft shaft; 0 for the default, the matrix's G0 */
  double shaft_diameter;      /* [m] D_s of a soft shaft; 0 for the default, the rod's diameter */
  int shaft_rigid;            /* 1: the shaft does not bend (advancing translates the magnetic portion); default 0 */
  int scheme;                 /* the finite-difference scheme, an mscr_scheme, or MSCR_DESIGN_SCHEME_BY_USE (the
                                 default): each use's own, MSCR_SCHEME_NAVIGATION or MSCR_SCHEME_DESIGN */
} mscr_design;

/* The scheme of a design that names none: each use takes its own (mscr_design_scheme). */
#define MSCR_DESIGN_SCHEME_BY_USE (-1)

/* The scheme a use of the design solves with: the design's when it names one, else by_use (MSCR_SCHEME_NAVIGATION
 * or MSCR_SCHEME_DESIGN). */
mscr_scheme mscr_design_scheme(const mscr_design *d, mscr_scheme by_use);

/* A design of n_voxels voxels, all phi = 0, with the default material, K = 100, 0.08 T, 0.1 N and 0.4 N, no advance,
 * the default soft shaft and no scheme of its own; NULL when out of memory or n_voxels = 0. */
mscr_design *mscr_design_alloc(size_t n_voxels);

/* The built-in default design (the paper's optimum). */
mscr_design *mscr_design_alloc_default(void);

void mscr_design_free(mscr_design *d);

/* MSCR_OK when every value is valid (each phi valid, material positive, K a positive multiple of the voxel count,
 * 0 < max_field, 0 < force_min <= force_max, the shaft as mscr_shaft_check and the advance as mscr_rod_advance
 * want them); otherwise MSCR_EINVAL with a sentence naming the bad value. */
mscr_status mscr_design_check(const mscr_design *d, char *why, size_t why_size);

/* The shaft of the design, its defaults (a 0 modulus or diameter) resolved against its material. */
void mscr_design_shaft(const mscr_design *d, mscr_shaft *shaft);

/* Parse a comma-separated list of volume fractions ("0.2,0,1,1") into a newly allocated array (*phi, freed with
 * free()) of *n_voxels values. MSCR_EINVAL, with the bad item named, for an empty list, a non-number, NaN/inf or a
 * value that is not a valid volume fraction. */
mscr_status mscr_design_parse_phi(const char *text, double **phi, size_t *n_voxels, char *why, size_t why_size);

/* The same for a set of allowed values (a --phi-set), whose entries the sentences call values, not voxels. */
mscr_status mscr_design_parse_phi_set(const char *text, double **values, size_t *n_values, char *why, size_t why_size);

/* The keys of a design file, which are also the node's design parameters. */
typedef enum {
  MSCR_DESIGN_KEY_PHI_LIST, /* a list of volume fractions, clamp first (each checked by mscr_design_check) */
  MSCR_DESIGN_KEY_NUMBER,   /* a positive finite number */
  MSCR_DESIGN_KEY_COUNT,    /* a positive whole number */
  MSCR_DESIGN_KEY_LENGTH,   /* a finite number >= 0 (advance) */
  MSCR_DESIGN_KEY_SWITCH,   /* true or false in a file; 1 or 0 as a number */
  MSCR_DESIGN_KEY_SCHEME    /* a scheme's name, paper or second-order (mscr_scheme_parse); never a number */
} mscr_design_key_kind;

typedef struct {
  const char *name;        /* "max_field" */
  mscr_design_key_kind kind;
  const char *unit;        /* SI unit, "" for none: "T" */
  const char *description; /* what it is, in a few words, for comments and errors */
  int required;            /* 1 when a design file must give it (design); the others default as mscr_design_alloc */
  int optional;            /* 1 when mscr_design_save writes it only when it is not at its default (the shaft's
                              keys), so that a design without an advance is written as before they existed */
} mscr_design_key;

/* Every key, in the order a design file lists them. */
#define MSCR_DESIGN_KEYS 14
extern const mscr_design_key mscr_design_keys[MSCR_DESIGN_KEYS];

/* The key named by the n characters at name (not NUL-terminated), or NULL when there is none. */
const mscr_design_key *mscr_design_key_find(const char *name, size_t n);

/* Set the value of a number, count, length or switch key (not design) from a number. MSCR_EINVAL with a sentence
 * naming the key when it is unknown, the phi list or the scheme, the value is not positive and finite (a length: negative or not
 * finite; a switch: neither 0 nor 1), or a count's value is not whole. */
mscr_status mscr_design_set_number(mscr_design *d, const char *key, double value, char *why, size_t why_size);

/* The same from the n characters at text, read strictly (mscr_number.h: a count's text is digits only, a switch's
 * is true or false, a scheme's one of its names): MSCR_EFORMAT with a sentence when the text is not a value of that kind, MSCR_EINVAL as above. */
mscr_status mscr_design_set_text(mscr_design *d, const char *key, const char *text, size_t n, char *why,
                                 size_t why_size);

/* Read a design file (YAML: a flat mapping with the keys of mscr_design_keys; design is required, the others
 * default).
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
