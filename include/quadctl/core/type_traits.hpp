/// @file
/// The detection idiom the contracts (control/controller_concepts.hpp, model/plant_concept.hpp,
/// trajectory/trajectory_concept.hpp) are written with, in C++17.
#pragma once

#include <type_traits>

namespace quadctl {
namespace detail {

template <class...>
using void_t = void;

/// is_detected<Op, Args...>::value is true when Op<Args...> is a valid type.
template <class AlwaysVoid, template <class...> class Op, class... Args>
struct detector : std::false_type {};
template <template <class...> class Op, class... Args>
struct detector<void_t<Op<Args...>>, Op, Args...> : std::true_type {};
template <template <class...> class Op, class... Args>
using is_detected = detector<void, Op, Args...>;

/// True when Op<Args...> is valid and exactly `Expected`.
template <class Expected, template <class...> class Op, class... Args>
constexpr bool detected_exact() noexcept {
  if constexpr (is_detected<Op, Args...>::value) {
    return std::is_same<Expected, Op<Args...>>::value;
  } else {
    return false;
  }
}

}  // namespace detail
}  // namespace quadctl
