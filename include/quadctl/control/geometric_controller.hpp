/// @file
/// Geometric tracking controller on SE(3) (Lee, Leok & McClamroch, "Geometric tracking control
/// of a quadrotor UAV on SE(3)", CDC 2010), a peer of the cascade controllers with the same
/// interface, guards, status flags and output.
///
/// Frame and convention block
/// - World frame E: z up, gravity −g e_z (Lee et al. use z down; every sign below is for z up).
///   Body frame B: thrust along body +z. R = Rz(ψ) Ry(θ) Rx(φ) maps body to world.
/// - Input: EulerState (world position and velocity, ZYX Euler angles and rates). The law
///   works on R = R(Θ) (geometry/rotation.hpp) and the body rate ω = W(Θ) Θ̇.
/// - Plant it is written for: the Newton-Euler rigid body, eqs. (1)–(2):
///   m P̈ = u1 R e_z − m g e_z, J ω̇ + ω × (J ω + J_r Ω_r e_z) = M, J = diag(I_xx, I_yy, I_zz).
/// - Output: (u1, M) [N, N m] as the rotors really give them, rotor speeds [rad/s] and the
///   diagnostics of ControlOutput. Every output is finite, always.
///
/// The law (one step):
/// 1. e_x = P − P_d, e_v = Ṗ − Ṗ_d [m, m/s];
///    F_des = m (P̈_d + g e_z) − k_x e_x − k_v e_v [N] (Lee et al. 2010, with z up).
///    With R e_z ∥ F_des and u1 = |F_des|: m ë_x = −k_x e_x − k_v e_v.
/// 2. Guards on F_des, in this order: its vertical part is floored at m·min_collective_acceleration
///    (kCollectiveAccelerationFloor); then its angle to world z is limited to max_reference_tilt by
///    scaling the horizontal part, direction kept (kReferenceTiltLimited).
/// 3. R_d, Ω_d, Ω̇_d: the flatness map (control/flatness.hpp) of t = F_des/m with the
///    reference's jerk and snap as ṫ, ẗ and the reference yaw, ψ̇, ψ̈: b3_d = F_des/|F_des|, b1_d
///    from the yaw (ZYX-consistent, so the yaw of R_d is ψ_d). Feed-forward only: the feedback
///    part of ṫ (−(k_x ė_x + k_v ė_v)/m) is not differentiated, so Ω_d and Ω̇_d are exact when
///    e_x = e_v = 0 and no model prediction is used. When a guard of step 2 acted, ṫ = ẗ = 0
///    (the limited thrust vector does not follow the reference): only the yaw terms remain.
/// 4. e_R = ½ vee(R_dᵀ R − Rᵀ R_d), e_Ω = ω − Rᵀ R_d Ω_d (Lee et al. 2010);
///    M = −k_R e_R − k_Ω e_Ω + ω × (J ω + J_r Ω_r e_z) − J (ω̂ Rᵀ R_d Ω_d − Rᵀ R_d Ω̇_d)
///    (Lee et al. 2010, with the rotors' gyroscopic momentum J_r Ω_r e_z of eq. (2); Ω_r is the
///    previous step's). On the rigid body this gives J ė_Ω = −k_R e_R − k_Ω e_Ω exactly.
/// 5. u1 = F_des · R e_z (Lee et al. 2010); then the mixer (vehicle/rotor_mixer.hpp: the "+"
///    rotor map by default, LayoutRotorMixer for an X or any quadrotor layout).
///
/// Default gains, matched to the cascade's poles (derivation at GeometricGains).
#pragma once

#include "quadctl/control/attitude/geometric_so3.hpp"
#include "quadctl/control/control_output.hpp"
#include "quadctl/control/controller_config.hpp"
#include "quadctl/control/flatness.hpp"
#include "quadctl/control/reference_attitude.hpp"
#include "quadctl/control/vehicle_state_input.hpp"
#include "quadctl/core/status.hpp"
#include "quadctl/core/validation.hpp"
#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/geometry/rotation.hpp"
#include "quadctl/trajectory/trajectory_sample.hpp"
#include "quadctl/vehicle/parameters.hpp"
#include "quadctl/vehicle/rotor_map.hpp"
#include "quadctl/vehicle/rotor_mixer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace quadctl {

/// Gains of the geometric law, normalised by the mass and the inertia so that the defaults
/// hold for any vehicle: k_x = m diag(position_kp), k_v = m diag(position_kd),
/// k_R = diag(attitude_kr) J, k_Ω = diag(attitude_kw) J (per axis).
///
/// Defaults, matched to the cascade controllers' poles:
/// - Position: with R e_z ∥ F_des the error obeys ë_x + (k_v/m) ė_x + (k_x/m) e_x = 0. The
///   backstepping position law (20)–(22) expands to ë + (k3 + k4) ė + (1 + k3 k4) e = 0, so
///   k_x/m = 1 + k3 k4 = 5 s⁻², k_v/m = k3 + k4 = 4 s⁻¹ (poles −2 ± i), the SAA PD defaults.
/// - Attitude: for a small error about one body axis i, e_R,i ≈ the angle error and the law
///   gives J_i ë + k_Ω,i ė + k_R,i e = 0. The attitude backstepping (27)–(31) with
///   e8 = ė7 + k7 e7 and ė8 = −k8 e8 − e7 gives ë7 + (k7 + k8) ė7 + (1 + k7 k8) e7 = 0; the
///   defaults k7 = k8 = 12 give 24 and 145, so k_R = 145 J [N m/rad], k_Ω = 24 J [N m s/rad]
///   (poles −12 ± i), on every axis.
template <class Scalar>
struct GeometricGains {
  Vector3<Scalar> position_kp = Vector3<Scalar>::Constant(Scalar(5));    ///< k_x/m [1/s²]
  Vector3<Scalar> position_kd = Vector3<Scalar>::Constant(Scalar(4));    ///< k_v/m [1/s]
  Vector3<Scalar> attitude_kr = Vector3<Scalar>::Constant(Scalar(145));  ///< k_R J⁻¹ [1/s²]
  Vector3<Scalar> attitude_kw = Vector3<Scalar>::Constant(Scalar(24));   ///< k_Ω J⁻¹ [1/s]
};

template <class Scalar>
struct GeometricConfig;

/// Checks every gain and the guards that the geometric law uses; names the first bad field.
/// limits.min_tilt_cosine is not used (u1 = F_des · R e_z needs no tilt compensation) but is
/// checked like the cascades' (validate(ControllerLimits)).
template <class Scalar>
Validation validate(const GeometricConfig<Scalar>& c) noexcept;

/// Everything the geometric controller needs besides the vehicle's parameters.
template <class Scalar>
struct GeometricConfig {
  GeometricGains<Scalar> gains;
  /// The cascade's guards: max_reference_tilt (angle between F_des and world z) and
  /// min_collective_acceleration (floor of F_des,z/m). min_tilt_cosine is unused.
  ControllerLimits<Scalar> limits;
  /// Period at which step() is called [s]. The law itself keeps no filter state; the period
  /// is declared so that every controller has one cycle time, which simulate() checks.
  Scalar control_period = Scalar(0.01);

  /// Same as the free function validate(const GeometricConfig&).
  Validation validate() const noexcept { return quadctl::validate(*this); }
};

using GeometricConfigd = GeometricConfig<double>;
using GeometricConfigf = GeometricConfig<float>;

template <class Scalar>
Validation validate(const GeometricConfig<Scalar>& c) noexcept {
  const Vector3<Scalar>* gains[] = {&c.gains.position_kp, &c.gains.position_kd,
                                    &c.gains.attitude_kr, &c.gains.attitude_kw};
  const char* names[] = {"gains.position_kp", "gains.position_kd", "gains.attitude_kr",
                         "gains.attitude_kw"};
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (!is_positive_finite((*gains[i])(k)))
        return Validation::fail(names[i], "every component must be positive and finite");
    }
  }
  // The same guards as the cascades (min_tilt_cosine is unused here but checked alike, so
  // one ControllerLimits value serves every controller).
  const Validation limits = validate(c.limits);
  if (!limits.ok) return limits;
  if (!is_positive_finite(c.control_period))
    return Validation::fail("control_period", "must be positive and finite");
  return Validation::pass();
}

/// The geometric configuration checked on its own, then against the vehicle: the guards as for
/// the cascades, and the attitude gains times the inertia (k_R = attitude_kr J, k_Ω =
/// attitude_kw J) finite.
template <class Scalar>
Validation validate_for(const QuadrotorParameters<Scalar>& p,
                        const GeometricConfig<Scalar>& c) noexcept {
  const Validation own = validate(c);
  if (!own.ok) return own;
  const Validation limits = validate(p, c.limits);
  if (!limits.ok) return limits;
  const Vector3<Scalar> inertia(p.inertia_xx, p.inertia_yy, p.inertia_zz);
  if (!all_finite(c.gains.attitude_kr.cwiseProduct(inertia)))
    return Validation::fail("gains.attitude_kr", "times the inertia overflows");
  if (!all_finite(c.gains.attitude_kw.cwiseProduct(inertia)))
    return Validation::fail("gains.attitude_kw", "times the inertia overflows");
  return Validation::pass();
}

/// Geometric SE(3) tracking controller (see the file comment for the law and its frames).
/// Holds only fixed-size state (the hoisted gains and the last Ωr); no allocation. `Mixer` is
/// the rotor stage (vehicle/rotor_mixer.hpp).
template <class Scalar, class Mixer = PlusRotorMixer<Scalar>>
class GeometricController {
  static_assert(is_rotor_mixer<Mixer, Scalar>::value,
                "Mixer does not fulfil the mixer contract (vehicle/rotor_mixer.hpp)");

 public:
  using Output = ControlOutput<Scalar>;
  using Config = GeometricConfig<Scalar>;
  using MixerType = Mixer;

  /// With a mixer built from the parameters alone (PlusRotorMixer).
  template <class M = Mixer,
            std::enable_if_t<std::is_constructible<M, const QuadrotorParameters<Scalar>&>::value,
                             int> = 0>
  GeometricController(const QuadrotorParameters<Scalar>& params, const Config& config) noexcept
      : GeometricController(params, config, Mixer(params)) {}

  /// With a mixer built from the parameters and a rotor layout (LayoutRotorMixer).
  template <class M = Mixer,
            std::enable_if_t<std::is_constructible<M, const QuadrotorParameters<Scalar>&,
                                                   const RotorLayout<Scalar, 4>&>::value,
                             int> = 0>
  GeometricController(const QuadrotorParameters<Scalar>& params, const Config& config,
                      const RotorLayout<Scalar, 4>& layout) noexcept
      : GeometricController(params, config, Mixer(params, layout)) {}

  /// With a mixer built by the caller.
  GeometricController(const QuadrotorParameters<Scalar>& params, const Config& config,
                      const Mixer& mixer) noexcept
      : params_(params),
        config_(config),
        params_check_(validate(params)),
        config_check_(validate_for(params, config)),
        mixer_(mixer),
        inertia_(params.inertia_xx, params.inertia_yy, params.inertia_zz),

        kr_(config.gains.attitude_kr.cwiseProduct(inertia_)),
        kw_(config.gains.attitude_kw.cwiseProduct(inertia_)),

        tan_max_tilt_(std::tan(config.limits.max_reference_tilt)) {}

  /// Result of validating the parameters, then the configuration, then the mixer. A step with
  /// an invalid one returns kInvalidConfiguration and an all-zero output (motors off).
  Validation validation() const noexcept {
    if (!params_check_.ok) return params_check_;
    if (!config_check_.ok) return config_check_;
    return mixer_.validation();
  }
  /// The rotor stage (vehicle/rotor_mixer.hpp).
  const Mixer& mixer() const noexcept { return mixer_; }
  const QuadrotorParameters<Scalar>& parameters() const noexcept { return params_; }
  const Config& config() const noexcept { return config_; }
  /// The one cycle time of this controller [s]: step() must be called at this period
  /// (simulate() refuses to run a controller whose period differs from its own).
  Scalar control_period() const noexcept { return config_.control_period; }
  static constexpr const char* name() noexcept { return "geometric"; }

  /// Rotor speeds measured by the ESCs [rad/s], in the mixer's layout: the next step's Ωr comes
  /// from them (see CascadeController::set_measured_rotor_speed for the contract).
  Status set_measured_rotor_speed(const Vector4<Scalar>& measured) noexcept {
    return detail::measured_residual_speed(mixer_, params_, measured, last_omega_r_);
  }

  /// Forgets the last rotor speeds (call before a new flight).
  void reset() noexcept { last_omega_r_ = Scalar(0); }

  /// One control step from the vehicle state as an estimator gives it (quaternion attitude,
  /// body rate; see control/vehicle_state_input.hpp). Same contract as the Euler-form step.
  Status step(const VehicleState<Scalar>& x, const TrajectorySample<Scalar>& ref,
              Output& out) noexcept {
    return detail::step_from_vehicle_state(*this, x, ref, out);
  }

  /// One control step. Always finite output; see ControlOutput::status.
  ///
  /// ControlOutput fields:
  /// - reference_euler = ZYX angles of R_d: φ_d = atan2(R_d,32, R_d,33),
  ///   θ_d = atan2(−R_d,31, √(R_d,32² + R_d,33²)) ∈ [−π/2, π/2], ψ_d = ref.yaw (equal to the
  ///   yaw of R_d mod 2π by construction; unwrapped like the cascade's);
  ///   reference_euler_rate = T(Θ_d) Ω_d; reference_euler_accel = T(Θ_d)(Ω̇_d − Ẇ Θ̇_d).
  /// - errors: e_x, e_v (altitude and horizontal parts) and e_R, e_Ω (TrackingErrors).
  /// - commanded_accel = F_des/m − g e_z (after the guards) [m/s²];
  ///   collective_accel = |F_des|/m [m/s²].
  Status step(const EulerState<Scalar>& x, const TrajectorySample<Scalar>& ref,
              Output& out) noexcept {
    const Status status = detail::guarded_step(
        params_check_.ok && config_check_.ok && mixer_ok_, x.is_finite(), ref.is_finite(), params_,
        mixer_, out, [&]() noexcept { compute(x, ref, out); }, []() noexcept {});
    if (!status.is_error()) last_omega_r_ = out.omega_r;
    return status;
  }

 private:
  void compute(const EulerState<Scalar>& x, const TrajectorySample<Scalar>& ref,
               Output& out) noexcept {
    const ControllerLimits<Scalar>& lim = config_.limits;
    // The law itself holds at every attitude; the flag reports that the Euler state form
    // (Θ̇ = T ω) is at its singularity, as the cascade does.
    if (!roll_pitch_in_domain(x.euler)) out.status.set(StatusFlag::kAttitudeOutOfDomain);
    const EulerTrig<Scalar> trig(x.euler);
    const Matrix3<Scalar> rot = rotation_matrix(trig);
    const Vector3<Scalar> omega = body_rate_matrix(trig) * x.euler_rate;  // ω = W Θ̇, body

    // 1. Translational errors and the desired thrust per mass t = F_des/m, world frame [m/s²]:
    //    t = P̈_d + g e_z − (k_x/m) e_x − (k_v/m) e_v. Per mass, so that the guards work in the
    //    units validate() checks (a tiny mass would make F_des subnormal).
    const Vector3<Scalar> ex = x.position - ref.position;
    const Vector3<Scalar> ev = x.velocity - ref.velocity;
    Vector3<Scalar> thrust = ref.acceleration - config_.gains.position_kp.cwiseProduct(ex) -
                             config_.gains.position_kd.cwiseProduct(ev);
    thrust.z() += params_.gravity;

    // 2. Guards: floor of the vertical part, then the tilt of the thrust vector.
    bool guarded = false;
    // An overflowed vertical command is an error, never a floored one (see the cascade).
    if (!std::isfinite(thrust.z())) out.status.set(StatusFlag::kNonFiniteCommand);
    if (thrust.z() < lim.min_collective_acceleration) {
      thrust.z() = lim.min_collective_acceleration;
      out.status.set(StatusFlag::kCollectiveAccelerationFloor);
      guarded = true;
    }
    // |t_h| / t_z ≤ tan(max tilt), on the ratio itself (t_z tan(max tilt) could overflow); the
    // horizontal direction is kept exactly.
    Vector2<Scalar> tilt_tangent;
    if (detail::limit_ratio(Vector2<Scalar>(thrust.template head<2>()), thrust.z(),
                            Scalar(1) / thrust.z(), tan_max_tilt_, tilt_tangent)) {
      const Scalar max = std::numeric_limits<Scalar>::max();
      thrust.template head<2>() = (tilt_tangent * thrust.z()).cwiseMax(-max).cwiseMin(max);
      out.status.set(StatusFlag::kReferenceTiltLimited);
      guarded = true;
    }
    const Vector3<Scalar> force = params_.mass * thrust;  // F_des [N]

    // 3. R_d, Ω_d, Ω̇_d by flatness of t = F_des/m with the reference's jerk and snap.
    const Vector3<Scalar> zero = Vector3<Scalar>::Zero();
    const FlatAttitude<Scalar> flat =
        flat_attitude_from_thrust(thrust, guarded ? zero : ref.jerk, guarded ? zero : ref.snap,
                                  ref.yaw, ref.yaw_rate, ref.yaw_acceleration);
    const Matrix3<Scalar>& rd = flat.rotation;

    // 4. Attitude errors (body frame) and the moment [N m] (control/attitude/geometric_so3.hpp).
    const AttitudeCommand<Scalar> attitude =
        geometric_so3_moment(rot, omega, rd, flat.body_rate, flat.body_accel, inertia_,
                             params_.rotor_inertia * last_omega_r_, kr_, kw_);
    const Vector3<Scalar>& e_r = attitude.attitude_error;
    const Vector3<Scalar>& e_w = attitude.rate_error;
    const Vector3<Scalar>& moment = attitude.torque;

    // 5. Thrust along the current body z, then the rotor map.
    const Scalar u1 = force.dot(rot.col(2));
    out.requested_input = Vector4<Scalar>(u1, moment.x(), moment.y(), moment.z());
    const RotorCommand<Scalar> rotors = mixer_.mix(params_, out.requested_input);
    out.status.merge(rotors.status);
    out.achieved_input = rotors.achieved.u;
    out.rotor_speed = rotors.speed;
    out.omega_r = rotors.achieved.omega_r;

    // Diagnostics: R_d as ZYX Euler angles (cos θ_d = b1·x_c > 0 by construction), and Ω_d,
    // Ω̇_d as Euler-angle rates: Θ̇ = T Ω, Θ̈ = T (Ω̇ − Ẇ Θ̇).
    const Scalar cos_pitch_d = std::sqrt(rd(2, 1) * rd(2, 1) + rd(2, 2) * rd(2, 2));
    out.reference_euler = Vector3<Scalar>(std::atan2(rd(2, 1), rd(2, 2)),
                                          std::atan2(-rd(2, 0), cos_pitch_d), ref.yaw);
    // T(Θ) and Ẇ(Θ, Θ̇) depend on φ and θ only; their sines and cosines are read off R_d
    // (R_31 = −sin θ, R_32 = cos θ sin φ, R_33 = cos θ cos φ) instead of being recomputed.
    EulerTrig<Scalar> trig_d(Vector3<Scalar>::Zero());
    trig_d.sp = -rd(2, 0);
    trig_d.cp = cos_pitch_d;
    if (cos_pitch_d > Scalar(0)) {
      trig_d.sr = rd(2, 1) / cos_pitch_d;
      trig_d.cr = rd(2, 2) / cos_pitch_d;
    }
    const Matrix3<Scalar> t_d = euler_rate_matrix(trig_d);
    out.reference_euler_rate = t_d * flat.body_rate;
    out.reference_euler_accel =
        t_d * (flat.body_accel - body_rate_matrix_derivative(trig_d, out.reference_euler_rate) *
                                     out.reference_euler_rate);
    out.errors.altitude = ex.z();
    out.errors.altitude_rate = ev.z();
    out.errors.position = ex.template head<2>();
    out.errors.velocity = ev.template head<2>();
    out.errors.attitude = e_r;
    out.errors.attitude_rate = e_w;
    out.commanded_accel = thrust;
    out.commanded_accel.z() -= params_.gravity;
    out.collective_accel = flat.thrust_per_mass;
  }

  QuadrotorParameters<Scalar> params_;
  Config config_;
  Validation params_check_;
  Validation config_check_;
  Mixer mixer_;
  bool mixer_ok_ = mixer_.validation().ok;
  // Per-configuration constants hoisted out of the per-step path.
  Vector3<Scalar> inertia_;  ///< J = (I_xx, I_yy, I_zz) [kg m²]

  Vector3<Scalar> kr_;  ///< k_R = attitude_kr J [N m/rad]
  Vector3<Scalar> kw_;  ///< k_Ω = attitude_kw J [N m s/rad]

  Scalar tan_max_tilt_;  ///< tan(limits.max_reference_tilt)
  Scalar last_omega_r_ = Scalar(0);
};

using GeometricControllerd = GeometricController<double>;
using GeometricControllerf = GeometricController<float>;

}  // namespace quadctl
