/* mscr design: the paper's genetic algorithm over voxel designs, with the design file, the history and the figures. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "figures.h"
#include "mscr/mscr_clock.h"
#include "mscr/mscr_design.h"
#include "mscr/mscr_file.h"
#include "mscr/mscr_ga.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_score.h"
#include "mscr/mscr_scratch.h"
#include "svg.h"

/* Limits of the tool on the GA's sizes: far above any useful run, they keep a typo from exhausting memory. */
#define DESIGN_POPULATION_MAX 100000
#define DESIGN_GENERATIONS_MAX 1000000
#define DESIGN_SEED_MAX 4294967295.0
#define DESIGN_WHY_MAX 512

static const char *const design_help[] = {
    "usage: mscr design [flags]\n"
    "\n"
    "Optimise a design with the paper's genetic algorithm: a population of designs whose voxels take values from\n"
    "the allowed set, fitness = the design score (see mscr score), stochastic universal sampling, elites copied,\n"
    "children by crossover (pairs swap a random subset of voxels) and by mutation (random voxels redrawn). The run\n"
    "stops when best - mean < tolerance, when the best has not improved for --stall-generations, or at\n"
    "--generations-max. The same --seed gives the same run, bit for bit, with any --threads.\n"
    "\n"
    "  --population N         designs per generation (default 100)\n"
    "  --elites N             best designs copied unchanged (default 5)\n"
    "  --crossover N          children by crossover (default 85); elites + crossover + mutants = population\n"
    "  --mutants N            children by mutation (default 10)\n"
    "  --crossover-swap P     probability that a pair swaps a given voxel (default 0.5)\n"
    "  --mutation-rate P      probability that a mutant's voxel is redrawn; at least one always is (default 0.1)\n"
    "  --scaling S            fitness scaling of the sampling: proportional (default) or rank\n"
    "  --tolerance-rad T      stop when best - mean of a generation < T [rad] (default 0.001; 0 disables)\n"
    "  --stall-generations N  stop when the best has not improved for N generations (default 50; 0 disables)\n"
    "  --generations-max N    cap on the generations, the initial one included (default 500)\n"
    "  --seed N               seed of the random numbers (default 1)\n"
    "  --threads N            threads evaluating a generation (default 0: all cores)\n"
    "  --voxels N             voxels per design (default 10)\n"
    "  --phi-set PHI,...      allowed volume fractions of a voxel (default 0,0.1,0.2,0.3,0.4,1; 1 = rigid magnet)\n"
    "  --b2-mT B2             step-2 field of the score [mT] (default 80)\n"
    "  --angle-deg PSI        field direction of the score [deg] (default 180)\n"
    "  --force-min-N F        lower edge of the contact force band [N] (default 0.1)\n"
    "  --force-max-N F        upper edge of the contact force band [N] (default 0.4)\n"
    "  --elements K           finite-difference elements, a multiple of --voxels (default 100)\n"
    SCHEME_HELP
    "  --max-field-mT B       largest field the navigation system may command [mT] (default 80)\n"
    "  --out FILE.yaml        write the best design as a design file (read by the node and --design-file); not\n"
    "                         written when no design of the run is feasible\n"
    "  --history FILE.csv     write generation, best and mean tip angle [deg] of each generation\n"
    "  --plot DIR             write SVG figures: convergence, voxels, centerlines, force\n"
    "  --json                 print one JSON object: design, score_deg, b1_mT, force_N, generations, stop_rule,\n"
    "                         unique_designs, best_generation, cache_hits, failed_designs, seed\n"
    "  --quiet                no progress on stderr (progress is shown only when stderr is a terminal)\n"
    "\n"
    "Output files are checked before the run and written complete after it, or not at all.\n"
    "exit status: 0 a feasible design was found, 1 no design of the run is feasible or a solve failed, 2 bad input\n",
    NULL};

typedef struct {
  double start; /* [s] on mscr_clock_seconds */
  int show;
} progress_state;

static int show_progress(const mscr_ga_progress *g, void *user)
{
  progress_state *ps = user;
  if (ps->show)
    fprintf(stderr, "\rgeneration %4zu  best %8.3f deg  mean %8.3f deg  designs %6zu  %6.1f s ", g->generation,
            degrees(g->best), degrees(g->mean), g->unique_designs, mscr_clock_seconds() - ps->start);
  return 0;
}

/* The history of the run r (a const mscr_ga_result *) as CSV. */
static int write_history(FILE *out, const void *r_, char *why, size_t why_size)
{
  (void)why;
  (void)why_size;
  const mscr_ga_result *r = r_;
  char best[32], mean[32];
  fputs("generation,best_deg,mean_deg\n", out);
  for (size_t g = 0; g < r->generations; ++g) {
    number_text(best, sizeof best, degrees(r->best_history[g]));
    number_text(mean, sizeof mean, degrees(r->mean_history[g]));
    fprintf(out, "%zu,%s,%s\n", g + 1, best, mean);
  }
  return 0;
}

/* Whether two of the outputs would land on one file (one would silently replace the other after the run): 1 with a
 * sentence in why, or 0. plot_dir stands for itself and for each figure written into it. */
static int outputs_collide(const char *out_path, const char *history_path, const char *plot_dir, char *why,
                           size_t why_size)
{
  if (out_path && history_path && same_output(out_path, history_path)) {
    snprintf(why, why_size, "--out and --history name the same file '%s'", history_path);
    return 1;
  }
  if (!plot_dir) return 0;
  static const char *figures[] = {FIG_FILE_CONVERGENCE, FIG_FILE_VOXELS, FIG_FILE_CENTERLINES, FIG_FILE_FORCE};
  const char *flags[] = {"--out", "--history"};
  const char *paths[] = {out_path, history_path};
  for (size_t k = 0; k < 2; ++k) {
    if (!paths[k]) continue;
    if (same_output(paths[k], plot_dir)) {
      snprintf(why, why_size, "%s '%s' is the --plot directory", flags[k], paths[k]);
      return 1;
    }
    for (size_t f = 0; f < sizeof figures / sizeof figures[0]; ++f) {
      char figure[4096];
      if (snprintf(figure, sizeof figure, "%s/%s", plot_dir, figures[f]) >= (int)sizeof figure) continue;
      if (same_output(paths[k], figure)) {
        snprintf(why, why_size, "%s '%s' is the %s figure of --plot %s", flags[k], paths[k], figures[f], plot_dir);
        return 1;
      }
    }
  }
  return 0;
}

static int parse_scaling(const char *text, mscr_ga_scaling *out)
{
  if (strcmp(text, "proportional") == 0)
    *out = MSCR_GA_SCALING_PROPORTIONAL;
  else if (strcmp(text, "rank") == 0)
    *out = MSCR_GA_SCALING_RANK;
  else
    return -1;
  return 0;
}

int cmd_design(const char *cmd, int argc, char **argv)
{
  mscr_ga_params ga;
  mscr_ga_params_default(&ga);
  mscr_params params;
  mscr_params_default(&params);
  mscr_score_spec spec;
  mscr_material material;
  mscr_material_default(&material);

  size_t population = ga.population, elites = ga.elites, crossover = ga.crossover, mutants = ga.mutants;
  size_t stall = ga.stall_generations, generations_max = ga.generations_max, voxels = ga.n_voxels;
  size_t seed = (size_t)ga.seed, threads = 0, elements = params.elements;
  double swap = ga.crossover_swap, mutation = ga.mutation_rate, tolerance = ga.tolerance;
  score_args sa;
  score_args_default(&sa);
  double max_field_mT = params.max_field * MT_PER_T;
  const char *phi_set = NULL, *scaling = NULL, *out_path = NULL, *history_path = NULL, *plot_dir = NULL;
  const char *scheme = NULL;
  int json = 0, quiet = 0;
  option options[] = {
      {.name = "--population", .kind = COUNT, .value = &population, .min = 0, .max = DESIGN_POPULATION_MAX},
      {.name = "--elites", .kind = COUNT, .value = &elites, .min = 0, .max = DESIGN_POPULATION_MAX},
      {.name = "--crossover", .kind = COUNT, .value = &crossover, .min = 0, .max = DESIGN_POPULATION_MAX},
      {.name = "--mutants", .kind = COUNT, .value = &mutants, .min = 0, .max = DESIGN_POPULATION_MAX},
      {.name = "--crossover-swap", .kind = NUMBER, .value = &swap, .min = 0.0, .max = 1.0},
      {.name = "--mutation-rate", .kind = NUMBER, .value = &mutation, .min = 0.0, .max = 1.0},
      {.name = "--scaling", .kind = TEXT, .value = &scaling},
      {.name = "--tolerance-rad", .kind = NUMBER, .value = &tolerance, .min = 0.0, .max = 2.0 * M_PI},
      {.name = "--stall-generations", .kind = COUNT, .value = &stall, .min = 0, .max = DESIGN_GENERATIONS_MAX},
      {.name = "--generations-max", .kind = COUNT, .value = &generations_max, .min = 1, .max = DESIGN_GENERATIONS_MAX},
      {.name = "--seed", .kind = COUNT, .value = &seed, .min = 0, .max = DESIGN_SEED_MAX},
      flag(FLAG_THREADS, &threads),
      flag(FLAG_VOXELS, &voxels),
      flag(FLAG_PHI_SET, &phi_set),
      SCORE_OPTIONS(&sa),
      flag(FLAG_ELEMENTS, &elements),
      flag(FLAG_SCHEME, &scheme),
      flag(FLAG_MAX_FIELD_MT, &max_field_mT),
      flag(FLAG_OUT, &out_path),
      {.name = "--history", .kind = TEXT, .value = &history_path},
      flag(FLAG_PLOT, &plot_dir),
      flag(FLAG_JSON, &json),
      {.name = "--quiet", .kind = SWITCH, .value = &quiet},
  };
  command c = {.name = cmd, .help = design_help, .options = options, .n_options = N_OPTIONS(options)};
  int code;
  if (options_parse(&c, argc, argv, &code)) return code;

  /* Everything is checked before the run, so that a long run never ends in a bad-input error. */
  char why[DESIGN_WHY_MAX];
  ga.population = population;
  ga.elites = elites;
  ga.crossover = crossover;
  ga.mutants = mutants;
  ga.crossover_swap = swap;
  ga.mutation_rate = mutation;
  ga.tolerance = tolerance;
  ga.stall_generations = stall;
  ga.generations_max = generations_max;
  ga.seed = (unsigned long)seed;
  ga.threads = (unsigned)threads;
  ga.n_voxels = voxels;
  if (scaling && parse_scaling(scaling, &ga.scaling) != 0)
    return cli_error(cmd, "--scaling must be proportional or rank (got '%s')", scaling);
  if (phi_set) {
    double *values = NULL;
    size_t n = 0;
    if (mscr_design_parse_phi_set(phi_set, &values, &n, why, sizeof why) != MSCR_OK)
      return cli_error(cmd, "--phi-set: %s", why);
    if (n > MSCR_GA_ALLOWED_MAX) {
      free(values);
      return cli_error(cmd, "--phi-set has %zu values, more than the %d supported", n, MSCR_GA_ALLOWED_MAX);
    }
    ga.n_allowed = n;
    memcpy(ga.allowed, values, n * sizeof *values);
    free(values);
  }
  if (mscr_ga_params_check(&ga, why, sizeof why) != MSCR_OK) return cli_error(cmd, "%s", why);
  if (elements % voxels != 0)
    return cli_error(cmd, "--voxels %zu does not divide the %zu elements (--elements must be a multiple of it)", voxels,
                     elements);
  params.elements = elements;
  params.scheme = MSCR_SCHEME_DESIGN;
  if (scheme && scheme_parse(cmd, scheme, &params.scheme) != 0) return EXIT_BAD_INPUT;
  params.max_field = max_field_mT / MT_PER_T;
  if (mscr_params_check(&params, why, sizeof why) != MSCR_OK) return cli_error(cmd, "%s", why);
  if ((code = score_spec_from(cmd, &sa, NULL, &params, &spec)) != 0) return code;
  if (out_path && check_writable(out_path, why, sizeof why) != 0) return cli_error(cmd, "--out: %s", why);
  if (history_path && check_writable(history_path, why, sizeof why) != 0) return cli_error(cmd, "--history: %s", why);
  if (plot_dir && fig_check_dir(plot_dir, why, sizeof why) != 0) return cli_error(cmd, "--plot: %s", why);
  if (outputs_collide(out_path, history_path, plot_dir, why, sizeof why)) return cli_error(cmd, "%s", why);

  mscr_ga_result *result = mscr_ga_result_alloc(ga.n_voxels, ga.generations_max);
  if (!result) return cli_error(cmd, "out of memory for a run of %zu generations", ga.generations_max);
  progress_state ps;
  ps.start = mscr_clock_seconds();
  ps.show = !quiet && isatty(STDERR_FILENO);
  mscr_score_result best;
  memset(&best, 0, sizeof best);
  mscr_status st = mscr_ga_optimize_design(&ga, &material, &params, &spec, ps.show ? show_progress : NULL, &ps, result,
                                           &best, why, sizeof why);
  const double elapsed = mscr_clock_seconds() - ps.start;
  if (ps.show) fputc('\n', stderr);
  if (st != MSCR_OK) {
    mscr_ga_result_free(result);
    return status_error(cmd, st, "the run failed", why);
  }

  /* The files, each complete or absent. */
  int files_failed = 0;
  if (out_path && !best.feasible) {
    /* A design file is something to load into the node: an infeasible design is not written. */
    fprintf(stderr, "mscr %s: --out: not written, no design of the run is feasible\n", cmd);
  } else if (out_path) {
    mscr_design *d = mscr_design_alloc(ga.n_voxels);
    if (!d) {
      snprintf(why, sizeof why, "out of memory");
      files_failed = 1;
    } else {
      memcpy(d->phi, result->best_phi, ga.n_voxels * sizeof *d->phi);
      d->material = material;
      d->elements = params.elements;
      /* A scheme asked for is the design's: its score is that scheme's. */
      if (scheme) d->scheme = (int)params.scheme;
      d->max_field = params.max_field;
      d->force_min = spec.force_min;
      d->force_max = spec.force_max;
      if (mscr_design_save(out_path, d, why, sizeof why) != MSCR_OK) files_failed = 1;
      mscr_design_free(d);
    }
    if (files_failed) fprintf(stderr, "mscr %s: --out: %s\n", cmd, why);
  }
  if (history_path && output_write(history_path, write_history, result, why, sizeof why) != 0) {
    fprintf(stderr, "mscr %s: --history: %s\n", cmd, why);
    files_failed = 1;
  }
  if (plot_dir) {
    mscr_rod *rod = NULL;
    mscr_scratch *w = mscr_scratch_alloc(params.elements);
    int failed =
        !w || mscr_rod_from_design(&material, result->best_phi, ga.n_voxels, &params, &rod, why, sizeof why) != MSCR_OK;
    if (!failed) {
      const fig_input in = {
          rod, &params, w, &spec, &best, result->best_history, result->mean_history, result->generations};
      failed = fig_write(plot_dir, &in, why, sizeof why) != 0;
    } else if (!w) {
      snprintf(why, sizeof why, "out of memory");
    }
    if (failed) {
      fprintf(stderr, "mscr %s: --plot: %s\n", cmd, why);
      files_failed = 1;
    }
    mscr_rod_free(rod);
    mscr_scratch_free(w);
  }

  if (json) {
    json_writer j;
    json_begin(&j, stdout);
    json_numbers(&j, "design", result->best_phi, ga.n_voxels);
    json_number(&j, "score_deg", degrees(best.score));
    json_number(&j, "b1_mT", best.field1 * MT_PER_T);
    json_number(&j, "force_N", best.force);
    json_integer(&j, "generations", (long long)result->generations);
    json_string(&j, "stop_rule", mscr_ga_stop_name(result->stop_rule));
    json_integer(&j, "unique_designs", (long long)result->unique_designs);
    json_string(&j, "scheme", mscr_scheme_name(params.scheme));
    json_bool(&j, "feasible", best.feasible);
    json_integer(&j, "best_generation", (long long)result->best_generation);
    json_integer(&j, "cache_hits", (long long)result->cache_hits);
    json_integer(&j, "failed_designs", (long long)result->failed_designs);
    json_integer(&j, "seed", (long long)ga.seed);
    json_end(&j);
  } else {
    printf("design      ");
    print_phi(result->best_phi, ga.n_voxels);
    putchar('\n');
    if (best.feasible)
      printf("score       %.4f deg at B1 = %.6g mT, contact force %.6g N (B2 = %g mT, %g deg)\n", degrees(best.score),
             best.field1 * MT_PER_T, best.force, sa.b2_mT, sa.angle_deg);
    else
      printf("score       0 deg: no design of the run gives a contact force in the band\n");
    printf("generations %zu (stopped by the %s rule; best found in generation %zu)\n", result->generations,
           mscr_ga_stop_name(result->stop_rule), result->best_generation);
    printf("designs     %zu solved, %zu answered from the cache", result->unique_designs, result->cache_hits);
    if (result->failed_designs)
      printf(", %zu failed to solve (%s) and scored 0", result->failed_designs, status_message(result->first_failure));
    printf("\ntime        %.2f s\n", elapsed);
  }
  code = files_failed || !best.feasible ? EXIT_NO_SOLUTION : EXIT_OK;
  mscr_ga_result_free(result);
  return code;
}
