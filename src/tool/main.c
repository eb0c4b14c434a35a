/* mscr: field planning of magnetic soft continuum robots from the command line. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "cli.h"
#include "commands.h"

/* Kept equal to <version> in package.xml. */
#define TOOL_VERSION "0.1.0"

typedef struct {
  const char *name;
  int (*run)(const char *cmd, int argc, char **argv);
  const char *summary;
} subcommand;

/* A row of the table by field name, the entry point named after the command. */
#define SUBCOMMAND(name_, summary_)                                                                                    \
  {                                                                                                                    \
    .name = #name_, .run = cmd_##name_, .summary = summary_                                                            \
  }

static const subcommand subcommands[] = {
    SUBCOMMAND(shape, "free-tip equilibrium in a uniform field (step 1)"),
    SUBCOMMAND(contact, "tip pinned where step 1 left it, field raised: the contact force (step 2)"),
    SUBCOMMAND(score, "the design score: largest tip angle with the contact force in the clinical band"),
    SUBCOMMAND(reach, "the field (B1, psi) that puts the tip on a target point"),
    SUBCOMMAND(force, "the field B2 that presses on the wall with a given force"),
    SUBCOMMAND(equilibria, "every free-tip equilibrium at a field, with its stability in and out of the plane"),
    SUBCOMMAND(design, "optimise a design with the paper's genetic algorithm"),
    SUBCOMMAND(plot, "SVG figures of a design: voxels, centerlines, contact force"),
    SUBCOMMAND(certify, "the best design of a discrete space, certified by scoring every design"),
    SUBCOMMAND(workspace, "where the tip can reach, and where it can still press with the minimum force"),
    SUBCOMMAND(path, "a path of fields from the current state to a goal that stays stable in 3-D"),
    SUBCOMMAND(currents, "the coil currents of a navigation system that make a field at a point"),
    SUBCOMMAND(field, "the field and gradient at a point that a navigation system's coil currents make"),
};

static const size_t n_subcommands = sizeof subcommands / sizeof subcommands[0];

static void usage(FILE *out)
{
  fputs("usage: mscr <command> [flags]    (mscr <command> --help for its flags)\n"
        "\n"
        "Field planning of magnetic soft continuum robots (magnetic catheters): the rod's shape in a uniform field,\n"
        "its contact force on a wall, the design score, and the fields that reach a target or press with a force.\n"
        "The coil currents of an electromagnetic navigation system that make a field, and the field of currents.\n"
        "Fields on the command line are in mT, angles in degrees, lengths in m, forces in N, currents in A.\n"
        "\n"
        "commands:\n",
        out);
  for (size_t k = 0; k < n_subcommands; ++k)
    fprintf(out, "  %-10s %s\n", subcommands[k].name, subcommands[k].summary);
  fputs("\n"
        "  --help     this text\n"
        "  --version  the version of mscr\n"
        "\n"
        "exit status: 0 success, 1 no solution (the answer is still printed), 2 bad input (one line on stderr)\n",
        out);
}

/* A full disk or a closed pipe shows only when stdout is flushed: an answer that did not reach its reader is a
 * failure, not a success. */
static int finish(const char *cmd, int code)
{
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, "mscr%s%s: cannot write to standard output: %s\n", cmd ? " " : "", cmd ? cmd : "", strerror(errno));
    return code == EXIT_OK ? EXIT_NO_SOLUTION : code;
  }
  return code;
}

int main(int argc, char **argv)
{
  /* GSL's default handler aborts the process; every status is checked instead. */
  gsl_set_error_handler_off();

  if (argc < 2) {
    usage(stderr);
    return EXIT_BAD_INPUT;
  }
  const char *name = argv[1];
  if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0 || strcmp(name, "help") == 0) {
    usage(stdout);
    return finish(NULL, EXIT_OK);
  }
  if (strcmp(name, "--version") == 0) {
    printf("mscr %s\n", TOOL_VERSION);
    return finish(NULL, EXIT_OK);
  }
  for (size_t k = 0; k < n_subcommands; ++k)
    if (strcmp(name, subcommands[k].name) == 0)
      return finish(subcommands[k].name, subcommands[k].run(subcommands[k].name, argc - 2, argv + 2));
  return cli_error(NULL, "unknown command '%s' (see mscr --help)", name);
}
