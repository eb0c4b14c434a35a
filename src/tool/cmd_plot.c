/* mscr plot: the design figures (voxels, centerlines at several B1, contact force against B2 - B1) for any design. */
#include <stdio.h>

#include "cli.h"
#include "commands.h"
#include "figures.h"
#include "mscr/mscr_score.h"

static const char *const plot_help[] = {
    "usage: mscr plot --design PHI,... --out DIR [flags]\n"
    "\n"
    "Draw the figures of a design as SVG files in DIR (created when missing): " FIG_FILE_VOXELS " (the voxels and\n"
    "their volume fractions), " FIG_FILE_CENTERLINES " (step-1 shapes at B1 = 10, 20, 30 ... mT up to the B1 that\n"
    "attains the score) and " FIG_FILE_FORCE " (the contact force R at B2 against B2 - B1, with the force band).\n"
    "\n"
    "  --out DIR              directory of the figures (required)\n"
    "  --b2-mT B2             step-2 field [mT] (default 80)\n"
    "  --angle-deg PSI        field direction of both steps [deg] (default 180)\n"
    "  --force-min-N F        lower edge of the force band [N] (default: the design's, 0.1)\n"
    "  --force-max-N F        upper edge of the force band [N] (default: the design's, 0.4)\n",
    MODEL_HELP,
    "  --json                 print one JSON object: design, score_deg, b1_mT, force_N, feasible, files\n"
    "\n"
    "exit status: 0 drawn, 1 a solve failed (nothing written), 2 bad input\n",
    NULL};

int cmd_plot(const char *cmd, int argc, char **argv)
{
  model_args margs = {.design_use = 1};
  score_args sa;
  score_args_default(&sa);
  const char *dir = NULL;
  int json = 0;
  option options[] = {
      MODEL_OPTIONS(&margs),
      flag(FLAG_OUT, &dir),
      SCORE_OPTIONS(&sa),
      flag(FLAG_JSON, &json),
  };
  command c = {.name = cmd,
               .help = plot_help,
               .options = options,
               .n_options = N_OPTIONS(options),
               .required = REQUIRED("--out DIR")};
  int code;
  if (options_parse(&c, argc, argv, &code)) return code;
  char why[512];
  if (fig_check_dir(dir, why, sizeof why) != 0) return cli_error(cmd, "--out: %s", why);

  model m;
  if ((code = model_open(cmd, &margs, &m)) != 0) return code;
  mscr_score_spec spec;
  if ((code = score_spec_from(cmd, &sa, m.design, &m.params, &spec)) != 0) {
    model_close(&m);
    return code;
  }

  mscr_score_result score;
  mscr_status s = mscr_score(m.kit->rod, &spec, &m.params, m.kit->scratch, &score, why, sizeof why);
  if (s != MSCR_OK) {
    model_close(&m);
    return status_error(cmd, s, NULL, why);
  }
  const fig_input in = {m.kit->rod, &m.params, m.kit->scratch, &spec, &score, NULL, NULL, 0};
  if (fig_write(dir, &in, why, sizeof why) != 0) {
    model_close(&m);
    fprintf(stderr, "mscr %s: %s\n", cmd, why);
    return EXIT_NO_SOLUTION;
  }

  static const char *files[] = {FIG_FILE_VOXELS, FIG_FILE_CENTERLINES, FIG_FILE_FORCE};
  if (json) {
    json_writer j;
    json_begin(&j, stdout);
    json_numbers(&j, "design", m.design->phi, m.design->n_voxels);
    json_number(&j, "score_deg", degrees(score.score));
    json_number(&j, "b1_mT", score.field1 * MT_PER_T);
    json_number(&j, "force_N", score.force);
    json_bool(&j, "feasible", score.feasible);
    json_string(&j, "scheme", mscr_scheme_name(m.params.scheme));
    json_open_list(&j, "files");
    for (size_t k = 0; k < sizeof files / sizeof files[0]; ++k) {
      char path[4096];
      snprintf(path, sizeof path, "%s/%s", dir, files[k]);
      json_string(&j, NULL, path);
    }
    json_close(&j);
    json_end(&j);
  } else {
    printf("design  ");
    print_phi(m.design->phi, m.design->n_voxels);
    putchar('\n');
    if (score.feasible)
      printf("score   %.4f deg at B1 = %.6g mT, contact force %.6g N\n", degrees(score.score), score.field1 * MT_PER_T,
             score.force);
    else
      printf("score   0 deg: no B1 gives a contact force in the band\n");
    for (size_t k = 0; k < sizeof files / sizeof files[0]; ++k)
      printf("wrote   %s/%s\n", dir, files[k]);
  }
  model_close(&m);
  return EXIT_OK;
}
