/* Status codes returned by every mscr function that can fail. */
#ifndef MSCR_STATUS_H
#define MSCR_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* Zero is success; the other values say why a call did not produce its answer.
 * Library code never exits, aborts or prints: it returns one of these. This holds with GSL's default error handler
 * (which aborts) as well as with any other: the library changes no GSL setting, and none of its GSL calls can reach
 * the handler (test/core/test_no_abort.c keeps the default handler and drives them to their edges). */
/* One rule for fields, in every function: a field (or a field limit of a spec) that is finite, in its domain and
 * above the configured maximum (mscr_params.max_field) is MSCR_EFIELD; a NaN, infinite or negative field, or one
 * outside its domain for another reason (a B2 below B1, a spec's limit that is not positive), is MSCR_EINVAL.
 * Functions that take a why buffer put a sentence in it for every MSCR_EINVAL and MSCR_EFIELD they return. */
typedef enum {
  MSCR_OK = 0,
  MSCR_EINVAL,        /* an argument is invalid (NaN, infinite, out of range, wrong size) */
  MSCR_ENOMEM,        /* an allocation failed */
  MSCR_EMAXITER,      /* Newton or continuation did not converge within its limits */
  MSCR_EFOLD,         /* the loading branch ends at a fold before the requested field */
  MSCR_EFIELD,        /* a finite field above the configured maximum was requested (see the rule above) */
  MSCR_EUNREACHABLE,  /* no field within the limit puts the tip on the target */
  MSCR_EUNATTAINABLE, /* no field within the limit gives the requested contact force */
  MSCR_ESINGULAR,     /* the pinned system is singular where it starts: a straight rod pressed along its axis
                         carries an axial force that the inextensible model leaves undetermined */
  MSCR_EIO,           /* a file could not be read or written */
  MSCR_EFORMAT,       /* a file is not in the expected format */
  MSCR_ECANCELED,     /* the caller asked a long computation to stop before it finished (no result) */
  MSCR_EUNSAFE,       /* no path found stays stable all along and arrives at the goal's equilibrium (the best one
                         tried is the answer, with its snap) */
  MSCR_ECURRENT       /* the navigation system cannot make the field within its current (or power) limits */
} mscr_status;

/* A static, human-readable sentence for a status code; never NULL. */
const char *mscr_strerror(mscr_status status);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_STATUS_H */
