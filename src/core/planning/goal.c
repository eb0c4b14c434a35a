/* A goal: the one rule that sends a target to the planar reach (with its workspace map) or to the reach in space. */
#include <math.h>
#include <string.h>

#include "mscr/mscr_goal.h"
#include "mscr/mscr_shape.h"
#include "why.h"

void mscr_goal_spec_default(mscr_goal_spec *s, const mscr_material *m)
{
  mscr_space_reach_spec_default(&s->space, m);
  s->map = NULL;
  s->map_advance = 0.0;
}

mscr_status mscr_goal_spec_check(const mscr_goal_spec *s, const mscr_params *p, char *why, size_t why_size)
{
  if (!s || !p) return mscr_why(MSCR_EINVAL, why, why_size, "a NULL goal spec or parameters");
  if (!isfinite(s->map_advance) || s->map_advance < 0.0)
    return mscr_why(MSCR_EINVAL, why, why_size, "map_advance must be finite and >= 0 (got %g m)", s->map_advance);
  /* The whole space spec, planar goals too: a goal must not be taken or refused by where its target lies. */
  return mscr_space_reach_spec_check(&s->space, p, why, why_size);
}

int mscr_goal_is_planar(const double target[3], const mscr_goal_spec *s)
{
  const mscr_space_reach_spec *sp = &s->space;
  return target[2] == 0.0 && sp->press_force == 0.0 && sp->advance_min == sp->advance_max &&
         sp->advance_min == s->map_advance;
}

/* The planar reach at map_advance, seeded by the map when there is a live one; its answer as an answer in space. */
static mscr_status reach_planar(mscr_catheter *c, const double target[3], const mscr_goal_spec *s,
                                const mscr_params *p, mscr_goal_result *out, char *why, size_t why_size)
{
  mscr_status st = mscr_catheter_set_advance(c, s->map_advance, why, why_size);
  if (st != MSCR_OK) return st;
  const mscr_workspace_map *map = s->map && !s->map->inert ? s->map : NULL;
  mscr_reach_result r;
  st = mscr_reach_with_map(c->rod, map, target[0], target[1], &s->space.reach, p, c->scratch, &r, c->free_state);
  if (st != MSCR_OK && st != MSCR_EUNREACHABLE && st != MSCR_ECURRENT)
    return mscr_why(st, why, why_size, "the planar reach of (%g, %g) m failed: %s", target[0], target[1],
                    mscr_strerror(st));
  mscr_space_reach_result *a = &out->reach;
  a->reachable = st == MSCR_OK;
  a->pressable = 0;
  a->field = r.field;
  a->field_angle = r.field_angle;
  a->azimuth = 0.0;
  mscr_space_field_vector(r.field, r.field_angle, 0.0, a->field_vector);
  a->advance = s->map_advance;
  a->tip[0] = r.tip_x;
  a->tip[1] = r.tip_y;
  a->tip[2] = 0.0;
  a->tip_angle = r.tip_angle;
  a->distance = r.distance;
  a->press_field = 0.0;
  a->press_force = 0.0;
  a->reaches = 1;
  out->planar = 1;
  out->guess = r.guess;
  return st;
}

/* The reach in space on the kit (mscr_space_reach_on_kit: no rod, scratch or state allocated); on success the kit moves to the answer's advance and its free state is
 * the answer's, a fresh ramp at its field in its bending plane. */
static mscr_status reach_space(mscr_catheter *c, const double target[3], const mscr_goal_spec *s,
                               const mscr_params *p, mscr_goal_result *out, char *why, size_t why_size)
{
  /* Refused before the search rather than after it, when the kit could not take the answer's advance. */
  if (s->space.advance_max > c->advance_max_)
    return mscr_why(MSCR_EINVAL, why, why_size, "the advance range ends at %g m, beyond the kit's longest advance %g m",
                    s->space.advance_max, c->advance_max_);
  out->planar = 0;
  out->guess = MSCR_REACH_GUESS_BUILTIN;
  mscr_status st = mscr_space_reach_on_kit(c, target, &s->space, p, &out->reach, why, why_size);
  if (st != MSCR_OK) return st;
  const mscr_space_reach_result *a = &out->reach;
  mscr_status sst = mscr_catheter_set_advance(c, a->advance, why, why_size);
  if (sst != MSCR_OK) return sst;
  sst = mscr_shape_solve(c->rod, a->field, a->field_angle, p, c->scratch, c->free_state);
  if (sst != MSCR_OK)
    return mscr_why(sst, why, why_size, "the answer's shape at %g T, %g rad, advance %g m could not be solved: %s",
                    a->field, a->field_angle, a->advance, mscr_strerror(sst));
  return MSCR_OK;
}

mscr_status mscr_goal_reach(mscr_catheter *c, const double target[3], const mscr_goal_spec *s, const mscr_params *p,
                            mscr_goal_result *out, char *why, size_t why_size)
{
  if (!c || !target || !s || !p || !out) return mscr_why(MSCR_EINVAL, why, why_size, "a NULL argument");
  memset(out, 0, sizeof *out);
  if (why && why_size > 0) why[0] = '\0';
  if (!isfinite(target[0]) || !isfinite(target[1]) || !isfinite(target[2]))
    return mscr_why(MSCR_EINVAL, why, why_size, "the target must be finite (got %g, %g, %g m)", target[0], target[1],
                    target[2]);
  const mscr_status st = mscr_goal_spec_check(s, p, why, why_size);
  if (st != MSCR_OK) return st;
  const mscr_shaft *a = &s->space.shaft, *b = &c->shaft_;
  if (!mscr_shaft_equal(a, b))
    return mscr_why(MSCR_EINVAL, why, why_size,
                    "the goal's shaft (G %g Pa, D %g m%s) is not the kit's (G %g Pa, D %g m%s)", a->shear_modulus,
                    a->diameter, a->rigid ? ", rigid" : "", b->shear_modulus, b->diameter, b->rigid ? ", rigid" : "");
  return mscr_goal_is_planar(target, s) ? reach_planar(c, target, s, p, out, why, why_size)
                                        : reach_space(c, target, s, p, out, why, why_size);
}

const char *mscr_reach_guess_name(mscr_reach_guess g)
{
  switch (g) {
  case MSCR_REACH_GUESS_BUILTIN:
    return "built-in";
  case MSCR_REACH_GUESS_SEEDS:
    return "seeds";
  case MSCR_REACH_GUESS_MAP:
    return "map";
  case MSCR_REACH_GUESS_MAP_RETRIED:
    return "map, then built-in";
  }
  return "unknown";
}
