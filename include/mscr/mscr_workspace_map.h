/* Workspace and force maps: where the step-1 tip can go under a field limit, and where it can still press on a wall
 * with a given force.
 *
 * The map samples the step-1 tip over a regular grid of fields 0 <= B1 <= max_field and field directions
 * -pi <= psi <= pi (both bending directions), each on the quasi-static branch (docs/model.md, "Which equilibrium"),
 * and, at every sample, the largest contact force available by pinning the tip there and raising the field to
 * max_field at the same psi (step 2). The reachable set is the region swept by the tip curves of fixed psi; its outline and the outline of
 * the subset where that force is at least force_min are closed polygons.
 *
 * How the outlines are built: the tips of neighbouring samples (B_i..B_i+1) x (psi_j..psi_j+1) form quadrilaterals;
 * each is split into two triangles that are rasterised onto a fine grid of nodes (a node is in the set when it lies in
 * a triangle, or is the node nearest to a triangle's vertex), and marching squares traces the boundary between inside
 * and outside nodes (mscr_outline.h). The union of the swept triangles is therefore exact up to the node spacing
 * `cell`: each outline vertex lies on a grid edge within cell / 2 of the crossing between marked nodes, a marked node
 * lies within cell / sqrt 2 of a triangle, and the simplification of the outline moves it by at most
 * outline_tolerance * cell more.
 * A fold of the tip curve (snap-through) makes no quadrilateral: the tips before and after the snap are not joined.
 * Where the field step moves the tip by more than tip_spacing, the curve of fixed psi is sampled finer, and where
 * neighbouring columns of psi lie farther apart than that, columns are added between them (step 1 only, forces
 * interpolated), so that the straight edges of the triangles follow the curved image of each grid cell.
 *
 * The mirror symmetry theta -> -theta, psi -> -psi of the model halves the work: the columns psi < 0 are the mirror
 * images of psi > 0. The column psi = -pi is the mirror of psi = pi, the downward-buckled rod (mscr_shape_solve at
 * psi = pi buckles upward by convention): such samples carry mirrored = 1.
 *
 * Threads: mscr_workspace_map_compute allocates its own solver workspaces and states (one per thread) and only reads
 * the rod, so it can run in a background thread with its own objects while other threads use theirs; a finished map is
 * immutable and every query below is read-only, so any number of threads may query one map at once. The result does
 * not depend on the number of threads (each column of psi is computed by one thread alone). */
#ifndef MSCR_WORKSPACE_MAP_H
#define MSCR_WORKSPACE_MAP_H

#include <stddef.h>

#include "mscr/mscr_outline.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_status.h"
#include "mscr/mscr_system.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest number of grid samples (fields x directions) a map may have: about 64 MB of samples and, for the default
 * design, about a minute of computing on two cores. 1 mT x 1 deg over 80 mT is 81 x 361 = 29241 samples. */
#define MSCR_WORKSPACE_MAP_SAMPLES_MAX 1000000
/* Largest work of one map: its rod's elements times its grid samples (fields x directions). Every solve of a map
 * costs about its rod's elements, and a longer rod needs more continuation steps as well, so this bounds a map's
 * time: about a minute on two cores for the default design. The default grid (81 x 361 = 29,241 samples) stays
 * within it up to 3,419 elements (a rod of MSCR_ELEMENTS_MAX elements is 5.8e7), a 3 m advance of the default
 * design (10,100 elements) is refused. */
#define MSCR_WORKSPACE_MAP_WORK_MAX 1e8
/* Range of the raster's size (nodes along its longer side). */
#define MSCR_WORKSPACE_MAP_RASTER_MIN 64
#define MSCR_WORKSPACE_MAP_RASTER_MAX 8192

typedef struct {
  double max_field;         /* [T] B_max: B1 runs over [0, max_field] and step 2 raises the field to it. Default 0.08. */
  double field_step;        /* [T] spacing of the B1 grid, rounded down so that whole steps span [0, max_field].
                               Default 1e-3 (1 mT). */
  double angle_step;        /* [rad] spacing of the psi grid, rounded down so that whole steps span [0, pi].
                               Default pi / 180 (1 deg). At most pi / 2. */
  double force_min;         /* [N] the force-capable set is where the available contact force is at least this.
                               Default 0.1 (the paper's lower clinical bound). */
  size_t raster_size;       /* nodes of the occupancy grid along the longer side of the tips' bounding box, in
                               [MSCR_WORKSPACE_MAP_RASTER_MIN, MSCR_WORKSPACE_MAP_RASTER_MAX]. Default 1024, a node
                               spacing of about 0.06 mm for the default 30 mm rod. */
  double tip_spacing;       /* [m] where one field step moves the tip by more than this, the step-1 curve of that psi
                               is sampled finer for the outline (up to subdivisions_max pieces per step). Default 0.5e-3,
                               which keeps the chord of a tip curve of radius 10 mm within 3 um of the arc. */
  unsigned subdivisions_max;/* most pieces a field step is cut into, 1 to 1024. Default 32. */
  unsigned contact_max_steps; /* continuation steps (accepted plus rejected) allowed to each step-2 solve, at least 1.
                               Default 64. A pinned branch that starts from a nearly straight rod (B1 of about 1 mT)
                               creeps with tiny steps, at up to a thousand times the cost of the others; past this cap
                               the sample's force is left unknown (force NAN, counted in force_failures). Nearly all
                               other solves need fewer than 16 steps. */
  unsigned angle_bisections_max; /* where two neighbouring columns of psi have tips farther apart than tip_spacing at
                               some field, the column halfway between them is added to the outline (step 1 only, its
                               forces interpolated in psi), recursively up to this many halvings, 0 to 30. Default 12
                               (1 deg / 4096): near psi = pi around the buckling field the tip moves fast with psi
                               (an imperfect pitchfork, like (pi - psi)^(1/3)). */
  double continuity_angle;  /* [rad] two neighbouring samples whose tip angles differ by more than this are taken to
                               lie on different branches (a snap between them) and are not joined. Default 0.5. */
  double outline_tolerance; /* [1] the traced outlines are simplified (Douglas-Peucker) to within this fraction of the
                               raster's node spacing, 0 to 1. Default 0.25. */
  unsigned threads;         /* OpenMP threads; 0 (default) uses the OpenMP default. Ignored without OpenMP. */
  const volatile int *cancel; /* NULL (default), or a flag that another thread sets non-zero to stop the computation:
                               mscr_workspace_map_compute then returns MSCR_ECANCELED within about one solve (a few
                               milliseconds for the default design). It is read, never written, and only during the
                               call; a finished map keeps NULL here. */
  const mscr_field_limit *field_limit; /* NULL (default), or the navigation system's field limit at the clamp
                               (mscr_system.h; directions in the map's x-y plane): a sample (B1, psi) whose B1 is above
                               mscr_field_cap along psi is outside the reachable set (status MSCR_ECURRENT, tip and
                               force NAN; the outline is the ideal map's cut there, to the grid's resolution), and
                               step 2 raises the field to the smaller of the caps along psi and -psi instead of
                               max_field (a column and its mirror image share their step 2: exact for a limit
                               symmetric about the x-z plane, a subset of the force-capable set otherwise). Read only
                               during the call; a finished map keeps NULL here. Maps in space refuse it. */
} mscr_workspace_map_spec;

/* Fill s with the defaults documented above. */
void mscr_workspace_map_spec_default(mscr_workspace_map_spec *s);

/* MSCR_OK when the spec can be computed with the solver parameters p; otherwise MSCR_EFIELD for a finite max_field
 * above p->max_field, or MSCR_EINVAL, with a sentence in why naming the member and, for a grid too fine, the limit:
 * max_field must be positive, the steps positive, field_step at most max_field, angle_step at most pi / 2, and the
 * grid at most MSCR_WORKSPACE_MAP_SAMPLES_MAX samples. */
mscr_status mscr_workspace_map_spec_check(const mscr_workspace_map_spec *s, const mscr_params *p, char *why,
                                          size_t why_size);

/* The work of a map of the checked spec s on a rod of n_elements elements: n_elements x fields x directions
 * [element-samples], the figure that MSCR_WORKSPACE_MAP_WORK_MAX bounds. */
double mscr_workspace_map_work(const mscr_workspace_map_spec *s, size_t n_elements);

/* MSCR_OK when the map of the checked spec s on a rod of n_elements elements is within MSCR_WORKSPACE_MAP_WORK_MAX;
 * otherwise MSCR_EINVAL with a sentence that names the elements, the grid, the work and the bound. The rule the
 * compute, the tool and the node all apply. */
mscr_status mscr_workspace_map_work_check(const mscr_workspace_map_spec *s, size_t n_elements, char *why,
                                          size_t why_size);

/* One grid sample: a step-1 state and the force available from it. */
typedef struct {
  double field;        /* [T] B1 */
  double field_angle;  /* [rad] psi in [-pi, pi] */
  int mirrored;        /* 1 when the sample is the mirror image (theta -> -theta) of the state at -field_angle:
                          psi < 0, including psi = -pi (downward buckling). To solve it again, call mscr_shape_solve at
                          -field_angle and negate the angles. */
  double tip_x;        /* [m] step-1 tip */
  double tip_y;        /* [m] */
  double tip_angle;    /* [rad] */
  int snapped;         /* 1 when the rod snaps (the branch folds) between the previous field sample and this one */
  mscr_status status;  /* MSCR_OK, or why step 1 failed here (the sample is then not part of the map: tip NAN) */
  double force;        /* [N] largest contact force available: R when the pinned field reaches max_field, or R at the
                          fold where the pinned branch ends first. NAN when step 2 has no answer (a straight rod, whose
                          axial force is undetermined: B1 = 0, psi = 0, psi = pi below buckling; or a failed solve). */
  double force_field;  /* [T] the B2 at which that force is reached: max_field, or the fold's field. NAN with force. */
  mscr_status force_status; /* of mscr_contact_solve: MSCR_OK, MSCR_EFOLD (force at the fold), MSCR_ESINGULAR, ... */
} mscr_workspace_map_sample;

typedef struct {
  mscr_workspace_map_spec spec; /* as given */
  double field_step;    /* [T] the B1 spacing used (max_field / (n_fields - 1)) */
  double angle_step;    /* [rad] the psi spacing used (pi / half_turn_steps) */
  size_t n_fields;      /* B1 values: 0, field_step, ..., max_field */
  size_t n_angles;      /* psi values: -pi, ..., 0, ..., pi (2 half_turn_steps + 1) */
  mscr_workspace_map_sample *samples; /* n_angles * n_fields samples: the one at angle index a and field index f is
                                         samples[a * n_fields + f], psi = -pi + a * angle_step, B1 = f * field_step */
  int inert;            /* 1 when the rod cannot bend (mscr_rod_is_inert): every tip is the straight rod's (L, 0), the
                           sets have no area and no outlines. An answer, not a failure. */

  mscr_polygon *reachable;  /* outlines of the reachable set: counter-clockwise outlines and clockwise holes */
  size_t n_reachable;
  mscr_polygon boundary;    /* the outer boundary of the whole set as one closed polygon (the contract's
                               reachable_boundary): the single outline when the set has one component; otherwise the
                               outlines of its components (holes left out) joined by zero-width cuts through the
                               unloaded tip (L, 0), where the halves psi > 0 and psi < 0 meet at a point. Its area is
                               the sum of the components'. No points (n_points = 0) when the set is empty. */
  double reachable_area;    /* [m^2] area of the set (outlines minus holes) */
  mscr_polygon *force_capable; /* outlines of the subset with force >= force_min, orientation as above */
  size_t n_force_capable;
  double force_capable_area;   /* [m^2] */

  double cell;          /* [m] node spacing of the raster, the accuracy of the outlines (see the top of this file) */
  size_t raster_nx, raster_ny; /* nodes of the raster */

  size_t step1_failures;   /* samples whose step-1 solve failed (not part of the map) */
  size_t snaps;            /* samples with snapped = 1 */
  size_t columns_retraced; /* columns of psi whose continuation disagreed with a fresh ramp at max_field and were
                              recomputed by a fresh ramp at every field (a check of the fast path; normally 0) */
  size_t force_folds;      /* samples whose pinned branch ends at a fold before max_field */
  size_t force_singular;   /* samples on the straight rod (no step-2 answer) */
  size_t force_failures;   /* samples whose step-2 solve failed or ended unstable (force NAN) */
  size_t refinement_points;/* extra step-1 states computed on steep tip curves for the outline */
} mscr_workspace_map;

/* Compute the map of rod for spec with solver parameters p. On MSCR_OK *map is a new map (free it with
 * mscr_workspace_map_free); an inert rod gives MSCR_OK and a map with inert = 1, empty outlines and zero areas.
 * MSCR_EINVAL with a sentence in why for a NULL argument, invalid parameters or a spec that
 * mscr_workspace_map_spec_check refuses (MSCR_EFIELD for a max_field above p->max_field, as there) or whose work on rod
 * (mscr_workspace_map_work) is above MSCR_WORKSPACE_MAP_WORK_MAX, a sentence naming both figures; MSCR_ENOMEM when
 * memory runs out; MSCR_ECANCELED when *spec->cancel became non-zero before the map was finished (everything allocated
 * is freed). *map is NULL on failure. A failed solve at one sample is not a failure of the map: it is counted
 * (step1_failures, force_failures) and the sample left out. The rod is only read; it must stay alive and unchanged
 * during the call. */
mscr_status mscr_workspace_map_compute(const mscr_rod *rod, const mscr_workspace_map_spec *spec, const mscr_params *p,
                                       mscr_workspace_map **map, char *why, size_t why_size);

/* Free a map; NULL is a no-op. */
void mscr_workspace_map_free(mscr_workspace_map *map);

/* The sample at angle index a (0 .. n_angles - 1) and field index f (0 .. n_fields - 1); NULL when out of range. */
const mscr_workspace_map_sample *mscr_workspace_map_sample_at(const mscr_workspace_map *map, size_t a, size_t f);

/* 1 when the point (x, y) [m] lies inside the reachable set (inside an odd number of its outlines, so holes are
 * outside), 0 otherwise. Points within cell of the boundary may fall either way. */
int mscr_workspace_map_contains(const mscr_workspace_map *map, double x, double y);

/* 1 when (x, y) [m] lies inside the force-capable set, 0 otherwise. */
int mscr_workspace_map_force_capable_at(const mscr_workspace_map *map, double x, double y);

/* [m] distance from (x, y) to the nearest edge of the reachable set's outlines; INFINITY when it has none. With
 * mscr_workspace_map_contains it says how far outside (or inside) the set a target lies. */
double mscr_workspace_map_boundary_distance(const mscr_workspace_map *map, double x, double y);

/* The sample whose step-1 tip is nearest to (x, y) [m] (ties go to the smaller field, then the lower index), or NULL
 * for a map without samples. This is the first guess of a reach: its (field, field_angle) puts the tip within about
 * half a grid cell of the target when the target is reachable. Mind `mirrored` when re-solving it. */
const mscr_workspace_map_sample *mscr_workspace_map_nearest(const mscr_workspace_map *map, double x, double y);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_WORKSPACE_MAP_H */
