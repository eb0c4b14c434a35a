#include "mscr/mscr_status.h"

const char *mscr_strerror(mscr_status status)
{
  switch (status) {
  case MSCR_OK: return "success";
  case MSCR_EINVAL: return "invalid argument";
  case MSCR_ENOMEM: return "out of memory";
  case MSCR_EMAXITER: return "the solver did not converge";
  case MSCR_EFOLD: return "the loading branch ends at a fold before the requested field";
  case MSCR_EFIELD: return "the field exceeds the configured maximum";
  case MSCR_EUNREACHABLE: return "the target cannot be reached within the field limit";
  case MSCR_EUNATTAINABLE: return "the contact force cannot be attained within the field limit";
  case MSCR_ESINGULAR: return "the pinned rod is straight: its axial contact force is undetermined";
  case MSCR_EIO: return "input/output error";
  case MSCR_EFORMAT: return "malformed file";
  case MSCR_ECANCELED: return "the computation was cancelled before it finished";
  case MSCR_EUNSAFE: return "no path stays stable all along and arrives at the goal's equilibrium";
  case MSCR_ECURRENT: return "the navigation system cannot make the field within its current limits";
  }
  return "unknown status";
}
