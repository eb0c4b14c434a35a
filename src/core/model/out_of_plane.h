/* Private: the out-of-plane block of the lifted 3-D energy of a planar equilibrium, and its stability verdict.
 *
 * The planar rod lifts to 3-D with an orientation R_i = Rz(theta_i) per element (body x along the tangent). The joint
 * between elements i - 1 and i stores (EI_i (k_y^2 + k_z^2) + GJ_i k_x^2) / (2 ds), k the rotation vector of
 * R_{i-1}^T R_i, with GJ = G pi D^4 / 32 = (2/3) EI; element i carries -ds (AM_i B + F) . (R_i e_x), F the wall's
 * force on a pinned tip. Perturbing R_i -> R_i exp([w_i]) with w_i in the body frame, the reflection through the
 * bending plane keeps w_z and flips (w_x, w_y), so the second variation splits into the in-plane block (w_z, the
 * planar Hessian) and the out-of-plane block in u_i = w_x (twist) and v_i = w_y (bending out of the plane). The
 * latter is block tridiagonal with 2 x 2 blocks: a joint couples only its two elements.
 *
 * To second order, with a = w_{i-1}, b' = Rz(Delta) w_i, Delta = theta_i - theta_{i-1}, (p, q) = (b' - a)_xy and
 * c_z = -(a x b')_z / 2 (the Baker-Campbell-Hausdorff term of exp(-[a]) exp([b'])), the joint's rotation angle and
 * twist are
 *     |k|^2 = Delta^2 + 2 Delta c_z + g (p^2 + q^2),   k_x = g p + (Delta / 2) q,   g = (Delta / 2) cot(Delta / 2),
 * and its energy EI |k|^2 + (GJ - EI) k_x^2 over 2 ds. An element's load term is
 *     -ds [(g . t) (1 - v^2 / 2) + (g . n) u v / 2],   g = AM B + F, t and n the tangent and normal in the plane.
 * Rigid joints (rigid in twist too) merge their elements into one link, as in the planar Hessian. */
#ifndef MSCR_CORE_OUT_OF_PLANE_H
#define MSCR_CORE_OUT_OF_PLANE_H

#include <stddef.h>

#include "solver.h"

/* Doubles of work memory mscr_out_of_plane_stability needs for a rod of k elements. */
#define MSCR_OUT_OF_PLANE_WORK(k) (20 * (k))
/* With the field along the axis, the rotation about it is excluded when its largest component exceeds this (the
 * straight rod has none), and the neutral eigenvalue is told from a negative one by shifting the block by this
 * fraction of its largest diagonal entry: far below any physical eigenvalue (the stiffest joint's EI / ds times
 * 1e-9) and far above the rounding of the assembly (1e-16 of it). */
#define MSCR_OUT_OF_PLANE_MODE_MIN 1e-8
#define MSCR_OUT_OF_PLANE_SHIFT 1e-9

/* Assemble the out-of-plane block of the Hessian at the planar equilibrium theta (field b at dir, tip force
 * (fx, fy), zero for a free tip) over the rod's links: diag[3 j .. 3 j + 2] = (H_uu, H_uv, H_vv) of link j and
 * off[4 j .. 4 j + 3] = (H_{u_{j-1} u_j}, H_{u_{j-1} v_j}, H_{v_{j-1} u_j}, H_{v_{j-1} v_j}) its coupling to link j - 1
 * (zero for the first link). When mode is not NULL it receives the rotation about the x-axis, (u, v) = (cos theta - 1,
 * -sin theta) per link, and when pin is not NULL the gradient of the tip's z, (0, its length) per link. Returns the
 * number of links. */
size_t mscr_out_of_plane_hessian(const mscr_rod *rod, const double *theta, double b, const mscr_direction *dir,
                                 double fx, double fy, double *diag, double *off, double *mode, double *pin);

/* 1 when the out-of-plane block is positive definite: for a free tip on the whole space, with the rotation about the
 * axis excluded when the field is along the axis (then it is an exact symmetry, a neutral mode); for a pinned tip
 * (pinned = 1) on the tangent space of the tip's z. *min_pivot receives the smallest eigenvalue of the 2 x 2 pivots of
 * the block LDL^T [N m]. work holds MSCR_OUT_OF_PLANE_WORK(K) doubles. */
int mscr_out_of_plane_stability(const mscr_rod *rod, const double *theta, double b, const mscr_direction *dir,
                                double fx, double fy, int pinned, double *work, double *min_pivot);

#endif /* MSCR_CORE_OUT_OF_PLANE_H */
