/* Fields, targets and shapes in 3-D, built on the planar solver by the rod's symmetries.
 *
 * The rod is isotropic, magnetised along its axis, straight and untwisted at rest, and clamped along +x. Reflection
 * through a plane that contains the x-axis and the field maps equilibria to equilibria, so the planar solution in the
 * plane spanned by e_x and B is an equilibrium in 3-D; rotating the field about the x-axis rotates every equilibrium
 * rigidly, stability included.
 *
 * A field is B = |B| (cos psi, sin psi cos alpha, sin psi sin alpha): alpha is the azimuth of the bending plane about
 * +x, measured from the x-y plane, and psi the field angle within that plane (alpha = 0 is the planar convention, psi
 * signed). (psi, alpha) and (-psi, alpha + pi) are the same field; the canonical pair has alpha in (-pi/2, pi/2] and
 * psi in (-pi, pi], and a field in the x-y plane has alpha = 0. A point p = (x, y, z) lies in the bending plane of
 * azimuth alpha at the in-plane coordinates (x, y cos alpha + z sin alpha). */
#ifndef MSCR_SPACE_H
#define MSCR_SPACE_H

#include <stddef.h>

#include "mscr/mscr_rod.h"
#include "mscr/mscr_state.h"

#ifdef __cplusplus
extern "C" {
#endif

/* [T] the field vector of strength [T], field angle psi [rad] and azimuth alpha [rad]. */
void mscr_space_field_vector(double strength, double field_angle, double azimuth, double b[3]);

/* The canonical strength [T], field angle [rad] and azimuth [rad] of the field vector b [T]. A field along the x-axis
 * has azimuth 0 (any would do). */
void mscr_space_field_of_vector(const double b[3], double *strength, double *field_angle, double *azimuth);

/* The bending plane through the x-axis and p [m]: its canonical azimuth alpha [rad] and p's in-plane coordinates
 * (*x, *y) [m] there, y = p_y cos alpha + p_z sin alpha. A point of the x-y plane gets alpha = 0 and its own (x, y); a
 * point on the axis gets alpha = 0. */
void mscr_space_plane_of(const double p[3], double *x, double *y, double *azimuth);

/* The point (x, y) [m] of the bending plane of azimuth alpha [rad] in 3-D: (x, y cos alpha, y sin alpha). The same
 * rotation carries any in-plane vector (a contact force, a field) into 3-D. */
void mscr_space_from_plane(double x, double y, double azimuth, double p[3]);

/* The number of centreline points of a state of rod: one per element and the clamp, and, for a rigid shaft that is
 * advanced, the magnetic portion's base as well. */
size_t mscr_space_centerline_points(const mscr_rod *rod);

/* The centreline points of a planar state of rod, from the clamp to the tip (through the shaft when the rod is
 * advanced), rotated into the bending plane of azimuth alpha [rad]: 3 mscr_space_centerline_points(rod) doubles, x, y,
 * z for each point [m]. */
void mscr_space_centerline(const mscr_rod *rod, const mscr_state *state, double azimuth, double *xyz);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_SPACE_H */
