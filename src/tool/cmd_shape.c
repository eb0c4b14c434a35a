/* mscr shape: the free-tip equilibrium (step 1) in a uniform field. */
#include <stdio.h>

#include "cli.h"
#include "commands.h"
#include "figures_space.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "svg.h"

static const char *const shape_help[] = {
    "usage: mscr shape --design PHI,... --field-mT B --angle-deg PSI [flags]\n"
    "\n"
    "The equilibrium of the rod with a free tip in a uniform field of B mT at PSI degrees from +x, reached by\n"
    "ramping the field from zero at that direction (step 1 of the model), in the bending plane of azimuth ALPHA.\n"
    "\n"
    "  --field-mT B           field strength [mT], 0 to the maximum field\n"
    "  --angle-deg PSI        field direction [deg] from +x in the bending plane, counter-clockwise\n",
    AZIMUTH_HELP, MODEL_HELP,
    "  --svg FILE             draw the centreline in 3-D (an oblique view with the axes, the clamp and the shaft)\n"
    "  --json                 print one JSON object: tip_angle_deg, tip_x_m, tip_y_m, tip_z_m, stable (in 3-D),\n"
    "                         stable_in_plane, stable_out_of_plane, azimuth_deg, advance_m, centerline (points\n"
    "                         [x, y, z] in m from the clamp: K + 1, and those of a shaft), field_mT, angle_deg,\n"
    "                         field_vector_mT ([x, y, z]), elements (all, the shaft's included)\n"
    "\n"
    "exit status: 0 solved, 1 the continuation failed (the last equilibrium is printed), 2 bad input\n",
    NULL};

int cmd_shape(const char *cmd, int argc, char **argv)
{
  const field_command fc = {.name = cmd, .help = shape_help, .field = FLAG_FIELD_MT, .draws = 1};
  field_args fa = {0};
  model m;
  int code;
  if (field_command_open(&fc, argc, argv, &fa, &m, &code)) return code;
  char why[512];

  mscr_status s = mscr_shape_solve(m.kit->rod, fa.field, fa.field_angle, &m.params, m.kit->scratch, m.kit->free_state);
  code = status_exit_code(s);
  if (code == EXIT_BAD_INPUT) {
    model_close(&m);
    return cli_error(cmd, "%s (--field-mT %g, --angle-deg %g)", status_message(s), fa.field_mT, fa.angle_deg);
  }

  const mscr_state *st = m.kit->free_state;
  if (fa.svg && fig_space_shape_write(fa.svg, m.kit->rod, st, fa.azimuth, why, sizeof why) != 0) {
    model_close(&m);
    return output_error(cmd, "--svg", why);
  }
  if (fa.json) {
    json_writer j;
    json_begin(&j, stdout);
    json_shape(&j, &m, st, fa.azimuth);
    json_number(&j, "field_mT", fa.field_mT);
    json_number(&j, "angle_deg", fa.angle_deg);
    json_field_vector(&j, fa.field, fa.field_angle, fa.azimuth);
    json_integer(&j, "elements", (long long)m.kit->rod->n_elements);
    json_string(&j, "scheme", mscr_scheme_name(m.kit->rod->scheme));
    json_number(&j, "min_pivot_Nm", st->min_pivot);
    json_integer(&j, "steps", st->steps);
    json_integer(&j, "iterations", st->iterations);
    if (s != MSCR_OK) {
      json_number(&j, "field_reached_mT", st->field * MT_PER_T);
      json_string(&j, "message", status_message(s));
    }
    json_end(&j);
  } else {
    double tip[3];
    mscr_space_from_plane(st->tip_x, st->tip_y, fa.azimuth, tip);
    printf("shape at %g mT, %g deg, azimuth %g deg, advance %g m (K = %zu, %s)\n", fa.field_mT, fa.angle_deg,
           fa.azimuth_deg, m.kit->rod->advance, m.kit->rod->n_elements, mscr_scheme_name(m.kit->rod->scheme));
    if (s != MSCR_OK)
      printf("  no equilibrium: %s; the last one reached, at %g mT, follows\n", status_message(s),
             st->field * MT_PER_T);
    printf("  tip angle  %.4f deg\n", degrees(st->tip_angle));
    printf("  tip        x = %.6g m, y = %.6g m, z = %.6g m\n", tip[0], tip[1], tip[2]);
    printf("  stable     %s (in the plane %s, out of it %s)\n", st->stable ? "yes" : "no", verdict(st->stable_in_plane),
           verdict(st->stable_out_of_plane));
    if (fa.svg) printf("wrote      %s\n", fa.svg);
  }
  model_close(&m);
  return code;
}
