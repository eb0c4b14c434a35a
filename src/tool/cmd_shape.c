/* mscr shape: the free-tip equilibrium (step 1) in a uniform field. */
#include <stdio.h>

#include "cli.h"
#include "commands.h"
#include "figures_space.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "shape_system.h"
#include "svg.h"

static const char *const shape_help[] = {
    "usage: mscr shape --design PHI,... --field-mT B --angle-deg PSI [flags]\n"
    "       mscr shape --design PHI,... --system FILE (--currents-A I1,I2,... | --field-mT B --angle-deg PSI) [flags]\n"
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
    "In a navigation system's field (--system): the 3-D rod in the field the coils make along it, each element in\n"
    "the field and gradient at its own position (the model \"rod3\"), beside the uniform-field answer for the field\n"
    "at the clamp. The field's flags then give the field at the clamp in the clamp's frame (made by the backward\n"
    "model's currents), or --currents-A gives the currents.\n"
    "\n",
    SHAPE_SYSTEM_HELP,
    "  --svg with --system    draw the 3-D centreline with the uniform model's dashed beside it\n"
    "  --json with --system   model (rod3, or uniform with --uniform), the keys above in the\n"
    "                         clamp's frame (the field's at the clamp; tip_angle_deg in the plane of its azimuth,\n"
    "                         tip_tangent, stable from the full Hessian, no stable_in_plane nor\n"
    "                         stable_out_of_plane), gradient_mT_per_m at the clamp, uniform_tip_m ([x, y, z]),\n"
    "                         uniform_error_m (the distance of the tips), uniform_stable, system, coil_names,\n"
    "                         currents_A, clamp_at_m, clamp_rpy_deg, in_workspace (and system_warning when the\n"
    "                         clamp is outside the calibration's workspace, also on stderr)\n"
    "\n"
    "exit status: 0 solved, 1 the continuation failed (the last equilibrium is printed) or the currents are beyond\n"
    "the coils' limits, 2 bad input\n",
    NULL};

void shape_uniform_json(json_writer *j, model *m, const mscr_state *st, mscr_status s, const shape_field *f)
{
  json_shape(j, m, st, f->azimuth);
  json_number(j, "field_mT", f->field_mT);
  json_number(j, "angle_deg", f->angle_deg);
  json_field_vector(j, f->field, f->field_angle, f->azimuth);
  json_integer(j, "elements", (long long)m->kit->rod->n_elements);
  json_string(j, "scheme", mscr_scheme_name(m->kit->rod->scheme));
  json_number(j, "min_pivot_Nm", st->min_pivot);
  json_integer(j, "steps", st->steps);
  json_integer(j, "iterations", st->iterations);
  if (s != MSCR_OK) {
    json_number(j, "field_reached_mT", st->field * MT_PER_T);
    json_string(j, "message", status_message(s));
  }
}

void shape_uniform_print(const model *m, const mscr_state *st, mscr_status s, const shape_field *f)
{
  double tip[3];
  mscr_space_from_plane(st->tip_x, st->tip_y, f->azimuth, tip);
  printf("shape at %g mT, %g deg, azimuth %g deg, advance %g m (K = %zu, %s)\n", f->field_mT, f->angle_deg,
         f->azimuth_deg, m->kit->rod->advance, m->kit->rod->n_elements, mscr_scheme_name(m->kit->rod->scheme));
  if (s != MSCR_OK)
    printf("  no equilibrium: %s; the last one reached, at %g mT, follows\n", status_message(s), st->field * MT_PER_T);
  printf("  tip angle  %.4f deg\n", degrees(st->tip_angle));
  printf("  tip        x = %.6g m, y = %.6g m, z = %.6g m\n", tip[0], tip[1], tip[2]);
  printf("  stable     %s (in the plane %s, out of it %s)\n", st->stable ? "yes" : "no", verdict(st->stable_in_plane),
         verdict(st->stable_out_of_plane));
}

int cmd_shape(const char *cmd, int argc, char **argv)
{
  shape_system_args sa = {0};
  const option system_rows[] = {SHAPE_SYSTEM_OPTIONS(&sa)};
  const field_command fc = {.name = cmd,
                            .help = shape_help,
                            .field = FLAG_FIELD_MT,
                            .draws = 1,
                            .optional = system_rows,
                            .n_optional = sizeof system_rows / sizeof system_rows[0],
                            .field_unless = "--system"};
  field_args fa = {0};
  model m;
  int code;
  if (field_command_open(&fc, argc, argv, &fa, &m, &code)) return code;
  if ((code = shape_system_check(cmd, &sa)) != 0) {
    model_close(&m);
    return code;
  }
  if (sa.plan.system) {
    code = shape_in_system(cmd, &fa, &m, &sa);
    model_close(&m);
    return code;
  }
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
  const shape_field f = {.field_mT = fa.field_mT,
                         .angle_deg = fa.angle_deg,
                         .azimuth_deg = fa.azimuth_deg,
                         .field = fa.field,
                         .field_angle = fa.field_angle,
                         .azimuth = fa.azimuth};
  if (fa.json) {
    json_writer j;
    json_begin(&j, stdout);
    shape_uniform_json(&j, &m, st, s, &f);
    json_end(&j);
  } else {
    shape_uniform_print(&m, st, s, &f);
    if (fa.svg) printf("wrote      %s\n", fa.svg);
  }
  model_close(&m);
  return code;
}
