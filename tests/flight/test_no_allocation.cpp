/// @file
/// Flight-code readiness: no heap allocation in any per-step path.
///
/// This binary replaces every global operator new / delete with counting versions and is
/// compiled with EIGEN_RUNTIME_NO_MALLOC, so that Eigen::internal::set_is_malloc_allowed(false)
/// turns any Eigen heap allocation into a recorded assertion failure (eigen_assert is routed
/// to a recorder below, active in every build type, NDEBUG or not). Inside an
/// AllocationProbe scope the test runs controller steps (both controllers, float and double,
/// every ReferenceDerivatives and TorqueMapping option, guard and error paths), rotor-map
/// calls both ways, RK4 steps of both models, trajectory samples and closed-loop periods
/// (simulate with an observer), and asserts that nothing was allocated. Sanity tests check
/// that the probe does see a deliberate allocation, so that this test can fail.

#include <atomic>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <new>

// ---------------------------------------------------------------------------------------
// Eigen assertion recorder (before any Eigen header). Only counts and remembers the first
// message: no allocation, no I/O.
namespace flight_probe {
inline std::atomic<long> g_eigen_assert_failures{0};
inline const char* g_first_eigen_assert = nullptr;
inline void eigen_assert_failed(const char* what) noexcept {
  if (g_eigen_assert_failures.fetch_add(1) == 0) g_first_eigen_assert = what;
}
}  // namespace flight_probe

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "tests/flight must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif
#define eigen_assert(x)                        \
  do {                                         \
    if (!static_cast<bool>(x)) {               \
      ::flight_probe::eigen_assert_failed(#x); \
    }                                          \
  } while (false)

#include <gtest/gtest.h>

#include <quadctl/quadctl.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

// ---------------------------------------------------------------------------------------
// Counting global operator new / delete, every replaceable variant.
namespace flight_probe {

inline std::atomic<bool> g_counting{false};
inline std::atomic<long> g_allocations{0};
inline std::atomic<long> g_deallocations{0};

inline void* allocate(std::size_t size, std::size_t alignment, bool nothrow) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  const std::size_t n = size == 0 ? 1 : size;
  void* p = nullptr;
  if (alignment <= alignof(std::max_align_t)) {
    p = std::malloc(n);
  } else {
    // aligned_alloc needs a size that is a multiple of the alignment.
    p = std::aligned_alloc(alignment, (n + alignment - 1) / alignment * alignment);
  }
  if (p == nullptr && !nothrow) throw std::bad_alloc();
  return p;
}

inline void deallocate(void* p) noexcept {
  if (p == nullptr) return;
  if (g_counting.load(std::memory_order_relaxed)) g_deallocations.fetch_add(1);
  std::free(p);
}

}  // namespace flight_probe

namespace fp = flight_probe;
constexpr std::size_t kDefaultAlign = alignof(std::max_align_t);

void* operator new(std::size_t n) { return fp::allocate(n, kDefaultAlign, false); }
void* operator new[](std::size_t n) { return fp::allocate(n, kDefaultAlign, false); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return fp::allocate(n, kDefaultAlign, true);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return fp::allocate(n, kDefaultAlign, true);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return fp::allocate(n, static_cast<std::size_t>(a), false);
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return fp::allocate(n, static_cast<std::size_t>(a), false);
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return fp::allocate(n, static_cast<std::size_t>(a), true);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return fp::allocate(n, static_cast<std::size_t>(a), true);
}
void operator delete(void* p) noexcept { fp::deallocate(p); }
void operator delete[](void* p) noexcept { fp::deallocate(p); }
void operator delete(void* p, std::size_t) noexcept { fp::deallocate(p); }
void operator delete[](void* p, std::size_t) noexcept { fp::deallocate(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { fp::deallocate(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { fp::deallocate(p); }
void operator delete(void* p, std::align_val_t) noexcept { fp::deallocate(p); }
void operator delete[](void* p, std::align_val_t) noexcept { fp::deallocate(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { fp::deallocate(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { fp::deallocate(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  fp::deallocate(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  fp::deallocate(p);
}

namespace {

using namespace quadctl;

/// Counts operator new calls and Eigen heap allocations between construction and stop().
class AllocationProbe {
 public:
  AllocationProbe() noexcept {
    fp::g_allocations = 0;
    fp::g_deallocations = 0;
    fp::g_eigen_assert_failures = 0;
    fp::g_first_eigen_assert = nullptr;
    Eigen::internal::set_is_malloc_allowed(false);
    fp::g_counting = true;
  }
  AllocationProbe(const AllocationProbe&) = delete;
  AllocationProbe& operator=(const AllocationProbe&) = delete;
  ~AllocationProbe() { stop(); }

  void stop() noexcept {
    if (!stopped_) {
      fp::g_counting = false;
      Eigen::internal::set_is_malloc_allowed(true);
      allocations_ = fp::g_allocations.load();
      deallocations_ = fp::g_deallocations.load();
      eigen_failures_ = fp::g_eigen_assert_failures.load();
      stopped_ = true;
    }
  }
  long allocations() const noexcept { return allocations_; }
  long deallocations() const noexcept { return deallocations_; }
  long eigen_failures() const noexcept { return eigen_failures_; }
  const char* first_eigen_failure() const noexcept {
    return fp::g_first_eigen_assert != nullptr ? fp::g_first_eigen_assert : "";
  }

 private:
  bool stopped_ = false;
  long allocations_ = 0;
  long deallocations_ = 0;
  long eigen_failures_ = 0;
};

#define EXPECT_NO_HEAP(probe)                                                             \
  do {                                                                                    \
    (probe).stop();                                                                       \
    EXPECT_EQ((probe).allocations(), 0) << "operator new was called";                     \
    EXPECT_EQ((probe).deallocations(), 0) << "operator delete was called";                \
    EXPECT_EQ((probe).eigen_failures(), 0) << "Eigen: " << (probe).first_eigen_failure(); \
  } while (false)

// Keeps results observable so that nothing is optimised away.
template <class T>
void keep(const T& value) {
  const volatile unsigned char* p = reinterpret_cast<const volatile unsigned char*>(&value);
  static volatile unsigned char sink;
  sink = static_cast<unsigned char>(sink ^ p[0]);
}

// ---------------------------------------------------------------------------------------
// The probe itself: it must see a deliberate allocation, or the tests below prove nothing.

void* volatile g_escape = nullptr;

TEST(FlightNoHeapProbe, CountsEveryOperatorNewVariant) {
  AllocationProbe probe;
  int* single = new int(7);
  g_escape = single;
  int* array = new int[3];
  g_escape = array;
  void* raw = ::operator new(16);
  void* nothrow = ::operator new(16, std::nothrow);
  void* aligned = ::operator new (64, std::align_val_t{64});
  void* aligned_array = ::operator new[](64, std::align_val_t{64});
  delete single;
  delete[] array;
  ::operator delete(raw);
  ::operator delete(nothrow, std::nothrow);
  ::operator delete (aligned, std::align_val_t{64});
  ::operator delete[](aligned_array, std::align_val_t{64});
  probe.stop();
  EXPECT_EQ(probe.allocations(), 6);
  EXPECT_EQ(probe.deallocations(), 6);
}

TEST(FlightNoHeapProbe, CountsStandardContainers) {
  AllocationProbe probe;
  std::vector<double> v;
  v.push_back(1.0);
  keep(v.front());
  v.clear();
  v.shrink_to_fit();
  probe.stop();
  EXPECT_GE(probe.allocations(), 1);
}

TEST(FlightNoHeapProbe, CatchesEigenDynamicAllocation) {
  AllocationProbe probe;
  Eigen::VectorXd dynamic(32);  // Eigen's aligned_malloc: reported by EIGEN_RUNTIME_NO_MALLOC
  dynamic.setOnes();
  keep(dynamic.sum());
  probe.stop();
  EXPECT_GE(probe.eigen_failures(), 1);
}

TEST(FlightNoHeapProbe, FixedSizeEigenDoesNotAllocate) {
  AllocationProbe probe;
  Eigen::Matrix<double, 12, 12> m = Eigen::Matrix<double, 12, 12>::Identity();
  const Eigen::Matrix<double, 12, 1> v = m * Eigen::Matrix<double, 12, 1>::Ones();
  keep(v.sum());
  EXPECT_NO_HEAP(probe);
}

// ---------------------------------------------------------------------------------------
// States and references covering the nominal path, every guard and every error path.

template <class Scalar>
std::array<EulerState<Scalar>, 8> states() {
  std::array<EulerState<Scalar>, 8> xs{};
  xs[0].position = Vector3<Scalar>(Scalar(0), Scalar(1), Scalar(0));  // circle start, at rest
  xs[1].position = Vector3<Scalar>(Scalar(0.1), Scalar(0.9), Scalar(0.05));
  xs[1].velocity = Vector3<Scalar>(Scalar(0.3), Scalar(-0.1), Scalar(0.1));
  xs[1].euler = Vector3<Scalar>(Scalar(0.05), Scalar(-0.04), Scalar(0.3));
  xs[1].euler_rate = Vector3<Scalar>(Scalar(0.2), Scalar(-0.1), Scalar(0.05));
  xs[2].position = Vector3<Scalar>(Scalar(40), Scalar(-30), Scalar(20));  // tilt limit, floor
  xs[2].velocity = Vector3<Scalar>(Scalar(10), Scalar(-8), Scalar(5));
  xs[3].euler = Vector3<Scalar>(Scalar(1.4), Scalar(1.3), Scalar(3));    // cos guard
  xs[3].euler_rate = Vector3<Scalar>(Scalar(8), Scalar(-9), Scalar(4));  // rotor saturation
  xs[4].euler = Vector3<Scalar>(Scalar(1.7), Scalar(0), Scalar(0));      // out of domain
  xs[5].position.x() = std::numeric_limits<Scalar>::quiet_NaN();         // non-finite state
  xs[6].velocity.y() = std::numeric_limits<Scalar>::max();  // overflow: non-finite command
  xs[7].euler_rate.z() = std::numeric_limits<Scalar>::infinity();
  return xs;
}

template <class Scalar>
TrajectorySample<Scalar> circle_sample(Scalar t) {
  return AscendingCircle<Scalar>::from_degrees(Scalar(2160), Scalar(20), Scalar(1), Scalar(0.1),
                                               Scalar(0.2))
      .sample(t);
}

template <class Scalar>
ControllerConfig<Scalar> config_for(ReferenceDerivatives d, TorqueMapping m) {
  ControllerConfig<Scalar> c;
  c.derivatives = d;
  c.torque_mapping = m;
  return c;
}

constexpr ReferenceDerivatives kAllDerivatives[] = {ReferenceDerivatives::kAnalytic,
                                                    ReferenceDerivatives::kCommandFilter,
                                                    ReferenceDerivatives::kNone};
constexpr TorqueMapping kAllMappings[] = {TorqueMapping::kPaperModel, TorqueMapping::kRigidBody};

/// Steps `controller` over every state × several reference samples (plus a non-finite
/// reference) inside a probe; returns the union of the statuses.
template <class Controller, class Scalar>
std::uint32_t step_everything(Controller& controller, AllocationProbe& probe) {
  const std::array<EulerState<Scalar>, 8> xs = states<Scalar>();
  ControlOutput<Scalar> out;
  std::uint32_t seen = 0;
  for (int k = 0; k < 40; ++k) {
    TrajectorySample<Scalar> ref = circle_sample<Scalar>(Scalar(0.01) * static_cast<Scalar>(k));
    if (k == 39) ref.snap.x() = std::numeric_limits<Scalar>::quiet_NaN();
    for (const EulerState<Scalar>& x : xs) {
      seen |= controller.step(x, ref, out).bits();
      keep(out.rotor_speed(0));
    }
  }
  controller.reset();
  (void)probe;
  return seen;
}

template <class Scalar>
class FlightNoHeap : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FlightNoHeap, Scalars);

TYPED_TEST(FlightNoHeap, ControllerStepsEveryOptionAndPath) {
  using Scalar = TypeParam;
  std::uint32_t seen = 0;
  for (ReferenceDerivatives d : kAllDerivatives) {
    for (TorqueMapping m : kAllMappings) {
      const QuadrotorParameters<Scalar> params;
      const ControllerConfig<Scalar> config = config_for<Scalar>(d, m);
      // Construction is not a per-step path, but it must not allocate either.
      AllocationProbe probe;
      StateTransformationController<Scalar> st(params, config);
      SmallAnglePdController<Scalar> saa(params, config);
      seen |= step_everything<StateTransformationController<Scalar>, Scalar>(st, probe);
      seen |= step_everything<SmallAnglePdController<Scalar>, Scalar>(saa, probe);
      EXPECT_NO_HEAP(probe);
    }
  }
  // The paths above really were exercised: every guard and every run-time error.
  for (StatusFlag f : kAllStatusFlags) {
    if (f == StatusFlag::kInvalidConfiguration) continue;
    EXPECT_NE(seen & static_cast<std::uint32_t>(f), 0u) << to_string(f);
  }
}

TYPED_TEST(FlightNoHeap, InvalidConfigurationStep) {
  using Scalar = TypeParam;
  QuadrotorParameters<Scalar> params;
  params.mass = Scalar(-1);
  ControllerConfig<Scalar> config;
  config.gains.k7 = std::numeric_limits<Scalar>::quiet_NaN();
  AllocationProbe probe;
  StateTransformationController<Scalar> bad_params(params, ControllerConfig<Scalar>{});
  SmallAnglePdController<Scalar> bad_config(QuadrotorParameters<Scalar>{}, config);
  ControlOutput<Scalar> out;
  const TrajectorySample<Scalar> ref = circle_sample<Scalar>(Scalar(0));
  const Status a = bad_params.step(EulerState<Scalar>{}, ref, out);
  const Status b = bad_config.step(EulerState<Scalar>{}, ref, out);
  const Validation va = bad_params.validation();
  const Validation vb = bad_config.validation();
  EXPECT_NO_HEAP(probe);
  EXPECT_TRUE(a.has(StatusFlag::kInvalidConfiguration));
  EXPECT_TRUE(b.has(StatusFlag::kInvalidConfiguration));
  EXPECT_FALSE(va.ok);
  EXPECT_FALSE(vb.ok);
}

TYPED_TEST(FlightNoHeap, RotorMapBothWays) {
  using Scalar = TypeParam;
  const QuadrotorParameters<Scalar> params;
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  const Vector4<Scalar> requests[] = {
      Vector4<Scalar>(Scalar(9.806), Scalar(0), Scalar(0), Scalar(0)),
      Vector4<Scalar>(Scalar(12), Scalar(0.3), Scalar(-0.2), Scalar(0.01)),
      Vector4<Scalar>(Scalar(100), Scalar(5), Scalar(5), Scalar(1)),  // every saturation
      Vector4<Scalar>(Scalar(0), Scalar(0), Scalar(0), Scalar(0)),
      Vector4<Scalar>(nan, Scalar(0), Scalar(0), Scalar(0)),
      Vector4<Scalar>(Scalar(1), std::numeric_limits<Scalar>::max(), Scalar(0), Scalar(0)),
  };
  AllocationProbe probe;
  std::uint32_t seen = 0;
  for (const Vector4<Scalar>& u : requests) {
    const RotorCommand<Scalar> cmd = input_to_rotor_speeds(params, u);
    seen |= cmd.status.bits();
    const PlantInput<Scalar> back = rotor_speeds_to_input(params, cmd.speed);
    keep(back.u(0));
    keep(back.omega_r);
  }
  EXPECT_NO_HEAP(probe);
  EXPECT_NE(seen & static_cast<std::uint32_t>(StatusFlag::kYawTorqueSaturated), 0u);
  EXPECT_NE(seen & static_cast<std::uint32_t>(StatusFlag::kNonFiniteCommand), 0u);
}

TYPED_TEST(FlightNoHeap, Rk4StepsOfBothModels) {
  using Scalar = TypeParam;
  const QuadrotorParameters<Scalar> params;
  const PaperModel<Scalar> paper(params);
  const RigidBodyModel<Scalar> rigid(params);
  PlantInput<Scalar> input;
  input.u = Vector4<Scalar>(Scalar(10), Scalar(0.01), Scalar(-0.02), Scalar(0.001));
  input.omega_r = Scalar(3);
  const std::array<EulerState<Scalar>, 8> xs = states<Scalar>();
  AllocationProbe probe;
  for (const EulerState<Scalar>& x0 : xs) {
    const auto fp_paper = [&paper, &input](Scalar /*t*/, const EulerState<Scalar>& s) noexcept {
      return paper.derivative(s, input);
    };
    const auto fp_rigid = [&rigid, &input](Scalar /*t*/, const RigidBodyState<Scalar>& s) noexcept {
      return rigid.derivative(s, input);
    };
    const EulerState<Scalar> a = rk4_step(fp_paper, Scalar(0), x0, Scalar(0.01));
    const EulerState<Scalar> b = rk4_integrate(fp_paper, Scalar(0), x0, Scalar(0.01), 4);
    const RigidBodyState<Scalar> r0 = RigidBodyModel<Scalar>::from_euler_state(x0);
    const RigidBodyState<Scalar> c = rk4_step(fp_rigid, Scalar(0), r0, Scalar(0.01));
    const RigidBodyState<Scalar> d = rk4_integrate(fp_rigid, Scalar(0), r0, Scalar(0.01), 4);
    const EulerState<Scalar> back = RigidBodyModel<Scalar>::to_euler_state(d);
    keep(a.position(0));
    keep(b.position(0));
    keep(c.position(0));
    keep(back.position(0));
    keep(PaperModel<Scalar>::in_domain(a) && RigidBodyModel<Scalar>::in_domain(c));
  }
  EXPECT_NO_HEAP(probe);
}

TYPED_TEST(FlightNoHeap, TrajectorySamples) {
  using Scalar = TypeParam;
  const AscendingCircle<Scalar> circle = AscendingCircle<Scalar>::from_degrees(
      Scalar(720), Scalar(20), Scalar(1), Scalar(0.1), Scalar(0));
  const Hover<Scalar> hover;
  const Lissajous<Scalar> lissajous;
  AllocationProbe probe;
  for (int k = 0; k < 100; ++k) {
    const Scalar t = Scalar(0.01) * static_cast<Scalar>(k);
    keep(circle.sample(t).snap(0));
    keep(hover.sample(t).position(0));
    keep(lissajous.sample(t).snap(1));
  }
  EXPECT_NO_HEAP(probe);
}

/// Observer that records into fixed storage only.
template <class Scalar>
struct FixedObserver {
  TrackingMetrics<Scalar>* metrics;
  long* calls;
  template <class Sample>
  bool operator()(const Sample& s) const noexcept {
    metrics->add(s);
    ++*calls;
    return true;
  }
};

template <class Scalar, class Model, class Controller>
void closed_loop_without_heap(const ControllerConfig<Scalar>& config) {
  const QuadrotorParameters<Scalar> params;
  const Model plant(params);
  Controller controller(params, config);
  const AscendingCircle<Scalar> circle = AscendingCircle<Scalar>::from_degrees(
      Scalar(2160), Scalar(20), Scalar(1), Scalar(0.1), Scalar(0));
  EulerState<Scalar> start;
  start.position = Vector3<Scalar>(Scalar(0), Scalar(1), Scalar(0));
  typename Model::State state = Model::from_euler_state(start);
  SimulationConfig<Scalar> sim;
  sim.duration = Scalar(1);
  sim.substeps = 2;
  TrackingMetrics<Scalar> metrics(sim.duration);
  long calls = 0;
  AllocationProbe probe;
  const SimulationResult<Scalar> result =
      simulate(plant, controller, circle, state, sim, FixedObserver<Scalar>{&metrics, &calls});
  const TrackingSummary<Scalar> summary = metrics.summary();
  EXPECT_NO_HEAP(probe);
  EXPECT_EQ(result.status, SimulationStatus::kCompleted);
  EXPECT_EQ(calls, 100);
  EXPECT_TRUE(std::isfinite(summary.rms_error_m));
}

TYPED_TEST(FlightNoHeap, ClosedLoopPeriodsWithObserver) {
  using Scalar = TypeParam;
  for (ReferenceDerivatives d : kAllDerivatives) {
    for (TorqueMapping m : kAllMappings) {
      const ControllerConfig<Scalar> c = config_for<Scalar>(d, m);
      closed_loop_without_heap<Scalar, PaperModel<Scalar>, StateTransformationController<Scalar>>(
          c);
      closed_loop_without_heap<Scalar, PaperModel<Scalar>, SmallAnglePdController<Scalar>>(c);
      closed_loop_without_heap<Scalar, RigidBodyModel<Scalar>,
                               StateTransformationController<Scalar>>(c);
      closed_loop_without_heap<Scalar, RigidBodyModel<Scalar>, SmallAnglePdController<Scalar>>(c);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
