/// @file
/// Rotor speeds ↔ control inputs (u1, u2, u3, u4) and the residual rotor speed Ωr.
///
/// Frame and convention block ("+" layout, derived from the paper's input equations)
/// - u2 = l b (Ω1² − Ω3²) is the torque about body +x. A thrust T at body position (x, y)
///   gives torque (y T, −x T, ·), so rotor 1 sits at +y and rotor 3 at −y.
/// - u3 = l b (Ω2² − Ω4²) is the torque about body +y, so rotor 2 sits at −x, rotor 4 at +x.
/// - u4 = d (Ω1² − Ω2² + Ω3² − Ω4²) is the torque about body +z. A rotor spinning about +z
///   (counter-clockwise seen from above) pushes the body with −d Ω², so rotors 1 and 3 spin
///   about −z (clockwise) and rotors 2 and 4 about +z.
/// - Ωr is the signed sum of the rotor speeds about body +z: Ωr = −Ω1 + Ω2 − Ω3 + Ω4
///   (docs/errata.md E3; the paper's "b(Ω1+Ω2+Ω3+Ω4)" is not a residual speed). The rotors'
///   angular momentum is J Ωr e_z.
/// - Rotor speeds are magnitudes [rad/s], within [min_rotor_speed, max_rotor_speed].
#pragma once

#include "quadctl/core/math.hpp"
#include "quadctl/core/status.hpp"
#include "quadctl/vehicle/parameters.hpp"
#include "quadctl/vehicle/plant_input.hpp"

#include <algorithm>
#include <limits>

namespace quadctl {

/// Spin direction of rotor i (0-based) about body +z: −1 for rotors 1, 3; +1 for 2, 4.
template <class Scalar>
constexpr Scalar rotor_spin_direction(int index) noexcept {
  return (index % 2 == 0) ? Scalar(-1) : Scalar(1);
}

/// Rotor speeds → (u1..u4, Ωr), exactly the paper's input equations (with docs/errata.md E3).
/// @note See the equations after Eq. (3).
template <class Scalar>
PlantInput<Scalar> rotor_speeds_to_input(const QuadrotorParameters<Scalar>& p,
                                         const Vector4<Scalar>& speed) noexcept {
  const Vector4<Scalar> sq = speed.cwiseProduct(speed);
  PlantInput<Scalar> in;
  in.u(0) = p.thrust_factor * (sq(0) + sq(1) + sq(2) + sq(3));
  in.u(1) = p.arm_length * p.thrust_factor * (sq(0) - sq(2));
  in.u(2) = p.arm_length * p.thrust_factor * (sq(1) - sq(3));
  in.u(3) = p.drag_factor * (sq(0) - sq(1) + sq(2) - sq(3));
  in.omega_r = -speed(0) + speed(1) - speed(2) + speed(3);
  return in;
}

/// Result of the inverse rotor map.
template <class Scalar>
struct RotorCommand {
  /// Rotor speeds [rad/s], always within the limits and finite.
  Vector4<Scalar> speed = Vector4<Scalar>::Zero();
  /// The inputs these speeds really give (after any saturation), and their Ωr.
  PlantInput<Scalar> achieved;
  /// kThrustSaturated / kRollPitchTorqueSaturated / kYawTorqueSaturated when a limit acted;
  /// kNonFiniteCommand when the request was not finite (speeds then hover speed).
  Status status;
};

namespace detail {

/// The constants of the inverse rotor map for one parameter set, computed once so that the
/// per-step path has no division: squared speed limits and the reciprocal input factors.
template <class Scalar>
struct RotorMapCoefficients {
  Scalar lo;  ///< Ω_min² [rad²/s²]
  Scalar hi;  ///< Ω_max² [rad²/s²]
  /// (Ω_max² − Ω_min²)/2 as (Ω_max − Ω_min)(Ω_max + Ω_min)/2: no cancellation of rounded
  /// squares when the limits are close [rad²/s²]
  Scalar half_span;
  Scalar inv_thrust4;  ///< 1 / (4 b)
  Scalar inv_torque2;  ///< 1 / (2 l b)
  Scalar inv_drag4;    ///< 1 / (4 d)

  explicit RotorMapCoefficients(const QuadrotorParameters<Scalar>& p) noexcept
      : lo(p.min_rotor_speed * p.min_rotor_speed),
        hi(p.max_rotor_speed * p.max_rotor_speed),
        half_span((p.max_rotor_speed - p.min_rotor_speed) *
                  (p.max_rotor_speed + p.min_rotor_speed) / Scalar(2)),
        inv_thrust4(Scalar(1) / (Scalar(4) * p.thrust_factor)),
        // l b first, as validate() does: (2 l) b can overflow where 2 (l b) does not.
        inv_torque2(Scalar(1) / (Scalar(2) * (p.arm_length * p.thrust_factor))),
        inv_drag4(Scalar(1) / (Scalar(4) * p.drag_factor)) {}
};

/// input_to_rotor_speeds with the coefficients precomputed (see there for the contract).
template <class Scalar>
RotorCommand<Scalar> input_to_rotor_speeds(const QuadrotorParameters<Scalar>& p,
                                           const RotorMapCoefficients<Scalar>& k,
                                           const Vector4<Scalar>& u) noexcept {
  RotorCommand<Scalar> cmd;
  const Scalar lo = k.lo;
  const Scalar hi = k.hi;
  if (!all_finite(u)) {
    cmd.status.set(StatusFlag::kNonFiniteCommand);
    const Scalar hover = std::clamp(p.hover_rotor_speed(), p.min_rotor_speed, p.max_rotor_speed);
    cmd.speed.setConstant(hover);
    cmd.achieved = rotor_speeds_to_input(p, cmd.speed);
    return cmd;
  }
  // Squared-speed components: Ω1² = w + r + y, Ω3² = w − r + y, Ω2² = w + q − y, Ω4² = w − q − y.
  // Pair (1, 3) fits [lo, hi] iff |r| ≤ (hi − lo)/2 and w + y ∈ [lo + |r|, hi − |r|]; pair (2, 4)
  // iff |q| ≤ (hi − lo)/2 and w − y ∈ [lo + |q|, hi − |q|]. Attitude first, in that order:
  //
  // 1. Roll/pitch: (r, q) = (u2, u3)/(2 l b), scaled (direction kept) only when
  //    max(|r|, |q|) > (hi − lo)/2, the one bound that no thrust or yaw can help.
  const Scalar half_span = k.half_span;
  const Scalar largest_torque = std::max(std::abs(u(1)), std::abs(u(2)));
  Scalar r;
  Scalar q;
  if (largest_torque * k.inv_torque2 > half_span) {  // also when the product overflows
    // Normalised first: exact direction, no overflow, no underflow of a scale factor.
    r = (u(1) / largest_torque) * half_span;
    q = (u(2) / largest_torque) * half_span;
    cmd.status.set(StatusFlag::kRollPitchTorqueSaturated);
  } else {
    r = u(1) * k.inv_torque2;
    q = u(2) * k.inv_torque2;
  }
  // 2. Thrust: both pairs fit for some yaw iff w ∈ [lo + (|r| + |q|)/2, hi − (|r| + |q|)/2],
  //    non-empty after step 1. The collective thrust gives way to roll/pitch.
  const Scalar half_sum = (std::abs(r) + std::abs(q)) / Scalar(2);
  const Scalar w_request = u(0) * k.inv_thrust4;  // may be ±inf for a huge request
  const Scalar w = std::min(std::max(w_request, lo + half_sum), hi - half_sum);
  if (w != w_request) cmd.status.set(StatusFlag::kThrustSaturated);
  // 3. Yaw gets what is left: y ∈ [max(lo − w + |r|, w + |q| − hi), min(hi − w − |r|,
  //    w − |q| − lo)], non-empty after step 2 (up to rounding, which the final clamp removes).
  const Scalar y_request = u(3) * k.inv_drag4;
  const Scalar y_min = std::max(lo - w + std::abs(r), w + std::abs(q) - hi);
  const Scalar y_max = std::min(hi - w - std::abs(r), w - std::abs(q) - lo);
  const Scalar y = std::min(std::max(y_request, std::min(y_min, y_max)), std::max(y_min, y_max));
  if (y != y_request) cmd.status.set(StatusFlag::kYawTorqueSaturated);
  const Vector4<Scalar> sq(w + r + y, w + q - y, w - r + y, w - q - y);
  for (int i = 0; i < 4; ++i) {
    // The clamps only remove rounding (|excess| ~ eps·hi); the limits were enforced above.
    cmd.speed(i) = std::min(std::max(std::sqrt(std::clamp(sq(i), lo, hi)), p.min_rotor_speed),
                            p.max_rotor_speed);
  }
  cmd.achieved = rotor_speeds_to_input(p, cmd.speed);
  return cmd;
}

}  // namespace detail

/// (u1..u4) → rotor speeds, with rotor-speed limits.
///
/// Saturation priority (documented contract, attitude first as PX4's mixer and Crazyflie's
/// power distribution do): 1. roll and pitch torque are kept whenever some thrust and yaw make
/// them realisable, i.e. max(|u2|, |u3|) ≤ l b (Ω_max² − Ω_min²); beyond that they are scaled
/// down together, direction kept exactly (kRollPitchTorqueSaturated); 2. the collective thrust
/// u1 is kept if the rotors give it beside that roll/pitch torque, otherwise clamped to the
/// nearest thrust that does (kThrustSaturated: also when it is lowered or raised to make room
/// for roll/pitch); 3. yaw torque gets what is left and is clamped (kYawTorqueSaturated).
/// Every realisable speed set round-trips; every output speed lies within the rotor limits.
template <class Scalar>
RotorCommand<Scalar> input_to_rotor_speeds(const QuadrotorParameters<Scalar>& p,
                                           const Vector4<Scalar>& u) noexcept {
  return detail::input_to_rotor_speeds(p, detail::RotorMapCoefficients<Scalar>(p), u);
}

}  // namespace quadctl
