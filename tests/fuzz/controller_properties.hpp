/// @file
/// Properties that every controller step and every rotor-map call must satisfy, for any
/// input, and a decoder that turns arbitrary bytes into parameters, gains, states and
/// references (with NaN, ±Inf, denormals and huge values).
///
/// Shared by the libFuzzer target (tests/fuzz/fuzz_controller.cpp) and the deterministic
/// property test (tests/unit/test_property_random_inputs.cpp). Header-only, no allocation,
/// no exceptions; a check returns nullptr when every property holds, otherwise a static
/// string naming the first violated property.
#pragma once

#include <quadctl/quadctl.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace quadctl_fuzz {

/// Reads bytes in order; past the end every byte is 0 (deterministic, never fails).
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) noexcept : data_(data), size_(size) {}
  std::uint8_t byte() noexcept { return pos_ < size_ ? data_[pos_++] : std::uint8_t{0}; }
  std::uint16_t u16() noexcept {
    const unsigned hi = byte();
    const unsigned lo = byte();
    return static_cast<std::uint16_t>((hi << 8u) | lo);
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// A value from one of eight classes: NaN, ±Inf, denormal, huge, ±0, smallest normals,
/// a power of ten anywhere in (and just beyond) the exponent range, tiny multiples of eps.
template <class Scalar>
Scalar special_value(ByteReader& r, std::uint8_t kind) noexcept {
  using L = std::numeric_limits<Scalar>;
  const Scalar sign = (r.byte() & 1u) != 0u ? Scalar(-1) : Scalar(1);
  const Scalar frac = static_cast<Scalar>(r.u16()) / Scalar(65535);  // [0, 1]
  switch (kind % 8u) {
    case 0:
      return L::quiet_NaN();
    case 1:
      return sign * L::infinity();
    case 2:  // at most 65536 denorm_min: still denormal in float and double
      return sign * L::denorm_min() * (Scalar(1) + frac * Scalar(65535));
    case 3:  // huge, up to the largest finite value
      return sign * L::max() * (Scalar(0.5) + Scalar(0.5) * frac);
    case 4:
      return sign * Scalar(0);
    case 5:
      return sign * L::min() * (Scalar(1) + frac);
    case 6: {  // 10^e, e spanning the whole range and a little beyond (overflow to Inf)
      const Scalar e = (frac * Scalar(2) - Scalar(1)) * static_cast<Scalar>(L::max_exponent10 + 8);
      return sign * std::pow(Scalar(10), e);
    }
    default:
      return sign * L::epsilon() * (Scalar(1) + frac * Scalar(16));
  }
}

/// Uniform in [-scale, scale].
template <class Scalar>
Scalar bounded_value(ByteReader& r, Scalar scale) noexcept {
  return scale * (static_cast<Scalar>(r.u16()) / Scalar(32767.5) - Scalar(1));
}

/// Mostly uniform in [-scale, scale]; one time in five a special value.
template <class Scalar>
Scalar any_value(ByteReader& r, Scalar scale, bool bounded) noexcept {
  const std::uint8_t sel = r.byte();
  if (bounded || sel < 204u) return bounded_value(r, scale);
  return special_value<Scalar>(r, sel);
}

/// A positive parameter near `nominal` (factor in [lo_factor, hi_factor]); unless `bounded`,
/// one time in eight a special value (zero, negative, NaN, Inf, denormal, huge, ...).
template <class Scalar>
Scalar positive_value(ByteReader& r, Scalar nominal, Scalar lo_factor, Scalar hi_factor,
                      bool bounded) noexcept {
  const std::uint8_t sel = r.byte();
  if (bounded || sel < 224u) {
    const Scalar frac = static_cast<Scalar>(r.u16()) / Scalar(65535);
    return nominal * (lo_factor + (hi_factor - lo_factor) * frac);
  }
  return special_value<Scalar>(r, sel);
}

/// Parameters: bounded ones stay near the defaults (they usually validate); the others
/// can be anything.
template <class Scalar>
quadctl::QuadrotorParameters<Scalar> decode_parameters(ByteReader& r, bool bounded) noexcept {
  quadctl::QuadrotorParameters<Scalar> p;
  const Scalar lo = Scalar(0.8);
  const Scalar hi = Scalar(1.25);
  p.mass = positive_value(r, p.mass, lo, hi, bounded);
  p.gravity = positive_value(r, p.gravity, Scalar(0.9), Scalar(1.1), bounded);
  p.inertia_xx = positive_value(r, p.inertia_xx, Scalar(0.5), Scalar(2), bounded);
  p.inertia_yy = positive_value(r, p.inertia_yy, Scalar(0.5), Scalar(2), bounded);
  p.inertia_zz = positive_value(r, p.inertia_zz, Scalar(0.5), Scalar(2), bounded);
  p.rotor_inertia = positive_value(r, p.rotor_inertia, Scalar(0), Scalar(2), bounded);
  p.arm_length = positive_value(r, p.arm_length, Scalar(0.5), Scalar(2), bounded);
  p.thrust_factor = positive_value(r, p.thrust_factor, lo, hi, bounded);
  p.drag_factor = positive_value(r, p.drag_factor, Scalar(0.5), Scalar(2), bounded);
  p.min_rotor_speed = positive_value(r, p.min_rotor_speed, Scalar(0), Scalar(1.5), bounded);
  p.max_rotor_speed = positive_value(r, p.max_rotor_speed, Scalar(0.9), Scalar(2), bounded);
  return p;
}

/// Gains, guards and options. Bounded ones always validate; the others can be anything,
/// including enum values outside the enumeration.
template <class Scalar>
quadctl::ControllerConfig<Scalar> decode_config(ByteReader& r, bool bounded) noexcept {
  quadctl::ControllerConfig<Scalar> c;
  quadctl::BacksteppingGains<Scalar>& g = c.gains;
  Scalar* gains[] = {&g.k1, &g.k2, &g.k3, &g.k4, &g.k7, &g.k8, &g.k9, &g.k10, &g.k11, &g.k12};
  for (Scalar* k : gains) *k = positive_value(r, *k, Scalar(0.25), Scalar(4), bounded);
  c.pd.kp = positive_value(r, c.pd.kp, Scalar(0.25), Scalar(4), bounded);
  c.pd.kd = positive_value(r, c.pd.kd, Scalar(0.25), Scalar(4), bounded);
  // Bounded: max_reference_tilt in [0.1, 1.5] rad, below pi/2.
  c.limits.max_reference_tilt = positive_value(r, Scalar(1), Scalar(0.1), Scalar(1.5), bounded);
  c.limits.min_collective_acceleration =
      positive_value(r, c.limits.min_collective_acceleration, Scalar(0.1), Scalar(5), bounded);
  c.limits.min_tilt_cosine = positive_value(r, Scalar(1), Scalar(0.05), Scalar(0.95), bounded);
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
  c.filter_natural_frequency =
      positive_value(r, c.filter_natural_frequency, Scalar(0.1), Scalar(5), bounded);
  c.control_period = positive_value(r, c.control_period, Scalar(0.1), Scalar(10), bounded);
  return c;
}

template <class Scalar>
void decode_vector3(ByteReader& r, quadctl::Vector3<Scalar>& v, Scalar scale,
                    bool bounded) noexcept {
  for (int i = 0; i < 3; ++i) v(i) = any_value(r, scale, bounded);
}

/// A state: bounded ones have |position| <= 10 m, |velocity| <= 5 m/s, |roll|, |pitch| up to
/// 1.8 rad (beyond Assumption 1), any yaw up to 10 rad, rates up to 10 rad/s.
template <class Scalar>
quadctl::PaperState<Scalar> decode_state(ByteReader& r, bool bounded) noexcept {
  quadctl::PaperState<Scalar> x;
  decode_vector3(r, x.position, Scalar(10), bounded);
  decode_vector3(r, x.velocity, Scalar(5), bounded);
  decode_vector3(r, x.euler, Scalar(1.8), bounded);
  x.euler.z() *= Scalar(5);
  decode_vector3(r, x.euler_rate, Scalar(10), bounded);
  return x;
}

/// A reference; `agility` scales its derivatives (1: up to 10 m/s², 50 m/s³, 200 m/s⁴).
template <class Scalar>
quadctl::TrajectorySample<Scalar> decode_reference(ByteReader& r, bool bounded,
                                                   Scalar agility = Scalar(1)) noexcept {
  quadctl::TrajectorySample<Scalar> s;
  decode_vector3(r, s.position, Scalar(10), bounded);
  decode_vector3(r, s.velocity, Scalar(5) * agility, bounded);
  decode_vector3(r, s.acceleration, Scalar(10) * agility, bounded);
  decode_vector3(r, s.jerk, Scalar(50) * agility, bounded);
  decode_vector3(r, s.snap, Scalar(200) * agility, bounded);
  s.yaw = any_value(r, Scalar(10), bounded);
  s.yaw_rate = any_value(r, Scalar(5) * agility, bounded);
  s.yaw_acceleration = any_value(r, Scalar(20) * agility, bounded);
  return s;
}

/// A gentle case: a smooth reference and a state close to it (the nominal flight regime,
/// where no guard should act and the tightest properties are checked).
template <class Scalar>
void decode_gentle(ByteReader& r, quadctl::PaperState<Scalar>& x,
                   quadctl::TrajectorySample<Scalar>& ref) noexcept {
  ref = decode_reference<Scalar>(r, true, Scalar(0.1));
  x.position = ref.position;
  x.velocity = ref.velocity;
  for (int i = 0; i < 3; ++i) {
    x.position(i) += bounded_value(r, Scalar(0.3));
    x.velocity(i) += bounded_value(r, Scalar(0.3));
    x.euler(i) = bounded_value(r, Scalar(0.1));
    x.euler_rate(i) = bounded_value(r, Scalar(0.3));
  }
  x.euler.z() += ref.yaw;
}

// ----------------------------------------------------------------------------------------
// Properties.

/// Every floating-point field of the output is finite.
template <class Scalar>
bool output_finite(const quadctl::ControlOutput<Scalar>& o) noexcept {
  using quadctl::all_finite;
  return all_finite(o.input) && all_finite(o.requested_input) && all_finite(o.rotor_speed) &&
         std::isfinite(o.omega_r) && all_finite(o.reference_euler) &&
         all_finite(o.reference_euler_rate) && all_finite(o.reference_euler_accel) &&
         all_finite(o.errors) && all_finite(o.commanded_accel) && std::isfinite(o.collective_accel);
}

/// Rounding tolerances of the rotor map: u1 = b Σ Ω², u2 = l b (Ω1² − Ω3²), u3 likewise,
/// u4 = d (Ω1² − Ω2² + Ω3² − Ω4²), each squared speed within [lo, hi].
template <class Scalar>
quadctl::Vector4<Scalar> rotor_map_tolerance(const quadctl::QuadrotorParameters<Scalar>& p,
                                             const quadctl::Vector4<Scalar>& u) noexcept {
  const Scalar e = Scalar(64) * std::numeric_limits<Scalar>::epsilon();
  const Scalar hi = p.max_rotor_speed * p.max_rotor_speed;
  const Scalar lb = p.arm_length * p.thrust_factor;
  // Denormal factors (l b ~ 1e-319) carry an absolute, not relative, error: ~denorm_min·hi.
  const Scalar abs_err = Scalar(64) * std::numeric_limits<Scalar>::denorm_min() * (Scalar(1) + hi);
  return quadctl::Vector4<Scalar>(e * (Scalar(4) * p.thrust_factor * hi + std::abs(u(0))) + abs_err,
                                  e * (Scalar(2) * lb * hi + std::abs(u(1))) + abs_err,
                                  e * (Scalar(2) * lb * hi + std::abs(u(2))) + abs_err,
                                  e * (Scalar(4) * p.drag_factor * hi + std::abs(u(3))) + abs_err);
}

/// Rotor speeds lie in [min, max] exactly: sqrt(fl(m²)) == m in IEEE arithmetic, so a map
/// that clamps squared speeds to [min², max²] meets the bounds without any tolerance. (Only a
/// min whose square is subnormal or zero counts as 0.)
template <class Scalar>
bool speeds_within_limits(const quadctl::QuadrotorParameters<Scalar>& p,
                          const quadctl::Vector4<Scalar>& speed) noexcept {
  const Scalar lo2 = p.min_rotor_speed * p.min_rotor_speed;
  const Scalar lo = lo2 < std::numeric_limits<Scalar>::min() ? Scalar(0) : p.min_rotor_speed;
  const Scalar hi = p.max_rotor_speed;
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(speed(i)) || !(speed(i) >= lo) || !(speed(i) <= hi)) return false;
  }
  return true;
}

template <class Scalar>
bool same_plant_input(const quadctl::PlantInput<Scalar>& a,
                      const quadctl::PlantInput<Scalar>& b) noexcept {
  return a.u == b.u && a.omega_r == b.omega_r;
}

/// a and b agree to a few ulps (relative), or both are below the smallest normal number.
template <class Scalar>
bool near(Scalar a, Scalar b) noexcept {
  const Scalar e = Scalar(16) * std::numeric_limits<Scalar>::epsilon();
  return std::abs(a - b) <=
         e * std::max(std::abs(a), std::abs(b)) + std::numeric_limits<Scalar>::min();
}

/// -1 when v is clearly below t, +1 when clearly above, 0 within a few ulps of t (where a
/// flag may go either way depending on how the library rounds).
template <class Scalar>
int side(Scalar v, Scalar t) noexcept {
  const Scalar e = Scalar(16) * std::numeric_limits<Scalar>::epsilon();
  const Scalar margin = e * std::max(std::abs(v), std::abs(t)) + std::numeric_limits<Scalar>::min();
  if (v < t - margin) return -1;
  if (v > t + margin) return 1;
  return 0;
}

/// Properties of one input_to_rotor_speeds(p, u) call with validating parameters.
template <class Scalar>
const char* check_rotor_command(const quadctl::QuadrotorParameters<Scalar>& p,
                                const quadctl::Vector4<Scalar>& u,
                                const quadctl::RotorCommand<Scalar>& cmd) noexcept {
  using quadctl::StatusFlag;
  if (!speeds_within_limits(p, cmd.speed)) return "rotor map: speed non-finite or outside limits";
  if (!same_plant_input(cmd.achieved, quadctl::rotor_speeds_to_input(p, cmd.speed)))
    return "rotor map: achieved input is not what the speeds give";
  if (!quadctl::all_finite(cmd.achieved.u) || !std::isfinite(cmd.achieved.omega_r))
    return "rotor map: achieved input non-finite";
  const bool finite = quadctl::all_finite(u);
  if (cmd.status.has(StatusFlag::kNonFiniteCommand) == finite)
    return "rotor map: kNonFiniteCommand differs from the request's finiteness";
  const quadctl::Status saturation_mask = [] {
    quadctl::Status s;
    s.set(StatusFlag::kThrustSaturated);
    s.set(StatusFlag::kRollPitchTorqueSaturated);
    s.set(StatusFlag::kYawTorqueSaturated);
    s.set(StatusFlag::kNonFiniteCommand);
    return s;
  }();
  if ((cmd.status.bits() & ~saturation_mask.bits()) != 0u) return "rotor map: unexpected flag";
  if (!finite) {
    const Scalar hover = std::clamp(p.hover_rotor_speed(), p.min_rotor_speed, p.max_rotor_speed);
    if (cmd.status != quadctl::Status(StatusFlag::kNonFiniteCommand))
      return "rotor map: non-finite request reported other flags";
    for (int i = 0; i < 4; ++i)
      if (cmd.speed(i) != hover) return "rotor map: non-finite request did not give hover";
    return nullptr;
  }
  // The thrust flag says whether w = u1 / (4 b) left [lo, hi] (decided only where w is not
  // within rounding of a bound).
  const Scalar lo = p.min_rotor_speed * p.min_rotor_speed;
  const Scalar hi = p.max_rotor_speed * p.max_rotor_speed;
  const Scalar w = u(0) / (Scalar(4) * p.thrust_factor);
  const bool thrust_flag = cmd.status.has(StatusFlag::kThrustSaturated);
  if ((side(w, lo) < 0 || side(w, hi) > 0) && !thrust_flag)
    return "rotor map: thrust out of range without kThrustSaturated";
  if (side(w, lo) > 0 && side(w, hi) < 0 && thrust_flag)
    return "rotor map: kThrustSaturated with the thrust within range";
  // Each component is kept (up to rounding) unless its flag says it was limited.
  const quadctl::Vector4<Scalar> tol = rotor_map_tolerance(p, u);
  const quadctl::Vector4<Scalar> diff = (cmd.achieved.u - u).cwiseAbs();
  if (!cmd.status.has(StatusFlag::kThrustSaturated) && !(diff(0) <= tol(0)))
    return "rotor map: thrust changed without kThrustSaturated";
  if (!cmd.status.has(StatusFlag::kRollPitchTorqueSaturated) &&
      !(diff(1) <= tol(1) && diff(2) <= tol(2)))
    return "rotor map: roll/pitch torque changed without kRollPitchTorqueSaturated";
  if (!cmd.status.has(StatusFlag::kYawTorqueSaturated) && !(diff(3) <= tol(3)))
    return "rotor map: yaw torque changed without kYawTorqueSaturated";
  if (cmd.status.has(StatusFlag::kRollPitchTorqueSaturated)) {
    // Scaled together: the achieved (u2, u3) is parallel to the request, same sense.
    const Scalar m = std::max(std::abs(u(1)), std::abs(u(2)));
    if (m > Scalar(0)) {
      const Scalar n1 = u(1) / m;
      const Scalar n2 = u(2) / m;
      const Scalar a1 = cmd.achieved.u(1);
      const Scalar a2 = cmd.achieved.u(2);
      const Scalar t = tol(1) + tol(2);
      if (!(std::abs(a1 * n2 - a2 * n1) <= t) || !(a1 * n1 + a2 * n2 >= -t))
        return "rotor map: roll/pitch torque direction not kept";
    }
  }
  return nullptr;
}

/// Round trip: speeds within the limits → inputs → speeds gives the speeds back whenever the
/// inverse map reports no saturation. (It may report saturation for some realisable
/// requests: its roll/pitch room at a given thrust assumes zero yaw torque, the documented
/// priority order. `round_trip_saturated` counts those.)
template <class Scalar>
const char* check_rotor_round_trip(const quadctl::QuadrotorParameters<Scalar>& p,
                                   const quadctl::Vector4<Scalar>& speed,
                                   long& round_trip_saturated) noexcept {
  const quadctl::PlantInput<Scalar> in = quadctl::rotor_speeds_to_input(p, speed);
  if (!quadctl::all_finite(in.u) || !std::isfinite(in.omega_r))
    return "rotor map: forward map non-finite within the limits";
  const quadctl::RotorCommand<Scalar> back = quadctl::input_to_rotor_speeds(p, in.u);
  if (const char* v = check_rotor_command(p, in.u, back)) return v;
  if (!back.status.ok()) {
    ++round_trip_saturated;
    return nullptr;
  }
  // With a subnormal factor the forward map keeps only a few bits: no precision to check.
  const Scalar normal = std::numeric_limits<Scalar>::min();
  if (!(p.thrust_factor >= normal && p.arm_length * p.thrust_factor >= normal &&
        p.drag_factor >= normal))
    return nullptr;
  const Scalar hi = p.max_rotor_speed * p.max_rotor_speed;
  const Scalar tol = Scalar(64) * std::numeric_limits<Scalar>::epsilon() * hi;
  for (int i = 0; i < 4; ++i) {
    if (!(std::abs(back.speed(i) * back.speed(i) - speed(i) * speed(i)) <= tol))
      return "rotor map: round trip did not give the speeds back";
  }
  return nullptr;
}

/// Properties of one controller step. `bounded_inputs`: the parameters, gains, state and
/// reference all came from the bounded (non-special) ranges, so no error flag is acceptable
/// unless validation fails.
template <class Scalar, class Law>
const char* check_step(const quadctl::CascadeController<Scalar, Law>& ctl,
                       const quadctl::PaperState<Scalar>& x,
                       const quadctl::TrajectorySample<Scalar>& ref,
                       const quadctl::ControlOutput<Scalar>& o, quadctl::Status returned,
                       bool bounded_inputs) noexcept {
  using quadctl::Status;
  using quadctl::StatusFlag;
  using quadctl::Vector4;
  const quadctl::QuadrotorParameters<Scalar>& p = ctl.parameters();
  const quadctl::ControllerConfig<Scalar>& c = ctl.config();
  if (returned != o.status) return "step: returned status differs from output.status";
  if (!output_finite(o)) return "step: non-finite output field";
  const bool invalid = !quadctl::validate(p).ok || !quadctl::validate(c).ok;
  if (o.status.has(StatusFlag::kInvalidConfiguration) != invalid)
    return "step: kInvalidConfiguration differs from validate()";
  if (ctl.validation().ok == invalid) return "step: validation() differs from validate()";
  if (invalid) {
    if (o.status != Status(StatusFlag::kInvalidConfiguration))
      return "step: invalid configuration reported other flags";
    if ((o.rotor_speed.array() != Scalar(0)).any() || (o.input.array() != Scalar(0)).any())
      return "step: invalid configuration did not give zero rotor speeds";
    return nullptr;
  }
  if (!speeds_within_limits(p, o.rotor_speed)) return "step: rotor speed outside limits";
  if (!same_plant_input(quadctl::PlantInput<Scalar>{o.input, o.omega_r},
                        quadctl::rotor_speeds_to_input(p, o.rotor_speed)))
    return "step: input/omega_r are not what the rotor speeds give";

  const bool x_finite = x.is_finite();
  const bool ref_finite = ref.is_finite();
  if (o.status.has(StatusFlag::kNonFiniteState) != !x_finite)
    return "step: kNonFiniteState differs from the state's finiteness";
  if (o.status.has(StatusFlag::kNonFiniteReference) != !ref_finite)
    return "step: kNonFiniteReference differs from the reference's finiteness";
  if (o.status.is_error()) {
    if (bounded_inputs) return "step: error flag on bounded, valid inputs";
    if ((!x_finite || !ref_finite) && o.status.guard_acted())
      return "step: non-finite input reported guard flags";
    // The documented fallback: level hover thrust, zero torques.
    const Vector4<Scalar> hover(p.mass * p.gravity, Scalar(0), Scalar(0), Scalar(0));
    const quadctl::RotorCommand<Scalar> fb = quadctl::input_to_rotor_speeds(p, hover);
    if (o.requested_input != hover || o.rotor_speed != fb.speed || o.input != fb.achieved.u ||
        o.omega_r != fb.achieved.omega_r || o.collective_accel != p.gravity ||
        !o.commanded_accel.isZero(Scalar(0)))
      return "step: error flag set but output is not the documented fallback";
    return nullptr;
  }

  // No error: the output must be the law's own command, consistent with every flag.
  const quadctl::ControllerLimits<Scalar>& lim = c.limits;
  if (o.status.has(StatusFlag::kAttitudeOutOfDomain) == quadctl::roll_pitch_in_domain(x.euler))
    return "step: kAttitudeOutOfDomain differs from |phi|, |theta| < pi/2";
  // Altitude law and the floor of ũ1.
  const quadctl::BacksteppingTerms<Scalar> alt =
      quadctl::backstepping_step(c.gains.k1, c.gains.k2, Scalar(x.position.z() - ref.position.z()),
                                 Scalar(x.velocity.z() - ref.velocity.z()), ref.acceleration.z());
  const Scalar collective = p.gravity + alt.command;
  const bool floored = o.status.has(StatusFlag::kCollectiveAccelerationFloor);
  const int floor_side = side(collective, lim.min_collective_acceleration);
  if ((floor_side < 0 && !floored) || (floor_side > 0 && floored))
    return "step: kCollectiveAccelerationFloor differs from g + a_z < floor";
  if (floored ? o.collective_accel != lim.min_collective_acceleration
              : !near(o.collective_accel, collective))
    return "step: collective_accel is not the altitude law (after the floor)";
  if (!(o.collective_accel >= lim.min_collective_acceleration))
    return "step: collective_accel below its floor";
  if (!near(o.commanded_accel.z(), Scalar(o.collective_accel - p.gravity)))
    return "step: commanded_accel.z differs from collective_accel - g";
  if (!near(o.errors(0), Scalar(x.position.z() - ref.position.z())))
    return "step: e1 is not z - z_d";
  // Thrust compensation and its guard.
  const Scalar tilt_cosine = std::cos(x.euler.x()) * std::cos(x.euler.y());
  const bool cos_limited = o.status.has(StatusFlag::kTiltCompensationLimited);
  if (!Law::kCompensatesTilt && cos_limited)
    return "step: kTiltCompensationLimited from a law without tilt compensation";
  if (Law::kCompensatesTilt) {
    const int cos_side = side(tilt_cosine, lim.min_tilt_cosine);
    if ((cos_side < 0 && !cos_limited) || (cos_side > 0 && cos_limited))
      return "step: kTiltCompensationLimited differs from cos(phi) cos(theta) < min";
  }
  const Scalar used_cosine = cos_limited ? lim.min_tilt_cosine : tilt_cosine;
  if (!near(o.requested_input(0), Law::thrust(p.mass, o.collective_accel, used_cosine)))
    return "step: requested u1 is not the thrust law";
  // The rotor map acted exactly as its flags say.
  const quadctl::RotorCommand<Scalar> rm = quadctl::input_to_rotor_speeds(p, o.requested_input);
  if (rm.speed != o.rotor_speed) return "step: rotor speeds are not the rotor map's";
  if (const char* v = check_rotor_command(p, o.requested_input, rm)) return v;
  // The saturation flags in the status are exactly the rotor map's.
  const std::uint32_t saturation =
      static_cast<std::uint32_t>(StatusFlag::kThrustSaturated) |
      static_cast<std::uint32_t>(StatusFlag::kRollPitchTorqueSaturated) |
      static_cast<std::uint32_t>(StatusFlag::kYawTorqueSaturated);
  if ((o.status.bits() & saturation) != rm.status.bits())
    return "step: saturation flags differ from what the rotor map did";
  // Reference attitude: bounded by the tilt limit; yaw passes through.
  // (Relative rounding, plus the absolute rounding of subnormal arithmetic, amplified by the
  // division by ũ1 or g that gives the angle.)
  const Scalar divisor = std::min(o.collective_accel, p.gravity);
  const Scalar tilt_bound =
      lim.max_reference_tilt * (Scalar(1) + Scalar(64) * std::numeric_limits<Scalar>::epsilon()) +
      std::numeric_limits<Scalar>::min() +
      Scalar(64) * std::numeric_limits<Scalar>::denorm_min() / divisor;
  if (!(std::abs(o.reference_euler.x()) <= tilt_bound) ||
      !(std::abs(o.reference_euler.y()) <= tilt_bound))
    return "step: reference roll/pitch beyond max_reference_tilt";
  if (o.reference_euler.z() != ref.yaw || o.reference_euler_rate.z() != ref.yaw_rate ||
      o.reference_euler_accel.z() != ref.yaw_acceleration)
    return "step: reference yaw is not the trajectory's";
  const bool zero_derivatives = c.derivatives == quadctl::ReferenceDerivatives::kNone ||
                                (c.derivatives == quadctl::ReferenceDerivatives::kAnalytic &&
                                 o.status.has(StatusFlag::kReferenceTiltLimited));
  if (zero_derivatives && (!o.reference_euler_rate.template head<2>().isZero(Scalar(0)) ||
                           !o.reference_euler_accel.template head<2>().isZero(Scalar(0))))
    return "step: reference roll/pitch derivatives should be zero";
  return nullptr;
}

/// What one decoded case covered (for the property test's coverage assertions).
struct Coverage {
  std::uint32_t flags_seen = 0;  ///< union of every step's status bits
  long steps = 0;
  long nominal_steps = 0;      ///< valid configuration, no flag at all
  long unsaturated_steps = 0;  ///< no error and no rotor saturation: input == request checked
  long rotor_calls = 0;
  long round_trip_saturated = 0;  ///< realisable speeds whose inverse reported saturation
};

/// A failed property and where.
struct Failure {
  const char* property = nullptr;  ///< nullptr: everything held
  const char* component = "";
  int step = 0;
  explicit operator bool() const noexcept { return property != nullptr; }
};

/// Components run_case exercises.
enum Component : unsigned {
  kStateTransformation = 1u,
  kSmallAngle = 2u,
  kRotorMap = 4u,
  kAll = 7u,
};

template <class Scalar, class Controller>
Failure run_controller(Controller& ctl, const quadctl::PaperState<Scalar>* xs,
                       const quadctl::TrajectorySample<Scalar>* refs, const bool* bounded,
                       int steps, Coverage& cov) noexcept {
  quadctl::ControlOutput<Scalar> out;
  for (int k = 0; k < steps; ++k) {
    const quadctl::Status s = ctl.step(xs[k], refs[k], out);
    cov.flags_seen |= s.bits();
    ++cov.steps;
    if (s.ok()) ++cov.nominal_steps;
    const std::uint32_t saturation =
        static_cast<std::uint32_t>(quadctl::StatusFlag::kThrustSaturated) |
        static_cast<std::uint32_t>(quadctl::StatusFlag::kRollPitchTorqueSaturated) |
        static_cast<std::uint32_t>(quadctl::StatusFlag::kYawTorqueSaturated);
    if (!s.is_error() && (s.bits() & saturation) == 0u) ++cov.unsaturated_steps;
    if (const char* v = check_step(ctl, xs[k], refs[k], out, s, bounded[k]))
      return Failure{v, Controller::name(), k};
  }
  return Failure{};
}

/// Decodes one case from the bytes and checks every property on the selected components.
/// `max_steps` (1..4) caps the number of consecutive steps per controller.
template <class Scalar>
Failure run_case(ByteReader& r, unsigned components, Coverage& cov, int max_steps = 4) noexcept {
  const std::uint8_t profile = r.byte();
  const bool params_bounded = (profile & 1u) == 0u;
  const bool config_bounded = (profile & 2u) == 0u;
  const bool states_bounded = (profile & 4u) == 0u;
  const bool gentle = (profile & 0x60u) == 0x60u;  // one case in four
  const int cap = max_steps < 1 ? 1 : (max_steps > 4 ? 4 : max_steps);
  const int steps = 1 + (profile >> 3u) % 4 % cap;
  const quadctl::QuadrotorParameters<Scalar> params = decode_parameters<Scalar>(r, params_bounded);
  const quadctl::ControllerConfig<Scalar> config = decode_config<Scalar>(r, config_bounded);
  quadctl::PaperState<Scalar> xs[4];
  quadctl::TrajectorySample<Scalar> refs[4];
  bool bounded[4];
  for (int k = 0; k < steps; ++k) {
    // Even a fuzzed case has some bounded steps (recovery after an extreme step).
    const bool b = states_bounded || (r.byte() & 3u) == 0u;
    if (gentle && b) {
      decode_gentle<Scalar>(r, xs[k], refs[k]);
    } else {
      xs[k] = decode_state<Scalar>(r, b);
      refs[k] = decode_reference<Scalar>(r, b);
    }
    bounded[k] = b && params_bounded && config_bounded;
  }
  if ((components & kStateTransformation) != 0u) {
    quadctl::StateTransformationController<Scalar> ctl(params, config);
    if (Failure f = run_controller<Scalar>(ctl, xs, refs, bounded, steps, cov)) return f;
  }
  if ((components & kSmallAngle) != 0u) {
    quadctl::SmallAnglePdController<Scalar> ctl(params, config);
    if (Failure f = run_controller<Scalar>(ctl, xs, refs, bounded, steps, cov)) return f;
  }
  if ((components & kRotorMap) != 0u && quadctl::validate(params).ok) {
    quadctl::Vector4<Scalar> u;
    u(0) = any_value(r, Scalar(60), states_bounded);
    for (int i = 1; i < 3; ++i) u(i) = any_value(r, Scalar(3), states_bounded);
    u(3) = any_value(r, Scalar(0.3), states_bounded);
    ++cov.rotor_calls;
    const quadctl::RotorCommand<Scalar> cmd = quadctl::input_to_rotor_speeds(params, u);
    cov.flags_seen |= cmd.status.bits();
    if (const char* v = check_rotor_command(params, u, cmd)) return Failure{v, "rotor map", 0};
    quadctl::Vector4<Scalar> speed;
    for (int i = 0; i < 4; ++i) {
      const Scalar frac = static_cast<Scalar>(r.u16()) / Scalar(65535);
      speed(i) = std::min(
          params.max_rotor_speed,
          params.min_rotor_speed + frac * (params.max_rotor_speed - params.min_rotor_speed));
    }
    if (const char* v = check_rotor_round_trip(params, speed, cov.round_trip_saturated))
      return Failure{v, "rotor map round trip", 0};
  }
  return Failure{};
}

}  // namespace quadctl_fuzz
