/* A navigation system's field at a clamp, as the 3-D rod's field callback. */
#include <math.h>
#include <string.h>

#include "mscr/mscr_currents.h"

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
