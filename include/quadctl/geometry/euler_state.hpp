/// @file
/// The Euler state form: position, velocity, ZYX Euler angles and their rates.
///
/// Frame and convention block: world frame E, z up; Euler angles ZYX (φ, θ, ψ); SI units.
/// This is the state the controllers consume (x1..x12 of Section III).
#pragma once

#include "quadctl/core/math.hpp"

namespace quadctl {

/// State of the paper's model, eq. (3). A vector space under + and scalar *, so that the
/// generic RK4 integrator can step it.
template <class Scalar>
struct EulerState {
  Vector3<Scalar> position = Vector3<Scalar>::Zero();    ///< (X, Y, Z) in E [m]
  Vector3<Scalar> velocity = Vector3<Scalar>::Zero();    ///< (Ẋ, Ẏ, Ż) in E [m/s]
  Vector3<Scalar> euler = Vector3<Scalar>::Zero();       ///< (φ, θ, ψ) [rad]
  Vector3<Scalar> euler_rate = Vector3<Scalar>::Zero();  ///< (φ̇, θ̇, ψ̇) [rad/s]

  /// True when no coefficient is NaN or Inf.
  bool is_finite() const noexcept { return all_finite(position, velocity, euler, euler_rate); }
  friend EulerState operator+(const EulerState& a, const EulerState& b) noexcept {
    return {a.position + b.position, a.velocity + b.velocity, a.euler + b.euler,
            a.euler_rate + b.euler_rate};
  }
  friend EulerState operator-(const EulerState& a, const EulerState& b) noexcept {
    return {a.position - b.position, a.velocity - b.velocity, a.euler - b.euler,
            a.euler_rate - b.euler_rate};
  }
  friend EulerState operator*(Scalar k, const EulerState& a) noexcept {
    return {k * a.position, k * a.velocity, k * a.euler, k * a.euler_rate};
  }
};

using EulerStated = EulerState<double>;
using EulerStatef = EulerState<float>;

/// True when Assumption 1 holds for roll and pitch: |φ| < π/2 and |θ| < π/2.
/// (Yaw is not restricted: T2 of eq. (18) is invertible for every ψ.)
template <class Scalar>
bool roll_pitch_in_domain(const Vector3<Scalar>& euler) noexcept {
  const Scalar half_pi = pi<Scalar>() / Scalar(2);
  return std::abs(euler.x()) < half_pi && std::abs(euler.y()) < half_pi;
}

}  // namespace quadctl
