/* mscr_file.h: an atomic write replaces the file whole and keeps its mode, a new file gets 0644, an aborted or failed
 * write leaves the old file and no temporary behind; and mscr_clock.h's clock runs forward in seconds. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "mscr/mscr_clock.h"
#include "mscr/mscr_file.h"
#include "mscr_test.h"

static char dir[256];

static int count_files(void) { return mscr_test_count_files(dir); }

static int file_is(const char *path, const char *text)
{
  char buf[256] = "";
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  const size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = '\0';
  return strcmp(buf, text) == 0;
}

static void test_atomic(void)
{
  char path[512], why[512] = "";
  snprintf(path, sizeof path, "%s/out.txt", dir);
  CHECK_MSG(mscr_file_write_atomic(path, "one\n", 4, why, sizeof why) == MSCR_OK, "%s", why);
  struct stat st;
  CHECK(file_is(path, "one\n") && stat(path, &st) == 0 && (st.st_mode & 07777) == 0644);
  CHECK(count_files() == 1);

  /* A replaced file keeps its mode. */
  chmod(path, 0600);
  mscr_file_atomic f;
  CHECK_MSG(mscr_file_atomic_open(&f, path, why, sizeof why) == MSCR_OK && f.out, "%s", why);
  fputs("two\n", f.out);
  CHECK_MSG(file_is(path, "one\n"), "the old file stays until the commit");
  CHECK_MSG(count_files() == 2, "the temporary file lies beside the final one");
  CHECK_MSG(mscr_file_atomic_commit(&f, why, sizeof why) == MSCR_OK && !f.out && !f.path, "%s", why);
  CHECK(file_is(path, "two\n") && stat(path, &st) == 0 && (st.st_mode & 07777) == 0600);
  CHECK(count_files() == 1);

  /* Abort: the old file stays, the temporary goes. */
  CHECK(mscr_file_atomic_open(&f, path, why, sizeof why) == MSCR_OK);
  fputs("three\n", f.out);
  mscr_file_atomic_abort(&f);
  CHECK(file_is(path, "two\n") && count_files() == 1);
  mscr_file_atomic_abort(&f); /* an empty one is a no-op */

  /* A write error before the commit: nothing replaced. The stream is made to fail by reading from it. */
  CHECK(mscr_file_atomic_open(&f, path, why, sizeof why) == MSCR_OK);
  fputs("four\n", f.out);
  (void)fgetc(f.out);
  CHECK_MSG(mscr_file_atomic_commit(&f, why, sizeof why) == MSCR_EIO && strstr(why, "out.txt"), "%s", why);
  CHECK(file_is(path, "two\n") && count_files() == 1);

  /* Refusals, each with a sentence naming the path. */
  char missing[512];
  snprintf(missing, sizeof missing, "%s/no/such/dir.txt", dir);
  CHECK_MSG(mscr_file_write_atomic(missing, "x", 1, why, sizeof why) == MSCR_EIO && strstr(why, "no/such/dir.txt"),
            "%s", why);
  CHECK_STATUS(mscr_file_atomic_open(&f, "", why, sizeof why), MSCR_EINVAL);
  CHECK_STATUS(mscr_file_atomic_open(&f, NULL, why, sizeof why), MSCR_EINVAL);
  CHECK_STATUS(mscr_file_atomic_open(NULL, path, why, sizeof why), MSCR_EINVAL);
  CHECK_STATUS(mscr_file_atomic_commit(&f, why, sizeof why), MSCR_EINVAL);
  CHECK_STATUS(mscr_file_write_atomic(path, NULL, 3, why, sizeof why), MSCR_EINVAL);
  /* A directory in the way of the rename. */
  char sub[512];
  snprintf(sub, sizeof sub, "%s/sub", dir);
  mkdir(sub, 0755);
  CHECK_MSG(mscr_file_write_atomic(sub, "x", 1, why, sizeof why) == MSCR_EIO, "%s", why);
  rmdir(sub);
  CHECK(count_files() == 1);
  /* Zero bytes make an empty file. */
  CHECK(mscr_file_write_atomic(path, NULL, 0, why, sizeof why) == MSCR_OK && file_is(path, ""));
  unlink(path);
}

static void test_clock(void)
{
  const double t0 = mscr_clock_seconds();
  const struct timespec pause = {0, 20 * 1000 * 1000};
  nanosleep(&pause, NULL);
  const double t1 = mscr_clock_seconds();
  /* Only a lower bound: the sleep lasts at least 20 ms, so the clock counts seconds, not milliseconds. */
  CHECK_MSG(t1 - t0 >= 0.0195, "%g s", t1 - t0);
  double last = t1;
  for (int k = 0; k < 1000; ++k) {
    const double t = mscr_clock_seconds();
    if (t < last) {
      CHECK_MSG(t >= last, "the clock went back from %.9f to %.9f", last, t);
      break;
    }
    last = t;
  }
}

int main(void)
{
  snprintf(dir, sizeof dir, "/tmp/test_file_XXXXXX");
  if (!mkdtemp(dir)) {
    perror("mkdtemp");
    return 2;
  }
  test_atomic();
  test_clock();
  rmdir(dir);
  return mscr_test_report("test_file");
}
