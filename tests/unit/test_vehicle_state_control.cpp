// The controllers fed from the vehicle state as an estimator gives it (position, velocity,
// body→world quaternion, body rate): circle2160 on the rigid-body plant is flown as well as
// from the Euler form, and bad quaternions give the documented fallback.
#include "unit/test_support.hpp"

#include <gtest/gtest.h>

#include <quadctl/quadctl.hpp>

#include <cmath>
#include <limits>
#include <type_traits>

namespace {

using quadctl::StatusFlag;

/// circle2160, rigid-body plant, dt 0.01 s: each period the plant's state is handed to the
/// controller as a VehicleState (quaternion + body rates). Returns the steady RMS error.
template <class Controller, class Config>
double fly_from_vehicle_state(const Config& config) {
  const quadctl::QuadrotorParametersd params;
  Controller controller(params, config);
  const quadctl::RigidBodyModeld plant(params);
  const auto circle = quadctl::AscendingCircle<double>::from_degrees(2160.0, 20.0, 1.0, 0.1, 0.0);
  quadctl::EulerStated start;
  start.position = quadctl::Vector3<double>(0.0, 1.0, 0.0);
  quadctl::RigidBodyStated x = quadctl::RigidBodyModeld::from_euler_state(start);
  const double dt = 0.01;
  double sum = 0.0;
  int count = 0;
  quadctl::ControlOutputd out;
  for (int k = 0; k < 2000; ++k) {
    quadctl::VehicleStated vehicle;
    EXPECT_TRUE(quadctl::from_rigid_body_state(x, vehicle).ok());
    controller.step(vehicle, circle.sample(dt * k), out);
    EXPECT_FALSE(out.status.is_error()) << k;
    const quadctl::PlantInput<double> in = quadctl::rotor_speeds_to_input(params, out.rotor_speed);
    x = quadctl::rk4_integrate(
        [&](double, const quadctl::RigidBodyStated& s) { return plant.derivative(s, in); }, dt * k,
        x, dt, 1);
    const double t = dt * (k + 1);
    if (t >= 10.0) {
      sum += (x.position - circle.sample(t).position).squaredNorm();
      ++count;
    }
  }
  return std::sqrt(sum / count);
}

TEST(VehicleStateControl, StateTransformationTracksCircle2160FromAQuaternion) {
  quadctl::ControllerConfigd config;
  config.torque_mapping = quadctl::TorqueMapping::kRigidBody;
  const double steady = fly_from_vehicle_state<quadctl::StateTransformationControllerd>(config);
  // The Euler-form run gives 0.111 mm (README's studies table); the conversion only rounds.
  EXPECT_LT(steady, 0.5e-3);
  EXPECT_NEAR(steady, 0.111e-3, 0.01e-3);
}

TEST(VehicleStateControl, GeometricTracksCircle2160FromAQuaternion) {
  const double steady =
      fly_from_vehicle_state<quadctl::GeometricControllerd>(quadctl::GeometricConfigd{});
  EXPECT_LT(steady, 0.5e-3);
}

template <class Scalar>
class VehicleStateStep : public ::testing::Test {};
TYPED_TEST_SUITE(VehicleStateStep, quadctl_test::Scalars, quadctl_test::ScalarName);

// The same physical state given both ways gives the same command (to rounding).
TYPED_TEST(VehicleStateStep, SameCommandAsTheEulerForm) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> params;
  quadctl::StateTransformationController<S> a(params, {});
  quadctl::StateTransformationController<S> b(params, {});
  quadctl::EulerState<S> euler_form;
  euler_form.position = quadctl::Vector3<S>(S(0.1), S(0.9), S(-0.2));
  euler_form.velocity = quadctl::Vector3<S>(S(0.3), S(-0.1), S(0.05));
  euler_form.euler = quadctl::Vector3<S>(S(0.2), S(-0.15), S(2.5));
  euler_form.euler_rate = quadctl::Vector3<S>(S(0.4), S(0.2), S(-0.3));
  quadctl::VehicleState<S> vehicle;
  ASSERT_TRUE(quadctl::to_vehicle_state(euler_form, vehicle).ok());
  const auto ref =
      quadctl::AscendingCircle<S>::from_degrees(S(2160), S(20), S(1), S(0.1), S(0)).sample(S(3));
  quadctl::ControlOutput<S> from_euler;
  quadctl::ControlOutput<S> from_vehicle;
  a.step(euler_form, ref, from_euler);
  b.step(vehicle, ref, from_vehicle);
  EXPECT_EQ(from_euler.status, from_vehicle.status);
  const S tol = std::is_same<S, float>::value ? S(2e-3) : S(1e-9);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(from_vehicle.requested_input(i), from_euler.requested_input(i),
                tol * (S(1) + std::abs(from_euler.requested_input(i))))
        << i;
  }
}

TYPED_TEST(VehicleStateStep, ZeroOrNonFiniteQuaternionGivesTheFallback) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> params;
  quadctl::GeometricController<S> geometric(params, {});
  quadctl::StateTransformationController<S> st(params, {});
  for (const Eigen::Quaternion<S>& q :
       {Eigen::Quaternion<S>(S(0), S(0), S(0), S(0)),
        Eigen::Quaternion<S>(std::numeric_limits<S>::quiet_NaN(), S(0), S(0), S(1))}) {
    quadctl::VehicleState<S> x;
    x.attitude = q;
    quadctl::ControlOutput<S> out;
    st.step(x, quadctl::Hover<S>{}.sample(S(0)), out);
    EXPECT_TRUE(out.status.has(StatusFlag::kNonFiniteState));
    EXPECT_TRUE(out.is_finite());
    EXPECT_NEAR(out.requested_input(0), params.mass * params.gravity, S(1e-5));
    geometric.step(x, quadctl::Hover<S>{}.sample(S(0)), out);
    EXPECT_TRUE(out.status.has(StatusFlag::kNonFiniteState));
    EXPECT_TRUE(out.is_finite());
  }
  // An invalid configuration still takes precedence: motors off.
  quadctl::QuadrotorParameters<S> bad = params;
  bad.mass = S(-1);
  quadctl::StateTransformationController<S> off(bad, {});
  quadctl::VehicleState<S> x;
  x.attitude = Eigen::Quaternion<S>(S(0), S(0), S(0), S(0));
  quadctl::ControlOutput<S> out;
  off.step(x, quadctl::Hover<S>{}.sample(S(0)), out);
  EXPECT_TRUE(out.status.has(StatusFlag::kInvalidConfiguration));
  EXPECT_TRUE(out.rotor_speed.isZero());
}

}  // namespace
