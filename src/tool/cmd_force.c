/* mscr force: the step-2 field B2 that presses the pinned tip on the wall with a requested force. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "navigation.h"
#include "system_rod3.h"
#include "mscr/mscr_force.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"

static const char *const force_help[] = {
    "usage: mscr force --design PHI,... --b1-mT B1 --angle-deg PSI --force-N R [flags]\n"
    "\n"
    "Step 1 at (B1, PSI) puts the tip on the wall; find the step-2 field B2 in [B1, maximum field] at the same\n"
    "direction whose contact force has magnitude R.\n"
    "\n"
    "  --b1-mT B1             step-1 field [mT]\n"
    "  --angle-deg PSI        field direction of both steps [deg] from +x in the bending plane, "
    "counter-clockwise\n",
    AZIMUTH_HELP,
    "  --force-N R            requested contact force magnitude [N], positive\n",
    MODEL_HELP,
    PLAN_SYSTEM_HELP,
    ROD3_HELP,
    "  --currents-A I1,I2,... with --system: the step-1 coil currents [A], in the order of the calibration's\n"
    "                         Coil_List, instead of --b1-mT, --angle-deg and --azimuth-deg (which, with --system,\n"
    "                         give the field at the clamp in the clamp's frame, made by the backward model's\n"
    "                         currents)\n"
    "  --json                 print one JSON object: attainable, b2_mT, force_N, force_x_N, force_y_N,\n"
    "                         force_z_N, force_vector_N ([x, y, z]), b1_mT, angle_deg, azimuth_deg,\n"
    "                         field_vector_mT (B2 as [x, y, z]), requested_force_N, tip_x_m, tip_y_m, tip_z_m,\n"
    "                         advance_m (and message when unattainable); with --system --uniform the coils'\n"
    "                         members (system, coil_names, currents_A of B2's vector, clamp_at_m, clamp_rpy_deg\n"
    "                         when given) and max_feasible_field_mT, the largest B2 within the coils and the\n"
    "                         maximum field\n",
    "\n"
    "With --system (and without --uniform) the answer is the 3-D rod's in the field the coils make along it (the\n"
    "model \"rod3\"): step 1 is the 3-D rod ramped to the step-1 currents I, and B2 is the same currents risen\n"
    "together, c I with c >= 1 (the field rising along the same direction of the currents, within the coils' limits;\n"
    "the maximum field does not bound it), whose pinned 3-D tip presses with a force of magnitude R. Its JSON: model,\n"
    "attainable, press_scale (c), currents_A (c I), step1_currents_A (I), force_N, force_x_N, force_y_N, force_z_N,\n"
    "force_vector_N (the wall's 3-D force on the tip at c), requested_force_N, b1_mT, angle_deg, azimuth_deg and\n"
    "b1_field_vector_mT (step 1's field at the clamp, in the clamp's frame), b2_mT and field_vector_mT (c I's),\n"
    "tip_x_m, tip_y_m, tip_z_m (the 3-D step-1 tip), stable and pressed_stable (the full Hessian's verdicts),\n"
    "advance_m, elements, scheme, solves, the uniform model's answer for step 1's field at the clamp\n"
    "(uniform_attainable, uniform_b2_mT, uniform_force_N, uniform_force_vector_N, uniform_currents_A, uniform_tip_m,\n"
    "uniform_error_m: the distance of the step-1 tips), system, coil_names, clamp_at_m, clamp_rpy_deg, in_workspace\n"
    "(and system_warning), message unless attained\n"
    "\n"
    "exit status: 0 attained; 1 unattainable within the maximum field or before the branch folds, or with --system\n"
    "only beyond the coils' limits (the largest force available and its B2 are printed); 2 bad input\n",
    NULL};

/* The uniform model's answer, today's mscr force for the field at the clamp. */
typedef struct {
  mscr_status status;
  int step1_ok;
  mscr_force_result r;
  double force3[3], tip[3], b2[3]; /* [N], [m], [T] in the clamp's frame */
} uniform_force;

/* The 3-D answer with a system and without --uniform: the 3-D step-1 state of the currents, then the rise c of the
 * same currents whose pinned 3-D tip presses with the force (mscr_rod3_press), beside the uniform answer u. The exit
 * code. */
static int force_rod3(const char *cmd, const field_args *fa, model *m, const plan_system *ps, const double *currents,
                      double force, const uniform_force *u)
{
  const mscr_system *sys = ps->system;
  const size_t n = mscr_system_coil_count(sys);
  const mscr_rod *rod = m->kit->rod;
  mscr_field3_system fs;
  mscr_field3_system_set(&fs, sys, ps->clamp, ps->rotation, currents);
  double b1[3], g9[9];
  int code = rod3_field_at_clamp(cmd, &fs, b1, g9);
  if (code) return code;
  rod3_kit k;
  if ((code = rod3_kit_open(cmd, rod, &k)) != 0) return code;
  mscr_status s1;
  if ((code = rod3_step1(cmd, "step 1", rod, &fs, &m->params, &k, k.state, &s1)) != 0) {
    rod3_kit_close(&k);
    return code;
  }
  mscr_rod3_press_result pr;
  memset(&pr, 0, sizeof pr);
  char why[1024] = "";
  mscr_status s = s1;
  if (s1 == MSCR_OK) s = mscr_rod3_press(rod, &fs, k.state, force, &m->params, k.work, k.spare, &pr, why, sizeof why);
  code = status_exit_code(s);
  if (s1 == MSCR_OK && code == EXIT_BAD_INPUT) {
    code = cli_error(cmd, "the 3-D press in the field of '%s': %s", mscr_system_name(sys),
                     why[0] ? why : status_message(s));
    rod3_kit_close(&k);
    return code;
  }
  if (s == MSCR_ENOMEM) {
    rod3_kit_close(&k);
    return status_error(cmd, s, NULL, status_message(s));
  }
  /* The press answered (attained, or short of the force at the largest rise): its currents, force and field. */
  const int pressed = s == MSCR_OK || s == MSCR_EUNATTAINABLE;
  double b2[3] = {NAN, NAN, NAN}, f = NAN;
  if (pressed) {
    mscr_field3_system raised;
    mscr_field3_system_set(&raised, sys, ps->clamp, ps->rotation, pr.currents);
    rod3_field_at_clamp(cmd, &raised, b2, g9);
    f = sqrt(pr.force[0] * pr.force[0] + pr.force[1] * pr.force[1] + pr.force[2] * pr.force[2]);
  } else {
    pr.scale = NAN;
    for (int i = 0; i < 3; ++i)
      pr.force[i] = NAN;
  }
  const double b1_mag = sqrt(b1[0] * b1[0] + b1[1] * b1[1] + b1[2] * b1[2]);
  const double b2_mag = sqrt(b2[0] * b2[0] + b2[1] * b2[1] + b2[2] * b2[2]);
  double strength, angle, azimuth;
  mscr_space_field_of_vector(b1, &strength, &angle, &azimuth);
  const mscr_state3 *st = k.state;
  const char *message = s == MSCR_OK    ? NULL
                        : s1 != MSCR_OK ? "step 1 failed: the 3-D solver did not reach the field"
                        : why[0]        ? why
                                        : status_message(s);
  double uniform_currents[MSCR_SYSTEM_COILS_MAX];
  plan_system_currents(ps, u->b2, uniform_currents);
  const double uniform_error = u->step1_ok ? distance3(st->tip, u->tip) : NAN;
  if (fa->json) {
    json_writer j;
    json_begin(&j, stdout);
    json_string(&j, "model", "rod3");
    json_bool(&j, "attainable", s == MSCR_OK && pr.pressable);
    json_number(&j, "press_scale", pr.scale);
    if (pressed)
      json_numbers(&j, "currents_A", pr.currents, n);
    else
      json_number(&j, "currents_A", NAN);
    json_numbers(&j, "step1_currents_A", currents, n);
    json_number(&j, "force_N", f);
    json_number(&j, "force_x_N", pr.force[0]);
    json_number(&j, "force_y_N", pr.force[1]);
    json_number(&j, "force_z_N", pr.force[2]);
    json_numbers(&j, "force_vector_N", pr.force, 3);
    json_number(&j, "requested_force_N", force);
    json_number(&j, "b1_mT", b1_mag * MT_PER_T);
    json_number(&j, "angle_deg", degrees(angle));
    json_number(&j, "azimuth_deg", degrees(azimuth));
    json_mT3(&j, "b1_field_vector_mT", b1);
    json_number(&j, "b2_mT", b2_mag * MT_PER_T);
    json_mT3(&j, "field_vector_mT", b2);
    json_number(&j, "tip_x_m", st->tip[0]);
    json_number(&j, "tip_y_m", st->tip[1]);
    json_number(&j, "tip_z_m", st->tip[2]);
    json_verdict3(&j, "stable", st->stable);
    if (pressed)
      json_verdict3(&j, "pressed_stable", k.spare->stable);
    else
      json_number(&j, "pressed_stable", NAN);
    json_number(&j, "advance_m", rod->advance);
    json_integer(&j, "elements", (long long)rod->n_elements);
    json_string(&j, "scheme", mscr_scheme_name(rod->scheme));
    json_integer(&j, "solves", pr.solves);
    json_bool(&j, "uniform_attainable", u->status == MSCR_OK && u->r.attainable);
    json_number(&j, "uniform_b2_mT", u->r.field2 * MT_PER_T);
    json_number(&j, "uniform_force_N", u->r.force);
    json_numbers(&j, "uniform_force_vector_N", u->force3, 3);
    json_numbers(&j, "uniform_currents_A", uniform_currents, n);
    json_numbers(&j, "uniform_tip_m", u->tip, 3);
    json_number(&j, "uniform_error_m", uniform_error);
    json_system(&j, sys);
    json_numbers(&j, "clamp_at_m", ps->clamp, 3);
    json_numbers(&j, "clamp_rpy_deg", ps->rpy_deg, 3);
    json_bool(&j, "in_workspace", !ps->warning[0]);
    if (ps->warning[0]) json_string(&j, "system_warning", ps->warning);
    if (message) json_string(&j, "message", message);
    json_end(&j);
  } else {
    printf("force %g N with the 3-D rod in the field of '%s', %.6g mT at the clamp (K = %zu, %s)\n", force,
           mscr_system_name(sys), b1_mag * MT_PER_T, rod->n_elements, mscr_scheme_name(rod->scheme));
    printf("  system     clamp at (%g, %g, %g) m, roll, pitch, yaw (%g, %g, %g) deg\n", ps->clamp[0], ps->clamp[1],
           ps->clamp[2], ps->rpy_deg[0], ps->rpy_deg[1], ps->rpy_deg[2]);
    if (ps->warning[0]) printf("  warning    %s\n", ps->warning);
    printf("  step 1     ");
    for (size_t c = 0; c < n; ++c)
      printf("%s%s %.6g A", c ? ", " : "", mscr_system_coil_name(sys, c), currents[c]);
    printf(": tip (%.6g, %.6g, %.6g) m, stable: %s\n", st->tip[0], st->tip[1], st->tip[2], verdict(st->stable));
    if (!pressed) {
      printf("  no answer: %s\n", message);
    } else {
      if (s == MSCR_OK)
        printf("  B2         %.6g times the currents, %.6g mT at the clamp\n", pr.scale, b2_mag * MT_PER_T);
      else
        printf("  unattainable (%s); the largest force is at %.6g times the currents:\n", message, pr.scale);
      printf("  currents   ");
      for (size_t c = 0; c < n; ++c)
        printf("%s%s %.6g A", c ? ", " : "", mscr_system_coil_name(sys, c), pr.currents[c]);
      printf("\n  force      %.6g N  (Fx = %.6g N, Fy = %.6g N, Fz = %.6g N)\n", f, pr.force[0], pr.force[1],
             pr.force[2]);
    }
    if (u->step1_ok)
      printf("  uniform    B2 = %.6g mT, %.6g N (the uniform model of the field at the clamp; tips %.6g mm apart)\n",
             u->r.field2 * MT_PER_T, u->r.force, uniform_error * MT_PER_T);
  }
  rod3_kit_close(&k);
  return code;
}

int cmd_force(const char *cmd, int argc, char **argv)
{
  double force = 0.0;
  plan_system_args sargs = {0};
  const char *currents_text = NULL;
  int uniform = 0;
  const option force_row = flag_as(FLAG_PRESS_N, "--force-N", &force);
  const option system_rows[] = {PLAN_SYSTEM_OPTIONS(&sargs), ROD3_OPTIONS(&sargs, &uniform),
                                flag(FLAG_CURRENTS_A, &currents_text)};
  const field_command fc = {.name = cmd, .help = force_help, .field = FLAG_B1_MT, .extra = &force_row, .n_extra = 1,
                            .optional = system_rows, .n_optional = sizeof system_rows / sizeof system_rows[0],
                            .field_unless = "--currents-A"};
  field_args fa = {0};
  model m;
  int code;
  if (field_command_open(&fc, argc, argv, &fa, &m, &code)) return code;
  if ((code = rod3_flags_check(cmd, &sargs, uniform, currents_text)) != 0) {
    model_close(&m);
    return code;
  }
  if (currents_text && (fa.field_given || fa.azimuth_given)) {
    model_close(&m);
    return cli_error(cmd, "give either --currents-A or the step-1 field (--b1-mT, --angle-deg, --azimuth-deg), not "
                          "both");
  }
  plan_system ps;
  if ((code = plan_system_open(cmd, &sargs, &ps)) != 0) {
    model_close(&m);
    return code;
  }
  /* With a system, the step-1 currents: given, or the backward model's of the field at the clamp; given, their field
   * at the clamp is the uniform model's. */
  double currents[MSCR_SYSTEM_COILS_MAX] = {0};
  if (ps.system && (currents_text || !uniform)) {
    double bc[3];
    mscr_space_field_vector(fa.field, fa.field_angle, fa.azimuth, bc);
    code = rod3_currents(cmd, currents_text, bc, ps.system, ps.clamp, ps.rotation, currents);
    if (!code && currents_text) {
      mscr_field3_system fs;
      mscr_field3_system_set(&fs, ps.system, ps.clamp, ps.rotation, currents);
      double b[3], g9[9];
      if ((code = rod3_field_at_clamp(cmd, &fs, b, g9)) == 0) {
        mscr_space_field_of_vector(b, &fa.field, &fa.field_angle, &fa.azimuth);
        fa.field_mT = fa.field * MT_PER_T;
        fa.angle_deg = degrees(fa.field_angle);
        fa.azimuth_deg = degrees(fa.azimuth);
        code = model_check_field(cmd, "the field of the currents at the clamp,", fa.field_mT, &m);
      }
    }
    if (code) {
      plan_system_close(&ps);
      model_close(&m);
      return code;
    }
  }

  uniform_force u;
  memset(&u, 0, sizeof u);
  mscr_force_result r = {0};
  mscr_status s = mscr_shape_solve(m.kit->rod, fa.field, fa.field_angle, &m.params, m.kit->scratch, m.kit->free_state);
  const int step1_ok = s == MSCR_OK;
  if (step1_ok)
    s = mscr_force_within(m.kit->rod, m.kit->free_state, force, m.params.max_field, ps.limit, fa.azimuth, &m.params,
                          m.kit->scratch, &r, m.kit->pinned_state);
  code = status_exit_code(s);
  if (code == EXIT_BAD_INPUT) {
    plan_system_close(&ps);
    model_close(&m);
    return cli_error(cmd, "%s (--b1-mT %g, --angle-deg %g, --force-N %g)", status_message(s), fa.field_mT, fa.angle_deg,
                     force);
  }
  if (!step1_ok) {
    r.field2 = r.force = r.force_x = r.force_y = NAN;
  }
  double f3[3], tip[3];
  mscr_space_from_plane(r.force_x, r.force_y, fa.azimuth, f3);
  if (!step1_ok) f3[2] = NAN;
  mscr_space_from_plane(m.kit->free_state->tip_x, m.kit->free_state->tip_y, fa.azimuth, tip);
  double b2[3];
  mscr_space_field_vector(r.field2, fa.field_angle, fa.azimuth, b2);
  const double cap_mT = mscr_field_cap(ps.limit, m.params.max_field, fa.field_angle, fa.azimuth) * MT_PER_T;

  if (ps.system && !uniform) {
    u.status = s;
    u.step1_ok = step1_ok;
    u.r = r;
    memcpy(u.force3, f3, sizeof f3);
    memcpy(u.tip, tip, sizeof tip);
    memcpy(u.b2, b2, sizeof b2);
    code = force_rod3(cmd, &fa, &m, &ps, currents, force, &u);
    plan_system_close(&ps);
    model_close(&m);
    return code;
  }
  if (fa.json) {
    json_writer j;
    json_begin(&j, stdout);
    json_bool(&j, "attainable", s == MSCR_OK && r.attainable);
    json_number(&j, "b2_mT", r.field2 * MT_PER_T);
    json_number(&j, "force_N", r.force);
    json_number(&j, "force_x_N", f3[0]);
    json_number(&j, "force_y_N", f3[1]);
    json_number(&j, "force_z_N", f3[2]);
    json_numbers(&j, "force_vector_N", f3, 3);
    json_number(&j, "b1_mT", fa.field_mT);
    json_number(&j, "angle_deg", fa.angle_deg);
    json_number(&j, "azimuth_deg", fa.azimuth_deg);
    json_field_vector(&j, r.field2, fa.field_angle, fa.azimuth);
    json_number(&j, "requested_force_N", force);
    json_number(&j, "max_field_mT", m.params.max_field * MT_PER_T);
    json_number(&j, "tip_x_m", tip[0]);
    json_number(&j, "tip_y_m", tip[1]);
    json_number(&j, "tip_z_m", tip[2]);
    json_number(&j, "advance_m", m.kit->rod->advance);
    json_integer(&j, "elements", (long long)m.kit->rod->n_elements);
    json_string(&j, "scheme", mscr_scheme_name(m.kit->rod->scheme));
    if (ps.system && step1_ok) {
      json_plan_currents(&j, &ps, b2);
      json_number(&j, "max_feasible_field_mT", cap_mT);
    }
    if (s != MSCR_OK)
      json_string(&j, "message",
                  step1_ok ? status_message(s)
                           : "step 1 failed: the solver did "
                             "not converge");
    json_end(&j);
  } else {
    printf("force %g N from B1 = %g mT at %g deg, azimuth %g deg, B2 at most %g mT (K = %zu, %s)\n", force,
           fa.field_mT, fa.angle_deg, fa.azimuth_deg, m.params.max_field * MT_PER_T, m.kit->rod->n_elements,
           mscr_scheme_name(m.kit->rod->scheme));
    if (!step1_ok) {
      printf("  no answer: step 1 failed: %s\n", status_message(s));
    } else {
      if (s == MSCR_OK)
        printf("  B2         %.6g mT\n", r.field2 * MT_PER_T);
      else
        printf("  unattainable (%s); the largest force is at B2 = %.6g mT:\n", status_message(s), r.field2 * MT_PER_T);
      printf("  force      %.6g N  (Fx = %.6g N, Fy = %.6g N, Fz = %.6g N)\n", r.force, f3[0], f3[1], f3[2]);
      if (ps.system) {
        print_plan_currents(&ps, b2);
        printf("  feasible   B2 at most %.6g mT along the field\n", cap_mT);
      }
    }
  }
  plan_system_close(&ps);
  model_close(&m);
  return code;
}
