/* Private: the full Hessian of the 3-D rod's energy in the links' rotations, for the verdict and its tests.
 *
 * The chart: R_i -> R_i exp([w_i]), w_i in the body frame of element i, one w per link (the elements between two
 * flexible joints; rigid joints merge their elements, which then share one w), links numbered from the clamp, the
 * elements rigidly attached to the clamp without one. The Hessian is the exact second derivative of
 * mscr_rod3_energy in these 3 n variables at the state (an equilibrium or not), but for the field's second
 * derivatives, which come from central differences of its gradient with the step MSCR_ROD3_FIELD_STEP times the rod's
 * length (exact for a field whose gradient is linear in x). */
#ifndef MSCR_CORE_ROD3_HESSIAN_H
#define MSCR_CORE_ROD3_HESSIAN_H

#include <math.h>
#include <stddef.h>

#include "rod3_work.h"

#define MSCR_ROD3_FIELD_STEP 1e-4
/* Doubles of scratch mscr_rod3_hessian uses for a rod of k elements (within MSCR_ROD3_VERDICT_WORK(k)). */
#define MSCR_ROD3_HESSIAN_WORK(k) (36 * (k))

/* The field at p, 0 when it is defined there: f's answer and every value finite. */
static inline int mscr_rod3_field_at(const mscr_field3 *f, const double p[3], double b[3], double g[9])
{
  if (f->eval(f->context, p, b, g) != 0) return 1;
  double sum = b[0] + b[1] + b[2];
  for (int i = 0; i < 9; i++)
    sum += g[i];
  return isfinite(sum) ? 0 : 1;
}

/* The links of the rod: link[i] of element i (-1 when it is attached rigidly to the clamp); returns their count. */
size_t mscr_rod3_links(const mscr_rod *rod, long *link);

/* Assemble the Hessian of the energy of state s in field f: hessian receives 3 n x 3 n doubles row-major (both
 * triangles), n the number of links, which is returned; scratch holds MSCR_ROD3_HESSIAN_WORK(rod->n_elements)
 * doubles. -1 when f is undefined at (or within the difference step of) an element. */
long mscr_rod3_hessian(const mscr_rod *rod, const mscr_field3 *f, const mscr_state3 *s, double *hessian,
                       double *scratch);

#endif /* MSCR_CORE_ROD3_HESSIAN_H */
