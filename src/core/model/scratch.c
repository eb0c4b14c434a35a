#include <stdlib.h>

#include "out_of_plane.h"
#include "solver.h"

/* The arrays of one scratch; with_solvers adds what reach, force and score need besides: their states and, for
 * reach, the coarse rod and its own (plain) scratch. */
static mscr_scratch *scratch_alloc(size_t n_elements, int with_solvers)
{
  if (n_elements == 0) return NULL;
  mscr_scratch *w = calloc(1, sizeof *w);
  if (!w) return NULL;
  w->capacity = n_elements;
  double **arrays[] = {&w->theta, &w->diag, &w->off, &w->c1, &w->c2, &w->z1, &w->z2};
  for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++) {
    *arrays[i] = calloc(n_elements, sizeof(double));
    if (!*arrays[i]) {
      mscr_scratch_free(w);
      return NULL;
    }
  }
  w->lift = calloc(MSCR_OUT_OF_PLANE_WORK(n_elements), sizeof(double));
  if (!w->lift) {
    mscr_scratch_free(w);
    return NULL;
  }
  w->path_cap = MSCR_SCRATCH_PATH_POINTS;
  w->path = malloc(w->path_cap * sizeof *w->path);
  if (!w->path) {
    mscr_scratch_free(w);
    return NULL;
  }
  if (with_solvers) {
    for (size_t i = 0; i < MSCR_SCRATCH_STATES; i++)
      if (!(w->states[i] = mscr_state_alloc(n_elements))) {
        mscr_scratch_free(w);
        return NULL;
      }
    /* A rod has at most as many voxels as elements. */
    w->coarse_rod = mscr_rod_alloc(n_elements, n_elements);
    w->coarse = scratch_alloc(n_elements, 0);
    if (!w->coarse_rod || !w->coarse) {
      mscr_scratch_free(w);
      return NULL;
    }
  }
  return w;
}

mscr_scratch *mscr_scratch_alloc(size_t n_elements) { return scratch_alloc(n_elements, 1); }

void mscr_scratch_free(mscr_scratch *w)
{
  if (!w) return;
  free(w->theta);
  free(w->diag);
  free(w->off);
  free(w->c1);
  free(w->c2);
  free(w->z1);
  free(w->z2);
  free(w->lift);
  free(w->path);
  for (size_t i = 0; i < MSCR_SCRATCH_STATES; i++)
    mscr_state_free(w->states[i]);
  mscr_rod_free(w->coarse_rod);
  mscr_scratch_free(w->coarse);
  free(w);
}

mscr_state *mscr_scratch_state(mscr_scratch *w, size_t i, size_t n_elements)
{
  mscr_state *s = w->states[i];
  s->n_elements = n_elements;
  return s;
}
