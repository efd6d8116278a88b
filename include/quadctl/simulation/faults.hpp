/// @file
/// Seeded, deterministic fault injection for simulate(): run a controller on a plant that is not
/// its model. Parameter mismatch, external force and torque (wind, a "1 − cos" gust, a body
/// torque), linear drag, first-order motor dynamics, sensor noise and bias, and transport
/// latency; with the library's own random number generator (splitmix64 seeding xoshiro256**,
/// Marsaglia's polar method) so that a seed gives the same run everywhere.
///
/// Frame and convention block
/// - World frame E, z up; body frame B (x forward, z along the thrust); ZYX Euler angles; SI
///   units: m, s, kg, N, N m, rad, rad/s. Forces act on the centre of mass and are given in
///   E [N]; torques in B [N m] (as PlantInput::external_force / external_torque).
/// - Period k covers [t_k, t_{k+1}], t_k = k·dt (simulation/closed_loop.hpp). Inside a period
///   RK4 evaluates the plant at stage times τ ∈ [t_k, t_{k+1}] (t_k + i h, + h/2, + h for
///   sub-step i of length h).
/// - Timing of each fault:
///   - parameter mismatch (ParameterErrors, with_errors): static. The user builds the plant from
///     with_errors(nominal, errors) and the controller from the nominal parameters;
///   - wind force (world) and body torque: constant, at every stage;
///   - gust (world): F_g(τ) = ½ F_peak (1 − cos(2π (τ − t0)/T)) for τ ∈ [t0, t0 + T], else 0,
///     evaluated at every RK4 stage time τ (not held over the period);
///   - linear drag: F = −diag(c) v_world at every stage, v_world from the stage state
///     (Plant::to_euler_state(s).velocity);
///   - motor dynamics: rotor i follows Ω̇_i = (Ωc_i − Ω_i)/τ_i with τ_i = τ_up when the command
///     exceeds the speed at the start of the period, τ_down otherwise (0: ideal, Ω_i = Ωc_i).
///     The command is held over the period, so the exact solution
///     Ω_i(τ) = Ωc_i + (Ω_i(t_k) − Ωc_i) exp(−(τ − t_k)/τ_i) is used at every stage (no state is
///     integrated); the stage's PlantInput (u1..u4 and Ωr) comes from
///     rotor_speeds_to_input(plant.parameters(), Ω(τ)). The speeds are carried across periods;
///     they start at MotorDynamics::initial_speed if given, else at the first command that
///     reaches the rotors (no start-up transient);
///   - sensor noise and bias: once per period at t_k, on the EulerState the controller sees
///     (the observer's SimulationSample::state stays the true state). Twelve standard normal
///     draws per period in a fixed order (position x, y, z, velocity, Euler angles, Euler-angle
///     rates), made whenever any σ is non-zero, so a channel's noise does not depend on the σ of
///     the others;
///   - latency of N periods: the rotor speeds the controller commands at t_k drive the motors
///     over period k + N; over periods 0..N−1 (before a command N periods old exists) the first
///     command is applied, as if the vehicle had flown on it before the run (the alternatives,
///     zero speeds or a hover guess, would add a start-up transient that is not the delay's).
///   Order within period k: measure (noise, bias) → controller step → delay line → motor lag →
///   RK4 over the period with the stage forces → observer.
/// - Determinism: the generator works on 64-bit integers; the normal draws use only +, −, ×, ÷,
///   sqrt and frexp (a logarithm of the library's own, no libm log), so a seed gives the same
///   draws bit for bit on every IEEE-754 platform that does not contract a·b + c into a fused
///   multiply-add (GCC's and Clang's default on x86-64; -ffp-contract=off elsewhere).
/// - Fixed-size, no heap, every function noexcept.
#pragma once

#include "quadctl/core/math.hpp"
#include "quadctl/core/validation.hpp"
#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/vehicle/parameters.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace quadctl {

// ---------------------------------------------------------------------------------------------
// Parameter mismatch.
// ---------------------------------------------------------------------------------------------

/// Relative errors of the plant's parameters against the controller's (dimensionless; each
/// > −1): the plant gets value·(1 + error). Zero: no error.
template <class Scalar>
struct ParameterErrors {
  Scalar mass = Scalar(0);  ///< F: plant mass (1 + F)·m
  /// Per-axis inertia errors: (1 + e_x) I_xx, (1 + e_y) I_yy, (1 + e_z) I_zz.
  Vector3<Scalar> inertia = Vector3<Scalar>::Zero();
  Scalar thrust_factor = Scalar(0);  ///< (1 + e) b
  Scalar drag_factor = Scalar(0);    ///< (1 + e) d
  Scalar arm_length = Scalar(0);     ///< (1 + e) l
};

/// Checks that every error is finite and > −1 (a perturbed value stays positive).
template <class Scalar>
Validation validate(const ParameterErrors<Scalar>& e) noexcept {
  const auto ok = [](Scalar v) { return is_finite(v) && v > Scalar(-1); };
  if (!ok(e.mass)) return Validation::fail("mass", "must be finite and > -1");
  if (!ok(e.inertia.x()) || !ok(e.inertia.y()) || !ok(e.inertia.z()))
    return Validation::fail("inertia", "each axis must be finite and > -1");
  if (!ok(e.thrust_factor)) return Validation::fail("thrust_factor", "must be finite and > -1");
  if (!ok(e.drag_factor)) return Validation::fail("drag_factor", "must be finite and > -1");
  if (!ok(e.arm_length)) return Validation::fail("arm_length", "must be finite and > -1");
  return Validation::pass();
}

/// The parameters with the relative errors applied (mass, inertia, thrust and drag factors, arm
/// length); every other field (gravity, rotor inertia, rotor limits) is kept. Build the plant
/// from the result and the controller from `p`; check the result with validate().
template <class Scalar>
QuadrotorParameters<Scalar> with_errors(const QuadrotorParameters<Scalar>& p,
                                        const ParameterErrors<Scalar>& e) noexcept {
  QuadrotorParameters<Scalar> out = p;
  out.mass = p.mass * (Scalar(1) + e.mass);
  out.inertia_xx = p.inertia_xx * (Scalar(1) + e.inertia.x());
  out.inertia_yy = p.inertia_yy * (Scalar(1) + e.inertia.y());
  out.inertia_zz = p.inertia_zz * (Scalar(1) + e.inertia.z());
  out.thrust_factor = p.thrust_factor * (Scalar(1) + e.thrust_factor);
  out.drag_factor = p.drag_factor * (Scalar(1) + e.drag_factor);
  out.arm_length = p.arm_length * (Scalar(1) + e.arm_length);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Fault configuration.
// ---------------------------------------------------------------------------------------------

/// External force and torque: constant wind, one "1 − cos" gust, constant body torque.
template <class Scalar>
struct ExternalDisturbance {
  /// Constant wind force, world frame [N].
  Vector3<Scalar> wind_force = Vector3<Scalar>::Zero();
  /// Peak force F_peak of the gust, world frame [N] (zero: no gust).
  Vector3<Scalar> gust_peak_force = Vector3<Scalar>::Zero();
  /// Gust start t0 [s].
  Scalar gust_start = Scalar(0);
  /// Gust duration T [s]; must be > 0 when gust_peak_force is non-zero.
  Scalar gust_duration = Scalar(0);
  /// Constant torque about the centre of mass, body frame [N m].
  Vector3<Scalar> body_torque = Vector3<Scalar>::Zero();
};

/// First-order motor dynamics with separate up and down time constants.
template <class Scalar>
struct MotorDynamics {
  /// τ_up [s]: used while the command exceeds the rotor's speed (0: ideal).
  Scalar time_constant_up = Scalar(0);
  /// τ_down [s]: used while the command is at or below the rotor's speed (0: ideal).
  Scalar time_constant_down = Scalar(0);
  /// When true the rotors start at initial_speed; otherwise at the first command that reaches
  /// them. Ignored when both time constants are 0.
  bool use_initial_speed = false;
  /// Rotor speeds at t = 0 [rad/s] (magnitudes, ≥ 0), "+" layout order of vehicle/rotor_map.hpp.
  Vector4<Scalar> initial_speed = Vector4<Scalar>::Zero();
};

/// Gaussian noise and constant bias on the EulerState the controller sees. σ and biases are
/// per axis (x, y, z for position and velocity in E; φ, θ, ψ for the angles and their rates).
template <class Scalar>
struct SensorNoise {
  Vector3<Scalar> position_sigma = Vector3<Scalar>::Zero();    ///< σ [m]
  Vector3<Scalar> velocity_sigma = Vector3<Scalar>::Zero();    ///< σ [m/s]
  Vector3<Scalar> euler_sigma = Vector3<Scalar>::Zero();       ///< σ [rad]
  Vector3<Scalar> euler_rate_sigma = Vector3<Scalar>::Zero();  ///< σ [rad/s]
  Vector3<Scalar> position_bias = Vector3<Scalar>::Zero();     ///< [m]
  Vector3<Scalar> velocity_bias = Vector3<Scalar>::Zero();     ///< [m/s]
  Vector3<Scalar> euler_bias = Vector3<Scalar>::Zero();        ///< [rad]
  Vector3<Scalar> euler_rate_bias = Vector3<Scalar>::Zero();   ///< [rad/s]
  /// Seed of the generator (any value; the same seed gives the same draws).
  std::uint64_t seed = 0;
};

/// Largest latency simulate() holds (the capacity of its delay line) [control periods].
inline constexpr int kMaxLatencyPeriods = 32;

/// Every fault simulate() can inject; each field's default is "no fault".
template <class Scalar>
struct FaultConfig {
  ExternalDisturbance<Scalar> disturbance;
  /// Linear drag coefficients c per world axis [N s/m] (≥ 0): F_drag = −diag(c) v_world.
  Vector3<Scalar> linear_drag = Vector3<Scalar>::Zero();
  MotorDynamics<Scalar> motors;
  SensorNoise<Scalar> sensor;
  /// Transport delay from the controller to the rotors [control periods], 0..kMaxLatencyPeriods.
  int latency_periods = 0;
};

using FaultConfigd = FaultConfig<double>;
using FaultConfigf = FaultConfig<float>;

/// Checks every field; reports the first wrong one ("disturbance.gust_duration", ...).
template <class Scalar>
Validation validate(const FaultConfig<Scalar>& f) noexcept {
  const auto non_negative = [](const auto& v) {
    return all_finite(v) && (v.array() >= Scalar(0)).all();
  };
  const ExternalDisturbance<Scalar>& d = f.disturbance;
  if (!all_finite(d.wind_force))
    return Validation::fail("disturbance.wind_force", "must be finite");
  if (!all_finite(d.gust_peak_force))
    return Validation::fail("disturbance.gust_peak_force", "must be finite");
  if (!is_finite(d.gust_start)) return Validation::fail("disturbance.gust_start", "must be finite");
  if (!is_finite(d.gust_duration) || d.gust_duration < Scalar(0))
    return Validation::fail("disturbance.gust_duration", "must be finite and non-negative");
  if (!d.gust_peak_force.isZero(Scalar(0)) && !(d.gust_duration > Scalar(0)))
    return Validation::fail("disturbance.gust_duration", "must be positive when a gust is set");
  if (!all_finite(d.body_torque))
    return Validation::fail("disturbance.body_torque", "must be finite");
  if (!non_negative(f.linear_drag))
    return Validation::fail("linear_drag", "must be finite and non-negative");
  const MotorDynamics<Scalar>& m = f.motors;
  if (!is_finite(m.time_constant_up) || m.time_constant_up < Scalar(0))
    return Validation::fail("motors.time_constant_up", "must be finite and non-negative");
  if (!is_finite(m.time_constant_down) || m.time_constant_down < Scalar(0))
    return Validation::fail("motors.time_constant_down", "must be finite and non-negative");
  if (m.use_initial_speed && !non_negative(m.initial_speed))
    return Validation::fail("motors.initial_speed", "must be finite and non-negative");
  const SensorNoise<Scalar>& s = f.sensor;
  if (!non_negative(s.position_sigma))
    return Validation::fail("sensor.position_sigma", "must be finite and non-negative");
  if (!non_negative(s.velocity_sigma))
    return Validation::fail("sensor.velocity_sigma", "must be finite and non-negative");
  if (!non_negative(s.euler_sigma))
    return Validation::fail("sensor.euler_sigma", "must be finite and non-negative");
  if (!non_negative(s.euler_rate_sigma))
    return Validation::fail("sensor.euler_rate_sigma", "must be finite and non-negative");
  if (!all_finite(s.position_bias))
    return Validation::fail("sensor.position_bias", "must be finite");
  if (!all_finite(s.velocity_bias))
    return Validation::fail("sensor.velocity_bias", "must be finite");
  if (!all_finite(s.euler_bias)) return Validation::fail("sensor.euler_bias", "must be finite");
  if (!all_finite(s.euler_rate_bias))
    return Validation::fail("sensor.euler_rate_bias", "must be finite");
  if (f.latency_periods < 0 || f.latency_periods > kMaxLatencyPeriods)
    return Validation::fail("latency_periods", "must lie in [0, kMaxLatencyPeriods = 32]");
  return Validation::pass();
}

// ---------------------------------------------------------------------------------------------
// External force and drag.
// ---------------------------------------------------------------------------------------------

/// The gust force at time t, world frame [N]: ½ F_peak (1 − cos(2π (t − t0)/T)) on [t0, t0 + T],
/// zero elsewhere and when no gust is set.
template <class Scalar>
Vector3<Scalar> gust_force(const ExternalDisturbance<Scalar>& d, Scalar t) noexcept {
  const Scalar elapsed = t - d.gust_start;
  if (!(d.gust_duration > Scalar(0)) || !(elapsed >= Scalar(0)) || !(elapsed <= d.gust_duration))
    return Vector3<Scalar>::Zero();
  const Scalar phase = Scalar(2) * pi<Scalar>() * (elapsed / d.gust_duration);
  return (Scalar(0.5) * (Scalar(1) - std::cos(phase))) * d.gust_peak_force;
}

/// Wind plus gust at time t, world frame [N].
template <class Scalar>
Vector3<Scalar> disturbance_force(const ExternalDisturbance<Scalar>& d, Scalar t) noexcept {
  return d.wind_force + gust_force(d, t);
}

/// Linear drag −diag(c) v, world frame [N]; c [N s/m], v the world velocity [m/s].
template <class Scalar>
Vector3<Scalar> linear_drag_force(const Vector3<Scalar>& c, const Vector3<Scalar>& v) noexcept {
  return -c.cwiseProduct(v);
}

// ---------------------------------------------------------------------------------------------
// Motor dynamics and latency.
// ---------------------------------------------------------------------------------------------

/// First-order rotor lag, solved exactly for a command held over a period (see the convention
/// block). Use: begin_period(command), speed_at(τ − t_k) at any time in the period,
/// end_period(dt).
template <class Scalar>
class MotorLag {
 public:
  explicit MotorLag(const MotorDynamics<Scalar>& m) noexcept : config_(m) {}

  /// False when both time constants are 0 (the rotors follow the command at once).
  bool enabled() const noexcept {
    return config_.time_constant_up > Scalar(0) || config_.time_constant_down > Scalar(0);
  }

  /// Starts a period with `command` [rad/s] held over it. On the first call the speeds start at
  /// initial_speed (when use_initial_speed) or at `command`.
  void begin_period(const Vector4<Scalar>& command) noexcept {
    if (!started_) {
      speed_ = config_.use_initial_speed ? config_.initial_speed : command;
      started_ = true;
    }
    command_ = command;
    for (int i = 0; i < 4; ++i) {
      tau_(i) = command(i) > speed_(i) ? config_.time_constant_up : config_.time_constant_down;
    }
  }

  /// Rotor speeds `elapsed` [s] after the start of the period: Ωc + (Ω0 − Ωc) exp(−elapsed/τ_i)
  /// per rotor, Ωc where τ_i = 0 [rad/s].
  Vector4<Scalar> speed_at(Scalar elapsed) const noexcept {
    Vector4<Scalar> out;
    for (int i = 0; i < 4; ++i) {
      out(i) = tau_(i) > Scalar(0)
                   ? command_(i) + (speed_(i) - command_(i)) * std::exp(-elapsed / tau_(i))
                   : command_(i);
    }
    return out;
  }

  /// Ends a period of length dt [s]: the speeds become speed_at(dt).
  void end_period(Scalar dt) noexcept { speed_ = speed_at(dt); }

  /// Rotor speeds at the start of the current period (after end_period: at its end) [rad/s].
  const Vector4<Scalar>& speed() const noexcept { return speed_; }

 private:
  MotorDynamics<Scalar> config_;
  Vector4<Scalar> speed_ = Vector4<Scalar>::Zero();    ///< Ω(t_k) [rad/s]
  Vector4<Scalar> command_ = Vector4<Scalar>::Zero();  ///< Ωc held over the period [rad/s]
  Vector4<Scalar> tau_ = Vector4<Scalar>::Zero();      ///< τ_i of this period [s]
  bool started_ = false;
};

/// Transport delay of N control periods (0 ≤ N ≤ kMaxLatencyPeriods; N is clamped to that range)
/// in a fixed-capacity ring buffer.
template <class Scalar>
class CommandDelay {
 public:
  explicit CommandDelay(int periods) noexcept
      : delay_(periods < 0 ? 0 : (periods > kMaxLatencyPeriods ? kMaxLatencyPeriods : periods)) {}

  /// Stores the command of this period and returns the one that reaches the rotors now: the
  /// command pushed N calls ago, or the first command while fewer than N + 1 have been pushed.
  Vector4<Scalar> push(const Vector4<Scalar>& command) noexcept {
    const std::int64_t ring = delay_ + 1;
    slots_[static_cast<std::size_t>(count_ % ring)] = command;
    // Slot 0 keeps the first command until call N + 1 overwrites it.
    const std::int64_t read = count_ >= delay_ ? (count_ - delay_) % ring : 0;
    ++count_;
    return slots_[static_cast<std::size_t>(read)];
  }

  int periods() const noexcept { return static_cast<int>(delay_); }

 private:
  std::array<Vector4<Scalar>, kMaxLatencyPeriods + 1> slots_{};
  std::int64_t delay_;
  std::int64_t count_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Random numbers.
// ---------------------------------------------------------------------------------------------

/// One step of splitmix64 (Steele, Lea & Flood 2014; Vigna's public-domain reference): advances
/// `state` by the golden-ratio increment and returns its mixed value.
constexpr std::uint64_t splitmix64_next(std::uint64_t& state) noexcept {
  state += 0x9e3779b97f4a7c15ULL;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// xoshiro256** 1.0 (Blackman & Vigna 2018, public-domain reference): 256 bits of state, period
/// 2^256 − 1, 64-bit outputs.
class Xoshiro256StarStar {
 public:
  /// Seeds the state with four splitmix64 outputs of `seed` (never all zero).
  explicit constexpr Xoshiro256StarStar(std::uint64_t seed) noexcept {
    std::uint64_t sm = seed;
    for (std::uint64_t& word : s_) word = splitmix64_next(sm);
  }
  /// Starts from a raw state (for reference vectors). An all-zero state, which would give zeros
  /// forever, is replaced by the state of seed 0.
  constexpr Xoshiro256StarStar(std::uint64_t s0, std::uint64_t s1, std::uint64_t s2,
                               std::uint64_t s3) noexcept
      : s_{s0, s1, s2, s3} {
    if ((s0 | s1 | s2 | s3) == 0) *this = Xoshiro256StarStar(std::uint64_t{0});
  }

  constexpr std::uint64_t next() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << k) | (x >> (64 - k));
  }
  std::uint64_t s_[4] = {0, 0, 0, 0};
};

namespace detail {

/// Natural logarithm of x ∈ (0, 1] (x > 0, finite) from IEEE operations and frexp only:
/// x = m 2^e with m ∈ [√½, √2), ln x = e ln 2 + 2 atanh(f), f = (m − 1)/(m + 1), |f| ≤ 0.1716,
/// atanh by its series to f^21 (the next term is below 2^-53 of the sum). Within a few ulp of
/// std::log, and the same bits on every IEEE-754 platform (no libm).
template <class Scalar>
Scalar portable_log(Scalar x) noexcept {
  int e = 0;
  Scalar m = std::frexp(x, &e);  // m ∈ [0.5, 1)
  if (m < Scalar(0.70710678118654752440L)) {
    m = Scalar(2) * m;
    --e;
  }
  const Scalar f = (m - Scalar(1)) / (m + Scalar(1));
  const Scalar f2 = f * f;
  Scalar p = Scalar(1) / Scalar(21);
  for (int n = 9; n >= 0; --n) p = p * f2 + Scalar(1) / static_cast<Scalar>(2 * n + 1);
  return static_cast<Scalar>(e) * Scalar(0.693147180559945309417232121458176568L) +
         Scalar(2) * f * p;
}

}  // namespace detail

/// Standard normal draws: Marsaglia's polar method on uniform draws in [−1, 1) made from the top
/// `digits` bits of xoshiro256** (exact, no rounding), with the library's own logarithm.
template <class Scalar>
class GaussianGenerator {
 public:
  explicit GaussianGenerator(std::uint64_t seed) noexcept : rng_(seed) {}

  /// Uniform in [−1, 1) on the grid of 2^(1 − digits) (53 bits for double, 24 for float).
  Scalar uniform_symmetric() noexcept {
    constexpr int kDigits = std::numeric_limits<Scalar>::digits;
    // 2^(1 − digits), exact: the reciprocal of a power of two.
    constexpr Scalar kStep = Scalar(1) / static_cast<Scalar>(std::uint64_t{1} << (kDigits - 1));
    const std::uint64_t k = rng_.next() >> (64 - kDigits);
    return static_cast<Scalar>(k) * kStep - Scalar(1);
  }

  /// One draw of N(0, 1). Pairs (u, v) outside the unit disc are rejected (probability
  /// 1 − π/4 each); the second normal of an accepted pair is kept for the next call.
  Scalar next() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    Scalar u;
    Scalar v;
    Scalar s;
    do {
      u = uniform_symmetric();
      v = uniform_symmetric();
      s = u * u + v * v;
    } while (!(s > Scalar(0) && s < Scalar(1)));
    const Scalar factor = std::sqrt(Scalar(-2) * detail::portable_log(s) / s);
    spare_ = v * factor;
    has_spare_ = true;
    return u * factor;
  }

 private:
  Xoshiro256StarStar rng_;
  Scalar spare_ = Scalar(0);
  bool has_spare_ = false;
};

/// Sensor noise and bias on the Euler state (see the convention block for the draw order).
template <class Scalar>
class SensorCorruption {
 public:
  explicit SensorCorruption(const SensorNoise<Scalar>& c) noexcept
      : config_(c),
        gauss_(c.seed),
        noisy_(!c.position_sigma.isZero(Scalar(0)) || !c.velocity_sigma.isZero(Scalar(0)) ||
               !c.euler_sigma.isZero(Scalar(0)) || !c.euler_rate_sigma.isZero(Scalar(0))),
        biased_(!c.position_bias.isZero(Scalar(0)) || !c.velocity_bias.isZero(Scalar(0)) ||
                !c.euler_bias.isZero(Scalar(0)) || !c.euler_rate_bias.isZero(Scalar(0))) {}

  /// False when every σ and bias is zero (apply() then returns its input unchanged).
  bool active() const noexcept { return noisy_ || biased_; }

  /// What the sensors report for the true state: truth + bias + σ ∘ n, n ~ N(0, I) (12 draws
  /// when any σ is non-zero). Angles are not wrapped.
  EulerState<Scalar> apply(const EulerState<Scalar>& truth) noexcept {
    if (!active()) return truth;
    EulerState<Scalar> out = truth;
    out.position += config_.position_bias;
    out.velocity += config_.velocity_bias;
    out.euler += config_.euler_bias;
    out.euler_rate += config_.euler_rate_bias;
    if (noisy_) {
      out.position += config_.position_sigma.cwiseProduct(draw3());
      out.velocity += config_.velocity_sigma.cwiseProduct(draw3());
      out.euler += config_.euler_sigma.cwiseProduct(draw3());
      out.euler_rate += config_.euler_rate_sigma.cwiseProduct(draw3());
    }
    return out;
  }

 private:
  Vector3<Scalar> draw3() noexcept {
    Vector3<Scalar> n;
    n.x() = gauss_.next();
    n.y() = gauss_.next();
    n.z() = gauss_.next();
    return n;
  }

  SensorNoise<Scalar> config_;
  GaussianGenerator<Scalar> gauss_;
  bool noisy_;
  bool biased_;
};

}  // namespace quadctl
