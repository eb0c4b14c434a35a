/* Fields, targets and shapes in 3-D from the planar ones (the symmetries are stated in mscr_space.h). */
#include <math.h>

#include "mscr/mscr_space.h"

void mscr_space_field_vector(double strength, double field_angle, double azimuth, double b[3])
{
  const double s = sin(field_angle);
  b[0] = strength * cos(field_angle);
  /* alpha = 0 exactly is the planar field, without the rounding of cos(0) = 1 and sin(0) = 0 to worry about. */
  if (azimuth == 0.0) {
    b[1] = strength * s;
    b[2] = 0.0;
  } else {
    b[1] = strength * s * cos(azimuth);
    b[2] = strength * s * sin(azimuth);
  }
}

/* The azimuth of the direction (y, z) folded into (-pi/2, pi/2]; 0 for the x-y plane and for (0, 0). */
static double canonical_azimuth(double y, double z)
{
  if (z == 0.0) return 0.0;
  double a = atan2(z, y);
  if (a > M_PI_2)
    a -= M_PI;
  else if (a <= -M_PI_2)
    a += M_PI;
  return a;
}

void mscr_space_field_of_vector(const double b[3], double *strength, double *field_angle, double *azimuth)
{
  const double a = canonical_azimuth(b[1], b[2]);
  const double in_plane = a == 0.0 ? b[1] : b[1] * cos(a) + b[2] * sin(a);
  *azimuth = a;
  *strength = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  *field_angle = atan2(in_plane, b[0]);
}

void mscr_space_plane_of(const double p[3], double *x, double *y, double *azimuth)
{
  const double a = canonical_azimuth(p[1], p[2]);
  *azimuth = a;
  *x = p[0];
  *y = a == 0.0 ? p[1] : p[1] * cos(a) + p[2] * sin(a);
}

void mscr_space_from_plane(double x, double y, double azimuth, double p[3])
{
  p[0] = x;
  if (azimuth == 0.0) {
    p[1] = y;
    p[2] = 0.0;
  } else {
    p[1] = y * cos(azimuth);
    p[2] = y * sin(azimuth);
  }
}

size_t mscr_space_centerline_points(const mscr_rod *rod) { return rod->n_elements + 1 + (rod->offset > 0.0); }

void mscr_space_centerline(const mscr_rod *rod, const mscr_state *state, double azimuth, double *xyz)
{
  const double ca = azimuth == 0.0 ? 1.0 : cos(azimuth), sa = azimuth == 0.0 ? 0.0 : sin(azimuth);
  double x = 0.0, y = 0.0;
  size_t j = 0;
  xyz[0] = xyz[1] = xyz[2] = 0.0;
  if (rod->offset > 0.0) {
    x = rod->offset;
    j++;
    xyz[3] = x;
    xyz[4] = xyz[5] = 0.0;
  }
  for (size_t i = 0; i < state->n_elements; i++) {
    const double len = mscr_rod_element_length(rod, i);
    x += cos(state->theta[i]) * len;
    y += sin(state->theta[i]) * len;
    j++;
    xyz[3 * j] = x;
    xyz[3 * j + 1] = y * ca;
    xyz[3 * j + 2] = y * sa;
  }
}
