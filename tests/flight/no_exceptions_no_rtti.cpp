/// @file
/// Flight-code readiness: the full cascade builds and runs with -fno-exceptions -fno-rtti.
///
/// Instantiates both controllers, float and double, every ReferenceDerivatives and
/// TorqueMapping option, on both plant models, through simulate() with an observer, plus
/// the rotor map and a guard/error step, and checks that every output is finite.
/// Exit status 0 on success, 1 on any non-finite output or failed run.
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "this translation unit must be compiled with -fno-exceptions"
#endif
#if defined(__cpp_rtti) || defined(__GXX_RTTI)
#error "this translation unit must be compiled with -fno-rtti"
#endif

#include <quadctl/quadctl.hpp>

#include <cmath>
#include <cstdio>
#include <limits>

namespace {

using namespace quadctl;

int g_failures = 0;

void check(bool ok, const char* what, const char* scalar, const char* detail) {
  if (!ok) {
    ++g_failures;
    std::fprintf(stderr, "FAIL [%s] %s: %s\n", scalar, what, detail);
  }
}

template <class Scalar>
bool output_finite(const ControlOutput<Scalar>& o) {
  return all_finite(o.achieved_input) && all_finite(o.requested_input) &&
         all_finite(o.rotor_speed) && std::isfinite(o.omega_r) && all_finite(o.reference_euler) &&
         all_finite(o.reference_euler_rate) && all_finite(o.reference_euler_accel) &&
         all_finite(o.errors.packed()) && all_finite(o.commanded_accel) &&
         std::isfinite(o.collective_accel);
}

/// Observer: every sample's state and control must be finite.
template <class Scalar>
struct FiniteObserver {
  bool* all_finite_so_far;
  TrackingMetrics<Scalar>* metrics;
  template <class Sample>
  bool operator()(const Sample& s) const noexcept {
    if (!s.state->is_finite() || !output_finite(*s.control)) *all_finite_so_far = false;
    metrics->add(s);
    return true;
  }
};

template <class Scalar, class Model, class Controller>
void fly(const ControllerConfig<Scalar>& config, const char* scalar, const char* label) {
  const QuadrotorParameters<Scalar> params;
  const Model plant(params);
  Controller controller(params, config);
  const AscendingCircle<Scalar> circle = AscendingCircle<Scalar>::from_degrees(
      Scalar(2160), Scalar(20), Scalar(1), Scalar(0.1), Scalar(0));
  EulerState<Scalar> start;
  start.position = Vector3<Scalar>(Scalar(0), Scalar(1), Scalar(0));
  typename Model::State state = Model::from_euler_state(start);
  SimulationConfig<Scalar> sim;
  sim.duration = Scalar(4);
  bool finite = true;
  TrackingMetrics<Scalar> metrics(sim.duration);
  const SimulationResult<Scalar> r =
      simulate(plant, controller, circle, state, sim, FiniteObserver<Scalar>{&finite, &metrics});
  const TrackingSummary<Scalar> summary = metrics.summary();
  check(r.status == SimulationStatus::kCompleted, "simulation completed", scalar, label);
  check(finite, "every sample finite", scalar, label);
  check(state.is_finite(), "final state finite", scalar, label);
  check(std::isfinite(summary.rms_error_m) && summary.rms_error_m < Scalar(1), "rms error", scalar,
        label);
  std::printf("[%s] %-44s rms %.4f m, max ref tilt %.1f deg\n", scalar, label,
              static_cast<double>(summary.rms_error_m),
              static_cast<double>(summary.max_ref_tilt_deg));
}

template <class Scalar>
void guards_and_errors(const char* scalar) {
  const QuadrotorParameters<Scalar> params;
  StateTransformationController<Scalar> st(params, ControllerConfig<Scalar>{});
  SmallAnglePdController<Scalar> saa(params, ControllerConfig<Scalar>{});
  EulerState<Scalar> states[4];
  states[1].euler = Vector3<Scalar>(Scalar(1.4), Scalar(1.3), Scalar(0));
  states[1].euler_rate = Vector3<Scalar>(Scalar(9), Scalar(-9), Scalar(3));
  states[2].position.x() = std::numeric_limits<Scalar>::quiet_NaN();
  states[3].velocity.x() = std::numeric_limits<Scalar>::max();
  const TrajectorySample<Scalar> ref;
  ControlOutput<Scalar> out;
  for (const EulerState<Scalar>& x : states) {
    st.step(x, ref, out);
    check(output_finite(out), "st step output finite", scalar, "guard/error state");
    saa.step(x, ref, out);
    check(output_finite(out), "saa step output finite", scalar, "guard/error state");
  }
  const RotorCommand<Scalar> cmd =
      input_to_rotor_speeds(params, Vector4<Scalar>(Scalar(100), Scalar(5), Scalar(-5), Scalar(1)));
  check(all_finite(cmd.speed) && !cmd.status.ok(), "rotor map saturates finitely", scalar, "");
}

template <class Scalar>
void run_all(const char* scalar) {
  const ReferenceDerivatives derivatives[] = {ReferenceDerivatives::kAnalytic,
                                              ReferenceDerivatives::kCommandFilter,
                                              ReferenceDerivatives::kNone};
  const char* derivative_names[] = {"analytic", "command-filter", "none"};
  const TorqueMapping mappings[] = {TorqueMapping::kPaperModel, TorqueMapping::kRigidBody};
  const char* mapping_names[] = {"paper-torque", "rigid-torque"};
  char label[96];
  for (int d = 0; d < 3; ++d) {
    for (int m = 0; m < 2; ++m) {
      ControllerConfig<Scalar> c;
      c.derivatives = derivatives[d];
      c.torque_mapping = mappings[m];
      std::snprintf(label, sizeof label, "st/paper-model/%s/%s", derivative_names[d],
                    mapping_names[m]);
      fly<Scalar, PaperModel<Scalar>, StateTransformationController<Scalar>>(c, scalar, label);
      std::snprintf(label, sizeof label, "st/rigid-body/%s/%s", derivative_names[d],
                    mapping_names[m]);
      fly<Scalar, RigidBodyModel<Scalar>, StateTransformationController<Scalar>>(c, scalar, label);
      std::snprintf(label, sizeof label, "saa/paper-model/%s/%s", derivative_names[d],
                    mapping_names[m]);
      fly<Scalar, PaperModel<Scalar>, SmallAnglePdController<Scalar>>(c, scalar, label);
      std::snprintf(label, sizeof label, "saa/rigid-body/%s/%s", derivative_names[d],
                    mapping_names[m]);
      fly<Scalar, RigidBodyModel<Scalar>, SmallAnglePdController<Scalar>>(c, scalar, label);
    }
  }
  guards_and_errors<Scalar>(scalar);
}

}  // namespace

int main() {
  run_all<float>("float");
  run_all<double>("double");
  if (g_failures != 0) {
    std::fprintf(stderr, "%d check(s) failed\n", g_failures);
    return 1;
  }
  std::printf("no-exceptions/no-RTTI cascade: all outputs finite\n");
  return 0;
}
