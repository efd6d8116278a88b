// Installed-package consumer: one step of the paper's controller at the start of circle720,
// then one control period of the rigid-body plant under that command.
#include <quadctl/quadctl.hpp>

#include <cstdio>

int main() {
  const quadctl::QuadrotorParametersd params;
  quadctl::StateTransformationControllerd controller(params, quadctl::ControllerConfigd{});
  if (!controller.validation().ok) {
    std::fprintf(stderr, "invalid default configuration: %s\n", controller.validation().field);
    return 1;
  }
  const auto circle = quadctl::AscendingCircled::from_degrees(720.0, 20.0, 1.0, 0.1, 0.0);
  quadctl::EulerStated state;
  state.position =
      quadctl::Vector3<double>(0.0, 1.0, 0.0);  // start: docs/scenarios-and-metrics.md S2
  quadctl::ControlOutput<double> out;
  const quadctl::Status status = controller.step(state, circle.sample(0.0), out);
  if (status.is_error() || !quadctl::all_finite(out.rotor_speed) ||
      !quadctl::all_finite(out.achieved_input)) {
    std::fprintf(stderr, "controller step failed: status bits 0x%x\n", status.bits());
    return 1;
  }
  for (int i = 0; i < 4; ++i) {
    if (out.rotor_speed(i) < params.min_rotor_speed ||
        out.rotor_speed(i) > params.max_rotor_speed) {
      std::fprintf(stderr, "rotor %d speed %g outside the limits\n", i + 1, out.rotor_speed(i));
      return 1;
    }
  }
  const double weight = params.mass * params.gravity;
  if (!(out.achieved_input(0) > 0.5 * weight && out.achieved_input(0) < 2.0 * weight)) {
    std::fprintf(stderr, "thrust %g N is not near the weight %g N\n", out.achieved_input(0),
                 weight);
    return 1;
  }
  const quadctl::RigidBodyModeld plant(params);
  const quadctl::PlantInput<double> input = quadctl::rotor_speeds_to_input(params, out.rotor_speed);
  const auto f = [&](double, const quadctl::RigidBodyStated& s) {
    return plant.derivative(s, input);
  };
  const quadctl::RigidBodyStated next =
      quadctl::rk4_integrate(f, 0.0, plant.from_euler_state(state), 0.01, 1);
  if (!plant.in_domain(next)) {
    std::fprintf(stderr, "plant left its domain after one period\n");
    return 1;
  }
  std::printf("quadctl consumer OK: u1 = %.4f N, rotor speeds %.1f %.1f %.1f %.1f rad/s\n",
              out.achieved_input(0), out.rotor_speed(0), out.rotor_speed(1), out.rotor_speed(2),
              out.rotor_speed(3));
  return 0;
}
