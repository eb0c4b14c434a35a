/* mscr equilibria: every step-1 equilibrium at a field, with both stability verdicts and the ramp's state. */
#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "commands.h"
#include "figures_space.h"
#include "mscr/mscr_equilibria.h"
#include "mscr/mscr_space.h"
#include "svg.h"

static const char *const equilibria_help[] = {
    "usage: mscr equilibria --design PHI,... --field-mT B --angle-deg PSI [flags]\n"
    "\n"
    "Every equilibrium of the rod with a free tip (step 1) in a uniform field of B mT at PSI degrees from +x in the\n"
    "bending plane of azimuth ALPHA, whose tip angle lies in [-360, 360] deg: stable or not, with the verdict in the\n"
    "plane (the planar energy's Hessian) and out of it (the out-of-plane block of the 3-D energy), and the one that\n"
    "ramping the field from zero at this direction reaches (the state mscr shape prints). The search shoots from the\n"
    "tip and bisects the tip angle until every interval either holds a root or is excluded by a bound on the\n"
    "residual's slope, so it cannot miss one.\n"
    "\n"
    "  --field-mT B           field strength [mT], 0 to the maximum field\n"
    "  --angle-deg PSI        field direction [deg] from +x in the bending plane, "
    "counter-clockwise\n",
    AZIMUTH_HELP, MODEL_HELP,
    "  --svg FILE             draw every equilibrium whole in its bending plane, coloured by verdict (the\n"
    "                         unstable ones dashed), the ramp's tip ringed\n"
    "  --json                 print one JSON object: equilibria (a list sorted by tip angle of {tip_angle_deg,\n"
    "                         tip_x_m, tip_y_m, tip_z_m, stable_in_plane, stable_out_of_plane, ramp}), count,\n"
    "                         field_mT, angle_deg, azimuth_deg, field_vector_mT ([x, y, z]), advance_m, elements\n"
    "\n"
    "exit status: 0 listed; 1 more equilibria than the tool lists (the first are printed) or the ramp failed;\n"
    "2 bad input\n",
    NULL};

int cmd_equilibria(const char *cmd, int argc, char **argv)
{
  const field_command fc = {.name = cmd, .help = equilibria_help, .field = FLAG_FIELD_MT, .draws = 1};
  field_args fa = {0};
  model m;
  int code;
  if (field_command_open(&fc, argc, argv, &fa, &m, &code)) return code;
  char why[512];

  mscr_equilibria_spec spec;
  mscr_equilibria_spec_default(&spec);
  mscr_equilibrium eq[MSCR_EQUILIBRIA_MAX];
  size_t count = 0;
  mscr_status s = mscr_equilibria(m.kit->rod, fa.field, fa.field_angle, &spec, &m.params, m.kit->scratch, eq,
                                  MSCR_EQUILIBRIA_MAX, &count, m.kit->free_state);
  /* More equilibria than the list holds is no bad input: the first ones are still the answer's. */
  const int too_many = s == MSCR_EINVAL && count > MSCR_EQUILIBRIA_MAX;
  code = too_many ? EXIT_NO_SOLUTION : status_exit_code(s);
  if (code == EXIT_BAD_INPUT) {
    model_close(&m);
    return cli_error(cmd, "%s (--field-mT %g, --angle-deg %g)", status_message(s), fa.field_mT, fa.angle_deg);
  }
  const size_t shown = count < MSCR_EQUILIBRIA_MAX ? count : MSCR_EQUILIBRIA_MAX;
  const char *message = too_many       ? "more equilibria than the tool lists; the first ones follow"
                        : s != MSCR_OK ? status_message(s)
                                       : NULL;

  if (fa.svg && s == MSCR_OK) {
    /* Every equilibrium is drawn whole: its state from its tip angle. */
    mscr_state *states[MSCR_EQUILIBRIA_MAX] = {NULL};
    int drawn = 1;
    for (size_t k = 0; k < shown && drawn; k++)
      drawn = (states[k] = mscr_state_alloc(m.kit->rod->n_elements)) != NULL &&
              mscr_equilibrium_state(m.kit->rod, fa.field, fa.field_angle, eq[k].tip_angle, &m.params, m.kit->scratch,
                                     states[k]) == MSCR_OK;
    const fig_equilibria_input in = {.rod = m.kit->rod,
                                     .field = fa.field,
                                     .field_angle = fa.field_angle,
                                     .azimuth = fa.azimuth,
                                     .equilibria = eq,
                                     .states = (const mscr_state *const *)states,
                                     .n = shown,
                                     .ramp = m.kit->free_state};
    if (!drawn) snprintf(why, sizeof why, "out of memory for the equilibria's states");
    drawn = drawn && fig_space_equilibria_write(fa.svg, &in, why, sizeof why) == 0;
    for (size_t k = 0; k < shown; k++)
      mscr_state_free(states[k]);
    if (!drawn) {
      model_close(&m);
      return output_error(cmd, "--svg", why);
    }
  }

  if (fa.json) {
    json_writer j;
    json_begin(&j, stdout);
    json_open_list(&j, "equilibria");
    for (size_t k = 0; k < shown; k++) {
      double tip[3];
      mscr_space_from_plane(eq[k].tip_x, eq[k].tip_y, fa.azimuth, tip);
      json_open_object(&j, NULL);
      json_number(&j, "tip_angle_deg", degrees(eq[k].tip_angle));
      json_number(&j, "tip_x_m", tip[0]);
      json_number(&j, "tip_y_m", tip[1]);
      json_number(&j, "tip_z_m", tip[2]);
      json_bool(&j, "stable_in_plane", eq[k].stable_in_plane);
      json_bool(&j, "stable_out_of_plane", eq[k].stable_out_of_plane);
      json_bool(&j, "ramp", eq[k].ramp);
      json_close(&j);
    }
    json_close(&j);
    json_integer(&j, "count", (long long)count);
    json_number(&j, "field_mT", fa.field_mT);
    json_number(&j, "angle_deg", fa.angle_deg);
    json_number(&j, "azimuth_deg", fa.azimuth_deg);
    json_field_vector(&j, fa.field, fa.field_angle, fa.azimuth);
    json_number(&j, "advance_m", m.kit->rod->advance);
    json_integer(&j, "elements", (long long)m.kit->rod->n_elements);
    json_string(&j, "scheme", mscr_scheme_name(m.kit->rod->scheme));
    if (message) json_string(&j, "message", message);
    json_end(&j);
  } else {
    printf("equilibria at %g mT, %g deg, azimuth %g deg, advance %g m (K = %zu, %s): %zu\n", fa.field_mT,
           fa.angle_deg, fa.azimuth_deg, m.kit->rod->advance, m.kit->rod->n_elements,
           mscr_scheme_name(m.kit->rod->scheme), count);
    if (message) printf("  %s\n", message);
    printf("  %12s  %12s  %12s  %12s  %8s  %12s\n", "tip angle", "tip x [m]", "tip y [m]", "tip z [m]", "in plane",
           "out of plane");
    for (size_t k = 0; k < shown; k++) {
      double tip[3];
      mscr_space_from_plane(eq[k].tip_x, eq[k].tip_y, fa.azimuth, tip);
      printf("  %8.3f deg  %12.6g  %12.6g  %12.6g  %8s  %12s%s\n", degrees(eq[k].tip_angle), tip[0], tip[1], tip[2],
             eq[k].stable_in_plane ? "stable" : "unstable", eq[k].stable_out_of_plane ? "stable" : "unstable",
             eq[k].ramp ? "  <- the ramp's" : "");
    }
    if (fa.svg && s == MSCR_OK) printf("wrote %s\n", fa.svg);
  }
  model_close(&m);
  return code;
}
