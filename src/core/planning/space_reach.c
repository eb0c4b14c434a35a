/* Reach in space: the planar reach in the target's bending plane, over a range of advances, with or without the
 * condition that the answer can press with a force. */
#include <math.h>
#include <string.h>

#include "mscr/mscr_force.h"
#include "mscr/mscr_space.h"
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
  const mscr_space_reach_spec *s;
  const mscr_params *p;
  double x, y; /* the target in its bending plane */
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
  mscr_rod *rod = NULL;
  if (mscr_rod_advance(S->base, &S->s->shaft, a, &rod, NULL, 0) != MSCR_OK) {
    if (S->failure == MSCR_OK) S->failure = MSCR_ENOMEM;
    return c;
  }
  mscr_scratch *w = mscr_scratch_alloc(rod->n_elements);
  mscr_state *state = mscr_state_alloc(rod->n_elements);
  if (!w || !state) {
    if (S->failure == MSCR_OK) S->failure = MSCR_ENOMEM;
    goto done;
  }
  mscr_reach_spec spec = S->s->reach;
  mscr_reach_seed seed;
  spec.seeds = NULL;
  spec.n_seeds = 0;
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
  if (st != MSCR_OK && st != MSCR_EUNREACHABLE) {
    if (S->failure == MSCR_OK) S->failure = st;
    goto done;
  }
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
    const mscr_status fs = mscr_force(rod, state, S->s->press_force, S->s->reach.max_field, S->p, w, &fr, NULL);
    c.pressable = fs == MSCR_OK;
    c.press_field = fr.field2;
    c.press_force = fs == MSCR_OK || fs == MSCR_EUNATTAINABLE ? fr.force : 0.0;
    if (fs != MSCR_OK && fs != MSCR_EUNATTAINABLE) c.press_field = NAN;
  }
done:
  mscr_state_free(state);
  mscr_scratch_free(w);
  mscr_rod_free(rod);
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

mscr_status mscr_space_reach(const mscr_rod *rod, const double target[3], const mscr_space_reach_spec *s,
                             const mscr_params *p, mscr_space_reach_result *result, char *why, size_t why_size)
{
  mscr_status st;
  if (!rod || !target || !s || !p || !result) return mscr_why(MSCR_EINVAL, why, why_size, "a NULL argument");
  memset(result, 0, sizeof *result);
  if (!isfinite(target[0]) || !isfinite(target[1]) || !isfinite(target[2]))
    return mscr_why(MSCR_EINVAL, why, why_size, "the target must be finite (got %g, %g, %g m)", target[0], target[1],
                    target[2]);
  if (!isfinite(s->advance_min) || !isfinite(s->advance_max) || s->advance_min < 0.0 || s->advance_max < s->advance_min)
    return mscr_why(MSCR_EINVAL, why, why_size, "the advance range must satisfy 0 <= min <= max (got %g, %g m)",
                    s->advance_min, s->advance_max);
  if (!isfinite(s->press_force) || s->press_force < 0.0)
    return mscr_why(MSCR_EINVAL, why, why_size, "the press force must be finite and >= 0 (got %g N)", s->press_force);
  if (s->advance_samples < 2 || s->advance_samples > MSCR_SPACE_REACH_SAMPLES_MAX)
    return mscr_why(MSCR_EINVAL, why, why_size, "advance_samples must be in [2, %d] (got %u)",
                    MSCR_SPACE_REACH_SAMPLES_MAX, s->advance_samples);
  if ((st = mscr_shaft_check(&s->shaft, why, why_size)) != MSCR_OK) return st;
  if (!isfinite(s->reach.tolerance) || !(s->reach.tolerance > 0.0) || !isfinite(s->reach.max_field) ||
      !(s->reach.max_field > 0.0))
    return mscr_why(MSCR_EINVAL, why, why_size, "the reach tolerance and field limit must be positive");
  if (s->reach.max_field > p->max_field)
    return mscr_why(MSCR_EFIELD, why, why_size, "the field limit %g T is above the solver's maximum %g T",
                    s->reach.max_field, p->max_field);
  if (sqrt(target[0] * target[0] + target[1] * target[1] + target[2] * target[2]) <= s->reach.tolerance)
    return mscr_why(MSCR_EINVAL, why, why_size, "the target is on the clamp");
  const double s_max = MSCR_ADVANCE_MAX_LENGTHS * rod->length;
  if (s->advance_max > s_max)
    return mscr_why(MSCR_EINVAL, why, why_size, "the advance range ends above %g m (got %g m)", s_max, s->advance_max);

  double azimuth;
  search S = {.base = rod, .s = s, .p = p, .reaches = 0, .failure = MSCR_OK};
  mscr_space_plane_of(target, &S.x, &S.y, &azimuth);
  candidate best = {.valid = 0};
  const double lo = s->advance_min, hi = s->advance_max;
  if (hi == lo) {
    best = evaluate(&S, lo, NULL);
  } else {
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
  if (!best.reachable) return MSCR_EUNREACHABLE;
  if (s->press_force > 0.0 && !best.pressable) return MSCR_EUNATTAINABLE;
  return MSCR_OK;
}
