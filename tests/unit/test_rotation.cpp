// ZYX Euler kinematics (geometry/rotation.hpp) checked against independent constructions:
// Eigen::AngleAxis products, the hand-written third column of eq. (3), exact rotations
// R0·exp([ω]× t) and central finite differences.
//
// Tolerances: an entry of R is a sum of at most 3 products of 3 sines/cosines, so its
// rounding error is a few ulps; we allow 16·eps (32·eps for products of two matrices).
// Central differences: error ≤ h²/6·M3 + δ/h, where M3 bounds the third derivative of the
// differenced function and δ bounds the rounding error of one evaluation; h is chosen per
// type near the optimum (eps)^(1/3) and the bound is doubled as a safety factor.

#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/quadctl.hpp>

#include <cmath>
#include <limits>
#include <vector>

namespace {

using quadctl::Matrix3;
using quadctl::Vector3;

using quadctl_test::eps;

using quadctl_test::zyx_angle_axis;

// ZYX angles of a rotation matrix (|θ| < π/2), written out by hand.
template <class Scalar>
Vector3<Scalar> zyx_angles_of(const Matrix3<Scalar>& r) {
  return Vector3<Scalar>(std::atan2(r(2, 1), r(2, 2)),
                         std::atan2(-r(2, 0), std::hypot(r(2, 1), r(2, 2))),
                         std::atan2(r(1, 0), r(0, 0)));
}

template <class Scalar>
Scalar wrap(Scalar a) {
  return quadctl::wrap_angle(a);
}

// Vee of the skew-symmetric part of a matrix: [w]× ↦ w.
template <class Scalar>
Vector3<Scalar> vee(const Matrix3<Scalar>& m) {
  return Vector3<Scalar>(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) / Scalar(2);
}

// Central-difference error bound (see the file comment), doubled.
template <class Scalar>
Scalar fd_tolerance(Scalar h, Scalar m3, Scalar delta) {
  return Scalar(2) * (h * h / Scalar(6) * m3 + delta / h);
}

// Step near the optimum of h²/6·M3 + δ/h for δ ~ eps, M3 ~ 10..50.
template <class Scalar>
Scalar fd_step() {
  return std::is_same<Scalar, float>::value ? Scalar(1e-2) : Scalar(1e-5);
}

// A grid of angles covering all quadrants of roll and yaw and pitch up to ±1.4 rad.
template <class Scalar>
std::vector<Vector3<Scalar>> angle_grid() {
  std::vector<Vector3<Scalar>> out;
  const Scalar rolls[] = {Scalar(-3.0), Scalar(-1.2), Scalar(0), Scalar(0.4), Scalar(2.5)};
  const Scalar pitches[] = {Scalar(-1.4), Scalar(-0.3), Scalar(0), Scalar(0.7), Scalar(1.4)};
  const Scalar yaws[] = {Scalar(-2.9), Scalar(-0.5), Scalar(0), Scalar(1.1), Scalar(3.1)};
  for (Scalar r : rolls)
    for (Scalar p : pitches)
      for (Scalar y : yaws) out.emplace_back(r, p, y);
  return out;
}

template <class Scalar>
class RotationKinematics : public ::testing::Test {};
TYPED_TEST_SUITE(RotationKinematics, quadctl_test::Scalars, quadctl_test::ScalarName);

TYPED_TEST(RotationKinematics, RotationIsOrthogonalWithUnitDeterminant) {
  using S = TypeParam;
  const S tol = S(32) * eps<S>();
  for (const Vector3<S>& e : angle_grid<S>()) {
    const Matrix3<S> r = quadctl::rotation_matrix(e);
    const Matrix3<S> rrt = r * r.transpose();
    const Matrix3<S> rtr = r.transpose() * r;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const S expected = i == j ? S(1) : S(0);
        EXPECT_NEAR(rrt(i, j), expected, tol) << "R Rᵀ at " << e.transpose();
        EXPECT_NEAR(rtr(i, j), expected, tol) << "Rᵀ R at " << e.transpose();
      }
    }
    EXPECT_NEAR(r.determinant(), S(1), tol) << "det R at " << e.transpose();
  }
}

TYPED_TEST(RotationKinematics, RotationEqualsAngleAxisProductZyx) {
  using S = TypeParam;
  const S tol = S(16) * eps<S>();
  for (const Vector3<S>& e : angle_grid<S>()) {
    const Matrix3<S> r = quadctl::rotation_matrix(e);
    const Matrix3<S> ref = zyx_angle_axis(e);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(r(i, j), ref(i, j), tol) << "(" << i << "," << j << ") at " << e.transpose();
  }
  // A body x axis rotated by pure yaw +90° points along world +y (z up, counter-clockwise).
  const Vector3<S> bx =
      quadctl::rotation_matrix(Vector3<S>(0, 0, quadctl::pi<S>() / S(2))) * Vector3<S>::UnitX();
  EXPECT_NEAR(bx.y(), S(1), tol);
  // Positive roll tilts the body y axis up (+z): right-handed rotation about x.
  const Vector3<S> by = quadctl::rotation_matrix(Vector3<S>(S(0.5), 0, 0)) * Vector3<S>::UnitY();
  EXPECT_NEAR(by.z(), std::sin(S(0.5)), tol);
}

TYPED_TEST(RotationKinematics, ThirdColumnIsTheThrustDirectionOfEquation3) {
  using S = TypeParam;
  const S tol = S(8) * eps<S>();
  for (const Vector3<S>& e : angle_grid<S>()) {
    const S phi = e.x();
    const S theta = e.y();
    const S psi = e.z();
    // Eq. (3): ẍ, ÿ, z̈ + g are u1/m times these.
    const Vector3<S> eq3(
        std::cos(phi) * std::sin(theta) * std::cos(psi) + std::sin(phi) * std::sin(psi),
        std::cos(phi) * std::sin(theta) * std::sin(psi) - std::sin(phi) * std::cos(psi),
        std::cos(phi) * std::cos(theta));
    const Matrix3<S> r = quadctl::rotation_matrix(e);
    const Vector3<S> td = quadctl::thrust_direction(quadctl::EulerTrig<S>(e));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(r(i, 2), eq3(i), tol) << "R col 3, row " << i << " at " << e.transpose();
      EXPECT_NEAR(td(i), eq3(i), tol) << "thrust_direction, row " << i << " at " << e.transpose();
    }
  }
}

TYPED_TEST(RotationKinematics, BodyRateMatrixIsTheInverseOfEulerRateMatrix) {
  using S = TypeParam;
  for (const Vector3<S>& e : angle_grid<S>()) {
    const quadctl::EulerTrig<S> trig(e);
    const Matrix3<S> t = quadctl::euler_rate_matrix(trig);
    const Matrix3<S> w = quadctl::body_rate_matrix(trig);
    // |T| grows like 1/cos θ; a product's rounding is ~3 eps |T||W|.
    const S tol = S(32) * eps<S>() / (std::cos(e.y()) * std::cos(e.y()));
    const Matrix3<S> tw = t * w;
    const Matrix3<S> wt = w * t;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const S expected = i == j ? S(1) : S(0);
        EXPECT_NEAR(tw(i, j), expected, tol) << "T W at " << e.transpose();
        EXPECT_NEAR(wt(i, j), expected, tol) << "W T at " << e.transpose();
      }
    }
  }
}

// Exact rotation at constant body rate ω: R(t) = R0 exp([ω]× t), so RᵀṘ = [ω]×.
// Central differences of its ZYX angles (extracted by hand) must equal T(Θ) ω.
TYPED_TEST(RotationKinematics, EulerRateMatrixMapsBodyRatesToAngleRatesOfExactMotion) {
  using S = TypeParam;
  const Vector3<S> e0(S(0.3), S(-0.4), S(0.8));
  const Matrix3<S> r0 = zyx_angle_axis(e0);
  const Vector3<S> omega(S(0.6), S(0.3), S(0.7));  // |ω| ≈ 0.97 rad/s
  const S rate = omega.norm();
  const Vector3<S> axis = omega / rate;
  const auto exact_angles = [&](S t) {
    return zyx_angles_of<S>(r0 * Eigen::AngleAxis<S>(rate * t, axis).toRotationMatrix());
  };
  const S h = fd_step<S>();
  // Over t ∈ [0, 1.5] the pitch stays within |θ| < 0.55 rad; |Θ'''| ≲ 50 rad/s³ (each
  // derivative of the rational trig expressions gains ≲ 3|ω|/cos θ). δ: atan2 of
  // entries with error ~4 eps, amplified by ≲ 1/cos θ: δ ≈ 8 eps.
  const S tol = fd_tolerance<S>(h, S(50), S(8) * eps<S>());
  for (int k = 0; k <= 15; ++k) {
    const S t = S(0.1) * static_cast<S>(k);
    const Vector3<S> e = exact_angles(t);
    ASSERT_LT(std::abs(e.y()), S(0.55));
    const Vector3<S> ep = exact_angles(t + h);
    const Vector3<S> em = exact_angles(t - h);
    Vector3<S> fd;
    for (int i = 0; i < 3; ++i) fd(i) = wrap<S>(ep(i) - em(i)) / (S(2) * h);
    const Vector3<S> predicted = quadctl::euler_rate_matrix(quadctl::EulerTrig<S>(e)) * omega;
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(predicted(i), fd(i), tol) << "angle " << i << " at t = " << t;
  }
}

// The rigid-body model integrated with RK4 (Θ̇ = T ω inside the model) reproduces the exact
// attitude of a spherical body under a constant torque along its spin axis:
// ω(t) = (w0 + α t) n, R(t) = R0 · AngleAxis(w0 t + α t²/2, n).
TYPED_TEST(RotationKinematics, RigidBodyAttitudeMatchesExactConstantTorqueRotation) {
  using S = TypeParam;
  quadctl::QuadrotorParameters<S> p;
  p.inertia_xx = p.inertia_yy = p.inertia_zz = S(3e-3);  // spherical: ω × Iω = 0
  const quadctl::RigidBodyModel<S> model(p);
  const Vector3<S> n = Vector3<S>(S(0.4), S(-0.5), S(0.77)).normalized();
  const S w0 = S(0.6);
  const S alpha = S(0.4);  // rad/s²
  quadctl::RigidBodyState<S> x;
  x.euler = Vector3<S>(S(0.2), S(0.1), S(-0.6));
  x.body_rate = w0 * n;
  quadctl::PlantInput<S> in;
  in.u(0) = p.mass * p.gravity;  // irrelevant for the attitude
  in.u.template tail<3>() = p.inertia_xx * alpha * n;
  in.omega_r = S(0);  // no rotor gyroscopic torque
  const Matrix3<S> r0 = zyx_angle_axis(x.euler);
  const S duration = S(2);
  const int steps = 200;
  const auto f = [&](S, const quadctl::RigidBodyState<S>& s) { return model.derivative(s, in); };
  const quadctl::RigidBodyState<S> xe = quadctl::rk4_integrate(f, S(0), x, duration, steps);
  const Matrix3<S> exact =
      r0 *
      Eigen::AngleAxis<S>(w0 * duration + alpha * duration * duration / S(2), n).toRotationMatrix();
  const Matrix3<S> integrated = zyx_angle_axis(xe.euler);
  // RK4 truncation: h = 0.01, |Θ⁽⁵⁾| ≲ 1e2 → global ≲ T h⁴ M5 / 120 ≈ 2e-8; float adds
  // rounding of ~steps · eps ≈ 2.4e-5 (worst case, linear accumulation).
  const S tol = std::is_same<S, float>::value ? S(5e-5) : S(1e-7);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(integrated(i, j), exact(i, j), tol);
  const Vector3<S> rate_end = (w0 + alpha * duration) * n;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(xe.body_rate(i), rate_end(i), S(steps) * S(8) * eps<S>());
}

// Along a smooth trajectory of angles Θ(t): ω = W(Θ) Θ̇ equals the body rate vee(Rᵀ Ṙ) of the
// rotation built with AngleAxis, and dW/dt equals body_rate_matrix_derivative(Θ, Θ̇).
TYPED_TEST(RotationKinematics, BodyRateMatrixAndItsDerivativeMatchFiniteDifferences) {
  using S = TypeParam;
  const auto angles = [](S t) {
    return Vector3<S>(S(0.1) + S(0.4) * std::sin(S(1.3) * t), S(0.5) * std::cos(S(0.9) * t),
                      S(0.3) + S(1.5) * std::sin(S(0.7) * t));
  };
  const auto angle_rates = [](S t) {  // derivative of angles(t), by hand
    return Vector3<S>(S(0.4) * S(1.3) * std::cos(S(1.3) * t),
                      -S(0.5) * S(0.9) * std::sin(S(0.9) * t),
                      S(1.5) * S(0.7) * std::cos(S(0.7) * t));
  };
  const auto w_of = [&](S t) {
    return quadctl::body_rate_matrix(quadctl::EulerTrig<S>(angles(t)));
  };
  const S h = fd_step<S>();
  // |Θ̇| ≤ 2 rad/s and frequencies ≤ 1.3 rad/s: third derivatives of the trig entries of R
  // and W are ≲ (2 + 1.3)³ ≈ 36; take M3 = 40. δ ≈ 4 eps (entries ≤ 1).
  const S tol = fd_tolerance<S>(h, S(40), S(4) * eps<S>());
  for (int k = 0; k <= 20; ++k) {
    const S t = S(0.37) * static_cast<S>(k);
    const Vector3<S> e = angles(t);
    const Vector3<S> de = angle_rates(t);
    const quadctl::EulerTrig<S> trig(e);
    // ω from the rotation itself: Rᵀ Ṙ = [ω]×.
    const Matrix3<S> rdot =
        (zyx_angle_axis<S>(angles(t + h)) - zyx_angle_axis<S>(angles(t - h))) / (S(2) * h);
    const Vector3<S> omega_fd = vee<S>(zyx_angle_axis<S>(e).transpose() * rdot);
    const Vector3<S> omega = quadctl::body_rate_matrix(trig) * de;
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(omega(i), omega_fd(i), S(3) * tol) << "ω_" << i << " at t = " << t;
    const Matrix3<S> wdot_fd = (w_of(t + h) - w_of(t - h)) / (S(2) * h);
    const Matrix3<S> wdot = quadctl::body_rate_matrix_derivative(trig, de);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(wdot(i, j), wdot_fd(i, j), tol) << "Ẇ(" << i << "," << j << ") at t = " << t;
  }
}

}  // namespace
