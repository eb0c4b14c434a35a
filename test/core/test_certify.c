/* The exhaustive search: index <-> design, the refusal of spaces too large to index, the rod refill, the tally's
 * merge rules, the search against an independent brute-force loop over every design, 1 vs 2 threads and split runs
 * bit for bit, and checkpoints (round trip, other settings refused, damage detected). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "mscr/mscr_certify.h"
#include "certify_tally.h"
#include "mscr/mscr_scratch.h"
#include "mscr_test.h"

static int tallies_equal(const mscr_certify_tally *a, const mscr_certify_tally *b)
{
  return a->evaluated == b->evaluated && a->below_floor == b->below_floor && a->feasible == b->feasible &&
         a->failed == b->failed && (a->failed == 0 || a->first_failed == b->first_failed) &&
         a->histogram_below == b->histogram_below && a->histogram_above == b->histogram_above &&
         memcmp(a->histogram, b->histogram, sizeof a->histogram) == 0 && a->top_len == b->top_len &&
         memcmp(a->top, b->top, a->top_len * sizeof *a->top) == 0;
}

static void test_space(void)
{
  mscr_certify_space s;
  const double six[] = {0, 0.1, 0.2, 0.3, 0.4, 1};
  CHECK_MSG(mscr_certify_space_init(&s, six, 6, 10, NULL, 0) == MSCR_OK, "the paper's space");
  CHECK_MSG(mscr_certify_total(&s) == UINT64_C(60466176), "6^10 = 60466176, got %llu",
            (unsigned long long)mscr_certify_total(&s));
  /* Index <-> design: the clamp voxel is the most significant digit; every index maps back to itself. */
  double phi[10];
  unsigned char d[10];
  CHECK_MSG(mscr_certify_design(&s, 0, phi, d) == MSCR_OK && phi[0] == 0 && phi[9] == 0, "index 0 is all zero");
  CHECK_MSG(mscr_certify_design(&s, 5, phi, d) == MSCR_OK && phi[9] == 1 && phi[8] == 0, "index 5: tip voxel = 1");
  CHECK_MSG(mscr_certify_design(&s, 6 * 6 * 6 * 6 * 6 * 6 * 6 * 6 * 6 * 2, phi, d) == MSCR_OK && phi[0] == 0.2 &&
                phi[1] == 0,
            "2 * 6^9: clamp voxel 0.2");
  CHECK_MSG(mscr_certify_design(&s, mscr_certify_total(&s), phi, d) == MSCR_EINVAL, "index past the end refused");
  const uint64_t probes[] = {1, 7, 1234567, 60466175, 31415926};
  for (size_t k = 0; k < sizeof probes / sizeof probes[0]; ++k) {
    uint64_t back = 0;
    mscr_certify_design(&s, probes[k], phi, d);
    CHECK_MSG(mscr_certify_index(&s, d, &back) == MSCR_OK && back == probes[k], "round trip of %llu gave %llu",
              (unsigned long long)probes[k], (unsigned long long)back);
  }
  /* The paper's design [0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1] has digits 2 0 5 5 5 0 5 0 5 5. */
  const unsigned char paper[10] = {2, 0, 5, 5, 5, 0, 5, 0, 5, 5};
  uint64_t ip = 0, expect = 0;
  for (int v = 0; v < 10; ++v)
    expect = expect * 6 + paper[v];
  CHECK_MSG(mscr_certify_index(&s, paper, &ip) == MSCR_OK && ip == expect, "paper's index");
  d[3] = 6;
  CHECK_MSG(mscr_certify_index(&s, d, &ip) == MSCR_EINVAL, "digit out of range refused");

  /* Sizes: 2^62 designs are indexed, 2^63 (above INT64_MAX) are not; 32^13 = 2^65 is not. */
  const double two[] = {0, 1};
  double many[32];
  for (int k = 0; k < 32; ++k)
    many[k] = k < 31 ? 0.4 * k / 30.0 : 1.0;
  char why[256] = "";
  /* init checks the set and the size; K = 100 not dividing 62 voxels is for mscr_certify_space_check to refuse. */
  CHECK_MSG(mscr_certify_space_init(&s, two, 2, 62, why, sizeof why) == MSCR_OK, "2^62 is indexable: %s", why);
  CHECK_MSG(mscr_certify_space_check(&s, why, sizeof why) == MSCR_EINVAL && strstr(why, "elements"),
            "K = 100 does not divide 62 voxels: %s", why);
  s.params.elements = 62 * 2;
  CHECK_MSG(mscr_certify_space_check(&s, NULL, 0) == MSCR_OK && mscr_certify_total(&s) == (UINT64_C(1) << 62),
            "2^62 designs with K = 124");
  CHECK_MSG(mscr_certify_space_init(&s, two, 2, 63, why, sizeof why) == MSCR_EINVAL && strstr(why, "too large"),
            "2^63 refused: %s", why);
  CHECK_MSG(mscr_certify_space_init(&s, many, 32, 13, why, sizeof why) == MSCR_EINVAL && strstr(why, "too large"),
            "32^13 refused: %s", why);
  CHECK_MSG(mscr_certify_space_init(&s, two, 0, 10, why, sizeof why) == MSCR_EINVAL && strstr(why, "empty"),
            "empty set refused: %s", why);
  const double dup[] = {0, 0.1, 0};
  CHECK_MSG(mscr_certify_space_init(&s, dup, 3, 10, why, sizeof why) == MSCR_EINVAL && strstr(why, "twice"),
            "repeated value refused: %s", why);
  const double bad[] = {0, 0.5};
  CHECK_MSG(mscr_certify_space_init(&s, bad, 2, 10, why, sizeof why) == MSCR_EINVAL, "phi 0.5 refused");
  CHECK_MSG(mscr_certify_space_init(&s, two, 2, 0, why, sizeof why) == MSCR_EINVAL, "no voxels refused");
}

static void test_rod_refill(void)
{
  mscr_material m;
  mscr_params p;
  mscr_material_default(&m);
  mscr_params_default(&p);
  const double a[5] = {0.2, 0, 1, 0.4, 0.1}, b[5] = {1, 1, 0.3, 0, 0};
  mscr_rod *ra = NULL, *rb = NULL;
  CHECK_MSG(mscr_rod_from_design(&m, a, 5, &p, &ra, NULL, 0) == MSCR_OK &&
                mscr_rod_from_design(&m, b, 5, &p, &rb, NULL, 0) == MSCR_OK,
            "rods");
  if (!ra || !rb) return;
  CHECK_MSG(mscr_rod_set_design(ra, &m, b, &p) == MSCR_OK, "refill");
  CHECK_MSG(memcmp(ra->phi, rb->phi, 5 * sizeof(double)) == 0 &&
                memcmp(ra->stiffness, rb->stiffness, p.elements * sizeof(double)) == 0 &&
                memcmp(ra->moment, rb->moment, p.elements * sizeof(double)) == 0 &&
                memcmp(ra->rigid, rb->rigid, p.elements) == 0,
            "a refilled rod is the freshly allocated one bit for bit");
  const double invalid[5] = {0, 0, 0.7, 0, 0};
  CHECK_MSG(mscr_rod_set_design(ra, &m, invalid, &p) == MSCR_EINVAL, "invalid phi refused");
  p.elements = 50;
  CHECK_MSG(mscr_rod_set_design(ra, &m, b, &p) == MSCR_EINVAL, "other K refused");
  mscr_rod_free(ra);
  mscr_rod_free(rb);
}

/* Ties are broken by index, so any order of insertion and merging gives the same list. */
static void test_tally(void)
{
  mscr_certify_tally *x = mscr_certify_tally_alloc(3), *y = mscr_certify_tally_alloc(3),
                     *z = mscr_certify_tally_alloc(3);
  mscr_certify_tally *u = mscr_certify_tally_alloc(4);
  CHECK_MSG(mscr_certify_tally_alloc(0) == NULL, "top 0 refused");
  mscr_score_result r = {0};
  r.feasible = 1;
  const double scores[] = {2.0, 2.5, 2.0, 1.0, 2.5, 2.0};
  for (uint64_t i = 0; i < 6; ++i) {
    r.score = scores[i];
    mscr_certify_tally_add(i < 3 ? x : y, i, MSCR_OK, &r);
    mscr_certify_tally_add(z, 5 - i, MSCR_OK, &(mscr_score_result){.feasible = 1, .score = scores[5 - i]});
  }
  mscr_certify_tally_add(y, 6, MSCR_EMAXITER, &r);
  mscr_certify_tally_add(z, 6, MSCR_EMAXITER, &r);
  r.feasible = 0;
  mscr_certify_tally_add(x, 7, MSCR_OK, &r);
  mscr_certify_tally_add(z, 7, MSCR_OK, &r);
  CHECK_MSG(mscr_certify_tally_merge(y, x) == MSCR_OK, "merge");
  CHECK_MSG(mscr_certify_tally_merge(u, x) == MSCR_EINVAL, "merge of other sizes refused");
  CHECK_MSG(tallies_equal(y, z), "merged = added in reverse order");
  CHECK_MSG(z->top_len == 3 && z->top[0].index == 1 && z->top[1].index == 4 && z->top[2].index == 0,
            "top: 2.5 (1), 2.5 (4), 2.0 (0)");
  CHECK_MSG(z->evaluated == 8 && z->feasible == 6 && z->failed == 1 && z->first_failed == 6, "counts");
  const double deg = 2.0 * 180.0 / M_PI;
  CHECK_MSG(z->histogram[(size_t)deg] == 3, "three designs in the %g deg bin", floor(deg));

  /* The counter table covers the tally: every word from the first counter to the end of the struct is one of its
   * counters, listed once, so a counter added to the struct and not to the table fails here. */
  size_t covered = 0;
  int disjoint = 1;
  for (size_t k = 0; k < MSCR_CERTIFY_COUNTERS; ++k) {
    covered += mscr_certify_counters[k].length * sizeof(uint64_t);
    for (size_t j = 0; j < k; ++j)
      disjoint = disjoint && mscr_certify_counters[j].offset != mscr_certify_counters[k].offset;
  }
  CHECK_MSG(disjoint && covered == sizeof(mscr_certify_tally) - offsetof(mscr_certify_tally, evaluated),
            "the table covers %zu of %zu bytes of counters", covered,
            sizeof(mscr_certify_tally) - offsetof(mscr_certify_tally, evaluated));

  /* The packed word form gives back every counter and the top list; a wrong length or top length is refused. */
  const size_t n_words = mscr_certify_tally_words(3);
  CHECK_MSG(n_words == 7 + MSCR_CERTIFY_BINS + 1 + 4 * 3, "%zu words", n_words);
  uint64_t *words = calloc(n_words, sizeof *words);
  mscr_certify_tally *back = mscr_certify_tally_alloc(3);
  if (words && back) {
    z->histogram_above = 11, z->histogram_below = 12, z->below_floor = 13;
    mscr_certify_tally_pack(z, words);
    CHECK_STATUS(mscr_certify_tally_unpack(words, n_words, back), MSCR_OK);
    CHECK_MSG(tallies_equal(z, back) && back->first_failed == 6 && back->below_floor == 13, "unpacked = packed");
    CHECK_STATUS(mscr_certify_tally_unpack(words, n_words - 1, back), MSCR_EINVAL);
    CHECK_STATUS(mscr_certify_tally_unpack(words, n_words, u), MSCR_EINVAL);
    words[7 + MSCR_CERTIFY_BINS] = 4; /* the top length, above the capacity of 3 */
    CHECK_STATUS(mscr_certify_tally_unpack(words, n_words, back), MSCR_EINVAL);
  }
  free(words);
  mscr_certify_tally_free(back);
  mscr_certify_tally_free(x);
  mscr_certify_tally_free(y);
  mscr_certify_tally_free(z);
  mscr_certify_tally_free(u);
}

/* An independent brute force: nested loops build each design's phi and its lexicographic number, a fresh rod and
 * a fresh workspace score it, and the top list, the feasible count and the histogram are made by sorting. */
#define BF_VALUES 3
#define BF_VOXELS 4
#define BF_TOTAL (BF_VALUES * BF_VALUES * BF_VALUES * BF_VALUES)
#define BF_TOP 12

typedef struct {
  long number;
  double score, b1, force;
  int feasible;
} bf_row;

/* The brute force's designs, best first (filled by test_against_brute_force). */
static bf_row bf_rows[BF_TOTAL];
static size_t bf_feasible;

static int bf_compare(const void *pa, const void *pb)
{
  const bf_row *a = pa, *b = pb;
  if (a->feasible != b->feasible) return b->feasible - a->feasible;
  if (a->score != b->score) return a->score > b->score ? -1 : 1;
  return (a->number > b->number) - (a->number < b->number);
}

static void test_against_brute_force(void)
{
  const double values[BF_VALUES] = {0, 0.2, 1};
  mscr_certify_space s;
  char why[256];
  CHECK_MSG(mscr_certify_space_init(&s, values, BF_VALUES, BF_VOXELS, why, sizeof why) == MSCR_OK, "space: %s", why);
  s.top_n = BF_TOP;

  bf_row *rows = bf_rows;
  size_t n = 0;
  long hist[MSCR_CERTIFY_BINS] = {0};
  for (int a = 0; a < BF_VALUES; ++a)
    for (int b = 0; b < BF_VALUES; ++b)
      for (int c = 0; c < BF_VALUES; ++c)
        for (int d = 0; d < BF_VALUES; ++d) {
          const double phi[BF_VOXELS] = {values[a], values[b], values[c], values[d]};
          mscr_rod *rod = NULL;
          mscr_scratch *w = mscr_scratch_alloc(s.params.elements);
          mscr_score_result r;
          CHECK_MSG(mscr_rod_from_design(&s.material, phi, BF_VOXELS, &s.params, &rod, NULL, 0) == MSCR_OK && w, "rod");
          const mscr_status st = mscr_score(rod, &s.spec, &s.params, w, &r, NULL, 0);
          CHECK_MSG(st == MSCR_OK, "brute-force score of %g,%g,%g,%g: %s", phi[0], phi[1], phi[2], phi[3],
                    mscr_strerror(st));
          rows[n] = (bf_row){((a * BF_VALUES + b) * BF_VALUES + c) * BF_VALUES + d, r.score, r.field1, r.force,
                             st == MSCR_OK && r.feasible};
          if (rows[n].feasible) hist[(size_t)floor(r.score * 180.0 / M_PI)]++;
          ++n;
          mscr_rod_free(rod);
          mscr_scratch_free(w);
        }
  qsort(rows, n, sizeof *rows, bf_compare);
  size_t feasible = 0;
  for (size_t k = 0; k < n; ++k)
    feasible += (size_t)rows[k].feasible;
  CHECK_MSG(feasible > BF_TOP && feasible < BF_TOTAL, "a meaningful test space: %zu of %d feasible", feasible,
            BF_TOTAL);
  bf_feasible = feasible;

  mscr_certify_tally *t1 = mscr_certify_tally_alloc(BF_TOP), *t2 = mscr_certify_tally_alloc(BF_TOP);
  mscr_certify_tally *ts = mscr_certify_tally_alloc(BF_TOP), *part = mscr_certify_tally_alloc(BF_TOP);
  mscr_certify_workers *w1 = mscr_certify_workers_alloc(&s, 1), *w2 = mscr_certify_workers_alloc(&s, 2);
  if (!t1 || !t2 || !ts || !part || !w1 || !w2) {
    CHECK_MSG(0, "out of memory");
    return;
  }
  CHECK_MSG(mscr_certify_run(&s, w1, 0, BF_TOTAL, t1) == MSCR_OK, "1 thread");
  CHECK_MSG(mscr_certify_run(&s, w2, 0, BF_TOTAL, t2) == MSCR_OK, "2 threads");
  /* Every design is scored: nothing is pruned. */
  CHECK_MSG(t1->evaluated == BF_TOTAL && t1->failed == 0, "evaluated %llu of %d", (unsigned long long)t1->evaluated,
            BF_TOTAL);
  CHECK_MSG(t1->feasible == feasible, "feasible: %llu, brute force %zu", (unsigned long long)t1->feasible, feasible);
  CHECK_MSG(t1->top_len == BF_TOP, "top length %zu", t1->top_len);
  for (size_t k = 0; k < t1->top_len && k < n; ++k) {
    const mscr_certify_entry *e = &t1->top[k];
    CHECK_MSG((long)e->index == rows[k].number && e->score == rows[k].score && e->field1 == rows[k].b1 &&
                  e->force == rows[k].force,
              "rank %zu: index %llu score %.17g vs brute force %ld score %.17g", k + 1, (unsigned long long)e->index,
              e->score, rows[k].number, rows[k].score);
  }
  int hist_ok = 1;
  for (size_t b = 0; b < MSCR_CERTIFY_BINS; ++b)
    hist_ok &= (long)t1->histogram[b] == hist[b];
  CHECK_MSG(hist_ok, "histogram equals the brute force's");
  CHECK_MSG(tallies_equal(t1, t2), "1 and 2 threads agree bit for bit");

  /* Uneven pieces, run and merged in another order, give the same tally. */
  const uint64_t cut[] = {0, 7, 40, 41, BF_TOTAL};
  for (int k = 3; k >= 0; --k) {
    mscr_certify_tally_clear(part);
    CHECK_MSG(mscr_certify_run(&s, w2, cut[k], cut[k + 1], part) == MSCR_OK, "piece");
    mscr_certify_tally_merge(ts, part);
  }
  CHECK_MSG(tallies_equal(t1, ts), "pieces merged in reverse agree bit for bit");
  CHECK_MSG(mscr_certify_run(&s, w1, 5, BF_TOTAL + 1, part) == MSCR_EINVAL, "a range past the end is refused");
  CHECK_MSG(mscr_certify_run(&s, w1, 6, 5, part) == MSCR_EINVAL, "an inverted range is refused");

  /* Checkpoints: a tally of the first 40 designs saved and read back equals itself, and resuming from it gives the
   * uninterrupted tally. */
  char path[] = "/tmp/test_certify_XXXXXX";
  int fd = mkstemp(path);
  CHECK_MSG(fd >= 0, "temporary file");
  if (fd >= 0) close(fd);
  mscr_certify_tally_clear(part);
  mscr_certify_run(&s, w1, 0, 40, part);
  CHECK_MSG(mscr_certify_checkpoint_save(path, &s, 40, part, why, sizeof why) == MSCR_OK, "save: %s", why);
  uint64_t next = 0;
  CHECK_MSG(mscr_certify_checkpoint_load(path, &s, &next, ts, why, sizeof why) == MSCR_OK && next == 40, "load: %s",
            why);
  CHECK_MSG(tallies_equal(part, ts), "checkpoint round trip");
  mscr_certify_run(&s, w2, next, BF_TOTAL, ts);
  CHECK_MSG(tallies_equal(t1, ts), "resumed = uninterrupted");

  mscr_certify_space other = s;
  other.spec.force_max = 0.5;
  CHECK_MSG(mscr_certify_checkpoint_load(path, &other, &next, ts, why, sizeof why) == MSCR_EINVAL &&
                strstr(why, "score"),
            "other force band refused: %s", why);
  other = s;
  other.values[1] = 0.3;
  CHECK_MSG(mscr_certify_checkpoint_load(path, &other, &next, ts, why, sizeof why) == MSCR_EINVAL && strstr(why, "phi"),
            "other phi set refused: %s", why);
  other = s;
  other.params.elements = 200;
  CHECK_MSG(mscr_certify_checkpoint_load(path, &other, &next, ts, why, sizeof why) == MSCR_EINVAL, "other K refused");
  other = s;
  other.material.diameter *= 2.0;
  CHECK_MSG(mscr_certify_checkpoint_load(path, &other, &next, ts, why, sizeof why) == MSCR_EINVAL, "other material");

  /* A damaged count (one digit changed) fails the checksum. */
  FILE *f = fopen(path, "r+");
  char buf[8192];
  size_t len = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
  buf[len] = '\0';
  char *counts = strstr(buf, "\ncounts ");
  if (f && counts) {
    counts[8] = counts[8] == '1' ? '2' : '1';
    rewind(f);
    fwrite(buf, 1, len, f);
  }
  if (f) fclose(f);
  CHECK_MSG(counts && mscr_certify_checkpoint_load(path, &s, &next, ts, why, sizeof why) == MSCR_EFORMAT &&
                strstr(why, "checksum"),
            "a damaged checkpoint is refused: %s", why);
  remove(path);
  CHECK_MSG(mscr_certify_checkpoint_load(path, &s, &next, ts, why, sizeof why) == MSCR_EIO, "a missing file: EIO");

  mscr_certify_tally_free(t1);
  mscr_certify_tally_free(t2);
  mscr_certify_tally_free(ts);
  mscr_certify_tally_free(part);
  mscr_certify_workers_free(w1);
  mscr_certify_workers_free(w2);
}

/* Floors against the brute force: for floors from the best score down to below every score, the search with the
 * floor keeps every brute-force design at or above it at its rank, bit for bit, skips only designs the brute force
 * scores below it, counts every design once, and does not depend on the thread count. The floor of a GA run is at
 * most the brute force's N-th best score, so with it the whole top N is the brute force's. */
static void test_floor_against_brute_force(void)
{
  const double values[BF_VALUES] = {0, 0.2, 1};
  mscr_certify_space s;
  char why[256];
  CHECK_MSG(mscr_certify_space_init(&s, values, BF_VALUES, BF_VOXELS, why, sizeof why) == MSCR_OK, "space: %s", why);
  s.top_n = BF_TOP;
  CHECK_MSG(s.floor == -INFINITY, "no floor by default");
  const bf_row *rows = bf_rows;
  const size_t nf = bf_feasible;
  if (nf < BF_TOP + 2) {
    CHECK_MSG(0, "the brute force ran first");
    return;
  }
  mscr_certify_tally *t1 = mscr_certify_tally_alloc(BF_TOP), *t2 = mscr_certify_tally_alloc(BF_TOP);
  mscr_certify_workers *w1 = mscr_certify_workers_alloc(&s, 1), *w2 = mscr_certify_workers_alloc(&s, 2);
  if (!t1 || !t2 || !w1 || !w2) {
    CHECK_MSG(0, "out of memory");
    return;
  }
  const double floors[] = {rows[0].score, rows[4].score, 0.5 * (rows[5].score + rows[6].score),
                           rows[BF_TOP - 1].score, rows[nf - 1].score, 0.0};
  uint64_t skipped_at_best = 0;
  for (size_t f = 0; f < sizeof floors / sizeof floors[0]; ++f) {
    s.floor = floors[f];
    mscr_certify_tally_clear(t1);
    mscr_certify_tally_clear(t2);
    CHECK_MSG(mscr_certify_run(&s, w1, 0, BF_TOTAL, t1) == MSCR_OK, "1 thread");
    CHECK_MSG(mscr_certify_run(&s, w2, 0, BF_TOTAL, t2) == MSCR_OK, "2 threads");
    CHECK_MSG(tallies_equal(t1, t2), "floor %zu: 1 and 2 threads agree bit for bit", f);
    CHECK_MSG(t1->evaluated + t1->below_floor == BF_TOTAL && t1->failed == 0,
              "floor %zu: every design counted once (%llu scored, %llu below)", f, (unsigned long long)t1->evaluated,
              (unsigned long long)t1->below_floor);
    size_t above = 0;
    while (above < nf && rows[above].score >= floors[f]) above++;
    for (size_t k = 0; k < above && k < BF_TOP; ++k) {
      const mscr_certify_entry *e = k < t1->top_len ? &t1->top[k] : NULL;
      CHECK_MSG(e && (long)e->index == rows[k].number && e->score == rows[k].score && e->field1 == rows[k].b1 &&
                    e->force == rows[k].force,
                "floor %zu: rank %zu is the brute force's %ld", f, k + 1, rows[k].number);
    }
    /* What was skipped scores below the floor, or is infeasible: the designs at or above it were all scored. */
    CHECK_MSG(t1->feasible >= above, "floor %zu: %llu feasible scored, %zu at or above the floor", f,
              (unsigned long long)t1->feasible, above);
    if (f == 0) skipped_at_best = t1->below_floor;
  }
  CHECK_MSG(skipped_at_best * 2 > BF_TOTAL, "the best score as a floor skips most designs (%llu of %d)",
            (unsigned long long)skipped_at_best, BF_TOTAL);

  /* The floor of a GA run: at most the N-th best; with it, the top N is the brute force's. */
  mscr_ga_params ga;
  mscr_ga_params_default(&ga);
  ga.population = 20;
  ga.elites = 2;
  ga.crossover = 16;
  ga.mutants = 2;
  ga.threads = 2;
  double floor1 = 0.0, floor2 = 0.0;
  size_t scored = 0;
  s.floor = -INFINITY;
  CHECK_MSG(mscr_certify_floor_from_ga(&s, &ga, &floor2, &scored, why, sizeof why) == MSCR_OK, "GA floor: %s", why);
  ga.threads = 1;
  CHECK_MSG(mscr_certify_floor_from_ga(&s, &ga, &floor1, NULL, why, sizeof why) == MSCR_OK, "GA floor: %s", why);
  CHECK_MSG(floor1 == floor2, "the GA floor does not depend on the thread count (%.17g, %.17g)", floor1, floor2);
  CHECK_MSG(scored >= BF_TOP && scored <= BF_TOTAL, "the GA scored %zu distinct designs", scored);
  CHECK_MSG(floor1 > 0.0 && floor1 <= rows[BF_TOP - 1].score, "GA floor %.6f deg <= the %d-th best %.6f deg",
            floor1 * 180.0 / M_PI, BF_TOP, rows[BF_TOP - 1].score * 180.0 / M_PI);
  s.floor = floor1;
  mscr_certify_tally_clear(t1);
  CHECK_MSG(mscr_certify_run(&s, w2, 0, BF_TOTAL, t1) == MSCR_OK, "run with the GA floor");
  int same = t1->top_len == BF_TOP;
  for (size_t k = 0; k < BF_TOP && same; ++k)
    same = (long)t1->top[k].index == rows[k].number && t1->top[k].score == rows[k].score;
  CHECK_MSG(same, "with the GA floor the top %d is the brute force's", BF_TOP);
  s.top_n = BF_TOTAL;
  CHECK_MSG(mscr_certify_floor_from_ga(&s, &ga, &floor1, NULL, why, sizeof why) == MSCR_OK && floor1 == -INFINITY,
            "fewer feasible designs than the top list: no floor");
  s.top_n = BF_TOP;

  /* Checkpoints record the floor and the solver revision. */
  char path[] = "/tmp/test_certify_floor_XXXXXX";
  int fd = mkstemp(path);
  if (fd >= 0) close(fd);
  s.floor = rows[4].score;
  CHECK_MSG(mscr_certify_checkpoint_save(path, &s, 0, t2, why, sizeof why) != MSCR_OK ||
                mscr_certify_checkpoint_load(path, &s, &(uint64_t){0}, t2, why, sizeof why) == MSCR_EFORMAT,
            "a tally that does not match its progress is refused");
  mscr_certify_tally_clear(t2);
  CHECK_MSG(mscr_certify_run(&s, w1, 0, 30, t2) == MSCR_OK, "first 30 designs with a floor");
  CHECK_MSG(mscr_certify_checkpoint_save(path, &s, 30, t2, why, sizeof why) == MSCR_OK, "save: %s", why);
  uint64_t next = 0;
  CHECK_MSG(mscr_certify_checkpoint_load(path, &s, &next, t1, why, sizeof why) == MSCR_OK && next == 30 &&
                tallies_equal(t1, t2),
            "round trip with a floor: %s", why);
  mscr_certify_space other = s;
  other.floor = rows[5].score;
  CHECK_MSG(mscr_certify_checkpoint_load(path, &other, &next, t1, why, sizeof why) == MSCR_EINVAL &&
                strstr(why, "floor"),
            "another floor refused: %s", why);
  other.floor = -INFINITY;
  CHECK_MSG(mscr_certify_checkpoint_load(path, &other, &next, t1, why, sizeof why) == MSCR_EINVAL &&
                strstr(why, "floor"),
            "no floor refused for a checkpoint with one: %s", why);
  FILE *f = fopen(path, "r");
  char buf[8192];
  const size_t len = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
  buf[len] = '\0';
  if (f) fclose(f);
  char line[64];
  snprintf(line, sizeof line, "\nscore_revision %d\n", MSCR_SCORE_REVISION);
  CHECK_MSG(strstr(buf, line) != NULL, "the checkpoint names the solver revision");
  remove(path);
  s.floor = NAN;
  CHECK_MSG(mscr_certify_space_check(&s, why, sizeof why) == MSCR_EINVAL, "a NaN floor is refused");
  s.floor = INFINITY;
  CHECK_MSG(mscr_certify_space_check(&s, why, sizeof why) == MSCR_EINVAL, "an infinite floor is refused");

  mscr_certify_tally_free(t1);
  mscr_certify_tally_free(t2);
  mscr_certify_workers_free(w1);
  mscr_certify_workers_free(w2);
}

int main(void)
{
  gsl_set_error_handler_off();
  test_space();
  test_rod_refill();
  test_tally();
  test_against_brute_force();
  test_floor_against_brute_force();
  return mscr_test_report("test_certify");
}
