// Google Benchmark suite for quadctl.
//
// What is timed, and on which data:
// - model derivatives and RK4 steps: states and held inputs recorded along a circle2160 run
//   (docs/scenarios-and-metrics.md), cycled so that every call sees a different, realistic state;
// - one controller step: the (state, reference) pairs that the same controller saw along its
//   own circle2160 run, so that every branch (guards, saturation) is taken as in flight;
// - the rotor map both ways, on the recorded rotor speeds and requested inputs;
// - a whole circle2160 run (2000 control periods, 1 RK4 sub-step, streaming metrics);
// - a batch of 1,000 circle2160 runs spread over N std::threads (wall-clock time).
//
// `bench_quadctl --count-instructions` (run under valgrind's callgrind, which run_benchmarks
// does) instead steps every controller over its recorded data with callgrind collecting only
// around those loops, and dumps one profile per controller: the instructions per step, a figure
// that does not depend on the machine's load (bench_fragments.cmake turns it into a table).
#include <benchmark/benchmark.h>
#include <valgrind/callgrind.h>

#include <quadctl/quadctl.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <thread>
#include <type_traits>
#include <vector>

namespace {

using quadctl::AscendingCircle;
using quadctl::ControlOutput;
using quadctl::EulerState;
using quadctl::PaperModel;
using quadctl::PlantInput;
using quadctl::QuadrotorParameters;
using quadctl::RigidBodyModel;
using quadctl::RigidBodyState;
using quadctl::SimulationConfig;
using quadctl::TrajectorySample;

// The controllers as templates of the scalar alone (the library's have a mixer parameter with a
// default, which a `template <class> class` parameter does not take on every compiler). The
// names are the library's, so that the benchmark names stay those of the tables.
template <class S>
using StateTransformationController = quadctl::StateTransformationController<S>;
template <class S>
using SmallAnglePdController = quadctl::SmallAnglePdController<S>;
template <class S>
using StateTransformationSo3Controller = quadctl::StateTransformationSo3Controller<S>;
template <class S>
using GeometricController = quadctl::GeometricController<S>;
/// The state transformation on an X frame (LayoutRotorMixer: the general allocator).
template <class S>
class StateTransformationXController
    : public quadctl::StateTransformationController<S, quadctl::LayoutRotorMixer<S>> {
 public:
  using Base = quadctl::StateTransformationController<S, quadctl::LayoutRotorMixer<S>>;
  StateTransformationXController(const QuadrotorParameters<S>& p,
                                 const quadctl::ControllerConfig<S>& c)
      : Base(p, c, quadctl::x_layout(p)) {}
};

/// The circle2160 scenario (paper/scenarios.hpp).
template <class Scalar>
AscendingCircle<Scalar> circle2160() {
  return quadctl::circle2160<Scalar>().trajectory;
}

/// Start state of the scenarios: at rest, level, at (0, 1, 0).
template <class Scalar>
EulerState<Scalar> start_state() {
  return quadctl::circle2160<Scalar>().start;
}

/// What one control period of a circle2160 run looked like.
template <class Scalar>
struct Record {
  EulerState<Scalar> state;            ///< plant state at t_k (paper form)
  TrajectorySample<Scalar> reference;  ///< reference at t_k
  ControlOutput<Scalar> control;       ///< the controller's output at t_k
  PlantInput<Scalar> input;            ///< what the plant saw over the period
};

/// Runs circle2160 with `Controller` on the paper model and records every period.
template <class Scalar, template <class> class Controller>
std::vector<Record<Scalar>> record_run() {
  const QuadrotorParameters<Scalar> params;
  const PaperModel<Scalar> plant(params);
  Controller<Scalar> controller(params, typename Controller<Scalar>::Config{});
  const AscendingCircle<Scalar> trajectory = circle2160<Scalar>();
  std::vector<Record<Scalar>> records;
  records.reserve(2001);
  // The controller sees (state, reference) at t_k; the observer reports the state at t_{k+1}
  // with the output of the step at t_k, so keep the pair of the previous sample.
  EulerState<Scalar> pending_state = start_state<Scalar>();
  TrajectorySample<Scalar> pending_ref = trajectory.sample(Scalar(0));
  auto observer = [&](const auto& sample) {
    Record<Scalar> r;
    r.state = pending_state;
    r.reference = pending_ref;
    r.control = *sample.control;
    r.input = quadctl::rotor_speeds_to_input(params, r.control.rotor_speed);
    records.push_back(r);
    pending_state = *sample.state;
    pending_ref = *sample.reference;
    return true;
  };
  EulerState<Scalar> x = start_state<Scalar>();
  SimulationConfig<Scalar> config;
  // A controller of the X frame flies an X plant.
  if (std::is_same<typename Controller<Scalar>::MixerType,
                   quadctl::LayoutRotorMixer<Scalar>>::value)
    config.rotor_frame = quadctl::QuadrotorFrame::kX;
  quadctl::simulate(plant, controller, trajectory, x, config, observer);
  return records;
}

template <class Scalar, template <class> class Controller>
const std::vector<Record<Scalar>>& records() {
  static const std::vector<Record<Scalar>> r = record_run<Scalar, Controller>();
  return r;
}

/// Records of the paper's controller (the default data set).
template <class Scalar>
const std::vector<Record<Scalar>>& st_records() {
  return records<Scalar, StateTransformationController>();
}

/// Next index in a cyclic walk through n records.
inline std::size_t next(std::size_t i, std::size_t n) { return i + 1 == n ? 0 : i + 1; }

// ---------------------------------------------------------------------------------------
// Models

template <class Scalar>
void BM_PaperModelDerivative(benchmark::State& state) {
  const auto& rec = st_records<Scalar>();
  const PaperModel<Scalar> model{QuadrotorParameters<Scalar>{}};
  std::size_t i = 0;
  for (auto _ : state) {
    EulerState<Scalar> dx = model.derivative(rec[i].state, rec[i].input);
    benchmark::DoNotOptimize(dx);
    i = next(i, rec.size());
  }
}

template <class Scalar>
void BM_RigidBodyModelDerivative(benchmark::State& state) {
  const auto& rec = st_records<Scalar>();
  std::vector<RigidBodyState<Scalar>> states;
  states.reserve(rec.size());
  for (const auto& r : rec) states.push_back(quadctl::to_rigid_body_state(r.state));
  const RigidBodyModel<Scalar> model{QuadrotorParameters<Scalar>{}};
  std::size_t i = 0;
  for (auto _ : state) {
    RigidBodyState<Scalar> dx = model.derivative(states[i], rec[i].input);
    benchmark::DoNotOptimize(dx);
    i = next(i, rec.size());
  }
}

template <class Scalar>
void BM_PaperModelRk4Step(benchmark::State& state) {
  const auto& rec = st_records<Scalar>();
  const PaperModel<Scalar> model{QuadrotorParameters<Scalar>{}};
  const Scalar h = Scalar(0.01);
  std::size_t i = 0;
  for (auto _ : state) {
    const PlantInput<Scalar>& in = rec[i].input;
    const auto f = [&model, &in](Scalar /*t*/, const EulerState<Scalar>& s) noexcept {
      return model.derivative(s, in);
    };
    EulerState<Scalar> x = quadctl::rk4_step(f, Scalar(0), rec[i].state, h);
    benchmark::DoNotOptimize(x);
    i = next(i, rec.size());
  }
}

template <class Scalar>
void BM_RigidBodyModelRk4Step(benchmark::State& state) {
  const auto& rec = st_records<Scalar>();
  std::vector<RigidBodyState<Scalar>> states;
  states.reserve(rec.size());
  for (const auto& r : rec) states.push_back(quadctl::to_rigid_body_state(r.state));
  const RigidBodyModel<Scalar> model{QuadrotorParameters<Scalar>{}};
  const Scalar h = Scalar(0.01);
  std::size_t i = 0;
  for (auto _ : state) {
    const PlantInput<Scalar>& in = rec[i].input;
    const auto f = [&model, &in](Scalar /*t*/, const RigidBodyState<Scalar>& s) noexcept {
      return model.derivative(s, in);
    };
    RigidBodyState<Scalar> x = quadctl::rk4_step(f, Scalar(0), states[i], h);
    benchmark::DoNotOptimize(x);
    i = next(i, rec.size());
  }
}

// ---------------------------------------------------------------------------------------
// Controllers: one composed step (altitude, yaw, position, reference attitude, attitude,
// torque mapping, rotor map).

template <class Scalar, template <class> class Controller>
void BM_ControllerStep(benchmark::State& state) {
  const auto& rec = records<Scalar, Controller>();
  Controller<Scalar> controller(QuadrotorParameters<Scalar>{},
                                typename Controller<Scalar>::Config{});
  ControlOutput<Scalar> out;
  std::size_t i = 0;
  for (auto _ : state) {
    quadctl::Status s = controller.step(rec[i].state, rec[i].reference, out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
    benchmark::ClobberMemory();
    i = next(i, rec.size());
  }
}

// ---------------------------------------------------------------------------------------
// Rotor map

template <class Scalar>
void BM_RotorSpeedsToInput(benchmark::State& state) {
  const auto& rec = st_records<Scalar>();
  const QuadrotorParameters<Scalar> params;
  std::size_t i = 0;
  for (auto _ : state) {
    PlantInput<Scalar> in = quadctl::rotor_speeds_to_input(params, rec[i].control.rotor_speed);
    benchmark::DoNotOptimize(in);
    i = next(i, rec.size());
  }
}

template <class Scalar>
void BM_InputToRotorSpeeds(benchmark::State& state) {
  const auto& rec = st_records<Scalar>();
  const QuadrotorParameters<Scalar> params;
  std::size_t i = 0;
  for (auto _ : state) {
    quadctl::RotorCommand<Scalar> cmd =
        quadctl::input_to_rotor_speeds(params, rec[i].control.requested_input);
    benchmark::DoNotOptimize(cmd);
    i = next(i, rec.size());
  }
}

// ---------------------------------------------------------------------------------------
// Trajectory

template <class Scalar>
void BM_TrajectorySample(benchmark::State& state) {
  const AscendingCircle<Scalar> trajectory = circle2160<Scalar>();
  std::int64_t k = 0;
  for (auto _ : state) {
    TrajectorySample<Scalar> s = trajectory.sample(static_cast<Scalar>(k) * Scalar(0.01));
    benchmark::DoNotOptimize(s);
    k = k + 1 == 2000 ? 0 : k + 1;
  }
}

// ---------------------------------------------------------------------------------------
// Whole runs

/// One circle2160 run of the paper's controller on the paper model, with the streaming
/// tracking metrics (what circle_tracking does, minus the I/O). Returns the RMS error.
template <class Scalar>
Scalar circle2160_run() {
  const QuadrotorParameters<Scalar> params;
  const PaperModel<Scalar> plant(params);
  StateTransformationController<Scalar> controller(params, quadctl::ControllerConfig<Scalar>{});
  const AscendingCircle<Scalar> trajectory = circle2160<Scalar>();
  EulerState<Scalar> x = start_state<Scalar>();
  const SimulationConfig<Scalar> config;
  quadctl::TrackingMetrics<Scalar> metrics(config.duration);
  quadctl::simulate(plant, controller, trajectory, x, config, [&metrics](const auto& s) {
    metrics.add(s);
    return true;
  });
  return metrics.summary().rms_error_m;
}

template <class Scalar>
void BM_Circle2160Run(benchmark::State& state) {
  for (auto _ : state) {
    Scalar rms = circle2160_run<Scalar>();
    benchmark::DoNotOptimize(rms);
  }
  state.counters["periods_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * 2000.0, benchmark::Counter::kIsRate);
}

/// 1,000 circle2160 runs over state.range(0) threads; wall-clock time.
void BM_Circle2160Batch1000(benchmark::State& state) {
  constexpr int kRuns = 1000;
  const int threads = static_cast<int>(state.range(0));
  std::vector<double> sink(static_cast<std::size_t>(threads), 0.0);
  for (auto _ : state) {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) {
      // Runs t, t + threads, t + 2 threads, ...: an even split of the 1,000 runs.
      pool.emplace_back([t, threads, &sink] {
        double acc = 0.0;
        for (int run = t; run < kRuns; run += threads) acc += circle2160_run<double>();
        sink[static_cast<std::size_t>(t)] = acc;
      });
    }
    for (std::thread& th : pool) th.join();
    benchmark::DoNotOptimize(sink.data());
    benchmark::ClobberMemory();
  }
  state.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()) * kRuns,
                                                    benchmark::Counter::kIsRate);
  state.counters["threads"] = static_cast<double>(threads);
}

}  // namespace

BENCHMARK_TEMPLATE(BM_PaperModelDerivative, double);
BENCHMARK_TEMPLATE(BM_PaperModelDerivative, float);
BENCHMARK_TEMPLATE(BM_RigidBodyModelDerivative, double);
BENCHMARK_TEMPLATE(BM_RigidBodyModelDerivative, float);
BENCHMARK_TEMPLATE(BM_PaperModelRk4Step, double);
BENCHMARK_TEMPLATE(BM_PaperModelRk4Step, float);
BENCHMARK_TEMPLATE(BM_RigidBodyModelRk4Step, double);
BENCHMARK_TEMPLATE(BM_RigidBodyModelRk4Step, float);
BENCHMARK_TEMPLATE(BM_ControllerStep, double, StateTransformationController);
BENCHMARK_TEMPLATE(BM_ControllerStep, float, StateTransformationController);
BENCHMARK_TEMPLATE(BM_ControllerStep, double, SmallAnglePdController);
BENCHMARK_TEMPLATE(BM_ControllerStep, float, SmallAnglePdController);
BENCHMARK_TEMPLATE(BM_ControllerStep, double, StateTransformationSo3Controller);
BENCHMARK_TEMPLATE(BM_ControllerStep, float, StateTransformationSo3Controller);
BENCHMARK_TEMPLATE(BM_ControllerStep, double, GeometricController);
BENCHMARK_TEMPLATE(BM_ControllerStep, float, GeometricController);
BENCHMARK_TEMPLATE(BM_ControllerStep, double, StateTransformationXController);
BENCHMARK_TEMPLATE(BM_ControllerStep, float, StateTransformationXController);
BENCHMARK_TEMPLATE(BM_RotorSpeedsToInput, double);
BENCHMARK_TEMPLATE(BM_RotorSpeedsToInput, float);
BENCHMARK_TEMPLATE(BM_InputToRotorSpeeds, double);
BENCHMARK_TEMPLATE(BM_InputToRotorSpeeds, float);
BENCHMARK_TEMPLATE(BM_TrajectorySample, double);
BENCHMARK_TEMPLATE(BM_TrajectorySample, float);
BENCHMARK_TEMPLATE(BM_Circle2160Run, double)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_Circle2160Run, float)->Unit(benchmark::kMicrosecond);
/// Thread counts 1, 2, ... up to every core (at least 1 and 2, for the scaling figure).
void batch_thread_counts(benchmark::internal::Benchmark* b) {
  const unsigned cores = std::thread::hardware_concurrency();
  const long most = cores > 2u ? static_cast<long>(cores) : 2L;
  for (long n = 1; n <= most; n *= 2) b->Arg(n);
  if ((most & (most - 1)) != 0) b->Arg(most);
}
// Wall-clock time decides (UseRealTime); the CPU column is that of the whole process, so that
// CPU / real time shows how many cores the batch really got.
BENCHMARK(BM_Circle2160Batch1000)
    ->Apply(batch_thread_counts)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

namespace {

/// `steps` steps of Controller over its records with callgrind collecting, then one dump named
/// `name` (see the file comment).
template <class Scalar, template <class> class Controller>
void count_instructions(const char* name, int steps) {
  const auto& rec = records<Scalar, Controller>();
  Controller<Scalar> controller(QuadrotorParameters<Scalar>{},
                                typename Controller<Scalar>::Config{});
  ControlOutput<Scalar> out;
  std::size_t i = 0;
  // One step outside the count: first-call effects (lazy binding) are not the step's.
  controller.step(rec[0].state, rec[0].reference, out);
  CALLGRIND_ZERO_STATS;
  CALLGRIND_TOGGLE_COLLECT;
  for (int k = 0; k < steps; ++k) {
    quadctl::Status s = controller.step(rec[i].state, rec[i].reference, out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
    i = next(i, rec.size());
  }
  CALLGRIND_TOGGLE_COLLECT;
  CALLGRIND_DUMP_STATS_AT(name);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--count-instructions") == 0) {
    if (RUNNING_ON_VALGRIND == 0) {
      std::fputs(
          "bench_quadctl --count-instructions: run it under valgrind --tool=callgrind "
          "--collect-atstart=no\n",
          stderr);
      return 2;
    }
    constexpr int kSteps = 2000;
    count_instructions<double, StateTransformationController>(
        "BM_ControllerStep<double, StateTransformationController>", kSteps);
    count_instructions<float, StateTransformationController>(
        "BM_ControllerStep<float, StateTransformationController>", kSteps);
    count_instructions<double, StateTransformationXController>(
        "BM_ControllerStep<double, StateTransformationXController>", kSteps);
    count_instructions<float, StateTransformationXController>(
        "BM_ControllerStep<float, StateTransformationXController>", kSteps);
    count_instructions<double, SmallAnglePdController>(
        "BM_ControllerStep<double, SmallAnglePdController>", kSteps);
    count_instructions<float, SmallAnglePdController>(
        "BM_ControllerStep<float, SmallAnglePdController>", kSteps);
    count_instructions<double, StateTransformationSo3Controller>(
        "BM_ControllerStep<double, StateTransformationSo3Controller>", kSteps);
    count_instructions<double, GeometricController>(
        "BM_ControllerStep<double, GeometricController>", kSteps);
    count_instructions<float, GeometricController>("BM_ControllerStep<float, GeometricController>",
                                                   kSteps);
    std::printf("steps per count: %d\n", kSteps);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
