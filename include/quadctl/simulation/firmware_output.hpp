/// @file
/// What flight firmware does with a controller's output, so that every output mode can be flown
/// in simulation: the rotor speeds as they are; the wrench u1..u4 through the firmware's own
/// mixer; the collective thrust and body-rate setpoint through a rate loop and that mixer; the
/// attitude quaternion and thrust through an attitude loop, the rate loop and the mixer; the
/// normalised motor commands through the ESCs' thrust curve.
///
/// Frame and convention block
/// - Body frame FLU, body rates ω [rad/s], thrust [N] along body +z, torques [N m]; rotor speeds
///   in the layout's numbering (vehicle/rotor_layout.hpp).
/// - The firmware's mixer is `RotorAllocator<Scalar, 4>` of the vehicle's layout (PX4's sequential
///   desaturation solved exactly, vehicle/rotor_allocation.hpp): a different implementation from
///   the controller's own mixer, as a firmware's is.
/// - Rate loop (OutputMode::kBodyRates, kAttitude), run at the controller's period on the
///   measured state: τ = J K_ω (ω_sp − ω) + ω × J ω, proportional with the gyroscopic term (K_ω
///   [1/s] per axis, J = diag(I_xx, I_yy, I_zz)). The rate setpoint of kBodyRates: for a cascade
///   with the Euler backstepping attitude law its own virtual Euler-rate controls
///   (control/output/setpoints.hpp, rate_setpoint_from_euler_backstepping); for any other
///   controller ω_sp = Rᵀ R_d Ω_d − K e_R (rate_setpoint_from_reference_attitude) with
///   K = attitude_kw / 2 per axis for the geometric controller (the real part of its attitude
///   poles, s² + k_Ω/J s + k_R/J: 12/s by default) and K = (k7, k9, k11) for the cascades.
/// - Attitude loop (OutputMode::kAttitude), on the attitude setpoint alone (attitude_setpoint():
///   R_d as a quaternion, u1, Ω_d): ω_sp = Rᵀ R_d Ω_d − K e_R, e_R = ½ vee(R_dᵀ R − Rᵀ R_d), R_d
///   from the quaternion, K as above (also for the Euler backstepping cascades); then the rate
///   loop.
/// - ESCs (OutputMode::kNormalisedMotors): the controller's rotor speeds become commands u_i ∈
///   [0, 1] through the thrust curve and the battery compensation (vehicle/thrust_curve.hpp); the
///   ESCs turn a command back into thrust with the same curve at the battery's voltage,
///   T_i = ((1 − k) u_i + k u_i²) T_max(V), Ω_i = √(T_i / b). A clamped command (a battery too
///   low for the thrust) is reported as kThrustSaturated.
/// - The output after the stage: requested_input is the wrench the firmware's mixer was given,
///   achieved_input, rotor_speed and omega_r what the rotors give; the mixer's saturation flags
///   are merged into the status. The other fields (reference attitude, errors) are the
///   controller's.
#pragma once

#include "quadctl/control/attitude/euler_backstepping.hpp"
#include "quadctl/control/control_output.hpp"
#include "quadctl/control/controller_config.hpp"
#include "quadctl/control/geometric_controller.hpp"
#include "quadctl/control/output/setpoints.hpp"
#include "quadctl/control/vehicle_state_input.hpp"
#include "quadctl/core/math.hpp"
#include "quadctl/core/status.hpp"
#include "quadctl/core/validation.hpp"
#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/geometry/rotation.hpp"
#include "quadctl/geometry/vehicle_state.hpp"
#include "quadctl/trajectory/trajectory_sample.hpp"
#include "quadctl/vehicle/parameters.hpp"
#include "quadctl/vehicle/rotor_allocation.hpp"
#include "quadctl/vehicle/rotor_layout.hpp"
#include "quadctl/vehicle/thrust_curve.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

namespace quadctl {

/// The output a firmware takes from the controller.
enum class OutputMode {
  kRotorSpeeds,       ///< the controller's rotor speeds, as they are
  kWrench,            ///< (u1..u4) = requested_input, mixed by the firmware
  kBodyRates,         ///< collective thrust and body-rate setpoint, closed by a rate loop
  kAttitude,          ///< attitude quaternion and thrust, closed by an attitude loop
  kNormalisedMotors,  ///< the rotor speeds as ESC commands in [0, 1] (thrust curve, battery)
};

constexpr const char* to_string(OutputMode m) noexcept {
  switch (m) {
    case OutputMode::kRotorSpeeds:
      return "rotor-speeds";
    case OutputMode::kWrench:
      return "wrench";
    case OutputMode::kBodyRates:
      return "rates";
    case OutputMode::kAttitude:
      return "attitude";
    case OutputMode::kNormalisedMotors:
      return "normalised-motors";
  }
  return "unknown";
}

namespace detail {

template <class C>
using attitude_law_type_t = typename C::AttitudeLawType;

/// K of the attitude-error feedback for `controller` (file comment).
template <class Scalar, class Controller>
Vector3<Scalar> firmware_attitude_gain(const Controller& controller) noexcept {
  if constexpr (is_detected<attitude_law_type_t, Controller>::value) {
    const BacksteppingGains<Scalar>& g = controller.config().gains;
    return Vector3<Scalar>(g.k7, g.k9, g.k11);
  } else {
    return Vector3<Scalar>(controller.config().gains.attitude_kw / Scalar(2));
  }
}

/// The rate setpoint of a step of `controller` (see the file comment for the choice).
template <class Controller, class Scalar>
RateSetpoint<Scalar> firmware_rate_setpoint(const Controller& controller,
                                            const EulerState<Scalar>& x,
                                            const ControlOutput<Scalar>& out) noexcept {
  if constexpr (is_detected<attitude_law_type_t, Controller>::value) {
    if constexpr (std::is_same<typename Controller::AttitudeLawType,
                               EulerBacksteppingAttitude>::value) {
      return rate_setpoint_from_euler_backstepping(controller.config().gains, x, out);
    }
  }
  return rate_setpoint_from_reference_attitude(firmware_attitude_gain<Scalar>(controller), x, out);
}

}  // namespace detail

/// A controller followed by the firmware of `mode` (file comment); itself a Controller
/// (is_controller), so that simulate() flies it. No allocation; step() is noexcept.
template <class Controller>
class FirmwareOutputStage {
 public:
  using Scalar = std::decay_t<decltype(std::declval<const Controller&>().control_period())>;
  using Output = ControlOutput<Scalar>;
  using Config = typename Controller::Config;

  /// @param controller the controller (copied).
  /// @param params the vehicle as the firmware knows it (J of the rate loop, b of the ESCs, m g
  ///        of the mixer's fallback).
  /// @param layout the vehicle's rotors (the firmware's mixer).
  /// @param mode what the firmware takes.
  /// @param rate_gain K_ω of the rate loop per body axis [1/s] (kBodyRates, kAttitude; positive).
  /// The ESCs' thrust curve is ThrustCurve::for_parameters(params), no battery compensation.
  FirmwareOutputStage(const Controller& controller, const QuadrotorParameters<Scalar>& params,
                      const RotorLayout<Scalar, 4>& layout, OutputMode mode,
                      const Vector3<Scalar>& rate_gain) noexcept
      : FirmwareOutputStage(controller, params, layout, mode, rate_gain,
                            ThrustCurve<Scalar>::for_parameters(params), Scalar(0)) {}

  /// As above, with the ESCs' thrust curve and the battery voltage [V] (kNormalisedMotors; the
  /// voltage is not used when the curve's reference voltage is 0).
  FirmwareOutputStage(const Controller& controller, const QuadrotorParameters<Scalar>& params,
                      const RotorLayout<Scalar, 4>& layout, OutputMode mode,
                      const Vector3<Scalar>& rate_gain, const ThrustCurve<Scalar>& curve,
                      Scalar battery_voltage) noexcept
      : controller_(controller),
        mixer_(layout, params.mass * params.gravity),
        inertia_(params.inertia_xx, params.inertia_yy, params.inertia_zz),
        rate_gain_(rate_gain),
        thrust_factor_(params.thrust_factor),
        curve_(curve),
        battery_voltage_(battery_voltage),
        mode_(mode),
        firmware_check_(check_firmware()) {}

  /// The controller's validation, then the firmware's (mode, rate gain, thrust curve, battery,
  /// mixer; checked once, at construction).
  Validation validation() const noexcept {
    const Validation c = controller_.validation();
    return c.ok ? firmware_check_ : c;
  }
  Scalar control_period() const noexcept { return controller_.control_period(); }
  static constexpr const char* name() noexcept { return Controller::name(); }
  void reset() noexcept { controller_.reset(); }
  OutputMode mode() const noexcept { return mode_; }
  const Controller& controller() const noexcept { return controller_; }

  Status step(const VehicleState<Scalar>& x, const TrajectorySample<Scalar>& ref,
              Output& out) noexcept {
    return detail::step_from_vehicle_state(*this, x, ref, out);
  }

  /// The controller's step, then the firmware of the mode. An error step of the controller (its
  /// documented fallback) is passed through as it is; an invalid firmware configuration gives
  /// kInvalidConfiguration with motors off.
  Status step(const EulerState<Scalar>& x, const TrajectorySample<Scalar>& ref,
              Output& out) noexcept {
    controller_.step(x, ref, out);
    if (mode_ == OutputMode::kRotorSpeeds || out.status.is_error()) return out.status;
    if (!firmware_check_.ok) {
      out = Output{};
      out.status.set(StatusFlag::kInvalidConfiguration);
      return out.status;
    }
    if (mode_ == OutputMode::kNormalisedMotors) {
      escs(out);
      return out.status;
    }
    Vector4<Scalar> wrench = out.requested_input;
    if (mode_ == OutputMode::kBodyRates || mode_ == OutputMode::kAttitude) {
      const RateSetpoint<Scalar> sp = mode_ == OutputMode::kBodyRates
                                          ? detail::firmware_rate_setpoint(controller_, x, out)
                                          : attitude_loop(x, out);
      const Vector3<Scalar> omega = body_rate_matrix(EulerTrig<Scalar>(x.euler)) * x.euler_rate;
      const Vector3<Scalar> torque =
          inertia_.cwiseProduct(rate_gain_.cwiseProduct(sp.body_rate - omega)) +
          omega.cross(Vector3<Scalar>(inertia_.cwiseProduct(omega)));
      wrench = Vector4<Scalar>(sp.thrust, torque.x(), torque.y(), torque.z());
    }
    const RotorAllocation<Scalar, 4> rotors = mixer_.allocate(wrench);
    out.requested_input = wrench;
    out.rotor_speed = rotors.speed;
    out.achieved_input = rotors.achieved.u;
    out.omega_r = rotors.achieved.omega_r;
    out.status.merge(rotors.status);
    return out.status;
  }

 private:
  // The firmware's own configuration (validation()).
  Validation check_firmware() const noexcept {
    if (mode_ != OutputMode::kRotorSpeeds && mode_ != OutputMode::kWrench &&
        mode_ != OutputMode::kBodyRates && mode_ != OutputMode::kAttitude &&
        mode_ != OutputMode::kNormalisedMotors)
      return Validation::fail("output_mode", "is not an OutputMode");
    const bool rate_loop = mode_ == OutputMode::kBodyRates || mode_ == OutputMode::kAttitude;
    if (rate_loop && !(is_positive_finite(rate_gain_.x()) && is_positive_finite(rate_gain_.y()) &&
                       is_positive_finite(rate_gain_.z())))
      return Validation::fail("rate_gain", "must be positive and finite on every axis");
    if (mode_ == OutputMode::kNormalisedMotors) {
      const Validation curve = validate(curve_);
      if (!curve.ok) return curve;
      if (curve_.reference_voltage > Scalar(0) && !is_positive_finite(battery_voltage_))
        return Validation::fail("battery_voltage", "must be positive and finite");
    }
    if (mode_ != OutputMode::kRotorSpeeds) return mixer_.validation();
    return Validation::pass();
  }

  // The attitude loop on the attitude setpoint alone (file comment).
  RateSetpoint<Scalar> attitude_loop(const EulerState<Scalar>& x,
                                     const Output& out) const noexcept {
    const AttitudeSetpoint<Scalar> att = attitude_setpoint(out);
    const Matrix3<Scalar> rot = rotation_matrix(EulerTrig<Scalar>(x.euler));
    const Matrix3<Scalar> rd = att.attitude.toRotationMatrix();
    const Vector3<Scalar> e_r =
        Scalar(0.5) * vee(Matrix3<Scalar>(rd.transpose() * rot - rot.transpose() * rd));
    RateSetpoint<Scalar> sp;
    sp.thrust = att.thrust;
    sp.body_rate = rot.transpose() * (rd * att.body_rate) -
                   detail::firmware_attitude_gain<Scalar>(controller_).cwiseProduct(e_r);
    return sp;
  }

  // The ESC commands of the rotor speeds, and the speeds the ESCs make of them (file comment).
  void escs(Output& out) const noexcept {
    const Vector4<Scalar> thrust = thrust_factor_ * out.rotor_speed.array().square().matrix();
    const MotorCommands<Scalar, 4> esc =
        normalised_motor_commands<Scalar, 4>(curve_, thrust, battery_voltage_);
    Scalar max_thrust = curve_.max_rotor_thrust;
    if (curve_.reference_voltage > Scalar(0)) {
      const Scalar ratio = battery_voltage_ / curve_.reference_voltage;
      max_thrust = max_thrust * (ratio * ratio);
    }
    const Scalar k = curve_.thrust_model_factor;
    for (int i = 0; i < 4; ++i) {
      const Scalar u = esc.command(i);
      const Scalar given = ((Scalar(1) - k) * u + k * u * u) * max_thrust;
      out.rotor_speed(i) = std::sqrt(std::max(given, Scalar(0)) / thrust_factor_);
    }
    const PlantInput<Scalar> given = mixer_.input(out.rotor_speed);
    out.achieved_input = given.u;
    out.omega_r = given.omega_r;
    if (esc.clamped) out.status.set(StatusFlag::kThrustSaturated);
  }

  Controller controller_;
  RotorAllocator<Scalar, 4> mixer_;
  Vector3<Scalar> inertia_;
  Vector3<Scalar> rate_gain_;
  Scalar thrust_factor_;  ///< b [N s²]
  ThrustCurve<Scalar> curve_;
  Scalar battery_voltage_;  ///< [V]
  OutputMode mode_;
  Validation firmware_check_;  ///< check_firmware(), once
};

}  // namespace quadctl
