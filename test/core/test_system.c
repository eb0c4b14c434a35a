/* The navigation system against truth: the reader takes the format and refuses every malformed file with a sentence
 * naming the file, the key and the line; the forward model is the closed form of a dipole, of the interior terms and
 * of a quadrupole, minus the gradient of the multipole potential at every order, superposes, and its gradient is the
 * field's finite differences, symmetric with zero trace; the backward model reproduces the field to 1e-12 T, is of
 * least norm (against an independent solve), finds currents within the limits whenever a brute-force search over the
 * current box does, and refuses beyond them with the largest field; the largest field along a direction is the best
 * vertex of the linear programme (enumerated), never below a field the box makes, and with a power limit the best t
 * on a fine grid. */
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_system.h"
#include "mscr_test.h"
#include "system_private.h"

#define CHECK_WHY(text, needle)                                                                                       \
  do {                                                                                                                \
    mscr_test_checks++;                                                                                               \
    if (!strstr((text), (needle))) {                                                                                  \
      mscr_test_failures++;                                                                                           \
      fprintf(stderr, "%s:%d: reason \"%s\" does not mention \"%s\"\n", __FILE__, __LINE__, (text), (needle));       \
    }                                                                                                                 \
  } while (0)

/* ---------------------------------------------------------------------------------------------------------------- */
/* Helpers: random numbers, vectors, building calibration texts */

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;

static double uniform(double lo, double hi)
{
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return lo + (hi - lo) * ((double)(rng_state >> 11) / 9007199254740992.0);
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static double norm3(const double a[3]) { return sqrt(dot3(a, a)); }

static void random_unit(double u[3])
{
  do {
    for (int i = 0; i < 3; i++) u[i] = uniform(-1.0, 1.0);
  } while (norm3(u) < 0.1 || norm3(u) > 1.0);
  const double n = norm3(u);
  for (int i = 0; i < 3; i++) u[i] /= n;
}

/* A source of a test calibration. */
typedef struct {
  int coil;       /* index into the coil list */
  int exterior;   /* B_Coeff */
  size_t order;   /* coefficients */
  double coeff[8];
  double dir[3];
  double pos[3];
} tsrc;

typedef struct {
  char *text;
  size_t n, cap;
} buffer;

static void put(buffer *b, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  char line[1024];
  int n = vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  if (b->n + (size_t)n + 1 > b->cap) {
    b->cap = 2 * (b->n + (size_t)n + 1);
    b->text = realloc(b->text, b->cap);
  }
  memcpy(b->text + b->n, line, (size_t)n + 1);
  b->n += (size_t)n;
}

/* The text of a calibration of the named coils (in Coil_List order) and their sources, workspace +-ws. */
static char *calibration_text(const char *const *coils, size_t n_coils, const tsrc *src, size_t n_src, double ws)
{
  buffer b = {NULL, 0, 0};
  put(&b, "System_Name: test_system\nCoil_List:\n");
  for (size_t c = 0; c < n_coils; c++) put(&b, "  - %s\n", coils[c]);
  /* Blocks in the reverse order of Coil_List: the list, not the file, orders the currents. */
  for (size_t c = n_coils; c-- > 0;) {
    put(&b, "%s:\n  Source_List:\n", coils[c]);
    for (size_t k = 0; k < n_src; k++)
      if (src[k].coil == (int)c) put(&b, "    - Src_%zu\n", k);
    for (size_t k = 0; k < n_src; k++) {
      if (src[k].coil != (int)c) continue;
      const tsrc *s = &src[k];
      put(&b, "  Src_%zu:\n    %s: ~\n    %s:\n", k, s->exterior ? "A_Coeff" : "B_Coeff",
          s->exterior ? "B_Coeff" : "A_Coeff");
      for (size_t n = 0; n < s->order; n++) put(&b, "      - %.17g\n", s->coeff[n]);
      put(&b, "    Source_Direction: [%.17g, %.17g, %.17g]\n", s->dir[0], s->dir[1], s->dir[2]);
      put(&b, "    Source_Position: [%.17g, %.17g, %.17g]\n", s->pos[0], s->pos[1], s->pos[2]);
    }
  }
  put(&b, "Workspace_Dimensions: [[%.17g, %.17g], [%.17g, %.17g], [%.17g, %.17g]]\n", -ws, ws, -ws, ws, -ws, ws);
  return b.text;
}

static mscr_system *parse(const char *cal, const char *lim)
{
  char why[512] = "";
  mscr_system *s = NULL;
  mscr_status st =
      mscr_system_parse(cal, strlen(cal), "cal.yaml", lim, lim ? strlen(lim) : 0, "lim.yaml", &s, why, sizeof why);
  CHECK_MSG(st == MSCR_OK && s, "parse: %s", why);
  return s;
}

/* A limits text of n coils with one limit each, and the power part when p_max > 0. */
static char *limits_text(size_t n, const double *max_current, const double *resistance, double p_max)
{
  buffer b = {NULL, 0, 0};
  put(&b, "max_currents: [");
  for (size_t k = 0; k < n; k++) put(&b, "%s%.17g", k ? ", " : "", max_current[k]);
  put(&b, "]\n");
  if (p_max > 0.0) {
    put(&b, "coil_resistances: [");
    for (size_t k = 0; k < n; k++) put(&b, "%s%.17g", k ? ", " : "", resistance[k]);
    put(&b, "]\nmax_power: %.17g\n", p_max);
  }
  return b.text;
}

static const char *const COILS[] = {"Coil_0", "Coil_1", "Coil_2", "Coil_3", "Coil_4",
                                    "Coil_5", "Coil_6", "Coil_7", "Coil_8", "Coil_9"};

/* n random dipole coils around the origin at 0.15 to 0.25 m, of coefficients making about 0.1 to 1 mT/A there. */
static char *random_dipoles(size_t n, tsrc *src)
{
  for (size_t k = 0; k < n; k++) {
    double u[3];
    random_unit(u);
    const double r = uniform(0.15, 0.25);
    src[k] = (tsrc){.coil = (int)k, .exterior = 1, .order = 1};
    src[k].coeff[0] = uniform(0.5, 1.0) * 1e-3 * r * r * r / 2.0 * (uniform(0, 1) < 0.5 ? -1.0 : 1.0);
    random_unit(src[k].dir);
    for (int i = 0; i < 3; i++) src[k].pos[i] = r * u[i];
  }
  return calibration_text(COILS, n, src, n, 0.05);
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* The forward model */

/* The dipole's closed form: B = c (3 (z.r) r / r^5 - z / r^3), dB_i/dr_j = 3c/r^5 ((z.r) d_ij + z_i r_j + r_i z_j -
 * 5 (z.r) r_i r_j / r^2). */
static void dipole(double c, const double z[3], const double s[3], const double p[3], double b[3], double g[3][3])
{
  const double r[3] = {p[0] - s[0], p[1] - s[1], p[2] - s[2]};
  const double rr = norm3(r), zr = dot3(z, r);
  for (int i = 0; i < 3; i++) {
    b[i] = c * (3.0 * zr * r[i] / pow(rr, 5) - z[i] / pow(rr, 3));
    for (int j = 0; j < 3; j++)
      g[i][j] = 3.0 * c / pow(rr, 5) *
                (zr * (i == j) + z[i] * r[j] + r[i] * z[j] - 5.0 * zr * r[i] * r[j] / (rr * rr));
  }
}

/* The full 3 x 3 gradient from the five rows (symmetric, trace zero). */
static void unpack(const double g5[5], double g[3][3])
{
  g[0][0] = g5[0], g[0][1] = g5[1], g[0][2] = g5[2];
  g[1][0] = g5[1], g[1][1] = g5[3], g[1][2] = g5[4];
  g[2][0] = g5[2], g[2][1] = g5[4], g[2][2] = -g5[0] - g5[3];
}

static void test_dipole_closed_form(void)
{
  /* An axis given unnormalised: the reader normalises it. */
  tsrc src = {.coil = 0, .exterior = 1, .order = 1, .coeff = {2.5e-6}, .dir = {1.0, 2.0, 2.0},
              .pos = {0.1, -0.2, 0.05}};
  char *cal = calibration_text(COILS, 1, &src, 1, 0.05);
  mscr_system *s = parse(cal, NULL);
  free(cal);
  if (!s) return;
  const double z[3] = {1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0};
  double worst_b = 0.0, worst_g = 0.0;
  for (int trial = 0; trial < 200; trial++) {
    double p[3] = {uniform(-0.1, 0.1), uniform(-0.1, 0.1), uniform(-0.1, 0.1)};
    const double current = uniform(-10.0, 10.0);
    double b[3], g5[5], g[3][3], bt[3], gt[3][3];
    mscr_system_field(s, p, &current, b, g5);
    unpack(g5, g);
    dipole(current * 2.5e-6, z, src.pos, p, bt, gt);
    for (int i = 0; i < 3; i++) {
      worst_b = fmax(worst_b, fabs(b[i] - bt[i]) / norm3(bt));
      for (int j = 0; j < 3; j++) worst_g = fmax(worst_g, fabs(g[i][j] - gt[i][j]) / fabs(gt[0][0] + 1e-30));
    }
    double gtn = 0.0;
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) gtn = fmax(gtn, fabs(gt[i][j]));
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) CHECK_NEAR(g[i][j], gt[i][j], 1e-12 * gtn);
  }
  CHECK_MSG(worst_b < 1e-13, "dipole field: relative error %g", worst_b);
  /* On the axis at distance d: 2 c / d^3 along z. */
  double p[3], b[3];
  const double one = 1.0, d = 0.3;
  for (int i = 0; i < 3; i++) p[i] = src.pos[i] + d * z[i];
  mscr_system_field(s, p, &one, b, NULL);
  for (int i = 0; i < 3; i++) CHECK_NEAR(b[i], 2.0 * 2.5e-6 / (d * d * d) * z[i], 1e-15);
  /* At the source itself the field is undefined. */
  mscr_system_field(s, src.pos, &one, b, NULL);
  CHECK(isnan(b[0]) && isnan(b[1]) && isnan(b[2]));
  (void)worst_g;
  mscr_system_free(s);
}

/* The interior terms n = 1 (uniform -c z) and n = 2 (B = -c (3 (z.r) z - r), G = -c (3 z z^T - I)), also at the
 * source itself; and an exterior quadrupole, psi = c (3 (z.r)^2 - r^2) / (2 r^5). */
static void test_interior_and_quadrupole(void)
{
  const double z0[3] = {0.0, 0.6, 0.8};
  tsrc src[3] = {
      {.coil = 0, .exterior = 0, .order = 1, .coeff = {0.01}, .dir = {0.0, 0.6, 0.8}, .pos = {0.01, 0.02, 0.03}},
      {.coil = 1, .exterior = 0, .order = 2, .coeff = {0.0, 0.5}, .dir = {0.0, 0.6, 0.8}, .pos = {0.01, 0.02, 0.03}},
      {.coil = 2, .exterior = 1, .order = 2, .coeff = {0.0, 3e-7}, .dir = {0.0, 0.6, 0.8}, .pos = {0.2, 0.2, 0.2}},
  };
  char *cal = calibration_text(COILS, 3, src, 3, 0.05);
  mscr_system *s = parse(cal, NULL);
  free(cal);
  if (!s) return;
  for (int trial = 0; trial < 100; trial++) {
    double p[3] = {uniform(-0.1, 0.1), uniform(-0.1, 0.1), uniform(-0.1, 0.1)};
    if (trial == 0) memcpy(p, src[0].pos, sizeof p);
    const double r[3] = {p[0] - 0.01, p[1] - 0.02, p[2] - 0.03};
    const double zr = dot3(z0, r);
    double b[3], g5[5], g[3][3];
    /* n = 1 interior */
    double cur[3] = {2.0, 0.0, 0.0};
    mscr_system_field(s, p, cur, b, g5);
    for (int i = 0; i < 3; i++) CHECK_NEAR(b[i], -2.0 * 0.01 * z0[i], 1e-16);
    for (int i = 0; i < 5; i++) CHECK_NEAR(g5[i], 0.0, 1e-15);
    /* n = 2 interior */
    cur[0] = 0.0, cur[1] = 1.0;
    mscr_system_field(s, p, cur, b, g5);
    unpack(g5, g);
    for (int i = 0; i < 3; i++) {
      CHECK_NEAR(b[i], -0.5 * (3.0 * zr * z0[i] - r[i]), 1e-15);
      for (int j = 0; j < 3; j++) CHECK_NEAR(g[i][j], -0.5 * (3.0 * z0[i] * z0[j] - (i == j)), 1e-14);
    }
    if (trial == 0) continue;
    /* n = 2 exterior: B = -grad psi = -c [(3 (z.r) z - r) / r^5 - 5 (3 (z.r)^2 - r^2) r / (2 r^7)] */
    cur[1] = 0.0, cur[2] = 1.0;
    mscr_system_field(s, p, cur, b, NULL);
    const double q[3] = {p[0] - 0.2, p[1] - 0.2, p[2] - 0.2};
    const double zq = dot3(z0, q), rr = norm3(q);
    for (int i = 0; i < 3; i++) {
      const double truth =
          -3e-7 * ((3.0 * zq * z0[i] - q[i]) / pow(rr, 5) - 2.5 * (3.0 * zq * zq - rr * rr) * q[i] / pow(rr, 7));
      CHECK_NEAR(b[i], truth, 1e-13 * fabs(3e-7 / pow(rr, 4)));
    }
  }
  mscr_system_free(s);
}

/* P_n(u), written out for n <= 6 (not by the recurrence the model uses). */
static double legendre(int n, double u)
{
  const double u2 = u * u;
  switch (n) {
  case 1: return u;
  case 2: return (3 * u2 - 1) / 2;
  case 3: return (5 * u2 - 3) * u / 2;
  case 4: return (35 * u2 * u2 - 30 * u2 + 3) / 8;
  case 5: return (63 * u2 * u2 - 70 * u2 + 15) * u / 8;
  case 6: return (231 * u2 * u2 * u2 - 315 * u2 * u2 + 105 * u2 - 5) / 16;
  }
  return NAN;
}

/* The potential of one term: c r^-(n+1) P_n(u) (exterior) or c r^n P_n(u) (interior). */
static double potential(const tsrc *s, int n, const double p[3])
{
  const double r[3] = {p[0] - s->pos[0], p[1] - s->pos[1], p[2] - s->pos[2]};
  const double rr = norm3(r), zn = norm3(s->dir);
  const double u = dot3(s->dir, r) / (rr * zn);
  return s->coeff[n - 1] * (s->exterior ? pow(rr, -(n + 1)) : pow(rr, n)) * legendre(n, u);
}

/* Every order n = 1..6, interior and exterior: the field is minus the gradient of the potential (central differences
 * of psi, whose error falls as h^2), divergence- and curl-free (the gradient symmetric, its trace zero, to rounding),
 * and its gradient is the field's central differences, with the error falling fourfold when h halves. */
static void test_every_order(void)
{
  for (int exterior = 0; exterior <= 1; exterior++)
    for (int n = 1; n <= 6; n++) {
      tsrc src = {.coil = 0, .exterior = exterior, .order = (size_t)n, .dir = {0.3, -0.4, 0.5},
                  .pos = {0.02, -0.03, 0.01}};
      src.coeff[n - 1] = exterior ? 1e-6 : 1e-2;
      char *cal = calibration_text(COILS, 1, &src, 1, 0.05);
      mscr_system *s = parse(cal, NULL);
      free(cal);
      if (!s) return;
      const double one = 1.0;
      for (int trial = 0; trial < 20; trial++) {
        double dirv[3];
        random_unit(dirv);
        const double dist = uniform(0.05, 0.2);
        double p[3];
        for (int i = 0; i < 3; i++) p[i] = src.pos[i] + dist * dirv[i];
        double b[3], g5[5], g[3][3];
        mscr_system_field(s, p, &one, b, g5);
        unpack(g5, g);
        const double bn = norm3(b);
        /* B = -grad psi */
        const double h = 1e-4 * dist;
        for (int i = 0; i < 3; i++) {
          double pp[3], pm[3];
          memcpy(pp, p, sizeof pp);
          memcpy(pm, p, sizeof pm);
          pp[i] += h, pm[i] -= h;
          const double fd = -(potential(&src, n, pp) - potential(&src, n, pm)) / (2 * h);
          CHECK_MSG(fabs(b[i] - fd) <= 1e-6 * bn, "order %d %s: B_%d = %g, -dpsi = %g", n,
                    exterior ? "exterior" : "interior", i, b[i], fd);
        }
        /* The full gradient from the model, without the packing's symmetry: the field's central differences. */
        double gmax = 0.0, err_h[2] = {0.0, 0.0};
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++) gmax = fmax(gmax, fabs(g[i][j]));
        for (int k = 0; k < 2; k++) {
          const double hk = (k == 0 ? 4e-4 : 2e-4) * dist;
          for (int j = 0; j < 3; j++) {
            double pp[3], pm[3], bp[3], bm[3];
            memcpy(pp, p, sizeof pp);
            memcpy(pm, p, sizeof pm);
            pp[j] += hk, pm[j] -= hk;
            mscr_system_field(s, pp, &one, bp, NULL);
            mscr_system_field(s, pm, &one, bm, NULL);
            for (int i = 0; i < 3; i++) err_h[k] = fmax(err_h[k], fabs((bp[i] - bm[i]) / (2 * hk) - g[i][j]));
          }
        }
        CHECK_MSG(err_h[1] <= 1e-5 * gmax, "order %d: gradient vs differences %g of %g", n, err_h[1], gmax);
        /* Truncation dominates at these steps: halving h divides the error by about 4. */
        if (err_h[1] > 1e-9 * gmax)
          CHECK_MSG(err_h[0] / err_h[1] > 3.0 && err_h[0] / err_h[1] < 5.0, "order %d: error ratio %g", n,
                    err_h[0] / err_h[1]);
      }
      /* Symmetric with zero trace, from the model's own full gradient: the actuation's five rows stand for it, so
       * check the 3 x 3 of one source through the field's differences in every pair (dB_i/dx_j = dB_j/dx_i) and the
       * divergence. */
      for (int trial = 0; trial < 10; trial++) {
        double dirv[3];
        random_unit(dirv);
        double p[3];
        for (int i = 0; i < 3; i++) p[i] = src.pos[i] + 0.1 * dirv[i];
        double full[3][3];
        const double h = 1e-6;
        for (int j = 0; j < 3; j++) {
          double pp[3], pm[3], bp[3], bm[3];
          memcpy(pp, p, sizeof pp);
          memcpy(pm, p, sizeof pm);
          pp[j] += h, pm[j] -= h;
          mscr_system_field(s, pp, &one, bp, NULL);
          mscr_system_field(s, pm, &one, bm, NULL);
          for (int i = 0; i < 3; i++) full[i][j] = (bp[i] - bm[i]) / (2 * h);
        }
        double scale = 0.0;
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++) scale = fmax(scale, fabs(full[i][j]));
        CHECK_MSG(fabs(full[0][0] + full[1][1] + full[2][2]) <= 1e-6 * scale, "order %d: divergence %g", n,
                  full[0][0] + full[1][1] + full[2][2]);
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < i; j++)
            CHECK_MSG(fabs(full[i][j] - full[j][i]) <= 1e-6 * scale, "order %d: curl %g", n, full[i][j] - full[j][i]);
      }
      mscr_system_free(s);
    }
}

/* The model's own 3 x 3 gradient of one source (before the five rows are packed, which assumes what is tested here):
 * symmetric (curl-free) with zero trace (divergence-free) at every order, interior and exterior. */
static void test_gradient_symmetric(void)
{
  for (int exterior = 0; exterior <= 1; exterior++)
    for (size_t order = 1; order <= 7; order++) {
      double coeff[7];
      for (size_t n = 0; n < order; n++) coeff[n] = uniform(-1.0, 1.0) * (exterior ? 1e-6 : 1e-2);
      mscr_system_source src = {.position = {0.01, 0.02, -0.03}, .exterior = exterior, .order = order,
                                .coeff = coeff};
      random_unit(src.direction);
      for (int trial = 0; trial < 50; trial++) {
        double p[3], b[3] = {0, 0, 0}, g[3][3] = {{0}};
        random_unit(p);
        const double dist = uniform(0.02, 0.3);
        for (int i = 0; i < 3; i++) p[i] = src.position[i] + dist * p[i];
        mscr_system_source_add(&src, p, 1.0, b, g);
        double scale = 0.0;
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++) scale = fmax(scale, fabs(g[i][j]));
        CHECK_MSG(fabs(g[0][0] + g[1][1] + g[2][2]) <= 1e-13 * scale, "order %zu: trace %g of %g", order,
                  g[0][0] + g[1][1] + g[2][2], scale);
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < i; j++)
            CHECK_MSG(fabs(g[i][j] - g[j][i]) <= 1e-13 * scale, "order %zu: G_%d%d - G_%d%d = %g of %g", order, i, j, j,
                      i, g[i][j] - g[j][i], scale);
      }
    }
}

/* Superposition: several coils of several sources and an offset: the field of the currents is the offset plus the
 * sum of each coil's field alone (each coil's own system), and the actuation's columns times the currents. */
static void test_superposition(void)
{
  tsrc src[5] = {
      {.coil = 0, .exterior = 1, .order = 2, .coeff = {1e-6, 2e-8}, .dir = {1, 0, 0}, .pos = {-0.2, 0, 0}},
      {.coil = 0, .exterior = 0, .order = 1, .coeff = {1e-4}, .dir = {0, 1, 1}, .pos = {0, 0, 0}},
      {.coil = 1, .exterior = 1, .order = 1, .coeff = {-2e-6}, .dir = {0, 1, 0}, .pos = {0, 0.2, 0.05}},
      {.coil = 1, .exterior = 1, .order = 3, .coeff = {1e-6, 0, 1e-9}, .dir = {1, 1, 0}, .pos = {0.1, 0.2, 0.0}},
      {.coil = 2, .exterior = 0, .order = 1, .coeff = {3e-3}, .dir = {0, 0, 1}, .pos = {0, 0, 0}},
  };
  static const char *const names[] = {"Coil_A", "Coil_B", "Field_Offset"};
  char *cal = calibration_text(names, 3, src, 5, 0.05);
  mscr_system *s = parse(cal, NULL);
  free(cal);
  char *c0 = calibration_text(names, 1, src, 2, 0.05);
  tsrc only_b[2] = {src[2], src[3]};
  only_b[0].coil = only_b[1].coil = 0;
  char *c1 = calibration_text(names + 1, 1, only_b, 2, 0.05);
  mscr_system *s0 = parse(c0, NULL), *s1 = parse(c1, NULL);
  free(c0);
  free(c1);
  if (s && s0 && s1) {
    CHECK(mscr_system_coil_count(s) == 2);
    CHECK(strcmp(mscr_system_coil_name(s, 0), "Coil_A") == 0 && strcmp(mscr_system_coil_name(s, 1), "Coil_B") == 0);
    CHECK(mscr_system_coil_name(s, 2) == NULL);
    for (int trial = 0; trial < 50; trial++) {
      const double p[3] = {uniform(-0.05, 0.05), uniform(-0.05, 0.05), uniform(-0.05, 0.05)};
      const double cur[2] = {uniform(-5, 5), uniform(-5, 5)};
      double b[3], g[5], b0[3], g0[5], b1[3], g1[5];
      mscr_system_field(s, p, cur, b, g);
      mscr_system_field(s0, p, &cur[0], b0, g0);
      mscr_system_field(s1, p, &cur[1], b1, g1);
      const double offset[3] = {0.0, 0.0, -3e-3}; /* the interior n = 1 offset: -c z */
      for (int i = 0; i < 3; i++) CHECK_NEAR(b[i], b0[i] + b1[i] + offset[i], 1e-15);
      for (int i = 0; i < 5; i++) CHECK_NEAR(g[i], g0[i] + g1[i], 1e-13);
      double a[6], ag[10], boff[3], goff[5];
      mscr_system_actuation(s, p, a, ag, boff, goff);
      for (int i = 0; i < 3; i++) {
        CHECK_NEAR(boff[i], offset[i], 1e-18);
        CHECK_NEAR(a[i * 2] * cur[0] + a[i * 2 + 1] * cur[1] + boff[i], b[i], 1e-15);
      }
      for (int i = 0; i < 5; i++) CHECK_NEAR(ag[i * 2] * cur[0] + ag[i * 2 + 1] * cur[1] + goff[i], g[i], 1e-13);
    }
  }
  mscr_system_free(s);
  mscr_system_free(s0);
  mscr_system_free(s1);
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* The reader */

#define GOOD_TEXT                                                                                                    \
  "# a comment\n" \
  "System_Name: two coils\n" \
  "Coil_List: [Coil_B, Offset_1, Coil_A]\n" \
  "Unused_Block: {no: sources}\n" \
  "Coil_A:\n" \
  "  Source_List: [S]\n" \
  "  S:\n" \
  "    B_Coeff: [1.0e-6]\n" \
  "    Source_Direction: [0, 0, 2]\n" \
  "    Source_Position: [0, 0, -0.2]\n" \
  "  Unnamed_Source: {A_Coeff: ~}\n" \
  "Offset_1:\n" \
  "  Source_List: [O]\n" \
  "  O: {A_Coeff: [0.001], B_Coeff: null, Source_Direction: [1, 0, 0],\n" \
  "      Source_Position: [0, 0, 0]}\n" \
  "Coil_B:\n" \
  "  Source_List:\n" \
  "    - S1\n" \
  "  S1:\n" \
  "    A_Coeff: ~\n" \
  "    B_Coeff:\n" \
  "      - -2e-6\n" \
  "    Source_Direction: [1, 0, 0]\n" \
  "    Source_Position: [-0.2, 0, 0]\n" \
  "Workspace_Dimensions: [[-0.05, 0.05], [-0.04, 0.04], [-0.03, 0.03]]\n"
static const char GOOD[] = GOOD_TEXT;

static void test_reader_good(void)
{
  mscr_system *s = parse(GOOD, "max_currents: [10, 20]\ncoil_resistances: [1.5, 2.5]\nmax_power: 500\n"
                               "system_name: two coils\nnum_electromagnets: 2\n");
  if (!s) return;
  CHECK(!mscr_system_is_ideal(s));
  CHECK(strcmp(mscr_system_name(s), "two coils") == 0);
  CHECK(mscr_system_coil_count(s) == 2);
  CHECK(strcmp(mscr_system_coil_name(s, 0), "Coil_B") == 0);
  CHECK(strcmp(mscr_system_coil_name(s, 1), "Coil_A") == 0);
  CHECK(mscr_system_max_current(s, 0) == 10.0 && mscr_system_max_current(s, 1) == 20.0);
  CHECK(isnan(mscr_system_max_current(s, 2)));
  CHECK(mscr_system_coil_resistance(s, 1) == 2.5 && mscr_system_max_power(s) == 500.0);
  CHECK(isnan(mscr_system_ideal_max_field(s)));
  double lo[3], hi[3];
  mscr_system_workspace(s, lo, hi);
  CHECK(lo[0] == -0.05 && hi[1] == 0.04 && lo[2] == -0.03);
  const double inside[3] = {0.05, -0.04, 0.0}, outside[3] = {0.0, 0.0, 0.031};
  CHECK(mscr_system_in_workspace(s, inside));
  CHECK(!mscr_system_in_workspace(s, outside));
  /* The field at the origin: Coil_B's dipole on its axis (2 c / r^3 along x), Coil_A's (normalised axis z) and the
   * offset -c z with z = x. */
  const double p[3] = {0, 0, 0}, cur[2] = {1.0, 1.0};
  double b[3];
  mscr_system_field(s, p, cur, b, NULL);
  CHECK_NEAR(b[0], 2.0 * -2e-6 / 0.008 - 0.001, 1e-15);
  CHECK_NEAR(b[1], 0.0, 1e-18);
  CHECK_NEAR(b[2], 2.0 * 1e-6 / 0.008, 1e-15);
  mscr_system_free(s);
  /* Without a limits file: unbounded. */
  s = parse(GOOD, NULL);
  if (s) {
    CHECK(isinf(mscr_system_max_current(s, 0)) && isinf(mscr_system_max_power(s)));
    CHECK(isnan(mscr_system_coil_resistance(s, 0)));
    const double d[3] = {1, 0, 0};
    /* Two coils cannot span every direction: along x (Coil_B's axis) every field, along y none. */
    CHECK(isinf(mscr_system_max_field_along(s, p, d)));
    const double dy[3] = {0, 1, 0};
    CHECK(mscr_system_max_field_along(s, p, dy) == 0.0);
    mscr_system_free(s);
  }
}

typedef struct {
  const char *name;
  const char *calibration; /* NULL: GOOD */
  const char *limits;      /* NULL: none */
  const char *needles[3];  /* what the sentence must mention */
} bad_case;

static void test_reader_bad(void)
{
  static const bad_case cases[] = {
      {"not YAML", "System_Name: x\nCoil_List: [a\n", NULL, {"cal.yaml:", "not YAML", NULL}},
      {"empty", "", NULL, {"cal.yaml", "empty", NULL}},
      {"not a mapping", "- 1\n- 2\n", NULL, {"cal.yaml:1:", "mapping", NULL}},
      {"two documents", GOOD_TEXT "---\nSystem_Name: y\n", NULL, {"cal.yaml", "more than one", NULL}},
      {"no System_Name", "Coil_List: [a]\n", NULL, {"cal.yaml", "System_Name", "missing"}},
      {"no Coil_List", "System_Name: x\n", NULL, {"cal.yaml", "Coil_List", "missing"}},
      {"Coil_List empty", "System_Name: x\nCoil_List: []\n", NULL, {"cal.yaml:2:", "Coil_List", "no coil"}},
      {"only offsets", "System_Name: x\nCoil_List: [Offset]\nOffset: {Source_List: [S], S: {A_Coeff: [1], "
                       "Source_Direction: [1,0,0], Source_Position: [0,0,0]}}\n",
       NULL, {"cal.yaml:2:", "only offsets", NULL}},
      {"coil without block", "System_Name: x\nCoil_List: [a, b]\na: {Source_List: [S], S: {B_Coeff: [1], "
                             "Source_Direction: [1,0,0], Source_Position: [0,0,0]}}\n",
       NULL, {"cal.yaml:2:", "'b'", "no block"}},
      {"coil named twice", "System_Name: x\nCoil_List: [a, a]\n", NULL, {"cal.yaml:2:", "'a' twice", NULL}},
      {"no Source_List", "System_Name: x\nCoil_List: [a]\na: {S: {}}\n", NULL,
       {"cal.yaml:3:", "Source_List", "missing"}},
      {"empty Source_List", "System_Name: x\nCoil_List: [a]\na: {Source_List: []}\n", NULL,
       {"cal.yaml:3:", "Source_List", "empty"}},
      {"source without block", "System_Name: x\nCoil_List: [a]\na: {Source_List: [S, T], S: {B_Coeff: [1], "
                               "Source_Direction: [1,0,0], Source_Position: [0,0,0]}}\n",
       NULL, {"cal.yaml:3:", "'T'", "no block"}},
      {"both coefficients", "System_Name: x\nCoil_List: [a]\na:\n  Source_List: [S]\n  S:\n    A_Coeff: [1]\n"
                            "    B_Coeff: [1]\n    Source_Direction: [1,0,0]\n    Source_Position: [0,0,0]\n",
       NULL, {"cal.yaml:5:", "both A_Coeff and B_Coeff", "'S' of coil 'a'"}},
      {"neither coefficient", "System_Name: x\nCoil_List: [a]\na:\n  Source_List: [S]\n  S:\n    A_Coeff: ~\n"
                              "    B_Coeff: ~\n    Source_Direction: [1,0,0]\n    Source_Position: [0,0,0]\n",
       NULL, {"cal.yaml:5:", "neither A_Coeff nor B_Coeff", NULL}},
      {"empty coefficients", "System_Name: x\nCoil_List: [a]\na:\n  Source_List: [S]\n  S:\n    B_Coeff: []\n"
                             "    Source_Direction: [1,0,0]\n    Source_Position: [0,0,0]\n",
       NULL, {"cal.yaml:6:", "B_Coeff", "empty"}},
      {"NaN coefficient", "System_Name: x\nCoil_List: [a]\na:\n  Source_List: [S]\n  S:\n    B_Coeff: [.nan]\n"
                          "    Source_Direction: [1,0,0]\n    Source_Position: [0,0,0]\n",
       NULL, {"cal.yaml:6:", "item 1 of B_Coeff", "'.nan'"}},
      {"nan coefficient", "System_Name: x\nCoil_List: [a]\na:\n  Source_List: [S]\n  S:\n    B_Coeff: [1, nan]\n"
                          "    Source_Direction: [1,0,0]\n    Source_Position: [0,0,0]\n",
       NULL, {"cal.yaml:6:", "item 2 of B_Coeff", "finite"}},
      {"NaN position", "System_Name: x\nCoil_List: [a]\na:\n  Source_List: [S]\n  S:\n    B_Coeff: [1]\n"
                       "    Source_Direction: [1,0,0]\n    Source_Position: [0,NaN,0]\n",
       NULL, {"cal.yaml:8:", "item 2 of Source_Position", NULL}},
      {"zero direction", "System_Name: x\nCoil_List: [a]\na:\n  Source_List: [S]\n  S:\n    B_Coeff: [1]\n"
                         "    Source_Direction: [0, 0, 0]\n    Source_Position: [0,0,0]\n",
       NULL, {"cal.yaml:7:", "Source_Direction", "zero"}},
      {"short direction", "System_Name: x\nCoil_List: [a]\na:\n  Source_List: [S]\n  S:\n    B_Coeff: [1]\n"
                          "    Source_Direction: [1, 0]\n    Source_Position: [0,0,0]\n",
       NULL, {"cal.yaml:7:", "Source_Direction", "3 numbers"}},
      {"no position", "System_Name: x\nCoil_List: [a]\na:\n  Source_List: [S]\n  S:\n    B_Coeff: [1]\n"
                      "    Source_Direction: [1, 0, 0]\n",
       NULL, {"cal.yaml:5:", "Source_Position", "missing"}},
      {"unknown source key", "System_Name: x\nCoil_List: [a]\na:\n  Source_List: [S]\n  S:\n    B_Coeff: [1]\n"
                             "    Source_Direction: [1, 0, 0]\n    Source Position: [0,0,0]\n",
       NULL, {"cal.yaml:8:", "unknown key 'Source Position'", NULL}},
      {"control character in a name", "System_Name: \"a\\nb\"\nCoil_List: [a]\n", NULL,
       {"cal.yaml:1:", "System_Name", "control character"}},
      {"control character in a coil", "System_Name: x\nCoil_List: [\"a\\tb\"]\n", NULL,
       {"cal.yaml:2:", "item 1 of Coil_List", "control character"}},
      {"repeated key", "System_Name: x\nSystem_Name: y\nCoil_List: [a]\n", NULL,
       {"cal.yaml:2:", "'System_Name'", "repeated"}},
      {"no workspace", "System_Name: x\nCoil_List: [a]\na: {Source_List: [S], S: {B_Coeff: [1], "
                       "Source_Direction: [1,0,0], Source_Position: [0,0,0]}}\n",
       NULL, {"cal.yaml", "Workspace_Dimensions", "missing"}},
      {"workspace reversed", "System_Name: x\nCoil_List: [a]\na: {Source_List: [S], S: {B_Coeff: [1], "
                             "Source_Direction: [1,0,0], Source_Position: [0,0,0]}}\n"
                             "Workspace_Dimensions: [[-1, 1], [1, -1], [-1, 1]]\n",
       NULL, {"cal.yaml:4:", "the y range", "above"}},
      {"workspace of two axes", "System_Name: x\nCoil_List: [a]\na: {Source_List: [S], S: {B_Coeff: [1], "
                                "Source_Direction: [1,0,0], Source_Position: [0,0,0]}}\n"
                                "Workspace_Dimensions: [[-1, 1], [-1, 1]]\n",
       NULL, {"cal.yaml:4:", "three [min, max] pairs", NULL}},
      {"limits: coil count", NULL, "max_currents: [1, 2, 3]\n", {"lim.yaml:1:", "3 values", "2 coils"}},
      {"limits: negative", NULL, "max_currents: [10, -1]\n", {"lim.yaml:1:", "item 2 of max_currents", "positive"}},
      {"limits: zero", NULL, "max_currents: [0, 1]\n", {"lim.yaml:1:", "item 1 of max_currents", "positive"}},
      {"limits: NaN", NULL, "max_currents: [1, .NaN]\n", {"lim.yaml:1:", "item 2 of max_currents", "finite"}},
      {"limits: missing", NULL, "max_power: 10\n", {"lim.yaml", "max_currents", "missing"}},
      {"limits: unknown key", NULL, "max_currents: [1, 1]\nmax_current: [1, 1]\n",
       {"lim.yaml:2:", "unknown key 'max_current'", NULL}},
      {"limits: power without resistances", NULL, "max_currents: [1, 1]\nmax_power: 10\n",
       {"lim.yaml:2:", "max_power", "coil_resistances"}},
      {"limits: negative power", NULL, "max_currents: [1, 1]\ncoil_resistances: [1, 1]\nmax_power: -10\n",
       {"lim.yaml:3:", "max_power", "positive"}},
      {"limits: resistance count", NULL, "max_currents: [1, 1]\ncoil_resistances: [1]\nmax_power: 10\n",
       {"lim.yaml:2:", "coil_resistances", "2 coils"}},
      {"limits: zero resistance", NULL, "max_currents: [1, 1]\ncoil_resistances: [1, 0]\nmax_power: 10\n",
       {"lim.yaml:2:", "item 2 of coil_resistances", "positive"}},
      {"limits: num_electromagnets", NULL, "num_electromagnets: 3\nmax_currents: [1, 1]\n",
       {"lim.yaml:1:", "num_electromagnets", "2 coils"}},
      {"limits: not YAML", NULL, "max_currents: [1, 1\n", {"lim.yaml:", "not YAML", NULL}},
      {"limits: empty", NULL, "", {"lim.yaml", "empty", NULL}},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    const bad_case *k = &cases[c];
    const char *cal = k->calibration ? k->calibration : GOOD;
    char why[512] = "";
    mscr_system *s = (mscr_system *)&why; /* must be NULL afterwards */
    mscr_status st = mscr_system_parse(cal, strlen(cal), "cal.yaml", k->limits, k->limits ? strlen(k->limits) : 0,
                                       "lim.yaml", &s, why, sizeof why);
    CHECK_MSG(st == MSCR_EFORMAT, "%s: status %d (%s)", k->name, st, why);
    CHECK_MSG(s == NULL, "%s: a partial model", k->name);
    for (int n = 0; n < 3 && k->needles[n]; n++)
      CHECK_MSG(strstr(why, k->needles[n]) != NULL, "%s: \"%s\" lacks \"%s\"", k->name, why, k->needles[n]);
    CHECK_MSG(strchr(why, '\n') == NULL, "%s: one line", k->name);
  }
  /* More coils than the core takes. */
  buffer b = {NULL, 0, 0};
  put(&b, "System_Name: many\nCoil_List:\n");
  for (int k = 0; k <= MSCR_SYSTEM_COILS_MAX; k++) put(&b, "  - c%d\n", k);
  char why[512] = "";
  mscr_system *s = NULL;
  CHECK_STATUS(mscr_system_parse(b.text, b.n, "many.yaml", NULL, 0, NULL, &s, why, sizeof why), MSCR_EFORMAT);
  CHECK_WHY(why, "more than 32");
  free(b.text);
  /* The arguments. */
  CHECK_STATUS(mscr_system_parse(GOOD, strlen(GOOD), "cal.yaml", NULL, 0, NULL, NULL, why, sizeof why), MSCR_EINVAL);
  CHECK_STATUS(mscr_system_parse(NULL, 0, "cal.yaml", NULL, 0, NULL, &s, why, sizeof why), MSCR_EINVAL);
  CHECK_STATUS(mscr_system_load(NULL, NULL, &s, why, sizeof why), MSCR_EINVAL);
}

/* The shipped examples load, and the 3-coil one is of the Navion class: about 26, 22 and 34 A for 20 mT along x, y
 * and z at its centre (its largest current), against 35 A. Missing files are MSCR_EIO naming the path. */
static void test_load_files(void)
{
  char cal[1200], lim[1200], why[512] = "";
  mscr_system *s = NULL;
  CHECK_STATUS(mscr_system_load("/nonexistent/cal.yaml", NULL, &s, why, sizeof why), MSCR_EIO);
  CHECK_WHY(why, "/nonexistent/cal.yaml");
  CHECK(s == NULL);
  snprintf(cal, sizeof cal, "%s/config/systems/three_coils.yaml", mscr_test_source_dir());
  CHECK_STATUS(mscr_system_load(cal, "/nonexistent/lim.yaml", &s, why, sizeof why), MSCR_EIO);
  CHECK_WHY(why, "/nonexistent/lim.yaml");
  snprintf(lim, sizeof lim, "%s/config/systems/three_coils_limits.yaml", mscr_test_source_dir());
  CHECK_STATUS(mscr_system_load(cal, lim, &s, why, sizeof why), MSCR_OK);
  if (s) {
    CHECK(mscr_system_coil_count(s) == 3 && mscr_system_max_current(s, 2) == 35.0);
    const double p[3] = {0, 0, 0}, expected[3] = {26.1, 22.6, 34.0};
    for (int axis = 0; axis < 3; axis++) {
      double b[3] = {0, 0, 0}, cur[3], largest = 0.0;
      b[axis] = 0.020;
      CHECK_STATUS(mscr_system_currents(s, p, b, 0, cur, NULL, why, sizeof why), MSCR_OK);
      for (int k = 0; k < 3; k++) largest = fmax(largest, fabs(cur[k]));
      CHECK_NEAR(largest, expected[axis], 0.1);
    }
    mscr_system_free(s);
  }
  snprintf(cal, sizeof cal, "%s/config/systems/eight_coils.yaml", mscr_test_source_dir());
  snprintf(lim, sizeof lim, "%s/config/systems/eight_coils_limits.yaml", mscr_test_source_dir());
  CHECK_STATUS(mscr_system_load(cal, lim, &s, why, sizeof why), MSCR_OK);
  if (s) {
    CHECK(mscr_system_coil_count(s) == 8 && mscr_system_max_current(s, 7) == 16.0);
    /* Its field and gradient rows have full rank at the centre: a zero gradient can be asked there. */
    const double p[3] = {0, 0, 0}, b[3] = {0.02, 0, 0};
    double cur[8];
    CHECK_STATUS(mscr_system_currents(s, p, b, 1, cur, NULL, why, sizeof why), MSCR_OK);
    mscr_system_free(s);
  }
}

static void test_ideal(void)
{
  CHECK(mscr_system_ideal(0.0) == NULL && mscr_system_ideal(NAN) == NULL && mscr_system_ideal(INFINITY) == NULL);
  mscr_system *s = mscr_system_ideal(0.08);
  if (!s) return;
  CHECK(mscr_system_is_ideal(s) && strcmp(mscr_system_name(s), "ideal") == 0 && mscr_system_coil_count(s) == 0);
  CHECK(mscr_system_ideal_max_field(s) == 0.08);
  const double p[3] = {1, 2, 3}, b[3] = {0.05, 0.05, 0.0}, big[3] = {0.0, 0.09, 0.0}, d[3] = {0, 0, -2};
  double max_field = 0.0, field[3], g[5];
  char why[256] = "";
  CHECK(mscr_system_in_workspace(s, p));
  CHECK_STATUS(mscr_system_currents(s, p, b, 0, NULL, &max_field, why, sizeof why), MSCR_OK);
  CHECK(max_field == 0.08);
  CHECK_STATUS(mscr_system_currents(s, p, big, 0, NULL, &max_field, why, sizeof why), MSCR_EFIELD);
  CHECK_WHY(why, "max_field");
  CHECK_STATUS(mscr_system_currents(s, p, b, 1, NULL, &max_field, why, sizeof why), MSCR_EINVAL);
  CHECK(mscr_system_max_field_along(s, p, d) == 0.08);
  mscr_field_limit *l = mscr_field_limit_at(s, p);
  CHECK(l && mscr_field_limit_along(l, d) == 0.08);
  mscr_field_limit_free(l);
  mscr_system_field(s, p, NULL, field, g);
  CHECK(field[0] == 0.0 && field[1] == 0.0 && field[2] == 0.0 && g[0] == 0.0);
  mscr_system_free(s);
  mscr_system_free(NULL);
  mscr_field_limit_free(NULL);
}

/* ---------------------------------------------------------------------------------------------------------------- */
/* The backward model */

/* The 3 x 3 solve by Cramer's rule: an independent answer for a square system. */
static int solve3(double m[3][3], const double b[3], double x[3])
{
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  if (det == 0.0) return -1;
  for (int j = 0; j < 3; j++) {
    double mj[3][3];
    memcpy(mj, m, sizeof mj);
    for (int i = 0; i < 3; i++) mj[i][j] = b[i];
    x[j] = (mj[0][0] * (mj[1][1] * mj[2][2] - mj[1][2] * mj[2][1]) -
            mj[0][1] * (mj[1][0] * mj[2][2] - mj[1][2] * mj[2][0]) +
            mj[0][2] * (mj[1][0] * mj[2][1] - mj[1][1] * mj[2][0])) /
           det;
  }
  return 0;
}

/* The minimum-norm currents A^T (A A^T)^-1 c, solved independently of the model. */
static void min_norm(const double *a, size_t n, const double c[3], double *cur)
{
  double aat[3][3], y[3];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      aat[i][j] = 0.0;
      for (size_t k = 0; k < n; k++) aat[i][j] += a[i * n + k] * a[j * n + k];
    }
  solve3(aat, c, y);
  for (size_t k = 0; k < n; k++) cur[k] = a[k] * y[0] + a[n + k] * y[1] + a[2 * n + k] * y[2];
}

static void check_makes(const mscr_system *s, const double p[3], const double *cur, const double b[3], double tol,
                        const char *what)
{
  double f[3];
  mscr_system_field(s, p, cur, f, NULL);
  for (int i = 0; i < 3; i++) CHECK_MSG(fabs(f[i] - b[i]) <= tol, "%s: B_%d = %.17g, asked %.17g", what, i, f[i], b[i]);
}

/* Within the limits the field comes back to 1e-12 T: the unique currents of three coils (Cramer's rule), and the
 * minimum-norm currents of eight (the independent formula). */
static void test_backward_min_norm(void)
{
  for (size_t n = 3; n <= 8; n += 5) {
    tsrc src[8];
    char *cal = random_dipoles(n, src);
    mscr_system *s = parse(cal, NULL);
    free(cal);
    if (!s) return;
    for (int trial = 0; trial < 100; trial++) {
      const double p[3] = {uniform(-0.03, 0.03), uniform(-0.03, 0.03), uniform(-0.03, 0.03)};
      double b[3], cur[8], truth[8], a[24], boff[3], max_field;
      random_unit(b);
      for (int i = 0; i < 3; i++) b[i] *= uniform(0.001, 0.08);
      char why[256] = "";
      CHECK_STATUS(mscr_system_currents(s, p, b, 0, cur, &max_field, why, sizeof why), MSCR_OK);
      CHECK(isinf(max_field));
      check_makes(s, p, cur, b, 1e-12, "min norm");
      mscr_system_actuation(s, p, a, NULL, boff, NULL);
      if (n == 3) {
        double m[3][3] = {{a[0], a[1], a[2]}, {a[3], a[4], a[5]}, {a[6], a[7], a[8]}};
        solve3(m, b, truth);
      } else {
        min_norm(a, n, b, truth);
      }
      double scale = 0.0;
      for (size_t k = 0; k < n; k++) scale = fmax(scale, fabs(truth[k]));
      for (size_t k = 0; k < n; k++) CHECK_NEAR(cur[k], truth[k], 1e-9 * scale);
    }
    mscr_system_free(s);
  }
}

/* With eight coils and zero_gradient, the field is made with zero gradient at the point; fewer coils refuse. */
static void test_backward_zero_gradient(void)
{
  for (size_t n = 8; n <= 10; n += 2) {
    tsrc src[10];
    char *cal = random_dipoles(n, src);
    mscr_system *s = parse(cal, NULL);
    free(cal);
    if (!s) return;
    for (int trial = 0; trial < 50; trial++) {
      const double p[3] = {uniform(-0.03, 0.03), uniform(-0.03, 0.03), uniform(-0.03, 0.03)};
      double b[3], cur[10], f[3], g[5];
      random_unit(b);
      for (int i = 0; i < 3; i++) b[i] *= 0.02;
      char why[256] = "";
      CHECK_STATUS(mscr_system_currents(s, p, b, 1, cur, NULL, why, sizeof why), MSCR_OK);
      mscr_system_field(s, p, cur, f, g);
      for (int i = 0; i < 3; i++) CHECK_NEAR(f[i], b[i], 1e-12);
      for (int i = 0; i < 5; i++) CHECK_NEAR(g[i], 0.0, 1e-10);
      /* Not the same currents as the minimum-norm ones, which leave a gradient. */
      double c2[10], g2[5];
      CHECK_STATUS(mscr_system_currents(s, p, b, 0, c2, NULL, why, sizeof why), MSCR_OK);
      mscr_system_field(s, p, c2, f, g2);
      CHECK(fabs(g2[0]) + fabs(g2[1]) + fabs(g2[2]) + fabs(g2[3]) + fabs(g2[4]) > 1e-6);
    }
    mscr_system_free(s);
  }
  tsrc src[4];
  char *cal = random_dipoles(4, src);
  mscr_system *s = parse(cal, NULL);
  free(cal);
  const double p[3] = {0, 0, 0}, b[3] = {0.01, 0, 0};
  double cur[4];
  char why[256] = "";
  CHECK_STATUS(mscr_system_currents(s, p, b, 1, cur, NULL, why, sizeof why), MSCR_EINVAL);
  CHECK_WHY(why, "at least 8 coils");
  mscr_system_free(s);
}

/* The largest t with t d feasible, by enumerating every basic solution of the linear programme: three of the N + 1
 * variables (currents and t) basic, the other currents at a limit and t, when not basic, at 0. */
static double vertex_max(const double *a, size_t n, const double off[3], const double *imax, const double d[3])
{
  double best = -1.0;
  const size_t nv = n + 1;
  for (size_t i = 0; i < nv; i++)
    for (size_t j = i + 1; j < nv; j++)
      for (size_t k = j + 1; k < nv; k++) {
        const size_t basic[3] = {i, j, k};
        double m[3][3];
        for (int q = 0; q < 3; q++)
          for (int r = 0; r < 3; r++) m[r][q] = basic[q] == n ? -d[r] : a[r * n + basic[q]];
        const size_t free_count = n - (k == n ? 2 : 3);
        for (unsigned long mask = 0; mask < (1ul << free_count); mask++) {
          double rhs[3] = {-off[0], -off[1], -off[2]}, x[3], cur[16];
          size_t bit = 0;
          for (size_t v = 0; v < n; v++) {
            if (v == i || v == j || v == k) continue;
            cur[v] = (mask >> bit++) & 1 ? imax[v] : -imax[v];
            for (int r = 0; r < 3; r++) rhs[r] -= a[r * n + v] * cur[v];
          }
          if (solve3(m, rhs, x) != 0) continue;
          double t = 0.0;
          int ok = 1;
          for (int q = 0; q < 3; q++) {
            if (basic[q] == n)
              t = x[q];
            else
              ok &= fabs(x[q]) <= imax[basic[q]] * (1.0 + 1e-12);
          }
          if (ok && t >= -1e-15 && t > best) best = t;
        }
      }
  return best < 0.0 ? 0.0 : best;
}

/* Random systems with an offset: the LP answer is the best vertex, never below a field that random currents in the
 * box make, the frozen limit gives the same number, and the backward model agrees on both sides of it. */
static void test_lp_against_vertices(void)
{
  for (size_t n = 3; n <= 8; n++) {
    tsrc src[9];
    free(random_dipoles(n, src));
    src[n] = (tsrc){.coil = (int)n, .exterior = 0, .order = 1, .coeff = {uniform(0.0, 0.004)}, .pos = {0, 0, 0}};
    random_unit(src[n].dir);
    const char *names[9];
    for (size_t k = 0; k < n; k++) names[k] = COILS[k];
    names[n] = "Offset";
    char *cal = calibration_text(names, n + 1, src, n + 1, 0.05);
    double imax[8];
    for (size_t k = 0; k < n; k++) imax[k] = uniform(5.0, 35.0);
    char *lim = limits_text(n, imax, NULL, 0.0);
    mscr_system *s = parse(cal, lim);
    free(cal);
    free(lim);
    if (!s) return;
    for (int trial = 0; trial < 8; trial++) {
      const double p[3] = {uniform(-0.03, 0.03), uniform(-0.03, 0.03), uniform(-0.03, 0.03)};
      double a[24], off[3], d[3];
      mscr_system_actuation(s, p, a, NULL, off, NULL);
      random_unit(d);
      const double t = mscr_system_max_field_along(s, p, d);
      const double truth = vertex_max(a, n, off, imax, d);
      CHECK_MSG(fabs(t - truth) <= 1e-9 * truth + 1e-15, "n = %zu: LP %.15g, vertices %.15g", n, t, truth);
      mscr_field_limit *l = mscr_field_limit_at(s, p);
      CHECK(l && mscr_field_limit_along(l, d) == t);
      mscr_field_limit_free(l);
      /* Just inside: currents within the limits that make it; just outside: refused with the same maximum. */
      if (t > 1e-4) {
        double b[3], cur[8], max_field = -1.0;
        char why[512] = "";
        for (int i = 0; i < 3; i++) b[i] = 0.999 * t * d[i];
        CHECK_STATUS(mscr_system_currents(s, p, b, 0, cur, &max_field, why, sizeof why), MSCR_OK);
        for (size_t k = 0; k < n; k++) CHECK(fabs(cur[k]) <= imax[k]);
        check_makes(s, p, cur, b, 1e-12, "inside");
        CHECK_NEAR(max_field, t, 1e-9 * t);
        for (int i = 0; i < 3; i++) b[i] = 1.001 * t * d[i];
        for (size_t k = 0; k < n; k++) cur[k] = 12345.0;
        CHECK_STATUS(mscr_system_currents(s, p, b, 0, cur, &max_field, why, sizeof why), MSCR_ECURRENT);
        CHECK_NEAR(max_field, t, 1e-9 * t);
        for (size_t k = 0; k < n; k++) CHECK(cur[k] == 12345.0);
        CHECK_WHY(why, "at most");
        CHECK_WHY(why, "test_system");
      }
    }
    /* Sampling: every field the box makes along its own direction is within the LP's limit. */
    const double p[3] = {0.01, -0.02, 0.005};
    double a[24], off[3];
    mscr_system_actuation(s, p, a, NULL, off, NULL);
    for (int sample = 0; sample < 300; sample++) {
      double cur[8], f[3];
      for (size_t k = 0; k < n; k++)
        cur[k] = sample < 100 ? (uniform(0, 1) < 0.5 ? -imax[k] : imax[k]) : uniform(-imax[k], imax[k]);
      mscr_system_field(s, p, cur, f, NULL);
      const double t = mscr_system_max_field_along(s, p, f);
      CHECK_MSG(t >= norm3(f) * (1.0 - 1e-10), "n = %zu: LP %.15g below the sampled field %.15g", n, t, norm3(f));
    }
    mscr_system_free(s);
  }
}

/* A redundant system whose minimum-norm currents break a limit while other currents in the null space keep them:
 * the backward model finds those, of least norm, against a scan of the null space line (four coils: one null
 * direction; the feasible currents are a segment of it, scanned finely). Targets made by currents of a grid over
 * the current box are feasible by construction: each is found. */
static void test_backward_null_space(void)
{
  tsrc src[4];
  char *cal = random_dipoles(4, src);
  const double imax[4] = {10.0, 10.0, 10.0, 3.0};
  char *lim = limits_text(4, imax, NULL, 0.0);
  mscr_system *s = parse(cal, lim), *free_s = parse(cal, NULL);
  free(cal);
  free(lim);
  if (!s || !free_s) return;
  const double p[3] = {0.0, 0.01, -0.01};
  double a[12], off[3];
  mscr_system_actuation(s, p, a, NULL, off, NULL);
  /* The null direction of A: the cross products of the 3 x 3 minors. */
  double z[4];
  for (int k = 0; k < 4; k++) {
    double m[3][3];
    for (int r = 0; r < 3; r++)
      for (int q = 0, col = 0; q < 4; q++)
        if (q != k) m[r][col++] = a[r * 4 + q];
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    z[k] = (k % 2 ? -1.0 : 1.0) * det;
  }
  int found_case = 0, grid_checked = 0;
  for (int trial = 0; trial < 400; trial++) {
    double b[3], cur[4], free_cur[4];
    if (trial % 2) {
      random_unit(b);
      for (int i = 0; i < 3; i++) b[i] *= uniform(0.001, 0.02);
    } else {
      /* The field of random currents in the box: feasible by construction, and often not by the least norm. */
      double made[4];
      for (int k = 0; k < 4; k++) made[k] = uniform(-imax[k], imax[k]);
      mscr_system_field(s, p, made, b, NULL);
    }
    char why[512] = "";
    CHECK_STATUS(mscr_system_currents(free_s, p, b, 0, free_cur, NULL, why, sizeof why), MSCR_OK);
    int breaks = 0;
    for (int k = 0; k < 4; k++) breaks |= fabs(free_cur[k]) > imax[k];
    /* The truth: scan s in I = I0 + s z over the segment the box allows, for the least norm. */
    double best_norm = INFINITY, best_s = 0.0;
    const double zn = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2] + z[3] * z[3]);
    const int steps = 200000;
    const double span = 80.0 / zn;
    for (int q = 0; q <= steps; q++) {
      const double sv = -span + 2.0 * span * q / steps;
      double nrm = 0.0;
      int ok = 1;
      for (int k = 0; k < 4; k++) {
        const double c = free_cur[k] + sv * z[k];
        ok &= fabs(c) <= imax[k];
        nrm += c * c;
      }
      if (ok && nrm < best_norm) best_norm = nrm, best_s = sv;
    }
    (void)best_s;
    mscr_status st = mscr_system_currents(s, p, b, 0, cur, NULL, why, sizeof why);
    if (isinf(best_norm)) {
      /* The scan found nothing: only a sliver thinner than its step may exist. */
      CHECK_MSG(st == MSCR_ECURRENT || st == MSCR_OK, "status %d", st);
      continue;
    }
    CHECK_MSG(st == MSCR_OK, "feasible by the scan, refused: %s", why);
    if (st != MSCR_OK) continue;
    for (int k = 0; k < 4; k++) CHECK(fabs(cur[k]) <= imax[k]);
    check_makes(s, p, cur, b, 1e-12, "null space");
    const double nrm = cur[0] * cur[0] + cur[1] * cur[1] + cur[2] * cur[2] + cur[3] * cur[3];
    /* The scan's step (2 span / steps) bounds how far its best is from the true least norm. */
    CHECK_MSG(nrm <= best_norm * (1.0 + 1e-9), "norm %.12g above the scan's %.12g", nrm, best_norm);
    CHECK_MSG(nrm >= best_norm - 2.0 * sqrt(best_norm) * zn * 2.0 * span / steps - 1e-9, "norm %.12g, scan %.12g", nrm,
              best_norm);
    if (breaks) found_case++;
  }
  CHECK_MSG(found_case >= 10, "only %d targets where the minimum norm breaks a limit and others keep them",
            found_case);
  /* Grid over the box: every field it makes is found. */
  for (int i0 = 0; i0 <= 4; i0++)
    for (int i1 = 0; i1 <= 4; i1++)
      for (int i2 = 0; i2 <= 4; i2++)
        for (int i3 = 0; i3 <= 4; i3++) {
          const double grid[4] = {imax[0] * (i0 / 2.0 - 1.0), imax[1] * (i1 / 2.0 - 1.0), imax[2] * (i2 / 2.0 - 1.0),
                                  imax[3] * (i3 / 2.0 - 1.0)};
          double b[3], cur[4];
          char why[512] = "";
          mscr_system_field(s, p, grid, b, NULL);
          CHECK_MSG(mscr_system_currents(s, p, b, 0, cur, NULL, why, sizeof why) == MSCR_OK, "grid point: %s", why);
          check_makes(s, p, cur, b, 1e-12, "grid");
          grid_checked++;
        }
  CHECK(grid_checked == 625);
  mscr_system_free(s);
  mscr_system_free(free_s);
}

/* The power limit: three coils (the currents of a field are unique): the largest field along d is the largest t of a
 * fine grid whose currents keep the box and the power; four coils with unequal resistances: the least-norm currents
 * within the power, against a scan of the null space line. */
static void test_power(void)
{
  tsrc src[4];
  char *cal = random_dipoles(3, src);
  const double imax[4] = {30.0, 30.0, 30.0, 30.0}, res[4] = {2.0, 3.0, 4.0, 12.0};
  char *lim = limits_text(3, imax, res, 3000.0);
  mscr_system *s = parse(cal, lim);
  free(cal);
  free(lim);
  if (!s) return;
  const double p[3] = {0.01, 0.0, 0.02};
  double a[9], off[3];
  mscr_system_actuation(s, p, a, NULL, off, NULL);
  double m[3][3] = {{a[0], a[1], a[2]}, {a[3], a[4], a[5]}, {a[6], a[7], a[8]}};
  int power_bound = 0;
  for (int trial = 0; trial < 20; trial++) {
    double d[3];
    random_unit(d);
    const double t = mscr_system_max_field_along(s, p, d);
    /* I(t) = A^-1 t d is linear: scan t. */
    double unit_cur[3], best = 0.0;
    solve3(m, d, unit_cur);
    const int steps = 1000000;
    const double t_top = 0.5;
    int box_binds = 0;
    for (int q = 0; q <= steps; q++) {
      const double tq = t_top * q / steps;
      double pw = 0.0;
      int ok = 1;
      for (int k = 0; k < 3; k++) {
        ok &= fabs(tq * unit_cur[k]) <= imax[k];
        pw += res[k] * tq * tq * unit_cur[k] * unit_cur[k];
      }
      if (!ok) box_binds = 1;
      if (!ok || pw > 3000.0) break;
      best = tq;
    }
    if (!box_binds) power_bound++;
    CHECK_MSG(t >= best - 1e-12 && t <= best + t_top / steps + 1e-12, "power LP %.12g, grid %.12g", t, best);
  }
  CHECK(power_bound > 5);
  mscr_system_free(s);

  cal = random_dipoles(4, src);
  const double p_max = 800.0;
  lim = limits_text(4, imax, res, p_max);
  s = parse(cal, lim);
  mscr_system *free_s = parse(cal, NULL);
  free(cal);
  free(lim);
  if (!s || !free_s) return;
  double a4[12];
  mscr_system_actuation(s, p, a4, NULL, off, NULL);
  double z[4];
  for (int k = 0; k < 4; k++) {
    double mm[3][3];
    for (int r = 0; r < 3; r++)
      for (int q = 0, col = 0; q < 4; q++)
        if (q != k) mm[r][col++] = a4[r * 4 + q];
    const double det = mm[0][0] * (mm[1][1] * mm[2][2] - mm[1][2] * mm[2][1]) -
                       mm[0][1] * (mm[1][0] * mm[2][2] - mm[1][2] * mm[2][0]) +
                       mm[0][2] * (mm[1][0] * mm[2][1] - mm[1][1] * mm[2][0]);
    z[k] = (k % 2 ? -1.0 : 1.0) * det;
  }
  const double zn = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2] + z[3] * z[3]);
  int power_cases = 0;
  for (int trial = 0; trial < 200; trial++) {
    double b[3], cur[4], free_cur[4];
    char why[512] = "";
    if (trial % 2) {
      random_unit(b);
      for (int i = 0; i < 3; i++) b[i] *= uniform(0.005, 0.04);
    } else {
      /* A field whose least-norm currents spend 1 % more than the limit: the least-power ones (which avoid the
       * costly coil) may still keep it. */
      random_unit(b);
      for (int i = 0; i < 3; i++) b[i] *= 0.01;
      double pw = 0.0;
      mscr_system_currents(free_s, p, b, 0, free_cur, NULL, why, sizeof why);
      for (int k = 0; k < 4; k++) pw += res[k] * free_cur[k] * free_cur[k];
      for (int i = 0; i < 3; i++) b[i] *= sqrt(1.01 * p_max / pw);
    }
    mscr_system_currents(free_s, p, b, 0, free_cur, NULL, why, sizeof why);
    double best_norm = INFINITY, free_power = 0.0;
    for (int k = 0; k < 4; k++) free_power += res[k] * free_cur[k] * free_cur[k];
    const int steps = 200000;
    const double span = 120.0 / zn;
    for (int q = 0; q <= steps; q++) {
      const double sv = -span + 2.0 * span * q / steps;
      double nrm = 0.0, pw = 0.0;
      int ok = 1;
      for (int k = 0; k < 4; k++) {
        const double c = free_cur[k] + sv * z[k];
        ok &= fabs(c) <= imax[k];
        nrm += c * c;
        pw += res[k] * c * c;
      }
      if (ok && pw <= p_max && nrm < best_norm) best_norm = nrm;
    }
    mscr_status st = mscr_system_currents(s, p, b, 0, cur, NULL, why, sizeof why);
    if (isinf(best_norm)) {
      CHECK_MSG(st == MSCR_ECURRENT || st == MSCR_OK, "status %d", st);
      continue;
    }
    CHECK_MSG(st == MSCR_OK, "feasible by the scan, refused: %s", why);
    if (st != MSCR_OK) continue;
    double nrm = 0.0, pw = 0.0;
    for (int k = 0; k < 4; k++) {
      CHECK(fabs(cur[k]) <= imax[k]);
      nrm += cur[k] * cur[k];
      pw += res[k] * cur[k] * cur[k];
    }
    CHECK_MSG(pw <= p_max, "power %.12g", pw);
    check_makes(s, p, cur, b, 1e-12, "power");
    CHECK_MSG(nrm <= best_norm * (1.0 + 1e-9), "norm %.12g above the scan's %.12g", nrm, best_norm);
    CHECK_MSG(nrm >= best_norm * (1.0 - 1e-4), "norm %.12g far below the scan's %.12g", nrm, best_norm);
    if (free_power > p_max) power_cases++;
  }
  CHECK_MSG(power_cases >= 5, "only %d targets where the power binds", power_cases);
  /* The largest field along d with four coils and the power: at each t of a grid the feasible currents are a
   * segment of the null-space line, scanned for the least power; the largest t whose least power keeps the limit
   * (and whose segment is not empty) is the truth, to the grid's step. */
  int bound_by_power = 0;
  for (int trial = 0; trial < 6; trial++) {
    double d[3], unit_cur[4];
    char why[512] = "";
    random_unit(d);
    mscr_system_currents(free_s, p, d, 0, unit_cur, NULL, why, sizeof why); /* the currents of 1 T along d */
    const double t = mscr_system_max_field_along(s, p, d);
    const int t_steps = 4000, s_steps = 4000;
    const double t_top = 0.1, span = 120.0 / zn;
    double best = 0.0;
    int box_ok_beyond = 0;
    for (int q = 0; q <= t_steps; q++) {
      const double tq = t_top * q / t_steps;
      double least = INFINITY;
      for (int r = 0; r <= s_steps; r++) {
        const double sv = -span + 2.0 * span * r / s_steps;
        double pw = 0.0;
        int ok = 1;
        for (int k = 0; k < 4; k++) {
          const double c = tq * unit_cur[k] + sv * z[k];
          ok &= fabs(c) <= imax[k];
          pw += res[k] * c * c;
        }
        if (ok && pw < least) least = pw;
      }
      if (least <= p_max) best = tq;
      if (isfinite(least) && least > p_max) box_ok_beyond = 1;
    }
    if (box_ok_beyond) bound_by_power++;
    /* The scan's least power is above the true one by its s step at most, so it may place the limit a t step or
     * two early; never later. */
    CHECK_MSG(t >= best - 1e-12 && t <= best + 3.0 * t_top / t_steps, "power LP %.9g, scan %.9g", t, best);
  }
  CHECK(bound_by_power >= 3);
  mscr_system_free(s);
  mscr_system_free(free_s);
}

/* With zero_gradient beyond the limits: refused with the largest field that keeps the gradient zero, which the
 * backward model makes just inside. */
static void test_zero_gradient_limit(void)
{
  tsrc src[8];
  char *cal = random_dipoles(8, src);
  const double imax[8] = {10, 10, 10, 10, 10, 10, 10, 10};
  char *lim = limits_text(8, imax, NULL, 0.0);
  mscr_system *s = parse(cal, lim);
  free(cal);
  free(lim);
  if (!s) return;
  const double p[3] = {0.0, 0.0, 0.0};
  for (int trial = 0; trial < 10; trial++) {
    double d[3], b[3], cur[8], max_zero = -1.0, max_free = -1.0, f[3], g[5];
    char why[512] = "";
    random_unit(d);
    for (int i = 0; i < 3; i++) b[i] = 10.0 * d[i];
    CHECK_STATUS(mscr_system_currents(s, p, b, 1, cur, &max_zero, why, sizeof why), MSCR_ECURRENT);
    CHECK_WHY(why, "zero gradient");
    CHECK_STATUS(mscr_system_currents(s, p, b, 0, cur, &max_free, why, sizeof why), MSCR_ECURRENT);
    CHECK(max_zero > 0.0 && max_zero <= max_free * (1.0 + 1e-12));
    CHECK_NEAR(max_free, mscr_system_max_field_along(s, p, d), 1e-15);
    for (int i = 0; i < 3; i++) b[i] = 0.999 * max_zero * d[i];
    CHECK_STATUS(mscr_system_currents(s, p, b, 1, cur, NULL, why, sizeof why), MSCR_OK);
    mscr_system_field(s, p, cur, f, g);
    for (int i = 0; i < 3; i++) CHECK_NEAR(f[i], b[i], 1e-12);
    for (int i = 0; i < 5; i++) CHECK_NEAR(g[i], 0.0, 1e-10);
    for (int k = 0; k < 8; k++) CHECK(fabs(cur[k]) <= imax[k]);
    for (int i = 0; i < 3; i++) b[i] = 1.001 * max_zero * d[i];
    CHECK_STATUS(mscr_system_currents(s, p, b, 1, cur, NULL, why, sizeof why), MSCR_ECURRENT);
  }
  mscr_system_free(s);
}

/* Every refusal of the backward model and of the LP. */
static void test_backward_errors(void)
{
  tsrc src[3];
  char *cal = random_dipoles(3, src);
  mscr_system *s = parse(cal, NULL);
  free(cal);
  /* Two coils alike: rank 2. */
  tsrc twin[3] = {src[0], src[0], src[1]};
  twin[1].coil = 1, twin[2].coil = 2;
  cal = calibration_text(COILS, 3, twin, 3, 0.05);
  mscr_system *t = parse(cal, NULL);
  free(cal);
  if (!s || !t) return;
  const double p[3] = {0, 0, 0}, b[3] = {0.01, 0, 0}, nan3[3] = {NAN, 0, 0}, zero[3] = {0, 0, 0};
  double cur[3] = {7, 7, 7}, max_field = 42.0;
  char why[512] = "";
  CHECK_STATUS(mscr_system_currents(s, nan3, b, 0, cur, &max_field, why, sizeof why), MSCR_EINVAL);
  CHECK_WHY(why, "point");
  CHECK_STATUS(mscr_system_currents(s, p, nan3, 0, cur, &max_field, why, sizeof why), MSCR_EINVAL);
  CHECK_WHY(why, "field");
  CHECK(max_field == 42.0 && cur[0] == 7.0);
  CHECK_STATUS(mscr_system_currents(s, src[1].pos, b, 0, cur, &max_field, why, sizeof why), MSCR_EINVAL);
  CHECK_WHY(why, "undefined");
  CHECK_STATUS(mscr_system_currents(t, p, b, 0, cur, &max_field, why, sizeof why), MSCR_EINVAL);
  CHECK_WHY(why, "rank 2");
  CHECK(isnan(mscr_system_max_field_along(s, p, zero)));
  CHECK(isnan(mscr_system_max_field_along(s, nan3, b)));
  CHECK(isnan(mscr_system_max_field_along(s, src[1].pos, b)));
  CHECK(mscr_field_limit_at(s, nan3) == NULL);
  mscr_field_limit *l = mscr_field_limit_at(s, src[1].pos);
  CHECK(l && isnan(mscr_field_limit_along(l, b)));
  mscr_field_limit_free(l);
  l = mscr_field_limit_at(s, p);
  CHECK(l && isnan(mscr_field_limit_along(l, zero)));
  mscr_field_limit_free(l);
  /* b = 0 is made by zero currents (no offset), and its maximum is 0. */
  CHECK_STATUS(mscr_system_currents(s, p, zero, 0, cur, &max_field, why, sizeof why), MSCR_OK);
  CHECK(cur[0] == 0.0 && cur[1] == 0.0 && cur[2] == 0.0 && max_field == 0.0);
  mscr_system_free(s);
  mscr_system_free(t);
  /* An offset that the limited currents cannot cancel: zero field is refused, and every direction gives 0 or the
   * field along the offset's side. */
  tsrc off[4];
  free(random_dipoles(3, off));
  off[3] = (tsrc){.coil = 3, .exterior = 0, .order = 1, .coeff = {1.0}, .dir = {0, 0, 1}, .pos = {0, 0, 0}};
  const char *names[4] = {"Coil_0", "Coil_1", "Coil_2", "Offset"};
  cal = calibration_text(names, 4, off, 4, 0.05);
  const double imax[3] = {1, 1, 1};
  char *lim = limits_text(3, imax, NULL, 0.0);
  s = parse(cal, lim);
  free(cal);
  free(lim);
  if (!s) return;
  CHECK_STATUS(mscr_system_currents(s, p, zero, 0, cur, &max_field, why, sizeof why), MSCR_ECURRENT);
  CHECK_WHY(why, "offset");
  CHECK_WHY(mscr_strerror(MSCR_ECURRENT), "current limits");
  CHECK(max_field == 0.0);
  const double up[3] = {0, 0, 1}, down[3] = {0, 0, -1};
  CHECK(mscr_system_max_field_along(s, p, up) == 0.0);
  CHECK(mscr_system_max_field_along(s, p, down) > 0.9);
  mscr_system_free(s);
}

/* The system is read only: four threads at once get what one thread gets. */
typedef struct {
  const mscr_system *s;
  double result[64];
} thread_job;

static void *thread_run(void *arg)
{
  thread_job *job = arg;
  for (int k = 0; k < 64; k++) {
    const double p[3] = {0.001 * k, -0.0005 * k, 0.0}, d[3] = {cos(k), sin(k), 0.3};
    job->result[k] = mscr_system_max_field_along(job->s, p, d);
  }
  return NULL;
}

static void test_threads(void)
{
  tsrc src[8];
  char *cal = random_dipoles(8, src);
  const double imax[8] = {10, 12, 14, 16, 10, 12, 14, 16};
  char *lim = limits_text(8, imax, NULL, 0.0);
  mscr_system *s = parse(cal, lim);
  free(cal);
  free(lim);
  if (!s) return;
  thread_job jobs[4];
  pthread_t threads[4];
  for (int i = 0; i < 4; i++) {
    jobs[i].s = s;
    pthread_create(&threads[i], NULL, thread_run, &jobs[i]);
  }
  for (int i = 0; i < 4; i++) pthread_join(threads[i], NULL);
  thread_job alone = {s, {0}};
  thread_run(&alone);
  for (int i = 0; i < 4; i++) CHECK(memcmp(jobs[i].result, alone.result, sizeof alone.result) == 0);
  /* A limit at a pose takes its directions in the pose's frame: the system's limit along R d. */
  {
    const double q[3] = {0.0, 0.01, 0.0}, c = cos(0.7), sn = sin(0.7);
    const double rotation[9] = {c, -sn, 0.0, sn, c, 0.0, 0.0, 0.0, 1.0}, nan9[9] = {NAN};
    mscr_field_limit *posed = mscr_field_limit_at_pose(s, q, rotation);
    CHECK(mscr_field_limit_at_pose(s, q, nan9) == NULL);
    for (int k = 0; k < 20 && posed; k++) {
      double d[3], rd[3];
      random_unit(d);
      for (int i = 0; i < 3; i++)
        rd[i] = rotation[3 * i] * d[0] + rotation[3 * i + 1] * d[1] + rotation[3 * i + 2] * d[2];
      const double expected = mscr_system_max_field_along(s, q, rd);
      CHECK_NEAR(mscr_field_limit_along(posed, d), expected, 1e-12 * expected);
    }
    mscr_field_limit_free(posed);
  }
  /* A frozen limit outlives its system. */
  const double p[3] = {0.01, 0.0, -0.01}, d[3] = {0.3, -0.2, 0.9};
  mscr_field_limit *l = mscr_field_limit_at(s, p);
  const double before = mscr_system_max_field_along(s, p, d);
  mscr_system_free(s);
  CHECK(l && mscr_field_limit_along(l, d) == before);
  mscr_field_limit_free(l);
}

int main(void)
{
  test_dipole_closed_form();
  test_interior_and_quadrupole();
  test_every_order();
  test_gradient_symmetric();
  test_superposition();
  test_reader_good();
  test_reader_bad();
  test_load_files();
  test_ideal();
  test_backward_min_norm();
  test_backward_zero_gradient();
  test_lp_against_vertices();
  test_backward_null_space();
  test_power();
  test_zero_gradient_limit();
  test_backward_errors();
  test_threads();
  return mscr_test_report("test_system");
}
