// The controllers' rotor stage (vehicle/rotor_mixer.hpp) and the X frame in closed loop, each
// against an independent computation:
// - two implementations of the "+" mixer agree: the closed form of vehicle/rotor_map.hpp
//   (PlusRotorMixer) and the general zonotope allocator on plus_layout (LayoutRotorMixer), on
//   random requests inside and far outside what the rotors give;
// - X frame by hand: a pure roll torque speeds up the rotors on the +y side, a pure pitch torque
//   those at −x, a positive yaw torque the clockwise ones, each by the amount E Ω² = u gives;
// - a layout the allocator cannot use is an invalid configuration of the controller (motors off);
// - closed loop: circle2160 on the rigid body, the controller fed from the vehicle state
//   (quaternion and body rate), X mixer on an X plant: the steady error is that of the "+"
//   (the bound 0.5 mm); the same X controller on a "+" plant does not track, which
//   shows that the plant really turns speeds into wrench through its own frame;
// - measured rotor speeds: the geometric law's gyroscopic term ω × J_r Ω_r e_z changes by
//   J_r Ω_r (ω_y, −ω_x, 0) with Ω_r = Σ spin_i Ω_i of the X layout, computed here by hand.
#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/control/cascade_controller.hpp>
#include <quadctl/control/geometric_controller.hpp>
#include <quadctl/geometry/vehicle_state.hpp>
#include <quadctl/model/rigid_body_model.hpp>
#include <quadctl/paper/scenarios.hpp>
#include <quadctl/paper/small_angle_law.hpp>
#include <quadctl/simulation/closed_loop.hpp>
#include <quadctl/simulation/tracking_metrics.hpp>
#include <quadctl/vehicle/rotor_layout.hpp>
#include <quadctl/vehicle/rotor_mixer.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace {

using quadctl::LayoutRotorMixer;
using quadctl::PlusRotorMixer;
using quadctl::QuadrotorFrame;
using quadctl::StatusFlag;
using quadctl::Vector3;
using quadctl::Vector4;
using quadctl_test::ScalarName;
using quadctl_test::Scalars;

static_assert(quadctl::is_rotor_mixer<PlusRotorMixer<double>, double>::value, "contract");
static_assert(quadctl::is_rotor_mixer<LayoutRotorMixer<float>, float>::value, "contract");
static_assert(!quadctl::is_rotor_mixer<quadctl::RotorAllocator<double, 4>, double>::value,
              "an allocator is not a mixer (no kName, mix or input)");
static_assert(!quadctl::is_rotor_mixer<PlusRotorMixer<double>, float>::value,
              "a mixer is for its own scalar");

template <class S>
class RotorMixerTest : public ::testing::Test {};
TYPED_TEST_SUITE(RotorMixerTest, Scalars, ScalarName);

// The closed form and the zonotope allocator are independent implementations of the same
// priorities (roll/pitch, thrust, yaw). Requests up to ±3× the range of every axis: inside, the
// same speeds to rounding and no flag; outside, the same speeds and the same flags (the
// allocator's tolerance band, 32 ε of an axis range, is far below the margins drawn here).
TYPED_TEST(RotorMixerTest, PlusClosedFormAndAllocatorAgree) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  const PlusRotorMixer<S> closed(p);
  const LayoutRotorMixer<S> general(p, quadctl::plus_layout(p));
  ASSERT_TRUE(general.validation().ok) << general.validation().field;
  const S max_thrust = p.max_thrust();
  const S max_roll = p.arm_length * p.thrust_factor * p.max_rotor_speed * p.max_rotor_speed;
  const S max_yaw = S(2) * p.drag_factor * p.max_rotor_speed * p.max_rotor_speed;
  std::mt19937 rng(20261218);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double tol = std::is_same<S, float>::value ? 2e-3 : 1e-8;  // [rad/s] of ~900 rad/s
  int saturated = 0;
  for (int i = 0; i < 4000; ++i) {
    const double scale = i < 2000 ? 0.3 : 3.0;
    const Vector4<S> u(static_cast<S>((0.5 + 0.5 * unit(rng) * scale)) * max_thrust,
                       static_cast<S>(unit(rng) * scale) * max_roll,
                       static_cast<S>(unit(rng) * scale) * max_roll,
                       static_cast<S>(unit(rng) * scale) * max_yaw);
    const quadctl::RotorCommand<S> a = closed.mix(p, u);
    const quadctl::RotorCommand<S> b = general.mix(p, u);
    for (int r = 0; r < 4; ++r) {
      EXPECT_NEAR(static_cast<double>(a.speed(r)), static_cast<double>(b.speed(r)), tol)
          << "request " << u.transpose() << " rotor " << r;
    }
    // Away from the tolerance band the flags agree; near it only the rotor map flags.
    const Vector4<S> da = a.achieved.u - u;
    const bool clearly = da.cwiseAbs().maxCoeff() > S(1e-3) * max_thrust || da.isZero(S(0));
    if (clearly) {
      EXPECT_EQ(a.status.bits(), b.status.bits()) << "request " << u.transpose();
    }
    if (!a.status.ok()) ++saturated;
  }
  EXPECT_GT(saturated, 1000) << "the far requests must exercise the saturation";
}

// X frame (PX4 numbering: 1 front right CCW, 2 rear left CCW, 3 front left CW, 4 rear right CW;
// rotors at (±l/√2, ±l/√2)). From hover, by hand with E of the convention block:
// u2 = (l/√2) b (−Ω1² + Ω2² + Ω3² − Ω4²): a positive roll torque δ raises the squared speeds of
// the +y rotors 2 and 3 by δ / (4 (l/√2) b) and lowers 1 and 4 by as much; u3 = (l/√2) b (−Ω1² +
// Ω2² − Ω3² + Ω4²) (−x b_i Ω²): the −x rotors 2 and 4 for pitch; u4 = d (−Ω1² − Ω2² + Ω3² + Ω4²):
// the clockwise rotors 3 and 4 for a positive yaw torque.
TYPED_TEST(RotorMixerTest, XFrameByHand) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  const LayoutRotorMixer<S> x(p, quadctl::x_layout(p));
  ASSERT_TRUE(x.validation().ok);
  const double b = static_cast<double>(p.thrust_factor);
  const double d = static_cast<double>(p.drag_factor);
  const double arm = static_cast<double>(p.arm_length) / std::sqrt(2.0);
  const double hover = static_cast<double>(p.mass * p.gravity);
  const double w0 = hover / (4.0 * b);  // hover squared speed
  const double rel = std::is_same<S, float>::value ? 2e-5 : 1e-11;
  struct Case {
    Vector4<double> u;
    Vector4<double> sign;  // ±1 per rotor: the change of Ω_i² is sign_i δ
    double delta;
  };
  const double tau = 0.05;  // [N m], well inside the limits
  const Case cases[] = {
      {Vector4<double>(hover, tau, 0, 0), Vector4<double>(-1, 1, 1, -1), tau / (4 * arm * b)},
      {Vector4<double>(hover, 0, tau, 0), Vector4<double>(-1, 1, -1, 1), tau / (4 * arm * b)},
      {Vector4<double>(hover, 0, 0, 0.01), Vector4<double>(-1, -1, 1, 1), 0.01 / (4 * d)},
  };
  for (const Case& c : cases) {
    const Vector4<S> request = c.u.template cast<S>();
    const quadctl::RotorCommand<S> cmd = x.mix(p, request);
    EXPECT_TRUE(cmd.status.ok()) << cmd.status.bits();
    for (int r = 0; r < 4; ++r) {
      const double expected = std::sqrt(w0 + c.sign(r) * c.delta);
      EXPECT_NEAR(static_cast<double>(cmd.speed(r)), expected, rel * expected * 10)
          << "request " << c.u.transpose() << " rotor " << r + 1;
    }
    // The forward map gives the request back, and Ωr = Ω1 + Ω2 − Ω3 − Ω4.
    const quadctl::PlantInput<S> back = x.input(p, cmd.speed);
    EXPECT_LT((back.u.template cast<double>() - c.u).norm(), rel * hover * 10);
    EXPECT_NEAR(static_cast<double>(back.omega_r),
                static_cast<double>(cmd.speed(0) + cmd.speed(1) - cmd.speed(2) - cmd.speed(3)),
                rel * 1e3);
  }
}

// A layout whose rotors all spin the same way has no yaw authority (rank 3): the controller built
// with it is an invalid configuration, and a step gives motors off.
TEST(RotorMixerController, UnusableLayoutIsAnInvalidConfiguration) {
  const quadctl::QuadrotorParametersd p;
  quadctl::RotorLayout<double, 4> layout = quadctl::x_layout(p);
  for (auto& r : layout.rotor) r.spin = 1;
  const quadctl::StateTransformationController<double, LayoutRotorMixer<double>> c0(
      p, quadctl::ControllerConfigd{}, layout);
  quadctl::StateTransformationController<double, LayoutRotorMixer<double>> c = c0;
  EXPECT_FALSE(c.validation().ok);
  quadctl::ControlOutputd out;
  const quadctl::EulerStated x;
  quadctl::TrajectorySampled ref;
  const quadctl::Status s = c.step(x, ref, out);
  EXPECT_TRUE(s.has(StatusFlag::kInvalidConfiguration));
  EXPECT_EQ(out.rotor_speed, Vector4<double>::Zero());
  quadctl::GeometricController<double, LayoutRotorMixer<double>> g(p, quadctl::GeometricConfigd{},
                                                                   layout);
  EXPECT_FALSE(g.validation().ok);
  EXPECT_TRUE(g.step(x, ref, out).has(StatusFlag::kInvalidConfiguration));
}

/// Feeds the controller the state as an estimator gives it: VehicleState (quaternion, body rate)
/// from the simulation's Euler state, through the library's conversion.
template <class C>
class FromVehicleState {
 public:
  explicit FromVehicleState(C c) : c_(c) {}
  quadctl::Status step(const quadctl::EulerStated& x, const quadctl::TrajectorySampled& ref,
                       quadctl::ControlOutputd& out) noexcept {
    quadctl::VehicleState<double> v;
    quadctl::to_vehicle_state(x, v);
    return c_.step(v, ref, out);
  }
  quadctl::Status step(const quadctl::VehicleState<double>& x,
                       const quadctl::TrajectorySampled& ref,
                       quadctl::ControlOutputd& out) noexcept {
    return c_.step(x, ref, out);
  }
  void reset() noexcept { c_.reset(); }
  double control_period() const noexcept { return c_.control_period(); }
  quadctl::Validation validation() const noexcept { return c_.validation(); }
  static const char* name() noexcept { return C::name(); }

 private:
  C c_;
};

template <class C>
quadctl::TrackingSummary<double> fly_circle2160(C controller, QuadrotorFrame plant_frame,
                                                quadctl::SimulationStatus& status) {
  const quadctl::QuadrotorParametersd p;
  const quadctl::RigidBodyModeld plant(p);
  const auto scenario = quadctl::circle2160<double>();
  auto state = quadctl::to_rigid_body_state(scenario.start);
  quadctl::SimulationConfig<double> timing;
  timing.duration = scenario.duration;
  timing.rotor_frame = plant_frame;
  quadctl::TrackingMetrics<double> metrics(scenario.duration);
  FromVehicleState<C> fed(controller);
  status = quadctl::simulate(plant, fed, scenario.trajectory, state, timing, [&](const auto& s) {
             metrics.add(s);
             return true;
           }).status;
  return metrics.summary();
}

// circle2160 on the rigid body, fed from the vehicle state. Measured (this test prints them):
// the state transformation 0.1110 mm on "+" and 0.1110 mm on X (the wrench is the same, the
// rotor speeds differ), geometric on X 0.1298 mm. Bounds: 0.5 mm, and X within 5 % of "+". The X
// controller on a "+" plant (torques mixed 45° off, Ωr of the wrong rotors) is far off (measured:
// it leaves the Euler domain): it must fail or miss by more than 10× the X figure.
TEST(XFrameClosedLoop, TracksCircle2160FromTheVehicleStateAsWellAsPlus) {
  const quadctl::QuadrotorParametersd p;
  quadctl::ControllerConfigd c;
  c.torque_mapping = quadctl::TorqueMapping::kRigidBody;
  using StPlus = quadctl::StateTransformationControllerd;
  using StX = quadctl::StateTransformationController<double, LayoutRotorMixer<double>>;
  using GeoX = quadctl::GeometricController<double, LayoutRotorMixer<double>>;
  quadctl::SimulationStatus status_plus{};
  quadctl::SimulationStatus status_x{};
  quadctl::SimulationStatus status_geo{};
  quadctl::SimulationStatus status_wrong{};
  const auto plus = fly_circle2160(StPlus(p, c), QuadrotorFrame::kPlus, status_plus);
  const auto x = fly_circle2160(StX(p, c, quadctl::x_layout(p)), QuadrotorFrame::kX, status_x);
  const auto geo = fly_circle2160(GeoX(p, quadctl::GeometricConfigd{}, quadctl::x_layout(p)),
                                  QuadrotorFrame::kX, status_geo);
  const auto wrong =
      fly_circle2160(StX(p, c, quadctl::x_layout(p)), QuadrotorFrame::kPlus, status_wrong);
  std::printf(
      "circle2160 from the vehicle state, steady RMS: ST plus %.4f mm, ST X %.4f mm, geometric X "
      "%.4f mm; X controller on a plus plant: %s, %.1f mm\n",
      plus.steady_rms_error_m * 1e3, x.steady_rms_error_m * 1e3, geo.steady_rms_error_m * 1e3,
      quadctl::to_string(status_wrong), wrong.steady_rms_error_m * 1e3);
  ASSERT_EQ(status_plus, quadctl::SimulationStatus::kCompleted);
  ASSERT_EQ(status_x, quadctl::SimulationStatus::kCompleted);
  ASSERT_EQ(status_geo, quadctl::SimulationStatus::kCompleted);
  EXPECT_EQ(x.error_steps, 0);
  EXPECT_LT(x.steady_rms_error_m, 0.5e-3);
  EXPECT_LT(geo.steady_rms_error_m, 0.5e-3);
  EXPECT_NEAR(x.steady_rms_error_m, plus.steady_rms_error_m, 0.05 * plus.steady_rms_error_m);
  EXPECT_TRUE(status_wrong != quadctl::SimulationStatus::kCompleted ||
              wrong.steady_rms_error_m > 10 * x.steady_rms_error_m);
}

// Measured rotor speeds feed Ωr. The geometric law's moment holds + ω × (J ω + J_r Ω_r e_z)
// (Lee et al. 2010 with the rotors' momentum), so between Ω_r = 0 (a fresh controller: no
// previous command) and the measured Ω_r the moment changes by J_r Ω_r (ω × e_z) =
// J_r Ω_r (ω_y, −ω_x, 0). X layout: Ω_r = Ω1 + Ω2 − Ω3 − Ω4, by hand 500 + 510 − 480 − 470 = 60.
TEST(MeasuredRotorSpeed, FeedsTheGyroscopicTermThroughTheLayoutsSpins) {
  const quadctl::QuadrotorParametersd p;
  using GeoX = quadctl::GeometricController<double, LayoutRotorMixer<double>>;
  const GeoX fresh(p, quadctl::GeometricConfigd{}, quadctl::x_layout(p));
  quadctl::EulerStated x;
  x.euler = Vector3<double>(0.05, -0.03, 0.2);
  x.euler_rate = Vector3<double>(0.4, -0.7, 0.1);
  quadctl::TrajectorySampled ref;
  ref.position = Vector3<double>(0.01, 0.0, 0.0);
  quadctl::ControlOutputd a;
  quadctl::ControlOutputd b;
  GeoX c0 = fresh;
  ASSERT_TRUE(c0.step(x, ref, a).ok());
  GeoX c1 = fresh;
  EXPECT_TRUE(c1.set_measured_rotor_speed(Vector4<double>(500, 510, 480, 470)).ok());
  ASSERT_TRUE(c1.step(x, ref, b).ok());
  const Vector3<double> omega =
      quadctl::body_rate_matrix(quadctl::EulerTrig<double>(x.euler)) * x.euler_rate;
  const Vector3<double> expected =
      p.rotor_inertia * 60.0 * Vector3<double>(omega.y(), -omega.x(), 0);
  const Vector3<double> change = b.requested_input.tail<3>() - a.requested_input.tail<3>();
  EXPECT_LT((change - expected).norm(), 1e-12)
      << change.transpose() << " vs " << expected.transpose();
  EXPECT_GT(expected.norm(), 1e-3) << "the case must have a visible gyroscopic term";
  // Bad measurements are refused and change nothing.
  GeoX c2 = fresh;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(c2.set_measured_rotor_speed(Vector4<double>(500, nan, 480, 470))
                  .has(StatusFlag::kNonFiniteState));
  EXPECT_TRUE(c2.set_measured_rotor_speed(Vector4<double>(500, -1, 480, 470))
                  .has(StatusFlag::kInvalidConfiguration));
  quadctl::ControlOutputd d;
  ASSERT_TRUE(c2.step(x, ref, d).ok());
  EXPECT_EQ(d.requested_input, a.requested_input);
  // The cascade takes them the same way (its Euler torque mapping has the term too); "+" spins:
  // Ω_r = −450 + 520 − 480 + 530 = 120 (the X case's speeds give 0 on "+").
  quadctl::ControllerConfigd cc;
  cc.torque_mapping = quadctl::TorqueMapping::kRigidBody;
  quadctl::StateTransformationControllerd s0(p, cc);
  quadctl::StateTransformationControllerd s1(p, cc);
  EXPECT_TRUE(s1.set_measured_rotor_speed(Vector4<double>(450, 520, 480, 530)).ok());
  quadctl::ControlOutputd e;
  quadctl::ControlOutputd f;
  ASSERT_FALSE(s0.step(x, ref, e).is_error());
  ASSERT_FALSE(s1.step(x, ref, f).is_error());
  EXPECT_GT((f.requested_input - e.requested_input).norm(), 1e-4);
}

}  // namespace
