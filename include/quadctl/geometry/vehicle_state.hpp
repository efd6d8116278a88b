/// @file
/// Estimator-style vehicle state (position, velocity, attitude quaternion, body rate) and its
/// conversions to and from the Euler state form (ZYX Euler angles with Euler-angle rates).
///
/// Frame and convention block
/// - World frame W: ENU (x east, y north, z up), the library's world frame E; gravity −g e_z.
/// - Body frame B: FLU (x forward, y left, z up); thrust along +z of B.
/// - Attitude: unit Hamilton quaternion q (Eigen::Quaternion, constructor order w, x, y, z)
///   rotating body vectors into the world frame, v^W = q v^B q* = R v^B (R: body → world).
///   q and −q are the same attitude. Inputs need not be normalised: every function normalises
///   first; a zero or non-finite quaternion is reported (ConversionStatus::valid = false).
/// - Body rate ω^B = (p, q, r) [rad/s] about the FLU axes (Ṙ = R [ω^B]×).
/// - Euler angles Θ = (φ, θ, ψ) [rad], ZYX: R = Rz(ψ) Ry(θ) Rx(φ) (geometry/rotation.hpp).
///   Ranges returned here: φ ∈ (−π, π], θ ∈ [−π/2, π/2], ψ ∈ (−π, π].
///   Euler-angle rates Θ̇ = T(Θ) ω^B, ω^B = W(Θ) Θ̇ (eq. (1), geometry/rotation.hpp).
/// - Units: m, m/s, rad, rad/s. For NED/FRD (PX4) inputs see geometry/frames.hpp.
///
/// Singularities and what is reported
/// - Gimbal lock (cos θ = 0): only φ − ψ (θ = +π/2) or φ + ψ (θ = −π/2) is defined. When
///   cos θ < gimbal_lock_cosine<Scalar>() (16 ε), φ = 0 is chosen and ψ carries the whole
///   rotation about the vertical (ConversionStatus::gimbal_lock). Elsewhere the angles are
///   the usual ones; in both cases the angles reproduce the attitude to a few ε.
/// - T has 1/cos θ: when cos θ < the guard (default default_min_cos_pitch<Scalar>() = √ε,
///   never below gimbal_lock_cosine<Scalar>()), T is evaluated with cos θ replaced by the guard
///   (ConversionStatus::euler_rate_limited): φ̇ and ψ̇ stay finite (|Θ̇| ≤ |ω|(1 + 2/guard)) but
///   are not the true, unbounded rates.
/// - Nothing here returns NaN or Inf: a non-finite input, a zero quaternion or an overflow
///   gives valid = false and the documented zero output.
#pragma once

#include "quadctl/core/math.hpp"
#include "quadctl/core/status.hpp"
#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/geometry/rotation.hpp"

#include <cmath>
#include <limits>

namespace quadctl {

/// Vehicle state as an estimator gives it: world (ENU) position and velocity, attitude
/// quaternion body (FLU) → world, body (FLU) angular rate.
template <class Scalar>
struct VehicleState {
  using ScalarType = Scalar;  ///< the scalar type (for non-deduced parameters)

  Vector3<Scalar> position = Vector3<Scalar>::Zero();  ///< p^W, ENU [m]
  Vector3<Scalar> velocity = Vector3<Scalar>::Zero();  ///< ṗ^W, ENU [m/s]
  /// q: body FLU → world ENU, v^W = q * v^B (need not be normalised; see the file comment).
  Eigen::Quaternion<Scalar> attitude = Eigen::Quaternion<Scalar>::Identity();
  Vector3<Scalar> body_rate = Vector3<Scalar>::Zero();  ///< ω^B = (p, q, r), FLU [rad/s]

  /// True when no coefficient is NaN or Inf (a zero quaternion is finite: see
  /// ConversionStatus for how the conversions report it).
  bool is_finite() const noexcept {
    return finite_probe(position) + finite_probe(velocity) + finite_probe(attitude.coeffs()) +
               finite_probe(body_rate) ==
           Scalar(0);
  }
};

using VehicleStated = VehicleState<double>;
using VehicleStatef = VehicleState<float>;

/// What a conversion found. The output of a conversion is always finite.
struct ConversionStatus {
  /// False: the input had a NaN or Inf, the quaternion was zero, or the result overflowed.
  /// The output is then the documented fallback (zero angles / zero state / identity).
  bool valid = true;
  /// cos θ < gimbal_lock_cosine: φ = 0 was chosen (the split of φ ± ψ is undefined there).
  bool gimbal_lock = false;
  /// cos θ was below the Euler-rate guard: T was evaluated at the guard, so φ̇ and ψ̇ are
  /// bounded stand-ins for the true (unbounded) rates.
  bool euler_rate_limited = false;

  /// Valid, and no guard acted.
  constexpr bool ok() const noexcept { return valid && !gimbal_lock && !euler_rate_limited; }

  /// The same facts as library status flags, for merging with a controller step's status:
  /// !valid → StatusFlag::kNonFiniteState (error; a zero quaternion counts as unusable state),
  /// euler_rate_limited → StatusFlag::kAttitudeOutOfDomain (|θ| is numerically at π/2).
  constexpr Status as_status() const noexcept {
    Status s;
    if (!valid) s.set(StatusFlag::kNonFiniteState);
    if (euler_rate_limited) s.set(StatusFlag::kAttitudeOutOfDomain);
    return s;
  }
};

/// Below this value of cos θ (computed as hypot(R21, R22)) the attitude is treated as gimbal
/// lock and φ = 0 is chosen: 16 ε. The angles then miss the attitude by at most π·16 ε.
template <class Scalar>
constexpr Scalar gimbal_lock_cosine() noexcept {
  return Scalar(16) * std::numeric_limits<Scalar>::epsilon();
}

/// Default guard of the Euler-rate matrix T: cos θ ≥ √ε (1.5e-8 in double, |θ| within
/// 8.5e-7° of 90°; 3.5e-4 in float, within 0.02°). Above it T = T(Θ) carries at least half
/// the working precision (the relative error of 1/cos θ is about ε / cos θ).
template <class Scalar>
Scalar default_min_cos_pitch() noexcept {
  using std::sqrt;
  return sqrt(std::numeric_limits<Scalar>::epsilon());
}

namespace vehicle_state_detail {

/// Maps −π (which atan2 returns for a −0 numerator) to +π: the ranges are (−π, π].
template <class Scalar>
Scalar half_open_angle(Scalar a) noexcept {
  return a <= -pi<Scalar>() ? pi<Scalar>() : a;
}

}  // namespace vehicle_state_detail

/// Unit quaternion of q, robust to scale: q is divided by its largest |coefficient| before
/// the norm is taken (no overflow for huge, no underflow for tiny coefficients).
/// @return false (and `unit` = identity) when q is zero or has a NaN or Inf.
template <class Scalar>
bool unit_quaternion(const Eigen::Quaternion<Scalar>& q, Eigen::Quaternion<Scalar>& unit) noexcept {
  unit = Eigen::Quaternion<Scalar>::Identity();
  if (!all_finite(q.coeffs())) return false;
  const Scalar scale = q.coeffs().cwiseAbs().maxCoeff();
  if (!(scale > Scalar(0))) return false;
  const Vector4<Scalar> scaled = q.coeffs() / scale;  // largest |coefficient| is 1
  unit.coeffs() = scaled / scaled.norm();             // norm ∈ [1, 2]
  return true;
}

/// ZYX Euler angles (φ, θ, ψ) of a rotation matrix R = Rz(ψ) Ry(θ) Rx(φ) (body → world).
///
/// Method (accurate as a rotation everywhere, including near θ = ±π/2):
/// θ = atan2(−R20, hypot(R00, R10)) ∈ [−π/2, π/2]; φ = atan2(R21, R22); then ψ is solved from
/// R Rx(φ)ᵀ = Rz(ψ) Ry(θ), whose second column is (−sin ψ, cos ψ, 0):
/// ψ = atan2(sφ R02 − cφ R01, cφ R11 − sφ R12). Solving ψ for the φ actually chosen makes the
/// triple reproduce R even where φ alone is ill-conditioned (cos θ → 0).
/// Gimbal lock, hypot(R21, R22) = cos θ < gimbal_lock_cosine(): φ = 0 and
/// ψ = atan2(−R01, R11), flagged in ConversionStatus::gimbal_lock.
///
/// R is assumed to be a rotation (not re-orthonormalised); for any finite matrix the angles
/// are finite and in range. A NaN or Inf gives valid = false and euler = 0.
/// @param r the rotation matrix, body to world (orthonormal up to rounding).
/// @param[out] euler (φ, θ, ψ) [rad], φ, ψ ∈ (−π, π], θ ∈ [−π/2, π/2].
template <class Scalar>
ConversionStatus euler_zyx_from_rotation(const Matrix3<Scalar>& r,
                                         Vector3<Scalar>& euler) noexcept {
  using std::atan2;
  using std::hypot;
  ConversionStatus status;
  euler.setZero();
  if (!all_finite(r)) {
    status.valid = false;
    return status;
  }
  const Scalar roll_norm = hypot(r(2, 1), r(2, 2));  // cos θ for a rotation
  Scalar sr(0);
  Scalar cr(1);
  Scalar roll(0);
  if (roll_norm >= gimbal_lock_cosine<Scalar>()) {
    sr = r(2, 1) / roll_norm;
    cr = r(2, 2) / roll_norm;
    roll = atan2(r(2, 1), r(2, 2));
  } else {
    status.gimbal_lock = true;  // φ = 0: ψ takes φ − ψ (θ = π/2) or φ + ψ (θ = −π/2)
  }
  const Scalar pitch = atan2(-r(2, 0), hypot(r(0, 0), r(1, 0)));
  const Scalar yaw = atan2(sr * r(0, 2) - cr * r(0, 1), cr * r(1, 1) - sr * r(1, 2));
  euler = Vector3<Scalar>(vehicle_state_detail::half_open_angle(roll), pitch,
                          vehicle_state_detail::half_open_angle(yaw));
  return status;
}

/// ZYX Euler angles (φ, θ, ψ) of an attitude quaternion (body → world), normalised first.
/// A zero or non-finite quaternion gives valid = false and euler = 0. See
/// euler_zyx_from_rotation for the method, the ranges and gimbal lock.
template <class Scalar>
ConversionStatus euler_zyx_from_quaternion(const Eigen::Quaternion<Scalar>& q,
                                           Vector3<Scalar>& euler) noexcept {
  Eigen::Quaternion<Scalar> unit;
  if (!unit_quaternion(q, unit)) {
    euler.setZero();
    ConversionStatus status;
    status.valid = false;
    return status;
  }
  return euler_zyx_from_rotation(Matrix3<Scalar>(unit.toRotationMatrix()), euler);
}

/// Unit quaternion of R = Rz(ψ) Ry(θ) Rx(φ) (body → world) from the half-angle products
/// q = qz(ψ) qy(θ) qx(φ). Any finite angles (no range needed); NaN in gives NaN out.
template <class Scalar>
Eigen::Quaternion<Scalar> quaternion_from_euler_zyx(const Vector3<Scalar>& euler) noexcept {
  const SinCos<Scalar> r(euler.x() / Scalar(2));
  const SinCos<Scalar> p(euler.y() / Scalar(2));
  const SinCos<Scalar> y(euler.z() / Scalar(2));
  return Eigen::Quaternion<Scalar>(r.c * p.c * y.c + r.s * p.s * y.s,   // w
                                   r.s * p.c * y.c - r.c * p.s * y.s,   // x
                                   r.c * p.s * y.c + r.s * p.c * y.s,   // y
                                   r.c * p.c * y.s - r.s * p.s * y.c);  // z
}

/// Vehicle state → the controllers' paper state: position and velocity unchanged (both world
/// ENU), Θ from the attitude (euler_zyx_from_quaternion), Θ̇ = T(Θ) ω^B with the library's
/// euler_rate_matrix.
///
/// T guard: when cos θ < max(min_cos_pitch, gimbal_lock_cosine()), T is evaluated with cos θ
/// set to that bound and euler_rate_limited is reported (see the file comment). A
/// min_cos_pitch outside (0, 1] (or NaN) is replaced by default_min_cos_pitch().
/// A NaN/Inf anywhere, a zero quaternion or an overflow of T ω: valid = false, out = zero
/// state. Use as_status() to merge the result into a controller's Status.
template <class Scalar>
ConversionStatus to_euler_state(const VehicleState<Scalar>& x, EulerState<Scalar>& out,
                                typename VehicleState<Scalar>::ScalarType min_cos_pitch =
                                    default_min_cos_pitch<Scalar>()) noexcept {
  out = EulerState<Scalar>{};
  ConversionStatus status;
  if (!x.is_finite()) {
    status.valid = false;
    return status;
  }
  Vector3<Scalar> euler;
  status = euler_zyx_from_quaternion(x.attitude, euler);
  if (!status.valid) return status;
  if (!(min_cos_pitch > Scalar(0) && min_cos_pitch <= Scalar(1))) {
    min_cos_pitch = default_min_cos_pitch<Scalar>();
  }
  if (min_cos_pitch < gimbal_lock_cosine<Scalar>()) min_cos_pitch = gimbal_lock_cosine<Scalar>();
  EulerTrig<Scalar> trig(euler);
  if (!(trig.cp >= min_cos_pitch)) {  // θ ∈ [−π/2, π/2]: cos θ ≥ 0 but for rounding
    trig.cp = min_cos_pitch;
    status.euler_rate_limited = true;
  }
  const Vector3<Scalar> euler_rate = euler_rate_matrix(trig) * x.body_rate;
  if (!all_finite(euler_rate)) {  // overflow of a huge ω
    status.valid = false;
    return status;
  }
  out.position = x.position;
  out.velocity = x.velocity;
  out.euler = euler;
  out.euler_rate = euler_rate;
  return status;
}

/// Paper state → vehicle state: attitude = quaternion_from_euler_zyx(Θ) (the quaternion of
/// R = Rz(ψ) Ry(θ) Rx(φ)), ω^B = W(Θ) Θ̇ (defined for every angle), position and velocity
/// unchanged. Any finite angles are accepted. A NaN/Inf or an overflow: valid = false and
/// out = VehicleState{} (origin, at rest, identity attitude).
template <class Scalar>
ConversionStatus to_vehicle_state(const EulerState<Scalar>& x, VehicleState<Scalar>& out) noexcept {
  out = VehicleState<Scalar>{};
  ConversionStatus status;
  if (!x.is_finite()) {
    status.valid = false;
    return status;
  }
  const Vector3<Scalar> body_rate = body_rate_matrix(EulerTrig<Scalar>(x.euler)) * x.euler_rate;
  if (!all_finite(body_rate)) {
    status.valid = false;
    return status;
  }
  out.position = x.position;
  out.velocity = x.velocity;
  out.attitude = quaternion_from_euler_zyx(x.euler);
  out.body_rate = body_rate;
  return status;
}

}  // namespace quadctl
