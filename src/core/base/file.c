/* Atomic file writes (mscr_file.h). */
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mscr/mscr_file.h"
#include "why.h"

/* The mode of a new file; mkstemp makes the temporary file private, and a replaced file keeps its own mode. */
#define FILE_MODE_NEW 0644

static void release(mscr_file_atomic *f)
{
  free(f->path);
  free(f->temp);
  memset(f, 0, sizeof *f);
}

mscr_status mscr_file_atomic_open(mscr_file_atomic *f, const char *path, char *why, size_t why_size)
{
  if (!f) return mscr_why(MSCR_EINVAL, why, why_size, "no file given");
  memset(f, 0, sizeof *f);
  if (!path || !*path) return mscr_why(MSCR_EINVAL, why, why_size, "no file name given");
  static const char suffix[] = ".tmpXXXXXX";
  const size_t n = strlen(path);
  f->path = malloc(n + 1);
  f->temp = malloc(n + sizeof suffix);
  if (!f->path || !f->temp) {
    release(f);
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory writing '%s'", path);
  }
  memcpy(f->path, path, n + 1);
  memcpy(f->temp, path, n);
  memcpy(f->temp + n, suffix, sizeof suffix);
  const int fd = mkstemp(f->temp);
  if (fd < 0) {
    const mscr_status st = mscr_why(MSCR_EIO, why, why_size, "cannot write '%s': %s", path, strerror(errno));
    release(f);
    return st;
  }
  struct stat old;
  const mode_t mode = stat(path, &old) == 0 ? (old.st_mode & 07777) : FILE_MODE_NEW;
  f->out = fchmod(fd, mode) == 0 ? fdopen(fd, "w") : NULL;
  if (!f->out) {
    const mscr_status st = mscr_why(MSCR_EIO, why, why_size, "cannot write '%s': %s", path, strerror(errno));
    close(fd);
    unlink(f->temp);
    release(f);
    return st;
  }
  return MSCR_OK;
}

mscr_status mscr_file_atomic_commit(mscr_file_atomic *f, char *why, size_t why_size)
{
  if (!f || !f->out) return mscr_why(MSCR_EINVAL, why, why_size, "no open file to commit");
  int ok = ferror(f->out) == 0;
  int err = ok ? 0 : EIO;
  if (ok && fflush(f->out) != 0) ok = 0, err = errno;
  if (ok && fsync(fileno(f->out)) != 0) ok = 0, err = errno;
  if (fclose(f->out) != 0 && ok) ok = 0, err = errno;
  f->out = NULL;
  if (ok && rename(f->temp, f->path) != 0) ok = 0, err = errno;
  mscr_status st = MSCR_OK;
  if (!ok) {
    unlink(f->temp);
    st = mscr_why(MSCR_EIO, why, why_size, "cannot write '%s': %s", f->path, strerror(err));
  }
  release(f);
  return st;
}

void mscr_file_atomic_abort(mscr_file_atomic *f)
{
  if (!f) return;
  if (f->out) fclose(f->out);
  if (f->temp) unlink(f->temp);
  release(f);
}

mscr_status mscr_file_write_atomic(const char *path, const void *data, size_t n, char *why, size_t why_size)
{
  if (!data && n > 0) return mscr_why(MSCR_EINVAL, why, why_size, "no data given");
  mscr_file_atomic f;
  mscr_status st = mscr_file_atomic_open(&f, path, why, why_size);
  if (st != MSCR_OK) return st;
  if (n > 0 && fwrite(data, 1, n, f.out) != n) {
    const int err = errno;
    mscr_file_atomic_abort(&f);
    return mscr_why(MSCR_EIO, why, why_size, "cannot write '%s': %s", path, strerror(err));
  }
  return mscr_file_atomic_commit(&f, why, why_size);
}

mscr_status mscr_file_read_text(const char *path, size_t max_bytes, const char *kind, char **text, size_t *size,
                                char *why, size_t why_size)
{
  if (!text || !size) return mscr_why(MSCR_EINVAL, why, why_size, "no place for the file's text given");
  *text = NULL;
  *size = 0;
  if (!path) return mscr_why(MSCR_EINVAL, why, why_size, "no file name given");
  FILE *f = fopen(path, "rb");
  if (!f) return mscr_why(MSCR_EIO, why, why_size, "cannot open '%s': %s", path, strerror(errno));
  char *buf = max_bytes < SIZE_MAX ? malloc(max_bytes + 1) : NULL;
  if (!buf) {
    fclose(f);
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory reading '%s'", path);
  }
  const size_t n = fread(buf, 1, max_bytes + 1, f);
  const int error = ferror(f), saved_errno = errno;
  fclose(f);
  if (error) {
    free(buf);
    return mscr_why(MSCR_EIO, why, why_size, "cannot read '%s': %s", path, strerror(saved_errno));
  }
  if (n > max_bytes) {
    free(buf);
    return mscr_why(MSCR_EFORMAT, why, why_size, "'%s' is larger than %zu bytes: not a %s", path, max_bytes, kind);
  }
  buf[n] = '\0';
  *text = buf;
  *size = n;
  return MSCR_OK;
}
