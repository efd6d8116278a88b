// Property tests of both cascade controllers and the rotor map, float and double, with the
// decoder and the properties of tests/fuzz/controller_properties.hpp (shared with the libFuzzer
// target, tests/fuzz/fuzz_controller.cpp).
//
// 1. PropertyRandomInputs.ClassesAndPropertiesFloatAndDouble (CI, bounded): a fixed number
//    of random cases (fixed seed, splitmix64 streams) per scalar type, drawn from every input,
//    parameter and configuration class of controller_properties.hpp (nominal circle, wide,
//    special values, angle and collective edges, huge derivatives, log-uniform, raw bits;
//    physical, extreme-but-valid and invalid parameters and configurations; the known
//    reproducers). Every property must hold on every step; coverage assertions check that
//    every class, every flag and every property was reached. Prints the per-property table.
// 2. PropertyKnownReproducers.*: the cases an independent probe found, one test each, so that
//    they stay fixed; PropertyNewFindings.*: what this test found on the attitude-first
//    headers (see KnownCase in controller_properties.hpp).
// 3. PropertyLongRun.FromEnvironment: the long run, skipped unless QUADCTL_PROPERTY_STEPS is
//    set. Run it as (one command line)
//
//      QUADCTL_PROPERTY_STEPS=100000000 build/test/tests/quadctl_tests
//          --gtest_filter='PropertyLongRun.*'
//
//    with any build of quadctl_tests. RelWithDebInfo runs 2.4e5 to 3e5 steps/s on the loaded
//    2-core development machine (about 4e5 per second of CPU): 5 to 7 minutes for 1e8. Optional:
//    QUADCTL_PROPERTY_SEED=n (another stream; run two processes with different seeds to use
//    two cores) and QUADCTL_PROPERTY_IGNORE=name,name (count those properties' failures but do
//    not fail the test). It prints the number of steps, cases, valid and invalid
//    configurations, steps per class, and per property how often it was checked and how often
//    it failed, then the first failing case of each property (parameters, config, states,
//    references), and fails if any property failed.

#include <gtest/gtest.h>

#include "fuzz/controller_properties.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string>

namespace {

using quadctl_fuzz::ByteReader;
using quadctl_fuzz::Case;
using quadctl_fuzz::Tally;

// Cases per scalar type in the CI run: about 2 million steps in all, about 4 s of CPU in
// RelWithDebInfo. Unoptimised or sanitizer builds (the asan-ubsan preset: Debug, ASan and
// UBSan, about 150 times slower) run a hundredth; their coverage thresholds scale along.
#if defined(__SANITIZE_ADDRESS__)
#define QUADCTL_PROPERTY_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define QUADCTL_PROPERTY_SANITIZED 1
#endif
#endif
#if defined(__OPTIMIZE__) && !defined(QUADCTL_PROPERTY_SANITIZED)
constexpr long kCasesPerScalar = 200000;
#else
constexpr long kCasesPerScalar = 2000;
#endif
constexpr std::uint64_t kSeed = 0x5eed'2024'0006ULL;

/// Case i of the stream with seed `seed`, run on every component.
template <class S>
void run_indexed_case(std::uint64_t seed, long i, Tally<S>& t) {
  ByteReader r(ByteReader::mix(seed ^ (static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL)));
  quadctl_fuzz::run_case<S>(r, quadctl_fuzz::kAll, t);
}

/// Fails the test for every property that failed (unless ignored), with the first reproducer.
template <class S>
void expect_no_failures(const Tally<S>& t, const char* scalar) {
  for (int p = 0; p < quadctl_fuzz::kPropertyCount; ++p) {
    if (t.failed[p] == 0 || (t.ignored & (1u << p)) != 0u) continue;
    ADD_FAILURE() << scalar << ": property " << quadctl_fuzz::property_name(p) << " failed on "
                  << t.failed[p] << " of " << t.checked[p] << " checks; first ("
                  << t.first[p].component << ", step " << t.first[p].step
                  << "): " << t.first[p].message << " (case printed above)";
  }
}

template <class S>
void expect_coverage(const Tally<S>& t, const char* scalar) {
  SCOPED_TRACE(scalar);
  for (quadctl::StatusFlag flag : quadctl::kAllStatusFlags) {
    EXPECT_NE(t.flags_seen & static_cast<std::uint32_t>(flag), 0u)
        << "no step reached " << quadctl::to_string(flag);
  }
  for (int i = 0; i < static_cast<int>(quadctl_fuzz::ParamClass::kCount); ++i)
    EXPECT_GT(t.param_class[i], t.cases / 20)
        << "parameter class " << to_string(static_cast<quadctl_fuzz::ParamClass>(i));
  for (int i = 0; i < static_cast<int>(quadctl_fuzz::ConfigClass::kCount); ++i)
    EXPECT_GT(t.config_class[i], t.cases / 20)
        << "config class " << to_string(static_cast<quadctl_fuzz::ConfigClass>(i));
  for (int i = 0; i < static_cast<int>(quadctl_fuzz::InputClass::kCount); ++i) {
    const long expected =
        i == static_cast<int>(quadctl_fuzz::InputClass::kKnown) ? t.cases / 1000 : t.steps / 100;
    EXPECT_GT(t.input_class[i], expected)
        << "input class " << to_string(static_cast<quadctl_fuzz::InputClass>(i));
  }
  for (int i = 0; i < static_cast<int>(quadctl_fuzz::RequestClass::kCount); ++i)
    EXPECT_GT(t.request_class[i], t.rotor_calls / 20)
        << "request class " << to_string(static_cast<quadctl_fuzz::RequestClass>(i));
  if (t.cases >= 50000) {  // one case in 256 is a known one: too few in the short run
    for (int k = 0; k < quadctl_fuzz::kKnownCaseCount; ++k)
      EXPECT_GT(t.known[k], 0) << "known case " << quadctl_fuzz::known_case_name(k);
  }
  // Every property was really exercised (not vacuously true): the rarest, the no-error
  // properties, are checked on about 2 % of the steps.
  for (int p = 0; p < quadctl_fuzz::kPropertyCount; ++p)
    EXPECT_GT(t.checked[p], t.steps / 1000) << "property " << quadctl_fuzz::property_name(p);
  EXPECT_GT(t.nominal_steps, t.steps / 40) << "too few steps without any flag";
  EXPECT_GT(t.unsaturated_steps, t.steps / 15) << "too few steps without rotor saturation";
  EXPECT_GT(t.valid_configs, t.cases / 2);
  EXPECT_LT(t.extreme_param_rejected, t.param_class[1] / 4)
      << "the extreme-valid parameter builder is rejected too often";
  EXPECT_LT(t.extreme_config_rejected, (t.config_class[1] + t.config_class[2]) / 4)
      << "the extreme configuration builders are rejected too often";
}

TEST(PropertyRandomInputs, ClassesAndPropertiesFloatAndDouble) {
  auto f64 = std::make_unique<Tally<double>>();
  auto f32 = std::make_unique<Tally<float>>();
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < kCasesPerScalar; ++i) {
    run_indexed_case<double>(kSeed, i, *f64);
    run_indexed_case<float>(kSeed, i, *f32);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  quadctl_fuzz::print_tally(stdout, *f64, "double");
  quadctl_fuzz::print_tally(stdout, *f32, "float");
  std::printf("[ property ] %ld steps in %.2f s (%.0f steps/s)\n", f64->steps + f32->steps, seconds,
              static_cast<double>(f64->steps + f32->steps) / seconds);
  std::fflush(stdout);
  expect_no_failures(*f64, "double");
  expect_no_failures(*f32, "float");
  expect_coverage(*f64, "double");
  expect_coverage(*f32, "float");
}

// The long run (see the top of the file).
std::uint32_t ignored_from_environment() {
  std::uint32_t ignored = 0;
  const char* list = std::getenv("QUADCTL_PROPERTY_IGNORE");
  if (list == nullptr) return 0;
  const std::string s(list);
  for (int p = 0; p < quadctl_fuzz::kPropertyCount; ++p) {
    const std::string name = quadctl_fuzz::property_name(p);
    std::size_t pos = 0;
    while ((pos = s.find(name, pos)) != std::string::npos) {
      const bool starts = pos == 0 || s[pos - 1] == ',';
      const bool ends = pos + name.size() == s.size() || s[pos + name.size()] == ',';
      if (starts && ends) ignored |= 1u << p;
      pos += name.size();
    }
  }
  return ignored;
}

TEST(PropertyLongRun, FromEnvironment) {
  const char* steps_env = std::getenv("QUADCTL_PROPERTY_STEPS");
  if (steps_env == nullptr) GTEST_SKIP() << "set QUADCTL_PROPERTY_STEPS=N to run N steps";
  const double target = std::strtod(steps_env, nullptr);
  ASSERT_GT(target, 0.0) << "QUADCTL_PROPERTY_STEPS must be a positive number";
  const char* seed_env = std::getenv("QUADCTL_PROPERTY_SEED");
  const std::uint64_t seed =
      seed_env != nullptr ? std::strtoull(seed_env, nullptr, 0) : 0x10e9'2024'0001ULL;
  auto f64 = std::make_unique<Tally<double>>();
  auto f32 = std::make_unique<Tally<float>>();
  f64->ignored = f32->ignored = ignored_from_environment();
  const auto start = std::chrono::steady_clock::now();
  double next_report = target / 10;
  long i = 0;
  while (static_cast<double>(f64->steps + f32->steps) < target) {
    run_indexed_case<double>(seed, i, *f64);
    run_indexed_case<float>(seed, i, *f32);
    ++i;
    const double done = static_cast<double>(f64->steps + f32->steps);
    if (done >= next_report) {
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr,
                   "[ long run ] %.0f steps, %ld cases, %.1f s, %.0f steps/s, failures %ld\n", done,
                   2 * i, s, done / s, f64->total_failures() + f32->total_failures());
      next_report += target / 10;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  quadctl_fuzz::print_tally(stdout, *f64, "double");
  quadctl_fuzz::print_tally(stdout, *f32, "float");
  std::printf("[ long run ] seed %llu: %ld steps, %ld cases in %.1f s (%.0f steps/s)\n",
              static_cast<unsigned long long>(seed), f64->steps + f32->steps, 2 * i, seconds,
              static_cast<double>(f64->steps + f32->steps) / seconds);
  std::fflush(stdout);
  expect_no_failures(*f64, "double");
  expect_no_failures(*f32, "float");
}

// ----------------------------------------------------------------------------------------
// The checker itself must be able to fail: deliberately wrong outputs are caught, each by the
// property it belongs to.

template <class S, class Law>
std::uint32_t failed_properties(const quadctl::CascadeController<S, Law>& ctl,
                                const quadctl::EulerState<S>& x,
                                const quadctl::TrajectorySample<S>& ref,
                                const quadctl::ControlOutput<S>& o) {
  quadctl_fuzz::Verdict v;
  quadctl_fuzz::check_step(ctl, x, ref, o, o.status, quadctl_fuzz::StepContext{true, true, true},
                           v);
  return v.failed;
}

constexpr std::uint32_t bit(quadctl_fuzz::Property p) { return 1u << static_cast<int>(p); }

TEST(PropertyRandomInputs, CheckerRejectsContradictoryOutputs) {
  using Scalar = double;
  using quadctl_fuzz::Property;
  const quadctl::QuadrotorParameters<Scalar> params;
  quadctl::StateTransformationController<Scalar> ctl(params, quadctl::ControllerConfig<Scalar>{});
  quadctl::EulerState<Scalar> x;
  x.position.y() = 1.0;
  quadctl::TrajectorySample<Scalar> ref;
  ref.position.y() = 1.0;
  ref.acceleration.x() = 2.0;
  quadctl::ControlOutput<Scalar> out;
  const quadctl::Status s = ctl.step(x, ref, out);
  ASSERT_EQ(quadctl_fuzz::check_step(ctl, x, ref, out, s, true), nullptr);

  quadctl::ControlOutput<Scalar> nan_out = out;
  nan_out.errors.position.y() = std::numeric_limits<Scalar>::quiet_NaN();
  EXPECT_NE(failed_properties(ctl, x, ref, nan_out) & bit(Property::kOutputFinite), 0u);

  quadctl::ControlOutput<Scalar> fast = out;
  fast.rotor_speed(2) = params.max_rotor_speed * 1.01;
  EXPECT_NE(failed_properties(ctl, x, ref, fast) & bit(Property::kSpeedWithinLimits), 0u);

  quadctl::ControlOutput<Scalar> zero;  // "no error flag but zero output"
  EXPECT_NE(failed_properties(ctl, x, ref, zero), 0u);

  quadctl::ControlOutput<Scalar> flagged = out;  // a saturation flag that did not act
  flagged.status.set(quadctl::StatusFlag::kThrustSaturated);
  EXPECT_NE(failed_properties(ctl, x, ref, flagged) & bit(Property::kStatusConsistent), 0u);

  quadctl::ControlOutput<Scalar> invalid = out;  // kInvalidConfiguration with valid config
  invalid.status.set(quadctl::StatusFlag::kInvalidConfiguration);
  EXPECT_NE(failed_properties(ctl, x, ref, invalid) & bit(Property::kInvalidConfiguration), 0u);

  quadctl::ControlOutput<Scalar> tilted = out;  // reference beyond the tilt limit
  tilted.reference_euler.y() = 1.1 * ctl.config().limits.max_reference_tilt;
  EXPECT_NE(failed_properties(ctl, x, ref, tilted) & bit(Property::kTiltWithinLimit), 0u);
  EXPECT_NE(failed_properties(ctl, x, ref, tilted) & bit(Property::kTiltRealisesCommand), 0u);

  quadctl::ControlOutput<Scalar> other_command = out;  // not the position law's command
  other_command.commanded_accel.x() *= 0.5;
  EXPECT_NE(failed_properties(ctl, x, ref, other_command) & bit(Property::kTiltLimitTruthful), 0u);

  quadctl::ControlOutput<Scalar> fallback_without_error = out;  // an error on a physical input
  fallback_without_error.status.set(quadctl::StatusFlag::kNonFiniteCommand);
  EXPECT_NE(
      failed_properties(ctl, x, ref, fallback_without_error) & bit(Property::kNoErrorPhysical), 0u);

  // Rotor map: a saturated request whose torque is zeroed, and one whose torque fits but is
  // not kept.
  const quadctl::Vector4<Scalar> hover(9.806, 0.0, 0.0, 0.0);
  quadctl::RotorCommand<Scalar> cmd = quadctl::input_to_rotor_speeds(params, hover);
  ASSERT_EQ(quadctl_fuzz::check_rotor_command(params, hover, cmd), nullptr);
  cmd.speed(0) = -1.0;
  EXPECT_NE(quadctl_fuzz::check_rotor_command(params, hover, cmd), nullptr);
  const quadctl::Vector4<Scalar> roll(9.806, 0.5, 0.0, 0.0);
  quadctl::RotorCommand<Scalar> zeroed = quadctl::input_to_rotor_speeds(params, hover);
  zeroed.status.set(quadctl::StatusFlag::kRollPitchTorqueSaturated);
  quadctl_fuzz::Verdict v;
  quadctl_fuzz::check_rotor_command(params, roll, zeroed, v);
  EXPECT_NE(v.failed & bit(Property::kRollPitchPriority), 0u);
  EXPECT_NE(v.failed & bit(Property::kAttitudeFirstAllocation), 0u);
  const quadctl::Vector4<Scalar> huge_roll(9.806, 1e3, 1e3, 0.0);
  quadctl_fuzz::Verdict vz;
  quadctl_fuzz::check_rotor_command(params, huge_roll, zeroed, vz);
  EXPECT_NE(vz.failed & bit(Property::kRollPitchNotZeroed), 0u);
  quadctl::RotorCommand<Scalar> unflagged = quadctl::input_to_rotor_speeds(params, hover);
  quadctl_fuzz::Verdict vu;
  quadctl_fuzz::check_rotor_command(params, roll, unflagged, vu);
  EXPECT_NE(vu.failed & bit(Property::kRollPitchFlagTruthful), 0u);
}

// ----------------------------------------------------------------------------------------
// The known reproducers (each failed on the headers of the day they were found).

/// Runs known case k (both controllers, the rotor map and its round trip) and expects every
/// property to hold (an invalid configuration must then give kInvalidConfiguration and an
/// all-zero output: validate() rejecting the case is one acceptable fix).
template <class S>
void expect_known_case_holds(int k) {
  const char* scalar = sizeof(S) == 8 ? "double" : "float";
  SCOPED_TRACE(std::string(scalar) + ", " + quadctl_fuzz::known_case_name(k));
  Case<S> c;
  quadctl_fuzz::known_case<S>(k, c);
  auto t = std::make_unique<Tally<S>>();
  quadctl_fuzz::run_decoded_case(c, quadctl_fuzz::kAll, *t);
  if (t->total_failures() > 0) {
    std::printf("[ known    ] %s, %s:\n", scalar, quadctl_fuzz::known_case_name(k));
    quadctl_fuzz::print_case(stdout, c, c.steps - 1);
    std::fflush(stdout);
  }
  expect_no_failures(*t, scalar);
}

template <class S>
void expect_known_cases_hold(std::initializer_list<int> cases) {
  for (int k : cases) expect_known_case_holds<S>(k);
}

// b = d = 3e-308 (float 1.2e-38), l = 1, rotor speeds 0 … 1.3e154 (float 1.8e19): validate()
// accepted it and every step gave u1 = +inf (the forward map's Σ Ω² overflows).
TEST(PropertyKnownReproducers, TinyThrustFactorAndHugeRotorSpeeds) {
  using quadctl_fuzz::KnownCase;
  expect_known_cases_hold<double>(
      {KnownCase::kTinyFactorsHugeSpeedsHover, KnownCase::kTinyFactorsHugeSpeedsCircle});
  expect_known_cases_hold<float>(
      {KnownCase::kTinyFactorsHugeSpeedsHover, KnownCase::kTinyFactorsHugeSpeedsCircle});
}

// Ω_max² subnormal and rounded up (float Ω_max = 7.30004662e-21, double 9.94e-161), climbing:
// rotor speeds beyond max_rotor_speed.
TEST(PropertyKnownReproducers, SubnormalSquaredMaxRotorSpeed) {
  expect_known_case_holds<double>(quadctl_fuzz::KnownCase::kSubnormalMaxSpeedSquared);
  expect_known_case_holds<float>(quadctl_fuzz::KnownCase::kSubnormalMaxSpeedSquared);
}

// Ω_min² subnormal: rotor speeds below min_rotor_speed when roll torque saturates.
TEST(PropertyKnownReproducers, SubnormalSquaredMinRotorSpeed) {
  expect_known_case_holds<double>(quadctl_fuzz::KnownCase::kSubnormalMinSpeedSquared);
  expect_known_case_holds<float>(quadctl_fuzz::KnownCase::kSubnormalMinSpeedSquared);
}

// limits.min_collective_acceleration = 1e-310 (float 1e-40): every step at the floor fell
// back to hover (1/ũ1 overflows).
TEST(PropertyKnownReproducers, SubnormalCollectiveAccelerationFloor) {
  expect_known_case_holds<double>(quadctl_fuzz::KnownCase::kSubnormalCollectiveFloor);
  expect_known_case_holds<float>(quadctl_fuzz::KnownCase::kSubnormalCollectiveFloor);
}

// Snap (1e307, 1e307, 0) (float (3e37, 3e37, 0)) at rest.
TEST(PropertyKnownReproducers, HugeSnapAtRest) {
  expect_known_case_holds<double>(quadctl_fuzz::KnownCase::kHugeSnapAtRest);
  expect_known_case_holds<float>(quadctl_fuzz::KnownCase::kHugeSnapAtRest);
}

// Reference acceleration (3e38, 3e38, 0) in float (double 1.5e308): |a_h| overflows and the
// tilt limit scaled the command to zero (no tilt at all, flag set).
TEST(PropertyKnownReproducers, HugeHorizontalAccelerationKeepsTheTiltLimit) {
  expect_known_case_holds<double>(quadctl_fuzz::KnownCase::kHugeHorizontalAcceleration);
  expect_known_case_holds<float>(quadctl_fuzz::KnownCase::kHugeHorizontalAcceleration);
}

// Reference acceleration (3e38, 2.85e38, 3.4e38) in float, (1.5e308, 1.425e308, 1.7e308) in
// double, yaw 1.158: M(ψ) a overflows, θ_d = π/2 beyond the tilt limit (derivatives none and
// command filter), in every derivative mode.
TEST(PropertyKnownReproducers, HugeAccelerationWithYawKeepsTheTiltLimit) {
  using quadctl_fuzz::KnownCase;
  for (int k : {KnownCase::kHugeAccelerationYawNone, KnownCase::kHugeAccelerationYawFilter,
                KnownCase::kHugeAccelerationYawAnalytic}) {
    expect_known_case_holds<double>(k);
    expect_known_case_holds<float>(k);
  }
}

// Rotor map, default parameters, (m g, 0.9 max, −0.9 max, 0): |u2| + |u3| overflowed to +inf
// and the roll/pitch torque was scaled to zero.
TEST(PropertyKnownReproducers, OverflowingRollPitchRequestKeepsItsDirection) {
  expect_known_case_holds<double>(quadctl_fuzz::KnownCase::kOverflowingTorqueRequest);
  expect_known_case_holds<float>(quadctl_fuzz::KnownCase::kOverflowingTorqueRequest);
}

// Rotor map, default parameters, (2 × max thrust, 0.5 N m, 0, 0): attitude first keeps the
// roll torque and lowers the thrust (thrust-first zeroed the torque at full thrust).
TEST(PropertyKnownReproducers, RollPitchTorqueHasPriorityOverThrust) {
  expect_known_case_holds<double>(quadctl_fuzz::KnownCase::kFullThrustWithRollTorque);
  expect_known_case_holds<float>(quadctl_fuzz::KnownCase::kFullThrustWithRollTorque);
}

// Found by this test on the attitude-first headers (see the KnownCase comments).

// max_reference_tilt 0.8 rad and a reference acceleration near the largest finite value:
// ũ1 tan(max tilt) overflows, the limit never acts, the reference tilts to 0.855 rad.
TEST(PropertyNewFindings, HugeAccelerationWithASmallTiltLimit) {
  expect_known_case_holds<double>(quadctl_fuzz::KnownCase::kHugeAccelerationSmallTiltLimit);
  expect_known_case_holds<float>(quadctl_fuzz::KnownCase::kHugeAccelerationSmallTiltLimit);
}

// ũ1 tan(max tilt) and g max tilt subnormal: the limited command rounds up, the tilt exceeds
// the limit.
TEST(PropertyNewFindings, SubnormalTiltLimit) {
  expect_known_case_holds<double>(quadctl_fuzz::KnownCase::kSubnormalTiltLimit);
  expect_known_case_holds<float>(quadctl_fuzz::KnownCase::kSubnormalTiltLimit);
}

// limits.min_collective_acceleration = max on a nominal circle point: every step falls back (the
// analytic derivatives overflow).
TEST(PropertyNewFindings, HugeCollectiveFloor) {
  expect_known_case_holds<double>(quadctl_fuzz::KnownCase::kHugeCollectiveFloor);
  expect_known_case_holds<float>(quadctl_fuzz::KnownCase::kHugeCollectiveFloor);
}

// g · max tilt subnormal with a valid tilt: the SAA reference exceeds the limit.
TEST(PropertyNewFindings, SubnormalSaaTiltLimit) {
  expect_known_case_holds<double>(quadctl_fuzz::KnownCase::kSubnormalSaaTiltLimit);
  expect_known_case_holds<float>(quadctl_fuzz::KnownCase::kSubnormalSaaTiltLimit);
}

// g · max tilt overflows: the SAA's tilt limit never acts.
TEST(PropertyNewFindings, SaaTiltLimitOverflow) {
  expect_known_case_holds<double>(quadctl_fuzz::KnownCase::kSaaTiltLimitOverflow);
  expect_known_case_holds<float>(quadctl_fuzz::KnownCase::kSaaTiltLimitOverflow);
}

// m ũ1 underflows to 0 before the division by the cosine: u1 = 0 instead of the law's thrust.
TEST(PropertyNewFindings, TinyThrustUnderflow) {
  expect_known_case_holds<double>(quadctl_fuzz::KnownCase::kTinyThrustUnderflow);
  expect_known_case_holds<float>(quadctl_fuzz::KnownCase::kTinyThrustUnderflow);
}

// ----------------------------------------------------------------------------------------
// Regressions for what the fuzzer found earlier (each failed before the fix named in the
// comment).

// One step with a huge but finite state made the reference angles NaN; the command filter
// stored them and every later step returned the kNonFiniteCommand fallback (cascade
// controller: the filter is now cleared when its state is not finite).
template <class Scalar>
void filter_recovers_after_overflow() {
  quadctl::ControllerConfig<Scalar> config;
  config.derivatives = quadctl::ReferenceDerivatives::kCommandFilter;
  quadctl::StateTransformationController<Scalar> st(quadctl::QuadrotorParameters<Scalar>{}, config);
  quadctl::SmallAnglePdController<Scalar> saa(quadctl::QuadrotorParameters<Scalar>{}, config);
  quadctl::EulerState<Scalar> huge;
  huge.position.x() = std::numeric_limits<Scalar>::max() / Scalar(2);
  quadctl::EulerState<Scalar> fine;
  fine.position.y() = Scalar(1);
  quadctl::TrajectorySample<Scalar> ref;
  ref.position.y() = Scalar(1);
  quadctl::ControlOutput<Scalar> out;
  EXPECT_TRUE(st.step(huge, ref, out).has(quadctl::StatusFlag::kNonFiniteCommand));
  EXPECT_FALSE(st.step(fine, ref, out).is_error()) << "state-transformation filter poisoned";
  EXPECT_EQ(quadctl_fuzz::check_step(st, fine, ref, out, out.status, true), nullptr);
  EXPECT_TRUE(saa.step(huge, ref, out).has(quadctl::StatusFlag::kNonFiniteCommand));
  EXPECT_FALSE(saa.step(fine, ref, out).is_error()) << "small-angle filter poisoned";
}

TEST(PropertyRandomInputs, CommandFilterRecoversAfterAnOverflowingStep) {
  filter_recovers_after_overflow<float>();
  filter_recovers_after_overflow<double>();
}

// A finite but huge torque request overflowed r = u2 / (2 l b) to Inf, and Inf · 0 gave NaN
// rotor speeds with the default parameters (rotor map: r, q are kept finite).
template <class Scalar>
void rotor_map_handles_huge_requests() {
  const quadctl::QuadrotorParameters<Scalar> p;
  const Scalar big = std::numeric_limits<Scalar>::max();
  const quadctl::Vector4<Scalar> requests[] = {
      quadctl::Vector4<Scalar>(Scalar(9.8), big, Scalar(0), Scalar(0)),
      quadctl::Vector4<Scalar>(Scalar(9.8), -big, big, Scalar(0)),
      quadctl::Vector4<Scalar>(big, big, -big, big),
      quadctl::Vector4<Scalar>(-big, Scalar(0), Scalar(0), -big),
  };
  for (const quadctl::Vector4<Scalar>& u : requests) {
    const quadctl::RotorCommand<Scalar> cmd = quadctl::input_to_rotor_speeds(p, u);
    EXPECT_EQ(quadctl_fuzz::check_rotor_command(p, u, cmd), nullptr) << u.transpose();
  }
}

TEST(PropertyRandomInputs, RotorMapKeepsHugeRequestsFinite) {
  rotor_map_handles_huge_requests<float>();
  rotor_map_handles_huge_requests<double>();
}

// A valid parameter set whose arm length is so large that 2 l overflows while 2 (l b) does
// not: 1 / (2 l b) evaluated as 1 / ((2 l) b) was 0, and every roll/pitch torque silently
// became zero without a flag (rotor map: l b first).
template <class Scalar>
void rotor_map_with_extreme_but_valid_factors() {
  quadctl::QuadrotorParameters<Scalar> p;
  p.arm_length = std::numeric_limits<Scalar>::max() / Scalar(1.5);
  p.thrust_factor = Scalar(1e-10);
  p.mass = Scalar(1e-6);
  p.min_rotor_speed = Scalar(0);
  ASSERT_TRUE(quadctl::validate(p).ok) << quadctl::validate(p).field;
  const quadctl::Vector4<Scalar> speed(Scalar(300), Scalar(250), Scalar(200), Scalar(250));
  const quadctl::Vector4<Scalar> u = quadctl::rotor_speeds_to_input(p, speed).u;
  const quadctl::RotorCommand<Scalar> cmd = quadctl::input_to_rotor_speeds(p, u);
  EXPECT_EQ(quadctl_fuzz::check_rotor_command(p, u, cmd), nullptr);
  EXPECT_GT(cmd.speed(0), cmd.speed(2)) << "the roll torque was lost";
}

TEST(PropertyRandomInputs, RotorMapWithExtremeButValidFactors) {
  rotor_map_with_extreme_but_valid_factors<float>();
  rotor_map_with_extreme_but_valid_factors<double>();
}

// The tilt limit scaled a huge command by limit / |a|, which underflowed to a subnormal and
// let the reference exceed the limit by a third (reference attitude: normalise first).
TEST(PropertyRandomInputs, TiltLimitHoldsForHugeCommandsAndTinyLimits) {
  quadctl::ValueRateAccel<quadctl::Vector2<double>> a{quadctl::Vector2<double>(1.0, 9.65e307),
                                                      quadctl::Vector2<double>::Zero(),
                                                      quadctl::Vector2<double>::Zero()};
  const quadctl::ValueRateAccel<double> yaw{-9.0, 0.0, 0.0};
  const double gravity = 3.6e-15;
  const double max_tilt = 0.1;
  const quadctl::ReferenceAttitude<double> ra =
      quadctl::small_angle_reference(a, yaw, gravity, max_tilt);
  EXPECT_TRUE(ra.status.has(quadctl::StatusFlag::kReferenceTiltLimited));
  EXPECT_LE(std::abs(ra.angle.x()), max_tilt * (1 + 1e-12));
  EXPECT_LE(std::abs(ra.angle.y()), max_tilt * (1 + 1e-12));
  // Limit and command both so small that their squares underflow to zero.
  quadctl::ValueRateAccel<quadctl::Vector2<double>> tiny{quadctl::Vector2<double>(3e-300, 0.0),
                                                         quadctl::Vector2<double>::Zero(),
                                                         quadctl::Vector2<double>::Zero()};
  const quadctl::ReferenceAttitude<double> rt =
      quadctl::small_angle_reference(tiny, yaw, 1e-3, 1e-300);
  EXPECT_TRUE(rt.status.has(quadctl::StatusFlag::kReferenceTiltLimited));
  EXPECT_LE(std::abs(rt.horizontal_accel.x()), 1e-303 * (1 + 1e-12));
}

// Parameters whose rotor-map factors are subnormal or overflow passed validate() and then
// gave NaN outputs (parameters: validate() rejects them).
template <class Scalar>
void degenerate_rotor_factors_are_rejected() {
  quadctl::QuadrotorParameters<Scalar> p;
  p.arm_length = std::numeric_limits<Scalar>::denorm_min();
  EXPECT_STREQ(quadctl::validate(p).field, "arm_length");
  quadctl::QuadrotorParameters<Scalar> q;
  q.max_rotor_speed = std::numeric_limits<Scalar>::max() / Scalar(4);
  EXPECT_STREQ(quadctl::validate(q).field, "max_rotor_speed");
  quadctl::QuadrotorParameters<Scalar> d;
  d.drag_factor = std::numeric_limits<Scalar>::denorm_min();
  EXPECT_STREQ(quadctl::validate(d).field, "drag_factor");
}

TEST(PropertyRandomInputs, DegenerateRotorFactorsAreRejected) {
  degenerate_rotor_factors_are_rejected<float>();
  degenerate_rotor_factors_are_rejected<double>();
}

}  // namespace
