/* Planning with currents in the coils' real field: the 3-D rod of mscr_rod3.h in a navigation system's field at a
 * clamp, the coil currents that reach a target there, the rise of the same currents that presses with a force, and a
 * leg of currents followed with the full Hessian's verdict. The system's model (mscr_system.h) knows coils and fields
 * and nothing of rods, and the 3-D rod takes any field as a callback; this header joins them. */
#ifndef MSCR_CURRENTS_H
#define MSCR_CURRENTS_H

#include <stddef.h>

#include "mscr/mscr_material.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_rod3.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_status.h"
#include "mscr/mscr_system.h"

#ifdef __cplusplus
extern "C" {
#endif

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
  int fold;             /* with snapped: 1 when the continuation could not go on (the branch ends at a fold, or the
                           shooting's Jacobian turns singular where the state loses stability, as where the field
                           crosses the axis), 0 when the verdict turned between two steps */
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

/* A track of waypoints' currents followed in 3-D: the ramp from zero to the first waypoint's currents, then each leg
 * (currents linear between consecutive waypoints) by mscr_rod3_follow. The planar planners choose a route in the
 * uniform model; this is how the tool and the node follow it in the coils' real field and find its snaps. */
typedef struct {
  size_t reached;       /* waypoints reached in 3-D, the first included (all of them without a snap) */
  int snapped;          /* 1 when a leg lost stability (or the ramp to the first waypoint ended at a fold) */
  int fold;             /* with snapped: as mscr_rod3_follow_result.fold */
  size_t snap_leg;      /* with snapped: the leg, 0 for the ramp to the first waypoint, k for waypoints k-1 to k */
  double snap_fraction; /* [1] with snapped: where along that leg */
  unsigned solves;      /* 3-D solves spent */
} mscr_rod3_track_result;

/* Follow the n waypoints of currents (row-major n x N, N the system's coils) at the clamp of `at` (its system, clamp
 * and rotation; its currents are not read). state receives the last state reached (the end, or the last stable
 * one before the snap), tips (3 n doubles, may be NULL) the 3-D tip at each waypoint reached [m, clamp frame].
 * MSCR_OK without a snap; MSCR_EUNSAFE with the snap in result; MSCR_EFIELD when the field is undefined on the rod;
 * MSCR_EINVAL with a sentence for no waypoints, a current that is not finite, or bad steps; the first waypoint's
 * ramp's other statuses. Allocates nothing. */
mscr_status mscr_rod3_follow_track(const mscr_rod *rod, const mscr_field3_system *at, const double *currents, size_t n,
                                   double max_step, double resolution, const mscr_params *p, mscr_rod3_work *w,
                                   mscr_state3 *state, mscr_state3 *spare, double *tips, mscr_rod3_track_result *result,
                                   char *why, size_t why_size);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_CURRENTS_H */
