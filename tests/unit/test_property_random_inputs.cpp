// Deterministic property test: 100,000 random inputs (fixed seed, splitmix64), half in float and
// half in double, decoded by the same byte decoder as the libFuzzer target (tests/fuzz) into
// parameters, gains, options, states and references that include NaN, ±Inf, denormals and
// huge values. Every controller step and rotor-map call must satisfy the properties of
// tests/fuzz/controller_properties.hpp: finite output, rotor speeds within [min, max] when
// the parameters validate, kInvalidConfiguration iff validate() fails, and no status that
// contradicts the output. Each input runs one of the two controllers (alternating) and the
// rotor map; coverage assertions check that every flag and path was reached.

#include <gtest/gtest.h>

#include "fuzz/controller_properties.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

namespace {

using quadctl_fuzz::ByteReader;
using quadctl_fuzz::Coverage;
using quadctl_fuzz::Failure;

constexpr int kInputs = 100000;
// A one-step case reads at most 1 + 11·6 + 17·6 + 2 + 1 + 30·6 + 4·6 + 8 = 384 bytes.
constexpr std::size_t kBytesPerInput = 400;
// One step per input keeps the Debug + ASan run near 6 s; sequences of steps are the fuzzer's
// job (up to 4 per input) and CommandFilterRecoversAfterAnOverflowingStep's below.
constexpr int kMaxStepsPerInput = 1;
constexpr std::uint64_t kSeed = 0x5eed'2024'0005ULL;

/// splitmix64: a fixed, portable sequence (cheap even in a Debug build).
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() noexcept {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30u)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27u)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31u);
  }
};

struct Tally {
  Coverage coverage;
  int failures = 0;
};

template <class Scalar>
void run_one(const std::array<std::uint8_t, kBytesPerInput>& bytes, unsigned components, int index,
             const char* scalar, Tally& tally) {
  ByteReader reader(bytes.data(), bytes.size());
  const Failure f =
      quadctl_fuzz::run_case<Scalar>(reader, components, tally.coverage, kMaxStepsPerInput);
  if (f) {
    ++tally.failures;
    if (tally.failures <= 10) {
      ADD_FAILURE() << "input " << index << " (" << scalar << ", " << f.component << ", step "
                    << f.step << "): " << f.property;
    }
  }
}

void expect_coverage(const Coverage& c, const char* scalar) {
  SCOPED_TRACE(scalar);
  for (quadctl::StatusFlag flag : quadctl::kAllStatusFlags) {
    EXPECT_NE(c.flags_seen & static_cast<std::uint32_t>(flag), 0u)
        << "no input reached " << quadctl::to_string(flag);
  }
  EXPECT_GE(c.steps, kInputs / 2);
  EXPECT_GT(c.nominal_steps, 1000) << "too few steps without any flag";
  EXPECT_GT(c.unsaturated_steps, 2000) << "too few steps without rotor saturation";
  EXPECT_GT(c.rotor_calls, 5000);
}

TEST(PropertyRandomInputs, HundredThousandInputsFloatAndDouble) {
  SplitMix64 rng{kSeed};
  std::array<std::uint8_t, kBytesPerInput> bytes{};
  Tally f32;
  Tally f64;
  for (int i = 0; i < kInputs; ++i) {
    for (std::size_t k = 0; k < bytes.size(); k += 8) {
      std::uint64_t word = rng.next();
      for (std::size_t j = 0; j < 8; ++j) {
        bytes[k + j] = static_cast<std::uint8_t>(word & 0xFFu);
        word >>= 8u;
      }
    }
    const unsigned controller =
        ((i >> 1) & 1) == 0 ? quadctl_fuzz::kStateTransformation : quadctl_fuzz::kSmallAngle;
    const unsigned components = controller | quadctl_fuzz::kRotorMap;
    if ((i & 1) == 0) {
      run_one<double>(bytes, components, i, "double", f64);
    } else {
      run_one<float>(bytes, components, i, "float", f32);
    }
  }
  EXPECT_EQ(f64.failures, 0);
  EXPECT_EQ(f32.failures, 0);
  expect_coverage(f64.coverage, "double");
  expect_coverage(f32.coverage, "float");
  std::printf(
      "[ property ] double: %ld steps (%ld without flags, %ld unsaturated), %ld rotor-map "
      "calls, %ld realisable round trips reported saturated\n"
      "[ property ] float:  %ld steps (%ld without flags, %ld unsaturated), %ld rotor-map "
      "calls, %ld realisable round trips reported saturated\n",
      f64.coverage.steps, f64.coverage.nominal_steps, f64.coverage.unsaturated_steps,
      f64.coverage.rotor_calls, f64.coverage.round_trip_saturated, f32.coverage.steps,
      f32.coverage.nominal_steps, f32.coverage.unsaturated_steps, f32.coverage.rotor_calls,
      f32.coverage.round_trip_saturated);
}

// The checker itself must be able to fail: a deliberately wrong output is caught.
TEST(PropertyRandomInputs, CheckerRejectsContradictoryOutputs) {
  using Scalar = double;
  const quadctl::QuadrotorParameters<Scalar> params;
  quadctl::StateTransformationController<Scalar> ctl(params, quadctl::ControllerConfig<Scalar>{});
  quadctl::PaperState<Scalar> x;
  x.position.y() = 1.0;
  quadctl::TrajectorySample<Scalar> ref;
  ref.position.y() = 1.0;
  quadctl::ControlOutput<Scalar> out;
  const quadctl::Status s = ctl.step(x, ref, out);
  ASSERT_EQ(quadctl_fuzz::check_step(ctl, x, ref, out, s, true), nullptr);

  quadctl::ControlOutput<Scalar> nan_out = out;
  nan_out.errors(3) = std::numeric_limits<Scalar>::quiet_NaN();
  EXPECT_NE(quadctl_fuzz::check_step(ctl, x, ref, nan_out, s, true), nullptr);

  quadctl::ControlOutput<Scalar> fast = out;
  fast.rotor_speed(2) = params.max_rotor_speed * 1.01;
  EXPECT_NE(quadctl_fuzz::check_step(ctl, x, ref, fast, s, true), nullptr);

  quadctl::ControlOutput<Scalar> zero;  // "no error flag but zero output"
  EXPECT_NE(quadctl_fuzz::check_step(ctl, x, ref, zero, zero.status, true), nullptr);

  quadctl::ControlOutput<Scalar> flagged = out;  // a saturation flag that did not act
  flagged.status.set(quadctl::StatusFlag::kThrustSaturated);
  EXPECT_NE(quadctl_fuzz::check_step(ctl, x, ref, flagged, flagged.status, true), nullptr);

  quadctl::ControlOutput<Scalar> invalid = out;  // kInvalidConfiguration with valid config
  invalid.status.set(quadctl::StatusFlag::kInvalidConfiguration);
  EXPECT_NE(quadctl_fuzz::check_step(ctl, x, ref, invalid, invalid.status, true), nullptr);

  quadctl::RotorCommand<Scalar> cmd =
      quadctl::input_to_rotor_speeds(params, quadctl::Vector4<Scalar>(9.806, 0.0, 0.0, 0.0));
  ASSERT_EQ(
      quadctl_fuzz::check_rotor_command(params, quadctl::Vector4<Scalar>(9.806, 0, 0, 0), cmd),
      nullptr);
  cmd.speed(0) = -1.0;
  EXPECT_NE(
      quadctl_fuzz::check_rotor_command(params, quadctl::Vector4<Scalar>(9.806, 0, 0, 0), cmd),
      nullptr);
}

// Regressions for what the fuzzer found (each failed before the fix named in the comment).

// One step with a huge but finite state made the reference angles NaN; the command filter
// stored them and every later step returned the kNonFiniteCommand fallback (cascade
// controller: the filter is now cleared when its state is not finite).
template <class Scalar>
void filter_recovers_after_overflow() {
  quadctl::ControllerConfig<Scalar> config;
  config.derivatives = quadctl::ReferenceDerivatives::kCommandFilter;
  quadctl::StateTransformationController<Scalar> st(quadctl::QuadrotorParameters<Scalar>{}, config);
  quadctl::SmallAnglePdController<Scalar> saa(quadctl::QuadrotorParameters<Scalar>{}, config);
  quadctl::PaperState<Scalar> huge;
  huge.position.x() = std::numeric_limits<Scalar>::max() / Scalar(2);
  quadctl::PaperState<Scalar> fine;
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
  quadctl::Jet<quadctl::Vector2<double>> a{quadctl::Vector2<double>(1.0, 9.65e307),
                                           quadctl::Vector2<double>::Zero(),
                                           quadctl::Vector2<double>::Zero()};
  const quadctl::Jet<double> yaw{-9.0, 0.0, 0.0};
  const double gravity = 3.6e-15;
  const double max_tilt = 0.1;
  const quadctl::ReferenceAttitude<double> ra =
      quadctl::small_angle_reference(a, yaw, gravity, max_tilt);
  EXPECT_TRUE(ra.status.has(quadctl::StatusFlag::kReferenceTiltLimited));
  EXPECT_LE(std::abs(ra.angle.x()), max_tilt * (1 + 1e-12));
  EXPECT_LE(std::abs(ra.angle.y()), max_tilt * (1 + 1e-12));
  // Limit and command both so small that their squares underflow to zero.
  quadctl::Jet<quadctl::Vector2<double>> tiny{quadctl::Vector2<double>(3e-300, 0.0),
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
