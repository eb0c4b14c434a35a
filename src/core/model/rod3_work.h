/* Private: the 3-D solvers' working memory and the small rotation kernels they share. */
#ifndef MSCR_CORE_ROD3_WORK_H
#define MSCR_CORE_ROD3_WORK_H

#include <stddef.h>

#include "mscr/mscr_rod3.h"

/* Doubles of the verdict's scratch beside its dense Hessian (of side 3 n): the constraint's QR, the factor's
 * pivots and the per-element terms. */
#define MSCR_ROD3_VERDICT_WORK(n) (64 * (n) + 64)

struct mscr_rod3_work {
  size_t n; /* the most elements it serves */
  /* The solver's: states of the sweep and of the continuation. */
  double *rot;         /* 9 n: the sweep's rotations */
  double *pts;         /* 3 (n + 1): the sweep's points, p_0 then each element's end */
  double *prev_rot;    /* 9 n: the rotations of the Jacobian's sweeps */
  double *pts_trial;   /* 3 (n + 1): their points */
  double *joint;       /* 3 n: the joints' rotation vectors of the current sweep, the next one's first guesses */
  double *joint_trial; /* 3 n: those of a trial sweep */
  double *joint_saved; /* 3 n: those of the last accepted state */
  /* The verdict's. */
  double *hessian; /* (3 n)^2 */
  double *verdict; /* MSCR_ROD3_VERDICT_WORK(n) */
};

/* [v] of a 3-vector: the cross-product matrix, row-major. */
static inline void mscr_hat(const double v[3], double m[9])
{
  m[0] = 0.0;
  m[1] = -v[2];
  m[2] = v[1];
  m[3] = v[2];
  m[4] = 0.0;
  m[5] = -v[0];
  m[6] = -v[1];
  m[7] = v[0];
  m[8] = 0.0;
}

static inline void mscr_cross(const double a[3], const double b[3], double c[3])
{
  const double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
  c[0] = x;
  c[1] = y;
  c[2] = z;
}

/* c = a b for row-major 3 x 3 matrices (c may not alias a or b). */
static inline void mscr_mat3_mul(const double a[9], const double b[9], double c[9])
{
  for (int r = 0; r < 3; r++)
    for (int k = 0; k < 3; k++)
      c[3 * r + k] = a[3 * r] * b[k] + a[3 * r + 1] * b[3 + k] + a[3 * r + 2] * b[6 + k];
}

/* The rotation exp([k]) (Rodrigues, with the series below 1e-4 rad), row-major. */
void mscr_rot_exp(const double k[3], double r[9]);
/* The rotation vector of the rotation r (its angle in [0, pi]). */
void mscr_rot_log(const double r[9], double k[3]);

#endif /* MSCR_CORE_ROD3_WORK_H */
