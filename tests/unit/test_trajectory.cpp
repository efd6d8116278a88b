// Reference trajectories (trajectory/*.hpp): hand-computed values from
// docs/scenarios-and-metrics.md S1 and central finite differences of each derivative against the
// next one.
//
// Step and tolerance: for a component A sin(ω t + φ) + offset, the k-th derivative has
// amplitude A ω^k. Differencing derivative k−1 over ±h gives the error
//   h²/6 · A ω^(k+2)                       (truncation)
// + c eps (A ω^(k−1) (2 + ω t) + |offset|)/h (rounding of sin, of its argument ω t, of the
//                                          offset; c = 4)
// + eps t · A ω^(k+1)                      (t ± h is rounded: the difference is centred
//                                          within eps·t of t; we divide by the rounded span).
// h = 2 eps^(1/3) / ω balances the first two terms (≈ 1e-5/ω in double, 1e-2/ω in float).
// The sum is doubled as a safety factor.

#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/quadctl.hpp>

#include <cmath>
#include <limits>

namespace {

using quadctl::TrajectorySample;
using quadctl::Vector3;

using quadctl_test::eps;

// Largest amplitude and frequency of the sinusoids of a trajectory, and the largest
// non-oscillating part of each derivative order (offset[0] for the position, offset[1] for
// the velocity, ...).
template <class Scalar>
struct SinusoidBounds {
  Scalar amplitude;
  Scalar frequency;
  Scalar offset[5];
};

template <class Scalar>
Scalar fd_tolerance(const SinusoidBounds<Scalar>& b, int order, Scalar t, Scalar h) {
  const Scalar a = b.amplitude;
  const Scalar w = b.frequency;
  const auto pw = [w](int n) { return static_cast<Scalar>(std::pow(w, n)); };
  const Scalar truncation = h * h / Scalar(6) * a * pw(order + 2);
  const Scalar rounding = Scalar(4) * eps<Scalar>() *
                          (a * pw(order - 1) * (Scalar(2) + w * t) + b.offset[order - 1]) / h;
  const Scalar centring = eps<Scalar>() * t * a * pw(order + 1);
  return Scalar(2) * (truncation + rounding + centring);
}

// Component k of the sample: 0 position, 1 velocity, 2 acceleration, 3 jerk, 4 snap.
template <class Scalar>
Vector3<Scalar> derivative(const TrajectorySample<Scalar>& s, int k) {
  switch (k) {
    case 0:
      return s.position;
    case 1:
      return s.velocity;
    case 2:
      return s.acceleration;
    case 3:
      return s.jerk;
    default:
      return s.snap;
  }
}

template <class Scalar>
Scalar yaw_derivative(const TrajectorySample<Scalar>& s, int k) {
  return k == 0 ? s.yaw : (k == 1 ? s.yaw_rate : s.yaw_acceleration);
}

// Checks every analytic derivative against central differences of the one below it.
template <class Scalar, class Trajectory>
void expect_derivatives_match(const Trajectory& traj, const SinusoidBounds<Scalar>& pos,
                              const SinusoidBounds<Scalar>& yaw, Scalar t) {
  const Scalar w = std::max(pos.frequency, Scalar(1e-3));
  const Scalar h = Scalar(2) * std::cbrt(eps<Scalar>()) / w;
  const Scalar tp = t + h;
  const Scalar tm = t - h;
  const Scalar span = tp - tm;  // exact (Sterbenz), unlike 2h
  const TrajectorySample<Scalar> s = traj.sample(t);
  const TrajectorySample<Scalar> sp = traj.sample(tp);
  const TrajectorySample<Scalar> sm = traj.sample(tm);
  for (int k = 1; k <= 4; ++k) {
    const Vector3<Scalar> fd = (derivative(sp, k - 1) - derivative(sm, k - 1)) / span;
    const Vector3<Scalar> analytic = derivative(s, k);
    const Scalar tol = fd_tolerance(pos, k, t, h);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(analytic(i), fd(i), tol) << "derivative " << k << ", axis " << i << ", t = " << t;
  }
  const Scalar wy = std::max(yaw.frequency, Scalar(1e-3));
  const Scalar hy = Scalar(2) * std::cbrt(eps<Scalar>()) / wy;
  const Scalar typ = t + hy;
  const Scalar tym = t - hy;
  const TrajectorySample<Scalar> yp = traj.sample(typ);
  const TrajectorySample<Scalar> ym = traj.sample(tym);
  for (int k = 1; k <= 2; ++k) {
    const Scalar fd = (yaw_derivative(yp, k - 1) - yaw_derivative(ym, k - 1)) / (typ - tym);
    EXPECT_NEAR(yaw_derivative(s, k), fd, fd_tolerance(yaw, k, t, hy))
        << "yaw derivative " << k << ", t = " << t;
  }
}

template <class Scalar>
class TrajectoryDerivatives : public ::testing::Test {};
TYPED_TEST_SUITE(TrajectoryDerivatives, quadctl_test::Scalars, quadctl_test::ScalarName);

TYPED_TEST(TrajectoryDerivatives, AscendingCircleFollowsScenarioS1) {
  using S = TypeParam;
  const S pi = quadctl::pi<S>();
  const S tol = S(64) * eps<S>();
  // circle2160: 2160° in 20 s → ω = 0.6 π rad/s; r = 1 m, v_z = 0.1 m/s.
  const auto c2160 = quadctl::AscendingCircle<S>::from_degrees(S(2160), S(20), S(1), S(0.1), S(0));
  EXPECT_NEAR(c2160.angular_rate, S(0.6) * pi, tol);
  // Starts at (0, 1, 0) on the circle, moving along +x at r ω.
  const TrajectorySample<S> s0 = c2160.sample(S(0));
  EXPECT_NEAR(s0.position.x(), S(0), tol);
  EXPECT_NEAR(s0.position.y(), S(1), tol);
  EXPECT_NEAR(s0.position.z(), S(0), tol);
  EXPECT_NEAR(s0.velocity.x(), S(0.6) * pi, tol);
  EXPECT_NEAR(s0.velocity.y(), S(0), tol);
  EXPECT_NEAR(s0.velocity.z(), S(0.1), tol);
  EXPECT_NEAR(s0.yaw, S(0), tol);
  // After 20 s: six full turns, back above the start, 2 m up.
  const TrajectorySample<S> s20 = c2160.sample(S(20));
  EXPECT_NEAR(s20.position.x(), S(0), S(256) * eps<S>() * S(40));
  EXPECT_NEAR(s20.position.y(), S(1), S(256) * eps<S>() * S(40));
  EXPECT_NEAR(s20.position.z(), S(2), tol);
  // circle720 at t = 5 s: ω t = 0.2π · 5 = π → (0, −1, 0.5); with a yaw rate ψ = ψ̇ t.
  const auto c720 = quadctl::AscendingCircle<S>::from_degrees(S(720), S(20), S(1), S(0.1), S(0.3));
  const TrajectorySample<S> s5 = c720.sample(S(5));
  EXPECT_NEAR(s5.position.x(), S(0), S(16) * tol);
  EXPECT_NEAR(s5.position.y(), S(-1), S(16) * tol);
  EXPECT_NEAR(s5.position.z(), S(0.5), tol);
  EXPECT_NEAR(s5.yaw, S(1.5), tol);
  EXPECT_NEAR(s5.yaw_rate, S(0.3), tol);
  EXPECT_EQ(s5.yaw_acceleration, S(0));
  // Geometric invariants of uniform circular motion with radius r, rate ω, at any t:
  // |p_xy − c| = r, |v_xy| = r ω, a_xy = −ω² (p_xy − c), v ⟂ a.
  auto c = quadctl::AscendingCircle<S>::from_degrees(S(1000), S(17), S(2.5), S(-0.2), S(0));
  c.center = Vector3<S>(S(1), S(-2), S(3));
  c.initial_yaw = S(0.4);
  const S w = c.angular_rate;
  for (S t : {S(0.4), S(3.3), S(11.8)}) {
    const TrajectorySample<S> s = c.sample(t);
    const Vector3<S> rel = s.position - c.center;
    const S rtol = S(256) * eps<S>() * S(10);
    EXPECT_NEAR(std::hypot(rel.x(), rel.y()), S(2.5), rtol);
    EXPECT_NEAR(rel.z(), S(-0.2) * t, rtol);
    EXPECT_NEAR(std::hypot(s.velocity.x(), s.velocity.y()), S(2.5) * w, rtol);
    EXPECT_NEAR(s.acceleration.x(), -w * w * rel.x(), rtol * w * w);
    EXPECT_NEAR(s.acceleration.y(), -w * w * rel.y(), rtol * w * w);
    EXPECT_NEAR(s.velocity.x() * s.acceleration.x() + s.velocity.y() * s.acceleration.y(), S(0),
                rtol * w * w * w * S(2.5));
    EXPECT_NEAR(s.yaw, S(0.4), rtol);
    EXPECT_TRUE(s.is_finite());
  }
  // Clockwise seen from above with ω > 0: the z component of p × v is negative.
  const TrajectorySample<S> s1 = c2160.sample(S(1));
  EXPECT_LT(s1.position.x() * s1.velocity.y() - s1.position.y() * s1.velocity.x(), S(0));
}

TYPED_TEST(TrajectoryDerivatives, AscendingCircleDerivativesMatchFiniteDifferences) {
  using S = TypeParam;
  auto c = quadctl::AscendingCircle<S>::from_degrees(S(2160), S(20), S(1), S(0.1), S(0.25));
  c.center = Vector3<S>(S(0.5), S(-1), S(2));
  c.initial_yaw = S(-0.3);
  const S w = c.angular_rate;
  // Offsets: centre plus climb in position (|z| ≤ 2 + 0.1·20), v_z in velocity.
  const SinusoidBounds<S> pos{S(1), w, {S(4), S(0.1), S(0), S(0), S(0)}};
  // Yaw is linear: no truncation error; its "sinusoid" is A = 0 and only rounding remains.
  const SinusoidBounds<S> yaw{S(0), S(1), {S(6), S(0.25), S(0), S(0), S(0)}};
  for (S t : {S(0.3), S(1.7), S(4.1), S(9.9), S(15.2), S(19.6)})
    expect_derivatives_match(c, pos, yaw, t);
}

TYPED_TEST(TrajectoryDerivatives, HoverIsConstant) {
  using S = TypeParam;
  quadctl::Hover<S> hover;
  hover.position = Vector3<S>(S(1), S(-2), S(3.5));
  hover.yaw = S(1.2);
  for (S t : {S(0), S(0.5), S(100)}) {
    const TrajectorySample<S> s = hover.sample(t);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(s.position(i), hover.position(i));
      EXPECT_EQ(s.velocity(i), S(0));
      EXPECT_EQ(s.acceleration(i), S(0));
      EXPECT_EQ(s.jerk(i), S(0));
      EXPECT_EQ(s.snap(i), S(0));
    }
    EXPECT_EQ(s.yaw, S(1.2));
    EXPECT_EQ(s.yaw_rate, S(0));
    EXPECT_EQ(s.yaw_acceleration, S(0));
  }
  // Central differences of a constant are zero; the shared checker agrees.
  const SinusoidBounds<S> none{S(0), S(1), {S(4), S(0), S(0), S(0), S(0)}};
  const SinusoidBounds<S> yaw{S(0), S(1), {S(2), S(0), S(0), S(0), S(0)}};
  expect_derivatives_match(hover, none, yaw, S(2.5));
}

TYPED_TEST(TrajectoryDerivatives, LissajousValuesAndDerivatives) {
  using S = TypeParam;
  quadctl::Lissajous<S> l;
  l.center = Vector3<S>(S(0.5), S(-1), S(2));
  l.amplitude = Vector3<S>(S(1.5), S(0.8), S(0.3));
  l.frequency = Vector3<S>(S(0.7), S(1.3), S(2.1));
  l.phase = Vector3<S>(S(0.2), S(-1.0), S(0.5));
  l.yaw_offset = S(0.3);
  l.yaw_amplitude = S(0.8);
  l.yaw_frequency = S(0.9);
  // Hand values at t = 0: p = c + A sin φ, v = A ω cos φ; ψ = ψ0, ψ̇ = A_ψ ω_ψ.
  const TrajectorySample<S> s0 = l.sample(S(0));
  const S tol = S(16) * eps<S>() * S(4);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s0.position(i), l.center(i) + l.amplitude(i) * std::sin(l.phase(i)), tol);
    EXPECT_NEAR(s0.velocity(i), l.amplitude(i) * l.frequency(i) * std::cos(l.phase(i)), tol);
  }
  EXPECT_NEAR(s0.yaw, S(0.3), tol);
  EXPECT_NEAR(s0.yaw_rate, S(0.8) * S(0.9), tol);
  EXPECT_NEAR(s0.yaw_acceleration, S(0), tol);
  const SinusoidBounds<S> pos{S(1.5), S(2.1), {S(3.5), S(0), S(0), S(0), S(0)}};
  const SinusoidBounds<S> yaw{S(0.8), S(0.9), {S(0.3), S(0), S(0), S(0), S(0)}};
  for (S t : {S(0.3), S(1.7), S(4.1), S(9.9), S(15.2)}) {
    expect_derivatives_match(l, pos, yaw, t);
    EXPECT_TRUE(l.sample(t).is_finite());
  }
}

// The tolerance is tight enough to notice a wrong derivative: a jerk with the wrong sign
// or a snap off by one power of ω would be caught.
TYPED_TEST(TrajectoryDerivatives, ToleranceIsSmallerThanPlausibleErrors) {
  using S = TypeParam;
  const auto c = quadctl::AscendingCircle<S>::from_degrees(S(2160), S(20), S(1), S(0.1), S(0));
  const S w = c.angular_rate;
  const SinusoidBounds<S> pos{S(1), w, {S(4), S(0.1), S(0), S(0), S(0)}};
  const S h = S(2) * std::cbrt(eps<S>()) / w;
  for (int k = 1; k <= 4; ++k) {
    // An error of 1 % of the derivative's amplitude must exceed the tolerance.
    EXPECT_LT(fd_tolerance(pos, k, S(19.6), h), S(0.01) * static_cast<S>(std::pow(w, k)))
        << "order " << k;
  }
}

// The paper's scenarios as docs/scenarios-and-metrics.md S1–S3 tabulates them: the reference
// starts at (0, r, 0) = the start state's position, moves at speed r ω and needs the
// centripetal acceleration r ω² (ω = degrees · π/180 / 20 s, by hand: 0.628 and 1.885 rad/s).
TEST(PaperScenarios, MatchTheTabulatedCircles) {
  const double pi = 3.14159265358979323846;
  for (const auto& [scenario, degrees] : {std::pair{quadctl::circle720<double>(), 720.0},
                                          std::pair{quadctl::circle2160<double>(), 2160.0}}) {
    const double w = degrees * pi / 180.0 / 20.0;
    EXPECT_EQ(scenario.duration, 20.0);
    EXPECT_EQ(scenario.control_period, 0.01);
    EXPECT_EQ(scenario.start.position, quadctl::Vector3<double>(0, 1, 0));
    EXPECT_TRUE(scenario.start.velocity.isZero(0.0) && scenario.start.euler.isZero(0.0) &&
                scenario.start.euler_rate.isZero(0.0));
    const quadctl::TrajectorySampled r0 = scenario.trajectory.sample(0.0);
    EXPECT_NEAR((r0.position - quadctl::Vector3<double>(0, 1, 0)).norm(), 0.0, 1e-15);
    const quadctl::TrajectorySampled r = scenario.trajectory.sample(7.3);
    EXPECT_NEAR(r.velocity.head<2>().norm(), w, 1e-12) << degrees;
    EXPECT_NEAR(r.velocity.z(), 0.1, 1e-15);
    EXPECT_NEAR(r.acceleration.head<2>().norm(), w * w, 1e-12) << degrees;
    EXPECT_EQ(r.yaw, 0.0);
  }
}

}  // namespace
