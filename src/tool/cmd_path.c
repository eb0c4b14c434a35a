/* mscr path: a path of fields from the current state to a goal that stays stable in 3-D and arrives. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "figures_space.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_space.h"
#include "navigation.h"
#include "svg.h"
#include "system_rod3.h"

static const char *const path_help[] = {
    "usage: mscr path --design PHI,... --from-field-mT B --from-angle-deg PSI (--to-field-mT B --to-angle-deg PSI |\n"
    "                 --to-target-m X,Y,Z) [flags]\n"
    "\n"
    "A path of fields (and advances) from the current state to a goal, for a navigation system with rate limits. The\n"
    "rod follows its equilibrium branch quasi-statically until the branch loses stability, in the plane (a fold) or\n"
    "out of it, where it snaps. The routes compared: direct (the field vector interpolated), great-circle (the\n"
    "direction on the great circle, |B| interpolated), azimuth (the bending plane turned first, then the field within\n"
    "it) and low-field (|B| lowered below the straight rod's buckling field, or to zero, turned, raised); auto takes\n"
    "the fastest one that stays stable in 3-D all along and arrives at the goal's equilibrium (its ramp state: the\n"
    "arrival tip is checked against it). A forced --route is followed even when unsafe, up to its snap.\n"
    "\n"
    "  --from-field-mT B      the current field strength [mT]\n"
    "  --from-angle-deg PSI   the current field angle in its bending plane [deg]\n"
    "  --from-azimuth-deg A   the current bending plane's azimuth about +x [deg] (default 0)\n"
    "  --from-advance-m S     the current advance [m] (default: the design's, or --advance-m)\n"
    "  --from-tip-angle-deg T which equilibrium the rod is in: the one with this tip angle in the bending plane\n"
    "                         [deg] (as mscr equilibria lists them; default: the ramp state of the current field)\n"
    "  --to-field-mT B, --to-angle-deg PSI, --to-azimuth-deg A (default 0), --to-advance-m S (default: the start's)\n"
    "                         the goal field and advance\n"
    "  --to-target-m X,Y[,Z]  instead, a target for the tip [m]: mscr reach plans the goal field\n"
    "  --press-N R            with --to-target-m: the goal must press on the target with R [N] (reach to press)\n"
    "  --advance-range-m MIN,MAX  with --to-target-m: the advances reach may choose [m] (default: the start's);\n"
    "                         for every advance of the path (--from-advance-m, --to-advance-m, the "
    "range):\n",
    BOUND_ELEMENTS_HELP,
    "  --route NAME           auto (default), direct, great-circle, azimuth or low-field\n"
    "  --max-field-rate-mT-s V    largest rate of change of |B| [mT/s] (default 20)\n"
    "  --max-turn-rate-deg-s W    largest angular speed of the field's direction [deg/s] (default 45)\n"
    "  --max-advance-rate-m-s U   largest advance speed [m/s] (default 0.005)\n"
    "  --tip-step-m H         largest movement of the tip between waypoints [m] (default 0.0005)\n",
    MODEL_HELP,
    PLAN_SYSTEM_HELP,
    ROD3_HELP,
    "  --max-current-rate-A-s R   with --system: largest rate of change of each coil's current [A/s] (default:\n"
    "                         none); a step whose currents change faster takes longer\n",
    "  --svg FILE             draw the field's directions on the sphere and the tip's track\n"
    "  --json                 print one JSON object: safe, route, variant, duration_s, waypoints (a list of {t_s,\n"
    "                         field_vector_mT, advance_m, tip_m}), arrival_tip_m, goal_tip_m, arrived, goal\n"
    "                         ({field_mT, angle_deg, azimuth_deg, advance_m}), snap ({t_s, kind (\"fold\" or\n"
    "                         \"out_of_plane\"), field_vector_mT, tip_m}, null without one), candidates (every\n"
    "                         route tried: {route, variant, safe, arrived, duration_s, snap}), message when unsafe;\n"
    "                         with --system the coils' members (system, coil_names, clamp_at_m, clamp_rpy_deg when\n"
    "                         given), each waypoint's currents_A, and each candidate's within_limits\n",
    "\n"
    "With --system (and without --uniform) the route is chosen by the 3-D rod in the field the coils make along it\n"
    "(the model \"rod3\"): each of the uniform planner's routes (or the forced one) is planned as above, its\n"
    "waypoints carrying their currents, and followed by the 3-D rod from the 3-D ramp state of the start's\n"
    "currents, leg by leg, the currents linear between consecutive waypoints, each step judged by the full Hessian;\n"
    "where its verdict turns (or the branch ends) the rod snaps. A route the uniform model sees snap is followed on\n"
    "past its last waypoint, through the uniform snap's field and a tenth of its size beyond, to place the 3-D\n"
    "snap. The route chosen is the fastest one that stays stable in 3-D and arrives where a 3-D ramp of the goal's\n"
    "currents puts the rod, else the one that gets furthest (routes only the 3-D rod would find are not tried). The\n"
    "3-D follow takes a path at one advance (the start's) and the start's ramp state (not --from-tip-angle-deg).\n"
    "Its JSON adds model and uniform_safe (the uniform model's verdict of the chosen route; safe and arrived are\n"
    "the 3-D ones, uniform_arrived beside), each waypoint's tip_m is the 3-D tip (null beyond a snap) beside\n"
    "uniform_tip_m, arrival_tip_m the last waypoint's 3-D tip beside uniform_arrival_tip_m, end_tip_m where the 3-D\n"
    "rod ends (the last stable state before a snap), goal_tip_m the goal's 3-D ramp state's tip (null when the\n"
    "route does not get there) beside uniform_goal_tip_m, snap the 3-D snap ({t_s, kind (\"fold\" or \"unstable\"),\n"
    "leg (from that waypoint to the next; the last waypoint's: the leg past it), fraction and snap_fraction (of the\n"
    "leg, the first point found unstable, to 1e-5 of it), currents_A and t_s there (t_s linear in the fraction\n"
    "between the leg's waypoints' times, past the last waypoint at the rate from it to the uniform snap), tip_m\n"
    "(the last stable tip)}, null without one) beside uniform_snap (the uniform model's), solves (of every route's\n"
    "follow), routes_3d (each route tried: {route, chosen, uniform_safe, safe, arrived, snapped, snap_leg (as\n"
    "snap's leg; null without a snap past the start), snap_fraction, waypoints_reached, duration_s, solves}) and\n"
    "clamp_rpy_deg; candidates are the chosen route's variants in the uniform model\n"
    "\n"
    "exit status: 0 a safe path (with the 3-D rod: safe in 3-D); 1 no safe path (the best one tried, or the forced\n"
    "route, is printed with its snap), or the target cannot be reached or pressed, or with --system the start, the\n"
    "goal or the forced route lies beyond the coils' limits (its first field beyond them is printed); 2 bad input\n",
    NULL};

static void json_mT(json_writer *j, const char *key, const double b[3])
{
  const double mT[3] = {b[0] * MT_PER_T, b[1] * MT_PER_T, b[2] * MT_PER_T};
  json_numbers(j, key, mT, 3);
}

/* What the JSON and the text say of the route mscr_rod3_plan_compute chose (its own rule: each of the planar
 * planner's routes followed in 3-D, chosen by the 3-D verdicts), in the numbering this command has always printed:
 * a leg goes from waypoint `leg` to the next, and n - 1 (n the waypoints) is the leg the core follows past the last
 * waypoint, through the uniform model's snap. */
typedef struct {
  const mscr_rod3_plan *r3;
  int forced;        /* the route was --route's */
  int start_ok;      /* the ramp reached the start's currents */
  int snapped, fold; /* the full Hessian's verdict turned on a leg past the start (fold: its branch ended) */
  size_t leg;        /* with snapped: from waypoint leg to leg + 1 */
  double fraction;   /* of the leg: the first point found unstable (to the spec's resolution) */
  double time;       /* [s] at that point: linear in the leg's fraction between its waypoints' times */
  double currents[MSCR_SYSTEM_COILS_MAX]; /* [A] at that point (NaN when the backward model has none) */
  double arrival[3];                      /* [m] the last waypoint's 3-D tip (NaN when not reached) */
  unsigned solves;                        /* the 3-D solves of every route's follow */
} follow3;

static void follow3_set(const mscr_rod3_plan *r3, follow3 *f)
{
  const mscr_path_track *t = r3->plan->track;
  const mscr_rod3_route *r = &r3->routes[r3->chosen];
  const size_t n = t->n_waypoints, nc = t->n_coils;
  memset(f, 0, sizeof *f);
  f->r3 = r3;
  for (size_t k = 0; k < r3->n_routes; ++k)
    f->solves += r3->routes[k].track.solves;
  f->start_ok = r->track.reached >= 1;
  for (int a = 0; a < 3; a++)
    f->arrival[a] = n > 0 ? r3->tips[3 * (n - 1) + a] : NAN;
  if (!f->start_ok || !r->track.snapped || r->track.snap_leg == 0 || n == 0) return;
  const size_t k = r->track.snap_leg; /* the core's: from waypoint k - 1 to k, n past the last one */
  f->snapped = 1;
  f->fold = r->track.fold;
  f->leg = k - 1;
  f->fraction = r->track.snap_fraction;
  f->time = r->snap_time;
  memcpy(f->currents, r->track.snap_currents, nc * sizeof *f->currents);
}

/* The 3-D snap of f, as the path's snap. */
static void json_snap3(json_writer *j, const char *key, const follow3 *f, size_t n_coils)
{
  if (!f->snapped) {
    json_number(j, key, NAN);
    return;
  }
  json_open_object(j, key);
  json_number(j, "t_s", f->time);
  json_string(j, "kind", f->fold ? "fold" : "unstable");
  json_integer(j, "leg", (long long)f->leg);
  json_number(j, "fraction", f->fraction);
  json_number(j, "snap_fraction", f->fraction);
  json_numbers(j, "currents_A", f->currents, n_coils);
  json_numbers(j, "tip_m", f->r3->end_tip, 3);
  json_close(j);
}

/* Every route's verdicts in the uniform model and in 3-D. */
static void json_routes3(json_writer *j, const mscr_rod3_plan *r3)
{
  json_open_list(j, "routes_3d");
  for (size_t k = 0; k < r3->n_routes; ++k) {
    const mscr_rod3_route *r = &r3->routes[k];
    const int past_start = r->track.snapped && r->track.snap_leg > 0;
    json_open_object(j, NULL);
    json_string(j, "route", mscr_route_name(r->route));
    json_bool(j, "chosen", k == r3->chosen);
    json_bool(j, "uniform_safe", r->planar_safe);
    json_bool(j, "safe", r->safe);
    json_bool(j, "arrived", r->arrived);
    json_bool(j, "snapped", r->track.snapped);
    json_number(j, "snap_leg", past_start ? (double)(r->track.snap_leg - 1) : NAN);
    json_number(j, "snap_fraction", r->track.snapped ? r->track.snap_fraction : NAN);
    json_integer(j, "waypoints_reached", (long long)r->track.reached);
    json_number(j, "duration_s", r->duration);
    json_integer(j, "solves", r->track.solves);
    json_close(j);
  }
  json_close(j);
}

static void json_candidates(json_writer *j, const mscr_path_plan *plan, const plan_system *ps)
{
  char variant[96];
  json_open_list(j, "candidates");
  for (size_t k = 0; k < plan->n_candidates; k++) {
    const mscr_path_candidate *c = &plan->candidates[k];
    json_open_object(j, NULL);
    json_string(j, "route", mscr_route_name(c->route));
    mscr_route_variant_name(c->route, c->variant, variant, sizeof variant);
    json_string(j, "variant", variant);
    json_bool(j, "safe", c->safe);
    json_bool(j, "arrived", c->arrived);
    json_number(j, "duration_s", c->duration);
    json_string(j, "snap", mscr_snap_kind_name(c->snap));
    if (ps->system) json_bool(j, "within_limits", c->within_limits);
    json_close(j);
  }
  json_close(j);
}

static void json_uniform_snap(json_writer *j, const char *key, const mscr_path_track *t)
{
  if (t->snap.kind != MSCR_SNAP_NONE) {
    json_open_object(j, key);
    json_number(j, "t_s", t->snap.time);
    json_string(j, "kind", mscr_snap_kind_name(t->snap.kind));
    json_mT(j, "field_vector_mT", t->snap.field_vector);
    json_numbers(j, "tip_m", t->snap.before.tip, 3);
    json_close(j);
  } else {
    json_number(j, key, NAN);
  }
}

static void json_goal(json_writer *j, const mscr_path_plan *plan)
{
  json_open_object(j, "goal");
  json_number(j, "field_mT", plan->goal.field * MT_PER_T);
  json_number(j, "angle_deg", degrees(plan->goal.field_angle));
  json_number(j, "azimuth_deg", degrees(plan->goal.azimuth));
  json_number(j, "advance_m", plan->goal.advance);
  json_close(j);
}

/* The coils' members of an answer with a system; clamp_rpy_deg when given (always with the 3-D rod). */
static void json_system_members(json_writer *j, const plan_system *ps, int rpy)
{
  if (!ps->system) return;
  json_system(j, ps->system);
  json_numbers(j, "clamp_at_m", ps->clamp, 3);
  if (rpy || ps->turned) json_numbers(j, "clamp_rpy_deg", ps->rpy_deg, 3);
  if (ps->warning[0]) json_string(j, "system_warning", ps->warning);
}

/* The uniform model's answer (without a system, or with --uniform). */
/* The track's waypoints: each one's tip, its 3-D tip from tips3 (3 per waypoint) with the uniform one beside when
 * tips3 is not NULL, and its currents when the track has them. */
static void json_waypoints(json_writer *j, const mscr_path_track *t, const double *tips3)
{
  json_open_list(j, "waypoints");
  for (size_t k = 0; k < t->n_waypoints; k++) {
    const mscr_path_waypoint *w = &t->waypoints[k];
    json_open_object(j, NULL);
    json_number(j, "t_s", w->time);
    json_mT(j, "field_vector_mT", w->field_vector);
    json_number(j, "advance_m", w->at.advance);
    json_numbers(j, "tip_m", tips3 ? tips3 + 3 * k : w->tip, 3);
    if (tips3) json_numbers(j, "uniform_tip_m", w->tip, 3);
    if (t->currents) json_numbers(j, "currents_A", t->currents + k * t->n_coils, t->n_coils);
    json_close(j);
  }
  json_close(j);
}

static void print_json(const mscr_path_plan *plan, mscr_scheme scheme, const plan_system *ps, const char *message)
{
  const mscr_path_track *t = plan->track;
  char variant[96];
  json_writer j;
  json_begin(&j, stdout);
  json_bool(&j, "safe", plan->safe);
  json_string(&j, "route", mscr_route_name(plan->route));
  mscr_route_variant_name(plan->route, plan->variant, variant, sizeof variant);
  json_string(&j, "variant", variant);
  json_number(&j, "duration_s", t->duration);
  json_string(&j, "scheme", mscr_scheme_name(scheme));
  json_waypoints(&j, t, NULL);
  json_numbers(&j, "arrival_tip_m", plan->arrival_tip, 3);
  json_numbers(&j, "goal_tip_m", plan->goal_tip, 3);
  json_bool(&j, "arrived", plan->arrived);
  json_goal(&j, plan);
  json_uniform_snap(&j, "snap", t);
  json_candidates(&j, plan, ps);
  json_system_members(&j, ps, 0);
  if (message) json_string(&j, "message", message);
  json_end(&j);
}

/* The 3-D answer: the route mscr_rod3_plan_compute chose, with its uniform plan beside. */
static void print_json3(const follow3 *f, mscr_scheme scheme, const plan_system *ps, const char *message)
{
  const mscr_rod3_plan *r3 = f->r3;
  const mscr_path_plan *plan = r3->plan;
  const mscr_path_track *t = plan->track;
  char variant[96];
  json_writer j;
  json_begin(&j, stdout);
  json_string(&j, "model", "rod3");
  json_bool(&j, "safe", r3->safe);
  json_bool(&j, "uniform_safe", plan->safe);
  json_string(&j, "route", mscr_route_name(plan->route));
  mscr_route_variant_name(plan->route, plan->variant, variant, sizeof variant);
  json_string(&j, "variant", variant);
  json_number(&j, "duration_s", t->duration);
  json_string(&j, "scheme", mscr_scheme_name(scheme));
  json_waypoints(&j, t, r3->tips);
  json_numbers(&j, "arrival_tip_m", f->arrival, 3);
  json_numbers(&j, "uniform_arrival_tip_m", plan->arrival_tip, 3);
  json_numbers(&j, "end_tip_m", r3->end_tip, 3);
  json_numbers(&j, "goal_tip_m", r3->goal_tip, 3);
  json_numbers(&j, "uniform_goal_tip_m", r3->uniform_goal_tip, 3);
  json_bool(&j, "arrived", r3->arrived);
  json_bool(&j, "uniform_arrived", plan->arrived);
  json_goal(&j, plan);
  json_snap3(&j, "snap", f, t->n_coils);
  json_integer(&j, "solves", f->solves);
  json_uniform_snap(&j, "uniform_snap", t);
  json_routes3(&j, r3);
  json_candidates(&j, plan, ps);
  json_system_members(&j, ps, 1);
  if (message) json_string(&j, "message", message);
  json_end(&j);
}

static void print_candidates(const mscr_path_plan *plan)
{
  char variant[96];
  for (size_t k = 0; k < plan->n_candidates; k++) {
    const mscr_path_candidate *c = &plan->candidates[k];
    mscr_route_variant_name(c->route, c->variant, variant, sizeof variant);
    printf("    %-12s %-48s %-7s %8.4g s%s%s%s\n", mscr_route_name(c->route), variant, c->safe ? "safe" : "unsafe",
           c->duration,
           c->snap != MSCR_SNAP_NONE ? "  snaps: "
           : c->arrived              ? ""
                                     : "  arrives elsewhere",
           c->snap != MSCR_SNAP_NONE ? mscr_snap_kind_name(c->snap) : "", c->within_limits ? "" : "  beyond the coils");
  }
}

/* The uniform model's snap after a label ("  snap       fold at ..."). */
static void print_uniform_snap(const char *label, const mscr_path_track *t)
{
  if (t->snap.kind == MSCR_SNAP_NONE) return;
  const double *b = t->snap.field_vector;
  printf("  %s%s at %.4g s, field (%.4g, %.4g, %.4g) mT, tip before (%.6g, %.6g, %.6g) m\n", label,
         mscr_snap_kind_name(t->snap.kind), t->snap.time, b[0] * MT_PER_T, b[1] * MT_PER_T, b[2] * MT_PER_T,
         t->snap.before.tip[0], t->snap.before.tip[1], t->snap.before.tip[2]);
}

static void print_human(const mscr_path_plan *plan, const plan_system *ps, const char *message)
{
  const mscr_path_track *t = plan->track;
  char variant[96];
  mscr_route_variant_name(plan->route, plan->variant, variant, sizeof variant);
  printf("path by the %s route%s%s%s: %s, %.4g s, %zu waypoints\n", mscr_route_name(plan->route),
         variant[0] ? " (" : "", variant, variant[0] ? ")" : "", plan->safe ? "safe" : "UNSAFE", t->duration,
         t->n_waypoints);
  if (message) printf("  %s\n", message);
  printf("  goal       %.6g mT at %.4f deg, azimuth %.4f deg, advance %.6g m\n", plan->goal.field * MT_PER_T,
         degrees(plan->goal.field_angle), degrees(plan->goal.azimuth), plan->goal.advance);
  printf("  goal tip   (%.6g, %.6g, %.6g) m\n", plan->goal_tip[0], plan->goal_tip[1], plan->goal_tip[2]);
  printf("  arrival    (%.6g, %.6g, %.6g) m%s\n", plan->arrival_tip[0], plan->arrival_tip[1], plan->arrival_tip[2],
         plan->arrived ? "" : " (not the goal's equilibrium)");
  if (ps->system && t->n_waypoints > 0) {
    /* The coils' currents at the goal: the last waypoint's. */
    print_plan_currents(ps, t->waypoints[t->n_waypoints - 1].field_vector);
  }
  print_uniform_snap("snap       ", t);
  printf("  routes tried:\n");
  print_candidates(plan);
}

static void print_human3(const follow3 *f, const plan_system *ps, const char *message)
{
  const mscr_rod3_plan *r3 = f->r3;
  const mscr_path_plan *plan = r3->plan;
  const mscr_path_track *t = plan->track;
  char variant[96];
  mscr_route_variant_name(plan->route, plan->variant, variant, sizeof variant);
  printf("path by the %s route%s%s%s, %s: %s, %.4g s, %zu waypoints\n", mscr_route_name(plan->route),
         variant[0] ? " (" : "", variant, variant[0] ? ")" : "",
         f->forced ? "as asked, followed by the 3-D rod in the coils' field"
                   : "chosen by the 3-D rod's verdicts in the coils' field",
         r3->safe ? "safe" : "UNSAFE", t->duration, t->n_waypoints);
  if (message) printf("  %s\n", message);
  printf("  goal       %.6g mT at %.4f deg, azimuth %.4f deg, advance %.6g m\n", plan->goal.field * MT_PER_T,
         degrees(plan->goal.field_angle), degrees(plan->goal.azimuth), plan->goal.advance);
  if (isfinite(r3->goal_tip[0]))
    printf("  goal tip   (%.6g, %.6g, %.6g) m in 3-D (the ramp of the goal's currents)\n"
           "             (%.6g, %.6g, %.6g) m in the uniform model\n",
           r3->goal_tip[0], r3->goal_tip[1], r3->goal_tip[2], plan->goal_tip[0], plan->goal_tip[1], plan->goal_tip[2]);
  else
    printf("  goal tip   (%.6g, %.6g, %.6g) m in the uniform model\n", plan->goal_tip[0], plan->goal_tip[1],
           plan->goal_tip[2]);
  if (t->n_waypoints > 0) print_plan_currents(ps, t->waypoints[t->n_waypoints - 1].field_vector);
  print_uniform_snap("uniform    the uniform model snaps: ", t);
  printf("  3-D        ");
  if (!f->start_ok)
    printf("no 3-D equilibrium at the start's currents\n");
  else if (f->snapped)
    printf("%s on the leg %zu at %.4g of it (%.4g s), tip before (%.6g, %.6g, %.6g) m\n",
           f->fold ? "the branch ends (a fold)" : "it loses stability", f->leg, f->fraction, f->time, r3->end_tip[0],
           r3->end_tip[1], r3->end_tip[2]);
  else if (t->snap.kind != MSCR_SNAP_NONE)
    printf("stable up to the uniform model's snap and past it\n");
  else
    printf("stable all along, arrives at (%.6g, %.6g, %.6g) m%s, %.6g mm from the uniform arrival\n", f->arrival[0],
           f->arrival[1], f->arrival[2], r3->arrived ? "" : " (not the goal's 3-D equilibrium)",
           distance3(f->arrival, plan->arrival_tip) * MT_PER_T);
  printf("  routes (the uniform model's verdict, the 3-D rod's):\n");
  for (size_t k = 0; k < r3->n_routes; ++k) {
    const mscr_rod3_route *r = &r3->routes[k];
    printf("    %-12s %-7s %-7s %8.4g s%s%s\n", mscr_route_name(r->route), r->planar_safe ? "safe" : "unsafe",
           r->safe ? "safe" : "unsafe", r->duration,
           r->track.snapped ? "  snaps in 3-D"
           : r->arrived     ? ""
                            : "  does not arrive in 3-D",
           k == r3->chosen ? "  (chosen)" : "");
  }
  printf("  the chosen route's variants in the uniform model:\n");
  print_candidates(plan);
}

int cmd_path(const char *cmd, int argc, char **argv)
{
  model_args margs = {0};
  plan_system_args sargs = {0};
  double current_rate = INFINITY;
  double from_field_mT = 0.0, from_angle_deg = 0.0, from_azimuth_deg = 0.0, from_advance = 0.0, from_tip_deg = 0.0;
  double to_field_mT = 0.0, to_angle_deg = 0.0, to_azimuth_deg = 0.0, to_advance = 0.0, press = 0.0;
  double field_rate = 0.0, turn_rate = 0.0, advance_rate = 0.0, tip_step = 0.0;
  const char *target_text = NULL, *range_text = NULL, *route_text = NULL, *svg = NULL;
  int json = 0, uniform = 0;
  option options[] = {
      MODEL_OPTIONS(&margs),
      flag_as(FLAG_FIELD_MT, "--from-field-mT", &from_field_mT),
      flag_as(FLAG_ANGLE_DEG, "--from-angle-deg", &from_angle_deg),
      flag_as(FLAG_AZIMUTH_DEG, "--from-azimuth-deg", &from_azimuth_deg),
      {.name = "--from-advance-m", .kind = NUMBER, .value = &from_advance, .min = 0.0, .max = 1e3},
      {.name = "--from-tip-angle-deg",
       .kind = NUMBER,
       .value = &from_tip_deg,
       .min = -4.0 * ANGLE_LIMIT_DEG,
       .max = 4.0 * ANGLE_LIMIT_DEG},
      flag_as(FLAG_FIELD_MT, "--to-field-mT", &to_field_mT),
      flag_as(FLAG_ANGLE_DEG, "--to-angle-deg", &to_angle_deg),
      flag_as(FLAG_AZIMUTH_DEG, "--to-azimuth-deg", &to_azimuth_deg),
      {.name = "--to-advance-m", .kind = NUMBER, .value = &to_advance, .min = 0.0, .max = 1e3},
      {.name = "--to-target-m", .kind = TEXT, .value = &target_text},
      flag(FLAG_PRESS_N, &press),
      flag(FLAG_ADVANCE_RANGE_M, &range_text),
      {.name = "--route", .kind = TEXT, .value = &route_text},
      {.name = "--max-field-rate-mT-s", .kind = NUMBER, .value = &field_rate, .min = 1e-9, .max = 1e9},
      {.name = "--max-turn-rate-deg-s", .kind = NUMBER, .value = &turn_rate, .min = 1e-9, .max = 1e9},
      {.name = "--max-advance-rate-m-s", .kind = NUMBER, .value = &advance_rate, .min = 1e-12, .max = 1e3},
      {.name = "--tip-step-m", .kind = NUMBER, .value = &tip_step, .min = 1e-9, .max = 1.0},
      PLAN_SYSTEM_OPTIONS(&sargs),
      ROD3_OPTIONS(&sargs, &uniform),
      {.name = "--max-current-rate-A-s", .kind = NUMBER, .value = &current_rate, .min = 1e-9, .max = 1e9},
      flag(FLAG_SVG, &svg),
      flag(FLAG_JSON, &json),
  };
  command c = {.name = cmd,
               .help = path_help,
               .options = options,
               .n_options = N_OPTIONS(options),
               .required = REQUIRED("--from-field-mT", "--from-angle-deg")};
  int code;
  if (options_parse(&c, argc, argv, &code)) return code;
#define GIVEN(name) option_given(&c, name)
  char why[512];
  mscr_route route = MSCR_ROUTE_AUTO;
  if (route_text && mscr_route_parse(route_text, &route, why, sizeof why) != MSCR_OK)
    return cli_error(cmd, "--route: %s", why);
  const int by_target = target_text != NULL;
  const char *const field_goal[] = {"--to-field-mT", "--to-angle-deg", "--to-azimuth-deg", "--to-advance-m"};
  for (size_t i = 0; by_target && i < 4; i++)
    if (GIVEN(field_goal[i])) return cli_error(cmd, "give either --to-target-m or %s, not both", field_goal[i]);
  if (!by_target) {
    if (!GIVEN("--to-field-mT") || !GIVEN("--to-angle-deg"))
      return cli_error(cmd, "a goal is required: --to-field-mT B --to-angle-deg PSI, or --to-target-m X,Y,Z");
    if (GIVEN("--press-N") || range_text)
      return cli_error(cmd, "%s needs --to-target-m", GIVEN("--press-N") ? "--press-N" : "--advance-range-m");
  }
  if (margs.advance_m && GIVEN("--from-advance-m"))
    return cli_error(cmd, "give either --advance-m or --from-advance-m, not both");
  double target[3] = {0.0, 0.0, 0.0};
  size_t n_target = 0;
  if (by_target && parse_list(target_text, target, 2, 3, &n_target) != 0)
    return cli_error(cmd, "--to-target-m must be two or three finite numbers X,Y[,Z] in m (got '%s')", target_text);
  double range[2] = {NAN, NAN};
  if (range_text && (code = advance_range_parse(cmd, range_text, &margs, range)) != 0) return code;
  if (svg && check_writable(svg, why, sizeof why) != 0) return cli_error(cmd, "--svg: %s", why);
  /* The longest advance asked for by a flag, which the model refuses beyond the core's bounds, naming the flag (the
   * design's own advance it checks itself). */
  const struct {
    const char *flag;
    int given;
    double advance;
  } advances[] = {{"--from-advance-m", GIVEN("--from-advance-m"), from_advance},
                  {"--to-advance-m", GIVEN("--to-advance-m"), to_advance},
                  {"--advance-range-m", range_text != NULL, range[1]}};
  for (size_t i = 0; i < sizeof advances / sizeof advances[0]; i++)
    if (advances[i].given && advances[i].advance > margs.advance_max) {
      margs.advance_max = advances[i].advance;
      margs.advance_max_flag = advances[i].flag;
    }

  if (GIVEN("--max-current-rate-A-s") && !sargs.system) return cli_error(cmd, "--max-current-rate-A-s needs --system");
  if ((code = rod3_flags_check(cmd, &sargs, uniform, NULL)) != 0) return code;
  const int rod3 = sargs.system && !uniform;
  if (rod3 && GIVEN("--from-tip-angle-deg"))
    return cli_error(cmd, "with --system the 3-D rod starts from the step-1 state of the start's currents: "
                          "--from-tip-angle-deg needs --uniform");
  plan_system ps;
  if ((code = plan_system_open(cmd, &sargs, &ps)) != 0) return code;
  model m;
  if ((code = model_open(cmd, &margs, &m)) != 0) {
    plan_system_close(&ps);
    return code;
  }
  if ((code = model_check_field(cmd, "--from-field-mT", from_field_mT, &m)) != 0 ||
      (!by_target && (code = model_check_field(cmd, "--to-field-mT", to_field_mT, &m)) != 0)) {
    plan_system_close(&ps);
    model_close(&m);
    return code;
  }
  if (!GIVEN("--from-advance-m")) from_advance = m.design->advance;
  if (!GIVEN("--to-advance-m")) to_advance = from_advance;
  if (isnan(range[0])) range[0] = range[1] = from_advance;
  const double advance_max = fmax(fmax(from_advance, to_advance), range[1]);
  mscr_path_spec spec;
  mscr_path_spec_default(&spec, &m.design->material);
  spec.shaft = m.shaft;
  if (GIVEN("--max-field-rate-mT-s")) spec.max_field_rate = field_rate / MT_PER_T;
  if (GIVEN("--max-turn-rate-deg-s")) spec.max_turn_rate = radians(turn_rate);
  if (GIVEN("--max-advance-rate-m-s")) spec.max_advance_rate = advance_rate;
  if (GIVEN("--tip-step-m")) spec.tip_step = tip_step;
  /* The clamp's pose: its axes the system's unless --clamp-rpy-deg turns them. */
  spec.system = ps.system;
  memcpy(spec.clamp, ps.clamp, sizeof spec.clamp);
  memcpy(spec.clamp_rotation, ps.rotation, sizeof spec.clamp_rotation);
  spec.max_current_rate = current_rate;

  const mscr_path_start start = {.at = {.field = from_field_mT / MT_PER_T,
                                        .field_angle = radians(from_angle_deg),
                                        .azimuth = radians(from_azimuth_deg),
                                        .advance = from_advance},
                                 .tip_angle = GIVEN("--from-tip-angle-deg") ? radians(from_tip_deg) : NAN};
  const mscr_path_goal goal = {.by_target = by_target,
                               .at = {.field = to_field_mT / MT_PER_T,
                                      .field_angle = radians(to_angle_deg),
                                      .azimuth = radians(to_azimuth_deg),
                                      .advance = to_advance},
                               .target = {target[0], target[1], target[2]},
                               .press_force = press,
                               .advance_min = range[0],
                               .advance_max = range[1]};
#undef GIVEN
  /* With a system: the route mscr_rod3_plan_compute chooses by the 3-D verdicts, and its uniform plan. */
  mscr_rod3_plan *r3 = NULL;
  mscr_path_plan *plan = NULL;
  const mscr_status s =
      rod3 ? mscr_rod3_plan_compute(m.plain, &start, &goal, route, &spec, &m.params, &r3, why, sizeof why)
           : mscr_path_plan_compute(m.plain, &start, &goal, route, &spec, &m.params, &plan, why, sizeof why);
  if (r3) plan = r3->plan;
  code = status_exit_code(s);
  if (code == EXIT_BAD_INPUT) {
    /* The core's refusal of an advance, in the words this command has always had. */
    const int changes = by_target ? range[0] != from_advance || range[1] != from_advance : to_advance != from_advance;
    mscr_rod3_plan_free(r3);
    plan_system_close(&ps);
    model_close(&m);
    if (rod3 && s == MSCR_EINVAL && changes && by_target)
      return cli_error(cmd,
                       "the 3-D follow takes a path at one advance, and --advance-range-m lets the plan advance the "
                       "catheter (%g to %g m): give --uniform for the uniform model alone",
                       range[0], range[1]);
    if (rod3 && s == MSCR_EINVAL && changes)
      return cli_error(cmd,
                       "the 3-D follow takes a path at one advance, and the plan advances the catheter (%g to %g "
                       "m): give --uniform for the uniform model alone",
                       from_advance, to_advance);
    return cli_error(cmd, "%s", why);
  }
  if (!plan) {
    /* No goal for the target, or no path could be followed: the reason is the answer. */
    if (json) {
      json_writer j;
      json_begin(&j, stdout);
      json_bool(&j, "safe", 0);
      json_string(&j, "message", why);
      json_end(&j);
    } else {
      printf("no path: %s\n", why);
    }
    mscr_rod3_plan_free(r3);
    plan_system_close(&ps);
    model_close(&m);
    return code;
  }
  char message3[512];
  const char *message = s == MSCR_OK               ? NULL
                        : route == MSCR_ROUTE_AUTO ? status_message(s)
                                                   : "the route asked for is not safe: it snaps or arrives elsewhere";
  follow3 f3;
  memset(&f3, 0, sizeof f3);
  if (r3) {
    follow3_set(r3, &f3);
    f3.forced = route != MSCR_ROUTE_AUTO;
    snprintf(message3, sizeof message3, "%s", why);
    if (s == MSCR_OK)
      message = NULL;
    else if (!f3.start_ok)
      message = "the 3-D rod has no equilibrium at the start's currents";
    else if (route == MSCR_ROUTE_AUTO)
      message = message3;
    else if (f3.snapped)
      message = "the route asked for is not safe: the 3-D rod snaps on it (the full Hessian's verdict)";
    else if (plan->track->snap.kind != MSCR_SNAP_NONE)
      message = "the route asked for is not safe: it snaps in the uniform model";
    else
      message = "the route asked for is not safe: the 3-D rod arrives elsewhere than the goal's 3-D equilibrium";
  }
  if (svg) {
    fig_path_input in = {.track = plan->track,
                         .length = m.design->material.length + advance_max,
                         .route = mscr_route_name(plan->route),
                         .safe = plan->safe};
    mscr_space_field_vector(plan->goal.field, plan->goal.field_angle, plan->goal.azimuth, in.goal_field);
    memcpy(in.goal_tip, plan->goal_tip, sizeof in.goal_tip);
    if (fig_space_path_write(svg, &in, why, sizeof why) != 0) {
      if (r3)
        mscr_rod3_plan_free(r3);
      else
        mscr_path_plan_free(plan);
      plan_system_close(&ps);
      model_close(&m);
      return output_error(cmd, "--svg", why);
    }
  }
  if (json) {
    if (r3)
      print_json3(&f3, m.params.scheme, &ps, message);
    else
      print_json(plan, m.params.scheme, &ps, message);
  } else {
    if (r3)
      print_human3(&f3, &ps, message);
    else
      print_human(plan, &ps, message);
    if (svg) printf("wrote %s\n", svg);
  }
  if (r3)
    mscr_rod3_plan_free(r3);
  else
    mscr_path_plan_free(plan);
  plan_system_close(&ps);
  model_close(&m);
  return code;
}
