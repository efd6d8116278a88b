// Cost against work: one closed-loop run of the circle2160 circle (ω = 2160°/20 s, r = 1 m,
// v_z = 0.1 m/s) for a given duration, with the streaming tracking metrics.
//
//   long_run [DURATION_S [REPEATS]]      (defaults: 3600 s, 1 repeat)
//
// DURATION_S 20 is circle2160 itself; 3600 is one simulated hour (360,000 periods) of the
// same motion. The run is repeated REPEATS times (each from the start state); the medians of
// the wall time and of the process CPU time per control period (the CPU time is what a loaded
// machine does not inflate) and the peak resident set size are printed, so that
// `/usr/bin/time -v long_run 20` and `long_run 3600` can be compared.
#include <quadctl/quadctl.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/resource.h>
#define QUADCTL_HAVE_GETRUSAGE 1
#endif

namespace {

bool parse_positive(const char* text, double& value) {
  char* end = nullptr;
  value = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(value) && value > 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  double duration = 3600.0;
  double repeats_d = 1.0;
  if (argc > 3 || (argc > 1 && !parse_positive(argv[1], duration)) ||
      (argc > 2 && !parse_positive(argv[2], repeats_d))) {
    std::fprintf(stderr, "usage: long_run [DURATION_S > 0 [REPEATS >= 1]]\n");
    return 2;
  }
  const int repeats = std::max(1, static_cast<int>(repeats_d));

  using quadctl::AscendingCircled;
  const quadctl::QuadrotorParametersd params;
  const quadctl::PaperModeld plant(params);
  // Same angular rate as circle2160 (2160° in 20 s), continued for `duration`.
  const AscendingCircled trajectory =
      AscendingCircled::from_degrees(2160.0 * duration / 20.0, duration, 1.0, 0.1, 0.0);
  quadctl::SimulationConfig<double> config;
  config.duration = duration;

  std::vector<double> ns_per_period;
  std::vector<double> cpu_ns_per_period;
  quadctl::TrackingSummary<double> summary;
  quadctl::SimulationResult<double> result;
  for (int r = 0; r < repeats; ++r) {
    quadctl::StateTransformationControllerd controller(params, quadctl::ControllerConfigd{});
    quadctl::EulerStated x;
    x.position = quadctl::Vector3<double>(0.0, 1.0, 0.0);
    quadctl::TrackingMetrics<double> metrics(duration);
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    result = quadctl::simulate(plant, controller, trajectory, x, config, [&metrics](const auto& s) {
      metrics.add(s);
      return true;
    });
    const auto t1 = std::chrono::steady_clock::now();
    const std::clock_t c1 = std::clock();
    const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
    const double cpu_ns =
        static_cast<double>(c1 - c0) * (1e9 / static_cast<double>(CLOCKS_PER_SEC));
    const double periods = static_cast<double>(std::max<std::int64_t>(1, result.periods_run));
    ns_per_period.push_back(ns / periods);
    cpu_ns_per_period.push_back(cpu_ns / periods);
    summary = metrics.summary();
  }
  std::sort(ns_per_period.begin(), ns_per_period.end());
  const double median = ns_per_period[ns_per_period.size() / 2];
  std::sort(cpu_ns_per_period.begin(), cpu_ns_per_period.end());
  const double cpu_median = cpu_ns_per_period[cpu_ns_per_period.size() / 2];

  long max_rss_kib = -1;
#ifdef QUADCTL_HAVE_GETRUSAGE
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) max_rss_kib = usage.ru_maxrss;
#endif
  std::printf("duration_s=%.0f periods=%lld status=%s repeats=%d\n", duration,
              static_cast<long long>(result.periods_run), quadctl::to_string(result.status),
              repeats);
  std::printf("ns_per_period_median=%.1f run_ms_median=%.3f\n", median,
              median * static_cast<double>(result.periods_run) * 1e-6);
  std::printf("cpu_ns_per_period_median=%.1f\n", cpu_median);
  std::printf(
      "rms_error_m=%.6g steady_rms_error_m=%.6g max_error_m=%.6g guarded_steps=%lld "
      "error_steps=%lld\n",
      summary.rms_error_m, summary.steady_rms_error_m, summary.max_error_m,
      static_cast<long long>(summary.guarded_steps), static_cast<long long>(summary.error_steps));
  std::printf("max_rss_kib=%ld\n", max_rss_kib);
  return result.status == quadctl::SimulationStatus::kCompleted ? 0 : 3;
}
