#include "options.h"

#include <stdio.h>
#include <string.h>

#include "error.h"
#include "mscr/mscr_number.h"

static int is_digit(char c) { return c >= '0' && c <= '9'; }

int parse_number(const char *text, double *out) { return mscr_number_parse(text, out) == MSCR_OK ? 0 : -1; }

int parse_count(const char *text, size_t *out) { return mscr_number_parse_count(text, out) == MSCR_OK ? 0 : -1; }

int parse_numbers(const char *text, double *out, size_t n_max, size_t *n)
{
  if (!text) return -1;
  size_t k = 0;
  for (const char *start = text;; k++) {
    const char *comma = strchr(start, ',');
    const size_t len = comma ? (size_t)(comma - start) : strlen(start);
    if (k == n_max || mscr_number_parse_span(start, len, &out[k]) != MSCR_OK) return -1;
    if (!comma) break;
    start = comma + 1;
  }
  *n = k + 1;
  return 0;
}

size_t list_items(const char *text)
{
  size_t n = 1;
  for (const char *p = text; *p; ++p)
    n += *p == ',';
  return n;
}

int parse_list(const char *text, double *out, size_t n_min, size_t n_max, size_t *n)
{
  double x[LIST_MAX];
  size_t k;
  if (parse_numbers(text, x, n_max < LIST_MAX ? n_max : LIST_MAX, &k) != 0 || k < n_min) return -1;
  memcpy(out, x, k * sizeof *x);
  *n = k;
  return 0;
}

int parse_pair(const char *text, double out[2])
{
  size_t n;
  return parse_list(text, out, 2, 2, &n);
}

/* ---------------------------------------------------------------------------------------------------------------- */

/* The row named by the first name_len characters of name, or NULL. */
static option *find_option(const command *c, const char *name, size_t name_len)
{
  for (size_t k = 0; k < c->n_options; ++k) {
    const char *o = c->options[k].name;
    if (strlen(o) == name_len && strncmp(o, name, name_len) == 0) return &c->options[k];
  }
  return NULL;
}

int option_given(const command *c, const char *name)
{
  const option *o = find_option(c, name, strlen(name));
  return o && o->given;
}

/* The first flag of c->required that was not given: its error line, or 0. */
static int require(const command *c)
{
  for (const char *const *required = c->required; required && *required; ++required) {
    const option *o = find_option(c, *required, strcspn(*required, " "));
    if (!o || !o->given) return cli_error(c->name, "%s is required", *required);
  }
  return 0;
}

static int set_value(command *c, option *o, const char *value)
{
  switch (o->kind) {
  case SWITCH:
    *(int *)o->value = 1;
    return 0;
  case NUMBER: {
    double x;
    if (parse_number(value, &x) != 0)
      return cli_error(c->name, "%s must be a finite decimal number (got '%s')", o->name, value);
    if (x < o->min || x > o->max) {
      if (x < 0.0 && o->min >= 0.0) return cli_error(c->name, "%s must not be negative (got %s)", o->name, value);
      return cli_error(c->name, "%s %s is out of range (allowed: %g to %g)", o->name, value, o->min, o->max);
    }
    *(double *)o->value = x;
    return 0;
  }
  case POSITIVE: {
    double x;
    if (parse_number(value, &x) != 0)
      return cli_error(c->name, "%s must be a finite decimal number (got '%s')", o->name, value);
    if (!(x > 0.0)) return cli_error(c->name, "%s must be positive (got %s)", o->name, value);
    if (x > o->max) return cli_error(c->name, "%s %s is above the tool's limit %g", o->name, value, o->max);
    *(double *)o->value = x;
    return 0;
  }
  case COUNT: {
    size_t n;
    if (parse_count(value, &n) != 0)
      return cli_error(c->name, "%s must be a positive whole number (got '%s')", o->name, value);
    if ((double)n < o->min || (double)n > o->max)
      return cli_error(c->name, "%s %s is out of range (allowed: %g to %g)", o->name, value, o->min, o->max);
    *(size_t *)o->value = n;
    return 0;
  }
  case TEXT:
    if (!*value) return cli_error(c->name, "%s needs a value, got an empty one", o->name);
    *(const char **)o->value = value;
    return 0;
  }
  return cli_error(c->name, "%s has an unknown kind", o->name);
}

int options_parse(command *c, int argc, char **argv, int *exit_code)
{
  int flags_done = 0;
  for (size_t k = 0; k < c->n_options; ++k)
    c->options[k].given = 0;

  for (int i = 0; i < argc; ++i) {
    const char *arg = argv[i];
    if (!flags_done && strcmp(arg, "--") == 0) {
      flags_done = 1;
      continue;
    }
    if (!flags_done && (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0)) {
      for (const char *const *piece = c->help; *piece; ++piece)
        fputs(*piece, stdout);
      *exit_code = EXIT_OK;
      return 1;
    }
    /* A lone "-" and negative numbers are values, not flags; no command takes an argument that is not a flag's. */
    if (flags_done || arg[0] != '-' || arg[1] == '\0' || is_digit(arg[1]) || arg[1] == '.') {
      *exit_code = cli_error(c->name, "unexpected argument '%s' (see mscr %s --help)", arg, c->name);
      return 1;
    }
    const char *eq = strchr(arg, '=');
    size_t name_len = eq ? (size_t)(eq - arg) : strlen(arg);
    option *o = find_option(c, arg, name_len);
    if (!o) {
      *exit_code = cli_error(c->name, "unknown flag '%.*s' (see mscr %s --help)", (int)name_len, arg, c->name);
      return 1;
    }
    if (o->given) {
      *exit_code = cli_error(c->name, "%s is given twice", o->name);
      return 1;
    }
    const char *value = NULL;
    if (o->kind == SWITCH) {
      if (eq) {
        *exit_code = cli_error(c->name, "%s takes no value (got '%s')", o->name, eq + 1);
        return 1;
      }
    } else if (eq) {
      value = eq + 1;
    } else {
      /* The next word is the value unless it is another flag: `--field-mT --json` lacks a value. */
      if (i + 1 >= argc || (argv[i + 1][0] == '-' && argv[i + 1][1] == '-')) {
        *exit_code = cli_error(c->name, "%s needs a value", o->name);
        return 1;
      }
      value = argv[++i];
    }
    if (set_value(c, o, value) != 0) {
      *exit_code = EXIT_BAD_INPUT;
      return 1;
    }
    o->given = 1;
  }
  const int code = require(c);
  if (code) *exit_code = code;
  return code != 0;
}
