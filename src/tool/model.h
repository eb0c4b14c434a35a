/* The model of the tool's solver commands: a design, its solver parameters, its rod and a workspace, built from the
 * shared flags; the members every answer with a shape writes; units.
 *
 * Units: the command line speaks mT and degrees; everything handed to the library is SI. */
#ifndef TOOL_MODEL_H
#define TOOL_MODEL_H

#include <stddef.h>

#include "error.h"
#include "flags.h"
#include "json.h"
#include "mscr/mscr_catheter.h"
#include "mscr/mscr_design.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_score.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_status.h"
#include "mscr/mscr_workspace_map.h"
#include "options.h"

/* A shaft more than ten times as stiff as steel (80 GPa), or thicker than 0.1 m, is no catheter's: the tool refuses it
 * (the library only asks for finite positive values, and a 1e100 m shaft overflows its stiffness). */
#define SHAFT_MODULUS_MAX_PA 1e12
#define SHAFT_DIAMETER_MAX_M 0.1

#define MT_PER_T 1000.0

/* ----------------------------------------------------------------------------------------------------------------
 * The model: a design, its solver parameters, its rod and a workspace
 * ---------------------------------------------------------------------------------------------------------------- */

/* The flags every solver subcommand shares. Put MODEL_OPTIONS(&args) into a command's option table and hand
 * the same args to model_open after parsing. */
typedef struct {
  const char *design;      /* --design 0.2,0,1,...  (volume fractions, clamp first); NULL when not given */
  const char *design_file; /* --design-file FILE.yaml; NULL when not given */
  size_t elements;         /* --elements K (overrides the design's K); 0 when not given */
  const char *scheme;      /* --scheme paper|second-order (overrides the design's); NULL when not given */
  double max_field_mT;     /* --max-field-mT (overrides the design's max_field); 0 when not given */
  /* The shaft (overriding the design's): each text is read by model_open, so that a value given as 0 is
   * told from one not given; NULL when not given. */
  const char *advance_m;              /* --advance-m S [m] */
  const char *shaft_shear_modulus_Pa; /* --shaft-shear-modulus-Pa G [Pa] */
  const char *shaft_diameter_m;       /* --shaft-diameter-m D [m] */
  int shaft_rigid;                    /* --shaft-rigid: 1 when given */
  /* Set by the command, not a flag: the longest advance it will move the kit to [m] (0: the design's), and the flag
   * that asked for it, which a refusal names. */
  double advance_max;
  const char *advance_max_flag;
  /* Set by the command, not a flag: 1 for the paper's objective (score, plot), whose scheme is MSCR_SCHEME_DESIGN
   * unless the flag or the design names one; 0 for the navigation answers, MSCR_SCHEME_NAVIGATION. */
  int design_use;
} model_args;

#define MODEL_OPTIONS(args)                                                                                            \
  flag(FLAG_DESIGN, &(args)->design), flag(FLAG_DESIGN_FILE, &(args)->design_file),                                    \
      flag(FLAG_ELEMENTS, &(args)->elements), flag(FLAG_SCHEME, &(args)->scheme),                                      \
      flag(FLAG_MAX_FIELD_MT, &(args)->max_field_mT),                                                                  \
      flag(FLAG_ADVANCE_M, &(args)->advance_m), flag(FLAG_SHAFT_SHEAR_MODULUS_PA, &(args)->shaft_shear_modulus_Pa),    \
      flag(FLAG_SHAFT_DIAMETER_M, &(args)->shaft_diameter_m), flag(FLAG_SHAFT_RIGID, &(args)->shaft_rigid)

/* The help line of --scheme, for every command that solves. */
#define SCHEME_HELP                                                                                                    \
  "  --scheme S             finite differences: second-order (default to navigate: shape, contact, equilibria,\n"     \
  "                         reach, force, path, workspace) or paper (default to design: score, plot, design,\n"       \
  "                         certify); the design file's key scheme overrides the default, this flag both\n"

/* --scheme's text into *scheme: 0, or prints the one-line error and returns EXIT_BAD_INPUT. */
int scheme_parse(const char *cmd, const char *text, mscr_scheme *scheme);

/* The help lines of those flags, to paste into a command's help text. */
#define MODEL_HELP                                                                                                     \
  "  --design PHI,PHI,...   volume fraction of each voxel from the clamp: 0 to 0.4, or 1 for a rigid magnet\n"         \
  "  --design-file FILE     a design file (YAML, see config/default.yaml) instead of --design\n"                       \
  "  --elements K           finite-difference elements, a multiple of the voxel count (default: the design's, 100)\n"  \
  SCHEME_HELP                                                                                                          \
  "  --max-field-mT B       largest field the navigation system may command [mT] (default: the design's, 80)\n"        \
  "  --advance-m S          advance of the catheter [m]: a shaft of length S between the clamp and the magnetic\n"     \
  "                         portion (default: the design's, 0);\n" BOUND_ELEMENTS_HELP                                 \
  "  --shaft-shear-modulus-Pa G  shear modulus of the soft shaft [Pa] (default: the design's, the matrix's)\n"         \
  "  --shaft-diameter-m D   diameter of the soft shaft [m] (default: the design's, the rod's)\n"                       \
  "  --shaft-rigid          the shaft does not bend: advancing translates the magnetic portion along +x\n"

typedef struct {
  mscr_design *design;
  mscr_params params; /* defaults, with elements, scheme and max_field from the design and the flags */
  mscr_rod *plain;    /* the design's rod without its advance, which the answers in space take */
  mscr_shaft shaft;   /* the design's shaft, the flags overriding it */
  mscr_catheter *kit; /* the rod at the design's advance (kit->rod) with the solvers' scratch and states, for every
                         advance up to the command's longest */
  double *centerline; /* room for mscr_space_centerline of the kit's longest rod */
} model;

/* Build the model from the flags: exactly one of args->design or args->design_file is required (a flag that was
 * not given leaves its member NULL or 0). The kit holds the design's rod on the design's shaft (the flags overriding
 * it) at the design's advance, so that it has the magnetic portion's K elements plus those of a soft shaft, and takes
 * every advance up to args->advance_max. An advance beyond the core's bounds (MSCR_ELEMENTS_MAX elements, say) is
 * refused with the flag that asked for it, before anything is solved.
 * Returns 0, or prints the one-line error (naming the bad value) and returns EXIT_BAD_INPUT, leaving m empty. */
int model_open(const char *cmd, const model_args *args, model *m);

/* The rod of design d with the solver parameters p: mscr_rod_from_design, then mscr_rod_advance on the design's shaft
 * when its advance is positive or its shaft rigid. *rod is NULL on failure (statuses and sentences of those two). */
mscr_status rod_build(const mscr_design *d, const mscr_params *p, mscr_rod **rod, char *why, size_t why_size);

/* The flag --advance-range-m MIN,MAX [m] of reach and workspace, in text: two finite numbers, 0 <= MIN <= MAX, and
 * not together with --advance-m (which means the range S,S). Returns 0 with range[0] = MIN, range[1] = MAX, or
 * prints the one-line error and returns EXIT_BAD_INPUT. */
int advance_range_parse(const char *cmd, const char *text, const model_args *args, double range[2]);

/* Refuse a map whose work on a rod of n_elements elements (mscr_workspace_map_work: elements x grid samples) is above
 * the core's bound MSCR_WORKSPACE_MAP_WORK_MAX, before anything is computed: returns 0, or prints one line that names
 * the grid flags (grid, e.g. "--field-step-mT 1 x --angle-step-deg 1"), the elements, the work and the bound and
 * returns EXIT_BAD_INPUT. */
int model_check_map_work(const char *cmd, const mscr_workspace_map_spec *spec, size_t n_elements, const char *grid);

/* The same for a map in space (mscr_space_map_work_check: its longest rod's map, and the sum over its advances) of
 * the spec checked by mscr_space_map_spec_check. */
int model_check_space_map_work(const char *cmd, const mscr_space_map_spec *spec, const mscr_rod *plain,
                               const char *grid);

/* Free everything in m; an empty or zeroed model is a no-op. */
void model_close(model *m);

/* Refuse a requested field above the model's maximum: returns 0, or prints
 * `mscr <cmd>: <flag> <value> mT is above the maximum field <max> mT` and returns EXIT_BAD_INPUT. */
int model_check_field(const char *cmd, const char *flag, double field_mT, const model *m);

/* The flags of a command that solves from one field (shape, equilibria, contact, force): the model's, the field's
 * strength and direction, --json and, for a command that draws, --svg. */
typedef struct {
  model_args model;
  double field_mT, angle_deg, azimuth_deg; /* as given */
  const char *svg;                         /* --svg FILE, or NULL */
  int json;                                /* --json */
  double field, field_angle, azimuth;      /* [T], [rad], [rad]: the same in SI, set by field_command_open */
  /* Set by field_command_open: 1 when the field's flag or --angle-deg was given (then both were), 1 when
   * --azimuth-deg was. */
  int field_given, azimuth_given;
} field_args;

/* Such a command, by field name: {.name = "contact", .help = contact_help, .field = FLAG_B1_MT, .extra = &b2_row,
 * .n_extra = 1}. */
typedef struct {
  const char *name;
  const char *const *help;
  shared_flag field;   /* the field's flag: FLAG_FIELD_MT, or FLAG_B1_MT for the steps from a step-1 field */
  int draws;           /* takes --svg FILE */
  const option *extra; /* n_extra more flags, each required (--b2-mT, --force-N) */
  size_t n_extra;
  const option *optional; /* n_optional more flags, none required (the navigation system's of force) */
  size_t n_optional;
  /* NULL, or one of the optional flags: when it is given and neither the field's flag nor --angle-deg is, those two
   * are not required (shape's --system, which may take the field from the coils' currents instead; the command
   * then reads field_args.field_given). */
  const char *field_unless;
} field_command;

/* Parse argv against the flags of fc, require the field, --angle-deg (unless fc->field_unless is given) and the extra
 * flags, check that --svg can be
 * written, open the model and check the field against its maximum. 0 with m open, or nonzero when the command stops
 * with *exit_code (0 after --help, else after one error line; m closed). */
int field_command_open(const field_command *fc, int argc, char **argv, field_args *f, model *m, int *exit_code);

/* The score's flags (score, plot, design, certify): B2, its direction and the force band. Put SCORE_OPTIONS(&args)
 * into the option table after score_args_default. */
typedef struct {
  double b2_mT, angle_deg;     /* default: the score's, 80 mT at 180 deg */
  double force_min, force_max; /* [N] 0 when not given: the design's band, or the score's default without one */
} score_args;

void score_args_default(score_args *a);

#define SCORE_OPTIONS(args)                                                                                            \
  flag(FLAG_B2_MT, &(args)->b2_mT), flag(FLAG_ANGLE_DEG, &(args)->angle_deg),                                          \
      flag(FLAG_FORCE_MIN_N, &(args)->force_min), flag(FLAG_FORCE_MAX_N, &(args)->force_max)

/* The score's spec of the flags a into *spec, the band of design d where not given (d NULL: the default band), checked
 * against the solver parameters p: B2 at most p->max_field, a band that is not empty, mscr_score_spec_check.
 * 0, or the exit code after one error line. */
int score_spec_from(const char *cmd, const score_args *a, const mscr_design *d, const mscr_params *p,
                    mscr_score_spec *spec);

/* The help of --azimuth-deg ALPHA (flag(FLAG_AZIMUTH_DEG, ...)), which every command that takes a field adds: the
 * azimuth of the bending plane about +x from the x-y plane [deg] (default 0, the planar answer). */
#define AZIMUTH_HELP                                                                                                   \
  "  --azimuth-deg ALPHA    azimuth of the bending plane about +x, from the x-y plane [deg] (default 0): the\n"        \
  "                         field is B (cos PSI, sin PSI cos ALPHA, sin PSI sin ALPHA)\n"

/* Write the members shared by every answer that carries a shape, rotated into the bending plane of azimuth
 * alpha [rad]: tip_angle_deg, tip_x_m, tip_y_m, tip_z_m, stable_in_plane, stable_out_of_plane (null when not
 * computed), stable (both), azimuth_deg, advance_m and centerline (mscr_space_centerline_points(rod) points
 * [x, y, z] in m from the clamp). At alpha = 0 the x and y members are the planar state's, bit for bit. */
void json_shape(json_writer *j, model *m, const mscr_state *state, double azimuth);

/* field_vector_mT: the field [T] at field_angle and azimuth [rad] as [x, y, z] in mT. */
void json_field_vector(json_writer *j, double field, double field_angle, double azimuth);

/* A design's volume fractions for people: "[0.2, 0, 1]" on stdout. */
void print_phi(const double *phi, size_t n);

/* A verdict for people: "yes", "no" or "not computed" (stable_out_of_plane = -1). */
const char *verdict(int v);

/* Degrees and radians; 180 degrees is exactly M_PI, so that the straight-rod case psi = pi is hit exactly. */
double radians(double deg);
double degrees(double rad);

#endif /* TOOL_MODEL_H */
