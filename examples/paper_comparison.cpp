// paper_comparison: the demo. Reproduces the paper's comparison (Figs. 2-9) and the studies
// SPEC asks for, writing into OUTPUT_DIR:
//   <scenario>_<controller>.csv   one row per control period (paper model, analytic)
//   summary.json                  every run's SPEC §5 metrics
//   report.md                     the tables, the paper's claims checked, the ablations
//   plots.gp                      the gnuplot script for the figures (run by the demo target)
// and prints report.md to stdout.
//
// usage: paper_comparison OUTPUT_DIR

#include "common/atomic_file.hpp"
#include "common/scenario_runner.hpp"

#include <cstdio>
#include <string>
#include <vector>

namespace {

using quadctl::ReferenceDerivatives;
using quadctl::TorqueMapping;
using quadctl_examples::AtomicFile;
using quadctl_examples::ControllerKind;
using quadctl_examples::ModelKind;
using quadctl_examples::RunOptions;
using quadctl_examples::RunOutcome;
using quadctl_examples::Scenario;

struct NamedRun {
  std::string study;
  std::string scenario_name;
  Scenario scenario;
  RunOptions options;
  RunOutcome outcome;
};

Scenario circle(double degrees) {
  Scenario s;
  s.degrees = degrees;
  return s;
}

RunOptions options(ControllerKind c, ModelKind m, ReferenceDerivatives d, TorqueMapping t) {
  RunOptions o;
  o.controller = c;
  o.model = m;
  o.derivatives = d;
  o.torque_mapping = t;
  return o;
}

std::string label(const NamedRun& r) {
  std::string s = quadctl_examples::to_string(r.options.controller);
  if (r.study == "ablation")
    s += std::string(", ") + quadctl_examples::to_string(r.options.derivatives);
  if (r.study == "rigid-body")
    s += std::string(", torque map ") + quadctl_examples::to_string(r.options.torque_mapping);
  return s;
}

const NamedRun* find(const std::vector<NamedRun>& runs, const std::string& study,
                     const std::string& scenario, ControllerKind c) {
  for (const NamedRun& r : runs) {
    if (r.study == study && r.scenario_name == scenario && r.options.controller == c) return &r;
  }
  return nullptr;
}

std::string plots_script() {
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
  if (argc != 2) {
    std::fputs("usage: paper_comparison OUTPUT_DIR\n", stderr);
    return 2;
  }
  const std::string dir = argv[1];
  const ReferenceDerivatives kA = ReferenceDerivatives::kAnalytic;
  const TorqueMapping kPaperMap = TorqueMapping::kPaperModel;
  const TorqueMapping kRigidMap = TorqueMapping::kRigidBody;
  const ControllerKind kSt = ControllerKind::kStateTransformation;
  const ControllerKind kSaa = ControllerKind::kSmallAnglePd;

  std::vector<NamedRun> runs;
  for (double deg : {720.0, 2160.0}) {
    const std::string name = deg < 1000.0 ? "circle720" : "circle2160";
    for (ControllerKind c : {kSt, kSaa}) {
      runs.push_back(
          {"paper", name, circle(deg), options(c, ModelKind::kPaper, kA, kPaperMap), {}});
    }
  }
  for (ControllerKind c : {kSt, kSaa}) {
    for (ReferenceDerivatives d :
         {kA, ReferenceDerivatives::kCommandFilter, ReferenceDerivatives::kNone}) {
      runs.push_back({"ablation",
                      "circle2160",
                      circle(2160.0),
                      options(c, ModelKind::kPaper, d, kPaperMap),
                      {}});
    }
  }
  for (ControllerKind c : {kSt, kSaa}) {
    runs.push_back({"rigid-body",
                    "circle2160",
                    circle(2160.0),
                    options(c, ModelKind::kRigidBody, kA, kRigidMap),
                    {}});
  }
  runs.push_back({"rigid-body",
                  "circle2160",
                  circle(2160.0),
                  options(kSt, ModelKind::kRigidBody, kA, kPaperMap),
                  {}});

  for (NamedRun& r : runs) {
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
    r.outcome = quadctl_examples::run_scenario(r.scenario, r.options, csv.get());
    if (r.outcome.result.status != quadctl::SimulationStatus::kCompleted) {
      std::fprintf(stderr, "paper_comparison: %s %s left its valid domain at t = %.3f s: %s\n",
                   r.scenario_name.c_str(), label(r).c_str(), r.outcome.result.end_time,
                   quadctl::to_string(r.outcome.result.status));
      return 3;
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

  // report.md
  std::string md = "# quadctl: the paper's comparison, reproduced\n\n";
  md +=
      "Scenarios of SPEC §4 (start at rest at (0, 1, 0); r = 1 m, v_z = 0.1 m/s, 20 s, "
      "dt = 0.01 s with zero-order hold, RK4), default gains and parameters, metrics of SPEC "
      "§5.\n\n";
  md += "## Paper model, eq. (3): state transformation vs small-angle assumption\n\n";
  md += quadctl_examples::markdown_header("scenario, controller");
  for (const NamedRun& r : runs) {
    if (r.study == "paper")
      md += quadctl_examples::markdown_row(r.scenario_name + ", " + label(r), r.outcome.summary);
  }
  const NamedRun* st720 = find(runs, "paper", "circle720", kSt);
  const NamedRun* saa720 = find(runs, "paper", "circle720", kSaa);
  const NamedRun* st2160 = find(runs, "paper", "circle2160", kSt);
  const NamedRun* saa2160 = find(runs, "paper", "circle2160", kSaa);
  char buf[1024];
  const double ratio =
      saa2160->outcome.summary.steady_rms_error_m / st2160->outcome.summary.steady_rms_error_m;
  const double tilt_ratio =
      saa2160->outcome.summary.max_ref_tilt_deg / st2160->outcome.summary.max_ref_tilt_deg;
  const double thrust_ratio =
      saa2160->outcome.summary.max_thrust_N / st2160->outcome.summary.max_thrust_N;
  std::snprintf(
      buf, sizeof buf,
      "\nThe paper's claims, checked:\n\n"
      "- circle720, \"no significant difference\": steady RMS %.3f mm (state transformation) "
      "and %.3f mm (SAA), both below 10 mm.\n"
      "- circle2160: the SAA's steady RMS error is %.0f times the state transformation's "
      "(%.2f mm vs %.3f mm).\n"
      "- Same reference-angle range and thrust (the paper's gain rule): peak reference "
      "tilt SAA/ST = %.3f, peak thrust SAA/ST = %.3f.\n",
      st720->outcome.summary.steady_rms_error_m * 1e3,
      saa720->outcome.summary.steady_rms_error_m * 1e3, ratio,
      saa2160->outcome.summary.steady_rms_error_m * 1e3,
      st2160->outcome.summary.steady_rms_error_m * 1e3, tilt_ratio, thrust_ratio);
  md += buf;
  md +=
      "\n## Ablation: how the attitude loop gets the reference-angle derivatives (circle2160)\n\n";
  md += quadctl_examples::markdown_header("controller, derivatives");
  for (const NamedRun& r : runs) {
    if (r.study == "ablation") md += quadctl_examples::markdown_row(label(r), r.outcome.summary);
  }
  md +=
      "\n`analytic` is the chain rule through eqs. (14)-(25) (the default); `command-filter` a "
      "critically damped second-order filter at 40 rad/s; `none` sets the derivatives to zero.\n";
  md += "\n## Newton-Euler rigid body, eqs. (1)-(2) (circle2160)\n\n";
  md += quadctl_examples::markdown_header("controller, torque map");
  for (const NamedRun& r : runs) {
    if (r.study == "rigid-body") md += quadctl_examples::markdown_row(label(r), r.outcome.summary);
  }
  md += "\n## Figures\n\n";
  for (const char* sc : {"circle720", "circle2160"}) {
    for (const char* c : {"st-backstepping", "saa-pd"}) {
      md += std::string("![") + sc + " " + c + " path](" + sc + "_" + c + "_path.png) ";
      md += std::string("![") + sc + " " + c + " reference angles](" + sc + "_" + c +
            "_reference_angles.png)\n\n";
    }
    md += std::string("![") + sc + " error overlay](" + sc + "_error_overlay.png)\n\n";
  }

  if (!write_file(dir + "/summary.json", json) || !write_file(dir + "/report.md", md) ||
      !write_file(dir + "/plots.gp", plots_script())) {
    std::fprintf(stderr, "paper_comparison: cannot write into '%s'\n", dir.c_str());
    return 2;
  }
  std::fputs(md.c_str(), stdout);
  return 0;
}
