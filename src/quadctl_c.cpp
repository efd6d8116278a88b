/// @file
/// The C API of include/quadctl/c/quadctl_c.h over the header-only C++ library: the one C++
/// file a C firmware compiles (C++17, Eigen on the include path; -fno-exceptions -fno-rtti
/// work). No heap (placement new into the caller's quadctl_controller), no exceptions, no RTTI,
/// no virtual call: quadctl_step() dispatches on the stored kind with a switch (and the
/// controller's mixer on the layout with a branch, LayoutChoiceMixer) and calls the C++
/// controller's VehicleState step, so its output is bit for bit the C++ controller's:
/// StateTransformationController<float> etc. for the "+" layout (PlusRotorMixer),
/// StateTransformationController<float, LayoutRotorMixer<float>> built with x_layout(params)
/// etc. for the X layout (tests/c_api checks both).
///
/// Keeping the C mirror in step with the C++ types: every mirrored C++ struct is checked here at
/// compile time for its number of members (and the status bits and option values for their
/// values), so a field added to a C++ configuration stops this file from compiling with a
/// message naming the C struct to extend. The C defaults are never typed in: they are copied
/// from the C++ default-constructed values.
#include "quadctl/c/quadctl_c.h"

#include "quadctl/control/cascade_controller.hpp"
#include "quadctl/control/controller_config.hpp"
#include "quadctl/control/geometric_controller.hpp"
#include "quadctl/core/status.hpp"
#include "quadctl/geometry/frames.hpp"
#include "quadctl/paper/small_angle_law.hpp"
#include "quadctl/vehicle/rotor_layout.hpp"
#include "quadctl/vehicle/rotor_mixer.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <new>
#include <type_traits>
#include <utility>

// Which controller kinds this build contains (all by default). A firmware that flies one kind
// saves flash by compiling this file with the others set to 0 (e.g.
// -DQUADCTL_C_ENABLE_SAA_PD=0); quadctl_init() then rejects a kind left out ("kind").
#ifndef QUADCTL_C_ENABLE_STATE_TRANSFORMATION
#define QUADCTL_C_ENABLE_STATE_TRANSFORMATION 1
#endif
#ifndef QUADCTL_C_ENABLE_SAA_PD
#define QUADCTL_C_ENABLE_SAA_PD 1
#endif
#ifndef QUADCTL_C_ENABLE_GEOMETRIC
#define QUADCTL_C_ENABLE_GEOMETRIC 1
#endif
#ifndef QUADCTL_C_ENABLE_STATE_TRANSFORMATION_SO3
#define QUADCTL_C_ENABLE_STATE_TRANSFORMATION_SO3 1
#endif

// Whether this build contains the X layout (QUADCTL_LAYOUT_X) for the kinds it contains
// (default 1). With 0 only the "+" layout is compiled (the controllers use PlusRotorMixer
// alone), quadctl_init() rejects QUADCTL_LAYOUT_X ("layout"), and the general rotor allocator
// (vehicle/rotor_allocation.hpp) is not linked: about 13.7 kB less code on a Cortex-M4F
// (docs/c-api.md K8).
#ifndef QUADCTL_C_ENABLE_LAYOUT_X
#define QUADCTL_C_ENABLE_LAYOUT_X 1
#endif

#if !(QUADCTL_C_ENABLE_STATE_TRANSFORMATION || QUADCTL_C_ENABLE_SAA_PD || \
      QUADCTL_C_ENABLE_GEOMETRIC || QUADCTL_C_ENABLE_STATE_TRANSFORMATION_SO3)
#error "quadctl_c.cpp: every controller kind is disabled (QUADCTL_C_ENABLE_*)"
#endif

namespace {

using namespace quadctl;

// ------------------------------------------------------------------------------------------
// Compile-time checks of the mirror.

// Number of direct members of an aggregate: the largest N for which T{f_1, ..., f_N} compiles
// with an argument that converts to anything (each one initialises one whole member).
struct AnyField {
  template <class T>
  operator T() const noexcept;  // declared only: used in unevaluated contexts
};

template <class T, class Seq, class = void>
struct BraceConstructible : std::false_type {};
template <class T, std::size_t... I>
struct BraceConstructible<T, std::index_sequence<I...>,
                          std::void_t<decltype(T{(static_cast<void>(I), AnyField{})...})>>
    : std::true_type {};

template <class T, std::size_t N = 0>
constexpr std::size_t member_count() noexcept {
  if constexpr (BraceConstructible<T, std::make_index_sequence<N + 1>>::value) {
    return member_count<T, N + 1>();
  } else {
    return N;
  }
}

#define QUADCTL_C_MIRRORS(cpp_type, count, c_type)                                       \
  static_assert(member_count<cpp_type>() == (count),                                     \
                #cpp_type " gained or lost a member: extend the C mirror " #c_type       \
                          " in include/quadctl/c/quadctl_c.h and its copy functions in " \
                          "src/quadctl_c.cpp (and the expected count here), then docs/c-api.md")

QUADCTL_C_MIRRORS(QuadrotorParameters<float>, 11, quadctl_params);
QUADCTL_C_MIRRORS(BacksteppingGains<float>, 10, quadctl_backstepping_gains);
QUADCTL_C_MIRRORS(PdGains<float>, 2, quadctl_pd_gains);
QUADCTL_C_MIRRORS(ControllerLimits<float>, 3, quadctl_limits);
QUADCTL_C_MIRRORS(EstimationConfig<float>, 12, quadctl_estimation);
QUADCTL_C_MIRRORS(ControllerConfig<float>, 8, quadctl_config);
QUADCTL_C_MIRRORS(GeometricGains<float>, 4, quadctl_geometric_gains);
QUADCTL_C_MIRRORS(GeometricConfig<float>, 3, quadctl_config);
QUADCTL_C_MIRRORS(VehicleState<float>, 4, quadctl_state);
QUADCTL_C_MIRRORS(TrajectorySample<float>, 8, quadctl_reference);
QUADCTL_C_MIRRORS(TrackingErrors<float>, 6, quadctl_tracking_errors);
QUADCTL_C_MIRRORS(ControlOutput<float>, 11, quadctl_output);
#undef QUADCTL_C_MIRRORS

// The sizes, as a second line of defence (a float member is 4 bytes on every target).
static_assert(sizeof(QuadrotorParameters<float>) == sizeof(quadctl_params),
              "QuadrotorParameters<float> and quadctl_params differ: extend the C mirror");
static_assert(sizeof(BacksteppingGains<float>) == sizeof(quadctl_backstepping_gains) &&
                  sizeof(PdGains<float>) == sizeof(quadctl_pd_gains) &&
                  sizeof(ControllerLimits<float>) == sizeof(quadctl_limits) &&
                  sizeof(GeometricGains<float>) == sizeof(quadctl_geometric_gains) &&
                  sizeof(TrajectorySample<float>) == sizeof(quadctl_reference),
              "a mirrored C++ struct changed size: extend its C mirror in quadctl_c.h");

// Status bits.
#define QUADCTL_C_SAME_BIT(c_bit, flag)                                  \
  static_assert((c_bit) == static_cast<std::uint32_t>(StatusFlag::flag), \
                #c_bit " differs from quadctl::StatusFlag::" #flag)
QUADCTL_C_SAME_BIT(QUADCTL_STATUS_REFERENCE_TILT_LIMITED, kReferenceTiltLimited);
QUADCTL_C_SAME_BIT(QUADCTL_STATUS_COLLECTIVE_ACCELERATION_FLOOR, kCollectiveAccelerationFloor);
QUADCTL_C_SAME_BIT(QUADCTL_STATUS_TILT_COMPENSATION_LIMITED, kTiltCompensationLimited);
QUADCTL_C_SAME_BIT(QUADCTL_STATUS_THRUST_SATURATED, kThrustSaturated);
QUADCTL_C_SAME_BIT(QUADCTL_STATUS_ROLL_PITCH_TORQUE_SATURATED, kRollPitchTorqueSaturated);
QUADCTL_C_SAME_BIT(QUADCTL_STATUS_YAW_TORQUE_SATURATED, kYawTorqueSaturated);
QUADCTL_C_SAME_BIT(QUADCTL_STATUS_ATTITUDE_OUT_OF_DOMAIN, kAttitudeOutOfDomain);
QUADCTL_C_SAME_BIT(QUADCTL_STATUS_NON_FINITE_STATE, kNonFiniteState);
QUADCTL_C_SAME_BIT(QUADCTL_STATUS_NON_FINITE_REFERENCE, kNonFiniteReference);
QUADCTL_C_SAME_BIT(QUADCTL_STATUS_NON_FINITE_COMMAND, kNonFiniteCommand);
QUADCTL_C_SAME_BIT(QUADCTL_STATUS_INVALID_CONFIGURATION, kInvalidConfiguration);
#undef QUADCTL_C_SAME_BIT
static_assert(QUADCTL_STATUS_ERROR_MASK == Status::kErrorMask,
              "QUADCTL_STATUS_ERROR_MASK differs from quadctl::Status::kErrorMask");

constexpr std::uint32_t kMirroredBits[] = {
    QUADCTL_STATUS_REFERENCE_TILT_LIMITED,      QUADCTL_STATUS_COLLECTIVE_ACCELERATION_FLOOR,
    QUADCTL_STATUS_TILT_COMPENSATION_LIMITED,   QUADCTL_STATUS_THRUST_SATURATED,
    QUADCTL_STATUS_ROLL_PITCH_TORQUE_SATURATED, QUADCTL_STATUS_YAW_TORQUE_SATURATED,
    QUADCTL_STATUS_ATTITUDE_OUT_OF_DOMAIN,      QUADCTL_STATUS_NON_FINITE_STATE,
    QUADCTL_STATUS_NON_FINITE_REFERENCE,        QUADCTL_STATUS_NON_FINITE_COMMAND,
    QUADCTL_STATUS_INVALID_CONFIGURATION,
};
constexpr bool every_flag_mirrored() noexcept {
  for (const StatusFlag flag : kAllStatusFlags) {
    bool found = false;
    for (const std::uint32_t bit : kMirroredBits)
      found = found || bit == static_cast<std::uint32_t>(flag);
    if (!found || static_cast<std::uint32_t>(flag) == QUADCTL_STATUS_INVALID_ARGUMENT) return false;
  }
  return sizeof(kAllStatusFlags) / sizeof(kAllStatusFlags[0]) ==
         sizeof(kMirroredBits) / sizeof(kMirroredBits[0]);
}
static_assert(every_flag_mirrored(),
              "quadctl::StatusFlag gained a flag (or took the C API's INVALID_ARGUMENT bit): add "
              "its QUADCTL_STATUS_ define to quadctl_c.h, to kMirroredBits and to docs/c-api.md");

// Option values.
static_assert(QUADCTL_DERIVATIVES_ANALYTIC == static_cast<int>(ReferenceDerivatives::kAnalytic) &&
                  QUADCTL_DERIVATIVES_COMMAND_FILTER ==
                      static_cast<int>(ReferenceDerivatives::kCommandFilter) &&
                  QUADCTL_DERIVATIVES_NONE == static_cast<int>(ReferenceDerivatives::kNone) &&
                  QUADCTL_DERIVATIVES_FLATNESS == static_cast<int>(ReferenceDerivatives::kFlatness),
              "QUADCTL_DERIVATIVES_* differ from quadctl::ReferenceDerivatives");
static_assert(QUADCTL_TORQUE_MAPPING_PAPER_MODEL == static_cast<int>(TorqueMapping::kPaperModel) &&
                  QUADCTL_TORQUE_MAPPING_RIGID_BODY == static_cast<int>(TorqueMapping::kRigidBody),
              "QUADCTL_TORQUE_MAPPING_* differ from quadctl::TorqueMapping");
static_assert(QUADCTL_FORCE_ESTIMATION_OFF == static_cast<int>(ForceEstimation::kOff) &&
                  QUADCTL_FORCE_ESTIMATION_INTEGRAL ==
                      static_cast<int>(ForceEstimation::kIntegral) &&
                  QUADCTL_FORCE_ESTIMATION_OBSERVER == static_cast<int>(ForceEstimation::kObserver),
              "QUADCTL_FORCE_ESTIMATION_* differ from quadctl::ForceEstimation");
static_assert(QUADCTL_TORQUE_ESTIMATION_OFF == static_cast<int>(TorqueEstimation::kOff) &&
                  QUADCTL_TORQUE_ESTIMATION_OBSERVER ==
                      static_cast<int>(TorqueEstimation::kObserver) &&
                  QUADCTL_TORQUE_ESTIMATION_INERTIA_SCALE ==
                      static_cast<int>(TorqueEstimation::kInertiaScale),
              "QUADCTL_TORQUE_ESTIMATION_* differ from quadctl::TorqueEstimation");
static_assert(std::is_same<std::underlying_type_t<ReferenceDerivatives>, int>::value &&
                  std::is_same<std::underlying_type_t<TorqueMapping>, int>::value &&
                  std::is_same<std::underlying_type_t<ForceEstimation>, int>::value &&
                  std::is_same<std::underlying_type_t<TorqueEstimation>, int>::value,
              "an option enum's underlying type changed: every int32_t value must convert");
static_assert(QUADCTL_LAYOUT_PLUS == static_cast<int>(QuadrotorFrame::kPlus) &&
                  QUADCTL_LAYOUT_X == static_cast<int>(QuadrotorFrame::kX),
              "QUADCTL_LAYOUT_* differ from quadctl::QuadrotorFrame");

// ------------------------------------------------------------------------------------------
// The controllers and the storage.

/// The rotor stage of the C API's controllers: the layout chosen at run time (quadctl_config.
/// layout), one controller instantiation per kind for both layouts. It holds both mixers and
/// calls one: PlusRotorMixer<float> for QUADCTL_LAYOUT_PLUS, LayoutRotorMixer<float> over
/// x_layout(params) for QUADCTL_LAYOUT_X, so that a step is bit for bit the one of the C++
/// controller with that mixer (StateTransformationController<float>, or
/// StateTransformationController<float, LayoutRotorMixer<float>> built with x_layout(params)).
/// One branch per call instead of a second instantiation of every controller: the general
/// allocator is linked once, not the cascade twice.
class LayoutChoiceMixer {
 public:
  static constexpr const char* kName = "c_api";

  /// @param layout QUADCTL_LAYOUT_PLUS or QUADCTL_LAYOUT_X (validated by quadctl_init()). The
  ///        unused LayoutRotorMixer of the "+" layout is built over plus_layout(params).
  LayoutChoiceMixer(const QuadrotorParameters<float>& params, std::int32_t layout) noexcept
      : x_(layout == QUADCTL_LAYOUT_X),
        plus_(params),
        general_(params, x_ ? x_layout(params) : plus_layout(params)) {}

  Validation validation() const noexcept { return x_ ? general_.validation() : plus_.validation(); }
  RotorCommand<float> mix(const QuadrotorParameters<float>& params,
                          const Vector4<float>& u) const noexcept {
    return x_ ? general_.mix(params, u) : plus_.mix(params, u);
  }
  PlantInput<float> input(const QuadrotorParameters<float>& params,
                          const Vector4<float>& speed) const noexcept {
    return x_ ? general_.input(params, speed) : plus_.input(params, speed);
  }

 private:
  bool x_;
  PlusRotorMixer<float> plus_;
  LayoutRotorMixer<float> general_;
};
static_assert(is_rotor_mixer<LayoutChoiceMixer, float>::value,
              "LayoutChoiceMixer must fulfil the mixer contract (vehicle/rotor_mixer.hpp)");

#if QUADCTL_C_ENABLE_LAYOUT_X
using CMixer = LayoutChoiceMixer;
CMixer make_mixer(const QuadrotorParameters<float>& p, std::int32_t layout) noexcept {
  return CMixer(p, layout);
}
#else
using CMixer = PlusRotorMixer<float>;  // the "+" layout only
CMixer make_mixer(const QuadrotorParameters<float>& p, std::int32_t /*layout*/) noexcept {
  return CMixer(p);
}
#endif

using StController = StateTransformationController<float, CMixer>;
using SaaController = SmallAnglePdController<float, CMixer>;
using GeoController = GeometricController<float, CMixer>;
using So3Controller = StateTransformationSo3Controller<float, CMixer>;

// The largest controllers (with both mixers), whether compiled in or not: the storage size is
// one ABI for every build.
using StLargest = StateTransformationController<float, LayoutChoiceMixer>;
using SaaLargest = SmallAnglePdController<float, LayoutChoiceMixer>;
using GeoLargest = GeometricController<float, LayoutChoiceMixer>;
using So3Largest = StateTransformationSo3Controller<float, LayoutChoiceMixer>;

template <class... T>
constexpr std::size_t max_of(std::size_t a, T... rest) noexcept {
  std::size_t m = a;
  for (const std::size_t v : {rest...}) m = v > m ? v : m;
  return m;
}
constexpr std::size_t kObjectSize = max_of(
    sizeof(StController), sizeof(SaaController), sizeof(GeoController), sizeof(So3Controller),
    sizeof(StLargest), sizeof(SaaLargest), sizeof(GeoLargest), sizeof(So3Largest));
constexpr std::size_t kObjectAlign = max_of(
    alignof(StController), alignof(SaaController), alignof(GeoController), alignof(So3Controller),
    alignof(StLargest), alignof(SaaLargest), alignof(GeoLargest), alignof(So3Largest));

// No destructor is ever run (re-initialisation constructs over the old object).
static_assert(std::is_trivially_destructible<StController>::value &&
                  std::is_trivially_destructible<SaaController>::value &&
                  std::is_trivially_destructible<GeoController>::value &&
                  std::is_trivially_destructible<So3Controller>::value,
              "a controller is no longer trivially destructible: quadctl_init must destroy the "
              "previous object (and a quadctl_destroy() is needed)");

constexpr std::uint32_t kMagic = 0x51C7C0DEu;
constexpr std::int32_t kNoController = -1;

/// What quadctl_init() constructs at the start of the storage: a header, then room for the
/// controller, which is placed at the first multiple of kObjectAlign in it. The controllers
/// need more alignment than a C89 union guarantees on some targets (Eigen's fixed-size
/// vectors ask for 16 bytes; alignof(double) is 8 on 32-bit ARM), so the object is aligned
/// inside the storage rather than by the storage's type.
struct Slot {
  std::uint32_t magic;  ///< kMagic once initialised
  std::int32_t kind;    ///< QUADCTL_KIND_*, or kNoController (init failed before construction)
  std::int32_t layout;  ///< QUADCTL_LAYOUT_* (meaningful when kind is not kNoController)
  unsigned char room[kObjectAlign - 1 + kObjectSize];  ///< the object, at object_address()
};

static_assert(sizeof(Slot) <= QUADCTL_CONTROLLER_STORAGE_SIZE,
              "a C++ controller no longer fits QUADCTL_CONTROLLER_STORAGE_SIZE: raise it in "
              "quadctl_c.h (an ABI change: every C file must be rebuilt) and in docs/c-api.md");
static_assert(alignof(Slot) <= alignof(quadctl_controller),
              "quadctl_controller is not aligned enough for the C API's header");
static_assert((kObjectAlign & (kObjectAlign - 1u)) == 0u, "alignments are powers of two");
static_assert(std::is_trivially_default_constructible<Slot>::value &&
                  std::is_trivially_destructible<Slot>::value,
              "Slot must stay a trivial header");

// The storage's bytes, without a member access through `c` (which may be misaligned: then it
// is refused, never dereferenced as a quadctl_controller).
unsigned char* bytes_of(quadctl_controller* c) noexcept {
  return reinterpret_cast<unsigned char*>(c);
}
const unsigned char* bytes_of(const quadctl_controller* c) noexcept {
  return reinterpret_cast<const unsigned char*>(c);
}
bool aligned(const quadctl_controller* c) noexcept {
  return reinterpret_cast<std::uintptr_t>(c) % alignof(Slot) == 0u;
}

/// The initialised slot of `c`, or nullptr (NULL, misaligned or never initialised).
const Slot* find_slot(const quadctl_controller* c) noexcept {
  if (c == nullptr || !aligned(c)) return nullptr;
  std::uint32_t magic = 0u;
  std::memcpy(&magic, bytes_of(c), sizeof magic);
  if (magic != kMagic) return nullptr;
  return std::launder(reinterpret_cast<const Slot*>(bytes_of(c)));
}
Slot* find_slot(quadctl_controller* c) noexcept {
  return const_cast<Slot*>(find_slot(static_cast<const quadctl_controller*>(c)));
}

/// The status bits that refuse a call on `slot`: INVALID_ARGUMENT without a controller,
/// INVALID_CONFIGURATION when its quadctl_init() failed; 0 when it can run.
std::uint32_t refusal(const Slot* slot) noexcept {
  if (slot == nullptr) return QUADCTL_STATUS_INVALID_ARGUMENT;
  return slot->kind == kNoController ? QUADCTL_STATUS_INVALID_CONFIGURATION : 0u;
}

/// Where the controller lives: the first multiple of kObjectAlign in slot.room (the storage
/// never moves, so this is the same address at every call).
template <class Byte>
Byte* object_address(Byte* room) noexcept {
  const std::size_t misalignment = reinterpret_cast<std::uintptr_t>(room) % kObjectAlign;
  return room + (misalignment == 0u ? 0u : kObjectAlign - misalignment);
}

template <class Controller>
Controller& object_of(Slot& slot) noexcept {
  return *std::launder(reinterpret_cast<Controller*>(object_address(slot.room)));
}
template <class Controller>
const Controller& object_of(const Slot& slot) noexcept {
  return *std::launder(reinterpret_cast<const Controller*>(object_address(slot.room)));
}

/// Calls f(controller) for the slot's controller; returns false when it holds none.
template <class SlotT, class F>
bool visit(SlotT& slot, F&& f) noexcept {
  switch (slot.kind) {
#if QUADCTL_C_ENABLE_STATE_TRANSFORMATION
    case QUADCTL_KIND_STATE_TRANSFORMATION:
      f(object_of<StController>(slot));
      return true;
#endif
#if QUADCTL_C_ENABLE_SAA_PD
    case QUADCTL_KIND_SAA_PD:
      f(object_of<SaaController>(slot));
      return true;
#endif
#if QUADCTL_C_ENABLE_GEOMETRIC
    case QUADCTL_KIND_GEOMETRIC:
      f(object_of<GeoController>(slot));
      return true;
#endif
#if QUADCTL_C_ENABLE_STATE_TRANSFORMATION_SO3
    case QUADCTL_KIND_STATE_TRANSFORMATION_SO3:
      f(object_of<So3Controller>(slot));
      return true;
#endif
    default:
      return false;
  }
}

bool known_kind(std::int32_t kind) noexcept { return kind >= 0 && kind < QUADCTL_KIND_COUNT; }

/// Whether this build contains the kind (QUADCTL_C_ENABLE_*).
bool compiled_in(std::int32_t kind) noexcept {
  switch (kind) {
    case QUADCTL_KIND_STATE_TRANSFORMATION:
      return QUADCTL_C_ENABLE_STATE_TRANSFORMATION != 0;
    case QUADCTL_KIND_SAA_PD:
      return QUADCTL_C_ENABLE_SAA_PD != 0;
    case QUADCTL_KIND_GEOMETRIC:
      return QUADCTL_C_ENABLE_GEOMETRIC != 0;
    case QUADCTL_KIND_STATE_TRANSFORMATION_SO3:
      return QUADCTL_C_ENABLE_STATE_TRANSFORMATION_SO3 != 0;
    default:
      return false;
  }
}

bool known_layout(std::int32_t layout) noexcept {
  return layout >= 0 && layout < QUADCTL_LAYOUT_COUNT;
}

/// Whether this build contains the layout (QUADCTL_C_ENABLE_LAYOUT_X).
bool layout_compiled_in(std::int32_t layout) noexcept {
  return layout == QUADCTL_LAYOUT_PLUS || QUADCTL_C_ENABLE_LAYOUT_X != 0;
}

// ------------------------------------------------------------------------------------------
// Copies between the C structs and the C++ types, member by member (the counts above).

template <std::size_t N>
void copy_out(const Eigen::Matrix<float, static_cast<int>(N), 1>& v, float (&out)[N]) noexcept {
  for (std::size_t i = 0; i < N; ++i) out[i] = v(static_cast<Eigen::Index>(i));
}
template <std::size_t N>
Eigen::Matrix<float, static_cast<int>(N), 1> vector_of(const float (&in)[N]) noexcept {
  Eigen::Matrix<float, static_cast<int>(N), 1> v;
  for (std::size_t i = 0; i < N; ++i) v(static_cast<Eigen::Index>(i)) = in[i];
  return v;
}

quadctl_params to_c(const QuadrotorParameters<float>& p) noexcept {
  quadctl_params c;
  c.mass = p.mass;
  c.gravity = p.gravity;
  c.inertia_xx = p.inertia_xx;
  c.inertia_yy = p.inertia_yy;
  c.inertia_zz = p.inertia_zz;
  c.rotor_inertia = p.rotor_inertia;
  c.arm_length = p.arm_length;
  c.thrust_factor = p.thrust_factor;
  c.drag_factor = p.drag_factor;
  c.min_rotor_speed = p.min_rotor_speed;
  c.max_rotor_speed = p.max_rotor_speed;
  return c;
}

QuadrotorParameters<float> to_cpp(const quadctl_params& c) noexcept {
  QuadrotorParameters<float> p;
  p.mass = c.mass;
  p.gravity = c.gravity;
  p.inertia_xx = c.inertia_xx;
  p.inertia_yy = c.inertia_yy;
  p.inertia_zz = c.inertia_zz;
  p.rotor_inertia = c.rotor_inertia;
  p.arm_length = c.arm_length;
  p.thrust_factor = c.thrust_factor;
  p.drag_factor = c.drag_factor;
  p.min_rotor_speed = c.min_rotor_speed;
  p.max_rotor_speed = c.max_rotor_speed;
  return p;
}

quadctl_limits to_c(const ControllerLimits<float>& l) noexcept {
  quadctl_limits c;
  c.max_reference_tilt = l.max_reference_tilt;
  c.min_collective_acceleration = l.min_collective_acceleration;
  c.min_tilt_cosine = l.min_tilt_cosine;
  return c;
}

ControllerLimits<float> to_cpp(const quadctl_limits& c) noexcept {
  ControllerLimits<float> l;
  l.max_reference_tilt = c.max_reference_tilt;
  l.min_collective_acceleration = c.min_collective_acceleration;
  l.min_tilt_cosine = c.min_tilt_cosine;
  return l;
}

/// The cascade's fields of `c` from a ControllerConfig (kind and geometric_gains untouched).
void set_cascade(const ControllerConfig<float>& cfg, quadctl_config& c) noexcept {
  const BacksteppingGains<float>& g = cfg.gains;
  c.gains.k1 = g.k1;
  c.gains.k2 = g.k2;
  c.gains.k3 = g.k3;
  c.gains.k4 = g.k4;
  c.gains.k7 = g.k7;
  c.gains.k8 = g.k8;
  c.gains.k9 = g.k9;
  c.gains.k10 = g.k10;
  c.gains.k11 = g.k11;
  c.gains.k12 = g.k12;
  c.pd.kp = cfg.pd.kp;
  c.pd.kd = cfg.pd.kd;
  c.limits = to_c(cfg.limits);
  c.derivatives = static_cast<std::int32_t>(cfg.derivatives);
  c.torque_mapping = static_cast<std::int32_t>(cfg.torque_mapping);
  c.filter_natural_frequency = cfg.filter_natural_frequency;
  c.control_period = cfg.control_period;
  const EstimationConfig<float>& e = cfg.estimation;
  c.estimation.force = static_cast<std::int32_t>(e.force);
  c.estimation.integral_gain = e.integral_gain;
  c.estimation.force_observer_bandwidth = e.force_observer_bandwidth;
  c.estimation.thrust_scale = e.thrust_scale ? 1 : 0;
  c.estimation.max_acceleration_estimate = e.max_acceleration_estimate;
  c.estimation.max_thrust_scale_error = e.max_thrust_scale_error;
  c.estimation.torque = static_cast<std::int32_t>(e.torque);
  c.estimation.torque_observer_bandwidth = e.torque_observer_bandwidth;
  c.estimation.inertia_adaptation_rate = e.inertia_adaptation_rate;
  c.estimation.inertia_excitation = e.inertia_excitation;
  c.estimation.max_inertia_scale_error = e.max_inertia_scale_error;
  c.estimation.max_angular_acceleration_estimate = e.max_angular_acceleration_estimate;
}

[[maybe_unused]] ControllerConfig<float> cascade_of(const quadctl_config& c) noexcept {
  ControllerConfig<float> cfg;
  BacksteppingGains<float>& g = cfg.gains;
  g.k1 = c.gains.k1;
  g.k2 = c.gains.k2;
  g.k3 = c.gains.k3;
  g.k4 = c.gains.k4;
  g.k7 = c.gains.k7;
  g.k8 = c.gains.k8;
  g.k9 = c.gains.k9;
  g.k10 = c.gains.k10;
  g.k11 = c.gains.k11;
  g.k12 = c.gains.k12;
  cfg.pd.kp = c.pd.kp;
  cfg.pd.kd = c.pd.kd;
  cfg.limits = to_cpp(c.limits);
  // Any int is a value of these enums (underlying type int); validate() rejects unknown ones.
  cfg.derivatives = static_cast<ReferenceDerivatives>(c.derivatives);
  cfg.torque_mapping = static_cast<TorqueMapping>(c.torque_mapping);
  cfg.filter_natural_frequency = c.filter_natural_frequency;
  cfg.control_period = c.control_period;
  EstimationConfig<float>& e = cfg.estimation;
  e.force = static_cast<ForceEstimation>(c.estimation.force);
  e.integral_gain = c.estimation.integral_gain;
  e.force_observer_bandwidth = c.estimation.force_observer_bandwidth;
  e.thrust_scale = c.estimation.thrust_scale != 0;
  e.max_acceleration_estimate = c.estimation.max_acceleration_estimate;
  e.max_thrust_scale_error = c.estimation.max_thrust_scale_error;
  e.torque = static_cast<TorqueEstimation>(c.estimation.torque);
  e.torque_observer_bandwidth = c.estimation.torque_observer_bandwidth;
  e.inertia_adaptation_rate = c.estimation.inertia_adaptation_rate;
  e.inertia_excitation = c.estimation.inertia_excitation;
  e.max_inertia_scale_error = c.estimation.max_inertia_scale_error;
  e.max_angular_acceleration_estimate = c.estimation.max_angular_acceleration_estimate;
  return cfg;
}

/// The geometric fields of `c` from a GeometricConfig: geometric_gains always; limits and
/// control_period only when `own_limits` (the geometric kind).
void set_geometric(const GeometricConfig<float>& cfg, bool own_limits, quadctl_config& c) noexcept {
  copy_out(cfg.gains.position_kp, c.geometric_gains.position_kp);
  copy_out(cfg.gains.position_kd, c.geometric_gains.position_kd);
  copy_out(cfg.gains.attitude_kr, c.geometric_gains.attitude_kr);
  copy_out(cfg.gains.attitude_kw, c.geometric_gains.attitude_kw);
  if (own_limits) {
    c.limits = to_c(cfg.limits);
    c.control_period = cfg.control_period;
  }
}

[[maybe_unused]] GeometricConfig<float> geometric_of(const quadctl_config& c) noexcept {
  GeometricConfig<float> cfg;
  cfg.gains.position_kp = vector_of(c.geometric_gains.position_kp);
  cfg.gains.position_kd = vector_of(c.geometric_gains.position_kd);
  cfg.gains.attitude_kr = vector_of(c.geometric_gains.attitude_kr);
  cfg.gains.attitude_kw = vector_of(c.geometric_gains.attitude_kw);
  cfg.limits = to_cpp(c.limits);
  cfg.control_period = c.control_period;
  return cfg;
}

int fill_config(std::int32_t kind, const ControllerConfig<float>& cascade,
                quadctl_config* out) noexcept {
  if (out == nullptr) return QUADCTL_ERROR_NULL_ARGUMENT;
  std::memset(out, 0, sizeof *out);
  out->kind = kind;
  out->layout = QUADCTL_LAYOUT_PLUS;
  set_cascade(cascade, *out);
  set_geometric(GeometricConfig<float>{}, kind == QUADCTL_KIND_GEOMETRIC, *out);
  return known_kind(kind) ? QUADCTL_OK : QUADCTL_ERROR_INVALID_CONFIG;
}

/// Copies `text` into `out` (`size` bytes, NUL-terminated, truncated); returns its length.
std::size_t copy_text(const char* text, char* out, std::size_t size) noexcept {
  std::size_t n = 0;
  if (text != nullptr) {
    while (n + 1 < size && text[n] != '\0') {
      out[n] = text[n];
      ++n;
    }
  }
  out[n] = '\0';
  return n;
}

/// Writes v into `out` (when not NULL). The geometric kind's gains are "gains.*" in C++ and
/// geometric_gains.* in C: the name is given as the C struct spells it. A failure of the
/// layout's mixer (`from_mixer`: its fields, "rotor.max_speed", ..., are the layout's, built
/// from the parameters) is reported as field "layout", problem "<its field>: <its problem>".
void report(const Validation& v, std::int32_t kind, quadctl_validation* out,
            bool from_mixer = false) noexcept {
  if (out == nullptr) return;
  out->ok = v.ok ? 1 : 0;
  const char* field = v.ok ? "" : v.field;
  const char kGains[] = "gains.";
  if (!v.ok && from_mixer) {
    copy_text("layout", out->field, sizeof out->field);
    std::size_t used = copy_text(field, out->problem, sizeof out->problem);
    used += copy_text(": ", out->problem + used, sizeof out->problem - used);
    copy_text(v.problem, out->problem + used, sizeof out->problem - used);
    return;
  }
  if (!v.ok && kind == QUADCTL_KIND_GEOMETRIC && field != nullptr &&
      std::strncmp(field, kGains, sizeof kGains - 1) == 0) {
    const char kPrefix[] = "geometric_gains.";
    copy_text(kPrefix, out->field, sizeof out->field);
    const std::size_t used = sizeof kPrefix - 1;
    copy_text(field + (sizeof kGains - 1), out->field + used, sizeof out->field - used);
  } else {
    copy_text(field, out->field, sizeof out->field);
  }
  copy_text(v.ok ? "" : v.problem, out->problem, sizeof out->problem);
}

/// Constructs the controller of `kind` with the rotors of `layout` (both compiled in) at
/// `where`.
void construct(std::int32_t kind, std::int32_t layout, void* where,
               const QuadrotorParameters<float>& p, const quadctl_config& c) noexcept {
  switch (kind) {
#if QUADCTL_C_ENABLE_STATE_TRANSFORMATION
    case QUADCTL_KIND_STATE_TRANSFORMATION:
      ::new (where) StController(p, cascade_of(c), make_mixer(p, layout));
      break;
#endif
#if QUADCTL_C_ENABLE_SAA_PD
    case QUADCTL_KIND_SAA_PD:
      ::new (where) SaaController(p, cascade_of(c), make_mixer(p, layout));
      break;
#endif
#if QUADCTL_C_ENABLE_GEOMETRIC
    case QUADCTL_KIND_GEOMETRIC:
      ::new (where) GeoController(p, geometric_of(c), make_mixer(p, layout));
      break;
#endif
#if QUADCTL_C_ENABLE_STATE_TRANSFORMATION_SO3
    case QUADCTL_KIND_STATE_TRANSFORMATION_SO3:
      ::new (where) So3Controller(p, cascade_of(c), make_mixer(p, layout));
      break;
#endif
    default:
      break;
  }
}

// ------------------------------------------------------------------------------------------
// Step.

VehicleState<float> state_of(const quadctl_state& s) noexcept {
  VehicleState<float> x;
  x.position = vector_of(s.position);
  x.velocity = vector_of(s.velocity);
  x.attitude = Eigen::Quaternion<float>(s.attitude[0], s.attitude[1], s.attitude[2], s.attitude[3]);
  x.body_rate = vector_of(s.body_rate);
  return x;
}

TrajectorySample<float> reference_of(const quadctl_reference& r) noexcept {
  TrajectorySample<float> ref;
  ref.position = vector_of(r.position);
  ref.velocity = vector_of(r.velocity);
  ref.acceleration = vector_of(r.acceleration);
  ref.jerk = vector_of(r.jerk);
  ref.snap = vector_of(r.snap);
  ref.yaw = r.yaw;
  ref.yaw_rate = r.yaw_rate;
  ref.yaw_acceleration = r.yaw_acceleration;
  return ref;
}

void write_output(const ControlOutput<float>& o, std::uint32_t status,
                  quadctl_output& out) noexcept {
  copy_out(o.achieved_input, out.achieved_input);
  copy_out(o.requested_input, out.requested_input);
  copy_out(o.rotor_speed, out.rotor_speed);
  out.omega_r = o.omega_r;
  copy_out(o.reference_euler, out.reference_euler);
  copy_out(o.reference_euler_rate, out.reference_euler_rate);
  copy_out(o.reference_euler_accel, out.reference_euler_accel);
  const TrackingErrors<float>& e = o.errors;
  out.errors.altitude = e.altitude;
  out.errors.altitude_rate = e.altitude_rate;
  copy_out(e.position, out.errors.position);
  copy_out(e.velocity, out.errors.velocity);
  copy_out(e.attitude, out.errors.attitude);
  copy_out(e.attitude_rate, out.errors.attitude_rate);
  copy_out(o.commanded_accel, out.commanded_accel);
  out.collective_accel = o.collective_accel;
  out.status = status;
}

std::uint32_t write_motors_off(std::uint32_t status, quadctl_output& out) noexcept {
  std::memset(&out, 0, sizeof out);
  out.status = status;
  return status;
}

}  // namespace

// ------------------------------------------------------------------------------------------
// The C functions.

extern "C" {

void quadctl_params_default(quadctl_params* out) noexcept {
  if (out != nullptr) *out = to_c(QuadrotorParameters<float>{});
}

int quadctl_config_default(std::int32_t kind, quadctl_config* out) noexcept {
  return fill_config(kind, ControllerConfig<float>{}, out);
}

int quadctl_config_flight(std::int32_t kind, quadctl_config* out) noexcept {
  if (kind == QUADCTL_KIND_GEOMETRIC) return fill_config(kind, ControllerConfig<float>{}, out);
  return fill_config(kind, ControllerConfig<float>::for_flight(), out);
}

int quadctl_init(quadctl_controller* controller, const quadctl_params* params,
                 const quadctl_config* config, quadctl_validation* validation) noexcept {
  if (controller == nullptr) {
    report(Validation::fail("controller", "is NULL"), kNoController, validation);
    return QUADCTL_ERROR_NULL_ARGUMENT;
  }
  if (!aligned(controller)) {
    report(Validation::fail("controller", "storage is not aligned for the C++ controller"),
           kNoController, validation);
    return QUADCTL_ERROR_MISALIGNED;
  }
  // From here on the storage holds a slot: a failed initialisation steps as "motors off".
  Slot* slot = ::new (static_cast<void*>(bytes_of(controller))) Slot;
  slot->magic = kMagic;
  slot->kind = kNoController;
  slot->layout = QUADCTL_LAYOUT_PLUS;
  if (params == nullptr || config == nullptr) {
    report(Validation::fail(params == nullptr ? "params" : "config", "is NULL"), kNoController,
           validation);
    return QUADCTL_ERROR_NULL_ARGUMENT;
  }
  const std::int32_t kind = config->kind;
  if (!known_kind(kind)) {
    report(Validation::fail("kind", "unknown controller kind (QUADCTL_KIND_*)"), kind, validation);
    return QUADCTL_ERROR_INVALID_CONFIG;
  }
  if (!compiled_in(kind)) {
    report(Validation::fail("kind", "not compiled into this build (QUADCTL_C_ENABLE_*)"), kind,
           validation);
    return QUADCTL_ERROR_INVALID_CONFIG;
  }
  const std::int32_t layout = config->layout;
  if (!known_layout(layout)) {
    report(Validation::fail("layout", "unknown rotor layout (QUADCTL_LAYOUT_*)"), kind, validation);
    return QUADCTL_ERROR_INVALID_CONFIG;
  }
  if (!layout_compiled_in(layout)) {
    report(Validation::fail("layout", "not compiled into this build (QUADCTL_C_ENABLE_LAYOUT_X)"),
           kind, validation);
    return QUADCTL_ERROR_INVALID_CONFIG;
  }
  const QuadrotorParameters<float> p = to_cpp(*params);
  construct(kind, layout, static_cast<void*>(object_address(slot->room)), p, *config);
  slot->kind = kind;
  slot->layout = layout;
  // The controller's own verdict: parameters first, then the configuration for the vehicle,
  // then the mixer (the layout for the vehicle).
  const Validation params_check = validate(p);
  Validation verdict = Validation::pass();
  bool from_mixer = false;
  visit(*slot, [&](const auto& c) noexcept {
    verdict = c.validation();
    const Validation m = c.mixer().validation();
    from_mixer = !verdict.ok && !m.ok && verdict.field == m.field && verdict.problem == m.problem;
  });
  report(verdict, kind, validation, from_mixer);
  if (verdict.ok) return QUADCTL_OK;
  return params_check.ok ? QUADCTL_ERROR_INVALID_CONFIG : QUADCTL_ERROR_INVALID_PARAMS;
}

void quadctl_reset(quadctl_controller* controller) noexcept {
  Slot* slot = find_slot(controller);
  if (slot != nullptr) visit(*slot, [](auto& c) noexcept { c.reset(); });
}

std::uint32_t quadctl_step(quadctl_controller* controller, const quadctl_state* state,
                           const quadctl_reference* reference, quadctl_output* output) noexcept {
  Slot* slot = find_slot(controller);
  // No controller: motors off. A NULL output cannot be written: nothing is stepped.
  const std::uint32_t refused = refusal(slot);
  if (output == nullptr) return refused | QUADCTL_STATUS_INVALID_ARGUMENT;
  if (refused != 0u) return write_motors_off(refused, *output);
  std::uint32_t extra = 0u;
  VehicleState<float> x;
  if (state != nullptr) {
    x = state_of(*state);
  } else {
    x.position.setConstant(std::numeric_limits<float>::quiet_NaN());  // the non-finite path
    extra = QUADCTL_STATUS_INVALID_ARGUMENT;
  }
  TrajectorySample<float> ref;
  if (reference != nullptr) {
    ref = reference_of(*reference);
  } else {
    ref.position.setConstant(std::numeric_limits<float>::quiet_NaN());
    extra = QUADCTL_STATUS_INVALID_ARGUMENT;
  }
  ControlOutput<float> o;
  std::uint32_t status = 0u;
  visit(*slot, [&](auto& c) noexcept { status = c.step(x, ref, o).bits(); });
  status |= extra;
  write_output(o, status, *output);
  return status;
}

std::uint32_t quadctl_set_measured_rotor_speed(quadctl_controller* controller,
                                               const float speed[4]) noexcept {
  Slot* slot = find_slot(controller);
  const std::uint32_t refused = refusal(slot);
  if (speed == nullptr) return refused | QUADCTL_STATUS_INVALID_ARGUMENT;
  if (refused != 0u) return refused;
  const Vector4<float> measured(speed[0], speed[1], speed[2], speed[3]);
  std::uint32_t status = 0u;
  visit(*slot, [&](auto& c) noexcept { status = c.set_measured_rotor_speed(measured).bits(); });
  return status;
}

float quadctl_control_period(const quadctl_controller* controller) noexcept {
  const Slot* slot = find_slot(controller);
  float period = 0.0f;
  if (slot != nullptr) visit(*slot, [&](const auto& c) noexcept { period = c.control_period(); });
  return period;
}

std::int32_t quadctl_kind(const quadctl_controller* controller) noexcept {
  const Slot* slot = find_slot(controller);
  return slot == nullptr ? kNoController : slot->kind;
}

std::int32_t quadctl_layout(const quadctl_controller* controller) noexcept {
  const Slot* slot = find_slot(controller);
  return slot == nullptr || slot->kind == kNoController ? kNoController : slot->layout;
}

const char* quadctl_status_name(std::uint32_t bit) noexcept {
  if (bit == 0u) return "ok";
  if (bit == QUADCTL_STATUS_INVALID_ARGUMENT) return "invalid_argument";
  for (const StatusFlag flag : kAllStatusFlags) {
    if (bit == static_cast<std::uint32_t>(flag)) return to_string(flag);
  }
  return "unknown";
}

int quadctl_state_from_ned_frd(const quadctl_state* in_ned_frd,
                               quadctl_state* out_enu_flu) noexcept {
  if (in_ned_frd == nullptr || out_enu_flu == nullptr) return QUADCTL_ERROR_NULL_ARGUMENT;
  const quadctl_state& s = *in_ned_frd;
  const VehicleState<float> x = from_ned_frd(
      vector_of(s.position), vector_of(s.velocity),
      Eigen::Quaternion<float>(s.attitude[0], s.attitude[1], s.attitude[2], s.attitude[3]),
      vector_of(s.body_rate));
  quadctl_state& out = *out_enu_flu;  // may alias s: s is not read below
  copy_out(x.position, out.position);
  copy_out(x.velocity, out.velocity);
  out.attitude[0] = x.attitude.w();
  out.attitude[1] = x.attitude.x();
  out.attitude[2] = x.attitude.y();
  out.attitude[3] = x.attitude.z();
  copy_out(x.body_rate, out.body_rate);
  return QUADCTL_OK;
}

int quadctl_reference_from_ned(const quadctl_reference* in_ned,
                               quadctl_reference* out_enu) noexcept {
  if (in_ned == nullptr || out_enu == nullptr) return QUADCTL_ERROR_NULL_ARGUMENT;
  const TrajectorySample<float> r = reference_of(*in_ned);
  quadctl_reference& out = *out_enu;  // may alias *in_ned: only r is read below
  copy_out(ned_to_enu(r.position), out.position);
  copy_out(ned_to_enu(r.velocity), out.velocity);
  copy_out(ned_to_enu(r.acceleration), out.acceleration);
  copy_out(ned_to_enu(r.jerk), out.jerk);
  copy_out(ned_to_enu(r.snap), out.snap);
  out.yaw = pi<float>() / 2.0f - r.yaw;
  out.yaw_rate = -r.yaw_rate;
  out.yaw_acceleration = -r.yaw_acceleration;
  return QUADCTL_OK;
}

}  // extern "C"
