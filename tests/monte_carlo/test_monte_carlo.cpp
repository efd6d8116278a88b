// The monte_carlo binary (docs/monte-carlo.md) run as a user runs it, and its sampler and
// summary as functions: shards against the unsharded run, threads, rerunning one run, bad
// usage, merge's checks, the percentiles against a hand computation, config files, figures;
// and the demo's campaign (common/monte_carlo_demo.hpp) on fewer runs.
#include "common/monte_carlo_campaign.hpp"
#include "common/monte_carlo_demo.hpp"
#include "common/monte_carlo_sampling.hpp"
#include "common/monte_carlo_summary.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace mc = quadctl_examples::monte_carlo;

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

/// The small campaign of the shard tests: 24 runs, 2 controllers, a slow circle (the angular
/// rate of circle720) flown for 2 s, faults that make some runs diverge (latency 5 periods
/// leaves the domain).
const char* const kCampaign =
    "--runs 24 --seed 42 --controllers st-backstepping,saa-pd --degrees 72 --duration 2 "
    "--mass-error uniform:-0.2,0.2 --inertia-error normal:0,0.2 --wind uniform:0,0.5 "
    "--gust uniform:0,1 --gust-start uniform:0,1.5 --gust-duration fixed:0.5 "
    "--noise uniform:0,1 --rotor-lag uniform:0,0.03 --latency uniform:0,5 "
    "--initial-position-offset normal:0,0.05 --initial-attitude-offset uniform:-10,10";

class MonteCarlo : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/quadctl_mc_XXXXXX";
    const char* d = ::mkdtemp(pattern);
    ASSERT_NE(d, nullptr);
    dir_ = d;
  }
  void TearDown() override {
    const std::string cmd = "rm -rf '" + dir_ + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }

  /// Runs monte_carlo with `args` (shell words), stdin from /dev/null.
  RunResult run(const std::string& args) const {
    const std::string out = path("stdout.txt");
    const std::string err = path("stderr.txt");
    const std::string cmd = std::string("cd '") + dir_ + "' && '" + QUADCTL_MONTE_CARLO + "' " +
                            args + " >'" + out + "' 2>'" + err + "' </dev/null";
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = read_file(out);
    r.err = read_file(err);
    std::remove(out.c_str());
    std::remove(err.c_str());
    return r;
  }
  /// Files in the scratch folder, sorted.
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    std::FILE* p = ::popen(("ls -A '" + dir_ + "'").c_str(), "r");
    char line[512];
    while (p != nullptr && std::fgets(line, sizeof line, p) != nullptr) {
      std::string s(line);
      if (!s.empty() && s.back() == '\n') s.pop_back();
      names.push_back(s);
    }
    if (p != nullptr) ::pclose(p);
    return names;
  }
  std::string dir_;
};

// ---------------------------------------------------------------------------------------------
// (1) Shards and threads.
// ---------------------------------------------------------------------------------------------

TEST_F(MonteCarlo, MergedShardsGiveTheUnshardedSummaryByteForByte) {
  const std::string c = kCampaign;
  RunResult r = run(c + " --threads 2 --jsonl all.jsonl --summary all.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "") << "quiet when stderr is not a terminal";
  for (int k = 1; k <= 3; ++k) {
    const std::string s = std::to_string(k);
    r = run(c + " --threads 1 --shard " + s + "/3 --jsonl s" + s + ".jsonl --summary s" + s +
            ".json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  r = run("merge s1.jsonl s2.jsonl s3.jsonl --summary merged.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string all = read_file(path("all.json"));
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(read_file(path("merged.json")), all);
  // The order of the files does not matter.
  r = run("merge s3.jsonl s1.jsonl s2.jsonl --summary merged2.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(path("merged2.json")), all);
  // The shards hold the runs i with i mod 3 = K - 1, and together every line of the
  // unsharded JSONL.
  const std::vector<std::string> unsharded = split_lines(read_file(path("all.jsonl")));
  ASSERT_EQ(unsharded.size(), 1u + 24u * 2u);
  std::vector<std::string> records;
  for (int k = 1; k <= 3; ++k) {
    const std::vector<std::string> lines =
        split_lines(read_file(path("s" + std::to_string(k) + ".jsonl")));
    ASSERT_EQ(lines.size(), 1u + 8u * 2u);
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const nlohmann::json j = nlohmann::json::parse(lines[i]);
      EXPECT_EQ(j["run"].get<int>() % 3, k - 1);
      records.push_back(lines[i]);
    }
  }
  std::vector<std::string> expected(unsharded.begin() + 1, unsharded.end());
  std::sort(records.begin(), records.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(records, expected);
  // The campaign is not trivial: some runs diverge, some do not.
  const nlohmann::json s = nlohmann::json::parse(all);
  const auto diverged = s["controllers"][1]["diverged"].get<int>();
  EXPECT_GT(diverged, 0);
  EXPECT_LT(diverged, 24);
}

TEST_F(MonteCarlo, ThreadCountDoesNotChangeTheOutputs) {
  const std::string c = kCampaign;
  for (const char* t : {"1", "2", "7"}) {
    const RunResult r =
        run(c + " --threads " + t + " --jsonl t" + t + ".jsonl --summary t" + t + ".json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string jsonl = read_file(path("t1.jsonl"));
  ASSERT_FALSE(jsonl.empty());
  EXPECT_EQ(read_file(path("t2.jsonl")), jsonl);
  EXPECT_EQ(read_file(path("t7.jsonl")), jsonl);
  EXPECT_EQ(read_file(path("t2.json")), read_file(path("t1.json")));
  // Sorted by run index, then by controller (the list's order does not matter).
  const RunResult r = run(std::string(kCampaign) +
                          " --controllers saa-pd,st-backstepping --jsonl swapped.jsonl "
                          "--summary swapped.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(path("swapped.jsonl")), jsonl);
  const std::vector<std::string> lines = split_lines(jsonl);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const nlohmann::json j = nlohmann::json::parse(lines[i]);
    EXPECT_EQ(j["run"].get<std::size_t>(), (i - 1) / 2);
    EXPECT_EQ(j["controller"].get<std::string>(), i % 2 == 1 ? "st-backstepping" : "saa-pd");
  }
}

// ---------------------------------------------------------------------------------------------
// (4) Determinism: one run alone.
// ---------------------------------------------------------------------------------------------

TEST_F(MonteCarlo, RerunningOneRunGivesItsLinesAgain) {
  const std::string c = kCampaign;
  RunResult r = run(c + " --jsonl all.jsonl --summary all.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run(c + " --only-run 17 --jsonl one.jsonl --summary one.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run(c + " --shard 3/4 --jsonl shard.jsonl --summary shard.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> all = split_lines(read_file(path("all.jsonl")));
  const std::vector<std::string> one = split_lines(read_file(path("one.jsonl")));
  ASSERT_EQ(one.size(), 3u);
  EXPECT_NE(one[0].find("\"selection\":{\"only_run\":17}"), std::string::npos) << one[0];
  EXPECT_EQ(one[1], all[1 + 17 * 2]);
  EXPECT_EQ(one[2], all[1 + 17 * 2 + 1]);
  // Shard 3/4 holds runs 2, 6, 10, ...: run 18 is its 5th.
  const std::vector<std::string> shard = split_lines(read_file(path("shard.jsonl")));
  ASSERT_EQ(shard.size(), 1u + 6u * 2u);
  EXPECT_EQ(shard[1 + 4 * 2], all[1 + 18 * 2]);
  // A run's summary is the summary of that run.
  const nlohmann::json s = nlohmann::json::parse(read_file(path("one.json")));
  EXPECT_EQ(s["runs_included"], nlohmann::json::parse("{\"only_run\": 17}"));
  EXPECT_EQ(s["controllers"][0]["runs"], 1);
}

TEST(MonteCarloSampler, SampleDependsOnSeedAndRunIndexOnly) {
  mc::Distributions d = mc::default_distributions();
  const auto set = [&](mc::Parameter p, const char* text) {
    const mc::ParameterInfo& info = mc::info(p);
    d[static_cast<std::size_t>(p)] =
        mc::check(info.flag, info, mc::parse_distribution(info.flag, text));
  };
  set(mc::Parameter::kMassError, "uniform:-0.2,0.2");
  set(mc::Parameter::kWind, "normal:0.5,0.2");
  set(mc::Parameter::kLatency, "uniform:0,3");
  set(mc::Parameter::kInitialAttitudeOffset, "normal:0,5,-10,10");
  const mc::Sample a = mc::draw_sample(d, 7, 123);
  const mc::Sample b = mc::draw_sample(d, 7, 123);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.noise_seed, b.noise_seed);
  const mc::Sample other_run = mc::draw_sample(d, 7, 124);
  const mc::Sample other_seed = mc::draw_sample(d, 8, 123);
  EXPECT_NE(a.values, other_run.values);
  EXPECT_NE(a.values, other_seed.values);
  EXPECT_NE(a.noise_seed, other_run.noise_seed);
  // A parameter's draws do not move when another parameter's distribution changes.
  set(mc::Parameter::kWind, "uniform:0,3");
  const mc::Sample c = mc::draw_sample(d, 7, 123);
  EXPECT_EQ(c(mc::Parameter::kMassError), a(mc::Parameter::kMassError));
  EXPECT_EQ(c.values[static_cast<std::size_t>(mc::Parameter::kInitialAttitudeOffset)],
            a.values[static_cast<std::size_t>(mc::Parameter::kInitialAttitudeOffset)]);
  EXPECT_NE(c(mc::Parameter::kWind), a(mc::Parameter::kWind));
  // The documented seeds (docs/monte-carlo.md §4).
  const std::uint64_t key = mc::hash2(7, 123);
  EXPECT_EQ(a.noise_seed, mc::hash2(key, 0));
  quadctl::Xoshiro256StarStar rng(mc::hash2(key, 1));  // mass_error: stream 1
  const double u = static_cast<double>(rng.next() >> 11) * 0x1p-53;
  EXPECT_EQ(a(mc::Parameter::kMassError), -0.2 + 0.4 * u);
}

TEST(MonteCarloSampler, DrawsStayInsideTheirDistributions) {
  mc::Distributions d = mc::default_distributions();
  const auto set = [&](mc::Parameter p, const char* text) {
    const mc::ParameterInfo& info = mc::info(p);
    d[static_cast<std::size_t>(p)] =
        mc::check(info.flag, info, mc::parse_distribution(info.flag, text));
  };
  set(mc::Parameter::kMassError, "normal:0,0.5,-0.1,0.3");
  set(mc::Parameter::kNoise, "normal:0,2");  // truncated to the range [0, 100]
  set(mc::Parameter::kLatency, "uniform:1,3");
  set(mc::Parameter::kRotorLag, "normal:0.02,0.01,0.0,0.03");
  int latency_seen[4] = {0, 0, 0, 0};
  double mass_sum = 0.0;
  for (std::uint64_t i = 0; i < 2000; ++i) {
    const mc::Sample s = mc::draw_sample(d, 3, i);
    const double m = s(mc::Parameter::kMassError);
    EXPECT_TRUE(m >= -0.1 && m <= 0.3) << m;
    mass_sum += m;
    EXPECT_GE(s(mc::Parameter::kNoise), 0.0);
    const double lat = s(mc::Parameter::kLatency);
    ASSERT_TRUE(lat == 1.0 || lat == 2.0 || lat == 3.0) << lat;
    ++latency_seen[static_cast<int>(lat)];
    EXPECT_TRUE(s(mc::Parameter::kRotorLag) >= 0.0 && s(mc::Parameter::kRotorLag) <= 0.03);
    const double dir = s(mc::Parameter::kWindDirection);  // default uniform:0,360
    EXPECT_TRUE(dir >= 0.0 && dir < 360.0);
  }
  for (int k = 1; k <= 3; ++k) EXPECT_GT(latency_seen[k], 550) << k;  // ~667 each
  EXPECT_GT(mass_sum / 2000.0, 0.05);  // the truncation [-0.1, 0.3] moves the mean up
}

// ---------------------------------------------------------------------------------------------
// (5) Bad usage.
// ---------------------------------------------------------------------------------------------

TEST_F(MonteCarlo, BadUsageExitsTwoWithOneLineNamingTheFlag) {
  const std::string ok = "--runs 3 --seed 1 --duration 1 --jsonl o.jsonl --summary o.json ";
  struct Case {
    std::string args;
    const char* flag;
  };
  const std::vector<Case> cases = {
      {"--seed 1 --jsonl o.jsonl --summary o.json", "--runs"},
      {"--runs 3 --jsonl o.jsonl --summary o.json", "--seed"},
      {"--runs 3 --seed 1 --summary o.json", "--jsonl"},
      {"--runs 3 --seed 1 --jsonl o.jsonl", "--summary"},
      {ok + "--runs 0", "--runs"},
      {"--runs abc --seed 1 --jsonl o.jsonl --summary o.json", "--runs"},
      {"--runs 3 --seed -4 --jsonl o.jsonl --summary o.json", "--seed"},
      {ok + "--threads 0", "--threads"},
      {ok + "--shard 3", "--shard"},
      {ok + "--shard 0/3", "--shard"},
      {ok + "--shard 4/3", "--shard"},
      {ok + "--only-run 3", "--only-run"},
      {ok + "--shard 1/2 --only-run 1", "--only-run"},
      {ok + "--controllers st-backstepping,pid", "--controllers"},
      {ok + "--controllers saa-pd,saa-pd", "--controllers"},
      {ok + "--mass-error uniform:0.3", "--mass-error"},
      {ok + "--mass-error uniform:0.3,0.1", "--mass-error"},
      {ok + "--mass-error triangular:0,1", "--mass-error"},
      {ok + "--inertia-error fixed:-1", "--inertia-error"},
      {ok + "--latency uniform:0,1.5", "--latency"},
      {ok + "--latency 33", "--latency"},
      {ok + "--noise normal:0,1,-3,-1", "--noise"},
      {ok + "--wind normal:50,0.001,0,1", "--wind"},
      {ok + "--rotor-lag nan", "--rotor-lag"},
      {ok + "--degrees 1e9", "--degrees"},
      {ok + "--duration 0", "--duration"},
      {ok + "--model quaternion", "--model"},
      {ok + "--config missing.json", "--config"},
      {ok + "--bogus 1", "--bogus"},
      {"--runs 3 --seed 1 --duration 1 --jsonl o.jsonl --summary o.jsonl", "--summary"},
      {ok + "--jsonl nodir/o.jsonl", "--jsonl"},
      {ok + "--plots o.jsonl.missing/sub", "--plots"},
      {"merge --summary m.json", "FILE"},
      {"merge x.jsonl", "--summary"},
      {"merge --runs 3 x.jsonl --summary m.json", "--runs"},
      {"merge missing.jsonl --summary m.json", "missing.jsonl"},
  };
  for (const Case& c : cases) {
    const RunResult r = run(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.flag), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("monte_carlo", 0), 0u) << r.err;
    EXPECT_TRUE(listing().empty()) << c.args << ": no output on bad usage";
  }
}

TEST_F(MonteCarlo, ConfigFileErrorsNameTheKey) {
  const std::string ok = "--duration 1 --jsonl o.jsonl --summary o.json --config c.json";
  const std::vector<std::pair<std::string, const char*>> cases = {
      {"{\"runs\": 3, \"seed\": 1, \"mass_error\": 0.1}", "mass_error"},
      {"{\"runs\": 3, \"seed\": 1, \"distributions\": {\"mas_error\": 0.1}}", "mas_error"},
      {"{\"runs\": 3, \"seed\": 1, \"distributions\": {\"noise\": \"normal:0\"}}",
       "distributions.noise"},
      {"{\"runs\": 3, \"seed\": 1, \"distributions\": {\"latency\": {\"kind\": \"uniform\", "
       "\"min\": 0}}}",
       "distributions.latency"},
      {"{\"runs\": -3, \"seed\": 1}", "runs"},
      {"{\"runs\": 3, \"seed\": 1, \"scenario\": {\"dt\": -1}}", "scenario.dt"},
      {"{\"runs\": 3, \"seed\": 1, \"scenario\": {\"wind\": 1}}", "scenario.wind"},
      {"{\"runs\": 3, \"seed\": 1, \"controllers\": [\"geometric\", \"lqr\"]}", "lqr"},
      {"{\"runs\": 3,", "not valid JSON"},
  };
  for (const auto& c : cases) {
    write_file(path("c.json"), c.first);
    const RunResult r = run(ok);
    EXPECT_EQ(r.exit_code, 2) << c.first << "\n" << r.err;
    EXPECT_NE(r.err.find("--config"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.second), std::string::npos) << c.first << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST_F(MonteCarlo, ARepeatedFlagKeepsItsLastValue) {
  const RunResult r =
      run("--runs 9 --seed 1 --duration 1 --controllers saa-pd --runs 2 "
          "--jsonl a.jsonl --summary a.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(split_lines(read_file(path("a.jsonl"))).size(), 3u);
}

TEST_F(MonteCarlo, HelpListsTheFlagsAndExitsZero) {
  const RunResult r = run("--help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* flag :
       {"--runs", "--seed", "--controllers", "--threads", "--shard", "--jsonl", "--summary",
        "--mass-error", "--initial-attitude-offset", "merge", "uniform:A,B"}) {
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
  EXPECT_EQ(run("merge --help").exit_code, 0);
}

// ---------------------------------------------------------------------------------------------
// Merge's checks.
// ---------------------------------------------------------------------------------------------

TEST_F(MonteCarlo, MergeRejectsDuplicatedOrMissingRunsAndOtherCampaigns) {
  const std::string c =
      "--runs 9 --seed 3 --controllers geometric,st-so3 --duration 1 "
      "--mass-error uniform:-0.1,0.1";
  for (int k = 1; k <= 3; ++k) {
    const std::string s = std::to_string(k);
    const RunResult r =
        run(c + " --shard " + s + "/3 --jsonl s" + s + ".jsonl --summary s" + s + ".json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  ASSERT_EQ(run(c + " --seed 4 --shard 3/3 --jsonl other.jsonl --summary other.json").exit_code, 0);
  ASSERT_EQ(run(c + " --shard 2/2 --jsonl half.jsonl --summary half.json").exit_code, 0);
  ASSERT_EQ(run(c + " --only-run 2 --jsonl one.jsonl --summary one.json").exit_code, 0);
  const std::vector<std::string> s2 = split_lines(read_file(path("s2.jsonl")));
  ASSERT_EQ(s2.size(), 7u);
  // s2 without its last record; s2 with a record twice; s2 cut in the middle of a line.
  std::string cut;
  std::string twice;
  for (std::size_t i = 0; i < s2.size(); ++i) {
    if (i + 1 < s2.size()) cut += s2[i] + "\n";
    twice += s2[i] + "\n";
    if (i == 3) twice += s2[i] + "\n";
  }
  write_file(path("cut.jsonl"), cut);
  write_file(path("twice.jsonl"), twice);
  write_file(path("torn.jsonl"), cut + s2.back().substr(0, s2.back().size() / 2));
  write_file(path("summary.json"), "old\n");
  struct Case {
    const char* files;
    const char* message;
  };
  const Case cases[] = {
      {"s1.jsonl s2.jsonl", "missing runs: shard 3/3"},
      {"s1.jsonl s2.jsonl s2.jsonl s3.jsonl", "duplicate runs: s2.jsonl and s2.jsonl"},
      {"s1.jsonl cut.jsonl s3.jsonl", "missing runs: run 7, controller st-so3"},
      {"s1.jsonl twice.jsonl s3.jsonl", "duplicate runs: run 4, controller geometric"},
      {"s1.jsonl torn.jsonl s3.jsonl", "torn.jsonl:7: not valid JSON"},
      {"s1.jsonl s2.jsonl other.jsonl", "other.jsonl:1: not the same campaign"},
      {"s1.jsonl half.jsonl s3.jsonl", "must be shards of one split"},
      {"s1.jsonl one.jsonl s3.jsonl", "not a shard"},
      {"s1.jsonl s2.json s3.jsonl", "s2.json:1: not a monte_carlo JSONL header"},
  };
  for (const Case& k : cases) {
    const RunResult r = run(std::string("merge ") + k.files + " --summary summary.json");
    EXPECT_EQ(r.exit_code, 2) << k.files;
    EXPECT_NE(r.err.find(k.message), std::string::npos) << k.files << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(read_file(path("summary.json")), "old\n") << "an existing output stays as it was";
  }
  const RunResult r = run("merge s1.jsonl s2.jsonl s3.jsonl --summary summary.json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_file(path("summary.json")), "old\n");
  const std::vector<std::string> files = listing();
  for (const std::string& n : files) {
    EXPECT_EQ(n.find(".partial."), std::string::npos) << "a temporary file was left: " << n;
  }
}

// ---------------------------------------------------------------------------------------------
// (6) The summary: percentiles by hand.
// ---------------------------------------------------------------------------------------------

TEST(MonteCarloSummary, NearestRankPercentiles) {
  std::vector<double> ten;
  for (int i = 1; i <= 10; ++i) ten.push_back(i);
  EXPECT_EQ(mc::nearest_rank(ten, 50), 5.0);   // ceil(5) = 5th
  EXPECT_EQ(mc::nearest_rank(ten, 90), 9.0);   // ceil(9) = 9th
  EXPECT_EQ(mc::nearest_rank(ten, 99), 10.0);  // ceil(9.9) = 10th
  EXPECT_EQ(mc::nearest_rank(ten, 100), 10.0);
  EXPECT_EQ(mc::nearest_rank({4.0}, 50), 4.0);
  EXPECT_EQ(mc::nearest_rank({1.0, 2.0, 3.0}, 50), 2.0);  // ceil(1.5) = 2nd
  EXPECT_EQ(mc::nearest_rank({1.0, 2.0, 3.0}, 90), 3.0);
  std::vector<double> hundred_one;
  for (int i = 1; i <= 101; ++i) hundred_one.push_back(i);
  EXPECT_EQ(mc::nearest_rank(hundred_one, 50), 51.0);   // ceil(50.5)
  EXPECT_EQ(mc::nearest_rank(hundred_one, 99), 100.0);  // ceil(99.99)
  EXPECT_TRUE(std::isnan(mc::nearest_rank({}, 50)));
}

/// A record line of the synthetic campaign below.
std::string record(int run, const char* controller, const char* status, const char* steady,
                   const char* max_error, int error_steps, int latency) {
  return std::string("{\"type\":\"run\",\"run\":") + std::to_string(run) +
         ",\"seed\":5,\"controller\":\"" + controller + "\",\"status\":\"" + status +
         "\",\"metrics\":{\"steady_rms_error_m\":" + steady + ",\"max_error_m\":" + max_error +
         ",\"error_steps\":" + std::to_string(error_steps) +
         "},\"sample\":{\"latency\":" + std::to_string(latency) + "}}";
}

TEST(MonteCarloSummary, SummaryOfHandWrittenRecords) {
  const std::string header =
      "{\"type\":\"header\",\"format\":\"quadctl-monte-carlo/1\",\"campaign\":{\"runs\":5,"
      "\"seed\":5,\"controllers\":[\"a\",\"b\"],\"scenario\":{\"dt\":0.01}},\"selection\":{"
      "\"shard\":1,\"of\":1}}";
  mc::CampaignReader reader;
  reader.begin_file("hand.jsonl", header);
  // Controller a: steady 0.3, 0.1, 0.7 (> 0.5: diverged), left the domain, 0.2 with a
  // controller error (diverged). Sorted: 0.1 0.2 0.3 0.7 inf.
  const std::vector<std::string> lines = {
      record(0, "a", "completed", "0.3", "1.3", 0, 0),
      record(0, "b", "completed", "0.01", "1", 0, 0),
      record(1, "a", "completed", "0.1", "1.1", 0, 2),
      record(1, "b", "completed", "0.02", "2", 0, 2),
      record(2, "a", "completed", "0.7", "1.7", 0, 2),
      record(2, "b", "completed", "0.03", "3", 0, 2),
      record(3, "a", "left_domain", "null", "null", 0, 5),
      record(3, "b", "completed", "0.04", "4", 0, 5),
      record(4, "a", "controller_error", "0.2", "1.2", 3, 0),
      record(4, "b", "completed", "0.05", "5", 0, 0),
  };
  for (std::size_t i = 0; i < lines.size(); ++i) reader.add_line(lines[i], i + 2);
  reader.finish(true);
  const nlohmann::json s = nlohmann::json::parse(mc::summary_text(reader.summary()));
  EXPECT_EQ(s["runs_included"], "all");
  const nlohmann::json& a = s["controllers"][0];
  EXPECT_EQ(a["controller"], "a");
  EXPECT_EQ(a["runs"], 5);
  EXPECT_EQ(a["completed"], 3);
  EXPECT_EQ(a["left_domain"], 1);
  EXPECT_EQ(a["controller_error"], 1);
  EXPECT_EQ(a["diverged"], 3);  // 0.7 > 0.5, left the domain, controller error
  EXPECT_DOUBLE_EQ(a["divergence_rate"].get<double>(), 0.6);
  // n = 5: p50 = ceil(2.5) = 3rd = 0.3; p90 = ceil(4.5) = 5th = inf (null); p99, max likewise.
  EXPECT_EQ(a["steady_rms_error_m"]["p50"], 0.3);
  EXPECT_TRUE(a["steady_rms_error_m"]["p90"].is_null());
  EXPECT_TRUE(a["steady_rms_error_m"]["max"].is_null());
  EXPECT_EQ(a["max_error_m"]["p50"], 1.3);
  const nlohmann::json& b = s["controllers"][1];
  EXPECT_EQ(b["diverged"], 0);
  EXPECT_EQ(b["steady_rms_error_m"]["p50"], 0.03);
  EXPECT_EQ(b["steady_rms_error_m"]["p90"], 0.05);
  EXPECT_EQ(b["steady_rms_error_m"]["p99"], 0.05);
  EXPECT_EQ(b["max_error_m"]["max"], 5);
  // Divergence by latency: a at latency 0 (runs 0, 4): 1 of 2; at 2 (runs 1, 2): 1 of 2; 5: 1/1.
  EXPECT_EQ(a["divergence_by_latency"],
            nlohmann::json::parse("[{\"latency\":0,\"runs\":2,\"diverged\":1},"
                                  "{\"latency\":2,\"runs\":2,\"diverged\":1},"
                                  "{\"latency\":5,\"runs\":1,\"diverged\":1}]"));
  const std::string md = mc::markdown_table(s);
  EXPECT_NE(md.find("| a | 5 | 3 (60.0 %) | 300 | ∞ | ∞ | ∞ | 1300 | ∞ | ∞ | ∞ |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| b | 5 | 0 (0.0 %) | 30 | 50 | 50 | 50 | 3000 | 5000 | 5000 | 5000 |"),
            std::string::npos)
      << md;
}

TEST_F(MonteCarlo, SummaryPercentilesMatchAHandComputationFromTheJsonl) {
  // 20 runs: p50 is the 10th smallest, p90 the 18th, p99 and max the 20th.
  const RunResult r =
      run("--runs 20 --seed 8 --controllers st-backstepping,geometric "
          "--degrees 72 --duration 2 --mass-error uniform:-0.5,0.5 "
          "--latency uniform:0,3 --jsonl r.jsonl --summary r.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = split_lines(read_file(path("r.jsonl")));
  const nlohmann::json s = nlohmann::json::parse(read_file(path("r.json")));
  for (const std::string controller : {"st-backstepping", "geometric"}) {
    std::vector<double> steady;
    std::vector<double> max_error;
    int diverged = 0;
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const nlohmann::json j = nlohmann::json::parse(lines[i]);
      if (j["controller"] != controller) continue;
      const bool left = j["status"] == "left_domain";
      const double inf = std::numeric_limits<double>::infinity();
      steady.push_back(left ? inf : j["metrics"]["steady_rms_error_m"].get<double>());
      max_error.push_back(left ? inf : j["metrics"]["max_error_m"].get<double>());
      const bool d = left || j["status"] == "controller_error" ||
                     j["metrics"]["steady_rms_error_m"].get<double>() > 0.5;
      EXPECT_EQ(j["diverged"].get<bool>(), d);
      diverged += d ? 1 : 0;
    }
    ASSERT_EQ(steady.size(), 20u);
    std::sort(steady.begin(), steady.end());
    std::sort(max_error.begin(), max_error.end());
    const nlohmann::json* entry = nullptr;
    for (const nlohmann::json& e : s["controllers"]) {
      if (e["controller"] == controller) entry = &e;
    }
    ASSERT_NE(entry, nullptr);
    const auto expect = [](const nlohmann::json& cell, double v) {
      if (std::isfinite(v)) {
        EXPECT_EQ(cell.get<double>(), v);
      } else {
        EXPECT_TRUE(cell.is_null());
      }
    };
    expect((*entry)["steady_rms_error_m"]["p50"], steady[9]);
    expect((*entry)["steady_rms_error_m"]["p90"], steady[17]);
    expect((*entry)["steady_rms_error_m"]["p99"], steady[19]);
    expect((*entry)["steady_rms_error_m"]["max"], steady[19]);
    expect((*entry)["max_error_m"]["p50"], max_error[9]);
    expect((*entry)["max_error_m"]["p90"], max_error[17]);
    expect((*entry)["max_error_m"]["max"], max_error[19]);
    EXPECT_EQ((*entry)["diverged"].get<int>(), diverged);
    EXPECT_EQ((*entry)["runs"].get<int>(), 20);
  }
}

// ---------------------------------------------------------------------------------------------
// Config files, reports, figures, progress.
// ---------------------------------------------------------------------------------------------

TEST_F(MonteCarlo, ConfigFileGivesTheSameCampaignAsFlags) {
  RunResult r =
      run("--runs 6 --seed 2 --controllers saa-pd --duration 1 --mass-error "
          "uniform:-0.2,0.2 --latency normal:1,1 --initial-attitude-offset 5 "
          "--jsonl flags.jsonl --summary flags.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  write_file(path("c.json"),
             "{\"runs\": 6, \"seed\": 2, \"controllers\": \"saa-pd\",\n"
             " \"scenario\": {\"duration\": 1},\n"
             " \"distributions\": {\"mass_error\": {\"kind\": \"uniform\", \"min\": -0.2, "
             "\"max\": 0.2},\n"
             "   \"latency\": \"normal:1,1\", \"initial_attitude_offset\": 5}}\n");
  r = run("--config c.json --jsonl config.jsonl --summary config.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(path("config.jsonl")), read_file(path("flags.jsonl")));
  // The header's campaign object is a config file of the same campaign.
  const nlohmann::json header =
      nlohmann::json::parse(split_lines(read_file(path("flags.jsonl")))[0]);
  write_file(path("campaign.json"), header["campaign"].dump());
  r = run("--config campaign.json --jsonl again.jsonl --summary again.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(path("again.jsonl")), read_file(path("flags.jsonl")));
  // Flags override the file.
  r = run("--config c.json --runs 2 --jsonl two.jsonl --summary two.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(split_lines(read_file(path("two.jsonl"))).size(), 3u);
}

TEST_F(MonteCarlo, InProcessSummaryEqualsTheBinarysSummary) {
  // campaign_summary() and markdown_table(), as the demo would call them.
  mc::Campaign c;
  c.runs = 6;
  c.seed = 2;
  c.controllers = mc::parse_controllers("test", {"geometric", "saa-pd"});
  c.scenario.scenario.duration = 1.0;
  const mc::ParameterInfo& mass = mc::info(mc::Parameter::kMassError);
  c.distributions[static_cast<std::size_t>(mc::Parameter::kMassError)] =
      mc::check("test", mass, mc::parse_distribution("test", "uniform:-0.2,0.2"));
  const nlohmann::ordered_json s = mc::campaign_summary(c, 2);
  const RunResult r =
      run("--runs 6 --seed 2 --controllers saa-pd,geometric --duration 1 "
          "--mass-error uniform:-0.2,0.2 --jsonl c.jsonl --summary c.json "
          "--markdown c.md");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(mc::summary_text(s), read_file(path("c.json")));
  EXPECT_EQ(mc::markdown_caption(s) + "\n\n" + mc::markdown_table(s), read_file(path("c.md")));
}

TEST_F(MonteCarlo, RecordsCarryTheSampleTheMetricsAndTheStatus) {
  const RunResult r =
      run("--runs 2 --seed 1 --controllers st-backstepping --jsonl n.jsonl "
          "--summary n.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = split_lines(read_file(path("n.jsonl")));
  ASSERT_EQ(lines.size(), 3u);
  const nlohmann::json h = nlohmann::json::parse(lines[0]);
  EXPECT_EQ(h["type"], "header");
  EXPECT_EQ(h["format"], "quadctl-monte-carlo/1");
  EXPECT_EQ(h["campaign"]["scenario"]["degrees"], 2160.0);
  EXPECT_EQ(h["campaign"]["scenario"]["model"], "rigid-body");
  EXPECT_EQ(h["campaign"]["scenario"]["torque_mapping"], "rigid-body");
  const nlohmann::json j = nlohmann::json::parse(lines[1]);
  for (const char* key : {"run", "seed", "controller", "status", "simulation_status", "diverged",
                          "periods", "first_error_period", "metrics", "sample"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* key :
       {"rms_error_m", "steady_rms_error_m", "max_error_m", "final_error_m", "max_ref_tilt_deg",
        "max_tilt_deg", "max_thrust_N", "min_thrust_N", "guarded_steps", "error_steps"}) {
    EXPECT_TRUE(j["metrics"].contains(key)) << key;
  }
  for (const mc::ParameterInfo& p : mc::parameters()) EXPECT_TRUE(j["sample"].contains(p.key));
  EXPECT_TRUE(j["sample"]["noise_seed"].is_number_unsigned());
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["periods"], 2000);
  // No fault: the nominal circle2160 on the rigid body (README, studies: 0.000111 m).
  EXPECT_NEAR(j["metrics"]["steady_rms_error_m"].get<double>(), 0.000111, 0.000002);
}

TEST_F(MonteCarlo, MarkdownTableAndGnuplotFigures) {
  const RunResult r = run(std::string(kCampaign) +
                          " --jsonl c.jsonl --summary c.json --markdown c.md --plots figs");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = read_file(path("c.md"));
  EXPECT_NE(md.find("| controller | runs | diverged | steady RMS p50 |"), std::string::npos);
  EXPECT_NE(md.find("\n| st-backstepping | 24 |"), std::string::npos) << md;
  EXPECT_NE(md.find("\n| saa-pd | 24 |"), std::string::npos) << md;
  EXPECT_EQ(mc::markdown_table(nlohmann::json::parse(read_file(path("c.json")))),
            md.substr(md.find("| controller")));
  for (const char* f :
       {"monte_carlo.gp", "cdf_st-backstepping.dat", "cdf_saa-pd.dat", "divergence_latency.dat"}) {
    EXPECT_TRUE(exists(path(std::string("figs/") + f))) << f;
  }
  // The same figures from merge.
  ASSERT_EQ(run("merge c.jsonl --summary m.json --plots mfigs").exit_code, 0);
  EXPECT_EQ(read_file(path("mfigs/monte_carlo.gp")), read_file(path("figs/monte_carlo.gp")));
  EXPECT_EQ(read_file(path("mfigs/divergence_latency.dat")),
            read_file(path("figs/divergence_latency.dat")));
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "gnuplot not installed (Debian: gnuplot-nox): the script was not run";
  }
  const std::string cmd = "cd '" + path("figs") + "' && gnuplot monte_carlo.gp 2>gnuplot.err";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(path("figs/gnuplot.err"));
  EXPECT_TRUE(exists(path("figs/steady_rms_cdf.png")));
  EXPECT_TRUE(exists(path("figs/divergence_vs_latency.png")));
}

TEST_F(MonteCarlo, ProgressOnlyOnATerminal) {
  // Quiet when stderr is a file (the other tests check stderr is empty); on a terminal (script
  // gives the program a pseudo-terminal) the progress line appears.
  if (std::system("command -v script >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "script(1) not installed (Debian: bsdutils)";
  }
  const std::string cmd = "cd '" + dir_ + "' && script -qfec \"'" + QUADCTL_MONTE_CARLO +
                          "' --runs 4 --seed 1 --duration 1 --controllers saa-pd --jsonl "
                          "t.jsonl --summary t.json\" /dev/null >tty.txt 2>&1 </dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(path("tty.txt"));
  const std::string tty = read_file(path("tty.txt"));
  EXPECT_NE(tty.find("4/4 runs"), std::string::npos) << tty;
  EXPECT_NE(tty.find("runs/s"), std::string::npos) << tty;
}

// ---------------------------------------------------------------------------------------------
// The demo's campaign (paper_comparison, README block demo-campaign), on fewer runs: the same
// functions the demo calls. figures.demo_blocks compares the full-size block with the README.
// ---------------------------------------------------------------------------------------------

/// The demo's campaign with 24 runs and 4 per sweep point (616 flights), flown once.
const mc::DemoCampaignResult& small_demo() {
  static const mc::DemoCampaignResult r = mc::run_demo_campaign(mc::DemoCampaignSize{24, 4}, 2);
  return r;
}

const mc::PlotFile& plot_file(const mc::DemoCampaignResult& r, const std::string& name) {
  for (const mc::PlotFile& f : r.plots) {
    if (f.name == name) return f;
  }
  ADD_FAILURE() << "no plot file " << name;
  static const mc::PlotFile none;
  return none;
}

TEST(DemoCampaign, ResultsDoNotDependOnTheThreadCount) {
  const mc::DemoCampaignResult& two = small_demo();
  const mc::DemoCampaignResult one = mc::run_demo_campaign(mc::DemoCampaignSize{24, 4}, 1);
  EXPECT_EQ(mc::summary_text(one.summary), mc::summary_text(two.summary));
  EXPECT_EQ(mc::demo_campaign_block(one), mc::demo_campaign_block(two));
  EXPECT_EQ(mc::demo_sweep_file(one).content, mc::demo_sweep_file(two).content);
  ASSERT_EQ(one.plots.size(), two.plots.size());
  for (std::size_t i = 0; i < one.plots.size(); ++i) {
    EXPECT_EQ(one.plots[i].name, two.plots[i].name);
    EXPECT_EQ(one.plots[i].content, two.plots[i].content) << one.plots[i].name;
  }
}

TEST(DemoCampaign, EveryControllerWithTheIntegralOffAndOnOnTheSameSamples) {
  const mc::Campaign c = mc::demo_campaign(10);
  std::vector<std::string> flown;
  for (const std::size_t i : c.controllers) flown.push_back(mc::controller_variants()[i].name);
  for (const char* name : {"st-backstepping", "st-backstepping+integral", "saa-pd",
                           "saa-pd+integral", "geometric", "st-so3", "st-so3+integral"}) {
    EXPECT_NE(std::find(flown.begin(), flown.end(), name), flown.end()) << name;
  }
  EXPECT_EQ(flown.size(), mc::demo_controllers().size());
  // The "+integral" variants switch the integral action on (and validate); the others of the
  // demo leave it off.
  for (const mc::DemoController& d : mc::demo_controllers()) {
    const mc::ControllerVariant* v = nullptr;
    for (const mc::ControllerVariant& x : mc::controller_variants()) {
      if (std::string(x.name) == d.name) v = &x;
    }
    ASSERT_NE(v, nullptr) << d.name;
    quadctl::ControllerConfig<double> edited;
    if (v->edit_cascade != nullptr) v->edit_cascade(edited);
    EXPECT_EQ(edited.estimation.force == quadctl::ForceEstimation::kIntegral, d.integral) << d.name;
    EXPECT_TRUE(quadctl::validate(edited).ok) << d.name;
  }
  // A sweep point's run i is the campaign's run i but for the rotor lag.
  for (int p : {0, 7, mc::kDemoSweepSteps}) {
    const mc::Campaign sweep = mc::demo_sweep_campaign(10, p);
    for (std::uint64_t run = 0; run < 10; ++run) {
      const mc::Sample a = mc::draw_sample(c.distributions, c.seed, run);
      const mc::Sample b = mc::draw_sample(sweep.distributions, sweep.seed, run);
      EXPECT_EQ(a.noise_seed, b.noise_seed);
      for (std::size_t k = 0; k < mc::kParameterCount; ++k) {
        if (k == static_cast<std::size_t>(mc::Parameter::kRotorLag)) {
          EXPECT_EQ(b.values[k][0], mc::kDemoSweepStep * p);
        } else {
          EXPECT_EQ(a.values[k], b.values[k]) << mc::parameters()[k].key;
        }
      }
    }
  }
}

TEST(DemoCampaign, CdfDataAreMonotoneAndAgreeWithTheTablesPercentiles) {
  const mc::DemoCampaignResult& r = small_demo();
  for (const mc::DemoController& d : mc::demo_controllers()) {
    const mc::PlotFile& f = plot_file(r, "cdf_" + mc::detail::file_part(d.name) + ".dat");
    const std::vector<std::string> lines = split_lines(f.content);
    ASSERT_FALSE(lines.empty()) << d.name;
    EXPECT_EQ(lines[0].rfind("# steady_rms_error_m fraction_of_runs", 0), 0u) << lines[0];
    const nlohmann::ordered_json* entry = nullptr;
    for (const auto& e : r.summary.at("controllers")) {
      if (e.at("controller") == d.name) entry = &e;
    }
    ASSERT_NE(entry, nullptr) << d.name;
    const std::uint64_t n = entry->at("runs").get<std::uint64_t>();
    const std::uint64_t left = entry->at("left_domain").get<std::uint64_t>();
    ASSERT_EQ(n, 24u);
    // One point per run that did not leave the domain, ascending in both coordinates.
    EXPECT_EQ(lines.size() - 1, n - left) << d.name;
    std::vector<double> x;
    double last_x = 0.0;
    double last_y = 0.0;
    for (std::size_t i = 1; i < lines.size(); ++i) {
      double xi = 0.0;
      double yi = 0.0;
      ASSERT_EQ(std::sscanf(lines[i].c_str(), "%lf %lf", &xi, &yi), 2) << lines[i];
      EXPECT_TRUE(std::isfinite(xi) && xi > 0.0) << d.name << ": " << lines[i];
      EXPECT_GE(xi, last_x) << d.name << ": line " << i;
      EXPECT_GT(yi, last_y) << d.name << ": line " << i;
      EXPECT_NEAR(yi, static_cast<double>(i) / static_cast<double>(n), 1e-8) << d.name;
      EXPECT_LE(yi, 1.0);
      last_x = xi;
      last_y = yi;
      x.push_back(xi);
    }
    // The table's nearest-rank percentiles are points of the curve (null: past its end).
    for (const auto& [key, percent] :
         std::vector<std::pair<const char*, unsigned>>{{"p50", 50}, {"p90", 90}, {"max", 100}}) {
      const std::size_t rank = (percent * n + 99) / 100;
      const nlohmann::ordered_json& v = entry->at("steady_rms_error_m").at(key);
      if (rank <= x.size()) {
        ASSERT_TRUE(v.is_number()) << d.name << " " << key;
        EXPECT_NEAR(v.get<double>(), x[rank - 1], 1e-8 * x[rank - 1]) << d.name << " " << key;
      } else {
        EXPECT_TRUE(v.is_null()) << d.name << " " << key;
      }
    }
  }
}

TEST(DemoCampaign, BlockHoldsThePercentileTableAndTheSweep) {
  const mc::DemoCampaignResult& r = small_demo();
  const std::string block = mc::demo_campaign_block(r);
  EXPECT_EQ(block.rfind(mc::markdown_caption(r.summary), 0), 0u) << block;
  // The percentile table: markdown_table()'s rows, in demo_controllers() order.
  const std::string table = mc::markdown_table(r.summary);
  std::size_t at = block.find("| controller | runs | diverged |");
  ASSERT_NE(at, std::string::npos) << block;
  for (const mc::DemoController& d : mc::demo_controllers()) {
    const std::string head = std::string("\n| ") + d.name + " | 24 |";
    const std::size_t row = table.find(head);
    ASSERT_NE(row, std::string::npos) << d.name;
    const std::string line = table.substr(row + 1, table.find('\n', row + 1) - row);
    const std::size_t found = block.find(line, at);
    EXPECT_NE(found, std::string::npos) << d.name << " after offset " << at << ":\n" << block;
    if (found != std::string::npos) at = found;
  }
  // The sweep: one row per rotor lag, the diverged counts of each point's summary; its data file
  // holds the same counts as fractions.
  const std::vector<std::string> dat = split_lines(mc::demo_sweep_file(r).content);
  ASSERT_EQ(r.sweep.size(), static_cast<std::size_t>(mc::kDemoSweepSteps + 1));
  ASSERT_EQ(dat.size(), r.sweep.size() + 1);
  for (std::size_t i = 0; i < r.sweep.size(); ++i) {
    char lag[16];
    std::snprintf(lag, sizeof lag, "%.0f", 10.0 * static_cast<double>(i));
    std::string row = std::string("\n| ") + lag + " |";
    std::string data = lag;
    EXPECT_EQ(r.sweep[i].at("campaign").at("runs"), 4u);
    for (const mc::DemoController& d : mc::demo_controllers()) {
      std::uint64_t diverged = 0;
      for (const auto& e : r.sweep[i].at("controllers")) {
        if (e.at("controller") == d.name) diverged = e.at("diverged").get<std::uint64_t>();
      }
      row += " " + std::to_string(diverged) + " |";
      data += " " + mc::detail::format9(static_cast<double>(diverged) / 4.0);
    }
    EXPECT_NE(block.find(row + "\n"), std::string::npos) << row << "\n" << block;
    EXPECT_EQ(dat[i + 1], data);
  }
}

TEST_F(MonteCarlo, DemoCampaignIsTheBinarysCampaignOfItsConfigFile) {
  // The demo writes campaign/campaign.json; monte_carlo --config on it flies the same campaign.
  const mc::Campaign c = mc::demo_campaign(6);
  write_file(path("campaign.json"), mc::to_json(c).dump(2) + "\n");
  const RunResult r = run("--config campaign.json --jsonl c.jsonl --summary c.json --plots figs");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const mc::CampaignReader reader = mc::fly_campaign(c, 2);
  EXPECT_EQ(mc::summary_text(reader.summary()), read_file(path("c.json")));
  for (const mc::PlotFile& f : mc::plot_files(reader)) {
    EXPECT_EQ(f.content, read_file(path("figs/" + f.name))) << f.name;
  }
}

TEST_F(MonteCarlo, DemoCampaignFiguresRunInGnuplot) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "gnuplot not installed (Debian: gnuplot-nox): the script was not run";
  }
  const mc::DemoCampaignResult& r = small_demo();
  ASSERT_EQ(::mkdir(path("campaign").c_str(), 0777), 0);
  std::vector<mc::PlotFile> files = r.plots;
  files.push_back(mc::demo_sweep_file(r));
  for (const mc::PlotFile& f : files) write_file(path("campaign/" + f.name), f.content);
  write_file(path("plots.gp"), "set terminal pngcairo size 900,640\n" +
                                   mc::demo_campaign_gnuplot(r, "campaign", "campaign_"));
  const std::string cmd = "cd '" + dir_ + "' && gnuplot plots.gp 2>gnuplot.err";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(path("gnuplot.err"));
  EXPECT_EQ(read_file(path("gnuplot.err")), "");
  EXPECT_TRUE(exists(path("campaign_steady_rms_cdf.png")));
  EXPECT_TRUE(exists(path("campaign_divergence_vs_rotor_lag.png")));
}

}  // namespace
