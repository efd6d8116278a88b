// Contract of the circle_tracking binary (docs/cli.md), run as a user would run it.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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

  /// Runs circle_tracking with `args` (already shell-quoted where needed), in `cwd` if given.
  /// `before`, when given, is a shell command run first in the same shell (e.g. a reader
  /// started in the background); the shell waits for it before returning.
  RunResult run(const std::string& args, const std::string& cwd = "",
                const std::string& before = "") const {
    const std::string out = path("stdout.txt");
    const std::string err = path("stderr.txt");
    std::string cmd = std::string("'") + QUADCTL_CIRCLE_TRACKING + "' " + args + " >'" + out +
                      "' 2>'" + err + "' </dev/null";
    if (!cwd.empty()) cmd = "cd '" + cwd + "' && " + cmd;
    if (!before.empty()) cmd = before + "\n" + cmd + "\nrc=$?; wait; exit $rc";
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = read_file(out);
    r.err = read_file(err);
    std::remove(out.c_str());
    std::remove(err.c_str());
    return r;
  }
  /// Files left in the scratch folder (nothing may be created on error), sorted.
  std::vector<std::string> listing(const std::string& sub = "") const {
    std::vector<std::string> names;
    const std::string cmd = "ls -A '" + dir_ + (sub.empty() ? "" : "/" + sub) + "'";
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
        "\"max_thrust_N\"", "\"min_thrust_N\"", "\"guarded_steps\"", "\"error_steps\"",
        "\"degrees\": 720", "\"duration\": 20", "\"radius\": 1", "\"climb_rate\": 0.1",
        "\"dt\": 0.01", "\"model\": \"paper\""}) {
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

/// The number after `"key": ` in a flat JSON object (NaN when the key is missing).
double json_number(const std::string& json, const std::string& key) {
  const std::string pattern = "\"" + key + "\": ";
  const std::size_t at = json.find(pattern);
  if (at == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + at + pattern.size(), nullptr);
}

// The geometric SE(3) controller flies circle2160 on the rigid-body plant to within 1 mm in
// steady state (0.130 mm measured; the error halves with dt, i.e. it is the zero-order hold).
TEST_F(CircleTrackingCli, GeometricControllerTracksCircle2160) {
  const RunResult r =
      run("--controller geometric --model rigid-body --summary '" + path("s.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = read_file(path("s.json"));
  EXPECT_NE(json.find("\"controller\": \"geometric\""), std::string::npos) << json;
  const double steady = json_number(json, "steady_rms_error_m");
  EXPECT_LT(steady, 1e-3) << json;
  EXPECT_GT(steady, 1e-5) << json;  // the hold's error is there: the run did fly the circle
}

TEST_F(CircleTrackingCli, CompareWithGeometricRunsAllThree) {
  const RunResult r = run("--compare --controller geometric --degrees 720");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* row : {"| st-backstepping |", "| saa-pd |", "| geometric |"})
    EXPECT_NE(r.out.find(row), std::string::npos) << row << " missing in " << r.out;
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

// Every fault flag reaches the summary JSON, by name and value.
TEST_F(CircleTrackingCli, SummaryNamesEveryFaultUsed) {
  const RunResult r =
      run("--model rigid-body --degrees 720 --duration 4 --mass-error 0.1 --inertia-error -0.2 "
          "--wind 0.25,-0.5,0 --noise 0.5 --rotor-lag 0.02 --latency 2 --seed 18446744073709551615 "
          "--initial-tilt 10 --summary '" +
          path("f.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = read_file(path("f.json"));
  for (const char* key :
       {"\"faults\": {\"mass_error\": 0.1, \"inertia_error\": -0.2, \"wind\": [0.25, -0.5, 0], "
        "\"noise\": 0.5, \"rotor_lag\": 0.02, \"latency\": 2, \"seed\": 18446744073709551615, "
        "\"initial_tilt_deg\": 10}"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " missing in " << json;
  }
}

// Without fault flags the JSON still names the faults, all zero; the run is the plain one.
TEST_F(CircleTrackingCli, SummaryWithoutFaultsSaysNone) {
  const RunResult r = run("--degrees 720 --duration 2 --summary '" + path("n.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = read_file(path("n.json"));
  EXPECT_NE(json.find("\"faults\": {\"mass_error\": 0, \"inertia_error\": 0, \"wind\": [0, 0, "
                      "0], \"noise\": 0, \"rotor_lag\": 0, \"latency\": 0, \"seed\": 0, "
                      "\"initial_tilt_deg\": 0}"),
            std::string::npos)
      << json;
}

// A fault reaches the plant, not the controller: a 20 % heavier plant, flown by a controller that
// believes the nominal mass, sags by g F/(1 + k1 k2) = 0.392 m (hand value), which dominates the
// steady RMS error.
TEST_F(CircleTrackingCli, FaultFlagsChangeTheRunAsExpected) {
  const RunResult nominal = run("--model rigid-body --summary '" + path("a.json") + "'");
  ASSERT_EQ(nominal.exit_code, 0) << nominal.err;
  const RunResult heavy =
      run("--model rigid-body --mass-error 0.2 --summary '" + path("b.json") + "'");
  ASSERT_EQ(heavy.exit_code, 0) << heavy.err;
  auto steady = [](const std::string& json) {
    const std::string key = "\"steady_rms_error_m\": ";
    const std::size_t at = json.find(key);
    return at == std::string::npos ? -1.0 : std::stod(json.substr(at + key.size()));
  };
  const double a = steady(read_file(path("a.json")));
  const double b = steady(read_file(path("b.json")));
  EXPECT_LT(a, 1e-3);
  // The altitude sag g F/(1 + k1 k2) = 9.806 * 0.2 / 5 = 0.392 m, plus a horizontal part from the
  // mis-scaled centripetal feed-forward (measured 0.403 m in all): within 0.39 .. 0.45 m.
  EXPECT_GT(b, 0.39);
  EXPECT_LT(b, 0.45);
}

// The X frame and the output modes from the command line (rigid body, circle2160): X tracks as
// "+" does (0.111 mm both; bound 0.5 mm), the wrench through the firmware's mixer the same, the
// rates through the rate loop K_ω = 40/s 3.59 mm (bound 6 mm) and worse at K_ω = 20/s (7.2 mm:
// the loop's lag 1/K_ω), which shows the flag reaches the loop. The summary names them.
TEST_F(CircleTrackingCli, XFrameAndEveryOutputModeFlyCircle2160) {
  struct Case {
    const char* args;
    double bound;
  };
  const Case cases[] = {{"--layout x", 0.5e-3},
                        {"--layout x --output wrench", 0.5e-3},
                        {"--layout x --output rates", 6e-3},
                        {"--layout plus --output rates --controller geometric", 6e-3},
                        {"--layout x --output attitude", 6e-3},
                        {"--layout x --output normalised-motors", 0.5e-3}};
  for (const Case& c : cases) {
    const RunResult r =
        run(std::string("--model rigid-body ") + c.args + " --summary '" + path("s.json") + "'");
    ASSERT_EQ(r.exit_code, 0) << c.args << ": " << r.err;
    const std::string json = read_file(path("s.json"));
    const double steady = json_number(json, "steady_rms_error_m");
    EXPECT_LT(steady, c.bound) << c.args << ": " << json;
    EXPECT_GT(steady, 1e-5) << c.args << ": " << json;
  }
  const RunResult x =
      run("--model rigid-body --layout x --output rates --summary '" + path("x.json") + "'");
  ASSERT_EQ(x.exit_code, 0) << x.err;
  const std::string json = read_file(path("x.json"));
  EXPECT_NE(json.find("\"layout\": \"x\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"output\": \"rates\""), std::string::npos) << json;
  EXPECT_NE(x.out.find("x frame, output rates"), std::string::npos) << x.out;
  const RunResult slow =
      run("--model rigid-body --layout x --output rates --rate-gain 20 "
          "--summary '" +
          path("slow.json") + "'");
  ASSERT_EQ(slow.exit_code, 0) << slow.err;
  EXPECT_GT(json_number(read_file(path("slow.json")), "steady_rms_error_m"),
            1.5 * json_number(json, "steady_rms_error_m"));
}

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
        BadInvocation{"--dt 1e-9", "--dt"},
        // Every scenario input is bounded to what can be flown (see --help).
        BadInvocation{"--degrees 1e300", "--degrees"},
        BadInvocation{"--degrees -1000001", "--degrees"},
        BadInvocation{"--yaw-rate 1e308", "--yaw-rate"},
        BadInvocation{"--yaw-rate -100.5", "--yaw-rate"},
        BadInvocation{"--radius 1e300", "--radius"}, BadInvocation{"--radius 10001", "--radius"},
        BadInvocation{"--climb-rate 1e308", "--climb-rate"},
        BadInvocation{"--climb-rate -1e308", "--climb-rate"},
        BadInvocation{"--climb-rate 100.5", "--climb-rate"},
        BadInvocation{"--duration 1e300", "--duration"},
        BadInvocation{"--duration 2e6 --dt 100", "--duration"},
        // ... and so is the reference they give: angular rate, speed, centripetal acceleration.
        BadInvocation{"--degrees 1e6 --duration 1", "--degrees"},
        BadInvocation{"--degrees 2160 --duration 0.1 --dt 0.01", "--degrees"},
        BadInvocation{"--radius 1e4", "--radius"},
        BadInvocation{"--degrees 45837 --radius 10", "--radius"},
        // The fault flags: each bounded, each naming itself.
        BadInvocation{"--mass-error -1", "--mass-error"},
        BadInvocation{"--mass-error 10", "--mass-error"},
        BadInvocation{"--mass-error nan", "--mass-error"},
        BadInvocation{"--inertia-error -0.95", "--inertia-error"},
        BadInvocation{"--inertia-error x", "--inertia-error"},
        BadInvocation{"--wind 1,2", "--wind"}, BadInvocation{"--wind 1,2,3,4", "--wind"},
        BadInvocation{"--wind a,b,c", "--wind"}, BadInvocation{"--wind 0,0,101", "--wind"},
        BadInvocation{"--wind 0,inf,0", "--wind"}, BadInvocation{"--wind ,,", "--wind"},
        BadInvocation{"--noise -0.1", "--noise"}, BadInvocation{"--noise 101", "--noise"},
        BadInvocation{"--rotor-lag -0.01", "--rotor-lag"},
        BadInvocation{"--rotor-lag 1.5", "--rotor-lag"}, BadInvocation{"--latency -1", "--latency"},
        BadInvocation{"--latency 33", "--latency"}, BadInvocation{"--latency 1.5", "--latency"},
        BadInvocation{"--seed -1", "--seed"},
        BadInvocation{"--seed 18446744073709551616", "--seed"},
        BadInvocation{"--seed 1e3", "--seed"}, BadInvocation{"--initial-tilt 90", "--initial-tilt"},
        BadInvocation{"--layout h", "--layout"}, BadInvocation{"--layout", "--layout"},
        BadInvocation{"--output thrust", "--output"}, BadInvocation{"--rate-gain 0", "--rate-gain"},
        BadInvocation{"--rate-gain 1001", "--rate-gain"},
        BadInvocation{"--rate-gain nan", "--rate-gain"},
        BadInvocation{"--initial-tilt -95", "--initial-tilt"}),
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

TEST_F(CircleTrackingCli, HelpStatesTheBoundsAndEveryExitStatus) {
  const RunResult r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* text :
       {"Bounds:", "1e6 degrees", "1e4 m", "100 m/s", "100 rad/s", "1e3 m/s", "1e4 m/s^2",
        "Exit status:", "2 bad usage", "3 the simulation", "4 the controller reported an error"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text << " missing in:\n" << r.out;
  }
}

// ---- Outputs that are not regular files -------------------------------------------------
// These tests never name a node under /dev itself: a binary that still renamed its temporary
// file over the target would then replace the machine's /dev/null. They use copies instead.

bool is_char_device(const std::string& p) {
  struct stat st;
  return ::lstat(p.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

/// A copy of the memory device (1, minor) at `p` (3: /dev/null, 7: /dev/full); false when it
/// cannot be made and opened (not root, no CAP_MKNOD, a nodev mount).
bool make_char_device(const std::string& p, unsigned minor) {
  if (::geteuid() != 0) return false;
  if (::mknod(p.c_str(), static_cast<mode_t>(S_IFCHR | 0666), ::makedev(1u, minor)) != 0) {
    return false;
  }
  const int fd = ::open(p.c_str(), O_WRONLY);
  if (fd < 0) {
    ::unlink(p.c_str());
    return false;
  }
  ::close(fd);
  return true;
}

void write_text(const std::string& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
}

TEST_F(CircleTrackingCli, CharacterDeviceIsWrittenDirectlyAndStaysADevice) {
  if (!make_char_device(path("null"), 3)) GTEST_SKIP() << "needs root and mknod (c 1 3)";
  const RunResult r = run("--degrees 720 --duration 2 --csv '" + path("null") + "' --summary '" +
                          path("s.json") + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(is_char_device(path("null"))) << "the device node was replaced";
  EXPECT_EQ(listing(), (std::vector<std::string>{"null", "s.json"})) << "no temporary file left";
}

TEST_F(CircleTrackingCli, WriteErrorOnADeviceFailsNamingTheFlagAndCommitsNothing) {
  if (!make_char_device(path("full"), 7)) GTEST_SKIP() << "needs root and mknod (c 1 7)";
  write_text(path("s.json"), "old summary\n");
  const RunResult r = run("--degrees 720 --duration 2 --summary '" + path("s.json") + "' --csv '" +
                          path("full") + "'");
  EXPECT_NE(r.exit_code, 0);
  const std::vector<std::string> lines = split_lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_NE(lines[0].find("--csv"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find(std::strerror(ENOSPC)), std::string::npos) << lines[0];
  EXPECT_TRUE(is_char_device(path("full"))) << "the device node was replaced";
  EXPECT_EQ(read_file(path("s.json")), "old summary\n") << "--summary committed before --csv";
  EXPECT_EQ(listing(), (std::vector<std::string>{"full", "s.json"})) << "no temporary file left";
}

TEST_F(CircleTrackingCli, FifoIsWrittenDirectly) {
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0) << std::strerror(errno);
  // The reader gives up after 10 s, so that a binary that never opens the FIFO cannot hang.
  const RunResult r = run("--degrees 720 --duration 2 --csv '" + path("fifo") + "'", "",
                          "timeout 10 cat '" + path("fifo") + "' >'" + path("got.csv") + "' &");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(split_lines(read_file(path("got.csv"))).size(), 201u) << "header + 200 rows";
  struct stat st;
  ASSERT_EQ(::lstat(path("fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO was replaced";
}

TEST_F(CircleTrackingCli, StandardOutputAsCsvGoesToTheStream) {
  // What --csv /dev/stdout resolves to: /proc/self/fd/1, here through a link of our own.
  ASSERT_EQ(::symlink("/proc/self/fd/1", path("to_stdout").c_str()), 0);
  const RunResult r = run("--degrees 720 --duration 2 --csv '" + path("to_stdout") + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("st-backstepping on the paper model"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.compare(0, 11, "t,x,y,z,x_d"), 0) << "the CSV, whole, comes first:\n" << r.out;
  EXPECT_EQ(split_lines(r.out).size(), 201u + 11u) << "CSV header + 200 rows + the report";
  struct stat st;
  ASSERT_EQ(::lstat(path("to_stdout").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode)) << "the link was replaced";
  EXPECT_EQ(listing(), (std::vector<std::string>{"to_stdout"}));
}

TEST_F(CircleTrackingCli, DirectoryAsOutputIsBadUsageAndNothingIsWritten) {
  ASSERT_EQ(::mkdir(path("outdir").c_str(), 0755), 0);
  write_text(path("s.json"), "old summary\n");
  write_text(path("c.csv"), "old csv\n");
  const std::string s = " --summary '" + path("s.json") + "'";
  const std::string c = " --csv '" + path("c.csv") + "'";
  struct Case {
    std::string args;
    const char* flag;
  };
  for (const Case& k : {Case{s + " --csv '" + path("outdir") + "/'", "--csv"},
                        Case{s + " --csv '" + path("outdir") + "'", "--csv"},
                        Case{c + " --summary '" + path("outdir") + "'", "--summary"}}) {
    const RunResult r = run("--duration 2" + k.args);
    EXPECT_EQ(r.exit_code, 2) << k.args << "\n" << r.err;
    const std::vector<std::string> lines = split_lines(r.err);
    ASSERT_EQ(lines.size(), 1u) << r.err;
    EXPECT_NE(lines[0].find(k.flag), std::string::npos) << lines[0];
    EXPECT_TRUE(r.out.empty()) << "a usage error is found before the run:\n" << r.out;
    EXPECT_EQ(read_file(path("s.json")), "old summary\n") << k.args;
    EXPECT_EQ(read_file(path("c.csv")), "old csv\n") << k.args;
    EXPECT_EQ(listing(), (std::vector<std::string>{"c.csv", "outdir", "s.json"})) << k.args;
    EXPECT_TRUE(listing("outdir").empty()) << k.args;
  }
}

TEST_F(CircleTrackingCli, LaterFailingOutputLeavesAnEarlierOneUncommitted) {
  // --csv is finished first and succeeds; --summary then fails: the CSV must not be renamed.
  if (!make_char_device(path("full"), 7)) GTEST_SKIP() << "needs root and mknod (c 1 7)";
  write_text(path("c.csv"), "old csv\n");
  const RunResult r = run("--degrees 720 --duration 2 --csv '" + path("c.csv") + "' --summary '" +
                          path("full") + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--summary"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(path("c.csv")), "old csv\n");
  EXPECT_EQ(listing(), (std::vector<std::string>{"c.csv", "full"}));
}

struct SameFile {
  const char* setup;  ///< shell command run in the scratch folder first ("" for none)
  const char* csv;
  const char* summary;
};

class CircleTrackingSameFile : public CircleTrackingCli,
                               public ::testing::WithParamInterface<SameFile> {};

TEST_P(CircleTrackingSameFile, IsBadUsageNamingSummaryAndWritesNothing) {
  const SameFile& k = GetParam();
  if (k.setup[0] != '\0') {
    ASSERT_EQ(std::system(("cd '" + dir_ + "' && " + k.setup).c_str()), 0) << k.setup;
  }
  const std::vector<std::string> before = listing();
  const std::string old_content = read_file(path("out.csv"));
  const RunResult r = run(
      std::string("--degrees 720 --duration 2 --csv '") + k.csv + "' --summary '" + k.summary + "'",
      dir_);
  EXPECT_EQ(r.exit_code, 2) << k.csv << " / " << k.summary << "\n" << r.err;
  const std::vector<std::string> lines = split_lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_NE(lines[0].find("--summary"), std::string::npos) << lines[0];
  EXPECT_EQ(listing(), before);
  EXPECT_EQ(read_file(path("out.csv")), old_content);
}

INSTANTIATE_TEST_SUITE_P(
    Spellings, CircleTrackingSameFile,
    ::testing::Values(SameFile{"", "out.csv", "./out.csv"},
                      SameFile{"mkdir sub", "out.csv", "sub/../out.csv"},
                      SameFile{"mkdir sub", "sub/../out.csv", "./out.csv"},
                      SameFile{"echo old > out.csv", "out.csv", "./out.csv"},
                      SameFile{"echo old > out.csv && ln out.csv hard.csv", "out.csv", "hard.csv"},
                      SameFile{"echo old > out.csv && ln -s out.csv soft.csv", "soft.csv",
                               "out.csv"},
                      SameFile{"mkdir sub && ln -s .. sub/up", "sub/up/out.csv", "out.csv"}),
    [](const ::testing::TestParamInfo<SameFile>& param) {
      return "case" + std::to_string(param.index);
    });

TEST_F(CircleTrackingCli, DifferentFilesInTheSameFolderAreFine) {
  ASSERT_EQ(std::system(("cd '" + dir_ + "' && echo old > a.csv && ln -s a.csv link.csv").c_str()),
            0);
  const RunResult r = run("--degrees 720 --duration 2 --csv link.csv --summary ./b.json", dir_);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  struct stat st;
  ASSERT_EQ(::lstat(path("link.csv").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode)) << "a symbolic link stays a link; its target is replaced";
  EXPECT_EQ(split_lines(read_file(path("a.csv"))).size(), 201u);
  EXPECT_EQ(listing(), (std::vector<std::string>{"a.csv", "b.json", "link.csv"}));
}

// ---- Every number written is finite; JSON stays JSON --------------------------------------

/// A minimal strict JSON checker (RFC 8259 grammar; no inf, nan or other extensions).
class JsonChecker {
 public:
  explicit JsonChecker(const std::string& text) : s_(text) {}
  bool valid() {
    ws();
    if (!value()) return false;
    ws();
    return i_ == s_.size();
  }
  int nulls = 0;

 private:
  bool value() {
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    if (c == '{') return object();
    if (c == '[') return array();
    if (c == '"') return string();
    if (c == '-' || (c >= '0' && c <= '9')) return number();
    if (literal("true") || literal("false")) return true;
    if (literal("null")) {
      ++nulls;
      return true;
    }
    return false;
  }
  bool object() {
    ++i_;
    ws();
    if (peek('}')) return true;
    for (;;) {
      ws();
      if (!string()) return false;
      ws();
      if (!peek(':')) return false;
      ws();
      if (!value()) return false;
      ws();
      if (peek('}')) return true;
      if (!peek(',')) return false;
    }
  }
  bool array() {
    ++i_;
    ws();
    if (peek(']')) return true;
    for (;;) {
      ws();
      if (!value()) return false;
      ws();
      if (peek(']')) return true;
      if (!peek(',')) return false;
    }
  }
  bool string() {
    if (!peek('"')) return false;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (static_cast<unsigned char>(s_[i_]) < 0x20) return false;
      if (s_[i_] == '\\') ++i_;
      ++i_;
    }
    return peek('"');
  }
  bool number() {
    peek('-');
    if (peek('0')) {
    } else if (!digits()) {
      return false;
    }
    if (peek('.') && !digits()) return false;
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (!peek('+')) peek('-');
      if (!digits()) return false;
    }
    return true;
  }
  bool digits() {
    const std::size_t start = i_;
    while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_])) != 0) ++i_;
    return i_ > start;
  }
  bool literal(const char* word) {
    const std::size_t n = std::strlen(word);
    if (s_.compare(i_, n, word) != 0) return false;
    i_ += n;
    return true;
  }
  bool peek(char c) {
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void ws() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_])) != 0) ++i_;
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

TEST(JsonCheckerSelfTest, RejectsWhatIsNotJson) {
  EXPECT_TRUE(JsonChecker("{\"a\": -1.5e+3, \"b\": [0, true, null], \"c\": \"x\"}").valid());
  EXPECT_FALSE(JsonChecker("{\"a\": inf}").valid());
  EXPECT_FALSE(JsonChecker("{\"a\": -nan}").valid());
  EXPECT_FALSE(JsonChecker("{\"a\": 1e}").valid());
  EXPECT_FALSE(JsonChecker("{\"a\": 1,}").valid());
}

TEST_F(CircleTrackingCli, ExtremeRunsWriteOnlyFiniteNumbersAndReadableMessages) {
  struct Case {
    const char* args;
    bool accepted;  ///< within the bounds: must complete and write its summary
  };
  for (const Case& k : {
           // Outside the bounds: refused, or at least never an inf in the summary.
           Case{"--radius 1e300 --duration 1", false},
           Case{"--climb-rate 1e308 --duration 1", false},
           Case{"--degrees 1e300 --duration 1", false},
           Case{"--yaw-rate 1e308 --duration 1", false},
           // At the bounds: accepted, finite.
           Case{"--radius 1e4 --degrees 0 --duration 2", true},
           Case{"--radius 10 --degrees 5729 --duration 10", true},
           Case{"--climb-rate 100 --duration 5", true},
           Case{"--climb-rate -100 --duration 5 --controller saa-pd", true},
           Case{"--compare --climb-rate -100 --duration 3 --yaw-rate 100", true},
           Case{"--model rigid-body --climb-rate 100 --duration 5", true},
           Case{"--yaw-rate -100 --duration 5", true},
       }) {
    std::remove(path("s.json").c_str());
    const RunResult r = run(std::string(k.args) + " --summary '" + path("s.json") + "'");
    if (k.accepted) {
      EXPECT_EQ(r.exit_code, 0) << k.args << "\n" << r.err;
    }
    for (const std::string& line : split_lines(r.out + r.err)) {
      EXPECT_LT(line.size(), 200u) << k.args << ": unreadable line " << line.substr(0, 80);
    }
    if (r.exit_code != 0) {
      EXPECT_EQ(listing(), std::vector<std::string>{}) << k.args << ": no summary on failure";
      continue;
    }
    const std::string json = read_file(path("s.json"));
    for (const char* bad : {"inf", "nan", "INF", "NAN"}) {
      EXPECT_EQ(json.find(bad), std::string::npos) << k.args << ": " << bad << " in " << json;
    }
    JsonChecker checker(json);
    EXPECT_TRUE(checker.valid()) << k.args << ": not JSON: " << json;
    EXPECT_EQ(checker.nulls, 0) << k.args << ": a metric was not finite: " << json;
  }
}

}  // namespace
