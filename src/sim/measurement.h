// The simulated tip tracker of mscr_sim_node, without ROS: Gaussian noise on each measured tip from a seeded
// generator, and the delay between a state and its measurement.
#ifndef MSCR_PLANNER_SIM_MEASUREMENT_H
#define MSCR_PLANNER_SIM_MEASUREMENT_H

#include <deque>
#include <memory>
#include <utility>

#include <gsl/gsl_rng.h>

namespace mscr_sim
{

// Independent Gaussian noise of standard deviation sigma [m] on each coordinate of each measured tip. The generator
// is GSL's MT19937 seeded with seed, so that a run is repeated exactly on any machine (GSL's Gaussian, unlike the C++
// standard library's distributions, is the same everywhere). sigma 0 adds nothing and draws nothing.
class TipNoise
{
public:
  // Throws std::bad_alloc without memory.
  TipNoise(double sigma, unsigned long seed);
  // tip [m] plus the noise of one measurement.
  void add(double tip[3]);
  double sigma() const { return sigma_; }

private:
  struct Deleter {
    void operator()(gsl_rng* r) const { gsl_rng_free(r); }
  };
  double sigma_;
  std::unique_ptr<gsl_rng, Deleter> rng_;
};

// States stamped with the time [s] they began to hold, measured `latency` [s] later: what a tracker that delivers each
// sample that long after it was taken shows at a given time. Times must not decrease from one push to the next.
template <class T>
class DelayLine
{
public:
  explicit DelayLine(double latency) : latency_(latency) {}
  void push(double time, const T& state) { line_.emplace_back(time, state); }
  // The latest state that began at least latency before now (older ones are dropped); nullptr while there is none.
  const T* due(double now)
  {
    while (line_.size() > 1 && line_[1].first <= now - latency_)
      line_.pop_front();
    if (line_.empty() || line_.front().first > now - latency_) return nullptr;
    return &line_.front().second;
  }
  // [s] when the state due() gave began.
  double dueTime() const { return line_.front().first; }
  size_t size() const { return line_.size(); }

private:
  double latency_;
  std::deque<std::pair<double, T>> line_;
};

}  // namespace mscr_sim

#endif  // MSCR_PLANNER_SIM_MEASUREMENT_H
