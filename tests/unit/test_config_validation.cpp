// validate(ControllerConfig), field by field: every backstepping gain, the PD gains, each
// guard limit, both option enums (out-of-range values via static_cast), the command-filter
// frequency and the control period. Each bad value (zero, negative, NaN, ±Inf, and the range
// ends where a range applies) is rejected with Validation::field naming that field; good
// values at the edges pass. A controller built with such a configuration reports it.
#include "unit/test_support.hpp"

#include <gtest/gtest.h>

#include <quadctl/quadctl.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace {

using quadctl::ControllerConfig;
using quadctl::ReferenceDerivatives;
using quadctl::TorqueMapping;
using quadctl::Validation;

template <class Scalar>
class ControllerConfigValidation : public ::testing::Test {};
TYPED_TEST_SUITE(ControllerConfigValidation, quadctl_test::Scalars, quadctl_test::ScalarName);

/// Zero (both signs), negative (small and large), NaN and ±Inf.
template <class Scalar>
std::vector<Scalar> not_positive_finite() {
  using L = std::numeric_limits<Scalar>;
  return {Scalar(0), -Scalar(0),     Scalar(-1),    -L::denorm_min(),
          -L::max(), L::quiet_NaN(), L::infinity(), -L::infinity()};
}

template <class Scalar>
std::string describe(const char* field, Scalar value) {
  return std::string(field) + " = " + std::to_string(static_cast<double>(value));
}

void expect_rejected_as(const Validation& v, const char* field, const std::string& what) {
  EXPECT_FALSE(v.ok) << what;
  EXPECT_FALSE(static_cast<bool>(v)) << what;
  ASSERT_NE(v.field, nullptr) << what;
  EXPECT_STREQ(v.field, field) << what;
  ASSERT_NE(v.problem, nullptr) << what;
  EXPECT_GT(std::strlen(v.problem), 0u) << what << ": the problem must be described";
}

void expect_accepted(const Validation& v, const std::string& what) {
  EXPECT_TRUE(v.ok) << what << " rejected as " << v.field << ": " << v.problem;
  EXPECT_TRUE(static_cast<bool>(v)) << what;
}

/// Every scalar field that must be positive and finite, with the name validate() reports.
template <class Scalar>
struct ScalarField {
  const char* name;
  Scalar& (*get)(ControllerConfig<Scalar>&);
};

template <class Scalar>
std::vector<ScalarField<Scalar>> positive_fields() {
  using C = ControllerConfig<Scalar>;
  return {
      {"gains.k1", [](C& c) -> Scalar& { return c.gains.k1; }},
      {"gains.k2", [](C& c) -> Scalar& { return c.gains.k2; }},
      {"gains.k3", [](C& c) -> Scalar& { return c.gains.k3; }},
      {"gains.k4", [](C& c) -> Scalar& { return c.gains.k4; }},
      {"gains.k7", [](C& c) -> Scalar& { return c.gains.k7; }},
      {"gains.k8", [](C& c) -> Scalar& { return c.gains.k8; }},
      {"gains.k9", [](C& c) -> Scalar& { return c.gains.k9; }},
      {"gains.k10", [](C& c) -> Scalar& { return c.gains.k10; }},
      {"gains.k11", [](C& c) -> Scalar& { return c.gains.k11; }},
      {"gains.k12", [](C& c) -> Scalar& { return c.gains.k12; }},
      {"pd.kp", [](C& c) -> Scalar& { return c.pd.kp; }},
      {"pd.kd", [](C& c) -> Scalar& { return c.pd.kd; }},
      {"limits.max_reference_tilt", [](C& c) -> Scalar& { return c.limits.max_reference_tilt; }},
      {"limits.min_collective_acceleration",
       [](C& c) -> Scalar& { return c.limits.min_collective_acceleration; }},
      {"limits.min_tilt_cosine", [](C& c) -> Scalar& { return c.limits.min_tilt_cosine; }},
      {"filter_natural_frequency", [](C& c) -> Scalar& { return c.filter_natural_frequency; }},
      {"control_period", [](C& c) -> Scalar& { return c.control_period; }},
  };
}

TYPED_TEST(ControllerConfigValidation, DefaultsPass) {
  expect_accepted(quadctl::validate(ControllerConfig<TypeParam>{}), "default configuration");
}

TYPED_TEST(ControllerConfigValidation, EveryScalarFieldRejectsZeroNegativeNanAndInf) {
  using Scalar = TypeParam;
  const std::vector<ScalarField<Scalar>> fields = positive_fields<Scalar>();
  ASSERT_EQ(fields.size(), 17u);
  for (const ScalarField<Scalar>& f : fields) {
    for (const Scalar bad : not_positive_finite<Scalar>()) {
      ControllerConfig<Scalar> c;
      f.get(c) = bad;
      expect_rejected_as(quadctl::validate(c), f.name, describe(f.name, bad));
    }
  }
}

TYPED_TEST(ControllerConfigValidation, UnboundedFieldsAcceptAnyPositiveFiniteValue) {
  using Scalar = TypeParam;
  using L = std::numeric_limits<Scalar>;
  for (const ScalarField<Scalar>& f : positive_fields<Scalar>()) {
    const std::string name = f.name;
    if (name == "limits.max_reference_tilt" || name == "limits.min_tilt_cosine" ||
        name == "limits.min_collective_acceleration")
      continue;
    // A gain's loop needs 1 + k_a k_b finite and the filter ω_n² finite: those fields are
    // unbounded up to the square root of max (their overflow is rejected, see
    // GainsAndFilterWhoseSquaresOverflowAreRejected).
    const bool squared = name.rfind("gains.", 0) == 0 || name == "filter_natural_frequency" ||
                         name == "control_period";  // ω_n² h must be finite too
    const Scalar top = squared ? std::sqrt(L::max()) / Scalar(4) : L::max();
    for (const Scalar good : {L::denorm_min(), L::min(), Scalar(1e-3), Scalar(1e3), top}) {
      ControllerConfig<Scalar> c;
      f.get(c) = good;
      expect_accepted(quadctl::validate(c), describe(f.name, good));
    }
  }
}

// ũ1 divides the horizontal command: its floor must be a normal number (1/floor finite).
TYPED_TEST(ControllerConfigValidation, CollectiveFloorMustBeANormalNumber) {
  using Scalar = TypeParam;
  using L = std::numeric_limits<Scalar>;
  for (const Scalar bad : {L::denorm_min(), L::min() / Scalar(4)}) {
    ControllerConfig<Scalar> c;
    c.limits.min_collective_acceleration = bad;
    expect_rejected_as(quadctl::validate(c), "limits.min_collective_acceleration",
                       describe("limits.min_collective_acceleration", bad));
  }
  for (const Scalar good : {L::min(), Scalar(1e-3), Scalar(1e3), L::max()}) {
    ControllerConfig<Scalar> c;
    c.limits.min_collective_acceleration = good;
    expect_accepted(quadctl::validate(c), describe("limits.min_collective_acceleration", good));
  }
}

TYPED_TEST(ControllerConfigValidation, GainsAndFilterWhoseSquaresOverflowAreRejected) {
  using Scalar = TypeParam;
  const Scalar huge = std::sqrt(std::numeric_limits<Scalar>::max()) * Scalar(4);
  ControllerConfig<Scalar> c;
  c.gains.k7 = c.gains.k8 = huge;
  expect_rejected_as(quadctl::validate(c), "gains.k8", "k7 = k8 = 4 sqrt(max)");
  c = {};
  c.filter_natural_frequency = huge;
  expect_rejected_as(quadctl::validate(c), "filter_natural_frequency", "4 sqrt(max)");
}

TYPED_TEST(ControllerConfigValidation, MaxReferenceTiltMustLieBelowHalfPi) {
  using Scalar = TypeParam;
  const Scalar half_pi = quadctl::pi<Scalar>() / Scalar(2);
  for (const Scalar bad : {half_pi, std::nextafter(half_pi, Scalar(4)), Scalar(2),
                           quadctl::pi<Scalar>(), Scalar(100)}) {
    ControllerConfig<Scalar> c;
    c.limits.max_reference_tilt = bad;
    expect_rejected_as(quadctl::validate(c), "limits.max_reference_tilt",
                       describe("limits.max_reference_tilt", bad));
  }
  // Below 1e-3 rad the bound has too few digits to hold (ũ1 tan(max tilt) nears subnormal).
  for (const Scalar bad : {std::numeric_limits<Scalar>::min(), Scalar(1e-4)}) {
    ControllerConfig<Scalar> c;
    c.limits.max_reference_tilt = bad;
    expect_rejected_as(quadctl::validate(c), "limits.max_reference_tilt",
                       describe("limits.max_reference_tilt", bad));
  }
  for (const Scalar good :
       {Scalar(1e-3), Scalar(0.1), Scalar(1.5), std::nextafter(half_pi, Scalar(0))}) {
    ControllerConfig<Scalar> c;
    c.limits.max_reference_tilt = good;
    expect_accepted(quadctl::validate(c), describe("limits.max_reference_tilt", good));
  }
}

TYPED_TEST(ControllerConfigValidation, MinTiltCosineMustLieBelowOne) {
  using Scalar = TypeParam;
  for (const Scalar bad : {Scalar(1), std::nextafter(Scalar(1), Scalar(2)), Scalar(1.5)}) {
    ControllerConfig<Scalar> c;
    c.limits.min_tilt_cosine = bad;
    expect_rejected_as(quadctl::validate(c), "limits.min_tilt_cosine",
                       describe("limits.min_tilt_cosine", bad));
  }
  for (const Scalar good :
       {std::numeric_limits<Scalar>::min(), Scalar(0.5), std::nextafter(Scalar(1), Scalar(0))}) {
    ControllerConfig<Scalar> c;
    c.limits.min_tilt_cosine = good;
    expect_accepted(quadctl::validate(c), describe("limits.min_tilt_cosine", good));
  }
}

TYPED_TEST(ControllerConfigValidation, EnumsOutOfRangeAreRejected) {
  using Scalar = TypeParam;
  for (const int bad : {4, 5, -1, 255, 1 << 20}) {
    ControllerConfig<Scalar> c;
    c.derivatives = static_cast<ReferenceDerivatives>(bad);
    expect_rejected_as(quadctl::validate(c), "derivatives", "derivatives = " + std::to_string(bad));
  }
  for (const int bad : {2, 3, -1, 255, 1 << 20}) {
    ControllerConfig<Scalar> c;
    c.torque_mapping = static_cast<TorqueMapping>(bad);
    expect_rejected_as(quadctl::validate(c), "torque_mapping",
                       "torque_mapping = " + std::to_string(bad));
  }
  for (const ReferenceDerivatives d :
       {ReferenceDerivatives::kAnalytic, ReferenceDerivatives::kCommandFilter,
        ReferenceDerivatives::kNone}) {
    for (const TorqueMapping m : {TorqueMapping::kPaperModel, TorqueMapping::kRigidBody}) {
      ControllerConfig<Scalar> c;
      c.derivatives = d;
      c.torque_mapping = m;
      expect_accepted(quadctl::validate(c), "every valid enum combination");
    }
  }
}

TYPED_TEST(ControllerConfigValidation, FirstWrongFieldIsReported) {
  using Scalar = TypeParam;
  ControllerConfig<Scalar> c;
  c.control_period = Scalar(0);
  c.torque_mapping = static_cast<TorqueMapping>(7);
  c.limits.min_tilt_cosine = Scalar(2);
  c.pd.kd = Scalar(-1);
  c.gains.k9 = std::numeric_limits<Scalar>::quiet_NaN();
  // Reported in declaration order: gains, pd, limits, options, filter, period.
  const char* expected[] = {"gains.k9", "pd.kd", "limits.min_tilt_cosine", "torque_mapping",
                            "control_period"};
  for (const char* field : expected) {
    const Validation v = quadctl::validate(c);
    expect_rejected_as(v, field, std::string("several wrong fields, next ") + field);
    const std::string name = field;
    if (name == "gains.k9") c.gains.k9 = Scalar(12);
    if (name == "pd.kd") c.pd.kd = Scalar(4);
    if (name == "limits.min_tilt_cosine") c.limits.min_tilt_cosine = Scalar(0.5);
    if (name == "torque_mapping") c.torque_mapping = TorqueMapping::kRigidBody;
    if (name == "control_period") c.control_period = Scalar(0.01);
  }
  expect_accepted(quadctl::validate(c), "all fields repaired");
}

/// A controller built with a wrong configuration names the field and refuses to run.
template <class Controller, class Scalar>
void expect_controller_refuses(const ControllerConfig<Scalar>& c, const char* field) {
  Controller controller(quadctl::QuadrotorParameters<Scalar>{}, c);
  const Validation v = controller.validation();
  EXPECT_FALSE(v.ok);
  EXPECT_STREQ(v.field, field) << Controller::name();
  quadctl::ControlOutput<Scalar> out;
  quadctl::EulerState<Scalar> x;
  x.position.y() = Scalar(1);
  const quadctl::Status s = controller.step(x, quadctl::TrajectorySample<Scalar>{}, out);
  EXPECT_EQ(s, quadctl::Status(quadctl::StatusFlag::kInvalidConfiguration)) << field;
  EXPECT_EQ(out.status, s);
  EXPECT_TRUE(out.rotor_speed.isZero(Scalar(0))) << "documented: zero rotor speeds";
}

TYPED_TEST(ControllerConfigValidation, ControllersReportTheWrongField) {
  using Scalar = TypeParam;
  for (const ScalarField<Scalar>& f : positive_fields<Scalar>()) {
    ControllerConfig<Scalar> c;
    f.get(c) = std::numeric_limits<Scalar>::quiet_NaN();
    expect_controller_refuses<quadctl::StateTransformationController<Scalar>>(c, f.name);
    expect_controller_refuses<quadctl::SmallAnglePdController<Scalar>>(c, f.name);
  }
  ControllerConfig<Scalar> c;
  c.derivatives = static_cast<ReferenceDerivatives>(9);
  expect_controller_refuses<quadctl::StateTransformationController<Scalar>>(c, "derivatives");
  ControllerConfig<Scalar> d;
  d.torque_mapping = static_cast<TorqueMapping>(9);
  expect_controller_refuses<quadctl::SmallAnglePdController<Scalar>>(d, "torque_mapping");
  // With a valid configuration the same controller reports success.
  const quadctl::StateTransformationController<Scalar> good(quadctl::QuadrotorParameters<Scalar>{},
                                                            ControllerConfig<Scalar>{});
  EXPECT_TRUE(good.validation().ok) << good.validation().field;
}

}  // namespace
