/// @file
/// Attitude-level disturbance estimation of the cascade (TorqueEstimation in
/// control/controller_config.hpp): the nominal rigid body completed by an estimate, applied to
/// the torque after the attitude law, so that it works for every attitude law (Euler backstepping
/// with either torque mapping, geometric SO(3)).
///
/// Frame and convention block
/// - Body frame B: ω = W(Θ) Θ̇ [rad/s] from the measured Euler state; torques about body x, y, z
///   [N m]; I = diag(I_xx, I_yy, I_zz) and J_r are the nominal (controller's) parameters;
///   g(ω, Ω_r) = ω × (I ω + J_r Ω_r e_z) the nominal gyroscopic torque.
/// - Each period [t_{k−1}, t_k] gives, per axis, the measured angular acceleration and the specific
///   torque of the achieved torque τ_{k−1} of step k − 1 (after the rotor saturation), with
///   ω̄ = ½(ω_{k−1} + ω_k):
///     y_k = (ω_k − ω_{k−1})/dt + I⁻¹ g(ω̄, Ω_r,k−1),   φ_k = I⁻¹ τ_{k−1}.
/// - kObserver (additive): the model ω̇ = I⁻¹(τ − g) + δ; δ_meas = y_k − φ_k,
///   δ̂ ← δ̂ + α (δ_meas − δ̂), α = 1 − exp(−L dt); the torque becomes τ − I δ̂. For an inertia
///   error I_real = I/κ the loop δ = (κ − 1)(u − δ̂) closes with the pole −κ L (discrete: stable
///   for κ α < 2). α → 1 (L dt ≫ 1) is the incremental law (INDI). The estimate is fed back at
///   the bandwidth L: with a transport delay T it adds L (e^{−sT} − 1)/(s + L) to the loop, which
///   costs delay margin (see ControllerConfig::for_flight() for the figures).
/// - kInertiaScale (parametric): the model ω̇ = κ I⁻¹ τ − I⁻¹ g per axis, κ = I/I_real the control
///   effectiveness (for an inertia scaled by the same factor on every axis the rigid body is
///   exactly I_real ω̇ + ω × I_real ω = τ ⇔ ω̇ = κ I⁻¹ τ − I⁻¹ g, the rotor term aside). y, φ and
///   the instrument z (the reference's body angular acceleration W(Θ_d) Θ̈_d + Ẇ Θ̇_d of step
///   k − 1, AngularSample::reference_accel) pass the same second-order filter (two first-order
///   stages x_f ← x_f + α (x − x_f), bandwidth L: the rate change is never differentiated alone,
///   and what lies above L, where a delay or a motor lag turns the phase, hardly counts); then, per
///   axis, an instrumental-variable gradient step on the residual ε = y_f − κ̂ φ_f:
///     κ̂ ← κ̂ + γ dt clip(ε z_f / (φ_0² + z_f²), ±1),   only where z_f φ_f > 0.
///   The instrument is what makes it usable in flight: z depends on the reference alone (under
///   kFlatness), so the measurement noise that drives the feedback torque, and the motors' lag of
///   that torque, are uncorrelated with it (a regression on φ itself drifts: at hover with the
///   sensor noise, rotor lag and latency of the targets it took κ̂ to its bound in 120 s); at hover
///   z = 0 and κ̂ does not move. When the model holds, κ̂ − κ decays at the rate
///   γ z_f φ_f/(φ_0² + z_f²) ≤ γ (slower below the excitation φ_0); the clip bounds the rate by γ
///   whatever the model misses (a transient, a 120 ms motor lag); a step is taken only where it
///   reduces |ε| (z_f and φ_f of one sign). The torque becomes τ/κ̂: exact at every frequency for
///   the scaled inertia (the law's gyroscopic term scales with it). κ̂ changes slowly, so the
///   correction adds almost no phase to the attitude loop: it removes the periodic attitude error
///   of an inertia error without the delay margin the additive observer costs. It does not
///   estimate a constant torque (z has no constant part): that tilts the vehicle by a constant
///   angle, whose horizontal force the translational estimate removes.
/// - Anti-windup, errors: as the translational estimator (control/estimation/force_estimator.hpp):
///   no update from a period whose command or end step had a guard act, no difference across a
///   step that reported an error, every estimate clamped to its bound
///   (EstimationConfig::max_angular_acceleration_estimate for δ̂, max_inertia_scale_error for
///   1/κ̂), a non-finite candidate dropped.
/// - Fixed-size, no heap, every function noexcept.
#pragma once

#include "quadctl/control/controller_config.hpp"
#include "quadctl/core/math.hpp"
#include "quadctl/vehicle/parameters.hpp"

#include <algorithm>
#include <cmath>

namespace quadctl {

/// What one control step gives the angular estimator.
template <class Scalar>
struct AngularSample {
  Vector3<Scalar> body_rate = Vector3<Scalar>::Zero();  ///< ω = W(Θ) Θ̇ (measured) [rad/s]
  Vector3<Scalar> torque = Vector3<Scalar>::Zero();     ///< achieved (u2, u3, u4) [N m]
  Scalar omega_r = Scalar(0);                           ///< achieved Ω_r [rad/s]
  /// The reference's body angular acceleration z = W(Θ_d) Θ̈_d + Ẇ(Θ_d, Θ̇_d) Θ̇_d [rad/s²]: the
  /// instrument of kInertiaScale (used only there).
  Vector3<Scalar> reference_accel = Vector3<Scalar>::Zero();
  bool guarded = false;  ///< the step's status had a guard act
};

/// The attitude-level estimate of TorqueEstimation::kObserver or kInertiaScale (see the file
/// comment).
template <class Scalar>
class AngularDisturbanceObserver {
 public:
  /// `params`: the controller's (nominal) parameters; `period` [s] positive (validated upstream).
  AngularDisturbanceObserver(const EstimationConfig<Scalar>& c,
                             const QuadrotorParameters<Scalar>& params, Scalar period) noexcept
      : mode_(c.torque),
        alpha_(Scalar(1) - std::exp(-c.torque_observer_bandwidth * period)),
        inv_period_(Scalar(1) / period),
        scale_step_(c.inertia_adaptation_rate * period),
        excitation2_(c.inertia_excitation * c.inertia_excitation),
        bound_(c.max_angular_acceleration_estimate),
        min_effectiveness_(Scalar(1) / (Scalar(1) + c.max_inertia_scale_error)),
        max_effectiveness_(Scalar(1) / (Scalar(1) - c.max_inertia_scale_error)),
        inertia_(params.inertia_xx, params.inertia_yy, params.inertia_zz),
        inv_inertia_(Scalar(1) / params.inertia_xx, Scalar(1) / params.inertia_yy,
                     Scalar(1) / params.inertia_zz),
        rotor_inertia_(params.rotor_inertia) {}

  bool enabled() const noexcept { return mode_ != TorqueEstimation::kOff; }
  TorqueEstimation mode() const noexcept { return mode_; }
  /// The additive estimate δ̂ [rad/s²], body frame (kObserver; 0 otherwise).
  const Vector3<Scalar>& estimate() const noexcept { return estimate_; }
  /// κ̂ = I / I_real per axis (dimensionless); 1 unless kInertiaScale.
  const Vector3<Scalar>& effectiveness() const noexcept { return effectiveness_; }

  /// The torque the cascade applies for its attitude law's torque `law` [N m]:
  /// law − I δ̂ (kObserver), law / κ̂ per axis (kInertiaScale), law (kOff).
  Vector3<Scalar> corrected(const Vector3<Scalar>& law) const noexcept {
    switch (mode_) {
      case TorqueEstimation::kObserver:
        return law - inertia_.cwiseProduct(estimate_);
      case TorqueEstimation::kInertiaScale:
        return law.cwiseQuotient(effectiveness_);
      case TorqueEstimation::kOff:
        break;
    }
    return law;
  }

  /// Forgets everything (a new flight): δ̂ = 0, κ̂ = 1, the filters and the previous sample.
  void clear() noexcept {
    estimate_.setZero();
    effectiveness_.setOnes();
    filtered_ = Filtered{};
    filters_started_ = false;
    has_previous_ = false;
  }
  /// Forgets the previous sample and the filters (after a step that reported an error); the
  /// estimates are kept.
  void interrupt() noexcept {
    has_previous_ = false;
    filters_started_ = false;
  }

  /// One update from the sample of a successful step (see the file comment).
  void update(const AngularSample<Scalar>& s) noexcept {
    if (mode_ == TorqueEstimation::kOff) return;
    if (has_previous_) period_sample(s);
    previous_ = s;
    has_previous_ = true;
  }

 private:
  void period_sample(const AngularSample<Scalar>& s) noexcept {
    const Vector3<Scalar> mean_rate = Scalar(0.5) * (previous_.body_rate + s.body_rate);
    Vector3<Scalar> momentum = inertia_.cwiseProduct(mean_rate);
    momentum.z() += rotor_inertia_ * previous_.omega_r;
    const Vector3<Scalar> y = (s.body_rate - previous_.body_rate) * inv_period_ +
                              inv_inertia_.cwiseProduct(mean_rate.cross(momentum));
    const Vector3<Scalar> phi = inv_inertia_.cwiseProduct(previous_.torque);
    const bool guarded = previous_.guarded || s.guarded;
    if (mode_ == TorqueEstimation::kObserver) {
      if (guarded) return;
      const Vector3<Scalar> next = estimate_ + alpha_ * (Vector3<Scalar>(y - phi) - estimate_);
      if (all_finite(next)) estimate_ = next.cwiseMax(-bound_).cwiseMin(bound_);
      return;
    }
    // kInertiaScale: y, φ, z through the same second-order filter every valid period (they are
    // signals, not estimates); the gradient step only where no guard acted.
    Filtered next = filtered_;
    const Vector3<Scalar> z = previous_.reference_accel;
    if (filters_started_) {
      next.stage[0] += alpha_ * (y - next.stage[0]);
      next.stage[1] += alpha_ * (phi - next.stage[1]);
      next.stage[2] += alpha_ * (z - next.stage[2]);
      for (int j = 0; j < 3; ++j) next.out[j] += alpha_ * (next.stage[j] - next.out[j]);
    } else {
      next.stage[0] = next.out[0] = y;
      next.stage[1] = next.out[1] = phi;
      next.stage[2] = next.out[2] = z;
    }
    if (!all_finite(next.stage[0], next.stage[1], next.stage[2], next.out[0], next.out[1],
                    next.out[2])) {
      filters_started_ = false;
      return;
    }
    filtered_ = next;
    filters_started_ = true;
    if (guarded) return;
    const Vector3<Scalar>& fy = next.out[0];
    const Vector3<Scalar>& fphi = next.out[1];
    const Vector3<Scalar>& fz = next.out[2];
    Vector3<Scalar> kappa = effectiveness_;
    for (int i = 0; i < 3; ++i) {
      // A step along z changes the residual by −(step) φ_f: it reduces |ε| only where z_f and
      // φ_f agree in sign (in steady tracking they do; in a transient the feedback torque may
      // oppose the reference's).
      if (!(fz(i) * fphi(i) > Scalar(0))) continue;
      // The normalised residual, (κ − κ̂) φ_f z_f / (φ_0² + z_f²) when the model holds, is
      // clipped to ±1: what the model does not explain (a motor lag, a transient) moves κ̂ no
      // faster than γ.
      const Scalar residual = fy(i) - kappa(i) * fphi(i);
      const Scalar normalised = residual * fz(i) / (excitation2_ + fz(i) * fz(i));
      kappa(i) += scale_step_ * std::min(std::max(normalised, Scalar(-1)), Scalar(1));
    }
    if (!all_finite(kappa)) return;
    effectiveness_ = kappa.cwiseMax(min_effectiveness_).cwiseMin(max_effectiveness_);
  }

  TorqueEstimation mode_;
  Scalar alpha_;        ///< 1 − exp(−L dt)
  Scalar inv_period_;   ///< 1/dt [1/s]
  Scalar scale_step_;   ///< γ dt
  Scalar excitation2_;  ///< φ_0² [rad²/s⁴]
  Scalar bound_;        ///< max_angular_acceleration_estimate [rad/s²]
  Scalar min_effectiveness_;
  Scalar max_effectiveness_;
  Vector3<Scalar> inertia_;
  Vector3<Scalar> inv_inertia_;
  Scalar rotor_inertia_;
  Vector3<Scalar> estimate_ = Vector3<Scalar>::Zero();       ///< δ̂ [rad/s²]
  Vector3<Scalar> effectiveness_ = Vector3<Scalar>::Ones();  ///< κ̂
  /// y, φ, z [rad/s²] after the first stage and after both stages of the filter.
  struct Filtered {
    Vector3<Scalar> stage[3] = {Vector3<Scalar>::Zero(), Vector3<Scalar>::Zero(),
                                Vector3<Scalar>::Zero()};
    Vector3<Scalar> out[3] = {Vector3<Scalar>::Zero(), Vector3<Scalar>::Zero(),
                              Vector3<Scalar>::Zero()};
  };
  Filtered filtered_;
  bool filters_started_ = false;
  AngularSample<Scalar> previous_;
  bool has_previous_ = false;
};

}  // namespace quadctl
