/* mscr currents and mscr field: the navigation system's backward and forward models at a point. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "commands.h"
#include "navigation.h"

/* Room for one reason sentence from the library. */
#define WHY_MAX 1024

static const char *const currents_help[] = {
    "usage: mscr currents --system FILE --at-m X,Y,Z --field-mT BX,BY,BZ [flags]\n"
    "\n"
    "The coil currents that make the field B at the point p: the minimum-norm currents, or, when they break a\n"
    "limit, other currents that make the same field within the limits (a system of more than three coils has\n"
    "room for them). Beyond the limits, the largest feasible field along B's direction is given instead.\n"
    "\n",
    SYSTEM_HELP, LIMITS_HELP,
    "  --at-m X,Y,Z           the point p in the system's frame [m]\n"
    "  --field-mT BX,BY,BZ    the field wanted at p, in the system's frame [mT]\n"
    "  --zero-gradient        also make the field's gradient zero at p (systems of 8 or more coils)\n"
    "  --json                 print one JSON object: feasible, currents_A (in the order of coil_names; null when\n"
    "                         beyond the limits), field_vector_mT (the forward model of those currents, [x, y, z]),\n"
    "                         gradient_mT_per_m (dBx/dx, dBx/dy, dBx/dz, dBy/dy, dBy/dz), max_field_mT (the\n"
    "                         largest feasible field along B's direction), max_currents_A (null without limits),\n"
    "                         requested_field_mT, at_m, zero_gradient, system, coil_names, in_workspace (and\n"
    "                         warning when p is outside the calibration's workspace, message when beyond the limits)\n"
    "\n"
    "exit status: 0 the currents were found; 1 the field is beyond the coils' limits (one line on stderr gives the\n"
    "largest feasible field, and the answer is still printed); 2 bad input or a bad file\n",
    NULL};

static const char *const field_help[] = {
    "usage: mscr field --system FILE --currents-A I1,I2,... --at-m X,Y,Z [flags]\n"
    "\n"
    "The field and its gradient at the point p that the coil currents make (the forward model; the offsets of the\n"
    "calibration included).\n"
    "\n",
    SYSTEM_HELP,
    "  --currents-A I1,I2,... one current per coil [A], in the order of the calibration's Coil_List\n"
    "  --at-m X,Y,Z           the point p in the system's frame [m]\n"
    "  --json                 print one JSON object: field_vector_mT ([x, y, z]), gradient_mT_per_m (dBx/dx, dBx/dy,\n"
    "                         dBx/dz, dBy/dy, dBy/dz), currents_A, at_m, system, coil_names, in_workspace (and\n"
    "                         warning when p is outside the calibration's workspace)\n"
    "\n"
    "exit status: 0 the field was computed; 2 bad input or a bad file\n",
    NULL};

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

static void print_point(const char *what, const double p[3], const char *unit, double scale)
{
  printf("%s(%.6g, %.6g, %.6g) %s", what, p[0] * scale, p[1] * scale, p[2] * scale, unit);
}

int cmd_currents(const char *cmd, int argc, char **argv)
{
  const char *system_path = NULL, *limits_path = NULL, *at_text = NULL, *field_text = NULL;
  int zero_gradient = 0, json = 0;
  option options[] = {
      flag(FLAG_SYSTEM, &system_path),
      flag(FLAG_LIMITS, &limits_path),
      flag(FLAG_AT_M, &at_text),
      /* A vector here, where the other commands take a magnitude with --angle-deg. */
      {.name = "--field-mT", .kind = TEXT, .value = &field_text},
      {.name = "--zero-gradient", .kind = SWITCH, .value = &zero_gradient},
      flag(FLAG_JSON, &json),
  };
  command c = {.name = cmd,
               .help = currents_help,
               .options = options,
               .n_options = N_OPTIONS(options),
               .required = REQUIRED("--system FILE", "--at-m X,Y,Z", "--field-mT BX,BY,BZ")};
  int code;
  if (options_parse(&c, argc, argv, &code)) return code;
  double p[3], b[3];
  if ((code = point_parse(cmd, "--at-m", at_text, p)) != 0) return code;
  if ((code = field_vector_parse(cmd, "--field-mT", field_text, b)) != 0) return code;
  mscr_system *s;
  if ((code = system_open(cmd, system_path, limits_path, &s)) != 0) return code;

  const size_t n = mscr_system_coil_count(s);
  double *currents = calloc(n ? n : 1, sizeof *currents);
  double *max_currents = calloc(n ? n : 1, sizeof *max_currents);
  if (!currents || !max_currents) {
    free(currents);
    free(max_currents);
    mscr_system_free(s);
    return status_error(cmd, MSCR_ENOMEM, NULL, status_message(MSCR_ENOMEM));
  }
  for (size_t k = 0; k < n; ++k)
    max_currents[k] = mscr_system_max_current(s, k);
  char why[WHY_MAX] = "", warning[WHY_MAX];
  double max_field = NAN;
  const mscr_status st = mscr_system_currents(s, p, b, zero_gradient, currents, &max_field, why, sizeof why);
  const int feasible = st == MSCR_OK;
  if (!feasible && st != MSCR_ECURRENT) {
    free(currents);
    free(max_currents);
    mscr_system_free(s);
    return status_error(cmd, st, "the currents could not be found", why);
  }
  const double field = norm3(b);
  /* The zero field has no direction to look along. */
  if (!(field > 0.0)) max_field = NAN;
  double made[3] = {NAN, NAN, NAN}, gradient[5] = {NAN, NAN, NAN, NAN, NAN};
  if (feasible)
    mscr_system_field(s, p, currents, made, gradient);
  else
    for (size_t k = 0; k < n; ++k)
      currents[k] = NAN;
  const int outside = workspace_warning(s, p, warning, sizeof warning);
  char message[WHY_MAX] = "";
  if (!feasible)
    snprintf(message, sizeof message,
             "%.6g mT along (%.6g, %.6g, %.6g) at (%g, %g, %g) m is beyond the coils of '%s': the largest feasible "
             "field along it is %.6g mT",
             field * MT_PER_T, b[0] / field, b[1] / field, b[2] / field, p[0], p[1], p[2], mscr_system_name(s),
             max_field * MT_PER_T);

  if (json) {
    json_writer j;
    json_begin(&j, stdout);
    json_bool(&j, "feasible", feasible);
    if (feasible)
      json_numbers(&j, "currents_A", currents, n);
    else
      json_number(&j, "currents_A", NAN);
    json_field_and_gradient(&j, made, gradient);
    json_number(&j, "max_field_mT", max_field * MT_PER_T);
    json_numbers(&j, "max_currents_A", max_currents, n);
    double requested[3] = {b[0] * MT_PER_T, b[1] * MT_PER_T, b[2] * MT_PER_T};
    json_numbers(&j, "requested_field_mT", requested, 3);
    json_numbers(&j, "at_m", p, 3);
    json_bool(&j, "zero_gradient", zero_gradient);
    json_system(&j, s);
    json_bool(&j, "in_workspace", !outside);
    if (outside) json_string(&j, "warning", warning);
    if (!feasible) json_string(&j, "message", message);
    json_end(&j);
  } else {
    print_point("currents for ", b, "mT", MT_PER_T);
    print_point(" at ", p, "m", 1.0);
    printf(" on '%s' (%zu coil%s%s)\n", mscr_system_name(s), n, n == 1 ? "" : "s",
           zero_gradient ? ", zero gradient" : "");
    if (outside) printf("  warning: %s\n", warning);
    if (feasible) {
      for (size_t k = 0; k < n; ++k) {
        printf("  %-10s %.6g A", mscr_system_coil_name(s, k), currents[k]);
        if (isfinite(max_currents[k])) printf("  (limit %g A)", max_currents[k]);
        putchar('\n');
      }
      print_field_and_gradient(made, gradient);
      if (field > 0.0) printf("  the largest feasible field along it is %.6g mT\n", max_field * MT_PER_T);
    } else {
      printf("  beyond the coils: the largest feasible field along it is %.6g mT\n", max_field * MT_PER_T);
    }
  }
  free(currents);
  free(max_currents);
  mscr_system_free(s);
  if (feasible) return EXIT_OK;
  /* The answer is printed; the one line on stderr says why there are no currents. */
  status_error(cmd, MSCR_ECURRENT, NULL, message);
  return status_exit_code(MSCR_ECURRENT);
}

int cmd_field(const char *cmd, int argc, char **argv)
{
  const char *system_path = NULL, *at_text = NULL, *currents_text = NULL;
  int json = 0;
  option options[] = {
      flag(FLAG_SYSTEM, &system_path),
      flag(FLAG_CURRENTS_A, &currents_text),
      flag(FLAG_AT_M, &at_text),
      flag(FLAG_JSON, &json),
  };
  command c = {.name = cmd,
               .help = field_help,
               .options = options,
               .n_options = N_OPTIONS(options),
               .required = REQUIRED("--system FILE", "--currents-A I1,I2,...", "--at-m X,Y,Z")};
  int code;
  if (options_parse(&c, argc, argv, &code)) return code;
  double p[3];
  if ((code = point_parse(cmd, "--at-m", at_text, p)) != 0) return code;
  mscr_system *s;
  if ((code = system_open(cmd, system_path, NULL, &s)) != 0) return code;
  const size_t n = mscr_system_coil_count(s);
  double *currents = calloc(n ? n : 1, sizeof *currents);
  if (!currents) {
    mscr_system_free(s);
    return status_error(cmd, MSCR_ENOMEM, NULL, status_message(MSCR_ENOMEM));
  }
  if ((code = currents_parse(cmd, "--currents-A", currents_text, s, currents)) != 0) {
    free(currents);
    mscr_system_free(s);
    return code;
  }
  double b[3], g[5];
  mscr_system_field(s, p, currents, b, g);
  if (!(isfinite(b[0]) && isfinite(b[1]) && isfinite(b[2]))) {
    free(currents);
    code = cli_error(cmd, "the field of '%s' is undefined at (%g, %g, %g) m (--at-m): a source of its calibration "
                          "sits there",
                     mscr_system_name(s), p[0], p[1], p[2]);
    mscr_system_free(s);
    return code;
  }
  char warning[WHY_MAX];
  const int outside = workspace_warning(s, p, warning, sizeof warning);
  if (json) {
    json_writer j;
    json_begin(&j, stdout);
    json_field_and_gradient(&j, b, g);
    json_numbers(&j, "currents_A", currents, n);
    json_numbers(&j, "at_m", p, 3);
    json_system(&j, s);
    json_bool(&j, "in_workspace", !outside);
    if (outside) json_string(&j, "warning", warning);
    json_end(&j);
  } else {
    print_point("field at ", p, "m", 1.0);
    printf(" on '%s' of the currents [", mscr_system_name(s));
    for (size_t k = 0; k < n; ++k)
      printf("%s%g", k ? ", " : "", currents[k]);
    printf("] A\n");
    if (outside) printf("  warning: %s\n", warning);
    print_field_and_gradient(b, g);
  }
  free(currents);
  mscr_system_free(s);
  return EXIT_OK;
}
