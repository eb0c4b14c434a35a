/* mscr shape in a navigation system's field (--system): the 3-D rod in the field the coils really make along the
 * catheter (mscr_rod3.h), beside the uniform-field answer for the field at the clamp, and the distance of their
 * tips. */
#ifndef TOOL_SHAPE_SYSTEM_H
#define TOOL_SHAPE_SYSTEM_H

#include "model.h"
#include "navigation.h"

/* The flags of shape with a system. Put SHAPE_SYSTEM_OPTIONS(&args) among the command's optional flags. */
typedef struct {
  plan_system_args plan; /* --system, --limits, --clamp-at-m */
  const char *rpy;       /* --clamp-rpy-deg R,P,Y, or NULL */
  const char *currents;  /* --currents-A I1,I2,..., or NULL */
  int uniform;           /* --uniform */
} shape_system_args;

#define SHAPE_SYSTEM_OPTIONS(args)                                                                                     \
  PLAN_SYSTEM_OPTIONS(&(args)->plan), flag(FLAG_CLAMP_RPY_DEG, &(args)->rpy),                                          \
      flag(FLAG_CURRENTS_A, &(args)->currents), flag(FLAG_UNIFORM, &(args)->uniform)

#define SHAPE_SYSTEM_HELP                                                                                              \
  SYSTEM_HELP LIMITS_HELP                                                                                              \
  "  --clamp-at-m X,Y,Z     where the catheter's clamp sits in the system's frame [m] (default 0,0,0)\n"             \
  "  --clamp-rpy-deg R,P,Y  the clamp's roll, pitch and yaw [deg] about the system's fixed x, y and z axes (default\n" \
  "                         0,0,0: the catheter leaves the clamp along the system's +x)\n"                            \
  "  --currents-A I1,I2,... the coil currents [A], in the order of the calibration's Coil_List, instead of the\n"      \
  "                         field's flags (which, with --system, are the field at the clamp in the clamp's frame,\n"  \
  "                         made by the backward model's currents)\n"                                                 \
  "  --uniform              the uniform-field answer only, for the field at the clamp (the model without --system)\n"

/* The uniform field of an answer, as given (mT, deg) and in SI (T, rad): the field's strength, its angle from +x in the
 * bending plane and the plane's azimuth. */
typedef struct {
  double field_mT, angle_deg, azimuth_deg;
  double field, field_angle, azimuth;
} shape_field;

/* The uniform answer of state st (status s) in the field f, as mscr shape without a system writes it (cmd_shape.c):
 * the JSON members, and the text. */
void shape_uniform_json(json_writer *j, model *m, const mscr_state *st, mscr_status s, const shape_field *f);
void shape_uniform_print(const model *m, const mscr_state *st, mscr_status s, const shape_field *f);

/* Refuse the flags of a system without --system: 0, or the exit code after one error line. */
int shape_system_check(const char *cmd, const shape_system_args *a);

/* The answer of shape with a->plan.system given, on the model m and the field flags fa (which may carry no field,
 * fa->field_given 0, when the currents are given): the exit code, the answer printed (or one error line). */
int shape_in_system(const char *cmd, const field_args *fa, model *m, const shape_system_args *a);

#endif /* TOOL_SHAPE_SYSTEM_H */
