/// @file
/// The paper's position law: backstepping with the exact state transformation (Theorem 2). It
/// gives the commanded horizontal acceleration with its derivatives, the reference roll and pitch
/// of eq. (25) and the tilt-compensated collective thrust of eq. (11).
///
/// Frame and convention block: world frame E, z up; ZYX Euler angles; SI units.
/// The PositionLaw contract it fulfils is written in control/controller_concepts.hpp.
#pragma once

#include "quadctl/control/backstepping_step.hpp"
#include "quadctl/control/controller_config.hpp"
#include "quadctl/control/position/position_command.hpp"
#include "quadctl/control/reference_attitude.hpp"

#include <cmath>

namespace quadctl {

/// Backstepping position control with the state transformation, Theorem 2.
struct StateTransformationLaw {
  static constexpr const char* kName = "st-backstepping";
  /// u1 = m ũ1 / (cos φ cos θ), eq. (11).
  static constexpr bool kCompensatesTilt = true;

  /// e3 = P − P_d (19), V̄ = −k3 e3 + Ṗ_d (20), e4 = V − V̄ (21), and the commanded
  /// acceleration T2 u_p = −k4 e4 + V̄' − e3 (22), with its derivatives per the option
  /// (PD-equivalent gains (1 + k3 k4, k3 + k4)).
  /// @note See Eqs. (19)–(22).
  template <class Scalar>
  static HorizontalCommand<Scalar> horizontal_command(
      const ControllerConfig<Scalar>& c, const HorizontalLoopInput<Scalar>& in) noexcept {
    HorizontalCommand<Scalar> out;
    out.terms =
        backstepping_step(c.gains.k3, c.gains.k4, in.error, in.error_rate, in.reference_accel);
    const Vector2<Scalar> pd = pd_equivalent_gains(c.gains.k3, c.gains.k4);
    out.accel = detail::pd_command_jet(pd.x(), pd.y(), out.terms.command, in, c.derivatives);
    return out;
  }
  /// Reference roll and pitch, eqs. (16)–(18), (25), with sin ψ, cos ψ and tan(max_tilt)
  /// precomputed (the cascade's per-step path). See state_transformation_reference.
  /// @note See Eqs. (16)–(18), (25).
  template <class Scalar>
  static ReferenceAttitude<Scalar> reference(const ValueRateAccel<Vector2<Scalar>>& a,
                                             const ValueRateAccel<Scalar>& collective,
                                             const ValueRateAccel<Scalar>& yaw, Scalar sin_yaw,
                                             Scalar cos_yaw, Scalar /*gravity*/,
                                             Scalar /*max_tilt*/, Scalar tan_max_tilt) noexcept {
    return detail::state_transformation_reference(a, collective, yaw, sin_yaw, cos_yaw,
                                                  tan_max_tilt);
  }
  /// u1 = m ũ1 / (cφ cθ), eq. (11) with eq. (14), cφ cθ bounded below by the guard.
  template <class Scalar>
  static Scalar thrust(Scalar mass, Scalar collective, Scalar tilt_cosine) noexcept {
    // m (ũ1 / c): m ũ1 alone could underflow for a tiny mass; (m ũ1)/c where ũ1/c overflows.
    const Scalar per_mass = collective / tilt_cosine;
    return std::isfinite(per_mass) ? mass * per_mass : (mass * collective) / tilt_cosine;
  }
};

}  // namespace quadctl
