/// @file
/// The contracts of the controllers' extension points, written down and checked by traits:
/// PositionLaw and AttitudeLaw (policies of CascadeController) and Controller (what simulate(),
/// the examples and the conformance test use). A new implementation static_asserts its trait
/// and instantiates the conformance test of tests/conformance/ in one line.
///
/// PositionLaw, for scalar type S: a type L with
/// - `L::kName` (const char*) and `L::kCompensatesTilt` (bool: u1 is divided by cos φ cos θ);
/// - `static horizontal_command(config, loop) noexcept -> HorizontalCommand<S>` for a
///   `const ControllerConfig<S>&` and a `const HorizontalLoopInput<S>&`: the commanded horizontal
///   acceleration with its first two time derivatives per `ControllerConfig::derivatives`, and the
///   loop's errors;
/// - `static reference(a, collective, yaw, sin_yaw, cos_yaw, g, max_tilt, tan_max_tilt)` noexcept,
///   returning `ReferenceAttitude<S>`: reference roll and pitch with their derivatives, the tilt
///   limit applied (kReferenceTiltLimited), finite for every finite input with ũ1 > 0;
/// - `static thrust(m, ũ1, cos φ cos θ) noexcept -> S`: the collective thrust [N].
///
/// AttitudeLaw, for scalar type S: a type L with
/// - `L::kName` (const char*);
/// - `L::Constants<S>`, constructible from `QuadrotorParameters<S>` and `ControllerConfig<S>`:
///   the per-configuration constants (no division per step);
/// - `static torque(config, constants, params, x, trig, ref, yaw, omega_r)` noexcept, returning
///   `AttitudeCommand<S>` for an `EulerState<S>` x, its `EulerTrig<S>`, an
///   `AttitudeReference<S>`, the yaw loop's `BacksteppingTerms<S>` and Ωr: the body torque and
///   the law's errors, finite for every finite input.
///
/// Controller, for scalar type S: a type C with
/// - `step(x, ref, out) noexcept -> Status` for an `EulerState<S>` x, a `TrajectorySample<S>`
///   ref and a `ControlOutput<S>&` out, and the same from a `VehicleState<S>`: always a finite
///   output;
/// - `reset() noexcept`, `control_period() const noexcept -> S` (the one cycle time),
///   `validation() const noexcept -> Validation`, `static name() -> const char*`.
#pragma once

#include "quadctl/control/attitude/attitude_command.hpp"
#include "quadctl/control/backstepping_step.hpp"
#include "quadctl/control/control_output.hpp"
#include "quadctl/control/controller_config.hpp"
#include "quadctl/control/position/position_command.hpp"
#include "quadctl/control/reference_attitude.hpp"
#include "quadctl/core/status.hpp"
#include "quadctl/core/type_traits.hpp"
#include "quadctl/core/validation.hpp"
#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/geometry/rotation.hpp"
#include "quadctl/geometry/vehicle_state.hpp"
#include "quadctl/trajectory/trajectory_sample.hpp"
#include "quadctl/vehicle/parameters.hpp"

#include <type_traits>
#include <utility>

namespace quadctl {
namespace detail {

template <class T>
using name_member_t = decltype(T::kName);
template <class T>
using compensates_tilt_t = decltype(T::kCompensatesTilt);

template <class L, class S>
using horizontal_command_t = decltype(L::horizontal_command(
    std::declval<const ControllerConfig<S>&>(), std::declval<const HorizontalLoopInput<S>&>()));
template <class L, class S>
using position_reference_t = decltype(L::reference(
    std::declval<const ValueRateAccel<Vector2<S>>&>(), std::declval<const ValueRateAccel<S>&>(),
    std::declval<const ValueRateAccel<S>&>(), S(), S(), S(), S(), S()));
template <class L, class S>
using position_thrust_t = decltype(L::thrust(S(), S(), S()));

template <class L, class S>
constexpr bool check_position_law() noexcept {
  if constexpr (detected_exact<const char* const, name_member_t, L>() &&
                detected_exact<const bool, compensates_tilt_t, L>() &&
                detected_exact<HorizontalCommand<S>, horizontal_command_t, L, S>() &&
                detected_exact<ReferenceAttitude<S>, position_reference_t, L, S>() &&
                detected_exact<S, position_thrust_t, L, S>()) {
    return noexcept(L::horizontal_command(
        std::declval<const ControllerConfig<S>&>(),
        std::declval<const HorizontalLoopInput<
            S>&>()))&& noexcept(L::reference(std::declval<const ValueRateAccel<Vector2<S>>&>(),
                                             std::declval<const ValueRateAccel<S>&>(),
                                             std::declval<const ValueRateAccel<S>&>(), S(), S(),
                                             S(), S(), S()))&& noexcept(L::thrust(S(), S(), S()));
  } else {
    return false;
  }
}

template <class L, class S>
using attitude_constants_t = typename L::template Constants<S>;
template <class L, class S>
using attitude_torque_t = decltype(L::torque(
    std::declval<const ControllerConfig<S>&>(),
    std::declval<const typename L::template Constants<S>&>(),
    std::declval<const QuadrotorParameters<S>&>(), std::declval<const EulerState<S>&>(),
    std::declval<const EulerTrig<S>&>(), std::declval<const AttitudeReference<S>&>(),
    std::declval<const BacksteppingTerms<S>&>(), S()));

template <class L, class S>
constexpr bool check_attitude_law() noexcept {
  if constexpr (detected_exact<const char* const, name_member_t, L>() &&
                is_detected<attitude_constants_t, L, S>::value) {
    if constexpr (std::is_constructible<typename L::template Constants<S>,
                                        const QuadrotorParameters<S>&,
                                        const ControllerConfig<S>&>::value &&
                  detected_exact<AttitudeCommand<S>, attitude_torque_t, L, S>()) {
      return noexcept(L::torque(
          std::declval<const ControllerConfig<S>&>(),
          std::declval<const typename L::template Constants<S>&>(),
          std::declval<const QuadrotorParameters<S>&>(), std::declval<const EulerState<S>&>(),
          std::declval<const EulerTrig<S>&>(), std::declval<const AttitudeReference<S>&>(),
          std::declval<const BacksteppingTerms<S>&>(), S()));
    } else {
      return false;
    }
  } else {
    return false;
  }
}

template <class C, class S>
using step_euler_t = decltype(std::declval<C&>().step(std::declval<const EulerState<S>&>(),
                                                      std::declval<const TrajectorySample<S>&>(),
                                                      std::declval<ControlOutput<S>&>()));
template <class C, class S>
using step_vehicle_t = decltype(std::declval<C&>().step(std::declval<const VehicleState<S>&>(),
                                                        std::declval<const TrajectorySample<S>&>(),
                                                        std::declval<ControlOutput<S>&>()));
template <class C>
using reset_t = decltype(std::declval<C&>().reset());
template <class C>
using control_period_t = decltype(std::declval<const C&>().control_period());
template <class C>
using validation_t = decltype(std::declval<const C&>().validation());
template <class C>
using controller_name_t = decltype(C::name());

template <class C, class S>
constexpr bool check_controller() noexcept {
  if constexpr (detected_exact<Status, step_euler_t, C, S>() &&
                detected_exact<Status, step_vehicle_t, C, S>() &&
                detected_exact<void, reset_t, C>() && detected_exact<S, control_period_t, C>() &&
                detected_exact<Validation, validation_t, C>() &&
                detected_exact<const char*, controller_name_t, C>()) {
    return noexcept(std::declval<C&>().step(
        std::declval<const EulerState<S>&>(), std::declval<const TrajectorySample<S>&>(),
        std::declval<ControlOutput<
            S>&>()))&& noexcept(std::declval<C&>()
                                    .step(
                                        std::declval<const VehicleState<S>&>(),
                                        std::declval<const TrajectorySample<S>&>(),
                                        std::declval<ControlOutput<
                                            S>&>()))&& noexcept(std::declval<C&>()
                                                                    .reset())&& noexcept(std::
                                                                                             declval<
                                                                                                 const C&>()
                                                                                                 .control_period());
  } else {
    return false;
  }
}

}  // namespace detail

/// True when L fulfils the PositionLaw contract for scalar S.
template <class L, class S>
struct is_position_law : std::integral_constant<bool, detail::check_position_law<L, S>()> {};
/// True when L fulfils the AttitudeLaw contract for scalar S.
template <class L, class S>
struct is_attitude_law : std::integral_constant<bool, detail::check_attitude_law<L, S>()> {};
/// True when C fulfils the Controller contract for scalar S.
template <class C, class S>
struct is_controller : std::integral_constant<bool, detail::check_controller<C, S>()> {};

}  // namespace quadctl
