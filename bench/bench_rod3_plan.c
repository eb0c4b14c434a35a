/* Paths planned in the coils' real field: the planar planner's routes, each followed in 3-D with the full Hessian's
 * verdict, in the example eight-coil system at 20 mT (the clamp at (-15, 0, 0) mm, the default design, K = 100, second
 * order). For three moves it prints each route's verdict in the uniform model and in 3-D, the route chosen, how far
 * the uniform model's goal tip is from the 3-D one, and the time.
 *
 *   bench_rod3_plan */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bench.h"
#include "mscr/mscr_clock.h"
#include "mscr/mscr_currents.h"

static double dist3(const double a[3], const double b[3])
{
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

int main(int argc, char **argv)
{
  (void)argv;
  if (argc > 1) {
    fprintf(stderr, "bench_rod3_plan: takes no arguments\n");
    return 2;
  }
  mscr_material m;
  mscr_params p;
  mscr_rod *rod = bench_navigation_rod(100, &m, &p);
  if (!rod) return 1;
  mscr_system *s = bench_example_system("eight_coils", 1, "bench_rod3_plan");
  if (!s) return 1;
  mscr_path_spec ps;
  mscr_path_spec_default(&ps, &m);
  ps.system = s;
  ps.clamp[0] = -0.015;
  /* (psi, alpha) of the start and the goal [deg, rad]. */
  const double moves[3][4] = {{100, 0.3, 60, 1.0}, {170, 0.2, -170, 0.2}, {40, 0.0, 140, 2.0}};
  for (int c = 0; c < 3; c++) {
    const mscr_path_start start = {{0.02, moves[c][0] * M_PI / 180.0, moves[c][1], 0.0}, NAN};
    mscr_path_goal goal;
    memset(&goal, 0, sizeof goal);
    goal.at = (mscr_path_point){0.02, moves[c][2] * M_PI / 180.0, moves[c][3], 0.0};
    mscr_rod3_plan *plan = NULL;
    char why[256] = "";
    const double t0 = mscr_clock_seconds();
    const mscr_status st = mscr_rod3_plan_compute(rod, &start, &goal, MSCR_ROUTE_AUTO, &ps, &p, &plan, why, sizeof why);
    const double t1 = mscr_clock_seconds();
    printf("20 mT from psi %.0f deg, alpha %.1f rad to psi %.0f deg, alpha %.1f rad: %s in %.0f ms\n", moves[c][0],
           moves[c][1], moves[c][2], moves[c][3], st == MSCR_OK ? "safe" : mscr_strerror(st), 1e3 * (t1 - t0));
    if (!plan) continue;
    for (size_t r = 0; r < plan->n_routes; r++) {
      const mscr_rod3_route *rr = &plan->routes[r];
      printf("  %-13s uniform model %-6s 3-D %-6s%s (%zu waypoints followed, %.2f s)\n", mscr_route_name(rr->route),
             rr->planar_safe ? "safe" : "unsafe", rr->safe ? "safe" : "unsafe",
             rr->track.snapped ? ", snaps in 3-D" : "", rr->track.reached, rr->duration);
    }
    printf("  chosen: %s; the uniform model's goal tip is %.3f mm from the 3-D one\n",
           mscr_route_name(plan->routes[plan->chosen].route), 1e3 * dist3(plan->uniform_goal_tip, plan->goal_tip));
    mscr_rod3_plan_free(plan);
  }
  mscr_system_free(s);
  mscr_rod_free(rod);
  return 0;
}
