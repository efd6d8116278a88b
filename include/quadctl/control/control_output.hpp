/// @file
/// What one control step produces, and the safe fallback every controller writes after an
/// error.
///
/// Frame and convention block: (u1..u4) are the collective thrust [N] along body +z and the
/// body torques about +x, +y, +z [N m]; rotor speeds [rad/s] in the "+" layout of
/// vehicle/rotor_map.hpp; reference Euler angles ZYX [rad]; world frame z up.
#pragma once

#include "quadctl/core/math.hpp"
#include "quadctl/core/status.hpp"
#include "quadctl/vehicle/parameters.hpp"
#include "quadctl/vehicle/rotor_map.hpp"

namespace quadctl {

/// The tracking errors of one step, per loop: the tracked quantity's error ("outer") and the
/// error of its rate against the rate the outer loop asks for ("inner").
/// Cascade: eqs. (7), (9), (19), (21), (27), (29) and their pitch and yaw counterparts.
/// Geometric controller: e_x, e_v (Lee et al. 2010) and e_R, e_Ω.
template <class Scalar>
struct TrackingErrors {
  Scalar altitude = Scalar(0);                         ///< e1 = z − z_d [m]; geometric: e_x,z
  Scalar altitude_rate = Scalar(0);                    ///< e2 = ż − x̄6 [m/s]; geometric: e_v,z
  Vector2<Scalar> position = Vector2<Scalar>::Zero();  ///< e3 = (x, y) − (x_d, y_d) [m]
  Vector2<Scalar> velocity = Vector2<Scalar>::Zero();  ///< e4 = (ẋ, ẏ) − V̄ [m/s]; geometric: e_v
  /// (e7, e9, e11) = Θ − Θ_d (yaw wrapped) [rad]; geometric SO(3) law: e_R (body) [rad].
  Vector3<Scalar> attitude = Vector3<Scalar>::Zero();
  /// (e8, e10, e12) = Θ̇ − (x̄8, x̄10, x̄12) [rad/s]; geometric SO(3) law: e_Ω (body) [rad/s].
  Vector3<Scalar> attitude_rate = Vector3<Scalar>::Zero();

  /// (e1, e2, e3x, e3y, e4x, e4y, e7, e8, e9, e10, e11, e12): Section III's order, as the CSV
  /// writes them.
  Eigen::Matrix<Scalar, 12, 1> packed() const noexcept {
    Eigen::Matrix<Scalar, 12, 1> v;
    v << altitude, altitude_rate, position.x(), position.y(), velocity.x(), velocity.y(),
        attitude.x(), attitude_rate.x(), attitude.y(), attitude_rate.y(), attitude.z(),
        attitude_rate.z();
    return v;
  }
  bool is_finite() const noexcept {
    return all_finite(position, velocity, attitude, attitude_rate, altitude, altitude_rate);
  }
};

/// Everything one control step produces.
template <class Scalar>
struct ControlOutput {
  /// (u1, u2, u3, u4) that the commanded rotor speeds really give [N, N m]: the achieved
  /// wrench, after the rotor saturation.
  Vector4<Scalar> achieved_input = Vector4<Scalar>::Zero();
  /// (u1..u4) the laws asked for, before rotor saturation.
  Vector4<Scalar> requested_input = Vector4<Scalar>::Zero();
  /// Rotor speeds to command [rad/s], within the rotor limits (all zero, motors off, after
  /// kInvalidConfiguration: the limits themselves may be unusable then).
  Vector4<Scalar> rotor_speed = Vector4<Scalar>::Zero();
  /// Ωr of those rotor speeds [rad/s].
  Scalar omega_r = Scalar(0);
  /// Reference Euler angles (φ_d, θ_d, ψ_d) used by the attitude loop [rad].
  Vector3<Scalar> reference_euler = Vector3<Scalar>::Zero();
  /// Their first derivatives [rad/s].
  Vector3<Scalar> reference_euler_rate = Vector3<Scalar>::Zero();
  /// Their second derivatives [rad/s²].
  Vector3<Scalar> reference_euler_accel = Vector3<Scalar>::Zero();
  /// The tracking errors of every loop.
  TrackingErrors<Scalar> errors;
  /// Commanded acceleration (a_x, a_y, a_z) [m/s²], after the tilt limit.
  Vector3<Scalar> commanded_accel = Vector3<Scalar>::Zero();
  /// ũ1 = g + a_z, eq. (14), after its floor [m/s²].
  Scalar collective_accel = Scalar(0);
  /// Every guard that acted and every error.
  Status status;

  /// True when every numeric field is finite (one reduction, one comparison).
  bool is_finite() const noexcept {
    return all_finite(achieved_input, requested_input, rotor_speed, reference_euler,
                      reference_euler_rate, reference_euler_accel, errors.position, errors.velocity,
                      errors.attitude, errors.attitude_rate, commanded_accel, omega_r,
                      collective_accel, errors.altitude, errors.altitude_rate);
  }
};

using ControlOutputd = ControlOutput<double>;
using ControlOutputf = ControlOutput<float>;

namespace detail {

/// The documented fallback after an error flag: level hover thrust m g, zero torques, the
/// hover rotor speeds of the controller's mixer (within the limits), zero commanded
/// acceleration. The status is kept.
template <class Scalar, class Mixer>
Status write_hover_fallback(const QuadrotorParameters<Scalar>& params, const Mixer& mixer,
                            ControlOutput<Scalar>& out) noexcept {
  const Vector4<Scalar> hover(params.mass * params.gravity, Scalar(0), Scalar(0), Scalar(0));
  const RotorCommand<Scalar> rotors = mixer.mix(params, hover);
  out.requested_input = hover;
  out.achieved_input = rotors.achieved.u;
  out.rotor_speed = rotors.speed;
  out.omega_r = rotors.achieved.omega_r;
  out.collective_accel = params.gravity;
  out.commanded_accel.setZero();
  return out.status;
}

/// The step every controller shares around its law: an invalid configuration gives the
/// all-zero output with kInvalidConfiguration (no fallback can be trusted then); a non-finite
/// state or reference gives the hover fallback with its flag; otherwise `compute()` writes every
/// field of `out` (only the status is reset: no zero-fill in the per-step path), and a
/// non-finite result gives the fallback with kNonFiniteCommand, after `on_non_finite()` has let
/// the controller clear any internal state the result may have poisoned.
template <class Scalar, class Mixer, class Compute, class OnNonFinite>
Status guarded_step(bool configuration_valid, bool state_finite, bool reference_finite,
                    const QuadrotorParameters<Scalar>& params, const Mixer& mixer,
                    ControlOutput<Scalar>& out, Compute&& compute,
                    OnNonFinite&& on_non_finite) noexcept {
  if (!configuration_valid) {
    out = ControlOutput<Scalar>{};
    out.status.set(StatusFlag::kInvalidConfiguration);
    return out.status;
  }
  if (!state_finite || !reference_finite) {
    out = ControlOutput<Scalar>{};
    if (!state_finite) out.status.set(StatusFlag::kNonFiniteState);
    if (!reference_finite) out.status.set(StatusFlag::kNonFiniteReference);
    return write_hover_fallback(params, mixer, out);
  }
  out.status = Status{};
  compute();
  if (!out.is_finite() || out.status.has(StatusFlag::kNonFiniteCommand)) {
    on_non_finite();
    const Status kept = out.status;
    out = ControlOutput<Scalar>{};
    out.status = kept;
    out.status.set(StatusFlag::kNonFiniteCommand);
    return write_hover_fallback(params, mixer, out);
  }
  return out.status;
}

}  // namespace detail

}  // namespace quadctl
