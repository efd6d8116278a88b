// closed_loop_example: the README's "closing the loop in user code" example, compiled so
// that it stays true. Flies circle2160 and prints the steady-state RMS error.
#include <quadctl/quadctl.hpp>

#include <cstdio>

int main() {
  const quadctl::QuadrotorParametersd params;  // Table I + documented defaults
  quadctl::StateTransformationControllerd controller(params, quadctl::ControllerConfigd{});
  const quadctl::PaperModeld plant(params);  // eq. (3)
  const auto circle = quadctl::AscendingCircled::from_degrees(2160.0, 20.0, 1.0, 0.1, 0.0);
  quadctl::EulerStated state;
  state.position = {0.0, 1.0, 0.0};  // start: docs/scenarios-and-metrics.md S2
  quadctl::TrackingMetrics<double> metrics(20.0);
  const auto result =
      quadctl::simulate(plant, controller, circle, state, quadctl::SimulationConfig<double>{},
                        [&](const auto& sample) {
                          metrics.add(sample);
                          return true;
                        });
  if (result.status != quadctl::SimulationStatus::kCompleted) return 3;
  std::printf("steady RMS error: %.3f mm\n", metrics.summary().steady_rms_error_m * 1e3);
  return 0;
}
