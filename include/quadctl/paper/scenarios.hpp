/// @file
/// The paper's scenarios (docs/scenarios-and-metrics.md S1–S3): ascending circles of radius 1 m
/// climbing at 0.1 m/s, 720° (circle720, small reference angles) or 2160° (circle2160, about 20°
/// of tilt) in 20 s, flown from rest, level, at (0, 1, 0) with yaw 0, sampled every 0.01 s.
///
/// Frame and convention block: world frame E, z up; SI units.
#pragma once

#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/trajectory/ascending_circle.hpp"

namespace quadctl {

/// One of the paper's scenarios: the reference, the start state and the timing.
template <class Scalar>
struct PaperScenario {
  AscendingCircle<Scalar> trajectory;
  EulerState<Scalar> start;              ///< at rest, level, at (0, 1, 0), yaw 0 (S2)
  Scalar duration = Scalar(20);          ///< [s]
  Scalar control_period = Scalar(0.01);  ///< [s], the paper's sampling time (S3)
};

/// The ascending circle of `degrees` over 20 s (r = 1 m, v_z = 0.1 m/s, ψ_d = 0) from the
/// paper's start state.
template <class Scalar>
PaperScenario<Scalar> paper_circle(Scalar degrees) noexcept {
  PaperScenario<Scalar> s{
      AscendingCircle<Scalar>::from_degrees(degrees, Scalar(20), Scalar(1), Scalar(0.1), Scalar(0)),
      EulerState<Scalar>{}, Scalar(20), Scalar(0.01)};
  s.start.position = Vector3<Scalar>(Scalar(0), Scalar(1), Scalar(0));
  return s;
}

/// circle720: "small reference angles" (the paper's Figs. 2–5).
template <class Scalar>
PaperScenario<Scalar> circle720() noexcept {
  return paper_circle(Scalar(720));
}

/// circle2160: about 20° of tilt in steady state (the paper's Figs. 6–9).
template <class Scalar>
PaperScenario<Scalar> circle2160() noexcept {
  return paper_circle(Scalar(2160));
}

}  // namespace quadctl
