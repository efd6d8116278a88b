// Contract of the circle_tracking binary (SPEC §6), run as a user would run it.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

/// A fresh scratch folder per test.
class CircleTrackingCli : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/quadctl_cli_XXXXXX";
    const char* d = ::mkdtemp(pattern);
    ASSERT_NE(d, nullptr);
    dir_ = d;
  }
  void TearDown() override {
    const std::string cmd = "rm -rf '" + dir_ + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }

  /// Runs circle_tracking with `args` (already shell-quoted where needed).
  RunResult run(const std::string& args) const {
    const std::string out = path("stdout.txt");
    const std::string err = path("stderr.txt");
    const std::string cmd = std::string("'") + QUADCTL_CIRCLE_TRACKING + "' " + args + " >'" + out +
                            "' 2>'" + err + "' </dev/null";
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = read_file(out);
    r.err = read_file(err);
    std::remove(out.c_str());
    std::remove(err.c_str());
    return r;
  }
  /// Files left in the scratch folder (nothing may be created on error).
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    const std::string cmd = "ls -A '" + dir_ + "'";
    std::FILE* p = ::popen(cmd.c_str(), "r");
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

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

TEST_F(CircleTrackingCli, DefaultRunSucceedsAndWritesNoFile) {
  const RunResult r = run("");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("st-backstepping"), std::string::npos);
  EXPECT_NE(r.out.find("steady_rms_error_m"), std::string::npos);
  EXPECT_TRUE(listing().empty()) << "no file without --csv/--summary";
}

TEST_F(CircleTrackingCli, CsvHasHeaderAndOneRowPerControlPeriod) {
  const RunResult r = run("--degrees 720 --duration 2 --csv '" + path("run.csv") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = split_lines(read_file(path("run.csv")));
  ASSERT_FALSE(lines.empty());
  const std::string required = "t,x,y,z,x_d,y_d,z_d,phi,theta,psi,phi_d,theta_d,psi_d,u1,u2,u3,u4";
  EXPECT_EQ(lines[0].compare(0, required.size(), required), 0) << lines[0];
  // 2 s at dt = 0.01 s: 200 control periods, one row each.
  EXPECT_EQ(lines.size(), 201u);
  EXPECT_EQ(lines[1].compare(0, 5, "0.010"), 0) << lines[1];
  EXPECT_EQ(lines.back().compare(0, 6, "2.0000"), 0) << lines.back();
  EXPECT_EQ(listing(), std::vector<std::string>{"run.csv"}) << "no temporary file left";
}

TEST_F(CircleTrackingCli, SummaryHasEveryMetricAndTheScenario) {
  const RunResult r = run("--controller saa-pd --degrees 720 --summary '" + path("s.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = read_file(path("s.json"));
  for (const char* key :
       {"\"controller\": \"saa-pd\"", "\"rms_error_m\"", "\"steady_rms_error_m\"",
        "\"max_error_m\"", "\"final_error_m\"", "\"max_ref_tilt_deg\"", "\"max_tilt_deg\"",
        "\"max_thrust_N\"", "\"min_thrust_N\"", "\"saturated_steps\"", "\"degrees\": 720",
        "\"duration\": 20", "\"radius\": 1", "\"climb_rate\": 0.1", "\"dt\": 0.01",
        "\"model\": \"paper\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " missing in " << json;
  }
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.substr(json.size() - 2), "}\n");
}

TEST_F(CircleTrackingCli, CompareRunsBothControllersAndPrintsAMarkdownTable) {
  const RunResult r = run("--compare --degrees 2160");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| controller | rms_error_m | steady_rms_error_m |"), std::string::npos);
  EXPECT_NE(r.out.find("| st-backstepping |"), std::string::npos);
  EXPECT_NE(r.out.find("| saa-pd |"), std::string::npos);
}

TEST_F(CircleTrackingCli, RigidBodyModelRuns) {
  const RunResult r = run("--model rigid-body --duration 5 --summary '" + path("s.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_file(path("s.json")).find("\"model\": \"rigid-body\""), std::string::npos);
}

struct BadInvocation {
  const char* args;
  const char* flag;  ///< the flag the one-line message must name
};

class CircleTrackingBadUsage : public CircleTrackingCli,
                               public ::testing::WithParamInterface<BadInvocation> {};

TEST_P(CircleTrackingBadUsage, ExitsTwoNamingTheFlagAndWritesNothing) {
  const BadInvocation& bad = GetParam();
  const std::string outputs =
      " --csv '" + path("out.csv") + "' --summary '" + path("out.json") + "'";
  const std::string args = std::string(bad.args);
  // Outputs first, so that a flag missing its value at the end stays missing.
  const RunResult r = run(outputs + " " + args);
  EXPECT_EQ(r.exit_code, 2) << args << "\nstderr: " << r.err;
  const std::vector<std::string> lines = split_lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << "one line on stderr, got: " << r.err;
  EXPECT_NE(lines[0].find(bad.flag), std::string::npos) << lines[0];
  EXPECT_TRUE(listing().empty()) << "no output file on bad usage: " << args;
}

INSTANTIATE_TEST_SUITE_P(
    Table, CircleTrackingBadUsage,
    ::testing::Values(
        BadInvocation{"--bogus", "--bogus"}, BadInvocation{"--dt", "--dt"},
        BadInvocation{"--dt abc", "--dt"}, BadInvocation{"--dt 0", "--dt"},
        BadInvocation{"--dt -0.01", "--dt"}, BadInvocation{"--dt nan", "--dt"},
        BadInvocation{"--dt inf", "--dt"}, BadInvocation{"--dt 0.01x", "--dt"},
        BadInvocation{"--dt 1e999", "--dt"}, BadInvocation{"--duration 0", "--duration"},
        BadInvocation{"--duration -5", "--duration"}, BadInvocation{"--duration NaN", "--duration"},
        BadInvocation{"--degrees", "--degrees"}, BadInvocation{"--degrees twelve", "--degrees"},
        BadInvocation{"--degrees -inf", "--degrees"}, BadInvocation{"--radius -1", "--radius"},
        BadInvocation{"--climb-rate x", "--climb-rate"},
        BadInvocation{"--yaw-rate nan", "--yaw-rate"}, BadInvocation{"--substeps 0", "--substeps"},
        BadInvocation{"--substeps -3", "--substeps"}, BadInvocation{"--substeps 2.5", "--substeps"},
        BadInvocation{"--substeps many", "--substeps"},
        BadInvocation{"--controller lqr", "--controller"},
        BadInvocation{"--controller", "--controller"},
        BadInvocation{"--model quaternion", "--model"},
        BadInvocation{"--derivatives magic", "--derivatives"},
        BadInvocation{"--torque-map x", "--torque-map"}, BadInvocation{"--dt 30", "--dt"},
        BadInvocation{"--dt 1e-9", "--dt"}),
    [](const ::testing::TestParamInfo<BadInvocation>& param) {
      return "case" + std::to_string(param.index);
    });

TEST_F(CircleTrackingCli, UnwritableOutputPathIsBadUsage) {
  const RunResult r = run("--csv /nonexistent_dir/quadctl/out.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--csv"), std::string::npos) << r.err;
  const RunResult s = run("--summary /nonexistent_dir/quadctl/out.json");
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.err.find("--summary"), std::string::npos) << s.err;
}

TEST_F(CircleTrackingCli, DivergingRunExitsThreeSayingWhenAndLeavesNoFile) {
  // At dt = 0.2 s the 12 rad/s attitude loop is far beyond its sampling limit (ω·dt = 2.4):
  // the sampled loop is unstable and the vehicle flips.
  const RunResult r =
      run("--dt 0.2 --csv '" + path("out.csv") + "' --summary '" + path("out.json") + "'");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("left its valid domain"), std::string::npos) << r.err;
  EXPECT_TRUE(listing().empty()) << "no half-written output";
}

TEST_F(CircleTrackingCli, HelpExitsZero) {
  const RunResult r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("usage: circle_tracking"), std::string::npos);
}

}  // namespace
