#include "navigation.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "mscr/mscr_reach.h"
#include "mscr/mscr_rod3.h"
#include "mscr/mscr_space.h"

#include "error.h"
#include "flags.h"
#include "model.h"
#include "options.h"

/* Room for one reason sentence from the library. */
#define WHY_MAX 1024

int system_open(const char *cmd, const char *calibration, const char *limits, mscr_system **out)
{
  char why[WHY_MAX] = "";
  *out = NULL;
  if (mscr_system_load(calibration, limits, out, why, sizeof why) != MSCR_OK) {
    mscr_system_free(*out);
    *out = NULL;
    return cli_error(cmd, "%s", why[0] ? why : "the navigation system could not be loaded");
  }
  return 0;
}

/* Exactly three finite numbers within +-limit. */
static int triple_parse(const char *cmd, const char *flag, const char *text, const char *names, double limit,
                        const char *unit, double out[3])
{
  double x[3];
  size_t n;
  if (parse_list(text, x, 3, 3, &n) != 0)
    return cli_error(cmd, "%s must be three finite decimal numbers %s [%s] (got '%s')", flag, names, unit, text);
  for (int k = 0; k < 3; ++k)
    if (fabs(x[k]) > limit)
      return cli_error(cmd, "%s %s is out of range (allowed: each of %s within -%g to %g %s)", flag, text, names,
                       limit, limit, unit);
  out[0] = x[0];
  out[1] = x[1];
  out[2] = x[2];
  return 0;
}

int point_parse(const char *cmd, const char *flag, const char *text, double p[3])
{
  return triple_parse(cmd, flag, text, "X,Y,Z", POINT_LIMIT_M, "m", p);
}

int field_vector_parse(const char *cmd, const char *flag, const char *text, double b[3])
{
  double mT[3] = {0.0, 0.0, 0.0};
  const int code = triple_parse(cmd, flag, text, "X,Y,Z", FIELD_LIMIT_MT, "mT", mT);
  if (code) return code;
  for (int k = 0; k < 3; ++k)
    b[k] = mT[k] / MT_PER_T;
  return 0;
}

int currents_parse(const char *cmd, const char *flag, const char *text, const mscr_system *s, double *currents)
{
  const size_t n = mscr_system_coil_count(s);
  const size_t given = list_items(text);
  if (given != n) {
    char coils[256] = "";
    size_t used = 0;
    for (size_t k = 0; k < n && used < sizeof coils; ++k) {
      const int w = snprintf(coils + used, sizeof coils - used, "%s%s", k ? ", " : "", mscr_system_coil_name(s, k));
      if (w < 0) break;
      used += (size_t)w;
    }
    return cli_error(cmd, "%s has %zu value%s but '%s' has %zu coil%s (%s): give one current [A] per coil", flag,
                     given, given == 1 ? "" : "s", mscr_system_name(s), n, n == 1 ? "" : "s", coils);
  }
  size_t parsed;
  if (parse_numbers(text, currents, n, &parsed) != 0 || parsed != n)
    return cli_error(cmd, "%s must be %zu finite decimal numbers [A] separated by commas (got '%s')", flag, n, text);
  for (size_t k = 0; k < n; ++k)
    if (fabs(currents[k]) > CURRENT_LIMIT_A)
      return cli_error(cmd, "%s: the current %g A of %s is above the tool's limit %g A", flag, currents[k],
                       mscr_system_coil_name(s, k), CURRENT_LIMIT_A);
  return 0;
}

int currents_check_limits(const char *cmd, const char *flag, const mscr_system *s, const double *currents)
{
  char why[WHY_MAX] = "", line[WHY_MAX + 64];
  const mscr_status st = mscr_system_check_currents(s, currents, why, sizeof why);
  if (st == MSCR_OK) return 0;
  snprintf(line, sizeof line, "%s: %s", flag, why);
  return st == MSCR_ECURRENT ? status_error(cmd, st, NULL, line) : cli_error(cmd, "%s", line);
}

int rpy_parse(const char *cmd, const char *flag, const char *text, double rpy_deg[3], double rotation[9])
{
  const int code = triple_parse(cmd, flag, text, "R,P,Y", ANGLE_LIMIT_DEG, "deg", rpy_deg);
  if (code) return code;
  mscr_rotation_rpy(radians(rpy_deg[0]), radians(rpy_deg[1]), radians(rpy_deg[2]), rotation);
  return 0;
}

int workspace_warning(const mscr_system *s, const double p[3], char *buf, size_t size)
{
  if (size) buf[0] = '\0';
  if (mscr_system_in_workspace(s, p)) return 0;
  double lo[3], hi[3];
  mscr_system_workspace(s, lo, hi);
  snprintf(buf, size,
           "the point (%g, %g, %g) m is outside the workspace of '%s', [%g, %g] x [%g, %g] x [%g, %g] m: the "
           "calibration is extrapolated there",
           p[0], p[1], p[2], mscr_system_name(s), lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
  return 1;
}

void json_system(json_writer *j, const mscr_system *s)
{
  json_string(j, "system", mscr_system_name(s));
  json_open_list(j, "coil_names");
  for (size_t k = 0; k < mscr_system_coil_count(s); ++k)
    json_value_string(j, mscr_system_coil_name(s, k));
  json_close(j);
}

void json_field_and_gradient(json_writer *j, const double b[3], const double g[5])
{
  double b_mT[3], g_mT[5];
  for (int k = 0; k < 3; ++k)
    b_mT[k] = b[k] * MT_PER_T;
  for (int k = 0; k < 5; ++k)
    g_mT[k] = g[k] * MT_PER_T;
  json_numbers(j, "field_vector_mT", b_mT, 3);
  json_numbers(j, "gradient_mT_per_m", g_mT, 5);
}

void print_field_and_gradient(const double b[3], const double g[5])
{
  printf("  field      (%.6g, %.6g, %.6g) mT, |B| = %.6g mT\n", b[0] * MT_PER_T, b[1] * MT_PER_T, b[2] * MT_PER_T,
         sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]) * MT_PER_T);
  printf("  gradient   dBx/dx %.6g, dBx/dy %.6g, dBx/dz %.6g, dBy/dy %.6g, dBy/dz %.6g mT/m\n", g[0] * MT_PER_T,
         g[1] * MT_PER_T, g[2] * MT_PER_T, g[3] * MT_PER_T, g[4] * MT_PER_T);
}

int plan_system_open(const char *cmd, const plan_system_args *a, plan_system *ps)
{
  memset(ps, 0, sizeof *ps);
  mscr_rotation_rpy(0.0, 0.0, 0.0, ps->rotation);
  if (!a->system) {
    if (a->limits) return cli_error(cmd, "--limits needs --system");
    if (a->clamp) return cli_error(cmd, "--clamp-at-m needs --system");
    if (a->rpy) return cli_error(cmd, "--clamp-rpy-deg needs --system");
    return 0;
  }
  int code;
  if (a->clamp && (code = point_parse(cmd, "--clamp-at-m", a->clamp, ps->clamp)) != 0) return code;
  if (a->rpy && (code = rpy_parse(cmd, "--clamp-rpy-deg", a->rpy, ps->rpy_deg, ps->rotation)) != 0) return code;
  ps->turned = a->rpy != NULL;
  if ((code = system_open(cmd, a->system, a->limits, &ps->system)) != 0) return code;
  ps->limit = mscr_field_limit_at_pose(ps->system, ps->clamp, ps->rotation);
  if (!ps->limit) {
    plan_system_close(ps);
    return cli_error(cmd, "out of memory");
  }
  workspace_warning(ps->system, ps->clamp, ps->warning, sizeof ps->warning);
  return 0;
}

void plan_system_close(plan_system *ps)
{
  mscr_field_limit_free(ps->limit);
  mscr_system_free(ps->system);
  memset(ps, 0, sizeof *ps);
}

int plan_system_currents(const plan_system *ps, const double b[3], double *currents)
{
  if (!ps->system) return 1;
  const size_t n = mscr_system_coil_count(ps->system);
  const double *r = ps->rotation;
  const double bs[3] = {r[0] * b[0] + r[1] * b[1] + r[2] * b[2], r[3] * b[0] + r[4] * b[1] + r[5] * b[2],
                        r[6] * b[0] + r[7] * b[1] + r[8] * b[2]};
  if (mscr_system_currents(ps->system, ps->clamp, bs, 0, currents, NULL, NULL, 0) == MSCR_OK) return 1;
  for (size_t k = 0; k < n; ++k)
    currents[k] = NAN;
  return 0;
}

void json_plan_currents(json_writer *j, const plan_system *ps, const double b[3])
{
  if (!ps->system) return;
  double currents[MSCR_SYSTEM_COILS_MAX];
  plan_system_currents(ps, b, currents);
  json_system(j, ps->system);
  json_numbers(j, "currents_A", currents, mscr_system_coil_count(ps->system));
  json_numbers(j, "clamp_at_m", ps->clamp, 3);
  if (ps->turned) json_numbers(j, "clamp_rpy_deg", ps->rpy_deg, 3);
  if (ps->warning[0]) json_string(j, "system_warning", ps->warning);
}

void print_plan_currents(const plan_system *ps, const double b[3])
{
  if (!ps->system) return;
  double currents[MSCR_SYSTEM_COILS_MAX];
  const int made = plan_system_currents(ps, b, currents);
  printf("  currents   ");
  if (!made) printf("none within the limits");
  for (size_t k = 0; made && k < mscr_system_coil_count(ps->system); ++k)
    printf("%s%s %.6g A", k ? ", " : "", mscr_system_coil_name(ps->system, k), currents[k]);
  printf(" ('%s', clamp at (%g, %g, %g) m)\n", mscr_system_name(ps->system), ps->clamp[0], ps->clamp[1],
         ps->clamp[2]);
  if (ps->warning[0]) printf("  warning    %s\n", ps->warning);
}

double plan_system_cap_mT(const plan_system *ps, double max_field, const double b[3])
{
  double strength, angle, azimuth;
  mscr_space_field_of_vector(b, &strength, &angle, &azimuth);
  return mscr_field_cap(ps->limit, max_field, angle, azimuth) * MT_PER_T;
}
