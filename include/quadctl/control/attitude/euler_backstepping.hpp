/// @file
/// Attitude backstepping, eqs. (26)–(34): desired Euler-angle accelerations, then body
/// torques by one of two exact mappings; and the cascade's attitude law built from them
/// (EulerBacksteppingAttitude).
///
/// Frame and convention block: ZYX Euler angles (φ, θ, ψ); body rates ω in B; torques
/// (u2, u3, u4) about body x, y, z [N m]. The yaw error is wrapped to (−π, π] so that
/// any yaw reference works.
#pragma once

#include "quadctl/control/attitude/attitude_command.hpp"
#include "quadctl/control/backstepping_step.hpp"
#include "quadctl/control/controller_config.hpp"
#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/geometry/rotation.hpp"
#include "quadctl/model/euler_drift.hpp"
#include "quadctl/vehicle/parameters.hpp"

namespace quadctl {

/// Errors and commanded Euler-angle accelerations of the attitude loop.
template <class Scalar>
struct AttitudeTerms {
  Vector3<Scalar> outer_error;  ///< (e7, e9, e11) [rad]
  Vector3<Scalar> inner_error;  ///< (e8, e10, e12) [rad/s]
  Vector3<Scalar> euler_accel;  ///< Θ̈_des [rad/s²]
};

/// Yaw backstepping: e11 = wrap(ψ − ψ_d), x̄12 = −k11 e11 + ψ̇_d (34), e12 = ψ̇ − x̄12,
/// ψ̈_des = −k12 e12 + x̄12' − e11 so that u4 = I_zz(ψ̈_des − f3) is eq. (32). The wrapped
/// error makes every yaw reference work.
/// @note See Eqs. (32), (34).
template <class Scalar>
BacksteppingTerms<Scalar> yaw_backstepping(const BacksteppingGains<Scalar>& g, Scalar yaw,
                                           Scalar yaw_rate, Scalar ref, Scalar ref_rate,
                                           Scalar ref_accel) noexcept {
  return backstepping_step(g.k11, g.k12, wrap_angle(yaw - ref), yaw_rate - ref_rate, ref_accel);
}

/// Roll and pitch backstepping, joined with the yaw loop's terms (yaw_backstepping).
/// Roll: e7 = φ − φ_d (27), x̄8 = −k7 e7 + φ̇_d (28), e8 = φ̇ − x̄8 (29),
/// φ̈_des = −k8 e8 + x̄8' − e7 so that u2 = I_xx(φ̈_des − f1) is eq. (30).
/// Pitch (k9, k10) gives eq. (31) with (33). `ref*` are (φ_d, θ_d) and their derivatives.
/// @note See Eqs. (26)–(31), (33).
template <class Scalar>
AttitudeTerms<Scalar> attitude_backstepping(
    const BacksteppingGains<Scalar>& g, const Vector3<Scalar>& euler,
    const Vector3<Scalar>& euler_rate, const Vector2<Scalar>& ref, const Vector2<Scalar>& ref_rate,
    const Vector2<Scalar>& ref_accel, const BacksteppingTerms<Scalar>& yaw) noexcept {
  const BacksteppingTerms<Scalar> roll = backstepping_step(
      g.k7, g.k8, euler.x() - ref.x(), euler_rate.x() - ref_rate.x(), ref_accel.x());
  const BacksteppingTerms<Scalar> pitch = backstepping_step(
      g.k9, g.k10, euler.y() - ref.y(), euler_rate.y() - ref_rate.y(), ref_accel.y());
  return {Vector3<Scalar>(roll.outer_error, pitch.outer_error, yaw.outer_error),
          Vector3<Scalar>(roll.inner_error, pitch.inner_error, yaw.inner_error),
          Vector3<Scalar>(roll.command, pitch.command, yaw.command)};
}

/// Torques for the Newton-Euler rigid body: ω = W Θ̇, ω̇_des = W Θ̈_des + Ẇ Θ̇,
/// τ = I ω̇_des + ω × (I ω + J Ωr e_z). Inverts eq. (2) exactly, so that the Euler angles
/// of the rigid body follow Θ̈_des.
template <class Scalar>
Vector3<Scalar> torques_for_rigid_body(const QuadrotorParameters<Scalar>& p,
                                       const EulerTrig<Scalar>& trig,
                                       const Vector3<Scalar>& euler_rate, Scalar omega_r,
                                       const Vector3<Scalar>& euler_accel) noexcept {
  const Matrix3<Scalar> w = body_rate_matrix(trig);
  const Vector3<Scalar> omega = w * euler_rate;
  const Vector3<Scalar> omega_dot =
      w * euler_accel + body_rate_matrix_derivative(trig, euler_rate) * euler_rate;
  const Vector3<Scalar> inertia(p.inertia_xx, p.inertia_yy, p.inertia_zz);
  Vector3<Scalar> momentum = inertia.cwiseProduct(omega);
  momentum.z() += p.rotor_inertia * omega_r;
  return Vector3<Scalar>(inertia.cwiseProduct(omega_dot) + omega.cross(momentum));
}

/// The attitude law of the paper, eqs. (26)–(34), as a policy of CascadeController: Euler
/// backstepping per axis (gains k7..k12), then the torque mapping of the configuration
/// (TorqueMapping: eq. (3)'s, or the rigid body's exact one).
struct EulerBacksteppingAttitude {
  static constexpr const char* kName = "euler-backstepping";

  /// Per-configuration constants (no division in the per-step path).
  template <class Scalar>
  struct Constants {
    detail::PaperModelCoefficients<Scalar> model;
    Vector3<Scalar> inertia;  ///< (I_xx, I_yy, I_zz) [kg m²]
    Constants(const QuadrotorParameters<Scalar>& p, const ControllerConfig<Scalar>& /*c*/) noexcept
        : model(p), inertia(p.inertia_xx, p.inertia_yy, p.inertia_zz) {}
  };

  /// Torque for the state x (trig its sines and cosines) to track `ref`; `yaw` is the yaw loop's
  /// step (yaw_backstepping), which the cascade computes first; Ωr [rad/s] enters the gyroscopic
  /// terms.
  /// @note See Eqs. (26)–(34).
  template <class Scalar>
  static AttitudeCommand<Scalar> torque(const ControllerConfig<Scalar>& c,
                                        const Constants<Scalar>& k,
                                        const QuadrotorParameters<Scalar>& p,
                                        const EulerState<Scalar>& x, const EulerTrig<Scalar>& trig,
                                        const AttitudeReference<Scalar>& ref,
                                        const BacksteppingTerms<Scalar>& yaw,
                                        Scalar omega_r) noexcept {
    const AttitudeTerms<Scalar> att = attitude_backstepping(
        c.gains, x.euler, x.euler_rate, Vector2<Scalar>(ref.euler.template head<2>()),
        Vector2<Scalar>(ref.euler_rate.template head<2>()),
        Vector2<Scalar>(ref.euler_accel.template head<2>()), yaw);
    AttitudeCommand<Scalar> out;
    if (c.torque_mapping == TorqueMapping::kRigidBody) {
      out.torque = torques_for_rigid_body(p, trig, x.euler_rate, omega_r, att.euler_accel);
    } else {
      // u_i = I_ii (Θ̈_des,i − f_i): eqs. (30)–(32), exact for the paper's model, eq. (3).
      const Vector3<Scalar> f_drift = detail::paper_model_drift(k.model, x.euler_rate, omega_r);
      out.torque = k.inertia.cwiseProduct(att.euler_accel - f_drift);
    }
    out.attitude_error = att.outer_error;
    out.rate_error = att.inner_error;
    return out;
  }
};

}  // namespace quadctl
