/* The workspace and force map of the default design (the paper's optimum) at 1 mT x 1 deg over 0..80 mT: wall and
 * CPU time with 1 and 2 threads (target <= 2 s), repeated to see through the load of a shared machine, and the map's
 * figures (areas, outline sizes, solver counts), which must not depend on the thread count. Then how soon a map
 * cancelled from another thread returns (target well under 0.2 s, the node's shutdown budget).
 * Usage: bench_workspace [repeats [field_step_mT [angle_step_deg]]]. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <gsl/gsl_errno.h>

#include "mscr/mscr_clock.h"
#include "mscr/mscr_design.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_workspace_map.h"

#define BENCH_REPEATS_DEFAULT 3
#define BENCH_TARGET_S 2.0
#define M2_TO_MM2 1e6
#define BENCH_CANCEL_TARGET_S 0.2

typedef struct {
  const mscr_rod *rod;
  const mscr_workspace_map_spec *spec;
  const mscr_params *p;
  mscr_status status;
  double returned; /* [s] mscr_clock_seconds() when the call came back */
} cancel_run;

static void *compute_until_cancelled(void *arg)
{
  cancel_run *r = arg;
  mscr_workspace_map *map = NULL;
  r->status = mscr_workspace_map_compute(r->rod, r->spec, r->p, &map, NULL, 0);
  r->returned = mscr_clock_seconds();
  mscr_workspace_map_free(map);
  return NULL;
}

/* The latency of a cancellation: a fine map (0.25 mT x 0.25 deg, about ten seconds) is started in a thread and its
 * flag raised after each delay; the time from the flag to the call's return. 0 when every run came back cancelled. */
static int bench_cancel(const mscr_rod *rod, const mscr_params *p)
{
  static const double delays_s[] = {0.0, 0.01, 0.05, 0.2, 0.5, 1.0, 2.0};
  printf("cancel: 0.25 mT x 0.25 deg map, flag raised after the delay; latency from the flag to the return\n");
  printf("threads  delay_s  latency_ms  status\n");
  double worst = 0.0;
  int status = 0;
  for (unsigned threads = 1; threads <= 2; threads++)
    for (size_t i = 0; i < sizeof delays_s / sizeof delays_s[0]; i++) {
      volatile int flag = 0;
      mscr_workspace_map_spec s;
      mscr_workspace_map_spec_default(&s);
      s.field_step = 0.25e-3;
      s.angle_step = 0.25 * M_PI / 180.0;
      s.threads = threads;
      s.cancel = &flag;
      cancel_run r = {.rod = rod, .spec = &s, .p = p, .status = MSCR_OK, .returned = 0.0};
      pthread_t t;
      if (pthread_create(&t, NULL, compute_until_cancelled, &r) != 0) return 1;
      const struct timespec delay = {(time_t)delays_s[i], (long)(1e9 * fmod(delays_s[i], 1.0))};
      nanosleep(&delay, NULL);
      const double raised = mscr_clock_seconds();
      __atomic_store_n(&flag, 1, __ATOMIC_RELEASE);
      pthread_join(t, NULL);
      const double latency = r.returned - raised;
      printf("%7u  %7.2f  %10.2f  %s\n", threads, delays_s[i], 1e3 * latency, mscr_strerror(r.status));
      if (r.status != MSCR_ECANCELED) status = 1;
      if (latency > worst) worst = latency;
    }
  printf("worst cancel latency: %.1f ms (target < %.0f ms)\n", 1e3 * worst, 1e3 * BENCH_CANCEL_TARGET_S);
  return status;
}

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  const long repeats = argc > 1 ? strtol(argv[1], NULL, 10) : BENCH_REPEATS_DEFAULT;
  const double field_step_mT = argc > 2 ? strtod(argv[2], NULL) : 1.0;
  const double angle_step_deg = argc > 3 ? strtod(argv[3], NULL) : 1.0;
  if (repeats < 1 || !(field_step_mT > 0.0) || !(angle_step_deg > 0.0)) {
    fprintf(stderr, "usage: bench_workspace [repeats >= 1 [field_step_mT > 0 [angle_step_deg > 0]]]\n");
    return 2;
  }
  mscr_material m;
  mscr_params p;
  mscr_material_default(&m);
  mscr_params_default(&p);
  mscr_rod *rod = NULL;
  char why[256];
  if (mscr_rod_from_design(&m, mscr_design_default_phi, MSCR_DESIGN_DEFAULT_VOXELS, &p, &rod, why, sizeof why) != MSCR_OK) {
    fprintf(stderr, "bench_workspace: %s\n", why);
    return 1;
  }
  mscr_workspace_map_spec s;
  mscr_workspace_map_spec_default(&s);
  s.field_step = field_step_mT * 1e-3;
  s.angle_step = angle_step_deg * M_PI / 180.0;

  printf("design [0.2,0,1,1,1,0,1,0,1,1], %g mT x %g deg over 0..%g mT, force_min %g N, raster %zu\n", field_step_mT,
         angle_step_deg, s.max_field * 1e3, s.force_min, s.raster_size);
  printf("threads  repeat  wall_s  cpu_s  samples  reach_mm2  force_mm2  outlines  vertices  snaps  folds  singular  "
         "failures  refined  retraced\n");
  int status = 0;
  double best[3] = {INFINITY, INFINITY, INFINITY};
  double area[3] = {0.0, 0.0, 0.0};
  for (unsigned threads = 1; threads <= 2; threads++) {
    s.threads = threads;
    for (long r = 0; r < repeats; r++) {
      mscr_workspace_map *map = NULL;
      const double t0 = mscr_clock_seconds();
      const clock_t c0 = clock();
      const mscr_status st = mscr_workspace_map_compute(rod, &s, &p, &map, why, sizeof why);
      const double dt = mscr_clock_seconds() - t0;
      /* CPU time of all threads: on a loaded machine the wall time says little, this says what the map costs. */
      const double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
      if (st != MSCR_OK) {
        fprintf(stderr, "bench_workspace: %s\n", why);
        status = 1;
        break;
      }
      if (dt < best[threads]) best[threads] = dt;
      area[threads] = map->reachable_area;
      printf("%7u  %6ld  %6.3f  %5.2f  %7zu  %9.2f  %9.2f  %3zu + %-2zu  %8zu  %5zu  %5zu  %8zu  %8zu  %7zu  %8zu\n",
             threads, r + 1, dt, cpu, map->n_fields * map->n_angles, map->reachable_area * M2_TO_MM2,
             map->force_capable_area * M2_TO_MM2, map->n_reachable, map->n_force_capable,
             map->boundary.n_points, map->snaps, map->force_folds,
             map->force_singular, map->force_failures + map->step1_failures, map->refinement_points,
             map->columns_retraced);
      mscr_workspace_map_free(map);
    }
  }
  if (status == 0) {
    printf("best wall time: %.3f s with 1 thread, %.3f s with 2 threads (target %.1f s)%s\n", best[1], best[2],
           BENCH_TARGET_S, area[1] == area[2] ? "; 1 and 2 threads give the same map" : "; THE MAPS DIFFER");
    if (area[1] != area[2]) status = 1;
  }
  if (status == 0) status = bench_cancel(rod, &p);
  mscr_rod_free(rod);
  return status;
}
