/// @file
/// Gains, guards and options of the cascade controllers, with validation.
///
/// Units: gains in 1/s; angles in rad; accelerations in m/s².
#pragma once

#include "quadctl/control/backstepping_step.hpp"
#include "quadctl/core/math.hpp"
#include "quadctl/core/validation.hpp"
#include "quadctl/vehicle/parameters.hpp"

namespace quadctl {

/// Backstepping gains k1..k12 of Section III (k5, k6 do not exist in the paper).
/// Defaults (not in the paper): the loops get faster inwards. Position k3 = k4 = 2 and
/// altitude k1 = k2 = 2 put the translational poles near −2 rad/s (with k_p = 1 + k3 k4 = 5,
/// k_d = k3 + k4 = 4), keeping the circle2160 start-up at 37° of reference tilt (44° for the
/// SAA baseline with the equivalent gains).
/// Attitude 12/s and 12/s put the attitude poles near −12 rad/s: six times the position
/// loop and well inside the 100 Hz sampling (ω·dt = 0.12).
template <class Scalar>
struct BacksteppingGains {
  Scalar k1 = Scalar(2);    ///< altitude, outer, eq. (8) [1/s]
  Scalar k2 = Scalar(2);    ///< altitude, inner, eq. (10) [1/s]
  Scalar k3 = Scalar(2);    ///< position, outer, eq. (20) [1/s]
  Scalar k4 = Scalar(2);    ///< position, inner, eq. (22) [1/s]
  Scalar k7 = Scalar(12);   ///< roll, outer, eq. (28) [1/s]
  Scalar k8 = Scalar(12);   ///< roll, inner, eq. (30) [1/s]
  Scalar k9 = Scalar(12);   ///< pitch, outer, eq. (33) [1/s]
  Scalar k10 = Scalar(12);  ///< pitch, inner, eq. (31) [1/s]
  Scalar k11 = Scalar(6);   ///< yaw, outer, eq. (34) [1/s]
  Scalar k12 = Scalar(6);   ///< yaw, inner, eq. (32) [1/s]
};

/// Gains of the SAA PD position law a_c = P̈_d − k_p e − k_d ė (docs/scenarios-and-metrics.md S5).
template <class Scalar>
struct PdGains {
  Scalar kp = Scalar(5);  ///< [1/s²]; default 1 + k3 k4 of the default backstepping gains
  Scalar kd = Scalar(4);  ///< [1/s];  default k3 + k4

  /// The PD gains equivalent to backstepping position gains: k_p = 1 + k3 k4, k_d = k3 + k4.
  static PdGains equivalent_to(const BacksteppingGains<Scalar>& g) noexcept {
    const Vector2<Scalar> pd = pd_equivalent_gains(g.k3, g.k4);
    return PdGains{pd.x(), pd.y()};
  }
};

/// Guards of docs/errata.md E7. Each one sets its StatusFlag when it acts.
template <class Scalar>
struct ControllerLimits {
  /// Largest reference tilt [rad]; it bounds both |φ_d| and |θ_d|. State transformation: the
  /// angle between the commanded thrust vector and world z. SAA: |a_h|/g, the tilt that the
  /// linear map asks for. Default 60°: well below Assumption 1's 90°, and above the 37° (44°
  /// for the SAA) that the default gains ask for in the circle2160 start-up.
  Scalar max_reference_tilt = deg_to_rad(Scalar(60));
  /// Lower bound of ũ1 = T1 u1 (eq. (14)) [m/s²], keeping T2 of eq. (18) invertible.
  /// Default 1 m/s² (about 0.1 g): a near free-fall command still keeps thrust pointing up.
  Scalar min_collective_acceleration = Scalar(1);
  /// Lower bound of cos φ cos θ in eq. (11), keeping T1 of eq. (6) invertible.
  /// Default cos 75° ≈ 0.26: thrust compensation stays below 3.9× hover.
  Scalar min_tilt_cosine = Scalar(0.2588190451025208);
};

/// How the attitude loop gets φ̇_d, φ̈_d, θ̇_d, θ̈_d (docs/errata.md E6.2).
enum class ReferenceDerivatives {
  /// Chain rule through eqs. (14)–(25) with the reference's jerk and snap and the
  /// model-predicted acceleration (default; no tuning, no lag). The first derivatives are exact
  /// under the model; the second ones take the error jerk from the closed-loop prediction
  /// e⃛ = ċ − r⃛, which attitude lag breaks in transients (off by up to ~10 rad/s² in the first
  /// second of circle2160) and which holds in steady state (to ~1e-3 rad/s²).
  kAnalytic,
  /// Second-order critically damped command filter of the raw reference angles
  /// (Farrell et al., IEEE TAC 2009, without the compensated-error signals).
  kCommandFilter,
  /// Zero derivatives: what a naive implementation does. For the ablation only.
  kNone,
  /// Chain rule through eqs. (14)–(25) with the commanded acceleration's derivatives taken from
  /// the reference alone (differential flatness: ȧ = P⃛_d, ä = P⁗_d, ũ1' = z⃛_d, ũ1'' = z⁗_d), no
  /// model prediction and no feedback terms: exact when the tracking errors vanish, and blind to
  /// what the model mispredicts (wind, latency, rotor lag). The geometric controller's
  /// feed-forward is of this kind.
  kFlatness,
};

/// How the attitude loop turns desired Euler-angle accelerations into body torques.
enum class TorqueMapping {
  /// u_i = I_ii (Θ̈_des,i − f_i), eqs. (30)–(32): exact for the paper's model, eq. (3).
  kPaperModel,
  /// τ = I ω̇_des + ω × (I ω + J Ωr e_z), ω = W Θ̇, ω̇_des = W Θ̈_des + Ẇ Θ̇: exact for the
  /// Newton-Euler rigid body, eqs. (1)–(2). Use it on a real vehicle.
  kRigidBody,
};

/// Everything a cascade controller needs besides the vehicle's parameters.
template <class Scalar>
struct ControllerConfig {
  BacksteppingGains<Scalar> gains;
  /// SAA baseline gains. The default is equivalent to the *default* backstepping gains; after
  /// changing k3 or k4, set `pd = PdGains<Scalar>::equivalent_to(gains)` to keep the gain rule of
  /// docs/scenarios-and-metrics.md S5.
  PdGains<Scalar> pd = PdGains<Scalar>::equivalent_to(BacksteppingGains<Scalar>{});
  ControllerLimits<Scalar> limits;
  ReferenceDerivatives derivatives = ReferenceDerivatives::kAnalytic;
  TorqueMapping torque_mapping = TorqueMapping::kPaperModel;
  /// Natural frequency of the command filter [rad/s] (kCommandFilter only). Default 40 rad/s:
  /// over three times the attitude bandwidth, ω·dt = 0.4 (the filter is discretised exactly).
  Scalar filter_natural_frequency = Scalar(40);
  /// Control period [s]; the paper samples at 0.01 s. Used by the command filter, so it must
  /// equal the period at which step() is called (SimulationConfig::control_period in simulate).
  Scalar control_period = Scalar(0.01);
};

using ControllerConfigd = ControllerConfig<double>;
using ControllerConfigf = ControllerConfig<float>;

/// Checks the guards (field names prefixed with "limits."); reports the first wrong one.
template <class Scalar>
Validation validate(const ControllerLimits<Scalar>& l) noexcept {
  const Scalar tilt = l.max_reference_tilt;
  if (!is_positive_finite(tilt) || !(tilt < pi<Scalar>() / Scalar(2)) || !(tilt >= Scalar(1e-3)))
    return Validation::fail("limits.max_reference_tilt", "must lie in [1e-3, pi/2)");
  // ũ1 divides the horizontal command (eq. (22) with eq. (18)): its floor must be a normal
  // number whose reciprocal is finite.
  const Scalar floor = l.min_collective_acceleration;
  if (!is_positive_finite(floor) || !(floor >= std::numeric_limits<Scalar>::min()) ||
      !is_finite(Scalar(1) / floor))
    return Validation::fail("limits.min_collective_acceleration",
                            "must be positive, finite and a normal number");
  // The state transformation's tilt bound in acceleration units, ũ1 tan(max tilt), at the
  // floor: a subnormal bound has too few digits to hold the limit.
  if (!(floor * std::tan(tilt) >= std::numeric_limits<Scalar>::min()))
    return Validation::fail("limits.min_collective_acceleration",
                            "min_collective_acceleration * tan(max_reference_tilt) must be a "
                            "normal number");
  const Scalar cmin = l.min_tilt_cosine;
  if (!is_positive_finite(cmin) || !(cmin < Scalar(1)))
    return Validation::fail("limits.min_tilt_cosine", "must lie in (0, 1)");
  return Validation::pass();
}

/// Checks what depends on both the vehicle and the guards: the collective floor must lie within
/// what the rotors give.
template <class Scalar>
Validation validate(const QuadrotorParameters<Scalar>& p,
                    const ControllerLimits<Scalar>& l) noexcept {
  // A floor above the collective acceleration the rotors can give, 4 b Ω_max² / m, is no
  // guard (and m times it may overflow).
  if (!(l.min_collective_acceleration <= p.max_thrust() / p.mass))
    return Validation::fail("limits.min_collective_acceleration",
                            "exceeds the rotors' largest collective acceleration "
                            "(4 thrust_factor max_rotor_speed^2 / mass)");
  return Validation::pass();
}

/// Checks every gain, guard and option; reports the first wrong field.
template <class Scalar>
Validation validate(const ControllerConfig<Scalar>& c) noexcept {
  const BacksteppingGains<Scalar>& g = c.gains;
  const Scalar gains[] = {g.k1, g.k2, g.k3, g.k4, g.k7, g.k8, g.k9, g.k10, g.k11, g.k12};
  const char* names[] = {"gains.k1", "gains.k2", "gains.k3",  "gains.k4",  "gains.k7",
                         "gains.k8", "gains.k9", "gains.k10", "gains.k11", "gains.k12"};
  for (int i = 0; i < 10; ++i) {
    if (!is_positive_finite(gains[i]))
      return Validation::fail(names[i], "must be positive and finite");
  }
  // Each loop's PD equivalent (1 + k_a k_b, k_a + k_b) enters the derivatives: it must be finite.
  for (int i = 0; i < 10; i += 2) {
    if (!is_finite(Scalar(1) + gains[i] * gains[i + 1]) || !is_finite(gains[i] + gains[i + 1]))
      return Validation::fail(names[i + 1], "1 + k_a k_b of its loop overflows");
  }
  if (!is_positive_finite(c.pd.kp)) return Validation::fail("pd.kp", "must be positive and finite");
  if (!is_positive_finite(c.pd.kd)) return Validation::fail("pd.kd", "must be positive and finite");
  const Validation limits = validate(c.limits);
  if (!limits.ok) return limits;
  if (c.derivatives != ReferenceDerivatives::kAnalytic &&
      c.derivatives != ReferenceDerivatives::kCommandFilter &&
      c.derivatives != ReferenceDerivatives::kNone &&
      c.derivatives != ReferenceDerivatives::kFlatness)
    return Validation::fail("derivatives", "unknown ReferenceDerivatives value");
  if (c.torque_mapping != TorqueMapping::kPaperModel &&
      c.torque_mapping != TorqueMapping::kRigidBody)
    return Validation::fail("torque_mapping", "unknown TorqueMapping value");
  if (!is_positive_finite(c.filter_natural_frequency))
    return Validation::fail("filter_natural_frequency", "must be positive and finite");
  if (!is_positive_finite(c.control_period))
    return Validation::fail("control_period", "must be positive and finite");
  // The filter's exact discretisation uses ω_n², ω_n h and ω_n² h.
  const Scalar wn = c.filter_natural_frequency;
  if (!is_finite(wn * wn) || !is_finite(wn * wn * c.control_period))
    return Validation::fail("filter_natural_frequency",
                            "filter_natural_frequency^2 (times control_period) overflows");
  return Validation::pass();
}

/// A controller configuration (any type with a `limits` member and a validate() overload)
/// checked on its own, then against the vehicle it will fly.
template <class Scalar, class Config>
Validation validate_for(const QuadrotorParameters<Scalar>& p, const Config& c) noexcept {
  const Validation own = validate(c);
  if (!own.ok) return own;
  return validate(p, c.limits);
}

}  // namespace quadctl
