/// @file
/// Monte Carlo campaigns (docs/monte-carlo.md): the distributions a campaign samples its faults
/// from, and the sampler, which is a function of (campaign seed, run index) alone.
///
/// Determinism (docs/monte-carlo.md §4): run i of a campaign with seed S has the key
/// K = hash2(S, i); parameter p (stream id p + 1, `Parameter` below) draws from its own
/// generator seeded with hash2(K, p + 1) and the sensor noise of the run is seeded with
/// hash2(K, 0), where hash2(a, b) = splitmix64(splitmix64(a) ^ b) (one step of
/// quadctl::splitmix64_next each). A run therefore depends on nothing but S, i and the
/// campaign's definition: not on the thread that flies it, the shard it is in, or which other
/// runs were flown; and a parameter's draws do not change when another parameter's
/// distribution does.
#pragma once

#include <quadctl/simulation/faults.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace quadctl_examples {
namespace monte_carlo {

/// A bad command line, configuration file or input file; the message names the flag, the key
/// or the file and line (one line, no newline). Exit status 2.
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

// ---------------------------------------------------------------------------------------------
// Hashing: the seeds of a run.
// ---------------------------------------------------------------------------------------------

/// splitmix64(splitmix64(a) ^ b): mixes two 64-bit words into one.
inline std::uint64_t hash2(std::uint64_t a, std::uint64_t b) noexcept {
  std::uint64_t state = a;
  const std::uint64_t h = quadctl::splitmix64_next(state);
  state = h ^ b;
  return quadctl::splitmix64_next(state);
}

/// The key of run `run` of a campaign with seed `seed`.
inline std::uint64_t run_key(std::uint64_t seed, std::uint64_t run) noexcept {
  return hash2(seed, run);
}

/// The seed of stream `stream` of a run (0: the sensor noise; p + 1: parameter p).
inline std::uint64_t stream_seed(std::uint64_t key, std::uint64_t stream) noexcept {
  return hash2(key, stream);
}

// ---------------------------------------------------------------------------------------------
// The sampled parameters.
// ---------------------------------------------------------------------------------------------

/// What each run samples. The order is the stream id less one: never reorder, only append.
enum class Parameter : int {
  kMassError,
  kInertiaError,
  kWind,
  kWindDirection,
  kGust,
  kGustDirection,
  kGustStart,
  kGustDuration,
  kNoise,
  kRotorLag,
  kLatency,
  kInitialPositionOffset,
  kInitialAttitudeOffset,
};
inline constexpr std::size_t kParameterCount = 13;

/// One sampled parameter: its JSON key, flag, unit, allowed range, and default distribution.
struct ParameterInfo {
  const char* key;           ///< JSON key (config file, JSONL "sample")
  const char* flag;          ///< command-line flag
  const char* unit;          ///< unit of the values (for --help and the docs)
  double min;                ///< smallest allowed value
  double max;                ///< largest allowed value
  bool integer;              ///< the values are integers
  int axes;                  ///< 1, or 3 draws per run (x, y, z or roll, pitch, yaw)
  const char* default_text;  ///< default distribution
  const char* help;          ///< what it is
};

inline const std::array<ParameterInfo, kParameterCount>& parameters() {
  static const std::array<ParameterInfo, kParameterCount> table = {{
      {"mass_error", "--mass-error", "1", -0.9, 9.0, false, 1, "fixed:0",
       "relative mass error F: the plant's mass is (1 + F) x nominal"},
      {"inertia_error", "--inertia-error", "1", -0.9, 9.0, false, 1, "fixed:0",
       "relative inertia error F: the plant's Ixx, Iyy, Izz are (1 + F) x nominal"},
      {"wind", "--wind", "N", 0.0, 100.0, false, 1, "fixed:0",
       "magnitude of the constant horizontal wind force [N]"},
      {"wind_direction", "--wind-direction", "deg", -360.0, 360.0, false, 1, "uniform:0,360",
       "direction of the wind force, from +x towards +y [deg]"},
      {"gust", "--gust", "N", 0.0, 100.0, false, 1, "fixed:0",
       "peak of the horizontal '1 - cos' gust force [N]"},
      {"gust_direction", "--gust-direction", "deg", -360.0, 360.0, false, 1, "uniform:0,360",
       "direction of the gust, from +x towards +y [deg]"},
      {"gust_start", "--gust-start", "s", 0.0, 1e6, false, 1, "fixed:10", "gust start t0 [s]"},
      {"gust_duration", "--gust-duration", "s", 1e-3, 1e6, false, 1, "fixed:2",
       "gust duration T [s]"},
      {"noise", "--noise", "1", 0.0, 100.0, false, 1, "fixed:0",
       "sensor noise scale S: sigma = S x (1 cm, 2 cm/s, 0.5 deg, 0.05 rad/s)"},
      {"rotor_lag", "--rotor-lag", "s", 0.0, 1.0, false, 1, "fixed:0",
       "first-order rotor time constant, up and down [s]"},
      {"latency", "--latency", "periods", 0.0, 32.0, true, 1, "fixed:0",
       "transport delay controller -> rotors [control periods, integer]"},
      {"initial_position_offset", "--initial-position-offset", "m", -10.0, 10.0, false, 3,
       "fixed:0", "start position offset from (0, 1, 0), each of x, y, z drawn alone [m]"},
      {"initial_attitude_offset", "--initial-attitude-offset", "deg", -89.0, 89.0, false, 3,
       "fixed:0", "start roll, pitch and yaw, each drawn alone (at rest) [deg]"},
  }};
  return table;
}

inline const ParameterInfo& info(Parameter p) { return parameters()[static_cast<std::size_t>(p)]; }

// ---------------------------------------------------------------------------------------------
// Distributions.
// ---------------------------------------------------------------------------------------------

/// fixed(v), uniform(min, max), or normal(mean, sigma) truncated to [min, max].
///
/// Text form (flags and config files): `V` or `fixed:V`; `uniform:A,B`; `normal:M,S` or
/// `normal:M,S,LO,HI`. JSON form: a number, that text, or an object {"kind": "fixed",
/// "value": V} / {"kind": "uniform", "min": A, "max": B} / {"kind": "normal", "mean": M,
/// "sigma": S[, "min": LO][, "max": HI]}. After check(), a normal's [min, max] is the
/// intersection of the truncation given and the parameter's range.
struct Distribution {
  enum class Kind { kFixed, kUniform, kNormal };
  Kind kind = Kind::kFixed;
  double value = 0.0;                                     ///< fixed
  double mean = 0.0;                                      ///< normal
  double sigma = 0.0;                                     ///< normal
  double min = -std::numeric_limits<double>::infinity();  ///< uniform; normal truncation
  double max = std::numeric_limits<double>::infinity();   ///< uniform; normal truncation
};

namespace detail {

inline std::string format_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

inline double parse_real(const std::string& where, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
    throw UsageError(where + ": '" + text + "' is not a finite number");
  }
  return v;
}

/// Comma-separated numbers.
inline std::array<double, 4> parse_list(const std::string& where, const std::string& text,
                                        std::size_t& count) {
  std::array<double, 4> v{{0.0, 0.0, 0.0, 0.0}};
  count = 0;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    if (count == v.size()) throw UsageError(where + ": too many numbers in '" + text + "'");
    v[count++] = parse_real(
        where, text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return v;
}

/// Standard normal CDF.
inline double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace detail

/// The text form of `d` (numbers with 10 significant digits), for messages.
inline std::string to_text(const Distribution& d) {
  using detail::format_number;
  switch (d.kind) {
    case Distribution::Kind::kFixed:
      return "fixed:" + format_number(d.value);
    case Distribution::Kind::kUniform:
      return "uniform:" + format_number(d.min) + "," + format_number(d.max);
    case Distribution::Kind::kNormal:
      break;
  }
  std::string s = "normal:" + format_number(d.mean) + "," + format_number(d.sigma);
  if (std::isfinite(d.min) || std::isfinite(d.max)) {
    s += "," + format_number(d.min) + "," + format_number(d.max);
  }
  return s;
}

/// Parses the text form; `where` (the flag or key) starts every message.
inline Distribution parse_distribution(const std::string& where, const std::string& text) {
  const std::size_t colon = text.find(':');
  const std::string kind = colon == std::string::npos ? std::string() : text.substr(0, colon);
  const std::string args = colon == std::string::npos ? text : text.substr(colon + 1);
  Distribution d;
  std::size_t n = 0;
  if (colon == std::string::npos || kind == "fixed") {
    d.kind = Distribution::Kind::kFixed;
    d.value = detail::parse_real(where, args);
    return d;
  }
  const std::string syntax = " (fixed:V, uniform:A,B, normal:M,S or normal:M,S,LO,HI)";
  if (kind == "uniform") {
    const std::array<double, 4> v = detail::parse_list(where, args, n);
    if (n != 2) throw UsageError(where + ": '" + text + "' is not uniform:A,B" + syntax);
    d.kind = Distribution::Kind::kUniform;
    d.min = v[0];
    d.max = v[1];
    return d;
  }
  if (kind == "normal") {
    const std::array<double, 4> v = detail::parse_list(where, args, n);
    if (n != 2 && n != 4) {
      throw UsageError(where + ": '" + text + "' is not normal:M,S or normal:M,S,LO,HI" + syntax);
    }
    d.kind = Distribution::Kind::kNormal;
    d.mean = v[0];
    d.sigma = v[1];
    if (n == 4) {
      d.min = v[2];
      d.max = v[3];
    }
    return d;
  }
  throw UsageError(where + ": '" + text + "' is not a distribution" + syntax);
}

/// Parses the JSON form (a number, the text form, or an object).
inline Distribution distribution_from_json(const std::string& where, const nlohmann::json& j) {
  if (j.is_number()) {
    Distribution d;
    d.value = j.get<double>();
    return d;
  }
  if (j.is_string()) return parse_distribution(where, j.get<std::string>());
  if (!j.is_object()) {
    throw UsageError(where + ": must be a number, a string such as \"uniform:A,B\" or an object");
  }
  const auto number = [&](const char* key, bool required, double fallback) {
    const auto it = j.find(key);
    if (it == j.end()) {
      if (required) throw UsageError(where + ": key '" + key + "' is missing");
      return fallback;
    }
    if (!it->is_number()) throw UsageError(where + "." + key + ": must be a number");
    return it->get<double>();
  };
  const auto kind_it = j.find("kind");
  if (kind_it == j.end() || !kind_it->is_string()) {
    throw UsageError(where + ": key 'kind' (\"fixed\", \"uniform\" or \"normal\") is missing");
  }
  const std::string kind = kind_it->get<std::string>();
  const char* const* allowed = nullptr;
  static const char* const kFixedKeys[] = {"kind", "value", nullptr};
  static const char* const kUniformKeys[] = {"kind", "min", "max", nullptr};
  static const char* const kNormalKeys[] = {"kind", "mean", "sigma", "min", "max", nullptr};
  Distribution d;
  const double inf = std::numeric_limits<double>::infinity();
  if (kind == "fixed") {
    allowed = kFixedKeys;
    d.value = number("value", true, 0.0);
  } else if (kind == "uniform") {
    allowed = kUniformKeys;
    d.kind = Distribution::Kind::kUniform;
    d.min = number("min", true, 0.0);
    d.max = number("max", true, 0.0);
  } else if (kind == "normal") {
    allowed = kNormalKeys;
    d.kind = Distribution::Kind::kNormal;
    d.mean = number("mean", true, 0.0);
    d.sigma = number("sigma", true, 0.0);
    d.min = number("min", false, -inf);
    d.max = number("max", false, inf);
  } else {
    throw UsageError(where + ".kind: '" + kind + "' is not fixed, uniform or normal");
  }
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* const* k = allowed; *k != nullptr; ++k) known = known || it.key() == *k;
    if (!known) throw UsageError(where + ": unknown key '" + it.key() + "' for kind " + kind);
  }
  return d;
}

/// The canonical JSON form (an object), as the JSONL header and the summary print it.
inline nlohmann::ordered_json to_json(const Distribution& d) {
  nlohmann::ordered_json j;
  switch (d.kind) {
    case Distribution::Kind::kFixed:
      j["kind"] = "fixed";
      j["value"] = d.value;
      return j;
    case Distribution::Kind::kUniform:
      j["kind"] = "uniform";
      j["min"] = d.min;
      j["max"] = d.max;
      return j;
    case Distribution::Kind::kNormal:
      break;
  }
  j["kind"] = "normal";
  j["mean"] = d.mean;
  j["sigma"] = d.sigma;
  j["min"] = d.min;
  j["max"] = d.max;
  return j;
}

/// Smallest probability a truncated normal may keep (rejection sampling stays cheap).
inline constexpr double kMinTruncatedMass = 1e-3;

/// Checks `d` against the range of `p` and returns it ready to sample: a normal's truncation
/// becomes its intersection with the parameter's range. `where` starts every message.
inline Distribution check(const std::string& where, const ParameterInfo& p, Distribution d) {
  const std::string range =
      "[" + detail::format_number(p.min) + ", " + detail::format_number(p.max) + "]";
  const auto in_range = [&](double v) { return v >= p.min && v <= p.max; };
  const auto integral = [](double v) { return std::floor(v) == v; };
  const std::string what = where + ": " + to_text(d);
  switch (d.kind) {
    case Distribution::Kind::kFixed:
      if (!in_range(d.value)) throw UsageError(what + ": the value must lie in " + range);
      if (p.integer && !integral(d.value)) throw UsageError(what + ": must be an integer");
      return d;
    case Distribution::Kind::kUniform:
      if (!(d.min <= d.max)) throw UsageError(what + ": needs A <= B");
      if (!in_range(d.min) || !in_range(d.max)) {
        throw UsageError(what + ": both bounds must lie in " + range);
      }
      if (p.integer && (!integral(d.min) || !integral(d.max))) {
        throw UsageError(what + ": the bounds must be integers (each integer A..B equally likely)");
      }
      return d;
    case Distribution::Kind::kNormal:
      break;
  }
  if (!(d.sigma >= 0.0)) throw UsageError(what + ": sigma must not be negative");
  if (!(d.min <= d.max)) throw UsageError(what + ": needs LO <= HI");
  d.min = std::fmax(d.min, p.min);
  d.max = std::fmin(d.max, p.max);
  if (p.integer) {
    d.min = std::ceil(d.min);
    d.max = std::floor(d.max);
  }
  if (!(d.min <= d.max)) {
    throw UsageError(what + ": the truncation leaves no value in " + range);
  }
  if (d.sigma == 0.0) {
    if (!(d.mean >= d.min && d.mean <= d.max)) {
      throw UsageError(what + ": with sigma 0 the mean must lie in [" +
                       detail::format_number(d.min) + ", " + detail::format_number(d.max) + "]");
    }
    return d;
  }
  // For integer parameters a draw x is kept when round(x) lies in [min, max].
  const double half = p.integer ? 0.5 : 0.0;
  const double mass = detail::normal_cdf((d.max + half - d.mean) / d.sigma) -
                      detail::normal_cdf((d.min - half - d.mean) / d.sigma);
  if (!(mass >= kMinTruncatedMass)) {
    throw UsageError(what + ": keeps a probability of " + detail::format_number(mass) +
                     " within [" + detail::format_number(d.min) + ", " +
                     detail::format_number(d.max) + "] (at least 0.001 needed)");
  }
  return d;
}

/// Every parameter's distribution (checked).
using Distributions = std::array<Distribution, kParameterCount>;

/// The defaults of parameters() (every fault off; directions uniform).
inline Distributions default_distributions() {
  Distributions d;
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    const ParameterInfo& p = parameters()[i];
    d[i] = check(p.flag, p, parse_distribution(p.flag, p.default_text));
  }
  return d;
}

// ---------------------------------------------------------------------------------------------
// The sampler.
// ---------------------------------------------------------------------------------------------

/// What one run samples: each parameter's values (axes beyond the parameter's count are 0) and
/// the seed of its sensor noise.
struct Sample {
  std::array<std::array<double, 3>, kParameterCount> values{};
  std::uint64_t noise_seed = 0;

  double operator()(Parameter p, int axis = 0) const {
    return values[static_cast<std::size_t>(p)][static_cast<std::size_t>(axis)];
  }
};

namespace detail {

/// Draws `p.axes` values of `d` from a stream seeded with `seed`. Uniform: a + (b − a) u with
/// u = (top 53 bits) 2^-53 ∈ [0, 1) of xoshiro256**; integer uniform: a + floor(u (b − a + 1)).
/// Normal: mean + sigma n with n from quadctl::GaussianGenerator, redrawn until inside
/// [min, max] (integer parameters: until round(x) is).
inline void draw(const Distribution& d, const ParameterInfo& p, std::uint64_t seed,
                 std::array<double, 3>& out) {
  out = {{0.0, 0.0, 0.0}};
  const std::size_t axes = static_cast<std::size_t>(p.axes);
  switch (d.kind) {
    case Distribution::Kind::kFixed:
      for (std::size_t a = 0; a < axes; ++a) out[a] = d.value;
      return;
    case Distribution::Kind::kUniform: {
      quadctl::Xoshiro256StarStar rng(seed);
      for (std::size_t a = 0; a < axes; ++a) {
        const double u = static_cast<double>(rng.next() >> 11) * 0x1p-53;
        if (p.integer) {
          const double k = std::floor(u * (d.max - d.min + 1.0));
          out[a] = std::fmin(d.min + k, d.max);
        } else {
          out[a] = d.min + (d.max - d.min) * u;
        }
      }
      return;
    }
    case Distribution::Kind::kNormal:
      break;
  }
  quadctl::GaussianGenerator<double> gauss(seed);
  for (std::size_t a = 0; a < axes; ++a) {
    if (d.sigma == 0.0) {
      out[a] = d.mean;
      continue;
    }
    // check() guarantees a kept probability of at least 1e-3; the cap only bounds a bug.
    double x = d.mean;
    for (int attempt = 0; attempt < 100000000; ++attempt) {
      x = d.mean + d.sigma * gauss.next();
      if (p.integer) x = std::floor(x + 0.5);
      if (x >= d.min && x <= d.max) break;
    }
    out[a] = std::fmin(std::fmax(x, d.min), d.max);
  }
}

}  // namespace detail

/// The sample of run `run` of a campaign with seed `seed` (docs/monte-carlo.md §4).
inline Sample draw_sample(const Distributions& d, std::uint64_t seed, std::uint64_t run) {
  const std::uint64_t key = run_key(seed, run);
  Sample s;
  s.noise_seed = stream_seed(key, 0);
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    detail::draw(d[i], parameters()[i], stream_seed(key, i + 1), s.values[i]);
  }
  return s;
}

/// The sample as a JSON object: each parameter's value (an array of 3 for the 3-axis ones; an
/// integer for latency) and "noise_seed".
inline nlohmann::ordered_json to_json(const Sample& s) {
  nlohmann::ordered_json j;
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    const ParameterInfo& p = parameters()[i];
    if (p.axes == 3) {
      j[p.key] = {s.values[i][0], s.values[i][1], s.values[i][2]};
    } else if (p.integer) {
      j[p.key] = static_cast<std::int64_t>(s.values[i][0]);
    } else {
      j[p.key] = s.values[i][0];
    }
  }
  j["noise_seed"] = s.noise_seed;
  return j;
}

}  // namespace monte_carlo
}  // namespace quadctl_examples
