// paper_comparison: the demo. Reproduces the paper's comparison (Figs. 2-9) and two studies
// (reference-angle derivatives, rigid-body plant), writing into OUTPUT_DIR:
//   <scenario>_<controller>.csv   one row per control period (paper model, analytic)
//   summary.json                  every run's metrics (docs/scenarios-and-metrics.md)
//   report.md                     the configuration, the tables, the paper's claims checked
//   plots.gp                      the gnuplot script for the figures (run by the demo target)
//   readme-<block>.md             the README's figure blocks (demo-table, demo-claims,
//                                 demo-studies, demo-robustness, demo-campaign), each ending
//                                 with the STAMP line
//   campaign/                     the Monte Carlo campaign (common/monte_carlo_demo.hpp):
//                                 campaign.json (a monte_carlo --config file), summary.json and
//                                 summary.md (as monte_carlo --summary, --markdown write them),
//                                 monte_carlo.gp and its data (as --plots), and the rotor-lag
//                                 sweep's divergence_rotor_lag.dat; plots.gp draws the figures
//                                 campaign_steady_rms_cdf.png, campaign_divergence_vs_rotor_lag.png
// and prints report.md to stdout. The campaign runs on every core; its results do not depend
// on how many there are.
//
// usage: paper_comparison OUTPUT_DIR [STAMP]
//
// Exit status (as circle_tracking's): 0 success; 2 bad usage or an output that cannot be
// written; 3 a run left its valid domain; 4 a controller reported an error flag; 5 the runs'
// configuration no longer matches examples/common/scenario_runner.hpp's; 1 the Monte Carlo
// campaign failed (an internal error; its diverged runs are results, not failures).
//
// Every verdict the report states is computed from the runs' metrics against the named
// thresholds below, and every configured value it prints is read from the configuration
// objects that the runs were given.

#include "common/atomic_file.hpp"
#include "common/monte_carlo_demo.hpp"
#include "common/monte_carlo_summary.hpp"
#include "common/robustness_study.hpp"
#include "common/scenario_runner.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <sys/stat.h>

namespace {

using quadctl::ReferenceDerivatives;
using quadctl::TorqueMapping;
using quadctl_examples::AtomicFile;
using quadctl_examples::ControllerKind;
using quadctl_examples::ModelKind;
using quadctl_examples::RunOptions;
using quadctl_examples::RunOutcome;
using quadctl_examples::Scenario;

// Thresholds of the verdicts (metres, ratios).
/// circle720, "no significant difference": both steady-state RMS errors below this.
constexpr double kNoSignificantDifferenceM = 0.010;
/// circle2160, "the SAA degrades": the SAA's steady-state RMS error at least this many times
/// the state transformation's, and above kNoSignificantDifferenceM.
constexpr double kDegradationFactor = 10.0;
/// The state transformation "tracks the circle": steady-state RMS error below this on both.
constexpr double kStTrackingM = 0.001;
/// The paper's gain rule, "similar reference-angle ranges and thrust": SAA/ST peak ratios
/// within [1/kSimilarRatio, kSimilarRatio].
constexpr double kSimilarRatio = 1.25;

/// Where every run starts (docs/scenarios-and-metrics.md): at rest, level, yaw 0, here.
const quadctl::Vector3<double> kStartPosition(0.0, 1.0, 0.0);

struct NamedRun {
  std::string study;
  std::string scenario_name;
  Scenario scenario;                         ///< circle and timing
  RunOptions options;                        ///< controller, plant, options (labels, JSON)
  quadctl::QuadrotorParametersd params;      ///< what the plant and the controller were given
  quadctl::ControllerConfigd config;         ///< what the controller was given
  quadctl::SimulationConfig<double> timing;  ///< what simulate() was given
  RunOutcome outcome;
};

NamedRun make_run(const std::string& study, double degrees, ControllerKind c, ModelKind m,
                  ReferenceDerivatives d, TorqueMapping t) {
  NamedRun r;
  r.study = study;
  r.scenario.degrees = degrees;
  char name[32];
  std::snprintf(name, sizeof name, "circle%.0f", degrees);
  r.scenario_name = name;
  r.options.controller = c;
  r.options.model = m;
  r.options.derivatives = d;
  r.options.torque_mapping = t;
  r.config.derivatives = d;
  r.config.torque_mapping = t;
  r.config.control_period = r.scenario.dt;
  r.timing.duration = r.scenario.duration;
  r.timing.control_period = r.scenario.dt;
  r.timing.substeps = r.scenario.substeps;
  return r;
}

/// The controller of a run, built from the configuration the report prints.
template <class Controller>
Controller make_controller(const NamedRun& r) {
  return Controller(r.params, r.config);
}
/// The geometric controller takes the same guards and period (its gains are its own defaults,
/// matched to the cascades' poles; it has no derivative or torque-map option).
template <>
quadctl::GeometricControllerd make_controller<quadctl::GeometricControllerd>(const NamedRun& r) {
  quadctl::GeometricConfigd config;
  config.limits = r.config.limits;
  config.control_period = r.config.control_period;
  return quadctl::GeometricControllerd(r.params, config);
}

template <class Controller, class Plant>
RunOutcome simulate_run(const NamedRun& r, std::FILE* csv) {
  Controller controller = make_controller<Controller>(r);
  const Plant plant(r.params);
  const Scenario& sc = r.scenario;
  const auto circle = quadctl::AscendingCircle<double>::from_degrees(
      sc.degrees, sc.duration, sc.radius, sc.climb_rate, sc.yaw_rate);
  quadctl::EulerState<double> start;
  start.position = kStartPosition;
  typename Plant::State state = Plant::from_euler_state(start);
  quadctl::TrackingMetrics<double> metrics(r.timing.duration);
  RunOutcome out;
  out.result = quadctl::simulate(plant, controller, circle, state, r.timing, [&](const auto& s) {
    metrics.add(s);
    if (csv != nullptr) quadctl_examples::detail::write_csv_row(csv, s, nullptr);
    return true;
  });
  out.summary = metrics.summary();
  return out;
}

RunOutcome simulate_run(const NamedRun& r, std::FILE* csv) {
  using quadctl::PaperModel;
  using quadctl::RigidBodyModel;
  using St = quadctl::StateTransformationController<double>;
  using Saa = quadctl::SmallAnglePdController<double>;
  using Geo = quadctl::GeometricController<double>;
  using StSo3 = quadctl::StateTransformationSo3Controller<double>;
  const bool paper = r.options.model == ModelKind::kPaper;
  switch (r.options.controller) {
    case ControllerKind::kStateTransformationSo3:
      return paper ? simulate_run<StSo3, PaperModel<double>>(r, csv)
                   : simulate_run<StSo3, RigidBodyModel<double>>(r, csv);
    case ControllerKind::kStateTransformation:
      return paper ? simulate_run<St, PaperModel<double>>(r, csv)
                   : simulate_run<St, RigidBodyModel<double>>(r, csv);
    case ControllerKind::kSmallAnglePd:
      return paper ? simulate_run<Saa, PaperModel<double>>(r, csv)
                   : simulate_run<Saa, RigidBodyModel<double>>(r, csv);
    case ControllerKind::kGeometric:
      break;
  }
  return paper ? simulate_run<Geo, PaperModel<double>>(r, csv)
               : simulate_run<Geo, RigidBodyModel<double>>(r, csv);
}

bool same_metrics(const quadctl::TrackingSummary<double>& a,
                  const quadctl::TrackingSummary<double>& b) {
  return a.rms_error_m == b.rms_error_m && a.steady_rms_error_m == b.steady_rms_error_m &&
         a.max_error_m == b.max_error_m && a.final_error_m == b.final_error_m &&
         a.max_ref_tilt_deg == b.max_ref_tilt_deg && a.max_tilt_deg == b.max_tilt_deg &&
         a.max_thrust_N == b.max_thrust_N && a.min_thrust_N == b.min_thrust_N &&
         a.guarded_steps == b.guarded_steps && a.error_steps == b.error_steps &&
         a.samples == b.samples;
}

std::string label(const NamedRun& r) {
  std::string s = quadctl_examples::to_string(r.options.controller);
  if (r.study == "ablation")
    s += std::string(", ") + quadctl_examples::to_string(r.options.derivatives);
  if (r.study == "rigid-body")
    s += std::string(", torque map ") + quadctl_examples::to_string(r.options.torque_mapping);
  if (r.study == "policies")
    s += std::string(", ") + quadctl_examples::to_string(r.options.derivatives) + " derivatives";
  return s;
}

const NamedRun& find(const std::vector<NamedRun>& runs,
                     const std::function<bool(const NamedRun&)>& pick) {
  for (const NamedRun& r : runs) {
    if (pick(r)) return r;
  }
  std::fputs("paper_comparison: internal error: a run the report needs is missing\n", stderr);
  std::abort();
}

// ---------------------------------------------------------------------------------------
// Number formatting

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

/// `v` rounded to three significant digits, without an exponent (1225 -> "1220", 0.0102 ->
/// "0.0102").
std::string sig3(double v) {
  if (!(std::isfinite(v)) || v == 0.0) return format("%g", v);
  const int e = static_cast<int>(std::floor(std::log10(std::fabs(v))));
  const double step = std::pow(10.0, e - 2);
  const double rounded = std::round(v / step) * step;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", e >= 2 ? 0 : 2 - e, rounded);
  return buf;
}

std::string mm(double metres) { return sig3(metres * 1e3) + " mm"; }
std::string deg(double radians) { return sig3(quadctl::rad_to_deg(radians)) + "°"; }
/// A configured value, as written (four significant digits at most).
std::string num(double v) { return format("%.4g", v); }
/// A configured angle [rad], in degrees.
std::string num_deg(double radians) { return num(quadctl::rad_to_deg(radians)) + "°"; }
std::string substeps(int n) {
  return std::to_string(n) + (n == 1 ? " RK4 sub-step" : " RK4 sub-steps");
}

const char* holds(bool ok) { return ok ? "**holds**" : "**does not hold**"; }

// ---------------------------------------------------------------------------------------
// Report parts

/// One line: the configuration shared by the runs of a table (read from `r`'s objects).
std::string configuration_line(const NamedRun& r) {
  const quadctl::BacksteppingGains<double>& g = r.config.gains;
  std::string s = "dt = " + num(r.timing.control_period) + " s with zero-order hold, " +
                  substeps(r.timing.substeps) + " per period, " + num(r.timing.duration) +
                  " s; gains k1, k2 = " + num(g.k1) + ", " + num(g.k2) + "; k3, k4 = " + num(g.k3) +
                  ", " + num(g.k4) + "; k7..k10 = " + num(g.k7) + ", " + num(g.k8) + ", " +
                  num(g.k9) + ", " + num(g.k10) + "; k11, k12 = " + num(g.k11) + ", " + num(g.k12) +
                  " (SAA: k_p = " + num(r.config.pd.kp) + ", k_d = " + num(r.config.pd.kd) +
                  "); reference tilt limit " + num_deg(r.config.limits.max_reference_tilt);
  return s;
}

std::string configuration_table(const std::vector<NamedRun>& runs) {
  const NamedRun& r = runs.front();
  const quadctl::ControllerConfigd& c = r.config;
  const quadctl::BacksteppingGains<double>& g = c.gains;
  const quadctl::QuadrotorParametersd& p = r.params;
  const NamedRun& filtered = find(runs, [](const NamedRun& x) {
    return x.config.derivatives == ReferenceDerivatives::kCommandFilter;
  });
  std::string t = "| quantity | value |\n|---|---|\n";
  auto row = [&t](const std::string& k, const std::string& v) {
    t += "| " + k + " | " + v + " |\n";
  };
  row("control period dt",
      num(r.timing.control_period) + " s, zero-order hold, " + substeps(r.timing.substeps));
  row("duration",
      num(r.timing.duration) + " s (steady state: t ≥ " + num(r.timing.duration / 2.0) + " s)");
  row("altitude gains k1, k2", num(g.k1) + ", " + num(g.k2));
  row("position gains k3, k4", num(g.k3) + ", " + num(g.k4));
  row("roll gains k7, k8", num(g.k7) + ", " + num(g.k8));
  row("pitch gains k9, k10", num(g.k9) + ", " + num(g.k10));
  row("yaw gains k11, k12", num(g.k11) + ", " + num(g.k12));
  row("SAA PD gains k_p, k_d", num(c.pd.kp) + ", " + num(c.pd.kd));
  row("reference tilt limit", num_deg(c.limits.max_reference_tilt));
  row("ũ1 floor", num(c.limits.min_collective_acceleration) + " m/s²");
  row("cos φ cos θ floor",
      num(c.limits.min_tilt_cosine) + " (" + num_deg(std::acos(c.limits.min_tilt_cosine)) + ")");
  row("command filter natural frequency (command-filter runs)",
      num(filtered.config.filter_natural_frequency) + " rad/s");
  row("mass, gravity", num(p.mass) + " kg, " + num(p.gravity) + " m/s²");
  row("inertia I_xx, I_yy, I_zz; rotor J", num(p.inertia_xx) + ", " + num(p.inertia_yy) + ", " +
                                               num(p.inertia_zz) + " kg·m²; " +
                                               num(p.rotor_inertia) + " kg·m²");
  row("arm l, thrust factor b, drag factor d", num(p.arm_length) + " m, " + num(p.thrust_factor) +
                                                   " N·s², " + num(p.drag_factor) + " N·m·s²");
  row("rotor speeds", num(p.min_rotor_speed) + "–" + num(p.max_rotor_speed) + " rad/s");
  row("circle", "r = " + num(r.scenario.radius) + " m, v_z = " + num(r.scenario.climb_rate) +
                    " m/s, yaw rate " + num(r.scenario.yaw_rate) + " rad/s; start at rest at (" +
                    num(kStartPosition.x()) + ", " + num(kStartPosition.y()) + ", " +
                    num(kStartPosition.z()) + ")");
  return t;
}

/// The paper's claims, checked against the thresholds above: Markdown bullets.
std::string claims(const std::vector<NamedRun>& runs) {
  auto paper = [&runs](const char* scenario, ControllerKind c) -> const NamedRun& {
    return find(runs, [scenario, c](const NamedRun& r) {
      return r.study == "paper" && r.scenario_name == scenario && r.options.controller == c;
    });
  };
  const ControllerKind kSt = ControllerKind::kStateTransformation;
  const ControllerKind kSaa = ControllerKind::kSmallAnglePd;
  const quadctl::TrackingSummary<double>& st720 = paper("circle720", kSt).outcome.summary;
  const quadctl::TrackingSummary<double>& saa720 = paper("circle720", kSaa).outcome.summary;
  const NamedRun& saa2160_run = paper("circle2160", kSaa);
  const quadctl::TrackingSummary<double>& st2160 = paper("circle2160", kSt).outcome.summary;
  const quadctl::TrackingSummary<double>& saa2160 = saa2160_run.outcome.summary;

  std::string md;
  const bool small_ok = st720.steady_rms_error_m < kNoSignificantDifferenceM &&
                        saa720.steady_rms_error_m < kNoSignificantDifferenceM;
  md +=
      "- **circle720** (\"no significant difference when the reference angles are small\"): "
      "steady-state RMS error " +
      mm(st720.steady_rms_error_m) + " with the state transformation, " +
      mm(saa720.steady_rms_error_m) + " with the SAA; " +
      (small_ok ? "both below " : "not both below ") + num(kNoSignificantDifferenceM * 1e3) +
      " mm: the claim " + holds(small_ok) + ".\n";

  const double ratio = saa2160.steady_rms_error_m / st2160.steady_rms_error_m;
  const bool degrades =
      ratio >= kDegradationFactor && saa2160.steady_rms_error_m > kNoSignificantDifferenceM;
  md +=
      "- **circle2160** (\"the SAA degrades when the angles are large\"): the SAA's "
      "steady-state RMS error is **" +
      sig3(ratio) + "×** that of the state transformation (" + mm(saa2160.steady_rms_error_m) +
      " vs " + mm(st2160.steady_rms_error_m) + "); " + (degrades ? "at least " : "not at least ") +
      num(kDegradationFactor) + "× and " +
      (saa2160.steady_rms_error_m > kNoSignificantDifferenceM ? "above " : "not above ") +
      num(kNoSignificantDifferenceM * 1e3) + " mm: the claim " + holds(degrades) + ".\n";

  const bool st_tracks =
      st720.steady_rms_error_m < kStTrackingM && st2160.steady_rms_error_m < kStTrackingM;
  md += std::string("- The state transformation's steady-state RMS error is ") +
        (st_tracks ? "below " : "not below ") + num(kStTrackingM * 1e3) + " mm" +
        " on both circles (" + mm(st720.steady_rms_error_m) + ", " + mm(st2160.steady_rms_error_m) +
        ").\n";

  // Why the SAA sags: it drops the 1/(cos φ cos θ) of eq. (11). In steady state the circle
  // needs the tilt atan(r ω² / g); the vertical thrust is then short by g (1 − cos tilt), and
  // the altitude loop (PD-equivalent k_p = 1 + k1 k2) settles at a sag of shortfall / k_p.
  const Scenario& sc = saa2160_run.scenario;
  const double omega = quadctl::deg_to_rad(sc.degrees) / sc.duration;
  const double g = saa2160_run.params.gravity;
  const double tilt = std::atan(sc.radius * omega * omega / g);
  const double shortfall = g * (1.0 - std::cos(tilt));
  const quadctl::Vector2<double> alt_pd =
      quadctl::pd_equivalent_gains(saa2160_run.config.gains.k1, saa2160_run.config.gains.k2);
  const double sag = shortfall / alt_pd.x();
  md +=
      "- Why: the SAA drops the 1/(cos φ cos θ) of eq. (11). circle2160 needs a tilt of "
      "atan(r ω²/g) = " +
      deg(tilt) + " (ω = " + sig3(quadctl::rad_to_deg(omega)) +
      "°/s), at which the vertical thrust is short by g(1 − cos " + deg(tilt) +
      ") = " + sig3(shortfall) + " m/s²; the altitude loop (k_p = 1 + k1 k2 = " + num(alt_pd.x()) +
      ") holds that as a sag of " + mm(sag) + ", " +
      sig3(100.0 * sag / saa2160.steady_rms_error_m) + " % of the SAA's steady-state RMS error.\n";

  const double tilt_ratio = saa2160.max_ref_tilt_deg / st2160.max_ref_tilt_deg;
  const double thrust_ratio = saa2160.max_thrust_N / st2160.max_thrust_N;
  auto similar = [](double x) { return x <= kSimilarRatio && x >= 1.0 / kSimilarRatio; };
  const bool gain_rule = similar(tilt_ratio) && similar(thrust_ratio);
  md +=
      "- The paper's gain rule (similar reference-angle ranges and thrust), circle2160: peak "
      "reference tilt SAA/ST = " +
      format("%.2f", tilt_ratio) + " (" + format("%.2f", saa2160.max_ref_tilt_deg) + "° vs " +
      format("%.2f", st2160.max_ref_tilt_deg) + "°, in the start-up transient), peak thrust " +
      "SAA/ST = " + format("%.2f", thrust_ratio) + "; " +
      (gain_rule ? "both within " : "not both within ") + "a factor " + num(kSimilarRatio) +
      ": the rule " + holds(gain_rule) + ".\n";

  std::int64_t guarded = 0;
  int paper_runs = 0;
  for (const NamedRun& r : runs) {
    if (r.study != "paper") continue;
    guarded += r.outcome.summary.guarded_steps + r.outcome.summary.error_steps;
    ++paper_runs;
  }
  md += guarded == 0 ? "- No guard acted in any of these " + std::to_string(paper_runs) +
                           " runs (`guarded_steps` = `error_steps` = 0).\n"
                     : "- Guards acted in " + std::to_string(guarded) +
                           " control periods of these runs (`guarded_steps` + `error_steps`).\n";
  return md;
}

/// The README's table of the paper-model runs, with the configuration it was run with.
std::string demo_table(const std::vector<NamedRun>& runs) {
  const NamedRun& first = find(runs, [](const NamedRun& r) { return r.study == "paper"; });
  std::string md = "Paper model, eq. (3); " + configuration_line(first) +
                   "; metrics of [docs/scenarios-and-metrics.md](docs/scenarios-and-metrics.md); "
                   "errors in m.\n\n";
  md += quadctl_examples::markdown_header("scenario, controller");
  for (const NamedRun& r : runs) {
    if (r.study == "paper")
      md += quadctl_examples::markdown_row(r.scenario_name + ", " + label(r), r.outcome.summary);
  }
  return md;
}

/// The README's table of the two studies (circle2160).
std::string demo_studies(const std::vector<NamedRun>& runs) {
  const ControllerKind kSt = ControllerKind::kStateTransformation;
  const quadctl::ControllerConfigd defaults;
  std::string md = "| study (circle2160) | steady_rms_error_m |\n|---|---|\n";
  auto row = [&md](const std::string& name, const NamedRun& r) {
    md += "| " + name + " | " + format("%.6f", r.outcome.summary.steady_rms_error_m) + " |\n";
  };
  for (ReferenceDerivatives d :
       {ReferenceDerivatives::kAnalytic, ReferenceDerivatives::kCommandFilter,
        ReferenceDerivatives::kNone}) {
    const NamedRun& r = find(runs, [d, kSt](const NamedRun& x) {
      return x.study == "ablation" && x.options.controller == kSt && x.config.derivatives == d;
    });
    std::string name =
        std::string("reference-angle derivatives: ") + quadctl_examples::to_string(d);
    if (d == ReferenceDerivatives::kCommandFilter)
      name += " (" + num(r.config.filter_natural_frequency) + " rad/s)";
    if (d == ReferenceDerivatives::kNone) name += " (zero)";
    if (d == defaults.derivatives) name += " (default)";
    row(name, r);
  }
  auto rigid = [&runs](ControllerKind c, TorqueMapping t) -> const NamedRun& {
    return find(runs, [c, t](const NamedRun& x) {
      return x.study == "rigid-body" && x.options.controller == c && x.config.torque_mapping == t;
    });
  };
  row("rigid-body plant, rigid-body torque map", rigid(kSt, TorqueMapping::kRigidBody));
  row("rigid-body plant, the paper's torque map", rigid(kSt, TorqueMapping::kPaperModel));
  row("rigid-body plant, SAA baseline (rigid-body torque map)",
      rigid(ControllerKind::kSmallAnglePd, TorqueMapping::kRigidBody));
  for (const ModelKind m : {ModelKind::kRigidBody, ModelKind::kPaper}) {
    const NamedRun& r = find(
        runs, [m](const NamedRun& x) { return x.study == "geometric" && x.options.model == m; });
    row(std::string("geometric SE(3) controller, ") + quadctl_examples::to_string(m) +
            (m == ModelKind::kPaper ? " model" : " plant"),
        r);
  }
  row("rigid-body plant, state transformation + geometric SO(3) attitude law (st-so3)",
      find(runs, [](const NamedRun& x) {
        return x.study == "policies" &&
               x.options.controller == ControllerKind::kStateTransformationSo3;
      }));
  row("rigid-body plant, state transformation, flatness derivatives",
      find(runs, [](const NamedRun& x) {
        return x.study == "policies" && x.config.derivatives == ReferenceDerivatives::kFlatness;
      }));
  return md;
}

/// The runs of the combined-case figure: CSV name and legend.
struct CombinedFigureRun {
  const char* file;
  const char* title;
  ControllerKind controller;
  bool flight_preset;
  bool integral;
};
/// The paper's laws and the geometric controller, as they are (no estimation).
const std::vector<CombinedFigureRun> kCombinedFigure = {
    {"st-backstepping", "backstepping + state transformation", ControllerKind::kStateTransformation,
     false, false},
    {"saa-pd", "PD + small-angle assumption", ControllerKind::kSmallAnglePd, false, false},
    {"geometric", "geometric SE(3)", ControllerKind::kGeometric, false, false}};
/// The same with disturbance estimation.
const std::vector<CombinedFigureRun> kCombinedFlightFigure = {
    {"st-backstepping+flight", "state transformation, flight preset",
     ControllerKind::kStateTransformation, true, false},
    {"saa-pd+flight", "SAA PD, flight preset", ControllerKind::kSmallAnglePd, true, false},
    {"saa-pd+integral", "SAA PD, integral action", ControllerKind::kSmallAnglePd, false, true}};

/// The gnuplot script of every figure; `campaign` draws the Monte Carlo campaign's.
std::string plots_script(const std::string& campaign) {
  std::string g;
  g += "# gnuplot script written by paper_comparison; run from the output folder.\n";
  g += "set terminal pngcairo size 900,640 enhanced font 'DejaVu Sans,11'\n";
  g += "set datafile separator ','\nset key top left box opaque\nset grid\n";
  const char* scenarios[] = {"circle720", "circle2160"};
  const char* controllers[] = {"st-backstepping", "saa-pd"};
  const char* titles[] = {"Backstepping with state transformation",
                          "PD with small-angle assumption"};
  for (const char* sc : scenarios) {
    for (int c = 0; c < 2; ++c) {
      const std::string base = std::string(sc) + "_" + controllers[c];
      g += "set output '" + base + "_path.png'\n";
      g += "set title '" + std::string(titles[c]) + ": 3-D path (" + sc + ")'\n";
      g += "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset zlabel 'z [m]' rotate by 90\n";
      g += "set view 60,30\nset xrange [-1.5:1.5]\nset yrange [-1.5:1.5]\nset zrange [*:*]\n";
      g += "splot '" + base +
           ".csv' every ::1 using 5:6:7 with lines lw 2 lc rgb '#d62728' title "
           "'reference', '' every ::1 using 2:3:4 with lines lw 1.5 lc rgb '#1f77b4' title "
           "'quadrotor'\n";
      g += "unset zlabel\nset xrange [*:*]\nset yrange [*:*]\n";
      g += "set output '" + base + "_reference_angles.png'\n";
      g += "set title '" + std::string(titles[c]) + ": reference angles (" + sc + ")'\n";
      g += "set xlabel 't [s]'\nset ylabel 'angle [deg]'\nset key top right horizontal box "
           "opaque\nset offsets 0,0,8,0\n";
      g += "plot '" + base +
           ".csv' every ::1 using 1:($11*180/pi) with lines lw 1.5 title "
           "'{/Symbol f}_d (roll)', '' every ::1 using 1:($12*180/pi) with lines lw 1.5 title "
           "'{/Symbol q}_d (pitch)', '' every ::1 using 1:($8*180/pi) with lines dt 2 title "
           "'{/Symbol f}', '' every ::1 using 1:($9*180/pi) with lines dt 2 title '{/Symbol q}'\n";
      g += "set key top left box opaque\nset offsets 0,0,0,0\n";
    }
    const std::string sc_s = sc;
    g += "set output '" + sc_s + "_error_overlay.png'\n";
    g += "set title 'Position error |P - P_d| (" + sc_s + ")'\n";
    g += "set xlabel 't [s]'\nset ylabel 'error [m]'\nset logscale y\nset yrange [1e-6:*]\n"
         "set format y '10^{%T}'\nset key top right box opaque\n";
    g +=
        "plot '" + sc_s +
        "_st-backstepping.csv' every ::1 using 1:18 with lines lw 1.5 title "
        "'backstepping + state transformation', '" +
        sc_s +
        "_saa-pd.csv' every ::1 using 1:18 with lines lw 1.5 title 'PD + small-angle assumption'\n";
    g += "unset logscale y\nset yrange [*:*]\nset format y '%g'\nset key top left box opaque\n";
  }
  // The robustness study's combined case (S8).
  g += "set output 'robustness_combined_error.png'\n";
  g += "set title 'Position error, circle2160 on a plant that is not the model: mass +20 %, "
       "wind 0.5 N, noise 1, rotor lag 30 ms'\n";
  g += "set xlabel 't [s]'\nset ylabel 'error [m]'\nset logscale y\nset yrange [1e-4:3]\n"
       "set format y '10^{%T}'\nset key bottom right box opaque\n";
  std::string plot = "plot ";
  std::vector<CombinedFigureRun> all = kCombinedFigure;
  all.insert(all.end(), kCombinedFlightFigure.begin(), kCombinedFlightFigure.end());
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i > 0) plot += ", ";
    plot += "'robustness_combined_" + std::string(all[i].file) +
            ".csv' every ::1 using 1:18 with lines lw 1.5" +
            (i >= kCombinedFigure.size() ? " dt 1" : " dt 2") + " title '" + all[i].title + "'";
  }
  g += plot + "\n";
  g += "unset logscale y\nset yrange [*:*]\nset format y '%g'\nset key top left box opaque\n";
  // The Monte Carlo campaign (its data in campaign/).
  g += campaign;
  return g;
}

bool write_file(const std::string& path, const std::string& text) {
  AtomicFile f;
  if (!f.open(path)) return false;
  std::fputs(text.c_str(), f.get());
  return f.commit();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::fputs("usage: paper_comparison OUTPUT_DIR [STAMP]\n", stderr);
    return 2;
  }
  const std::string dir = argv[1];
  const std::string stamp =
      argc == 3 ? argv[2] : "<sub>Generated by paper_comparison (no stamp given).</sub>";
  const ReferenceDerivatives kA = ReferenceDerivatives::kAnalytic;
  const TorqueMapping kPaperMap = TorqueMapping::kPaperModel;
  const TorqueMapping kRigidMap = TorqueMapping::kRigidBody;
  const ControllerKind kSt = ControllerKind::kStateTransformation;
  const ControllerKind kSaa = ControllerKind::kSmallAnglePd;
  const ModelKind kPaper = ModelKind::kPaper;
  const ModelKind kRigid = ModelKind::kRigidBody;

  std::vector<NamedRun> runs;
  for (double deg : {720.0, 2160.0}) {
    for (ControllerKind c : {kSt, kSaa})
      runs.push_back(make_run("paper", deg, c, kPaper, kA, kPaperMap));
  }
  for (ControllerKind c : {kSt, kSaa}) {
    for (ReferenceDerivatives d :
         {kA, ReferenceDerivatives::kCommandFilter, ReferenceDerivatives::kNone}) {
      runs.push_back(make_run("ablation", 2160.0, c, kPaper, d, kPaperMap));
    }
  }
  for (ControllerKind c : {kSt, kSaa}) {
    runs.push_back(make_run("rigid-body", 2160.0, c, kRigid, kA, kRigidMap));
  }
  runs.push_back(make_run("rigid-body", 2160.0, kSt, kRigid, kA, kPaperMap));
  for (const ModelKind m : {kRigid, kPaper}) {
    runs.push_back(make_run("geometric", 2160.0, ControllerKind::kGeometric, m, kA, kRigidMap));
  }
  runs.push_back(
      make_run("policies", 2160.0, ControllerKind::kStateTransformationSo3, kRigid, kA, kRigidMap));
  runs.push_back(
      make_run("policies", 2160.0, kSt, kRigid, ReferenceDerivatives::kFlatness, kRigidMap));

  for (NamedRun& r : runs) {
    const quadctl::Validation v = quadctl::validate(r.config);
    if (!v) {
      std::fprintf(stderr, "paper_comparison: invalid configuration: %s %s\n", v.field, v.problem);
      return 2;
    }
    AtomicFile csv;
    const bool keep_csv = r.study == "paper";
    const std::string path = dir + "/" + r.scenario_name + "_" +
                             quadctl_examples::to_string(r.options.controller) + ".csv";
    if (keep_csv) {
      if (!csv.open(path)) {
        std::fprintf(stderr, "paper_comparison: cannot write '%s'\n", path.c_str());
        return 2;
      }
      std::fprintf(csv.get(), "%s\n", quadctl_examples::csv_header());
    }
    r.outcome = simulate_run(r, csv.get());
    if (r.outcome.result.status != quadctl::SimulationStatus::kCompleted) {
      std::fprintf(stderr, "paper_comparison: %s %s left its valid domain at t = %.3f s: %s\n",
                   r.scenario_name.c_str(), label(r).c_str(), r.outcome.result.end_time,
                   quadctl::to_string(r.outcome.result.status));
      return 3;
    }
    // The configuration printed below is the one given to the run; circle_tracking runs the
    // same scenario through run_scenario(), which builds its own. They must agree; the shared
    // runner's outcome (with its controller-error record) is the one reported.
    const RunOutcome shared = quadctl_examples::run_scenario(r.scenario, r.options);
    if (!same_metrics(shared.summary, r.outcome.summary)) {
      std::fprintf(stderr,
                   "paper_comparison: %s %s: the metrics differ from run_scenario()'s; the "
                   "configuration here no longer matches examples/common/scenario_runner.hpp\n",
                   r.scenario_name.c_str(), label(r).c_str());
      return 5;
    }
    r.outcome = shared;
    const std::string error = quadctl_examples::controller_error_message(
        quadctl_examples::to_string(r.options.controller), r.outcome);
    if (!error.empty()) {
      std::fprintf(stderr, "paper_comparison: %s %s: %s\n", r.scenario_name.c_str(),
                   label(r).c_str(), error.c_str());
      return 4;
    }
    if (keep_csv && !csv.commit()) {
      std::fprintf(stderr, "paper_comparison: could not write '%s'\n", path.c_str());
      return 2;
    }
  }

  // summary.json: every run, tagged with its study and scenario.
  std::string json = "{\"runs\": [\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const NamedRun& r = runs[i];
    std::string obj = quadctl_examples::summary_json(r.scenario, r.options, r.outcome);
    obj.insert(1, "\"study\": \"" + r.study + "\", \"scenario\": \"" + r.scenario_name + "\", ");
    json += "  " + obj + (i + 1 < runs.size() ? ",\n" : "\n");
  }
  json += "]}\n";

  const std::string table = demo_table(runs);
  const std::string checked = claims(runs);
  const std::string studies = demo_studies(runs);

  // The robustness study (S8): the fault table, the margins, the combined case's error.
  std::vector<quadctl_examples::StudyController> fault_controllers;
  for (const CombinedFigureRun& c : kCombinedFigure) {
    fault_controllers.push_back(quadctl_examples::study_controller(c.file, c.controller));
    if (!quadctl_examples::write_combined_csv(dir + "/robustness_combined_" + c.file + ".csv",
                                              fault_controllers.back())) {
      std::fprintf(stderr, "paper_comparison: cannot write into '%s'\n", dir.c_str());
      return 2;
    }
  }
  fault_controllers.push_back(
      quadctl_examples::study_controller("st-so3", ControllerKind::kStateTransformationSo3));
  for (const CombinedFigureRun& c : kCombinedFlightFigure) {
    fault_controllers.push_back(quadctl_examples::study_controller(
        c.file, c.controller, ReferenceDerivatives::kAnalytic, c.flight_preset, c.integral));
    if (!quadctl_examples::write_combined_csv(dir + "/robustness_combined_" + c.file + ".csv",
                                              fault_controllers.back())) {
      std::fprintf(stderr, "paper_comparison: cannot write into '%s'\n", dir.c_str());
      return 2;
    }
  }
  const std::string robustness =
      "Steady-state RMS error [mm] (t ≥ 10 s); the controllers get the nominal parameters, the "
      "rigid-body plant the faulty ones. The first four columns are the laws as the paper and Lee "
      "et al. give them (no disturbance estimation); `+flight` is ControllerConfig::for_flight() "
      "(force observer with thrust-scale estimate, inertia-scale estimate, flatness derivatives, "
      "attitude gains 10/s); `saa-pd+integral` the SAA with integral action (k_I = 2/s³). The "
      "SAA's 125 mm nominal error is its own altitude sag (no tilt compensation of the thrust): "
      "the observer's model includes the tilt and leaves it; integral action removes it.\n\n" +
      quadctl_examples::fault_table(fault_controllers) +
      "\nLatency and rotor-lag margins: the largest transport delay (controller to rotors) and "
      "first-order rotor time constant with which each controller flies circle2160 without "
      "diverging (diverged: the run left the Euler domain or became non-finite, a step reported "
      "an error, or the steady-state RMS error exceeds " +
      num(quadctl_examples::kDivergedSteadyRmsM) + " m):\n\n" + quadctl_examples::margins_table();

  // The Monte Carlo campaign (S8): every controller with its integral action off and on, on the
  // same seeded samples, and the rotor-lag sweep on those samples (common/monte_carlo_demo.hpp).
  namespace mc = quadctl_examples::monte_carlo;
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  mc::DemoCampaignResult campaign;
  try {
    campaign = mc::run_demo_campaign(mc::DemoCampaignSize{}, threads);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "paper_comparison: the Monte Carlo campaign failed: %s\n", e.what());
    return 1;
  }
  const std::string campaign_dir = dir + "/campaign";
  if (::mkdir(campaign_dir.c_str(), 0777) != 0 && errno != EEXIST) {
    std::fprintf(stderr, "paper_comparison: cannot create '%s'\n", campaign_dir.c_str());
    return 2;
  }
  std::vector<mc::PlotFile> campaign_files = campaign.plots;
  campaign_files.push_back({"campaign.json", mc::to_json(campaign.campaign).dump(2) + "\n"});
  campaign_files.push_back({"summary.json", mc::summary_text(campaign.summary)});
  campaign_files.push_back({"summary.md", mc::markdown_caption(campaign.summary) + "\n\n" +
                                              mc::markdown_table(campaign.summary)});
  campaign_files.push_back(mc::demo_sweep_file(campaign));
  for (const mc::PlotFile& f : campaign_files) {
    if (!write_file(campaign_dir + "/" + f.name, f.content)) {
      std::fprintf(stderr, "paper_comparison: cannot write into '%s'\n", campaign_dir.c_str());
      return 2;
    }
  }
  const std::string campaign_block = mc::demo_campaign_block(campaign);

  // report.md
  std::string md = "# quadctl: the paper's comparison, reproduced\n\n";
  md +=
      "Scenarios and metrics: docs/scenarios-and-metrics.md. Every value below is read from the "
      "configuration objects the runs were given.\n\n";
  md += "## Configuration\n\n" + configuration_table(runs);
  md += "\n## Paper model, eq. (3): state transformation vs small-angle assumption\n\n" + table;
  md += "\nThe paper's claims, checked:\n\n" + checked;
  md += "\n## Studies (circle2160)\n\n" + studies;
  md +=
      "\n### Ablation: how the attitude loop gets the reference-angle derivatives (circle2160)\n\n";
  md += quadctl_examples::markdown_header("controller, derivatives");
  for (const NamedRun& r : runs) {
    if (r.study == "ablation") md += quadctl_examples::markdown_row(label(r), r.outcome.summary);
  }
  const NamedRun& filtered = find(runs, [](const NamedRun& r) {
    return r.config.derivatives == ReferenceDerivatives::kCommandFilter;
  });
  md +=
      "\n`analytic` is the chain rule through eqs. (14)-(25) (the default); `command-filter` a "
      "critically damped second-order filter at " +
      num(filtered.config.filter_natural_frequency) +
      " rad/s; `none` sets the derivatives to zero.\n";
  md += "\n### Newton-Euler rigid body, eqs. (1)-(2) (circle2160)\n\n";
  md += quadctl_examples::markdown_header("controller, torque map");
  for (const NamedRun& r : runs) {
    if (r.study == "rigid-body") md += quadctl_examples::markdown_row(label(r), r.outcome.summary);
  }
  md +=
      "\n### Geometric SE(3) controller (Lee, Leok & McClamroch 2010; flatness feed-forward) "
      "(circle2160)\n\n";
  md += quadctl_examples::markdown_header("controller, plant");
  for (const NamedRun& r : runs) {
    if (r.study == "geometric")
      md += quadctl_examples::markdown_row(
          label(r) + ", " + quadctl_examples::to_string(r.options.model), r.outcome.summary);
  }
  md +=
      "\nIts moment is the rigid body's, so on the paper model, eq. (3), it meets a model that "
      "is not its own.\n";
  md +=
      "\n### Policies of the cascade: attitude law and derivative source (circle2160, rigid "
      "body)\n\n";
  md += quadctl_examples::markdown_header("controller, derivatives");
  for (const NamedRun& r : runs) {
    if (r.study == "policies") md += quadctl_examples::markdown_row(label(r), r.outcome.summary);
  }
  md +=
      "\n`st-so3` is the state transformation's position law with the geometric SO(3) attitude "
      "law; `flatness` takes the reference angles' derivatives from the reference alone.\n";
  md += "\n## Robustness: a plant that is not the model (circle2160)\n\n" + robustness;
  md += "\n![combined case](robustness_combined_error.png)\n";
  md +=
      "\n### Monte Carlo campaign (circle2160, rigid body; data in campaign/)\n\n" + campaign_block;
  md +=
      "\n![CDF of the steady-state RMS error](campaign_steady_rms_cdf.png)\n"
      "![divergence against the rotor lag](campaign_divergence_vs_rotor_lag.png)\n";
  md += "\n## Figures\n\n";
  for (const char* sc : {"circle720", "circle2160"}) {
    for (const char* c : {"st-backstepping", "saa-pd"}) {
      md += std::string("![") + sc + " " + c + " path](" + sc + "_" + c + "_path.png) ";
      md += std::string("![") + sc + " " + c + " reference angles](" + sc + "_" + c +
            "_reference_angles.png)\n\n";
    }
    md += std::string("![") + sc + " error overlay](" + sc + "_error_overlay.png)\n\n";
  }

  // The README's figure blocks: the text between its quadctl:begin/end markers.
  const std::string tail = "\n" + stamp + "\n";
  if (!write_file(dir + "/summary.json", json) || !write_file(dir + "/report.md", md) ||
      !write_file(dir + "/plots.gp",
                  plots_script(mc::demo_campaign_gnuplot(campaign, "campaign", "campaign_"))) ||
      !write_file(dir + "/readme-demo-table.md", table + tail) ||
      !write_file(dir + "/readme-demo-claims.md", checked + tail) ||
      !write_file(dir + "/readme-demo-studies.md", studies + tail) ||
      !write_file(dir + "/readme-demo-robustness.md", robustness + tail) ||
      !write_file(dir + "/readme-demo-campaign.md", campaign_block + tail)) {
    std::fprintf(stderr, "paper_comparison: cannot write into '%s'\n", dir.c_str());
    return 2;
  }
  std::fputs(md.c_str(), stdout);
  return 0;
}
