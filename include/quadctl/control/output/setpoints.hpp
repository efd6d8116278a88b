/// @file
/// The outputs firmware takes besides rotor speeds, from one controller step: collective thrust
/// with body rates (a rate loop's setpoint: PX4 offboard, Crazyflie rate mode), and attitude
/// quaternion with thrust (an attitude loop's setpoint). The wrench u1..u4 for a firmware mixer is
/// ControlOutput::requested_input itself; normalised motor commands are in
/// vehicle/thrust_curve.hpp.
///
/// Frame and convention block
/// - World ENU (z up), body FLU; R = Rz(ψ) Ry(θ) Rx(φ) body → world; body rates ω (p, q, r)
///   [rad/s]; thrust [N] along body +z (ENU/FLU: convert with geometry/frames.hpp for NED/FRD).
/// - Cascade (Euler backstepping attitude law): the outer attitude loop's virtual controls are the
///   Euler-rate setpoints x̄8 = −k7 e7 + φ̇_d, x̄10 = −k9 e9 + θ̇_d, x̄12 = −k11 e11 + ψ̇_d (eqs. (28),
///   (33), (34)); a rate loop that tracks them makes e8, e10, e12 → 0, which is the inner loop's
///   job. As body rates: ω_sp = W(Θ) x̄ (Θ̇ = T ω, W = T⁻¹, geometry/rotation.hpp).
/// - Geometric SE(3) controller (or any controller with a reference attitude): ω_sp = Rᵀ R_d Ω_d −
///   K e_R with Ω_d = W(Θ_d) Θ̇_d the reference attitude's own body rate, e_R = ½ vee(R_dᵀ R −
///   Rᵀ R_d) (Lee et al. 2010), K [1/s] the attitude loop's proportional gain.
#pragma once

#include "quadctl/control/control_output.hpp"
#include "quadctl/control/controller_config.hpp"
#include "quadctl/control/flatness.hpp"
#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/geometry/rotation.hpp"
#include "quadctl/geometry/vehicle_state.hpp"

namespace quadctl {

/// A rate loop's setpoint.
template <class Scalar>
struct RateSetpoint {
  Scalar thrust = Scalar(0);                            ///< collective thrust u1 [N], body +z
  Vector3<Scalar> body_rate = Vector3<Scalar>::Zero();  ///< ω_sp (p, q, r) [rad/s], body FLU
};

/// An attitude loop's setpoint.
template <class Scalar>
struct AttitudeSetpoint {
  Eigen::Quaternion<Scalar> attitude =
      Eigen::Quaternion<Scalar>::Identity();  ///< R_d, body → world
  Scalar thrust = Scalar(0);                  ///< u1 [N]
  /// Ω_d = W(Θ_d) Θ̇_d: the reference attitude's body rate, a feed-forward [rad/s].
  Vector3<Scalar> body_rate = Vector3<Scalar>::Zero();
};

/// The rate setpoint of a cascade step with the Euler backstepping attitude law (file comment):
/// ω_sp = W(Θ)(Θ̇_d − diag(k7, k9, k11) e) with e = (e7, e9, e11) = out.errors.attitude and
/// Θ̇_d = out.reference_euler_rate; thrust = out.requested_input(0) (before the rotor map: the
/// firmware's rate loop and mixer saturate on their own). `x` is the state the step was given.
/// @note See Eqs. (28), (33), (34).
template <class Scalar>
RateSetpoint<Scalar> rate_setpoint_from_euler_backstepping(
    const BacksteppingGains<Scalar>& g, const EulerState<Scalar>& x,
    const ControlOutput<Scalar>& out) noexcept {
  const Vector3<Scalar> outer(g.k7, g.k9, g.k11);
  const Vector3<Scalar> euler_rate_sp =
      out.reference_euler_rate - outer.cwiseProduct(out.errors.attitude);
  RateSetpoint<Scalar> sp;
  sp.thrust = out.requested_input(0);
  sp.body_rate = body_rate_matrix(EulerTrig<Scalar>(x.euler)) * euler_rate_sp;
  return sp;
}

/// The rate setpoint of any step from its reference attitude (file comment): ω_sp = Rᵀ R_d Ω_d −
/// K e_R, R from the state, R_d from out.reference_euler, Ω_d = W(Θ_d) out.reference_euler_rate;
/// `attitude_gain` K per body axis [1/s].
template <class Scalar>
RateSetpoint<Scalar> rate_setpoint_from_reference_attitude(
    const Vector3<Scalar>& attitude_gain, const EulerState<Scalar>& x,
    const ControlOutput<Scalar>& out) noexcept {
  const Matrix3<Scalar> rot = rotation_matrix(EulerTrig<Scalar>(x.euler));
  const EulerTrig<Scalar> trig_d(out.reference_euler);
  const Matrix3<Scalar> rd = rotation_matrix(trig_d);
  const Vector3<Scalar> omega_d = body_rate_matrix(trig_d) * out.reference_euler_rate;
  const Vector3<Scalar> e_r =
      Scalar(0.5) * vee(Matrix3<Scalar>(rd.transpose() * rot - rot.transpose() * rd));
  RateSetpoint<Scalar> sp;
  sp.thrust = out.requested_input(0);
  sp.body_rate = rot.transpose() * (rd * omega_d) - attitude_gain.cwiseProduct(e_r);
  return sp;
}

/// The attitude setpoint of a step: R_d of out.reference_euler as a quaternion, u1 =
/// out.requested_input(0), Ω_d = W(Θ_d) out.reference_euler_rate.
template <class Scalar>
AttitudeSetpoint<Scalar> attitude_setpoint(const ControlOutput<Scalar>& out) noexcept {
  AttitudeSetpoint<Scalar> sp;
  sp.attitude = quaternion_from_euler_zyx(out.reference_euler);
  sp.thrust = out.requested_input(0);
  sp.body_rate =
      body_rate_matrix(EulerTrig<Scalar>(out.reference_euler)) * out.reference_euler_rate;
  return sp;
}

}  // namespace quadctl
