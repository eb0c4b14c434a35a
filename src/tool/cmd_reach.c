/* mscr reach: the field (B1, psi) whose step-1 tip lands on a target point. */
#include <stdio.h>

#include "cli.h"
#include "commands.h"
#include "mscr/mscr_reach.h"

static const char reach_help[] =
    "usage: mscr reach --design PHI,... --target-m X,Y [flags]\n"
    "\n"
    "The field (B1, psi) with B1 at most the maximum field whose free-tip equilibrium (step 1) puts the tip on the\n"
    "target point (X, Y) [m] in the clamp's frame (the rod starts along +x); among several, the smallest B1.\n"
    "\n"
    "  --target-m X,Y         target tip point [m]\n" MSCR_CLI_MODEL_HELP
    "  --json                 print one JSON object: reachable, field_mT, angle_deg, tip_x_m, tip_y_m,\n"
    "                         tip_angle_deg, distance_m, target_x_m, target_y_m (and message when unreachable)\n"
    "\n"
    "exit status: 0 reached; 1 unreachable within the maximum field (the nearest reachable tip and its field are\n"
    "printed); 2 bad input\n";

int mscr_cmd_reach(int argc, char **argv)
{
  const char *cmd = "reach";
  mscr_cli_model_args margs = {0};
  const char *target_text = NULL;
  int json = 0;
  mscr_cli_option options[] = {
      MSCR_CLI_MODEL_OPTIONS(&margs),
      {"--target-m", MSCR_CLI_TEXT, &target_text, 0, 0, 0},
      {"--json", MSCR_CLI_SWITCH, &json, 0, 0, 0},
  };
  mscr_cli_command c = {cmd, reach_help, options, sizeof options / sizeof options[0], NULL, 0, 0};
  int code;
  if (mscr_cli_parse(&c, argc, argv, &code)) return code;
  static const char *const required[] = {"--target-m X,Y"};
  if ((code = mscr_cli_require(&c, required, 1)) != 0) return code;
  double target[2];
  if (mscr_cli_parse_pair(target_text, target) != 0)
    return mscr_cli_error(cmd, "--target-m must be two finite numbers X,Y in m (got '%s')", target_text);

  mscr_cli_model m;
  if ((code = mscr_cli_model_open(cmd, &margs, &m)) != 0) return code;

  mscr_reach_spec spec;
  mscr_reach_spec_default(&spec);
  spec.max_field = m.params.max_field;
  mscr_reach_result r = {0};
  mscr_status s = mscr_reach(m.rod, target[0], target[1], &spec, &m.params, m.workspace, &r, m.state);
  code = mscr_cli_exit_code(s);
  if (code == MSCR_EXIT_BAD_INPUT) {
    mscr_cli_model_close(&m);
    return mscr_cli_error(cmd, "%s (--target-m %s)", mscr_strerror(s), target_text);
  }

  if (json) {
    mscr_json j;
    mscr_json_begin(&j, stdout);
    mscr_json_bool(&j, "reachable", s == MSCR_OK && r.reachable);
    mscr_json_number(&j, "field_mT", r.field * MSCR_MT_PER_T);
    mscr_json_number(&j, "angle_deg", mscr_cli_deg(r.field_angle));
    mscr_json_number(&j, "tip_x_m", r.tip_x);
    mscr_json_number(&j, "tip_y_m", r.tip_y);
    mscr_json_number(&j, "tip_angle_deg", mscr_cli_deg(r.tip_angle));
    mscr_json_number(&j, "distance_m", r.distance);
    mscr_json_number(&j, "target_x_m", target[0]);
    mscr_json_number(&j, "target_y_m", target[1]);
    mscr_json_number(&j, "max_field_mT", spec.max_field * MSCR_MT_PER_T);
    mscr_json_integer(&j, "elements", (long long)m.rod->n_elements);
    if (s != MSCR_OK) mscr_json_string(&j, "message", mscr_strerror(s));
    mscr_json_end(&j);
  } else {
    printf("reach (%g, %g) m with at most %g mT (K = %zu)\n", target[0], target[1], spec.max_field * MSCR_MT_PER_T,
           m.rod->n_elements);
    if (s == MSCR_OK)
      printf("  field      %.6g mT at %.4f deg\n", r.field * MSCR_MT_PER_T, mscr_cli_deg(r.field_angle));
    else
      printf("  unreachable (%s); nearest tip with %.6g mT at %.4f deg:\n", mscr_strerror(s),
             r.field * MSCR_MT_PER_T, mscr_cli_deg(r.field_angle));
    printf("  tip        x = %.6g m, y = %.6g m, %.3g m from the target\n", r.tip_x, r.tip_y, r.distance);
    printf("  tip angle  %.4f deg\n", mscr_cli_deg(r.tip_angle));
  }
  mscr_cli_model_close(&m);
  return code;
}
