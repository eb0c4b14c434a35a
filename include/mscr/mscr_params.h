/* Numerical parameters of the solvers: discretisation, tolerances, iteration caps, step sizes and field limits. */
#ifndef MSCR_PARAMS_H
#define MSCR_PARAMS_H

#include <stddef.h>

#include "mscr/mscr_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* [T] The default field limit, that of a clinical navigation system: the default of max_field below, and of the field
 * limits and B2 that the specs of reach, the score and the maps take from it. */
#define MSCR_MAX_FIELD_DEFAULT 0.08

/* The finite-difference scheme (docs/model.md, "Two discretisations"). Both have the same unknowns (an angle per
 * element), the same magnetic and positional sums, and the same cost; they differ in the joints' springs.
 *  - MSCR_SCHEME_PAPER: the paper's Eq. 9, joint i a spring EI_i / ds between element i - 1 (the clamp for i = 0)
 *    and element i. First order in 1/K: at K = 100 the tip is up to 0.31 mm (the default design) and 0.54 mm (a
 *    uniform rod) from the continuum limit over 5 to 80 mT, against 3.6 and 1.3 um in the second-order scheme
 *    (bench_accuracy, docs/model.md).
 *  - MSCR_SCHEME_SECOND_ORDER: the element angles are those of the elements' midpoints, so the spring between two
 *    midpoints is the series of the two half elements, l_{i-1} / (2 EI_{i-1}) + l_i / (2 EI_i), and the clamp's is
 *    half an element, l_0 / (2 EI_0). Second order in 1/K for the tip, the tip angle, the contact force and the
 *    buckling field, with voxel jumps and rigid magnets. */
typedef enum { MSCR_SCHEME_PAPER = 0, MSCR_SCHEME_SECOND_ORDER = 1 } mscr_scheme;

/* The scheme of each use, the one rule the tool and the node follow when neither the user nor the design file names
 * one: navigation answers (shape, contact, equilibria, reach, force, paths, maps and every service of the node) are
 * as near the real rod as the cost allows; the paper's objective (score, design, certify, the GA) keeps the paper's
 * scheme, so that its figures (161.6 deg) stay reproducible. */
#define MSCR_SCHEME_NAVIGATION MSCR_SCHEME_SECOND_ORDER
#define MSCR_SCHEME_DESIGN MSCR_SCHEME_PAPER

/* "paper" or "second-order"; NULL for a value that is not a scheme. */
const char *mscr_scheme_name(mscr_scheme scheme);

/* The scheme named by the n characters at text ("paper" or "second-order"): MSCR_OK, or MSCR_EINVAL with a
 * sentence quoting the text. */
mscr_status mscr_scheme_parse(const char *text, size_t n, mscr_scheme *scheme, char *why, size_t why_size);

typedef struct {
  size_t elements;             /* K, finite-difference elements along the rod; a multiple of the voxel count.
                                  Default 100 (the paper's choice). */
  mscr_scheme scheme;          /* the discretisation. Default MSCR_SCHEME_PAPER (the library's answers stay the
                                  paper's unless asked); the tool and the node choose by use (see above). */
  double rigid_modulus_ratio;  /* Shear modulus of a rigid-magnet voxel (phi = 1) as a multiple of the matrix modulus.
                                  0 (default) treats those voxels as exactly rigid: zero curvature as a constraint. */
  double newton_tol;           /* [rad] Newton stops when the clamp residual is below this (scaled by the rod's
                                  sensitivity for position residuals). Default 1e-12. */
  double position_tol;         /* [m] tolerance of the pinned-tip conditions of step 2. Default 1e-13. */
  unsigned newton_max_iter;    /* Newton iterations per continuation step before the step is halved. Default 12. */
  double step_initial;         /* [T] first field step of a continuation. Default 4e-3. */
  double step_min;             /* [T] a continuation whose step falls below this gives up. Default 1e-10. */
  double step_max;             /* [T] largest field step of a continuation. Default 20e-3. */
  double angle_step_max;       /* [rad] largest predicted change of any element angle in one continuation step;
                                  keeps the branch from jumping to a neighbouring equilibrium. Default 0.25. */
  unsigned continuation_max_steps; /* cap on accepted plus rejected continuation steps of one solve. Default 10000. */
  double max_field;            /* [T] largest field the solvers accept. Default MSCR_MAX_FIELD_DEFAULT (0.08). */
  int check_out_of_plane;      /* 1 (default): every state the solvers return carries its out-of-plane verdict (about
                                  2.5 us at K = 100); 0 leaves it unknown (-1), for loops that decide in the plane
                                  alone (the design score and the workspace map turn it off for their own states). */
} mscr_params;

/* Fill p with the defaults documented above. */
void mscr_params_default(mscr_params *p);

/* MSCR_OK when every member is finite and in range; otherwise MSCR_EINVAL with a sentence naming the member in
 * why (when why is not NULL). */
mscr_status mscr_params_check(const mscr_params *p, char *why, size_t why_size);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_PARAMS_H */
