/* Reach in space: the planar reach in the target's bending plane, over a range of advances, with or without the
 * condition that the answer can press with a force. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "advance.h"
#include "mscr/mscr_catheter.h"
#include "mscr/mscr_force.h"
#include "mscr/mscr_space.h"
#include "reach_point.h"
#include "solver.h"
#include "why.h"

/* Golden-section steps refining the best advance between its neighbouring samples: each shrinks the bracket by
 * 0.618, so 10 steps leave 1 % of a sample spacing; while no answer counts, up to 48 (a bracket of 1e-10 of it). */
enum { GOLDEN_STEPS = 10, GOLDEN_STEPS_MAX = 48 };
/* Local minima of the sampled objective refined at the most before the search gives up on a counted answer. */
enum { REFINE_ROUNDS = 3 };
/* Two fields closer than this [T] are a tie, which the smaller advance wins. */
static const double FIELD_TIE = 1e-12;

void mscr_space_reach_spec_default(mscr_space_reach_spec *s, const mscr_material *m)
{
  mscr_reach_spec_default(&s->reach);
  s->advance_min = 0.0;
  s->advance_max = 0.0;
  mscr_shaft_default(&s->shaft, m);
  s->press_force = 0.0;
  s->advance_samples = 6;
}

/* One advance tried: the planar answer there and, with a press force, what pressing from it gives. */
typedef struct {
  int valid;     /* the reach ran (a failed solve leaves it 0) */
  int reachable; /* the tip on the target */
  int pressable; /* and it presses with the force (always 1 without one) */
  double advance, field, field_angle, tip_x, tip_y, tip_angle, distance;
  double press_field, press_force;
} candidate;

typedef struct {
  const mscr_rod *base;
  mscr_catheter *kit; /* the rod at the advance evaluated, its scratch and state; its slots 0 and 1 for the curve */
  const mscr_space_reach_spec *s;
  const mscr_params *p;
  double x, y; /* the target in its bending plane */
  double azimuth; /* [rad] of that plane */
  int beyond;   /* some advance reached the target only beyond the navigation system's field limit */
  int press_beyond; /* some answer pressed with the force only beyond that limit */
  unsigned reaches;
  mscr_status failure; /* the first status other than OK, unreachable or unattainable */
} search;

/* The order of answers as one number, smaller is better: a counted answer (reachable, and pressing when a force is
 * asked for) by its field [T]; one that reaches but does not press by the force it lacks, above every field; one that
 * does not reach by its distance to the target, above those. The offsets keep the three apart (fields are below
 * 1 T, forces below 10 N). */
static double objective(const candidate *c, double press)
{
  if (!c->valid) return INFINITY;
  if (c->reachable && c->pressable) return c->field;
  if (c->reachable) return 10.0 + fmax(press - c->press_force, 0.0);
  return 100.0 + c->distance;
}

/* 1 when a is a better answer than b: a smaller objective, ties (fields within FIELD_TIE) to the smaller advance. */
static int better(const candidate *a, const candidate *b, double press)
{
  const double fa = objective(a, press), fb = objective(b, press);
  if (isinf(fb)) return !isinf(fa);
  if (fabs(fa - fb) > FIELD_TIE) return fa < fb;
  return a->advance < b->advance;
}

/* The planar reach at advance a, seeded from `from` when it is a valid reachable answer. */
static candidate evaluate(search *S, double a, const candidate *from)
{
  candidate c = {.valid = 0, .advance = a};
  mscr_status set = mscr_catheter_set_advance(S->kit, a, NULL, 0);
  if (set != MSCR_OK) {
    if (S->failure == MSCR_OK) S->failure = set;
    return c;
  }
  const mscr_rod *rod = S->kit->rod;
  mscr_scratch *w = S->kit->scratch;
  mscr_state *state = S->kit->free_state;
  mscr_reach_spec spec = S->s->reach;
  mscr_reach_seed seed;
  spec.seeds = NULL;
  spec.n_seeds = 0;
  spec.limit_azimuth = S->azimuth;
  if (from && from->valid && from->reachable) {
    seed = (mscr_reach_seed){.field = from->field, .field_angle = from->field_angle, .tip_angle = from->tip_angle};
    spec.seeds = &seed;
    spec.n_seeds = 1;
  }
  mscr_reach_result r;
  mscr_status st = mscr_reach(rod, S->x, S->y, &spec, S->p, w, &r, state);
  S->reaches++;
  if (st != MSCR_OK && spec.n_seeds > 0) {
    /* The neighbour's answer did not carry over: start afresh. */
    spec.seeds = NULL;
    spec.n_seeds = 0;
    st = mscr_reach(rod, S->x, S->y, &spec, S->p, w, &r, state);
    S->reaches++;
  }
  if (st != MSCR_OK && st != MSCR_EUNREACHABLE && st != MSCR_ECURRENT) {
    if (S->failure == MSCR_OK) S->failure = st;
    return c;
  }
  if (st == MSCR_ECURRENT) S->beyond = 1;
  c.valid = 1;
  c.reachable = st == MSCR_OK;
  c.field = r.field;
  c.field_angle = r.field_angle;
  c.tip_x = r.tip_x;
  c.tip_y = r.tip_y;
  c.tip_angle = r.tip_angle;
  c.distance = r.distance;
  c.pressable = 1;
  if (S->s->press_force > 0.0 && c.reachable) {
    mscr_force_result fr;
    const mscr_status fs = mscr_force_within(rod, state, S->s->press_force, S->s->reach.max_field,
                                             S->s->reach.field_limit, S->azimuth, S->p, w, &fr, NULL);
    const int answered = fs == MSCR_OK || fs == MSCR_EUNATTAINABLE || fs == MSCR_ECURRENT;
    if (fs == MSCR_ECURRENT) S->press_beyond = 1;
    c.pressable = fs == MSCR_OK;
    c.press_field = fr.field2;
    c.press_force = answered ? fr.force : 0.0;
    if (!answered) c.press_field = NAN;
  }
  return c;
}

/* Golden-section search for the best answer (objective) over [lo, hi] around best. */
static void refine(search *S, double lo, double hi, candidate *best)
{
  const double press = S->s->press_force;
  const double g = 0.5 * (sqrt(5.0) - 1.0);
  double a = lo, b = hi;
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  candidate c1 = evaluate(S, x1, best), c2 = evaluate(S, x2, best);
  /* While no answer counts yet, the search goes on until the bracket is as narrow as the reach's tolerance: near the
   * axis the tip moves with the advance about one to one, so a target reachable in a narrow range of advances needs
   * them to that precision. */
  const double narrow = S->s->reach.tolerance;
  for (int i = 0; i < GOLDEN_STEPS_MAX; i++) {
    if (i >= GOLDEN_STEPS && ((best->reachable && best->pressable) || b - a < narrow)) break;
    if (better(&c1, best, press)) *best = c1;
    if (better(&c2, best, press)) *best = c2;
    /* Keep the half whose inner point is better. */
    if (better(&c1, &c2, press)) {
      b = x2;
      x2 = x1;
      c2 = c1;
      x1 = b - g * (b - a);
      c1 = evaluate(S, x1, best);
    } else {
      a = x1;
      x1 = x2;
      c1 = c2;
      x2 = a + g * (b - a);
      c2 = evaluate(S, x2, best);
    }
  }
  if (better(&c1, best, press)) *best = c1;
  if (better(&c2, best, press)) *best = c2;
}

/* The curve of solutions over a range of advances.
 *
 * With the advance free the unknowns are (B1, psi, s) and the tip on the target is two equations, so the solutions
 * form curves, and the answer is their point of smallest field. The reachable set of one advance is a thin crescent,
 * so a target is typically reachable only over a narrow window of advances, which samples of the range miss; the
 * curve finds it. From a first solution (or the nearest tip of one advance, pulled onto the target by a homotopy in
 * all three unknowns) the search steps along the curve's tangent (the cross product of the rows of the tip's
 * Jacobian) in the direction in which the field falls, and corrects back onto the curve by minimum-norm Newton
 * steps. It stops where the field no longer falls (a minimum within the range, located by halving the step) or where
 * a bound stops the curve (an end of the range, psi = 0 or pi, B1 = 0). Along the curve the state is carried
 * continuously, so it stays on its branch; the planar reach at the final advance then confirms the answer against a
 * fresh ramp from zero. The work is in the upper half of the bending plane (a target below the axis is mirrored, as
 * in the planar reach). */

/* Scales of the unknowns in the curve's geometry: 10 mT and 10 mm weigh as much as 1 rad of field angle. */
static const double CURVE_FIELD_SCALE = 0.01, CURVE_ADVANCE_SCALE = 0.01;
/* [m] the finite-difference step of the tip's derivative in the advance, within one count of shaft elements. */
static const double CURVE_ADVANCE_STEP = 1e-7;
/* Steps of the search along the curve (scaled arc length): first, largest, smallest before it stops. */
static const double CURVE_STEP_FIRST = 0.02, CURVE_STEP_MAX = 0.2, CURVE_STEP_MIN = 1e-7;
/* Largest move of one step of the homotopy onto the target (scaled): a longer one has jumped to another part of the
 * solutions (typically when a bound holds the advance and the field angle and field go far to make up for it), and
 * the step is halved. */
static const double CURVE_TRACK_JUMP = 0.25;
/* Largest Newton step back onto the curve (scaled), and the iterations allowed. */
static const double CURVE_CORRECT_MAX = 0.1;
enum { CURVE_CORRECT_ITER = 8, CURVE_WALK_MAX = 200, CURVE_TRACK_MAX = 200 };
/* Upper bound of psi in the mirrored problem (the planar reach's: psi = pi buckles upward by convention). */
static const double CURVE_PSI_MAX = M_PI - 1e-7;

enum { VAR_FIELD = 1u, VAR_ANGLE = 2u, VAR_ADVANCE = 4u };

typedef struct {
  mscr_reach_point pt; /* the step-1 state at (b, psi) of the rod advanced by s, in the upper half plane */
  double s;            /* [m] */
  double xs, ys;       /* [1] d(tip)/d(s) along the equilibrium at fixed (b, psi) */
  double dts;          /* [rad/m] d(t)/d(s) */
} curve_point;

typedef struct {
  search *S;
  double tx, ty;       /* [m] the target in the upper half plane */
  double lo, hi;       /* [m] the range of advances */
  double psi_max;      /* [rad] */
  double b_max;        /* [T] */
} curve;

/* The state at (b, psi, s) by Newton on the tip angle from guess, with the tip's derivatives in all three. */
static int curve_eval(curve *C, double b, double psi, double s, double guess, curve_point *o)
{
  search *S = C->S;
  const mscr_shaft *shaft = &S->s->shaft;
  double h = CURVE_ADVANCE_STEP;
  /* At s = 0 the derivative is the one from the right (a first shaft element of length h); elsewhere the step stays
   * within the range and within one count of shaft elements. */
  if (s > 0.0 &&
      (s + h > C->hi || mscr_rod_elements_at(S->base, shaft, s + h) != mscr_rod_elements_at(S->base, shaft, s)))
    h = -h;
  if (!(s >= 0.0 && s <= C->hi)) return 0;
  const mscr_rod *rod = mscr_catheter_slot_rod(S->kit, 0, s), *near = mscr_catheter_slot_rod(S->kit, 1, s + h);
  if (!mscr_reach_point_eval(rod, b, psi, guess, S->p, &o->pt)) return 0;
  mscr_direction dir;
  mscr_direction_set(&dir, psi);
  mscr_shot1 shot;
  mscr_shoot1(near, o->pt.t, b, &dir, 0, NULL, &shot);
  o->s = s;
  o->dts = -(shot.r - o->pt.r) / h / o->pt.rt;
  o->xs = (shot.x - o->pt.x) / h + o->pt.xt * o->dts;
  o->ys = (shot.y - o->pt.y) / h + o->pt.yt * o->dts;
  return isfinite(o->xs) && isfinite(o->ys) && isfinite(o->dts);
}

/* The tip's Jacobian in the scaled unknowns (field, angle, advance), with the held ones' columns zero. */
static void curve_jacobian(const curve_point *c, unsigned held, double j[2][3])
{
  j[0][0] = c->pt.xb * CURVE_FIELD_SCALE;
  j[1][0] = c->pt.yb * CURVE_FIELD_SCALE;
  j[0][1] = c->pt.xp;
  j[1][1] = c->pt.yp;
  j[0][2] = c->xs * CURVE_ADVANCE_SCALE;
  j[1][2] = c->ys * CURVE_ADVANCE_SCALE;
  for (unsigned k = 0; k < 3; k++)
    if (held & (1u << k)) j[0][k] = j[1][k] = 0.0;
}

/* Newton onto the tip (gx, gy) from (b, psi, s), by the smallest step in the scaled unknowns each time, the held ones
 * fixed. 1 with *o there within tol. */
static int curve_correct(curve *C, double gx, double gy, double b, double psi, double s, double guess, unsigned held,
                         double tol, curve_point *o)
{
  curve_point cur;
  if (!curve_eval(C, b, psi, s, guess, &cur)) return 0;
  for (int it = 0; it <= CURVE_CORRECT_ITER; it++) {
    const double ex = cur.pt.x - gx, ey = cur.pt.y - gy;
    if (hypot(ex, ey) <= tol) {
      *o = cur;
      return 1;
    }
    if (it == CURVE_CORRECT_ITER) break;
    /* The smallest step; an unknown it would push out of its bounds is held where it is (an active set). */
    const double lower[3] = {0.0, 0.0, C->lo}, upper[3] = {C->b_max, C->psi_max, C->hi};
    const double at[3] = {cur.pt.b, cur.pt.psi, cur.s}, scale[3] = {CURVE_FIELD_SCALE, 1.0, CURVE_ADVANCE_SCALE};
    double du[3];
    unsigned active = held;
    for (int pass = 0;; pass++) {
      if (pass == 3) return 0;
      double j[2][3];
      curve_jacobian(&cur, active, j);
      const double a11 = j[0][0] * j[0][0] + j[0][1] * j[0][1] + j[0][2] * j[0][2];
      const double a12 = j[0][0] * j[1][0] + j[0][1] * j[1][1] + j[0][2] * j[1][2];
      const double a22 = j[1][0] * j[1][0] + j[1][1] * j[1][1] + j[1][2] * j[1][2];
      const double det = a11 * a22 - a12 * a12;
      if (!(det > 1e-14 * a11 * a22)) return 0;
      const double w1 = (a22 * ex - a12 * ey) / det, w2 = (a11 * ey - a12 * ex) / det;
      unsigned out = 0;
      for (unsigned k = 0; k < 3; k++) {
        du[k] = -(j[0][k] * w1 + j[1][k] * w2);
        const double to = at[k] + du[k] * scale[k];
        if (to < lower[k] || to > upper[k]) out |= 1u << k;
      }
      if (!out) break;
      active |= out;
    }
    if (sqrt(du[0] * du[0] + du[1] * du[1] + du[2] * du[2]) > CURVE_CORRECT_MAX) return 0;
    const double db = du[0] * CURVE_FIELD_SCALE, dp = du[1], da = du[2] * CURVE_ADVANCE_SCALE;
    const double nb = cur.pt.b + db, np = cur.pt.psi + dp, na = cur.s + da;
    const double t = cur.pt.t + cur.pt.dtb * db + cur.pt.dtp * dp + cur.dts * da;
    if (!curve_eval(C, nb, np, na, t, &cur)) return 0;
  }
  return 0;
}

/* The distance of two points in the scaled unknowns. */
static double curve_distance(const curve_point *a, const curve_point *b)
{
  const double db = (a->pt.b - b->pt.b) / CURVE_FIELD_SCALE, dp = a->pt.psi - b->pt.psi,
               da = (a->s - b->s) / CURVE_ADVANCE_SCALE;
  return sqrt(db * db + dp * dp + da * da);
}

/* From the state c of the rod advanced by c->s, onto the target: the goal moves from c's tip to the target in steps
 * that each Newton step follows (as the planar reach's homotopy does, with the advance free as well). */
static int curve_track(curve *C, curve_point *c, double tol)
{
  const double x0 = c->pt.x, y0 = c->pt.y;
  double lambda = 0.0, dl = 1.0;
  unsigned tries = 0;
  while (lambda < 1.0) {
    if (dl < 1e-4 || ++tries > CURVE_TRACK_MAX) return 0;
    const double ln = fmin(1.0, lambda + dl);
    const double gx = x0 + ln * (C->tx - x0), gy = y0 + ln * (C->ty - y0);
    curve_point next;
    if (curve_correct(C, gx, gy, c->pt.b, c->pt.psi, c->s, c->pt.t, 0, ln == 1.0 ? tol : 10.0 * tol, &next) &&
        curve_distance(c, &next) <= CURVE_TRACK_JUMP) {
      *c = next;
      lambda = ln;
      dl = fmin(1.0, 2.0 * dl);
    } else {
      dl *= 0.5;
    }
  }
  return 1;
}

/* Along the curve through the solution c, toward smaller fields, to the smallest one this branch of it reaches (see
 * above). c is updated in place. */
/* The unit tangent n of the curve at c (scaled unknowns) in the direction in which the field falls; 0 where the
 * tangent is not defined or the field does not change along it. */
static int curve_descent(const curve_point *c, double n[3])
{
  double j[2][3];
  curve_jacobian(c, 0, j);
  n[0] = j[0][1] * j[1][2] - j[0][2] * j[1][1];
  n[1] = j[0][2] * j[1][0] - j[0][0] * j[1][2];
  n[2] = j[0][0] * j[1][1] - j[0][1] * j[1][0];
  const double norm = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(norm > 0.0) || !isfinite(norm) || n[0] == 0.0) return 0;
  const double sign = n[0] > 0.0 ? -1.0 : 1.0;
  for (int k = 0; k < 3; k++)
    n[k] *= sign / norm;
  return 1;
}

static void curve_walk(curve *C, curve_point *c, double tol)
{
  double h = CURVE_STEP_FIRST;
  for (int it = 0; it < CURVE_WALK_MAX && h >= CURVE_STEP_MIN; it++) {
    double n[3];
    if (c->pt.b == 0.0 || !curve_descent(c, n)) return;
    /* The step, shortened to the first bound it would cross; that unknown is then held at the bound. */
    const double u[3] = {c->pt.b / CURVE_FIELD_SCALE, c->pt.psi, c->s / CURVE_ADVANCE_SCALE};
    const double lower[3] = {0.0, 0.0, C->lo / CURVE_ADVANCE_SCALE};
    const double upper[3] = {C->b_max / CURVE_FIELD_SCALE, C->psi_max, C->hi / CURVE_ADVANCE_SCALE};
    double step = h;
    unsigned held = 0;
    for (unsigned k = 0; k < 3; k++) {
      const double to = u[k] + step * n[k];
      if (to < lower[k] || to > upper[k]) {
        step = ((to < lower[k] ? lower[k] : upper[k]) - u[k]) / n[k];
        held = 1u << k;
      }
    }
    double v[3];
    for (unsigned k = 0; k < 3; k++)
      v[k] = held == (1u << k) ? (n[k] < 0.0 ? lower[k] : upper[k]) : u[k] + step * n[k];
    const double b = v[0] * CURVE_FIELD_SCALE, psi = v[1], s = v[2] * CURVE_ADVANCE_SCALE;
    const double t = c->pt.t + c->pt.dtb * (b - c->pt.b) + c->pt.dtp * (psi - c->pt.psi) + c->dts * (s - c->s);
    curve_point next;
    if (!curve_correct(C, C->tx, C->ty, b, psi, s, t, held, tol, &next) || !(next.pt.b < c->pt.b)) {
      h = 0.5 * step; /* a failed correction, or past the minimum */
      continue;
    }
    if (held) {
      /* The curve meets a bound here. Where the field still falls beyond it, this is the end (with one unknown fixed
       * the solution is isolated); where it falls back inside, the step has passed a minimum on the way. */
      double m[3];
      unsigned k = 0;
      while (held != 1u << k) k++;
      const int inward = curve_descent(&next, m) && (n[k] < 0.0 ? m[k] > 0.0 : m[k] < 0.0);
      if (inward) {
        h = 0.5 * step;
        continue;
      }
      *c = next;
      return;
    }
    *c = next;
    h = fmin(2.0 * h, CURVE_STEP_MAX);
  }
}

/* The curve's answer is suspect, and the samples of the range are searched as well, when its field exceeds the
 * smallest field of the coarse picture's starts by more than this ratio and margin [T]: the curve may have been
 * pulled onto other solutions than the ones the coarse picture saw. */
static const double CURVE_SUSPECT_RATIO = 1.5, CURVE_SUSPECT_FIELD = 1e-3;
/* [1] how far a start at an end of the range moves inward, in sample spacings. */
static const double CURVE_END_SHIFT = 0.25;
/* Starts of the curve tried at the most, and the coarse picture's distance [m] beyond which a start is not tried. */
enum { CURVE_STARTS_MAX = 3 };
static const double CURVE_START_DISTANCE = 0.003;

typedef struct {
  double s;              /* [m] the sample's advance */
  mscr_reach_coarse c;   /* its coarse picture's nearest point at one field angle */
} curve_start;

static int start_by_distance(const void *a, const void *b)
{
  const curve_start *x = a, *y = b;
  return (x->c.distance > y->c.distance) - (x->c.distance < y->c.distance);
}

/* The fast path over [lo, hi]: the coarse picture of the workspace at n advances spread over the range, and from its
 * nearest points (the local minima of the distance over advance and field angle, nearest first) the curve of
 * solutions of the full rod, tracked onto the target and followed to its smallest field; the best is confirmed by
 * the planar reach at its advance. A candidate that is not valid when no start leads to a solution. */
static candidate curve_search(search *S, double lo, double hi, unsigned n, double *coarse_field)
{
  *coarse_field = INFINITY;
  candidate best = {.valid = 0};
  const int below = S->y < 0.0;
  curve C = {.S = S, .tx = S->x, .ty = fabs(S->y), .lo = lo, .hi = hi, .psi_max = CURVE_PSI_MAX,
             .b_max = S->s->reach.max_field};
  enum { A = MSCR_REACH_COARSE_ANGLES };
  /* The picture of advance i at field angle j is picture[i * A + j]. */
  mscr_reach_coarse *picture = malloc((size_t)n * A * sizeof *picture);
  curve_start *starts = malloc((size_t)n * A * sizeof *starts);
  if (!picture || !starts) goto done;
  for (unsigned i = 0; i < n; i++) {
    const double a = lo + (hi - lo) * (double)i / (double)(n - 1);
    if (mscr_catheter_set_advance(S->kit, a, NULL, 0) != MSCR_OK) goto done;
    mscr_reach_coarse_picture(S->kit->rod, C.tx, C.ty, C.b_max, C.psi_max, S->p, S->kit->scratch,
                              picture + (size_t)i * A);
  }
  /* The local minima of the picture's distance over the grid of advances and field angles. */
  size_t n_starts = 0;
  for (unsigned i = 0; i < n; i++)
    for (unsigned j = 0; j < A; j++) {
      const mscr_reach_coarse *q = picture + (size_t)i * A + j;
      const double d = q->distance;
      if (!(d <= CURVE_START_DISTANCE) || q->b == 0.0) continue;
      const int minimum = (i == 0 || q[-A].distance >= d) && (i + 1 == n || q[A].distance > d) &&
                          (j == 0 || q[-1].distance >= d) && (j + 1 == A || q[1].distance > d);
      if (minimum)
      {
        /* A start at an end of the range moves a quarter of the spacing inward: there the bound would hold the
         * advance while the track pulls the tip onto the target, and the field and angle alone would make up for
         * it, far from the solutions of small field just inside the range. */
        const double spacing = (hi - lo) / (double)(n - 1);
        const double a = i == 0 ? lo + CURVE_END_SHIFT * spacing
                         : i + 1 == n ? hi - CURVE_END_SHIFT * spacing
                                      : lo + spacing * (double)i;
        starts[n_starts++] = (curve_start){.s = a, .c = *q};
      }
    }
  qsort(starts, n_starts, sizeof *starts, start_by_distance);
  const double tol = 0.1 * S->s->reach.tolerance;
  curve_point found = {.s = 0.0};
  int any = 0;
  for (size_t k = 0; k < n_starts && k < CURVE_STARTS_MAX; k++) {
    *coarse_field = fmin(*coarse_field, starts[k].c.b);
    curve_point c;
    if (!curve_eval(&C, starts[k].c.b, starts[k].c.psi, starts[k].s, starts[k].c.t, &c)) continue;
    if (!curve_track(&C, &c, tol)) continue;
    curve_walk(&C, &c, tol);
    if (!any || c.pt.b < found.pt.b) found = c;
    any = 1;
  }
  if (any) {
    const candidate seed = {.valid = 1, .reachable = 1, .advance = found.s, .field = found.pt.b,
                            .field_angle = below ? -found.pt.psi : found.pt.psi,
                            .tip_angle = below ? -found.pt.t : found.pt.t};
    best = evaluate(S, found.s, &seed);
  }
done:
  free(starts);
  free(picture);
  return best;
}

mscr_status mscr_space_reach_spec_check(const mscr_space_reach_spec *s, const mscr_params *p, char *why,
                                        size_t why_size)
{
  mscr_status st;
  if (!s || !p) return mscr_why(MSCR_EINVAL, why, why_size, "a NULL space reach spec or parameters");
  if (!isfinite(s->advance_min) || !isfinite(s->advance_max) || s->advance_min < 0.0 || s->advance_max < s->advance_min)
    return mscr_why(MSCR_EINVAL, why, why_size, "the advance range must satisfy 0 <= min <= max (got %g, %g m)",
                    s->advance_min, s->advance_max);
  if (!isfinite(s->press_force) || s->press_force < 0.0)
    return mscr_why(MSCR_EINVAL, why, why_size, "the press force must be finite and >= 0 (got %g N)", s->press_force);
  if (s->advance_samples < 2 || s->advance_samples > MSCR_SPACE_REACH_SAMPLES_MAX)
    return mscr_why(MSCR_EINVAL, why, why_size, "advance_samples must be in [2, %d] (got %u)",
                    MSCR_SPACE_REACH_SAMPLES_MAX, s->advance_samples);
  if ((st = mscr_shaft_check(&s->shaft, why, why_size)) != MSCR_OK) return st;
  /* The planar reach's own checks, its seeds aside (they are not used here). */
  mscr_reach_spec planar = s->reach;
  planar.seeds = NULL;
  planar.n_seeds = 0;
  return mscr_reach_spec_check(&planar, p, why, why_size);
}

/* mscr_space_reach on the kit, its arguments checked. */
static mscr_status space_reach(const mscr_rod *rod, mscr_catheter *kit, const double target[3],
                               const mscr_space_reach_spec *s, const mscr_params *p, mscr_space_reach_result *result,
                               char *why, size_t why_size)
{
  double azimuth;
  search S = {.base = rod, .kit = kit, .s = s, .p = p, .reaches = 0, .failure = MSCR_OK};
  mscr_space_plane_of(target, &S.x, &S.y, &azimuth);
  S.azimuth = azimuth;
  candidate best = {.valid = 0};
  int suspect = 0;
  const double lo = s->advance_min, hi = s->advance_max;
  if (hi == lo) {
    best = evaluate(&S, lo, NULL);
  } else {
    /* First the curve of solutions; the samples of the range below when it gives no counted answer. */
    double coarse_field = INFINITY;
    best = curve_search(&S, lo, hi, 2 * s->advance_samples - 1, &coarse_field);
    suspect = best.valid && best.field > CURVE_SUSPECT_RATIO * coarse_field + CURVE_SUSPECT_FIELD;
  }
  if (hi != lo && (suspect || !(best.valid && best.reachable && best.pressable))) {
    /* The samples, and the advance that puts the unloaded tip at the target's x (the answer with no field for a
     * target on the axis). */
    const unsigned n = s->advance_samples;
    const double step = (hi - lo) / (double)(n - 1);
    candidate prev = {.valid = 0}, sampled[MSCR_SPACE_REACH_SAMPLES_MAX];
    for (unsigned i = 0; i < n; i++) {
      sampled[i] = evaluate(&S, lo + step * (double)i, &prev);
      if (better(&sampled[i], &best, s->press_force)) best = sampled[i];
      prev = sampled[i];
    }
    const double on_axis = S.x - rod->length;
    if (on_axis > lo && on_axis < hi) {
      const candidate c = evaluate(&S, on_axis, &best);
      if (better(&c, &best, s->press_force)) best = c;
    }
    /* Refine around the local minima of the sampled objective, best first, until one gives a counted answer; the
     * best answer overall stands. Nothing to refine when the best is the field-free answer. */
    for (unsigned round = 0; round < REFINE_ROUNDS; round++) {
      if (best.valid && best.reachable && best.pressable && best.field == 0.0) break;
      unsigned pick = n;
      for (unsigned i = 0; i < n; i++) {
        const double f = objective(&sampled[i], s->press_force);
        const int minimum = isfinite(f) && (i == 0 || f <= objective(&sampled[i - 1], s->press_force)) &&
                            (i + 1 == n || f <= objective(&sampled[i + 1], s->press_force));
        if (minimum && (pick == n || better(&sampled[i], &sampled[pick], s->press_force))) pick = i;
      }
      if (pick == n) break;
      candidate local = sampled[pick];
      refine(&S, fmax(lo, local.advance - step), fmin(hi, local.advance + step), &local);
      if (better(&local, &best, s->press_force)) best = local;
      sampled[pick].valid = 0; /* not again */
      if (best.reachable && best.pressable) break;
    }
  }
  result->reaches = S.reaches;
  if (!best.valid)
    return mscr_why(S.failure != MSCR_OK ? S.failure : MSCR_EMAXITER, why, why_size,
                    "no advance in the range could be solved");
  result->reachable = best.reachable;
  result->pressable = best.reachable && best.pressable && s->press_force > 0.0;
  result->field = best.field;
  result->field_angle = best.field_angle;
  result->azimuth = azimuth;
  mscr_space_field_vector(best.field, best.field_angle, azimuth, result->field_vector);
  result->advance = best.advance;
  mscr_space_from_plane(best.tip_x, best.tip_y, azimuth, result->tip);
  result->tip_angle = best.tip_angle;
  result->distance = best.distance;
  result->press_field = s->press_force > 0.0 ? best.press_field : 0.0;
  result->press_force = s->press_force > 0.0 ? best.press_force : 0.0;
  if (!best.reachable) return S.beyond ? MSCR_ECURRENT : MSCR_EUNREACHABLE;
  if (s->press_force > 0.0 && !best.pressable) return S.press_beyond ? MSCR_ECURRENT : MSCR_EUNATTAINABLE;
  return MSCR_OK;
}

mscr_status mscr_space_reach(const mscr_rod *rod, const double target[3], const mscr_space_reach_spec *s,
                             const mscr_params *p, mscr_space_reach_result *result, char *why, size_t why_size)
{
  mscr_status st;
  if (!rod || !target || !s || !p || !result) return mscr_why(MSCR_EINVAL, why, why_size, "a NULL argument");
  memset(result, 0, sizeof *result);
  if ((st = mscr_space_reach_spec_check(s, p, why, why_size)) != MSCR_OK) return st;
  const double s_max = MSCR_ADVANCE_MAX_LENGTHS * rod->length;
  if (s->advance_max > s_max)
    return mscr_why(MSCR_EINVAL, why, why_size, "the advance range ends above %g m (got %g m)", s_max, s->advance_max);
  if ((st = mscr_catheter_check(rod, &s->shaft, s->advance_max, why, why_size)) != MSCR_OK) return st;
  mscr_catheter *kit = mscr_catheter_alloc(rod, &s->shaft, s->advance_max);
  if (!kit) return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
  st = mscr_space_reach_on_kit(kit, target, s, p, result, why, why_size);
  mscr_catheter_free(kit);
  return st;
}

mscr_status mscr_space_reach_on_kit(mscr_catheter *c, const double target[3], const mscr_space_reach_spec *s,
                                    const mscr_params *p, mscr_space_reach_result *result, char *why, size_t why_size)
{
  mscr_status st;
  if (!c || !target || !s || !p || !result) return mscr_why(MSCR_EINVAL, why, why_size, "a NULL argument");
  memset(result, 0, sizeof *result);
  if ((st = mscr_space_reach_spec_check(s, p, why, why_size)) != MSCR_OK) return st;
  if ((st = mscr_catheter_fits(c, &s->shaft, s->advance_max, "the spec", why, why_size)) != MSCR_OK) return st;
  if (!isfinite(target[0]) || !isfinite(target[1]) || !isfinite(target[2]))
    return mscr_why(MSCR_EINVAL, why, why_size, "the target must be finite (got %g, %g, %g m)", target[0], target[1],
                    target[2]);
  if (sqrt(target[0] * target[0] + target[1] * target[1] + target[2] * target[2]) <= s->reach.tolerance)
    return mscr_why(MSCR_EINVAL, why, why_size, "the target is on the clamp");
  return space_reach(c->plain_, c, target, s, p, result, why, why_size);
}
