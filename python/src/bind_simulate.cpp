// simulate(): the closed loop run entirely in C++ (the GIL released), recorded straight into
// numpy arrays allocated up front; monte_carlo(): seeded fault samples looped in C++.
#include "common.hpp"
#include "controllers.hpp"

#include <cstring>
#include <string>
#include <utility>

namespace quadctl_py {

namespace {

using namespace quadctl;

// ---------------------------------------------------------------------------------------------
// Recorded channels.
// ---------------------------------------------------------------------------------------------

enum Channel : int {
  kTime,
  kPosition,
  kVelocity,
  kEuler,
  kEulerRate,
  kReferencePosition,
  kReferenceVelocity,
  kReferenceYaw,
  kReferenceEuler,
  kAchievedInput,
  kRequestedInput,
  kRotorSpeed,
  kAppliedRotorSpeed,
  kError,
  kTrackingErrors,
  kCommandedAccel,
  kCollectiveAccel,
  kStatus,  // "step_status": uint32 StatusFlag bits, the last one
  kChannelCount
};

struct ChannelSpec {
  const char* name;
  py::ssize_t width;  ///< 1: shape (n,); otherwise (n, width)
};

constexpr ChannelSpec kChannels[kChannelCount] = {
    {"t", 1},
    {"position", 3},
    {"velocity", 3},
    {"euler", 3},
    {"euler_rate", 3},
    {"reference_position", 3},
    {"reference_velocity", 3},
    {"reference_yaw", 1},
    {"reference_euler", 3},
    {"achieved_input", 4},
    {"requested_input", 4},
    {"rotor_speed", 4},
    {"applied_rotor_speed", 4},
    {"error", 1},
    {"tracking_errors", 12},
    {"commanded_accel", 3},
    {"collective_accel", 1},
    {"step_status", 1},
};

/// Writes period k's sample into row k − 1 of every channel that is recorded.
struct Recorder {
  std::array<double*, kChannelCount> out{};  // out[kStatus] unused
  std::uint32_t* status = nullptr;

  template <class V>
  static void put(double* d, std::size_t row, const V& v) noexcept {
    constexpr int n = V::RowsAtCompileTime;
    for (int j = 0; j < n; ++j)
      d[row * static_cast<std::size_t>(n) + static_cast<std::size_t>(j)] = v(j);
  }

  template <class Sample>
  void write(const Sample& s) noexcept {
    const std::size_t i = static_cast<std::size_t>(s.period - 1);
    const EulerStated& x = *s.state;
    const TrajectorySampled& r = *s.reference;
    const ControlOutputd& c = *s.control;
    if (double* d = out[kTime]) d[i] = s.time;
    if (double* d = out[kPosition]) put(d, i, x.position);
    if (double* d = out[kVelocity]) put(d, i, x.velocity);
    if (double* d = out[kEuler]) put(d, i, x.euler);
    if (double* d = out[kEulerRate]) put(d, i, x.euler_rate);
    if (double* d = out[kReferencePosition]) put(d, i, r.position);
    if (double* d = out[kReferenceVelocity]) put(d, i, r.velocity);
    if (double* d = out[kReferenceYaw]) d[i] = r.yaw;
    if (double* d = out[kReferenceEuler]) put(d, i, c.reference_euler);
    if (double* d = out[kAchievedInput]) put(d, i, c.achieved_input);
    if (double* d = out[kRequestedInput]) put(d, i, c.requested_input);
    if (double* d = out[kRotorSpeed]) put(d, i, c.rotor_speed);
    if (double* d = out[kAppliedRotorSpeed]) put(d, i, *s.rotor_speed);
    if (double* d = out[kError]) d[i] = (x.position - r.position).norm();
    if (double* d = out[kTrackingErrors]) put(d, i, c.errors.packed());
    if (double* d = out[kCommandedAccel]) put(d, i, c.commanded_accel);
    if (double* d = out[kCollectiveAccel]) d[i] = c.collective_accel;
    if (status != nullptr) status[i] = c.status.bits();
  }
};

// ---------------------------------------------------------------------------------------------
// One run, for concrete types.
// ---------------------------------------------------------------------------------------------

struct Start {
  EulerStated euler;
  bool has_rigid = false;  ///< a RigidBodyState was given (kept as is for the rigid body)
  RigidBodyStated rigid;
};

struct RunCore {
  SimulationResult<double> result;
  TrackingSummary<double> summary;
  EulerStated final_state;
};

template <class Plant>
typename Plant::State initial_state(const Start& s) noexcept {
  if constexpr (std::is_same_v<typename Plant::State, RigidBodyStated>) {
    if (s.has_rigid) return s.rigid;
  }
  return Plant::from_euler_state(s.euler);
}

template <class Plant, class Controller, class Trajectory>
RunCore run_one(const Plant& plant, Controller& controller, const Trajectory& trajectory,
                const Start& start, const SimulationConfig<double>& timing,
                const FaultConfigd& faults, Recorder* recorder) noexcept {
  typename Plant::State state = initial_state<Plant>(start);
  TrackingMetrics<double> metrics(timing.duration);
  RunCore out;
  out.result = simulate(plant, controller, trajectory, state, timing, faults,
                        [&](const auto& sample) noexcept {
                          metrics.add(sample);
                          if (recorder != nullptr) recorder->write(sample);
                          return true;
                        });
  out.summary = metrics.summary();
  out.final_state = Plant::to_euler_state(state);
  return out;
}

// Dispatch from Python objects to the concrete types (checked in argument order).

template <class F>
auto visit_plant(py::handle h, F&& f) {
  if (py::isinstance<PaperModeld>(h)) return f(h.cast<const PaperModeld&>());
  if (py::isinstance<RigidBodyModeld>(h)) return f(h.cast<const RigidBodyModeld&>());
  throw py::type_error("plant: expected PaperModel or RigidBodyModel, got " + type_name(h));
}

/// f(the Python controller's concrete C++ controller), for both frames of every kind.
template <class F>
auto visit_controller(py::handle h, F&& f) {
  if (py::isinstance<StateTransformationPy>(h)) return h.cast<StateTransformationPy&>().visit(f);
  if (py::isinstance<SmallAnglePdPy>(h)) return h.cast<SmallAnglePdPy&>().visit(f);
  if (py::isinstance<StateTransformationSo3Py>(h))
    return h.cast<StateTransformationSo3Py&>().visit(f);
  if (py::isinstance<GeometricPy>(h)) return h.cast<GeometricPy&>().visit(f);
  throw py::type_error(
      "controller: expected StateTransformationController, SmallAnglePdController, "
      "StateTransformationSo3Controller or GeometricController, got " +
      type_name(h));
}

template <class F>
auto visit_trajectory(py::handle h, F&& f) {
  if (py::isinstance<AscendingCircled>(h)) return f(h.cast<const AscendingCircled&>());
  if (py::isinstance<Hoverd>(h)) return f(h.cast<const Hoverd&>());
  if (py::isinstance<Lissajousd>(h)) return f(h.cast<const Lissajousd&>());
  throw py::type_error("trajectory: expected AscendingCircle, Hover or Lissajous, got " +
                       type_name(h));
}

double controller_period(py::handle controller) {
  return visit_controller(controller, [](auto& c) { return c.control_period(); });
}

/// The rotor frame of a controller's mixer.
template <class Controller>
constexpr QuadrotorFrame frame_of() {
  return std::is_same<typename Controller::MixerType, LayoutMixer>::value ? QuadrotorFrame::kX
                                                                          : QuadrotorFrame::kPlus;
}
QuadrotorFrame controller_frame(py::handle controller) {
  return visit_controller(controller,
                          [](auto& c) { return frame_of<std::decay_t<decltype(c)>>(); });
}

Start start_from(py::handle start, py::handle trajectory) {
  Start s;
  if (start.is_none()) {
    // At rest and level where the reference starts, with its yaw.
    const TrajectorySampled r0 =
        visit_trajectory(trajectory, [](const auto& tr) { return tr.sample(0.0); });
    s.euler.position = r0.position;
    s.euler.euler.z() = r0.yaw;
  } else if (py::isinstance<RigidBodyStated>(start)) {
    s.has_rigid = true;
    s.rigid = start.cast<RigidBodyStated>();
    s.euler = to_euler_state(s.rigid);
  } else {
    s.euler = any_state_to_euler(start, "start");
  }
  return s;
}

SimulationConfig<double> timing_from(py::handle config, py::handle duration,
                                     py::handle control_period, py::handle substeps,
                                     double default_period, QuadrotorFrame frame,
                                     std::string& owner) {
  SimulationConfig<double> t;
  if (!config.is_none()) {
    if (!duration.is_none() || !control_period.is_none() || !substeps.is_none())
      throw py::type_error(
          "config: give either config or duration/control_period/substeps, not both");
    owner = "config";
    return from_python<SimulationConfig<double>>(config, "config");
  }
  owner = "";
  t.duration = duration.is_none() ? 20.0 : from_python<double>(duration, "duration");
  t.control_period = control_period.is_none()
                         ? default_period
                         : from_python<double>(control_period, "control_period");
  t.substeps = substeps.is_none() ? 1 : from_python<int>(substeps, "substeps");
  t.rotor_frame = frame;
  return t;
}

FaultConfigd faults_from(py::handle faults) {
  if (faults.is_none()) return FaultConfigd{};
  const FaultConfigd f = from_python<FaultConfigd>(faults, "faults");
  check_valid(validate(f), "faults", py::cast(f));
  return f;
}

/// Checks the timing and its agreement with the controller (period, rotor frame).
void check_run(const SimulationConfig<double>& timing, const std::string& owner, double period,
               QuadrotorFrame frame) {
  check_valid(validate(timing), owner, py::cast(timing));
  if (!(timing.control_period == period)) {
    throw py::value_error(
        (owner.empty() ? std::string() : owner + ".") +
        "control_period: " + py::repr(py::cast(timing.control_period)).cast<std::string>() +
        " differs from the controller's control_period " +
        py::repr(py::cast(period)).cast<std::string>() +
        " (set config.control_period of the controller instead: it has one cycle time)");
  }
  if (timing.rotor_frame != frame) {
    throw py::value_error(
        (owner.empty() ? std::string() : owner + ".") +
        "rotor_frame: " + py::str(py::cast(timing.rotor_frame)).cast<std::string>() +
        " differs from the controller's frame " + py::str(py::cast(frame)).cast<std::string>() +
        " (the plant's rotors and the controller's mixer are one vehicle: build the controller "
        "with frame=... or leave config.rotor_frame to match it)");
  }
}

// ---------------------------------------------------------------------------------------------
// simulate().
// ---------------------------------------------------------------------------------------------

struct SimulationRun {
  SimulationStatus status = SimulationStatus::kCompleted;
  std::int64_t periods_run = 0;
  double end_time = 0.0;
  TrackingSummary<double> summary;
  EulerStated final_state;
  py::dict channels;
};

std::array<bool, kChannelCount> channels_to_record(py::handle record) {
  std::array<bool, kChannelCount> on{};
  if (record.is_none() || PyBool_Check(record.ptr())) {
    const bool all = record.is_none() ? false : record.cast<bool>();
    on.fill(all);
    return on;
  }
  py::list names;
  if (py::isinstance<py::str>(record)) {
    names.append(record);
  } else if (py::isinstance<py::sequence>(record) || py::isinstance<py::set>(record) ||
             py::isinstance<py::frozenset>(record)) {
    for (const auto& n : record) names.append(n);
  } else {
    throw py::type_error("record: expected a bool or a sequence of channel names, got " +
                         type_name(record));
  }
  for (const auto& n : names) {
    if (!py::isinstance<py::str>(n))
      throw py::type_error("record: channel names must be strings, got " + type_name(n));
    const std::string name = n.cast<std::string>();
    bool found = false;
    for (int c = 0; c < kChannelCount; ++c) {
      if (name == kChannels[c].name) {
        on[static_cast<std::size_t>(c)] = true;
        found = true;
      }
    }
    if (!found) {
      std::string all;
      for (const ChannelSpec& c : kChannels) all += (all.empty() ? "" : ", ") + std::string(c.name);
      throw py::value_error("record: unknown channel '" + name + "' (channels: " + all + ")");
    }
  }
  return on;
}

/// The firmware output modes (simulation/firmware_output.hpp).
constexpr OutputMode kOutputModes[] = {OutputMode::kRotorSpeeds, OutputMode::kWrench,
                                       OutputMode::kBodyRates, OutputMode::kAttitude,
                                       OutputMode::kNormalisedMotors};

std::string output_mode_names() {
  std::string names;
  for (const OutputMode m : kOutputModes) {
    names += (names.empty() ? "" : ", ") + std::string(to_string(m));
  }
  return names;
}

/// The output mode from an OutputMode, its CLI name ("rotor-speeds", "wrench", "rates",
/// "attitude", "normalised-motors") or its member name.
OutputMode output_mode_from(py::handle v) {
  if (py::isinstance<py::str>(v)) {
    const std::string name = v.cast<std::string>();
    for (const OutputMode m : kOutputModes) {
      if (name == to_string(m)) return m;
    }
    try {
      return enum_from_python<OutputMode>(v, "output");  // a member's name: BODY_RATES, ...
    } catch (const py::value_error&) {
      throw py::value_error("output: '" + name + "' is not one of " + output_mode_names() +
                            " (or an OutputMode)");
    }
  }
  const OutputMode m = enum_from_python<OutputMode>(v, "output");
  for (const OutputMode k : kOutputModes) {
    if (m == k) return m;
  }
  throw py::value_error("output: " + py::repr(v).cast<std::string>() + " is not one of " +
                        output_mode_names() + " (or an OutputMode)");
}

/// The firmware's settings besides the mode (FirmwareOutputStage's constructor arguments).
struct Firmware {
  OutputMode mode = OutputMode::kRotorSpeeds;
  Vec<3> rate_gain = Vec<3>::Constant(40.0);  ///< K_ω [1/s], the CLI's default
  bool has_curve = false;                     ///< else ThrustCurve::for_parameters
  ThrustCurved curve;
  double battery_voltage = 0.0;  ///< [V]
};

/// TypeError when `what` is given for a mode it does not apply to.
void check_applies(py::handle v, const char* what, bool applies, OutputMode mode,
                   const char* modes) {
  if (!v.is_none() && !applies)
    throw py::type_error(std::string(what) + ": applies only to output=" + modes +
                         " (got output=\"" + to_string(mode) + "\")");
}

Firmware firmware_from(py::handle output, py::handle rate_gain, py::handle thrust_curve,
                       py::handle battery_voltage) {
  Firmware fw;
  fw.mode = output_mode_from(output);
  const bool rate_loop = fw.mode == OutputMode::kBodyRates || fw.mode == OutputMode::kAttitude;
  const bool escs = fw.mode == OutputMode::kNormalisedMotors;
  check_applies(rate_gain, "rate_gain", rate_loop, fw.mode, "\"rates\" or \"attitude\"");
  check_applies(thrust_curve, "thrust_curve", escs, fw.mode, "\"normalised-motors\"");
  check_applies(battery_voltage, "battery_voltage", escs, fw.mode, "\"normalised-motors\"");
  if (!rate_gain.is_none()) {
    if (PyFloat_Check(rate_gain.ptr()) ||
        (PyLong_Check(rate_gain.ptr()) && !PyBool_Check(rate_gain.ptr()))) {
      fw.rate_gain.setConstant(from_python<double>(rate_gain, "rate_gain"));
    } else {
      fw.rate_gain = to_vec<3>(rate_gain, "rate_gain");
    }
  }
  if (!thrust_curve.is_none()) {
    fw.has_curve = true;
    fw.curve = from_python<ThrustCurved>(thrust_curve, "thrust_curve");
    check_valid(validate(fw.curve), "thrust_curve", py::cast(fw.curve));
  }
  if (!battery_voltage.is_none())
    fw.battery_voltage = from_python<double>(battery_voltage, "battery_voltage");
  if (fw.has_curve && fw.curve.reference_voltage > 0.0 && battery_voltage.is_none())
    throw py::type_error(
        "battery_voltage: required: thrust_curve compensates the battery (its reference_voltage "
        "is set)");
  return fw;
}

SimulationRun simulate_py(py::handle plant, py::handle controller, py::handle trajectory,
                          py::handle start, py::handle duration, py::handle control_period,
                          py::handle substeps, py::handle config, py::handle faults,
                          py::handle record, bool reset, py::handle output, py::handle rate_gain,
                          py::handle thrust_curve, py::handle battery_voltage) {
  // Argument order: plant, controller, trajectory, then the options.
  visit_plant(plant, [](const auto&) { return 0; });
  const double period = controller_period(controller);
  const QuadrotorFrame frame = controller_frame(controller);
  visit_trajectory(trajectory, [](const auto&) { return 0; });
  const Start s = start_from(start, trajectory);
  std::string owner;
  const SimulationConfig<double> timing =
      timing_from(config, duration, control_period, substeps, period, frame, owner);
  check_run(timing, owner, period, frame);
  const FaultConfigd f = faults_from(faults);
  const std::array<bool, kChannelCount> on = channels_to_record(record);
  const Firmware fw = firmware_from(output, rate_gain, thrust_curve, battery_voltage);

  // Every channel is a view into one block: one allocation per run, which the allocator keeps
  // for the next run (many separate arrays, freed together, are given back to the system and
  // page-faulted in again on every run, which costs more than the run itself).
  const py::ssize_t n = static_cast<py::ssize_t>(timing.periods());
  std::array<std::size_t, kChannelCount> offset{};
  std::size_t total = 0;
  bool any = false;
  for (int c = 0; c < kChannelCount; ++c) {
    if (!on[static_cast<std::size_t>(c)]) continue;
    any = true;
    offset[static_cast<std::size_t>(c)] = total;
    const std::size_t item = c == kStatus ? sizeof(std::uint32_t) : sizeof(double);
    const std::size_t bytes =
        static_cast<std::size_t>(n) * static_cast<std::size_t>(kChannels[c].width) * item;
    total += (bytes + 7u) / 8u * 8u;  // keep every channel 8-byte aligned
  }
  Recorder recorder;
  std::array<py::array, kChannelCount> arrays;
  if (any) {
    py::array_t<std::uint8_t> block(static_cast<py::ssize_t>(total));
    std::uint8_t* base = block.mutable_data();
    for (int c = 0; c < kChannelCount; ++c) {
      if (!on[static_cast<std::size_t>(c)]) continue;
      const ChannelSpec& spec = kChannels[c];
      std::vector<py::ssize_t> shape{n};
      if (spec.width > 1) shape.push_back(spec.width);
      void* data = base + offset[static_cast<std::size_t>(c)];
      if (c == kStatus) {
        arrays[static_cast<std::size_t>(c)] =
            py::array(py::dtype::of<std::uint32_t>(), shape, data, block);
        recorder.status = static_cast<std::uint32_t*>(data);
      } else {
        arrays[static_cast<std::size_t>(c)] =
            py::array(py::dtype::of<double>(), shape, data, block);
        recorder.out[static_cast<std::size_t>(c)] = static_cast<double*>(data);
      }
    }
  }
  Recorder* rec = any ? &recorder : nullptr;

  const RunCore core = visit_plant(plant, [&](const auto& p) {
    return visit_controller(controller, [&](auto& c) {
      return visit_trajectory(trajectory, [&](const auto& tr) {
        if (fw.mode == OutputMode::kRotorSpeeds) {
          py::gil_scoped_release release;
          if (reset) c.reset();
          return run_one(p, c, tr, s, timing, f, rec);
        }
        // The firmware of the mode, after the controller (its copy flies; its state is given
        // back to the Python controller afterwards, as a run without the stage leaves it).
        using Controller = std::decay_t<decltype(c)>;
        const QuadrotorParametersd& params = c.parameters();
        FirmwareOutputStage<Controller> stage(
            c, params, quadrotor_layout(params, frame), fw.mode, fw.rate_gain,
            fw.has_curve ? fw.curve : ThrustCurved::for_parameters(params), fw.battery_voltage);
        check_valid(stage.validation(), "");
        py::gil_scoped_release release;
        if (reset) stage.reset();
        RunCore out = run_one(p, stage, tr, s, timing, f, rec);
        c = stage.controller();
        return out;
      });
    });
  });

  SimulationRun run;
  run.status = core.result.status;
  run.periods_run = core.result.periods_run;
  run.end_time = core.result.end_time;
  run.summary = core.summary;
  run.final_state = core.final_state;
  for (int c = 0; c < kChannelCount; ++c) {
    if (!on[static_cast<std::size_t>(c)]) continue;
    py::object a = arrays[static_cast<std::size_t>(c)];
    if (run.periods_run < n) a = a[py::slice(0, static_cast<py::ssize_t>(run.periods_run), 1)];
    run.channels[kChannels[c].name] = a;
  }
  return run;
}

// ---------------------------------------------------------------------------------------------
// monte_carlo().
// ---------------------------------------------------------------------------------------------

/// A sampled range: fixed 0 (not sampled) or uniform on [lo, hi] (docs/monte-carlo.md §4).
struct Range {
  bool sampled = false;
  double lo = 0.0;
  double hi = 0.0;
};

/// None: not sampled; a number a: [−a, a] (symmetric) or [0, a]; a pair: [lo, hi].
Range range_from(py::handle v, const char* what, bool symmetric, double min, double max,
                 bool integer) {
  Range r;
  if (v.is_none()) return r;
  if (PyFloat_Check(v.ptr()) || (PyLong_Check(v.ptr()) && !PyBool_Check(v.ptr()))) {
    const double a = from_python<double>(v, what);
    r.lo = symmetric ? -a : 0.0;
    r.hi = a;
  } else {
    const Vec<2> pair = to_vec<2>(v, what);
    r.lo = pair(0);
    r.hi = pair(1);
  }
  r.sampled = true;
  const std::string bounds = "[" + py::repr(py::cast(min)).cast<std::string>() + ", " +
                             py::repr(py::cast(max)).cast<std::string>() + "]";
  if (!(std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo <= r.hi && r.lo >= min && r.hi <= max)) {
    throw py::value_error(std::string(what) + ": the range [" +
                          py::repr(py::cast(r.lo)).cast<std::string>() + ", " +
                          py::repr(py::cast(r.hi)).cast<std::string>() +
                          "] must be ordered and lie within " + bounds);
  }
  if (integer && (r.lo != std::floor(r.lo) || r.hi != std::floor(r.hi)))
    throw py::value_error(std::string(what) + ": the range must have integer bounds");
  return r;
}

/// hash2(a, b) = splitmix64(splitmix64(a) ^ b) (docs/monte-carlo.md §4).
std::uint64_t hash2(std::uint64_t a, std::uint64_t b) noexcept {
  std::uint64_t state = a;
  state = splitmix64_next(state) ^ b;
  return splitmix64_next(state);
}

/// One draw of `r` from the stream seeded `seed`: lo + (hi − lo) u, u the top 53 bits of
/// xoshiro256** times 2^-53; integers: lo + floor(u (hi − lo + 1)), at most hi.
double draw(const Range& r, std::uint64_t seed, bool integer) noexcept {
  if (!r.sampled) return 0.0;
  Xoshiro256StarStar rng(seed);
  const double u = static_cast<double>(rng.next() >> 11) * 0x1p-53;
  if (integer) return std::fmin(r.lo + std::floor(u * (r.hi - r.lo + 1.0)), r.hi);
  return r.lo + (r.hi - r.lo) * u;
}

// The stream ids of the campaign sampler (examples/common/monte_carlo_sampling.hpp, Parameter
// + 1); 0 seeds the sensor noise.
enum Stream : std::uint64_t {
  kMassStream = 1,
  kInertiaStream = 2,
  kWindStream = 3,
  kWindDirectionStream = 4,
  kNoiseStream = 9,
  kRotorLagStream = 10,
  kLatencyStream = 11,
};

// The sensor noise of scale 1, as the CLI's --noise (examples/common/scenario_runner.hpp).
constexpr double kNoisePositionSigma = 0.01;   // [m]
constexpr double kNoiseVelocitySigma = 0.02;   // [m/s]
constexpr double kNoiseEulerSigmaDeg = 0.5;    // [deg]
constexpr double kNoiseEulerRateSigma = 0.05;  // [rad/s]

struct MonteCarloResult {
  py::array_t<std::int32_t> status;
  py::array_t<std::int64_t> periods_run, guarded_steps, error_steps, latency;
  py::array_t<double> rms_error_m, steady_rms_error_m, max_error_m, final_error_m, max_ref_tilt_deg,
      max_tilt_deg, max_thrust_N, min_thrust_N;
  py::array_t<double> mass_error, inertia_error, wind, wind_direction, wind_force, noise, rotor_lag;
  py::array_t<std::uint64_t> noise_seed;
};

MonteCarloResult monte_carlo_py(std::int64_t runs, std::uint64_t seed, py::handle plant,
                                py::handle controller, py::handle trajectory, py::handle start,
                                py::handle duration, py::handle substeps, py::handle mass_error,
                                py::handle inertia_error, py::handle wind,
                                py::handle wind_direction, py::handle noise, py::handle rotor_lag,
                                py::handle latency, py::handle faults) {
  if (runs < 1)
    throw py::value_error("runs: must be at least 1 (got " + std::to_string(runs) + ")");
  visit_plant(plant, [](const auto&) { return 0; });
  const double period = controller_period(controller);
  const QuadrotorFrame frame = controller_frame(controller);
  visit_trajectory(trajectory, [](const auto&) { return 0; });
  const Start s = start_from(start, trajectory);
  std::string owner;
  const SimulationConfig<double> timing =
      timing_from(py::none(), duration, py::none(), substeps, period, frame, owner);
  check_run(timing, owner, period, frame);
  const Range mass_range = range_from(mass_error, "mass_error", true, -0.9, 9.0, false);
  const Range inertia_range = range_from(inertia_error, "inertia_error", true, -0.9, 9.0, false);
  const Range wind_range = range_from(wind, "wind", false, 0.0, 100.0, false);
  const Range direction_range =
      range_from(wind_direction, "wind_direction", false, -360.0, 360.0, false);
  const Range noise_range = range_from(noise, "noise", false, 0.0, 100.0, false);
  const Range lag_range = range_from(rotor_lag, "rotor_lag", false, 0.0, 1.0, false);
  const Range latency_range =
      range_from(latency, "latency", false, 0.0, static_cast<double>(kMaxLatencyPeriods), true);
  const FaultConfigd base = faults_from(faults);

  MonteCarloResult r;
  const py::ssize_t n = static_cast<py::ssize_t>(runs);
  r.status = py::array_t<std::int32_t>(n);
  py::array_t<std::int64_t>* ints[] = {&r.periods_run, &r.guarded_steps, &r.error_steps,
                                       &r.latency};
  for (py::array_t<std::int64_t>* a : ints) *a = py::array_t<std::int64_t>(n);
  py::array_t<double>* doubles[] = {&r.rms_error_m,
                                    &r.steady_rms_error_m,
                                    &r.max_error_m,
                                    &r.final_error_m,
                                    &r.max_ref_tilt_deg,
                                    &r.max_tilt_deg,
                                    &r.max_thrust_N,
                                    &r.min_thrust_N,
                                    &r.mass_error,
                                    &r.inertia_error,
                                    &r.wind,
                                    &r.wind_direction,
                                    &r.noise,
                                    &r.rotor_lag};
  for (py::array_t<double>* a : doubles) *a = py::array_t<double>(n);
  r.wind_force = py::array_t<double>({n, py::ssize_t{3}});
  r.noise_seed = py::array_t<std::uint64_t>(n);
  std::int32_t* status = r.status.mutable_data();
  std::int64_t* out_int[4];
  for (int k = 0; k < 4; ++k) out_int[k] = ints[k]->mutable_data();
  double* out[14];
  for (int k = 0; k < 14; ++k) out[k] = doubles[k]->mutable_data();
  double* force = r.wind_force.mutable_data();
  std::uint64_t* seeds = r.noise_seed.mutable_data();

  visit_plant(plant, [&](const auto& nominal_plant) {
    using Plant = std::decay_t<decltype(nominal_plant)>;
    return visit_controller(controller, [&](auto& prototype) {
      using Controller = std::decay_t<decltype(prototype)>;
      return visit_trajectory(trajectory, [&](const auto& tr) {
        py::gil_scoped_release release;
        const QuadrotorParametersd nominal = nominal_plant.parameters();
        for (std::int64_t i = 0; i < runs; ++i) {
          // Run i's sample depends on (seed, i) alone: key = hash2(seed, i), one stream per
          // parameter, the sensor noise seeded hash2(key, 0).
          const std::uint64_t key = hash2(seed, static_cast<std::uint64_t>(i));
          ParameterErrors<double> e;
          e.mass = draw(mass_range, hash2(key, kMassStream), false);
          e.inertia.setConstant(draw(inertia_range, hash2(key, kInertiaStream), false));
          const double w = draw(wind_range, hash2(key, kWindStream), false);
          const double dir_deg = draw(direction_range, hash2(key, kWindDirectionStream), false);
          const double dir = deg_to_rad(dir_deg);
          const double noise_scale = draw(noise_range, hash2(key, kNoiseStream), false);
          const double lag = draw(lag_range, hash2(key, kRotorLagStream), false);
          const double delay = draw(latency_range, hash2(key, kLatencyStream), true);
          FaultConfigd f = base;
          f.disturbance.wind_force += Vec<3>(w * std::cos(dir), w * std::sin(dir), 0.0);
          if (noise_range.sampled) {
            f.sensor.position_sigma.setConstant(noise_scale * kNoisePositionSigma);
            f.sensor.velocity_sigma.setConstant(noise_scale * kNoiseVelocitySigma);
            f.sensor.euler_sigma.setConstant(noise_scale * deg_to_rad(kNoiseEulerSigmaDeg));
            f.sensor.euler_rate_sigma.setConstant(noise_scale * kNoiseEulerRateSigma);
          }
          if (lag_range.sampled) {
            f.motors.time_constant_up = lag;
            f.motors.time_constant_down = lag;
          }
          if (latency_range.sampled) f.latency_periods = static_cast<int>(delay);
          f.sensor.seed = hash2(key, 0);
          const Plant p(with_errors(nominal, e));
          Controller c(prototype);
          c.reset();
          const RunCore core = run_one(p, c, tr, s, timing, f, nullptr);
          const std::size_t j = static_cast<std::size_t>(i);
          status[j] = static_cast<std::int32_t>(core.result.status);
          const TrackingSummary<double>& t = core.summary;
          const std::int64_t int_values[4] = {core.result.periods_run, t.guarded_steps,
                                              t.error_steps, static_cast<std::int64_t>(delay)};
          for (int k = 0; k < 4; ++k) out_int[k][j] = int_values[k];
          const double values[14] = {t.rms_error_m,
                                     t.steady_rms_error_m,
                                     t.max_error_m,
                                     t.final_error_m,
                                     t.max_ref_tilt_deg,
                                     t.max_tilt_deg,
                                     t.max_thrust_N,
                                     t.min_thrust_N,
                                     e.mass,
                                     e.inertia.x(),
                                     w,
                                     dir_deg,
                                     noise_scale,
                                     lag};
          for (int k = 0; k < 14; ++k) out[k][j] = values[k];
          for (int k = 0; k < 3; ++k) {
            force[3 * j + static_cast<std::size_t>(k)] = f.disturbance.wind_force(k);
          }
          seeds[j] = f.sensor.seed;
        }
        return 0;
      });
    });
  });
  return r;
}

}  // namespace

void bind_simulate(py::module_& m) {
  using TS = TrackingSummary<double>;
  Struct<TS>(m, "TrackingSummary",
             "The tracking metrics of a run (docs/scenarios-and-metrics.md S6).")
      .field("rms_error_m", &TS::rms_error_m, "RMS of |P − P_d| over the run [m]")
      .field("steady_rms_error_m", &TS::steady_rms_error_m, "the same for t ≥ duration/2 [m]")
      .field("max_error_m", &TS::max_error_m, "[m]")
      .field("final_error_m", &TS::final_error_m, "[m]")
      .field("max_ref_tilt_deg", &TS::max_ref_tilt_deg, "max of max(|φ_d|, |θ_d|) [deg]")
      .field("max_tilt_deg", &TS::max_tilt_deg, "max of max(|φ|, |θ|) [deg]")
      .field("max_thrust_N", &TS::max_thrust_N, "max of u1 [N]")
      .field("min_thrust_N", &TS::min_thrust_N, "min of u1 [N]")
      .field("guarded_steps", &TS::guarded_steps, "periods whose step had a guard act")
      .field("error_steps", &TS::error_steps, "periods whose step reported an error")
      .field("samples", &TS::samples, "periods sampled")
      .finish();

  py::class_<SimulationRun> run(
      m, "SimulationRun",
      "The result of simulate(): how it ended, the metrics, the final state and one numpy "
      "array per recorded channel, one row per completed control period k = 1..n (the state and "
      "reference at t_k = k·dt with the step that ran at t_(k−1)).");
  run.def_readonly("status", &SimulationRun::status, "SimulationStatus")
      .def_readonly("periods_run", &SimulationRun::periods_run, "completed control periods")
      .def_readonly("end_time", &SimulationRun::end_time, "time of the last valid state [s]")
      .def_readonly("summary", &SimulationRun::summary, "TrackingSummary")
      .def_readonly("final_state", &SimulationRun::final_state, "the last valid state (Euler form)")
      .def_property_readonly(
          "completed",
          [](const SimulationRun& r) { return r.status == SimulationStatus::kCompleted; },
          "status == SimulationStatus.COMPLETED")
      .def_property_readonly(
          "channels", [](const SimulationRun& r) { return py::tuple(r.channels.attr("keys")()); },
          "the names of the recorded channels")
      .def(
          "__getitem__",
          [](const SimulationRun& r, const std::string& name) -> py::object {
            if (!r.channels.contains(name))
              throw py::key_error("channel '" + name + "' was not recorded");
            return r.channels[py::str(name)];
          },
          py::arg("name"))
      .def(
          "as_dict", [](const SimulationRun& r) { return py::dict(r.channels); },
          "The recorded channels as a dict of arrays.")
      .def("__repr__", [](const SimulationRun& r) {
        return "SimulationRun(status=" + py::str(py::cast(r.status)).cast<std::string>() +
               ", periods_run=" + std::to_string(r.periods_run) + ", steady_rms_error_m=" +
               py::repr(py::cast(r.summary.steady_rms_error_m)).cast<std::string>() + ")";
      });
  for (const ChannelSpec& c : kChannels) {
    const std::string name = c.name;
    run.def_property_readonly(c.name, [name](const SimulationRun& r) -> py::object {
      if (!r.channels.contains(name))
        throw py::attribute_error("channel '" + name + "' was not recorded (see record=)");
      return r.channels[py::str(name)];
    });
  }
  py::tuple names(static_cast<std::size_t>(kChannelCount));
  for (int c = 0; c < kChannelCount; ++c) names[static_cast<std::size_t>(c)] = kChannels[c].name;
  m.attr("CHANNELS") = names;

  m.def("simulate", &simulate_py, py::arg("plant"), py::arg("controller"), py::arg("trajectory"),
        py::arg("start") = py::none(), py::kw_only(), py::arg("duration") = py::none(),
        py::arg("control_period") = py::none(), py::arg("substeps") = py::none(),
        py::arg("config") = py::none(), py::arg("faults") = py::none(), py::arg("record") = true,
        py::arg("reset") = true, py::arg("output") = "rotor-speeds",
        py::arg("rate_gain") = py::none(), py::arg("thrust_curve") = py::none(),
        py::arg("battery_voltage") = py::none(),
        R"(Runs the closed loop in C++ (quadctl::simulate) and returns a SimulationRun.

plant: PaperModel or RigidBodyModel; controller: any of the four controllers (stepped in place;
reset() first unless reset=False); trajectory: AscendingCircle, Hover or Lissajous; start: the
initial state (EulerState, VehicleState, RigidBodyState or 12/13 values; default: at rest and
level at the reference's start with its yaw). Timing: duration [s] (default 20), control_period
(default and required: the controller's), substeps (RK4 steps per period, default 1), or
config=SimulationConfig(...). The plant's rotors are those of the controller's frame (an X
controller flies an X vehicle; config.rotor_frame must agree). faults: FaultConfig (or a dict of
its fields). record: True (every channel of CHANNELS), False (metrics only) or a list of channel
names. output: what the simulated firmware takes from the controller
(simulation/firmware_output.hpp), an OutputMode or its CLI name: "rotor-speeds" (default: the
controller's speeds as they are), "wrench" (u1..u4 = requested_input, mixed by the firmware's
allocator of the frame's layout), "rates" (thrust and the body-rate setpoint, closed by the
firmware's rate loop with gain rate_gain [1/s], a number or 3, default 40, then mixed),
"attitude" (the attitude setpoint, closed by an attitude loop, the rate loop and the mixer) or
"normalised-motors" (the rotor speeds as ESC commands in [0, 1] through thrust_curve, default
ThrustCurve.for_parameters(controller.parameters), at battery_voltage [V], required when the
curve's reference_voltage is set; a clamped command is THRUST_SATURATED); the channels then hold
the firmware's wrench and rotor speeds. Invalid arguments raise TypeError/ValueError naming them;
a run that leaves the valid domain is not an error (see .status).)");

  py::class_<MonteCarloResult> mc(
      m, "MonteCarloResult",
      "One entry per run: status (SimulationStatus values), the TrackingSummary fields, and "
      "the sampled faults.");
  mc.def_readonly("status", &MonteCarloResult::status, "SimulationStatus values (int32)")
      .def_readonly("periods_run", &MonteCarloResult::periods_run)
      .def_readonly("rms_error_m", &MonteCarloResult::rms_error_m)
      .def_readonly("steady_rms_error_m", &MonteCarloResult::steady_rms_error_m)
      .def_readonly("max_error_m", &MonteCarloResult::max_error_m)
      .def_readonly("final_error_m", &MonteCarloResult::final_error_m)
      .def_readonly("max_ref_tilt_deg", &MonteCarloResult::max_ref_tilt_deg)
      .def_readonly("max_tilt_deg", &MonteCarloResult::max_tilt_deg)
      .def_readonly("max_thrust_N", &MonteCarloResult::max_thrust_N)
      .def_readonly("min_thrust_N", &MonteCarloResult::min_thrust_N)
      .def_readonly("guarded_steps", &MonteCarloResult::guarded_steps)
      .def_readonly("error_steps", &MonteCarloResult::error_steps)
      .def_readonly("mass_error", &MonteCarloResult::mass_error, "sampled relative mass error")
      .def_readonly("inertia_error", &MonteCarloResult::inertia_error,
                    "sampled relative inertia error (all three axes)")
      .def_readonly("wind", &MonteCarloResult::wind, "sampled wind magnitude [N]")
      .def_readonly("wind_direction", &MonteCarloResult::wind_direction,
                    "sampled wind direction, from +x towards +y [deg]")
      .def_readonly("wind_force", &MonteCarloResult::wind_force,
                    "the run's wind force, faults' plus sampled (runs, 3) [N]")
      .def_readonly("noise", &MonteCarloResult::noise, "sampled sensor noise scale")
      .def_readonly("rotor_lag", &MonteCarloResult::rotor_lag, "sampled rotor time constant [s]")
      .def_readonly("latency", &MonteCarloResult::latency, "sampled latency [control periods]")
      .def_readonly("noise_seed", &MonteCarloResult::noise_seed, "seed of each run's noise")
      .def_property_readonly(
          "completed",
          [](const MonteCarloResult& r) {
            return r.status.attr("__eq__")(static_cast<int>(SimulationStatus::kCompleted));
          },
          "a bool array: the runs that completed")
      .def("__len__", [](const MonteCarloResult& r) { return r.status.shape(0); })
      .def(
          "as_dict",
          [](py::object self) {
            py::dict d;
            for (const char* k : {"status",
                                  "periods_run",
                                  "rms_error_m",
                                  "steady_rms_error_m",
                                  "max_error_m",
                                  "final_error_m",
                                  "max_ref_tilt_deg",
                                  "max_tilt_deg",
                                  "max_thrust_N",
                                  "min_thrust_N",
                                  "guarded_steps",
                                  "error_steps",
                                  "mass_error",
                                  "inertia_error",
                                  "wind",
                                  "wind_direction",
                                  "wind_force",
                                  "noise",
                                  "rotor_lag",
                                  "latency",
                                  "noise_seed"}) {
              d[k] = self.attr(k);
            }
            return d;
          },
          "Every array by name.");

  m.def("monte_carlo", &monte_carlo_py, py::arg("runs"), py::arg("seed"), py::kw_only(),
        py::arg("plant"), py::arg("controller"), py::arg("trajectory"),
        py::arg("start") = py::none(), py::arg("duration") = py::none(),
        py::arg("substeps") = py::none(), py::arg("mass_error") = py::none(),
        py::arg("inertia_error") = py::none(), py::arg("wind") = py::none(),
        py::arg("wind_direction") = py::make_tuple(0.0, 360.0), py::arg("noise") = py::none(),
        py::arg("rotor_lag") = py::none(), py::arg("latency") = py::none(),
        py::arg("faults") = py::none(),
        R"(Runs `runs` seeded fault samples of one scenario in C++ and returns a MonteCarloResult.

Run i flies a plant built from with_errors(plant.parameters, errors_i) with a fresh copy of
`controller` (reset; it keeps its nominal parameters) on `trajectory`, with `faults` (default
none) plus the run's sample. Each sampled parameter is None (not sampled: 0), a number a
(uniform on [-a, a] for mass_error and inertia_error, on [0, a] for the others) or a pair
(lo, hi): mass_error and inertia_error (relative, one value for all three inertia axes), wind
(magnitude of a horizontal force [N], direction wind_direction [deg] from +x towards +y,
default uniform on [0, 360), added to faults.disturbance.wind_force), noise (sensor noise scale
S: sigma = S x (1 cm, 2 cm/s, 0.5 deg, 0.05 rad/s), replacing faults.sensor's sigmas), rotor_lag
(first-order time constant up and down [s]) and latency (integer control periods).
The sampling is the campaign sampler's (docs/monte-carlo.md §4): run i's sample is a function of
(seed, i) alone, so the runs equal those of `monte_carlo --seed S --mass-error uniform:lo,hi ...`
for the same scenario. Timing as simulate() (duration, substeps; the controller's period).)");
}

}  // namespace quadctl_py
