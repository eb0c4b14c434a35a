/* Step 1 and step 2 of a uniform rod against the closed forms of the paper's appendices, the buckling field, the zero
 * field and the convergence of the finite-difference scheme. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <string.h>

#include "mscr/mscr_contact.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_shape.h"
#include "mscr_test.h"

/* The continuum solution of step 1 (Appendix A): A M B L^2 / EI = Phi(psi, theta_L)^2 / 2 with
 * Phi = int_0^theta_L dtheta / sqrt(cos(psi - theta_L) - cos(psi - theta)). The substitution theta = theta_L - u^2
 * removes the endpoint singularity: Phi = int_0^sqrt(theta_L) 2u du / sqrt(cos(a) - cos(a + u^2)), a = psi - theta_L.
 * The tip position (A.12) has the same kernel times cos(theta), sin(theta). */
typedef struct {
  double psi, tip_angle;
  int which; /* 0: Phi, 1: x integrand, 2: y integrand */
} phi_args;

static double phi_integrand(double u, void *params)
{
  const phi_args *a = params;
  const double alpha = a->psi - a->tip_angle;
  const double theta = a->tip_angle - u * u;
  const double d = cos(alpha) - cos(alpha + u * u);
  const double kernel = u == 0.0 ? 2.0 / sqrt(sin(alpha)) : 2.0 * u / sqrt(d);
  return a->which == 0 ? kernel : (a->which == 1 ? cos(theta) : sin(theta)) * kernel;
}

static double phi_integral(double psi, double tip_angle, int which)
{
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
  phi_args a = {psi, tip_angle, which};
  gsl_function f = {phi_integrand, &a};
  double result = NAN, err;
  gsl_integration_qag(&f, 0.0, sqrt(tip_angle), 1e-14, 1e-12, 1000, GSL_INTEG_GAUSS61, w, &result, &err);
  gsl_integration_workspace_free(w);
  return result;
}

/* The continuum tip angle for load Q L^2 = A M B L^2 / EI: the root of Phi^2 / 2 = Q L^2 on (0, psi). */
static double continuum_tip_angle(double psi, double load)
{
  double lo = 1e-9, hi = psi - 1e-12;
  for (int i = 0; i < 200; i++) {
    const double mid = 0.5 * (lo + hi);
    const double ph = phi_integral(psi, mid, 0);
    if (0.5 * ph * ph < load)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

typedef struct {
  mscr_material m;
  mscr_params p;
  mscr_rod *rod;
  mscr_scratch *w;
  mscr_state *s1, *s2;
} fixture;

/* The scheme of the rods the tests build, and its order: the error of every answer falls as (1/K)^order. */
static mscr_scheme scheme_under_test = MSCR_SCHEME_PAPER;

static double order_of(mscr_scheme scheme) { return scheme == MSCR_SCHEME_PAPER ? 1.0 : 2.0; }

/* 1 when an error ratio from K to 2K is that of the scheme's order, 2^order, within the fraction tol of it. */
static int ratio_of_order(double ratio, double tol)
{
  const double want = pow(2.0, order_of(scheme_under_test));
  return ratio > want * (1.0 - tol) && ratio < want * (1.0 + tol);
}

static void fixture_open(fixture *f, const double *phi, size_t n_voxels, size_t k)
{
  mscr_material_default(&f->m);
  mscr_params_default(&f->p);
  f->p.elements = k;
  f->p.scheme = scheme_under_test;
  char why[256];
  if (mscr_rod_from_design(&f->m, phi, n_voxels, &f->p, &f->rod, why, sizeof why) != MSCR_OK) {
    fprintf(stderr, "rod: %s\n", why);
    exit(EXIT_FAILURE);
  }
  f->w = mscr_scratch_alloc(k);
  f->s1 = mscr_state_alloc(k);
  f->s2 = mscr_state_alloc(k);
}

static void fixture_close(fixture *f)
{
  mscr_rod_free(f->rod);
  mscr_scratch_free(f->w);
  mscr_state_free(f->s1);
  mscr_state_free(f->s2);
}

static const double UNIFORM[10] = {0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2};

static double load_of(const fixture *f, double phi, double field)
{
  const double am = mscr_material_cross_section(&f->m) * mscr_material_magnetization(&f->m, phi);
  const double ei = mscr_material_bending_stiffness(&f->m, mscr_material_shear_modulus(&f->m, phi));
  return am * field * f->m.length * f->m.length / ei;
}

/* The tip angle of the finite-difference rod converges to the continuum one at the scheme's order in 1/K: halving the
 * element length halves the paper's error and quarters the second order's, for bending toward either side of the rod
 * and at psi = pi past buckling. */
static void test_uniform_convergence(void)
{
  const double cases[][2] = {{60.0, 0.03}, {120.0, 0.05}, {150.0, 0.02}, {180.0, 0.05}, {-90.0, 0.07}};
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    const double psi = cases[c][0] * DEG, field = cases[c][1];
    double err[4], err_x[4], err_y[4];
    double exact = 0.0, x_exact = 0.0, y_exact = 0.0;
    for (int j = 0; j < 4; j++) {
      fixture f;
      fixture_open(&f, UNIFORM, 10, (size_t)100 << j);
      CHECK_STATUS(mscr_shape_solve(f.rod, field, psi, &f.p, f.w, f.s1), MSCR_OK);
      CHECK(f.s1->stable);
      if (j == 0) {
        /* Mirror image for a field below the axis. */
        const double sign = psi < 0.0 ? -1.0 : 1.0, psi_up = fabs(psi);
        const double load = load_of(&f, 0.2, field);
        exact = sign * continuum_tip_angle(psi_up, load);
        const double scale = f.m.length / sqrt(2.0 * load);
        x_exact = scale * phi_integral(psi_up, fabs(exact), 1);
        y_exact = sign * scale * phi_integral(psi_up, fabs(exact), 2);
        /* The closed form itself: Phi^2 / 2 at the continuum angle is the load. */
        CHECK_NEAR(0.5 * pow(phi_integral(psi_up, fabs(exact), 0), 2), load, 1e-9 * load);
      }
      err[j] = f.s1->tip_angle - exact;
      err_x[j] = f.s1->tip_x - x_exact;
      err_y[j] = f.s1->tip_y - y_exact;
      fixture_close(&f);
    }
    /* Each halving of the element length divides the error of the tip angle and of the tip position by 2^order. */
    for (int j = 0; j < 3; j++) {
      const double ratio = err[j] / err[j + 1];
      const double rx = err_x[j] / err_x[j + 1], ry = err_y[j] / err_y[j + 1];
      CHECK_MSG(ratio_of_order(ratio, 0.05), "%s, psi %g deg, K %d: tip angle error ratio %g",
                mscr_scheme_name(scheme_under_test), cases[c][0], 100 << j, ratio);
      CHECK_MSG(ratio_of_order(rx, 0.1) && ratio_of_order(ry, 0.1), "%s, psi %g deg, K %d: tip error ratios %g, %g",
                mscr_scheme_name(scheme_under_test), cases[c][0], 100 << j, rx, ry);
    }
    /* At K = 800: the paper's error is below 2e-3 rad and 0.1 mm, the second order's below 1e-6 rad and 0.1 um. */
    const int paper = scheme_under_test == MSCR_SCHEME_PAPER;
    CHECK(fabs(err[3]) < (paper ? 2e-3 : 1e-6));
    CHECK(hypot(err_x[3], err_y[3]) < (paper ? 1e-4 : 1e-7));
  }
}

/* The field at which the rod at psi = pi leaves the straight state, by bisection on the tip angle, to 1e-11 of it:
 * far finer than the discretisation's error, and short of the last 1e-13, where the bent state's stability is
 * rounding and the solver may refuse it (MSCR_EMAXITER; seen for the second-order scheme at K = 100). */
static double buckling_onset(fixture *f, double lo, double hi)
{
  while (hi - lo > 1e-11 * hi) {
    const double mid = 0.5 * (lo + hi);
    if (mscr_shape_solve(f->rod, mid, M_PI, &f->p, f->w, f->s1) != MSCR_OK) return NAN;
    if (f->s1->tip_angle > 0.0)
      hi = mid;
    else
      lo = mid;
  }
  return 0.5 * (lo + hi);
}

/* At psi = pi a uniform rod stays straight until A M B L^2 / EI = pi^2 / 4 (Euler's load of a clamped-free column),
 * then bends to theta > 0. The discrete rod buckles within O((1/K)^order) of that field. */
static void test_buckling(void)
{
  double rel[3];
  for (size_t j = 0; j < 3; j++) {
    const size_t k = (size_t)100 << j;
    fixture f;
    fixture_open(&f, UNIFORM, 10, k);
    const double bc = M_PI * M_PI / 4.0 / load_of(&f, 0.2, 1.0);
    const double onset = buckling_onset(&f, 0.5 * bc, 1.5 * bc);
    rel[j] = (onset - bc) / bc;
    CHECK(fabs(rel[j]) < 2.0 / pow((double)k, order_of(scheme_under_test)));
    /* Below the onset the rod is straight and stable, above it bent upward and stable. */
    CHECK_STATUS(mscr_shape_solve(f.rod, onset * (1.0 - 1e-6), M_PI, &f.p, f.w, f.s1), MSCR_OK);
    CHECK(f.s1->tip_angle == 0.0 && f.s1->stable);
    CHECK_STATUS(mscr_shape_solve(f.rod, onset * (1.0 + 1e-4), M_PI, &f.p, f.w, f.s1), MSCR_OK);
    CHECK(f.s1->tip_angle > 0.0 && f.s1->stable);
    /* Past the onset the tip angle follows the pitchfork's square root: four times the excess field, twice the
     * angle. */
    CHECK_STATUS(mscr_shape_solve(f.rod, onset * (1.0 + 4e-4), M_PI, &f.p, f.w, f.s2), MSCR_OK);
    const double ratio = f.s2->tip_angle / f.s1->tip_angle;
    CHECK(ratio > 1.95 && ratio < 2.05);
    /* The limit psi -> pi from below is the same state. */
    CHECK_STATUS(mscr_shape_solve(f.rod, bc * 1.3, M_PI, &f.p, f.w, f.s1), MSCR_OK);
    CHECK_STATUS(mscr_shape_solve(f.rod, bc * 1.3, M_PI - 1e-7, &f.p, f.w, f.s2), MSCR_OK);
    CHECK_NEAR(f.s1->tip_angle, f.s2->tip_angle, 1e-5);
    /* ... and psi = -pi is the same field. */
    CHECK_STATUS(mscr_shape_solve(f.rod, bc * 1.3, -M_PI, &f.p, f.w, f.s2), MSCR_OK);
    CHECK_NEAR(f.s1->tip_angle, f.s2->tip_angle, 1e-12);
    fixture_close(&f);
  }
  /* The scheme's order in 1/K. */
  CHECK_MSG(ratio_of_order(rel[0] / rel[1], 0.05) && ratio_of_order(rel[1] / rel[2], 0.05),
            "%s: buckling field error ratios %g, %g", mscr_scheme_name(scheme_under_test), rel[0] / rel[1],
            rel[1] / rel[2]);
}

/* The small-deflection shape of a uniform rod in a field across it (psi = 90 deg): EI theta'' = -A M B gives
 * theta(s) = q (L s - s^2 / 2), q = A M B / EI, the tip angle q L^2 / 2 and the tip's height q L^3 / 3. At 1 uT the
 * nonlinear terms are (q L^2)^2 ~ 1e-8 of these and far below the discretisation's error at the K used. The
 * element angles are the shape's at the elements' midpoints in the second-order scheme (their ends in the paper's):
 * the largest error over the rod falls at the scheme's order, as do those of the tip. One voxel, so that K = 25. */
static void test_small_deflection(void)
{
  const double phi[1] = {0.2}, field = 1e-6;
  const size_t ks[] = {25, 50, 100, 200};
  const size_t nk = sizeof ks / sizeof ks[0];
  double err_shape[4], err_angle[4], err_y[4];
  for (size_t j = 0; j < nk; j++) {
    fixture f;
    fixture_open(&f, phi, 1, ks[j]);
    CHECK_STATUS(mscr_shape_solve(f.rod, field, 0.5 * M_PI, &f.p, f.w, f.s1), MSCR_OK);
    const double l = f.m.length, q = load_of(&f, 0.2, field) / (l * l), ds = f.rod->ds;
    const double at = scheme_under_test == MSCR_SCHEME_PAPER ? 1.0 : 0.5;
    double worst = 0.0;
    for (size_t i = 0; i < ks[j]; i++) {
      const double s = ((double)i + at) * ds;
      worst = fmax(worst, fabs(f.s1->theta[i] - q * (l * s - 0.5 * s * s)) / (0.5 * q * l * l));
    }
    err_shape[j] = worst;
    err_angle[j] = (f.s1->tip_angle - 0.5 * q * l * l) / (0.5 * q * l * l);
    err_y[j] = (f.s1->tip_y - q * l * l * l / 3.0) / (q * l * l * l / 3.0);
    fixture_close(&f);
  }
  for (size_t j = 0; j + 1 < nk; j++) {
    CHECK_MSG(ratio_of_order(err_shape[j] / err_shape[j + 1], 0.05) && ratio_of_order(err_y[j] / err_y[j + 1], 0.05),
              "%s, K %zu: small-deflection error ratios: shape %g, tip height %g", mscr_scheme_name(scheme_under_test),
              ks[j], err_shape[j] / err_shape[j + 1], err_y[j] / err_y[j + 1]);
    /* The paper's tip angle converges at first order. The second order's is exact here: the tip angle is the sum of
     * the joints' compliances times the moments they carry, and the midpoints' sum integrates the linear moment of
     * the small deflection exactly; what is left is the nonlinear term, (q L^2)^2 ~ 1e-9. */
    if (scheme_under_test == MSCR_SCHEME_PAPER)
      CHECK_MSG(ratio_of_order(err_angle[j] / err_angle[j + 1], 0.05), "paper, K %zu: tip angle error ratio %g",
                ks[j], err_angle[j] / err_angle[j + 1]);
    else
      CHECK_MSG(fabs(err_angle[j]) < 1e-8, "second order, K %zu: tip angle error %g", ks[j], err_angle[j]);
  }
}

/* Step 2 of a uniform rod: the distributed torque equals a tip force A M B, so raising the field to B2 with the tip
 * pinned keeps the shape and makes the wall supply F = -A M (B2 - B1) (cos psi, sin psi), for any K. */
static void test_uniform_contact_force(void)
{
  const double cases[][3] = {{180.0, 0.045, 0.08}, {120.0, 0.03, 0.07}, {60.0, 0.01, 0.05}, {-150.0, 0.02, 0.08},
                             {90.0, 0.0001, 0.0002}};
  const size_t ks[] = {10, 100, 1000};
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
    for (size_t j = 0; j < 3; j++) {
      fixture f;
      fixture_open(&f, UNIFORM, 10, ks[j]);
      const double psi = cases[c][0] * DEG, b1 = cases[c][1], b2 = cases[c][2];
      CHECK_STATUS(mscr_shape_solve(f.rod, b1, psi, &f.p, f.w, f.s1), MSCR_OK);
      CHECK_STATUS(mscr_contact_solve(f.rod, f.s1, b2, &f.p, f.w, f.s2), MSCR_OK);
      const double am = mscr_material_cross_section(&f.m) * mscr_material_magnetization(&f.m, 0.2);
      CHECK_NEAR(f.s2->force_x, -am * (b2 - b1) * cos(psi), 1e-9);
      CHECK_NEAR(f.s2->force_y, -am * (b2 - b1) * sin(psi), 1e-9);
      CHECK_NEAR(mscr_contact_force(f.s2), am * (b2 - b1), 1e-9);
      for (size_t i = 0; i < ks[j]; i++) CHECK_NEAR(f.s2->theta[i], f.s1->theta[i], 1e-9);
      CHECK(f.s2->pinned && f.s2->stable);
      CHECK_NEAR(f.s2->tip_x, f.s1->tip_x, 1e-12);
      CHECK_NEAR(f.s2->tip_y, f.s1->tip_y, 1e-12);
      fixture_close(&f);
    }
}

/* No field, or a field along the magnetisation, leaves any design straight and stable. */
static void test_zero_field(void)
{
  const double designs[][10] = {MSCR_TEST_DEFAULT_DESIGN, {0.4, 0.3, 0.2, 0.1, 0, 0, 0, 0, 0, 1}};
  for (size_t d = 0; d < 2; d++) {
    fixture f;
    fixture_open(&f, designs[d], 10, 100);
    const double angles[] = {0.0, 1.0, M_PI, -2.0};
    for (size_t a = 0; a < 4; a++) {
      CHECK_STATUS(mscr_shape_solve(f.rod, 0.0, angles[a], &f.p, f.w, f.s1), MSCR_OK);
      CHECK(f.s1->tip_x == f.m.length || fabs(f.s1->tip_x - f.m.length) < 1e-15);
      CHECK(f.s1->tip_y == 0.0 && f.s1->tip_angle == 0.0 && f.s1->stable);
    }
    CHECK_STATUS(mscr_shape_solve(f.rod, 0.08, 0.0, &f.p, f.w, f.s1), MSCR_OK);
    CHECK(f.s1->tip_angle == 0.0 && f.s1->stable);
    double xy[2 * 101];
    mscr_state_centerline(f.s1, f.rod->ds, xy);
    CHECK(xy[0] == 0.0 && xy[1] == 0.0);
    CHECK_NEAR(xy[200], f.m.length, 1e-15);
    fixture_close(&f);
  }
}

/* The rod and its mirror image: theta -> -theta under psi -> -psi, in both steps. */
static void test_mirror_symmetry(void)
{
  const double phi[10] = MSCR_TEST_DEFAULT_DESIGN;
  fixture f;
  fixture_open(&f, phi, 10, 100);
  const double angles[] = {30.0, 100.0, 170.0};
  for (size_t a = 0; a < 3; a++) {
    CHECK_STATUS(mscr_shape_solve(f.rod, 0.05, angles[a] * DEG, &f.p, f.w, f.s1), MSCR_OK);
    CHECK_STATUS(mscr_shape_solve(f.rod, 0.05, -angles[a] * DEG, &f.p, f.w, f.s2), MSCR_OK);
    for (size_t i = 0; i < 100; i++) CHECK_NEAR(f.s1->theta[i], -f.s2->theta[i], 1e-10);
  }
  fixture_close(&f);
}

/* One continuation step from a neighbouring field lands on the state that the ramp from zero gives. */
static void test_continuation_step(void)
{
  const double phi[10] = MSCR_TEST_DEFAULT_DESIGN;
  fixture f;
  fixture_open(&f, phi, 10, 100);
  CHECK_STATUS(mscr_shape_solve(f.rod, 0.040, 150.0 * DEG, &f.p, f.w, f.s1), MSCR_OK);
  CHECK_STATUS(mscr_shape_continue(f.rod, f.s1, 0.041, 152.0 * DEG, &f.p, f.w, f.s1), MSCR_OK);
  CHECK_STATUS(mscr_shape_solve(f.rod, 0.041, 152.0 * DEG, &f.p, f.w, f.s2), MSCR_OK);
  CHECK_NEAR(f.s1->tip_angle, f.s2->tip_angle, 1e-10);
  CHECK_NEAR(f.s1->tip_x, f.s2->tip_x, 1e-12);
  fixture_close(&f);
}

int main(void)
{
  gsl_set_error_handler_off();
  const mscr_scheme schemes[] = {MSCR_SCHEME_PAPER, MSCR_SCHEME_SECOND_ORDER};
  for (size_t i = 0; i < sizeof schemes / sizeof schemes[0]; i++) {
    scheme_under_test = schemes[i];
    test_uniform_convergence();
    test_buckling();
    test_small_deflection();
    test_uniform_contact_force();
    test_zero_field();
    test_mirror_symmetry();
    test_continuation_step();
  }
  return mscr_test_report("test_elastica");
}
