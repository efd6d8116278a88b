// Accuracy of the inline sine, cosine and arctangent kernels (core/fast_trig.hpp) that replace the
// C library calls in the per-step paths: each must stay within 1 ulp of the exact value, so
// that the results of the library differ from the std:: versions only by rounding.
#include <gtest/gtest.h>

#include <quadctl/core/fast_trig.hpp>
#include <quadctl/geometry/rotation.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace {

// The reference is long double where it carries more digits than double (x86: 64 bits);
// elsewhere it is the C library itself, within 0.5 ulp of exact, hence the wider bound.
constexpr bool kExtendedReference = std::numeric_limits<long double>::digits > 53;
constexpr double kMaxUlp = kExtendedReference ? 1.0 : 1.5;

/// |value − reference| in units of the last place of the double nearest the reference.
double ulp_error(double value, long double reference) {
  const double nearest = static_cast<double>(reference);
  const double magnitude = std::abs(nearest);
  const double next = std::nextafter(magnitude, std::numeric_limits<double>::infinity());
  long double ulp = static_cast<long double>(next) - static_cast<long double>(magnitude);
  if (magnitude == 0.0) ulp = static_cast<long double>(std::numeric_limits<double>::denorm_min());
  return static_cast<double>(std::abs(static_cast<long double>(value) - reference) / ulp);
}

/// Samples of [−range, range], with a share of small and tiny values.
std::vector<double> samples(double range, std::uint64_t seed, int n) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> dist(-range, range);
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    double x = dist(gen);
    if (i % 7 == 0) x *= 1e-3;
    if (i % 11 == 0) x *= 1e-9;
    out.push_back(x);
  }
  return out;
}

TEST(FastTrig, SinCosDoubleWithinOneUlp) {
  for (const double range : {0.78, 1.6, 10.0, 1000.0, 1e5}) {
    double worst_sin = 0.0;
    double worst_cos = 0.0;
    for (const double x : samples(range, 42, 100000)) {
      double s = 0.0;
      double c = 0.0;
      quadctl::detail::sin_cos(x, s, c);
      const long double xl = static_cast<long double>(x);
      worst_sin = std::max(worst_sin, ulp_error(s, std::sin(xl)));
      worst_cos = std::max(worst_cos, ulp_error(c, std::cos(xl)));
    }
    EXPECT_LE(worst_sin, kMaxUlp) << "range " << range;
    EXPECT_LE(worst_cos, kMaxUlp) << "range " << range;
  }
}

TEST(FastTrig, SinCosDoubleNearMultiplesOfHalfPi) {
  double worst = 0.0;
  for (int k = -20000; k <= 20000; k += 3) {
    double x = static_cast<double>(k) * 1.5707963267948966;
    for (int step = 0; step < 4; ++step) {
      double s = 0.0;
      double c = 0.0;
      quadctl::detail::sin_cos(x, s, c);
      const long double xl = static_cast<long double>(x);
      worst = std::max({worst, ulp_error(s, std::sin(xl)), ulp_error(c, std::cos(xl))});
      x = std::nextafter(x, 1e9);
    }
  }
  EXPECT_LE(worst, kMaxUlp);
}

TEST(FastTrig, SinCosSpecialValues) {
  double s = 1.0;
  double c = 1.0;
  quadctl::detail::sin_cos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  quadctl::detail::sin_cos(std::numeric_limits<double>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  quadctl::detail::sin_cos(std::numeric_limits<double>::infinity(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  // Beyond the reduction range the C library is used, unchanged.
  quadctl::detail::sin_cos(1e300, s, c);
  EXPECT_EQ(s, std::sin(1e300));
  EXPECT_EQ(c, std::cos(1e300));
}

TEST(FastTrig, FloatUsesTheStandardLibrary) {
  for (const double xd : samples(10.0, 7, 1000)) {
    const float x = static_cast<float>(xd);
    const quadctl::SinCos<float> sc(x);
    EXPECT_EQ(sc.s, std::sin(x));
    EXPECT_EQ(sc.c, std::cos(x));
    EXPECT_EQ(quadctl::detail::arctan(x), std::atan(x));
  }
}

TEST(FastTrig, ArctanDoubleWithinOneUlp) {
  for (const double range : {0.5, 1.0, 2.0, 3.0, 10.0, 1e6, 1e20}) {
    double worst = 0.0;
    for (const double x : samples(range, 99, 100000)) {
      worst = std::max(
          worst, ulp_error(quadctl::detail::arctan(x), std::atan(static_cast<long double>(x))));
    }
    EXPECT_LE(worst, kMaxUlp) << "range " << range;
  }
  // The reduction breakpoints themselves.
  for (const double x : {0.4375, 0.6875, 1.1875, 2.4375}) {
    for (const double y : {std::nextafter(x, 0.0), x, std::nextafter(x, 10.0)}) {
      EXPECT_LE(ulp_error(quadctl::detail::arctan(y), std::atan(static_cast<long double>(y))),
                kMaxUlp)
          << y;
      EXPECT_LE(ulp_error(quadctl::detail::arctan(-y), std::atan(static_cast<long double>(-y))),
                kMaxUlp)
          << -y;
    }
  }
}

TEST(FastTrig, ArctanSpecialValues) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(quadctl::detail::arctan(0.0), 0.0);
  EXPECT_TRUE(std::signbit(quadctl::detail::arctan(-0.0)));
  EXPECT_EQ(quadctl::detail::arctan(inf), std::atan(inf));
  EXPECT_EQ(quadctl::detail::arctan(-inf), std::atan(-inf));
  EXPECT_EQ(quadctl::detail::arctan(1e300), std::atan(1e300));
  EXPECT_TRUE(std::isnan(quadctl::detail::arctan(std::numeric_limits<double>::quiet_NaN())));
}

TEST(FastTrig, EulerTrigMatchesSinCos) {
  const quadctl::Vector3<double> euler(0.3, -1.2, 7.5);
  const quadctl::EulerTrig<double> t(euler);
  const quadctl::SinCos<double> r(euler.x());
  const quadctl::SinCos<double> p(euler.y());
  const quadctl::SinCos<double> y(euler.z());
  EXPECT_EQ(t.sr, r.s);
  EXPECT_EQ(t.cr, r.c);
  EXPECT_EQ(t.sp, p.s);
  EXPECT_EQ(t.cp, p.c);
  EXPECT_EQ(t.sy, y.s);
  EXPECT_EQ(t.cy, y.c);
  EXPECT_NEAR(t.sy, std::sin(7.5), 1e-15);
  EXPECT_NEAR(t.cy, std::cos(7.5), 1e-15);
}

}  // namespace
