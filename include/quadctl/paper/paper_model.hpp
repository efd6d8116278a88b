/// @file
/// The paper's quadrotor model, eq. (3), with the physical rotor gyroscopic term.
///
/// Frame and convention block
/// - World frame E, z up, gravity −g e_z; ZYX Euler angles; SI units.
/// - Translational part: P̈ = R e_z u1/m − g e_z (third column of R, eq. (3)).
/// - Rotational part: Euler-angle accelerations with the small-rate approximation of eq. (3)
///   (body rates ≈ Euler-angle rates). The gyroscopic torque of the rotors is the physical
///   −ω × (J Ωr e_z) = (−J Ωr θ̇, +J Ωr φ̇, 0): the paper prints both signs negative
///   (docs/errata.md E4); roll and pitch terms have opposite signs here.
/// - An external force F_ext (world) adds F_ext/m to P̈; an external torque τ_ext (body) adds
///   τ_ext,i/I_ii to the Euler-angle accelerations (the same small-rate approximation).
#pragma once

#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/geometry/rotation.hpp"
#include "quadctl/model/euler_drift.hpp"
#include "quadctl/vehicle/parameters.hpp"
#include "quadctl/vehicle/rotor_map.hpp"

namespace quadctl {

/// The paper's model, eq. (3). State: EulerState.
template <class Scalar>
class PaperModel {
 public:
  using State = EulerState<Scalar>;

  explicit PaperModel(const QuadrotorParameters<Scalar>& params) noexcept
      : params_(params), coeff_(params) {}

  const QuadrotorParameters<Scalar>& parameters() const noexcept { return params_; }

  /// Time derivative of the state for held inputs.
  /// @note See Eq. (3).
  State derivative(const State& x, const PlantInput<Scalar>& in) const noexcept {
    const EulerTrig<Scalar> trig(x.euler);
    State dx;
    dx.position = x.velocity;
    dx.velocity = thrust_direction(trig) * (in.u(0) * coeff_.inv_mass);
    dx.velocity.z() -= coeff_.gravity;
    dx.velocity += in.external_force * coeff_.inv_mass;  // F_ext / m, world frame
    dx.euler = x.euler_rate;
    dx.euler_rate =
        detail::paper_model_drift(coeff_, x.euler_rate, in.omega_r) +
        Vector3<Scalar>(
            (in.u.template tail<3>() + in.external_torque).cwiseProduct(coeff_.inv_inertia));
    return dx;
  }

  /// The controllers' state form (identity for this model).
  static EulerState<Scalar> to_euler_state(const State& x) noexcept { return x; }
  /// Builds a model state from the Euler state form (identity for this model).
  static State from_euler_state(const EulerState<Scalar>& x) noexcept { return x; }
  /// Valid domain of the model: finite, and |φ|, |θ| < π/2 (Assumption 1).
  static bool in_domain(const State& x) noexcept {
    return x.is_finite() && roll_pitch_in_domain(x.euler);
  }

 private:
  QuadrotorParameters<Scalar> params_;
  detail::PaperModelCoefficients<Scalar> coeff_;
};

using PaperModeld = PaperModel<double>;
using PaperModelf = PaperModel<float>;

}  // namespace quadctl
