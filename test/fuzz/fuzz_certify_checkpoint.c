/* Fuzz target: the certify checkpoint reader, mscr_certify_checkpoint_load, for a space of 3 values and 5 voxels.
 * A checkpoint ends with a checksum of everything before it, which random bytes almost never match; so that the
 * checks behind it are reached too, the first byte of an input chooses: '=' loads the rest as it is, any other
 * byte loads the rest with the right checksum line appended.
 * Properties: a refusal has a one-line sentence, leaves the tally empty and says why (EFORMAT for a damaged file,
 * EINVAL for other settings); an accepted checkpoint is a tally that the run could have written (next within the
 * space, the counts and histogram adding up, the top list ordered, below next and as long as the feasible count
 * allows), and saving and loading it again gives the same tally. */
#include <inttypes.h>
#include <math.h>
#include <stdint.h>

#include "fuzz_common.h"
#include "hash.h"
#include "mscr/mscr_certify.h"

static char input_path[4096], saved_path[4096];
static mscr_certify_space space;
static mscr_certify_tally *tally, *again;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
  (void)argc;
  (void)argv;
  const double values[3] = {0.0, 0.4, 1.0};
  char why[256];
  FUZZ_REQUIRE(mscr_certify_space_init(&space, values, 3, 5, why, sizeof why) == MSCR_OK);
  space.top_n = 4;
  tally = mscr_certify_tally_alloc(space.top_n);
  again = mscr_certify_tally_alloc(space.top_n);
  FUZZ_REQUIRE(tally && again);
  fuzz_temp_path(input_path, sizeof input_path, "mscr-fuzz-checkpoint");
  fuzz_temp_path(saved_path, sizeof saved_path, "mscr-fuzz-checkpoint-saved");
  return 0;
}

static int same_tally(const mscr_certify_tally *a, const mscr_certify_tally *b)
{
  if (a->top_len != b->top_len || a->evaluated != b->evaluated || a->below_floor != b->below_floor ||
      a->feasible != b->feasible || a->failed != b->failed || a->histogram_below != b->histogram_below ||
      a->histogram_above != b->histogram_above || memcmp(a->histogram, b->histogram, sizeof a->histogram) != 0)
    return 0;
  if (a->failed > 0 && a->first_failed != b->first_failed) return 0;
  for (size_t k = 0; k < a->top_len; ++k)
    if (a->top[k].index != b->top[k].index || a->top[k].score != b->top[k].score ||
        a->top[k].field1 != b->top[k].field1 || a->top[k].force != b->top[k].force)
      return 0;
  return 1;
}

static void check_accepted(uint64_t next)
{
  const mscr_certify_tally *t = tally;
  FUZZ_REQUIRE(next <= mscr_certify_total(&space));
  FUZZ_REQUIRE(t->evaluated + t->below_floor == next);
  FUZZ_REQUIRE(t->feasible + t->failed <= t->evaluated);
  FUZZ_REQUIRE(t->failed == 0 || t->first_failed < next);
  /* Every count is at most next, so with next <= total <= 2^63 the sum cannot wrap unless a count is wrong. */
  uint64_t in_histogram = t->histogram_below;
  FUZZ_REQUIRE(t->histogram_below <= next && t->histogram_above <= next);
  in_histogram += t->histogram_above;
  for (size_t b = 0; b < MSCR_CERTIFY_BINS; ++b) {
    FUZZ_REQUIRE(t->histogram[b] <= next);
    in_histogram += t->histogram[b];
  }
  FUZZ_REQUIRE(in_histogram == t->feasible);
  FUZZ_REQUIRE(t->top_len == (t->feasible < space.top_n ? t->feasible : space.top_n));
  for (size_t k = 0; k < t->top_len; ++k) {
    FUZZ_REQUIRE(t->top[k].index < next);
    FUZZ_REQUIRE(isfinite(t->top[k].score) && isfinite(t->top[k].field1) && isfinite(t->top[k].force));
    if (k > 0) FUZZ_REQUIRE(mscr_certify_entry_before(&t->top[k - 1], &t->top[k]));
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size == 0) return 0;
  if (data[0] == '=') {
    fuzz_write_file(input_path, data + 1, size - 1);
  } else {
    char line[64];
    const int n = snprintf(line, sizeof line, "checksum %016" PRIx64 "\n", mscr_hash_fnv1a(data + 1, size - 1));
    uint8_t *body = malloc(size - 1 + (size_t)n);
    FUZZ_REQUIRE(body != NULL);
    memcpy(body, data + 1, size - 1);
    memcpy(body + size - 1, line, (size_t)n);
    fuzz_write_file(input_path, body, size - 1 + (size_t)n);
    free(body);
  }
  uint64_t next = UINT64_MAX;
  char why[512] = "";
  const mscr_status st = mscr_certify_checkpoint_load(input_path, &space, &next, tally, why, sizeof why);
  if (st != MSCR_OK) {
    FUZZ_REQUIRE(st == MSCR_EFORMAT || st == MSCR_EINVAL || st == MSCR_EIO || st == MSCR_ENOMEM);
    fuzz_require_sentence(why);
    FUZZ_REQUIRE(tally->top_len == 0 && tally->evaluated == 0 && tally->feasible == 0);
    return 0;
  }
  check_accepted(next);
  FUZZ_REQUIRE(mscr_certify_checkpoint_save(saved_path, &space, next, tally, why, sizeof why) == MSCR_OK);
  uint64_t next_again = 0;
  FUZZ_REQUIRE(mscr_certify_checkpoint_load(saved_path, &space, &next_again, again, why, sizeof why) == MSCR_OK);
  FUZZ_REQUIRE(next_again == next && same_tally(tally, again));
  return 0;
}
