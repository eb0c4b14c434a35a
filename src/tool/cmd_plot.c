/* mscr plot: the design figures (voxels, centerlines at several B1, contact force against B2 - B1) for any design. */
#include <stdio.h>

#include "cli.h"
#include "commands.h"
#include "figures.h"
#include "mscr/mscr_score.h"

static const char plot_help[] =
    "usage: mscr plot --design PHI,... --out DIR [flags]\n"
    "\n"
    "Draw the figures of a design as SVG files in DIR (created when missing): " MSCR_FIG_VOXELS " (the voxels and\n"
    "their volume fractions), " MSCR_FIG_CENTERLINES " (step-1 shapes at B1 = 10, 20, 30 ... mT up to the B1 that\n"
    "attains the score) and " MSCR_FIG_FORCE " (the contact force R at B2 against B2 - B1, with the force band).\n"
    "\n"
    "  --out DIR              directory of the figures (required)\n"
    "  --b2-mT B2             step-2 field [mT] (default 80)\n"
    "  --angle-deg PSI        field direction of both steps [deg] (default 180)\n"
    "  --force-min-N F        lower edge of the force band [N] (default: the design's, 0.1)\n"
    "  --force-max-N F        upper edge of the force band [N] (default: the design's, 0.4)\n" MSCR_CLI_MODEL_HELP
    "  --json                 print one JSON object: design, score_deg, b1_mT, force_N, feasible, files\n"
    "\n"
    "exit status: 0 drawn, 1 a solve failed (nothing written), 2 bad input\n";

int mscr_cmd_plot(int argc, char **argv)
{
  const char *cmd = "plot";
  mscr_cli_model_args margs = {0};
  mscr_score_spec spec;
  mscr_score_spec_default(&spec);
  double b2_mT = spec.field2 * MSCR_MT_PER_T, angle_deg = mscr_cli_deg(spec.field_angle);
  double force_min = 0.0, force_max = 0.0;
  const char *dir = NULL;
  int json = 0;
  mscr_cli_option options[] = {
      MSCR_CLI_MODEL_OPTIONS(&margs),
      {"--out", MSCR_CLI_TEXT, &dir, 0, 0, 0},
      {"--b2-mT", MSCR_CLI_NUMBER, &b2_mT, 1e-9, MSCR_CLI_FIELD_LIMIT_MT, 0},
      {"--angle-deg", MSCR_CLI_NUMBER, &angle_deg, -MSCR_CLI_ANGLE_LIMIT_DEG, MSCR_CLI_ANGLE_LIMIT_DEG, 0},
      {"--force-min-N", MSCR_CLI_NUMBER, &force_min, 1e-12, 1e6, 0},
      {"--force-max-N", MSCR_CLI_NUMBER, &force_max, 1e-12, 1e6, 0},
      {"--json", MSCR_CLI_SWITCH, &json, 0, 0, 0},
  };
  mscr_cli_command c = {cmd, plot_help, options, sizeof options / sizeof options[0], NULL, 0, 0};
  int code;
  if (mscr_cli_parse(&c, argc, argv, &code)) return code;
  static const char *const required[] = {"--out DIR"};
  if ((code = mscr_cli_require(&c, required, 1)) != 0) return code;
  char why[512];
  if (mscr_fig_check_dir(dir, why, sizeof why) != 0) return mscr_cli_error(cmd, "--out: %s", why);

  mscr_cli_model m;
  if ((code = mscr_cli_model_open(cmd, &margs, &m)) != 0) return code;
  spec.field2 = b2_mT / MSCR_MT_PER_T;
  spec.field_angle = mscr_cli_rad(angle_deg);
  spec.force_min = mscr_cli_option_find(&c, "--force-min-N")->given ? force_min : m.design->force_min;
  spec.force_max = mscr_cli_option_find(&c, "--force-max-N")->given ? force_max : m.design->force_max;
  if (mscr_score_spec_check(&spec, &m.params, why, sizeof why) != MSCR_OK) {
    mscr_cli_model_close(&m);
    return mscr_cli_error(cmd, "%s", why);
  }

  mscr_score_result score;
  mscr_status s = mscr_score(m.rod, &spec, &m.params, m.workspace, &score, why, sizeof why);
  if (s != MSCR_OK) {
    mscr_cli_model_close(&m);
    fprintf(stderr, "mscr %s: %s\n", cmd, why);
    return mscr_cli_exit_code(s);
  }
  const mscr_fig_input in = {m.rod, &m.params, m.workspace, &spec, &score, NULL, NULL, 0};
  if (mscr_fig_write(dir, &in, why, sizeof why) != 0) {
    mscr_cli_model_close(&m);
    fprintf(stderr, "mscr %s: %s\n", cmd, why);
    return MSCR_EXIT_NO_SOLUTION;
  }

  static const char *files[] = {MSCR_FIG_VOXELS, MSCR_FIG_CENTERLINES, MSCR_FIG_FORCE};
  if (json) {
    mscr_json j;
    mscr_json_begin(&j, stdout);
    mscr_json_numbers(&j, "design", m.design->phi, m.design->n_voxels);
    mscr_json_number(&j, "score_deg", mscr_cli_deg(score.score));
    mscr_json_number(&j, "b1_mT", score.field1 * MSCR_MT_PER_T);
    mscr_json_number(&j, "force_N", score.force);
    mscr_json_bool(&j, "feasible", score.feasible);
    mscr_json_open_list(&j, "files");
    for (size_t k = 0; k < sizeof files / sizeof files[0]; ++k) {
      char path[4096];
      snprintf(path, sizeof path, "%s/%s", dir, files[k]);
      mscr_json_string(&j, NULL, path);
    }
    mscr_json_close(&j);
    mscr_json_end(&j);
  } else {
    printf("design  [");
    for (size_t v = 0; v < m.design->n_voxels; ++v) printf("%s%g", v ? ", " : "", m.design->phi[v]);
    printf("]\n");
    if (score.feasible)
      printf("score   %.4f deg at B1 = %.6g mT, contact force %.6g N\n", mscr_cli_deg(score.score),
             score.field1 * MSCR_MT_PER_T, score.force);
    else
      printf("score   0 deg: no B1 gives a contact force in the band\n");
    for (size_t k = 0; k < sizeof files / sizeof files[0]; ++k) printf("wrote   %s/%s\n", dir, files[k]);
  }
  mscr_cli_model_close(&m);
  return MSCR_EXIT_OK;
}
