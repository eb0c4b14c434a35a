/* Material law of a voxel: magnetisation and shear modulus from the particle volume fraction phi. */
#ifndef MSCR_MATERIAL_H
#define MSCR_MATERIAL_H

#include <stddef.h>

#include "mscr/mscr_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest volume fraction of dispersed particles; phi = MSCR_PHI_RIGID is an embedded rigid magnet. */
#define MSCR_PHI_PARTICLES_MAX 0.4
#define MSCR_PHI_RIGID 1.0

/* The paper's set of values a voxel may take: particle fractions 0 to 0.4 in steps of 0.1, and the rigid magnet. The
 * default of the GA's allowed set and of `mscr certify --phi-set`. */
#define MSCR_MATERIAL_PHI_SET_SIZE 6
extern const double mscr_material_phi_set[MSCR_MATERIAL_PHI_SET_SIZE];

typedef struct {
  double length;                /* [m] length L of the magnetic distal portion. Default 0.03. */
  double diameter;              /* [m] diameter D of the rod. Default 0.003. */
  double matrix_shear_modulus;  /* [Pa] shear modulus G0 of the polymer matrix. Default 400e3. */
  double particle_magnetization;/* [A/m] remanent magnetisation M0 of the particles (and of a rigid magnet).
                                   Default 640e3. */
} mscr_material;

/* Fill m with the paper's values documented above. */
void mscr_material_default(mscr_material *m);

/* MSCR_OK when every member is finite and positive; otherwise MSCR_EINVAL with a sentence in why. */
mscr_status mscr_material_check(const mscr_material *m, char *why, size_t why_size);

/* Nonzero when phi is a volume fraction the model accepts: 0 <= phi <= 0.4, or exactly 1 (rigid magnet). */
int mscr_material_phi_is_valid(double phi);

/* [A/m] M = M0 phi. */
double mscr_material_magnetization(const mscr_material *m, double phi);

/* [Pa] Mooney's law G = G0 exp(2.5 phi / (1 - 1.35 phi)) for phi <= 0.4; INFINITY for a rigid magnet. */
double mscr_material_shear_modulus(const mscr_material *m, double phi);

/* [m^2] cross-section A = pi D^2 / 4. */
double mscr_material_cross_section(const mscr_material *m);

/* [N m^2] bending stiffness EI = 3 G pi D^4 / 64 of an incompressible rod (E = 3 G) of shear modulus G [Pa]. */
double mscr_material_bending_stiffness(const mscr_material *m, double shear_modulus);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_MATERIAL_H */
