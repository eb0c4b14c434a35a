#include "model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_catheter.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_space.h"
#include "svg.h"

/* Room for one reason sentence from the library. */
#define WHY_MAX 512

/* ---------------------------------------------------------------------------------------------------------------- */

double radians(double deg) { return deg / 180.0 * M_PI; }
double degrees(double rad) { return rad / M_PI * 180.0; }

void json_shape(json_writer *j, model *m, const mscr_state *state, double azimuth)
{
  double tip[3];
  mscr_space_from_plane(state->tip_x, state->tip_y, azimuth, tip);
  json_number(j, "tip_angle_deg", degrees(state->tip_angle));
  json_number(j, "tip_x_m", tip[0]);
  json_number(j, "tip_y_m", tip[1]);
  json_number(j, "tip_z_m", tip[2]);
  json_bool(j, "stable", state->stable);
  json_bool(j, "stable_in_plane", state->stable_in_plane);
  if (state->stable_out_of_plane < 0)
    json_number(j, "stable_out_of_plane", NAN);
  else
    json_bool(j, "stable_out_of_plane", state->stable_out_of_plane);
  json_number(j, "azimuth_deg", degrees(azimuth));
  json_number(j, "advance_m", m->kit->rod->advance);
  mscr_space_centerline(m->kit->rod, state, azimuth, m->centerline);
  json_points3(j, "centerline", m->centerline, mscr_space_centerline_points(m->kit->rod));
}

void json_field_vector(json_writer *j, double field, double field_angle, double azimuth)
{
  double b[3];
  mscr_space_field_vector(field * MT_PER_T, field_angle, azimuth, b);
  json_numbers(j, "field_vector_mT", b, 3);
}

void print_phi(const double *phi, size_t n)
{
  putchar('[');
  for (size_t v = 0; v < n; ++v)
    printf("%s%g", v ? ", " : "", phi[v]);
  putchar(']');
}

const char *verdict(int v) { return v < 0 ? "not computed" : v ? "yes" : "no"; }

void model_close(model *m)
{
  if (m) {
    mscr_catheter_free(m->kit);
    mscr_rod_free(m->plain);
    mscr_design_free(m->design);
    free(m->centerline);
    *m = (model){0};
  }
}

mscr_status rod_build(const mscr_design *d, const mscr_params *p, mscr_rod **rod, char *why, size_t why_size)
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

/* The design of the flags into m->design: 0, or the exit code after one error line. */
static int load_design(const char *cmd, const model_args *args, model *m)
{
  char why[WHY_MAX];
  const int have_design = args->design != NULL, have_file = args->design_file != NULL;
  if (have_design && have_file) return cli_error(cmd, "give either --design or --design-file, not both");
  if (!have_design && !have_file)
    return cli_error(cmd, "a design is required: --design PHI,PHI,... or --design-file FILE");
  if (have_file) {
    if (mscr_design_load(args->design_file, &m->design, why, sizeof why) != MSCR_OK)
      return cli_error(cmd, "--design-file: %s", why);
    return 0;
  }
  double *phi = NULL;
  size_t n = 0;
  if (mscr_design_parse_phi(args->design, &phi, &n, why, sizeof why) != MSCR_OK)
    return cli_error(cmd, "--design: %s", why);
  m->design = mscr_design_alloc(n);
  if (m->design) memcpy(m->design->phi, phi, n * sizeof *phi);
  free(phi);
  return m->design ? 0 : cli_error(cmd, "out of memory for a design of %zu voxels", n);
}

int scheme_parse(const char *cmd, const char *text, mscr_scheme *scheme)
{
  char why[WHY_MAX];
  if (mscr_scheme_parse(text, strlen(text), scheme, why, sizeof why) != MSCR_OK)
    return cli_error(cmd, "--scheme: %s", why);
  return 0;
}

/* The flags that override the design's discretisation, field limit and shaft, into d: 0, or the exit code after one
 * error line. */
static int override_design(const char *cmd, const model_args *args, mscr_design *d)
{
  if (args->elements > 0) {
    if (args->elements % d->n_voxels != 0)
      return cli_error(cmd, "--elements %zu is not a multiple of the voxel count %zu", args->elements, d->n_voxels);
    d->elements = args->elements;
  } else if (d->elements > MSCR_ELEMENTS_MAX) {
    return cli_error(cmd, "elements %zu of the design is above the bound of %d elements", d->elements,
                     MSCR_ELEMENTS_MAX);
  }
  if (args->scheme) {
    mscr_scheme scheme;
    if (scheme_parse(cmd, args->scheme, &scheme) != 0) return EXIT_BAD_INPUT;
    d->scheme = (int)scheme;
  }
  if (args->max_field_mT > 0.0)
    d->max_field = args->max_field_mT / MT_PER_T;
  else if (!(d->max_field * MT_PER_T <= FIELD_LIMIT_MT))
    return cli_error(cmd, "max_field %g T of the design is above the tool's limit %g mT", d->max_field, FIELD_LIMIT_MT);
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
    const char *text = shaft_flags[i].text, *flag = shaft_flags[i].flag;
    double x;
    if (!text) continue;
    if (parse_number(text, &x) != 0) return cli_error(cmd, "%s must be a finite decimal number (got '%s')", flag, text);
    if (shaft_flags[i].zero_allowed && x < 0.0) return cli_error(cmd, "%s must not be negative (got %s)", flag, text);
    if (!shaft_flags[i].zero_allowed && !(x > 0.0)) return cli_error(cmd, "%s must be positive (got %s)", flag, text);
    *shaft_flags[i].value = x;
  }
  if (args->shaft_rigid) d->shaft_rigid = 1;
  return 0;
}

int model_open(const char *cmd, const model_args *args, model *m)
{
  char why[WHY_MAX];
  memset(m, 0, sizeof *m);
  int code = load_design(cmd, args, m);
  if (!code) code = override_design(cmd, args, m->design);
  if (code) goto fail;
  mscr_design *d = m->design;
  if (mscr_design_check(d, why, sizeof why) != MSCR_OK) {
    code = cli_error(cmd, "%s", why);
    goto fail;
  }
  mscr_design_shaft(d, &m->shaft);
  if (m->shaft.shear_modulus > SHAFT_MODULUS_MAX_PA || m->shaft.diameter > SHAFT_DIAMETER_MAX_M) {
    code = cli_error(cmd, "the shaft (shear modulus %g Pa, diameter %g m) is beyond the tool's limits %g Pa and %g m",
                     m->shaft.shear_modulus, m->shaft.diameter, SHAFT_MODULUS_MAX_PA, SHAFT_DIAMETER_MAX_M);
    goto fail;
  }
  mscr_params_default(&m->params);
  m->params.elements = d->elements;
  m->params.scheme = mscr_design_scheme(d, args->design_use ? MSCR_SCHEME_DESIGN : MSCR_SCHEME_NAVIGATION);
  m->params.max_field = d->max_field;
  if (mscr_params_check(&m->params, why, sizeof why) != MSCR_OK ||
      mscr_rod_from_design(&d->material, d->phi, d->n_voxels, &m->params, &m->plain, why, sizeof why) != MSCR_OK) {
    code = cli_error(cmd, "%s", why);
    goto fail;
  }
  /* The design's advance and the command's longest are refused whole (a rod beyond MSCR_ELEMENTS_MAX elements, say)
   * before anything is solved. */
  if (mscr_catheter_check(m->plain, &m->shaft, d->advance, why, sizeof why) != MSCR_OK) {
    code = cli_error(cmd, "%s %g: %s", args->advance_m ? "--advance-m" : "the design's advance", d->advance, why);
    goto fail;
  }
  if (args->advance_max > d->advance &&
      mscr_catheter_check(m->plain, &m->shaft, args->advance_max, why, sizeof why) != MSCR_OK) {
    code = cli_error(cmd, "%s: %s", args->advance_max_flag ? args->advance_max_flag : "the advance", why);
    goto fail;
  }
  m->kit = mscr_catheter_alloc(m->plain, &m->shaft, fmax(d->advance, args->advance_max));
  if (!m->kit || mscr_catheter_set_advance(m->kit, d->advance, why, sizeof why) != MSCR_OK) {
    code = m->kit ? cli_error(cmd, "%s", why) : cli_error(cmd, "out of memory for the rod");
    goto fail;
  }
  /* Every point of the longest rod: its elements, the clamp and a rigid shaft's base. */
  m->centerline = malloc(3 * (m->kit->capacity + 2) * sizeof *m->centerline);
  if (!m->centerline) {
    code = cli_error(cmd, "out of memory for %zu elements", m->kit->capacity);
    goto fail;
  }
  return 0;
fail:
  model_close(m);
  return code;
}

int field_command_open(const field_command *fc, int argc, char **argv, field_args *f, model *m, int *exit_code)
{
  const char *field_flag = flag(fc->field, NULL).name;
  const option common[] = {MODEL_OPTIONS(&f->model), flag(fc->field, &f->field_mT), flag(FLAG_ANGLE_DEG, &f->angle_deg),
                           flag(FLAG_AZIMUTH_DEG, &f->azimuth_deg), flag(FLAG_JSON, &f->json)};
  enum { N_COMMON = sizeof common / sizeof common[0], N_EXTRA_MAX = 4, N_OPTIONAL_MAX = 8 };
  option options[N_COMMON + 1 + N_EXTRA_MAX + N_OPTIONAL_MAX];
  const char *const field_flags[2] = {field_flag, "--angle-deg"};
  const char *required[2 + N_EXTRA_MAX + 1] = {NULL};
  size_t n = 0, n_required = 0;
  /* With field_unless the field's two flags are checked after parsing, in the same order and words. */
  if (!fc->field_unless) {
    required[n_required++] = field_flags[0];
    required[n_required++] = field_flags[1];
  }
  for (size_t i = 0; i < N_COMMON; i++)
    options[n++] = common[i];
  if (fc->draws) options[n++] = flag(FLAG_SVG, &f->svg);
  for (size_t i = 0; i < fc->n_extra && i < N_EXTRA_MAX; i++) {
    options[n++] = fc->extra[i];
    required[n_required++] = fc->extra[i].name;
  }
  for (size_t i = 0; i < fc->n_optional && i < N_OPTIONAL_MAX; i++)
    options[n++] = fc->optional[i];
  command c = {.name = fc->name, .help = fc->help, .options = options, .n_options = n, .required = required};
  if (options_parse(&c, argc, argv, exit_code)) return 1;
  f->field_given = option_given(&c, field_flag) || option_given(&c, "--angle-deg");
  f->azimuth_given = option_given(&c, "--azimuth-deg");
  if (fc->field_unless && (!option_given(&c, fc->field_unless) || f->field_given))
    for (size_t i = 0; i < 2; i++)
      if (!option_given(&c, field_flags[i])) return *exit_code = cli_error(fc->name, "%s is required", field_flags[i]);
  char why[WHY_MAX];
  if (f->svg && check_writable(f->svg, why, sizeof why) != 0) return *exit_code = cli_error(fc->name, "--svg: %s", why);
  if ((*exit_code = model_open(fc->name, &f->model, m)) != 0) return 1;
  if ((*exit_code = model_check_field(fc->name, field_flag, f->field_mT, m)) != 0) {
    model_close(m);
    return 1;
  }
  f->field = f->field_mT / MT_PER_T;
  f->field_angle = radians(f->angle_deg);
  f->azimuth = radians(f->azimuth_deg);
  return 0;
}

void score_args_default(score_args *a)
{
  mscr_score_spec spec;
  mscr_score_spec_default(&spec);
  *a = (score_args){.b2_mT = spec.field2 * MT_PER_T, .angle_deg = degrees(spec.field_angle)};
}

int score_spec_from(const char *cmd, const score_args *a, const mscr_design *d, const mscr_params *p,
                    mscr_score_spec *spec)
{
  mscr_score_spec_default(spec);
  spec->field2 = a->b2_mT / MT_PER_T;
  spec->field_angle = radians(a->angle_deg);
  if (d) {
    spec->force_min = d->force_min;
    spec->force_max = d->force_max;
  }
  if (a->force_min > 0.0) spec->force_min = a->force_min;
  if (a->force_max > 0.0) spec->force_max = a->force_max;
  if (spec->field2 > p->max_field)
    return cli_error(cmd, "--b2-mT %g mT is above the maximum field %g mT", a->b2_mT, p->max_field * MT_PER_T);
  if (spec->force_min > spec->force_max)
    return cli_error(cmd, "the force band is empty: force min %g N is above force max %g N", spec->force_min,
                     spec->force_max);
  char why[WHY_MAX];
  if (mscr_score_spec_check(spec, p, why, sizeof why) != MSCR_OK) return cli_error(cmd, "%s", why);
  return 0;
}

int model_check_field(const char *cmd, const char *flag, double field_mT, const model *m)
{
  if (field_mT / MT_PER_T > m->params.max_field)
    return cli_error(cmd, "%s %g mT is above the maximum field %g mT (see --max-field-mT)", flag, field_mT,
                     m->params.max_field * MT_PER_T);
  return 0;
}

int advance_range_parse(const char *cmd, const char *text, const model_args *args, double range[2])
{
  if (args->advance_m)
    return cli_error(cmd, "give either --advance-m S (the range S,S) or --advance-range-m MIN,MAX, not both");
  if (parse_pair(text, range) != 0)
    return cli_error(cmd, "--advance-range-m must be two finite numbers MIN,MAX in m (got '%s')", text);
  if (range[0] < 0.0) return cli_error(cmd, "--advance-range-m must not be negative (got %s)", text);
  if (range[1] < range[0]) return cli_error(cmd, "--advance-range-m %s is inverted: MIN must not exceed MAX", text);
  return 0;
}

int model_check_map_work(const char *cmd, const mscr_workspace_map_spec *spec, size_t n_elements, const char *grid)
{
  char why[512];
  if (mscr_workspace_map_work_check(spec, n_elements, why, sizeof why) != MSCR_OK)
    return cli_error(cmd, "%s: %s: take a coarser grid or a shorter advance", grid, why);
  return 0;
}

int model_check_space_map_work(const char *cmd, const mscr_space_map_spec *spec, const mscr_rod *plain,
                               const char *grid)
{
  char why[512];
  if (mscr_space_map_work_check(spec, plain, why, sizeof why) != MSCR_OK)
    return cli_error(cmd, "%s: %s: take a coarser grid, fewer advances or a shorter range", grid, why);
  return 0;
}
