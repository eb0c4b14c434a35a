/* Reach with currents in the example systems: targets made by the 3-D tips of fields at the clamp (20 mT for the
 * eight coils, 15 mT for the three, whose limits leave few directions at 20 mT; spread directions), reached with the
 * advance fixed at 0 and free over 0 to 10 mm, with how often the answer hits and how far the uniform model's own
 * answer lands in the real field.
 *
 *   bench_rod3_reach [count]     (targets per system, default 12) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "mscr/mscr_clock.h"
#include "mscr/mscr_currents.h"
#include "mscr/mscr_rod3.h"
#include "mscr/mscr_space.h"

#define TARGETS_MAX 256

int main(int argc, char **argv)
{
  int count;
  size_t k;
  if (bench_count_and_k(argc, argv, "bench_rod3_reach", "the count of targets", 12, &count, &k) != 0) return 2;
  if (count > TARGETS_MAX) count = TARGETS_MAX;
  mscr_material m;
  mscr_params p;
  mscr_rod *rod = bench_navigation_rod(k, &m, &p);
  if (!rod) return 1;
  const size_t n = rod->n_elements, np = mscr_space_centerline_points(rod);
  mscr_rod3_work *w = mscr_rod3_work_alloc(n);
  mscr_state3 *st = mscr_state3_alloc(n, np);
  static double times[TARGETS_MAX], misses[TARGETS_MAX];
  const char *names[2] = {"three_coils", "eight_coils"};
  printf("Reach with currents, default design K=%zu, second order, the clamp at (-15, 3, 0) mm; targets from 15 mT "
         "(three coils) and 20 mT (eight) at psi 60 to 120 deg, alpha spread:\n",
         k);
  for (int sys = 0; sys < 2; sys++) {
    mscr_system *s = bench_example_system(names[sys], 1, "bench_rod3_reach");
    if (!s) return 1;
    for (int range = 0; range < 2; range++) {
      mscr_rod3_reach_spec spec;
      mscr_rod3_reach_spec_default(&spec, &m);
      spec.system = s;
      spec.clamp[0] = -0.015;
      spec.clamp[1] = 0.003;
      spec.space.advance_max = range ? 0.010 : 0.0;
      mscr_field_limit *limit = mscr_field_limit_at_pose(s, spec.clamp, spec.rotation);
      spec.space.reach.field_limit = limit;
      int reached = 0, made = 0;
      for (int t = 0; t < count; t++) {
        double b[3], currents[MSCR_SYSTEM_COILS_MAX];
        const double psi = (60.0 + 60.0 * (t % 4) / 3.0) * M_PI / 180.0, alpha = 2.0 * M_PI * t / count;
        mscr_space_field_vector(sys == 0 ? 0.015 : 0.02, psi, alpha, b);
        if (mscr_system_currents(s, spec.clamp, b, 0, currents, NULL, NULL, 0) != MSCR_OK) continue;
        mscr_field3_system fs;
        mscr_field3_system_set(&fs, s, spec.clamp, NULL, currents);
        const mscr_field3 f = {mscr_field3_system_eval, &fs};
        if (mscr_rod3_solve(rod, &f, NULL, NULL, &p, w, st, NULL, 0) != MSCR_OK) continue;
        double target[3];
        memcpy(target, st->tip, sizeof target);
        mscr_rod3_reach_result r;
        const double t0 = mscr_clock_seconds();
        const mscr_status status = mscr_rod3_reach(rod, target, &spec, &p, &r, NULL, 0);
        times[made] = mscr_clock_seconds() - t0;
        misses[made] = r.uniform_miss;
        made++;
        reached += status == MSCR_OK;
      }
      if (made == 0) continue;
      qsort(times, (size_t)made, sizeof *times, bench_ascending);
      qsort(misses, (size_t)made, sizeof *misses, bench_ascending);
      printf("  %-12s advance %-9s median %7.2f ms  p90 %7.2f ms  max %7.2f ms  (%d of %d reached; the uniform "
             "answer misses by %.3f mm median, %.3f max)\n",
             names[sys], range ? "0-10 mm" : "0", 1e3 * times[made / 2], 1e3 * times[(9 * made) / 10],
             1e3 * times[made - 1], reached, made, 1e3 * misses[made / 2], 1e3 * misses[made - 1]);
      mscr_field_limit_free(limit);
    }
    mscr_system_free(s);
  }
  mscr_state3_free(st);
  mscr_rod3_work_free(w);
  mscr_rod_free(rod);
  return 0;
}
