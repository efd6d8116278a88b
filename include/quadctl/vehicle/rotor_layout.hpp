/// @file
/// General N-rotor geometry: rotor positions, spin directions, thrust and drag factors and
/// speed limits; the effectiveness matrix E; the "+", X and hexarotor X presets.
///
/// Frame and convention block
/// - Body frame FLU: x forward, y left, z up (along the rotor axes, up when level); origin at
///   the centre of mass. SI units: m, s, N, N m, rad/s.
/// - Rotor i (1-based in the text, 0-based in code) sits at (x_i, y_i, ·) [m]; its thrust is
///   b_i Ω_i² along body +z, Ω_i ≥ 0 its speed magnitude [rad/s], b_i its thrust factor
///   [N s²]. The thrust gives the torque r_i × (0, 0, b_i Ω_i²) = (y_i, −x_i, 0) b_i Ω_i².
/// - spin_i = +1: the rotor turns about body +z (counter-clockwise seen from above);
///   −1: about −z (clockwise). Its drag pushes the body the other way: the yaw reaction
///   torque is −spin_i d_i Ω_i² about +z, d_i its drag factor [N m s²].
///   Check against vehicle/rotor_map.hpp: there rotors 1 and 3 turn about −z (spin −1), so they
///   give +d Ω², rotors 2 and 4 −d Ω², i.e. u4 = d (Ω1² − Ω2² + Ω3² − Ω4²).
/// - Inputs (u1, u2, u3, u4) = (collective thrust along +z [N], torques about body +x, +y,
///   +z [N m]) = E · (Ω1², …, ΩN²), with column i of E equal to
///   (b_i, y_i b_i, −x_i b_i, −spin_i d_i).
/// - Ωr = Σ spin_i Ω_i, the signed sum of the rotor speeds about body +z [rad/s]; the rotors'
///   angular momentum is J Ωr e_z (J: rotor inertia, equal rotors).
/// - Presets (all from QuadrotorParameters: arm length l, b, d, the speed limits):
///   plus_layout: the library's "+" (docs/conventions.md C5), exactly vehicle/rotor_map.hpp;
///   x_layout: quadrotor X in PX4's numbering; hexarotor_layout: hexarotor X in PX4's
///   numbering. PX4 documents its airframes in FRD (y right, z down) with the spin seen from
///   above; here they are converted to FLU (y_FLU = −y_FRD), the spin sense unchanged.
#pragma once

#include "quadctl/core/math.hpp"
#include "quadctl/core/validation.hpp"
#include "quadctl/vehicle/parameters.hpp"
#include "quadctl/vehicle/rotor_map.hpp"

#include <array>
#include <cmath>
#include <limits>

namespace quadctl {

/// One value per rotor (speeds [rad/s], squared speeds [rad²/s²], ...).
template <class Scalar, int N>
using RotorVector = Eigen::Matrix<Scalar, N, 1>;

/// Geometry and limits of one rotor (see the convention block).
template <class Scalar>
struct RotorGeometry {
  /// Position of the rotor axis along body x (forward) [m].
  Scalar x = Scalar(0);
  /// Position of the rotor axis along body y (left) [m].
  Scalar y = Scalar(0);
  /// +1: turns about body +z (counter-clockwise seen from above); −1: about −z.
  Scalar spin = Scalar(1);
  /// Thrust factor b_i, thrust = b_i Ω_i² along body +z [N s²].
  Scalar thrust_factor = Scalar(0);
  /// Drag factor d_i, yaw reaction torque = −spin_i d_i Ω_i² about body +z [N m s²].
  Scalar drag_factor = Scalar(0);
  /// Lowest speed the ESC holds when armed [rad/s].
  Scalar min_speed = Scalar(0);
  /// Highest speed [rad/s].
  Scalar max_speed = Scalar(0);
};

/// N rotors in the body frame FLU. Invariants (validate()): see there.
template <class Scalar, int N>
struct RotorLayout {
  static_assert(N >= 4, "a rotor layout needs at least four rotors to control u1..u4");
  static constexpr int kRotors = N;

  /// The rotors, in the layout's numbering (rotor i + 1 is rotor[i]).
  std::array<RotorGeometry<Scalar>, static_cast<std::size_t>(N)> rotor{};

  /// Rotor i (0-based).
  const RotorGeometry<Scalar>& at(int i) const noexcept {
    return rotor[static_cast<std::size_t>(i)];
  }

  /// Effectiveness matrix E (4 × N): (u1, u2, u3, u4) [N, N m] = E · (Ω1², …, ΩN²);
  /// column i = (b_i, y_i b_i, −x_i b_i, −spin_i d_i).
  Eigen::Matrix<Scalar, 4, N> effectiveness() const noexcept {
    Eigen::Matrix<Scalar, 4, N> e;
    for (int i = 0; i < N; ++i) {
      const RotorGeometry<Scalar>& r = at(i);
      e(0, i) = r.thrust_factor;
      e(1, i) = r.y * r.thrust_factor;
      e(2, i) = -r.x * r.thrust_factor;
      e(3, i) = -r.spin * r.drag_factor;
    }
    return e;
  }
  /// Spin directions (+1 about body +z, −1 about −z).
  RotorVector<Scalar, N> spin() const noexcept {
    RotorVector<Scalar, N> v;
    for (int i = 0; i < N; ++i) v(i) = at(i).spin;
    return v;
  }
  /// Lowest rotor speeds [rad/s].
  RotorVector<Scalar, N> min_speed() const noexcept {
    RotorVector<Scalar, N> v;
    for (int i = 0; i < N; ++i) v(i) = at(i).min_speed;
    return v;
  }
  /// Highest rotor speeds [rad/s].
  RotorVector<Scalar, N> max_speed() const noexcept {
    RotorVector<Scalar, N> v;
    for (int i = 0; i < N; ++i) v(i) = at(i).max_speed;
    return v;
  }
};

template <class Scalar>
using QuadRotorLayout = RotorLayout<Scalar, 4>;
template <class Scalar>
using HexRotorLayout = RotorLayout<Scalar, 6>;

/// Checks every rotor; reports the first field that is wrong. The effectiveness matrix must
/// also have full rank 4 and be well conditioned: RotorAllocator checks that (its
/// validation()), since it needs the decompositions anyway.
template <class Scalar, int N>
Validation validate(const RotorLayout<Scalar, N>& layout) noexcept {
  const Scalar normal = std::numeric_limits<Scalar>::min();
  for (int i = 0; i < N; ++i) {
    const RotorGeometry<Scalar>& r = layout.at(i);
    if (!is_finite(r.x) || !is_finite(r.y))
      return Validation::fail("rotor.x/y", "rotor positions must be finite");
    if (!(r.spin == Scalar(1) || r.spin == Scalar(-1)))
      return Validation::fail("rotor.spin", "must be +1 (about body +z) or -1 (about -z)");
    if (!is_positive_finite(r.thrust_factor) || !(r.thrust_factor >= normal))
      return Validation::fail("rotor.thrust_factor", "must be positive, finite and normal");
    if (!is_positive_finite(r.drag_factor) || !(r.drag_factor >= normal))
      return Validation::fail("rotor.drag_factor", "must be positive, finite and normal");
    if (!is_finite(r.min_speed) || r.min_speed < Scalar(0))
      return Validation::fail("rotor.min_speed", "must be finite and non-negative");
    if (!is_positive_finite(r.max_speed) || !(r.min_speed < r.max_speed))
      return Validation::fail("rotor.max_speed", "must be finite and exceed min_speed");
    // The allocation works in squared speeds (see vehicle/rotor_allocation.hpp): Ω_max² and
    // Ω_min² must be normal numbers or zero, and every wrench term at Ω_max² finite, even
    // summed over all rotors.
    const Scalar hi = r.max_speed * r.max_speed;
    const Scalar lo = r.min_speed * r.min_speed;
    if (!(hi >= normal) || !is_finite(Scalar(N) * hi))
      return Validation::fail("rotor.max_speed", "max_speed^2 must be normal and finite");
    if (r.min_speed > Scalar(0) && !(lo >= normal))
      return Validation::fail("rotor.min_speed", "min_speed^2 must be 0 or a normal number");
    const Scalar arm = std::max(std::abs(r.x), std::abs(r.y));
    if (!is_finite(Scalar(N) * r.thrust_factor * hi) ||
        !is_finite(Scalar(N) * arm * r.thrust_factor * hi) ||
        !is_finite(Scalar(N) * r.drag_factor * hi))
      return Validation::fail("rotor.max_speed", "a wrench term at max_speed overflows");
  }
  return Validation::pass();
}

/// Rotor speeds [rad/s] → (u1..u4) = E Ω² [N, N m] and Ωr = Σ spin_i Ω_i [rad/s].
template <class Scalar, int N>
PlantInput<Scalar> rotor_speeds_to_input(const RotorLayout<Scalar, N>& layout,
                                         const RotorVector<Scalar, N>& speed) noexcept {
  PlantInput<Scalar> in;
  in.u = layout.effectiveness() * speed.cwiseProduct(speed);
  in.omega_r = layout.spin().dot(speed);
  return in;
}

/// Ωr = Σ spin_i Ω_i: the signed sum of the rotor speeds about body +z [rad/s], for measured
/// or commanded speeds. For plus_layout it is −Ω1 + Ω2 − Ω3 + Ω4, as in vehicle/rotor_map.hpp.
template <class Scalar, int N>
Scalar residual_rotor_speed(const RotorLayout<Scalar, N>& layout,
                            const RotorVector<Scalar, N>& speed) noexcept {
  return layout.spin().dot(speed);
}

namespace detail {

template <class Scalar>
RotorGeometry<Scalar> make_rotor(const QuadrotorParameters<Scalar>& p, Scalar x, Scalar y,
                                 Scalar spin) noexcept {
  RotorGeometry<Scalar> r;
  r.x = x;
  r.y = y;
  r.spin = spin;
  r.thrust_factor = p.thrust_factor;
  r.drag_factor = p.drag_factor;
  r.min_speed = p.min_rotor_speed;
  r.max_speed = p.max_rotor_speed;
  return r;
}

}  // namespace detail

/// The library's "+" layout (docs/conventions.md C5, vehicle/rotor_map.hpp), seen from above
/// (+x up the page, +y to the left):
///
///              +x (forward)
///             (4) CCW
///              |
///   +y (1) CW -+- (3) CW
///              |
///             (2) CCW
///
/// | rotor | position (x, y) | spin |
/// |---|---|---|
/// | 1 | (0, +l)  | −1 (clockwise) |
/// | 2 | (−l, 0)  | +1 (counter-clockwise) |
/// | 3 | (0, −l)  | −1 |
/// | 4 | (+l, 0)  | +1 |
///
/// Its E Ω² is rotor_speeds_to_input(params, Ω) of vehicle/rotor_map.hpp (to rounding: the
/// same products, summed in another order), its Ωr the same −Ω1 + Ω2 − Ω3 + Ω4.
template <class Scalar>
RotorLayout<Scalar, 4> plus_layout(const QuadrotorParameters<Scalar>& p) noexcept {
  const Scalar l = p.arm_length;
  RotorLayout<Scalar, 4> layout;
  layout.rotor[0] = detail::make_rotor(p, Scalar(0), l, Scalar(-1));
  layout.rotor[1] = detail::make_rotor(p, -l, Scalar(0), Scalar(1));
  layout.rotor[2] = detail::make_rotor(p, Scalar(0), -l, Scalar(-1));
  layout.rotor[3] = detail::make_rotor(p, l, Scalar(0), Scalar(1));
  return layout;
}

/// Quadrotor X in PX4's numbering ("Generic Quadrotor X"): rotors on the diagonals at arm
/// length l, i.e. at (±l/√2, ±l/√2); rotors 1 and 2 turn counter-clockwise seen from above,
/// 3 and 4 clockwise. Seen from above, forward up:
///
///        (3) CW     (1) CCW     front left, front right
///              \   /             (+x up the page, +y to the left)
///                +
///              /   \             rear left, rear right
///        (2) CCW    (4) CW
///
/// | rotor | where | position (x, y) FLU | spin |
/// |---|---|---|---|
/// | 1 | front right | (+l/√2, −l/√2) | +1 (counter-clockwise) |
/// | 2 | rear left   | (−l/√2, +l/√2) | +1 |
/// | 3 | front left  | (+l/√2, +l/√2) | −1 (clockwise) |
/// | 4 | rear right  | (−l/√2, −l/√2) | −1 |
template <class Scalar>
RotorLayout<Scalar, 4> x_layout(const QuadrotorParameters<Scalar>& p) noexcept {
  const Scalar a = p.arm_length * Scalar(0.707106781186547524400844362104849039L);
  RotorLayout<Scalar, 4> layout;
  layout.rotor[0] = detail::make_rotor(p, a, -a, Scalar(1));
  layout.rotor[1] = detail::make_rotor(p, -a, a, Scalar(1));
  layout.rotor[2] = detail::make_rotor(p, a, a, Scalar(-1));
  layout.rotor[3] = detail::make_rotor(p, -a, -a, Scalar(-1));
  return layout;
}

/// Hexarotor X in PX4's numbering ("Generic Hexarotor X"): six rotors at arm length l, 60°
/// apart, with the forward direction between rotors 3 and 5 (arms at ±30°, ±90°, ±150° from
/// +x); spins alternate around the frame. Seen from above, forward up:
///
///          (3) CW     (5) CCW         front-left (30°)   front-right (−30°)
///   (2) CCW     +     (1) CW          mid-left (90°)     mid-right (−90°)
///          (6) CW     (4) CCW         rear-left (150°)   rear-right (−150°)
///
/// | rotor | where | position (x, y) FLU | spin |
/// |---|---|---|---|
/// | 1 | mid right   | (0, −l)             | −1 (clockwise) |
/// | 2 | mid left    | (0, +l)             | +1 (counter-clockwise) |
/// | 3 | front left  | (+l √3/2, +l/2)     | −1 |
/// | 4 | rear right  | (−l √3/2, −l/2)     | +1 |
/// | 5 | front right | (+l √3/2, −l/2)     | +1 |
/// | 6 | rear left   | (−l √3/2, +l/2)     | −1 |
template <class Scalar>
RotorLayout<Scalar, 6> hexarotor_layout(const QuadrotorParameters<Scalar>& p) noexcept {
  const Scalar l = p.arm_length;
  const Scalar c = l * Scalar(0.866025403784438646763723170752936183L);  // l cos 30°
  const Scalar s = l * Scalar(0.5);                                      // l sin 30°
  RotorLayout<Scalar, 6> layout;
  layout.rotor[0] = detail::make_rotor(p, Scalar(0), -l, Scalar(-1));
  layout.rotor[1] = detail::make_rotor(p, Scalar(0), l, Scalar(1));
  layout.rotor[2] = detail::make_rotor(p, c, s, Scalar(-1));
  layout.rotor[3] = detail::make_rotor(p, -c, -s, Scalar(1));
  layout.rotor[4] = detail::make_rotor(p, c, -s, Scalar(1));
  layout.rotor[5] = detail::make_rotor(p, -c, s, Scalar(-1));
  return layout;
}

/// The quadrotor frames with a preset: the library's "+" (plus_layout) and PX4's X (x_layout).
enum class QuadrotorFrame {
  kPlus,  ///< plus_layout
  kX,     ///< x_layout
};

constexpr const char* to_string(QuadrotorFrame f) noexcept {
  return f == QuadrotorFrame::kX ? "x" : "plus";
}

/// The preset layout of a frame: plus_layout(p) or x_layout(p).
template <class Scalar>
RotorLayout<Scalar, 4> quadrotor_layout(const QuadrotorParameters<Scalar>& p,
                                        QuadrotorFrame frame) noexcept {
  return frame == QuadrotorFrame::kX ? x_layout(p) : plus_layout(p);
}

}  // namespace quadctl
