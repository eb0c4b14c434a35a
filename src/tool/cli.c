#include "cli.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_material.h"
#include "mscr/mscr_number.h"
#include "mscr/mscr_space.h"
#include "svg.h"

/* Longest error line; a longer message (a pasted file name, say) is cut, never split over lines. */
#define MSCR_CLI_ERROR_MAX 1024
/* Room for one reason sentence from the library. */
#define MSCR_CLI_WHY_MAX 512

/* ---------------------------------------------------------------------------------------------------------------- */

int mscr_cli_error(const char *cmd, const char *fmt, ...)
{
  char line[MSCR_CLI_ERROR_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  for (char *p = line; *p; ++p)
    if (*p == '\n' || *p == '\r') *p = ' ';
  if (cmd && *cmd)
    fprintf(stderr, "mscr %s: %s\n", cmd, line);
  else
    fprintf(stderr, "mscr: %s\n", line);
  return MSCR_EXIT_BAD_INPUT;
}

/* ---------------------------------------------------------------------------------------------------------------- */

static int is_digit(char c) { return c >= '0' && c <= '9'; }

int mscr_cli_parse_double(const char *text, double *out) { return mscr_number_parse(text, out) == MSCR_OK ? 0 : -1; }

int mscr_cli_parse_size(const char *text, size_t *out)
{
  return mscr_number_parse_count(text, out) == MSCR_OK ? 0 : -1;
}

int mscr_cli_parse_list(const char *text, double *out, size_t n_min, size_t n_max, size_t *n)
{
  if (!text) return -1;
  double x[MSCR_CLI_LIST_MAX];
  size_t k = 0;
  for (const char *start = text;; k++) {
    const char *comma = strchr(start, ',');
    const size_t len = comma ? (size_t)(comma - start) : strlen(start);
    if (k == n_max || k == MSCR_CLI_LIST_MAX || mscr_number_parse_span(start, len, &x[k]) != MSCR_OK) return -1;
    if (!comma) break;
    start = comma + 1;
  }
  if (++k < n_min) return -1;
  memcpy(out, x, k * sizeof *x);
  *n = k;
  return 0;
}

int mscr_cli_parse_pair(const char *text, double out[2])
{
  size_t n;
  return mscr_cli_parse_list(text, out, 2, 2, &n);
}

/* ---------------------------------------------------------------------------------------------------------------- */

static mscr_cli_option *find_option(mscr_cli_command *c, const char *name, size_t name_len)
{
  for (size_t k = 0; k < c->n_options; ++k) {
    const char *o = c->options[k].name;
    if (strlen(o) == name_len && strncmp(o, name, name_len) == 0) return &c->options[k];
  }
  return NULL;
}

const mscr_cli_option *mscr_cli_option_find(const mscr_cli_command *c, const char *name)
{
  for (size_t k = 0; k < c->n_options; ++k)
    if (strcmp(c->options[k].name, name) == 0) return &c->options[k];
  return NULL;
}

int mscr_cli_require(const mscr_cli_command *c, const char *const *required, size_t n)
{
  for (size_t k = 0; k < n; ++k) {
    const size_t name_len = strcspn(required[k], " ");
    const mscr_cli_option *o = NULL;
    for (size_t i = 0; i < c->n_options && !o; ++i)
      if (strlen(c->options[i].name) == name_len && strncmp(c->options[i].name, required[k], name_len) == 0)
        o = &c->options[i];
    if (!o || !o->given) return mscr_cli_error(c->name, "%s is required", required[k]);
  }
  return 0;
}

static int set_value(mscr_cli_command *c, mscr_cli_option *o, const char *value)
{
  switch (o->kind) {
  case MSCR_CLI_SWITCH:
    *(int *)o->value = 1;
    return 0;
  case MSCR_CLI_NUMBER: {
    double x;
    if (mscr_cli_parse_double(value, &x) != 0)
      return mscr_cli_error(c->name, "%s must be a finite decimal number (got '%s')", o->name, value);
    if (x < o->min || x > o->max) {
      if (x < 0.0 && o->min >= 0.0)
        return mscr_cli_error(c->name, "%s must not be negative (got %s)", o->name, value);
      return mscr_cli_error(c->name, "%s %s is out of range (allowed: %g to %g)", o->name, value, o->min, o->max);
    }
    *(double *)o->value = x;
    return 0;
  }
  case MSCR_CLI_COUNT: {
    size_t n;
    if (mscr_cli_parse_size(value, &n) != 0)
      return mscr_cli_error(c->name, "%s must be a positive whole number (got '%s')", o->name, value);
    if ((double)n < o->min || (double)n > o->max)
      return mscr_cli_error(c->name, "%s %s is out of range (allowed: %g to %g)", o->name, value, o->min, o->max);
    *(size_t *)o->value = n;
    return 0;
  }
  case MSCR_CLI_TEXT:
    if (!*value) return mscr_cli_error(c->name, "%s needs a value, got an empty one", o->name);
    *(const char **)o->value = value;
    return 0;
  }
  return mscr_cli_error(c->name, "%s has an unknown kind", o->name);
}

int mscr_cli_parse(mscr_cli_command *c, int argc, char **argv, int *exit_code)
{
  int flags_done = 0;
  c->n_positional = 0;
  for (size_t k = 0; k < c->n_options; ++k) c->options[k].given = 0;

  for (int i = 0; i < argc; ++i) {
    const char *arg = argv[i];
    if (!flags_done && strcmp(arg, "--") == 0) {
      flags_done = 1;
      continue;
    }
    if (!flags_done && (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0)) {
      fputs(c->help, stdout);
      *exit_code = MSCR_EXIT_OK;
      return 1;
    }
    /* A lone "-" and negative numbers are values, not flags. */
    if (flags_done || arg[0] != '-' || arg[1] == '\0' || is_digit(arg[1]) || arg[1] == '.') {
      if (c->n_positional >= c->max_positional) {
        *exit_code = mscr_cli_error(c->name, "unexpected argument '%s' (see mscr %s --help)", arg, c->name);
        return 1;
      }
      c->positional[c->n_positional++] = arg;
      continue;
    }
    const char *eq = strchr(arg, '=');
    size_t name_len = eq ? (size_t)(eq - arg) : strlen(arg);
    mscr_cli_option *o = find_option(c, arg, name_len);
    if (!o) {
      *exit_code = mscr_cli_error(c->name, "unknown flag '%.*s' (see mscr %s --help)", (int)name_len, arg, c->name);
      return 1;
    }
    if (o->given) {
      *exit_code = mscr_cli_error(c->name, "%s is given twice", o->name);
      return 1;
    }
    const char *value = NULL;
    if (o->kind == MSCR_CLI_SWITCH) {
      if (eq) {
        *exit_code = mscr_cli_error(c->name, "%s takes no value (got '%s')", o->name, eq + 1);
        return 1;
      }
    } else if (eq) {
      value = eq + 1;
    } else {
      /* The next word is the value unless it is another flag: `--field-mT --json` lacks a value. */
      if (i + 1 >= argc || (argv[i + 1][0] == '-' && argv[i + 1][1] == '-')) {
        *exit_code = mscr_cli_error(c->name, "%s needs a value", o->name);
        return 1;
      }
      value = argv[++i];
    }
    if (set_value(c, o, value) != 0) {
      *exit_code = MSCR_EXIT_BAD_INPUT;
      return 1;
    }
    o->given = 1;
  }
  return 0;
}

/* ---------------------------------------------------------------------------------------------------------------- */

void mscr_cli_format_double(char *buf, size_t size, double x)
{
  if (isfinite(x))
    mscr_number_format(buf, size, x);
  else
    snprintf(buf, size, "null");
}

static void json_separator(mscr_json *j)
{
  if (j->count[j->depth] > 0) fputs(", ", j->out);
  j->count[j->depth]++;
}

static void json_write_string(FILE *out, const char *s)
{
  fputc('"', out);
  for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
    switch (*p) {
    case '"': fputs("\\\"", out); break;
    case '\\': fputs("\\\\", out); break;
    case '\n': fputs("\\n", out); break;
    case '\r': fputs("\\r", out); break;
    case '\t': fputs("\\t", out); break;
    default:
      if (*p < 0x20)
        fprintf(out, "\\u%04x", *p);
      else
        fputc(*p, out);
    }
  }
  fputc('"', out);
}

static void json_key(mscr_json *j, const char *key)
{
  json_separator(j);
  if (key) {
    json_write_string(j->out, key);
    fputs(": ", j->out);
  }
}

static void json_write_number(FILE *out, double x)
{
  char buf[MSCR_NUMBER_TEXT_MAX];
  mscr_cli_format_double(buf, sizeof buf, x);
  fputs(buf, out);
}

void mscr_json_begin(mscr_json *j, FILE *out)
{
  j->out = out;
  j->depth = 0;
  memset(j->count, 0, sizeof j->count);
  fputc('{', out);
}

void mscr_json_end(mscr_json *j)
{
  while (j->depth > 0) mscr_json_close(j);
  fputs("}\n", j->out);
  fflush(j->out);
}

void mscr_json_number(mscr_json *j, const char *key, double x)
{
  json_key(j, key);
  json_write_number(j->out, x);
}

void mscr_json_integer(mscr_json *j, const char *key, long long x)
{
  json_key(j, key);
  fprintf(j->out, "%lld", x);
}

void mscr_json_bool(mscr_json *j, const char *key, int b)
{
  json_key(j, key);
  fputs(b ? "true" : "false", j->out);
}

void mscr_json_string(mscr_json *j, const char *key, const char *s)
{
  json_key(j, key);
  json_write_string(j->out, s);
}

/* Opening a level deeper than MSCR_JSON_MAX_DEPTH is a programming error of the tool: that level is then not
 * tracked (its brackets come out unbalanced) rather than overrunning count[]. */
static void json_open(mscr_json *j, const char *key, char bracket)
{
  json_key(j, key);
  fputc(bracket, j->out);
  if (j->depth + 1 < MSCR_JSON_MAX_DEPTH) {
    j->depth++;
    j->count[j->depth] = 0;
    j->closer[j->depth] = bracket == '[' ? ']' : '}';
  }
}

void mscr_json_open_list(mscr_json *j, const char *key) { json_open(j, key, '['); }
void mscr_json_open_object(mscr_json *j, const char *key) { json_open(j, key, '{'); }

void mscr_json_close(mscr_json *j)
{
  if (j->depth == 0) return;
  fputc(j->closer[j->depth], j->out);
  j->depth--;
}

void mscr_json_value_number(mscr_json *j, double x)
{
  json_separator(j);
  json_write_number(j->out, x);
}

void mscr_json_numbers(mscr_json *j, const char *key, const double *x, size_t n)
{
  json_key(j, key);
  fputc('[', j->out);
  for (size_t i = 0; i < n; ++i) {
    if (i) fputs(", ", j->out);
    json_write_number(j->out, x[i]);
  }
  fputc(']', j->out);
}

/* n points of dim coordinates each. */
static void json_points(mscr_json *j, const char *key, const double *p, size_t n, size_t dim)
{
  json_key(j, key);
  fputc('[', j->out);
  for (size_t i = 0; i < n; ++i) {
    if (i) fputs(", ", j->out);
    fputc('[', j->out);
    for (size_t c = 0; c < dim; ++c) {
      if (c) fputs(", ", j->out);
      json_write_number(j->out, p[dim * i + c]);
    }
    fputc(']', j->out);
  }
  fputc(']', j->out);
}

void mscr_json_points(mscr_json *j, const char *key, const double *xy, size_t n) { json_points(j, key, xy, n, 2); }

void mscr_json_points3(mscr_json *j, const char *key, const double *xyz, size_t n) { json_points(j, key, xyz, n, 3); }

/* ---------------------------------------------------------------------------------------------------------------- */

double mscr_cli_rad(double deg) { return deg / 180.0 * M_PI; }
double mscr_cli_deg(double rad) { return rad / M_PI * 180.0; }

void mscr_cli_json_shape(mscr_json *j, mscr_cli_model *m, const mscr_state *state, double azimuth)
{
  double tip[3];
  mscr_space_from_plane(state->tip_x, state->tip_y, azimuth, tip);
  mscr_json_number(j, "tip_angle_deg", mscr_cli_deg(state->tip_angle));
  mscr_json_number(j, "tip_x_m", tip[0]);
  mscr_json_number(j, "tip_y_m", tip[1]);
  mscr_json_number(j, "tip_z_m", tip[2]);
  mscr_json_bool(j, "stable", state->stable);
  mscr_json_bool(j, "stable_in_plane", state->stable_in_plane);
  if (state->stable_out_of_plane < 0)
    mscr_json_number(j, "stable_out_of_plane", NAN);
  else
    mscr_json_bool(j, "stable_out_of_plane", state->stable_out_of_plane);
  mscr_json_number(j, "azimuth_deg", mscr_cli_deg(azimuth));
  mscr_json_number(j, "advance_m", m->rod->advance);
  mscr_space_centerline(m->rod, state, azimuth, m->centerline);
  mscr_json_points3(j, "centerline", m->centerline, mscr_space_centerline_points(m->rod));
}

void mscr_cli_json_field_vector(mscr_json *j, double field, double field_angle, double azimuth)
{
  double b[3];
  mscr_space_field_vector(field * MSCR_MT_PER_T, field_angle, azimuth, b);
  mscr_json_numbers(j, "field_vector_mT", b, 3);
}

const char *mscr_cli_verdict(int verdict) { return verdict < 0 ? "not computed" : verdict ? "yes" : "no"; }

int mscr_cli_exit_code(mscr_status status)
{
  switch (status) {
  case MSCR_OK: return MSCR_EXIT_OK;
  case MSCR_EINVAL:
  case MSCR_EFIELD: return MSCR_EXIT_BAD_INPUT;
  default: return MSCR_EXIT_NO_SOLUTION;
  }
}

void mscr_cli_model_close(mscr_cli_model *m)
{
  if (!m) return;
  mscr_design_free(m->design);
  mscr_rod_free(m->rod);
  mscr_scratch_free(m->workspace);
  mscr_state_free(m->state);
  mscr_state_free(m->state2);
  free(m->centerline);
  memset(m, 0, sizeof *m);
}

mscr_status mscr_cli_rod_build(const mscr_design *d, const mscr_params *p, mscr_rod **rod, char *why,
                               size_t why_size)
{
  mscr_status s = mscr_rod_from_design(&d->material, d->phi, d->n_voxels, p, rod, why, why_size);
  if (s == MSCR_OK && (d->advance > 0.0 || d->shaft_rigid)) {
    mscr_shaft shaft;
    mscr_design_shaft(d, &shaft);
    mscr_rod *advanced = NULL;
    s = mscr_rod_advance(*rod, &shaft, d->advance, &advanced, why, why_size);
    mscr_rod_free(*rod);
    *rod = advanced;
  }
  return s;
}

int mscr_cli_model_open(const char *cmd, const mscr_cli_model_args *args, mscr_cli_model *m)
{
  char why[MSCR_CLI_WHY_MAX];
  memset(m, 0, sizeof *m);
  const int have_design = args->design != NULL, have_file = args->design_file != NULL;

  if (have_design && have_file) return mscr_cli_error(cmd, "give either --design or --design-file, not both");
  if (!have_design && !have_file)
    return mscr_cli_error(cmd, "a design is required: --design PHI,PHI,... or --design-file FILE");

  if (have_design) {
    double *phi = NULL;
    size_t n = 0;
    if (mscr_design_parse_phi(args->design, &phi, &n, why, sizeof why) != MSCR_OK)
      return mscr_cli_error(cmd, "--design: %s", why);
    m->design = mscr_design_alloc(n);
    if (!m->design) {
      free(phi);
      return mscr_cli_error(cmd, "out of memory for a design of %zu voxels", n);
    }
    memcpy(m->design->phi, phi, n * sizeof *phi);
    free(phi);
  } else {
    if (mscr_design_load(args->design_file, &m->design, why, sizeof why) != MSCR_OK)
      return mscr_cli_error(cmd, "--design-file: %s", why);
  }

  mscr_design *d = m->design;
  if (args->elements > 0) {
    if (args->elements % d->n_voxels != 0) {
      int code = mscr_cli_error(cmd, "--elements %zu is not a multiple of the voxel count %zu", args->elements,
                                d->n_voxels);
      mscr_cli_model_close(m);
      return code;
    }
    d->elements = args->elements;
  } else if (d->elements > MSCR_CLI_ELEMENTS_MAX) {
    int code = mscr_cli_error(cmd, "elements %zu of the design is above the tool's limit %d", d->elements,
                              MSCR_CLI_ELEMENTS_MAX);
    mscr_cli_model_close(m);
    return code;
  }
  if (args->max_field_mT > 0.0) {
    d->max_field = args->max_field_mT / MSCR_MT_PER_T;
  } else if (!(d->max_field * MSCR_MT_PER_T <= MSCR_CLI_FIELD_LIMIT_MT)) {
    int code = mscr_cli_error(cmd, "max_field %g T of the design is above the tool's limit %g mT", d->max_field,
                              MSCR_CLI_FIELD_LIMIT_MT);
    mscr_cli_model_close(m);
    return code;
  }
  /* The advance may be 0, the shaft's modulus and diameter must be positive. */
  const struct {
    const char *flag, *text;
    double *value;
    int zero_allowed;
  } shaft_flags[] = {
      {"--advance-m", args->advance_m, &d->advance, 1},
      {"--shaft-shear-modulus-Pa", args->shaft_shear_modulus_Pa, &d->shaft_shear_modulus, 0},
      {"--shaft-diameter-m", args->shaft_diameter_m, &d->shaft_diameter, 0},
  };
  for (size_t i = 0; i < sizeof shaft_flags / sizeof shaft_flags[0]; i++) {
    const char *text = shaft_flags[i].text;
    double x;
    if (!text) continue;
    int code = 0;
    if (mscr_cli_parse_double(text, &x) != 0)
      code = mscr_cli_error(cmd, "%s must be a finite decimal number (got '%s')", shaft_flags[i].flag, text);
    else if (shaft_flags[i].zero_allowed && x < 0.0)
      code = mscr_cli_error(cmd, "%s must not be negative (got %s)", shaft_flags[i].flag, text);
    else if (!shaft_flags[i].zero_allowed && !(x > 0.0))
      code = mscr_cli_error(cmd, "%s must be positive (got %s)", shaft_flags[i].flag, text);
    if (code) {
      mscr_cli_model_close(m);
      return code;
    }
    *shaft_flags[i].value = x;
  }
  if (args->shaft_rigid) d->shaft_rigid = 1;
  if (mscr_design_check(d, why, sizeof why) != MSCR_OK) {
    int code = mscr_cli_error(cmd, "%s", why);
    mscr_cli_model_close(m);
    return code;
  }
  mscr_shaft shaft;
  mscr_design_shaft(d, &shaft);
  if (shaft.shear_modulus > MSCR_CLI_SHAFT_MODULUS_MAX_PA || shaft.diameter > MSCR_CLI_SHAFT_DIAMETER_MAX_M) {
    int code = mscr_cli_error(cmd, "the shaft (shear modulus %g Pa, diameter %g m) is beyond the tool's limits %g Pa "
                              "and %g m",
                              shaft.shear_modulus, shaft.diameter, MSCR_CLI_SHAFT_MODULUS_MAX_PA,
                              MSCR_CLI_SHAFT_DIAMETER_MAX_M);
    mscr_cli_model_close(m);
    return code;
  }

  mscr_params_default(&m->params);
  m->params.elements = d->elements;
  m->params.max_field = d->max_field;
  mscr_status s = mscr_params_check(&m->params, why, sizeof why);
  if (s == MSCR_OK) s = mscr_cli_rod_build(d, &m->params, &m->rod, why, sizeof why);
  if (s != MSCR_OK) {
    int code = mscr_cli_error(cmd, "%s", why);
    mscr_cli_model_close(m);
    return code;
  }
  const size_t k = m->rod->n_elements;
  if (k > MSCR_CLI_ELEMENTS_MAX) {
    int code = mscr_cli_error(cmd, "advance %g m puts %zu elements on the shaft: %zu in all is above the tool's limit %d",
                              d->advance, m->rod->n_shaft, k, MSCR_CLI_ELEMENTS_MAX);
    mscr_cli_model_close(m);
    return code;
  }
  m->workspace = mscr_scratch_alloc(k);
  m->state = mscr_state_alloc(k);
  m->state2 = mscr_state_alloc(k);
  m->centerline = malloc(3 * mscr_space_centerline_points(m->rod) * sizeof *m->centerline);
  if (!m->workspace || !m->state || !m->state2 || !m->centerline) {
    int code = mscr_cli_error(cmd, "out of memory for %zu elements", k);
    mscr_cli_model_close(m);
    return code;
  }
  return 0;
}

int mscr_cli_field_open(const mscr_cli_command *c, const mscr_cli_model_args *margs, const mscr_cli_field_args *f,
                        mscr_cli_model *m)
{
  static const char *const required[] = {"--field-mT", "--angle-deg"};
  int code;
  if ((code = mscr_cli_require(c, required, 2)) != 0) return code;
  char why[512];
  if (f->svg && mscr_check_writable(f->svg, why, sizeof why) != 0)
    return mscr_cli_error(c->name, "--svg: %s", why);
  if ((code = mscr_cli_model_open(c->name, margs, m)) != 0) return code;
  if ((code = mscr_cli_check_field(c->name, "--field-mT", f->field_mT, m)) != 0) {
    mscr_cli_model_close(m);
    return code;
  }
  return 0;
}

int mscr_cli_check_field(const char *cmd, const char *flag, double field_mT, const mscr_cli_model *m)
{
  if (field_mT / MSCR_MT_PER_T > m->params.max_field)
    return mscr_cli_error(cmd, "%s %g mT is above the maximum field %g mT (see --max-field-mT)", flag, field_mT,
                          m->params.max_field * MSCR_MT_PER_T);
  return 0;
}

int mscr_cli_advance_range(const char *cmd, const char *text, const mscr_cli_model_args *args, double range[2])
{
  if (args->advance_m)
    return mscr_cli_error(cmd, "give either --advance-m S (the range S,S) or --advance-range-m MIN,MAX, not both");
  if (mscr_cli_parse_pair(text, range) != 0)
    return mscr_cli_error(cmd, "--advance-range-m must be two finite numbers MIN,MAX in m (got '%s')", text);
  if (range[0] < 0.0) return mscr_cli_error(cmd, "--advance-range-m must not be negative (got %s)", text);
  if (range[1] < range[0])
    return mscr_cli_error(cmd, "--advance-range-m %s is inverted: MIN must not exceed MAX", text);
  return 0;
}

int mscr_cli_space_rod(const char *cmd, const mscr_cli_model *m, double advance_max, mscr_rod **rod,
                       mscr_shaft *shaft)
{
  char why[MSCR_CLI_WHY_MAX];
  const mscr_design *d = m->design;
  mscr_design_shaft(d, shaft);
  *rod = NULL;
  mscr_rod *longest = NULL;
  mscr_status s = mscr_rod_from_design(&d->material, d->phi, d->n_voxels, &m->params, rod, why, sizeof why);
  int code = s == MSCR_OK ? 0 : mscr_cli_error(cmd, "%s", why);
  if (!code && mscr_rod_advance(*rod, shaft, advance_max, &longest, why, sizeof why) != MSCR_OK)
    code = mscr_cli_error(cmd, "--advance-range-m: %s", why);
  if (!code && longest->n_elements > MSCR_CLI_ELEMENTS_MAX)
    code = mscr_cli_error(cmd, "advance %g m puts %zu elements on the shaft: %zu in all is above the tool's limit %d",
                          advance_max, longest->n_shaft, longest->n_elements, MSCR_CLI_ELEMENTS_MAX);
  mscr_rod_free(longest);
  if (code) {
    mscr_rod_free(*rod);
    *rod = NULL;
  }
  return code;
}
