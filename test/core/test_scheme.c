/* The two finite-difference schemes: the joints each one writes, against their definitions; the second order's
 * convergence on designs with voxel jumps and rigid magnets (tip, tip angle, contact force, each error divided by
 * about 4 from K to 2K); and its accuracy at the default K against the continuum limit of Richardson's
 * extrapolation: within 10 um (3e-4 L) for the default and the uniform designs, 5 to 80 mT, every field angle where
 * the state is stable. The uniform rod's closed forms at both orders are in test_elastica.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "mscr/mscr_contact.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_shape.h"
#include "mscr_test.h"

static const double OPTIMUM[10] = MSCR_TEST_DEFAULT_DESIGN;
static const double UNIFORM[10] = {0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2};
static const double SOFT_ROOT[10] = {0.4, 0.4, 0.3, 0.3, 0.2, 0.2, 0.1, 0.1, 0, 0};
static const double TIP_MAGNET[10] = {0, 0.1, 0.1, 0.2, 0.2, 0.3, 0.3, 0.4, 0.4, 1};

/* A rod of the design at K elements in the scheme, with rigid_modulus_ratio (0: rigid magnets exact). */
static mscr_rod *rod_of(const double *phi, size_t k, mscr_scheme scheme, double rigid_ratio, mscr_params *p)
{
  mscr_material m;
  mscr_material_default(&m);
  mscr_params_default(p);
  p->elements = k;
  p->scheme = scheme;
  p->rigid_modulus_ratio = rigid_ratio;
  mscr_rod *rod = NULL;
  char why[256];
  if (mscr_rod_from_design(&m, phi, 10, p, &rod, why, sizeof why) != MSCR_OK) {
    fprintf(stderr, "rod: %s\n", why);
    exit(EXIT_FAILURE);
  }
  return rod;
}

/* ---- the joints ------------------------------------------------------------------------------------------------ */

/* The paper's joint i is element i's spring EI_i / ds, rigid where element i is a magnet; the second order's joint
 * is the two half elements between midpoints in series, rigid only between two magnets, and half an element at the
 * clamp. Written here from the elements' EI; the rod's own arrays must say the same, to the bit for the paper. */
static void test_joints(void)
{
  mscr_params p;
  const double *designs[] = {OPTIMUM, TIP_MAGNET, UNIFORM};
  for (size_t d = 0; d < 3; d++) {
    mscr_rod *paper = rod_of(designs[d], 100, MSCR_SCHEME_PAPER, 0.0, &p);
    mscr_rod *second = rod_of(designs[d], 100, MSCR_SCHEME_SECOND_ORDER, 0.0, &p);
    CHECK(paper->scheme == MSCR_SCHEME_PAPER && second->scheme == MSCR_SCHEME_SECOND_ORDER);
    const double ds = paper->ds;
    for (size_t i = 0; i < 100; i++) {
      const double ei = paper->stiffness[i];
      CHECK(second->stiffness[i] == ei && second->moment[i] == paper->moment[i]);
      CHECK(paper->rigid[i] == (unsigned char)isinf(ei));
      CHECK(paper->rigid[i] ? paper->compliance[i] == 0.0 : paper->compliance[i] == ds * ds / ei);
      CHECK(paper->bending[i] == ei);
      const double spring = mscr_test_joint_spring(paper, i, MSCR_SCHEME_SECOND_ORDER);
      CHECK(second->rigid[i] == (unsigned char)isinf(spring));
      if (isfinite(spring)) {
        CHECK_NEAR(second->compliance[i], ds / spring, 1e-15 * ds / spring);
        CHECK_NEAR(second->bending[i], spring * ds, 1e-15 * spring * ds);
      }
      /* Inside a voxel of finite stiffness the two schemes' springs are the same. */
      if (i > 0 && i % 10 != 0 && isfinite(ei)) CHECK_NEAR(second->bending[i], ei, 1e-15 * ei);
    }
    /* The clamp's half element: twice the element's spring. */
    if (isfinite(paper->stiffness[0])) CHECK_NEAR(second->bending[0], 2.0 * paper->stiffness[0], 1e-15 * paper->bending[0]);
    mscr_rod_free(paper);
    mscr_rod_free(second);
  }
  /* Advanced on a soft shaft, the joint between the shaft and the magnetic portion is the two halves in series; the
   * plain rod's clamp joint is gone. */
  mscr_rod *plain = rod_of(OPTIMUM, 100, MSCR_SCHEME_SECOND_ORDER, 0.0, &p);
  mscr_material m;
  mscr_material_default(&m);
  mscr_shaft shaft;
  mscr_shaft_default(&shaft, &m);
  mscr_rod *adv = NULL;
  CHECK_STATUS(mscr_rod_advance(plain, &shaft, 0.0105, &adv, NULL, 0), MSCR_OK);
  if (adv) {
    const size_t ns = adv->n_shaft;
    CHECK(ns == 35 && adv->scheme == MSCR_SCHEME_SECOND_ORDER);
    const double hs = adv->shaft_ds, es = adv->stiffness[0];
    CHECK_NEAR(adv->bending[0], 2.0 * es, 1e-15 * es);
    CHECK_NEAR(adv->compliance[0], 0.5 * hs / es * adv->ds, 1e-15 * adv->compliance[0]);
    CHECK_NEAR(adv->bending[1], es, 1e-15 * es);
    const double series = 0.5 * hs / es + 0.5 * adv->ds / adv->stiffness[ns];
    CHECK_NEAR(adv->compliance[ns], series * adv->ds, 1e-15 * series * adv->ds);
    for (size_t i = ns + 1; i < adv->n_elements; i++)
      CHECK(adv->compliance[i] == plain->compliance[i - ns] && adv->rigid[i] == plain->rigid[i - ns]);
  }
  mscr_rod_free(adv);
  mscr_rod_free(plain);
}

/* ---- convergence on designs with jumps and magnets ------------------------------------------------------------- */

typedef struct {
  double x, y, angle, force;
  int ok;
} answer;

/* Step 1 at (b1, psi), then step 2 at b2 (no force when b2 is 0). */
static answer solve(const double *phi, size_t k, mscr_scheme scheme, double rigid_ratio, double b1, double psi,
                    double b2)
{
  mscr_params p;
  mscr_rod *rod = rod_of(phi, k, scheme, rigid_ratio, &p);
  mscr_scratch *w = mscr_scratch_alloc(k);
  mscr_state *s1 = mscr_state_alloc(k), *s2 = mscr_state_alloc(k);
  answer a = {NAN, NAN, NAN, NAN, 0};
  if (mscr_shape_solve(rod, b1, psi, &p, w, s1) == MSCR_OK && s1->stable) {
    a = (answer){s1->tip_x, s1->tip_y, s1->tip_angle, NAN, 1};
    if (b2 > 0.0) {
      if (mscr_contact_solve(rod, s1, b2, &p, w, s2) == MSCR_OK)
        a.force = mscr_contact_force(s2);
      else
        a.ok = 0;
    }
  }
  mscr_state_free(s1);
  mscr_state_free(s2);
  mscr_scratch_free(w);
  mscr_rod_free(rod);
  return a;
}

/* The second-order answers at K = 20, 40, 80, 160, 320: each difference from K to 2K is about 4 times the next, for
 * the tip (as a vector), the tip angle and the contact force. The paper's tip differences halve instead (from
 * K = 40 on; its contact force is still far from its asymptotic rate at these K: ratios of 2.2 to 3.2). */
static void test_design_convergence(void)
{
  struct {
    const char *name;
    const double *phi;
    double rigid_ratio, b1, psi_deg, b2;
  } cases[] = {
      {"optimum", OPTIMUM, 0.0, 0.02, 90.0, 0.06},   {"optimum", OPTIMUM, 0.0, 0.045, 180.0, 0.08},
      {"optimum, G x 1e4", OPTIMUM, 1e4, 0.03, 135.0, 0.07}, {"soft root", SOFT_ROOT, 0.0, 0.015, 120.0, 0.025},
      {"tip magnet", TIP_MAGNET, 0.0, 0.01, 60.0, 0.05},
  };
  const mscr_scheme schemes[] = {MSCR_SCHEME_PAPER, MSCR_SCHEME_SECOND_ORDER};
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
    for (size_t sc = 0; sc < 2; sc++) {
      answer a[5];
      for (size_t j = 0; j < 5; j++) {
        a[j] = solve(cases[c].phi, (size_t)20 << j, schemes[sc], cases[c].rigid_ratio, cases[c].b1,
                     cases[c].psi_deg * DEG, cases[c].b2);
        CHECK_MSG(a[j].ok, "%s, K %d: no stable answer", cases[c].name, 20 << j);
      }
      const double want = sc ? 4.0 : 2.0;
      for (size_t j = sc ? 0 : 1; j + 2 < 5; j++) {
        const double tip = hypot(a[j].x - a[j + 1].x, a[j].y - a[j + 1].y) /
                           hypot(a[j + 1].x - a[j + 2].x, a[j + 1].y - a[j + 2].y);
        const double angle = (a[j].angle - a[j + 1].angle) / (a[j + 1].angle - a[j + 2].angle);
        const double force = (a[j].force - a[j + 1].force) / (a[j + 1].force - a[j + 2].force);
        const int second = schemes[sc] == MSCR_SCHEME_SECOND_ORDER;
        CHECK_MSG(fabs(tip / want - 1.0) < 0.1 &&
                      (!second || (fabs(angle / want - 1.0) < 0.1 && fabs(force / want - 1.0) < 0.1)),
                  "%s, %s, K %d: difference ratios tip %g, tip angle %g, force %g (want %g)", cases[c].name,
                  mscr_scheme_name(schemes[sc]), 20 << j, tip, angle, force, want);
      }
    }
}

/* ---- accuracy at the default K --------------------------------------------------------------------------------- */

/* The continuum limit of the second-order scheme by Richardson's extrapolation from K = 400 and 800 (error c / K^2):
 * X = X_800 + (X_800 - X_400) / 3. Its own error, that of the next term, is below 0.01 um here (the differences
 * from K = 400 to 800 are about 0.06 um). At K = 100 the second-order tip is within 10 um of it for the default and
 * the uniform designs, 5 to 80 mT, every angle 0 to 180 deg in steps of 15 deg where the state is stable. The
 * paper's scheme, for contrast, is more than 10 um off at most of these. */
static void test_default_k_accuracy(void)
{
  const double *designs[] = {OPTIMUM, UNIFORM};
  const char *names[] = {"optimum", "uniform"};
  const double fields[] = {0.005, 0.01, 0.02, 0.04, 0.06, 0.08};
  double worst = 0.0, worst_extrapolation = 0.0;
  size_t cases = 0, paper_far = 0;
  for (size_t d = 0; d < 2; d++)
    for (size_t f = 0; f < sizeof fields / sizeof fields[0]; f++)
      for (int deg = 0; deg <= 180; deg += 15) {
        const double psi = deg * DEG;
        const answer a100 = solve(designs[d], 100, MSCR_SCHEME_SECOND_ORDER, 0.0, fields[f], psi, 0.0);
        if (!a100.ok) continue;
        const answer a400 = solve(designs[d], 400, MSCR_SCHEME_SECOND_ORDER, 0.0, fields[f], psi, 0.0);
        const answer a800 = solve(designs[d], 800, MSCR_SCHEME_SECOND_ORDER, 0.0, fields[f], psi, 0.0);
        const answer p100 = solve(designs[d], 100, MSCR_SCHEME_PAPER, 0.0, fields[f], psi, 0.0);
        CHECK(a400.ok && a800.ok);
        const double lx = a800.x + (a800.x - a400.x) / 3.0, ly = a800.y + (a800.y - a400.y) / 3.0;
        const double err = hypot(a100.x - lx, a100.y - ly);
        CHECK_MSG(err < 10e-6, "%s, %g mT, %d deg: second-order tip %.3g um from the continuum limit", names[d],
                  fields[f] * 1e3, deg, err * 1e6);
        worst = fmax(worst, err);
        worst_extrapolation = fmax(worst_extrapolation, hypot(a800.x - a400.x, a800.y - a400.y));
        cases++;
        if (p100.ok && hypot(p100.x - lx, p100.y - ly) > 10e-6) paper_far++;
      }
  CHECK_MSG(cases >= 120, "only %zu stable states", cases);
  CHECK_MSG(worst_extrapolation < 0.2e-6, "K = 400 to 800 differ by %.3g um", worst_extrapolation * 1e6);
  CHECK_MSG(paper_far > cases / 2, "the paper's scheme is within 10 um at %zu of %zu", cases - paper_far, cases);
  printf("test_scheme: %zu stable states, second order at K = 100 within %.3f um of the continuum limit (paper: %zu "
         "of them beyond 10 um)\n",
         cases, worst * 1e6, paper_far);
}

int main(void)
{
  test_joints();
  test_design_convergence();
  test_default_k_accuracy();
  return mscr_test_report("test_scheme");
}
