// Conformance test of the Plant contract (include/quadctl/model/plant_concept.hpp): a GoogleTest
// type-parameterised suite that a new plant instantiates in one line,
//
//   QUADCTL_PLANT_CONFORMANCE(MyPlantDouble, my::Plant<double>);
//
// (at namespace scope; no top-level comma in the type: use an alias). The plant is built as
// `P(QuadrotorParameters<S>{})`; a plant built otherwise instantiates the suite with its own case
// type (QUADCTL_PLANT_CONFORMANCE_CASE): a struct with `Plant`, `Scalar` and
// `static Plant make(const QuadrotorParameters<S>&)`.
//
// The suite uses the contract only. A State is a vector space with no norm, so every comparison
// is made in the Euler form E(x) = P::to_euler_state(x): the Euler-form rate of a derivative f at
// x is the directional central difference (E(x + ε f) − E(x − ε f)) / (2ε), and the rate along a
// flight is (E(x(h)) − E(x(−h))) / (2h) with x(±h) from quadctl::rk4_integrate.
//
// Checks, each with its independent figure:
// - Contract: is_plant<P, S> (compile time); parameters() returns the vehicle it was built for.
// - Domain and round trip: E(from_euler_state(e)) = e to rounding for random e within 80° of
//   roll and pitch; in_domain true there, false at |φ| or |θ| ≥ π/2 and for NaN / Inf.
// - Hover equilibrium: at rest, level, any yaw, u = (m g, 0, 0, 0), any Ωr: the Euler-form rate
//   is zero and a 1 s RK4 flight stays where it started, to a few ε.
// - External force and torque: at rest, F (world) adds F/m to the Euler-form acceleration at
//   any attitude; at rest and level, τ (body) adds τ_i / I_ii to the Euler angles' acceleration.
// - Physics of the Euler form, random moving states and inputs: d/dt position = velocity,
//   d/dt Euler angles = their rates, and Newton's law in the world frame
//   d/dt velocity = (u1/m) R e_z − g e_z + F/m with R = Rz(ψ) Ry(θ) Rx(φ) from Eigen's
//   AngleAxis (both the Euler-form model, eq. (3), and the rigid body, eqs. (1)–(2), obey it).
// - Derivative = flight: the Euler-form rate of derivative() equals the central difference of
//   short RK4 flights forwards and backwards (catches State arithmetic that RK4 uses wrongly,
//   and a derivative that is not a function of the state).
// - Torque-free rotation (plants whose State has `body_rate` only, e.g. the rigid body; skipped
//   otherwise): with u = 0, Ωr = 0, a 2 s flight conserves the world angular momentum
//   R(Θ) I ω (vector), |I ω| and the rotational energy ½ ωᵀ I ω.
#pragma once

#include <gtest/gtest.h>

#include "conformance/conformance_support.hpp"

#include <quadctl/core/math.hpp>
#include <quadctl/geometry/euler_state.hpp>
#include <quadctl/integration/rk4.hpp>
#include <quadctl/model/plant_concept.hpp>
#include <quadctl/vehicle/parameters.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <utility>

namespace quadctl_conformance {

/// The scalar S of QuadrotorParameters<S>.
template <class T>
struct parameters_scalar;
template <class S>
struct parameters_scalar<quadctl::QuadrotorParameters<S>> {
  using type = S;
};

/// The scalar of plant P: that of the parameters it returns (the contract).
template <class P>
using plant_scalar_t =
    typename parameters_scalar<std::decay_t<decltype(std::declval<const P&>().parameters())>>::type;

/// The case type of the default instantiation: P built from the parameters alone.
template <class P>
struct PlantCase {
  using Plant = P;
  using Scalar = plant_scalar_t<P>;
  static_assert(std::is_constructible<P, const quadctl::QuadrotorParameters<Scalar>&>::value,
                "the plant must be constructible from QuadrotorParameters<S>; otherwise write a "
                "case type and use QUADCTL_PLANT_CONFORMANCE_CASE");
  static P make(const quadctl::QuadrotorParameters<Scalar>& p) { return P(p); }
};

namespace plant_detail {

template <class S>
using Vec12 = Eigen::Matrix<S, 12, 1>;
template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;

/// (position, velocity, Euler angles, Euler rates) as one vector.
template <class S>
Vec12<S> pack(const quadctl::EulerState<S>& e) {
  Vec12<S> v;
  v << e.position, e.velocity, e.euler, e.euler_rate;
  return v;
}

/// True when State has a member `body_rate` (the body angular velocity).
template <class X, class = void>
struct has_body_rate : std::false_type {};
template <class X>
struct has_body_rate<X, std::void_t<decltype(std::declval<const X&>().body_rate)>>
    : std::true_type {};

/// Step of the central differences: ∛ε (6e-6 in double, 4.9e-3 in float). A central difference
/// of step δ errs by δ²/6 |g'''| (truncation) plus about ε |g| / δ (rounding of the two values);
/// δ = ∛ε balances them at about ε^(2/3) (4e-11 in double, 2.4e-5 in float) times the scale of
/// the differenced quantity and its third derivative.
template <class S>
S difference_step() {
  return std::cbrt(std::numeric_limits<S>::epsilon());
}

/// Euler-form rate of derivative() at x: d/dε E(x + ε f(x)) by a central difference.
template <class P, class S>
Vec12<S> euler_form_rate(const P& plant, const typename P::State& x,
                         const quadctl::PlantInput<S>& in) {
  using State = typename P::State;
  const S d = difference_step<S>();
  const State f = plant.derivative(x, in);
  const State up = State(x + d * f);
  const State down = State(x - d * f);
  return (pack(P::to_euler_state(up)) - pack(P::to_euler_state(down))) / (S(2) * d);
}

/// Euler-form rate along the flight: (E(x(h)) − E(x(−h))) / (2h), each flight one RK4 step.
template <class P, class S>
Vec12<S> flight_rate(const P& plant, const typename P::State& x, const quadctl::PlantInput<S>& in) {
  using State = typename P::State;
  const S h = difference_step<S>();
  const auto f = [&plant, &in](S /*t*/, const State& s) noexcept {
    return plant.derivative(s, in);
  };
  const State forward = quadctl::rk4_integrate(f, S(0), x, h, 1);
  const State backward = quadctl::rk4_integrate(f, S(0), x, -h, 1);
  return (pack(P::to_euler_state(forward)) - pack(P::to_euler_state(backward))) / (S(2) * h);
}

/// R = Rz(ψ) Ry(θ) Rx(φ) from Eigen's AngleAxis: independent of the library's R.
template <class S>
Eigen::Matrix<S, 3, 3> rotation(const Vec3<S>& e) {
  using AA = Eigen::AngleAxis<S>;
  return (AA(e.z(), Vec3<S>::UnitZ()) * AA(e.y(), Vec3<S>::UnitY()) * AA(e.x(), Vec3<S>::UnitX()))
      .toRotationMatrix();
}

template <class S>
class Draw {
 public:
  explicit Draw(unsigned seed) : rng_(seed) {}
  S uniform(S lo, S hi) { return std::uniform_real_distribution<S>(lo, hi)(rng_); }
  Vec3<S> uniform3(S lo, S hi) {
    return Vec3<S>(uniform(lo, hi), uniform(lo, hi), uniform(lo, hi));
  }

  /// A moving state within `tilt` of roll and pitch.
  quadctl::EulerState<S> state(S tilt) {
    quadctl::EulerState<S> e;
    e.position = uniform3(S(-3), S(3));
    e.velocity = uniform3(S(-3), S(3));
    e.euler = Vec3<S>(uniform(-tilt, tilt), uniform(-tilt, tilt), uniform(S(-3.1), S(3.1)));
    e.euler_rate = uniform3(S(-2), S(2));
    return e;
  }
  /// Thrust up to 2 m g, torques of the rotors' order, Ωr, external force and torque.
  quadctl::PlantInput<S> input(const quadctl::QuadrotorParameters<S>& p) {
    quadctl::PlantInput<S> in;
    in.u = quadctl::Vector4<S>(uniform(S(0), S(2) * p.mass * p.gravity), uniform(S(-0.05), S(0.05)),
                               uniform(S(-0.05), S(0.05)), uniform(S(-0.02), S(0.02)));
    in.omega_r = uniform(S(-200), S(200));
    in.external_force = uniform3(S(-5), S(5));
    in.external_torque = uniform3(S(-0.02), S(0.02));
    return in;
  }

 private:
  std::mt19937 rng_;
};

/// |a − b|∞ ≤ tol, with the worst ratio recorded.
template <class S, int R>
::testing::AssertionResult near(const Eigen::Matrix<S, R, 1>& a, const Eigen::Matrix<S, R, 1>& b,
                                S tol, S& worst_ratio) {
  const S d = (a - b).cwiseAbs().maxCoeff();
  worst_ratio = std::max(worst_ratio, d / tol);
  if (d <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "differ by " << d << " > " << tol << "\n  " << a.transpose() << "\n  " << b.transpose();
}

}  // namespace plant_detail

template <class Case>
class PlantConformance : public ::testing::Test {
 protected:
  static typename Case::Scalar eps() {
    return std::numeric_limits<typename Case::Scalar>::epsilon();
  }
};

TYPED_TEST_SUITE_P(PlantConformance);

TYPED_TEST_P(PlantConformance, SatisfiesTheContract) {
  using P = typename TypeParam::Plant;
  using S = typename TypeParam::Scalar;
  static_assert(quadctl::is_plant<P, S>::value,
                "the type does not fulfil the Plant contract (plant_concept.hpp)");
  quadctl::QuadrotorParameters<S> params;
  params.mass = S(1.25);
  params.inertia_zz = S(6e-3);
  const P plant = TypeParam::make(params);
  EXPECT_EQ(plant.parameters().mass, params.mass);
  EXPECT_EQ(plant.parameters().inertia_zz, params.inertia_zz);
  EXPECT_EQ(plant.parameters().gravity, params.gravity);
}

// E(from_euler_state(e)) = e; in_domain exactly inside |φ|, |θ| < π/2 and for finite states.
TYPED_TEST_P(PlantConformance, EulerFormRoundTripAndDomain) {
  using P = typename TypeParam::Plant;
  using S = typename TypeParam::Scalar;
  using State = typename P::State;
  plant_detail::Draw<S> draw(3u);
  S worst = S(0);
  for (int k = 0; k < 500; ++k) {
    SCOPED_TRACE(::testing::Message() << "sample " << k);
    const quadctl::EulerState<S> e = draw.state(quadctl::deg_to_rad(S(80)));
    const State x = P::from_euler_state(e);
    ASSERT_TRUE(x.is_finite());
    ASSERT_TRUE(P::in_domain(x));
    // Through R, T and W (1/cos θ ≤ 5.8 at 80°): a few tens of ε of the largest coefficient.
    const plant_detail::Vec12<S> v = plant_detail::pack(e);
    ASSERT_TRUE(plant_detail::near(plant_detail::pack(P::to_euler_state(x)), v,
                                   S(256) * this->eps() * (S(1) + v.cwiseAbs().maxCoeff()), worst));
  }
  const S edge = quadctl::pi<S>() / S(2);
  for (const quadctl::Vector3<S>& euler :
       {quadctl::Vector3<S>(S(0), S(1.6), S(0)), quadctl::Vector3<S>(S(-1.6), S(0), S(1)),
        quadctl::Vector3<S>(S(0.2), S(-2.5), S(0)), quadctl::Vector3<S>(S(3), S(0.1), S(0)),
        quadctl::Vector3<S>(edge, S(0), S(0))}) {
    quadctl::EulerState<S> e;
    e.euler = euler;
    EXPECT_FALSE(P::in_domain(P::from_euler_state(e))) << euler.transpose();
  }
  quadctl::EulerState<S> bad;
  bad.position.y() = std::numeric_limits<S>::quiet_NaN();
  EXPECT_FALSE(P::from_euler_state(bad).is_finite());
  EXPECT_FALSE(P::in_domain(P::from_euler_state(bad)));
  bad = quadctl::EulerState<S>{};
  bad.velocity.z() = std::numeric_limits<S>::infinity();
  EXPECT_FALSE(P::in_domain(P::from_euler_state(bad)));
}

// At rest, level, thrust m g and no torque: the Euler-form rate is zero, and a 1 s flight
// (100 RK4 steps of 10 ms) does not move. Ωr does not matter at rest (ω × J Ωr e_z = 0).
TYPED_TEST_P(PlantConformance, HoverIsAnEquilibrium) {
  using P = typename TypeParam::Plant;
  using S = typename TypeParam::Scalar;
  using State = typename P::State;
  const quadctl::QuadrotorParameters<S> params{};
  const P plant = TypeParam::make(params);
  const S eps = this->eps();
  S worst = S(0);
  for (const S yaw : {S(0), S(0.7), S(-2.5)}) {
    for (const S omega_r : {S(0), S(150)}) {
      SCOPED_TRACE(::testing::Message() << "yaw " << yaw << ", Ωr " << omega_r);
      quadctl::EulerState<S> e;
      e.position = quadctl::Vector3<S>(S(1), S(2), S(3));
      e.euler.z() = yaw;
      const State x0 = P::from_euler_state(e);
      quadctl::PlantInput<S> in;
      in.u(0) = params.mass * params.gravity;
      in.omega_r = omega_r;
      // m g / m − g: a few roundings of g.
      EXPECT_TRUE(plant_detail::near(plant_detail::euler_form_rate(plant, x0, in),
                                     plant_detail::Vec12<S>(plant_detail::Vec12<S>::Zero()),
                                     S(16) * eps * params.gravity, worst));
      const auto f = [&plant, &in](S /*t*/, const State& s) noexcept {
        return plant.derivative(s, in);
      };
      const State x1 = quadctl::rk4_integrate(f, S(0), x0, S(1), 100);
      ASSERT_TRUE(P::in_domain(x1));
      // That residual acceleration integrated over 1 s, and the rounding of |P| = 3.7 m.
      EXPECT_TRUE(plant_detail::near(plant_detail::pack(P::to_euler_state(x1)),
                                     plant_detail::pack(e), S(16) * eps * (params.gravity + S(4)),
                                     worst));
    }
  }
}

// At rest the Euler-form rate is linear in the inputs' effect: F (world) adds F/m to the
// acceleration at any attitude; at rest and level (T = W = identity), τ (body) adds τ_i / I_ii
// to the Euler angles' acceleration.
TYPED_TEST_P(PlantConformance, ExternalForceAndTorque) {
  using P = typename TypeParam::Plant;
  using S = typename TypeParam::Scalar;
  using State = typename P::State;
  const quadctl::QuadrotorParameters<S> params{};
  const P plant = TypeParam::make(params);
  const S eps = this->eps();
  const quadctl::Vector3<S> inertia(params.inertia_xx, params.inertia_yy, params.inertia_zz);
  plant_detail::Draw<S> draw(11u);
  S worst = S(0);
  for (int k = 0; k < 200; ++k) {
    SCOPED_TRACE(::testing::Message() << "sample " << k);
    quadctl::EulerState<S> e = draw.state(quadctl::deg_to_rad(S(60)));
    e.velocity.setZero();
    e.euler_rate.setZero();
    const State x = P::from_euler_state(e);
    quadctl::PlantInput<S> in = draw.input(params);
    in.external_force.setZero();
    in.external_torque.setZero();
    quadctl::PlantInput<S> pushed = in;
    pushed.external_force = draw.uniform3(S(-5), S(5));
    const plant_detail::Vec12<S> without = plant_detail::euler_form_rate(plant, x, in);
    const plant_detail::Vec12<S> with = plant_detail::euler_form_rate(plant, x, pushed);
    const quadctl::Vector3<S> expected = pushed.external_force / params.mass;
    // Sums of terms up to u1/m + g + |F|/m ≈ 35 m/s², a few roundings each.
    const S accel_scale = in.u(0) / params.mass + params.gravity + S(10) / params.mass;
    EXPECT_TRUE(plant_detail::near(
        quadctl::Vector3<S>(with.template segment<3>(3) - without.template segment<3>(3)), expected,
        S(32) * eps * accel_scale, worst));
    // Nothing else changes: position, Euler angles and their rates.
    plant_detail::Vec12<S> rest = with - without;
    rest.template segment<3>(3).setZero();
    EXPECT_TRUE(plant_detail::near(rest, plant_detail::Vec12<S>::Zero().eval(),
                                   S(32) * eps * accel_scale, worst));

    // Level, at rest: the torque's Euler-form effect.
    quadctl::EulerState<S> level;
    level.position = e.position;
    level.euler.z() = e.euler.z();
    const State xl = P::from_euler_state(level);
    quadctl::PlantInput<S> twisted = in;
    twisted.external_torque = draw.uniform3(S(-0.02), S(0.02));
    const plant_detail::Vec12<S> base = plant_detail::euler_form_rate(plant, xl, in);
    const plant_detail::Vec12<S> turned = plant_detail::euler_form_rate(plant, xl, twisted);
    const quadctl::Vector3<S> expected_accel = twisted.external_torque.cwiseQuotient(inertia);
    const S rot_scale = (in.u.template tail<3>().cwiseAbs() + twisted.external_torque.cwiseAbs())
                            .cwiseQuotient(inertia)
                            .maxCoeff();
    EXPECT_TRUE(
        plant_detail::near(quadctl::Vector3<S>(turned.template tail<3>() - base.template tail<3>()),
                           expected_accel, S(32) * eps * (S(1) + rot_scale), worst));
    // The base itself: (u2, u3, u4) ⊘ I at rest and level.
    EXPECT_TRUE(
        plant_detail::near(quadctl::Vector3<S>(base.template tail<3>()),
                           quadctl::Vector3<S>(in.u.template tail<3>().cwiseQuotient(inertia)),
                           S(32) * eps * (S(1) + rot_scale), worst));
  }
}

// Random moving states and inputs: the Euler form's kinematics and Newton's law in the world
// frame, and the derivative against short RK4 flights.
//
// Tolerances: both rates are central differences of step δ = ∛ε (difference_step), exact but
// for ≈ δ²/6 |third derivative| + ε |E| / δ, i.e. about ε^(2/3) (4e-11 in double, 2.4e-5 in
// float) times the third derivatives and |E|. Here |E| ≤ 10 and the third derivatives of the
// Euler form along these states (rates ≤ 2 rad/s, accelerations ≤ 40 m/s² and 45 rad/s²) stay
// below ~10²: 50 ε^(2/3) for the directional rate against the closed-form physics (measured
// worst on the rigid body: 0.19 of it), 200 ε^(2/3) where the flights' third derivatives along
// the flow enter too (measured worst: 0.18 of it); both relative to (1 + |rate|).
TYPED_TEST_P(PlantConformance, EulerFormPhysicsAndDerivativeAgainstFlights) {
  using P = typename TypeParam::Plant;
  using S = typename TypeParam::Scalar;
  using State = typename P::State;
  const quadctl::QuadrotorParameters<S> params{};
  const P plant = TypeParam::make(params);
  const S eps = this->eps();
  const S tol_physics = S(50) * std::pow(eps, S(2) / S(3));
  const S tol = S(200) * std::pow(eps, S(2) / S(3));
  plant_detail::Draw<S> draw(5u);
  S worst_physics = S(0);
  S worst_flight = S(0);
  for (int k = 0; k < 300; ++k) {
    SCOPED_TRACE(::testing::Message() << "sample " << k);
    const quadctl::EulerState<S> e0 = draw.state(quadctl::deg_to_rad(S(60)));
    const State x = P::from_euler_state(e0);
    const quadctl::EulerState<S> e = P::to_euler_state(x);
    const quadctl::PlantInput<S> in = draw.input(params);
    const plant_detail::Vec12<S> rate = plant_detail::euler_form_rate(plant, x, in);
    const S scale = S(1) + rate.cwiseAbs().maxCoeff();
    // Kinematics: d/dt P = Ṗ, d/dt Θ = Θ̇.
    ASSERT_TRUE(plant_detail::near(quadctl::Vector3<S>(rate.template segment<3>(0)), e.velocity,
                                   tol_physics * scale, worst_physics));
    ASSERT_TRUE(plant_detail::near(quadctl::Vector3<S>(rate.template segment<3>(6)), e.euler_rate,
                                   tol_physics * scale, worst_physics));
    // Newton: P̈ = (u1/m) R e_z − g e_z + F/m.
    quadctl::Vector3<S> newton = plant_detail::rotation(e.euler).col(2) * (in.u(0) / params.mass) +
                                 in.external_force / params.mass;
    newton.z() -= params.gravity;
    ASSERT_TRUE(plant_detail::near(quadctl::Vector3<S>(rate.template segment<3>(3)), newton,
                                   tol_physics * scale, worst_physics));
    // The derivative against the flights, all twelve coefficients.
    ASSERT_TRUE(plant_detail::near(plant_detail::flight_rate(plant, x, in), rate, tol * scale,
                                   worst_flight));
  }
  std::printf(
      "[ conformance ] plant (%s): Euler-form physics worst %.3g of the tolerance, "
      "flights worst %.3g of the tolerance\n",
      std::is_same<S, float>::value ? "float" : "double", static_cast<double>(worst_physics),
      static_cast<double>(worst_flight));
}

// Torque-free rotation of a plant with body rates: the world angular momentum R I ω, |I ω| and
// ½ ωᵀ I ω are conserved (Euler's equations; the rotor term vanishes with Ωr = 0). A wrong sign
// of ω × I ω conserves |I ω| and the energy but turns the world vector: the vector is checked.
TYPED_TEST_P(PlantConformance, TorqueFreeRotationConservesAngularMomentum) {
  using P = typename TypeParam::Plant;
  using S = typename TypeParam::Scalar;
  using State = typename P::State;
  if constexpr (!plant_detail::has_body_rate<State>::value) {
    GTEST_SKIP() << "the plant's State has no body_rate";
  } else {
    const quadctl::QuadrotorParameters<S> params{};
    const P plant = TypeParam::make(params);
    const quadctl::Vector3<S> inertia(params.inertia_xx, params.inertia_yy, params.inertia_zz);
    const quadctl::PlantInput<S> in{};  // no thrust, no torque, Ωr = 0
    const auto f = [&plant, &in](S /*t*/, const State& s) noexcept {
      return plant.derivative(s, in);
    };
    plant_detail::Draw<S> draw(17u);
    S worst = S(0);
    for (int k = 0; k < 10; ++k) {
      SCOPED_TRACE(::testing::Message() << "sample " << k);
      quadctl::EulerState<S> e;
      e.euler = draw.uniform3(S(-0.3), S(0.3));
      State x = P::from_euler_state(e);
      // Mostly about body z (the major axis: a stable spin, the tilt stays in the Euler domain).
      x.body_rate = quadctl::Vector3<S>(draw.uniform(S(-1), S(1)), draw.uniform(S(-1), S(1)),
                                        draw.uniform(S(3), S(6)) * (k % 2 == 0 ? S(1) : S(-1)));
      const auto momentum = [&inertia](const State& s) {
        return quadctl::Vector3<S>(plant_detail::rotation(P::to_euler_state(s).euler) *
                                   inertia.cwiseProduct(s.body_rate));
      };
      const quadctl::Vector3<S> l0 = momentum(x);
      const S energy0 = x.body_rate.dot(inertia.cwiseProduct(x.body_rate)) / S(2);
      for (int step = 0; step < 20; ++step) {  // 2 s in 100 ms pieces of 100 RK4 steps
        x = quadctl::rk4_integrate(f, S(0), x, S(0.1), 100);
        ASSERT_TRUE(P::in_domain(x));
      }
      // Relative drift: RK4 at h ω ≤ 6e-3 over 2000 steps, measured 3e-11 in double; float's
      // rounding over 2000 steps, measured 1e-6. Bounds 2e-10 and 1e-5.
      const S tol = std::is_same<S, float>::value ? S(1e-5) : S(2e-10);
      const quadctl::Vector3<S> l1 = momentum(x);
      EXPECT_TRUE(plant_detail::near(l1, l0, tol * l0.norm(), worst));
      EXPECT_NEAR(inertia.cwiseProduct(x.body_rate).norm(), l0.norm(), tol * l0.norm());
      EXPECT_NEAR(x.body_rate.dot(inertia.cwiseProduct(x.body_rate)) / S(2), energy0,
                  tol * energy0);
    }
    std::printf("[ conformance ] plant (%s): angular momentum drift worst %.3g of the tolerance\n",
                std::is_same<S, float>::value ? "float" : "double", static_cast<double>(worst));
  }
}

REGISTER_TYPED_TEST_SUITE_P(PlantConformance, SatisfiesTheContract, EulerFormRoundTripAndDomain,
                            HoverIsAnEquilibrium, ExternalForceAndTorque,
                            EulerFormPhysicsAndDerivativeAgainstFlights,
                            TorqueFreeRotationConservesAngularMomentum);

}  // namespace quadctl_conformance

/// Instantiates the plant conformance suite for a case type (see the file comment).
#define QUADCTL_PLANT_CONFORMANCE_CASE(Name, CaseType)                               \
  namespace quadctl_conformance {                                                    \
  namespace {                                                                        \
  INSTANTIATE_TYPED_TEST_SUITE_P(Name, PlantConformance, ::testing::Types<CaseType>, \
                                 ::quadctl_conformance::CaseIndexName);              \
  }                                                                                  \
  }                                                                                  \
  static_assert(true, "")

/// Instantiates the plant conformance suite for PlantType built from QuadrotorParameters.
#define QUADCTL_PLANT_CONFORMANCE(Name, PlantType)                                          \
  namespace quadctl_conformance {                                                           \
  namespace {                                                                               \
  struct Name##PlantCase : ::quadctl_conformance::PlantCase<PlantType> {};                  \
  INSTANTIATE_TYPED_TEST_SUITE_P(Name, PlantConformance, ::testing::Types<Name##PlantCase>, \
                                 ::quadctl_conformance::CaseIndexName);                     \
  }                                                                                         \
  }                                                                                         \
  static_assert(true, "")
