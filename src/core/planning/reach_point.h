/* A step-1 state tracked through a reach: the free-tip equilibrium at (B1, psi) with its tip and the tip's
 * derivatives along the equilibrium, shared by the planar reach and the reach in space. */
#ifndef MSCR_REACH_POINT_H
#define MSCR_REACH_POINT_H

#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_scratch.h"

typedef struct {
  double b, psi, t;      /* field [T], field angle [rad], tip angle [rad] of the tracked step-1 state */
  double x, y;           /* [m] tip */
  double xb, xp, yb, yp; /* d(tip)/d(b, psi) along the equilibrium [m/T, m/rad] */
  double dtb, dtp;       /* d(t)/d(b, psi) [rad/T, 1] */
  double r;              /* [rad] the clamp residual of the shot from t (zero to Newton's tolerance) */
  double rt, xt, yt;     /* d(residual, tip)/d(t) of that shot [1, m/rad] */
} mscr_reach_point;

/* Solve step 1 at (b, psi) by Newton on the tip angle from guess and fill o. 0 when Newton fails or the state is
 * degenerate (the residual's derivative in the tip angle vanishes). */
int mscr_reach_point_eval(const mscr_rod *rod, double b, double psi, double guess, const mscr_params *p,
                          mscr_reach_point *o);

/* The coarse picture of the workspace: the quasi-static branch of the rod discretised with one element per voxel
 * (behind a shaft of elements about a voxel long), traced at MSCR_REACH_COARSE_ANGLES field angles evenly over
 * [0, psi_max], and for each angle the point of its tip curve nearest the target (tx, ty) [m] with B1 <= b_max. */
#define MSCR_REACH_COARSE_ANGLES 19
typedef struct {
  double b, psi, t; /* [T, rad, rad] the field, field angle and tip angle there */
  double distance;  /* [m] from that point of the coarse tip curve to the target */
} mscr_reach_coarse;

/* Fill out[MSCR_REACH_COARSE_ANGLES]; ws is a scratch for at least rod->n_elements elements (its coarse rod is used).
 * An angle whose branch cannot be traced keeps the unloaded tip's distance with b = 0. */
void mscr_reach_coarse_picture(const mscr_rod *rod, double tx, double ty, double b_max, double psi_max,
                               const mscr_params *p, mscr_scratch *ws, mscr_reach_coarse *out);

#endif /* MSCR_REACH_POINT_H */
