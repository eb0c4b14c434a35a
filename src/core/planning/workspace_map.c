/* Workspace and force maps: the step-1 tip over a (B1, psi) grid, the force available from each tip, and the outlines
 * of the swept region, whose geometry (rasterisation, marching squares, simplification, joining) is mscr_outline.h's
 * (see mscr_workspace_map.h for the method and its error). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "mscr/mscr_catheter.h"
#include "mscr/mscr_contact.h"
#include "mscr/mscr_outline.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_reach.h"
#include "mscr/mscr_workspace_map.h"
#include "solver.h"
#include "why.h"
#include "workspace_map_kit.h"

/* A column's continuation must end within this of a fresh ramp to max_field [m]; both solve the same equations to
 * newton_tol, so on the same branch they agree to about 1e-12 m. */
static const double COLUMN_CHECK_TOL = 1e-8;
/* Nodes of empty border around the tips' bounding box, so that every traced outline closes inside the raster. */
static const size_t RASTER_PAD = 2;

void mscr_workspace_map_spec_default(mscr_workspace_map_spec *s)
{
  mscr_params p;
  mscr_params_default(&p);
  s->max_field = p.max_field;
  s->field_step = 1e-3;
  s->angle_step = M_PI / 180.0;
  s->force_min = 0.1;
  s->raster_size = 1024;
  s->tip_spacing = 0.5e-3;
  s->subdivisions_max = 32;
  s->contact_max_steps = 64;
  s->angle_bisections_max = 12;
  s->continuity_angle = 0.5;
  s->outline_tolerance = 0.25;
  s->threads = 0;
  s->cancel = NULL;
  s->field_limit = NULL;
}

/* 1 once the caller asked the computation to stop: the loops below look at this before every solve. */
static int cancelled(const mscr_workspace_map_spec *s) { return s->cancel && *s->cancel != 0; }

/* Grid counts of a checked spec. */
static size_t field_intervals(const mscr_workspace_map_spec *s) { return (size_t)ceil(s->max_field / s->field_step - 1e-9); }
static size_t half_turn_steps(const mscr_workspace_map_spec *s) { return (size_t)ceil(M_PI / s->angle_step - 1e-9); }

mscr_status mscr_workspace_map_spec_check(const mscr_workspace_map_spec *s, const mscr_params *p, char *why,
                                          size_t why_size)
{
  if (!s || !p) return mscr_why(MSCR_EINVAL, why, why_size, "no spec or no parameters given");
  if (!isfinite(s->max_field) || !(s->max_field > 0.0))
    return mscr_why(MSCR_EINVAL, why, why_size, "max_field must be a positive field (got %g T)", s->max_field);
  if (s->max_field > p->max_field)
    return mscr_why(MSCR_EFIELD, why, why_size, "max_field %g T is above the solver's maximum field %g T", s->max_field,
                    p->max_field);
  if (!isfinite(s->field_step) || !(s->field_step > 0.0))
    return mscr_why(MSCR_EINVAL, why, why_size, "field_step must be positive (got %g T)", s->field_step);
  if (s->field_step > s->max_field)
    return mscr_why(MSCR_EINVAL, why, why_size, "field_step %g T is larger than max_field %g T", s->field_step,
                    s->max_field);
  if (!isfinite(s->angle_step) || !(s->angle_step > 0.0))
    return mscr_why(MSCR_EINVAL, why, why_size, "angle_step must be positive (got %g rad)", s->angle_step);
  if (s->angle_step > M_PI / 2.0)
    return mscr_why(MSCR_EINVAL, why, why_size, "angle_step %g rad is above pi / 2 (two steps per half turn)",
                    s->angle_step);
  /* Compare in floating point first so that an absurdly fine step cannot overflow the counts. */
  const double n_fields = floor(s->max_field / s->field_step) + 2.0;
  const double n_angles = 2.0 * floor(M_PI / s->angle_step) + 3.0;
  if (n_fields * n_angles > 2.0 * MSCR_WORKSPACE_MAP_SAMPLES_MAX ||
      (double)(field_intervals(s) + 1) * (double)(2 * half_turn_steps(s) + 1) > MSCR_WORKSPACE_MAP_SAMPLES_MAX)
    return mscr_why(MSCR_EINVAL, why, why_size,
                    "a field step of %g T and an angle step of %g rad give about %.3g x %.3g samples, above the limit "
                    "of %d samples",
                    s->field_step, s->angle_step, n_fields - 1.0, n_angles - 2.0, MSCR_WORKSPACE_MAP_SAMPLES_MAX);
  if (!isfinite(s->force_min) || !(s->force_min > 0.0))
    return mscr_why(MSCR_EINVAL, why, why_size, "force_min must be a positive force (got %g N)", s->force_min);
  if (s->raster_size < MSCR_WORKSPACE_MAP_RASTER_MIN || s->raster_size > MSCR_WORKSPACE_MAP_RASTER_MAX)
    return mscr_why(MSCR_EINVAL, why, why_size, "raster_size must be in [%d, %d] (got %zu)",
                    MSCR_WORKSPACE_MAP_RASTER_MIN, MSCR_WORKSPACE_MAP_RASTER_MAX, s->raster_size);
  if (!isfinite(s->tip_spacing) || !(s->tip_spacing > 0.0))
    return mscr_why(MSCR_EINVAL, why, why_size, "tip_spacing must be a positive length (got %g m)", s->tip_spacing);
  if (s->subdivisions_max < 1 || s->subdivisions_max > 1024)
    return mscr_why(MSCR_EINVAL, why, why_size, "subdivisions_max must be in [1, 1024] (got %u)", s->subdivisions_max);
  if (s->contact_max_steps < 1)
    return mscr_why(MSCR_EINVAL, why, why_size, "contact_max_steps must be at least 1 (got %u)", s->contact_max_steps);
  if (s->angle_bisections_max > 30)
    return mscr_why(MSCR_EINVAL, why, why_size, "angle_bisections_max must be at most 30 (got %u)",
                    s->angle_bisections_max);
  if (!isfinite(s->continuity_angle) || !(s->continuity_angle > 0.0))
    return mscr_why(MSCR_EINVAL, why, why_size, "continuity_angle must be positive (got %g rad)", s->continuity_angle);
  if (!isfinite(s->outline_tolerance) || s->outline_tolerance < 0.0 || s->outline_tolerance > 1.0)
    return mscr_why(MSCR_EINVAL, why, why_size, "outline_tolerance must be in [0, 1] (got %g)", s->outline_tolerance);
  return MSCR_OK;
}

double mscr_workspace_map_work(const mscr_workspace_map_spec *s, size_t n_elements)
{
  return (double)n_elements * (double)(field_intervals(s) + 1) * (double)(2 * half_turn_steps(s) + 1);
}

mscr_status mscr_workspace_map_work_check(const mscr_workspace_map_spec *s, size_t n_elements, char *why,
                                          size_t why_size)
{
  const double work = mscr_workspace_map_work(s, n_elements);
  if (work > MSCR_WORKSPACE_MAP_WORK_MAX)
    return mscr_why(MSCR_EINVAL, why, why_size,
                    "a map of %zu elements x %zu fields x %zu directions is %.3g element-samples of work, above the "
                    "bound of %.3g (MSCR_WORKSPACE_MAP_WORK_MAX)",
                    n_elements, field_intervals(s) + 1, 2 * half_turn_steps(s) + 1, work, MSCR_WORKSPACE_MAP_WORK_MAX);
  return MSCR_OK;
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* Columns: the step-1 states of one psi over the field grid, and the points of its tip curve for the outline.      */

/* A point of a column's tip curve: the grid samples and, on steep stretches, states between them. */
typedef struct {
  double field, x, y, angle, force;
  int joined; /* 1 when the curve is continuous from the previous point (no snap, both solved) */
} curve_point;

typedef struct {
  curve_point *p;
  size_t n, cap;
  double psi; /* [rad] the column's field angle */
} curve;

static int curve_push(curve *c, double field, const mscr_state *s, double force, int joined)
{
  if (c->n == c->cap) {
    const size_t cap = c->cap ? 2 * c->cap : 128;
    curve_point *grown = realloc(c->p, cap * sizeof *grown);
    if (!grown) return 0;
    c->p = grown;
    c->cap = cap;
  }
  curve_point *q = &c->p[c->n++];
  q->field = field;
  q->x = s ? s->tip_x : NAN;
  q->y = s ? s->tip_y : NAN;
  q->angle = s ? s->tip_angle : NAN;
  q->force = force;
  q->joined = joined;
  return 1;
}

/* Per-thread solver objects: a workspace, scratch states and the step-1 states of the column being computed. A worker
 * on a catheter kit (workspace_map_kit.h) takes the rod's scratch and two of its states from the kit, and sizes the
 * rest to the kit's capacity, so that moving it along the advances allocates nothing but the maps themselves. */
typedef struct {
  const mscr_catheter *kit; /* NULL, or the kit that owns w, cur and pinned */
  mscr_scratch *w;
  mscr_state *cur, *next, *sub, *pinned, *check;
  mscr_state **column; /* n_fields states */
  size_t n_column;
  int seeded;          /* 1: step 2 of a sample starts from the answer at the next field (contact_seeded) */
} worker;

static void worker_free(worker *k)
{
  if (!k->kit) {
    mscr_scratch_free(k->w);
    mscr_state_free(k->cur);
    mscr_state_free(k->pinned);
  }
  mscr_state_free(k->next);
  mscr_state_free(k->sub);
  mscr_state_free(k->check);
  if (k->column)
    for (size_t f = 0; f < k->n_column; f++) mscr_state_free(k->column[f]);
  free(k->column);
  memset(k, 0, sizeof *k);
}

/* A worker for rods of up to n_elements elements (kit: the kit's capacity) and columns of n_fields samples. */
static int worker_alloc(worker *k, size_t n_elements, size_t n_fields, const mscr_catheter *kit)
{
  memset(k, 0, sizeof *k);
  k->kit = kit;
  if (kit) {
    k->w = kit->scratch;
    k->cur = kit->free_state;
    k->pinned = kit->pinned_state;
  } else {
    k->w = mscr_scratch_alloc(n_elements);
    k->cur = mscr_state_alloc(n_elements);
    k->pinned = mscr_state_alloc(n_elements);
  }
  k->next = mscr_state_alloc(n_elements);
  k->sub = mscr_state_alloc(n_elements);
  k->check = mscr_state_alloc(n_elements);
  k->column = calloc(n_fields, sizeof *k->column);
  if (!k->w || !k->cur || !k->next || !k->sub || !k->pinned || !k->check || !k->column) return 0;
  k->n_column = n_fields;
  for (size_t f = 0; f < n_fields; f++)
    if (!(k->column[f] = mscr_state_alloc(n_elements))) return 0;
  return 1;
}

/* Size the worker's own states to a rod of n_elements (at most what they were allocated for); the kit sizes its own. */
static void worker_fit(worker *k, size_t n_elements)
{
  k->next->n_elements = k->sub->n_elements = k->check->n_elements = n_elements;
  for (size_t f = 0; f < k->n_column; f++) k->column[f]->n_elements = n_elements;
}

/* What one column produced, besides its samples. */
typedef struct {
  size_t snaps, retraced, folds, singular, force_failures, step1_failures, refinement;
  int nomem;
} column_counts;

static double field_at(size_t f, size_t n_intervals, double max_field)
{
  return f == n_intervals ? max_field : max_field * (double)f / (double)n_intervals;
}

static int is_straight(const mscr_state *s)
{
  for (size_t i = 0; i < s->n_elements; i++)
    if (s->theta[i] != 0.0) return 0;
  return 1;
}

static void sample_step1(mscr_workspace_map_sample *o, double field, double psi, const mscr_state *s, mscr_status st)
{
  o->field = field;
  o->field_angle = psi;
  o->mirrored = 0;
  o->status = st;
  o->snapped = 0;
  o->tip_x = st == MSCR_OK ? s->tip_x : NAN;
  o->tip_y = st == MSCR_OK ? s->tip_y : NAN;
  o->tip_angle = st == MSCR_OK ? s->tip_angle : NAN;
  o->force = NAN;
  o->force_field = NAN;
  o->force_status = MSCR_EINVAL;
}

/* Sample the tip curve between b0 (tip x0, y0) and b1 by fresh ramps at the midpoints, recursively where the tips
 * are farther apart than tip_spacing and the depth allows, pushing the points in field order. The state at b1 is
 * solved first so that its distance from b0's tip decides. 0 on failure (status in *st, MSCR_ENOMEM included). */
static int refine_fresh(const mscr_rod *rod, double psi, double b0, double x0, double y0, double b1, unsigned depth,
                        unsigned depth_max, const mscr_workspace_map_spec *s, const mscr_params *p, worker *k,
                        curve *c, column_counts *cc, mscr_status *st)
{
  if (cancelled(s)) {
    *st = MSCR_ECANCELED;
    return 0;
  }
  if ((*st = mscr_shape_solve(rod, b1, psi, p, k->w, k->sub)) != MSCR_OK) return 0;
  if (depth >= depth_max || hypot(k->sub->tip_x - x0, k->sub->tip_y - y0) <= s->tip_spacing) return 1;
  const double bm = 0.5 * (b0 + b1);
  if (!refine_fresh(rod, psi, b0, x0, y0, bm, depth + 1, depth_max, s, p, k, c, cc, st)) return 0;
  /* k->sub now holds the state at bm. */
  const double xm = k->sub->tip_x, ym = k->sub->tip_y;
  if (!curve_push(c, bm, k->sub, NAN, 1)) {
    *st = MSCR_ENOMEM;
    return 0;
  }
  cc->refinement++;
  return refine_fresh(rod, psi, bm, xm, ym, b1, depth + 1, depth_max, s, p, k, c, cc, st);
}

/* Advance k->cur from field b0 to b1 along its branch. Steep stretches (tip moving more than tip_spacing) are walked
 * in pieces whose tips go to the curve; a piece that cannot be continued means the branch folds: the rod snaps, and
 * the state is a fresh ramp to b1. Returns 1 when the rod snapped, 0 when it followed the branch, -1 when the fresh
 * ramp failed (status in *st) and -2 when out of memory. */
static int column_advance(const mscr_rod *rod, double psi, double b0, double b1, const mscr_workspace_map_spec *s,
                          const mscr_params *p, worker *k, curve *c, column_counts *cc, mscr_status *st)
{
  mscr_status r = mscr_shape_continue(rod, k->cur, b1, psi, p, k->w, k->next);
  const int direct = r == MSCR_OK && k->next->stable_in_plane;
  const double dist = direct ? hypot(k->next->tip_x - k->cur->tip_x, k->next->tip_y - k->cur->tip_y) : INFINITY;
  if (direct && dist <= s->tip_spacing) {
    mscr_state_copy(k->cur, k->next);
    return 0;
  }
  unsigned pieces = s->subdivisions_max;
  if (direct) {
    const double want = ceil(dist / s->tip_spacing);
    if (want < pieces) pieces = (unsigned)want;
  }
  mscr_state_copy(k->sub, k->cur);
  const size_t mark = c->n;
  int followed = 1;
  for (unsigned q = 1; q <= pieces; q++) {
    const double b = q == pieces ? b1 : b0 + (b1 - b0) * (double)q / (double)pieces;
    r = mscr_shape_continue(rod, k->sub, b, psi, p, k->w, k->sub);
    if (r != MSCR_OK || !k->sub->stable_in_plane) {
      followed = 0;
      break;
    }
    if (q < pieces && !curve_push(c, b, k->sub, NAN, 1)) return -2;
  }
  if (followed) {
    cc->refinement += c->n - mark;
    mscr_state_copy(k->cur, k->sub);
    return 0;
  }
  if (psi == M_PI && is_straight(k->cur)) {
    /* The pieces that stayed straight (tip at (L, 0)) before the buckling field are redone below. */
    c->n = mark;
  } else {
    /* The pieces before the fold are on the branch the rod leaves; keep them, they are reachable tips. */
    cc->refinement += c->n - mark;
  }
  /* At psi = pi the straight rod loses stability at the buckling field and the bent branch grows from it
   * continuously (a pitchfork, not a snap), its tip angle like sqrt(B - B_c): the stretch is sampled by bisection. */
  if (psi == M_PI && is_straight(k->cur)) {
    const double depth = 2.0 * ceil(log2((double)s->subdivisions_max));
    if (!refine_fresh(rod, psi, b0, k->cur->tip_x, k->cur->tip_y, b1, 0, (unsigned)depth, s, p, k, c, cc, st))
      return *st == MSCR_ENOMEM ? -2 : -1;
    *st = mscr_shape_solve(rod, b1, psi, p, k->w, k->cur);
    return *st == MSCR_OK ? 0 : -1;
  }
  *st = mscr_shape_solve(rod, b1, psi, p, k->w, k->cur);
  return *st == MSCR_OK ? 1 : -1;
}

/* Step 1 of the column psi by continuation along the field grid; 1 when it ends where a fresh ramp to max_field does,
 * 0 when it must be recomputed the slow way, -2 when out of memory. */
static int column_fast(const mscr_rod *rod, double psi, size_t n_intervals, const mscr_workspace_map_spec *s,
                       const mscr_params *p, worker *k, mscr_workspace_map_sample *col, curve *c, column_counts *cc)
{
  const double bmax = s->max_field;
  const mscr_status check_st = mscr_shape_solve(rod, bmax, psi, p, k->w, k->check);
  mscr_status st = mscr_shape_solve(rod, 0.0, psi, p, k->w, k->cur);
  if (check_st != MSCR_OK || st != MSCR_OK) return 0;
  sample_step1(&col[0], 0.0, psi, k->cur, st);
  mscr_state_copy(k->column[0], k->cur);
  if (!curve_push(c, 0.0, k->cur, NAN, 0)) return -2;
  for (size_t f = 1; f <= n_intervals; f++) {
    if (cancelled(s)) return 0;
    const double b0 = field_at(f - 1, n_intervals, bmax), b1 = field_at(f, n_intervals, bmax);
    const int r = column_advance(rod, psi, b0, b1, s, p, k, c, cc, &st);
    if (r == -2) return -2;
    if (r == -1) return 0;
    sample_step1(&col[f], b1, psi, k->cur, MSCR_OK);
    col[f].snapped = r == 1;
    mscr_state_copy(k->column[f], k->cur);
    if (!curve_push(c, b1, k->cur, NAN, r == 0)) return -2;
  }
  return hypot(k->cur->tip_x - k->check->tip_x, k->cur->tip_y - k->check->tip_y) <= COLUMN_CHECK_TOL;
}

/* Step 1 of the column psi by a fresh ramp at every field: the reference the fast path is checked against. Neighbours
 * are joined where their tip angles stay within continuity_angle. */
static int column_slow(const mscr_rod *rod, double psi, size_t n_intervals, const mscr_workspace_map_spec *s,
                       const mscr_params *p, worker *k, mscr_workspace_map_sample *col, curve *c)
{
  c->n = 0;
  double prev_angle = NAN;
  for (size_t f = 0; f <= n_intervals; f++) {
    if (cancelled(s)) return -3;
    const double b = field_at(f, n_intervals, s->max_field);
    const mscr_status st = mscr_shape_solve(rod, b, psi, p, k->w, k->column[f]);
    const int solved = st == MSCR_OK && k->column[f]->stable_in_plane;
    sample_step1(&col[f], b, psi, k->column[f], solved ? MSCR_OK : (st == MSCR_OK ? MSCR_EMAXITER : st));
    const int joined = solved && isfinite(prev_angle) && fabs(k->column[f]->tip_angle - prev_angle) <= s->continuity_angle;
    col[f].snapped = solved && isfinite(prev_angle) && !joined;
    if (!curve_push(c, b, solved ? k->column[f] : NULL, NAN, joined)) return -2;
    prev_angle = solved ? k->column[f]->tip_angle : NAN;
  }
  return 1;
}

/* Step 1 of the column psi: fast, checked against a fresh ramp, else slow. 0, -2 when out of memory, -3 when
 * cancelled. */
static int column_step1(const mscr_rod *rod, double psi, size_t n_intervals, const mscr_workspace_map_spec *s,
                        const mscr_params *p, worker *k, mscr_workspace_map_sample *col, curve *c, column_counts *cc)
{
  c->n = 0;
  column_counts fast = *cc;
  const int r = column_fast(rod, psi, n_intervals, s, p, k, col, c, &fast);
  if (r == -2) return -2;
  if (r == 1) {
    *cc = fast;
    return 0;
  }
  if (cancelled(s)) return -3;
  cc->retraced++;
  /* column_slow returns 1 when done, this function 0: refine_interval takes anything else for out of memory (or, -3,
   * for a cancellation, after which nothing of the map is used). */
  const int slow = column_slow(rod, psi, n_intervals, s, p, k, col, c);
  return slow == 1 ? 0 : slow;
}

/* [N] the force of a column at field b, linear between the samples that bracket it; NAN inside a step where the rod
 * snaps (the samples at its ends are on different branches). */
static double column_force_at(const mscr_workspace_map_sample *col, size_t n_intervals, double b)
{
  size_t lo = 0, hi = n_intervals;
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    if (col[mid].field <= b)
      lo = mid;
    else
      hi = mid;
  }
  if (b <= col[lo].field) return col[lo].force;
  if (b >= col[hi].field) return col[hi].force;
  if (col[hi].snapped) return NAN;
  const double u = (b - col[lo].field) / (col[hi].field - col[lo].field);
  return (1.0 - u) * col[lo].force + u * col[hi].force;
}

/* Step 2 at the step-1 state `start` by Newton at max_field from the seed z, the answer at the column's next field,
 * instead of following the pinned branch up from B1. Taken only when Newton converges to a stable state whose shooting
 * Jacobian has the sign of determinant it has at B1: the continuation keeps that sign along the whole branch (a change
 * marks its fold). 1 when taken (k->pinned holds it). */
static int contact_seeded(const mscr_rod *rod, const mscr_state *start, const double z[3], double max_field,
                          const mscr_params *p, worker *k)
{
  /* The straight rod has no step-2 answer (mscr_contact_solve: MSCR_ESINGULAR); a seed must not give it one. */
  if (is_straight(start)) return 0;
  mscr_direction dir;
  mscr_direction_set(&dir, start->field_angle);
  double r[3], jac[9];
  const double z0[3] = {start->tip_angle, 0.0, 0.0};
  mscr_shoot2(rod, z0, start->field, &dir, start->tip_x, start->tip_y, NULL, r, jac, NULL);
  const double det0 = mscr_det3(jac);
  if (!(det0 != 0.0) || mscr_contact_repin(rod, z, start, max_field, p, k->w, k->pinned) != MSCR_OK) return 0;
  const double z1[3] = {k->pinned->tip_angle, k->pinned->force_x, k->pinned->force_y};
  mscr_shoot2(rod, z1, max_field, &dir, start->tip_x, start->tip_y, NULL, r, jac, NULL);
  const double det = mscr_det3(jac);
  return det != 0.0 && (det > 0.0) == (det0 > 0.0);
}

/* The whole column psi: step 1, then step 2 at every sample, then the forces on the curve points. */
static void column_compute(const mscr_rod *rod, double psi, size_t n_intervals, const mscr_workspace_map_spec *s,
                           const mscr_params *p, worker *k, mscr_workspace_map_sample *col, curve *c,
                           column_counts *cc)
{
  c->psi = psi;
  const int r = column_step1(rod, psi, n_intervals, s, p, k, col, c, cc);
  if (r == -2) cc->nomem = 1;
  if (r != 0) return;
  /* Step 2 raises the field to max_field, or with a field limit to the smaller of its caps along psi and -psi (the
   * column and its mirror image share their step 2). */
  const double b2 = s->field_limit ? fmin(mscr_field_cap(s->field_limit, s->max_field, psi, 0.0),
                                          mscr_field_cap(s->field_limit, s->max_field, -psi, 0.0))
                                   : s->max_field;
  mscr_params pc = *p;
  pc.continuation_max_steps = s->contact_max_steps;
  /* With seeds, from the largest field down, so that the next field's answer is there; a seed that failed is not
   * tried again below it (the pinned branches of nearly straight rods creep, and Newton from a neighbour's answer
   * fails there too). */
  double z[3] = {NAN, NAN, NAN};
  int seed_failed = 0;
  for (size_t i = 0; i <= n_intervals; i++) {
    if (cancelled(s)) return;
    const size_t f = k->seeded ? n_intervals - i : i;
    mscr_workspace_map_sample *o = &col[f];
    if (o->status != MSCR_OK) {
      cc->step1_failures++;
      z[0] = NAN;
      continue;
    }
    if (o->snapped) cc->snaps++;
    if (o->field > b2) {
      /* Beyond the coils' step 2: no force (the sample itself is cut by limit_cut where it lies beyond them). */
      o->force = NAN;
      o->force_field = NAN;
      o->force_status = MSCR_ECURRENT;
      z[0] = NAN;
      continue;
    }
    const int seed = k->seeded && !seed_failed && isfinite(z[0]) && (f == n_intervals || !col[f + 1].snapped);
    const int taken = seed && contact_seeded(rod, k->column[f], z, b2, &pc, k);
    if (seed && !taken) seed_failed = 1;
    const mscr_status st = taken ? MSCR_OK : mscr_contact_solve(rod, k->column[f], b2, &pc, k->w, k->pinned);
    o->force_status = st;
    z[0] = NAN;
    if ((st == MSCR_OK || st == MSCR_EFOLD) && k->pinned->stable_in_plane) {
      o->force = mscr_contact_force(k->pinned);
      o->force_field = k->pinned->field;
      if (st == MSCR_EFOLD) cc->folds++;
      if (st == MSCR_OK) {
        z[0] = k->pinned->tip_angle;
        z[1] = k->pinned->force_x;
        z[2] = k->pinned->force_y;
      }
    } else if (st == MSCR_ESINGULAR) {
      cc->singular++;
    } else {
      cc->force_failures++;
    }
  }
  for (size_t i = 0; i < c->n; i++) c->p[i].force = column_force_at(col, n_intervals, c->p[i].field);
}

/* Columns between two neighbouring grid columns, in increasing psi, for the outline only. */
typedef struct {
  curve *c;
  size_t n, cap;
} curve_set;

static curve *curve_set_add(curve_set *cs)
{
  if (cs->n == cs->cap) {
    const size_t cap = cs->cap ? 2 * cs->cap : 4;
    curve *grown = realloc(cs->c, cap * sizeof *grown);
    if (!grown) return NULL;
    cs->c = grown;
    cs->cap = cap;
  }
  curve *c = &cs->c[cs->n++];
  memset(c, 0, sizeof *c);
  return c;
}

static void curve_set_free(curve_set *cs)
{
  for (size_t i = 0; i < cs->n; i++) free(cs->c[i].p);
  free(cs->c);
  memset(cs, 0, sizeof *cs);
}

/* [m] the largest distance between the tips of two columns at the same field. */
static double column_gap(const mscr_workspace_map_sample *u, const mscr_workspace_map_sample *v, size_t n_fields)
{
  double gap = 0.0;
  for (size_t f = 0; f < n_fields; f++)
    if (u[f].status == MSCR_OK && v[f].status == MSCR_OK) gap = fmax(gap, hypot(u[f].tip_x - v[f].tip_x, u[f].tip_y - v[f].tip_y));
  return gap;
}

/* The ends of a grid interval of psi, for the forces of the columns inside it (linear in psi between the grid
 * columns' forces at the same field). */
typedef struct {
  double psi0, psi1;
  const mscr_workspace_map_sample *col0, *col1;
} grid_interval;

/* Where two neighbouring columns (psi_l, psi_r) have tips farther apart than tip_spacing at some field, add the
 * column halfway and recurse on both halves, up to angle_bisections_max levels. 0 when out of memory. */
static int refine_interval(const mscr_rod *rod, const mscr_workspace_map_spec *s, const mscr_params *p, worker *k,
                           size_t n_intervals, double psi_l, const mscr_workspace_map_sample *col_l, double psi_r,
                           const mscr_workspace_map_sample *col_r, const grid_interval *gi, unsigned depth,
                           curve_set *out, column_counts *cc)
{
  if (cancelled(s) || depth >= s->angle_bisections_max || column_gap(col_l, col_r, n_intervals + 1) <= s->tip_spacing)
    return 1;
  const double psi = 0.5 * (psi_l + psi_r);
  mscr_workspace_map_sample *col = malloc((n_intervals + 1) * sizeof *col);
  if (!col) return 0;
  curve mid = {.psi = psi};
  int ok = column_step1(rod, psi, n_intervals, s, p, k, col, &mid, cc) == 0;
  if (ok) {
    const double u = (psi - gi->psi0) / (gi->psi1 - gi->psi0);
    for (size_t i = 0; i < mid.n; i++)
      mid.p[i].force = (1.0 - u) * column_force_at(gi->col0, n_intervals, mid.p[i].field) +
                       u * column_force_at(gi->col1, n_intervals, mid.p[i].field);
    cc->refinement += mid.n;
    ok = refine_interval(rod, s, p, k, n_intervals, psi_l, col_l, psi, col, gi, depth + 1, out, cc);
  }
  curve *slot = ok ? curve_set_add(out) : NULL;
  if (slot) {
    *slot = mid;
    mid.p = NULL;
    ok = refine_interval(rod, s, p, k, n_intervals, psi, col, psi_r, col_r, gi, depth + 1, out, cc);
  } else {
    ok = 0;
  }
  free(mid.p);
  free(col);
  return ok;
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* The raster: nodes inside the swept triangles, with the largest force interpolated onto them (mscr_outline.h).   */

static mscr_outline_vertex outline_vertex(const curve_point *a)
{
  const mscr_outline_vertex v = {.x = a->x, .y = a->y, .value = a->force};
  return v;
}

static int same_branch(const curve_point *a, const curve_point *b, double continuity_angle)
{
  return fabs(a->angle - b->angle) <= continuity_angle;
}

static int point_solved(const curve_point *a) { return isfinite(a->x) && isfinite(a->y); }

/* Triangulate the strip between the tip curves of two neighbouring columns by walking both in field order (each
 * triangle advances one of them by one point) and rasterise every triangle whose edges stay on one branch. */
static void raster_strip(mscr_outline_raster *g, const curve *u, const curve *v, double continuity_angle)
{
  size_t i = 0, k = 0;
  while (i + 1 < u->n || k + 1 < v->n) {
    const int advance_u = k + 1 >= v->n || (i + 1 < u->n && u->p[i + 1].field <= v->p[k + 1].field);
    const curve_point *a = &u->p[i], *b = &v->p[k], *c;
    int along;
    if (advance_u) {
      c = &u->p[i + 1];
      along = c->joined;
      i++;
    } else {
      c = &v->p[k + 1];
      along = c->joined;
      k++;
    }
    if (!along || !point_solved(a) || !point_solved(b) || !point_solved(c)) continue;
    if (!same_branch(a, b, continuity_angle) || !same_branch(b, c, continuity_angle) ||
        !same_branch(a, c, continuity_angle))
      continue;
    const mscr_outline_vertex va = outline_vertex(a), vb = outline_vertex(b), vc = outline_vertex(c);
    mscr_outline_raster_triangle(g, &va, &vb, &vc);
  }
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* The map.                                                                                                         */

static void sample_mirror(mscr_workspace_map_sample *dst, const mscr_workspace_map_sample *src)
{
  *dst = *src;
  dst->field_angle = -src->field_angle;
  dst->mirrored = 1;
  dst->tip_y = -src->tip_y;
  dst->tip_angle = -src->tip_angle;
}

static int curve_mirror(curve *dst, const curve *src)
{
  if (dst->cap < src->n) {
    curve_point *grown = realloc(dst->p, src->n * sizeof *grown);
    if (!grown) return 0;
    dst->p = grown;
    dst->cap = src->n;
  }
  for (size_t i = 0; i < src->n; i++) {
    dst->p[i] = src->p[i];
    dst->p[i].y = -src->p[i].y;
    dst->p[i].angle = -src->p[i].angle;
  }
  dst->n = src->n;
  dst->psi = -src->psi;
  return 1;
}

/* With a field limit: the samples and curve points whose field is beyond the limit along their field angle leave the
 * reachable set (a sample's status MSCR_ECURRENT, its tip and force NAN; a curve point unsolved). The fields rise
 * along a column, so each column is cut above its cap. */
static void curve_cut(curve *c, const mscr_workspace_map_spec *s)
{
  const double cap = mscr_field_cap(s->field_limit, s->max_field, c->psi, 0.0);
  for (size_t i = 0; i < c->n; i++)
    if (c->p[i].field > cap) c->p[i].x = c->p[i].y = NAN;
}

static void limit_cut(const mscr_workspace_map_spec *s, mscr_workspace_map *map, curve *curves, curve_set *subs)
{
  if (!s->field_limit) return;
  for (size_t a = 0; a < map->n_angles; a++) {
    for (size_t f = 0; f < map->n_fields; f++) {
      mscr_workspace_map_sample *o = &map->samples[a * map->n_fields + f];
      if (o->field > mscr_field_cap(s->field_limit, s->max_field, o->field_angle, 0.0)) {
        o->status = MSCR_ECURRENT;
        o->tip_x = o->tip_y = o->tip_angle = NAN;
        o->force = o->force_field = NAN;
        o->force_status = MSCR_ECURRENT;
      }
    }
    curve_cut(&curves[a], s);
    for (size_t i = 0; i < subs[a].n; i++) curve_cut(&subs[a].c[i], s);
  }
}

void mscr_workspace_map_free(mscr_workspace_map *map)
{
  if (!map) return;
  free(map->samples);
  free(map->boundary.xy);
  mscr_outline_polygons_free(map->reachable, map->n_reachable);
  mscr_outline_polygons_free(map->force_capable, map->n_force_capable);
  free(map);
}

/* Compute every column psi >= 0 (in parallel, n_threads workers) and mirror them. 1 when done, 0 when out of memory,
 * -1 when cancelled (the columns left half done are not used). */
static int compute_columns(const mscr_rod *rod, const mscr_workspace_map_spec *spec, const mscr_params *p,
                           mscr_workspace_map *map, curve *curves, curve_set *subs, worker *workers, int n_threads)
{
  const size_t n_intervals = map->n_fields - 1, half = (map->n_angles - 1) / 2, n_fields = map->n_fields;
  column_counts *counts = calloc(2 * half + 1, sizeof *counts);
  int ok = counts != NULL;
  if (ok) {
    /* Columns are handed out one at a time: their costs differ a lot (folds, refinement), and each column is
     * computed by one thread alone, so the result does not depend on the schedule. */
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(n_threads) if (n_threads > 1)
#endif
    for (size_t j = 0; j <= half; j++) {
      if (cancelled(spec)) continue; /* an OpenMP loop cannot break: the remaining columns are skipped */
      int t = 0;
#ifdef _OPENMP
      t = omp_get_thread_num();
#endif
      const size_t a = half + j;
      const double psi = j == half ? M_PI : M_PI * (double)j / (double)half;
      column_compute(rod, psi, n_intervals, spec, p, &workers[t], &map->samples[a * n_fields], &curves[a],
                     &counts[j]);
    }
    /* Then the columns between grid columns where their tips lie far apart (near psi = pi around the buckling
     * field, where the tip moves fast with psi), each interval by one thread. */
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(n_threads) if (n_threads > 1)
#endif
    for (size_t j = 0; j < half; j++) {
      if (cancelled(spec)) continue;
      int t = 0;
#ifdef _OPENMP
      t = omp_get_thread_num();
#endif
      const size_t a = half + j;
      const grid_interval gi = {.psi0 = M_PI * (double)j / (double)half,
                                .psi1 = j + 1 == half ? M_PI : M_PI * (double)(j + 1) / (double)half,
                                .col0 = &map->samples[a * map->n_fields],
                                .col1 = &map->samples[(a + 1) * map->n_fields]};
      if (!refine_interval(rod, spec, p, &workers[t], n_intervals, gi.psi0, gi.col0, gi.psi1, gi.col1, &gi, 0,
                           &subs[a], &counts[half + 1 + j]))
        counts[half + 1 + j].nomem = 1;
    }
    for (size_t j = 0; j <= 2 * half; j++) {
      if (j > half) {
        /* An interval's own refinement: its samples are not part of the map. */
        if (counts[j].nomem) ok = 0;
        map->refinement_points += 2 * counts[j].refinement;
        map->columns_retraced += counts[j].retraced;
        continue;
      }
      const column_counts *c = &counts[j];
      if (c->nomem) ok = 0;
      /* The mirrored columns count again: they are samples of the map like the others. */
      const size_t times = j == 0 ? 1 : 2;
      map->snaps += times * c->snaps;
      map->force_folds += times * c->folds;
      map->force_singular += times * c->singular;
      map->force_failures += times * c->force_failures;
      map->step1_failures += times * c->step1_failures;
      map->refinement_points += c->refinement;
      map->columns_retraced += c->retraced;
    }
  }
  free(counts);
  if (cancelled(spec)) return -1;
  for (size_t j = 1; ok && j <= half; j++) {
    const size_t a = half + j, b = half - j;
    for (size_t f = 0; f < map->n_fields; f++)
      sample_mirror(&map->samples[b * map->n_fields + f], &map->samples[a * map->n_fields + f]);
    ok = curve_mirror(&curves[b], &curves[a]);
  }
  /* The interval (a, a + 1) for a >= half mirrors to (half - 1 - j, half - j), its columns in reverse order. */
  for (size_t j = 0; ok && j < half; j++) {
    const curve_set *src = &subs[half + j];
    curve_set *dst = &subs[half - 1 - j];
    for (size_t i = src->n; ok && i-- > 0;) {
      curve *m = curve_set_add(dst);
      ok = m && curve_mirror(m, &src->c[i]);
    }
  }
  return ok;
}

/* Rasterise the swept strips and trace both sets. 0 when out of memory. */
static int trace_sets(const mscr_workspace_map_spec *spec, mscr_workspace_map *map, const curve *curves,
                      const curve_set *subs, double rod_length)
{
  /* Every tip curve in increasing psi: the grid columns with the refinement columns between them. */
  size_t n_curves = map->n_angles;
  for (size_t a = 0; a + 1 < map->n_angles; a++) n_curves += subs[a].n;
  const curve **order = malloc(n_curves * sizeof *order);
  if (!order) return 0;
  size_t n_order = 0;
  for (size_t a = 0; a < map->n_angles; a++) {
    order[n_order++] = &curves[a];
    if (a + 1 < map->n_angles)
      for (size_t i = 0; i < subs[a].n; i++) order[n_order++] = &subs[a].c[i];
  }
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (size_t a = 0; a < n_order; a++)
    for (size_t i = 0; i < order[a]->n; i++) {
      const curve_point *q = &order[a]->p[i];
      if (!point_solved(q)) continue;
      xmin = fmin(xmin, q->x);
      xmax = fmax(xmax, q->x);
      ymin = fmin(ymin, q->y);
      ymax = fmax(ymax, q->y);
    }
  const double extent = fmax(xmax - xmin, ymax - ymin);
  if (!(extent > 0.0)) {
    free(order);
    return 1; /* every tip at one point: no area */
  }
  const double h = extent / (double)(spec->raster_size - 1);
  mscr_outline_raster *g = mscr_outline_raster_alloc((size_t)ceil((xmax - xmin) / h) + 1 + 2 * RASTER_PAD,
                                                     (size_t)ceil((ymax - ymin) / h) + 1 + 2 * RASTER_PAD);
  if (!g) {
    free(order);
    return 0;
  }
  g->h = h;
  g->x0 = xmin - (double)RASTER_PAD * h;
  g->y0 = ymin - (double)RASTER_PAD * h;
  map->cell = h;
  map->raster_nx = g->nx;
  map->raster_ny = g->ny;
  for (size_t a = 0; a + 1 < n_order; a++) raster_strip(g, order[a], order[a + 1], spec->continuity_angle);
  /* Every solved tip is reachable, also one that no triangle joins (beside a snap). */
  for (size_t a = 0; a < n_order; a++)
    for (size_t i = 0; i < order[a]->n; i++)
      if (point_solved(&order[a]->p[i])) {
        const mscr_outline_vertex v = outline_vertex(&order[a]->p[i]);
        mscr_outline_raster_vertex(g, &v);
      }
  free(order);

  const double tol = spec->outline_tolerance * h;
  int ok = mscr_outline_trace(g, 0, 0.0, tol, &map->reachable, &map->n_reachable) == MSCR_OK &&
           mscr_outline_trace(g, 1, spec->force_min, tol, &map->force_capable, &map->n_force_capable) == MSCR_OK;
  mscr_outline_raster_free(g);
  if (!ok) return 0;
  for (size_t i = 0; i < map->n_reachable; i++) map->reachable_area += map->reachable[i].area;
  if (mscr_outline_join(map->reachable, map->n_reachable, rod_length, 0.0, &map->boundary) != MSCR_OK) return 0;
  for (size_t i = 0; i < map->n_force_capable; i++) map->force_capable_area += map->force_capable[i].area;
  return 1;
}

/* The map of rod for a checked spec with the given workers (their states sized to rod), as documented at
 * mscr_workspace_map_compute. */
static mscr_status map_compute(const mscr_rod *rod, const mscr_workspace_map_spec *spec, const mscr_params *p,
                               worker *workers, int n_threads, mscr_workspace_map **out, char *why, size_t why_size)
{
  mscr_workspace_map *map = calloc(1, sizeof *map);
  if (!map) return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory for the map");
  const size_t n_intervals = field_intervals(spec), half = half_turn_steps(spec);
  map->spec = *spec;
  map->n_fields = n_intervals + 1;
  map->n_angles = 2 * half + 1;
  map->field_step = spec->max_field / (double)n_intervals;
  map->angle_step = M_PI / (double)half;
  map->inert = mscr_rod_is_inert(rod);
  map->samples = calloc(map->n_fields * map->n_angles, sizeof *map->samples);
  curve *curves = calloc(map->n_angles, sizeof *curves);
  curve_set *subs = calloc(map->n_angles, sizeof *subs);
  int ok = map->samples && curves && subs;
  if (ok && map->inert) {
    /* Every field leaves the rod straight: the set is the point (L, 0), and a straight rod has no step-2 answer. */
    for (size_t a = 0; a < map->n_angles; a++)
      for (size_t f = 0; f < map->n_fields; f++) {
        mscr_workspace_map_sample *o = &map->samples[a * map->n_fields + f];
        const double psi = a == 0 ? -M_PI : (a + 1 == map->n_angles ? M_PI : M_PI * ((double)a - (double)half) / (double)half);
        o->field = f == n_intervals ? spec->max_field : spec->max_field * (double)f / (double)n_intervals;
        o->field_angle = psi;
        o->mirrored = psi < 0.0;
        o->tip_x = mscr_rod_unloaded_tip(rod);
        o->tip_y = 0.0;
        o->tip_angle = 0.0;
        o->status = MSCR_OK;
        o->force = NAN;
        o->force_field = NAN;
        o->force_status = MSCR_ESINGULAR;
      }
    map->force_singular = map->n_fields * map->n_angles;
  } else if (ok) {
    /* The map's samples are planar: they need no out-of-plane verdict. */
    mscr_params planar = *p;
    planar.check_out_of_plane = 0;
    ok = compute_columns(rod, spec, &planar, map, curves, subs, workers, n_threads);
    if (ok == 1) limit_cut(spec, map, curves, subs);
    if (ok == 1) ok = trace_sets(spec, map, curves, subs, mscr_rod_unloaded_tip(rod));
  }
  for (size_t a = 0; curves && a < map->n_angles; a++) free(curves[a].p);
  free(curves);
  for (size_t a = 0; subs && a < map->n_angles; a++) curve_set_free(&subs[a]);
  free(subs);
  if (ok != 1) {
    mscr_workspace_map_free(map);
    if (ok == -1) return mscr_why(MSCR_ECANCELED, why, why_size, "the map was cancelled before it was finished");
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory while computing the map");
  }
  map->spec.cancel = NULL;
  map->spec.field_limit = NULL;
  *out = map;
  return MSCR_OK;
}

/* The checks of mscr_workspace_map_compute (out is not looked at). */
static mscr_status compute_check(const mscr_rod *rod, const mscr_workspace_map_spec *spec, const mscr_params *p,
                                 char *why, size_t why_size)
{
  mscr_status st = mscr_params_check(p, why, why_size);
  if (st != MSCR_OK) return st;
  if ((st = mscr_workspace_map_spec_check(spec, p, why, why_size)) != MSCR_OK) return st;
  if (rod->n_elements - rod->n_shaft != p->elements)
    return mscr_why(MSCR_EINVAL, why, why_size, "the rod has %zu elements but the parameters ask for %zu",
                    rod->n_elements - rod->n_shaft, p->elements);
  return mscr_workspace_map_work_check(spec, rod->n_elements, why, why_size);
}

mscr_status mscr_workspace_map_compute(const mscr_rod *rod, const mscr_workspace_map_spec *spec, const mscr_params *p,
                                       mscr_workspace_map **out, char *why, size_t why_size)
{
  if (out) *out = NULL;
  if (!rod || !spec || !p || !out) return mscr_why(MSCR_EINVAL, why, why_size, "a NULL argument");
  mscr_status st = compute_check(rod, spec, p, why, why_size);
  if (st != MSCR_OK) return st;
  const size_t half = half_turn_steps(spec), n_fields = field_intervals(spec) + 1;
  int n_threads = 1;
#ifdef _OPENMP
  n_threads = spec->threads > 0 ? (int)spec->threads : omp_get_max_threads();
  if ((size_t)n_threads > half + 1) n_threads = (int)(half + 1);
#endif
  worker *workers = calloc((size_t)n_threads, sizeof *workers);
  int ok = workers != NULL;
  for (int t = 0; ok && t < n_threads; t++) ok = worker_alloc(&workers[t], rod->n_elements, n_fields, NULL);
  st = ok ? map_compute(rod, spec, p, workers, n_threads, out, why, why_size)
          : mscr_why(MSCR_ENOMEM, why, why_size, "out of memory for the solvers' workspaces");
  for (int t = 0; workers && t < n_threads; t++) worker_free(&workers[t]);
  free(workers);
  return st;
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* A map worker on a catheter kit (workspace_map_kit.h).                                                             */

struct mscr_map_kit {
  mscr_catheter *kit;
  worker k;
};

mscr_map_kit *mscr_map_kit_alloc(const mscr_rod *plain, const mscr_shaft *shaft, double advance_max,
                                 const mscr_workspace_map_spec *spec)
{
  mscr_map_kit *m = calloc(1, sizeof *m);
  if (!m) return NULL;
  m->kit = mscr_catheter_alloc(plain, shaft, advance_max);
  if (!m->kit || !worker_alloc(&m->k, m->kit->capacity, field_intervals(spec) + 1, m->kit)) {
    mscr_map_kit_free(m);
    return NULL;
  }
  m->k.seeded = 1;
  return m;
}

void mscr_map_kit_free(mscr_map_kit *m)
{
  if (!m) return;
  if (m->k.column) worker_free(&m->k);
  mscr_catheter_free(m->kit);
  free(m);
}

mscr_status mscr_map_kit_compute(mscr_map_kit *m, double advance, const mscr_workspace_map_spec *spec,
                                 const mscr_params *p, mscr_workspace_map **out, char *why, size_t why_size)
{
  *out = NULL;
  if (field_intervals(spec) + 1 > m->k.n_column)
    return mscr_why(MSCR_EINVAL, why, why_size, "the map's grid is finer than the worker's");
  mscr_status st = mscr_catheter_set_advance(m->kit, advance, why, why_size);
  if (st != MSCR_OK) return st;
  const mscr_rod *rod = m->kit->rod;
  if ((st = compute_check(rod, spec, p, why, why_size)) != MSCR_OK) return st;
  worker_fit(&m->k, rod->n_elements);
  return map_compute(rod, spec, p, &m->k, 1, out, why, why_size);
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* Queries.                                                                                                         */

const mscr_workspace_map_sample *mscr_workspace_map_sample_at(const mscr_workspace_map *map, size_t a, size_t f)
{
  if (!map || a >= map->n_angles || f >= map->n_fields) return NULL;
  return &map->samples[a * map->n_fields + f];
}

int mscr_workspace_map_contains(const mscr_workspace_map *map, double x, double y)
{
  if (!map || !isfinite(x) || !isfinite(y)) return 0;
  return mscr_outline_contains(map->reachable, map->n_reachable, x, y);
}

int mscr_workspace_map_force_capable_at(const mscr_workspace_map *map, double x, double y)
{
  if (!map || !isfinite(x) || !isfinite(y)) return 0;
  return mscr_outline_contains(map->force_capable, map->n_force_capable, x, y);
}

double mscr_workspace_map_boundary_distance(const mscr_workspace_map *map, double x, double y)
{
  if (!map) return INFINITY;
  return mscr_outline_distance(map->reachable, map->n_reachable, x, y);
}

const mscr_workspace_map_sample *mscr_workspace_map_nearest(const mscr_workspace_map *map, double x, double y)
{
  if (!map || !map->samples || !isfinite(x) || !isfinite(y)) return NULL;
  const mscr_workspace_map_sample *best = NULL;
  double best_d = INFINITY;
  for (size_t i = 0; i < map->n_angles * map->n_fields; i++) {
    const mscr_workspace_map_sample *s = &map->samples[i];
    if (s->status != MSCR_OK) continue;
    const double d = hypot(s->tip_x - x, s->tip_y - y);
    if (d < best_d || (d == best_d && best && s->field < best->field)) {
      best_d = d;
      best = s;
    }
  }
  return best;
}
