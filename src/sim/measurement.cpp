#include "measurement.h"

#include <new>

#include <gsl/gsl_randist.h>

namespace mscr_sim
{

TipNoise::TipNoise(double sigma, unsigned long seed) : sigma_(sigma), rng_(gsl_rng_alloc(gsl_rng_mt19937))
{
  if (!rng_) throw std::bad_alloc();
  gsl_rng_set(rng_.get(), seed);
}

void TipNoise::add(double tip[3])
{
  if (sigma_ == 0.0) return;
  for (int k = 0; k < 3; ++k)
    tip[k] += gsl_ran_gaussian(rng_.get(), sigma_);
}

}  // namespace mscr_sim
