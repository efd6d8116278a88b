// Conformance test of the Trajectory contract (include/quadctl/trajectory/trajectory_concept.hpp):
// a GoogleTest type-parameterised suite that a new trajectory instantiates in one line,
//
//   QUADCTL_TRAJECTORY_CONFORMANCE(MyTrajectoryDouble, my::Trajectory<double>,
//                                  [] { return my::Trajectory<double>{...}; });
//
// (at namespace scope; the last argument, a callable with no parameter returning the trajectory
// to test, may contain commas; the type may not: use an alias). Choose parameters that make
// every field non-zero: a zero field passes every check below trivially.
//
// Checks:
// - Contract: is_trajectory<T, S> (compile time).
// - Finite: every field of sample(t) finite for t on a 10 ms grid over [−10 s, 200 s] and at
//   long times up to 10⁶ s (the contract asks for every finite t; the grid covers any flight).
// - Derivatives: on a 0.1 s grid over [−1 s, 30 s], velocity, acceleration, jerk and snap equal
//   the central differences of the field before them, and so do the yaw rate and the yaw
//   acceleration (yaw differenced modulo 2π: a wrapped yaw reference is as good to the
//   controllers, which wrap the yaw error). The tolerance of each comparison is derived from the
//   step, see derivative_tolerance.
#pragma once

#include <gtest/gtest.h>

#include "conformance/conformance_support.hpp"

#include <quadctl/core/math.hpp>
#include <quadctl/trajectory/trajectory_concept.hpp>
#include <quadctl/trajectory/trajectory_sample.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

namespace quadctl_conformance {

/// The scalar S of TrajectorySample<S>.
template <class T>
struct sample_scalar;
template <class S>
struct sample_scalar<quadctl::TrajectorySample<S>> {
  using type = S;
};

/// The scalar of trajectory T: that of the sample it returns (the contract).
template <class T>
using trajectory_scalar_t =
    typename sample_scalar<std::decay_t<decltype(std::declval<const T&>().sample(0))>>::type;

namespace trajectory_detail {

/// Step of the central differences: 3 ∛ε (1.8e-5 s in double, 1.5e-2 s in float). It balances
/// the truncation h²/6 |F'''| ≈ h² ω² |F'| / 6 against the rounding of the time argument
/// ε |t| |F'| / (2h) (see derivative_tolerance) for ω ≈ 1.3 rad/s at t = 30 s: h³ = 3 ε t / (2 ω²).
template <class S>
S difference_step() {
  return S(3) * std::cbrt(std::numeric_limits<S>::epsilon());
}

/// Tolerance of (F(t+h) − F(t−h)) / (2h) against F'(t), per coefficient.
/// - Truncation: the central difference errs by h²/6 F'''(ξ), ξ ∈ (t − h, t + h); F''' is the
///   field three after F where the sample has it, else its central difference (second
///   difference) of the last field; a factor 4 covers ξ ≠ t and the estimate's own error.
/// - Rounding: t ± h is rounded by ε|t|/2, which moves F by |F'| ε|t|/2; F itself is computed
///   to a few ε of its magnitude (and of the phase ω t it takes a sine of, which is the same
///   term); the difference of two such values divided by 2h, times 8.
/// - The compared F' carries a few ε of its own.
template <class S>
S derivative_tolerance(S t, S h, S f_minus, S f_plus, S f_prime, S f_third) {
  const S eps = std::numeric_limits<S>::epsilon();
  const S truncation = h * h / S(6) * std::abs(f_third);
  const S rounding =
      eps * (std::abs(t) * std::abs(f_prime) + std::abs(f_minus) + std::abs(f_plus)) / (S(2) * h);
  return S(4) * truncation + S(8) * rounding + S(8) * eps * std::abs(f_prime) +
         std::numeric_limits<S>::min();
}

/// One coefficient's check; `worst` collects |difference| / tolerance.
template <class S>
::testing::AssertionResult check(const char* what, S t, S h, S f_minus, S f_plus, S difference,
                                 S f_prime, S f_third, S& worst) {
  const S tol = derivative_tolerance(t, h, f_minus, f_plus, f_prime, f_third);
  const S err = std::abs(difference / (S(2) * h) - f_prime);
  worst = std::max(worst, err / tol);
  if (err <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << what << " at t = " << t << ": central difference " << difference / (S(2) * h)
         << ", field " << f_prime << ", error " << err << " > tolerance " << tol;
}

}  // namespace trajectory_detail

template <class Case>
class TrajectoryConformance : public ::testing::Test {};

TYPED_TEST_SUITE_P(TrajectoryConformance);

TYPED_TEST_P(TrajectoryConformance, SatisfiesTheContract) {
  using T = typename TypeParam::Trajectory;
  using S = typename TypeParam::Scalar;
  static_assert(quadctl::is_trajectory<T, S>::value,
                "the type does not fulfil the Trajectory contract (trajectory_concept.hpp)");
  const T trajectory = TypeParam::make();
  EXPECT_TRUE(trajectory.sample(S(0)).is_finite());
}

TYPED_TEST_P(TrajectoryConformance, EveryFieldIsFinite) {
  using T = typename TypeParam::Trajectory;
  using S = typename TypeParam::Scalar;
  const T trajectory = TypeParam::make();
  for (int k = -1000; k <= 20000; ++k) {
    const S t = S(0.01) * static_cast<S>(k);
    ASSERT_TRUE(trajectory.sample(t).is_finite()) << "t = " << t;
  }
  for (const S t : {S(1e3), S(3600), S(1e4), S(86400), S(1e5), S(1e6), S(-1e3), S(-1e6)}) {
    EXPECT_TRUE(trajectory.sample(t).is_finite()) << "t = " << t;
  }
}

// Each field against the central difference of the field before it.
TYPED_TEST_P(TrajectoryConformance, DerivativesAreCentralDifferencesOfTheFieldBefore) {
  using T = typename TypeParam::Trajectory;
  using S = typename TypeParam::Scalar;
  using Sample = quadctl::TrajectorySample<S>;
  const T trajectory = TypeParam::make();
  const S h = trajectory_detail::difference_step<S>();
  S worst = S(0);
  for (int k = -10; k <= 300; ++k) {
    const S t = S(0.1) * static_cast<S>(k);
    const Sample m = trajectory.sample(t - h);
    const Sample c = trajectory.sample(t);
    const Sample p = trajectory.sample(t + h);
    // The derivatives beyond the snap, for the truncation estimates: p⁽⁵⁾ and p⁽⁶⁾.
    const quadctl::Vector3<S> crackle = (p.snap - m.snap) / (S(2) * h);
    const quadctl::Vector3<S> pop = (p.snap - S(2) * c.snap + m.snap) / (h * h);
    for (int i = 0; i < 3; ++i) {
      SCOPED_TRACE(::testing::Message() << "axis " << i);
      ASSERT_TRUE(trajectory_detail::check("velocity", t, h, m.position(i), p.position(i),
                                           p.position(i) - m.position(i), c.velocity(i), c.jerk(i),
                                           worst));
      ASSERT_TRUE(trajectory_detail::check("acceleration", t, h, m.velocity(i), p.velocity(i),
                                           p.velocity(i) - m.velocity(i), c.acceleration(i),
                                           c.snap(i), worst));
      ASSERT_TRUE(trajectory_detail::check("jerk", t, h, m.acceleration(i), p.acceleration(i),
                                           p.acceleration(i) - m.acceleration(i), c.jerk(i),
                                           crackle(i), worst));
      ASSERT_TRUE(trajectory_detail::check("snap", t, h, m.jerk(i), p.jerk(i),
                                           p.jerk(i) - m.jerk(i), c.snap(i), pop(i), worst));
    }
    const S yaw_jerk = (p.yaw_acceleration - m.yaw_acceleration) / (S(2) * h);
    const S yaw_snap =
        (p.yaw_acceleration - S(2) * c.yaw_acceleration + m.yaw_acceleration) / (h * h);
    ASSERT_TRUE(trajectory_detail::check("yaw_rate", t, h, m.yaw, p.yaw,
                                         quadctl::wrap_angle(p.yaw - m.yaw), c.yaw_rate, yaw_jerk,
                                         worst));
    ASSERT_TRUE(trajectory_detail::check("yaw_acceleration", t, h, m.yaw_rate, p.yaw_rate,
                                         p.yaw_rate - m.yaw_rate, c.yaw_acceleration, yaw_snap,
                                         worst));
  }
  std::printf("[ conformance ] trajectory (%s): derivatives worst %.3g of the tolerance\n",
              std::is_same<S, float>::value ? "float" : "double", static_cast<double>(worst));
}

REGISTER_TYPED_TEST_SUITE_P(TrajectoryConformance, SatisfiesTheContract, EveryFieldIsFinite,
                            DerivativesAreCentralDifferencesOfTheFieldBefore);

}  // namespace quadctl_conformance

/// Instantiates the trajectory conformance suite for TrajectoryType; the remaining argument is a
/// callable with no parameter that returns the trajectory to test.
#define QUADCTL_TRAJECTORY_CONFORMANCE(Name, TrajectoryType, ...)              \
  namespace quadctl_conformance {                                              \
  namespace {                                                                  \
  struct Name##TrajectoryCase {                                                \
    using Trajectory = TrajectoryType;                                         \
    using Scalar = ::quadctl_conformance::trajectory_scalar_t<TrajectoryType>; \
    static Trajectory make() { return (__VA_ARGS__)(); }                       \
  };                                                                           \
  INSTANTIATE_TYPED_TEST_SUITE_P(Name, TrajectoryConformance,                  \
                                 ::testing::Types<Name##TrajectoryCase>,       \
                                 ::quadctl_conformance::CaseIndexName);        \
  }                                                                            \
  }                                                                            \
  static_assert(true, "")
