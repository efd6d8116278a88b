/*
 * quadctl C API: the quadctl controllers in float, for C firmware (docs/c-api.md).
 *
 * The header is C89/C99 and C++ (extern "C"); its one implementation file, src/quadctl_c.cpp,
 * is the single C++ file a firmware compiles (C++17, Eigen on the include path; it compiles
 * with -fno-exceptions -fno-rtti). Everything is float. No heap: a controller lives in
 * caller-provided storage (quadctl_controller, a static or stack object of fixed size) into
 * which quadctl_init() constructs the C++ controller. No exceptions, no RTTI, no virtual call:
 * quadctl_step() dispatches on the stored controller kind with a switch.
 *
 * Conventions (the library's, docs/conventions.md):
 * - SI units: m, s, kg, N, N m, rad, rad/s.
 * - World frame ENU (x east, y north, z up), gravity -g along z; body frame FLU (x forward,
 *   y left, z up), thrust along body +z. For PX4's NED/FRD use quadctl_state_from_ned_frd()
 *   and quadctl_reference_from_ned().
 * - Attitude: Hamilton unit quaternion (w, x, y, z), body -> world (need not be normalised).
 * - Rotor speeds [rad/s] (quadctl_output.rotor_speed, quadctl_set_measured_rotor_speed()) are
 *   numbered as the configuration's layout (quadctl_config.layout; vehicle/rotor_layout.hpp),
 *   seen from above, body FLU, arm length l:
 *   QUADCTL_LAYOUT_PLUS (default), the library's "+": rotor 1 at (0, +l) (left), 2 at (-l, 0)
 *   (rear), 3 at (0, -l) (right), 4 at (+l, 0) (front); 1 and 3 spin clockwise seen from
 *   above, 2 and 4 counter-clockwise (vehicle/rotor_map.hpp).
 *   QUADCTL_LAYOUT_X, PX4's quadrotor X numbering, rotors at (+-l/sqrt 2, +-l/sqrt 2): rotor 1
 *   front right, 2 rear left, 3 front left, 4 rear right; 1 and 2 spin counter-clockwise seen
 *   from above, 3 and 4 clockwise (quadctl::x_layout).
 * - Omega_r (quadctl_output.omega_r) = sum of spin_i Omega_i, spin +1 counter-clockwise seen
 *   from above: -O1 + O2 - O3 + O4 ("+"), O1 + O2 - O3 - O4 (X).
 *
 * Guarantees: every output is finite for every input; a NULL pointer is reported (an error
 * code, or QUADCTL_STATUS_INVALID_ARGUMENT), never dereferenced.
 */
#ifndef QUADCTL_C_H
#define QUADCTL_C_H

#include <stdint.h>

#if defined(__cplusplus) && __cplusplus >= 201103L
#define QUADCTL_C_NOEXCEPT noexcept
#else
#define QUADCTL_C_NOEXCEPT
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------- */
/* Status bits: the values of quadctl::StatusFlag (core/status.hpp; the .cpp static_asserts
 * that they are equal). Bits 0-15 are guards (the output is the best valid command), bits
 * 16-31 errors (the output is the documented fallback). */

/** The reference tilt was limited to limits.max_reference_tilt. */
#define QUADCTL_STATUS_REFERENCE_TILT_LIMITED 0x00000001u
/** The collective acceleration fell below limits.min_collective_acceleration and was raised. */
#define QUADCTL_STATUS_COLLECTIVE_ACCELERATION_FLOOR 0x00000002u
/** The tilt compensation of the thrust was limited (limits.min_tilt_cosine, or max thrust). */
#define QUADCTL_STATUS_TILT_COMPENSATION_LIMITED 0x00000004u
/** The collective thrust was clamped to what the rotors give beside roll/pitch. */
#define QUADCTL_STATUS_THRUST_SATURATED 0x00000008u
/** The roll/pitch torques were scaled down together (direction kept). */
#define QUADCTL_STATUS_ROLL_PITCH_TORQUE_SATURATED 0x00000010u
/** The yaw torque was clamped to the remaining rotor range. */
#define QUADCTL_STATUS_YAW_TORQUE_SATURATED 0x00000020u
/** |roll| or |pitch| of the state is at or beyond 90 degrees. */
#define QUADCTL_STATUS_ATTITUDE_OUT_OF_DOMAIN 0x00000040u
/** Error: the state had a NaN or Inf (or a zero quaternion). Output: hover fallback. */
#define QUADCTL_STATUS_NON_FINITE_STATE 0x00010000u
/** Error: the reference had a NaN or Inf. Output: hover fallback. */
#define QUADCTL_STATUS_NON_FINITE_REFERENCE 0x00020000u
/** Error: a command overflowed inside the step. Output: hover fallback. */
#define QUADCTL_STATUS_NON_FINITE_COMMAND 0x00040000u
/** Error: the parameters or the configuration are invalid, or the controller was never
 * successfully set up. Output: all zero (motors off). */
#define QUADCTL_STATUS_INVALID_CONFIGURATION 0x00080000u
/** Error (C API only, no C++ counterpart): a NULL pointer or an uninitialised controller was
 * passed. With a NULL state or reference the output is the hover fallback (with
 * NON_FINITE_STATE or NON_FINITE_REFERENCE), otherwise all zero (motors off). */
#define QUADCTL_STATUS_INVALID_ARGUMENT 0x80000000u
/** The error bits (quadctl::Status::kErrorMask). */
#define QUADCTL_STATUS_ERROR_MASK 0xFFFF0000u
/** Non-zero when the status bits `s` hold an error. */
#define QUADCTL_STATUS_IS_ERROR(s) ((((s)&QUADCTL_STATUS_ERROR_MASK) != 0u) ? 1 : 0)

/* ---------------------------------------------------------------------------------------- */
/* Return codes of quadctl_init() and the conversion functions. */

#define QUADCTL_OK 0
/** A required pointer was NULL. */
#define QUADCTL_ERROR_NULL_ARGUMENT (-1)
/** quadctl_params failed validation (quadctl_validation names the field). */
#define QUADCTL_ERROR_INVALID_PARAMS (-2)
/** quadctl_config failed validation (quadctl_validation names the field). */
#define QUADCTL_ERROR_INVALID_CONFIG (-3)
/** The quadctl_controller storage is not aligned enough for the C++ controller. */
#define QUADCTL_ERROR_MISALIGNED (-4)

/* ---------------------------------------------------------------------------------------- */
/* Vehicle parameters: quadctl::QuadrotorParameters<float> (vehicle/parameters.hpp), field by
 * field. quadctl_params_default() gives the library's defaults (Table I of the paper plus the
 * documented values it omits). */

typedef struct quadctl_params {
  float mass;            /**< [kg] */
  float gravity;         /**< gravitational acceleration [m/s^2] */
  float inertia_xx;      /**< body inertia about x [kg m^2] */
  float inertia_yy;      /**< body inertia about y [kg m^2] */
  float inertia_zz;      /**< body inertia about z [kg m^2] */
  float rotor_inertia;   /**< rotor (propeller + bell) inertia about its axis [kg m^2] */
  float arm_length;      /**< centre to rotor axis [m] */
  float thrust_factor;   /**< b, thrust = b Omega^2 [N s^2] */
  float drag_factor;     /**< d, yaw torque = d Omega^2 [N m s^2] */
  float min_rotor_speed; /**< lowest speed when armed [rad/s] */
  float max_rotor_speed; /**< highest speed [rad/s] */
} quadctl_params;

/* ---------------------------------------------------------------------------------------- */
/* Controller configuration: quadctl::ControllerConfig<float> (control/controller_config.hpp)
 * for the cascade kinds and quadctl::GeometricConfig<float> (control/geometric_controller.hpp)
 * for the geometric kind, in one struct. quadctl_config_default() fills every field from the
 * C++ defaults. */

/** Controller kinds (quadctl_config.kind). */
#define QUADCTL_KIND_STATE_TRANSFORMATION 0     /**< StateTransformationController */
#define QUADCTL_KIND_SAA_PD 1                   /**< SmallAnglePdController (SAA baseline) */
#define QUADCTL_KIND_GEOMETRIC 2                /**< GeometricController (SE(3)) */
#define QUADCTL_KIND_STATE_TRANSFORMATION_SO3 3 /**< StateTransformationSo3Controller */
#define QUADCTL_KIND_COUNT 4

/** Rotor layouts (quadctl_config.layout): where the rotors are and how rotor_speed is numbered
 * (the convention block above; quadctl::QuadrotorFrame, whose values these are). A build of
 * src/quadctl_c.cpp with -DQUADCTL_C_ENABLE_LAYOUT_X=0 leaves the X layout out (less code,
 * docs/c-api.md K1); quadctl_init() then refuses it (field "layout"). */
#define QUADCTL_LAYOUT_PLUS 0 /**< the library's "+" (PlusRotorMixer, the closed-form map) */
#define QUADCTL_LAYOUT_X 1    /**< quadrotor X, PX4's numbering (LayoutRotorMixer, x_layout) */
#define QUADCTL_LAYOUT_COUNT 2

/** Reference-angle derivatives (quadctl::ReferenceDerivatives). */
#define QUADCTL_DERIVATIVES_ANALYTIC 0
#define QUADCTL_DERIVATIVES_COMMAND_FILTER 1
#define QUADCTL_DERIVATIVES_NONE 2
#define QUADCTL_DERIVATIVES_FLATNESS 3

/** Torque mapping of the Euler backstepping attitude law (quadctl::TorqueMapping). */
#define QUADCTL_TORQUE_MAPPING_PAPER_MODEL 0
#define QUADCTL_TORQUE_MAPPING_RIGID_BODY 1

/** Translational disturbance estimation (quadctl::ForceEstimation). */
#define QUADCTL_FORCE_ESTIMATION_OFF 0
#define QUADCTL_FORCE_ESTIMATION_INTEGRAL 1
#define QUADCTL_FORCE_ESTIMATION_OBSERVER 2

/** Angular disturbance estimation (quadctl::TorqueEstimation). */
#define QUADCTL_TORQUE_ESTIMATION_OFF 0
#define QUADCTL_TORQUE_ESTIMATION_OBSERVER 1
#define QUADCTL_TORQUE_ESTIMATION_INERTIA_SCALE 2

/** Backstepping gains k1..k12 (quadctl::BacksteppingGains; k5, k6 do not exist) [1/s]. */
typedef struct quadctl_backstepping_gains {
  float k1;  /**< altitude, outer */
  float k2;  /**< altitude, inner */
  float k3;  /**< position, outer */
  float k4;  /**< position, inner */
  float k7;  /**< roll, outer */
  float k8;  /**< roll, inner */
  float k9;  /**< pitch, outer */
  float k10; /**< pitch, inner */
  float k11; /**< yaw, outer */
  float k12; /**< yaw, inner */
} quadctl_backstepping_gains;

/** SAA PD position gains (quadctl::PdGains). */
typedef struct quadctl_pd_gains {
  float kp; /**< [1/s^2] */
  float kd; /**< [1/s] */
} quadctl_pd_gains;

/** Gains of the geometric SE(3) law per axis x, y, z (quadctl::GeometricGains). */
typedef struct quadctl_geometric_gains {
  float position_kp[3]; /**< k_x / m [1/s^2] */
  float position_kd[3]; /**< k_v / m [1/s] */
  float attitude_kr[3]; /**< k_R J^-1 [1/s^2] */
  float attitude_kw[3]; /**< k_Omega J^-1 [1/s] */
} quadctl_geometric_gains;

/** Guards (quadctl::ControllerLimits). */
typedef struct quadctl_limits {
  float max_reference_tilt;          /**< [rad] */
  float min_collective_acceleration; /**< [m/s^2] */
  float min_tilt_cosine;             /**< cos(phi) cos(theta) floor, in (0, 1) */
} quadctl_limits;

/** Disturbance estimation of the cascade kinds (quadctl::EstimationConfig). */
typedef struct quadctl_estimation {
  int32_t force;                           /**< QUADCTL_FORCE_ESTIMATION_* */
  float integral_gain;                     /**< k_I of the integral action [1/s^3] */
  float force_observer_bandwidth;          /**< L of the force observer [rad/s] */
  int32_t thrust_scale;                    /**< non-zero: vertical estimate as a thrust scale */
  float max_acceleration_estimate;         /**< bound per axis [m/s^2] */
  float max_thrust_scale_error;            /**< bound on |theta_hat - 1|, in (0, 1) */
  int32_t torque;                          /**< QUADCTL_TORQUE_ESTIMATION_* */
  float torque_observer_bandwidth;         /**< L of the torque estimates [rad/s] */
  float inertia_adaptation_rate;           /**< gamma of the inertia-scale estimate [1/s] */
  float inertia_excitation;                /**< phi_0 of the inertia-scale estimate [rad/s^2] */
  float max_inertia_scale_error;           /**< bound on |I_real/I - 1|, in (0, 1) */
  float max_angular_acceleration_estimate; /**< bound per axis [rad/s^2] */
} quadctl_estimation;

/** Everything a controller needs besides the vehicle parameters. Which fields a kind uses:
 * every kind: layout. Cascade kinds (state transformation, SAA PD, state transformation +
 * SO(3)): gains, pd (SAA only), limits, derivatives, torque_mapping (Euler attitude law only),
 * filter_natural_frequency, control_period, estimation. Geometric: geometric_gains, limits,
 * control_period. */
typedef struct quadctl_config {
  int32_t kind;                            /**< QUADCTL_KIND_* */
  int32_t layout;                          /**< QUADCTL_LAYOUT_* (default QUADCTL_LAYOUT_PLUS) */
  quadctl_backstepping_gains gains;        /**< cascade kinds */
  quadctl_pd_gains pd;                     /**< QUADCTL_KIND_SAA_PD */
  quadctl_geometric_gains geometric_gains; /**< QUADCTL_KIND_GEOMETRIC */
  quadctl_limits limits;                   /**< every kind */
  int32_t derivatives;                     /**< QUADCTL_DERIVATIVES_* (cascade kinds) */
  int32_t torque_mapping;                  /**< QUADCTL_TORQUE_MAPPING_* (cascade kinds) */
  float filter_natural_frequency;          /**< command filter [rad/s] (cascade kinds) */
  float control_period;                    /**< period of quadctl_step() calls [s] */
  quadctl_estimation estimation;           /**< cascade kinds */
} quadctl_config;

/* ---------------------------------------------------------------------------------------- */
/* State, reference, output. */

/** Vehicle state as an estimator gives it (quadctl::VehicleState<float>): world ENU, body FLU.
 * For NED/FRD (PX4) fill it in those frames and convert with quadctl_state_from_ned_frd(). */
typedef struct quadctl_state {
  float position[3];  /**< world ENU [m] */
  float velocity[3];  /**< world ENU [m/s] */
  float attitude[4];  /**< quaternion (w, x, y, z), body FLU -> world ENU */
  float body_rate[3]; /**< (p, q, r) about the body FLU axes [rad/s] */
} quadctl_state;

/** One reference sample (quadctl::TrajectorySample<float>), world ENU. All zero: hover at the
 * origin facing east. */
typedef struct quadctl_reference {
  float position[3];      /**< [m] */
  float velocity[3];      /**< [m/s] */
  float acceleration[3];  /**< [m/s^2] */
  float jerk[3];          /**< [m/s^3] */
  float snap[3];          /**< [m/s^4] */
  float yaw;              /**< about world z, from east, counter-clockwise [rad] */
  float yaw_rate;         /**< [rad/s] */
  float yaw_acceleration; /**< [rad/s^2] */
} quadctl_reference;

/** Each loop's tracking errors (quadctl::TrackingErrors<float>). */
typedef struct quadctl_tracking_errors {
  float altitude;         /**< e1 = z - z_d [m] */
  float altitude_rate;    /**< e2 [m/s] */
  float position[2];      /**< e3 = (x, y) - (x_d, y_d) [m] */
  float velocity[2];      /**< e4 [m/s] */
  float attitude[3];      /**< (e7, e9, e11) [rad]; geometric and SO(3) law: e_R */
  float attitude_rate[3]; /**< (e8, e10, e12) [rad/s]; geometric and SO(3) law: e_Omega */
} quadctl_tracking_errors;

/** What one step produces (quadctl::ControlOutput<float>). Always finite. */
typedef struct quadctl_output {
  float achieved_input[4];        /**< (u1 [N], u2, u3, u4 [N m]) the rotor speeds give */
  float requested_input[4];       /**< (u1..u4) the laws asked for, before saturation */
  float rotor_speed[4];           /**< rotor speeds to command, config.layout's numbering [rad/s] */
  float omega_r;                  /**< signed sum of the rotor speeds about body +z [rad/s] */
  float reference_euler[3];       /**< (phi_d, theta_d, psi_d), ZYX [rad] */
  float reference_euler_rate[3];  /**< [rad/s] */
  float reference_euler_accel[3]; /**< [rad/s^2] */
  quadctl_tracking_errors errors; /**< every loop's tracking errors */
  float commanded_accel[3];       /**< commanded acceleration after the guards [m/s^2] */
  float collective_accel;         /**< collective acceleration after its floor [m/s^2] */
  uint32_t status;                /**< QUADCTL_STATUS_* bits, as quadctl_step() returns */
} quadctl_output;

/** What validation found: `field` names the first offending field (as the C structs spell
 * it, e.g. "mass", "gains.k1", "limits.max_reference_tilt", "kind", "layout"), `problem` says what
 * is wrong. Both NUL-terminated (truncated to the buffers if ever longer). */
#define QUADCTL_VALIDATION_FIELD_SIZE 64
#define QUADCTL_VALIDATION_PROBLEM_SIZE 160
typedef struct quadctl_validation {
  int32_t ok; /**< 1: valid; 0: see field and problem */
  char field[QUADCTL_VALIDATION_FIELD_SIZE];
  char problem[QUADCTL_VALIDATION_PROBLEM_SIZE];
} quadctl_validation;

/* ---------------------------------------------------------------------------------------- */
/* The controller: opaque, fixed-size storage owned by the caller (no heap). Every C++
 * controller fits and is aligned (static_assert in src/quadctl_c.cpp; quadctl_init() also
 * checks the alignment at run time). Copying a quadctl_controller by value is not supported:
 * initialise each one with quadctl_init(). A zero-initialised (static) controller that was
 * never initialised is reported by quadctl_step() as QUADCTL_STATUS_INVALID_ARGUMENT. */

#define QUADCTL_CONTROLLER_STORAGE_SIZE 2048

typedef struct quadctl_controller {
  union {
    unsigned char bytes[QUADCTL_CONTROLLER_STORAGE_SIZE];
    double align_double;
    long double align_long_double;
    void* align_pointer;
    long align_long;
  } storage;
} quadctl_controller;

/* ---------------------------------------------------------------------------------------- */
/* Functions. None allocates, none blocks; all are safe to call with NULL pointers. */

/** The library's default vehicle parameters (quadctl::QuadrotorParameters<float>{}). */
void quadctl_params_default(quadctl_params* out) QUADCTL_C_NOEXCEPT;

/** The C++ defaults of every field for controller `kind` (ControllerConfig<float>{} and
 * GeometricConfig<float>{}), kind set, layout QUADCTL_LAYOUT_PLUS. Returns QUADCTL_OK,
 * QUADCTL_ERROR_NULL_ARGUMENT, or QUADCTL_ERROR_INVALID_CONFIG for an unknown kind (the fields are
 * filled all the same). */
int quadctl_config_default(int32_t kind, quadctl_config* out) QUADCTL_C_NOEXCEPT;

/** The flight preset (ControllerConfig<float>::for_flight(): rigid-body torque mapping,
 * integral action with the thrust scale, angular disturbance observer) for a cascade kind; the
 * geometric kind has no preset and gets its defaults. Return codes as quadctl_config_default().
 * Set control_period to the firmware's period afterwards. */
int quadctl_config_flight(int32_t kind, quadctl_config* out) QUADCTL_C_NOEXCEPT;

/** Constructs the controller of config->kind with the rotors of config->layout in `controller`
 * (placement, no heap) after validating the kind and the layout (unknown or not compiled in:
 * QUADCTL_ERROR_INVALID_CONFIG, field "kind" or "layout"), the parameters, then the
 * configuration (for the vehicle), then the layout for the vehicle. Returns QUADCTL_OK or a
 * negative QUADCTL_ERROR_*; `validation` (may be NULL) receives the first failing field and its
 * problem. After any failure the controller is still safe to step: every step then returns
 * QUADCTL_STATUS_INVALID_CONFIGURATION with zero rotor speeds. May be called again to
 * re-initialise (no clean-up needed: the controllers hold no resources). */
int quadctl_init(quadctl_controller* controller, const quadctl_params* params,
                 const quadctl_config* config, quadctl_validation* validation) QUADCTL_C_NOEXCEPT;

/** Forgets the controller's internal state (command filter, last rotor speeds or measured ones,
 * disturbance estimates): call before a new flight. No effect on an uninitialised controller or
 * NULL. */
void quadctl_reset(quadctl_controller* controller) QUADCTL_C_NOEXCEPT;

/** One control step; call it every quadctl_control_period() seconds. Writes `output` (when
 * not NULL) and returns its status bits. Never NaN or Inf out. NULL state or reference: the
 * hover fallback with QUADCTL_STATUS_INVALID_ARGUMENT; NULL or uninitialised controller: all
 * zero with QUADCTL_STATUS_INVALID_ARGUMENT; NULL output: nothing is stepped, the return value
 * has QUADCTL_STATUS_INVALID_ARGUMENT. */
uint32_t quadctl_step(quadctl_controller* controller, const quadctl_state* state,
                      const quadctl_reference* reference,
                      quadctl_output* output) QUADCTL_C_NOEXCEPT;

/** Rotor speeds measured by the ESCs [rad/s], in the layout's numbering (config->layout):
 * the next quadctl_step() takes its Omega_r (the gyroscopic terms) from them instead of from the
 * last command; the step after uses its predecessor's command again unless this is called
 * again (call it before each step with the latest ESC telemetry). quadctl_reset() forgets it.
 * Returns the status bits: 0 when taken; QUADCTL_STATUS_NON_FINITE_STATE for a NaN or Inf
 * speed, QUADCTL_STATUS_INVALID_CONFIGURATION for a negative one (both ignored: the last
 * command stays in use); QUADCTL_STATUS_INVALID_ARGUMENT for a NULL `speed` or a NULL or
 * uninitialised controller (nothing done), QUADCTL_STATUS_INVALID_CONFIGURATION for a
 * controller whose quadctl_init() failed before construction. */
uint32_t quadctl_set_measured_rotor_speed(quadctl_controller* controller,
                                          const float speed[4]) QUADCTL_C_NOEXCEPT;

/** The controller's control period [s] (config->control_period); 0 for NULL or an
 * uninitialised controller. */
float quadctl_control_period(const quadctl_controller* controller) QUADCTL_C_NOEXCEPT;

/** The controller kind (QUADCTL_KIND_*), or -1 for NULL, an uninitialised controller or one
 * whose initialisation failed before construction. */
int32_t quadctl_kind(const quadctl_controller* controller) QUADCTL_C_NOEXCEPT;

/** The rotor layout (QUADCTL_LAYOUT_*), or -1 when quadctl_kind() is -1. */
int32_t quadctl_layout(const quadctl_controller* controller) QUADCTL_C_NOEXCEPT;

/** Short stable name of one status bit ("thrust_saturated", ..., "invalid_argument"); "ok"
 * for 0; "unknown" for anything that is not exactly one known bit. Static strings. */
const char* quadctl_status_name(uint32_t bit) QUADCTL_C_NOEXCEPT;

/** A PX4-style state (position and velocity NED, quaternion FRD -> NED, body rate FRD) to
 * quadctl's ENU/FLU (geometry/frames.hpp, quadctl::from_ned_frd). `in` and `out` may be the
 * same object. Returns QUADCTL_OK or QUADCTL_ERROR_NULL_ARGUMENT. */
int quadctl_state_from_ned_frd(const quadctl_state* in_ned_frd,
                               quadctl_state* out_enu_flu) QUADCTL_C_NOEXCEPT;

/** A reference in NED (position and its derivatives NED; yaw as PX4's heading from north,
 * clockwise) to ENU: vectors (n, e, d) -> (e, n, -d); yaw -> pi/2 - yaw (not wrapped, so a
 * continuous heading stays continuous), its rate and acceleration negated. `in` and `out` may
 * be the same object. Returns QUADCTL_OK or QUADCTL_ERROR_NULL_ARGUMENT. */
int quadctl_reference_from_ned(const quadctl_reference* in_ned,
                               quadctl_reference* out_enu) QUADCTL_C_NOEXCEPT;

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* QUADCTL_C_H */
