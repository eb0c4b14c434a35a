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

#endif /* TOOL_NAVIGATION_H */
