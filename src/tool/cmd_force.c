/* mscr force: the step-2 field B2 that presses the pinned tip on the wall with a requested force. */
#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "commands.h"
#include "navigation.h"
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
    "  --json                 print one JSON object: attainable, b2_mT, force_N, force_x_N, force_y_N,\n"
    "                         force_z_N, force_vector_N ([x, y, z]), b1_mT, angle_deg, azimuth_deg,\n"
    "                         field_vector_mT (B2 as [x, y, z]), requested_force_N, tip_x_m, tip_y_m, tip_z_m,\n"
    "                         advance_m (and message when unattainable); with --system the coils' members\n"
    "                         (system, coil_names, currents_A of B2's vector, clamp_at_m) and\n"
    "                         max_feasible_field_mT, the largest B2 within the coils and the maximum field\n"
    "\n"
    "exit status: 0 attained; 1 unattainable within the maximum field or before the branch folds, or with --system\n"
    "only beyond the coils' limits (the largest force available and its B2 are printed); 2 bad input\n",
    NULL};

int cmd_force(const char *cmd, int argc, char **argv)
{
  double force = 0.0;
  plan_system_args sargs = {0};
  const option force_row = flag_as(FLAG_PRESS_N, "--force-N", &force);
  const option system_rows[] = {PLAN_SYSTEM_OPTIONS(&sargs)};
  const field_command fc = {.name = cmd, .help = force_help, .field = FLAG_B1_MT, .extra = &force_row, .n_extra = 1,
                            .optional = system_rows, .n_optional = sizeof system_rows / sizeof system_rows[0]};
  field_args fa = {0};
  model m;
  int code;
  if (field_command_open(&fc, argc, argv, &fa, &m, &code)) return code;
  plan_system ps;
  if ((code = plan_system_open(cmd, &sargs, &ps)) != 0) {
    model_close(&m);
    return code;
  }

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
