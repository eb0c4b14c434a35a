#include <stdlib.h>

#include "solver.h"

mscr_workspace *mscr_workspace_alloc(size_t n_elements)
{
  if (n_elements == 0) return NULL;
  mscr_workspace *w = calloc(1, sizeof *w);
  if (!w) return NULL;
  w->capacity = n_elements;
  double **arrays[] = {&w->theta, &w->diag, &w->off, &w->c1, &w->c2, &w->z1, &w->z2};
  for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++) {
    *arrays[i] = calloc(n_elements, sizeof(double));
    if (!*arrays[i]) {
      mscr_workspace_free(w);
      return NULL;
    }
  }
  w->path_cap = 512;
  w->path = malloc(w->path_cap * sizeof *w->path);
  if (!w->path) {
    mscr_workspace_free(w);
    return NULL;
  }
  return w;
}

void mscr_workspace_free(mscr_workspace *w)
{
  if (!w) return;
  free(w->theta);
  free(w->diag);
  free(w->off);
  free(w->c1);
  free(w->c2);
  free(w->z1);
  free(w->z2);
  free(w->path);
  free(w);
}
