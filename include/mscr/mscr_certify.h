/* Certifying the best design of a discrete design space by exhaustive enumeration: every design whose voxels take
 * values from a finite set is scored with mscr_score, and a tally keeps the top N, the number of feasible designs and
 * a histogram of the scores.
 *
 * The design with index i (0 <= i < n_values^n_voxels) has voxel v (0 = the clamp) equal to values[d_v], where
 * d_0 d_1 ... d_{n-1} are the base-n_values digits of i, d_0 the most significant: the index order is the
 * lexicographic order of the designs by value position, and the tip voxel varies fastest.
 *
 * Tallies merge exactly (integer counts, and a top N under a total order: higher score first, then lower index),
 * so splitting the index range over threads, processes or runs, in any way, gives the identical final tally. */
#ifndef MSCR_CERTIFY_H
#define MSCR_CERTIFY_H

#include <stddef.h>
#include <stdint.h>

#include "mscr/mscr_material.h"
#include "mscr/mscr_ga.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_score.h"
#include "mscr/mscr_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest number of values a voxel may take, and of voxels. */
#define MSCR_CERTIFY_VALUES_MAX 32
#define MSCR_CERTIFY_VOXELS_MAX 64
/* Largest space that is indexed: designs_total must fit a signed 63-bit count (a JSON integer any reader takes). */
#define MSCR_CERTIFY_TOTAL_MAX ((uint64_t)INT64_MAX)
/* Largest top list kept, and the length mscr_certify_space_init sets. */
#define MSCR_CERTIFY_TOP_MAX 10000
#define MSCR_CERTIFY_TOP_DEFAULT 10
/* The score histogram: bins of 1 degree from 0 to 360 degrees (feasible designs only). */
#define MSCR_CERTIFY_BINS 360
#define MSCR_CERTIFY_BIN_DEG 1.0

/* The space and everything that decides a design's score. */
typedef struct {
  size_t n_values;                        /* values a voxel may take */
  double values[MSCR_CERTIFY_VALUES_MAX]; /* [1] the allowed volume fractions, distinct, each valid */
  size_t n_voxels;                        /* voxels per design */
  mscr_material material;
  mscr_params params;                     /* params.elements must be a multiple of n_voxels */
  mscr_score_spec spec;
  size_t top_n;                           /* designs kept in the top list, 1 to MSCR_CERTIFY_TOP_MAX */
  double floor;                           /* [rad] a design proven to score below this is not scored in full but
                                             counted in below_floor (mscr_score_above's bound). -INFINITY (the
                                             default): every design is scored. A floor at or below the N-th best
                                             score of the space (mscr_certify_floor_from_ga) leaves the top N
                                             unchanged. */
} mscr_certify_space;

/* Set up a space with the default material, parameters and score spec, and top_n = MSCR_CERTIFY_TOP_DEFAULT. MSCR_EINVAL with a sentence in
 * why for no values, too many values or voxels, a value that is not a valid volume fraction, repeated values, or a
 * space with more than MSCR_CERTIFY_TOTAL_MAX designs. The rest (K a multiple of n_voxels, say) is checked by
 * mscr_certify_space_check once the members are set. */
mscr_status mscr_certify_space_init(mscr_certify_space *s, const double *values, size_t n_values, size_t n_voxels,
                                    char *why, size_t why_size);

/* Check a space whose members were changed after mscr_certify_space_init: values, size, material, params, spec,
 * top_n and K. MSCR_OK, or MSCR_EINVAL (MSCR_EFIELD for a B2 above max_field) with a sentence in why. */
mscr_status mscr_certify_space_check(const mscr_certify_space *s, char *why, size_t why_size);

/* The number of designs n_values^n_voxels of a checked space. */
uint64_t mscr_certify_total(const mscr_certify_space *s);

/* The volume fractions of design index (n_voxels values into phi) and its digits (into digits, may be NULL).
 * MSCR_EINVAL when index >= the total. */
mscr_status mscr_certify_design(const mscr_certify_space *s, uint64_t index, double *phi, unsigned char *digits);

/* The index of the design whose voxel v takes values[digits[v]]; MSCR_EINVAL when a digit is out of range. */
mscr_status mscr_certify_index(const mscr_certify_space *s, const unsigned char *digits, uint64_t *index);

/* One design of a top list. */
typedef struct {
  uint64_t index;
  double score;  /* [rad] */
  double field1; /* [T] */
  double force;  /* [N] */
} mscr_certify_entry;

/* The outcome of evaluating a set of indices. */
typedef struct {
  size_t top_capacity;            /* top_n of the space */
  size_t top_len;                 /* entries in top, <= top_capacity */
  mscr_certify_entry *top;        /* the best feasible designs: higher score first, ties by lower index */
  uint64_t evaluated;             /* designs scored in full */
  uint64_t below_floor;           /* designs proven to score below the space's floor, not scored in full: neither
                                     feasible nor failed, not in the histogram */
  uint64_t feasible;              /* of these, feasible */
  uint64_t failed;                /* of these, designs whose score failed (solver status other than MSCR_OK); they
                                     count as neither feasible nor in the histogram */
  uint64_t first_failed;          /* the lowest failed index (meaningful when failed > 0) */
  uint64_t histogram[MSCR_CERTIFY_BINS]; /* feasible designs by score: bin b holds [b, b + 1) deg */
  uint64_t histogram_below;       /* feasible designs scoring below 0 deg */
  uint64_t histogram_above;       /* feasible designs scoring 360 deg or more */
} mscr_certify_tally;

/* A tally for a top list of top_n entries, empty; NULL when out of memory or top_n is 0 or too large. */
mscr_certify_tally *mscr_certify_tally_alloc(size_t top_n);
void mscr_certify_tally_free(mscr_certify_tally *t);
/* Empty a tally. */
void mscr_certify_tally_clear(mscr_certify_tally *t);
/* Add one scored design. */
void mscr_certify_tally_add(mscr_certify_tally *t, uint64_t index, mscr_status status, const mscr_score_result *r);
/* Merge src into dst (same top capacity; MSCR_EINVAL otherwise). The result does not depend on the order of merges. */
mscr_status mscr_certify_tally_merge(mscr_certify_tally *dst, const mscr_certify_tally *src);
/* A tally as a flat array of mscr_certify_tally_words(top_n) 64-bit words (doubles by their bits), for processes to
 * exchange: every counter, the top list's length and top_n entries. Unpacking into a tally of the same capacity gives
 * back the packed tally exactly; MSCR_EINVAL for another word count or a top length above the capacity. */
size_t mscr_certify_tally_words(size_t top_n);
void mscr_certify_tally_pack(const mscr_certify_tally *t, uint64_t *words);
mscr_status mscr_certify_tally_unpack(const uint64_t *words, size_t n_words, mscr_certify_tally *t);
/* Nonzero when a ranks before b in a top list. */
int mscr_certify_entry_before(const mscr_certify_entry *a, const mscr_certify_entry *b);

/* Scratch of an enumeration: a rod and a workspace for each of n_threads threads. */
typedef struct mscr_certify_workers mscr_certify_workers;

/* Workers for a checked space; n_threads = 0 uses the OpenMP default (1 without OpenMP). NULL when out of memory or
 * the space is invalid. */
mscr_certify_workers *mscr_certify_workers_alloc(const mscr_certify_space *s, unsigned n_threads);
void mscr_certify_workers_free(mscr_certify_workers *w);
/* The number of threads the workers use. */
unsigned mscr_certify_workers_threads(const mscr_certify_workers *w);

/* Score every design with index in [lo, hi) and add it to tally (which is not cleared first). With a floor, a design
 * that mscr_score_above proves to score below it is counted in below_floor instead (see docs/certify.md).
 * MSCR_EINVAL when hi exceeds the total, lo > hi or the tally does not fit. */
mscr_status mscr_certify_run(const mscr_certify_space *s, mscr_certify_workers *w, uint64_t lo, uint64_t hi,
                             mscr_certify_tally *tally);

/* A floor for the space: the top_n-th best score among the distinct designs that the genetic algorithm of
 * mscr_ga.h (run with ga, whose allowed set and voxel count are replaced by the space's) scores on its way.
 * Those are top_n designs of the space scoring at least the floor, so the space's top_n-th best score is at least
 * the floor, and a design below it cannot enter the top list. *floor is -INFINITY when the run scored fewer than
 * top_n feasible designs; *scored (may be NULL) receives the number of distinct designs it scored. The result is a
 * function of the space and ga alone (bit-identical for any ga->threads). Statuses as mscr_ga_run. */
mscr_status mscr_certify_floor_from_ga(const mscr_certify_space *s, const mscr_ga_params *ga, double *floor,
                                       size_t *scored, char *why, size_t why_size);

/* A checkpoint: the space, the first index not yet evaluated (every index below it is in the tally), and the tally.
 * Written to a temporary file beside path, flushed to disk and renamed, so that a crash leaves either the old or the
 * new checkpoint. MSCR_EIO with a sentence in why on failure. */
mscr_status mscr_certify_checkpoint_save(const char *path, const mscr_certify_space *s, uint64_t next,
                                         const mscr_certify_tally *tally, char *why, size_t why_size);

/* Read a checkpoint written for the space s: *next and tally (of capacity s->top_n) are filled. MSCR_EIO when
 * unreadable, MSCR_EFORMAT when not a checkpoint or damaged, MSCR_EINVAL when it was written for other settings
 * (values, voxels, material, params, spec or top_n differ; why names the first that does). */
mscr_status mscr_certify_checkpoint_load(const char *path, const mscr_certify_space *s, uint64_t *next,
                                         mscr_certify_tally *tally, char *why, size_t why_size);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_CERTIFY_H */
