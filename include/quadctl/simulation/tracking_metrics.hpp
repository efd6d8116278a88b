/// @file
/// The tracking metrics of docs/scenarios-and-metrics.md S6, accumulated in a stream (constant
/// memory).
///
/// e(t) = |P(t) − P_d(t)| in 3-D, sampled after each control period.
#pragma once

#include "quadctl/simulation/closed_loop.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>

namespace quadctl {

/// Final figures of a run (names and definitions: docs/scenarios-and-metrics.md S6).
template <class Scalar>
struct TrackingSummary {
  Scalar rms_error_m = Scalar(0);         ///< RMS of e over the run
  Scalar steady_rms_error_m = Scalar(0);  ///< RMS of e for t ≥ duration/2
  Scalar max_error_m = Scalar(0);
  Scalar final_error_m = Scalar(0);
  Scalar max_ref_tilt_deg = Scalar(0);  ///< max of max(|φ_d|, |θ_d|)
  Scalar max_tilt_deg = Scalar(0);      ///< max of max(|φ|, |θ|)
  Scalar max_thrust_N = Scalar(0);      ///< max of u1
  Scalar min_thrust_N = Scalar(0);      ///< min of u1
  std::int64_t guarded_steps = 0;  ///< periods whose step had a guard act (Status::guard_acted())
  std::int64_t error_steps = 0;    ///< periods whose step reported an error (Status::is_error())
  std::int64_t samples = 0;
};

/// Streaming accumulator: call add() for each SimulationSample, then summary().
template <class Scalar>
class TrackingMetrics {
 public:
  /// `duration` [s] sets the steady-state window t ≥ duration/2.
  explicit TrackingMetrics(Scalar duration) noexcept : steady_from_(duration / Scalar(2)) {}

  template <class PlantState>
  void add(const SimulationSample<Scalar, PlantState>& s) noexcept {
    const Scalar e = (s.state->position - s.reference->position).norm();
    // Accumulate in double even for float runs: a one-hour run has 360,000 terms.
    const double e2 = static_cast<double>(e) * static_cast<double>(e);
    sum_sq_ += e2;
    ++count_;
    // The small tolerance keeps the sample at exactly duration/2 despite rounding of k·dt.
    if (s.time >= steady_from_ - Scalar(1e-6) * steady_from_) {
      steady_sum_sq_ += e2;
      ++steady_count_;
    }
    summary_.max_error_m = std::max(summary_.max_error_m, e);
    summary_.final_error_m = e;
    const ControlOutput<Scalar>& c = *s.control;
    const Scalar ref_tilt =
        std::max(std::abs(c.reference_euler.x()), std::abs(c.reference_euler.y()));
    const Scalar tilt = std::max(std::abs(s.state->euler.x()), std::abs(s.state->euler.y()));
    max_ref_tilt_ = std::max(max_ref_tilt_, ref_tilt);
    max_tilt_ = std::max(max_tilt_, tilt);
    max_thrust_ = std::max(max_thrust_, c.achieved_input(0));
    min_thrust_ = std::min(min_thrust_, c.achieved_input(0));
    if (c.status.guard_acted()) ++summary_.guarded_steps;
    if (c.status.is_error()) ++summary_.error_steps;
  }

  TrackingSummary<Scalar> summary() const noexcept {
    TrackingSummary<Scalar> s = summary_;
    s.samples = count_;
    if (count_ > 0) {
      s.rms_error_m = static_cast<Scalar>(std::sqrt(sum_sq_ / static_cast<double>(count_)));
      s.max_thrust_N = max_thrust_;
      s.min_thrust_N = min_thrust_;
    }
    if (steady_count_ > 0) {
      s.steady_rms_error_m =
          static_cast<Scalar>(std::sqrt(steady_sum_sq_ / static_cast<double>(steady_count_)));
    }
    s.max_ref_tilt_deg = rad_to_deg(max_ref_tilt_);
    s.max_tilt_deg = rad_to_deg(max_tilt_);
    return s;
  }

 private:
  Scalar steady_from_;
  double sum_sq_ = 0.0;
  double steady_sum_sq_ = 0.0;
  std::int64_t count_ = 0;
  std::int64_t steady_count_ = 0;
  Scalar max_ref_tilt_ = Scalar(0);
  Scalar max_tilt_ = Scalar(0);
  Scalar max_thrust_ = std::numeric_limits<Scalar>::lowest();
  Scalar min_thrust_ = std::numeric_limits<Scalar>::max();
  TrackingSummary<Scalar> summary_;
};

}  // namespace quadctl
