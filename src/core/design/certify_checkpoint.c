/* Certify checkpoints (mscr_certify.h): a text file of settings lines, progress and tally lines, and an FNV-1a
 * checksum of everything above the checksum line. Numbers are written with 17 significant digits, which read back to
 * the same double. The tally's lines follow the table of its counters (certify_tally.h): the scalars on the "counts"
 * line in table order, each array on a line of its own. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "certify_tally.h"
#include "grow.h"
#include "hash.h"
#include "mscr/mscr_certify.h"
#include "mscr/mscr_file.h"
#include "mscr/mscr_number.h"
#include "why.h"

#define CHECKPOINT_MAGIC "mscr-certify-checkpoint 2"
/* A checkpoint line holds at most the histogram: MSCR_CERTIFY_BINS counts of up to 20 digits. */
#define CHECKPOINT_LINE_MAX (32 * (MSCR_CERTIFY_BINS + 8))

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
    /* The paper's scheme writes nothing more, so that its checkpoints stay what they were and resume. */
    if (p->scheme != MSCR_SCHEME_PAPER) {
      const size_t used = strlen(buf);
      if (used < size) snprintf(buf + used, size - used, " scheme %s", mscr_scheme_name(p->scheme));
    }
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
    char *d = mscr_grow(t->data, &t->cap, t->len + (size_t)n + 1, 1, 4096);
    if (!d) {
      t->failed = 1;
      return;
    }
    t->data = d;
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
  text_printf(&t, "counts");
  for (size_t k = 0; k < MSCR_CERTIFY_COUNTERS; ++k)
    if (mscr_certify_counters[k].length == 1) text_printf(&t, " %" PRIu64, *mscr_certify_counter_words_const(tally, k));
  for (size_t k = 0; k < MSCR_CERTIFY_COUNTERS; ++k) {
    if (mscr_certify_counters[k].length == 1) continue;
    const uint64_t *w = mscr_certify_counter_words_const(tally, k);
    text_printf(&t, "\n%s", mscr_certify_counters[k].name);
    for (size_t i = 0; i < mscr_certify_counters[k].length; ++i)
      text_printf(&t, " %" PRIu64, w[i]);
  }
  text_printf(&t, "\ntop %zu\n", tally->top_len);
  for (size_t k = 0; k < tally->top_len; ++k)
    text_printf(&t, "%" PRIu64 " %.17g %.17g %.17g\n", tally->top[k].index, tally->top[k].score, tally->top[k].field1,
                tally->top[k].force);
  if (!t.failed) {
    const uint64_t h = mscr_hash_fnv1a(t.data, t.len);
    text_printf(&t, "checksum %016" PRIx64 "\n", h);
  }
  if (t.failed) {
    free(t.data);
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory writing the checkpoint");
  }

  const mscr_status st = mscr_file_write_atomic(path, t.data, t.len, why, why_size);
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

/* A blank, then a finite decimal number up to the next blank or the end of the line. */
static int parse_dbl(const char *s, char **end, double *out)
{
  if (*s != ' ') return -1;
  ++s;
  const size_t n = strcspn(s, " ");
  if (mscr_number_parse_span(s, n, out) != MSCR_OK) return -1;
  *end = (char *)s + n;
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
#define BAD(...)                                                                                                       \
  do {                                                                                                                 \
    st = mscr_why(MSCR_EFORMAT, why, why_size, __VA_ARGS__);                                                           \
    goto done;                                                                                                         \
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
  uint64_t top_len;
  if (read_line(f, line, CHECKPOINT_LINE_MAX, &all) || strncmp(line, "next ", 5) != 0 ||
      parse_u64(line + 5, &end, next) || *end)
    BAD("checkpoint '%s': bad 'next' line", path);
  if (read_line(f, line, CHECKPOINT_LINE_MAX, &all) || strncmp(line, "counts", 6) != 0)
    BAD("checkpoint '%s': bad 'counts' line", path);
  end = line + 6;
  for (size_t k = 0; k < MSCR_CERTIFY_COUNTERS; ++k)
    if (mscr_certify_counters[k].length == 1 &&
        (*end != ' ' || parse_u64(end + 1, &end, mscr_certify_counter_words(tally, k))))
      BAD("checkpoint '%s': bad 'counts' line", path);
  if (*end) BAD("checkpoint '%s': bad 'counts' line", path);
  for (size_t k = 0; k < MSCR_CERTIFY_COUNTERS; ++k) {
    const mscr_certify_counter *c = &mscr_certify_counters[k];
    if (c->length == 1) continue;
    const size_t name_len = strlen(c->name);
    if (read_line(f, line, CHECKPOINT_LINE_MAX, &all) || strncmp(line, c->name, name_len) != 0)
      BAD("checkpoint '%s': bad '%s' line", path, c->name);
    end = line + name_len;
    uint64_t *w = mscr_certify_counter_words(tally, k);
    for (size_t i = 0; i < c->length; ++i)
      if (*end != ' ' || parse_u64(end + 1, &end, &w[i])) BAD("checkpoint '%s': bad '%s' line", path, c->name);
    if (*end) BAD("checkpoint '%s': bad '%s' line", path, c->name);
  }
  if (read_line(f, line, CHECKPOINT_LINE_MAX, &all) || strncmp(line, "top ", 4) != 0 ||
      parse_u64(line + 4, &end, &top_len) || *end || top_len > s->top_n)
    BAD("checkpoint '%s': bad 'top' line", path);
  for (uint64_t k = 0; k < top_len; ++k) {
    mscr_certify_entry e;
    if (read_line(f, line, CHECKPOINT_LINE_MAX, &all) || parse_u64(line, &end, &e.index) ||
        parse_dbl(end, &end, &e.score) || parse_dbl(end, &end, &e.field1) || parse_dbl(end, &end, &e.force) || *end)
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
    const uint64_t h = mscr_hash_fnv1a(all.data, (size_t)covered);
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
