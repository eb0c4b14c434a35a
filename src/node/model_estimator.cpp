#include "model_estimator.h"

#include <cmath>
#include <cstring>
#include <new>
#include <stdexcept>

#include "format.h"
#include "mscr/mscr_shape.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_status.h"

namespace mscr_planner
{
namespace
{
const int kN = 4;  // r, b0x, b0y, b0z

// Solve the symmetric positive definite a x = b in place (a is overwritten by its Cholesky factor); false when a is
// not positive definite.
bool choleskySolve(double a[kN * kN], double b[kN])
{
  for (int j = 0; j < kN; ++j) {
    double d = a[j * kN + j];
    for (int k = 0; k < j; ++k) d -= a[j * kN + k] * a[j * kN + k];
    if (!(d > 0.0)) return false;
    a[j * kN + j] = std::sqrt(d);
    for (int i = j + 1; i < kN; ++i) {
      double s = a[i * kN + j];
      for (int k = 0; k < j; ++k) s -= a[i * kN + k] * a[j * kN + k];
      a[i * kN + j] = s / a[j * kN + j];
    }
  }
  for (int i = 0; i < kN; ++i) {
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= a[i * kN + k] * b[k];
    b[i] = s / a[i * kN + i];
  }
  for (int i = kN - 1; i >= 0; --i) {
    double s = b[i];
    for (int k = i + 1; k < kN; ++k) s -= a[k * kN + i] * b[k];
    b[i] = s / a[i * kN + i];
  }
  return true;
}

// The inverse of a symmetric positive definite matrix, by kN solves; false when it is not.
bool invert(const double a[kN * kN], double inverse[kN * kN])
{
  for (int c = 0; c < kN; ++c) {
    double f[kN * kN], e[kN] = {0.0, 0.0, 0.0, 0.0};
    std::memcpy(f, a, sizeof f);
    e[c] = 1.0;
    if (!choleskySolve(f, e)) return false;
    for (int r = 0; r < kN; ++r) inverse[r * kN + c] = e[r];
  }
  return true;
}

double distance3(const double a[3], const double b[3])
{
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}
}  // namespace

void estimateToVector(const MismatchEstimate& e, double v[4])
{
  v[0] = e.ratio;
  for (int k = 0; k < 3; ++k) v[1 + k] = e.field_offset[k];
}

MismatchEstimate estimateOfVector(const double v[4])
{
  MismatchEstimate e;
  e.ratio = v[0];
  for (int k = 0; k < 3; ++k) e.field_offset[k] = v[1 + k];
  return e;
}

ModelEstimator::ModelEstimator(const mscr_rod& plain, const mscr_shaft& shaft, double advance_max,
                               const mscr_params& params, const EstimatorSpec& spec)
    : params_(params), spec_(spec)
{
  const bool ok = spec.ratio_sigma > 0.0 && spec.offset_sigma > 0.0 && spec.tip_sigma > 0.0 &&
                  spec.ratio_min > 0.0 && spec.ratio_min <= spec.prior.ratio && spec.prior.ratio <= spec.ratio_max &&
                  std::isfinite(spec.ratio_max) && spec.offset_max >= 0.0 && std::isfinite(spec.offset_max) &&
                  spec.ratio_step > 0.0 && spec.offset_step > 0.0 && spec.iterations >= 1 && spec.window >= 1 &&
                  std::fabs(spec.prior.field_offset[0]) <= spec.offset_max &&
                  std::fabs(spec.prior.field_offset[1]) <= spec.offset_max &&
                  std::fabs(spec.prior.field_offset[2]) <= spec.offset_max;
  if (!ok) throw std::invalid_argument("the estimator's spec is out of range");
  char why[256] = "";
  if (mscr_catheter_check(&plain, &shaft, advance_max, why, sizeof why) != MSCR_OK) throw std::invalid_argument(why);
  kit_.reset(mscr_catheter_alloc(&plain, &shaft, advance_max));
  if (!kit_) throw std::bad_alloc();
  // The largest field the estimate may make of a commanded one within max_field.
  params_.max_field = spec.ratio_max * (params.max_field + std::sqrt(3.0) * spec.offset_max);
  reset();
}

void ModelEstimator::reset()
{
  estimate_ = spec_.prior;
  std::memset(covariance_, 0, sizeof covariance_);
  covariance_[0] = spec_.ratio_sigma * spec_.ratio_sigma;
  for (int k = 1; k < kN; ++k) covariance_[k * kN + k] = spec_.offset_sigma * spec_.offset_sigma;
  measurements_ = 0;
  window_.clear();
}

std::string ModelEstimator::predict(const MismatchEstimate& e, const double field[3], double advance, double tip[3])
{
  double b[3];
  for (int k = 0; k < 3; ++k) b[k] = e.ratio * (field[k] + e.field_offset[k]);
  double strength, angle, azimuth;
  mscr_space_field_of_vector(b, &strength, &angle, &azimuth);
  char why[256] = "";
  if (mscr_catheter_set_advance(kit_.get(), advance, why, sizeof why) != MSCR_OK) return why;
  const mscr_status st =
      mscr_shape_solve(kit_->rod, strength, angle, &params_, kit_->scratch, kit_->free_state);
  if (st != MSCR_OK) return format("the model's tip at %g T could not be solved: %s", strength, mscr_strerror(st));
  mscr_space_from_plane(kit_->free_state->tip_x, kit_->free_state->tip_y, azimuth, tip);
  return "";
}

std::string ModelEstimator::update(const double field[3], double advance, const double measured[3], double* before,
                                   double* after)
{
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(field[k]) || !std::isfinite(measured[k]))
      return "the field and the measured tip must be finite";
  double tip[3];
  std::string failed = predict(estimate_, field, advance, tip);
  if (!failed.empty()) return failed;
  const double residual_before = distance3(measured, tip);
  std::vector<Measurement> window = window_;
  Measurement m;
  std::memcpy(m.field, field, sizeof m.field);
  m.advance = advance;
  std::memcpy(m.tip, measured, sizeof m.tip);
  window.push_back(m);
  while (window.size() > spec_.window) window.erase(window.begin());

  // The unknowns scaled by their prior deviations, so that the normal equations are of order one.
  const double scale[kN] = {spec_.ratio_sigma, spec_.offset_sigma, spec_.offset_sigma, spec_.offset_sigma};
  const double step[kN] = {spec_.ratio_step, spec_.offset_step, spec_.offset_step, spec_.offset_step};
  const double lo[kN] = {spec_.ratio_min, -spec_.offset_max, -spec_.offset_max, -spec_.offset_max};
  const double hi[kN] = {spec_.ratio_max, spec_.offset_max, spec_.offset_max, spec_.offset_max};
  double prior[kN], theta[kN];
  estimateToVector(spec_.prior, prior);
  estimateToVector(estimate_, theta);
  const double w = 1.0 / (spec_.tip_sigma * spec_.tip_sigma);
  double h[kN * kN];
  for (int iteration = 0; iteration < spec_.iterations; ++iteration) {
    // The normal equations of the prior (identity in the scaled unknowns) and of every residual of the window, the
    // Jacobian of each tip by forward differences of the forward solve.
    double g[kN];
    for (int i = 0; i < kN; ++i) {
      g[i] = -(theta[i] - prior[i]) / scale[i];
      for (int j = 0; j < kN; ++j) h[i * kN + j] = i == j ? 1.0 : 0.0;
    }
    const MismatchEstimate at = estimateOfVector(theta);
    for (const Measurement& x : window) {
      double t0[3], jacobian[3][kN];
      failed = predict(at, x.field, x.advance, t0);
      if (!failed.empty()) return failed;
      for (int j = 0; j < kN; ++j) {
        double moved[kN], t1[3];
        std::memcpy(moved, theta, sizeof moved);
        // Step inwards at an upper bound, so that the difference stays within the bounds.
        const double dj = theta[j] + step[j] > hi[j] ? -step[j] : step[j];
        moved[j] += dj;
        failed = predict(estimateOfVector(moved), x.field, x.advance, t1);
        if (!failed.empty()) return failed;
        for (int k = 0; k < 3; ++k) jacobian[k][j] = (t1[k] - t0[k]) / dj * scale[j];
      }
      for (int i = 0; i < kN; ++i) {
        for (int k = 0; k < 3; ++k) g[i] += w * jacobian[k][i] * (x.tip[k] - t0[k]);
        for (int j = 0; j < kN; ++j) {
          double jtj = 0.0;
          for (int k = 0; k < 3; ++k) jtj += jacobian[k][i] * jacobian[k][j];
          h[i * kN + j] += w * jtj;
        }
      }
    }
    double f[kN * kN];
    std::memcpy(f, h, sizeof f);
    if (!choleskySolve(f, g)) return "the estimate's normal equations are not positive definite";
    for (int i = 0; i < kN; ++i) theta[i] = std::fmin(hi[i], std::fmax(lo[i], theta[i] + g[i] * scale[i]));
  }
  double scaled_covariance[kN * kN];
  if (!invert(h, scaled_covariance)) return "the estimate's information is not positive definite";
  failed = predict(estimateOfVector(theta), field, advance, tip);
  if (!failed.empty()) return failed;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) covariance_[i * kN + j] = scaled_covariance[i * kN + j] * scale[i] * scale[j];
  estimate_ = estimateOfVector(theta);
  window_.swap(window);
  ++measurements_;
  if (before) *before = residual_before;
  if (after) *after = distance3(measured, tip);
  return "";
}

}  // namespace mscr_planner
