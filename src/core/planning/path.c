/* Field paths: the follower of the equilibrium along a path of fields and advances (continuation of the planar state
 * in the tracked bending plane, on the rod of the current advance) and the planner that compares routes with it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "advance.h"
#include "grow.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_reach.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "out_of_plane.h"
#include "solver.h"
#include "why.h"

/* Pieces of a leg over which its duration is summed (the rates are evaluated piece by piece). */
enum { TIME_PIECES = 64 };
/* Rods of different advances held at once: the current state's, the bisection's last stable one and a trial's,
 * with one to spare; they are the catheter kit's spare rods, refilled in place. */
enum { ROD_CACHE = MSCR_CATHETER_SLOTS };
/* First step of a leg, as a fraction of it; the tip bound shortens it where needed. */
static const double FIRST_STEP = 0.05;
/* A widened step is in doubt when Newton ends further from the predicted tip angle than this fraction of the step's
 * turn plus the floor [rad]. */
static const double WIDE_PREDICTION = 0.5, WIDE_PREDICTION_FLOOR = 1e-3;
/* A widened step gives up (the route is followed again at the spec's steps from its start) where the tip moves or
 * turns at more than this fraction of what the spec's steps can follow (tip_step or tip_angle_step per resolution),
 * on the mean over the step or, bounded, by the swing of the bending plane. */
static const double WIDE_SWING = 0.25;
/* [rad] Widened steps are not tried on a leg whose field comes this close to the direction of -x (psi = pi, where the
 * rod straightens and buckles and its branches turn sharply); NEAR_BACK_SAMPLES + 1 fields of the leg are looked at. */
static const double NEAR_BACK = 0.1;
enum { NEAR_BACK_SAMPLES = 64 };
/* The direct check's widened steps: the spec's tip step times 8 and tip angle step times 4 (test_path_direct.c finds
 * the verdicts of 1,200 pairs the plan's with twice these as well). */
static const double DIRECT_WIDEN_TIP = 8.0, DIRECT_WIDEN_ANGLE = 4.0;
/* Largest step, as a fraction of a leg. */
static const double STEP_MAX = 0.25;
/* A field closer to the axis than this fraction of its strength keeps the current bending plane. */
static const double AXIS_FRACTION = 1e-9;
/* [rad] a start tip angle must be this close to the equilibrium Newton finds from it (the equilibria of one field lie
 * a whole bend apart; mscr equilibria prints angles to 1e-3 deg). */
static const double START_ANGLE_TOL = 1e-3;
/* [rad] below this the tip angle counts as straight for the deflation at psi = pi. */
static const double STRAIGHT_ANGLE = 1e-7;

void mscr_path_spec_default(mscr_path_spec *s, const mscr_material *m)
{
  mscr_shaft_default(&s->shaft, m);
  s->tip_step = 0.5e-3;
  s->tip_angle_step = 0.1;
  s->resolution = 1e-5;
  s->max_field_rate = 0.02;
  s->max_turn_rate = M_PI / 4.0;
  s->max_advance_rate = 0.005;
  s->arrival_tol = 20e-6;
  s->low_field_fraction = 0.8;
  s->system = NULL;
  for (int k = 0; k < 3; k++)
    s->clamp[k] = 0.0;
  for (int k = 0; k < 9; k++)
    s->clamp_rotation[k] = k % 4 == 0 ? 1.0 : 0.0;
  s->max_current_rate = INFINITY;
}

mscr_status mscr_path_spec_check(const mscr_path_spec *s, char *why, size_t why_size)
{
  if (!s) return mscr_why(MSCR_EINVAL, why, why_size, "no path spec given");
  const struct {
    const char *name, *unit;
    double value;
  } positive[] = {
      {"tip step", "m", s->tip_step},
      {"tip angle step", "rad", s->tip_angle_step},
      {"maximum field rate", "T/s", s->max_field_rate},
      {"maximum turn rate", "rad/s", s->max_turn_rate},
      {"maximum advance rate", "m/s", s->max_advance_rate},
      {"arrival tolerance", "m", s->arrival_tol},
  };
  for (size_t i = 0; i < sizeof positive / sizeof positive[0]; i++)
    if (!(isfinite(positive[i].value) && positive[i].value > 0.0))
      return mscr_why(MSCR_EINVAL, why, why_size, "the %s must be positive and finite (got %g %s)", positive[i].name,
                      positive[i].value, positive[i].unit);
  if (!(s->resolution > 0.0 && s->resolution < 1.0))
    return mscr_why(MSCR_EINVAL, why, why_size, "the resolution must lie in (0, 1) (got %g)", s->resolution);
  if (!(s->low_field_fraction > 0.0 && s->low_field_fraction < 1.0))
    return mscr_why(MSCR_EINVAL, why, why_size, "the low-field fraction must lie in (0, 1) (got %g)",
                    s->low_field_fraction);
  if (!(s->max_current_rate > 0.0))
    return mscr_why(MSCR_EINVAL, why, why_size, "the maximum current rate must be positive (got %g A/s)",
                    s->max_current_rate);
  for (int k = 0; k < 9; k++)
    if (!isfinite(s->clamp_rotation[k]) || (k < 3 && !isfinite(s->clamp[k])))
      return mscr_why(MSCR_EINVAL, why, why_size, "the clamp's position and rotation must be finite");
  return mscr_shaft_check(&s->shaft, why, why_size);
}

const char *mscr_snap_kind_name(mscr_snap_kind kind)
{
  switch (kind) {
  case MSCR_SNAP_FOLD:
    return "fold";
  case MSCR_SNAP_OUT_OF_PLANE:
    return "out_of_plane";
  case MSCR_SNAP_NONE:
    break;
  }
  return "none";
}

static const char *const route_names[MSCR_ROUTE_COUNT] = {"auto", "direct", "great-circle", "azimuth", "low-field"};

const char *mscr_route_name(mscr_route route) { return (unsigned)route < MSCR_ROUTE_COUNT ? route_names[route] : NULL; }

mscr_status mscr_route_parse(const char *name, mscr_route *route, char *why, size_t why_size)
{
  for (unsigned r = 0; name && r < MSCR_ROUTE_COUNT; r++)
    if (strcmp(name, route_names[r]) == 0) {
      *route = (mscr_route)r;
      return MSCR_OK;
    }
  return mscr_why(MSCR_EINVAL, why, why_size,
                  "unknown route '%s' (the routes are auto, direct, great-circle, azimuth and low-field)",
                  name ? name : "");
}

/* ---------------------------------------------------------------------------------------------------------------
 * The geometry of a path: legs as curves of field vectors and advances, and their durations
 * --------------------------------------------------------------------------------------------------------------- */

typedef struct {
  mscr_leg_kind kind;
  mscr_path_point from, to;    /* the numbers the leg starts and ends with */
  double b0[3], b1[3];         /* [T] its end fields */
  double e1[3], e2[3];         /* great circle: the start direction and the direction 90 deg along the circle */
  double arc;                  /* [rad] great circle: its angle */
  double t0;                   /* [s] time at its start */
  double cum[TIME_PIECES + 1]; /* [s] time from the leg's start at u = j / TIME_PIECES */
  int empty;                   /* the field and advance do not change along it */
} leg_geometry;

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static double norm3(const double a[3]) { return sqrt(dot3(a, a)); }

static void point_vector(const mscr_path_point *q, double b[3])
{
  mscr_space_field_vector(q->field, q->field_angle, q->azimuth, b);
}

static void leg_setup(leg_geometry *g, const mscr_path_point *from, const mscr_path_leg *leg)
{
  g->kind = leg->kind;
  g->from = *from;
  g->to = leg->to;
  point_vector(from, g->b0);
  point_vector(&leg->to, g->b1);
  if (g->kind != MSCR_LEG_GREAT_CIRCLE) return;
  const double n0 = norm3(g->b0), n1 = norm3(g->b1);
  double d0[3] = {1.0, 0.0, 0.0}, d1[3];
  /* A zero field has no direction: the circle then starts (or ends) at the other end's. */
  if (n0 > 0.0)
    for (int i = 0; i < 3; i++)
      d0[i] = g->b0[i] / n0;
  else if (n1 > 0.0)
    for (int i = 0; i < 3; i++)
      d0[i] = g->b1[i] / n1;
  for (int i = 0; i < 3; i++)
    d1[i] = n1 > 0.0 ? g->b1[i] / n1 : d0[i];
  const double c = dot3(d0, d1);
  double perp[3];
  for (int i = 0; i < 3; i++)
    perp[i] = d1[i] - c * d0[i];
  double pn = norm3(perp);
  g->arc = atan2(pn, c);
  if (pn < 1e-12) {
    g->arc = c > 0.0 ? 0.0 : M_PI;
    if (c > 0.0) {
      /* The same direction: no turn; any perpendicular completes the frame, the coordinate axis least along d0. */
      int least = 0;
      for (int i = 1; i < 3; i++)
        if (fabs(d0[i]) < fabs(d0[least])) least = i;
      perp[0] = perp[1] = perp[2] = 0.0;
      perp[least] = 1.0;
    } else {
      /* Opposite directions: turn through +x, in the plane of the axis and the start, away from the axis's far
       * side (or in the start's bending plane when the start lies on the axis). */
      const double x[3] = {1.0, 0.0, 0.0};
      for (int i = 0; i < 3; i++)
        perp[i] = x[i] - d0[0] * d0[i];
      if (norm3(perp) < 1e-12) {
        perp[0] = 0.0;
        perp[1] = cos(from->azimuth);
        perp[2] = sin(from->azimuth);
      }
    }
    const double q = dot3(perp, d0);
    for (int i = 0; i < 3; i++)
      perp[i] -= q * d0[i];
    pn = norm3(perp);
  }
  for (int i = 0; i < 3; i++) {
    g->e1[i] = d0[i];
    g->e2[i] = perp[i] / pn;
  }
}

/* The field vector b [T] and the advance s [m] at fraction u of the leg. */
static void leg_at(const leg_geometry *g, double u, double b[3], double *s)
{
  *s = g->from.advance + u * (g->to.advance - g->from.advance);
  switch (g->kind) {
  case MSCR_LEG_LINE:
    for (int i = 0; i < 3; i++)
      b[i] = g->b0[i] + u * (g->b1[i] - g->b0[i]);
    break;
  case MSCR_LEG_GREAT_CIRCLE: {
    const double strength = g->from.field + u * (g->to.field - g->from.field);
    const double a = u * g->arc, ca = cos(a), sa = sin(a);
    for (int i = 0; i < 3; i++)
      b[i] = strength * (ca * g->e1[i] + sa * g->e2[i]);
    break;
  }
  case MSCR_LEG_COORDINATES: {
    const mscr_path_point *p = &g->from, *q = &g->to;
    mscr_space_field_vector(p->field + u * (q->field - p->field),
                            p->field_angle + u * (q->field_angle - p->field_angle),
                            p->azimuth + u * (q->azimuth - p->azimuth), b);
    break;
  }
  }
  if (u == 1.0 && g->kind != MSCR_LEG_GREAT_CIRCLE) memcpy(b, g->b1, sizeof g->b1);
}

/* 1 when the spec has a navigation system of coils. */
static int has_coils(const mscr_path_spec *s) { return s->system && !mscr_system_is_ideal(s->system); }

/* The backward model's currents of the field b [T] (in the clamp's frame) at the clamp; 1 when it has them. */
static int path_currents(const mscr_path_spec *s, const double b[3], double *currents)
{
  const double *r = s->clamp_rotation;
  const double in_system[3] = {r[0] * b[0] + r[1] * b[1] + r[2] * b[2], r[3] * b[0] + r[4] * b[1] + r[5] * b[2],
                               r[6] * b[0] + r[7] * b[1] + r[8] * b[2]};
  return mscr_system_currents(s->system, s->clamp, in_system, 0, currents, NULL, NULL, 0) == MSCR_OK;
}

/* The currents of one end of a piece, for the coils' slew: made (1 when the coils make its field) and the values. */
typedef struct {
  int made;
  double i[MSCR_SYSTEM_COILS_MAX];
} piece_end;

/* 1 when the spec's slew limit times the pieces. */
static int has_slew(const mscr_path_spec *s) { return isfinite(s->max_current_rate) && has_coils(s); }

/* [s] The least time from the field a to b and the advance sa to sb under the rate limits; with the coils' slew,
 * ia and ib are the currents of a and b. */
static double piece_time(const mscr_path_spec *s, const double a[3], const double b[3], double sa, double sb,
                         const piece_end *ia, const piece_end *ib)
{
  const double na = norm3(a), nb = norm3(b);
  double turn = 0.0;
  if (na > 0.0 && nb > 0.0) {
    double cr[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    turn = atan2(norm3(cr), dot3(a, b));
  }
  double t =
      fmax(fmax(fabs(nb - na) / s->max_field_rate, turn / s->max_turn_rate), fabs(sb - sa) / s->max_advance_rate);
  if (ia && ib && ia->made && ib->made) {
    /* The coils' slew: the largest change of a current over the piece (where the coils make both ends). */
    double di = 0.0;
    for (size_t k = 0; k < mscr_system_coil_count(s->system); k++)
      di = fmax(di, fabs(ib->i[k] - ia->i[k]));
    t = fmax(t, di / s->max_current_rate);
  }
  return t;
}

static void leg_timing(leg_geometry *g, const mscr_path_spec *s, double t0)
{
  double prev[3], prev_s;
  leg_at(g, 0.0, prev, &prev_s);
  const double first_s = prev_s, first[3] = {prev[0], prev[1], prev[2]};
  /* With the coils' slew, each end's currents once: the end of one piece is the start of the next. */
  const int slew = has_slew(s);
  piece_end ends[2] = {{.made = 0}, {.made = 0}};
  if (slew) ends[0].made = path_currents(s, prev, ends[0].i);
  g->t0 = t0;
  g->cum[0] = 0.0;
  g->empty = 1;
  for (int j = 1; j <= TIME_PIECES; j++) {
    double b[3], sj;
    leg_at(g, (double)j / TIME_PIECES, b, &sj);
    piece_end *from = &ends[(j - 1) % 2], *to = &ends[j % 2];
    if (slew) to->made = path_currents(s, b, to->i);
    g->cum[j] = g->cum[j - 1] + piece_time(s, prev, b, prev_s, sj, slew ? from : NULL, slew ? to : NULL);
    if (b[0] != first[0] || b[1] != first[1] || b[2] != first[2] || sj != first_s) g->empty = 0;
    memcpy(prev, b, sizeof prev);
    prev_s = sj;
  }
}

static double leg_time(const leg_geometry *g, double u)
{
  const double x = u * TIME_PIECES;
  int j = (int)floor(x);
  if (j >= TIME_PIECES) return g->t0 + g->cum[TIME_PIECES];
  if (j < 0) j = 0;
  return g->t0 + g->cum[j] + (x - j) * (g->cum[j + 1] - g->cum[j]);
}

/* The field b in the bending plane closest to the azimuth alpha_cur: its strength, angle psi there and that plane's
 * azimuth, which turns by less than 90 deg from alpha_cur. A field on the axis keeps the plane. */
static void plane_track(const double b[3], double alpha_cur, double *strength, double *psi, double *alpha)
{
  const double ca = alpha_cur == 0.0 ? 1.0 : cos(alpha_cur), sa = alpha_cur == 0.0 ? 0.0 : sin(alpha_cur);
  const double y = b[1] * ca + b[2] * sa, z = -b[1] * sa + b[2] * ca;
  *strength = norm3(b);
  double delta = 0.0, in_plane = y;
  if (z != 0.0 && hypot(y, z) > AXIS_FRACTION * *strength) {
    delta = y != 0.0 ? atan(z / y) : M_PI_2;
    in_plane = y * cos(delta) + z * sin(delta);
  }
  *alpha = alpha_cur + delta;
  *psi = atan2(in_plane, b[0]);
}

/* ---------------------------------------------------------------------------------------------------------------
 * The follower
 * --------------------------------------------------------------------------------------------------------------- */

/* A followed state: the planar equilibrium on the rod of its advance, in the bending plane of its azimuth. */
typedef struct {
  mscr_state *st; /* room for the longest rod of the path; n_elements is its rod's */
  const mscr_rod *rod;
  double azimuth; /* [rad] */
  double advance; /* [m] */
  double tip[3];  /* [m] */
} followed;

typedef struct {
  const mscr_rod *base;
  mscr_catheter *kit; /* the scratch, the rods of the cache and the followed states */
  const mscr_path_spec *s;
  const mscr_params *p;
  mscr_rod *rods[ROD_CACHE];     /* NULL until a slot is first used */
  double rod_advance[ROD_CACHE]; /* [m] the advance each slot holds */
  unsigned next_rod;
  mscr_scratch *w;
  double tip_step, tip_angle_step; /* [m], [rad] the bounds of the step being tried */
  /* The spec's tip step and tip angle step times these while nothing is in doubt (1 and 1: the spec's steps
   * everywhere, as the plan follows); follow_into says where a widened step is in doubt. */
  double widen, widen_angle;
  int gave_up;      /* a widened follow met what only the spec's steps may answer (follow_into says what) */
  double turn;      /* [rad] the last trial's change of the tip angle */
  double predicted; /* [rad] the last trial's predicted tip angle (before Newton) */
  followed start, cur, lo, trial;
  mscr_status failure; /* the first failure inside (out of memory, too many steps) */
  unsigned solves;
} follower;

/* A follower on the kit (its rods, scratch and spare states); allocates nothing. */
static void follower_init(follower *f, mscr_catheter *kit, const mscr_path_spec *s, const mscr_params *p)
{
  memset(f, 0, sizeof *f);
  f->base = kit->plain_;
  f->kit = kit;
  f->s = s;
  f->p = p;
  f->w = kit->scratch;
  f->tip_step = s->tip_step;
  f->tip_angle_step = s->tip_angle_step;
  f->widen = 1.0;
  f->widen_angle = 1.0;
  followed *all[] = {&f->start, &f->cur, &f->lo, &f->trial};
  for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
    all[i]->st = kit->slot_states_[i];
}

/* The rod advanced by s, from the cache or built into a slot that no held state uses. NULL when every slot is held. */
static const mscr_rod *rod_at(follower *f, double s)
{
  for (int i = 0; i < ROD_CACHE; i++)
    if (f->rods[i] && f->rod_advance[i] == s) return f->rods[i];
  for (int k = 0; k < ROD_CACHE; k++) {
    const unsigned i = (f->next_rod + (unsigned)k) % ROD_CACHE;
    const mscr_rod *r = f->rods[i];
    if (r && (r == f->start.rod || r == f->cur.rod || r == f->lo.rod || r == f->trial.rod)) continue;
    f->rods[i] = mscr_catheter_slot_rod(f->kit, i, s);
    f->rod_advance[i] = s;
    f->next_rod = (i + 1) % ROD_CACHE;
    return f->rods[i];
  }
  if (f->failure == MSCR_OK) f->failure = MSCR_ENOMEM;
  return NULL;
}

static void followed_copy(followed *dst, const followed *src)
{
  double *theta = dst->st->theta;
  mscr_state *st = dst->st;
  *st = *src->st;
  st->theta = theta;
  memcpy(theta, src->st->theta, src->st->n_elements * sizeof *theta);
  dst->rod = src->rod;
  dst->azimuth = src->azimuth;
  dst->advance = src->advance;
  memcpy(dst->tip, src->tip, sizeof dst->tip);
}

static void followed_finish(followed *x, const mscr_rod *rod, double azimuth, double advance)
{
  x->rod = rod;
  x->azimuth = azimuth;
  x->advance = advance;
  mscr_space_from_plane(x->st->tip_x, x->st->tip_y, azimuth, x->tip);
}

/* The equilibrium at tip angle about t at field b and direction dir on rod into x->st: Newton, deflated at psi = pi
 * for a bent rod; when that finds nothing (the bent branch has ended at the straight rod), undeflated. Its verdict
 * out of the plane is left to the caller (out_of_plane 0: stable_out_of_plane -1, stable as in the plane), who asks
 * for it only where it decides (out_of_plane_verdict). */
static int solve_at(follower *f, const mscr_rod *rod, double t, double t_from, double b, const mscr_direction *dir,
                    int out_of_plane, mscr_state *out)
{
  unsigned iters = 0;
  double x = t;
  int ok = mscr_newton1(rod, &x, b, dir, dir->symmetric && fabs(t_from) > STRAIGHT_ANGLE, f->p, f->w->theta, &iters);
  if (!ok && dir->symmetric) {
    x = t;
    ok = mscr_newton1(rod, &x, b, dir, 0, f->p, f->w->theta, &iters);
  }
  if (!ok) return 0;
  out->n_elements = rod->n_elements;
  memcpy(out->theta, f->w->theta, rod->n_elements * sizeof *out->theta);
  mscr_state_finish(rod, out, b, dir, 0.0, 0.0, 0, out_of_plane && f->p->check_out_of_plane, f->w);
  out->iterations = iters;
  return 1;
}

/* The verdict out of the plane of the free state out (on rod, at its field) as mscr_state_finish makes it, when
 * p->check_out_of_plane asks for it. */
static void out_of_plane_verdict(follower *f, const mscr_rod *rod, mscr_state *out)
{
  if (!f->p->check_out_of_plane) return;
  mscr_direction dir;
  mscr_direction_set(&dir, out->field_angle);
  double pivot;
  out->stable_out_of_plane =
      mscr_out_of_plane_stability(rod, out->theta, out->field, &dir, 0.0, 0.0, 0, f->w->lift, &pivot);
  out->stable = out->stable_in_plane && out->stable_out_of_plane != 0;
}

typedef enum { STEP_OK, STEP_FAR, STEP_LOST, STEP_FOLD, STEP_OUT_OF_PLANE } step_result;

/* One continuation step from `from` to fraction u of leg g into f->trial; *move receives the tip's movement [m]. */
static step_result step_to(follower *f, const followed *from, const leg_geometry *g, double u, double *move)
{
  *move = INFINITY;
  f->solves++;
  double b[3], s, strength, psi, alpha;
  leg_at(g, u, b, &s);
  plane_track(b, from->azimuth, &strength, &psi, &alpha);
  const mscr_rod *rod = rod_at(f, s);
  if (!rod) return STEP_LOST;
  mscr_direction d0, d1;
  mscr_direction_set(&d0, from->st->field_angle);
  mscr_direction_set(&d1, psi);
  const double t0 = from->st->tip_angle, b0 = from->st->field;
  /* Predictor on the new rod: one Newton step in t from the last tip angle, with the field's change. On another rod
   * the residual at t0 is not zero; the step takes it in. */
  mscr_shot1 sh;
  mscr_shoot1(rod, t0, b0, &d0, MSCR_SHOT_T | MSCR_SHOT_B | MSCR_SHOT_PSI, NULL, &sh);
  if (!(sh.r_t != 0.0) || !isfinite(sh.r_t)) return STEP_LOST;
  const double dpsi = remainder(d1.psi - d0.psi, 2.0 * M_PI);
  double t = t0 - (sh.r + sh.r_b * (strength - b0) + sh.r_psi * dpsi) / sh.r_t;
  if (!isfinite(t)) t = t0;
  f->predicted = t;
  f->trial.st->n_elements = rod->n_elements;
  if (!solve_at(f, rod, t, t0, strength, &d1, 0, f->trial.st)) return STEP_LOST;
  followed_finish(&f->trial, rod, alpha, s);
  double d[3] = {f->trial.tip[0] - from->tip[0], f->trial.tip[1] - from->tip[1], f->trial.tip[2] - from->tip[2]};
  *move = norm3(d);
  f->turn = fabs(f->trial.st->tip_angle - t0);
  if (*move > f->tip_step || fabs(f->trial.st->tip_angle - t0) > f->tip_angle_step) return STEP_FAR;
  if (!f->trial.st->stable_in_plane) return STEP_FOLD;
  /* Out of the plane only for a step that is taken and stable in the plane: the verdict decides nothing else. */
  out_of_plane_verdict(f, rod, f->trial.st);
  if (f->trial.st->stable_out_of_plane == 0) return STEP_OUT_OF_PLANE;
  return STEP_OK;
}

/* The track being built; with last_only, only its last waypoint is kept, in t->waypoints[0] (the caller's room). */
typedef struct {
  mscr_path_track *t;
  size_t cap;
  int last_only;
} track_builder;

static int track_push(track_builder *tb, const followed *x, double time)
{
  mscr_path_track *t = tb->t;
  if (tb->last_only) {
    t->n_waypoints = 0;
  } else {
    mscr_path_waypoint *grown = mscr_grow(t->waypoints, &tb->cap, t->n_waypoints + 1, sizeof *grown, 64);
    if (!grown) return 0;
    t->waypoints = grown;
  }
  mscr_path_waypoint *w = &t->waypoints[t->n_waypoints++];
  w->time = time;
  w->at.field = x->st->field;
  w->at.field_angle = x->st->field_angle;
  w->at.azimuth = x->azimuth;
  w->at.advance = x->advance;
  mscr_space_field_vector(x->st->field, x->st->field_angle, x->azimuth, w->field_vector);
  memcpy(w->tip, x->tip, sizeof w->tip);
  w->tip_angle = x->st->tip_angle;
  return 1;
}

void mscr_path_track_free(mscr_path_track *t)
{
  if (!t) return;
  free(t->currents);
  free(t->waypoints);
  free(t);
}

/* Record the snap at fraction u of leg g (index leg) with f->cur the state before it. */
static void snap_set(follower *f, mscr_path_track *t, const leg_geometry *g, size_t leg, double u, mscr_snap_kind kind)
{
  mscr_path_snap *sn = &t->snap;
  sn->kind = kind;
  sn->leg = leg;
  sn->fraction = u;
  sn->time = leg_time(g, u);
  double b[3], s;
  leg_at(g, u, b, &s);
  memcpy(sn->field_vector, b, sizeof b);
  plane_track(b, f->cur.azimuth, &sn->at.field, &sn->at.field_angle, &sn->at.azimuth);
  sn->at.advance = s;
  sn->before = t->waypoints[t->n_waypoints - 1];
}

static mscr_snap_kind kind_of(step_result r)
{
  return r == STEP_OUT_OF_PLANE ? MSCR_SNAP_OUT_OF_PLANE : MSCR_SNAP_FOLD;
}

/* [m per unit of u] A bound on how fast the turn of the bending plane moves the tip between fractions u and u1 of a
 * line leg, for a tip at most r from the axis: r times the largest rate of the plane's azimuth, |p0 x d| / |p|^2 for
 * the field's part across the axis p = p0 + u d, at its closest approach to the axis within [u, u1]. 0 on a leg that
 * is not a line (the direct route's others change the advance alone). */
static double swing_speed(const leg_geometry *g, double u, double u1, double r)
{
  if (g->kind != MSCR_LEG_LINE) return 0.0;
  const double p0[2] = {g->b0[1], g->b0[2]}, d[2] = {g->b1[1] - g->b0[1], g->b1[2] - g->b0[2]};
  const double cross = fabs(p0[0] * d[1] - p0[1] * d[0]), dd = d[0] * d[0] + d[1] * d[1];
  if (cross == 0.0) return 0.0;
  const double closest = fmin(u1, fmax(u, -(p0[0] * d[0] + p0[1] * d[1]) / dd));
  const double py = p0[0] + closest * d[0], pz = p0[1] + closest * d[1];
  return r * cross / (py * py + pz * pz);
}

/* 1 when a field of leg g (at NEAR_BACK_SAMPLES + 1 fractions, and where its part across the axis is least) lies
 * within NEAR_BACK of the direction of -x. */
static int near_back(const leg_geometry *g)
{
  const double tan_near = tan(NEAR_BACK);
  double least = 0.0;
  if (g->kind == MSCR_LEG_LINE) {
    const double d[2] = {g->b1[1] - g->b0[1], g->b1[2] - g->b0[2]}, dd = d[0] * d[0] + d[1] * d[1];
    if (dd > 0.0) least = fmin(1.0, fmax(0.0, -(g->b0[1] * d[0] + g->b0[2] * d[1]) / dd));
  }
  for (int j = 0; j <= NEAR_BACK_SAMPLES + 1; j++) {
    double b[3], s;
    leg_at(g, j <= NEAR_BACK_SAMPLES ? (double)j / NEAR_BACK_SAMPLES : least, b, &s);
    if (b[0] < 0.0 && hypot(b[1], b[2]) <= tan_near * -b[0]) return 1;
  }
  return 0;
}

/* Follow f->start along the legs into the track of tb (empty, its waypoints as tb says); MSCR_OK also when it
 * snaps. */
static mscr_status follow_into(follower *f, leg_geometry *g, size_t n_legs, track_builder *tb_)
{
  track_builder tb = *tb_;
  mscr_path_track *t = tb.t;
  t->snap.kind = MSCR_SNAP_NONE;
  t->snap.time = NAN;
  t->duration = n_legs ? g[n_legs - 1].t0 + g[n_legs - 1].cum[TIME_PIECES] : 0.0;
  f->solves = 0;
  f->cur.rod = f->lo.rod = f->trial.rod = NULL;
  followed_copy(&f->cur, &f->start);
  mscr_status st = MSCR_OK;
  if (!track_push(&tb, &f->cur, 0.0)) st = MSCR_ENOMEM;
  const double res = f->s->resolution;
  f->gave_up = 0;
  for (size_t leg = 0; st == MSCR_OK && leg < n_legs && t->snap.kind == MSCR_SNAP_NONE && !f->gave_up; leg++) {
    const leg_geometry *gl = &g[leg];
    if (gl->empty) continue;
    double u = 0.0, h = FIRST_STEP;
    /* Widened steps (f->widen > 1) up to where one lands off its prediction; then from the last state to there at
     * the spec's steps, as the plan follows them, before they widen again. */
    double fine_until = 0.0;
    /* Near the field's direction -x only the plan's own follow answers. */
    if (f->widen > 1.0 && near_back(gl)) {
      f->gave_up = 1;
      break;
    }
    while (u < 1.0) {
      if (f->solves > f->p->continuation_max_steps) {
        st = MSCR_EMAXITER;
        break;
      }
      const int wide = f->widen > 1.0 && u >= fine_until;
      f->tip_step = (wide ? f->widen : 1.0) * f->s->tip_step;
      f->tip_angle_step = (wide ? f->widen_angle : 1.0) * f->s->tip_angle_step;
      const double u1 = fmin(1.0, u + h);
      double move;
      const step_result r = step_to(f, &f->cur, gl, u1, &move);
      if (f->failure != MSCR_OK) {
        st = f->failure;
        break;
      }
      if (wide) {
        /* A widened step gives up on what only the plan's own follow may answer: a loss of stability, the branch's
         * end at the finest step, or a tip moving near the spec's limit (a step of the resolution moving it by
         * tip_step or turning it by tip_angle_step, where the plan calls a fold), by the step's mean speed or by the
         * swing of the bending plane within it. */
        int give_up = r == STEP_FOLD || r == STEP_OUT_OF_PLANE || ((r == STEP_FAR || r == STEP_LOST) && u1 - u <= res);
        if (r == STEP_OK) {
          const double reach =
              fmax(hypot(f->cur.tip[1], f->cur.tip[2]), hypot(f->trial.tip[1], f->trial.tip[2])) + move;
          const double mean = fmax(move / f->s->tip_step, f->turn / f->s->tip_angle_step) * res / (u1 - u);
          give_up = give_up || mean > WIDE_SWING || swing_speed(gl, u, u1, reach) * res > WIDE_SWING * f->s->tip_step;
        }
        if (give_up) {
          f->gave_up = 1;
          break;
        }
        /* Newton far from the prediction (a jump to another branch, e.g. to the unstable one beside a sharp bend of
         * this one): from the last state to there at the spec's steps. */
        if (r == STEP_OK &&
            fabs(f->trial.st->tip_angle - f->predicted) > WIDE_PREDICTION * f->turn + WIDE_PREDICTION_FLOOR) {
          fine_until = u1;
          continue;
        }
      }
      if (r == STEP_OK) {
        followed_copy(&f->cur, &f->trial);
        u = u1;
        if (!track_push(&tb, &f->cur, leg_time(gl, u))) {
          st = MSCR_ENOMEM;
          break;
        }
        if (move < 0.5 * f->tip_step && (!wide || f->turn < 0.5 * f->tip_angle_step)) h = fmin(STEP_MAX, 1.5 * h);
        continue;
      }
      if (r == STEP_FAR || r == STEP_LOST) {
        /* The branch turns faster than the bound allows at the finest step, or ends: a fold. */
        if (u1 - u <= res) {
          snap_set(f, t, gl, leg, u1, MSCR_SNAP_FOLD);
          break;
        }
        double shrink = 0.8 * f->tip_step / move;
        if (wide) shrink = fmin(shrink, 0.8 * f->tip_angle_step / f->turn);
        h = r == STEP_FAR && isfinite(move) ? (u1 - u) * fmax(0.1, shrink) : 0.5 * (u1 - u);
        continue;
      }
      /* Stability is lost between u and u1: bisect, every stable midpoint a waypoint. */
      double lo = u, hi = u1;
      step_result kind = r;
      while (hi - lo > res) {
        const double mid = 0.5 * (lo + hi);
        const step_result rm = step_to(f, &f->cur, gl, mid, &move);
        if (f->failure != MSCR_OK) break;
        if (rm == STEP_OK) {
          followed_copy(&f->cur, &f->trial);
          lo = mid;
          if (!track_push(&tb, &f->cur, leg_time(gl, lo))) {
            st = MSCR_ENOMEM;
            break;
          }
        } else {
          hi = mid;
          kind = rm;
        }
      }
      if (f->failure != MSCR_OK) st = f->failure;
      if (st == MSCR_OK) snap_set(f, t, gl, leg, hi, kind_of(kind));
      break;
    }
  }
  t->solves = f->solves;
  *tb_ = tb;
  return st;
}

/* The first waypoint of t whose field is beyond the limit (mscr_field_cap), or t->n_waypoints when none is. */
static size_t first_violation(const mscr_path_track *t, const mscr_field_limit *limit, double max_field)
{
  for (size_t i = 0; limit && i < t->n_waypoints; i++) {
    const mscr_path_waypoint *w = &t->waypoints[i];
    if (w->at.field > mscr_field_cap(limit, max_field, w->at.field_angle, w->at.azimuth)) return i;
  }
  return t->n_waypoints;
}

/* The sentence of waypoint i of t beyond the coils; returns MSCR_ECURRENT. */
static mscr_status violation_why(const mscr_path_track *t, size_t i, const mscr_path_spec *s,
                                 const mscr_field_limit *limit, double max_field, char *why, size_t why_size)
{
  const mscr_path_waypoint *w = &t->waypoints[i];
  return mscr_why(MSCR_ECURRENT, why, why_size,
                  "the field (%g, %g, %g) T at %g s is beyond the coils of %s at the clamp: at most %g T along it",
                  w->field_vector[0], w->field_vector[1], w->field_vector[2], w->time, mscr_system_name(s->system),
                  mscr_field_cap(limit, max_field, w->at.field_angle, w->at.azimuth));
}

/* With coils: the currents of every waypoint of t into t->currents; MSCR_ECURRENT with a sentence for the first
 * waypoint beyond the limit, or whose field the backward model cannot make. */
static mscr_status track_currents(mscr_path_track *t, const mscr_path_spec *s, const mscr_field_limit *limit,
                                  double max_field, char *why, size_t why_size)
{
  if (!has_coils(s)) return MSCR_OK;
  const size_t v = first_violation(t, limit, max_field);
  if (v < t->n_waypoints) return violation_why(t, v, s, limit, max_field, why, why_size);
  const size_t n = mscr_system_coil_count(s->system);
  t->currents = malloc((t->n_waypoints > 0 ? t->n_waypoints : 1) * n * sizeof *t->currents);
  if (!t->currents) return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
  t->n_coils = n;
  for (size_t i = 0; i < t->n_waypoints; i++)
    if (!path_currents(s, t->waypoints[i].field_vector, t->currents + i * n))
      return violation_why(t, i, s, limit, max_field, why, why_size);
  return MSCR_OK;
}

/* Follow f->start along the legs into a new track (*out); MSCR_OK also when it snaps. */
static mscr_status follow_legs(follower *f, leg_geometry *g, size_t n_legs, mscr_path_track **out)
{
  *out = NULL;
  track_builder tb = {.t = calloc(1, sizeof(mscr_path_track)), .cap = 0, .last_only = 0};
  if (!tb.t) return MSCR_ENOMEM;
  const mscr_status st = follow_into(f, g, n_legs, &tb);
  if (st != MSCR_OK) {
    mscr_path_track_free(tb.t);
    return st;
  }
  *out = tb.t;
  return MSCR_OK;
}

/* ---------------------------------------------------------------------------------------------------------------
 * Checks and the start
 * --------------------------------------------------------------------------------------------------------------- */

static mscr_status check_point(const mscr_rod *rod, const mscr_path_point *q, const char *what, const mscr_path_spec *s,
                               const mscr_params *p, char *why, size_t why_size)
{
  if (!(isfinite(q->field) && q->field >= 0.0))
    return mscr_why(MSCR_EINVAL, why, why_size, "the %s field must be finite and not negative (got %g T)", what,
                    q->field);
  if (!isfinite(q->field_angle) || !isfinite(q->azimuth))
    return mscr_why(MSCR_EINVAL, why, why_size, "the %s field angle and azimuth must be finite", what);
  const double s_max = MSCR_ADVANCE_MAX_LENGTHS * rod->length;
  if (!(isfinite(q->advance) && q->advance >= 0.0 && q->advance <= s_max))
    return mscr_why(MSCR_EINVAL, why, why_size, "the %s advance must be finite and in [0, %g] m (got %g m)", what,
                    s_max, q->advance);
  if (q->field > p->max_field)
    return mscr_why(MSCR_EFIELD, why, why_size, "the %s field %g T is above the maximum field %g T", what, q->field,
                    p->max_field);
  /* The bound on the rod's elements. */
  return mscr_rod_advance_check(rod, &s->shaft, q->advance, why, why_size);
}

static mscr_status check_common(const mscr_rod *rod, const mscr_path_start *start, const mscr_path_spec *s,
                                const mscr_params *p, char *why, size_t why_size)
{
  mscr_status st;
  if (!rod || !start || !s || !p)
    return mscr_why(MSCR_EINVAL, why, why_size, "a rod, start, spec and parameters are needed");
  if (rod->advance != 0.0 || rod->n_shaft != 0 || rod->offset != 0.0)
    return mscr_why(MSCR_EINVAL, why, why_size, "the rod must be the design's plain rod, not an advanced one");
  if ((st = mscr_params_check(p, why, why_size)) != MSCR_OK) return st;
  if ((st = mscr_path_spec_check(s, why, why_size)) != MSCR_OK) return st;
  if ((st = check_point(rod, &start->at, "start", s, p, why, why_size)) != MSCR_OK) return st;
  if (isinf(start->tip_angle))
    return mscr_why(MSCR_EINVAL, why, why_size, "the start tip angle must be finite, or NAN for the ramp state");
  return MSCR_OK;
}

/* Solve the start state into f->start: the ramp state of the start field, or the equilibrium at its tip angle;
 * refused when it is not stable. */
static mscr_status start_state(follower *f, const mscr_path_start *start, char *why, size_t why_size)
{
  const mscr_path_point *q = &start->at;
  const mscr_rod *rod = rod_at(f, q->advance);
  if (!rod) return MSCR_ENOMEM;
  mscr_state *st = f->start.st;
  st->n_elements = rod->n_elements;
  mscr_status s;
  if (isnan(start->tip_angle)) {
    if ((s = mscr_shape_solve(rod, q->field, q->field_angle, f->p, f->w, st)) != MSCR_OK)
      return mscr_why(s, why, why_size, "the ramp state of the start field could not be solved: %s", mscr_strerror(s));
  } else {
    mscr_direction dir;
    mscr_direction_set(&dir, q->field_angle);
    if (!solve_at(f, rod, start->tip_angle, start->tip_angle, q->field, &dir, 1, st) ||
        fabs(st->tip_angle - start->tip_angle) > START_ANGLE_TOL)
      return mscr_why(MSCR_EINVAL, why, why_size,
                      "the start tip angle %g rad is not an equilibrium at the start field (none within %g rad)",
                      start->tip_angle, START_ANGLE_TOL);
  }
  if (!st->stable)
    return mscr_why(MSCR_EINVAL, why, why_size,
                    "the start equilibrium (tip angle %g rad) is not stable (in the plane: %s, out of it: %s)",
                    st->tip_angle, st->stable_in_plane ? "yes" : "no",
                    st->stable_out_of_plane < 0 ? "not computed"
                    : st->stable_out_of_plane   ? "yes"
                                                : "no");
  followed_finish(&f->start, rod, q->azimuth, q->advance);
  return MSCR_OK;
}

/* Lay out the legs from `from` with their times; MSCR_EINVAL for an unknown kind or a bad end. */
static mscr_status legs_setup(const mscr_rod *rod, const mscr_path_point *from, const mscr_path_leg *legs,
                              size_t n_legs, const mscr_path_spec *s, const mscr_params *p, leg_geometry *g, char *why,
                              size_t why_size)
{
  double t = 0.0;
  for (size_t i = 0; i < n_legs; i++) {
    if ((unsigned)legs[i].kind > MSCR_LEG_COORDINATES)
      return mscr_why(MSCR_EINVAL, why, why_size, "leg %zu has an unknown kind (%d)", i + 1, (int)legs[i].kind);
    char what[32];
    snprintf(what, sizeof what, "leg %zu's", i + 1);
    mscr_status st = check_point(rod, &legs[i].to, what, s, p, why, why_size);
    if (st != MSCR_OK) return st;
    leg_setup(&g[i], i == 0 ? from : &legs[i - 1].to, &legs[i]);
    leg_timing(&g[i], s, t);
    t += g[i].cum[TIME_PIECES];
  }
  return MSCR_OK;
}

static double legs_advance_max(const mscr_path_point *from, const mscr_path_leg *legs, size_t n_legs)
{
  double a = from->advance;
  for (size_t i = 0; i < n_legs; i++)
    a = fmax(a, legs[i].to.advance);
  return a;
}

mscr_status mscr_path_follow(const mscr_rod *rod, const mscr_path_start *start, const mscr_path_leg *legs,
                             size_t n_legs, const mscr_path_spec *s, const mscr_params *p, mscr_path_track **out,
                             char *why, size_t why_size)
{
  if (!out) return mscr_why(MSCR_EINVAL, why, why_size, "no track pointer given");
  *out = NULL;
  mscr_status st = check_common(rod, start, s, p, why, why_size);
  if (st != MSCR_OK) return st;
  if (!legs || n_legs == 0 || n_legs > MSCR_PATH_LEGS_MAX)
    return mscr_why(MSCR_EINVAL, why, why_size, "a path has 1 to %d legs (got %zu)", MSCR_PATH_LEGS_MAX, n_legs);
  leg_geometry g[MSCR_PATH_LEGS_MAX];
  if ((st = legs_setup(rod, &start->at, legs, n_legs, s, p, g, why, why_size)) != MSCR_OK) return st;
  mscr_catheter *kit = mscr_catheter_alloc(rod, &s->shaft, legs_advance_max(&start->at, legs, n_legs));
  if (!kit) return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
  follower f;
  follower_init(&f, kit, s, p);
  if ((st = start_state(&f, start, why, why_size)) == MSCR_OK) {
    st = follow_legs(&f, g, n_legs, out);
    if (st != MSCR_OK) mscr_why(st, why, why_size, "the path could not be followed: %s", mscr_strerror(st));
  }
  mscr_catheter_free(kit);
  if (st == MSCR_OK && has_coils(s)) {
    /* The legs as given: refused at their first field beyond the coils. */
    mscr_field_limit *limit = mscr_field_limit_at_pose(s->system, s->clamp, s->clamp_rotation);
    st = limit ? track_currents(*out, s, limit, p->max_field, why, why_size)
               : mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
    mscr_field_limit_free(limit);
    if (st != MSCR_OK) {
      mscr_path_track_free(*out);
      *out = NULL;
    }
  }
  return st;
}

/* ---------------------------------------------------------------------------------------------------------------
 * The planner
 * --------------------------------------------------------------------------------------------------------------- */

enum { VARIANT_OTHER = 1, VARIANT_ADVANCE_FIRST = 2, VARIANT_ADVANCE_LAST = 4 };

static mscr_path_point point(double field, double field_angle, double azimuth, double advance)
{
  return (mscr_path_point){.field = field, .field_angle = field_angle, .azimuth = azimuth, .advance = advance};
}

/* The legs of route r (variant v) from p0 to p1 into legs; their count. low is the low-field route's level [T]. */
static size_t route_legs(mscr_route r, unsigned v, const mscr_path_point *p0, const mscr_path_point *p1, double low,
                         mscr_path_leg *legs)
{
  size_t n = 0;
  mscr_path_point a = *p0, b = *p1;
  if (v & VARIANT_ADVANCE_FIRST) {
    a.advance = p1->advance;
    legs[n++] = (mscr_path_leg){.kind = MSCR_LEG_COORDINATES, .to = a};
  }
  if (v & VARIANT_ADVANCE_LAST) b.advance = p0->advance;
  switch (r) {
  case MSCR_ROUTE_DIRECT:
    legs[n++] = (mscr_path_leg){.kind = MSCR_LEG_LINE, .to = b};
    break;
  case MSCR_ROUTE_GREAT_CIRCLE:
    legs[n++] = (mscr_path_leg){.kind = MSCR_LEG_GREAT_CIRCLE, .to = b};
    break;
  case MSCR_ROUTE_AZIMUTH: {
    /* The goal as (psi, alpha) or (-psi, alpha + pi), its angle in (-pi, pi] so that the turn within the plane never
     * crosses the axis's far side; the plane turns the shorter way to the goal's. */
    double psi = atan2(sin(b.field_angle), cos(b.field_angle)), alpha = b.azimuth;
    if (v & VARIANT_OTHER) {
      psi = -psi;
      alpha += M_PI;
    }
    const double turned = a.azimuth + remainder(alpha - a.azimuth, 2.0 * M_PI);
    legs[n++] = (mscr_path_leg){.kind = MSCR_LEG_COORDINATES, .to = point(a.field, a.field_angle, turned, a.advance)};
    legs[n++] = (mscr_path_leg){.kind = MSCR_LEG_COORDINATES, .to = point(b.field, psi, turned, b.advance)};
    break;
  }
  case MSCR_ROUTE_LOW_FIELD: {
    const double level = fmin(v & VARIANT_OTHER ? 0.0 : low, fmin(a.field, b.field));
    legs[n++] = (mscr_path_leg){.kind = MSCR_LEG_COORDINATES, .to = point(level, a.field_angle, a.azimuth, a.advance)};
    legs[n++] = (mscr_path_leg){.kind = MSCR_LEG_GREAT_CIRCLE, .to = point(level, b.field_angle, b.azimuth, b.advance)};
    legs[n++] = (mscr_path_leg){.kind = MSCR_LEG_COORDINATES, .to = b};
    break;
  }
  case MSCR_ROUTE_AUTO:
  case MSCR_ROUTE_COUNT:
    break;
  }
  if (v & VARIANT_ADVANCE_LAST) {
    mscr_path_point end = legs[n - 1].to;
    end.advance = p1->advance;
    legs[n++] = (mscr_path_leg){.kind = MSCR_LEG_COORDINATES, .to = end};
  }
  return n;
}

void mscr_path_plan_free(mscr_path_plan *plan)
{
  if (!plan) return;
  mscr_path_track_free(plan->track);
  free(plan);
}

/* How far a candidate got: 1 without a snap, else the fraction of its duration before it. */
static double progress(const mscr_path_track *t)
{
  if (t->snap.kind == MSCR_SNAP_NONE) return 1.0;
  return t->duration > 0.0 ? t->snap.time / t->duration : 0.0;
}

/* 1 when candidate (within the coils a_within, safe a, track ta) beats (b, tb): within the coils first, safe next,
 * then the further before a snap, then the faster. */
static int candidate_better(int a_within, int a_safe, const mscr_path_track *ta, int b_within, int b_safe,
                            const mscr_path_track *tb)
{
  if (!tb) return 1;
  if (a_within != b_within) return a_within;
  if (a_safe != b_safe) return a_safe;
  if (!a_safe) {
    const double pa = progress(ta), pb = progress(tb);
    if (pa != pb) return pa > pb;
  }
  return ta->duration < tb->duration;
}

/* The goal field of a target: mscr_space_reach with the path's shaft and the goal's range and force. */
static mscr_status goal_of_target(const mscr_rod *rod, const mscr_path_goal *goal, const mscr_path_spec *s,
                                  const mscr_field_limit *limit, const mscr_params *p, mscr_path_plan *plan, char *why,
                                  size_t why_size)
{
  mscr_space_reach_spec rs;
  mscr_material m;
  /* The material only sets the spec's default shaft, which the path's replaces. */
  mscr_material_default(&m);
  mscr_space_reach_spec_default(&rs, &m);
  rs.shaft = s->shaft;
  rs.reach.max_field = p->max_field;
  rs.advance_min = goal->advance_min;
  rs.advance_max = goal->advance_max;
  rs.press_force = goal->press_force;
  rs.reach.field_limit = limit;
  mscr_space_reach_result r;
  const mscr_status st = mscr_space_reach(rod, goal->target, &rs, p, &r, why, why_size);
  if (st == MSCR_ECURRENT && !r.reachable)
    return mscr_why(st, why, why_size,
                    "the target is reached only beyond the coils of %s at the clamp: the nearest feasible tip is %g m "
                    "from it",
                    mscr_system_name(s->system), r.distance);
  if (st == MSCR_ECURRENT)
    return mscr_why(st, why, why_size,
                    "the target presses with %g N only beyond the coils of %s at the clamp: at most %g N within them",
                    rs.press_force, mscr_system_name(s->system), r.press_force);
  if (st == MSCR_EUNREACHABLE)
    return mscr_why(st, why, why_size, "the target is not reachable within %g T: the nearest tip is %g m from it",
                    p->max_field, r.distance);
  if (st == MSCR_EUNATTAINABLE)
    return mscr_why(st, why, why_size, "no answer reaching the target presses with %g N: at most %g N", rs.press_force,
                    r.press_force);
  if (st != MSCR_OK) return st;
  plan->goal = point(r.field, r.field_angle, r.azimuth, r.advance);
  plan->reach_distance = r.distance;
  plan->press_field = rs.press_force > 0.0 ? r.press_field : NAN;
  return MSCR_OK;
}

mscr_status mscr_path_plan_compute(const mscr_rod *rod, const mscr_path_start *start, const mscr_path_goal *goal,
                                   mscr_route route, const mscr_path_spec *s, const mscr_params *p,
                                   mscr_path_plan **out, char *why, size_t why_size)
{
  if (!out) return mscr_why(MSCR_EINVAL, why, why_size, "no plan pointer given");
  *out = NULL;
  mscr_status st = check_common(rod, start, s, p, why, why_size);
  if (st != MSCR_OK) return st;
  if (!goal) return mscr_why(MSCR_EINVAL, why, why_size, "no goal given");
  if ((unsigned)route >= MSCR_ROUTE_COUNT)
    return mscr_why(MSCR_EINVAL, why, why_size, "unknown route (%d)", (int)route);
  /* The coils' limit at the clamp: the start, the goal and every waypoint keep within it. */
  mscr_field_limit *limit = NULL;
  if (has_coils(s) && !(limit = mscr_field_limit_at_pose(s->system, s->clamp, s->clamp_rotation)))
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
  const mscr_path_point *q = &start->at;
  const double start_cap = limit ? mscr_field_cap(limit, p->max_field, q->field_angle, q->azimuth) : INFINITY;
  if (q->field > start_cap) {
    mscr_field_limit_free(limit);
    return mscr_why(MSCR_ECURRENT, why, why_size,
                    "the start field %g T is beyond the coils of %s at the clamp: at most %g T along it", q->field,
                    mscr_system_name(s->system), start_cap);
  }
  mscr_path_plan *plan = calloc(1, sizeof *plan);
  if (!plan) {
    mscr_field_limit_free(limit);
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
  }
  plan->press_field = NAN;
  if (goal->by_target)
    st = goal_of_target(rod, goal, s, limit, p, plan, why, why_size);
  else
    plan->goal = goal->at;
  if (st == MSCR_OK) st = check_point(rod, &plan->goal, "goal", s, p, why, why_size);
  const mscr_path_point *g1 = &plan->goal;
  if (st == MSCR_OK && limit && g1->field > mscr_field_cap(limit, p->max_field, g1->field_angle, g1->azimuth))
    st = mscr_why(MSCR_ECURRENT, why, why_size,
                  "the goal field %g T is beyond the coils of %s at the clamp: at most %g T along it", g1->field,
                  mscr_system_name(s->system), mscr_field_cap(limit, p->max_field, g1->field_angle, g1->azimuth));
  if (st != MSCR_OK) {
    mscr_field_limit_free(limit);
    free(plan);
    return st;
  }
  /* The same field at the same plane: an angle wrapped into (-pi, pi], so that the routes' turns are the short
   * ones. */
  mscr_path_start from = *start;
  from.at.field_angle = atan2(sin(start->at.field_angle), cos(start->at.field_angle));
  const mscr_path_point p0 = from.at, p1 = plan->goal;
  mscr_catheter *kit = mscr_catheter_alloc(rod, &s->shaft, fmax(p0.advance, p1.advance));
  if (!kit) {
    mscr_field_limit_free(limit);
    free(plan);
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
  }
  int best_within = 0;
  follower f;
  follower_init(&f, kit, s, p);
  if ((st = start_state(&f, &from, why, why_size)) != MSCR_OK) goto fail;

  /* The goal's intended equilibrium: its field's ramp state. */
  const mscr_rod *goal_rod = rod_at(&f, p1.advance);
  if (!goal_rod) {
    st = MSCR_ENOMEM;
    goto fail;
  }
  mscr_state *ramp = f.trial.st;
  ramp->n_elements = goal_rod->n_elements;
  if ((st = mscr_shape_solve(goal_rod, p1.field, p1.field_angle, p, f.w, ramp)) != MSCR_OK) {
    mscr_why(st, why, why_size, "the ramp state of the goal field could not be solved: %s", mscr_strerror(st));
    goto fail;
  }
  mscr_space_from_plane(ramp->tip_x, ramp->tip_y, p1.azimuth, plan->goal_tip);
  plan->goal_tip_angle = ramp->tip_angle;

  /* The low-field route's level: a fraction of the straight rod's buckling field on the longer rod (which buckles
   * first), or of the maximum field when it does not buckle below it. */
  const mscr_rod *long_rod = rod_at(&f, fmax(p0.advance, p1.advance));
  if (!long_rod) {
    st = MSCR_ENOMEM;
    goto fail;
  }
  if ((st = mscr_branch_trace(long_rod, M_PI, p->max_field, p, f.w)) != MSCR_OK) {
    mscr_why(st, why, why_size, "the buckling field could not be found: %s", mscr_strerror(st));
    goto fail;
  }
  const double low = s->low_field_fraction * fmin(f.w->buckling_field, p->max_field);

  mscr_path_track *best = NULL;
  const mscr_route first = route == MSCR_ROUTE_AUTO ? MSCR_ROUTE_DIRECT : route;
  const mscr_route last = route == MSCR_ROUTE_AUTO ? MSCR_ROUTE_LOW_FIELD : route;
  const unsigned advance_variants[] = {0, VARIANT_ADVANCE_FIRST, VARIANT_ADVANCE_LAST};
  const size_t n_advance = p0.advance != p1.advance ? 3 : 1;
  for (unsigned r = first; r <= last && st == MSCR_OK; r++) {
    const unsigned n_other = r == MSCR_ROUTE_AZIMUTH || r == MSCR_ROUTE_LOW_FIELD ? 2 : 1;
    for (unsigned o = 0; o < n_other && st == MSCR_OK; o++)
      for (size_t a = 0; a < n_advance && st == MSCR_OK; a++) {
        const unsigned v = (o ? VARIANT_OTHER : 0) | advance_variants[a];
        mscr_path_leg legs[MSCR_PATH_LEGS_MAX];
        const size_t n = route_legs((mscr_route)r, v, &p0, &p1, low, legs);
        leg_geometry g[MSCR_PATH_LEGS_MAX];
        if ((st = legs_setup(rod, &p0, legs, n, s, p, g, why, why_size)) != MSCR_OK) break;
        mscr_path_track *t = NULL;
        if ((st = follow_legs(&f, g, n, &t)) != MSCR_OK) {
          mscr_why(st, why, why_size, "the %s route could not be followed: %s", route_names[r], mscr_strerror(st));
          break;
        }
        const mscr_path_waypoint *end = &t->waypoints[t->n_waypoints - 1];
        const double d[3] = {end->tip[0] - plan->goal_tip[0], end->tip[1] - plan->goal_tip[1],
                             end->tip[2] - plan->goal_tip[2]};
        const int arrived = t->snap.kind == MSCR_SNAP_NONE && norm3(d) <= s->arrival_tol;
        const int within = first_violation(t, limit, p->max_field) == t->n_waypoints;
        const int safe = arrived && within;
        if (plan->n_candidates < MSCR_PATH_CANDIDATES_MAX)
          plan->candidates[plan->n_candidates++] = (mscr_path_candidate){.route = (mscr_route)r,
                                                                         .variant = v,
                                                                         .safe = safe,
                                                                         .arrived = arrived,
                                                                         .duration = t->duration,
                                                                         .snap = t->snap.kind,
                                                                         .snap_time = t->snap.time,
                                                                         .within_limits = within};
        if (candidate_better(within, safe, t, best_within, plan->safe, best)) {
          mscr_path_track_free(best);
          best = t;
          best_within = within;
          plan->route = (mscr_route)r;
          plan->variant = v;
          plan->safe = safe;
          plan->arrived = arrived;
          memcpy(plan->legs, legs, n * sizeof *legs);
          plan->n_legs = n;
          memcpy(plan->arrival_tip, end->tip, sizeof plan->arrival_tip);
        } else {
          mscr_path_track_free(t);
        }
      }
  }
  if (st != MSCR_OK) {
    mscr_path_track_free(best);
    goto fail;
  }
  plan->track = best;
  /* No route within the coils (a forced one that leaves them): refused at its first field beyond them. */
  if ((st = track_currents(best, s, limit, p->max_field, why, why_size)) != MSCR_OK) {
    mscr_path_plan_free(plan);
    plan = NULL;
    goto fail;
  }
  mscr_field_limit_free(limit);
  mscr_catheter_free(kit);
  *out = plan;
  return plan->safe ? MSCR_OK : MSCR_EUNSAFE;

fail:
  mscr_field_limit_free(limit);
  mscr_catheter_free(kit);
  free(plan);
  return st;
}

/* ---------------------------------------------------------------------------------------------------------------
 * The direct move's verdict on a caller's kit
 * --------------------------------------------------------------------------------------------------------------- */

/* 1 when the two shafts are the same. */
mscr_status mscr_path_direct_check(mscr_catheter *c, const mscr_path_start *start, const mscr_path_point *to,
                                   const mscr_path_spec *s, const mscr_params *p, mscr_path_direct_result *out,
                                   char *why, size_t why_size)
{
  if (!c || !out || !to) return mscr_why(MSCR_EINVAL, why, why_size, "a kit, a goal and a result are needed");
  memset(out, 0, sizeof *out);
  out->snap.kind = MSCR_SNAP_NONE;
  out->snap.time = NAN;
  mscr_status st = check_common(c->plain_, start, s, p, why, why_size);
  if (st != MSCR_OK) return st;
  if ((st = check_point(c->plain_, to, "goal", s, p, why, why_size)) != MSCR_OK) return st;
  const double advance_max = fmax(start->at.advance, to->advance);
  if ((st = mscr_catheter_fits(c, &s->shaft, advance_max, "the path spec", why, why_size)) != MSCR_OK) return st;

  /* As mscr_path_plan_compute: the start's angle wrapped, its state, the goal's ramp state. */
  mscr_path_start from = *start;
  from.at.field_angle = atan2(sin(start->at.field_angle), cos(start->at.field_angle));
  const mscr_path_point p0 = from.at, p1 = *to;
  follower f;
  follower_init(&f, c, s, p);
  if ((st = start_state(&f, &from, why, why_size)) != MSCR_OK) return st;
  const mscr_rod *goal_rod = rod_at(&f, p1.advance);
  if (!goal_rod) return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
  mscr_state *ramp = f.trial.st;
  ramp->n_elements = goal_rod->n_elements;
  if ((st = mscr_shape_solve(goal_rod, p1.field, p1.field_angle, p, f.w, ramp)) != MSCR_OK)
    return mscr_why(st, why, why_size, "the ramp state of the goal field could not be solved: %s", mscr_strerror(st));
  mscr_space_from_plane(ramp->tip_x, ramp->tip_y, p1.azimuth, out->goal_tip);
  out->goal_tip_angle = ramp->tip_angle;

  /* The direct route's variants (the advance made with the rest, first or last), their durations known before they
   * are followed: the plan keeps the fastest safe one, so they are followed fastest first (ties in the plan's order)
   * until one is safe. When none is, the plan's rule picks among all of them. The buckling level that the plan
   * computes is the low-field route's alone. */
  const unsigned advance_variants[] = {0, VARIANT_ADVANCE_FIRST, VARIANT_ADVANCE_LAST};
  const size_t n_variants = p0.advance != p1.advance ? 3 : 1;
  leg_geometry g[3][MSCR_PATH_LEGS_MAX];
  size_t n_legs[3], order[3];
  double duration[3];
  for (size_t a = 0; a < n_variants; a++) {
    mscr_path_leg legs[MSCR_PATH_LEGS_MAX];
    n_legs[a] = route_legs(MSCR_ROUTE_DIRECT, advance_variants[a], &p0, &p1, 0.0, legs);
    if ((st = legs_setup(c->plain_, &p0, legs, n_legs[a], s, p, g[a], why, why_size)) != MSCR_OK) return st;
    duration[a] = g[a][n_legs[a] - 1].t0 + g[a][n_legs[a] - 1].cum[TIME_PIECES];
    size_t i = a;
    for (; i > 0 && duration[order[i - 1]] > duration[a]; i--)
      order[i] = order[i - 1];
    order[i] = a;
  }
  struct {
    mscr_path_track t;
    mscr_path_waypoint last;
    int safe, arrived, followed;
  } cand[3];
  /* Those not followed are left out of the choice below. */
  memset(cand, 0, sizeof cand);
  for (size_t k = 0; k < n_variants; k++) {
    const size_t a = order[k];
    unsigned solves = 0;
    /* Widened steps first; a variant they do not find safe (a snap, an arrival elsewhere, a failure) is followed
     * again at the spec's steps from the start, as the plan follows it, so that what is reported unsafe is the plan's
     * answer itself. */
    for (int pass = 0; pass < 2; pass++) {
      f.failure = MSCR_OK;
      f.widen = pass == 0 ? DIRECT_WIDEN_TIP : 1.0;
      f.widen_angle = pass == 0 ? DIRECT_WIDEN_ANGLE : 1.0;
      memset(&cand[a].t, 0, sizeof cand[a].t);
      cand[a].t.waypoints = &cand[a].last;
      track_builder tb = {.t = &cand[a].t, .cap = 1, .last_only = 1};
      st = follow_into(&f, g[a], n_legs[a], &tb);
      solves += cand[a].t.solves;
      if (st != MSCR_OK && pass == 1)
        return mscr_why(st, why, why_size, "the direct route could not be followed: %s", mscr_strerror(st));
      const mscr_path_waypoint *end = &cand[a].last;
      const double d[3] = {end->tip[0] - out->goal_tip[0], end->tip[1] - out->goal_tip[1],
                           end->tip[2] - out->goal_tip[2]};
      cand[a].arrived =
          st == MSCR_OK && !f.gave_up && cand[a].t.snap.kind == MSCR_SNAP_NONE && norm3(d) <= s->arrival_tol;
      cand[a].safe = cand[a].arrived;
      if (cand[a].safe) break;
    }
    cand[a].t.solves = solves;
    cand[a].followed = 1;
    if (cand[a].safe) break;
  }
  /* The plan's choice among those followed, in its order. */
  size_t best = n_variants;
  for (size_t a = 0; a < n_variants; a++)
    if (cand[a].followed &&
        (best == n_variants || candidate_better(1, cand[a].safe, &cand[a].t, 1, cand[best].safe, &cand[best].t)))
      best = a;
  out->safe = cand[best].safe;
  out->arrived = cand[best].arrived;
  out->variant = advance_variants[best];
  out->duration = cand[best].t.duration;
  out->snap = cand[best].t.snap;
  memcpy(out->arrival_tip, cand[best].last.tip, sizeof out->arrival_tip);
  out->arrival_tip_angle = cand[best].last.tip_angle;
  for (size_t a = 0; a < n_variants; a++)
    if (cand[a].followed) out->solves += cand[a].t.solves;
  return out->safe ? MSCR_OK : MSCR_EUNSAFE;
}

const char *mscr_path_unsafe_text(const mscr_path_snap *snap, const double arrival_tip[3], const double goal_tip[3],
                                  char *buf, size_t size)
{
  if (!buf || size == 0) return buf;
  if (snap->kind != MSCR_SNAP_NONE) {
    snprintf(buf, size, "it snaps (%s) at %.4g s, at the field (%.6g, %.6g, %.6g) T, from the tip (%.6g, %.6g, %.6g) m",
             mscr_snap_kind_name(snap->kind), snap->time, snap->field_vector[0], snap->field_vector[1],
             snap->field_vector[2], snap->before.tip[0], snap->before.tip[1], snap->before.tip[2]);
    return buf;
  }
  const double *a = arrival_tip, *g = goal_tip;
  const double d[3] = {a[0] - g[0], a[1] - g[1], a[2] - g[2]};
  snprintf(buf, size, "it arrives on another equilibrium, the tip at (%.6g, %.6g, %.6g) m, %.3g m from the goal's",
           a[0], a[1], a[2], norm3(d));
  return buf;
}
