// The demo's robustness study (docs/scenarios-and-metrics.md S8): the controllers on a
// rigid-body plant that is not their model (mass, inertia, wind, sensor noise, rotor lag,
// latency), and the latency and rotor-lag margins: the largest delay each controller flies
// circle2160 with before it diverges.
#pragma once

#include "common/atomic_file.hpp"
#include "common/scenario_runner.hpp"

#include <cstdio>
#include <string>
#include <vector>

namespace quadctl_examples {

/// One row of the fault table.
struct FaultCase {
  const char* name;
  FaultOptions faults;
};

/// The cases of the fault table (circle2160, rigid body): each fault alone, then combined.
inline std::vector<FaultCase> fault_cases() {
  std::vector<FaultCase> cases;
  auto add = [&cases](const char* name, auto&& edit) {
    FaultOptions f;
    edit(f);
    cases.push_back(FaultCase{name, f});
  };
  add("nominal", [](FaultOptions&) {});
  add("mass +20 %", [](FaultOptions& f) { f.mass_error = 0.2; });
  add("mass -20 %", [](FaultOptions& f) { f.mass_error = -0.2; });
  add("wind 0.5 N along +x", [](FaultOptions& f) { f.wind = {{0.5, 0.0, 0.0}}; });
  add("inertia x1.3", [](FaultOptions& f) { f.inertia_error = 0.3; });
  add("inertia x0.7", [](FaultOptions& f) { f.inertia_error = -0.3; });
  add("sensor noise 1 (seed 1)", [](FaultOptions& f) {
    f.noise = 1.0;
    f.seed = 1;
  });
  add("rotor lag 30 ms", [](FaultOptions& f) { f.rotor_lag = 0.03; });
  add("latency 1 period", [](FaultOptions& f) { f.latency = 1; });
  add("combined: mass +20 %, wind, noise 1 (seed 1), lag 30 ms", [](FaultOptions& f) {
    f.mass_error = 0.2;
    f.wind = {{0.5, 0.0, 0.0}};
    f.noise = 1.0;
    f.seed = 1;
    f.rotor_lag = 0.03;
  });
  return cases;
}

/// A controller of the study: its label and run options (rigid body, rigid-body torque map).
struct StudyController {
  std::string label;
  RunOptions options;
};

inline StudyController study_controller(
    const std::string& label, ControllerKind c,
    quadctl::ReferenceDerivatives d = quadctl::ReferenceDerivatives::kAnalytic,
    bool flight_preset = false, bool integral = false) {
  StudyController s;
  s.options.flight_preset = flight_preset;
  s.options.integral = integral;
  s.label = label;
  s.options.controller = c;
  s.options.model = ModelKind::kRigidBody;
  s.options.derivatives = d;
  s.options.torque_mapping = quadctl::TorqueMapping::kRigidBody;
  return s;
}

/// The controllers of the margins table.
inline std::vector<StudyController> margin_controllers() {
  using quadctl::ReferenceDerivatives;
  return {
      study_controller("st-backstepping (analytic derivatives)",
                       ControllerKind::kStateTransformation),
      study_controller("st-backstepping (flatness derivatives)",
                       ControllerKind::kStateTransformation, ReferenceDerivatives::kFlatness),
      study_controller("st-so3 (analytic derivatives)", ControllerKind::kStateTransformationSo3),
      study_controller("st-so3 (flatness derivatives)", ControllerKind::kStateTransformationSo3,
                       ReferenceDerivatives::kFlatness),
      study_controller("saa-pd (analytic derivatives)", ControllerKind::kSmallAnglePd),
      study_controller("geometric (flatness feed-forward)", ControllerKind::kGeometric),
      study_controller("st-backstepping, flight preset", ControllerKind::kStateTransformation,
                       ReferenceDerivatives::kAnalytic, true),
      study_controller("st-so3, flight preset", ControllerKind::kStateTransformationSo3,
                       ReferenceDerivatives::kAnalytic, true),
      study_controller("saa-pd, flight preset", ControllerKind::kSmallAnglePd,
                       ReferenceDerivatives::kAnalytic, true),
      study_controller("saa-pd, integral on", ControllerKind::kSmallAnglePd,
                       ReferenceDerivatives::kAnalytic, false, true)};
}

/// A run diverged: it did not complete (it left the Euler domain or became non-finite), a step
/// reported an error, or its steady-state RMS error exceeds kDivergedSteadyRmsM.
constexpr double kDivergedSteadyRmsM = 0.5;
inline bool diverged(const RunOutcome& r) {
  return r.result.status != quadctl::SimulationStatus::kCompleted || r.error_periods > 0 ||
         !(r.summary.steady_rms_error_m <= kDivergedSteadyRmsM);
}

/// The sweeps of the margins table.
constexpr int kMaxLatencyPeriodsSwept = 12;  ///< 0 .. 120 ms at dt = 0.01 s
constexpr int kRotorLagStepsSwept = 30;      ///< τ = 0, 10, ..., 300 ms

/// The first value of a sweep at which the run diverges (index into the sweep), or -1.
template <class Edit>
int first_divergence(const Scenario& sc, const RunOptions& base, int count, Edit&& edit) {
  for (int i = 0; i <= count; ++i) {
    RunOptions o = base;
    edit(o.faults, i);
    if (diverged(run_scenario(sc, o))) return i;
  }
  return -1;
}

inline std::string margin_cell(int first, double step, const char* unit, int count) {
  char buf[96];
  if (first < 0) {
    std::snprintf(buf, sizeof buf, "none up to %.0f %s", step * count, unit);
  } else if (first == 0) {
    std::snprintf(buf, sizeof buf, "diverges at 0 %s", unit);
  } else {
    std::snprintf(buf, sizeof buf, "%.0f %s (diverges at %.0f)", step * (first - 1), unit,
                  step * first);
  }
  return buf;
}

/// The margins table: per controller, the largest latency and rotor lag flown without divergence
/// on circle2160 (rigid body).
inline std::string margins_table() {
  const Scenario sc;  // circle2160
  std::string md =
      "| controller (circle2160, rigid body) | latency flown [ms] | rotor lag flown [ms] |\n"
      "|---|---|---|\n";
  for (const StudyController& c : margin_controllers()) {
    const int latency = first_divergence(sc, c.options, kMaxLatencyPeriodsSwept,
                                         [](FaultOptions& f, int i) { f.latency = i; });
    const int lag = first_divergence(sc, c.options, kRotorLagStepsSwept,
                                     [](FaultOptions& f, int i) { f.rotor_lag = 0.01 * i; });
    md += "| " + c.label + " | " +
          margin_cell(latency, sc.dt * 1e3, "ms", kMaxLatencyPeriodsSwept) + " | " +
          margin_cell(lag, 10.0, "ms", kRotorLagStepsSwept) + " |\n";
  }
  return md;
}

/// The steady-state RMS error in millimetres with 3 significant digits; "left the domain" when
/// the run did not complete, "controller error" when a step reported one.
inline std::string mm_or_diverged(const RunOutcome& r) {
  if (r.result.status != quadctl::SimulationStatus::kCompleted) return "left the domain";
  if (r.error_periods > 0) return "controller error";
  char buf[32];
  const double mm = r.summary.steady_rms_error_m * 1e3;
  std::snprintf(buf, sizeof buf, mm < 10.0 ? "%.3g" : "%.0f", mm);
  return buf;
}

/// The fault table: steady-state RMS error [mm] per fault case and controller.
inline std::string fault_table(const std::vector<StudyController>& controllers) {
  const Scenario sc;
  std::string md = "| fault (circle2160, rigid body) |";
  std::string rule = "|---|";
  for (const StudyController& c : controllers) {
    md += " " + c.label + " |";
    rule += "---|";
  }
  md += "\n" + rule + "\n";
  for (const FaultCase& f : fault_cases()) {
    md += std::string("| ") + f.name + " |";
    for (const StudyController& c : controllers) {
      RunOptions o = c.options;
      o.faults = f.faults;
      md += " " + mm_or_diverged(run_scenario(sc, o)) + " |";
    }
    md += "\n";
  }
  return md;
}

/// Writes the combined case's per-period CSV for `c` to `path` (all or nothing); false on a write
/// error.
inline bool write_combined_csv(const std::string& path, const StudyController& c) {
  AtomicFile csv;
  if (!csv.open(path)) return false;
  std::fprintf(csv.get(), "%s\n", csv_header());
  RunOptions o = c.options;
  o.faults = fault_cases().back().faults;
  run_scenario(Scenario{}, o, csv.get());
  return csv.commit();
}

}  // namespace quadctl_examples
