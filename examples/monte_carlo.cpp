// monte_carlo: Monte Carlo campaigns of the circle-tracking scenario (contract:
// docs/monte-carlo.md).
//
// monte_carlo --runs N --seed S [--controllers LIST] [--threads T] [--shard K/N | --only-run I]
//             --jsonl FILE --summary FILE [--markdown FILE] [--plots DIR] [--config FILE]
//             [--degrees D] [--duration T] [--model paper|rigid-body] [--mass-error DIST] ...
// monte_carlo merge FILE... --summary FILE [--markdown FILE] [--plots DIR]
//
// Each run draws its faults from seeded distributions (a function of the seed and the run index
// alone: common/monte_carlo_sampling.hpp) and every selected controller flies that same sample.
// One JSON line per (run, controller) goes to --jsonl, after a header line; the summary
// (percentiles per controller, divergence counts) is computed from those lines alone, so
// `merge` of the shards of a campaign writes the same bytes as the unsharded run.
//
// Exit status: 0 success (diverged runs are results, not failures); 2 bad usage, an output that
// cannot be written, or merge inputs that are not one whole campaign (one line on stderr naming
// the flag or the file); 1 an internal error. Outputs are all or nothing
// (common/atomic_file.hpp): they appear only when every one of them was written completely.

#include "common/atomic_file.hpp"
#include "common/monte_carlo_campaign.hpp"
#include "common/monte_carlo_sampling.hpp"
#include "common/monte_carlo_summary.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

namespace {

namespace mc = quadctl_examples::monte_carlo;
using mc::UsageError;
using quadctl_examples::AtomicFile;

constexpr int kExitInternal = 1;
constexpr int kExitUsage = 2;
constexpr unsigned kMaxThreads = 1024;

/// A decimal integer in [lo, hi]; the whole text must be the number.
std::uint64_t parse_uint(const std::string& flag, const std::string& text, std::uint64_t lo,
                         std::uint64_t hi) {
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  const bool digits = !text.empty() && text[0] >= '0' && text[0] <= '9';
  if (!digits || end != text.c_str() + text.size() || errno == ERANGE || v < lo || v > hi) {
    throw UsageError(flag + ": '" + text + "' is not an integer from " + std::to_string(lo) +
                     " to " + std::to_string(hi));
  }
  return static_cast<std::uint64_t>(v);
}

double parse_real(const std::string& flag, const std::string& text) {
  return mc::detail::parse_real(flag, text);
}

/// "K/N" with 1 <= K <= N.
mc::Selection parse_shard(const std::string& flag, const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw UsageError(flag + ": '" + text + "' is not K/N");
  mc::Selection s;
  s.shard = parse_uint(flag, text.substr(0, slash), 1, 1000000);
  s.shards = parse_uint(flag, text.substr(slash + 1), 1, 1000000);
  if (s.shard > s.shards) throw UsageError(flag + ": '" + text + "' needs 1 <= K <= N");
  return s;
}

std::string read_text(const std::string& flag, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(flag + ": cannot read '" + path + "': " + std::strerror(errno));
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// ---------------------------------------------------------------------------------------------
// Outputs: opened up front, committed together.
// ---------------------------------------------------------------------------------------------

class Outputs {
 public:
  /// Opens `path` for `flag`; refuses a second name of an output already opened.
  std::FILE* open(const std::string& flag, const std::string& path) {
    if (path.empty()) throw UsageError(flag + ": missing file name");
    for (const auto& o : outputs_) {
      if (quadctl_examples::same_file(o->path, path) &&
          !quadctl_examples::is_character_device(path)) {
        throw UsageError(flag + ": must not be the same file as " + o->flag);
      }
    }
    auto o = std::make_unique<Output>();
    o->flag = flag;
    o->path = path;
    if (!o->file.open(path)) {
      throw UsageError(flag + ": cannot write '" + path + "': " + o->file.error_message());
    }
    outputs_.push_back(std::move(o));
    return outputs_.back()->file.get();
  }

  /// Creates the --plots folder if it does not exist (removed again unless committed).
  void make_folder(const std::string& flag, const std::string& dir) {
    struct stat st;
    if (::stat(dir.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode)) throw UsageError(flag + ": '" + dir + "' is not a folder");
      return;
    }
    if (::mkdir(dir.c_str(), 0777) != 0) {
      throw UsageError(flag + ": cannot create '" + dir + "': " + std::strerror(errno));
    }
    created_dir_ = dir;
  }

  /// Phase 1 for every output, then phase 2; false (message printed) on any failure.
  bool commit() {
    for (const auto& o : outputs_) {
      if (!o->file.finish()) return report(*o);
    }
    for (const auto& o : outputs_) {
      if (!o->file.publish()) return report(*o);
    }
    created_dir_.clear();
    return true;
  }

  ~Outputs() {
    outputs_.clear();  // discards every uncommitted temporary file
    if (!created_dir_.empty()) ::rmdir(created_dir_.c_str());
  }

 private:
  struct Output {
    std::string flag;
    std::string path;
    AtomicFile file;
  };
  bool report(const Output& o) {
    std::fprintf(stderr, "monte_carlo: %s: could not write '%s': %s\n", o.flag.c_str(),
                 o.path.c_str(), o.file.error_message());
    return false;
  }
  std::vector<std::unique_ptr<Output>> outputs_;
  std::string created_dir_;
};

/// The report outputs: --summary and --markdown are opened (and the --plots folder made) before
/// any work, so that a bad name costs nothing; the figures' files are opened at the end.
struct Reports {
  std::FILE* summary = nullptr;
  std::FILE* markdown = nullptr;
  std::string plots;

  Reports(Outputs& out, const std::string& summary_path, const std::string& markdown_path,
          const std::string& plots_dir)
      : plots(plots_dir) {
    summary = out.open("--summary", summary_path);
    if (!markdown_path.empty()) markdown = out.open("--markdown", markdown_path);
    if (!plots.empty()) out.make_folder("--plots", plots);
  }

  void write(Outputs& out, const mc::CampaignReader& reader) const {
    const nlohmann::ordered_json s = reader.summary();
    std::fputs(mc::summary_text(s).c_str(), summary);
    if (markdown != nullptr) {
      const std::string md = mc::markdown_caption(s) + "\n\n" + mc::markdown_table(s);
      std::fputs(md.c_str(), markdown);
    }
    if (!plots.empty()) {
      for (const mc::PlotFile& f : mc::plot_files(reader)) {
        std::fputs(f.content.c_str(), out.open("--plots", plots + "/" + f.name));
      }
    }
  }
};

// ---------------------------------------------------------------------------------------------
// Progress on a terminal.
// ---------------------------------------------------------------------------------------------

class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled), start_(std::chrono::steady_clock::now()) {}
  void operator()(std::uint64_t done, std::uint64_t total) {
    if (!enabled_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
    char left[32] = "?";
    if (rate > 0.0) {
      std::snprintf(left, sizeof left, "%.0f s", static_cast<double>(total - done) / rate);
    }
    std::fprintf(stderr, "\rmonte_carlo: %llu/%llu runs, %.1f runs/s, %s left    ",
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total),
                 rate, left);
    std::fflush(stderr);
    shown_ = true;
  }
  ~Progress() {
    if (shown_) std::fputc('\n', stderr);
  }

 private:
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
  bool shown_ = false;
};

// ---------------------------------------------------------------------------------------------
// The command line.
// ---------------------------------------------------------------------------------------------

struct RunArgs {
  std::string runs, seed, controllers, threads, shard, only_run, jsonl, summary, markdown, plots,
      config, degrees, duration, model;
  std::array<std::string, mc::kParameterCount> distributions;
};

struct MergeArgs {
  std::vector<std::string> files;
  std::string summary, markdown, plots;
};

std::string footer() {
  std::string f =
      "\nDISTRIBUTIONS (DIST): V or fixed:V; uniform:A,B; normal:M,S (truncated to the "
      "parameter's range) or normal:M,S,LO,HI. Integer parameters (latency): uniform:A,B gives "
      "each integer A..B with equal probability, normal draws are rounded.\n\nSAMPLED PARAMETERS "
      "(flag: what [unit], allowed range, default):\n";
  for (const mc::ParameterInfo& p : mc::parameters()) {
    char line[320];
    std::snprintf(line, sizeof line, "  %-27s %s; [%g, %g]; %s\n", p.flag, p.help, p.min, p.max,
                  p.default_text);
    f += line;
  }
  f += "\nCONTROLLERS: " + mc::controller_names(", ") +
       " (default: all four; records are ordered by run, then in this order).\n"
       "SCENARIO: circle2160 (2160 degrees in 20 s, r = 1 m, v_z = 0.1 m/s, dt = 0.01 s) on the "
       "rigid-body plant with the rigid-body torque map, unless --config, --degrees, --duration "
       "or --model say otherwise.\n"
       "SHARDS: --shard K/N flies the runs i with i mod N = K-1. `monte_carlo merge` of the N "
       "shard files writes the same --summary bytes as the unsharded run.\n"
       "Exit status: 0 success, 2 bad usage, unwritable output or inconsistent merge inputs, 1 "
       "internal error. Full contract: docs/monte-carlo.md.\n";
  return f;
}

/// The campaign that the run flags describe (checked).
mc::Campaign campaign_from(const RunArgs& a, const CLI::App& app) {
  mc::Campaign c;
  mc::ConfigKeys from_config;
  if (!a.config.empty()) {
    const std::string text = read_text("--config", a.config);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw UsageError("--config: '" + a.config + "' is not valid JSON: " + e.what());
    }
    from_config = mc::apply_config(j, c);
  }
  const auto given = [&](const char* flag) { return app.count(flag) > 0; };
  if (given("--runs")) {
    c.runs = parse_uint("--runs", a.runs, 1, mc::kMaxRuns);
  } else if (!from_config.runs) {
    throw UsageError("--runs: required (or \"runs\" in the --config file)");
  }
  if (given("--seed")) {
    c.seed = parse_uint("--seed", a.seed, 0, UINT64_MAX);
  } else if (!from_config.seed) {
    throw UsageError("--seed: required (or \"seed\" in the --config file)");
  }
  if (given("--controllers")) {
    c.controllers = mc::parse_controllers("--controllers", mc::split_commas(a.controllers));
  }
  if (given("--degrees")) c.scenario.scenario.degrees = parse_real("--degrees", a.degrees);
  if (given("--duration")) c.scenario.scenario.duration = parse_real("--duration", a.duration);
  if (given("--model")) c.scenario.model = mc::parse_model("--model", a.model);
  if (!from_config.torque_mapping) {
    // The torque map that is exact for the plant.
    c.scenario.torque_mapping = c.scenario.model == quadctl_examples::ModelKind::kRigidBody
                                    ? quadctl::TorqueMapping::kRigidBody
                                    : quadctl::TorqueMapping::kPaperModel;
  }
  mc::check(c.scenario);
  for (std::size_t i = 0; i < mc::kParameterCount; ++i) {
    const mc::ParameterInfo& p = mc::parameters()[i];
    if (!given(p.flag)) continue;
    c.distributions[i] = mc::check(p.flag, p, mc::parse_distribution(p.flag, a.distributions[i]));
  }
  return c;
}

int run_mode(const RunArgs& a, const CLI::App& app) {
  const mc::Campaign c = campaign_from(a, app);
  const auto given = [&](const char* flag) { return app.count(flag) > 0; };
  mc::Selection sel;
  if (given("--shard") && given("--only-run")) {
    throw UsageError("--only-run: cannot be combined with --shard");
  }
  if (given("--shard")) sel = parse_shard("--shard", a.shard);
  if (given("--only-run")) {
    sel.single = true;
    sel.only_run = parse_uint("--only-run", a.only_run, 0, c.runs - 1);
  }
  unsigned threads = std::thread::hardware_concurrency();
  if (threads == 0) threads = 1;
  if (given("--threads")) {
    threads = static_cast<unsigned>(parse_uint("--threads", a.threads, 1, kMaxThreads));
  }
  if (!given("--jsonl")) throw UsageError("--jsonl: required");
  if (!given("--summary")) throw UsageError("--summary: required");

  Outputs out;
  std::FILE* jsonl = out.open("--jsonl", a.jsonl);
  const Reports reports(out, a.summary, a.markdown, a.plots);
  mc::CampaignReader reader;
  const std::string header = mc::header_json(c, sel).dump();
  std::fprintf(jsonl, "%s\n", header.c_str());
  reader.begin_file(a.jsonl, header);
  std::uint64_t line_number = 1;
  {
    Progress progress(::isatty(STDERR_FILENO) == 1);
    mc::run_campaign(
        c, sel, threads,
        [&](std::uint64_t, const std::vector<std::string>& lines) {
          for (const std::string& line : lines) {
            std::fputs(line.c_str(), jsonl);
            std::fputc('\n', jsonl);
            reader.add_line(line, ++line_number);
          }
        },
        progress);
  }
  reader.finish(false);
  reports.write(out, reader);
  return out.commit() ? 0 : kExitUsage;
}

int merge_mode(const MergeArgs& a) {
  if (a.files.empty()) throw UsageError("at least one JSONL FILE is required");
  if (a.summary.empty()) throw UsageError("--summary: required");
  for (const std::string& f : a.files) {
    for (const std::string* out : {&a.summary, &a.markdown}) {
      if (!out->empty() && quadctl_examples::same_file(f, *out)) {
        throw UsageError(std::string(out == &a.summary ? "--summary" : "--markdown") +
                         ": must not be one of the input files ('" + f + "')");
      }
    }
  }
  Outputs out;
  const Reports reports(out, a.summary, a.markdown, a.plots);
  mc::CampaignReader reader;
  for (const std::string& f : a.files) {
    std::ifstream in(f);
    if (!in) throw UsageError("merge: cannot read '" + f + "': " + std::strerror(errno));
    std::string line;
    if (!std::getline(in, line)) throw UsageError(f + ": empty file (no header line)");
    reader.begin_file(f, line);
    std::uint64_t n = 1;
    while (std::getline(in, line)) {
      ++n;
      if (line.empty()) continue;
      reader.add_line(line, n);
    }
    if (in.bad()) throw UsageError("merge: error reading '" + f + "'");
  }
  reader.finish(true);
  reports.write(out, reader);
  return out.commit() ? 0 : kExitUsage;
}

/// One line: newlines of a library's message become spaces.
std::string one_line(std::string s) {
  for (char& ch : s) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

int run(int argc, char** argv) {
  CLI::App app{
      "Monte Carlo campaigns of the circle-tracking scenario: every controller flies "
      "the same seeded samples of mass, inertia, wind, gusts, sensor noise, rotor lag, "
      "latency and start offsets.",
      "monte_carlo"};
  app.footer(footer());
  // A repeated option keeps its last value (as circle_tracking's; scripts/monte_carlo.sbatch
  // appends its own --shard, --threads, --jsonl and --summary).
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  RunArgs r;
  app.add_option("--runs", r.runs, "number of runs (1 .. 1e9)")->type_name("N");
  app.add_option("--seed", r.seed, "campaign seed (0 .. 2^64-1)")->type_name("S");
  app.add_option("--controllers", r.controllers, "comma-separated controllers (default: all)")
      ->type_name("LIST");
  app.add_option("--threads", r.threads, "worker threads (default: hardware concurrency)")
      ->type_name("T");
  app.add_option("--shard", r.shard, "fly shard K of N: the runs i with i mod N = K-1")
      ->type_name("K/N");
  app.add_option("--only-run", r.only_run, "fly run I alone (its lines equal the full run's)")
      ->type_name("I");
  app.add_option("--jsonl", r.jsonl, "one JSON line per (run, controller), after a header line")
      ->type_name("FILE");
  app.add_option("--summary", r.summary, "summary JSON (percentiles, divergences)")
      ->type_name("FILE");
  app.add_option("--markdown", r.markdown, "Markdown table of the summary")->type_name("FILE");
  app.add_option("--plots", r.plots, "write monte_carlo.gp and its data into DIR")
      ->type_name("DIR");
  app.add_option("--config", r.config, "campaign file (JSON; flags override it)")
      ->type_name("FILE");
  app.add_option("--degrees", r.degrees, "angle the circle turns [deg] (default 2160)")
      ->type_name("D");
  app.add_option("--duration", r.duration, "run length [s] (default 20)")->type_name("T");
  app.add_option("--model", r.model, "plant: paper or rigid-body (default rigid-body)")
      ->type_name("MODEL");
  for (std::size_t i = 0; i < mc::kParameterCount; ++i) {
    const mc::ParameterInfo& p = mc::parameters()[i];
    app.add_option(p.flag, r.distributions[i], p.help)->type_name("DIST");
  }
  MergeArgs m;
  CLI::App* merge = app.add_subcommand(
      "merge",
      "merge the JSONL files of a campaign's shards into one summary (the same bytes as "
      "the unsharded run's)");
  merge->add_option("files", m.files, "the shards' JSONL files")
      ->type_name("FILE...")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  merge->add_option("--summary", m.summary, "summary JSON")->type_name("FILE");
  merge->add_option("--markdown", m.markdown, "Markdown table of the summary")->type_name("FILE");
  merge->add_option("--plots", m.plots, "write monte_carlo.gp and its data into DIR")
      ->type_name("DIR");
  app.require_subcommand(0, 1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "monte_carlo: %s\n", one_line(e.what()).c_str());
    return kExitUsage;
  }
  try {
    if (merge->parsed()) {
      for (const CLI::Option* o : app.get_options()) {
        if (o->count() > 0 && o != app.get_help_ptr()) {
          throw UsageError(o->get_name() + ": not an option of merge");
        }
      }
      return merge_mode(m);
    }
    return run_mode(r, app);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "monte_carlo%s: %s\n", merge->parsed() ? " merge" : "",
                 one_line(e.what()).c_str());
    return kExitUsage;
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "monte_carlo: internal error: %s\n", one_line(e.what()).c_str());
    return kExitInternal;
  }
}
