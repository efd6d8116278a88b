/// @file
/// Translational disturbance estimation of the cascade's altitude and position loops
/// (EstimationConfig, ForceEstimation in control/controller_config.hpp): integral action or a
/// disturbance observer from the velocity, with the thrust-scale (mass) reading of the vertical
/// estimate, bounds and anti-windup.
///
/// Frame and convention block
/// - World frame E, z up; SI units. The model the estimate completes is
///   ẍ = (1/θ) R e_z u1 / m − g e_z + d, with m the controller's (nominal) mass, d the
///   unmodelled acceleration [m/s²] (an external force F gives d = F / m_real; without the thrust
///   scale a mass error (1 + F_m) m gives d = −F_m g at hover) and θ the thrust scale (m_real / m
///   for a mass error; 1 when not estimated).
/// - The estimate (d̂, θ̂) enters the cascade as: commanded acceleration A − d̂ (horizontal, and
///   vertical when d̂_z is additive), thrust u1 = θ̂ m ũ1 / (cos φ cos θ), predicted acceleration
///   R e_z u1 / (θ̂ m) + d̂ (control/cascade_controller.hpp).
/// - Timing: update() runs after each successful step k with that step's sample; the estimate it
///   gives is used from step k + 1 on. Integral: d̂ += k_I e_k dt. Observer: the period
///   [t_{k−1}, t_k] with the thrust of step k − 1 (needs the previous sample).
/// - Anti-windup: no update from a step whose status had a guard act (Status::guard_acted(): the
///   reference tilt limit, the ũ1 floor, the tilt-compensation limit, a rotor saturation, the
///   attitude domain), nor, for the observer, from a period whose command was guarded; every
///   component is clamped to its bound (EstimationConfig::max_acceleration_estimate,
///   max_thrust_scale_error). A step that reports an error (non-finite state, reference or
///   command) updates nothing and breaks the observer's chain of samples; an update whose
///   result would not be finite is dropped. The estimate is therefore always finite.
/// - Fixed-size, no heap, every function noexcept.
#pragma once

#include "quadctl/control/controller_config.hpp"
#include "quadctl/core/math.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace quadctl {

/// Whether the thrust-scale reading of the vertical estimate (EstimationConfig::thrust_scale)
/// applies to a position law: a law whose thrust vector is exact under the model, so that a
/// vertical residual can only come from the vehicle (mass, thrust factor, a vertical force) and
/// not from the law itself. That is the tilt-compensated thrust u1 = m ũ1 / (cos φ cos θ)
/// (L::kCompensatesTilt): true for the state transformation; false for the SAA, whose thrust
/// m (g + a_z) sags by (1 − cos φ cos θ)(g + a_z) at every tilt, a sag a thrust scale would
/// misread as a mass error and then apply to the horizontal command too. A new law specialises
/// this trait if the rule does not fit it.
template <class PositionLaw>
struct estimates_thrust_scale : std::integral_constant<bool, PositionLaw::kCompensatesTilt> {};

/// What one control step gives the translational estimator.
template <class Scalar>
struct ForceSample {
  Vector3<Scalar> error = Vector3<Scalar>::Zero();     ///< e = P − P_d (measured) [m]
  Vector3<Scalar> velocity = Vector3<Scalar>::Zero();  ///< measured Ṗ [m/s]
  /// R e_z at the step's (measured) attitude.
  Vector3<Scalar> thrust_direction = Vector3<Scalar>::UnitZ();
  /// The achieved collective thrust over the nominal mass, u1 / m [m/s²].
  Scalar thrust_accel = Scalar(0);
  /// The step's status had a guard act.
  bool guarded = false;
};

/// The translational estimate (d̂, θ̂) of ForceEstimation::kIntegral or kObserver.
template <class Scalar>
class ForceEstimator {
 public:
  /// `thrust_scale_applies`: estimates_thrust_scale<PositionLaw>::value; the thrust scale is
  /// estimated when it and EstimationConfig::thrust_scale are both true. `gravity` [m/s²] and
  /// `period` [s] positive (validated upstream).
  ForceEstimator(const EstimationConfig<Scalar>& c, Scalar gravity, Scalar period,
                 bool thrust_scale_applies) noexcept
      : mode_(c.force),
        thrust_scale_(c.force != ForceEstimation::kOff && c.thrust_scale && thrust_scale_applies),
        integral_step_(c.integral_gain * period),
        integral_gain_(c.integral_gain),
        alpha_(Scalar(1) - std::exp(-c.force_observer_bandwidth * period)),
        inv_period_(Scalar(1) / period),
        gravity_(gravity),
        inv_gravity_(Scalar(1) / gravity),
        bound_(c.max_acceleration_estimate),
        min_scale_(Scalar(1) - c.max_thrust_scale_error),
        max_scale_(Scalar(1) + c.max_thrust_scale_error) {}

  bool enabled() const noexcept { return mode_ != ForceEstimation::kOff; }
  ForceEstimation mode() const noexcept { return mode_; }
  /// True when the vertical estimate is read as the thrust scale θ̂ (d̂_z then stays 0).
  bool estimates_thrust_scale() const noexcept { return thrust_scale_; }

  /// d̂ [m/s²], world frame; z is 0 when the thrust scale is estimated.
  const Vector3<Scalar>& acceleration() const noexcept { return estimate_; }
  /// θ̂ (dimensionless); 1 when not estimated.
  Scalar thrust_scale() const noexcept { return scale_; }

  /// First time derivative of d̂ for the command's jet: k_I e for the integral (z only when
  /// d̂_z is additive), zero for the observer (its estimate is taken as constant).
  Vector3<Scalar> acceleration_rate(const Vector3<Scalar>& error) const noexcept {
    return jet(error);
  }
  /// Second time derivative of d̂: k_I ė for the integral, zero for the observer.
  Vector3<Scalar> acceleration_accel(const Vector3<Scalar>& error_rate) const noexcept {
    return jet(error_rate);
  }

  /// Forgets everything: d̂ = 0, θ̂ = 1, no previous sample (a new flight).
  void clear() noexcept {
    estimate_.setZero();
    scale_ = Scalar(1);
    has_previous_ = false;
  }
  /// Forgets the previous sample only (after a step that reported an error: the observer must not
  /// difference across it). The estimate is kept.
  void interrupt() noexcept { has_previous_ = false; }

  /// One update from the sample of a successful step (see the file comment).
  void update(const ForceSample<Scalar>& s) noexcept {
    if (mode_ == ForceEstimation::kIntegral) {
      if (!s.guarded) integrate(s.error);
    } else if (mode_ == ForceEstimation::kObserver) {
      if (has_previous_ && !previous_.guarded && !s.guarded) observe(s);
      previous_ = s;
      has_previous_ = true;
    }
  }

 private:
  Vector3<Scalar> jet(const Vector3<Scalar>& v) const noexcept {
    if (mode_ != ForceEstimation::kIntegral) return Vector3<Scalar>::Zero();
    Vector3<Scalar> out = integral_gain_ * v;
    if (thrust_scale_) out.z() = Scalar(0);
    return out;
  }

  // d̂ += k_I e dt; with the thrust scale, θ̂ = 1 − d̂_z / g, i.e. θ̂ −= k_I e_z dt / g.
  void integrate(const Vector3<Scalar>& e) noexcept {
    Vector3<Scalar> next = estimate_ + integral_step_ * e;
    Scalar scale = scale_;
    if (thrust_scale_) {
      scale = scale_ - integral_step_ * e.z() * inv_gravity_;
      next.z() = Scalar(0);
    }
    commit(next, scale);
  }

  // Period [t_{k−1}, t_k] with the thrust of step k − 1 held and the direction taken as the mean
  // of the two ends (trapezoid: the horizontal thrust rotates with the reference, and the
  // one-sided direction would lag it by half a period).
  void observe(const ForceSample<Scalar>& s) noexcept {
    const Vector3<Scalar> thrust = (previous_.thrust_accel * Scalar(0.5)) *
                                   Vector3<Scalar>(previous_.thrust_direction + s.thrust_direction);
    const Vector3<Scalar> measured = (s.velocity - previous_.velocity) * inv_period_;
    Vector3<Scalar> model = thrust / scale_ + estimate_;
    model.z() -= gravity_;
    const Vector3<Scalar> residual = measured - model;
    Vector3<Scalar> next = estimate_ + alpha_ * residual;
    Scalar scale = scale_;
    if (thrust_scale_) {
      next.z() = Scalar(0);
      // a_z = p c_z − g with p = 1/θ: p̂ += α ε_z / c_z, so that p̂ − p decays by (1 − α) per
      // period. Only well away from free fall (c_z ≥ g/2), where ε_z/c_z is informative.
      if (thrust.z() >= Scalar(0.5) * gravity_) {
        const Scalar p = Scalar(1) / scale_ + alpha_ * residual.z() / thrust.z();
        scale = Scalar(1) / p;
      }
    }
    commit(next, scale);
  }

  // Clamps and stores the candidate if it is finite (a clamp would pass a NaN through).
  void commit(const Vector3<Scalar>& next, Scalar scale) noexcept {
    if (!all_finite(next, scale)) return;
    estimate_ = next.cwiseMax(-bound_).cwiseMin(bound_);
    scale_ = std::min(std::max(scale, min_scale_), max_scale_);
  }

  ForceEstimation mode_;
  bool thrust_scale_;
  Scalar integral_step_;  ///< k_I dt [1/s²]
  Scalar integral_gain_;  ///< k_I [1/s³]
  Scalar alpha_;          ///< 1 − exp(−L dt)
  Scalar inv_period_;     ///< 1/dt [1/s]
  Scalar gravity_;        ///< g [m/s²]
  Scalar inv_gravity_;    ///< 1/g [s²/m]
  Scalar bound_;          ///< max_acceleration_estimate [m/s²]
  Scalar min_scale_;
  Scalar max_scale_;
  Vector3<Scalar> estimate_ = Vector3<Scalar>::Zero();  ///< d̂ [m/s²]
  Scalar scale_ = Scalar(1);                            ///< θ̂
  ForceSample<Scalar> previous_;
  bool has_previous_ = false;
};

}  // namespace quadctl
