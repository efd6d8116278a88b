/// @file
/// Monte Carlo campaigns (docs/monte-carlo.md): the campaign's definition (scenario,
/// controllers, distributions), flying one (run, controller), its JSONL record, and the
/// threaded runner that hands the records on in run order whatever the number of threads.
#pragma once

#include "common/monte_carlo_sampling.hpp"
#include "common/robustness_study.hpp"
#include "common/scenario_runner.hpp"

#include <quadctl/quadctl.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace quadctl_examples {
namespace monte_carlo {

/// The JSONL header's "format".
inline constexpr const char* kJsonlFormat = "quadctl-monte-carlo/1";

// ---------------------------------------------------------------------------------------------
// Controllers.
// ---------------------------------------------------------------------------------------------

/// A controller a campaign can fly: a name, the controller class (ControllerKind) and an
/// optional edit of its configuration after the campaign's settings (derivatives, torque map,
/// control period) are applied.
struct ControllerVariant {
  using EditCascade = void (*)(quadctl::ControllerConfig<double>&);
  using EditGeometric = void (*)(quadctl::GeometricConfig<double>&);

  constexpr ControllerVariant(const char* variant_name, ControllerKind variant_kind,
                              EditCascade cascade_edit = nullptr,
                              EditGeometric geometric_edit = nullptr,
                              bool selected_by_default = true)
      : name(variant_name),
        kind(variant_kind),
        edit_cascade(cascade_edit),
        edit_geometric(geometric_edit),
        in_default(selected_by_default) {}

  const char* name;
  ControllerKind kind;
  EditCascade edit_cascade;      ///< for the cascades (st-backstepping, saa-pd, st-so3)
  EditGeometric edit_geometric;  ///< for geometric
  bool in_default;               ///< flown when --controllers is not given
};

namespace detail {
/// The variants "+integral": EstimationConfig::force = kIntegral (k_I = 2/s³) on top of the
/// campaign's settings.
inline void integral_on(quadctl::ControllerConfig<double>& c) {
  c.estimation.force = quadctl::ForceEstimation::kIntegral;
}
}  // namespace detail

/// Every controller `--controllers` accepts, in output order (records of a run are sorted by
/// this order whatever order the list gives). A variant is one line here, e.g.
///   {"saa-pd+integral", ControllerKind::kSmallAnglePd, detail::integral_on, nullptr, false},
/// (the last argument: not in the default list). Append new variants: the order is the records'.
inline const std::vector<ControllerVariant>& controller_variants() {
  static const std::vector<ControllerVariant> variants = {
      {"st-backstepping", ControllerKind::kStateTransformation},
      {"saa-pd", ControllerKind::kSmallAnglePd},
      {"geometric", ControllerKind::kGeometric},
      {"st-so3", ControllerKind::kStateTransformationSo3},
      // The flight preset (ControllerConfig::for_flight(): disturbance estimation, flatness
      // derivatives, rigid-body torque map, attitude gains 10/s), and the SAA with integral
      // action; not flown unless --controllers names them.
      {"st-backstepping+flight", ControllerKind::kStateTransformation,
       [](quadctl::ControllerConfig<double>& c) {
         const double dt = c.control_period;
         c = quadctl::ControllerConfig<double>::for_flight();
         c.control_period = dt;
       },
       nullptr, false},
      {"saa-pd+integral", ControllerKind::kSmallAnglePd, detail::integral_on, nullptr, false},
      // Integral action (k_I = 2/s³) in the state transformation's altitude and position loops,
      // with the Euler and with the SO(3) attitude law (the demo's campaign flies them).
      {"st-backstepping+integral", ControllerKind::kStateTransformation, detail::integral_on,
       nullptr, false},
      {"st-so3+integral", ControllerKind::kStateTransformationSo3, detail::integral_on, nullptr,
       false},
  };
  return variants;
}

/// The names of controller_variants(), separated by `sep`.
inline std::string controller_names(const char* sep) {
  std::string s;
  for (const ControllerVariant& v : controller_variants()) {
    if (!s.empty()) s += sep;
    s += v.name;
  }
  return s;
}

/// "a,b,c" → indices into controller_variants(), ascending and unique; `where` names the flag.
inline std::vector<std::size_t> parse_controllers(const std::string& where,
                                                  const std::vector<std::string>& names) {
  const std::vector<ControllerVariant>& all = controller_variants();
  std::vector<std::size_t> out;
  for (const std::string& n : names) {
    std::size_t i = 0;
    while (i < all.size() && n != all[i].name) ++i;
    if (i == all.size()) {
      throw UsageError(where + ": '" + n + "' is not one of " + controller_names(", "));
    }
    if (std::find(out.begin(), out.end(), i) != out.end()) {
      throw UsageError(where + ": '" + n + "' is listed twice");
    }
    out.push_back(i);
  }
  if (out.empty()) throw UsageError(where + ": needs at least one controller");
  std::sort(out.begin(), out.end());
  return out;
}

inline std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    parts.push_back(text.substr(begin, comma == std::string::npos ? comma : comma - begin));
    if (comma == std::string::npos) return parts;
    begin = comma + 1;
  }
}

inline std::vector<std::size_t> default_controllers() {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < controller_variants().size(); ++i) {
    if (controller_variants()[i].in_default) out.push_back(i);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// The campaign.
// ---------------------------------------------------------------------------------------------

/// The scenario every run flies. Default: circle2160 on the rigid-body plant with the
/// rigid-body torque map and analytic reference-angle derivatives.
struct ScenarioSpec {
  Scenario scenario;  ///< circle2160: 2160° in 20 s, r = 1 m, v_z = 0.1 m/s, dt = 0.01 s
  ModelKind model = ModelKind::kRigidBody;
  quadctl::TorqueMapping torque_mapping = quadctl::TorqueMapping::kRigidBody;
  quadctl::ReferenceDerivatives derivatives = quadctl::ReferenceDerivatives::kAnalytic;
};

/// A campaign: `runs` runs of `scenario`, each flown by every controller of `controllers` on
/// the sample draw_sample(distributions, seed, run index).
struct Campaign {
  std::uint64_t runs = 0;
  std::uint64_t seed = 0;
  std::vector<std::size_t> controllers = default_controllers();
  ScenarioSpec scenario;
  Distributions distributions = default_distributions();
};

/// Largest campaign.
inline constexpr std::uint64_t kMaxRuns = 1000000000ULL;

/// The flag (or config key) a scenario field is set by, for messages.
inline std::string scenario_label(const char* key) {
  const std::string k = key;
  if (k == "degrees" || k == "duration" || k == "model") return "--" + k;
  return "--config: scenario." + k;
}

/// Checks the scenario against circle_tracking's bounds (docs/cli.md §2).
inline void check(const ScenarioSpec& s) {
  const Scenario& sc = s.scenario;
  const auto fail = [](const char* key, const std::string& what) {
    throw UsageError(scenario_label(key) + ": " + what);
  };
  if (!(std::fabs(sc.degrees) <= 1e6)) fail("degrees", "must lie in [-1e6, 1e6]");
  if (!(sc.duration > 0.0 && sc.duration <= 1e6)) fail("duration", "must lie in (0, 1e6] s");
  if (!(sc.radius >= 0.0 && sc.radius <= 1e4)) fail("radius", "must lie in [0, 1e4] m");
  if (!(std::fabs(sc.climb_rate) <= 100.0)) fail("climb_rate", "must lie in [-100, 100] m/s");
  if (!(std::fabs(sc.yaw_rate) <= 100.0)) fail("yaw_rate", "must lie in [-100, 100] rad/s");
  if (!(sc.dt > 0.0 && sc.dt <= sc.duration)) fail("dt", "must lie in (0, duration]");
  if (sc.duration / sc.dt > 1e8) fail("dt", "more than 1e8 control periods (duration / dt)");
  if (sc.substeps < 1 || sc.substeps > 100000) fail("substeps", "must lie in [1, 100000]");
  const double w = std::fabs(sc.degrees * quadctl::pi<double>() / 180.0 / sc.duration);
  if (w > 100.0) fail("degrees", "the circle's angular rate exceeds 100 rad/s");
  if (w * sc.radius > 1e3) fail("radius", "the circle's speed exceeds 1e3 m/s");
  if (w * w * sc.radius > 1e4) fail("radius", "the circle's centripetal acceleration exceeds 1e4");
}

inline nlohmann::ordered_json to_json(const ScenarioSpec& s) {
  nlohmann::ordered_json j;
  j["trajectory"] = "ascending-circle";
  j["degrees"] = s.scenario.degrees;
  j["duration"] = s.scenario.duration;
  j["radius"] = s.scenario.radius;
  j["climb_rate"] = s.scenario.climb_rate;
  j["yaw_rate"] = s.scenario.yaw_rate;
  j["dt"] = s.scenario.dt;
  j["substeps"] = s.scenario.substeps;
  j["model"] = to_string(s.model);
  j["torque_mapping"] = to_string(s.torque_mapping);
  j["derivatives"] = to_string(s.derivatives);
  return j;
}

/// The campaign as a JSON object. It is also a valid --config file.
inline nlohmann::ordered_json to_json(const Campaign& c) {
  nlohmann::ordered_json j;
  j["runs"] = c.runs;
  j["seed"] = c.seed;
  nlohmann::ordered_json names = nlohmann::ordered_json::array();
  for (const std::size_t i : c.controllers) names.push_back(controller_variants()[i].name);
  j["controllers"] = names;
  j["scenario"] = to_json(c.scenario);
  nlohmann::ordered_json d;
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    d[parameters()[i].key] = to_json(c.distributions[i]);
  }
  j["distributions"] = d;
  return j;
}

inline ModelKind parse_model(const std::string& where, const std::string& v) {
  if (v == "paper") return ModelKind::kPaper;
  if (v == "rigid-body") return ModelKind::kRigidBody;
  throw UsageError(where + ": '" + v + "' is not paper or rigid-body");
}

/// Which fields a configuration file set (flags given on the command line override them).
struct ConfigKeys {
  bool runs = false;
  bool seed = false;
  bool torque_mapping = false;
};

namespace detail {

inline std::uint64_t json_uint(const std::string& where, const nlohmann::json& j, std::uint64_t lo,
                               std::uint64_t hi) {
  // A parsed non-negative integer is "unsigned" in nlohmann_json; a negative one is not.
  if (!j.is_number_unsigned()) {
    throw UsageError(where + ": must be an integer from " + std::to_string(lo) + " to " +
                     std::to_string(hi));
  }
  const std::uint64_t v = j.get<std::uint64_t>();
  if (v < lo || v > hi) {
    throw UsageError(where + ": must be an integer from " + std::to_string(lo) + " to " +
                     std::to_string(hi));
  }
  return v;
}

inline double json_real(const std::string& where, const nlohmann::json& j) {
  if (!j.is_number()) throw UsageError(where + ": must be a number");
  return j.get<double>();
}

inline std::string json_string(const std::string& where, const nlohmann::json& j) {
  if (!j.is_string()) throw UsageError(where + ": must be a string");
  return j.get<std::string>();
}

}  // namespace detail

/// Applies a configuration file's object to `c` (docs/monte-carlo.md §3): keys "runs", "seed",
/// "controllers", "scenario" and "distributions"; an unknown key is an error. The object a
/// JSONL header holds under "campaign" is such a file.
inline ConfigKeys apply_config(const nlohmann::json& j, Campaign& c) {
  const std::string where = "--config";
  ConfigKeys set;
  if (!j.is_object()) throw UsageError(where + ": the file must hold one JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    const nlohmann::json& v = it.value();
    if (key == "runs") {
      c.runs = detail::json_uint(where + ": runs", v, 1, kMaxRuns);
      set.runs = true;
    } else if (key == "seed") {
      c.seed = detail::json_uint(where + ": seed", v, 0, UINT64_MAX);
      set.seed = true;
    } else if (key == "controllers") {
      std::vector<std::string> names;
      if (v.is_string()) {
        names = split_commas(v.get<std::string>());
      } else if (v.is_array()) {
        for (const nlohmann::json& n : v) names.push_back(detail::json_string(where, n));
      } else {
        throw UsageError(where + ": controllers: must be an array of names or \"a,b\"");
      }
      c.controllers = parse_controllers(where + ": controllers", names);
    } else if (key == "scenario") {
      if (!v.is_object()) throw UsageError(where + ": scenario: must be an object");
      Scenario& sc = c.scenario.scenario;
      for (auto s = v.begin(); s != v.end(); ++s) {
        const std::string k = s.key();
        const std::string w = where + ": scenario." + k;
        if (k == "trajectory") {
          if (detail::json_string(w, s.value()) != "ascending-circle")
            throw UsageError(w + ": only \"ascending-circle\" is supported");
        } else if (k == "degrees") {
          sc.degrees = detail::json_real(w, s.value());
        } else if (k == "duration") {
          sc.duration = detail::json_real(w, s.value());
        } else if (k == "radius") {
          sc.radius = detail::json_real(w, s.value());
        } else if (k == "climb_rate") {
          sc.climb_rate = detail::json_real(w, s.value());
        } else if (k == "yaw_rate") {
          sc.yaw_rate = detail::json_real(w, s.value());
        } else if (k == "dt") {
          sc.dt = detail::json_real(w, s.value());
        } else if (k == "substeps") {
          sc.substeps = static_cast<int>(detail::json_uint(w, s.value(), 1, 100000));
        } else if (k == "model") {
          c.scenario.model = parse_model(w, detail::json_string(w, s.value()));
        } else if (k == "torque_mapping") {
          const std::string m = detail::json_string(w, s.value());
          if (m == "paper") {
            c.scenario.torque_mapping = quadctl::TorqueMapping::kPaperModel;
          } else if (m == "rigid-body") {
            c.scenario.torque_mapping = quadctl::TorqueMapping::kRigidBody;
          } else {
            throw UsageError(w + ": '" + m + "' is not paper or rigid-body");
          }
          set.torque_mapping = true;
        } else if (k == "derivatives") {
          const std::string d = detail::json_string(w, s.value());
          using quadctl::ReferenceDerivatives;
          if (d == "analytic") {
            c.scenario.derivatives = ReferenceDerivatives::kAnalytic;
          } else if (d == "flatness") {
            c.scenario.derivatives = ReferenceDerivatives::kFlatness;
          } else if (d == "command-filter") {
            c.scenario.derivatives = ReferenceDerivatives::kCommandFilter;
          } else if (d == "none") {
            c.scenario.derivatives = ReferenceDerivatives::kNone;
          } else {
            throw UsageError(w + ": '" + d + "' is not analytic, flatness, command-filter or none");
          }
        } else {
          throw UsageError(where + ": unknown key 'scenario." + k + "'");
        }
      }
    } else if (key == "distributions") {
      if (!v.is_object()) throw UsageError(where + ": distributions: must be an object");
      for (auto d = v.begin(); d != v.end(); ++d) {
        std::size_t i = 0;
        while (i < kParameterCount && d.key() != parameters()[i].key) ++i;
        if (i == kParameterCount) {
          throw UsageError(where + ": unknown key 'distributions." + d.key() + "'");
        }
        const std::string w = where + ": distributions." + d.key();
        c.distributions[i] = check(w, parameters()[i], distribution_from_json(w, d.value()));
      }
    } else {
      throw UsageError(where + ": unknown key '" + key + "'");
    }
  }
  return set;
}

// ---------------------------------------------------------------------------------------------
// Which runs: shards.
// ---------------------------------------------------------------------------------------------

/// The runs one invocation flies: shard K of N (run indices i with i mod N = K − 1, ascending;
/// 1/1 is the whole campaign), or one run alone (--only-run).
struct Selection {
  std::uint64_t shard = 1;   ///< K, 1-based
  std::uint64_t shards = 1;  ///< N
  bool single = false;       ///< only `only_run`
  std::uint64_t only_run = 0;

  bool contains(std::uint64_t run) const {
    return single ? run == only_run : run % shards == shard - 1;
  }
  /// How many runs of a campaign of `runs` runs this selects.
  std::uint64_t count(std::uint64_t runs) const {
    if (single) return only_run < runs ? 1 : 0;
    return runs > shard - 1 ? (runs - shard) / shards + 1 : 0;
  }
  /// The j-th run (0-based) of the selection.
  std::uint64_t run_at(std::uint64_t j) const { return single ? only_run : shard - 1 + j * shards; }
  bool whole() const { return !single && shards == 1; }

  nlohmann::ordered_json to_json() const {
    nlohmann::ordered_json j;
    if (single) {
      j["only_run"] = only_run;
    } else {
      j["shard"] = shard;
      j["of"] = shards;
    }
    return j;
  }
  std::string describe() const {
    return single ? "run " + std::to_string(only_run)
                  : "shard " + std::to_string(shard) + "/" + std::to_string(shards);
  }
};

/// The JSONL header line (as an object): format, campaign, selection.
inline nlohmann::ordered_json header_json(const Campaign& c, const Selection& s) {
  nlohmann::ordered_json j;
  j["type"] = "header";
  j["format"] = kJsonlFormat;
  j["campaign"] = to_json(c);
  j["selection"] = s.to_json();
  return j;
}

// ---------------------------------------------------------------------------------------------
// Flying one (run, controller).
// ---------------------------------------------------------------------------------------------

/// The FaultOptions of a sample (wind along its direction in the horizontal plane; the gust
/// and the start offsets are not FaultOptions: see fault_config() and fly()).
inline FaultOptions fault_options(const Sample& s) {
  using P = Parameter;
  FaultOptions f;
  f.mass_error = s(P::kMassError);
  f.inertia_error = s(P::kInertiaError);
  const double wind = s(P::kWind);
  const double dir = quadctl::deg_to_rad(s(P::kWindDirection));
  f.wind = {{wind * std::cos(dir), wind * std::sin(dir), 0.0}};
  f.noise = s(P::kNoise);
  f.rotor_lag = s(P::kRotorLag);
  f.latency = static_cast<int>(s(P::kLatency));
  f.seed = s.noise_seed;
  return f;
}

/// The fault injection of a sample: make_faults(fault_options(s)) plus the gust.
inline quadctl::FaultConfig<double> fault_config(const Sample& s) {
  using P = Parameter;
  quadctl::FaultConfig<double> c = make_faults(fault_options(s));
  const double gust = s(P::kGust);
  const double dir = quadctl::deg_to_rad(s(P::kGustDirection));
  c.disturbance.gust_peak_force =
      quadctl::Vector3<double>(gust * std::cos(dir), gust * std::sin(dir), 0.0);
  c.disturbance.gust_start = s(P::kGustStart);
  c.disturbance.gust_duration = s(P::kGustDuration);
  return c;
}

namespace detail {

inline void configure(quadctl::ControllerConfig<double>& config, const ScenarioSpec& spec,
                      const ControllerVariant& v) {
  config.derivatives = spec.derivatives;
  config.torque_mapping = spec.torque_mapping;
  config.control_period = spec.scenario.dt;
  if (v.edit_cascade != nullptr) v.edit_cascade(config);
}
inline void configure(quadctl::GeometricConfig<double>& config, const ScenarioSpec& spec,
                      const ControllerVariant& v) {
  config.control_period = spec.scenario.dt;
  if (v.edit_geometric != nullptr) v.edit_geometric(config);
}

template <class Controller, class Plant>
RunOutcome fly_with(const ScenarioSpec& spec, const ControllerVariant& v, const Sample& s) {
  using P = Parameter;
  const Scenario& sc = spec.scenario;
  const quadctl::QuadrotorParameters<double> nominal;
  using Config = std::decay_t<decltype(std::declval<Controller>().config())>;
  Config config;
  configure(config, spec, v);
  Controller controller(nominal, config);
  if (!controller.validation()) {
    throw std::logic_error(std::string(v.name) + ": invalid configuration: " +
                           controller.validation().field + " " + controller.validation().problem);
  }
  const Plant plant(plant_parameters(nominal, fault_options(s)));
  const auto circle = quadctl::AscendingCircle<double>::from_degrees(
      sc.degrees, sc.duration, sc.radius, sc.climb_rate, sc.yaw_rate);
  // The paper's start (at rest, level, at (0, 1, 0), yaw 0), offset by the sample.
  quadctl::EulerState<double> start;
  start.position = quadctl::Vector3<double>(s(P::kInitialPositionOffset, 0),
                                            1.0 + s(P::kInitialPositionOffset, 1),
                                            s(P::kInitialPositionOffset, 2));
  start.euler = quadctl::Vector3<double>(quadctl::deg_to_rad(s(P::kInitialAttitudeOffset, 0)),
                                         quadctl::deg_to_rad(s(P::kInitialAttitudeOffset, 1)),
                                         quadctl::deg_to_rad(s(P::kInitialAttitudeOffset, 2)));
  return quadctl_examples::detail::fly(plant, controller, circle, start, sc, fault_config(s));
}

}  // namespace detail

/// Flies `spec` with controller `v` on sample `s`. A status that only a bug can give (invalid
/// configuration or faults, a period mismatch) throws std::logic_error.
inline RunOutcome fly(const ScenarioSpec& spec, const ControllerVariant& v, const Sample& s) {
  using quadctl::PaperModel;
  using quadctl::RigidBodyModel;
  using St = quadctl::StateTransformationController<double>;
  using Saa = quadctl::SmallAnglePdController<double>;
  using Geo = quadctl::GeometricController<double>;
  using StSo3 = quadctl::StateTransformationSo3Controller<double>;
  const bool paper = spec.model == ModelKind::kPaper;
  RunOutcome r;
  switch (v.kind) {
    case ControllerKind::kStateTransformation:
      r = paper ? detail::fly_with<St, PaperModel<double>>(spec, v, s)
                : detail::fly_with<St, RigidBodyModel<double>>(spec, v, s);
      break;
    case ControllerKind::kSmallAnglePd:
      r = paper ? detail::fly_with<Saa, PaperModel<double>>(spec, v, s)
                : detail::fly_with<Saa, RigidBodyModel<double>>(spec, v, s);
      break;
    case ControllerKind::kStateTransformationSo3:
      r = paper ? detail::fly_with<StSo3, PaperModel<double>>(spec, v, s)
                : detail::fly_with<StSo3, RigidBodyModel<double>>(spec, v, s);
      break;
    case ControllerKind::kGeometric:
      r = paper ? detail::fly_with<Geo, PaperModel<double>>(spec, v, s)
                : detail::fly_with<Geo, RigidBodyModel<double>>(spec, v, s);
      break;
  }
  using quadctl::SimulationStatus;
  const SimulationStatus st = r.result.status;
  if (st != SimulationStatus::kCompleted && st != SimulationStatus::kLeftDomain &&
      st != SimulationStatus::kNonFiniteState) {
    throw std::logic_error(std::string(v.name) + ": " + quadctl::to_string(st));
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// Records.
// ---------------------------------------------------------------------------------------------

/// A record's "status": completed; left_domain (roll or pitch reached 90° or the state became
/// non-finite: the run stopped early); controller_error (it completed, but a step reported an
/// error flag and flew the safe fallback).
inline const char* record_status(const RunOutcome& r) {
  if (r.result.status != quadctl::SimulationStatus::kCompleted) return "left_domain";
  return r.error_periods > 0 ? "controller_error" : "completed";
}

/// The simulation's end, as a short code.
inline const char* simulation_status_code(quadctl::SimulationStatus s) {
  switch (s) {
    case quadctl::SimulationStatus::kCompleted:
      return "completed";
    case quadctl::SimulationStatus::kNonFiniteState:
      return "non_finite_state";
    case quadctl::SimulationStatus::kLeftDomain:
      return "left_domain";
    default:
      return "other";
  }
}

/// `v`, or null when it is not finite.
inline nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

/// The metrics of docs/scenarios-and-metrics.md S6 (null when not finite).
inline nlohmann::ordered_json metrics_json(const quadctl::TrackingSummary<double>& m) {
  nlohmann::ordered_json j;
  j["rms_error_m"] = number_or_null(m.rms_error_m);
  j["steady_rms_error_m"] = number_or_null(m.steady_rms_error_m);
  j["max_error_m"] = number_or_null(m.max_error_m);
  j["final_error_m"] = number_or_null(m.final_error_m);
  j["max_ref_tilt_deg"] = number_or_null(m.max_ref_tilt_deg);
  j["max_tilt_deg"] = number_or_null(m.max_tilt_deg);
  j["max_thrust_N"] = number_or_null(m.max_thrust_N);
  j["min_thrust_N"] = number_or_null(m.min_thrust_N);
  j["guarded_steps"] = static_cast<std::int64_t>(m.guarded_steps);
  j["error_steps"] = static_cast<std::int64_t>(m.error_steps);
  return j;
}

/// One JSONL record: one (run, controller).
inline nlohmann::ordered_json run_record(const Campaign& c, std::uint64_t run,
                                         const ControllerVariant& v, const Sample& s,
                                         const RunOutcome& r) {
  nlohmann::ordered_json j;
  j["type"] = "run";
  j["run"] = run;
  j["seed"] = c.seed;
  j["controller"] = v.name;
  j["status"] = record_status(r);
  j["simulation_status"] = simulation_status_code(r.result.status);
  j["diverged"] = diverged(r);
  j["periods"] = static_cast<std::int64_t>(r.result.periods_run);
  j["first_error_period"] = static_cast<std::int64_t>(r.first_error_period);
  j["metrics"] = metrics_json(r.summary);
  j["sample"] = to_json(s);
  return j;
}

/// The JSONL lines (no newline) of run `run`: one per controller of the campaign, in order.
inline std::vector<std::string> run_lines(const Campaign& c, std::uint64_t run) {
  const Sample s = draw_sample(c.distributions, c.seed, run);
  std::vector<std::string> lines;
  lines.reserve(c.controllers.size());
  for (const std::size_t i : c.controllers) {
    const ControllerVariant& v = controller_variants()[i];
    lines.push_back(run_record(c, run, v, s, fly(c.scenario, v, s)).dump());
  }
  return lines;
}

// ---------------------------------------------------------------------------------------------
// The threaded runner.
// ---------------------------------------------------------------------------------------------

/// Flies every run of `sel` on `threads` threads. `sink(run, lines)` receives each run's lines
/// on the calling thread in ascending run order; `progress(done, total)` is called on the
/// calling thread about every 0.25 s and once at the end. A worker's exception is rethrown
/// here after every thread has stopped.
template <class Sink, class Progress>
void run_campaign(const Campaign& c, const Selection& sel, unsigned threads, Sink&& sink,
                  Progress&& progress) {
  const std::uint64_t total = sel.count(c.runs);
  if (threads < 1) threads = 1;
  if (total < threads) threads = static_cast<unsigned>(total > 0 ? total : 1);
  // Workers stay at most `window` runs ahead of the writer, so memory stays bounded.
  const std::uint64_t window = 64ULL * threads;
  std::mutex mutex;
  std::condition_variable ready_cv;                         // a run finished, or a worker failed
  std::condition_variable window_cv;                        // the writer moved on
  std::map<std::uint64_t, std::vector<std::string>> ready;  // by position in the selection
  std::uint64_t next_claim = 0;
  std::uint64_t next_write = 0;
  bool stop = false;
  std::exception_ptr failure;

  const auto worker = [&]() {
    while (true) {
      std::uint64_t j = 0;
      {
        std::unique_lock<std::mutex> lock(mutex);
        window_cv.wait(
            lock, [&] { return stop || next_claim >= total || next_claim < next_write + window; });
        if (stop || next_claim >= total) return;
        j = next_claim++;
      }
      try {
        std::vector<std::string> lines = run_lines(c, sel.run_at(j));
        std::lock_guard<std::mutex> lock(mutex);
        ready.emplace(j, std::move(lines));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
        window_cv.notify_all();
      }
      ready_cv.notify_one();
    }
  };

  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  const auto finish = [&]() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    window_cv.notify_all();
    for (std::thread& t : pool) t.join();
  };
  try {
    auto last_progress = std::chrono::steady_clock::now();
    while (next_write < total) {
      std::vector<std::string> lines;
      {
        std::unique_lock<std::mutex> lock(mutex);
        ready_cv.wait_for(lock, std::chrono::milliseconds(250),
                          [&] { return stop || ready.count(next_write) != 0; });
        if (failure) break;
        const auto it = ready.find(next_write);
        if (it == ready.end()) {
          lock.unlock();
          progress(next_write, total);
          last_progress = std::chrono::steady_clock::now();
          continue;
        }
        lines = std::move(it->second);
        ready.erase(it);
      }
      sink(sel.run_at(next_write), lines);
      {
        std::lock_guard<std::mutex> lock(mutex);
        ++next_write;
      }
      window_cv.notify_all();
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress >= std::chrono::milliseconds(250)) {
        progress(next_write, total);
        last_progress = now;
      }
    }
  } catch (...) {
    finish();
    throw;
  }
  finish();
  if (failure) std::rethrow_exception(failure);
  progress(next_write, total);
}

}  // namespace monte_carlo
}  // namespace quadctl_examples
