/// @file
/// The composed controller: altitude loop, a position law, the reference-angle derivatives, an
/// attitude law, the guards and the rotor map, in one noexcept step. The position and attitude
/// laws are policies whose contracts are written and checked in control/controller_concepts.hpp.
///
/// Frame and convention block
/// - Input: the Euler state form (EulerState: world position/velocity, ZYX Euler angles
///   and their rates; z up) and a TrajectorySample. A rigid-body state is converted first
///   (to_euler_state).
/// - Output: (u1, u2, u3, u4) [N, N m] as the rotors will really give them, rotor speeds
///   [rad/s] in the mixer's layout ("+" by default; any quadrotor layout with LayoutRotorMixer,
///   vehicle/rotor_mixer.hpp), and diagnostics. Every output is finite, always.
/// - Ωr of the gyroscopic terms: the last step's commanded rotor speeds, or measured ones given
///   by set_measured_rotor_speed() before the step.
/// - Order of one step: altitude (eqs. (7)–(11), (14)) → yaw (eqs. (32), (34)) → position law
///   and reference roll/pitch (eqs. (15)–(25); or the SAA of paper/small_angle_law.hpp) →
///   attitude law (eqs. (26)–(34) with a torque mapping; or geometric SO(3)) → mixer.
/// - Disturbance estimation (ControllerConfig::estimation, off by default; the flight preset
///   ControllerConfig::for_flight() turns it on): the translational estimate (d̂, θ̂) of
///   control/estimation/force_estimator.hpp enters the altitude and position loops as
///   ũ1 = g + a_z − d̂_z (d̂_z = 0 when θ̂ is estimated), a_h = A_h − d̂_h with the jet of d̂,
///   u1 = θ̂ m ũ1 / (cos φ cos θ) and the predicted acceleration R e_z u1 / (θ̂ m) + d̂_h; the
///   attitude-level estimate of control/estimation/angular_disturbance_observer.hpp corrects the
///   attitude law's torque τ (whichever the law): τ − I δ̂ (additive observer) or τ/κ̂ (inertia
///   scale). Both are updated after each successful step from its measured state, achieved input
///   and status (anti-windup: no update where a guard acted).
#pragma once

#include "quadctl/control/attitude/attitude_command.hpp"
#include "quadctl/control/attitude/euler_backstepping.hpp"
#include "quadctl/control/attitude/geometric_so3.hpp"
#include "quadctl/control/command_filter.hpp"
#include "quadctl/control/control_output.hpp"
#include "quadctl/control/controller_concepts.hpp"
#include "quadctl/control/controller_config.hpp"
#include "quadctl/control/estimation/angular_disturbance_observer.hpp"
#include "quadctl/control/estimation/force_estimator.hpp"
#include "quadctl/control/position/position_command.hpp"
#include "quadctl/control/position/state_transformation_law.hpp"
#include "quadctl/control/reference_attitude.hpp"
#include "quadctl/control/vehicle_state_input.hpp"
#include "quadctl/core/status.hpp"
#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/geometry/rotation.hpp"
#include "quadctl/trajectory/trajectory_sample.hpp"
#include "quadctl/vehicle/rotor_map.hpp"
#include "quadctl/vehicle/rotor_mixer.hpp"

#include <algorithm>

namespace quadctl {

/// Cascade controller for a position law (StateTransformationLaw; the paper's SmallAngleLaw), an
/// attitude law (EulerBacksteppingAttitude, the paper's; GeometricSo3Attitude) and a mixer
/// (PlusRotorMixer, the paper's "+"; LayoutRotorMixer for an X or any quadrotor layout).
/// Holds only fixed-size state (the command filter, the last Ωr and the disturbance estimates);
/// no allocation.
template <class Scalar, class PositionLaw, class AttitudeLaw = EulerBacksteppingAttitude,
          class Mixer = PlusRotorMixer<Scalar>>
class CascadeController {
  static_assert(
      is_position_law<PositionLaw, Scalar>::value,
      "PositionLaw does not fulfil the PositionLaw contract (control/controller_concepts.hpp)");
  static_assert(
      is_attitude_law<AttitudeLaw, Scalar>::value,
      "AttitudeLaw does not fulfil the AttitudeLaw contract (control/controller_concepts.hpp)");
  static_assert(is_rotor_mixer<Mixer, Scalar>::value,
                "Mixer does not fulfil the mixer contract (vehicle/rotor_mixer.hpp)");

 public:
  using Output = ControlOutput<Scalar>;
  using Config = ControllerConfig<Scalar>;
  using PositionLawType = PositionLaw;
  using AttitudeLawType = AttitudeLaw;
  using MixerType = Mixer;

  /// With a mixer built from the parameters alone (PlusRotorMixer).
  template <class M = Mixer,
            std::enable_if_t<std::is_constructible<M, const QuadrotorParameters<Scalar>&>::value,
                             int> = 0>
  CascadeController(const QuadrotorParameters<Scalar>& params,
                    const ControllerConfig<Scalar>& config) noexcept
      : CascadeController(params, config, Mixer(params)) {}

  /// With a mixer built from the parameters and a rotor layout (LayoutRotorMixer; e.g.
  /// x_layout(params) for an X frame).
  template <class M = Mixer,
            std::enable_if_t<std::is_constructible<M, const QuadrotorParameters<Scalar>&,
                                                   const RotorLayout<Scalar, 4>&>::value,
                             int> = 0>
  CascadeController(const QuadrotorParameters<Scalar>& params,
                    const ControllerConfig<Scalar>& config,
                    const RotorLayout<Scalar, 4>& layout) noexcept
      : CascadeController(params, config, Mixer(params, layout)) {}

  /// With a mixer built by the caller.
  CascadeController(const QuadrotorParameters<Scalar>& params,
                    const ControllerConfig<Scalar>& config, const Mixer& mixer) noexcept
      : params_(params),
        config_(config),
        params_check_(validate(params)),
        config_check_(validate_for(params, config)),
        mixer_(mixer),
        filter_(is_positive_finite(config.filter_natural_frequency)
                    ? config.filter_natural_frequency
                    : Scalar(1),
                is_positive_finite(config.control_period) ? config.control_period : Scalar(1)),
        attitude_constants_(params, config),
        inv_mass_(Scalar(1) / params.mass),
        tan_max_tilt_(std::tan(config.limits.max_reference_tilt)),
        max_thrust_(params.max_thrust()),
        force_estimator_(
            config.estimation, is_positive_finite(params.gravity) ? params.gravity : Scalar(1),
            is_positive_finite(config.control_period) ? config.control_period : Scalar(1),
            estimates_thrust_scale<PositionLaw>::value),
        angular_observer_(
            config.estimation, params,
            is_positive_finite(config.control_period) ? config.control_period : Scalar(1)),
        estimating_(config.estimation.enabled()) {}

  /// Result of validating the parameters, then the configuration, then the mixer. A step with
  /// an invalid one returns kInvalidConfiguration and zero rotor speeds.
  Validation validation() const noexcept {
    if (!params_check_.ok) return params_check_;
    if (!config_check_.ok) return config_check_;
    return mixer_.validation();
  }
  /// The rotor stage (vehicle/rotor_mixer.hpp).
  const Mixer& mixer() const noexcept { return mixer_; }
  const QuadrotorParameters<Scalar>& parameters() const noexcept { return params_; }
  const ControllerConfig<Scalar>& config() const noexcept { return config_; }
  /// The one cycle time of this controller [s]: step() must be called at this period
  /// (simulate() refuses to run a controller whose period differs from its own).
  Scalar control_period() const noexcept { return config_.control_period; }
  /// The position law's name (for the default Euler backstepping attitude law, as the CLI spells
  /// the controller).
  static constexpr const char* name() noexcept { return PositionLaw::kName; }
  /// The attitude law's name.
  static constexpr const char* attitude_law_name() noexcept { return AttitudeLaw::kName; }

  /// The translational disturbance estimate (d̂, θ̂) (control/estimation/force_estimator.hpp).
  const ForceEstimator<Scalar>& force_estimator() const noexcept { return force_estimator_; }
  /// The attitude-level estimate δ̂ or κ̂ (control/estimation/angular_disturbance_observer.hpp).
  const AngularDisturbanceObserver<Scalar>& angular_observer() const noexcept {
    return angular_observer_;
  }

  /// Rotor speeds measured by the ESCs [rad/s], in the mixer's layout: the next step's Ωr (the
  /// gyroscopic terms) comes from them instead of from the last command; the step after uses its
  /// predecessor's command again unless new measurements are given. Non-finite or negative
  /// speeds are ignored: the result then has kNonFiniteState (or kInvalidConfiguration for
  /// negative ones) and the last command stays in use.
  Status set_measured_rotor_speed(const Vector4<Scalar>& measured) noexcept {
    return detail::measured_residual_speed(mixer_, params_, measured, last_omega_r_);
  }

  /// Forgets the command filter, the last rotor speeds and the disturbance estimates (call before
  /// a new flight).
  void reset() noexcept {
    filter_.clear();
    last_omega_r_ = Scalar(0);
    force_estimator_.clear();
    angular_observer_.clear();
  }

  /// One control step from the vehicle state as an estimator gives it (quaternion attitude,
  /// body rate; see control/vehicle_state_input.hpp). Same contract as the Euler-form step.
  Status step(const VehicleState<Scalar>& x, const TrajectorySample<Scalar>& ref,
              Output& out) noexcept {
    return detail::step_from_vehicle_state(*this, x, ref, out);
  }

  /// One control step. Always finite output; see ControlOutput::status.
  Status step(const EulerState<Scalar>& x, const TrajectorySample<Scalar>& ref,
              Output& out) noexcept {
    const Status status = detail::guarded_step(
        params_check_.ok && config_check_.ok && mixer_ok_, x.is_finite(), ref.is_finite(), params_,
        mixer_, out, [&]() noexcept { compute(x, ref, out); },
        [this]() noexcept {
          // A non-finite intermediate must not poison the command filter for the next steps:
          // it then restarts at rest on the next valid reference.
          if (!all_finite(filter_.value(), filter_.rate(), filter_.accel())) filter_.clear();
        });
    if (!status.is_error()) last_omega_r_ = out.omega_r;
    if (estimating_) update_estimates(status, out);
    return status;
  }

 private:
  void compute(const EulerState<Scalar>& x, const TrajectorySample<Scalar>& ref,
               Output& out) noexcept {
    const BacksteppingGains<Scalar>& g = config_.gains;
    const ControllerLimits<Scalar>& lim = config_.limits;
    const EulerTrig<Scalar> trig(x.euler);
    if (!roll_pitch_in_domain(x.euler)) out.status.set(StatusFlag::kAttitudeOutOfDomain);

    // Altitude, eqs. (7)–(10): T1 v1 = −k2 e2 + x̄6' − e1 =: a_z; ũ1 = g + a_z, eq. (14).
    const Scalar e1 = x.position.z() - ref.position.z();
    const Scalar de1 = x.velocity.z() - ref.velocity.z();
    const BacksteppingTerms<Scalar> alt =
        backstepping_step(g.k1, g.k2, e1, de1, ref.acceleration.z());
    Scalar collective = params_.gravity + alt.command;
    // The translational estimate: d̂ with its jet (zero when off), θ̂ (1 when off).
    Vector3<Scalar> d_hat = Vector3<Scalar>::Zero();
    Vector3<Scalar> d_rate = Vector3<Scalar>::Zero();
    Vector3<Scalar> d_accel = Vector3<Scalar>::Zero();
    Scalar scale = Scalar(1);
    const Vector3<Scalar> position_error = x.position - ref.position;
    if (force_estimator_.enabled()) {
      d_hat = force_estimator_.acceleration();
      d_rate = force_estimator_.acceleration_rate(position_error);
      d_accel = force_estimator_.acceleration_accel(Vector3<Scalar>(x.velocity - ref.velocity));
      scale = force_estimator_.thrust_scale();
      collective -= d_hat.z();
    }
    // With u1 from eq. (11) the altitude loop is feedback-linearised: z̈ = a_z exactly, so
    // ë1 = a_z − z̈_d, and the derivatives of ũ1 follow exactly.
    // kFlatness takes ũ1's derivatives from the reference alone (z⃛_d, z⁗_d).
    ValueRateAccel<Scalar> col{collective, ref.jerk.z(), ref.snap.z()};
    if (config_.derivatives != ReferenceDerivatives::kFlatness) {
      const Vector2<Scalar> pdz = pd_equivalent_gains(g.k1, g.k2);
      const CommandDerivatives<Scalar, Scalar> dcol = pd_command_derivatives(
          pdz.x(), pdz.y(), de1, alt.command - ref.acceleration.z(), ref.jerk.z(), ref.snap.z());
      col = ValueRateAccel<Scalar>{collective, dcol.rate, dcol.accel};
    }
    if (force_estimator_.enabled()) {
      col.rate -= d_rate.z();
      col.accel -= d_accel.z();
    }
    // An altitude command that overflowed (±inf, or NaN from inf − inf) says nothing about
    // where the exact value lies (an intermediate may overflow while the result is finite):
    // the step is an error, never a floored command.
    if (!std::isfinite(collective)) out.status.set(StatusFlag::kNonFiniteCommand);
    const bool at_floor = collective < lim.min_collective_acceleration;
    if (at_floor) {
      collective = lim.min_collective_acceleration;
      col = ValueRateAccel<Scalar>{collective, Scalar(0), Scalar(0)};
      out.status.set(StatusFlag::kCollectiveAccelerationFloor);
    }

    // Collective thrust, eq. (11) (or SAA), with the guard on cos φ cos θ.
    Scalar tilt_cosine = trig.cr * trig.cp;
    if (PositionLaw::kCompensatesTilt && !(tilt_cosine >= lim.min_tilt_cosine)) {
      tilt_cosine = lim.min_tilt_cosine;
      out.status.set(StatusFlag::kTiltCompensationLimited);
    }
    // The thrust scale θ̂ multiplies the mass (exactly 1 when not estimated).
    const Scalar thrust_mass =
        force_estimator_.estimates_thrust_scale() ? params_.mass * scale : params_.mass;
    Scalar u1 = PositionLaw::thrust(thrust_mass, collective, tilt_cosine);
    // The tilt compensation never asks for more than the rotors give: beyond that it would only
    // take the rotors' room for the roll/pitch torque that levels the vehicle.
    if (PositionLaw::kCompensatesTilt && u1 > max_thrust_) {
      const Scalar uncompensated = thrust_mass * collective;
      u1 = std::max(uncompensated, max_thrust_);
      out.status.set(StatusFlag::kTiltCompensationLimited);
    }

    // Yaw first: its commanded acceleration is the model-predicted ψ̈ for the transformation.
    const BacksteppingTerms<Scalar> yaw = yaw_backstepping(
        g, x.euler.z(), x.euler_rate.z(), ref.yaw, ref.yaw_rate, ref.yaw_acceleration);
    const ValueRateAccel<Scalar> yaw_jet{x.euler.z(), x.euler_rate.z(), yaw.command};

    // Position, eqs. (19)–(22): commanded horizontal acceleration T2 u_p with its derivatives;
    // for kAnalytic through the model-predicted acceleration R e_z u1/m (eq. (15)).
    HorizontalLoopInput<Scalar> loop;
    loop.error = x.position.template head<2>() - ref.position.template head<2>();
    loop.error_rate = x.velocity.template head<2>() - ref.velocity.template head<2>();
    loop.reference_accel = ref.acceleration.template head<2>();
    loop.reference_jerk = ref.jerk.template head<2>();
    loop.reference_snap = ref.snap.template head<2>();
    const Vector3<Scalar> thrust_dir = thrust_direction(trig);
    loop.predicted_accel = thrust_dir.template head<2>() * (u1 * inv_mass_);
    if (force_estimator_.enabled()) {
      // The model completed by the estimate: R e_z u1 / (θ̂ m) + d̂.
      loop.predicted_accel =
          thrust_dir.template head<2>() * (u1 * inv_mass_ / scale) + d_hat.template head<2>();
    }
    HorizontalCommand<Scalar> pos = PositionLaw::horizontal_command(config_, loop);
    if (force_estimator_.enabled()) {
      // The estimate enters the feed-forward: A_h − d̂_h, with the jet of d̂.
      pos.terms.command -= d_hat.template head<2>();
      pos.accel.value -= d_hat.template head<2>();
      pos.accel.rate -= d_rate.template head<2>();
      pos.accel.accel -= d_accel.template head<2>();
    }
    ValueRateAccel<Vector2<Scalar>> a_jet = pos.accel;
    if (at_floor) {
      // At the ũ1 floor the reference angles are a guarded fallback, as under the tilt limit:
      // their derivatives would divide by the floor (which may be tiny, and overflow) and are not
      // fed forward.
      a_jet.rate.setZero();
      a_jet.accel.setZero();
    }

    // Reference roll and pitch, eq. (25) (or SAA), then their derivatives per the option.
    // sin ψ, cos ψ of the state's yaw are those of trig; tan(max tilt) is per configuration.
    const ReferenceAttitude<Scalar> ra =
        PositionLaw::reference(a_jet, col, yaw_jet, trig.sy, trig.cy, params_.gravity,
                               lim.max_reference_tilt, tan_max_tilt_);
    out.status.merge(ra.status);
    AttitudeReference<Scalar> att_ref{
        Vector3<Scalar>(ra.angle.x(), ra.angle.y(), ref.yaw),
        Vector3<Scalar>(ra.rate.x(), ra.rate.y(), ref.yaw_rate),
        Vector3<Scalar>(ra.accel.x(), ra.accel.y(), ref.yaw_acceleration)};
    switch (config_.derivatives) {
      case ReferenceDerivatives::kAnalytic:
      case ReferenceDerivatives::kFlatness:
        break;
      case ReferenceDerivatives::kCommandFilter:
        filter_.update(ra.angle);
        att_ref.euler.template head<2>() = filter_.value();
        att_ref.euler_rate.template head<2>() = filter_.rate();
        att_ref.euler_accel.template head<2>() = filter_.accel();
        break;
      case ReferenceDerivatives::kNone:
        att_ref.euler_rate.template head<2>().setZero();
        att_ref.euler_accel.template head<2>().setZero();
        break;
    }

    // The attitude law: eqs. (26)–(34) and a torque mapping, or geometric SO(3).
    AttitudeCommand<Scalar> att = AttitudeLaw::torque(config_, attitude_constants_, params_, x,
                                                      trig, att_ref, yaw, last_omega_r_);
    Vector3<Scalar> body_rate = Vector3<Scalar>::Zero();
    if (angular_observer_.enabled()) {
      att.torque = angular_observer_.corrected(att.torque);
      body_rate = body_rate_matrix(trig) * x.euler_rate;
    }

    out.requested_input = Vector4<Scalar>(u1, att.torque.x(), att.torque.y(), att.torque.z());
    const RotorCommand<Scalar> rotors = mixer_.mix(params_, out.requested_input);
    out.status.merge(rotors.status);
    out.achieved_input = rotors.achieved.u;
    out.rotor_speed = rotors.speed;
    out.omega_r = rotors.achieved.omega_r;
    out.reference_euler = att_ref.euler;
    out.reference_euler_rate = att_ref.euler_rate;
    out.reference_euler_accel = att_ref.euler_accel;
    out.errors.altitude = alt.outer_error;
    out.errors.altitude_rate = alt.inner_error;
    out.errors.position = pos.terms.outer_error;
    out.errors.velocity = pos.terms.inner_error;
    out.errors.attitude = att.attitude_error;
    out.errors.attitude_rate = att.rate_error;
    out.commanded_accel = Vector3<Scalar>(ra.horizontal_accel.x(), ra.horizontal_accel.y(),
                                          collective - params_.gravity);
    out.collective_accel = collective;
    if (estimating_) {
      // What update_estimates() needs once the step is known to be valid.
      force_sample_.error = position_error;
      force_sample_.velocity = x.velocity;
      force_sample_.thrust_direction = thrust_dir;
      force_sample_.thrust_accel = out.achieved_input(0) * inv_mass_;
      angular_sample_.body_rate = body_rate;
      angular_sample_.torque = out.achieved_input.template tail<3>();
      angular_sample_.omega_r = out.omega_r;
      if (angular_observer_.mode() == TorqueEstimation::kInertiaScale) {
        // The instrument of the inertia-scale estimate: the reference's body angular
        // acceleration, W(Θ_d) Θ̈_d + Ẇ(Θ_d, Θ̇_d) Θ̇_d (noise-free under kFlatness).
        const EulerTrig<Scalar> trig_d(att_ref.euler);
        angular_sample_.reference_accel =
            body_rate_matrix(trig_d) * att_ref.euler_accel +
            body_rate_matrix_derivative(trig_d, att_ref.euler_rate) * att_ref.euler_rate;
      }
    }
  }

  // After a step: a successful one updates the estimates from its sample (no update where a
  // guard acted: anti-windup); one that reported an error updates nothing and breaks the
  // observers' chain of samples (they must not difference across it).
  void update_estimates(Status status, const Output& out) noexcept {
    if (status.is_error()) {
      force_estimator_.interrupt();
      angular_observer_.interrupt();
      return;
    }
    const bool guarded = out.status.guard_acted();
    force_sample_.guarded = guarded;
    angular_sample_.guarded = guarded;
    force_estimator_.update(force_sample_);
    angular_observer_.update(angular_sample_);
  }

  QuadrotorParameters<Scalar> params_;
  ControllerConfig<Scalar> config_;
  Validation params_check_;
  Validation config_check_;
  Mixer mixer_;
  bool mixer_ok_ = mixer_.validation().ok;
  CommandFilter<Scalar, 2> filter_;
  // Per-configuration constants hoisted out of the per-step path (no division, no tan).
  typename AttitudeLaw::template Constants<Scalar> attitude_constants_;
  Scalar inv_mass_;      ///< 1/m [1/kg]
  Scalar tan_max_tilt_;  ///< tan(limits.max_reference_tilt)
  Scalar max_thrust_;    ///< 4 b Ω_max² [N]
  Scalar last_omega_r_ = Scalar(0);
  ForceEstimator<Scalar> force_estimator_;
  AngularDisturbanceObserver<Scalar> angular_observer_;
  bool estimating_;  ///< config.estimation.enabled()
  ForceSample<Scalar> force_sample_;
  AngularSample<Scalar> angular_sample_;
};

/// The paper's controller: backstepping with the exact state transformation, Euler backstepping
/// attitude; the "+" rotor map unless another mixer is given (for an X frame:
/// `StateTransformationController<double, LayoutRotorMixer<double>>`, constructed with
/// `(params, config, x_layout(params))`).
template <class Scalar, class Mixer = PlusRotorMixer<Scalar>>
using StateTransformationController =
    CascadeController<Scalar, StateTransformationLaw, EulerBacksteppingAttitude, Mixer>;
/// The state transformation's position law with the geometric SO(3) attitude law.
template <class Scalar, class Mixer = PlusRotorMixer<Scalar>>
using StateTransformationSo3Controller =
    CascadeController<Scalar, StateTransformationLaw, GeometricSo3Attitude, Mixer>;

using StateTransformationControllerd = StateTransformationController<double>;
using StateTransformationControllerf = StateTransformationController<float>;
using StateTransformationSo3Controllerd = StateTransformationSo3Controller<double>;
using StateTransformationSo3Controllerf = StateTransformationSo3Controller<float>;

}  // namespace quadctl
