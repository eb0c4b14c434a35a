/* The catheter in 3-D in any field: the discrete rod of mscr_rod.h with an orientation per element, in a field that
 * changes along it (a navigation system's coils, or any field with its gradient).
 *
 * Frame: the clamp's. The clamp sits at the origin and the catheter leaves it along +x, as in every planar answer;
 * a field given in another frame (a navigation system's) is turned into this one by its adapter below.
 *
 * The model is the lifted energy of docs/model.md ("The rod in a non-uniform field"): element i has an orientation
 * R_i in SO(3) (its first column the tangent t_i), R_{-1} = I at the clamp, and
 *     E = sum_i (EI_i (k_y^2 + k_z^2) + GJ_i k_x^2) / (2 l_i) - sum_i AM_i ds t_i . B(x_i) - F . p_tip,
 * with k_i the rotation vector of R_{i-1}^T R_i, EI_i the joint's spring of the rod's scheme (mscr_rod.bending),
 * GJ_i = (2/3) EI_i, rigid joints rigid in twist too, x_i the element's midpoint
 * p_0 + sum_{j<i} l_j t_j + (l_i / 2) t_i (p_0 = (offset, 0, 0): the rigid shaft's end) and F the wall's force on a
 * pinned tip. Its stationarity is the moment balance at every joint, solved by shooting from the clamp over six
 * unknowns: the moment and the force that the clamp's joint carries. Each element feels the torque
 * AM_i ds t_i x B(x_i) and the force AM_i ds G(x_i)^T t_i. In a uniform field the equilibria are the planar ones
 * rotated about the clamp's axis (mscr_space.h), to rounding. */
#ifndef MSCR_ROD3_H
#define MSCR_ROD3_H

#include <stddef.h>

#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A field and its gradient at p [m] in the clamp's frame: b [T] and g [T/m], g[3 r + c] = dB_r / dx_c (symmetric with
 * zero trace for a field of coils, but any g is taken as given). Returns 0 when the field is defined at p, nonzero
 * when it is not. A b or g that is not finite is treated as undefined too. */
typedef int (*mscr_field3_fn)(void *context, const double p[3], double b[3], double g[9]);

typedef struct {
  mscr_field3_fn eval;
  void *context;
} mscr_field3;

/* A uniform field b [T]: the context of mscr_field3_uniform_eval. */
typedef struct {
  double b[3];
} mscr_field3_uniform;
int mscr_field3_uniform_eval(void *context, const double p[3], double b[3], double g[9]);

/* The rotation (row-major) of roll, pitch and yaw [rad] about the fixed x, y and z axes, in that order:
 * R = Rz(yaw) Ry(pitch) Rx(roll), as tf and URDF define them. */
void mscr_rotation_rpy(double roll, double pitch, double yaw, double r[9]);

/* An equilibrium of the rod in 3-D. */
typedef struct {
  size_t n_elements;      /* of the rod */
  size_t n_points;        /* of the centreline, mscr_space_centerline_points of the rod */
  double *rotation;       /* R_i of each element, 9 doubles row-major each: column 0 is the tangent t_i, columns 1 and
                             2 the section's axes (at rest, e_y and e_z of the clamp) */
  double *point;          /* [m] the centreline, 3 mscr_space_centerline_points(rod) doubles: the clamp, (for a rigid
                             shaft that is advanced, the magnetic portion's base,) then the end of every element; the
                             last is the tip */
  double tip[3];          /* [m] */
  double tip_tangent[3];  /* t of the last element */
  double clamp_moment[3]; /* [N m] the moment the clamp's joint carries (the shooting's unknowns with clamp_force),
                             about the magnetic portion's base p_0 (the clamp, but for an advanced rigid shaft) */
  double clamp_force[3];  /* [N] the force it carries: the sum of the magnetic forces and the wall's */
  double force[3];        /* [N] the wall's force on a pinned tip; zero for a free tip */
  double scale;           /* the fraction of the field the state is in equilibrium with: 1 for an answer */
  int pinned;             /* 1 for a step-2 state */
  int stable;             /* 1 when the full Hessian is positive definite (on the pin's tangent space; the rotation
                             about the clamp's axis excluded when it is an exact symmetry of the field); -1 when not
                             computed (mscr_params.check_out_of_plane = 0) */
  double min_eigen;       /* [N m] smallest pivot of the Hessian's LDL^T, NaN when not computed */
  unsigned iterations;    /* Newton iterations spent, over all continuation steps */
  unsigned steps;         /* accepted continuation steps */
} mscr_state3;

/* A state for a rod of n elements (n of mscr_rod.n_elements, n_points of mscr_space_centerline_points), straight and
 * unloaded; NULL when out of memory or n = 0. */
mscr_state3 *mscr_state3_alloc(size_t n_elements, size_t n_points);
void mscr_state3_free(mscr_state3 *s);
/* Copy src into dst (the same sizes); MSCR_EINVAL otherwise. */
mscr_status mscr_state3_copy(mscr_state3 *dst, const mscr_state3 *src);
/* The straight, unloaded state of rod. */
void mscr_state3_straight(const mscr_rod *rod, mscr_state3 *s);
/* The planar state `planar` (step 1 or 2) rotated into the bending plane of azimuth alpha [rad] (mscr_space.h):
 * R_i = Rx(alpha) Rz(theta_i) Rx(-alpha) (the identity for the straight rod: no twist), its force turned likewise;
 * its stability is copied (planar->stable), min_eigen is NaN, clamp_moment and clamp_force are zero (not known from
 * the planar state). */
void mscr_state3_from_planar(const mscr_rod *rod, const mscr_state *planar, double azimuth, mscr_state3 *s);

/* Working memory of the 3-D solvers for rods of up to n elements: allocated once, every solve below allocates
 * nothing. The dense Hessian of the stability verdict takes (3 n)^2 doubles. Opaque. */
typedef struct mscr_rod3_work mscr_rod3_work;
mscr_rod3_work *mscr_rod3_work_alloc(size_t n_elements);
void mscr_rod3_work_free(mscr_rod3_work *w);

/* Step 1, the free tip, in the field f: from `from` (NULL: the straight unloaded rod, with the field ramped from zero
 * as a rising field would take it; otherwise that state's field is `from_field`, and the field passes from it to f
 * linearly, f_s = (1 - s) from_field + s f), followed by continuation in s to 1. The state's verdict follows (unless
 * p->check_out_of_plane is 0). Uses the rod's scheme, p->newton_tol (on the tip's residual moment and force, scaled
 * by the stiffest joint), newton_max_iter, angle_step_max (no element turns more in one step), step_initial and
 * step_max (steps in s of those fractions of the field's change at the clamp), step_min (the smallest, no finer than
 * 1e-7 of the continuation) and continuation_max_steps. A step across which the shooting's Jacobian changes the sign
 * of its determinant is refused: the continuation does not cross a fold (nor a loss of stability through a singular
 * Jacobian), where the planar ramp would jump to the state the rod snaps to.
 * MSCR_OK; MSCR_EFOLD with a sentence when the branch folds before f (out holds the state before the fold, its scale
 * below 1); MSCR_EFIELD with a sentence when f is undefined or not finite at an element (a NaN from a callback), in
 * which case out holds the last equilibrium reached (the start, at scale 0, when none was); MSCR_EMAXITER when the
 * continuation fails otherwise (out holds the last equilibrium, its scale below 1); MSCR_EINVAL with a sentence for a
 * state or work of the wrong size, bad parameters, or a from that is pinned. out may be from. */
mscr_status mscr_rod3_solve(const mscr_rod *rod, const mscr_field3 *f, const mscr_state3 *from,
                            const mscr_field3 *from_field, const mscr_params *p, mscr_rod3_work *w, mscr_state3 *out,
                            char *why, size_t why_size);

/* Step 2, the tip pinned where `from` (a step-1 or step-2 state in `from_field`) has it: the field passes from
 * from_field to f linearly with the tip held, and out carries the wall's force (a 3-vector). Statuses as
 * mscr_rod3_solve. */
mscr_status mscr_rod3_contact(const mscr_rod *rod, const mscr_field3 *f, const mscr_state3 *from,
                              const mscr_field3 *from_field, const mscr_params *p, mscr_rod3_work *w, mscr_state3 *out,
                              char *why, size_t why_size);

/* The verdict of state s (step 1 or step 2, in field f): 1 when the full Hessian of the energy above in the
 * elements' rotations R_i -> R_i exp([w_i]) (rigid joints merged) is positive definite, on the tangent space of the
 * pinned tip for a pinned state; a rotation about the clamp's axis that leaves the energy unchanged (a field along
 * the axis that does not change about it) is neutral, not unstable. 0 when not, -1 when f is undefined at an
 * element. *min_eigen (may be NULL) receives the smallest pivot [N m]. The field's second derivatives enter through
 * central differences of its gradient. */
int mscr_rod3_stability(const mscr_rod *rod, const mscr_field3 *f, const mscr_state3 *s, mscr_rod3_work *w,
                        double *min_eigen);

/* The energy E above [J] of state s in field f (the tip term with s->force for a pinned state): the quantity the
 * solvers make stationary. NaN when f is undefined at an element. */
double mscr_rod3_energy(const mscr_rod *rod, const mscr_field3 *f, const mscr_state3 *s);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_ROD3_H */
