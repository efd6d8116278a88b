/// @file
/// Physical parameters of the quadrotor (paper Table I plus the values it omits).
///
/// Frame and convention block
/// - SI units: m, s, kg, N, N·m, rad, rad/s.
/// - World frame E: z up; gravity is -g along z.
/// - Rotor layout ("+" configuration, derived from the paper's input equations):
///   rotor 1 at +y, rotor 2 at -x, rotor 3 at -y, rotor 4 at +x, each at distance l.
///   Rotors 1 and 3 spin clockwise seen from above (about -z), rotors 2 and 4
///   counter-clockwise (about +z); see vehicle/rotor_map.hpp.
#pragma once

#include "quadctl/core/math.hpp"
#include "quadctl/core/validation.hpp"

namespace quadctl {

/// Physical parameters of a quadrotor.
/// Invariants (checked by validate()): every factor and inertia positive and finite,
/// 0 <= min_rotor_speed < max_rotor_speed, hover reachable within the rotor limits.
template <class Scalar>
struct QuadrotorParameters {
  /// Mass [kg]. Table I.
  Scalar mass = Scalar(1.0);
  /// Gravitational acceleration [m/s^2]. Table I.
  Scalar gravity = Scalar(9.806);
  /// Body inertia about x [kg m^2]. Table I.
  Scalar inertia_xx = Scalar(2.3e-3);
  /// Body inertia about y [kg m^2]. Table I.
  Scalar inertia_yy = Scalar(2.3e-3);
  /// Body inertia about z [kg m^2]. Table I.
  Scalar inertia_zz = Scalar(5.09e-3);
  /// Rotor (propeller + motor bell) inertia about its spin axis [kg m^2]. Table I.
  Scalar rotor_inertia = Scalar(6.5e-5);
  /// Arm length, centre to rotor axis [m]. Not in Table I: 0.23 m is a typical
  /// 450-size frame carrying a 1 kg vehicle.
  Scalar arm_length = Scalar(0.23);
  /// Thrust factor b, thrust = b Ω^2 [N s^2]. Not in Table I: 3e-5 gives a hover
  /// speed of about 286 rad/s (2730 rpm) for 1 kg, typical of 10-inch propellers.
  Scalar thrust_factor = Scalar(3.0e-5);
  /// Drag (yaw-torque) factor d, torque = d Ω^2 [N m s^2]. Not in Table I: d/b = 0.025 m
  /// is the usual ratio for such propellers.
  Scalar drag_factor = Scalar(7.5e-7);
  /// Lowest rotor speed the ESC holds when armed [rad/s]. Not in Table I: 50 rad/s idle.
  Scalar min_rotor_speed = Scalar(50);
  /// Highest rotor speed [rad/s]. Not in Table I: 500 rad/s gives a thrust-to-weight ratio of
  /// about 3.1, ample for both circle scenarios without saturation.
  Scalar max_rotor_speed = Scalar(500);

  /// Diagonal body inertia matrix [kg m^2].
  Matrix3<Scalar> inertia() const noexcept {
    return Vector3<Scalar>(inertia_xx, inertia_yy, inertia_zz).asDiagonal();
  }
  /// Rotor speed at hover, all four equal [rad/s].
  Scalar hover_rotor_speed() const noexcept {
    return std::sqrt(mass * gravity / (Scalar(4) * thrust_factor));
  }
  /// Largest collective thrust the rotors can give [N].
  Scalar max_thrust() const noexcept {
    return Scalar(4) * thrust_factor * max_rotor_speed * max_rotor_speed;
  }
  /// Smallest collective thrust the rotors give while armed [N].
  Scalar min_thrust() const noexcept {
    return Scalar(4) * thrust_factor * min_rotor_speed * min_rotor_speed;
  }
};

using QuadrotorParametersd = QuadrotorParameters<double>;
using QuadrotorParametersf = QuadrotorParameters<float>;

/// Checks every field; reports the first one that is wrong.
template <class Scalar>
Validation validate(const QuadrotorParameters<Scalar>& p) noexcept {
  // The models and controllers divide by m, g and each I_ii: each must be positive, finite and
  // have a finite reciprocal, and the inertia couplings (I_yy − I_zz)/I_xx, ... must be finite.
  const auto divisor = [](Scalar v) { return is_positive_finite(v) && is_finite(Scalar(1) / v); };
  if (!divisor(p.mass))
    return Validation::fail("mass", "must be positive, finite, with a finite reciprocal");
  if (!divisor(p.gravity))
    return Validation::fail("gravity", "must be positive, finite, with a finite reciprocal");
  if (!divisor(p.inertia_xx))
    return Validation::fail("inertia_xx", "must be positive, finite, with a finite reciprocal");
  if (!divisor(p.inertia_yy))
    return Validation::fail("inertia_yy", "must be positive, finite, with a finite reciprocal");
  if (!divisor(p.inertia_zz))
    return Validation::fail("inertia_zz", "must be positive, finite, with a finite reciprocal");
  if (!is_finite((p.inertia_yy - p.inertia_zz) / p.inertia_xx) ||
      !is_finite((p.inertia_zz - p.inertia_xx) / p.inertia_yy) ||
      !is_finite((p.inertia_xx - p.inertia_yy) / p.inertia_zz))
    return Validation::fail("inertia_zz", "inertia ratios (I_yy - I_zz)/I_xx, ... overflow");
  if (!is_finite(p.rotor_inertia) || p.rotor_inertia < Scalar(0))
    return Validation::fail("rotor_inertia", "must be finite and non-negative");
  if (!is_positive_finite(p.arm_length))
    return Validation::fail("arm_length", "must be positive and finite");
  if (!is_positive_finite(p.thrust_factor))
    return Validation::fail("thrust_factor", "must be positive and finite");
  if (!is_positive_finite(p.drag_factor))
    return Validation::fail("drag_factor", "must be positive and finite");
  if (!is_finite(p.min_rotor_speed) || p.min_rotor_speed < Scalar(0))
    return Validation::fail("min_rotor_speed", "must be finite and non-negative");
  if (!is_positive_finite(p.max_rotor_speed))
    return Validation::fail("max_rotor_speed", "must be positive and finite");
  if (!(p.min_rotor_speed < p.max_rotor_speed))
    return Validation::fail("max_rotor_speed", "must exceed min_rotor_speed");
  // The rotor map divides by 4 b, 2 l b and 4 d and works up to b, l b and d times
  // max_rotor_speed^2: these must neither be subnormal (their reciprocals overflow) nor
  // overflow (e.g. a denormal arm length, or 1e20 rad/s in float), or the output is not finite.
  const Scalar normal = std::numeric_limits<Scalar>::min();
  if (!(p.thrust_factor >= normal))
    return Validation::fail("thrust_factor", "must not be subnormal");
  if (!(p.drag_factor >= normal)) return Validation::fail("drag_factor", "must not be subnormal");
  const Scalar lb = p.arm_length * p.thrust_factor;
  if (!(lb >= normal))
    return Validation::fail("arm_length", "arm_length * thrust_factor must not be subnormal");
  // The rotor map works in squared speeds: Ω_max² and Ω_min² must be normal numbers (a
  // subnormal square has too few digits to give back a speed within its limit), and the sum of
  // four squared speeds, which the forward map forms before multiplying by b, must be finite.
  const Scalar hi = p.max_rotor_speed * p.max_rotor_speed;
  if (!(hi >= normal) || !is_finite(Scalar(4) * hi))
    return Validation::fail("max_rotor_speed",
                            "max_rotor_speed^2 must be a normal number and 4 max_rotor_speed^2 "
                            "finite");
  const Scalar lo = p.min_rotor_speed * p.min_rotor_speed;
  if (p.min_rotor_speed > Scalar(0) && !(lo >= normal))
    return Validation::fail("min_rotor_speed", "min_rotor_speed^2 must be 0 or a normal number");
  if (!is_finite(Scalar(4) * p.thrust_factor * hi) || !is_finite(Scalar(2) * lb * hi) ||
      !is_finite(Scalar(4) * p.drag_factor * hi))
    return Validation::fail("max_rotor_speed",
                            "rotor-map range overflows (b, l b or d times max_rotor_speed^2)");
  // Torque authority: a speed range at the level of rounding, or a roll/pitch torque range
  // l b (Ω_max² − Ω_min²) that underflows, leaves nothing to control with.
  const Scalar span =
      (p.max_rotor_speed - p.min_rotor_speed) * (p.max_rotor_speed + p.min_rotor_speed);
  if (!(span >= Scalar(1e-3) * hi))
    return Validation::fail("min_rotor_speed",
                            "rotor speed range must span at least 0.1 % of max_rotor_speed^2");
  if (!(lb * span >= normal) || !(Scalar(4) * p.thrust_factor * hi >= normal))
    return Validation::fail("max_rotor_speed",
                            "torque and thrust ranges (l b and 4 b times the squared speed "
                            "range) must be normal numbers");
  const Scalar hover_thrust = p.mass * p.gravity;
  if (!(p.max_thrust() > hover_thrust))
    return Validation::fail("max_rotor_speed",
                            "rotors cannot lift the vehicle (max thrust <= m g)");
  if (!(p.min_thrust() < hover_thrust))
    return Validation::fail("min_rotor_speed",
                            "idle thrust exceeds the weight (min thrust >= m g)");
  return Validation::pass();
}

}  // namespace quadctl
