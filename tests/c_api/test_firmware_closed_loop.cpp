/// @file
/// The firmware example (examples/firmware, compiled as C99) on the host, against the
/// Newton-Euler rigid body (quadctl::RigidBodyModel<double>, RK4 over each 2 ms period with the
/// rotor speeds held): its self-test, a 2 s hover at 500 Hz from a small offset (error below
/// 1 mm at the end), a short circle, ESC speed telemetry fed back, and its handling of NULL
/// inputs and skipped ticks. Built twice: with the firmware's default "+" layout (plant input
/// from vehicle/rotor_map.hpp) and with -DFIRMWARE_LAYOUT=QUADCTL_LAYOUT_X (tests prefixed
/// c_api.x.; plant input from x_layout's rotor_speeds_to_input, an X frame).
#include "firmware_controller.h"

#include <quadctl/geometry/rotation.hpp>
#include <quadctl/integration/rk4.hpp>
#include <quadctl/model/rigid_body_model.hpp>
#include <quadctl/trajectory/ascending_circle.hpp>
#include <quadctl/vehicle/rotor_layout.hpp>
#include <quadctl/vehicle/rotor_map.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace {

using namespace quadctl;

constexpr double kPeriod = 1.0 / FIRMWARE_CONTROL_RATE_HZ;

QuadrotorParameters<double> firmware_parameters() {
  quadctl_params c;
  controller_parameters(&c);
  QuadrotorParameters<double> p;
  p.mass = c.mass;
  p.gravity = c.gravity;
  p.inertia_xx = c.inertia_xx;
  p.inertia_yy = c.inertia_yy;
  p.inertia_zz = c.inertia_zz;
  p.rotor_inertia = c.rotor_inertia;
  p.arm_length = c.arm_length;
  p.thrust_factor = c.thrust_factor;
  p.drag_factor = c.drag_factor;
  p.min_rotor_speed = c.min_rotor_speed;
  p.max_rotor_speed = c.max_rotor_speed;
  return p;
}

/// The vehicle: the rigid body with the firmware's own parameters, its estimator a perfect one.
struct Vehicle {
  QuadrotorParameters<double> params = firmware_parameters();
  RigidBodyModel<double> plant{params};
  RigidBodyState<double> x;

  fw_sensors sensors() const {
    VehicleState<double> v;
    EXPECT_TRUE(from_rigid_body_state(x, v).valid);
    fw_sensors s;
    s.quaternion[0] = static_cast<float>(v.attitude.w());
    s.quaternion[1] = static_cast<float>(v.attitude.x());
    s.quaternion[2] = static_cast<float>(v.attitude.y());
    s.quaternion[3] = static_cast<float>(v.attitude.z());
    for (int i = 0; i < 3; ++i) {
      s.body_rate[i] = static_cast<float>(v.body_rate(i));
      s.position[i] = static_cast<float>(v.position(i));
      s.velocity[i] = static_cast<float>(v.velocity(i));
    }
    return s;
  }

  void fly(const fw_motors& m) {
    Vector4<double> speed;
    for (int i = 0; i < 4; ++i) speed(i) = static_cast<double>(m.rotor_speed[i]);
#if FIRMWARE_LAYOUT == QUADCTL_LAYOUT_X
    const PlantInput<double> in = rotor_speeds_to_input(x_layout(params), speed);
#else
    const PlantInput<double> in = rotor_speeds_to_input(params, speed);
#endif
    x = rk4_step([&](double, const RigidBodyState<double>& s) { return plant.derivative(s, in); },
                 0.0, x, kPeriod);
  }
};

fw_setpoint setpoint_of(const TrajectorySample<double>& r) {
  fw_setpoint sp;
  for (int i = 0; i < 3; ++i) {
    sp.position[i] = static_cast<float>(r.position(i));
    sp.velocity[i] = static_cast<float>(r.velocity(i));
    sp.acceleration[i] = static_cast<float>(r.acceleration(i));
    sp.jerk[i] = static_cast<float>(r.jerk(i));
    sp.snap[i] = static_cast<float>(r.snap(i));
  }
  sp.yaw = static_cast<float>(r.yaw);
  sp.yaw_rate = static_cast<float>(r.yaw_rate);
  return sp;
}

TEST(Firmware, InitAndSelfTest) {
  controller_init();
  const fw_telemetry* t = controller_telemetry();
  EXPECT_EQ(t->init_result, QUADCTL_OK) << t->validation.field << ": " << t->validation.problem;
  EXPECT_EQ(t->validation.ok, 1);
  EXPECT_EQ(controller_test(), 1);
  EXPECT_EQ(t->steps, 0u) << "the self-test does not count as a flight step";
}

TEST(Firmware, HoversTwoSecondsAt500HzWithinOneMillimetre) {
  controller_init();
  ASSERT_EQ(controller_test(), 1);
  Vehicle v;
  // At the hover point (0, 0, 1), released 2.9 mm off, 1 degree of roll, a little yaw rate.
  const Vector3<double> target(0.0, 0.0, 1.0);
  v.x.position = target + Vector3<double>(0.002, -0.0015, 0.0015);
  v.x.euler = Vector3<double>(0.0175, 0.0, 0.0);
  v.x.body_rate = Vector3<double>(0.0, 0.0, 0.05);
  TrajectorySample<double> ref;
  ref.position = target;
  const fw_setpoint sp = setpoint_of(ref);
  fw_motors m;
  const int steps = 2 * FIRMWARE_CONTROL_RATE_HZ;  // 2 s
  for (int k = 0; k < steps; ++k) {
    const fw_sensors s = v.sensors();
    controller_step(static_cast<std::uint32_t>(k), &s, &sp, &m);
    ASSERT_EQ(m.enabled, 1u) << "step " << k;
    v.fly(m);
    ASSERT_TRUE(RigidBodyModel<double>::in_domain(v.x)) << "step " << k;
  }
  const fw_telemetry* t = controller_telemetry();
  EXPECT_EQ(t->steps, static_cast<std::uint32_t>(steps));
  EXPECT_EQ(t->missed_ticks, 0u);
  EXPECT_FALSE(QUADCTL_STATUS_IS_ERROR(t->status_seen)) << quadctl_status_name(t->status_seen);
  const double error = (v.x.position - target).norm();
  EXPECT_LT(error, 1e-3) << "final position error [m]";
  EXPECT_LT(std::abs(v.x.euler.x()) + std::abs(v.x.euler.y()), 1e-3) << "level at the end";
  // The motor ratios are the rotor speeds over the maximum.
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(m.ratio[i],
                static_cast<double>(m.rotor_speed[i]) / v.params.max_rotor_speed * 65535.0, 1.0);
  }
  RecordProperty("final_error_mm", std::to_string(error * 1e3));
}

TEST(Firmware, FliesAShortCircle) {
  controller_init();
  ASSERT_EQ(controller_test(), 1);
  Vehicle v;
  // One turn of 0.5 m radius in 4 s (0.79 m/s, 1.2 m/s^2 centripetal), climbing 0.1 m/s, at 1 m.
  AscendingCircle<double> circle = AscendingCircle<double>::from_degrees(360.0, 4.0, 0.5, 0.1, 0.0);
  circle.center = Vector3<double>(0.0, 0.0, 1.0);
  // Released on the reference: its position, its velocity and the attitude whose thrust points
  // along the reference acceleration + g (yaw 0: R e_z = (cos phi sin theta, -sin phi,
  // cos phi cos theta)).
  const TrajectorySample<double> start = circle.sample(0.0);
  const Vector3<double> thrust =
      (start.acceleration + Vector3<double>(0.0, 0.0, v.params.gravity)).normalized();
  v.x.position = start.position;
  v.x.euler = Vector3<double>(std::asin(-thrust.y()), std::atan2(thrust.x(), thrust.z()), 0.0);
  v.x.body_velocity = rotation_matrix(EulerTrig<double>(v.x.euler)).transpose() * start.velocity;
  fw_motors m;
  double max_error = 0.0;
  double late_max_error = 0.0;
  const int steps = 4 * FIRMWARE_CONTROL_RATE_HZ;
  for (int k = 0; k < steps; ++k) {
    const double t = k * kPeriod;
    const TrajectorySample<double> ref = circle.sample(t);
    const double error = (v.x.position - ref.position).norm();
    max_error = std::max(max_error, error);
    if (t >= 2.0) late_max_error = std::max(late_max_error, error);
    const fw_sensors s = v.sensors();
    const fw_setpoint sp = setpoint_of(ref);
    controller_step(static_cast<std::uint32_t>(k), &s, &sp, &m);
    ASSERT_EQ(m.enabled, 1u) << "step " << k;
    v.fly(m);
    ASSERT_TRUE(RigidBodyModel<double>::in_domain(v.x)) << "step " << k;
  }
  const fw_telemetry* t = controller_telemetry();
  EXPECT_FALSE(QUADCTL_STATUS_IS_ERROR(t->status_seen));
  EXPECT_EQ(t->status_seen & QUADCTL_STATUS_THRUST_SATURATED, 0u);
  EXPECT_LT(max_error, 0.01) << "largest position error [m]";
  EXPECT_LT(late_max_error, 0.001) << "largest position error after 2 s [m]";
  RecordProperty("max_error_mm", std::to_string(max_error * 1e3));
  RecordProperty("late_max_error_mm", std::to_string(late_max_error * 1e3));
}

TEST(Firmware, HoversWithEscSpeedTelemetry) {
  // The same hover with the ESCs reporting the speeds they run at (the commanded ones, to
  // 1 rad/s) before each step, and one broken report (NaN) that is refused and counted.
  controller_init();
  ASSERT_EQ(controller_test(), 1);
  Vehicle v;
  const Vector3<double> target(0.0, 0.0, 1.0);
  v.x.position = target + Vector3<double>(0.002, -0.0015, 0.0015);
  v.x.euler = Vector3<double>(0.0175, 0.0, 0.0);
  TrajectorySample<double> ref;
  ref.position = target;
  const fw_setpoint sp = setpoint_of(ref);
  fw_motors m;
  std::memset(&m, 0, sizeof m);
  const fw_telemetry* t = controller_telemetry();
  for (int k = 0; k < 2 * FIRMWARE_CONTROL_RATE_HZ; ++k) {
    float esc[4];
    for (int i = 0; i < 4; ++i) esc[i] = std::round(m.rotor_speed[i]);
    if (k == 100) esc[2] = std::nanf("");
    if (k > 0) controller_esc_speeds(esc);
    const fw_sensors s = v.sensors();
    controller_step(static_cast<std::uint32_t>(k), &s, &sp, &m);
    if (k == 100) {
      EXPECT_EQ(t->esc_status, QUADCTL_STATUS_NON_FINITE_STATE);
    } else if (k > 0) {
      ASSERT_EQ(t->esc_status, 0u) << "step " << k;
    }
    ASSERT_EQ(m.enabled, 1u) << "step " << k;
    v.fly(m);
  }
  EXPECT_EQ(t->esc_refused, 1u);
  EXPECT_FALSE(QUADCTL_STATUS_IS_ERROR(t->status_seen)) << quadctl_status_name(t->status_seen);
  EXPECT_LT((v.x.position - target).norm(), 1e-3) << "final position error [m]";
  controller_esc_speeds(nullptr);  // ignored
}

TEST(Firmware, NullInputsAndSkippedTicks) {
  controller_init();
  fw_motors m;
  std::memset(&m, 0xab, sizeof m);
  TrajectorySample<double> ref;
  const fw_setpoint sp = setpoint_of(ref);
  // No sensor data: the C API flags an invalid argument (with the non-finite state it flew the
  // fallback for), and the firmware turns the motors off on an argument error.
  controller_step(0u, nullptr, &sp, &m);
  const fw_telemetry* t = controller_telemetry();
  EXPECT_NE(t->status & QUADCTL_STATUS_NON_FINITE_STATE, 0u);
  EXPECT_NE(t->status & QUADCTL_STATUS_INVALID_ARGUMENT, 0u);
  EXPECT_EQ(m.enabled, 0u) << "an argument error turns the motors off";
  for (int i = 0; i < 4; ++i) EXPECT_EQ(m.rotor_speed[i], 0.0f);
  // No motor struct: stepped, nothing written, no crash.
  Vehicle v;
  const fw_sensors s = v.sensors();
  controller_step(1u, &s, &sp, nullptr);
  controller_step(5u, &s, &sp, &m);  // ticks 2..4 were skipped
  EXPECT_EQ(t->missed_ticks, 1u);
  EXPECT_EQ(t->steps, 3u);
  EXPECT_EQ(m.enabled, 1u);
}

}  // namespace
