// Conformance test of the Controller contract (include/quadctl/control/controller_concepts.hpp):
// a GoogleTest type-parameterised suite that a new controller instantiates in one line,
//
//   QUADCTL_CONTROLLER_CONFORMANCE(MyLawDouble, my::Controller<double>, 0.005);
//
// (at namespace scope; the type must not contain a top-level comma: use an alias). The third
// argument is the bound [m] on the steady RMS position error of the circle flight below.
//
// The suite uses the contract only: construction from (QuadrotorParameters, default
// configuration), step() from EulerState and VehicleState, reset(), validation(),
// control_period() and name(). The default configuration is `C::Config{}` when the controller
// declares a Config type, else `ControllerConfig<S>{}` (the cascades'). A controller built
// otherwise instantiates the suite with its own case type (QUADCTL_CONTROLLER_CONFORMANCE_CASE),
// a struct with `Controller`, `Scalar`, `static Controller make(const QuadrotorParameters<S>&)`
// and `static double steady_rms_bound()`, and optionally `static quadctl::QuadrotorFrame
// rotor_frame()` (the plant's frame in the closed-loop check; "+" when absent: a controller
// with an X mixer flies an X plant).
//
// Checks, each with its independent figure:
// - Contract: is_controller<C, S> (compile time); the default configuration validates; the
//   period is positive and finite and the name is not empty.
// - Hover fixed point: at rest on a Hover reference (several yaws) the step reports no flag,
//   the achieved thrust is m g and the rotor speeds are √(m g / (4 b)), both computed here from
//   the parameters, to a few ε; the torques vanish to a few ε of m g l.
// - Never non-finite: 4000 random states and references (moderate, huge, NaN, ±Inf mixed;
//   std::mt19937 with a fixed seed) through one controller instance, in the Euler form and as
//   VehicleState: every output field finite (ControlOutput::is_finite), rotor speeds within
//   [min_rotor_speed, max_rotor_speed], and the status consistent with the input: a non-finite
//   Euler state ⇔ kNonFiniteState, a non-finite reference ⇔ kNonFiniteReference (a non-finite
//   or zero-quaternion VehicleState ⇒ kNonFiniteState); then the output is the documented
//   fallback of control_output.hpp (achieved thrust m g, zero torque).
// - Invalid configuration (mass 0, −1, NaN; gravity Inf; thrust factor 0; rotors unable to
//   lift): the validation fails and names a field; a step returns kInvalidConfiguration with
//   every rotor speed exactly zero, for a valid and for a NaN state, in both state forms.
// - reset(): after 25 steps along a circle, reset(); the next 5 outputs equal, bit for bit, those
//   of a freshly built controller given the same inputs.
// - VehicleState step = EulerState step: the quaternion from the Euler angles by Eigen's
//   AngleAxis (not the library's conversion), ω = W(Θ) Θ̇ by quadctl::body_rate_matrix; 300
//   random states within 45° of roll and pitch; every field within 2e3 ε (1 + |field|).
// - Closed loop: circle720 (720° in 20 s, radius 1 m, climb 0.1 m/s) on quadctl::RigidBodyModel
//   by quadctl::simulate from rest at the circle's start: completed, no error step, every
//   output finite and within the rotor limits, steady RMS (TrackingMetrics, t ≥ 10 s) below the
//   bound of the instantiation.
#pragma once

#include <gtest/gtest.h>

#include "conformance/conformance_support.hpp"

#include <quadctl/control/control_output.hpp>
#include <quadctl/control/controller_concepts.hpp>
#include <quadctl/control/controller_config.hpp>
#include <quadctl/core/math.hpp>
#include <quadctl/core/status.hpp>
#include <quadctl/geometry/euler_state.hpp>
#include <quadctl/geometry/rotation.hpp>
#include <quadctl/geometry/vehicle_state.hpp>
#include <quadctl/model/rigid_body_model.hpp>
#include <quadctl/simulation/closed_loop.hpp>
#include <quadctl/simulation/tracking_metrics.hpp>
#include <quadctl/trajectory/ascending_circle.hpp>
#include <quadctl/trajectory/hover.hpp>
#include <quadctl/trajectory/trajectory_sample.hpp>
#include <quadctl/vehicle/parameters.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <utility>

namespace quadctl_conformance {

/// The scalar of controller C: what its control_period() returns (the contract says S).
template <class C>
using controller_scalar_t = std::decay_t<decltype(std::declval<const C&>().control_period())>;

/// The default configuration type of controller C: C::Config when declared, else the cascades'
/// ControllerConfig<S>.
template <class C, class = void>
struct default_controller_config {
  using type = quadctl::ControllerConfig<controller_scalar_t<C>>;
};
template <class C>
struct default_controller_config<C, std::void_t<typename C::Config>> {
  using type = typename C::Config;
};

/// The case type of the default instantiation: C built from the parameters and the default
/// configuration. A derived struct adds steady_rms_bound().
template <class C>
struct ControllerCase {
  using Controller = C;
  using Scalar = controller_scalar_t<C>;
  using Config = typename default_controller_config<C>::type;
  static_assert(
      std::is_constructible<C, const quadctl::QuadrotorParameters<Scalar>&, const Config&>::value,
      "the controller must be constructible from (QuadrotorParameters<S>, Config); "
      "otherwise write a case type and use QUADCTL_CONTROLLER_CONFORMANCE_CASE");
  static C make(const quadctl::QuadrotorParameters<Scalar>& p) { return C(p, Config{}); }
};

namespace controller_detail {

template <class Case>
using rotor_frame_t = decltype(Case::rotor_frame());

/// The plant's rotor frame for a case: Case::rotor_frame() when declared, else "+".
template <class Case>
quadctl::QuadrotorFrame rotor_frame_of() {
  if constexpr (quadctl::detail::is_detected<rotor_frame_t, Case>::value) {
    return Case::rotor_frame();
  } else {
    return quadctl::QuadrotorFrame::kPlus;
  }
}

template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;

inline std::string flags(quadctl::Status s) {
  std::string out;
  for (quadctl::StatusFlag f : quadctl::kAllStatusFlags) {
    if (s.has(f)) out += std::string(quadctl::to_string(f)) + " ";
  }
  return out.empty() ? "ok" : out;
}

/// Random coefficients: moderate, large, huge or (when asked) NaN / ±Inf.
template <class S>
class Draw {
 public:
  explicit Draw(unsigned seed) : rng_(seed) {}

  S uniform(S lo, S hi) { return std::uniform_real_distribution<S>(lo, hi)(rng_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool chance(double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p; }

  /// A coefficient of typical size `typical`: 80 % moderate, 12 % up to 1000× larger, 8 % huge
  /// (10^6 up to a tenth of the largest finite value, either sign).
  S finite(S typical) {
    const int k = integer(0, 99);
    if (k < 80) return uniform(-typical, typical);
    if (k < 92) return uniform(S(-1000), S(1000)) * typical;
    const S exponent = uniform(S(6), S(std::numeric_limits<S>::max_exponent10 - 1));
    return (chance(0.5) ? S(1) : S(-1)) * std::pow(S(10), exponent);
  }
  /// NaN, +Inf or −Inf.
  S non_finite() {
    switch (integer(0, 2)) {
      case 0:
        return std::numeric_limits<S>::quiet_NaN();
      case 1:
        return std::numeric_limits<S>::infinity();
      default:
        return -std::numeric_limits<S>::infinity();
    }
  }
  Vec3<S> finite3(S typical) { return Vec3<S>(finite(typical), finite(typical), finite(typical)); }
  Vec3<S> uniform3(S lo, S hi) {
    return Vec3<S>(uniform(lo, hi), uniform(lo, hi), uniform(lo, hi));
  }

 private:
  std::mt19937 rng_;
};

/// Writes a non-finite value into 1..3 random coefficients among `slots`.
template <class S, std::size_t N>
void poison(Draw<S>& draw, S* const (&slots)[N]) {
  const int count = draw.integer(1, 3);
  for (int i = 0; i < count; ++i) {
    *slots[static_cast<std::size_t>(draw.integer(0, static_cast<int>(N) - 1))] = draw.non_finite();
  }
}

template <class S>
quadctl::EulerState<S> random_euler_state(Draw<S>& d) {
  quadctl::EulerState<S> x;
  x.position = d.finite3(S(10));
  x.velocity = d.finite3(S(5));
  x.euler = d.finite3(S(4));  // beyond ±π/2 too: the guards of the domain edge
  x.euler_rate = d.finite3(S(5));
  return x;
}

template <class S>
quadctl::TrajectorySample<S> random_reference(Draw<S>& d) {
  quadctl::TrajectorySample<S> r;
  r.position = d.finite3(S(10));
  r.velocity = d.finite3(S(5));
  r.acceleration = d.finite3(S(10));
  r.jerk = d.finite3(S(20));
  r.snap = d.finite3(S(50));
  r.yaw = d.finite(S(4));
  r.yaw_rate = d.finite(S(2));
  r.yaw_acceleration = d.finite(S(5));
  return r;
}

/// Every scalar field of the EulerState / TrajectorySample / VehicleState, for poisoning.
template <class S>
void poison_state(Draw<S>& d, quadctl::EulerState<S>& x) {
  S* const slots[] = {&x.position.x(), &x.position.y(),   &x.position.z(),   &x.velocity.x(),
                      &x.velocity.y(), &x.velocity.z(),   &x.euler.x(),      &x.euler.y(),
                      &x.euler.z(),    &x.euler_rate.x(), &x.euler_rate.y(), &x.euler_rate.z()};
  poison(d, slots);
}
template <class S>
void poison_reference(Draw<S>& d, quadctl::TrajectorySample<S>& r) {
  S* const slots[] = {
      &r.position.x(),     &r.position.y(),    &r.position.z(),     &r.velocity.x(),
      &r.velocity.y(),     &r.velocity.z(),    &r.acceleration.x(), &r.acceleration.y(),
      &r.acceleration.z(), &r.jerk.x(),        &r.jerk.y(),         &r.jerk.z(),
      &r.snap.x(),         &r.snap.y(),        &r.snap.z(),         &r.yaw,
      &r.yaw_rate,         &r.yaw_acceleration};
  poison(d, slots);
}
template <class S>
void poison_vehicle_state(Draw<S>& d, quadctl::VehicleState<S>& x) {
  S* const slots[] = {&x.position.x(), &x.position.y(), &x.position.z(),  &x.velocity.x(),
                      &x.velocity.y(), &x.velocity.z(), &x.attitude.w(),  &x.attitude.x(),
                      &x.attitude.y(), &x.attitude.z(), &x.body_rate.x(), &x.body_rate.y(),
                      &x.body_rate.z()};
  poison(d, slots);
}

/// Finite output, rotor speeds within the limits; the returned status is the output's.
template <class S>
::testing::AssertionResult sane(const quadctl::ControlOutput<S>& o, quadctl::Status returned,
                                const quadctl::QuadrotorParameters<S>& p) {
  if (returned != o.status)
    return ::testing::AssertionFailure() << "returned status " << flags(returned)
                                         << "differs from out.status " << flags(o.status);
  if (!o.is_finite()) return ::testing::AssertionFailure() << "a field is not finite";
  for (int i = 0; i < 4; ++i) {
    if (!(o.rotor_speed(i) >= p.min_rotor_speed && o.rotor_speed(i) <= p.max_rotor_speed))
      return ::testing::AssertionFailure()
             << "rotor " << i + 1 << " speed " << o.rotor_speed(i) << " outside ["
             << p.min_rotor_speed << ", " << p.max_rotor_speed << "]";
  }
  return ::testing::AssertionSuccess();
}

/// The documented fallback after an error flag (control_output.hpp): the rotors give hover
/// thrust m g and no torque (all four at the hover speed).
template <class S>
::testing::AssertionResult is_hover_fallback(const quadctl::ControlOutput<S>& o,
                                             const quadctl::QuadrotorParameters<S>& p) {
  const S mg = p.mass * p.gravity;
  const S eps = std::numeric_limits<S>::epsilon();
  if (!(std::abs(o.achieved_input(0) - mg) <= S(8) * eps * mg))
    return ::testing::AssertionFailure()
           << "fallback thrust " << o.achieved_input(0) << " != m g " << mg;
  if (!(o.achieved_input.template tail<3>().cwiseAbs().maxCoeff() == S(0)))
    return ::testing::AssertionFailure()
           << "fallback torque " << o.achieved_input.template tail<3>().transpose() << " != 0";
  return ::testing::AssertionSuccess();
}

template <class S>
bool same_bits(S a, S b) {
  return std::memcmp(&a, &b, sizeof(S)) == 0;
}
template <class S, int R>
bool same_bits(const Eigen::Matrix<S, R, 1>& a, const Eigen::Matrix<S, R, 1>& b) {
  return std::memcmp(a.data(), b.data(), sizeof(S) * static_cast<std::size_t>(R)) == 0;
}

/// Every field of two outputs bit for bit equal.
template <class S>
::testing::AssertionResult bitwise_equal(const quadctl::ControlOutput<S>& a,
                                         const quadctl::ControlOutput<S>& b) {
  const std::pair<const char*, bool> fields[] = {
      {"achieved_input", same_bits(a.achieved_input, b.achieved_input)},
      {"requested_input", same_bits(a.requested_input, b.requested_input)},
      {"rotor_speed", same_bits(a.rotor_speed, b.rotor_speed)},
      {"omega_r", same_bits(a.omega_r, b.omega_r)},
      {"reference_euler", same_bits(a.reference_euler, b.reference_euler)},
      {"reference_euler_rate", same_bits(a.reference_euler_rate, b.reference_euler_rate)},
      {"reference_euler_accel", same_bits(a.reference_euler_accel, b.reference_euler_accel)},
      {"errors", same_bits(a.errors.packed(), b.errors.packed())},
      {"commanded_accel", same_bits(a.commanded_accel, b.commanded_accel)},
      {"collective_accel", same_bits(a.collective_accel, b.collective_accel)},
      {"status", a.status == b.status}};
  for (const auto& f : fields) {
    if (!f.second) return ::testing::AssertionFailure() << f.first << " differs";
  }
  return ::testing::AssertionSuccess();
}

/// max |a − b| / (1 + max |a|) over the coefficients of one field.
template <class S, int R>
S relative_difference(const Eigen::Matrix<S, R, 1>& a, const Eigen::Matrix<S, R, 1>& b) {
  return (a - b).cwiseAbs().maxCoeff() / (S(1) + a.cwiseAbs().maxCoeff());
}
template <class S>
S relative_difference(S a, S b) {
  return std::abs(a - b) / (S(1) + std::abs(a));
}

/// Every field of two outputs within `tol` (1 + |field|); the statuses equal.
template <class S>
::testing::AssertionResult near_outputs(const quadctl::ControlOutput<S>& a,
                                        const quadctl::ControlOutput<S>& b, S tol, S& worst) {
  const std::pair<const char*, S> fields[] = {
      {"achieved_input", relative_difference(a.achieved_input, b.achieved_input)},
      {"requested_input", relative_difference(a.requested_input, b.requested_input)},
      {"rotor_speed", relative_difference(a.rotor_speed, b.rotor_speed)},
      {"omega_r", relative_difference(a.omega_r, b.omega_r)},
      {"reference_euler", relative_difference(a.reference_euler, b.reference_euler)},
      {"reference_euler_rate", relative_difference(a.reference_euler_rate, b.reference_euler_rate)},
      {"reference_euler_accel",
       relative_difference(a.reference_euler_accel, b.reference_euler_accel)},
      {"errors", relative_difference(a.errors.packed(), b.errors.packed())},
      {"commanded_accel", relative_difference(a.commanded_accel, b.commanded_accel)},
      {"collective_accel", relative_difference(a.collective_accel, b.collective_accel)}};
  for (const auto& f : fields) {
    worst = std::max(worst, f.second);
    if (!(f.second <= tol))
      return ::testing::AssertionFailure()
             << f.first << " differs by " << f.second << " (relative), tolerance " << tol;
  }
  if (a.status != b.status)
    return ::testing::AssertionFailure()
           << "status " << flags(a.status) << "vs " << flags(b.status);
  return ::testing::AssertionSuccess();
}

}  // namespace controller_detail

template <class Case>
class ControllerConformance : public ::testing::Test {
 protected:
  static typename Case::Scalar eps() {
    return std::numeric_limits<typename Case::Scalar>::epsilon();
  }
};

TYPED_TEST_SUITE_P(ControllerConformance);

// The contract, at compile time, and the default configuration at run time.
TYPED_TEST_P(ControllerConformance, SatisfiesTheContractAndTheDefaultConfigurationValidates) {
  using C = typename TypeParam::Controller;
  using S = typename TypeParam::Scalar;
  static_assert(quadctl::is_controller<C, S>::value,
                "the type does not fulfil the Controller contract (controller_concepts.hpp)");
  const C c = TypeParam::make(quadctl::QuadrotorParameters<S>{});
  const quadctl::Validation v = c.validation();
  EXPECT_TRUE(v.ok) << v.field << ": " << v.problem;
  EXPECT_TRUE(quadctl::is_positive_finite(c.control_period()));
  ASSERT_NE(C::name(), nullptr);
  EXPECT_GT(std::strlen(C::name()), 0u);
}

// At rest on a Hover reference the step is a fixed point: thrust m g, no torque, equal rotor
// speeds √(m g / (4 b)), no flag. Figures from the parameters, computed here.
TYPED_TEST_P(ControllerConformance, HoverAtTheReferenceIsAFixedPoint) {
  using C = typename TypeParam::Controller;
  using S = typename TypeParam::Scalar;
  const quadctl::QuadrotorParameters<S> p{};
  const S mg = p.mass * p.gravity;
  const S hover_speed = std::sqrt(mg / (S(4) * p.thrust_factor));
  const S eps = this->eps();
  C c = TypeParam::make(p);
  for (const S yaw : {S(0), S(0.7), S(-2.5), S(3.1)}) {
    SCOPED_TRACE(::testing::Message() << "yaw " << yaw);
    quadctl::Hover<S> hover;
    hover.position = quadctl::Vector3<S>(S(1), S(-2), S(3));
    hover.yaw = yaw;
    quadctl::EulerState<S> x;
    x.position = hover.position;
    x.euler = quadctl::Vector3<S>(S(0), S(0), yaw);
    quadctl::ControlOutput<S> out;
    const quadctl::Status st = c.step(x, hover.sample(S(0)), out);
    EXPECT_TRUE(controller_detail::sane(out, st, p));
    EXPECT_TRUE(out.status.ok()) << controller_detail::flags(out.status);
    // u1 = b Σ Ω² after a square root and a square: a few roundings of m g.
    EXPECT_NEAR(out.achieved_input(0), mg, S(8) * eps * mg);
    EXPECT_NEAR(out.requested_input(0), mg, S(8) * eps * mg);
    // Torques: zero up to the rounding of an attitude error of a few ε times the gains; scale
    // m g l, the torque of the weight at the arm.
    const S torque_tol = S(64) * eps * mg * p.arm_length;
    EXPECT_LE(out.requested_input.template tail<3>().cwiseAbs().maxCoeff(), torque_tol);
    EXPECT_LE(out.achieved_input.template tail<3>().cwiseAbs().maxCoeff(), torque_tol);
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(out.rotor_speed(i), hover_speed, S(8) * eps * hover_speed);
  }
}

// 4000 random states and references through one instance (a bad step must not poison the
// next): always finite, within the rotor limits, and flagged as the input deserves.
TYPED_TEST_P(ControllerConformance, OutputIsAlwaysFiniteAndFlagsNonFiniteInputs) {
  using C = typename TypeParam::Controller;
  using S = typename TypeParam::Scalar;
  using quadctl::StatusFlag;
  const quadctl::QuadrotorParameters<S> p{};
  C c = TypeParam::make(p);
  controller_detail::Draw<S> draw(20240611u);
  int non_finite_states = 0;
  int non_finite_references = 0;
  int clean = 0;
  for (int k = 0; k < 4000; ++k) {
    SCOPED_TRACE(::testing::Message() << "sample " << k);
    quadctl::EulerState<S> x = controller_detail::random_euler_state(draw);
    quadctl::TrajectorySample<S> r = controller_detail::random_reference(draw);
    if (draw.chance(0.25)) controller_detail::poison_state(draw, x);
    if (draw.chance(0.25)) controller_detail::poison_reference(draw, r);
    const bool state_finite = x.is_finite();
    const bool reference_finite = r.is_finite();
    non_finite_states += state_finite ? 0 : 1;
    non_finite_references += reference_finite ? 0 : 1;
    clean += state_finite && reference_finite ? 1 : 0;

    quadctl::ControlOutput<S> out;
    const quadctl::Status st = c.step(x, r, out);
    ASSERT_TRUE(controller_detail::sane(out, st, p));
    ASSERT_EQ(out.status.has(StatusFlag::kNonFiniteState), !state_finite)
        << controller_detail::flags(out.status);
    ASSERT_EQ(out.status.has(StatusFlag::kNonFiniteReference), !reference_finite)
        << controller_detail::flags(out.status);
    ASSERT_FALSE(out.status.has(StatusFlag::kInvalidConfiguration));
    if (!state_finite || !reference_finite) {
      ASSERT_TRUE(out.status.is_error());
      ASSERT_TRUE(controller_detail::is_hover_fallback(out, p));
    }

    // The same through the VehicleState step: random quaternion (sometimes zero), body rate.
    quadctl::VehicleState<S> v;
    v.position = draw.finite3(S(10));
    v.velocity = draw.finite3(S(5));
    v.attitude = draw.chance(0.05) ? Eigen::Quaternion<S>(S(0), S(0), S(0), S(0))
                                   : Eigen::Quaternion<S>(draw.finite(S(1)), draw.finite(S(1)),
                                                          draw.finite(S(1)), draw.finite(S(1)));
    v.body_rate = draw.finite3(S(5));
    if (draw.chance(0.25)) controller_detail::poison_vehicle_state(draw, v);
    const bool vehicle_usable = v.is_finite() && v.attitude.coeffs().cwiseAbs().maxCoeff() > S(0);
    const quadctl::Status sv = c.step(v, r, out);
    ASSERT_TRUE(controller_detail::sane(out, sv, p));
    if (!vehicle_usable) {
      ASSERT_TRUE(out.status.has(StatusFlag::kNonFiniteState))
          << controller_detail::flags(out.status);
    }
    ASSERT_EQ(out.status.has(StatusFlag::kNonFiniteReference), !reference_finite)
        << controller_detail::flags(out.status);
    if (out.status.has(StatusFlag::kNonFiniteState) ||
        out.status.has(StatusFlag::kNonFiniteReference)) {
      ASSERT_TRUE(controller_detail::is_hover_fallback(out, p));
    }
  }
  // The mix really covers each case.
  EXPECT_GT(non_finite_states, 500);
  EXPECT_GT(non_finite_references, 500);
  EXPECT_GT(clean, 1500);
}

// Invalid parameters: validation fails, every step reports kInvalidConfiguration with the motors
// off (all rotor speeds exactly zero), whatever the state.
TYPED_TEST_P(ControllerConformance, InvalidConfigurationGivesMotorsOff) {
  using C = typename TypeParam::Controller;
  using S = typename TypeParam::Scalar;
  using quadctl::StatusFlag;
  struct Bad {
    const char* what;
    quadctl::QuadrotorParameters<S> params;
  };
  Bad cases[6] = {};
  cases[0].what = "mass 0";
  cases[0].params.mass = S(0);
  cases[1].what = "mass -1";
  cases[1].params.mass = S(-1);
  cases[2].what = "mass NaN";
  cases[2].params.mass = std::numeric_limits<S>::quiet_NaN();
  cases[3].what = "gravity Inf";
  cases[3].params.gravity = std::numeric_limits<S>::infinity();
  cases[4].what = "thrust_factor 0";
  cases[4].params.thrust_factor = S(0);
  cases[5].what = "rotors cannot lift (max_rotor_speed 100)";
  cases[5].params.max_rotor_speed = S(100);
  for (const Bad& bad : cases) {
    SCOPED_TRACE(bad.what);
    C c = TypeParam::make(bad.params);
    const quadctl::Validation v = c.validation();
    EXPECT_FALSE(v.ok);
    ASSERT_NE(v.field, nullptr);
    EXPECT_GT(std::strlen(v.field), 0u);

    quadctl::EulerState<S> nan_state;
    nan_state.position.x() = std::numeric_limits<S>::quiet_NaN();
    for (const quadctl::EulerState<S>& x : {quadctl::EulerState<S>{}, nan_state}) {
      quadctl::ControlOutput<S> out;
      out.rotor_speed.setConstant(S(123));  // must be overwritten
      const quadctl::Status st = c.step(x, quadctl::TrajectorySample<S>{}, out);
      EXPECT_EQ(st, out.status);
      EXPECT_TRUE(out.status.has(StatusFlag::kInvalidConfiguration))
          << controller_detail::flags(out.status);
      EXPECT_TRUE(out.is_finite());
      EXPECT_EQ(out.rotor_speed, quadctl::Vector4<S>::Zero());

      quadctl::VehicleState<S> vx;
      vx.position = x.position;
      out.rotor_speed.setConstant(S(123));
      const quadctl::Status sv = c.step(vx, quadctl::TrajectorySample<S>{}, out);
      EXPECT_EQ(sv, out.status);
      EXPECT_TRUE(out.status.has(StatusFlag::kInvalidConfiguration))
          << controller_detail::flags(out.status);
      EXPECT_TRUE(out.is_finite());
      EXPECT_EQ(out.rotor_speed, quadctl::Vector4<S>::Zero());
    }
  }
}

// reset() forgets everything a flight left behind: after reset() the outputs equal those of a
// freshly built controller, bit for bit, for a sequence of steps (state left in the controller
// shows only from the second step on, e.g. a filter's rate, or the last Ωr in the gyroscopic
// terms, which the probe states' non-zero rates expose).
TYPED_TEST_P(ControllerConformance, ResetRestoresAFreshController) {
  using C = typename TypeParam::Controller;
  using S = typename TypeParam::Scalar;
  const quadctl::QuadrotorParameters<S> p{};
  controller_detail::Draw<S> draw(7u);
  const auto circle =
      quadctl::AscendingCircle<S>::from_degrees(S(720), S(20), S(1), S(0.1), S(0.3));
  const auto moving_state = [&draw](const quadctl::TrajectorySample<S>& r) {
    quadctl::EulerState<S> x;
    x.position = r.position + draw.uniform3(S(-0.3), S(0.3));
    x.velocity = r.velocity + draw.uniform3(S(-0.3), S(0.3));
    x.euler = draw.uniform3(S(-0.4), S(0.4));
    x.euler_rate = draw.uniform3(S(-1), S(1));
    return x;
  };
  C used = TypeParam::make(p);
  quadctl::ControlOutput<S> out;
  for (int k = 0; k < 25; ++k) {
    const quadctl::TrajectorySample<S> r = circle.sample(S(0.01) * S(k));
    used.step(moving_state(r), r, out);
  }
  used.reset();
  C fresh = TypeParam::make(p);
  for (int k = 0; k < 5; ++k) {
    SCOPED_TRACE(::testing::Message() << "step " << k << " after reset");
    const quadctl::TrajectorySample<S> r = circle.sample(S(3) + S(0.01) * S(k));
    const quadctl::EulerState<S> x = moving_state(r);
    quadctl::ControlOutput<S> a;
    quadctl::ControlOutput<S> b;
    used.step(x, r, a);
    fresh.step(x, r, b);
    EXPECT_TRUE(controller_detail::bitwise_equal(a, b));
  }
}

// The VehicleState step is the Euler-form step of the same physical state. The quaternion comes
// from Eigen's AngleAxis, R = Rz(ψ) Ry(θ) Rx(φ), the body rate from ω = W(Θ) Θ̇. Tolerance: the
// conversion back to Euler angles and rates costs a few ε (|θ| ≤ 45°: 1/cos θ ≤ √2); the laws
// amplify an angle error by their gains (attitude 145 s⁻², the rotor map's squared speeds), so
// 2e3 ε of (1 + |field|) per field (measured worst over the library's controllers: 900 ε, the
// geometric controller in float; 56–370 ε otherwise).
TYPED_TEST_P(ControllerConformance, VehicleStateStepEqualsEulerStateStep) {
  using C = typename TypeParam::Controller;
  using S = typename TypeParam::Scalar;
  using V3 = quadctl::Vector3<S>;
  const quadctl::QuadrotorParameters<S> p{};
  controller_detail::Draw<S> draw(99u);
  const S limit = quadctl::deg_to_rad(S(45));
  S worst = S(0);
  for (int k = 0; k < 300; ++k) {
    SCOPED_TRACE(::testing::Message() << "sample " << k);
    quadctl::EulerState<S> x;
    x.position = draw.uniform3(S(-3), S(3));
    x.velocity = draw.uniform3(S(-2), S(2));
    x.euler =
        V3(draw.uniform(-limit, limit), draw.uniform(-limit, limit), draw.uniform(S(-3.1), S(3.1)));
    x.euler_rate = draw.uniform3(S(-2), S(2));
    quadctl::TrajectorySample<S> r;
    r.position = draw.uniform3(S(-3), S(3));
    r.velocity = draw.uniform3(S(-2), S(2));
    r.acceleration = draw.uniform3(S(-3), S(3));
    r.jerk = draw.uniform3(S(-5), S(5));
    r.snap = draw.uniform3(S(-10), S(10));
    r.yaw = draw.uniform(S(-3), S(3));
    r.yaw_rate = draw.uniform(S(-1), S(1));
    r.yaw_acceleration = draw.uniform(S(-1), S(1));

    using AA = Eigen::AngleAxis<S>;
    quadctl::VehicleState<S> v;
    v.position = x.position;
    v.velocity = x.velocity;
    v.attitude = Eigen::Quaternion<S>(AA(x.euler.z(), V3::UnitZ()) * AA(x.euler.y(), V3::UnitY()) *
                                      AA(x.euler.x(), V3::UnitX()));
    v.body_rate = quadctl::body_rate_matrix(quadctl::EulerTrig<S>(x.euler)) * x.euler_rate;

    C a = TypeParam::make(p);
    C b = TypeParam::make(p);
    quadctl::ControlOutput<S> from_euler;
    quadctl::ControlOutput<S> from_vehicle;
    const quadctl::Status sa = a.step(x, r, from_euler);
    const quadctl::Status sb = b.step(v, r, from_vehicle);
    ASSERT_TRUE(controller_detail::sane(from_euler, sa, p));
    ASSERT_TRUE(controller_detail::sane(from_vehicle, sb, p));
    ASSERT_FALSE(from_euler.status.is_error()) << controller_detail::flags(from_euler.status);
    ASSERT_TRUE(
        controller_detail::near_outputs(from_euler, from_vehicle, S(2000) * this->eps(), worst));
  }
  std::printf("[ conformance ] %s: VehicleState vs EulerState step, worst %.3g eps\n", C::name(),
              static_cast<double>(worst / this->eps()));
}

// circle720 on the Newton-Euler rigid body from rest at the circle's start, through simulate():
// completed, no error step, finite outputs within the rotor limits, steady RMS below the bound.
TYPED_TEST_P(ControllerConformance, TracksAShortCircleOnTheRigidBody) {
  using C = typename TypeParam::Controller;
  using S = typename TypeParam::Scalar;
  using Plant = quadctl::RigidBodyModel<S>;
  const quadctl::QuadrotorParameters<S> p{};
  C c = TypeParam::make(p);
  const Plant plant(p);
  const auto circle = quadctl::AscendingCircle<S>::from_degrees(S(720), S(20), S(1), S(0.1), S(0));
  quadctl::EulerState<S> start;
  start.position = circle.sample(S(0)).position;  // (0, 1, 0), at rest
  typename Plant::State state = Plant::from_euler_state(start);
  quadctl::SimulationConfig<S> timing;
  timing.duration = S(20);
  timing.control_period = c.control_period();
  timing.rotor_frame = controller_detail::rotor_frame_of<TypeParam>();
  quadctl::TrackingMetrics<S> metrics(timing.duration);
  bool outputs_sane = true;
  const auto result = quadctl::simulate(plant, c, circle, state, timing, [&](const auto& s) {
    metrics.add(s);
    if (!controller_detail::sane(*s.control, s.control->status, p)) outputs_sane = false;
    return true;
  });
  EXPECT_EQ(result.status, quadctl::SimulationStatus::kCompleted)
      << quadctl::to_string(result.status);
  EXPECT_EQ(result.periods_run, timing.periods());
  const quadctl::TrackingSummary<S> s = metrics.summary();
  EXPECT_TRUE(outputs_sane);
  EXPECT_EQ(s.error_steps, 0);
  const double steady = static_cast<double>(s.steady_rms_error_m);
  std::printf(
      "[ conformance ] %s (%s): circle720 on the rigid body, steady RMS %.4g mm "
      "(bound %.4g mm), RMS %.4g mm, guarded steps %lld\n",
      C::name(), std::is_same<S, float>::value ? "float" : "double", steady * 1e3,
      TypeParam::steady_rms_bound() * 1e3, static_cast<double>(s.rms_error_m) * 1e3,
      static_cast<long long>(s.guarded_steps));
  EXPECT_LT(steady, TypeParam::steady_rms_bound());
}

REGISTER_TYPED_TEST_SUITE_P(ControllerConformance,
                            SatisfiesTheContractAndTheDefaultConfigurationValidates,
                            HoverAtTheReferenceIsAFixedPoint,
                            OutputIsAlwaysFiniteAndFlagsNonFiniteInputs,
                            InvalidConfigurationGivesMotorsOff, ResetRestoresAFreshController,
                            VehicleStateStepEqualsEulerStateStep, TracksAShortCircleOnTheRigidBody);

}  // namespace quadctl_conformance

/// Instantiates the controller conformance suite for a case type (see the file comment).
#define QUADCTL_CONTROLLER_CONFORMANCE_CASE(Name, CaseType)                               \
  namespace quadctl_conformance {                                                         \
  namespace {                                                                             \
  INSTANTIATE_TYPED_TEST_SUITE_P(Name, ControllerConformance, ::testing::Types<CaseType>, \
                                 ::quadctl_conformance::CaseIndexName);                   \
  }                                                                                       \
  }                                                                                       \
  static_assert(true, "")

/// Instantiates the controller conformance suite for ControllerType built with its default
/// configuration; steady_rms_bound_m [m] bounds the steady RMS error of the circle720 flight.
#define QUADCTL_CONTROLLER_CONFORMANCE(Name, ControllerType, steady_rms_bound_m)        \
  namespace quadctl_conformance {                                                       \
  namespace {                                                                           \
  struct Name##ControllerCase : ::quadctl_conformance::ControllerCase<ControllerType> { \
    static double steady_rms_bound() { return steady_rms_bound_m; }                     \
  };                                                                                    \
  INSTANTIATE_TYPED_TEST_SUITE_P(Name, ControllerConformance,                           \
                                 ::testing::Types<Name##ControllerCase>,                \
                                 ::quadctl_conformance::CaseIndexName);                 \
  }                                                                                     \
  }                                                                                     \
  static_assert(true, "")
