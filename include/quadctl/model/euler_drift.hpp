/// @file
/// The rotational part of the paper's model, eq. (3): Euler-angle accelerations
/// Θ̈ = f(Θ̇, Ωr) + I⁻¹ τ under the small-rate approximation (body rates ≈ Euler-angle rates).
/// The paper's plant (paper/paper_model.hpp) integrates it; the Euler backstepping attitude law
/// (control/attitude/euler_backstepping.hpp) inverts it for its paper torque mapping.
///
/// Frame and convention block: ZYX Euler angles (φ, θ, ψ) [rad] and rates [rad/s]; torques
/// about body x, y, z [N m]; Ωr [rad/s] the signed rotor speed sum of the layout; the
/// gyroscopic signs are the physical ones (docs/errata.md E4).
#pragma once

#include "quadctl/core/math.hpp"
#include "quadctl/vehicle/parameters.hpp"

namespace quadctl {

namespace detail {

/// The constants of eq. (3) for one parameter set, computed once so that the per-step path
/// has no division: 1/m, 1/I_ii and the coupling factors (I_yy − I_zz)/I_xx, ...
template <class Scalar>
struct PaperModelCoefficients {
  Scalar inv_mass;
  Scalar gravity;
  Scalar rotor_inertia;
  Vector3<Scalar> inv_inertia;  ///< (1/I_xx, 1/I_yy, 1/I_zz)
  Vector3<Scalar> coupling;  ///< ((I_yy − I_zz)/I_xx, (I_zz − I_xx)/I_yy, (I_xx − I_yy)/I_zz)

  explicit PaperModelCoefficients(const QuadrotorParameters<Scalar>& p) noexcept
      : inv_mass(Scalar(1) / p.mass),
        gravity(p.gravity),
        rotor_inertia(p.rotor_inertia),
        inv_inertia(Scalar(1) / p.inertia_xx, Scalar(1) / p.inertia_yy, Scalar(1) / p.inertia_zz),
        coupling((p.inertia_yy - p.inertia_zz) / p.inertia_xx,
                 (p.inertia_zz - p.inertia_xx) / p.inertia_yy,
                 (p.inertia_xx - p.inertia_yy) / p.inertia_zz) {}
};

/// paper_model_drift with the divisions hoisted into the coefficients (same terms).
template <class Scalar>
Vector3<Scalar> paper_model_drift(const PaperModelCoefficients<Scalar>& c,
                                  const Vector3<Scalar>& euler_rate, Scalar omega_r) noexcept {
  const Scalar dr = euler_rate.x();
  const Scalar dp = euler_rate.y();
  const Scalar dy = euler_rate.z();
  const Scalar jw = c.rotor_inertia * omega_r;
  return Vector3<Scalar>(dp * dy * c.coupling.x() - jw * dp * c.inv_inertia.x(),
                         dr * dy * c.coupling.y() + jw * dr * c.inv_inertia.y(),
                         dr * dp * c.coupling.z());
}

}  // namespace detail

/// Drift terms (f1, f2, f3) of the rotational part of eq. (3) [rad/s²]:
/// φ̈ = f1 + u2/Ixx, θ̈ = f2 + u3/Iyy, ψ̈ = f3 + u4/Izz.
/// @note See Eqs. (26), (31), (32), with f2 = φ̇ψ̇(...) (docs/errata.md E2) and the physical
/// gyroscopic signs (docs/errata.md E4): f1 carries −J Ωr θ̇/Ixx, f2 carries +J Ωr φ̇/Iyy.
template <class Scalar>
Vector3<Scalar> paper_model_drift(const QuadrotorParameters<Scalar>& p,
                                  const Vector3<Scalar>& euler_rate, Scalar omega_r) noexcept {
  return detail::paper_model_drift(detail::PaperModelCoefficients<Scalar>(p), euler_rate, omega_r);
}

}  // namespace quadctl
