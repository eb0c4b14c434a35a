/* Private: the navigation system's representation, shared by its reader, the forward and backward models and the
 * feasible field set. */
#ifndef MSCR_CORE_SYSTEM_PRIVATE_H
#define MSCR_CORE_SYSTEM_PRIVATE_H

#include <stddef.h>

#include "mscr/mscr_system.h"

/* Rows of the field-and-gradient actuation: the field (3) and the five gradient rows. */
#define MSCR_SYSTEM_ROWS 8

/* One multipole source: a term of the scalar potential about a point along an axis. */
typedef struct {
  double position[3];  /* [m] s */
  double direction[3]; /* the unit axis z (normalised on load) */
  int exterior;        /* 1 for B_Coeff (decaying away from s), 0 for A_Coeff (growing) */
  size_t order;        /* n_max: coefficients c_1 .. c_order */
  double *coeff;       /* c_n at [n - 1], [T/A m^(n+1)] exterior and [T/A m^(1-n)] interior ([T ...] for an offset) */
} mscr_system_source;

/* A coil (or an offset): the sum of its sources. */
typedef struct {
  char *name;
  size_t n_sources;
  mscr_system_source *sources;
} mscr_system_coil;

struct mscr_system {
  int ideal;
  double max_field; /* [T] the ideal system's limit; NaN for electromagnets */
  char *name;
  size_t n_coils; /* N */
  mscr_system_coil *coils;
  size_t n_offsets;
  mscr_system_coil *offsets;
  double workspace_lo[3]; /* [m] */
  double workspace_hi[3]; /* [m] */
  int has_limits;         /* 0 without a limits file: every current and the power unbounded */
  double max_current[MSCR_SYSTEM_COILS_MAX]; /* [A], INFINITY without limits */
  int has_resistances;
  double resistance[MSCR_SYSTEM_COILS_MAX]; /* [ohm] */
  double max_power;                         /* [W], INFINITY without a power limit */
};

/* An empty electromagnetic system (no coils, no limits, every current unbounded), or NULL when out of memory. */
mscr_system *mscr_system_new(void);

/* The field [T] and gradient (3 x 3, [T/m], g[i][j] = dB_i/dp_j; may be NULL) of one source at p, added into b and
 * g (each multiplied by scale). */
void mscr_system_source_add(const mscr_system_source *src, const double p[3], double scale, double b[3],
                            double g[3][3]);

/* The actuation at p as MSCR_SYSTEM_ROWS x N (row-major, field rows then gradient rows) into a8, and the offsets'
 * eight values into off8. 0 when every value is finite, -1 when the field is undefined at p. */
int mscr_system_actuation8(const mscr_system *s, const double p[3], double *a8, double off8[MSCR_SYSTEM_ROWS]);

/* The limits of a system, frozen for the solvers: per-coil bounds and the optional power. */
typedef struct {
  size_t n;                               /* coils */
  double max_current[MSCR_SYSTEM_COILS_MAX]; /* [A] (INFINITY: unbounded) */
  int has_power;
  double resistance[MSCR_SYSTEM_COILS_MAX]; /* [ohm] when has_power */
  double max_power;                         /* [W] when has_power */
} mscr_system_limits;

void mscr_system_limits_of(const mscr_system *s, mscr_system_limits *l);

#endif /* MSCR_CORE_SYSTEM_PRIVATE_H */
