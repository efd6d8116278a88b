/// @file
/// Control allocation for a general N-rotor layout: (u1, u2, u3, u4) → rotor speeds within
/// their limits, with the saturation priorities of vehicle/rotor_map.hpp.
///
/// Frame and convention block
/// - Body frame FLU, rotor geometry, spins and E as in vehicle/rotor_layout.hpp:
///   u = (u1, u2, u3, u4) = (thrust along body +z [N], torques about body +x, +y, +z [N m])
///   = E s, with s = (Ω1², …, ΩN²) [rad²/s²] the squared rotor speeds, each s_i within
///   [Ω_min,i², Ω_max,i²] (the box B).
/// - Everything is computed in squared speeds, where the map is linear. The wrenches the
///   rotors can give form the zonotope E B: centre c = E (lo + hi)/2, one generator
///   g_i = E_i (hi_i − lo_i)/2 per rotor (lo, hi: the squared speed limits).
///
/// Priorities (the contract of input_to_rotor_speeds in vehicle/rotor_map.hpp, for any N):
/// 1. Roll/pitch torque (u2, u3) is kept whenever some thrust and yaw torque make it
///    realisable, i.e. when it lies in the projection of E B onto (u2, u3); beyond that it is
///    scaled towards zero, direction kept exactly, to the boundary of that projection
///    (kRollPitchTorqueSaturated).
/// 2. The collective thrust u1 is kept if the rotors give it beside that roll/pitch torque,
///    otherwise clamped to the nearest thrust that they do (kThrustSaturated, also when it
///    is raised or lowered to make room for roll/pitch).
/// 3. The yaw torque u4 gets what is left, clamped to the range the rotors still give
///    (kYawTorqueSaturated).
/// 4. The squared speeds: the minimum-norm solution E⁺ u* of the wrench u* chosen by steps
///    1-3, when it lies in B; otherwise (N > 4 only: for N = 4 the solution is unique) a
///    point of B with E s = u*, found rotor by rotor from E⁺ u*.
/// Every realisable request is therefore reproduced with no flag, and every flag means the
/// wrench really was out of reach (tolerance: 32 machine epsilons of each axis' range, so
/// that rounding at the boundary does not flag).
///
/// Method. Steps 1-3 are exact: each slices the zonotope E B (projected to (u2, u3), to
/// (u1, u2, u3), and whole), and a zonotope is the intersection of its facet slabs
/// |ν·(v − c)| ≤ h, with one facet normal per set of (dimension − 1) generators. The
/// normals and half-widths are computed once, at construction, so a step is a fixed number
/// of dot products and clamps: for each priority axis the slabs give an interval, the
/// request is clamped into it. This is PX4's sequential desaturation
/// (ControlAllocationSequentialDesaturation: allocate s = E⁺ u, then move along the columns
/// of E⁺ for the thrust, roll/pitch and yaw axes in priority order) with the line search of
/// every axis solved exactly and with the null space of E used before any axis is given up.
/// For N > 4, step 4 fixes N − 4 rotors one by one (each to the value of E⁺ u* clamped into
/// the interval that keeps the remaining wrench within the zonotope of the remaining
/// rotors, again from precomputed facets) and solves the last four exactly. At most N,
/// N(N−1)/2 and N(N−1)(N−2)/6 facets per stage (parallel duplicates are stored once).
/// Generator sets whose normal is shorter than √eps (columns normalised) and slabs within
/// √eps of parallel to the free axis are skipped: exact for the presets; for a nearly
/// degenerate custom layout the wrench can be off by O(√eps) of an axis' range (the final
/// clamps still keep every speed within its limits, and `achieved` is always E Ω²).
///
/// For plus_layout the result is input_to_rotor_speeds of vehicle/rotor_map.hpp to rounding,
/// with the same flags, except within the tolerance band: a request outside the realisable
/// set by less than the tolerance (e.g. E Ω² of speeds exactly at a limit, rounded) is not
/// flagged here, where the rotor map flags any clamp.
///
/// Requirements on the layout (validation()): validate(layout) passes, E has rank 4 with
/// its row-normalised Gram matrix conditioned better than 1e4, zero roll/pitch torque is
/// strictly realisable, and hover (hover_thrust, 0, 0, 0) is realisable.
#pragma once

#include "quadctl/core/math.hpp"
#include "quadctl/core/status.hpp"
#include "quadctl/core/validation.hpp"
#include "quadctl/vehicle/rotor_layout.hpp"
#include "quadctl/vehicle/rotor_map.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace quadctl {

/// Result of RotorAllocator::allocate (the N-rotor RotorCommand).
template <class Scalar, int N>
struct RotorAllocation {
  /// Rotor speeds [rad/s], always within the limits and finite (all zero, motors off, after
  /// kInvalidConfiguration).
  RotorVector<Scalar, N> speed = RotorVector<Scalar, N>::Zero();
  /// The inputs these speeds really give, E Ω² [N, N m], and their Ωr = Σ spin_i Ω_i [rad/s].
  PlantInput<Scalar> achieved;
  /// kRollPitchTorqueSaturated / kThrustSaturated / kYawTorqueSaturated when a limit acted;
  /// kNonFiniteCommand when the request was not finite (speeds then the hover speeds);
  /// kInvalidConfiguration when the layout failed validation.
  Status status;
};

namespace detail {

/// n choose k, for array sizes.
constexpr int binomial(int n, int k) noexcept {
  if (k < 0 || k > n) return 0;
  int r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

/// One facet slab of a wrench zonotope, |normal·v − offset| ≤ half_width, in raw units
/// (v in N and N m). With all coordinates of v fixed but one free coordinate f of
/// coefficient a, the slab is the interval a f ∈ [offset − q − h, offset − q + h].
template <class Scalar, int Dim>
struct WrenchFacet {
  /// ν: the unit facet normal of the axis-scaled zonotope, divided by each axis' scale.
  Eigen::Matrix<Scalar, Dim, 1> normal = Eigen::Matrix<Scalar, Dim, 1>::Zero();
  /// ν·c (c: the zonotope's centre).
  Scalar offset = Scalar(0);
  /// h = Σ_i |n·g_i| over the (scaled) generators.
  Scalar half_width = Scalar(0);
  /// 1/a, a the coefficient of the free coordinate in ν·v.
  Scalar inv_free = Scalar(0);
  /// Rounding allowance of the slab test [units of ν·v].
  Scalar tolerance = Scalar(0);
};

/// Appends f to facets[begin, end) unless the same slab is there already (a parallel normal:
/// parallel generators give the same facet twice, e.g. opposite rotors).
template <class Scalar, int Dim, std::size_t Size>
void append_unique(std::array<WrenchFacet<Scalar, Dim>, Size>& facets, int begin, int& end,
                   const WrenchFacet<Scalar, Dim>& f) noexcept {
  const Scalar same = Scalar(1) - Scalar(16) * std::numeric_limits<Scalar>::epsilon();
  for (int i = begin; i < end; ++i) {
    const WrenchFacet<Scalar, Dim>& g = facets[static_cast<std::size_t>(i)];
    if (std::abs(g.normal.dot(f.normal)) >= same * g.normal.norm() * f.normal.norm()) return;
  }
  facets[static_cast<std::size_t>(end++)] = f;
}

/// The normal of the hyperplane through 0, a, b, c in 4-D: n_m = (−1)^m det(rows ≠ m), so
/// that n·v = det[v a b c].
template <class Scalar>
Vector4<Scalar> cross4(const Vector4<Scalar>& a, const Vector4<Scalar>& b,
                       const Vector4<Scalar>& c) noexcept {
  Vector4<Scalar> n;
  for (int m = 0; m < 4; ++m) {
    Matrix3<Scalar> minor;
    int row = 0;
    for (int r = 0; r < 4; ++r) {
      if (r == m) continue;
      minor(row, 0) = a(r);
      minor(row, 1) = b(r);
      minor(row, 2) = c(r);
      ++row;
    }
    n(m) = (m % 2 == 0 ? Scalar(1) : Scalar(-1)) * minor.determinant();
  }
  return n;
}

/// Clamps x into [min(a, b), max(a, b)] (an interval that rounding may have inverted).
template <class Scalar>
Scalar clamp_unordered(Scalar x, Scalar a, Scalar b) noexcept {
  return std::min(std::max(x, std::min(a, b)), std::max(a, b));
}

/// Intersects interval [lower, upper] with the slab of facet f for the free coordinate,
/// given q = ν·v over the fixed coordinates.
template <class Scalar, int Dim>
void intersect_slab(const WrenchFacet<Scalar, Dim>& f, Scalar q, Scalar& lower,
                    Scalar& upper) noexcept {
  const Scalar x1 = (f.offset - q - f.half_width) * f.inv_free;
  const Scalar x2 = (f.offset - q + f.half_width) * f.inv_free;
  lower = std::max(lower, std::min(x1, x2));
  upper = std::min(upper, std::max(x1, x2));
}

}  // namespace detail

/// (u1..u4) → N rotor speeds within their limits (see the file comment for the priorities
/// and the method). Construction does all the linear algebra (fixed-size Eigen, no heap);
/// allocate() is noexcept, allocation-free and returns finite speeds within the limits for
/// every input.
template <class Scalar, int N>
class RotorAllocator {
 public:
  using Layout = RotorLayout<Scalar, N>;
  using Speeds = RotorVector<Scalar, N>;
  using Effectiveness = Eigen::Matrix<Scalar, 4, N>;
  using PseudoInverse = Eigen::Matrix<Scalar, N, 4>;

  /// @param layout the rotor geometry and limits.
  /// @param hover_thrust m g [N]: the fallback for non-finite requests is the allocation of
  ///        (hover_thrust, 0, 0, 0), which must be realisable.
  RotorAllocator(const Layout& layout, Scalar hover_thrust) noexcept : layout_(layout) {
    validation_ = validate(layout);
    if (!validation_) return;
    if (!is_positive_finite(hover_thrust)) {
      validation_ = Validation::fail("hover_thrust", "must be positive and finite");
      return;
    }
    validation_ = build();
    if (!validation_) return;
    const RotorAllocation<Scalar, N> hover =
        allocate_finite(Vector4<Scalar>(hover_thrust, Scalar(0), Scalar(0), Scalar(0)));
    if (!hover.status.ok()) {
      validation_ = Validation::fail(
          "hover_thrust", "(hover_thrust, 0, 0, 0) is not realisable within the rotor limits");
      return;
    }
    hover_speed_ = hover.speed;
  }

  /// (u1, u2, u3, u4) [N, N m] → rotor speeds, with the priorities of the file comment.
  RotorAllocation<Scalar, N> allocate(const Vector4<Scalar>& u) const noexcept {
    if (!validation_.ok) {
      RotorAllocation<Scalar, N> out;
      out.status.set(StatusFlag::kInvalidConfiguration);
      return out;
    }
    if (!all_finite(u)) {
      RotorAllocation<Scalar, N> out;
      out.speed = hover_speed_;
      out.achieved = input(hover_speed_);
      out.status.set(StatusFlag::kNonFiniteCommand);
      return out;
    }
    return allocate_finite(u);
  }

  /// Forward map with the cached E: (u1..u4) = E Ω², Ωr = Σ spin_i Ω_i.
  PlantInput<Scalar> input(const Speeds& speed) const noexcept {
    PlantInput<Scalar> in;
    in.u = effectiveness_ * speed.cwiseProduct(speed);
    in.omega_r = spin_.dot(speed);
    return in;
  }

  /// Why the layout (or hover thrust) is unusable; ok() when it is usable.
  const Validation& validation() const noexcept { return validation_; }
  const Layout& layout() const noexcept { return layout_; }
  /// E (4 × N) [N s², N m s²].
  const Effectiveness& effectiveness() const noexcept { return effectiveness_; }
  /// E⁺ = Eᵀ (E Eᵀ)⁻¹ (N × 4), computed once with the rows of E normalised.
  const PseudoInverse& pseudo_inverse() const noexcept { return pseudo_inverse_; }
  /// The allocation of (hover_thrust, 0, 0, 0) [rad/s].
  const Speeds& hover_speed() const noexcept { return hover_speed_; }

 private:
  static constexpr int kPairs = detail::binomial(N, 2);
  static constexpr int kTriples = detail::binomial(N, 3);
  static constexpr int kEliminated = N - 4;
  static constexpr int kEliminationFacets = detail::binomial(N, 4) - 1;
  /// Rounding allowance of the saturation tests, in machine epsilons of each axis' range.
  static constexpr Scalar kTolerance = Scalar(32);
  /// Smallest λ_min/λ_max of a row-normalised Gram matrix accepted as full rank.
  static constexpr Scalar kMinGramRatio = Scalar(1e-4);

  using Matrix4S = Eigen::Matrix<Scalar, 4, 4>;

  template <class T, int Size>
  using Array = std::array<T, static_cast<std::size_t>(Size)>;

  static constexpr std::size_t idx(int i) noexcept { return static_cast<std::size_t>(i); }

  /// λ_min/λ_max of the Gram matrix of m's rows, each normalised (0 for a zero row).
  static Scalar gram_ratio(const Effectiveness& m) noexcept {
    Effectiveness normalised = m;
    for (int a = 0; a < 4; ++a) {
      const Scalar n = m.row(a).norm();
      if (!(n > Scalar(0))) return Scalar(0);
      normalised.row(a) /= n;
    }
    const Eigen::JacobiSVD<Matrix4S, Eigen::NoQRPreconditioner> svd(normalised *
                                                                    normalised.transpose());
    const Vector4<Scalar> sigma = svd.singularValues();  // descending
    return sigma(0) > Scalar(0) ? sigma(3) / sigma(0) : Scalar(0);
  }

  /// Every constant of allocate_finite(): E, E⁺, the facets of every stage.
  Validation build() noexcept {
    const Scalar eps = std::numeric_limits<Scalar>::epsilon();
    const Scalar degenerate = std::sqrt(eps);
    effectiveness_ = layout_.effectiveness();
    spin_ = layout_.spin();
    const Speeds min_speed = layout_.min_speed();
    const Speeds max_speed = layout_.max_speed();
    lo_ = min_speed.cwiseProduct(min_speed);
    hi_ = max_speed.cwiseProduct(max_speed);
    min_speed_ = min_speed;
    max_speed_ = max_speed;
    const Speeds mid = (lo_ + hi_) / Scalar(2);
    const Speeds half = (hi_ - lo_) / Scalar(2);

    // E⁺ = Eᵀ (E Eᵀ)⁻¹ = Êᵀ (Ê Êᵀ)⁻¹ R⁻¹ with E = R Ê, R the row norms: Ê Êᵀ is well
    // conditioned (the identity for the presets) where E Eᵀ mixes N², (N m)² and the drag
    // factor's scale.
    Vector4<Scalar> row_norm;
    for (int a = 0; a < 4; ++a) {
      const Scalar largest = effectiveness_.row(a).cwiseAbs().maxCoeff();
      row_norm(a) =
          largest > Scalar(0) ? largest * (effectiveness_.row(a) / largest).norm() : Scalar(0);
      if (!(row_norm(a) > Scalar(0)) || !is_finite(Scalar(1) / row_norm(a)))
        return Validation::fail("rotor", "the layout gives no thrust or torque about some axis");
    }
    const Effectiveness e_hat = row_norm.cwiseInverse().asDiagonal() * effectiveness_;
    const Eigen::JacobiSVD<Matrix4S, Eigen::NoQRPreconditioner> svd(
        e_hat * e_hat.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Vector4<Scalar> sigma = svd.singularValues();  // descending
    if (!(sigma(3) >= kMinGramRatio * sigma(0)))
      return Validation::fail("rotor",
                              "effectiveness matrix E is rank-deficient or ill-conditioned");
    const Matrix4S gram_inverse =
        svd.matrixV() * sigma.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
    pseudo_inverse_ = e_hat.transpose() * gram_inverse * row_norm.cwiseInverse().asDiagonal();

    // Scaled generators G = D⁻¹ E diag(half): each axis divided by its half-range D_a.
    center_ = effectiveness_ * mid;
    for (int a = 0; a < 4; ++a) {
      axis_scale_(a) = effectiveness_.row(a).cwiseAbs().transpose().dot(half);
      if (!is_positive_finite(axis_scale_(a)) || !is_finite(Scalar(1) / axis_scale_(a)))
        return Validation::fail("rotor", "the wrench range of some axis is zero or overflows");
    }
    const Vector4<Scalar> inv_scale = axis_scale_.cwiseInverse();
    const Effectiveness g = inv_scale.asDiagonal() * effectiveness_ * half.asDiagonal();
    Effectiveness unit = g;  // unit columns: the facet normals do not depend on their length
    for (int i = 0; i < N; ++i) unit.col(i).normalize();
    thrust_tolerance_ = kTolerance * eps * (axis_scale_(0) + std::abs(center_(0)));
    yaw_tolerance_ = kTolerance * eps * (axis_scale_(3) + std::abs(center_(3)));

    // Stage 1: the (u2, u3) projection, a polygon with one edge direction per rotor.
    Scalar longest = Scalar(0);
    for (int i = 0; i < N; ++i) longest = std::max(longest, g.template block<2, 1>(1, i).norm());
    for (int i = 0; i < N; ++i) {
      detail::WrenchFacet<Scalar, 2> f;
      const Vector2<Scalar> gi = g.template block<2, 1>(1, i);
      const Scalar length = gi.norm();
      if (!(length > degenerate * longest)) continue;  // rotor on the origin: no edge
      const Vector2<Scalar> n(-gi(1) / length, gi(0) / length);
      f.half_width = (n.transpose() * g.template middleRows<2>(1)).cwiseAbs().sum();
      f.normal = n.cwiseProduct(inv_scale.template segment<2>(1));
      f.offset = f.normal.dot(center_.template segment<2>(1));
      f.tolerance = kTolerance * eps * (f.half_width + std::abs(f.offset));
      if (!(std::abs(f.offset) < f.half_width))
        return Validation::fail("rotor.x/y", "zero roll/pitch torque is not realisable");
      detail::append_unique(roll_pitch_facets_, 0, roll_pitch_count_, f);
    }
    // Stage 2: (u1, u2, u3), one facet per pair of rotors; free coordinate u1.
    for (int i = 0; i < N; ++i) {
      for (int j = i + 1; j < N; ++j) {
        detail::WrenchFacet<Scalar, 3> f;
        Vector3<Scalar> n = unit.template block<3, 1>(0, i).cross(unit.template block<3, 1>(0, j));
        const Scalar length = n.norm();
        if (!(length > degenerate)) continue;
        n /= length;
        if (!(std::abs(n(0)) > degenerate)) continue;  // parallel to u1: a roll/pitch bound
        f.half_width = (n.transpose() * g.template topRows<3>()).cwiseAbs().sum();
        f.normal = n.cwiseProduct(inv_scale.template head<3>());
        f.offset = f.normal.dot(center_.template head<3>());
        f.inv_free = Scalar(1) / f.normal(0);
        detail::append_unique(thrust_facets_, 0, thrust_count_, f);
      }
    }
    // Stage 3: the whole zonotope, one facet per triple of rotors; free coordinate u4.
    for (int i = 0; i < N; ++i) {
      for (int j = i + 1; j < N; ++j) {
        for (int m = j + 1; m < N; ++m) {
          detail::WrenchFacet<Scalar, 4> f;
          Vector4<Scalar> n = detail::cross4<Scalar>(unit.col(i), unit.col(j), unit.col(m));
          const Scalar length = n.norm();
          if (!(length > degenerate)) continue;
          n /= length;
          if (!(std::abs(n(3)) > degenerate)) continue;  // parallel to u4
          f.half_width = (n.transpose() * g).cwiseAbs().sum();
          f.normal = n.cwiseProduct(inv_scale);
          f.offset = f.normal.dot(center_);
          f.inv_free = Scalar(1) / f.normal(3);
          detail::append_unique(yaw_facets_, 0, yaw_count_, f);
        }
      }
    }
    // Stage 4 (N > 4): which rotors to fix, in which order, and the facets of the zonotope of
    // the rotors still free after each one; the last four are solved exactly.
    Array<bool, N> free_rotor;
    free_rotor.fill(true);
    if constexpr (kEliminated > 0) {
      int facet = 0;
      for (int step = 0; step < kEliminated; ++step) {
        int best = -1;
        Scalar best_ratio = Scalar(-1);
        for (int j = N - 1; j >= 0; --j) {  // keep the rest best conditioned
          if (!free_rotor[idx(j)]) continue;
          Effectiveness rest = g;
          for (int i = 0; i < N; ++i)
            if (!free_rotor[idx(i)] || i == j) rest.col(i).setZero();
          const Scalar ratio = gram_ratio(rest);
          if (ratio > best_ratio) {
            best_ratio = ratio;
            best = j;
          }
        }
        if (best < 0 || !(best_ratio >= kMinGramRatio))
          return Validation::fail("rotor", "no well-conditioned set of four rotors");
        eliminated_[idx(step)] = best;
        free_rotor[idx(best)] = false;
        Vector4<Scalar> center_rest = Vector4<Scalar>::Zero();
        for (int i = 0; i < N; ++i)
          if (free_rotor[idx(i)]) center_rest += effectiveness_.col(i) * mid(i);
        elimination_begin_[idx(step)] = facet;
        for (int i = 0; i < N; ++i) {
          for (int j = i + 1; j < N; ++j) {
            for (int m = j + 1; m < N; ++m) {
              if (!free_rotor[idx(i)] || !free_rotor[idx(j)] || !free_rotor[idx(m)]) continue;
              detail::WrenchFacet<Scalar, 4> f;
              Vector4<Scalar> n = detail::cross4<Scalar>(unit.col(i), unit.col(j), unit.col(m));
              const Scalar length = n.norm();
              if (!(length > degenerate)) continue;
              n /= length;
              if (!(std::abs(n.dot(unit.col(best))) > degenerate)) continue;  // rotor in plane
              Scalar h = Scalar(0);
              for (int r = 0; r < N; ++r)
                if (free_rotor[idx(r)]) h += std::abs(n.dot(g.col(r)));
              f.half_width = h;
              f.normal = n.cwiseProduct(inv_scale);
              f.offset = f.normal.dot(center_rest);
              f.inv_free = Scalar(-1) / f.normal.dot(effectiveness_.col(best));
              detail::append_unique(elimination_facets_, elimination_begin_[idx(step)], facet, f);
            }
          }
        }
        elimination_end_[idx(step)] = facet;
      }
    }
    // The four rotors solved exactly: E_R⁻¹ = Ê_R⁻¹ R_R⁻¹ (rows normalised again).
    Matrix4S e_rest;
    int column = 0;
    for (int i = 0; i < N && column < 4; ++i) {
      if (!free_rotor[idx(i)]) continue;
      final_rotor_[idx(column)] = i;
      e_rest.col(column++) = effectiveness_.col(i);
    }
    Vector4<Scalar> rest_norm;
    for (int a = 0; a < 4; ++a) rest_norm(a) = e_rest.row(a).norm();
    if (!(rest_norm.minCoeff() > Scalar(0)))
      return Validation::fail("rotor", "no well-conditioned set of four rotors");
    const Matrix4S rest_hat = rest_norm.cwiseInverse().asDiagonal() * e_rest;
    const Eigen::JacobiSVD<Matrix4S, Eigen::NoQRPreconditioner> rest_svd(
        rest_hat, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Vector4<Scalar> rest_sigma = rest_svd.singularValues();  // descending
    if (!(rest_sigma(3) > Scalar(4) * eps * rest_sigma(0)))
      return Validation::fail("rotor", "no well-conditioned set of four rotors");
    final_inverse_ = rest_svd.matrixV() * rest_sigma.cwiseInverse().asDiagonal() *
                     rest_svd.matrixU().transpose() * rest_norm.cwiseInverse().asDiagonal();
    return Validation::pass();
  }

  /// allocate() for a finite request and a valid layout.
  RotorAllocation<Scalar, N> allocate_finite(const Vector4<Scalar>& u) const noexcept {
    RotorAllocation<Scalar, N> out;
    // 1. Roll/pitch: keep (u2, u3) if it lies in the projection (within rounding), else scale
    //    it to the projection's boundary. Tested as β = max|u2, u3| times the direction
    //    dir = (u2, u3)/β, so that no product overflows for a huge request.
    Vector2<Scalar> rp(u(1), u(2));
    const Scalar largest = std::max(std::abs(u(1)), std::abs(u(2)));
    if (largest > Scalar(0)) {
      const Vector2<Scalar> dir(u(1) / largest, u(2) / largest);
      bool inside = true;
      for (int q = 0; q < roll_pitch_count_; ++q) {
        const auto& f = roll_pitch_facets_[idx(q)];
        const Scalar a = f.normal.dot(dir);
        const Scalar bound = f.half_width + (a >= Scalar(0) ? f.offset : -f.offset);
        if (largest * std::abs(a) > bound + f.tolerance) inside = false;
      }
      if (!inside) {
        Scalar beta = largest;
        for (int q = 0; q < roll_pitch_count_; ++q) {
          const auto& f = roll_pitch_facets_[idx(q)];
          const Scalar a = f.normal.dot(dir);
          if (a == Scalar(0)) continue;
          const Scalar bound = f.half_width + (a > Scalar(0) ? f.offset : -f.offset);
          beta = std::min(beta, std::max(bound, Scalar(0)) / std::abs(a));
        }
        rp = beta * dir;
        out.status.set(StatusFlag::kRollPitchTorqueSaturated);
      }
    }
    // 2. Thrust: the interval of u1 that the rotors give beside rp.
    Scalar lower = std::numeric_limits<Scalar>::lowest();
    Scalar upper = std::numeric_limits<Scalar>::max();
    for (int q = 0; q < thrust_count_; ++q) {
      const auto& f = thrust_facets_[idx(q)];
      detail::intersect_slab(f, f.normal(1) * rp(0) + f.normal(2) * rp(1), lower, upper);
    }
    const Scalar thrust = detail::clamp_unordered(u(0), lower, upper);
    if (u(0) < lower - thrust_tolerance_ || u(0) > upper + thrust_tolerance_)
      out.status.set(StatusFlag::kThrustSaturated);
    // 3. Yaw: the interval of u4 that is left.
    lower = std::numeric_limits<Scalar>::lowest();
    upper = std::numeric_limits<Scalar>::max();
    for (int q = 0; q < yaw_count_; ++q) {
      const auto& f = yaw_facets_[idx(q)];
      detail::intersect_slab(f, f.normal(0) * thrust + f.normal(1) * rp(0) + f.normal(2) * rp(1),
                             lower, upper);
    }
    const Scalar yaw = detail::clamp_unordered(u(3), lower, upper);
    if (u(3) < lower - yaw_tolerance_ || u(3) > upper + yaw_tolerance_)
      out.status.set(StatusFlag::kYawTorqueSaturated);
    // 4. Squared speeds for the wrench u*: E⁺ u*, and for N > 4 a point of the box.
    const Vector4<Scalar> target(thrust, rp(0), rp(1), yaw);
    Speeds s = pseudo_inverse_ * target;
    if constexpr (N > 4) {
      Vector4<Scalar> rest = target;
      for (int step = 0; step < kEliminated; ++step) {
        const int j = eliminated_[idx(step)];
        lower = lo_(j);
        upper = hi_(j);
        for (int q = elimination_begin_[idx(step)]; q < elimination_end_[idx(step)]; ++q) {
          const auto& f = elimination_facets_[idx(q)];
          detail::intersect_slab(f, f.normal.dot(rest), lower, upper);
        }
        s(j) = detail::clamp_unordered(s(j), lower, upper);
        rest -= effectiveness_.col(j) * s(j);
      }
      const Vector4<Scalar> last = final_inverse_ * rest;
      for (int r = 0; r < 4; ++r) s(final_rotor_[idx(r)]) = last(r);
    }
    // 5. Speeds. The clamps only remove rounding (and map a NaN, which cannot occur, to lo).
    for (int i = 0; i < N; ++i) {
      const Scalar sq = s(i) > lo_(i) ? (s(i) < hi_(i) ? s(i) : hi_(i)) : lo_(i);
      out.speed(i) = std::min(std::max(std::sqrt(sq), min_speed_(i)), max_speed_(i));
    }
    out.achieved = input(out.speed);
    return out;
  }

  Layout layout_;
  Validation validation_ = Validation::fail("layout", "not built");
  Effectiveness effectiveness_ = Effectiveness::Zero();
  PseudoInverse pseudo_inverse_ = PseudoInverse::Zero();
  Speeds spin_ = Speeds::Zero();
  Speeds lo_ = Speeds::Zero();         ///< Ω_min² [rad²/s²]
  Speeds hi_ = Speeds::Zero();         ///< Ω_max² [rad²/s²]
  Speeds min_speed_ = Speeds::Zero();  ///< [rad/s]
  Speeds max_speed_ = Speeds::Zero();  ///< [rad/s]
  Speeds hover_speed_ = Speeds::Zero();
  Vector4<Scalar> center_ = Vector4<Scalar>::Zero();      ///< c = E (lo + hi)/2 [N, N m]
  Vector4<Scalar> axis_scale_ = Vector4<Scalar>::Zero();  ///< half-range of each axis
  Scalar thrust_tolerance_ = Scalar(0);                   ///< [N]
  Scalar yaw_tolerance_ = Scalar(0);                      ///< [N m]
  Array<detail::WrenchFacet<Scalar, 2>, N> roll_pitch_facets_{};
  Array<detail::WrenchFacet<Scalar, 3>, kPairs> thrust_facets_{};
  Array<detail::WrenchFacet<Scalar, 4>, kTriples> yaw_facets_{};
  Array<detail::WrenchFacet<Scalar, 4>, kEliminationFacets> elimination_facets_{};
  Array<int, kEliminated> eliminated_{};
  Array<int, kEliminated> elimination_begin_{};  ///< step k's facets: [begin, end)
  Array<int, kEliminated> elimination_end_{};
  int roll_pitch_count_ = 0;  ///< facets in use (distinct, not parallel to the free axis)
  int thrust_count_ = 0;
  int yaw_count_ = 0;
  Array<int, 4> final_rotor_{};
  Matrix4S final_inverse_ = Matrix4S::Zero();
};

template <class Scalar>
using QuadRotorAllocator = RotorAllocator<Scalar, 4>;
template <class Scalar>
using HexRotorAllocator = RotorAllocator<Scalar, 6>;

}  // namespace quadctl
