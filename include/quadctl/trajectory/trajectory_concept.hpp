/// @file
/// The Trajectory contract, checked by `is_trajectory`.
///
/// A Trajectory for scalar type S is a type T whose const member `sample(S t)` is noexcept and
/// returns `TrajectorySample<S>`: the reference at time t [s] with position, velocity,
/// acceleration, jerk and snap [m, m/s, m/s², m/s³, m/s⁴] and yaw with its first two
/// derivatives, every field consistent with the time derivative of the one before it (the
/// conformance test checks this by central differences) and finite for every finite t.
#pragma once

#include "quadctl/core/type_traits.hpp"
#include "quadctl/trajectory/trajectory_sample.hpp"

#include <type_traits>
#include <utility>

namespace quadctl {
namespace detail {
template <class T, class S>
using sample_t = decltype(std::declval<const T&>().sample(std::declval<S>()));

template <class T, class S>
constexpr bool check_trajectory() noexcept {
  if constexpr (detected_exact<TrajectorySample<S>, sample_t, T, S>()) {
    return noexcept(std::declval<const T&>().sample(std::declval<S>()));
  } else {
    return false;
  }
}
}  // namespace detail

/// True when T fulfils the Trajectory contract for scalar S.
template <class T, class S>
struct is_trajectory : std::integral_constant<bool, detail::check_trajectory<T, S>()> {};

}  // namespace quadctl
