/// @file
/// Differential flatness of the quadrotor: from a thrust vector per mass and its first two
/// time derivatives (for a reference: acceleration, jerk and snap) and the yaw with its first
/// two derivatives, to the attitude R_d, the collective thrust per mass c, the body angular
/// rate Ω_d and the body angular acceleration Ω̇_d that fly it exactly.
///
/// Frame and convention block
/// - World frame E: z up, gravity −g e_z. Body frame B: the rotors push along body +z.
/// - R maps body to world. Its columns are the body axes in E: b1 = R e_x, b2 = R e_y,
///   b3 = R e_z. ZYX Euler angles: R = Rz(ψ) Ry(θ) Rx(φ) (geometry/rotation.hpp).
/// - Ω = (p, q, r) is the body-frame angular velocity [rad/s]: Ṙ = R Ω̂, with
///   Ω̂ = hat(Ω) the skew matrix (Ω̂ v = Ω × v) and vee(hat(Ω)) = Ω.
/// - Translational dynamics (the translational part of eq. (3), and of eqs. (1)–(2)):
///   P̈ = c b3 − g e_z with c = u1/m [m/s²]. Hence the thrust vector per mass
///   t = P̈_d + g e_z = c b3 fixes b3 = t/|t| and c = |t| (Mellinger & Kumar, ICRA 2011;
///   Lee, Leok & McClamroch, CDC 2010, with z up here).
/// - Heading: x_c = Rz(ψ) e_x = (cos ψ, sin ψ, 0), y_c = Rz(ψ) e_y = (−sin ψ, cos ψ, 0).
///
/// Construction of b1 (ZYX-consistent). For every ZYX rotation, b1 = Rz(ψ) Ry(θ) e_x is
/// perpendicular to y_c = Rz(ψ) e_y. So b1 = (y_c × b3)/|y_c × b3| and b2 = b3 × b1. Then
/// b1 · x_c = b3 · (x_c × y_c)/n = b3_z/n with n = |y_c × b3| = b2 · y_c, so whenever the
/// thrust points up (b3_z > 0) the horizontal projection of b1 points along +x_c: the ZYX
/// yaw atan2(R_21, R_11) of R_d equals ψ exactly (mod 2π) and its pitch lies in (−π/2, π/2).
/// (The other common choice, Gram-Schmidt of x_c against b3, does not keep the ZYX yaw.)
///
/// Singular cases (flag FlatAttitude::singular; every output stays finite for finite input):
/// - |t| ≤ flat_min_thrust_per_mass() (free fall): b3 = e_z is kept, p = q = ṗ = q̇ = 0.
/// - n = |y_c × b3| ≤ flat_min_heading_norm() (b3 along ±y_c, i.e. roll ±90°): b1 = x_c, r = ṙ = 0.
/// Both are outside the controllers' domain: their tilt limit keeps b3_z ≥ cos(60°) by default.
#pragma once

#include "quadctl/core/fast_trig.hpp"
#include "quadctl/core/math.hpp"
#include "quadctl/trajectory/trajectory_sample.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace quadctl {

/// Skew matrix of v: hat(v) w = v × w. Invariant: hat(v)ᵀ = −hat(v).
template <class Scalar>
Matrix3<Scalar> hat(const Vector3<Scalar>& v) noexcept {
  Matrix3<Scalar> m;
  m << Scalar(0), -v.z(), v.y(),  //
      v.z(), Scalar(0), -v.x(),   //
      -v.y(), v.x(), Scalar(0);
  return m;
}

/// Inverse of hat for a skew matrix: vee(hat(v)) = v. For a non-skew matrix M this is the
/// vee of its skew part, vee((M − Mᵀ)/2).
template <class Scalar>
Vector3<Scalar> vee(const Matrix3<Scalar>& m) noexcept {
  return Vector3<Scalar>(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) / Scalar(2);
}

/// The flat outputs' attitude, thrust and angular motion.
template <class Scalar>
struct FlatAttitude {
  /// R_d, body → world. Columns b1, b2, b3 (see the file's construction). Always orthonormal
  /// with det +1 (to rounding).
  Matrix3<Scalar> rotation = Matrix3<Scalar>::Identity();
  /// c = |t|, collective thrust per mass [m/s²] (u1 = m c).
  Scalar thrust_per_mass = Scalar(0);
  /// ċ = b3 · ṫ [m/s³].
  Scalar thrust_per_mass_rate = Scalar(0);
  /// c̈ = b3 · ẗ + c (p² + q²) [m/s⁴].
  Scalar thrust_per_mass_accel = Scalar(0);
  /// Ω_d = (p, q, r), body frame of R_d [rad/s]: Ṙ_d = R_d hat(Ω_d).
  Vector3<Scalar> body_rate = Vector3<Scalar>::Zero();
  /// Ω̇_d, body frame of R_d [rad/s²].
  Vector3<Scalar> body_accel = Vector3<Scalar>::Zero();
  /// A singular case was met (see the file comment) and its finite fallback was used.
  bool singular = false;
};

/// Below this |t| [m/s²] the thrust direction is undefined (free fall): sqrt(eps), i.e.
/// 1.5e-8 m/s² in double and 3.5e-4 m/s² in float.
template <class Scalar>
Scalar flat_min_thrust_per_mass() noexcept {
  return std::sqrt(std::numeric_limits<Scalar>::epsilon());
}

/// Below this n = |y_c × b3| (dimensionless) the heading is undefined (b3 ∥ y_c): sqrt(eps).
template <class Scalar>
Scalar flat_min_heading_norm() noexcept {
  return std::sqrt(std::numeric_limits<Scalar>::epsilon());
}

/// Flatness map from a thrust vector per mass and the yaw (see the file comment for frames).
///
/// @param thrust        t = c b3 in E [m/s²] (for a reference: P̈_d + g e_z).
/// @param thrust_rate   ṫ in E [m/s³] (for a reference: the jerk P⃛_d).
/// @param thrust_accel  ẗ in E [m/s⁴] (for a reference: the snap P⁗_d).
/// @param yaw, yaw_rate, yaw_accel  ψ [rad], ψ̇ [rad/s], ψ̈ [rad/s²].
///
/// Equations (all vectors in E unless said otherwise; b_i the columns of R_d):
/// - c = |t|, b3 = t/c; b1 = (y_c × b3)/n, n = |y_c × b3|; b2 = b3 × b1.
/// - ṫ = ċ b3 + c ḃ3 with ḃ3 = R_d (Ω × e_z) = q b1 − p b2, so
///   ċ = b3·ṫ, p = −b2·ṫ/c, q = b1·ṫ/c.
/// - Yaw constraint b1·y_c ≡ 0. With ḃ1 = r b2 − q b3, ḃ2 = p b3 − r b1 and ẏ_c = −ψ̇ x_c:
///   r n = q α + ψ̇ β, with α = b3·y_c, β = b1·x_c (= cos θ_d), n = b2·y_c (= cos φ_d).
/// - ẗ = c̈ b3 + 2 ċ ḃ3 + c b̈3 with b̈3 = (q̇ + p r) b1 + (q r − ṗ) b2 − (p² + q²) b3, so
///   ṗ = (−b2·ẗ − 2 ċ p)/c + q r, q̇ = (b1·ẗ − 2 ċ q)/c − p r, c̈ = b3·ẗ + c (p² + q²).
/// - Differentiating r n = q α + ψ̇ β, with ṅ = p α − ψ̇ γ, α̇ = −p n − ψ̇ δ,
///   β̇ = r γ − q δ (γ = b2·x_c, δ = b3·x_c):
///   ṙ = (q̇ α + q α̇ + ψ̈ β + ψ̇ β̇ − r ṅ)/n.
/// No allocation, no exception; finite output for finite input.
template <class Scalar>
FlatAttitude<Scalar> flat_attitude_from_thrust(const Vector3<Scalar>& thrust,
                                               const Vector3<Scalar>& thrust_rate,
                                               const Vector3<Scalar>& thrust_accel, Scalar yaw,
                                               Scalar yaw_rate, Scalar yaw_accel) noexcept {
  FlatAttitude<Scalar> out;
  const SinCos<Scalar> heading(yaw);
  const Vector3<Scalar> xc(heading.c, heading.s, Scalar(0));
  const Vector3<Scalar> yc(-heading.s, heading.c, Scalar(0));

  // c = |t| without overflow or underflow: t is scaled by its largest component first.
  const Scalar largest = thrust.cwiseAbs().maxCoeff();
  Scalar c = Scalar(0);
  Vector3<Scalar> b3 = Vector3<Scalar>::UnitZ();
  bool thrust_ok = false;
  if (largest > Scalar(0) && is_finite(largest)) {
    const Vector3<Scalar> scaled = thrust / largest;
    const Scalar scaled_norm = scaled.norm();  // in [1, √3]
    c = largest * scaled_norm;
    if (c > flat_min_thrust_per_mass<Scalar>()) {
      b3 = scaled / scaled_norm;
      thrust_ok = true;
    }
  }
  if (!thrust_ok) {
    out.singular = true;
    c = is_finite(c) ? c : Scalar(0);
  }

  Vector3<Scalar> b1 = yc.cross(b3);
  const Scalar n_raw = b1.norm();
  bool heading_ok = n_raw > flat_min_heading_norm<Scalar>();
  if (heading_ok) {
    b1 /= n_raw;
  } else {
    b1 = xc;  // b3 = ±y_c: ZYX with θ = 0 and φ = ∓90°
    out.singular = true;
  }
  const Vector3<Scalar> b2 = b3.cross(b1);
  out.rotation.col(0) = b1;
  out.rotation.col(1) = b2;
  out.rotation.col(2) = b3;
  out.thrust_per_mass = c;

  // First derivatives.
  const Scalar dc = b3.dot(thrust_rate);
  Scalar p = Scalar(0);
  Scalar q = Scalar(0);
  Scalar inv_c = Scalar(0);
  if (thrust_ok) {
    inv_c = Scalar(1) / c;
    p = -b2.dot(thrust_rate) * inv_c;
    q = b1.dot(thrust_rate) * inv_c;
  }
  const Scalar alpha = b3.dot(yc);
  const Scalar beta = b1.dot(xc);
  const Scalar gamma = b2.dot(xc);
  const Scalar delta = b3.dot(xc);
  const Scalar n = b2.dot(yc);  // = n_raw in the regular case
  Scalar r = Scalar(0);
  Scalar inv_n = Scalar(0);
  if (heading_ok) {
    inv_n = Scalar(1) / n;
    r = (q * alpha + yaw_rate * beta) * inv_n;
  }

  // Second derivatives.
  Scalar dp = Scalar(0);
  Scalar dq = Scalar(0);
  if (thrust_ok) {
    dp = (-b2.dot(thrust_accel) - Scalar(2) * dc * p) * inv_c + q * r;
    dq = (b1.dot(thrust_accel) - Scalar(2) * dc * q) * inv_c - p * r;
  }
  Scalar dr = Scalar(0);
  if (heading_ok) {
    const Scalar dn = p * alpha - yaw_rate * gamma;
    const Scalar dalpha = -p * n - yaw_rate * delta;
    const Scalar dbeta = r * gamma - q * delta;
    dr = (dq * alpha + q * dalpha + yaw_accel * beta + yaw_rate * dbeta - r * dn) * inv_n;
  }
  out.thrust_per_mass_rate = dc;
  out.thrust_per_mass_accel = b3.dot(thrust_accel) + c * (p * p + q * q);
  out.body_rate = Vector3<Scalar>(p, q, r);
  out.body_accel = Vector3<Scalar>(dp, dq, dr);
  return out;
}

/// Flatness map of a reference sample: t = P̈_d + g e_z, ṫ = P⃛_d, ẗ = P⁗_d and the
/// reference yaw (see flat_attitude_from_thrust). `gravity` is g [m/s²], world frame z up.
template <class Scalar>
FlatAttitude<Scalar> flat_attitude(const TrajectorySample<Scalar>& ref, Scalar gravity) noexcept {
  Vector3<Scalar> thrust = ref.acceleration;
  thrust.z() += gravity;
  return flat_attitude_from_thrust(thrust, ref.jerk, ref.snap, ref.yaw, ref.yaw_rate,
                                   ref.yaw_acceleration);
}

}  // namespace quadctl
