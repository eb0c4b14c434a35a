/* The 3-D rod in a navigation system's field for the commands that plan with a system (reach, force, path; shape's
 * pieces too): the flags --clamp-rpy-deg and --uniform, the currents of the command line or of a field at the clamp,
 * the field there, and the 3-D step-1 state of currents (mscr_rod3.h).
 *
 * With --system these commands answer with the 3-D rod in the field the coils make along it (the model "rod3");
 * --uniform gives the uniform-field answer for the field at the clamp (the model without the rod's extent), as they
 * answered before the 3-D rod. */
#ifndef TOOL_SYSTEM_ROD3_H
#define TOOL_SYSTEM_ROD3_H

#include "model.h"
#include "mscr/mscr_currents.h"
#include "mscr/mscr_rod3.h"
#include "mscr/mscr_space.h"
#include "navigation.h"

/* The rows of --clamp-rpy-deg (into the plan_system_args' rpy) and --uniform, for a command's table beside
 * PLAN_SYSTEM_OPTIONS. */
#define ROD3_OPTIONS(plan_args, uniform) flag(FLAG_CLAMP_RPY_DEG, &(plan_args)->rpy), flag(FLAG_UNIFORM, (uniform))

#define ROD3_HELP                                                                                                      \
  "  --clamp-rpy-deg R,P,Y  with --system: the clamp's roll, pitch and yaw [deg] about the system's fixed x, y and\n"  \
  "                         z axes (default 0,0,0: the catheter leaves the clamp along the system's +x); targets,\n"   \
  "                         fields and forces are in the clamp's frame\n"                                              \
  "  --uniform              with --system: the uniform-field model of the field at the clamp, as without the 3-D\n"    \
  "                         rod (for comparison); without it the answer is the 3-D rod's in the coils' field\n"

/* Refuse --uniform (and text, the command's --currents-A, when not NULL) without --system: 0, or the exit code after
 * one error line. --limits, --clamp-at-m and --clamp-rpy-deg are plan_system_open's to refuse. */
int rod3_flags_check(const char *cmd, const plan_system_args *a, int uniform, const char *currents_text);

/* The currents [A] of an answer into currents: the text of --currents-A (when not NULL) parsed and within the limits
 * (mscr_system_check_currents), or the backward model's for the field b [T] at the clamp of the clamp's frame, turned
 * into the system's by rotation. 0, or the exit code after one error line (the current limits' status for currents
 * beyond them). */
int rod3_currents(const char *cmd, const char *currents_text, const double b[3], const mscr_system *s,
                  const double clamp[3], const double rotation[9], double *currents);

/* The field b [T] and gradient g [T/m] (9, g[3 r + c] = dB_r/dx_c) of fs at the clamp, in the clamp's frame: 0, or the
 * exit code after one error line when the field is undefined there. */
int rod3_field_at_clamp(const char *cmd, const mscr_field3_system *fs, double b[3], double g[9]);

/* The work of the 3-D solves of one rod: the solvers' memory and three states. */
typedef struct {
  mscr_rod3_work *work;
  mscr_state3 *state, *spare, *other;
} rod3_kit;

/* For rod: 0, or the exit code after one error line (out of memory). */
int rod3_kit_open(const char *cmd, const mscr_rod *rod, rod3_kit *k);
void rod3_kit_close(rod3_kit *k);

/* The 3-D step-1 state of fs (the rod ramped from straight, as a rising field takes it) into out, its status in *s:
 * 0 (with MSCR_OK, or a failed continuation whose last equilibrium is in out), or the exit code after one error line
 * (bad input, the field undefined on the rod, out of memory). what names the field in the line. */
int rod3_step1(const char *cmd, const char *what, const mscr_rod *rod, const mscr_field3_system *fs,
               const mscr_params *p, rod3_kit *k, mscr_state3 *out, mscr_status *s);

/* The 3-D verdict in JSON: a bool, or null when not computed. */
void json_verdict3(json_writer *j, const char *key, int stable);

/* The distance of two points [m]. */
double distance3(const double p[3], const double q[3]);

/* v [T] in mT under key. */
void json_mT3(json_writer *j, const char *key, const double v[3]);

#endif /* TOOL_SYSTEM_ROD3_H */
