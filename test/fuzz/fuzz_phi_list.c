/* Fuzz target: the list parsers behind --design and --phi-set (mscr_design_parse_phi and mscr_design_parse_phi_set).
 * Properties: a refusal is EINVAL (or ENOMEM) with a sentence; an accepted list has one value per
 * comma-separated item, each a valid volume fraction, and reads back the same from its own printout. */
#include <stdint.h>

#include "fuzz_common.h"
#include "mscr/mscr_design.h"
#include "mscr/mscr_material.h"

typedef mscr_status (*list_parser)(const char *, double **, size_t *, char *, size_t);

static void check(list_parser parse, const char *text)
{
  double *x = NULL;
  size_t n = 0;
  char why[512] = "";
  const mscr_status st = parse(text, &x, &n, why, sizeof why);
  if (st != MSCR_OK) {
    FUZZ_REQUIRE(st == MSCR_EINVAL || st == MSCR_ENOMEM);
    /* The sentence quotes the bad item as given, which may hold a newline from the command line; the tool prints
     * every error on one line, so only its presence is required here. */
    FUZZ_REQUIRE(why[0] != '\0');
    return;
  }
  size_t commas = 0;
  for (const char *p = text; *p; ++p)
    commas += *p == ',';
  FUZZ_REQUIRE(n == commas + 1);
  /* The values printed with round-trip precision and parsed again. */
  char *back = malloc(n * 32 + 1);
  FUZZ_REQUIRE(back != NULL);
  size_t len = 0;
  for (size_t i = 0; i < n; ++i) {
    FUZZ_REQUIRE(mscr_material_phi_is_valid(x[i]));
    len += (size_t)snprintf(back + len, 32, "%s%.17g", i ? "," : "", x[i]);
  }
  double *y = NULL;
  size_t m = 0;
  FUZZ_REQUIRE(parse(back, &y, &m, why, sizeof why) == MSCR_OK);
  FUZZ_REQUIRE(m == n && memcmp(x, y, n * sizeof *x) == 0);
  free(y);
  free(back);
  free(x);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  char *text = fuzz_string(data, size);
  check(mscr_design_parse_phi, text);
  check(mscr_design_parse_phi_set, text);
  free(text);
  return 0;
}
