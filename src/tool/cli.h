/* Helpers shared by the subcommands of the mscr tool: option tables, strict number parsing, the one-line error,
 * a small JSON writer, and loading a design into a rod with its solver parameters and workspace.
 *
 * Units: the command line speaks mT and degrees; everything handed to the library is SI. */
#ifndef MSCR_TOOL_CLI_H
#define MSCR_TOOL_CLI_H

#include <stddef.h>
#include <stdio.h>

#include "mscr/mscr_design.h"
#include "mscr/mscr_number.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_status.h"
#include "mscr/mscr_scratch.h"

/* Exit codes of every subcommand. */
#define MSCR_EXIT_OK 0          /* the answer was found and printed */
#define MSCR_EXIT_NO_SOLUTION 1 /* the problem has no solution; the answer (with its message) is still printed */
#define MSCR_EXIT_BAD_INPUT 2   /* a flag, value or file was wrong; one line on stderr says which */

/* Limits of the tool on values that the library would accept but that no navigation system or sensible run asks for:
 * a field of 1 T is far beyond a clinical magnetic navigation system (about 0.1 T), and K beyond 100000 elements
 * costs memory and time without changing any answer. */
#define MSCR_CLI_FIELD_LIMIT_MT 1000.0
#define MSCR_CLI_ELEMENTS_MAX 100000
/* A shaft more than ten times as stiff as steel (80 GPa), or thicker than 0.1 m, is no catheter's: the tool refuses it
 * (the library only asks for finite positive values, and a 1e100 m shaft overflows its stiffness). */
#define MSCR_CLI_SHAFT_MODULUS_MAX_PA 1e12
#define MSCR_CLI_SHAFT_DIAMETER_MAX_M 0.1
/* Field angles are accepted in [-360, 360] degrees. */
#define MSCR_CLI_ANGLE_LIMIT_DEG 360.0

#define MSCR_MT_PER_T 1000.0

/* ----------------------------------------------------------------------------------------------------------------
 * Errors
 * ---------------------------------------------------------------------------------------------------------------- */

/* Print `mscr <cmd>: <message>` as one line on stderr and return MSCR_EXIT_BAD_INPUT, so that a check reads
 * `return mscr_cli_error("shape", "--field-mT must be finite (got '%s')", text);`. Newlines in the message are
 * printed as spaces so that the error stays on one line. */
int mscr_cli_error(const char *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* ----------------------------------------------------------------------------------------------------------------
 * Strict number parsing, in the grammar of mscr_number.h: the whole text must be a finite decimal number; no trailing
 * garbage, no NaN, no inf, no hexadecimal, no empty text. Return 0 on success, -1 otherwise (with *out untouched).
 * Lists of volume fractions are parsed by the core's mscr_design_parse_phi and mscr_design_parse_phi_set.
 * ---------------------------------------------------------------------------------------------------------------- */

int mscr_cli_parse_double(const char *text, double *out);

/* A non-negative decimal integer (digits only) that fits in size_t. */
int mscr_cli_parse_size(const char *text, size_t *out);

/* Parse "x,y" (two finite numbers separated by one comma) into out[0], out[1]. */
int mscr_cli_parse_pair(const char *text, double out[2]);

/* Parse n_min to n_max (at most MSCR_CLI_LIST_MAX) finite numbers separated by single commas into out, their count
 * into *n. */
#define MSCR_CLI_LIST_MAX 16
int mscr_cli_parse_list(const char *text, double *out, size_t n_min, size_t n_max, size_t *n);

/* ----------------------------------------------------------------------------------------------------------------
 * Option tables
 * ---------------------------------------------------------------------------------------------------------------- */

typedef enum {
  MSCR_CLI_SWITCH, /* no value; *(int *)value = 1 when present */
  MSCR_CLI_NUMBER, /* *(double *)value; finite, and within [min, max] */
  MSCR_CLI_COUNT,  /* *(size_t *)value; a positive integer within [min, max] */
  MSCR_CLI_TEXT    /* *(const char **)value; points into argv; must not be empty */
} mscr_cli_kind;

typedef struct {
  const char *name;    /* with the dashes: "--field-mT" */
  mscr_cli_kind kind;
  void *value;         /* where the parsed value goes (see mscr_cli_kind) */
  double min, max;     /* inclusive range of a NUMBER or COUNT; ignored for the others */
  int given;           /* set to 1 by mscr_cli_parse when the flag was on the command line */
} mscr_cli_option;

typedef struct {
  const char *name;          /* the subcommand, for errors: "shape" */
  const char *help;          /* the whole text printed by --help (to stdout) */
  mscr_cli_option *options;  /* the flags it accepts */
  size_t n_options;
  const char **positional;   /* room for positional arguments, or NULL when it takes none */
  size_t max_positional;     /* capacity of positional */
  size_t n_positional;       /* set by mscr_cli_parse */
} mscr_cli_command;

/* Parse argv[0..argc) (the arguments after the subcommand's name) against c's option table. Both `--flag value` and
 * `--flag=value` are accepted; `--` ends the flags. `--help` or `-h` prints c->help and stops.
 * Returns 0 when the command should go on, or nonzero when it should stop and return *exit_code (0 after --help,
 * MSCR_EXIT_BAD_INPUT after an error already printed: unknown flag, missing value, flag given twice, a value that
 * does not parse or is out of range, an unexpected positional argument). */
int mscr_cli_parse(mscr_cli_command *c, int argc, char **argv, int *exit_code);

/* The option named name in c's table (NULL when absent): use it to ask `->given`. */
const mscr_cli_option *mscr_cli_option_find(const mscr_cli_command *c, const char *name);

/* Refuse a command line without each of the n flags in required (after mscr_cli_parse). An entry may carry a hint of
 * the value after a blank ("--target-m X,Y"), which the error repeats. Returns 0, or prints
 * `mscr <cmd>: <entry> is required` for the first flag missing and returns MSCR_EXIT_BAD_INPUT. */
int mscr_cli_require(const mscr_cli_command *c, const char *const *required, size_t n);

/* ----------------------------------------------------------------------------------------------------------------
 * JSON output: one object per call sequence, printed on one line, numbers with round-trip precision (non-finite
 * numbers become null).
 * ---------------------------------------------------------------------------------------------------------------- */

#define MSCR_JSON_MAX_DEPTH 8

typedef struct {
  FILE *out;
  int depth;
  int count[MSCR_JSON_MAX_DEPTH];   /* members written so far at each open level */
  char closer[MSCR_JSON_MAX_DEPTH]; /* the bracket that closes each open level */
} mscr_json;

/* Start an object on out: prints `{`. */
void mscr_json_begin(mscr_json *j, FILE *out);
/* Close every open level and end the line: prints `}` and a newline. */
void mscr_json_end(mscr_json *j);

void mscr_json_number(mscr_json *j, const char *key, double x);
void mscr_json_integer(mscr_json *j, const char *key, long long x);
void mscr_json_bool(mscr_json *j, const char *key, int b);
void mscr_json_string(mscr_json *j, const char *key, const char *s);
/* A list of n numbers. */
void mscr_json_numbers(mscr_json *j, const char *key, const double *x, size_t n);
/* A list of n points [x, y] from xy (x then y for each point). */
void mscr_json_points(mscr_json *j, const char *key, const double *xy, size_t n);
/* A list of n points [x, y, z] from xyz (x, y, z for each point). */
void mscr_json_points3(mscr_json *j, const char *key, const double *xyz, size_t n);

/* Lower-level: open a nested list or object under key (key NULL inside a list), add bare values inside a list,
 * and close the innermost level. */
void mscr_json_open_list(mscr_json *j, const char *key);
void mscr_json_open_object(mscr_json *j, const char *key);
void mscr_json_value_number(mscr_json *j, double x);
void mscr_json_close(mscr_json *j);

/* x as mscr_number_format writes it, and non-finite x as JSON's null. buf needs MSCR_NUMBER_TEXT_MAX bytes. */
void mscr_cli_format_double(char *buf, size_t size, double x);

/* ----------------------------------------------------------------------------------------------------------------
 * The model: a design, its solver parameters, its rod and a workspace
 * ---------------------------------------------------------------------------------------------------------------- */

/* The flags every solver subcommand shares. Put MSCR_CLI_MODEL_OPTIONS(&args) into a command's option table and hand
 * the same args to mscr_cli_model_open after parsing. */
typedef struct {
  const char *design;      /* --design 0.2,0,1,...  (volume fractions, clamp first); NULL when not given */
  const char *design_file; /* --design-file FILE.yaml; NULL when not given */
  size_t elements;         /* --elements K (overrides the design's K); 0 when not given */
  double max_field_mT;     /* --max-field-mT (overrides the design's max_field); 0 when not given */
  /* The shaft (overriding the design's): each text is read by mscr_cli_model_open, so that a value given as 0 is
   * told from one not given; NULL when not given. */
  const char *advance_m;               /* --advance-m S [m] */
  const char *shaft_shear_modulus_Pa;  /* --shaft-shear-modulus-Pa G [Pa] */
  const char *shaft_diameter_m;        /* --shaft-diameter-m D [m] */
  int shaft_rigid;                     /* --shaft-rigid: 1 when given */
} mscr_cli_model_args;

#define MSCR_CLI_MODEL_OPTIONS(args)                                                                   \
  {"--design", MSCR_CLI_TEXT, &(args)->design, 0, 0, 0},                                              \
  {"--design-file", MSCR_CLI_TEXT, &(args)->design_file, 0, 0, 0},                                    \
  {"--elements", MSCR_CLI_COUNT, &(args)->elements, 1, MSCR_CLI_ELEMENTS_MAX, 0},                     \
  {"--max-field-mT", MSCR_CLI_NUMBER, &(args)->max_field_mT, 1e-9, MSCR_CLI_FIELD_LIMIT_MT, 0},                  \
  {"--advance-m", MSCR_CLI_TEXT, &(args)->advance_m, 0, 0, 0},                                        \
  {"--shaft-shear-modulus-Pa", MSCR_CLI_TEXT, &(args)->shaft_shear_modulus_Pa, 0, 0, 0},              \
  {"--shaft-diameter-m", MSCR_CLI_TEXT, &(args)->shaft_diameter_m, 0, 0, 0},                          \
  {"--shaft-rigid", MSCR_CLI_SWITCH, &(args)->shaft_rigid, 0, 0, 0}

/* The help lines of those flags, to paste into a command's help text. */
#define MSCR_CLI_MODEL_HELP                                                                             \
  "  --design PHI,PHI,...   volume fraction of each voxel from the clamp: 0 to 0.4, or 1 for a rigid magnet\n" \
  "  --design-file FILE     a design file (YAML, see config/default.yaml) instead of --design\n"             \
  "  --elements K           finite-difference elements, a multiple of the voxel count (default: the design's, 100)\n" \
  "  --max-field-mT B       largest field the navigation system may command [mT] (default: the design's, 80)\n" \
  "  --advance-m S          advance of the catheter [m]: a shaft of length S between the clamp and the magnetic\n"  \
  "                         portion (default: the design's, 0)\n"                                                  \
  "  --shaft-shear-modulus-Pa G  shear modulus of the soft shaft [Pa] (default: the design's, the matrix's)\n"      \
  "  --shaft-diameter-m D   diameter of the soft shaft [m] (default: the design's, the rod's)\n"                    \
  "  --shaft-rigid          the shaft does not bend: advancing translates the magnetic portion along +x\n"

typedef struct {
  mscr_design *design;
  mscr_params params;         /* defaults, with elements and max_field from the design and the flags */
  mscr_rod *rod;
  mscr_scratch *workspace;
  mscr_state *state;          /* a scratch state of K elements */
  mscr_state *state2;         /* a second one (step 2) */
  double *centerline;         /* 3 mscr_space_centerline_points(rod) doubles for mscr_space_centerline */
} mscr_cli_model;

/* Build the model from the flags: exactly one of args->design or args->design_file is required (a flag that was
 * not given leaves its member NULL or 0). The rod is the design's, advanced by mscr_rod_advance on the design's shaft
 * (the flags overriding it) when the advance is positive or the shaft rigid, so that it has the magnetic portion's
 * K elements plus those of a soft shaft; the workspace, the states and the centreline are sized for all of them.
 * Returns 0, or prints the one-line error (naming the bad value) and returns MSCR_EXIT_BAD_INPUT, leaving m empty. */
int mscr_cli_model_open(const char *cmd, const mscr_cli_model_args *args, mscr_cli_model *m);

/* The rod of design d with the solver parameters p: mscr_rod_from_design, then mscr_rod_advance on the design's shaft
 * when its advance is positive or its shaft rigid. *rod is NULL on failure (statuses and sentences of those two). */
mscr_status mscr_cli_rod_build(const mscr_design *d, const mscr_params *p, mscr_rod **rod, char *why,
                               size_t why_size);

/* The flag --advance-range-m MIN,MAX [m] of reach and workspace, in text: two finite numbers, 0 <= MIN <= MAX, and
 * not together with --advance-m (which means the range S,S). Returns 0 with range[0] = MIN, range[1] = MAX, or
 * prints the one-line error and returns MSCR_EXIT_BAD_INPUT. */
int mscr_cli_advance_range(const char *cmd, const char *text, const mscr_cli_model_args *args, double range[2]);

/* What the core's answers in space take: the design's plain rod (mscr_rod_from_design, without the advance) into
 * *rod and the design's shaft (the flags overriding it) into *shaft, after checking that advancing the rod to
 * advance_max [m] is possible and within the tool's element limit. Returns 0 (free *rod with mscr_rod_free), or
 * prints the one-line error and returns MSCR_EXIT_BAD_INPUT with *rod NULL. */
int mscr_cli_space_rod(const char *cmd, const mscr_cli_model *m, double advance_max, mscr_rod **rod,
                       mscr_shaft *shaft);

/* Free everything in m; an empty or zeroed model is a no-op. */
void mscr_cli_model_close(mscr_cli_model *m);

/* Refuse a requested field above the model's maximum: returns 0, or prints
 * `mscr <cmd>: <flag> <value> mT is above the maximum field <max> mT` and returns MSCR_EXIT_BAD_INPUT. */
int mscr_cli_check_field(const char *cmd, const char *flag, double field_mT, const mscr_cli_model *m);

/* A command that solves at one field and may draw it: --field-mT, --angle-deg, --azimuth-deg, --svg, --json. Put
 * MSCR_CLI_FIELD_OPTIONS(&args) into its option table after the model's, then call mscr_cli_field_open. */
typedef struct {
  double field_mT, angle_deg, azimuth_deg; /* as given */
  const char *svg;                         /* --svg FILE, or NULL */
  int json;                                /* --json */
} mscr_cli_field_args;

#define MSCR_CLI_FIELD_OPTIONS(args)                                                                                 \
  {"--field-mT", MSCR_CLI_NUMBER, &(args)->field_mT, 0.0, MSCR_CLI_FIELD_LIMIT_MT, 0},                               \
      {"--angle-deg", MSCR_CLI_NUMBER, &(args)->angle_deg, -MSCR_CLI_ANGLE_LIMIT_DEG, MSCR_CLI_ANGLE_LIMIT_DEG, 0},  \
      MSCR_CLI_AZIMUTH_OPTION(&(args)->azimuth_deg), {"--svg", MSCR_CLI_TEXT, &(args)->svg, 0, 0, 0},              \
      {"--json", MSCR_CLI_SWITCH, &(args)->json, 0, 0, 0}

/* After mscr_cli_parse: require --field-mT and --angle-deg, check that --svg can be written, open the model and
 * check the field against its maximum. 0 with m open, or the exit code after one error line (m closed). */
int mscr_cli_field_open(const mscr_cli_command *c, const mscr_cli_model_args *margs, const mscr_cli_field_args *f,
                        mscr_cli_model *m);

/* The flag every command that takes a field adds: --azimuth-deg ALPHA, the azimuth of the bending plane about +x
 * from the x-y plane [deg] (default 0, the planar answer), within [-360, 360]. */
#define MSCR_CLI_AZIMUTH_OPTION(azimuth_deg)                                                           \
  {"--azimuth-deg", MSCR_CLI_NUMBER, (azimuth_deg), -MSCR_CLI_ANGLE_LIMIT_DEG, MSCR_CLI_ANGLE_LIMIT_DEG, 0}
#define MSCR_CLI_AZIMUTH_HELP                                                                           \
  "  --azimuth-deg ALPHA    azimuth of the bending plane about +x, from the x-y plane [deg] (default 0): the\n" \
  "                         field is B (cos PSI, sin PSI cos ALPHA, sin PSI sin ALPHA)\n"

/* Write the members shared by every answer that carries a shape, rotated into the bending plane of azimuth
 * alpha [rad]: tip_angle_deg, tip_x_m, tip_y_m, tip_z_m, stable_in_plane, stable_out_of_plane (null when not
 * computed), stable (both), azimuth_deg, advance_m and centerline (mscr_space_centerline_points(rod) points
 * [x, y, z] in m from the clamp). At alpha = 0 the x and y members are the planar state's, bit for bit. */
void mscr_cli_json_shape(mscr_json *j, mscr_cli_model *m, const mscr_state *state, double azimuth);

/* field_vector_mT: the field [T] at field_angle and azimuth [rad] as [x, y, z] in mT. */
void mscr_cli_json_field_vector(mscr_json *j, double field, double field_angle, double azimuth);

/* A verdict for people: "yes", "no" or "not computed" (stable_out_of_plane = -1). */
const char *mscr_cli_verdict(int verdict);

/* The exit code for a solver status: 0 for MSCR_OK, MSCR_EXIT_BAD_INPUT for MSCR_EINVAL and MSCR_EFIELD, and
 * MSCR_EXIT_NO_SOLUTION for the rest (no solution, or none found). */
int mscr_cli_exit_code(mscr_status status);

/* Degrees and radians; 180 degrees is exactly M_PI, so that the straight-rod case psi = pi is hit exactly. */
double mscr_cli_rad(double deg);
double mscr_cli_deg(double rad);

#endif /* MSCR_TOOL_CLI_H */
