/* The fields the 3-D solvers take: a uniform one, a navigation system's at a clamp, and the rotation of a clamp. */
#include <math.h>
#include <string.h>

#include "mscr/mscr_rod3.h"

int mscr_field3_uniform_eval(void *context, const double p[3], double b[3], double g[9])
{
  const mscr_field3_uniform *u = context;
  (void)p;
  memcpy(b, u->b, 3 * sizeof *b);
  memset(g, 0, 9 * sizeof *g);
  return isfinite(b[0]) && isfinite(b[1]) && isfinite(b[2]) ? 0 : 1;
}

int mscr_field3_system_eval(void *context, const double p[3], double b[3], double g[9])
{
  const mscr_field3_system *f = context;
  const double *r = f->rotation;
  double q[3], bs[3], g5[5];
  for (int i = 0; i < 3; i++)
    q[i] = f->clamp[i] + r[3 * i] * p[0] + r[3 * i + 1] * p[1] + r[3 * i + 2] * p[2];
  mscr_system_field(f->system, q, f->currents, bs, g5);
  /* The five rows: dBx/dx, dBx/dy, dBx/dz, dBy/dy, dBy/dz; symmetric with zero trace. */
  const double gs[9] = {g5[0], g5[1], g5[2], g5[1], g5[3], g5[4], g5[2], g5[4], -g5[0] - g5[3]};
  double t[9];
  /* b = R^T bs, g = R^T gs R. */
  for (int i = 0; i < 3; i++)
    b[i] = r[i] * bs[0] + r[3 + i] * bs[1] + r[6 + i] * bs[2];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      t[3 * i + j] = gs[3 * i] * r[j] + gs[3 * i + 1] * r[3 + j] + gs[3 * i + 2] * r[6 + j];
  int bad = 0;
  for (int i = 0; i < 3; i++) {
    bad |= !isfinite(b[i]);
    for (int j = 0; j < 3; j++) {
      g[3 * i + j] = r[i] * t[j] + r[3 + i] * t[3 + j] + r[6 + i] * t[6 + j];
      bad |= !isfinite(g[3 * i + j]);
    }
  }
  return bad;
}

void mscr_field3_system_set(mscr_field3_system *f, const mscr_system *s, const double clamp[3],
                            const double rotation[9], const double *currents)
{
  static const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  memset(f, 0, sizeof *f);
  f->system = s;
  memcpy(f->clamp, clamp, sizeof f->clamp);
  memcpy(f->rotation, rotation ? rotation : identity, sizeof f->rotation);
  const size_t n = mscr_system_coil_count(s);
  if (currents)
    for (size_t k = 0; k < n && k < MSCR_SYSTEM_COILS_MAX; k++)
      f->currents[k] = currents[k];
}

void mscr_rotation_rpy(double roll, double pitch, double yaw, double r[9])
{
  const double cr = cos(roll), sr = sin(roll), cp = cos(pitch), sp = sin(pitch), cy = cos(yaw), sy = sin(yaw);
  r[0] = cy * cp;
  r[1] = cy * sp * sr - sy * cr;
  r[2] = cy * sp * cr + sy * sr;
  r[3] = sy * cp;
  r[4] = sy * sp * sr + cy * cr;
  r[5] = sy * sp * cr - cy * sr;
  r[6] = -sp;
  r[7] = cp * sr;
  r[8] = cp * cr;
}
