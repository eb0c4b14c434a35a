/* Reach: the field (B1, psi) that puts the free tip on a target.
 *
 * Reach works in the upper half plane (a target below the x-axis is the mirror image of one above, with the field
 * angle negated). A coarse picture of the workspace comes first: the quasi-static branch of a rod discretised with
 * one element per voxel, traced at field angles 0..pi, with the tip along each branch. Its points nearest the target
 * seed a Levenberg-Marquardt search on (B1, psi) for the full rod, whose step-1 state is carried along by Newton on
 * the tip angle and whose Jacobian comes from the shooting derivatives. Every answer is finally checked against a
 * fresh ramp from B = 0 at its own field angle, so that a state of another branch is never returned. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_contact.h"
#include "mscr/mscr_reach.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "advance.h"
#include "reach_point.h"
#include "solver.h"
#include "why.h"

void mscr_reach_spec_default(mscr_reach_spec *s)
{
  s->tolerance = 1e-6;
  s->max_field = MSCR_MAX_FIELD_DEFAULT;
  s->seeds = NULL;
  s->n_seeds = 0;
  s->map_retry_margin = 2.0;
  s->field_limit = NULL;
  s->limit_azimuth = 0.0;
}

double mscr_field_cap(const mscr_field_limit *limit, double max_field, double field_angle, double azimuth)
{
  if (!limit) return max_field;
  double d[3];
  mscr_space_field_vector(1.0, field_angle, azimuth, d);
  const double t = mscr_field_limit_along(limit, d);
  return isnan(t) ? 0.0 : fmin(max_field, (1.0 - MSCR_FIELD_CAP_MARGIN) * t);
}

mscr_status mscr_reach_spec_check(const mscr_reach_spec *s, const mscr_params *p, char *why, size_t why_size)
{
  if (!s || !p) return mscr_why(MSCR_EINVAL, why, why_size, "a NULL reach spec or parameters");
  if (!mscr_positive(s->tolerance))
    return mscr_why(MSCR_EINVAL, why, why_size, "the reach tolerance must be finite and positive (got %g m)",
                    s->tolerance);
  if (!mscr_positive(s->max_field))
    return mscr_why(MSCR_EINVAL, why, why_size, "the reach max_field must be finite and positive (got %g T)",
                    s->max_field);
  if (!isfinite(s->map_retry_margin) || !(s->map_retry_margin >= 0.0))
    return mscr_why(MSCR_EINVAL, why, why_size, "the reach map_retry_margin must be finite and >= 0 (got %g)",
                    s->map_retry_margin);
  if (!isfinite(s->limit_azimuth))
    return mscr_why(MSCR_EINVAL, why, why_size, "the reach limit_azimuth must be finite (got %g rad)",
                    s->limit_azimuth);
  if (s->n_seeds > 0 && !s->seeds)
    return mscr_why(MSCR_EINVAL, why, why_size, "the reach seeds are NULL with n_seeds %zu", s->n_seeds);
  for (size_t i = 0; i < s->n_seeds; i++) {
    const mscr_reach_seed *g = &s->seeds[i];
    if (!isfinite(g->field) || !isfinite(g->field_angle) || !isfinite(g->tip_angle) || g->field < 0.0)
      return mscr_why(MSCR_EINVAL, why, why_size,
                      "reach seed %zu must be finite with a field >= 0 (got %g T, %g rad, tip angle %g rad)", i,
                      g->field, g->field_angle, g->tip_angle);
  }
  if (s->max_field > p->max_field)
    return mscr_why(MSCR_EFIELD, why, why_size, "the field limit %g T is above the solver's maximum %g T", s->max_field,
                    p->max_field);
  return MSCR_OK;
}

/* Separate candidates of the coarse picture searched at the most. */
enum { CANDIDATES_MAX = 4 };
/* A solution whose field can drop by this much with the tip still within tolerance lies in a valley of near-equal tips
 * [T], and the smallest field of that valley is located to VALLEY_FIELD_TOL. */
static const double VALLEY_FIELD = 1e-4;
static const double VALLEY_FIELD_TOL = 1e-6;
/* Step-1 solves one target homotopy may spend before it gives up on its seed. */
static const unsigned TRACK_MAX_EVALUATIONS = 200;
/* Iterations of one Levenberg-Marquardt search. */
static const unsigned LM_MAX_ITER = 60;
/* Scale of the field in the search: 10 mT weigh as much as 1 rad of field angle. */
static const double LM_FIELD_SCALE = 0.01;
/* Largest change of the field angle [rad] and of the scaled field in one search step. */
static const double LM_STEP_MAX = 0.3;
/* Upper bound of the field angle in the mirrored problem for a target below the axis: psi = pi exactly buckles
 * upward by convention, so the mirror image must stay short of it. */
static const double PSI_BELOW_AXIS_MAX = M_PI - 1e-7;

/* The scratch states that hold the fresh ramp checking each answer and, in mscr_reach_with_map, the answer of the
 * retry with the built-in guesses. */
enum { REACH_CHECK_STATE = 0, REACH_RETRY_STATE = 1 };

int mscr_reach_point_eval(const mscr_rod *rod, double b, double psi, double guess, const mscr_params *p,
                          mscr_reach_point *o)
{
  mscr_direction dir;
  mscr_direction_set(&dir, psi);
  double t = guess;
  if (b == 0.0) t = 0.0;
  const int deflate = dir.symmetric && t > 0.0;
  if (b > 0.0 && !mscr_newton1(rod, &t, b, &dir, deflate, p, NULL, NULL)) return 0;
  mscr_shot1 s;
  mscr_shoot1(rod, t, b, &dir, MSCR_SHOT_T | MSCR_SHOT_B | MSCR_SHOT_PSI, NULL, &s);
  if (!(fabs(s.r_t) > 0.0) || !isfinite(s.r_t)) return 0;
  o->b = b;
  o->psi = psi;
  o->t = t;
  o->x = s.x;
  o->y = s.y;
  o->dtb = -s.r_b / s.r_t;
  o->dtp = -s.r_psi / s.r_t;
  o->xb = s.x_b + s.x_t * o->dtb;
  o->yb = s.y_b + s.y_t * o->dtb;
  o->xp = s.x_psi + s.x_t * o->dtp;
  o->yp = s.y_psi + s.y_t * o->dtp;
  o->r = s.r;
  o->rt = s.r_t;
  o->xt = s.x_t;
  o->yt = s.y_t;
  return 1;
}

/* Levenberg-Marquardt on the tip residual over b in [0, b_max], psi in [0, psi_max], from a start whose tip angle
 * guess is t0. Ends at the target or at the nearest point it can find. */
static int reach_search(const mscr_rod *rod, double tx, double ty, double b0, double psi0, double t0, double b_max,
                        double psi_max, double tol, const mscr_params *p, mscr_reach_point *best)
{
  mscr_reach_point cur;
  if (!mscr_reach_point_eval(rod, b0, psi0, t0, p, &cur)) return 0;
  double lambda = 1e-3;
  for (unsigned it = 0; it < LM_MAX_ITER; it++) {
    const double ex = cur.x - tx, ey = cur.y - ty, err = hypot(ex, ey);
    if (err <= 0.25 * tol) break;
    /* Normal equations in the scaled variables (beta = b / LM_FIELD_SCALE, psi). */
    const double j11 = cur.xb * LM_FIELD_SCALE, j12 = cur.xp, j21 = cur.yb * LM_FIELD_SCALE, j22 = cur.yp;
    const double a11 = j11 * j11 + j21 * j21, a12 = j11 * j12 + j21 * j22, a22 = j12 * j12 + j22 * j22;
    const double g1 = j11 * ex + j21 * ey, g2 = j12 * ex + j22 * ey;
    int improved = 0;
    for (int tries = 0; tries < 12 && !improved; tries++) {
      const double m11 = a11 * (1.0 + lambda) + 1e-30, m22 = a22 * (1.0 + lambda) + 1e-30;
      const double det = m11 * m22 - a12 * a12;
      if (!(fabs(det) > 0.0)) {
        lambda *= 10.0;
        continue;
      }
      double d1 = -(m22 * g1 - a12 * g2) / det, d2 = -(m11 * g2 - a12 * g1) / det;
      const double len = hypot(d1, d2);
      if (len > LM_STEP_MAX) {
        d1 *= LM_STEP_MAX / len;
        d2 *= LM_STEP_MAX / len;
      }
      double b = fmin(fmax(cur.b + d1 * LM_FIELD_SCALE, 0.0), b_max);
      double psi = fmin(fmax(cur.psi + d2, 0.0), psi_max);
      const double t_guess = cur.t + cur.dtb * (b - cur.b) + cur.dtp * (psi - cur.psi);
      mscr_reach_point trial;
      if (mscr_reach_point_eval(rod, b, psi, t_guess, p, &trial) && hypot(trial.x - tx, trial.y - ty) < err) {
        cur = trial;
        lambda = fmax(lambda / 3.0, 1e-9);
        improved = 1;
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) break; /* stationary: the nearest point this search can reach */
  }
  *best = cur;
  return 1;
}

/* Newton on the tip residual toward targets moved step by step from the seed's own tip to the target (a homotopy in
 * the target). Near the straight rod the map (B1, psi) -> tip is nearly degenerate, a curved valley in which a
 * damped search creeps; following the solution as the target moves keeps every Newton step short and accurate.
 * Returns 1 at the target, 0 when the path leaves the allowed fields (the caller then looks for the nearest tip). */
static int reach_track(const mscr_rod *rod, double tx, double ty, mscr_reach_point *cur, double b_max, double psi_max,
                       double tol, const mscr_params *p)
{
  const double x0 = cur->x, y0 = cur->y;
  double lambda = 0.0, dl = 1.0;
  unsigned evaluations = 0;
  while (lambda < 1.0) {
    if (dl < 1e-4 || evaluations > TRACK_MAX_EVALUATIONS) return 0;
    const double ln = fmin(1.0, lambda + dl);
    const double gx = x0 + ln * (tx - x0), gy = y0 + ln * (ty - y0);
    const double goal_tol = ln == 1.0 ? 0.25 * tol : fmax(0.25 * tol, 1e-3 * dl * hypot(tx - x0, ty - y0));
    mscr_reach_point pt = *cur;
    int converged = 0;
    for (unsigned it = 0; it < 8; it++) {
      const double ex = pt.x - gx, ey = pt.y - gy;
      if (hypot(ex, ey) <= goal_tol) {
        converged = 1;
        break;
      }
      const double det = pt.xb * pt.yp - pt.xp * pt.yb;
      if (!(fabs(det) > 0.0)) break;
      double db = -(pt.yp * ex - pt.xp * ey) / det, dp = -(-pt.yb * ex + pt.xb * ey) / det;
      const double len = hypot(db / LM_FIELD_SCALE, dp);
      if (len > LM_STEP_MAX) {
        db *= LM_STEP_MAX / len;
        dp *= LM_STEP_MAX / len;
      }
      const double b = pt.b + db, psi = pt.psi + dp;
      if (b < 0.0 || b > b_max || psi < 0.0 || psi > psi_max) break;
      mscr_reach_point next;
      evaluations++;
      if (!mscr_reach_point_eval(rod, b, psi, pt.t + pt.dtb * db + pt.dtp * dp, p, &next)) break;
      pt = next;
    }
    if (converged) {
      *cur = pt;
      lambda = ln;
      dl = fmin(1.0, 2.0 * dl);
    } else {
      dl *= 0.5;
    }
  }
  return 1;
}

static double best_distance(const mscr_reach_point *pt, double tx, double ty) { return hypot(pt->x - tx, pt->y - ty); }

/* The nearest tip to the target at a fixed field: Gauss-Newton on the field angle from pt (updated in place). */
static double nearest_at_field(const mscr_rod *rod, double tx, double ty, double b, double psi_max,
                               const mscr_params *p, mscr_reach_point *pt)
{
  mscr_reach_point cur;
  if (!mscr_reach_point_eval(rod, b, pt->psi, pt->t + pt->dtb * (b - pt->b), p, &cur)) return INFINITY;
  double err = hypot(cur.x - tx, cur.y - ty);
  for (int it = 0; it < 12; it++) {
    const double g = (cur.x - tx) * cur.xp + (cur.y - ty) * cur.yp, h = cur.xp * cur.xp + cur.yp * cur.yp;
    if (!(h > 0.0)) break;
    double dp = -g / h;
    if (fabs(dp) > LM_STEP_MAX) dp = copysign(LM_STEP_MAX, dp);
    int moved = 0;
    for (int half = 0; half < 6 && !moved; half++, dp *= 0.5) {
      const double psi = fmin(fmax(cur.psi + dp, 0.0), psi_max);
      mscr_reach_point next;
      if (psi != cur.psi && mscr_reach_point_eval(rod, b, psi, cur.t + cur.dtp * (psi - cur.psi), p, &next) &&
          hypot(next.x - tx, next.y - ty) < err) {
        cur = next;
        err = hypot(cur.x - tx, cur.y - ty);
        moved = 1;
      }
    }
    if (!moved || fabs(dp) < 1e-12) break;
  }
  *pt = cur;
  return err;
}

/* From a point of the search, the smallest field at which some field angle puts the tip within tol of the target.
 * Near the straight rod the tips of a long valley of (B1, psi) lie within a micrometre of each other, so the search
 * may stop anywhere along it: walk along the valley (the nearest tip at each field) toward the target first, then
 * down to the smallest field that still lands within tol. Returns 1 with *pt at that field when one is found. */
static int smallest_field(const mscr_rod *rod, double tx, double ty, double b_max, double psi_max, double tol,
                          const mscr_params *p, mscr_reach_point *pt)
{
  mscr_reach_point cur = *pt;
  double err = hypot(cur.x - tx, cur.y - ty);
  if (err > tol) {
    /* Walk in the field direction that brings the valley floor closer, with growing steps. */
    double step = 1e-5;
    int dir = 0;
    for (int it = 0; it < 40 && err > 0.5 * tol; it++) {
      int moved = 0;
      for (int d = (dir ? dir : 1); !moved && d >= -1; d -= 2) {
        if (dir && d != dir) break;
        const double b = fmin(fmax(cur.b + d * step, 0.0), b_max);
        mscr_reach_point next = cur;
        const double e = nearest_at_field(rod, tx, ty, b, psi_max, p, &next);
        if (e < err) {
          cur = next;
          err = e;
          dir = d;
          moved = 1;
        }
      }
      if (moved)
        step *= 2.0;
      else if (dir) {
        step *= 0.25;
        if (step < 1e-9) break;
      } else
        break;
    }
    if (err > tol) return 0;
  }
  /* An isolated solution stays: the tolerance only blurs its field by micro-teslas. In a valley, where a field
   * VALLEY_FIELD lower still lands, slide down by doubling steps and then bisect to VALLEY_FIELD_TOL. */
  mscr_reach_point probe = cur;
  if (cur.b < VALLEY_FIELD || nearest_at_field(rod, tx, ty, cur.b - VALLEY_FIELD, psi_max, p, &probe) > tol) {
    *pt = cur;
    return 1;
  }
  mscr_reach_point best = probe;
  double step = 2.0 * VALLEY_FIELD, lo = 0.0;
  while (best.b > 0.0) {
    const double b = fmax(best.b - step, 0.0);
    probe = best;
    if (nearest_at_field(rod, tx, ty, b, psi_max, p, &probe) > tol) {
      lo = b;
      break;
    }
    best = probe;
    step *= 2.0;
  }
  /* Regula falsi (Illinois) on d(B) - tol, the nearest tip's distance along the valley floor. */
  double hi = best.b, f_hi = best_distance(&best, tx, ty) - tol;
  mscr_reach_point at_lo = best;
  double f_lo = nearest_at_field(rod, tx, ty, lo, psi_max, p, &at_lo) - tol;
  int side = 0;
  while (hi - lo > VALLEY_FIELD_TOL && isfinite(f_lo)) {
    double mid = f_lo != f_hi ? hi - f_hi * (hi - lo) / (f_hi - f_lo) : 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) mid = 0.5 * (lo + hi);
    probe = best;
    const double f = nearest_at_field(rod, tx, ty, mid, psi_max, p, &probe) - tol;
    if (f <= 0.0) {
      best = probe;
      hi = mid;
      f_hi = f;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    } else {
      lo = mid;
      f_lo = f;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    }
  }
  *pt = best;
  return 1;
}

typedef struct {
  double b, psi, t, distance;
} seed;

static int seed_by_field(const void *a, const void *b)
{
  const seed *x = a, *y = b;
  return (x->b > y->b) - (x->b < y->b);
}

void mscr_reach_coarse_picture(const mscr_rod *rod, double tx, double ty, double b_max, double psi_max,
                               const mscr_params *p, mscr_scratch *ws, mscr_reach_coarse *out)
{
  mscr_params pc = *p;
  pc.elements = rod->n_voxels;
  const size_t nv = rod->n_voxels, ns = rod->n_shaft, per = (rod->n_elements - ns) / nv;
  /* The coarse rod has one element per voxel, with the voxels' stiffness and moment, behind a shaft of elements about
   * a voxel long; it and its scratch are the caller's scratch's, sized for as many elements as the rod has. */
  mscr_rod *c = ws->coarse_rod;
  mscr_scratch *w = ws->coarse;
  const double voxel = rod->length / (double)nv, shaft = (double)ns * rod->shaft_ds;
  const size_t ncs = ns > 0 ? (size_t)ceil(shaft / voxel * (1.0 - 1e-12)) : 0;
  c->n_voxels = nv;
  c->n_elements = ncs + nv;
  c->length = rod->length;
  c->ds = voxel;
  c->n_shaft = ncs;
  c->shaft_ds = ncs > 0 ? shaft / (double)ncs : 0.0;
  c->advance = rod->advance;
  c->offset = rod->offset;
  memcpy(c->phi, rod->phi, nv * sizeof *c->phi);
  c->scheme = rod->scheme;
  for (size_t i = 0; i < ncs; i++) {
    c->stiffness[i] = rod->stiffness[0];
    c->moment[i] = 0.0;
  }
  for (size_t v = 0; v < nv; v++) {
    const size_t e = ns + v * per;
    c->stiffness[ncs + v] = rod->stiffness[e];
    c->moment[ncs + v] = rod->moment[e];
  }
  mscr_rod_joints(c, 0, c->n_elements);
  const double unloaded_x = mscr_rod_unloaded_tip(rod);
  for (size_t j = 0; j < MSCR_REACH_COARSE_ANGLES; j++) {
    const double psi = psi_max * (double)j / (double)(MSCR_REACH_COARSE_ANGLES - 1);
    mscr_reach_coarse s = {.b = 0.0, .psi = psi, .t = 0.0, .distance = hypot(unloaded_x - tx, ty)};
    if (mscr_branch_trace(c, psi, b_max, &pc, w) == MSCR_OK) {
      mscr_direction dir;
      mscr_direction_set(&dir, psi);
      double px = unloaded_x, py = 0.0, pt = 0.0, pb = 0.0;
      for (size_t i = 0; i < w->path_len; i++) {
        const mscr_branch_point q = w->path[i];
        mscr_shot1 sh;
        mscr_shoot1(c, q.t, q.b, &dir, 0, NULL, &sh);
        if (q.b < 0.0 || q.b > b_max * (1.0 + 1e-12)) break;
        /* Nearest point of the segment from the previous tip to this one. */
        const double sx = sh.x - px, sy = sh.y - py, len2 = sx * sx + sy * sy;
        double u = len2 > 0.0 ? ((tx - px) * sx + (ty - py) * sy) / len2 : 0.0;
        u = fmin(fmax(u, 0.0), 1.0);
        const double d = hypot(px + u * sx - tx, py + u * sy - ty);
        if (d < s.distance) {
          s.distance = d;
          s.b = pb + u * (q.b - pb);
          s.t = pt + u * (q.t - pt);
        }
        px = sh.x;
        py = sh.y;
        pt = q.t;
        pb = q.b;
      }
    }
    out[j] = s;
  }
}

/* Seeds from the coarse picture: the local minima of the distance over the field angle are the separate candidates;
 * the search from each finds its own solution. */
static size_t coarse_seeds(const mscr_rod *rod, double tx, double ty, double b_max, double psi_max,
                           const mscr_params *p, mscr_scratch *ws, seed *out)
{
  mscr_reach_coarse per_angle[MSCR_REACH_COARSE_ANGLES];
  mscr_reach_coarse_picture(rod, tx, ty, b_max, psi_max, p, ws, per_angle);
  size_t n = 0;
  for (size_t j = 0; j < MSCR_REACH_COARSE_ANGLES && n < CANDIDATES_MAX; j++) {
    const double d = per_angle[j].distance;
    const int left = j == 0 || per_angle[j - 1].distance >= d;
    const int right = j + 1 == MSCR_REACH_COARSE_ANGLES || per_angle[j + 1].distance > d;
    if (left && right)
      out[n++] = (seed){.b = per_angle[j].b, .psi = per_angle[j].psi, .t = per_angle[j].t,
                        .distance = per_angle[j].distance};
  }
  qsort(out, n, sizeof *out, seed_by_field);
  return n;
}

mscr_status mscr_reach(const mscr_rod *rod, double target_x, double target_y, const mscr_reach_spec *s,
                       const mscr_params *p, mscr_scratch *w, mscr_reach_result *result, mscr_state *state)
{
  if (!rod || !s || !p || !w || !result || w->capacity < rod->n_elements) return MSCR_EINVAL;
  if (state && state->n_elements != rod->n_elements) return MSCR_EINVAL;
  if (!isfinite(target_x) || !isfinite(target_y)) return MSCR_EINVAL;
  const mscr_status checked = mscr_reach_spec_check(s, p, NULL, 0);
  if (checked != MSCR_OK) return checked;
  const int below = target_y < 0.0;
  const double ty = fabs(target_y), tx = target_x;
  const double psi_max = below ? PSI_BELOW_AXIS_MAX : M_PI;
  mscr_state *check = mscr_scratch_state(w, REACH_CHECK_STATE, rod->n_elements);

  memset(result, 0, sizeof *result);
  result->distance = INFINITY;
  result->guess = s->n_seeds > 0 ? MSCR_REACH_GUESS_SEEDS : MSCR_REACH_GUESS_BUILTIN;
  seed seeds[CANDIDATES_MAX];
  size_t n = 0;
  if (mscr_rod_is_inert(rod)) {
    /* No seeds: every field leaves the rod straight, and the unloaded tip below is the answer. */
  } else if (s->n_seeds > 0) {
    /* The caller's seeds, in the upper half plane of the mirrored problem. */
    for (size_t i = 0; i < s->n_seeds && n < CANDIDATES_MAX; i++) {
      const mscr_reach_seed *g = &s->seeds[i];
      const double psi = remainder(g->field_angle, 2.0 * M_PI);
      seeds[n].b = fmin(g->field, s->max_field);
      seeds[n].psi = fmin(fabs(psi), psi_max);
      seeds[n].t = (psi < 0.0) ? -g->tip_angle : g->tip_angle;
      seeds[n].distance = 0.0;
      n++;
    }
    qsort(seeds, n, sizeof *seeds, seed_by_field);
  } else {
    n = coarse_seeds(rod, tx, ty, s->max_field, psi_max, p, w, seeds);
  }
  int found = 0, beyond = 0;
  /* The unloaded tip is always reachable; it is the answer for an inert rod and the fallback nearest point. */
  result->field = 0.0;
  result->field_angle = 0.0;
  result->tip_x = mscr_rod_unloaded_tip(rod);
  result->tip_y = 0.0;
  result->tip_angle = 0.0;
  result->distance = hypot(result->tip_x - tx, ty);
  /* Seeds are in increasing field; each may lead to its own solution, and the smallest field wins. */
  for (size_t c = 0; c < n; c++) {
    if (found && seeds[c].b >= result->field) break;
    mscr_reach_point rp;
    if (!mscr_reach_point_eval(rod, seeds[c].b, seeds[c].psi, seeds[c].t, p, &rp)) continue;
    if (!reach_track(rod, tx, ty, &rp, s->max_field, psi_max, s->tolerance, p) &&
        !reach_search(rod, tx, ty, rp.b, rp.psi, rp.t, s->max_field, psi_max, s->tolerance, p, &rp))
      continue;
    /* A margin below the tolerance keeps the fresh ramp's rounding from pushing the answer over it. */
    smallest_field(rod, tx, ty, s->max_field, psi_max, 0.9 * s->tolerance, p, &rp);
    /* The answer in the caller's half plane, checked against a fresh ramp from B = 0. */
    const double psi = below ? -rp.psi : rp.psi;
    if (mscr_shape_solve(rod, rp.b, psi, p, w, check) != MSCR_OK) continue;
    const double cy = check->tip_y * (below ? -1.0 : 1.0);
    if (hypot(check->tip_x - rp.x, cy - rp.y) > fmax(s->tolerance, 1e-9) * 0.5) continue;
    double d = hypot(check->tip_x - target_x, check->tip_y - target_y);
    int hit = d <= s->tolerance;
    if (s->field_limit) {
      const double cap = mscr_field_cap(s->field_limit, s->max_field, psi, s->limit_azimuth);
      if (rp.b > cap) {
        /* Beyond the coils: this candidate's feasible tip is that of its field cut to the cap. */
        beyond = beyond || hit;
        if (mscr_shape_solve(rod, cap, psi, p, w, check) != MSCR_OK) continue;
        rp.b = cap;
        d = hypot(check->tip_x - target_x, check->tip_y - target_y);
        hit = d <= s->tolerance;
      }
    }
    if ((hit && (!found || rp.b < result->field)) || (!found && !hit && d < result->distance)) {
      found = found || hit;
      result->field = rp.b;
      result->field_angle = rp.b == 0.0 ? 0.0 : psi;
      result->tip_x = check->tip_x;
      result->tip_y = check->tip_y;
      result->tip_angle = check->tip_angle;
      result->distance = d;
      if (state) mscr_state_copy(state, check);
    }
  }
  if (!found && result->distance <= s->tolerance) found = 1;
  if (state && result->field == 0.0) {
    memset(state->theta, 0, rod->n_elements * sizeof *state->theta);
    mscr_shape_solve(rod, 0.0, 0.0, p, w, state);
  }
  result->reachable = found;
  return found ? MSCR_OK : beyond ? MSCR_ECURRENT : MSCR_EUNREACHABLE;
}

mscr_status mscr_reach_with_map(const mscr_rod *rod, const mscr_workspace_map *map, double target_x, double target_y,
                                const mscr_reach_spec *s, const mscr_params *p, mscr_scratch *w,
                                mscr_reach_result *result, mscr_state *state)
{
  if (!rod || !s || !p || !w || !result || w->capacity < rod->n_elements) return MSCR_EINVAL;
  mscr_reach_spec builtin = *s;
  builtin.seeds = NULL;
  builtin.n_seeds = 0;
  const mscr_status checked = mscr_reach_spec_check(&builtin, p, NULL, 0);
  if (checked != MSCR_OK) return checked;
  const mscr_workspace_map_sample *nearest =
      map && !map->inert ? mscr_workspace_map_nearest(map, target_x, target_y) : NULL;
  if (!nearest) return mscr_reach(rod, target_x, target_y, &builtin, p, w, result, state);

  const mscr_reach_seed seed = {
      .field = nearest->field, .field_angle = nearest->field_angle, .tip_angle = nearest->tip_angle};
  mscr_reach_spec seeded = builtin;
  seeded.seeds = &seed;
  seeded.n_seeds = 1;
  const mscr_status st = mscr_reach(rod, target_x, target_y, &seeded, p, w, result, state);
  if (st != MSCR_OK && st != MSCR_EUNREACHABLE && st != MSCR_ECURRENT) return st;
  result->guess = MSCR_REACH_GUESS_MAP;
  if (st == MSCR_OK) return st;
  /* A target reached beyond the limit is inside the set: the built-in guesses may find a feasible answer. */
  const int inside = st == MSCR_ECURRENT || mscr_workspace_map_contains(map, target_x, target_y);
  if (!inside && !(mscr_workspace_map_boundary_distance(map, target_x, target_y) <= s->map_retry_margin * map->cell))
    return st;
  /* The retry's state goes to the scratch, so that the seeded answer's stays in `state` should it be kept. */
  mscr_state *retry_state = state ? mscr_scratch_state(w, REACH_RETRY_STATE, rod->n_elements) : NULL;
  mscr_reach_result retry;
  const mscr_status rst = mscr_reach(rod, target_x, target_y, &builtin, p, w, &retry, retry_state);
  /* A hit over a miss; reached beyond the limit over not reached; else the nearer tip of the same status. */
  const int better = rst == MSCR_OK || (rst == MSCR_ECURRENT && st == MSCR_EUNREACHABLE) ||
                     (rst == st && retry.distance < result->distance);
  if (!better) return st;
  *result = retry;
  result->guess = MSCR_REACH_GUESS_MAP_RETRIED;
  if (state) mscr_state_copy(state, retry_state);
  return rst;
}
