/* mscr certify: the best design of a discrete design space, certified by scoring every design; OpenMP threads in a
 * process and, when built with MPI and started by mpirun, the index range shared by the ranks.
 *
 * The range is walked in rounds. A round is cut into small blocks that the ranks claim one at a time (dynamically,
 * from a counter on rank 0 that each rank increments with an MPI atomic; or statically, block j to rank j mod P).
 * At the end of a round the ranks' tallies are gathered and merged on rank 0, which prints progress and writes the
 * checkpoint; every index below the round's end is then in the tally, so a checkpoint is one number and a tally. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "certify_mpi.h"
#include "cli.h"
#include "commands.h"
#include "mscr/mscr_certify.h"
#include "mscr/mscr_clock.h"
#include "mscr/mscr_design.h"

/* Designs per claimed block: small enough that the ranks finish a round within a block of each other (a design
 * costs about 1-2 ms), large enough that claiming costs nothing in comparison. */
#define CERTIFY_BLOCK_DEFAULT 16
/* Blocks per rank in a round: a round of about 1-2 s per rank between merges, progress lines and checkpoints. */
#define CERTIFY_ROUND_BLOCKS 64
/* Seconds between progress lines. */
#define CERTIFY_PROGRESS_S 1.0

static const char *const certify_help[] = {
    "usage: mscr certify [--phi-set 0,0.1,0.2,0.3,0.4,1] [--voxels 10] [flags]\n"
    "\n"
    "Score every design whose voxels take values from the phi set (values^voxels designs) with the design score of\n"
    "mscr score, and report the best design, the top N, the number of feasible designs and a histogram of the scores\n"
    "(1 degree bins). The answer does not depend on --threads or on the number of MPI ranks (run the same binary\n"
    "under mpirun -np N to share the space between processes or machines).\n"
    "\n"
    "By default every design is scored. With --prune (or --floor-deg) a design that is proven to score below a floor\n"
    "is skipped: no step-1 state up to B2 turns the tip further than B2 sum_i ds^2/EI_i sum_{q>=i} AM_q, and on a\n"
    "branch whose tip angle rises with the field no B1 below a sampled one scores more than its tip angle. --prune\n"
    "takes the floor from a genetic-algorithm run on the same space: the N-th best of the designs it scored, so N\n"
    "designs reach it and the top N is unchanged. Skipped designs are counted (designs_below_floor), not binned:\n"
    "feasible count and histogram then cover the designs scored in full.\n"
    "\n"
    "  --phi-set PHI,...      allowed volume fractions of a voxel (default 0,0.1,0.2,0.3,0.4,1; 1 = rigid magnet)\n"
    "  --voxels N             voxels per design (default 10)\n"
    "  --elements K           finite-difference elements, a multiple of --voxels (default 100)\n"
    SCHEME_HELP
    "  --b2-mT B2             step-2 field [mT] (default 80)\n"
    "  --angle-deg PSI        field direction of both steps [deg] (default 180)\n"
    "  --force-min-N F        lower edge of the force band [N] (default 0.1)\n"
    "  --force-max-N F        upper edge of the force band [N] (default 0.4)\n"
    "  --top N                designs in the top list (default 10)\n"
    "  --prune                skip designs proven to score below the N-th best score that a GA run finds\n"
    "  --prune-seed S         seed of that GA run (default 1)\n"
    "  --floor-deg X          skip designs proven to score below X deg (top entries below X are not certified)\n"
    "  --threads N            OpenMP threads per process (default 0: OMP_NUM_THREADS or all cores)\n"
    "  --checkpoint FILE      write progress to FILE (atomically: temporary file, fsync, rename)\n"
    "  --checkpoint-s S       seconds between checkpoints (default 60)\n"
    "  --resume FILE          continue from a checkpoint written with the same settings (and keep checkpointing to\n"
    "                         it unless --checkpoint names another file); other settings are refused\n"
    "  --block N              designs per work block shared between ranks (default 16)\n"
    "  --schedule S           how MPI ranks share a round: dynamic (default) or static\n"
    "  --progress             print progress (designs/s, ETA) on stderr even when it is not a terminal\n"
    "  --json                 print one JSON object: best {design, score_deg, b1_mT, force_N, index}, top (list of\n"
    "                         the same), designs_total, designs_evaluated, designs_below_floor, designs_feasible,\n"
    "                         designs_failed, floor_deg (null: none), top_certified (top entries at or above the\n"
    "                         floor), histogram {bin_deg, counts, below, above}, the settings, and ranks\n"
    "\n"
    "\n"
#ifdef TOOL_HAVE_MPI
    "This mscr was built with MPI.\n"
#else
    "This mscr was built without MPI: under mpirun every rank would run the whole space on its own.\n"
#endif
    "exit status: 0 done, 1 no design is feasible (the answer is still printed), 2 bad input\n",
    NULL};

/* ----------------------------------------------------------------------------------------------------------------
 * Output
 * ---------------------------------------------------------------------------------------------------------------- */

/* Top entries at or above the floor: a design below it may have been skipped in favour of one listed after it. */
static size_t top_certified(const mscr_certify_space *s, const mscr_certify_tally *t)
{
  size_t n = 0;
  while (n < t->top_len && t->top[n].score >= s->floor)
    n++;
  return n;
}

static void json_entry(json_writer *j, const mscr_certify_space *s, const mscr_certify_entry *e)
{
  double phi[MSCR_CERTIFY_VOXELS_MAX];
  mscr_certify_design(s, e->index, phi, NULL);
  json_numbers(j, "design", phi, s->n_voxels);
  json_number(j, "score_deg", degrees(e->score));
  json_number(j, "b1_mT", e->field1 * MT_PER_T);
  json_number(j, "force_N", e->force);
  json_integer(j, "index", (long long)e->index);
}

static void print_json(const mscr_certify_space *s, const mscr_certify_tally *t, int n_ranks)
{
  json_writer j;
  json_begin(&j, stdout);
  if (t->top_len > 0) {
    json_open_object(&j, "best");
    json_entry(&j, s, &t->top[0]);
    json_close(&j);
  } else {
    json_number(&j, "best", NAN);
  }
  json_open_list(&j, "top");
  for (size_t k = 0; k < t->top_len; ++k) {
    json_open_object(&j, NULL);
    json_entry(&j, s, &t->top[k]);
    json_close(&j);
  }
  json_close(&j);
  json_integer(&j, "designs_total", (long long)mscr_certify_total(s));
  json_integer(&j, "designs_evaluated", (long long)t->evaluated);
  json_integer(&j, "designs_below_floor", (long long)t->below_floor);
  json_number(&j, "floor_deg", s->floor == -INFINITY ? NAN : degrees(s->floor));
  json_integer(&j, "top_certified", (long long)top_certified(s, t));
  json_integer(&j, "designs_feasible", (long long)t->feasible);
  json_integer(&j, "designs_failed", (long long)t->failed);
  json_open_object(&j, "histogram");
  json_number(&j, "bin_deg", MSCR_CERTIFY_BIN_DEG);
  double counts[MSCR_CERTIFY_BINS];
  for (size_t b = 0; b < MSCR_CERTIFY_BINS; ++b)
    counts[b] = (double)t->histogram[b];
  json_numbers(&j, "counts", counts, MSCR_CERTIFY_BINS);
  json_integer(&j, "below", (long long)t->histogram_below);
  json_integer(&j, "above", (long long)t->histogram_above);
  json_close(&j);
  json_numbers(&j, "phi_set", s->values, s->n_values);
  json_integer(&j, "voxels", (long long)s->n_voxels);
  json_integer(&j, "elements", (long long)s->params.elements);
  json_string(&j, "scheme", mscr_scheme_name(s->params.scheme));
  json_number(&j, "b2_mT", s->spec.field2 * MT_PER_T);
  json_number(&j, "angle_deg", degrees(s->spec.field_angle));
  json_number(&j, "force_min_N", s->spec.force_min);
  json_number(&j, "force_max_N", s->spec.force_max);
  json_integer(&j, "ranks", n_ranks);
  json_end(&j);
}

static void print_design_at(const mscr_certify_space *s, uint64_t index)
{
  double phi[MSCR_CERTIFY_VOXELS_MAX];
  mscr_certify_design(s, index, phi, NULL);
  print_phi(phi, s->n_voxels);
}

static void print_human(const mscr_certify_space *s, const mscr_certify_tally *t)
{
  printf("certified over %" PRIu64 " designs (%zu values over %zu voxels, K = %zu, %s, B2 = %g mT, %g deg, force %g "
         "to %g N)\n",
         mscr_certify_total(s), s->n_values, s->n_voxels, s->params.elements, mscr_scheme_name(s->params.scheme),
         s->spec.field2 * MT_PER_T,
         degrees(s->spec.field_angle), s->spec.force_min, s->spec.force_max);
  printf("  evaluated %" PRIu64 ", feasible %" PRIu64 ", failed %" PRIu64 "\n", t->evaluated, t->feasible, t->failed);
  if (s->floor > -INFINITY) {
    printf("  floor %.4f deg: %" PRIu64 " designs proven below it were not scored in full", degrees(s->floor),
           t->below_floor);
    const size_t c = top_certified(s, t);
    if (c < t->top_len) printf("; entries after %zu are below the floor and not certified", c);
    putchar('\n');
  }
  if (t->top_len == 0) {
    printf("  no design is feasible\n");
    return;
  }
  for (size_t k = 0; k < t->top_len; ++k) {
    const mscr_certify_entry *e = &t->top[k];
    printf("  %3zu. %9.4f deg  B1 %8.4f mT  force %.4f N  ", k + 1, degrees(e->score), e->field1 * MT_PER_T, e->force);
    print_design_at(s, e->index);
    putchar('\n');
  }
}

/* ----------------------------------------------------------------------------------------------------------------
 * The command
 * ---------------------------------------------------------------------------------------------------------------- */

typedef struct {
  const char *phi_set, *checkpoint, *resume, *schedule, *scheme;
  size_t voxels, elements, top, threads, block, prune_seed;
  score_args score;
  double checkpoint_s, floor_deg;
  int json, progress, prune;
} certify_args;

/* Parse and check the flags into a space. Returns 0 to go on, or nonzero to stop with *exit_code (0 after --help,
 * or EXIT_BAD_INPUT after an error already printed). */
static int parse(int argc, char **argv, certify_args *a, mscr_certify_space *s, int *exit_code)
{
  *exit_code = EXIT_BAD_INPUT;
  const char *cmd = "certify";
  mscr_params params;
  mscr_params_default(&params);
  memset(a, 0, sizeof *a);
  a->schedule = "dynamic";
  a->voxels = MSCR_DESIGN_DEFAULT_VOXELS;
  a->elements = params.elements;
  a->top = MSCR_CERTIFY_TOP_DEFAULT;
  a->block = CERTIFY_BLOCK_DEFAULT;
  score_args_default(&a->score);
  a->checkpoint_s = 60.0;
  a->prune_seed = 1;
  option options[] = {
      flag(FLAG_PHI_SET, &a->phi_set),
      flag(FLAG_VOXELS, &a->voxels),
      flag(FLAG_ELEMENTS, &a->elements),
      flag(FLAG_SCHEME, &a->scheme),
      SCORE_OPTIONS(&a->score),
      {.name = "--top", .kind = COUNT, .value = &a->top, .min = 1, .max = MSCR_CERTIFY_TOP_MAX},
      {.name = "--prune", .kind = SWITCH, .value = &a->prune},
      {.name = "--prune-seed", .kind = COUNT, .value = &a->prune_seed, .min = 0, .max = 4294967295.0},
      flag_as(FLAG_ANGLE_DEG, "--floor-deg", &a->floor_deg),
      flag(FLAG_THREADS, &a->threads),
      {.name = "--checkpoint", .kind = TEXT, .value = &a->checkpoint},
      {.name = "--checkpoint-s", .kind = POSITIVE, .value = &a->checkpoint_s, .max = 1e9},
      {.name = "--resume", .kind = TEXT, .value = &a->resume},
      {.name = "--block", .kind = COUNT, .value = &a->block, .min = 1, .max = 1u << 20},
      {.name = "--schedule", .kind = TEXT, .value = &a->schedule},
      {.name = "--progress", .kind = SWITCH, .value = &a->progress},
      flag(FLAG_JSON, &a->json),
  };
  command c = {.name = cmd, .help = certify_help, .options = options, .n_options = N_OPTIONS(options)};
  if (options_parse(&c, argc, argv, exit_code)) return 1;
  if (option_given(&c, "--checkpoint-s") && !a->checkpoint && !a->resume)
    return cli_error(cmd, "--checkpoint-s needs --checkpoint FILE or --resume FILE");
  if (strcmp(a->schedule, "dynamic") != 0 && strcmp(a->schedule, "static") != 0)
    return cli_error(cmd, "--schedule must be dynamic or static (got '%s')", a->schedule);
  const int floor_given = option_given(&c, "--floor-deg");
  if (a->prune && floor_given) return cli_error(cmd, "--prune and --floor-deg exclude each other");
  if (option_given(&c, "--prune-seed") && !a->prune) return cli_error(cmd, "--prune-seed needs --prune");

  /* Without --phi-set, the paper's set. */
  double *phi = NULL;
  size_t n = MSCR_MATERIAL_PHI_SET_SIZE;
  char why[256];
  if (a->phi_set && mscr_design_parse_phi_set(a->phi_set, &phi, &n, why, sizeof why) != MSCR_OK)
    return cli_error(cmd, "--phi-set: %s", why);
  if (n > MSCR_CERTIFY_VALUES_MAX) {
    free(phi);
    return cli_error(cmd, "--phi-set has %zu values, more than the %d supported", n, MSCR_CERTIFY_VALUES_MAX);
  }
  mscr_status st = mscr_certify_space_init(s, phi ? phi : mscr_material_phi_set, n, a->voxels, why, sizeof why);
  free(phi);
  if (st != MSCR_OK) return cli_error(cmd, "%s", why);
  s->params.elements = a->elements;
  s->params.scheme = MSCR_SCHEME_DESIGN;
  if (a->scheme && scheme_parse(cmd, a->scheme, &s->params.scheme) != 0) return 1;
  s->top_n = a->top;
  if (score_spec_from(cmd, &a->score, NULL, &s->params, &s->spec) != 0) return 1;
  if (floor_given) s->floor = radians(a->floor_deg);
  if (mscr_certify_space_check(s, why, sizeof why) != MSCR_OK) return cli_error(cmd, "%s", why);
  return 0;
}

static void progress_line(uint64_t done, uint64_t total, uint64_t start, double t0, int final)
{
  const double dt = mscr_clock_seconds() - t0;
  const double rate = dt > 0.0 ? (double)(done - start) / dt : 0.0;
  const double eta = rate > 0.0 ? (double)(total - done) / rate : 0.0;
  fprintf(stderr, "\rcertify: %" PRIu64 " / %" PRIu64 " designs (%.1f%%), %.0f designs/s, ETA %.0f s   %s", done, total,
          100.0 * (double)done / (double)total, rate, eta, final ? "\n" : "");
  fflush(stderr);
}

int cmd_certify(const char *cmd, int argc, char **argv)
{
  ranks r;
  ranks_init(&r, &argc, &argv);
  /* Every rank parses the same flags and would print the same error: rank 0 speaks for all. */
  if (r.rank != 0 && !freopen("/dev/null", "w", stderr)) return EXIT_BAD_INPUT;

  certify_args a;
  mscr_certify_space s;
  int code;
  const int stop = parse(argc, argv, &a, &s, &code);
  mscr_certify_tally *total = NULL, *round = NULL, *tmp = NULL;
  mscr_certify_workers *w = NULL;
  if (stop) goto finish;
  r.dynamic = strcmp(a.schedule, "dynamic") == 0;
  const char *ckpt = a.checkpoint ? a.checkpoint : a.resume;
  const uint64_t n_total = mscr_certify_total(&s);

  total = mscr_certify_tally_alloc(s.top_n);
  round = mscr_certify_tally_alloc(s.top_n);
  tmp = mscr_certify_tally_alloc(s.top_n);
  w = mscr_certify_workers_alloc(&s, (unsigned)a.threads);
  if (!total || !round || !tmp || !w || ranks_open_counter(&r)) {
    code = cli_error(cmd, "out of memory");
    goto finish;
  }

  char why[512], floor_note[256] = "";
  /* The floor is a setting of the run (a checkpoint records it): rank 0 finds it and tells the others. */
  if (a.prune) {
    uint64_t msg[2] = {0, 0}; /* the floor's bits, failed */
    if (r.rank == 0) {
      mscr_ga_params ga;
      mscr_ga_params_default(&ga);
      ga.seed = (unsigned long)a.prune_seed;
      ga.threads = (unsigned)a.threads;
      double floor = -INFINITY;
      size_t scored = 0;
      const double t_ga = mscr_clock_seconds();
      if (mscr_certify_floor_from_ga(&s, &ga, &floor, &scored, why, sizeof why) != MSCR_OK) {
        cli_error(cmd, "--prune: the GA run failed: %s", why);
        msg[1] = 1;
      } else {
        memcpy(&msg[0], &floor, sizeof floor);
        snprintf(floor_note, sizeof floor_note,
                 "certify: floor %.6f deg: the design ranked %zu among the %zu that a GA run (seed %zu) scored in "
                 "%.1f s\n",
                 degrees(floor), s.top_n, scored, a.prune_seed, mscr_clock_seconds() - t_ga);
      }
    }
    ranks_bcast(&r, msg, 2);
    if (msg[1]) {
      code = EXIT_BAD_INPUT;
      goto finish;
    }
    memcpy(&s.floor, &msg[0], sizeof s.floor);
  }

  /* Rank 0 reads the checkpoint and tells the others where to start, or that it was refused. */
  uint64_t start[2] = {0, 0}; /* next index, refused */
  if (a.resume && r.rank == 0) {
    mscr_status st = mscr_certify_checkpoint_load(a.resume, &s, &start[0], total, why, sizeof why);
    if (st != MSCR_OK) {
      cli_error(cmd, "--resume: %s", why);
      start[1] = 1;
    }
  }
  /* A checkpoint that cannot be written is refused before any work: the first one is written now. */
  if (ckpt && r.rank == 0 && !start[1] &&
      mscr_certify_checkpoint_save(ckpt, &s, start[0], total, why, sizeof why) != MSCR_OK) {
    cli_error(cmd, "--checkpoint: %s", why);
    start[1] = 1;
  }
  ranks_bcast(&r, start, 2);
  if (start[1]) {
    code = EXIT_BAD_INPUT;
    goto finish;
  }

  const int show = r.rank == 0 && (a.progress || isatty(STDERR_FILENO));
  if (show) fputs(floor_note, stderr);
  uint64_t next = start[0];
  const uint64_t round_len = (uint64_t)a.block * CERTIFY_ROUND_BLOCKS * (uint64_t)r.size;
  const double t0 = mscr_clock_seconds();
  double last_ckpt = t0, last_progress = t0;
  while (next < n_total) {
    const uint64_t hi = n_total - next > round_len ? next + round_len : n_total;
    ranks_new_round(&r);
    mscr_certify_tally_clear(round);
    for (;;) {
      const uint64_t b = ranks_claim(&r);
      if (b >= (hi - next + a.block - 1) / a.block) break;
      const uint64_t lo = next + b * a.block;
      const uint64_t bhi = hi - lo > a.block ? lo + a.block : hi;
      if (mscr_certify_run(&s, w, lo, bhi, round) != MSCR_OK) {
        code = cli_error(cmd, "internal error: the block [%" PRIu64 ", %" PRIu64 ") was refused", lo, bhi);
        ranks_abort(&r, code);
        goto finish;
      }
    }
    if (ranks_merge(&r, round, total, tmp)) {
      code = cli_error(cmd, "out of memory merging the tallies");
      ranks_abort(&r, code);
      goto finish;
    }
    next = hi;
    if (r.rank != 0) continue;
    const double t = mscr_clock_seconds();
    if (show && (t - last_progress >= CERTIFY_PROGRESS_S || next == n_total)) {
      progress_line(next, n_total, start[0], t0, next == n_total);
      last_progress = t;
    }
    if (ckpt && (t - last_ckpt >= a.checkpoint_s || next == n_total)) {
      if (mscr_certify_checkpoint_save(ckpt, &s, next, total, why, sizeof why) != MSCR_OK)
        fprintf(stderr, "mscr certify: warning: checkpoint not written: %s\n", why);
      last_ckpt = t;
    }
  }

  if (r.rank == 0) {
    if (total->failed > 0)
      fprintf(stderr,
              "mscr certify: warning: the score failed for %" PRIu64 " designs (the first: index %" PRIu64
              "); they are counted neither feasible nor ranked\n",
              total->failed, total->first_failed);
    if (a.json)
      print_json(&s, total, r.size);
    else
      print_human(&s, total);
    fflush(stdout);
  }
  code = total->top_len > 0 || r.rank != 0 ? EXIT_OK : EXIT_NO_SOLUTION;

finish:
  mscr_certify_workers_free(w);
  mscr_certify_tally_free(total);
  mscr_certify_tally_free(round);
  mscr_certify_tally_free(tmp);
  ranks_finish(&r);
  return code;
}
