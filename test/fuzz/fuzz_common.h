/* Shared by the fuzz targets: a private temporary file that holds each input, for loaders that take a path, and a
 * check that stops the run when a property of the code under test does not hold. */
#ifndef MSCR_FUZZ_COMMON_H
#define MSCR_FUZZ_COMMON_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* A violated property is a finding like a crash: libFuzzer saves the input that caused it. */
#define FUZZ_REQUIRE(cond)                                                                                             \
  do {                                                                                                                 \
    if (!(cond)) {                                                                                                     \
      fprintf(stderr, "%s:%d: property failed: %s\n", __FILE__, __LINE__, #cond);                                      \
      abort();                                                                                                         \
    }                                                                                                                  \
  } while (0)

/* A file name of this process under TMPDIR, created once (size is the buffer's). */
static inline void fuzz_temp_path(char *path, size_t size, const char *stem)
{
  const char *dir = getenv("TMPDIR");
  snprintf(path, size, "%s/%s-XXXXXX", dir && *dir ? dir : "/tmp", stem);
  const int fd = mkstemp(path);
  FUZZ_REQUIRE(fd >= 0);
  close(fd);
}

/* Replace the file's contents with the n bytes of data. */
static inline void fuzz_write_file(const char *path, const uint8_t *data, size_t n)
{
  FILE *f = fopen(path, "wb");
  FUZZ_REQUIRE(f != NULL);
  FUZZ_REQUIRE(fwrite(data, 1, n, f) == n);
  FUZZ_REQUIRE(fclose(f) == 0);
}

/* The input as a NUL-terminated string (freed by the caller); an embedded NUL ends it early, as in argv. */
static inline char *fuzz_string(const uint8_t *data, size_t n)
{
  char *s = (char *)malloc(n + 1); /* the cast for the C++ targets */
  FUZZ_REQUIRE(s != NULL);
  memcpy(s, data, n);
  s[n] = '\0';
  return s;
}

/* A failure's sentence: there is one, and it is one line. */
static inline void fuzz_require_sentence(const char *why)
{
  FUZZ_REQUIRE(why[0] != '\0');
  FUZZ_REQUIRE(strchr(why, '\n') == NULL);
}

#endif /* MSCR_FUZZ_COMMON_H */
