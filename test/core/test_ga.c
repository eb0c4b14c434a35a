/* The genetic algorithm: its parameters and error paths, the machinery on toy fitness functions with a known optimum,
 * the stop rules, the cache of designs, reproducibility across thread counts, and a full run of the paper's settings
 * on the real design score. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "mscr/mscr_ga.h"
#include "mscr_test.h"

/* ----------------------------------------------------------------------------------------------------------------
 * Toy fitness functions
 * ---------------------------------------------------------------------------------------------------------------- */

/* The number of voxels equal to a target design: the optimum is the target, with fitness n_voxels. */
static const unsigned char toy_target[10] = {2, 0, 5, 5, 5, 0, 5, 0, 5, 5};

static mscr_status match_fitness(const double *phi, const unsigned char *index, size_t n, void *thread_state,
                                 void *user, double *fitness)
{
  (void)phi;
  (void)thread_state;
  (void)user;
  double f = 0.0;
  for (size_t i = 0; i < n; ++i)
    f += index[i] == toy_target[i];
  *fitness = f;
  return MSCR_OK;
}

/* A smooth fitness with non-integer values (so that bit-for-bit comparisons mean something): the optimum is at
 * phi = 0.3 in every voxel, with fitness n. Counts its calls when user is not NULL (single-threaded use only). */
static mscr_status smooth_fitness(const double *phi, const unsigned char *index, size_t n, void *thread_state,
                                  void *user, double *fitness)
{
  (void)index;
  (void)thread_state;
  double f = 0.0;
  for (size_t i = 0; i < n; ++i)
    f += exp(-(phi[i] - 0.3) * (phi[i] - 0.3) * (double)(i + 1));
  *fitness = f;
  if (user) ++*(size_t *)user;
  return MSCR_OK;
}

static mscr_status constant_fitness(const double *phi, const unsigned char *index, size_t n, void *thread_state,
                                    void *user, double *fitness)
{
  (void)phi;
  (void)index;
  (void)n;
  (void)thread_state;
  (void)user;
  *fitness = 1.0;
  return MSCR_OK;
}

/* Fails (as a solver would) for designs whose first voxel is the last allowed value. */
static mscr_status failing_fitness(const double *phi, const unsigned char *index, size_t n, void *thread_state,
                                   void *user, double *fitness)
{
  if (index[0] == 5) return MSCR_EMAXITER;
  return match_fitness(phi, index, n, thread_state, user, fitness);
}

static mscr_status nomem_fitness(const double *phi, const unsigned char *index, size_t n, void *thread_state,
                                 void *user, double *fitness)
{
  (void)phi;
  (void)index;
  (void)n;
  (void)thread_state;
  (void)user;
  (void)fitness;
  return MSCR_ENOMEM;
}

/* Thread scratch: checks that each thread gets its own, by writing into it. */
static void *toy_thread_alloc(void *user)
{
  (void)user;
  return calloc(1, sizeof(double));
}

static void toy_thread_free(void *state, void *user)
{
  (void)user;
  free(state);
}

static mscr_status scratch_fitness(const double *phi, const unsigned char *index, size_t n, void *thread_state,
                                   void *user, double *fitness)
{
  double *scratch = thread_state;
  *scratch = 0.0;
  for (size_t i = 0; i < n; ++i)
    *scratch += phi[i];
  return smooth_fitness(phi, index, n, NULL, user, fitness) == MSCR_OK && *scratch >= 0.0 ? MSCR_OK : MSCR_EINVAL;
}

static int stop_at_three(const mscr_ga_progress *progress, void *user)
{
  (void)user;
  return progress->generation >= 3;
}

/* ---------------------------------------------------------------------------------------------------------------- */

static void test_defaults_and_errors(void)
{
  mscr_ga_params p;
  mscr_ga_params_default(&p);
  CHECK_MSG(p.population == 100 && p.n_voxels == 10 && p.elites == 5 && p.crossover == 85 && p.mutants == 10,
            "paper's population split");
  CHECK_MSG(p.n_allowed == 6 && p.allowed[0] == 0.0 && p.allowed[1] == 0.1 && p.allowed[4] == 0.4 &&
                p.allowed[5] == 1.0,
            "paper's allowed set");
  CHECK_MSG(p.tolerance == 1e-3 && p.stall_generations == 50, "paper's tolerance and the stall rule");
  char why[256];
  CHECK_MSG(mscr_ga_params_check(&p, why, sizeof why) == MSCR_OK, "defaults are valid: %s", why);

  struct {
    const char *what;
    void (*edit)(mscr_ga_params *);
    const char *message;
  } cases[] = {
      {"population 1", NULL, "population must be at least 2"},
      {"elites > population", NULL, "exceed the population"},
      {"fractions do not add up", NULL, "must equal the population"},
      {"empty allowed set", NULL, "empty"},
      {"duplicate allowed value", NULL, "twice"},
      {"NaN allowed value", NULL, "finite"},
      {"crossover_swap > 1", NULL, "crossover_swap"},
      {"mutation_rate < 0", NULL, "mutation_rate"},
      {"negative tolerance", NULL, "tolerance"},
      {"no generations", NULL, "generations_max"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    mscr_ga_params q = p;
    switch (k) {
    case 0:
      q.population = 1;
      q.elites = 0;
      q.crossover = 1;
      q.mutants = 0;
      break;
    case 1:
      q.elites = 101;
      break;
    case 2:
      q.crossover = 84;
      break;
    case 3:
      q.n_allowed = 0;
      break;
    case 4:
      q.allowed[3] = 0.1;
      break;
    case 5:
      q.allowed[2] = NAN;
      break;
    case 6:
      q.crossover_swap = 1.5;
      break;
    case 7:
      q.mutation_rate = -0.1;
      break;
    case 8:
      q.tolerance = -1.0;
      break;
    case 9:
      q.generations_max = 0;
      break;
    }
    why[0] = '\0';
    mscr_status st = mscr_ga_params_check(&q, why, sizeof why);
    CHECK_MSG(st == MSCR_EINVAL, "%s: status %d", cases[k].what, (int)st);
    CHECK_MSG(strstr(why, cases[k].message) != NULL, "%s: message '%s' lacks '%s'", cases[k].what, why,
              cases[k].message);
  }

  mscr_ga_result *r = mscr_ga_result_alloc(10, p.generations_max);
  mscr_ga_problem none = {NULL, NULL, NULL, NULL};
  CHECK_MSG(mscr_ga_run(&p, &none, NULL, NULL, r, why, sizeof why) == MSCR_EINVAL, "missing fitness refused");
  mscr_ga_result *small = mscr_ga_result_alloc(9, p.generations_max);
  mscr_ga_problem toy = {match_fitness, NULL, NULL, NULL};
  CHECK_MSG(mscr_ga_run(&p, &toy, NULL, NULL, small, why, sizeof why) == MSCR_EINVAL, "wrong result size refused");
  CHECK_MSG(mscr_ga_result_alloc(0, 10) == NULL && mscr_ga_result_alloc(10, 0) == NULL, "empty results refused");
  mscr_ga_result_free(small);
  mscr_ga_result_free(r);
  mscr_ga_result_free(NULL);
}

/* The GA finds the known optimum of the toy problems, with elitism keeping the best of each generation. */
static void test_toy_optimum(void)
{
  mscr_ga_params p;
  mscr_ga_params_default(&p);
  p.tolerance = 0.0; /* the toy's mean never comes that close; let the stall rule end it */
  mscr_ga_result *r = mscr_ga_result_alloc(p.n_voxels, p.generations_max);
  char why[256];
  for (unsigned long seed = 1; seed <= 5; ++seed) {
    p.seed = seed;
    mscr_ga_problem toy = {match_fitness, NULL, NULL, NULL};
    mscr_status st = mscr_ga_run(&p, &toy, NULL, NULL, r, why, sizeof why);
    CHECK_MSG(st == MSCR_OK, "seed %lu: %s", seed, why);
    CHECK_MSG(r->best_fitness == 10.0, "seed %lu: the matching toy reaches 10 of 10 (got %g)", seed, r->best_fitness);
    CHECK_MSG(memcmp(r->best_index, toy_target, 10) == 0, "seed %lu: the best is the target", seed);
    for (size_t i = 0; i < 10; ++i)
      CHECK_MSG(r->best_phi[i] == p.allowed[toy_target[i]], "best_phi follows index");
    CHECK_MSG(r->stop_rule == MSCR_GA_STOP_STALL, "seed %lu: stall ends it (got %s)", seed,
              mscr_ga_stop_name(r->stop_rule));
    CHECK_MSG(r->generations == r->best_generation + p.stall_generations, "seed %lu: stall counted from the last gain",
              seed);
    for (size_t g = 0; g < r->generations; ++g) {
      CHECK_MSG(r->mean_history[g] <= r->best_history[g], "mean <= best");
      if (g > 0) CHECK_MSG(r->best_history[g] >= r->best_history[g - 1], "elitism keeps the best (generation %zu)", g);
    }
    CHECK_MSG(r->unique_designs + r->cache_hits == r->generations * p.population, "every design evaluated or cached");

    /* Rank scaling finds it too. */
    p.scaling = MSCR_GA_SCALING_RANK;
    st = mscr_ga_run(&p, &toy, NULL, NULL, r, why, sizeof why);
    CHECK_MSG(st == MSCR_OK && r->best_fitness == 10.0, "seed %lu, rank scaling: got %g", seed, r->best_fitness);
    p.scaling = MSCR_GA_SCALING_PROPORTIONAL;
  }

  /* The smooth toy: optimum 0.3 in every voxel, fitness 10. */
  p.seed = 7;
  mscr_ga_problem smooth = {smooth_fitness, NULL, NULL, NULL};
  CHECK_MSG(mscr_ga_run(&p, &smooth, NULL, NULL, r, why, sizeof why) == MSCR_OK, "%s", why);
  for (size_t i = 0; i < 10; ++i)
    CHECK_MSG(r->best_phi[i] == 0.3, "smooth toy voxel %zu: %g", i, r->best_phi[i]);
  CHECK_MSG(fabs(r->best_fitness - 10.0) < 1e-12, "smooth toy optimum 10 (got %.17g)", r->best_fitness);
  mscr_ga_result_free(r);
}

static void test_stop_rules_and_cache(void)
{
  mscr_ga_params p;
  mscr_ga_params_default(&p);
  mscr_ga_result *r = mscr_ga_result_alloc(p.n_voxels, p.generations_max);
  char why[256];
  mscr_ga_problem constant = {constant_fitness, NULL, NULL, NULL};

  /* Constant fitness: best - mean = 0 at once, the paper's rule ends the first generation. */
  CHECK_MSG(mscr_ga_run(&p, &constant, NULL, NULL, r, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(r->stop_rule == MSCR_GA_STOP_TOLERANCE && r->generations == 1, "tolerance rule: %s after %zu",
            mscr_ga_stop_name(r->stop_rule), r->generations);

  /* Without it, the best never improves after generation 1: the stall rule ends generation 1 + 50. */
  p.tolerance = 0.0;
  CHECK_MSG(mscr_ga_run(&p, &constant, NULL, NULL, r, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(r->stop_rule == MSCR_GA_STOP_STALL && r->generations == 51, "stall rule: %s after %zu",
            mscr_ga_stop_name(r->stop_rule), r->generations);

  /* Without both, the cap. */
  p.stall_generations = 0;
  p.generations_max = 7;
  CHECK_MSG(mscr_ga_run(&p, &constant, NULL, NULL, r, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(r->stop_rule == MSCR_GA_STOP_GENERATIONS && r->generations == 7, "generation cap: %s after %zu",
            mscr_ga_stop_name(r->stop_rule), r->generations);

  /* The callback. */
  CHECK_MSG(mscr_ga_run(&p, &constant, stop_at_three, NULL, r, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(r->stop_rule == MSCR_GA_STOP_CALLBACK && r->generations == 3, "callback: %s after %zu",
            mscr_ga_stop_name(r->stop_rule), r->generations);

  /* The cache: each distinct design is solved exactly once. */
  size_t calls = 0;
  p.threads = 1;
  p.generations_max = 40;
  mscr_ga_problem counting = {smooth_fitness, NULL, NULL, &calls};
  CHECK_MSG(mscr_ga_run(&p, &counting, NULL, NULL, r, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(calls == r->unique_designs, "fitness calls %zu = unique designs %zu", calls, r->unique_designs);
  CHECK_MSG(r->unique_designs + r->cache_hits == 40 * p.population, "unique %zu + hits %zu", r->unique_designs,
            r->cache_hits);
  CHECK_MSG(r->cache_hits > 0, "a converging population repeats designs");

  /* A single allowed value: one design only, solved once. */
  p.n_allowed = 1;
  calls = 0;
  CHECK_MSG(mscr_ga_run(&p, &counting, NULL, NULL, r, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(calls == 1 && r->unique_designs == 1, "one design, one call (got %zu calls)", calls);

  /* Failing designs score 0 and are counted; out of memory ends the run. */
  mscr_ga_params_default(&p);
  p.tolerance = 0.0;
  mscr_ga_problem failing = {failing_fitness, NULL, NULL, NULL};
  CHECK_MSG(mscr_ga_run(&p, &failing, NULL, NULL, r, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(r->failed_designs > 0 && r->first_failure == MSCR_EMAXITER, "failures counted (%zu)", r->failed_designs);
  CHECK_MSG(r->best_fitness == 10.0, "the optimum avoids the failing designs (got %g)", r->best_fitness);
  mscr_ga_problem nomem = {nomem_fitness, NULL, NULL, NULL};
  CHECK_MSG(mscr_ga_run(&p, &nomem, NULL, NULL, r, why, sizeof why) == MSCR_ENOMEM, "out of memory passed on");
  mscr_ga_result_free(r);
}

static int same_run(const mscr_ga_result *a, const mscr_ga_result *b)
{
  return a->generations == b->generations && a->unique_designs == b->unique_designs && a->cache_hits == b->cache_hits &&
         a->stop_rule == b->stop_rule && memcmp(&a->best_fitness, &b->best_fitness, sizeof a->best_fitness) == 0 &&
         memcmp(a->best_index, b->best_index, a->n_voxels) == 0 &&
         memcmp(a->best_history, b->best_history, a->generations * sizeof(double)) == 0 &&
         memcmp(a->mean_history, b->mean_history, a->generations * sizeof(double)) == 0;
}

static void test_reproducible_toy(void)
{
  mscr_ga_params p;
  mscr_ga_params_default(&p);
  p.tolerance = 0.0;
  p.seed = 12345;
  mscr_ga_result *a = mscr_ga_result_alloc(p.n_voxels, p.generations_max);
  mscr_ga_result *b = mscr_ga_result_alloc(p.n_voxels, p.generations_max);
  char why[256];
  mscr_ga_problem scratch = {scratch_fitness, toy_thread_alloc, toy_thread_free, NULL};
  p.threads = 1;
  CHECK_MSG(mscr_ga_run(&p, &scratch, NULL, NULL, a, why, sizeof why) == MSCR_OK, "%s", why);
  p.threads = 2;
  CHECK_MSG(mscr_ga_run(&p, &scratch, NULL, NULL, b, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(same_run(a, b), "1 and 2 threads give the same run bit for bit");
  p.seed = 54321;
  CHECK_MSG(mscr_ga_run(&p, &scratch, NULL, NULL, b, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(!same_run(a, b), "another seed gives another run");
  mscr_ga_result_free(a);
  mscr_ga_result_free(b);
}

/* ----------------------------------------------------------------------------------------------------------------
 * The real design score
 * ---------------------------------------------------------------------------------------------------------------- */

static void test_design_errors(void)
{
  mscr_ga_params ga;
  mscr_material m;
  mscr_params p;
  mscr_score_spec s;
  mscr_ga_params_default(&ga);
  mscr_material_default(&m);
  mscr_params_default(&p);
  mscr_score_spec_default(&s);
  mscr_ga_result *r = mscr_ga_result_alloc(ga.n_voxels, ga.generations_max);
  char why[256] = "";
  ga.allowed[2] = 0.5;
  CHECK_MSG(mscr_ga_optimize_design(&ga, &m, &p, &s, NULL, NULL, r, NULL, why, sizeof why) == MSCR_EINVAL &&
                strstr(why, "0.5") != NULL,
            "a volume fraction of 0.5 is refused: '%s'", why);
  mscr_ga_params_default(&ga);
  p.elements = 95;
  CHECK_MSG(mscr_ga_optimize_design(&ga, &m, &p, &s, NULL, NULL, r, NULL, why, sizeof why) == MSCR_EINVAL &&
                strstr(why, "multiple") != NULL,
            "K must be a multiple of the voxels: '%s'", why);
  mscr_ga_result_free(r);
}

static void test_design_reproducible(void)
{
  mscr_ga_params ga;
  mscr_material m;
  mscr_params p;
  mscr_score_spec s;
  mscr_ga_params_default(&ga);
  mscr_material_default(&m);
  mscr_params_default(&p);
  mscr_score_spec_default(&s);
  ga.generations_max = 4;
  ga.seed = 99;
  mscr_ga_result *a = mscr_ga_result_alloc(ga.n_voxels, ga.generations_max);
  mscr_ga_result *b = mscr_ga_result_alloc(ga.n_voxels, ga.generations_max);
  mscr_score_result sa, sb;
  char why[256] = "";
  ga.threads = 1;
  CHECK_MSG(mscr_ga_optimize_design(&ga, &m, &p, &s, NULL, NULL, a, &sa, why, sizeof why) == MSCR_OK, "%s", why);
  ga.threads = 2;
  CHECK_MSG(mscr_ga_optimize_design(&ga, &m, &p, &s, NULL, NULL, b, &sb, why, sizeof why) == MSCR_OK, "%s", why);
  CHECK_MSG(same_run(a, b), "design runs with 1 and 2 threads agree bit for bit");
  CHECK_MSG(memcmp(&sa.score, &sb.score, sizeof sa.score) == 0 && memcmp(&sa.field1, &sb.field1, sizeof sa.field1) == 0,
            "and so do their final scores");
  mscr_ga_result_free(a);
  mscr_ga_result_free(b);
}

/* The paper's settings on the real score: the paper's optimum scores 161 deg; the run must find 160 deg or more, and
 * the reported fitness must be what the plain forward solver gives for the winner. */
static void test_design_default_run(void)
{
  mscr_ga_params ga;
  mscr_material m;
  mscr_params p;
  mscr_score_spec s;
  mscr_ga_params_default(&ga);
  mscr_material_default(&m);
  mscr_params_default(&p);
  mscr_score_spec_default(&s);
  mscr_ga_result *r = mscr_ga_result_alloc(ga.n_voxels, ga.generations_max);
  mscr_score_result best;
  char why[256] = "";
  mscr_status st = mscr_ga_optimize_design(&ga, &m, &p, &s, NULL, NULL, r, &best, why, sizeof why);
  CHECK_MSG(st == MSCR_OK, "default run: %s", why);
  if (st != MSCR_OK) {
    mscr_ga_result_free(r);
    return;
  }
  printf("default run: [");
  for (size_t i = 0; i < ga.n_voxels; ++i)
    printf("%s%g", i ? ", " : "", r->best_phi[i]);
  printf("] %.3f deg at B1 = %.4f mT, R = %.4f N; %zu generations (%s), %zu unique designs\n", r->best_fitness / DEG,
         best.field1 * 1e3, best.force, r->generations, mscr_ga_stop_name(r->stop_rule), r->unique_designs);
  CHECK_MSG(r->best_fitness / DEG >= 160.0, "the default run scores %.3f deg, the paper's optimum 161",
            r->best_fitness / DEG);
  CHECK_MSG(best.feasible && best.score == r->best_fitness, "re-scored from scratch: %.17g vs %.17g", best.score,
            r->best_fitness);
  CHECK_MSG(best.force >= s.force_min && best.force <= s.force_max, "force in the band: %g N", best.force);
  CHECK_MSG(r->failed_designs == 0, "no design failed to solve (%zu did: %s)", r->failed_designs,
            mscr_strerror(r->first_failure));
  mscr_ga_result_free(r);
}

int main(void)
{
  gsl_set_error_handler_off();
  test_defaults_and_errors();
  test_toy_optimum();
  test_stop_rules_and_cache();
  test_reproducible_toy();
  test_design_errors();
  test_design_reproducible();
  test_design_default_run();
  return mscr_test_report("test_ga");
}
