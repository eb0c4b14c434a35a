/* An equilibrium of the rod: its element angles, the field that holds it and, in step 2, the contact force. */
#ifndef MSCR_STATE_H
#define MSCR_STATE_H

#include <stddef.h>

#include "mscr/mscr_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  size_t n_elements;  /* K */
  double *theta;      /* [rad] tangent angle of element i (0-based, element i + 1 of the paper), from +x, CCW */
  double field;       /* [T] field strength |B| */
  double field_angle; /* [rad] field direction psi, B = |B| (cos psi, sin psi) */
  double tip_x;       /* [m] tip position, sum of cos(theta_i) ds */
  double tip_y;       /* [m] tip position, sum of sin(theta_i) ds */
  double tip_angle;   /* [rad] theta_K */
  double force_x;     /* [N] contact force that the wall applies to the tip; zero for a free tip (step 1) */
  double force_y;     /* [N] */
  int pinned;         /* 1 for a step-2 state (tip held at (tip_x, tip_y)), 0 for a free tip */
  int stable;         /* 1 when stable in 3-D: stable_in_plane and stable_out_of_plane (or stable_in_plane alone when
                         the out-of-plane verdict was not computed) */
  int stable_in_plane;     /* 1 when the planar energy Hessian is positive definite (on the pin's tangent space in
                              step 2) */
  int stable_out_of_plane; /* 1 when the out-of-plane block of the lifted 3-D energy is positive definite (the
                              rotation about the axis excluded when the field is along it; the tip's height held in
                              step 2), 0 when not, -1 when not computed (mscr_params.check_out_of_plane = 0) */
  double min_pivot;   /* [N m] smallest pivot of the LDL^T factorisation of the (reduced) energy Hessian; its sign
                         is the stability, its size how far the state is from a fold */
  unsigned iterations;/* Newton iterations spent on this state, over all continuation steps */
  unsigned steps;     /* accepted continuation steps that led to this state */
} mscr_state;

/* A state for K elements, straight and unloaded; NULL when out of memory or K = 0. */
mscr_state *mscr_state_alloc(size_t n_elements);

/* Free a state; NULL is a no-op. */
void mscr_state_free(mscr_state *state);

/* Copy src into dst (same K); MSCR_EINVAL otherwise. */
mscr_status mscr_state_copy(mscr_state *dst, const mscr_state *src);

/* Write the K + 1 centreline points from the clamp (0, 0) to the tip into xy (2 (K + 1) doubles, x then y for each
 * point) [m]. ds is the element length. */
void mscr_state_centerline(const mscr_state *state, double ds, double *xy);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_STATE_H */
