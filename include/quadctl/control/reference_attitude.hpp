/// @file
/// Reference roll and pitch from a commanded acceleration by the exact state transformation
/// (eqs. (14)–(25)), with the analytic first and second time derivatives that the attitude loop
/// needs (docs/errata.md E6.3); the tools the other references share (ValueRateAccel, the yaw
/// rotation, the tilt limit on a ratio). The small-angle reference of the paper's baseline is in
/// paper/small_angle_law.hpp.
///
/// Frame and convention block
/// - World frame E, z up; ZYX Euler angles; the commanded acceleration is
///   A = (a_x, a_y, ũ1 − g) with ũ1 = T1 u1 = g + a_z (eq. (14)).
/// - Horizontal rotation by yaw: M(ψ) = [[cψ, sψ], [sψ, −cψ]], so T2 = ũ1 M(ψ) (eq. (18)).
///   M is symmetric and M² = I, hence T2⁻¹ = M(ψ)/ũ1 for every ψ: yaw is unrestricted.
#pragma once

#include "quadctl/core/fast_trig.hpp"
#include "quadctl/core/math.hpp"
#include "quadctl/core/status.hpp"

#include <limits>

namespace quadctl {

/// A quantity with its first and second time derivatives.
template <class T>
struct ValueRateAccel {
  T value;
  T rate;
  T accel;
};

/// Reference roll and pitch with their derivatives.
template <class Scalar>
struct ReferenceAttitude {
  Vector2<Scalar> angle = Vector2<Scalar>::Zero();  ///< (φ_d, θ_d) [rad]
  Vector2<Scalar> rate = Vector2<Scalar>::Zero();   ///< (φ̇_d, θ̇_d) [rad/s]
  Vector2<Scalar> accel = Vector2<Scalar>::Zero();  ///< (φ̈_d, θ̈_d) [rad/s²]
  /// The horizontal acceleration actually used (after the tilt limit) [m/s²].
  Vector2<Scalar> horizontal_accel = Vector2<Scalar>::Zero();
  /// kReferenceTiltLimited when the tilt limit acted (these derivatives are then zero: the
  /// limited reference is a fallback, not a trajectory to feed forward; a command filter
  /// downstream still differentiates the limited angles it is given).
  Status status;
};

namespace detail {

/// h = M(ψ) a and its first two derivatives, for a(t) and ψ(t) given as jets.
/// With M' = dM/dψ = [[−sψ, cψ], [cψ, sψ]] and M'' = −M:
/// ḣ = M ȧ + ψ̇ M' a,  ḧ = M ä + 2ψ̇ M' ȧ + ψ̈ M' a − ψ̇² M a.
/// s = sin ψ and c = cos ψ are given: the controller has them already (one sin/cos per step).
template <class Scalar>
ValueRateAccel<Vector2<Scalar>> rotate_by_yaw(const ValueRateAccel<Vector2<Scalar>>& a,
                                              const ValueRateAccel<Scalar>& yaw, Scalar s,
                                              Scalar c) noexcept {
  // Written out per coefficient (M a = (c a_x + s a_y, s a_x − c a_y),
  // M' a = (−s a_x + c a_y, c a_x + s a_y)): the same operations in the same order as the 2×2
  // products, without building the matrices.
  const Scalar ax = a.value.x(), ay = a.value.y();
  const Scalar rx = a.rate.x(), ry = a.rate.y();
  const Scalar ma_x = c * ax + s * ay;
  const Scalar ma_y = s * ax - c * ay;
  const Scalar dma_x = -s * ax + c * ay;
  const Scalar dma_y = c * ax + s * ay;
  const Scalar dmr_x = -s * rx + c * ry;
  const Scalar dmr_y = c * rx + s * ry;
  const Scalar two_rate = Scalar(2) * yaw.rate;
  const Scalar rate2 = yaw.rate * yaw.rate;
  ValueRateAccel<Vector2<Scalar>> h;
  h.value = Vector2<Scalar>(ma_x, ma_y);
  h.rate =
      Vector2<Scalar>((c * rx + s * ry) + yaw.rate * dma_x, (s * rx - c * ry) + yaw.rate * dma_y);
  h.accel = Vector2<Scalar>(
      (((c * a.accel.x() + s * a.accel.y()) + two_rate * dmr_x) + yaw.accel * dma_x) - rate2 * ma_x,
      (((s * a.accel.x() - c * a.accel.y()) + two_rate * dmr_y) + yaw.accel * dma_y) -
          rate2 * ma_y);
  return h;
}

template <class Scalar>
ValueRateAccel<Vector2<Scalar>> rotate_by_yaw(const ValueRateAccel<Vector2<Scalar>>& a,
                                              const ValueRateAccel<Scalar>& yaw) noexcept {
  const SinCos<Scalar> sc(yaw.value);
  return rotate_by_yaw(a, yaw, sc.s, sc.c);
}

/// f = atan(x) with its derivatives for a jet x.
template <class Scalar>
ValueRateAccel<Scalar> atan_with_derivatives(const ValueRateAccel<Scalar>& x) noexcept {
  const Scalar d = Scalar(1) / (Scalar(1) + x.value * x.value);
  const Scalar rate = x.rate * d;
  const Scalar accel = x.accel * d - Scalar(2) * x.value * x.rate * rate * d;
  return {detail::arctan(x.value), rate, accel};
}

/// x = a / u with |x| ≤ limit, direction kept; true when the limit acted. `a` finite, u > 0
/// with 1/u = inv_u finite, `limit` positive. The usual case is one product and the squared
/// norm; where a/u or its square would overflow (a near the largest float, u small), |a|/u is
/// compared through the largest component and a direction of infinity norm 1.
template <class Scalar>
bool limit_ratio(const Vector2<Scalar>& a, Scalar u, Scalar inv_u, Scalar limit,
                 Vector2<Scalar>& x) noexcept {
  x = a * inv_u;
  const Scalar norm2 = x.squaredNorm();
  const Scalar limit2 = limit * limit;
  if (std::isfinite(norm2) && std::isfinite(limit2) &&
      limit2 >= std::numeric_limits<Scalar>::min()) {
    if (!(norm2 > limit2)) return false;
    x = (x / std::sqrt(norm2)) * limit;
    return true;
  }
  const Scalar largest = std::max(std::abs(a.x()), std::abs(a.y()));
  if (!(largest > Scalar(0))) return false;
  const Vector2<Scalar> direction = a / largest;  // |direction|∞ = 1, |direction| ∈ [1, √2]
  const Scalar direction_norm = std::sqrt(direction.squaredNorm());
  // |a|/u = (largest/u)·|direction| > limit ⇔ largest/u > limit/|direction| (largest/u may be
  // +inf: then the limit acts).
  if (!(largest / u > limit / direction_norm)) return false;
  x = direction * (limit / direction_norm);
  return true;
}

/// quadctl::state_transformation_reference with sin ψ, cos ψ and tan(max_tilt) given, so that
/// the controller computes each once (per step, and per configuration).
template <class Scalar>
ReferenceAttitude<Scalar> state_transformation_reference(ValueRateAccel<Vector2<Scalar>> a,
                                                         const ValueRateAccel<Scalar>& collective,
                                                         const ValueRateAccel<Scalar>& yaw,
                                                         Scalar sin_yaw, Scalar cos_yaw,
                                                         Scalar tan_max_tilt) noexcept {
  ReferenceAttitude<Scalar> out;
  const Scalar u = collective.value;
  // x = a / ũ1 (the tangent of the thrust tilt, as a vector) and its derivatives:
  // ẋ = (ȧ − x U̇)/U, ẍ = (ä − 2 ẋ U̇ − x Ü)/U. The tilt limit acts on x itself, |x| ≤ tan(max
  // tilt), never on a product ũ1 tan(max tilt) that could overflow; and x is formed before the
  // yaw rotation, so that no intermediate exceeds tan(max tilt) (M(ψ) a could overflow and give
  // ±π/2).
  const Scalar inv_u = Scalar(1) / u;
  const Scalar cu1 = collective.rate;
  const Scalar cu2 = collective.accel;
  ValueRateAccel<Vector2<Scalar>> x;
  const bool limited = detail::limit_ratio(a.value, u, inv_u, tan_max_tilt, x.value);
  if (limited) {
    out.status.set(StatusFlag::kReferenceTiltLimited);
    // The limited acceleration ũ1 x; beyond the floating range only for a command near the
    // largest float, where this diagnostic is held at ±max (the angles above are exact).
    const Scalar max = std::numeric_limits<Scalar>::max();
    out.horizontal_accel = (x.value * u).cwiseMax(-max).cwiseMin(max);
  } else {
    out.horizontal_accel = a.value;
  }
  x.rate = (a.rate - x.value * cu1) * inv_u;
  x.accel = ((a.accel - (Scalar(2) * cu1) * x.rate) - cu2 * x.value) * inv_u;
  // u_p = M(ψ) x, eqs. (18), (22).
  const ValueRateAccel<Vector2<Scalar>> h = detail::rotate_by_yaw(x, yaw, sin_yaw, cos_yaw);
  const Scalar p = h.value.x();
  const Scalar q = h.value.y();
  Scalar dp = h.rate.x();
  Scalar dq = h.rate.y();
  Scalar ddp = h.accel.x();
  Scalar ddq = h.accel.y();
  if (limited) {
    dp = dq = ddp = ddq = Scalar(0);
  }
  // θ_d = atan(u11), eq. (25).
  const ValueRateAccel<Scalar> pitch =
      detail::atan_with_derivatives(ValueRateAccel<Scalar>{p, dp, ddp});
  // φ_d = atan(u22 cos θ_d) with cos θ_d = w = (1 + u11²)^(−1/2), eq. (25):
  // ẇ = −u11 u̇11 w³, ẅ = −(u̇11² + u11 ü11) w³ + 3 u11² u̇11² w⁵.
  const Scalar w = Scalar(1) / std::sqrt(Scalar(1) + p * p);
  const Scalar w3 = w * w * w;
  const Scalar dw = -p * dp * w3;
  const Scalar ddw = -(dp * dp + p * ddp) * w3 + Scalar(3) * p * p * dp * dp * w3 * w * w;
  const ValueRateAccel<Scalar> s{q * w, dq * w + q * dw, ddq * w + Scalar(2) * dq * dw + q * ddw};
  const ValueRateAccel<Scalar> roll = detail::atan_with_derivatives(s);
  out.angle = Vector2<Scalar>(roll.value, pitch.value);
  out.rate = Vector2<Scalar>(roll.rate, pitch.rate);
  out.accel = Vector2<Scalar>(roll.accel, pitch.accel);
  return out;
}

}  // namespace detail

/// Exact state transformation: reference roll and pitch that make the thrust ũ1-scaled
/// direction produce the commanded horizontal acceleration a for the current yaw.
///
/// u_p = T2⁻¹ a = M(ψ) a / ũ1 (eq. (22) with eq. (18)), θ_d = atan(u11),
/// φ_d = atan(u22 / sec θ_d) (eq. (25)). Putting these angles into eq. (15) with
/// u1 = m ũ1 /(cφ cθ) reproduces a exactly.
/// Derivatives: chain rule through the same equations. Requires ũ1 > 0 (the caller's
/// ũ1 floor guarantees it).
/// @note See Eqs. (14)–(18), (22), (25).
template <class Scalar>
ReferenceAttitude<Scalar> state_transformation_reference(ValueRateAccel<Vector2<Scalar>> a,
                                                         const ValueRateAccel<Scalar>& collective,
                                                         const ValueRateAccel<Scalar>& yaw,
                                                         Scalar max_tilt) noexcept {
  const SinCos<Scalar> sc(yaw.value);
  return detail::state_transformation_reference(a, collective, yaw, sc.s, sc.c, std::tan(max_tilt));
}

}  // namespace quadctl
