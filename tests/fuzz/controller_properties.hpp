/// @file
/// Properties that every controller step and every rotor-map call must satisfy, and a decoder
/// that turns arbitrary bytes into parameters, configurations, states, references and
/// rotor-map requests drawn from the input classes below.
///
/// Shared by the libFuzzer target (tests/fuzz/fuzz_controller.cpp) and the deterministic and
/// long-run property tests (tests/unit/test_property_random_inputs.cpp): one implementation.
///
/// Classes (each decoded case records its classes; the tests assert that all are reached):
/// - parameters: physical (near the defaults), extreme-but-valid (log-uniform over the whole
///   floating range, built so that validate() has a chance and filtered by it, edges of every
///   range favoured), invalid (one field broken, or anything at all);
/// - configurations: physical, extreme guard limits (physical gains, log-uniform limits),
///   extreme-but-valid (everything log-uniform), invalid;
/// - states and references, per step: nominal circle tracking, wide random, special values
///   (NaN, ±Inf, ±0, subnormals, ±max, ±lowest) in any field, angle edges (roll/pitch at
///   ±π/2, yaw wrap, huge yaw), collective edges (z̈_d near −g: ũ1 near 0 or below the
///   floor), huge reference acceleration/jerk/snap, log-uniform magnitudes in every field,
///   raw bit patterns;
/// - known reproducers (a table, selected by the first byte 0xFF), optionally perturbed.
///
/// Properties (Property below; every check names the one it belongs to, and a Tally counts how
/// often each was checked and how often it failed):
///  1 every output field finite;  2 rotor speeds within [min, max] exactly;
///  3 input == rotor_speeds_to_input(rotor_speed);  4 reference tilt within the limit, the flag
///  truthful, the limited command at the limit in the unlimited command's direction, the
///  reference angles realising the command;  5 saturation flags truthful (no flag: nothing
///  moved);  6 saturated roll/pitch torque keeps its direction and is not zeroed;  7 the
///  attitude-first allocation (roll/pitch before thrust before yaw) and u1 <= 4 b Ω_max²;
///  8 error steps give the documented fallback;  9 no error flag for a physically sized input;
///  plus invalid configurations (flag, all-zero output) and the remaining status consistency.
///
/// Tolerances. Everything is compared in long double. The rotor map works with squared speeds
/// of magnitude up to Ω_max²: each squared speed is a sum of up to three terms of at most that
/// size (≤ 2 ulps), square-rooted and squared again (≤ 2 ulps), then up to four are combined
/// and multiplied by b, l b or d (≤ 4 ulps): about 10 ulps of 4 b Ω_max² (2 l b Ω_max²,
/// 4 d Ω_max²). kUlps = 64 ulps of that scale leaves a factor six of headroom and is still
/// 1.4e-14 (double) / 7.6e-6 (float) relative: far below anything a real saturation moves.
/// Subnormal intermediates carry an absolute error of a few denorm_min, added on top. Flags
/// are only judged where the quantity that decides them is clear of its threshold by such a
/// margin (inside it, either answer is a rounding decision).
#pragma once

#include <quadctl/quadctl.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

namespace quadctl_fuzz {

using W = long double;  ///< the checker's precision (x86: 64-bit mantissa, 15-bit exponent)

template <class S>
constexpr W wd(S v) noexcept {
  return static_cast<W>(v);
}
template <class S>
constexpr W eps_of() noexcept {
  return static_cast<W>(std::numeric_limits<S>::epsilon());
}
template <class S>
constexpr W dmin_of() noexcept {
  return static_cast<W>(std::numeric_limits<S>::denorm_min());
}
/// Rounding allowance in ulps of the quantity's scale (see the file comment).
constexpr W kUlps = 64;

/// Reads bytes in order; past the end every byte is 0 (deterministic, never fails). Or, built
/// from a seed, an endless deterministic stream of random bytes (splitmix64).
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) noexcept : data_(data), size_(size) {}
  explicit ByteReader(std::uint64_t seed) noexcept : state_(seed), stream_(true) {}
  std::uint8_t byte() noexcept {
    if (stream_) {
      if (left_ == 0) {
        word_ = next();
        left_ = 8;
      }
      const std::uint8_t b = static_cast<std::uint8_t>(word_ & 0xFFu);
      word_ >>= 8u;
      --left_;
      return b;
    }
    return pos_ < size_ ? data_[pos_++] : std::uint8_t{0};
  }
  std::uint16_t u16() noexcept {
    const unsigned hi = byte();
    const unsigned lo = byte();
    return static_cast<std::uint16_t>((hi << 8u) | lo);
  }
  std::uint32_t u32() noexcept {
    const std::uint32_t hi = u16();
    return (hi << 16u) | u16();
  }
  std::uint64_t u64() noexcept {
    const std::uint64_t hi = u32();
    return (hi << 32u) | u32();
  }
  /// Uniform in [0, 1] (32 bits).
  W unit() noexcept { return static_cast<W>(u32()) / static_cast<W>(0xFFFFFFFFu); }

  /// splitmix64 (also used to derive per-case seeds).
  static std::uint64_t mix(std::uint64_t z) noexcept {
    z = (z ^ (z >> 30u)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27u)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31u);
  }

 private:
  std::uint64_t next() noexcept { return mix(state_ += 0x9E3779B97F4A7C15ULL); }

  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t pos_ = 0;
  std::uint64_t state_ = 0;
  std::uint64_t word_ = 0;
  int left_ = 0;
  bool stream_ = false;
};

// ----------------------------------------------------------------------------------------
// Values.

/// v rounded to S, at least lo (nextafter upwards where rounding went below).
template <class S>
S to_scalar_at_least(W v) noexcept {
  const S big = std::numeric_limits<S>::max();
  S s = v >= wd(big) ? big : (v <= -wd(big) ? -big : static_cast<S>(v));
  if (wd(s) < v) s = std::nextafter(s, std::numeric_limits<S>::infinity());
  return s;
}
/// v rounded to S, at most v.
template <class S>
S to_scalar_at_most(W v) noexcept {
  const S big = std::numeric_limits<S>::max();
  S s = v >= wd(big) ? big : (v <= -wd(big) ? -big : static_cast<S>(v));
  if (wd(s) > v) s = std::nextafter(s, -std::numeric_limits<S>::infinity());
  return s;
}

/// Log-uniform in [lo, hi] (0 < lo <= hi, both finite), as S within [lo, hi].
template <class S>
S log_uniform(ByteReader& r, W lo, W hi) noexcept {
  if (!(lo < hi)) return to_scalar_at_least<S>(lo);
  const W llo = std::log2(lo);
  const W lhi = std::log2(hi);
  const W v = std::exp2(llo + r.unit() * (lhi - llo));
  const S s_lo = to_scalar_at_least<S>(lo);
  const S s_hi = to_scalar_at_most<S>(hi);
  const S s = static_cast<S>(std::min(std::max(v, wd(s_lo)), wd(s_hi)));
  return std::min(std::max(s, s_lo), s_hi);
}

/// Log-uniform in [lo, hi], one time in four the edges of the range or a few ulps inside.
template <class S>
S edge_log_uniform(ByteReader& r, W lo, W hi) noexcept {
  const std::uint8_t sel = r.byte();
  const S s_lo = to_scalar_at_least<S>(lo);
  const S s_hi = std::max(to_scalar_at_most<S>(hi), s_lo);
  const int ulps = 1 + (sel & 7);
  if (sel < 24u) return s_lo;
  if (sel < 48u) return s_hi;
  if (sel < 56u) {
    S v = s_lo;
    for (int i = 0; i < ulps; ++i) v = std::nextafter(v, s_hi);
    return v;
  }
  if (sel < 64u) {
    S v = s_hi;
    for (int i = 0; i < ulps; ++i) v = std::nextafter(v, s_lo);
    return v;
  }
  return log_uniform<S>(r, lo, hi);
}

/// Any bit pattern.
template <class S>
S raw_value(ByteReader& r) noexcept {
  static_assert(sizeof(S) == 4 || sizeof(S) == 8, "float or double");
  S v;
  if constexpr (sizeof(S) == 4) {
    const std::uint32_t bits = r.u32();
    std::memcpy(&v, &bits, sizeof v);
  } else {
    const std::uint64_t bits = r.u64();
    std::memcpy(&v, &bits, sizeof v);
  }
  return v;
}

/// A special value: NaN, ±Inf, subnormals, ±max (= ±lowest), ±0, smallest normals, powers of
/// ten over (and just beyond) the exponent range, tiny multiples of eps, the largest subnormal.
template <class S>
S special_value(ByteReader& r, std::uint8_t kind) noexcept {
  using L = std::numeric_limits<S>;
  const S sign = (r.byte() & 1u) != 0u ? S(-1) : S(1);
  const S frac = static_cast<S>(r.u16()) / S(65535);  // [0, 1]
  switch (kind % 12u) {
    case 0:
      return L::quiet_NaN();
    case 1:
      return sign * L::infinity();
    case 2:  // at most 65536 denorm_min: still subnormal in float and double
      return sign * L::denorm_min() * (S(1) + frac * S(65535));
    case 3:
      return sign * L::max();  // max and lowest
    case 4:
      return sign * S(0);
    case 5:
      return sign * L::min() * (S(1) + frac);
    case 6: {  // 10^e, e spanning the whole range and a little beyond (overflow to Inf)
      const S e = (frac * S(2) - S(1)) * static_cast<S>(L::max_exponent10 + 8);
      return sign * std::pow(S(10), e);
    }
    case 7:
      return sign * L::epsilon() * (S(1) + frac * S(16));
    case 8:
      return sign * L::denorm_min();
    case 9:
      return sign * L::max() * (S(0.5) + S(0.5) * frac);
    case 10:
      return sign * std::nextafter(L::min(), S(0));  // largest subnormal
    default:
      return frac < S(0.5) ? -L::quiet_NaN() : L::signaling_NaN();
  }
}

/// Uniform in [-scale, scale].
template <class S>
S bounded_value(ByteReader& r, S scale) noexcept {
  return scale * (static_cast<S>(r.u16()) / S(32767.5) - S(1));
}

/// Mostly uniform in [-scale, scale]; unless `bounded`, one time in five a special value.
template <class S>
S any_value(ByteReader& r, S scale, bool bounded) noexcept {
  const std::uint8_t sel = r.byte();
  if (bounded || sel < 204u) return bounded_value(r, scale);
  return special_value<S>(r, sel);
}

/// sign · log-uniform over every positive finite value (subnormals included); 1 in 16 ±0.
template <class S>
S log_uniform_any(ByteReader& r) noexcept {
  const std::uint8_t sel = r.byte();
  const S sign = (sel & 1u) != 0u ? S(-1) : S(1);
  if ((sel >> 1u) % 16u == 0u) return sign * S(0);
  return sign * log_uniform<S>(r, dmin_of<S>(), wd(std::numeric_limits<S>::max()));
}

/// A positive parameter near `nominal` (factor in [lo_factor, hi_factor]); unless `bounded`,
/// one time in eight a special value (zero, negative, NaN, Inf, subnormal, huge, ...).
template <class S>
S positive_value(ByteReader& r, S nominal, S lo_factor, S hi_factor, bool bounded) noexcept {
  const std::uint8_t sel = r.byte();
  if (bounded || sel < 224u) {
    const S frac = static_cast<S>(r.u16()) / S(65535);
    return nominal * (lo_factor + (hi_factor - lo_factor) * frac);
  }
  return special_value<S>(r, sel);
}

// ----------------------------------------------------------------------------------------
// Field access (for "a special value in any field").

constexpr int kStateFields = 12;
constexpr int kReferenceFields = 18;

template <class S>
S& state_field(quadctl::EulerState<S>& x, int i) noexcept {
  quadctl::Vector3<S>* v[] = {&x.position, &x.velocity, &x.euler, &x.euler_rate};
  return (*v[(i / 3) % 4])(i % 3);
}

template <class S>
S& reference_field(quadctl::TrajectorySample<S>& s, int i) noexcept {
  if (i >= 15) {
    S* f[] = {&s.yaw, &s.yaw_rate, &s.yaw_acceleration};
    return *f[(i - 15) % 3];
  }
  quadctl::Vector3<S>* v[] = {&s.position, &s.velocity, &s.acceleration, &s.jerk, &s.snap};
  return (*v[(i / 3) % 5])(i % 3);
}

// ----------------------------------------------------------------------------------------
// Classes and the decoded case.

enum class ParamClass : std::uint8_t { kPhysical, kExtremeValid, kInvalid, kCount };
enum class ConfigClass : std::uint8_t {
  kPhysical,
  kExtremeLimits,
  kExtremeValid,
  kInvalid,
  kCount
};
enum class InputClass : std::uint8_t {
  kNominalCircle,
  kWide,
  kSpecialValues,
  kAngleEdges,
  kCollectiveEdges,
  kHugeDerivatives,
  kLogUniform,
  kRawBits,
  kKnown,
  kCount
};
enum class RequestClass : std::uint8_t {
  kPhysical,
  kAllocationProbe,
  kHuge,
  kSpecial,
  kOverflowingTorques,
  kCount
};

constexpr const char* to_string(ParamClass c) noexcept {
  constexpr const char* names[] = {"physical", "extreme-valid", "invalid", "?"};
  return names[static_cast<int>(c) < 3 ? static_cast<int>(c) : 3];
}
constexpr const char* to_string(ConfigClass c) noexcept {
  constexpr const char* names[] = {"physical", "extreme-limits", "extreme-valid", "invalid", "?"};
  return names[static_cast<int>(c) < 4 ? static_cast<int>(c) : 4];
}
constexpr const char* to_string(InputClass c) noexcept {
  constexpr const char* names[] = {
      "nominal-circle",   "wide",        "special-values", "angle-edges", "collective-edges",
      "huge-derivatives", "log-uniform", "raw-bits",       "known",       "?"};
  return names[static_cast<int>(c) < 9 ? static_cast<int>(c) : 9];
}
constexpr const char* to_string(RequestClass c) noexcept {
  constexpr const char* names[] = {"physical", "allocation-probe",    "huge",
                                   "special",  "overflowing-torques", "?"};
  return names[static_cast<int>(c) < 5 ? static_cast<int>(c) : 5];
}

constexpr int kMaxSteps = 4;

/// One decoded case: a parameter set, a configuration, up to kMaxSteps consecutive
/// (state, reference) pairs, and one rotor-map request plus a speed set for the round trip.
template <class S>
struct Case {
  ParamClass param_class = ParamClass::kPhysical;
  ConfigClass config_class = ConfigClass::kPhysical;
  int known = -1;                 ///< index into the known-reproducer table, or -1
  bool extreme_rejected = false;  ///< extreme-valid draws all rejected: defaults used instead
  bool config_rejected = false;   ///< extreme config draws all rejected: physical ones used
  quadctl::QuadrotorParameters<S> params;
  quadctl::ControllerConfig<S> config;
  int steps = 1;
  InputClass input_class[kMaxSteps] = {};
  quadctl::EulerState<S> x[kMaxSteps];
  quadctl::TrajectorySample<S> ref[kMaxSteps];
  RequestClass request_class = RequestClass::kPhysical;
  quadctl::Vector4<S> request = quadctl::Vector4<S>::Zero();
  /// Fractions in [0, 1] of [min_rotor_speed, max_rotor_speed] for the round trip.
  quadctl::Vector4<S> speed_fraction = quadctl::Vector4<S>::Zero();
};

// ----------------------------------------------------------------------------------------
// Validation oracle.

namespace detail {
// The library's validation of a configuration against its vehicle (validate_for), where it has
// one (found by argument-dependent lookup), else validate(config) alone.
template <class P, class C>
auto validate_config_for(const P& p, const C& c, int) noexcept -> decltype(validate_for(p, c)) {
  return validate_for(p, c);
}
template <class P, class C>
quadctl::Validation validate_config_for(const P& /*p*/, const C& c, long) noexcept {
  return quadctl::validate(c);
}
}  // namespace detail

/// The oracle for kInvalidConfiguration: validate(parameters), then the configuration (against
/// the parameters, where the library checks that).
template <class S>
bool configuration_valid(const quadctl::QuadrotorParameters<S>& p,
                         const quadctl::ControllerConfig<S>& c) noexcept {
  return quadctl::validate(p).ok && detail::validate_config_for(p, c, 0).ok;
}

/// The configuration alone passes, and together with p when p is valid (the filter of the
/// extreme-but-valid configuration classes).
template <class S>
bool config_acceptable(const quadctl::QuadrotorParameters<S>& p,
                       const quadctl::ControllerConfig<S>& c) noexcept {
  return quadctl::validate(p).ok ? detail::validate_config_for(p, c, 0).ok
                                 : quadctl::validate(c).ok;
}

// ----------------------------------------------------------------------------------------
// Parameters.

/// Physical parameters near the defaults (always valid); `bounded == false`: anything, one
/// field in eight a special value.
template <class S>
quadctl::QuadrotorParameters<S> decode_parameters(ByteReader& r, bool bounded) noexcept {
  quadctl::QuadrotorParameters<S> p;
  const S lo = S(0.8);
  const S hi = S(1.25);
  p.mass = positive_value(r, p.mass, lo, hi, bounded);
  p.gravity = positive_value(r, p.gravity, S(0.9), S(1.1), bounded);
  p.inertia_xx = positive_value(r, p.inertia_xx, S(0.5), S(2), bounded);
  p.inertia_yy = positive_value(r, p.inertia_yy, S(0.5), S(2), bounded);
  p.inertia_zz = positive_value(r, p.inertia_zz, S(0.5), S(2), bounded);
  p.rotor_inertia = positive_value(r, p.rotor_inertia, S(0), S(2), bounded);
  p.arm_length = positive_value(r, p.arm_length, S(0.5), S(2), bounded);
  p.thrust_factor = positive_value(r, p.thrust_factor, lo, hi, bounded);
  p.drag_factor = positive_value(r, p.drag_factor, S(0.5), S(2), bounded);
  p.min_rotor_speed = positive_value(r, p.min_rotor_speed, S(0), S(1.5), bounded);
  p.max_rotor_speed = positive_value(r, p.max_rotor_speed, S(0.9), S(2), bounded);
  return p;
}

/// Extreme but valid parameters: every field log-uniform over its whole admissible range,
/// built in the order that makes validate() likely to pass (b, l b and d normal; Ω_max with a
/// finite rotor-map range and normal thrust and torque ranges; the weight strictly between idle
/// and full thrust; m, g and the inertias with finite reciprocals and ratios), then filtered by
/// validate(). Returns false after eight rejected attempts (p is then the defaults).
template <class S>
bool decode_extreme_parameters(ByteReader& r, quadctl::QuadrotorParameters<S>& p) noexcept {
  using L = std::numeric_limits<S>;
  const W tiny = dmin_of<S>();
  const W normal = wd(L::min());
  const W big = wd(L::max());
  const W guard = W(1) + W(8) * eps_of<S>();
  const W divisor_lo = std::max(tiny, W(1) / big) * guard;  // 1/x finite
  for (int attempt = 0; attempt < 8; ++attempt) {
    p.thrust_factor = edge_log_uniform<S>(r, normal, big / W(4));
    const W b = wd(p.thrust_factor);
    p.arm_length =
        edge_log_uniform<S>(r, std::max(tiny, normal / b * guard), std::min(big, big / (W(2) * b)));
    p.drag_factor = edge_log_uniform<S>(r, normal, big / W(4));
    const W lb = wd(S(p.arm_length * p.thrust_factor));
    const W factor = std::max({W(4) * b, W(2) * lb, W(4) * wd(p.drag_factor)});
    const W hi_max = std::min(big / W(4), big / factor) / guard;
    // Ω_max² and Ω_min² normal, 4 Ω_max² and the rotor-map range finite, 4 b Ω_max² and
    // l b (Ω_max² − Ω_min²) normal; one attempt in eight without these (anywhere in
    // [denorm_min, √max]: mostly rejected, which is validate()'s business).
    const bool anywhere = (r.byte() & 7u) == 0u;
    const W speed_floor = std::sqrt(normal) * guard;
    const W omax_lo = anywhere ? tiny
                               : std::max({speed_floor, std::sqrt(normal / (W(4) * b)),
                                           std::sqrt(W(2e3) * normal / lb)}) *
                                     guard;
    const W omax_hi = anywhere ? std::sqrt(big) : std::sqrt(hi_max);
    if (!(omax_lo < omax_hi)) continue;
    p.max_rotor_speed = edge_log_uniform<S>(r, omax_lo, omax_hi);
    if ((r.byte() & 3u) == 0u) {
      p.min_rotor_speed = S(0);
    } else {  // the speed range spans at least 0.1 % of Ω_max² (Ω_min ≤ 0.9995 Ω_max)
      p.min_rotor_speed =
          edge_log_uniform<S>(r, anywhere ? tiny : speed_floor,
                              wd(p.max_rotor_speed) * (anywhere ? W(1) : W(0.999)) / guard);
    }
    const W t_min = wd(p.min_thrust());
    const W t_max = wd(p.max_thrust());
    const W w_lo = std::max(t_min * guard, tiny);
    const W w_hi = t_max / guard;
    if (!(w_lo < w_hi) || !std::isfinite(t_max)) continue;
    const W weight = wd(edge_log_uniform<S>(r, w_lo, w_hi));
    // m and g = weight / m both in [1/max, max].
    p.mass = edge_log_uniform<S>(r, std::max(divisor_lo, weight / big * guard),
                                 std::min(big, weight * big) / guard);
    p.gravity = to_scalar_at_least<S>(weight / wd(p.mass));
    // Inertias: a common magnitude anywhere, each within a factor 2^±40 of it (their ratios and
    // differences over each other stay finite).
    const W inertia = wd(edge_log_uniform<S>(r, divisor_lo * W(0x1p40), big / W(0x1p41)));
    p.inertia_xx = log_uniform<S>(r, inertia * W(0x1p-40), inertia * W(0x1p40));
    p.inertia_yy = log_uniform<S>(r, inertia * W(0x1p-40), inertia * W(0x1p40));
    p.inertia_zz = log_uniform<S>(r, inertia * W(0x1p-40), inertia * W(0x1p40));
    p.rotor_inertia = (r.byte() & 3u) == 0u ? S(0) : edge_log_uniform<S>(r, tiny, big);
    if (quadctl::validate(p).ok) return true;
  }
  p = quadctl::QuadrotorParameters<S>{};
  return false;
}

/// Invalid parameters: one field of a physical set broken (NaN, ±Inf, zero, negative,
/// subnormal factor, min >= max, rotors too weak or idle too strong, overflowing range), or one
/// time in four anything at all (which may happen to be valid; validate() is the oracle).
template <class S>
quadctl::QuadrotorParameters<S> decode_invalid_parameters(ByteReader& r) noexcept {
  using L = std::numeric_limits<S>;
  const std::uint8_t sel = r.byte();
  if ((sel & 3u) == 0u) return decode_parameters<S>(r, false);
  quadctl::QuadrotorParameters<S> p = decode_parameters<S>(r, true);
  S* fields[] = {&p.mass,        &p.gravity,         &p.inertia_xx,     &p.inertia_yy,
                 &p.inertia_zz,  &p.rotor_inertia,   &p.arm_length,     &p.thrust_factor,
                 &p.drag_factor, &p.min_rotor_speed, &p.max_rotor_speed};
  const std::uint8_t field = r.byte();
  const std::uint8_t kind = r.byte();
  const int which = field % 14;
  if (which < 11) {
    S& f = *fields[which];
    switch (kind % 7u) {
      case 0:
        f = L::quiet_NaN();
        break;
      case 1:
        f = L::infinity();
        break;
      case 2:
        f = -L::infinity();
        break;
      case 3:
        f = S(0);
        break;
      case 4:
        f = -f - S(1);
        break;
      case 5:
        f = L::denorm_min();  // subnormal factor (invalid for b, d, l b; fine elsewhere)
        break;
      default:
        f = L::max();  // huge: overflowing range for speeds and factors
        break;
    }
  } else if (which == 11) {
    p.min_rotor_speed = p.max_rotor_speed * ((kind & 1u) != 0u ? S(1) : S(2));
  } else if (which == 12) {  // max thrust <= weight
    p.mass = p.max_thrust() / p.gravity * ((kind & 1u) != 0u ? S(1) : S(1.5));
  } else {  // idle thrust >= weight (min below max)
    p.min_rotor_speed = p.max_rotor_speed * S(0.99);
  }
  return p;
}

// ----------------------------------------------------------------------------------------
// Configurations.

/// Physical gains and guards (always valid), or with `bounded == false` anything, including
/// enum values outside the enumeration.
template <class S>
quadctl::ControllerConfig<S> decode_config(ByteReader& r, bool bounded) noexcept {
  quadctl::ControllerConfig<S> c;
  quadctl::BacksteppingGains<S>& g = c.gains;
  S* gains[] = {&g.k1, &g.k2, &g.k3, &g.k4, &g.k7, &g.k8, &g.k9, &g.k10, &g.k11, &g.k12};
  for (S* k : gains) *k = positive_value(r, *k, S(0.25), S(4), bounded);
  c.pd.kp = positive_value(r, c.pd.kp, S(0.25), S(4), bounded);
  c.pd.kd = positive_value(r, c.pd.kd, S(0.25), S(4), bounded);
  // Bounded: max_reference_tilt in [0.1, 1.5] rad, below pi/2.
  c.limits.max_reference_tilt = positive_value(r, S(1), S(0.1), S(1.5), bounded);
  c.limits.min_collective_acceleration =
      positive_value(r, c.limits.min_collective_acceleration, S(0.1), S(5), bounded);
  c.limits.min_tilt_cosine = positive_value(r, S(1), S(0.05), S(0.95), bounded);
  const std::uint8_t d = r.byte();
  const std::uint8_t t = r.byte();
  if (bounded) {
    c.derivatives = static_cast<quadctl::ReferenceDerivatives>(d % 3u);
    c.torque_mapping = static_cast<quadctl::TorqueMapping>(t % 2u);
  } else {
    // One time in eight an out-of-range enumerator (3..7 or 2..7).
    c.derivatives =
        static_cast<quadctl::ReferenceDerivatives>(d % 8u < 7u ? d % 3u : 3u + d / 8u % 5u);
    c.torque_mapping = static_cast<quadctl::TorqueMapping>(t % 8u < 7u ? t % 2u : 2u + t / 8u % 6u);
  }
  c.filter_natural_frequency = positive_value(r, c.filter_natural_frequency, S(0.1), S(5), bounded);
  c.control_period = positive_value(r, c.control_period, S(0.1), S(10), bounded);
  return c;
}

/// Guard limits anywhere validate() accepts them, log-uniform, edges favoured:
/// max_reference_tilt in [1e-3, π/2), min_collective_acceleration from the smallest normal
/// number whose product with tan(max tilt) is normal up to max, min_tilt_cosine in (0, 1).
/// (validate_for() also bounds the floor by the vehicle's largest collective acceleration: a
/// draw beyond it is an invalid set, which the invalid-configuration oracle covers.)
template <class S>
void decode_extreme_limits(ByteReader& r, quadctl::ControllerLimits<S>& lim) noexcept {
  const W tiny = dmin_of<S>();
  const S below_half_pi = std::nextafter(quadctl::pi<S>() / S(2), S(0));
  lim.max_reference_tilt = edge_log_uniform<S>(r, W(1e-3), wd(below_half_pi));
  const W floor_min =
      W(std::numeric_limits<S>::min()) / std::tan(wd(lim.max_reference_tilt)) * W(2);
  lim.min_collective_acceleration =
      edge_log_uniform<S>(r, std::max(tiny, floor_min), wd(std::numeric_limits<S>::max()));
  lim.min_tilt_cosine = edge_log_uniform<S>(r, tiny, wd(std::nextafter(S(1), S(0))));
}

/// Every gain, guard and option anywhere validate() accepts it (log-uniform).
template <class S>
quadctl::ControllerConfig<S> decode_extreme_config(ByteReader& r) noexcept {
  const W tiny = dmin_of<S>();
  const W big = wd(std::numeric_limits<S>::max());
  quadctl::ControllerConfig<S> c;
  quadctl::BacksteppingGains<S>& g = c.gains;
  S* gains[] = {&g.k1, &g.k2, &g.k3, &g.k4, &g.k7, &g.k8, &g.k9, &g.k10, &g.k11, &g.k12};
  // In pairs (outer, inner) whose PD equivalent 1 + k_a k_b is finite.
  for (int i = 0; i < 10; i += 2) {
    *gains[i] = edge_log_uniform<S>(r, tiny, big);
    *gains[i + 1] = edge_log_uniform<S>(r, tiny, std::min(big, big / (W(2) * wd(*gains[i]))));
  }
  c.pd.kp = edge_log_uniform<S>(r, tiny, big);
  c.pd.kd = edge_log_uniform<S>(r, tiny, big);
  decode_extreme_limits(r, c.limits);
  c.derivatives = static_cast<quadctl::ReferenceDerivatives>(r.byte() % 3u);
  c.torque_mapping = static_cast<quadctl::TorqueMapping>(r.byte() % 2u);
  // ω_n² and ω_n² h finite.
  c.filter_natural_frequency = edge_log_uniform<S>(r, tiny, std::sqrt(big) / W(2));
  const W wn = wd(c.filter_natural_frequency);
  c.control_period = edge_log_uniform<S>(r, tiny, std::min(big, big / (W(2) * wn * wn)));
  return c;
}

/// Invalid configurations: one field of a physical one broken, or anything at all.
template <class S>
quadctl::ControllerConfig<S> decode_invalid_config(ByteReader& r) noexcept {
  using L = std::numeric_limits<S>;
  const std::uint8_t sel = r.byte();
  if ((sel & 3u) == 0u) return decode_config<S>(r, false);
  quadctl::ControllerConfig<S> c = decode_config<S>(r, true);
  quadctl::BacksteppingGains<S>& g = c.gains;
  S* fields[] = {&g.k1,
                 &g.k2,
                 &g.k3,
                 &g.k4,
                 &g.k7,
                 &g.k8,
                 &g.k9,
                 &g.k10,
                 &g.k11,
                 &g.k12,
                 &c.pd.kp,
                 &c.pd.kd,
                 &c.limits.max_reference_tilt,
                 &c.limits.min_collective_acceleration,
                 &c.limits.min_tilt_cosine,
                 &c.filter_natural_frequency,
                 &c.control_period};
  const int which = r.byte() % 19;
  const std::uint8_t kind = r.byte();
  if (which == 17) {
    c.derivatives = static_cast<quadctl::ReferenceDerivatives>(3u + kind % 253u);
  } else if (which == 18) {
    c.torque_mapping = static_cast<quadctl::TorqueMapping>(2u + kind % 254u);
  } else {
    S& f = *fields[which];
    switch (kind % 7u) {
      case 0:
        f = L::quiet_NaN();
        break;
      case 1:
        f = L::infinity();
        break;
      case 2:
        f = -L::infinity();
        break;
      case 3:
        f = (kind & 8u) != 0u ? -S(0) : S(0);
        break;
      case 4:
        f = -f;
        break;
      case 5:  // the upper edges: π/2 for the tilt, 1 for the cosine (valid elsewhere)
        f = which == 12 ? quadctl::pi<S>() / S(2) : S(1);
        break;
      default:
        f = which == 12 ? quadctl::pi<S>() : (which == 14 ? S(2) : -L::denorm_min());
        break;
    }
  }
  return c;
}

// ----------------------------------------------------------------------------------------
// States and references.

template <class S>
void decode_vector3(ByteReader& r, quadctl::Vector3<S>& v, S scale, bool bounded) noexcept {
  for (int i = 0; i < 3; ++i) v(i) = any_value(r, scale, bounded);
}

/// A state: bounded ones have |position| <= 10 m, |velocity| <= 5 m/s, |roll|, |pitch| up to
/// 1.8 rad (beyond Assumption 1), yaw up to 9 rad, rates up to 10 rad/s.
template <class S>
quadctl::EulerState<S> decode_state(ByteReader& r, bool bounded) noexcept {
  quadctl::EulerState<S> x;
  decode_vector3(r, x.position, S(10), bounded);
  decode_vector3(r, x.velocity, S(5), bounded);
  decode_vector3(r, x.euler, S(1.8), bounded);
  x.euler.z() *= S(5);
  decode_vector3(r, x.euler_rate, S(10), bounded);
  return x;
}

/// A reference; `agility` scales its derivatives (1: up to 10 m/s², 50 m/s³, 200 m/s⁴).
template <class S>
quadctl::TrajectorySample<S> decode_reference(ByteReader& r, bool bounded,
                                              S agility = S(1)) noexcept {
  quadctl::TrajectorySample<S> s;
  decode_vector3(r, s.position, S(10), bounded);
  decode_vector3(r, s.velocity, S(5) * agility, bounded);
  decode_vector3(r, s.acceleration, S(10) * agility, bounded);
  decode_vector3(r, s.jerk, S(50) * agility, bounded);
  decode_vector3(r, s.snap, S(200) * agility, bounded);
  s.yaw = any_value(r, S(10), bounded);
  s.yaw_rate = any_value(r, S(5) * agility, bounded);
  s.yaw_acceleration = any_value(r, S(20) * agility, bounded);
  return s;
}

/// Nominal flight: a point of an ascending circle (up to 3240° in 20 s, radius 0.2–2 m) and a
/// state close to it (0.3 m, 0.3 m/s, 0.1 rad, 0.3 rad/s).
template <class S>
void decode_nominal_circle(ByteReader& r, quadctl::EulerState<S>& x,
                           quadctl::TrajectorySample<S>& ref) noexcept {
  const S unit = static_cast<S>(r.u16()) / S(65535);
  quadctl::AscendingCircle<S> circle = quadctl::AscendingCircle<S>::from_degrees(
      S(3240) * unit, S(20), S(0.2) + S(1.8) * static_cast<S>(r.u16()) / S(65535),
      bounded_value(r, S(0.5)), bounded_value(r, S(1)));
  circle.initial_yaw = bounded_value(r, quadctl::pi<S>());
  for (int i = 0; i < 3; ++i) circle.center(i) = bounded_value(r, S(5));
  ref = circle.sample(S(20) * static_cast<S>(r.u16()) / S(65535));
  x.position = ref.position;
  x.velocity = ref.velocity;
  for (int i = 0; i < 3; ++i) {
    x.position(i) += bounded_value(r, S(0.3));
    x.velocity(i) += bounded_value(r, S(0.3));
    x.euler(i) = bounded_value(r, S(0.1));
    x.euler_rate(i) = bounded_value(r, S(0.3));
  }
  x.euler.z() += ref.yaw;
}

/// Wide random: positions to 1 km, velocities to 100 m/s, roll/pitch to 1.8 rad, yaw to 50 rad,
/// rates to 100 rad/s; reference derivatives to 100 m/s², 1e3 m/s³, 1e4 m/s⁴.
template <class S>
void decode_wide(ByteReader& r, quadctl::EulerState<S>& x,
                 quadctl::TrajectorySample<S>& ref) noexcept {
  decode_vector3(r, x.position, S(1e3), true);
  decode_vector3(r, x.velocity, S(1e2), true);
  decode_vector3(r, x.euler, S(1.8), true);
  x.euler.z() = bounded_value(r, S(50));
  decode_vector3(r, x.euler_rate, S(1e2), true);
  decode_vector3(r, ref.position, S(1e3), true);
  decode_vector3(r, ref.velocity, S(1e2), true);
  decode_vector3(r, ref.acceleration, S(1e2), true);
  decode_vector3(r, ref.jerk, S(1e3), true);
  decode_vector3(r, ref.snap, S(1e4), true);
  ref.yaw = bounded_value(r, S(50));
  ref.yaw_rate = bounded_value(r, S(50));
  ref.yaw_acceleration = bounded_value(r, S(1e3));
}

/// A roll/pitch angle at or near ±π/2 (Assumption 1's edge, both sides) or beyond.
template <class S>
S roll_pitch_edge(ByteReader& r) noexcept {
  const S h = quadctl::pi<S>() / S(2);
  const S sign = (r.byte() & 1u) != 0u ? S(-1) : S(1);
  const S table[] = {h,
                     std::nextafter(h, S(0)),
                     std::nextafter(h, S(4)),
                     std::nextafter(std::nextafter(h, S(0)), S(0)),
                     h - S(1e-3),
                     h - S(1e-6),
                     h + S(1e-6),
                     S(1.5),
                     S(1.8),
                     quadctl::pi<S>(),
                     S(0),
                     S(1.3)};
  return sign * table[r.byte() % 12u];
}

/// A yaw at a wrap point (±π, ±2π and their neighbours), at the trigonometric kernels' range
/// reduction limit (1e5), or huge (up to max).
template <class S>
S yaw_edge(ByteReader& r) noexcept {
  const S p = quadctl::pi<S>();
  const S sign = (r.byte() & 1u) != 0u ? S(-1) : S(1);
  const S table[] = {p,
                     std::nextafter(p, S(0)),
                     std::nextafter(p, S(4)),
                     S(2) * p,
                     std::nextafter(S(2) * p, S(7)),
                     S(1e5),
                     std::nextafter(S(1e5), S(2e5)),
                     S(1e6),
                     S(1e10),
                     S(1e20),
                     S(3e37),
                     std::numeric_limits<S>::max(),
                     S(1.158),
                     S(0)};
  const std::uint8_t sel = r.byte();
  if (sel % 16u >= 14u) return sign * log_uniform<S>(r, W(1e3), wd(std::numeric_limits<S>::max()));
  return sign * table[sel % 14u];
}

/// Hover-like base: at rest near the origin, or a nominal circle point.
template <class S>
void decode_base(ByteReader& r, quadctl::EulerState<S>& x,
                 quadctl::TrajectorySample<S>& ref) noexcept {
  if ((r.byte() & 1u) != 0u) {
    decode_nominal_circle(r, x, ref);
  } else {
    x = quadctl::EulerState<S>{};
    ref = quadctl::TrajectorySample<S>{};
    for (int i = 0; i < 3; ++i) {
      x.position(i) = bounded_value(r, S(0.5));
      x.euler_rate(i) = bounded_value(r, S(0.5));
    }
  }
}

template <class S>
void decode_angle_edges(ByteReader& r, quadctl::EulerState<S>& x,
                        quadctl::TrajectorySample<S>& ref) noexcept {
  decode_base(r, x, ref);
  const std::uint8_t sel = r.byte();
  if ((sel & 1u) != 0u) x.euler.x() = roll_pitch_edge<S>(r);
  if ((sel & 2u) != 0u) x.euler.y() = roll_pitch_edge<S>(r);
  if ((sel & 4u) != 0u) x.euler.z() = yaw_edge<S>(r);
  if ((sel & 8u) != 0u) ref.yaw = yaw_edge<S>(r);
  if ((sel & 16u) != 0u) ref.yaw = x.euler.z() + bounded_value(r, S(0.1));
  if ((sel & 32u) != 0u) {
    for (int i = 0; i < 3; ++i) x.euler_rate(i) = bounded_value(r, S(20));
  }
}

/// ũ1 = g + a_z near zero or below the floor: the altitude errors are zero (or tiny) and
/// z̈_d = −g + δ for δ at and around 0, ±the floor, subnormals, ±eps, down to −1e3.
template <class S>
void decode_collective_edges(ByteReader& r, const quadctl::QuadrotorParameters<S>& p,
                             const quadctl::ControllerConfig<S>& c, quadctl::EulerState<S>& x,
                             quadctl::TrajectorySample<S>& ref) noexcept {
  using L = std::numeric_limits<S>;
  decode_base(r, x, ref);
  const S g = std::isfinite(p.gravity) ? p.gravity : S(9.806);
  const S floor = std::isfinite(c.limits.min_collective_acceleration)
                      ? c.limits.min_collective_acceleration
                      : S(1);
  const S deltas[] = {S(0),
                      L::denorm_min(),
                      -L::denorm_min(),
                      L::min(),
                      -L::min(),
                      L::epsilon() * g,
                      -L::epsilon() * g,
                      floor,
                      floor * (S(1) + S(4) * L::epsilon()),
                      floor * (S(1) - S(4) * L::epsilon()),
                      floor * S(1.001),
                      floor * S(0.999),
                      -floor,
                      S(-1),
                      -g,
                      S(-1e3)};
  const std::uint8_t sel = r.byte();
  S delta = deltas[sel % 16u];
  if ((sel & 0x30u) == 0x30u) delta = bounded_value(r, S(2) * floor);
  ref.acceleration.z() = delta - g;
  const std::uint8_t errors = r.byte();
  if ((errors & 3u) == 0u) {  // small altitude errors instead of none
    x.position.z() = ref.position.z() + bounded_value(r, S(1e-3));
    x.velocity.z() = ref.velocity.z() + bounded_value(r, S(1e-3));
  } else {
    x.position.z() = ref.position.z();
    x.velocity.z() = ref.velocity.z();
  }
  if ((errors & 4u) != 0u) {  // and a horizontal command
    for (int i = 0; i < 2; ++i) ref.acceleration(i) = bounded_value(r, S(20));
  }
}

/// Huge reference acceleration, jerk and snap at rest: each component one time in three of
/// magnitude log-uniform in [1e3, 1e307] (double) or [1e3, 3e37] (float), one case in four up
/// to the largest finite value; one case in eight an exact vector of the known reproducers.
template <class S>
void decode_huge_derivatives(ByteReader& r, quadctl::EulerState<S>& x,
                             quadctl::TrajectorySample<S>& ref) noexcept {
  using L = std::numeric_limits<S>;
  x = quadctl::EulerState<S>{};
  ref = quadctl::TrajectorySample<S>{};
  const std::uint8_t sel = r.byte();
  const bool dbl = sizeof(S) == 8;
  if ((sel & 7u) == 0u) {
    const S big = L::max();
    switch ((sel >> 3u) % 4u) {
      case 0:
        ref.snap = dbl ? quadctl::Vector3<S>(S(1e307L), S(1e307L), S(0))
                       : quadctl::Vector3<S>(S(3e37L), S(3e37L), S(0));
        break;
      case 1:
        ref.acceleration = quadctl::Vector3<S>(big / S(1.2), big / S(1.2), S(0));
        break;
      case 2:
        ref.acceleration = quadctl::Vector3<S>(big / S(1.2), big / S(1.2) * S(0.95), big);
        x.euler.z() = S(1.158);
        ref.yaw = S(1.158);
        break;
      default:
        ref.jerk = quadctl::Vector3<S>(big / S(2), -big / S(2), big / S(4));
        break;
    }
    return;
  }
  const W top = (sel & 0x18u) == 0x18u ? wd(L::max()) : (dbl ? W(1e307L) : W(3e37L));
  quadctl::Vector3<S>* v[] = {&ref.acceleration, &ref.jerk, &ref.snap};
  for (quadctl::Vector3<S>* vec : v) {
    for (int i = 0; i < 3; ++i) {
      const std::uint8_t pick = r.byte();
      if (pick % 3u != 0u) continue;
      const S sign = (pick & 0x80u) != 0u ? S(-1) : S(1);
      (*vec)(i) = sign * log_uniform<S>(r, W(1e3), top);
    }
  }
  if ((sel & 0x20u) != 0u) {
    x.euler.z() = bounded_value(r, quadctl::pi<S>());
    ref.yaw = x.euler.z();
  }
}

template <class S>
void decode_log_uniform(ByteReader& r, quadctl::EulerState<S>& x,
                        quadctl::TrajectorySample<S>& ref) noexcept {
  for (int i = 0; i < kStateFields; ++i) state_field(x, i) = log_uniform_any<S>(r);
  for (int i = 0; i < kReferenceFields; ++i) reference_field(ref, i) = log_uniform_any<S>(r);
}

template <class S>
void decode_raw(ByteReader& r, quadctl::EulerState<S>& x,
                quadctl::TrajectorySample<S>& ref) noexcept {
  for (int i = 0; i < kStateFields; ++i) state_field(x, i) = raw_value<S>(r);
  for (int i = 0; i < kReferenceFields; ++i) reference_field(ref, i) = raw_value<S>(r);
}

/// Special values in 1–4 fields of a nominal or wide case (one time in four the old mix:
/// every field one time in five special).
template <class S>
void decode_special(ByteReader& r, quadctl::EulerState<S>& x,
                    quadctl::TrajectorySample<S>& ref) noexcept {
  const std::uint8_t sel = r.byte();
  if ((sel & 3u) == 0u) {
    x = decode_state<S>(r, false);
    ref = decode_reference<S>(r, false);
    return;
  }
  if ((sel & 4u) != 0u) {
    decode_nominal_circle(r, x, ref);
  } else {
    decode_wide(r, x, ref);
  }
  const int n = 1 + (sel >> 3u) % 4;
  for (int k = 0; k < n; ++k) {
    const int field = r.byte() % (kStateFields + kReferenceFields);
    const S v = special_value<S>(r, r.byte());
    if (field < kStateFields) {
      state_field(x, field) = v;
    } else {
      reference_field(ref, field - kStateFields) = v;
    }
  }
}

inline InputClass decode_input_class(std::uint8_t sel) noexcept {
  // Weights out of 40: nominal 9, wide 6, special 6, angle 5, collective 5, huge 4,
  // log-uniform 4, raw 1.
  const int v = sel % 40;
  if (v < 9) return InputClass::kNominalCircle;
  if (v < 15) return InputClass::kWide;
  if (v < 21) return InputClass::kSpecialValues;
  if (v < 26) return InputClass::kAngleEdges;
  if (v < 31) return InputClass::kCollectiveEdges;
  if (v < 35) return InputClass::kHugeDerivatives;
  if (v < 39) return InputClass::kLogUniform;
  return InputClass::kRawBits;
}

template <class S>
void decode_input(ByteReader& r, InputClass k, const Case<S>& c, quadctl::EulerState<S>& x,
                  quadctl::TrajectorySample<S>& ref) noexcept {
  switch (k) {
    case InputClass::kNominalCircle:
      decode_nominal_circle(r, x, ref);
      break;
    case InputClass::kWide:
      decode_wide(r, x, ref);
      break;
    case InputClass::kSpecialValues:
      decode_special(r, x, ref);
      break;
    case InputClass::kAngleEdges:
      decode_angle_edges(r, x, ref);
      break;
    case InputClass::kCollectiveEdges:
      decode_collective_edges(r, c.params, c.config, x, ref);
      break;
    case InputClass::kHugeDerivatives:
      decode_huge_derivatives(r, x, ref);
      break;
    case InputClass::kLogUniform:
      decode_log_uniform(r, x, ref);
      break;
    default:
      decode_raw(r, x, ref);
      break;
  }
}

/// A rotor-map request for parameters p: physical, probing the allocation's thresholds
/// (w around [Ω_min², Ω_max²], r, q around ±(Ω_max² − Ω_min²)/2, any yaw), huge, special, or
/// with two huge torques whose |u2| + |u3| overflows.
template <class S>
void decode_request(ByteReader& r, const quadctl::QuadrotorParameters<S>& p, Case<S>& c) noexcept {
  using L = std::numeric_limits<S>;
  const std::uint8_t sel = r.byte();
  const int k = sel % 10;
  quadctl::Vector4<S>& u = c.request;
  if (k < 3) {
    c.request_class = RequestClass::kPhysical;
    u(0) = any_value(r, S(60), true);
    for (int i = 1; i < 3; ++i) u(i) = any_value(r, S(3), true);
    u(3) = any_value(r, S(0.3), true);
  } else if (k < 7) {
    c.request_class = RequestClass::kAllocationProbe;
    const W lo = wd(p.min_rotor_speed) * wd(p.min_rotor_speed);
    const W hi = wd(p.max_rotor_speed) * wd(p.max_rotor_speed);
    const W span = hi - lo;
    const W b4 = W(4) * wd(p.thrust_factor);
    const W lb2 = W(2) * wd(p.arm_length) * wd(p.thrust_factor);
    const W d4 = W(4) * wd(p.drag_factor);
    // Edges exactly (w at lo or hi, |r| at the half span) one time in four each.
    const std::uint8_t e = r.byte();
    W w = lo + (r.unit() * W(1.4) - W(0.2)) * span;
    if ((e & 3u) == 0u) w = (e & 4u) != 0u ? hi : lo;
    W rr = (r.unit() * W(2) - W(1)) * W(0.7) * span;
    if ((e & 0x18u) == 0u) rr = ((e & 0x20u) != 0u ? W(-0.5) : W(0.5)) * span;
    const W qq = (r.unit() * W(2) - W(1)) * W(0.7) * span;
    const W yy = (r.unit() * W(2) - W(1)) * W(1.2) * span;
    const W big = wd(L::max());
    const W v[4] = {w * b4, rr * lb2, qq * lb2, yy * d4};
    for (int i = 0; i < 4; ++i) u(i) = static_cast<S>(std::max(-big, std::min(big, v[i])));
  } else if (k < 8) {
    c.request_class = RequestClass::kHuge;
    for (int i = 0; i < 4; ++i) u(i) = log_uniform_any<S>(r);
  } else if (k < 9) {
    c.request_class = RequestClass::kSpecial;
    for (int i = 0; i < 4; ++i) u(i) = any_value(r, S(30), false);
  } else {
    c.request_class = RequestClass::kOverflowingTorques;
    u(0) = p.mass * p.gravity * (S(0.5) + static_cast<S>(r.u16()) / S(65535));
    const S f1 = S(0.5) + S(0.5) * static_cast<S>(r.u16()) / S(65535);
    const S f2 = S(0.5) + S(0.5) * static_cast<S>(r.u16()) / S(65535);
    u(1) = ((r.byte() & 1u) != 0u ? -f1 : f1) * L::max();
    u(2) = ((r.byte() & 1u) != 0u ? -f2 : f2) * L::max();
    u(3) = any_value(r, S(0.3), true);
  }
  for (int i = 0; i < 4; ++i) {
    const std::uint8_t edge = r.byte();
    c.speed_fraction(i) =
        edge < 32u ? S(0) : (edge < 64u ? S(1) : static_cast<S>(r.u16()) / S(65535));
  }
}

// ----------------------------------------------------------------------------------------
// The known reproducers (deterministic; also selectable by the decoder: first byte 0xFF).

enum KnownCase : int {
  /// b = d = 3e-308 (float 1.2e-38), l = 1, rotor speeds 0 … 1.3e154 (float 1.8e19), hovering:
  /// validate() accepts it and Σ Ω² overflows in the forward map (u1 = +inf).
  kTinyFactorsHugeSpeedsHover,
  /// The same parameters on a nominal circle point.
  kTinyFactorsHugeSpeedsCircle,
  /// Ω_max² subnormal and rounded up (float Ω_max = 7.30004662e-21, double 9.94e-161), climbing:
  /// speeds beyond Ω_max.
  kSubnormalMaxSpeedSquared,
  /// Ω_min² subnormal (float Ω_min = 1e-20, double 1e-160), default otherwise, a roll error that
  /// saturates roll torque: speeds below Ω_min.
  kSubnormalMinSpeedSquared,
  /// limits.min_collective_acceleration subnormal (1e-310, float 1e-40) and z̈_d = −20 m/s² at
  /// rest: every step at the floor fell back.
  kSubnormalCollectiveFloor,
  /// Snap (1e307, 1e307, 0) (float (3e37, 3e37, 0)) at rest.
  kHugeSnapAtRest,
  /// Reference acceleration (1.5e308, 1.5e308, 0) (float (3e38, 3e38, 0)) at rest: |a_h|
  /// overflows and the tilt limit scaled the command to zero.
  kHugeHorizontalAcceleration,
  /// Reference acceleration (1.5e308, 1.425e308, 1.7e308) (float (3e38, 2.85e38, 3.4e38)),
  /// yaw 1.158, derivatives kNone: M(ψ) a overflows, θ_d = π/2 beyond the tilt limit.
  kHugeAccelerationYawNone,
  /// The same with the command filter.
  kHugeAccelerationYawFilter,
  /// The same with analytic derivatives.
  kHugeAccelerationYawAnalytic,
  /// Default parameters, request (m g, 0.9 max, −0.9 max, 0): |u2| + |u3| overflows and the
  /// roll/pitch torque was zeroed.
  kOverflowingTorqueRequest,
  /// Default parameters, request (2 × max thrust, 0.5 N m, 0, 0): the attitude-first contract
  /// keeps the roll torque and lowers the thrust.
  kFullThrustWithRollTorque,
  /// Found by this property test on the attitude-first headers. Default parameters,
  /// max_reference_tilt 0.8 rad, derivatives kNone, at rest with yaw 1.158, z̈_d = (1.5e308,
  /// 1.425e308, max) (float (3e38, 2.85e38, max)): ũ1 = max, and ũ1 tan(max tilt) overflows
  /// to +inf, so the limit never acts, although |a_h| / ũ1 = 1.15 (float 1.22) > tan 0.8 =
  /// 1.03: the thrust tilts 0.855 rad (float 0.883), θ_d alone exceeds 0.8.
  kHugeAccelerationSmallTiltLimit,
  /// g = 1e-300 (float 1e-30) with matching rotors, max_reference_tilt such that ũ1 tan(max tilt)
  /// and g max tilt are subnormal (2024.7 denorm_min), z̈_d = (1, 0, 0): the limited command is
  /// rounded up to 2025 denorm_min, and the reference tilt exceeds the limit by 1.5e-4
  /// (both controllers).
  kSubnormalTiltLimit,
  /// Physical parameters (mass 0.9), limits.min_collective_acceleration = max, analytic
  /// derivatives, a nominal circle point: the derivatives of the command overflow and every
  /// step falls back although the rotors could simply give their maximum thrust.
  kHugeCollectiveFloor,
  /// mass 1e-200 (float 1e-20), floor 1e-150 (float 1e-26), min_tilt_cosine 1e-200 (float
  /// 1e-30), roll 1.8 rad, z̈_d = −20: m ũ1 underflows to 0 before the division by the cosine,
  /// so u1 = 0 instead of the law's (capped) thrust.
  kTinyThrustUnderflow,
  /// The SAA's bound g · max tilt subnormal with a valid tilt (g = 1e-308, max tilt 1.0e-3;
  /// float g = 5e-39): the limited command has few digits and the SAA reference exceeds the
  /// limit by 2.5e-13 (float 1.4e-4), far more than rounding.
  kSubnormalSaaTiltLimit,
  /// The SAA's bound g · max tilt overflows: g = 1.7e308 (float 3.2e38, mass 1e-300 / 1e-30 and
  /// strong rotors), max tilt 1.2, derivatives kNone, z̈_d = (1.6e308, 1.6e308, 0) (float
  /// (3e38, 3e38, 0)): |a_h|/g = 1.33 > 1.2 but the limit never acts.
  kSaaTiltLimitOverflow,
  kKnownCaseCount
};

constexpr const char* known_case_name(int k) noexcept {
  constexpr const char* names[] = {"tiny-factors-huge-speeds-hover",
                                   "tiny-factors-huge-speeds-circle",
                                   "subnormal-max-speed-squared",
                                   "subnormal-min-speed-squared",
                                   "subnormal-collective-floor",
                                   "huge-snap-at-rest",
                                   "huge-horizontal-acceleration",
                                   "huge-acceleration-yaw-none",
                                   "huge-acceleration-yaw-filter",
                                   "huge-acceleration-yaw-analytic",
                                   "overflowing-torque-request",
                                   "full-thrust-with-roll-torque",
                                   "huge-acceleration-small-tilt-limit",
                                   "subnormal-tilt-limit",
                                   "huge-collective-floor",
                                   "tiny-thrust-underflow",
                                   "subnormal-saa-tilt-limit",
                                   "saa-tilt-limit-overflow",
                                   "?"};
  return names[k >= 0 && k < kKnownCaseCount ? k : kKnownCaseCount];
}

/// Fills c with known case k (one step, unless stated; the request is a hover request).
template <class S>
void known_case(int k, Case<S>& c) noexcept {
  using L = std::numeric_limits<S>;
  const bool dbl = sizeof(S) == 8;
  c = Case<S>{};
  c.known = k;
  c.param_class = ParamClass::kExtremeValid;
  c.config_class = ConfigClass::kPhysical;
  c.steps = 1;
  c.input_class[0] = InputClass::kKnown;
  quadctl::QuadrotorParameters<S>& p = c.params;
  quadctl::EulerState<S>& x = c.x[0];
  quadctl::TrajectorySample<S>& ref = c.ref[0];
  x.position.y() = S(1);
  ref.position.y() = S(1);
  switch (k) {
    case kTinyFactorsHugeSpeedsHover:
    case kTinyFactorsHugeSpeedsCircle:
      p.thrust_factor = dbl ? S(3e-308L) : S(1.2e-38L);
      p.drag_factor = p.thrust_factor;
      p.arm_length = S(1);
      p.min_rotor_speed = S(0);
      p.max_rotor_speed = dbl ? S(1.3e154L) : S(1.8e19L);
      if (k == kTinyFactorsHugeSpeedsCircle) {
        const quadctl::AscendingCircle<S> circle =
            quadctl::AscendingCircle<S>::from_degrees(S(2160), S(20), S(1), S(0.1), S(0));
        ref = circle.sample(S(3));
        x.position = ref.position + quadctl::Vector3<S>(S(0.1), S(-0.1), S(0.05));
        x.velocity = ref.velocity;
      }
      break;
    case kSubnormalMaxSpeedSquared:
      // fl(Ω_max²) rounds up for these (a subnormal has few digits): √fl(Ω_max²) > Ω_max.
      p.max_rotor_speed = dbl ? S(9.94e-161L) : S(7.30004662e-21L);
      p.min_rotor_speed = S(0);
      p.thrust_factor = dbl ? S(1e300L) : S(5e37L);
      p.drag_factor = p.thrust_factor * S(0.025);
      p.mass = dbl ? S(1e-21L) : S(5e-4L);
      ref.acceleration.z() = S(30);  // climb: thrust saturates at Ω_max
      c.request_class = RequestClass::kPhysical;
      c.request = quadctl::Vector4<S>(S(2) * p.max_thrust(), S(0), S(0), S(0));
      c.speed_fraction = quadctl::Vector4<S>(S(1), S(1), S(1), S(1));
      return;
    case kSubnormalMinSpeedSquared:
      p.min_rotor_speed = dbl ? S(1e-160L) : S(1e-20L);
      x.euler.x() = S(1);
      break;
    case kSubnormalCollectiveFloor:
      c.param_class = ParamClass::kPhysical;
      c.config_class = ConfigClass::kExtremeLimits;
      c.config.limits.min_collective_acceleration = dbl ? S(1e-310L) : S(1e-40L);
      ref.acceleration.z() = S(-20);
      break;
    case kHugeSnapAtRest:
      c.param_class = ParamClass::kPhysical;
      ref.snap = dbl ? quadctl::Vector3<S>(S(1e307L), S(1e307L), S(0))
                     : quadctl::Vector3<S>(S(3e37L), S(3e37L), S(0));
      break;
    case kHugeHorizontalAcceleration:
      c.param_class = ParamClass::kPhysical;
      ref.acceleration = dbl ? quadctl::Vector3<S>(S(1.5e308L), S(1.5e308L), S(0))
                             : quadctl::Vector3<S>(S(3e38L), S(3e38L), S(0));
      break;
    case kHugeAccelerationYawNone:
    case kHugeAccelerationYawFilter:
    case kHugeAccelerationYawAnalytic:
      c.param_class = ParamClass::kPhysical;
      ref.acceleration = dbl ? quadctl::Vector3<S>(S(1.5e308L), S(1.425e308L), S(1.7e308L))
                             : quadctl::Vector3<S>(S(3e38L), S(2.85e38L), S(3.4e38L));
      x.euler.z() = S(1.158);
      ref.yaw = S(1.158);
      c.config.derivatives =
          k == kHugeAccelerationYawNone
              ? quadctl::ReferenceDerivatives::kNone
              : (k == kHugeAccelerationYawFilter ? quadctl::ReferenceDerivatives::kCommandFilter
                                                 : quadctl::ReferenceDerivatives::kAnalytic);
      // Two steps: the filter's second update too.
      c.steps = 2;
      c.input_class[1] = InputClass::kKnown;
      c.x[1] = x;
      c.ref[1] = ref;
      break;
    case kOverflowingTorqueRequest:
      c.param_class = ParamClass::kPhysical;
      c.request_class = RequestClass::kOverflowingTorques;
      c.request =
          quadctl::Vector4<S>(p.mass * p.gravity, S(0.9) * L::max(), -S(0.9) * L::max(), S(0));
      c.speed_fraction = quadctl::Vector4<S>(S(1), S(0), S(0.5), S(1));
      return;
    case kHugeAccelerationSmallTiltLimit:
      c.param_class = ParamClass::kPhysical;
      c.config_class = ConfigClass::kPhysical;
      c.config.limits.max_reference_tilt = S(0.8);  // tan 0.8 = 1.03 > 1: ũ1 tan overflows
      c.config.derivatives = quadctl::ReferenceDerivatives::kNone;  // analytic: a legit fallback
      x.position.y() = S(0);
      ref.position.y() = S(0);
      x.euler.z() = S(1.158);
      ref.yaw = S(1.158);
      ref.acceleration = dbl ? quadctl::Vector3<S>(S(1.5e308L), S(1.425e308L), L::max())
                             : quadctl::Vector3<S>(S(3e38L), S(2.85e38L), L::max());
      break;
    case kSubnormalTiltLimit:
      c.config_class = ConfigClass::kExtremeLimits;
      p.gravity = dbl ? S(1e-300L) : S(1e-30L);
      p.thrust_factor = dbl ? S(1e-305L) : S(1e-36L);
      p.drag_factor = dbl ? S(1e-307L) : S(1e-37L);
      p.min_rotor_speed = S(0);
      p.max_rotor_speed = S(1000);
      c.config.limits.min_collective_acceleration = dbl ? S(1e-301L) : S(1e-31L);
      // g · max tilt = 2024.7 denorm_min: rounded up to 2025 denorm_min.
      c.config.limits.max_reference_tilt = static_cast<S>(W(2024.7) * dmin_of<S>() / wd(p.gravity));
      ref.acceleration.x() = S(1);
      break;
    case kHugeCollectiveFloor:
      c.param_class = ParamClass::kPhysical;
      c.config_class = ConfigClass::kExtremeLimits;
      c.config.limits.min_collective_acceleration = L::max();
      p.mass = S(0.9);  // m ũ1 finite
      {
        const quadctl::AscendingCircle<S> circle =
            quadctl::AscendingCircle<S>::from_degrees(S(2160), S(20), S(1), S(0.1), S(0));
        ref = circle.sample(S(3));
        x.position = ref.position + quadctl::Vector3<S>(S(0.1), S(-0.1), S(0.05));
        x.velocity = ref.velocity;
      }
      break;
    case kTinyThrustUnderflow:
      c.config_class = ConfigClass::kExtremeLimits;
      p.mass = dbl ? S(1e-200L) : S(1e-20L);
      p.thrust_factor = dbl ? S(1e-210L) : S(1e-26L);
      p.drag_factor = dbl ? S(1e-212L) : S(1e-28L);
      p.min_rotor_speed = S(0);
      p.max_rotor_speed = dbl ? S(1e6L) : S(1e4L);
      c.config.limits.min_collective_acceleration = dbl ? S(1e-150L) : S(1e-26L);
      c.config.limits.min_tilt_cosine = dbl ? S(1e-200L) : S(1e-30L);
      x.euler.x() = S(1.8);
      ref.acceleration.z() = S(-20);
      break;
    case kSubnormalSaaTiltLimit:
      c.config_class = ConfigClass::kExtremeLimits;
      p.gravity = dbl ? S(1e-308L) : S(5e-39L);
      p.thrust_factor = dbl ? S(1e-300L) : S(1e-36L);
      p.drag_factor = dbl ? S(1e-300L) : S(1e-37L);
      p.min_rotor_speed = S(0);
      p.max_rotor_speed = S(1000);
      c.config.limits.min_collective_acceleration = dbl ? S(1e-300L) : S(1e-34L);
      // Where fl(g · max tilt) rounds up the most.
      c.config.limits.max_reference_tilt =
          dbl ? S(0.0010000000000036531L) : S(0.0010001068003475666L);
      ref.acceleration.x() = S(1);
      break;
    case kSaaTiltLimitOverflow:
      c.config_class = ConfigClass::kPhysical;
      p.gravity = dbl ? S(1.7e308L) : S(3.2e38L);
      p.mass = dbl ? S(1e-300L) : S(1e-30L);
      p.thrust_factor = S(1e3);
      p.drag_factor = S(1);
      p.min_rotor_speed = S(0);
      p.max_rotor_speed = S(1000);
      c.config.limits.max_reference_tilt = S(1.2);
      c.config.derivatives = quadctl::ReferenceDerivatives::kNone;
      ref.acceleration = dbl ? quadctl::Vector3<S>(S(1.6e308L), S(1.6e308L), S(0))
                             : quadctl::Vector3<S>(S(3e38L), S(3e38L), S(0));
      break;
    case kFullThrustWithRollTorque:
    default:
      c.param_class = ParamClass::kPhysical;
      c.request_class = RequestClass::kAllocationProbe;
      c.request = quadctl::Vector4<S>(S(2) * p.max_thrust(), S(0.5), S(0), S(0));
      c.speed_fraction = quadctl::Vector4<S>(S(1), S(1), S(0), S(1));
      return;
  }
  c.request_class = RequestClass::kPhysical;
  c.request = quadctl::Vector4<S>(S(0), S(0), S(0), S(0));
  c.speed_fraction = quadctl::Vector4<S>(S(1), S(0), S(1), S(0.5));
}

/// Decodes one case. `max_steps` (1..kMaxSteps) caps the number of consecutive steps.
template <class S>
void decode_case(ByteReader& r, Case<S>& c, int max_steps = kMaxSteps) noexcept {
  const std::uint8_t profile = r.byte();
  if (profile == 0xFFu) {  // a known reproducer, perturbed by whatever bytes follow
    known_case<S>(r.byte() % kKnownCaseCount, c);
    const int n = r.byte() % 4;
    for (int k = 0; k < n; ++k) {
      const int field = r.byte() % (kStateFields + kReferenceFields);
      const S f = S(1) + bounded_value(r, S(1e-3));
      if (field < kStateFields) {
        state_field(c.x[0], field) *= f;
      } else {
        reference_field(c.ref[0], field - kStateFields) *= f;
      }
    }
    return;
  }
  c = Case<S>{};
  const int pc = profile % 20;
  c.param_class = pc < 10 ? ParamClass::kPhysical
                          : (pc < 17 ? ParamClass::kExtremeValid : ParamClass::kInvalid);
  const int cc = r.byte() % 20;
  c.config_class = cc < 11   ? ConfigClass::kPhysical
                   : cc < 14 ? ConfigClass::kExtremeLimits
                   : cc < 17 ? ConfigClass::kExtremeValid
                             : ConfigClass::kInvalid;
  const int cap = std::min(std::max(max_steps, 1), kMaxSteps);
  c.steps = 1 + r.byte() % cap;
  switch (c.param_class) {
    case ParamClass::kPhysical:
      c.params = decode_parameters<S>(r, true);
      break;
    case ParamClass::kExtremeValid:
      c.extreme_rejected = !decode_extreme_parameters<S>(r, c.params);
      break;
    default:
      c.params = decode_invalid_parameters<S>(r);
      break;
  }
  switch (c.config_class) {
    case ConfigClass::kPhysical:
      c.config = decode_config<S>(r, true);
      break;
    case ConfigClass::kExtremeLimits: {
      // Filtered by the library's validation (up to 16 draws, else the physical limits).
      c.config = decode_config<S>(r, true);
      const quadctl::ControllerLimits<S> physical = c.config.limits;
      c.config_rejected = true;
      for (int attempt = 0; attempt < 16 && c.config_rejected; ++attempt) {
        decode_extreme_limits(r, c.config.limits);
        c.config_rejected = !config_acceptable(c.params, c.config);
      }
      if (c.config_rejected) c.config.limits = physical;
      break;
    }
    case ConfigClass::kExtremeValid:
      c.config_rejected = true;
      for (int attempt = 0; attempt < 16 && c.config_rejected; ++attempt) {
        c.config = decode_extreme_config<S>(r);
        c.config_rejected = !config_acceptable(c.params, c.config);
      }
      if (c.config_rejected) c.config = quadctl::ControllerConfig<S>{};
      break;
    default:
      c.config = decode_invalid_config<S>(r);
      break;
  }
  for (int k = 0; k < c.steps; ++k) {
    c.input_class[k] = decode_input_class(r.byte());
    decode_input(r, c.input_class[k], c, c.x[k], c.ref[k]);
  }
  decode_request(r, c.params, c);
}

// ----------------------------------------------------------------------------------------
// Properties.

enum Property : int {
  kOutputFinite,             ///< 1: every output field finite
  kSpeedWithinLimits,        ///< 2: min_rotor_speed <= Ω_i <= max_rotor_speed, exactly
  kInputIsSpeedsInput,       ///< 3: input == rotor_speeds_to_input(rotor_speed)
  kTiltWithinLimit,          ///< 4: |φ_d|, |θ_d| <= max_reference_tilt (every mode)
  kTiltLimitTruthful,        ///< 4: flag iff the law's command exceeds the limit; limited
                             ///<    command at the limit, in the law's direction
  kTiltRealisesCommand,      ///< 4: reference angles give the commanded acceleration
  kThrustFlagTruthful,       ///< 5: no kThrustSaturated → achieved u1 == requested u1
  kRollPitchFlagTruthful,    ///< 5: no kRollPitchTorqueSaturated → (u2, u3) kept
  kYawFlagTruthful,          ///< 5: no kYawTorqueSaturated → u4 kept
  kRollPitchDirectionKept,   ///< 6: saturated (u2, u3) a non-negative multiple of the request
  kRollPitchNotZeroed,       ///< 6: ... and not zero while the rotor range leaves room
  kRollPitchPriority,        ///< 7: max(|r|,|q|) <= (hi − lo)/2 → (u2, u3) kept at any thrust
  kThrustWithinRotorRange,   ///< 7: 4 b Ω_min² <= achieved u1 <= 4 b Ω_max²
  kAttitudeFirstAllocation,  ///< 7: the allocation and its flags as the contract says
  kErrorFallback,            ///< 8: error step → documented fallback
  kNoErrorPhysical,          ///< 9: physical everything, input within 1e6 → no error
  kNoErrorExtremeLimits,     ///< 9: same with extreme (valid) guard limits
  kInvalidConfiguration,     ///< invalid → kInvalidConfiguration alone, all-zero output
  kStatusConsistent,         ///< the remaining consistency of status and output
  kPropertyCount
};

constexpr const char* property_name(int p) noexcept {
  constexpr const char* names[] = {"finite_output",
                                   "speed_within_limits",
                                   "input_is_speeds_input",
                                   "tilt_within_limit",
                                   "tilt_limit_truthful",
                                   "tilt_realises_command",
                                   "thrust_flag_truthful",
                                   "roll_pitch_flag_truthful",
                                   "yaw_flag_truthful",
                                   "roll_pitch_direction_kept",
                                   "roll_pitch_not_zeroed",
                                   "roll_pitch_priority",
                                   "thrust_within_rotor_range",
                                   "attitude_first_allocation",
                                   "error_fallback",
                                   "no_error_physical",
                                   "no_error_extreme_limits",
                                   "invalid_configuration",
                                   "status_consistent",
                                   "?"};
  return names[p >= 0 && p < kPropertyCount ? p : kPropertyCount];
}

/// Which properties one call checked and which failed, with the first message of each.
struct Verdict {
  std::uint32_t checked = 0;
  std::uint32_t failed = 0;
  const char* message[kPropertyCount] = {};

  static constexpr std::uint32_t bit(Property p) noexcept { return 1u << static_cast<int>(p); }
  void check(Property p) noexcept { checked |= bit(p); }
  void fail(Property p, const char* m) noexcept {
    checked |= bit(p);
    if ((failed & bit(p)) == 0u) message[p] = m;
    failed |= bit(p);
  }
  /// Checks p; fails it with m unless ok. Returns ok.
  bool expect(Property p, bool ok, const char* m) noexcept {
    check(p);
    if (!ok) fail(p, m);
    return ok;
  }
  /// The message of the first (lowest-numbered) failed property, or nullptr.
  const char* first() const noexcept {
    for (int p = 0; p < kPropertyCount; ++p)
      if ((failed & (1u << p)) != 0u) return message[p];
    return nullptr;
  }
};

/// Every floating-point field of the output is finite.
template <class S>
bool output_finite(const quadctl::ControlOutput<S>& o) noexcept {
  using quadctl::all_finite;
  return all_finite(o.achieved_input) && all_finite(o.requested_input) &&
         all_finite(o.rotor_speed) && std::isfinite(o.omega_r) && all_finite(o.reference_euler) &&
         all_finite(o.reference_euler_rate) && all_finite(o.reference_euler_accel) &&
         all_finite(o.errors.packed()) && all_finite(o.commanded_accel) &&
         std::isfinite(o.collective_accel);
}

/// Every floating-point field of the output is +0 or −0.
template <class S>
bool output_all_zero(const quadctl::ControlOutput<S>& o) noexcept {
  const auto z = [](const auto& v) { return (v.array() == S(0)).all(); };
  return z(o.achieved_input) && z(o.requested_input) && z(o.rotor_speed) && o.omega_r == S(0) &&
         z(o.reference_euler) && z(o.reference_euler_rate) && z(o.reference_euler_accel) &&
         z(o.errors.packed()) && z(o.commanded_accel) && o.collective_accel == S(0);
}

/// Rotor speeds lie in [min_rotor_speed, max_rotor_speed] exactly, and are finite.
template <class S>
bool speeds_within_limits(const quadctl::QuadrotorParameters<S>& p,
                          const quadctl::Vector4<S>& speed) noexcept {
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(speed(i)) || !(speed(i) >= p.min_rotor_speed) ||
        !(speed(i) <= p.max_rotor_speed))
      return false;
  }
  return true;
}

/// The rotor map's request in squared-speed units, its thresholds and rounding tolerances,
/// in long double (see the file comment for the tolerance).
template <class S>
struct Allocation {
  W lo, hi, half;  ///< Ω_min², Ω_max², (Ω_max² − Ω_min²)/2
  W b4, lb2, d4;   ///< 4 b, 2 l b, 4 d
  W w, r, q, y;    ///< u1/(4b), u2/(2lb), u3/(2lb), u4/(4d)
  W margin;        ///< rounding margin in squared-speed units
  W tol[4];        ///< rounding tolerance of u1..u4

  Allocation(const quadctl::QuadrotorParameters<S>& p, const quadctl::Vector4<S>& u) noexcept {
    lo = wd(p.min_rotor_speed) * wd(p.min_rotor_speed);
    hi = wd(p.max_rotor_speed) * wd(p.max_rotor_speed);
    half = (hi - lo) / W(2);
    b4 = W(4) * wd(p.thrust_factor);
    lb2 = W(2) * wd(p.arm_length) * wd(p.thrust_factor);
    d4 = W(4) * wd(p.drag_factor);
    w = wd(u(0)) / b4;
    r = wd(u(1)) / lb2;
    q = wd(u(2)) / lb2;
    y = wd(u(3)) / d4;
    margin = kUlps * (eps_of<S>() * hi + dmin_of<S>());
    const W abs_u = kUlps * dmin_of<S>();
    tol[0] = b4 * margin + abs_u;
    tol[1] = lb2 * margin + abs_u;
    tol[2] = tol[1];
    tol[3] = d4 * margin + abs_u;
  }
};

/// The attitude-first allocation of a finite request (the contract): (r, q) scaled only when
/// max(|r|, |q|) > (hi − lo)/2; w clamped into [lo + (|r|+|q|)/2, hi − (|r|+|q|)/2]; y clamped
/// to what is left. Returns the achieved (u1..u4) it promises.
template <class S>
struct ContractAllocation {
  W re, qe, we, ye;
  W w_lo, w_hi, y_lo, y_hi;
  W u[4];

  explicit ContractAllocation(const Allocation<S>& a) noexcept {
    const W m = std::max(std::abs(a.r), std::abs(a.q));
    const W scale = m > a.half ? a.half / m : W(1);
    re = a.r * scale;
    qe = a.q * scale;
    const W s = std::abs(re) + std::abs(qe);
    w_lo = a.lo + s / W(2);
    w_hi = std::max(a.hi - s / W(2), w_lo);
    we = std::min(std::max(a.w, w_lo), w_hi);
    const W y1 = std::max(a.lo - we + std::abs(re), we + std::abs(qe) - a.hi);
    const W y2 = std::min(a.hi - we - std::abs(re), we - std::abs(qe) - a.lo);
    y_lo = std::min(y1, y2);
    y_hi = std::max(y1, y2);
    ye = std::min(std::max(a.y, y_lo), y_hi);
    u[0] = a.b4 * we;
    u[1] = a.lb2 * re;
    u[2] = a.lb2 * qe;
    u[3] = a.d4 * ye;
  }
};

/// -1 when v < t − margin, +1 when v > t + margin, 0 within the margin.
inline int side(W v, W t, W margin) noexcept {
  if (v < t - margin) return -1;
  if (v > t + margin) return 1;
  return 0;
}

/// Properties of one input_to_rotor_speeds(p, u) result, p validating.
template <class S>
void check_rotor_command(const quadctl::QuadrotorParameters<S>& p, const quadctl::Vector4<S>& u,
                         const quadctl::RotorCommand<S>& cmd, Verdict& v) noexcept {
  using quadctl::StatusFlag;
  v.expect(kSpeedWithinLimits, speeds_within_limits(p, cmd.speed),
           "rotor map: rotor speed non-finite or outside [min_rotor_speed, max_rotor_speed]");
  v.expect(kOutputFinite,
           quadctl::all_finite(cmd.achieved.u) && std::isfinite(cmd.achieved.omega_r),
           "rotor map: achieved input non-finite");
  const quadctl::PlantInput<S> fwd = quadctl::rotor_speeds_to_input(p, cmd.speed);
  const bool finite = quadctl::all_finite(u);
  {
    const Allocation<S> a(p, u);
    bool same = std::isfinite(cmd.achieved.omega_r) &&
                std::abs(wd(cmd.achieved.omega_r) - wd(fwd.omega_r)) <=
                    kUlps * eps_of<S>() * W(4) * wd(p.max_rotor_speed);
    for (int i = 0; i < 4; ++i)
      same = same && std::abs(wd(cmd.achieved.u(i)) - wd(fwd.u(i))) <= a.tol[i];
    v.expect(kInputIsSpeedsInput, same,
             "rotor map: achieved input is not rotor_speeds_to_input(speed)");
  }
  v.expect(kStatusConsistent, cmd.status.has(StatusFlag::kNonFiniteCommand) != finite,
           "rotor map: kNonFiniteCommand differs from the request's finiteness");
  const std::uint32_t allowed = static_cast<std::uint32_t>(StatusFlag::kThrustSaturated) |
                                static_cast<std::uint32_t>(StatusFlag::kRollPitchTorqueSaturated) |
                                static_cast<std::uint32_t>(StatusFlag::kYawTorqueSaturated) |
                                static_cast<std::uint32_t>(StatusFlag::kNonFiniteCommand);
  v.expect(kStatusConsistent, (cmd.status.bits() & ~allowed) == 0u, "rotor map: unexpected flag");
  if (!finite) {
    const S hover = std::clamp(p.hover_rotor_speed(), p.min_rotor_speed, p.max_rotor_speed);
    v.expect(kStatusConsistent, cmd.status == quadctl::Status(StatusFlag::kNonFiniteCommand),
             "rotor map: non-finite request reported other flags");
    v.expect(kErrorFallback, (cmd.speed.array() == hover).all(),
             "rotor map: non-finite request did not give the hover speed");
    return;
  }
  const Allocation<S> a(p, u);
  const ContractAllocation<S> e(a);
  W got[4];
  W diff[4];
  for (int i = 0; i < 4; ++i) {
    got[i] = wd(cmd.achieved.u(i));
    diff[i] = std::abs(got[i] - wd(u(i)));
  }
  const bool thrust_flag = cmd.status.has(StatusFlag::kThrustSaturated);
  const bool rp_flag = cmd.status.has(StatusFlag::kRollPitchTorqueSaturated);
  const bool yaw_flag = cmd.status.has(StatusFlag::kYawTorqueSaturated);
  // 5: a flag that is not set means nothing moved (beyond rounding).
  if (!thrust_flag)
    v.expect(kThrustFlagTruthful, diff[0] <= a.tol[0],
             "rotor map: u1 changed without kThrustSaturated");
  if (!rp_flag)
    v.expect(kRollPitchFlagTruthful, diff[1] <= a.tol[1] && diff[2] <= a.tol[2],
             "rotor map: (u2, u3) changed without kRollPitchTorqueSaturated");
  if (!yaw_flag)
    v.expect(kYawFlagTruthful, diff[3] <= a.tol[3],
             "rotor map: u4 changed without kYawTorqueSaturated");
  // 6: saturated roll/pitch torque keeps its direction, and is not zeroed while there is room.
  const W m = std::max(std::abs(a.r), std::abs(a.q));
  if (rp_flag && m > W(0)) {
    const W nr = a.r / m;
    const W nq = a.q / m;
    const W ar = got[1] / a.lb2;
    const W aq = got[2] / a.lb2;
    const W t = W(2) * a.tol[1] / a.lb2;  // squared-speed units
    v.expect(kRollPitchDirectionKept, std::abs(ar * nq - aq * nr) <= t && ar * nr + aq * nq >= -t,
             "rotor map: saturated (u2, u3) not a non-negative multiple of the request");
    const W expected = std::min(m, a.half);
    if (expected > W(1000) * t) {
      v.expect(kRollPitchNotZeroed, std::max(std::abs(ar), std::abs(aq)) > W(1e-3) * expected,
               "rotor map: saturated (u2, u3) collapsed to (almost) zero although the rotor "
               "range leaves room");
    }
  }
  // 7: attitude first.
  if (m <= a.half - a.margin)
    v.expect(kRollPitchPriority, diff[1] <= a.tol[1] && diff[2] <= a.tol[2],
             "rotor map: (u2, u3) fits the rotor range (max(|r|,|q|) <= (hi-lo)/2) but was not "
             "kept");
  {
    const W top = a.b4 * a.hi * (W(1) + kUlps * eps_of<S>()) + kUlps * dmin_of<S>();
    const W bottom = a.b4 * a.lo * (W(1) - kUlps * eps_of<S>()) - kUlps * dmin_of<S>();
    v.expect(kThrustWithinRotorRange, got[0] <= top && got[0] >= bottom,
             "rotor map: achieved u1 outside [4 b min_speed^2, 4 b max_speed^2]");
  }
  bool exact = true;
  for (int i = 0; i < 4; ++i) exact = exact && std::abs(got[i] - e.u[i]) <= a.tol[i];
  v.expect(kAttitudeFirstAllocation, exact,
           "rotor map: achieved input differs from the attitude-first allocation");
  const W mg = a.margin;
  const int rp_side = side(m, a.half, mg);
  v.expect(kAttitudeFirstAllocation, !(rp_side > 0 && !rp_flag) && !(rp_side < 0 && rp_flag),
           "rotor map: kRollPitchTorqueSaturated differs from max(|r|,|q|) > (hi-lo)/2");
  const bool w_out = side(a.w, e.w_lo, mg) < 0 || side(a.w, e.w_hi, mg) > 0;
  const bool w_in = side(a.w, e.w_lo, mg) > 0 && side(a.w, e.w_hi, mg) < 0;
  v.expect(kAttitudeFirstAllocation, !(w_out && !thrust_flag) && !(w_in && thrust_flag),
           "rotor map: kThrustSaturated differs from w outside [lo + (|r|+|q|)/2, hi - "
           "(|r|+|q|)/2]");
  const W ymg = W(4) * mg;
  const bool y_out = side(a.y, e.y_lo, ymg) < 0 || side(a.y, e.y_hi, ymg) > 0;
  const bool y_in = side(a.y, e.y_lo, ymg) > 0 && side(a.y, e.y_hi, ymg) < 0;
  v.expect(kAttitudeFirstAllocation, !(y_out && !yaw_flag) && !(y_in && yaw_flag),
           "rotor map: kYawTorqueSaturated differs from the yaw room left");
}

/// Round trip: speeds within the limits → inputs → speeds keeps the inputs (a realisable request
/// fits the attitude-first allocation without moving).
template <class S>
void check_rotor_round_trip(const quadctl::QuadrotorParameters<S>& p,
                            const quadctl::Vector4<S>& speed, Verdict& v) noexcept {
  const quadctl::PlantInput<S> in = quadctl::rotor_speeds_to_input(p, speed);
  if (!v.expect(kOutputFinite, quadctl::all_finite(in.u) && std::isfinite(in.omega_r),
                "rotor map: forward map non-finite for speeds within the limits"))
    return;
  const quadctl::RotorCommand<S> back = quadctl::input_to_rotor_speeds(p, in.u);
  check_rotor_command(p, in.u, back, v);
  const Allocation<S> a(p, in.u);
  // A subnormal component of the forward map's result carries an absolute error of denorm_min;
  // divided by a tiny factor it can exceed the rounding margin: the request is then no longer
  // the realisable one, and there is nothing to compare.
  const W smallest_factor = std::min({a.b4, a.lb2, a.d4});
  if (!(dmin_of<S>() / smallest_factor <= eps_of<S>() * a.hi)) return;
  bool kept = true;
  for (int i = 0; i < 4; ++i)
    kept = kept && std::abs(wd(back.achieved.u(i)) - wd(in.u(i))) <= W(2) * a.tol[i];
  v.expect(kAttitudeFirstAllocation, kept,
           "rotor map: a realisable request (from speeds within the limits) was not kept");
}

/// What the test knows about one step's configuration.
struct StepContext {
  bool physical_params = false;  ///< parameters near the defaults
  bool physical_gains = false;   ///< gains, filter and period near the defaults
  bool physical_limits = false;  ///< guard limits near the defaults
};

/// State and reference finite and every field within 1e6 in magnitude.
template <class S>
bool physically_sized(const quadctl::EulerState<S>& x,
                      const quadctl::TrajectorySample<S>& ref) noexcept {
  if (!x.is_finite() || !ref.is_finite()) return false;
  const W lim = W(1e6);
  quadctl::EulerState<S> xc = x;
  quadctl::TrajectorySample<S> rc = ref;
  for (int i = 0; i < kStateFields; ++i)
    if (std::abs(wd(state_field(xc, i))) > lim) return false;
  for (int i = 0; i < kReferenceFields; ++i)
    if (std::abs(wd(reference_field(rc, i))) > lim) return false;
  return true;
}

/// Properties of one controller step.
template <class S, class Law>
void check_step(const quadctl::CascadeController<S, Law>& ctl, const quadctl::EulerState<S>& x,
                const quadctl::TrajectorySample<S>& ref, const quadctl::ControlOutput<S>& o,
                quadctl::Status returned, const StepContext& ctx, Verdict& v) noexcept {
  using quadctl::Status;
  using quadctl::StatusFlag;
  using quadctl::Vector4;
  const quadctl::QuadrotorParameters<S>& p = ctl.parameters();
  const quadctl::ControllerConfig<S>& c = ctl.config();
  const W eps = eps_of<S>();
  const W dmin = dmin_of<S>();
  v.expect(kStatusConsistent, returned == o.status,
           "step: returned status differs from output.status");
  v.expect(kOutputFinite, output_finite(o), "step: non-finite output field");
  const bool invalid = !configuration_valid(p, c);
  v.expect(kInvalidConfiguration, o.status.has(StatusFlag::kInvalidConfiguration) == invalid,
           "step: kInvalidConfiguration differs from validate()");
  v.expect(kInvalidConfiguration, ctl.validation().ok != invalid,
           "step: validation() differs from validate()");
  if (invalid) {
    v.expect(kInvalidConfiguration, o.status == Status(StatusFlag::kInvalidConfiguration),
             "step: invalid configuration reported other flags");
    v.expect(kInvalidConfiguration, output_all_zero(o),
             "step: invalid configuration did not give an all-zero output");
    return;
  }
  v.expect(kSpeedWithinLimits, speeds_within_limits(p, o.rotor_speed),
           "step: rotor speed non-finite or outside [min_rotor_speed, max_rotor_speed]");
  {
    const quadctl::PlantInput<S> fwd = quadctl::rotor_speeds_to_input(p, o.rotor_speed);
    const Allocation<S> a(p, o.achieved_input);
    bool same =
        std::abs(wd(o.omega_r) - wd(fwd.omega_r)) <= kUlps * eps * W(4) * wd(p.max_rotor_speed);
    for (int i = 0; i < 4; ++i)
      same = same && std::abs(wd(o.achieved_input(i)) - wd(fwd.u(i))) <= a.tol[i];
    v.expect(kInputIsSpeedsInput, same, "step: input/omega_r are not what the rotor speeds give");
  }
  const bool x_finite = x.is_finite();
  const bool ref_finite = ref.is_finite();
  v.expect(kStatusConsistent, o.status.has(StatusFlag::kNonFiniteState) != x_finite,
           "step: kNonFiniteState differs from the state's finiteness");
  v.expect(kStatusConsistent, o.status.has(StatusFlag::kNonFiniteReference) != ref_finite,
           "step: kNonFiniteReference differs from the reference's finiteness");
  const bool physical = ctx.physical_params && ctx.physical_gains && physically_sized(x, ref);
  const Property no_error = ctx.physical_limits ? kNoErrorPhysical : kNoErrorExtremeLimits;
  if (physical) v.check(no_error);
  if (o.status.is_error()) {
    if (physical)
      v.fail(no_error,
             "step: error flag (fallback) for a physically sized input with valid "
             "parameters: a real command was possible");
    if (!x_finite || !ref_finite)
      v.expect(kStatusConsistent, !o.status.guard_acted(),
               "step: non-finite input reported guard flags");
    // The documented fallback: level hover thrust, zero torques.
    const Vector4<S> hover(p.mass * p.gravity, S(0), S(0), S(0));
    const quadctl::RotorCommand<S> fb = quadctl::input_to_rotor_speeds(p, hover);
    v.expect(kErrorFallback,
             o.requested_input == hover && o.rotor_speed == fb.speed &&
                 o.achieved_input == fb.achieved.u && o.omega_r == fb.achieved.omega_r &&
                 o.collective_accel == p.gravity && o.commanded_accel.isZero(S(0)),
             "step: error flag set but the output is not the documented fallback");
    v.expect(kErrorFallback, output_finite(o) && speeds_within_limits(p, o.rotor_speed),
             "step: fallback not finite or rotor speeds outside the limits");
    return;
  }

  // No error: the output must be the law's own command, consistent with every flag.
  const quadctl::ControllerLimits<S>& lim = c.limits;
  v.expect(kStatusConsistent,
           o.status.has(StatusFlag::kAttitudeOutOfDomain) != quadctl::roll_pitch_in_domain(x.euler),
           "step: kAttitudeOutOfDomain differs from |phi|, |theta| < pi/2");
  // Altitude law and the floor of ũ1 (wide: a = z̈_d − (1 + k1 k2) e − (k1 + k2) ė).
  const W k1 = wd(c.gains.k1);
  const W k2 = wd(c.gains.k2);
  const W ez = wd(x.position.z()) - wd(ref.position.z());
  const W dez = wd(x.velocity.z()) - wd(ref.velocity.z());
  const W az = wd(ref.acceleration.z()) - (W(1) + k1 * k2) * ez - (k1 + k2) * dez;
  const W az_scale = std::abs(wd(ref.acceleration.z())) +
                     (W(1) + k1) * (W(1) + k2) * (std::abs(ez) + std::abs(dez));
  const W collective = wd(p.gravity) + az;
  const W col_margin = kUlps * eps * (az_scale + wd(p.gravity)) + kUlps * dmin;
  const bool floored = o.status.has(StatusFlag::kCollectiveAccelerationFloor);
  const W floor = wd(lim.min_collective_acceleration);
  const int floor_side = side(collective, floor, col_margin + kUlps * eps * floor);
  v.expect(kStatusConsistent, !(floor_side < 0 && !floored) && !(floor_side > 0 && floored),
           "step: kCollectiveAccelerationFloor differs from g + a_z < floor");
  v.expect(kStatusConsistent,
           floored ? o.collective_accel == lim.min_collective_acceleration
                   : std::abs(wd(o.collective_accel) - collective) <= col_margin,
           "step: collective_accel is not the altitude law (after the floor)");
  v.expect(kStatusConsistent, o.collective_accel >= lim.min_collective_acceleration,
           "step: collective_accel below its floor");
  v.expect(kStatusConsistent,
           std::abs(wd(o.commanded_accel.z()) - (wd(o.collective_accel) - wd(p.gravity))) <=
               kUlps * eps * (wd(o.collective_accel) + wd(p.gravity)) + kUlps * dmin,
           "step: commanded_accel.z differs from collective_accel - g");
  v.expect(kStatusConsistent,
           std::abs(wd(o.errors.altitude) - ez) <= kUlps * eps * std::abs(ez) + kUlps * dmin,
           "step: e1 is not z - z_d");
  // Thrust law and the tilt-compensation guard: u1 = m ũ1 / max(cos φ cos θ, min_tilt_cosine),
  // capped at the rotors' maximum thrust (never below m ũ1), the flag set when either acted.
  // (SAA: u1 = m ũ1, never the flag.) Where a guard is within rounding of acting, both
  // outcomes are admissible.
  {
    const bool comp_flag = o.status.has(StatusFlag::kTiltCompensationLimited);
    const W mass = wd(p.mass);
    const W col = wd(o.collective_accel);
    const W got = wd(o.requested_input(0));
    // (m ũ1 may be subnormal: its absolute error, denorm_min, is divided by the cosine.)
    const auto near_value = [&](W expected, W divisor) {
      return std::abs(got - expected) <=
             kUlps * eps * std::abs(expected) + kUlps * dmin * (W(1) + W(1) / divisor);
    };
    if (!Law::kCompensatesTilt) {
      v.expect(kStatusConsistent, !comp_flag,
               "step: kTiltCompensationLimited from a law without tilt compensation");
      v.expect(kStatusConsistent, near_value(mass * col, W(1)), "step: requested u1 is not m u~1");
    } else {
      const W tilt_cosine = std::cos(wd(x.euler.x())) * std::cos(wd(x.euler.y()));
      const W min_cos = wd(lim.min_tilt_cosine);
      const W max_thrust = wd(p.max_thrust());
      const int cos_side =
          side(tilt_cosine, min_cos,
               kUlps * eps * std::max(std::abs(tilt_cosine), min_cos) + kUlps * dmin);
      struct Option {
        W u1;
        bool flag;
        W divisor;
      };
      Option options[4];
      int n = 0;
      const auto add = [&](W used_cosine, bool cos_flag) {
        const W law = mass * col / used_cosine;
        const int cap = side(law, max_thrust, kUlps * eps * (law + max_thrust) + kUlps * dmin);
        if (cap <= 0) options[n++] = Option{law, cos_flag, used_cosine};
        if (cap >= 0) options[n++] = Option{std::max(mass * col, max_thrust), true, W(1)};
      };
      if (cos_side <= 0) add(min_cos, true);
      if (cos_side >= 0) add(tilt_cosine, false);
      bool flag_ok = false;
      bool value_ok = false;
      for (int i = 0; i < n; ++i) {
        flag_ok = flag_ok || options[i].flag == comp_flag;
        value_ok = value_ok ||
                   (options[i].flag == comp_flag && near_value(options[i].u1, options[i].divisor));
      }
      v.expect(kStatusConsistent, flag_ok,
               "step: kTiltCompensationLimited differs from cos(phi) cos(theta) < min_tilt_cosine "
               "or m u~1 / cos > max thrust");
      v.expect(kStatusConsistent, !flag_ok || value_ok,
               "step: requested u1 is not m u~1 / max(cos(phi) cos(theta), min_tilt_cosine), "
               "capped at the maximum thrust");
    }
  }
  // The rotor map acted exactly as its flags say.
  const quadctl::RotorCommand<S> rm = quadctl::input_to_rotor_speeds(p, o.requested_input);
  v.expect(kStatusConsistent, rm.speed == o.rotor_speed,
           "step: rotor speeds are not the rotor map's");
  check_rotor_command(p, o.requested_input, rm, v);
  const std::uint32_t saturation =
      static_cast<std::uint32_t>(StatusFlag::kThrustSaturated) |
      static_cast<std::uint32_t>(StatusFlag::kRollPitchTorqueSaturated) |
      static_cast<std::uint32_t>(StatusFlag::kYawTorqueSaturated);
  v.expect(kStatusConsistent, (o.status.bits() & saturation) == rm.status.bits(),
           "step: saturation flags differ from what the rotor map did");

  // 4. Reference attitude. The law's horizontal command, in long double:
  // a = P̈_d − k_p e − k_d ė (backstepping: k_p = 1 + k3 k4, k_d = k3 + k4).
  const bool st = Law::kCompensatesTilt;
  const W k3 = wd(c.gains.k3);
  const W k4 = wd(c.gains.k4);
  const W kp = st ? W(1) + k3 * k4 : wd(c.pd.kp);
  const W kd = st ? k3 + k4 : wd(c.pd.kd);
  const W kscale = st ? (W(1) + k3) * (W(1) + k4) : kp + kd;
  W a_law[2];
  W a_scale[2];
  for (int i = 0; i < 2; ++i) {
    const W e = wd(x.position(i)) - wd(ref.position(i));
    const W de = wd(x.velocity(i)) - wd(ref.velocity(i));
    a_law[i] = wd(ref.acceleration(i)) - kp * e - kd * de;
    a_scale[i] = std::abs(wd(ref.acceleration(i))) + kscale * (std::abs(e) + std::abs(de));
  }
  const W u1t = wd(o.collective_accel);
  const W gravity = wd(p.gravity);
  const W max_tilt = wd(lim.max_reference_tilt);
  const W limit = st ? u1t * std::tan(max_tilt) : gravity * max_tilt;
  const W law_norm = std::hypot(a_law[0], a_law[1]);
  const W law_margin = kUlps * eps * std::hypot(a_scale[0], a_scale[1]) + kUlps * dmin;
  const W limit_margin = kUlps * eps * limit + kUlps * dmin;
  const bool tilt_flag = o.status.has(StatusFlag::kReferenceTiltLimited);
  const W used[2] = {wd(o.commanded_accel.x()), wd(o.commanded_accel.y())};
  const W used_norm = std::hypot(used[0], used[1]);
  {
    const int s = side(law_norm, limit, law_margin + limit_margin);
    v.expect(
        kTiltLimitTruthful, !(s > 0 && !tilt_flag),
        "step: the law's tilt exceeds max_reference_tilt but kReferenceTiltLimited is not set");
    v.expect(kTiltLimitTruthful, !(s < 0 && tilt_flag),
             "step: kReferenceTiltLimited set but the law's tilt is within max_reference_tilt");
    if (tilt_flag) {
      v.expect(kTiltLimitTruthful, std::abs(used_norm - limit) <= W(4) * limit_margin,
               "step: the tilt-limited command is not at the limit (scaled too far, e.g. to zero)");
      if (law_norm > W(16) * law_margin && used_norm > W(16) * limit_margin) {
        const W cross = (used[0] * a_law[1] - used[1] * a_law[0]) / (used_norm * law_norm);
        const W dot = (used[0] * a_law[0] + used[1] * a_law[1]) / (used_norm * law_norm);
        v.expect(kTiltLimitTruthful,
                 std::abs(cross) <=
                         kUlps * eps + W(2) * law_margin / law_norm + kUlps * dmin / used_norm &&
                     dot > W(0),
                 "step: the tilt-limited command does not point along the law's command");
      }
    } else {
      v.expect(kTiltLimitTruthful,
               std::abs(used[0] - a_law[0]) <= kUlps * eps * a_scale[0] + kUlps * dmin &&
                   std::abs(used[1] - a_law[1]) <= kUlps * eps * a_scale[1] + kUlps * dmin,
               "step: commanded horizontal acceleration is not the position law");
    }
  }
  {
    // The bound is on the angles, so only their own rounding is allowed: a limited command
    // whose subnormal digits tilt it beyond the limit once divided by ũ1 or g is a violation.
    const W bound = max_tilt * (W(1) + kUlps * eps) + kUlps * dmin;
    v.expect(kTiltWithinLimit,
             std::abs(wd(o.reference_euler.x())) <= bound &&
                 std::abs(wd(o.reference_euler.y())) <= bound,
             "step: reference roll/pitch beyond max_reference_tilt");
  }
  if (c.derivatives != quadctl::ReferenceDerivatives::kCommandFilter) {
    const W phi = wd(o.reference_euler.x());
    const W th = wd(o.reference_euler.y());
    const W psi = wd(x.euler.z());
    const W sp = std::sin(psi);
    const W cp = std::cos(psi);
    // A huge yaw: its sine and cosine in S are within an ulp or so; the angle itself, not.
    const W yaw_err = kUlps * eps;
    if (st) {
      // Thrust direction R(φ_d, θ_d, ψ) e_z against (a_x, a_y, ũ1)/|·|.
      const W t[3] = {std::cos(phi) * std::sin(th) * cp + std::sin(phi) * sp,
                      std::cos(phi) * std::sin(th) * sp - std::sin(phi) * cp,
                      std::cos(phi) * std::cos(th)};
      const W n = std::sqrt(used[0] * used[0] + used[1] * used[1] + u1t * u1t);
      const W d[3] = {used[0] / n, used[1] / n, u1t / n};
      const W tol = W(4) * kUlps * eps + yaw_err + kUlps * dmin / u1t;
      v.expect(
          kTiltRealisesCommand,
          std::abs(t[0] - d[0]) <= tol && std::abs(t[1] - d[1]) <= tol &&
              std::abs(t[2] - d[2]) <= tol,
          "step: reference roll/pitch do not tilt the thrust along the commanded acceleration");
    } else {
      const W theta_e = (cp * used[0] + sp * used[1]) / gravity;
      const W phi_e = (sp * used[0] - cp * used[1]) / gravity;
      const W tol =
          (W(4) * kUlps * eps + yaw_err) * (std::abs(used[0]) + std::abs(used[1])) / gravity +
          kUlps * dmin / gravity + kUlps * dmin;
      v.expect(kTiltRealisesCommand, std::abs(th - theta_e) <= tol && std::abs(phi - phi_e) <= tol,
               "step: SAA reference roll/pitch are not M(psi) a / g");
    }
  }
  v.expect(kStatusConsistent,
           o.reference_euler.z() == ref.yaw && o.reference_euler_rate.z() == ref.yaw_rate &&
               o.reference_euler_accel.z() == ref.yaw_acceleration,
           "step: reference yaw is not the trajectory's");
  const bool zero_derivatives = c.derivatives == quadctl::ReferenceDerivatives::kNone ||
                                (c.derivatives == quadctl::ReferenceDerivatives::kAnalytic &&
                                 o.status.has(StatusFlag::kReferenceTiltLimited));
  if (zero_derivatives)
    v.expect(kStatusConsistent,
             o.reference_euler_rate.template head<2>().isZero(S(0)) &&
                 o.reference_euler_accel.template head<2>().isZero(S(0)),
             "step: reference roll/pitch derivatives should be zero");
}

/// The first violated property's message, or nullptr (for tests that check one output).
/// `bounded_inputs`: parameters, gains, limits physical (no error flag acceptable on a
/// physically sized input).
template <class S, class Law>
const char* check_step(const quadctl::CascadeController<S, Law>& ctl,
                       const quadctl::EulerState<S>& x, const quadctl::TrajectorySample<S>& ref,
                       const quadctl::ControlOutput<S>& o, quadctl::Status returned,
                       bool bounded_inputs) noexcept {
  Verdict v;
  check_step(ctl, x, ref, o, returned, StepContext{bounded_inputs, bounded_inputs, bounded_inputs},
             v);
  return v.first();
}

template <class S>
const char* check_rotor_command(const quadctl::QuadrotorParameters<S>& p,
                                const quadctl::Vector4<S>& u,
                                const quadctl::RotorCommand<S>& cmd) noexcept {
  Verdict v;
  check_rotor_command(p, u, cmd, v);
  return v.first();
}

// ----------------------------------------------------------------------------------------
// Running cases and counting.

/// Where a property first failed: the case, the step and the component.
template <class S>
struct Reproducer {
  bool set = false;
  const char* message = "";
  const char* component = "";
  int step = 0;
  Case<S> c;
};

/// Counts per property, per class and per flag over many cases.
template <class S>
struct Tally {
  long cases = 0;
  long valid_configs = 0;
  long invalid_configs = 0;
  long steps = 0;
  long nominal_steps = 0;      ///< no flag at all
  long unsaturated_steps = 0;  ///< no error, no rotor saturation
  long error_steps = 0;
  long rotor_calls = 0;
  long extreme_param_rejected = 0;   ///< extreme-valid draws that fell back to the defaults
  long extreme_config_rejected = 0;  ///< extreme config draws that fell back to physical ones
  std::uint32_t flags_seen = 0;
  long checked[kPropertyCount] = {};
  long failed[kPropertyCount] = {};
  long param_class[static_cast<int>(ParamClass::kCount)] = {};
  long config_class[static_cast<int>(ConfigClass::kCount)] = {};
  long input_class[static_cast<int>(InputClass::kCount)] = {};
  long request_class[static_cast<int>(RequestClass::kCount)] = {};
  long known[kKnownCaseCount] = {};
  Reproducer<S> first[kPropertyCount];
  std::uint32_t ignored = 0;  ///< properties whose failures are counted but not reported

  void record(const Verdict& v, const Case<S>& c, const char* component, int step) noexcept {
    for (int p = 0; p < kPropertyCount; ++p) {
      const std::uint32_t b = 1u << p;
      if ((v.checked & b) != 0u) ++checked[p];
      if ((v.failed & b) != 0u) {
        ++failed[p];
        if (!first[p].set) {
          first[p].set = true;
          first[p].message = v.message[p];
          first[p].component = component;
          first[p].step = step;
          first[p].c = c;
        }
      }
    }
  }
  long total_failures() const noexcept {
    long n = 0;
    for (int p = 0; p < kPropertyCount; ++p)
      if ((ignored & (1u << p)) == 0u) n += failed[p];
    return n;
  }
};

/// Components run_decoded_case exercises.
enum Component : unsigned {
  kStateTransformation = 1u,
  kSmallAngle = 2u,
  kRotorMap = 4u,
  kAll = 7u,
};

template <class S>
StepContext context_of(const Case<S>& c) noexcept {
  StepContext ctx;
  ctx.physical_params = c.param_class == ParamClass::kPhysical;
  ctx.physical_gains =
      c.config_class == ConfigClass::kPhysical || c.config_class == ConfigClass::kExtremeLimits;
  ctx.physical_limits = c.config_class == ConfigClass::kPhysical;
  return ctx;
}

template <class S, class Controller>
void run_controller(const Case<S>& c, Tally<S>& t) noexcept {
  Controller ctl(c.params, c.config);
  const StepContext ctx = context_of(c);
  quadctl::ControlOutput<S> out;
  const std::uint32_t saturation =
      static_cast<std::uint32_t>(quadctl::StatusFlag::kThrustSaturated) |
      static_cast<std::uint32_t>(quadctl::StatusFlag::kRollPitchTorqueSaturated) |
      static_cast<std::uint32_t>(quadctl::StatusFlag::kYawTorqueSaturated);
  for (int k = 0; k < c.steps; ++k) {
    const quadctl::Status s = ctl.step(c.x[k], c.ref[k], out);
    t.flags_seen |= s.bits();
    ++t.steps;
    ++t.input_class[static_cast<int>(c.input_class[k])];
    if (s.ok()) ++t.nominal_steps;
    if (s.is_error()) ++t.error_steps;
    if (!s.is_error() && (s.bits() & saturation) == 0u) ++t.unsaturated_steps;
    Verdict v;
    check_step(ctl, c.x[k], c.ref[k], out, s, ctx, v);
    t.record(v, c, Controller::name(), k);
  }
}

/// Runs every selected component on a decoded case and records the verdicts.
template <class S>
void run_decoded_case(const Case<S>& c, unsigned components, Tally<S>& t) noexcept {
  ++t.cases;
  ++t.param_class[static_cast<int>(c.param_class)];
  ++t.config_class[static_cast<int>(c.config_class)];
  if (c.known >= 0 && c.known < kKnownCaseCount) ++t.known[c.known];
  const bool valid_params = quadctl::validate(c.params).ok;
  if (configuration_valid(c.params, c.config)) {
    ++t.valid_configs;
  } else {
    ++t.invalid_configs;
  }
  if ((components & kStateTransformation) != 0u)
    run_controller<S, quadctl::StateTransformationController<S>>(c, t);
  if ((components & kSmallAngle) != 0u) run_controller<S, quadctl::SmallAnglePdController<S>>(c, t);
  if ((components & kRotorMap) != 0u && valid_params) {
    ++t.rotor_calls;
    ++t.request_class[static_cast<int>(c.request_class)];
    const quadctl::RotorCommand<S> cmd = quadctl::input_to_rotor_speeds(c.params, c.request);
    t.flags_seen |= cmd.status.bits();
    Verdict v;
    check_rotor_command(c.params, c.request, cmd, v);
    t.record(v, c, "rotor map", 0);
    quadctl::Vector4<S> speed;
    const S lo = c.params.min_rotor_speed;
    const S hi = c.params.max_rotor_speed;
    for (int i = 0; i < 4; ++i)
      speed(i) = std::min(hi, std::max(lo, lo + c.speed_fraction(i) * (hi - lo)));
    Verdict rt;
    check_rotor_round_trip(c.params, speed, rt);
    t.record(rt, c, "rotor map round trip", 0);
  }
}

/// Decodes one case from the bytes and runs it.
template <class S>
void run_case(ByteReader& r, unsigned components, Tally<S>& t, int max_steps = kMaxSteps) noexcept {
  Case<S> c;
  decode_case<S>(r, c, max_steps);
  if (c.extreme_rejected) ++t.extreme_param_rejected;
  if (c.config_rejected) ++t.extreme_config_rejected;
  run_decoded_case(c, components, t);
}

// ----------------------------------------------------------------------------------------
// Printing (tests and the fuzzer only; not a per-step path).

template <class S>
void print_value(std::FILE* f, const char* name, S v) noexcept {
  std::fprintf(f, "%s=%.*g", name, std::numeric_limits<S>::max_digits10, static_cast<double>(v));
}

template <class S>
void print_vector(std::FILE* f, const char* name, const quadctl::Vector3<S>& v) noexcept {
  const int d = std::numeric_limits<S>::max_digits10;
  std::fprintf(f, "%s=(%.*g, %.*g, %.*g)", name, d, static_cast<double>(v(0)), d,
               static_cast<double>(v(1)), d, static_cast<double>(v(2)));
}

/// The case up to `last_step`, in a form that can be typed back into a test.
template <class S>
void print_case(std::FILE* f, const Case<S>& c, int last_step) noexcept {
  const quadctl::QuadrotorParameters<S>& p = c.params;
  const quadctl::ControllerConfig<S>& k = c.config;
  std::fprintf(f, "  scalar: %s", sizeof(S) == 8 ? "double" : "float");
  if (c.known >= 0) std::fprintf(f, ", known case %s", known_case_name(c.known));
  std::fprintf(f, "\n  parameters (%s): ", to_string(c.param_class));
  print_value(f, "mass", p.mass);
  print_value(f, " gravity", p.gravity);
  print_value(f, " inertia_xx", p.inertia_xx);
  print_value(f, " inertia_yy", p.inertia_yy);
  print_value(f, " inertia_zz", p.inertia_zz);
  print_value(f, " rotor_inertia", p.rotor_inertia);
  print_value(f, " arm_length", p.arm_length);
  print_value(f, " thrust_factor", p.thrust_factor);
  print_value(f, " drag_factor", p.drag_factor);
  print_value(f, " min_rotor_speed", p.min_rotor_speed);
  print_value(f, " max_rotor_speed", p.max_rotor_speed);
  std::fprintf(f, "\n  config (%s): k1..k12=", to_string(c.config_class));
  const S gains[] = {k.gains.k1, k.gains.k2, k.gains.k3,  k.gains.k4,  k.gains.k7,
                     k.gains.k8, k.gains.k9, k.gains.k10, k.gains.k11, k.gains.k12};
  for (S g : gains)
    std::fprintf(f, "%.*g ", std::numeric_limits<S>::max_digits10, static_cast<double>(g));
  print_value(f, "pd.kp", k.pd.kp);
  print_value(f, " pd.kd", k.pd.kd);
  print_value(f, " max_reference_tilt", k.limits.max_reference_tilt);
  print_value(f, " min_collective_acceleration", k.limits.min_collective_acceleration);
  print_value(f, " min_tilt_cosine", k.limits.min_tilt_cosine);
  std::fprintf(f, " derivatives=%d torque_mapping=%d", static_cast<int>(k.derivatives),
               static_cast<int>(k.torque_mapping));
  print_value(f, " filter_natural_frequency", k.filter_natural_frequency);
  print_value(f, " control_period", k.control_period);
  std::fprintf(f, "\n");
  const int last = std::min(std::max(last_step, 0), c.steps - 1);
  for (int s = 0; s <= last; ++s) {
    std::fprintf(f, "  step %d (%s): state ", s, to_string(c.input_class[s]));
    print_vector(f, "position", c.x[s].position);
    print_vector(f, " velocity", c.x[s].velocity);
    print_vector(f, " euler", c.x[s].euler);
    print_vector(f, " euler_rate", c.x[s].euler_rate);
    std::fprintf(f, "\n          reference ");
    print_vector(f, "position", c.ref[s].position);
    print_vector(f, " velocity", c.ref[s].velocity);
    print_vector(f, " acceleration", c.ref[s].acceleration);
    print_vector(f, " jerk", c.ref[s].jerk);
    print_vector(f, " snap", c.ref[s].snap);
    print_value(f, " yaw", c.ref[s].yaw);
    print_value(f, " yaw_rate", c.ref[s].yaw_rate);
    print_value(f, " yaw_acceleration", c.ref[s].yaw_acceleration);
    std::fprintf(f, "\n");
  }
  const int d = std::numeric_limits<S>::max_digits10;
  std::fprintf(
      f,
      "  rotor-map request (%s): (%.*g, %.*g, %.*g, %.*g), round-trip fractions (%g, %g, %g, %g)\n",
      to_string(c.request_class), d, static_cast<double>(c.request(0)), d,
      static_cast<double>(c.request(1)), d, static_cast<double>(c.request(2)), d,
      static_cast<double>(c.request(3)), static_cast<double>(c.speed_fraction(0)),
      static_cast<double>(c.speed_fraction(1)), static_cast<double>(c.speed_fraction(2)),
      static_cast<double>(c.speed_fraction(3)));
}

/// One line per property (checked, failed), then the first failure of each failed one.
template <class S>
void print_tally(std::FILE* f, const Tally<S>& t, const char* label) noexcept {
  std::fprintf(f,
               "[ property ] %s: %ld cases (%ld valid configurations, %ld invalid), %ld steps "
               "(%ld without flags, %ld unsaturated, %ld errors), %ld rotor-map calls\n",
               label, t.cases, t.valid_configs, t.invalid_configs, t.steps, t.nominal_steps,
               t.unsaturated_steps, t.error_steps, t.rotor_calls);
  std::fprintf(f, "[ property ] %s: classes: params", label);
  for (int i = 0; i < static_cast<int>(ParamClass::kCount); ++i)
    std::fprintf(f, " %s=%ld", to_string(static_cast<ParamClass>(i)), t.param_class[i]);
  std::fprintf(f, "; config");
  for (int i = 0; i < static_cast<int>(ConfigClass::kCount); ++i)
    std::fprintf(f, " %s=%ld", to_string(static_cast<ConfigClass>(i)), t.config_class[i]);
  std::fprintf(f, "; steps");
  for (int i = 0; i < static_cast<int>(InputClass::kCount); ++i)
    std::fprintf(f, " %s=%ld", to_string(static_cast<InputClass>(i)), t.input_class[i]);
  std::fprintf(f, "; requests");
  for (int i = 0; i < static_cast<int>(RequestClass::kCount); ++i)
    std::fprintf(f, " %s=%ld", to_string(static_cast<RequestClass>(i)), t.request_class[i]);
  std::fprintf(f, "\n");
  for (int p = 0; p < kPropertyCount; ++p) {
    std::fprintf(f, "[ property ] %s: %-26s checked %12ld  failed %10ld%s\n", label,
                 property_name(p), t.checked[p], t.failed[p],
                 (t.ignored & (1u << p)) != 0u ? "  (ignored)" : "");
  }
  for (int p = 0; p < kPropertyCount; ++p) {
    if (!t.first[p].set) continue;
    std::fprintf(f, "[ property ] %s: first failure of %s (%s, step %d): %s\n", label,
                 property_name(p), t.first[p].component, t.first[p].step, t.first[p].message);
    print_case(f, t.first[p].c, t.first[p].step);
  }
}

}  // namespace quadctl_fuzz
