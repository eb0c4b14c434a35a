/* The exponential and the logarithm of rotations. */
#include <math.h>

#include "rod3_work.h"

void mscr_rot_exp(const double k[3], double r[9])
{
  const double t2 = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
  double a, b; /* sin t / t and (1 - cos t) / t^2 */
  if (t2 < 1e-8) {
    a = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0);
    b = 0.5 - t2 / 24.0 * (1.0 - t2 / 30.0);
  } else {
    const double t = sqrt(t2);
    a = sin(t) / t;
    b = 2.0 * sin(0.5 * t) * sin(0.5 * t) / t2;
  }
  double h[9];
  mscr_hat(k, h);
  /* I + a [k] + b [k]^2, [k]^2 = k k^T - t^2 I. */
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      r[3 * i + j] = (i == j ? 1.0 - b * t2 : 0.0) + a * h[3 * i + j] + b * k[i] * k[j];
}

void mscr_rot_log(const double r[9], double k[3])
{
  /* v = sin t axis from the skew part, c = cos t from the trace: accurate near 0; near pi the axis comes from the
   * symmetric part. */
  const double v[3] = {0.5 * (r[7] - r[5]), 0.5 * (r[2] - r[6]), 0.5 * (r[3] - r[1])};
  const double s = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const double c = 0.5 * (r[0] + r[4] + r[8] - 1.0);
  const double t = atan2(s, c);
  if (c > -0.9) {
    const double f = s < 1e-300 ? 1.0 : t / s;
    for (int i = 0; i < 3; i++)
      k[i] = f * v[i];
    return;
  }
  /* (R + R^T) / 2 = cos t I + (1 - cos t) a a^T: the axis from the largest diagonal entry, its sign from v. */
  int m = 0;
  for (int i = 1; i < 3; i++)
    if (r[4 * i] > r[4 * m]) m = i;
  double a[3];
  const double d = 1.0 - c;
  a[m] = sqrt(fmax((r[4 * m] - c) / d, 0.0));
  for (int i = 0; i < 3; i++)
    if (i != m) a[i] = 0.5 * (r[3 * m + i] + r[3 * i + m]) / (d * a[m]);
  const double n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  const double sign = (a[0] * v[0] + a[1] * v[1] + a[2] * v[2]) < 0.0 ? -1.0 : 1.0;
  for (int i = 0; i < 3; i++)
    k[i] = sign * t * a[i] / n;
}
