/// @file
/// Classical fixed-step fourth-order Runge-Kutta integrator.
///
/// Works on any state type with `State + State` and `Scalar * State` (a fixed-size Eigen
/// vector, EulerState, RigidBodyState, ...). No allocation for fixed-size types.
#pragma once

namespace quadctl {

/// One RK4 step of ẋ = f(t, x) from (t, x) over h. Local error O(h⁵), global O(h⁴).
template <class Scalar, class State, class Derivative>
State rk4_step(const Derivative& f, Scalar t, const State& x, Scalar h) noexcept {
  const Scalar half = h / Scalar(2);
  const State k1 = f(t, x);
  const State k2 = f(t + half, State(x + half * k1));
  const State k3 = f(t + half, State(x + half * k2));
  const State k4 = f(t + h, State(x + h * k3));
  return State(x + (h / Scalar(6)) * State(k1 + Scalar(2) * k2 + Scalar(2) * k3 + k4));
}

/// Integrates ẋ = f(t, x) from t over `duration` in `substeps` equal RK4 steps
/// (substeps < 1 is treated as 1).
template <class Scalar, class State, class Derivative>
State rk4_integrate(const Derivative& f, Scalar t, const State& x, Scalar duration,
                    int substeps) noexcept {
  const int n = substeps < 1 ? 1 : substeps;
  const Scalar h = duration / static_cast<Scalar>(n);
  State state = x;
  for (int i = 0; i < n; ++i) {
    state = rk4_step(f, t + static_cast<Scalar>(i) * h, state, h);
  }
  return state;
}

}  // namespace quadctl
