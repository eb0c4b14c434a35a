#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "alloc.h"
#include "grow.h"
#include "mscr/mscr_design.h"
#include "mscr/mscr_file.h"
#include "mscr/mscr_number.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_score.h"
#include "why.h"

const double mscr_design_default_phi[MSCR_DESIGN_DEFAULT_VOXELS] = {0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1};

/* A design file is a dozen short lines; anything past this is not one (and reading /dev/zero must end). */
#define DESIGN_FILE_MAX_BYTES (1u << 20)

/* ---------------------------------------------------------------------------------------------------------------- */

mscr_design *mscr_design_alloc(size_t n_voxels)
{
  if (n_voxels == 0) return NULL;
  void *phi;
  mscr_design *d = mscr_alloc_with_array(sizeof *d, n_voxels, sizeof *d->phi, &phi);
  if (!d) return NULL;
  d->phi = phi;
  d->n_voxels = n_voxels;
  mscr_material_default(&d->material);
  /* K and the field limit are the solvers' defaults, the force band the score's, so that they are stated once. */
  mscr_params p;
  mscr_params_default(&p);
  d->elements = p.elements;
  d->max_field = p.max_field;
  mscr_score_spec s;
  mscr_score_spec_default(&s);
  d->force_min = s.force_min;
  d->force_max = s.force_max;
  d->advance = 0.0;
  d->shaft_shear_modulus = 0.0;
  d->shaft_diameter = 0.0;
  d->shaft_rigid = 0;
  d->scheme = MSCR_DESIGN_SCHEME_BY_USE;
  return d;
}

mscr_design *mscr_design_alloc_default(void)
{
  mscr_design *d = mscr_design_alloc(MSCR_DESIGN_DEFAULT_VOXELS);
  if (d) memcpy(d->phi, mscr_design_default_phi, sizeof mscr_design_default_phi);
  return d;
}

mscr_scheme mscr_design_scheme(const mscr_design *d, mscr_scheme by_use)
{
  return d->scheme == MSCR_DESIGN_SCHEME_BY_USE ? by_use : (mscr_scheme)d->scheme;
}

void mscr_design_free(mscr_design *d)
{
  if (!d) return;
  free(d->phi);
  free(d);
}

static const char *phi_rule = "0 to 0.4, or 1 for a rigid magnet";

mscr_status mscr_design_check(const mscr_design *d, char *why, size_t why_size)
{
  if (!d) return mscr_why(MSCR_EINVAL, why, why_size, "no design given");
  if (d->n_voxels == 0 || !d->phi) return mscr_why(MSCR_EINVAL, why, why_size, "the design has no voxels");
  for (size_t v = 0; v < d->n_voxels; ++v)
    if (!mscr_material_phi_is_valid(d->phi[v]))
      return mscr_why(MSCR_EINVAL, why, why_size, "voxel %zu: phi = %g is not a valid volume fraction (%s)", v + 1,
                      d->phi[v], phi_rule);
  mscr_status s = mscr_material_check(&d->material, why, why_size);
  if (s != MSCR_OK) return s;
  if (d->elements == 0) return mscr_why(MSCR_EINVAL, why, why_size, "elements must be at least 1");
  if (d->elements % d->n_voxels != 0)
    return mscr_why(MSCR_EINVAL, why, why_size, "elements %zu is not a multiple of the voxel count %zu", d->elements,
                    d->n_voxels);
  if ((s = mscr_check_positive(d->max_field, "max_field", "T", why, why_size)) != MSCR_OK) return s;
  if ((s = mscr_check_positive(d->force_min, "force_min", "N", why, why_size)) != MSCR_OK) return s;
  if (!isfinite(d->force_max) || d->force_max < d->force_min)
    return mscr_why(MSCR_EINVAL, why, why_size, "force_max must be finite and at least force_min %g N (got %g N)",
                    d->force_min, d->force_max);
  /* 0 is the default of the shaft's modulus and diameter; anything else must be a valid value. */
  if (d->shaft_shear_modulus != 0.0 &&
      (s = mscr_check_positive(d->shaft_shear_modulus, "shaft_shear_modulus", "Pa", why, why_size)) != MSCR_OK)
    return s;
  if (d->shaft_diameter != 0.0 &&
      (s = mscr_check_positive(d->shaft_diameter, "shaft_diameter", "m", why, why_size)) != MSCR_OK)
    return s;
  if (d->shaft_rigid != 0 && d->shaft_rigid != 1)
    return mscr_why(MSCR_EINVAL, why, why_size, "shaft_rigid must be true or false (got %d)", d->shaft_rigid);
  if (d->scheme != MSCR_DESIGN_SCHEME_BY_USE && !mscr_scheme_name((mscr_scheme)d->scheme))
    return mscr_why(MSCR_EINVAL, why, why_size, "scheme must be paper or second-order (got %d)", d->scheme);
  mscr_shaft shaft;
  mscr_design_shaft(d, &shaft);
  s = mscr_shaft_check(&shaft, why, why_size);
  if (s != MSCR_OK) return s;
  const double advance_max = MSCR_ADVANCE_MAX_LENGTHS * d->material.length;
  if (!(isfinite(d->advance) && d->advance >= 0.0 && d->advance <= advance_max))
    return mscr_why(MSCR_EINVAL, why, why_size, "advance must be finite and in [0, %g] m (got %g m)", advance_max,
                    d->advance);
  return MSCR_OK;
}

void mscr_design_shaft(const mscr_design *d, mscr_shaft *shaft)
{
  mscr_shaft_default(shaft, &d->material);
  if (d->shaft_shear_modulus != 0.0) shaft->shear_modulus = d->shaft_shear_modulus;
  if (d->shaft_diameter != 0.0) shaft->diameter = d->shaft_diameter;
  shaft->rigid = d->shaft_rigid;
}

/* ---------------------------------------------------------------------------------------------------------------- */

static int is_blank(char c) { return c == ' ' || c == '\t'; }

/* Trim blanks around [*s, *s + *n). */
static void trim(const char **s, size_t *n)
{
  while (*n > 0 && is_blank(**s)) ++*s, --*n;
  while (*n > 0 && is_blank((*s)[*n - 1])) --*n;
}

/* A growing array of volume fractions. */
typedef struct {
  double *x;
  size_t n, cap;
} phi_list;

static int phi_push(phi_list *l, double x)
{
  double *p = mscr_grow(l->x, &l->cap, l->n + 1, sizeof *p, 16);
  if (!p) return -1;
  l->x = p;
  l->x[l->n++] = x;
  return 0;
}

/* A comma-separated list of volume fractions; what names the list ("design", "set") and item its entries ("voxel",
 * "value") in the sentences. */
static mscr_status parse_list(const char *text, const char *what, const char *item_name, double **phi, size_t *n_voxels,
                              char *why, size_t why_size)
{
  if (!text) return mscr_why(MSCR_EINVAL, why, why_size, "no %s given", what);
  phi_list l = {.x = NULL, .n = 0, .cap = 0};
  const char *p = text;
  size_t item = 0;
  for (;;) {
    const char *comma = strchr(p, ',');
    const char *s = p;
    size_t n = comma ? (size_t)(comma - p) : strlen(p);
    trim(&s, &n);
    ++item;
    double x;
    if (n == 0) {
      free(l.x);
      if (!comma && item == 1) return mscr_why(MSCR_EINVAL, why, why_size, "the %s is empty", what);
      return mscr_why(MSCR_EINVAL, why, why_size, "item %zu of the %s is empty", item, what);
    }
    if (mscr_number_parse_span(s, n, &x) != MSCR_OK) {
      free(l.x);
      return mscr_why(MSCR_EINVAL, why, why_size, "item %zu of the %s ('%.*s') is not a finite number", item, what,
                      (int)(n > 32 ? 32 : n), s);
    }
    if (!mscr_material_phi_is_valid(x)) {
      free(l.x);
      return mscr_why(MSCR_EINVAL, why, why_size, "%s %zu: phi = %.*s is not a valid volume fraction (%s)", item_name,
                      item, (int)(n > 32 ? 32 : n), s, phi_rule);
    }
    if (phi_push(&l, x) != 0) {
      free(l.x);
      return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory reading the %s", what);
    }
    if (!comma) break;
    p = comma + 1;
  }
  *phi = l.x;
  *n_voxels = l.n;
  return MSCR_OK;
}

mscr_status mscr_design_parse_phi(const char *text, double **phi, size_t *n_voxels, char *why, size_t why_size)
{
  return parse_list(text, "design", "voxel", phi, n_voxels, why, why_size);
}

mscr_status mscr_design_parse_phi_set(const char *text, double **values, size_t *n_values, char *why, size_t why_size)
{
  return parse_list(text, "set", "value", values, n_values, why, why_size);
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* The design file reader. It reads the subset of YAML that design files use and refuses everything else, so that a
 * file the node would read differently is never accepted here:
 *   - a flat mapping, one `key: value` per line, keys at column 0;
 *   - value a plain decimal number, or for `design` a one-line flow list `[a, b, ...]` or a block list
 *     (`design:` followed by `  - a` lines at one indentation);
 *   - `#` comments (at the start of a line or after a blank), blank lines, and `---` as the first line. */

const mscr_design_key mscr_design_keys[MSCR_DESIGN_KEYS] = {
    {"design", MSCR_DESIGN_KEY_PHI_LIST, "", "particle volume fraction of each voxel, clamp first; 1 = rigid magnet",
     1, 0},
    {"length", MSCR_DESIGN_KEY_NUMBER, "m", "length of the magnetic distal portion", 0, 0},
    {"diameter", MSCR_DESIGN_KEY_NUMBER, "m", "rod diameter", 0, 0},
    {"matrix_shear_modulus", MSCR_DESIGN_KEY_NUMBER, "Pa", "shear modulus G0 of the polymer matrix", 0, 0},
    {"particle_magnetization", MSCR_DESIGN_KEY_NUMBER, "A/m", "remanent magnetisation M0 of the particles", 0, 0},
    {"elements", MSCR_DESIGN_KEY_COUNT, "", "finite-difference elements K (a multiple of the voxel count)", 0, 0},
    {"max_field", MSCR_DESIGN_KEY_NUMBER, "T", "largest field the navigation system may command", 0, 0},
    {"force_min", MSCR_DESIGN_KEY_NUMBER, "N", "lower edge of the clinical contact force band", 0, 0},
    {"force_max", MSCR_DESIGN_KEY_NUMBER, "N", "upper edge of the clinical contact force band", 0, 0},
    {"advance", MSCR_DESIGN_KEY_LENGTH, "m", "shaft length beyond the clamp (0: the magnetic portion starts there)", 0,
     1},
    {"shaft_shear_modulus", MSCR_DESIGN_KEY_NUMBER, "Pa", "shear modulus of the soft shaft (default: the matrix's)", 0,
     1},
    {"shaft_diameter", MSCR_DESIGN_KEY_NUMBER, "m", "diameter of the soft shaft (default: the rod's)", 0, 1},
    {"shaft_rigid", MSCR_DESIGN_KEY_SWITCH, "", "true: the shaft does not bend and only moves the magnetic portion",
     0, 1},
    {"scheme", MSCR_DESIGN_KEY_SCHEME, "",
     "finite differences: paper or second-order (default: second-order to navigate, paper to design)", 0, 1},
};

/* The table's rows by name, in its order. */
enum { KEY_DESIGN, KEY_LENGTH, KEY_DIAMETER, KEY_MATRIX_SHEAR_MODULUS, KEY_PARTICLE_MAGNETIZATION, KEY_ELEMENTS,
       KEY_MAX_FIELD, KEY_FORCE_MIN, KEY_FORCE_MAX, KEY_ADVANCE, KEY_SHAFT_SHEAR_MODULUS, KEY_SHAFT_DIAMETER,
       KEY_SHAFT_RIGID, KEY_SCHEME };

const mscr_design_key *mscr_design_key_find(const char *name, size_t n)
{
  if (!name) return NULL;
  for (size_t k = 0; k < MSCR_DESIGN_KEYS; ++k)
    if (strlen(mscr_design_keys[k].name) == n && strncmp(mscr_design_keys[k].name, name, n) == 0)
      return &mscr_design_keys[k];
  return NULL;
}

/* Where each number and length key lives in a design; 0 for the phi list, the count, the switch and the scheme, which
 * are not doubles. */
static const size_t number_offset[MSCR_DESIGN_KEYS] = {
    [KEY_LENGTH] = offsetof(mscr_design, material.length),
    [KEY_DIAMETER] = offsetof(mscr_design, material.diameter),
    [KEY_MATRIX_SHEAR_MODULUS] = offsetof(mscr_design, material.matrix_shear_modulus),
    [KEY_PARTICLE_MAGNETIZATION] = offsetof(mscr_design, material.particle_magnetization),
    [KEY_MAX_FIELD] = offsetof(mscr_design, max_field),
    [KEY_FORCE_MIN] = offsetof(mscr_design, force_min),
    [KEY_FORCE_MAX] = offsetof(mscr_design, force_max),
    [KEY_ADVANCE] = offsetof(mscr_design, advance),
    [KEY_SHAFT_SHEAR_MODULUS] = offsetof(mscr_design, shaft_shear_modulus),
    [KEY_SHAFT_DIAMETER] = offsetof(mscr_design, shaft_diameter),
};

static double *number_member(mscr_design *d, size_t k) { return (double *)((char *)d + number_offset[k]); }
static double number_value(const mscr_design *d, size_t k)
{
  return *(const double *)((const char *)d + number_offset[k]);
}

/* The largest count that a double holds exactly. */
#define COUNT_EXACT_MAX 9007199254740992.0

/* Row k of the table for key, or a sentence. */
static mscr_status scalar_key(const char *key, size_t *k, char *why, size_t why_size)
{
  const mscr_design_key *row = key ? mscr_design_key_find(key, strlen(key)) : NULL;
  if (!row) return mscr_why(MSCR_EINVAL, why, why_size, "unknown design key '%s'", key ? key : "(none)");
  if (row->kind == MSCR_DESIGN_KEY_PHI_LIST)
    return mscr_why(MSCR_EINVAL, why, why_size, "%s is a list of volume fractions, not a number", row->name);
  *k = (size_t)(row - mscr_design_keys);
  return MSCR_OK;
}

mscr_status mscr_design_set_number(mscr_design *d, const char *key, double value, char *why, size_t why_size)
{
  if (!d) return mscr_why(MSCR_EINVAL, why, why_size, "no design given");
  size_t k = 0;
  mscr_status st = scalar_key(key, &k, why, why_size);
  if (st != MSCR_OK) return st;
  const char *name = mscr_design_keys[k].name;
  if (mscr_design_keys[k].kind == MSCR_DESIGN_KEY_SCHEME)
    return mscr_why(MSCR_EINVAL, why, why_size, "%s is paper or second-order, not a number (got %g)", name, value);
  if (mscr_design_keys[k].kind == MSCR_DESIGN_KEY_COUNT) {
    if (!(value >= 1.0)) return mscr_why(MSCR_EINVAL, why, why_size, "%s must be at least 1 (got %g)", name, value);
    if (value != floor(value) || value > COUNT_EXACT_MAX)
      return mscr_why(MSCR_EINVAL, why, why_size, "%s must be a whole number (got %g)", name, value);
    d->elements = (size_t)value;
    return MSCR_OK;
  }
  if (mscr_design_keys[k].kind == MSCR_DESIGN_KEY_SWITCH) {
    if (value != 0.0 && value != 1.0)
      return mscr_why(MSCR_EINVAL, why, why_size, "%s must be true (1) or false (0) (got %g)", name, value);
    d->shaft_rigid = value == 1.0;
    return MSCR_OK;
  }
  if (mscr_design_keys[k].kind == MSCR_DESIGN_KEY_LENGTH) {
    if (!isfinite(value) || value < 0.0)
      return mscr_why(MSCR_EINVAL, why, why_size, "%s must be finite and not negative (got %g)", name, value);
  } else if (!isfinite(value) || !(value > 0.0)) {
    return mscr_why(MSCR_EINVAL, why, why_size, "%s must be positive and finite (got %g)", name, value);
  }
  *number_member(d, k) = value;
  return MSCR_OK;
}

/* At most this many characters of a bad value are quoted back. */
#define QUOTE_MAX 40
#define QUOTE(n) ((int)((n) > QUOTE_MAX ? QUOTE_MAX : (n)))

mscr_status mscr_design_set_text(mscr_design *d, const char *key, const char *text, size_t n, char *why,
                                 size_t why_size)
{
  if (!d || !text) return mscr_why(MSCR_EINVAL, why, why_size, "no design or value given");
  size_t k = 0;
  mscr_status st = scalar_key(key, &k, why, why_size);
  if (st != MSCR_OK) return st;
  const char *name = mscr_design_keys[k].name;
  if (mscr_design_keys[k].kind == MSCR_DESIGN_KEY_SCHEME) {
    mscr_scheme scheme;
    if (mscr_scheme_parse(text, n, &scheme, NULL, 0) != MSCR_OK)
      return mscr_why(MSCR_EFORMAT, why, why_size, "%s ('%.*s') must be paper or second-order", name, QUOTE(n), text);
    d->scheme = (int)scheme;
    return MSCR_OK;
  }
  if (mscr_design_keys[k].kind == MSCR_DESIGN_KEY_COUNT) {
    size_t e;
    if (mscr_number_parse_count_span(text, n, &e) != MSCR_OK)
      return mscr_why(MSCR_EFORMAT, why, why_size, "%s ('%.*s') is not a whole number", name, QUOTE(n), text);
    if (e == 0) return mscr_why(MSCR_EINVAL, why, why_size, "%s must be at least 1", name);
    d->elements = e;
    return MSCR_OK;
  }
  if (mscr_design_keys[k].kind == MSCR_DESIGN_KEY_SWITCH) {
    /* YAML 1.1 has more spellings of a boolean (yes, on, True ...); only these two are read the same everywhere. */
    if (n == 4 && strncmp(text, "true", 4) == 0)
      d->shaft_rigid = 1;
    else if (n == 5 && strncmp(text, "false", 5) == 0)
      d->shaft_rigid = 0;
    else
      return mscr_why(MSCR_EFORMAT, why, why_size, "%s ('%.*s') must be true or false", name, QUOTE(n), text);
    return MSCR_OK;
  }
  double x;
  if (mscr_number_parse_span(text, n, &x) != MSCR_OK)
    return mscr_why(MSCR_EFORMAT, why, why_size, "%s ('%.*s') is not a finite decimal number", name, QUOTE(n), text);
  if (mscr_design_keys[k].kind == MSCR_DESIGN_KEY_LENGTH) {
    if (x < 0.0)
      return mscr_why(MSCR_EINVAL, why, why_size, "%s must not be negative (got %.*s)", name, QUOTE(n), text);
  } else if (!(x > 0.0)) {
    return mscr_why(MSCR_EINVAL, why, why_size, "%s must be positive (got %.*s)", name, QUOTE(n), text);
  }
  *number_member(d, k) = x;
  return MSCR_OK;
}

typedef struct {
  const char *path;
  char *why;
  size_t why_size;
  size_t line;
} reader;

static mscr_status fail(const reader *r, mscr_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Write `path:line: <reason>` into why and return status. */
static mscr_status fail(const reader *r, mscr_status status, const char *fmt, ...)
{
  if (r->why && r->why_size > 0) {
    char reason[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(reason, sizeof reason, fmt, ap);
    va_end(ap);
    if (r->line > 0)
      snprintf(r->why, r->why_size, "%s:%zu: %s", r->path, r->line, reason);
    else
      snprintf(r->why, r->why_size, "%s: %s", r->path, reason);
  }
  return status;
}

static mscr_status read_phi_item(const reader *r, const char *s, size_t n, size_t index, phi_list *l)
{
  double x;
  trim(&s, &n);
  if (n == 0) return fail(r, MSCR_EFORMAT, "design item %zu is empty", index);
  if (mscr_number_parse_span(s, n, &x) != MSCR_OK)
    return fail(r, MSCR_EFORMAT, "design item %zu ('%.*s') is not a finite decimal number", index, QUOTE(n), s);
  if (!mscr_material_phi_is_valid(x))
    return fail(r, MSCR_EINVAL, "design item %zu: phi = %.*s is not a valid volume fraction (%s)", index, QUOTE(n), s,
                phi_rule);
  if (phi_push(l, x) != 0) return fail(r, MSCR_ENOMEM, "out of memory");
  return MSCR_OK;
}

/* Read one scalar value of key k from [s, s + n) into d. */
static mscr_status read_scalar(const reader *r, size_t k, const char *s, size_t n, mscr_design *d)
{
  const char *name = mscr_design_keys[k].name;
  if (n > 0 && (s[0] == '"' || s[0] == '\''))
    return fail(r, MSCR_EFORMAT, "%s: quoted values are text in YAML; write the number unquoted", name);
  if (n > 0 && s[0] == '[') return fail(r, MSCR_EFORMAT, "%s takes a number, not a list", name);
  char reason[256];
  const mscr_status st = mscr_design_set_text(d, name, s, n, reason, sizeof reason);
  return st == MSCR_OK ? MSCR_OK : fail(r, st, "%s", reason);
}

/* Read a one-line flow list "[a, b, ...]" (s[0] == '['). */
static mscr_status read_flow_list(const reader *r, const char *s, size_t n, phi_list *l)
{
  if (s[n - 1] != ']') return fail(r, MSCR_EFORMAT, "design: the list must close with ']' on the same line");
  const char *p = s + 1, *end = s + n - 1;
  const char *inner = p;
  size_t inner_n = (size_t)(end - p);
  trim(&inner, &inner_n);
  if (inner_n == 0) return fail(r, MSCR_EINVAL, "design is an empty list");
  size_t index = 0;
  while (p <= end) {
    const char *comma = memchr(p, ',', (size_t)(end - p));
    const char *stop = comma ? comma : end;
    mscr_status st = read_phi_item(r, p, (size_t)(stop - p), ++index, l);
    if (st != MSCR_OK) return st;
    if (!comma) break;
    p = comma + 1;
  }
  return MSCR_OK;
}

static mscr_status read_file(const char *path, char **text, size_t *size, char *why, size_t why_size)
{
  mscr_status st = mscr_file_read_text(path, DESIGN_FILE_MAX_BYTES, "design file", text, size, why, why_size);
  if (st == MSCR_OK && memchr(*text, '\0', *size)) {
    free(*text);
    *text = NULL;
    return mscr_why(MSCR_EFORMAT, why, why_size, "'%s' contains NUL bytes: not a design file", path);
  }
  return st;
}

static mscr_status parse_design_text(reader *r, char *text, mscr_design *d, phi_list *phi)
{
  int seen[MSCR_DESIGN_KEYS] = {0};
  size_t key_line[MSCR_DESIGN_KEYS] = {0};
  int in_block = 0;           /* reading `  - x` items of design */
  size_t block_indent = 0;    /* their indentation, fixed by the first item */
  int any_content = 0;
  size_t index = 0;

  char *line = text;
  r->line = 0;
  while (line && *line) {
    char *next = strchr(line, '\n');
    if (next) *next++ = '\0';
    r->line++;
    size_t n = strlen(line);
    if (n > 0 && line[n - 1] == '\r') line[--n] = '\0';
    /* A comment starts at a '#' that begins the line or follows a blank. */
    for (size_t i = 0; i < n; ++i)
      if (line[i] == '#' && (i == 0 || is_blank(line[i - 1]))) {
        line[i] = '\0';
        n = i;
        break;
      }
    while (n > 0 && is_blank(line[n - 1])) line[--n] = '\0';
    size_t indent = 0;
    while (indent < n && line[indent] == ' ') ++indent;
    if (indent == n) {
      line = next;
      continue;
    }
    if (line[indent] == '\t') return fail(r, MSCR_EFORMAT, "tabs are not allowed in YAML indentation");
    const char *content = line + indent;
    size_t cn = n - indent;

    if (content[0] == '-' && (cn == 1 || is_blank(content[1]))) {
      if (!in_block) return fail(r, MSCR_EFORMAT, "a list item '-' outside the design list");
      if (index == 0)
        block_indent = indent;
      else if (indent != block_indent)
        return fail(r, MSCR_EFORMAT, "design list items must all have the same indentation");
      mscr_status st = read_phi_item(r, content + 1, cn - 1, ++index, phi);
      if (st != MSCR_OK) return st;
      any_content = 1;
      line = next;
      continue;
    }
    if (in_block) {
      if (index == 0) {
        r->line = key_line[KEY_DESIGN];
        return fail(r, MSCR_EFORMAT, "design has no value");
      }
      in_block = 0;
    }
    if (indent > 0) return fail(r, MSCR_EFORMAT, "unexpected indentation: keys start at the first column");
    if (!any_content && strcmp(content, "---") == 0) {
      any_content = 1;
      line = next;
      continue;
    }
    any_content = 1;

    size_t kn = 0;
    while (kn < cn && content[kn] != ':' && !is_blank(content[kn])) ++kn;
    if (kn == cn || content[kn] != ':' || kn == 0)
      return fail(r, MSCR_EFORMAT, "expected 'key: value' (got '%.*s')", QUOTE(cn), content);
    if (kn + 1 < cn && !is_blank(content[kn + 1]))
      return fail(r, MSCR_EFORMAT, "expected a blank after '%.*s:'", QUOTE(kn), content);
    const mscr_design_key *row = mscr_design_key_find(content, kn);
    if (!row) {
      char known[512];
      size_t used = 0;
      for (size_t j = 0; j < MSCR_DESIGN_KEYS && used < sizeof known; ++j)
        used += (size_t)snprintf(known + used, sizeof known - used, "%s%s", j ? ", " : "", mscr_design_keys[j].name);
      return fail(r, MSCR_EFORMAT, "unknown key '%.*s' (known: %s)", QUOTE(kn), content, known);
    }
    const size_t k = (size_t)(row - mscr_design_keys);
    if (seen[k]) return fail(r, MSCR_EFORMAT, "duplicate key '%s' (first on line %zu)", row->name, key_line[k]);
    seen[k] = 1;
    key_line[k] = r->line;

    const char *value = content + kn + 1;
    size_t vn = cn - kn - 1;
    trim(&value, &vn);
    if (k == KEY_DESIGN) {
      if (vn == 0) {
        in_block = 1;
        index = 0;
      } else if (value[0] == '[') {
        mscr_status st = read_flow_list(r, value, vn, phi);
        if (st != MSCR_OK) return st;
      } else {
        return fail(r, MSCR_EFORMAT, "design must be a list of volume fractions, like [0.2, 0, 1]");
      }
    } else {
      if (vn == 0) return fail(r, MSCR_EFORMAT, "%s has no value", row->name);
      mscr_status st = read_scalar(r, k, value, vn, d);
      if (st != MSCR_OK) return st;
    }
    line = next;
  }
  if (in_block && index == 0) {
    r->line = key_line[KEY_DESIGN];
    return fail(r, MSCR_EFORMAT, "design has no value");
  }
  r->line = 0;
  for (size_t k = 0; k < MSCR_DESIGN_KEYS; ++k)
    if (mscr_design_keys[k].required && !seen[k])
      return fail(r, MSCR_EFORMAT, "missing required key '%s'", mscr_design_keys[k].name);
  return MSCR_OK;
}

mscr_status mscr_design_load(const char *path, mscr_design **design, char *why, size_t why_size)
{
  if (!design) return mscr_why(MSCR_EINVAL, why, why_size, "no place for the design given");
  *design = NULL;
  if (!path || !*path) return mscr_why(MSCR_EINVAL, why, why_size, "no design file name given");

  char *text = NULL;
  size_t size = 0;
  mscr_status st = read_file(path, &text, &size, why, why_size);
  if (st != MSCR_OK) return st;

  /* The values are read into a one-voxel design and moved into the final one once the voxel count is known. */
  mscr_design *d = mscr_design_alloc(1);
  phi_list phi = {.x = NULL, .n = 0, .cap = 0};
  if (!d) {
    free(text);
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory reading '%s'", path);
  }
  reader r = {.path = path, .why = why, .why_size = why_size, .line = 0};
  st = parse_design_text(&r, text, d, &phi);
  free(text);
  if (st == MSCR_OK) {
    free(d->phi);
    d->phi = phi.x;
    d->n_voxels = phi.n;
    phi.x = NULL;
    char reason[512];
    st = mscr_design_check(d, reason, sizeof reason);
    if (st != MSCR_OK) fail(&r, st, "%s", reason);
  }
  free(phi.x);
  if (st != MSCR_OK) {
    mscr_design_free(d);
    return st;
  }
  *design = d;
  return MSCR_OK;
}

/* ---------------------------------------------------------------------------------------------------------------- */

/* Every key of the table with its comment; numbers with round-trip precision, floats as YAML 1.1 floats. */
static int write_design(FILE *f, const mscr_design *d)
{
  char num[MSCR_NUMBER_TEXT_MAX];
  fputs("# mscr_planner design file. SI units.\n", f);
  for (size_t k = 0; k < MSCR_DESIGN_KEYS; ++k) {
    const mscr_design_key *row = &mscr_design_keys[k];
    if (row->optional && (row->kind == MSCR_DESIGN_KEY_SWITCH   ? d->shaft_rigid == 0
                          : row->kind == MSCR_DESIGN_KEY_SCHEME ? d->scheme == MSCR_DESIGN_SCHEME_BY_USE
                                                                : number_value(d, k) == 0.0))
      continue;
    fprintf(f, "%s: ", row->name);
    switch (row->kind) {
    case MSCR_DESIGN_KEY_PHI_LIST:
      fputc('[', f);
      for (size_t v = 0; v < d->n_voxels; ++v) {
        mscr_number_format_yaml(num, sizeof num, d->phi[v]);
        fprintf(f, "%s%s", v ? ", " : "", num);
      }
      fputc(']', f);
      break;
    case MSCR_DESIGN_KEY_COUNT: fprintf(f, "%zu", d->elements); break;
    case MSCR_DESIGN_KEY_SWITCH: fputs(d->shaft_rigid ? "true" : "false", f); break;
    case MSCR_DESIGN_KEY_SCHEME: fputs(mscr_scheme_name((mscr_scheme)d->scheme), f); break;
    case MSCR_DESIGN_KEY_LENGTH:
    case MSCR_DESIGN_KEY_NUMBER:
      mscr_number_format_yaml(num, sizeof num, number_value(d, k));
      fputs(num, f);
      break;
    }
    if (*row->unit)
      fprintf(f, "   # [%s] %s\n", row->unit, row->description);
    else
      fprintf(f, "   # %s\n", row->description);
  }
  return ferror(f) ? -1 : 0;
}

mscr_status mscr_design_save(const char *path, const mscr_design *d, char *why, size_t why_size)
{
  if (!path || !*path) return mscr_why(MSCR_EINVAL, why, why_size, "no design file name given");
  mscr_status st = mscr_design_check(d, why, why_size);
  if (st != MSCR_OK) return st;
  mscr_file_atomic f;
  st = mscr_file_atomic_open(&f, path, why, why_size);
  if (st != MSCR_OK) return st;
  if (write_design(f.out, d) != 0) {
    mscr_file_atomic_abort(&f);
    return mscr_why(MSCR_EIO, why, why_size, "cannot write '%s'", path);
  }
  return mscr_file_atomic_commit(&f, why, why_size);
}
