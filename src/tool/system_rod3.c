#include "system_rod3.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Room for one reason sentence from the library. */
#define WHY_MAX 1024

int rod3_flags_check(const char *cmd, const plan_system_args *a, int uniform, const char *currents_text)
{
  if (a->system) return 0;
  if (uniform) return cli_error(cmd, "--uniform needs --system (without it the field is uniform)");
  if (currents_text) return cli_error(cmd, "--currents-A needs --system");
  return 0;
}

int rod3_currents(const char *cmd, const char *currents_text, const double b[3], const mscr_system *s,
                  const double clamp[3], const double rotation[9], double *currents)
{
  int code;
  if (currents_text) {
    if ((code = currents_parse(cmd, "--currents-A", currents_text, s, currents)) != 0) return code;
    return currents_check_limits(cmd, "--currents-A", s, currents);
  }
  double bs[3];
  for (int i = 0; i < 3; ++i)
    bs[i] = rotation[3 * i] * b[0] + rotation[3 * i + 1] * b[1] + rotation[3 * i + 2] * b[2];
  char why[WHY_MAX] = "";
  const mscr_status st = mscr_system_currents(s, clamp, bs, 0, currents, NULL, why, sizeof why);
  return st == MSCR_OK ? 0 : status_error(cmd, st, "the field at the clamp", why);
}

int rod3_field_at_clamp(const char *cmd, const mscr_field3_system *fs, double b[3], double g[9])
{
  const double origin[3] = {0.0, 0.0, 0.0};
  if (mscr_field3_system_eval((void *)fs, origin, b, g) == 0) return 0;
  return cli_error(cmd,
                   "the field of '%s' is undefined at the clamp (%g, %g, %g) m: a source of its calibration sits there",
                   mscr_system_name(fs->system), fs->clamp[0], fs->clamp[1], fs->clamp[2]);
}

int rod3_kit_open(const char *cmd, const mscr_rod *rod, rod3_kit *k)
{
  const size_t n = rod->n_elements, np = mscr_space_centerline_points(rod);
  k->work = mscr_rod3_work_alloc(n);
  k->state = mscr_state3_alloc(n, np);
  k->spare = mscr_state3_alloc(n, np);
  k->other = mscr_state3_alloc(n, np);
  if (k->work && k->state && k->spare && k->other) return 0;
  rod3_kit_close(k);
  return status_error(cmd, MSCR_ENOMEM, NULL, status_message(MSCR_ENOMEM));
}

void rod3_kit_close(rod3_kit *k)
{
  mscr_rod3_work_free(k->work);
  mscr_state3_free(k->state);
  mscr_state3_free(k->spare);
  mscr_state3_free(k->other);
  memset(k, 0, sizeof *k);
}

int rod3_step1(const char *cmd, const char *what, const mscr_rod *rod, const mscr_field3_system *fs,
               const mscr_params *p, rod3_kit *k, mscr_state3 *out, mscr_status *s)
{
  const mscr_field3 field = {.eval = mscr_field3_system_eval, .context = (void *)fs};
  char why[WHY_MAX] = "";
  *s = mscr_rod3_solve(rod, &field, NULL, NULL, p, k->work, out, why, sizeof why);
  if (status_exit_code(*s) == EXIT_BAD_INPUT)
    return cli_error(cmd, "the 3-D rod in the field of '%s' (%s): %s", mscr_system_name(fs->system), what,
                     why[0] ? why : status_message(*s));
  if (*s == MSCR_ENOMEM) return status_error(cmd, *s, NULL, status_message(*s));
  return 0;
}

void json_verdict3(json_writer *j, const char *key, int stable)
{
  if (stable < 0)
    json_number(j, key, NAN);
  else
    json_bool(j, key, stable);
}

double distance3(const double p[3], const double q[3])
{
  const double d[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
  return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

void json_mT3(json_writer *j, const char *key, const double v[3])
{
  const double mT[3] = {v[0] * MT_PER_T, v[1] * MT_PER_T, v[2] * MT_PER_T};
  json_numbers(j, key, mT, 3);
}
