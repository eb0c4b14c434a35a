// The estimate of the model's mismatch from measured tips, without ROS (docs/loop.md). In a uniform field the planar
// equilibrium of a free tip depends on the magnetisation and the stiffness only through the ratio A M / EI times B:
// a catheter whose EI is s times the model's and whose A M is m times the model's, in a field offset by b0, holds
// under the commanded field B the model's equilibrium of the field r (B + b0), r = m / s. So the estimate is the
// ratio r and the offset b0 (four numbers), not s and m apart. Each measured tip at a commanded field and advance
// is compared with the model's ramp-state tip at r (B + b0); the estimate is updated by an iterated recursive least
// squares fit: Gauss-Newton on the Gaussian prior plus the residuals of the last `window` measurements, from the
// previous estimate, the Jacobian by forward finite differences of the core's forward solve, each step clamped to
// the bounds.
#ifndef MSCR_PLANNER_NODE_MODEL_ESTIMATOR_H
#define MSCR_PLANNER_NODE_MODEL_ESTIMATOR_H

#include <memory>
#include <string>
#include <vector>

#include "mscr/mscr_catheter.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_rod.h"

namespace mscr_planner
{

// The estimated parameters: the field the model's catheter feels is ratio (B + field_offset) for a commanded B.
struct MismatchEstimate {
  double ratio = 1.0;                        // [1] r = (A M scale) / (EI scale)
  double field_offset[3] = {0.0, 0.0, 0.0};  // [T] b0, in the clamp's frame
};

struct EstimatorSpec {
  MismatchEstimate prior;                  // the model as designed: r = 1, no offset
  double ratio_sigma = 0.3;             // [1] prior standard deviation of r (stiffness and magnetisation to 20 %)
  double offset_sigma = 2e-3;           // [T] prior standard deviation of each component of b0
  double tip_sigma = 1e-4;              // [m] standard deviation of a measured tip's coordinates (the tracker)
  double ratio_min = 0.5, ratio_max = 2.0;  // [1] bounds of r
  double offset_max = 5e-3;             // [T] bound of each component of b0
  double ratio_step = 1e-4;             // [1] the finite-difference step of r
  double offset_step = 1e-6;            // [T] the finite-difference step of b0
  int iterations = 3;                   // Gauss-Newton iterations per measurement
  unsigned window = 8;                  // the measurements fitted at once (the newest ones)
};

class ModelEstimator
{
public:
  // For the plain rod `plain` (copied into a kit) on shaft, up to advance_max [m], with the solver's parameters (its
  // max_field is raised by the offset's bound so that every field r (B + b0) of the bounds is solved). Throws
  // std::bad_alloc, std::invalid_argument for a spec out of range or a rod the core refuses.
  ModelEstimator(const mscr_rod& plain, const mscr_shaft& shaft, double advance_max, const mscr_params& params,
                 const EstimatorSpec& spec);

  const MismatchEstimate& estimate() const { return estimate_; }
  // The estimate's covariance, row-major 4 x 4 over (r, b0x, b0y, b0z): the inverse of the fit's Gauss-Newton
  // information (the prior's and the window's).
  const double* covariance() const { return covariance_; }
  // Measurements taken since the start or the last reset (the fit uses the newest `window` of them).
  unsigned measurements() const { return measurements_; }
  // Back to the prior.
  void reset();

  // [m] The model's tip (its ramp state) under the commanded field [T] at advance [m] with the estimate e. "" when
  // solved, else why not.
  std::string predict(const MismatchEstimate& e, const double field[3], double advance, double tip[3]);

  // Take the measured tip [m] at the commanded field [T] and advance [m] and fit again. "" when the estimate was
  // updated (this measurement's residual before and after in *before, *after [m], either may be null), else the
  // sentence that says why not, and the estimate and the measurements are kept as they were.
  std::string update(const double field[3], double advance, const double measured[3], double* before,
                     double* after);

private:
  struct KitDeleter {
    void operator()(mscr_catheter* c) const { mscr_catheter_free(c); }
  };
  std::unique_ptr<mscr_catheter, KitDeleter> kit_;
  mscr_params params_;
  EstimatorSpec spec_;
  MismatchEstimate estimate_;
  double covariance_[16];
  unsigned measurements_ = 0;
  struct Measurement {
    double field[3];  // [T] commanded
    double advance;   // [m]
    double tip[3];    // [m] measured
  };
  std::vector<Measurement> window_;  // the newest ones, oldest first
};

// The estimate's four numbers as a vector (r, b0x, b0y, b0z) and back.
void estimateToVector(const MismatchEstimate& e, double v[4]);
MismatchEstimate estimateOfVector(const double v[4]);

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_MODEL_ESTIMATOR_H
