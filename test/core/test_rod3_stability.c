/* The 3-D rod's energy and its stability verdict against brute force. The energy is written here again from its
 * definition (rotation matrices, the joints' rotation vectors by the matrix logarithm, the loads at the midpoints) and
 * its Hessian in the chart R_i exp([w_i]) (one w per link) taken by central second differences of it, in uniform,
 * linear and quadratic fields, at equilibria and away from them (a generic point of SO(3)^n, twisted, pinned with an
 * arbitrary force). The verdict is checked against the eigenvalues of that Hessian (on the pin's tangent space by an
 * orthonormal basis from GSL's QR), and against the planar solvers' verdict, stable_in_plane && stable_out_of_plane,
 * on the states of the planar stability tests rotated into 3-D at several azimuths. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_sort_vector.h>

#include "rod3_hessian.h"
#include "mscr/mscr_contact.h"
#include "mscr/mscr_material.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_rod3.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr_test.h"

/* ---- rotations, written here ----------------------------------------------------------------------------------- */

typedef double mat3[3][3];

static void mat_mul(mat3 a, mat3 b, mat3 out)
{
  mat3 r;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  memcpy(out, r, sizeof r);
}

static void rot_exp(const double w[3], mat3 r)
{
  const double t = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const double a = t > 1e-6 ? sin(t) / t : 1.0 - t * t / 6.0;
  const double b = t > 1e-6 ? (1.0 - cos(t)) / (t * t) : 0.5 - t * t / 24.0;
  const double k[3][3] = {{0.0, -w[2], w[1]}, {w[2], 0.0, -w[0]}, {-w[1], w[0], 0.0}};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double k2 = 0.0;
      for (int m = 0; m < 3; m++)
        k2 += k[i][m] * k[m][j];
      r[i][j] = (i == j ? 1.0 : 0.0) + a * k[i][j] + b * k2;
    }
}

/* The rotation vector of r (angle below pi). */
static void rot_log(mat3 r, double k[3])
{
  const double v[3] = {0.5 * (r[2][1] - r[1][2]), 0.5 * (r[0][2] - r[2][0]), 0.5 * (r[1][0] - r[0][1])};
  const double s = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), c = 0.5 * (r[0][0] + r[1][1] + r[2][2] - 1.0);
  const double t = atan2(s, c);
  const double f = s > 1e-12 ? t / s : 1.0 + s * s / 6.0;
  for (int i = 0; i < 3; i++)
    k[i] = f * v[i];
}

/* ---- fields ------------------------------------------------------------------------------------------------------ */

/* b(x) = b0 + G0 x + (1/2) T[x, x], T_rcd symmetric in c, d; g = G0 + T[., ., x]. T = 0 is a linear field. */
typedef struct {
  double b0[3], g0[9], t[27];
  double undefined_beyond; /* x beyond which the field is undefined (INFINITY: nowhere) */
} poly_field;

static int poly_eval(void *context, const double p[3], double b[3], double g[9])
{
  const poly_field *f = context;
  for (int r = 0; r < 3; r++) {
    b[r] = f->b0[r];
    for (int c = 0; c < 3; c++) {
      double tx = 0.0;
      for (int d = 0; d < 3; d++)
        tx += f->t[9 * r + 3 * c + d] * p[d];
      g[3 * r + c] = f->g0[3 * r + c] + tx;
      b[r] += (f->g0[3 * r + c] + 0.5 * tx) * p[c];
    }
  }
  return p[0] > f->undefined_beyond;
}

static unsigned long lcg = 12345;
static double uniform_random(void)
{
  lcg = lcg * 6364136223846793005UL + 1442695040888963407UL;
  return (double)(lcg >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

/* A field of strength about b [T] with a gradient of about b / 3 cm and (quadratic) a second derivative about
 * b / (3 cm)^2, random and fixed by the seed; the gradient is not symmetric (any g is the energy's). */
static void poly_random(poly_field *f, double b, int quadratic)
{
  const double l = 0.03;
  for (int i = 0; i < 3; i++)
    f->b0[i] = b * uniform_random();
  for (int i = 0; i < 9; i++)
    f->g0[i] = b / l * uniform_random();
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++)
      for (int d = c; d < 3; d++)
        f->t[9 * r + 3 * c + d] = f->t[9 * r + 3 * d + c] = quadratic ? b / (l * l) * uniform_random() : 0.0;
  f->undefined_beyond = INFINITY;
}

/* ---- the energy, written here ------------------------------------------------------------------------------------ */

typedef struct {
  const mscr_rod *rod;
  const mscr_field3 *field;
  const mscr_state3 *s;
  long *link;
  size_t n;
} lifted;

static void lifted_init(lifted *e, const mscr_rod *rod, const mscr_field3 *f, const mscr_state3 *s)
{
  e->rod = rod;
  e->field = f;
  e->s = s;
  e->link = malloc(rod->n_elements * sizeof *e->link);
  long l = -1;
  for (size_t i = 0; i < rod->n_elements; i++) {
    if (isfinite(rod->bending[i])) l++;
    e->link[i] = l;
  }
  e->n = (size_t)(l + 1);
}

/* The energy with link j turned by x[3 j ..] in its body frame (x NULL: none); tip receives the tip. */
static double lifted_energy(const lifted *e, const double *x, double tip[3])
{
  const mscr_rod *rod = e->rod;
  mat3 prev = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double energy = 0.0, p[3] = {rod->offset, 0.0, 0.0};
  for (size_t i = 0; i < rod->n_elements; i++) {
    const double *ri = e->s->rotation + 9 * i;
    mat3 r0 = {{ri[0], ri[1], ri[2]}, {ri[3], ri[4], ri[5]}, {ri[6], ri[7], ri[8]}}, pert, r;
    const double zero[3] = {0, 0, 0};
    rot_exp(x && e->link[i] >= 0 ? x + 3 * e->link[i] : zero, pert);
    mat_mul(r0, pert, r);
    const double len = i < rod->n_shaft ? rod->shaft_ds : rod->ds;
    if (isfinite(rod->bending[i])) {
      mat3 q;
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
          q[a][b] = prev[0][a] * r[0][b] + prev[1][a] * r[1][b] + prev[2][a] * r[2][b];
      double k[3];
      rot_log(q, k);
      const double ei = rod->bending[i];
      energy += (ei * (k[1] * k[1] + k[2] * k[2]) + 2.0 / 3.0 * ei * k[0] * k[0]) / (2.0 * len);
    }
    const double t[3] = {r[0][0], r[1][0], r[2][0]};
    const double mid[3] = {p[0] + 0.5 * len * t[0], p[1] + 0.5 * len * t[1], p[2] + 0.5 * len * t[2]};
    double b[3], g[9];
    if (e->field->eval(e->field->context, mid, b, g)) return NAN;
    energy -= rod->moment[i] * rod->ds * (t[0] * b[0] + t[1] * b[1] + t[2] * b[2]);
    for (int a = 0; a < 3; a++)
      p[a] += len * t[a];
    memcpy(prev, r, sizeof prev);
  }
  if (e->s->pinned) energy -= e->s->force[0] * p[0] + e->s->force[1] * p[1] + e->s->force[2] * p[2];
  if (tip) memcpy(tip, p, sizeof p);
  return energy;
}

/* The Hessian by central differences (step h) and the Jacobian of the tip (3 x m). */
static void lifted_hessian(const lifted *e, double h, gsl_matrix *hess, gsl_matrix *jac)
{
  const size_t m = 3 * e->n;
  double *x = calloc(m, sizeof *x);
  const double e0 = lifted_energy(e, x, NULL);
  for (size_t a = 0; a < m; a++) {
    double tp[3], tm[3];
    x[a] = h;
    const double ep = lifted_energy(e, x, tp);
    x[a] = -h;
    const double em = lifted_energy(e, x, tm);
    x[a] = 0.0;
    gsl_matrix_set(hess, a, a, (ep - 2.0 * e0 + em) / (h * h));
    for (int r = 0; r < 3; r++)
      gsl_matrix_set(jac, r, a, (tp[r] - tm[r]) / (2.0 * h));
    for (size_t b = a + 1; b < m; b++) {
      double v = 0.0;
      for (int sa = -1; sa <= 1; sa += 2)
        for (int sb = -1; sb <= 1; sb += 2) {
          x[a] = sa * h;
          x[b] = sb * h;
          v += sa * sb * lifted_energy(e, x, NULL);
        }
      x[a] = x[b] = 0.0;
      v /= 4.0 * h * h;
      gsl_matrix_set(hess, a, b, v);
      gsl_matrix_set(hess, b, a, v);
    }
  }
  free(x);
}

/* The two smallest eigenvalues of the Hessian, on the null space of the tip's Jacobian when pinned. */
static void smallest_eigenvalues(const gsl_matrix *hess, const gsl_matrix *jac, int pinned, double eig[2])
{
  const size_t m = hess->size1;
  gsl_matrix *a;
  if (pinned) {
    gsl_matrix *ct = gsl_matrix_alloc(m, 3), *q = gsl_matrix_alloc(m, m), *r = gsl_matrix_alloc(m, 3);
    gsl_vector *tau = gsl_vector_alloc(3);
    gsl_matrix_transpose_memcpy(ct, jac);
    gsl_linalg_QR_decomp(ct, tau);
    gsl_linalg_QR_unpack(ct, tau, q, r);
    /* The columns 3.. of Q span the Jacobian's null space (it has rank 3 at a bent state). */
    a = gsl_matrix_calloc(m - 3, m - 3);
    for (size_t i = 0; i < m - 3; i++)
      for (size_t j = 0; j < m - 3; j++) {
        double v = 0.0;
        for (size_t p = 0; p < m; p++)
          for (size_t s = 0; s < m; s++)
            v += gsl_matrix_get(q, p, 3 + i) * gsl_matrix_get(hess, p, s) * gsl_matrix_get(q, s, 3 + j);
        gsl_matrix_set(a, i, j, v);
      }
    gsl_matrix_free(ct);
    gsl_matrix_free(q);
    gsl_matrix_free(r);
    gsl_vector_free(tau);
  } else {
    a = gsl_matrix_alloc(m, m);
    gsl_matrix_memcpy(a, hess);
  }
  gsl_vector *eval = gsl_vector_alloc(a->size1);
  gsl_eigen_symm_workspace *ws = gsl_eigen_symm_alloc(a->size1);
  gsl_eigen_symm(a, eval, ws);
  gsl_eigen_symm_free(ws);
  gsl_sort_vector(eval);
  eig[0] = gsl_vector_get(eval, 0);
  eig[1] = eval->size > 1 ? gsl_vector_get(eval, 1) : INFINITY;
  gsl_vector_free(eval);
  gsl_matrix_free(a);
}

/* ---- one state against brute force ------------------------------------------------------------------------------- */

typedef struct {
  double energy_error; /* |E - E_here| / max(|E_here|, the joints' scale) */
  double error;        /* max |H - H_here| / max |H_here| */
  double eig[2];       /* the brute force's two smallest eigenvalues (on the pin's tangent space), over max |H| */
  int verdict;
} comparison;

static comparison compare(const mscr_rod *rod, const mscr_field3 *f, const mscr_state3 *s, mscr_rod3_work *w)
{
  comparison out = {0};
  lifted e;
  lifted_init(&e, rod, f, s);
  const size_t m = 3 * e.n;
  gsl_matrix *hess = gsl_matrix_alloc(m, m), *jac = gsl_matrix_alloc(3, m);
  lifted_hessian(&e, 1e-4, hess, jac);
  double *h = malloc(m * m * sizeof *h), *scratch = malloc(MSCR_ROD3_HESSIAN_WORK(rod->n_elements) * sizeof *h);
  const long links = mscr_rod3_hessian(rod, f, s, h, scratch);
  CHECK(links == (long)e.n);
  double scale = 0.0, err = 0.0;
  for (size_t a = 0; a < m; a++)
    for (size_t b = 0; b < m; b++) {
      scale = fmax(scale, fabs(gsl_matrix_get(hess, a, b)));
      err = fmax(err, fabs(gsl_matrix_get(hess, a, b) - h[a * m + b]));
    }
  out.error = err / scale;
  const double here = lifted_energy(&e, NULL, NULL), there = mscr_rod3_energy(rod, f, s);
  out.energy_error = fabs(there - here) / fmax(fabs(here), 1e-12);
  smallest_eigenvalues(hess, jac, s->pinned, out.eig);
  out.eig[0] /= scale;
  out.eig[1] /= scale;
  double pivot;
  out.verdict = mscr_rod3_stability(rod, f, s, w, &pivot);
  free(h);
  free(scratch);
  gsl_matrix_free(hess);
  gsl_matrix_free(jac);
  free(e.link);
  return out;
}

/* ------------------------------------------------------------------------------------------------------------------ */

static const double OPTIMUM[10] = MSCR_TEST_DEFAULT_DESIGN;
static const double UNIFORM[10] = {0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2};
static const double TIP_MAGNET[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
static const double SOFT_ROOT[10] = {0.4, 0.4, 0.3, 0.3, 0.2, 0.2, 0.1, 0.1, 0, 0};
static const double STIFF_ROOT[10] = {0.4, 1, 0, 1, 1, 0, 0, 1, 0, 0};
static const double MAGNETS[10] = {0, 0.1, 0, 0.1, 0, 0.1, 0, 0.1, 0, 1};

/* A rod of the design, K elements, in the scheme; advanced by `advance` [m] on a default shaft (rigid or soft). */
static mscr_rod *make_rod(const double *phi, size_t k, mscr_scheme scheme, double advance, int rigid_shaft)
{
  mscr_material m;
  mscr_params p;
  mscr_material_default(&m);
  mscr_params_default(&p);
  p.elements = k;
  p.scheme = scheme;
  mscr_rod *rod = NULL, *advanced = NULL;
  if (mscr_rod_from_design(&m, phi, 10, &p, &rod, NULL, 0) != MSCR_OK) exit(EXIT_FAILURE);
  if (advance == 0.0) return rod;
  mscr_shaft shaft;
  mscr_shaft_default(&shaft, &m);
  shaft.rigid = rigid_shaft;
  if (mscr_rod_advance(rod, &shaft, advance, &advanced, NULL, 0) != MSCR_OK) exit(EXIT_FAILURE);
  mscr_rod_free(rod);
  return advanced;
}

/* ------------------------------------------------------------------------------------------------------------------ */

/* Turn every link of s by a random rotation of about `size` rad (rigid joints stay rigid). */
static void perturb(const mscr_rod *rod, mscr_state3 *s, double size)
{
  double w[3] = {0, 0, 0};
  for (size_t i = 0; i < rod->n_elements; i++) {
    if (isfinite(rod->bending[i]))
      for (int a = 0; a < 3; a++)
        w[a] = size * uniform_random();
    mat3 e, r = {{0}};
    rot_exp(w, e);
    double *ri = s->rotation + 9 * i;
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        r[a][b] = ri[3 * a] * e[0][b] + ri[3 * a + 1] * e[1][b] + ri[3 * a + 2] * e[2][b];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        ri[3 * a + b] = r[a][b];
  }
}

/* Rods of both schemes (rigid magnets, a soft and a rigid shaft) at planar states in 3-D, then turned away from them
 * (twisted and bent out of any plane, or by 1e-4 rad only, where the joints' series hold) in uniform, linear and
 * quadratic fields, free and pinned with an arbitrary force: the Hessian is the brute force's to 1e-6 of its largest
 * entry, the energy to rounding, and the verdict is the sign of the smallest eigenvalue. */
static void test_hessian(void)
{
  const size_t k = 10;
  const struct {
    const double *phi;
    mscr_scheme scheme;
    double advance;
    int rigid_shaft;
  } rods[] = {{OPTIMUM, MSCR_SCHEME_PAPER, 0.0, 0},
              {MAGNETS, MSCR_SCHEME_PAPER, 0.0, 0},
              {STIFF_ROOT, MSCR_SCHEME_SECOND_ORDER, 0.0, 0},
              {OPTIMUM, MSCR_SCHEME_SECOND_ORDER, 0.004, 0},
              {TIP_MAGNET, MSCR_SCHEME_PAPER, 0.005, 1}};
  size_t compared = 0, stable = 0, unstable = 0;
  for (size_t r = 0; r < sizeof rods / sizeof rods[0]; r++) {
    mscr_rod *rod = make_rod(rods[r].phi, k, rods[r].scheme, rods[r].advance, rods[r].rigid_shaft);
    const size_t n = rod->n_elements;
    mscr_params p;
    mscr_params_default(&p);
    p.elements = k;
    p.scheme = rods[r].scheme;
    mscr_scratch *sw = mscr_scratch_alloc(n);
    mscr_state *planar = mscr_state_alloc(n);
    mscr_state3 *s = mscr_state3_alloc(n, mscr_space_centerline_points(rod));
    mscr_rod3_work *w = mscr_rod3_work_alloc(n);
    CHECK_STATUS(mscr_shape_solve(rod, 0.03, 120.0 * DEG, &p, sw, planar), MSCR_OK);
    for (int field = 0; field < 3; field++)
      for (int away = 0; away < 3; away++)
        for (int pinned = 0; pinned < 2; pinned++) {
          poly_field pf;
          poly_random(&pf, 0.03, field == 2);
          if (field == 0) memset(pf.g0, 0, sizeof pf.g0);
          const mscr_field3 f = {poly_eval, &pf};
          mscr_state3_from_planar(rod, planar, 0.7, s);
          if (away == 1) perturb(rod, s, 0.3);
          if (away == 2) {
            mscr_state3_straight(rod, s);
            perturb(rod, s, 1e-4);
          }
          s->pinned = pinned;
          for (int a = 0; a < 3; a++)
            s->force[a] = pinned ? 2e-3 * uniform_random() : 0.0;
          const comparison c = compare(rod, &f, s, w);
          if (getenv("MSCR_TEST_VERBOSE"))
            fprintf(stderr, "rod %zu field %d away %d pinned %d: error %.2g energy %.2g eig %.3g %.3g verdict %d\n", r,
                    field, away, pinned, c.error, c.energy_error, c.eig[0], c.eig[1], c.verdict);
          CHECK_MSG(c.error < 1e-6, "rod %zu field %d away %d pinned %d: Hessian error %.3g", r, field, away, pinned,
                    c.error);
          CHECK_MSG(c.energy_error < 1e-12, "energy error %.3g", c.energy_error);
          if (fabs(c.eig[0]) > 1e-6) {
            CHECK_MSG(c.verdict == (c.eig[0] > 0.0), "rod %zu field %d away %d pinned %d: eig %.3g, verdict %d", r,
                      field, away, pinned, c.eig[0], c.verdict);
            stable += c.verdict == 1;
            unstable += c.verdict == 0;
          }
          compared++;
        }
    mscr_rod3_work_free(w);
    mscr_state3_free(s);
    mscr_state_free(planar);
    mscr_scratch_free(sw);
    mscr_rod_free(rod);
  }
  CHECK(compared == 90);
  CHECK_MSG(stable >= 10 && unstable >= 10, "%zu stable, %zu unstable", stable, unstable);
}

/* ---- the verdict against the planar solvers' ---------------------------------------------------------------- */

/* The planar state turned about the clamp's axis by alpha: R_i = Rx(alpha) Rz(theta_i) Rx(-alpha), the rotation of
 * the whole equilibrium that the energy does not see (the clamp's joint untwisted), as mscr_state3_from_planar makes
 * it; checked here against that product, written out. */
static void turned_state(const mscr_rod *rod, const mscr_state *planar, double alpha, mscr_state3 *s)
{
  mscr_state3_from_planar(rod, planar, alpha, s);
  const double c = cos(alpha), sn = sin(alpha);
  const double rx[9] = {1, 0, 0, 0, c, -sn, 0, sn, c};
  double worst = 0.0;
  for (size_t i = 0; i < rod->n_elements; i++) {
    const double ct = cos(planar->theta[i]), st = sin(planar->theta[i]);
    const double rz[9] = {ct, -st, 0, st, ct, 0, 0, 0, 1};
    double t[9], r[9];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        t[3 * a + b] = rx[3 * a] * rz[b] + rx[3 * a + 1] * rz[3 + b] + rx[3 * a + 2] * rz[6 + b];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) {
        r[3 * a + b] = t[3 * a] * rx[3 * b] + t[3 * a + 1] * rx[3 * b + 1] + t[3 * a + 2] * rx[3 * b + 2];
        worst = fmax(worst, fabs(r[3 * a + b] - s->rotation[9 * i + 3 * a + b]));
      }
  }
  CHECK_MSG(worst <= 1e-15, "mscr_state3_from_planar is %.3g from Rx Rz Rx^T", worst);
}

typedef struct {
  size_t states, stable, unstable, pinned, neutral, disagree;
} tally;

/* The planar state in 3-D at several azimuths, in the uniform field turned with it: the verdict is the planar
 * solvers' stable_in_plane && stable_out_of_plane. */
static void agree(const mscr_rod *rod, const mscr_state *planar, mscr_rod3_work *w, mscr_state3 *s, tally *t,
                  const char *what)
{
  const double azimuths[] = {0.0, 0.9, -2.3};
  CHECK(planar->stable_out_of_plane >= 0);
  for (size_t a = 0; a < sizeof azimuths / sizeof azimuths[0]; a++) {
    mscr_field3_uniform u;
    mscr_space_field_vector(planar->field, planar->field_angle, azimuths[a], u.b);
    const mscr_field3 f = {mscr_field3_uniform_eval, &u};
    turned_state(rod, planar, azimuths[a], s);
    double pivot;
    const int v = mscr_rod3_stability(rod, &f, s, w, &pivot);
    const int expected = planar->stable_in_plane && planar->stable_out_of_plane;
    CHECK_MSG(v == expected, "%s, %g T at %g deg, azimuth %g: verdict %d (pivot %.3g), planar %d (in %d, out %d)", what,
              planar->field, planar->field_angle / DEG, azimuths[a], v, pivot, expected, planar->stable_in_plane,
              planar->stable_out_of_plane);
    CHECK(v == 1 ? pivot > 0.0 : pivot <= 0.0);
    t->states++;
    t->stable += v == 1;
    t->unstable += v == 0;
    t->pinned += planar->pinned;
    t->neutral += !planar->pinned && fabs(sin(planar->field_angle)) < 1e-12 && planar->tip_angle != 0.0;
    t->disagree += v != expected;
  }
}

static void test_planar_verdicts(mscr_scheme scheme)
{
  const size_t k = 20;
  tally t = {0};
  mscr_params p;
  mscr_params_default(&p);
  p.elements = k;
  p.scheme = scheme;
  /* Ramp states and the pinned states pressed from them (the designs of the planar stability tests), on the plain
   * rod and advanced on a soft and on a rigid shaft. */
  const double *designs[] = {OPTIMUM, UNIFORM, TIP_MAGNET, SOFT_ROOT, STIFF_ROOT, MAGNETS};
  const double fields[] = {0.01, 0.045, 0.08};
  const double angles[] = {0.0, 30.0, 90.0, 150.0, 180.0, -120.0};
  const struct {
    double advance;
    int rigid;
  } shafts[] = {{0.0, 0}, {0.004, 0}, {0.005, 1}};
  for (size_t sh = 0; sh < sizeof shafts / sizeof shafts[0]; sh++)
    for (size_t d = 0; d < sizeof designs / sizeof designs[0]; d++) {
      if (sh > 0 && d > 1) continue;
      mscr_rod *rod = make_rod(designs[d], k, scheme, shafts[sh].advance, shafts[sh].rigid);
      const size_t n = rod->n_elements;
      mscr_scratch *sw = mscr_scratch_alloc(n);
      mscr_state *s1 = mscr_state_alloc(n), *s2 = mscr_state_alloc(n);
      mscr_state3 *s = mscr_state3_alloc(n, mscr_space_centerline_points(rod));
      mscr_rod3_work *w = mscr_rod3_work_alloc(n);
      for (size_t f = 0; f < sizeof fields / sizeof fields[0]; f++)
        for (size_t a = 0; a < sizeof angles / sizeof angles[0]; a++) {
          CHECK_STATUS(mscr_shape_solve(rod, fields[f], angles[a] * DEG, &p, sw, s1), MSCR_OK);
          agree(rod, s1, w, s, &t, "ramp");
          if (fields[f] < 0.08 && mscr_contact_solve(rod, s1, 0.08, &p, sw, s2) == MSCR_OK)
            agree(rod, s2, w, s, &t, "pinned");
        }
      mscr_rod3_work_free(w);
      mscr_state3_free(s);
      mscr_state_free(s1);
      mscr_state_free(s2);
      mscr_scratch_free(sw);
      mscr_rod_free(rod);
    }
  /* The far side: bent upward at 150 deg, the field turned in the plane past the axis (unstable out of the plane
   * from 180 deg on), every degree. */
  {
    mscr_rod *rod = make_rod(OPTIMUM, k, scheme, 0.0, 0);
    mscr_scratch *sw = mscr_scratch_alloc(k);
    mscr_state *s1 = mscr_state_alloc(k);
    mscr_state3 *s = mscr_state3_alloc(k, mscr_space_centerline_points(rod));
    mscr_rod3_work *w = mscr_rod3_work_alloc(k);
    CHECK_STATUS(mscr_shape_solve(rod, 0.05, 150.0 * DEG, &p, sw, s1), MSCR_OK);
    size_t followed = 0;
    for (double psi = 151.0; psi <= 200.0; psi += 1.0) {
      if (mscr_shape_continue(rod, s1, 0.05, psi * DEG, &p, sw, s1) != MSCR_OK) break;
      agree(rod, s1, w, s, &t, "far side");
      followed++;
    }
    CHECK(followed == 50);
    mscr_rod3_work_free(w);
    mscr_state3_free(s);
    mscr_state_free(s1);
    mscr_scratch_free(sw);
    mscr_rod_free(rod);
  }
  /* The pinned branch of the stiff-root design at 90 deg up to its fold: unstable out of the plane before it. */
  {
    mscr_rod *rod = make_rod(STIFF_ROOT, k, scheme, 0.0, 0);
    mscr_scratch *sw = mscr_scratch_alloc(k);
    mscr_state *s1 = mscr_state_alloc(k), *s2 = mscr_state_alloc(k);
    mscr_state3 *s = mscr_state3_alloc(k, mscr_space_centerline_points(rod));
    mscr_rod3_work *w = mscr_rod3_work_alloc(k);
    CHECK_STATUS(mscr_shape_solve(rod, 0.02, 90.0 * DEG, &p, sw, s1), MSCR_OK);
    CHECK_STATUS(mscr_contact_solve(rod, s1, 0.08, &p, sw, s2), MSCR_EFOLD);
    const double b_fold = s2->field;
    for (int j = 0; j <= 8; j++) {
      const double b = 0.02 + (b_fold - 0.02) * (1.0 - pow(0.5, j));
      if (mscr_contact_solve(rod, s1, b, &p, sw, s2) == MSCR_OK) agree(rod, s2, w, s, &t, "to the fold");
    }
    mscr_rod3_work_free(w);
    mscr_state3_free(s);
    mscr_state_free(s1);
    mscr_state_free(s2);
    mscr_scratch_free(sw);
    mscr_rod_free(rod);
  }
  if (getenv("MSCR_TEST_VERBOSE"))
    fprintf(stderr, "scheme %d: %zu states (%zu stable, %zu unstable, %zu pinned, %zu neutral), %zu disagree\n",
            (int)scheme, t.states, t.stable, t.unstable, t.pinned, t.neutral, t.disagree);
  CHECK_MSG(t.states >= 500 && t.unstable >= 60 && t.pinned >= 100 && t.neutral >= 20,
            "%zu states, %zu unstable, %zu pinned, %zu neutral", t.states, t.unstable, t.pinned, t.neutral);
}

/* The field along the axis past buckling: the rotation of the bent rod about the axis is an exact zero eigenvalue of
 * the brute force's Hessian, the rest of its spectrum is positive, and the verdict excludes it (stable). Turned a
 * little off the axis the symmetry is gone, and the planar model's state bent to the far side is unstable. */
static void test_neutral_mode(void)
{
  const size_t k = 10;
  mscr_rod *rod = make_rod(OPTIMUM, k, MSCR_SCHEME_SECOND_ORDER, 0.0, 0);
  mscr_params p;
  mscr_params_default(&p);
  p.elements = k;
  p.scheme = MSCR_SCHEME_SECOND_ORDER;
  mscr_scratch *sw = mscr_scratch_alloc(k);
  mscr_state *planar = mscr_state_alloc(k);
  mscr_state3 *s = mscr_state3_alloc(k, mscr_space_centerline_points(rod));
  mscr_rod3_work *w = mscr_rod3_work_alloc(k);
  CHECK_STATUS(mscr_shape_solve(rod, 0.045, M_PI, &p, sw, planar), MSCR_OK);
  CHECK(planar->tip_angle > 1.0 && planar->stable);
  mscr_field3_uniform u;
  mscr_space_field_vector(planar->field, planar->field_angle, 0.9, u.b);
  const mscr_field3 f = {mscr_field3_uniform_eval, &u};
  turned_state(rod, planar, 0.9, s);
  comparison c = compare(rod, &f, s, w);
  CHECK_MSG(c.error < 1e-6, "Hessian error %.3g", c.error);
  CHECK_MSG(fabs(c.eig[0]) < 1e-6 && c.eig[1] > 1e-3, "eigenvalues %.3g, %.3g", c.eig[0], c.eig[1]);
  CHECK(c.verdict == 1);
  /* Off the axis by 1 deg, continued from there: bent the other way, unstable. */
  CHECK_STATUS(mscr_shape_continue(rod, planar, 0.045, M_PI + DEG, &p, sw, planar), MSCR_OK);
  CHECK(planar->stable_in_plane && !planar->stable_out_of_plane);
  mscr_space_field_vector(planar->field, planar->field_angle, 0.9, u.b);
  turned_state(rod, planar, 0.9, s);
  c = compare(rod, &f, s, w);
  CHECK_MSG(c.error < 1e-6 && c.eig[0] < -1e-6 && c.verdict == 0, "error %.3g, eigenvalue %.3g, verdict %d", c.error,
            c.eig[0], c.verdict);
  mscr_rod3_work_free(w);
  mscr_state3_free(s);
  mscr_state_free(planar);
  mscr_scratch_free(sw);
  mscr_rod_free(rod);
}

/* Equilibria of the 3-D solvers in linear and quadratic fields (the field's change along the rod bends it out of
 * every plane and twists it), free and pinned: the verdict is the sign of the brute force's smallest eigenvalue (on the
 * pin's tangent space), and the solvers carry it. */
static void test_solver_states(void)
{
  const size_t k = 10;
  size_t compared = 0;
  const mscr_scheme schemes[] = {MSCR_SCHEME_PAPER, MSCR_SCHEME_SECOND_ORDER};
  for (size_t sc = 0; sc < 2; sc++)
    for (int quadratic = 0; quadratic < 2; quadratic++)
      for (int trial = 0; trial < 3; trial++) {
        mscr_rod *rod = make_rod(trial == 2 ? MAGNETS : OPTIMUM, k, schemes[sc], trial == 1 ? 0.004 : 0.0, 0);
        const size_t n = rod->n_elements;
        mscr_params p;
        mscr_params_default(&p);
        p.elements = k;
        p.scheme = schemes[sc];
        mscr_state3 *s = mscr_state3_alloc(n, mscr_space_centerline_points(rod));
        mscr_state3 *pinned = mscr_state3_alloc(n, mscr_space_centerline_points(rod));
        mscr_rod3_work *w = mscr_rod3_work_alloc(n);
        poly_field pf, stronger;
        poly_random(&pf, 0.02, quadratic);
        stronger = pf;
        for (int a = 0; a < 3; a++)
          stronger.b0[a] *= 2.0;
        const mscr_field3 f = {poly_eval, &pf}, f2 = {poly_eval, &stronger};
        char why[256] = "";
        const mscr_status st = mscr_rod3_solve(rod, &f, NULL, NULL, &p, w, s, why, sizeof why);
        CHECK_MSG(st == MSCR_OK, "solve: %s", why);
        if (st == MSCR_OK) {
          comparison c = compare(rod, &f, s, w);
          if (getenv("MSCR_TEST_VERBOSE"))
            fprintf(stderr, "solver %zu %d %d: error %.2g eig %.3g %.3g verdict %d (the solver's %d)\n", sc, quadratic,
                    trial, c.error, c.eig[0], c.eig[1], c.verdict, s->stable);
          CHECK_MSG(c.error < 1e-6, "Hessian error %.3g", c.error);
          CHECK(fabs(c.eig[0]) > 1e-6 && c.verdict == (c.eig[0] > 0.0) && s->stable == c.verdict);
          compared++;
          if (mscr_rod3_contact(rod, &f2, s, &f, &p, w, pinned, why, sizeof why) == MSCR_OK) {
            c = compare(rod, &f2, pinned, w);
            if (getenv("MSCR_TEST_VERBOSE"))
              fprintf(stderr, "  pinned: error %.2g eig %.3g %.3g verdict %d (the solver's %d)\n", c.error, c.eig[0],
                      c.eig[1], c.verdict, pinned->stable);
            CHECK_MSG(c.error < 1e-6, "pinned: Hessian error %.3g", c.error);
            CHECK(fabs(c.eig[0]) > 1e-6 && c.verdict == (c.eig[0] > 0.0) && pinned->stable == c.verdict);
            compared++;
          }
        }
        mscr_rod3_work_free(w);
        mscr_state3_free(s);
        mscr_state3_free(pinned);
        mscr_rod_free(rod);
      }
  CHECK_MSG(compared >= 18, "%zu states compared", compared);
}

/* A field undefined beyond some x: the energy is NaN and the verdict -1 with a NaN pivot when an element's midpoint
 * lies there, or a point of the differences of its gradient; a work too small or a state of another rod is -1. */
static void test_undefined(void)
{
  const size_t k = 10;
  mscr_rod *rod = make_rod(OPTIMUM, k, MSCR_SCHEME_PAPER, 0.0, 0);
  mscr_state3 *s = mscr_state3_alloc(k, mscr_space_centerline_points(rod));
  mscr_state3 *other = mscr_state3_alloc(k + 1, k + 2);
  mscr_rod3_work *w = mscr_rod3_work_alloc(k), *small = mscr_rod3_work_alloc(k - 1);
  mscr_state3_straight(rod, s);
  poly_field pf;
  poly_random(&pf, 0.03, 1);
  const mscr_field3 f = {poly_eval, &pf};
  double pivot = 0.0;
  /* Defined everywhere: a number. */
  CHECK(isfinite(mscr_rod3_energy(rod, &f, s)));
  CHECK(mscr_rod3_stability(rod, &f, s, w, &pivot) >= 0 && isfinite(pivot));
  /* Undefined beyond the last midpoint: */
  pf.undefined_beyond = rod->length - 0.6 * rod->ds;
  CHECK(isnan(mscr_rod3_energy(rod, &f, s)));
  CHECK(mscr_rod3_stability(rod, &f, s, w, &pivot) == -1 && isnan(pivot));
  /* Defined at every midpoint, not a step beyond the last (the differences of its gradient reach there). */
  pf.undefined_beyond = rod->length - 0.5 * rod->ds + 0.5 * MSCR_ROD3_FIELD_STEP * rod->length;
  CHECK(isfinite(mscr_rod3_energy(rod, &f, s)));
  CHECK(mscr_rod3_stability(rod, &f, s, w, &pivot) == -1);
  pf.undefined_beyond = INFINITY;
  CHECK(mscr_rod3_stability(rod, &f, s, small, &pivot) == -1);
  CHECK(mscr_rod3_stability(rod, &f, other, w, &pivot) == -1);
  CHECK(mscr_rod3_stability(rod, &f, s, w, NULL) >= 0);
  mscr_rod3_work_free(w);
  mscr_rod3_work_free(small);
  mscr_state3_free(s);
  mscr_state3_free(other);
  mscr_rod_free(rod);
}

int main(void)
{
  gsl_set_error_handler_off();
  test_hessian();
  test_neutral_mode();
  test_solver_states();
  test_undefined();
  test_planar_verdicts(MSCR_SCHEME_PAPER);
  test_planar_verdicts(MSCR_SCHEME_SECOND_ORDER);
  return mscr_test_report("test_rod3_stability");
}
