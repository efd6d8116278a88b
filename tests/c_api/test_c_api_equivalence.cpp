/// @file
/// The C API against the C++ library it wraps (GoogleTest, label c_api):
/// - the C defaults (quadctl_params_default, quadctl_config_default, quadctl_config_flight) equal
///   the C++ defaults field by field, for every kind (the fields are listed here independently
///   of src/quadctl_c.cpp);
/// - quadctl_step() equals the C++ controller's VehicleState step bit for bit (every output
///   field and the status) over sequences of random states and references, for every kind and
///   several configurations (the controllers' internal state evolves identically), in both rotor
///   layouts: QUADCTL_LAYOUT_PLUS against StateTransformationController<float> etc.,
///   QUADCTL_LAYOUT_X against StateTransformationController<float, LayoutRotorMixer<float>>
///   etc. built with x_layout(params);
/// - quadctl_set_measured_rotor_speed() returns the C++ set_measured_rotor_speed()'s status for
///   random, NaN and negative speeds, and the steps after it stay bit for bit equal;
/// - the X layout flies quadctl::RigidBodyModel<double> whose input is x_layout's
///   rotor_speeds_to_input (a hover from an offset, ESC speeds fed back);
/// - unknown layouts, and a layout the vehicle cannot fly, fail with field "layout";
/// - the NED/FRD conversions equal quadctl::from_ned_frd and friends;
/// - init, step and reset do not allocate (counting global operator new);
/// - validation messages arrive complete (the longest field name fits its buffer).
#include <quadctl/c/quadctl_c.h>

#include <quadctl/control/cascade_controller.hpp>
#include <quadctl/control/geometric_controller.hpp>
#include <quadctl/geometry/frames.hpp>
#include <quadctl/integration/rk4.hpp>
#include <quadctl/model/rigid_body_model.hpp>
#include <quadctl/paper/small_angle_law.hpp>
#include <quadctl/vehicle/rotor_layout.hpp>
#include <quadctl/vehicle/rotor_mixer.hpp>

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <random>
#include <string>
#include <vector>

// ---------------------------------------------------------------------------------------
// Counting global operator new (only while a probe is active).
namespace probe {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void* allocate(std::size_t size, bool nothrow) {
  if (g_counting.load()) g_allocations.fetch_add(1);
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p == nullptr && !nothrow) throw std::bad_alloc();
  return p;
}
void deallocate(void* p) noexcept { std::free(p); }
}  // namespace probe

void* operator new(std::size_t n) { return probe::allocate(n, false); }
void* operator new[](std::size_t n) { return probe::allocate(n, false); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return probe::allocate(n, true);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return probe::allocate(n, true);
}
void operator delete(void* p) noexcept { probe::deallocate(p); }
void operator delete[](void* p) noexcept { probe::deallocate(p); }
void operator delete(void* p, std::size_t) noexcept { probe::deallocate(p); }
void operator delete[](void* p, std::size_t) noexcept { probe::deallocate(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { probe::deallocate(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { probe::deallocate(p); }

namespace {

using namespace quadctl;

// ---------------------------------------------------------------------------------------
// Defaults.

void expect_params_equal(const quadctl_params& c, const QuadrotorParameters<float>& p) {
  EXPECT_EQ(c.mass, p.mass);
  EXPECT_EQ(c.gravity, p.gravity);
  EXPECT_EQ(c.inertia_xx, p.inertia_xx);
  EXPECT_EQ(c.inertia_yy, p.inertia_yy);
  EXPECT_EQ(c.inertia_zz, p.inertia_zz);
  EXPECT_EQ(c.rotor_inertia, p.rotor_inertia);
  EXPECT_EQ(c.arm_length, p.arm_length);
  EXPECT_EQ(c.thrust_factor, p.thrust_factor);
  EXPECT_EQ(c.drag_factor, p.drag_factor);
  EXPECT_EQ(c.min_rotor_speed, p.min_rotor_speed);
  EXPECT_EQ(c.max_rotor_speed, p.max_rotor_speed);
}

void expect_limits_equal(const quadctl_limits& c, const ControllerLimits<float>& l) {
  EXPECT_EQ(c.max_reference_tilt, l.max_reference_tilt);
  EXPECT_EQ(c.min_collective_acceleration, l.min_collective_acceleration);
  EXPECT_EQ(c.min_tilt_cosine, l.min_tilt_cosine);
}

void expect_cascade_equal(const quadctl_config& c, const ControllerConfig<float>& d) {
  EXPECT_EQ(c.gains.k1, d.gains.k1);
  EXPECT_EQ(c.gains.k2, d.gains.k2);
  EXPECT_EQ(c.gains.k3, d.gains.k3);
  EXPECT_EQ(c.gains.k4, d.gains.k4);
  EXPECT_EQ(c.gains.k7, d.gains.k7);
  EXPECT_EQ(c.gains.k8, d.gains.k8);
  EXPECT_EQ(c.gains.k9, d.gains.k9);
  EXPECT_EQ(c.gains.k10, d.gains.k10);
  EXPECT_EQ(c.gains.k11, d.gains.k11);
  EXPECT_EQ(c.gains.k12, d.gains.k12);
  EXPECT_EQ(c.pd.kp, d.pd.kp);
  EXPECT_EQ(c.pd.kd, d.pd.kd);
  EXPECT_EQ(c.derivatives, static_cast<std::int32_t>(d.derivatives));
  EXPECT_EQ(c.torque_mapping, static_cast<std::int32_t>(d.torque_mapping));
  EXPECT_EQ(c.filter_natural_frequency, d.filter_natural_frequency);
  const EstimationConfig<float>& e = d.estimation;
  EXPECT_EQ(c.estimation.force, static_cast<std::int32_t>(e.force));
  EXPECT_EQ(c.estimation.integral_gain, e.integral_gain);
  EXPECT_EQ(c.estimation.force_observer_bandwidth, e.force_observer_bandwidth);
  EXPECT_EQ(c.estimation.thrust_scale != 0, e.thrust_scale);
  EXPECT_EQ(c.estimation.max_acceleration_estimate, e.max_acceleration_estimate);
  EXPECT_EQ(c.estimation.max_thrust_scale_error, e.max_thrust_scale_error);
  EXPECT_EQ(c.estimation.torque, static_cast<std::int32_t>(e.torque));
  EXPECT_EQ(c.estimation.torque_observer_bandwidth, e.torque_observer_bandwidth);
  EXPECT_EQ(c.estimation.inertia_adaptation_rate, e.inertia_adaptation_rate);
  EXPECT_EQ(c.estimation.inertia_excitation, e.inertia_excitation);
  EXPECT_EQ(c.estimation.max_inertia_scale_error, e.max_inertia_scale_error);
  EXPECT_EQ(c.estimation.max_angular_acceleration_estimate, e.max_angular_acceleration_estimate);
}

void expect_geometric_gains_equal(const quadctl_config& c, const GeometricGains<float>& g) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(c.geometric_gains.position_kp[i], g.position_kp(i));
    EXPECT_EQ(c.geometric_gains.position_kd[i], g.position_kd(i));
    EXPECT_EQ(c.geometric_gains.attitude_kr[i], g.attitude_kr(i));
    EXPECT_EQ(c.geometric_gains.attitude_kw[i], g.attitude_kw(i));
  }
}

TEST(CApiDefaults, ParametersEqualTheCppDefaults) {
  quadctl_params c;
  std::memset(&c, 0xff, sizeof c);
  quadctl_params_default(&c);
  expect_params_equal(c, QuadrotorParameters<float>{});
}

TEST(CApiDefaults, EveryKindEqualsTheCppDefaults) {
  const ControllerConfig<float> cascade;
  const GeometricConfig<float> geometric;
  for (std::int32_t kind = 0; kind < QUADCTL_KIND_COUNT; ++kind) {
    SCOPED_TRACE(kind);
    quadctl_config c;
    std::memset(&c, 0xff, sizeof c);
    ASSERT_EQ(quadctl_config_default(kind, &c), QUADCTL_OK);
    EXPECT_EQ(c.kind, kind);
    EXPECT_EQ(c.layout, QUADCTL_LAYOUT_PLUS);
    expect_cascade_equal(c, cascade);
    expect_geometric_gains_equal(c, geometric.gains);
    if (kind == QUADCTL_KIND_GEOMETRIC) {
      expect_limits_equal(c.limits, geometric.limits);
      EXPECT_EQ(c.control_period, geometric.control_period);
    } else {
      expect_limits_equal(c.limits, cascade.limits);
      EXPECT_EQ(c.control_period, cascade.control_period);
    }
  }
}

TEST(CApiDefaults, FlightPresetEqualsForFlight) {
  const ControllerConfig<float> flight = ControllerConfig<float>::for_flight();
  for (std::int32_t kind = 0; kind < QUADCTL_KIND_COUNT; ++kind) {
    SCOPED_TRACE(kind);
    quadctl_config c;
    std::memset(&c, 0xff, sizeof c);
    ASSERT_EQ(quadctl_config_flight(kind, &c), QUADCTL_OK);
    EXPECT_EQ(c.layout, QUADCTL_LAYOUT_PLUS);
    if (kind == QUADCTL_KIND_GEOMETRIC) {
      quadctl_config d;
      ASSERT_EQ(quadctl_config_default(kind, &d), QUADCTL_OK);
      EXPECT_EQ(std::memcmp(&c, &d, sizeof c), 0) << "geometric: no preset, the defaults";
    } else {
      expect_cascade_equal(c, flight);
      expect_limits_equal(c.limits, flight.limits);
      EXPECT_EQ(c.control_period, flight.control_period);
    }
  }
}

// ---------------------------------------------------------------------------------------
// Bit-for-bit step.

/// Every float of a C output, in ControlOutput's member order.
std::vector<float> floats_of(const quadctl_output& o) {
  std::vector<float> v;
  const auto add = [&](const float* p, int n) { v.insert(v.end(), p, p + n); };
  add(o.achieved_input, 4);
  add(o.requested_input, 4);
  add(o.rotor_speed, 4);
  add(&o.omega_r, 1);
  add(o.reference_euler, 3);
  add(o.reference_euler_rate, 3);
  add(o.reference_euler_accel, 3);
  add(&o.errors.altitude, 1);
  add(&o.errors.altitude_rate, 1);
  add(o.errors.position, 2);
  add(o.errors.velocity, 2);
  add(o.errors.attitude, 3);
  add(o.errors.attitude_rate, 3);
  add(o.commanded_accel, 3);
  add(&o.collective_accel, 1);
  return v;
}

std::vector<float> floats_of(const ControlOutput<float>& o) {
  std::vector<float> v;
  const auto add = [&](const auto& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) v.push_back(m(i));
  };
  add(o.achieved_input);
  add(o.requested_input);
  add(o.rotor_speed);
  v.push_back(o.omega_r);
  add(o.reference_euler);
  add(o.reference_euler_rate);
  add(o.reference_euler_accel);
  v.push_back(o.errors.altitude);
  v.push_back(o.errors.altitude_rate);
  add(o.errors.position);
  add(o.errors.velocity);
  add(o.errors.attitude);
  add(o.errors.attitude_rate);
  add(o.commanded_accel);
  v.push_back(o.collective_accel);
  return v;
}

std::uint32_t bits_of(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

struct RandomInputs {
  std::mt19937 rng;
  explicit RandomInputs(unsigned seed) : rng(seed) {}

  float uniform(float a) { return std::uniform_real_distribution<float>(-a, a)(rng); }

  void state(quadctl_state& s) {
    for (int i = 0; i < 3; ++i) {
      s.position[i] = uniform(2.0f);
      s.velocity[i] = uniform(2.0f);
      s.body_rate[i] = uniform(3.0f);
    }
    // Mostly near level (the domain a controller flies in), sometimes any attitude.
    const bool any = std::uniform_int_distribution<int>(0, 4)(rng) == 0;
    s.attitude[0] = any ? uniform(1.0f) : 1.0f;
    for (int i = 1; i < 4; ++i) s.attitude[i] = uniform(any ? 1.0f : 0.3f);
    // Now and then a special value or a zero quaternion.
    const int special = std::uniform_int_distribution<int>(0, 99)(rng);
    if (special == 0) s.velocity[0] = std::numeric_limits<float>::quiet_NaN();
    if (special == 1) s.body_rate[2] = std::numeric_limits<float>::infinity();
    if (special == 2) std::memset(s.attitude, 0, sizeof s.attitude);
  }

  void reference(quadctl_reference& r) {
    for (int i = 0; i < 3; ++i) {
      r.position[i] = uniform(2.0f);
      r.velocity[i] = uniform(1.0f);
      r.acceleration[i] = uniform(3.0f);
      r.jerk[i] = uniform(5.0f);
      r.snap[i] = uniform(10.0f);
    }
    r.yaw = uniform(3.14f);
    r.yaw_rate = uniform(1.0f);
    r.yaw_acceleration = uniform(1.0f);
    if (std::uniform_int_distribution<int>(0, 99)(rng) == 0)
      r.jerk[1] = std::numeric_limits<float>::quiet_NaN();
  }
};

VehicleState<float> cpp_state(const quadctl_state& s) {
  VehicleState<float> x;
  x.position = Vector3<float>(s.position[0], s.position[1], s.position[2]);
  x.velocity = Vector3<float>(s.velocity[0], s.velocity[1], s.velocity[2]);
  x.attitude = Eigen::Quaternion<float>(s.attitude[0], s.attitude[1], s.attitude[2], s.attitude[3]);
  x.body_rate = Vector3<float>(s.body_rate[0], s.body_rate[1], s.body_rate[2]);
  return x;
}

TrajectorySample<float> cpp_reference(const quadctl_reference& r) {
  TrajectorySample<float> t;
  const auto v = [](const float* p) { return Vector3<float>(p[0], p[1], p[2]); };
  t.position = v(r.position);
  t.velocity = v(r.velocity);
  t.acceleration = v(r.acceleration);
  t.jerk = v(r.jerk);
  t.snap = v(r.snap);
  t.yaw = r.yaw;
  t.yaw_rate = r.yaw_rate;
  t.yaw_acceleration = r.yaw_acceleration;
  return t;
}

/// Steps the C controller and the C++ one side by side, `steps` times: bit-equal outputs. With
/// `measured`, before about one step in three both are given the same measured rotor speeds
/// (random within the speed limits; now and then a NaN, an Inf or a negative one): the same
/// status bits, and the steps stay equal.
template <class Controller>
void expect_bit_equal(Controller cpp, const quadctl_params& params, const quadctl_config& config,
                      unsigned seed, int steps, bool measured = false) {
  quadctl_controller c;
  quadctl_validation v;
  ASSERT_EQ(quadctl_init(&c, &params, &config, &v), QUADCTL_OK) << v.field << ": " << v.problem;
  ASSERT_TRUE(cpp.validation().ok);
  RandomInputs in(seed);
  quadctl_state s;
  quadctl_reference r;
  quadctl_output out;
  ControlOutput<float> cpp_out;
  // Random reference, state near it: a trajectory of nearby states keeps the guards and the
  // estimates busy without every step saturating.
  in.reference(r);
  int errors = 0;
  int measured_calls = 0;
  int measured_refused = 0;
  for (int k = 0; k < steps; ++k) {
    in.state(s);
    if (k % 50 == 0) in.reference(r);
    if (k == steps / 2) {
      quadctl_reset(&c);
      cpp.reset();
    }
    if (measured && std::uniform_int_distribution<int>(0, 2)(in.rng) == 0) {
      float speed[4];
      for (float& w : speed)
        w = std::uniform_real_distribution<float>(params.min_rotor_speed,
                                                  params.max_rotor_speed)(in.rng);
      const int special = std::uniform_int_distribution<int>(0, 19)(in.rng);
      if (special == 0) speed[1] = std::numeric_limits<float>::quiet_NaN();
      if (special == 1) speed[3] = -std::numeric_limits<float>::infinity();
      if (special == 2) speed[0] = -1.0f;
      if (special == 3) speed[2] = -0.0f;  // not negative: taken
      const std::uint32_t got = quadctl_set_measured_rotor_speed(&c, speed);
      const Status want =
          cpp.set_measured_rotor_speed(Vector4<float>(speed[0], speed[1], speed[2], speed[3]));
      ASSERT_EQ(got, want.bits()) << "measured speeds before step " << k;
      ++measured_calls;
      if (got != 0u) ++measured_refused;
    }
    const std::uint32_t status = quadctl_step(&c, &s, &r, &out);
    const Status cpp_status = cpp.step(cpp_state(s), cpp_reference(r), cpp_out);
    ASSERT_EQ(status, cpp_status.bits()) << "step " << k;
    ASSERT_EQ(out.status, cpp_out.status.bits()) << "step " << k;
    const std::vector<float> a = floats_of(out);
    const std::vector<float> b = floats_of(cpp_out);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(bits_of(a[i]), bits_of(b[i]))
          << "step " << k << ", output float " << i << ": " << a[i] << " vs " << b[i];
      ASSERT_TRUE(std::isfinite(a[i]));
    }
    if (QUADCTL_STATUS_IS_ERROR(status)) ++errors;
  }
  EXPECT_GT(errors, 0) << "the special values should have reached the error paths";
  EXPECT_LT(errors, steps / 5);
  if (measured) {
    EXPECT_GT(measured_calls, steps / 5);
    EXPECT_GT(measured_refused, 0) << "NaN, Inf and negative speeds should have been refused";
    EXPECT_LT(measured_refused, measured_calls / 4);
  }
}

using XMixer = LayoutRotorMixer<float>;

/// Runs expect_bit_equal for `kind` in `layout` against the C++ controller of that kind with
/// PlusRotorMixer (the "+" layout) or LayoutRotorMixer over x_layout(p) (the X layout).
void expect_kind_bit_equal(std::int32_t kind, std::int32_t layout,
                           const QuadrotorParameters<float>& p,
                           const ControllerConfig<float>& cascade,
                           const GeometricConfig<float>& geometric, const quadctl_params& params,
                           const quadctl_config& config, unsigned seed, int steps,
                           bool measured = false) {
  const bool x = layout == QUADCTL_LAYOUT_X;
  switch (kind) {
    case QUADCTL_KIND_STATE_TRANSFORMATION:
      if (x) {
        expect_bit_equal(StateTransformationController<float, XMixer>(p, cascade, x_layout(p)),
                         params, config, seed, steps, measured);
      } else {
        expect_bit_equal(StateTransformationController<float>(p, cascade), params, config, seed,
                         steps, measured);
      }
      break;
    case QUADCTL_KIND_SAA_PD:
      if (x) {
        expect_bit_equal(SmallAnglePdController<float, XMixer>(p, cascade, x_layout(p)), params,
                         config, seed, steps, measured);
      } else {
        expect_bit_equal(SmallAnglePdController<float>(p, cascade), params, config, seed, steps,
                         measured);
      }
      break;
    case QUADCTL_KIND_GEOMETRIC:
      if (x) {
        expect_bit_equal(GeometricController<float, XMixer>(p, geometric, x_layout(p)), params,
                         config, seed, steps, measured);
      } else {
        expect_bit_equal(GeometricController<float>(p, geometric), params, config, seed, steps,
                         measured);
      }
      break;
    default:
      if (x) {
        expect_bit_equal(StateTransformationSo3Controller<float, XMixer>(p, cascade, x_layout(p)),
                         params, config, seed, steps, measured);
      } else {
        expect_bit_equal(StateTransformationSo3Controller<float>(p, cascade), params, config, seed,
                         steps, measured);
      }
      break;
  }
}

struct Variant {
  const char* name;
  int32_t derivatives;
  int32_t torque_mapping;
  bool flight;
};

TEST(CApiStep, BitForBitWithTheCppControllers) {
  const Variant variants[] = {
      {"defaults", QUADCTL_DERIVATIVES_ANALYTIC, QUADCTL_TORQUE_MAPPING_PAPER_MODEL, false},
      {"flight preset", QUADCTL_DERIVATIVES_ANALYTIC, QUADCTL_TORQUE_MAPPING_RIGID_BODY, true},
      {"command filter", QUADCTL_DERIVATIVES_COMMAND_FILTER, QUADCTL_TORQUE_MAPPING_RIGID_BODY,
       false},
      {"flatness", QUADCTL_DERIVATIVES_FLATNESS, QUADCTL_TORQUE_MAPPING_PAPER_MODEL, true},
  };
  quadctl_params params;
  quadctl_params_default(&params);
  const QuadrotorParameters<float> p;
  unsigned seed = 1;
  for (const Variant& variant : variants) {
    for (std::int32_t kind = 0; kind < QUADCTL_KIND_COUNT; ++kind) {
      for (std::int32_t layout = 0; layout < QUADCTL_LAYOUT_COUNT; ++layout) {
        SCOPED_TRACE(std::string(variant.name) + ", kind " + std::to_string(kind) + ", layout " +
                     std::to_string(layout));
        quadctl_config config;
        ASSERT_EQ(variant.flight ? quadctl_config_flight(kind, &config)
                                 : quadctl_config_default(kind, &config),
                  QUADCTL_OK);
        config.layout = layout;
        config.derivatives = variant.derivatives;
        config.torque_mapping = variant.torque_mapping;
        config.control_period = 0.002f;
        config.limits.max_reference_tilt = 0.9f;  // not the default: the copy must carry it
        ControllerConfig<float> cascade =
            variant.flight ? ControllerConfig<float>::for_flight() : ControllerConfig<float>{};
        cascade.derivatives = static_cast<ReferenceDerivatives>(variant.derivatives);
        cascade.torque_mapping = static_cast<TorqueMapping>(variant.torque_mapping);
        cascade.control_period = 0.002f;
        cascade.limits.max_reference_tilt = 0.9f;
        GeometricConfig<float> geometric;
        geometric.control_period = 0.002f;
        geometric.limits.max_reference_tilt = 0.9f;
        ++seed;
        expect_kind_bit_equal(kind, layout, p, cascade, geometric, params, config, seed, 3000);
      }
    }
  }
}

TEST(CApiStep, MeasuredRotorSpeedsBitForBitWithTheCppControllers) {
  // A rotor inertia large enough for Omega_r to matter in the gyroscopic terms.
  quadctl_params params;
  quadctl_params_default(&params);
  params.rotor_inertia = 1e-4f;
  QuadrotorParameters<float> p;
  p.rotor_inertia = 1e-4f;
  unsigned seed = 500;
  for (const bool flight : {false, true}) {
    for (std::int32_t kind = 0; kind < QUADCTL_KIND_COUNT; ++kind) {
      for (std::int32_t layout = 0; layout < QUADCTL_LAYOUT_COUNT; ++layout) {
        SCOPED_TRACE(std::string(flight ? "flight preset" : "defaults") + ", kind " +
                     std::to_string(kind) + ", layout " + std::to_string(layout));
        quadctl_config config;
        ASSERT_EQ(
            flight ? quadctl_config_flight(kind, &config) : quadctl_config_default(kind, &config),
            QUADCTL_OK);
        config.layout = layout;
        const ControllerConfig<float> cascade =
            flight ? ControllerConfig<float>::for_flight() : ControllerConfig<float>{};
        expect_kind_bit_equal(kind, layout, p, cascade, GeometricConfig<float>{}, params, config,
                              ++seed, 2000, true);
      }
    }
  }
}

TEST(CApiStep, NonDefaultGainsReachTheController) {
  // Every configuration field changed at once; the C and C++ controllers still agree.
  quadctl_params params;
  quadctl_params_default(&params);
  params.mass = 1.3f;
  params.inertia_xx = 2.9e-3f;
  params.max_rotor_speed = 560.0f;
  quadctl_config config;
  ASSERT_EQ(quadctl_config_flight(QUADCTL_KIND_STATE_TRANSFORMATION, &config), QUADCTL_OK);
  config.gains.k1 = 2.5f;
  config.gains.k4 = 1.5f;
  config.gains.k8 = 10.0f;
  config.gains.k12 = 5.0f;
  config.limits.min_collective_acceleration = 1.5f;
  config.limits.min_tilt_cosine = 0.3f;
  config.estimation.integral_gain = 1.0f;
  config.estimation.max_acceleration_estimate = 2.0f;
  config.estimation.torque_observer_bandwidth = 15.0f;
  config.control_period = 0.004f;

  QuadrotorParameters<float> p;
  p.mass = 1.3f;
  p.inertia_xx = 2.9e-3f;
  p.max_rotor_speed = 560.0f;
  ControllerConfig<float> c = ControllerConfig<float>::for_flight();
  c.gains.k1 = 2.5f;
  c.gains.k4 = 1.5f;
  c.gains.k8 = 10.0f;
  c.gains.k12 = 5.0f;
  c.limits.min_collective_acceleration = 1.5f;
  c.limits.min_tilt_cosine = 0.3f;
  c.estimation.integral_gain = 1.0f;
  c.estimation.max_acceleration_estimate = 2.0f;
  c.estimation.torque_observer_bandwidth = 15.0f;
  c.control_period = 0.004f;
  expect_bit_equal(StateTransformationController<float>(p, c), params, config, 99, 2000);
  // The X layout's allocator is built from the changed parameters.
  config.layout = QUADCTL_LAYOUT_X;
  expect_bit_equal(StateTransformationController<float, XMixer>(p, c, x_layout(p)), params, config,
                   100, 2000, true);
}

// ---------------------------------------------------------------------------------------
// Frames.

TEST(CApiFrames, StateFromNedFrdEqualsTheCppConversion) {
  RandomInputs in(7);
  for (int k = 0; k < 200; ++k) {
    quadctl_state s;
    in.state(s);
    if (!std::isfinite(s.velocity[0]) || !std::isfinite(s.body_rate[2])) continue;
    quadctl_state out;
    ASSERT_EQ(quadctl_state_from_ned_frd(&s, &out), QUADCTL_OK);
    const VehicleState<float> x = from_ned_frd(
        Vector3<float>(s.position[0], s.position[1], s.position[2]),
        Vector3<float>(s.velocity[0], s.velocity[1], s.velocity[2]),
        Eigen::Quaternion<float>(s.attitude[0], s.attitude[1], s.attitude[2], s.attitude[3]),
        Vector3<float>(s.body_rate[0], s.body_rate[1], s.body_rate[2]));
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(out.position[i], x.position(i));
      EXPECT_EQ(out.velocity[i], x.velocity(i));
      EXPECT_EQ(out.body_rate[i], x.body_rate(i));
    }
    EXPECT_EQ(out.attitude[0], x.attitude.w());
    EXPECT_EQ(out.attitude[1], x.attitude.x());
    EXPECT_EQ(out.attitude[2], x.attitude.y());
    EXPECT_EQ(out.attitude[3], x.attitude.z());
  }
}

TEST(CApiFrames, ReferenceFromNedMatchesTheEulerMap) {
  quadctl_reference r;
  std::memset(&r, 0, sizeof r);
  r.position[0] = 1.0f;  // 1 m north
  r.velocity[1] = 2.0f;  // 2 m/s east
  r.acceleration[2] = -1.0f;
  r.jerk[0] = 0.5f;
  r.snap[2] = 3.0f;
  r.yaw = 0.3f;
  r.yaw_rate = 0.2f;
  r.yaw_acceleration = -0.1f;
  quadctl_reference e;
  ASSERT_EQ(quadctl_reference_from_ned(&r, &e), QUADCTL_OK);
  EXPECT_EQ(e.position[1], 1.0f);
  EXPECT_EQ(e.velocity[0], 2.0f);
  EXPECT_EQ(e.acceleration[2], 1.0f);
  EXPECT_EQ(e.jerk[1], 0.5f);
  EXPECT_EQ(e.snap[2], -3.0f);
  // The yaw map of geometry/frames.hpp (which wraps; this one does not, the value is in range).
  const Vector3<float> euler = euler_ned_frd_to_enu_flu(Vector3<float>(0.0f, 0.0f, 0.3f));
  EXPECT_FLOAT_EQ(e.yaw, euler.z());
  EXPECT_EQ(e.yaw_rate, -0.2f);
  EXPECT_EQ(e.yaw_acceleration, 0.1f);
  // Continuity: no wrap at the seam.
  r.yaw = 5.0f;
  ASSERT_EQ(quadctl_reference_from_ned(&r, &e), QUADCTL_OK);
  EXPECT_FLOAT_EQ(e.yaw, 1.5707963f - 5.0f);
}

// ---------------------------------------------------------------------------------------
// No heap; validation text.

TEST(CApiFlight, InitStepResetDoNotAllocate) {
  quadctl_params params;
  quadctl_params_default(&params);
  RandomInputs in(3);
  quadctl_state s;
  quadctl_reference r;
  quadctl_output out;
  in.reference(r);
  static quadctl_controller c;
  probe::g_allocations = 0;
  probe::g_counting = true;
  for (std::int32_t kind = 0; kind < QUADCTL_KIND_COUNT; ++kind) {
    for (std::int32_t layout = 0; layout < QUADCTL_LAYOUT_COUNT; ++layout) {
      quadctl_config config;
      quadctl_config_flight(kind, &config);
      config.layout = layout;
      quadctl_validation v;
      quadctl_init(&c, &params, &config, &v);
      for (int k = 0; k < 500; ++k) {
        in.state(s);
        quadctl_set_measured_rotor_speed(&c, out.rotor_speed);
        quadctl_step(&c, &s, &r, &out);
      }
      quadctl_reset(&c);
      quadctl_step(&c, nullptr, &r, &out);
      quadctl_step(nullptr, &s, &r, &out);
    }
  }
  params.mass = 0.0f;
  quadctl_config config;
  quadctl_config_default(QUADCTL_KIND_STATE_TRANSFORMATION, &config);
  quadctl_init(&c, &params, &config, nullptr);
  quadctl_step(&c, &s, &r, &out);
  probe::g_counting = false;
  EXPECT_EQ(probe::g_allocations.load(), 0);
  // The probe sees an allocation (so that this test can fail).
  probe::g_counting = true;
  auto* probe = new volatile int(1);
  probe::g_counting = false;
  delete probe;
  EXPECT_EQ(probe::g_allocations.load(), 1);
}

TEST(CApiValidation, LongestNamesArriveWhole) {
  quadctl_params params;
  quadctl_params_default(&params);
  quadctl_config config;
  quadctl_config_default(QUADCTL_KIND_STATE_TRANSFORMATION, &config);
  config.estimation.max_angular_acceleration_estimate = -1.0f;
  quadctl_controller c;
  quadctl_validation v;
  EXPECT_EQ(quadctl_init(&c, &params, &config, &v), QUADCTL_ERROR_INVALID_CONFIG);
  EXPECT_STREQ(v.field, "estimation.max_angular_acceleration_estimate");
  EXPECT_STREQ(v.problem, "must be positive and finite");
  // The geometric kind names its C fields.
  quadctl_config_default(QUADCTL_KIND_GEOMETRIC, &config);
  config.geometric_gains.attitude_kw[2] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(quadctl_init(&c, &params, &config, &v), QUADCTL_ERROR_INVALID_CONFIG);
  EXPECT_STREQ(v.field, "geometric_gains.attitude_kw");
  // The same check in C++ names the C++ field.
  GeometricConfig<float> g;
  g.gains.attitude_kw(2) = std::numeric_limits<float>::infinity();
  EXPECT_STREQ(validate(g).field, "gains.attitude_kw");
  EXPECT_STREQ(v.problem, validate(g).problem);
}

TEST(CApiValidation, UnknownLayoutsAreRefused) {
  quadctl_params params;
  quadctl_params_default(&params);
  RandomInputs in(11);
  quadctl_state s;
  quadctl_reference r;
  in.state(s);
  in.reference(r);
  for (std::int32_t kind = 0; kind < QUADCTL_KIND_COUNT; ++kind) {
    for (const std::int32_t layout :
         {QUADCTL_LAYOUT_COUNT, -1, 7, std::numeric_limits<std::int32_t>::min(),
          std::numeric_limits<std::int32_t>::max()}) {
      SCOPED_TRACE("kind " + std::to_string(kind) + ", layout " + std::to_string(layout));
      quadctl_config config;
      quadctl_config_default(kind, &config);
      config.layout = layout;
      quadctl_controller c;
      quadctl_validation v;
      EXPECT_EQ(quadctl_init(&c, &params, &config, &v), QUADCTL_ERROR_INVALID_CONFIG);
      EXPECT_EQ(v.ok, 0);
      EXPECT_STREQ(v.field, "layout");
      EXPECT_STREQ(v.problem, "unknown rotor layout (QUADCTL_LAYOUT_*)");
      EXPECT_EQ(quadctl_kind(&c), -1);
      EXPECT_EQ(quadctl_layout(&c), -1);
      quadctl_output out;
      EXPECT_EQ(quadctl_step(&c, &s, &r, &out), QUADCTL_STATUS_INVALID_CONFIGURATION);
      for (const float w : out.rotor_speed) EXPECT_EQ(w, 0.0f);
      const float speed[4] = {400.0f, 400.0f, 400.0f, 400.0f};
      EXPECT_EQ(quadctl_set_measured_rotor_speed(&c, speed), QUADCTL_STATUS_INVALID_CONFIGURATION);
    }
  }
}

TEST(CApiValidation, ALayoutTheVehicleCannotFlyNamesTheLayout) {
  // Valid parameters (the "+" layout flies them) whose X allocator is unusable: an arm so long
  // that the rows of its effectiveness matrix overflow. The mixer's own field and problem
  // follow "layout".
  quadctl_params params;
  quadctl_params_default(&params);
  params.arm_length = 7.5e32f;
  QuadrotorParameters<float> p;
  p.arm_length = 7.5e32f;
  ASSERT_TRUE(validate(p).ok);
  const LayoutRotorMixer<float> mixer(p, x_layout(p));
  ASSERT_FALSE(mixer.validation().ok);
  quadctl_config config;
  quadctl_config_default(QUADCTL_KIND_STATE_TRANSFORMATION, &config);
  quadctl_controller c;
  quadctl_validation v;
  EXPECT_EQ(quadctl_init(&c, &params, &config, &v), QUADCTL_OK) << v.field << ": " << v.problem;
  config.layout = QUADCTL_LAYOUT_X;
  EXPECT_EQ(quadctl_init(&c, &params, &config, &v), QUADCTL_ERROR_INVALID_CONFIG);
  EXPECT_STREQ(v.field, "layout");
  EXPECT_EQ(std::string(v.problem),
            std::string(mixer.validation().field) + ": " + mixer.validation().problem);
  EXPECT_EQ(quadctl_kind(&c), QUADCTL_KIND_STATE_TRANSFORMATION);
  EXPECT_EQ(quadctl_layout(&c), QUADCTL_LAYOUT_X);
  quadctl_state s;
  std::memset(&s, 0, sizeof s);
  s.attitude[0] = 1.0f;
  quadctl_reference r;
  std::memset(&r, 0, sizeof r);
  quadctl_output out;
  EXPECT_EQ(quadctl_step(&c, &s, &r, &out), QUADCTL_STATUS_INVALID_CONFIGURATION);
  for (const float w : out.rotor_speed) EXPECT_EQ(w, 0.0f);
  // A problem text longer than the buffer is truncated, NUL-terminated.
  EXPECT_LT(std::strlen(v.problem), sizeof v.problem);
}

TEST(CApiFlight, XLayoutHoversTheRigidBodyOfAnXFrame) {
  // quadctl::RigidBodyModel<double> (RK4, 2 ms, speeds held) driven through x_layout's
  // rotor_speeds_to_input: the X numbering of the C API's rotor speeds is the plant's. Released
  // 2.9 mm off and 1 degree rolled, the flight preset hovers within 1 mm after 2 s; the ESC
  // speeds (the commanded ones, rounded to 0.1 rad/s) are fed back before every step.
  quadctl_params params;
  quadctl_params_default(&params);
  quadctl_config config;
  ASSERT_EQ(quadctl_config_flight(QUADCTL_KIND_STATE_TRANSFORMATION, &config), QUADCTL_OK);
  config.layout = QUADCTL_LAYOUT_X;
  config.control_period = 0.002f;
  quadctl_controller c;
  quadctl_validation v;
  ASSERT_EQ(quadctl_init(&c, &params, &config, &v), QUADCTL_OK) << v.field << ": " << v.problem;
  const QuadrotorParameters<double> pd;
  const RotorLayout<double, 4> plant_rotors = x_layout(pd);
  const RigidBodyModel<double> plant(pd);
  RigidBodyState<double> x;
  const Vector3<double> target(0.0, 0.0, 1.0);
  x.position = target + Vector3<double>(0.002, -0.0015, 0.0015);
  x.euler = Vector3<double>(0.0175, 0.0, 0.0);
  x.body_rate = Vector3<double>(0.0, 0.0, 0.05);
  quadctl_reference r;
  std::memset(&r, 0, sizeof r);
  r.position[2] = 1.0f;
  quadctl_output out;
  std::uint32_t seen = 0u;
  for (int k = 0; k < 1000; ++k) {
    VehicleState<double> vs;
    ASSERT_TRUE(from_rigid_body_state(x, vs).valid);
    quadctl_state s;
    s.attitude[0] = static_cast<float>(vs.attitude.w());
    s.attitude[1] = static_cast<float>(vs.attitude.x());
    s.attitude[2] = static_cast<float>(vs.attitude.y());
    s.attitude[3] = static_cast<float>(vs.attitude.z());
    for (int i = 0; i < 3; ++i) {
      s.position[i] = static_cast<float>(vs.position(i));
      s.velocity[i] = static_cast<float>(vs.velocity(i));
      s.body_rate[i] = static_cast<float>(vs.body_rate(i));
    }
    if (k > 0) {
      float esc[4];
      for (int i = 0; i < 4; ++i) esc[i] = std::round(out.rotor_speed[i] * 10.0f) / 10.0f;
      seen |= quadctl_set_measured_rotor_speed(&c, esc);
    }
    seen |= quadctl_step(&c, &s, &r, &out);
    RotorVector<double, 4> speed;
    for (int i = 0; i < 4; ++i) speed(i) = static_cast<double>(out.rotor_speed[i]);
    const PlantInput<double> in = rotor_speeds_to_input(plant_rotors, speed);
    x = rk4_step([&](double, const RigidBodyState<double>& z) { return plant.derivative(z, in); },
                 0.0, x, 0.002);
    ASSERT_TRUE(RigidBodyModel<double>::in_domain(x)) << "step " << k;
  }
  EXPECT_FALSE(QUADCTL_STATUS_IS_ERROR(seen)) << quadctl_status_name(seen);
  EXPECT_LT((x.position - target).norm(), 1e-3) << "final position error [m]";
  EXPECT_LT(std::abs(x.euler.x()) + std::abs(x.euler.y()), 1e-3) << "level at the end";
}

TEST(CApiStorage, SizeAndAlignment) {
  EXPECT_EQ(sizeof(quadctl_controller), static_cast<std::size_t>(QUADCTL_CONTROLLER_STORAGE_SIZE));
  // The C API's controllers hold both mixers (PlusRotorMixer and LayoutRotorMixer, and which
  // one is used): each fits with the C API's 12-byte header and the padding that aligns it
  // inside the storage (its alignment, 16, may exceed the storage's: 8 on 32-bit ARM).
  constexpr std::size_t align = alignof(StateTransformationController<float, XMixer>);
  for (const std::size_t size :
       {sizeof(StateTransformationController<float, XMixer>),
        sizeof(SmallAnglePdController<float, XMixer>), sizeof(GeometricController<float, XMixer>),
        sizeof(StateTransformationSo3Controller<float, XMixer>)}) {
    const std::size_t with_both_mixers = size + sizeof(PlusRotorMixer<float>) + align;
    EXPECT_LE(12u + (align - 1u) + with_both_mixers,
              static_cast<std::size_t>(QUADCTL_CONTROLLER_STORAGE_SIZE));
  }
  // Storage placed anywhere aligned for the header (4 bytes) works: the controller is aligned
  // inside it.
  {
    alignas(16) static unsigned char raw4[sizeof(quadctl_controller) + 16];
    quadctl_controller* at4 = reinterpret_cast<quadctl_controller*>(raw4 + 4);
    quadctl_params params;
    quadctl_params_default(&params);
    quadctl_config config;
    quadctl_config_flight(QUADCTL_KIND_STATE_TRANSFORMATION, &config);
    config.layout = QUADCTL_LAYOUT_X;
    quadctl_validation v;
    EXPECT_EQ(quadctl_init(at4, &params, &config, &v), QUADCTL_OK);
    quadctl_state s;
    std::memset(&s, 0, sizeof s);
    s.attitude[0] = 1.0f;
    quadctl_reference r;
    std::memset(&r, 0, sizeof r);
    quadctl_output out;
    EXPECT_EQ(quadctl_step(at4, &s, &r, &out), 0u);
    EXPECT_NEAR(out.achieved_input[0], params.mass * params.gravity, 1e-4f);
  }
  // A misaligned storage is refused, and stepping it is safe.
  alignas(16) static unsigned char raw[sizeof(quadctl_controller) + 16];
  quadctl_controller* shifted = reinterpret_cast<quadctl_controller*>(raw + 1);
  quadctl_params params;
  quadctl_params_default(&params);
  quadctl_config config;
  quadctl_config_default(QUADCTL_KIND_STATE_TRANSFORMATION, &config);
  quadctl_validation v;
  EXPECT_EQ(quadctl_init(shifted, &params, &config, &v), QUADCTL_ERROR_MISALIGNED);
  EXPECT_STREQ(v.field, "controller");
}

}  // namespace
