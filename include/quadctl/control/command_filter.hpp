/// @file
/// Second-order, critically damped command filter (command-filtered backstepping,
/// Farrell, Polycarpou, Sharma, Dong, IEEE TAC 54(6), 2009), discretised exactly.
///
/// Continuous filter: ẍ_f = −2 ω_n ẋ_f − ω_n² (x_f − r). Over a period h with the input r
/// held, the error d = x_f − r and the rate v = ẋ_f evolve exactly as
///   [d; v](h) = e^{−ω_n h} [[1 + ω_n h, h], [−ω_n² h, 1 − ω_n h]] [d; v](0),
/// which is stable for every h > 0. Outputs: x_f, ẋ_f and ẍ_f = −2 ω_n v − ω_n² d.
#pragma once

#include "quadctl/core/math.hpp"

namespace quadctl {

/// Per-coefficient command filter for a fixed-size vector of N signals.
template <class Scalar, int N>
class CommandFilter {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;

  /// Natural frequency [rad/s] and step [s]; both must be positive (validate upstream).
  CommandFilter(Scalar natural_frequency, Scalar period) noexcept : wn_(natural_frequency) {
    const Scalar wh = natural_frequency * period;
    const Scalar decay = std::exp(-wh);
    a11_ = decay * (Scalar(1) + wh);
    a12_ = decay * period;
    a21_ = -decay * natural_frequency * wh;
    a22_ = decay * (Scalar(1) - wh);
  }

  /// Starts the filter at rest on `value`.
  void reset(const Vector& value) noexcept {
    value_ = value;
    rate_.setZero();
    accel_.setZero();
    initialised_ = true;
  }
  bool initialised() const noexcept { return initialised_; }
  void clear() noexcept { initialised_ = false; }

  /// Advances one period towards the held input `raw`; the first call starts at rest on it.
  void update(const Vector& raw) noexcept {
    if (!initialised_) {
      reset(raw);
      return;
    }
    const Vector d = value_ - raw;
    const Vector d_next = a11_ * d + a12_ * rate_;
    rate_ = Vector(a21_ * d + a22_ * rate_);
    value_ = raw + d_next;
    accel_ = Vector(-Scalar(2) * wn_ * rate_ - wn_ * wn_ * d_next);
  }

  const Vector& value() const noexcept { return value_; }
  const Vector& rate() const noexcept { return rate_; }
  const Vector& accel() const noexcept { return accel_; }

 private:
  Scalar wn_;
  Scalar a11_, a12_, a21_, a22_;
  Vector value_ = Vector::Zero();
  Vector rate_ = Vector::Zero();
  Vector accel_ = Vector::Zero();
  bool initialised_ = false;
};

}  // namespace quadctl
