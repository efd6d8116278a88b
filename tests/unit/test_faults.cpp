// Fault injection (simulation/faults.hpp) through simulate(): every figure is checked against an
// independent computation (a hand value, a closed-form solution or a transcription of the
// loop), never against the code's own output:
// - the default FaultConfig and the plain simulate() give bit for bit the loop as it was
//   before faults existed (transcribed here);
// - constant world force, body torque, "1 − cos" gust, linear drag: closed-form velocities;
// - motor lag: Ωc + (Ω0 − Ωc)/e at t = τ, up and down; the stage-time evaluation against the
//   analytic thrust integral of one period;
// - latency: the rotors get the command of period k − N exactly;
// - sensor noise: reference vectors of the generators, the logarithm against std::log, same
//   seed same run, sample moments of 20,000 draws, bias;
// - wind on the SAA PD controller: steady offset F/(m k_p); mass mismatch: altitude sag
//   g F/(1 + k1 k2);
// - validation names each bad field; simulate() then returns kInvalidFaults and runs nothing.
#include "unit/test_support.hpp"

#include <gtest/gtest.h>

#include <quadctl/control/cascade_controller.hpp>
#include <quadctl/geometry/vehicle_state.hpp>
#include <quadctl/integration/rk4.hpp>
#include <quadctl/model/rigid_body_model.hpp>
#include <quadctl/paper/paper_model.hpp>
#include <quadctl/paper/small_angle_law.hpp>
#include <quadctl/simulation/closed_loop.hpp>
#include <quadctl/simulation/faults.hpp>
#include <quadctl/trajectory/ascending_circle.hpp>
#include <quadctl/trajectory/hover.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <type_traits>
#include <vector>

namespace {

using quadctl::ControlOutput;
using quadctl::EulerState;
using quadctl::FaultConfig;
using quadctl::QuadrotorParameters;
using quadctl::SimulationConfig;
using quadctl::SimulationStatus;
using quadctl::Status;
using quadctl::TrajectorySample;
using quadctl::Validation;
using quadctl::Vector3;
using quadctl::Vector4;

using quadctl_test::eps;
using quadctl_test::ScalarName;
using quadctl_test::Scalars;

/// A controller that ignores the state and commands base + (k mod modulus)·ramp at its k-th call
/// (k from 0): exact hover, steps and ramps of rotor speed.
template <class S>
class ScriptedController {
 public:
  explicit ScriptedController(const Vector4<S>& base, const Vector4<S>& ramp = Vector4<S>::Zero(),
                              std::int64_t modulus = 1)
      : base_(base), ramp_(ramp), modulus_(modulus) {}

  Status step(const EulerState<S>& /*x*/, const TrajectorySample<S>& /*ref*/,
              ControlOutput<S>& out) noexcept {
    out = ControlOutput<S>{};
    out.rotor_speed = base_ + static_cast<S>(calls_ % modulus_) * ramp_;
    ++calls_;
    return out.status;
  }
  Status step(const quadctl::VehicleState<S>& /*x*/, const TrajectorySample<S>& ref,
              ControlOutput<S>& out) noexcept {
    return step(EulerState<S>{}, ref, out);
  }
  void reset() noexcept { calls_ = 0; }
  S control_period() const noexcept { return S(0.01); }
  Validation validation() const noexcept { return Validation::pass(); }
  static const char* name() noexcept { return "scripted"; }
  std::int64_t calls() const noexcept { return calls_; }

 private:
  Vector4<S> base_;
  Vector4<S> ramp_;
  std::int64_t modulus_;
  std::int64_t calls_ = 0;
};

static_assert(quadctl::is_controller<ScriptedController<double>, double>::value,
              "the test controller must fulfil the Controller contract");

/// What the observer saw in one period.
template <class S>
struct Record {
  S time;                  // t_{k+1}
  EulerState<S> truth;     // true state at t_{k+1}
  EulerState<S> measured;  // what the controller saw at t_k
  Vector4<S> control;      // the controller's rotor speeds at t_k
  Vector4<S> command;      // rotor speeds commanded to the motors over the period
  Vector4<S> speed;        // actual rotor speeds at t_{k+1}
};

template <class S, class Plant, class Controller, class Trajectory>
std::vector<Record<S>> fly(const Plant& plant, Controller& controller, const Trajectory& traj,
                           typename Plant::State& state, const SimulationConfig<S>& timing,
                           const FaultConfig<S>& faults) {
  std::vector<Record<S>> out;
  const auto result =
      quadctl::simulate(plant, controller, traj, state, timing, faults, [&](const auto& s) {
        out.push_back(Record<S>{s.time, *s.state, *s.measured_state, s.control->rotor_speed,
                                *s.rotor_command, *s.rotor_speed});
        return true;
      });
  EXPECT_EQ(result.status, SimulationStatus::kCompleted) << quadctl::to_string(result.status);
  EXPECT_EQ(result.periods_run, timing.periods());
  return out;
}

template <class S>
SimulationConfig<S> timing_for(S duration) {
  SimulationConfig<S> t;
  t.duration = duration;
  t.control_period = S(0.01);
  return t;
}

/// The vehicle at rest at (0, 0, 1) with yaw ψ (level).
template <class Plant, class S>
typename Plant::State at_rest(S yaw = S(0)) {
  EulerState<S> x;
  x.position = Vector3<S>(S(0), S(0), S(1));
  x.euler.z() = yaw;
  return Plant::from_euler_state(x);
}

template <class S>
Vector4<S> hover_speeds(const QuadrotorParameters<S>& p) {
  return Vector4<S>::Constant(p.hover_rotor_speed());
}

template <class Derived>
bool same_bits(const Eigen::MatrixBase<Derived>& a, const Eigen::MatrixBase<Derived>& b) {
  using Scalar = typename Derived::Scalar;
  const auto& da = a.derived();
  const auto& db = b.derived();
  return std::memcmp(da.data(), db.data(), sizeof(Scalar) * static_cast<std::size_t>(da.size())) ==
         0;
}

template <class S>
bool same_bits(const EulerState<S>& a, const EulerState<S>& b) {
  return same_bits(a.position, b.position) && same_bits(a.velocity, b.velocity) &&
         same_bits(a.euler, b.euler) && same_bits(a.euler_rate, b.euler_rate);
}

template <class S>
bool same_bits(const quadctl::RigidBodyState<S>& a, const quadctl::RigidBodyState<S>& b) {
  return same_bits(a.position, b.position) && same_bits(a.euler, b.euler) &&
         same_bits(a.body_velocity, b.body_velocity) && same_bits(a.body_rate, b.body_rate);
}

/// Runs `check` for both plants.
template <class S, class Check>
void for_both_plants(Check&& check) {
  {
    SCOPED_TRACE("rigid body");
    check(quadctl::RigidBodyModel<S>(QuadrotorParameters<S>{}));
  }
  {
    SCOPED_TRACE("paper model");
    check(quadctl::PaperModel<S>(QuadrotorParameters<S>{}));
  }
}

template <class S>
class Faults : public ::testing::Test {};
TYPED_TEST_SUITE(Faults, Scalars, ScalarName);

// ---------------------------------------------------------------------------------------------
// No fault: bit for bit the loop as it was.
// ---------------------------------------------------------------------------------------------

// The loop of simulate() before faults existed, transcribed: the controller on the true state
// at t_k, rotor speeds held over the period, RK4 on derivative(s, rotor map of those speeds).
template <class S, class Plant, class Controller, class Trajectory>
std::vector<typename Plant::State> reference_loop(const Plant& plant, Controller& controller,
                                                  const Trajectory& traj,
                                                  typename Plant::State state,
                                                  const SimulationConfig<S>& config,
                                                  std::vector<Vector4<S>>& commands) {
  using State = typename Plant::State;
  std::vector<State> out;
  ControlOutput<S> control;
  const S dt = config.control_period;
  for (std::int64_t k = 0; k < config.periods(); ++k) {
    const S t = static_cast<S>(k) * dt;
    controller.step(Plant::to_euler_state(state), traj.sample(t), control);
    const quadctl::PlantInput<S> input =
        quadctl::rotor_speeds_to_input(plant.parameters(), control.rotor_speed);
    const auto f = [&](S /*tau*/, const State& s) noexcept { return plant.derivative(s, input); };
    state = quadctl::rk4_integrate(f, t, state, dt, config.substeps);
    out.push_back(state);
    commands.push_back(control.rotor_speed);
  }
  return out;
}

TYPED_TEST(Faults, DefaultConfigIsBitIdenticalToThePlainLoopOnACircle) {
  using S = TypeParam;
  using Plant = quadctl::RigidBodyModel<S>;
  const QuadrotorParameters<S> params;
  const Plant plant(params);
  const auto circle = quadctl::AscendingCircle<S>::from_degrees(S(2160), S(20), S(1), S(0.1), S(0));
  EulerState<S> start;
  start.position = Vector3<S>(S(0), S(1), S(0));
  for (int substeps : {1, 3}) {
    SCOPED_TRACE(::testing::Message() << substeps << " RK4 sub-steps");
    SimulationConfig<S> timing;  // 20 s, dt = 0.01 s: 2000 periods
    timing.substeps = substeps;
    quadctl::ControllerConfig<S> cc;
    cc.torque_mapping = quadctl::TorqueMapping::kRigidBody;

    quadctl::StateTransformationController<S> c0(params, cc);
    std::vector<Vector4<S>> ref_commands;
    const auto expected =
        reference_loop(plant, c0, circle, Plant::from_euler_state(start), timing, ref_commands);

    quadctl::StateTransformationController<S> c1(params, cc);
    auto s1 = Plant::from_euler_state(start);
    std::vector<typename Plant::State> plain;
    const auto r1 = quadctl::simulate(plant, c1, circle, s1, timing, [&](const auto& s) {
      plain.push_back(*s.plant_state);
      return true;
    });

    quadctl::StateTransformationController<S> c2(params, cc);
    auto s2 = Plant::from_euler_state(start);
    std::vector<typename Plant::State> faulty;
    EulerState<S> previous = Plant::to_euler_state(s2);  // true state at t_k
    bool measured_is_truth = true;
    bool commands_are_outputs = true;
    std::size_t k = 0;
    const auto r2 =
        quadctl::simulate(plant, c2, circle, s2, timing, FaultConfig<S>{}, [&](const auto& s) {
          faulty.push_back(*s.plant_state);
          measured_is_truth = measured_is_truth && same_bits(*s.measured_state, previous);
          commands_are_outputs = commands_are_outputs && k < ref_commands.size() &&
                                 same_bits(*s.rotor_command, ref_commands[k]) &&
                                 same_bits(*s.rotor_speed, ref_commands[k]) &&
                                 same_bits(s.control->rotor_speed, ref_commands[k]);
          previous = *s.state;
          ++k;
          return true;
        });
    EXPECT_EQ(r1.status, SimulationStatus::kCompleted);
    EXPECT_EQ(r2.status, SimulationStatus::kCompleted);
    ASSERT_EQ(expected.size(), std::size_t{2000});
    ASSERT_EQ(plain.size(), expected.size());
    ASSERT_EQ(faulty.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      ASSERT_TRUE(same_bits(plain[i], expected[i])) << "plain simulate() differs at period " << i;
      ASSERT_TRUE(same_bits(faulty[i], expected[i])) << "default faults differ at period " << i;
    }
    EXPECT_TRUE(same_bits(s1, expected.back()));
    EXPECT_TRUE(same_bits(s2, expected.back()));
    EXPECT_TRUE(measured_is_truth);
    EXPECT_TRUE(commands_are_outputs);
  }
}

// ---------------------------------------------------------------------------------------------
// External force and torque.
// ---------------------------------------------------------------------------------------------

// Tolerance of a velocity reached from rest with the rotors at exact hover: b·4Ω_h² equals m g
// to a few rounding errors (Ω_h = √(m g / 4b) is rounded, then squared and summed), so gravity
// is left uncancelled by ≤ 8 eps g, integrated over `t`; each of the `n` RK4 steps rounds the
// velocity by a few ulp of it (the rigid body also rotates it to the body frame and back).
template <class S>
S hover_tolerance(S t, std::int64_t n, S speed) {
  return eps<S>() * (S(8) * S(9.806) * t + S(8) * static_cast<S>(n) * speed + S(1e-30));
}

TYPED_TEST(Faults, ConstantWorldForceGivesFOverMTimesDtAfterOnePeriod) {
  using S = TypeParam;
  for_both_plants<S>([](const auto& plant) {
    using Plant = std::decay_t<decltype(plant)>;
    const Vector3<S> force(S(0.3), S(-0.2), S(0.5));  // [N], world
    FaultConfig<S> faults;
    faults.disturbance.wind_force = force;
    // Yawed by 30°: the force is in the world frame, the rigid body's velocity state in the body.
    auto state = at_rest<Plant>(quadctl::deg_to_rad(S(30)));
    ScriptedController<S> hover(hover_speeds(plant.parameters()));
    const auto rec = fly(plant, hover, quadctl::Hover<S>{}, state, timing_for(S(0.01)), faults);
    ASSERT_EQ(rec.size(), std::size_t{1});
    // m = 1 kg, dt = 0.01 s: v = F/m dt = (0.003, −0.002, 0.005) m/s (constant acceleration:
    // RK4 exact); the position moves by ½ F/m dt² = (1.5, −1, 2.5)e-5 m.
    const Vector3<S> v_hand(S(0.003), S(-0.002), S(0.005));
    const S tol = hover_tolerance(S(0.01), 1, S(0.005));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(rec[0].truth.velocity(i), v_hand(i), tol) << "axis " << i;
    }
    // Positions near 1 m: a few ulp of 1 m.
    const Vector3<S> dp(S(1.5e-5), S(-1e-5), S(2.5e-5));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(rec[0].truth.position(i) - (i == 2 ? S(1) : S(0)), dp(i), S(4) * eps<S>())
          << "axis " << i;
    }
  });
}

TYPED_TEST(Faults, ConstantBodyTorqueGivesTauOverITimesDtAfterOnePeriod) {
  using S = TypeParam;
  for_both_plants<S>([](const auto& plant) {
    using Plant = std::decay_t<decltype(plant)>;
    const QuadrotorParameters<S>& p = plant.parameters();
    // One axis at a time: about a principal axis ω × Iω = 0, and with four equal rotors Ωr = 0,
    // so the rate grows exactly as τ/I t (RK4 exact). τ = 1e-3 N m, dt = 0.01 s.
    for (int axis = 0; axis < 3; ++axis) {
      SCOPED_TRACE(::testing::Message() << "axis " << axis);
      FaultConfig<S> faults;
      faults.disturbance.body_torque(axis) = S(1e-3);
      auto state = at_rest<Plant>(S(0));
      ScriptedController<S> hover(hover_speeds(p));
      const auto rec = fly(plant, hover, quadctl::Hover<S>{}, state, timing_for(S(0.01)), faults);
      ASSERT_EQ(rec.size(), std::size_t{1});
      // Level: Euler-angle rates equal body rates. 2.3e-3 and 5.09e-3 kg m² (Table I).
      const S rate_hand[3] = {S(1e-5 / 2.3e-3), S(1e-5 / 2.3e-3), S(1e-5 / 5.09e-3)};
      for (int i = 0; i < 3; ++i) {
        const S expected = i == axis ? rate_hand[axis] : S(0);
        EXPECT_NEAR(rec[0].truth.euler_rate(i), expected, S(8) * eps<S>() * rate_hand[axis]);
        EXPECT_NEAR(rec[0].truth.euler(i), S(0.5) * S(0.01) * expected,
                    S(8) * eps<S>() * S(0.01) * rate_hand[axis]);
      }
    }
  });
}

TYPED_TEST(Faults, GustDeliversHalfThePeakForceTimesItsDuration) {
  using S = TypeParam;
  for_both_plants<S>([](const auto& plant) {
    using Plant = std::decay_t<decltype(plant)>;
    FaultConfig<S> faults;
    faults.disturbance.gust_peak_force = Vector3<S>(S(0.4), S(0), S(-0.3));  // [N], world
    faults.disturbance.gust_start = S(0.1);
    faults.disturbance.gust_duration = S(0.4);
    auto state = at_rest<Plant>(S(0));
    ScriptedController<S> hover(hover_speeds(plant.parameters()));
    const auto rec = fly(plant, hover, quadctl::Hover<S>{}, state, timing_for(S(1)), faults);
    ASSERT_EQ(rec.size(), std::size_t{100});
    // ∫ ½ F_peak (1 − cos 2π s/T) ds = ½ F_peak T over the gust and ¼ F_peak T over its first
    // half (the cosine integrates to zero over a full and over a half period). With m = 1 kg:
    // v(0.3 s) = (0.04, 0, −0.03), v(t ≥ 0.5 s) = (0.08, 0, −0.06) m/s. At a level attitude the
    // acceleration depends on time alone, so RK4 is Simpson's rule, which integrates that
    // cosine exactly on a grid of dt = T/40 (trapezoid and midpoint sums of a cosine over a
    // half or full period vanish): only rounding remains. Before t0 the vehicle stays at rest.
    const auto at = [&](S t) {
      return rec[static_cast<std::size_t>(std::lround(t / S(0.01))) - 1];
    };
    const S tol = hover_tolerance(S(1), 100, S(0.08));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(at(S(0.1)).truth.velocity(i), S(0), tol) << "axis " << i;
      EXPECT_NEAR(at(S(0.3)).truth.velocity(i),
                  S(0.25) * S(0.4) * faults.disturbance.gust_peak_force(i), tol)
          << "axis " << i;
      EXPECT_NEAR(at(S(0.5)).truth.velocity(i),
                  S(0.5) * S(0.4) * faults.disturbance.gust_peak_force(i), tol)
          << "axis " << i;
      EXPECT_NEAR(at(S(1)).truth.velocity(i),
                  S(0.5) * S(0.4) * faults.disturbance.gust_peak_force(i), tol)
          << "axis " << i;
    }
    // The force itself, at hand points: peak at t0 + T/2, half the peak at t0 + T/4.
    EXPECT_NEAR(quadctl::gust_force(faults.disturbance, S(0.3)).x(), S(0.4), S(4) * eps<S>());
    EXPECT_NEAR(quadctl::gust_force(faults.disturbance, S(0.2)).z(), S(-0.15), S(4) * eps<S>());
    EXPECT_EQ(quadctl::gust_force(faults.disturbance, S(0.0999)).norm(), S(0));
    EXPECT_EQ(quadctl::gust_force(faults.disturbance, S(0.5001)).norm(), S(0));
  });
}

TYPED_TEST(Faults, LinearDragApproachesTerminalVelocityFOverC) {
  using S = TypeParam;
  for_both_plants<S>([](const auto& plant) {
    using Plant = std::decay_t<decltype(plant)>;
    const Vector3<S> force(S(0.25), S(0.25), S(0));  // [N], world
    const Vector3<S> c(S(0.5), S(1), S(2));          // [N s/m] per world axis
    FaultConfig<S> faults;
    faults.disturbance.wind_force = force;
    faults.linear_drag = c;
    // Yawed by 60°: the drag acts on the world velocity, not on the rigid body's body velocity.
    auto state = at_rest<Plant>(quadctl::deg_to_rad(S(60)));
    ScriptedController<S> hover(hover_speeds(plant.parameters()));
    const auto rec = fly(plant, hover, quadctl::Hover<S>{}, state, timing_for(S(30)), faults);
    ASSERT_EQ(rec.size(), std::size_t{3000});
    // m v̇ = F − c v from rest: v(t) = F/c (1 − exp(−c t/m)), terminal (0.5, 0.25, 0) m/s.
    // RK4's error on this linear system: per step |e^z − R(z)| ≤ |z|⁵/120 with z = −c_i dt/m ∈
    // [−0.02, −0.005], i.e. ≤ 3e-11 of the transient, ≤ 1e-7 of F/c over 3000 steps. Rounding
    // does not accumulate (the dynamics contract by 1 − |z| per step), but an increment
    // |z| (F/c − v) below half an ulp of v is lost: the velocity can stall ½ ulp/|z| ≤ 100 ulp
    // short of the exact value (4e-6 m/s in float); 200 eps F/c covers it.
    const double stall = 200.0 * static_cast<double>(eps<S>()) * 0.5;
    for (S t : {S(0.5), S(2), S(10), S(30)}) {
      const auto& r = rec[static_cast<std::size_t>(std::lround(t / S(0.01))) - 1];
      for (int i = 0; i < 3; ++i) {
        const double ci = static_cast<double>(c(i));
        const double v =
            static_cast<double>(force(i)) / ci * (1.0 - std::exp(-ci * static_cast<double>(t)));
        EXPECT_NEAR(static_cast<double>(r.truth.velocity(i)), v, 1e-7 * 0.5 + stall)
            << "t = " << t << ", axis " << i;
      }
    }
    // Terminal velocity F/c after 15 time constants m/c (e^-15 F/c = 1.5e-7 m/s left on x).
    const double left = 0.5 * std::exp(-15.0) + 1e-7 * 0.5 + stall;
    EXPECT_NEAR(static_cast<double>(rec.back().truth.velocity.x()), 0.5, left);
    EXPECT_NEAR(static_cast<double>(rec.back().truth.velocity.y()), 0.25, left);
  });
}

// ---------------------------------------------------------------------------------------------
// Motor dynamics.
// ---------------------------------------------------------------------------------------------

TYPED_TEST(Faults, MotorLagReachesOneOverEOfTheStepAtTheTimeConstant) {
  using S = TypeParam;
  using Plant = quadctl::RigidBodyModel<S>;
  const Plant plant(QuadrotorParameters<S>{});
  FaultConfig<S> faults;
  faults.motors.time_constant_up = S(0.05);
  faults.motors.time_constant_down = S(0.03);
  faults.motors.use_initial_speed = true;
  faults.motors.initial_speed = Vector4<S>::Constant(S(300));
  // Rotors 1, 2 step up (to 400, 350 rad/s), rotors 3, 4 down (to 200, 250 rad/s).
  ScriptedController<S> step(Vector4<S>(S(400), S(350), S(200), S(250)));
  auto state = at_rest<Plant>(S(0));
  const auto rec = fly(plant, step, quadctl::Hover<S>{}, state, timing_for(S(0.05)), faults);
  ASSERT_EQ(rec.size(), std::size_t{5});
  // Ω(τ) = Ωc + (Ω0 − Ωc) e^{-1}: 400 − 100/e, 350 − 50/e at τ_up = 0.05 s (period 5),
  // 200 + 100/e, 250 + 50/e at τ_down = 0.03 s (period 3). The code multiplies five (three)
  // factors exp(−0.01/τ): a few ulp of the step, and an ulp of Ω; 16 eps Ω covers both.
  const S tol = S(16) * eps<S>() * S(400);
  EXPECT_NEAR(rec[4].speed(0), S(363.2120558828558), tol);
  EXPECT_NEAR(rec[4].speed(1), S(331.6060279414279), tol);
  EXPECT_NEAR(rec[2].speed(2), S(236.78794411714424), tol);
  EXPECT_NEAR(rec[2].speed(3), S(268.3939720585721), tol);
  // Monotone towards the command, and the command reaches the motors unchanged.
  for (std::size_t k = 1; k < rec.size(); ++k) {
    EXPECT_GT(rec[k].speed(0), rec[k - 1].speed(0));
    EXPECT_LT(rec[k].speed(2), rec[k - 1].speed(2));
    EXPECT_TRUE(rec[k].command == Vector4<S>(S(400), S(350), S(200), S(250)));
  }
}

TYPED_TEST(Faults, MotorLagStartsAtTheFirstCommandWithoutInitialSpeeds) {
  using S = TypeParam;
  using Plant = quadctl::RigidBodyModel<S>;
  const Plant plant(QuadrotorParameters<S>{});
  FaultConfig<S> faults;
  faults.motors.time_constant_up = S(0.05);
  faults.motors.time_constant_down = S(0.05);
  ScriptedController<S> hover(hover_speeds(plant.parameters()));
  auto state = at_rest<Plant>(S(0));
  const auto rec = fly(plant, hover, quadctl::Hover<S>{}, state, timing_for(S(0.2)), faults);
  // No start-up transient: Ω0 = Ωc, so Ωc + 0·exp(…) is the command exactly.
  for (const auto& r : rec) EXPECT_TRUE(r.speed == hover_speeds(plant.parameters()));
}

TYPED_TEST(Faults, MotorLagIsEvaluatedAtEveryRk4Stage) {
  using S = TypeParam;
  for_both_plants<S>([](const auto& plant) {
    using Plant = std::decay_t<decltype(plant)>;
    const QuadrotorParameters<S>& p = plant.parameters();
    const S hover = p.hover_rotor_speed();
    const S tau = S(0.02);
    const S dt = S(0.01);
    FaultConfig<S> faults;
    faults.motors.time_constant_up = tau;
    faults.motors.use_initial_speed = true;
    faults.motors.initial_speed = Vector4<S>::Constant(hover);
    ScriptedController<S> step(Vector4<S>::Constant(S(1.1) * hover));
    auto state = at_rest<Plant>(S(0));
    const auto rec = fly(plant, step, quadctl::Hover<S>{}, state, timing_for(dt), faults);
    ASSERT_EQ(rec.size(), std::size_t{1});
    // Level, four equal rotors: ż̇ = 4b Ω(t)²/m − g with Ω = Ωc + Δ e^{−t/τ}, Δ = Ω0 − Ωc, so
    // w(dt) = 4b/m [Ωc² dt + 2 Ωc Δ τ (1 − e^{−dt/τ}) + Δ² τ/2 (1 − e^{−2dt/τ})] − g dt.
    const double b = static_cast<double>(p.thrust_factor);
    const double m = static_cast<double>(p.mass);
    const double g = static_cast<double>(p.gravity);
    const double wc = static_cast<double>(S(1.1) * hover);
    const double d0 = static_cast<double>(hover) - wc;
    const double T = static_cast<double>(tau);
    const double h = static_cast<double>(dt);
    const double w = 4.0 * b / m *
                         (wc * wc * h + 2.0 * wc * d0 * T * (1.0 - std::exp(-h / T)) +
                          d0 * d0 * T / 2.0 * (1.0 - std::exp(-2.0 * h / T))) -
                     g * h;
    // RK4 on a function of time alone is Simpson's rule: error ≤ h⁵/2880 max|f''''|, with
    // |f''''| ≤ 4b/m (2 Ωc |Δ| + 16 Δ²)/τ⁴ (a bound of 8.1e-7 m/s here; measured 1.5e-7); plus
    // the float rounding of 4bΩ²/m − g (a few ulp of g, times dt).
    const double simpson = std::pow(h, 5) / 2880.0 * 4.0 * b / m *
                           (2.0 * wc * std::abs(d0) + 16.0 * d0 * d0) / std::pow(T, 4);
    const double tol = simpson + 32.0 * static_cast<double>(eps<S>()) * g * h;
    EXPECT_NEAR(static_cast<double>(rec[0].truth.velocity.z()), w, tol);
    // The test tells the stage evaluation from a hold: held at Ω0 the velocity would stay 0,
    // held at Ω(dt) or Ωc it would be 7.9e-3 or 2.1e-2 m/s; w is 4.2e-3 m/s,
    // and the tolerance is far below these gaps.
    EXPECT_GT(w, 4e-3);
    EXPECT_LT(w, 4.5e-3);
    EXPECT_LT(10.0 * tol, 1e-3);
  });
}

// ---------------------------------------------------------------------------------------------
// Latency.
// ---------------------------------------------------------------------------------------------

TYPED_TEST(Faults, LatencyAppliesTheCommandOfPeriodKMinusN) {
  using S = TypeParam;
  using Plant = quadctl::RigidBodyModel<S>;
  const Plant plant(QuadrotorParameters<S>{});
  for (int n : {0, 1, 3, quadctl::kMaxLatencyPeriods}) {
    SCOPED_TRACE(::testing::Message() << "latency " << n);
    for (bool lag : {false, true}) {
      FaultConfig<S> faults;
      faults.latency_periods = n;
      if (lag) faults.motors.time_constant_up = faults.motors.time_constant_down = S(0.03);
      // A different command in every period (pairs 1, 3 and 2, 4 equal: no roll or pitch).
      ScriptedController<S> ramp(hover_speeds(plant.parameters()),
                                 Vector4<S>(S(0.5), S(0.25), S(0.5), S(0.25)), 11);
      auto state = at_rest<Plant>(S(0));
      const auto rec = fly(plant, ramp, quadctl::Hover<S>{}, state, timing_for(S(0.8)), faults);
      ASSERT_EQ(rec.size(), std::size_t{80});
      for (std::size_t k = 0; k < rec.size(); ++k) {
        const std::size_t source =
            k >= static_cast<std::size_t>(n) ? k - static_cast<std::size_t>(n) : 0;
        ASSERT_TRUE(rec[k].command == rec[source].control) << "period " << k;
        if (!lag) {
          ASSERT_TRUE(rec[k].speed == rec[source].control) << "period " << k;
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Random numbers and sensor noise.
// ---------------------------------------------------------------------------------------------

TEST(FaultRandom, GeneratorsMatchTheirReferenceVectors) {
  // splitmix64 from seed 1234567 (Rosetta Code, "Pseudo-random numbers/Splitmix64").
  std::uint64_t state = 1234567;
  EXPECT_EQ(quadctl::splitmix64_next(state), 6457827717110365317ULL);
  EXPECT_EQ(quadctl::splitmix64_next(state), 3203168211198807973ULL);
  EXPECT_EQ(quadctl::splitmix64_next(state), 9817491932198370423ULL);
  EXPECT_EQ(quadctl::splitmix64_next(state), 4593380528125082431ULL);
  EXPECT_EQ(quadctl::splitmix64_next(state), 16408922859458223821ULL);
  // xoshiro256** from the state (1, 2, 3, 4), by hand: out = rotl(5 s1, 7)·9, so 10·2^7·9 =
  // 11520; the update gives s1 = 2 ⊕ (3 ⊕ 1) = 0, so 0; then s1 = 262149 (0x40005), so
  // 1310745·2^7·9 = 1509978240.
  quadctl::Xoshiro256StarStar x(1, 2, 3, 4);
  EXPECT_EQ(x.next(), 11520ULL);
  EXPECT_EQ(x.next(), 0ULL);
  EXPECT_EQ(x.next(), 1509978240ULL);
}

TYPED_TEST(Faults, PortableLogAgreesWithStdLog) {
  using S = TypeParam;
  // Over (0, 1]: the uniform grid of the polar method and a geometric sweep down to 2^-100.
  // Within 4 ulp of std::log (itself within 1 ulp): f = (m − 1)/(m + 1) rounds once, the series
  // and e·ln 2 a few more times.
  S worst = S(0);
  for (int i = 1; i <= 4096; ++i) {
    const S x = static_cast<S>(i) / S(4096);
    const S ref = std::log(x);
    const S err = std::abs(quadctl::detail::portable_log(x) - ref);
    worst = std::max(worst, ref == S(0) ? err : err / std::abs(ref));
  }
  for (S x = S(1); x > S(1e-30); x = x * S(0.8371)) {
    const S ref = std::log(x);
    const S err = std::abs(quadctl::detail::portable_log(x) - ref);
    worst = std::max(worst, ref == S(0) ? err : err / std::abs(ref));
  }
  EXPECT_LE(worst, S(4) * eps<S>());
  EXPECT_EQ(quadctl::detail::portable_log(S(1)), S(0));
}

template <class S>
FaultConfig<S> noisy_faults(std::uint64_t seed) {
  FaultConfig<S> f;
  f.sensor.position_sigma = Vector3<S>(S(0.02), S(0.02), S(0.01));
  f.sensor.velocity_sigma = Vector3<S>::Constant(S(0.05));
  f.sensor.euler_sigma = Vector3<S>::Constant(S(0.005));
  f.sensor.euler_rate_sigma = Vector3<S>::Constant(S(0.02));
  f.sensor.seed = seed;
  return f;
}

TYPED_TEST(Faults, SameSeedSameRunDifferentSeedDifferentRun) {
  using S = TypeParam;
  using Plant = quadctl::RigidBodyModel<S>;
  const QuadrotorParameters<S> params;
  const Plant plant(params);
  quadctl::Hover<S> hover;
  hover.position = Vector3<S>(S(0), S(0), S(1));
  const auto run = [&](const FaultConfig<S>& f) {
    quadctl::StateTransformationController<S> ctl(params, quadctl::ControllerConfig<S>{});
    auto state = at_rest<Plant>(S(0));
    return fly(plant, ctl, hover, state, timing_for(S(2)), f);
  };
  const auto a = run(noisy_faults<S>(7));
  const auto b = run(noisy_faults<S>(7));
  const auto c = run(noisy_faults<S>(8));
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_TRUE(same_bits(a[k].truth, b[k].truth)) << "period " << k;
    ASSERT_TRUE(same_bits(a[k].measured, b[k].measured)) << "period " << k;
  }
  EXPECT_FALSE(same_bits(a[0].measured, c[0].measured));
  EXPECT_FALSE(same_bits(a.back().truth, c.back().truth));
  // The noise acted: the controller saw something else than the truth.
  EXPECT_FALSE(same_bits(a[0].measured, Plant::to_euler_state(at_rest<Plant>(S(0)))));
}

/// The injected noise (measured − true state at t_k) of a run on a vehicle held at hover.
template <class S>
std::vector<Eigen::Matrix<double, 12, 1>> injected_noise(const FaultConfig<S>& faults,
                                                         std::int64_t periods) {
  using Plant = quadctl::RigidBodyModel<S>;
  const Plant plant(QuadrotorParameters<S>{});
  ScriptedController<S> hover(hover_speeds(plant.parameters()));
  auto state = at_rest<Plant>(S(0));
  EulerState<S> previous = Plant::to_euler_state(state);
  std::vector<Eigen::Matrix<double, 12, 1>> out;
  SimulationConfig<S> timing = timing_for(S(0.01) * static_cast<S>(periods));
  quadctl::simulate(plant, hover, quadctl::Hover<S>{}, state, timing, faults, [&](const auto& s) {
    const EulerState<S> d = *s.measured_state - previous;
    Eigen::Matrix<double, 12, 1> v;
    v << d.position.template cast<double>(), d.velocity.template cast<double>(),
        d.euler.template cast<double>(), d.euler_rate.template cast<double>();
    out.push_back(v);
    previous = *s.state;
    return true;
  });
  return out;
}

TYPED_TEST(Faults, InjectedNoiseHasTheConfiguredMomentsAndBiasShiftsTheMean) {
  using S = TypeParam;
  FaultConfig<S> faults;
  faults.sensor.position_sigma = Vector3<S>(S(0.1), S(0.2), S(0.05));
  faults.sensor.velocity_sigma = Vector3<S>(S(0.3), S(0.01), S(0.07));
  faults.sensor.euler_sigma = Vector3<S>(S(0.01), S(0.02), S(0.03));
  faults.sensor.euler_rate_sigma = Vector3<S>(S(0.5), S(0.1), S(0.2));
  faults.sensor.seed = 20240611;
  FaultConfig<S> biased = faults;
  biased.sensor.position_bias = Vector3<S>(S(0.3), S(-0.2), S(0.1));
  biased.sensor.velocity_bias = Vector3<S>(S(-0.05), S(0), S(0.02));
  biased.sensor.euler_bias = Vector3<S>(S(0.01), S(-0.02), S(0));
  biased.sensor.euler_rate_bias = Vector3<S>(S(0), S(0.03), S(-0.04));
  const std::int64_t n = 20000;
  const auto plain = injected_noise(faults, n);
  const auto shifted = injected_noise(biased, n);
  ASSERT_EQ(plain.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(shifted.size(), static_cast<std::size_t>(n));
  Eigen::Matrix<double, 12, 1> sigma, bias;
  sigma << faults.sensor.position_sigma.template cast<double>(),
      faults.sensor.velocity_sigma.template cast<double>(),
      faults.sensor.euler_sigma.template cast<double>(),
      faults.sensor.euler_rate_sigma.template cast<double>();
  bias << biased.sensor.position_bias.template cast<double>(),
      biased.sensor.velocity_bias.template cast<double>(),
      biased.sensor.euler_bias.template cast<double>(),
      biased.sensor.euler_rate_bias.template cast<double>();
  const double dn = static_cast<double>(n);
  for (int c = 0; c < 12; ++c) {
    SCOPED_TRACE(::testing::Message() << "channel " << c);
    double sum = 0, sum_sq = 0, lag1 = 0, cross = 0, shifted_sum = 0;
    int inside = 0;
    for (std::size_t k = 0; k < plain.size(); ++k) {
      const double z = plain[k](c);
      sum += z;
      sum_sq += z * z;
      if (std::abs(z) < sigma(c)) ++inside;
      if (k > 0) lag1 += z * plain[k - 1](c);
      cross += z * plain[k]((c + 1) % 12);
      shifted_sum += shifted[k](c);
    }
    const double mean = sum / dn;
    const double sd = std::sqrt(sum_sq / dn - mean * mean);
    // Mean of n draws: standard error σ/√n, so within 4σ/√n (a 6e-5 chance per channel).
    EXPECT_NEAR(mean, 0.0, 4.0 * sigma(c) / std::sqrt(dn));
    // Sample standard deviation: standard error σ/√(2n) = 0.5 % of σ; 3 % is six of them.
    EXPECT_NEAR(sd / sigma(c), 1.0, 0.03);
    // Gaussian shape: P(|z| < σ) = 0.6827, standard error √(p(1−p)/n) = 0.0033; within 4 of them.
    EXPECT_NEAR(inside / dn, 0.6826894921, 4.0 * std::sqrt(0.6827 * 0.3173 / dn));
    // White and independent across channels: correlations within 4/√n.
    const double var = sigma(c) * sigma(c);
    const double var_next = sigma((c + 1) % 12) * sigma((c + 1) % 12);
    EXPECT_LT(std::abs(lag1 / (dn - 1.0) / var), 4.0 / std::sqrt(dn));
    EXPECT_LT(std::abs(cross / dn / std::sqrt(var * var_next)), 4.0 / std::sqrt(dn));
    // The bias shifts the mean by the bias (same seed: the same draws; the plant ignores the
    // measurement, so the truth is the same too): to rounding of the sums.
    EXPECT_NEAR(shifted_sum / dn - mean, bias(c), 1e-9 + 64.0 * static_cast<double>(eps<S>()));
    EXPECT_NEAR(shifted_sum / dn, bias(c), 4.0 * sigma(c) / std::sqrt(dn));
  }
}

// ---------------------------------------------------------------------------------------------
// Closed loop: wind on the SAA PD law; mass mismatch.
// ---------------------------------------------------------------------------------------------

TYPED_TEST(Faults, SteadyWindGivesTheSaaPdOffsetFOverMKp) {
  using S = TypeParam;
  using Plant = quadctl::RigidBodyModel<S>;
  const QuadrotorParameters<S> params;
  const Plant plant(params);
  quadctl::ControllerConfig<S> config;
  config.derivatives = quadctl::ReferenceDerivatives::kNone;
  quadctl::SmallAnglePdController<S> ctl(params, config);
  quadctl::Hover<S> hover;
  hover.position = Vector3<S>(S(0), S(0), S(1));
  FaultConfig<S> faults;
  const S force = S(0.5);  // [N] along +x
  faults.disturbance.wind_force = Vector3<S>(force, S(0), S(0));
  auto state = at_rest<Plant>(S(0));
  const auto rec = fly(plant, ctl, hover, state, timing_for(S(20)), faults);
  ASSERT_EQ(rec.size(), std::size_t{2000});
  const S offset = rec.back().truth.position.x();
  // Steady state: a_x = −k_p e, θ = θ_d = a_x/g (SAA), and the thrust balances gravity and wind:
  // u1 cos θ = m g, u1 sin θ = −F, so e = (g/k_p) atan(F/(m g)) ≈ F/(m k_p) = 0.1 m (the
  // atan differs by (F/mg)²/3 = 0.09 %). The slowest poles are at −2 rad/s: after 20 s the
  // transient is e^-40 of the start.
  const S kp = config.pd.kp;
  EXPECT_NEAR(offset / (force / (params.mass * kp)), S(1), S(0.02));
  const double exact = static_cast<double>(params.gravity / kp) *
                       std::atan(static_cast<double>(force / (params.mass * params.gravity)));
  // That equilibrium is exact for the sampled loop too (constant inputs): double meets it to
  // rounding, float to its resolution of the converged state (measured 9e-7).
  const double exact_tol = std::is_same<S, float>::value ? 1e-5 : 1e-10;
  EXPECT_NEAR(static_cast<double>(offset) / exact, 1.0, exact_tol);
  EXPECT_NEAR(rec.back().truth.position.y(), S(0), S(1e-5));
}

TYPED_TEST(Faults, ParameterErrorsScaleTheParameters) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  quadctl::ParameterErrors<S> e;
  e.mass = S(0.25);
  e.inertia = Vector3<S>(S(0.5), S(-0.5), S(0.25));
  e.thrust_factor = S(0.1);
  e.drag_factor = S(-0.2);
  e.arm_length = S(0.3);
  ASSERT_TRUE(quadctl::validate(e).ok);
  const QuadrotorParameters<S> q = quadctl::with_errors(p, e);
  const auto near = [](S a, double b) {
    EXPECT_NEAR(static_cast<double>(a) / b, 1.0, 4.0 * static_cast<double>(eps<S>()));
  };
  near(q.mass, 1.25);             // 1 kg · 1.25
  near(q.inertia_xx, 3.45e-3);    // 2.3e-3 · 1.5
  near(q.inertia_yy, 1.15e-3);    // 2.3e-3 · 0.5
  near(q.inertia_zz, 6.3625e-3);  // 5.09e-3 · 1.25
  near(q.thrust_factor, 3.3e-5);  // 3e-5 · 1.1
  near(q.drag_factor, 6e-7);      // 7.5e-7 · 0.8
  near(q.arm_length, 0.299);      // 0.23 · 1.3
  EXPECT_EQ(q.gravity, p.gravity);
  EXPECT_EQ(q.rotor_inertia, p.rotor_inertia);
  EXPECT_EQ(q.min_rotor_speed, p.min_rotor_speed);
  EXPECT_EQ(q.max_rotor_speed, p.max_rotor_speed);
  EXPECT_TRUE(quadctl::validate(q).ok);
}

TYPED_TEST(Faults, HeavierPlantSagsByGFOverOnePlusK1K2) {
  using S = TypeParam;
  using Plant = quadctl::RigidBodyModel<S>;
  const QuadrotorParameters<S> nominal;
  quadctl::ParameterErrors<S> e;
  e.mass = S(0.2);
  const Plant plant(quadctl::with_errors(nominal, e));
  const quadctl::ControllerConfig<S> config;
  quadctl::StateTransformationController<S> ctl(nominal, config);
  quadctl::Hover<S> hover;
  hover.position = Vector3<S>(S(0), S(0), S(1));
  auto state = at_rest<Plant>(S(0));
  const auto rec = fly(plant, ctl, hover, state, timing_for(S(20)), FaultConfig<S>{});
  // Altitude steady state: a_z = −(1 + k1 k2) e1 and m_nominal (g + a_z) = (1 + F) m_nominal g,
  // so e1 = −g F/(1 + k1 k2) = −9.806 · 0.2/5 = −0.39224 m (poles −2 ± i: converged after 20 s).
  const S k1 = config.gains.k1;
  const S k2 = config.gains.k2;
  const double tol = std::is_same<S, float>::value ? 1e-5 : 1e-9;
  EXPECT_NEAR(static_cast<double>(rec.back().truth.position.z() - S(1)) / -0.39224, 1.0, tol);
  EXPECT_NEAR(rec.back().truth.position.z() - S(1), -nominal.gravity * e.mass / (S(1) + k1 * k2),
              S(1e-5));
}

// ---------------------------------------------------------------------------------------------
// Validation.
// ---------------------------------------------------------------------------------------------

TYPED_TEST(Faults, ValidationNamesEachBadField) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  struct Case {
    const char* field;
    std::function<void(FaultConfig<S>&)> spoil;
  };
  const std::vector<Case> cases = {
      {"disturbance.wind_force", [&](FaultConfig<S>& f) { f.disturbance.wind_force.y() = nan; }},
      {"disturbance.gust_peak_force",
       [&](FaultConfig<S>& f) { f.disturbance.gust_peak_force.z() = inf; }},
      {"disturbance.gust_start", [&](FaultConfig<S>& f) { f.disturbance.gust_start = nan; }},
      {"disturbance.gust_duration",
       [&](FaultConfig<S>& f) { f.disturbance.gust_duration = S(-1); }},
      {"disturbance.gust_duration", [&](FaultConfig<S>& f) { f.disturbance.gust_duration = inf; }},
      {"disturbance.gust_duration",
       [&](FaultConfig<S>& f) { f.disturbance.gust_peak_force.x() = S(1); }},  // duration 0
      {"disturbance.body_torque", [&](FaultConfig<S>& f) { f.disturbance.body_torque.x() = -inf; }},
      {"linear_drag", [&](FaultConfig<S>& f) { f.linear_drag.x() = S(-0.1); }},
      {"linear_drag", [&](FaultConfig<S>& f) { f.linear_drag.z() = nan; }},
      {"motors.time_constant_up", [&](FaultConfig<S>& f) { f.motors.time_constant_up = S(-0.01); }},
      {"motors.time_constant_up", [&](FaultConfig<S>& f) { f.motors.time_constant_up = nan; }},
      {"motors.time_constant_down", [&](FaultConfig<S>& f) { f.motors.time_constant_down = -inf; }},
      {"motors.initial_speed",
       [&](FaultConfig<S>& f) {
         f.motors.use_initial_speed = true;
         f.motors.initial_speed = Vector4<S>(S(300), S(-1), S(300), S(300));
       }},
      {"motors.initial_speed",
       [&](FaultConfig<S>& f) {
         f.motors.use_initial_speed = true;
         f.motors.initial_speed(3) = nan;
       }},
      {"sensor.position_sigma", [&](FaultConfig<S>& f) { f.sensor.position_sigma.x() = S(-1); }},
      {"sensor.velocity_sigma", [&](FaultConfig<S>& f) { f.sensor.velocity_sigma.y() = nan; }},
      {"sensor.euler_sigma", [&](FaultConfig<S>& f) { f.sensor.euler_sigma.z() = S(-0.1); }},
      {"sensor.euler_rate_sigma", [&](FaultConfig<S>& f) { f.sensor.euler_rate_sigma.x() = inf; }},
      {"sensor.position_bias", [&](FaultConfig<S>& f) { f.sensor.position_bias.x() = nan; }},
      {"sensor.velocity_bias", [&](FaultConfig<S>& f) { f.sensor.velocity_bias.y() = inf; }},
      {"sensor.euler_bias", [&](FaultConfig<S>& f) { f.sensor.euler_bias.z() = nan; }},
      {"sensor.euler_rate_bias", [&](FaultConfig<S>& f) { f.sensor.euler_rate_bias.x() = -inf; }},
      {"latency_periods",
       [&](FaultConfig<S>& f) { f.latency_periods = quadctl::kMaxLatencyPeriods + 1; }},
      {"latency_periods", [&](FaultConfig<S>& f) { f.latency_periods = -1; }},
  };
  EXPECT_TRUE(quadctl::validate(FaultConfig<S>{}).ok);
  using Plant = quadctl::RigidBodyModel<S>;
  const Plant plant(QuadrotorParameters<S>{});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.field);
    FaultConfig<S> f;
    c.spoil(f);
    const Validation v = quadctl::validate(f);
    EXPECT_FALSE(v.ok);
    EXPECT_STREQ(v.field, c.field);
    // simulate() refuses it: nothing runs, the state is untouched, the observer never called.
    ScriptedController<S> ctl(hover_speeds(plant.parameters()));
    auto state = at_rest<Plant>(S(0));
    const auto before = state;
    int calls = 0;
    const auto r = quadctl::simulate(plant, ctl, quadctl::Hover<S>{}, state, timing_for(S(1)), f,
                                     [&](const auto&) {
                                       ++calls;
                                       return true;
                                     });
    EXPECT_EQ(r.status, SimulationStatus::kInvalidFaults);
    EXPECT_EQ(r.periods_run, 0);
    EXPECT_EQ(calls, 0);
    EXPECT_EQ(ctl.calls(), 0);
    EXPECT_TRUE(same_bits(state, before));
  }
  // The boundaries are accepted: the largest latency, zero σ, τ and drag, a gust with a duration.
  FaultConfig<S> edge;
  edge.latency_periods = quadctl::kMaxLatencyPeriods;
  edge.disturbance.gust_peak_force.x() = S(1);
  edge.disturbance.gust_duration = S(0.5);
  EXPECT_TRUE(quadctl::validate(edge).ok);
  EXPECT_STREQ(quadctl::to_string(SimulationStatus::kInvalidFaults), "invalid fault configuration");
}

TYPED_TEST(Faults, ParameterErrorValidationNamesEachBadField) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  struct Case {
    const char* field;
    std::function<void(quadctl::ParameterErrors<S>&)> spoil;
  };
  const std::vector<Case> cases = {
      {"mass", [&](quadctl::ParameterErrors<S>& e) { e.mass = S(-1); }},
      {"inertia", [&](quadctl::ParameterErrors<S>& e) { e.inertia.y() = nan; }},
      {"thrust_factor", [&](quadctl::ParameterErrors<S>& e) { e.thrust_factor = S(-2); }},
      {"drag_factor", [&](quadctl::ParameterErrors<S>& e) { e.drag_factor = nan; }},
      {"arm_length",
       [&](quadctl::ParameterErrors<S>& e) { e.arm_length = std::numeric_limits<S>::infinity(); }},
  };
  EXPECT_TRUE(quadctl::validate(quadctl::ParameterErrors<S>{}).ok);
  for (const Case& c : cases) {
    quadctl::ParameterErrors<S> e;
    c.spoil(e);
    const Validation v = quadctl::validate(e);
    EXPECT_FALSE(v.ok);
    EXPECT_STREQ(v.field, c.field);
  }
}

}  // namespace
