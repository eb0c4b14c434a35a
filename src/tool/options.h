/* The tool's option tables and its strict number parsing. */
#ifndef TOOL_OPTIONS_H
#define TOOL_OPTIONS_H

#include <stddef.h>

/* ----------------------------------------------------------------------------------------------------------------
 * Strict number parsing, in the grammar of mscr_number.h: the whole text must be a finite decimal number; no trailing
 * garbage, no NaN, no inf, no hexadecimal, no empty text. Return 0 on success, -1 otherwise (with *out untouched).
 * Lists of volume fractions are parsed by the core's mscr_design_parse_phi and mscr_design_parse_phi_set.
 * ---------------------------------------------------------------------------------------------------------------- */

int parse_number(const char *text, double *out);

/* A non-negative decimal integer (digits only) that fits in size_t. */
int parse_count(const char *text, size_t *out);

/* Parse "x,y" (two finite numbers separated by one comma) into out[0], out[1]. */
int parse_pair(const char *text, double out[2]);

/* Parse n_min to n_max (at most LIST_MAX) finite numbers separated by single commas into out, their count
 * into *n. */
#define LIST_MAX 16
int parse_list(const char *text, double *out, size_t n_min, size_t n_max, size_t *n);

/* The same without the bound LIST_MAX: at most n_max numbers straight into out (which has room for n_max; on failure
 * its first items may have been written), their count into *n. */
int parse_numbers(const char *text, double *out, size_t n_max, size_t *n);

/* The items of a comma-separated list: one more than its commas. */
size_t list_items(const char *text);

/* ----------------------------------------------------------------------------------------------------------------
 * Option tables
 * ---------------------------------------------------------------------------------------------------------------- */

typedef enum {
  SWITCH,   /* no value; *(int *)value = 1 when present */
  NUMBER,   /* *(double *)value; finite, and within [min, max] */
  POSITIVE, /* *(double *)value; finite, above 0 and at most max (min is not read) */
  COUNT,    /* *(size_t *)value; a whole number within [min, max] */
  TEXT      /* *(const char **)value; points into argv; must not be empty */
} option_kind;

/* One row of a command's table, built by field name: {.name = "--field-mT", .kind = NUMBER, .value = &field_mT,
 * .min = 0.0, .max = FIELD_LIMIT_MT}. A flag that several commands take has one row, in flags.h. */
typedef struct {
  const char *name; /* with the dashes: "--field-mT" */
  option_kind kind;
  void *value;     /* where the parsed value goes (see option_kind) */
  double min, max; /* inclusive range of a NUMBER or COUNT, the largest POSITIVE; ignored for the others */
  int given;       /* set to 1 by options_parse when the flag was on the command line */
} option;

/* A subcommand's command line: {.name = "plot", .help = plot_help, .options = options,
 * .n_options = N_OPTIONS(options), .required = REQUIRED("--out DIR")}. */
typedef struct {
  const char *name;        /* the subcommand, for errors: "shape" */
  const char *const *help; /* the text printed by --help (to stdout): its pieces one after the other, NULL last */
  option *options;         /* the flags it accepts */
  size_t n_options;
  const char *const *required; /* the flags it cannot do without, NULL last (or NULL for none); an entry may carry a
                                  hint of the value after a blank ("--target-m X,Y"), which the error repeats */
} command;

/* A list of required flags for command.required. */
#define REQUIRED(...) ((const char *const[]){__VA_ARGS__, NULL})

#define N_OPTIONS(table) (sizeof(table) / sizeof(table)[0])

/* Parse argv[0..argc) (the arguments after the subcommand's name) against c's option table. Both `--flag value` and
 * `--flag=value` are accepted; `--` ends the flags. `--help` or `-h` prints c->help and stops.
 * Returns 0 when the command should go on, or nonzero when it should stop and return *exit_code (0 after --help,
 * EXIT_BAD_INPUT after an error already printed: unknown flag, missing value, flag given twice, a value that
 * does not parse or is out of range, an argument that is no flag, or a flag of c->required missing: the first is
 * named, `mscr <cmd>: <entry> is required`). */
int options_parse(command *c, int argc, char **argv, int *exit_code);

/* Whether the flag named name was on the command line (after options_parse); 0 for a name not in c's table. */
int option_given(const command *c, const char *name);

#endif /* TOOL_OPTIONS_H */
