/* mscr path: a path of fields from the current state to a goal that stays stable in 3-D and arrives. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "navigation.h"
#include "system_rod3.h"
#include "figures_space.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_space.h"
#include "svg.h"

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
    "With --system (and without --uniform) the route is still chosen by the uniform model (the planner above, the\n"
    "field at the clamp over the whole catheter), and then followed by the 3-D rod in the field the coils make\n"
    "along it (the model \"rod3\"): from the 3-D step-1 state of the start's currents, leg by leg, the currents\n"
    "linear between consecutive waypoints, each step judged by the full Hessian; where its verdict turns (or the\n"
    "branch ends) the rod snaps, and the path is unsafe. The 3-D follow takes a path at one advance and the start's\n"
    "ramp state (not --from-tip-angle-deg). Its JSON adds model and uniform_safe (the planner's verdict; safe is\n"
    "both), each waypoint's tip_m is the 3-D tip (null beyond a snap) beside uniform_tip_m, arrival_tip_m the 3-D\n"
    "arrival beside uniform_arrival_tip_m, snap the 3-D snap ({t_s, kind (\"fold\" or \"unstable\"), leg (from\n"
    "that waypoint to the next), fraction (of the leg, the last stable point), snap_fraction (the first unstable\n"
    "one), currents_A, tip_m (the last stable tip)}, null without one) beside uniform_snap (the planner's),\n"
    "solves and clamp_rpy_deg\n"
    "\n"
    "exit status: 0 a safe path; 1 no safe path (the best one tried, or the forced route, is printed with its snap),\n"
    "or the target cannot be reached or pressed, or with --system the start, the goal or the forced route lies\n"
    "beyond the coils' limits (its first field beyond them is printed); 2 bad input\n",
    NULL};

static void json_mT(json_writer *j, const char *key, const double b[3])
{
  const double mT[3] = {b[0] * MT_PER_T, b[1] * MT_PER_T, b[2] * MT_PER_T};
  json_numbers(j, key, mT, 3);
}

/* The plan's waypoints followed by the 3-D rod in the coils' field (mscr_rod3_follow, leg by leg, the currents linear
 * between consecutive waypoints), from the 3-D step-1 state of the start's currents. */
typedef struct {
  size_t n;             /* waypoints */
  double *tips;         /* 3 n [m]: each waypoint's 3-D tip, NaN beyond a snap */
  double arrival[3];    /* [m] the last waypoint's 3-D tip (NaN after a snap) */
  int start_ok;         /* the start's 3-D step-1 state was reached */
  int snapped, fold;    /* the full Hessian's verdict turned on a leg (fold: its branch ended) */
  size_t leg;           /* with snapped: from waypoint leg to leg + 1 */
  double fraction;      /* of the leg: the last stable point */
  double snap_fraction; /* of the leg: the first unstable one */
  double time;          /* [s] of the snap (the first unstable point) */
  double currents[MSCR_SYSTEM_COILS_MAX];
  double tip[3]; /* [m] the last stable tip before the snap */
  unsigned solves;
} follow3;

static void lerp_currents(const double *a, const double *b, double s, size_t n, double *out)
{
  for (size_t k = 0; k < n; ++k)
    out[k] = a[k] + s * (b[k] - a[k]);
}

/* Follow the track of plan in 3-D into f (f->tips allocated here): 0, or the exit code after one error line. */
static int follow_rod3(const char *cmd, const model *m, const plan_system *ps, const mscr_path_plan *plan, follow3 *f)
{
  const mscr_path_track *t = plan->track;
  memset(f, 0, sizeof *f);
  f->arrival[0] = f->arrival[1] = f->arrival[2] = NAN;
  if (!t->currents || t->n_waypoints == 0) return cli_error(cmd, "the plan carries no currents to follow in 3-D");
  const size_t n = t->n_waypoints, nc = t->n_coils;
  const double advance = t->waypoints[0].at.advance;
  for (size_t k = 1; k < n; ++k)
    if (t->waypoints[k].at.advance != advance)
      return cli_error(cmd,
                       "the 3-D follow takes a path at one advance, and the plan advances the catheter (%g to "
                       "%g m): give --uniform for the uniform model alone",
                       advance, t->waypoints[k].at.advance);
  for (size_t k = 0; k < n * nc; ++k)
    if (!isfinite(t->currents[k])) return cli_error(cmd, "a waypoint of the plan has no currents within the coils");
  f->n = n;
  f->tips = malloc(3 * n * sizeof *f->tips);
  if (!f->tips) return status_error(cmd, MSCR_ENOMEM, NULL, status_message(MSCR_ENOMEM));
  for (size_t k = 0; k < 3 * n; ++k)
    f->tips[k] = NAN;
  char why[1024] = "";
  mscr_rod *rod = NULL;
  mscr_status s = mscr_rod_advance(m->plain, &m->shaft, advance, &rod, why, sizeof why);
  if (s != MSCR_OK) return status_error(cmd, s, "the 3-D rod at the path's advance", why);
  rod3_kit k;
  int code = rod3_kit_open(cmd, rod, &k);
  if (code) {
    mscr_rod_free(rod);
    return code;
  }
  mscr_field3_system fs;
  mscr_field3_system_set(&fs, ps->system, ps->clamp, ps->rotation, t->currents);
  double b[3], g9[9];
  if ((code = rod3_field_at_clamp(cmd, &fs, b, g9)) != 0 ||
      (code = rod3_step1(cmd, "the start's currents", rod, &fs, &m->params, &k, k.state, &s)) != 0)
    goto done;
  f->solves = 1;
  f->start_ok = s == MSCR_OK;
  if (!f->start_ok) goto done;
  memcpy(f->tips, k.state->tip, sizeof k.state->tip);
  /* Each leg in steps of at most a quarter of it (a leg moves the uniform tip by at most --tip-step-m), the snap
   * located to a thousandth of the leg. */
  const double max_step = 0.25, resolution = 1e-3;
  for (size_t leg = 0; leg + 1 < n; ++leg) {
    const double *to = t->currents + (leg + 1) * nc;
    mscr_rod3_follow_result r;
    s = mscr_rod3_follow(rod, &fs, to, max_step, resolution, &m->params, k.work, k.state, k.spare, &r, why, sizeof why);
    f->solves += r.solves;
    if (s == MSCR_EUNSAFE) {
      const double t0 = t->waypoints[leg].time, t1 = t->waypoints[leg + 1].time;
      f->snapped = 1;
      f->fold = r.fold;
      f->leg = leg;
      f->fraction = r.fraction;
      f->snap_fraction = r.snap_fraction;
      f->time = t0 + r.snap_fraction * (t1 - t0);
      lerp_currents(t->currents + leg * nc, to, r.snap_fraction, nc, f->currents);
      memcpy(f->tip, k.state->tip, sizeof f->tip);
      goto done;
    }
    if (s != MSCR_OK) {
      code = status_exit_code(s) == EXIT_BAD_INPUT
                 ? cli_error(cmd, "the 3-D follow of the leg %zu: %s", leg, why[0] ? why : status_message(s))
                 : status_error(cmd, s, "the 3-D follow", why[0] ? why : status_message(s));
      goto done;
    }
    memcpy(fs.currents, to, nc * sizeof *to);
    memcpy(f->tips + 3 * (leg + 1), k.state->tip, sizeof k.state->tip);
  }
  memcpy(f->arrival, f->tips + 3 * (n - 1), sizeof f->arrival);
  if (t->snap.kind != MSCR_SNAP_NONE) {
    /* The planner's track ends before its snap: one more leg along its route's tangent, through the field where it
     * snaps and on by the length of the track's last leg (in currents), so that the 3-D rod crosses a snap at the
     * same place, and one sooner is found too. */
    double to[MSCR_SYSTEM_COILS_MAX];
    if (!plan_system_currents(ps, t->snap.field_vector, to)) goto done;
    const double *last = t->currents + (n - 1) * nc, *before = n > 1 ? t->currents + (n - 2) * nc : last;
    double d = 0.0, step = 0.0;
    for (size_t c = 0; c < nc; ++c) {
      d += (to[c] - last[c]) * (to[c] - last[c]);
      step += (last[c] - before[c]) * (last[c] - before[c]);
    }
    d = sqrt(d);
    step = n > 1 ? sqrt(step) : d;
    const double ahead = d > 0.0 ? step / d : 0.0;
    for (size_t c = 0; c < nc; ++c)
      to[c] += ahead * (to[c] - last[c]);
    mscr_rod3_follow_result r;
    s = mscr_rod3_follow(rod, &fs, to, max_step, resolution, &m->params, k.work, k.state, k.spare, &r, why, sizeof why);
    f->solves += r.solves;
    if (s == MSCR_EUNSAFE) {
      const double t0 = t->waypoints[n - 1].time, t1 = t0 + (1.0 + ahead) * (t->snap.time - t0);
      f->snapped = 1;
      f->fold = r.fold;
      f->leg = n - 1;
      f->fraction = r.fraction;
      f->snap_fraction = r.snap_fraction;
      f->time = t0 + r.snap_fraction * (t1 - t0);
      lerp_currents(fs.currents, to, r.snap_fraction, nc, f->currents);
      memcpy(f->tip, k.state->tip, sizeof f->tip);
    } else if (s != MSCR_OK) {
      code = status_error(cmd, s, "the 3-D follow to the planner's snap", why[0] ? why : status_message(s));
    }
  }
done:
  rod3_kit_close(&k);
  mscr_rod_free(rod);
  return code;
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
  json_number(j, "snap_fraction", f->snap_fraction);
  json_numbers(j, "currents_A", f->currents, n_coils);
  json_numbers(j, "tip_m", f->tip, 3);
  json_close(j);
}

/* The answer; f3 the 3-D follow (NULL: the uniform model alone, as without a system). */
static void print_json(const mscr_path_plan *plan, mscr_scheme scheme, const plan_system *ps, const char *message,
                       const follow3 *f3)
{
  const mscr_path_track *t = plan->track;
  char variant[96];
  json_writer j;
  json_begin(&j, stdout);
  if (f3) {
    json_string(&j, "model", "rod3");
    json_bool(&j, "safe", plan->safe && f3->start_ok && !f3->snapped);
    json_bool(&j, "uniform_safe", plan->safe);
  } else {
    json_bool(&j, "safe", plan->safe);
  }
  json_string(&j, "route", mscr_route_name(plan->route));
  mscr_route_variant_name(plan->route, plan->variant, variant, sizeof variant);
  json_string(&j, "variant", variant);
  json_number(&j, "duration_s", t->duration);
  json_string(&j, "scheme", mscr_scheme_name(scheme));
  json_open_list(&j, "waypoints");
  for (size_t k = 0; k < t->n_waypoints; k++) {
    const mscr_path_waypoint *w = &t->waypoints[k];
    json_open_object(&j, NULL);
    json_number(&j, "t_s", w->time);
    json_mT(&j, "field_vector_mT", w->field_vector);
    json_number(&j, "advance_m", w->at.advance);
    if (f3) {
      json_numbers(&j, "tip_m", f3->tips + 3 * k, 3);
      json_numbers(&j, "uniform_tip_m", w->tip, 3);
    } else {
      json_numbers(&j, "tip_m", w->tip, 3);
    }
    if (t->currents) json_numbers(&j, "currents_A", t->currents + k * t->n_coils, t->n_coils);
    json_close(&j);
  }
  json_close(&j);
  if (f3) {
    json_numbers(&j, "arrival_tip_m", f3->arrival, 3);
    json_numbers(&j, "uniform_arrival_tip_m", plan->arrival_tip, 3);
  } else {
    json_numbers(&j, "arrival_tip_m", plan->arrival_tip, 3);
  }
  json_numbers(&j, "goal_tip_m", plan->goal_tip, 3);
  json_bool(&j, "arrived", plan->arrived);
  json_open_object(&j, "goal");
  json_number(&j, "field_mT", plan->goal.field * MT_PER_T);
  json_number(&j, "angle_deg", degrees(plan->goal.field_angle));
  json_number(&j, "azimuth_deg", degrees(plan->goal.azimuth));
  json_number(&j, "advance_m", plan->goal.advance);
  json_close(&j);
  if (f3) {
    json_snap3(&j, "snap", f3, t->n_coils);
    json_integer(&j, "solves", f3->solves);
  }
  const char *snap_key = f3 ? "uniform_snap" : "snap";
  if (t->snap.kind != MSCR_SNAP_NONE) {
    json_open_object(&j, snap_key);
    json_number(&j, "t_s", t->snap.time);
    json_string(&j, "kind", mscr_snap_kind_name(t->snap.kind));
    json_mT(&j, "field_vector_mT", t->snap.field_vector);
    json_numbers(&j, "tip_m", t->snap.before.tip, 3);
    json_close(&j);
  } else {
    json_number(&j, snap_key, NAN);
  }
  json_open_list(&j, "candidates");
  for (size_t k = 0; k < plan->n_candidates; k++) {
    const mscr_path_candidate *c = &plan->candidates[k];
    json_open_object(&j, NULL);
    json_string(&j, "route", mscr_route_name(c->route));
    mscr_route_variant_name(c->route, c->variant, variant, sizeof variant);
    json_string(&j, "variant", variant);
    json_bool(&j, "safe", c->safe);
    json_bool(&j, "arrived", c->arrived);
    json_number(&j, "duration_s", c->duration);
    json_string(&j, "snap", mscr_snap_kind_name(c->snap));
    if (ps->system) json_bool(&j, "within_limits", c->within_limits);
    json_close(&j);
  }
  json_close(&j);
  if (ps->system) {
    json_system(&j, ps->system);
    json_numbers(&j, "clamp_at_m", ps->clamp, 3);
    if (f3 || ps->turned) json_numbers(&j, "clamp_rpy_deg", ps->rpy_deg, 3);
    if (ps->warning[0]) json_string(&j, "system_warning", ps->warning);
  }
  if (message) json_string(&j, "message", message);
  json_end(&j);
}

static void print_human(const mscr_path_plan *plan, const plan_system *ps, const char *message, const follow3 *f3)
{
  const mscr_path_track *t = plan->track;
  char variant[96];
  mscr_route_variant_name(plan->route, plan->variant, variant, sizeof variant);
  printf("path by the %s route%s%s%s%s: %s, %.4g s, %zu waypoints\n", mscr_route_name(plan->route),
         variant[0] ? " (" : "", variant, variant[0] ? ")" : "", f3 ? " planned by the uniform model" : "",
         plan->safe ? "safe" : "UNSAFE", t->duration, t->n_waypoints);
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
  if (t->snap.kind != MSCR_SNAP_NONE) {
    const double *b = t->snap.field_vector;
    printf("  snap       %s at %.4g s, field (%.4g, %.4g, %.4g) mT, tip before (%.6g, %.6g, %.6g) m\n",
           mscr_snap_kind_name(t->snap.kind), t->snap.time, b[0] * MT_PER_T, b[1] * MT_PER_T, b[2] * MT_PER_T,
           t->snap.before.tip[0], t->snap.before.tip[1], t->snap.before.tip[2]);
  }
  if (f3) {
    printf("  3-D        the route followed by the 3-D rod in the coils' field: ");
    if (!f3->start_ok)
      printf("no 3-D equilibrium at the start's currents\n");
    else if (f3->snapped)
      printf("%s on the leg %zu at %.4g of it (%.4g s), tip before (%.6g, %.6g, %.6g) m\n",
             f3->fold ? "the branch ends (a fold)" : "it loses stability", f3->leg, f3->snap_fraction, f3->time,
             f3->tip[0], f3->tip[1], f3->tip[2]);
    else
      printf("stable all along, arrives at (%.6g, %.6g, %.6g) m, %.6g mm from the uniform arrival\n", f3->arrival[0],
             f3->arrival[1], f3->arrival[2], distance3(f3->arrival, plan->arrival_tip) * MT_PER_T);
  }
  printf("  routes tried:\n");
  for (size_t k = 0; k < plan->n_candidates; k++) {
    const mscr_path_candidate *c = &plan->candidates[k];
    mscr_route_variant_name(c->route, c->variant, variant, sizeof variant);
    printf("    %-12s %-48s %-7s %8.4g s%s%s%s\n", mscr_route_name(c->route), variant, c->safe ? "safe" : "unsafe",
           c->duration,
           c->snap != MSCR_SNAP_NONE ? "  snaps: "
           : c->arrived              ? ""
                                     : "  arrives elsewhere",
           c->snap != MSCR_SNAP_NONE ? mscr_snap_kind_name(c->snap) : "",
           c->within_limits ? "" : "  beyond the coils");
  }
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
  mscr_path_plan *plan = NULL;
  const mscr_status s = mscr_path_plan_compute(m.plain, &start, &goal, route, &spec, &m.params, &plan, why, sizeof why);
  code = status_exit_code(s);
  if (code == EXIT_BAD_INPUT) {
    plan_system_close(&ps);
    model_close(&m);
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
    plan_system_close(&ps);
    model_close(&m);
    return code;
  }
  const char *message = s == MSCR_OK               ? NULL
                        : route == MSCR_ROUTE_AUTO ? status_message(s)
                                                   : "the route asked for is not safe: it snaps or arrives elsewhere";
  /* With a system: the planned route followed by the 3-D rod in the coils' field. */
  follow3 f3;
  memset(&f3, 0, sizeof f3);
  if (rod3) {
    const int c3 = follow_rod3(cmd, &m, &ps, plan, &f3);
    if (c3) {
      free(f3.tips);
      mscr_path_plan_free(plan);
      plan_system_close(&ps);
      model_close(&m);
      return c3;
    }
    if ((!f3.start_ok || f3.snapped) && code == EXIT_OK) {
      code = EXIT_NO_SOLUTION;
      message = f3.start_ok ? "the 3-D rod snaps on the planned route (the full Hessian's verdict)"
                            : "the 3-D rod has no equilibrium at the start's currents";
    }
  }
  if (svg) {
    fig_path_input in = {.track = plan->track,
                         .length = m.design->material.length + advance_max,
                         .route = mscr_route_name(plan->route),
                         .safe = plan->safe};
    mscr_space_field_vector(plan->goal.field, plan->goal.field_angle, plan->goal.azimuth, in.goal_field);
    memcpy(in.goal_tip, plan->goal_tip, sizeof in.goal_tip);
    if (fig_space_path_write(svg, &in, why, sizeof why) != 0) {
      free(f3.tips);
      mscr_path_plan_free(plan);
      plan_system_close(&ps);
      model_close(&m);
      return output_error(cmd, "--svg", why);
    }
  }
  if (json)
    print_json(plan, m.params.scheme, &ps, message, rod3 ? &f3 : NULL);
  else {
    print_human(plan, &ps, message, rod3 ? &f3 : NULL);
    if (svg) printf("wrote %s\n", svg);
  }
  free(f3.tips);
  mscr_path_plan_free(plan);
  plan_system_close(&ps);
  model_close(&m);
  return code;
}
