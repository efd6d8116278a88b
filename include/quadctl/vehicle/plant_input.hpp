/// @file
/// What a plant model is driven by over one control period: the thrust and torques and the
/// residual rotor speed that the rotors produce, and the external force and torque (wind, gusts,
/// drag; simulation/faults.hpp).
///
/// Frame and convention block: u1 is the collective thrust along body +z [N]; u2, u3, u4 the
/// body torques about +x, +y, +z [N m]; Ωr the signed sum of the rotor speeds about body +z
/// [rad/s] (docs/conventions.md), whose angular momentum J Ωr e_z gives the gyroscopic torque;
/// the external force in the world frame [N], the external torque in the body frame [N m].
#pragma once

#include "quadctl/core/math.hpp"

namespace quadctl {

/// Inputs the plant sees: thrust and torques (u1..u4) and the residual rotor speed.
template <class Scalar>
struct PlantInput {
  /// (u1, u2, u3, u4): collective thrust [N], roll, pitch and yaw torques [N m].
  Vector4<Scalar> u = Vector4<Scalar>::Zero();
  /// Ωr, signed sum of rotor speeds about body +z [rad/s].
  Scalar omega_r = Scalar(0);
  /// External force on the centre of mass, world frame [N] (zero: none).
  Vector3<Scalar> external_force = Vector3<Scalar>::Zero();
  /// External torque about the centre of mass, body frame [N m] (zero: none).
  Vector3<Scalar> external_torque = Vector3<Scalar>::Zero();
};

}  // namespace quadctl
