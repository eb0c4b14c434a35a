/* The stability test of the solver against brute force: the energy Hessian by finite differences of the energy
 * itself, projected on the pin's tangent space for step 2, and its eigenvalues by GSL. Also the fold at the end of a
 * step-2 branch, against the square-root law of a saddle-node, and the shots' turn of sine and cosine against long
 * double arithmetic. */
#include <math.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <string.h>

#include "mscr/mscr_contact.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_shape.h"
#include "mscr_test.h"
#include "solver.h"

/* The scheme of the rods under test; the brute-force energy's springs are mscr_test_joint_spring's. */
static mscr_scheme scheme_under_test = MSCR_SCHEME_PAPER;

static double joint_spring(const mscr_rod *rod, size_t i) { return mscr_test_joint_spring(rod, i, scheme_under_test); }

/* The discrete energy of a state whose flexible-link angles are perturbed by dq (one value per link; elements joined
 * rigidly move together, elements attached rigidly to the clamp do not move). */
static double energy(const mscr_rod *rod, const mscr_state *s, const double *dq)
{
  const size_t k = rod->n_elements;
  double e = 0.0, x = 0.0, y = 0.0, prev = 0.0;
  long link = -1;
  for (size_t i = 0; i < k; i++) {
    const double spring = joint_spring(rod, i);
    if (isfinite(spring)) link++;
    const double th = s->theta[i] + (link >= 0 ? dq[link] : 0.0);
    if (isfinite(spring)) e += spring / 2.0 * (th - prev) * (th - prev);
    e -= rod->moment[i] * s->field * rod->ds * cos(s->field_angle - th);
    x += cos(th) * rod->ds;
    y += sin(th) * rod->ds;
    prev = th;
  }
  return e - (s->force_x * x + s->force_y * y);
}

static size_t link_count(const mscr_rod *rod)
{
  size_t n = 0;
  for (size_t i = 0; i < rod->n_elements; i++) n += isfinite(joint_spring(rod, i));
  return n;
}

/* Smallest eigenvalue of the energy Hessian (projected on the null space of the pin's constraint gradients when the
 * state is pinned), all by finite differences. */
static double brute_force_min_eigenvalue(const mscr_rod *rod, const mscr_state *s)
{
  const size_t n = link_count(rod);
  const double h = 1e-5;
  gsl_matrix *hess = gsl_matrix_alloc(n, n);
  double *dq = calloc(n, sizeof *dq);
  const double e0 = energy(rod, s, dq);
  for (size_t a = 0; a < n; a++)
    for (size_t b = a; b < n; b++) {
      double v;
      if (a == b) {
        dq[a] = h;
        const double ep = energy(rod, s, dq);
        dq[a] = -h;
        const double em = energy(rod, s, dq);
        dq[a] = 0.0;
        v = (ep - 2.0 * e0 + em) / (h * h);
      } else {
        double e[4];
        const double sa[4] = {1, 1, -1, -1}, sb[4] = {1, -1, 1, -1};
        for (int c = 0; c < 4; c++) {
          dq[a] = sa[c] * h;
          dq[b] = sb[c] * h;
          e[c] = energy(rod, s, dq);
        }
        dq[a] = dq[b] = 0.0;
        v = (e[0] - e[1] - e[2] + e[3]) / (4.0 * h * h);
      }
      gsl_matrix_set(hess, a, b, v);
      gsl_matrix_set(hess, b, a, v);
    }
  gsl_matrix *m = hess;
  gsl_matrix *projected = NULL;
  if (s->pinned) {
    /* Constraint gradients d(tip)/d(link angle): a link rotates every element in it. */
    gsl_matrix *ct = gsl_matrix_calloc(n, 2);
    long link = -1;
    for (size_t i = 0; i < rod->n_elements; i++) {
      if (isfinite(joint_spring(rod, i))) link++;
      if (link < 0) continue;
      *gsl_matrix_ptr(ct, (size_t)link, 0) -= sin(s->theta[i]) * rod->ds;
      *gsl_matrix_ptr(ct, (size_t)link, 1) += cos(s->theta[i]) * rod->ds;
    }
    /* Null space of C from the full QR of C^T: its last n - 2 columns of Q. */
    gsl_matrix *q = gsl_matrix_alloc(n, n), *r = gsl_matrix_alloc(n, 2);
    gsl_vector *tau = gsl_vector_alloc(2);
    gsl_linalg_QR_decomp(ct, tau);
    gsl_linalg_QR_unpack(ct, tau, q, r);
    gsl_matrix_view z = gsl_matrix_submatrix(q, 0, 2, n, n - 2);
    gsl_matrix *hz = gsl_matrix_alloc(n, n - 2);
    projected = gsl_matrix_alloc(n - 2, n - 2);
    gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1.0, hess, &z.matrix, 0.0, hz);
    gsl_blas_dgemm(CblasTrans, CblasNoTrans, 1.0, &z.matrix, hz, 0.0, projected);
    m = projected;
    gsl_matrix_free(ct);
    gsl_matrix_free(q);
    gsl_matrix_free(r);
    gsl_vector_free(tau);
    gsl_matrix_free(hz);
  }
  gsl_vector *eval = gsl_vector_alloc(m->size1);
  gsl_eigen_symm_workspace *ws = gsl_eigen_symm_alloc(m->size1);
  gsl_eigen_symm(m, eval, ws);
  const double lo = gsl_vector_min(eval);
  gsl_eigen_symm_free(ws);
  gsl_vector_free(eval);
  gsl_matrix_free(hess);
  gsl_matrix_free(projected);
  free(dq);
  return lo;
}

typedef struct {
  mscr_params p;
  mscr_rod *rod;
  mscr_scratch *w;
  mscr_state *s1, *s2;
} fixture;

static void open_fixture(fixture *f, const double *phi, size_t k)
{
  mscr_material m;
  mscr_material_default(&m);
  mscr_params_default(&f->p);
  f->p.elements = k;
  f->p.scheme = scheme_under_test;
  if (mscr_rod_from_design(&m, phi, 10, &f->p, &f->rod, NULL, 0) != MSCR_OK) exit(EXIT_FAILURE);
  f->w = mscr_scratch_alloc(k);
  f->s1 = mscr_state_alloc(k);
  f->s2 = mscr_state_alloc(k);
}

static void close_fixture(fixture *f)
{
  mscr_rod_free(f->rod);
  mscr_scratch_free(f->w);
  mscr_state_free(f->s1);
  mscr_state_free(f->s2);
}

/* The states the solvers return are stable by brute force too, and the straight rod past buckling is not: the
 * solver's LDL^T / bordered-inertia verdict agrees with the eigenvalues in every case. */
static void test_stability_verdicts(void)
{
  const double designs[][10] = {MSCR_TEST_DEFAULT_DESIGN, {0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3}};
  for (size_t d = 0; d < 2; d++) {
    fixture f;
    open_fixture(&f, designs[d], 50);
    const double cases[][3] = {{0.045, 180.0, 0.08}, {0.03, 120.0, 0.07}, {0.06, -90.0, 0.08}};
    for (size_t c = 0; c < 3; c++) {
      CHECK_STATUS(mscr_shape_solve(f.rod, cases[c][0], cases[c][1] * DEG, &f.p, f.w, f.s1), MSCR_OK);
      const double lo1 = brute_force_min_eigenvalue(f.rod, f.s1);
      CHECK(f.s1->stable_in_plane && lo1 > 0.0);
      CHECK_STATUS(mscr_contact_solve(f.rod, f.s1, cases[c][2], &f.p, f.w, f.s2), MSCR_OK);
      const double lo2 = brute_force_min_eigenvalue(f.rod, f.s2);
      CHECK(f.s2->stable_in_plane && lo2 > 0.0);
    }
    /* The straight rod at psi = pi past buckling: an equilibrium, unstable, by both. */
    CHECK_STATUS(mscr_shape_solve(f.rod, 0.06, M_PI, &f.p, f.w, f.s1), MSCR_OK);
    memset(f.s1->theta, 0, 50 * sizeof(double));
    f.s1->force_x = f.s1->force_y = 0.0;
    mscr_direction dir;
    mscr_direction_set(&dir, M_PI);
    double min_pivot;
    CHECK(!mscr_stability(f.rod, f.s1->theta, 0.06, &dir, 0.0, 0.0, 0, f.w, &min_pivot));
    CHECK(min_pivot < 0.0);
    CHECK(brute_force_min_eigenvalue(f.rod, f.s1) < 0.0);
    close_fixture(&f);
  }
}

/* A stiff-root design at psi = 90 deg pressed from B1 = 20 mT: its step-2 branch folds before 80 mT. At the fold the
 * force-field curve has a vertical tangent: R_fold - R(B_fold - d) grows like sqrt(d) (the saddle-node normal form),
 * and the projected Hessian's smallest eigenvalue goes to zero like sqrt(d) too. */
static void test_fold(void)
{
  const double phi[10] = {0.4, 1, 0, 1, 1, 0, 0, 1, 0, 0};
  fixture f;
  open_fixture(&f, phi, 100);
  CHECK_STATUS(mscr_shape_solve(f.rod, 0.02, 90.0 * DEG, &f.p, f.w, f.s1), MSCR_OK);
  CHECK_STATUS(mscr_contact_solve(f.rod, f.s1, 0.08, &f.p, f.w, f.s2), MSCR_EFOLD);
  const double b_fold = f.s2->field, r_fold = mscr_contact_force(f.s2);
  CHECK(b_fold > 0.02 && b_fold < 0.08);
  /* Stable in the plane up to the fold; out of the plane it is not (test_out_of_plane: it loses that first). */
  CHECK(f.s2->stable_in_plane);
  CHECK(f.s2->stable_out_of_plane == 0 && !f.s2->stable);
  mscr_state *a = mscr_state_alloc(100);
  double gap[2], eig[2];
  const double d[2] = {1e-6, 4e-6};
  for (int j = 0; j < 2; j++) {
    CHECK_STATUS(mscr_contact_solve(f.rod, f.s1, b_fold - d[j], &f.p, f.w, a), MSCR_OK);
    gap[j] = r_fold - mscr_contact_force(a);
    eig[j] = brute_force_min_eigenvalue(f.rod, a);
  }
  /* The fold is located to well within the smallest d, so four times the distance gives twice the gap. */
  CHECK(gap[0] > 0.0 && gap[1] / gap[0] > 1.8 && gap[1] / gap[0] < 2.2);
  CHECK(eig[0] > 0.0 && eig[1] / eig[0] > 1.7 && eig[1] / eig[0] < 2.3);
  mscr_state_free(a);
  close_fixture(&f);
}

/* The turn that replaces sin and cos in the shots: against libm over the whole range of steps it takes, and a whole
 * step-1 shot against the same scheme evaluated in long double with libm's sinl and cosl at every element. */
static void test_turn(void)
{
  double worst = 0.0;
  for (int i = 0; i <= 400; ++i) {
    const double th = -7.0 + 14.0 * i / 400.0;
    for (int j = -200; j <= 200; ++j) {
      const double d = MSCR_TURN_MAX * j / 200.0;
      double c = cos(th), s = sin(th);
      mscr_turn(d, &c, &s);
      const double ec = fabs(c - (double)cosl((long double)th - (long double)d)),
                   es = fabs(s - (double)sinl((long double)th - (long double)d));
      if (ec > worst) worst = ec;
      if (es > worst) worst = es;
    }
  }
  CHECK_MSG(worst <= 2.3e-16, "one turn: worst error %.3g against cosl and sinl", worst);

  mscr_params p;
  mscr_params_default(&p);
  mscr_material m;
  mscr_material_default(&m);
  const double designs[][10] = {MSCR_TEST_DEFAULT_DESIGN,
                                {0, 0, 0, 0, 0, 0, 0, 0, 0, 0.4},
                                {0.4, 0.4, 0.4, 0.4, 0.4, 0.4, 0.4, 0.4, 0.4, 0.4},
                                {0, 0.1, 0, 0.1, 0, 0.1, 0, 0.1, 0, 1}};
  double worst_r = 0.0, worst_x = 0.0;
  for (size_t d = 0; d < sizeof designs / sizeof designs[0]; ++d) {
    mscr_rod *rod = NULL;
    if (mscr_rod_from_design(&m, designs[d], 10, &p, &rod, NULL, 0) != MSCR_OK) {
      CHECK_MSG(0, "rod");
      continue;
    }
    for (int a = 0; a < 3; ++a) {
      mscr_direction dir;
      mscr_direction_set(&dir, a == 0 ? M_PI : a == 1 ? 2.0 : 0.7);
      for (int q = 1; q <= 8; ++q) {
        /* Tip angles and fields up to strong bending, where single steps exceed MSCR_TURN_MAX. */
        const double t = 0.4 * q, b = 0.01 * q;
        mscr_shot1 o;
        mscr_shoot1(rod, t, b, &dir, MSCR_SHOT_T, NULL, &o);
        long double th = t, sum = 0.0L, x = 0.0L, y = 0.0L;
        for (size_t n = rod->n_elements; n-- > 0;) {
          const long double c = cosl(th), sn = sinl(th);
          x += c;
          y += sn;
          sum += (long double)rod->moment[n] * ((long double)dir.s * c - (long double)dir.c * sn);
          if (!rod->rigid[n]) th -= (long double)b * (long double)rod->compliance[n] * sum;
        }
        const double er = fabs(o.r - (double)th) / (1.0 + fabs((double)th));
        const double ex = hypot(o.x - (double)(x * rod->ds), o.y - (double)(y * rod->ds)) / rod->length;
        if (er > worst_r) worst_r = er;
        if (ex > worst_x) worst_x = ex;
      }
    }
    mscr_rod_free(rod);
  }
  CHECK_MSG(worst_r <= 5e-14 && worst_x <= 5e-14,
            "step-1 shots: clamp angle %.3g, tip %.3g (relative) from long double", worst_r, worst_x);
}

int main(void)
{
  gsl_set_error_handler_off();
  test_turn();
  const mscr_scheme schemes[] = {MSCR_SCHEME_PAPER, MSCR_SCHEME_SECOND_ORDER};
  for (size_t i = 0; i < sizeof schemes / sizeof schemes[0]; i++) {
    scheme_under_test = schemes[i];
    test_stability_verdicts();
    test_fold();
  }
  return mscr_test_report("test_stability");
}
