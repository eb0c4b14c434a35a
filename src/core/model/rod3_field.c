/* The uniform field the 3-D solvers take, and the rotation of a clamp. */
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
