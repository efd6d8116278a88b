/// @file
/// Full Newton-Euler rigid-body model of the quadrotor, eqs. (1)–(2).
///
/// Frame and convention block
/// - World frame E, z up, gravity −g e_z; ZYX Euler angles; SI units.
/// - State: position in E, Euler angles, body-frame linear velocity V^B = (u, v, w) and
///   body-frame angular velocity ω^B = (p, q, r).
/// - Kinematics, eq. (1): Ṗ = R V^B, Θ̇ = T ω^B (R corrected per docs/errata.md E1).
/// - Dynamics, eq. (2): m V̇ + ω × (m V) = F^B with F^B = Rᵀ(−m g e_z + F_ext) + u1 e_z;
///   I ω̇ + ω × (I ω) = τ^B − ω × (J Ωr e_z) (physical rotor gyroscopic torque, docs/errata.md E4),
///   τ^B = (u2, u3, u4) + τ_ext. F_ext (world) and τ_ext (body) come with the PlantInput.
#pragma once

#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/geometry/rotation.hpp"
#include "quadctl/geometry/vehicle_state.hpp"
#include "quadctl/vehicle/parameters.hpp"
#include "quadctl/vehicle/rotor_map.hpp"

namespace quadctl {

/// State of the rigid-body model. A vector space under + and scalar *, for RK4.
template <class Scalar>
struct RigidBodyState {
  Vector3<Scalar> position = Vector3<Scalar>::Zero();       ///< (X, Y, Z) in E [m]
  Vector3<Scalar> euler = Vector3<Scalar>::Zero();          ///< (φ, θ, ψ) [rad]
  Vector3<Scalar> body_velocity = Vector3<Scalar>::Zero();  ///< V^B = (u, v, w) [m/s]
  Vector3<Scalar> body_rate = Vector3<Scalar>::Zero();      ///< ω^B = (p, q, r) [rad/s]

  bool is_finite() const noexcept { return all_finite(position, euler, body_velocity, body_rate); }
  friend RigidBodyState operator+(const RigidBodyState& a, const RigidBodyState& b) noexcept {
    return {a.position + b.position, a.euler + b.euler, a.body_velocity + b.body_velocity,
            a.body_rate + b.body_rate};
  }
  friend RigidBodyState operator-(const RigidBodyState& a, const RigidBodyState& b) noexcept {
    return {a.position - b.position, a.euler - b.euler, a.body_velocity - b.body_velocity,
            a.body_rate - b.body_rate};
  }
  friend RigidBodyState operator*(Scalar k, const RigidBodyState& a) noexcept {
    return {k * a.position, k * a.euler, k * a.body_velocity, k * a.body_rate};
  }
};

using RigidBodyStated = RigidBodyState<double>;
using RigidBodyStatef = RigidBodyState<float>;

/// Rigid-body state → the Euler state form: Ṗ = R V^B, Θ̇ = T ω (eq. (1)).
/// Requires cos θ ≠ 0 (check roll_pitch_in_domain first).
template <class Scalar>
EulerState<Scalar> to_euler_state(const RigidBodyState<Scalar>& x) noexcept {
  const EulerTrig<Scalar> trig(x.euler);
  EulerState<Scalar> out;
  out.position = x.position;
  out.velocity = rotation_matrix(trig) * x.body_velocity;
  out.euler = x.euler;
  out.euler_rate = euler_rate_matrix(trig) * x.body_rate;
  return out;
}

/// The Euler state form → rigid-body state: V^B = Rᵀ Ṗ, ω = W Θ̇.
template <class Scalar>
RigidBodyState<Scalar> to_rigid_body_state(const EulerState<Scalar>& x) noexcept {
  const EulerTrig<Scalar> trig(x.euler);
  RigidBodyState<Scalar> out;
  out.position = x.position;
  out.euler = x.euler;
  out.body_velocity = rotation_matrix(trig).transpose() * x.velocity;
  out.body_rate = body_rate_matrix(trig) * x.euler_rate;
  return out;
}

/// Full Newton-Euler rigid body, eqs. (1)–(2). State: RigidBodyState.
template <class Scalar>
class RigidBodyModel {
 public:
  using State = RigidBodyState<Scalar>;

  explicit RigidBodyModel(const QuadrotorParameters<Scalar>& params) noexcept
      : params_(params),
        inertia_(params.inertia_xx, params.inertia_yy, params.inertia_zz),
        inv_inertia_(Scalar(1) / params.inertia_xx, Scalar(1) / params.inertia_yy,
                     Scalar(1) / params.inertia_zz),
        inv_mass_(Scalar(1) / params.mass) {}

  const QuadrotorParameters<Scalar>& parameters() const noexcept { return params_; }

  /// Time derivative of the state for held inputs.
  /// @note See Eqs. (1) and (2).
  State derivative(const State& x, const PlantInput<Scalar>& in) const noexcept {
    const EulerTrig<Scalar> trig(x.euler);
    const Matrix3<Scalar> rot = rotation_matrix(trig);
    const Vector3<Scalar>& v = x.body_velocity;
    const Vector3<Scalar>& w = x.body_rate;
    State dx;
    dx.position = rot * v;
    dx.euler = euler_rate_matrix(trig) * w;
    // Gravity in the body frame is Rᵀ(0, 0, −g): −g times the third row of R.
    const Vector3<Scalar> gravity_body = -params_.gravity * rot.row(2).transpose();
    dx.body_velocity = gravity_body - w.cross(v);
    dx.body_velocity.z() += in.u(0) * inv_mass_;
    dx.body_velocity += rot.transpose() * (in.external_force * inv_mass_);  // Rᵀ F_ext / m
    Vector3<Scalar> momentum = inertia_.cwiseProduct(w);
    momentum.z() += params_.rotor_inertia * in.omega_r;  // rotors' J Ωr e_z
    const Vector3<Scalar> torque = in.u.template tail<3>() + in.external_torque;
    dx.body_rate = (torque - w.cross(momentum)).cwiseProduct(inv_inertia_);
    return dx;
  }

  /// The controllers' state form (see quadctl::to_euler_state).
  static EulerState<Scalar> to_euler_state(const State& x) noexcept {
    return quadctl::to_euler_state(x);
  }
  /// Builds a model state from the Euler state form.
  static State from_euler_state(const EulerState<Scalar>& x) noexcept {
    return to_rigid_body_state(x);
  }
  /// Valid domain: finite, and |φ|, |θ| < π/2 (T of eq. (1) exists; Assumption 1).
  static bool in_domain(const State& x) noexcept {
    return x.is_finite() && roll_pitch_in_domain(x.euler);
  }

 private:
  QuadrotorParameters<Scalar> params_;
  // Hoisted out of derivative(): no division in the per-step path.
  Vector3<Scalar> inertia_;      ///< (I_xx, I_yy, I_zz)
  Vector3<Scalar> inv_inertia_;  ///< (1/I_xx, 1/I_yy, 1/I_zz)
  Scalar inv_mass_;              ///< 1/m
};

using RigidBodyModeld = RigidBodyModel<double>;
using RigidBodyModelf = RigidBodyModel<float>;

/// Rigid-body model state → vehicle state: attitude = quaternion_from_euler_zyx(Θ),
/// world velocity = R(Θ) V^B, ω^B unchanged. A NaN/Inf or an overflow: valid = false and
/// out = VehicleState{}.
template <class Scalar>
ConversionStatus from_rigid_body_state(const RigidBodyState<Scalar>& x,
                                       VehicleState<Scalar>& out) noexcept {
  out = VehicleState<Scalar>{};
  ConversionStatus status;
  if (!x.is_finite()) {
    status.valid = false;
    return status;
  }
  const Vector3<Scalar> velocity = rotation_matrix(EulerTrig<Scalar>(x.euler)) * x.body_velocity;
  if (!all_finite(velocity)) {
    status.valid = false;
    return status;
  }
  out.position = x.position;
  out.velocity = velocity;
  out.attitude = quaternion_from_euler_zyx(x.euler);
  out.body_rate = x.body_rate;
  return status;
}

/// Vehicle state → rigid-body model state: Θ from the attitude (gimbal lock reported as in
/// euler_zyx_from_quaternion), V^B = Rᵀ ṗ^W with R of the normalised quaternion, ω^B
/// unchanged. No T is involved, so there is no Euler-rate guard. A NaN/Inf, a zero
/// quaternion or an overflow: valid = false and out = zero state.
template <class Scalar>
ConversionStatus to_rigid_body_state(const VehicleState<Scalar>& x,
                                     RigidBodyState<Scalar>& out) noexcept {
  out = RigidBodyState<Scalar>{};
  ConversionStatus status;
  Eigen::Quaternion<Scalar> unit;
  if (!x.is_finite() || !unit_quaternion(x.attitude, unit)) {
    status.valid = false;
    return status;
  }
  const Matrix3<Scalar> rot = unit.toRotationMatrix();
  Vector3<Scalar> euler;
  status = euler_zyx_from_rotation(rot, euler);
  const Vector3<Scalar> body_velocity = rot.transpose() * x.velocity;
  if (!all_finite(body_velocity)) {
    status.valid = false;
    return status;
  }
  out.position = x.position;
  out.euler = euler;
  out.body_velocity = body_velocity;
  out.body_rate = x.body_rate;
  return status;
}

}  // namespace quadctl
