/* A minimal test harness for the core's C tests: checks count, print what failed with file and line, and the program
 * exits non-zero when any check failed. */
#ifndef MSCR_TEST_H
#define MSCR_TEST_H

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_rod.h"
#include "mscr/mscr_status.h"

static int mscr_test_checks, mscr_test_failures;

#define CHECK(cond)                                                                                                    \
  do {                                                                                                                 \
    mscr_test_checks++;                                                                                                \
    if (!(cond)) {                                                                                                     \
      mscr_test_failures++;                                                                                            \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);                                         \
    }                                                                                                                  \
  } while (0)

/* A check with a printf-style explanation printed on failure. */
#define CHECK_MSG(cond, ...)                                                                                           \
  do {                                                                                                                 \
    mscr_test_checks++;                                                                                                \
    if (!(cond)) {                                                                                                     \
      mscr_test_failures++;                                                                                            \
      fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond);                                         \
      fprintf(stderr, __VA_ARGS__);                                                                                    \
      fputc('\n', stderr);                                                                                             \
    }                                                                                                                  \
  } while (0)

/* |a - b| <= tol, with both values printed on failure. */
#define CHECK_NEAR(a, b, tol)                                                                                          \
  do {                                                                                                                 \
    const double mscr_a_ = (a), mscr_b_ = (b), mscr_t_ = (tol);                                                        \
    mscr_test_checks++;                                                                                                \
    if (!(fabs(mscr_a_ - mscr_b_) <= mscr_t_)) {                                                                       \
      mscr_test_failures++;                                                                                            \
      fprintf(stderr, "%s:%d: %s = %.15g, %s = %.15g, differ by %.3g > %.3g\n", __FILE__, __LINE__, #a, mscr_a_, #b,   \
              mscr_b_, fabs(mscr_a_ - mscr_b_), mscr_t_);                                                              \
    }                                                                                                                  \
  } while (0)

/* The status of a call, with its name printed on failure. */
#define CHECK_STATUS(call, expected)                                                                                   \
  do {                                                                                                                 \
    const int mscr_s_ = (int)(call), mscr_e_ = (int)(expected);                                                        \
    mscr_test_checks++;                                                                                                \
    if (mscr_s_ != mscr_e_) {                                                                                          \
      mscr_test_failures++;                                                                                            \
      fprintf(stderr, "%s:%d: %s returned %d (%s), expected %d (%s)\n", __FILE__, __LINE__, #call, mscr_s_,            \
              mscr_strerror((mscr_status)mscr_s_), mscr_e_, mscr_strerror((mscr_status)mscr_e_));                      \
    }                                                                                                                  \
  } while (0)

/* The repository's root: the build passes the sources by their absolute paths, and this header sits three levels
 * below the root (test/core/), as the tests do. */
static inline const char *mscr_test_source_dir(void)
{
  static char dir[1024];
  snprintf(dir, sizeof dir, "%s", __FILE__);
  for (int up = 0; up < 3; ++up) {
    char *slash = strrchr(dir, '/');
    if (!slash) return ".";
    *slash = '\0';
  }
  return dir;
}

static int mscr_test_report(const char *name)
{
  printf("%s: %d checks, %d failed\n", name, mscr_test_checks, mscr_test_failures);
  return mscr_test_failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

/* The entries of directory dir other than "." and "..": a failed write must leave none behind. */
static inline int mscr_test_count_files(const char *dir)
{
  DIR *d = opendir(dir);
  int n = 0;
  for (struct dirent *e; d && (e = readdir(d));)
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) ++n;
  if (d) closedir(d);
  return n;
}

/* The default design of the tests, written once: the paper's optimum (config/default.yaml), ten volume fractions,
 * clamp first. An initializer: `static const double OPTIMUM[10] = MSCR_TEST_DEFAULT_DESIGN;`, or a row of a table of
 * designs. It is the paper's figure written by hand, not the core's mscr_design_default_phi: test_design checks the
 * core's default against it. */
#define MSCR_TEST_DEFAULT_DESIGN                                                                                       \
  {                                                                                                                    \
    0.2, 0, 1, 1, 1, 0, 1, 0, 1, 1                                                                                     \
  }

/* One degree in radians: 30.0 * DEG is 30 degrees. */
#define DEG (M_PI / 180.0)

/* The spring [N m] of joint i of a plain rod (between element i - 1, or the clamp, and element i) in the scheme, by
 * the scheme's definition and from the elements' EI alone, for the brute-force energies of the tests: the paper's
 * EI_i / ds; the second order's two half elements in series, half an element at the clamp; INFINITY when rigid. Not
 * the rod's own joints (mscr_rod.bending), which the tests check against it. */
static inline double mscr_test_joint_spring(const mscr_rod *rod, size_t i, mscr_scheme scheme)
{
  const double ds = rod->ds;
  if (scheme == MSCR_SCHEME_PAPER) return rod->stiffness[i] / ds;
  const double series = 0.5 * ds / rod->stiffness[i] + (i > 0 ? 0.5 * ds / rod->stiffness[i - 1] : 0.0);
  return series == 0.0 ? INFINITY : 1.0 / series;
}

#endif /* MSCR_TEST_H */
