/// @file
/// The geometric attitude law on SO(3) (Lee, Leok & McClamroch, CDC 2010): the moment that makes
/// the rigid body's attitude error obey J ė_Ω = −k_R e_R − k_Ω e_Ω exactly; as a function that
/// the SE(3) controller uses, and as an attitude law of the cascade (GeometricSo3Attitude).
///
/// Frame and convention block
/// - R, R_d map body to world (ZYX: R = Rz(ψ) Ry(θ) Rx(φ), geometry/rotation.hpp); ω, Ω_d are
///   body angular velocities [rad/s] (Ṙ = R ω̂); torques about body x, y, z [N m].
/// - Plant: the Newton-Euler rigid body, eq. (2): J ω̇ + ω × (J ω + J_r Ω_r e_z) = M,
///   J = diag(I_xx, I_yy, I_zz).
/// - e_R = ½ vee(R_dᵀ R − Rᵀ R_d), e_Ω = ω − Rᵀ R_d Ω_d;
///   M = −k_R e_R − k_Ω e_Ω + ω × (J ω + J_r Ω_r e_z) − J (ω̂ Rᵀ R_d Ω_d − Rᵀ R_d Ω̇_d).
///   For a rotation error of angle α about a unit axis a, e_R = sin α · a: the law holds at every
///   attitude, including where ZYX Euler angles are singular.
#pragma once

#include "quadctl/control/attitude/attitude_command.hpp"
#include "quadctl/control/backstepping_step.hpp"
#include "quadctl/control/controller_config.hpp"
#include "quadctl/control/flatness.hpp"
#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/geometry/rotation.hpp"
#include "quadctl/vehicle/parameters.hpp"

namespace quadctl {

/// The geometric SO(3) moment (see the file comment). `desired_rate` = Ω_d and `desired_accel` =
/// Ω̇_d are the body rate and acceleration of R_d (in R_d's own body frame); `inertia` = J's
/// diagonal [kg m²]; `rotor_momentum` = J_r Ω_r [kg m²/s]; `kr`, `kw` the diagonal gains
/// [N m/rad, N m s/rad].
/// @note Lee, Leok & McClamroch (2010), eqs. (11)–(12) and (16), with z up.
template <class Scalar>
AttitudeCommand<Scalar> geometric_so3_moment(
    const Matrix3<Scalar>& rot, const Vector3<Scalar>& omega, const Matrix3<Scalar>& rd,
    const Vector3<Scalar>& desired_rate, const Vector3<Scalar>& desired_accel,
    const Vector3<Scalar>& inertia, Scalar rotor_momentum, const Vector3<Scalar>& kr,
    const Vector3<Scalar>& kw) noexcept {
  const Matrix3<Scalar> rt_rd = rot.transpose() * rd;
  AttitudeCommand<Scalar> out;
  out.attitude_error = Scalar(0.5) * vee(Matrix3<Scalar>(rd.transpose() * rot - rt_rd));
  const Vector3<Scalar> omega_d = rt_rd * desired_rate;       // Rᵀ R_d Ω_d
  const Vector3<Scalar> omega_d_dot = rt_rd * desired_accel;  // Rᵀ R_d Ω̇_d
  out.rate_error = omega - omega_d;
  Vector3<Scalar> momentum = inertia.cwiseProduct(omega);
  momentum.z() += rotor_momentum;  // + J_r Ω_r e_z
  out.torque = -kr.cwiseProduct(out.attitude_error) - kw.cwiseProduct(out.rate_error) +
               omega.cross(momentum) -
               inertia.cwiseProduct(Vector3<Scalar>(omega.cross(omega_d) - omega_d_dot));
  return out;
}

/// The geometric SO(3) attitude law as a policy of CascadeController: R_d = R(Θ_d),
/// Ω_d = W(Θ_d) Θ̇_d and Ω̇_d = W(Θ_d) Θ̈_d + Ẇ(Θ_d, Θ̇_d) Θ̇_d from the position law's reference
/// angles, then geometric_so3_moment. Gains matched to the Euler backstepping's poles, axis by
/// axis: for a small error the law gives J_i ë + k_Ω,i ė + k_R,i e = 0 and the backstepping
/// ë + (k_a + k_b) ė + (1 + k_a k_b) e = 0 (control/backstepping_step.hpp), so
/// k_R,i = (1 + k_a k_b) J_i and k_Ω,i = (k_a + k_b) J_i with (k_a, k_b) = (k7, k8), (k9, k10),
/// (k11, k12). The torque mapping option does not apply (the law is written for the rigid body).
struct GeometricSo3Attitude {
  static constexpr const char* kName = "geometric-so3";

  /// Per-configuration constants.
  template <class Scalar>
  struct Constants {
    Vector3<Scalar> inertia;  ///< (I_xx, I_yy, I_zz) [kg m²]
    Vector3<Scalar> kr;       ///< k_R [N m/rad]
    Vector3<Scalar> kw;       ///< k_Ω [N m s/rad]
    Constants(const QuadrotorParameters<Scalar>& p, const ControllerConfig<Scalar>& c) noexcept
        : inertia(p.inertia_xx, p.inertia_yy, p.inertia_zz) {
      const BacksteppingGains<Scalar>& g = c.gains;
      const Vector2<Scalar> roll = pd_equivalent_gains(g.k7, g.k8);
      const Vector2<Scalar> pitch = pd_equivalent_gains(g.k9, g.k10);
      const Vector2<Scalar> yaw = pd_equivalent_gains(g.k11, g.k12);
      kr = Vector3<Scalar>(roll.x(), pitch.x(), yaw.x()).cwiseProduct(inertia);
      kw = Vector3<Scalar>(roll.y(), pitch.y(), yaw.y()).cwiseProduct(inertia);
    }
  };

  /// Torque for the state x (trig its sines and cosines) to track `ref`; the yaw loop's step is
  /// not used (the yaw error is part of e_R).
  template <class Scalar>
  static AttitudeCommand<Scalar> torque(const ControllerConfig<Scalar>& /*c*/,
                                        const Constants<Scalar>& k,
                                        const QuadrotorParameters<Scalar>& p,
                                        const EulerState<Scalar>& x, const EulerTrig<Scalar>& trig,
                                        const AttitudeReference<Scalar>& ref,
                                        const BacksteppingTerms<Scalar>& /*yaw*/,
                                        Scalar omega_r) noexcept {
    const EulerTrig<Scalar> trig_d(ref.euler);
    const Matrix3<Scalar> w_d = body_rate_matrix(trig_d);
    const Vector3<Scalar> desired_rate = w_d * ref.euler_rate;
    const Vector3<Scalar> desired_accel =
        w_d * ref.euler_accel +
        body_rate_matrix_derivative(trig_d, ref.euler_rate) * ref.euler_rate;
    return geometric_so3_moment(rotation_matrix(trig),
                                Vector3<Scalar>(body_rate_matrix(trig) * x.euler_rate),
                                rotation_matrix(trig_d), desired_rate, desired_accel, k.inertia,
                                p.rotor_inertia * omega_r, k.kr, k.kw);
  }
};

}  // namespace quadctl
