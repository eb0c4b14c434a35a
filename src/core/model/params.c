#include <math.h>
#include <string.h>

#include "mscr/mscr_params.h"
#include "why.h"

void mscr_params_default(mscr_params *p)
{
  p->elements = 100;
  p->scheme = MSCR_SCHEME_PAPER;
  p->rigid_modulus_ratio = 0.0;
  p->newton_tol = 1e-12;
  p->position_tol = 1e-13;
  p->newton_max_iter = 12;
  p->step_initial = 4e-3;
  p->step_min = 1e-10;
  p->step_max = 20e-3;
  p->angle_step_max = 0.25;
  p->continuation_max_steps = 10000;
  p->max_field = MSCR_MAX_FIELD_DEFAULT;
  p->check_out_of_plane = 1;
}

mscr_status mscr_params_check(const mscr_params *p, char *why, size_t why_size)
{
  if (!p) return mscr_why(MSCR_EINVAL, why, why_size, "no solver parameters given");
  if (p->elements == 0) return mscr_why(MSCR_EINVAL, why, why_size, "elements must be at least 1");
  if (!mscr_scheme_name(p->scheme))
    return mscr_why(MSCR_EINVAL, why, why_size, "scheme must be paper or second-order (got %d)", (int)p->scheme);
  if (!isfinite(p->rigid_modulus_ratio) || p->rigid_modulus_ratio < 0.0)
    return mscr_why(MSCR_EINVAL, why, why_size, "rigid_modulus_ratio must be 0 (exact) or positive (got %g)",
                    p->rigid_modulus_ratio);
  if (!mscr_positive(p->newton_tol)) return mscr_why(MSCR_EINVAL, why, why_size, "newton_tol must be positive");
  if (!mscr_positive(p->position_tol)) return mscr_why(MSCR_EINVAL, why, why_size, "position_tol must be positive");
  if (p->newton_max_iter == 0) return mscr_why(MSCR_EINVAL, why, why_size, "newton_max_iter must be at least 1");
  if (!mscr_positive(p->step_min) || !mscr_positive(p->step_initial) || !mscr_positive(p->step_max) ||
      p->step_min > p->step_initial || p->step_initial > p->step_max)
    return mscr_why(MSCR_EINVAL, why, why_size, "continuation steps must satisfy 0 < step_min <= step_initial <= "
                                                "step_max (got %g, %g, %g T)",
                    p->step_min, p->step_initial, p->step_max);
  if (!mscr_positive(p->angle_step_max)) return mscr_why(MSCR_EINVAL, why, why_size, "angle_step_max must be positive");
  if (p->continuation_max_steps == 0)
    return mscr_why(MSCR_EINVAL, why, why_size, "continuation_max_steps must be at least 1");
  const mscr_status st = mscr_check_positive(p->max_field, "max_field", "T", why, why_size);
  if (st != MSCR_OK) return st;
  if (p->check_out_of_plane != 0 && p->check_out_of_plane != 1)
    return mscr_why(MSCR_EINVAL, why, why_size, "check_out_of_plane must be 0 or 1 (got %d)", p->check_out_of_plane);
  return MSCR_OK;
}

const char *mscr_scheme_name(mscr_scheme scheme)
{
  switch (scheme) {
  case MSCR_SCHEME_PAPER: return "paper";
  case MSCR_SCHEME_SECOND_ORDER: return "second-order";
  }
  return NULL;
}

mscr_status mscr_scheme_parse(const char *text, size_t n, mscr_scheme *scheme, char *why, size_t why_size)
{
  static const mscr_scheme all[] = {MSCR_SCHEME_PAPER, MSCR_SCHEME_SECOND_ORDER};
  if (!text || !scheme) return mscr_why(MSCR_EINVAL, why, why_size, "no scheme given");
  for (size_t i = 0; i < sizeof all / sizeof all[0]; i++) {
    const char *name = mscr_scheme_name(all[i]);
    if (strlen(name) == n && strncmp(name, text, n) == 0) {
      *scheme = all[i];
      return MSCR_OK;
    }
  }
  return mscr_why(MSCR_EINVAL, why, why_size, "scheme '%.*s' is not one of paper, second-order",
                  (int)(n > 40 ? 40 : n), text);
}
