#include "flags.h"

/* Each row without its value. A field is a magnitude in [0, the tool's limit]; B2 presses, so it is positive; a force
 * is a positive magnitude; an angle is within a turn either way. */
static const option shared[FLAG_COUNT] = {
    [FLAG_DESIGN] = {.name = "--design", .kind = TEXT},
    [FLAG_DESIGN_FILE] = {.name = "--design-file", .kind = TEXT},
    [FLAG_ELEMENTS] = {.name = "--elements", .kind = COUNT, .min = 1, .max = MSCR_ELEMENTS_MAX},
    /* paper or second-order, read by scheme_parse. */
    [FLAG_SCHEME] = {.name = "--scheme", .kind = TEXT},
    [FLAG_MAX_FIELD_MT] = {.name = "--max-field-mT", .kind = NUMBER, .min = 1e-9, .max = FIELD_LIMIT_MT},
    /* The shaft's flags are read as text by model_open, so that a value given as 0 is told from one not given. */
    [FLAG_ADVANCE_M] = {.name = "--advance-m", .kind = TEXT},
    [FLAG_SHAFT_SHEAR_MODULUS_PA] = {.name = "--shaft-shear-modulus-Pa", .kind = TEXT},
    [FLAG_SHAFT_DIAMETER_M] = {.name = "--shaft-diameter-m", .kind = TEXT},
    [FLAG_SHAFT_RIGID] = {.name = "--shaft-rigid", .kind = SWITCH},
    [FLAG_FIELD_MT] = {.name = "--field-mT", .kind = NUMBER, .min = 0.0, .max = FIELD_LIMIT_MT},
    [FLAG_B1_MT] = {.name = "--b1-mT", .kind = NUMBER, .min = 0.0, .max = FIELD_LIMIT_MT},
    [FLAG_B2_MT] = {.name = "--b2-mT", .kind = POSITIVE, .max = FIELD_LIMIT_MT},
    [FLAG_ANGLE_DEG] = {.name = "--angle-deg", .kind = NUMBER, .min = -ANGLE_LIMIT_DEG, .max = ANGLE_LIMIT_DEG},
    [FLAG_AZIMUTH_DEG] = {.name = "--azimuth-deg", .kind = NUMBER, .min = -ANGLE_LIMIT_DEG, .max = ANGLE_LIMIT_DEG},
    [FLAG_FORCE_MIN_N] = {.name = "--force-min-N", .kind = POSITIVE, .max = FORCE_LIMIT_N},
    [FLAG_FORCE_MAX_N] = {.name = "--force-max-N", .kind = POSITIVE, .max = FORCE_LIMIT_N},
    [FLAG_PRESS_N] = {.name = "--press-N", .kind = POSITIVE, .max = FORCE_LIMIT_N},
    /* MIN,MAX [m], read by advance_range_parse. */
    [FLAG_ADVANCE_RANGE_M] = {.name = "--advance-range-m", .kind = TEXT},
    /* A calibration file, its limits file and a point X,Y,Z [m], read by navigation.h. */
    [FLAG_SYSTEM] = {.name = "--system", .kind = TEXT},
    [FLAG_LIMITS] = {.name = "--limits", .kind = TEXT},
    [FLAG_AT_M] = {.name = "--at-m", .kind = TEXT},
    [FLAG_CLAMP_AT_M] = {.name = "--clamp-at-m", .kind = TEXT},
    /* The clamp's roll, pitch and yaw R,P,Y [deg] and one current per coil [A], read by navigation.h. */
    [FLAG_CLAMP_RPY_DEG] = {.name = "--clamp-rpy-deg", .kind = TEXT},
    [FLAG_CURRENTS_A] = {.name = "--currents-A", .kind = TEXT},
    /* The uniform field's model even where a navigation system's field is known (for comparison). */
    [FLAG_UNIFORM] = {.name = "--uniform", .kind = SWITCH},
    /* The voxels divide the elements (at most MSCR_ELEMENTS_MAX); a design space may allow fewer (its check says so).
     */
    [FLAG_VOXELS] = {.name = "--voxels", .kind = COUNT, .min = 1, .max = MSCR_ELEMENTS_MAX},
    [FLAG_PHI_SET] = {.name = "--phi-set", .kind = TEXT},
    [FLAG_THREADS] = {.name = "--threads", .kind = COUNT, .min = 0, .max = THREADS_MAX},
    [FLAG_SVG] = {.name = "--svg", .kind = TEXT},
    [FLAG_PLOT] = {.name = "--plot", .kind = TEXT},
    [FLAG_OUT] = {.name = "--out", .kind = TEXT},
    [FLAG_JSON] = {.name = "--json", .kind = SWITCH},
};

option flag(shared_flag f, void *value)
{
  option o = shared[f];
  o.value = value;
  return o;
}

option flag_as(shared_flag f, const char *name, void *value)
{
  option o = flag(f, value);
  o.name = name;
  return o;
}
