/// @file
/// What a position law takes and gives: the horizontal errors and the reference in, the
/// commanded horizontal acceleration with its first two time derivatives (the jet the reference
/// attitude is differentiated through) and the loop's errors out.
///
/// Frame and convention block: world frame E, z up; horizontal quantities are (x, y) [m, m/s,
/// m/s², m/s³, m/s⁴].
#pragma once

#include "quadctl/control/backstepping_step.hpp"
#include "quadctl/control/controller_config.hpp"
#include "quadctl/control/reference_attitude.hpp"

namespace quadctl {

/// The horizontal state of the position loop and its reference.
template <class Scalar>
struct HorizontalLoopInput {
  Vector2<Scalar> error;            ///< e3 = P − P_d [m]
  Vector2<Scalar> error_rate;       ///< ė3 = Ṗ − Ṗ_d [m/s]
  Vector2<Scalar> reference_accel;  ///< P̈_d [m/s²]
  Vector2<Scalar> reference_jerk;   ///< P⃛_d [m/s³]
  Vector2<Scalar> reference_snap;   ///< P⁗_d [m/s⁴]
  /// The horizontal acceleration the model predicts for the current thrust, R e_z u1/m (eq. (15))
  /// [m/s²]; ReferenceDerivatives::kAnalytic differentiates the command through it.
  Vector2<Scalar> predicted_accel;
};

/// A position law's result.
template <class Scalar>
struct HorizontalCommand {
  /// (e3, e4) of eqs. (19), (21) and the commanded acceleration T2 u_p of eq. (22).
  BacksteppingTerms<Vector2<Scalar>> terms;
  /// The commanded acceleration with its first and second time derivatives [m/s², m/s³, m/s⁴].
  ValueRateAccel<Vector2<Scalar>> accel;
};

namespace detail {

/// The jet of a PD-with-feed-forward command c = r̈ − k_p e − k_d ė for a derivative option:
/// kAnalytic — ċ, c̈ from the model-predicted error acceleration (pd_command_derivatives);
/// kFlatness — the reference's own jerk and snap (differential flatness; no model prediction,
/// exact when the errors vanish); kCommandFilter, kNone — as kAnalytic (the cascade then
/// replaces or drops the angle derivatives).
template <class Scalar>
ValueRateAccel<Vector2<Scalar>> pd_command_jet(Scalar kp, Scalar kd, const Vector2<Scalar>& command,
                                               const HorizontalLoopInput<Scalar>& in,
                                               ReferenceDerivatives mode) noexcept {
  if (mode == ReferenceDerivatives::kFlatness) {
    return {command, in.reference_jerk, in.reference_snap};
  }
  const CommandDerivatives<Scalar, Vector2<Scalar>> d = pd_command_derivatives(
      kp, kd, in.error_rate, Vector2<Scalar>(in.predicted_accel - in.reference_accel),
      in.reference_jerk, in.reference_snap);
  return {command, d.rate, d.accel};
}

}  // namespace detail
}  // namespace quadctl
