/* Reach with currents: the coil currents whose 3-D tip, in the system's real field, lands on the target, started at
 * the uniform model's answer; and the rise of the same currents that presses there with a force. */
#include <math.h>
#include <string.h>

#include "mscr/mscr_currents.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_shape.h"
#include "why.h"

void mscr_rod3_reach_spec_default(mscr_rod3_reach_spec *s, const mscr_material *m)
{
  static const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  memset(s, 0, sizeof *s);
  memcpy(s->rotation, identity, sizeof s->rotation);
  mscr_space_reach_spec_default(&s->space, m);
  s->max_iterations = 30;
}

/* The 3-D solves one search may spend: a target that Newton does not reach within them is answered with the nearest
 * tip found (typically 14 to 25 suffice). */
#define MSCR_ROD3_REACH_SOLVES_MAX 60
/* Over a range of advances, the first budget of each advance tried. */
#define MSCR_ROD3_REACH_SOLVES_FIRST 25

/* What one search holds: the advanced rod, its work and states, the field of the current currents. */
typedef struct {
  const mscr_rod *rod;
  const mscr_rod3_reach_spec *spec;
  const mscr_params *p;
  mscr_rod3_work *w;
  mscr_state3 *state, *trial;
  mscr_field3_system field, trial_field;
  mscr_field3 f, tf;
  mscr_params pc, pw; /* the ramps' parameters and the warm solves' (a tighter budget); neither judges stability */
  mscr_state3 *best;  /* the nearest state found, with its field */
  unsigned budget;    /* the 3-D solves it may spend */
  mscr_field3_system best_field;
  size_t n;
  unsigned solves;
  int undefined;
  double b_trial[3], b_state[3]; /* [T] the clamp fields of the trial and of the accepted state */
} search;

/* Without overflow: a target 1e300 m away is that far, not infinitely. */
static double dist3(const double a[3], const double b[3])
{
  return hypot(hypot(a[0] - b[0], a[1] - b[1]), a[2] - b[2]);
}

/* The currents of the clamp field b (clamp frame) into fs; MSCR_ECURRENT beyond the coils' limits or the reach's
 * max_field (the planner's field limit, mscr_field_cap's rule: the smaller of the two). */
static mscr_status currents_of(const search *sr, const double b[3], mscr_field3_system *fs)
{
  if (sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]) > sr->spec->space.reach.max_field) return MSCR_ECURRENT;
  const double *r = sr->spec->rotation;
  const double bs[3] = {r[0] * b[0] + r[1] * b[1] + r[2] * b[2], r[3] * b[0] + r[4] * b[1] + r[5] * b[2],
                        r[6] * b[0] + r[7] * b[1] + r[8] * b[2]};
  double current[MSCR_SYSTEM_COILS_MAX];
  const mscr_status st = mscr_system_currents(sr->spec->system, sr->spec->clamp, bs, 0, current, NULL, NULL, 0);
  if (st != MSCR_OK) return st;
  mscr_field3_system_set(fs, sr->spec->system, sr->spec->clamp, sr->spec->rotation, current);
  return MSCR_OK;
}

/* The 3-D tip for the clamp field b into the trial state: warm from the accepted state (a continuation on the
 * search's budget: a failure only refuses that b), or the ramp from zero that defines the answer. The verdict is left
 * for the answer. A warm trial gives up at its first refused step shorter than half its way (step_min half the change
 * of the field, within mscr_params_check's bound step_initial): most trials that fail cross a fold of the branch, and
 * shrinking the steps onto it costs ten times a trial that succeeds. */
static mscr_status tip_of(search *sr, const double b[3], int warm, double tip[3])
{
  mscr_status st = currents_of(sr, b, &sr->trial_field);
  if (st != MSCR_OK) return st;
  sr->solves++;
  memcpy(sr->b_trial, b, sizeof sr->b_trial);
  mscr_params pt = warm ? sr->pw : sr->pc;
  if (warm) pt.step_min = fmin(pt.step_initial, fmax(pt.step_min, 0.5 * dist3(b, sr->b_state)));
  st = mscr_rod3_solve(sr->rod, &sr->tf, warm ? sr->state : NULL, warm ? &sr->f : NULL, &pt, sr->w, sr->trial, NULL, 0);
  if (st == MSCR_EFIELD) sr->undefined = 1;
  if (st != MSCR_OK) return st;
  memcpy(tip, sr->trial->tip, 3 * sizeof *tip);
  return MSCR_OK;
}

/* Accept the trial as the current state. */
static void accept(search *sr)
{
  memcpy(sr->b_state, sr->b_trial, sizeof sr->b_state);
  mscr_state3_copy(sr->state, sr->trial);
  sr->field = sr->trial_field;
}

static int solve3x3(const double a[9], const double rhs[3], double x[3])
{
  const double det =
      a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) + a[2] * (a[3] * a[7] - a[4] * a[6]);
  if (!(fabs(det) > 0.0) || !isfinite(det)) return 0;
  for (int c = 0; c < 3; c++) {
    double m[9];
    memcpy(m, a, sizeof m);
    for (int r = 0; r < 3; r++)
      m[3 * r + c] = rhs[r];
    x[c] =
        (m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6])) /
        det;
  }
  return 1;
}

/* Newton on b from the accepted state (its field b): the accepted state and field are left at the best b found, *d
 * its distance. MSCR_OK when within the tolerance. */
static mscr_status newton_b(search *sr, const double target[3], double b[3], double tip[3], double *d, int *beyond)
{
  const double tol = sr->spec->space.reach.tolerance;
  mscr_status st;
  for (unsigned it = 0; it<sr->spec->max_iterations && * d> tol; it++) {
    double jac[9];
    const double bn = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    for (int j = 0; j < 3; j++) {
      double bj[3] = {b[0], b[1], b[2]}, tj[3];
      const double h = 1e-6 * (bn > 0.0 ? bn : 1e-3);
      bj[j] += h;
      st = tip_of(sr, bj, 1, tj);
      double sign = 1.0;
      if (st != MSCR_OK && st != MSCR_EFIELD) {
        /* Beyond a limit or a fold on this side: the other. */
        bj[j] = b[j] - h;
        sign = -1.0;
        st = tip_of(sr, bj, 1, tj);
      }
      if (st != MSCR_OK) return st;
      for (int a = 0; a < 3; a++)
        jac[3 * a + j] = sign * (tj[a] - tip[a]) / h;
    }
    const double rhs[3] = {target[0] - tip[0], target[1] - tip[1], target[2] - tip[2]};
    double db[3];
    if (!solve3x3(jac, rhs, db)) break;
    /* Backtracking, from a step no longer than the field itself: the reachable set of one advance is a thin shell,
     * across which the tip moves little for a large change of the field, so that Newton's steps across it are long.
     * A trial beyond the limits, or one the warm continuation cannot reach, is refused like a longer distance. */
    const double dn = sqrt(db[0] * db[0] + db[1] * db[1] + db[2] * db[2]);
    double lambda = dn > bn && bn > 0.0 ? bn / dn : 1.0;
    int accepted = 0;
    for (int ls = 0; ls < 10; ls++, lambda *= 0.5) {
      double bt[3] = {b[0] + lambda * db[0], b[1] + lambda * db[1], b[2] + lambda * db[2]}, tt[3];
      st = tip_of(sr, bt, 1, tt);
      if (st == MSCR_EFIELD) return st;
      if (st == MSCR_ECURRENT) *beyond = 1;
      if (st != MSCR_OK) continue;
      const double dt = dist3(tt, target);
      if (dt < *d) {
        memcpy(b, bt, sizeof bt);
        memcpy(tip, tt, 3 * sizeof *tip);
        *d = dt;
        accept(sr);
        accepted = 1;
        break;
      }
    }
    if (!accepted) break;
  }
  return *d <= tol ? MSCR_OK : MSCR_EUNREACHABLE;
}

/* Shorten b (clamp frame) to within the coils' limits along its direction at the clamp, when it is beyond them. */
static void within_limits(const search *sr, double b[3])
{
  const double *r = sr->spec->rotation;
  const double bs[3] = {r[0] * b[0] + r[1] * b[1] + r[2] * b[2], r[3] * b[0] + r[4] * b[1] + r[5] * b[2],
                        r[6] * b[0] + r[7] * b[1] + r[8] * b[2]};
  const double top = mscr_system_max_field_along(sr->spec->system, sr->spec->clamp, bs);
  const double m = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  const double cap = fmin(isfinite(top) ? top : INFINITY, sr->spec->space.reach.max_field);
  if (isfinite(cap) && m > 0.0 && m > (1.0 - 1e-6) * cap)
    for (int a = 0; a < 3; a++)
      b[a] *= (1.0 - 1e-6) * cap / m;
}

/* Turn b toward the target's side of the clamp's axis by a tenth of its size, keeping its size bn. */
static void turn_toward(double b[3], double bn, const double target[3], double side)
{
  b[1] += 0.1 * bn * target[1] / side;
  b[2] += 0.1 * bn * target[2] / side;
  const double m = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  for (int a = 0; a < 3; a++)
    b[a] *= bn / m;
}

/* The search from b: the ramp from zero at b, Newton, and the answer confirmed by a fresh ramp (the answer is the
 * ramp's state, which a warm continuation across a fold of the ramp's branch would not be): when the ramp lands
 * elsewhere Newton goes on from it, three times at most. */
static mscr_status search_b(search *sr, const double target[3], double b[3], double *best)
{
  const double tol = sr->spec->space.reach.tolerance;
  double tip[3], best_b[3];
  /* A start along the clamp's axis (the uniform model's nearest answer may be one) ramps the straight rod past
   * buckling: its pitchfork is double (the rod may bend to any side), which leaves the shooting's determinant's sign
   * alone, so the ramp stays on the straight, unstable branch. Such a start is turned toward the target's side, a
   * tenth of its size (and again, up to three times, while its ramp fails). */
  const double side = hypot(target[1], target[2]), bn = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  const int on_axis = bn > 0.0 && hypot(b[1], b[2]) < 1e-3 * bn;
  if (on_axis && side > 0.0) turn_toward(b, bn, target, side);
  /* The uniform answer may sit on the limit (its nearest tip beyond it): within it, that its currents be made. */
  within_limits(sr, b);
  mscr_status st = tip_of(sr, b, 0, tip);
  for (int turn = 1; turn <= 3 && (st == MSCR_EFOLD || st == MSCR_EMAXITER) && side > 0.0 && bn > 0.0; turn++) {
    turn_toward(b, bn, target, side);
    within_limits(sr, b);
    st = tip_of(sr, b, 0, tip);
  }
  if (st != MSCR_OK) return st;
  accept(sr);
  double d = dist3(tip, target), best_d = d;
  memcpy(best_b, b, sizeof best_b);
  mscr_state3_copy(sr->best, sr->state);
  sr->best_field = sr->field;
  int beyond = 0;
  for (int round = 0; round < 3; round++) {
    st = newton_b(sr, target, b, tip, &d, &beyond);
    if (st == MSCR_EFIELD) return st;
    double ramp[3];
    const mscr_status sc = tip_of(sr, b, 0, ramp);
    if (sc != MSCR_OK) return sc;
    const double dr = dist3(ramp, target);
    /* The ramp's state is the answer's: kept when it is the nearest yet. */
    accept(sr);
    memcpy(tip, ramp, sizeof tip);
    d = dr;
    if (d < best_d) {
      best_d = d;
      memcpy(best_b, b, sizeof best_b);
      mscr_state3_copy(sr->best, sr->state);
      sr->best_field = sr->field;
    }
    if (d <= tol || sr->solves > sr->budget) break;
  }
  /* The nearest ramp state found. */
  mscr_state3_copy(sr->state, sr->best);
  sr->field = sr->best_field;
  memcpy(b, best_b, sizeof best_b);
  memcpy(sr->b_state, best_b, sizeof best_b);
  *best = best_d;
  if (best_d <= tol) return MSCR_OK;
  return beyond ? MSCR_ECURRENT : MSCR_EUNREACHABLE;
}

/* The largest factor c of the currents within the limits (per coil, and the power). */
static double largest_scale(const mscr_system *s, const double *currents, size_t n)
{
  double c = INFINITY, power = 0.0;
  for (size_t k = 0; k < n; k++) {
    const double limit = mscr_system_max_current(s, k);
    if (currents[k] != 0.0 && isfinite(limit)) c = fmin(c, limit / fabs(currents[k]));
    const double r = mscr_system_coil_resistance(s, k);
    if (isfinite(r)) power += r * currents[k] * currents[k];
  }
  const double pmax = mscr_system_max_power(s);
  if (isfinite(pmax) && power > 0.0) c = fmin(c, sqrt(pmax / power));
  return c;
}

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* |F| - want at the factor c: a contact continuation from the step-1 state. */
static mscr_status press_at(const mscr_rod *rod, const mscr_field3_system *from, const mscr_state3 *start, double c,
                            const mscr_params *p, mscr_rod3_work *w, mscr_state3 *pressed, mscr_rod3_press_result *r)
{
  mscr_field3_system raised = *from;
  const size_t n = mscr_system_coil_count(from->system);
  for (size_t k = 0; k < n; k++)
    raised.currents[k] = c * from->currents[k];
  const mscr_field3 f1 = {mscr_field3_system_eval, (void *)from}, f2 = {mscr_field3_system_eval, &raised};
  r->solves++;
  const mscr_status st = mscr_rod3_contact(rod, &f2, start, &f1, p, w, pressed, NULL, 0);
  if (st != MSCR_OK) return st;
  r->scale = c;
  memcpy(r->currents, raised.currents, sizeof r->currents);
  memcpy(r->force, pressed->force, sizeof r->force);
  return MSCR_OK;
}

mscr_status mscr_rod3_press(const mscr_rod *rod, const mscr_field3_system *from, const mscr_state3 *start, double force,
                            const mscr_params *p, mscr_rod3_work *w, mscr_state3 *pressed, mscr_rod3_press_result *r,
                            char *why, size_t why_size)
{
  if (!rod || !from || !start || !p || !w || !pressed || !r)
    return mscr_why(MSCR_EINVAL, why, why_size, "missing argument");
  memset(r, 0, sizeof *r);
  if (!(force > 0.0) || !isfinite(force))
    return mscr_why(MSCR_EINVAL, why, why_size, "the force must be positive and finite (got %g N)", force);
  if (start->pinned) return mscr_why(MSCR_EINVAL, why, why_size, "the press starts from a free tip");
  const size_t n = mscr_system_coil_count(from->system);
  /* The rise stops at the coils' limits and at p->max_field at the clamp, the planner's field limit. */
  double b0[3], g0[9];
  const double origin[3] = {0, 0, 0};
  mscr_field3_system_eval((void *)from, origin, b0, g0);
  const double b_clamp = sqrt(b0[0] * b0[0] + b0[1] * b0[1] + b0[2] * b0[2]);
  double hi = largest_scale(from->system, from->currents, n);
  if (b_clamp > 0.0) hi = fmin(hi, p->max_field / b_clamp);
  if (!isfinite(hi) || hi < 1.0)
    return mscr_why(MSCR_EUNATTAINABLE, why, why_size,
                    "the currents cannot rise: they are at the coils' limits or the field at the clamp at %g T",
                    p->max_field);
  mscr_status st = press_at(rod, from, start, hi, p, w, pressed, r);
  /* A rise the pinned state cannot be followed to: the largest that can, by halving the excess. */
  for (int k = 0; k < 6 && st != MSCR_OK && st != MSCR_EFIELD; k++) {
    hi = 1.0 + 0.5 * (hi - 1.0);
    st = press_at(rod, from, start, hi, p, w, pressed, r);
  }
  if (st != MSCR_OK)
    return mscr_why(st, why, why_size, "the pressed state could not be followed to %.4g times the currents (%s)", hi,
                    mscr_strerror(st));
  double f_hi = norm3(r->force) - force, f_lo = -force, lo = 1.0;
  if (f_hi < 0.0)
    return mscr_why(MSCR_EUNATTAINABLE, why, why_size,
                    "raising the currents to their limits (%.4g times) presses with %.4g N at most", hi,
                    norm3(r->force));
  int side = 0;
  for (int it = 0; it < 60; it++) {
    const double c = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    st = press_at(rod, from, start, c, p, w, pressed, r);
    if (st != MSCR_OK)
      return mscr_why(st, why, why_size, "the pressed state could not be followed to %.4g times the currents (%s)", c,
                      mscr_strerror(st));
    const double fc = norm3(r->force) - force;
    if (fabs(fc) <= 1e-9 * force || hi - lo <= 1e-12 * hi) break;
    if ((fc > 0.0) == (f_hi > 0.0)) {
      hi = c;
      f_hi = fc;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    } else {
      lo = c;
      f_lo = fc;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    }
  }
  r->pressable = 1;
  return MSCR_OK;
}

/* The search at one advance from the clamp field start_field; out's uniform answer (uniform_field_vector) is read for
 * its miss. With answer, the answer's state is handed there when it has one (NULL otherwise). */
static mscr_status reach_at(const mscr_rod *rod, const double target[3], const mscr_rod3_reach_spec *s,
                            const mscr_params *p, double advance, const double start_field[3], unsigned budget,
                            mscr_rod3_reach_result *out, mscr_state3 **answer, char *why, size_t why_size)
{
  if (answer) *answer = NULL;
  mscr_rod *adv = NULL;
  mscr_status st = mscr_rod_advance(rod, &s->space.shaft, advance, &adv, why, why_size);
  if (st != MSCR_OK) return st;
  out->advance = advance;
  const size_t n = adv->n_elements, np = mscr_space_centerline_points(adv);
  search sr = {.rod = adv,
               .spec = s,
               .p = p,
               .w = mscr_rod3_work_alloc(n),
               .state = mscr_state3_alloc(n, np),
               .trial = mscr_state3_alloc(n, np),
               .best = mscr_state3_alloc(n, np),
               .budget = budget,
               .n = mscr_system_coil_count(s->system)};
  mscr_state3 *start = mscr_state3_alloc(n, np);
  mscr_scratch *scratch = mscr_scratch_alloc(n);
  mscr_state *planar = mscr_state_alloc(n);
  if (!sr.w || !sr.state || !sr.trial || !sr.best || !start || !scratch || !planar) {
    st = mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
    goto done;
  }
  sr.f.eval = sr.tf.eval = mscr_field3_system_eval;
  sr.f.context = &sr.field;
  sr.tf.context = &sr.trial_field;
  out->n_currents = sr.n;
  /* The uniform answer's miss in the real field. */
  double b[3];
  memcpy(b, start_field, sizeof b);
  double best = INFINITY;
  sr.pc = *p;
  sr.pc.check_out_of_plane = 0;
  sr.pw = sr.pc;
  /* A warm trial that cannot be followed is only refused: it need not locate its fold finely (tip_of). */
  sr.pw.step_min = fmax(p->step_min, 2e-5);
  sr.pw.newton_max_iter = p->newton_max_iter < 8 ? p->newton_max_iter : 8;
  sr.pw.continuation_max_steps = 60;
  st = search_b(&sr, target, b, &best);
  if (st == MSCR_EFIELD || sr.undefined) {
    st = mscr_why(MSCR_EFIELD, why, why_size, "the system's field is not defined (or not finite) on the rod");
    goto done;
  }
  if (!sr.field.system) {
    /* Not even the first ramp reached an equilibrium: no state, nor its currents, to answer with. */
    if (st == MSCR_OK) st = MSCR_EMAXITER;
    mscr_why(st, why, why_size, "the 3-D rod reached no equilibrium in the field of the uniform model's answer (%s)",
             mscr_strerror(st));
    goto done;
  }
  if (sr.solves == 0 || (st != MSCR_OK && st != MSCR_EUNREACHABLE && st != MSCR_ECURRENT && st != MSCR_EMAXITER)) {
    if (st == MSCR_ECURRENT)
      mscr_why(st, why, why_size, "the uniform model's answer already needs currents beyond the limits");
    goto done;
  }
  {
    /* The uniform answer's own miss: its field's 3-D tip (the first solve of the search). */
    mscr_field3_system uf;
    if (currents_of(&sr, out->uniform_field_vector, &uf) == MSCR_OK) {
      mscr_field3 f = {mscr_field3_system_eval, &uf};
      /* Warm from the answer, whose field is near; from zero when that crosses a fold. */
      sr.solves++;
      mscr_status su = mscr_rod3_solve(adv, &f, sr.state, &sr.f, &sr.pw, sr.w, sr.trial, NULL, 0);
      if (su != MSCR_OK) {
        sr.solves++;
        su = mscr_rod3_solve(adv, &f, NULL, NULL, &sr.pc, sr.w, sr.trial, NULL, 0);
      }
      out->uniform_miss = su == MSCR_OK ? dist3(sr.trial->tip, target) : NAN;
    }
  }
  out->reachable = st == MSCR_OK;
  if (p->check_out_of_plane) {
    double lo = NAN;
    sr.state->stable = mscr_rod3_stability(adv, &sr.f, sr.state, sr.w, &lo);
    sr.state->min_eigen = lo;
  }
  out->stable = sr.state->stable;
  memcpy(out->currents, sr.field.currents, sizeof out->currents);
  memcpy(out->tip, sr.state->tip, sizeof out->tip);
  out->distance = best;
  if (answer) {
    *answer = sr.state;
    sr.state = NULL;
  }
  {
    /* b of the answer in the clamp's frame: R^T B_sys(clamp) of its currents. */
    double bb[3], g[9];
    const double x0[3] = {0, 0, 0};
    mscr_field3_system_eval(&sr.field, x0, bb, g);
    memcpy(out->field_vector, bb, sizeof bb);
    double strength, psi, alpha;
    mscr_space_field_of_vector(bb, &strength, &psi, &alpha);
    mscr_params pu = *p;
    pu.max_field = fmax(p->max_field, strength);
    if (mscr_shape_solve(adv, strength, psi, &pu, scratch, planar) == MSCR_OK) {
      mscr_space_from_plane(planar->tip_x, planar->tip_y, alpha, out->uniform_tip);
      out->uniform_error = dist3(out->uniform_tip, out->tip);
    } else {
      out->uniform_tip[0] = out->uniform_tip[1] = out->uniform_tip[2] = NAN;
      out->uniform_error = NAN;
    }
  }
  if (st == MSCR_ECURRENT) {
    mscr_why(st, why, why_size,
             "the target needs currents beyond the limits; the nearest tip within them is %.3g mm away", 1e3 * best);
    goto done;
  }
  if (st != MSCR_OK) {
    mscr_why(MSCR_EUNREACHABLE, why, why_size, "the 3-D tip comes no nearer the target than %.3g mm", 1e3 * best);
    st = MSCR_EUNREACHABLE;
    goto done;
  }
  if (s->space.press_force > 0.0) {
    mscr_state3_copy(start, answer ? *answer : sr.state);
    mscr_rod3_press_result pr;
    st = mscr_rod3_press(adv, &sr.field, start, s->space.press_force, p, sr.w, sr.trial, &pr, why, why_size);
    sr.solves += pr.solves;
    out->press_scale = pr.scale;
    memcpy(out->press_currents, pr.currents, sizeof out->press_currents);
    memcpy(out->press_force, pr.force, sizeof out->press_force);
    out->pressable = st == MSCR_OK;
  }
done:
  out->solves = sr.solves;
  mscr_state_free(planar);
  mscr_scratch_free(scratch);
  mscr_state3_free(start);
  mscr_state3_free(sr.trial);
  mscr_state3_free(sr.best);
  mscr_state3_free(sr.state);
  mscr_rod3_work_free(sr.w);
  mscr_rod_free(adv);
  return st;
}

/* The search from the uniform model's answer u (to the spec us): at its advance, and over a range its ends too. */
static mscr_status at_range(const mscr_rod *rod, const double target[3], const mscr_rod3_reach_spec *s,
                            const mscr_params *p, const mscr_space_reach_spec *us, const mscr_space_reach_result *u,
                            mscr_rod3_reach_result *out, mscr_state3 **answer, char *why, size_t why_size)
{
  memcpy(out->uniform_field_vector, u->field_vector, sizeof out->uniform_field_vector);
  const int range = s->space.advance_max > s->space.advance_min;
  /* Over a range the uniform model's advance may be one where the 3-D rod cannot reach the target: each advance tried
   * gets a first budget, the uniform model's, then the range's ends (each from the uniform answer at that advance),
   * and when none reaches, the uniform model's advance again with the whole budget. The best answer stands (reached
   * first, then the nearest). */
  mscr_status st =
      reach_at(rod, target, s, p, u->advance, u->field_vector,
               range ? MSCR_ROD3_REACH_SOLVES_FIRST : MSCR_ROD3_REACH_SOLVES_MAX, out, answer, why, why_size);
  if ((st != MSCR_EUNREACHABLE && st != MSCR_ECURRENT) || !range) return st;
  const double ends[3] = {s->space.advance_min, s->space.advance_max, u->advance};
  for (int e = 0; e < 3; e++) {
    if (e < 2 && ends[e] == u->advance) continue;
    double start[3];
    memcpy(start, u->field_vector, sizeof start);
    if (e < 2) {
      mscr_space_reach_spec one = *us;
      one.advance_min = one.advance_max = ends[e];
      mscr_space_reach_result ue;
      const mscr_status su = mscr_space_reach(rod, target, &one, p, &ue, NULL, 0);
      if (su == MSCR_EINVAL || su == MSCR_EFIELD || su == MSCR_ENOMEM) continue;
      memcpy(start, ue.field_vector, sizeof start);
    }
    mscr_rod3_reach_result other = *out;
    mscr_state3 *theirs = NULL;
    char other_why[256] = "";
    const mscr_status so =
        reach_at(rod, target, s, p, ends[e], start, e < 2 ? MSCR_ROD3_REACH_SOLVES_FIRST : MSCR_ROD3_REACH_SOLVES_MAX,
                 &other, answer ? &theirs : NULL, other_why, sizeof other_why);
    other.solves += out->solves;
    if (so == MSCR_OK || (so != MSCR_EFIELD && other.distance < out->distance)) {
      *out = other;
      st = so;
      if (answer) {
        mscr_state3_free(*answer);
        *answer = theirs;
      }
      if (why && why_size > 0) snprintf(why, why_size, "%s", other_why);
      if (so == MSCR_OK) break;
    } else {
      out->solves = other.solves;
      mscr_state3_free(theirs);
    }
  }
  return st;
}

mscr_status mscr_rod3_reach(const mscr_rod *rod, const double target[3], const mscr_rod3_reach_spec *s,
                            const mscr_params *p, mscr_rod3_reach_result *out, char *why, size_t why_size)
{
  return mscr_rod3_reach_state(rod, target, s, p, out, NULL, why, why_size);
}

/* The statuses whose answer has a 3-D state. */
static int answers_with_state(mscr_status st)
{
  return st == MSCR_OK || st == MSCR_EUNREACHABLE || st == MSCR_ECURRENT || st == MSCR_EUNATTAINABLE;
}

mscr_status mscr_rod3_reach_state(const mscr_rod *rod, const double target[3], const mscr_rod3_reach_spec *s,
                                  const mscr_params *p, mscr_rod3_reach_result *out, mscr_state3 **state, char *why,
                                  size_t why_size)
{
  if (state) *state = NULL;
  if (!rod || !target || !s || !p || !out) return mscr_why(MSCR_EINVAL, why, why_size, "missing argument");
  memset(out, 0, sizeof *out);
  if (!s->system || mscr_system_is_ideal(s->system))
    return mscr_why(MSCR_EINVAL, why, why_size, "reach with currents needs a system of coils, not the ideal one");
  for (int a = 0; a < 3; a++)
    if (!isfinite(target[a]) || !isfinite(s->clamp[a]))
      return mscr_why(MSCR_EINVAL, why, why_size, "the target and the clamp must be finite");
  /* Currents are made at the clamp: the coils' field must be defined there, and span every direction. */
  const double none[3] = {0.0, 0.0, 0.0};
  double currents[MSCR_SYSTEM_COILS_MAX];
  char made[200] = "";
  if (mscr_system_currents(s->system, s->clamp, none, 0, currents, NULL, made, sizeof made) == MSCR_EINVAL)
    return mscr_why(MSCR_EFIELD, why, why_size, "no currents can be made at the clamp: %s", made);
  /* The uniform model's answer: its field and advance start the search. */
  mscr_space_reach_result u;
  mscr_space_reach_spec us = s->space;
  us.press_force = 0.0;
  const mscr_status uniform = mscr_space_reach(rod, target, &us, p, &u, why, why_size);
  if (uniform == MSCR_EINVAL || uniform == MSCR_EFIELD || uniform == MSCR_ENOMEM) return uniform;
  mscr_state3 *answer = NULL;
  mscr_status st = at_range(rod, target, s, p, &us, &u, out, state ? &answer : NULL, why, why_size);
  /* Beyond the limits only when the uniform model, too, reaches the target beyond them: one it reaches with no field
   * up to max_field (too far, or beyond max_field itself) is unreachable, as the planar reach calls it, although the
   * 3-D search met the limits on its way. */
  if (st == MSCR_ECURRENT && uniform == MSCR_EUNREACHABLE && out->solves > 0)
    st = mscr_why(MSCR_EUNREACHABLE, why, why_size,
                  "the 3-D tip comes no nearer the target than %.3g mm (in the uniform model no field up to %g T "
                  "reaches it either)",
                  1e3 * out->distance, s->space.reach.max_field);
  if (state && answers_with_state(st) && out->solves > 0) {
    *state = answer;
    answer = NULL;
  }
  mscr_state3_free(answer);
  return st;
}
