// circle_tracking: one closed-loop run of the ascending-circle scenario (contract: docs/cli.md).
//
// circle_tracking [--controller st-backstepping|saa-pd|geometric|st-so3] [--degrees D]
//                 [--duration T] [--radius R] [--climb-rate VZ] [--yaw-rate W] [--dt DT]
//                 [--substeps N]
//                 [--model paper|rigid-body]
//                 [--derivatives analytic|flatness|command-filter|none]
//                 [--torque-map paper|rigid-body] [--csv FILE] [--summary FILE] [--compare]
//                 [--mass-error F] [--inertia-error F] [--wind FX,FY,FZ] [--noise S]
//                 [--rotor-lag TAU] [--latency N] [--seed N] [--initial-tilt DEG]
//                 [--integral on|off] [--preset paper|flight]
//                 [--layout plus|x] [--output MODE] [--rate-gain K]
//
// Inputs are bounded to what can be flown (kUsage states the bounds): |D| <= 1e6 degrees,
// 0 < T <= 1e6 s, 0 <= R <= 1e4 m, |VZ| <= 100 m/s, |W| <= 100 rad/s, and the circle's
// angular rate w = D*pi/180/T, speed |w|*R and centripetal acceleration w^2*R at most
// 100 rad/s, 1e3 m/s and 1e4 m/s^2. Within them every number written is finite.
//
// Exit status: 0 success; 2 bad usage or an output that cannot be written (the one-line
// message names the flag); 3 the simulation left its valid domain (message says when and
// why); 4 the controller reported an error flag (quadctl::Status::is_error(): its output was
// the safe fallback; message names the controller, the first period and time, the flags).
//
// Outputs (common/atomic_file.hpp): a regular file is written to a temporary sibling and all
// outputs are renamed into place together, only when the run succeeded and every output was
// written without error; otherwise no output name is created or replaced. A character device
// or FIFO (/dev/null, /dev/stdout, a pipe) is written directly; a directory is bad usage.
// --csv and --summary must not name the same file (compared by identity, not by spelling).

#include "common/atomic_file.hpp"
#include "common/scenario_runner.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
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
constexpr int kExitControllerError = 4;

// Bounds of the scenario inputs: what a quadrotor can be asked to fly (stated in kUsage).
constexpr double kMaxAbsDegrees = 1e6;
constexpr double kMaxDuration = 1e6;      // [s]
constexpr double kMaxRadius = 1e4;        // [m]
constexpr double kMaxAbsClimbRate = 100;  // [m/s]
constexpr double kMaxAbsYawRate = 100;    // [rad/s]
// Bounds of the reference they give (w = degrees*pi/180/duration).
constexpr double kMaxAngularRate = 100;  // |w| [rad/s]
constexpr double kMaxSpeed = 1e3;        // |w|*r [m/s]
constexpr double kMaxCentripetal = 1e4;  // w^2*r [m/s^2]
constexpr double kPi = 3.14159265358979323846;
constexpr double kMinRelativeError = -0.9;  // --mass-error, --inertia-error
constexpr double kMaxRelativeError = 9.0;
constexpr double kMaxAbsWind = 100.0;  // per component [N]
constexpr double kMaxNoiseScale = 100.0;
constexpr double kMaxRotorLag = 1.0;  // [s]

const char* const kUsage =
    "usage: circle_tracking [--controller st-backstepping|saa-pd|geometric|st-so3]\n"
    "                       [--degrees D]\n"
    "                       [--duration T] [--radius R] [--climb-rate VZ] [--yaw-rate W]\n"
    "                       [--dt DT] [--substeps N] [--model paper|rigid-body]\n"
    "                       [--derivatives analytic|flatness|command-filter|none]\n"
    "                       [--torque-map paper|rigid-body] [--csv FILE] [--summary FILE]\n"
    "                       [--compare]\n"
    "                       [--mass-error F] [--inertia-error F] [--wind FX,FY,FZ]\n"
    "                       [--noise S] [--rotor-lag TAU] [--latency N] [--seed N]\n"
    "                       [--initial-tilt DEG] [--integral on|off]\n"
    "                       [--preset paper|flight] [--layout plus|x]\n"
    "                       [--output MODE] [--rate-gain K]\n"
    "Defaults: st-backstepping, 2160 degrees in 20 s, radius 1 m, climb 0.1 m/s, yaw rate 0,\n"
    "dt 0.01 s, 1 RK4 sub-step, paper model, analytic derivatives, torque map = model.\n"
    "--compare runs st-backstepping and saa-pd (and geometric or st-so3 third when it is the\n"
    "--controller); geometric takes its feed-forward from the reference's flatness and its\n"
    "moment from the rigid body, so --derivatives and --torque-map do not apply to it.\n"
    "st-so3 is the state transformation's position law with the geometric SO(3) attitude\n"
    "law (rigid-body moment: --torque-map does not apply to it). --derivatives flatness takes\n"
    "the commanded acceleration's derivatives from the reference alone (no model prediction).\n"
    "Faults (the plant is not the controller's model; default none): --mass-error F and\n"
    "--inertia-error F make the plant's mass and inertia (1 + F) times the nominal ones\n"
    "(F in [-0.9, 9]); --wind FX,FY,FZ a constant world force [N] (each in [-100, 100]);\n"
    "--noise S sensor noise sigma = S x (1 cm, 2 cm/s, 0.5 deg, 0.05 rad/s) (S in [0, 100])\n"
    "seeded by --seed N (0 .. 2^64-1, default 0); --rotor-lag TAU first-order rotors [s] (in\n"
    "[0, 1]); --latency N control periods from controller to rotors (0 .. 32);\n"
    "--initial-tilt DEG start at rest with that roll (in (-90, 90)).\n"
    "--preset flight: ControllerConfig::for_flight() (disturbance estimation, flatness\n"
    "derivatives, rigid-body torque map, attitude gains 10/s; overrides --derivatives and\n"
    "--torque-map); --integral on: integral action in the altitude and position loops. Neither\n"
    "applies to geometric.\n"
    "--layout x: an X frame (PX4's numbering): the controller mixes for it and the plant's\n"
    "rotors are placed so; default plus (the paper's). --output: what the simulated firmware\n"
    "takes: rotor-speeds (default, the controller's own mixing), wrench (u1..u4 through the\n"
    "firmware's mixer), rates (collective thrust and body-rate setpoint through the firmware's\n"
    "rate loop, gain --rate-gain K in (0, 1000] 1/s, default 40, then its mixer), attitude\n"
    "(attitude quaternion and thrust through an attitude loop, then the rate loop),\n"
    "normalised-motors (ESC commands in [0, 1] through the thrust curve). The CSV's rotor\n"
    "columns follow the layout's numbering.\n"
    "Bounds: |D| <= 1e6 degrees, 0 < T <= 1e6 s, 0 <= R <= 1e4 m, |VZ| <= 100 m/s,\n"
    "|W| <= 100 rad/s, 0 < DT <= T with at most 1e8 periods, 1 <= N <= 100000; the circle's\n"
    "angular rate w = D*pi/180/T at most 100 rad/s, its speed |w|*R at most 1e3 m/s and its\n"
    "centripetal acceleration w^2*R at most 1e4 m/s^2.\n"
    "Outputs appear only when the run succeeded (a character device or FIFO such as\n"
    "/dev/stdout is written directly); --csv and --summary must be different files.\n"
    "Exit status: 0 success, 2 bad usage or unwritable output, 3 the simulation left its\n"
    "valid domain, 4 the controller reported an error.\n";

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

/// "FX,FY,FZ": three numbers separated by commas.
std::array<double, 3> parse_vector3(const std::string& flag, const std::string& text) {
  std::array<double, 3> v{{0.0, 0.0, 0.0}};
  std::size_t begin = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t end = text.find(',', begin);
    if ((i < 2) != (end != std::string::npos)) {
      throw UsageError{flag + ": '" + text + "' is not three numbers FX,FY,FZ"};
    }
    const std::string part = text.substr(begin, i < 2 ? end - begin : std::string::npos);
    v[static_cast<std::size_t>(i)] = parse_number(flag, part.c_str());
    begin = end + 1;
  }
  return v;
}

/// A seed: a decimal integer from 0 to 2^64 - 1.
std::uint64_t parse_seed(const std::string& flag, const char* text) {
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (end == text || *end != '\0' || errno == ERANGE || text[0] == '-' || text[0] == '+' ||
      text[0] == ' ') {
    throw UsageError{flag + ": '" + text + "' is not an integer from 0 to 18446744073709551615"};
  }
  return static_cast<std::uint64_t>(v);
}

std::string format_g(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

/// The reference the bounded inputs give must stay within what can be flown.
void check_reference(const Scenario& sc) {
  const double w = std::fabs(sc.degrees * kPi / 180.0 / sc.duration);
  if (w > kMaxAngularRate) {
    throw UsageError{"--degrees: the circle's angular rate |degrees|*pi/180/--duration = " +
                     format_g("%.3g", w) + " rad/s exceeds 100 rad/s"};
  }
  if (w * sc.radius > kMaxSpeed) {
    throw UsageError{"--radius: the circle's speed |w|*r = " + format_g("%.3g", w * sc.radius) +
                     " m/s exceeds 1e3 m/s (w = " + format_g("%.3g", w) +
                     " rad/s from --degrees and --duration)"};
  }
  if (w * w * sc.radius > kMaxCentripetal) {
    throw UsageError{"--radius: the circle's centripetal acceleration w^2*r = " +
                     format_g("%.3g", w * w * sc.radius) + " m/s^2 exceeds 1e4 m/s^2 (w = " +
                     format_g("%.3g", w) + " rad/s from --degrees and --duration)"};
  }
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
                       flag == "--summary" || flag == "--mass-error" || flag == "--inertia-error" ||
                       flag == "--wind" || flag == "--noise" || flag == "--rotor-lag" ||
                       flag == "--latency" || flag == "--seed" || flag == "--initial-tilt" ||
                       flag == "--integral" || flag == "--preset" || flag == "--layout" ||
                       flag == "--output" || flag == "--rate-gain";
    if (!known) throw UsageError{flag + ": unknown flag (see --help)"};
    if (i + 1 >= argc) throw UsageError{flag + ": missing value"};
    const char* value = argv[++i];
    const std::string v = value;
    if (flag == "--controller") {
      if (v == "st-backstepping")
        o.run.controller = ControllerKind::kStateTransformation;
      else if (v == "saa-pd")
        o.run.controller = ControllerKind::kSmallAnglePd;
      else if (v == "geometric")
        o.run.controller = ControllerKind::kGeometric;
      else if (v == "st-so3")
        o.run.controller = ControllerKind::kStateTransformationSo3;
      else
        throw UsageError{flag + ": '" + v +
                         "' is not st-backstepping, saa-pd, geometric or st-so3"};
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
      else if (v == "flatness")
        o.run.derivatives = quadctl::ReferenceDerivatives::kFlatness;
      else
        throw UsageError{flag + ": '" + v + "' is not analytic, flatness, command-filter or none"};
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
    } else if (flag == "--integral") {
      if (v == "on")
        o.run.integral = true;
      else if (v == "off")
        o.run.integral = false;
      else
        throw UsageError{flag + ": '" + v + "' is not on or off"};
    } else if (flag == "--preset") {
      if (v == "flight")
        o.run.flight_preset = true;
      else if (v == "paper")
        o.run.flight_preset = false;
      else
        throw UsageError{flag + ": '" + v + "' is not paper or flight"};
    } else if (flag == "--layout") {
      if (v == "plus")
        o.run.layout = quadctl::QuadrotorFrame::kPlus;
      else if (v == "x")
        o.run.layout = quadctl::QuadrotorFrame::kX;
      else
        throw UsageError{flag + ": '" + v + "' is not plus or x"};
    } else if (flag == "--output") {
      if (v == "rotor-speeds")
        o.run.output = quadctl::OutputMode::kRotorSpeeds;
      else if (v == "wrench")
        o.run.output = quadctl::OutputMode::kWrench;
      else if (v == "rates")
        o.run.output = quadctl::OutputMode::kBodyRates;
      else if (v == "attitude")
        o.run.output = quadctl::OutputMode::kAttitude;
      else if (v == "normalised-motors")
        o.run.output = quadctl::OutputMode::kNormalisedMotors;
      else
        throw UsageError{flag + ": '" + v +
                         "' is not rotor-speeds, wrench, rates, attitude or normalised-motors"};
    } else if (flag == "--wind") {
      o.run.faults.wind = parse_vector3(flag, v);
      for (const double f : o.run.faults.wind) {
        if (std::fabs(f) > kMaxAbsWind)
          throw UsageError{flag + ": each component must lie in [-100, 100] N"};
      }
    } else if (flag == "--latency") {
      const int n = parse_int(flag, value);
      if (n < 0 || n > quadctl::kMaxLatencyPeriods)
        throw UsageError{flag + ": must be an integer from 0 to " +
                         std::to_string(quadctl::kMaxLatencyPeriods) + " control periods"};
      o.run.faults.latency = n;
    } else if (flag == "--seed") {
      o.run.faults.seed = parse_seed(flag, value);
    } else if (flag == "--substeps") {
      const int n = parse_int(flag, value);
      if (n < 1 || n > 100000) throw UsageError{flag + ": must be an integer from 1 to 100000"};
      o.scenario.substeps = n;
    } else {
      const double x = parse_number(flag, value);
      if (flag == "--degrees") {
        if (std::fabs(x) > kMaxAbsDegrees) throw UsageError{flag + ": must lie in [-1e6, 1e6]"};
        o.scenario.degrees = x;
      } else if (flag == "--duration") {
        if (!(x > 0.0)) throw UsageError{flag + ": must be positive"};
        if (x > kMaxDuration) throw UsageError{flag + ": must not exceed 1e6 s"};
        o.scenario.duration = x;
      } else if (flag == "--radius") {
        if (x < 0.0) throw UsageError{flag + ": must not be negative"};
        if (x > kMaxRadius) throw UsageError{flag + ": must not exceed 1e4 m"};
        o.scenario.radius = x;
      } else if (flag == "--climb-rate") {
        if (std::fabs(x) > kMaxAbsClimbRate) {
          throw UsageError{flag + ": must lie in [-100, 100] m/s"};
        }
        o.scenario.climb_rate = x;
      } else if (flag == "--yaw-rate") {
        if (std::fabs(x) > kMaxAbsYawRate) {
          throw UsageError{flag + ": must lie in [-100, 100] rad/s"};
        }
        o.scenario.yaw_rate = x;
      } else if (flag == "--dt") {
        if (!(x > 0.0)) throw UsageError{flag + ": must be positive"};
        o.scenario.dt = x;
      } else if (flag == "--mass-error" || flag == "--inertia-error") {
        if (!(x >= kMinRelativeError && x <= kMaxRelativeError))
          throw UsageError{
              flag + ": must lie in [-0.9, 9] (the plant's value is (1 + F) times the nominal)"};
        (flag == "--mass-error" ? o.run.faults.mass_error : o.run.faults.inertia_error) = x;
      } else if (flag == "--noise") {
        if (!(x >= 0.0 && x <= kMaxNoiseScale)) throw UsageError{flag + ": must lie in [0, 100]"};
        o.run.faults.noise = x;
      } else if (flag == "--rotor-lag") {
        if (!(x >= 0.0 && x <= kMaxRotorLag)) throw UsageError{flag + ": must lie in [0, 1] s"};
        o.run.faults.rotor_lag = x;
      } else if (flag == "--rate-gain") {
        if (!(x > 0.0 && x <= 1000.0)) throw UsageError{flag + ": must lie in (0, 1000] 1/s"};
        o.run.rate_gain = x;
      } else if (flag == "--initial-tilt") {
        if (!(std::fabs(x) < 90.0)) throw UsageError{flag + ": must lie in (-90, 90) degrees"};
        o.run.faults.initial_roll_deg = x;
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
  if (o.run.controller == ControllerKind::kGeometric && (o.run.integral || o.run.flight_preset))
    throw UsageError{std::string(o.run.integral ? "--integral" : "--preset") +
                     ": the geometric controller has no disturbance estimation or flight preset"};
  check_reference(o.scenario);
  // By identity, not by spelling (./out.csv, a hard or symbolic link); two character devices
  // (both to /dev/null, say) are fine.
  if (!o.csv_path.empty() && !o.summary_path.empty() &&
      quadctl_examples::same_file(o.csv_path, o.summary_path) &&
      !quadctl_examples::is_character_device(o.csv_path)) {
    throw UsageError{"--summary: must not be the same file as --csv"};
  }
  return o;
}

/// The human-readable result of one run (printed on stdout).
std::string human_report(const Scenario& sc, const RunOptions& opt, const RunOutcome& r) {
  const quadctl::TrackingSummary<double>& m = r.summary;
  char head[256];
  std::string frame;
  if (opt.layout != quadctl::QuadrotorFrame::kPlus ||
      opt.output != quadctl::OutputMode::kRotorSpeeds) {
    frame = std::string(", ") + quadctl::to_string(opt.layout) + " frame, output " +
            quadctl::to_string(opt.output);
  }
  std::snprintf(head, sizeof head,
                "%s on the %s model%s: %.10g degrees in %.3g s (r = %.3g m, v_z = %.3g m/s)\n",
                quadctl_examples::to_string(opt.controller), quadctl_examples::to_string(opt.model),
                frame.c_str(), sc.degrees, sc.duration, sc.radius, sc.climb_rate);
  char body[512];
  std::snprintf(body, sizeof body,
                "  rms_error_m        %.6f\n  steady_rms_error_m %.6f\n  max_error_m        %.6f\n"
                "  final_error_m      %.6f\n  max_ref_tilt_deg   %.3f\n  max_tilt_deg       %.3f\n"
                "  max_thrust_N       %.4f\n  min_thrust_N       %.4f\n  guarded_steps      %lld\n"
                "  error_steps        %lld\n",
                m.rms_error_m, m.steady_rms_error_m, m.max_error_m, m.final_error_m,
                m.max_ref_tilt_deg, m.max_tilt_deg, m.max_thrust_N, m.min_thrust_N,
                static_cast<long long>(m.guarded_steps), static_cast<long long>(m.error_steps));
  return std::string(head) + body;
}

/// Runs what `o` asks for (already checked by parse()); returns the exit status.
int execute(const Options& o) {
  AtomicFile csv;
  AtomicFile summary;
  if (!o.csv_path.empty() && !csv.open(o.csv_path)) {
    std::fprintf(stderr, "circle_tracking: --csv: cannot write '%s': %s\n", o.csv_path.c_str(),
                 csv.error_message());
    return kExitUsage;
  }
  if (!o.summary_path.empty() && !summary.open(o.summary_path)) {
    std::fprintf(stderr, "circle_tracking: --summary: cannot write '%s': %s\n",
                 o.summary_path.c_str(), summary.error_message());
    return kExitUsage;
  }
  if (csv.is_open()) {
    std::fprintf(csv.get(), "%s%s\n", quadctl_examples::csv_header(),
                 o.compare ? ",controller" : "");
  }

  std::vector<RunOptions> runs{o.run};
  if (o.compare) {
    // The paper's comparison (state transformation, then SAA), and the geometric controller
    // third when it was asked for.
    RunOptions st = o.run;
    st.controller = ControllerKind::kStateTransformation;
    RunOptions saa = o.run;
    saa.controller = ControllerKind::kSmallAnglePd;
    runs = {st, saa};
    if (o.run.controller == ControllerKind::kGeometric ||
        o.run.controller == ControllerKind::kStateTransformationSo3)
      runs.push_back(o.run);
  }

  std::string summary_text = o.compare ? "{" : "";
  std::string table = quadctl_examples::markdown_header("controller");
  std::string report;  // stdout, printed once the outputs are committed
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
    if (r.first_error_period != 0) {
      std::fprintf(
          stderr, "circle_tracking: %s; no output file committed\n",
          quadctl_examples::controller_error_message(quadctl_examples::to_string(opt.controller), r)
              .c_str());
      return kExitControllerError;
    }
    const char* bad_metric = nullptr;
    if (!quadctl_examples::metrics_finite(r.summary, &bad_metric)) {
      // Cannot happen within the input bounds; never write a non-finite number.
      std::fprintf(stderr,
                   "circle_tracking: %s: the simulation left its valid domain: %s is not "
                   "finite\n",
                   quadctl_examples::to_string(opt.controller), bad_metric);
      return kExitDomain;
    }
    if (o.compare) {
      if (k > 0) summary_text += ", ";
      summary_text += std::string("\"") + quadctl_examples::to_string(opt.controller) +
                      "\": " + quadctl_examples::summary_json(o.scenario, opt, r);
      table +=
          quadctl_examples::markdown_row(quadctl_examples::to_string(opt.controller), r.summary);
    } else {
      summary_text = quadctl_examples::summary_json(o.scenario, opt, r);
      report = human_report(o.scenario, opt, r);
    }
  }
  if (o.compare) {
    summary_text += "}";
    char head[256];
    std::snprintf(
        head, sizeof head,
        "Scenario: %.10g degrees in %.3g s, r = %.3g m, v_z = %.3g m/s, yaw rate %.3g rad/s, "
        "dt = %.3g s, %s model\n\n",
        o.scenario.degrees, o.scenario.duration, o.scenario.radius, o.scenario.climb_rate,
        o.scenario.yaw_rate, o.scenario.dt, quadctl_examples::to_string(o.run.model));
    report = head + table;
  }
  if (summary.is_open()) std::fprintf(summary.get(), "%s\n", summary_text.c_str());

  // Two-phase commit: every output is flushed and closed without error before any of them
  // is renamed into place, so a failing output leaves every final name as it was.
  struct Output {
    const char* flag;
    const std::string* path;
    AtomicFile* file;
  };
  const Output outputs[] = {{"--csv", &o.csv_path, &csv}, {"--summary", &o.summary_path, &summary}};
  for (const Output& out : outputs) {
    if (out.file->is_open() && !out.file->finish()) {
      std::fprintf(stderr, "circle_tracking: %s: could not write '%s': %s\n", out.flag,
                   out.path->c_str(), out.file->error_message());
      return kExitUsage;  // the destructors delete every temporary file
    }
  }
  for (const Output& out : outputs) {
    if (!out.path->empty() && !out.file->publish()) {
      std::fprintf(stderr, "circle_tracking: %s: could not write '%s': %s\n", out.flag,
                   out.path->c_str(), out.file->error_message());
      return kExitUsage;
    }
  }
  // After the outputs, which may be standard output itself (--csv /dev/stdout): the CSV is
  // then not interleaved with the report.
  std::fputs(report.c_str(), stdout);
  return 0;
}

int run(int argc, char** argv) {
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "circle_tracking: %s\n", e.message.c_str());
    return kExitUsage;
  }
  return execute(o);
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
