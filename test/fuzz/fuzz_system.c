/* Fuzz target: the navigation system's reader, mscr_system_parse. An input is a calibration, optionally followed by
 * a line "#%limits" and a limits file. Properties: a refusal has a one-line sentence, no partial model and a status
 * that says why (EFORMAT, or ENOMEM); an accepted system has 1 to MSCR_SYSTEM_COILS_MAX named coils, positive limits
 * and an ordered workspace, and its forward and backward models answer at the workspace's centre with a status of
 * their own (never a crash, a leak or undefined behaviour, whatever the numbers). */
#include <math.h>
#include <string.h>

#include "fuzz_common.h"
#include "mscr/mscr_system.h"

static const char SEPARATOR[] = "\n#%limits\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  const char *text = (const char *)data;
  const char *limits = NULL;
  size_t calibration_size = size, limits_size = 0;
  const size_t n_sep = sizeof SEPARATOR - 1;
  for (size_t i = 0; i + n_sep <= size; i++)
    if (memcmp(text + i, SEPARATOR, n_sep) == 0) {
      calibration_size = i + 1;
      limits = text + i + n_sep;
      limits_size = size - i - n_sep;
      break;
    }
  mscr_system *s = NULL;
  char why[512] = "";
  const mscr_status st =
      mscr_system_parse(text, calibration_size, "cal.yaml", limits, limits_size, "lim.yaml", &s, why, sizeof why);
  if (st != MSCR_OK) {
    FUZZ_REQUIRE(s == NULL);
    FUZZ_REQUIRE(st == MSCR_EFORMAT || st == MSCR_ENOMEM);
    fuzz_require_sentence(why);
    return 0;
  }
  FUZZ_REQUIRE(s != NULL && !mscr_system_is_ideal(s));
  const size_t n = mscr_system_coil_count(s);
  FUZZ_REQUIRE(n >= 1 && n <= MSCR_SYSTEM_COILS_MAX);
  FUZZ_REQUIRE(mscr_system_name(s) != NULL);
  for (size_t k = 0; k < n; k++) {
    FUZZ_REQUIRE(mscr_system_coil_name(s, k) != NULL);
    FUZZ_REQUIRE(mscr_system_max_current(s, k) > 0.0);
  }
  FUZZ_REQUIRE(mscr_system_coil_name(s, n) == NULL);
  FUZZ_REQUIRE(mscr_system_max_power(s) > 0.0);
  double lo[3], hi[3], p[3];
  mscr_system_workspace(s, lo, hi);
  for (int i = 0; i < 3; i++) {
    FUZZ_REQUIRE(lo[i] <= hi[i]);
    p[i] = 0.5 * lo[i] + 0.5 * hi[i];
  }
  FUZZ_REQUIRE(mscr_system_in_workspace(s, p));
  double currents[MSCR_SYSTEM_COILS_MAX] = {0}, b[3], g[5], max_field = -1.0;
  mscr_system_field(s, p, currents, b, g);
  const double target[3] = {0.01, -0.02, 0.005};
  for (int zero_gradient = 0; zero_gradient <= 1; zero_gradient++) {
    const mscr_status cs = mscr_system_currents(s, p, target, zero_gradient, currents, &max_field, why, sizeof why);
    FUZZ_REQUIRE(cs == MSCR_OK || cs == MSCR_ECURRENT || cs == MSCR_EINVAL);
    if (cs != MSCR_OK) fuzz_require_sentence(why);
    if (cs != MSCR_EINVAL) FUZZ_REQUIRE(!(max_field < 0.0));
  }
  const double along = mscr_system_max_field_along(s, p, target);
  FUZZ_REQUIRE(isnan(along) || along >= 0.0);
  mscr_field_limit *l = mscr_field_limit_at(s, p);
  FUZZ_REQUIRE(l != NULL);
  const double frozen = mscr_field_limit_along(l, target);
  FUZZ_REQUIRE((isnan(frozen) && isnan(along)) || frozen == along);
  mscr_field_limit_free(l);
  mscr_system_free(s);
  return 0;
}
