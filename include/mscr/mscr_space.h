/* Fields, targets and shapes in 3-D, built on the planar solver by the rod's symmetries.
 *
 * The rod is isotropic, magnetised along its axis, straight and untwisted at rest, and clamped along +x. Reflection
 * through a plane that contains the x-axis and the field maps equilibria to equilibria, so the planar solution in the
 * plane spanned by e_x and B is an equilibrium in 3-D; rotating the field about the x-axis rotates every equilibrium
 * rigidly, stability included.
 *
 * A field is B = |B| (cos psi, sin psi cos alpha, sin psi sin alpha): alpha is the azimuth of the bending plane about
 * +x, measured from the x-y plane, and psi the field angle within that plane (alpha = 0 is the planar convention, psi
 * signed). (psi, alpha) and (-psi, alpha + pi) are the same field; the canonical pair has alpha in (-pi/2, pi/2] and
 * psi in (-pi, pi], and a field in the x-y plane has alpha = 0. A point p = (x, y, z) lies in the bending plane of
 * azimuth alpha at the in-plane coordinates (x, y cos alpha + z sin alpha). */
#ifndef MSCR_SPACE_H
#define MSCR_SPACE_H

#include <stddef.h>

#include "mscr/mscr_catheter.h"
#include "mscr/mscr_outline.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_reach.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_status.h"
#include "mscr/mscr_workspace_map.h"

#ifdef __cplusplus
extern "C" {
#endif

/* [T] the field vector of strength [T], field angle psi [rad] and azimuth alpha [rad]. */
void mscr_space_field_vector(double strength, double field_angle, double azimuth, double b[3]);

/* The canonical strength [T], field angle [rad] and azimuth [rad] of the field vector b [T]. A field along the x-axis
 * has azimuth 0 (any would do). */
void mscr_space_field_of_vector(const double b[3], double *strength, double *field_angle, double *azimuth);

/* The bending plane through the x-axis and p [m]: its canonical azimuth alpha [rad] and p's in-plane coordinates
 * (*x, *y) [m] there, y = p_y cos alpha + p_z sin alpha. A point of the x-y plane gets alpha = 0 and its own (x, y); a
 * point on the axis gets alpha = 0. */
void mscr_space_plane_of(const double p[3], double *x, double *y, double *azimuth);

/* The point (x, y) [m] of the bending plane of azimuth alpha [rad] in 3-D: (x, y cos alpha, y sin alpha). The same
 * rotation carries any in-plane vector (a contact force, a field) into 3-D. */
void mscr_space_from_plane(double x, double y, double azimuth, double p[3]);

/* The number of centreline points of a state of rod: one per element and the clamp, and, for a rigid shaft that is
 * advanced, the magnetic portion's base as well. */
size_t mscr_space_centerline_points(const mscr_rod *rod);

/* The centreline points of a planar state of rod, from the clamp to the tip (through the shaft when the rod is
 * advanced), rotated into the bending plane of azimuth alpha [rad]: 3 mscr_space_centerline_points(rod) doubles, x, y,
 * z for each point [m]. */
void mscr_space_centerline(const mscr_rod *rod, const mscr_state *state, double azimuth, double *xyz);

/* Reach in space: a target (x, y, z) and a range of advances. */
#define MSCR_SPACE_REACH_SAMPLES_MAX 64
typedef struct {
  mscr_reach_spec reach;  /* tolerance, max_field and the rest of the planar reach (its seeds are not used) */
  double advance_min;     /* [m] the advances allowed: [advance_min, advance_max], 0 <= min <= max. Default 0. */
  double advance_max;     /* [m] Default 0: the paper's fixed free length. */
  mscr_shaft shaft;       /* the shaft that advances (default: mscr_shaft_default of the material given) */
  double press_force;     /* [N] > 0: only answers from which raising the field in the same direction up to
                             reach.max_field (and the reach's field limit along it) presses on the target with this
                             force count (reach to press); 0
                             (default): any answer. */
  unsigned advance_samples; /* n, 2 to MSCR_SPACE_REACH_SAMPLES_MAX: across a range the coarse picture is taken at
                               2 n - 1 advances, and the planar reach samples n of them when the curve of solutions
                               gives no answer. Default 6. */
} mscr_space_reach_spec;

/* Fill s with the defaults documented above, for the rod material m. */
void mscr_space_reach_spec_default(mscr_space_reach_spec *s, const mscr_material *m);

/* MSCR_OK when mscr_space_reach takes the spec: a finite range 0 <= advance_min <= advance_max, a finite press force
 * >= 0, advance_samples in [2, MSCR_SPACE_REACH_SAMPLES_MAX], a shaft that mscr_shaft_check accepts and a planar reach
 * spec that mscr_reach_spec_check accepts (its seeds aside: they are not used). Otherwise MSCR_EINVAL (MSCR_EFIELD for
 * a reach.max_field above p->max_field) with a sentence naming the bad member. The bounds that depend on the rod (the
 * range's end at MSCR_ADVANCE_MAX_LENGTHS rod lengths and MSCR_ELEMENTS_MAX elements) are mscr_space_reach's. */
mscr_status mscr_space_reach_spec_check(const mscr_space_reach_spec *s, const mscr_params *p, char *why,
                                        size_t why_size);

typedef struct {
  int reachable;          /* 1 when the tip lands on the target within the tolerance */
  int pressable;          /* with press_force: 1 when the answer presses with it (press_field and press_force) */
  double field;           /* [T] |B1| of the answer (or of the nearest tip) */
  double field_angle;     /* [rad] psi in the bending plane */
  double azimuth;         /* [rad] alpha of the bending plane */
  double field_vector[3]; /* [T] B1 in 3-D */
  double advance;         /* [m] s */
  double tip[3];          /* [m] the tip reached (the target, or the nearest tip found) */
  double tip_angle;       /* [rad] in the bending plane */
  double distance;        /* [m] from the tip to the target */
  double press_field;     /* [T] with press_force: the B2 that presses with it, or of the largest force available */
  double press_force;     /* [N] with press_force: the force at press_field (the largest available when it falls
                             short) */
  unsigned reaches;       /* planar reaches spent */
} mscr_space_reach_result;

/* The field (|B1|, psi, alpha) and the advance s in [advance_min, advance_max] whose step-1 tip lands on the target
 * [m]: the target's bending plane has azimuth alpha (mscr_space_plane_of), where the planar reach of the advanced rod
 * solves it. Over a range of advances the smallest |B1| wins, ties to the smallest s. With s free the solutions
 * (B1, psi, s) form curves, and a target is typically reachable only over a narrow window of advances (the reachable
 * set of one advance is a thin crescent). The search takes the coarse picture of the workspace (the planar reach's
 * first guesses) at 2 advance_samples - 1 advances, tracks the full rod from its nearest points onto the target with
 * all three unknowns free, follows each curve of solutions toward smaller fields to its least (a minimum, or a bound
 * of the range, of psi or of the field) and confirms the best by the planar reach at its advance (a fresh ramp from
 * zero). When that gives no counted answer, or one whose field is well above the coarse picture's, the range is
 * sampled at advance_samples advances and at the one that puts the unloaded tip at the target's x, and the local
 * minima of the sampled answers (by field; by the distance to the target where the tip does not reach it) are
 * refined by golden-section search between their neighbours, the best first, until one reaches; the best answer of
 * both stands. With press_force, an answer counts only when mscr_force from it reaches the force by reach.max_field;
 * when none does, the best force available is reported (pressable = 0).
 * rod is the design's plain rod (not advanced); one catheter kit for the range (mscr_catheter.h) is allocated here
 * and serves every advance tried. MSCR_OK when reachable (and pressable, with press_force); MSCR_EUNREACHABLE with
 * the nearest tip found; MSCR_EUNATTAINABLE when reachable but no answer presses with the force; with
 * s->reach.field_limit (each advance's planar reach held to it in the target's bending plane, and the press by
 * mscr_force_within), MSCR_ECURRENT instead of these two when some advance reached the target, or some answer pressed
 * with the force, only beyond the limit (the nearest feasible tip, or the largest force within the limit); what
 * mscr_space_reach_spec_check refuses, with its status and sentence; MSCR_EINVAL with a sentence for a non-finite
 * target, a target on the clamp, an advanced rod, or a range that ends above MSCR_ADVANCE_MAX_LENGTHS rod lengths or
 * makes more than MSCR_ELEMENTS_MAX elements; MSCR_ENOMEM. */
mscr_status mscr_space_reach(const mscr_rod *rod, const double target[3], const mscr_space_reach_spec *s,
                             const mscr_params *p, mscr_space_reach_result *result, char *why, size_t why_size);

/* mscr_space_reach on the caller's catheter kit c (its plain rod, made with the spec's shaft for at least
 * s->advance_max), which allocates nothing but the search's two small tables of the coarse picture: the same answers.
 * The kit is left at an advance the search tried, its states reset; its scratch and spare rods are used. MSCR_EINVAL
 * with a sentence as mscr_space_reach, and for a spec whose shaft is not the kit's or a range beyond the kit's. */
mscr_status mscr_space_reach_on_kit(mscr_catheter *c, const double target[3], const mscr_space_reach_spec *s,
                                    const mscr_params *p, mscr_space_reach_result *result, char *why, size_t why_size);

/* Maps in space: the reachable and force-capable sets of a design over a range of advances, as their sections in the
 * half-plane (x, rho), rho = sqrt(y^2 + z^2) >= 0, and the volumes of the solids of revolution about x.
 *
 * The 3-D set is the planar set rotated about the x-axis (mscr_space.h's symmetries), and the planar set is symmetric
 * about the axis, so its section is the planar set's part y >= 0. Over a range of advances it is the union of the
 * sets of every advance in it: the workspace map is computed at n_advances advances spread over the range, each
 * advance's outlines are filled into one raster, and the tips of the grid samples (B1, psi) of neighbouring advances
 * are joined into quadrilaterals in (B1, s) and (psi, s). The image of every cell of the (B1, psi, s) grid is covered
 * by the images of its faces (a point's preimage in a cell is a curve that leaves it through a face), so their union
 * is the set, to the grid's resolution; snaps (tip angles jumping by more than the map's continuity angle) make no
 * face. A single advance (advance_min = advance_max) is its planar map's outlines cut at the axis. The sections' areas are
 * the outlines' (holes subtracted); the volumes follow from Pappus: V = 2 pi times the section's first moment
 * integral rho dA. */
typedef struct {
  mscr_workspace_map_spec map; /* the grid, field limit, force level and raster of every advance's map; over a range,
                                  map.threads threads share the advances (each advance's map computed by one of them,
                                  the longest rod first) and the section does not depend on their number */
  double advance_min;          /* [m] Default 0. */
  double advance_max;          /* [m] Default 0: a single map, the planar one's upper half. */
  unsigned n_advances;         /* advances over the range, 2 to 64 when it is not a point. Default 11. */
  mscr_shaft shaft;            /* the shaft that advances */
} mscr_space_map_spec;

void mscr_space_map_spec_default(mscr_space_map_spec *s, const mscr_material *m);

/* MSCR_OK when the spec can be computed with the solver parameters p; otherwise MSCR_EINVAL with a sentence naming the
 * member: an advance range that is not 0 <= advance_min <= advance_max (finite), n_advances outside [2, 64] over a
 * range, a shaft that mscr_shaft_check refuses, a map spec with a field limit (a navigation system's limit is not
 * symmetric about the axis), or a map spec that mscr_workspace_map_spec_check refuses (MSCR_EFIELD for its max_field
 * above p->max_field, as there). The work depends on the rod as well: mscr_space_map_work_check. */
mscr_status mscr_space_map_spec_check(const mscr_space_map_spec *s, const mscr_params *p, char *why, size_t why_size);

/* Largest work of a map in space: the sum of its advances' maps' work (mscr_workspace_map_work). The default map over
 * 20 mm of advance (11 advances of 100 to 167 elements on the 81 x 361 grid) is 4.3e7, about 6 s on two cores; 61
 * advances over the same range are 2.4e8; 11 advances up to the longest rod of MSCR_ELEMENTS_MAX elements, 3.3e8. */
#define MSCR_SPACE_MAP_WORK_MAX 4e8

/* The work of the map in space of the checked spec s for the plain rod `plain`: the sum over its advances of their
 * maps' work [element-samples]; INFINITY when an advance makes more elements than a size_t counts. */
double mscr_space_map_work(const mscr_space_map_spec *s, const mscr_rod *plain);

/* MSCR_OK when the map in space of the checked spec s for the plain rod is within the bounds: the map of its longest
 * rod (at advance_max) within MSCR_WORKSPACE_MAP_WORK_MAX, and the sum over its advances within
 * MSCR_SPACE_MAP_WORK_MAX; otherwise MSCR_EINVAL with a sentence that names the figure and the bound. The rule the
 * compute, the tool and the node all apply. */
mscr_status mscr_space_map_work_check(const mscr_space_map_spec *s, const mscr_rod *plain, char *why,
                                      size_t why_size);

typedef struct {
  size_t n_advances;            /* the advances computed */
  mscr_polygon *reachable;      /* outlines of the section of the reachable set, in (x, rho) [m] */
  size_t n_reachable;
  mscr_polygon *force_capable;  /* outlines of the section of the force-capable set */
  size_t n_force_capable;
  double reachable_area;        /* [m^2] of the section */
  double force_capable_area;    /* [m^2] */
  double reachable_volume;      /* [m^3] of the solid of revolution */
  double force_capable_volume;  /* [m^3] */
  double cell;                  /* [m] node spacing of the raster: the outlines' accuracy (mscr_outline.h) */
  size_t step1_failures;        /* samples of all the maps that failed (left out) */
} mscr_space_map;

/* Compute the section for the plain rod `rod` and the spec. On MSCR_OK *out is a new map (mscr_space_map_free).
 * MSCR_EINVAL with a sentence for a spec that mscr_space_map_spec_check refuses, or work that
 * mscr_space_map_work_check refuses (before anything is computed); MSCR_ENOMEM; the statuses of mscr_workspace_map_compute. cancel as
 * in mscr_workspace_map_spec. */
mscr_status mscr_space_map_compute(const mscr_rod *rod, const mscr_space_map_spec *s, const mscr_params *p,
                                   mscr_space_map **out, char *why, size_t why_size);

/* The section of one advance from its planar map (what mscr_space_map_compute gives for advance_min = advance_max,
 * without computing the map again): the map's outlines cut at the axis, their areas and volumes. On MSCR_OK *out is a
 * new map (mscr_space_map_free); MSCR_ENOMEM. */
mscr_status mscr_space_map_of_planar(const mscr_workspace_map *planar, mscr_space_map **out, char *why,
                                     size_t why_size);

void mscr_space_map_free(mscr_space_map *m);

/* [m^3] the volume of the solid swept by rotating the n polygons (in (x, rho), rho >= 0) about the x-axis: 2 pi times
 * the sum of their signed first moments integral rho dA. */
double mscr_space_revolution_volume(const mscr_polygon *polygons, size_t n);

/* [m^3] the volume that the part y >= 0 of the n planar outlines (in (x, y), a map's counter-clockwise outlines and
 * clockwise holes) sweeps about the x-axis: the outlines cut at the axis, then mscr_space_revolution_volume. NAN when
 * out of memory. */
double mscr_space_upper_volume(const mscr_polygon *polygons, size_t n);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_SPACE_H */
