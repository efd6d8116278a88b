/// @file
/// Monte Carlo campaigns (docs/monte-carlo.md): reading JSONL records back, checking that a set
/// of shard files is one whole campaign, and the summary, its Markdown table and the gnuplot
/// figures. Everything here works from the JSONL text alone, so that a campaign's summary is the
/// same bytes whether it was flown in one process or merged from shards.
#pragma once

#include "common/monte_carlo_campaign.hpp"
#include "common/monte_carlo_sampling.hpp"
#include "common/robustness_study.hpp"
#include "common/scenario_runner.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace quadctl_examples {
namespace monte_carlo {

/// The summary's "format".
inline constexpr const char* kSummaryFormat = "quadctl-monte-carlo-summary/1";

/// How the summary's percentiles are defined (also written into the summary).
inline constexpr const char* kPercentileMethod =
    "nearest rank: the P-th percentile of n values is the ceil(P n / 100)-th smallest (P = 50, "
    "90, 99; max is the n-th); a run that left the domain counts as +infinity, and a percentile "
    "that falls on one is null";

/// The nearest-rank percentile (P in 1..100) of ascending `sorted`; NaN when it is empty.
inline double nearest_rank(const std::vector<double>& sorted, unsigned percent) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = sorted.size();
  std::size_t rank = (static_cast<std::size_t>(percent) * n + 99) / 100;  // ceil(P n / 100)
  if (rank < 1) rank = 1;
  if (rank > n) rank = n;
  return sorted[rank - 1];
}

/// What the summary needs of one record.
struct Digest {
  std::uint64_t run = 0;
  std::uint64_t line = 0;        ///< line number in its file (1-based)
  std::uint32_t file = 0;        ///< index of its file
  std::uint32_t controller = 0;  ///< index into the header's controller list
  std::int32_t latency = 0;      ///< sample.latency [periods]
  std::uint8_t status = 0;       ///< 0 completed, 1 left_domain, 2 controller_error
  bool diverged = false;
  double steady_rms = 0.0;  ///< +inf for a run that left the domain (or a null metric)
  double max_error = 0.0;   ///< likewise
};

inline const char* const kStatusNames[] = {"completed", "left_domain", "controller_error"};

/// Reads JSONL files (a header line, then one record per (run, controller)), checks them, and
/// summarises them. A run writes its own lines through it too, so both paths give the same
/// bytes.
class CampaignReader {
 public:
  /// Starts file `name` with its first line, the header. Every later file must hold the same
  /// campaign.
  void begin_file(const std::string& name, const std::string& header_line) {
    const std::string where = name + ":1";
    nlohmann::ordered_json h;
    try {
      h = nlohmann::ordered_json::parse(header_line);
    } catch (const nlohmann::json::exception&) {
      throw UsageError(where + ": not a monte_carlo JSONL header (not JSON)");
    }
    if (!h.is_object() || h.value("type", std::string()) != "header" || !h.contains("campaign") ||
        !h.contains("selection")) {
      throw UsageError(where +
                       ": not a monte_carlo JSONL header (the first line must be the "
                       "{\"type\": \"header\", ...} line)");
    }
    if (h.value("format", std::string()) != std::string(kJsonlFormat)) {
      throw UsageError(where + ": format '" + h.value("format", std::string()) + "' is not " +
                       kJsonlFormat);
    }
    const nlohmann::ordered_json& c = h["campaign"];
    if (files_.empty()) {
      campaign_ = c;
      if (!c.is_object() || !c.contains("runs") || !c["runs"].is_number_unsigned() ||
          !c.contains("seed") || !c["seed"].is_number_unsigned() || !c.contains("controllers") ||
          !c["controllers"].is_array() || c["controllers"].empty()) {
        throw UsageError(where + ": the header's campaign lacks runs, seed or controllers");
      }
      runs_ = c["runs"].get<std::uint64_t>();
      seed_ = c["seed"].get<std::uint64_t>();
      for (const auto& n : c["controllers"]) {
        if (!n.is_string()) throw UsageError(where + ": a controller name is not a string");
        controllers_.push_back(n.get<std::string>());
      }
    } else if (c != campaign_) {
      std::string key = "?";
      if (c.is_object()) {
        for (auto it = campaign_.begin(); it != campaign_.end(); ++it) {
          if (!c.contains(it.key()) || c[it.key()] != it.value()) {
            key = it.key();
            break;
          }
        }
      }
      throw UsageError(where + ": not the same campaign as " + files_.front().name + " ('" + key +
                       "' differs)");
    }
    File f;
    f.name = name;
    const nlohmann::ordered_json& s = h["selection"];
    if (s.contains("only_run") && s["only_run"].is_number_unsigned()) {
      f.selection.single = true;
      f.selection.only_run = s["only_run"].get<std::uint64_t>();
    } else if (s.contains("shard") && s.contains("of") && s["shard"].is_number_unsigned() &&
               s["of"].is_number_unsigned() && s["shard"].get<std::uint64_t>() >= 1 &&
               s["shard"].get<std::uint64_t>() <= s["of"].get<std::uint64_t>()) {
      f.selection.shard = s["shard"].get<std::uint64_t>();
      f.selection.shards = s["of"].get<std::uint64_t>();
    } else {
      throw UsageError(where + ": the header's selection is neither {shard, of} nor {only_run}");
    }
    files_.push_back(f);
  }

  /// Adds record line `line_number` (1-based) of the current file.
  void add_line(const std::string& line, std::uint64_t line_number) {
    const File& f = files_.back();
    const std::string where = f.name + ":" + std::to_string(line_number);
    nlohmann::json r;
    try {
      r = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception&) {
      throw UsageError(where + ": not valid JSON (a truncated file?)");
    }
    const auto fail = [&](const std::string& what) { throw UsageError(where + ": " + what); };
    if (!r.is_object() || r.value("type", std::string()) != "run") {
      fail("not a run record (\"type\": \"run\")");
    }
    Digest d;
    d.file = static_cast<std::uint32_t>(files_.size() - 1);
    d.line = line_number;
    if (!r.contains("run") || !r["run"].is_number_unsigned()) fail("'run' is not an integer");
    d.run = r["run"].get<std::uint64_t>();
    if (d.run >= runs_) {
      fail("run " + std::to_string(d.run) + " is not below the campaign's " +
           std::to_string(runs_) + " runs");
    }
    if (!f.selection.contains(d.run)) {
      fail("run " + std::to_string(d.run) + " does not belong to " + f.selection.describe());
    }
    if (!r.contains("seed") || !r["seed"].is_number_unsigned() ||
        r["seed"].get<std::uint64_t>() != seed_) {
      fail("'seed' is not the campaign's seed " + std::to_string(seed_));
    }
    const std::string controller = r.value("controller", std::string());
    const auto c = std::find(controllers_.begin(), controllers_.end(), controller);
    if (c == controllers_.end()) fail("controller '" + controller + "' is not in the campaign");
    d.controller = static_cast<std::uint32_t>(c - controllers_.begin());
    const std::string status = r.value("status", std::string());
    std::size_t k = 0;
    while (k < 3 && status != kStatusNames[k]) ++k;
    if (k == 3) fail("status '" + status + "' is not completed, left_domain or controller_error");
    d.status = static_cast<std::uint8_t>(k);
    if (!r.contains("metrics") || !r["metrics"].is_object()) fail("'metrics' is missing");
    const nlohmann::json& m = r["metrics"];
    const auto metric = [&](const char* key) {
      if (!m.contains(key)) fail(std::string("metrics.") + key + " is missing");
      if (m[key].is_null()) return std::numeric_limits<double>::quiet_NaN();
      if (!m[key].is_number()) fail(std::string("metrics.") + key + " is not a number");
      return m[key].get<double>();
    };
    const double steady = metric("steady_rms_error_m");
    const double max_error = metric("max_error_m");
    if (!m.contains("error_steps") || !m["error_steps"].is_number_integer()) {
      fail("metrics.error_steps is not an integer");
    }
    if (!r.contains("sample") || !r["sample"].is_object() || !r["sample"].contains("latency") ||
        !r["sample"]["latency"].is_number_integer()) {
      fail("sample.latency is not an integer");
    }
    d.latency = r["sample"]["latency"].get<std::int32_t>();
    // docs/scenarios-and-metrics.md S8 "diverged", recomputed from the record.
    RunOutcome o;
    o.result.status = d.status == 1 ? quadctl::SimulationStatus::kLeftDomain
                                    : quadctl::SimulationStatus::kCompleted;
    o.error_periods = m["error_steps"].get<std::int64_t>();
    o.summary.steady_rms_error_m = steady;
    d.diverged = diverged(o);
    const double inf = std::numeric_limits<double>::infinity();
    const bool unbounded = d.status == 1;
    d.steady_rms = unbounded || !std::isfinite(steady) ? inf : steady;
    d.max_error = unbounded || !std::isfinite(max_error) ? inf : max_error;
    digests_.push_back(d);
  }

  /// Checks the files as a whole: every run of every file's selection has one record per
  /// controller, and no record appears twice. With `whole_campaign` (merge) the files must
  /// also be shards K/N of one N, each K once, together the whole campaign.
  void finish(bool whole_campaign) {
    if (files_.empty()) throw UsageError("no JSONL file");
    if (whole_campaign) {
      const std::uint64_t n = files_.front().selection.shards;
      std::vector<const File*> by_shard(
          static_cast<std::size_t>(std::min<std::uint64_t>(n, 1u << 20)), nullptr);
      for (const File& f : files_) {
        if (f.selection.single) {
          throw UsageError(f.name + ": holds one run (--only-run), not a shard of the campaign");
        }
        if (f.selection.shards != n) {
          throw UsageError(f.name + " is " + f.selection.describe() + " but " +
                           files_.front().name + " is " + files_.front().selection.describe() +
                           ": the files must be shards of one split");
        }
        if (n > by_shard.size()) continue;  // absurd N: the record check below reports it
        const File*& slot = by_shard[static_cast<std::size_t>(f.selection.shard - 1)];
        if (slot != nullptr) {
          throw UsageError("duplicate runs: " + f.name + " and " + slot->name + " are both " +
                           f.selection.describe());
        }
        slot = &f;
      }
      for (std::size_t k = 0; k < by_shard.size(); ++k) {
        const std::uint64_t first = k;  // the shard's first run index
        if (by_shard[k] == nullptr && first < runs_) {
          throw UsageError("missing runs: shard " + std::to_string(k + 1) + "/" +
                           std::to_string(n) + " (runs " + std::to_string(first) + ", " +
                           std::to_string(first + n) + ", ...) is not among the files");
        }
      }
    }
    std::sort(digests_.begin(), digests_.end(), [](const Digest& a, const Digest& b) {
      if (a.run != b.run) return a.run < b.run;
      if (a.controller != b.controller) return a.controller < b.controller;
      return a.file != b.file ? a.file < b.file : a.line < b.line;  // first occurrence first
    });
    for (std::size_t i = 1; i < digests_.size(); ++i) {
      const Digest& a = digests_[i - 1];
      const Digest& b = digests_[i];
      if (a.run == b.run && a.controller == b.controller) {
        throw UsageError("duplicate runs: run " + std::to_string(b.run) + ", controller " +
                         controllers_[b.controller] + " is at " + location(a) + " and at " +
                         location(b));
      }
    }
    // Expected: every controller of every run of each file's selection, in run order.
    std::uint64_t expected = 0;
    for (const File& f : files_) expected += f.selection.count(runs_);
    expected *= controllers_.size();
    if (digests_.size() != expected) {
      // Find the first gap.
      std::size_t i = 0;
      for (std::uint64_t run = 0; run < runs_; ++run) {
        const File* owner = nullptr;
        for (const File& f : files_) {
          if (f.selection.contains(run)) owner = &f;
        }
        if (owner == nullptr) continue;
        for (std::uint32_t c = 0; c < controllers_.size(); ++c) {
          if (i < digests_.size() && digests_[i].run == run && digests_[i].controller == c) {
            ++i;
            continue;
          }
          throw UsageError("missing runs: run " + std::to_string(run) + ", controller " +
                           controllers_[c] + " (" + owner->selection.describe() + ", " +
                           owner->name + ") is not there; " +
                           std::to_string(expected - digests_.size()) + " of " +
                           std::to_string(expected) + " records are missing");
        }
      }
    }
    whole_ = true;
    for (std::uint64_t run = 0; run < runs_ && whole_; ++run) {
      bool covered = false;
      for (const File& f : files_) covered = covered || f.selection.contains(run);
      whole_ = covered;
    }
  }

  /// The summary (call finish() first): per controller, counts, divergence, percentiles of the
  /// steady-state RMS error and of the max error, and divergence per latency.
  nlohmann::ordered_json summary() const {
    nlohmann::ordered_json s;
    s["format"] = kSummaryFormat;
    s["campaign"] = campaign_;
    if (whole_) {
      s["runs_included"] = "all";
    } else {
      s["runs_included"] =
          files_.size() == 1 ? files_.front().selection.to_json() : nlohmann::ordered_json("some");
    }
    s["percentiles"] = kPercentileMethod;
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (std::uint32_t c = 0; c < controllers_.size(); ++c) {
      std::vector<double> steady;
      std::vector<double> max_error;
      std::uint64_t counts[3] = {0, 0, 0};
      std::uint64_t diverged_runs = 0;
      std::map<std::int32_t, std::pair<std::uint64_t, std::uint64_t>> by_latency;
      for (const Digest& d : digests_) {
        if (d.controller != c) continue;
        steady.push_back(d.steady_rms);
        max_error.push_back(d.max_error);
        ++counts[d.status];
        auto& bin = by_latency[d.latency];
        ++bin.first;
        if (d.diverged) {
          ++diverged_runs;
          ++bin.second;
        }
      }
      std::sort(steady.begin(), steady.end());
      std::sort(max_error.begin(), max_error.end());
      const auto percentiles = [](const std::vector<double>& v) {
        nlohmann::ordered_json p;
        const auto cell = [](double x) {
          return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
        };
        p["p50"] = cell(nearest_rank(v, 50));
        p["p90"] = cell(nearest_rank(v, 90));
        p["p99"] = cell(nearest_rank(v, 99));
        p["max"] = cell(nearest_rank(v, 100));
        return p;
      };
      nlohmann::ordered_json e;
      e["controller"] = controllers_[c];
      e["runs"] = static_cast<std::uint64_t>(steady.size());
      e["completed"] = counts[0];
      e["left_domain"] = counts[1];
      e["controller_error"] = counts[2];
      e["diverged"] = diverged_runs;
      e["divergence_rate"] =
          steady.empty() ? 0.0
                         : static_cast<double>(diverged_runs) / static_cast<double>(steady.size());
      e["steady_rms_error_m"] = percentiles(steady);
      e["max_error_m"] = percentiles(max_error);
      nlohmann::ordered_json bins = nlohmann::ordered_json::array();
      for (const auto& b : by_latency) {
        nlohmann::ordered_json bin;
        bin["latency"] = b.first;
        bin["runs"] = b.second.first;
        bin["diverged"] = b.second.second;
        bins.push_back(bin);
      }
      e["divergence_by_latency"] = bins;
      list.push_back(e);
    }
    s["controllers"] = list;
    return s;
  }

  const std::vector<Digest>& digests() const { return digests_; }
  const std::vector<std::string>& controllers() const { return controllers_; }
  const nlohmann::ordered_json& campaign() const { return campaign_; }

 private:
  struct File {
    std::string name;
    Selection selection;
  };
  std::string location(const Digest& d) const {
    return files_[d.file].name + ":" + std::to_string(d.line);
  }

  std::vector<File> files_;
  nlohmann::ordered_json campaign_;
  std::uint64_t runs_ = 0;
  std::uint64_t seed_ = 0;
  std::vector<std::string> controllers_;
  std::vector<Digest> digests_;
  bool whole_ = false;
};

/// Flies campaign `c` in this process (every run, on `threads` threads) and returns the reader
/// of its records, finished: the records go through the same CampaignReader as `monte_carlo`'s
/// JSONL (and are not kept as text), so summary() and plot_files() of it are the bytes
/// `monte_carlo --summary` and `--plots` write for the same campaign, whatever `threads` is.
inline CampaignReader fly_campaign(const Campaign& c, unsigned threads) {
  CampaignReader reader;
  const Selection all;
  reader.begin_file("campaign", header_json(c, all).dump());
  std::uint64_t line = 1;
  run_campaign(
      c, all, threads,
      [&](std::uint64_t, const std::vector<std::string>& lines) {
        for (const std::string& l : lines) reader.add_line(l, ++line);
      },
      [](std::uint64_t, std::uint64_t) {});
  reader.finish(false);
  return reader;
}

/// Flies campaign `c` in this process and returns its summary: the object `monte_carlo` writes
/// to --summary for the same campaign. For a table: markdown_table(campaign_summary(c, 2)).
inline nlohmann::ordered_json campaign_summary(const Campaign& c, unsigned threads) {
  return fly_campaign(c, threads).summary();
}

/// The summary text as written to --summary (2-space indented JSON and a newline).
inline std::string summary_text(const nlohmann::ordered_json& summary) {
  return summary.dump(2) + "\n";
}

// ---------------------------------------------------------------------------------------------
// Markdown.
// ---------------------------------------------------------------------------------------------

namespace detail {

/// Millimetres with 3 significant digits (as the demo's robustness table), "∞" for null.
inline std::string mm_cell(const nlohmann::json& v) {
  if (!v.is_number()) return "∞";
  const double mm = v.get<double>() * 1e3;
  char buf[32];
  std::snprintf(buf, sizeof buf, mm < 100.0 ? "%.3g" : "%.0f", mm);
  return buf;
}

}  // namespace detail

/// The Markdown table of a summary (the object summary() returns or a --summary file holds):
/// per controller, the runs, the divergences and the percentiles of the steady-state RMS error
/// and of the max error in millimetres ("∞": the percentile falls on a run that left the
/// domain). No caption; see markdown_caption().
inline std::string markdown_table(const nlohmann::json& summary) {
  std::string md =
      "| controller | runs | diverged | steady RMS p50 | p90 | p99 | max | max error p50 | p90 | "
      "p99 | max |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const nlohmann::json& c : summary.at("controllers")) {
    const std::uint64_t runs = c.at("runs").get<std::uint64_t>();
    const std::uint64_t div = c.at("diverged").get<std::uint64_t>();
    char head[160];
    std::snprintf(head, sizeof head, "| %s | %llu | %llu (%.1f %%) |",
                  c.at("controller").get<std::string>().c_str(),
                  static_cast<unsigned long long>(runs), static_cast<unsigned long long>(div),
                  runs > 0 ? 100.0 * static_cast<double>(div) / static_cast<double>(runs) : 0.0);
    md += head;
    for (const char* metric : {"steady_rms_error_m", "max_error_m"}) {
      const nlohmann::json& p = c.at(metric);
      for (const char* key : {"p50", "p90", "p99", "max"}) {
        md += " " + detail::mm_cell(p.at(key)) + " |";
      }
    }
    md += "\n";
  }
  return md;
}

/// One line describing the campaign of a summary, for above the table.
inline std::string markdown_caption(const nlohmann::json& summary) {
  const nlohmann::json& c = summary.at("campaign");
  const nlohmann::json& sc = c.at("scenario");
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "Monte Carlo campaign: %llu runs (seed %llu), %.10g degrees in %.10g s, %s plant, "
                "%s torque map; errors in mm (steady state: t >= %.10g s); percentiles by nearest "
                "rank; diverged as in docs/scenarios-and-metrics.md S8.",
                static_cast<unsigned long long>(c.at("runs").get<std::uint64_t>()),
                static_cast<unsigned long long>(c.at("seed").get<std::uint64_t>()),
                sc.at("degrees").get<double>(), sc.at("duration").get<double>(),
                sc.at("model").get<std::string>().c_str(),
                sc.at("torque_mapping").get<std::string>().c_str(),
                sc.at("duration").get<double>() / 2.0);
  return buf;
}

// ---------------------------------------------------------------------------------------------
// Figures (gnuplot).
// ---------------------------------------------------------------------------------------------

/// A file of the figures: its name in the --plots folder and its content.
struct PlotFile {
  std::string name;
  std::string content;
};

namespace detail {

/// A controller name as a file-name part (anything but [A-Za-z0-9+-] becomes '_').
inline std::string file_part(const std::string& s) {
  std::string out = s;
  for (char& ch : out) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '+' || ch == '-';
    if (!ok) ch = '_';
  }
  return out;
}

inline std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (const char ch : s) out += ch == '\'' ? std::string("''") : std::string(1, ch);
  return out + "'";
}

inline std::string format9(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace detail

/// The figures of a campaign: per controller, the empirical CDF of the steady-state RMS error
/// (log scale; runs that left the domain are counted in n but have no point, so such a curve
/// ends below 1), and the divergence rate against the latency (one bin per latency value).
/// Files: monte_carlo.gp (run it in the folder: `gnuplot monte_carlo.gp` writes
/// steady_rms_cdf.png and divergence_vs_latency.png), cdf_<controller>.dat,
/// divergence_latency.dat.
inline std::vector<PlotFile> plot_files(const CampaignReader& reader) {
  using detail::format9;
  using detail::gnuplot_quote;
  std::vector<PlotFile> files;
  const std::vector<std::string>& names = reader.controllers();
  const nlohmann::ordered_json& campaign = reader.campaign();
  std::map<std::int32_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> latency;
  std::vector<std::string> cdf_plots;
  std::string title_extra;
  for (std::uint32_t c = 0; c < names.size(); ++c) {
    std::vector<double> v;
    for (const Digest& d : reader.digests()) {
      if (d.controller != c) continue;
      v.push_back(d.steady_rms);
      auto& bins = latency[d.latency];
      bins.resize(names.size());
      ++bins[c].first;
      if (d.diverged) ++bins[c].second;
    }
    std::sort(v.begin(), v.end());
    std::string dat = "# steady_rms_error_m fraction_of_runs (" + names[c] +
                      ", n = " + std::to_string(v.size()) + ")\n";
    std::size_t finite = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) break;
      dat += format9(v[i]) + " " +
             format9(static_cast<double>(i + 1) / static_cast<double>(v.size())) + "\n";
      ++finite;
    }
    const std::string file = "cdf_" + detail::file_part(names[c]) + ".dat";
    files.push_back({file, dat});
    if (finite > 0) {
      cdf_plots.push_back(gnuplot_quote(file) + " using 1:2 with steps lw 2 dt " +
                          std::to_string(c % 5 + 1) + " title " + gnuplot_quote(names[c]));
    } else {
      title_extra += "; " + names[c] + ": no run completed";
    }
  }
  std::string lat = "# latency_periods latency_ms";
  for (const std::string& n : names) lat += " diverged_fraction_" + detail::file_part(n);
  lat += "\n";
  const double dt = campaign.at("scenario").at("dt").get<double>();
  for (const auto& bin : latency) {
    lat += std::to_string(bin.first) + " " + format9(static_cast<double>(bin.first) * dt * 1e3);
    for (const auto& cb : bin.second) {
      lat += " " + format9(cb.first > 0
                               ? static_cast<double>(cb.second) / static_cast<double>(cb.first)
                               : 0.0);
    }
    lat += "\n";
  }
  files.push_back({"divergence_latency.dat", lat});

  const nlohmann::ordered_json& sc = campaign.at("scenario");
  char what[256];
  std::snprintf(what, sizeof what, "%llu runs, %.10g deg in %.10g s, %s plant",
                static_cast<unsigned long long>(campaign.at("runs").get<std::uint64_t>()),
                sc.at("degrees").get<double>(), sc.at("duration").get<double>(),
                sc.at("model").get<std::string>().c_str());
  std::string gp =
      "# gnuplot script written by monte_carlo (docs/monte-carlo.md); run it in this folder:\n"
      "#   gnuplot monte_carlo.gp\n"
      "set terminal pngcairo size 900,600 enhanced font 'DejaVu Sans,11'\n"
      "set grid\n"
      "set key left top noenhanced\n";
  if (!cdf_plots.empty()) {
    gp += "set output 'steady_rms_cdf.png'\n";
    gp += "set title " +
          gnuplot_quote(std::string("Steady-state RMS error, ") + what + title_extra) +
          " noenhanced\n";
    gp +=
        "set logscale x\nset format x '10^{%L}'\n"
        "set xlabel 'steady-state RMS error [m] (t >= duration/2)'\n"
        "set ylabel 'fraction of runs with at most this error'\n"
        "set yrange [0:1.02]\n";
    gp += "plot ";
    for (std::size_t i = 0; i < cdf_plots.size(); ++i) {
      gp += (i > 0 ? ", \\\n     " : "") + cdf_plots[i];
    }
    gp += "\nunset logscale x\nset format x '% h'\n";
  } else {
    gp += "# steady_rms_cdf.png: no run of any controller completed; nothing to plot\n";
  }
  gp += "set output 'divergence_vs_latency.png'\n";
  gp += "set title " + gnuplot_quote(std::string("Diverged runs against latency, ") + what) +
        " noenhanced\n";
  gp +=
      "set xlabel 'latency [ms] (controller to rotors)'\n"
      "set ylabel 'fraction of runs diverged'\n"
      "set yrange [-0.02:1.02]\nset autoscale x\nset offsets graph 0.05, graph 0.05, 0, 0\n"
      "plot ";
  for (std::size_t c = 0; c < names.size(); ++c) {
    gp += (c > 0 ? ", \\\n     " : "") + gnuplot_quote("divergence_latency.dat") +
          " using 2:" + std::to_string(c + 3) + " with linespoints lw 2 dt " +
          std::to_string(c % 5 + 1) + " pt " + std::to_string(c % 6 + 4) + " title " +
          gnuplot_quote(names[c]);
  }
  gp += "\n";
  files.push_back({"monte_carlo.gp", gp});
  return files;
}

}  // namespace monte_carlo
}  // namespace quadctl_examples
