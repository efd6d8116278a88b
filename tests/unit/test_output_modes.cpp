// The outputs firmware takes (control/output/setpoints.hpp, vehicle/thrust_curve.hpp), each
// against an independent computation:
// - thrust curve: the forward model t = (1 − k) u + k u² evaluated on the computed command gives
//   back the demand (k = 0, 0.3, 0.7, 1), k = 1 is u = Ω/Ω_max (speed linear in the command),
//   battery compensation by (V_ref/V)², clamping reported;
// - rate setpoint: a pure roll error at a level, resting state gives ω = (−k7 e, 0, 0) by hand; on
//   the reference the setpoint is the reference attitude's own body rate, R_dᵀ Ṙ_d by central
//   differences of Eigen AngleAxis rotations; the geometric form equals the Euler form's first
//   order near the reference;
// - attitude setpoint: the quaternion is Eigen's Rz Ry Rx;
// - the firmware stage of simulation/firmware_output.hpp against the rate-mode adapter written
//   here (its rate loop and the closed-form "+" map): the same flight to rounding; then every
//   output mode on both frames flies circle2160.
#include <gtest/gtest.h>

#include "unit/test_support.hpp"

#include <quadctl/control/cascade_controller.hpp>
#include <quadctl/control/geometric_controller.hpp>
#include <quadctl/control/output/setpoints.hpp>
#include <quadctl/model/rigid_body_model.hpp>
#include <quadctl/paper/scenarios.hpp>
#include <quadctl/paper/small_angle_law.hpp>
#include <quadctl/simulation/closed_loop.hpp>
#include <quadctl/simulation/firmware_output.hpp>
#include <quadctl/simulation/tracking_metrics.hpp>
#include <quadctl/vehicle/thrust_curve.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace {

using quadctl::ThrustCurve;
using quadctl::Vector3;
using quadctl::Vector4;
using quadctl_test::ScalarName;
using quadctl_test::Scalars;

template <class S>
class ThrustCurveTest : public ::testing::Test {};
TYPED_TEST_SUITE(ThrustCurveTest, Scalars, ScalarName);

TYPED_TEST(ThrustCurveTest, CommandsInvertTheBlendedModel) {
  using S = TypeParam;
  for (const S k : {S(0), S(0.3), S(0.7), S(1)}) {
    ThrustCurve<S> c;
    c.thrust_model_factor = k;
    c.max_rotor_thrust = S(7.5);
    ASSERT_TRUE(quadctl::validate(c).ok);
    Vector4<S> thrust(S(0), S(0.75), S(3.75), S(7.5));
    const auto cmd = quadctl::normalised_motor_commands<S, 4>(c, thrust, S(0));
    EXPECT_FALSE(cmd.clamped);
    for (int i = 0; i < 4; ++i) {
      const S u = cmd.command(i);
      const S forward = (S(1) - k) * u + k * u * u;  // the model, evaluated independently
      EXPECT_NEAR(forward, thrust(i) / S(7.5), S(8) * quadctl_test::eps<S>()) << "k " << k;
      EXPECT_GE(u, S(0));
      EXPECT_LE(u, S(1));
    }
  }
}

TYPED_TEST(ThrustCurveTest, QuadraticCurveIsSpeedLinearInTheCommand) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  const ThrustCurve<S> c = ThrustCurve<S>::for_parameters(p);
  const Vector4<S> speed(p.min_rotor_speed, S(200), S(350), p.max_rotor_speed);
  const auto cmd = quadctl::normalised_motor_commands_for_speeds<S, 4>(c, p, speed, S(0));
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(cmd.command(i), speed(i) / p.max_rotor_speed, S(8) * quadctl_test::eps<S>());
}

// A battery at V: the largest thrust is T_max (V/V_ref)², so the same thrust needs the demand
// (V_ref/V)² times larger; at V = V_ref/√2 it doubles.
TYPED_TEST(ThrustCurveTest, BatteryCompensationAndClamping) {
  using S = TypeParam;
  ThrustCurve<S> c;
  c.thrust_model_factor = S(0);  // linear: the command is the normalised thrust itself
  c.max_rotor_thrust = S(8);
  c.reference_voltage = S(16.8);
  const Eigen::Matrix<S, 2, 1> thrust(S(2), S(3.6));
  const auto full = quadctl::normalised_motor_commands<S, 2>(c, thrust, S(16.8));
  EXPECT_NEAR(full.command(0), S(0.25), S(4) * quadctl_test::eps<S>());
  const S low = S(16.8) / std::sqrt(S(2));
  const auto half = quadctl::normalised_motor_commands<S, 2>(c, thrust, low);
  EXPECT_NEAR(half.command(0), S(0.5), S(8) * quadctl_test::eps<S>());
  EXPECT_NEAR(half.command(1), S(0.9), S(8) * quadctl_test::eps<S>());
  EXPECT_FALSE(half.clamped);
  const auto over = quadctl::normalised_motor_commands<S, 2>(c, thrust, S(8));
  EXPECT_TRUE(over.clamped);
  EXPECT_EQ(over.command(1), S(1));
  const auto bad_voltage =
      quadctl::normalised_motor_commands<S, 2>(c, thrust, std::numeric_limits<S>::quiet_NaN());
  EXPECT_TRUE(bad_voltage.clamped);
  EXPECT_NEAR(bad_voltage.command(0), S(0.25), S(4) * quadctl_test::eps<S>());
  const Eigen::Matrix<S, 2, 1> nan_thrust(std::numeric_limits<S>::quiet_NaN(), S(-1));
  const auto nan_cmd = quadctl::normalised_motor_commands<S, 2>(c, nan_thrust, S(16.8));
  EXPECT_TRUE(nan_cmd.clamped);
  EXPECT_EQ(nan_cmd.command(0), S(0));
  EXPECT_EQ(nan_cmd.command(1), S(0));
}

TYPED_TEST(ThrustCurveTest, ValidationNamesTheField) {
  using S = TypeParam;
  ThrustCurve<S> c;
  c.max_rotor_thrust = S(1);
  c.thrust_model_factor = S(1.5);
  EXPECT_STREQ(quadctl::validate(c).field, "thrust_model_factor");
  c.thrust_model_factor = S(0.5);
  c.max_rotor_thrust = S(0);
  EXPECT_STREQ(quadctl::validate(c).field, "max_rotor_thrust");
  c.max_rotor_thrust = S(1);
  c.reference_voltage = S(-1);
  EXPECT_STREQ(quadctl::validate(c).field, "reference_voltage");
}

template <class S>
class SetpointTest : public ::testing::Test {};
TYPED_TEST_SUITE(SetpointTest, Scalars, ScalarName);

// Level, at rest, hovering on the reference but rolled by e: the outer loop asks φ̇ = −k7 e.
TYPED_TEST(SetpointTest, RollErrorAtRestGivesMinusK7TimesTheError) {
  using S = TypeParam;
  const quadctl::QuadrotorParameters<S> p;
  // Without reference-angle derivatives (the analytic ones would feed forward the drift the
  // tilted thrust starts), so that the hand value is the outer loop alone.
  quadctl::ControllerConfig<S> config;
  config.derivatives = quadctl::ReferenceDerivatives::kNone;
  quadctl::StateTransformationController<S> ctl(p, config);
  quadctl::EulerState<S> x;
  x.euler.x() = S(0.1);
  quadctl::ControlOutput<S> out;
  ctl.step(x, quadctl::TrajectorySample<S>{}, out);
  const quadctl::RateSetpoint<S> sp =
      quadctl::rate_setpoint_from_euler_backstepping(config.gains, x, out);
  // At rest on the reference position the reference roll is 0: e7 = 0.1, the setpoint
  // φ̇_sp = −12 · 0.1 = −1.2 rad/s; at roll 0.1 and θ = 0, ω = W Θ̇ = (φ̇, 0, 0) for Θ̇ = (φ̇, 0, 0).
  EXPECT_NEAR(sp.body_rate.x(), S(-1.2), S(1e-5));
  EXPECT_NEAR(sp.body_rate.y(), S(0), S(1e-5));
  EXPECT_NEAR(sp.body_rate.z(), S(0), S(1e-5));
  EXPECT_EQ(sp.thrust, out.requested_input(0));
  // The geometric form with the same gain: e_R = sin(0.1) about x, so −12 sin 0.1.
  const quadctl::RateSetpoint<S> geo =
      quadctl::rate_setpoint_from_reference_attitude<S>(Vector3<S>::Constant(S(12)), x, out);
  EXPECT_NEAR(geo.body_rate.x(), S(-12) * std::sin(S(0.1)), S(1e-5));
}

/// Θ_d(t), Θ̇_d(t) of a smooth attitude.
template <class S>
void reference_attitude(S t, Vector3<S>& e, Vector3<S>& de) {
  const Vector3<S> a(S(0.3), S(-0.2), S(1.1));
  const Vector3<S> w(S(0.7), S(1.3), S(0.4));
  for (int i = 0; i < 3; ++i) {
    e(i) = a(i) * std::sin(w(i) * t);
    de(i) = a(i) * w(i) * std::cos(w(i) * t);
  }
}

// On the reference (Θ = Θ_d, e = 0) both rate setpoints are the reference attitude's body rate
// Ω = vee(R_dᵀ Ṙ_d), here with Ṙ_d by central differences of Eigen's rotations (double only).
TEST(SetpointDouble, OnTheReferenceTheRateIsTheReferencesBodyRate) {
  using S = double;
  for (const S t : {0.4, 1.7, 3.1}) {
    Vector3<S> e, de;
    reference_attitude(t, e, de);
    quadctl::ControlOutput<S> out;
    out.reference_euler = e;
    out.reference_euler_rate = de;
    out.errors.attitude.setZero();
    quadctl::EulerState<S> x;
    x.euler = e;
    x.euler_rate = de;
    const S h = 1e-5;
    Vector3<S> ep, dp, em, dm;
    reference_attitude(t + h, ep, dp);
    reference_attitude(t - h, em, dm);
    const Eigen::Matrix3d rdot =
        (quadctl_test::zyx_angle_axis(ep) - quadctl_test::zyx_angle_axis(em)) / (2 * h);
    const Eigen::Matrix3d skew = quadctl_test::zyx_angle_axis(e).transpose() * rdot;
    const Vector3<S> omega(skew(2, 1), skew(0, 2), skew(1, 0));
    const quadctl::BacksteppingGains<S> g;
    const auto euler_sp = quadctl::rate_setpoint_from_euler_backstepping(g, x, out);
    const auto geo_sp =
        quadctl::rate_setpoint_from_reference_attitude<S>(Vector3<S>::Constant(12.0), x, out);
    EXPECT_LT((euler_sp.body_rate - omega).norm(), 1e-8) << t;
    EXPECT_LT((geo_sp.body_rate - omega).norm(), 1e-8) << t;
    const quadctl::AttitudeSetpoint<S> att = quadctl::attitude_setpoint(out);
    EXPECT_LT((att.body_rate - omega).norm(), 1e-8) << t;
    EXPECT_LT((att.attitude.toRotationMatrix() - quadctl_test::zyx_angle_axis(e)).norm(), 1e-14);
  }
}

/// The state transformation flown in rate mode: its rate setpoint goes to a firmware-style rate
/// loop (τ = J K_ω (ω_sp − ω) + ω × J ω, proportional with the gyroscopic term) that runs at the
/// same period, then the "+" rotor map. A Controller (is_controller) of its own, so that simulate()
/// flies it.
class RateModeFlight {
 public:
  using Config = quadctl::ControllerConfigd;
  RateModeFlight(const quadctl::QuadrotorParametersd& p, const Config& c, double rate_gain)
      : params_(p), config_(c), outer_(p, c), rate_gain_(rate_gain) {}
  quadctl::Status step(const quadctl::EulerStated& x, const quadctl::TrajectorySampled& ref,
                       quadctl::ControlOutputd& out) noexcept {
    outer_.step(x, ref, out);
    const quadctl::RateSetpoint<double> sp =
        quadctl::rate_setpoint_from_euler_backstepping(config_.gains, x, out);
    const Vector3<double> omega =
        quadctl::body_rate_matrix(quadctl::EulerTrig<double>(x.euler)) * x.euler_rate;
    const Vector3<double> inertia(params_.inertia_xx, params_.inertia_yy, params_.inertia_zz);
    const Vector3<double> torque = inertia.cwiseProduct(rate_gain_ * (sp.body_rate - omega)) +
                                   omega.cross(Vector3<double>(inertia.cwiseProduct(omega)));
    out.requested_input = Vector4<double>(sp.thrust, torque.x(), torque.y(), torque.z());
    const quadctl::RotorCommand<double> rotors =
        quadctl::input_to_rotor_speeds(params_, out.requested_input);
    out.rotor_speed = rotors.speed;
    out.achieved_input = rotors.achieved.u;
    out.omega_r = rotors.achieved.omega_r;
    return out.status;
  }
  quadctl::Status step(const quadctl::VehicleState<double>& x,
                       const quadctl::TrajectorySampled& ref,
                       quadctl::ControlOutputd& out) noexcept {
    return quadctl::detail::step_from_vehicle_state(*this, x, ref, out);
  }
  void reset() noexcept { outer_.reset(); }
  double control_period() const noexcept { return config_.control_period; }
  quadctl::Validation validation() const noexcept { return outer_.validation(); }
  static const char* name() noexcept { return "st-backstepping, rate mode"; }

 private:
  quadctl::QuadrotorParametersd params_;
  Config config_;
  quadctl::StateTransformationControllerd outer_;
  double rate_gain_;
};
static_assert(quadctl::is_controller<RateModeFlight, double>::value,
              "the rate-mode adapter fulfils the Controller contract");

// The rate setpoint flies: circle2160 on the rigid body through a proportional rate loop at the
// same 100 Hz. The rate loop adds a first-order lag 1/K_ω to the attitude loop, which the
// backstepping's inner loop no longer cancels: measured steady RMS 3.59 mm at K_ω = 40/s (7.18 mm
// at 20/s, 1.80 mm at 80/s: the error scales with the lag). The bound 6 mm holds 40/s with a
// margin; a broken setpoint fails it by far (measured while writing this test: the feed-forward
// Θ̇_d dropped gives 78 mm; the attitude error with the wrong sign leaves the Euler domain).
TEST(RateModeClosedLoop, TracksCircle2160ThroughAFirmwareRateLoop) {
  const quadctl::QuadrotorParametersd p;
  quadctl::ControllerConfigd c;
  c.torque_mapping = quadctl::TorqueMapping::kRigidBody;
  RateModeFlight flight(p, c, 40.0);
  const quadctl::RigidBodyModeld plant(p);
  const auto scenario = quadctl::circle2160<double>();
  auto state = quadctl::to_rigid_body_state(scenario.start);
  quadctl::TrackingMetrics<double> metrics(scenario.duration);
  const auto result = quadctl::simulate(plant, flight, scenario.trajectory, state,
                                        quadctl::SimulationConfig<double>{}, [&](const auto& s) {
                                          metrics.add(s);
                                          return true;
                                        });
  ASSERT_EQ(result.status, quadctl::SimulationStatus::kCompleted);
  std::printf("rate mode, circle2160 steady RMS: %.3f mm\n",
              metrics.summary().steady_rms_error_m * 1e3);
  EXPECT_LT(metrics.summary().steady_rms_error_m, 6e-3);
}

// The library's firmware stage in rate mode is the adapter above with another mixer (the
// allocator instead of the closed form, equal to rounding): the same flight, steady RMS equal to
// 0.1 %.
TEST(FirmwareOutputStage, RateModeEqualsTheHandWrittenAdapter) {
  const quadctl::QuadrotorParametersd p;
  quadctl::ControllerConfigd c;
  c.torque_mapping = quadctl::TorqueMapping::kRigidBody;
  const quadctl::RigidBodyModeld plant(p);
  const auto scenario = quadctl::circle2160<double>();
  const auto fly = [&](auto& controller) {
    auto state = quadctl::to_rigid_body_state(scenario.start);
    quadctl::TrackingMetrics<double> metrics(scenario.duration);
    const auto r = quadctl::simulate(plant, controller, scenario.trajectory, state,
                                     quadctl::SimulationConfig<double>{}, [&](const auto& smp) {
                                       metrics.add(smp);
                                       return true;
                                     });
    EXPECT_EQ(r.status, quadctl::SimulationStatus::kCompleted);
    return metrics.summary().steady_rms_error_m;
  };
  RateModeFlight reference(p, c, 40.0);
  quadctl::FirmwareOutputStage<quadctl::StateTransformationControllerd> stage(
      quadctl::StateTransformationControllerd(p, c), p, quadctl::plus_layout(p),
      quadctl::OutputMode::kBodyRates, Vector3<double>::Constant(40.0));
  static_assert(quadctl::is_controller<decltype(stage), double>::value, "a Controller");
  const double a = fly(reference);
  const double b = fly(stage);
  EXPECT_NEAR(b, a, 1e-3 * a);
  // A bad rate gain is an invalid configuration.
  quadctl::FirmwareOutputStage<quadctl::StateTransformationControllerd> bad(
      quadctl::StateTransformationControllerd(p, c), p, quadctl::plus_layout(p),
      quadctl::OutputMode::kBodyRates, Vector3<double>(40.0, 0.0, 40.0));
  EXPECT_FALSE(bad.validation().ok);
  quadctl::ControlOutputd out;
  EXPECT_TRUE(bad.step(scenario.start, scenario.trajectory.sample(0.0), out)
                  .has(quadctl::StatusFlag::kInvalidConfiguration));
  EXPECT_EQ(out.rotor_speed, Vector4<double>::Zero());
}

template <class C>
double fly_mode(const C& controller, quadctl::QuadrotorFrame frame, quadctl::OutputMode mode,
                quadctl::SimulationStatus& status) {
  const quadctl::QuadrotorParametersd p;
  const quadctl::RigidBodyModeld plant(p);
  const auto scenario = quadctl::circle2160<double>();
  quadctl::FirmwareOutputStage<C> stage(controller, p, quadctl::quadrotor_layout(p, frame), mode,
                                        Vector3<double>::Constant(40.0));
  auto state = quadctl::to_rigid_body_state(scenario.start);
  quadctl::SimulationConfig<double> timing;
  timing.rotor_frame = frame;
  quadctl::TrackingMetrics<double> metrics(scenario.duration);
  status = quadctl::simulate(plant, stage, scenario.trajectory, state, timing, [&](const auto& s) {
             metrics.add(s);
             return true;
           }).status;
  return metrics.summary().steady_rms_error_m;
}

// Every output mode flies circle2160 on both frames (rigid body, 100 Hz, rate loop K_ω = 40/s).
// Measured (printed), the same on both frames: rotor speeds, wrench and normalised motor
// commands 0.111 mm (state transformation) and 0.130 mm (geometric); rates 3.59 mm and 3.93 mm,
// attitude 3.59 mm and 3.93 mm (the rate loop's lag 1/K_ω, see the test above; the geometric's
// with K = k_Ω/2: K = k_R/k_Ω instead gave 8.4 mm). Bounds: 0.5 mm without a rate loop, 6 mm with.
TEST(FirmwareOutputStage, EveryOutputModeFliesCircle2160OnBothFrames) {
  const quadctl::QuadrotorParametersd p;
  quadctl::ControllerConfigd c;
  c.torque_mapping = quadctl::TorqueMapping::kRigidBody;
  using StX = quadctl::StateTransformationController<double, quadctl::LayoutRotorMixer<double>>;
  using GeoX = quadctl::GeometricController<double, quadctl::LayoutRotorMixer<double>>;
  for (const quadctl::QuadrotorFrame frame :
       {quadctl::QuadrotorFrame::kPlus, quadctl::QuadrotorFrame::kX}) {
    const quadctl::RotorLayout<double, 4> layout = quadctl::quadrotor_layout(p, frame);
    for (const quadctl::OutputMode mode :
         {quadctl::OutputMode::kRotorSpeeds, quadctl::OutputMode::kWrench,
          quadctl::OutputMode::kBodyRates, quadctl::OutputMode::kAttitude,
          quadctl::OutputMode::kNormalisedMotors}) {
      const bool rate_loop =
          mode == quadctl::OutputMode::kBodyRates || mode == quadctl::OutputMode::kAttitude;
      const double bound = rate_loop ? 6e-3 : 0.5e-3;
      quadctl::SimulationStatus st{};
      quadctl::SimulationStatus geo{};
      const double e_st = fly_mode(StX(p, c, layout), frame, mode, st);
      const double e_geo = fly_mode(GeoX(p, quadctl::GeometricConfigd{}, layout), frame, mode, geo);
      std::printf("circle2160, %s frame, output %s: st-backstepping %.4f mm, geometric %.4f mm\n",
                  quadctl::to_string(frame), quadctl::to_string(mode), e_st * 1e3, e_geo * 1e3);
      EXPECT_EQ(st, quadctl::SimulationStatus::kCompleted);
      EXPECT_EQ(geo, quadctl::SimulationStatus::kCompleted);
      EXPECT_LT(e_st, bound) << quadctl::to_string(frame) << " " << quadctl::to_string(mode);
      EXPECT_LT(e_geo, bound) << quadctl::to_string(frame) << " " << quadctl::to_string(mode);
    }
  }
}

// Normalised motor commands with battery compensation in the loop: at 14.8 V of a 16.8 V
// reference the commands are larger (by (16.8/14.8)² in thrust) and the rotors give the same
// thrust, so the flight is the rotor-speed flight to rounding; at 9 V the largest thrust is
// (9/16.8)² = 29 % of the full battery's, below hover: the commands clamp, the stage reports it,
// and the vehicle cannot track.
TEST(FirmwareOutputStage, BatteryCompensatedMotorCommandsFlyAndALowBatteryIsReported) {
  const quadctl::QuadrotorParametersd p;
  quadctl::ControllerConfigd c;
  c.torque_mapping = quadctl::TorqueMapping::kRigidBody;
  using St = quadctl::StateTransformationControllerd;
  const quadctl::RigidBodyModeld plant(p);
  const auto scenario = quadctl::circle2160<double>();
  quadctl::ThrustCurve<double> curve = quadctl::ThrustCurve<double>::for_parameters(p);
  curve.thrust_model_factor = 0.6;
  curve.reference_voltage = 16.8;
  const auto fly = [&](quadctl::OutputMode mode, double volts, long long& saturated) {
    quadctl::FirmwareOutputStage<St> stage(St(p, c), p, quadctl::plus_layout(p), mode,
                                           Vector3<double>::Constant(40.0), curve, volts);
    auto state = quadctl::to_rigid_body_state(scenario.start);
    quadctl::TrackingMetrics<double> metrics(scenario.duration);
    saturated = 0;
    quadctl::simulate(plant, stage, scenario.trajectory, state, quadctl::SimulationConfig<double>{},
                      [&](const auto& smp) {
                        metrics.add(smp);
                        if (smp.control->status.has(quadctl::StatusFlag::kThrustSaturated))
                          ++saturated;
                        return true;
                      });
    return metrics.summary().steady_rms_error_m;
  };
  long long sat_speeds = 0;
  long long sat_full = 0;
  long long sat_low = 0;
  const double speeds = fly(quadctl::OutputMode::kRotorSpeeds, 14.8, sat_speeds);
  const double full = fly(quadctl::OutputMode::kNormalisedMotors, 14.8, sat_full);
  const double low = fly(quadctl::OutputMode::kNormalisedMotors, 9.0, sat_low);
  std::printf(
      "normalised motors: 14.8 V %.4f mm (rotor speeds %.4f mm), 9 V %.1f mm with %lld "
      "saturated steps\n",
      full * 1e3, speeds * 1e3, low * 1e3, sat_low);
  EXPECT_NEAR(full, speeds, 1e-3 * speeds);
  EXPECT_EQ(sat_full, sat_speeds);
  EXPECT_GT(sat_low, 100);
  EXPECT_TRUE(!(low < 10 * speeds)) << "a battery below hover cannot track";
  quadctl::FirmwareOutputStage<St> no_battery(St(p, c), p, quadctl::plus_layout(p),
                                              quadctl::OutputMode::kNormalisedMotors,
                                              Vector3<double>::Constant(40.0), curve, 0.0);
  EXPECT_FALSE(no_battery.validation().ok);
  EXPECT_STREQ(no_battery.validation().field, "battery_voltage");
}

}  // namespace
