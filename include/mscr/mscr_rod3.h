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
#include "mscr/mscr_space.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_status.h"
#include "mscr/mscr_system.h"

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

/* A navigation system's field at a clamp: the context of mscr_field3_system_eval. The clamp sits at `clamp` [m] of the
 * system's frame and `rotation` (row-major, a rotation matrix) turns a vector of the clamp's frame into the
 * system's; the coils carry `currents` [A]. The field at p of the clamp's frame is R^T B(clamp + R p), its gradient
 * R^T G R. */
typedef struct {
  const mscr_system *system;
  double clamp[3];
  double rotation[9];
  double currents[MSCR_SYSTEM_COILS_MAX];
} mscr_field3_system;
int mscr_field3_system_eval(void *context, const double p[3], double b[3], double g[9]);

/* Fill f for system s (not NULL), the clamp at clamp [m] turned by rotation (NULL: the identity) and the N currents
 * [A] (NULL: all zero). */
void mscr_field3_system_set(mscr_field3_system *f, const mscr_system *s, const double clamp[3],
                            const double rotation[9], const double *currents);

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
 * p->check_out_of_plane is 0). Uses p's scheme through the rod (the rod's scheme), p->newton_tol, newton_max_iter,
 * angle_step_max, step_min (relative to the field's scale: a step in s below step_min / step_max gives up) and
 * continuation_max_steps.
 * MSCR_OK; MSCR_EFIELD with a sentence when f is undefined or not finite at an element (a NaN from a callback), in
 * which case out holds the last equilibrium reached; MSCR_EMAXITER when the continuation fails (out holds the last
 * equilibrium, its scale below 1); MSCR_EINVAL with a sentence for a state or work of the wrong size, or a from
 * that is pinned. out may be from. */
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

/* Reach with currents: the coil currents (within their limits) whose 3-D step-1 tip, in the system's real field,
 * lands on a target of the clamp's frame; and, with a press force, how far the same currents must rise together
 * (B2 along the same direction of the currents) to press there with it.
 *
 * The unknowns are the field b at the clamp (clamp frame); the currents of b are the backward model's at the clamp
 * (mscr_system_currents: unique for three coils, and for more the least-norm currents within the limits that make b
 * there: the rule for redundant systems). The search starts at the uniform model's answer (mscr_space_reach, whose
 * advance it keeps) and corrects b by Newton on the 3-D tip, with a Jacobian of forward differences of warm 3-D
 * solves and a backtracking line search; the answer is the state of a fresh ramp from zero at its b (as a rising
 * field would take the rod), and when that ramp lands elsewhere than the warm solves Newton goes on from it. At most
 * 60 3-D solves go to one advance. Over a range of advances, when the 3-D rod does not reach the target at the
 * uniform model's advance, the range's ends are tried, each from the uniform answer there. */
typedef struct {
  const mscr_system *system;   /* the coils (not the ideal system) */
  double clamp[3];             /* [m] the clamp in the system's frame */
  double rotation[9];          /* the clamp's frame turned into the system's (row-major) */
  mscr_space_reach_spec space; /* the uniform reach that starts the search: its tolerance (also the 3-D one),
                                  advances, shaft and press force; its reach.field_limit should be the system's at
                                  the clamp (mscr_field_limit_at_pose) */
  unsigned max_iterations;     /* Newton steps on b. Default 30. */
} mscr_rod3_reach_spec;

/* Fill s with the defaults: the identity rotation, the clamp at the origin, mscr_space_reach_spec_default. */
void mscr_rod3_reach_spec_default(mscr_rod3_reach_spec *s, const mscr_material *m);

typedef struct {
  int reachable; /* 1 when the 3-D tip lands on the target within the tolerance */
  int pressable; /* with a press force: 1 when the rise of the currents presses with it */
  int stable;    /* the 3-D answer's verdict (-1 when not computed) */
  size_t n_currents;
  double currents[MSCR_SYSTEM_COILS_MAX]; /* [A] of the answer (of the nearest tip when not reachable) */
  double field_vector[3];                 /* [T] b at the clamp, clamp frame */
  double advance;                         /* [m] */
  double tip[3];                          /* [m] the 3-D tip */
  double distance;                        /* [m] from it to the target */
  double uniform_tip[3];                  /* [m] the uniform model's tip for the field at the clamp of the answer */
  double uniform_error;                   /* [m] between uniform_tip and tip */
  double uniform_field_vector[3];         /* [T] the uniform model's answer to the same target */
  double uniform_miss;                    /* [m] how far the 3-D tip lands from the target with the uniform answer's
                                             currents: the error a uniform planner would make */
  double press_scale; /* with a press force: the factor c >= 1 of the currents that presses with it (or
                         the largest within the limits) */
  double press_currents[MSCR_SYSTEM_COILS_MAX]; /* [A] c currents */
  double press_force[3];                        /* [N] the wall's force on the tip at c */
  unsigned solves;                              /* 3-D solves spent */
} mscr_rod3_reach_result;

/* MSCR_OK when reachable (and pressable with a press force); MSCR_EUNREACHABLE with the nearest tip found (the
 * uniform model's status when it finds no answer); MSCR_ECURRENT when the currents the target needs break a limit (the
 * nearest tip within them); MSCR_EUNATTAINABLE when reachable but no rise within the limits presses with the force;
 * MSCR_EFIELD when the field is undefined on the rod; MSCR_EINVAL with a sentence for the ideal system, a non-finite
 * target or clamp, or what mscr_space_reach refuses. Allocates its work. */
mscr_status mscr_rod3_reach(const mscr_rod *rod, const double target[3], const mscr_rod3_reach_spec *s,
                            const mscr_params *p, mscr_rod3_reach_result *result, char *why, size_t why_size);

/* Following a path of currents in 3-D: the state follows its equilibrium while the currents change linearly from
 * the state's to `to` (the coils' field is linear in them), in steps of at most max_step of the leg, each judged by
 * the full Hessian. Where the followed state loses stability (the verdict turns, or the branch ends: a fold) the rod
 * snaps; the first loss is located by bisection to `resolution` of the leg. */
typedef struct {
  double fraction;      /* [1] how far along the leg the state got: 1, or the last stable point before a snap */
  int snapped;          /* 1 when the followed state lost stability on the leg */
  int fold;             /* with snapped: 1 when the branch ended (a fold), 0 when the verdict turned */
  double snap_fraction; /* [1] with snapped: the first point found unstable (or past the fold) */
  unsigned solves;      /* 3-D solves spent */
} mscr_rod3_follow_result;

/* Follow state (a step-1 equilibrium in the field `from`) along the leg from from's currents to the N currents `to`,
 * at the same clamp; state receives the end (or the last stable state before the snap). max_step and resolution in
 * (0, 1]. MSCR_OK when the leg was followed to its end without a snap; MSCR_EUNSAFE with the snap in result;
 * MSCR_EFIELD when the field is undefined on the rod; MSCR_EINVAL with a sentence for bad steps, a pinned state or
 * non-finite currents. Allocates nothing: w serves the solves, and spare holds one more state of the rod's size. */
mscr_status mscr_rod3_follow(const mscr_rod *rod, const mscr_field3_system *from, const double *to, double max_step,
                             double resolution, const mscr_params *p, mscr_rod3_work *w, mscr_state3 *state,
                             mscr_state3 *spare, mscr_rod3_follow_result *result, char *why, size_t why_size);

/* Press with currents: from a step-1 state in a system's field, the factor c >= 1 of its currents (the field rising
 * along the same direction of the currents) whose pinned state presses on the wall with a force of the given size. */
typedef struct {
  int pressable;                          /* 1 when some c within the limits presses with the force */
  double scale;                           /* c: the answer, or the largest within the limits when it falls short */
  double currents[MSCR_SYSTEM_COILS_MAX]; /* [A] c times the start's */
  double force[3];                        /* [N] the wall's force on the tip at c */
  unsigned solves;                        /* 3-D contact solves spent */
} mscr_rod3_press_result;

/* From `start` (a step-1 state in the field `from`), the c in [1, c_max] with |F(c)| = force [N] > 0 by regula falsi
 * (Illinois) on contact solves from start, c_max the largest factor within the coils' current and power limits (1000
 * without limits). pressed receives the pinned state at c. MSCR_OK; MSCR_EUNATTAINABLE when even c_max presses with
 * less (result at c_max); MSCR_EMAXITER or MSCR_EFIELD when a contact solve fails (its status); MSCR_EINVAL with a
 * sentence for a force that is not positive and finite, a pinned start or mismatched sizes. Allocates nothing. */
mscr_status mscr_rod3_press(const mscr_rod *rod, const mscr_field3_system *from, const mscr_state3 *start, double force,
                            const mscr_params *p, mscr_rod3_work *w, mscr_state3 *pressed,
                            mscr_rod3_press_result *result, char *why, size_t why_size);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_ROD3_H */
