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

/// How the altitude and position loops estimate an unmodelled translational disturbance
/// (control/estimation/force_estimator.hpp). The estimate d̂ [m/s²] (world frame) is the
/// acceleration the vehicle gets beyond the model, m ẍ = R e_z u1 − m g e_z + m d; the cascade
/// subtracts it from the commanded acceleration (the feed-forward) and adds it to the predicted
/// acceleration of the analytic derivatives (HorizontalLoopInput::predicted_accel).
enum class ForceEstimation {
  /// No estimate (default): the paper's laws, bit for bit.
  kOff,
  /// Integral action (integral backstepping in its PID form): d̂ = k_I ∫ e dt with e = P − P_d,
  /// so that each loop's command is c = r̈ − k_p e − k_d ė − k_I ∫ e and its error obeys
  /// e⃛ + k_d ë + k_p ė + k_I e = 0 (stable iff k_I < k_p k_d, Routh–Hurwitz). The derivatives of
  /// d̂ are exact, k_I e and k_I ė, and enter the command's jet.
  kIntegral,
  /// Disturbance observer from the measured velocity: per period [t_{k−1}, t_k],
  /// d_meas = (v_k − v_{k−1})/dt − a_model, a_model the nominal model's acceleration for the
  /// thrust achieved at t_{k−1} along the mean of the thrust directions at t_{k−1} and t_k, then
  /// d̂ ← d̂ + α (d_meas − d̂), α = 1 − exp(−L dt): a first-order estimate of bandwidth L that
  /// leaves the loops' poles where they are. d̂ is taken as constant in the command's jet. It
  /// estimates what the model misses, not what a law leaves: the SAA's own altitude sag (its
  /// thrust m (g + a_z) lacks the tilt compensation, which the observer's model has) stays, where
  /// the integral removes it (circle2160, SAA PD: 125 mm with the observer, 23 mm with the
  /// integral, 125 mm without either).
  kObserver,
};

/// How the attitude loop estimates an unmodelled angular acceleration
/// (control/estimation/angular_disturbance_observer.hpp, whose file comment has the equations).
/// The correction acts on the torque after the attitude law: it applies to every attitude law.
enum class TorqueEstimation {
  /// No estimate (default).
  kOff,
  /// Additive angular-acceleration disturbance observer of bandwidth L against the nominal rigid
  /// body, torque τ − I δ̂ (L dt ≫ 1: the incremental, INDI, law). Fed back at the bandwidth L.
  kObserver,
  /// Control-effectiveness (inertia-ratio) estimate κ̂ = I/I_real per axis, from the filtered
  /// angular acceleration and torque with the reference's angular acceleration as instrument;
  /// torque τ/κ̂. Slow (at most γ = inertia_adaptation_rate), so it costs little delay margin.
  kInertiaScale,
};

/// Disturbance estimation of the cascade (all off by default: the paper's laws). The flight
/// preset ControllerConfig::for_flight() turns it on.
template <class Scalar>
struct EstimationConfig {
  ForceEstimation force = ForceEstimation::kOff;
  /// k_I of ForceEstimation::kIntegral [1/s³], the same for the altitude and both horizontal
  /// axes. Default 2: with the default k_p = 5, k_d = 4 the error poles move from −2 ± j to
  /// −1, −1, −2 (s³ + 4 s² + 5 s + 2 = (s + 1)²(s + 2)). Must be below k_p k_d of each loop.
  Scalar integral_gain = Scalar(2);
  /// L of ForceEstimation::kObserver [rad/s]. Default 4: twice the position poles' 2 rad/s.
  Scalar force_observer_bandwidth = Scalar(4);
  /// Read the vertical estimate as a thrust scale θ̂ (the ratio of the vehicle's real mass to
  /// the nominal one, or of the nominal thrust factor to the real one) instead of an additive
  /// vertical force: the whole thrust vector is scaled, u1 = θ̂ m ũ1 / (cos φ cos θ), so that a
  /// mass error no longer scales the horizontal (centripetal) feed-forward. Applied only to a
  /// position law whose thrust vector is exact under the model (estimates_thrust_scale<Law>,
  /// control/estimation/force_estimator.hpp: the state transformation; not the SAA, whose own
  /// altitude sag from its uncompensated thrust m(g + a_z) would be read as a mass error); for
  /// other laws the vertical estimate stays additive. A vertical external force is then read as
  /// a mass error too (the two cannot be told apart at hover).
  bool thrust_scale = false;
  /// Bound on each component of d̂ [m/s²] (the estimate is clamped to [−b, b] per axis).
  /// Default 3 m/s²: 0.3 g, above a 1 N wind on a 1 kg vehicle with room to spare.
  Scalar max_acceleration_estimate = Scalar(3);
  /// Bound on |θ̂ − 1| (dimensionless, in (0, 1)). Default 0.5: θ̂ ∈ [0.5, 1.5].
  Scalar max_thrust_scale_error = Scalar(0.5);
  TorqueEstimation torque = TorqueEstimation::kOff;
  /// L of TorqueEstimation [rad/s]: kObserver's estimate bandwidth; for kInertiaScale the
  /// bandwidth of the (second-order) filter of the angular acceleration, torque and instrument.
  /// Default 20: above the attitude poles' 12 rad/s, below the 100 Hz sampling (L dt = 0.2).
  Scalar torque_observer_bandwidth = Scalar(20);
  /// γ of TorqueEstimation::kInertiaScale [1/s]: the largest rate at which κ̂ converges (reached
  /// when the filtered reference angular acceleration z_f exceeds inertia_excitation: the rate is
  /// γ z_f φ_f/(φ_0² + z_f²)). Default 1/s.
  Scalar inertia_adaptation_rate = Scalar(1);
  /// φ_0 of TorqueEstimation::kInertiaScale [rad/s²]: the reference angular acceleration below
  /// which κ̂ adapts ever more slowly. Default 1 rad/s²: circle2160 asks for ±1.2 rad/s² of roll
  /// and pitch acceleration.
  Scalar inertia_excitation = Scalar(1);
  /// Bound on |I_real/I − 1| that kInertiaScale may estimate (in (0, 1)): 1/κ̂ ∈ [1 − b, 1 + b].
  /// Default 0.5.
  Scalar max_inertia_scale_error = Scalar(0.5);
  /// Bound on each component of δ̂ [rad/s²]. Default 50 rad/s²: 0.12 N m about x
  /// (I_xx = 2.3e-3 kg m²), a ninth of the 1.09 N m of roll torque the default rotors give at the
  /// hover thrust, 2 l b (Ω_hover² − Ω_min²).
  Scalar max_angular_acceleration_estimate = Scalar(50);

  /// True when some estimate is on.
  bool enabled() const noexcept {
    return force != ForceEstimation::kOff || torque != TorqueEstimation::kOff;
  }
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
  /// Control period [s]; the paper samples at 0.01 s. Used by the command filter and the
  /// estimates, so it must equal the period at which step() is called
  /// (SimulationConfig::control_period in simulate).
  Scalar control_period = Scalar(0.01);
  /// Disturbance estimation (off by default).
  EstimationConfig<Scalar> estimation;

  /// The flight preset: the defaults of every other gain and guard, and
  /// - torque_mapping = kRigidBody (the exact inverse of the Newton-Euler body);
  /// - derivatives = kFlatness: the reference-angle derivatives from the reference alone. With
  ///   kAnalytic the model-predicted acceleration feeds the measured attitude back through the
  ///   derivatives, and every configuration measured with it diverged at 4–5 periods of latency
  ///   and 55–85 ms of rotor lag (this preset with kAnalytic: 5 periods);
  /// - attitude gains k7 = k8 = k9 = k10 = 10/s (instead of 12): poles −10 (five times the position
  ///   loop's); the PD crossover falls from 25 to 21 rad/s at the same 76° of phase, which buys the
  ///   delay margin (k = 12 with the same estimates diverges at 5 periods, k = 11 at 6);
  /// - estimation.force = kObserver with L = 4 rad/s and thrust_scale = true (d̂_h, θ̂);
  /// - estimation.torque = kInertiaScale with L = 6 rad/s, γ = 1/s.
  /// Measured on circle2160 (rigid body with the errors, controller on the nominal parameters,
  /// dt 0.01 s, steady RMS of |P − P_d| for t ≥ 10 s), StateTransformationController, double
  /// (float within 0.01 mm); in brackets the default configuration with kRigidBody:
  /// nominal 0.20 mm (0.11); mass +20 % 0.20 (403), −20 % 0.20 (402); wind 0.5 N 0.25 (159);
  /// inertia ×1.3 0.34 (3.8), ×0.7 0.39 (3.8); sensor noise σ = (1 cm, 2 cm/s, 0.5°, 0.05 rad/s)
  /// 5.3 (4.7); rotor lag 30 ms 1.5 (0.80); latency 1 period 0.62 (0.34), 5 periods 2.3
  /// (diverges), rotor lag 120 ms 5.3 (diverges); mass +20 %, wind, noise and rotor lag 30 ms
  /// together, 20 seeds: median 6.1, worst 7.4 (429); first divergence at 7 periods of latency
  /// and 140 ms of rotor lag (5 periods, 85 ms); from 80° of roll at hover, 1e-7 m after 10 s.
  /// With GeometricSo3Attitude: inertia ×1.3 0.53, ×0.7 0.64, divergence at 6 periods, 195 ms.
  /// The alternatives measured with the rest of the preset: kIntegral for the force, nominal 0.48,
  /// inertia ×0.7 0.52, combined median 5.9; the additive attitude observer (kObserver, L = 20)
  /// inertia ×1.3 0.98 but divergence at 5 periods and 90 ms.
  static ControllerConfig for_flight() noexcept;
};

template <class Scalar>
ControllerConfig<Scalar> ControllerConfig<Scalar>::for_flight() noexcept {
  ControllerConfig<Scalar> c;
  c.gains.k7 = c.gains.k8 = c.gains.k9 = c.gains.k10 = Scalar(10);
  c.derivatives = ReferenceDerivatives::kFlatness;
  c.torque_mapping = TorqueMapping::kRigidBody;
  c.estimation.force = ForceEstimation::kObserver;
  c.estimation.force_observer_bandwidth = Scalar(4);
  c.estimation.thrust_scale = true;
  c.estimation.torque = TorqueEstimation::kInertiaScale;
  c.estimation.torque_observer_bandwidth = Scalar(6);
  c.estimation.inertia_adaptation_rate = Scalar(1);
  return c;
}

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

/// Checks the estimation options on their own (field names prefixed with "estimation.");
/// reports the first wrong one. Every gain, bandwidth and bound is checked whatever the options
/// (a configuration switched on later must not start from an unusable value).
template <class Scalar>
Validation validate(const EstimationConfig<Scalar>& e) noexcept {
  if (e.force != ForceEstimation::kOff && e.force != ForceEstimation::kIntegral &&
      e.force != ForceEstimation::kObserver)
    return Validation::fail("estimation.force", "unknown ForceEstimation value");
  if (!is_positive_finite(e.integral_gain))
    return Validation::fail("estimation.integral_gain", "must be positive and finite");
  if (!is_positive_finite(e.force_observer_bandwidth))
    return Validation::fail("estimation.force_observer_bandwidth", "must be positive and finite");
  if (!is_positive_finite(e.max_acceleration_estimate))
    return Validation::fail("estimation.max_acceleration_estimate", "must be positive and finite");
  const Scalar s = e.max_thrust_scale_error;
  if (!is_positive_finite(s) || !(s < Scalar(1)))
    return Validation::fail("estimation.max_thrust_scale_error", "must lie in (0, 1)");
  if (e.torque != TorqueEstimation::kOff && e.torque != TorqueEstimation::kObserver &&
      e.torque != TorqueEstimation::kInertiaScale)
    return Validation::fail("estimation.torque", "unknown TorqueEstimation value");
  if (!is_positive_finite(e.torque_observer_bandwidth))
    return Validation::fail("estimation.torque_observer_bandwidth", "must be positive and finite");
  if (!is_positive_finite(e.inertia_adaptation_rate))
    return Validation::fail("estimation.inertia_adaptation_rate", "must be positive and finite");
  if (!is_positive_finite(e.inertia_excitation))
    return Validation::fail("estimation.inertia_excitation", "must be positive and finite");
  const Scalar inertia_error = e.max_inertia_scale_error;
  if (!is_positive_finite(inertia_error) || !(inertia_error < Scalar(1)))
    return Validation::fail("estimation.max_inertia_scale_error", "must lie in (0, 1)");
  if (!is_positive_finite(e.max_angular_acceleration_estimate))
    return Validation::fail("estimation.max_angular_acceleration_estimate",
                            "must be positive and finite");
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
  const Validation estimation = validate(c.estimation);
  if (!estimation.ok) return estimation;
  // Integral action: each loop's error obeys e⃛ + k_d ë + k_p ė + k_I e = 0, Hurwitz iff
  // k_I < k_p k_d (Routh). Checked for the altitude (1 + k1 k2, k1 + k2), the backstepping
  // position (1 + k3 k4, k3 + k4) and the SAA PD (pd.kp, pd.kd) loops: the configuration does
  // not know which position law will use it.
  if (c.estimation.force == ForceEstimation::kIntegral) {
    const Scalar ki = c.estimation.integral_gain;
    const Vector2<Scalar> alt = pd_equivalent_gains(g.k1, g.k2);
    const Vector2<Scalar> pos = pd_equivalent_gains(g.k3, g.k4);
    if (!(ki < alt.x() * alt.y()) || !(ki < pos.x() * pos.y()) || !(ki < c.pd.kp * c.pd.kd))
      return Validation::fail("estimation.integral_gain",
                              "must be below k_p k_d of the altitude, position and pd loops "
                              "(Routh-Hurwitz of s^3 + k_d s^2 + k_p s + k_I)");
  }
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
