#include "error.h"

#include <stdarg.h>
#include <stdio.h>

/* Longest error line; a longer message (a pasted file name, say) is cut, never split over lines. */
#define ERROR_LINE_MAX 1024

int cli_error(const char *cmd, const char *fmt, ...)
{
  char line[ERROR_LINE_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  for (char *p = line; *p; ++p)
    if (*p == '\n' || *p == '\r') *p = ' ';
  if (cmd && *cmd)
    fprintf(stderr, "mscr %s: %s\n", cmd, line);
  else
    fprintf(stderr, "mscr: %s\n", line);
  return EXIT_BAD_INPUT;
}

int output_error(const char *cmd, const char *flag, const char *why)
{
  cli_error(cmd, "%s: %s", flag, why);
  return EXIT_NO_SOLUTION;
}

/* Every status of mscr_status.h, by value. */
static const struct {
  int exit_code;
  int bad_input; /* the call's why sentence names the bad value */
} status_table[] = {
    [MSCR_OK] = {.exit_code = EXIT_OK},
    [MSCR_EINVAL] = {.exit_code = EXIT_BAD_INPUT, .bad_input = 1},
    [MSCR_ENOMEM] = {.exit_code = EXIT_NO_SOLUTION},
    [MSCR_EMAXITER] = {.exit_code = EXIT_NO_SOLUTION},
    [MSCR_EFOLD] = {.exit_code = EXIT_NO_SOLUTION},
    [MSCR_EFIELD] = {.exit_code = EXIT_BAD_INPUT, .bad_input = 1},
    [MSCR_EUNREACHABLE] = {.exit_code = EXIT_NO_SOLUTION},
    [MSCR_EUNATTAINABLE] = {.exit_code = EXIT_NO_SOLUTION},
    [MSCR_ESINGULAR] = {.exit_code = EXIT_NO_SOLUTION},
    [MSCR_EIO] = {.exit_code = EXIT_NO_SOLUTION},
    [MSCR_EFORMAT] = {.exit_code = EXIT_NO_SOLUTION},
    [MSCR_ECANCELED] = {.exit_code = EXIT_NO_SOLUTION},
    [MSCR_EUNSAFE] = {.exit_code = EXIT_NO_SOLUTION},
    [MSCR_ECURRENT] = {.exit_code = EXIT_NO_SOLUTION},
};

/* A status added to mscr_status.h after MSCR_ECURRENT needs its row here. */
_Static_assert(sizeof status_table / sizeof status_table[0] == MSCR_ECURRENT + 1, "a status without a row");

/* A status outside the table (a value no function returns) is a failure without an answer. */
static int in_table(mscr_status status) { return (unsigned)status < sizeof status_table / sizeof status_table[0]; }

int status_exit_code(mscr_status status)
{
  return in_table(status) ? status_table[status].exit_code : EXIT_NO_SOLUTION;
}

const char *status_message(mscr_status status) { return mscr_strerror(status); }

int status_error(const char *cmd, mscr_status status, const char *what, const char *why)
{
  if (in_table(status) && status_table[status].bad_input) return cli_error(cmd, "%s", why);
  if (what)
    cli_error(cmd, "%s: %s", what, why);
  else
    cli_error(cmd, "%s", why);
  return status_exit_code(status);
}
