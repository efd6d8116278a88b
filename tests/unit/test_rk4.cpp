// Classical RK4 (integration/rk4.hpp) against known solutions.
//
// - One step on ẋ = λx must be the stability polynomial 1 + z + z²/2 + z³/6 + z⁴/24 (z = λh),
//   to a few ulps: this pins every coefficient of the method.
// - On a pure quadrature ẋ = f(t) RK4 is Simpson's rule: exact for cubic f.
// - Global error is O(h⁴): in double the error ratio for h → h/2 is checked to lie in
//   [14, 18]. In float the order is not measurable cleanly (rounding ~N·eps ≈ 1e-6 competes
//   with truncation errors ≲ 1e-5 at usable step sizes), so float checks plain accuracy
//   against the truncation estimate instead.

#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/quadctl.hpp>

#include <cmath>
#include <limits>

namespace {

using quadctl::Vector2;
using quadctl::Vector3;

using quadctl_test::eps;

template <class Scalar>
class Rk4Integrator : public ::testing::Test {};
TYPED_TEST_SUITE(Rk4Integrator, quadctl_test::Scalars, quadctl_test::ScalarName);

TYPED_TEST(Rk4Integrator, OneStepIsTheStabilityPolynomial) {
  using S = TypeParam;
  for (S lambda : {S(-2), S(-0.3), S(0.7), S(1.5)}) {
    for (S h : {S(0.5), S(0.1), S(0.01)}) {
      const S z = lambda * h;
      // Evaluated in long double, independent of the integrator.
      const long double zl = static_cast<long double>(z);
      const long double poly =
          1.0L + zl + zl * zl / 2.0L + zl * zl * zl / 6.0L + zl * zl * zl * zl / 24.0L;
      const S x0 = S(1.25);
      const auto f = [lambda](S, S x) { return lambda * x; };
      const S x1 = quadctl::rk4_step(f, S(0), x0, h);
      // ~12 roundings of numbers ≤ |x1|·e^{|z|}.
      const S tol = S(16) * eps<S>() * std::abs(x0) * std::exp(std::abs(z));
      const long double diff = static_cast<long double>(x1) - static_cast<long double>(x0) * poly;
      EXPECT_LE(std::abs(diff), static_cast<long double>(tol)) << "λ = " << lambda << ", h = " << h;
    }
  }
}

TYPED_TEST(Rk4Integrator, PureQuadratureIsSimpsonAndExactForCubics) {
  using S = TypeParam;
  // ẋ = 4t³ − 3t² + 2t − 1  ⇒  x(t) = x0 + t⁴ − t³ + t² − t.
  const auto f = [](S t, S) { return S(4) * t * t * t - S(3) * t * t + S(2) * t - S(1); };
  const auto x = [](S t) { return S(2) + t * t * t * t - t * t * t + t * t - t; };
  for (int n : {1, 3, 10}) {
    const S t0 = S(0.5);
    const S duration = S(1.5);
    const S x_end = quadctl::rk4_integrate(f, t0, x(t0), duration, n);
    // Exact up to rounding: ~8 operations per step on values ≤ 12.
    EXPECT_NEAR(x_end, x(t0 + duration), S(8) * S(n) * eps<S>() * S(12)) << n << " steps";
  }
  // A quintic integrand is not integrated exactly: the check above could fail.
  const auto g = [](S t, S) { return S(5) * t * t * t * t; };
  const S y = quadctl::rk4_integrate(g, S(0), S(0), S(1), 1);
  EXPECT_NEAR(y, S(1) + S(1) / S(24), S(16) * eps<S>());  // Simpson on 5t⁴ over [0, 1]
}

// Harmonic oscillator ẍ = −ω²x as a first-order system in an Eigen vector.
TYPED_TEST(Rk4Integrator, GlobalErrorIsFourthOrder) {
  using S = TypeParam;
  const S w = S(2);
  const auto f = [w](S, const Vector2<S>& s) { return Vector2<S>(s.y(), -w * w * s.x()); };
  const Vector2<S> x0(S(1), S(0));
  const S duration = S(3);
  const auto error = [&](int n) {
    const Vector2<S> x = quadctl::rk4_integrate(f, S(0), x0, duration, n);
    const Vector2<S> exact(std::cos(w * duration), -w * std::sin(w * duration));
    return static_cast<double>((x - exact).norm());
  };
  if constexpr (std::is_same<S, double>::value) {
    // h = 3/60 ... 3/240: ωh ≤ 0.1, so the O(h⁵) term changes the ratio by ≲ ωh ≈ 5 %, and
    // errors ≳ 1e-8 are far above rounding (~N·eps ≈ 5e-14).
    for (int n : {60, 120}) {
      const double ratio = error(n) / error(2 * n);
      EXPECT_GT(ratio, 14.0) << "n = " << n;
      EXPECT_LT(ratio, 18.0) << "n = " << n;
    }
  } else {
    // Float: RK4 on an oscillator has a phase error of (ωh)⁵/120 per step and an amplitude
    // error of only (ωh)⁶/144. At n = 30, ωh = 0.2: phase error T ω⁵ h⁴/120 = 8e-5, times
    // the state norm ≤ max(1, ω) = 2 → 1.6e-4. Allow 1.5 times that plus rounding 4 N eps,
    // and check that halving h improves it at least tenfold.
    const double h = 0.1;
    const double bound =
        1.5 * 3.0 * std::pow(2.0, 5) * std::pow(h, 4) / 120.0 * 2.0 + 4.0 * 30 * 1.2e-7;
    EXPECT_LT(error(30), bound);
    EXPECT_GT(error(30), bound / 10.0) << "error estimate too loose to mean anything";
    EXPECT_LT(error(60), error(30) / 10.0);
  }
}

TYPED_TEST(Rk4Integrator, IntegrateWithSubstepsEqualsRepeatedSteps) {
  using S = TypeParam;
  // Time-dependent and non-linear, so that a wrong time grid would show.
  const auto f = [](S t, const Vector3<S>& s) {
    return Vector3<S>(s.y(), -std::sin(s.x()) + S(0.3) * std::cos(S(2) * t),
                      S(0.5) * s.x() * s.y());
  };
  const Vector3<S> x0(S(0.4), S(-0.2), S(1));
  const S t0 = S(1.7);
  const S duration = S(0.9);
  for (int n : {1, 2, 7, 25}) {
    const Vector3<S> integrated = quadctl::rk4_integrate(f, t0, x0, duration, n);
    Vector3<S> stepped = x0;
    const S h = duration / S(n);
    for (int i = 0; i < n; ++i) stepped = quadctl::rk4_step(f, t0 + S(i) * h, stepped, h);
    // Same operations; allow a few ulps per step for differing contraction/inlining.
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(integrated(i), stepped(i), S(4) * S(n) * eps<S>()) << n << " substeps";
  }
  // Substeps < 1 are treated as 1.
  const Vector3<S> one = quadctl::rk4_integrate(f, t0, x0, duration, 1);
  for (int bad : {0, -3}) {
    const Vector3<S> got = quadctl::rk4_integrate(f, t0, x0, duration, bad);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(got(i), one(i));
  }
  // The substeps matter (the equality above is not trivial).
  const Vector3<S> many = quadctl::rk4_integrate(f, t0, x0, duration, 25);
  EXPECT_GT((many - one).norm(), S(1e-6));
}

// The integrator on the library's own state type and on a dynamic Eigen vector.
TYPED_TEST(Rk4Integrator, WorksOnEulerStateAndDynamicVectors) {
  using S = TypeParam;
  // Decoupled linear system in a EulerState: position/velocity an oscillator (ω = 1.5),
  // euler/euler_rate a damped one: θ̈ = −θ − 2ζθ̇ with ζ = 0.2.
  const S w = S(1.5);
  const S zeta = S(0.2);
  const auto f = [&](S, const quadctl::EulerState<S>& s) {
    quadctl::EulerState<S> d;
    d.position = s.velocity;
    d.velocity = -w * w * s.position;
    d.euler = s.euler_rate;
    d.euler_rate = -s.euler - S(2) * zeta * s.euler_rate;
    return d;
  };
  quadctl::EulerState<S> x0;
  x0.position = Vector3<S>(S(1), S(-0.5), S(2));
  x0.euler = Vector3<S>(S(0.3), S(0), S(-0.2));
  const S duration = S(2);
  const quadctl::EulerState<S> x = quadctl::rk4_integrate(f, S(0), x0, duration, 200);
  // Analytic solutions. Damped: θ = θ0 e^{−ζt}(cos ωd t + ζ/ωd sin ωd t), ωd = √(1 − ζ²).
  const S wd = std::sqrt(S(1) - zeta * zeta);
  const S decay = std::exp(-zeta * duration);
  const S damped = decay * (std::cos(wd * duration) + zeta / wd * std::sin(wd * duration));
  const S damped_rate = -decay * std::sin(wd * duration) / wd;
  // h = 0.01: truncation ≲ T (ωh)⁴ ω A / 120 ≈ 4e-9 for amplitude A = |x0| ω ≤ 3 (double,
  // allow 2e-8); float rounding ≲ 4 N eps |x| ≈ 2e-4 (worst-case bound).
  const S tol = std::is_same<S, float>::value ? S(2e-4) : S(2e-8);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(x.position(i), x0.position(i) * std::cos(w * duration), tol);
    EXPECT_NEAR(x.velocity(i), -x0.position(i) * w * std::sin(w * duration), tol);
    EXPECT_NEAR(x.euler(i), x0.euler(i) * damped, tol);
    EXPECT_NEAR(x.euler_rate(i), x0.euler(i) * damped_rate, tol);
  }

  using VecX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  const auto g = [](S, const VecX& s) -> VecX { return S(-0.5) * s; };
  VecX y0(5);
  y0 << S(1), S(2), S(3), S(4), S(5);
  const VecX y = quadctl::rk4_integrate(g, S(0), y0, S(1), 50);
  // ẏ = −y/2: y(1) = y0 e^{−1/2}. Per step the relative error is |z|⁵/120 with z = −h/2 =
  // −0.01, i.e. 50 · 1e-10 / 120 ≈ 4e-11 in total; plus rounding 4 N eps.
  const S rel = S(2) * S(50) * S(1e-10) / S(120) + S(4) * S(50) * eps<S>();
  for (Eigen::Index i = 0; i < y.size(); ++i)
    EXPECT_NEAR(y(i), y0(i) * std::exp(S(-0.5)), rel * y0(i));
}

}  // namespace
