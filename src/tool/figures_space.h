/* The figures of the rod in space: a 3-D view of one state (`mscr shape --svg`) and every equilibrium of a field
 * in its bending plane (`mscr equilibria --svg`), drawn with svg.h and written whole or not at all (mscr_file.h). */
#ifndef TOOL_FIGURES_SPACE_H
#define TOOL_FIGURES_SPACE_H

#include <stddef.h>

#include "mscr/mscr_equilibria.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_state.h"

/* The centreline of state (a state of rod) rotated into the bending plane of azimuth [rad], in an oblique (cabinet)
 * projection: x to the right, y up, z towards the viewer drawn at half length down and to the left. The axes, the
 * clamp, the shaft (soft or rigid, when the rod is advanced), the rod and its tip. Returns 0, or -1 with why. */
int fig_space_shape_write(const char *path, const mscr_rod *rod, const mscr_state *state, double azimuth, char *why,
                          size_t why_size);

/* The same view of a 3-D state, its centreline points3 (n_points [x, y, z] [m] from the clamp, as many as the rod's
 * mscr_space_centerline_points: mscr_state3.point), with the planar state `uniform` rotated into the bending plane of
 * azimuth [rad] drawn dashed beside it: the 3-D rod in a navigation system's field and the uniform model's answer.
 * Returns 0, or -1 with why. */
int fig_space_shape3_write(const char *path, const mscr_rod *rod, const double *points3, size_t n_points,
                           const mscr_state *uniform, double azimuth, char *why, size_t why_size);

/* What the equilibria figure shows: the field, the n equilibria found (sorted by tip angle) with their states, and
 * the ramp's state. */
typedef struct {
  const mscr_rod *rod;
  double field;       /* [T] */
  double field_angle; /* [rad] psi, in the bending plane */
  double azimuth;     /* [rad] alpha of the bending plane */
  const mscr_equilibrium *equilibria;
  const mscr_state *const *states; /* the state of each equilibrium, drawn whole */
  size_t n;
  const mscr_state *ramp; /* the state the ramp from zero reaches */
} fig_equilibria_input;

/* Every equilibrium in the bending plane's own coordinates (x, y'), its centreline and tip coloured by verdict (stable
 * in 3-D, stable in the plane only, unstable in the plane: dashed), the ramp's state drawn dark with its tip ringed,
 * and the field's direction. Returns 0, or -1 with why. */
int fig_space_equilibria_write(const char *path, const fig_equilibria_input *in, char *why, size_t why_size);

/* What the path figure shows: a followed track, where it was meant to end and whether it is safe. */
typedef struct {
  const mscr_path_track *track;
  double goal_field[3]; /* [T] the goal's field vector */
  double goal_tip[3];   /* [m] the tip of the goal's equilibrium */
  double length;        /* [m] the unloaded tip's x (the magnetic portion behind the largest advance), for scale */
  const char *route;    /* its name, for the title */
  int safe;
} fig_path_input;

/* Two oblique views: the field's direction along the track on the sphere of directions (the axis's far side, -x,
 * marked), and the tip's track in space with the clamp's axis; the start, the goal and, when the track snaps, the
 * field and the tip where it does. Returns 0, or -1 with why. */
int fig_space_path_write(const char *path, const fig_path_input *in, char *why, size_t why_size);

#endif /* TOOL_FIGURES_SPACE_H */
