// The geometric SE(3) controller (control/geometric_controller.hpp, Lee, Leok & McClamroch,
// CDC 2010) and the flatness map it uses (control/flatness.hpp), in float and double:
// - flatness: Ω_d and Ω̇_d against central differences of R_d(t) and Ω_d(t), the thrust
//   vector against P̈_d + g e_z, the ZYX yaw of R_d against ψ_d (independent checks);
// - hover fixed point and single steps derived by hand;
// - closed loop on circle2160 on both plants, and recovery from 80° of roll;
// - guards: non-finite state and reference, invalid configuration, huge reference
//   acceleration.

#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/control/cascade_controller.hpp>
#include <quadctl/control/flatness.hpp>
#include <quadctl/control/geometric_controller.hpp>
#include <quadctl/model/rigid_body_model.hpp>
#include <quadctl/paper/paper_model.hpp>
#include <quadctl/simulation/closed_loop.hpp>
#include <quadctl/simulation/tracking_metrics.hpp>
#include <quadctl/trajectory/ascending_circle.hpp>
#include <quadctl/trajectory/hover.hpp>
#include <quadctl/trajectory/lissajous.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <type_traits>

// (Every class template is explicitly instantiated in test_explicit_instantiation.cpp.)

namespace {

using quadctl::ControlOutput;
using quadctl::EulerState;
using quadctl::FlatAttitude;
using quadctl::GeometricConfig;
using quadctl::GeometricController;
using quadctl::Matrix3;
using quadctl::QuadrotorParameters;
using quadctl::StatusFlag;
using quadctl::TrajectorySample;
using quadctl::Vector3;
using quadctl::Vector4;

using quadctl_test::ScalarName;
using quadctl_test::Scalars;

template <class S>
constexpr bool is_float() {
  return std::is_same<S, float>::value;
}

/// The test's own vee of the skew part (not the library's).
template <class S>
Vector3<S> skew_vee(const Matrix3<S>& m) {
  return Vector3<S>(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) / S(2);
}

/// Every output field finite and rotor speeds within their limits.
template <class S>
::testing::AssertionResult sane(const ControlOutput<S>& o, const QuadrotorParameters<S>& p) {
  const bool finite = o.achieved_input.allFinite() && o.requested_input.allFinite() &&
                      o.rotor_speed.allFinite() && std::isfinite(o.omega_r) &&
                      o.reference_euler.allFinite() && o.reference_euler_rate.allFinite() &&
                      o.reference_euler_accel.allFinite() && o.errors.is_finite() &&
                      o.commanded_accel.allFinite() && std::isfinite(o.collective_accel);
  if (!finite) return ::testing::AssertionFailure() << "an output field is not finite";
  for (int i = 0; i < 4; ++i) {
    if (!(o.rotor_speed(i) >= p.min_rotor_speed && o.rotor_speed(i) <= p.max_rotor_speed))
      return ::testing::AssertionFailure() << "rotor " << i + 1 << " at " << o.rotor_speed(i);
  }
  return ::testing::AssertionSuccess();
}

// ---------------------------------------------------------------------------------------
// Flatness.
// ---------------------------------------------------------------------------------------

template <class S>
class Flatness : public ::testing::Test {};
TYPED_TEST_SUITE(Flatness, Scalars, ScalarName);

/// Checks the flatness map along a trajectory at several times, against central differences.
/// Step h and tolerances: the central difference errs by f''' h²/6 plus rounding eps/h. With
/// rates ~2 rad/s and their derivatives ~4–8 rad/s² (ω = 1.885 rad/s on circle2160):
/// double h = 1e-4 gives ~1e-8 + 1e-12, tolerance 1e-6; float h = 1e-2 gives ~1e-4 plus the
/// trajectory's own float phase rounding (eps·ω t / h ~ 5e-4 at t = 19 s), tolerance 5e-3.
template <class S, class Trajectory>
void check_flatness_along(const Trajectory& traj, S g) {
  const S h = is_float<S>() ? S(1e-2) : S(1e-4);
  const S tol = is_float<S>() ? S(5e-3) : S(1e-6);
  for (S t : {S(0.3), S(2.7), S(7.1), S(13.9), S(19.2)}) {
    SCOPED_TRACE(::testing::Message() << "t = " << t);
    const TrajectorySample<S> ref = traj.sample(t);
    const FlatAttitude<S> f = quadctl::flat_attitude(ref, g);
    EXPECT_FALSE(f.singular);
    const Matrix3<S>& rd = f.rotation;
    // A rotation: RᵀR = I, det R = +1.
    EXPECT_LT((rd.transpose() * rd - Matrix3<S>::Identity()).norm(),
              S(10) * quadctl_test::eps<S>());
    EXPECT_NEAR(rd.determinant(), S(1), S(10) * quadctl_test::eps<S>());
    // Thrust: c R_d e_z = P̈_d + g e_z.
    const Vector3<S> thrust = ref.acceleration + Vector3<S>(S(0), S(0), g);
    EXPECT_LT((rd.col(2) * f.thrust_per_mass - thrust).norm(),
              S(10) * quadctl_test::eps<S>() * thrust.norm());
    // ZYX yaw of R_d is ψ_d, and its pitch is within (−π/2, π/2) (cos θ = ‖first column's
    // horizontal part‖ > 0, along +x_c).
    const S yaw = std::atan2(rd(1, 0), rd(0, 0));
    EXPECT_NEAR(quadctl::wrap_angle(yaw - ref.yaw), S(0), S(20) * quadctl_test::eps<S>());
    EXPECT_GT(rd(0, 0) * std::cos(ref.yaw) + rd(1, 0) * std::sin(ref.yaw), S(0));
    // Ω_d = vee(R_dᵀ Ṙ_d), Ṙ_d by central differences of the map's own R_d(t).
    const FlatAttitude<S> fp = quadctl::flat_attitude(traj.sample(t + h), g);
    const FlatAttitude<S> fm = quadctl::flat_attitude(traj.sample(t - h), g);
    const Matrix3<S> rd_dot = (fp.rotation - fm.rotation) / (S(2) * h);
    const Vector3<S> omega_fd = skew_vee(Matrix3<S>(rd.transpose() * rd_dot));
    EXPECT_LT((f.body_rate - omega_fd).norm(), tol)
        << "Ω_d = " << f.body_rate.transpose() << ", difference " << omega_fd.transpose();
    // Ω̇_d: central differences of Ω_d(t).
    const Vector3<S> omega_dot_fd = (fp.body_rate - fm.body_rate) / (S(2) * h);
    EXPECT_LT((f.body_accel - omega_dot_fd).norm(), S(2) * tol)
        << "Ω̇_d = " << f.body_accel.transpose() << ", difference " << omega_dot_fd.transpose();
    // ċ by central differences of c(t).
    EXPECT_NEAR(f.thrust_per_mass_rate, (fp.thrust_per_mass - fm.thrust_per_mass) / (S(2) * h),
                tol);
  }
}

TYPED_TEST(Flatness, Circle2160) {
  using S = TypeParam;
  check_flatness_along<S>(
      quadctl::AscendingCircle<S>::from_degrees(S(2160), S(20), S(1), S(0.1), S(0)), S(9.806));
}

TYPED_TEST(Flatness, CircleWithYawRate) {
  using S = TypeParam;
  auto circle = quadctl::AscendingCircle<S>::from_degrees(S(2160), S(20), S(1), S(0.1), S(0.7));
  circle.initial_yaw = S(2.5);  // crosses ±π within the samples
  check_flatness_along<S>(circle, S(9.806));
}

TYPED_TEST(Flatness, LissajousWithYawAcceleration) {
  using S = TypeParam;
  // Every derivative non-zero, including ψ̈ and the vertical acceleration.
  quadctl::Lissajous<S> l;
  l.amplitude = Vector3<S>(S(1.5), S(1), S(0.5));
  l.frequency = Vector3<S>(S(1.2), S(1.7), S(0.9));
  l.phase = Vector3<S>(S(0.3), S(0), S(1));
  l.yaw_offset = S(0.4);
  l.yaw_amplitude = S(1.2);
  l.yaw_frequency = S(0.8);
  check_flatness_along<S>(l, S(9.806));
}

TYPED_TEST(Flatness, HoverIsIdentityWithYawRate) {
  using S = TypeParam;
  // Hover with yaw ψ and yaw rate ψ̇: R_d = Rz(ψ), Ω_d = (0, 0, ψ̇), Ω̇_d = (0, 0, ψ̈).
  TrajectorySample<S> ref;
  ref.yaw = S(0.9);
  ref.yaw_rate = S(0.4);
  ref.yaw_acceleration = S(-0.2);
  const FlatAttitude<S> f = quadctl::flat_attitude(ref, S(9.806));
  const Matrix3<S> rz = quadctl_test::zyx_angle_axis(Vector3<S>(S(0), S(0), ref.yaw));
  EXPECT_LT((f.rotation - rz).norm(), S(10) * quadctl_test::eps<S>());
  EXPECT_LT((f.body_rate - Vector3<S>(S(0), S(0), S(0.4))).norm(), S(10) * quadctl_test::eps<S>());
  EXPECT_LT((f.body_accel - Vector3<S>(S(0), S(0), S(-0.2))).norm(),
            S(10) * quadctl_test::eps<S>());
  EXPECT_NEAR(f.thrust_per_mass, S(9.806), S(10) * quadctl_test::eps<S>());
}

TYPED_TEST(Flatness, SingularCasesStayFiniteAndAreFlagged) {
  using S = TypeParam;
  // Free fall: t = 0. b3 = e_z is kept.
  TrajectorySample<S> ref;
  ref.acceleration = Vector3<S>(S(0), S(0), S(-9.806));
  ref.jerk = Vector3<S>(S(3), S(-2), S(1));
  ref.snap = Vector3<S>(S(1), S(1), S(1));
  ref.yaw = S(0.3);
  ref.yaw_rate = S(0.5);
  FlatAttitude<S> f = quadctl::flat_attitude(ref, S(9.806));
  EXPECT_TRUE(f.singular);
  EXPECT_TRUE(f.rotation.allFinite() && f.body_rate.allFinite() && f.body_accel.allFinite());
  EXPECT_LT((f.rotation.col(2) - Vector3<S>::UnitZ()).norm(), S(10) * quadctl_test::eps<S>());
  // Thrust along y_c = (−sin ψ, cos ψ, 0): the heading is undefined.
  const S psi = S(0.3);
  const Vector3<S> yc(-std::sin(psi), std::cos(psi), S(0));
  f = quadctl::flat_attitude_from_thrust<S>(S(5) * yc, Vector3<S>(S(1), S(2), S(3)),
                                            Vector3<S>(S(1), S(0), S(0)), psi, S(1), S(1));
  EXPECT_TRUE(f.singular);
  EXPECT_TRUE(f.rotation.allFinite() && f.body_rate.allFinite() && f.body_accel.allFinite());
  EXPECT_LT((f.rotation.transpose() * f.rotation - Matrix3<S>::Identity()).norm(),
            S(10) * quadctl_test::eps<S>());
  EXPECT_NEAR(f.rotation.determinant(), S(1), S(10) * quadctl_test::eps<S>());
  // A huge finite thrust vector keeps its direction (no overflow in |t|).
  const S big = std::numeric_limits<S>::max() / S(4);
  f = quadctl::flat_attitude_from_thrust<S>(Vector3<S>(big, S(0), big), Vector3<S>::Zero(),
                                            Vector3<S>::Zero(), S(0), S(0), S(0));
  EXPECT_FALSE(f.singular);
  const S r = std::sqrt(S(0.5));
  EXPECT_LT((f.rotation.col(2) - Vector3<S>(r, S(0), r)).norm(), S(10) * quadctl_test::eps<S>());
}

// ---------------------------------------------------------------------------------------
// Single steps.
// ---------------------------------------------------------------------------------------

template <class S>
class GeometricStep : public ::testing::Test {
 protected:
  QuadrotorParameters<S> p;  // defaults: m = 1, g = 9.806, Ixx = Iyy = 2.3e-3, Izz = 5.09e-3
  GeometricConfig<S> c;      // defaults: k_p = 5, k_d = 4, k_R = 145 J, k_Ω = 24 J
};
TYPED_TEST_SUITE(GeometricStep, Scalars, ScalarName);

TYPED_TEST(GeometricStep, NameAndDefaults) {
  using S = TypeParam;
  GeometricController<S> ctl(this->p, this->c);
  EXPECT_STREQ(GeometricController<S>::name(), "geometric");
  EXPECT_TRUE(ctl.validation().ok);
  EXPECT_TRUE(this->c.validate().ok);
  EXPECT_EQ(ctl.parameters().mass, this->p.mass);
  EXPECT_EQ(ctl.config().gains.attitude_kr.x(), S(145));
  EXPECT_EQ(ctl.config().gains.attitude_kw.z(), S(24));
  EXPECT_EQ(ctl.config().gains.position_kp.y(), S(5));
  EXPECT_EQ(ctl.config().gains.position_kd.z(), S(4));
}

TYPED_TEST(GeometricStep, HoverIsAFixedPoint) {
  using S = TypeParam;
  GeometricController<S> ctl(this->p, this->c);
  quadctl::Hover<S> hover;
  hover.position = Vector3<S>(S(1), S(-2), S(3));
  hover.yaw = S(0.7);
  EulerState<S> x;
  x.position = hover.position;
  x.euler = Vector3<S>(S(0), S(0), S(0.7));
  ControlOutput<S> out;
  for (int k = 0; k < 3; ++k) {  // also after Ωr has been fed back
    const quadctl::Status st = ctl.step(x, hover.sample(S(0)), out);
    EXPECT_TRUE(st.ok()) << st.bits();
    ASSERT_TRUE(sane(out, this->p));
    const S tol_moment = S(100) * quadctl_test::eps<S>() * S(145) * this->p.inertia_zz;
    EXPECT_LT(out.requested_input.template tail<3>().norm(), tol_moment);
    EXPECT_NEAR(out.requested_input(0), this->p.mass * this->p.gravity,
                S(10) * quadctl_test::eps<S>() * S(10));
    // Equal rotor speeds, at the hover speed √(m g / 4 b).
    const S hover_speed =
        std::sqrt(this->p.mass * this->p.gravity / (S(4) * this->p.thrust_factor));
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(out.rotor_speed(i), hover_speed, S(1e-4) * hover_speed) << i;
    EXPECT_NEAR(out.omega_r, S(0), S(1e-3) * hover_speed);
    EXPECT_LT(out.errors.packed().norm(), S(10) * quadctl_test::eps<S>());
    EXPECT_NEAR(out.collective_accel, this->p.gravity, S(10) * quadctl_test::eps<S>() * S(10));
    EXPECT_NEAR(out.reference_euler.z(), S(0.7), S(1e-6));
    EXPECT_LT(out.reference_euler.template head<2>().norm(), S(10) * quadctl_test::eps<S>());
  }
}

// A small roll error φ = 0.05 rad, φ̇ = 0.2 rad/s, at the hover setpoint (no position error).
// By hand: F_des = m g e_z, so R_d = I and Ω_d = Ω̇_d = 0. R = Rx(φ), so
// R_dᵀR − RᵀR_d = Rx(φ) − Rx(−φ) has (3,2) entry 2 sin φ and (2,3) entry −2 sin φ:
// e_R = ½ vee(·) = (sin φ, 0, 0). θ = 0 gives ω = W Θ̇ = (φ̇, 0, 0) = e_Ω. ω × Jω = 0 (principal
// axis) and Ωr = 0 (first step), so M = (−145 Ixx sin φ − 24 Ixx φ̇, 0, 0) and
// u1 = F_des · R e_z = m g cos φ.
TYPED_TEST(GeometricStep, HandDerivedRollStep) {
  using S = TypeParam;
  GeometricController<S> ctl(this->p, this->c);
  EulerState<S> x;
  x.euler = Vector3<S>(S(0.05), S(0), S(0));
  x.euler_rate = Vector3<S>(S(0.2), S(0), S(0));
  ControlOutput<S> out;
  EXPECT_TRUE(ctl.step(x, TrajectorySample<S>{}, out).ok());
  const double ixx = 2.3e-3;
  const double mx = -145.0 * ixx * std::sin(0.05) - 24.0 * ixx * 0.2;  // −0.027704... N m
  const S tol = is_float<S>() ? S(1e-6) : S(1e-12);
  EXPECT_NEAR(out.requested_input(1), S(mx), tol);
  EXPECT_NEAR(out.requested_input(2), S(0), tol);
  EXPECT_NEAR(out.requested_input(3), S(0), tol);
  EXPECT_NEAR(out.requested_input(0), S(9.806 * std::cos(0.05)), S(100) * tol);
  // errors: (e_x,z, e_v,z, e_x,x, e_x,y, e_v,x, e_v,y, e_R,x, e_Ω,x, e_R,y, e_Ω,y, e_R,z, e_Ω,z).
  EXPECT_NEAR(out.errors.attitude.x(), S(std::sin(0.05)), tol);
  EXPECT_NEAR(out.errors.attitude_rate.x(), S(0.2), tol);
  // Nothing saturates: the rotors give what was asked.
  EXPECT_LT((out.achieved_input - out.requested_input).norm(), S(1e-4));
}

// A position error of 0.1 m along x, level and at rest, yaw 0. By hand:
// F_des = m g e_z − k_x e_x = (−0.5, 0, 9.806) N (k_x = 5 m). b3_d = F_des/|F_des|, ψ_d = 0:
// R_d = Ry(θ_d) with θ_d = atan2(−0.5, 9.806) = −0.0509... rad. R = I, so
// e_R = ½ vee(R_dᵀ − R_d) = (0, −sin θ_d, 0) and M = −k_R e_R = (0, 145 Iyy sin θ_d, 0):
// a negative pitch torque, tilting the thrust towards −x. u1 = F_des · e_z = 9.806 N.
TYPED_TEST(GeometricStep, HandDerivedPositionErrorStep) {
  using S = TypeParam;
  GeometricController<S> ctl(this->p, this->c);
  EulerState<S> x;
  x.position = Vector3<S>(S(0.1), S(0), S(0));
  ControlOutput<S> out;
  EXPECT_TRUE(ctl.step(x, TrajectorySample<S>{}, out).ok());
  const double theta_d = std::atan2(-0.5, 9.806);
  const S tol = is_float<S>() ? S(1e-6) : S(1e-12);
  EXPECT_NEAR(out.reference_euler.y(), S(theta_d), S(10) * tol);
  EXPECT_NEAR(out.reference_euler.x(), S(0), tol);
  EXPECT_NEAR(out.requested_input(0), S(9.806), S(100) * tol);
  EXPECT_NEAR(out.requested_input(1), S(0), tol);
  EXPECT_NEAR(out.requested_input(2), S(145.0 * 2.3e-3 * std::sin(theta_d)), tol);
  EXPECT_NEAR(out.requested_input(3), S(0), tol);
  EXPECT_NEAR(out.commanded_accel.x(), S(-0.5), S(100) * tol);
  EXPECT_NEAR(out.commanded_accel.z(), S(0), S(100) * tol);
  EXPECT_NEAR(out.collective_accel, S(std::sqrt(0.25 + 9.806 * 9.806)), S(100) * tol);
  EXPECT_NEAR(out.errors.position.x(), S(0.1), tol);  // e_x,x
}

// The rotor gyroscopic term with the previous step's Ωr. Step 1: a yaw error of 0.1 rad asks
// for M_z = −145 Izz sin 0.1, which spins the rotor pairs apart: Ωr ≠ 0. Step 2, level with
// φ̇ = 0.5 rad/s at the setpoint: e_R = 0, ω = e_Ω = (0.5, 0, 0), and by hand
// ω × (Jω + J_r Ωr e_z) = (0.5, 0, 0) × (0.5 Ixx, 0, J_r Ωr) = (0, −0.5 J_r Ωr, 0), so
// M = (−24 Ixx · 0.5, −0.5 J_r Ωr, 0). reset() then forgets Ωr.
TYPED_TEST(GeometricStep, HandDerivedGyroscopicTerm) {
  using S = TypeParam;
  GeometricController<S> ctl(this->p, this->c);
  EulerState<S> x;
  x.euler = Vector3<S>(S(0), S(0), S(0.1));
  ControlOutput<S> out;
  EXPECT_TRUE(ctl.step(x, TrajectorySample<S>{}, out).ok());
  const S tol = is_float<S>() ? S(1e-6) : S(1e-12);
  EXPECT_NEAR(out.requested_input(3), S(-145.0 * 5.09e-3 * std::sin(0.1)), tol);
  const S omega_r = out.omega_r;
  EXPECT_GT(std::abs(omega_r), S(100));  // ≈ 174 rad/s
  EulerState<S> x2;
  x2.euler_rate = Vector3<S>(S(0.5), S(0), S(0));
  EXPECT_TRUE(ctl.step(x2, TrajectorySample<S>{}, out).ok());
  EXPECT_NEAR(out.requested_input(1), S(-24.0 * 2.3e-3 * 0.5), tol);
  EXPECT_NEAR(out.requested_input(2), S(-0.5) * S(6.5e-5) * omega_r, S(10) * tol);
  EXPECT_NEAR(out.requested_input(3), S(0), tol);
  ctl.reset();
  EXPECT_TRUE(ctl.step(x2, TrajectorySample<S>{}, out).ok());
  EXPECT_NEAR(out.requested_input(2), S(0), tol);
}

// ---------------------------------------------------------------------------------------
// Guards and errors.
// ---------------------------------------------------------------------------------------

TYPED_TEST(GeometricStep, NonFiniteStateGivesTheCascadeFallback) {
  using S = TypeParam;
  GeometricController<S> ctl(this->p, this->c);
  quadctl::StateTransformationController<S> cascade(this->p, quadctl::ControllerConfig<S>{});
  EulerState<S> x;
  x.euler.x() = std::numeric_limits<S>::quiet_NaN();
  ControlOutput<S> out;
  ControlOutput<S> cascade_out;
  const quadctl::Status st = ctl.step(x, TrajectorySample<S>{}, out);
  cascade.step(x, TrajectorySample<S>{}, cascade_out);
  EXPECT_TRUE(st.has(StatusFlag::kNonFiniteState));
  EXPECT_TRUE(st.is_error());
  EXPECT_EQ(out.status, st);
  ASSERT_TRUE(sane(out, this->p));
  // Hover thrust, zero torques, hover rotor speeds: the cascade's fallback, field by field.
  EXPECT_EQ(out.requested_input, Vector4<S>(this->p.mass * this->p.gravity, S(0), S(0), S(0)));
  EXPECT_EQ(out.rotor_speed, cascade_out.rotor_speed);
  EXPECT_EQ(out.achieved_input, cascade_out.achieved_input);
  EXPECT_EQ(out.collective_accel, this->p.gravity);
  EXPECT_EQ(out.commanded_accel, Vector3<S>::Zero());
  // Infinite velocity, and a NaN reference.
  x = EulerState<S>{};
  x.velocity.y() = std::numeric_limits<S>::infinity();
  EXPECT_TRUE(ctl.step(x, TrajectorySample<S>{}, out).has(StatusFlag::kNonFiniteState));
  EXPECT_TRUE(sane(out, this->p));
  TrajectorySample<S> bad;
  bad.snap.z() = std::numeric_limits<S>::quiet_NaN();
  const quadctl::Status st2 = ctl.step(EulerState<S>{}, bad, out);
  EXPECT_TRUE(st2.has(StatusFlag::kNonFiniteReference));
  EXPECT_FALSE(st2.has(StatusFlag::kNonFiniteState));
  EXPECT_TRUE(sane(out, this->p));
}

TYPED_TEST(GeometricStep, InvalidConfigurationGivesZeroOutput) {
  using S = TypeParam;
  const auto expect_zero = [](const GeometricController<S>& ctl_in, const char* field) {
    GeometricController<S> ctl = ctl_in;
    EXPECT_FALSE(ctl.validation().ok);
    EXPECT_STREQ(ctl.validation().field, field);
    ControlOutput<S> out;
    out.rotor_speed.setConstant(S(123));
    out.reference_euler.setConstant(S(1));
    const quadctl::Status st = ctl.step(EulerState<S>{}, TrajectorySample<S>{}, out);
    EXPECT_TRUE(st.has(StatusFlag::kInvalidConfiguration));
    EXPECT_EQ(out.rotor_speed, Vector4<S>::Zero());
    EXPECT_EQ(out.achieved_input, Vector4<S>::Zero());
    EXPECT_EQ(out.requested_input, Vector4<S>::Zero());
    EXPECT_EQ(out.reference_euler, Vector3<S>::Zero());
    EXPECT_EQ(out.errors.packed().norm(), S(0));
    EXPECT_EQ(out.omega_r, S(0));
    EXPECT_EQ(out.collective_accel, S(0));
  };
  {
    GeometricConfig<S> bad = this->c;
    bad.gains.position_kp.y() = S(-1);
    EXPECT_STREQ(quadctl::validate(bad).field, "gains.position_kp");
    expect_zero(GeometricController<S>(this->p, bad), "gains.position_kp");
  }
  {
    GeometricConfig<S> bad = this->c;
    bad.gains.attitude_kw.z() = std::numeric_limits<S>::quiet_NaN();
    expect_zero(GeometricController<S>(this->p, bad), "gains.attitude_kw");
  }
  {
    GeometricConfig<S> bad = this->c;
    bad.gains.attitude_kr.x() = S(0);
    expect_zero(GeometricController<S>(this->p, bad), "gains.attitude_kr");
  }
  {
    GeometricConfig<S> bad = this->c;
    bad.gains.position_kd.x() = std::numeric_limits<S>::infinity();
    expect_zero(GeometricController<S>(this->p, bad), "gains.position_kd");
  }
  {
    GeometricConfig<S> bad = this->c;
    bad.limits.max_reference_tilt = quadctl::pi<S>() / S(2);
    expect_zero(GeometricController<S>(this->p, bad), "limits.max_reference_tilt");
  }
  {
    GeometricConfig<S> bad = this->c;
    bad.limits.min_collective_acceleration = S(0);
    expect_zero(GeometricController<S>(this->p, bad), "limits.min_collective_acceleration");
  }
  {
    QuadrotorParameters<S> bad = this->p;
    bad.mass = S(0);
    expect_zero(GeometricController<S>(bad, this->c), "mass");
  }
}

// Random states and references, a fifth of them with NaN, ±Inf, subnormal or huge fields:
// every output field finite, rotor speeds within limits, and the status never contradicts the
// output (an error flag means the hover fallback).
TYPED_TEST(GeometricStep, RandomInputsGiveFiniteOutputs) {
  using S = TypeParam;
  GeometricController<S> ctl(this->p, this->c);
  std::mt19937 rng(20100315u);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 9);
  const S specials[] = {std::numeric_limits<S>::quiet_NaN(),
                        std::numeric_limits<S>::infinity(),
                        -std::numeric_limits<S>::infinity(),
                        std::numeric_limits<S>::max(),
                        -std::numeric_limits<S>::max(),
                        std::numeric_limits<S>::denorm_min(),
                        S(1e30),
                        S(-1e30),
                        S(0),
                        std::numeric_limits<S>::min()};
  const auto value = [&](double scale, bool special) {
    if (special && pick(rng) == 0) return specials[pick(rng)];
    return static_cast<S>(scale * uniform(rng));
  };
  ControlOutput<S> out;
  int errors = 0;
  for (int n = 0; n < 20000; ++n) {
    const bool special = n % 5 == 0;
    EulerState<S> x;
    TrajectorySample<S> ref;
    for (int i = 0; i < 3; ++i) {
      x.position(i) = value(10.0, special);
      x.velocity(i) = value(10.0, special);
      x.euler(i) = value(i == 2 ? 10.0 : 1.6, special);
      x.euler_rate(i) = value(20.0, special);
      ref.position(i) = value(10.0, special);
      ref.velocity(i) = value(10.0, special);
      ref.acceleration(i) = value(30.0, special);
      ref.jerk(i) = value(100.0, special);
      ref.snap(i) = value(1000.0, special);
    }
    ref.yaw = value(10.0, special);
    ref.yaw_rate = value(5.0, special);
    ref.yaw_acceleration = value(20.0, special);
    const quadctl::Status st = ctl.step(x, ref, out);
    ASSERT_TRUE(sane(out, this->p)) << "sample " << n;
    ASSERT_EQ(st, out.status);
    if (st.is_error()) {
      ++errors;
      ASSERT_EQ(out.requested_input, Vector4<S>(this->p.mass * this->p.gravity, S(0), S(0), S(0)))
          << "sample " << n;
    }
  }
  EXPECT_GT(errors, 0);  // the special values did reach the error paths
}

// A huge horizontal reference acceleration (3e4, 4e4, 0) m/s² at hover: F_des tilts far beyond
// 60°. The tilt guard scales its horizontal part to F_z tan 60°, direction (0.6, 0.8) kept.
TYPED_TEST(GeometricStep, HugeReferenceAccelerationIsTiltLimited) {
  using S = TypeParam;
  GeometricController<S> ctl(this->p, this->c);
  TrajectorySample<S> ref;
  ref.acceleration = Vector3<S>(S(3e4), S(4e4), S(0));
  ref.jerk = Vector3<S>(S(1e5), S(-1e5), S(0));
  ref.snap = Vector3<S>(S(1e6), S(0), S(1e6));
  ControlOutput<S> out;
  const quadctl::Status st = ctl.step(EulerState<S>{}, ref, out);
  EXPECT_TRUE(st.has(StatusFlag::kReferenceTiltLimited));
  EXPECT_FALSE(st.is_error());
  ASSERT_TRUE(sane(out, this->p));
  // Commanded acceleration: horizontal along (0.6, 0.8), tilt exactly 60°.
  const S ax = out.commanded_accel.x();
  const S ay = out.commanded_accel.y();
  const S az = out.commanded_accel.z() + this->p.gravity;
  const S tol = S(100) * quadctl_test::eps<S>();
  EXPECT_NEAR(ax / std::hypot(ax, ay), S(0.6), tol);
  EXPECT_NEAR(ay / std::hypot(ax, ay), S(0.8), tol);
  EXPECT_NEAR(std::atan2(std::hypot(ax, ay), az), quadctl::deg_to_rad(S(60)), tol);
  // The reference attitude's thrust axis (from the reported Euler angles, rebuilt here with
  // Eigen's axis-angle rotations) points the same way.
  const Matrix3<S> rd = quadctl_test::zyx_angle_axis(out.reference_euler);
  const Vector3<S> b3 = rd.col(2);
  EXPECT_NEAR(std::acos(b3.z()), quadctl::deg_to_rad(S(60)), S(10) * tol);
  EXPECT_NEAR(b3.x() / std::hypot(b3.x(), b3.y()), S(0.6), S(10) * tol);
  EXPECT_NEAR(b3.y() / std::hypot(b3.x(), b3.y()), S(0.8), S(10) * tol);
  // The limited thrust vector does not follow the reference's jerk or snap: no feed-forward.
  EXPECT_LT(out.reference_euler_rate.norm(), tol);
  // A huge downward acceleration hits the floor of the vertical part instead.
  ref = TrajectorySample<S>{};
  ref.acceleration.z() = S(-1e6);
  const quadctl::Status st2 = ctl.step(EulerState<S>{}, ref, out);
  EXPECT_TRUE(st2.has(StatusFlag::kCollectiveAccelerationFloor));
  EXPECT_FALSE(st2.is_error());
  ASSERT_TRUE(sane(out, this->p));
  EXPECT_NEAR(out.collective_accel, this->c.limits.min_collective_acceleration, tol);
  // Largest finite values everywhere: still finite, never NaN.
  const S big = std::numeric_limits<S>::max();
  ref.acceleration = Vector3<S>(big, -big, big);
  ref.jerk = Vector3<S>(big, big, -big);
  EulerState<S> x;
  x.velocity = Vector3<S>(-big, big, big);
  x.euler_rate = Vector3<S>(big, S(0), -big);
  ctl.step(x, ref, out);
  EXPECT_TRUE(sane(out, this->p));
}

// ---------------------------------------------------------------------------------------
// Closed loop.
// ---------------------------------------------------------------------------------------

template <class S>
class GeometricClosedLoop : public ::testing::Test {};
TYPED_TEST_SUITE(GeometricClosedLoop, Scalars, ScalarName);

/// circle2160 for 20 s at dt = 0.01 s from rest at (0, 1, 0), as the paper-claims tests fly it.
template <class S, class Plant>
quadctl::TrackingSummary<S> fly_circle2160(bool& outputs_sane) {
  const QuadrotorParameters<S> params;
  GeometricController<S> controller(params, GeometricConfig<S>{});
  const Plant plant(params);
  const auto circle = quadctl::AscendingCircle<S>::from_degrees(S(2160), S(20), S(1), S(0.1), S(0));
  EulerState<S> start;
  start.position = Vector3<S>(S(0), S(1), S(0));
  typename Plant::State state = Plant::from_euler_state(start);
  const quadctl::SimulationConfig<S> timing;  // 20 s, dt = 0.01 s
  quadctl::TrackingMetrics<S> metrics(timing.duration);
  outputs_sane = true;
  const auto result =
      quadctl::simulate(plant, controller, circle, state, timing, [&](const auto& s) {
        metrics.add(s);
        if (!sane(*s.control, params)) outputs_sane = false;
        return true;
      });
  EXPECT_EQ(result.status, quadctl::SimulationStatus::kCompleted);
  EXPECT_EQ(result.periods_run, 2000);
  return metrics.summary();
}

template <class S>
void print_summary(const char* what, const quadctl::TrackingSummary<S>& s) {
  std::printf(
      "[ geometric ] %s (%s): steady_rms %.4g mm, rms %.4g mm, max %.4g mm, "
      "max_ref_tilt %.2f deg, thrust %.3f..%.3f N, guarded steps %lld\n",
      what, is_float<S>() ? "float" : "double", static_cast<double>(s.steady_rms_error_m) * 1e3,
      static_cast<double>(s.rms_error_m) * 1e3, static_cast<double>(s.max_error_m) * 1e3,
      static_cast<double>(s.max_ref_tilt_deg), static_cast<double>(s.min_thrust_N),
      static_cast<double>(s.max_thrust_N), static_cast<long long>(s.guarded_steps));
}

TYPED_TEST(GeometricClosedLoop, Circle2160OnTheRigidBody) {
  using S = TypeParam;
  bool outputs_sane = false;
  const auto s = fly_circle2160<S, quadctl::RigidBodyModel<S>>(outputs_sane);
  print_summary("circle2160, rigid body", s);
  EXPECT_TRUE(outputs_sane);
  // The law is exact for this plant (J ė_Ω = −k_R e_R − k_Ω e_Ω, m ë_x = −k_x e_x − k_v e_v):
  // what remains is the zero-order hold of the inputs over dt. Measured 0.130 mm in float and
  // double, and 0.066 / 0.033 mm at dt = 0.005 / 0.0025 s (first order in dt, as a hold error
  // is). The required bar is 1 mm; 0.2 mm (1.5x the measured figure) catches a regression of the
  // feed-forward (measured without it: 170 mm with Ω_d = Ω̇_d = 0, 13 mm with Ω̇_d = 0 alone).
  EXPECT_LE(s.steady_rms_error_m, S(1e-3));
  EXPECT_LE(s.steady_rms_error_m, S(2e-4));
  EXPECT_EQ(s.guarded_steps, 0);
  EXPECT_EQ(s.error_steps, 0);
}

TYPED_TEST(GeometricClosedLoop, Circle2160OnThePaperModel) {
  using S = TypeParam;
  bool outputs_sane = false;
  const auto s = fly_circle2160<S, quadctl::PaperModel<S>>(outputs_sane);
  print_summary("circle2160, paper model", s);
  EXPECT_TRUE(outputs_sane);
  // Eq. (3) takes the torques as Euler-angle accelerations (body rates ≈ Euler rates) while
  // the law computes body torques for the rigid body: a model mismatch that the feedback
  // absorbs with a periodic error (the yaw swings by ±2.6 mrad once per revolution). Measured
  // 1.04 mm in float and double, and 1.03 mm at dt = 0.0025 s (so not a sampling effect);
  // bar 2 mm.
  EXPECT_LE(s.steady_rms_error_m, S(2e-3));
  EXPECT_EQ(s.guarded_steps, 0);
  EXPECT_EQ(s.error_steps, 0);
}

// The Euler-angle diagnostics along the flown circle (rigid body, yaw rate 0.4 rad/s, t > 10 s,
// tracking to 0.1 mm): reference_euler_rate against central differences of reference_euler
// over consecutive control periods (h = dt = 0.01 s), and reference_euler_accel against those
// of reference_euler_rate. Expected differences: truncation h² |d³Θ/dt³| / 6 ≈ 1e-4 rad/s
// (φ_d, θ_d swing by 0.35 rad at ω + ψ̇ ≈ 2.3 rad/s), plus the feedback part of F_des, which
// R_d contains and the feed-forward Ω_d does not: |k_p ė_x + k_d ë_x|/c ≈ 3e-4 rad/s for the
// 0.13 mm steady error. Measured 6.8e-4 (double) and 7.5e-4 rad/s (float), 4–6e-4 rad/s²;
// bars 2e-3 rad/s and 1e-2 rad/s².
TYPED_TEST(GeometricClosedLoop, EulerDiagnosticsAreDerivativesOfEachOther) {
  using S = TypeParam;
  const QuadrotorParameters<S> params;
  GeometricController<S> controller(params, GeometricConfig<S>{});
  const quadctl::RigidBodyModel<S> plant(params);
  const auto circle =
      quadctl::AscendingCircle<S>::from_degrees(S(2160), S(20), S(1), S(0.1), S(0.4));
  EulerState<S> start;
  start.position = Vector3<S>(S(0), S(1), S(0));
  auto state = quadctl::RigidBodyModel<S>::from_euler_state(start);
  const quadctl::SimulationConfig<S> timing;
  const S h = timing.control_period;
  ControlOutput<S> prev2;
  ControlOutput<S> prev1;
  int checked = 0;
  S worst_rate = S(0);
  S worst_accel = S(0);
  quadctl::simulate(plant, controller, circle, state, timing, [&](const auto& s) {
    const ControlOutput<S>& now = *s.control;
    if (s.time > S(10.05)) {  // prev1 is the step halfway between prev2 and now
      Vector3<S> d_euler = now.reference_euler - prev2.reference_euler;
      for (int i = 0; i < 3; ++i) d_euler(i) = quadctl::wrap_angle(d_euler(i));
      const Vector3<S> rate_fd = d_euler / (S(2) * h);
      const Vector3<S> accel_fd =
          (now.reference_euler_rate - prev2.reference_euler_rate) / (S(2) * h);
      worst_rate = std::max(worst_rate, (prev1.reference_euler_rate - rate_fd).norm());
      worst_accel = std::max(worst_accel, (prev1.reference_euler_accel - accel_fd).norm());
      ++checked;
    }
    prev2 = prev1;
    prev1 = now;
    return true;
  });
  std::printf("[ geometric ] Euler diagnostics (%s): worst rate %.3g rad/s, accel %.3g rad/s^2\n",
              is_float<S>() ? "float" : "double", static_cast<double>(worst_rate),
              static_cast<double>(worst_accel));
  EXPECT_GT(checked, 900);
  EXPECT_LT(worst_rate, S(2e-3));
  EXPECT_LT(worst_accel, S(1e-2));
}

// Recovery from 80° of roll at hover (origin, yaw 0) on the rigid body: the geometric law
// needs no small-angle assumption (e_R = sin 80° about x at the start).
TYPED_TEST(GeometricClosedLoop, RecoversFrom80DegreesOfRoll) {
  using S = TypeParam;
  const QuadrotorParameters<S> params;
  GeometricController<S> controller(params, GeometricConfig<S>{});
  const quadctl::RigidBodyModel<S> plant(params);
  const quadctl::Hover<S> hover;
  EulerState<S> start;
  start.euler = Vector3<S>(quadctl::deg_to_rad(S(80)), S(0), S(0));
  auto state = quadctl::RigidBodyModel<S>::from_euler_state(start);
  quadctl::SimulationConfig<S> timing;
  timing.duration = S(10);
  quadctl::TrackingMetrics<S> metrics(timing.duration);
  bool outputs_sane = true;
  const auto result =
      quadctl::simulate(plant, controller, hover, state, timing, [&](const auto& s) {
        metrics.add(s);
        if (!sane(*s.control, params)) outputs_sane = false;
        return true;
      });
  EXPECT_EQ(result.status, quadctl::SimulationStatus::kCompleted);
  EXPECT_TRUE(outputs_sane);
  const auto s = metrics.summary();
  std::printf("[ geometric ] 80 deg roll recovery (%s): final error %.3g mm, max %.3g mm\n",
              is_float<S>() ? "float" : "double", static_cast<double>(s.final_error_m) * 1e3,
              static_cast<double>(s.max_error_m) * 1e3);
  EXPECT_LT(s.final_error_m, S(0.01));
  const EulerState<S> end = quadctl::RigidBodyModel<S>::to_euler_state(state);
  EXPECT_LT(end.euler.norm(), S(1e-3));
}

}  // namespace
