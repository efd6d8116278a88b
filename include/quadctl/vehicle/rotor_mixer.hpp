/// @file
/// The rotor stage of a controller (its mixer): the wrench (u1..u4) → four rotor speeds within
/// their limits, with the saturation priorities, and rotor speeds → the wrench they give. Two
/// implementations of one contract (is_rotor_mixer), chosen as the controllers' last template
/// parameter:
/// - PlusRotorMixer: the library's "+" layout in closed form (vehicle/rotor_map.hpp); the
///   paper's, and the default of every controller.
/// - LayoutRotorMixer: any quadrotor layout (x_layout, or a custom `RotorLayout<Scalar, 4>`)
///   through the general allocator of vehicle/rotor_allocation.hpp, with the same priorities.
///
/// Frame and convention block
/// - Body frame FLU; u = (u1, u2, u3, u4) = (thrust along body +z [N], torques about body +x,
///   +y, +z [N m]); rotor speeds Ω_i ≥ 0 [rad/s] in the layout's numbering
///   (vehicle/rotor_layout.hpp); Ωr = Σ spin_i Ω_i [rad/s].
/// - Contract of a mixer M for scalar S (checked by is_rotor_mixer):
///   `M::kName` (const char*), `validation()` → Validation (the mixer is usable),
///   `mix(params, u)` → `RotorCommand<S>` (speeds within the limits, the wrench and Ωr they
///   give, the saturation flags; noexcept), `input(params, speed)` → `PlantInput<S>` (the
///   forward map; noexcept). `params` are the controller's parameters (the closed-form "+"
///   map reads b, l, d and the speed limits from them; a layout carries its own).
#pragma once

#include "quadctl/core/math.hpp"
#include "quadctl/core/status.hpp"
#include "quadctl/core/type_traits.hpp"
#include "quadctl/core/validation.hpp"
#include "quadctl/vehicle/parameters.hpp"
#include "quadctl/vehicle/plant_input.hpp"
#include "quadctl/vehicle/rotor_allocation.hpp"
#include "quadctl/vehicle/rotor_layout.hpp"
#include "quadctl/vehicle/rotor_map.hpp"

#include <type_traits>
#include <utility>

namespace quadctl {

/// The "+" layout's closed-form rotor map (vehicle/rotor_map.hpp) as a mixer. Holds only the
/// precomputed reciprocals; the parameters come with each call.
template <class Scalar>
class PlusRotorMixer {
 public:
  static constexpr const char* kName = "plus";

  explicit PlusRotorMixer(const QuadrotorParameters<Scalar>& params) noexcept : coeff_(params) {}

  /// Always usable (the parameters are validated by the controller that owns the mixer).
  Validation validation() const noexcept { return Validation::pass(); }

  /// input_to_rotor_speeds of vehicle/rotor_map.hpp: the same speeds, flags and wrench.
  RotorCommand<Scalar> mix(const QuadrotorParameters<Scalar>& params,
                           const Vector4<Scalar>& u) const noexcept {
    return detail::input_to_rotor_speeds(params, coeff_, u);
  }

  /// rotor_speeds_to_input of vehicle/rotor_map.hpp.
  PlantInput<Scalar> input(const QuadrotorParameters<Scalar>& params,
                           const Vector4<Scalar>& speed) const noexcept {
    return rotor_speeds_to_input(params, speed);
  }

 private:
  detail::RotorMapCoefficients<Scalar> coeff_;
};

/// Any quadrotor layout as a mixer: `RotorAllocator<Scalar, 4>` (vehicle/rotor_allocation.hpp),
/// whose priorities are those of the "+" map (roll/pitch, then thrust, then yaw). The layout's
/// own thrust and drag factors and speed limits are used; the parameters only give the hover
/// thrust m g of the non-finite fallback.
template <class Scalar>
class LayoutRotorMixer {
 public:
  static constexpr const char* kName = "layout";

  /// @param params the vehicle (m g is the hover thrust of the fallback).
  /// @param layout the rotors; x_layout(params) for an X frame.
  LayoutRotorMixer(const QuadrotorParameters<Scalar>& params,
                   const RotorLayout<Scalar, 4>& layout) noexcept
      : allocator_(layout, params.mass * params.gravity) {}

  /// Why the layout is unusable (RotorAllocator::validation()); a controller with an unusable
  /// mixer reports kInvalidConfiguration.
  Validation validation() const noexcept { return allocator_.validation(); }

  /// RotorAllocator::allocate: speeds within the limits, the wrench E Ω² they give, the flags.
  RotorCommand<Scalar> mix(const QuadrotorParameters<Scalar>& /*params*/,
                           const Vector4<Scalar>& u) const noexcept {
    const RotorAllocation<Scalar, 4> a = allocator_.allocate(u);
    RotorCommand<Scalar> cmd;
    cmd.speed = a.speed;
    cmd.achieved = a.achieved;
    cmd.status = a.status;
    return cmd;
  }

  /// E Ω² and Ωr = Σ spin_i Ω_i of the layout.
  PlantInput<Scalar> input(const QuadrotorParameters<Scalar>& /*params*/,
                           const Vector4<Scalar>& speed) const noexcept {
    return allocator_.input(speed);
  }

  const RotorLayout<Scalar, 4>& layout() const noexcept { return allocator_.layout(); }
  const RotorAllocator<Scalar, 4>& allocator() const noexcept { return allocator_; }

 private:
  RotorAllocator<Scalar, 4> allocator_;
};

namespace detail {

template <class M>
using mixer_name_t = decltype(M::kName);
template <class M>
using mixer_validation_t = decltype(std::declval<const M&>().validation());
template <class M, class S>
using mixer_mix_t = decltype(std::declval<const M&>().mix(
    std::declval<const QuadrotorParameters<S>&>(), std::declval<const Vector4<S>&>()));
template <class M, class S>
using mixer_input_t = decltype(std::declval<const M&>().input(
    std::declval<const QuadrotorParameters<S>&>(), std::declval<const Vector4<S>&>()));

template <class M, class S>
constexpr bool check_rotor_mixer() noexcept {
  if constexpr (detected_exact<const char* const, mixer_name_t, M>() &&
                detected_exact<Validation, mixer_validation_t, M>() &&
                detected_exact<RotorCommand<S>, mixer_mix_t, M, S>() &&
                detected_exact<PlantInput<S>, mixer_input_t, M, S>()) {
    const bool mix_noexcept = noexcept(std::declval<const M&>().mix(
        std::declval<const QuadrotorParameters<S>&>(), std::declval<const Vector4<S>&>()));
    const bool input_noexcept = noexcept(std::declval<const M&>().input(
        std::declval<const QuadrotorParameters<S>&>(), std::declval<const Vector4<S>&>()));
    return mix_noexcept && input_noexcept;
  } else {
    return false;
  }
}

}  // namespace detail

namespace detail {

/// Ωr of measured rotor speeds through `mixer` into `omega_r`; non-finite speeds leave it and
/// give kNonFiniteState, negative ones kInvalidConfiguration (the controllers'
/// set_measured_rotor_speed()).
template <class Scalar, class Mixer>
Status measured_residual_speed(const Mixer& mixer, const QuadrotorParameters<Scalar>& params,
                               const Vector4<Scalar>& measured, Scalar& omega_r) noexcept {
  Status s;
  if (!all_finite(measured)) {
    s.set(StatusFlag::kNonFiniteState);
  } else if (!(measured.minCoeff() >= Scalar(0))) {
    s.set(StatusFlag::kInvalidConfiguration);
  } else {
    omega_r = mixer.input(params, measured).omega_r;
  }
  return s;
}

}  // namespace detail

/// True when M fulfils the mixer contract of the file comment for scalar S.
template <class M, class S>
struct is_rotor_mixer : std::integral_constant<bool, detail::check_rotor_mixer<M, S>()> {};

}  // namespace quadctl
