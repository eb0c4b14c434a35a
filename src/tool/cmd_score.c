/* mscr score: the design score, for one design or for a file of designs (one comma list per line). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "mscr/mscr_score.h"

/* A line of a designs file longer than this is refused (it is not a comma list of volume fractions, and reading
 * a stream without newlines must end). */
#define SCORE_LINE_MAX 65536

static const char *const score_help[] = {
    "usage: mscr score --design PHI,... [flags]\n"
    "       mscr score --designs FILE [flags]\n"
    "\n"
    "The design score: the largest step-1 tip angle over the fields B1 in [0, B2] whose step-2 contact force at B2\n"
    "lies in [force-min, force-max], with the band's edge located to 1e-6 T; 0 when no B1 qualifies.\n"
    "\n"
    "  --b2-mT B2             step-2 field [mT] (default 80)\n"
    "  --angle-deg PSI        field direction of both steps [deg] (default 180)\n"
    "  --force-min-N F        lower edge of the force band [N] (default: the design's, 0.1)\n"
    "  --force-max-N F        upper edge of the force band [N] (default: the design's, 0.4)\n",
    MODEL_HELP,
    "  --designs FILE         score one design per line of FILE (a comma list like --design; blank lines and\n"
    "                         # comments skipped; - reads standard input), printing one JSON object per line;\n"
    "                         every line is checked before any is scored\n"
    "  --json                 print one JSON object: score_deg, b1_mT, force_N, feasible, design, b2_mT,\n"
    "                         angle_deg, force_min_N, force_max_N, elements (K of the magnetic portion),\n"
    "                         advance_m\n"
    "\n"
    "The score takes no --azimuth-deg: turning the field about the x-axis turns every state with it (the rod is\n"
    "round), so the score is the same in every bending plane.\n"
    "\n"
    "exit status: 0 scored (an infeasible design scores 0 and is not an error), 1 the solver failed, 2 bad input\n",
    NULL};

static void print_json(const mscr_design *d, const mscr_score_spec *spec, mscr_status s, const mscr_score_result *r)
{
  json_writer j;
  json_begin(&j, stdout);
  json_number(&j, "score_deg", s == MSCR_OK ? degrees(r->score) : NAN);
  json_number(&j, "b1_mT", s == MSCR_OK ? r->field1 * MT_PER_T : NAN);
  json_number(&j, "force_N", s == MSCR_OK ? r->force : NAN);
  json_bool(&j, "feasible", s == MSCR_OK && r->feasible);
  json_numbers(&j, "design", d->phi, d->n_voxels);
  json_number(&j, "b2_mT", spec->field2 * MT_PER_T);
  json_number(&j, "angle_deg", degrees(spec->field_angle));
  json_number(&j, "force_min_N", spec->force_min);
  json_number(&j, "force_max_N", spec->force_max);
  json_integer(&j, "elements", (long long)d->elements);
  json_string(&j, "scheme", mscr_scheme_name(mscr_design_scheme(d, MSCR_SCHEME_DESIGN)));
  json_number(&j, "advance_m", d->advance);
  if (s == MSCR_OK) {
    json_integer(&j, "contact_solves", r->contact_solves);
  } else {
    json_string(&j, "message", status_message(s));
  }
  json_end(&j);
}

static void print_human(const mscr_design *d, const mscr_score_spec *spec, mscr_status s, const mscr_score_result *r)
{
  printf("score of ");
  print_phi(d->phi, d->n_voxels);
  printf(" at B2 = %g mT, %g deg, force band %g to %g N (K = %zu, %s)\n", spec->field2 * MT_PER_T,
         degrees(spec->field_angle), spec->force_min, spec->force_max, d->elements,
         mscr_scheme_name(mscr_design_scheme(d, MSCR_SCHEME_DESIGN)));
  if (s != MSCR_OK)
    printf("  no score: %s\n", status_message(s));
  else if (!r->feasible)
    printf("  infeasible: no B1 in [0, B2] gives a contact force in the band (score 0 deg)\n");
  else
    printf("  score      %.4f deg at B1 = %.6g mT, force %.6g N\n", degrees(r->score), r->field1 * MT_PER_T, r->force);
}

/* One design of a designs file. */
typedef struct {
  double *phi;
  size_t n_voxels;
} design_line;

static void free_lines(design_line *lines, size_t n)
{
  for (size_t i = 0; i < n; ++i)
    free(lines[i].phi);
  free(lines);
}

/* Read and check every design of the file before any is scored, so that a bad line 900 does not come after 899
 * answers. Returns 0 or the exit code of an error already printed. */
static int read_designs(const char *cmd, const char *path, size_t elements, design_line **out, size_t *n_out)
{
  FILE *f = strcmp(path, "-") == 0 ? stdin : fopen(path, "r");
  if (!f) return cli_error(cmd, "--designs: cannot open '%s': %s", path, strerror(errno));
  char *buf = malloc(SCORE_LINE_MAX + 1);
  design_line *lines = NULL;
  size_t n = 0, cap = 0, line_no = 0;
  int code = 0;
  if (!buf) {
    code = cli_error(cmd, "out of memory");
    goto done;
  }
  for (;;) {
    /* Read one line by hand: fgets cannot tell an embedded NUL byte from the end of the text. */
    size_t len = 0;
    int ch;
    while ((ch = getc(f)) != EOF && ch != '\n') {
      if (ch == '\0') {
        code = cli_error(cmd, "%s:%zu: contains a NUL byte: not a designs file", path, line_no + 1);
        goto done;
      }
      if (len == SCORE_LINE_MAX) {
        code = cli_error(cmd, "%s:%zu: line longer than %d characters", path, line_no + 1, SCORE_LINE_MAX);
        goto done;
      }
      buf[len++] = (char)ch;
    }
    if (ch == EOF && len == 0) break;
    buf[len] = '\0';
    ++line_no;
    char *hash = strchr(buf, '#');
    if (hash) *hash = '\0';
    len = strlen(buf);
    while (len > 0 && (buf[len - 1] == '\r' || buf[len - 1] == ' ' || buf[len - 1] == '\t'))
      buf[--len] = '\0';
    char *text = buf;
    while (*text == ' ' || *text == '\t')
      ++text;
    if (!*text) continue;

    double *phi = NULL;
    size_t n_voxels = 0;
    char why[256];
    if (mscr_design_parse_phi(text, &phi, &n_voxels, why, sizeof why) != MSCR_OK) {
      code = cli_error(cmd, "%s:%zu: %s", path, line_no, why);
      goto done;
    }
    if (elements % n_voxels != 0) {
      free(phi);
      code = cli_error(cmd, "%s:%zu: %zu voxels do not divide K = %zu elements (see --elements)", path, line_no,
                       n_voxels, elements);
      goto done;
    }
    if (n == cap) {
      size_t new_cap = cap ? 2 * cap : 64;
      design_line *p = realloc(lines, new_cap * sizeof *p);
      if (!p) {
        free(phi);
        code = cli_error(cmd, "out of memory");
        goto done;
      }
      lines = p;
      cap = new_cap;
    }
    lines[n].phi = phi;
    lines[n].n_voxels = n_voxels;
    ++n;
  }
  if (ferror(f)) {
    code = cli_error(cmd, "--designs: cannot read '%s': %s", path, strerror(errno));
    goto done;
  }
  if (n == 0) code = cli_error(cmd, "--designs: '%s' holds no design", path);

done:
  free(buf);
  if (f != stdin) fclose(f);
  if (code) {
    free_lines(lines, n);
    return code;
  }
  *out = lines;
  *n_out = n;
  return 0;
}

/* Score every design of the file with the material, K and limits of `base`; one JSON object per line. */
static int score_designs(const char *cmd, const char *path, model *base, const mscr_score_spec *spec)
{
  design_line *lines = NULL;
  size_t n = 0;
  int code = read_designs(cmd, path, base->params.elements, &lines, &n);
  if (code) return code;
  code = EXIT_OK;
  for (size_t i = 0; i < n; ++i) {
    mscr_design *d = mscr_design_alloc(lines[i].n_voxels);
    mscr_rod *rod = NULL;
    char why[256];
    mscr_status s = d ? MSCR_OK : MSCR_ENOMEM;
    if (d) {
      memcpy(d->phi, lines[i].phi, lines[i].n_voxels * sizeof *d->phi);
      d->material = base->design->material;
      d->elements = base->design->elements;
      d->max_field = base->design->max_field;
      d->force_min = spec->force_min;
      d->force_max = spec->force_max;
      d->advance = base->design->advance;
      d->shaft_shear_modulus = base->design->shaft_shear_modulus;
      d->shaft_diameter = base->design->shaft_diameter;
      d->shaft_rigid = base->design->shaft_rigid;
      s = rod_build(d, &base->params, &rod, why, sizeof why);
    }
    if (status_exit_code(s) == EXIT_BAD_INPUT) {
      /* Every line was checked beforehand, so this is the library refusing what the tool let through. */
      mscr_rod_free(rod);
      mscr_design_free(d);
      free_lines(lines, n);
      return cli_error(cmd, "%s: design %zu: %s", path, i + 1, why);
    }
    mscr_score_result r;
    memset(&r, 0, sizeof r);
    if (s == MSCR_OK) s = mscr_score(rod, spec, &base->params, base->kit->scratch, &r, NULL, 0);
    if (d) print_json(d, spec, s, &r);
    if (s != MSCR_OK) code = EXIT_NO_SOLUTION;
    mscr_rod_free(rod);
    mscr_design_free(d);
  }
  free_lines(lines, n);
  return code;
}

int cmd_score(const char *cmd, int argc, char **argv)
{
  model_args margs = {.design_use = 1};
  score_args sa;
  score_args_default(&sa);
  const char *designs = NULL;
  int json = 0;
  option options[] = {
      MODEL_OPTIONS(&margs),
      SCORE_OPTIONS(&sa),
      {.name = "--designs", .kind = TEXT, .value = &designs},
      flag(FLAG_JSON, &json),
  };
  command c = {.name = cmd, .help = score_help, .options = options, .n_options = N_OPTIONS(options)};
  int code;
  if (options_parse(&c, argc, argv, &code)) return code;
  const int have_designs = designs != NULL;

  model m;
  if (have_designs) {
    if (margs.design || margs.design_file)
      return cli_error(cmd, "--designs takes the designs from its file: give no --design or --design-file");
    /* The material, K and limits of a designs run are the defaults and the flags; a one-voxel placeholder design
     * carries them, and K is checked against each line's voxel count as the file is read. */
    model_args base = margs;
    base.design = "0";
    if ((code = model_open(cmd, &base, &m)) != 0) return code;
  } else {
    if ((code = model_open(cmd, &margs, &m)) != 0) return code;
  }
  mscr_score_spec spec;
  if ((code = score_spec_from(cmd, &sa, m.design, &m.params, &spec)) != 0) {
    model_close(&m);
    return code;
  }
  char why[256];

  if (have_designs) {
    code = score_designs(cmd, designs, &m, &spec);
    model_close(&m);
    return code;
  }

  mscr_score_result r;
  memset(&r, 0, sizeof r);
  mscr_status s = mscr_score(m.kit->rod, &spec, &m.params, m.kit->scratch, &r, why, sizeof why);
  code = status_exit_code(s);
  if (code == EXIT_BAD_INPUT) {
    model_close(&m);
    return cli_error(cmd, "%s", why);
  }
  m.design->force_min = spec.force_min;
  m.design->force_max = spec.force_max;
  if (json)
    print_json(m.design, &spec, s, &r);
  else
    print_human(m.design, &spec, s, &r);
  model_close(&m);
  return code;
}
