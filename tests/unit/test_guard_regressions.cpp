// Regression tests of the guards that lost the command or let a bad parameter set through,
// one test per reproducer of the independent probe. Each asserts what a user relies on: the
// vehicle levels from any tilt below 90 degrees, a saturated command keeps its direction, the
// tilt limit is never bypassed, and validate() rejects sets the guarantees do not cover.
#include "unit/test_support.hpp"

#include <gtest/gtest.h>

#include <quadctl/quadctl.hpp>

#include <cmath>
#include <limits>

namespace {

using quadctl::ReferenceDerivatives;
using quadctl::StatusFlag;
using quadctl::Vector2;
using quadctl::Vector3;
using quadctl::Vector4;

template <class Scalar>
class GuardRegression : public ::testing::Test {};
TYPED_TEST_SUITE(GuardRegression, quadctl_test::Scalars, quadctl_test::ScalarName);

/// Cosine of the angle between two 2-vectors (1: same direction).
template <class Scalar>
Scalar direction_cosine(const Vector2<Scalar>& a, const Vector2<Scalar>& b) {
  const Vector2<Scalar> ua = a / a.template lpNorm<Eigen::Infinity>();
  const Vector2<Scalar> ub = b / b.template lpNorm<Eigen::Infinity>();
  return ua.dot(ub) / (ua.norm() * ub.norm());
}

// ---------------------------------------------------------------------------------------------
// Tilt lock-up: attitude-first saturation and the capped tilt compensation.

/// Hovers at the origin on the rigid-body plant, started at rest from `start`; returns the
/// position error after 10 s (and the largest error on the way).
template <class Controller>
double recover_at_hover(const quadctl::EulerStated& start, double* max_error = nullptr) {
  const quadctl::QuadrotorParametersd params;
  quadctl::ControllerConfigd config;
  config.torque_mapping = quadctl::TorqueMapping::kRigidBody;
  Controller controller(params, config);
  const quadctl::RigidBodyModeld plant(params);
  const quadctl::Hoverd hover;  // origin, yaw 0
  quadctl::RigidBodyStated state = quadctl::RigidBodyModeld::from_euler_state(start);
  quadctl::SimulationConfig<double> timing;
  timing.duration = 10.0;
  double largest = 0.0;
  const auto result =
      quadctl::simulate(plant, controller, hover, state, timing, [&](const auto& s) {
        largest = std::max(largest, (s.state->position - s.reference->position).norm());
        return true;
      });
  EXPECT_EQ(result.status, quadctl::SimulationStatus::kCompleted)
      << quadctl::to_string(result.status);
  if (max_error != nullptr) *max_error = largest;
  return state.position.norm();
}

quadctl::EulerStated tilted(double roll_deg, double pitch_deg, double roll_rate) {
  quadctl::EulerStated x;
  x.euler = Vector3<double>(quadctl::deg_to_rad(roll_deg), quadctl::deg_to_rad(pitch_deg), 0.0);
  x.euler_rate = Vector3<double>(roll_rate, 0.0, 0.0);
  return x;
}

// Before: from >= 71 degrees the tilt-compensated thrust exceeded the rotors' maximum, thrust
// had priority, every rotor sat at its maximum and the roll torque was exactly zero, forever.
TEST(TiltRecovery, StateTransformationLevelsFrom80DegreesOfRoll) {
  double worst = 0.0;
  const double error =
      recover_at_hover<quadctl::StateTransformationControllerd>(tilted(80.0, 0.0, 0.0), &worst);
  EXPECT_LT(error, 0.01);
  // It does fall and drift while levelling (the rotors cannot hold height at 80 degrees), but
  // by metres, not kilometres.
  EXPECT_LT(worst, 5.0);
}

TEST(TiltRecovery, StateTransformationLevelsFromRoll80Pitch60AndRollRate) {
  EXPECT_LT(recover_at_hover<quadctl::StateTransformationControllerd>(tilted(80.0, -60.0, 3.0)),
            0.01);
}

TEST(TiltRecovery, SmallAnglePdLevelsFromTheSameStarts) {
  EXPECT_LT(recover_at_hover<quadctl::SmallAnglePdControllerd>(tilted(80.0, 0.0, 0.0)), 0.01);
  EXPECT_LT(recover_at_hover<quadctl::SmallAnglePdControllerd>(tilted(80.0, -60.0, 3.0)), 0.01);
}

TEST(TiltRecovery, EveryTiltBelow90DegreesLevels) {
  for (double roll = 70.0; roll <= 88.0; roll += 3.0) {
    EXPECT_LT(recover_at_hover<quadctl::StateTransformationControllerd>(tilted(roll, 0.0, 0.0)),
              0.01)
        << "roll " << roll;
    EXPECT_LT(recover_at_hover<quadctl::StateTransformationControllerd>(tilted(0.0, roll, 0.0)),
              0.01)
        << "pitch " << roll;
  }
}

// One step at 75 degrees of roll: the roll torque that levels the vehicle is there, with the
// sign that reduces the roll, and the requested thrust is at most the rotors' maximum.
TYPED_TEST(GuardRegression, TiltedHoverStepKeepsTheLevellingTorque) {
  using Scalar = TypeParam;
  const quadctl::QuadrotorParameters<Scalar> params;
  quadctl::StateTransformationController<Scalar> controller(params, {});
  quadctl::EulerState<Scalar> x;
  x.euler.x() = quadctl::deg_to_rad(Scalar(75));
  quadctl::ControlOutput<Scalar> out;
  controller.step(x, quadctl::Hover<Scalar>{}.sample(Scalar(0)), out);
  EXPECT_FALSE(out.status.is_error());
  EXPECT_TRUE(out.status.has(StatusFlag::kTiltCompensationLimited));
  EXPECT_LE(out.requested_input(0), params.max_thrust());
  EXPECT_LT(out.achieved_input(1), Scalar(-0.1));  // negative roll torque [N m]
  EXPECT_NEAR(out.achieved_input(1), out.requested_input(1), Scalar(1e-4));
  EXPECT_FALSE(out.status.has(StatusFlag::kRollPitchTorqueSaturated));
}

// ---------------------------------------------------------------------------------------------
// Saturated roll/pitch torque keeps its direction, even when |u2| + |u3| overflows.

TYPED_TEST(GuardRegression, HugeRollPitchRequestKeepsItsDirection) {
  using Scalar = TypeParam;
  const quadctl::QuadrotorParameters<Scalar> p;
  const Scalar huge = std::numeric_limits<Scalar>::max() / Scalar(4);
  const Vector4<Scalar> request(p.mass * p.gravity, -huge, Scalar(0.5) * huge, Scalar(0));
  const quadctl::RotorCommand<Scalar> cmd = quadctl::input_to_rotor_speeds(p, request);
  EXPECT_TRUE(cmd.status.has(StatusFlag::kRollPitchTorqueSaturated));
  const Vector2<Scalar> achieved = cmd.achieved.u.template segment<2>(1);
  const Vector2<Scalar> requested = request.template segment<2>(1);
  EXPECT_GT(direction_cosine(achieved, requested), Scalar(1) - Scalar(1e-5));
  // The larger component gets all the rotors have: l b (Ω_max² − Ω_min²).
  const Scalar most =
      p.arm_length * p.thrust_factor *
      (p.max_rotor_speed * p.max_rotor_speed - p.min_rotor_speed * p.min_rotor_speed);
  EXPECT_NEAR(std::abs(achieved.x()), most, most * Scalar(1e-4));
}

// Before: double, at rest, reference snap (1e307, 1e307, 0) gave u2 = u3 = 0 with the flag.
TYPED_TEST(GuardRegression, HugeSnapAtRestStillTorques) {
  using Scalar = TypeParam;
  const quadctl::QuadrotorParameters<Scalar> params;
  quadctl::StateTransformationController<Scalar> controller(params, {});
  const Scalar snap = std::is_same<Scalar, float>::value ? Scalar(3e37) : Scalar(1e307);
  for (const Scalar scale : {Scalar(1), Scalar(1e-6)}) {
    quadctl::TrajectorySample<Scalar> ref;
    ref.snap = Vector3<Scalar>(snap * scale, snap * scale, Scalar(0));
    quadctl::ControlOutput<Scalar> out;
    controller.reset();
    controller.step(quadctl::EulerState<Scalar>{}, ref, out);
    ASSERT_FALSE(out.status.is_error()) << out.status.bits();
    const Vector2<Scalar> achieved = out.achieved_input.template segment<2>(1);
    const Vector2<Scalar> requested = out.requested_input.template segment<2>(1);
    EXPECT_GT(achieved.norm(), Scalar(0.5)) << "scale " << scale;
    EXPECT_GT(direction_cosine(achieved, requested), Scalar(1) - Scalar(1e-5));
  }
}

// Before: float, reference acceleration (3e38, 3e38, 0): the horizontal command's norm
// overflowed and the tilt limit scaled it to zero (a level reference).
TYPED_TEST(GuardRegression, HugeHorizontalCommandIsLimitedNotZeroed) {
  using Scalar = TypeParam;
  const quadctl::QuadrotorParameters<Scalar> params;
  const Scalar big = std::numeric_limits<Scalar>::max() * Scalar(0.88);
  for (const ReferenceDerivatives mode :
       {ReferenceDerivatives::kAnalytic, ReferenceDerivatives::kNone}) {
    quadctl::ControllerConfig<Scalar> config;
    config.derivatives = mode;
    quadctl::StateTransformationController<Scalar> st(params, config);
    quadctl::SmallAnglePdController<Scalar> saa(params, config);
    quadctl::TrajectorySample<Scalar> ref;
    ref.acceleration = Vector3<Scalar>(big, big, Scalar(0));
    quadctl::ControlOutput<Scalar> out;
    for (int law = 0; law < 2; ++law) {
      if (law == 0)
        st.step(quadctl::EulerState<Scalar>{}, ref, out);
      else
        saa.step(quadctl::EulerState<Scalar>{}, ref, out);
      ASSERT_FALSE(out.status.is_error()) << "law " << law;
      EXPECT_TRUE(out.status.has(StatusFlag::kReferenceTiltLimited));
      const Scalar tilt = config.limits.max_reference_tilt;
      // The command points along (1, 1): positive pitch tilts thrust to +x, negative roll to +y.
      EXPECT_GT(out.reference_euler.y(), Scalar(0.3)) << "law " << law;
      EXPECT_LT(out.reference_euler.x(), Scalar(-0.3)) << "law " << law;
      EXPECT_LE(std::abs(out.reference_euler.x()), tilt * (Scalar(1) + Scalar(1e-5)));
      EXPECT_LE(std::abs(out.reference_euler.y()), tilt * (Scalar(1) + Scalar(1e-5)));
    }
  }
}

// Before: the tilt limit was bypassed when ũ1·tan(max tilt) overflowed: θ_d = π/2 and no flag.
// Float: yaw 1.158 rad, reference acceleration (3e38, 2.85e38, 3.4e38); double (1.5e308,
// 1.425e308, 1.7e308); derivative modes none and command-filter.
TYPED_TEST(GuardRegression, TiltLimitHoldsWhenTheCollectiveIsHuge) {
  using Scalar = TypeParam;
  const bool is_float = std::is_same<Scalar, float>::value;
  const Vector3<Scalar> acc =
      is_float ? Vector3<Scalar>(Scalar(3e38), Scalar(2.85e38), Scalar(3.4e38))
               : Vector3<Scalar>(Scalar(1.5e308), Scalar(1.425e308), Scalar(1.7e308));
  const quadctl::QuadrotorParameters<Scalar> params;
  for (const ReferenceDerivatives mode :
       {ReferenceDerivatives::kNone, ReferenceDerivatives::kCommandFilter,
        ReferenceDerivatives::kAnalytic}) {
    quadctl::ControllerConfig<Scalar> config;
    config.derivatives = mode;
    quadctl::StateTransformationController<Scalar> controller(params, config);
    quadctl::EulerState<Scalar> x;
    x.euler.z() = Scalar(1.158);
    quadctl::TrajectorySample<Scalar> ref;
    ref.acceleration = acc;
    ref.yaw = Scalar(1.158);
    quadctl::ControlOutput<Scalar> out;
    controller.step(x, ref, out);
    const Scalar tilt = config.limits.max_reference_tilt * (Scalar(1) + Scalar(1e-5));
    if (out.status.is_error()) continue;  // an error is flagged: no silent bypass
    EXPECT_LE(std::abs(out.reference_euler.x()), tilt) << static_cast<int>(mode);
    EXPECT_LE(std::abs(out.reference_euler.y()), tilt) << static_cast<int>(mode);
  }
}

// The limit itself, on the ratio a/u: a huge numerator or a tiny denominator keeps the
// direction; a subnormal result keeps its signs; an ordinary case is exact.
TYPED_TEST(GuardRegression, LimitRatioKeepsDirectionAtEveryMagnitude) {
  using Scalar = TypeParam;
  const Scalar max = std::numeric_limits<Scalar>::max();
  Vector2<Scalar> x;
  const Vector2<Scalar> huge(max, max * Scalar(0.5));
  EXPECT_TRUE(quadctl::detail::limit_ratio(huge, Scalar(0.5), Scalar(2), Scalar(2), x));
  EXPECT_NEAR(x.norm(), Scalar(2), Scalar(1e-5));
  EXPECT_NEAR(x.y() / x.x(), Scalar(0.5), Scalar(1e-5));
  // |a|/u = 1.12 < tan 60°: not limited although u·tan(60°) overflows.
  const Vector2<Scalar> big(max * Scalar(0.5), max * Scalar(0.25));
  EXPECT_FALSE(quadctl::detail::limit_ratio(big, max * Scalar(0.5), Scalar(2) / max,
                                            std::tan(quadctl::deg_to_rad(Scalar(60))), x));
  EXPECT_NEAR(x.x(), Scalar(1), Scalar(1e-5));
  const Scalar tiny = std::numeric_limits<Scalar>::denorm_min() * Scalar(8);
  EXPECT_TRUE(quadctl::detail::limit_ratio(Vector2<Scalar>(Scalar(1), Scalar(-1)), Scalar(1),
                                           Scalar(1), tiny, x));
  EXPECT_GT(x.x(), Scalar(0));
  EXPECT_LT(x.y(), Scalar(0));
  EXPECT_FALSE(quadctl::detail::limit_ratio(Vector2<Scalar>(Scalar(3), Scalar(4)), Scalar(1),
                                            Scalar(1), Scalar(5), x));
  EXPECT_TRUE(quadctl::detail::limit_ratio(Vector2<Scalar>(Scalar(3), Scalar(4)), Scalar(2),
                                           Scalar(0.5), Scalar(1.25), x));
  EXPECT_NEAR(x.x(), Scalar(0.75), Scalar(1e-6));
  EXPECT_NEAR(x.y(), Scalar(1), Scalar(1e-6));
}

// ---------------------------------------------------------------------------------------------
// validate() rejects the sets that broke the finite-output guarantee.

// Before: b = d = 3e-308, l = 1, speeds 0 … 1.3e154 passed; every step returned u1 = +inf
// (the forward map sums four Ω² before multiplying by b).
TEST(ValidationGaps, FourSquaredMaximumSpeedsMustBeFiniteDouble) {
  quadctl::QuadrotorParametersd p;
  p.thrust_factor = 3e-308;
  p.drag_factor = 3e-308;
  p.arm_length = 1.0;
  p.min_rotor_speed = 0.0;
  p.max_rotor_speed = 1.3e154;
  const quadctl::Validation v = validate(p);
  EXPECT_FALSE(v.ok);
  EXPECT_STREQ(v.field, "max_rotor_speed");
}

TEST(ValidationGaps, FourSquaredMaximumSpeedsMustBeFiniteFloat) {
  quadctl::QuadrotorParametersf p;
  p.thrust_factor = 1.2e-38f;
  p.arm_length = 1.0f;
  p.max_rotor_speed = 1.8e19f;
  const quadctl::Validation v = validate(p);
  EXPECT_FALSE(v.ok);
  EXPECT_STREQ(v.field, "max_rotor_speed");
}

// Before: a subnormal Ω_max² (float maximum speed 7.3e-21) let a rotor speed out beyond its
// limit. The set is otherwise valid: b is large enough to hover.
TEST(ValidationGaps, SquaredSpeedLimitsMustBeNormalNumbers) {
  quadctl::QuadrotorParametersf p;
  p.min_rotor_speed = 0.0f;
  p.max_rotor_speed = 7.3e-21f;
  p.thrust_factor = 1e38f;
  p.drag_factor = 1e36f;
  p.arm_length = 1e-3f;
  quadctl::Validation v = validate(p);
  EXPECT_FALSE(v.ok);
  EXPECT_STREQ(v.field, "max_rotor_speed");

  quadctl::QuadrotorParametersf q;
  q.min_rotor_speed = 1e-20f;  // Ω_min² = 1e-40: subnormal
  v = validate(q);
  EXPECT_FALSE(v.ok);
  EXPECT_STREQ(v.field, "min_rotor_speed");
  q.min_rotor_speed = 0.0f;  // zero is fine
  EXPECT_TRUE(validate(q).ok);
}

// Before: min_collective_acceleration = 1e-310 passed, and every step at the floor fell back.
TEST(ValidationGaps, CollectiveFloorMustBeANormalNumber) {
  quadctl::ControllerConfigd c;
  c.limits.min_collective_acceleration = 1e-310;
  const quadctl::Validation v = validate(c);
  EXPECT_FALSE(v.ok);
  EXPECT_STREQ(v.field, "limits.min_collective_acceleration");
}

// A tiny but valid floor: a step at the floor is a guarded command, not a fallback.
TYPED_TEST(GuardRegression, StepAtATinyCollectiveFloorIsNoError) {
  using Scalar = TypeParam;
  const quadctl::QuadrotorParameters<Scalar> params;
  quadctl::ControllerConfig<Scalar> config;
  config.limits.min_collective_acceleration = std::numeric_limits<Scalar>::min() * Scalar(4);
  ASSERT_TRUE(validate(config).ok);
  quadctl::StateTransformationController<Scalar> controller(params, config);
  quadctl::TrajectorySample<Scalar> ref;  // free fall asked, with a horizontal pull and jerk
  ref.acceleration = Vector3<Scalar>(Scalar(1), Scalar(-2), -params.gravity - Scalar(3));
  ref.jerk = Vector3<Scalar>(Scalar(5), Scalar(5), Scalar(0));
  ref.snap = Vector3<Scalar>(Scalar(-7), Scalar(2), Scalar(1));
  quadctl::EulerState<Scalar> x;
  x.velocity = Vector3<Scalar>(Scalar(0.5), Scalar(0), Scalar(0));
  quadctl::ControlOutput<Scalar> out;
  controller.step(x, ref, out);
  EXPECT_TRUE(out.status.has(StatusFlag::kCollectiveAccelerationFloor));
  EXPECT_FALSE(out.status.is_error()) << out.status.bits();
  // ũ1 tan(max tilt) is tiny there: the tilt limit acts as well, and keeps the direction.
  EXPECT_TRUE(out.status.has(StatusFlag::kReferenceTiltLimited));
  EXPECT_GT(out.reference_euler.template head<2>().cwiseAbs().maxCoeff(), Scalar(0.5));
}

// ---------------------------------------------------------------------------------------------
// Reference-angle derivatives after the tilt limit: zero in the analytic mode, the command
// filter's own derivatives of the limited angles in the command-filter mode.
TYPED_TEST(GuardRegression, DerivativesAfterTheTiltLimitFollowTheMode) {
  using Scalar = TypeParam;
  const quadctl::QuadrotorParameters<Scalar> params;
  quadctl::TrajectorySample<Scalar> ref;
  ref.acceleration = Vector3<Scalar>(Scalar(40), Scalar(0), Scalar(0));  // beyond 60 degrees
  for (const ReferenceDerivatives mode :
       {ReferenceDerivatives::kAnalytic, ReferenceDerivatives::kCommandFilter}) {
    quadctl::ControllerConfig<Scalar> config;
    config.derivatives = mode;
    quadctl::StateTransformationController<Scalar> controller(params, config);
    quadctl::ControlOutput<Scalar> out;
    // A first level step sets the filter at rest at zero; the second one is limited.
    controller.step(quadctl::EulerState<Scalar>{}, quadctl::TrajectorySample<Scalar>{}, out);
    controller.step(quadctl::EulerState<Scalar>{}, ref, out);
    ASSERT_TRUE(out.status.has(StatusFlag::kReferenceTiltLimited));
    const Scalar rate = out.reference_euler_rate.y();
    if (mode == ReferenceDerivatives::kAnalytic) {
      EXPECT_EQ(rate, Scalar(0));
    } else {
      // The filter starts at rest and moves towards the limited pitch: a positive rate.
      EXPECT_GT(rate, Scalar(0));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Found by the second independent probe, after the fixes above.

// The tilt limit compared |a| with ũ1 tan(max tilt), which overflows to +inf for ũ1 near
// max/tan while |a| can still be √2 max: θ_d reached 67° against 60° with no flag. The limit
// now acts on a/ũ1 itself.
TEST(TiltLimitOnTheRatio, HoldsWhenTheBoundInAccelerationUnitsOverflows) {
  const float maxf = std::numeric_limits<float>::max();
  const double maxd = std::numeric_limits<double>::max();
  for (const ReferenceDerivatives mode :
       {ReferenceDerivatives::kCommandFilter, ReferenceDerivatives::kNone,
        ReferenceDerivatives::kAnalytic}) {
    {
      quadctl::ControllerConfigf config;
      config.derivatives = mode;
      quadctl::StateTransformationControllerf controller(quadctl::QuadrotorParametersf{}, config);
      quadctl::EulerStatef x;
      x.euler.z() = quadctl::pi<float>() / 4.0f;
      quadctl::TrajectorySamplef ref;
      ref.acceleration = Vector3<float>(maxf, maxf, 0x1.2ced32p+127f);
      ref.yaw = x.euler.z();
      quadctl::ControlOutputf out;
      controller.step(x, ref, out);
      ASSERT_FALSE(out.status.is_error());
      EXPECT_TRUE(out.status.has(StatusFlag::kReferenceTiltLimited));
      EXPECT_LE(std::abs(out.reference_euler.y()), config.limits.max_reference_tilt * 1.00001f);
      EXPECT_LE(std::abs(out.reference_euler.x()), config.limits.max_reference_tilt * 1.00001f);
    }
    {
      quadctl::ControllerConfigd config;
      config.derivatives = mode;
      quadctl::StateTransformationControllerd controller(quadctl::QuadrotorParametersd{}, config);
      quadctl::TrajectorySampled ref;
      ref.acceleration = Vector3<double>(maxd, maxd, 0x1.394a579b68fe3p+1023);
      quadctl::ControlOutputd out;
      controller.step(quadctl::EulerStated{}, ref, out);
      ASSERT_FALSE(out.status.is_error());
      EXPECT_TRUE(out.status.has(StatusFlag::kReferenceTiltLimited));
      EXPECT_LE(std::abs(out.reference_euler.y()), config.limits.max_reference_tilt * (1 + 1e-12));
      EXPECT_LE(std::abs(out.reference_euler.x()), config.limits.max_reference_tilt * (1 + 1e-12));
    }
  }
}

// Sets validate() accepted although every benign step was an error fallback.
TEST(ValidationGaps, SetsThatMadeEveryHoverStepAnError) {
  const auto expect_rejected = [](const quadctl::Validation& v, const char* field) {
    EXPECT_FALSE(v.ok) << field;
    if (!v.ok) {
      EXPECT_STREQ(v.field, field);
    }
  };
  quadctl::ControllerConfigd c;
  c.gains.k1 = c.gains.k2 = 1e155;  // 1 + k1 k2 overflows
  expect_rejected(validate(c), "gains.k2");
  c = {};
  c.gains.k3 = c.gains.k4 = 1e155;
  expect_rejected(validate(c), "gains.k4");
  c = {};
  c.filter_natural_frequency = 1e155;  // ω² overflows
  expect_rejected(validate(c), "filter_natural_frequency");
  c = {};
  c.limits.max_reference_tilt = 0x1.8p-148;  // a subnormal tilt bound cannot hold the limit
  expect_rejected(validate(c), "limits.max_reference_tilt");

  quadctl::QuadrotorParametersd p;
  p.mass = 4.94e-321;  // 1/m = inf
  p.min_rotor_speed = 0.0;
  expect_rejected(validate(p), "mass");
  p = {};
  p.gravity = std::numeric_limits<double>::denorm_min();
  p.min_rotor_speed = 0.0;
  expect_rejected(validate(p), "gravity");
  p = {};
  p.inertia_xx = 1e-300;  // (I_zz − I_xx)/I_yy fine, (I_yy − I_zz)/I_xx overflows
  p.inertia_zz = 1e10;
  EXPECT_FALSE(validate(p).ok);
  p = {};
  p.min_rotor_speed = std::nextafter(p.max_rotor_speed, 0.0);  // no speed range to control with
  expect_rejected(validate(p), "min_rotor_speed");
  p = {};
  p.arm_length = 1e-295;  // l b (Ω_max² − Ω_min²) underflows
  p.max_rotor_speed = 1e-150;
  p.min_rotor_speed = 0.0;
  EXPECT_FALSE(validate(p).ok);

  // m · min_collective_acceleration overflows: checked against the vehicle by the controller.
  quadctl::QuadrotorParametersd heavy;
  heavy.mass = 2.0;
  quadctl::ControllerConfigd floor;
  floor.limits.min_collective_acceleration = std::numeric_limits<double>::max();
  EXPECT_TRUE(validate(floor).ok);
  const quadctl::StateTransformationControllerd st(heavy, floor);
  expect_rejected(st.validation(), "limits.min_collective_acceleration");
}

// Found by the property long run (1e8 steps): in float, an altitude error of 1.6e38 made the
// altitude command inf − inf = NaN, which `!(ũ1 >= floor)` took for "below the floor": the step
// returned a finite, guarded, meaningless command with no error. A NaN now reaches the output
// check and the step is the documented fallback with kNonFiniteCommand.
TEST(NanIsNotAGuardedValue, OverflowingAltitudeCommandIsAnError) {
  quadctl::ControllerConfigf config;
  config.gains.k1 = 2.04978275f;
  config.gains.k2 = 4.41542721f;
  quadctl::StateTransformationControllerf controller(quadctl::QuadrotorParametersf{}, config);
  quadctl::EulerStatef x;
  x.position.z() = -1.61360218e+38f;
  x.velocity.z() = -54224.25f;
  quadctl::TrajectorySamplef ref;
  ref.position.z() = -2.79293405e+21f;
  ref.velocity.z() = -1.83988187e+38f;
  ref.acceleration.z() = 5.54132467e+24f;
  quadctl::ControlOutputf out;
  controller.step(x, ref, out);
  EXPECT_TRUE(out.status.has(StatusFlag::kNonFiniteCommand)) << out.status.bits();
  EXPECT_FALSE(out.status.has(StatusFlag::kCollectiveAccelerationFloor)) << out.status.bits();
  EXPECT_TRUE(out.is_finite());
}

// Also from the long run (double): z̈_d − k1 ė overflows to −inf although the collective
// g + a_z is +1.8e304; the floor took −inf for "below". Any non-finite collective is an error.
TEST(NanIsNotAGuardedValue, OverflowedIntermediateIsAnErrorNotAFloor) {
  quadctl::QuadrotorParametersd p;
  p.gravity = 1.7976931348623123e+308;
  p.mass = 9.0206825535250242e-199;
  p.min_rotor_speed = 0.0;
  p.thrust_factor = 1e300;
  quadctl::ControllerConfigd config;
  config.gains.k1 = std::numeric_limits<double>::max();
  config.gains.k2 = 0.5;
  config.limits.min_collective_acceleration = 1e-300;
  quadctl::StateTransformationControllerd controller(p, config);
  ASSERT_TRUE(controller.validation().ok) << controller.validation().field;
  quadctl::EulerStated x;
  x.position.z() = -0.00047933165484092464;
  x.velocity.z() = 0.00013975738155184249;
  quadctl::TrajectorySampled ref;
  ref.acceleration.z() = -1.7976931348623123e+308;
  quadctl::ControlOutputd out;
  controller.step(x, ref, out);
  EXPECT_TRUE(out.status.has(StatusFlag::kNonFiniteCommand)) << out.status.bits();
  EXPECT_TRUE(out.is_finite());
}

// Found by the re-probe: the geometric controller limited the tilt in force units, which are
// subnormal for a tiny mass (float, 1e-37 kg: θ_d beyond the limit by 20–70 ulps), and accepted
// attitude gains whose product with the inertia overflows (every step an error). The guards now
// work on the thrust per mass, and validate_for() checks k_R = attitude_kr J and k_Ω.
TEST(GeometricGuards, TinyMassKeepsTheTiltLimit) {
  quadctl::QuadrotorParametersf p;
  p.mass = 1e-37f;
  p.min_rotor_speed = 0.0f;
  quadctl::GeometricConfigf config;
  quadctl::GeometricControllerf controller(p, config);
  ASSERT_TRUE(controller.validation().ok) << controller.validation().field;
  quadctl::EulerStatef x;
  x.position = Vector3<float>(-30.0f, 20.0f, 0.0f);  // far from the hover point: tilt-limited
  quadctl::ControlOutputf out;
  controller.step(x, quadctl::Hoverf{}.sample(0.0f), out);
  ASSERT_FALSE(out.status.is_error());
  EXPECT_TRUE(out.status.has(StatusFlag::kReferenceTiltLimited));
  const float tilt = config.limits.max_reference_tilt;
  // The thrust vector's tilt from world z: cos(tilt) = cos φ cos θ.
  const float actual =
      std::acos(std::cos(out.reference_euler.x()) * std::cos(out.reference_euler.y()));
  EXPECT_NEAR(actual, tilt, 1e-5f);
}

TEST(GeometricGuards, AttitudeGainsTimesInertiaMustBeFinite) {
  quadctl::QuadrotorParametersd p;
  p.inertia_xx = 2.0;
  quadctl::GeometricConfigd config;
  config.gains.attitude_kr.x() = std::numeric_limits<double>::max();
  EXPECT_TRUE(validate(config).ok);
  const quadctl::GeometricControllerd controller(p, config);
  EXPECT_FALSE(controller.validation().ok);
  EXPECT_STREQ(controller.validation().field, "gains.attitude_kr");
}

}  // namespace
