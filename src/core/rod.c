#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mscr/mscr_rod.h"
#include "why.h"

mscr_status mscr_rod_alloc(const mscr_material *material, const double *phi, size_t n_voxels,
                           const mscr_params *p, mscr_rod **rod, char *why, size_t why_size)
{
  mscr_status st;
  if (!rod) return mscr_why(MSCR_EINVAL, why, why_size, "no rod pointer given");
  *rod = NULL;
  if ((st = mscr_material_check(material, why, why_size)) != MSCR_OK) return st;
  if ((st = mscr_params_check(p, why, why_size)) != MSCR_OK) return st;
  if (!phi || n_voxels == 0) return mscr_why(MSCR_EINVAL, why, why_size, "the design has no voxels");
  for (size_t v = 0; v < n_voxels; v++) {
    if (!mscr_phi_is_valid(phi[v]))
      return mscr_why(MSCR_EINVAL, why, why_size,
                      "voxel %zu has volume fraction %g; allowed are 0 to %g, or exactly %g (rigid magnet)", v + 1,
                      phi[v], MSCR_PHI_PARTICLES_MAX, MSCR_PHI_RIGID);
  }
  const size_t k = p->elements;
  if (k % n_voxels != 0)
    return mscr_why(MSCR_EINVAL, why, why_size, "elements (%zu) must be a multiple of the voxel count (%zu)", k,
                    n_voxels);

  mscr_rod *r = calloc(1, sizeof *r);
  if (!r) return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
  r->phi = malloc(n_voxels * sizeof *r->phi);
  r->stiffness = malloc(k * sizeof *r->stiffness);
  r->compliance = malloc(k * sizeof *r->compliance);
  r->moment = malloc(k * sizeof *r->moment);
  r->rigid = malloc(k * sizeof *r->rigid);
  if (!r->phi || !r->stiffness || !r->compliance || !r->moment || !r->rigid) {
    mscr_rod_free(r);
    return mscr_why(MSCR_ENOMEM, why, why_size, "out of memory");
  }
  r->n_elements = k;
  r->n_voxels = n_voxels;
  r->length = material->length;
  r->ds = material->length / (double)k;
  mscr_rod_set_design(r, material, phi, p);
  *rod = r;
  return MSCR_OK;
}

mscr_status mscr_rod_set_design(mscr_rod *rod, const mscr_material *material, const double *phi,
                                const mscr_params *p)
{
  if (!rod || !material || !phi || !p || rod->n_elements != p->elements || rod->n_voxels == 0 ||
      rod->n_elements % rod->n_voxels != 0)
    return MSCR_EINVAL;
  for (size_t v = 0; v < rod->n_voxels; v++)
    if (!mscr_phi_is_valid(phi[v])) return MSCR_EINVAL;
  const double area = mscr_cross_section(material);
  const size_t per_voxel = rod->n_elements / rod->n_voxels;
  memcpy(rod->phi, phi, rod->n_voxels * sizeof *phi);
  rod->length = material->length;
  rod->ds = material->length / (double)rod->n_elements;
  for (size_t i = 0; i < rod->n_elements; i++) {
    const double f = phi[i / per_voxel];
    double g = mscr_shear_modulus(material, f);
    int rigid = 0;
    if (isinf(g)) {
      if (p->rigid_modulus_ratio > 0.0)
        g = p->rigid_modulus_ratio * material->matrix_shear_modulus;
      else
        rigid = 1;
    }
    rod->rigid[i] = (unsigned char)rigid;
    rod->stiffness[i] = rigid ? INFINITY : mscr_bending_stiffness(material, g);
    rod->compliance[i] = rigid ? 0.0 : rod->ds * rod->ds / rod->stiffness[i];
    rod->moment[i] = area * mscr_magnetization(material, f);
  }
  return MSCR_OK;
}

void mscr_rod_free(mscr_rod *rod)
{
  if (!rod) return;
  free(rod->phi);
  free(rod->stiffness);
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
