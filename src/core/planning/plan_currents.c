/* Planning a path in the coils' real field: the planar planner's routes, each followed in 3-D, chosen by the 3-D
 * verdicts. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_currents.h"
#include "why.h"

void mscr_rod3_plan_free(mscr_rod3_plan *plan)
{
  if (!plan) return;
  mscr_path_plan_free(plan->plan);
  free(plan->tips);
  free(plan);
}

static double dist3(const double a[3], const double b[3])
{
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/* How far a route got: the waypoints reached, then (safe and arrived first) the shorter. 1 when a beats b. */
static int better(const mscr_rod3_route *a, const mscr_rod3_route *b)
{
  if (a->safe != b->safe) return a->safe > b->safe;
  if (a->safe) return a->duration < b->duration;
  return a->track.reached > b->track.reached;
}

/* Follow one planned route in 3-D: its verdicts into r, its tips into tips (3 per waypoint). */
static mscr_status follow(const mscr_rod *rod, const mscr_path_plan *plan, const mscr_path_spec *s,
                          const mscr_params *p, mscr_rod3_work *w, mscr_state3 *state, mscr_state3 *spare,
                          mscr_state3 *goal, double *tips, mscr_rod3_route *r, double goal_tip[3], char *why,
                          size_t why_size)
{
  const mscr_path_track *t = plan->track;
  const size_t n = t->n_waypoints, coils = t->n_coils;
  for (size_t i = 0; i < 3 * n; i++)
    tips[i] = NAN;
  mscr_field3_system at;
  mscr_field3_system_set(&at, s->system, s->clamp, s->clamp_rotation, NULL);
  /* One solve per leg between the planner's waypoints: they are at most tip_step apart. */
  mscr_status st = mscr_rod3_follow_track(rod, &at, t->currents, n, 1.0, s->resolution, p, w, state, spare, tips,
                                          &r->track, why, why_size);
  if (st != MSCR_OK && st != MSCR_EUNSAFE) return st;
  r->safe = 0;
  r->arrived = 0;
  r->snap_time = NAN;
  if (r->track.snapped) {
    const size_t k = r->track.snap_leg;
    const double f = r->track.snap_fraction;
    if (k == 0) {
      r->snap_time = t->waypoints[0].time;
      for (int a = 0; a < 3; a++)
        r->snap_field[a] = f * t->waypoints[0].field_vector[a];
    } else {
      const mscr_path_waypoint *a0 = &t->waypoints[k - 1], *a1 = &t->waypoints[k < n ? k : n - 1];
      r->snap_time = a0->time + f * (a1->time - a0->time);
      for (int a = 0; a < 3; a++)
        r->snap_field[a] = a0->field_vector[a] + f * (a1->field_vector[a] - a0->field_vector[a]);
    }
  }
  if (st == MSCR_OK && t->snap.kind != MSCR_SNAP_NONE && n > 0) {
    /* The uniform model's track ends before its snap: on in 3-D along the route's last direction, through the
     * uniform snap's field and a tenth of the field's size beyond it (near the snap the 3-D verdict, like the planar
     * one, is decided by a nearly neutral mode), to see where the 3-D rod snaps. The leg is numbered n. */
    const double *last = t->waypoints[n - 1].field_vector, *at_snap = t->snap.field_vector;
    double b[3], bs[3], beyond[MSCR_SYSTEM_COILS_MAX], dir[3], dn = 0.0, size = 0.0;
    for (int a = 0; a < 3; a++) {
      dir[a] = at_snap[a] - last[a];
      dn += dir[a] * dir[a];
      size += at_snap[a] * at_snap[a];
    }
    dn = sqrt(dn);
    size = sqrt(size);
    for (int a = 0; a < 3; a++)
      b[a] = at_snap[a] + (dn > 0.0 ? 0.1 * size * dir[a] / dn : 0.0);
    const double *rt = s->clamp_rotation;
    for (int a = 0; a < 3; a++)
      bs[a] = rt[3 * a] * b[0] + rt[3 * a + 1] * b[1] + rt[3 * a + 2] * b[2];
    if (mscr_system_currents(s->system, s->clamp, bs, 0, beyond, NULL, NULL, 0) == MSCR_OK) {
      mscr_field3_system from;
      mscr_field3_system_set(&from, s->system, s->clamp, s->clamp_rotation, t->currents + (n - 1) * coils);
      mscr_rod3_follow_result leg;
      const mscr_status sl =
          mscr_rod3_follow(rod, &from, beyond, 0.25, s->resolution, p, w, state, spare, &leg, NULL, 0);
      r->track.solves += leg.solves;
      if (sl == MSCR_EUNSAFE) {
        r->track.snapped = 1;
        r->track.fold = leg.fold;
        r->track.snap_leg = n;
        r->track.snap_fraction = leg.snap_fraction;
        for (size_t c = 0; c < coils; c++)
          r->track.snap_currents[c] = (1.0 - leg.snap_fraction) * from.currents[c] + leg.snap_fraction * beyond[c];
        /* At the rate from the last waypoint to the uniform snap. */
        const double to_snap = t->snap.time - t->waypoints[n - 1].time;
        r->snap_time =
            t->waypoints[n - 1].time + leg.snap_fraction * (dn > 0.0 ? to_snap * (dn + 0.1 * size) / dn : to_snap);
        for (int a = 0; a < 3; a++)
          r->snap_field[a] = last[a] + leg.snap_fraction * (b[a] - last[a]);
      } else if (sl == MSCR_EFIELD) {
        return mscr_why(sl, why, why_size, "the field is not defined on the rod past the uniform model's snap");
      }
    }
  }
  if (st == MSCR_OK && t->snap.kind == MSCR_SNAP_NONE && r->track.reached == n) {
    /* The goal's intended equilibrium in 3-D: the ramp of the last waypoint's currents. */
    mscr_field3_system gf;
    mscr_field3_system_set(&gf, s->system, s->clamp, s->clamp_rotation, t->currents + (n - 1) * coils);
    const mscr_field3 f = {mscr_field3_system_eval, &gf};
    mscr_params q = *p;
    q.check_out_of_plane = 0;
    if (mscr_rod3_solve(rod, &f, NULL, NULL, &q, w, goal, NULL, 0) == MSCR_OK) {
      memcpy(goal_tip, goal->tip, 3 * sizeof *goal_tip);
      r->arrived = dist3(goal->tip, state->tip) <= s->arrival_tol;
      r->safe = r->arrived;
    }
  }
  return MSCR_OK;
}

mscr_status mscr_rod3_plan_compute(const mscr_rod *rod, const mscr_path_start *start, const mscr_path_goal *goal,
                                   mscr_route route, const mscr_path_spec *s, const mscr_params *p,
                                   mscr_rod3_plan **out, char *why, size_t why_size)
{
  if (!out) return mscr_why(MSCR_EINVAL, why, why_size, "missing argument");
  *out = NULL;
  if (!rod || !start || !goal || !s || !p) return mscr_why(MSCR_EINVAL, why, why_size, "missing argument");
  if (!s->system || mscr_system_is_ideal(s->system))
    return mscr_why(MSCR_EINVAL, why, why_size, "a plan in the coils' field needs a system of coils");
  if (rod->n_shaft > 0 || rod->offset > 0.0)
    return mscr_why(MSCR_EINVAL, why, why_size, "the rod must be the design's plain rod");
  const double advance = start->at.advance;
  if ((!goal->by_target && goal->at.advance != advance) ||
      (goal->by_target && (goal->advance_min != advance || goal->advance_max != advance)))
    return mscr_why(MSCR_EINVAL, why, why_size,
                    "a plan in the coils' field is followed at one advance, the start's (%g m): the 3-D follow does "
                    "not move the shaft",
                    advance);
  /* A target: the 3-D reach with currents gives the goal's field (its ramp state lands on the target in the real
   * field), and the plan goes to that field. */
  mscr_path_goal to = *goal;
  double reach_distance = 0.0;
  if (goal->by_target) {
    mscr_rod3_reach_spec rs;
    mscr_material material; /* for the spec's defaults only: its shaft is the path's */
    mscr_material_default(&material);
    mscr_rod3_reach_spec_default(&rs, &material);
    rs.system = s->system;
    memcpy(rs.clamp, s->clamp, sizeof rs.clamp);
    memcpy(rs.rotation, s->clamp_rotation, sizeof rs.rotation);
    rs.space.shaft = s->shaft;
    rs.space.advance_min = rs.space.advance_max = advance;
    rs.space.reach.tolerance = fmin(rs.space.reach.tolerance, s->arrival_tol);
    mscr_field_limit *limit = mscr_field_limit_at_pose(s->system, s->clamp, s->clamp_rotation);
    if (!limit) return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
    rs.space.reach.field_limit = limit;
    mscr_rod3_reach_result rr;
    const mscr_status st = mscr_rod3_reach(rod, goal->target, &rs, p, &rr, why, why_size);
    mscr_field_limit_free(limit);
    if (st != MSCR_OK) return st;
    double strength, psi, alpha;
    mscr_space_field_of_vector(rr.field_vector, &strength, &psi, &alpha);
    memset(&to, 0, sizeof to);
    to.at = (mscr_path_point){strength, psi, alpha, advance};
    reach_distance = rr.distance;
  }
  mscr_rod *adv = NULL;
  {
    const mscr_status st = mscr_rod_advance(rod, &s->shaft, advance, &adv, why, why_size);
    if (st != MSCR_OK) return st;
  }
  mscr_route first = route, last = route;
  if (route == MSCR_ROUTE_AUTO) {
    first = MSCR_ROUTE_DIRECT;
    last = (mscr_route)(MSCR_ROUTE_COUNT - 1);
  }
  const size_t n = adv->n_elements, np = mscr_space_centerline_points(adv);
  mscr_rod3_plan *best = calloc(1, sizeof *best);
  mscr_rod3_work *w = mscr_rod3_work_alloc(n);
  mscr_state3 *state = mscr_state3_alloc(n, np), *spare = mscr_state3_alloc(n, np), *gs = mscr_state3_alloc(n, np);
  mscr_status result = MSCR_OK, first_refusal = MSCR_OK;
  char refusal[256] = "";
  if (!best || !w || !state || !spare || !gs) {
    result = mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
    goto done;
  }
  best->chosen = (size_t)-1;
  for (int r = (int)first; r <= (int)last; r++) {
    mscr_path_plan *plan = NULL;
    char pwhy[256] = "";
    const mscr_status ps = mscr_path_plan_compute(rod, start, &to, (mscr_route)r, s, p, &plan, pwhy, sizeof pwhy);
    if (ps != MSCR_OK && ps != MSCR_EUNSAFE) {
      if (first_refusal == MSCR_OK) {
        first_refusal = ps;
        snprintf(refusal, sizeof refusal, "%s", pwhy);
      }
      mscr_path_plan_free(plan);
      if (ps == MSCR_EINVAL || ps == MSCR_ENOMEM) break;
      continue;
    }
    mscr_rod3_route *rr = &best->routes[best->n_routes];
    memset(rr, 0, sizeof *rr);
    rr->route = (mscr_route)r;
    rr->planar_safe = plan->safe;
    rr->duration = plan->track->duration;
    double *tips = malloc(3 * (plan->track->n_waypoints ? plan->track->n_waypoints : 1) * sizeof *tips);
    double goal_tip[3] = {NAN, NAN, NAN};
    if (!tips) {
      mscr_path_plan_free(plan);
      result = mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
      goto done;
    }
    const mscr_status fs = follow(adv, plan, s, p, w, state, spare, gs, tips, rr, goal_tip, pwhy, sizeof pwhy);
    if (fs != MSCR_OK) {
      free(tips);
      mscr_path_plan_free(plan);
      result = mscr_why(fs, why, why_size, "%s", pwhy);
      goto done;
    }
    const size_t k = best->n_routes++;
    if (best->chosen == (size_t)-1 || better(rr, &best->routes[best->chosen])) {
      mscr_path_plan_free(best->plan);
      free(best->tips);
      best->plan = plan;
      best->tips = tips;
      best->chosen = k;
      best->safe = rr->safe;
      best->arrived = rr->arrived;
      memcpy(best->end_tip, state->tip, sizeof best->end_tip);
      memcpy(best->goal_tip, goal_tip, sizeof best->goal_tip);
      memcpy(best->uniform_goal_tip, plan->goal_tip, sizeof best->uniform_goal_tip);
    } else {
      free(tips);
      mscr_path_plan_free(plan);
    }
  }
  if (best->n_routes == 0) {
    result = first_refusal != MSCR_OK ? mscr_why(first_refusal, why, why_size, "%s", refusal)
                                      : mscr_why(MSCR_EINVAL, why, why_size, "no route could be planned");
    goto done;
  }
  result = best->safe ? MSCR_OK
                      : mscr_why(MSCR_EUNSAFE, why, why_size,
                                 "no route stays stable in the coils' field and arrives at the goal's equilibrium");
  best->reach_distance = reach_distance;
  *out = best;
  best = NULL;
done:
  mscr_rod_free(adv);
  mscr_rod3_plan_free(best);
  mscr_state3_free(gs);
  mscr_state3_free(spare);
  mscr_state3_free(state);
  mscr_rod3_work_free(w);
  return result;
}
