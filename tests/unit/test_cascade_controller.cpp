// The composed cascade controller (control/cascade_controller.hpp):
// - closed loop on the paper model and on the rigid body: convergence to a hover setpoint
//   from 3 m offsets and 40° tilt, with yaw references of 0, ±60° and across ±180°;
// - guards at and beyond the domain edges, non-finite inputs and huge errors: every output
//   field finite, the right StatusFlag, rotor speeds within limits;
// - invalid configurations: validate() names the field, step() reports
//   kInvalidConfiguration with a zero output.

#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/control/cascade_controller.hpp>
#include <quadctl/model/rigid_body_model.hpp>
#include <quadctl/paper/paper_model.hpp>
#include <quadctl/paper/small_angle_law.hpp>
#include <quadctl/simulation/closed_loop.hpp>
#include <quadctl/trajectory/hover.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace {

using quadctl::ControllerConfig;
using quadctl::ControlOutput;
using quadctl::EulerState;
using quadctl::QuadrotorParameters;
using quadctl::Status;
using quadctl::StatusFlag;
using quadctl::TrajectorySample;
using quadctl::Vector3;
using quadctl::Vector4;

using quadctl_test::ScalarName;
using quadctl_test::Scalars;

template <class S>
S deg(S d) {
  return quadctl::deg_to_rad(d);
}

/// Every field of a ControlOutput is finite, and the rotor speeds lie within the limits.
template <class S>
::testing::AssertionResult sane(const ControlOutput<S>& o, const QuadrotorParameters<S>& p) {
  auto finite = [](const auto& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      if (!std::isfinite(m(i))) return false;
    }
    return true;
  };
  if (!finite(o.achieved_input)) return ::testing::AssertionFailure() << "input not finite";
  if (!finite(o.requested_input))
    return ::testing::AssertionFailure() << "requested_input not finite";
  if (!finite(o.rotor_speed)) return ::testing::AssertionFailure() << "rotor_speed not finite";
  if (!std::isfinite(o.omega_r)) return ::testing::AssertionFailure() << "omega_r not finite";
  if (!finite(o.reference_euler))
    return ::testing::AssertionFailure() << "reference_euler not finite";
  if (!finite(o.reference_euler_rate))
    return ::testing::AssertionFailure() << "reference_euler_rate not finite";
  if (!finite(o.reference_euler_accel))
    return ::testing::AssertionFailure() << "reference_euler_accel not finite";
  if (!finite(o.errors.packed())) return ::testing::AssertionFailure() << "errors not finite";
  if (!finite(o.commanded_accel))
    return ::testing::AssertionFailure() << "commanded_accel not finite";
  if (!std::isfinite(o.collective_accel))
    return ::testing::AssertionFailure() << "collective_accel not finite";
  for (int i = 0; i < 4; ++i) {
    if (!(o.rotor_speed(i) >= p.min_rotor_speed && o.rotor_speed(i) <= p.max_rotor_speed)) {
      return ::testing::AssertionFailure()
             << "rotor " << i + 1 << " speed " << o.rotor_speed(i) << " outside ["
             << p.min_rotor_speed << ", " << p.max_rotor_speed << "]";
    }
  }
  // The achieved input is what those speeds give (paper's input equations, "+" layout):
  // u1 = b ΣΩ², checked to rounding (relative 1e-4 covers float's ~10 eps on a 4-term sum).
  S sum_sq = S(0);
  for (int i = 0; i < 4; ++i) sum_sq += o.rotor_speed(i) * o.rotor_speed(i);
  const S u1 = p.thrust_factor * sum_sq;
  if (!(std::abs(o.achieved_input(0) - u1) <= S(1e-4) * u1))
    return ::testing::AssertionFailure()
           << "input(0) " << o.achieved_input(0) << " != b ΣΩ² " << u1;
  return ::testing::AssertionSuccess();
}

std::string flags(Status s) {
  std::string out;
  for (StatusFlag f : quadctl::kAllStatusFlags) {
    if (s.has(f)) out += std::string(quadctl::to_string(f)) + " ";
  }
  return out.empty() ? "ok" : out;
}

// ---------------------------------------------------------------------------------------
// Closed loop.
// ---------------------------------------------------------------------------------------

/// Result of a closed-loop hover run.
template <class S>
struct HoverRun {
  quadctl::SimulationStatus status;
  S final_position_error;
  S final_yaw_error;      // wrap(ψ − ψ_d)
  S final_tilt;           // max(|φ|, |θ|)
  S final_rate;           // |Θ̇|
  S max_yaw_excursion;    // max |ψ(t) − ψ(0)| (unwrapped plant yaw)
  S final_yaw_unwrapped;  // ψ(T) of the plant (not wrapped)
  bool outputs_sane = true;
};

/// Runs `Model` with `Controller` towards a hover setpoint at (1, 2, 5) from the start
/// position (4, −1, 2) (3 m offsets on every axis) and the given start attitude.
template <class S, class Model, class Controller>
HoverRun<S> hover_run(Controller& ctl, S start_roll, S start_pitch, S start_yaw, S ref_yaw,
                      S duration) {
  const QuadrotorParameters<S> p{};
  const Model model(p);
  quadctl::Hover<S> hover;
  hover.position = Vector3<S>(S(1), S(2), S(5));
  hover.yaw = ref_yaw;
  EulerState<S> x0;
  x0.position = hover.position + Vector3<S>(S(3), S(-3), S(-3));
  x0.euler = Vector3<S>(start_roll, start_pitch, start_yaw);
  typename Model::State state = Model::from_euler_state(x0);
  quadctl::SimulationConfig<S> sc;
  sc.duration = duration;
  sc.control_period = S(0.01);
  HoverRun<S> r{};
  r.max_yaw_excursion = S(0);
  auto observer = [&](const auto& sample) {
    if (!sane(*sample.control, p)) r.outputs_sane = false;
    r.max_yaw_excursion =
        std::max(r.max_yaw_excursion, std::abs(sample.state->euler.z() - start_yaw));
    return true;
  };
  r.status = quadctl::simulate(model, ctl, hover, state, sc, observer).status;
  const EulerState<S> xf = Model::to_euler_state(state);
  r.final_position_error = (xf.position - hover.position).norm();
  r.final_yaw_error = quadctl::wrap_angle(xf.euler.z() - ref_yaw);
  r.final_tilt = std::max(std::abs(xf.euler.x()), std::abs(xf.euler.y()));
  r.final_rate = xf.euler_rate.norm();
  r.final_yaw_unwrapped = xf.euler.z();
  return r;
}

template <class S>
void expect_converged(const HoverRun<S>& r) {
  EXPECT_EQ(r.status, quadctl::SimulationStatus::kCompleted) << quadctl::to_string(r.status);
  // 1 mm: the slowest closed-loop poles are at −2 ± i rad/s (k_p = 5, k_d = 4), so a 5 m
  // error decays below 1 mm within ~5 s; 15 s leaves ample margin (double reaches ~1e-11 m,
  // float ~1e-5 m, its resolution at |P| ≈ 5 m being 5e-7 m).
  EXPECT_LT(r.final_position_error, S(1e-3));
  EXPECT_LT(std::abs(r.final_yaw_error), S(1e-3));
  EXPECT_LT(r.final_tilt, S(1e-3));
  EXPECT_LT(r.final_rate, S(1e-3));
  EXPECT_TRUE(r.outputs_sane);
}

template <class S>
class CascadeClosedLoop : public ::testing::Test {};
TYPED_TEST_SUITE(CascadeClosedLoop, Scalars, ScalarName);

// Paper model, state-transformation cascade, default gains: 3 m offsets on each axis and
// 40° of roll and −40° of pitch at the start (a 54° thrust tilt), yaw references 0, ±60°.
TYPED_TEST(CascadeClosedLoop, PaperModelConvergesFromOffsetAndTilt) {
  using S = TypeParam;
  for (S ref_yaw : {S(0), deg(S(60)), deg(S(-60))}) {
    SCOPED_TRACE(::testing::Message() << "yaw reference " << ref_yaw);
    quadctl::StateTransformationController<S> ctl(QuadrotorParameters<S>{}, ControllerConfig<S>{});
    const HoverRun<S> r =
        hover_run<S, quadctl::PaperModel<S>>(ctl, deg(S(40)), deg(S(-40)), S(0), ref_yaw, S(15));
    expect_converged(r);
  }
}

// Yaw across ±180°: from 170° to a reference of −170° (and back) the error is wrap(340°) =
// −20°, so the vehicle must turn 20° the short way (through 180°), not 340°. The unwrapped
// plant yaw therefore ends at 190° (resp. −190°) and never strays far from the start.
TYPED_TEST(CascadeClosedLoop, YawWrapsAroundTheShortWay) {
  using S = TypeParam;
  struct Case {
    S start, ref, end_unwrapped;
  };
  const Case cases[] = {{deg(S(170)), deg(S(-170)), deg(S(190))},
                        {deg(S(-170)), deg(S(170)), deg(S(-190))}};
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << "start " << c.start << " ref " << c.ref);
    quadctl::StateTransformationController<S> ctl(QuadrotorParameters<S>{}, ControllerConfig<S>{});
    const HoverRun<S> r =
        hover_run<S, quadctl::PaperModel<S>>(ctl, deg(S(40)), S(0), c.start, c.ref, S(15));
    expect_converged(r);
    // Short way: 20° of travel (+ overshoot), never the 340° of the long way.
    EXPECT_LT(r.max_yaw_excursion, deg(S(45)));
    EXPECT_NEAR(r.final_yaw_unwrapped, c.end_unwrapped, S(1e-3));
  }
}

// The Newton-Euler rigid body with TorqueMapping::kRigidBody: the same convergence,
// including the wrap-around case.
TYPED_TEST(CascadeClosedLoop, RigidBodyWithRigidBodyTorqueMappingConverges) {
  using S = TypeParam;
  ControllerConfig<S> config;
  config.torque_mapping = quadctl::TorqueMapping::kRigidBody;
  struct Case {
    S start_yaw, ref_yaw;
  };
  for (const Case& c :
       {Case{S(0), deg(S(60))}, Case{S(0), deg(S(-60))}, Case{deg(S(170)), deg(S(-170))}}) {
    SCOPED_TRACE(::testing::Message() << "start yaw " << c.start_yaw << " ref " << c.ref_yaw);
    quadctl::StateTransformationController<S> ctl(QuadrotorParameters<S>{}, config);
    const HoverRun<S> r = hover_run<S, quadctl::RigidBodyModel<S>>(ctl, deg(S(40)), deg(S(-40)),
                                                                   c.start_yaw, c.ref_yaw, S(15));
    expect_converged(r);
    EXPECT_LT(r.max_yaw_excursion, deg(S(90)));
  }
}

// The SAA baseline also settles to the hover (at hover the SAA is exact), with the same
// guards; this checks that the baseline is a working controller, not a straw man.
TYPED_TEST(CascadeClosedLoop, SmallAngleBaselineAlsoConverges) {
  using S = TypeParam;
  quadctl::SmallAnglePdController<S> ctl(QuadrotorParameters<S>{}, ControllerConfig<S>{});
  const HoverRun<S> r =
      hover_run<S, quadctl::PaperModel<S>>(ctl, deg(S(40)), deg(S(-40)), S(0), deg(S(60)), S(15));
  expect_converged(r);
}

// ---------------------------------------------------------------------------------------
// Guards.
// ---------------------------------------------------------------------------------------

template <class S>
class CascadeGuards : public ::testing::Test {
 protected:
  QuadrotorParameters<S> p_{};
  ControllerConfig<S> c_{};

  template <class Law>
  ControlOutput<S> step_with(const EulerState<S>& x, const TrajectorySample<S>& r,
                             const ControllerConfig<S>& c) {
    quadctl::CascadeController<S, Law> ctl(p_, c);
    ControlOutput<S> out;
    const Status returned = ctl.step(x, r, out);
    EXPECT_EQ(returned, out.status);
    return out;
  }
  ControlOutput<S> st(const EulerState<S>& x, const TrajectorySample<S>& r) {
    return step_with<quadctl::StateTransformationLaw>(x, r, c_);
  }
  ControlOutput<S> saa(const EulerState<S>& x, const TrajectorySample<S>& r) {
    return step_with<quadctl::SmallAngleLaw>(x, r, c_);
  }
  /// Hover rotor speed √(m g/(4 b)) [rad/s], by hand.
  S hover_speed() const { return std::sqrt(p_.mass * p_.gravity / (S(4) * p_.thrust_factor)); }
  /// The documented fallback after an error: hover thrust, zero torques, hover speeds.
  void expect_fallback(const ControlOutput<S>& o) const {
    EXPECT_TRUE(o.status.is_error());
    EXPECT_NEAR(o.requested_input(0), p_.mass * p_.gravity, S(1e-5) * p_.mass * p_.gravity);
    EXPECT_EQ(o.requested_input.template tail<3>(), Vector3<S>::Zero());
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(o.rotor_speed(i), hover_speed(), S(1e-3));
    EXPECT_NEAR(o.achieved_input(0), p_.mass * p_.gravity, S(1e-4) * p_.mass * p_.gravity);
    EXPECT_NEAR(o.collective_accel, p_.gravity, S(1e-6) * p_.gravity);
    EXPECT_EQ(o.commanded_accel, Vector3<S>::Zero());
    EXPECT_TRUE(sane(o, p_));
  }
};
TYPED_TEST_SUITE(CascadeGuards, Scalars, ScalarName);

// Tilt near 90° in the state (Assumption 1's edge). At θ = 89° (or φ = 89.99°), cos φ cos θ
// < min_tilt_cosine (cos 75°): eq. (11) would ask for 57× hover thrust; the guard uses the
// bound instead, u1 = m ũ1/min_tilt_cosine = m g/0.2588 = 37.9 N, and caps that at the rotors'
// 4 b Ω_max² = 30 N (asking more would only take the room of the levelling torque). The SAA
// never compensates (u1 = m g). The state is still in the domain.
TYPED_TEST(CascadeGuards, TiltNearNinetyDegreesInState) {
  using S = TypeParam;
  const TrajectorySample<S> ref{};
  for (const Vector3<S>& euler :
       {Vector3<S>(S(0), deg(S(89)), S(0)), Vector3<S>(deg(S(89.99)), S(0), S(1)),
        Vector3<S>(deg(S(-60)), deg(S(61)), S(-2))}) {
    SCOPED_TRACE(::testing::Message() << "euler " << euler.transpose());
    EulerState<S> x;
    x.euler = euler;
    const ControlOutput<S> o = this->st(x, ref);
    EXPECT_TRUE(sane(o, this->p_));
    EXPECT_TRUE(o.status.has(StatusFlag::kTiltCompensationLimited)) << flags(o.status);
    EXPECT_FALSE(o.status.has(StatusFlag::kAttitudeOutOfDomain)) << flags(o.status);
    EXPECT_FALSE(o.status.is_error()) << flags(o.status);
    // The compensation is capped at the rotors' maximum thrust (never below m ũ1).
    const S compensated = this->p_.mass * o.collective_accel / this->c_.limits.min_tilt_cosine;
    const S expected_u1 =
        std::min(compensated, std::max(this->p_.mass * o.collective_accel, this->p_.max_thrust()));
    EXPECT_NEAR(o.requested_input(0), expected_u1, S(1e-5) * expected_u1);
    EXPECT_LE(o.achieved_input(0), S(4) * this->p_.thrust_factor * this->p_.max_rotor_speed *
                                       this->p_.max_rotor_speed * (S(1) + S(1e-5)));
    EXPECT_LE(o.requested_input(0), this->p_.max_thrust() * (S(1) + S(1e-6)));
    const ControlOutput<S> b = this->saa(x, ref);
    EXPECT_TRUE(sane(b, this->p_));
    EXPECT_FALSE(b.status.has(StatusFlag::kTiltCompensationLimited)) << flags(b.status);
    EXPECT_NEAR(b.requested_input(0), this->p_.mass * b.collective_accel,
                S(1e-5) * this->p_.mass * this->p_.gravity);
  }
}

// At and beyond |φ|, |θ| = π/2 the state is outside Assumption 1: kAttitudeOutOfDomain, and
// still finite output within the rotor limits (no division by cos θ anywhere).
TYPED_TEST(CascadeGuards, AttitudeAtAndBeyondNinetyDegrees) {
  using S = TypeParam;
  const S half_pi = quadctl::pi<S>() / S(2);
  const TrajectorySample<S> ref{};
  for (const Vector3<S>& euler :
       {Vector3<S>(S(0), half_pi, S(0)), Vector3<S>(-half_pi, S(0), S(0.5)),
        Vector3<S>(deg(S(-120)), deg(S(100)), S(3)), Vector3<S>(S(0), S(3.14159), S(0)),
        Vector3<S>(S(50), S(-40), S(1e4))}) {
    SCOPED_TRACE(::testing::Message() << "euler " << euler.transpose());
    EulerState<S> x;
    x.euler = euler;
    x.euler_rate = Vector3<S>(S(3), S(-2), S(1));
    for (const ControlOutput<S>& o : {this->st(x, ref), this->saa(x, ref)}) {
      EXPECT_TRUE(sane(o, this->p_));
      EXPECT_TRUE(o.status.has(StatusFlag::kAttitudeOutOfDomain)) << flags(o.status);
      EXPECT_FALSE(o.status.is_error()) << flags(o.status);
    }
    quadctl::ControllerConfig<S> rigid = this->c_;
    rigid.torque_mapping = quadctl::TorqueMapping::kRigidBody;
    const ControlOutput<S> o =
        this->template step_with<quadctl::StateTransformationLaw>(x, ref, rigid);
    EXPECT_TRUE(sane(o, this->p_));
    EXPECT_TRUE(o.status.has(StatusFlag::kAttitudeOutOfDomain)) << flags(o.status);
  }
}

// ũ1 ≤ 0 commands (T2 of eq. (18) not invertible): the floor raises ũ1 to
// min_collective_acceleration (1 m/s²) and says so.
//  (a) reference 100 m below: e1 = 100, a_z = −(1 + k1 k2) e1 = −500 → ũ1 = −490;
//  (b) no error but z̈_d = −50 m/s² (a dive faster than free fall) → ũ1 = g − 50 < 0;
//  (c) ũ1 exactly 0: z̈_d = −g.
// With a horizontal error as well, the tilt limit then acts on the floored ũ1:
// |a_h| ≤ ũ1 tan(max_reference_tilt).
TYPED_TEST(CascadeGuards, CollectiveFloorForNonPositiveCollective) {
  using S = TypeParam;
  std::vector<std::pair<EulerState<S>, TrajectorySample<S>>> cases;
  {
    EulerState<S> x;
    x.position = Vector3<S>(S(0), S(0), S(100));
    cases.push_back({x, TrajectorySample<S>{}});
  }
  {
    TrajectorySample<S> r;
    r.acceleration.z() = S(-50);
    cases.push_back({EulerState<S>{}, r});
  }
  {
    TrajectorySample<S> r;
    r.acceleration.z() = -this->p_.gravity;
    cases.push_back({EulerState<S>{}, r});
  }
  {
    EulerState<S> x;
    x.position = Vector3<S>(S(2), S(-1), S(100));
    x.velocity = Vector3<S>(S(0), S(0), S(10));
    cases.push_back({x, TrajectorySample<S>{}});
  }
  for (const auto& [x, r] : cases) {
    SCOPED_TRACE(::testing::Message() << "z " << x.position.z() << " z̈_d " << r.acceleration.z());
    for (const ControlOutput<S>& o : {this->st(x, r), this->saa(x, r)}) {
      EXPECT_TRUE(sane(o, this->p_));
      EXPECT_TRUE(o.status.has(StatusFlag::kCollectiveAccelerationFloor)) << flags(o.status);
      EXPECT_EQ(o.collective_accel, this->c_.limits.min_collective_acceleration);
      EXPECT_NEAR(o.commanded_accel.z(),
                  this->c_.limits.min_collective_acceleration - this->p_.gravity,
                  S(1e-5) * this->p_.gravity);
      EXPECT_GT(o.requested_input(0), S(0));  // thrust keeps pointing up
      EXPECT_FALSE(o.status.is_error()) << flags(o.status);
    }
    const ControlOutput<S> o = this->st(x, r);
    if (x.position.template head<2>().norm() > S(0)) {
      EXPECT_TRUE(o.status.has(StatusFlag::kReferenceTiltLimited)) << flags(o.status);
      const S limit = o.collective_accel * std::tan(this->c_.limits.max_reference_tilt);
      EXPECT_NEAR(o.commanded_accel.template head<2>().norm(), limit, S(1e-5) * limit);
    }
  }
}

// Reference far above (1 km): ũ1 = g + 5000, u1 far above the rotors' 30 N: kThrustSaturated,
// and the achieved u1 is exactly the maximum 4 b Ω_max² (all rotors at Ω_max).
TYPED_TEST(CascadeGuards, ThrustSaturationForReferenceFarAbove) {
  using S = TypeParam;
  TrajectorySample<S> r;
  r.position.z() = S(1000);
  for (const ControlOutput<S>& o : {this->st(EulerState<S>{}, r), this->saa(EulerState<S>{}, r)}) {
    EXPECT_TRUE(sane(o, this->p_));
    EXPECT_TRUE(o.status.has(StatusFlag::kThrustSaturated)) << flags(o.status);
    EXPECT_FALSE(o.status.has(StatusFlag::kCollectiveAccelerationFloor));
    EXPECT_NEAR(o.collective_accel, this->p_.gravity + S(5000), S(1e-3));
    EXPECT_NEAR(o.achieved_input(0), this->p_.max_thrust(), S(1e-5) * this->p_.max_thrust());
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(o.rotor_speed(i), this->p_.max_rotor_speed, S(1e-3));
  }
}

// Reference 100 m away horizontally: a = 500 m/s² asks for an 89° tilt; the reference tilt is
// limited to 60°: |φ_d|, |θ_d| ≤ 60°; the horizontal command is scaled to ũ1 tan 60° (ST) or
// g · (60° in rad) (SAA).
TYPED_TEST(CascadeGuards, ReferenceTiltLimitAndTorqueSaturation) {
  using S = TypeParam;
  const S max_tilt = this->c_.limits.max_reference_tilt;
  for (const Vector3<S>& offset : {Vector3<S>(S(100), S(0), S(0)), Vector3<S>(S(-70), S(70), S(0)),
                                   Vector3<S>(S(0), S(-1e6), S(0))}) {
    SCOPED_TRACE(::testing::Message() << "offset " << offset.transpose());
    TrajectorySample<S> r;
    r.position = offset;
    const ControlOutput<S> o = this->st(EulerState<S>{}, r);
    EXPECT_TRUE(sane(o, this->p_));
    EXPECT_TRUE(o.status.has(StatusFlag::kReferenceTiltLimited)) << flags(o.status);
    const S slack = S(1e-5);
    EXPECT_LE(std::abs(o.reference_euler.x()), max_tilt + slack);
    EXPECT_LE(std::abs(o.reference_euler.y()), max_tilt + slack);
    // Thrust vector tilt exactly at the limit: cos(tilt) = cos φ_d cos θ_d.
    EXPECT_NEAR(std::cos(o.reference_euler.x()) * std::cos(o.reference_euler.y()),
                std::cos(max_tilt), S(1e-5));
    const S limit = o.collective_accel * std::tan(max_tilt);
    EXPECT_NEAR(o.commanded_accel.template head<2>().norm(), limit, S(1e-5) * limit);
    // The limited command points at the reference.
    EXPECT_GT(o.commanded_accel.template head<2>().dot(offset.template head<2>()), S(0));
    // Limited: no feed-forward of the reference-angle derivatives (documented).
    EXPECT_EQ(o.reference_euler_rate.template head<2>(), quadctl::Vector2<S>::Zero());

    const ControlOutput<S> b = this->saa(EulerState<S>{}, r);
    EXPECT_TRUE(sane(b, this->p_));
    EXPECT_TRUE(b.status.has(StatusFlag::kReferenceTiltLimited)) << flags(b.status);
    const S saa_limit = this->p_.gravity * max_tilt;
    EXPECT_NEAR(b.commanded_accel.template head<2>().norm(), saa_limit, S(1e-5) * saa_limit);
    EXPECT_LE(std::abs(b.reference_euler.x()), max_tilt + slack);
    EXPECT_LE(std::abs(b.reference_euler.y()), max_tilt + slack);
  }
}

// Roll/pitch torque saturation: at rest and level, hover reference, but Θ̇ = (30, −40, 0)
// rad/s. Then e7 = e9 = 0, e8 = φ̇, e10 = θ̇ and Θ̈_des = −(k7 + k8) Θ̇ = (−720, 960) rad/s²
// (f1 = f2 = 0: ψ̇ = 0 and Ωr = 0 on a fresh controller), so (u2, u3) = Ixx (−720, 960) =
// (−1.656, 2.208) N m, i.e. |u3|/(2 l b) = 1.6e5 rad²/s² > (Ω_max² − Ω_min²)/2 = 1.24e5:
// kRollPitchTorqueSaturated, scaled by 1.24e5/1.6e5 with the direction kept; roll/pitch has
// priority, so the thrust rises from hover to leave room for it (kThrustSaturated).
TYPED_TEST(CascadeGuards, RollPitchTorqueSaturationKeepsDirection) {
  using S = TypeParam;
  EulerState<S> x;
  x.euler_rate = Vector3<S>(S(30), S(-40), S(0));
  const ControlOutput<S> o = this->st(x, TrajectorySample<S>{});
  EXPECT_TRUE(sane(o, this->p_));
  EXPECT_TRUE(o.status.has(StatusFlag::kRollPitchTorqueSaturated)) << flags(o.status);
  EXPECT_TRUE(o.status.has(StatusFlag::kThrustSaturated)) << flags(o.status);
  EXPECT_NEAR(o.requested_input(1), this->p_.inertia_xx * S(-720), S(1e-4));
  EXPECT_NEAR(o.requested_input(2), this->p_.inertia_yy * S(960), S(1e-4));
  // Direction kept: (u2, u3) achieved ∥ requested (2-D cross product ≈ 0), smaller, same sign.
  const S cross =
      o.achieved_input(1) * o.requested_input(2) - o.achieved_input(2) * o.requested_input(1);
  EXPECT_NEAR(cross, S(0), S(1e-4) * o.requested_input.template segment<2>(1).squaredNorm());
  EXPECT_LT(o.achieved_input.template segment<2>(1).norm(),
            o.requested_input.template segment<2>(1).norm());
  EXPECT_GT(o.achieved_input.template segment<2>(1).dot(o.requested_input.template segment<2>(1)),
            S(0));
  // The pitch torque gets the whole span l b (Ω_max² − Ω_min²).
  const S span = this->p_.arm_length * this->p_.thrust_factor *
                 (this->p_.max_rotor_speed * this->p_.max_rotor_speed -
                  this->p_.min_rotor_speed * this->p_.min_rotor_speed);
  EXPECT_NEAR(o.achieved_input(2), span, S(1e-4) * span);
  EXPECT_GT(o.achieved_input(0), this->p_.mass * this->p_.gravity);
}

// Yaw error of 3 rad: ψ̈_des = −k12 e12 − k11 ė11 − e11 = (1 + k11 k12) · 3 = 111 rad/s²,
// u4 = Izz · 111 = 0.565 N m, i.e. u4/(4d) = 1.9e5 rad²/s² of squared-speed split, beyond the
// 7.9e4 left at hover: kYawTorqueSaturated, with thrust and roll/pitch kept.
TYPED_TEST(CascadeGuards, YawTorqueSaturation) {
  using S = TypeParam;
  TrajectorySample<S> r;
  r.yaw = S(3);
  const ControlOutput<S> o = this->st(EulerState<S>{}, r);
  EXPECT_TRUE(sane(o, this->p_));
  EXPECT_TRUE(o.status.has(StatusFlag::kYawTorqueSaturated)) << flags(o.status);
  EXPECT_FALSE(o.status.has(StatusFlag::kThrustSaturated)) << flags(o.status);
  EXPECT_NEAR(o.requested_input(3), this->p_.inertia_zz * S(111), S(1e-5));
  EXPECT_LT(std::abs(o.achieved_input(3)), std::abs(o.requested_input(3)));
  EXPECT_GT(o.achieved_input(3), S(0));  // clamped, same sign
  EXPECT_NEAR(o.achieved_input(0), this->p_.mass * this->p_.gravity, S(1e-4));
}

// NaN, +Inf and −Inf in each of the 12 state coefficients and each of the 18 reference
// coefficients: the error flag for the right input, and the documented fallback.
TYPED_TEST(CascadeGuards, NonFiniteStateAndReferenceGiveFallback) {
  using S = TypeParam;
  const S bad_values[] = {std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::infinity(),
                          -std::numeric_limits<S>::infinity()};
  for (S bad : bad_values) {
    for (int i = 0; i < 12; ++i) {
      SCOPED_TRACE(::testing::Message() << "state coefficient " << i << " = " << bad);
      EulerState<S> x;
      x.position = Vector3<S>(S(0.5), S(-0.5), S(1));
      Vector3<S>* parts[] = {&x.position, &x.velocity, &x.euler, &x.euler_rate};
      (*parts[i / 3])(i % 3) = bad;
      for (const ControlOutput<S>& o :
           {this->st(x, TrajectorySample<S>{}), this->saa(x, TrajectorySample<S>{})}) {
        EXPECT_TRUE(o.status.has(StatusFlag::kNonFiniteState)) << flags(o.status);
        EXPECT_FALSE(o.status.has(StatusFlag::kNonFiniteReference)) << flags(o.status);
        this->expect_fallback(o);
      }
    }
    for (int i = 0; i < 18; ++i) {
      SCOPED_TRACE(::testing::Message() << "reference coefficient " << i << " = " << bad);
      TrajectorySample<S> r;
      r.position = Vector3<S>(S(1), S(2), S(3));
      Vector3<S>* parts[] = {&r.position, &r.velocity, &r.acceleration, &r.jerk, &r.snap};
      if (i < 15) {
        (*parts[i / 3])(i % 3) = bad;
      } else if (i == 15) {
        r.yaw = bad;
      } else if (i == 16) {
        r.yaw_rate = bad;
      } else {
        r.yaw_acceleration = bad;
      }
      for (const ControlOutput<S>& o :
           {this->st(EulerState<S>{}, r), this->saa(EulerState<S>{}, r)}) {
        EXPECT_TRUE(o.status.has(StatusFlag::kNonFiniteReference)) << flags(o.status);
        EXPECT_FALSE(o.status.has(StatusFlag::kNonFiniteState)) << flags(o.status);
        this->expect_fallback(o);
      }
    }
  }
  // Both non-finite: both error flags and the fallback.
  EulerState<S> x;
  x.velocity.y() = std::numeric_limits<S>::quiet_NaN();
  TrajectorySample<S> r;
  r.jerk.x() = std::numeric_limits<S>::infinity();
  const ControlOutput<S> o = this->st(x, r);
  EXPECT_TRUE(o.status.has(StatusFlag::kNonFiniteState)) << flags(o.status);
  EXPECT_TRUE(o.status.has(StatusFlag::kNonFiniteReference)) << flags(o.status);
  this->expect_fallback(o);
}

// After an error step the controller recovers on the next valid input (for every
// ReferenceDerivatives option, the command filter included): the error leaves no state.
TYPED_TEST(CascadeGuards, RecoversAfterNonFiniteAndOverflowingInputs) {
  using S = TypeParam;
  const S overflow = std::numeric_limits<S>::max() / S(4);  // finite, but 5 × it overflows
  for (auto option :
       {quadctl::ReferenceDerivatives::kAnalytic, quadctl::ReferenceDerivatives::kCommandFilter,
        quadctl::ReferenceDerivatives::kNone}) {
    SCOPED_TRACE(::testing::Message() << "derivatives option " << static_cast<int>(option));
    ControllerConfig<S> c = this->c_;
    c.derivatives = option;
    quadctl::StateTransformationController<S> ctl(this->p_, c);
    quadctl::StateTransformationController<S> fresh(this->p_, c);
    EulerState<S> good;
    good.position = Vector3<S>(S(0.3), S(-0.2), S(0.1));
    TrajectorySample<S> ref;
    ControlOutput<S> o, expected;
    // A valid step first (the command filter is then running), then two bad ones.
    ctl.step(good, ref, o);
    EXPECT_TRUE(o.status.ok()) << flags(o.status);
    EulerState<S> nan_state = good;
    nan_state.euler.y() = std::numeric_limits<S>::quiet_NaN();
    ctl.step(nan_state, ref, o);
    EXPECT_TRUE(o.status.has(StatusFlag::kNonFiniteState));
    EulerState<S> huge = good;
    huge.position.x() = overflow;  // finite state, overflowing intermediate (5 k_p e)
    ctl.step(huge, ref, o);
    EXPECT_TRUE(sane(o, this->p_)) << flags(o.status);
    // Next valid step: the same as a fresh controller's first step (the state has zero
    // Euler rates, so the Ωr remembered from the first step does not enter f1, f2).
    ctl.step(good, ref, o);
    fresh.step(good, ref, expected);
    EXPECT_TRUE(o.status.ok()) << flags(o.status);
    EXPECT_TRUE(sane(o, this->p_));
    EXPECT_EQ(o.requested_input, expected.requested_input);
    EXPECT_EQ(o.reference_euler, expected.reference_euler);
  }
}

// Huge but finite errors (1e6 m and 1e30 in position, velocity, rates, reference
// derivatives): finite output within the rotor limits and the relevant guards. In float,
// products such as 1e30 · 1e30 (gyroscopic terms of 1e30 rad/s rates) overflow; the only
// error flag allowed then is kNonFiniteCommand, with the fallback output.
TYPED_TEST(CascadeGuards, HugeErrorsGiveFiniteBoundedOutput) {
  using S = TypeParam;
  for (S big : {S(1e6), S(-1e6), S(1e30), S(-1e30)}) {
    for (int i = 0; i < 27; ++i) {
      SCOPED_TRACE(::testing::Message() << "coefficient " << i << " = " << big);
      EulerState<S> x;
      TrajectorySample<S> r;
      Vector3<S>* parts[] = {&x.position,     &x.velocity, &x.euler_rate, &r.position, &r.velocity,
                             &r.acceleration, &r.jerk,     &r.snap,       &x.euler};
      (*parts[i / 3])(i % 3) = big;
      for (const ControlOutput<S>& o : {this->st(x, r), this->saa(x, r)}) {
        EXPECT_TRUE(sane(o, this->p_)) << flags(o.status);
        if (o.status.is_error()) {
          EXPECT_EQ(o.status.bits() & Status::kErrorMask,
                    static_cast<std::uint32_t>(StatusFlag::kNonFiniteCommand))
              << flags(o.status);
          this->expect_fallback(o);
        } else if (i < 18) {
          // A position, velocity, rate or acceleration error this size must trip a guard
          // (tilt limit, collective floor, thrust or torque saturation). Jerk, snap and yaw
          // (wrapped) need not.
          EXPECT_TRUE(o.status.guard_acted()) << flags(o.status);
        }
      }
    }
  }
  // The 1e30-m position error specifically: tilt limit and collective floor both act.
  EulerState<S> x;
  x.position = Vector3<S>(S(1e30), S(1e30), S(1e30));
  const ControlOutput<S> o = this->st(x, TrajectorySample<S>{});
  EXPECT_TRUE(sane(o, this->p_));
  EXPECT_TRUE(o.status.has(StatusFlag::kReferenceTiltLimited)) << flags(o.status);
  EXPECT_TRUE(o.status.has(StatusFlag::kCollectiveAccelerationFloor)) << flags(o.status);
  EXPECT_FALSE(o.status.is_error()) << flags(o.status);
}

// ---------------------------------------------------------------------------------------
// Invalid configuration.
// ---------------------------------------------------------------------------------------

template <class S>
class CascadeConfiguration : public ::testing::Test {};
TYPED_TEST_SUITE(CascadeConfiguration, Scalars, ScalarName);

template <class S>
void expect_rejected(const ControllerConfig<S>& c, const std::string& field) {
  const quadctl::Validation v = quadctl::validate(c);
  EXPECT_FALSE(v.ok) << field;
  EXPECT_EQ(std::string(v.field), field);
  EXPECT_NE(std::string(v.problem), "");
  for (int law = 0; law < 2; ++law) {
    ControlOutput<S> o;
    o.requested_input.setConstant(S(7));  // must be overwritten
    Status s;
    std::string controller_field;
    if (law == 0) {
      quadctl::StateTransformationController<S> ctl(QuadrotorParameters<S>{}, c);
      controller_field = ctl.validation().field;
      s = ctl.step(EulerState<S>{}, TrajectorySample<S>{}, o);
    } else {
      quadctl::SmallAnglePdController<S> ctl(QuadrotorParameters<S>{}, c);
      controller_field = ctl.validation().field;
      s = ctl.step(EulerState<S>{}, TrajectorySample<S>{}, o);
    }
    EXPECT_EQ(controller_field, field);
    EXPECT_TRUE(s.has(StatusFlag::kInvalidConfiguration)) << field;
    EXPECT_TRUE(o.status.has(StatusFlag::kInvalidConfiguration)) << field;
    EXPECT_TRUE(s.is_error());
    // Documented: zero rotor speeds (and nothing else computed).
    EXPECT_EQ(o.rotor_speed, Vector4<S>::Zero()) << field;
    EXPECT_EQ(o.requested_input, Vector4<S>::Zero()) << field;
    EXPECT_EQ(o.achieved_input, Vector4<S>::Zero()) << field;
    EXPECT_EQ(o.omega_r, S(0));
    EXPECT_TRUE(o.errors.packed().isZero(S(0)));
    EXPECT_TRUE(std::isfinite(o.collective_accel));
  }
}

TYPED_TEST(CascadeConfiguration, DefaultsAreValid) {
  using S = TypeParam;
  EXPECT_TRUE(quadctl::validate(ControllerConfig<S>{}).ok);
  quadctl::StateTransformationController<S> ctl(QuadrotorParameters<S>{}, ControllerConfig<S>{});
  EXPECT_TRUE(ctl.validation().ok);
  ControlOutput<S> o;
  EXPECT_TRUE(ctl.step(EulerState<S>{}, TrajectorySample<S>{}, o).ok());
}

TYPED_TEST(CascadeConfiguration, EachBadGainIsNamed) {
  using S = TypeParam;
  using G = quadctl::BacksteppingGains<S>;
  const std::pair<const char*, S G::*> gains[] = {
      {"gains.k1", &G::k1},   {"gains.k2", &G::k2},  {"gains.k3", &G::k3}, {"gains.k4", &G::k4},
      {"gains.k7", &G::k7},   {"gains.k8", &G::k8},  {"gains.k9", &G::k9}, {"gains.k10", &G::k10},
      {"gains.k11", &G::k11}, {"gains.k12", &G::k12}};
  const S bad[] = {S(0), S(-1), std::numeric_limits<S>::quiet_NaN(),
                   std::numeric_limits<S>::infinity(), -std::numeric_limits<S>::infinity()};
  for (const auto& [name, member] : gains) {
    for (S value : bad) {
      SCOPED_TRACE(::testing::Message() << name << " = " << value);
      ControllerConfig<S> c;
      c.gains.*member = value;
      expect_rejected(c, name);
    }
  }
  for (S value : bad) {
    ControllerConfig<S> c;
    c.pd.kp = value;
    expect_rejected(c, "pd.kp");
    c = ControllerConfig<S>{};
    c.pd.kd = value;
    expect_rejected(c, "pd.kd");
  }
}

TYPED_TEST(CascadeConfiguration, EachBadLimitOrOptionIsNamed) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  const S half_pi = quadctl::pi<S>() / S(2);
  for (S v : {S(0), S(-0.1), half_pi, S(2), nan, inf}) {
    ControllerConfig<S> c;
    c.limits.max_reference_tilt = v;
    expect_rejected(c, "limits.max_reference_tilt");
  }
  for (S v : {S(0), S(-1), nan, inf}) {
    ControllerConfig<S> c;
    c.limits.min_collective_acceleration = v;
    expect_rejected(c, "limits.min_collective_acceleration");
  }
  for (S v : {S(0), S(-0.5), S(1), S(1.5), nan, inf}) {
    ControllerConfig<S> c;
    c.limits.min_tilt_cosine = v;
    expect_rejected(c, "limits.min_tilt_cosine");
  }
  {
    ControllerConfig<S> c;
    c.derivatives = static_cast<quadctl::ReferenceDerivatives>(42);
    expect_rejected(c, "derivatives");
  }
  {
    ControllerConfig<S> c;
    c.torque_mapping = static_cast<quadctl::TorqueMapping>(-3);
    expect_rejected(c, "torque_mapping");
  }
  for (S v : {S(0), S(-40), nan, inf}) {
    ControllerConfig<S> c;
    c.filter_natural_frequency = v;
    expect_rejected(c, "filter_natural_frequency");
    c = ControllerConfig<S>{};
    c.control_period = v;
    expect_rejected(c, "control_period");
  }
  // Values just inside the limits are accepted.
  ControllerConfig<S> c;
  c.limits.max_reference_tilt = deg(S(89));
  c.limits.min_tilt_cosine = S(0.999);
  c.limits.min_collective_acceleration = S(1e-3);
  EXPECT_TRUE(quadctl::validate(c).ok) << quadctl::validate(c).field;
}

// Invalid vehicle parameters are reported the same way (parameters are checked first).
TYPED_TEST(CascadeConfiguration, BadParametersAreNamed) {
  using S = TypeParam;
  QuadrotorParameters<S> p;
  p.mass = S(0);
  quadctl::StateTransformationController<S> ctl(p, ControllerConfig<S>{});
  EXPECT_FALSE(ctl.validation().ok);
  EXPECT_EQ(std::string(ctl.validation().field), "mass");
  ControlOutput<S> o;
  EXPECT_TRUE(
      ctl.step(EulerState<S>{}, TrajectorySample<S>{}, o).has(StatusFlag::kInvalidConfiguration));
  EXPECT_EQ(o.rotor_speed, Vector4<S>::Zero());
  QuadrotorParameters<S> q;
  q.max_rotor_speed = q.min_rotor_speed;  // bad limits
  ControllerConfig<S> bad_config;
  bad_config.gains.k3 = S(-1);
  quadctl::SmallAnglePdController<S> ctl2(q, bad_config);
  EXPECT_EQ(std::string(ctl2.validation().field), "max_rotor_speed");
  EXPECT_TRUE(
      ctl2.step(EulerState<S>{}, TrajectorySample<S>{}, o).has(StatusFlag::kInvalidConfiguration));
}

}  // namespace
