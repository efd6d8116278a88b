// Vehicle state (geometry/vehicle_state.hpp) and NED/FRD ↔ ENU/FLU frames (geometry/frames.hpp),
// checked against independent constructions: Eigen::AngleAxis products for R = Rz Ry Rx, exact
// rotations R0·exp([ω]× t) with central differences, the library's to_euler_state of a
// RigidBodyState, Eigen quaternion products of the fixed NED/ENU and FRD/FLU rotations, and
// attitudes derived by hand (the nose-up, east-facing vehicle).
//
// Attitudes are compared as rotations: the angle of qa* ⊗ qb, 2·atan2(|vec|, |w|), which is
// the same for q and −q. Tolerances were set at about four times the worst case measured over
// 200,000 random attitudes (float and double alike, in units of ε): quaternion → angles →
// quaternion 4.6 ε (7.4 ε when the angles are rebuilt by AngleAxis): 32 ε; angles themselves
// 10 ε / cos θ: 32 ε / cos θ; ω → Θ̇ → ω 5 ε / cos²θ: 32 ε / cos²θ. Near gimbal lock (|θ|
// within 1e-16..0.1 rad of 90°) 34 ε, since the chosen φ = 0 costs up to π·16 ε more
// (vehicle_state.hpp): 128 ε.

#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/geometry/frames.hpp>
#include <quadctl/geometry/vehicle_state.hpp>
#include <quadctl/model/rigid_body_model.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

namespace {

using quadctl::ConversionStatus;
using quadctl::EulerState;
using quadctl::Matrix3;
using quadctl::Vector3;
using quadctl::VehicleState;
using quadctl_test::eps;
using quadctl_test::zyx_angle_axis;

template <class S>
using Quat = Eigen::Quaternion<S>;

template <class S>
S deg(S degrees) {
  return quadctl::deg_to_rad(degrees);
}

// Angle of the rotation between two attitudes [rad], insensitive to the sign of either.
template <class S>
S rotation_angle_between(const Quat<S>& a, const Quat<S>& b) {
  const Quat<S> d = a.normalized().conjugate() * b.normalized();
  return S(2) * std::atan2(d.vec().norm(), std::abs(d.w()));
}

template <class S>
S rotation_angle_between(const Matrix3<S>& a, const Matrix3<S>& b) {
  return rotation_angle_between(Quat<S>(a), Quat<S>(b));
}

template <class S>
bool in_ranges(const Vector3<S>& e) {
  const S p = quadctl::pi<S>();
  return e.x() > -p && e.x() <= p && e.y() >= -p / S(2) && e.y() <= p / S(2) && e.z() > -p &&
         e.z() <= p;
}

// Uniformly distributed random attitude (normalised Gaussian 4-vector), in double.
Quat<double> random_attitude(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quat<double> q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

template <class S>
Quat<S> quat_of_euler(const Vector3<S>& e) {
  return Quat<S>(zyx_angle_axis(e));
}

template <class S>
Vector3<S> euler_of(const Quat<S>& q, ConversionStatus* status = nullptr) {
  Vector3<S> e;
  const ConversionStatus st = quadctl::euler_zyx_from_quaternion(q, e);
  if (status != nullptr) *status = st;
  return e;
}

// Attitude tolerance [rad] away from gimbal lock and near it (see the file comment).
template <class S>
S attitude_tol() {
  return S(32) * eps<S>();
}
template <class S>
S lock_attitude_tol() {
  return S(128) * eps<S>();
}

template <class S>
class VehicleStateEuler : public ::testing::Test {};
TYPED_TEST_SUITE(VehicleStateEuler, quadctl_test::Scalars, quadctl_test::ScalarName);

// Quaternion → Euler → quaternion over uniformly random attitudes, compared as rotations;
// the triple is in its ranges and R(Θ) from an independent AngleAxis product matches too.
TYPED_TEST(VehicleStateEuler, RandomAttitudesRoundTrip) {
  using S = TypeParam;
  std::mt19937 rng(4711u);
  S worst(0);
  for (int i = 0; i < 5000; ++i) {
    const Quat<S> q = random_attitude(rng).cast<S>();
    ConversionStatus st;
    const Vector3<S> e = euler_of(q, &st);
    ASSERT_TRUE(st.valid);
    ASSERT_TRUE(in_ranges(e)) << e.transpose();
    const S err = rotation_angle_between(q, quadctl::quaternion_from_euler_zyx(e));
    const S err_aa = rotation_angle_between(q, quat_of_euler(e));
    worst = std::max(worst, std::max(err, err_aa));
    ASSERT_LE(err, attitude_tol<S>()) << "q = " << q.coeffs().transpose();
    ASSERT_LE(err_aa, attitude_tol<S>()) << "q = " << q.coeffs().transpose();
  }
  this->RecordProperty("worst_round_trip_angle_in_eps", std::to_string(worst / eps<S>()));
}

// Inside the ranges the angles themselves come back (away from gimbal lock and from ±π, where
// an angle may legitimately come back as its wrapped twin).
TYPED_TEST(VehicleStateEuler, AnglesInsideTheRangesComeBack) {
  using S = TypeParam;
  std::mt19937 rng(17u);
  std::uniform_real_distribution<double> roll_yaw(-3.1, 3.1);
  std::uniform_real_distribution<double> pitch(-1.5, 1.5);  // cos θ ≥ 0.07
  for (int i = 0; i < 2000; ++i) {
    const Vector3<S> e0(S(roll_yaw(rng)), S(pitch(rng)), S(roll_yaw(rng)));
    const Vector3<S> e = euler_of(quat_of_euler(e0));
    // Error of φ and ψ grows as 1/cos θ (ψ is solved from the rest, so the rotation does not).
    const S tol = S(32) * eps<S>() / std::cos(e0.y());
    EXPECT_NEAR(e.x(), e0.x(), tol) << e0.transpose();
    EXPECT_NEAR(e.y(), e0.y(), tol) << e0.transpose();
    EXPECT_NEAR(e.z(), e0.z(), tol) << e0.transpose();
  }
}

// |θ| at 89.9°, 89.999° and exactly ±90°, with roll and yaw all around (yaw across ±π too):
// the triple is finite and in range, reproduces the attitude, and at exactly ±90° reports
// gimbal lock with φ = 0 and ψ = ψ0 − φ0 (θ = +90°) or ψ0 + φ0 (θ = −90°).
TYPED_TEST(VehicleStateEuler, NearAndAtGimbalLock) {
  using S = TypeParam;
  const S p = quadctl::pi<S>();
  const S pitches[] = {deg(S(89.9)), deg(S(89.999)), p / S(2)};
  const S others[] = {S(0),
                      S(0.3),
                      S(-1.2),
                      S(2.9),
                      p - S(1e-3),
                      -(p - S(1e-3)),
                      p,
                      -p,
                      S(1.5),
                      p - S(8) * eps<S>(),
                      -p + S(8) * eps<S>()};
  for (const S pitch_abs : pitches) {
    for (const S sign : {S(1), S(-1)}) {
      const S pitch = sign * pitch_abs;
      for (const S roll : others) {
        for (const S yaw : others) {
          const Vector3<S> e0(roll, pitch, yaw);
          const Quat<S> q = quat_of_euler(e0);
          ConversionStatus st;
          const Vector3<S> e = euler_of(q, &st);
          ASSERT_TRUE(st.valid);
          ASSERT_TRUE(quadctl::all_finite(e));
          ASSERT_TRUE(in_ranges(e)) << e.transpose();
          EXPECT_LE(rotation_angle_between(q, quadctl::quaternion_from_euler_zyx(e)),
                    lock_attitude_tol<S>())
              << "e0 = " << e0.transpose() << ", e = " << e.transpose();
          if (pitch_abs == p / S(2)) {
            EXPECT_TRUE(st.gimbal_lock) << e0.transpose();
            EXPECT_EQ(e.x(), S(0));
            EXPECT_NEAR(std::abs(e.y()), p / S(2), S(4) * eps<S>());
            // θ = +90°: R depends on φ − ψ only, so ψ = ψ0 − φ0; θ = −90°: ψ = ψ0 + φ0.
            const S expected_yaw = quadctl::wrap_angle(yaw - sign * roll);
            const S d = quadctl::wrap_angle(e.z() - expected_yaw);
            EXPECT_NEAR(d, S(0), S(64) * eps<S>()) << e0.transpose() << " → " << e.transpose();
          } else {
            EXPECT_FALSE(st.gimbal_lock);
          }
        }
      }
    }
  }
}

// Exact matrices with signed zeros: atan2(−0, −1) is −π, which the ranges exclude.
TYPED_TEST(VehicleStateEuler, SignedZerosStayInTheHalfOpenRanges) {
  using S = TypeParam;
  const S p = quadctl::pi<S>();
  Vector3<S> e;
  Matrix3<S> yaw_pi;  // Rz(π) with −0 where atan2 would meet it
  yaw_pi << S(-1), S(0), S(0), S(-0.0), S(-1), S(0), S(-0.0), S(-0.0), S(1);
  EXPECT_TRUE(quadctl::euler_zyx_from_rotation(yaw_pi, e).valid);
  EXPECT_EQ(e.z(), p);
  EXPECT_EQ(e.x(), S(0));
  Matrix3<S> roll_pi;  // Rx(π)
  roll_pi << S(1), S(0), S(0), S(0), S(-1), S(0), S(0), S(-0.0), S(-1);
  EXPECT_TRUE(quadctl::euler_zyx_from_rotation(roll_pi, e).valid);
  EXPECT_EQ(e.x(), p);
  EXPECT_EQ(e.z(), S(0));
  // Exactly θ = −90° with exact zeros (Ry(−π/2)): lock, φ = 0, ψ = 0.
  Matrix3<S> pitch_down;
  pitch_down << S(0), S(0), S(-1), S(0), S(1), S(0), S(1), S(-0.0), S(-0.0);
  const ConversionStatus st = quadctl::euler_zyx_from_rotation(pitch_down, e);
  EXPECT_TRUE(st.gimbal_lock);
  EXPECT_EQ(e.x(), S(0));
  EXPECT_EQ(e.y(), -p / S(2));
  EXPECT_EQ(e.z(), S(0));
}

// The estimator's near-level attitude with 29° of yaw: (|φ|, |θ| < 1°, ψ ≈ 29°), and the same
// with −29°.
//
// Why not Eigen: `q.toRotationMatrix().eulerAngles(2, 1, 0)` (Eigen 3.4) returns its first
// angle in [0, π]. For ψ < 0 it therefore answers with the other ZYX triple of the same
// rotation, (ψ + π, π − θ, φ − π): for ψ = −29°, θ = 0.1 rad, φ = 0.05 rad it gives
// ψ' = 151°, θ' = 3.04, φ' = −3.09, the pitch of 3.04 and roll of −3.09 of the integrator's
// report. The same holds for every heading with ψ ∈ (−π, 0) (for ψ = +29° Eigen happens to
// return the near-level triple). The controllers then see |φ|, |θ| ≥ 90° and report
// kAttitudeOutOfDomain. euler_zyx_from_quaternion keeps θ ∈ [−π/2, π/2], which is the branch
// that the paper state (Assumption 1) needs, for either sign of ψ.
TYPED_TEST(VehicleStateEuler, NearLevelWithYawGivesNearLevelTriple) {
  using S = TypeParam;
  using AA = Eigen::AngleAxis<S>;
  for (const S yaw_deg : {S(29), S(-29), S(151), S(-151), S(179.9)}) {
    const Quat<S> q = Quat<S>(AA(deg(yaw_deg), Vector3<S>::UnitZ())) *
                      Quat<S>(AA(deg(S(0.5)), Vector3<S>::UnitY())) *
                      Quat<S>(AA(deg(S(-0.3)), Vector3<S>::UnitX()));
    const Vector3<S> e = euler_of(q);
    EXPECT_LT(std::abs(e.x()), deg(S(1))) << yaw_deg;
    EXPECT_LT(std::abs(e.y()), deg(S(1))) << yaw_deg;
    EXPECT_NEAR(e.x(), deg(S(-0.3)), S(1e-5));
    EXPECT_NEAR(e.y(), deg(S(0.5)), S(1e-5));
    EXPECT_NEAR(e.z(), deg(yaw_deg), S(1e-5)) << yaw_deg;
    EXPECT_TRUE(quadctl::roll_pitch_in_domain(e));
  }
  // The reported case, ψ = −29°, θ = 0.10, φ = 0.05.
  const Vector3<S> e0(S(0.05), S(0.10), deg(S(-29)));
  const Vector3<S> e = euler_of(quat_of_euler(e0));
  EXPECT_NEAR((e - e0).norm(), S(0), S(32) * eps<S>());
}

// Non-normalised quaternions are normalised first (any scale, including denormal and huge
// coefficients); q and −q give the same triple.
TYPED_TEST(VehicleStateEuler, ScaleAndSignOfTheQuaternionDoNotMatter) {
  using S = TypeParam;
  std::mt19937 rng(99u);
  // Scales down to subnormal coefficients (min()/16: the coefficients keep 4 bits less than a
  // normal number) and up to near overflow of |q|² (max()/4).
  const S scales[] = {S(3.7),
                      S(1e-3),
                      S(1e-30),
                      std::numeric_limits<S>::min() / S(16),
                      std::numeric_limits<S>::max() / S(4),
                      S(-1)};
  for (int i = 0; i < 200; ++i) {
    const Quat<S> q = random_attitude(rng).cast<S>();
    const Vector3<S> e = euler_of(q);
    for (const S k : scales) {
      const Quat<S> qk(quadctl::Vector4<S>(q.coeffs() * k));
      ConversionStatus st;
      const Vector3<S> ek = euler_of(qk, &st);
      ASSERT_TRUE(st.valid) << k;
      // Scaling rounds each coefficient by up to denorm_min/2, i.e. by denorm_min/(2|k|)
      // relative to the unit quaternion; the attitude moves by at most twice the sum of those.
      const S tol = attitude_tol<S>() + S(4) * std::numeric_limits<S>::denorm_min() / std::abs(k);
      EXPECT_LE(rotation_angle_between(quadctl::quaternion_from_euler_zyx(e),
                                       quadctl::quaternion_from_euler_zyx(ek)),
                tol)
          << "scale " << k;
    }
  }
}

// A zero, NaN or Inf quaternion is reported (valid = false) with zero angles, never NaN.
TYPED_TEST(VehicleStateEuler, ZeroAndNonFiniteQuaternionsAreReported) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  const Quat<S> bad[] = {Quat<S>(0, 0, 0, 0), Quat<S>(nan, 0, 0, 0), Quat<S>(1, 0, inf, 0),
                         Quat<S>(-inf, inf, 0, 0), Quat<S>(S(-0.0), 0, S(-0.0), 0)};
  for (const Quat<S>& q : bad) {
    Vector3<S> e(1, 2, 3);
    const ConversionStatus st = quadctl::euler_zyx_from_quaternion(q, e);
    EXPECT_FALSE(st.valid) << q.coeffs().transpose();
    EXPECT_FALSE(st.ok());
    EXPECT_EQ(e, Vector3<S>::Zero());
    Quat<S> unit;
    EXPECT_FALSE(quadctl::unit_quaternion(q, unit));
    EXPECT_TRUE(unit.coeffs() == Quat<S>::Identity().coeffs());
  }
  Matrix3<S> r = Matrix3<S>::Identity();
  r(1, 2) = nan;
  Vector3<S> e(1, 2, 3);
  EXPECT_FALSE(quadctl::euler_zyx_from_rotation(r, e).valid);
  EXPECT_EQ(e, Vector3<S>::Zero());
}

// quaternion_from_euler_zyx is the quaternion of R = Rz(ψ) Ry(θ) Rx(φ) for any angles.
TYPED_TEST(VehicleStateEuler, QuaternionFromEulerMatchesAngleAxisProduct) {
  using S = TypeParam;
  std::mt19937 rng(5u);
  std::uniform_real_distribution<double> any(-7.0, 7.0);
  for (int i = 0; i < 1000; ++i) {
    const Vector3<S> e(S(any(rng)), S(any(rng)), S(any(rng)));
    const Quat<S> q = quadctl::quaternion_from_euler_zyx(e);
    EXPECT_NEAR(q.norm(), S(1), S(8) * eps<S>());
    EXPECT_LE(rotation_angle_between(q, quat_of_euler(e)), S(32) * eps<S>()) << e.transpose();
    EXPECT_LE(rotation_angle_between(Matrix3<S>(q.toRotationMatrix()), quadctl::rotation_matrix(e)),
              S(32) * eps<S>());
  }
}

template <class S>
class VehicleStatePaper : public ::testing::Test {};
TYPED_TEST_SUITE(VehicleStatePaper, quadctl_test::Scalars, quadctl_test::ScalarName);

// Θ̇ = T ω against a central difference of the Euler angles of R(t) = R0 exp([ω]× t), the
// exact attitude under a constant body rate (exp by AngleAxis). The reference is computed in
// double for both instantiations; float is checked against it.
//
// Error of the reference: h²/6·M3 + δ/h with h = 1e-5, M3 ≲ |ω|³/cos³θ ≈ 10³ for |θ| ≤ 80°
// and |ω| ≤ 2 (≈ 2e-8), δ ≈ 1e-15 (≈ 1e-10): tolerance 4e-8 relative to 1 + |Θ̇|. Float: the
// attitude is rounded to float (6e-8), which moves φ and ψ by up to about 6e-8/cos θ and T by
// 6e-8/cos²θ: ≲ 4e-5 at 80°, the float tolerance.
TYPED_TEST(VehicleStatePaper, EulerRatesMatchFiniteDifferenceOfExactRotation) {
  using S = TypeParam;
  std::mt19937 rng(2024u);
  std::uniform_real_distribution<double> roll_yaw(-3.0, 3.0);
  std::uniform_real_distribution<double> pitch(-1.396, 1.396);  // |θ| ≤ 80°
  std::uniform_real_distribution<double> rate(-1.0, 1.0);
  const double h = 1e-5;
  const double tol = std::is_same<S, float>::value ? 4e-5 : 4e-8;  // measured: 2.4e-6, 2.3e-9
  for (int i = 0; i < 500; ++i) {
    const Vector3<double> e0(roll_yaw(rng), pitch(rng), roll_yaw(rng));
    const Vector3<double> w(rate(rng), rate(rng), rate(rng));
    const Matrix3<double> r0 = zyx_angle_axis(e0);
    const auto euler_at = [&](double t) {
      const Matrix3<double> rt =
          r0 * Eigen::AngleAxis<double>(w.norm() * t, w.normalized()).toRotationMatrix();
      Vector3<double> e;
      quadctl::euler_zyx_from_rotation(rt, e);
      return e;
    };
    const Vector3<double> ep = euler_at(h);
    const Vector3<double> em = euler_at(-h);
    Vector3<double> fd;
    for (int k = 0; k < 3; ++k) fd(k) = quadctl::wrap_angle(ep(k) - em(k)) / (2.0 * h);

    VehicleState<S> x;
    x.attitude = Quat<S>(r0.cast<S>());
    x.body_rate = w.cast<S>();
    EulerState<S> out;
    const ConversionStatus st = quadctl::to_euler_state(x, out);
    ASSERT_TRUE(st.ok());
    const Vector3<double> got = out.euler_rate.template cast<double>();
    EXPECT_LE((got - fd).norm(), tol * (1.0 + fd.norm()))
        << "e0 = " << e0.transpose() << ", ω = " << w.transpose() << ", fd = " << fd.transpose()
        << ", T ω = " << got.transpose();
  }
}

// to_vehicle_state inverts to_euler_state: ω = W Θ̇ gives back the body rate, and the attitude
// comes back as a rotation; the attitude of to_vehicle_state is R(Θ) (independent AngleAxis).
TYPED_TEST(VehicleStatePaper, PaperAndVehicleStatesRoundTrip) {
  using S = TypeParam;
  std::mt19937 rng(8u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    VehicleState<S> x;
    x.position = Vector3<double>(10 * u(rng), 10 * u(rng), 10 * u(rng)).cast<S>();
    x.velocity = Vector3<double>(3 * u(rng), 3 * u(rng), 3 * u(rng)).cast<S>();
    x.attitude = random_attitude(rng).cast<S>();
    x.body_rate = Vector3<double>(2 * u(rng), 2 * u(rng), 2 * u(rng)).cast<S>();
    EulerState<S> paper;
    ConversionStatus st = quadctl::to_euler_state(x, paper);
    ASSERT_TRUE(st.valid);
    if (st.euler_rate_limited) continue;  // not for random attitudes in practice
    EXPECT_EQ(paper.position, x.position);
    EXPECT_EQ(paper.velocity, x.velocity);
    VehicleState<S> back;
    st = quadctl::to_vehicle_state(paper, back);
    ASSERT_TRUE(st.ok());
    EXPECT_EQ(back.position, x.position);
    EXPECT_EQ(back.velocity, x.velocity);
    EXPECT_LE(rotation_angle_between(back.attitude, x.attitude), attitude_tol<S>());
    EXPECT_LE(rotation_angle_between(back.attitude, quat_of_euler(paper.euler)), attitude_tol<S>());
    // W T = I in exact arithmetic; T has 1/cos θ, so the error scales with it.
    const S cp = std::cos(paper.euler.y());
    EXPECT_LE((back.body_rate - x.body_rate).norm(), S(32) * eps<S>() / (cp * cp))
        << paper.euler.transpose();
  }
}

// The same physical state as a RigidBodyState (Euler angles, body velocity) and as a
// VehicleState (built independently: q and R by AngleAxis products, v^W = R V^B) gives the
// same paper state through the library's to_euler_state(RigidBodyState) and through
// to_euler_state(VehicleState).
TYPED_TEST(VehicleStatePaper, AgreesWithRigidBodyToEulerState) {
  using S = TypeParam;
  std::mt19937 rng(31u);
  std::uniform_real_distribution<double> roll(-1.4, 1.4);
  std::uniform_real_distribution<double> yaw(-3.1, 3.1);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 1000; ++i) {
    quadctl::RigidBodyState<S> rb;
    rb.position = Vector3<double>(u(rng), u(rng), u(rng)).cast<S>();
    rb.euler = Vector3<double>(roll(rng), roll(rng), yaw(rng)).cast<S>();
    rb.body_velocity = Vector3<double>(u(rng), u(rng), u(rng)).cast<S>();
    rb.body_rate = Vector3<double>(u(rng), u(rng), u(rng)).cast<S>();
    const EulerState<S> expected = quadctl::to_euler_state(rb);

    VehicleState<S> vs;
    const Matrix3<S> r = zyx_angle_axis(rb.euler);
    vs.position = rb.position;
    vs.velocity = r * rb.body_velocity;
    vs.attitude = Quat<S>(r);
    vs.body_rate = rb.body_rate;
    EulerState<S> got;
    ASSERT_TRUE(quadctl::to_euler_state(vs, got).ok());

    // Tolerances: about four times the worst case measured over 100,000 such states (in ε,
    // float and double alike): velocities 15 ε (|v| ≤ 3.5 m/s): 64 ε; angles 9 ε / cos²θ:
    // 32 ε / cos²θ; Euler rates 17 ε / cos²θ: 64 ε / cos²θ.
    const S cp = std::cos(rb.euler.y());
    const S angle_tol = S(32) * eps<S>() / (cp * cp);
    const S velocity_tol = S(64) * eps<S>();
    EXPECT_EQ(got.position, expected.position);
    EXPECT_LE((got.velocity - expected.velocity).norm(), velocity_tol);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(quadctl::wrap_angle(got.euler(k) - expected.euler(k)), S(0), angle_tol) << k;
    }
    EXPECT_LE((got.euler_rate - expected.euler_rate).norm(), S(2) * angle_tol)
        << rb.euler.transpose();

    // from_rigid_body_state builds the same vehicle state, and to_rigid_body_state inverts it.
    VehicleState<S> from_rb;
    ASSERT_TRUE(quadctl::from_rigid_body_state(rb, from_rb).ok());
    EXPECT_LE(rotation_angle_between(from_rb.attitude, vs.attitude), attitude_tol<S>());
    EXPECT_LE((from_rb.velocity - vs.velocity).norm(), velocity_tol);
    EXPECT_EQ(from_rb.body_rate, rb.body_rate);
    quadctl::RigidBodyState<S> back;
    ASSERT_TRUE(quadctl::to_rigid_body_state(from_rb, back).ok());
    EXPECT_EQ(back.position, rb.position);
    EXPECT_LE((back.euler - rb.euler).norm(), angle_tol);
    EXPECT_LE((back.body_velocity - rb.body_velocity).norm(), velocity_tol);
    EXPECT_EQ(back.body_rate, rb.body_rate);
  }
}

// T is singular at θ = ±90°: the Euler rates stay finite and bounded, the guard is reported
// (and maps to kAttitudeOutOfDomain); short of the guard T is used as it is.
TYPED_TEST(VehicleStatePaper, EulerRateSingularityIsGuarded) {
  using S = TypeParam;
  using AA = Eigen::AngleAxis<S>;
  const Vector3<S> w(S(0.3), S(-0.7), S(1.1));
  for (const S sign : {S(1), S(-1)}) {
    VehicleState<S> x;
    x.attitude = Quat<S>(AA(S(0.4), Vector3<S>::UnitZ())) *
                 Quat<S>(AA(sign * quadctl::pi<S>() / S(2), Vector3<S>::UnitY()));
    x.body_rate = w;
    EulerState<S> out;
    const ConversionStatus st = quadctl::to_euler_state(x, out);
    EXPECT_TRUE(st.valid);
    EXPECT_TRUE(st.gimbal_lock);
    EXPECT_TRUE(st.euler_rate_limited);
    EXPECT_FALSE(st.ok());
    EXPECT_TRUE(out.is_finite());
    const S guard = quadctl::default_min_cos_pitch<S>();
    EXPECT_LE(out.euler_rate.norm(), w.norm() * (S(1) + S(2) / guard));
    // θ̇ = cφ q − sφ r does not involve cos θ: exact even here (φ = 0 at lock).
    EXPECT_NEAR(out.euler_rate.y(), w.y(), S(4) * eps<S>());
    const quadctl::Status status = st.as_status();
    EXPECT_TRUE(status.has(quadctl::StatusFlag::kAttitudeOutOfDomain));
    EXPECT_FALSE(status.is_error());
  }
  // 89.9°: no guard; Θ̇ is T(Θ) ω with the angles found.
  {
    VehicleState<S> x;
    x.attitude = quat_of_euler(Vector3<S>(S(0.2), deg(S(89.9)), S(-2.0)));
    x.body_rate = w;
    EulerState<S> out;
    const ConversionStatus st = quadctl::to_euler_state(x, out);
    EXPECT_TRUE(st.ok());
    const Vector3<S> expected = quadctl::euler_rate_matrix(quadctl::EulerTrig<S>(out.euler)) * w;
    EXPECT_EQ(out.euler_rate, expected);
  }
  // A caller's guard, cos 85°: at 88° T is evaluated with cos θ = cos 85°.
  {
    const S guard = std::cos(deg(S(85)));
    VehicleState<S> x;
    x.attitude = quat_of_euler(Vector3<S>(S(0.2), deg(S(88)), S(1.0)));
    x.body_rate = w;
    EulerState<S> out;
    const ConversionStatus st = quadctl::to_euler_state(x, out, guard);
    EXPECT_TRUE(st.valid);
    EXPECT_FALSE(st.gimbal_lock);
    EXPECT_TRUE(st.euler_rate_limited);
    quadctl::EulerTrig<S> trig(out.euler);
    trig.cp = guard;
    EXPECT_EQ(out.euler_rate, quadctl::euler_rate_matrix(trig) * w);
    // Guards outside (0, 1] fall back to the default: no flag at 88°.
    for (const S bad : {S(0), S(-1), S(2), std::numeric_limits<S>::quiet_NaN()}) {
      EXPECT_TRUE(quadctl::to_euler_state(x, out, bad).ok()) << bad;
    }
  }
}

// Non-finite inputs, a zero quaternion and an overflowing T ω: valid = false, a zero (finite)
// output, and kNonFiniteState through as_status().
TYPED_TEST(VehicleStatePaper, InvalidInputsAreReportedNeverNaN) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  const S big = std::numeric_limits<S>::max();
  std::vector<VehicleState<S>> bad(6);
  bad[0].attitude = Quat<S>(0, 0, 0, 0);
  bad[1].attitude = Quat<S>(nan, 0, 0, 0);
  bad[2].position.x() = inf;
  bad[3].velocity.z() = nan;
  bad[4].body_rate.y() = -inf;
  bad[5].attitude = quat_of_euler(Vector3<S>(S(0.3), S(1.2), S(0)));  // T ω overflows
  bad[5].body_rate = Vector3<S>(big, big, big);
  for (const VehicleState<S>& x : bad) {
    EulerState<S> out;
    out.position.setConstant(S(5));
    const ConversionStatus st = quadctl::to_euler_state(x, out);
    EXPECT_FALSE(st.valid);
    EXPECT_TRUE(st.as_status().has(quadctl::StatusFlag::kNonFiniteState));
    EXPECT_TRUE(st.as_status().is_error());
    EXPECT_TRUE(out.is_finite());
    EXPECT_EQ(out.position, Vector3<S>::Zero());
    EXPECT_EQ(out.euler_rate, Vector3<S>::Zero());
  }
  // to_rigid_body_state: the same rule (no T, so the huge rate passes through unchanged).
  quadctl::RigidBodyState<S> rb;
  EXPECT_FALSE(quadctl::to_rigid_body_state(bad[0], rb).valid);
  EXPECT_TRUE(rb.is_finite());
  EXPECT_FALSE(quadctl::to_rigid_body_state(bad[2], rb).valid);
  EXPECT_TRUE(quadctl::to_rigid_body_state(bad[5], rb).valid);

  // to_vehicle_state / from_rigid_body_state: NaN in or overflow → valid = false, identity.
  EulerState<S> p;
  p.euler_rate.x() = nan;
  VehicleState<S> v;
  EXPECT_FALSE(quadctl::to_vehicle_state(p, v).valid);
  EXPECT_TRUE(v.is_finite());
  EXPECT_TRUE(v.attitude.coeffs() == Quat<S>::Identity().coeffs());
  p = EulerState<S>{};
  p.euler = Vector3<S>(S(0.5), S(0.5), S(0));
  p.euler_rate = Vector3<S>(big, big, big);  // W Θ̇ overflows
  EXPECT_FALSE(quadctl::to_vehicle_state(p, v).valid);
  EXPECT_TRUE(v.is_finite());
  quadctl::RigidBodyState<S> rbin;
  rbin.body_velocity.x() = inf;
  EXPECT_FALSE(quadctl::from_rigid_body_state(rbin, v).valid);
  EXPECT_TRUE(v.is_finite());

  VehicleState<S> fine;
  EXPECT_TRUE(fine.is_finite());
  fine.attitude.w() = nan;
  EXPECT_FALSE(fine.is_finite());
}

template <class S>
class FramesNedEnu : public ::testing::Test {};
TYPED_TEST_SUITE(FramesNedEnu, quadctl_test::Scalars, quadctl_test::ScalarName);

// Nose up 10° while facing east, in PX4's NED/FRD: q_ned_frd = Rz(90°) Ry(10°) (PX4's ZYX
// yaw 90° = east; positive pitch about FRD's right axis raises the nose).
//
// Expected in ENU/FLU, derived by hand: the nose (body x) points east and 10° up, i.e.
// (cos 10°, 0, sin 10°) in ENU. Body x in the world is the first column of
// R = Rz(ψ) Ry(θ) Rx(φ), (cψ cθ, sψ cθ, −sθ), so ψ = 0 (facing east is ENU yaw 0) and
// −sin θ = sin 10°: θ = −10°. Nose-up is negative pitch in quadctl's convention because FLU's
// y axis points left: a positive rotation about "left" tips the nose down. The wings are
// level: body y (left) points north, (0, 1, 0), and body z (up) is (−sin 10°, 0, cos 10°).
// So q_enu_flu = AngleAxis(−10°, y) and the ZYX triple is (0, −10°, 0), which is also
// euler_ned_frd_to_enu_flu(0, 10°, 90°) = (φ, −θ, 90° − ψ).
TYPED_TEST(FramesNedEnu, NoseUpFacingEastGivesExpectedEnuAttitude) {
  using S = TypeParam;
  using AA = Eigen::AngleAxis<S>;
  const Quat<S> q_ned_frd =
      Quat<S>(AA(deg(S(90)), Vector3<S>::UnitZ())) * Quat<S>(AA(deg(S(10)), Vector3<S>::UnitY()));
  const Quat<S> q = quadctl::ned_frd_to_enu_flu(q_ned_frd);
  const Quat<S> expected(AA(deg(S(-10)), Vector3<S>::UnitY()));
  EXPECT_LE(rotation_angle_between(q, expected), S(16) * eps<S>());
  const S tol = S(8) * eps<S>();
  EXPECT_LE(
      (q * Vector3<S>::UnitX() - Vector3<S>(std::cos(deg(S(10))), 0, std::sin(deg(S(10))))).norm(),
      tol);
  EXPECT_LE((q * Vector3<S>::UnitY() - Vector3<S>::UnitY()).norm(), tol);
  EXPECT_LE(
      (q * Vector3<S>::UnitZ() - Vector3<S>(-std::sin(deg(S(10))), 0, std::cos(deg(S(10))))).norm(),
      tol);
  const Vector3<S> e = euler_of(q);
  EXPECT_NEAR(e.x(), S(0), tol);
  EXPECT_NEAR(e.y(), deg(S(-10)), tol);
  EXPECT_NEAR(e.z(), S(0), tol);
  const Vector3<S> e_map =
      quadctl::euler_ned_frd_to_enu_flu(Vector3<S>(S(0), deg(S(10)), deg(S(90))));
  EXPECT_LE((e_map - Vector3<S>(S(0), deg(S(-10)), S(0))).norm(), tol);
  // A level vehicle facing north (identity in NED) faces +90° of ENU yaw.
  const Quat<S> north = quadctl::ned_frd_to_enu_flu(Quat<S>::Identity());
  EXPECT_LE(rotation_angle_between(north, Quat<S>(AA(deg(S(90)), Vector3<S>::UnitZ()))),
            S(8) * eps<S>());
  EXPECT_GT(north.w(), S(0));
}

// The written-out attitude map equals the quaternion product q_ned_to_enu ⊗ q ⊗ q_frd_to_flu
// (Eigen's product of the two fixed rotations, up to the documented sign) and the exact matrix
// map C R D; the Euler map (φ, −θ, π/2 − ψ) describes the same attitude.
TYPED_TEST(FramesNedEnu, AttitudeMapMatchesFixedRotations) {
  using S = TypeParam;
  Matrix3<S> c;
  c << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Matrix3<S> d = Vector3<S>(1, -1, -1).asDiagonal();
  EXPECT_LE(
      rotation_angle_between(Matrix3<S>(quadctl::ned_to_enu_quaternion<S>().toRotationMatrix()), c),
      S(8) * eps<S>());
  EXPECT_LE(
      rotation_angle_between(Matrix3<S>(quadctl::frd_to_flu_quaternion<S>().toRotationMatrix()), d),
      S(8) * eps<S>());
  std::mt19937 rng(77u);
  std::uniform_real_distribution<double> roll_yaw(-3.1, 3.1);
  std::uniform_real_distribution<double> pitch(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const Quat<S> q_ned = random_attitude(rng).cast<S>();
    const Quat<S> q_enu = quadctl::ned_frd_to_enu_flu(q_ned);
    const Quat<S> product =
        quadctl::ned_to_enu_quaternion<S>() * q_ned * quadctl::frd_to_flu_quaternion<S>();
    EXPECT_LE((q_enu.coeffs() + product.coeffs()).norm(), S(8) * eps<S>());  // = −product
    const Matrix3<S> r_ned = q_ned.toRotationMatrix();
    const Matrix3<S> r_enu = quadctl::ned_frd_to_enu_flu(r_ned);
    EXPECT_EQ(r_enu, Matrix3<S>(c * r_ned * d));  // exact: only signs and swaps
    EXPECT_EQ(quadctl::enu_flu_to_ned_frd(r_enu), r_ned);
    EXPECT_LE(rotation_angle_between(Matrix3<S>(q_enu.toRotationMatrix()), r_enu),
              S(16) * eps<S>());

    const Vector3<S> e_ned(S(roll_yaw(rng)), S(pitch(rng)), S(roll_yaw(rng)));
    const Vector3<S> e_enu = quadctl::euler_ned_frd_to_enu_flu(e_ned);
    EXPECT_TRUE(in_ranges(e_enu));
    EXPECT_LE(rotation_angle_between(quat_of_euler(e_enu),
                                     quadctl::ned_frd_to_enu_flu(quat_of_euler(e_ned))),
              S(32) * eps<S>())
        << e_ned.transpose();
    const Vector3<S> e_back = quadctl::euler_enu_flu_to_ned_frd(e_enu);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(quadctl::wrap_angle(e_back(k) - e_ned(k)), S(0), S(8) * eps<S>());
    }
  }
}

// Position and velocity (NED → ENU: x_enu = y_ned, y_enu = x_ned, z_enu = −z_ned), body rates
// (FRD → FLU: (p, −q, −r)); NED → ENU → NED is exact for all of them; the attitude comes back
// as the same quaternion (not its negative) to a few ε.
TYPED_TEST(FramesNedEnu, VectorMapsAndRoundTrips) {
  using S = TypeParam;
  EXPECT_EQ(quadctl::ned_to_enu(Vector3<S>(1, 2, 3)), Vector3<S>(2, 1, -3));
  EXPECT_EQ(quadctl::enu_to_ned(Vector3<S>(2, 1, -3)), Vector3<S>(1, 2, 3));
  EXPECT_EQ(quadctl::frd_to_flu(Vector3<S>(S(0.1), S(0.2), S(0.3))),
            Vector3<S>(S(0.1), S(-0.2), S(-0.3)));
  EXPECT_EQ(quadctl::flu_to_frd(Vector3<S>(S(0.1), S(-0.2), S(-0.3))),
            Vector3<S>(S(0.1), S(0.2), S(0.3)));

  std::mt19937 rng(123u);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (int i = 0; i < 1000; ++i) {
    quadctl::NedFrdState<S> px4;
    px4.position_ned = Vector3<double>(u(rng), u(rng), u(rng)).cast<S>();
    px4.velocity_ned = Vector3<double>(u(rng), u(rng), u(rng)).cast<S>();
    px4.attitude = random_attitude(rng).cast<S>();
    px4.body_rate_frd = Vector3<double>(u(rng), u(rng), u(rng)).cast<S>();
    const VehicleState<S> enu = quadctl::from_ned_frd(px4);
    EXPECT_EQ(enu.position, quadctl::ned_to_enu(px4.position_ned));
    EXPECT_EQ(enu.position.x(), px4.position_ned.y());
    EXPECT_EQ(enu.position.y(), px4.position_ned.x());
    EXPECT_EQ(enu.position.z(), -px4.position_ned.z());
    EXPECT_EQ(enu.velocity.z(), -px4.velocity_ned.z());
    EXPECT_EQ(enu.body_rate,
              Vector3<S>(px4.body_rate_frd.x(), -px4.body_rate_frd.y(), -px4.body_rate_frd.z()));
    // Vectors expressed in the body: v^W = q v^B in both conventions, for the same vector.
    const Vector3<S> v_frd = Vector3<double>(u(rng), u(rng), u(rng)).cast<S>();
    const Vector3<S> v_ned = px4.attitude * v_frd;
    EXPECT_LE((enu.attitude * quadctl::frd_to_flu(v_frd) - quadctl::ned_to_enu(v_ned)).norm(),
              S(16) * eps<S>() * v_frd.norm());

    const quadctl::NedFrdState<S> back = quadctl::to_ned_frd(enu);
    EXPECT_EQ(back.position_ned, px4.position_ned);
    EXPECT_EQ(back.velocity_ned, px4.velocity_ned);
    EXPECT_EQ(back.body_rate_frd, px4.body_rate_frd);
    EXPECT_LE((back.attitude.coeffs() - px4.attitude.coeffs()).norm(), S(4) * eps<S>());
  }
}

// A PX4 hover state all the way to the paper state: level, facing north at 10 m altitude,
// climbing at 1 m/s, yawing clockwise (seen from above) at 0.2 rad/s.
TYPED_TEST(FramesNedEnu, Px4HoverToEulerState) {
  using S = TypeParam;
  const VehicleState<S> x =
      quadctl::from_ned_frd(Vector3<S>(S(5), S(-3), S(-10)), Vector3<S>(S(0), S(0), S(-1)),
                            Quat<S>::Identity(), Vector3<S>(S(0), S(0), S(0.2)));
  EulerState<S> p;
  ASSERT_TRUE(quadctl::to_euler_state(x, p).ok());
  const S tol = S(8) * eps<S>();
  EXPECT_EQ(p.position, Vector3<S>(S(-3), S(5), S(10)));
  EXPECT_EQ(p.velocity, Vector3<S>(S(0), S(0), S(1)));
  EXPECT_NEAR(p.euler.x(), S(0), tol);
  EXPECT_NEAR(p.euler.y(), S(0), tol);
  EXPECT_NEAR(p.euler.z(), quadctl::pi<S>() / S(2), tol);  // north = +90° from east
  // Clockwise seen from above increases PX4's heading and decreases quadctl's yaw.
  EXPECT_NEAR(p.euler_rate.z(), S(-0.2), tol);
  EXPECT_NEAR(p.euler_rate.x(), S(0), tol);
  EXPECT_NEAR(p.euler_rate.y(), S(0), tol);
}

}  // namespace
