/* The navigation system as an object: the ideal one, what a loaded one holds, its limits and its workspace. */
#include <math.h>
#include <stdlib.h>

#include "system_private.h"
#include "why.h"

mscr_system *mscr_system_new(void)
{
  mscr_system *s = calloc(1, sizeof *s);
  if (!s) return NULL;
  s->max_field = NAN;
  s->max_power = INFINITY;
  for (size_t k = 0; k < MSCR_SYSTEM_COILS_MAX; k++) {
    s->max_current[k] = INFINITY;
    s->resistance[k] = NAN;
  }
  return s;
}

static void coil_free(mscr_system_coil *c)
{
  for (size_t k = 0; k < c->n_sources; k++) free(c->sources[k].coeff);
  free(c->sources);
  free(c->name);
}

void mscr_system_free(mscr_system *s)
{
  if (!s) return;
  /* A coil being read when the reader refused the file is counted already, and freed here with what it holds. */
  for (size_t k = 0; k < s->n_coils; k++) coil_free(&s->coils[k]);
  for (size_t k = 0; k < s->n_offsets; k++) coil_free(&s->offsets[k]);
  free(s->coils);
  free(s->offsets);
  free(s->name);
  free(s);
}

mscr_system *mscr_system_ideal(double max_field)
{
  if (!mscr_positive(max_field)) return NULL;
  mscr_system *s = mscr_system_new();
  if (!s) return NULL;
  s->ideal = 1;
  s->max_field = max_field;
  for (int i = 0; i < 3; i++) {
    s->workspace_lo[i] = -INFINITY;
    s->workspace_hi[i] = INFINITY;
  }
  return s;
}

int mscr_system_is_ideal(const mscr_system *s) { return s->ideal; }

const char *mscr_system_name(const mscr_system *s) { return s->ideal ? "ideal" : s->name; }

size_t mscr_system_coil_count(const mscr_system *s) { return s->n_coils; }

const char *mscr_system_coil_name(const mscr_system *s, size_t k) { return k < s->n_coils ? s->coils[k].name : NULL; }

double mscr_system_max_current(const mscr_system *s, size_t k) { return k < s->n_coils ? s->max_current[k] : NAN; }

double mscr_system_max_power(const mscr_system *s) { return s->max_power; }

double mscr_system_coil_resistance(const mscr_system *s, size_t k)
{
  return k < s->n_coils && s->has_resistances ? s->resistance[k] : NAN;
}

double mscr_system_ideal_max_field(const mscr_system *s) { return s->max_field; }

void mscr_system_workspace(const mscr_system *s, double lo[3], double hi[3])
{
  for (int i = 0; i < 3; i++) {
    lo[i] = s->workspace_lo[i];
    hi[i] = s->workspace_hi[i];
  }
}

int mscr_system_in_workspace(const mscr_system *s, const double p[3])
{
  if (s->ideal) return 1;
  for (int i = 0; i < 3; i++)
    if (!(p[i] >= s->workspace_lo[i] && p[i] <= s->workspace_hi[i])) return 0;
  return 1;
}

void mscr_system_limits_of(const mscr_system *s, mscr_system_limits *l)
{
  l->n = s->n_coils;
  l->has_power = isfinite(s->max_power);
  l->max_power = s->max_power;
  for (size_t k = 0; k < s->n_coils; k++) {
    l->max_current[k] = s->max_current[k];
    l->resistance[k] = s->resistance[k];
  }
}
