/// @file
/// Closed-loop simulation: a controller sampled every control period with zero-order hold,
/// the plant integrated by RK4 in sub-steps, samples streamed to an observer.
///
/// Frame and convention block: as the models (world E, z up, ZYX Euler, SI units).
/// Timing: period k covers [t_k, t_{k+1}], t_k = k·dt. The controller runs at t_k on the
/// plant state and the reference at t_k; its rotor speeds are held over the period; the
/// observer then gets the sample at t_{k+1} (state and reference at t_{k+1}, with the
/// inputs that were held over the period). Memory does not depend on the duration.
/// With a FaultConfig (simulation/faults.hpp, whose convention block gives the timing of each
/// fault) the controller sees the measured state at t_k, its command reaches the rotors N
/// periods late through first-order motor dynamics, and the wind, gust, drag and torque act at
/// every RK4 stage. Without one (or with the default FaultConfig, which injects nothing) the
/// results are bit for bit those of the loop above.
#pragma once

#include "quadctl/control/control_output.hpp"
#include "quadctl/control/controller_concepts.hpp"
#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/integration/rk4.hpp"
#include "quadctl/model/plant_concept.hpp"
#include "quadctl/simulation/faults.hpp"
#include "quadctl/trajectory/trajectory_concept.hpp"
#include "quadctl/trajectory/trajectory_sample.hpp"
#include "quadctl/vehicle/rotor_layout.hpp"
#include "quadctl/vehicle/rotor_map.hpp"

#include <cmath>
#include <cstdint>
#include <utility>

namespace quadctl {

/// Timing of a run.
template <class Scalar>
struct SimulationConfig {
  Scalar duration = Scalar(20);          ///< [s]
  Scalar control_period = Scalar(0.01);  ///< dt [s]; the paper's sampling time
  /// RK4 steps per control period (≥ 1). Default 1: on circle2160 the metrics agree to 7
  /// digits for 1, 2, 4, 10 and 50 sub-steps (attitude poles at 12 rad/s, h·λ = 0.12).
  int substeps = 1;
  /// The vehicle's rotor frame: the plant turns the rotor speeds it is given into thrust and
  /// torques through this layout, built from the plant's parameters (plus_layout: the
  /// closed-form map of vehicle/rotor_map.hpp, bit for bit as before; x_layout). The
  /// controller's mixer must be of the same frame (LayoutRotorMixer with x_layout for kX).
  QuadrotorFrame rotor_frame = QuadrotorFrame::kPlus;

  /// Number of control periods: round(duration / dt), at least 1.
  std::int64_t periods() const noexcept {
    const Scalar n = std::round(duration / control_period);
    return n < Scalar(1) ? std::int64_t{1} : static_cast<std::int64_t>(n);
  }
};

/// Checks the timing: duration and dt positive and finite, dt ≤ duration, substeps ≥ 1.
template <class Scalar>
Validation validate(const SimulationConfig<Scalar>& c) noexcept {
  if (!is_positive_finite(c.duration))
    return Validation::fail("duration", "must be positive and finite");
  if (!is_positive_finite(c.control_period))
    return Validation::fail("control_period", "must be positive and finite");
  if (c.control_period > c.duration)
    return Validation::fail("control_period", "must not exceed duration");
  if (c.substeps < 1) return Validation::fail("substeps", "must be at least 1");
  if (c.rotor_frame != QuadrotorFrame::kPlus && c.rotor_frame != QuadrotorFrame::kX)
    return Validation::fail("rotor_frame", "is not a QuadrotorFrame");
  if (c.duration / c.control_period > Scalar(1e12))
    return Validation::fail("control_period", "gives more than 1e12 periods");
  return Validation::pass();
}

/// How a run ended.
enum class SimulationStatus {
  kCompleted,          ///< every period ran
  kInvalidConfig,      ///< validate(SimulationConfig) failed; nothing ran
  kNonFiniteState,     ///< the plant state became NaN or Inf
  kLeftDomain,         ///< |φ| or |θ| reached π/2 (Assumption 1; the Euler form breaks)
  kStoppedByObserver,  ///< the observer returned false
  /// The controller's control_period() differs from SimulationConfig::control_period; nothing
  /// ran (a filter discretised for one period must not be stepped at another).
  kControlPeriodMismatch,
  kInvalidFaults,  ///< validate(FaultConfig) failed; nothing ran
};

constexpr const char* to_string(SimulationStatus s) noexcept {
  switch (s) {
    case SimulationStatus::kCompleted:
      return "completed";
    case SimulationStatus::kInvalidConfig:
      return "invalid simulation configuration";
    case SimulationStatus::kNonFiniteState:
      return "the state became non-finite";
    case SimulationStatus::kLeftDomain:
      return "roll or pitch reached 90 degrees (Assumption 1)";
    case SimulationStatus::kStoppedByObserver:
      return "stopped by the observer";
    case SimulationStatus::kControlPeriodMismatch:
      return "the controller's control period differs from the simulation's";
    case SimulationStatus::kInvalidFaults:
      return "invalid fault configuration";
  }
  return "unknown";
}

/// What the observer receives after each control period.
template <class Scalar, class PlantState>
struct SimulationSample {
  std::int64_t period = 0;                    ///< k + 1 (1-based count of completed periods)
  Scalar time = Scalar(0);                    ///< t_{k+1} [s]
  const PlantState* plant_state = nullptr;    ///< plant state at t_{k+1}
  const EulerState<Scalar>* state = nullptr;  ///< the same in the Euler state form
  const TrajectorySample<Scalar>* reference = nullptr;  ///< reference at t_{k+1}
  /// The controller's step at t_k (its rotor speeds are held over the period without latency;
  /// see rotor_command).
  const ControlOutput<Scalar>* control = nullptr;
  /// The state the controller saw at t_k (with sensor noise and bias; the true state at t_k
  /// without them).
  const EulerState<Scalar>* measured_state = nullptr;
  /// Rotor speeds commanded to the motors over the period [rad/s]: the controller's command of
  /// N periods before (latency N; `control->rotor_speed` when N = 0).
  const Vector4<Scalar>* rotor_command = nullptr;
  /// Rotor speeds actually applied at t_{k+1} [rad/s] (after the motor dynamics; equal to
  /// *rotor_command with ideal motors).
  const Vector4<Scalar>* rotor_speed = nullptr;
};

/// Outcome of a run.
template <class Scalar>
struct SimulationResult {
  SimulationStatus status = SimulationStatus::kCompleted;
  std::int64_t periods_run = 0;  ///< completed control periods
  Scalar end_time = Scalar(0);   ///< time of the last valid state [s]
};

/// Observer that ignores every sample.
struct NullObserver {
  template <class Sample>
  bool operator()(const Sample& /*s*/) const noexcept {
    return true;
  }
};

/// Runs the loop with faults injected (simulation/faults.hpp). `Plant`, `Controller` and
/// `Trajectory` fulfil their contracts (is_plant, is_controller, is_trajectory; checked at
/// compile time); the controller's control_period() must equal config.control_period (the one
/// cycle time). `Observer` is callable with a SimulationSample and returns bool (false stops the
/// run). The state passed in is updated to the last valid state. An invalid `config` gives
/// kInvalidConfig, an invalid `faults` kInvalidFaults (nothing runs in either case).
/// Per period k: the controller sees SensorCorruption::apply(true state at t_k); its rotor
/// speeds pass the delay line of faults.latency_periods; the motors follow the delayed command
/// (MotorLag); every RK4 stage at time τ gets the wrench of the speeds Ω(τ) through the layout
/// of config.rotor_frame with the plant's parameters, the wind and gust force at τ plus the drag
/// of the stage state, and the body torque.
template <class Scalar, class Plant, class Controller, class Trajectory, class Observer>
SimulationResult<Scalar> simulate(const Plant& plant, Controller& controller,
                                  const Trajectory& trajectory, typename Plant::State& state,
                                  const SimulationConfig<Scalar>& config,
                                  const FaultConfig<Scalar>& faults, Observer&& observer) noexcept {
  static_assert(is_plant<Plant, Scalar>::value,
                "Plant does not fulfil the Plant contract (model/plant_concept.hpp)");
  static_assert(
      is_controller<Controller, Scalar>::value,
      "Controller does not fulfil the Controller contract (control/controller_concepts.hpp)");
  static_assert(
      is_trajectory<Trajectory, Scalar>::value,
      "Trajectory does not fulfil the Trajectory contract (trajectory/trajectory_concept.hpp)");
  using State = typename Plant::State;
  SimulationResult<Scalar> result;
  if (!validate(config).ok) {
    result.status = SimulationStatus::kInvalidConfig;
    return result;
  }
  if (!validate(faults).ok) {
    result.status = SimulationStatus::kInvalidFaults;
    return result;
  }
  if (!(controller.control_period() == config.control_period)) {
    result.status = SimulationStatus::kControlPeriodMismatch;
    return result;
  }
  const std::int64_t n = config.periods();
  const Scalar dt = config.control_period;
  const QuadrotorParameters<Scalar>& params = plant.parameters();
  const ExternalDisturbance<Scalar>& disturbance = faults.disturbance;
  const Vector3<Scalar>& drag = faults.linear_drag;
  SensorCorruption<Scalar> sensors(faults.sensor);
  CommandDelay<Scalar> delay(faults.latency_periods);
  MotorLag<Scalar> motors(faults.motors);
  const bool lag = motors.enabled();
  const bool gust = !disturbance.gust_peak_force.isZero(Scalar(0));
  const bool dragged = !drag.isZero(Scalar(0));
  // Only these make the plant's input vary within a period; otherwise it is formed once.
  const bool per_stage = lag || gust || dragged;
  // The plant's rotors: E and the spins of the X layout once; "+" keeps its closed form.
  const bool plus_frame = config.rotor_frame == QuadrotorFrame::kPlus;
  const RotorLayout<Scalar, 4> layout = quadrotor_layout(params, config.rotor_frame);
  const Eigen::Matrix<Scalar, 4, 4> effectiveness = layout.effectiveness();
  const Vector4<Scalar> spin = layout.spin();
  const auto rotor_input = [&](const Vector4<Scalar>& speed) noexcept {
    if (plus_frame) return rotor_speeds_to_input(params, speed);
    PlantInput<Scalar> in;
    in.u = effectiveness * speed.cwiseProduct(speed);
    in.omega_r = spin.dot(speed);
    return in;
  };
  ControlOutput<Scalar> control;
  for (std::int64_t k = 0; k < n; ++k) {
    const Scalar t = static_cast<Scalar>(k) * dt;
    const EulerState<Scalar> euler_state = Plant::to_euler_state(state);
    const EulerState<Scalar> measured = sensors.apply(euler_state);
    const TrajectorySample<Scalar> ref = trajectory.sample(t);
    controller.step(measured, ref, control);
    const Vector4<Scalar> command = delay.push(control.rotor_speed);
    motors.begin_period(command);
    PlantInput<Scalar> input = rotor_input(command);
    input.external_force = disturbance.wind_force;
    input.external_torque = disturbance.body_torque;
    const auto f = [&](Scalar tau, const State& s) noexcept {
      if (!per_stage) return plant.derivative(s, input);
      PlantInput<Scalar> in = lag ? rotor_input(motors.speed_at(tau - t)) : input;
      in.external_force = disturbance_force(disturbance, tau);
      if (dragged) {
        in.external_force += linear_drag_force(drag, Plant::to_euler_state(s).velocity);
      }
      in.external_torque = disturbance.body_torque;
      return plant.derivative(s, in);
    };
    const State next = rk4_integrate(f, t, state, dt, config.substeps);
    if (!next.is_finite()) {
      result.status = SimulationStatus::kNonFiniteState;
      return result;
    }
    if (!Plant::in_domain(next)) {
      result.status = SimulationStatus::kLeftDomain;
      return result;
    }
    state = next;
    if (lag) motors.end_period(dt);
    const Vector4<Scalar> applied = lag ? motors.speed() : command;
    result.periods_run = k + 1;
    result.end_time = static_cast<Scalar>(k + 1) * dt;
    const EulerState<Scalar> euler_next = Plant::to_euler_state(state);
    const TrajectorySample<Scalar> ref_next = trajectory.sample(result.end_time);
    const SimulationSample<Scalar, State> sample{k + 1,       result.end_time, &state,
                                                 &euler_next, &ref_next,       &control,
                                                 &measured,   &command,        &applied};
    if (!observer(sample)) {
      result.status = SimulationStatus::kStoppedByObserver;
      return result;
    }
  }
  return result;
}

/// Runs the loop without faults: the same as simulate() with the default FaultConfig, whose
/// results are bit for bit those of the plain loop (controller on the true state, rotor speeds
/// held over the period, no external force). See the overload above for the contract.
template <class Scalar, class Plant, class Controller, class Trajectory, class Observer>
SimulationResult<Scalar> simulate(const Plant& plant, Controller& controller,
                                  const Trajectory& trajectory, typename Plant::State& state,
                                  const SimulationConfig<Scalar>& config,
                                  Observer&& observer) noexcept {
  return simulate(plant, controller, trajectory, state, config, FaultConfig<Scalar>{},
                  std::forward<Observer>(observer));
}

}  // namespace quadctl
