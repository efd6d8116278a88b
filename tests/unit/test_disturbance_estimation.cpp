// Disturbance estimation of the cascade (ControllerConfig::estimation; the flight preset
// ControllerConfig::for_flight()), against independent figures:
// - steady states at hover derived here by hand (wind on the SAA PD, a mass error's altitude sag)
//   with the estimation off, and their removal with it on;
// - the estimate against the true force, thrust scale and inertia ratio;
// - anti-windup (no change under a guard flag), reset(), non-finite steps;
// - the flight preset's targets on circle2160 (rigid body, dt 0.01 s, steady RMS t ≥ 10 s), each
//   with the figure measured when the preset was chosen and the target as the bound;
// - validation of every new field.

#include "conformance/controller_conformance.hpp"
#include "test_support.hpp"

#include <quadctl/control/cascade_controller.hpp>
#include <quadctl/control/controller_config.hpp>
#include <quadctl/control/estimation/angular_disturbance_observer.hpp>
#include <quadctl/control/estimation/force_estimator.hpp>
#include <quadctl/model/rigid_body_model.hpp>
#include <quadctl/paper/scenarios.hpp>
#include <quadctl/paper/small_angle_law.hpp>
#include <quadctl/simulation/closed_loop.hpp>
#include <quadctl/simulation/faults.hpp>
#include <quadctl/simulation/tracking_metrics.hpp>
#include <quadctl/trajectory/hover.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

namespace {

using quadctl::ControllerConfig;
using quadctl::ForceEstimation;
using quadctl::TorqueEstimation;

template <class S>
using Plant = quadctl::RigidBodyModel<S>;

/// The result of one closed-loop run.
template <class S>
struct Flight {
  quadctl::SimulationStatus status = quadctl::SimulationStatus::kCompleted;
  S steady_rms = S(0);           ///< steady RMS of |P − P_d| (t ≥ duration/2) [m]
  quadctl::EulerState<S> final;  ///< the true state at the end
};

/// Runs controller `c` (built from the nominal parameters) on the rigid body with `errors`
/// and `faults` along `trajectory` from `start`.
template <class S, class C, class Trajectory>
Flight<S> fly(C& c, const quadctl::ParameterErrors<S>& errors,
              const quadctl::FaultConfig<S>& faults, const Trajectory& trajectory,
              const quadctl::EulerState<S>& start, S duration) {
  const Plant<S> plant(quadctl::with_errors(quadctl::QuadrotorParameters<S>{}, errors));
  typename Plant<S>::State state = Plant<S>::from_euler_state(start);
  quadctl::SimulationConfig<S> sim;
  sim.duration = duration;
  sim.control_period = c.control_period();
  quadctl::TrackingMetrics<S> metrics(duration);
  Flight<S> out;
  out.status = quadctl::simulate(plant, c, trajectory, state, sim, faults, [&](const auto& s) {
                 metrics.add(s);
                 return true;
               }).status;
  out.steady_rms = metrics.summary().steady_rms_error_m;
  out.final = Plant<S>::to_euler_state(state);
  return out;
}

/// circle2160 (20 s) with controller type C and configuration `config`.
template <class C, class S>
Flight<S> fly_circle(const ControllerConfig<S>& config, const quadctl::ParameterErrors<S>& errors,
                     const quadctl::FaultConfig<S>& faults) {
  const quadctl::PaperScenario<S> sc = quadctl::circle2160<S>();
  C c(quadctl::QuadrotorParameters<S>{}, config);
  return fly(c, errors, faults, sc.trajectory, sc.start, sc.duration);
}

template <class S>
quadctl::FaultConfig<S> wind(S force_x) {
  quadctl::FaultConfig<S> f;
  f.disturbance.wind_force = quadctl::Vector3<S>(force_x, S(0), S(0));
  return f;
}

template <class S>
quadctl::ParameterErrors<S> mass_error(S e) {
  quadctl::ParameterErrors<S> p;
  p.mass = e;
  return p;
}

template <class S>
quadctl::ParameterErrors<S> inertia_error(S e) {
  quadctl::ParameterErrors<S> p;
  p.inertia.setConstant(e);
  return p;
}

/// The combined case of the targets: wind 0.5 N (+x), noise σ = (1 cm, 2 cm/s, 0.5°, 0.05 rad/s)
/// with `seed`, rotor lag 30 ms up and down.
template <class S>
quadctl::FaultConfig<S> combined_faults(std::uint64_t seed) {
  quadctl::FaultConfig<S> f = wind(S(0.5));
  f.sensor.position_sigma.setConstant(S(0.01));
  f.sensor.velocity_sigma.setConstant(S(0.02));
  f.sensor.euler_sigma.setConstant(quadctl::deg_to_rad(S(0.5)));
  f.sensor.euler_rate_sigma.setConstant(S(0.05));
  f.sensor.seed = seed;
  f.motors.time_constant_up = S(0.03);
  f.motors.time_constant_down = S(0.03);
  return f;
}

/// Hover at the origin for `duration` from rest at the origin (level unless `roll` is given).
template <class S, class C>
Flight<S> hover_flight(C& c, const quadctl::ParameterErrors<S>& errors,
                       const quadctl::FaultConfig<S>& faults, S duration, S roll = S(0)) {
  quadctl::EulerState<S> start;
  start.euler.x() = roll;
  return fly(c, errors, faults, quadctl::Hover<S>{}, start, duration);
}

template <class S>
ControllerConfig<S> saa_config(ForceEstimation force) {
  ControllerConfig<S> c;
  c.derivatives = quadctl::ReferenceDerivatives::kNone;
  c.torque_mapping = quadctl::TorqueMapping::kRigidBody;
  c.estimation.force = force;
  return c;
}

template <class S>
bool bitwise_equal(const quadctl::ControlOutput<S>& a, const quadctl::ControlOutput<S>& b) {
  return a.status == b.status && a.rotor_speed == b.rotor_speed &&
         a.requested_input == b.requested_input && a.achieved_input == b.achieved_input &&
         a.reference_euler == b.reference_euler &&
         a.reference_euler_rate == b.reference_euler_rate &&
         a.reference_euler_accel == b.reference_euler_accel &&
         a.commanded_accel == b.commanded_accel && a.collective_accel == b.collective_accel;
}

template <class S>
class EstimationTest : public ::testing::Test {};
TYPED_TEST_SUITE(EstimationTest, quadctl_test::Scalars, quadctl_test::ScalarName);

// ---------------------------------------------------------------------------------------------
// Steady states at hover against figures derived by hand.
// ---------------------------------------------------------------------------------------------

// SAA PD at hover with a wind F along +x (kNone derivatives: nothing is fed forward). At rest
// the attitude loop holds θ = θ_d = a_x/g with a_x = −k_p e_x, and the forces balance:
// u1 cos θ = m g, u1 sin θ = −F, so tan θ = −F/(m g) and
//   e_x = (g/k_p) atan(F/(m g))   (= F/(m k_p) to 0.09 % for F/(m g) = 0.051).
// With the observer the command is a_x = −k_p e_x − d̂_x, d̂_x → F/m (the observer's model has
// the tilt, so its residual is exactly F/m), hence k_p e_x = g atan(f/g) − f with f = F/m:
// −f³/(3 g² k_p) = −87 µm, the SAA's own tan θ ≈ θ, not an estimation error. With the integral
// the integrator only rests at e = 0. 40 s: the slowest pole (−1, integral) leaves
// 40 e^{−40} of the start.
TYPED_TEST(EstimationTest, WindOnTheSmallAngleLawAtHover) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  const S force = S(0.5);
  const S kp = ControllerConfig<S>{}.pd.kp;
  const S f = force / p.mass;
  const S tol = std::is_same<S, float>::value ? S(2e-5) : S(1e-7);

  quadctl::SmallAnglePdController<S> off(p, saa_config<S>(ForceEstimation::kOff));
  const Flight<S> a = hover_flight(off, quadctl::ParameterErrors<S>{}, wind(force), S(40));
  ASSERT_EQ(a.status, quadctl::SimulationStatus::kCompleted);
  const S expected_off = (p.gravity / kp) * std::atan(f / p.gravity);
  EXPECT_NEAR(a.final.position.x(), expected_off, tol);
  EXPECT_NEAR(a.final.position.x(), force / (p.mass * kp), S(1e-3) * force / (p.mass * kp));

  quadctl::SmallAnglePdController<S> observer(p, saa_config<S>(ForceEstimation::kObserver));
  const Flight<S> b = hover_flight(observer, quadctl::ParameterErrors<S>{}, wind(force), S(40));
  ASSERT_EQ(b.status, quadctl::SimulationStatus::kCompleted);
  const S expected_observer = (p.gravity * std::atan(f / p.gravity) - f) / kp;
  EXPECT_NEAR(b.final.position.x(), expected_observer, tol);
  EXPECT_LT(std::abs(b.final.position.x()), S(1e-4));  // 1000 times below the 0.1 m without
  EXPECT_NEAR(observer.force_estimator().acceleration().x(), f, S(10) * tol);

  quadctl::SmallAnglePdController<S> integral(p, saa_config<S>(ForceEstimation::kIntegral));
  const Flight<S> c = hover_flight(integral, quadctl::ParameterErrors<S>{}, wind(force), S(40));
  ASSERT_EQ(c.status, quadctl::SimulationStatus::kCompleted);
  EXPECT_LT(c.final.position.norm(), tol);
}

// A mass error F (plant mass (1 + F) m) at hover on the state transformation: the altitude loop
// holds m (g + a_z) = (1 + F) m g, a_z = F g = −(1 + k1 k2) e1, so the sag is
//   e1 = −g F/(1 + k1 k2)   (0.392 m for F = 0.2).
// With the estimate on it goes to zero: the observer's thrust scale θ̂ → 1 + F exactly (its
// vertical residual vanishes only there), the additive vertical estimate d̂_z → −F g (at rest the
// thrust per nominal mass is (1 + F) g, which the nominal model turns into F g of climb), the
// integral rests at e = 0. 40 s as above.
TYPED_TEST(EstimationTest, MassErrorSagAtHover) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  const S mass = S(0.2);
  const ControllerConfig<S> base = [] {
    ControllerConfig<S> c;
    c.torque_mapping = quadctl::TorqueMapping::kRigidBody;
    return c;
  }();
  const S tol = std::is_same<S, float>::value ? S(2e-5) : S(1e-7);
  const quadctl::FaultConfig<S> none;

  quadctl::StateTransformationController<S> off(p, base);
  const Flight<S> a = hover_flight(off, mass_error(mass), none, S(40));
  ASSERT_EQ(a.status, quadctl::SimulationStatus::kCompleted);
  const S sag = -p.gravity * mass / (S(1) + base.gains.k1 * base.gains.k2);
  EXPECT_NEAR(a.final.position.z(), sag, tol);

  for (const ForceEstimation mode : {ForceEstimation::kObserver, ForceEstimation::kIntegral}) {
    for (const bool scale : {true, false}) {
      SCOPED_TRACE(::testing::Message() << "mode " << static_cast<int>(mode) << " scale " << scale);
      ControllerConfig<S> config = base;
      config.estimation.force = mode;
      config.estimation.thrust_scale = scale;
      quadctl::StateTransformationController<S> on(p, config);
      const Flight<S> b = hover_flight(on, mass_error(mass), none, S(40));
      ASSERT_EQ(b.status, quadctl::SimulationStatus::kCompleted);
      EXPECT_LT(std::abs(b.final.position.z()), tol);
      if (scale) {
        EXPECT_NEAR(on.force_estimator().thrust_scale(), S(1) + mass, S(100) * tol);
        EXPECT_EQ(on.force_estimator().acceleration().z(), S(0));
      } else {
        EXPECT_EQ(on.force_estimator().thrust_scale(), S(1));
        EXPECT_NEAR(on.force_estimator().acceleration().z(), -mass * p.gravity, S(100) * tol);
      }
    }
  }
}

// The estimate against the true force at hover: wind (0.5, −0.3, 0) N on the nominal 1 kg with
// the observer gives d̂ = F/m (the residual (v_k − v_{k−1})/dt − a_model vanishes only there); with
// a mass error of +20 % on top, d̂_h = F/((1 + F_m) m) and θ̂ = 1 + F_m. 30 s: (1 − α)^3000 of the
// start for the observer (α = 1 − e^{−0.04}), and the loops' poles (−2 ± j).
TYPED_TEST(EstimationTest, ObserverConvergesToTheTrueForce) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  const S tol = std::is_same<S, float>::value ? S(2e-4) : S(1e-8);
  quadctl::FaultConfig<S> faults;
  faults.disturbance.wind_force = quadctl::Vector3<S>(S(0.5), S(-0.3), S(0));
  ControllerConfig<S> config;
  config.torque_mapping = quadctl::TorqueMapping::kRigidBody;
  config.estimation.force = ForceEstimation::kObserver;
  {
    quadctl::StateTransformationController<S> c(p, config);
    const Flight<S> run = hover_flight(c, quadctl::ParameterErrors<S>{}, faults, S(30));
    ASSERT_EQ(run.status, quadctl::SimulationStatus::kCompleted);
    const quadctl::Vector3<S> d = c.force_estimator().acceleration();
    EXPECT_NEAR(d.x(), S(0.5) / p.mass, tol);
    EXPECT_NEAR(d.y(), S(-0.3) / p.mass, tol);
    EXPECT_NEAR(d.z(), S(0), tol);
  }
  config.estimation.thrust_scale = true;
  {
    quadctl::StateTransformationController<S> c(p, config);
    const Flight<S> run = hover_flight(c, mass_error(S(0.2)), faults, S(30));
    ASSERT_EQ(run.status, quadctl::SimulationStatus::kCompleted);
    const quadctl::Vector3<S> d = c.force_estimator().acceleration();
    EXPECT_NEAR(d.x(), S(0.5) / (S(1.2) * p.mass), tol);
    EXPECT_NEAR(d.y(), S(-0.3) / (S(1.2) * p.mass), tol);
    EXPECT_EQ(d.z(), S(0));
    EXPECT_NEAR(c.force_estimator().thrust_scale(), S(1.2), tol);
    EXPECT_LT(run.final.position.norm(), S(10) * tol);
  }
}

// Along circle2160 with the flight preset (moving, tilted 20°, noise-free): wind 0.5 N and a
// mass error of +20 % are estimated within 1 % after 20 s (measured: d̂_x 0.417 vs
// F/(1.2 m) = 0.4167 m/s², θ̂ 1.2000), and inertia errors of ×1.3 and ×0.7 within 2 % on roll
// and pitch (measured 1/κ̂ = 1.300, 1.302 and 0.701, 0.700; yaw, hardly excited on this path
// (ψ_d = 0), is not checked: 1/κ̂_z = 1.20 and 0.83 after 20 s).
TEST(EstimationConvergence, PresetEstimatesAlongTheCircle) {
  using S = double;
  const quadctl::PaperScenario<S> sc = quadctl::circle2160<S>();
  {
    quadctl::StateTransformationController<S> c(quadctl::QuadrotorParameters<S>{},
                                                ControllerConfig<S>::for_flight());
    const Flight<S> run =
        fly(c, mass_error(S(0.2)), wind(S(0.5)), sc.trajectory, sc.start, sc.duration);
    ASSERT_EQ(run.status, quadctl::SimulationStatus::kCompleted);
    const S f = S(0.5) / S(1.2);
    EXPECT_NEAR(c.force_estimator().acceleration().x(), f, S(0.01) * f);
    EXPECT_NEAR(c.force_estimator().acceleration().y(), S(0), S(0.01) * f);
    EXPECT_NEAR(c.force_estimator().thrust_scale(), S(1.2), S(0.012));
  }
  {
    for (const S ratio : {S(1.3), S(0.7)}) {
      quadctl::StateTransformationController<S> c(quadctl::QuadrotorParameters<S>{},
                                                  ControllerConfig<S>::for_flight());
      const Flight<S> run = fly(c, inertia_error(ratio - S(1)), quadctl::FaultConfig<S>{},
                                sc.trajectory, sc.start, sc.duration);
      ASSERT_EQ(run.status, quadctl::SimulationStatus::kCompleted);
      const quadctl::Vector3<S> kappa = c.angular_observer().effectiveness();
      EXPECT_NEAR(S(1) / kappa.x(), ratio, S(0.02) * ratio);
      EXPECT_NEAR(S(1) / kappa.y(), ratio, S(0.02) * ratio);
    }
  }
}

// The thrust scale is read only where the law's thrust vector is exact (estimates_thrust_scale):
// the SAA keeps its vertical estimate additive, θ̂ = 1.
TYPED_TEST(EstimationTest, ThrustScaleOnlyForTiltCompensatingLaws) {
  using S = TypeParam;
  static_assert(quadctl::estimates_thrust_scale<quadctl::StateTransformationLaw>::value, "");
  static_assert(!quadctl::estimates_thrust_scale<quadctl::SmallAngleLaw>::value, "");
  ControllerConfig<S> config = saa_config<S>(ForceEstimation::kObserver);
  config.estimation.thrust_scale = true;
  quadctl::SmallAnglePdController<S> saa(quadctl::QuadrotorParameters<S>{}, config);
  EXPECT_FALSE(saa.force_estimator().estimates_thrust_scale());
  const Flight<S> run = hover_flight(saa, mass_error(S(0.2)), quadctl::FaultConfig<S>{}, S(30));
  ASSERT_EQ(run.status, quadctl::SimulationStatus::kCompleted);
  EXPECT_EQ(saa.force_estimator().thrust_scale(), S(1));
  EXPECT_NEAR(saa.force_estimator().acceleration().z(),
              S(-0.2) * quadctl::QuadrotorParameters<S>{}.gravity,
              S(1e-3));  // −F g, as in MassErrorSagAtHover
  quadctl::StateTransformationController<S> st(quadctl::QuadrotorParameters<S>{}, config);
  EXPECT_TRUE(st.force_estimator().estimates_thrust_scale());
}

// ---------------------------------------------------------------------------------------------
// Anti-windup, reset(), non-finite steps.
// ---------------------------------------------------------------------------------------------

/// A configuration with every estimate on (integral or observer for the force).
template <class S>
ControllerConfig<S> all_on(ForceEstimation force, TorqueEstimation torque) {
  ControllerConfig<S> c = ControllerConfig<S>::for_flight();
  c.estimation.force = force;
  c.estimation.torque = torque;
  return c;
}

/// A state near hover with some error and motion, so that every estimate moves.
template <class S>
quadctl::EulerState<S> moving_state(int k) {
  quadctl::EulerState<S> x;
  const S t = S(0.01) * static_cast<S>(k);
  x.position = quadctl::Vector3<S>(S(0.1) + S(0.02) * std::sin(S(3) * t), S(-0.05), S(0.03));
  x.velocity = quadctl::Vector3<S>(S(0.2) * std::cos(S(2) * t), S(0.1), S(-0.05) * t);
  x.euler = quadctl::Vector3<S>(S(0.05) * std::sin(S(5) * t), S(-0.04), S(0.02));
  x.euler_rate =
      quadctl::Vector3<S>(S(0.3) * std::cos(S(5) * t), S(0.2) * std::sin(S(4) * t), S(0.01));
  return x;
}

/// Every estimate of a controller, for exact comparison.
template <class S, class C>
std::vector<S> estimates(const C& c) {
  std::vector<S> v;
  for (int i = 0; i < 3; ++i) {
    v.push_back(c.force_estimator().acceleration()(i));
    v.push_back(c.angular_observer().estimate()(i));
    v.push_back(c.angular_observer().effectiveness()(i));
  }
  v.push_back(c.force_estimator().thrust_scale());
  return v;
}

template <class S>
const ForceEstimation kForceModes[] = {ForceEstimation::kIntegral, ForceEstimation::kObserver};

// Under a guard flag the estimates do not change: steps whose position error asks for more than
// the tilt limit (kReferenceTiltLimited) leave every estimate bit for bit where the unguarded
// steps before had put it; the same steps without the guard do move them (the check is not
// vacuous).
TYPED_TEST(EstimationTest, NoUpdateUnderAGuard) {
  using S = TypeParam;
  const quadctl::TrajectorySample<S> ref;
  for (const ForceEstimation force : kForceModes<S>) {
    for (const TorqueEstimation torque :
         {TorqueEstimation::kObserver, TorqueEstimation::kInertiaScale}) {
      SCOPED_TRACE(::testing::Message() << "force " << static_cast<int>(force) << " torque "
                                        << static_cast<int>(torque));
      quadctl::StateTransformationController<S> c(quadctl::QuadrotorParameters<S>{},
                                                  all_on<S>(force, torque));
      quadctl::ControlOutput<S> out;
      for (int k = 0; k < 50; ++k) {
        ASSERT_FALSE(c.step(moving_state<S>(k), ref, out).guard_acted());
      }
      const std::vector<S> before = estimates<S>(c);
      for (int k = 50; k < 60; ++k) {
        quadctl::EulerState<S> x = moving_state<S>(k);
        x.position.x() = S(100);  // a_x = −k_p 100 m/s²: far beyond tan(60°) g
        ASSERT_TRUE(c.step(x, ref, out).has(quadctl::StatusFlag::kReferenceTiltLimited));
        EXPECT_EQ(estimates<S>(c), before) << "step " << k;
      }
      // Unguarded, the same controller's estimates move again (after one step that re-arms the
      // observers' chain of samples).
      for (int k = 60; k < 62; ++k) c.step(moving_state<S>(k), ref, out);
      EXPECT_NE(estimates<S>(c), before);
    }
  }
}

// reset() forgets every estimate: after a learning flight, the estimates are back at (0, 1) and
// the next steps equal, bit for bit, those of a freshly built controller.
TYPED_TEST(EstimationTest, ResetClearsTheEstimates) {
  using S = TypeParam;
  const quadctl::TrajectorySample<S> ref;
  for (const ForceEstimation force : kForceModes<S>) {
    quadctl::StateTransformationController<S> used(
        quadctl::QuadrotorParameters<S>{}, all_on<S>(force, TorqueEstimation::kInertiaScale));
    quadctl::ControlOutput<S> out;
    for (int k = 0; k < 200; ++k) used.step(moving_state<S>(k), ref, out);
    EXPECT_NE(used.force_estimator().acceleration(), quadctl::Vector3<S>::Zero());
    used.reset();
    EXPECT_EQ(used.force_estimator().acceleration(), quadctl::Vector3<S>::Zero());
    EXPECT_EQ(used.force_estimator().thrust_scale(), S(1));
    EXPECT_EQ(used.angular_observer().estimate(), quadctl::Vector3<S>::Zero());
    EXPECT_EQ(used.angular_observer().effectiveness(), quadctl::Vector3<S>::Ones());
    quadctl::StateTransformationController<S> fresh(
        quadctl::QuadrotorParameters<S>{}, all_on<S>(force, TorqueEstimation::kInertiaScale));
    for (int k = 0; k < 20; ++k) {
      quadctl::ControlOutput<S> a;
      quadctl::ControlOutput<S> b;
      used.step(moving_state<S>(k), ref, a);
      fresh.step(moving_state<S>(k), ref, b);
      EXPECT_TRUE(bitwise_equal(a, b)) << "step " << k;
    }
    EXPECT_EQ(estimates<S>(used), estimates<S>(fresh));
  }
}

// A non-finite step does not poison the estimates: a NaN state, a NaN reference and a finite state
// whose command overflows (kNonFiniteCommand) leave a learned estimate bit for bit unchanged and
// finite, the next valid step is no error; and a controller that took those steps right after
// reset() then gives, step for step, the outputs of a fresh one (nothing of the bad steps was
// kept).
TYPED_TEST(EstimationTest, NonFiniteStepsDoNotPoisonTheEstimates) {
  using S = TypeParam;
  const quadctl::TrajectorySample<S> ref;
  quadctl::EulerState<S> nan_state = moving_state<S>(0);
  nan_state.velocity.y() = std::numeric_limits<S>::quiet_NaN();
  quadctl::TrajectorySample<S> nan_ref;
  nan_ref.position.x() = std::numeric_limits<S>::quiet_NaN();
  quadctl::EulerState<S> huge;
  huge.position.x() = std::numeric_limits<S>::max() / S(2);
  for (const ForceEstimation force : kForceModes<S>) {
    for (const TorqueEstimation torque :
         {TorqueEstimation::kObserver, TorqueEstimation::kInertiaScale}) {
      SCOPED_TRACE(::testing::Message() << "force " << static_cast<int>(force) << " torque "
                                        << static_cast<int>(torque));
      const ControllerConfig<S> config = all_on<S>(force, torque);
      quadctl::StateTransformationController<S> c(quadctl::QuadrotorParameters<S>{}, config);
      quadctl::ControlOutput<S> out;
      for (int k = 0; k < 100; ++k) c.step(moving_state<S>(k), ref, out);
      const std::vector<S> learned = estimates<S>(c);
      EXPECT_TRUE(c.step(nan_state, ref, out).has(quadctl::StatusFlag::kNonFiniteState));
      EXPECT_TRUE(
          c.step(moving_state<S>(100), nan_ref, out).has(quadctl::StatusFlag::kNonFiniteReference));
      EXPECT_TRUE(c.step(huge, ref, out).has(quadctl::StatusFlag::kNonFiniteCommand));
      EXPECT_EQ(estimates<S>(c), learned);
      for (const S v : learned) EXPECT_TRUE(std::isfinite(v));
      EXPECT_FALSE(c.step(moving_state<S>(101), ref, out).is_error());

      c.reset();
      c.step(nan_state, ref, out);
      c.step(huge, ref, out);
      c.step(moving_state<S>(0), nan_ref, out);
      quadctl::StateTransformationController<S> fresh(quadctl::QuadrotorParameters<S>{}, config);
      for (int k = 0; k < 20; ++k) {
        quadctl::ControlOutput<S> a;
        quadctl::ControlOutput<S> b;
        c.step(moving_state<S>(k), ref, a);
        fresh.step(moving_state<S>(k), ref, b);
        EXPECT_TRUE(bitwise_equal(a, b)) << "step " << k;
      }
    }
  }
}

// The estimators on their own, with synthetic samples (independent of the cascade):
// - observer: a velocity that grows by a dt per period under a thrust c e_z gives the residual
//   a − (c − g) e_z, which d̂ reaches as 1 − (1 − α)^k, α = 1 − e^{−L dt};
// - integral: d̂ = k_I dt Σ e exactly;
// - angular observer: a rate that grows by ω̇ dt with no torque and no rotation gives δ̂ → ω̇;
// - inertia scale: ω̇ = κ I⁻¹ τ with τ = I z/κ̂ for a reference z = 2 sin(1.885 t) rad/s² (the
//   instrument) gives κ̂ → κ (30 s, γ = 1/s);
// - every estimate stays within its bound for alternating huge samples, and a sample pair whose
//   difference overflows is dropped (the estimate keeps its value).
TYPED_TEST(EstimationTest, EstimatorsOnSyntheticSamples) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  const S dt = S(0.01);
  const S g = p.gravity;
  quadctl::EstimationConfig<S> e;
  const S rel = std::is_same<S, float>::value ? S(1e-4) : S(1e-10);
  {
    e.force = ForceEstimation::kObserver;
    quadctl::ForceEstimator<S> f(e, g, dt, false);
    const quadctl::Vector3<S> a(S(0.3), S(-0.2), S(0.5));
    const S c = S(9.5);
    quadctl::ForceSample<S> s;
    s.thrust_accel = c;
    const int n = 300;
    for (int k = 0; k <= n; ++k) {
      s.velocity = a * (dt * static_cast<S>(k));
      f.update(s);
    }
    const S alpha = S(1) - std::exp(-e.force_observer_bandwidth * dt);
    const S reached = S(1) - std::pow(S(1) - alpha, S(n));
    const quadctl::Vector3<S> residual(a.x(), a.y(), a.z() - (c - g));
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(f.acceleration()(i), reached * residual(i), S(20) * rel + rel * S(n));
  }
  {
    e.force = ForceEstimation::kIntegral;
    e.thrust_scale = true;
    quadctl::ForceEstimator<S> f(e, g, dt, true);
    quadctl::ForceSample<S> s;
    s.error = quadctl::Vector3<S>(S(0.1), S(-0.2), S(0.05));
    for (int k = 0; k < 10; ++k) f.update(s);
    const S step = e.integral_gain * dt * S(10);
    EXPECT_NEAR(f.acceleration().x(), step * S(0.1), rel);
    EXPECT_NEAR(f.acceleration().y(), step * S(-0.2), rel);
    EXPECT_EQ(f.acceleration().z(), S(0));  // read as the thrust scale θ̂ = 1 − d̂_z/g
    EXPECT_NEAR(f.thrust_scale(), S(1) - step * S(0.05) / g, rel);
    EXPECT_EQ(f.acceleration_rate(s.error).x(), e.integral_gain * s.error.x());
    EXPECT_EQ(f.acceleration_rate(s.error).z(), S(0));
  }
  {
    e.torque = TorqueEstimation::kObserver;
    quadctl::AngularDisturbanceObserver<S> o(e, p, dt);
    const quadctl::Vector3<S> accel(S(2), S(0), S(0));
    quadctl::AngularSample<S> s;
    const int n = 100;
    // A rate about x alone: ω × I ω = 0, so the residual is exactly the rate change.
    const quadctl::Vector3<S> x_only(accel.x(), S(0), S(0));
    for (int k = 0; k <= n; ++k) {
      s.body_rate = x_only * (dt * static_cast<S>(k));
      o.update(s);
    }
    const S alpha = S(1) - std::exp(-e.torque_observer_bandwidth * dt);
    EXPECT_NEAR(o.estimate().x(), (S(1) - std::pow(S(1) - alpha, S(n))) * accel.x(), S(100) * rel);
    EXPECT_NEAR(o.estimate().y(), S(0), S(100) * rel);
    const quadctl::Vector3<S> law(S(0.01), S(-0.02), S(0.001));
    const quadctl::Vector3<S> corrected = o.corrected(law);
    EXPECT_NEAR(corrected.x(), law.x() - p.inertia_xx * o.estimate().x(), rel);
  }
  {
    e.torque = TorqueEstimation::kInertiaScale;
    quadctl::AngularDisturbanceObserver<S> o(e, p, dt);
    const S kappa = S(1) / S(1.3);
    quadctl::AngularSample<S> s;
    S rate = S(0);
    for (int k = 0; k < 3000; ++k) {
      const S t = dt * static_cast<S>(k);
      s.body_rate = quadctl::Vector3<S>(rate, S(0), S(0));
      const S reference = S(2) * std::sin(S(1.885) * t);  // the instrument: the reference's
      s.reference_accel = quadctl::Vector3<S>(reference, S(0), S(0));
      s.torque = quadctl::Vector3<S>(p.inertia_xx * reference / o.effectiveness().x(), S(0), S(0));
      o.update(s);
      rate += dt * kappa * s.torque.x() / p.inertia_xx;  // the plant over the next period
    }
    EXPECT_NEAR(o.effectiveness().x(), kappa, S(1e-3) * kappa);
    EXPECT_EQ(o.effectiveness().y(), S(1));  // no excitation, no change
    EXPECT_EQ(o.estimate(), quadctl::Vector3<S>::Zero());
  }
  {
    e.force = ForceEstimation::kObserver;
    e.torque = TorqueEstimation::kObserver;
    quadctl::ForceEstimator<S> f(e, g, dt, true);
    quadctl::AngularDisturbanceObserver<S> o(e, p, dt);
    quadctl::ForceSample<S> fs;
    fs.thrust_accel = g;
    quadctl::AngularSample<S> as;
    for (int k = 0; k < 200; ++k) {
      const S sign = (k % 2 == 0) ? S(1) : S(-1);
      fs.velocity = quadctl::Vector3<S>::Constant(sign * S(1e6));
      as.body_rate = quadctl::Vector3<S>::Constant(sign * S(1e4));
      f.update(fs);
      o.update(as);
      ASSERT_TRUE(quadctl::all_finite(f.acceleration(), f.thrust_scale(), o.estimate()));
      ASSERT_LE(f.acceleration().cwiseAbs().maxCoeff(), e.max_acceleration_estimate);
      ASSERT_GE(f.thrust_scale(), S(1) - e.max_thrust_scale_error);
      ASSERT_LE(f.thrust_scale(), S(1) + e.max_thrust_scale_error);
      ASSERT_LE(o.estimate().cwiseAbs().maxCoeff(), e.max_angular_acceleration_estimate);
    }
    const quadctl::Vector3<S> kept = f.acceleration();
    const S kept_scale = f.thrust_scale();
    const quadctl::Vector3<S> kept_delta = o.estimate();
    const S max = std::numeric_limits<S>::max();
    fs.velocity = quadctl::Vector3<S>::Constant(max);
    as.body_rate = quadctl::Vector3<S>::Constant(max);
    f.update(fs);
    o.update(as);
    fs.velocity = quadctl::Vector3<S>::Constant(-max);  // (−max − max)/dt overflows
    as.body_rate = quadctl::Vector3<S>::Constant(-max);
    f.update(fs);
    o.update(as);
    EXPECT_EQ(f.acceleration(), kept);
    EXPECT_EQ(f.thrust_scale(), kept_scale);
    EXPECT_EQ(o.estimate(), kept_delta);
  }
}

// The defaults leave every estimate off: the paper's laws and figures are untouched (the
// hand-computed and paper tests check the figures themselves).
TYPED_TEST(EstimationTest, DefaultsAreOff) {
  using S = TypeParam;
  const ControllerConfig<S> c;
  EXPECT_EQ(c.estimation.force, ForceEstimation::kOff);
  EXPECT_EQ(c.estimation.torque, TorqueEstimation::kOff);
  EXPECT_FALSE(c.estimation.thrust_scale);
  EXPECT_FALSE(c.estimation.enabled());
  const ControllerConfig<S> flight = ControllerConfig<S>::for_flight();
  EXPECT_TRUE(flight.estimation.enabled());
  EXPECT_EQ(flight.torque_mapping, quadctl::TorqueMapping::kRigidBody);
  EXPECT_TRUE(quadctl::validate(flight).ok);
}

// ---------------------------------------------------------------------------------------------
// The flight preset's targets (circle2160, rigid body, dt 0.01 s, steady RMS t ≥ 10 s,
// StateTransformationController, ControllerConfig::for_flight()). Each bound is the target; the
// comment gives the figure measured when the preset was chosen (double).
// ---------------------------------------------------------------------------------------------

using FlightController = quadctl::StateTransformationController<double>;

template <class S = double>
Flight<S> preset_circle(const quadctl::ParameterErrors<S>& e, const quadctl::FaultConfig<S>& f) {
  return fly_circle<quadctl::StateTransformationController<S>>(ControllerConfig<S>::for_flight(), e,
                                                               f);
}

// Measured: 0.201 mm (double and float). Without estimation (defaults, kRigidBody) 0.111 mm.
TYPED_TEST(EstimationTest, PresetNominalWithinHalfAMillimetre) {
  using S = TypeParam;
  const Flight<S> run = preset_circle<S>(quadctl::ParameterErrors<S>{}, quadctl::FaultConfig<S>{});
  ASSERT_EQ(run.status, quadctl::SimulationStatus::kCompleted);
  EXPECT_LE(run.steady_rms, S(0.5e-3));
}

// Measured: mass +20 % 0.200 mm, −20 % 0.201 mm (without estimation 403, 402 mm).
TEST(FlightPresetTargets, MassErrorWithinFiveMillimetres) {
  for (const double e : {0.2, -0.2}) {
    const Flight<double> run = preset_circle(mass_error(e), quadctl::FaultConfig<double>{});
    ASSERT_EQ(run.status, quadctl::SimulationStatus::kCompleted) << e;
    EXPECT_LE(run.steady_rms, 5e-3) << e;
  }
}

// Measured: 0.247 mm (double and float; without estimation 159 mm).
TYPED_TEST(EstimationTest, PresetWindWithinFiveMillimetres) {
  using S = TypeParam;
  const Flight<S> run = preset_circle<S>(quadctl::ParameterErrors<S>{}, wind(S(0.5)));
  ASSERT_EQ(run.status, quadctl::SimulationStatus::kCompleted);
  EXPECT_LE(run.steady_rms, S(5e-3));
}

// Measured: ×1.3 0.342 mm, ×0.7 0.392 mm on every axis (without estimation 3.84, 3.83 mm).
TEST(FlightPresetTargets, InertiaErrorWithinTwoMillimetres) {
  for (const double e : {0.3, -0.3}) {
    const Flight<double> run = preset_circle(inertia_error(e), quadctl::FaultConfig<double>{});
    ASSERT_EQ(run.status, quadctl::SimulationStatus::kCompleted) << e;
    EXPECT_LE(run.steady_rms, 2e-3) << e;
  }
}

// Mass +20 %, wind 0.5 N, noise σ = (1 cm, 2 cm/s, 0.5°, 0.05 rad/s), rotor lag 30 ms up and
// down, seeds 0..19. Measured: median 6.07 mm, worst 7.41 mm, best 5.28 mm (without estimation
// 429 mm).
TEST(FlightPresetTargets, CombinedFaultsMedianWithinEightMillimetres) {
  std::vector<double> rms;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Flight<double> run = preset_circle(mass_error(0.2), combined_faults<double>(seed));
    ASSERT_EQ(run.status, quadctl::SimulationStatus::kCompleted) << seed;
    rms.push_back(run.steady_rms);
  }
  std::sort(rms.begin(), rms.end());
  EXPECT_LE(0.5 * (rms[9] + rms[10]), 8e-3);
}

// No divergence with 50 ms of latency (5 periods) or 120 ms of rotor lag. Measured: 2.32 mm and
// 5.26 mm; the preset first diverges at 7 periods and at 140 ms (the default configuration with
// kRigidBody at 5 periods and 85 ms). Bound: completed, and a steady RMS below 10 mm (a run near
// divergence oscillates at 20–100 mm).
TEST(FlightPresetTargets, NoDivergenceWithLatencyOrRotorLag) {
  quadctl::FaultConfig<double> latency;
  latency.latency_periods = 5;
  const Flight<double> a = preset_circle(quadctl::ParameterErrors<double>{}, latency);
  ASSERT_EQ(a.status, quadctl::SimulationStatus::kCompleted);
  EXPECT_LE(a.steady_rms, 10e-3);
  quadctl::FaultConfig<double> lag;
  lag.motors.time_constant_up = 0.12;
  lag.motors.time_constant_down = 0.12;
  const Flight<double> b = preset_circle(quadctl::ParameterErrors<double>{}, lag);
  ASSERT_EQ(b.status, quadctl::SimulationStatus::kCompleted);
  EXPECT_LE(b.steady_rms, 10e-3);
}

// From 80° of roll at rest at the origin, Hover reference at the origin: the position error is
// below 1 cm after 10 s. Measured: 9.2e-8 m (double), 1.2e-6 m (float); largest error on the way
// 1.25 m (the default configuration: 0.59 m; the softer attitude gains and kFlatness recover more
// slowly, the estimates are frozen while the guards act).
TYPED_TEST(EstimationTest, PresetRecoversFromEightyDegreesOfRoll) {
  using S = TypeParam;
  quadctl::StateTransformationController<S> c(quadctl::QuadrotorParameters<S>{},
                                              ControllerConfig<S>::for_flight());
  const Flight<S> run = hover_flight(c, quadctl::ParameterErrors<S>{}, quadctl::FaultConfig<S>{},
                                     S(10), quadctl::deg_to_rad(S(80)));
  ASSERT_EQ(run.status, quadctl::SimulationStatus::kCompleted);
  EXPECT_LT(run.final.position.norm(), S(0.01));
}

// The attitude estimate applies to the geometric SO(3) attitude law too. Measured with the preset
// on StateTransformationSo3Controller: inertia ×1.3 0.53 mm, ×0.7 0.64 mm (without estimation
// 3.83, 3.81 mm); bound the same 2 mm target.
TEST(FlightPresetTargets, InertiaErrorOnTheGeometricAttitudeLaw) {
  for (const double e : {0.3, -0.3}) {
    const Flight<double> run = fly_circle<quadctl::StateTransformationSo3Controller<double>>(
        ControllerConfig<double>::for_flight(), inertia_error(e), quadctl::FaultConfig<double>{});
    ASSERT_EQ(run.status, quadctl::SimulationStatus::kCompleted) << e;
    EXPECT_LE(run.steady_rms, 2e-3) << e;
  }
}

// ---------------------------------------------------------------------------------------------
// Validation of every new field.
// ---------------------------------------------------------------------------------------------

TYPED_TEST(EstimationTest, ValidationNamesEveryField) {
  using S = TypeParam;
  using Field = S quadctl::EstimationConfig<S>::*;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  struct Case {
    Field field;
    const char* name;
    bool below_one;  // must also lie below 1
  };
  const Case cases[] = {
      {&quadctl::EstimationConfig<S>::integral_gain, "estimation.integral_gain", false},
      {&quadctl::EstimationConfig<S>::force_observer_bandwidth,
       "estimation.force_observer_bandwidth", false},
      {&quadctl::EstimationConfig<S>::max_acceleration_estimate,
       "estimation.max_acceleration_estimate", false},
      {&quadctl::EstimationConfig<S>::max_thrust_scale_error, "estimation.max_thrust_scale_error",
       true},
      {&quadctl::EstimationConfig<S>::torque_observer_bandwidth,
       "estimation.torque_observer_bandwidth", false},
      {&quadctl::EstimationConfig<S>::inertia_adaptation_rate, "estimation.inertia_adaptation_rate",
       false},
      {&quadctl::EstimationConfig<S>::inertia_excitation, "estimation.inertia_excitation", false},
      {&quadctl::EstimationConfig<S>::max_inertia_scale_error, "estimation.max_inertia_scale_error",
       true},
      {&quadctl::EstimationConfig<S>::max_angular_acceleration_estimate,
       "estimation.max_angular_acceleration_estimate", false},
  };
  for (const Case& c : cases) {
    std::vector<S> bad = {S(0), S(-1), nan, inf, -inf};
    if (c.below_one) bad.push_back(S(1));
    for (const S v : bad) {
      SCOPED_TRACE(::testing::Message() << c.name << " = " << v);
      for (const bool on : {false, true}) {  // checked whether or not the estimate is on
        ControllerConfig<S> config = on ? ControllerConfig<S>::for_flight() : ControllerConfig<S>{};
        config.estimation.*(c.field) = v;
        const quadctl::Validation r = quadctl::validate(config);
        EXPECT_FALSE(r.ok);
        EXPECT_STREQ(r.field, c.name);
        quadctl::StateTransformationController<S> ctl(quadctl::QuadrotorParameters<S>{}, config);
        quadctl::ControlOutput<S> out;
        EXPECT_TRUE(ctl.step(quadctl::EulerState<S>{}, quadctl::TrajectorySample<S>{}, out)
                        .has(quadctl::StatusFlag::kInvalidConfiguration));
      }
    }
  }
  // Unknown enumerators.
  ControllerConfig<S> config;
  config.estimation.force = static_cast<ForceEstimation>(7);
  EXPECT_STREQ(quadctl::validate(config).field, "estimation.force");
  config = ControllerConfig<S>{};
  config.estimation.torque = static_cast<TorqueEstimation>(7);
  EXPECT_STREQ(quadctl::validate(config).field, "estimation.torque");
}

// Integral action: e⃛ + k_d ë + k_p ė + k_I e = 0 is Hurwitz iff k_I < k_p k_d (Routh). With the
// default gains k_p k_d = 5 · 4 = 20 for every loop: 19.9 passes, 20 fails; a smaller PD of the
// SAA (pd.kp = 1, pd.kd = 1: 1) or of the altitude (k1 = k2 = 0.5: 1.25 · 1 = 1.25) fails k_I = 2.
// Only checked when the integral is on.
TYPED_TEST(EstimationTest, IntegralGainWithinRouthHurwitz) {
  using S = TypeParam;
  ControllerConfig<S> config;
  config.estimation.force = ForceEstimation::kIntegral;
  config.estimation.integral_gain = S(19.9);
  EXPECT_TRUE(quadctl::validate(config).ok);
  config.estimation.integral_gain = S(20);
  EXPECT_STREQ(quadctl::validate(config).field, "estimation.integral_gain");
  config.estimation.force = ForceEstimation::kObserver;
  EXPECT_TRUE(quadctl::validate(config).ok);

  ControllerConfig<S> saa;
  saa.estimation.force = ForceEstimation::kIntegral;
  saa.pd.kp = S(1);
  saa.pd.kd = S(1);
  EXPECT_STREQ(quadctl::validate(saa).field, "estimation.integral_gain");
  ControllerConfig<S> alt;
  alt.estimation.force = ForceEstimation::kIntegral;
  alt.gains.k1 = alt.gains.k2 = S(0.5);
  EXPECT_STREQ(quadctl::validate(alt).field, "estimation.integral_gain");
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The flight preset through the Controller conformance suite (tests/conformance/): contract,
// hover fixed point, finite outputs for random and non-finite inputs (the estimates are exercised
// by 4000 steps of one instance), invalid parameters, reset(), the VehicleState step and circle720
// on the rigid body. Steady RMS bound 10 µm, as for the other exact laws (test_conformance.cpp):
// measured 0.97 µm (double), 1.38 µm (float).
// ---------------------------------------------------------------------------------------------

namespace {

template <class S>
struct FlightPresetCase {
  using Controller = quadctl::StateTransformationController<S>;
  using Scalar = S;
  static Controller make(const quadctl::QuadrotorParameters<S>& p) {
    return Controller(p, ControllerConfig<S>::for_flight());
  }
  static double steady_rms_bound() { return 1e-5; }
};
using FlightPresetCased = FlightPresetCase<double>;
using FlightPresetCasef = FlightPresetCase<float>;

}  // namespace

QUADCTL_CONTROLLER_CONFORMANCE_CASE(FlightPresetDouble, FlightPresetCased);
QUADCTL_CONTROLLER_CONFORMANCE_CASE(FlightPresetFloat, FlightPresetCasef);
