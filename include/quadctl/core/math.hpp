/// @file
/// Small numeric helpers shared by every quadctl header.
///
/// Conventions: SI units; angles in rad. Nothing here allocates or throws.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace quadctl {

/// Fixed-size Eigen aliases used throughout the library.
template <class Scalar>
using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
template <class Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <class Scalar>
using Vector4 = Eigen::Matrix<Scalar, 4, 1>;
template <class Scalar>
using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;
template <class Scalar>
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

/// The constant pi in the requested precision.
template <class Scalar>
constexpr Scalar pi() noexcept {
  return Scalar(3.14159265358979323846264338327950288L);
}

/// Degrees to radians.
template <class Scalar>
constexpr Scalar deg_to_rad(Scalar degrees) noexcept {
  return degrees * pi<Scalar>() / Scalar(180);
}

/// Radians to degrees.
template <class Scalar>
constexpr Scalar rad_to_deg(Scalar radians) noexcept {
  return radians * Scalar(180) / pi<Scalar>();
}

/// True when every coefficient of an Eigen expression is finite (no NaN, no Inf).
template <class Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) noexcept {
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    if (!std::isfinite(m.coeff(i))) {
      return false;
    }
  }
  return true;
}

/// True when the scalar is finite.
template <class Scalar>
bool is_finite(Scalar value) noexcept {
  return std::isfinite(value);
}

/// True when the scalar is finite and strictly positive.
template <class Scalar>
bool is_positive_finite(Scalar value) noexcept {
  return std::isfinite(value) && value > Scalar(0);
}

/// Wraps an angle to (-pi, pi]. Non-finite input is returned unchanged.
template <class Scalar>
Scalar wrap_angle(Scalar angle) noexcept {
  if (!std::isfinite(angle)) {
    return angle;
  }
  const Scalar two_pi = Scalar(2) * pi<Scalar>();
  Scalar wrapped = std::fmod(angle + pi<Scalar>(), two_pi);
  if (wrapped <= Scalar(0)) {
    wrapped += two_pi;
  }
  return wrapped - pi<Scalar>();
}

/// Sine and cosine of one angle, computed once and reused (a per-step hot path).
template <class Scalar>
struct SinCos {
  Scalar s;  ///< sin(angle)
  Scalar c;  ///< cos(angle)
  explicit SinCos(Scalar angle) noexcept : s(std::sin(angle)), c(std::cos(angle)) {}
};

}  // namespace quadctl
