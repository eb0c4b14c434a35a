/* The library never aborts, even when the caller keeps GSL's default error handler (which aborts): this test never
 * calls gsl_set_error_handler_off. The genetic algorithm is the core's only user of GSL (its random number generator);
 * every parameter that reaches a GSL call is driven to its edges through the public API, and each call must return a
 * status (or run) instead of ending the process. */
#include <stdint.h>
#include <string.h>

#include "mscr/mscr_certify.h"
#include "mscr/mscr_ga.h"
#include "mscr_test.h"

/* A cheap fitness: the sum of the voxel values, so that a run needs no solver. */
static mscr_status sum_fitness(const double *phi, const unsigned char *index, size_t n_voxels, void *thread_state,
                               void *user, double *fitness)
{
  (void)index;
  (void)thread_state;
  (void)user;
  double s = 0.0;
  for (size_t i = 0; i < n_voxels; ++i)
    s += phi[i];
  *fitness = s;
  return MSCR_OK;
}

typedef struct {
  const char *name;
  size_t population, n_voxels, n_allowed, elites, crossover, mutants;
  mscr_status expected;
  const char *named; /* for a refusal: the sentence names this */
} ga_case;

static void test_ga_edges(void)
{
  static const ga_case cases[] = {
      /* Draws of one value: one voxel, one allowed value (no mutation can change it), elites only (no draw). */
      {"one voxel", 4, 1, 3, 1, 2, 1, MSCR_OK, NULL},
      {"one allowed value", 4, 3, 1, 1, 1, 2, MSCR_OK, NULL},
      {"elites only", 3, 2, 2, 3, 0, 0, MSCR_OK, NULL},
      {"mutants only", 3, 2, 2, 0, 0, 3, MSCR_OK, NULL},
      {"one crossover child", 2, 2, 2, 1, 1, 0, MSCR_OK, NULL},
      /* Counts whose sum wraps around to the population: each would draw from a range of 2^64 values. */
      {"crossover wraps", 2, 2, 2, 0, SIZE_MAX - 5, 8, MSCR_EINVAL, "crossover"},
      {"mutants wrap", 2, 2, 2, 1, 2, SIZE_MAX, MSCR_EINVAL, "mutants"},
      /* Sizes beyond the generator's 32-bit range. */
      {"voxels beyond the range", 2, (size_t)1 << 33, 2, 2, 0, 0, MSCR_EINVAL, "n_voxels"},
      {"population beyond the range", (size_t)1 << 33, 1, 2, (size_t)1 << 33, 0, 0, MSCR_EINVAL, "population"},
      {"product too large", (size_t)1 << 31, (size_t)1 << 31, 2, (size_t)1 << 31, 0, 0, MSCR_EINVAL, "product"},
      {"no voxels", 2, 0, 2, 2, 0, 0, MSCR_EINVAL, "voxel"},
      {"no allowed value", 2, 2, 0, 2, 0, 0, MSCR_EINVAL, "empty"},
  };
  const mscr_ga_problem problem = {.fitness = sum_fitness};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    const ga_case *c = &cases[k];
    mscr_ga_params p;
    mscr_ga_params_default(&p);
    p.population = c->population;
    p.n_voxels = c->n_voxels;
    p.n_allowed = c->n_allowed;
    p.elites = c->elites;
    p.crossover = c->crossover;
    p.mutants = c->mutants;
    p.generations_max = 5;
    p.threads = 1;
    /* The result is only allocated for sizes a run can have; a refusal must come before it is looked at. */
    mscr_ga_result *r = mscr_ga_result_alloc(c->n_voxels && c->n_voxels < 64 ? c->n_voxels : 1, p.generations_max);
    char why[256] = "";
    const mscr_status st = mscr_ga_run(&p, &problem, NULL, NULL, r, why, sizeof why);
    CHECK_MSG(st == c->expected, "%s: status %d (%s), expected %d", c->name, (int)st, why, (int)c->expected);
    if (c->named)
      CHECK_MSG(strstr(why, c->named) != NULL, "%s: reason '%s' does not name '%s'", c->name, why, c->named);
    if (c->expected == MSCR_OK && st == MSCR_OK) CHECK_MSG(r->generations >= 1, "%s: no generation", c->name);
    mscr_ga_result_free(r);
  }
}

/* The design optimiser and certify's GA floor on the smallest spaces: one allowed value, one voxel. */
static void test_design_edges(void)
{
  mscr_material m;
  mscr_params p;
  mscr_score_spec s;
  mscr_material_default(&m);
  mscr_params_default(&p);
  mscr_score_spec_default(&s);
  p.elements = 10;
  mscr_ga_params ga;
  mscr_ga_params_default(&ga);
  ga.population = 4;
  ga.elites = 1;
  ga.crossover = 1;
  ga.mutants = 2;
  ga.n_voxels = 1;
  ga.n_allowed = 1;
  ga.allowed[0] = 0.2;
  ga.generations_max = 2;
  ga.threads = 1;
  mscr_ga_result *r = mscr_ga_result_alloc(1, 2);
  mscr_score_result best;
  char why[256] = "";
  CHECK_STATUS(mscr_ga_optimize_design(&ga, &m, &p, &s, NULL, NULL, r, &best, why, sizeof why), MSCR_OK);
  CHECK(r->best_phi[0] == 0.2);
  ga.crossover = SIZE_MAX;
  ga.mutants = 4;
  CHECK_STATUS(mscr_ga_optimize_design(&ga, &m, &p, &s, NULL, NULL, r, &best, why, sizeof why), MSCR_EINVAL);
  mscr_ga_result_free(r);

  mscr_certify_space space;
  const double one[1] = {0.4};
  CHECK_STATUS(mscr_certify_space_init(&space, one, 1, 1, why, sizeof why), MSCR_OK);
  space.params.elements = 10;
  space.top_n = 1;
  double floor = 0.0;
  size_t scored = 0;
  mscr_ga_params_default(&ga);
  ga.population = 2;
  ga.elites = 1;
  ga.crossover = 0;
  ga.mutants = 1;
  ga.generations_max = 2;
  ga.threads = 1;
  CHECK_STATUS(mscr_certify_floor_from_ga(&space, &ga, &floor, &scored, why, sizeof why), MSCR_OK);
  CHECK(scored == 1);
  ga.mutants = SIZE_MAX;
  CHECK_STATUS(mscr_certify_floor_from_ga(&space, &ga, &floor, &scored, why, sizeof why), MSCR_EINVAL);
}

int main(void)
{
  /* Deliberately no gsl_set_error_handler_off(): GSL's default handler stays, and would abort this test. */
  test_ga_edges();
  test_design_edges();
  return mscr_test_report("test_no_abort");
}
