// Closed-loop tests of the paper's claims on the project's defaults (docs/scenarios-and-metrics.md
// S1–S2, S6; the bars are listed in S7). Each run is the full 20 s scenario at dt = 0.01 s, exactly
// as the demo runs it.
#include <gtest/gtest.h>

#include <quadctl/quadctl.hpp>

namespace {

using quadctl::ReferenceDerivatives;
using quadctl::TorqueMapping;

template <class Scalar, class Controller, class Plant>
quadctl::TrackingSummary<Scalar> fly_circle(
    Scalar degrees, TorqueMapping mapping = TorqueMapping::kPaperModel,
    ReferenceDerivatives d = ReferenceDerivatives::kAnalytic) {
  const quadctl::QuadrotorParameters<Scalar> params;
  quadctl::ControllerConfig<Scalar> config;
  config.torque_mapping = mapping;
  config.derivatives = d;
  Controller controller(params, config);
  const Plant plant(params);
  const auto circle = quadctl::AscendingCircle<Scalar>::from_degrees(degrees, Scalar(20), Scalar(1),
                                                                     Scalar(0.1), Scalar(0));
  quadctl::EulerState<Scalar> start;
  start.position = quadctl::Vector3<Scalar>(Scalar(0), Scalar(1), Scalar(0));
  typename Plant::State state = Plant::from_euler_state(start);
  const quadctl::SimulationConfig<Scalar> timing;  // 20 s, dt = 0.01 s
  quadctl::TrackingMetrics<Scalar> metrics(timing.duration);
  const auto result =
      quadctl::simulate(plant, controller, circle, state, timing, [&](const auto& s) {
        metrics.add(s);
        return true;
      });
  EXPECT_EQ(result.status, quadctl::SimulationStatus::kCompleted);
  EXPECT_EQ(result.periods_run, 2000);
  return metrics.summary();
}

using St = quadctl::StateTransformationControllerd;
using Saa = quadctl::SmallAnglePdControllerd;
using Paper = quadctl::PaperModeld;
using Rigid = quadctl::RigidBodyModeld;

TEST(PaperClaims, Circle720HasNoSignificantDifference) {
  const auto st = fly_circle<double, St, Paper>(720.0);
  const auto saa = fly_circle<double, Saa, Paper>(720.0);
  // Acceptance bar (docs/scenarios-and-metrics.md S7): both below 1 cm in steady state.
  EXPECT_LT(st.steady_rms_error_m, 0.01);
  EXPECT_LT(saa.steady_rms_error_m, 0.01);
  // The transient is the same manoeuvre for both (same gains): RMS over the run within 5 %.
  EXPECT_NEAR(saa.rms_error_m / st.rms_error_m, 1.0, 0.05);
}

TEST(PaperClaims, Circle2160StateTransformationBeatsTheSmallAngleAssumption) {
  const auto st = fly_circle<double, St, Paper>(2160.0);
  const auto saa = fly_circle<double, Saa, Paper>(2160.0);
  // Acceptance bars (docs/scenarios-and-metrics.md S7).
  EXPECT_LE(st.steady_rms_error_m, 0.02);
  EXPECT_GE(saa.steady_rms_error_m, 3.0 * st.steady_rms_error_m);
  // The stretch goal (5 mm, docs/scenarios-and-metrics.md S7); measured 0.10 mm, so 1 mm still
  // leaves a 10x margin while catching a regression of the reference-angle derivatives (without
  // them: 169 mm).
  EXPECT_LE(st.steady_rms_error_m, 0.001);
  // The SAA's steady error is dominated by the missing 1/(cos φ cos θ): with a 19.9° tilt the
  // vertical thrust falls short by g(1 − cos 19.9°) = 0.585 m/s², which the altitude loop
  // (k_p = 1 + k1 k2 = 5) holds as an offset of about 0.117 m. Check that figure within 15 %.
  EXPECT_NEAR(saa.steady_rms_error_m, 0.117, 0.15 * 0.117);
  // The paper's gain rule: similar reference-angle ranges and thrust.
  EXPECT_NEAR(saa.max_ref_tilt_deg / st.max_ref_tilt_deg, 1.0, 0.25);
  EXPECT_NEAR(saa.max_thrust_N / st.max_thrust_N, 1.0, 0.25);
}

TEST(PaperClaims, DefaultsFlyBothScenariosWithoutAnyGuardActing) {
  for (double deg : {720.0, 2160.0}) {
    EXPECT_EQ((fly_circle<double, St, Paper>(deg).guarded_steps), 0) << deg;
    EXPECT_EQ((fly_circle<double, St, Paper>(deg).error_steps), 0) << deg;
    EXPECT_EQ((fly_circle<double, Saa, Paper>(deg).guarded_steps), 0) << deg;
    EXPECT_EQ((fly_circle<double, Saa, Paper>(deg).error_steps), 0) << deg;
  }
}

TEST(PaperClaims, RigidBodyPlantStaysStableOnCircle2160) {
  const auto exact = fly_circle<double, St, Rigid>(2160.0, TorqueMapping::kRigidBody);
  EXPECT_LE(exact.steady_rms_error_m, 0.05);  // acceptance bar (docs/scenarios-and-metrics.md S7)
  // With the exact rigid-body torque map the result matches the paper model's (0.10 mm).
  EXPECT_LE(exact.steady_rms_error_m, 0.001);
  // The paper's torque map ignores the Euler-rate/body-rate difference; still stable.
  const auto paper_map = fly_circle<double, St, Rigid>(2160.0, TorqueMapping::kPaperModel);
  EXPECT_LE(paper_map.steady_rms_error_m, 0.05);
}

TEST(PaperClaims, FloatReproducesTheComparison) {
  using Stf = quadctl::StateTransformationControllerf;
  using Saaf = quadctl::SmallAnglePdControllerf;
  const auto st = fly_circle<float, Stf, quadctl::PaperModelf>(2160.0f);
  const auto saa = fly_circle<float, Saaf, quadctl::PaperModelf>(2160.0f);
  // float carries 7 digits; on a ~2 m trajectory its position resolution is ~1e-7 m, far
  // below the 0.1 mm error, so the same bars hold.
  EXPECT_LE(st.steady_rms_error_m, 0.001f);
  EXPECT_GE(saa.steady_rms_error_m, 3.0f * st.steady_rms_error_m);
}

TEST(PaperClaims, ReferenceAngleDerivativesMatterOnCircle2160) {
  // The ablation of docs/errata.md E6.2: zero derivatives leave a large steady error, the command
  // filter part of it, the analytic derivation almost none.
  const auto analytic = fly_circle<double, St, Paper>(2160.0);
  const auto filtered = fly_circle<double, St, Paper>(2160.0, TorqueMapping::kPaperModel,
                                                      ReferenceDerivatives::kCommandFilter);
  const auto none = fly_circle<double, St, Paper>(2160.0, TorqueMapping::kPaperModel,
                                                  ReferenceDerivatives::kNone);
  EXPECT_LT(analytic.steady_rms_error_m, filtered.steady_rms_error_m);
  EXPECT_LT(filtered.steady_rms_error_m, none.steady_rms_error_m);
  EXPECT_GT(none.steady_rms_error_m, 10.0 * analytic.steady_rms_error_m);
}

}  // namespace
