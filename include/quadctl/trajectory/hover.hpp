/// @file
/// A fixed setpoint: hover at a position with a yaw; every derivative is zero.
///
/// Frame and convention block: world frame E, z up; SI units.
#pragma once

#include "quadctl/trajectory/trajectory_sample.hpp"

namespace quadctl {

/// Constant position and yaw.
template <class Scalar>
struct Hover {
  Vector3<Scalar> position = Vector3<Scalar>::Zero();  ///< [m]
  Scalar yaw = Scalar(0);                              ///< [rad]

  TrajectorySample<Scalar> sample(Scalar /*t*/) const noexcept {
    TrajectorySample<Scalar> out;
    out.position = position;
    out.yaw = yaw;
    return out;
  }
};

using Hoverd = Hover<double>;
using Hoverf = Hover<float>;

}  // namespace quadctl
