/// @file
/// The paper's baseline: PD position control with the small-angle assumption (SAA,
/// docs/scenarios-and-metrics.md S5), as a position law of the cascade, and its controller.
///
/// Frame and convention block: world frame E, z up; ZYX Euler angles; SI units. The SAA takes
/// cos φ cos θ ≈ 1 (no tilt compensation of the thrust) and θ_d, φ_d linear in the commanded
/// horizontal acceleration.
#pragma once

#include "quadctl/control/cascade_controller.hpp"
#include "quadctl/control/controller_config.hpp"
#include "quadctl/control/position/position_command.hpp"
#include "quadctl/control/reference_attitude.hpp"

#include <limits>

namespace quadctl {

namespace detail {

/// quadctl::small_angle_reference with sin ψ and cos ψ given.
template <class Scalar>
ReferenceAttitude<Scalar> small_angle_reference(ValueRateAccel<Vector2<Scalar>> a,
                                                const ValueRateAccel<Scalar>& yaw, Scalar sin_yaw,
                                                Scalar cos_yaw, Scalar gravity,
                                                Scalar max_tilt) noexcept {
  ReferenceAttitude<Scalar> out;
  // x = a / g, limited to |x| ≤ max tilt on the ratio itself (g · max tilt could overflow or be
  // subnormal for extreme g), then (θ_d, φ_d) = M(ψ) x.
  const Scalar inv_g = Scalar(1) / gravity;
  ValueRateAccel<Vector2<Scalar>> x;
  const bool limited = detail::limit_ratio(a.value, gravity, inv_g, max_tilt, x.value);
  if (limited) {
    out.status.set(StatusFlag::kReferenceTiltLimited);
    const Scalar max = std::numeric_limits<Scalar>::max();
    out.horizontal_accel = (x.value * gravity).cwiseMax(-max).cwiseMin(max);
    x.rate.setZero();
    x.accel.setZero();
  } else {
    out.horizontal_accel = a.value;
    x.rate = a.rate * inv_g;
    x.accel = a.accel * inv_g;
  }
  const ValueRateAccel<Vector2<Scalar>> h = detail::rotate_by_yaw(x, yaw, sin_yaw, cos_yaw);
  out.angle = Vector2<Scalar>(h.value.y(), h.value.x());
  if (!limited) {
    out.rate = Vector2<Scalar>(h.rate.y(), h.rate.x());
    out.accel = Vector2<Scalar>(h.accel.y(), h.accel.x());
  }
  return out;
}

}  // namespace detail

/// Small-angle assumption (SAA, docs/scenarios-and-metrics.md S5): θ_d = (a_x cψ + a_y sψ)/g,
/// φ_d = (a_x sψ − a_y cψ)/g, i.e. (θ_d, φ_d) = M(ψ) a / g; derivatives by the same linear map.
/// The tilt limit bounds |a|/g, hence both |φ_d| and |θ_d|.
template <class Scalar>
ReferenceAttitude<Scalar> small_angle_reference(ValueRateAccel<Vector2<Scalar>> a,
                                                const ValueRateAccel<Scalar>& yaw, Scalar gravity,
                                                Scalar max_tilt) noexcept {
  const SinCos<Scalar> sc(yaw.value);
  return detail::small_angle_reference(a, yaw, sc.s, sc.c, gravity, max_tilt);
}

/// PD position control with the small-angle assumption (SAA), docs/scenarios-and-metrics.md S5.
struct SmallAngleLaw {
  static constexpr const char* kName = "saa-pd";
  /// u1 = m (g + a_z): cos φ cos θ ≈ 1.
  static constexpr bool kCompensatesTilt = false;

  /// a_c = P̈_d − k_p e − k_d ė with its derivatives per the option; the errors reported are
  /// those of eqs. (19), (21) with k3.
  template <class Scalar>
  static HorizontalCommand<Scalar> horizontal_command(
      const ControllerConfig<Scalar>& c, const HorizontalLoopInput<Scalar>& in) noexcept {
    HorizontalCommand<Scalar> out;
    out.terms = {
        in.error, Vector2<Scalar>(in.error_rate + c.gains.k3 * in.error),
        Vector2<Scalar>(in.reference_accel - c.pd.kp * in.error - c.pd.kd * in.error_rate)};
    out.accel = detail::pd_command_jet(c.pd.kp, c.pd.kd, out.terms.command, in, c.derivatives);
    return out;
  }
  /// SAA reference roll and pitch (see small_angle_reference), sin ψ and cos ψ precomputed.
  template <class Scalar>
  static ReferenceAttitude<Scalar> reference(const ValueRateAccel<Vector2<Scalar>>& a,
                                             const ValueRateAccel<Scalar>& /*collective*/,
                                             const ValueRateAccel<Scalar>& yaw, Scalar sin_yaw,
                                             Scalar cos_yaw, Scalar gravity, Scalar max_tilt,
                                             Scalar /*tan_max_tilt*/) noexcept {
    return detail::small_angle_reference(a, yaw, sin_yaw, cos_yaw, gravity, max_tilt);
  }
  template <class Scalar>
  static Scalar thrust(Scalar mass, Scalar collective, Scalar /*tilt_cosine*/) noexcept {
    return mass * collective;
  }
};

/// The paper's baseline: PD position control with the small-angle assumption, Euler
/// backstepping attitude; the "+" rotor map unless another mixer is given.
template <class Scalar, class Mixer = PlusRotorMixer<Scalar>>
using SmallAnglePdController =
    CascadeController<Scalar, SmallAngleLaw, EulerBacksteppingAttitude, Mixer>;
using SmallAnglePdControllerd = SmallAnglePdController<double>;
using SmallAnglePdControllerf = SmallAnglePdController<float>;

}  // namespace quadctl
