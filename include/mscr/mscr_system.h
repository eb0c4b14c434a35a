/* The navigation system: the coils that make the field, what their currents make at a point, the currents that make
 * a field, and the largest field a system can make in a direction.
 *
 * A system is either ideal (today's uniform field of any direction with |B| <= max_field, and no coils) or a set of N
 * electromagnets read from a calibration file in the multipole (MPEM) format of ETH's mag_manip, with a limits file.
 * The field at a point p [m] is linear in the currents I [A]: B(p) = A(p) I + B_off(p), where A(p) is 3 x N [T/A] and
 * B_off the field of the calibration's offset coils [T]. docs/system.md gives the model, the formats and the limits.
 *
 * A system is read only after it is made: every function below may be called from several threads at once on one
 * system (and on one field limit). */
#ifndef MSCR_SYSTEM_H
#define MSCR_SYSTEM_H

#include <stddef.h>

#include "mscr/mscr_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The most coils a calibration may name (offsets excluded): the backward model and the linear programmes work in
 * arrays of this size on the stack. Real systems have 3 to 8. */
#define MSCR_SYSTEM_COILS_MAX 32

/* An electromagnetic navigation system, or the ideal one. Opaque. */
typedef struct mscr_system mscr_system;

/* The ideal system: a uniform field of any direction with |B| <= max_field [T] and no coils. NULL when max_field is
 * not positive and finite, or when out of memory. */
mscr_system *mscr_system_ideal(double max_field);

/* Read a calibration file (MPEM YAML) and a limits file (limits_path NULL: no limits, every current and the power
 * unbounded). The calibration's keys: System_Name, Coil_List (the order of the currents), one block per named coil
 * with its Source_List, and per source A_Coeff or B_Coeff (exactly one not null), Source_Direction (normalised here)
 * and Source_Position [m]; Workspace_Dimensions [[xmin, xmax], [ymin, ymax], [zmin, zmax]] [m]. A coil whose name
 * contains "Offset" is a constant field (current 1), not a coil; blocks that Coil_List does not name are ignored. The
 * limits file's keys: max_currents [A] (one per coil, in Coil_List order), and optionally coil_resistances [ohm] and
 * max_power [W] (which needs the resistances); system_name and num_electromagnets (which must equal N) are accepted as
 * mag_manip writes them. Unknown keys of a source block and of the limits file are refused (other keys of a coil
 * block, like unnamed blocks, are ignored).
 * MSCR_OK with *out the system; otherwise *out is NULL (never a partial model) and why holds one line naming the
 * file and the key, with the line where one is known: MSCR_EIO when a file cannot be read, MSCR_EFORMAT when its
 * text is not YAML (or is larger than 4 MiB, or holds two documents), a key is missing, unknown or repeated, or a
 * value is not what the key takes (a number that is NaN, a name with a control character, a zero direction, both
 * or neither coefficient, an empty source or coefficient list, a coil of Coil_List without a block or named twice, a
 * limit that is not positive, a limits file whose coil count differs from the calibration's, more than
 * MSCR_SYSTEM_COILS_MAX coils), MSCR_EINVAL for a NULL calibration_path or out, MSCR_ENOMEM. */
mscr_status mscr_system_load(const char *calibration_path, const char *limits_path, mscr_system **out, char *why,
                             size_t why_size);

/* The same from texts in memory (not NUL-terminated; the fuzz target's entry). limits NULL: no limits. The names
 * stand for the files in the sentences. Statuses as mscr_system_load, without MSCR_EIO. */
mscr_status mscr_system_parse(const char *calibration, size_t calibration_size, const char *calibration_name,
                              const char *limits, size_t limits_size, const char *limits_name, mscr_system **out,
                              char *why, size_t why_size);

/* Free a system; NULL is a no-op. */
void mscr_system_free(mscr_system *s);

/* 1 for the ideal system, 0 for electromagnets. */
int mscr_system_is_ideal(const mscr_system *s);
/* System_Name, or "ideal" for the ideal system; owned by s. */
const char *mscr_system_name(const mscr_system *s);
/* N, the currents' count (offset coils excluded); 0 for the ideal system. */
size_t mscr_system_coil_count(const mscr_system *s);
/* The name of coil k < N, as in Coil_List; NULL for k >= N. Owned by s. */
const char *mscr_system_coil_name(const mscr_system *s, size_t k);
/* [A] the current limit of coil k < N; INFINITY without a limits file; NaN for k >= N. */
double mscr_system_max_current(const mscr_system *s, size_t k);
/* [W] the power limit, sum R_k I_k^2 <= max_power; INFINITY without one. */
double mscr_system_max_power(const mscr_system *s);
/* [ohm] the resistance of coil k < N; NaN when the limits file gives none, or for k >= N. */
double mscr_system_coil_resistance(const mscr_system *s, size_t k);
/* The field of the ideal system's limit [T]: its max_field; NaN for electromagnets. */
double mscr_system_ideal_max_field(const mscr_system *s);

/* Workspace_Dimensions [m]: lo = (xmin, ymin, zmin), hi = (xmax, ymax, zmax); -INFINITY and INFINITY for the ideal
 * system. */
void mscr_system_workspace(const mscr_system *s, double lo[3], double hi[3]);
/* 1 when p [m] lies in Workspace_Dimensions (bounds included; always 1 for the ideal system). A point outside is not
 * an error of the functions below, which answer there too: the calibration is then extrapolated, and callers say so. */
int mscr_system_in_workspace(const mscr_system *s, const double p[3]);

/* The forward model at p [m]: the field b [T] (3) and its gradient g [T/m] (5 rows dBx/dx, dBx/dy, dBx/dz, dBy/dy,
 * dBy/dz; g may be NULL) made by the currents (N values [A]; may be NULL when N = 0), offsets included. The ideal
 * system makes no field: b and g are zero. At a point where an exterior source sits the field is undefined: b and g
 * are then NaN. */
void mscr_system_field(const mscr_system *s, const double p[3], const double *currents, double b[3], double g[5]);

/* The actuation at p [m]: a (3 x N row-major, [T/A]), ag (5 x N row-major [T/(m A)], the gradient rows in the order
 * above; may be NULL), and the offsets' field b_off [T] (3) and gradient g_off [T/m] (5, may be NULL). Column k is the
 * field of 1 A in coil k. Nothing is written to a and ag when N = 0. NaN where the field is undefined (see above). */
void mscr_system_actuation(const mscr_system *s, const double p[3], double *a, double *ag, double b_off[3],
                           double g_off[5]);

/* The backward model: currents (N values [A]) that make the field b [T] at p [m].
 * zero_gradient 0: the currents of least norm with A(p) I + B_off = b within the limits: the minimum-norm currents
 * A^+ (b - B_off) when they keep every limit; otherwise, when other currents make b within the limits (the null space
 * of a redundant system), the ones of least norm among them. zero_gradient 1: the same with the gradient rows too,
 * so that the gradient at p is zero (N >= 8 only).
 * MSCR_OK with the currents written. MSCR_ECURRENT when no currents within the limits make b (for zero_gradient, b
 * with zero gradient): currents untouched, and a sentence with the largest feasible magnitude. MSCR_EINVAL with a
 * sentence for a p or b not finite, zero_gradient on a system of fewer than 8 coils or the ideal one, a field
 * undefined at p, or rank-deficient rows at p (the coils cannot make every field direction there).
 * max_field [T] (may be NULL), written on every status but MSCR_EINVAL: the largest t >= 0 such that t b/|b| can be
 * made within the limits (with zero gradient for zero_gradient), as mscr_system_max_field_along; for b = 0 it is 0.
 * The ideal system has no currents: MSCR_OK when |b| <= max_field, MSCR_EFIELD with a sentence above (the rule of
 * mscr_status.h), *max_field its max_field. */
mscr_status mscr_system_currents(const mscr_system *s, const double p[3], const double b[3], int zero_gradient,
                                 double *currents, double *max_field, char *why, size_t why_size);

/* Whether the N currents [A] keep s's limits: MSCR_OK when every |I_k| is within max_currents and the power
 * sum R_k I_k^2 within max_power (always for the ideal system, and for a system without a limits file);
 * MSCR_ECURRENT with a sentence naming the first coil beyond its limit and the limit ("the current 120 A of coil_2 is
 * beyond its limit 100 A"), or the power and its limit; MSCR_EINVAL with a sentence for NULL currents on a system of
 * coils or a current that is not finite. */
mscr_status mscr_system_check_currents(const mscr_system *s, const double *currents, char *why, size_t why_size);

/* [T] the largest t >= 0 such that the field t d can be made at p [m] within the limits (d need not be unit; it is
 * normalised): the linear programme max t s.t. A(p) I + B_off = t d, |I_k| <= I_max,k, and with a power limit the
 * convex programme with sum R_k I_k^2 <= P_max (a search on t, see docs/system.md). INFINITY without limits
 * on a system whose coils span every direction at p; 0 when no t >= 0 is feasible (an offset that the currents cannot
 * cancel within the limits); NaN for a d that is zero or not finite, a p not finite, or a field undefined at p. For
 * the ideal system: its max_field. */
double mscr_system_max_field_along(const mscr_system *s, const double p[3], const double d[3]);

/* A field limit frozen at one point (the clamp): what planning takes instead of |B| <= max_field. A(p) and B_off(p)
 * are computed once, so that each direction costs one small linear programme. Read only after it is made; it does not
 * refer to its system afterwards (the system may be freed first). */
typedef struct mscr_field_limit mscr_field_limit;

/* The limit of s at p [m]. NULL when out of memory, or for a p not finite. */
mscr_field_limit *mscr_field_limit_at(const mscr_system *s, const double p[3]);
/* The limit of s at p [m] for directions given in another frame, the clamp's: rotation (row-major 3 x 3, a rotation
 * matrix) turns a vector of that frame into the system's frame, and mscr_field_limit_along then takes its d in that
 * frame. mscr_field_limit_at is this with the identity. NULL when out of memory, or for a p or rotation not finite. */
mscr_field_limit *mscr_field_limit_at_pose(const mscr_system *s, const double p[3], const double rotation[9]);
/* Free a limit; NULL is a no-op. */
void mscr_field_limit_free(mscr_field_limit *l);
/* [T] as mscr_system_max_field_along at the limit's point (the same value for the same d), d in the limit's frame
 * (the system's for mscr_field_limit_at). */
double mscr_field_limit_along(const mscr_field_limit *l, const double d[3]);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_SYSTEM_H */
