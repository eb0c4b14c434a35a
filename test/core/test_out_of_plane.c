/* The out-of-plane stability of planar equilibria against brute force: the lifted 3-D energy written here with
 * rotation matrices (each element's orientation Rz(theta_i) exp([w_i]), the joints' rotation vectors by the matrix
 * logarithm), its Hessian in all 3 K rotation variables by finite differences, and its eigenvalues by GSL. Nothing of
 * the solver's expansion is used: the analytic out-of-plane blocks, the decoupling from the in-plane block, the
 * neutral rotation about the axis and the verdicts are all checked against it, for both schemes. The joints' springs
 * are written here from the elements' EI by each scheme's definition, not taken from the rod's joints. */
#include <math.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_sort_vector.h>

#include "mscr/mscr_contact.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_shape.h"
#include "mscr_test.h"
#include "out_of_plane.h"
#include "solver.h"

/* ---- 3 x 3 rotations ---------------------------------------------------------------------------------------- */

typedef double mat3[3][3];

static void mat_mul(mat3 a, mat3 b, mat3 out)
{
  mat3 r;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  memcpy(out, r, sizeof r);
}

static void mat_mul_tn(mat3 a, mat3 b, mat3 out) /* a^T b */
{
  mat3 r;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      r[i][j] = a[0][i] * b[0][j] + a[1][i] * b[1][j] + a[2][i] * b[2][j];
  memcpy(out, r, sizeof r);
}

/* exp([w]) by Rodrigues' formula. */
static void rot_exp(const double w[3], mat3 r)
{
  const double t = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const double a = t > 1e-8 ? sin(t) / t : 1.0 - t * t / 6.0;
  const double b = t > 1e-8 ? (1.0 - cos(t)) / (t * t) : 0.5 - t * t / 24.0;
  const double k[3][3] = {{0.0, -w[2], w[1]}, {w[2], 0.0, -w[0]}, {-w[1], w[0], 0.0}};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double k2 = 0.0;
      for (int m = 0; m < 3; m++)
        k2 += k[i][m] * k[m][j];
      r[i][j] = (i == j ? 1.0 : 0.0) + a * k[i][j] + b * k2;
    }
}

/* The rotation vector of r (its angle below pi), by atan2 so that small angles keep their precision. */
static void rot_log(mat3 r, double k[3])
{
  const double v[3] = {0.5 * (r[2][1] - r[1][2]), 0.5 * (r[0][2] - r[2][0]), 0.5 * (r[1][0] - r[0][1])};
  const double s = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), c = 0.5 * (r[0][0] + r[1][1] + r[2][2] - 1.0);
  const double t = atan2(s, c);
  const double f = s > 1e-12 ? t / s : 1.0 + s * s / 6.0;
  for (int i = 0; i < 3; i++)
    k[i] = f * v[i];
}

/* ---- the lifted energy -------------------------------------------------------------------------------------- */

/* The scheme of the rods under test; the brute-force energy's springs are mscr_test_joint_spring's. */
static mscr_scheme scheme_under_test = MSCR_SCHEME_PAPER;

static double joint_spring(const mscr_rod *rod, size_t i) { return mscr_test_joint_spring(rod, i, scheme_under_test); }

typedef struct {
  const mscr_rod *rod;
  const double *theta;
  double b, psi, fx, fy;
  long *link; /* link of each element; -1 when attached rigidly to the clamp */
  size_t n;   /* links */
} lifted;

static void lifted_init(lifted *e, const mscr_rod *rod, const mscr_state *s)
{
  e->rod = rod;
  e->theta = s->theta;
  e->b = s->field;
  e->psi = s->field_angle;
  e->fx = s->force_x;
  e->fy = s->force_y;
  e->link = malloc(rod->n_elements * sizeof *e->link);
  long l = -1;
  for (size_t i = 0; i < rod->n_elements; i++) {
    if (isfinite(joint_spring(rod, i))) l++;
    e->link[i] = l;
  }
  e->n = (size_t)(l + 1);
}

/* Energy with link j rotated by x[3 j .. 3 j + 2] in its body frame; *tip_z receives the tip's height. The joint
 * energy uses GJ = G pi D^4 / 32, which is 2/3 of EI = 3 G pi D^4 / 64. */
static double lifted_energy(const lifted *e, const double *x, double *tip_z)
{
  const mscr_rod *rod = e->rod;
  const double ds = rod->ds, bvec[3] = {e->b * cos(e->psi), e->b * sin(e->psi), 0.0};
  mat3 prev = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double energy = 0.0, z = 0.0;
  for (size_t i = 0; i < rod->n_elements; i++) {
    const double c = cos(e->theta[i]), s = sin(e->theta[i]);
    mat3 rz = {{c, -s, 0}, {s, c, 0}, {0, 0, 1}};
    mat3 r, pert;
    const double zero[3] = {0, 0, 0};
    rot_exp(e->link[i] >= 0 ? x + 3 * e->link[i] : zero, pert);
    mat_mul(rz, pert, r);
    const double spring = joint_spring(rod, i);
    if (isfinite(spring)) {
      mat3 q;
      double k[3];
      mat_mul_tn(prev, r, q);
      rot_log(q, k);
      const double gj = 2.0 / 3.0 * spring;
      energy += (spring * (k[1] * k[1] + k[2] * k[2]) + gj * k[0] * k[0]) / 2.0;
    }
    /* The tangent R e_x is the first column. */
    const double t[3] = {r[0][0], r[1][0], r[2][0]};
    energy -= rod->moment[i] * ds * (t[0] * bvec[0] + t[1] * bvec[1]) + ds * (e->fx * t[0] + e->fy * t[1]);
    z += ds * t[2];
    memcpy(prev, r, sizeof prev);
  }
  if (tip_z) *tip_z = z;
  return energy;
}

/* The Hessian of the lifted energy in the 3 n link rotations, by central differences, and the gradient of the tip's
 * height. */
static void lifted_hessian(const lifted *e, gsl_matrix *h, double *grad_z)
{
  const size_t m = 3 * e->n;
  const double step = 1e-4;
  double *x = calloc(m, sizeof *x);
  const double e0 = lifted_energy(e, x, NULL);
  for (size_t a = 0; a < m; a++) {
    double zp, zm;
    x[a] = step;
    const double ep = lifted_energy(e, x, &zp);
    x[a] = -step;
    const double em = lifted_energy(e, x, &zm);
    x[a] = 0.0;
    gsl_matrix_set(h, a, a, (ep - 2.0 * e0 + em) / (step * step));
    grad_z[a] = (zp - zm) / (2.0 * step);
    for (size_t b = a + 1; b < m; b++) {
      double v = 0.0;
      for (int sa = -1; sa <= 1; sa += 2)
        for (int sb = -1; sb <= 1; sb += 2) {
          x[a] = sa * step;
          x[b] = sb * step;
          v += sa * sb * lifted_energy(e, x, NULL);
        }
      x[a] = x[b] = 0.0;
      v /= 4.0 * step * step;
      gsl_matrix_set(h, a, b, v);
      gsl_matrix_set(h, b, a, v);
    }
  }
  free(x);
}

/* Eigenvalues of the symmetric matrix a (destroyed), ascending. */
static void eigenvalues(gsl_matrix *a, gsl_vector *eval)
{
  gsl_eigen_symm_workspace *ws = gsl_eigen_symm_alloc(a->size1);
  gsl_eigen_symm(a, eval, ws);
  gsl_eigen_symm_free(ws);
  gsl_sort_vector(eval);
}

/* ---- one state against brute force ---------------------------------------------------------------------------- */

typedef struct {
  double max_block_error;  /* largest |analytic - brute force| over the out-of-plane block, relative to its largest */
  double max_coupling;     /* largest in-plane/out-of-plane entry of the brute force, relative */
  double min_eig;          /* smallest eigenvalue of the brute-force block (on the pin's tangent space if pinned) */
  double second_eig;       /* the next one */
  double neutral_residual; /* |H m| / (|H| |m|) of the brute-force block along the rotation about the axis */
  int verdict;             /* the solver's out-of-plane verdict */
} comparison;

static comparison compare(const mscr_rod *rod, const mscr_state *s)
{
  comparison out = {0};
  lifted e;
  lifted_init(&e, rod, s);
  const size_t n = e.n, m = 3 * n, k = rod->n_elements;
  gsl_matrix *h = gsl_matrix_alloc(m, m);
  double *grad_z = calloc(m, sizeof *grad_z);
  lifted_hessian(&e, h, grad_z);

  /* The analytic block, dense. */
  double *diag = calloc(3 * k, sizeof *diag), *off = calloc(4 * k, sizeof *off), *mode = calloc(2 * k, sizeof *mode);
  mscr_direction dir;
  mscr_direction_set(&dir, s->field_angle);
  const size_t links =
      mscr_out_of_plane_hessian(rod, s->theta, s->field, &dir, s->force_x, s->force_y, diag, off, mode, NULL);
  CHECK(links == n);
  gsl_matrix *a = gsl_matrix_calloc(2 * n, 2 * n);
  for (size_t j = 0; j < n; j++) {
    gsl_matrix_set(a, 2 * j, 2 * j, diag[3 * j]);
    gsl_matrix_set(a, 2 * j, 2 * j + 1, diag[3 * j + 1]);
    gsl_matrix_set(a, 2 * j + 1, 2 * j, diag[3 * j + 1]);
    gsl_matrix_set(a, 2 * j + 1, 2 * j + 1, diag[3 * j + 2]);
    if (j > 0) {
      const double o[2][2] = {{off[4 * j], off[4 * j + 1]}, {off[4 * j + 2], off[4 * j + 3]}};
      for (int r = 0; r < 2; r++)
        for (int c = 0; c < 2; c++) {
          gsl_matrix_set(a, 2 * (j - 1) + r, 2 * j + c, o[r][c]);
          gsl_matrix_set(a, 2 * j + c, 2 * (j - 1) + r, o[r][c]);
        }
    }
  }
  /* The brute force's out-of-plane block (components x and y of each link) and its coupling to z. */
  gsl_matrix *bf = gsl_matrix_alloc(2 * n, 2 * n);
  double scale = 0.0, coupling = 0.0, err = 0.0;
  for (size_t p = 0; p < 2 * n; p++)
    for (size_t q = 0; q < 2 * n; q++) {
      const double v = gsl_matrix_get(h, 3 * (p / 2) + p % 2, 3 * (q / 2) + q % 2);
      gsl_matrix_set(bf, p, q, v);
      scale = fmax(scale, fabs(v));
      err = fmax(err, fabs(v - gsl_matrix_get(a, p, q)));
    }
  for (size_t p = 0; p < 2 * n; p++)
    for (size_t l = 0; l < n; l++)
      coupling = fmax(coupling, fabs(gsl_matrix_get(h, 3 * (p / 2) + p % 2, 3 * l + 2)));
  out.max_block_error = err / scale;
  out.max_coupling = coupling / scale;

  /* Along the rotation about the axis. */
  double hm = 0.0, mm = 0.0;
  for (size_t p = 0; p < 2 * n; p++) {
    double r = 0.0;
    for (size_t q = 0; q < 2 * n; q++)
      r += gsl_matrix_get(bf, p, q) * mode[q];
    hm += r * r;
    mm += mode[p] * mode[p];
  }
  out.neutral_residual = mm > 0.0 ? sqrt(hm) / (scale * sqrt(mm)) : 0.0;

  /* Eigenvalues: on the tangent space of the tip's height when pinned (an orthonormal basis of the null space of its
   * gradient, from a Householder reflection). */
  gsl_matrix *proj;
  if (s->pinned) {
    gsl_vector *g = gsl_vector_alloc(2 * n);
    for (size_t p = 0; p < 2 * n; p++)
      gsl_vector_set(g, p, grad_z[3 * (p / 2) + p % 2]);
    gsl_matrix *house = gsl_matrix_alloc(2 * n, 2 * n);
    gsl_matrix_set_identity(house);
    const double tau = gsl_linalg_householder_transform(g);
    gsl_linalg_householder_hm(tau, g, house);
    /* The rows 1.. of the reflection span the complement of the gradient. */
    gsl_matrix *z = gsl_matrix_alloc(2 * n - 1, 2 * n);
    for (size_t r = 1; r < 2 * n; r++)
      for (size_t c = 0; c < 2 * n; c++)
        gsl_matrix_set(z, r - 1, c, gsl_matrix_get(house, r, c));
    proj = gsl_matrix_calloc(2 * n - 1, 2 * n - 1);
    for (size_t r = 0; r < 2 * n - 1; r++)
      for (size_t c = 0; c < 2 * n - 1; c++) {
        double v = 0.0;
        for (size_t p = 0; p < 2 * n; p++)
          for (size_t q = 0; q < 2 * n; q++)
            v += gsl_matrix_get(z, r, p) * gsl_matrix_get(bf, p, q) * gsl_matrix_get(z, c, q);
        gsl_matrix_set(proj, r, c, v);
      }
    gsl_matrix_free(z);
    gsl_matrix_free(house);
    gsl_vector_free(g);
  } else {
    proj = gsl_matrix_alloc(2 * n, 2 * n);
    gsl_matrix_memcpy(proj, bf);
  }
  gsl_vector *eval = gsl_vector_alloc(proj->size1);
  eigenvalues(proj, eval);
  out.min_eig = gsl_vector_get(eval, 0) / scale;
  out.second_eig = eval->size > 1 ? gsl_vector_get(eval, 1) / scale : INFINITY;

  double *work = calloc(MSCR_OUT_OF_PLANE_WORK(k), sizeof *work);
  double min_pivot;
  out.verdict =
      mscr_out_of_plane_stability(rod, s->theta, s->field, &dir, s->force_x, s->force_y, s->pinned, work, &min_pivot);
  free(work);
  gsl_vector_free(eval);
  gsl_matrix_free(proj);
  gsl_matrix_free(bf);
  gsl_matrix_free(a);
  free(diag);
  free(off);
  free(mode);
  free(grad_z);
  gsl_matrix_free(h);
  free(e.link);
  return out;
}

/* The finite differences are accurate to about 1e-9 of the block's largest entry; the blocks must agree to 1e-6 of
 * it, and an eigenvalue counts as zero within 1e-6. */
static const double BLOCK_TOL = 1e-6;
static const double ZERO_EIG = 1e-6;

static mscr_rod *make_rod(const double *phi, size_t n_voxels, size_t elements)
{
  mscr_material m;
  mscr_params p;
  mscr_material_default(&m);
  mscr_params_default(&p);
  p.elements = elements;
  p.scheme = scheme_under_test;
  mscr_rod *rod = NULL;
  if (mscr_rod_from_design(&m, phi, n_voxels, &p, &rod, NULL, 0) != MSCR_OK) exit(EXIT_FAILURE);
  return rod;
}

static void params_for(mscr_params *p, size_t elements)
{
  mscr_params_default(p);
  p->elements = elements;
  p->scheme = scheme_under_test;
}

static const double OPTIMUM[10] = MSCR_TEST_DEFAULT_DESIGN;
static const double UNIFORM[10] = {0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2};
static const double TIP_MAGNET[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
static const double SOFT_ROOT[10] = {0.4, 0.4, 0.3, 0.3, 0.2, 0.2, 0.1, 0.1, 0, 0};

/* Ramp states of several designs and fields, free and pinned: the blocks equal the brute force, the out-of-plane
 * part does not couple to the in-plane one, and the verdict is the brute force's sign. */
static void test_ramp_states(void)
{
  const double *designs[] = {OPTIMUM, UNIFORM, TIP_MAGNET, SOFT_ROOT};
  const double fields[] = {0.01, 0.045, 0.08};
  const double angles[] = {30.0 * DEG, 90.0 * DEG, 150.0 * DEG, -120.0 * DEG};
  const size_t k = 20;
  mscr_params p;
  params_for(&p, k);
  mscr_scratch *w = mscr_scratch_alloc(k);
  mscr_state *s = mscr_state_alloc(k), *pinned = mscr_state_alloc(k);
  size_t pinned_compared = 0;
  for (size_t d = 0; d < sizeof designs / sizeof designs[0]; d++) {
    mscr_rod *rod = make_rod(designs[d], 10, k);
    for (size_t f = 0; f < sizeof fields / sizeof fields[0]; f++)
      for (size_t a = 0; a < sizeof angles / sizeof angles[0]; a++) {
        CHECK_STATUS(mscr_shape_solve(rod, fields[f], angles[a], &p, w, s), MSCR_OK);
        comparison c = compare(rod, s);
        if (getenv("MSCR_TEST_VERBOSE"))
          fprintf(stderr, "design %zu %g T %g deg: err %.2g coupling %.2g min eig %.3g\n", d, fields[f],
                  angles[a] / DEG, c.max_block_error, c.max_coupling, c.min_eig);
        CHECK_MSG(c.max_block_error < BLOCK_TOL, "design %zu, %g T, %g deg: block error %.3g", d, fields[f],
                  angles[a] / DEG, c.max_block_error);
        CHECK_MSG(c.max_coupling < BLOCK_TOL, "coupling %.3g", c.max_coupling);
        /* A ramp state is stable out of the plane, by a margin. */
        CHECK_MSG(c.min_eig > ZERO_EIG && c.verdict == 1, "design %zu, %g T, %g deg: min eig %.3g, verdict %d", d,
                  fields[f], angles[a] / DEG, c.min_eig, c.verdict);
        if (fields[f] < 0.08) {
          const mscr_status st = mscr_contact_solve(rod, s, 0.08, &p, w, pinned);
          if (st == MSCR_OK && pinned->stable_in_plane) {
            c = compare(rod, pinned);
            pinned_compared++;
            CHECK_MSG(c.max_block_error < BLOCK_TOL, "pinned: block error %.3g", c.max_block_error);
            CHECK_MSG(c.max_coupling < BLOCK_TOL, "pinned: coupling %.3g", c.max_coupling);
            CHECK_MSG((c.min_eig > 0.0) == (c.verdict == 1) && fabs(c.min_eig) > ZERO_EIG,
                      "pinned design %zu, %g T, %g deg: min eig %.3g, verdict %d", d, fields[f], angles[a] / DEG,
                      c.min_eig, c.verdict);
          }
        }
      }
    mscr_rod_free(rod);
  }
  CHECK_MSG(pinned_compared >= 24, "%zu pinned states compared", pinned_compared);
  mscr_state_free(s);
  mscr_state_free(pinned);
  mscr_scratch_free(w);
}

/* The field along the axis, psi = pi, past buckling: the rotation of the bent rod about the axis is an exact zero
 * eigenvalue of the lifted energy (the brute force's block maps it to zero), the solver excludes it, and the rest of
 * the spectrum is positive. */
static void test_neutral_mode(void)
{
  const size_t k = 20;
  mscr_params p;
  params_for(&p, k);
  mscr_scratch *w = mscr_scratch_alloc(k);
  mscr_state *s = mscr_state_alloc(k);
  mscr_rod *rod = make_rod(OPTIMUM, 10, k);
  CHECK_STATUS(mscr_shape_solve(rod, 0.045, M_PI, &p, w, s), MSCR_OK);
  CHECK(s->tip_angle > 1.0);
  const comparison c = compare(rod, s);
  CHECK_MSG(c.max_block_error < BLOCK_TOL, "block error %.3g", c.max_block_error);
  CHECK_MSG(c.neutral_residual < BLOCK_TOL, "|H m| / |H| |m| = %.3g", c.neutral_residual);
  CHECK_MSG(fabs(c.min_eig) < ZERO_EIG && c.second_eig > ZERO_EIG, "eigenvalues %.3g, %.3g", c.min_eig, c.second_eig);
  CHECK(c.verdict == 1);
  /* Below buckling the straight rod has no rotation mode to exclude, and is stable. */
  CHECK_STATUS(mscr_shape_solve(rod, 0.005, M_PI, &p, w, s), MSCR_OK);
  CHECK(s->tip_angle == 0.0);
  const comparison straight = compare(rod, s);
  CHECK(straight.min_eig > ZERO_EIG && straight.verdict == 1);
  mscr_rod_free(rod);
  mscr_state_free(s);
  mscr_scratch_free(w);
}

/* The planar model's far-side states: the rod bent upward by a field at 150 deg, then the field turned in the plane
 * past the axis. The followed branch stays stable in the plane, but out of the plane it is unstable from the moment
 * the field crosses the axis. */
static void test_far_side(void)
{
  const size_t k = 20;
  mscr_params p;
  params_for(&p, k);
  mscr_scratch *w = mscr_scratch_alloc(k);
  mscr_state *s = mscr_state_alloc(k);
  mscr_rod *rod = make_rod(OPTIMUM, 10, k);
  CHECK_STATUS(mscr_shape_solve(rod, 0.05, 150.0 * DEG, &p, w, s), MSCR_OK);
  int crossed_ok = 1;
  for (double psi = 151.0; psi <= 200.0; psi += 1.0) {
    if (mscr_shape_continue(rod, s, 0.05, psi * DEG, &p, w, s) != MSCR_OK) {
      crossed_ok = 0;
      break;
    }
    if (psi == 179.0 || psi == 181.0 || psi == 190.0 || psi == 200.0) {
      const comparison c = compare(rod, s);
      if (getenv("MSCR_TEST_VERBOSE"))
        fprintf(stderr, "far side %g deg: err %.2g min eig %.3g verdict %d\n", psi, c.max_block_error, c.min_eig,
                c.verdict);
      CHECK_MSG(c.max_block_error < BLOCK_TOL, "%g deg: block error %.3g", psi, c.max_block_error);
      CHECK_MSG(s->stable_in_plane, "%g deg: the followed state is stable in the plane", psi);
      if (psi < 180.0) {
        CHECK_MSG(c.min_eig > 0.0 && c.verdict == 1, "%g deg: min eig %.3g, verdict %d", psi, c.min_eig, c.verdict);
        CHECK(s->stable_out_of_plane == 1 && s->stable);
      } else {
        CHECK_MSG(c.min_eig < 0.0 && c.verdict == 0, "%g deg: min eig %.3g, verdict %d", psi, c.min_eig, c.verdict);
        CHECK(s->stable_out_of_plane == 0 && !s->stable);
      }
    }
  }
  CHECK_MSG(crossed_ok, "the branch was followed past the axis");
  CHECK(s->tip_angle > 1.5);
  mscr_rod_free(rod);
  mscr_state_free(s);
  mscr_scratch_free(w);
}

/* The pinned branch of a stiff-root design at psi = 90 deg from B1 = 20 mT, up to the fold where it ends in the plane:
 * its out-of-plane verdicts along the way against the brute force on the pin's tangent space. The branch loses its
 * stability out of the plane before the in-plane fold (at K = 20: between 53.2 and 54.3 mT, the fold at 55.4 mT): the
 * pressed tip would slip sideways first. Both the verdict and the brute force see it. */
static void test_pinned_to_the_fold(void)
{
  const double phi[10] = {0.4, 1, 0, 1, 1, 0, 0, 1, 0, 0};
  const size_t k = 20;
  mscr_params p;
  params_for(&p, k);
  mscr_scratch *w = mscr_scratch_alloc(k);
  mscr_state *s = mscr_state_alloc(k), *pinned = mscr_state_alloc(k);
  mscr_rod *rod = make_rod(phi, 10, k);
  CHECK_STATUS(mscr_shape_solve(rod, 0.02, 90.0 * DEG, &p, w, s), MSCR_OK);
  const mscr_status st = mscr_contact_solve(rod, s, 0.08, &p, w, pinned);
  CHECK(st == MSCR_EFOLD);
  const double b_fold = pinned->field;
  int unstable_seen = 0, stable_seen = 0;
  for (int j = 0; j <= 8; j++) {
    const double b = 0.02 + (b_fold - 0.02) * (1.0 - pow(0.5, j));
    if (mscr_contact_solve(rod, s, b, &p, w, pinned) != MSCR_OK) continue;
    const comparison c = compare(rod, pinned);
    if (getenv("MSCR_TEST_VERBOSE"))
      fprintf(stderr, "pinned to the fold: %.6f T (fold %.6f): err %.2g min eig %.3g verdict %d\n", b, b_fold,
              c.max_block_error, c.min_eig, c.verdict);
    CHECK_MSG(c.max_block_error < BLOCK_TOL, "%g T: block error %.3g", b, c.max_block_error);
    CHECK_MSG((c.min_eig > 0.0) == (c.verdict == 1), "%g T: min eig %.3g, verdict %d", b, c.min_eig, c.verdict);
    CHECK(pinned->stable_out_of_plane == c.verdict);
    unstable_seen += !c.verdict;
    stable_seen += c.verdict;
  }
  CHECK(stable_seen > 0 && unstable_seen > 0);
  mscr_rod_free(rod);
  mscr_state_free(s);
  mscr_state_free(pinned);
  mscr_scratch_free(w);
}

int main(void)
{
  gsl_set_error_handler_off();
  const mscr_scheme schemes[] = {MSCR_SCHEME_PAPER, MSCR_SCHEME_SECOND_ORDER};
  for (size_t i = 0; i < sizeof schemes / sizeof schemes[0]; i++) {
    scheme_under_test = schemes[i];
    test_ramp_states();
    test_neutral_mode();
    test_far_side();
    test_pinned_to_the_fold();
  }
  return mscr_test_report("test_out_of_plane");
}
