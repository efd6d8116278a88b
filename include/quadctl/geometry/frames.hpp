/// @file
/// NED/FRD (PX4, aerospace) ↔ ENU/FLU (quadctl, ROS REP 103) frame conversions.
///
/// Frame and convention block
/// - quadctl (native): world ENU (x east, y north, z up), body FLU (x forward, y left, z up),
///   attitude q_enu_flu: body FLU → world ENU. See geometry/vehicle_state.hpp.
/// - PX4: world NED (x north, y east, z down), body FRD (x forward, y right, z down), attitude
///   q_ned_frd: body FRD → world NED (vehicle_attitude.q, vehicle_odometry.q: Hamilton,
///   stored w, x, y, z; build it as Eigen::Quaternion(q[0], q[1], q[2], q[3]) since Eigen's
///   constructor takes w first while its storage is x, y, z, w). Body rates FRD
///   (vehicle_angular_velocity.xyz, vehicle_odometry.angular_velocity).
/// - Units: m, m/s, rad, rad/s. All maps here are fixed axis relabellings: no estimator state,
///   no flags; NaN in gives NaN out (to_euler_state reports it downstream).
///
/// The two fixed rotations (each a rotation by π, hence its own inverse)
/// - World: C = [[0, 1, 0], [1, 0, 0], [0, 0, −1]] maps NED coordinates to ENU coordinates
///   (x_enu = y_ned, y_enu = x_ned, z_enu = −z_ned) and back. It is π about (1, 1, 0)/√2,
///   quaternion q_ned_to_enu = (w, x, y, z) = (0, 1/√2, 1/√2, 0); equivalently
///   C = Rz(π/2) Rx(π).
/// - Body: D = diag(1, −1, −1) maps FLU coordinates to FRD coordinates (and back): π about
///   the forward axis, q_frd_to_flu = (0, 1, 0, 0).
/// - Attitude: R_enu_flu = C R_ned_frd D (FLU → FRD → NED → ENU), i.e.
///   q_enu_flu = q_ned_to_enu ⊗ q_ned_frd ⊗ q_frd_to_flu. Written out for
///   q_ned_frd = (w, x, y, z) this product is −(w + z, x + y, x − y, w − z)/√2; the sign is
///   dropped here (q and −q are the same attitude), so a level vehicle facing north,
///   q_ned_frd = 1, becomes (1, 0, 0, 1)/√2: +90° of yaw about ENU up. The same formula maps
///   q_enu_flu back to q_ned_frd (applied twice it is the identity).
/// - ZYX Euler angles: with R_ned_frd = Rz(ψ) Ry(θ) Rx(φ),
///   R_enu_flu = Rz(π/2) Rx(π) Rz(ψ) Ry(θ) Rx(φ) Rx(π) = Rz(π/2 − ψ) Ry(−θ) Rx(φ): roll is
///   unchanged, pitch changes sign (nose-up is +θ about FRD's right axis, −θ about FLU's left
///   axis) and yaw becomes π/2 − ψ (PX4's heading from north, clockwise seen from above, to
///   quadctl's angle from east, counter-clockwise).
#pragma once

#include "quadctl/core/math.hpp"
#include "quadctl/geometry/vehicle_state.hpp"

namespace quadctl {

/// 1/√2 in the requested precision.
template <class Scalar>
constexpr Scalar inv_sqrt2() noexcept {
  return Scalar(0.707106781186547524400844362104849039L);
}

/// q_ned_to_enu = (w, x, y, z) = (0, 1/√2, 1/√2, 0): π about (1, 1, 0)/√2 (matrix C above).
template <class Scalar>
Eigen::Quaternion<Scalar> ned_to_enu_quaternion() noexcept {
  return Eigen::Quaternion<Scalar>(Scalar(0), inv_sqrt2<Scalar>(), inv_sqrt2<Scalar>(), Scalar(0));
}

/// q_frd_to_flu = (w, x, y, z) = (0, 1, 0, 0): π about the forward axis (matrix D above).
template <class Scalar>
Eigen::Quaternion<Scalar> frd_to_flu_quaternion() noexcept {
  return Eigen::Quaternion<Scalar>(Scalar(0), Scalar(1), Scalar(0), Scalar(0));
}

/// World vector, NED → ENU: (north, east, down) ↦ (east, north, up). Exact.
template <class Scalar>
Vector3<Scalar> ned_to_enu(const Vector3<Scalar>& v_ned) noexcept {
  return Vector3<Scalar>(v_ned.y(), v_ned.x(), -v_ned.z());
}

/// World vector, ENU → NED: (east, north, up) ↦ (north, east, down). Exact.
template <class Scalar>
Vector3<Scalar> enu_to_ned(const Vector3<Scalar>& v_enu) noexcept {
  return Vector3<Scalar>(v_enu.y(), v_enu.x(), -v_enu.z());
}

/// Body vector, FRD → FLU: (x, y, z) ↦ (x, −y, −z). For body rates: (p, q, r) ↦ (p, −q, −r).
template <class Scalar>
Vector3<Scalar> frd_to_flu(const Vector3<Scalar>& v_frd) noexcept {
  return Vector3<Scalar>(v_frd.x(), -v_frd.y(), -v_frd.z());
}

/// Body vector, FLU → FRD: (x, y, z) ↦ (x, −y, −z). Exact.
template <class Scalar>
Vector3<Scalar> flu_to_frd(const Vector3<Scalar>& v_flu) noexcept {
  return Vector3<Scalar>(v_flu.x(), -v_flu.y(), -v_flu.z());
}

/// Attitude q_ned_frd (FRD → NED) → q_enu_flu (FLU → ENU): (w + z, x + y, x − y, w − z)/√2,
/// the product q_ned_to_enu ⊗ q_ned_frd ⊗ q_frd_to_flu up to its sign (see the file comment).
/// Keeps the norm; not normalised (a zero quaternion stays zero and is reported downstream).
template <class Scalar>
Eigen::Quaternion<Scalar> ned_frd_to_enu_flu(const Eigen::Quaternion<Scalar>& q_ned_frd) noexcept {
  const Scalar k = inv_sqrt2<Scalar>();
  const Eigen::Quaternion<Scalar>& q = q_ned_frd;
  return Eigen::Quaternion<Scalar>(k * (q.w() + q.z()), k * (q.x() + q.y()), k * (q.x() - q.y()),
                                   k * (q.w() - q.z()));
}

/// Attitude q_enu_flu (FLU → ENU) → q_ned_frd (FRD → NED). The same formula: the map is its own
/// inverse (up to rounding, a few ε).
template <class Scalar>
Eigen::Quaternion<Scalar> enu_flu_to_ned_frd(const Eigen::Quaternion<Scalar>& q_enu_flu) noexcept {
  return ned_frd_to_enu_flu(q_enu_flu);
}

/// Rotation matrix R_ned_frd → R_enu_flu = C R D: rows 0 and 1 swapped, row 2 and columns 1, 2
/// negated. Exact (no arithmetic but sign changes).
template <class Scalar>
Matrix3<Scalar> ned_frd_to_enu_flu(const Matrix3<Scalar>& r) noexcept {
  Matrix3<Scalar> out;
  out << r(1, 0), -r(1, 1), -r(1, 2),  //
      r(0, 0), -r(0, 1), -r(0, 2),     //
      -r(2, 0), r(2, 1), r(2, 2);
  return out;
}

/// Rotation matrix R_enu_flu → R_ned_frd = C R D (C and D are their own inverses). Exact.
template <class Scalar>
Matrix3<Scalar> enu_flu_to_ned_frd(const Matrix3<Scalar>& r) noexcept {
  return ned_frd_to_enu_flu(r);
}

/// ZYX Euler angles of R_ned_frd (PX4's roll, pitch, yaw) → ZYX angles of R_enu_flu:
/// (φ, θ, ψ) ↦ (φ, −θ, π/2 − ψ), yaw wrapped to (−π, π].
template <class Scalar>
Vector3<Scalar> euler_ned_frd_to_enu_flu(const Vector3<Scalar>& euler_ned_frd) noexcept {
  return Vector3<Scalar>(euler_ned_frd.x(), -euler_ned_frd.y(),
                         wrap_angle(pi<Scalar>() / Scalar(2) - euler_ned_frd.z()));
}

/// ZYX Euler angles of R_enu_flu → those of R_ned_frd: the same map (φ, θ, ψ) ↦ (φ, −θ, π/2 − ψ).
template <class Scalar>
Vector3<Scalar> euler_enu_flu_to_ned_frd(const Vector3<Scalar>& euler_enu_flu) noexcept {
  return euler_ned_frd_to_enu_flu(euler_enu_flu);
}

/// A PX4-style vehicle state (vehicle_odometry with pose_frame = velocity_frame = NED).
template <class Scalar>
struct NedFrdState {
  Vector3<Scalar> position_ned = Vector3<Scalar>::Zero();  ///< (north, east, down) [m]
  Vector3<Scalar> velocity_ned = Vector3<Scalar>::Zero();  ///< (north, east, down) [m/s]
  /// q_ned_frd: body FRD → world NED (Hamilton; PX4 array order w, x, y, z).
  Eigen::Quaternion<Scalar> attitude = Eigen::Quaternion<Scalar>::Identity();
  Vector3<Scalar> body_rate_frd = Vector3<Scalar>::Zero();  ///< (p, q, r) about FRD [rad/s]
};

using NedFrdStated = NedFrdState<double>;
using NedFrdStatef = NedFrdState<float>;

/// quadctl's VehicleState (ENU/FLU) from PX4-style values: position and velocity NED → ENU,
/// attitude by ned_frd_to_enu_flu, body rate FRD → FLU. Feed the result to to_euler_state.
template <class Scalar>
VehicleState<Scalar> from_ned_frd(const Vector3<Scalar>& position_ned,
                                  const Vector3<Scalar>& velocity_ned,
                                  const Eigen::Quaternion<Scalar>& q_ned_frd,
                                  const Vector3<Scalar>& body_rate_frd) noexcept {
  VehicleState<Scalar> out;
  out.position = ned_to_enu(position_ned);
  out.velocity = ned_to_enu(velocity_ned);
  out.attitude = ned_frd_to_enu_flu(q_ned_frd);
  out.body_rate = frd_to_flu(body_rate_frd);
  return out;
}

/// quadctl's VehicleState (ENU/FLU) from a NedFrdState.
template <class Scalar>
VehicleState<Scalar> from_ned_frd(const NedFrdState<Scalar>& x) noexcept {
  return from_ned_frd(x.position_ned, x.velocity_ned, x.attitude, x.body_rate_frd);
}

/// The inverse: VehicleState (ENU/FLU) → PX4-style NedFrdState. Position, velocity and rates
/// round-trip exactly; the attitude to a few ε.
template <class Scalar>
NedFrdState<Scalar> to_ned_frd(const VehicleState<Scalar>& x) noexcept {
  NedFrdState<Scalar> out;
  out.position_ned = enu_to_ned(x.position);
  out.velocity_ned = enu_to_ned(x.velocity);
  out.attitude = enu_flu_to_ned_frd(x.attitude);
  out.body_rate_frd = flu_to_frd(x.body_rate);
  return out;
}

}  // namespace quadctl
