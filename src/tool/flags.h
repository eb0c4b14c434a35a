/* The flags that several subcommands take, each declared once with its one range: a command puts
 * flag(FLAG_ANGLE_DEG, &angle_deg) into its option table, and a flag of the same kind under another name takes the
 * same range with flag_as(FLAG_ANGLE_DEG, "--from-angle-deg", &from_angle_deg). */
#ifndef TOOL_FLAGS_H
#define TOOL_FLAGS_H

#include "mscr/mscr_rod.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_workspace_map.h"
#include "options.h"

/* Limits of the tool on values that the library would accept but that no navigation system or sensible run asks for:
 * a field of 1 T is far beyond a clinical magnetic navigation system (about 0.1 T), a force of 1 MN is no catheter's
 * (they press with 0.1 to 0.4 N). A rod's elements (--elements and a shaft's) are bounded by the core's
 * MSCR_ELEMENTS_MAX (mscr_rod.h), a map's work by MSCR_WORKSPACE_MAP_WORK_MAX (mscr_workspace_map.h), a map in space's by
 * MSCR_SPACE_MAP_WORK_MAX (mscr_space.h). */
#define FIELD_LIMIT_MT 1000.0
#define FORCE_LIMIT_N 1e6
/* Field angles are accepted in [-360, 360] degrees. */
#define ANGLE_LIMIT_DEG 360.0
/* Threads of a map, a GA run or a certification; 0 means all cores. */
#define THREADS_MAX 1024

/* A numeric macro as text, for the help: TEXT_OF(MSCR_ELEMENTS_MAX) is "2000". */
#define TEXT_OF_(x) #x
#define TEXT_OF(x) TEXT_OF_(x)

/* The bounds of the core in the help of the commands that take an advance or a map. */
#define BOUND_ELEMENTS_HELP                                                                                            \
  "                         a rod has at most " TEXT_OF(                                                               \
      MSCR_ELEMENTS_MAX) " elements, K and the shaft's (about one per\n"                                               \
                         "                         element length of the magnetic portion: the default rod takes at "  \
                         "most 570 mm)\n"
#define BOUND_MAP_HELP                                                                                                 \
  "                         a map's work, the rod's elements times the grid's samples, is at most " TEXT_OF(           \
      MSCR_WORKSPACE_MAP_WORK_MAX) "\n"
/* And the bound on the sum over the advances of a map in space. */
#define BOUND_SPACE_MAP_HELP                                                                                           \
  "                         over a range of advances, the sum of their maps' work is at most " TEXT_OF(               \
      MSCR_SPACE_MAP_WORK_MAX) "\n"

typedef enum {
  /* the model: the design, its discretisation, its field limit and its shaft (model.h) */
  FLAG_DESIGN,
  FLAG_DESIGN_FILE,
  FLAG_ELEMENTS,
  FLAG_SCHEME,
  FLAG_MAX_FIELD_MT,
  FLAG_ADVANCE_M,
  FLAG_SHAFT_SHEAR_MODULUS_PA,
  FLAG_SHAFT_DIAMETER_M,
  FLAG_SHAFT_RIGID,
  /* the field and the force */
  FLAG_FIELD_MT,
  FLAG_B1_MT,
  FLAG_B2_MT,
  FLAG_ANGLE_DEG,
  FLAG_AZIMUTH_DEG,
  FLAG_FORCE_MIN_N,
  FLAG_FORCE_MAX_N,
  FLAG_PRESS_N,
  FLAG_ADVANCE_RANGE_M,
  /* the navigation system (navigation.h) */
  FLAG_SYSTEM,
  FLAG_LIMITS,
  FLAG_AT_M,
  FLAG_CLAMP_AT_M,
  FLAG_CLAMP_RPY_DEG,
  FLAG_CURRENTS_A,
  FLAG_UNIFORM,
  /* design spaces */
  FLAG_VOXELS,
  FLAG_PHI_SET,
  /* the run and its output */
  FLAG_THREADS,
  FLAG_SVG,
  FLAG_PLOT,
  FLAG_OUT,
  FLAG_JSON,
  FLAG_COUNT
} shared_flag;

/* The row of flag f, its parsed value going to value (of the type its kind names, see option_kind). */
option flag(shared_flag f, void *value);

/* The row of flag f under another name: a flag of the same kind, with the same range. */
option flag_as(shared_flag f, const char *name, void *value);

#endif /* TOOL_FLAGS_H */
