/* mscr reach: the field (B1, psi) whose step-1 tip lands on a target point. */
#include <stdio.h>

#include "cli.h"
#include "commands.h"
#include "mscr/mscr_reach.h"
#include "mscr/mscr_workspace_map.h"

static const char reach_help[] =
    "usage: mscr reach --design PHI,... --target-m X,Y [flags]\n"
    "\n"
    "The field (B1, psi) with B1 at most the maximum field whose free-tip equilibrium (step 1) puts the tip on the\n"
    "target point (X, Y) [m] in the clamp's frame (the rod starts along +x); among several, the smallest B1.\n"
    "\n"
    "  --target-m X,Y         target tip point [m]\n" MSCR_CLI_MODEL_HELP
    "  --map                  compute the design's workspace map first (as mscr workspace does) and start from its\n"
    "                         sample nearest the target; when that misses a target the map contains (or has within\n"
    "                         two outline accuracies), the built-in first guesses are tried too and the better\n"
    "                         answer kept. Without --map the built-in first guesses alone\n"
    "  --map-field-step-mT DB spacing of the map's B1 grid [mT] (default 1; needs --map)\n"
    "  --map-angle-step-deg DPSI  spacing of the map's field-angle grid [deg] (default 1; needs --map)\n"
    "  --map-threads N        threads for the map (default: all cores; needs --map; the answer does not depend\n"
    "                         on it)\n"
    "  --json                 print one JSON object: reachable, field_mT, angle_deg, tip_x_m, tip_y_m,\n"
    "                         tip_angle_deg, distance_m, target_x_m, target_y_m, first_guess (\"built-in\",\n"
    "                         \"map\" or \"map, then built-in\"), with --map map_field_step_mT and\n"
    "                         map_angle_step_deg (and message when unreachable)\n"
    "\n"
    "exit status: 0 reached; 1 unreachable within the maximum field (the nearest reachable tip and its field are\n"
    "printed), or the map could not be computed; 2 bad input\n";

static const char *guess_name(mscr_reach_guess g)
{
  switch (g) {
  case MSCR_REACH_GUESS_MAP:
    return "map";
  case MSCR_REACH_GUESS_MAP_RETRIED:
    return "map, then built-in";
  case MSCR_REACH_GUESS_SEEDS:
    return "seeds";
  case MSCR_REACH_GUESS_BUILTIN:
    break;
  }
  return "built-in";
}

int mscr_cmd_reach(int argc, char **argv)
{
  const char *cmd = "reach";
  mscr_cli_model_args margs = {0};
  const char *target_text = NULL;
  int json = 0, use_map = 0;
  mscr_workspace_map_spec ms;
  mscr_workspace_map_spec_default(&ms);
  double map_field_step_mT = ms.field_step * MSCR_MT_PER_T, map_angle_step_deg = mscr_cli_deg(ms.angle_step);
  size_t map_threads = 0;
  mscr_cli_option options[] = {
      MSCR_CLI_MODEL_OPTIONS(&margs),
      {"--target-m", MSCR_CLI_TEXT, &target_text, 0, 0, 0},
      {"--map", MSCR_CLI_SWITCH, &use_map, 0, 0, 0},
      {"--map-field-step-mT", MSCR_CLI_NUMBER, &map_field_step_mT, 1e-9, MSCR_CLI_FIELD_LIMIT_MT, 0},
      {"--map-angle-step-deg", MSCR_CLI_NUMBER, &map_angle_step_deg, 1e-9, 90.0, 0},
      {"--map-threads", MSCR_CLI_COUNT, &map_threads, 1, 1024, 0},
      {"--json", MSCR_CLI_SWITCH, &json, 0, 0, 0},
  };
  mscr_cli_command c = {cmd, reach_help, options, sizeof options / sizeof options[0], NULL, 0, 0};
  int code;
  if (mscr_cli_parse(&c, argc, argv, &code)) return code;
  static const char *const required[] = {"--target-m X,Y"};
  if ((code = mscr_cli_require(&c, required, 1)) != 0) return code;
  const char *map_flags[] = {"--map-field-step-mT", "--map-angle-step-deg", "--map-threads"};
  for (size_t i = 0; !use_map && i < sizeof map_flags / sizeof map_flags[0]; i++)
    if (mscr_cli_option_find(&c, map_flags[i])->given) return mscr_cli_error(cmd, "%s needs --map", map_flags[i]);
  double target[2];
  if (mscr_cli_parse_pair(target_text, target) != 0)
    return mscr_cli_error(cmd, "--target-m must be two finite numbers X,Y in m (got '%s')", target_text);

  mscr_cli_model m;
  if ((code = mscr_cli_model_open(cmd, &margs, &m)) != 0) return code;

  mscr_reach_spec spec;
  mscr_reach_spec_default(&spec);
  spec.max_field = m.params.max_field;
  mscr_workspace_map *map = NULL;
  if (use_map) {
    ms.max_field = m.params.max_field;
    ms.force_min = m.design->force_min;
    ms.field_step = map_field_step_mT / MSCR_MT_PER_T;
    ms.angle_step = mscr_cli_rad(map_angle_step_deg);
    ms.threads = (unsigned)map_threads;
    char why[512];
    if (mscr_workspace_map_spec_check(&ms, &m.params, why, sizeof why) != MSCR_OK) {
      mscr_cli_model_close(&m);
      return mscr_cli_error(cmd, "--map-field-step-mT %g, --map-angle-step-deg %g: %s", map_field_step_mT,
                            map_angle_step_deg, why);
    }
    const mscr_status ms_status = mscr_workspace_map_compute(m.rod, &ms, &m.params, &map, why, sizeof why);
    if (ms_status != MSCR_OK) {
      mscr_cli_model_close(&m);
      if (ms_status == MSCR_EINVAL) return mscr_cli_error(cmd, "--map: %s", why);
      fprintf(stderr, "mscr %s: the workspace map could not be computed: %s\n", cmd, why);
      return MSCR_EXIT_NO_SOLUTION;
    }
  }
  mscr_reach_result r = {0};
  mscr_status s = mscr_reach_with_map(m.rod, map, target[0], target[1], &spec, &m.params, m.workspace, &r, m.state);
  code = mscr_cli_exit_code(s);
  if (code == MSCR_EXIT_BAD_INPUT) {
    mscr_workspace_map_free(map);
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
    mscr_json_string(&j, "first_guess", guess_name(r.guess));
    if (map) {
      mscr_json_number(&j, "map_field_step_mT", map->field_step * MSCR_MT_PER_T);
      mscr_json_number(&j, "map_angle_step_deg", mscr_cli_deg(map->angle_step));
    }
    if (s != MSCR_OK) mscr_json_string(&j, "message", mscr_strerror(s));
    mscr_json_end(&j);
  } else {
    printf("reach (%g, %g) m with at most %g mT (K = %zu)\n", target[0], target[1], spec.max_field * MSCR_MT_PER_T,
           m.rod->n_elements);
    if (s == MSCR_OK)
      printf("  field      %.6g mT at %.4f deg\n", r.field * MSCR_MT_PER_T, mscr_cli_deg(r.field_angle));
    else
      printf("  unreachable (%s); nearest tip with %.6g mT at %.4f deg:\n", mscr_strerror(s), r.field * MSCR_MT_PER_T,
             mscr_cli_deg(r.field_angle));
    printf("  tip        x = %.6g m, y = %.6g m, %.3g m from the target\n", r.tip_x, r.tip_y, r.distance);
    printf("  tip angle  %.4f deg\n", mscr_cli_deg(r.tip_angle));
    if (map)
      printf("  guess      %s (workspace map of %g mT x %g deg)\n", guess_name(r.guess),
             map->field_step * MSCR_MT_PER_T, mscr_cli_deg(map->angle_step));
  }
  mscr_workspace_map_free(map);
  mscr_cli_model_close(&m);
  return code;
}
