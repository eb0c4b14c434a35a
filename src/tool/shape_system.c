#include "shape_system.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "figures_space.h"
#include "mscr/mscr_currents.h"
#include "mscr/mscr_rod3.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "system_rod3.h"

/* Room for one reason sentence from the library. */
#define WHY_MAX 1024

int shape_system_check(const char *cmd, const shape_system_args *a)
{
  if (a->plan.system) return 0;
  /* --limits and --clamp-at-m by plan_system_open's rule, which without --system loads nothing. */
  plan_system ps;
  const int code = plan_system_open(cmd, &a->plan, &ps);
  if (code) return code;
  if (a->rpy) return cli_error(cmd, "--clamp-rpy-deg needs --system");
  if (a->currents) return cli_error(cmd, "--currents-A needs --system");
  if (a->uniform) return cli_error(cmd, "--uniform needs --system (without it the field is uniform)");
  return 0;
}

/* What the answer says about the system: the currents, the clamp's pose, the field and gradient there. */
typedef struct {
  const plan_system *ps;
  const double *currents;
  double rpy_deg[3];
  double b[3], g5[5]; /* [T], [T/m] at the clamp, in its frame */
} shape_pose;

static void json_pose(json_writer *j, const shape_pose *p)
{
  const mscr_system *s = p->ps->system;
  double g_mT[5];
  for (int k = 0; k < 5; ++k)
    g_mT[k] = p->g5[k] * MT_PER_T;
  json_numbers(j, "gradient_mT_per_m", g_mT, 5);
  json_system(j, s);
  json_numbers(j, "currents_A", p->currents, mscr_system_coil_count(s));
  json_numbers(j, "clamp_at_m", p->ps->clamp, 3);
  json_numbers(j, "clamp_rpy_deg", p->rpy_deg, 3);
  json_bool(j, "in_workspace", !p->ps->warning[0]);
  if (p->ps->warning[0]) json_string(j, "system_warning", p->ps->warning);
}

static void print_pose(const shape_pose *p)
{
  const mscr_system *s = p->ps->system;
  printf("  system     '%s', clamp at (%g, %g, %g) m, roll, pitch, yaw (%g, %g, %g) deg\n", mscr_system_name(s),
         p->ps->clamp[0], p->ps->clamp[1], p->ps->clamp[2], p->rpy_deg[0], p->rpy_deg[1], p->rpy_deg[2]);
  if (p->ps->warning[0]) printf("  warning    %s\n", p->ps->warning);
  printf("  currents   ");
  for (size_t k = 0; k < mscr_system_coil_count(s); ++k)
    printf("%s%s %.6g A", k ? ", " : "", mscr_system_coil_name(s, k), p->currents[k]);
  printf("\n");
  print_field_and_gradient(p->b, p->g5);
}

/* The tip tangent's angle [rad] from +x in the bending plane of azimuth alpha: the planar tip angle when the rod
 * lies in that plane. */
static double tip_angle_in_plane(const double t[3], double azimuth)
{
  return atan2(t[1] * cos(azimuth) + t[2] * sin(azimuth), t[0]);
}

/* The 3-D answer st3 (status s3) beside the uniform one st (status su) in the field f. */
static void json_rod3(json_writer *j, model *m, const mscr_state3 *st3, mscr_status s3, const mscr_state *st,
                      mscr_status su, const shape_field *f, const shape_pose *pose)
{
  double uniform_tip[3];
  mscr_space_from_plane(st->tip_x, st->tip_y, f->azimuth, uniform_tip);
  json_string(j, "model", "rod3");
  json_number(j, "tip_angle_deg", degrees(tip_angle_in_plane(st3->tip_tangent, f->azimuth)));
  json_number(j, "tip_x_m", st3->tip[0]);
  json_number(j, "tip_y_m", st3->tip[1]);
  json_number(j, "tip_z_m", st3->tip[2]);
  json_numbers(j, "tip_tangent", st3->tip_tangent, 3);
  if (st3->stable < 0)
    json_number(j, "stable", NAN);
  else
    json_bool(j, "stable", st3->stable);
  json_number(j, "azimuth_deg", degrees(f->azimuth));
  json_number(j, "advance_m", m->kit->rod->advance);
  json_points3(j, "centerline", st3->point, st3->n_points);
  json_number(j, "field_mT", f->field_mT);
  json_number(j, "angle_deg", f->angle_deg);
  json_field_vector(j, f->field, f->field_angle, f->azimuth);
  json_integer(j, "elements", (long long)m->kit->rod->n_elements);
  json_string(j, "scheme", mscr_scheme_name(m->kit->rod->scheme));
  json_number(j, "min_pivot_Nm", st3->min_eigen);
  json_integer(j, "steps", st3->steps);
  json_integer(j, "iterations", st3->iterations);
  if (s3 != MSCR_OK) {
    json_number(j, "field_fraction_reached", st3->scale);
    json_string(j, "message", status_message(s3));
  }
  json_numbers(j, "uniform_tip_m", uniform_tip, 3);
  json_number(j, "uniform_error_m", distance3(st3->tip, uniform_tip));
  json_bool(j, "uniform_stable", st->stable);
  if (su != MSCR_OK) json_string(j, "uniform_message", status_message(su));
  json_pose(j, pose);
}

static void print_rod3(const model *m, const mscr_state3 *st3, mscr_status s3, const mscr_state *st, mscr_status su,
                       const shape_field *f, const shape_pose *pose)
{
  double uniform_tip[3];
  mscr_space_from_plane(st->tip_x, st->tip_y, f->azimuth, uniform_tip);
  printf("shape of the 3-D rod in the field of the coils, %g mT at the clamp, advance %g m (K = %zu, %s)\n",
         f->field_mT, m->kit->rod->advance, m->kit->rod->n_elements, mscr_scheme_name(m->kit->rod->scheme));
  print_pose(pose);
  if (s3 != MSCR_OK)
    printf("  no equilibrium: %s; the last one reached, at %g of the field, follows\n", status_message(s3), st3->scale);
  printf("  tip        x = %.6g m, y = %.6g m, z = %.6g m\n", st3->tip[0], st3->tip[1], st3->tip[2]);
  printf("  stable     %s\n", verdict(st3->stable));
  printf("  uniform    x = %.6g m, y = %.6g m, z = %.6g m in the uniform field of the clamp's%s\n", uniform_tip[0],
         uniform_tip[1], uniform_tip[2], su == MSCR_OK ? "" : " (no equilibrium: the last one reached)");
  printf("  error      %.6g mm between the tips\n", distance3(st3->tip, uniform_tip) * MT_PER_T);
}

/* The currents of the answer into currents: the given ones within the limits, or the backward model's for the field of
 * the flags at the clamp (turned into the system's frame). 0, or the exit code after one error line. */
static int shape_currents(const char *cmd, const field_args *fa, const shape_system_args *a, const plan_system *ps,
                          const double rotation[9], double *currents)
{
  double bc[3];
  mscr_space_field_vector(fa->field, fa->field_angle, fa->azimuth, bc);
  return rod3_currents(cmd, a->currents, bc, ps->system, ps->clamp, rotation, currents);
}

int shape_in_system(const char *cmd, const field_args *fa, model *m, const shape_system_args *a)
{
  if (a->currents && (fa->field_given || fa->azimuth_given))
    return cli_error(cmd, "give either --currents-A or the field at the clamp (--field-mT, --angle-deg, "
                          "--azimuth-deg), not both");
  if (!a->currents && fa->azimuth_given && !fa->field_given) return cli_error(cmd, "--field-mT is required");
  if (!a->currents && !fa->field_given)
    return cli_error(cmd, "with --system, the currents (--currents-A I1,I2,...) or the field at the clamp "
                          "(--field-mT B --angle-deg PSI) are required");
  plan_system ps;
  int code;
  if ((code = plan_system_open(cmd, &a->plan, &ps)) != 0) return code;
  shape_pose pose = {.ps = &ps};
  double rotation[9], currents[MSCR_SYSTEM_COILS_MAX] = {0};
  mscr_rotation_rpy(0.0, 0.0, 0.0, rotation);
  if (a->rpy && (code = rpy_parse(cmd, "--clamp-rpy-deg", a->rpy, pose.rpy_deg, rotation)) != 0) goto done;
  if ((code = shape_currents(cmd, fa, a, &ps, rotation, currents)) != 0) goto done;
  pose.currents = currents;

  mscr_field3_system fs;
  mscr_field3_system_set(&fs, ps.system, ps.clamp, rotation, currents);
  const mscr_field3 field = {.eval = mscr_field3_system_eval, .context = &fs};
  double g[9];
  if ((code = rod3_field_at_clamp(cmd, &fs, pose.b, g)) != 0) goto done;
  const double g5[5] = {g[0], g[1], g[2], g[4], g[5]};
  memcpy(pose.g5, g5, sizeof g5);

  /* The uniform field: the flags' as given, or the currents' at the clamp. */
  shape_field f = {.field_mT = fa->field_mT,
                   .angle_deg = fa->angle_deg,
                   .azimuth_deg = fa->azimuth_deg,
                   .field = fa->field,
                   .field_angle = fa->field_angle,
                   .azimuth = fa->azimuth};
  if (a->currents) {
    mscr_space_field_of_vector(pose.b, &f.field, &f.field_angle, &f.azimuth);
    f.field_mT = f.field * MT_PER_T;
    f.angle_deg = degrees(f.field_angle);
    f.azimuth_deg = degrees(f.azimuth);
    if ((code = model_check_field(cmd, "the field of the currents at the clamp,", f.field_mT, m)) != 0) goto done;
  }
  if (ps.warning[0]) fprintf(stderr, "mscr %s: warning: %s\n", cmd, ps.warning);

  const mscr_rod *rod = m->kit->rod;
  const mscr_state *st = m->kit->free_state;
  const mscr_status su = mscr_shape_solve(rod, f.field, f.field_angle, &m->params, m->kit->scratch, m->kit->free_state);
  if ((code = status_exit_code(su)) == EXIT_BAD_INPUT) {
    code = cli_error(cmd, "%s (the uniform field %g mT at %g deg, azimuth %g deg)", status_message(su), f.field_mT,
                     f.angle_deg, f.azimuth_deg);
    goto done;
  }

  if (a->uniform) {
    char why[WHY_MAX];
    if (fa->svg && fig_space_shape_write(fa->svg, rod, st, f.azimuth, why, sizeof why) != 0) {
      code = output_error(cmd, "--svg", why);
      goto done;
    }
    if (fa->json) {
      json_writer j;
      json_begin(&j, stdout);
      shape_uniform_json(&j, m, st, su, &f);
      json_string(&j, "model", "uniform");
      json_pose(&j, &pose);
      json_end(&j);
    } else {
      shape_uniform_print(m, st, su, &f);
      printf("  model      uniform, the field at the clamp over the whole catheter\n");
      print_pose(&pose);
      if (fa->svg) printf("wrote      %s\n", fa->svg);
    }
    goto done;
  }

  mscr_rod3_work *w = mscr_rod3_work_alloc(rod->n_elements);
  mscr_state3 *st3 = mscr_state3_alloc(rod->n_elements, mscr_space_centerline_points(rod));
  if (!w || !st3) {
    mscr_rod3_work_free(w);
    mscr_state3_free(st3);
    code = status_error(cmd, MSCR_ENOMEM, NULL, status_message(MSCR_ENOMEM));
    goto done;
  }
  char why[WHY_MAX] = "";
  const mscr_status s3 = mscr_rod3_solve(rod, &field, NULL, NULL, &m->params, w, st3, why, sizeof why);
  const int code3 = status_exit_code(s3);
  if (code3 == EXIT_BAD_INPUT) {
    code = cli_error(cmd, "the 3-D rod in the field of '%s': %s", mscr_system_name(ps.system),
                     why[0] ? why : status_message(s3));
  } else if (s3 == MSCR_ENOMEM) {
    code = status_error(cmd, s3, NULL, status_message(s3));
  } else if (fa->svg && fig_space_shape3_write(fa->svg, rod, st3->point, st3->n_points, st, f.azimuth, why,
                                                sizeof why) != 0) {
    code = output_error(cmd, "--svg", why);
  } else {
    if (code3 > code) code = code3;
    if (fa->json) {
      json_writer j;
      json_begin(&j, stdout);
      json_rod3(&j, m, st3, s3, st, su, &f, &pose);
      json_end(&j);
    } else {
      print_rod3(m, st3, s3, st, su, &f, &pose);
      if (fa->svg) printf("wrote      %s\n", fa->svg);
    }
  }
  mscr_rod3_work_free(w);
  mscr_state3_free(st3);
done:
  plan_system_close(&ps);
  return code;
}
