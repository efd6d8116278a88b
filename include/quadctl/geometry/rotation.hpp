/// @file
/// ZYX Euler-angle kinematics: rotation matrix R, Euler-rate matrix T and its inverse W.
///
/// Frame and convention block
/// - Euler angles Θ = (φ, θ, ψ): roll about x, pitch about y, yaw about z, applied ZYX:
///   R = Rz(ψ) Ry(θ) Rx(φ) maps body-frame vectors into the world frame E (z up).
/// - Body rates ω = (p, q, r) are expressed in the body frame B.
/// - Θ̇ = T(Θ) ω (eq. (1)); T is singular at cos θ = 0 (Assumption 1 keeps |θ| < π/2).
///   W = T⁻¹ (ω = W Θ̇) is defined for every angle.
#pragma once

#include "quadctl/core/fast_trig.hpp"
#include "quadctl/core/math.hpp"

namespace quadctl {

/// Sines and cosines of the three Euler angles, computed once per step.
template <class Scalar>
struct EulerTrig {
  Scalar sr;  ///< sin φ
  Scalar cr;  ///< cos φ
  Scalar sp;  ///< sin θ
  Scalar cp;  ///< cos θ
  Scalar sy;  ///< sin ψ
  Scalar cy;  ///< cos ψ
  explicit EulerTrig(const Vector3<Scalar>& euler) noexcept
      : sr(Scalar(0)), cr(Scalar(1)), sp(Scalar(0)), cp(Scalar(1)), sy(Scalar(0)), cy(Scalar(1)) {
    // Inline kernel (core/fast_trig.hpp): no library call, no rounding-mode switch per angle.
    detail::sin_cos(euler.x(), sr, cr);
    detail::sin_cos(euler.y(), sp, cp);
    detail::sin_cos(euler.z(), sy, cy);
  }
};

/// Rotation body → world, R = Rz(ψ) Ry(θ) Rx(φ).
/// @note See Eq. (1); the matrix printed in the paper has typos (docs/errata.md E1). This is the
/// corrected one.
template <class Scalar>
Matrix3<Scalar> rotation_matrix(const EulerTrig<Scalar>& t) noexcept {
  Matrix3<Scalar> r;
  r << t.cy * t.cp, t.cy * t.sp * t.sr - t.sy * t.cr, t.cy * t.sp * t.cr + t.sy * t.sr,  //
      t.sy * t.cp, t.sy * t.sp * t.sr + t.cy * t.cr, t.sy * t.sp * t.cr - t.cy * t.sr,   //
      -t.sp, t.cp * t.sr, t.cp * t.cr;
  return r;
}

/// Rotation body → world from Euler angles (φ, θ, ψ).
template <class Scalar>
Matrix3<Scalar> rotation_matrix(const Vector3<Scalar>& euler) noexcept {
  return rotation_matrix(EulerTrig<Scalar>(euler));
}

/// Third column of R: the body z axis (thrust direction) in the world frame.
/// @note This is the column that eqs. (3) and (15) use.
template <class Scalar>
Vector3<Scalar> thrust_direction(const EulerTrig<Scalar>& t) noexcept {
  return Vector3<Scalar>(t.cy * t.sp * t.cr + t.sy * t.sr, t.sy * t.sp * t.cr - t.cy * t.sr,
                         t.cp * t.cr);
}

/// Euler-rate matrix T: Θ̇ = T ω. Requires cos θ ≠ 0.
/// @note See Eq. (1).
template <class Scalar>
Matrix3<Scalar> euler_rate_matrix(const EulerTrig<Scalar>& t) noexcept {
  const Scalar sec = Scalar(1) / t.cp;  // one division instead of three
  const Scalar tp = t.sp * sec;
  Matrix3<Scalar> m;
  m << Scalar(1), t.sr * tp, t.cr * tp,  //
      Scalar(0), t.cr, -t.sr,            //
      Scalar(0), t.sr * sec, t.cr * sec;
  return m;
}

/// Inverse of T: ω = W Θ̇. Defined for every angle.
template <class Scalar>
Matrix3<Scalar> body_rate_matrix(const EulerTrig<Scalar>& t) noexcept {
  Matrix3<Scalar> m;
  m << Scalar(1), Scalar(0), -t.sp,  //
      Scalar(0), t.cr, t.sr * t.cp,  //
      Scalar(0), -t.sr, t.cr * t.cp;
  return m;
}

/// Time derivative of W along the Euler-angle rates Θ̇ = (φ̇, θ̇, ψ̇).
template <class Scalar>
Matrix3<Scalar> body_rate_matrix_derivative(const EulerTrig<Scalar>& t,
                                            const Vector3<Scalar>& euler_rate) noexcept {
  const Scalar dr = euler_rate.x();
  const Scalar dp = euler_rate.y();
  Matrix3<Scalar> m;
  m << Scalar(0), Scalar(0), -t.cp * dp,                           //
      Scalar(0), -t.sr * dr, t.cr * t.cp * dr - t.sr * t.sp * dp,  //
      Scalar(0), -t.cr * dr, -t.sr * t.cp * dr - t.cr * t.sp * dp;
  return m;
}

}  // namespace quadctl
