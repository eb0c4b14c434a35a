/* mscr contact: step 2, the tip pinned where step 1 left it and the field raised, with the contact force. */
#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "commands.h"
#include "mscr/mscr_contact.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"

static const char *const contact_help[] = {
    "usage: mscr contact --design PHI,... --b1-mT B1 --b2-mT B2 --angle-deg PSI [flags]\n"
    "\n"
    "Step 1 at B1 leaves the tip free at some point; the wall then holds the tip there while the field rises to\n"
    "B2 >= B1 at the same direction PSI (step 2). Prints the force the wall applies to the tip and the pinned shape.\n"
    "\n"
    "  --b1-mT B1             step-1 field [mT]\n"
    "  --b2-mT B2             step-2 field [mT], B1 to the maximum field\n"
    "  --angle-deg PSI        field direction of both steps [deg] from +x in the bending plane, "
    "counter-clockwise\n",
    AZIMUTH_HELP, MODEL_HELP,
    "  --json                 print one JSON object: force_N, force_x_N, force_y_N, force_z_N, force_vector_N\n"
    "                         ([x, y, z]), tip_angle_deg, tip_x_m, tip_y_m, tip_z_m, stable (in 3-D),\n"
    "                         stable_in_plane, stable_out_of_plane, azimuth_deg, advance_m, centerline (the\n"
    "                         step-2 shape, points [x, y, z]), b1_mT, b2_mT, angle_deg, field_vector_mT (B2 as\n"
    "                         [x, y, z])\n"
    "\n"
    "exit status: 0 solved; 1 the pinned branch folds before B2 (the last equilibrium before the fold is printed,\n"
    "with b2_reached_mT and a message) or the solver failed; 2 bad input\n",
    NULL};

int cmd_contact(const char *cmd, int argc, char **argv)
{
  double b2_mT = 0.0;
  const option b2 = flag(FLAG_B2_MT, &b2_mT);
  const field_command fc = {.name = cmd, .help = contact_help, .field = FLAG_B1_MT, .extra = &b2, .n_extra = 1};
  field_args fa = {0};
  model m;
  int code;
  if (field_command_open(&fc, argc, argv, &fa, &m, &code)) return code;
  if (b2_mT < fa.field_mT) code = cli_error(cmd, "--b2-mT %g is below --b1-mT %g", b2_mT, fa.field_mT);
  if (code || (code = model_check_field(cmd, "--b2-mT", b2_mT, &m)) != 0) {
    model_close(&m);
    return code;
  }

  mscr_status s = mscr_shape_solve(m.kit->rod, fa.field, fa.field_angle, &m.params, m.kit->scratch, m.kit->free_state);
  const char *stage = "step 1";
  int step2 = 0;
  if (s == MSCR_OK) {
    stage = "step 2";
    step2 = 1;
    s = mscr_contact_solve(m.kit->rod, m.kit->free_state, b2_mT / MT_PER_T, &m.params, m.kit->scratch,
                           m.kit->pinned_state);
  }
  code = status_exit_code(s);
  if (code == EXIT_BAD_INPUT) {
    model_close(&m);
    return cli_error(cmd, "%s: %s (--b1-mT %g, --b2-mT %g, --angle-deg %g)", stage, status_message(s), fa.field_mT,
                     b2_mT, fa.angle_deg);
  }
  /* After a step-1 failure there is no pinned state: the answer shows the last step-1 state and no force. */
  const int pinned = step2 && (s == MSCR_OK || s == MSCR_EFOLD);
  const mscr_state *st = pinned ? m.kit->pinned_state : m.kit->free_state;
  const double force = pinned ? mscr_contact_force(st) : NAN;
  double f3[3] = {NAN, NAN, NAN};
  if (pinned) mscr_space_from_plane(st->force_x, st->force_y, fa.azimuth, f3);

  if (fa.json) {
    json_writer j;
    json_begin(&j, stdout);
    json_number(&j, "force_N", force);
    json_number(&j, "force_x_N", f3[0]);
    json_number(&j, "force_y_N", f3[1]);
    json_number(&j, "force_z_N", f3[2]);
    json_numbers(&j, "force_vector_N", f3, 3);
    json_shape(&j, &m, st, fa.azimuth);
    json_number(&j, "b1_mT", fa.field_mT);
    json_number(&j, "b2_mT", b2_mT);
    json_number(&j, "angle_deg", fa.angle_deg);
    json_field_vector(&j, b2_mT / MT_PER_T, fa.field_angle, fa.azimuth);
    json_integer(&j, "elements", (long long)m.kit->rod->n_elements);
    json_string(&j, "scheme", mscr_scheme_name(m.kit->rod->scheme));
    if (s != MSCR_OK) {
      json_number(&j, "b2_reached_mT", pinned ? st->field * MT_PER_T : NAN);
      json_string(&j, "message", status_message(s));
    }
    json_end(&j);
  } else {
    printf("contact at B1 = %g mT, B2 = %g mT, %g deg, azimuth %g deg, advance %g m (K = %zu, %s)\n", fa.field_mT,
           b2_mT, fa.angle_deg, fa.azimuth_deg, m.kit->rod->advance, m.kit->rod->n_elements,
           mscr_scheme_name(m.kit->rod->scheme));
    if (s == MSCR_EFOLD)
      printf("  no answer at B2: the pinned branch folds at %g mT; the last equilibrium before the fold follows\n",
             st->field * MT_PER_T);
    else if (s != MSCR_OK)
      printf("  no answer: %s failed: %s\n", stage, status_message(s));
    if (pinned) {
      double tip[3];
      mscr_space_from_plane(st->tip_x, st->tip_y, fa.azimuth, tip);
      printf("  force      %.6g N  (Fx = %.6g N, Fy = %.6g N, Fz = %.6g N)\n", force, f3[0], f3[1], f3[2]);
      printf("  tip        x = %.6g m, y = %.6g m, z = %.6g m (pinned)\n", tip[0], tip[1], tip[2]);
      printf("  tip angle  %.4f deg\n", degrees(st->tip_angle));
      printf("  stable     %s (in the plane %s, out of it %s)\n", st->stable ? "yes" : "no",
             verdict(st->stable_in_plane), verdict(st->stable_out_of_plane));
    }
  }
  model_close(&m);
  return code;
}
