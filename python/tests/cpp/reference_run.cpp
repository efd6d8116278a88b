// reference_run: the C++ side of the Python tests. Prints, as JSON with every double as a C99
// hexadecimal float (exact), what the Python module must reproduce bit for bit, and times the C++
// run of a scenario for the Python/C++ time ratio.
//
//   reference_run metrics CONTROLLER MODEL DEGREES [LAYOUT [OUTPUT]]
//                                                    the CLI's run (examples/common/
//                                                    scenario_runner.hpp): status and metrics
//   reference_run step                                one step of each controller on fixed inputs
//   reference_run time CONTROLLER MODEL REPEATS       seconds per run (min and median of REPEATS)
//
// CONTROLLER: st-backstepping | saa-pd | geometric | st-so3; MODEL: paper | rigid-body;
// LAYOUT: plus (default) | x (--layout); OUTPUT: rotor-speeds (default) | wrench | rates |
// attitude | normalised-motors (--output; the rate loop's gain and the thrust curve the CLI's
// defaults).
#include "common/scenario_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using quadctl_examples::ControllerKind;
using quadctl_examples::ModelKind;

std::string hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "\"%a\"", v);
  return buf;
}

template <int N>
std::string hex(const Eigen::Matrix<double, N, 1>& v) {
  std::string s = "[";
  for (int i = 0; i < N; ++i) s += (i > 0 ? ", " : "") + hex(v(i));
  return s + "]";
}

bool parse_run(const char* controller, const char* model, quadctl_examples::RunOptions& opt) {
  const std::string c = controller;
  const std::string m = model;
  if (c == "st-backstepping") {
    opt.controller = ControllerKind::kStateTransformation;
  } else if (c == "saa-pd") {
    opt.controller = ControllerKind::kSmallAnglePd;
  } else if (c == "geometric") {
    opt.controller = ControllerKind::kGeometric;
  } else if (c == "st-so3") {
    opt.controller = ControllerKind::kStateTransformationSo3;
  } else {
    return false;
  }
  if (m == "paper") {
    opt.model = ModelKind::kPaper;
    opt.torque_mapping = quadctl::TorqueMapping::kPaperModel;
  } else if (m == "rigid-body") {
    opt.model = ModelKind::kRigidBody;
    opt.torque_mapping = quadctl::TorqueMapping::kRigidBody;  // the CLI's default for the model
  } else {
    return false;
  }
  return true;
}

bool parse_frame(const char* layout, const char* output, quadctl_examples::RunOptions& opt) {
  const std::string l = layout;
  const std::string o = output;
  if (l == "plus") {
    opt.layout = quadctl::QuadrotorFrame::kPlus;
  } else if (l == "x") {
    opt.layout = quadctl::QuadrotorFrame::kX;
  } else {
    return false;
  }
  if (o == "rotor-speeds") {
    opt.output = quadctl::OutputMode::kRotorSpeeds;
  } else if (o == "wrench") {
    opt.output = quadctl::OutputMode::kWrench;
  } else if (o == "rates") {
    opt.output = quadctl::OutputMode::kBodyRates;
  } else if (o == "attitude") {
    opt.output = quadctl::OutputMode::kAttitude;
  } else if (o == "normalised-motors") {
    opt.output = quadctl::OutputMode::kNormalisedMotors;
  } else {
    return false;
  }
  return true;
}

std::string summary_hex(const quadctl::TrackingSummary<double>& m) {
  return "\"rms_error_m\": " + hex(m.rms_error_m) +
         ", \"steady_rms_error_m\": " + hex(m.steady_rms_error_m) +
         ", \"max_error_m\": " + hex(m.max_error_m) +
         ", \"final_error_m\": " + hex(m.final_error_m) +
         ", \"max_ref_tilt_deg\": " + hex(m.max_ref_tilt_deg) +
         ", \"max_tilt_deg\": " + hex(m.max_tilt_deg) +
         ", \"max_thrust_N\": " + hex(m.max_thrust_N) +
         ", \"min_thrust_N\": " + hex(m.min_thrust_N) +
         ", \"guarded_steps\": " + std::to_string(static_cast<long long>(m.guarded_steps)) +
         ", \"error_steps\": " + std::to_string(static_cast<long long>(m.error_steps)) +
         ", \"samples\": " + std::to_string(static_cast<long long>(m.samples));
}

std::string output_hex(const quadctl::ControlOutput<double>& o) {
  return "{\"achieved_input\": " + hex(o.achieved_input) +
         ", \"requested_input\": " + hex(o.requested_input) +
         ", \"rotor_speed\": " + hex(o.rotor_speed) + ", \"omega_r\": " + hex(o.omega_r) +
         ", \"reference_euler\": " + hex(o.reference_euler) +
         ", \"reference_euler_rate\": " + hex(o.reference_euler_rate) +
         ", \"reference_euler_accel\": " + hex(o.reference_euler_accel) +
         ", \"errors\": " + hex(Eigen::Matrix<double, 12, 1>(o.errors.packed())) +
         ", \"commanded_accel\": " + hex(o.commanded_accel) +
         ", \"collective_accel\": " + hex(o.collective_accel) +
         ", \"status\": " + std::to_string(o.status.bits()) + "}";
}

/// The fixed inputs of `step` (python/tests/test_equivalence.py builds the same ones): a tilted,
/// moving state off the circle2160 reference at t = 1.3 s, and the same as a vehicle state.
quadctl::EulerState<double> step_state() {
  quadctl::EulerState<double> x;
  x.position = {0.1, 0.9, 0.05};
  x.velocity = {0.4, -0.2, 0.1};
  x.euler = {0.05, -0.1, 0.2};
  x.euler_rate = {0.3, -0.2, 0.1};
  return x;
}

template <class Controller, class Config>
std::string step_json(const Config& config) {
  const quadctl::QuadrotorParameters<double> params;
  Controller c(params, config);
  const quadctl::TrajectorySample<double> ref =
      quadctl::AscendingCircle<double>::from_degrees(2160.0, 20.0, 1.0, 0.1, 0.0).sample(1.3);
  quadctl::ControlOutput<double> first;
  quadctl::ControlOutput<double> second;
  c.step(step_state(), ref, first);
  // A second step (the controller's state, e.g. the last Ωr, carries over), from the vehicle
  // state form of the same state.
  quadctl::VehicleState<double> v;
  quadctl::to_vehicle_state(step_state(), v);
  c.step(v, ref, second);
  return "{\"euler_step\": " + output_hex(first) + ", \"vehicle_step\": " + output_hex(second) +
         "}";
}

int usage() {
  std::fputs(
      "usage: reference_run metrics CONTROLLER MODEL DEGREES [LAYOUT [OUTPUT]] | step | time "
      "CONTROLLER MODEL REPEATS\n",
      stderr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string cmd = argv[1];
  if (cmd == "step" && argc == 2) {
    quadctl::ControllerConfig<double> config;
    quadctl::ControllerConfig<double> rigid;
    rigid.torque_mapping = quadctl::TorqueMapping::kRigidBody;
    std::printf("{\"st-backstepping\": %s, \"saa-pd\": %s, \"st-so3\": %s, \"geometric\": %s}\n",
                step_json<quadctl::StateTransformationController<double>>(config).c_str(),
                step_json<quadctl::SmallAnglePdController<double>>(config).c_str(),
                step_json<quadctl::StateTransformationSo3Controller<double>>(rigid).c_str(),
                step_json<quadctl::GeometricController<double>>(quadctl::GeometricConfig<double>{})
                    .c_str());
    return 0;
  }
  if ((cmd == "metrics" && argc >= 5 && argc <= 7) || (cmd == "time" && argc == 5)) {
    quadctl_examples::RunOptions opt;
    if (!parse_run(argv[2], argv[3], opt)) return usage();
    if (!parse_frame(argc > 5 ? argv[5] : "plus", argc > 6 ? argv[6] : "rotor-speeds", opt))
      return usage();
    quadctl_examples::Scenario sc;
    if (cmd == "metrics") {
      sc.degrees = std::strtod(argv[4], nullptr);
      const quadctl_examples::RunOutcome r = quadctl_examples::run_scenario(sc, opt);
      std::printf("{\"status\": \"%s\", \"periods\": %lld, %s}\n",
                  quadctl::to_string(r.result.status), static_cast<long long>(r.result.periods_run),
                  summary_hex(r.summary).c_str());
      return 0;
    }
    const int repeats = std::max(1, std::atoi(argv[4]));
    std::vector<double> seconds;
    double sink = 0.0;
    for (int i = 0; i < repeats; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const quadctl_examples::RunOutcome r = quadctl_examples::run_scenario(sc, opt);
      const auto t1 = std::chrono::steady_clock::now();
      sink += r.summary.steady_rms_error_m;
      seconds.push_back(std::chrono::duration<double>(t1 - t0).count());
    }
    std::sort(seconds.begin(), seconds.end());
    std::printf("{\"min_s\": %.9g, \"median_s\": %.9g, \"repeats\": %d, \"checksum\": %.9g}\n",
                seconds.front(), seconds[seconds.size() / 2], repeats, sink);
    return 0;
  }
  return usage();
}
