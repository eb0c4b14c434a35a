#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "advance.h"
#include "mscr/mscr_rod.h"
#include "why.h"

/* A rod's arrays for n_voxels voxels and n_elements elements, zeroed; NULL when out of memory. */
static mscr_rod *rod_arrays(size_t n_voxels, size_t n_elements)
{
  mscr_rod *r = calloc(1, sizeof *r);
  if (!r) return NULL;
  r->phi = calloc(n_voxels, sizeof *r->phi);
  r->stiffness = calloc(n_elements, sizeof *r->stiffness);
  r->bending = calloc(n_elements, sizeof *r->bending);
  r->compliance = calloc(n_elements, sizeof *r->compliance);
  r->moment = calloc(n_elements, sizeof *r->moment);
  r->rigid = calloc(n_elements, sizeof *r->rigid);
  if (!r->phi || !r->stiffness || !r->bending || !r->compliance || !r->moment || !r->rigid) {
    mscr_rod_free(r);
    return NULL;
  }
  r->n_elements = n_elements;
  r->n_voxels = n_voxels;
  return r;
}

mscr_rod *mscr_rod_alloc(size_t n_voxels, size_t n_elements)
{
  if (n_voxels == 0 || n_elements == 0 || n_elements % n_voxels != 0) return NULL;
  return rod_arrays(n_voxels, n_elements);
}

mscr_status mscr_rod_from_design(const mscr_material *material, const double *phi, size_t n_voxels,
                                 const mscr_params *p, mscr_rod **rod, char *why, size_t why_size)
{
  mscr_status st;
  if (!rod) return mscr_why(MSCR_EINVAL, why, why_size, "no rod pointer given");
  *rod = NULL;
  if ((st = mscr_material_check(material, why, why_size)) != MSCR_OK) return st;
  if ((st = mscr_params_check(p, why, why_size)) != MSCR_OK) return st;
  if (!phi || n_voxels == 0) return mscr_why(MSCR_EINVAL, why, why_size, "the design has no voxels");
  for (size_t v = 0; v < n_voxels; v++) {
    if (!mscr_material_phi_is_valid(phi[v]))
      return mscr_why(MSCR_EINVAL, why, why_size,
                      "voxel %zu has volume fraction %g; allowed are 0 to %g, or exactly %g (rigid magnet)", v + 1,
                      phi[v], MSCR_PHI_PARTICLES_MAX, MSCR_PHI_RIGID);
  }
  const size_t k = p->elements;
  if (k % n_voxels != 0)
    return mscr_why(MSCR_EINVAL, why, why_size, "elements (%zu) must be a multiple of the voxel count (%zu)", k,
                    n_voxels);
  mscr_rod *r = mscr_rod_alloc(n_voxels, k);
  if (!r) return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
  mscr_rod_set_design(r, material, phi, p);
  *rod = r;
  return MSCR_OK;
}

mscr_rod *mscr_rod_clone(const mscr_rod *rod)
{
  if (!rod) return NULL;
  mscr_rod *r = rod_arrays(rod->n_voxels, rod->n_elements);
  if (!r) return NULL;
  const size_t k = rod->n_elements;
  r->length = rod->length;
  r->ds = rod->ds;
  r->n_shaft = rod->n_shaft;
  r->shaft_ds = rod->shaft_ds;
  r->advance = rod->advance;
  r->offset = rod->offset;
  r->scheme = rod->scheme;
  memcpy(r->phi, rod->phi, rod->n_voxels * sizeof *r->phi);
  memcpy(r->stiffness, rod->stiffness, k * sizeof *r->stiffness);
  memcpy(r->bending, rod->bending, k * sizeof *r->bending);
  memcpy(r->compliance, rod->compliance, k * sizeof *r->compliance);
  memcpy(r->moment, rod->moment, k * sizeof *r->moment);
  memcpy(r->rigid, rod->rigid, k * sizeof *r->rigid);
  return r;
}

mscr_status mscr_rod_set_design(mscr_rod *rod, const mscr_material *material, const double *phi, const mscr_params *p)
{
  if (!rod || !material || !phi || !p || rod->n_elements - rod->n_shaft != p->elements || rod->n_voxels == 0 ||
      p->elements % rod->n_voxels != 0)
    return MSCR_EINVAL;
  for (size_t v = 0; v < rod->n_voxels; v++)
    if (!mscr_material_phi_is_valid(phi[v])) return MSCR_EINVAL;
  const double area = mscr_material_cross_section(material);
  const size_t first = rod->n_shaft, per_voxel = p->elements / rod->n_voxels;
  memcpy(rod->phi, phi, rod->n_voxels * sizeof *phi);
  rod->length = material->length;
  rod->ds = material->length / (double)p->elements;
  for (size_t i = first; i < rod->n_elements; i++) {
    const double f = phi[(i - first) / per_voxel];
    double g = mscr_material_shear_modulus(material, f);
    if (isinf(g) && p->rigid_modulus_ratio > 0.0) g = p->rigid_modulus_ratio * material->matrix_shear_modulus;
    rod->stiffness[i] = isinf(g) ? INFINITY : mscr_material_bending_stiffness(material, g);
    rod->moment[i] = area * mscr_material_magnetization(material, f);
  }
  rod->scheme = p->scheme;
  mscr_rod_joints(rod, first, rod->n_elements);
  return MSCR_OK;
}

void mscr_rod_joints(mscr_rod *r, size_t from, size_t to)
{
  for (size_t i = from; i < to; i++) {
    const double ei = r->stiffness[i], len = mscr_rod_element_length(r, i);
    if (r->scheme == MSCR_SCHEME_PAPER) {
      r->rigid[i] = isinf(ei);
      r->bending[i] = ei;
      r->compliance[i] = r->rigid[i] ? 0.0 : len * r->ds / ei;
      continue;
    }
    /* The two half elements between the midpoints of elements i - 1 and i in series (a rigid one adds nothing);
     * at the clamp, the half element between it and element 0's midpoint. */
    double series = 0.5 * len / ei;
    if (i > 0) series += 0.5 * mscr_rod_element_length(r, i - 1) / r->stiffness[i - 1];
    r->rigid[i] = series == 0.0;
    r->bending[i] = r->rigid[i] ? INFINITY : len / series;
    r->compliance[i] = series * r->ds;
  }
}

void mscr_shaft_default(mscr_shaft *s, const mscr_material *m)
{
  s->shear_modulus = m->matrix_shear_modulus;
  s->diameter = m->diameter;
  s->rigid = 0;
}

int mscr_shaft_equal(const mscr_shaft *a, const mscr_shaft *b)
{
  return a->shear_modulus == b->shear_modulus && a->diameter == b->diameter && !a->rigid == !b->rigid;
}

mscr_status mscr_shaft_check(const mscr_shaft *s, char *why, size_t why_size)
{
  if (!s) return mscr_why(MSCR_EINVAL, why, why_size, "no shaft given");
  mscr_status st = mscr_check_positive(s->shear_modulus, "shaft shear modulus", "Pa", why, why_size);
  if (st == MSCR_OK) st = mscr_check_positive(s->diameter, "shaft diameter", "m", why, why_size);
  return st;
}

/* Shaft elements of the plain rod advanced by s on the shaft; SIZE_MAX for an advance that is not finite or that needs
 * more elements than a size_t counts. */
static size_t shaft_elements(const mscr_rod *plain, const mscr_shaft *shaft, double s)
{
  if (!isfinite(s)) return SIZE_MAX;
  if (!(s >= MSCR_SHAFT_ELEMENT_MIN * plain->ds) || shaft->rigid) return 0;
  const double n = ceil(s / plain->ds * (1.0 - 1e-12));
  return n < (double)(SIZE_MAX / 2) ? (size_t)n : SIZE_MAX;
}

size_t mscr_rod_elements_at(const mscr_rod *plain, const mscr_shaft *shaft, double advance)
{
  if (!plain || !shaft) return SIZE_MAX;
  const size_t n = shaft_elements(plain, shaft, advance);
  return n <= SIZE_MAX - plain->n_elements ? n + plain->n_elements : SIZE_MAX;
}

mscr_status mscr_rod_advance_check(const mscr_rod *rod, const mscr_shaft *shaft, double s, char *why, size_t why_size)
{
  mscr_status st;
  if (!rod) return mscr_why(MSCR_EINVAL, why, why_size, "no rod given");
  if (rod->advance != 0.0 || rod->n_shaft != 0)
    return mscr_why(MSCR_EINVAL, why, why_size, "the rod is advanced already (by %g m)", rod->advance);
  if ((st = mscr_shaft_check(shaft, why, why_size)) != MSCR_OK) return st;
  const double s_max = MSCR_ADVANCE_MAX_LENGTHS * rod->length;
  if (!isfinite(s) || s < 0.0 || s > s_max)
    return mscr_why(MSCR_EINVAL, why, why_size, "advance must be finite and in [0, %g] m (got %g m)", s_max, s);
  const size_t n = mscr_rod_elements_at(rod, shaft, s);
  if (n > MSCR_ELEMENTS_MAX)
    return mscr_why(MSCR_EINVAL, why, why_size,
                    "the advance %g m makes a rod of %zu elements (%zu of the shaft and %zu of the magnetic portion), "
                    "above the bound of %d elements",
                    s, n, n - rod->n_elements, rod->n_elements, MSCR_ELEMENTS_MAX);
  return MSCR_OK;
}

void mscr_rod_fill_advanced(mscr_rod *r, const mscr_rod *rod, const mscr_shaft *shaft, double s)
{
  const size_t n = shaft_elements(rod, shaft, s);
  const size_t k = rod->n_elements;
  r->n_elements = n + k;
  r->n_voxels = rod->n_voxels;
  r->length = rod->length;
  r->ds = rod->ds;
  r->n_shaft = n;
  r->shaft_ds = n > 0 ? s / (double)n : 0.0;
  /* A soft shaft advanced by less than its shortest element is the plain rod. */
  r->advance = n > 0 || shaft->rigid ? s : 0.0;
  r->offset = shaft->rigid ? s : 0.0;
  if (r->phi != rod->phi) memcpy(r->phi, rod->phi, rod->n_voxels * sizeof *r->phi);
  r->scheme = rod->scheme;
  /* E = 3 G of the incompressible matrix, as for the voxels. */
  const double ei = n > 0 ? 3.0 * shaft->shear_modulus * M_PI * pow(shaft->diameter, 4) / 64.0 : 0.0;
  for (size_t i = 0; i < n; i++) {
    r->stiffness[i] = ei;
    r->moment[i] = 0.0;
  }
  memcpy(r->stiffness + n, rod->stiffness, k * sizeof *r->stiffness);
  memcpy(r->bending + n, rod->bending, k * sizeof *r->bending);
  memcpy(r->compliance + n, rod->compliance, k * sizeof *r->compliance);
  memcpy(r->moment + n, rod->moment, k * sizeof *r->moment);
  memcpy(r->rigid + n, rod->rigid, k * sizeof *r->rigid);
  /* The shaft's joints, and the one between it and the magnetic portion, which is the plain rod's clamp joint no
   * more. */
  if (n > 0) mscr_rod_joints(r, 0, n + 1);
}

mscr_rod *mscr_rod_alloc_room(size_t n_voxels, size_t capacity)
{
  if (n_voxels == 0 || capacity == 0) return NULL;
  return rod_arrays(n_voxels, capacity);
}

mscr_status mscr_rod_advance(const mscr_rod *rod, const mscr_shaft *shaft, double s, mscr_rod **out, char *why,
                             size_t why_size)
{
  mscr_status st;
  if (!out) return mscr_why(MSCR_EINVAL, why, why_size, "no rod pointer given");
  *out = NULL;
  if ((st = mscr_rod_advance_check(rod, shaft, s, why, why_size)) != MSCR_OK) return st;
  mscr_rod *r = rod_arrays(rod->n_voxels, mscr_rod_elements_at(rod, shaft, s));
  if (!r) return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
  mscr_rod_fill_advanced(r, rod, shaft, s);
  *out = r;
  return MSCR_OK;
}

void mscr_rod_free(mscr_rod *rod)
{
  if (!rod) return;
  free(rod->phi);
  free(rod->stiffness);
  free(rod->bending);
  free(rod->compliance);
  free(rod->moment);
  free(rod->rigid);
  free(rod);
}

int mscr_rod_is_inert(const mscr_rod *rod)
{
  int flexible = 0, magnetic = 0;
  for (size_t i = 0; i < rod->n_elements; i++) {
    if (!rod->rigid[i]) flexible = 1;
    if (rod->moment[i] != 0.0) magnetic = 1;
  }
  return !(flexible && magnetic);
}
