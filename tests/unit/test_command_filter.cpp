// quadctl::CommandFilter (control/command_filter.hpp) against the closed-form critically damped
// response, and the three ReferenceDerivatives options of the cascade (docs/errata.md E6.2):
// kNone gives zero roll/pitch reference derivatives, kAnalytic's rates match finite
// differences of the reference angles along a circle run, kCommandFilter reports the output
// of a critically damped filter of the raw reference angles (checked against an independent
// integration of the filter ODE written here).

#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/control/cascade_controller.hpp>
#include <quadctl/control/command_filter.hpp>
#include <quadctl/paper/paper_model.hpp>
#include <quadctl/simulation/closed_loop.hpp>
#include <quadctl/trajectory/ascending_circle.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

using quadctl::CommandFilter;
using quadctl::ControllerConfig;
using quadctl::ControlOutput;
using quadctl::EulerState;
using quadctl::ReferenceDerivatives;
using quadctl::TrajectorySample;
using quadctl::Vector2;
using quadctl::Vector3;

using quadctl_test::ScalarName;
using quadctl_test::Scalars;

template <class S>
double eps() {
  return static_cast<double>(std::numeric_limits<S>::epsilon());
}

// ---------------------------------------------------------------------------------------
// The filter itself.
// ---------------------------------------------------------------------------------------

template <class S>
class CommandFilterResponse : public ::testing::Test {};
TYPED_TEST_SUITE(CommandFilterResponse, Scalars, ScalarName);

// Step response from rest at 0 towards r, continuous solution of ẍ = −2ω ẋ − ω²(x − r):
//   x(t) = r (1 − (1 + ω t) e^{−ω t}),  ẋ(t) = r ω² t e^{−ω t},  ẍ(t) = r ω² (1 − ω t) e^{−ω t}.
// The filter is discretised exactly for a held input, so after k updates it must equal these
// at t = k h to rounding. Rounding: each update is a contraction (|eigenvalues| = e^{−ωh} < 1)
// adding a few eps of relative error, so the accumulated error stays ≲ 10 eps/(1 − e^{−ωh})
// relative to |r| (≈ 30 eps for ωh = 0.4); tolerance 100 eps (1 + 1/(ωh)) |r| ω^j for the
// j-th derivative. Three coefficients with different r check that they are independent.
TYPED_TEST(CommandFilterResponse, StepResponseMatchesClosedForm) {
  using S = TypeParam;
  struct Setting {
    double omega, h;
  };
  for (const Setting& set : {Setting{40.0, 0.01}, Setting{5.0, 0.002}, Setting{12.0, 0.05}}) {
    SCOPED_TRACE(::testing::Message() << "omega " << set.omega << " h " << set.h);
    CommandFilter<S, 3> f(static_cast<S>(set.omega), static_cast<S>(set.h));
    EXPECT_FALSE(f.initialised());
    f.reset(Eigen::Matrix<S, 3, 1>::Zero());
    EXPECT_TRUE(f.initialised());
    const Eigen::Vector3d r(1.0, -2.5, 0.3);
    const double w = set.omega;
    const double scale = 100.0 * eps<S>() * (1.0 + 1.0 / (w * set.h));
    const int steps = static_cast<int>(std::ceil(8.0 / (w * set.h)));  // to ω t = 8
    for (int k = 1; k <= steps; ++k) {
      f.update(r.cast<S>());
      const double t = k * set.h;
      const double decay = std::exp(-w * t);
      for (int i = 0; i < 3; ++i) {
        const double x = r(i) * (1.0 - (1.0 + w * t) * decay);
        const double v = r(i) * w * w * t * decay;
        const double a = r(i) * w * w * (1.0 - w * t) * decay;
        ASSERT_NEAR(static_cast<double>(f.value()(i)), x, scale * std::abs(r(i))) << "k=" << k;
        ASSERT_NEAR(static_cast<double>(f.rate()(i)), v, scale * std::abs(r(i)) * w) << "k=" << k;
        ASSERT_NEAR(static_cast<double>(f.accel()(i)), a, scale * std::abs(r(i)) * w * w)
            << "k=" << k;
      }
    }
  }
}

// The first update of an uninitialised filter starts at rest on the input; clear() restarts.
TYPED_TEST(CommandFilterResponse, FirstUpdateStartsAtRestOnTheInput) {
  using S = TypeParam;
  CommandFilter<S, 2> f(S(40), S(0.01));
  f.update(Vector2<S>(S(0.3), S(-0.2)));
  EXPECT_EQ(f.value(), Vector2<S>(S(0.3), S(-0.2)));
  EXPECT_EQ(f.rate(), Vector2<S>::Zero());
  EXPECT_EQ(f.accel(), Vector2<S>::Zero());
  f.update(Vector2<S>(S(1), S(1)));
  EXPECT_NE(f.rate(), Vector2<S>::Zero());
  f.clear();
  EXPECT_FALSE(f.initialised());
  f.update(Vector2<S>(S(-1), S(2)));
  EXPECT_EQ(f.value(), Vector2<S>(S(-1), S(2)));
  EXPECT_EQ(f.rate(), Vector2<S>::Zero());
}

// Rate and accel are the derivatives of the value: central differences of the sampled value
// (and rate) match them. With a held input the trajectory is smooth within a period and the
// step input makes it smooth everywhere after t = 0, so the central difference has error
// ≤ h² max|x⁽³⁾|/6 with |x⁽³⁾| = r ω³ |ω t − 2| e^{−ω t} ≤ 2 r ω³: tolerance
// r ω (ωh)²/3 for the rate, r ω² (ωh)²/3 for the accel (from |x⁽⁴⁾| ≤ 3 r ω⁴, 3/6 = 1/2:
// r ω² (ωh)²/2), plus rounding 4 eps |r|/h.
TYPED_TEST(CommandFilterResponse, RateAndAccelAreConsistentWithFiniteDifferences) {
  using S = TypeParam;
  const double w = 20.0, h = 0.0025, r = 1.7;  // ωh = 0.05
  CommandFilter<S, 1> f(static_cast<S>(w), static_cast<S>(h));
  f.reset(Eigen::Matrix<S, 1, 1>::Zero());
  std::vector<double> x, v, a;
  for (int k = 0; k < 200; ++k) {
    x.push_back(static_cast<double>(f.value()(0)));
    v.push_back(static_cast<double>(f.rate()(0)));
    a.push_back(static_cast<double>(f.accel()(0)));
    f.update(Eigen::Matrix<S, 1, 1>(static_cast<S>(r)));
  }
  const double tol_rate = r * w * (w * h) * (w * h) / 3.0 + 4.0 * eps<S>() * r / h;
  const double tol_accel = r * w * w * (w * h) * (w * h) / 2.0 + 4.0 * eps<S>() * r * w / h;
  for (std::size_t k = 2; k + 1 < x.size(); ++k) {  // k ≥ 2: both neighbours after the step
    EXPECT_NEAR((x[k + 1] - x[k - 1]) / (2.0 * h), v[k], tol_rate) << "k=" << k;
    EXPECT_NEAR((v[k + 1] - v[k - 1]) / (2.0 * h), a[k], tol_accel) << "k=" << k;
  }
  // The tolerances are small against the signal: peak rate r ω/e ≈ 12.5, tol ≈ 0.03.
  EXPECT_LT(tol_rate, 0.01 * r * w / std::exp(1.0));
}

// Stable for ωh ≫ 1 (the exact discretisation has eigenvalue e^{−ωh}, inside the unit circle
// for every h > 0): the step response never overshoots (critically damped), stays finite, and
// settles on the input; a fast sinusoidal input stays bounded by its amplitude.
TYPED_TEST(CommandFilterResponse, StableForLargeOmegaTimesStep) {
  using S = TypeParam;
  for (double wh : {2.0, 10.0, 50.0, 1e3, 1e6}) {
    SCOPED_TRACE(::testing::Message() << "omega h = " << wh);
    const double h = 0.01;
    CommandFilter<S, 1> f(static_cast<S>(wh / h), static_cast<S>(h));
    f.reset(Eigen::Matrix<S, 1, 1>::Zero());
    const S r = S(2);
    S previous = S(0);
    for (int k = 0; k < 200; ++k) {
      f.update(Eigen::Matrix<S, 1, 1>(r));
      const S x = f.value()(0);
      ASSERT_TRUE(std::isfinite(x) && std::isfinite(f.rate()(0)) && std::isfinite(f.accel()(0)));
      ASSERT_GE(x, previous - S(4) * std::numeric_limits<S>::epsilon()) << "k=" << k;
      ASSERT_LE(x, r * (S(1) + S(4) * std::numeric_limits<S>::epsilon())) << "k=" << k;
      previous = x;
    }
    EXPECT_NEAR(f.value()(0), r, S(8) * std::numeric_limits<S>::epsilon() * r);
    // Alternating input at the Nyquist rate: bounded by the amplitude.
    f.reset(Eigen::Matrix<S, 1, 1>::Zero());
    for (int k = 0; k < 200; ++k) {
      f.update(Eigen::Matrix<S, 1, 1>((k % 2 == 0) ? S(1) : S(-1)));
      ASSERT_LE(std::abs(f.value()(0)), S(1) + S(1e-5)) << "k=" << k;
      ASSERT_TRUE(std::isfinite(f.rate()(0)) && std::isfinite(f.accel()(0)));
    }
  }
}

// ---------------------------------------------------------------------------------------
// The ReferenceDerivatives options in the cascade.
// ---------------------------------------------------------------------------------------

/// Samples of one closed-loop circle run: for each control step k (at t_k), the plant state
/// and reference the controller saw and its output.
template <class S>
struct Recording {
  std::vector<EulerState<S>> state;
  std::vector<TrajectorySample<S>> reference;
  std::vector<ControlOutput<S>> output;
};

/// The circle2160 scenario of docs/scenarios-and-metrics.md S1 with a yaw rate of 0.3 rad/s (so
/// that the yaw terms of the transformation matter), paper model, `duration` seconds.
template <class S>
Recording<S> circle_run(ReferenceDerivatives option, S dt, S duration) {
  const quadctl::QuadrotorParameters<S> p{};
  ControllerConfig<S> c;
  c.derivatives = option;
  c.control_period = dt;
  quadctl::StateTransformationController<S> ctl(p, c);
  const quadctl::PaperModel<S> model(p);
  const auto traj = quadctl::AscendingCircle<S>::from_degrees(S(2160), S(20), S(1), S(0.1), S(0.3));
  EulerState<S> x;
  x.position = Vector3<S>(S(0), S(1), S(0));
  quadctl::SimulationConfig<S> sc;
  sc.duration = duration;
  sc.control_period = dt;
  Recording<S> rec;
  rec.state.push_back(x);
  auto observer = [&](const auto& s) {
    // The reference the step at t_k = k·dt saw (computed as simulate() does).
    rec.reference.push_back(traj.sample(static_cast<S>(s.period - 1) * dt));
    rec.output.push_back(*s.control);
    rec.state.push_back(*s.state);  // state at t_{k+1}: the next step's input
    return true;
  };
  const auto result = quadctl::simulate(model, ctl, traj, x, sc, observer);
  EXPECT_EQ(result.status, quadctl::SimulationStatus::kCompleted);
  rec.state.pop_back();
  return rec;
}

template <class S>
class ReferenceDerivativeOptions : public ::testing::Test {};
TYPED_TEST_SUITE(ReferenceDerivativeOptions, Scalars, ScalarName);

// kNone: zero roll/pitch reference rates and accelerations at every step (the ablation), the
// yaw reference derivatives passed through, and the same raw reference angles as kAnalytic
// for the same state and reference.
TYPED_TEST(ReferenceDerivativeOptions, NoneGivesZeroRollPitchDerivatives) {
  using S = TypeParam;
  const Recording<S> rec = circle_run<S>(ReferenceDerivatives::kNone, S(0.01), S(4));
  ControllerConfig<S> analytic_config;
  analytic_config.derivatives = ReferenceDerivatives::kAnalytic;
  quadctl::StateTransformationController<S> analytic(quadctl::QuadrotorParameters<S>{},
                                                     analytic_config);
  double max_analytic_rate = 0.0;
  for (std::size_t k = 0; k < rec.output.size(); ++k) {
    const ControlOutput<S>& o = rec.output[k];
    ASSERT_EQ(o.reference_euler_rate.template head<2>(), Vector2<S>::Zero()) << "k=" << k;
    ASSERT_EQ(o.reference_euler_accel.template head<2>(), Vector2<S>::Zero()) << "k=" << k;
    ASSERT_EQ(o.reference_euler.z(), rec.reference[k].yaw);
    ASSERT_EQ(o.reference_euler_rate.z(), rec.reference[k].yaw_rate);
    ASSERT_EQ(o.reference_euler_accel.z(), rec.reference[k].yaw_acceleration);
    ControlOutput<S> a;
    analytic.step(rec.state[k], rec.reference[k], a);
    ASSERT_EQ(o.reference_euler, a.reference_euler) << "k=" << k;
    max_analytic_rate = std::max(
        max_analytic_rate,
        static_cast<double>(a.reference_euler_rate.template head<2>().cwiseAbs().maxCoeff()));
  }
  // On this run the analytic derivatives are far from zero: kNone really removes something.
  EXPECT_GT(max_analytic_rate, 1.0);
}

// kAnalytic: the reported φ̇_d, θ̇_d match central differences of the reported φ_d, θ_d along
// the closed-loop circle run (at steps where no guard acted at k−1, k, k+1).
// Why not to rounding: with zero-order hold the thrust u1 (and so the plant's acceleration)
// jumps at every sample by O(h), so φ_d(t) has a kink at each t_k; the analytic rate is the
// derivative just after t_k (with the new input), the central difference averages both
// sides. The mismatch is therefore O(h) in the transient (measured 5.2e-3 rad/s at
// h = 0.01 s, peak rate 2.07 rad/s), and O(h²) once the inputs vary smoothly (8e-5 after
// 3 s). Tolerances: 1.5e-2 over the run (< 1% of the peak rate), 5e-4 after 3 s; and the
// O(h) scaling is checked by halving h twice. A missing chain-rule term (yaw, ũ1 or ȧ)
// would leave errors of O(0.1–1) rad/s.
TYPED_TEST(ReferenceDerivativeOptions, AnalyticRatesMatchFiniteDifferencesAlongCircle) {
  using S = TypeParam;
  auto max_errors = [](S dt) {
    const Recording<S> rec = circle_run<S>(ReferenceDerivatives::kAnalytic, dt, S(8));
    double all = 0.0, steady = 0.0, peak = 0.0, accel_steady = 0.0, accel_peak = 0.0;
    int compared = 0;
    const double h = static_cast<double>(dt);
    for (std::size_t k = 1; k + 1 < rec.output.size(); ++k) {
      if (!rec.output[k - 1].status.ok() || !rec.output[k].status.ok() ||
          !rec.output[k + 1].status.ok())
        continue;
      ++compared;
      for (int i = 0; i < 2; ++i) {
        const double fd = (static_cast<double>(rec.output[k + 1].reference_euler(i)) -
                           static_cast<double>(rec.output[k - 1].reference_euler(i))) /
                          (2.0 * h);
        const double rate = static_cast<double>(rec.output[k].reference_euler_rate(i));
        all = std::max(all, std::abs(fd - rate));
        peak = std::max(peak, std::abs(rate));
        const double fd_accel = (static_cast<double>(rec.output[k + 1].reference_euler_rate(i)) -
                                 static_cast<double>(rec.output[k - 1].reference_euler_rate(i))) /
                                (2.0 * h);
        const double accel = static_cast<double>(rec.output[k].reference_euler_accel(i));
        accel_peak = std::max(accel_peak, std::abs(accel));
        if (static_cast<double>(k) * h > 3.0) {
          steady = std::max(steady, std::abs(fd - rate));
          accel_steady = std::max(accel_steady, std::abs(fd_accel - accel));
        }
      }
    }
    EXPECT_GT(compared, static_cast<int>(rec.output.size()) * 9 / 10);
    return std::array<double, 5>{all, steady, peak, accel_steady, accel_peak};
  };
  const std::array<double, 5> e1 = max_errors(S(0.01));
  EXPECT_GT(e1[2], 1.5);  // the reference angles really move (peak ≈ 2 rad/s)
  EXPECT_LT(e1[0], 1.5e-2);
  EXPECT_LT(e1[1], 5e-4);
  // Steady state, the analytic second derivative also matches (measured 1.5e-3 rad/s² of a
  // 4.9 rad/s² peak: O(h) as above). In the transient it does not, by design: it assumes the
  // loop tracks its command (e⃛ = ċ − r⃛, docs/errata.md E6.3), which the attitude lag violates.
  EXPECT_GT(e1[4], 3.0);
  EXPECT_LT(e1[3], 1e-2);
  // O(h): a quarter of the step gives (about) a quarter of the transient error.
  const std::array<double, 5> e4 = max_errors(S(0.0025));
  EXPECT_LT(e4[0], 0.4 * e1[0]);
}

/// Independent implementation of the continuous critically damped filter: RK4 on
/// ẍ = −2ω ẋ − ω²(x − r) with r held, 200 sub-steps per period (local error ~(ωh/200)⁵,
/// negligible).
struct ReferenceFilter {
  double w;
  Eigen::Vector2d x = Eigen::Vector2d::Zero(), v = Eigen::Vector2d::Zero();
  Eigen::Vector2d a(const Eigen::Vector2d& r) const { return -2.0 * w * v - w * w * (x - r); }
  void advance(const Eigen::Vector2d& r, double h) {
    const int n = 200;
    const double s = h / n;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d x0 = x, v0 = v;
      auto acc = [&](const Eigen::Vector2d& xx, const Eigen::Vector2d& vv) {
        return Eigen::Vector2d(-2.0 * w * vv - w * w * (xx - r));
      };
      const Eigen::Vector2d k1x = v0, k1v = acc(x0, v0);
      const Eigen::Vector2d k2x = v0 + 0.5 * s * k1v, k2v = acc(x0 + 0.5 * s * k1x, k2x);
      const Eigen::Vector2d k3x = v0 + 0.5 * s * k2v, k3v = acc(x0 + 0.5 * s * k2x, k3x);
      const Eigen::Vector2d k4x = v0 + s * k3v, k4v = acc(x0 + s * k3x, k4x);
      x = x0 + s / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
      v = v0 + s / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
  }
};

// kCommandFilter: the reported roll/pitch reference and its derivatives are the critically
// damped filter (ω = filter_natural_frequency) of the raw angles. The raw angles at each step
// are what kNone reports for the same state and reference (they do not depend on the
// derivative option). Semantics checked: the first step starts at rest on the raw angle;
// step k reports the filter state after one period with the input held at raw_k.
// Tolerance: the independent integration is exact to ~1e-12; the library's float rounding
// is ≲ 100 eps relative to the angles (≤ 1 rad), rates (× ω) and accelerations (× ω²).
TYPED_TEST(ReferenceDerivativeOptions, CommandFilterFiltersTheRawAngles) {
  using S = TypeParam;
  const S dt = S(0.01);
  const Recording<S> rec = circle_run<S>(ReferenceDerivatives::kCommandFilter, dt, S(4));
  ControllerConfig<S> none_config;
  none_config.derivatives = ReferenceDerivatives::kNone;
  quadctl::StateTransformationController<S> none(quadctl::QuadrotorParameters<S>{}, none_config);
  const double w = static_cast<double>(ControllerConfig<S>{}.filter_natural_frequency);
  ReferenceFilter ref{w};
  double max_lag = 0.0;
  for (std::size_t k = 0; k < rec.output.size(); ++k) {
    ControlOutput<S> raw_out;
    none.step(rec.state[k], rec.reference[k], raw_out);
    const Eigen::Vector2d raw = raw_out.reference_euler.template head<2>().template cast<double>();
    if (k == 0) {
      ref.x = raw;  // starts at rest on the first raw value
    } else {
      ref.advance(raw, static_cast<double>(dt));
    }
    const ControlOutput<S>& o = rec.output[k];
    const double tol = 1e-9 + 100.0 * eps<S>();
    for (int i = 0; i < 2; ++i) {
      ASSERT_NEAR(static_cast<double>(o.reference_euler(i)), ref.x(i), tol) << "k=" << k;
      ASSERT_NEAR(static_cast<double>(o.reference_euler_rate(i)), ref.v(i), tol * w) << "k=" << k;
      ASSERT_NEAR(static_cast<double>(o.reference_euler_accel(i)), ref.a(raw)(i), tol * w * w)
          << "k=" << k;
    }
    // Yaw is not filtered: ψ_d and its derivatives come from the trajectory.
    ASSERT_EQ(o.reference_euler.z(), rec.reference[k].yaw);
    ASSERT_EQ(o.reference_euler_rate.z(), rec.reference[k].yaw_rate);
    max_lag = std::max(max_lag, (raw - ref.x).cwiseAbs().maxCoeff());
  }
  // The filter really filters (lags the raw angles), so the comparison is not trivial.
  EXPECT_GT(max_lag, 1e-3);
}

}  // namespace
