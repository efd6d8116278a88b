/// @file
/// Normalised motor commands in [0, 1] for an ESC: the rotors' thrust through a thrust curve that
/// blends a linear and a quadratic model (PX4's THR_MDL_FAC), with battery-voltage compensation.
///
/// Frame and convention block
/// - A rotor's thrust is T_i = b Ω_i² [N] (vehicle/parameters.hpp). Its largest thrust at the
///   reference voltage V_ref is T_max,ref [N] (the command 1 at a full battery).
/// - Thrust curve: the normalised thrust t = T / T_max(V) ∈ [0, 1] that a command u ∈ [0, 1]
///   gives is t = (1 − k) u + k u², k ∈ [0, 1] the thrust-model factor (k = 0: thrust linear in
///   the command; k = 1: quadratic, i.e. speed linear in the command). Its inverse, for k > 0:
///   u = (−(1 − k) + √((1 − k)² + 4 k t)) / (2 k), written as u = 2 t / ((1 − k) + √((1 − k)² +
///   4 k t)) so that it is exact at k → 0 and has no cancellation.
/// - Battery: the rotor speed a command gives scales with the voltage, so the largest thrust
///   scales with its square, T_max(V) = T_max,ref (V / V_ref)². Compensation divides the demand by
///   it: a half-charged battery asks a larger command for the same thrust. V_ref = 0 turns the
///   compensation off (T_max(V) = T_max,ref).
/// - A demand beyond the range is clamped to [0, 1] and reported (MotorCommands::clamped).
#pragma once

#include "quadctl/core/math.hpp"
#include "quadctl/core/validation.hpp"
#include "quadctl/vehicle/parameters.hpp"

#include <algorithm>
#include <cmath>

namespace quadctl {

/// The ESC's thrust curve and battery compensation.
template <class Scalar>
struct ThrustCurve {
  /// k ∈ [0, 1]: t = (1 − k) u + k u² (PX4: THR_MDL_FAC). Default 1: thrust quadratic in the
  /// command, as for the speed-controlled rotors of the model (T = b Ω², Ω linear in u).
  Scalar thrust_model_factor = Scalar(1);
  /// T_max,ref: one rotor's thrust at command 1 and the reference voltage [N].
  Scalar max_rotor_thrust = Scalar(0);
  /// V_ref [V] (> 0), or 0: no battery compensation.
  Scalar reference_voltage = Scalar(0);

  /// The curve whose command 1 is the parameters' largest rotor speed, b Ω_max² (k = 1: u =
  /// Ω/Ω_max).
  static ThrustCurve for_parameters(const QuadrotorParameters<Scalar>& p) noexcept {
    ThrustCurve c;
    c.max_rotor_thrust = p.thrust_factor * p.max_rotor_speed * p.max_rotor_speed;
    return c;
  }
};

using ThrustCurved = ThrustCurve<double>;
using ThrustCurvef = ThrustCurve<float>;

/// Checks the curve; names the first wrong field.
template <class Scalar>
Validation validate(const ThrustCurve<Scalar>& c) noexcept {
  const Scalar k = c.thrust_model_factor;
  if (!is_finite(k) || k < Scalar(0) || k > Scalar(1))
    return Validation::fail("thrust_model_factor", "must lie in [0, 1]");
  if (!is_positive_finite(c.max_rotor_thrust) || !is_finite(Scalar(1) / c.max_rotor_thrust))
    return Validation::fail("max_rotor_thrust", "must be positive, finite, with a finite inverse");
  if (!is_finite(c.reference_voltage) || c.reference_voltage < Scalar(0))
    return Validation::fail("reference_voltage", "must be 0 (no compensation) or positive");
  return Validation::pass();
}

/// Normalised commands of N rotors.
template <class Scalar, int N>
struct MotorCommands {
  Eigen::Matrix<Scalar, N, 1> command = Eigen::Matrix<Scalar, N, 1>::Zero();  ///< u_i ∈ [0, 1]
  /// True when some demand lay outside [0, 1] (or was not finite) and was clamped: the rotors then
  /// do not give the thrust asked for.
  bool clamped = false;
};

/// u ∈ [0, 1] for the normalised thrust t ∈ [0, 1] (the inverse of the curve; see the file
/// comment).
template <class Scalar>
Scalar command_for_normalised_thrust(Scalar k, Scalar t) noexcept {
  if (!(t > Scalar(0))) return Scalar(0);  // t = 0 with k = 1 would be 0/0
  const Scalar a = Scalar(1) - k;
  return (Scalar(2) * t) / (a + std::sqrt(a * a + Scalar(4) * k * t));
}

/// The normalised commands that give the rotor thrusts `thrust` [N] at battery voltage `voltage`
/// [V] (ignored when the curve's reference voltage is 0). A voltage that is not positive and
/// finite, with compensation on, gives the uncompensated commands with `clamped` set (the
/// demand cannot be trusted). Requires validate(curve).
template <class Scalar, int N>
MotorCommands<Scalar, N> normalised_motor_commands(const ThrustCurve<Scalar>& curve,
                                                   const Eigen::Matrix<Scalar, N, 1>& thrust,
                                                   Scalar voltage) noexcept {
  MotorCommands<Scalar, N> out;
  Scalar max_thrust = curve.max_rotor_thrust;
  if (curve.reference_voltage > Scalar(0)) {
    if (is_positive_finite(voltage)) {
      const Scalar ratio = voltage / curve.reference_voltage;
      max_thrust = max_thrust * (ratio * ratio);
    } else {
      out.clamped = true;
    }
  }
  const Scalar inv_max = Scalar(1) / max_thrust;
  for (int i = 0; i < N; ++i) {
    Scalar t = thrust(i) * inv_max;
    if (!(t >= Scalar(0) && t <= Scalar(1))) {  // also NaN, and a max_thrust that underflowed
      out.clamped = true;
      t = t > Scalar(1) ? Scalar(1) : Scalar(0);
    }
    out.command(i) =
        std::min(Scalar(1), command_for_normalised_thrust(curve.thrust_model_factor, t));
  }
  return out;
}

/// The normalised commands for rotor speeds Ω_i [rad/s] (T_i = b Ω_i²).
template <class Scalar, int N>
MotorCommands<Scalar, N> normalised_motor_commands_for_speeds(
    const ThrustCurve<Scalar>& curve, const QuadrotorParameters<Scalar>& p,
    const Eigen::Matrix<Scalar, N, 1>& rotor_speed, Scalar voltage) noexcept {
  const Eigen::Matrix<Scalar, N, 1> thrust =
      p.thrust_factor * rotor_speed.array().square().matrix();
  return normalised_motor_commands<Scalar, N>(curve, thrust, voltage);
}

}  // namespace quadctl
