/* mscr reach: the field (B1, psi) whose step-1 tip lands on a target point. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "mscr/mscr_currents.h"
#include "mscr/mscr_goal.h"
#include "mscr/mscr_reach.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_workspace_map.h"
#include "navigation.h"
#include "system_rod3.h"

static const char *const reach_help[] = {
    "usage: mscr reach --design PHI,... --target-m X,Y[,Z] [flags]\n"
    "\n"
    "The field (B1, psi) with B1 at most the maximum field whose free-tip equilibrium (step 1) puts the tip on the\n"
    "target point (X, Y) [m] in the clamp's frame (the rod starts along +x); among several, the smallest B1.\n"
    "\n"
    "In space (a target X,Y,Z, or --advance-range-m, or --press-N): the target's bending plane about +x gives the\n"
    "azimuth, the advance of the catheter runs over a range, and the smallest B1 over the range wins (ties to the\n"
    "smallest advance); the answer adds the azimuth, the field vector and the advance.\n"
    "\n"
    "  --target-m X,Y[,Z]     target tip point [m]; Z (default 0) puts it out of the x-y plane\n"
    "  --advance-range-m MIN,MAX  advances of the catheter allowed [m], 0 <= MIN <= MAX (default: the design's\n"
    "                         advance, --advance-m S meaning the range S,S; not both flags);\n",
    BOUND_ELEMENTS_HELP,
    "  --press-N R            reach to press: only answers from which raising the field in the same direction up\n"
    "                         to the maximum presses on the target with the force R [N] (positive) count\n",
    MODEL_HELP,
    PLAN_SYSTEM_HELP,
    ROD3_HELP,
    "  --map                  compute the design's workspace map first (as mscr workspace does) and start from its\n"
    "                         sample nearest the target; when that misses a target the map contains (or has within\n"
    "                         two outline accuracies), the built-in first guesses are tried too and the better\n"
    "                         answer kept. Without --map the built-in first guesses alone. Planar targets X,Y only\n"
    "                         (not with Z, --advance-range-m or --press-N);\n",
    BOUND_MAP_HELP,
    "  --map-field-step-mT DB spacing of the map's B1 grid [mT] (default 1; needs --map)\n"
    "  --map-angle-step-deg DPSI  spacing of the map's field-angle grid [deg] (default 1; needs --map)\n"
    "  --map-threads N        threads for the map (default: all cores; needs --map; the answer does not depend\n"
    "                         on it)\n"
    "  --json                 print one JSON object: reachable, field_mT, angle_deg, tip_x_m, tip_y_m,\n"
    "                         tip_angle_deg, distance_m, target_x_m, target_y_m, max_field_mT, elements,\n"
    "                         first_guess (\"built-in\", \"map\" or \"map, then built-in\"), with --map\n"
    "                         map_field_step_mT and map_angle_step_deg (and message when unreachable). In space\n"
    "                         first_guess is left out and these are added: azimuth_deg, field_vector_mT\n"
    "                         ([x, y, z]), advance_m, tip_z_m, target_z_m, advance_range_m ([MIN, MAX]),\n"
    "                         reaches, and with --press-N pressable, requested_force_N, press_field_mT (B2)\n"
    "                         and press_force_N (the force at B2; the largest available when it falls short;\n"
    "                         null when the target is not reached); elements counts the answer's rod. With\n"
    "                         --system --uniform: the coils' members (system, coil_names, currents_A of the field\n"
    "                         vector, clamp_at_m, clamp_rpy_deg when given) and max_feasible_field_mT, the largest "
    "field along the answer's\n"
    "                         direction within the coils and the maximum field\n",
    "\n"
    "With --system (and without --uniform) the answer is the 3-D rod's in the field the coils make along it (the\n"
    "model \"rod3\"): the unknowns are the field at the clamp, made by the backward model's currents (for more than\n"
    "three coils the least-norm currents within the limits that make it), started at the uniform model's answer,\n"
    "whose advance is kept; the tip of the 3-D rod in those currents' field lands on the target. With --press-N the\n"
    "same currents rise together (c times, c >= 1, within the coils' limits) until the pinned 3-D tip presses with R.\n"
    "Not with --map. Its JSON: model, reachable, field_mT, angle_deg, azimuth_deg, field_vector_mT (at the clamp, in\n"
    "the clamp's frame), advance_m, tip_x_m, tip_y_m, tip_z_m (the 3-D tip), distance_m, target_x_m, target_y_m,\n"
    "target_z_m, advance_range_m, max_field_mT, elements, scheme, stable (the full Hessian's verdict), solves,\n"
    "uniform_tip_m (the uniform model's tip for the answer's field at the clamp), uniform_error_m (its distance to\n"
    "the 3-D tip), uniform_field_mT and uniform_field_vector_mT (the uniform model's own answer to the target),\n"
    "uniform_currents_A (its currents), uniform_miss_m (how far the 3-D tip lands from the target with them), the\n"
    "coils' members (system, coil_names, currents_A, clamp_at_m, clamp_rpy_deg, in_workspace, system_warning) and\n"
    "max_feasible_field_mT; with --press-N pressable, requested_force_N, press_scale (c), press_currents_A,\n"
    "press_field_mT (|B| at the clamp), press_force_vector_N and press_force_N; message unless reached (and\n"
    "pressing)\n",
    "\n"
    "exit status: 0 reached (and pressing with --press-N); 1 unreachable within the maximum field (the nearest\n"
    "reachable tip and its field are printed), or reached but unable to press with R (the largest force available\n"
    "is printed), or with --system reached (or pressing) only beyond the coils' limits (the nearest feasible tip and\n"
    "the largest feasible field along its direction are printed), or the map could not be computed; 2 bad input\n",
    NULL};

/* Begin the JSON answer on stdout with the members both forms start with: reachable, the field and its angle. */
static void json_reach_begin(json_writer *j, int reachable, const mscr_space_reach_result *r)
{
  json_begin(j, stdout);
  json_bool(j, "reachable", reachable);
  json_number(j, "field_mT", r->field * MT_PER_T);
  json_number(j, "angle_deg", degrees(r->field_angle));
}

/* The members of an answer in space after its tip: the target, the advance range, the field limit, the answer's
 * element count and the scheme. */
static void json_reach_in_space(json_writer *j, const double target[3], const double range[2], const mscr_goal_spec *g,
                                size_t elements, mscr_scheme scheme)
{
  json_number(j, "target_x_m", target[0]);
  json_number(j, "target_y_m", target[1]);
  json_number(j, "target_z_m", target[2]);
  json_numbers(j, "advance_range_m", range, 2);
  json_number(j, "max_field_mT", g->space.reach.max_field * MT_PER_T);
  json_integer(j, "elements", (long long)elements);
  json_string(j, "scheme", mscr_scheme_name(scheme));
}

/* With a system: the currents of the answer's field and the largest field along its direction. */
static void json_reach_currents(json_writer *j, const plan_system *ps, const mscr_goal_spec *g,
                                const mscr_space_reach_result *r)
{
  if (!ps->system) return;
  json_plan_currents(j, ps, r->field_vector);
  json_number(j, "max_feasible_field_mT",
              mscr_field_cap(ps->limit, g->space.reach.max_field, r->field_angle, r->azimuth) * MT_PER_T);
}

static void print_reach_currents(const plan_system *ps, const mscr_goal_spec *g, const mscr_space_reach_result *r)
{
  if (!ps->system) return;
  print_plan_currents(ps, r->field_vector);
  printf("  feasible   at most %.6g mT along the answer's direction\n",
         mscr_field_cap(ps->limit, g->space.reach.max_field, r->field_angle, r->azimuth) * MT_PER_T);
}

/* The answer in the planar form (a target X,Y without a range or a press, as the user asked): the planar reach's
 * members. */
static void print_planar(const model *m, const double target[3], const mscr_goal_spec *g, mscr_status s,
                         const mscr_goal_result *out, const plan_system *ps, int json)
{
  const mscr_space_reach_result *r = &out->reach;
  const mscr_workspace_map *map = g->map;
  const size_t elements = mscr_rod_elements_at(m->plain, &m->shaft, g->map_advance);
  if (json) {
    json_writer j;
    json_reach_begin(&j, s == MSCR_OK && r->reachable, r);
    json_number(&j, "tip_x_m", r->tip[0]);
    json_number(&j, "tip_y_m", r->tip[1]);
    json_number(&j, "tip_angle_deg", degrees(r->tip_angle));
    json_number(&j, "distance_m", r->distance);
    json_number(&j, "target_x_m", target[0]);
    json_number(&j, "target_y_m", target[1]);
    json_number(&j, "max_field_mT", g->space.reach.max_field * MT_PER_T);
    json_integer(&j, "elements", (long long)elements);
    json_string(&j, "scheme", mscr_scheme_name(m->plain->scheme));
    json_string(&j, "first_guess", mscr_reach_guess_name(out->guess));
    if (map) {
      json_number(&j, "map_field_step_mT", map->field_step * MT_PER_T);
      json_number(&j, "map_angle_step_deg", degrees(map->angle_step));
    }
    json_reach_currents(&j, ps, g, r);
    if (s != MSCR_OK) json_string(&j, "message", status_message(s));
    json_end(&j);
    return;
  }
  printf("reach (%g, %g) m with at most %g mT (K = %zu, %s)\n", target[0], target[1],
         g->space.reach.max_field * MT_PER_T, elements, mscr_scheme_name(m->plain->scheme));
  if (s == MSCR_OK)
    printf("  field      %.6g mT at %.4f deg\n", r->field * MT_PER_T, degrees(r->field_angle));
  else
    printf("  unreachable (%s); nearest tip with %.6g mT at %.4f deg:\n", status_message(s), r->field * MT_PER_T,
           degrees(r->field_angle));
  printf("  tip        x = %.6g m, y = %.6g m, %.3g m from the target\n", r->tip[0], r->tip[1], r->distance);
  printf("  tip angle  %.4f deg\n", degrees(r->tip_angle));
  if (map)
    printf("  guess      %s (workspace map of %g mT x %g deg)\n", mscr_reach_guess_name(out->guess),
           map->field_step * MT_PER_T, degrees(map->angle_step));
  print_reach_currents(ps, g, r);
}

/* The answer in the form in space (a target X,Y,Z, a range of advances or a press): the azimuth, the field vector,
 * the advance and the press besides. why is the sentence of a search that failed. */
static void print_space(const model *m, const double target[3], const mscr_goal_spec *g, mscr_status s,
                        const mscr_goal_result *out, const char *why, const plan_system *ps, int json)
{
  const mscr_space_reach_result *r = &out->reach;
  const double range[2] = {g->space.advance_min, g->space.advance_max}, press = g->space.press_force;
  /* The unreachable and unattainable answers carry no sentence; a failed search does. */
  const int answered = s == MSCR_OK || s == MSCR_EUNREACHABLE || s == MSCR_EUNATTAINABLE || s == MSCR_ECURRENT;
  const char *message = s == MSCR_OK ? NULL : answered ? status_message(s) : why;
  /* The answer's rod, for its element count. */
  const size_t elements = answered ? mscr_rod_elements_at(m->plain, &m->shaft, r->advance) : 0;
  /* Without a reached target there is no press answer. */
  const double press_field = r->reachable ? r->press_field : NAN, press_force = r->reachable ? r->press_force : NAN;
  if (json) {
    json_writer j;
    json_reach_begin(&j, r->reachable, r);
    json_number(&j, "azimuth_deg", degrees(r->azimuth));
    json_field_vector(&j, r->field, r->field_angle, r->azimuth);
    json_number(&j, "advance_m", r->advance);
    json_number(&j, "tip_x_m", r->tip[0]);
    json_number(&j, "tip_y_m", r->tip[1]);
    json_number(&j, "tip_z_m", r->tip[2]);
    json_number(&j, "tip_angle_deg", degrees(r->tip_angle));
    json_number(&j, "distance_m", r->distance);
    json_reach_in_space(&j, target, range, g, elements, m->plain->scheme);
    json_integer(&j, "reaches", (long long)r->reaches);
    if (press > 0.0) {
      json_bool(&j, "pressable", r->pressable);
      json_number(&j, "requested_force_N", press);
      json_number(&j, "press_field_mT", press_field * MT_PER_T);
      json_number(&j, "press_force_N", press_force);
    }
    if (answered) json_reach_currents(&j, ps, g, r);
    if (message) json_string(&j, "message", message);
    json_end(&j);
    return;
  }
  printf("reach (%g, %g, %g) m ", target[0], target[1], target[2]);
  if (range[1] > range[0])
    printf("over the advances %g to %g m", range[0], range[1]);
  else
    printf("at the advance %g m", range[0]);
  printf(" with at most %g mT (K = %zu, %s)\n", g->space.reach.max_field * MT_PER_T, m->plain->n_elements,
         mscr_scheme_name(m->plain->scheme));
  if (!answered) {
    printf("  no answer: %s\n", why);
    return;
  }
  if (r->reachable)
    printf("  field      %.6g mT at %.4f deg, azimuth %.4f deg\n", r->field * MT_PER_T, degrees(r->field_angle),
           degrees(r->azimuth));
  else
    printf("  unreachable (%s); nearest tip with %.6g mT at %.4f deg, azimuth %.4f deg:\n", message,
           r->field * MT_PER_T, degrees(r->field_angle), degrees(r->azimuth));
  printf("  advance    %.6g m (K = %zu)\n", r->advance, elements);
  printf("  tip        x = %.6g m, y = %.6g m, z = %.6g m, %.3g m from the target\n", r->tip[0], r->tip[1], r->tip[2],
         r->distance);
  printf("  tip angle  %.4f deg in the bending plane\n", degrees(r->tip_angle));
  if (press > 0.0 && r->reachable) {
    if (r->pressable)
      printf("  press      %g N with B2 = %.6g mT\n", press, press_field * MT_PER_T);
    else
      printf("  press      cannot press with %g N (%s); at most %.4g N with B2 = %.6g mT\n", press, message,
             press_force, press_field * MT_PER_T);
  }
  print_reach_currents(ps, g, r);
}

/* The 3-D answer (mscr_rod3_reach) with a system and without --uniform: the search of the field at the clamp whose
 * currents put the 3-D tip on the target, started at the uniform model's answer of the spec g. The exit code. */
static int reach_rod3(const char *cmd, const model *m, const double target[3], const char *target_text,
                      const mscr_goal_spec *g, const plan_system *ps, int json)
{
  mscr_rod3_reach_spec spec;
  mscr_rod3_reach_spec_default(&spec, &m->design->material);
  spec.system = ps->system;
  memcpy(spec.clamp, ps->clamp, sizeof spec.clamp);
  memcpy(spec.rotation, ps->rotation, sizeof spec.rotation);
  spec.space = g->space;
  mscr_rod3_reach_result r;
  memset(&r, 0, sizeof r);
  char why[1024] = "";
  const mscr_status s = mscr_rod3_reach(m->plain, target, &spec, &m->params, &r, why, sizeof why);
  const int code = status_exit_code(s);
  if (code == EXIT_BAD_INPUT)
    return cli_error(cmd, "%s (--target-m %s)", why[0] ? why : status_message(s), target_text);
  if (s == MSCR_ENOMEM) return status_error(cmd, s, NULL, status_message(s));
  /* A press that failed after the target was reached still answers the reach. */
  const int answered =
      s == MSCR_OK || s == MSCR_EUNREACHABLE || s == MSCR_EUNATTAINABLE || s == MSCR_ECURRENT || r.reachable;
  const mscr_system *sys = ps->system;
  const size_t n = mscr_system_coil_count(sys);
  const double range[2] = {g->space.advance_min, g->space.advance_max}, press = g->space.press_force;
  double field, angle, azimuth;
  mscr_space_field_of_vector(r.field_vector, &field, &angle, &azimuth);
  const size_t elements = answered ? mscr_rod_elements_at(m->plain, &m->shaft, r.advance) : 0;
  double uniform_currents[MSCR_SYSTEM_COILS_MAX];
  plan_system_currents(ps, r.uniform_field_vector, uniform_currents);
  const double uniform_field = sqrt(r.uniform_field_vector[0] * r.uniform_field_vector[0] +
                                    r.uniform_field_vector[1] * r.uniform_field_vector[1] +
                                    r.uniform_field_vector[2] * r.uniform_field_vector[2]);
  const double cap_mT = mscr_field_cap(ps->limit, g->space.reach.max_field, angle, azimuth) * MT_PER_T;
  /* The press: |B| at the clamp of the raised currents, in the clamp's frame (the offsets do not rise). */
  double press_field = NAN, press_force = NAN;
  const int pressed = press > 0.0 && r.reachable && (s == MSCR_OK || s == MSCR_EUNATTAINABLE);
  if (pressed) {
    mscr_field3_system fs;
    mscr_field3_system_set(&fs, sys, ps->clamp, ps->rotation, r.press_currents);
    double b2[3], g9[9];
    const double origin[3] = {0.0, 0.0, 0.0};
    if (mscr_field3_system_eval(&fs, origin, b2, g9) == 0)
      press_field = sqrt(b2[0] * b2[0] + b2[1] * b2[1] + b2[2] * b2[2]);
    press_force = sqrt(r.press_force[0] * r.press_force[0] + r.press_force[1] * r.press_force[1] +
                       r.press_force[2] * r.press_force[2]);
  }
  const char *message = s == MSCR_OK ? NULL : why[0] ? why : status_message(s);
  if (!answered) {
    /* A failed search: no tip nor currents to show, the uniform model's answer alone. */
    field = angle = azimuth = r.advance = r.distance = r.uniform_error = r.uniform_miss = NAN;
    for (int k = 0; k < 3; ++k)
      r.field_vector[k] = r.tip[k] = r.uniform_tip[k] = NAN;
    for (size_t k = 0; k < n; ++k)
      r.currents[k] = NAN;
    r.stable = -1;
  }
  if (json) {
    json_writer j;
    json_begin(&j, stdout);
    json_string(&j, "model", "rod3");
    json_bool(&j, "reachable", r.reachable);
    json_number(&j, "field_mT", field * MT_PER_T);
    json_number(&j, "angle_deg", degrees(angle));
    json_number(&j, "azimuth_deg", degrees(azimuth));
    json_mT3(&j, "field_vector_mT", r.field_vector);
    json_number(&j, "advance_m", r.advance);
    json_number(&j, "tip_x_m", r.tip[0]);
    json_number(&j, "tip_y_m", r.tip[1]);
    json_number(&j, "tip_z_m", r.tip[2]);
    json_number(&j, "distance_m", r.distance);
    json_reach_in_space(&j, target, range, g, elements, m->plain->scheme);
    json_verdict3(&j, "stable", r.stable);
    json_integer(&j, "solves", r.solves);
    json_numbers(&j, "uniform_tip_m", r.uniform_tip, 3);
    json_number(&j, "uniform_error_m", r.uniform_error);
    json_number(&j, "uniform_field_mT", uniform_field * MT_PER_T);
    json_mT3(&j, "uniform_field_vector_mT", r.uniform_field_vector);
    json_numbers(&j, "uniform_currents_A", uniform_currents, n);
    json_number(&j, "uniform_miss_m", r.uniform_miss);
    if (press > 0.0) {
      json_bool(&j, "pressable", r.pressable);
      json_number(&j, "requested_force_N", press);
      json_number(&j, "press_scale", pressed ? r.press_scale : NAN);
      if (pressed)
        json_numbers(&j, "press_currents_A", r.press_currents, n);
      else
        json_number(&j, "press_currents_A", NAN);
      json_number(&j, "press_field_mT", press_field * MT_PER_T);
      if (pressed)
        json_numbers(&j, "press_force_vector_N", r.press_force, 3);
      else
        json_number(&j, "press_force_vector_N", NAN);
      json_number(&j, "press_force_N", press_force);
    }
    json_system(&j, sys);
    json_numbers(&j, "currents_A", r.currents, n);
    json_numbers(&j, "clamp_at_m", ps->clamp, 3);
    json_numbers(&j, "clamp_rpy_deg", ps->rpy_deg, 3);
    json_bool(&j, "in_workspace", !ps->warning[0]);
    if (ps->warning[0]) json_string(&j, "system_warning", ps->warning);
    json_number(&j, "max_feasible_field_mT", cap_mT);
    if (message) json_string(&j, "message", message);
    json_end(&j);
    return code;
  }
  printf("reach (%g, %g, %g) m with the 3-D rod in the field of '%s' ", target[0], target[1], target[2],
         mscr_system_name(sys));
  if (range[1] > range[0])
    printf("over the advances %g to %g m", range[0], range[1]);
  else
    printf("at the advance %g m", range[0]);
  printf(" (K = %zu, %s)\n", m->plain->n_elements, mscr_scheme_name(m->plain->scheme));
  printf("  system     clamp at (%g, %g, %g) m, roll, pitch, yaw (%g, %g, %g) deg\n", ps->clamp[0], ps->clamp[1],
         ps->clamp[2], ps->rpy_deg[0], ps->rpy_deg[1], ps->rpy_deg[2]);
  if (ps->warning[0]) printf("  warning    %s\n", ps->warning);
  if (!answered) {
    printf("  no answer: %s\n", message);
    return code;
  }
  if (!r.reachable) printf("  unreachable: %s; the nearest tip:\n", message);
  printf("  currents   ");
  for (size_t k = 0; k < n; ++k)
    printf("%s%s %.6g A", k ? ", " : "", mscr_system_coil_name(sys, k), r.currents[k]);
  printf("\n");
  printf("  field      %.6g mT at %.4f deg, azimuth %.4f deg at the clamp\n", field * MT_PER_T, degrees(angle),
         degrees(azimuth));
  printf("  advance    %.6g m (K = %zu)\n", r.advance, elements);
  printf("  tip        x = %.6g m, y = %.6g m, z = %.6g m, %.3g m from the target (stable: %s)\n", r.tip[0], r.tip[1],
         r.tip[2], r.distance, verdict(r.stable));
  printf("  uniform    the uniform model's answer %.6g mT misses the target by %.6g mm in the coils' field\n",
         uniform_field * MT_PER_T, r.uniform_miss * MT_PER_T);
  printf("  error      %.6g mm between the 3-D tip and the uniform model's for the answer's field\n",
         r.uniform_error * MT_PER_T);
  if (pressed) {
    if (r.pressable)
      printf("  press      %g N with %.6g times the currents (%.6g mT at the clamp)\n", press, r.press_scale,
             press_field * MT_PER_T);
    else
      printf("  press      cannot press with %g N (%s); at most %.4g N with %.6g times the currents\n", press, message,
             press_force, r.press_scale);
  } else if (press > 0.0 && r.reachable) {
    printf("  press      no answer: %s\n", message);
  }
  return code;
}

/* The design's planar workspace map at its advance for --map, into *map: 0, or the exit code after one error line. */
static int compute_map(const char *cmd, model *m, mscr_workspace_map_spec *ms, double field_step_mT,
                       double angle_step_deg, size_t threads, mscr_workspace_map **map)
{
  ms->max_field = m->params.max_field;
  ms->force_min = m->design->force_min;
  ms->field_step = field_step_mT / MT_PER_T;
  ms->angle_step = radians(angle_step_deg);
  ms->threads = (unsigned)threads;
  char why[512];
  if (mscr_workspace_map_spec_check(ms, &m->params, why, sizeof why) != MSCR_OK)
    return cli_error(cmd, "--map-field-step-mT %g, --map-angle-step-deg %g: %s", field_step_mT, angle_step_deg, why);
  char grid[96];
  snprintf(grid, sizeof grid, "--map-field-step-mT %g x --map-angle-step-deg %g", field_step_mT, angle_step_deg);
  int code = model_check_map_work(cmd, ms, m->kit->rod->n_elements, grid);
  if (code) return code;
  const mscr_status s = mscr_workspace_map_compute(m->kit->rod, ms, &m->params, map, why, sizeof why);
  return s == MSCR_OK ? 0 : status_error(cmd, s, "the workspace map could not be computed", why);
}

int cmd_reach(const char *cmd, int argc, char **argv)
{
  model_args margs = {0};
  plan_system_args sargs = {0};
  const char *target_text = NULL, *range_text = NULL;
  int json = 0, use_map = 0, uniform = 0;
  double press = 0.0;
  mscr_workspace_map_spec ms;
  mscr_workspace_map_spec_default(&ms);
  double map_field_step_mT = ms.field_step * MT_PER_T, map_angle_step_deg = degrees(ms.angle_step);
  size_t map_threads = 0;
  option options[] = {
      MODEL_OPTIONS(&margs),
      {.name = "--target-m", .kind = TEXT, .value = &target_text},
      flag(FLAG_ADVANCE_RANGE_M, &range_text),
      flag(FLAG_PRESS_N, &press),
      PLAN_SYSTEM_OPTIONS(&sargs),
      ROD3_OPTIONS(&sargs, &uniform),
      {.name = "--map", .kind = SWITCH, .value = &use_map},
      {.name = "--map-field-step-mT", .kind = NUMBER, .value = &map_field_step_mT, .min = 1e-9, .max = FIELD_LIMIT_MT},
      {.name = "--map-angle-step-deg", .kind = NUMBER, .value = &map_angle_step_deg, .min = 1e-9, .max = 90.0},
      {.name = "--map-threads", .kind = COUNT, .value = &map_threads, .min = 1, .max = THREADS_MAX},
      flag(FLAG_JSON, &json),
  };
  command c = {.name = cmd,
               .help = reach_help,
               .options = options,
               .n_options = N_OPTIONS(options),
               .required = REQUIRED("--target-m X,Y")};
  int code;
  if (options_parse(&c, argc, argv, &code)) return code;
  const char *map_flags[] = {"--map-field-step-mT", "--map-angle-step-deg", "--map-threads"};
  for (size_t i = 0; !use_map && i < sizeof map_flags / sizeof map_flags[0]; i++)
    if (option_given(&c, map_flags[i])) return cli_error(cmd, "%s needs --map", map_flags[i]);
  double target[3] = {0.0, 0.0, 0.0};
  size_t n_target = 0;
  if (parse_list(target_text, target, 2, 3, &n_target) != 0)
    return cli_error(cmd, "--target-m must be two or three finite numbers X,Y[,Z] in m (got '%s')", target_text);
  mscr_reach_spec planar;
  mscr_reach_spec_default(&planar);
  if (sqrt(target[0] * target[0] + target[1] * target[1] + target[2] * target[2]) <= planar.tolerance)
    return cli_error(cmd, "--target-m %s is on the clamp (within the reach tolerance %g m of the origin)", target_text,
                     planar.tolerance);
  double range[2] = {0.0, 0.0};
  if (range_text && (code = advance_range_parse(cmd, range_text, &margs, range)) != 0) return code;
  /* The form of the answer follows what was asked: a third coordinate, a range of advances or a press force ask for
   * the answer in space. Which reach answers it is the core's rule (mscr_goal_reach). */
  const int space_form = n_target == 3 || range_text || press > 0.0;
  if (space_form && use_map)
    return cli_error(cmd, "--map takes a planar target X,Y only, without --advance-range-m or --press-N");
  if ((code = rod3_flags_check(cmd, &sargs, uniform, NULL)) != 0) return code;
  const int rod3 = sargs.system && !uniform;
  if (rod3 && use_map)
    return cli_error(cmd, "--map takes the uniform model: with --system give --uniform too (the 3-D reach starts at "
                          "the uniform model's answer without a map)");
  if (range_text) {
    margs.advance_max = range[1];
    margs.advance_max_flag = "--advance-range-m";
  }

  plan_system ps;
  if ((code = plan_system_open(cmd, &sargs, &ps)) != 0) return code;
  model m;
  if ((code = model_open(cmd, &margs, &m)) != 0) {
    plan_system_close(&ps);
    return code;
  }
  if (!range_text) range[0] = range[1] = m.design->advance;
  mscr_workspace_map *map = NULL;
  ms.field_limit = ps.limit; /* the map's reachable set is the coils' too */
  if (use_map && (code = compute_map(cmd, &m, &ms, map_field_step_mT, map_angle_step_deg, map_threads, &map)) != 0) {
    plan_system_close(&ps);
    model_close(&m);
    return code;
  }
  mscr_goal_spec g;
  mscr_goal_spec_default(&g, &m.design->material);
  g.space.shaft = m.shaft;
  g.space.reach.max_field = m.params.max_field;
  g.space.advance_min = range[0];
  g.space.advance_max = range[1];
  g.space.press_force = press;
  g.space.reach.field_limit = ps.limit;
  g.map = map;
  g.map_advance = m.design->advance;
  if (rod3) {
    code = reach_rod3(cmd, &m, target, target_text, &g, &ps, json);
    plan_system_close(&ps);
    model_close(&m);
    return code;
  }
  mscr_goal_result out;
  memset(&out, 0, sizeof out);
  char why[512] = "";
  const mscr_status s = mscr_goal_reach(m.kit, target, &g, &m.params, &out, why, sizeof why);
  code = status_exit_code(s);
  if (code == EXIT_BAD_INPUT) {
    mscr_workspace_map_free(map);
    plan_system_close(&ps);
    model_close(&m);
    return cli_error(cmd, "%s (--target-m %s)", why, target_text);
  }
  if (space_form)
    print_space(&m, target, &g, s, &out, why, &ps, json);
  else
    print_planar(&m, target, &g, s, &out, &ps, json);
  mscr_workspace_map_free(map);
  plan_system_close(&ps);
  model_close(&m);
  return code;
}
