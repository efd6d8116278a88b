/// @file
/// Runs one circle-tracking scenario with a controller and plant chosen at run time, and
/// streams each control period to an optional CSV sink. Shared by the examples.
#pragma once

#include <quadctl/quadctl.hpp>

#include <array>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <type_traits>
#include <utility>

namespace quadctl_examples {

/// Which controller: the paper's two cascades, or the geometric SE(3) peer.
enum class ControllerKind {
  kStateTransformation,
  kSmallAnglePd,
  kGeometric,
  kStateTransformationSo3
};
/// Which plant.
enum class ModelKind { kPaper, kRigidBody };

inline const char* to_string(ControllerKind c) {
  switch (c) {
    case ControllerKind::kStateTransformation:
      return "st-backstepping";
    case ControllerKind::kSmallAnglePd:
      return "saa-pd";
    case ControllerKind::kGeometric:
      return "geometric";
    case ControllerKind::kStateTransformationSo3:
      return "st-so3";
  }
  return "unknown";
}
inline const char* to_string(ModelKind m) {
  return m == ModelKind::kPaper ? "paper" : "rigid-body";
}
inline const char* to_string(quadctl::ReferenceDerivatives d) {
  switch (d) {
    case quadctl::ReferenceDerivatives::kAnalytic:
      return "analytic";
    case quadctl::ReferenceDerivatives::kCommandFilter:
      return "command-filter";
    case quadctl::ReferenceDerivatives::kNone:
      return "none";
    case quadctl::ReferenceDerivatives::kFlatness:
      return "flatness";
  }
  return "unknown";
}
inline const char* to_string(quadctl::TorqueMapping t) {
  return t == quadctl::TorqueMapping::kPaperModel ? "paper" : "rigid-body";
}

/// The ascending circle of the paper's comparison plus timing. Defaults: circle2160.
struct Scenario {
  double degrees = 2160.0;
  double duration = 20.0;   ///< [s]
  double radius = 1.0;      ///< [m]
  double climb_rate = 0.1;  ///< [m/s]
  double yaw_rate = 0.0;    ///< [rad/s]
  double dt = 0.01;         ///< control period [s]
  int substeps = 1;         ///< RK4 sub-steps per period
};

/// The plant that is not the controller's model, and the sensors (docs/cli.md §2; every default
/// is "no fault"). The controller always gets the nominal parameters.
struct FaultOptions {
  double mass_error = 0.0;     ///< F: the plant's mass is (1 + F) × nominal
  double inertia_error = 0.0;  ///< F: the plant's I_xx, I_yy, I_zz are (1 + F) × nominal
  std::array<double, 3> wind{{0.0, 0.0, 0.0}};  ///< constant force [N], world frame
  /// S: sensor noise σ = S × (1 cm, 2 cm/s, 0.5°, 0.05 rad/s) on position, velocity, Euler
  /// angles and Euler-angle rates, every axis.
  double noise = 0.0;
  double rotor_lag = 0.0;         ///< first-order rotor time constant, up and down [s]
  int latency = 0;                ///< transport delay controller → rotors [control periods]
  std::uint64_t seed = 0;         ///< seed of the noise
  double initial_roll_deg = 0.0;  ///< the start state's roll (at rest) [°]

  /// The sensor noise σ of S = 1.
  static constexpr double kPositionSigma = 0.01;   ///< [m]
  static constexpr double kVelocitySigma = 0.02;   ///< [m/s]
  static constexpr double kEulerSigmaDeg = 0.5;    ///< [°]
  static constexpr double kEulerRateSigma = 0.05;  ///< [rad/s]
};

/// The fault injection of quadctl::simulate() for these options.
inline quadctl::FaultConfig<double> make_faults(const FaultOptions& f) {
  quadctl::FaultConfig<double> c;
  c.disturbance.wind_force = quadctl::Vector3<double>(f.wind[0], f.wind[1], f.wind[2]);
  c.motors.time_constant_up = f.rotor_lag;
  c.motors.time_constant_down = f.rotor_lag;
  c.sensor.position_sigma.setConstant(f.noise * FaultOptions::kPositionSigma);
  c.sensor.velocity_sigma.setConstant(f.noise * FaultOptions::kVelocitySigma);
  c.sensor.euler_sigma.setConstant(f.noise * quadctl::deg_to_rad(FaultOptions::kEulerSigmaDeg));
  c.sensor.euler_rate_sigma.setConstant(f.noise * FaultOptions::kEulerRateSigma);
  c.sensor.seed = f.seed;
  c.latency_periods = f.latency;
  return c;
}

/// The plant's parameters for these options (the controller keeps `nominal`).
inline quadctl::QuadrotorParameters<double> plant_parameters(
    const quadctl::QuadrotorParameters<double>& nominal, const FaultOptions& f) {
  quadctl::ParameterErrors<double> e;
  e.mass = f.mass_error;
  e.inertia.setConstant(f.inertia_error);
  return quadctl::with_errors(nominal, e);
}

/// What to run the scenario with.
struct RunOptions {
  ControllerKind controller = ControllerKind::kStateTransformation;
  ModelKind model = ModelKind::kPaper;
  quadctl::ReferenceDerivatives derivatives = quadctl::ReferenceDerivatives::kAnalytic;
  quadctl::TorqueMapping torque_mapping = quadctl::TorqueMapping::kPaperModel;
  /// The cascades' configuration: the paper's defaults, or ControllerConfig::for_flight()
  /// (disturbance estimation, flatness derivatives, rigid-body torque map, attitude gains 10/s;
  /// `derivatives` and `torque_mapping` are then the preset's).
  bool flight_preset = false;
  /// Integral action in the altitude and position loops (EstimationConfig::force = kIntegral, k_I
  /// = 2/s³) on top of the configuration.
  bool integral = false;
  FaultOptions faults;
  /// The vehicle's rotor frame: the controller's mixer and the plant's rotors ("+" is the
  /// paper's; X through LayoutRotorMixer and x_layout).
  quadctl::QuadrotorFrame layout = quadctl::QuadrotorFrame::kPlus;
  /// What the simulated firmware takes from the controller (simulation/firmware_output.hpp).
  quadctl::OutputMode output = quadctl::OutputMode::kRotorSpeeds;
  /// K_ω of the simulated firmware's rate loop [1/s] (output kBodyRates).
  double rate_gain = 40.0;
};

/// Result of a run: how it ended, its tracking metrics and the first controller error.
struct RunOutcome {
  quadctl::SimulationResult<double> result;
  quadctl::TrackingSummary<double> summary;
  /// The first control period (1-based) whose step reported an error flag
  /// (quadctl::Status::is_error(): the output was the safe fallback); 0 when none did.
  std::int64_t first_error_period = 0;
  double first_error_time = 0.0;       ///< t_k at which that step ran [s]
  quadctl::Status first_error_status;  ///< every flag that step reported
  std::int64_t error_periods = 0;      ///< how many steps reported an error flag
};

/// The names of the flags set in `s` (quadctl::to_string), separated by ", "; "none" if none.
inline std::string status_flag_names(quadctl::Status s) {
  std::string names;
  for (const quadctl::StatusFlag f : quadctl::kAllStatusFlags) {
    if (!s.has(f)) continue;
    if (!names.empty()) names += ", ";
    names += quadctl::to_string(f);
  }
  return names.empty() ? std::string("none") : names;
}

/// One line (no newline) saying that `r`'s controller reported an error: which controller,
/// the first period and time, and the flags of that step. Empty when no step reported one.
inline std::string controller_error_message(const char* controller, const RunOutcome& r) {
  if (r.first_error_period == 0) return std::string();
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%s: the controller reported an error at control period %lld (t = %.10g s; "
                "%lld of %lld periods in error): ",
                controller, static_cast<long long>(r.first_error_period), r.first_error_time,
                static_cast<long long>(r.error_periods),
                static_cast<long long>(r.result.periods_run));
  return std::string(buf) + status_flag_names(r.first_error_status);
}

/// The CSV columns (docs/cli.md: the first 17 are the minimum).
inline const char* csv_header() {
  return "t,x,y,z,x_d,y_d,z_d,phi,theta,psi,phi_d,theta_d,psi_d,u1,u2,u3,u4,error_m,"
         "rotor1,rotor2,rotor3,rotor4,status";
}

namespace detail {

template <class Sample>
void write_csv_row(std::FILE* f, const Sample& s, const char* suffix) {
  const quadctl::EulerState<double>& x = *s.state;
  const quadctl::TrajectorySample<double>& r = *s.reference;
  const quadctl::ControlOutput<double>& c = *s.control;
  const double e = (x.position - r.position).norm();
  std::fprintf(f,
               "%.4f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
               "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%u%s%s\n",
               s.time, x.position.x(), x.position.y(), x.position.z(), r.position.x(),
               r.position.y(), r.position.z(), x.euler.x(), x.euler.y(), x.euler.z(),
               c.reference_euler.x(), c.reference_euler.y(), c.reference_euler.z(),
               c.achieved_input(0), c.achieved_input(1), c.achieved_input(2), c.achieved_input(3),
               e, c.rotor_speed(0), c.rotor_speed(1), c.rotor_speed(2), c.rotor_speed(3),
               static_cast<unsigned>(c.status.bits()), suffix != nullptr ? "," : "",
               suffix != nullptr ? suffix : "");
}

/// The cascades' configuration for these options.
inline quadctl::ControllerConfig<double> make_config(const Scenario& sc, const RunOptions& opt,
                                                     const quadctl::ControllerConfig<double>*) {
  quadctl::ControllerConfig<double> config;
  if (opt.flight_preset) {
    config = quadctl::ControllerConfig<double>::for_flight();
  } else {
    config.derivatives = opt.derivatives;
    config.torque_mapping = opt.torque_mapping;
  }
  if (opt.integral) config.estimation.force = quadctl::ForceEstimation::kIntegral;
  config.control_period = sc.dt;
  return config;
}
/// The geometric controller's configuration (its feed-forward is the reference's flatness and
/// its moment the rigid-body one: the derivative and torque-map options do not apply).
inline quadctl::GeometricConfig<double> make_config(const Scenario& sc, const RunOptions&,
                                                    const quadctl::GeometricConfig<double>*) {
  quadctl::GeometricConfig<double> config;
  config.control_period = sc.dt;
  return config;
}

/// One closed-loop run of `controller` on `plant` along `trajectory` from `start` with the timing
/// of `sc` and `faults`: the tracking metrics and the first controller error; one CSV row per
/// period to `csv` when not null (with `csv_suffix` as an extra last column when not null).
/// `frame` is the plant's rotor frame (the controller's mixer must be of the same frame).
template <class Plant, class Controller, class Trajectory>
RunOutcome fly(const Plant& plant, Controller& controller, const Trajectory& trajectory,
               const quadctl::EulerState<double>& start, const Scenario& sc,
               const quadctl::FaultConfig<double>& faults, std::FILE* csv = nullptr,
               const char* csv_suffix = nullptr,
               quadctl::QuadrotorFrame frame = quadctl::QuadrotorFrame::kPlus) {
  typename Plant::State state = Plant::from_euler_state(start);
  quadctl::SimulationConfig<double> timing;
  timing.duration = sc.duration;
  timing.control_period = sc.dt;
  timing.substeps = sc.substeps;
  timing.rotor_frame = frame;
  quadctl::TrackingMetrics<double> metrics(sc.duration);
  RunOutcome out;
  out.result =
      quadctl::simulate(plant, controller, trajectory, state, timing, faults, [&](const auto& s) {
        metrics.add(s);
        // s.control is the step that ran at t_k, k = s.period - 1.
        if (s.control->status.is_error()) {
          if (out.first_error_period == 0) {
            out.first_error_period = s.period;
            out.first_error_time = static_cast<double>(s.period - 1) * sc.dt;
            out.first_error_status = s.control->status;
          }
          ++out.error_periods;
        }
        if (csv != nullptr) write_csv_row(csv, s, csv_suffix);
        return true;
      });
  out.summary = metrics.summary();
  return out;
}

/// The controller for `layout`: the "+" mixer is built from the parameters, the layout mixer
/// from the layout.
template <class Controller, class Config>
Controller make_controller(const quadctl::QuadrotorParameters<double>& params, const Config& config,
                           const quadctl::RotorLayout<double, 4>& layout) {
  if constexpr (std::is_same<typename Controller::MixerType,
                             quadctl::LayoutRotorMixer<double>>::value) {
    return Controller(params, config, layout);
  } else {
    return Controller(params, config);
  }
}

template <class Controller, class Plant>
RunOutcome run_with(const Scenario& sc, const RunOptions& opt, std::FILE* csv,
                    const char* csv_suffix) {
  const quadctl::QuadrotorParameters<double> params;
  using Config = std::decay_t<decltype(std::declval<Controller>().config())>;
  const Config config = make_config(sc, opt, static_cast<const Config*>(nullptr));
  const quadctl::RotorLayout<double, 4> layout = quadctl::quadrotor_layout(params, opt.layout);
  Controller inner = make_controller<Controller>(params, config, layout);
  quadctl::FirmwareOutputStage<Controller> controller(
      inner, params, layout, opt.output, quadctl::Vector3<double>::Constant(opt.rate_gain));
  const Plant plant(plant_parameters(params, opt.faults));
  const auto circle = quadctl::AscendingCircle<double>::from_degrees(
      sc.degrees, sc.duration, sc.radius, sc.climb_rate, sc.yaw_rate);
  // The paper's start: at rest, level, at (0, 1, 0), yaw 0.
  quadctl::EulerState<double> start;
  start.position = quadctl::Vector3<double>(0.0, 1.0, 0.0);
  start.euler.x() = quadctl::deg_to_rad(opt.faults.initial_roll_deg);
  return fly(plant, controller, circle, start, sc, make_faults(opt.faults), csv, csv_suffix,
             opt.layout);
}

/// Runs `sc` with `opt` for one position/attitude pair on both mixers: "+" or the layout mixer.
template <template <class, class> class ControllerOf>
RunOutcome run_framed(const Scenario& sc, const RunOptions& opt, std::FILE* csv,
                      const char* csv_suffix) {
  using quadctl::PaperModel;
  using quadctl::RigidBodyModel;
  using Plus = ControllerOf<double, quadctl::PlusRotorMixer<double>>;
  using Layout = ControllerOf<double, quadctl::LayoutRotorMixer<double>>;
  const bool paper = opt.model == ModelKind::kPaper;
  if (opt.layout == quadctl::QuadrotorFrame::kPlus) {
    return paper ? run_with<Plus, PaperModel<double>>(sc, opt, csv, csv_suffix)
                 : run_with<Plus, RigidBodyModel<double>>(sc, opt, csv, csv_suffix);
  }
  return paper ? run_with<Layout, PaperModel<double>>(sc, opt, csv, csv_suffix)
               : run_with<Layout, RigidBodyModel<double>>(sc, opt, csv, csv_suffix);
}

}  // namespace detail

/// Runs `sc` with `opt`; writes one CSV row per control period to `csv` when not null
/// (the header is the caller's), with `csv_suffix` as an extra last column when not null.
inline RunOutcome run_scenario(const Scenario& sc, const RunOptions& opt, std::FILE* csv = nullptr,
                               const char* csv_suffix = nullptr) {
  switch (opt.controller) {
    case ControllerKind::kStateTransformation:
      return detail::run_framed<quadctl::StateTransformationController>(sc, opt, csv, csv_suffix);
    case ControllerKind::kSmallAnglePd:
      return detail::run_framed<quadctl::SmallAnglePdController>(sc, opt, csv, csv_suffix);
    case ControllerKind::kStateTransformationSo3:
      return detail::run_framed<quadctl::StateTransformationSo3Controller>(sc, opt, csv,
                                                                           csv_suffix);
    case ControllerKind::kGeometric:
      break;
  }
  return detail::run_framed<quadctl::GeometricController>(sc, opt, csv, csv_suffix);
}

/// `v` as a JSON number (%.9g), or null when it is not finite (JSON has no inf or nan).
inline std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

/// True when every metric of `m` is finite (so that it can be written as a JSON number);
/// otherwise `name` is set to the first metric that is not.
inline bool metrics_finite(const quadctl::TrackingSummary<double>& m, const char** name) {
  const std::pair<const char*, double> values[] = {
      {"rms_error_m", m.rms_error_m},           {"steady_rms_error_m", m.steady_rms_error_m},
      {"max_error_m", m.max_error_m},           {"final_error_m", m.final_error_m},
      {"max_ref_tilt_deg", m.max_ref_tilt_deg}, {"max_tilt_deg", m.max_tilt_deg},
      {"max_thrust_N", m.max_thrust_N},         {"min_thrust_N", m.min_thrust_N}};
  for (const auto& v : values) {
    if (!std::isfinite(v.second)) {
      if (name != nullptr) *name = v.first;
      return false;
    }
  }
  return true;
}

/// The tracking metrics as "key": value pairs (no braces), for JSON objects; a metric that is
/// not finite is written as null.
inline std::string metrics_json_fields(const quadctl::TrackingSummary<double>& m) {
  return "\"rms_error_m\": " + json_number(m.rms_error_m) +
         ", \"steady_rms_error_m\": " + json_number(m.steady_rms_error_m) +
         ", \"max_error_m\": " + json_number(m.max_error_m) +
         ", \"final_error_m\": " + json_number(m.final_error_m) +
         ", \"max_ref_tilt_deg\": " + json_number(m.max_ref_tilt_deg) +
         ", \"max_tilt_deg\": " + json_number(m.max_tilt_deg) +
         ", \"max_thrust_N\": " + json_number(m.max_thrust_N) +
         ", \"min_thrust_N\": " + json_number(m.min_thrust_N) +
         ", \"guarded_steps\": " + std::to_string(static_cast<long long>(m.guarded_steps)) +
         ", \"error_steps\": " + std::to_string(static_cast<long long>(m.error_steps));
}

/// The faults of a run as one JSON object (every field, zero when not used).
inline std::string faults_json(const FaultOptions& f) {
  return "{\"mass_error\": " + json_number(f.mass_error) +
         ", \"inertia_error\": " + json_number(f.inertia_error) + ", \"wind\": [" +
         json_number(f.wind[0]) + ", " + json_number(f.wind[1]) + ", " + json_number(f.wind[2]) +
         "], \"noise\": " + json_number(f.noise) + ", \"rotor_lag\": " + json_number(f.rotor_lag) +
         ", \"latency\": " + std::to_string(f.latency) +
         ", \"seed\": " + std::to_string(static_cast<unsigned long long>(f.seed)) +
         ", \"initial_tilt_deg\": " + json_number(f.initial_roll_deg) + "}";
}

/// One JSON object: the controller, the scenario's parameters, the options and the metrics.
inline std::string summary_json(const Scenario& sc, const RunOptions& opt, const RunOutcome& r) {
  char head[256];
  std::snprintf(head, sizeof head,
                "{\"controller\": \"%s\", \"model\": \"%s\", \"derivatives\": \"%s\", "
                "\"torque_mapping\": \"%s\", ",
                to_string(opt.controller), to_string(opt.model), to_string(opt.derivatives),
                to_string(opt.torque_mapping));
  return std::string(head) + "\"degrees\": " + json_number(sc.degrees) +
         ", \"duration\": " + json_number(sc.duration) + ", \"radius\": " + json_number(sc.radius) +
         ", \"climb_rate\": " + json_number(sc.climb_rate) +
         ", \"yaw_rate\": " + json_number(sc.yaw_rate) + ", \"dt\": " + json_number(sc.dt) +
         ", \"substeps\": " + std::to_string(sc.substeps) +
         ", \"periods\": " + std::to_string(static_cast<long long>(r.result.periods_run)) +
         ", \"status\": \"" + quadctl::to_string(r.result.status) + "\", " +
         metrics_json_fields(r.summary) + ", \"preset\": \"" +
         (opt.flight_preset ? "flight" : "paper") +
         "\", \"integral\": " + (opt.integral ? "true" : "false") + ", \"layout\": \"" +
         quadctl::to_string(opt.layout) + "\", \"output\": \"" + quadctl::to_string(opt.output) +
         "\", \"rate_gain\": " + json_number(opt.rate_gain) +
         ", \"faults\": " + faults_json(opt.faults) + "}";
}

/// Markdown table header of the tracking metrics (first column: `label_name`).
inline std::string markdown_header(const char* label_name) {
  return std::string("| ") + label_name +
         " | rms_error_m | steady_rms_error_m | max_error_m | final_error_m | "
         "max_ref_tilt_deg | max_tilt_deg | max_thrust_N | min_thrust_N | guarded_steps | "
         "error_steps |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|\n";
}

/// One Markdown table row of the tracking metrics.
inline std::string markdown_row(const std::string& label,
                                const quadctl::TrackingSummary<double>& m) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "| %s | %.6f | %.6f | %.4f | %.6f | %.2f | %.2f | %.3f | %.3f | %lld | %lld |\n",
                label.c_str(), m.rms_error_m, m.steady_rms_error_m, m.max_error_m, m.final_error_m,
                m.max_ref_tilt_deg, m.max_tilt_deg, m.max_thrust_N, m.min_thrust_N,
                static_cast<long long>(m.guarded_steps), static_cast<long long>(m.error_steps));
  return buf;
}

}  // namespace quadctl_examples
