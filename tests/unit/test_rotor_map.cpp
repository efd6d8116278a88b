// Rotor map (vehicle/rotor_map.hpp) against the "+" layout of docs/conventions.md C5, derived here
// from first principles: rotor i at position r_i in the body frame, thrust b Ω_i² along body +z,
// spin direction s_i about +z and reaction torque −s_i d Ω_i² e_z on the body.
//   u2 = l b (Ω1² − Ω3²) is the x torque:  r × (0, 0, T) = (y T, −x T, 0) ⇒ rotor 1 at +y,
//   rotor 3 at −y;  u3 = l b (Ω2² − Ω4²) is the y torque ⇒ rotor 2 at −x, rotor 4 at +x;
//   u4 = d (Ω1² − Ω2² + Ω3² − Ω4²) ⇒ s = (−1, +1, −1, +1); Ωr = Σ s_i Ω_i.
//
// Tolerances: u1..u4 are sums of four b Ω² terms of size ≤ b Ω_max²: rounding ≲ 8 eps times
// that scale. Inverting squares: Ω = √(Ω²) with Ω² recovered from sums of the size of
// Ω_max², so |ΔΩ| ≲ 8 eps Ω_max² / (2 Ω).

#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/quadctl.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <random>

namespace {

using quadctl::PlantInput;
using quadctl::RotorCommand;
using quadctl::Status;
using quadctl::StatusFlag;
using quadctl::Vector3;
using quadctl::Vector4;

using quadctl_test::eps;

// Thrust and torques from rotor positions and spin directions (docs/conventions.md C5 layout).
template <class Scalar>
Vector4<Scalar> wrench_from_layout(const quadctl::QuadrotorParameters<Scalar>& p,
                                   const Vector4<Scalar>& speed) {
  const Scalar l = p.arm_length;
  const std::array<Vector3<Scalar>, 4> position = {
      Vector3<Scalar>(0, l, 0), Vector3<Scalar>(-l, 0, 0), Vector3<Scalar>(0, -l, 0),
      Vector3<Scalar>(l, 0, 0)};
  const std::array<Scalar, 4> spin = {Scalar(-1), Scalar(1), Scalar(-1), Scalar(1)};
  Scalar thrust = 0;
  Vector3<Scalar> torque = Vector3<Scalar>::Zero();
  for (int i = 0; i < 4; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Scalar f = p.thrust_factor * speed(i) * speed(i);
    thrust += f;
    torque += position[k].cross(Vector3<Scalar>(0, 0, f));
    torque.z() += -spin[k] * p.drag_factor * speed(i) * speed(i);
  }
  return Vector4<Scalar>(thrust, torque.x(), torque.y(), torque.z());
}

template <class Scalar>
Scalar thrust_scale(const quadctl::QuadrotorParameters<Scalar>& p) {
  return p.max_thrust();
}

// Checks that a command is internally consistent and within the rotor limits.
template <class Scalar>
void expect_valid_command(const quadctl::QuadrotorParameters<Scalar>& p,
                          const RotorCommand<Scalar>& cmd) {
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(std::isfinite(cmd.speed(i)));
    EXPECT_GE(cmd.speed(i), p.min_rotor_speed) << "rotor " << i + 1;
    EXPECT_LE(cmd.speed(i), p.max_rotor_speed) << "rotor " << i + 1;
  }
  const Vector4<Scalar> w = wrench_from_layout(p, cmd.speed);
  const Scalar scale = thrust_scale(p);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(cmd.achieved.u(i), w(i), Scalar(8) * eps<Scalar>() * scale);
}

template <class Scalar>
class RotorMapLayout : public ::testing::Test {};
TYPED_TEST_SUITE(RotorMapLayout, quadctl_test::Scalars, quadctl_test::ScalarName);

TYPED_TEST(RotorMapLayout, ForwardMapMatchesRotorPositionsAndSpins) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(static_cast<double>(p.min_rotor_speed),
                                           static_cast<double>(p.max_rotor_speed));
  const S tol = S(8) * eps<S>() * thrust_scale(p);
  for (int k = 0; k < 100; ++k) {
    const Vector4<S> speed(static_cast<S>(u(rng)), static_cast<S>(u(rng)), static_cast<S>(u(rng)),
                           static_cast<S>(u(rng)));
    const PlantInput<S> in = quadctl::rotor_speeds_to_input(p, speed);
    const Vector4<S> w = wrench_from_layout(p, speed);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(in.u(i), w(i), tol) << "u" << i + 1 << ", sample " << k;
    const S omega_r = -speed(0) + speed(1) - speed(2) + speed(3);
    EXPECT_NEAR(in.omega_r, omega_r, S(8) * eps<S>() * p.max_rotor_speed);
  }
  // Single-rotor checks, by hand: rotor 1 alone rolls positive (+y arm lifts), rotor 4 alone
  // pitches negative (+x arm: torque −x T), rotor 2 alone yaws negative (spins about +z).
  const S lo = p.min_rotor_speed;
  const S hi = p.max_rotor_speed;
  const S dt = p.thrust_factor * (hi * hi - lo * lo);
  const S dq = p.drag_factor * (hi * hi - lo * lo);
  const PlantInput<S> base = quadctl::rotor_speeds_to_input(p, Vector4<S>(lo, lo, lo, lo));
  const PlantInput<S> r1 = quadctl::rotor_speeds_to_input(p, Vector4<S>(hi, lo, lo, lo));
  const PlantInput<S> r2 = quadctl::rotor_speeds_to_input(p, Vector4<S>(lo, hi, lo, lo));
  const PlantInput<S> r4 = quadctl::rotor_speeds_to_input(p, Vector4<S>(lo, lo, lo, hi));
  EXPECT_NEAR(r1.u(1) - base.u(1), p.arm_length * dt, tol);
  EXPECT_NEAR(r1.u(3) - base.u(3), dq, tol);
  EXPECT_NEAR(r4.u(2) - base.u(2), -p.arm_length * dt, tol);
  EXPECT_NEAR(r2.u(3) - base.u(3), -dq, tol);
  EXPECT_NEAR(r2.omega_r - base.omega_r, hi - lo, S(8) * eps<S>() * hi);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(quadctl::rotor_spin_direction<S>(i), i % 2 == 0 ? S(-1) : S(1));
}

// Round trip for speed sets well inside the limits: |Ω1² − Ω3²|/2 and |Ω2² − Ω4²|/2 within the
// room min(Ω_max² − w, w − Ω_min²) around the mean square w. Every other feasible speed set
// round-trips too: see the next test.
TYPED_TEST(RotorMapLayout, InverseMapRoundTripsSpeedsInsideTheLimits) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(static_cast<double>(p.min_rotor_speed),
                                           static_cast<double>(p.max_rotor_speed));
  const S lo2 = p.min_rotor_speed * p.min_rotor_speed;
  const S hi2 = p.max_rotor_speed * p.max_rotor_speed;
  int tested = 0;
  for (int k = 0; k < 2000 && tested < 300; ++k) {
    const Vector4<S> speed(static_cast<S>(u(rng)), static_cast<S>(u(rng)), static_cast<S>(u(rng)),
                           static_cast<S>(u(rng)));
    const Vector4<S> sq = speed.cwiseProduct(speed);
    const S w = sq.sum() / S(4);
    const S room = std::min(hi2 - w, w - lo2);
    const S margin = S(1e-3) * hi2;  // stay clear of the boundary, where rounding may flag
    if (std::abs(sq(0) - sq(2)) / S(2) > room - margin ||
        std::abs(sq(1) - sq(3)) / S(2) > room - margin)
      continue;
    ++tested;
    const PlantInput<S> in = quadctl::rotor_speeds_to_input(p, speed);
    const RotorCommand<S> cmd = quadctl::input_to_rotor_speeds(p, in.u);
    EXPECT_TRUE(cmd.status.ok()) << "sample " << k << " bits " << cmd.status.bits();
    for (int i = 0; i < 4; ++i) {
      const S tol = S(8) * eps<S>() * hi2 / (S(2) * speed(i));
      EXPECT_NEAR(cmd.speed(i), speed(i), tol) << "rotor " << i + 1 << ", sample " << k;
    }
    EXPECT_NEAR(cmd.achieved.omega_r, in.omega_r, S(64) * eps<S>() * hi2 / p.min_rotor_speed);
  }
  EXPECT_GE(tested, 300);
  // Hover and the limits themselves.
  for (S s : {p.hover_rotor_speed(), p.min_rotor_speed, p.max_rotor_speed}) {
    const Vector4<S> speed = Vector4<S>::Constant(s);
    const RotorCommand<S> cmd =
        quadctl::input_to_rotor_speeds(p, quadctl::rotor_speeds_to_input(p, speed).u);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(cmd.speed(i), s, S(8) * eps<S>() * hi2 / (S(2) * s));
  }
}

// Every speed set inside the limits is realisable, so the inverse map must give it back with
// no saturation flag — including sets whose roll/pitch difference only fits because yaw
// shifts the pairs (e.g. (480, 470, 100, 460): |Ω1² − Ω3²|/2 exceeds min(hi − w, w − lo)).
// Speeds are drawn 1 rad/s inside the limits, so the squared-speed margin (≥ 2·50·1 = 100)
// dwarfs the rounding of the round trip (float: ~8 eps · Ω_max² ≈ 0.12).
TYPED_TEST(RotorMapLayout, InverseMapRoundTripsEveryFeasibleSpeedSet) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  std::mt19937 gen(20261212u);
  std::uniform_real_distribution<double> dist(static_cast<double>(p.min_rotor_speed) + 1.0,
                                              static_cast<double>(p.max_rotor_speed) - 1.0);
  std::vector<Vector4<S>> sets = {Vector4<S>(S(480), S(470), S(100), S(460)),
                                  Vector4<S>(S(499), S(499), S(51), S(499))};
  for (int n = 0; n < 2000; ++n) {
    sets.emplace_back(static_cast<S>(dist(gen)), static_cast<S>(dist(gen)),
                      static_cast<S>(dist(gen)), static_cast<S>(dist(gen)));
  }
  for (const Vector4<S>& speed : sets) {
    const RotorCommand<S> cmd =
        quadctl::input_to_rotor_speeds(p, quadctl::rotor_speeds_to_input(p, speed).u);
    ASSERT_TRUE(cmd.status.ok()) << cmd.status.bits() << " for " << speed.transpose();
    // Speed error from a squared-speed error δ: δ / (2 Ω) ≤ 0.12 / 100 in float.
    for (int i = 0; i < 4; ++i) ASSERT_NEAR(cmd.speed(i), speed(i), S(2e-3)) << "rotor " << i + 1;
  }
}

TYPED_TEST(RotorMapLayout, ThrustOutsideTheRotorRangeIsClamped) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  const S tol = S(8) * eps<S>() * thrust_scale(p);
  // Above the maximum: every rotor at full speed, u1 = 4 b Ω_max².
  RotorCommand<S> cmd =
      quadctl::input_to_rotor_speeds(p, Vector4<S>(S(1.3) * p.max_thrust(), 0, 0, 0));
  EXPECT_TRUE(cmd.status.has(StatusFlag::kThrustSaturated));
  EXPECT_FALSE(cmd.status.has(StatusFlag::kRollPitchTorqueSaturated));
  EXPECT_FALSE(cmd.status.has(StatusFlag::kYawTorqueSaturated));
  EXPECT_FALSE(cmd.status.is_error());
  EXPECT_NEAR(cmd.achieved.u(0), S(4) * p.thrust_factor * p.max_rotor_speed * p.max_rotor_speed,
              tol);
  expect_valid_command(p, cmd);
  // Below the minimum (including negative thrust): every rotor at idle.
  for (S u1 : {S(0.5) * p.min_thrust(), S(0), S(-5)}) {
    cmd = quadctl::input_to_rotor_speeds(p, Vector4<S>(u1, 0, 0, 0));
    EXPECT_TRUE(cmd.status.has(StatusFlag::kThrustSaturated)) << u1;
    EXPECT_NEAR(cmd.achieved.u(0), S(4) * p.thrust_factor * p.min_rotor_speed * p.min_rotor_speed,
                tol);
    expect_valid_command(p, cmd);
  }
  // Just inside the range: no flag.
  cmd = quadctl::input_to_rotor_speeds(p, Vector4<S>(S(0.99) * p.max_thrust(), 0, 0, 0));
  EXPECT_TRUE(cmd.status.ok()) << cmd.status.bits();
}

// Attitude first. With r = u2/(2 l b), q = u3/(2 l b), w = u1/(4 b), lo = Ω_min², hi = Ω_max²,
// the squared speeds are w ± r + y and w ± q − y; some w and y keep all four in [lo, hi] iff
// max(|r|, |q|) ≤ (hi − lo)/2, and then some y does iff w ∈ [lo + (|r| + |q|)/2,
// hi − (|r| + |q|)/2]. So roll/pitch is scaled only by the first bound, and thrust moves into
// that interval.
TYPED_TEST(RotorMapLayout, RollPitchWithinTheRotorSpanIsKeptAndThrustGivesWay) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  const S tol = S(16) * eps<S>() * thrust_scale(p);
  const S u1 = p.mass * p.gravity;
  // Roll 1.3 N m and pitch −1.2 N m at hover thrust: within l b (hi − lo) = 1.71 N m each, but
  // more than hover leaves (w − lo ≈ 7.9e4 rad²/s², |u2| + |u3| ≤ 2 l b · 7.9e4 ≈ 1.09 N m).
  const Vector4<S> request(u1, S(1.3), S(-1.2), S(0));
  const RotorCommand<S> cmd = quadctl::input_to_rotor_speeds(p, request);
  EXPECT_FALSE(cmd.status.has(StatusFlag::kRollPitchTorqueSaturated));
  EXPECT_TRUE(cmd.status.has(StatusFlag::kThrustSaturated));
  expect_valid_command(p, cmd);
  EXPECT_NEAR(cmd.achieved.u(1), request(1), tol);
  EXPECT_NEAR(cmd.achieved.u(2), request(2), tol);
  // Thrust raised to the lowest that leaves the room: 4 b (lo + (|r| + |q|)/2).
  const S lo = p.min_rotor_speed * p.min_rotor_speed;
  const S two_lb = S(2) * p.arm_length * p.thrust_factor;
  const S half_sum = (std::abs(request(1)) + std::abs(request(2))) / two_lb / S(2);
  EXPECT_NEAR(cmd.achieved.u(0), S(4) * p.thrust_factor * (lo + half_sum), tol);
  EXPECT_GT(cmd.achieved.u(0), u1);
}

TYPED_TEST(RotorMapLayout, RollPitchBeyondTheRotorSpanIsScaledWithDirectionKept) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  const S tol = S(16) * eps<S>() * thrust_scale(p);
  const S u1 = p.mass * p.gravity;
  const S lo = p.min_rotor_speed * p.min_rotor_speed;
  const S hi = p.max_rotor_speed * p.max_rotor_speed;
  const S span = p.arm_length * p.thrust_factor * (hi - lo);  // 1.71 N m
  for (const S thrust : {u1, S(0.2) * u1, p.max_thrust()}) {
    const Vector4<S> request(thrust, S(2) * span, S(-1.2) * span, S(0.01));
    const RotorCommand<S> cmd = quadctl::input_to_rotor_speeds(p, request);
    EXPECT_TRUE(cmd.status.has(StatusFlag::kRollPitchTorqueSaturated));
    EXPECT_FALSE(cmd.status.is_error());
    expect_valid_command(p, cmd);
    // Scaled by (hi − lo)/(2 max(|r|, |q|)) = span / max(|u2|, |u3|) = 1/2: the larger
    // component gets the whole span, the direction is exact.
    EXPECT_NEAR(cmd.achieved.u(1), span, tol);
    EXPECT_NEAR(cmd.achieved.u(2), S(-0.6) * span, tol);
    // Then a thrust that leaves room for it: |r| + |q| = 0.8 (hi − lo) after scaling, so
    // w ∈ [lo + 0.4 (hi − lo), hi − 0.4 (hi − lo)] whatever was asked.
    const S w = cmd.achieved.u(0) / (S(4) * p.thrust_factor);
    EXPECT_GE(w, lo + S(0.4) * (hi - lo) - tol / p.thrust_factor);
    EXPECT_LE(w, hi - S(0.4) * (hi - lo) + tol / p.thrust_factor);
  }
}

TYPED_TEST(RotorMapLayout, YawSaturationKeepsThrustAndRollPitch) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  const S tol = S(16) * eps<S>() * thrust_scale(p);
  const S u1 = p.mass * p.gravity;
  for (S yaw : {S(1), S(-1)}) {  // far above 4 d · 7.9e4 ≈ 0.24 N m
    const Vector4<S> request(u1, S(0.1), S(-0.05), yaw);
    const RotorCommand<S> cmd = quadctl::input_to_rotor_speeds(p, request);
    EXPECT_TRUE(cmd.status.has(StatusFlag::kYawTorqueSaturated));
    EXPECT_FALSE(cmd.status.has(StatusFlag::kThrustSaturated));
    EXPECT_FALSE(cmd.status.has(StatusFlag::kRollPitchTorqueSaturated));
    expect_valid_command(p, cmd);
    EXPECT_NEAR(cmd.achieved.u(0), u1, tol);
    EXPECT_NEAR(cmd.achieved.u(1), request(1), tol);
    EXPECT_NEAR(cmd.achieved.u(2), request(2), tol);
    EXPECT_GT(cmd.achieved.u(3) * yaw, S(0)) << "yaw torque keeps its sign";
    EXPECT_LT(std::abs(cmd.achieved.u(3)), std::abs(yaw));
    // Clamped to the largest yaw torque the range leaves: some rotor is at a limit.
    const bool at_limit =
        std::abs(cmd.speed.minCoeff() - p.min_rotor_speed) < S(1e-3) * p.min_rotor_speed ||
        std::abs(cmd.speed.maxCoeff() - p.max_rotor_speed) < S(1e-3) * p.max_rotor_speed;
    EXPECT_TRUE(at_limit);
  }
}

TYPED_TEST(RotorMapLayout, SpeedsStayWithinLimitsForArbitraryRequests) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> thrust(-10.0, 60.0);
  std::uniform_real_distribution<double> torque(-5.0, 5.0);
  for (int k = 0; k < 2000; ++k) {
    const double scale = (k % 3 == 0) ? 1e-3 : ((k % 3 == 1) ? 0.1 : 1.0);
    const Vector4<S> request(static_cast<S>(thrust(rng)), static_cast<S>(scale * torque(rng)),
                             static_cast<S>(scale * torque(rng)),
                             static_cast<S>(0.1 * scale * torque(rng)));
    SCOPED_TRACE(::testing::Message() << "request " << request.transpose());
    const RotorCommand<S> cmd = quadctl::input_to_rotor_speeds(p, request);
    EXPECT_FALSE(cmd.status.is_error());
    expect_valid_command(p, cmd);
    // Whenever no flag is set, the request is achieved.
    if (cmd.status.ok()) {
      for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(cmd.achieved.u(i), request(i), S(16) * eps<S>() * thrust_scale(p));
    }
  }
  // Huge finite requests too.
  const S big = std::numeric_limits<S>::max() / S(8);
  for (const Vector4<S>& request :
       {Vector4<S>(big, big, -big, big), Vector4<S>(-big, -big, big, -big),
        Vector4<S>(S(10), big, big, S(0))}) {
    SCOPED_TRACE(::testing::Message() << "huge finite request " << request.transpose());
    const RotorCommand<S> cmd = quadctl::input_to_rotor_speeds(p, request);
    expect_valid_command(p, cmd);
  }
}

TYPED_TEST(RotorMapLayout, NonFiniteRequestGivesHoverSpeeds) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  // Hover speed by hand: 4 b Ω² = m g.
  const S hover = std::sqrt(p.mass * p.gravity / (S(4) * p.thrust_factor));
  for (int i = 0; i < 4; ++i) {
    for (S bad : {nan, inf, -inf}) {
      Vector4<S> request(p.mass * p.gravity, 0, 0, 0);
      request(i) = bad;
      const RotorCommand<S> cmd = quadctl::input_to_rotor_speeds(p, request);
      EXPECT_TRUE(cmd.status.has(StatusFlag::kNonFiniteCommand)) << "u" << i + 1;
      EXPECT_TRUE(cmd.status.is_error());
      for (int j = 0; j < 4; ++j) EXPECT_NEAR(cmd.speed(j), hover, S(4) * eps<S>() * hover);
      EXPECT_TRUE(quadctl::all_finite(cmd.achieved.u));
      EXPECT_NEAR(cmd.achieved.u(0), p.mass * p.gravity, S(16) * eps<S>() * p.mass * p.gravity);
    }
  }
}

}  // namespace
