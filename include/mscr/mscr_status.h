/* Status codes returned by every mscr function that can fail. */
#ifndef MSCR_STATUS_H
#define MSCR_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* Zero is success; the other values say why a call did not produce its answer.
 * Library code never exits, aborts or prints: it returns one of these. */
typedef enum {
  MSCR_OK = 0,
  MSCR_EINVAL,        /* an argument is invalid (NaN, infinite, out of range, wrong size) */
  MSCR_ENOMEM,        /* an allocation failed */
  MSCR_EMAXITER,      /* Newton or continuation did not converge within its limits */
  MSCR_EFOLD,         /* the loading branch ends at a fold before the requested field */
  MSCR_EFIELD,        /* a field above the configured maximum was requested */
  MSCR_EUNREACHABLE,  /* no field within the limit puts the tip on the target */
  MSCR_EUNATTAINABLE, /* no field within the limit gives the requested contact force */
  MSCR_ESINGULAR,     /* the pinned system is singular where it starts: a straight rod pressed along its axis
                         carries an axial force that the inextensible model leaves undetermined */
  MSCR_EIO,           /* a file could not be read or written */
  MSCR_EFORMAT,       /* a file is not in the expected format */
  MSCR_ECANCELED      /* the caller asked a long computation to stop before it finished (no result) */
} mscr_status;

/* A static, human-readable sentence for a status code; never NULL. */
const char *mscr_strerror(mscr_status status);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_STATUS_H */
