// one_step_example: the README's "one control step" example, compiled so that it stays true.
#include <quadctl/quadctl.hpp>

#include <cstdio>

int main() {
  quadctl::QuadrotorParametersd params;  // Table I + documented defaults
  quadctl::ControllerConfigd config;     // gains, guards, options
  quadctl::StateTransformationControllerd controller(params, config);
  if (!controller.validation()) {
    std::printf("invalid %s: %s\n", controller.validation().field, controller.validation().problem);
    return 2;
  }
  quadctl::EulerStated x;  // position, velocity, Euler angles, rates
  quadctl::TrajectorySampled ref =
      quadctl::AscendingCircled::from_degrees(2160, 20, 1, 0.1, 0).sample(0.0);
  quadctl::ControlOutputd out;
  const quadctl::Status status = controller.step(x, ref, out);  // noexcept, no allocation
  std::printf("rotor speeds [rad/s]: %.1f %.1f %.1f %.1f\n", out.rotor_speed(0), out.rotor_speed(1),
              out.rotor_speed(2), out.rotor_speed(3));
  std::printf("u1 = %.3f N, reference roll %.2f deg, pitch %.2f deg, status bits 0x%x\n",
              out.achieved_input(0), quadctl::rad_to_deg(out.reference_euler.x()),
              quadctl::rad_to_deg(out.reference_euler.y()), status.bits());
  for (quadctl::StatusFlag flag : quadctl::kAllStatusFlags) {
    if (status.has(flag)) std::printf("  guard: %s\n", quadctl::to_string(flag));
  }
  return status.is_error() ? 1 : 0;
}
