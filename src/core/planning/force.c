/* The field rise that presses on the wall with a given force: B2 in [B1, max_field] with R(B2) = R*, by continuation of
 * the pinned branch from B1 and a bracketed root search on R. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_contact.h"
#include "mscr/mscr_force.h"
#include "mscr/mscr_reach.h"
#include "solver.h"

/* Carry the pinned state `from` to field b by continuation steps that halve where a step does not converge.
 * MSCR_EFOLD when the steps shrink below step_min: the branch ends before b. */
static mscr_status pinned_advance(const mscr_rod *rod, const mscr_state *from, double b, const mscr_params *p,
                                  mscr_scratch *w, mscr_state *out, mscr_state *tmp)
{
  mscr_status st = mscr_state_copy(out, from);
  if (st != MSCR_OK) return st;
  double h = b - out->field;
  unsigned attempts = 0;
  while (out->field < b) {
    if (++attempts > p->continuation_max_steps) return MSCR_EMAXITER;
    const double next = fmin(out->field + h, b);
    st = mscr_contact_continue(rod, out, next, p, w, tmp);
    if (st == MSCR_EFOLD) {
      h *= 0.5;
      if (h < p->step_min) return MSCR_EFOLD;
      continue;
    }
    if (st != MSCR_OK) return st;
    mscr_state_copy(out, tmp);
    h *= 2.0;
  }
  return MSCR_OK;
}

mscr_status mscr_force(const mscr_rod *rod, const mscr_state *start, double force, double max_field,
                       const mscr_params *p, mscr_scratch *w, mscr_force_result *result, mscr_state *state)
{
  if (!rod || !start || !p || !w || !result || start->pinned || start->n_elements != rod->n_elements)
    return MSCR_EINVAL;
  if (state && state->n_elements != rod->n_elements) return MSCR_EINVAL;
  if (!isfinite(force) || !(force > 0.0) || !isfinite(max_field) || max_field < start->field) return MSCR_EINVAL;
  if (max_field > p->max_field) return MSCR_EFIELD;
  if (w->capacity < rod->n_elements) return MSCR_EINVAL;
  const size_t k = rod->n_elements;
  mscr_state *lo = mscr_scratch_state(w, 0, k), *hi = mscr_scratch_state(w, 1, k), *mid = mscr_scratch_state(w, 2, k),
             *best = mscr_scratch_state(w, 3, k), *tmp = mscr_scratch_state(w, 4, k);
  mscr_status st = MSCR_OK;
  memset(result, 0, sizeof *result);
  /* The pinned state at B2 = B1, zero force. */
  if ((st = mscr_contact_solve(rod, start, start->field, p, w, lo)) != MSCR_OK) goto done;
  mscr_state_copy(best, lo);
  /* Walk up the branch until R passes the request, then close in on it by regula falsi from the lower state. */
  double h = fmin(p->step_initial, max_field - lo->field);
  int bracketed = 0;
  while (lo->field < max_field && h > 0.0) {
    const double b = fmin(lo->field + h, max_field);
    st = mscr_contact_continue(rod, lo, b, p, w, hi);
    if (st == MSCR_EFOLD) {
      h *= 0.5;
      if (h < p->step_min) break; /* the branch ends at a fold: the largest force is the last one reached */
      continue;
    }
    if (st != MSCR_OK) goto done;
    if (mscr_contact_force(hi) > mscr_contact_force(best)) mscr_state_copy(best, hi);
    if (mscr_contact_force(hi) >= force) {
      bracketed = 1;
      break;
    }
    mscr_state_copy(lo, hi);
    h = fmin(2.0 * h, p->step_max);
  }
  st = MSCR_OK;
  if (bracketed) {
    double flo = mscr_contact_force(lo) - force, fhi = mscr_contact_force(hi) - force;
    int side = 0;
    for (unsigned it = 0; it < 200; it++) {
      if (fabs(fhi) <= 1e-9 || hi->field - lo->field <= 1e-15) break;
      double b = lo->field - flo * (hi->field - lo->field) / (fhi - flo);
      if (!(b > lo->field && b < hi->field)) b = 0.5 * (lo->field + hi->field);
      /* The bracket was reached by steps of the branch, so the branch runs through it: no fold inside. */
      if ((st = pinned_advance(rod, lo, b, p, w, mid, tmp)) != MSCR_OK) goto done;
      const double fm = mscr_contact_force(mid) - force;
      if (fm >= 0.0) {
        mscr_state_copy(hi, mid);
        fhi = fm;
        if (side == 1) flo *= 0.5;
        side = 1;
      } else {
        mscr_state_copy(lo, mid);
        flo = fm;
        if (side == -1) fhi *= 0.5;
        side = -1;
      }
      if (fabs(fm) <= 1e-9) {
        mscr_state_copy(hi, mid);
        fhi = fm;
        break;
      }
    }
    mscr_state_copy(best, hi);
  }
  result->attainable = bracketed;
  result->field2 = best->field;
  result->force = mscr_contact_force(best);
  result->force_x = best->force_x;
  result->force_y = best->force_y;
  if (state) mscr_state_copy(state, best);
  st = bracketed ? MSCR_OK : MSCR_EUNATTAINABLE;
done:
  return st;
}

mscr_status mscr_force_within(const mscr_rod *rod, const mscr_state *start, double force, double max_field,
                              const mscr_field_limit *limit, double azimuth, const mscr_params *p, mscr_scratch *w,
                              mscr_force_result *result, mscr_state *state)
{
  if (!limit) return mscr_force(rod, start, force, max_field, p, w, result, state);
  if (!start || !result || !isfinite(azimuth) || !isfinite(start->field) || !isfinite(start->field_angle))
    return MSCR_EINVAL;
  const double cap = mscr_field_cap(limit, max_field, start->field_angle, azimuth);
  if (isfinite(max_field) && max_field >= start->field && cap < start->field) {
    memset(result, 0, sizeof *result);
    result->field2 = cap;
    return MSCR_ECURRENT;
  }
  const mscr_status st = mscr_force(rod, start, force, cap, p, w, result, state);
  if (st != MSCR_EUNATTAINABLE || !(cap < max_field)) return st;
  /* Short of the force within the limit: the coils' fault when the field up to max_field attains it. */
  mscr_force_result full;
  return mscr_force(rod, start, force, max_field, p, w, &full, NULL) == MSCR_OK ? MSCR_ECURRENT : st;
}
