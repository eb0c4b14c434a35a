/* The paper's genetic algorithm over voxel designs: a population of designs whose voxels take values from a finite
 * allowed set, stochastic universal sampling, elitism, crossover and mutation. Generic over a fitness callback (larger
 * is better); mscr_ga_optimize_design runs it with the design score of mscr_score.h as the fitness. */
#ifndef MSCR_GA_H
#define MSCR_GA_H

#include <stddef.h>

#include "mscr/mscr_material.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_score.h"
#include "mscr/mscr_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest number of values in the allowed set of a voxel. */
#define MSCR_GA_ALLOWED_MAX 32
/* Largest population and voxel count: every random draw of a run must lie within the generator's 32-bit range. */
#define MSCR_GA_COUNT_MAX 2147483648UL

/* How the fitness values of a generation become expected numbers of offspring in stochastic universal sampling. */
typedef enum {
  MSCR_GA_SCALING_PROPORTIONAL = 0, /* proportional to the fitness itself (fitness must be >= 0; a generation whose
                                       fitness values are all zero is sampled uniformly) */
  MSCR_GA_SCALING_RANK              /* proportional to 1 / sqrt(rank), rank 1 the best (MATLAB ga's default) */
} mscr_ga_scaling;

/* Which rule ended a run. */
typedef enum {
  MSCR_GA_STOP_NONE = 0,     /* the run has not finished */
  MSCR_GA_STOP_TOLERANCE,    /* best - mean of a generation fell below tolerance (the paper's rule) */
  MSCR_GA_STOP_STALL,        /* the best did not improve for stall_generations generations */
  MSCR_GA_STOP_GENERATIONS,  /* generations_max generations were evaluated */
  MSCR_GA_STOP_CALLBACK      /* the progress callback asked to stop */
} mscr_ga_stop;

typedef struct {
  size_t population;        /* designs per generation. Default 100. */
  size_t n_voxels;          /* voxels per design. Default 10. */
  size_t n_allowed;         /* number of values in allowed. Default 6. */
  double allowed[MSCR_GA_ALLOWED_MAX]; /* [1] the values a voxel may take, distinct. Default {0, 0.1, 0.2, 0.3,
                                          0.4, 1} (volume fractions; 1 is a rigid magnet). */
  size_t elites;            /* best designs copied unchanged into the next generation. Default 5. */
  size_t crossover;         /* children made by crossover per generation. Default 85. */
  size_t mutants;           /* children made by mutation per generation. Default 10.
                               elites + crossover + mutants must equal population. */
  double crossover_swap;    /* [1] probability that a pair of parents swaps a given voxel. Default 0.5 (scattered
                               crossover: a random subset of the voxels). */
  double mutation_rate;     /* [1] probability that a voxel of a mutant is redrawn to another allowed value; at least
                               one voxel always is. Default 0.1 (one voxel on average, as in the paper's example). */
  mscr_ga_scaling scaling;  /* fitness scaling of the sampling. Default MSCR_GA_SCALING_PROPORTIONAL (the paper:
                               a larger bending angle gives a higher chance to be selected). */
  double tolerance;         /* [fitness units; rad for the design score] stop when best - mean < tolerance.
                               Default 1e-3 (the paper's). 0 disables the rule. */
  size_t stall_generations; /* stop when the best has not improved for this many generations. Default 50 (MATLAB
                               ga's MaxStallGenerations). 0 disables the rule. */
  size_t generations_max;   /* cap on the generations evaluated, the initial one included. Default 500. */
  unsigned long seed;       /* seed of the random number generator (gsl_rng_mt19937). Default 1. */
  unsigned threads;         /* threads evaluating a generation; 0 uses the OpenMP default (all cores). The result
                               does not depend on it. Default 0. */
} mscr_ga_params;

/* Fill p with the defaults documented above. */
void mscr_ga_params_default(mscr_ga_params *p);

/* MSCR_OK when p describes a run: 2 <= population <= MSCR_GA_COUNT_MAX, 1 <= n_voxels <= MSCR_GA_COUNT_MAX (and
 * population x n_voxels doubles addressable), 1 <= n_allowed <= MSCR_GA_ALLOWED_MAX with finite distinct values,
 * elites <= population, elites + crossover + mutants = population (without wrapping around), rates in [0, 1],
 * tolerance finite and >= 0, generations_max >= 1. Otherwise MSCR_EINVAL with a sentence in why. */
mscr_status mscr_ga_params_check(const mscr_ga_params *p, char *why, size_t why_size);

/* The fitness of one design. phi holds the n_voxels values and index their positions in the allowed set.
 * thread_state is what thread_alloc returned for the calling thread (NULL without thread_alloc). The callback runs
 * concurrently in several threads, each with its own thread_state; user is shared and must only be read.
 * A status other than MSCR_OK counts the design as failed (fitness 0) unless it is MSCR_ENOMEM or MSCR_EINVAL,
 * which end the run with that status. */
typedef mscr_status (*mscr_ga_fitness_fn)(const double *phi, const unsigned char *index, size_t n_voxels,
                                          void *thread_state, void *user, double *fitness);

typedef struct {
  mscr_ga_fitness_fn fitness;            /* required */
  void *(*thread_alloc)(void *user);     /* optional: per-thread scratch, allocated before the run; NULL = no memory */
  void (*thread_free)(void *thread_state, void *user); /* optional: frees what thread_alloc returned */
  void *user;                            /* passed to the three callbacks */
} mscr_ga_problem;

/* What the progress callback sees after each generation. */
typedef struct {
  size_t generation;        /* generations evaluated so far, the initial one being 1 */
  double best;              /* best fitness of this generation */
  double mean;              /* mean fitness of this generation */
  size_t unique_designs;    /* distinct designs evaluated so far */
} mscr_ga_progress;

/* Called after each generation in the calling thread; a nonzero return stops the run (MSCR_GA_STOP_CALLBACK). */
typedef int (*mscr_ga_progress_fn)(const mscr_ga_progress *progress, void *user);

typedef struct {
  size_t n_voxels;          /* size of best_phi and best_index */
  size_t capacity;          /* size of best_history and mean_history (generations_max) */
  double *best_phi;         /* [1] the best design found */
  unsigned char *best_index;/* its positions in the allowed set */
  double best_fitness;      /* its fitness */
  size_t best_generation;   /* the generation that first held it */
  size_t generations;       /* generations evaluated, the initial one included */
  double *best_history;     /* best fitness of each generation */
  double *mean_history;     /* mean fitness of each generation */
  size_t unique_designs;    /* distinct designs evaluated (each solved once; repeats come from the cache) */
  size_t cache_hits;        /* designs of later generations answered from the cache */
  size_t failed_designs;    /* distinct designs whose fitness callback failed (scored 0) */
  mscr_status first_failure;/* the status of the first of them, MSCR_OK when none */
  mscr_ga_stop stop_rule;   /* which rule ended the run */
} mscr_ga_result;

/* A result for designs of n_voxels voxels and runs of up to generations_max generations; NULL when out of memory or
 * either is 0. */
mscr_ga_result *mscr_ga_result_alloc(size_t n_voxels, size_t generations_max);

/* Free a result; NULL is a no-op. */
void mscr_ga_result_free(mscr_ga_result *r);

/* Run the genetic algorithm. The run is a function of p (seed included) and the fitness alone: every random draw
 * happens in the calling thread, so the result is bit-identical for any number of threads.
 * MSCR_EINVAL (with why) for bad parameters, a missing fitness callback or a result of the wrong size;
 * MSCR_ENOMEM when memory runs out; otherwise MSCR_OK with result filled. progress may be NULL. */
mscr_status mscr_ga_run(const mscr_ga_params *p, const mscr_ga_problem *problem, mscr_ga_progress_fn progress,
                        void *progress_user, mscr_ga_result *result, char *why, size_t why_size);

/* The paper's design optimisation: mscr_ga_run with the design score (s, solved with p on the material m) as the
 * fitness, each thread with its own rod and workspace. Every allowed value must be a valid volume fraction and
 * p->elements a multiple of ga->n_voxels. The best design is scored once more at the end into best_score (when not
 * NULL): its score, the B1 that attains it and the force there. Statuses as mscr_ga_run (MSCR_EFIELD for a spec
 * whose B2 is above p->max_field), plus those of the final score. */
mscr_status mscr_ga_optimize_design(const mscr_ga_params *ga, const mscr_material *m, const mscr_params *p,
                                 const mscr_score_spec *s, mscr_ga_progress_fn progress, void *progress_user,
                                 mscr_ga_result *result, mscr_score_result *best_score, char *why, size_t why_size);

/* A static name for a stop rule ("tolerance", "stall", "generations", "callback", "none"). */
const char *mscr_ga_stop_name(mscr_ga_stop rule);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_GA_H */
