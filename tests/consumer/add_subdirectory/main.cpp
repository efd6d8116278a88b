// add_subdirectory consumer: the small-angle PD baseline in float flies two seconds of
// circle720 on the paper model through quadctl::simulate.
#include <quadctl/quadctl.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const quadctl::QuadrotorParametersf params;
  quadctl::SmallAnglePdControllerf controller(params, quadctl::ControllerConfigf{});
  const quadctl::PaperModelf plant(params);
  const auto circle = quadctl::AscendingCirclef::from_degrees(720.0f, 20.0f, 1.0f, 0.1f, 0.0f);
  quadctl::EulerStatef state;
  state.position = quadctl::Vector3<float>(0.0f, 1.0f, 0.0f);
  quadctl::SimulationConfig<float> config;
  config.duration = 2.0f;
  float max_error = 0.0f;
  bool finite = true;
  const auto result =
      quadctl::simulate(plant, controller, circle, state, config, [&](const auto& sample) {
        const float e = (sample.state->position - sample.reference->position).norm();
        max_error = std::fmax(max_error, e);
        finite = finite && quadctl::all_finite(sample.control->rotor_speed);
        return true;
      });
  if (result.status != quadctl::SimulationStatus::kCompleted || result.periods_run != 200 ||
      !finite) {
    std::fprintf(stderr, "simulation failed: %s after %lld periods\n",
                 quadctl::to_string(result.status), static_cast<long long>(result.periods_run));
    return 1;
  }
  if (!(max_error < 0.5f)) {
    std::fprintf(stderr, "tracking error %g m is too large\n", static_cast<double>(max_error));
    return 1;
  }
  std::printf("quadctl consumer OK: %s, max error %.4f m over %.1f s\n", controller.name(),
              static_cast<double>(max_error), static_cast<double>(result.end_time));
  return 0;
}
