// One control step of each cascade (StateTransformationController, SmallAnglePdController)
// against values derived by hand from Section III (with the corrections of docs/errata.md). The
// derivations are in the comments; the numbers are written out, not recomputed by the
// library.
//
// Parameters (set explicitly, so that a change of defaults does not silently change the
// derivation): m = 1 kg, g = 9.806 m/s², Ixx = Iyy = 2.3e-3, Izz = 5.09e-3 kg m²,
// J = 6.5e-5 kg m², l = 0.23 m, b = 3e-5 N s², d = 7.5e-7 N m s², Ω ∈ [50, 500] rad/s.
// Gains: k1 = k2 = k3 = k4 = 2, k7 = k8 = k9 = k10 = 12, k11 = k12 = 6; SAA k_p = 5, k_d = 4
// (= 1 + k3 k4, k3 + k4). Reference derivatives: kAnalytic.

#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/control/cascade_controller.hpp>
#include <quadctl/paper/small_angle_law.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace {

using quadctl::ControlOutput;
using quadctl::EulerState;
using quadctl::StatusFlag;
using quadctl::TrajectorySample;
using quadctl::Vector3;
using quadctl::Vector4;

using quadctl_test::ScalarName;
using quadctl_test::Scalars;

template <class S>
quadctl::QuadrotorParameters<S> params() {
  quadctl::QuadrotorParameters<S> p;
  p.mass = S(1);
  p.gravity = S(9.806);
  p.inertia_xx = S(2.3e-3);
  p.inertia_yy = S(2.3e-3);
  p.inertia_zz = S(5.09e-3);
  p.rotor_inertia = S(6.5e-5);
  p.arm_length = S(0.23);
  p.thrust_factor = S(3e-5);
  p.drag_factor = S(7.5e-7);
  p.min_rotor_speed = S(50);
  p.max_rotor_speed = S(500);
  return p;
}

template <class S>
quadctl::ControllerConfig<S> config(
    quadctl::TorqueMapping mapping = quadctl::TorqueMapping::kPaperModel) {
  quadctl::ControllerConfig<S> c;
  c.gains.k1 = c.gains.k2 = c.gains.k3 = c.gains.k4 = S(2);
  c.gains.k7 = c.gains.k8 = c.gains.k9 = c.gains.k10 = S(12);
  c.gains.k11 = c.gains.k12 = S(6);
  c.pd.kp = S(5);
  c.pd.kd = S(4);
  c.limits.max_reference_tilt = quadctl::deg_to_rad(S(60));
  c.limits.min_collective_acceleration = S(1);
  c.limits.min_tilt_cosine = S(0.25);
  c.derivatives = quadctl::ReferenceDerivatives::kAnalytic;
  c.torque_mapping = mapping;
  return c;
}

template <class S>
TrajectorySample<S> hover_at(S x, S y, S z, S yaw) {
  TrajectorySample<S> r;
  r.position = Vector3<S>(x, y, z);
  r.yaw = yaw;
  return r;
}

/// Tolerance for comparing a controller value with a hand value v: the hand values carry
/// ≥ 12 significant digits; the controller's rounding is a few tens of operations, each
/// ≤ eps relative, on quantities of size ≲ 150 (145 θ_d): 64 eps (1 + |v|) covers it
/// for float and double, and is far below any term of the derivation (the smallest,
/// the gyroscopic and Coriolis contributions, are ~1e-4 N m).
template <class S>
double tol(double v) {
  return 64.0 * static_cast<double>(std::numeric_limits<S>::epsilon()) * (1.0 + std::abs(v));
}

template <class S, int N>
void expect_vector(const Eigen::Matrix<S, N, 1>& got, const Eigen::Matrix<double, N, 1>& want,
                   const char* what) {
  for (int i = 0; i < N; ++i) {
    EXPECT_NEAR(static_cast<double>(got(i)), want(i), tol<S>(want(i))) << what << "(" << i << ")";
  }
}

/// Rotor speeds by hand from (u1..u4) (the inverse of the paper's input equations, "+"
/// layout of docs/conventions.md C5): Ω1² = u1/4b + u2/2lb + u4/4d, Ω2² = u1/4b + u3/2lb − u4/4d,
/// Ω3² = u1/4b − u2/2lb + u4/4d, Ω4² = u1/4b − u3/2lb − u4/4d.
Eigen::Vector4d rotor_speeds_by_hand(const Eigen::Vector4d& u) {
  const double w = u(0) / (4.0 * 3e-5), r = u(1) / (2.0 * 0.23 * 3e-5),
               q = u(2) / (2.0 * 0.23 * 3e-5), y = u(3) / (4.0 * 7.5e-7);
  return Eigen::Vector4d(std::sqrt(w + r + y), std::sqrt(w + q - y), std::sqrt(w - r + y),
                         std::sqrt(w - q - y));
}

/// Everything a hand derivation fixes about one step.
struct Expected {
  Eigen::Vector4d input;                 // (u1, u2, u3, u4)
  Eigen::Vector3d reference_euler;       // (φ_d, θ_d, ψ_d)
  Eigen::Vector3d reference_euler_rate;  // all zero in these cases (see derivations)
  Eigen::Matrix<double, 12, 1> errors;   // (e1, e2, e3x, e3y, e4x, e4y, e7, …, e12)
  Eigen::Vector3d commanded_accel;       // (a_x, a_y, a_z)
  double collective;                     // ũ1
};

template <class S>
void expect_step(const ControlOutput<S>& out, const Expected& e) {
  // Rotor saturation does not act in these cases, so requested = achieved input.
  EXPECT_TRUE(out.status.ok()) << "status bits " << out.status.bits();
  expect_vector<S, 4>(out.requested_input, e.input, "requested_input");
  expect_vector<S, 4>(out.achieved_input, e.input, "input");
  expect_vector<S, 3>(out.reference_euler, e.reference_euler, "reference_euler");
  expect_vector<S, 3>(out.reference_euler_rate, e.reference_euler_rate, "reference_euler_rate");
  expect_vector<S, 12>(out.errors.packed(), e.errors, "errors");
  expect_vector<S, 3>(out.commanded_accel, e.commanded_accel, "commanded_accel");
  EXPECT_NEAR(static_cast<double>(out.collective_accel), e.collective, tol<S>(e.collective));
  // Rotor speeds: relative tolerance 64 eps (they are ~300 rad/s, from a square root).
  const Eigen::Vector4d speeds = rotor_speeds_by_hand(e.input);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(static_cast<double>(out.rotor_speed(i)), speeds(i),
                64.0 * static_cast<double>(std::numeric_limits<S>::epsilon()) * speeds(i))
        << "rotor " << i + 1;
  }
}

template <class S>
class HandComputedStep : public ::testing::Test {};
TYPED_TEST_SUITE(HandComputedStep, Scalars, ScalarName);

// Case A: level hover at the origin, V = 0, Θ = Θ̇ = 0, yaw 0; reference: hover at (1, 0, 0),
// yaw 0 (every derivative zero).
//
// Altitude, eqs. (7)–(10), (14): e1 = 0, ė1 = 0, x̄6 = 0, e2 = 0, a_z = 0, ũ1 = g = 9.806.
// Position, eqs. (19)–(22): e3 = P − P_d = (−1, 0), ė3 = 0; V̄ = −k3 e3 + Ṗ_d = (2, 0);
//   e4 = V − V̄ = (−2, 0); V̄' = −k3 ė3 + P̈_d = 0; T2 u_p = −k4 e4 + V̄' − e3 = (4 + 1, 0)
//   = (5, 0).
// Transformation, eqs. (17), (18), (22), (25): u_p = M(0) a/ũ1 = (5/9.806, 0);
//   θ_d = atan(5/9.806) = 0.4715297795815411 rad (27.02°), φ_d = atan(0 · cos θ_d) = 0.
// Thrust, eq. (11): u1 = m ũ1/(cφ cθ) = 9.806 N (the state is level).
// Reference-angle derivatives (kAnalytic): the predicted acceleration of the level state is
//   zero, so ë3 = 0, ȧ = P⃛_d − k_p ė3 − k_d ë3 = 0, ä = 0; ũ̇1 = ũ̈1 = 0; ψ̇ = 0: all zero.
// Roll, eqs. (27)–(30): e7 = 0, e8 = 0, u2 = 0.
// Pitch, eqs. (31), (33): e9 = θ − θ_d = −θ_d; x̄10 = −k9 e9 = 12 θ_d; e10 = θ̇ − x̄10 = −12 θ_d;
//   x̄10' = −k9 ė9 + θ̈_d = 0; θ̈_des = −k10 e10 + x̄10' − e9 = 144 θ_d + θ_d = 145 θ_d;
//   f2 = 0 (no rates); u3 = Iyy · 145 θ_d = 2.3e-3 · 145 · 0.47152978 = 0.15725518149044396.
// Yaw, eqs. (32), (34): e11 = e12 = 0, u4 = 0.
// Rotors: w = u1/4b = 81716.67, q = u3/2lb = 11395.30 ≪ room 79216.67: no saturation;
//   Ω = (285.861, 305.143, 285.861, 265.182) rad/s.
TYPED_TEST(HandComputedStep, StateTransformationHorizontalOffset) {
  using S = TypeParam;
  quadctl::StateTransformationController<S> ctl(params<S>(), config<S>());
  ASSERT_TRUE(ctl.validation().ok);
  ControlOutput<S> out;
  ctl.step(EulerState<S>{}, hover_at<S>(S(1), S(0), S(0), S(0)), out);
  const double th = 0.4715297795815411;
  Expected e;
  e.input << 9.806, 0.0, 0.15725518149044396, 0.0;
  e.reference_euler << 0.0, th, 0.0;
  e.reference_euler_rate.setZero();
  e.errors << 0, 0, -1, 0, -2, 0, 0, 0, -th, -12.0 * th, 0, 0;
  e.commanded_accel << 5, 0, 0;
  e.collective = 9.806;
  expect_step(out, e);
  EXPECT_EQ(out.reference_euler_accel, Vector3<S>::Zero());
}

// Case A for the SAA baseline (docs/scenarios-and-metrics.md S5): a_c = P̈_d − k_p e3 − k_d ė3 = −5
// · (−1, 0) = (5, 0); ũ1 = g + a_z = 9.806 (the altitude loop is the same); θ_d = (a_x cψ + a_y
// sψ)/g = 5/9.806 = 0.5098919029165817, φ_d = (a_x sψ − a_y cψ)/g = 0; u1 = m ũ1 = 9.806 N.
// Reported e4 = ė3 + k3 e3 = (−2, 0) (eq. (21)). Pitch as in case A with θ_d = 0.50989190:
// u3 = Iyy · 145 θ_d = 0.17004894962268; e9 = −θ_d, e10 = −12 θ_d.
TYPED_TEST(HandComputedStep, SmallAngleHorizontalOffset) {
  using S = TypeParam;
  quadctl::SmallAnglePdController<S> ctl(params<S>(), config<S>());
  ControlOutput<S> out;
  ctl.step(EulerState<S>{}, hover_at<S>(S(1), S(0), S(0), S(0)), out);
  const double th = 0.5098919029165817;
  Expected e;
  e.input << 9.806, 0.0, 0.17004894962268, 0.0;
  e.reference_euler << 0.0, th, 0.0;
  e.reference_euler_rate.setZero();
  e.errors << 0, 0, -1, 0, -2, 0, 0, 0, -th, -12.0 * th, 0, 0;
  e.commanded_accel << 5, 0, 0;
  e.collective = 9.806;
  expect_step(out, e);
}

// Case B: level hover at the origin; reference (0, 0, 1), yaw 0: only a z error.
// e1 = z − z_d = −1, ė1 = 0; x̄6 = −k1 e1 = 2; e2 = ż − x̄6 = −2; x̄6' = −k1 ė1 + z̈_d = 0;
// T1 v1 = −k2 e2 + x̄6' − e1 = 4 + 1 = 5 = a_z; ũ1 = g + 5 = 14.806 (eq. (14));
// u1 = m ũ1/(cφ cθ) = 14.806 N, and for the SAA u1 = m ũ1 = 14.806 N (level state).
// No horizontal error: a = 0, φ_d = θ_d = 0, all attitude errors and torques zero.
// Rotors: all four at √(14.806/4b) = 351.2596 rad/s < 500: no saturation.
TYPED_TEST(HandComputedStep, BothMethodsAltitudeOnly) {
  using S = TypeParam;
  Expected e;
  e.input << 14.806, 0, 0, 0;
  e.reference_euler.setZero();
  e.reference_euler_rate.setZero();
  e.errors << -1, -2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0;
  e.commanded_accel << 0, 0, 5;
  e.collective = 14.806;
  {
    quadctl::StateTransformationController<S> ctl(params<S>(), config<S>());
    ControlOutput<S> out;
    ctl.step(EulerState<S>{}, hover_at<S>(S(0), S(0), S(1), S(0)), out);
    SCOPED_TRACE("state transformation");
    expect_step(out, e);
  }
  {
    quadctl::SmallAnglePdController<S> ctl(params<S>(), config<S>());
    ControlOutput<S> out;
    ctl.step(EulerState<S>{}, hover_at<S>(S(0), S(0), S(1), S(0)), out);
    SCOPED_TRACE("small angle");
    expect_step(out, e);
  }
}

// Case C: case A rotated: state level at the origin with yaw ψ = π/2, reference (1, 0, 0)
// with ψ_d = π/2. The position loop is yaw-independent: a = (5, 0). M(π/2) = [[0, 1], [1, 0]]:
// u_p = M a/ũ1 = (0, 5/9.806) → θ_d = atan(0) = 0, φ_d = atan(u22 cos θ_d) = atan(5/9.806)
// = 0.4715297795815411: a positive roll at ψ = π/2 tilts thrust towards +x (eq. (15):
// ẍ ∝ sφ sψ). Roll then mirrors case A's pitch: e7 = −φ_d, e8 = −12 φ_d,
// u2 = Ixx · 145 φ_d = 0.15725518149044396, u3 = 0; e11 = wrap(π/2 − π/2) = 0, u4 = 0.
// SAA: φ_d = (a_x sψ − a_y cψ)/g = 5/9.806 = 0.5098919029165817, θ_d = 0,
// u2 = 0.17004894962268.
// (cos(π/2) rounds to ~6e-17 in double, 4e-8 in float; its effect on θ_d is ~1e-8
// relative to the tolerance scale, inside the tolerance.)
TYPED_TEST(HandComputedStep, BothMethodsYawNinetyDegrees) {
  using S = TypeParam;
  const S half_pi = quadctl::pi<S>() / S(2);
  EulerState<S> x;
  x.euler.z() = half_pi;
  const double psi = static_cast<double>(half_pi);
  {
    quadctl::StateTransformationController<S> ctl(params<S>(), config<S>());
    ControlOutput<S> out;
    ctl.step(x, hover_at<S>(S(1), S(0), S(0), half_pi), out);
    const double ph = 0.4715297795815411;
    Expected e;
    e.input << 9.806, 0.15725518149044396, 0.0, 0.0;
    e.reference_euler << ph, 0.0, psi;
    e.reference_euler_rate.setZero();
    e.errors << 0, 0, -1, 0, -2, 0, -ph, -12.0 * ph, 0, 0, 0, 0;
    e.commanded_accel << 5, 0, 0;
    e.collective = 9.806;
    SCOPED_TRACE("state transformation");
    expect_step(out, e);
  }
  {
    quadctl::SmallAnglePdController<S> ctl(params<S>(), config<S>());
    ControlOutput<S> out;
    ctl.step(x, hover_at<S>(S(1), S(0), S(0), half_pi), out);
    const double ph = 0.5098919029165817;
    Expected e;
    e.input << 9.806, 0.17004894962268, 0.0, 0.0;
    e.reference_euler << ph, 0.0, psi;
    e.reference_euler_rate.setZero();
    e.errors << 0, 0, -1, 0, -2, 0, -ph, -12.0 * ph, 0, 0, 0, 0;
    e.commanded_accel << 5, 0, 0;
    e.collective = 9.806;
    SCOPED_TRACE("small angle");
    expect_step(out, e);
  }
}

// Case D: level at the origin, at rest, but Euler rates Θ̇ = (φ̇, θ̇, ψ̇) = (0.5, −0.3, 0.2);
// reference: hover at the origin, yaw 0. A fresh controller has Ωr = 0 (no previous step).
// Position/altitude: no error, a = 0, ũ1 = g, u1 = 9.806 N. The reference angles and their
// derivatives are zero (a = 0 and ȧ = ä = 0 since the level state predicts no horizontal
// acceleration; the ψ̇ M' a term vanishes with a).
// Roll: e7 = 0, ė7 = 0.5, x̄8 = 0, e8 = 0.5, x̄8' = −k7 ė7 = −6, φ̈_des = −k8 e8 + x̄8' − e7 = −12.
//   f1 = θ̇ψ̇ (Iyy − Izz)/Ixx − J Ωr θ̇/Ixx = (−0.06)(−2.79e-3)/2.3e-3 − 0 = 0.0727826087;
//   u2 = Ixx (φ̈_des − f1) = 2.3e-3 (−12.0727826087) = −0.0277674.
// Pitch: e9 = 0, e10 = −0.3, x̄10' = 3.6, θ̈_des = 3.6 + 3.6 = 7.2;
//   f2 = φ̇ψ̇ (Izz − Ixx)/Iyy + J Ωr φ̇/Iyy (docs/errata.md E2, E4) = 0.1 · 2.79e-3/2.3e-3 =
//   0.1213043478; u3 = Iyy (7.2 − 0.1213043478) = 0.016281.
// Yaw: e11 = 0, e12 = 0.2, x̄12' = −1.2, ψ̈_des = −1.2 − 1.2 = −2.4; f3 = φ̇θ̇(Ixx − Iyy)/Izz = 0;
//   u4 = Izz · (−2.4) = −0.012216.
// Rotors: Ω² = (75632.536, 86968.449, 79656.797, 84608.884), all within [2500, 250000].
// Second step, same state: now Ωr = −Ω1 + Ω2 − Ω3 + Ω4 (docs/errata.md E3) of the first step's
// rotor speeds = −275.013702 + 294.904136 − 282.235358 + 290.876063 = 28.531139255 rad/s, and the
// physical gyroscopic terms (docs/errata.md E4) enter f1, f2 with opposite signs:
//   f1' = f1 − J Ωr θ̇/Ixx = 0.0727826 + 0.2418857 = 0.3146683 → u2 = −0.0283237572155,
//   f2' = f2 + J Ωr φ̇/Iyy = 0.1213043 + 0.4031574 = 0.5244617 → u3 = 0.0153537379742.
TYPED_TEST(HandComputedStep, BothMethodsAttitudeRatesAndGyroscopicTerm) {
  using S = TypeParam;
  EulerState<S> x;
  x.euler_rate = Vector3<S>(S(0.5), S(-0.3), S(0.2));
  Expected e;
  e.input << 9.806, -0.0277674, 0.016281, -0.012216;
  e.reference_euler.setZero();
  e.reference_euler_rate.setZero();
  e.errors << 0, 0, 0, 0, 0, 0, 0, 0.5, 0, -0.3, 0, 0.2;
  e.commanded_accel << 0, 0, 0;
  e.collective = 9.806;
  const double omega_r = 28.531139255130995;
  auto check = [&](auto& ctl, const char* name) {
    SCOPED_TRACE(name);
    ControlOutput<S> out;
    ctl.step(x, hover_at<S>(S(0), S(0), S(0), S(0)), out);
    expect_step(out, e);
    // Ωr by the signed sum of docs/errata.md E3, from the rotor speeds. Each speed (~300 rad/s)
    // carries ≤ 64 eps relative error (checked in expect_step), so the sum ≤ 4 · 64 eps · 300.
    const double speed_tol =
        4.0 * 64.0 * static_cast<double>(std::numeric_limits<S>::epsilon()) * 300.0;
    const double by_hand =
        -static_cast<double>(out.rotor_speed(0)) + static_cast<double>(out.rotor_speed(1)) -
        static_cast<double>(out.rotor_speed(2)) + static_cast<double>(out.rotor_speed(3));
    EXPECT_NEAR(by_hand, omega_r, speed_tol);
    EXPECT_NEAR(static_cast<double>(out.omega_r), omega_r, speed_tol);
    ControlOutput<S> out2;
    ctl.step(x, hover_at<S>(S(0), S(0), S(0), S(0)), out2);
    // The Ωr error above enters u2, u3 through J Ωr Θ̇ as ≤ 6.5e-5 · 0.02 · 0.5 ≈ 7e-7 N m in
    // float (1e-15 in double), below tol<S>; the gyroscopic change itself is ~5e-4 N m.
    EXPECT_NEAR(static_cast<double>(out2.requested_input(1)), -0.028323757215475056,
                tol<S>(0.028323757215475056));
    EXPECT_NEAR(static_cast<double>(out2.requested_input(2)), 0.015353737974208243,
                tol<S>(0.015353737974208243));
    EXPECT_NEAR(static_cast<double>(out2.requested_input(3)), -0.012216, tol<S>(0.0));
  };
  quadctl::StateTransformationController<S> st(params<S>(), config<S>());
  check(st, "state transformation");
  quadctl::SmallAnglePdController<S> saa(params<S>(), config<S>());
  check(saa, "small angle");
}

// Case E: a tilted state at rest at the origin, Θ = (φ, θ, ψ) = (0.2, −0.1, 0), Θ̇ = 0;
// reference: hover at the origin, yaw 0. This exercises the tilt compensation of eq. (11) and
// the analytic reference-angle derivatives (docs/errata.md E6.3, kAnalytic).
// Altitude/position: no error, so a = 0, ũ1 = g, φ_d = θ_d = 0, and e1..e4 = 0.
// Thrust: ST u1 = m g/(cφ cθ) = 9.806/(0.98006658 · 0.99500417) = 10.055679224918215 N;
//   SAA u1 = m g = 9.806 N.
// Predicted horizontal acceleration (eq. (15)): P̈ = (u1/m)(sθ cφ, −sφ) at ψ = 0:
//   ST (−0.983881794469928, −1.9977550623043017), SAA (−0.9594523314411494, −1.94815145777637).
//   ë3 = P̈ (P̈_d = 0). Position command derivatives (PD form, k_p = 5, k_d = 4):
//   ȧ = P⃛_d − k_p ė3 − k_d ë3 = −4 P̈; with e⃛3 = ȧ − P⃛_d (the loop tracks its command):
//   ä = P⁗_d − k_p ë3 − k_d e⃛3 = −5 P̈ + 16 P̈ = 11 P̈.
// Reference-angle derivatives at a = 0, ψ = 0 (M = diag(1, −1), atan' = 1, atan'' = 0 and
//   cos θ_d's derivatives vanish at u_p = 0): θ̇_d = ȧ_x/ũ1, φ̇_d = −ȧ_y/ũ1, θ̈_d = ä_x/ũ1,
//   φ̈_d = −ä_y/ũ1 (for SAA the same with g in place of ũ1, and here ũ1 = g):
//   ST:  φ̇_d = −0.8149113042236598, θ̇_d = 0.4013386883418022,
//        φ̈_d = 2.2410060866150645,  θ̈_d = −1.103681392939956;
//   SAA: φ̇_d = −0.7946773231802449, θ̇_d = 0.39137358002902284,
//        φ̈_d = 2.1853626387456733,  θ̈_d = −1.0762773450798129.
// Roll (k7 = k8 = 12): e7 = 0.2, ė7 = −φ̇_d, e8 = ė7 + 12 e7, x̄8' = φ̈_d − 12 ė7,
//   φ̈_des = −12 e8 + x̄8' − e7:  ST e8 = 3.2149113042236603, φ̈_des = −46.31686521475278;
//   SAA e8 = 3.194677323180245, φ̈_des = −45.88689311758021.
// Pitch: e9 = −0.1, e10 = −θ̇_d − 1.2:  ST e10 = −1.6013386883418024, θ̈_des = 23.0284471272633;
//   SAA e10 = −1.591373580029023, θ̈_des = 22.816688575616737.
// No rates: f = 0, so u2 = Ixx φ̈_des, u3 = Iyy θ̈_des:
//   ST (−0.1065287899939314, 0.052965428392705585), SAA (−0.10553985417043447,
//   0.0524783837239185); u4 = 0. Rotors: |r|, |q| ≤ 7720 ≪ room ≥ 79216: no saturation.
TYPED_TEST(HandComputedStep, BothMethodsTiltedStateAnalyticDerivatives) {
  using S = TypeParam;
  EulerState<S> x;
  x.euler = Vector3<S>(S(0.2), S(-0.1), S(0));
  struct Case {
    const char* name;
    double u1, phi_rate, theta_rate, phi_accel, theta_accel, e8, e10, u2, u3;
  };
  const Case st{"state transformation", 10.055679224918215,  -0.8149113042236598,
                0.4013386883418022,     2.2410060866150645,  -1.103681392939956,
                3.2149113042236603,     -1.6013386883418024, -0.1065287899939314,
                0.052965428392705585};
  const Case saa{"small angle",        9.806,
                 -0.7946773231802449,  0.39137358002902284,
                 2.1853626387456733,   -1.0762773450798129,
                 3.194677323180245,    -1.591373580029023,
                 -0.10553985417043447, 0.0524783837239185};
  auto check = [&](auto& ctl, const Case& c) {
    SCOPED_TRACE(c.name);
    ControlOutput<S> out;
    ctl.step(x, hover_at<S>(S(0), S(0), S(0), S(0)), out);
    Expected e;
    e.input << c.u1, c.u2, c.u3, 0.0;
    e.reference_euler.setZero();
    e.reference_euler_rate << c.phi_rate, c.theta_rate, 0.0;
    e.errors << 0, 0, 0, 0, 0, 0, 0.2, c.e8, -0.1, c.e10, 0, 0;
    e.commanded_accel << 0, 0, 0;
    e.collective = 9.806;
    expect_step(out, e);
    expect_vector<S, 3>(out.reference_euler_accel, Eigen::Vector3d(c.phi_accel, c.theta_accel, 0.0),
                        "reference_euler_accel");
  };
  quadctl::StateTransformationController<S> st_ctl(params<S>(), config<S>());
  check(st_ctl, st);
  quadctl::SmallAnglePdController<S> saa_ctl(params<S>(), config<S>());
  check(saa_ctl, saa);
}

// Case D with TorqueMapping::kRigidBody: at Θ = 0, W = I, so ω = Θ̇ = (0.5, −0.3, 0.2) and
// Ẇ Θ̇ = (−θ̇ψ̇, φ̇ψ̇, −φ̇θ̇) = (0.06, 0.1, 0.15) (from Ẇ = [[0,0,−θ̇],[0,0,φ̇],[0,−φ̇,0]] at
// zero angles); ω̇_des = Θ̈_des + Ẇ Θ̇ = (−11.94, 7.3, −2.25).
// I ω = (1.15e-3, −6.9e-4, 1.018e-3); ω × Iω = (−3.054e-4 + 1.38e-4, 2.3e-4 − 5.09e-4,
// −3.45e-4 + 3.45e-4) = (−1.674e-4, −2.79e-4, 0); Ωr = 0 on the first step.
// τ = I ω̇_des + ω × (Iω + J Ωr e_z) = (−0.0276294, 0.016511, −0.0114525).
TYPED_TEST(HandComputedStep, RigidBodyTorqueMapping) {
  using S = TypeParam;
  EulerState<S> x;
  x.euler_rate = Vector3<S>(S(0.5), S(-0.3), S(0.2));
  quadctl::StateTransformationController<S> ctl(params<S>(),
                                                config<S>(quadctl::TorqueMapping::kRigidBody));
  ControlOutput<S> out;
  ctl.step(x, hover_at<S>(S(0), S(0), S(0), S(0)), out);
  Expected e;
  e.input << 9.806, -0.0276294, 0.016511, -0.0114525;
  e.reference_euler.setZero();
  e.reference_euler_rate.setZero();
  e.errors << 0, 0, 0, 0, 0, 0, 0, 0.5, 0, -0.3, 0, 0.2;
  e.commanded_accel << 0, 0, 0;
  e.collective = 9.806;
  expect_step(out, e);
}

}  // namespace
