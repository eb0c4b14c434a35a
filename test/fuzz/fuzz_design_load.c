/* Fuzz target: the design file reader, mscr_design_load. Each input is written to a private temporary file and
 * loaded. Properties: a refusal has a one-line sentence and its status says why (EFORMAT, EINVAL or EIO); an
 * accepted design passes mscr_design_check, and saving it and loading it back gives it again, bit for bit. */
#include <string.h>

#include "fuzz_common.h"
#include "mscr/mscr_design.h"

static char input_path[4096], saved_path[4096];

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
  (void)argc;
  (void)argv;
  fuzz_temp_path(input_path, sizeof input_path, "mscr-fuzz-design");
  fuzz_temp_path(saved_path, sizeof saved_path, "mscr-fuzz-design-saved");
  return 0;
}

static int same_design(const mscr_design *a, const mscr_design *b)
{
  return a->n_voxels == b->n_voxels && memcmp(a->phi, b->phi, a->n_voxels * sizeof *a->phi) == 0 &&
         memcmp(&a->material, &b->material, sizeof a->material) == 0 && a->elements == b->elements &&
         a->max_field == b->max_field && a->force_min == b->force_min && a->force_max == b->force_max;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  fuzz_write_file(input_path, data, size);
  mscr_design *d = NULL;
  char why[512] = "";
  const mscr_status st = mscr_design_load(input_path, &d, why, sizeof why);
  if (st != MSCR_OK) {
    FUZZ_REQUIRE(d == NULL);
    FUZZ_REQUIRE(st == MSCR_EFORMAT || st == MSCR_EINVAL || st == MSCR_EIO || st == MSCR_ENOMEM);
    fuzz_require_sentence(why);
    return 0;
  }
  FUZZ_REQUIRE(d != NULL);
  FUZZ_REQUIRE(mscr_design_check(d, why, sizeof why) == MSCR_OK);
  FUZZ_REQUIRE(mscr_design_save(saved_path, d, why, sizeof why) == MSCR_OK);
  mscr_design *back = NULL;
  FUZZ_REQUIRE(mscr_design_load(saved_path, &back, why, sizeof why) == MSCR_OK);
  FUZZ_REQUIRE(same_design(d, back));
  mscr_design_free(back);
  mscr_design_free(d);
  return 0;
}
