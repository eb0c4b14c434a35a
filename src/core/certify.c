/* Exhaustive enumeration of a discrete design space: index <-> design, the tally of scores, OpenMP evaluation and
 * checkpoints. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "mscr/mscr_certify.h"
#include "mscr/mscr_scratch.h"
#include "why.h"

#define CHECKPOINT_MAGIC "mscr-certify-checkpoint 2"
/* A checkpoint line holds at most the histogram: MSCR_CERTIFY_BINS counts of up to 20 digits. */
#define CHECKPOINT_LINE_MAX (32 * (MSCR_CERTIFY_BINS + 8))

/* ----------------------------------------------------------------------------------------------------------------
 * The space
 * ---------------------------------------------------------------------------------------------------------------- */

/* n_values^n_voxels, or 0 when it exceeds MSCR_CERTIFY_TOTAL_MAX. */
static uint64_t space_size(size_t n_values, size_t n_voxels)
{
  uint64_t total = 1;
  for (size_t v = 0; v < n_voxels; ++v) {
    if (total > MSCR_CERTIFY_TOTAL_MAX / n_values) return 0;
    total *= n_values;
  }
  return total;
}

mscr_status mscr_certify_space_check(const mscr_certify_space *s, char *why, size_t why_size)
{
  if (!s) return mscr_why(MSCR_EINVAL, why, why_size, "no design space given");
  if (s->n_values == 0) return mscr_why(MSCR_EINVAL, why, why_size, "the set of allowed values is empty");
  if (s->n_values > MSCR_CERTIFY_VALUES_MAX)
    return mscr_why(MSCR_EINVAL, why, why_size, "the set has %zu values, more than the %d supported", s->n_values,
                    MSCR_CERTIFY_VALUES_MAX);
  if (s->n_voxels == 0) return mscr_why(MSCR_EINVAL, why, why_size, "the design has no voxels");
  if (s->n_voxels > MSCR_CERTIFY_VOXELS_MAX)
    return mscr_why(MSCR_EINVAL, why, why_size, "%zu voxels are more than the %d supported", s->n_voxels,
                    MSCR_CERTIFY_VOXELS_MAX);
  for (size_t i = 0; i < s->n_values; ++i) {
    if (!mscr_material_phi_is_valid(s->values[i]))
      return mscr_why(MSCR_EINVAL, why, why_size,
                      "value %g is not a volume fraction (0 to %g, or exactly %g for a rigid magnet)", s->values[i],
                      MSCR_PHI_PARTICLES_MAX, MSCR_PHI_RIGID);
    for (size_t j = 0; j < i; ++j)
      if (s->values[j] == s->values[i])
        return mscr_why(MSCR_EINVAL, why, why_size, "value %g appears twice in the set", s->values[i]);
  }
  if (space_size(s->n_values, s->n_voxels) == 0)
    return mscr_why(MSCR_EINVAL, why, why_size,
                    "%zu values over %zu voxels give more than %" PRIu64 " designs: too large to index", s->n_values,
                    s->n_voxels, MSCR_CERTIFY_TOTAL_MAX);
  if (isnan(s->floor) || s->floor == INFINITY)
    return mscr_why(MSCR_EINVAL, why, why_size, "the floor must be a number or -infinity (no floor)");
  if (s->top_n == 0 || s->top_n > MSCR_CERTIFY_TOP_MAX)
    return mscr_why(MSCR_EINVAL, why, why_size, "the top list must keep 1 to %d designs (got %zu)",
                    MSCR_CERTIFY_TOP_MAX, s->top_n);
  mscr_status st;
  if ((st = mscr_material_check(&s->material, why, why_size)) != MSCR_OK) return st;
  if ((st = mscr_params_check(&s->params, why, why_size)) != MSCR_OK) return st;
  if (s->params.elements % s->n_voxels != 0)
    return mscr_why(MSCR_EINVAL, why, why_size, "elements (%zu) must be a multiple of the voxel count (%zu)",
                    s->params.elements, s->n_voxels);
  return mscr_score_spec_check(&s->spec, &s->params, why, why_size);
}

mscr_status mscr_certify_space_init(mscr_certify_space *s, const double *values, size_t n_values, size_t n_voxels,
                                    char *why, size_t why_size)
{
  if (!s) return mscr_why(MSCR_EINVAL, why, why_size, "no design space given");
  memset(s, 0, sizeof *s);
  if (!values || n_values == 0) return mscr_why(MSCR_EINVAL, why, why_size, "the set of allowed values is empty");
  if (n_values > MSCR_CERTIFY_VALUES_MAX)
    return mscr_why(MSCR_EINVAL, why, why_size, "the set has %zu values, more than the %d supported", n_values,
                    MSCR_CERTIFY_VALUES_MAX);
  s->n_values = n_values;
  memcpy(s->values, values, n_values * sizeof *values);
  s->n_voxels = n_voxels;
  mscr_material_default(&s->material);
  mscr_params_default(&s->params);
  mscr_score_spec_default(&s->spec);
  s->top_n = 10;
  s->floor = -INFINITY;
  return mscr_certify_space_check(s, why, why_size);
}

uint64_t mscr_certify_total(const mscr_certify_space *s) { return space_size(s->n_values, s->n_voxels); }

mscr_status mscr_certify_design(const mscr_certify_space *s, uint64_t index, double *phi, unsigned char *digits)
{
  if (index >= mscr_certify_total(s)) return MSCR_EINVAL;
  for (size_t v = s->n_voxels; v-- > 0;) {
    const unsigned d = (unsigned)(index % s->n_values);
    index /= s->n_values;
    if (phi) phi[v] = s->values[d];
    if (digits) digits[v] = (unsigned char)d;
  }
  return MSCR_OK;
}

mscr_status mscr_certify_index(const mscr_certify_space *s, const unsigned char *digits, uint64_t *index)
{
  uint64_t i = 0;
  for (size_t v = 0; v < s->n_voxels; ++v) {
    if (digits[v] >= s->n_values) return MSCR_EINVAL;
    i = i * s->n_values + digits[v];
  }
  *index = i;
  return MSCR_OK;
}

/* ----------------------------------------------------------------------------------------------------------------
 * Tallies
 * ---------------------------------------------------------------------------------------------------------------- */

mscr_certify_tally *mscr_certify_tally_alloc(size_t top_n)
{
  if (top_n == 0 || top_n > MSCR_CERTIFY_TOP_MAX) return NULL;
  mscr_certify_tally *t = calloc(1, sizeof *t);
  if (!t) return NULL;
  t->top = calloc(top_n, sizeof *t->top);
  if (!t->top) {
    free(t);
    return NULL;
  }
  t->top_capacity = top_n;
  return t;
}

void mscr_certify_tally_free(mscr_certify_tally *t)
{
  if (!t) return;
  free(t->top);
  free(t);
}

void mscr_certify_tally_clear(mscr_certify_tally *t)
{
  mscr_certify_entry *top = t->top;
  const size_t cap = t->top_capacity;
  memset(t, 0, sizeof *t);
  t->top = top;
  t->top_capacity = cap;
}

int mscr_certify_entry_before(const mscr_certify_entry *a, const mscr_certify_entry *b)
{
  if (a->score != b->score) return a->score > b->score;
  return a->index < b->index;
}

/* Insert e into the sorted top list, dropping the last entry when it is full and e ranks before it. */
static void top_insert(mscr_certify_tally *t, const mscr_certify_entry *e)
{
  if (t->top_len == t->top_capacity && !mscr_certify_entry_before(e, &t->top[t->top_len - 1])) return;
  size_t pos = t->top_len < t->top_capacity ? t->top_len++ : t->top_len - 1;
  while (pos > 0 && mscr_certify_entry_before(e, &t->top[pos - 1])) {
    t->top[pos] = t->top[pos - 1];
    --pos;
  }
  t->top[pos] = *e;
}

static void note_failure(mscr_certify_tally *t, uint64_t index)
{
  if (t->failed == 0 || index < t->first_failed) t->first_failed = index;
  t->failed++;
}

void mscr_certify_tally_add(mscr_certify_tally *t, uint64_t index, mscr_status status, const mscr_score_result *r)
{
  if (status == MSCR_OK && r->below_floor) {
    t->below_floor++;
    return;
  }
  t->evaluated++;
  if (status != MSCR_OK) {
    note_failure(t, index);
    return;
  }
  if (!r->feasible) return;
  t->feasible++;
  const double deg = r->score * (180.0 / M_PI) / MSCR_CERTIFY_BIN_DEG;
  if (deg < 0.0)
    t->histogram_below++;
  else if (deg >= (double)MSCR_CERTIFY_BINS)
    t->histogram_above++;
  else
    t->histogram[(size_t)floor(deg)]++;
  const mscr_certify_entry e = {index, r->score, r->field1, r->force};
  top_insert(t, &e);
}

mscr_status mscr_certify_tally_merge(mscr_certify_tally *dst, const mscr_certify_tally *src)
{
  if (!dst || !src || dst->top_capacity != src->top_capacity) return MSCR_EINVAL;
  dst->evaluated += src->evaluated;
  dst->below_floor += src->below_floor;
  dst->feasible += src->feasible;
  if (src->failed > 0) {
    if (dst->failed == 0 || src->first_failed < dst->first_failed) dst->first_failed = src->first_failed;
    dst->failed += src->failed;
  }
  for (size_t b = 0; b < MSCR_CERTIFY_BINS; ++b) dst->histogram[b] += src->histogram[b];
  dst->histogram_below += src->histogram_below;
  dst->histogram_above += src->histogram_above;
  for (size_t k = 0; k < src->top_len; ++k) top_insert(dst, &src->top[k]);
  return MSCR_OK;
}

/* ----------------------------------------------------------------------------------------------------------------
 * Evaluation
 * ---------------------------------------------------------------------------------------------------------------- */

typedef struct {
  mscr_rod *rod;
  mscr_scratch *workspace;
  mscr_certify_tally *tally;
  double *phi;
} worker;

struct mscr_certify_workers {
  unsigned n_threads;
  worker *w;
};

static void worker_release(worker *w)
{
  mscr_rod_free(w->rod);
  mscr_scratch_free(w->workspace);
  mscr_certify_tally_free(w->tally);
  free(w->phi);
  memset(w, 0, sizeof *w);
}

/* A rod (of design 0), a workspace, a tally and room for a design; 0, or -1 when out of memory (w released). */
static int worker_init(worker *w, const mscr_certify_space *s)
{
  memset(w, 0, sizeof *w);
  w->phi = malloc(s->n_voxels * sizeof *w->phi);
  w->workspace = mscr_scratch_alloc(s->params.elements);
  w->tally = mscr_certify_tally_alloc(s->top_n);
  if (w->phi) {
    mscr_certify_design(s, 0, w->phi, NULL);
    mscr_rod_from_design(&s->material, w->phi, s->n_voxels, &s->params, &w->rod, NULL, 0);
  }
  if (!w->phi || !w->workspace || !w->tally || !w->rod) {
    worker_release(w);
    return -1;
  }
  return 0;
}

void mscr_certify_workers_free(mscr_certify_workers *ws)
{
  if (!ws) return;
  for (unsigned t = 0; t < ws->n_threads && ws->w; ++t)
    worker_release(&ws->w[t]);
  free(ws->w);
  free(ws);
}

mscr_certify_workers *mscr_certify_workers_alloc(const mscr_certify_space *s, unsigned n_threads)
{
  if (mscr_certify_space_check(s, NULL, 0) != MSCR_OK) return NULL;
#ifdef _OPENMP
  if (n_threads == 0) n_threads = (unsigned)omp_get_max_threads();
#else
  n_threads = 1;
#endif
  mscr_certify_workers *ws = calloc(1, sizeof *ws);
  if (!ws) return NULL;
  ws->n_threads = n_threads;
  ws->w = calloc((size_t)n_threads, sizeof *ws->w);
  if (!ws->w) {
    free(ws);
    return NULL;
  }
  for (unsigned t = 0; t < n_threads; ++t)
    if (worker_init(&ws->w[t], s) != 0) {
      mscr_certify_workers_free(ws);
      return NULL;
    }
  return ws;
}

unsigned mscr_certify_workers_threads(const mscr_certify_workers *w) { return w->n_threads; }

/* Score design index with the given floor into *r and the worker's tally. */
static mscr_status score_one(const mscr_certify_space *s, worker *w, uint64_t index, double floor, mscr_score_result *r)
{
  memset(r, 0, sizeof *r);
  mscr_status st = mscr_certify_design(s, index, w->phi, NULL);
  if (st == MSCR_OK) st = mscr_rod_set_design(w->rod, &s->material, w->phi, &s->params);
  if (st == MSCR_OK) st = mscr_score_above(w->rod, &s->spec, floor, &s->params, w->workspace, r, NULL, 0);
  mscr_certify_tally_add(w->tally, index, st, r);
  return st;
}

mscr_status mscr_certify_run(const mscr_certify_space *s, mscr_certify_workers *ws, uint64_t lo, uint64_t hi,
                             mscr_certify_tally *tally)
{
  if (!s || !ws || !tally || lo > hi || hi > mscr_certify_total(s) || tally->top_capacity != s->top_n ||
      ws->w[0].rod->n_voxels != s->n_voxels || ws->w[0].rod->n_elements != s->params.elements)
    return MSCR_EINVAL;
  const int64_t n = (int64_t)(hi - lo);
  for (unsigned t = 0; t < ws->n_threads; ++t) mscr_certify_tally_clear(ws->w[t].tally);
  /* Designs differ in cost by an order of magnitude (an inert rod returns at once), so they are handed out one at a
   * time. Each thread tallies its own designs; merging is exact and order-free, so the result does not depend on
   * which thread scored what. */
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads((int)ws->n_threads) if (ws->n_threads > 1 && n > 1)
#endif
  for (int64_t k = 0; k < n; ++k) {
#ifdef _OPENMP
    worker *w = &ws->w[omp_get_thread_num()];
#else
    worker *w = &ws->w[0];
#endif
    mscr_score_result r;
    score_one(s, w, lo + (uint64_t)k, s->floor, &r);
  }
  for (unsigned t = 0; t < ws->n_threads; ++t) mscr_certify_tally_merge(tally, ws->w[t].tally);
  return MSCR_OK;
}

/* ----------------------------------------------------------------------------------------------------------------
 * A floor from the genetic algorithm: every distinct design it scores goes into a tally per thread; the tallies are
 * merged as the threads' scratch is freed, which happens in the calling thread after the run.
 * ---------------------------------------------------------------------------------------------------------------- */

typedef struct {
  const mscr_certify_space *space;
  mscr_certify_tally *merged;
} pilot;

typedef struct {
  worker w;
  pilot *owner;
} pilot_thread;

static void pilot_thread_free(void *state, void *user)
{
  (void)user;
  pilot_thread *t = state;
  if (!t) return;
  mscr_certify_tally_merge(t->owner->merged, t->w.tally);
  worker_release(&t->w);
  free(t);
}

static void *pilot_thread_alloc(void *user)
{
  pilot *pl = user;
  pilot_thread *t = calloc(1, sizeof *t);
  if (!t) return NULL;
  t->owner = pl;
  if (worker_init(&t->w, pl->space) != 0) {
    free(t);
    return NULL;
  }
  return t;
}

static mscr_status pilot_fitness(const double *phi, const unsigned char *digits, size_t n_voxels, void *thread_state,
                                 void *user, double *fitness)
{
  (void)phi;
  (void)n_voxels;
  const pilot *pl = user;
  pilot_thread *t = thread_state;
  uint64_t index;
  mscr_status st = mscr_certify_index(pl->space, digits, &index);
  if (st != MSCR_OK) return MSCR_EINVAL;
  /* Every design the GA scores is a design of the space, scored as the search scores it, without a floor. */
  mscr_score_result r;
  st = score_one(pl->space, &t->w, index, -INFINITY, &r);
  if (st != MSCR_OK) return st;
  *fitness = r.feasible ? r.score : 0.0;
  return MSCR_OK;
}

mscr_status mscr_certify_floor_from_ga(const mscr_certify_space *s, const mscr_ga_params *ga, double *floor,
                                       size_t *scored, char *why, size_t why_size)
{
  mscr_status st = mscr_certify_space_check(s, why, why_size);
  if (st != MSCR_OK) return st;
  if (!ga || !floor) return mscr_why(MSCR_EINVAL, why, why_size, "no GA parameters or floor given");
  if (s->n_values > MSCR_GA_ALLOWED_MAX)
    return mscr_why(MSCR_EINVAL, why, why_size, "the GA takes at most %d values", MSCR_GA_ALLOWED_MAX);
  mscr_ga_params g = *ga;
  g.n_voxels = s->n_voxels;
  g.n_allowed = s->n_values;
  memcpy(g.allowed, s->values, s->n_values * sizeof *s->values);
  if ((st = mscr_ga_params_check(&g, why, why_size)) != MSCR_OK) return st;
  pilot pl = {s, mscr_certify_tally_alloc(s->top_n)};
  mscr_ga_result *res = mscr_ga_result_alloc(g.n_voxels, g.generations_max);
  if (!pl.merged || !res) {
    mscr_certify_tally_free(pl.merged);
    mscr_ga_result_free(res);
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory for the GA's floor");
  }
  const mscr_ga_problem problem = {pilot_fitness, pilot_thread_alloc, pilot_thread_free, &pl};
  st = mscr_ga_run(&g, &problem, NULL, NULL, res, why, why_size);
  /* mscr_ga_run frees the threads' scratch, and with it merges their tallies, before it returns. */
  if (st == MSCR_OK) {
    *floor = pl.merged->top_len == s->top_n ? pl.merged->top[s->top_n - 1].score : -INFINITY;
    if (scored) *scored = res->unique_designs;
  }
  mscr_certify_tally_free(pl.merged);
  mscr_ga_result_free(res);
  return st;
}

/* ----------------------------------------------------------------------------------------------------------------
 * Checkpoints: a text file of settings lines, progress and tally lines, and an FNV-1a checksum of everything above
 * the checksum line. Numbers are written with 17 significant digits, which read back to the same double.
 * ---------------------------------------------------------------------------------------------------------------- */

/* Each settings line, in file order; a checkpoint is for the same settings when every line is equal as text. */
enum { SET_VALUES, SET_VOXELS, SET_MATERIAL, SET_PARAMS, SET_SPEC, SET_TOP, SET_FLOOR, SET_REVISION, SET_COUNT };
static const char *const setting_names[SET_COUNT] = {"the phi set",
                                                     "the voxel count",
                                                     "the material",
                                                     "the solver parameters (K, tolerances, max field)",
                                                     "the score settings (B2, field angle, force band)",
                                                     "the top list length",
                                                     "the floor",
                                                     "the solver revision (the scores of another build of mscr)"};

static void settings_line(const mscr_certify_space *s, int which, char *buf, size_t size)
{
  int n = 0;
  const mscr_params *p = &s->params;
  const mscr_score_spec *q = &s->spec;
  switch (which) {
  case SET_VALUES:
    n = snprintf(buf, size, "values %zu", s->n_values);
    for (size_t i = 0; i < s->n_values && n > 0 && (size_t)n < size; ++i)
      n += snprintf(buf + n, size - (size_t)n, " %.17g", s->values[i]);
    break;
  case SET_VOXELS:
    snprintf(buf, size, "voxels %zu", s->n_voxels);
    break;
  case SET_MATERIAL:
    snprintf(buf, size, "material %.17g %.17g %.17g %.17g", s->material.length, s->material.diameter,
             s->material.matrix_shear_modulus, s->material.particle_magnetization);
    break;
  case SET_PARAMS:
    snprintf(buf, size, "params %zu %.17g %.17g %.17g %u %.17g %.17g %.17g %.17g %u %.17g", p->elements,
             p->rigid_modulus_ratio, p->newton_tol, p->position_tol, p->newton_max_iter, p->step_initial, p->step_min,
             p->step_max, p->angle_step_max, p->continuation_max_steps, p->max_field);
    break;
  case SET_SPEC:
    snprintf(buf, size, "spec %.17g %.17g %.17g %.17g %.17g %.17g", q->field2, q->field_angle, q->force_min,
             q->force_max, q->edge_tol, q->grid_step);
    break;
  case SET_TOP:
    snprintf(buf, size, "top_n %zu", s->top_n);
    break;
  case SET_FLOOR:
    if (s->floor == -INFINITY)
      snprintf(buf, size, "floor none");
    else
      snprintf(buf, size, "floor %.17g", s->floor);
    break;
  default:
    snprintf(buf, size, "score_revision %d", MSCR_SCORE_REVISION);
    break;
  }
}

static uint64_t fnv1a(const char *data, size_t n)
{
  uint64_t h = UINT64_C(14695981039346656037);
  for (size_t i = 0; i < n; ++i) {
    h ^= (unsigned char)data[i];
    h *= UINT64_C(1099511628211);
  }
  return h;
}

/* A growing text buffer. */
typedef struct {
  char *data;
  size_t len, cap;
  int failed;
} text;

static void text_printf(text *t, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static void text_printf(text *t, const char *fmt, ...)
{
  if (t->failed) return;
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    const int n = vsnprintf(t->data ? t->data + t->len : NULL, t->data ? t->cap - t->len : 0, fmt, ap);
    va_end(ap);
    if (n < 0) {
      t->failed = 1;
      return;
    }
    if (t->data && t->len + (size_t)n < t->cap) {
      t->len += (size_t)n;
      return;
    }
    size_t cap = t->cap ? 2 * t->cap : 4096;
    while (cap < t->len + (size_t)n + 1) cap *= 2;
    char *d = realloc(t->data, cap);
    if (!d) {
      t->failed = 1;
      return;
    }
    t->data = d;
    t->cap = cap;
  }
}

mscr_status mscr_certify_checkpoint_save(const char *path, const mscr_certify_space *s, uint64_t next,
                                         const mscr_certify_tally *tally, char *why, size_t why_size)
{
  if (!path || !s || !tally) return mscr_why(MSCR_EINVAL, why, why_size, "no checkpoint path, space or tally given");
  text t = {0};
  char line[CHECKPOINT_LINE_MAX];
  text_printf(&t, "%s\n", CHECKPOINT_MAGIC);
  for (int k = 0; k < SET_COUNT; ++k) {
    settings_line(s, k, line, sizeof line);
    text_printf(&t, "%s\n", line);
  }
  text_printf(&t, "next %" PRIu64 "\n", next);
  text_printf(&t, "counts %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 "\n",
              tally->evaluated, tally->feasible, tally->failed, tally->first_failed, tally->histogram_below,
              tally->histogram_above, tally->below_floor);
  text_printf(&t, "histogram");
  for (size_t b = 0; b < MSCR_CERTIFY_BINS; ++b) text_printf(&t, " %" PRIu64, tally->histogram[b]);
  text_printf(&t, "\ntop %zu\n", tally->top_len);
  for (size_t k = 0; k < tally->top_len; ++k)
    text_printf(&t, "%" PRIu64 " %.17g %.17g %.17g\n", tally->top[k].index, tally->top[k].score,
                tally->top[k].field1, tally->top[k].force);
  if (!t.failed) {
    const uint64_t h = fnv1a(t.data, t.len);
    text_printf(&t, "checksum %016" PRIx64 "\n", h);
  }
  if (t.failed) {
    free(t.data);
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory writing the checkpoint");
  }

  const size_t tmp_size = strlen(path) + 32;
  char *tmp = malloc(tmp_size);
  if (!tmp) {
    free(t.data);
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory writing the checkpoint");
  }
  snprintf(tmp, tmp_size, "%s.tmp.%ld", path, (long)getpid());
  mscr_status st = MSCR_OK;
  FILE *f = fopen(tmp, "w");
  if (!f) {
    st = mscr_why(MSCR_EIO, why, why_size, "cannot write checkpoint '%s': %s", tmp, strerror(errno));
  } else {
    const int ok = fwrite(t.data, 1, t.len, f) == t.len && fflush(f) == 0 && fsync(fileno(f)) == 0;
    const int err = errno;
    if (fclose(f) != 0 || !ok) {
      remove(tmp);
      st = mscr_why(MSCR_EIO, why, why_size, "cannot write checkpoint '%s': %s", tmp, strerror(ok ? errno : err));
    } else if (rename(tmp, path) != 0) {
      st = mscr_why(MSCR_EIO, why, why_size, "cannot rename checkpoint '%s' to '%s': %s", tmp, path,
                    strerror(errno));
      remove(tmp);
    }
  }
  free(tmp);
  free(t.data);
  return st;
}

/* Read one line of at most size - 1 characters into buf, append it to all (the text the checksum covers) and strip
 * its newline; -1 at the end of the file or on a line too long. */
static int read_line(FILE *f, char *buf, size_t size, text *all)
{
  if (!fgets(buf, (int)size, f)) return -1;
  const size_t n = strlen(buf);
  if (n == 0 || buf[n - 1] != '\n') return -1;
  text_printf(all, "%s", buf);
  buf[n - 1] = '\0';
  return 0;
}

static int parse_u64(const char *s, char **end, uint64_t *out)
{
  if (*s < '0' || *s > '9') return -1;
  errno = 0;
  unsigned long long v = strtoull(s, end, 10);
  if (errno != 0) return -1;
  *out = (uint64_t)v;
  return 0;
}

static int parse_dbl(const char *s, char **end, double *out)
{
  while (*s == ' ') ++s;
  errno = 0;
  *out = strtod(s, end);
  if (*end == s || errno != 0 || !isfinite(*out)) return -1;
  return 0;
}

mscr_status mscr_certify_checkpoint_load(const char *path, const mscr_certify_space *s, uint64_t *next,
                                         mscr_certify_tally *tally, char *why, size_t why_size)
{
  if (!path || !s || !next || !tally || tally->top_capacity != s->top_n)
    return mscr_why(MSCR_EINVAL, why, why_size, "no checkpoint path, space or tally of the right size given");
  FILE *f = fopen(path, "r");
  if (!f) return mscr_why(MSCR_EIO, why, why_size, "cannot read checkpoint '%s': %s", path, strerror(errno));
  char *line = malloc(CHECKPOINT_LINE_MAX), want[CHECKPOINT_LINE_MAX];
  text all = {0};
  mscr_status st = MSCR_OK;
  char *end;
  if (!line) {
    fclose(f);
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory reading the checkpoint");
  }
#define BAD(...)                                                                                                 \
  do {                                                                                                           \
    st = mscr_why(MSCR_EFORMAT, why, why_size, __VA_ARGS__);                                                     \
    goto done;                                                                                                   \
  } while (0)
  if (read_line(f, line, CHECKPOINT_LINE_MAX, &all) || strcmp(line, CHECKPOINT_MAGIC) != 0)
    BAD("'%s' is not a certify checkpoint", path);
  for (int k = 0; k < SET_COUNT; ++k) {
    if (read_line(f, line, CHECKPOINT_LINE_MAX, &all)) BAD("checkpoint '%s' is truncated", path);
    settings_line(s, k, want, sizeof want);
    if (strcmp(line, want) != 0) {
      st = mscr_why(MSCR_EINVAL, why, why_size, "checkpoint '%s' was written for other settings (%s)", path,
                    setting_names[k]);
      goto done;
    }
  }
  mscr_certify_tally_clear(tally);
  uint64_t v[7], top_len;
  if (read_line(f, line, CHECKPOINT_LINE_MAX, &all) || strncmp(line, "next ", 5) != 0 ||
      parse_u64(line + 5, &end, next) || *end)
    BAD("checkpoint '%s': bad 'next' line", path);
  if (read_line(f, line, CHECKPOINT_LINE_MAX, &all) || strncmp(line, "counts", 6) != 0)
    BAD("checkpoint '%s': bad 'counts' line", path);
  end = line + 6;
  for (int k = 0; k < 7; ++k)
    if (*end != ' ' || parse_u64(end + 1, &end, &v[k])) BAD("checkpoint '%s': bad 'counts' line", path);
  if (*end) BAD("checkpoint '%s': bad 'counts' line", path);
  tally->evaluated = v[0];
  tally->feasible = v[1];
  tally->failed = v[2];
  tally->first_failed = v[3];
  tally->histogram_below = v[4];
  tally->histogram_above = v[5];
  tally->below_floor = v[6];
  if (read_line(f, line, CHECKPOINT_LINE_MAX, &all) || strncmp(line, "histogram", 9) != 0)
    BAD("checkpoint '%s': bad 'histogram' line", path);
  end = line + 9;
  for (size_t b = 0; b < MSCR_CERTIFY_BINS; ++b)
    if (*end != ' ' || parse_u64(end + 1, &end, &tally->histogram[b]))
      BAD("checkpoint '%s': bad 'histogram' line", path);
  if (*end) BAD("checkpoint '%s': bad 'histogram' line", path);
  if (read_line(f, line, CHECKPOINT_LINE_MAX, &all) || strncmp(line, "top ", 4) != 0 ||
      parse_u64(line + 4, &end, &top_len) || *end || top_len > s->top_n)
    BAD("checkpoint '%s': bad 'top' line", path);
  for (uint64_t k = 0; k < top_len; ++k) {
    mscr_certify_entry e;
    if (read_line(f, line, CHECKPOINT_LINE_MAX, &all) || parse_u64(line, &end, &e.index) ||
        parse_dbl(end, &end, &e.score) || parse_dbl(end, &end, &e.field1) || parse_dbl(end, &end, &e.force) ||
        *end)
      BAD("checkpoint '%s': bad top entry %" PRIu64, path, k + 1);
    tally->top[k] = e;
  }
  tally->top_len = (size_t)top_len;
  {
    const uint64_t covered = all.len;
    uint64_t sum;
    if (all.failed) {
      st = mscr_why(MSCR_ENOMEM, why, why_size, "out of memory reading the checkpoint");
      goto done;
    }
    const uint64_t h = fnv1a(all.data, (size_t)covered);
    if (read_line(f, line, CHECKPOINT_LINE_MAX, &all) || strncmp(line, "checksum ", 9) != 0)
      BAD("checkpoint '%s' is truncated (no checksum)", path);
    errno = 0;
    sum = strtoull(line + 9, &end, 16);
    if (errno || *end || sum != h) BAD("checkpoint '%s' is damaged (checksum mismatch)", path);
    if (fgetc(f) != EOF) BAD("checkpoint '%s' has data after its checksum", path);
  }
  /* The counts must be those of exactly the indices below next (compared without overflow, since every count is
   * read from the file): each feasible design is in the histogram once, the top list holds the best feasible ones. */
  if (*next > mscr_certify_total(s) || tally->evaluated > *next || tally->below_floor != *next - tally->evaluated ||
      tally->feasible > tally->evaluated || tally->failed > tally->evaluated - tally->feasible ||
      (tally->failed > 0 && tally->first_failed >= *next))
    BAD("checkpoint '%s' is inconsistent (counts do not match its progress)", path);
  {
    uint64_t binned = tally->histogram_below;
    int overflow = tally->histogram_above > UINT64_MAX - binned;
    binned += tally->histogram_above;
    for (size_t b = 0; b < MSCR_CERTIFY_BINS && !overflow; ++b) {
      overflow = tally->histogram[b] > UINT64_MAX - binned;
      binned += tally->histogram[b];
    }
    if (overflow || binned != tally->feasible)
      BAD("checkpoint '%s' is inconsistent (the histogram does not add up to the feasible count)", path);
  }
  if (tally->top_len != (tally->feasible < s->top_n ? tally->feasible : (uint64_t)s->top_n))
    BAD("checkpoint '%s' is inconsistent (the top list's length does not match the feasible count)", path);
  for (size_t k = 0; k < tally->top_len; ++k)
    if ((k > 0 && !mscr_certify_entry_before(&tally->top[k - 1], &tally->top[k])) || tally->top[k].index >= *next)
      BAD("checkpoint '%s' is inconsistent (top list out of order)", path);
#undef BAD
done:
  if (st != MSCR_OK) mscr_certify_tally_clear(tally);
  free(all.data);
  free(line);
  fclose(f);
  return st;
}
