/* Private: the counters of a certify tally, listed once. The merge, the flat word form that MPI ranks exchange and the
 * checkpoint walk this table, so that a counter added to mscr_certify_tally is added here and nowhere else. */
#ifndef MSCR_CORE_CERTIFY_TALLY_H
#define MSCR_CORE_CERTIFY_TALLY_H

#include <stddef.h>
#include <stdint.h>

#include "mscr/mscr_certify.h"

/* How a counter of two tallies combines when they merge. */
typedef enum {
  MSCR_CERTIFY_MERGE_SUM,         /* the counts add */
  MSCR_CERTIFY_MERGE_FIRST_FAILED /* the lower index, among the tallies that have a failure (failed > 0) */
} mscr_certify_merge_rule;

/* One counter of a tally: a uint64_t member or an array of them. */
typedef struct {
  const char *name; /* its name in a checkpoint; an array has a line of its own under this name */
  size_t offset;    /* offsetof(mscr_certify_tally, member) */
  size_t length;    /* [words] 1, or the array's length */
  mscr_certify_merge_rule merge;
} mscr_certify_counter;

/* Every counter, in checkpoint order: the scalars of the "counts" line, then the arrays. */
#define MSCR_CERTIFY_COUNTERS 8
extern const mscr_certify_counter mscr_certify_counters[MSCR_CERTIFY_COUNTERS];

/* The words of counter k of t. */
static inline uint64_t *mscr_certify_counter_words(mscr_certify_tally *t, size_t k)
{
  return (uint64_t *)((char *)t + mscr_certify_counters[k].offset);
}

static inline const uint64_t *mscr_certify_counter_words_const(const mscr_certify_tally *t, size_t k)
{
  return (const uint64_t *)((const char *)t + mscr_certify_counters[k].offset);
}

#endif /* MSCR_CORE_CERTIFY_TALLY_H */
