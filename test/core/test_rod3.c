/* The 3-D rod solver against truth.
 *  1. In a uniform field, with either scheme, its equilibria are the planar solvers' states rotated into the field's
 *     bending plane (mscr_shape_solve, mscr_contact_solve, mscr_space_centerline): every centreline point and every
 *     element's rotation to 1e-9 of the length, and the wall's force likewise, on designs with rigid magnets, a uniform
 *     rod and advanced shafts, for fields of 5 to 80 mT of several angles and azimuths. The clamp's joint carries the
 *     loads' force and moment, and the verdict is the planar one.
 *  2. In a linear gradient field of a real system's size (20 mT, 0.3 T/m) it matches a brute-force solve of the
 *     discrete energy written here from its definition (below), free and pinned, and the clamp's loads are the sum of
 *     the elements' forces and torques.
 *  3. In the field of the example three-coil system its tip converges at second order in 1/K (the paper's scheme at
 *     first order), and both tend to the same limit.
 *  4. A field callback that is undefined somewhere gives MSCR_EFIELD with a sentence and, in out, the last
 *     equilibrium (of the field's fraction out->scale < 1), never what out held before; wrong sizes give MSCR_EINVAL
 *     with a sentence.
 *  5. A warm start from a nearby field's state gives the state that a solve from zero gives.
 *
 * The brute force knows nothing of the solver: its unknowns are the joints' rotation vectors k_i (R_i = R_{i-1}
 * exp([k_i]), so that log(R_{i-1}^T R_i) = k_i), its energy is
 *     E = sum_i (EI_i (k_y^2 + k_z^2) + GJ_i k_x^2) / (2 l_i) - sum_i AM_i ds t_i . B(x_i) - F . p_tip,
 * EI_i = rod->bending[i], GJ_i = (2/3) EI_i, x_i the element's midpoint from p_0 = (offset, 0, 0), and its gradient
 * is the complex step Im E(k + i h e_a) / h, exact to rounding (no difference is taken). Newton's method on that
 * gradient (its Jacobian by central differences of it, which affects only the rate) follows the branch from the
 * straight rod as the field rises; pinned, the same on the Lagrangian with the tip held, the multiplier being F. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_permutation.h>
#include <gsl/gsl_vector.h>

#include "mscr/mscr_contact.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_currents.h"
#include "mscr/mscr_rod3.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_system.h"
#include "mscr_test.h"

static const double OPTIMUM[10] = MSCR_TEST_DEFAULT_DESIGN;
static const double UNIFORM[10] = {0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2};
static const double TIP_MAGNET[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 1};

static int verbose;

/* ---- rods, states and fields ----------------------------------------------------------------------------------- */

static mscr_rod *rod_of(const double *phi, size_t k, mscr_scheme scheme, mscr_params *p)
{
  mscr_material m;
  mscr_material_default(&m);
  mscr_params_default(p);
  p->elements = k;
  p->scheme = scheme;
  mscr_rod *rod = NULL;
  char why[256] = "";
  if (mscr_rod_from_design(&m, phi, 10, p, &rod, why, sizeof why) != MSCR_OK) {
    fprintf(stderr, "rod: %s\n", why);
    exit(EXIT_FAILURE);
  }
  return rod;
}

/* The plain rod advanced by s [m] on the default shaft, soft or rigid. */
static mscr_rod *advanced(const mscr_rod *plain, int rigid, double s)
{
  mscr_material m;
  mscr_material_default(&m);
  mscr_shaft shaft;
  mscr_shaft_default(&shaft, &m);
  shaft.rigid = rigid;
  mscr_rod *rod = NULL;
  char why[256] = "";
  if (mscr_rod_advance(plain, &shaft, s, &rod, why, sizeof why) != MSCR_OK) {
    fprintf(stderr, "advance: %s\n", why);
    exit(EXIT_FAILURE);
  }
  return rod;
}

/* [m] the catheter's length beyond the clamp: the yardstick of the tolerances. */
static double free_length(const mscr_rod *rod) { return mscr_rod_unloaded_tip(rod); }

static mscr_state3 *state3_for(const mscr_rod *rod)
{
  mscr_state3 *s = mscr_state3_alloc(rod->n_elements, mscr_space_centerline_points(rod));
  if (!s) exit(EXIT_FAILURE);
  return s;
}

/* The largest distance between corresponding points of two lists of n points (3 n doubles each). */
static double points_apart(const double *a, const double *b, size_t n)
{
  double worst = 0.0;
  for (size_t j = 0; j < n; j++)
    worst = fmax(worst, sqrt((a[3 * j] - b[3 * j]) * (a[3 * j] - b[3 * j]) +
                             (a[3 * j + 1] - b[3 * j + 1]) * (a[3 * j + 1] - b[3 * j + 1]) +
                             (a[3 * j + 2] - b[3 * j + 2]) * (a[3 * j + 2] - b[3 * j + 2])));
  return worst;
}

/* The largest difference of the entries of n pairs of rotations (9 doubles each). */
static double rotations_apart(const double *a, const double *b, size_t n)
{
  double worst = 0.0;
  for (size_t j = 0; j < 9 * n; j++)
    worst = fmax(worst, fabs(a[j] - b[j]));
  return worst;
}

/* The rotations of the planar state turned into the bending plane of azimuth alpha, the clamp's frame held:
 * Q Rz(theta_i) Q^T with Q = Rx(alpha). Q Rz(theta_i) alone (the whole planar rod turned, as mscr_state3_from_planar
 * writes it) turns the clamp's frame with it; the right factor Q^T turns it back and leaves every joint's rotation
 * vector Q k_i: the same bending and the same twist, so the same energy. */
static void planar_rotations(const mscr_state *planar, double alpha, double *rot)
{
  const double ca = cos(alpha), sa = sin(alpha);
  const double q[9] = {1, 0, 0, 0, ca, -sa, 0, sa, ca};
  for (size_t i = 0; i < planar->n_elements; i++) {
    const double c = cos(planar->theta[i]), s = sin(planar->theta[i]);
    const double rz[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
    double qr[9];
    for (int r = 0; r < 3; r++)
      for (int j = 0; j < 3; j++)
        qr[3 * r + j] = q[3 * r] * rz[j] + q[3 * r + 1] * rz[3 + j] + q[3 * r + 2] * rz[6 + j];
    for (int r = 0; r < 3; r++)
      for (int j = 0; j < 3; j++) /* (Q Rz) Q^T */
        rot[9 * i + 3 * r + j] = qr[3 * r] * q[3 * j] + qr[3 * r + 1] * q[3 * j + 1] + qr[3 * r + 2] * q[3 * j + 2];
  }
}

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

static double apart3(const double a[3], const double b[3])
{
  const double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  return norm3(d);
}

/* [N] the force scale of a rod: a force F moves the tip by about F L^2 / EI, so a tip known to eps L makes the force
 * known to about eps EI / L^2 (the stiffest finite element's EI, over the free length). */
static double force_scale(const mscr_rod *rod)
{
  double ei = 0.0;
  for (size_t i = 0; i < rod->n_elements; i++)
    if (isfinite(rod->stiffness[i])) ei = fmax(ei, rod->stiffness[i]);
  const double l = free_length(rod);
  return ei / (l * l);
}

/* A linear field B(x) = b + g x (g row-major, g[3 r + c] = dB_r / dx_c). */
typedef struct {
  double b[3], g[9];
} linear_field;

static int linear_eval(void *context, const double p[3], double b[3], double g[9])
{
  const linear_field *f = context;
  for (int r = 0; r < 3; r++)
    b[r] = f->b[r] + f->g[3 * r] * p[0] + f->g[3 * r + 1] * p[1] + f->g[3 * r + 2] * p[2];
  memcpy(g, f->g, 9 * sizeof *g);
  return 0;
}

static linear_field linear_scaled(const linear_field *f, double s)
{
  linear_field out;
  for (int i = 0; i < 3; i++)
    out.b[i] = s * f->b[i];
  for (int i = 0; i < 9; i++)
    out.g[i] = s * f->g[i];
  return out;
}

/* The example three-coil system, without its limits (the rod does not need them). */
static mscr_system *three_coils(void)
{
  char cal[1200], why[512] = "";
  snprintf(cal, sizeof cal, "%s/config/systems/three_coils.yaml", mscr_test_source_dir());
  mscr_system *s = NULL;
  if (mscr_system_load(cal, NULL, &s, why, sizeof why) != MSCR_OK) {
    fprintf(stderr, "three_coils: %s\n", why);
    exit(EXIT_FAILURE);
  }
  return s;
}

/* The three-coil system's field at a clamp near its centre (turned by roll, pitch and yaw), its currents those of
 * b_clamp [T] (in the clamp's frame) at the clamp. */
static void coil_field(mscr_field3_system *f, const mscr_system *s, const double clamp[3], const double rpy[3],
                       const double b_clamp[3])
{
  double r[9], b_sys[3], currents[3];
  mscr_rotation_rpy(rpy[0], rpy[1], rpy[2], r);
  for (int i = 0; i < 3; i++)
    b_sys[i] = r[3 * i] * b_clamp[0] + r[3 * i + 1] * b_clamp[1] + r[3 * i + 2] * b_clamp[2];
  char why[256] = "";
  if (mscr_system_currents(s, clamp, b_sys, 0, currents, NULL, why, sizeof why) != MSCR_OK) {
    fprintf(stderr, "currents: %s\n", why);
    exit(EXIT_FAILURE);
  }
  mscr_field3_system_set(f, s, clamp, r, currents);
}

/* [N m] the moment of the loads in a uniform field b about the clamp's joint p_0: the elements' torques
 * AM ds t_i x b (rot: the elements' rotations) and the wall's force on the tip. */
static void uniform_clamp_moment(const mscr_rod *rod, const double *rot, const double b[3], const double tip[3],
                                 const double force[3], double m[3])
{
  const double arm[3] = {tip[0] - rod->offset, tip[1], tip[2]};
  m[0] = arm[1] * force[2] - arm[2] * force[1];
  m[1] = arm[2] * force[0] - arm[0] * force[2];
  m[2] = arm[0] * force[1] - arm[1] * force[0];
  for (size_t i = 0; i < rod->n_elements; i++) {
    const double *r = rot + 9 * i, am = rod->moment[i] * rod->ds;
    m[0] += am * (r[3] * b[2] - r[6] * b[1]);
    m[1] += am * (r[6] * b[0] - r[0] * b[2]);
    m[2] += am * (r[0] * b[1] - r[3] * b[0]);
  }
}

/* ---- 1. a uniform field: the rotated planar states ------------------------------------------------------------- */

/* Positions, rotations and the force within 1e-9 of the length (of the force scale): the planar solvers and this
 * one both stop at 1e-12 rad of residual, and the rod's sensitivity takes that to well below 1e-9 L. */
static const double UNIFORM_TOL = 1e-9;

typedef struct {
  double b1, psi_deg, azimuth_deg, b2; /* [T], [deg], [deg], [T] (b2 0: no step 2) */
} uniform_case;

static double uniform_worst_points, uniform_worst_force;
static size_t uniform_compared, contact_compared;

static void compare_uniform(const char *name, const mscr_rod *rod, const mscr_params *p, const uniform_case *c)
{
  const size_t k = rod->n_elements, np = mscr_space_centerline_points(rod);
  const double len = free_length(rod), alpha = c->azimuth_deg * DEG, psi = c->psi_deg * DEG;
  mscr_scratch *w = mscr_scratch_alloc(k);
  mscr_state *s1 = mscr_state_alloc(k), *s2 = mscr_state_alloc(k);
  mscr_rod3_work *w3 = mscr_rod3_work_alloc(k);
  mscr_state3 *t1 = state3_for(rod), *t2 = state3_for(rod);
  double *xyz = malloc(3 * np * sizeof *xyz), *rot = malloc(9 * k * sizeof *rot);
  char why[256] = "";
  if (!w || !s1 || !s2 || !w3 || !xyz || !rot) exit(EXIT_FAILURE);

  const mscr_status planar = mscr_shape_solve(rod, c->b1, psi, p, w, s1);
  CHECK_MSG(planar == MSCR_OK, "%s: the planar step 1 at %g mT, %g deg: %s", name, c->b1 * 1e3, c->psi_deg,
            mscr_strerror(planar));
  mscr_field3_uniform u1, u2;
  mscr_space_field_vector(c->b1, psi, alpha, u1.b);
  const mscr_field3 f1 = {mscr_field3_uniform_eval, &u1};
  const mscr_status st = mscr_rod3_solve(rod, &f1, NULL, NULL, p, w3, t1, why, sizeof why);
  CHECK_MSG(st == MSCR_OK, "%s, %g mT, %g deg, azimuth %g deg: %s (%s)", name, c->b1 * 1e3, c->psi_deg, c->azimuth_deg,
            mscr_strerror(st), why);
  if (planar == MSCR_OK && st == MSCR_OK) {
    mscr_space_centerline(rod, s1, alpha, xyz);
    planar_rotations(s1, alpha, rot);
    const double d = points_apart(t1->point, xyz, np), r = rotations_apart(t1->rotation, rot, k);
    uniform_worst_points = fmax(uniform_worst_points, d / len);
    uniform_compared++;
    if (verbose)
      fprintf(stderr, "uniform %s %g mT %g deg az %g: points %.2g L, rotations %.2g, verdict %d/%d\n", name,
              c->b1 * 1e3, c->psi_deg, c->azimuth_deg, d / len, r, t1->stable, s1->stable);
    CHECK_MSG(d <= UNIFORM_TOL * len && r <= UNIFORM_TOL,
              "%s, %g mT, %g deg, azimuth %g deg: step 1 points %.3g L, rotations %.3g from the planar state", name,
              c->b1 * 1e3, c->psi_deg, c->azimuth_deg, d / len, r);
    CHECK_MSG(apart3(t1->tip, xyz + 3 * (np - 1)) <= UNIFORM_TOL * len, "%s: tip", name);
    CHECK_MSG(apart3(t1->tip_tangent,
                     (const double[3]){rot[9 * (k - 1)], rot[9 * (k - 1) + 3], rot[9 * (k - 1) + 6]}) <= UNIFORM_TOL,
              "%s: tip tangent", name);
    CHECK_MSG(t1->scale == 1.0 && !t1->pinned && norm3(t1->force) == 0.0, "%s: scale %g, pinned %d", name, t1->scale,
              t1->pinned);
    /* A uniform field pulls no element: the clamp carries no force. */
    CHECK_MSG(norm3(t1->clamp_force) <= UNIFORM_TOL * force_scale(rod), "%s: clamp force %g N", name,
              norm3(t1->clamp_force));
    double m[3];
    uniform_clamp_moment(rod, rot, u1.b, xyz + 3 * (np - 1), (const double[3]){0, 0, 0}, m);
    CHECK_MSG(apart3(t1->clamp_moment, m) <= UNIFORM_TOL * force_scale(rod) * len,
              "%s: clamp moment (%g %g %g), the loads' (%g %g %g) N m", name, t1->clamp_moment[0], t1->clamp_moment[1],
              t1->clamp_moment[2], m[0], m[1], m[2]);
    CHECK_MSG(t1->stable == s1->stable, "%s, %g mT, %g deg: verdict %d, the planar one %d (in %d, out %d)", name,
              c->b1 * 1e3, c->psi_deg, t1->stable, s1->stable, s1->stable_in_plane, s1->stable_out_of_plane);
  }

  if (c->b2 > 0.0 && planar == MSCR_OK && st == MSCR_OK) {
    const mscr_status planar2 = mscr_contact_solve(rod, s1, c->b2, p, w, s2);
    if (planar2 == MSCR_OK) {
      mscr_space_field_vector(c->b2, psi, alpha, u2.b);
      const mscr_field3 f2 = {mscr_field3_uniform_eval, &u2};
      const mscr_status st2 = mscr_rod3_contact(rod, &f2, t1, &f1, p, w3, t2, why, sizeof why);
      CHECK_MSG(st2 == MSCR_OK, "%s, %g -> %g mT, %g deg, azimuth %g deg: step 2 %s (%s)", name, c->b1 * 1e3,
                c->b2 * 1e3, c->psi_deg, c->azimuth_deg, mscr_strerror(st2), why);
      if (st2 == MSCR_OK) {
        mscr_space_centerline(rod, s2, alpha, xyz);
        planar_rotations(s2, alpha, rot);
        double want_force[3];
        mscr_space_from_plane(s2->force_x, s2->force_y, alpha, want_force);
        const double d = points_apart(t2->point, xyz, np), r = rotations_apart(t2->rotation, rot, k);
        const double df = apart3(t2->force, want_force), fs = force_scale(rod) + norm3(want_force);
        uniform_worst_points = fmax(uniform_worst_points, d / len);
        uniform_worst_force = fmax(uniform_worst_force, df / fs);
        contact_compared++;
        if (verbose)
          fprintf(stderr, "  step 2 to %g mT: points %.2g L, rotations %.2g, force %.4g N off by %.2g, verdict %d/%d\n",
                  c->b2 * 1e3, d / len, r, norm3(want_force), df / fs, t2->stable, s2->stable);
        CHECK_MSG(d <= UNIFORM_TOL * len && r <= UNIFORM_TOL && df <= UNIFORM_TOL * fs,
                  "%s, %g -> %g mT, %g deg, azimuth %g deg: step 2 points %.3g L, rotations %.3g, force %.3g of "
                  "%.3g N from the planar state",
                  name, c->b1 * 1e3, c->b2 * 1e3, c->psi_deg, c->azimuth_deg, d / len, r, df, norm3(want_force));
        CHECK(t2->pinned == 1 && t2->scale == 1.0);
        /* The tip stays where step 1 left it. */
        CHECK_MSG(apart3(t2->tip, t1->tip) <= UNIFORM_TOL * len, "%s: the pinned tip moved by %.3g L", name,
                  apart3(t2->tip, t1->tip) / len);
        /* A uniform field pulls no element: the clamp carries the wall's force alone. */
        CHECK_MSG(apart3(t2->clamp_force, t2->force) <= UNIFORM_TOL * fs, "%s: clamp force %g, wall %g N", name,
                  norm3(t2->clamp_force), norm3(t2->force));
        double m[3];
        uniform_clamp_moment(rod, rot, u2.b, xyz + 3 * (np - 1), want_force, m);
        CHECK_MSG(apart3(t2->clamp_moment, m) <= UNIFORM_TOL * fs * len,
                  "%s: pinned clamp moment (%g %g %g), the loads' (%g %g %g) N m", name, t2->clamp_moment[0],
                  t2->clamp_moment[1], t2->clamp_moment[2], m[0], m[1], m[2]);
        CHECK_MSG(t2->stable == s2->stable, "%s, %g -> %g mT, %g deg: pinned verdict %d, the planar one %d", name,
                  c->b1 * 1e3, c->b2 * 1e3, c->psi_deg, t2->stable, s2->stable);
      }
    }
  }
  free(xyz);
  free(rot);
  mscr_state3_free(t1);
  mscr_state3_free(t2);
  mscr_rod3_work_free(w3);
  mscr_state_free(s1);
  mscr_state_free(s2);
  mscr_scratch_free(w);
}

static void test_uniform_field(void)
{
  const uniform_case cases[] = {
      {0.005, 90.0, 0.0, 0.02}, {0.02, 30.0, 60.0, 0.04},   {0.045, 135.0, -100.0, 0.07},
      {0.08, -45.0, 30.0, 0.0}, {0.01, 150.0, 250.0, 0.03}, {0.06, -120.0, 45.0, 0.075},
  };
  const mscr_scheme schemes[] = {MSCR_SCHEME_PAPER, MSCR_SCHEME_SECOND_ORDER};
  for (size_t sc = 0; sc < 2; sc++) {
    mscr_params p;
    mscr_rod *optimum = rod_of(OPTIMUM, 100, schemes[sc], &p);
    mscr_rod *rods[5] = {optimum, rod_of(TIP_MAGNET, 100, schemes[sc], &p), rod_of(UNIFORM, 100, schemes[sc], &p),
                         advanced(optimum, 0, 0.0105), advanced(optimum, 1, 0.005)};
    const char *names[5] = {"default design", "tip magnet", "uniform rod", "default on a soft shaft 10.5 mm",
                            "default on a rigid shaft 5 mm"};
    for (size_t r = 0; r < 5; r++)
      for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        char name[128];
        snprintf(name, sizeof name, "%s, %s", names[r], mscr_scheme_name(schemes[sc]));
        compare_uniform(name, rods[r], &p, &cases[c]);
      }
    for (size_t r = 0; r < 5; r++)
      mscr_rod_free(rods[r]);
  }
  CHECK_MSG(uniform_compared == 60 && contact_compared >= 40, "%zu step-1 and %zu step-2 states compared",
            uniform_compared, contact_compared);
  printf("test_rod3: uniform field, %zu step-1 and %zu step-2 states: points within %.2g L, force within %.2g of "
         "the planar states\n",
         uniform_compared, contact_compared, uniform_worst_points, uniform_worst_force);
}

/* ---- 2. the brute force in a linear gradient field ------------------------------------------------------------- */

typedef double complex cplx;

/* The complex step: small enough that its square vanishes beside every real part, large enough not to underflow. */
static const double COMPLEX_STEP = 1e-30;

typedef struct {
  const mscr_rod *rod;
  long *unknown;           /* the first of joint i's three unknowns; -1 at a rigid joint (k_i = 0) */
  size_t n;                /* unknowns: 3 per flexible joint */
  linear_field f;          /* the field of the present solve */
  double force[3];         /* [N] the wall's force on the tip (the multiplier when pinned) */
  cplx *xc;                /* n: the complex-stepped unknowns */
  double *grad_p, *grad_m; /* n: the gradient beside the Hessian's column */
} brute;

static void brute_init(brute *e, const mscr_rod *rod)
{
  e->rod = rod;
  e->unknown = malloc(rod->n_elements * sizeof *e->unknown);
  size_t n = 0;
  for (size_t i = 0; i < rod->n_elements; i++) {
    e->unknown[i] = rod->rigid[i] ? -1 : (long)n;
    if (!rod->rigid[i]) n += 3;
  }
  e->n = n;
  e->xc = malloc(n * sizeof *e->xc);
  e->grad_p = malloc(n * sizeof *e->grad_p);
  e->grad_m = malloc(n * sizeof *e->grad_m);
  memset(e->force, 0, sizeof e->force);
  if (!e->unknown || !e->xc || !e->grad_p || !e->grad_m) exit(EXIT_FAILURE);
}

static void brute_free(brute *e)
{
  free(e->unknown);
  free(e->xc);
  free(e->grad_p);
  free(e->grad_m);
}

/* c = a b for row-major 3 x 3 complex matrices. */
static void cmul3(const cplx a[9], const cplx b[9], cplx c[9])
{
  for (int r = 0; r < 3; r++)
    for (int j = 0; j < 3; j++)
      c[3 * r + j] = a[3 * r] * b[j] + a[3 * r + 1] * b[3 + j] + a[3 * r + 2] * b[6 + j];
}

/* exp([k]) = I + a [k] + b [k]^2 with a = sin t / t and b = (1 - cos t) / t^2, t^2 = k . k: both are entire in t^2,
 * summed as series below |t^2| = 1 (to 1e-20) and by csin and ccos above. */
static void cexp3(const cplx k[3], cplx r[9])
{
  const cplx z = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
  cplx a, b;
  if (cabs(z) < 1.0) {
    cplx term_a = 1.0, term_b = 0.5;
    a = term_a;
    b = term_b;
    for (int n = 1; n <= 10; n++) {
      term_a *= -z / ((2.0 * n) * (2.0 * n + 1.0));
      term_b *= -z / ((2.0 * n + 1.0) * (2.0 * n + 2.0));
      a += term_a;
      b += term_b;
    }
  } else {
    const cplx t = csqrt(z);
    a = csin(t) / t;
    b = (1.0 - ccos(t)) / z;
  }
  const cplx h[9] = {0.0, -k[2], k[1], k[2], 0.0, -k[0], -k[1], k[0], 0.0};
  cplx h2[9];
  cmul3(h, h, h2);
  for (int i = 0; i < 9; i++)
    r[i] = (i % 4 == 0 ? 1.0 : 0.0) + a * h[i] + b * h2[i];
}

/* The energy at unknowns x, its tip in tip; the centreline points (3 per point, the clamp, the magnetic base of a
 * rigid shaft, every element's end) and rotations into points and rotations when not NULL (for a real x). */
static cplx brute_energy(const brute *e, const cplx *x, cplx tip[3], double *points, double *rotations)
{
  const mscr_rod *rod = e->rod;
  cplx r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, pos[3] = {rod->offset, 0.0, 0.0}, energy = 0.0;
  size_t j = 0;
  if (points) {
    memset(points, 0, 3 * sizeof *points);
    if (rod->offset > 0.0) {
      j++;
      points[3] = rod->offset;
      points[4] = points[5] = 0.0;
    }
  }
  for (size_t i = 0; i < rod->n_elements; i++) {
    const double l = mscr_rod_element_length(rod, i);
    if (e->unknown[i] >= 0) {
      const cplx *k = x + e->unknown[i];
      const double ei = rod->bending[i], gj = 2.0 / 3.0 * ei;
      energy += (ei * (k[1] * k[1] + k[2] * k[2]) + gj * k[0] * k[0]) / (2.0 * l);
      cplx q[9], next[9];
      cexp3(k, q);
      cmul3(r, q, next);
      memcpy(r, next, sizeof r);
    }
    const cplx t[3] = {r[0], r[3], r[6]};
    if (rod->moment[i] != 0.0) {
      const cplx mid[3] = {pos[0] + 0.5 * l * t[0], pos[1] + 0.5 * l * t[1], pos[2] + 0.5 * l * t[2]};
      cplx tb = 0.0;
      for (int c = 0; c < 3; c++)
        tb += t[c] * (e->f.b[c] + e->f.g[3 * c] * mid[0] + e->f.g[3 * c + 1] * mid[1] + e->f.g[3 * c + 2] * mid[2]);
      energy -= rod->moment[i] * rod->ds * tb;
    }
    for (int c = 0; c < 3; c++)
      pos[c] += l * t[c];
    if (points) {
      j++;
      for (int c = 0; c < 3; c++)
        points[3 * j + c] = creal(pos[c]);
    }
    if (rotations)
      for (int c = 0; c < 9; c++)
        rotations[9 * i + c] = creal(r[c]);
  }
  energy -= e->force[0] * pos[0] + e->force[1] * pos[1] + e->force[2] * pos[2];
  if (tip) memcpy(tip, pos, sizeof pos);
  return energy;
}

/* The gradient of the energy at x by the complex step, and (jac not NULL, 3 x n row-major) the tip's Jacobian. */
static void brute_gradient(const brute *e, const double *x, double *grad, double *jac)
{
  for (size_t a = 0; a < e->n; a++)
    e->xc[a] = x[a];
  for (size_t a = 0; a < e->n; a++) {
    e->xc[a] = x[a] + I * COMPLEX_STEP;
    cplx tip[3];
    grad[a] = cimag(brute_energy(e, e->xc, tip, NULL, NULL)) / COMPLEX_STEP;
    if (jac)
      for (int c = 0; c < 3; c++)
        jac[c * e->n + a] = cimag(tip[c]) / COMPLEX_STEP;
    e->xc[a] = x[a];
  }
}

static void brute_tip(const brute *e, const double *x, double tip_out[3])
{
  for (size_t a = 0; a < e->n; a++)
    e->xc[a] = x[a];
  cplx tip[3];
  brute_energy(e, e->xc, tip, NULL, NULL);
  for (int c = 0; c < 3; c++)
    tip_out[c] = creal(tip[c]);
}

/* The energy's Hessian at x (n x n, top left of h) by central differences of the exact gradient. */
static void brute_hessian(brute *e, double *x, gsl_matrix *h)
{
  const double step = 1e-5;
  for (size_t a = 0; a < e->n; a++) {
    const double keep = x[a];
    x[a] = keep + step;
    brute_gradient(e, x, e->grad_p, NULL);
    x[a] = keep - step;
    brute_gradient(e, x, e->grad_m, NULL);
    x[a] = keep;
    for (size_t b = 0; b < e->n; b++)
      gsl_matrix_set(h, b, a, (e->grad_p[b] - e->grad_m[b]) / (2.0 * step));
  }
  for (size_t a = 0; a < e->n; a++)
    for (size_t b = a + 1; b < e->n; b++) {
      const double v = 0.5 * (gsl_matrix_get(h, a, b) + gsl_matrix_get(h, b, a));
      gsl_matrix_set(h, a, b, v);
      gsl_matrix_set(h, b, a, v);
    }
}

/* Newton's method on the stationarity of the energy in e->f: free (pinned 0) in the n unknowns x, or with the tip
 * held at target (pinned 1) in x and the multiplier e->force, the Lagrangian's. Stops when a step moves no unknown
 * by more than 1e-14 rad (and the force by 1e-14 of its scale); 1 when it did within 40 iterations, 0 when not or
 * when a step exceeds 0.3 rad (the predictor was too far). *last receives the last step's size. */
static int brute_newton(brute *e, double *x, int pinned, const double target[3], double fscale, double *last)
{
  const size_t n = e->n, m = n + (pinned ? 3 : 0);
  gsl_matrix *a = gsl_matrix_calloc(m, m);
  gsl_vector *rhs = gsl_vector_alloc(m), *dz = gsl_vector_alloc(m);
  gsl_permutation *perm = gsl_permutation_alloc(m);
  double *grad = malloc(n * sizeof *grad), *jac = malloc(3 * n * sizeof *jac);
  int ok = 0;
  *last = INFINITY;
  for (int it = 0; it < 40; it++) {
    brute_gradient(e, x, grad, jac);
    gsl_matrix_set_zero(a);
    gsl_matrix_view hv = gsl_matrix_submatrix(a, 0, 0, n, n);
    brute_hessian(e, x, &hv.matrix);
    for (size_t i = 0; i < n; i++)
      gsl_vector_set(rhs, i, -grad[i]);
    if (pinned) {
      double tip[3];
      brute_tip(e, x, tip);
      /* d(grad)/dF = -J^T; the constraint's row J dx = target - tip. */
      for (int c = 0; c < 3; c++) {
        for (size_t i = 0; i < n; i++) {
          gsl_matrix_set(a, i, n + c, -jac[c * n + i]);
          gsl_matrix_set(a, n + c, i, jac[c * n + i]);
        }
        gsl_vector_set(rhs, n + c, target[c] - tip[c]);
      }
    }
    int sign;
    if (gsl_linalg_LU_decomp(a, perm, &sign) != GSL_SUCCESS || gsl_linalg_LU_solve(a, perm, rhs, dz) != GSL_SUCCESS)
      break;
    double step = 0.0, fstep = 0.0;
    for (size_t i = 0; i < n; i++) {
      x[i] += gsl_vector_get(dz, i);
      step = fmax(step, fabs(gsl_vector_get(dz, i)));
    }
    if (pinned)
      for (int c = 0; c < 3; c++) {
        e->force[c] += gsl_vector_get(dz, n + c);
        fstep = fmax(fstep, fabs(gsl_vector_get(dz, n + c)) / fscale);
      }
    *last = fmax(step, fstep);
    if (!(step <= 0.3)) break;
    if (step < 1e-14 && fstep < 1e-14) {
      ok = 1;
      break;
    }
  }
  free(grad);
  free(jac);
  gsl_permutation_free(perm);
  gsl_vector_free(rhs);
  gsl_vector_free(dz);
  gsl_matrix_free(a);
  return ok;
}

/* Follow the branch from x, an equilibrium in `from`, as the field passes linearly to `to`: steps of at most 1/16 of
 * the way, halved when Newton fails. Pinned, the tip stays at target and e->force is the multiplier. 1 on success;
 * *last is the final Newton step. */
static int brute_follow(brute *e, double *x, const linear_field *from, const linear_field *to, int pinned,
                        const double target[3], double *last)
{
  double *saved = malloc(e->n * sizeof *saved), saved_force[3];
  const double fscale = force_scale(e->rod);
  double s = 0.0, ds = 1.0 / 16.0;
  int ok = 1;
  while (s < 1.0 && ok) {
    const double next = fmin(1.0, s + ds);
    memcpy(saved, x, e->n * sizeof *x);
    memcpy(saved_force, e->force, sizeof saved_force);
    for (int i = 0; i < 3; i++)
      e->f.b[i] = (1.0 - next) * from->b[i] + next * to->b[i];
    for (int i = 0; i < 9; i++)
      e->f.g[i] = (1.0 - next) * from->g[i] + next * to->g[i];
    if (brute_newton(e, x, pinned, target, fscale, last)) {
      s = next;
      ds = fmin(2.0 * ds, 1.0 / 16.0);
    } else {
      memcpy(x, saved, e->n * sizeof *x);
      memcpy(e->force, saved_force, sizeof saved_force);
      ds *= 0.5;
      ok = ds > 1e-4;
    }
  }
  free(saved);
  return ok;
}

/* 1 when the free energy's Hessian at x is positive definite: the brute force's state is a minimum. */
static int brute_is_minimum(brute *e, double *x)
{
  gsl_matrix *h = gsl_matrix_alloc(e->n, e->n);
  brute_hessian(e, x, h);
  const int ok = gsl_linalg_cholesky_decomp1(h) == GSL_SUCCESS;
  gsl_matrix_free(h);
  return ok;
}

/* The loads the clamp's joint carries in the brute force's state x: the sum of the elements' magnetic forces
 * AM ds G^T t and the wall's, and their moment about the joint (p_0: the clamp, or a rigid shaft's end) with the
 * magnetic torques AM ds t x B. */
static void brute_clamp_loads(brute *e, const double *x, double force[3], double moment[3])
{
  const mscr_rod *rod = e->rod;
  const size_t k = rod->n_elements;
  double *rot = malloc(9 * k * sizeof *rot), *pts = malloc(3 * (k + 2) * sizeof *pts);
  for (size_t a = 0; a < e->n; a++)
    e->xc[a] = x[a];
  cplx tip[3];
  brute_energy(e, e->xc, tip, pts, rot);
  double pos[3] = {rod->offset, 0.0, 0.0};
  memcpy(force, e->force, 3 * sizeof *force);
  const double ptip[3] = {creal(tip[0]) - rod->offset, creal(tip[1]), creal(tip[2])};
  moment[0] = ptip[1] * e->force[2] - ptip[2] * e->force[1];
  moment[1] = ptip[2] * e->force[0] - ptip[0] * e->force[2];
  moment[2] = ptip[0] * e->force[1] - ptip[1] * e->force[0];
  for (size_t i = 0; i < k; i++) {
    const double l = mscr_rod_element_length(rod, i), *r = rot + 9 * i;
    const double t[3] = {r[0], r[3], r[6]};
    const double mid[3] = {pos[0] + 0.5 * l * t[0], pos[1] + 0.5 * l * t[1], pos[2] + 0.5 * l * t[2]};
    const double arm[3] = {mid[0] - rod->offset, mid[1], mid[2]};
    const double am = rod->moment[i] * rod->ds;
    double b[3], f[3];
    for (int c = 0; c < 3; c++) {
      b[c] = e->f.b[c] + e->f.g[3 * c] * mid[0] + e->f.g[3 * c + 1] * mid[1] + e->f.g[3 * c + 2] * mid[2];
      f[c] = am * (e->f.g[c] * t[0] + e->f.g[3 + c] * t[1] + e->f.g[6 + c] * t[2]);
      force[c] += f[c];
    }
    moment[0] += arm[1] * f[2] - arm[2] * f[1] + am * (t[1] * b[2] - t[2] * b[1]);
    moment[1] += arm[2] * f[0] - arm[0] * f[2] + am * (t[2] * b[0] - t[0] * b[2]);
    moment[2] += arm[0] * f[1] - arm[1] * f[0] + am * (t[0] * b[1] - t[1] * b[0]);
    for (int c = 0; c < 3; c++)
      pos[c] += l * t[c];
  }
  free(rot);
  free(pts);
}

/* The solver within 1e-8 of the length of the brute force, at every centreline point and in every rotation, and its
 * force within 1e-8 of the force scale. The brute force is exact to rounding: its gradient has no truncation error,
 * and it stops when Newton's step is below 1e-14 rad, so its points are known to about 1e-13 L (its contraction
 * factor, from the differenced Hessian, is below 1e-6). Everything else is the solver's error, whose tolerances
 * (newton_tol 1e-12 rad) meet 1e-9 L in a uniform field; 1e-8 L leaves a factor ten for the stiffer conditioning
 * that a gradient brings. */
static const double BRUTE_TOL = 1e-8;

static double brute_worst_points, brute_worst_force, brute_worst_last;

static void compare_brute(const char *name, const mscr_rod *rod, const linear_field *f1, double raise)
{
  const size_t k = rod->n_elements, np = mscr_space_centerline_points(rod);
  const double len = free_length(rod), fs = force_scale(rod);
  mscr_params p;
  mscr_params_default(&p);
  p.elements = k;
  p.scheme = rod->scheme;
  brute e;
  brute_init(&e, rod);
  double *x = calloc(e.n, sizeof *x), *pts = malloc(3 * np * sizeof *pts), *rot = malloc(9 * k * sizeof *rot);
  mscr_rod3_work *w = mscr_rod3_work_alloc(k);
  mscr_state3 *s1 = state3_for(rod), *s2 = state3_for(rod);
  char why[256] = "";
  if (!x || !pts || !rot || !w) exit(EXIT_FAILURE);

  /* Step 1: the field rises from zero. */
  const linear_field zero = {{0, 0, 0}, {0, 0, 0, 0, 0, 0, 0, 0, 0}};
  double last = INFINITY;
  const int followed = brute_follow(&e, x, &zero, f1, 0, NULL, &last);
  CHECK_MSG(followed, "%s: the brute force did not follow the branch", name);
  CHECK_MSG(brute_is_minimum(&e, x), "%s: the brute force's state is not a minimum", name);
  brute_worst_last = fmax(brute_worst_last, last);
  linear_field field1 = *f1;
  const mscr_field3 g1 = {linear_eval, &field1};
  const mscr_status st = mscr_rod3_solve(rod, &g1, NULL, NULL, &p, w, s1, why, sizeof why);
  CHECK_MSG(st == MSCR_OK, "%s: step 1 %s (%s)", name, mscr_strerror(st), why);
  if (followed && st == MSCR_OK) {
    for (size_t a = 0; a < e.n; a++)
      e.xc[a] = x[a];
    brute_energy(&e, e.xc, NULL, pts, rot);
    const double d = points_apart(s1->point, pts, np), r = rotations_apart(s1->rotation, rot, k);
    brute_worst_points = fmax(brute_worst_points, d / len);
    double cf[3], cm[3];
    brute_clamp_loads(&e, x, cf, cm);
    const double dcf = apart3(s1->clamp_force, cf), dcm = apart3(s1->clamp_moment, cm);
    if (verbose)
      fprintf(stderr,
              "brute %s step 1: tip (%.6f %.6f %.6f) mm, points %.2g L, rotations %.2g, last step %.2g; "
              "clamp force %.4g N off by %.2g, moment %.4g N m off by %.2g\n",
              name, 1e3 * pts[3 * (np - 1)], 1e3 * pts[3 * (np - 1) + 1], 1e3 * pts[3 * (np - 1) + 2], d / len, r, last,
              norm3(cf), dcf, norm3(cm), dcm);
    CHECK_MSG(d <= BRUTE_TOL * len && r <= BRUTE_TOL,
              "%s: step 1 points %.3g L, rotations %.3g from the brute force's minimum", name, d / len, r);
    CHECK_MSG(dcf <= BRUTE_TOL * fs, "%s: clamp force (%g %g %g), the loads' (%g %g %g) N", name, s1->clamp_force[0],
              s1->clamp_force[1], s1->clamp_force[2], cf[0], cf[1], cf[2]);
    CHECK_MSG(dcm <= BRUTE_TOL * fs * len, "%s: clamp moment (%g %g %g), the loads' (%g %g %g) N m", name,
              s1->clamp_moment[0], s1->clamp_moment[1], s1->clamp_moment[2], cm[0], cm[1], cm[2]);
    CHECK_MSG(s1->stable == 1, "%s: a minimum's verdict is %d", name, s1->stable);
  }

  /* Step 2: the tip held, the field (and its gradient) raised by `raise`. */
  if (followed && st == MSCR_OK && raise > 1.0) {
    double target[3];
    brute_tip(&e, x, target);
    const linear_field f2 = linear_scaled(f1, raise);
    const int pinned = brute_follow(&e, x, f1, &f2, 1, target, &last);
    CHECK_MSG(pinned, "%s: the brute force did not follow the pinned branch", name);
    brute_worst_last = fmax(brute_worst_last, last);
    linear_field field2 = f2;
    const mscr_field3 g2 = {linear_eval, &field2};
    const mscr_status st2 = mscr_rod3_contact(rod, &g2, s1, &g1, &p, w, s2, why, sizeof why);
    CHECK_MSG(st2 == MSCR_OK, "%s: step 2 %s (%s)", name, mscr_strerror(st2), why);
    if (pinned && st2 == MSCR_OK) {
      for (size_t a = 0; a < e.n; a++)
        e.xc[a] = x[a];
      brute_energy(&e, e.xc, NULL, pts, rot);
      const double d = points_apart(s2->point, pts, np), r = rotations_apart(s2->rotation, rot, k);
      const double df = apart3(s2->force, e.force), fsc = fs + norm3(e.force);
      brute_worst_points = fmax(brute_worst_points, d / len);
      brute_worst_force = fmax(brute_worst_force, df / fsc);
      double cf[3], cm[3];
      brute_clamp_loads(&e, x, cf, cm);
      const double dcf = apart3(s2->clamp_force, cf), dcm = apart3(s2->clamp_moment, cm);
      if (verbose)
        fprintf(stderr,
                "brute %s step 2 x%g: force (%.6g %.6g %.6g) N off by %.2g, points %.2g L, rotations %.2g, "
                "last step %.2g, clamp force off by %.2g, moment by %.2g\n",
                name, raise, e.force[0], e.force[1], e.force[2], df / fsc, d / len, r, last, dcf, dcm);
      CHECK_MSG(d <= BRUTE_TOL * len && r <= BRUTE_TOL && df <= BRUTE_TOL * fsc,
                "%s: step 2 points %.3g L, rotations %.3g, force (%g %g %g) against the brute force's (%g %g %g) N",
                name, d / len, r, s2->force[0], s2->force[1], s2->force[2], e.force[0], e.force[1], e.force[2]);
      CHECK_MSG(dcf <= BRUTE_TOL * fsc, "%s: pinned clamp force (%g %g %g), the loads' (%g %g %g) N", name,
                s2->clamp_force[0], s2->clamp_force[1], s2->clamp_force[2], cf[0], cf[1], cf[2]);
      CHECK_MSG(dcm <= BRUTE_TOL * fsc * len, "%s: pinned clamp moment (%g %g %g), the loads' (%g %g %g) N m", name,
                s2->clamp_moment[0], s2->clamp_moment[1], s2->clamp_moment[2], cm[0], cm[1], cm[2]);
    }
  }
  mscr_state3_free(s1);
  mscr_state3_free(s2);
  mscr_rod3_work_free(w);
  free(x);
  free(pts);
  free(rot);
  brute_free(&e);
}

/* A symmetric traceless gradient whose largest entry is `size` [T/m]. */
static void gradient_of(const double shape[6], double size, double g[9])
{
  /* shape: gxx, gxy, gxz, gyy, gyz; gzz = -gxx - gyy. */
  const double full[9] = {
      shape[0], shape[1], shape[2], shape[1], shape[3], shape[4], shape[2], shape[4], -shape[0] - shape[3]};
  double largest = 0.0;
  for (int i = 0; i < 9; i++)
    largest = fmax(largest, fabs(full[i]));
  for (int i = 0; i < 9; i++)
    g[i] = size * full[i] / largest;
}

static void test_gradient_field(void)
{
  /* Two fields of a real system's size: 20 mT at the clamp, gradients of 0.3 T/m (9 mT over the rod's 30 mm). */
  linear_field fa, fb;
  mscr_space_field_vector(0.02, 100.0 * DEG, 35.0 * DEG, fa.b);
  gradient_of((const double[6]){0.5, 0.3, -0.2, -0.8, 0.4, 0.0}, 0.3, fa.g);
  mscr_space_field_vector(0.02, -130.0 * DEG, -70.0 * DEG, fb.b);
  gradient_of((const double[6]){-0.4, -0.6, 0.5, 0.1, -0.3, 0.0}, 0.3, fb.g);
  const mscr_scheme schemes[] = {MSCR_SCHEME_PAPER, MSCR_SCHEME_SECOND_ORDER};
  for (size_t sc = 0; sc < 2; sc++) {
    mscr_params p;
    char name[128];
    /* K = 10 throughout: the brute force's Hessian costs (3K)^2 energies, and the comparison means as much at K = 10
     * as at 20 (the design's ten voxels, its rigid magnets and voxel jumps, are all there). */
    mscr_rod *optimum = rod_of(OPTIMUM, 10, schemes[sc], &p);
    snprintf(name, sizeof name, "default design K 10, %s", mscr_scheme_name(schemes[sc]));
    compare_brute(name, optimum, &fa, 1.5);
    mscr_rod *uniform = rod_of(UNIFORM, 10, schemes[sc], &p);
    snprintf(name, sizeof name, "uniform rod K 10, %s", mscr_scheme_name(schemes[sc]));
    compare_brute(name, uniform, &fb, 1.5);
    mscr_rod *plain = rod_of(OPTIMUM, 10, schemes[sc], &p);
    mscr_rod *soft = advanced(plain, 0, 0.006), *rigid = advanced(plain, 1, 0.005);
    snprintf(name, sizeof name, "default design K 10 on a soft shaft 6 mm, %s", mscr_scheme_name(schemes[sc]));
    compare_brute(name, soft, &fb, 1.5);
    snprintf(name, sizeof name, "default design K 10 on a rigid shaft 5 mm, %s", mscr_scheme_name(schemes[sc]));
    compare_brute(name, rigid, &fa, 1.5);
    mscr_rod_free(optimum);
    mscr_rod_free(uniform);
    mscr_rod_free(plain);
    mscr_rod_free(soft);
    mscr_rod_free(rigid);
  }
  CHECK_MSG(brute_worst_last < 1e-14, "the brute force's last Newton step %.3g", brute_worst_last);
  printf("test_rod3: gradient field, brute force of the discrete energy: points within %.2g L, force within %.2g "
         "(its own last step %.2g rad)\n",
         brute_worst_points, brute_worst_force, brute_worst_last);
}

/* ---- 3. convergence in the three-coil system's field ----------------------------------------------------------- */

static void test_convergence(void)
{
  mscr_system *sys = three_coils();
  mscr_field3_system fs;
  const double clamp[3] = {-0.012, 0.004, -0.003}, rpy[3] = {0.3, -0.2, 0.25};
  double b[3];
  mscr_space_field_vector(0.02, 110.0 * DEG, 40.0 * DEG, b);
  coil_field(&fs, sys, clamp, rpy, b);
  const mscr_field3 f = {mscr_field3_system_eval, &fs};
  const double *designs[2] = {OPTIMUM, UNIFORM};
  const char *names[2] = {"default design", "uniform rod"};
  const mscr_scheme schemes[2] = {MSCR_SCHEME_PAPER, MSCR_SCHEME_SECOND_ORDER};
  for (size_t d = 0; d < 2; d++) {
    double limits[2][3] = {{NAN, NAN, NAN}, {NAN, NAN, NAN}}, paper_error_320 = NAN;
    for (size_t sc = 0; sc < 2; sc++) {
      double tip[5][3];
      int ok = 1;
      for (size_t j = 0; j < 5; j++) {
        const size_t k = (size_t)20 << j;
        mscr_params p;
        mscr_rod *rod = rod_of(designs[d], k, schemes[sc], &p);
        p.check_out_of_plane = 0;
        mscr_rod3_work *w = mscr_rod3_work_alloc(k);
        mscr_state3 *s = state3_for(rod);
        char why[256] = "";
        const mscr_status st = mscr_rod3_solve(rod, &f, NULL, NULL, &p, w, s, why, sizeof why);
        CHECK_MSG(st == MSCR_OK, "%s, %s, K %zu: %s (%s)", names[d], mscr_scheme_name(schemes[sc]), k,
                  mscr_strerror(st), why);
        ok &= st == MSCR_OK;
        memcpy(tip[j], s->tip, sizeof tip[j]);
        mscr_state3_free(s);
        mscr_rod3_work_free(w);
        mscr_rod_free(rod);
      }
      if (!ok) continue;
      /* Richardson's extrapolation from K = 160 and 320, the error being c / K^q (q = 2 or 1): X* = X_320 +
       * (X_320 - X_160) / (2^q - 1). */
      const int second = schemes[sc] == MSCR_SCHEME_SECOND_ORDER;
      const double divisor = second ? 3.0 : 1.0, want = second ? 4.0 : 2.0;
      for (int c = 0; c < 3; c++)
        limits[sc][c] = tip[4][c] + (tip[4][c] - tip[3][c]) / divisor;
      double err[5];
      for (size_t j = 0; j < 5; j++)
        err[j] = apart3(tip[j], limits[sc]);
      if (!second) paper_error_320 = err[4];
      if (verbose)
        fprintf(stderr, "convergence %s, %s: tip errors %.3g %.3g %.3g %.3g %.3g um, limit (%.6f %.6f %.6f) mm\n",
                names[d], mscr_scheme_name(schemes[sc]), 1e6 * err[0], 1e6 * err[1], 1e6 * err[2], 1e6 * err[3],
                1e6 * err[4], 1e3 * limits[sc][0], 1e3 * limits[sc][1], 1e3 * limits[sc][2]);
      /* The paper's from K = 40 on, as in the plane (test_scheme.c). */
      for (size_t j = second ? 0 : 1; j < 3; j++)
        CHECK_MSG(fabs(err[j] / err[j + 1] / want - 1.0) < 0.1,
                  "%s, %s: tip error %.4g um at K %d, %.4g um at K %d: ratio %.3f, want %g", names[d],
                  mscr_scheme_name(schemes[sc]), 1e6 * err[j], 20 << j, 1e6 * err[j + 1], 40 << j, err[j] / err[j + 1],
                  want);
      printf("test_rod3: three coils, %s, %s: tip error ratios %.3f %.3f %.3f per halving of 1/K\n", names[d],
             mscr_scheme_name(schemes[sc]), err[0] / err[1], err[1] / err[2], err[2] / err[3]);
    }
    /* Both schemes tend to one rod. The paper's extrapolation keeps the next term of X = X* + a / K + b / K^2,
     * -2 b / 320^2, against its error a / 320 at K = 320: the limits agree to a tenth of that error unless b exceeds
     * 16 a. */
    const double gap = apart3(limits[0], limits[1]);
    CHECK_MSG(gap < 0.1 * paper_error_320,
              "%s: the schemes' limits are %.3g um apart, the paper's error at K 320 "
              "%.3g um",
              names[d], 1e6 * gap, 1e6 * paper_error_320);
    if (verbose) fprintf(stderr, "  %s: the schemes' limits %.3g um apart\n", names[d], 1e6 * gap);
  }
  mscr_system_free(sys);
}

/* ---- 4. bad input ---------------------------------------------------------------------------------------------- */

/* A uniform field b that is undefined above the height y_max [m]: the callback says so (mode 0), or returns a NaN
 * field (1), a NaN gradient (2) or an infinite field (3) there, claiming success. */
typedef struct {
  double b[3], y_max;
  int mode;
} partial_field;

static int partial_eval(void *context, const double p[3], double b[3], double g[9])
{
  const partial_field *f = context;
  memcpy(b, f->b, 3 * sizeof *b);
  memset(g, 0, 9 * sizeof *g);
  if (p[1] <= f->y_max) return 0;
  switch (f->mode) {
  case 0:
    return 1;
  case 1:
    b[1] = NAN;
    return 0;
  case 2:
    g[4] = NAN;
    return 0;
  default:
    b[0] = INFINITY;
    return 0;
  }
}

static void test_bad_input(void)
{
  const size_t k = 50;
  mscr_params p;
  mscr_rod *rod = rod_of(OPTIMUM, k, MSCR_SCHEME_SECOND_ORDER, &p);
  const double len = free_length(rod), b_strength = 0.04, psi = 90.0 * DEG;
  mscr_rod3_work *w = mscr_rod3_work_alloc(k);
  mscr_state3 *out = state3_for(rod), *good = state3_for(rod), *pinned = state3_for(rod);
  mscr_scratch *ws = mscr_scratch_alloc(k);
  mscr_state *planar = mscr_state_alloc(k);
  double *xyz = malloc(3 * (k + 1) * sizeof *xyz);
  char why[256];
  if (!w || !ws || !planar || !xyz) exit(EXIT_FAILURE);
  mscr_field3_uniform u;
  mscr_space_field_vector(b_strength, psi, 0.0, u.b);
  const mscr_field3 fu = {mscr_field3_uniform_eval, &u};
  CHECK_STATUS(mscr_rod3_solve(rod, &fu, NULL, NULL, &p, w, good, why, sizeof why), MSCR_OK);
  CHECK_STATUS(mscr_shape_solve(rod, b_strength, psi, &p, ws, planar), MSCR_OK);
  const double tip_height = planar->tip_y;

  /* Undefined from a height the rising field lifts the rod to (a third of the final tip's): the ramp stops there,
   * and out is the equilibrium of the field's fraction out->scale, below 1: the planar state of that field. */
  for (int mode = 0; mode < 4; mode++) {
    partial_field pf = {{u.b[0], u.b[1], u.b[2]}, tip_height / 3.0, mode};
    const mscr_field3 f = {partial_eval, &pf};
    why[0] = '\0';
    /* out holds an answer beforehand (scale 1), which must not survive as one. */
    CHECK_STATUS(mscr_state3_copy(out, good), MSCR_OK);
    CHECK_STATUS(mscr_rod3_solve(rod, &f, NULL, NULL, &p, w, out, why, sizeof why), MSCR_EFIELD);
    CHECK_MSG(why[0] != '\0', "mode %d: no sentence", mode);
    if (verbose) fprintf(stderr, "bad field, mode %d: scale %g: %s\n", mode, out->scale, why);
    CHECK_MSG(out->scale > 0.0 && out->scale < 1.0, "mode %d: scale %g", mode, out->scale);
    if (out->scale > 0.0 && out->scale < 1.0 &&
        mscr_shape_solve(rod, b_strength * out->scale, psi, &p, ws, planar) == MSCR_OK) {
      mscr_space_centerline(rod, planar, 0.0, xyz);
      const double d = points_apart(out->point, xyz, k + 1);
      CHECK_MSG(d <= UNIFORM_TOL * len, "mode %d: the last equilibrium is %.3g L from that of %g of the field", mode,
                d / len, out->scale);
    }
    /* The same field from a state (the field is undefined at its tip from the start), and pinned. */
    why[0] = '\0';
    CHECK_STATUS(mscr_state3_copy(out, good), MSCR_OK);
    CHECK_STATUS(mscr_rod3_solve(rod, &f, good, &fu, &p, w, out, why, sizeof why), MSCR_EFIELD);
    CHECK_MSG(why[0] != '\0' && out->scale < 1.0, "mode %d, from a state: scale %g", mode, out->scale);
    why[0] = '\0';
    CHECK_STATUS(mscr_state3_copy(out, good), MSCR_OK);
    CHECK_STATUS(mscr_rod3_contact(rod, &f, good, &fu, &p, w, out, why, sizeof why), MSCR_EFIELD);
    CHECK_MSG(why[0] != '\0' && out->scale < 1.0, "mode %d, pinned: scale %g", mode, out->scale);
  }
  /* Undefined everywhere: not a step can be taken. */
  partial_field nowhere = {{u.b[0], u.b[1], u.b[2]}, -1.0, 0};
  const mscr_field3 fn = {partial_eval, &nowhere};
  why[0] = '\0';
  CHECK_STATUS(mscr_state3_copy(out, good), MSCR_OK);
  CHECK_STATUS(mscr_rod3_solve(rod, &fn, NULL, NULL, &p, w, out, why, sizeof why), MSCR_EFIELD);
  CHECK_MSG(why[0] != '\0' && out->scale == 0.0, "undefined everywhere: scale %g", out->scale);
  CHECK_MSG(fabs(out->tip[0] - len) <= 1e-15 && out->tip[1] == 0.0 && out->tip[2] == 0.0,
            "undefined everywhere: the tip (%g %g %g) is not the straight rod's", out->tip[0], out->tip[1],
            out->tip[2]);

  /* Wrong sizes: of out, of from, of the work; a pinned from for step 1. */
  mscr_state3 *longer = mscr_state3_alloc(k + 1, k + 2), *more_points = mscr_state3_alloc(k, k + 2);
  mscr_rod3_work *small = mscr_rod3_work_alloc(k - 1);
  if (!longer || !more_points || !small) exit(EXIT_FAILURE);
  why[0] = '\0';
  CHECK_STATUS(mscr_rod3_solve(rod, &fu, NULL, NULL, &p, w, longer, why, sizeof why), MSCR_EINVAL);
  CHECK(why[0] != '\0');
  why[0] = '\0';
  CHECK_STATUS(mscr_rod3_solve(rod, &fu, NULL, NULL, &p, w, more_points, why, sizeof why), MSCR_EINVAL);
  CHECK(why[0] != '\0');
  why[0] = '\0';
  CHECK_STATUS(mscr_rod3_solve(rod, &fu, longer, &fu, &p, w, out, why, sizeof why), MSCR_EINVAL);
  CHECK(why[0] != '\0');
  why[0] = '\0';
  CHECK_STATUS(mscr_rod3_solve(rod, &fu, NULL, NULL, &p, small, out, why, sizeof why), MSCR_EINVAL);
  CHECK(why[0] != '\0');
  why[0] = '\0';
  CHECK_STATUS(mscr_rod3_contact(rod, &fu, good, &fu, &p, small, out, why, sizeof why), MSCR_EINVAL);
  CHECK(why[0] != '\0');
  why[0] = '\0';
  CHECK_STATUS(mscr_rod3_contact(rod, &fu, good, &fu, &p, w, longer, why, sizeof why), MSCR_EINVAL);
  CHECK(why[0] != '\0');
  mscr_field3_uniform u2 = u;
  for (int i = 0; i < 3; i++)
    u2.b[i] *= 1.2;
  const mscr_field3 fu2 = {mscr_field3_uniform_eval, &u2};
  CHECK_STATUS(mscr_rod3_contact(rod, &fu2, good, &fu, &p, w, pinned, why, sizeof why), MSCR_OK);
  why[0] = '\0';
  CHECK_STATUS(mscr_rod3_solve(rod, &fu, pinned, &fu2, &p, w, out, why, sizeof why), MSCR_EINVAL);
  CHECK(why[0] != '\0');
  mscr_state3_free(longer);
  mscr_state3_free(more_points);
  mscr_rod3_work_free(small);

  free(xyz);
  mscr_state_free(planar);
  mscr_scratch_free(ws);
  mscr_state3_free(out);
  mscr_state3_free(good);
  mscr_state3_free(pinned);
  mscr_rod3_work_free(w);
  mscr_rod_free(rod);
}

/* ---- 5. warm starts -------------------------------------------------------------------------------------------- */

static void test_warm_start(void)
{
  mscr_system *sys = three_coils();
  const double clamp[3] = {-0.015, -0.002, 0.004}, rpy[3] = {-0.2, 0.15, -0.3};
  const size_t k = 50;
  const mscr_scheme schemes[2] = {MSCR_SCHEME_PAPER, MSCR_SCHEME_SECOND_ORDER};
  double worst = 0.0;
  for (size_t sc = 0; sc < 2; sc++) {
    mscr_params p;
    mscr_rod *rod = rod_of(OPTIMUM, k, schemes[sc], &p);
    const double len = free_length(rod);
    mscr_rod3_work *w = mscr_rod3_work_alloc(k);
    mscr_state3 *s1 = state3_for(rod), *warm = state3_for(rod), *cold = state3_for(rod), *inplace = state3_for(rod);
    char why[256] = "";
    /* From 20 mT at 100 deg: the currents 1 % higher; the field turned by 3 deg; by 20 deg and 10 % stronger. */
    mscr_field3_system f1, f2;
    double b1[3];
    mscr_space_field_vector(0.02, 100.0 * DEG, 20.0 * DEG, b1);
    coil_field(&f1, sys, clamp, rpy, b1);
    const mscr_field3 g1 = {mscr_field3_system_eval, &f1};
    CHECK_STATUS(mscr_rod3_solve(rod, &g1, NULL, NULL, &p, w, s1, why, sizeof why), MSCR_OK);
    for (int variant = 0; variant < 3; variant++) {
      if (variant == 0) {
        f2 = f1;
        for (int c = 0; c < 3; c++)
          f2.currents[c] *= 1.01;
      } else {
        double b2[3];
        mscr_space_field_vector(variant == 1 ? 0.02 : 0.022, (variant == 1 ? 103.0 : 120.0) * DEG, 20.0 * DEG, b2);
        coil_field(&f2, sys, clamp, rpy, b2);
      }
      const mscr_field3 g2 = {mscr_field3_system_eval, &f2};
      CHECK_STATUS(mscr_rod3_solve(rod, &g2, s1, &g1, &p, w, warm, why, sizeof why), MSCR_OK);
      CHECK_STATUS(mscr_rod3_solve(rod, &g2, NULL, NULL, &p, w, cold, why, sizeof why), MSCR_OK);
      CHECK_STATUS(mscr_state3_copy(inplace, s1), MSCR_OK);
      CHECK_STATUS(mscr_rod3_solve(rod, &g2, inplace, &g1, &p, w, inplace, why, sizeof why), MSCR_OK);
      const double d = points_apart(warm->point, cold->point, k + 1);
      const double r = rotations_apart(warm->rotation, cold->rotation, k);
      const double di = points_apart(inplace->point, cold->point, k + 1);
      worst = fmax(worst, fmax(d, di) / len);
      if (verbose)
        fprintf(stderr,
                "warm start %s, variant %d: points %.2g L, rotations %.2g, in place %.2g L; %u against %u "
                "iterations\n",
                mscr_scheme_name(schemes[sc]), variant, d / len, r, di / len, warm->iterations, cold->iterations);
      CHECK_MSG(d <= UNIFORM_TOL * len && r <= UNIFORM_TOL && di <= UNIFORM_TOL * len,
                "%s, variant %d: warm start %.3g L (rotations %.3g, in place %.3g L) from the solve from zero",
                mscr_scheme_name(schemes[sc]), variant, d / len, r, di / len);
      CHECK(warm->scale == 1.0 && warm->stable == cold->stable);
    }
    /* Pinned: straight to 1.4 times the currents, or through 1.2 times. */
    mscr_field3_system f3 = f1, f4 = f1;
    for (int c = 0; c < 3; c++) {
      f3.currents[c] *= 1.2;
      f4.currents[c] *= 1.4;
    }
    const mscr_field3 g3 = {mscr_field3_system_eval, &f3}, g4 = {mscr_field3_system_eval, &f4};
    CHECK_STATUS(mscr_rod3_contact(rod, &g4, s1, &g1, &p, w, cold, why, sizeof why), MSCR_OK);
    CHECK_STATUS(mscr_rod3_contact(rod, &g3, s1, &g1, &p, w, warm, why, sizeof why), MSCR_OK);
    CHECK_STATUS(mscr_rod3_contact(rod, &g4, warm, &g3, &p, w, warm, why, sizeof why), MSCR_OK);
    const double d = points_apart(warm->point, cold->point, k + 1);
    const double df = apart3(warm->force, cold->force), fsc = force_scale(rod) + norm3(cold->force);
    if (verbose)
      fprintf(stderr, "warm start pinned %s: points %.2g L, force %.2g\n", mscr_scheme_name(schemes[sc]), d / len,
              df / fsc);
    CHECK_MSG(d <= UNIFORM_TOL * len && df <= UNIFORM_TOL * fsc && apart3(cold->tip, s1->tip) <= UNIFORM_TOL * len,
              "%s: pinned through 1.2 times the currents %.3g L, force %.3g from straight to 1.4 times",
              mscr_scheme_name(schemes[sc]), d / len, df / fsc);
    worst = fmax(worst, d / len);
    mscr_state3_free(s1);
    mscr_state3_free(warm);
    mscr_state3_free(cold);
    mscr_state3_free(inplace);
    mscr_rod3_work_free(w);
    mscr_rod_free(rod);
  }
  printf("test_rod3: warm starts within %.2g L of the solves from zero\n", worst);
  mscr_system_free(sys);
}

int main(void)
{
  gsl_set_error_handler_off();
  verbose = getenv("MSCR_TEST_VERBOSE") != NULL;
  test_uniform_field();
  test_gradient_field();
  test_convergence();
  test_bad_input();
  test_warm_start();
  return mscr_test_report("test_rod3");
}
