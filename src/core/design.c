#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mscr/mscr_design.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_score.h"
#include "why.h"

const double mscr_design_default_phi[MSCR_DESIGN_DEFAULT_VOXELS] = {0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1};

/* A design file is a dozen short lines; anything past this is not one (and reading /dev/zero must end). */
#define DESIGN_FILE_MAX_BYTES (1u << 20)
/* Room for one formatted number: sign, 17 digits, point, exponent, and the ".0" added for YAML 1.1 floats. */
#define NUMBER_TEXT_MAX 40

/* ---------------------------------------------------------------------------------------------------------------- */

mscr_design *mscr_design_alloc(size_t n_voxels)
{
  if (n_voxels == 0) return NULL;
  mscr_design *d = malloc(sizeof *d);
  if (!d) return NULL;
  d->phi = calloc(n_voxels, sizeof *d->phi);
  if (!d->phi) {
    free(d);
    return NULL;
  }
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
  return d;
}

mscr_design *mscr_design_alloc_default(void)
{
  mscr_design *d = mscr_design_alloc(MSCR_DESIGN_DEFAULT_VOXELS);
  if (d) memcpy(d->phi, mscr_design_default_phi, sizeof mscr_design_default_phi);
  return d;
}

void mscr_design_free(mscr_design *d)
{
  if (!d) return;
  free(d->phi);
  free(d);
}

static int positive(double x) { return isfinite(x) && x > 0.0; }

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
  if (!positive(d->max_field))
    return mscr_why(MSCR_EINVAL, why, why_size, "max_field must be positive and finite (got %g T)", d->max_field);
  if (!positive(d->force_min))
    return mscr_why(MSCR_EINVAL, why, why_size, "force_min must be positive and finite (got %g N)", d->force_min);
  if (!isfinite(d->force_max) || d->force_max < d->force_min)
    return mscr_why(MSCR_EINVAL, why, why_size, "force_max must be finite and at least force_min %g N (got %g N)",
                    d->force_min, d->force_max);
  return MSCR_OK;
}

/* ---------------------------------------------------------------------------------------------------------------- */

static int is_digit(char c) { return c >= '0' && c <= '9'; }
static int is_blank(char c) { return c == ' ' || c == '\t'; }

/* Parse exactly the n characters at s as a plain finite decimal number ([+-] digits [. digits] [e [+-] digits]).
 * strtod alone would also take "nan", "inf", hexadecimal and leading spaces. */
static int parse_decimal(const char *s, size_t n, double *out)
{
  char buf[NUMBER_TEXT_MAX * 2];
  if (n == 0 || n >= sizeof buf) return -1;
  memcpy(buf, s, n);
  buf[n] = '\0';
  size_t i = 0, digits = 0;
  if (buf[i] == '+' || buf[i] == '-') ++i;
  while (is_digit(buf[i])) ++i, ++digits;
  if (buf[i] == '.') {
    ++i;
    while (is_digit(buf[i])) ++i, ++digits;
  }
  if (digits == 0) return -1;
  if (buf[i] == 'e' || buf[i] == 'E') {
    size_t exp_digits = 0;
    ++i;
    if (buf[i] == '+' || buf[i] == '-') ++i;
    while (is_digit(buf[i])) ++i, ++exp_digits;
    if (exp_digits == 0) return -1;
  }
  if (buf[i] != '\0') return -1;
  char *end = NULL;
  double x = strtod(buf, &end);
  if (end != buf + n || !isfinite(x)) return -1;
  *out = x;
  return 0;
}

/* Parse exactly n characters as a decimal integer (digits only) that fits in size_t. */
static int parse_count(const char *s, size_t n, size_t *out)
{
  if (n == 0) return -1;
  size_t x = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!is_digit(s[i])) return -1;
    size_t d = (size_t)(s[i] - '0');
    if (x > (SIZE_MAX - d) / 10) return -1;
    x = 10 * x + d;
  }
  *out = x;
  return 0;
}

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
  if (l->n == l->cap) {
    size_t cap = l->cap ? 2 * l->cap : 16;
    double *p = realloc(l->x, cap * sizeof *p);
    if (!p) return -1;
    l->x = p;
    l->cap = cap;
  }
  l->x[l->n++] = x;
  return 0;
}

/* A comma-separated list of volume fractions; what names the list ("design", "set") and item its entries ("voxel",
 * "value") in the sentences. */
static mscr_status parse_list(const char *text, const char *what, const char *item_name, double **phi, size_t *n_voxels,
                              char *why, size_t why_size)
{
  if (!text) return mscr_why(MSCR_EINVAL, why, why_size, "no %s given", what);
  phi_list l = {NULL, 0, 0};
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
    if (parse_decimal(s, n, &x) != 0) {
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

typedef enum {
  KEY_DESIGN,
  KEY_LENGTH,
  KEY_DIAMETER,
  KEY_MATRIX_SHEAR_MODULUS,
  KEY_PARTICLE_MAGNETIZATION,
  KEY_ELEMENTS,
  KEY_MAX_FIELD,
  KEY_FORCE_MIN,
  KEY_FORCE_MAX,
  KEY_COUNT
} design_key;

static const char *const key_names[KEY_COUNT] = {
    "design", "length", "diameter", "matrix_shear_modulus", "particle_magnetization",
    "elements", "max_field", "force_min", "force_max"};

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

/* At most this many characters of a bad value are quoted back. */
#define QUOTE_MAX 40
#define QUOTE(n) ((int)((n) > QUOTE_MAX ? QUOTE_MAX : (n)))

static mscr_status read_phi_item(const reader *r, const char *s, size_t n, size_t index, phi_list *l)
{
  double x;
  trim(&s, &n);
  if (n == 0) return fail(r, MSCR_EFORMAT, "design item %zu is empty", index);
  if (parse_decimal(s, n, &x) != 0)
    return fail(r, MSCR_EFORMAT, "design item %zu ('%.*s') is not a finite decimal number", index, QUOTE(n), s);
  if (!mscr_material_phi_is_valid(x))
    return fail(r, MSCR_EINVAL, "design item %zu: phi = %.*s is not a valid volume fraction (%s)", index, QUOTE(n), s,
                phi_rule);
  if (phi_push(l, x) != 0) return fail(r, MSCR_ENOMEM, "out of memory");
  return MSCR_OK;
}

/* Read one scalar value of key k from [s, s + n) into d. */
static mscr_status read_scalar(const reader *r, design_key k, const char *s, size_t n, mscr_design *d)
{
  const char *name = key_names[k];
  if (n > 0 && (s[0] == '"' || s[0] == '\''))
    return fail(r, MSCR_EFORMAT, "%s: quoted values are text in YAML; write the number unquoted", name);
  if (n > 0 && s[0] == '[') return fail(r, MSCR_EFORMAT, "%s takes a number, not a list", name);
  if (k == KEY_ELEMENTS) {
    size_t e;
    if (parse_count(s, n, &e) != 0)
      return fail(r, MSCR_EFORMAT, "elements ('%.*s') is not a whole number", QUOTE(n), s);
    if (e == 0) return fail(r, MSCR_EINVAL, "elements must be at least 1");
    d->elements = e;
    return MSCR_OK;
  }
  double x;
  if (parse_decimal(s, n, &x) != 0)
    return fail(r, MSCR_EFORMAT, "%s ('%.*s') is not a finite decimal number", name, QUOTE(n), s);
  if (!(x > 0.0)) return fail(r, MSCR_EINVAL, "%s must be positive (got %.*s)", name, QUOTE(n), s);
  switch (k) {
  case KEY_LENGTH: d->material.length = x; break;
  case KEY_DIAMETER: d->material.diameter = x; break;
  case KEY_MATRIX_SHEAR_MODULUS: d->material.matrix_shear_modulus = x; break;
  case KEY_PARTICLE_MAGNETIZATION: d->material.particle_magnetization = x; break;
  case KEY_MAX_FIELD: d->max_field = x; break;
  case KEY_FORCE_MIN: d->force_min = x; break;
  case KEY_FORCE_MAX: d->force_max = x; break;
  default: break;
  }
  return MSCR_OK;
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
  FILE *f = fopen(path, "rb");
  if (!f) return mscr_why(MSCR_EIO, why, why_size, "cannot open '%s': %s", path, strerror(errno));
  char *buf = malloc(DESIGN_FILE_MAX_BYTES + 1);
  if (!buf) {
    fclose(f);
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory reading '%s'", path);
  }
  size_t n = fread(buf, 1, DESIGN_FILE_MAX_BYTES + 1, f);
  int error = ferror(f);
  int saved_errno = errno;
  fclose(f);
  if (error) {
    free(buf);
    return mscr_why(MSCR_EIO, why, why_size, "cannot read '%s': %s", path, strerror(saved_errno));
  }
  if (n > DESIGN_FILE_MAX_BYTES) {
    free(buf);
    return mscr_why(MSCR_EFORMAT, why, why_size, "'%s' is larger than %u bytes: not a design file", path,
                    DESIGN_FILE_MAX_BYTES);
  }
  if (memchr(buf, '\0', n)) {
    free(buf);
    return mscr_why(MSCR_EFORMAT, why, why_size, "'%s' contains NUL bytes: not a design file", path);
  }
  buf[n] = '\0';
  *text = buf;
  *size = n;
  return MSCR_OK;
}

static mscr_status parse_design_text(reader *r, char *text, mscr_design *d, phi_list *phi)
{
  int seen[KEY_COUNT] = {0};
  size_t key_line[KEY_COUNT] = {0};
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
    design_key k = KEY_COUNT;
    for (int j = 0; j < KEY_COUNT; ++j)
      if (strlen(key_names[j]) == kn && strncmp(key_names[j], content, kn) == 0) k = (design_key)j;
    if (k == KEY_COUNT)
      return fail(r, MSCR_EFORMAT,
                  "unknown key '%.*s' (known: design, length, diameter, matrix_shear_modulus, "
                  "particle_magnetization, elements, max_field, force_min, force_max)",
                  QUOTE(kn), content);
    if (seen[k]) return fail(r, MSCR_EFORMAT, "duplicate key '%s' (first on line %zu)", key_names[k], key_line[k]);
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
      if (vn == 0) return fail(r, MSCR_EFORMAT, "%s has no value", key_names[k]);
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
  if (!seen[KEY_DESIGN]) return fail(r, MSCR_EFORMAT, "missing required key 'design'");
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
  phi_list phi = {NULL, 0, 0};
  if (!d) {
    free(text);
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory reading '%s'", path);
  }
  reader r = {path, why, why_size, 0};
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

/* The shortest text that reads back to exactly x, written so that YAML 1.1 readers (the ROS parameter server's)
 * take it as a float: with a point in the mantissa ("1.0", "1.0e-05", never "1" or "1e-05"). */
static void format_yaml_float(char *buf, size_t size, double x)
{
  char tmp[NUMBER_TEXT_MAX - 8];
  int digits;
  for (digits = 1; digits < 17; ++digits) {
    snprintf(tmp, sizeof tmp, "%.*g", digits, x);
    if (strtod(tmp, NULL) == x) break;
  }
  snprintf(tmp, sizeof tmp, "%.*g", digits, x);
  /* %g writes 400000 as 4e+05; below 1e17 the plain decimal with the same digits reads better and back as well. */
  if (strchr(tmp, 'e') && fabs(x) >= 1e-5 && fabs(x) < 1e17) {
    char plain[NUMBER_TEXT_MAX - 8];
    int decimals = digits - 1 - (int)floor(log10(fabs(x)));
    snprintf(plain, sizeof plain, "%.*f", decimals > 0 ? decimals : 0, x);
    if (strtod(plain, NULL) == x) memcpy(tmp, plain, sizeof tmp);
  }
  if (strchr(tmp, '.')) {
    snprintf(buf, size, "%s", tmp);
    return;
  }
  char *e = strchr(tmp, 'e');
  if (e) {
    *e = '\0';
    snprintf(buf, size, "%s.0e%s", tmp, e + 1);
  } else {
    snprintf(buf, size, "%s.0", tmp);
  }
}

static int write_design(FILE *f, const mscr_design *d)
{
  char num[NUMBER_TEXT_MAX];
  fputs("# mscr_planner design file. SI units.\n", f);
  fputs("design: [", f);
  for (size_t v = 0; v < d->n_voxels; ++v) {
    format_yaml_float(num, sizeof num, d->phi[v]);
    fprintf(f, "%s%s", v ? ", " : "", num);
  }
  fputs("]   # particle volume fraction of each voxel, clamp first; 1 = rigid magnet\n", f);
  const struct {
    const char *key;
    double value;
    const char *comment;
  } rows[] = {
      {"length", d->material.length, "[m] length of the magnetic distal portion"},
      {"diameter", d->material.diameter, "[m] rod diameter"},
      {"matrix_shear_modulus", d->material.matrix_shear_modulus, "[Pa] shear modulus G0 of the polymer matrix"},
      {"particle_magnetization", d->material.particle_magnetization,
       "[A/m] remanent magnetisation M0 of the particles"},
  };
  for (size_t i = 0; i < sizeof rows / sizeof rows[0]; ++i) {
    format_yaml_float(num, sizeof num, rows[i].value);
    fprintf(f, "%s: %s   # %s\n", rows[i].key, num, rows[i].comment);
  }
  fprintf(f, "elements: %zu   # finite-difference elements K (a multiple of the voxel count)\n", d->elements);
  format_yaml_float(num, sizeof num, d->max_field);
  fprintf(f, "max_field: %s   # [T] largest field the navigation system may command\n", num);
  format_yaml_float(num, sizeof num, d->force_min);
  fprintf(f, "force_min: %s   # [N] lower edge of the clinical contact force band\n", num);
  format_yaml_float(num, sizeof num, d->force_max);
  fprintf(f, "force_max: %s   # [N] upper edge of the clinical contact force band\n", num);
  return ferror(f) ? -1 : 0;
}

mscr_status mscr_design_save(const char *path, const mscr_design *d, char *why, size_t why_size)
{
  if (!path || !*path) return mscr_why(MSCR_EINVAL, why, why_size, "no design file name given");
  mscr_status st = mscr_design_check(d, why, why_size);
  if (st != MSCR_OK) return st;

  size_t n = strlen(path);
  static const char suffix[] = ".tmpXXXXXX";
  char *tmp = malloc(n + sizeof suffix);
  if (!tmp) return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory writing '%s'", path);
  memcpy(tmp, path, n);
  memcpy(tmp + n, suffix, sizeof suffix);

  int fd = mkstemp(tmp);
  if (fd < 0) {
    st = mscr_why(MSCR_EIO, why, why_size, "cannot create a temporary file beside '%s': %s", path, strerror(errno));
    free(tmp);
    return st;
  }
  /* mkstemp makes the file private; a design file keeps the mode of the file it replaces, or is world-readable. */
  struct stat old;
  mode_t mode = (stat(path, &old) == 0) ? (old.st_mode & 07777) : 0644;
  FILE *f = fdopen(fd, "w");
  if (!f) {
    st = mscr_why(MSCR_EIO, why, why_size, "cannot write '%s': %s", tmp, strerror(errno));
    close(fd);
    unlink(tmp);
    free(tmp);
    return st;
  }
  int ok = fchmod(fd, mode) == 0;
  ok = ok && write_design(f, d) == 0;
  ok = ok && fflush(f) == 0;
  ok = ok && fsync(fd) == 0;
  int saved_errno = errno;
  if (fclose(f) != 0 && ok) {
    ok = 0;
    saved_errno = errno;
  }
  if (ok && rename(tmp, path) != 0) {
    ok = 0;
    saved_errno = errno;
  }
  if (!ok) {
    unlink(tmp);
    st = mscr_why(MSCR_EIO, why, why_size, "cannot write '%s': %s", path, strerror(saved_errno));
  }
  free(tmp);
  return st;
}
