/* Following a leg of currents in 3-D, with the full Hessian's verdict at every step and the first loss of stability
 * located by bisection. */
#include <math.h>
#include <string.h>

#include "mscr/mscr_currents.h"
#include "why.h"

/* The field of the leg at t: currents (1 - t) from + t to. */
static void leg_at(const mscr_field3_system *from, const double *to, size_t n, double t, mscr_field3_system *out)
{
  *out = *from;
  for (size_t k = 0; k < n; k++)
    out->currents[k] = (1.0 - t) * from->currents[k] + t * to[k];
}

/* One step from `state` (at t0, field f0) to t1 into next: 0 stable, 1 unstable, 2 the branch ended, 3 undefined. */
static int step(const mscr_rod *rod, const mscr_field3_system *from, const double *to, size_t n, const mscr_state3 *s,
                double t0, double t1, const mscr_params *p, mscr_rod3_work *w, mscr_state3 *next, unsigned *solves)
{
  mscr_field3_system a, b;
  leg_at(from, to, n, t0, &a);
  leg_at(from, to, n, t1, &b);
  const mscr_field3 fa = {mscr_field3_system_eval, &a}, fb = {mscr_field3_system_eval, &b};
  mscr_params q = *p;
  q.check_out_of_plane = 1;
  (*solves)++;
  const mscr_status st = mscr_rod3_solve(rod, &fb, s, &fa, &q, w, next, NULL, 0);
  if (st == MSCR_EFIELD) return 3;
  if (st != MSCR_OK) return 2;
  return next->stable == 1 ? 0 : 1;
}

mscr_status mscr_rod3_follow(const mscr_rod *rod, const mscr_field3_system *from, const double *to, double max_step,
                             double resolution, const mscr_params *p, mscr_rod3_work *w, mscr_state3 *state,
                             mscr_state3 *spare, mscr_rod3_follow_result *result, char *why, size_t why_size)
{
  if (!rod || !from || !to || !p || !w || !state || !spare || !result)
    return mscr_why(MSCR_EINVAL, why, why_size, "missing argument");
  memset(result, 0, sizeof *result);
  if (!(max_step > 0.0 && max_step <= 1.0) || !(resolution > 0.0 && resolution <= 1.0))
    return mscr_why(MSCR_EINVAL, why, why_size, "the step (%g) and the resolution (%g) must be in (0, 1]", max_step,
                    resolution);
  if (state->pinned) return mscr_why(MSCR_EINVAL, why, why_size, "a path follows a free tip, not a pinned state");
  const size_t n = mscr_system_coil_count(from->system);
  for (size_t k = 0; k < n; k++)
    if (!isfinite(to[k]) || !isfinite(from->currents[k]))
      return mscr_why(MSCR_EINVAL, why, why_size, "coil %zu's current is not finite", k);
  if (state->n_elements != rod->n_elements || spare->n_elements != state->n_elements ||
      spare->n_points != state->n_points)
    return mscr_why(MSCR_EINVAL, why, why_size, "the states' sizes differ from the rod's");
  double t = 0.0, h = max_step;
  while (t < 1.0) {
    const double t1 = fmin(1.0, t + h);
    const int r = step(rod, from, to, n, state, t, t1, p, w, spare, &result->solves);
    if (r == 3)
      return mscr_why(MSCR_EFIELD, why, why_size, "the field is not defined on the rod at %.3g of the leg", t1);
    if (r == 0) {
      mscr_state3_copy(state, spare);
      t = t1;
      continue;
    }
    /* A loss between t and t1: bisect, the state at the stable end kept in `state`. */
    double lo = t, hi = t1;
    int kind = r;
    while (hi - lo > resolution) {
      const double mid = 0.5 * (lo + hi);
      const int rm = step(rod, from, to, n, state, lo, mid, p, w, spare, &result->solves);
      if (rm == 3)
        return mscr_why(MSCR_EFIELD, why, why_size, "the field is not defined on the rod at %.3g of the leg", mid);
      if (rm == 0) {
        mscr_state3_copy(state, spare);
        lo = mid;
      } else {
        hi = mid;
        kind = rm;
      }
    }
    result->fraction = lo;
    result->snapped = 1;
    result->fold = kind == 2;
    result->snap_fraction = hi;
    return mscr_why(MSCR_EUNSAFE, why, why_size, "the rod snaps at %.4g of the leg (%s)", hi,
                    kind == 2 ? "the branch ends" : "it loses stability");
  }
  result->fraction = 1.0;
  return MSCR_OK;
}

mscr_status mscr_rod3_follow_track(const mscr_rod *rod, const mscr_field3_system *at, const double *currents, size_t n,
                                   double max_step, double resolution, const mscr_params *p, mscr_rod3_work *w,
                                   mscr_state3 *state, mscr_state3 *spare, double *tips, mscr_rod3_track_result *result,
                                   char *why, size_t why_size)
{
  if (!rod || !at || !currents || !p || !w || !state || !spare || !result)
    return mscr_why(MSCR_EINVAL, why, why_size, "missing argument");
  memset(result, 0, sizeof *result);
  if (n == 0) return mscr_why(MSCR_EINVAL, why, why_size, "a track needs at least one waypoint");
  const size_t coils = mscr_system_coil_count(at->system);
  for (size_t i = 0; i < n * coils; i++)
    if (!isfinite(currents[i]))
      return mscr_why(MSCR_EINVAL, why, why_size, "waypoint %zu's current of coil %zu is not finite", i / coils,
                      i % coils);
  mscr_field3_system from;
  mscr_field3_system_set(&from, at->system, at->clamp, at->rotation, currents);
  const mscr_field3 f0 = {mscr_field3_system_eval, &from};
  mscr_params q = *p;
  q.check_out_of_plane = 1;
  result->solves++;
  mscr_status st = mscr_rod3_solve(rod, &f0, NULL, NULL, &q, w, state, why, why_size);
  if (st == MSCR_EFOLD) {
    result->snapped = result->fold = 1;
    result->snap_fraction = state->scale;
    for (size_t c = 0; c < coils; c++)
      result->snap_currents[c] = state->scale * currents[c];
    return mscr_why(MSCR_EUNSAFE, why, why_size, "the ramp to the first waypoint folds at %.4g of its field",
                    state->scale);
  }
  if (st != MSCR_OK) return st;
  if (tips) memcpy(tips, state->tip, 3 * sizeof *tips);
  result->reached = 1;
  for (size_t k = 1; k < n; k++) {
    mscr_rod3_follow_result leg;
    st = mscr_rod3_follow(rod, &from, currents + k * coils, max_step, resolution, p, w, state, spare, &leg, why,
                          why_size);
    result->solves += leg.solves;
    if (st == MSCR_EUNSAFE) {
      result->snapped = 1;
      result->fold = leg.fold;
      result->snap_leg = k;
      result->snap_fraction = leg.snap_fraction;
      for (size_t c = 0; c < coils; c++)
        result->snap_currents[c] =
            (1.0 - leg.snap_fraction) * currents[(k - 1) * coils + c] + leg.snap_fraction * currents[k * coils + c];
      return mscr_why(MSCR_EUNSAFE, why, why_size, "the rod snaps on leg %zu at %.4g of it (%s)", k, leg.snap_fraction,
                      leg.fold ? "the branch ends" : "it loses stability");
    }
    if (st != MSCR_OK) return st;
    if (tips) memcpy(tips + 3 * k, state->tip, 3 * sizeof *tips);
    result->reached = k + 1;
    mscr_field3_system_set(&from, at->system, at->clamp, at->rotation, currents + k * coils);
  }
  return MSCR_OK;
}
