/* Files written whole or not at all: the text goes to a temporary file beside the final path, which is flushed to
 * disk and renamed onto the path when complete, so that a crash or a failed write leaves the old file (or none), never
 * half of the new one. Used for design files, certify checkpoints and the tool's figures and histories. */
#ifndef MSCR_FILE_H
#define MSCR_FILE_H

#include <stddef.h>
#include <stdio.h>

#include "mscr/mscr_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* An output file being written. The temporary file is PATH.tmpXXXXXX (made by mkstemp, so that two writers never
 * share one); the final file keeps the permission bits of the file it replaces, or gets 0644. */
typedef struct {
  FILE *out;  /* write the contents here between open and commit */
  char *path; /* the final path (owned) */
  char *temp; /* the temporary path beside it (owned) */
} mscr_file_atomic;

/* Create the temporary file beside path. MSCR_OK, or MSCR_EIO (the directory is missing or not writable, ...),
 * MSCR_EINVAL (no path) or MSCR_ENOMEM with a sentence naming path in why; f is then empty and needs no abort. */
mscr_status mscr_file_atomic_open(mscr_file_atomic *f, const char *path, char *why, size_t why_size);

/* Flush, sync and close the temporary file and rename it onto the final path. MSCR_OK, or MSCR_EIO with a sentence
 * in why (an earlier write failed, the disk is full, a directory is in the way, ...), the temporary file removed and
 * the final path as it was; MSCR_EINVAL for an f that is not open. f is empty afterwards either way. */
mscr_status mscr_file_atomic_commit(mscr_file_atomic *f, char *why, size_t why_size);

/* Close and remove the temporary file, leaving the final path as it was; an empty f is a no-op. */
void mscr_file_atomic_abort(mscr_file_atomic *f);

/* The whole file at path, read into a new NUL-terminated buffer (*text, freed with free(); *size its length without
 * the NUL): MSCR_OK, or MSCR_EIO (cannot open or read), MSCR_ENOMEM, or MSCR_EFORMAT when it is larger than max_bytes
 * ("'PATH' is larger than MAX bytes: not a KIND", kind naming what the file should be), each with a sentence naming
 * path; *text is NULL on failure. For the readers of design, calibration and limits files. */
mscr_status mscr_file_read_text(const char *path, size_t max_bytes, const char *kind, char **text, size_t *size,
                                char *why, size_t why_size);

/* Write the n bytes at data to path atomically (open, write, commit). Statuses as above. */
mscr_status mscr_file_write_atomic(const char *path, const void *data, size_t n, char *why, size_t why_size);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_FILE_H */
