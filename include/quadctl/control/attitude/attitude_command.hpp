/// @file
/// What an attitude law takes and gives: the reference attitude as ZYX Euler angles with their
/// first two derivatives in, the body torque and the loop's errors out. The AttitudeLaw contract
/// is written in control/controller_concepts.hpp.
///
/// Frame and convention block: ZYX Euler angles (φ, θ, ψ) [rad], their rates [rad/s] and
/// accelerations [rad/s²]; torques about body x, y, z [N m].
#pragma once

#include "quadctl/core/math.hpp"

namespace quadctl {

/// The reference attitude an attitude law tracks.
template <class Scalar>
struct AttitudeReference {
  Vector3<Scalar> euler;        ///< Θ_d = (φ_d, θ_d, ψ_d) [rad]
  Vector3<Scalar> euler_rate;   ///< Θ̇_d [rad/s]
  Vector3<Scalar> euler_accel;  ///< Θ̈_d [rad/s²]
};

/// An attitude law's result.
template <class Scalar>
struct AttitudeCommand {
  Vector3<Scalar> torque;          ///< (u2, u3, u4) about body x, y, z [N m]
  Vector3<Scalar> attitude_error;  ///< the law's attitude error [rad]
  Vector3<Scalar> rate_error;      ///< the law's rate error [rad/s]
};

}  // namespace quadctl
