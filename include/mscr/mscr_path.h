/* Field paths: follow the rod's equilibrium from a given state along a path of fields and advances, and plan a path
 * from the current state to a goal that stays stable in 3-D and arrives at the goal's intended equilibrium.
 *
 * The state is quasi-static: it follows its equilibrium branch while the field (|B|, psi, alpha) and the advance s
 * change, and stays planar in the current field's bending plane (mscr_space.h's symmetries: when the plane turns
 * about +x the state turns with it, rigidly). A path is therefore followed by continuing the planar state in the
 * current plane; the plane is tracked from the field vector itself, continuously (the representation (psi, alpha)
 * or (-psi, alpha + pi) closest to the last one), and kept when the field lies on the axis. A step-1 state is fixed
 * by its tip angle (shooting from the tip), so a change of the advance, which changes the rod's elements, is
 * followed by re-solving on the new rod from the last tip angle.
 *
 * Where the followed state loses stability the rod snaps: an in-plane fold (the branch ends, or its planar Hessian
 * loses definiteness, as at the straight rod's buckling) or a loss out of the plane (the out-of-plane block of the
 * lifted 3-D energy, mscr_state.h). The first loss is located along the path by bisection, and the state before it
 * is reported. Time follows the navigation system's rate limits: along the path each piece takes the longest of
 * |d|B|| / max_field_rate, the turn of the field's direction / max_turn_rate and |ds| / max_advance_rate (the
 * direction of a zero field is free). */
#ifndef MSCR_PATH_H
#define MSCR_PATH_H

#include <stddef.h>

#include "mscr/mscr_catheter.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_status.h"
#include "mscr/mscr_system.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A field and an advance: B = |B| (cos psi, sin psi cos alpha, sin psi sin alpha) on the rod advanced by s. */
typedef struct {
  double field;       /* [T] |B| */
  double field_angle; /* [rad] psi, in the bending plane of azimuth alpha */
  double azimuth;     /* [rad] alpha */
  double advance;     /* [m] s */
} mscr_path_point;

/* How a leg of a path goes from where the previous one ended (the first: the start) to its end. */
typedef enum {
  MSCR_LEG_LINE = 0,     /* the field vector and the advance change linearly */
  MSCR_LEG_GREAT_CIRCLE, /* the direction turns on the shorter great circle at a constant rate, |B| and s linear */
  MSCR_LEG_COORDINATES   /* |B|, psi, alpha and s change linearly in the numbers given (no wrap of the angles), from
                            the numbers the previous leg ended with (or the start's) */
} mscr_leg_kind;

typedef struct {
  mscr_leg_kind kind;
  mscr_path_point to; /* the leg's end */
} mscr_path_leg;

/* Most legs a path has. */
#define MSCR_PATH_LEGS_MAX 8

typedef struct {
  mscr_shaft shaft;          /* the shaft that advances (default: mscr_shaft_default of the material) */
  double tip_step;           /* [m] largest movement of the tip in one step of the follower. Default 0.5e-3. */
  double tip_angle_step;     /* [rad] largest change of the tip angle in one step; keeps the follower on its branch.
                                Default 0.1. */
  double resolution;         /* [1] a loss of stability is located to this fraction of its leg. Default 1e-5. */
  double max_field_rate;     /* [T/s] largest rate of change of |B|. Default 0.02 (20 mT/s). */
  double max_turn_rate;      /* [rad/s] largest angular speed of the field's direction. Default pi/4 (45 deg/s). */
  double max_advance_rate;   /* [m/s] largest speed of the advance. Default 0.005 (5 mm/s). */
  double arrival_tol;        /* [m] a path arrives when its end tip is this close to the goal's. Default 20e-6. */
  double low_field_fraction; /* the low-field route lowers |B| to this fraction of the straight rod's buckling field
                                (and, as a second candidate, to zero), in (0, 1). Default 0.8. */
  /* The navigation system: NULL (default) or the ideal system, |B| <= max_field alone. With electromagnets the
   * field is taken at the clamp, uniform over the rod: every waypoint's field keeps within the system's limit there
   * (mscr_field_cap), the waypoints carry their currents (mscr_path_track.currents), and max_current_rate joins the
   * rate limits. mscr_path_direct_check does not look at the limit (it times with the slew, though): the direct
   * route between feasible fields keeps within it. Not copied. */
  const mscr_system *system;
  double clamp[3];           /* [m] the clamp in the system's frame. Default 0. */
  double clamp_rotation[9];  /* the clamp's frame (the planner's) to the system's, row-major. Default the identity. */
  double max_current_rate;   /* [A/s] largest rate of change of each coil's current; INFINITY (default): none. With
                                a system, each piece of a leg takes also max_k |dI_k| / max_current_rate, dI the
                                change of the backward model's currents over the piece. */
} mscr_path_spec;

/* Fill s with the defaults documented above, for the rod material m. */
void mscr_path_spec_default(mscr_path_spec *s, const mscr_material *m);

/* MSCR_OK when every member is finite and in range (rates, steps and tolerances positive, the resolution and the
 * fraction in (0, 1), the shaft as mscr_shaft_check wants it, the clamp and its rotation finite, max_current_rate
 * positive, INFINITY allowed); otherwise MSCR_EINVAL with a sentence. */
mscr_status mscr_path_spec_check(const mscr_path_spec *s, char *why, size_t why_size);

/* The state to start from: a field, an advance and which equilibrium there. */
typedef struct {
  mscr_path_point at;
  double tip_angle; /* [rad] the equilibrium's tip angle in the bending plane of at.azimuth (a step-1 state is fixed
                       by it), e.g. the end of the last path; NAN: the ramp state of the field (mscr_shape_solve) */
} mscr_path_start;

typedef struct {
  double time;            /* [s] from the start of the path */
  mscr_path_point at;     /* the field and advance, psi and alpha in the state's bending plane */
  double field_vector[3]; /* [T] */
  double tip[3];          /* [m] */
  double tip_angle;       /* [rad] in the bending plane of at.azimuth */
} mscr_path_waypoint;

typedef enum {
  MSCR_SNAP_NONE = 0,    /* stable all along */
  MSCR_SNAP_FOLD,        /* in the plane: the branch ends or its planar Hessian loses definiteness */
  MSCR_SNAP_OUT_OF_PLANE /* the out-of-plane block loses definiteness */
} mscr_snap_kind;

/* "none", "fold" or "out_of_plane". */
const char *mscr_snap_kind_name(mscr_snap_kind kind);

typedef struct {
  mscr_snap_kind kind;
  size_t leg;                /* the leg where it happens */
  double fraction;           /* [1] how far along that leg, to the spec's resolution */
  double time;               /* [s] from the start of the path */
  mscr_path_point at;        /* the first field found unstable (or where the branch ends) */
  double field_vector[3];    /* [T] */
  mscr_path_waypoint before; /* the last stable state, within the resolution before it */
} mscr_path_snap;

typedef struct {
  mscr_path_waypoint *waypoints; /* every accepted step from the start to the end of the path, or to the state
                                    before the snap */
  size_t n_waypoints;
  mscr_path_snap snap; /* kind MSCR_SNAP_NONE when the path is stable all along */
  double duration;     /* [s] of the whole path under the rate limits (also when it snaps) */
  unsigned solves;     /* continuation steps tried, bisection included */
  size_t n_coils;      /* with a system of coils (mscr_path_spec.system): its N; 0 otherwise */
  double *currents;    /* n_waypoints x n_coils [A], row per waypoint: the backward model's currents of its field at
                          the clamp (mscr_system_currents, the field turned into the system's frame); NULL without
                          coils */
} mscr_path_track;

/* Follow the equilibrium from start along the n_legs legs (1 to MSCR_PATH_LEGS_MAX), each step bounded by the spec's
 * tip_step and tip_angle_step, until the end of the path or the first loss of stability. rod is the design's plain
 * rod (not advanced); a catheter kit for the path's advances (mscr_catheter.h: the rods, scratch and states of the
 * follower) and the track are allocated here. On MSCR_OK *out is a new
 * track (mscr_path_track_free), a snap included. MSCR_EINVAL with a sentence for a bad spec, a field or advance that
 * is negative or not finite (start or legs), an unknown leg kind, a start tip angle that is not an equilibrium or not
 * stable in 3-D (with p->check_out_of_plane = 0: in the plane), an advance that makes more than MSCR_ELEMENTS_MAX
 * elements; MSCR_EFIELD above p->max_field; MSCR_ENOMEM; the statuses of mscr_shape_solve for a start ramp state;
 * with coils (s->system), MSCR_ECURRENT with a sentence for the first waypoint whose field is beyond the limit at the
 * clamp (no track), else the track carries the waypoints' currents. */
mscr_status mscr_path_follow(const mscr_rod *rod, const mscr_path_start *start, const mscr_path_leg *legs,
                             size_t n_legs, const mscr_path_spec *s, const mscr_params *p, mscr_path_track **out,
                             char *why, size_t why_size);

/* Free a track; NULL is a no-op. */
void mscr_path_track_free(mscr_path_track *t);

/* Routes from a start to a goal (docs/paths.md, "Routes": the direct interpolation, the great circle, the plane turned
 * first, the field lowered first); auto tries them all. */
typedef enum {
  MSCR_ROUTE_AUTO = 0,
  MSCR_ROUTE_DIRECT,       /* one line in field space: the field vector and the advance interpolated */
  MSCR_ROUTE_GREAT_CIRCLE, /* the direction on the great circle, |B| and s interpolated */
  MSCR_ROUTE_AZIMUTH,      /* turn the plane (alpha) first at the start's |B| and psi, then move within the goal's
                              plane; tried with both representations of the goal, (psi, alpha) and (-psi, alpha + pi) */
  MSCR_ROUTE_LOW_FIELD,    /* lower |B| at the start's direction (to low_field_fraction of the buckling field, and to
                              zero), turn on the great circle, raise at the goal's direction */
  MSCR_ROUTE_COUNT
} mscr_route;

/* "auto", "direct", "great-circle", "azimuth", "low-field"; NULL for a value out of range. */
const char *mscr_route_name(mscr_route route);

/* The route named name (as mscr_route_name writes it); MSCR_EINVAL with a sentence listing the names otherwise. */
mscr_status mscr_route_parse(const char *name, mscr_route *route, char *why, size_t why_size);

/* A variant of a route: a set of MSCR_VARIANT_* bits (mscr_path_candidate.variant). */
typedef unsigned mscr_route_variant;
enum {
  MSCR_VARIANT_FLIPPED = 1u,       /* azimuth: the goal as (-psi, alpha + pi); low-field: lowered to zero field */
  MSCR_VARIANT_ADVANCE_FIRST = 2u, /* the advance made before the rest */
  MSCR_VARIANT_ADVANCE_LAST = 4u   /* the advance made after the rest (ADVANCE_FIRST wins when both are set) */
};

/* The variant v of route in words, as both front ends print it: "goal as (-psi, alpha + 180 deg)" (flipped, on
 * azimuth) or "to zero field" (flipped, on any other route), then "advance first" or "advance last", joined by ", ";
 * "" for the plain one; other bits are ignored. Writes at most size bytes into buf (cut short, always terminated when
 * size > 0; nothing when size is 0) and returns buf. */
const char *mscr_route_variant_name(mscr_route route, mscr_route_variant v, char *buf, size_t size);

/* Where to go: a field and an advance, or a target point that mscr_space_reach plans. */
typedef struct {
  int by_target;      /* 0: go to `at`; 1: to the target */
  mscr_path_point at; /* by_target = 0: the goal field and advance */
  double target[3];   /* [m] by_target = 1: the tip's goal */
  double press_force; /* [N] by_target = 1: > 0 asks reach to press with this force from there; 0: any answer */
  double advance_min; /* [m] by_target = 1: the advances reach may choose from. Default 0. */
  double advance_max; /* [m] Default 0. */
} mscr_path_goal;

/* One route tried by mscr_path_plan. Variants of a route: the goal's other representation (azimuth), the second
 * level (low-field: zero), and the advance made before or after the rest when it changes. */
typedef struct {
  mscr_route route;
  unsigned variant; /* bit 0: goal flipped (azimuth) or to zero (low-field); bit 1: advance first; bit 2: last */
  int safe;         /* stable all along and arrived */
  int arrived;      /* the end tip is the goal's within arrival_tol (0 when it snapped) */
  double duration;  /* [s] */
  mscr_snap_kind snap;
  double snap_time; /* [s] (NAN without a snap) */
  int within_limits; /* every waypoint's field within the navigation system's limit (1 without coils); a route
                        that leaves it is not safe, and ranks below every route that keeps within it */
} mscr_path_candidate;

#define MSCR_PATH_CANDIDATES_MAX 24

typedef struct {
  mscr_route route; /* the route chosen (never auto) */
  unsigned variant; /* its variant (mscr_path_candidate) */
  int safe;         /* 1 when it stays stable in 3-D and arrives at the goal's equilibrium */
  int arrived;
  mscr_path_track *track; /* its waypoints, duration and snap */
  mscr_path_leg legs[MSCR_PATH_LEGS_MAX];
  size_t n_legs;
  mscr_path_point goal;  /* the goal field and advance (reach's answer for a target) */
  double goal_tip[3];    /* [m] the tip of the goal's ramp state */
  double goal_tip_angle; /* [rad] in the goal's bending plane */
  double arrival_tip[3]; /* [m] the tip where the route ends (the state before the snap when it snaps) */
  double reach_distance; /* [m] by_target: from reach's tip to the target (0 for a goal field) */
  double press_field;    /* [T] by_target with a press force: the B2 that presses from the goal (NAN else) */
  mscr_path_candidate candidates[MSCR_PATH_CANDIDATES_MAX];
  size_t n_candidates; /* the routes tried */
} mscr_path_plan;

/* Plan a path from start to goal on `route` (MSCR_ROUTE_AUTO: every route, the fastest safe one; when none is
 * safe, the one that gets furthest before its snap, ties to the faster). With coils (s->system), the routes within
 * the system's limit at the clamp rank first (a route with a waypoint beyond it is not safe): the feasible fields
 * form a convex set, so the direct route between a feasible start and goal keeps within it; a target's goal is
 * reach's within the limit; the plan's track carries the waypoints' currents. The goal's intended equilibrium is the ramp
 * state of its field (for a target: reach's answer, a ramp state too), and a route arrives when its end tip is within
 * arrival_tol of that state's tip: the check is made, not assumed. A forced route is followed even when it is unsafe
 * and reports its snap. rod is the design's plain rod. On MSCR_OK (safe) and MSCR_EUNSAFE (no safe route: the plan
 * holds the best one) *out is a new plan (mscr_path_plan_free). MSCR_EUNREACHABLE or MSCR_EUNATTAINABLE when reach
 * finds no goal for the target (a sentence says how near it came; *out NULL); with coils MSCR_ECURRENT (*out NULL)
 * with a sentence when the start, the goal or reach's answer lies only beyond the limit, or when the route chosen
 * (a forced one) leaves it: its first waypoint beyond it; MSCR_EINVAL with a sentence for a bad
 * route, spec, start, goal or target; MSCR_EFIELD for a field above p->max_field; the statuses of mscr_path_follow. */
mscr_status mscr_path_plan_compute(const mscr_rod *rod, const mscr_path_start *start, const mscr_path_goal *goal,
                                   mscr_route route, const mscr_path_spec *s, const mscr_params *p,
                                   mscr_path_plan **out, char *why, size_t why_size);

/* Free a plan and its track; NULL is a no-op. */
void mscr_path_plan_free(mscr_path_plan *plan);

/* The direct move's verdict: what mscr_path_plan_compute gives for MSCR_ROUTE_DIRECT to a goal field, without the
 * plan's allocations and without its waypoints. */
typedef struct {
  int safe;                 /* 1 when the route stays stable in 3-D and arrives at the goal's equilibrium */
  int arrived;              /* its end tip is the goal's within arrival_tol (0 when it snapped) */
  unsigned variant;         /* the advance variant chosen (mscr_path_candidate; 0 when the advance does not change) */
  double duration;          /* [s] of the chosen variant under the rate limits (the plan's track->duration) */
  mscr_path_snap snap;      /* its snap (kind MSCR_SNAP_NONE when stable all along), as the plan's track->snap */
  double goal_tip[3];       /* [m] the tip of the goal's ramp state (the plan's goal_tip) */
  double goal_tip_angle;    /* [rad] in the goal's bending plane */
  double arrival_tip[3];    /* [m] where the route ends, or the state before its snap (the plan's arrival_tip) */
  double arrival_tip_angle; /* [rad] the end state's tip angle, in its bending plane */
  unsigned solves;          /* continuation steps tried over the variants followed */
} mscr_path_direct_result;

/* Whether the direct move from start to the goal field `to` is safe: the same verdict (safe, arrived, the variant),
 * duration, snap, goal and arrival tips as mscr_path_plan_compute(plain rod, start, goal `to`, MSCR_ROUTE_DIRECT, s,
 * p) gives, on the caller's kit c (made for the plain rod, with the spec's shaft, for every advance the move takes),
 * and allocating nothing. It follows the route with the plan's follower, first with steps widened (8 times tip_step,
 * 4 times tip_angle_step; a step that lands off its prediction, as a jump to another branch does, is taken again at
 * the spec's steps). Where that finds the route safe, the answer is the plan's verdict, the end state the plan's
 * equilibrium (to Newton's tolerance) and the duration the plan's to the bit (it does not depend on the follow). The
 * widened steps give up on anything only the plan's own steps may answer: a loss of stability, the branch's end, a
 * tip that moves or turns at more than a quarter of what the spec's steps follow per resolution (where the plan calls
 * a fold), on a step's mean or by the swing of the bending plane near the axis; the route is then followed again from
 * its start at the spec's steps, as the plan follows it, so that an unsafe answer (its snap, located by bisection to
 * the spec's resolution, or its arrival elsewhere) is the plan's to the bit. test_path_direct.c compares 1,200 seeded
 * pairs. It leaves out what only the plan needs: the waypoints, the buckling level of the low-field route (where the
 * plan fails to find it, the check still answers), and, when the advance changes, the variants slower than the first
 * safe one (the plan keeps the fastest safe one). Its cost: 0.14 to 0.2 ms median at K = 100 against the plan's 0.5
 * to 0.65 ms (90th percentile 0.3 to 0.8 ms against 1 to 1.1), some 20 continuation steps for a safe move away from
 * psi = pi against the plan's 80 to 90, most of it Newton and the stability in 3-D at each step; a move near psi = pi
 * or an unsafe one costs the plan's follow (and, unsafe, the widened one before it) (bench/bench_direct.c). c's rod
 * and states are left as they were; its scratch and spare rods and states are used.
 * MSCR_OK when safe; MSCR_EUNSAFE when not (out holds the snap, or the tip where the route arrives off the goal's
 * equilibrium: mscr_path_unsafe_text words it); MSCR_EINVAL with a sentence for what the plan refuses (a bad spec,
 * start or goal), a spec whose shaft is not the kit's or an advance beyond its range; the statuses of mscr_path_follow. */
mscr_status mscr_path_direct_check(mscr_catheter *c, const mscr_path_start *start, const mscr_path_point *to,
                                   const mscr_path_spec *s, const mscr_params *p, mscr_path_direct_result *out,
                                   char *why, size_t why_size);

/* Why a route is not safe, in the words both front ends print: "it snaps (fold) at T s, at the field (x, y, z) T,
 * from the tip (x, y, z) m" for a snap, else "it arrives on another equilibrium, the tip at (x, y, z) m, D m from the
 * goal's". Writes at most size bytes into buf and returns buf. */
const char *mscr_path_unsafe_text(const mscr_path_snap *snap, const double arrival_tip[3], const double goal_tip[3],
                                  char *buf, size_t size);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_PATH_H */
