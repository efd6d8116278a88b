/// @file
/// One step of any controller from the vehicle state as estimators give it (world position and
/// velocity, body→world quaternion, body rate; ENU/FLU), converted to the ZYX Euler form the
/// laws use (geometry/vehicle_state.hpp).
///
/// Frame and convention block: world ENU (z up), body FLU; |θ| ≤ π/2 from the conversion;
/// near θ = ±90° the Euler rates are bounded and the step reports kAttitudeOutOfDomain; a
/// zero or non-finite quaternion, or any non-finite field, gives kNonFiniteState and the
/// controller's documented fallback (kInvalidConfiguration still takes precedence).
#pragma once

#include "quadctl/control/control_output.hpp"
#include "quadctl/core/status.hpp"
#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/geometry/vehicle_state.hpp"
#include "quadctl/trajectory/trajectory_sample.hpp"

#include <limits>

namespace quadctl {
namespace detail {

/// controller.step(Euler form of x, ref, out), with the conversion's flags merged in.
template <class Controller, class Scalar>
Status step_from_vehicle_state(Controller& controller, const VehicleState<Scalar>& x,
                               const TrajectorySample<Scalar>& ref,
                               ControlOutput<Scalar>& out) noexcept {
  EulerState<Scalar> euler_form;
  const ConversionStatus conversion = to_euler_state(x, euler_form);
  if (!conversion.valid) {
    // The controller's own non-finite-state path: the same fallback and flags as a NaN state.
    euler_form.position.setConstant(std::numeric_limits<Scalar>::quiet_NaN());
  }
  controller.step(euler_form, ref, out);
  out.status.merge(conversion.as_status());
  return out.status;
}

}  // namespace detail
}  // namespace quadctl
