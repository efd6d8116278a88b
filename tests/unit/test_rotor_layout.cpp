// N-rotor layouts (vehicle/rotor_layout.hpp) and their allocation (vehicle/rotor_allocation.hpp),
// float and double:
// - the presets' geometry as documented ("+", X and hexarotor X in PX4's numbering);
// - the effectiveness matrix against first principles, computed here independently: rotor i at
//   r_i = (x_i, y_i, 0) with thrust F_i = b_i Ω_i² e_z gives the torque r_i × F_i, and its drag
//   the reaction −spin_i d_i Ω_i² e_z;
// - "+" against vehicle/rotor_map.hpp: forward map, Ωr, and the allocation on 10⁴ random
//   requests (flags and speeds);
// - round trips of realisable requests (speeds → E Ω² → allocation → same wrench, no flag) for
//   "+", X, hexarotor, an octorotor and an asymmetric quadrotor;
// - the priorities against an independent oracle: a small linear program solved by vertex
//   enumeration (no zonotope facets), stage by stage: the largest realisable scaling of
//   (u2, u3), then the thrust interval beside it, then the yaw interval;
// - hand-derived saturation cases;
// - 10⁴ random requests with huge, subnormal, NaN and Inf components: speeds finite and within
//   the limits, achieved wrench = E Ω², status consistent;
// - validation of bad layouts.

#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/vehicle/parameters.hpp>
#include <quadctl/vehicle/rotor_allocation.hpp>
#include <quadctl/vehicle/rotor_layout.hpp>
#include <quadctl/vehicle/rotor_map.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

// (Every class template is explicitly instantiated in test_explicit_instantiation.cpp.)

namespace {

using quadctl::QuadrotorParameters;
using quadctl::RotorAllocation;
using quadctl::RotorAllocator;
using quadctl::RotorLayout;
using quadctl::RotorVector;
using quadctl::Status;
using quadctl::StatusFlag;
using quadctl::Vector4;

using quadctl_test::eps;

using Vec4d = Eigen::Matrix<double, 4, 1>;

template <class S>
constexpr bool is_float() {
  return std::is_same<S, float>::value;
}

// ----- layouts beyond the presets ----------------------------------------------------------

// Octorotor X: eight rotors at 22.5° + k 45°, arm length l, alternating spins.
template <class S>
RotorLayout<S, 8> octo_layout(const QuadrotorParameters<S>& p) {
  RotorLayout<S, 8> layout;
  for (int k = 0; k < 8; ++k) {
    const double angle = (22.5 + 45.0 * k) * 3.14159265358979323846 / 180.0;
    auto& r = layout.rotor[static_cast<std::size_t>(k)];
    r.x = static_cast<S>(static_cast<double>(p.arm_length) * std::cos(angle));
    r.y = static_cast<S>(static_cast<double>(p.arm_length) * std::sin(angle));
    r.spin = (k % 2 == 0) ? S(1) : S(-1);
    r.thrust_factor = p.thrust_factor;
    r.drag_factor = p.drag_factor;
    r.min_speed = p.min_rotor_speed;
    r.max_speed = p.max_rotor_speed;
  }
  return layout;
}

// A quadrotor whose centre of mass is not at the centre of the rotors, with unequal rotors and
// limits: equal speeds give a pitch torque, so the wrench zonotope is not centred on zero torque.
template <class S>
RotorLayout<S, 4> asymmetric_layout(const QuadrotorParameters<S>& p) {
  RotorLayout<S, 4> layout = quadctl::x_layout(p);
  layout.rotor[0].x = S(0.12);  // front right
  layout.rotor[0].y = S(-0.21);
  layout.rotor[1].x = S(-0.19);  // rear left
  layout.rotor[1].y = S(0.16);
  layout.rotor[2].x = S(0.12);  // front left
  layout.rotor[2].y = S(0.21);
  layout.rotor[3].x = S(-0.19);  // rear right
  layout.rotor[3].y = S(-0.16);
  layout.rotor[1].thrust_factor = S(3.6e-5);
  layout.rotor[3].thrust_factor = S(3.6e-5);
  layout.rotor[1].drag_factor = S(9.0e-7);
  layout.rotor[3].drag_factor = S(9.0e-7);
  layout.rotor[0].max_speed = S(470);
  layout.rotor[2].min_speed = S(80);
  return layout;
}

// ----- independent references --------------------------------------------------------------

// (u1, u2, u3, u4) from first principles, in double: Σ r_i × F_i plus the drag reactions.
template <class S, int N>
Vec4d wrench_first_principles(const RotorLayout<S, N>& layout, const RotorVector<S, N>& speed) {
  double thrust = 0.0;
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < N; ++i) {
    const auto& r = layout.rotor[static_cast<std::size_t>(i)];
    const double w = static_cast<double>(speed(i));
    const double f = static_cast<double>(r.thrust_factor) * w * w;
    const Eigen::Vector3d position(static_cast<double>(r.x), static_cast<double>(r.y), 0.0);
    thrust += f;
    torque += position.cross(Eigen::Vector3d(0.0, 0.0, f));
    // The rotor turns about spin_i e_z; the air's drag on it, −spin_i d Ω² e_z, reaches the body.
    torque.z() += -static_cast<double>(r.spin) * static_cast<double>(r.drag_factor) * w * w;
  }
  return Vec4d(thrust, torque.x(), torque.y(), torque.z());
}

// Squared-speed limits and effectiveness in double, from the layout's fields.
template <class S, int N>
struct Reference {
  Eigen::Matrix<double, 4, N> e;
  Eigen::Matrix<double, N, 1> lo, hi;
  Vec4d range;       // half-range of each axis, Σ |E_ak| (hi_k − lo_k)/2
  Vec4d full_scale;  // Σ |E_ak| hi_k
  explicit Reference(const RotorLayout<S, N>& layout) {
    for (int i = 0; i < N; ++i) {
      const auto& r = layout.rotor[static_cast<std::size_t>(i)];
      RotorVector<S, N> unit = RotorVector<S, N>::Zero();
      unit(i) = S(1);
      e.col(i) = wrench_first_principles(layout, unit);
      lo(i) = static_cast<double>(r.min_speed) * static_cast<double>(r.min_speed);
      hi(i) = static_cast<double>(r.max_speed) * static_cast<double>(r.max_speed);
    }
    range = e.cwiseAbs() * ((hi - lo) / 2.0);
    full_scale = e.cwiseAbs() * hi;
  }
};

// max c·x subject to A x = b and lo ≤ x ≤ hi, for K equality rows: an optimum sits on a basic
// solution, K variables basic and every other at one of its bounds; enumerate them all. Rows
// and columns are scaled first (x by its upper bound, each row by its largest entry).
template <int K>
struct LinearProgram {
  Eigen::Matrix<double, K, Eigen::Dynamic> a;
  Eigen::Matrix<double, K, 1> b;
  Eigen::VectorXd lo, hi;

  bool feasible = false;
  double best = -std::numeric_limits<double>::infinity();

  double maximise(const Eigen::VectorXd& c) {
    const int n = static_cast<int>(a.cols());
    Eigen::Matrix<double, K, Eigen::Dynamic> as = a;
    Eigen::Matrix<double, K, 1> bs = b;
    Eigen::VectorXd cs = c, los = lo, his = hi;
    for (int j = 0; j < n; ++j) {
      const double s = std::max(std::abs(hi(j)), 1e-300);
      as.col(j) *= s;
      cs(j) *= s;
      los(j) /= s;
      his(j) /= s;
    }
    for (int r = 0; r < K; ++r) {
      const double s = as.row(r).cwiseAbs().maxCoeff();
      as.row(r) /= s;
      bs(r) /= s;
    }
    feasible = false;
    best = -std::numeric_limits<double>::infinity();
    const double tol = 1e-10;
    for (unsigned basis = 0; basis < (1u << n); ++basis) {
      if (__builtin_popcount(basis) != K) continue;
      std::array<int, static_cast<std::size_t>(K)> bi{};
      std::vector<int> nonbasic;
      int m = 0;
      for (int j = 0; j < n; ++j) {
        if (basis & (1u << j))
          bi[static_cast<std::size_t>(m++)] = j;
        else
          nonbasic.push_back(j);
      }
      Eigen::Matrix<double, K, K> ab;
      for (int r = 0; r < K; ++r) ab.col(r) = as.col(bi[static_cast<std::size_t>(r)]);
      const Eigen::FullPivLU<Eigen::Matrix<double, K, K>> lu(ab);
      if (lu.rank() < K) continue;
      const unsigned patterns = 1u << nonbasic.size();
      for (unsigned pattern = 0; pattern < patterns; ++pattern) {
        Eigen::VectorXd x(n);
        Eigen::Matrix<double, K, 1> rhs = bs;
        for (std::size_t q = 0; q < nonbasic.size(); ++q) {
          const int j = nonbasic[q];
          x(j) = (pattern & (1u << q)) ? his(j) : los(j);
          rhs -= as.col(j) * x(j);
        }
        const Eigen::Matrix<double, K, 1> xb = lu.solve(rhs);
        bool ok = true;
        for (int r = 0; r < K; ++r) {
          const int j = bi[static_cast<std::size_t>(r)];
          x(j) = xb(r);
          if (xb(r) < los(j) - tol || xb(r) > his(j) + tol) ok = false;
        }
        if (!ok) continue;
        feasible = true;
        best = std::max(best, cs.dot(x));
      }
    }
    return best;
  }
};

// The lexicographic optimum of the documented priorities, from linear programs alone.
struct OracleResult {
  Vec4d wrench;       // (T*, rp*, Y*)
  double rp_scale;    // largest realisable multiple of the (u2, u3) direction
  double rp_request;  // max(|u2|, |u3|)
  double thrust_min, thrust_max, yaw_min, yaw_max;
};

template <class S, int N>
OracleResult oracle(const Reference<S, N>& ref, const Vec4d& u) {
  OracleResult out{};
  // 1. Roll/pitch: max β such that E_rp s = β dir for some s in the box.
  const double largest = std::max(std::abs(u(1)), std::abs(u(2)));
  Eigen::Vector2d rp(u(1), u(2));
  out.rp_request = largest;
  out.rp_scale = std::numeric_limits<double>::infinity();
  if (largest > 0.0) {
    const Eigen::Vector2d dir = rp / largest;
    LinearProgram<2> lp;
    lp.a.resize(2, N + 1);
    lp.a.leftCols(N) = ref.e.template middleRows<2>(1);
    lp.a.col(N) = -dir;
    lp.b.setZero();
    lp.lo.resize(N + 1);
    lp.hi.resize(N + 1);
    lp.lo.head(N) = ref.lo;
    lp.hi.head(N) = ref.hi;
    lp.lo(N) = 0.0;
    lp.hi(N) = 1e3;
    Eigen::VectorXd c = Eigen::VectorXd::Zero(N + 1);
    c(N) = 1.0;
    out.rp_scale = lp.maximise(c);
    if (out.rp_scale < largest) rp = out.rp_scale * dir;
  }
  // 2. Thrust interval beside rp.
  LinearProgram<2> lt;
  lt.a = ref.e.template middleRows<2>(1);
  lt.b = rp;
  lt.lo = ref.lo;
  lt.hi = ref.hi;
  const Eigen::VectorXd thrust_row = ref.e.row(0).transpose();
  out.thrust_max = lt.maximise(thrust_row);
  out.thrust_min = -lt.maximise(-thrust_row);
  const double thrust = std::min(std::max(u(0), out.thrust_min), out.thrust_max);
  // 3. Yaw interval beside (thrust, rp).
  LinearProgram<3> ly;
  ly.a = ref.e.template topRows<3>();
  ly.b = Eigen::Vector3d(thrust, rp(0), rp(1));
  ly.lo = ref.lo;
  ly.hi = ref.hi;
  const Eigen::VectorXd yaw_row = ref.e.row(3).transpose();
  out.yaw_max = ly.maximise(yaw_row);
  out.yaw_min = -ly.maximise(-yaw_row);
  const double yaw = std::min(std::max(u(3), out.yaw_min), out.yaw_max);
  out.wrench = Vec4d(thrust, rp(0), rp(1), yaw);
  return out;
}

// ----- shared checks -------------------------------------------------------------------------

// Speeds finite and within the limits; achieved = E Ω² bit for bit and ≈ first principles.
template <class S, int N>
void expect_valid_allocation(const RotorAllocator<S, N>& alloc, const RotorAllocation<S, N>& out) {
  const RotorLayout<S, N>& layout = alloc.layout();
  for (int i = 0; i < N; ++i) {
    const auto& r = layout.rotor[static_cast<std::size_t>(i)];
    ASSERT_TRUE(std::isfinite(out.speed(i))) << "rotor " << i + 1;
    ASSERT_GE(out.speed(i), r.min_speed) << "rotor " << i + 1;
    ASSERT_LE(out.speed(i), r.max_speed) << "rotor " << i + 1;
  }
  const quadctl::PlantInput<S> forward = quadctl::rotor_speeds_to_input(layout, out.speed);
  for (int a = 0; a < 4; ++a) ASSERT_EQ(out.achieved.u(a), forward.u(a)) << "u" << a + 1;
  ASSERT_EQ(out.achieved.omega_r, forward.omega_r);
  const Reference<S, N> ref(layout);
  const Vec4d w = wrench_first_principles(layout, out.speed);
  for (int a = 0; a < 4; ++a)
    ASSERT_NEAR(static_cast<double>(out.achieved.u(a)), w(a),
                16.0 * static_cast<double>(eps<S>()) * ref.full_scale(a))
        << "u" << a + 1;
}

template <class S>
class RotorLayoutTest : public ::testing::Test {};
TYPED_TEST_SUITE(RotorLayoutTest, quadctl_test::Scalars, quadctl_test::ScalarName);

// ----- geometry ------------------------------------------------------------------------------

TYPED_TEST(RotorLayoutTest, PresetsHaveTheDocumentedGeometry) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  const double l = static_cast<double>(p.arm_length);
  const double tol = 4.0 * static_cast<double>(eps<S>()) * l;
  auto expect_rotor = [&](const quadctl::RotorGeometry<S>& r, double x, double y, double spin,
                          const char* what) {
    EXPECT_NEAR(static_cast<double>(r.x), x, tol) << what;
    EXPECT_NEAR(static_cast<double>(r.y), y, tol) << what;
    EXPECT_EQ(static_cast<double>(r.spin), spin) << what;
    EXPECT_EQ(r.thrust_factor, p.thrust_factor) << what;
    EXPECT_EQ(r.drag_factor, p.drag_factor) << what;
    EXPECT_EQ(r.min_speed, p.min_rotor_speed) << what;
    EXPECT_EQ(r.max_speed, p.max_rotor_speed) << what;
  };
  // "+": docs/conventions.md C5.
  const auto plus = quadctl::plus_layout(p);
  expect_rotor(plus.rotor[0], 0, l, -1, "+ rotor 1 (+y, clockwise)");
  expect_rotor(plus.rotor[1], -l, 0, 1, "+ rotor 2 (-x, counter-clockwise)");
  expect_rotor(plus.rotor[2], 0, -l, -1, "+ rotor 3 (-y, clockwise)");
  expect_rotor(plus.rotor[3], l, 0, 1, "+ rotor 4 (+x, counter-clockwise)");
  // X, PX4 numbering: 1 front right CCW, 2 rear left CCW, 3 front left CW, 4 rear right CW
  // (front = +x, right = −y in FLU).
  const double a = l / std::sqrt(2.0);
  const auto x = quadctl::x_layout(p);
  expect_rotor(x.rotor[0], a, -a, 1, "X rotor 1 (front right, counter-clockwise)");
  expect_rotor(x.rotor[1], -a, a, 1, "X rotor 2 (rear left, counter-clockwise)");
  expect_rotor(x.rotor[2], a, a, -1, "X rotor 3 (front left, clockwise)");
  expect_rotor(x.rotor[3], -a, -a, -1, "X rotor 4 (rear right, clockwise)");
  // Hexarotor X, PX4 numbering: 1 mid right CW, 2 mid left CCW, 3 front left CW, 4 rear right
  // CCW, 5 front right CCW, 6 rear left CW; arms at −90°, 90°, 30°, −150°, −30°, 150°.
  const auto hex = quadctl::hexarotor_layout(p);
  const std::array<double, 6> angle_deg = {-90, 90, 30, -150, -30, 150};
  const std::array<double, 6> spin = {-1, 1, -1, 1, 1, -1};
  for (std::size_t i = 0; i < 6; ++i) {
    const double t = angle_deg[i] * 3.14159265358979323846 / 180.0;
    expect_rotor(hex.rotor[i], l * std::cos(t), l * std::sin(t), spin[i], "hexarotor");
  }
  // Around the hexarotor (by angle), the spins alternate; every preset's spins cancel.
  const std::array<std::size_t, 6> by_angle = {2, 1, 5, 3, 0, 4};  // 30°, 90°, ..., 330°
  for (std::size_t k = 0; k < 6; ++k)
    EXPECT_EQ(hex.rotor[by_angle[k]].spin, -hex.rotor[by_angle[(k + 1) % 6]].spin) << k;
  EXPECT_EQ(plus.spin().sum(), S(0));
  EXPECT_EQ(x.spin().sum(), S(0));
  EXPECT_EQ(hex.spin().sum(), S(0));
  EXPECT_TRUE(quadctl::validate(plus).ok);
  EXPECT_TRUE(quadctl::validate(x).ok);
  EXPECT_TRUE(quadctl::validate(hex).ok);
}

// E Ω² against Σ r_i × F_i and the drag reactions, for every preset and two more layouts.
template <class S, int N>
void check_effectiveness(const RotorLayout<S, N>& layout, unsigned seed) {
  const Reference<S, N> ref(layout);
  std::mt19937 rng(seed);
  for (int k = 0; k < 200; ++k) {
    RotorVector<S, N> speed;
    for (int i = 0; i < N; ++i) {
      const auto& r = layout.rotor[static_cast<std::size_t>(i)];
      std::uniform_real_distribution<double> d(static_cast<double>(r.min_speed),
                                               static_cast<double>(r.max_speed));
      speed(i) = static_cast<S>(d(rng));
    }
    const quadctl::PlantInput<S> in = quadctl::rotor_speeds_to_input(layout, speed);
    const Vec4d w = wrench_first_principles(layout, speed);
    for (int a = 0; a < 4; ++a)
      ASSERT_NEAR(static_cast<double>(in.u(a)), w(a),
                  8.0 * static_cast<double>(eps<S>()) * ref.full_scale(a))
          << "u" << a + 1 << ", sample " << k;
    double omega_r = 0.0;
    for (int i = 0; i < N; ++i)
      omega_r += static_cast<double>(layout.rotor[static_cast<std::size_t>(i)].spin) *
                 static_cast<double>(speed(i));
    ASSERT_NEAR(static_cast<double>(quadctl::residual_rotor_speed(layout, speed)), omega_r,
                8.0 * N * static_cast<double>(eps<S>() * layout.rotor[0].max_speed));
    ASSERT_EQ(in.omega_r, quadctl::residual_rotor_speed(layout, speed));
  }
  // Column by column, by hand: rotor i alone gives (b, y b, −x b, −spin d) per unit Ω².
  const Eigen::Matrix<S, 4, N> e = layout.effectiveness();
  for (int i = 0; i < N; ++i) {
    const auto& r = layout.rotor[static_cast<std::size_t>(i)];
    EXPECT_EQ(e(0, i), r.thrust_factor);
    EXPECT_EQ(e(1, i), r.y * r.thrust_factor);
    EXPECT_EQ(e(2, i), -r.x * r.thrust_factor);
    EXPECT_EQ(e(3, i), -r.spin * r.drag_factor);
  }
}

TYPED_TEST(RotorLayoutTest, EffectivenessMatchesFirstPrinciples) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  check_effectiveness(quadctl::plus_layout(p), 1u);
  check_effectiveness(quadctl::x_layout(p), 2u);
  check_effectiveness(quadctl::hexarotor_layout(p), 3u);
  check_effectiveness(octo_layout(p), 4u);
  check_effectiveness(asymmetric_layout(p), 5u);
  // Signs by hand on the X: front-right rotor 1 alone rolls negative (arm at −y: torque y T)
  // and pitches negative (arm at +x: torque −x T); it turns counter-clockwise, so yaws negative.
  const auto e = quadctl::x_layout(p).effectiveness();
  EXPECT_LT(e(1, 0), S(0));
  EXPECT_LT(e(2, 0), S(0));
  EXPECT_LT(e(3, 0), S(0));
  EXPECT_GT(e(1, 2), S(0));  // front left: rolls positive
  EXPECT_LT(e(2, 2), S(0));  // and pitches negative (nose down)
  EXPECT_GT(e(3, 2), S(0));  // clockwise: yaws positive
}

// ----- "+" against vehicle/rotor_map.hpp --------------------------------------------------------

TYPED_TEST(RotorLayoutTest, PlusLayoutReproducesTheRotorMapForwardMap) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  const auto plus = quadctl::plus_layout(p);
  const auto e = plus.effectiveness();
  // The same coefficients, bit for bit: b, l b (as rotor_map forms it), d.
  const S lb = p.arm_length * p.thrust_factor;
  const Eigen::Matrix<S, 4, 4> expected =
      (Eigen::Matrix<S, 4, 4>() << p.thrust_factor, p.thrust_factor, p.thrust_factor,
       p.thrust_factor, lb, 0, -lb, 0, 0, lb, 0, -lb, p.drag_factor, -p.drag_factor, p.drag_factor,
       -p.drag_factor)
          .finished();
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 4; ++i) EXPECT_EQ(e(a, i), expected(a, i)) << a << ", " << i;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(static_cast<double>(p.min_rotor_speed),
                                           static_cast<double>(p.max_rotor_speed));
  const S scale = p.max_thrust();
  for (int k = 0; k < 500; ++k) {
    const Vector4<S> speed(static_cast<S>(d(rng)), static_cast<S>(d(rng)), static_cast<S>(d(rng)),
                           static_cast<S>(d(rng)));
    const quadctl::PlantInput<S> ours = quadctl::rotor_speeds_to_input(plus, speed);
    const quadctl::PlantInput<S> map = quadctl::rotor_speeds_to_input(p, speed);
    // Same products, summed in another order: equal to rounding.
    for (int a = 0; a < 4; ++a) ASSERT_NEAR(ours.u(a), map.u(a), S(8) * eps<S>() * scale) << a;
    ASSERT_NEAR(ours.omega_r, map.omega_r, S(8) * eps<S>() * p.max_rotor_speed);
    ASSERT_NEAR(quadctl::residual_rotor_speed(plus, speed), map.omega_r,
                S(8) * eps<S>() * p.max_rotor_speed);
  }
}

// Both allocations solve the same problem for the "+" layout with the same priorities: on 10⁴
// random requests (a third realisable, the rest saturating some axis) they must give the same
// flags and the same squared speeds to rounding. The one documented difference: quadctl's
// allocator does not flag a request outside the realisable set by less than 32 eps of an axis'
// range (the rotor map flags any change); no random request falls in that band.
TYPED_TEST(RotorLayoutTest, PlusAllocationAgreesWithTheRotorMap) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  const RotorAllocator<S, 4> alloc(quadctl::plus_layout(p), p.mass * p.gravity);
  ASSERT_TRUE(alloc.validation().ok) << alloc.validation().field;
  const S lo = p.min_rotor_speed * p.min_rotor_speed;
  const S hi = p.max_rotor_speed * p.max_rotor_speed;
  const S torque_span = p.arm_length * p.thrust_factor * (hi - lo);  // max |u2|, |u3|
  const S yaw_span = S(2) * p.drag_factor * (hi - lo);               // max |u4|
  std::mt19937 rng(20240607u);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> thrust(-0.2, 1.2);
  const std::array<double, 4> scales = {0.01, 0.2, 0.6, 1.5};
  int flag_mismatches = 0;
  int speed_mismatches = 0;
  int saturated = 0;
  double worst_sq = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const double sc = scales[static_cast<std::size_t>(k % 4)];
    const Vector4<S> u(static_cast<S>(thrust(rng) * static_cast<double>(p.max_thrust())),
                       static_cast<S>(sc * unit(rng) * static_cast<double>(torque_span)),
                       static_cast<S>(sc * unit(rng) * static_cast<double>(torque_span)),
                       static_cast<S>(sc * unit(rng) * static_cast<double>(yaw_span)));
    const RotorAllocation<S, 4> ours = alloc.allocate(u);
    const quadctl::RotorCommand<S> map = quadctl::input_to_rotor_speeds(p, u);
    if (!map.status.ok()) ++saturated;
    if (ours.status != map.status) {
      ++flag_mismatches;
      ADD_FAILURE() << "flags " << ours.status.bits() << " vs rotor_map " << map.status.bits()
                    << " for " << u.transpose();
    }
    for (int i = 0; i < 4; ++i) {
      const double diff = std::abs(static_cast<double>(ours.speed(i) * ours.speed(i)) -
                                   static_cast<double>(map.speed(i) * map.speed(i)));
      worst_sq = std::max(worst_sq, diff / static_cast<double>(hi));
      if (diff > 64.0 * static_cast<double>(eps<S>() * hi)) {
        ++speed_mismatches;
        ADD_FAILURE() << "rotor " << i + 1 << ": " << ours.speed(i) << " vs rotor_map "
                      << map.speed(i) << " for " << u.transpose();
      }
    }
  }
  std::printf(
      "[ %s ] '+' vs rotor_map: 10000 requests, %d saturated; flag mismatches %d, "
      "speed mismatches %d; largest |ΔΩ²|/Ω_max² = %.2g (%.1f eps)\n",
      quadctl_test::ScalarName::GetName<S>(0).c_str(), saturated, flag_mismatches, speed_mismatches,
      worst_sq, worst_sq / static_cast<double>(eps<S>()));
  EXPECT_GT(saturated, 3000);
  EXPECT_EQ(flag_mismatches, 0);
  EXPECT_EQ(speed_mismatches, 0);
  // The band: speed sets with rotors exactly at Ω_min or Ω_max are realisable, but their
  // E Ω², rounded, may lie an ulp outside; the rotor map then flags, quadctl's allocator does
  // not. Same speeds to rounding either way.
  int map_flagged = 0;
  for (int k = 0; k < 2000; ++k) {
    Vector4<S> speed;
    for (int i = 0; i < 4; ++i) {
      const auto c = rng() % 3;
      speed(i) = c == 0   ? p.min_rotor_speed
                 : c == 1 ? p.max_rotor_speed
                          : static_cast<S>(60.0 + 430.0 * (unit(rng) + 1.0) / 2.0);
    }
    const Vector4<S> u = quadctl::rotor_speeds_to_input(p, speed).u;
    const RotorAllocation<S, 4> ours = alloc.allocate(u);
    const quadctl::RotorCommand<S> map = quadctl::input_to_rotor_speeds(p, u);
    ASSERT_TRUE(ours.status.ok()) << ours.status.bits() << " for " << speed.transpose();
    if (!map.status.ok()) ++map_flagged;
    for (int i = 0; i < 4; ++i)
      ASSERT_NEAR(ours.speed(i) * ours.speed(i), map.speed(i) * map.speed(i),
                  S(64) * eps<S>() * hi);
  }
  std::printf(
      "[ %s ] '+' at the limits: 2000 realisable speed sets with rotors exactly at a "
      "limit: flagged by rotor_map %d, by RotorAllocator 0\n",
      quadctl_test::ScalarName::GetName<S>(0).c_str(), map_flagged);
  // Non-finite requests: both fall back to the hover speed.
  const Vector4<S> bad(std::numeric_limits<S>::quiet_NaN(), 0, 0, 0);
  const auto ours = alloc.allocate(bad);
  const auto map = quadctl::input_to_rotor_speeds(p, bad);
  EXPECT_EQ(ours.status, map.status);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(ours.speed(i), map.speed(i), S(4) * eps<S>() * hi);
}

// ----- round trips ---------------------------------------------------------------------------

// Speeds drawn 1 rad/s inside their limits (a squared-speed margin ≥ 2 Ω_min ≥ 100 rad²/s², far
// above rounding), some sets pressed to the limits: E Ω² is realisable, so the allocation must
// give it back with no flag; for N = 4 the speeds are unique and come back too.
template <class S, int N>
void check_round_trip(const RotorLayout<S, N>& layout, S hover_thrust, unsigned seed) {
  const RotorAllocator<S, N> alloc(layout, hover_thrust);
  ASSERT_TRUE(alloc.validation().ok)
      << alloc.validation().field << ": " << alloc.validation().problem;
  const Reference<S, N> ref(layout);
  std::mt19937 rng(seed);
  for (int k = 0; k < 3000; ++k) {
    RotorVector<S, N> speed;
    for (int i = 0; i < N; ++i) {
      const auto& r = layout.rotor[static_cast<std::size_t>(i)];
      const double lo = static_cast<double>(r.min_speed) + 1.0;
      const double hi = static_cast<double>(r.max_speed) - 1.0;
      std::uniform_real_distribution<double> d(lo, hi);
      const int mode = k % 3;  // 0: anywhere; 1, 2: pressed towards the limits
      double w = d(rng);
      if (mode == 1) w = (rng() % 2 == 0) ? lo + 0.05 * (w - lo) : hi - 0.05 * (hi - w);
      if (mode == 2 && rng() % 3 == 0) w = (rng() % 2 == 0) ? lo : hi;
      speed(i) = static_cast<S>(w);
    }
    const Vector4<S> u = quadctl::rotor_speeds_to_input(layout, speed).u;
    const RotorAllocation<S, N> out = alloc.allocate(u);
    ASSERT_TRUE(out.status.ok()) << "bits " << out.status.bits() << " for speeds "
                                 << speed.transpose();
    expect_valid_allocation(alloc, out);
    for (int a = 0; a < 4; ++a)
      ASSERT_NEAR(static_cast<double>(out.achieved.u(a)), static_cast<double>(u(a)),
                  32.0 * static_cast<double>(eps<S>()) * ref.full_scale(a))
          << "u" << a + 1 << " for speeds " << speed.transpose();
    if (N == 4) {
      for (int i = 0; i < N; ++i)
        ASSERT_NEAR(static_cast<double>(out.speed(i)), static_cast<double>(speed(i)),
                    64.0 * static_cast<double>(eps<S>()) * ref.hi(i) / (2.0 * 50.0))
            << "rotor " << i + 1;
    }
  }
}

TYPED_TEST(RotorLayoutTest, RealisableRequestsRoundTripWithNoFlag) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  const S mg = p.mass * p.gravity;
  check_round_trip(quadctl::plus_layout(p), mg, 21u);
  check_round_trip(quadctl::x_layout(p), mg, 22u);
  check_round_trip(quadctl::hexarotor_layout(p), mg, 23u);
  check_round_trip(octo_layout(p), mg, 24u);
  check_round_trip(asymmetric_layout(p), mg, 25u);
}

// Unsaturated hexarotor requests: the speeds are E⁺ u (the minimum-norm squared speeds), and
// E E⁺ = I.
TYPED_TEST(RotorLayoutTest, PseudoInverseIsTheMinimumNormSolution) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  const auto hex = quadctl::hexarotor_layout(p);
  const RotorAllocator<S, 6> alloc(hex, p.mass * p.gravity);
  ASSERT_TRUE(alloc.validation().ok);
  const Eigen::Matrix<double, 4, 4> product =
      hex.effectiveness().template cast<double>() * alloc.pseudo_inverse().template cast<double>();
  EXPECT_LT((product - Eigen::Matrix<double, 4, 4>::Identity()).cwiseAbs().maxCoeff(),
            16.0 * static_cast<double>(eps<S>()));
  const Eigen::Matrix<double, 6, 4> reference =
      hex.effectiveness().template cast<double>().completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::Matrix<double, 6, 4> ours = alloc.pseudo_inverse().template cast<double>();
  for (int c = 0; c < 4; ++c)
    EXPECT_LT((ours.col(c) - reference.col(c)).norm(),
              64.0 * static_cast<double>(eps<S>()) * reference.col(c).norm())
        << "column " << c;
  // Hover: all six at √(m g / (6 b)).
  const S hover = std::sqrt(p.mass * p.gravity / (S(6) * p.thrust_factor));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(alloc.hover_speed()(i), hover, S(8) * eps<S>() * hover);
  // A small request: Ω² = E⁺ u exactly as computed by the reference pseudo-inverse.
  const Vector4<S> u(S(11), S(0.2), S(-0.1), S(0.03));
  const auto out = alloc.allocate(u);
  ASSERT_TRUE(out.status.ok());
  const Eigen::Matrix<double, 6, 1> sq = reference * u.template cast<double>();
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(static_cast<double>(out.speed(i) * out.speed(i)), sq(i),
                64.0 * static_cast<double>(eps<S>()) * 250000.0);
}

// ----- priorities ----------------------------------------------------------------------------

// The allocation against the linear-programming oracle on random requests, each axis
// saturated in some of them. Flags are checked away from the boundary (relative margin 1e-4).
template <class S, int N>
void check_priorities(const RotorLayout<S, N>& layout, S hover_thrust, int count, unsigned seed) {
  const RotorAllocator<S, N> alloc(layout, hover_thrust);
  ASSERT_TRUE(alloc.validation().ok) << alloc.validation().field;
  const Reference<S, N> ref(layout);
  const double rel = is_float<S>() ? 5e-6 : 1e-12;
  const double margin = 1e-4;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> thrust(-0.2, 1.2);
  const std::array<double, 3> scales = {0.1, 0.6, 1.6};
  std::array<int, 3> flagged{};
  double worst = 0.0;
  for (int k = 0; k < count; ++k) {
    const double sc = scales[static_cast<std::size_t>(k % 3)];
    const double sc_yaw = scales[static_cast<std::size_t>((k / 3) % 3)];
    const Vec4d request(thrust(rng) * ref.full_scale(0), sc * unit(rng) * ref.range(1),
                        sc * unit(rng) * ref.range(2), sc_yaw * unit(rng) * ref.range(3));
    const Vector4<S> u = request.cast<S>();
    const Vec4d ud = u.template cast<double>();
    const RotorAllocation<S, N> out = alloc.allocate(u);
    SCOPED_TRACE(::testing::Message() << "request " << ud.transpose());
    expect_valid_allocation(alloc, out);
    const OracleResult o = oracle(ref, ud);
    const Vec4d achieved = out.achieved.u.template cast<double>();
    for (int a = 0; a < 4; ++a)
      worst = std::max(worst, std::abs(achieved(a) - o.wrench(a)) / ref.full_scale(a));
    for (int a = 0; a < 4; ++a)
      ASSERT_NEAR(achieved(a), o.wrench(a), rel * ref.full_scale(a))
          << "u" << a + 1 << ": oracle " << o.wrench.transpose() << ", flags " << out.status.bits();
    // Flags, away from the boundary.
    if (o.rp_scale < o.rp_request * (1.0 - margin)) {
      EXPECT_TRUE(out.status.has(StatusFlag::kRollPitchTorqueSaturated));
      ++flagged[0];
      // Direction kept: achieved ∥ request, same sense.
      const double cross = achieved(1) * ud(2) - achieved(2) * ud(1);
      EXPECT_NEAR(cross, 0.0, rel * ref.full_scale(1) * ud.segment<2>(1).norm());
      EXPECT_GT(achieved.segment<2>(1).dot(ud.segment<2>(1)), 0.0);
    } else if (o.rp_scale > o.rp_request * (1.0 + margin)) {
      EXPECT_FALSE(out.status.has(StatusFlag::kRollPitchTorqueSaturated));
    }
    const double thrust_margin = margin * ref.range(0);
    if (ud(0) > o.thrust_max + thrust_margin || ud(0) < o.thrust_min - thrust_margin) {
      EXPECT_TRUE(out.status.has(StatusFlag::kThrustSaturated));
      ++flagged[1];
    } else if (ud(0) < o.thrust_max - thrust_margin && ud(0) > o.thrust_min + thrust_margin) {
      EXPECT_FALSE(out.status.has(StatusFlag::kThrustSaturated));
    }
    const double yaw_margin = margin * ref.range(3);
    if (ud(3) > o.yaw_max + yaw_margin || ud(3) < o.yaw_min - yaw_margin) {
      EXPECT_TRUE(out.status.has(StatusFlag::kYawTorqueSaturated));
      ++flagged[2];
    } else if (ud(3) < o.yaw_max - yaw_margin && ud(3) > o.yaw_min + yaw_margin) {
      EXPECT_FALSE(out.status.has(StatusFlag::kYawTorqueSaturated));
    }
    EXPECT_FALSE(out.status.is_error());
  }
  std::printf(
      "[ %s ] N = %d: %d requests, flagged roll/pitch %d, thrust %d, yaw %d; largest "
      "|achieved - oracle| / full scale = %.2g\n",
      quadctl_test::ScalarName::GetName<S>(0).c_str(), N, count, flagged[0], flagged[1], flagged[2],
      worst);
  // Every priority was exercised.
  EXPECT_GT(flagged[0], count / 20);
  EXPECT_GT(flagged[1], count / 20);
  EXPECT_GT(flagged[2], count / 20);
}

TYPED_TEST(RotorLayoutTest, PrioritiesMatchALinearProgramOracle) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  const S mg = p.mass * p.gravity;
  check_priorities(quadctl::plus_layout(p), mg, 600, 31u);
  check_priorities(quadctl::x_layout(p), mg, 600, 32u);
  check_priorities(quadctl::hexarotor_layout(p), mg, 600, 33u);
  check_priorities(asymmetric_layout(p), mg, 600, 34u);
  check_priorities(octo_layout(p), mg, 150, 35u);
}

// Hand-derived cases. With δ = (Ω_max² − Ω_min²)/2, the largest pure roll torque is
// Σ |y_i| b δ, reached with every rotor on one side at Ω_max and the other at Ω_min:
// "+": l b (hi − lo); X: √2 l b (hi − lo); hexarotor X: 2 l b (hi − lo). Largest pure pitch:
// "+" l b (hi − lo), X √2 l b (hi − lo), hexarotor √3 l b (hi − lo).
template <class S, int N>
void check_hand_cases(const RotorLayout<S, N>& layout, S mg, double roll_span_lb,
                      double pitch_span_lb) {
  const RotorAllocator<S, N> alloc(layout, mg);
  ASSERT_TRUE(alloc.validation().ok);
  const Reference<S, N> ref(layout);
  const auto& r0 = layout.rotor[0];
  const double l = std::hypot(static_cast<double>(r0.x), static_cast<double>(r0.y));
  const double b = static_cast<double>(r0.thrust_factor);
  const double width = ref.hi(0) - ref.lo(0);
  const double roll_span = roll_span_lb * l * b * width;
  const double pitch_span = pitch_span_lb * l * b * width;
  const double tol = (is_float<S>() ? 1e-5 : 1e-11);
  // 1. Pure roll twice beyond the span: scaled to the span, no pitch, no yaw change needed.
  {
    const auto out = alloc.allocate(Vector4<S>(mg, static_cast<S>(2.0 * roll_span), 0, 0));
    expect_valid_allocation(alloc, out);
    EXPECT_TRUE(out.status.has(StatusFlag::kRollPitchTorqueSaturated));
    EXPECT_NEAR(static_cast<double>(out.achieved.u(1)), roll_span, tol * ref.full_scale(1));
    EXPECT_NEAR(static_cast<double>(out.achieved.u(2)), 0.0, tol * ref.full_scale(2));
    // The whole span needs every rotor off the x axis at a limit, one side at Ω_max, the other
    // at Ω_min. When that is every rotor (X, hexarotor), the thrust is forced to
    // Σ b (hi + lo)/2, far above m g; on the "+", rotors 2 and 4 still give m g.
    bool all_off_axis = true;
    for (const auto& r : layout.rotor) all_off_axis = all_off_axis && std::abs(r.y) > S(1e-3);
    EXPECT_EQ(out.status.has(StatusFlag::kThrustSaturated), all_off_axis);
    for (int i = 0; i < N; ++i) {
      const double s = static_cast<double>(out.speed(i) * out.speed(i));
      if (std::abs(static_cast<double>(layout.rotor[static_cast<std::size_t>(i)].y)) > 1e-3) {
        EXPECT_TRUE(std::abs(s - ref.lo(i)) < 1e-3 * width ||
                    std::abs(s - ref.hi(i)) < 1e-3 * width)
            << "rotor " << i + 1 << " at " << out.speed(i);
      }
    }
  }
  // 2. Pure pitch just within the span (99 %): kept, no roll/pitch flag.
  {
    const auto out = alloc.allocate(Vector4<S>(mg, 0, static_cast<S>(-0.99 * pitch_span), 0));
    EXPECT_FALSE(out.status.has(StatusFlag::kRollPitchTorqueSaturated));
    EXPECT_NEAR(static_cast<double>(out.achieved.u(2)), -0.99 * pitch_span,
                tol * ref.full_scale(2));
  }
  // 3. Thrust beyond the maximum with a small torque: thrust clamped, torques kept.
  {
    const Vector4<S> u(static_cast<S>(2.0 * ref.full_scale(0)), static_cast<S>(0.05 * roll_span),
                       static_cast<S>(-0.05 * pitch_span), 0);
    const auto out = alloc.allocate(u);
    expect_valid_allocation(alloc, out);
    EXPECT_TRUE(out.status.has(StatusFlag::kThrustSaturated));
    EXPECT_FALSE(out.status.has(StatusFlag::kRollPitchTorqueSaturated));
    EXPECT_NEAR(static_cast<double>(out.achieved.u(1)), static_cast<double>(u(1)),
                tol * ref.full_scale(1));
    EXPECT_NEAR(static_cast<double>(out.achieved.u(2)), static_cast<double>(u(2)),
                tol * ref.full_scale(2));
    EXPECT_LT(static_cast<double>(out.achieved.u(0)), ref.full_scale(0));
    EXPECT_GT(static_cast<double>(out.achieved.u(0)), 0.9 * ref.full_scale(0));
  }
  // 4. Negative thrust: clamped to the idle thrust (every rotor at Ω_min).
  {
    const auto out = alloc.allocate(Vector4<S>(S(-5), 0, 0, 0));
    EXPECT_TRUE(out.status.has(StatusFlag::kThrustSaturated));
    for (int i = 0; i < N; ++i)
      EXPECT_NEAR(static_cast<double>(out.speed(i)),
                  static_cast<double>(layout.rotor[static_cast<std::size_t>(i)].min_speed),
                  is_float<S>() ? 1e-2 : 1e-7);
  }
  // 5. Huge yaw at hover thrust with a small roll: yaw clamped, thrust and roll kept, and the
  //    yaw torque keeps its sign.
  for (const double sign : {1.0, -1.0}) {
    const Vector4<S> u(mg, static_cast<S>(0.05 * roll_span), 0, static_cast<S>(sign * 10.0));
    const auto out = alloc.allocate(u);
    expect_valid_allocation(alloc, out);
    EXPECT_TRUE(out.status.has(StatusFlag::kYawTorqueSaturated));
    EXPECT_FALSE(out.status.has(StatusFlag::kThrustSaturated));
    EXPECT_FALSE(out.status.has(StatusFlag::kRollPitchTorqueSaturated));
    EXPECT_NEAR(static_cast<double>(out.achieved.u(0)), static_cast<double>(mg),
                tol * ref.full_scale(0));
    EXPECT_NEAR(static_cast<double>(out.achieved.u(1)), static_cast<double>(u(1)),
                tol * ref.full_scale(1));
    EXPECT_GT(static_cast<double>(out.achieved.u(3)) * sign, 0.0);
  }
  // 6. Roll/pitch within the span but more than hover leaves: kept, thrust gives way.
  {
    const Vector4<S> u(S(0.1) * mg, static_cast<S>(0.7 * roll_span), 0, 0);
    const auto out = alloc.allocate(u);
    EXPECT_FALSE(out.status.has(StatusFlag::kRollPitchTorqueSaturated));
    EXPECT_TRUE(out.status.has(StatusFlag::kThrustSaturated));
    EXPECT_NEAR(static_cast<double>(out.achieved.u(1)), static_cast<double>(u(1)),
                tol * ref.full_scale(1));
    EXPECT_GT(out.achieved.u(0), u(0));
  }
}

TYPED_TEST(RotorLayoutTest, SaturationPrioritiesByHand) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  const S mg = p.mass * p.gravity;
  {
    SCOPED_TRACE("plus");
    check_hand_cases(quadctl::plus_layout(p), mg, 1.0, 1.0);
  }
  {
    SCOPED_TRACE("X");
    check_hand_cases(quadctl::x_layout(p), mg, std::sqrt(2.0), std::sqrt(2.0));
  }
  {
    SCOPED_TRACE("hexarotor");
    check_hand_cases(quadctl::hexarotor_layout(p), mg, 2.0, std::sqrt(3.0));
  }
}

// ----- robustness ----------------------------------------------------------------------------

template <class S>
S nasty_value(std::mt19937& rng, double typical) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const S big = std::numeric_limits<S>::max();
  switch (rng() % 16) {
    case 0:
      return std::numeric_limits<S>::quiet_NaN();
    case 1:
      return std::numeric_limits<S>::infinity();
    case 2:
      return -std::numeric_limits<S>::infinity();
    case 3:
      return (rng() % 2 ? S(1) : S(-1)) * big;
    case 4:
      return static_cast<S>(unit(rng)) * big / S(8);
    case 5:
      return (rng() % 2 ? S(1) : S(-1)) * std::numeric_limits<S>::denorm_min();
    case 6:
      return static_cast<S>(unit(rng)) * std::numeric_limits<S>::min() / S(3);
    case 7:
      return rng() % 2 ? S(0) : -S(0);
    case 8:
      return static_cast<S>(unit(rng) * 1e6 * typical);
    default:
      return static_cast<S>(unit(rng) * 2.0 * typical);
  }
}

template <class S, int N>
void check_random_requests(const RotorLayout<S, N>& layout, S mg, unsigned seed) {
  const RotorAllocator<S, N> alloc(layout, mg);
  ASSERT_TRUE(alloc.validation().ok);
  const Reference<S, N> ref(layout);
  std::mt19937 rng(seed);
  int non_finite = 0;
  for (int k = 0; k < 10000; ++k) {
    Vector4<S> u;
    for (int a = 0; a < 4; ++a) u(a) = nasty_value<S>(rng, ref.range(a));
    SCOPED_TRACE(::testing::Message() << "request " << u.transpose());
    const RotorAllocation<S, N> out = alloc.allocate(u);
    expect_valid_allocation(alloc, out);
    const bool finite =
        std::isfinite(u(0)) && std::isfinite(u(1)) && std::isfinite(u(2)) && std::isfinite(u(3));
    ASSERT_EQ(out.status.has(StatusFlag::kNonFiniteCommand), !finite);
    ASSERT_EQ(out.status.is_error(), !finite);
    if (!finite) {
      ++non_finite;
      for (int i = 0; i < N; ++i) ASSERT_EQ(out.speed(i), alloc.hover_speed()(i));
      continue;
    }
    if (out.status.ok()) {  // no flag: the request itself was achieved
      for (int a = 0; a < 4; ++a)
        ASSERT_NEAR(static_cast<double>(out.achieved.u(a)), static_cast<double>(u(a)),
                    64.0 * static_cast<double>(eps<S>()) * ref.full_scale(a))
            << "u" << a + 1;
    }
  }
  EXPECT_GT(non_finite, 1000);
}

TYPED_TEST(RotorLayoutTest, RandomRequestsIncludingNonFiniteStayWithinLimits) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  const S mg = p.mass * p.gravity;
  check_random_requests(quadctl::plus_layout(p), mg, 41u);
  check_random_requests(quadctl::x_layout(p), mg, 42u);
  check_random_requests(quadctl::hexarotor_layout(p), mg, 43u);
  check_random_requests(asymmetric_layout(p), mg, 44u);
}

TYPED_TEST(RotorLayoutTest, NonFiniteRequestGivesHoverSpeeds) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  const S mg = p.mass * p.gravity;
  const RotorAllocator<S, 4> x(quadctl::x_layout(p), mg);
  const RotorAllocator<S, 6> hex(quadctl::hexarotor_layout(p), mg);
  const S hover4 = std::sqrt(mg / (S(4) * p.thrust_factor));
  const S hover6 = std::sqrt(mg / (S(6) * p.thrust_factor));
  for (int a = 0; a < 4; ++a) {
    for (const S bad : {std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::infinity(),
                        -std::numeric_limits<S>::infinity()}) {
      Vector4<S> u(mg, 0, 0, 0);
      u(a) = bad;
      const auto o4 = x.allocate(u);
      const auto o6 = hex.allocate(u);
      EXPECT_TRUE(o4.status.has(StatusFlag::kNonFiniteCommand));
      EXPECT_TRUE(o6.status.has(StatusFlag::kNonFiniteCommand));
      for (int i = 0; i < 4; ++i) EXPECT_NEAR(o4.speed(i), hover4, S(8) * eps<S>() * hover4);
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(o6.speed(i), hover6, S(8) * eps<S>() * hover6);
      EXPECT_NEAR(o6.achieved.u(0), mg, S(32) * eps<S>() * mg);
    }
  }
}

// ----- validation ----------------------------------------------------------------------------

TYPED_TEST(RotorLayoutTest, InvalidLayoutsAreRejected) {
  using S = TypeParam;
  const QuadrotorParameters<S> p;
  const S mg = p.mass * p.gravity;
  auto expect_invalid = [&](const RotorLayout<S, 4>& layout, S hover, const char* what) {
    const RotorAllocator<S, 4> alloc(layout, hover);
    EXPECT_FALSE(alloc.validation().ok) << what;
    const auto out = alloc.allocate(Vector4<S>(mg, 0, 0, 0));
    EXPECT_TRUE(out.status.has(StatusFlag::kInvalidConfiguration)) << what;
    EXPECT_TRUE(out.status.is_error()) << what;
    for (int i = 0; i < 4; ++i) EXPECT_EQ(out.speed(i), S(0)) << what;
    EXPECT_TRUE(quadctl::all_finite(out.achieved.u)) << what;
  };
  const auto good = quadctl::x_layout(p);
  ASSERT_TRUE((RotorAllocator<S, 4>(good, mg).validation().ok));
  auto bad = good;
  bad.rotor[1].spin = S(0);
  EXPECT_FALSE(quadctl::validate(bad).ok);
  expect_invalid(bad, mg, "spin 0");
  bad = good;
  bad.rotor[2].thrust_factor = std::numeric_limits<S>::quiet_NaN();
  expect_invalid(bad, mg, "NaN thrust factor");
  bad = good;
  bad.rotor[0].drag_factor = S(0);
  expect_invalid(bad, mg, "zero drag factor");
  bad = good;
  bad.rotor[3].min_speed = bad.rotor[3].max_speed;
  expect_invalid(bad, mg, "min = max");
  bad = good;
  bad.rotor[0].x = std::numeric_limits<S>::infinity();
  expect_invalid(bad, mg, "infinite position");
  bad = good;
  for (auto& r : bad.rotor) r.y = S(0);  // all on the x axis: no roll torque
  EXPECT_TRUE(quadctl::validate(bad).ok);
  expect_invalid(bad, mg, "no roll authority");
  bad = good;
  for (auto& r : bad.rotor) r.spin = S(1);  // all the same way: yaw only from drag imbalance
  expect_invalid(bad, mg, "no yaw authority");
  bad = good;
  bad.rotor[0].x = S(2);  // centre of mass far outside the rotors: cannot hold zero pitch
  bad.rotor[2].x = S(2);
  bad.rotor[1].x = S(1.5);
  bad.rotor[3].x = S(1.5);
  expect_invalid(bad, mg, "zero pitch torque unreachable");
  expect_invalid(good, S(5) * p.max_thrust(), "hover thrust above the maximum");
  expect_invalid(good, std::numeric_limits<S>::quiet_NaN(), "NaN hover thrust");
  expect_invalid(good, S(-1), "negative hover thrust");
}

}  // namespace
