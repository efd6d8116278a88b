/// @file
/// The demo's Monte Carlo campaign (examples/paper_comparison.cpp; docs/scenarios-and-metrics.md
/// S8, docs/monte-carlo.md): the controllers, each with its integral action off and on, on the
/// same seeded samples of circle2160 (rigid-body plant), flown by the campaign machinery of
/// monte_carlo_campaign.hpp and summarised by monte_carlo_summary.hpp; then a sweep of the rotor
/// lag on the same samples. Here: the campaign's definition, the README block (the percentile
/// table and the sweep table), the data files and the gnuplot commands of its two figures.
///
/// A run is a function of the seed and its index alone (monte_carlo_sampling.hpp), so the
/// results do not depend on the number of threads; and since every parameter draws from its own
/// stream, run i of a sweep point has the same mass, inertia, wind, noise, latency and start
/// offsets as run i of the campaign: only the rotor lag differs.
#pragma once

#include "common/monte_carlo_campaign.hpp"
#include "common/monte_carlo_sampling.hpp"
#include "common/monte_carlo_summary.hpp"
#include "common/robustness_study.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadctl_examples {
namespace monte_carlo {

/// A controller of the demo's campaign: its controller_variants() name, the law it belongs to
/// and whether its integral action is on (EstimationConfig::force = kIntegral, k_I = 2/s³), and
/// its colour in the figures (the law's; dashed with the integral).
struct DemoController {
  const char* name;
  const char* law;
  bool integral;
  const char* color;
};

/// The tables' order: each law with the integral off, then on. The geometric controller has no
/// integral action (GeometricConfig has no force estimation): it flies once.
inline const std::vector<DemoController>& demo_controllers() {
  static const std::vector<DemoController> list = {
      {"st-backstepping", "st-backstepping", false, "#1f77b4"},
      {"st-backstepping+integral", "st-backstepping", true, "#1f77b4"},
      {"saa-pd", "saa-pd", false, "#d62728"},
      {"saa-pd+integral", "saa-pd", true, "#d62728"},
      {"geometric", "geometric", false, "#2ca02c"},
      {"st-so3", "st-so3", false, "#9467bd"},
      {"st-so3+integral", "st-so3", true, "#9467bd"},
  };
  return list;
}

/// How many runs: the campaign's, and each sweep point's (the campaign's first `sweep_runs`
/// samples).
struct DemoCampaignSize {
  std::uint64_t runs = 1000;
  std::uint64_t sweep_runs = 50;
};

/// The seed of the campaign and of the sweep.
inline constexpr std::uint64_t kDemoSeed = 1;

/// The sweep: rotor time constant τ = i · kDemoSweepStep, i = 0 … kDemoSweepSteps [s].
inline constexpr int kDemoSweepSteps = 15;
inline constexpr double kDemoSweepStep = 0.01;

/// The sampled faults (the same draws for every controller): mass ±20 %, inertia ±30 %, wind up
/// to 0.5 N from any direction, sensor noise up to 1, rotor lag up to 30 ms, latency 0 to 2
/// periods, start offsets of a few centimetres and degrees. No gust.
inline Distributions demo_distributions() {
  Distributions d = default_distributions();
  const auto set = [&d](Parameter p, const char* text) {
    const ParameterInfo& i = info(p);
    d[static_cast<std::size_t>(p)] = check(i.flag, i, parse_distribution(i.flag, text));
  };
  set(Parameter::kMassError, "uniform:-0.2,0.2");
  set(Parameter::kInertiaError, "uniform:-0.3,0.3");
  set(Parameter::kWind, "uniform:0,0.5");
  set(Parameter::kNoise, "uniform:0,1");
  set(Parameter::kRotorLag, "uniform:0,0.03");
  set(Parameter::kLatency, "uniform:0,2");
  set(Parameter::kInitialPositionOffset, "normal:0,0.05");
  set(Parameter::kInitialAttitudeOffset, "uniform:-5,5");
  return d;
}

/// The campaign of `runs` runs: circle2160 on the rigid-body plant (ScenarioSpec's defaults),
/// every controller of demo_controllers(), demo_distributions(), seed kDemoSeed.
inline Campaign demo_campaign(std::uint64_t runs) {
  Campaign c;
  c.runs = runs;
  c.seed = kDemoSeed;
  std::vector<std::string> names;
  for (const DemoController& d : demo_controllers()) names.push_back(d.name);
  c.controllers = parse_controllers("demo campaign", names);
  c.distributions = demo_distributions();
  return c;
}

/// Sweep point i: the campaign of `runs` runs with the rotor lag fixed at i · kDemoSweepStep.
inline Campaign demo_sweep_campaign(std::uint64_t runs, int i) {
  Campaign c = demo_campaign(runs);
  Distribution lag;
  lag.value = kDemoSweepStep * i;
  const ParameterInfo& p = info(Parameter::kRotorLag);
  c.distributions[static_cast<std::size_t>(Parameter::kRotorLag)] = check(p.flag, p, lag);
  return c;
}

/// What the demo's campaign gives.
struct DemoCampaignResult {
  Campaign campaign;
  nlohmann::ordered_json summary;             ///< as `monte_carlo --summary` writes it
  std::vector<PlotFile> plots;                ///< as `monte_carlo --plots` writes them
  std::vector<nlohmann::ordered_json> sweep;  ///< the summary of each sweep point
};

/// Flies the campaign and the sweep on `threads` threads.
inline DemoCampaignResult run_demo_campaign(const DemoCampaignSize& size, unsigned threads) {
  DemoCampaignResult r;
  r.campaign = demo_campaign(size.runs);
  const CampaignReader reader = fly_campaign(r.campaign, threads);
  r.summary = reader.summary();
  r.plots = plot_files(reader);
  for (int i = 0; i <= kDemoSweepSteps; ++i) {
    r.sweep.push_back(campaign_summary(demo_sweep_campaign(size.sweep_runs, i), threads));
  }
  return r;
}

namespace detail {

/// The entry of controller `name` in a summary's "controllers".
inline const nlohmann::ordered_json& summary_entry(const nlohmann::ordered_json& summary,
                                                   const std::string& name) {
  for (const nlohmann::ordered_json& c : summary.at("controllers")) {
    if (c.at("controller").get<std::string>() == name) return c;
  }
  throw std::logic_error("demo campaign: no controller '" + name + "' in the summary");
}

inline std::string lag_ms(int i) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f", kDemoSweepStep * i * 1e3);
  return buf;
}

/// "`key` dist unit, ..." for every parameter whose distribution is not the default (and the
/// wind's direction with the wind).
inline std::string sampled_faults(const Campaign& c) {
  const Distributions defaults = default_distributions();
  const auto wind = static_cast<std::size_t>(Parameter::kWind);
  std::string s;
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    const std::string text = to_text(c.distributions[i]);
    const bool wind_direction = i == static_cast<std::size_t>(Parameter::kWindDirection) &&
                                to_text(c.distributions[wind]) != to_text(defaults[wind]);
    if (text == to_text(defaults[i]) && !wind_direction) continue;
    const std::string unit = parameters()[i].unit;
    if (!s.empty()) s += ", ";
    s += std::string("`") + parameters()[i].key + "` " + text + (unit == "1" ? "" : " " + unit);
  }
  return s;
}

}  // namespace detail

/// The README block demo-campaign: the campaign's caption, its percentile table (demo_controllers()
/// order) and the divergence count of every sweep point.
inline std::string demo_campaign_block(const DemoCampaignResult& r) {
  nlohmann::ordered_json ordered = r.summary;
  ordered["controllers"] = nlohmann::ordered_json::array();
  for (const DemoController& d : demo_controllers()) {
    ordered["controllers"].push_back(detail::summary_entry(r.summary, d.name));
  }
  const std::uint64_t sweep_runs = r.sweep.front().at("campaign").at("runs").get<std::uint64_t>();
  std::string md = markdown_caption(r.summary) +
                   " Sampled per run, the same draws for every controller: " +
                   detail::sampled_faults(r.campaign) +
                   " (latency in control periods; docs/monte-carlo.md §3.2). Diverged: left the "
                   "domain, a controller error, or a steady-state RMS error above " +
                   detail::format_number(kDivergedSteadyRmsM) +
                   " m. `+integral`: integral action (k_I = 2/s³) in the altitude and position "
                   "loops; the geometric controller has none and flies once.\n\n";
  md += markdown_table(ordered);
  md += "\nDiverged runs of " + std::to_string(sweep_runs) +
        " against the rotor lag: the campaign's first " + std::to_string(sweep_runs) +
        " samples with the rotor time constant fixed at τ (every other draw as above, latency "
        "included):\n\n| rotor lag τ [ms] |";
  std::string rule = "|---:|";
  for (const DemoController& d : demo_controllers()) {
    md += std::string(" ") + d.name + " |";
    rule += "---:|";
  }
  md += "\n" + rule + "\n";
  for (std::size_t i = 0; i < r.sweep.size(); ++i) {
    md += "| " + detail::lag_ms(static_cast<int>(i)) + " |";
    for (const DemoController& d : demo_controllers()) {
      const nlohmann::ordered_json& e = detail::summary_entry(r.sweep[i], d.name);
      md += " " + std::to_string(e.at("diverged").get<std::uint64_t>()) + " |";
    }
    md += "\n";
  }
  return md;
}

/// The sweep's data file: one row per τ, the fraction of runs diverged per controller
/// (demo_controllers() order).
inline PlotFile demo_sweep_file(const DemoCampaignResult& r) {
  std::string dat = "# rotor_lag_ms";
  for (const DemoController& d : demo_controllers()) {
    dat += std::string(" diverged_fraction_") + detail::file_part(d.name);
  }
  dat += "\n";
  for (std::size_t i = 0; i < r.sweep.size(); ++i) {
    dat += detail::lag_ms(static_cast<int>(i));
    for (const DemoController& d : demo_controllers()) {
      const nlohmann::ordered_json& e = detail::summary_entry(r.sweep[i], d.name);
      const double runs = static_cast<double>(e.at("runs").get<std::uint64_t>());
      const double div = static_cast<double>(e.at("diverged").get<std::uint64_t>());
      dat += " " + detail::format9(runs > 0.0 ? div / runs : 0.0);
    }
    dat += "\n";
  }
  return {"divergence_rotor_lag.dat", dat};
}

/// gnuplot commands for the two figures, to run in the folder that holds `folder` (the data
/// files of plot_files() and demo_sweep_file()): `<prefix>steady_rms_cdf.png`, the CDF of the
/// steady-state RMS error (log x), and `<prefix>divergence_vs_rotor_lag.png`. Independent of
/// the settings before them but for the terminal.
inline std::string demo_campaign_gnuplot(const DemoCampaignResult& r, const std::string& folder,
                                         const std::string& prefix) {
  using detail::gnuplot_quote;
  const std::uint64_t runs = r.campaign.runs;
  const std::uint64_t sweep_runs = r.sweep.front().at("campaign").at("runs").get<std::uint64_t>();
  const auto style = [](const DemoController& d) {
    return std::string(" lw 2 lc rgb '") + d.color + "' dt " + (d.integral ? "2" : "1");
  };
  std::string g =
      "set datafile separator whitespace\nset grid\nset key noenhanced\nset offsets 0,0,0,0\n";
  g += "set output '" + prefix + "steady_rms_cdf.png'\n";
  g += "set title 'Steady-state RMS error: " + std::to_string(runs) +
       " Monte Carlo runs of circle2160, faulty rigid-body plant (dashed: integral on)' "
       "noenhanced\n";
  g += "set logscale x\nset format x '10^{%L}'\nset xrange [*:*]\nset yrange [0:1.02]\n"
       "set xlabel 'steady-state RMS error [m] (t >= 10 s)'\n"
       "set ylabel 'fraction of runs with at most this error'\n"
       "set key right center vertical box opaque\n";
  std::string plot;
  for (const DemoController& d : demo_controllers()) {
    const std::string file = folder + "/cdf_" + detail::file_part(d.name) + ".dat";
    bool any = false;
    for (const PlotFile& f : r.plots) {
      if (folder + "/" + f.name == file) any = f.content.find('\n') + 1 < f.content.size();
    }
    if (!any) continue;  // no run completed: nothing to draw
    plot += (plot.empty() ? "plot " : ", \\\n     ") + gnuplot_quote(file) +
            " using 1:2 with steps" + style(d) + " title " + gnuplot_quote(d.name);
  }
  g += plot.empty() ? "# no run of any controller completed\n" : plot + "\n";
  g += "unset logscale x\nset format x '%g'\nset xrange [*:*]\n";
  g += "set output '" + prefix + "divergence_vs_rotor_lag.png'\n";
  g += "set title 'Diverged runs against the rotor lag: " + std::to_string(sweep_runs) +
       " samples of the campaign per point (dashed: integral on)' noenhanced\n";
  g += "set xlabel 'rotor time constant {/Symbol t} [ms]'\nset ylabel 'fraction of runs diverged'\n"
       "set yrange [-0.02:1.02]\nset key bottom right vertical box opaque\n";
  g += "set xrange [0:" + detail::lag_ms(kDemoSweepSteps) + "]\n";
  plot.clear();
  int column = 2;
  for (const DemoController& d : demo_controllers()) {
    plot += (plot.empty() ? "plot " : ", \\\n     ") +
            gnuplot_quote(folder + "/divergence_rotor_lag.dat") +
            " using 1:" + std::to_string(column++) + " with linespoints" + style(d) +
            " pt 7 ps 0.8 title " + gnuplot_quote(d.name);
  }
  g += plot + "\nset xrange [*:*]\nset yrange [*:*]\nset key enhanced\n";
  return g;
}

}  // namespace monte_carlo
}  // namespace quadctl_examples
