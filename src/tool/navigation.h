/* The navigation system of the commands that take --system FILE [--limits FILE]: the system loaded with the one-line
 * error of a bad file, its points and currents on the command line, and the members every answer about it writes.
 *
 * Units: the command line speaks mT, mT/m, A and m; everything handed to the library is SI. */
#ifndef TOOL_NAVIGATION_H
#define TOOL_NAVIGATION_H

#include <stddef.h>

#include "json.h"
#include "mscr/mscr_system.h"

/* A point 10 m from the system's origin is in no navigation system's reach; the tool refuses it (the calibration's own
 * Workspace_Dimensions are a warning, not a refusal). A current of 1 MA is no coil's. */
#define POINT_LIMIT_M 10.0
#define CURRENT_LIMIT_A 1e6

/* The help lines of --system and --limits, to paste into a command's help text. */
#define SYSTEM_HELP                                                                                                    \
  "  --system FILE          the navigation system's calibration (the multipole format of ETH's mag_manip, YAML;\n"     \
  "                         config/systems/ holds two examples)\n"
#define LIMITS_HELP                                                                                                    \
  "  --limits FILE          its limits (YAML: max_currents [A] per coil, optionally max_power [W] with\n"              \
  "                         coil_resistances [ohm]); without it the currents are not bounded\n"

/* Load the calibration file and, when limits is not NULL, the limits file. Returns 0 with *out the system, or prints
 * `mscr <cmd>: <the file's error>` (one line that names the file and the key or line) and returns EXIT_BAD_INPUT with
 * *out NULL. */
int system_open(const char *cmd, const char *calibration, const char *limits, mscr_system **out);

/* The text of flag as a point X,Y,Z [m]: three finite numbers, each within +-POINT_LIMIT_M. 0, or the exit code after
 * one error line naming the flag. */
int point_parse(const char *cmd, const char *flag, const char *text, double p[3]);

/* The text of flag as a field BX,BY,BZ [mT] into b [T]: three finite numbers, each within +-FIELD_LIMIT_MT. 0, or the
 * exit code after one error line naming the flag. */
int field_vector_parse(const char *cmd, const char *flag, const char *text, double b[3]);

/* The text of flag as one current [A] per coil of s, in the order of its Coil_List, each finite and within
 * +-CURRENT_LIMIT_A. 0, or the exit code after one error line naming the flag (and, for a wrong count, the coils). */
int currents_parse(const char *cmd, const char *flag, const char *text, const mscr_system *s, double *currents);

/* Currents (one per coil of s) beyond s's limits: the first coil whose current is above its max_currents, or the power
 * sum R_k I_k^2 above max_power. 0 when they keep every limit, or prints one line naming flag, the coil and its limit
 * (or the power and its limit) and returns the exit code of MSCR_ECURRENT, the currents beyond the coils. */
int currents_check_limits(const char *cmd, const char *flag, const mscr_system *s, const double *currents);

/* The text of flag as the roll, pitch and yaw R,P,Y [deg] of a clamp: three finite numbers, each within
 * +-ANGLE_LIMIT_DEG, into rpy_deg and their rotation (mscr_rotation_rpy: about the fixed x, y and z axes in that
 * order) into rotation (row-major; it turns a vector of the clamp's frame into the system's). 0, or the exit code after
 * one error line naming the flag. */
int rpy_parse(const char *cmd, const char *flag, const char *text, double rpy_deg[3], double rotation[9]);

/* The sentence of a point outside the calibration's Workspace_Dimensions into buf, or "" when p is inside. Returns
 * 1 when p is outside. */
int workspace_warning(const mscr_system *s, const double p[3], char *buf, size_t size);

/* The members of the system every answer writes: system (its System_Name) and coil_names (in the order of the
 * currents). */
void json_system(json_writer *j, const mscr_system *s);

/* field_vector_mT ([x, y, z] of b [T]) and gradient_mT_per_m (the five rows dBx/dx, dBx/dy, dBx/dz, dBy/dy, dBy/dz
 * of g [T/m]). */
void json_field_and_gradient(json_writer *j, const double b[3], const double g[5]);

/* The same for people: "  field      (x, y, z) mT, |B| = ... mT" and "  gradient   [...] mT/m". */
void print_field_and_gradient(const double b[3], const double g[5]);

/* ----------------------------------------------------------------------------------------------------------------
 * Planning within a navigation system (reach, force, path, workspace): --system FILE [--limits FILE]
 * [--clamp-at-m X,Y,Z] [--clamp-rpy-deg R,P,Y]. The catheter's clamp sits at X,Y,Z in the system's frame with the
 * system's axes unless --clamp-rpy-deg (reach, force, path: system_rod3.h) turns them; the uniform model takes the
 * field there over the whole catheter, the 3-D rod of system_rod3.h the field along it.
 * ---------------------------------------------------------------------------------------------------------------- */

typedef struct {
  const char *system; /* --system FILE, or NULL */
  const char *limits; /* --limits FILE, or NULL */
  const char *clamp;  /* --clamp-at-m X,Y,Z, or NULL (the origin) */
  const char *rpy;    /* --clamp-rpy-deg R,P,Y, or NULL (the system's axes): only for the commands that take it
                         (system_rod3.h), which put its row into their table themselves */
} plan_system_args;

#define PLAN_SYSTEM_OPTIONS(args)                                                                                      \
  flag(FLAG_SYSTEM, &(args)->system), flag(FLAG_LIMITS, &(args)->limits), flag(FLAG_CLAMP_AT_M, &(args)->clamp)

#define PLAN_SYSTEM_HELP                                                                                               \
  SYSTEM_HELP LIMITS_HELP                                                                                              \
  "  --clamp-at-m X,Y,Z     where the catheter's clamp sits in the system's frame [m] (default 0,0,0; needs\n"       \
  "                         --system), the clamp's axes the system's. With --system the fields planned keep within\n" \
  "                         the coils' limits there (the largest feasible field along each direction, and at most\n"  \
  "                         the maximum field), and the answers carry the coil currents (system, coil_names,\n"       \
  "                         currents_A, clamp_at_m in JSON)\n"

typedef struct {
  mscr_system *system;     /* NULL without --system: the ideal system of max_field */
  mscr_field_limit *limit; /* the system's limit at the clamp, for directions of the clamp's frame; NULL without
                              --system */
  double clamp[3];         /* [m] */
  double rpy_deg[3];       /* [deg] the clamp's roll, pitch and yaw (zero without --clamp-rpy-deg) */
  double rotation[9];      /* their rotation: the clamp's frame into the system's (row-major; the identity) */
  int turned;              /* 1 when --clamp-rpy-deg was given */
  char warning[512];       /* the clamp outside the calibration's Workspace_Dimensions, or "" */
} plan_system;

/* Read the flags (--limits, --clamp-at-m and --clamp-rpy-deg need --system), load the system and freeze its limit at
 * the clamp's pose (mscr_field_limit_at_pose; with the system's axes the same as mscr_field_limit_at). 0 with ps
 * filled (system and limit NULL without --system), or the exit code after one error line (ps empty). */
int plan_system_open(const char *cmd, const plan_system_args *a, plan_system *ps);

/* Free everything in ps; an empty or zeroed one is a no-op. */
void plan_system_close(plan_system *ps);

/* The coil currents of the field b [T] (in the clamp's frame, turned into the system's by ps->rotation) at the clamp: 1
 * with currents written (N values), 0 when the backward model has none (currents NaN). Always 1 without a system (no
 * currents). */
int plan_system_currents(const plan_system *ps, const double b[3], double *currents);

/* The members an answer with the field b [T] writes with a system: system, coil_names, currents_A (null each when
 * the coils cannot make b), clamp_at_m, clamp_rpy_deg when --clamp-rpy-deg was given and, for a clamp outside the
 * calibration's workspace, system_warning. Nothing without a system. */
void json_plan_currents(json_writer *j, const plan_system *ps, const double b[3]);

/* The same for people: "  currents   coil_1 1.2 A, ... ('name' at the clamp (x, y, z) m)"; nothing without a
 * system. */
void print_plan_currents(const plan_system *ps, const double b[3]);

/* [mT] the largest field the planner may use along b's direction (mscr_field_cap in the system's frame), for the
 * answers beyond the coils; max_field [T] without a system. */
double plan_system_cap_mT(const plan_system *ps, double max_field, const double b[3]);

#endif /* TOOL_NAVIGATION_H */
