/* Planning with currents in the coils' real field: the 3-D rod of mscr_rod3.h in a navigation system's field at a
 * clamp, the coil currents that reach a target there, the rise of the same currents that presses with a force, and a
 * leg of currents followed with the full Hessian's verdict. The system's model (mscr_system.h) knows coils and fields
 * and nothing of rods, and the 3-D rod takes any field as a callback; this header joins them. */
#ifndef MSCR_CURRENTS_H
#define MSCR_CURRENTS_H

#include <stddef.h>

#include "mscr/mscr_material.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_path.h"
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
 * 60 3-D solves go to one advance. A start along the clamp's axis is first turned a little toward the target's
 * side (a ramp along the axis would stay on the straight rod's unstable branch past buckling). Over a range of
 * advances each advance tried gets 25 solves first: the uniform model's, then the range's ends (each from the uniform
 * answer there); when none reaches, the uniform model's advance again with the whole 60. */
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
 * uniform model's status when it finds no answer); MSCR_ECURRENT when the currents the target needs break a limit, or
 * its field at the clamp is above space.reach.max_field (the nearest tip within them), but MSCR_EUNREACHABLE when the
 * uniform model reaches the target with no field up to space.reach.max_field, as the planar reach calls a target
 * beyond max_field; MSCR_EUNATTAINABLE when reachable but no rise within the limits presses with the force;
 * MSCR_EFIELD when the field is undefined on the rod; MSCR_EINVAL with a sentence for the ideal system, a non-finite
 * target or clamp, or what mscr_space_reach refuses. Allocates its work. */
mscr_status mscr_rod3_reach(const mscr_rod *rod, const double target[3], const mscr_rod3_reach_spec *s,
                            const mscr_params *p, mscr_rod3_reach_result *result, char *why, size_t why_size);

/* mscr_rod3_reach, and the answer's 3-D state into *state: the ramp from the straight rod, advanced to
 * result->advance, that the answer is (its centreline and tip tangent; its verdict result->stable when
 * p->check_out_of_plane, -1 otherwise), for MSCR_OK, MSCR_EUNREACHABLE, MSCR_ECURRENT and MSCR_EUNATTAINABLE with
 * result->solves > 0: a new state for the caller to free (mscr_state3_free); NULL for every other status, or when
 * out of memory. A fresh mscr_rod3_solve of the answer's currents from the straight rod gives the same state. */
mscr_status mscr_rod3_reach_state(const mscr_rod *rod, const double target[3], const mscr_rod3_reach_spec *s,
                                  const mscr_params *p, mscr_rod3_reach_result *result, mscr_state3 **state, char *why,
                                  size_t why_size);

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
 * (Illinois) on contact solves from start, c_max the largest factor within the coils' current and power limits and
 * p->max_field at the clamp (halved toward 1, up to six times, when the pinned state cannot be followed that far).
 * pressed receives the pinned state at c. MSCR_OK; MSCR_EUNATTAINABLE when even c_max presses with less (result at
 * c_max); MSCR_EMAXITER or MSCR_EFIELD when a contact solve fails (its status); MSCR_EINVAL with a sentence for a force
 * that is not positive and finite, a pinned start or mismatched sizes. Allocates nothing. */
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
  double snap_currents[MSCR_SYSTEM_COILS_MAX]; /* [A] with snapped: the currents there */
  unsigned solves;                             /* 3-D solves spent */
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

/* Planning a path in the coils' real field: the planar planner's routes (mscr_path_plan_compute with the system, its
 * waypoints' currents) each followed in 3-D (mscr_rod3_follow_track), and the route chosen by the 3-D verdicts: the
 * fastest one that stays stable in 3-D and arrives where a fresh 3-D ramp of the goal's currents puts the rod (its
 * tip within the spec's arrival_tol); when none does, the one that gets furthest. Routes are chosen among the
 * uniform model's, so a route that only the 3-D model would find is not tried, and a route that snaps in the
 * uniform model is unsafe here too: its waypoints end before that snap, and the 3-D follow goes on past them along
 * the route's last direction, through the uniform snap's field and a tenth of its size beyond (the leg numbered n,
 * the waypoints' count), to place the 3-D snap. The 3-D start is the ramp state of the start's currents (the start's
 * tip angle is the planar planner's only). */
typedef struct {
  mscr_route route;     /* the route followed (never auto) */
  int planar_safe;      /* the uniform model's verdict of it */
  int safe;             /* stable in 3-D all along and arrived */
  int arrived;          /* its 3-D end within arrival_tol of the goal's 3-D ramp state */
  double duration;      /* [s] the plan's */
  double snap_time;     /* [s] with track.snapped: when, the time linear in the leg's fraction between its waypoints'
                          (past the last waypoint at the rate from it to the uniform snap) */
  double snap_field[3]; /* [T] with track.snapped: the field at the clamp there (clamp frame), linear along the leg */
  mscr_rod3_track_result track;
} mscr_rod3_route;

typedef struct {
  mscr_path_plan *plan;       /* the chosen route's plan: its waypoints and their currents (free with
                                 mscr_rod3_plan_free) */
  size_t chosen;              /* its index in routes */
  int safe, arrived;          /* its 3-D verdicts */
  double end_tip[3];          /* [m] where the 3-D rod ends (or the last stable state before its snap) */
  double goal_tip[3];         /* [m] the goal's 3-D ramp state's tip */
  double uniform_goal_tip[3]; /* [m] the uniform model's (the plan's goal_tip) */
  double reach_distance;      /* [m] for a target: the 3-D reach's distance from it (0 for a goal field) */
  double *tips;               /* 3 per waypoint of the plan: the 3-D tips reached (NaN beyond a snap) */
  mscr_rod3_route routes[MSCR_ROUTE_COUNT];
  size_t n_routes;
} mscr_rod3_plan;

/* Plan from start to goal (a goal field, or a target) on route (MSCR_ROUTE_AUTO: every route) with s->system a
 * system of coils, at one advance (the start's; the goal's, or a target's range, must be that one). A target's goal
 * field is the 3-D reach's with currents (mscr_rod3_reach at that advance, its tolerance at most arrival_tol), so that
 * the plan arrives where the real rod lands on the target. *out is a new plan on MSCR_OK (the chosen route safe in
 * 3-D) and on MSCR_EUNSAFE (none is: the best one); MSCR_EINVAL with a sentence for the ideal system, a change of the
 * advance, or what mscr_path_plan_compute refuses; for a target, mscr_rod3_reach's refusals (MSCR_EUNREACHABLE,
 * MSCR_ECURRENT, ...); mscr_path_plan_compute's other statuses when no route can be planned at all. */
mscr_status mscr_rod3_plan_compute(const mscr_rod *rod, const mscr_path_start *start, const mscr_path_goal *goal,
                                   mscr_route route, const mscr_path_spec *s, const mscr_params *p,
                                   mscr_rod3_plan **out, char *why, size_t why_size);
void mscr_rod3_plan_free(mscr_rod3_plan *plan);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_CURRENTS_H */
