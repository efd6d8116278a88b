// Every class and struct template under include/quadctl explicitly instantiated for float and
// double (PX4-Matrix's habit): an explicit instantiation compiles every member function, so a
// member that does not compile for one scalar (a double literal where Scalar is meant, an
// Eigen expression of mixed types, ...) fails here instead of in a user's build. Then the
// contract traits: every implementation fulfils its contract, and some non-conforming types are
// rejected (wrong kind, wrong scalar, a member that is not noexcept).
//
// Sizes and parameters: the ones the library uses. CascadeController with each (position law,
// attitude law) pair, and with the layout mixer; CommandFilter with N = 2 (the cascade's roll and
// pitch) and N = 3; SimulationSample and TrackingMetrics::add for both plants' states;
// BacksteppingTerms and ValueRateAccel for the scalar and the 2-vector (and 3-vector) loops.
//
// An explicit instantiation definition may appear only once in a program ([temp.spec]/5): this
// file is the one place; other test files must not add their own.

#include <gtest/gtest.h>

#include <quadctl/quadctl.hpp>

#include <type_traits>

// ---------------------------------------------------------------------------------------------
// control/geometric_controller.hpp, control/flatness.hpp, vehicle/rotor_layout.hpp,
// vehicle/rotor_allocation.hpp
template class quadctl::GeometricController<float>;
template class quadctl::GeometricController<double>;
template class quadctl::GeometricController<float, quadctl::LayoutRotorMixer<float>>;
template class quadctl::GeometricController<double, quadctl::LayoutRotorMixer<double>>;
// vehicle/rotor_mixer.hpp
template class quadctl::PlusRotorMixer<float>;
template class quadctl::PlusRotorMixer<double>;
template class quadctl::LayoutRotorMixer<float>;
template class quadctl::LayoutRotorMixer<double>;
template struct quadctl::GeometricConfig<float>;
template struct quadctl::GeometricConfig<double>;
template struct quadctl::GeometricGains<float>;
template struct quadctl::GeometricGains<double>;
template struct quadctl::FlatAttitude<float>;
template struct quadctl::FlatAttitude<double>;
template struct quadctl::RotorGeometry<float>;
template struct quadctl::RotorGeometry<double>;
template struct quadctl::RotorLayout<float, 4>;
template struct quadctl::RotorLayout<double, 4>;
template struct quadctl::RotorLayout<float, 6>;
template struct quadctl::RotorLayout<double, 6>;
template struct quadctl::RotorLayout<float, 8>;
template struct quadctl::RotorLayout<double, 8>;
template struct quadctl::RotorAllocation<float, 4>;
template struct quadctl::RotorAllocation<double, 4>;
template struct quadctl::RotorAllocation<float, 6>;
template struct quadctl::RotorAllocation<double, 6>;
template struct quadctl::RotorAllocation<float, 8>;
template struct quadctl::RotorAllocation<double, 8>;
template class quadctl::RotorAllocator<float, 4>;
template class quadctl::RotorAllocator<double, 4>;
template class quadctl::RotorAllocator<float, 6>;
template class quadctl::RotorAllocator<double, 6>;
template class quadctl::RotorAllocator<float, 8>;
template class quadctl::RotorAllocator<double, 8>;
template struct quadctl::detail::WrenchFacet<float, 2>;
template struct quadctl::detail::WrenchFacet<double, 2>;
template struct quadctl::detail::WrenchFacet<float, 3>;
template struct quadctl::detail::WrenchFacet<double, 3>;
template struct quadctl::detail::WrenchFacet<float, 4>;
template struct quadctl::detail::WrenchFacet<double, 4>;

// ---------------------------------------------------------------------------------------------
// vehicle/thrust_curve.hpp, control/output/setpoints.hpp
template struct quadctl::ThrustCurve<float>;
template struct quadctl::ThrustCurve<double>;
template struct quadctl::MotorCommands<float, 4>;
template struct quadctl::MotorCommands<double, 4>;
template struct quadctl::MotorCommands<float, 6>;
template struct quadctl::MotorCommands<double, 6>;
template struct quadctl::RateSetpoint<float>;
template struct quadctl::RateSetpoint<double>;
template struct quadctl::AttitudeSetpoint<float>;
template struct quadctl::AttitudeSetpoint<double>;

// ---------------------------------------------------------------------------------------------
// core
// ---------------------------------------------------------------------------------------------
template struct quadctl::SinCos<float>;
template struct quadctl::SinCos<double>;

// ---------------------------------------------------------------------------------------------
// geometry
// ---------------------------------------------------------------------------------------------
template struct quadctl::EulerState<float>;
template struct quadctl::EulerState<double>;
template struct quadctl::EulerTrig<float>;
template struct quadctl::EulerTrig<double>;
template struct quadctl::VehicleState<float>;
template struct quadctl::VehicleState<double>;
template struct quadctl::NedFrdState<float>;
template struct quadctl::NedFrdState<double>;

// ---------------------------------------------------------------------------------------------
// vehicle
// ---------------------------------------------------------------------------------------------
template struct quadctl::QuadrotorParameters<float>;
template struct quadctl::QuadrotorParameters<double>;
template struct quadctl::PlantInput<float>;
template struct quadctl::PlantInput<double>;
template struct quadctl::RotorCommand<float>;
template struct quadctl::RotorCommand<double>;
template struct quadctl::detail::RotorMapCoefficients<float>;
template struct quadctl::detail::RotorMapCoefficients<double>;

// ---------------------------------------------------------------------------------------------
// model
// ---------------------------------------------------------------------------------------------
template struct quadctl::RigidBodyState<float>;
template struct quadctl::RigidBodyState<double>;
template class quadctl::RigidBodyModel<float>;
template class quadctl::RigidBodyModel<double>;
template struct quadctl::detail::PaperModelCoefficients<float>;
template struct quadctl::detail::PaperModelCoefficients<double>;

// ---------------------------------------------------------------------------------------------
// trajectory
// ---------------------------------------------------------------------------------------------
template struct quadctl::TrajectorySample<float>;
template struct quadctl::TrajectorySample<double>;
template struct quadctl::AscendingCircle<float>;
template struct quadctl::AscendingCircle<double>;
template struct quadctl::Hover<float>;
template struct quadctl::Hover<double>;
template struct quadctl::Lissajous<float>;
template struct quadctl::Lissajous<double>;

// ---------------------------------------------------------------------------------------------
// control: building blocks
// ---------------------------------------------------------------------------------------------
template struct quadctl::BacksteppingTerms<float>;
template struct quadctl::BacksteppingTerms<double>;
template struct quadctl::BacksteppingTerms<quadctl::Vector2<float>>;
template struct quadctl::BacksteppingTerms<quadctl::Vector2<double>>;
template struct quadctl::BacksteppingTerms<quadctl::Vector3<float>>;
template struct quadctl::BacksteppingTerms<quadctl::Vector3<double>>;
template struct quadctl::CommandDerivatives<float, float>;
template struct quadctl::CommandDerivatives<double, double>;
template struct quadctl::CommandDerivatives<float, quadctl::Vector2<float>>;
template struct quadctl::CommandDerivatives<double, quadctl::Vector2<double>>;
template struct quadctl::ValueRateAccel<float>;
template struct quadctl::ValueRateAccel<double>;
template struct quadctl::ValueRateAccel<quadctl::Vector2<float>>;
template struct quadctl::ValueRateAccel<quadctl::Vector2<double>>;
template struct quadctl::ValueRateAccel<quadctl::Vector3<float>>;
template struct quadctl::ValueRateAccel<quadctl::Vector3<double>>;
template struct quadctl::ReferenceAttitude<float>;
template struct quadctl::ReferenceAttitude<double>;
template struct quadctl::HorizontalLoopInput<float>;
template struct quadctl::HorizontalLoopInput<double>;
template struct quadctl::HorizontalCommand<float>;
template struct quadctl::HorizontalCommand<double>;
template struct quadctl::AttitudeReference<float>;
template struct quadctl::AttitudeReference<double>;
template struct quadctl::AttitudeCommand<float>;
template struct quadctl::AttitudeCommand<double>;
template struct quadctl::AttitudeTerms<float>;
template struct quadctl::AttitudeTerms<double>;
template struct quadctl::EulerBacksteppingAttitude::Constants<float>;
template struct quadctl::EulerBacksteppingAttitude::Constants<double>;
template struct quadctl::GeometricSo3Attitude::Constants<float>;
template struct quadctl::GeometricSo3Attitude::Constants<double>;
template struct quadctl::ForceSample<float>;
template struct quadctl::ForceSample<double>;
template class quadctl::ForceEstimator<float>;
template class quadctl::ForceEstimator<double>;
template struct quadctl::AngularSample<float>;
template struct quadctl::AngularSample<double>;
template class quadctl::AngularDisturbanceObserver<float>;
template class quadctl::AngularDisturbanceObserver<double>;
template struct quadctl::estimates_thrust_scale<quadctl::StateTransformationLaw>;
template struct quadctl::estimates_thrust_scale<quadctl::SmallAngleLaw>;
template class quadctl::CommandFilter<float, 2>;
template class quadctl::CommandFilter<double, 2>;
template class quadctl::CommandFilter<float, 3>;
template class quadctl::CommandFilter<double, 3>;

// ---------------------------------------------------------------------------------------------
// control: configurations, output, controllers
// ---------------------------------------------------------------------------------------------
template struct quadctl::BacksteppingGains<float>;
template struct quadctl::BacksteppingGains<double>;
template struct quadctl::PdGains<float>;
template struct quadctl::PdGains<double>;
template struct quadctl::ControllerLimits<float>;
template struct quadctl::ControllerLimits<double>;
template struct quadctl::EstimationConfig<float>;
template struct quadctl::EstimationConfig<double>;
template struct quadctl::ControllerConfig<float>;
template struct quadctl::ControllerConfig<double>;
template struct quadctl::TrackingErrors<float>;
template struct quadctl::TrackingErrors<double>;
template struct quadctl::ControlOutput<float>;
template struct quadctl::ControlOutput<double>;
// Every (position law, attitude law) pair.
template class quadctl::CascadeController<float, quadctl::StateTransformationLaw,
                                          quadctl::EulerBacksteppingAttitude>;
template class quadctl::CascadeController<double, quadctl::StateTransformationLaw,
                                          quadctl::EulerBacksteppingAttitude>;
template class quadctl::CascadeController<float, quadctl::StateTransformationLaw,
                                          quadctl::GeometricSo3Attitude>;
template class quadctl::CascadeController<double, quadctl::StateTransformationLaw,
                                          quadctl::GeometricSo3Attitude>;
template class quadctl::CascadeController<float, quadctl::SmallAngleLaw,
                                          quadctl::EulerBacksteppingAttitude>;
template class quadctl::CascadeController<double, quadctl::SmallAngleLaw,
                                          quadctl::EulerBacksteppingAttitude>;
template class quadctl::CascadeController<float, quadctl::SmallAngleLaw,
                                          quadctl::GeometricSo3Attitude>;
template class quadctl::CascadeController<double, quadctl::SmallAngleLaw,
                                          quadctl::GeometricSo3Attitude>;
// The layout mixer (X frames), with each position law.
template class quadctl::CascadeController<float, quadctl::StateTransformationLaw,
                                          quadctl::EulerBacksteppingAttitude,
                                          quadctl::LayoutRotorMixer<float>>;
template class quadctl::CascadeController<double, quadctl::StateTransformationLaw,
                                          quadctl::EulerBacksteppingAttitude,
                                          quadctl::LayoutRotorMixer<double>>;
template class quadctl::CascadeController<double, quadctl::SmallAngleLaw,
                                          quadctl::EulerBacksteppingAttitude,
                                          quadctl::LayoutRotorMixer<double>>;

// ---------------------------------------------------------------------------------------------
// simulation
// ---------------------------------------------------------------------------------------------
template struct quadctl::SimulationConfig<float>;
template struct quadctl::SimulationConfig<double>;
template struct quadctl::SimulationSample<float, quadctl::EulerState<float>>;
template struct quadctl::SimulationSample<double, quadctl::EulerState<double>>;
template struct quadctl::SimulationSample<float, quadctl::RigidBodyState<float>>;
template struct quadctl::SimulationSample<double, quadctl::RigidBodyState<double>>;
template struct quadctl::SimulationResult<float>;
template struct quadctl::SimulationResult<double>;
template struct quadctl::TrackingSummary<float>;
template struct quadctl::TrackingSummary<double>;
template class quadctl::TrackingMetrics<float>;
template class quadctl::TrackingMetrics<double>;
// add() is a member template: not part of the class's explicit instantiation.
template void quadctl::TrackingMetrics<float>::add<quadctl::EulerState<float>>(
    const quadctl::SimulationSample<float, quadctl::EulerState<float>>&) noexcept;
template void quadctl::TrackingMetrics<double>::add<quadctl::EulerState<double>>(
    const quadctl::SimulationSample<double, quadctl::EulerState<double>>&) noexcept;
template void quadctl::TrackingMetrics<float>::add<quadctl::RigidBodyState<float>>(
    const quadctl::SimulationSample<float, quadctl::RigidBodyState<float>>&) noexcept;
template void quadctl::TrackingMetrics<double>::add<quadctl::RigidBodyState<double>>(
    const quadctl::SimulationSample<double, quadctl::RigidBodyState<double>>&) noexcept;
// Faults (simulation/faults.hpp).
template struct quadctl::ParameterErrors<float>;
template struct quadctl::ParameterErrors<double>;
template struct quadctl::ExternalDisturbance<float>;
template struct quadctl::ExternalDisturbance<double>;
template struct quadctl::MotorDynamics<float>;
template struct quadctl::MotorDynamics<double>;
template struct quadctl::SensorNoise<float>;
template struct quadctl::SensorNoise<double>;
template struct quadctl::FaultConfig<float>;
template struct quadctl::FaultConfig<double>;
template class quadctl::MotorLag<float>;
template class quadctl::MotorLag<double>;
template class quadctl::CommandDelay<float>;
template class quadctl::CommandDelay<double>;
template class quadctl::GaussianGenerator<float>;
template class quadctl::GaussianGenerator<double>;
template class quadctl::SensorCorruption<float>;
template class quadctl::SensorCorruption<double>;

// ---------------------------------------------------------------------------------------------
// paper
// ---------------------------------------------------------------------------------------------
template class quadctl::PaperModel<float>;
template class quadctl::PaperModel<double>;
template struct quadctl::PaperScenario<float>;
template struct quadctl::PaperScenario<double>;

// ---------------------------------------------------------------------------------------------
// The contract traits.
// ---------------------------------------------------------------------------------------------
namespace {

using quadctl::is_attitude_law;
using quadctl::is_controller;
using quadctl::is_plant;
using quadctl::is_position_law;
using quadctl::is_trajectory;

template <class S>
constexpr bool every_implementation_conforms() {
  return is_position_law<quadctl::StateTransformationLaw, S>::value &&
         is_position_law<quadctl::SmallAngleLaw, S>::value &&
         is_attitude_law<quadctl::EulerBacksteppingAttitude, S>::value &&
         is_attitude_law<quadctl::GeometricSo3Attitude, S>::value &&
         is_controller<quadctl::StateTransformationController<S>, S>::value &&
         is_controller<quadctl::StateTransformationSo3Controller<S>, S>::value &&
         is_controller<quadctl::SmallAnglePdController<S>, S>::value &&
         is_controller<
             quadctl::CascadeController<S, quadctl::SmallAngleLaw, quadctl::GeometricSo3Attitude>,
             S>::value &&
         is_controller<quadctl::GeometricController<S>, S>::value &&
         is_controller<quadctl::GeometricController<S, quadctl::LayoutRotorMixer<S>>, S>::value &&
         is_controller<quadctl::StateTransformationController<S, quadctl::LayoutRotorMixer<S>>,
                       S>::value &&
         quadctl::is_rotor_mixer<quadctl::PlusRotorMixer<S>, S>::value &&
         quadctl::is_rotor_mixer<quadctl::LayoutRotorMixer<S>, S>::value &&
         is_plant<quadctl::RigidBodyModel<S>, S>::value &&
         is_plant<quadctl::PaperModel<S>, S>::value &&
         is_trajectory<quadctl::AscendingCircle<S>, S>::value &&
         is_trajectory<quadctl::Hover<S>, S>::value &&
         is_trajectory<quadctl::Lissajous<S>, S>::value;
}
static_assert(every_implementation_conforms<float>(), "an implementation fails its contract");
static_assert(every_implementation_conforms<double>(), "an implementation fails its contract");

// Each trait on its own, so that a failure names the type.
static_assert(is_position_law<quadctl::StateTransformationLaw, double>::value, "");
static_assert(is_position_law<quadctl::SmallAngleLaw, float>::value, "");
static_assert(is_attitude_law<quadctl::EulerBacksteppingAttitude, double>::value, "");
static_assert(is_attitude_law<quadctl::GeometricSo3Attitude, float>::value, "");
static_assert(is_controller<quadctl::StateTransformationControllerd, double>::value, "");
static_assert(is_controller<quadctl::StateTransformationControllerf, float>::value, "");
static_assert(is_controller<quadctl::StateTransformationSo3Controllerd, double>::value, "");
static_assert(is_controller<quadctl::StateTransformationSo3Controllerf, float>::value, "");
static_assert(is_controller<quadctl::SmallAnglePdControllerd, double>::value, "");
static_assert(is_controller<quadctl::SmallAnglePdControllerf, float>::value, "");
static_assert(is_controller<quadctl::GeometricControllerd, double>::value, "");
static_assert(is_controller<quadctl::GeometricControllerf, float>::value, "");
static_assert(is_plant<quadctl::RigidBodyModeld, double>::value, "");
static_assert(is_plant<quadctl::RigidBodyModelf, float>::value, "");
static_assert(is_plant<quadctl::PaperModeld, double>::value, "");
static_assert(is_plant<quadctl::PaperModelf, float>::value, "");
static_assert(is_trajectory<quadctl::AscendingCircled, double>::value, "");
static_assert(is_trajectory<quadctl::Hoverf, float>::value, "");
static_assert(is_trajectory<quadctl::Lissajousd, double>::value, "");

// Types of the wrong kind.
static_assert(!is_plant<quadctl::Hover<double>, double>::value, "a trajectory is no plant");
static_assert(!is_plant<quadctl::GeometricController<double>, double>::value, "");
static_assert(!is_plant<int, double>::value, "");
static_assert(!is_position_law<quadctl::EulerBacksteppingAttitude, double>::value,
              "an attitude law is no position law");
static_assert(!is_position_law<quadctl::GeometricSo3Attitude, float>::value, "");
static_assert(!is_attitude_law<quadctl::StateTransformationLaw, double>::value,
              "a position law is no attitude law");
static_assert(!is_attitude_law<quadctl::SmallAngleLaw, float>::value, "");
static_assert(!is_controller<quadctl::RigidBodyModel<double>, double>::value, "");
static_assert(!is_controller<quadctl::Lissajous<double>, double>::value, "");
static_assert(!is_controller<int, double>::value, "");
static_assert(!is_trajectory<int, double>::value, "");
static_assert(!is_trajectory<quadctl::RigidBodyModel<double>, double>::value, "");
static_assert(!is_trajectory<quadctl::ControllerConfig<double>, double>::value, "");

// The right kind for the other scalar.
static_assert(!is_controller<quadctl::GeometricController<float>, double>::value, "");
static_assert(!is_controller<quadctl::StateTransformationController<double>, float>::value, "");
static_assert(!is_plant<quadctl::RigidBodyModel<float>, double>::value, "");
static_assert(!is_plant<quadctl::PaperModel<double>, float>::value, "");
// sample(double) converts to float, but the sample is TrajectorySample<float>.
static_assert(!is_trajectory<quadctl::AscendingCircle<float>, double>::value, "");

// Everything right but one member's noexcept, or one member missing. Declared only: the traits
// look at declarations in unevaluated contexts.
struct ThrowingController {
  quadctl::Status step(const quadctl::EulerState<double>&, const quadctl::TrajectorySample<double>&,
                       quadctl::ControlOutput<double>&);  // not noexcept
  quadctl::Status step(const quadctl::VehicleState<double>&,
                       const quadctl::TrajectorySample<double>&,
                       quadctl::ControlOutput<double>&) noexcept;
  void reset() noexcept;
  double control_period() const noexcept;
  quadctl::Validation validation() const noexcept;
  static const char* name() noexcept;
};
static_assert(!is_controller<ThrowingController, double>::value, "step must be noexcept");

struct ControllerWithoutReset {
  quadctl::Status step(const quadctl::EulerState<double>&, const quadctl::TrajectorySample<double>&,
                       quadctl::ControlOutput<double>&) noexcept;
  quadctl::Status step(const quadctl::VehicleState<double>&,
                       const quadctl::TrajectorySample<double>&,
                       quadctl::ControlOutput<double>&) noexcept;
  double control_period() const noexcept;
  quadctl::Validation validation() const noexcept;
  static const char* name() noexcept;
};
static_assert(!is_controller<ControllerWithoutReset, double>::value, "reset() is required");

struct ThrowingTrajectory {
  quadctl::TrajectorySample<double> sample(double t) const;  // not noexcept
};
static_assert(!is_trajectory<ThrowingTrajectory, double>::value, "sample must be noexcept");

struct MutableTrajectory {
  quadctl::TrajectorySample<double> sample(double t) noexcept;  // not const
};
static_assert(!is_trajectory<MutableTrajectory, double>::value, "sample must be const");

struct PlantWithoutDomain {
  using State = quadctl::EulerState<double>;
  State derivative(const State&, const quadctl::PlantInput<double>&) const noexcept;
  const quadctl::QuadrotorParameters<double>& parameters() const noexcept;
  static quadctl::EulerState<double> to_euler_state(const State&) noexcept;
  static State from_euler_state(const quadctl::EulerState<double>&) noexcept;
};
static_assert(!is_plant<PlantWithoutDomain, double>::value, "in_domain() is required");

struct PositionLawWithoutName {
  static constexpr bool kCompensatesTilt = false;
  template <class S>
  static quadctl::HorizontalCommand<S> horizontal_command(
      const quadctl::ControllerConfig<S>&, const quadctl::HorizontalLoopInput<S>&) noexcept;
  template <class S>
  static quadctl::ReferenceAttitude<S> reference(
      const quadctl::ValueRateAccel<quadctl::Vector2<S>>&, const quadctl::ValueRateAccel<S>&,
      const quadctl::ValueRateAccel<S>&, S, S, S, S, S) noexcept;
  template <class S>
  static S thrust(S, S, S) noexcept;
};
static_assert(!is_position_law<PositionLawWithoutName, double>::value, "kName is required");

}  // namespace

// The file's point is at compile time; one test so that it shows in the test list.
TEST(ExplicitInstantiation, EveryClassTemplateCompilesForFloatAndDouble) {
  EXPECT_TRUE(every_implementation_conforms<float>());
  EXPECT_TRUE(every_implementation_conforms<double>());
  EXPECT_FALSE((is_plant<quadctl::Hover<double>, double>::value));
}
