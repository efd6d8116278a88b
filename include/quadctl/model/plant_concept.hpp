/// @file
/// The Plant contract, checked by `is_plant`.
///
/// A Plant for scalar type S is a type P with
/// - `P::State`: a vector space under `+`, `-` and `S * State` (for RK4) with a noexcept
///   `is_finite()`;
/// - `derivative(const State&, const PlantInput<S>&) const noexcept -> State`: the time derivative
///   for held inputs (wrench in body axes, Ωr, and the external force and torque);
/// - `parameters() const noexcept -> const QuadrotorParameters<S>&`: the vehicle it simulates
///   (the rotor map of simulate() turns rotor speeds into the wrench with them);
/// - `static to_euler_state(const State&) noexcept -> EulerState<S>`: what the controllers see;
/// - `static from_euler_state(const EulerState<S>&) noexcept -> State`;
/// - `static in_domain(const State&) noexcept -> bool`: the state is valid (finite, and inside
///   the Euler form's domain |φ|, |θ| < π/2).
/// The conformance test (tests/conformance/plant_conformance.hpp) checks hover as an
/// equilibrium, the round trip through the Euler form, and the derivative against finite
/// differences of an RK4 flight.
#pragma once

#include "quadctl/core/type_traits.hpp"
#include "quadctl/geometry/euler_state.hpp"
#include "quadctl/vehicle/parameters.hpp"
#include "quadctl/vehicle/plant_input.hpp"

#include <type_traits>
#include <utility>

namespace quadctl {
namespace detail {
template <class P>
using plant_state_t = typename P::State;
template <class P, class S>
using plant_derivative_t = decltype(std::declval<const P&>().derivative(
    std::declval<const typename P::State&>(), std::declval<const PlantInput<S>&>()));
template <class P>
using plant_to_euler_t = decltype(P::to_euler_state(std::declval<const typename P::State&>()));
template <class P, class S>
using plant_from_euler_t = decltype(P::from_euler_state(std::declval<const EulerState<S>&>()));
template <class P>
using plant_in_domain_t = decltype(P::in_domain(std::declval<const typename P::State&>()));
template <class P>
using plant_parameters_t = decltype(std::declval<const P&>().parameters());
template <class X, class S>
using vector_space_t =
    decltype(std::declval<const X&>() + std::declval<const X&>(),
             std::declval<const X&>() - std::declval<const X&>(),
             std::declval<S>() * std::declval<const X&>(), std::declval<const X&>().is_finite());

template <class P, class S>
constexpr bool check_plant() noexcept {
  if constexpr (is_detected<plant_state_t, P>::value) {
    using X = typename P::State;
    if constexpr (detected_exact<X, plant_derivative_t, P, S>() &&
                  detected_exact<EulerState<S>, plant_to_euler_t, P>() &&
                  detected_exact<X, plant_from_euler_t, P, S>() &&
                  detected_exact<bool, plant_in_domain_t, P>() &&
                  detected_exact<const QuadrotorParameters<S>&, plant_parameters_t, P>() &&
                  is_detected<vector_space_t, X, S>::value) {
      return noexcept(std::declval<const P&>().derivative(
          std::declval<const X&>(),
          std::declval<const PlantInput<
              S>&>()))&& noexcept(P::
                                      to_euler_state(
                                          std::declval<
                                              const X&>()))&& noexcept(P::
                                                                           in_domain(std::declval<
                                                                                     const X&>()));
    } else {
      return false;
    }
  } else {
    return false;
  }
}
}  // namespace detail

/// True when P fulfils the Plant contract for scalar S.
template <class P, class S>
struct is_plant : std::integral_constant<bool, detail::check_plant<P, S>()> {};

}  // namespace quadctl
