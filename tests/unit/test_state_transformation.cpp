// Tests of the reference-attitude maps of control/reference_attitude.hpp:
// - the exact state transformation (eqs. (14)-(25)) inverts eq. (15) to rounding error;
// - the small-angle assumption (SAA, docs/scenarios-and-metrics.md S5) does not, with an error
// derived here by hand;
// - the analytic first and second time derivatives (docs/errata.md E6.3) match finite differences.
//
// Every expected value is computed independently in this file: eq. (15) is written out by
// hand, and the SAA error is derived in closed form.

#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/control/reference_attitude.hpp>
#include <quadctl/paper/small_angle_law.hpp>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <string>

namespace {

constexpr double kPi = 3.14159265358979323846;

using quadctl::ReferenceAttitude;
using quadctl::StatusFlag;
using quadctl::ValueRateAccel;
using quadctl::Vector2;
using quadctl::Vector3;

using quadctl_test::ScalarName;
using quadctl_test::Scalars;

using quadctl_test::eps;

template <class S>
S pi_s() {
  return quadctl::pi<S>();
}

/// Eq. (15) written out by hand, plus the vertical row of eq. (3):
///   ẍ = u1 (cφ sθ cψ + sφ sψ)/m,  ÿ = u1 (cφ sθ sψ − sφ cψ)/m,  z̈ = cφ cθ u1/m − g.
/// Returns the specific thrust (ẍ, ÿ, z̈ + g) so that it can be compared with (a_x, a_y, ũ1).
template <class S>
Vector3<S> eq15_specific_thrust(S phi, S theta, S psi, S u1, S m) {
  const S cf = std::cos(phi), sf = std::sin(phi);
  const S ct = std::cos(theta), st = std::sin(theta);
  const S cp = std::cos(psi), sp = std::sin(psi);
  return Vector3<S>(u1 * (cf * st * cp + sf * sp) / m, u1 * (cf * st * sp - sf * cp) / m,
                    cf * ct * u1 / m);
}

template <class S>
ValueRateAccel<S> constant_jet(S v) {
  return ValueRateAccel<S>{v, S(0), S(0)};
}

template <class S>
ValueRateAccel<Vector2<S>> constant_jet2(const Vector2<S>& v) {
  return ValueRateAccel<Vector2<S>>{v, Vector2<S>::Zero(), Vector2<S>::Zero()};
}

// ---------------------------------------------------------------------------------------
// Exactness of the state transformation.
// ---------------------------------------------------------------------------------------

template <class S>
class StateTransformationExactness : public ::testing::Test {};
TYPED_TEST_SUITE(StateTransformationExactness, Scalars, ScalarName);

// Random horizontal commands with thrust tilt β = atan(|a|/ũ1) up to 80°, random ũ1 and yaw
// ψ ∈ (−π, π]. The reference angles with u1 = m ũ1/(cφ cθ), put into eq. (15), must give
// back (a_x, a_y, ũ1).
//
// Error bound (stated and asserted): the angles carry an absolute rounding error δ of a few
// ulps (one atan, one sqrt, a few products: δ ≲ 4 eps). A perturbation δ of φ, θ turns the
// thrust direction by ≤ √2 δ (error ≤ √2 δ |A|, with |A| = ũ1/cos β the specific thrust)
// and changes 1/(cφ cθ) relatively by ≤ (|tan φ| + |tan θ|) δ ≤ 2 tan β δ. Evaluating
// eq. (15) adds a few eps |A|. Hence |error| ≤ eps |A| (4√2 + 8 tan β + 8) ≤
// 16 eps (1 + tan β) |A|, i.e. ≈ 110 eps |A| at 80°, ≈ 16 eps |A| near hover.
TYPED_TEST(StateTransformationExactness, RecoversCommandedAccelerationToRounding) {
  using S = TypeParam;
  std::mt19937 rng(20240611u);
  std::uniform_real_distribution<double> tilt_dist(0.0, 80.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const S mass = S(1.37);  // any positive mass: it cancels between u1 and eq. (15)
  const S max_tilt = quadctl::deg_to_rad(S(85));  // above every command: the limit must not act
  double worst_ratio = 0.0;                       // measured error / bound, printed for the record
  for (int i = 0; i < 4000; ++i) {
    const S beta = quadctl::deg_to_rad(static_cast<S>(tilt_dist(rng)));
    const S alpha = static_cast<S>(2.0 * kPi * unit(rng) - kPi);  // direction of a in E
    const S u_tilde = static_cast<S>(0.5 + 39.5 * unit(rng));     // ũ1 ∈ [0.5, 40] m/s²
    // ψ ∈ (−π, π]: π − [0, 2π); the edges ±π/2, π are forced on some samples.
    S psi = static_cast<S>(kPi - 2.0 * kPi * unit(rng));
    if (i % 97 == 0) psi = pi_s<S>();
    if (i % 97 == 1) psi = pi_s<S>() / S(2);
    if (i % 97 == 2) psi = -pi_s<S>() / S(2);
    const Vector2<S> a = u_tilde * std::tan(beta) * Vector2<S>(std::cos(alpha), std::sin(alpha));

    const ReferenceAttitude<S> ref = quadctl::state_transformation_reference(
        constant_jet2(a), constant_jet(u_tilde), constant_jet(psi), max_tilt);
    ASSERT_FALSE(ref.status.has(StatusFlag::kReferenceTiltLimited)) << "sample " << i;
    const S phi = ref.angle.x();
    const S theta = ref.angle.y();
    const S u1 = mass * u_tilde / (std::cos(phi) * std::cos(theta));

    const Vector3<S> produced = eq15_specific_thrust(phi, theta, psi, u1, mass);
    const Vector3<S> commanded(a.x(), a.y(), u_tilde);
    const S bound = S(16) * eps<S>() * (S(1) + std::tan(beta)) * commanded.norm();
    const S err = (produced - commanded).norm();
    ASSERT_LE(err, bound) << "sample " << i << " beta=" << beta << " psi=" << psi
                          << " u~1=" << u_tilde;
    worst_ratio = std::max(worst_ratio, static_cast<double>(err / bound));
  }
  this->RecordProperty("worst_error_over_bound", std::to_string(worst_ratio));
  std::cout << "worst error / bound = " << worst_ratio << "\n";
}

// When the command asks for more than max_reference_tilt, the horizontal acceleration is
// scaled (direction kept) to |a| = ũ1 tan(max_tilt), and the reference angles reproduce that
// limited acceleration exactly; the status says so and the derivatives are zero.
TYPED_TEST(StateTransformationExactness, TiltLimitScalesCommandAndStaysExact) {
  using S = TypeParam;
  const S max_tilt = quadctl::deg_to_rad(S(30));
  const S u_tilde = S(9.806);
  const S psi = S(0.7);
  const Vector2<S> a(S(30), S(-40));  // |a| = 50: atan(50/9.806) ≈ 78.9° > 30°
  ValueRateAccel<Vector2<S>> aj = constant_jet2(a);
  aj.rate = Vector2<S>(S(3), S(4));
  aj.accel = Vector2<S>(S(-1), S(2));
  const ReferenceAttitude<S> ref = quadctl::state_transformation_reference(
      aj, ValueRateAccel<S>{u_tilde, S(1), S(2)}, ValueRateAccel<S>{psi, S(0.5), S(0.1)}, max_tilt);
  EXPECT_TRUE(ref.status.has(StatusFlag::kReferenceTiltLimited));
  const S expected_norm = u_tilde * std::tan(max_tilt);  // 9.806 tan 30° = 5.6615
  EXPECT_NEAR(ref.horizontal_accel.norm(), expected_norm, S(8) * eps<S>() * expected_norm);
  // Direction kept: the limited vector is parallel to a (2-D cross product zero).
  EXPECT_NEAR(ref.horizontal_accel.x() * a.y() - ref.horizontal_accel.y() * a.x(), S(0),
              S(8) * eps<S>() * expected_norm * a.norm());
  EXPECT_GT(ref.horizontal_accel.dot(a), S(0));
  // |φ_d|, |θ_d| ≤ max tilt, and eq. (15) gives the limited acceleration.
  EXPECT_LE(std::abs(ref.angle.x()), max_tilt);
  EXPECT_LE(std::abs(ref.angle.y()), max_tilt);
  const S u1 = u_tilde / (std::cos(ref.angle.x()) * std::cos(ref.angle.y()));
  const Vector3<S> produced = eq15_specific_thrust(ref.angle.x(), ref.angle.y(), psi, u1, S(1));
  const Vector3<S> limited(ref.horizontal_accel.x(), ref.horizontal_accel.y(), u_tilde);
  EXPECT_LE((produced - limited).norm(), S(32) * eps<S>() * limited.norm());
  // The thrust vector's tilt is exactly the limit: cos(tilt) = cφ cθ (third row of R).
  EXPECT_NEAR(std::cos(ref.angle.x()) * std::cos(ref.angle.y()), std::cos(max_tilt),
              S(16) * eps<S>());
  EXPECT_EQ(ref.rate, Vector2<S>::Zero());
  EXPECT_EQ(ref.accel, Vector2<S>::Zero());
}

// ---------------------------------------------------------------------------------------
// The small-angle assumption: the error derived by hand.
// ---------------------------------------------------------------------------------------

template <class S>
class SmallAngleError : public ::testing::Test {};
TYPED_TEST_SUITE(SmallAngleError, Scalars, ScalarName);

// Hand derivation. Hover collective ũ1 = g (a_z = 0), SAA thrust u1 = m ũ1 = m g, and a pure
// single-axis command of size a. With ψ = 0 and a along x the SAA gives θ_d = a/g, φ_d = 0;
// eq. (15) then produces ẍ = g sin θ_d and z̈ = g cos θ_d − g instead of (a, 0). With
// θ := a/g (the SAA tilt):
//   relative horizontal error  ε_h(θ) = 1 − sin θ/θ = θ²/6 − θ⁴/120 + …  (increasing in θ)
//   vertical error             Δz̈(θ) = −g (1 − cos θ)                     (altitude sag)
// The same holds, by symmetry, for a y command at ψ = 0 (φ_d = −a/g), for an x command at
// ψ = π/2 (φ_d = a/g) and for a y command at ψ = π/2 (θ_d = a/g).
// Hand values (g = 9.806):      θ = 10°      30°        60°
//   ε_h = 1 − sin θ/θ            0.0050692    0.0450703  0.1730067
//   g (1 − cos θ) [m/s²]         0.1489752    1.3137549  4.9030000
struct SaaCase {
  double tilt_deg;
  double rel_horizontal_error;
  double vertical_sag;
};
constexpr SaaCase kSaaCases[] = {
    {10.0, 0.0050692, 0.1489752},
    {30.0, 0.0450703, 1.3137549},
    {60.0, 0.1730067, 4.9030000},
};

TYPED_TEST(SmallAngleError, ErrorAtTenThirtySixtyDegreesMatchesHandDerivation) {
  using S = TypeParam;
  const S g = S(9.806);
  const S max_tilt = quadctl::deg_to_rad(S(80));  // SAA limit |a|/g ≤ 80° in rad: not acting
  struct Axis {
    S psi;
    Vector2<S> dir;
  };
  const Axis axes[] = {{S(0), Vector2<S>(1, 0)},
                       {S(0), Vector2<S>(0, 1)},
                       {pi_s<S>() / S(2), Vector2<S>(1, 0)},
                       {pi_s<S>() / S(2), Vector2<S>(0, 1)}};
  for (const SaaCase& c : kSaaCases) {
    for (const Axis& ax : axes) {
      const S theta = quadctl::deg_to_rad(static_cast<S>(c.tilt_deg));
      const S a_size = g * theta;
      const Vector2<S> a = a_size * ax.dir;
      const ReferenceAttitude<S> ref =
          quadctl::small_angle_reference(constant_jet2(a), constant_jet(ax.psi), g, max_tilt);
      ASSERT_FALSE(ref.status.has(StatusFlag::kReferenceTiltLimited));
      // Single-axis tilt of size θ (which axis and sign depends on ψ and the direction).
      EXPECT_NEAR(std::abs(ref.angle.x()) + std::abs(ref.angle.y()), theta, S(4) * eps<S>());
      const S u1 = g;  // m ũ1 with m = 1, ũ1 = g: no cos φ cos θ compensation
      const Vector3<S> produced =
          eq15_specific_thrust(ref.angle.x(), ref.angle.y(), ax.psi, u1, S(1));
      const Vector2<S> horizontal(produced.x(), produced.y());
      // Produced horizontal acceleration is parallel to the command and short by ε_h.
      const S rel_h = (a - horizontal).norm() / a.norm();
      // Tolerance: the hand values carry 7 digits (5e-8) plus the rounding of the float
      // evaluation (~10 eps relative).
      EXPECT_NEAR(rel_h, static_cast<S>(c.rel_horizontal_error), S(1e-6) + S(10) * eps<S>())
          << c.tilt_deg << " deg, psi=" << ax.psi;
      EXPECT_NEAR(horizontal.dot(a) / (a.norm() * horizontal.norm()), S(1), S(16) * eps<S>());
      EXPECT_NEAR(g - produced.z(), static_cast<S>(c.vertical_sag), S(1e-6) + S(40) * eps<S>())
          << c.tilt_deg << " deg";
      // The exact transformation with u1 = m ũ1/(cφ cθ) has no such error (rounding only).
      const ReferenceAttitude<S> st = quadctl::state_transformation_reference(
          constant_jet2(a), constant_jet(g), constant_jet(ax.psi), max_tilt);
      const S u1_st = g / (std::cos(st.angle.x()) * std::cos(st.angle.y()));
      const Vector3<S> exact =
          eq15_specific_thrust(st.angle.x(), st.angle.y(), ax.psi, u1_st, S(1));
      EXPECT_LE((exact - Vector3<S>(a.x(), a.y(), g)).norm(), S(64) * eps<S>() * g);
    }
  }
}

// The SAA error grows monotonically with the tilt, from ≈ θ²/6 for small θ.
TYPED_TEST(SmallAngleError, ErrorGrowsWithTilt) {
  using S = TypeParam;
  const S g = S(9.806);
  const S max_tilt = quadctl::deg_to_rad(S(80));
  S previous = S(0);
  for (int deg = 2; deg <= 75; ++deg) {
    const S theta = quadctl::deg_to_rad(static_cast<S>(deg));
    const Vector2<S> a(g * theta, S(0));
    const ReferenceAttitude<S> ref =
        quadctl::small_angle_reference(constant_jet2(a), constant_jet(S(0)), g, max_tilt);
    const Vector3<S> produced = eq15_specific_thrust(ref.angle.x(), ref.angle.y(), S(0), g, S(1));
    const S rel = (Vector3<S>(a.x(), a.y(), g) - produced).norm() / a.norm();
    EXPECT_GT(rel, previous) << deg << " deg";
    previous = rel;
    if (deg <= 10) {
      // Leading order of the full error vector, relative to |a| = g θ:
      // |(sin θ − θ, cos θ − 1)|/θ ≈ |(−θ³/6, −θ²/2)|/θ ≈ θ/2 (θ in rad), to O(θ³).
      EXPECT_NEAR(rel, theta / S(2), theta * theta * theta / S(4) + S(100) * eps<S>());
    }
  }
}

// ---------------------------------------------------------------------------------------
// Analytic derivatives of the reference angles vs central finite differences.
// ---------------------------------------------------------------------------------------

// Smooth known inputs (all derivatives analytic):
//   a(t)  = (4 sin(1.3 t + 0.2), 3 cos(0.7 t) − 1)             [m/s²]
//   ũ1(t) = 9.8 + 2.5 sin(0.9 t)                                 [m/s²]
//   ψ(t)  = 2.6 + 1.1 sin(1.5 t)   (crosses π: yaw is unrestricted) [rad]
// Tilt stays below atan(5.1/7.3) ≈ 35°, so the limit (85°) never acts.
struct SmoothInputs {
  static ValueRateAccel<Vector2<double>> accel(double t) {
    const double s1 = std::sin(1.3 * t + 0.2), c1 = std::cos(1.3 * t + 0.2);
    const double s2 = std::sin(0.7 * t), c2 = std::cos(0.7 * t);
    return {Vector2<double>(4.0 * s1, 3.0 * c2 - 1.0),
            Vector2<double>(4.0 * 1.3 * c1, -3.0 * 0.7 * s2),
            Vector2<double>(-4.0 * 1.69 * s1, -3.0 * 0.49 * c2)};
  }
  static ValueRateAccel<double> collective(double t) {
    return {9.8 + 2.5 * std::sin(0.9 * t), 2.5 * 0.9 * std::cos(0.9 * t),
            -2.5 * 0.81 * std::sin(0.9 * t)};
  }
  static ValueRateAccel<double> yaw(double t) {
    return {2.6 + 1.1 * std::sin(1.5 * t), 1.1 * 1.5 * std::cos(1.5 * t),
            -1.1 * 2.25 * std::sin(1.5 * t)};
  }
};

template <class S>
ValueRateAccel<S> cast_jet(const ValueRateAccel<double>& j) {
  return {static_cast<S>(j.value), static_cast<S>(j.rate), static_cast<S>(j.accel)};
}
template <class S>
ValueRateAccel<Vector2<S>> cast_jet(const ValueRateAccel<Vector2<double>>& j) {
  return {j.value.cast<S>(), j.rate.cast<S>(), j.accel.cast<S>()};
}

enum class Map { kStateTransformation, kSmallAngle };

template <class S>
ReferenceAttitude<S> evaluate(Map map, double t) {
  const S max_tilt = quadctl::deg_to_rad(S(85));
  const ValueRateAccel<Vector2<S>> a = cast_jet<S>(SmoothInputs::accel(t));
  const ValueRateAccel<S> yaw = cast_jet<S>(SmoothInputs::yaw(t));
  if (map == Map::kStateTransformation) {
    return quadctl::state_transformation_reference(a, cast_jet<S>(SmoothInputs::collective(t)), yaw,
                                                   max_tilt);
  }
  return quadctl::small_angle_reference(a, yaw, S(9.806), max_tilt);
}

template <class S>
class ReferenceAngleDerivatives : public ::testing::Test {};
TYPED_TEST_SUITE(ReferenceAngleDerivatives, Scalars, ScalarName);

// The finite differences are always taken on the double-precision map (h = 1e-4):
//   rate:  (f(t+h) − f(t−h))/2h     truncation h²|f⁽³⁾|/6  ≲ 1e-8 · 20 = 2e-7,
//                                   rounding eps_d/h ≈ 1e-12;
//   accel: (f(t+h) − 2f + f(t−h))/h² truncation h²|f⁽⁴⁾|/12 ≲ 1e-8 · 50 = 5e-7,
//                                   rounding 4 eps_d/h² ≈ 4e-8.
// (|f⁽³⁾|, |f⁽⁴⁾| bounded by (max frequency·max yaw rate)^k ≈ 2.5^k times O(1) angles.)
// The analytic jet in Scalar adds its own rounding, ~ 50 eps_S · (1 + |f'| + |f''|).
// Tolerance: 2e-6 + 50 eps_S (1 + scale), far below the O(0.1–1) error of a missing or
// wrong chain-rule term (e.g. dropping ψ̇ M' a changes φ̇_d by ~1 rad/s here).
TYPED_TEST(ReferenceAngleDerivatives, AnalyticMatchesFiniteDifferences) {
  using S = TypeParam;
  const double h = 1e-4;
  for (Map map : {Map::kStateTransformation, Map::kSmallAngle}) {
    double max_rate = 0.0;
    double max_accel = 0.0;
    for (int k = 0; k <= 50; ++k) {
      const double t = 0.1 * k;
      const ReferenceAttitude<S> jet = evaluate<S>(map, t);
      ASSERT_TRUE(jet.status.ok());
      const ReferenceAttitude<double> plus = evaluate<double>(map, t + h);
      const ReferenceAttitude<double> mid = evaluate<double>(map, t);
      const ReferenceAttitude<double> minus = evaluate<double>(map, t - h);
      const Vector2<double> fd_rate = (plus.angle - minus.angle) / (2.0 * h);
      const Vector2<double> fd_accel = (plus.angle - 2.0 * mid.angle + minus.angle) / (h * h);
      const double scale = 1.0 + fd_rate.cwiseAbs().maxCoeff() + fd_accel.cwiseAbs().maxCoeff();
      const double tol = 2e-6 + 50.0 * static_cast<double>(eps<S>()) * scale;
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(static_cast<double>(jet.rate(i)), fd_rate(i), tol)
            << (map == Map::kSmallAngle ? "SAA" : "ST") << " rate " << i << " t=" << t;
        EXPECT_NEAR(static_cast<double>(jet.accel(i)), fd_accel(i), tol)
            << (map == Map::kSmallAngle ? "SAA" : "ST") << " accel " << i << " t=" << t;
      }
      max_rate = std::max(max_rate, fd_rate.cwiseAbs().maxCoeff());
      max_accel = std::max(max_accel, fd_accel.cwiseAbs().maxCoeff());
    }
    // The inputs really move the angles: the comparison is not between two zeros.
    EXPECT_GT(max_rate, 0.3);
    EXPECT_GT(max_accel, 0.3);
  }
}

}  // namespace
