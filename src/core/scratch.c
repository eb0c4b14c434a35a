#include <stdlib.h>

#include "out_of_plane.h"
#include "solver.h"

mscr_scratch *mscr_scratch_alloc(size_t n_elements)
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
  w->path_cap = 512;
  w->path = malloc(w->path_cap * sizeof *w->path);
  if (!w->path) {
    mscr_scratch_free(w);
    return NULL;
  }
  return w;
}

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
  free(w);
}
