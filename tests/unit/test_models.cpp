// The paper model (eq. (3)) and the Newton-Euler rigid body (eqs. (1)-(2)) checked against
// hand-derived values, exact solutions and conservation laws.
//
// Tolerances are stated next to each check. The recurring estimate for an RK4 run of N
// steps is a rounding error of at most ~N·c·eps·|state| (linear, worst-case accumulation,
// c ≈ 4 operations per update), plus the RK4 truncation error where the solution is not a
// polynomial of degree ≤ 4.

#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/quadctl.hpp>

#include <cmath>
#include <limits>
#include <random>

namespace {

using quadctl::EulerState;
using quadctl::Matrix3;
using quadctl::PlantInput;
using quadctl::RigidBodyState;
using quadctl::Vector3;
using quadctl::Vector4;

using quadctl_test::eps;

using quadctl_test::zyx_angle_axis;

// Time derivative of T(Θ) (Θ̇ = T ω), differentiated by hand from
// T = [1, sφ tθ, cφ tθ; 0, cφ, −sφ; 0, sφ/cθ, cφ/cθ].
template <class Scalar>
Matrix3<Scalar> euler_rate_matrix_dot(const Vector3<Scalar>& e, const Vector3<Scalar>& de) {
  const Scalar sr = std::sin(e.x()), cr = std::cos(e.x());
  const Scalar sp = std::sin(e.y()), cp = std::cos(e.y());
  const Scalar tp = sp / cp;
  const Scalar dr = de.x(), dp = de.y();
  Matrix3<Scalar> m;
  m << Scalar(0), cr * dr * tp + sr * dp / (cp * cp), -sr * dr * tp + cr * dp / (cp * cp),  //
      Scalar(0), -sr * dr, -cr * dr,                                                        //
      Scalar(0), cr * dr / cp + sr * sp * dp / (cp * cp), -sr * dr / cp + cr * sp * dp / (cp * cp);
  return m;
}

// The rigid body's motion expressed as the time derivative of the paper state:
// Ṗ = R V, d(RV)/dt = R (V̇ + ω × V), Θ̇ = T ω, Θ̈ = Ṫ ω + T ω̇. R from AngleAxis, T by hand.
template <class Scalar>
EulerState<Scalar> rigid_body_in_paper_form(const quadctl::RigidBodyModel<Scalar>& model,
                                            const EulerState<Scalar>& xp,
                                            const PlantInput<Scalar>& in) {
  const RigidBodyState<Scalar> xr = quadctl::to_rigid_body_state(xp);
  const RigidBodyState<Scalar> dxr = model.derivative(xr, in);
  const Vector3<Scalar>& e = xp.euler;
  const Scalar sr = std::sin(e.x()), cr = std::cos(e.x());
  const Scalar sp = std::sin(e.y()), cp = std::cos(e.y());
  Matrix3<Scalar> t;
  t << Scalar(1), sr * sp / cp, cr * sp / cp, Scalar(0), cr, -sr, Scalar(0), sr / cp, cr / cp;
  const Matrix3<Scalar> r = zyx_angle_axis(e);
  EulerState<Scalar> out;
  out.position = r * xr.body_velocity;
  out.velocity = r * (dxr.body_velocity + xr.body_rate.cross(xr.body_velocity));
  out.euler = t * xr.body_rate;
  out.euler_rate = euler_rate_matrix_dot(e, out.euler) * xr.body_rate + t * dxr.body_rate;
  return out;
}

template <class Scalar>
Scalar max_abs_difference(const EulerState<Scalar>& a, const EulerState<Scalar>& b) {
  const EulerState<Scalar> d = a - b;
  return std::max(std::max(d.position.cwiseAbs().maxCoeff(), d.velocity.cwiseAbs().maxCoeff()),
                  std::max(d.euler.cwiseAbs().maxCoeff(), d.euler_rate.cwiseAbs().maxCoeff()));
}

template <class Scalar>
PlantInput<Scalar> hover_input(const quadctl::QuadrotorParameters<Scalar>& p) {
  const Vector4<Scalar> speeds = Vector4<Scalar>::Constant(p.hover_rotor_speed());
  return quadctl::rotor_speeds_to_input(p, speeds);
}

template <class Scalar>
class ModelConsistency : public ::testing::Test {};
TYPED_TEST_SUITE(ModelConsistency, quadctl_test::Scalars, quadctl_test::ScalarName);

TYPED_TEST(ModelConsistency, HoverIsAnEquilibriumOfBothModels) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  const PlantInput<S> in = hover_input(p);
  // Equal rotor speeds: no torque, no residual rotor speed, thrust m g up to rounding.
  EXPECT_NEAR(in.u(0), p.mass * p.gravity, S(8) * eps<S>() * p.mass * p.gravity);
  EXPECT_EQ(in.u(1), S(0));
  EXPECT_EQ(in.u(2), S(0));
  EXPECT_EQ(in.u(3), S(0));
  EXPECT_EQ(in.omega_r, S(0));

  EulerState<S> xp;
  xp.position = Vector3<S>(S(0), S(1), S(0));
  xp.euler.z() = S(0.9);  // hover holds at any yaw
  const EulerState<S> dp = quadctl::PaperModel<S>(p).derivative(xp, in);
  const RigidBodyState<S> xr = quadctl::to_rigid_body_state(xp);
  const RigidBodyState<S> dr = quadctl::RigidBodyModel<S>(p).derivative(xr, in);
  // u1/m − g: a few roundings of numbers of size g.
  const S tol = S(16) * eps<S>() * p.gravity;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(dp.position(i), S(0), tol);
    EXPECT_NEAR(dp.velocity(i), S(0), tol);
    EXPECT_NEAR(dp.euler(i), S(0), tol);
    EXPECT_NEAR(dp.euler_rate(i), S(0), tol);
    EXPECT_NEAR(dr.position(i), S(0), tol);
    EXPECT_NEAR(dr.euler(i), S(0), tol);
    EXPECT_NEAR(dr.body_velocity(i), S(0), tol);
    EXPECT_NEAR(dr.body_rate(i), S(0), tol);
  }
  // And not at a different thrust: 10 % more thrust accelerates up by 0.1 g in both.
  PlantInput<S> more = in;
  more.u(0) *= S(1.1);
  EXPECT_NEAR(quadctl::PaperModel<S>(p).derivative(xp, more).velocity.z(), S(0.1) * p.gravity,
              S(1e-5) * p.gravity);
  EXPECT_NEAR(quadctl::RigidBodyModel<S>(p).derivative(xr, more).body_velocity.z(),
              S(0.1) * p.gravity, S(1e-5) * p.gravity);
}

// Translational dynamics and Θ̇ are the same physics in both models (exact for any state);
// the Euler accelerations differ by terms of second order in (angles, rates, torques) near
// hover, so halving a perturbation must divide the difference by about 4.
TYPED_TEST(ModelConsistency, ModelsAgreeToFirstOrderNearHover) {
  using S = TypeParam;
  quadctl::QuadrotorParameters<S> p;
  p.inertia_yy = S(3.1e-3);  // make Ixx ≠ Iyy so that every inertia term is exercised
  const quadctl::PaperModel<S> paper(p);
  const quadctl::RigidBodyModel<S> rigid(p);
  for (S omega_r : {S(0), S(40)}) {
    const auto perturbed = [&](S e, EulerState<S>& x, PlantInput<S>& in) {
      x = EulerState<S>{};
      x.position = Vector3<S>(S(0.3), S(1), S(-0.2));
      x.velocity = e * Vector3<S>(S(1.0), S(-2.0), S(0.5));
      x.euler = Vector3<S>(S(0.7) * e, S(-0.5) * e, S(0.8));  // yaw need not be small
      x.euler_rate = e * Vector3<S>(S(0.4), S(0.9), S(-0.6));
      in.u = Vector4<S>(p.mass * p.gravity * (S(1) + S(0.3) * e), e * p.inertia_xx,
                        S(-0.8) * e * p.inertia_yy, S(0.5) * e * p.inertia_zz);
      in.omega_r = omega_r;
    };
    S previous = S(0);
    for (int level = 0; level < 4; ++level) {
      const S e = S(0.08) / static_cast<S>(1 << level);
      EulerState<S> x;
      PlantInput<S> in;
      perturbed(e, x, in);
      const EulerState<S> dp = paper.derivative(x, in);
      const EulerState<S> dr = rigid_body_in_paper_form(rigid, x, in);
      // Exact agreement of the translational part and of Θ̇ (rounding of g-sized terms).
      const S tol = S(64) * eps<S>() * p.gravity;
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(dp.position(i), dr.position(i), tol);
        EXPECT_NEAR(dp.velocity(i), dr.velocity(i), tol);
        EXPECT_NEAR(dp.euler(i), dr.euler(i), tol);
      }
      const S diff = (dp.euler_rate - dr.euler_rate).cwiseAbs().maxCoeff();
      // The angular accelerations themselves are O(e) (≈ e rad/s²): the difference must be
      // much smaller than them, and bounded by C e² (C ≈ 1 for these magnitudes, allow 10).
      EXPECT_LT(diff, S(10) * e * e) << "Ωr = " << omega_r << ", e = " << e;
      EXPECT_GT(diff, S(0)) << "the models should not be identical off level";
      if (level > 0) {
        const S ratio = previous / diff;
        EXPECT_GT(ratio, S(3.5)) << "Ωr = " << omega_r << ", e = " << e;
        EXPECT_LT(ratio, S(4.5)) << "Ωr = " << omega_r << ", e = " << e;
      }
      previous = diff;
    }
  }
}

// Equal rotor speeds from rest: the residual acceleration a = u1/m − g (rounding only) is the
// only force, so z(t) = z0 + a t²/2 (RK4 exact on a quadratic); x, y, attitude stay put.
TYPED_TEST(ModelConsistency, HoverHeldOverALongRk4Run) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  const PlantInput<S> in = hover_input(p);
  const S a = in.u(0) / p.mass - p.gravity;
  EXPECT_LE(std::abs(a), S(8) * eps<S>() * p.gravity);
  const S h = S(0.01);
  const int steps = 10000;  // 100 s
  const S duration = h * S(steps);
  EulerState<S> xp;
  xp.position = Vector3<S>(S(0), S(1), S(0));
  xp.euler.z() = S(0.9);
  RigidBodyState<S> xr = quadctl::to_rigid_body_state(xp);
  const quadctl::PaperModel<S> paper(p);
  const quadctl::RigidBodyModel<S> rigid(p);
  const auto fp = [&](S, const EulerState<S>& s) { return paper.derivative(s, in); };
  const auto fr = [&](S, const RigidBodyState<S>& s) { return rigid.derivative(s, in); };
  for (int k = 0; k < steps; ++k) {
    xp = quadctl::rk4_step(fp, S(k) * h, xp, h);
    xr = quadctl::rk4_step(fr, S(k) * h, xr, h);
  }
  const S z_expected = a * duration * duration / S(2);
  // Rounding: N steps each adding ≲ 4 eps·(|z| + h|ż|) with |z| ≤ |a| t²/2, so the bound
  // below is tiny; its second term covers the y = 1 offset (no drift there: ẏ stays 0).
  const S tol = S(4) * S(steps) * eps<S>() * std::abs(z_expected) + S(4) * eps<S>();
  EXPECT_NEAR(xp.position.z(), z_expected, tol);
  EXPECT_NEAR(xr.position.z(), z_expected, tol);
  EXPECT_NEAR(xp.position.x(), S(0), S(4) * eps<S>());
  EXPECT_NEAR(xp.position.y(), S(1), S(4) * eps<S>());
  EXPECT_NEAR(xr.position.x(), S(0), S(4) * eps<S>());
  EXPECT_NEAR(xr.position.y(), S(1), S(4) * eps<S>());
  for (int i = 0; i < 3; ++i) {
    // No torque at all: the attitude and its rates stay exactly as they were.
    EXPECT_EQ(xp.euler(i), i == 2 ? S(0.9) : S(0));
    EXPECT_EQ(xp.euler_rate(i), S(0));
    EXPECT_EQ(xr.euler(i), i == 2 ? S(0.9) : S(0));
    EXPECT_EQ(xr.body_rate(i), S(0));
  }
}

// u1 = 0: ballistic flight z(t) = z0 + v0 t − g t²/2, x and y linear. RK4 integrates
// quadratics exactly, so only rounding remains (N·4 eps·max|state|).
TYPED_TEST(ModelConsistency, FreeFallIsExactlyBallistic) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  PlantInput<S> in;  // all zero: motors off
  EulerState<S> xp;
  xp.position = Vector3<S>(S(0.5), S(1), S(20));
  xp.velocity = Vector3<S>(S(1.5), S(-0.5), S(3));
  xp.euler.z() = S(0.6);
  RigidBodyState<S> xr = quadctl::to_rigid_body_state(xp);
  const quadctl::PaperModel<S> paper(p);
  const quadctl::RigidBodyModel<S> rigid(p);
  const auto fp = [&](S, const EulerState<S>& s) { return paper.derivative(s, in); };
  const auto fr = [&](S, const RigidBodyState<S>& s) { return rigid.derivative(s, in); };
  const S h = S(0.01);
  const int steps = 300;
  const S t = h * S(steps);
  xp = quadctl::rk4_integrate(fp, S(0), xp, t, steps);
  xr = quadctl::rk4_integrate(fr, S(0), xr, t, steps);
  const Vector3<S> expected(S(0.5) + S(1.5) * t, S(1) - S(0.5) * t,
                            S(20) + S(3) * t - p.gravity * t * t / S(2));
  const Vector3<S> v_expected(S(1.5), S(-0.5), S(3) - p.gravity * t);
  const S scale = S(30);  // |state| ≤ 30 along the run
  const S tol = S(4) * S(steps) * eps<S>() * scale;
  const EulerState<S> xrp = quadctl::to_euler_state(xr);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(xp.position(i), expected(i), tol) << "paper, axis " << i;
    EXPECT_NEAR(xp.velocity(i), v_expected(i), tol) << "paper, axis " << i;
    EXPECT_NEAR(xr.position(i), expected(i), tol) << "rigid, axis " << i;
    EXPECT_NEAR(xrp.velocity(i), v_expected(i), tol) << "rigid, axis " << i;
  }
}

// Torque-free rigid body (u2 = u3 = u4 = 0, constant Ωr): the world-frame angular momentum
// R (I ω + J Ωr e_z) and the kinetic energy ½ ωᵀ I ω are conserved (d/dt(R h) = R τ = 0,
// d/dt(½ωᵀIω) = −ωᵀ(ω × h) = 0).
TYPED_TEST(ModelConsistency, TorqueFreeRotationConservesMomentumAndEnergy) {
  using S = TypeParam;
  quadctl::QuadrotorParameters<S> p;
  p.inertia_xx = S(2.3e-3);
  p.inertia_yy = S(3.1e-3);  // asymmetric: ω really moves in the body
  p.inertia_zz = S(5.09e-3);
  const quadctl::RigidBodyModel<S> model(p);
  const Matrix3<S> inertia = p.inertia();
  for (S omega_r : {S(0), S(150)}) {
    RigidBodyState<S> x;
    x.euler = Vector3<S>(S(0.1), S(-0.2), S(0.3));
    x.body_rate = Vector3<S>(S(1.2), S(-0.8), S(3.0));
    PlantInput<S> in;
    in.u(0) = S(5);  // thrust exerts no torque
    in.omega_r = omega_r;
    const auto momentum = [&](const RigidBodyState<S>& s) {
      Vector3<S> h = inertia * s.body_rate;
      h.z() += p.rotor_inertia * omega_r;
      return Vector3<S>(zyx_angle_axis(s.euler) * h);
    };
    const auto energy = [&](const RigidBodyState<S>& s) {
      return S(0.5) * s.body_rate.dot(inertia * s.body_rate);
    };
    const Vector3<S> l0 = momentum(x);
    const S e0 = energy(x);
    const auto f = [&](S, const RigidBodyState<S>& s) { return model.derivative(s, in); };
    const S h = S(1e-3);
    const int steps = 2000;  // 2 s, about one nutation period
    // Double: RK4 truncation T h⁴ |λ|⁵/120 with |λ| ≈ 4 rad/s is ~2e-11 relative; allow 1e-9.
    // Float: rounding of ≲ steps·eps ≈ 2.4e-4 relative (worst case); allow that.
    const S rel = std::is_same<S, float>::value ? S(steps) * eps<S>() : S(1e-9);
    Vector3<S> body_rate_change = Vector3<S>::Zero();
    for (int k = 0; k < steps; ++k) {
      x = quadctl::rk4_step(f, S(k) * h, x, h);
      ASSERT_TRUE(quadctl::roll_pitch_in_domain(x.euler));
      if (k % 200 == 199) {
        const Vector3<S> l = momentum(x);
        for (int i = 0; i < 3; ++i)
          EXPECT_NEAR(l(i), l0(i), rel * l0.norm()) << "Ωr = " << omega_r << ", t = " << k;
        EXPECT_NEAR(energy(x), e0, rel * e0) << "Ωr = " << omega_r;
      }
      body_rate_change =
          body_rate_change.cwiseMax((x.body_rate - Vector3<S>(S(1.2), S(-0.8), S(3.0))).cwiseAbs());
    }
    // The check is not vacuous: the body rates really changed.
    EXPECT_GT(body_rate_change.template head<2>().maxCoeff(), S(0.5)) << "Ωr = " << omega_r;
  }
}

// docs/errata.md E4: −ω × (J Ωr e_z) = (−J Ωr q, +J Ωr p, 0). With only φ̇ (or only θ̇) non-zero the
// paper drift is exactly the gyroscopic term; the rigid body gives the same at level.
TYPED_TEST(ModelConsistency, GyroscopicTermsHavePhysicalSigns) {
  using S = TypeParam;
  quadctl::QuadrotorParameters<S> p;
  p.inertia_yy = S(3.1e-3);
  const S omega_r = S(120);
  const S jw = p.rotor_inertia * omega_r;
  const S tol = S(8) * eps<S>();
  const S roll_rate = S(0.7);
  const S pitch_rate = S(-0.45);
  // Roll rate only: pitch acceleration +J Ωr φ̇ / Iyy, nothing on roll.
  Vector3<S> f = quadctl::paper_model_drift(p, Vector3<S>(roll_rate, 0, 0), omega_r);
  EXPECT_NEAR(f.x(), S(0), tol);
  EXPECT_NEAR(f.y(), jw * roll_rate / p.inertia_yy, tol * std::abs(jw * roll_rate / p.inertia_yy));
  EXPECT_NEAR(f.z(), S(0), tol);
  // Pitch rate only: roll acceleration −J Ωr θ̇ / Ixx.
  f = quadctl::paper_model_drift(p, Vector3<S>(0, pitch_rate, 0), omega_r);
  EXPECT_NEAR(f.x(), -jw * pitch_rate / p.inertia_xx,
              tol * std::abs(jw * pitch_rate / p.inertia_xx));
  EXPECT_NEAR(f.y(), S(0), tol);
  // The two signs differ (the paper prints both negative).
  EXPECT_GT(f.x(), S(0));  // −J Ωr θ̇ / Ixx with θ̇ < 0, Ωr > 0
  // All rates: Coriolis terms of eq. (3) added, written out by hand.
  const Vector3<S> rates(roll_rate, pitch_rate, S(1.3));
  f = quadctl::paper_model_drift(p, rates, omega_r);
  const Vector3<S> expected(pitch_rate * S(1.3) * (p.inertia_yy - p.inertia_zz) / p.inertia_xx -
                                jw * pitch_rate / p.inertia_xx,
                            roll_rate * S(1.3) * (p.inertia_zz - p.inertia_xx) / p.inertia_yy +
                                jw * roll_rate / p.inertia_yy,
                            roll_rate * pitch_rate * (p.inertia_xx - p.inertia_yy) / p.inertia_zz);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f(i), expected(i), S(16) * eps<S>() * S(100));

  // Rigid body at level (ω = Θ̇ exactly there), no torque, r = 0: ω̇ = −ω × (J Ωr e_z) / I.
  const quadctl::RigidBodyModel<S> rigid(p);
  for (S tilt : {S(0), S(1e-3)}) {
    EulerState<S> xp;
    xp.euler = Vector3<S>(tilt, -tilt, S(0.4));
    xp.euler_rate = Vector3<S>(roll_rate, pitch_rate, 0);
    PlantInput<S> in;
    in.omega_r = omega_r;
    const RigidBodyState<S> xr = quadctl::to_rigid_body_state(xp);
    const Vector3<S> wdot = rigid.derivative(xr, in).body_rate;
    const Vector3<S> gyro = -xr.body_rate.cross(Vector3<S>(0, 0, jw));
    const Vector3<S> drift = quadctl::paper_model_drift(p, xp.euler_rate, omega_r);
    // At tilt 1e-3 the body rates differ from Θ̇ by O(1e-3 · |Θ̇|): relative 2e-3.
    const S rel = tilt == S(0) ? S(64) * eps<S>() : S(2e-3);
    const S scale = jw * roll_rate / p.inertia_yy;
    EXPECT_NEAR(wdot.x(), drift.x(), rel * scale) << "tilt " << tilt;
    EXPECT_NEAR(wdot.y(), drift.y(), rel * scale) << "tilt " << tilt;
    EXPECT_NEAR(wdot.x(),
                gyro.x() / p.inertia_xx + xr.body_rate.y() * xr.body_rate.z() *
                                              (p.inertia_yy - p.inertia_zz) / p.inertia_xx,
                S(64) * eps<S>() * scale);
    EXPECT_NEAR(wdot.y(),
                gyro.y() / p.inertia_yy + xr.body_rate.z() * xr.body_rate.x() *
                                              (p.inertia_zz - p.inertia_xx) / p.inertia_yy,
                S(64) * eps<S>() * scale);
  }
}

// to_euler_state ∘ to_rigid_body_state = id and back, on random states with |θ| ≤ 1.3 rad;
// the velocity mapping is R V with R from AngleAxis.
TYPED_TEST(ModelConsistency, StateConversionsRoundTrip) {
  using S = TypeParam;
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto rnd = [&](double scale) { return static_cast<S>(scale * u(rng)); };
  for (int k = 0; k < 200; ++k) {
    EulerState<S> xp;
    xp.position = Vector3<S>(rnd(5), rnd(5), rnd(5));
    xp.velocity = Vector3<S>(rnd(3), rnd(3), rnd(3));
    xp.euler = Vector3<S>(rnd(3.1), rnd(1.3), rnd(3.1));
    xp.euler_rate = Vector3<S>(rnd(2), rnd(2), rnd(2));
    const RigidBodyState<S> xr = quadctl::to_rigid_body_state(xp);
    const EulerState<S> back = quadctl::to_euler_state(xr);
    // T and W have entries up to 1/cos θ ≤ 3.7: W then T amplifies rounding by ≲ 1/cos²θ.
    const S c = std::cos(xp.euler.y());
    const S tol = S(64) * eps<S>() * S(5) / (c * c);
    EXPECT_LT(max_abs_difference(back, xp), tol) << "sample " << k;
    // V^B = Rᵀ Ṗ with R built independently.
    const Vector3<S> vb = zyx_angle_axis(xp.euler).transpose() * xp.velocity;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(xr.body_velocity(i), vb(i), S(64) * eps<S>());
    // And the other way round, starting from a rigid-body state.
    const RigidBodyState<S> again = quadctl::to_rigid_body_state(back);
    const RigidBodyState<S> d = again - xr;
    EXPECT_LT(d.body_rate.cwiseAbs().maxCoeff(), tol) << "sample " << k;
    EXPECT_LT(d.body_velocity.cwiseAbs().maxCoeff(), tol) << "sample " << k;
    // The model wrappers are the same conversions.
    const EulerState<S> via_model = quadctl::RigidBodyModel<S>::to_euler_state(xr);
    EXPECT_LT(max_abs_difference(via_model, back), tol);
  }
}

}  // namespace
