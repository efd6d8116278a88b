// The attitude laws as policies of the cascade (control/attitude/), and the flatness option of
// the reference-angle derivatives, each against an independent computation:
// - GeometricSo3Attitude: e_R of a known rotation error (sin α · axis, by Eigen's AngleAxis);
//   its torque, applied to the rigid-body model, gives the body acceleration that the reference
//   attitude's own motion has (ω̇_d = W Θ̈_d + Ẇ Θ̇_d, from central differences of W(Θ_d(t))
//   Θ̇_d(t) along a smooth Θ_d(t)); the gains matched to the Euler law's poles.
// - ReferenceDerivatives::kFlatness: on the reference (zero tracking errors) the reference angles
//   are functions of time alone, and their derivatives equal central differences of the
//   reference angles along the trajectory, whatever the attitude (the analytic option, which uses
//   the model's predicted acceleration, does not when the attitude is not the reference one).
// - Closed loop: the cascade with the SO(3) law tracks circle2160 on the rigid body.
#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/control/cascade_controller.hpp>
#include <quadctl/model/rigid_body_model.hpp>
#include <quadctl/simulation/closed_loop.hpp>
#include <quadctl/simulation/tracking_metrics.hpp>
#include <quadctl/trajectory/ascending_circle.hpp>

#include <Eigen/Geometry>

#include <cmath>

namespace {

using quadctl::AttitudeReference;
using quadctl::BacksteppingTerms;
using quadctl::ControllerConfig;
using quadctl::ControlOutput;
using quadctl::EulerState;
using quadctl::EulerTrig;
using quadctl::GeometricSo3Attitude;
using quadctl::QuadrotorParameters;
using quadctl::Vector3;

using quadctl_test::ScalarName;
using quadctl_test::Scalars;

template <class S>
class So3AttitudeLaw : public ::testing::Test {};
TYPED_TEST_SUITE(So3AttitudeLaw, Scalars, ScalarName);

// A rotation error of angle α about a unit axis a: e_R = sin α · a (Lee et al. 2010), with the
// rotation built by Eigen, not by the library.
TYPED_TEST(So3AttitudeLaw, AttitudeErrorIsSineOfTheAngleAboutTheAxis) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  const ControllerConfig<S> c;
  const GeometricSo3Attitude::Constants<S> k(p, c);
  const Vector3<S> euler_d(S(0.1), S(-0.2), S(0.3));
  const Eigen::Matrix<S, 3, 3> rd = quadctl_test::zyx_angle_axis(euler_d);
  const Vector3<S> axis = Vector3<S>(S(1), S(2), S(-2)).normalized();
  const S alpha = S(0.4);
  // R = R_d exp(α â): the error axis is a in the body frame.
  const Eigen::Matrix<S, 3, 3> r = rd * Eigen::AngleAxis<S>(alpha, axis).toRotationMatrix();
  const Vector3<S> zero = Vector3<S>::Zero();
  const quadctl::AttitudeCommand<S> out =
      quadctl::geometric_so3_moment<S>(r, zero, rd, zero, zero, k.inertia, S(0), k.kr, k.kw);
  const S tol = S(20) * quadctl_test::eps<S>();
  EXPECT_NEAR(out.attitude_error.x(), std::sin(alpha) * axis.x(), tol);
  EXPECT_NEAR(out.attitude_error.y(), std::sin(alpha) * axis.y(), tol);
  EXPECT_NEAR(out.attitude_error.z(), std::sin(alpha) * axis.z(), tol);
  // At rest the moment is −k_R e_R.
  EXPECT_NEAR(out.torque.x(), -k.kr.x() * std::sin(alpha) * axis.x(), S(1e3) * tol * k.kr.x());
}

// Gains matched to the Euler backstepping per axis: k_R = (1 + k_a k_b) J, k_Ω = (k_a + k_b) J.
TYPED_TEST(So3AttitudeLaw, GainsMatchTheEulerLawsPoles) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  ControllerConfig<S> c;
  c.gains.k7 = S(3);
  c.gains.k8 = S(5);
  c.gains.k9 = S(7);
  c.gains.k10 = S(2);
  c.gains.k11 = S(4);
  c.gains.k12 = S(6);
  const GeometricSo3Attitude::Constants<S> k(p, c);
  EXPECT_EQ(k.kr.x(), S(16) * p.inertia_xx);
  EXPECT_EQ(k.kw.x(), S(8) * p.inertia_xx);
  EXPECT_EQ(k.kr.y(), S(15) * p.inertia_yy);
  EXPECT_EQ(k.kw.y(), S(9) * p.inertia_yy);
  EXPECT_EQ(k.kr.z(), S(25) * p.inertia_zz);
  EXPECT_EQ(k.kw.z(), S(10) * p.inertia_zz);
}

/// A smooth reference attitude Θ_d(t) with its derivatives (by hand).
template <class S>
AttitudeReference<S> smooth_reference(S t) {
  const Vector3<S> a(S(0.3), S(-0.25), S(0.8));
  const Vector3<S> w(S(1.3), S(0.9), S(0.5));
  AttitudeReference<S> r;
  for (int i = 0; i < 3; ++i) {
    r.euler(i) = a(i) * std::sin(w(i) * t);
    r.euler_rate(i) = a(i) * w(i) * std::cos(w(i) * t);
    r.euler_accel(i) = -a(i) * w(i) * w(i) * std::sin(w(i) * t);
  }
  return r;
}

// With the state on the reference (Θ = Θ_d, Θ̇ = Θ̇_d) the errors vanish and the torque, put into
// the rigid body, gives ω̇ = d/dt [W(Θ_d) Θ̇_d]: the feed-forward inverts eq. (2) exactly. The
// derivative is taken by central differences (double only: the check needs the digits).
TEST(So3AttitudeLawDouble, OnTheReferenceTheTorqueGivesTheReferencesBodyAcceleration) {
  using S = double;
  QuadrotorParameters<S> p;
  const ControllerConfig<S> c;
  const GeometricSo3Attitude::Constants<S> k(p, c);
  const quadctl::RigidBodyModel<S> body(p);
  const S omega_r = 35.0;
  for (const S t : {0.0, 0.7, 1.9, 3.4}) {
    const AttitudeReference<S> ref = smooth_reference(t);
    EulerState<S> x;
    x.euler = ref.euler;
    x.euler_rate = ref.euler_rate;
    const EulerTrig<S> trig(x.euler);
    const BacksteppingTerms<S> unused{0.0, 0.0, 0.0};
    const quadctl::AttitudeCommand<S> cmd =
        GeometricSo3Attitude::torque(c, k, p, x, trig, ref, unused, omega_r);
    EXPECT_LT(cmd.attitude_error.norm(), 1e-15);
    EXPECT_LT(cmd.rate_error.norm(), 1e-14);
    quadctl::PlantInput<S> in;
    in.u << p.mass * p.gravity, cmd.torque.x(), cmd.torque.y(), cmd.torque.z();
    in.omega_r = omega_r;
    const quadctl::RigidBodyState<S> dx = body.derivative(quadctl::to_rigid_body_state(x), in);
    const S h = 1e-5;
    auto body_rate = [](S tau) {
      const AttitudeReference<S> r = smooth_reference(tau);
      return Vector3<S>(quadctl::body_rate_matrix(EulerTrig<S>(r.euler)) * r.euler_rate);
    };
    const Vector3<S> expected = (body_rate(t + h) - body_rate(t - h)) / (2.0 * h);
    // Central difference: error ~ h² |ω⃛| / 6 ≈ 1e-10, plus rounding ~ eps / h ≈ 1e-11.
    EXPECT_LT((dx.body_rate - expected).norm(), 1e-8) << "t = " << t;
  }
}

template <class S>
class FlatnessDerivatives : public ::testing::Test {};
TYPED_TEST_SUITE(FlatnessDerivatives, Scalars, ScalarName);

/// The state on the reference at t (position and velocity), with the given attitude at rest.
template <class S>
EulerState<S> on_reference(const quadctl::TrajectorySample<S>& r, const Vector3<S>& euler) {
  EulerState<S> x;
  x.position = r.position;
  x.velocity = r.velocity;
  x.euler = euler;
  return x;
}

// Zero errors: the reference angles are functions of time only (a = P̈_d, ũ1 = g + z̈_d, yaw 0),
// so their derivatives are central differences along the trajectory. The flatness option matches
// them at a level and at a tilted attitude; the analytic option, whose prediction R e_z u1/m
// assumes the current attitude, does not at the level one.
TYPED_TEST(FlatnessDerivatives, EqualCentralDifferencesOfTheReferenceAnglesOnTheReference) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  const auto circle = quadctl::AscendingCircle<S>::from_degrees(S(2160), S(20), S(1), S(0.1), S(0));
  ControllerConfig<S> flat_config;
  flat_config.derivatives = quadctl::ReferenceDerivatives::kFlatness;
  ControllerConfig<S> analytic_config;
  const S t = S(5.3);
  const S h = std::is_same<S, float>::value ? S(2e-3) : S(1e-5);
  auto angles = [&](S tau, const Vector3<S>& euler) {
    quadctl::StateTransformationController<S> ctl(p, flat_config);
    ControlOutput<S> out;
    ctl.step(on_reference(circle.sample(tau), euler), circle.sample(tau), out);
    return Vector3<S>(out.reference_euler);
  };
  for (const Vector3<S>& euler : {Vector3<S>::Zero().eval(), Vector3<S>(S(0.3), S(-0.4), S(0))}) {
    quadctl::StateTransformationController<S> flat(p, flat_config);
    ControlOutput<S> out;
    flat.step(on_reference(circle.sample(t), euler), circle.sample(t), out);
    const Vector3<S> rate_fd = (angles(t + h, euler) - angles(t - h, euler)) / (S(2) * h);
    const Vector3<S> accel_fd =
        (angles(t + h, euler) - S(2) * angles(t, euler) + angles(t - h, euler)) / (h * h);
    // Truncation ~ h² × (the angles' 3rd/4th derivatives, ~ (ω = 6π/10 s⁻¹)^k × 0.5 rad);
    // rounding ~ eps/h (rate) and eps/h² (accel). float: 2e-3, 0.3 rad/s²; double: 1e-8, 1e-3.
    const S rate_tol = std::is_same<S, float>::value ? S(2e-3) : S(1e-8);
    const S accel_tol = std::is_same<S, float>::value ? S(0.3) : S(1e-3);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(out.reference_euler_rate(i), rate_fd(i), rate_tol) << i;
      EXPECT_NEAR(out.reference_euler_accel(i), accel_fd(i), accel_tol) << i;
    }
  }
  // The analytic option predicts the acceleration of the level attitude (none horizontally), so
  // its derivatives differ by far more than the tolerance there.
  quadctl::StateTransformationController<S> analytic(p, analytic_config);
  ControlOutput<S> out;
  const Vector3<S> level = Vector3<S>::Zero();
  analytic.step(on_reference(circle.sample(t), level), circle.sample(t), out);
  const Vector3<S> rate_fd = (angles(t + h, level) - angles(t - h, level)) / (S(2) * h);
  EXPECT_GT((out.reference_euler_rate.template head<2>() - rate_fd.template head<2>()).norm(),
            S(0.1));
}

template <class Controller>
double steady_rms_on_rigid_body(const typename Controller::Config& config) {
  const QuadrotorParameters<double> p;
  Controller ctl(p, config);
  const quadctl::RigidBodyModel<double> plant(p);
  const auto circle = quadctl::AscendingCircle<double>::from_degrees(2160, 20, 1, 0.1, 0);
  EulerState<double> start;
  start.position = Vector3<double>(0, 1, 0);
  auto state = quadctl::to_rigid_body_state(start);
  quadctl::TrackingMetrics<double> metrics(20.0);
  const auto result = quadctl::simulate(plant, ctl, circle, state,
                                        quadctl::SimulationConfig<double>{}, [&](const auto& s) {
                                          metrics.add(s);
                                          return true;
                                        });
  EXPECT_EQ(result.status, quadctl::SimulationStatus::kCompleted);
  return metrics.summary().steady_rms_error_m;
}

// Measured 0.12 mm (the Euler law with the rigid-body torque map: 0.11 mm; the SE(3)
// controller: 0.13 mm): 1 mm is the acceptance bound of a controller on circle2160.
TEST(So3AttitudeLawClosedLoop, TracksCircle2160OnTheRigidBody) {
  const double rms = steady_rms_on_rigid_body<quadctl::StateTransformationSo3Controllerd>(
      ControllerConfig<double>{});
  EXPECT_LT(rms, 1e-3);
  EXPECT_GT(rms, 0.0);
}

// The flatness option on the rigid body: the feed-forward misses the feedback's derivatives in
// the start-up transient only; measured steady RMS well below 1 mm.
TEST(FlatnessDerivativesClosedLoop, TracksCircle2160OnTheRigidBody) {
  ControllerConfig<double> c;
  c.derivatives = quadctl::ReferenceDerivatives::kFlatness;
  c.torque_mapping = quadctl::TorqueMapping::kRigidBody;
  const double rms = steady_rms_on_rigid_body<quadctl::StateTransformationControllerd>(c);
  EXPECT_LT(rms, 1e-3);
}

}  // namespace
