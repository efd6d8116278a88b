// circle_tracking: one closed-loop run of the ascending-circle scenario (SPEC §4, §6).
//
// circle_tracking [--controller st-backstepping|saa-pd] [--degrees D] [--duration T]
//                 [--radius R] [--climb-rate VZ] [--yaw-rate W] [--dt DT] [--substeps N]
//                 [--model paper|rigid-body] [--derivatives analytic|command-filter|none]
//                 [--torque-map paper|rigid-body] [--csv FILE] [--summary FILE] [--compare]
//
// Exit status: 0 success; 2 bad usage (message names the flag); 3 the simulation left its
// valid domain (message says when and why). Output files appear only when complete.

#include "common/atomic_file.hpp"
#include "common/scenario_runner.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

using quadctl_examples::AtomicFile;
using quadctl_examples::ControllerKind;
using quadctl_examples::ModelKind;
using quadctl_examples::RunOptions;
using quadctl_examples::RunOutcome;
using quadctl_examples::Scenario;

constexpr int kExitUsage = 2;
constexpr int kExitDomain = 3;

const char* const kUsage =
    "usage: circle_tracking [--controller st-backstepping|saa-pd] [--degrees D] [--duration T]\n"
    "                       [--radius R] [--climb-rate VZ] [--yaw-rate W] [--dt DT]\n"
    "                       [--substeps N] [--model paper|rigid-body]\n"
    "                       [--derivatives analytic|command-filter|none]\n"
    "                       [--torque-map paper|rigid-body] [--csv FILE] [--summary FILE]\n"
    "                       [--compare]\n"
    "Defaults: st-backstepping, 2160 degrees in 20 s, radius 1 m, climb 0.1 m/s, yaw rate 0,\n"
    "dt 0.01 s, 1 RK4 sub-step, paper model, analytic derivatives, torque map = model.\n";

struct Options {
  Scenario scenario;
  RunOptions run;
  bool torque_map_given = false;
  bool compare = false;
  std::string csv_path;
  std::string summary_path;
};

/// A usage error: message on one line, exit 2.
struct UsageError {
  std::string message;
};

double parse_number(const std::string& flag, const char* text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno == ERANGE) {
    throw UsageError{flag + ": '" + text + "' is not a number"};
  }
  if (!std::isfinite(v)) throw UsageError{flag + ": '" + text + "' is not finite"};
  return v;
}

int parse_int(const std::string& flag, const char* text) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno == ERANGE || v < -1000000000L || v > 1000000000L) {
    throw UsageError{flag + ": '" + text + "' is not an integer"};
  }
  return static_cast<int>(v);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--compare") {
      o.compare = true;
      continue;
    }
    if (flag == "--help" || flag == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    }
    const bool known = flag == "--controller" || flag == "--degrees" || flag == "--duration" ||
                       flag == "--radius" || flag == "--climb-rate" || flag == "--yaw-rate" ||
                       flag == "--dt" || flag == "--substeps" || flag == "--model" ||
                       flag == "--derivatives" || flag == "--torque-map" || flag == "--csv" ||
                       flag == "--summary";
    if (!known) throw UsageError{flag + ": unknown flag (see --help)"};
    if (i + 1 >= argc) throw UsageError{flag + ": missing value"};
    const char* value = argv[++i];
    const std::string v = value;
    if (flag == "--controller") {
      if (v == "st-backstepping")
        o.run.controller = ControllerKind::kStateTransformation;
      else if (v == "saa-pd")
        o.run.controller = ControllerKind::kSmallAnglePd;
      else
        throw UsageError{flag + ": '" + v + "' is not st-backstepping or saa-pd"};
    } else if (flag == "--model") {
      if (v == "paper")
        o.run.model = ModelKind::kPaper;
      else if (v == "rigid-body")
        o.run.model = ModelKind::kRigidBody;
      else
        throw UsageError{flag + ": '" + v + "' is not paper or rigid-body"};
    } else if (flag == "--derivatives") {
      if (v == "analytic")
        o.run.derivatives = quadctl::ReferenceDerivatives::kAnalytic;
      else if (v == "command-filter")
        o.run.derivatives = quadctl::ReferenceDerivatives::kCommandFilter;
      else if (v == "none")
        o.run.derivatives = quadctl::ReferenceDerivatives::kNone;
      else
        throw UsageError{flag + ": '" + v + "' is not analytic, command-filter or none"};
    } else if (flag == "--torque-map") {
      o.torque_map_given = true;
      if (v == "paper")
        o.run.torque_mapping = quadctl::TorqueMapping::kPaperModel;
      else if (v == "rigid-body")
        o.run.torque_mapping = quadctl::TorqueMapping::kRigidBody;
      else
        throw UsageError{flag + ": '" + v + "' is not paper or rigid-body"};
    } else if (flag == "--csv" || flag == "--summary") {
      if (v.empty() || v[0] == '-') throw UsageError{flag + ": missing file name"};
      (flag == "--csv" ? o.csv_path : o.summary_path) = v;
    } else if (flag == "--substeps") {
      const int n = parse_int(flag, value);
      if (n < 1 || n > 100000) throw UsageError{flag + ": must be an integer from 1 to 100000"};
      o.scenario.substeps = n;
    } else {
      const double x = parse_number(flag, value);
      if (flag == "--degrees")
        o.scenario.degrees = x;
      else if (flag == "--duration") {
        if (!(x > 0.0)) throw UsageError{flag + ": must be positive"};
        o.scenario.duration = x;
      } else if (flag == "--radius") {
        if (x < 0.0) throw UsageError{flag + ": must not be negative"};
        o.scenario.radius = x;
      } else if (flag == "--climb-rate")
        o.scenario.climb_rate = x;
      else if (flag == "--yaw-rate")
        o.scenario.yaw_rate = x;
      else if (flag == "--dt") {
        if (!(x > 0.0)) throw UsageError{flag + ": must be positive"};
        o.scenario.dt = x;
      }
    }
  }
  if (o.scenario.dt > o.scenario.duration) throw UsageError{"--dt: must not exceed --duration"};
  if (o.scenario.duration / o.scenario.dt > 1e8)
    throw UsageError{"--dt: more than 1e8 control periods (duration / dt); use a larger --dt"};
  if (!o.torque_map_given) {
    // Default: the mapping that is exact for the chosen plant.
    o.run.torque_mapping = o.run.model == ModelKind::kRigidBody
                               ? quadctl::TorqueMapping::kRigidBody
                               : quadctl::TorqueMapping::kPaperModel;
  }
  if (!o.csv_path.empty() && o.csv_path == o.summary_path)
    throw UsageError{"--summary: must not be the same file as --csv"};
  return o;
}

void print_human(const Scenario& sc, const RunOptions& opt, const RunOutcome& r) {
  const quadctl::TrackingSummary<double>& m = r.summary;
  std::printf("%s on the %s model: %.0f degrees in %.3g s (r = %.3g m, v_z = %.3g m/s)\n",
              quadctl_examples::to_string(opt.controller), quadctl_examples::to_string(opt.model),
              sc.degrees, sc.duration, sc.radius, sc.climb_rate);
  std::printf(
      "  rms_error_m        %.6f\n  steady_rms_error_m %.6f\n  max_error_m        %.6f\n"
      "  final_error_m      %.6f\n  max_ref_tilt_deg   %.3f\n  max_tilt_deg       %.3f\n"
      "  max_thrust_N       %.4f\n  min_thrust_N       %.4f\n  saturated_steps    %lld\n",
      m.rms_error_m, m.steady_rms_error_m, m.max_error_m, m.final_error_m, m.max_ref_tilt_deg,
      m.max_tilt_deg, m.max_thrust_N, m.min_thrust_N, static_cast<long long>(m.saturated_steps));
}

int run(int argc, char** argv) {
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "circle_tracking: %s\n", e.message.c_str());
    return kExitUsage;
  }
  AtomicFile csv;
  AtomicFile summary;
  if (!o.csv_path.empty() && !csv.open(o.csv_path)) {
    std::fprintf(stderr, "circle_tracking: --csv: cannot write '%s': %s\n", o.csv_path.c_str(),
                 std::strerror(errno));
    return kExitUsage;
  }
  if (!o.summary_path.empty() && !summary.open(o.summary_path)) {
    std::fprintf(stderr, "circle_tracking: --summary: cannot write '%s': %s\n",
                 o.summary_path.c_str(), std::strerror(errno));
    return kExitUsage;
  }
  if (csv.is_open()) {
    std::fprintf(csv.get(), "%s%s\n", quadctl_examples::csv_header(),
                 o.compare ? ",controller" : "");
  }

  std::vector<RunOptions> runs{o.run};
  if (o.compare) {
    RunOptions other = o.run;
    other.controller = o.run.controller == ControllerKind::kStateTransformation
                           ? ControllerKind::kSmallAnglePd
                           : ControllerKind::kStateTransformation;
    runs = {o.run, other};
    if (runs[0].controller != ControllerKind::kStateTransformation) std::swap(runs[0], runs[1]);
  }

  std::string summary_text = o.compare ? "{" : "";
  std::string table = quadctl_examples::markdown_header("controller");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunOptions& opt = runs[k];
    // In --compare mode the CSV rows carry the controller's name as a last column.
    const RunOutcome r = quadctl_examples::run_scenario(
        o.scenario, opt, csv.get(),
        o.compare ? quadctl_examples::to_string(opt.controller) : nullptr);
    if (r.result.status != quadctl::SimulationStatus::kCompleted) {
      std::fprintf(stderr,
                   "circle_tracking: %s: the simulation left its valid domain at t = %.4f s "
                   "(after %lld control periods): %s\n",
                   quadctl_examples::to_string(opt.controller), r.result.end_time + o.scenario.dt,
                   static_cast<long long>(r.result.periods_run),
                   quadctl::to_string(r.result.status));
      return kExitDomain;  // the AtomicFile destructors delete the partial outputs
    }
    if (o.compare) {
      if (k > 0) summary_text += ", ";
      summary_text += std::string("\"") + quadctl_examples::to_string(opt.controller) +
                      "\": " + quadctl_examples::summary_json(o.scenario, opt, r);
      table +=
          quadctl_examples::markdown_row(quadctl_examples::to_string(opt.controller), r.summary);
    } else {
      summary_text = quadctl_examples::summary_json(o.scenario, opt, r);
      print_human(o.scenario, opt, r);
    }
  }
  if (o.compare) {
    summary_text += "}";
    std::printf(
        "Scenario: %.0f degrees in %.3g s, r = %.3g m, v_z = %.3g m/s, yaw rate %.3g rad/s, "
        "dt = %.3g s, %s model\n\n%s",
        o.scenario.degrees, o.scenario.duration, o.scenario.radius, o.scenario.climb_rate,
        o.scenario.yaw_rate, o.scenario.dt, quadctl_examples::to_string(o.run.model),
        table.c_str());
  }
  if (summary.is_open()) {
    std::fprintf(summary.get(), "%s\n", summary_text.c_str());
    if (!summary.commit()) {
      std::fprintf(stderr, "circle_tracking: --summary: could not write '%s'\n",
                   o.summary_path.c_str());
      return kExitUsage;
    }
  }
  if (csv.is_open() && !csv.commit()) {
    std::fprintf(stderr, "circle_tracking: --csv: could not write '%s'\n", o.csv_path.c_str());
    return kExitUsage;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "circle_tracking: internal error: %s\n", e.what());
    return 1;
  }
}
