/*
 * An out-of-tree firmware controller on the quadctl C API, in the shape a flight stack expects
 * (a Crazyflie out-of-tree controller, a PX4 module's control task): init once, a self-test,
 * then one step per control tick at 500 Hz. Static storage only: no heap, no RTOS call.
 *
 *   controller_init();                     at boot, before the scheduler starts the loop
 *   if (!controller_test()) { refuse to arm }
 *   every 2 ms: controller_step(tick, &sensors, &setpoint, &motors);
 *   optionally, on ESC telemetry: controller_esc_speeds(speed);
 *
 * C99; compiled on the host by tests/c_api (closed loop against quadctl::RigidBodyModel) and
 * for a Cortex-M4F by the embedded check (tests/embedded). See README.md in this folder.
 */
#ifndef FIRMWARE_CONTROLLER_H
#define FIRMWARE_CONTROLLER_H

#include <quadctl/c/quadctl_c.h>

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** The control rate: controller_step() must be called at this rate. */
#define FIRMWARE_CONTROL_RATE_HZ 500

/* The estimator's frames: 0 (default) world ENU / body FLU, as quadctl; 1 PX4's world NED /
 * body FRD (converted with quadctl_state_from_ned_frd and quadctl_reference_from_ned). */
#ifndef FIRMWARE_NED_FRD
#define FIRMWARE_NED_FRD 0
#endif

/* The frame's rotor layout (quadctl_c.h's convention block): QUADCTL_LAYOUT_PLUS (default,
 * quadctl's "+": 1 left, 2 rear, 3 right, 4 front) or QUADCTL_LAYOUT_X (PX4's quadrotor X: 1
 * front right, 2 rear left, 3 front left, 4 rear right). fw_motors and controller_esc_speeds()
 * are numbered as it. A src/quadctl_c.cpp compiled with -DQUADCTL_C_ENABLE_LAYOUT_X=0 has no X
 * layout (docs/c-api.md K1): controller_init() then fails on the field "layout" and
 * controller_test() refuses to arm. */
#ifndef FIRMWARE_LAYOUT
#define FIRMWARE_LAYOUT QUADCTL_LAYOUT_PLUS
#endif

/** What the state estimator gives, once per tick. */
typedef struct fw_sensors {
  float quaternion[4]; /**< attitude (w, x, y, z), body -> world */
  float body_rate[3];  /**< gyro, bias-corrected (p, q, r) [rad/s] */
  float position[3];   /**< world [m] */
  float velocity[3];   /**< world [m/s] */
} fw_sensors;

/** What the commander / trajectory generator asks for (world frame as fw_sensors). */
typedef struct fw_setpoint {
  float position[3];     /**< [m] */
  float velocity[3];     /**< [m/s] */
  float acceleration[3]; /**< [m/s^2] */
  float jerk[3];         /**< [m/s^3]; 0 if the generator has none */
  float snap[3];         /**< [m/s^4]; 0 if the generator has none (costs mm on a circle) */
  float yaw;             /**< [rad] */
  float yaw_rate;        /**< [rad/s] */
} fw_setpoint;

/** What the motor driver gets. */
typedef struct fw_motors {
  float rotor_speed[4]; /**< commanded rotor speeds, FIRMWARE_LAYOUT's numbering [rad/s] */
  uint16_t ratio[4];    /**< the same as a duty ratio 0..65535 of max_rotor_speed */
  uint8_t enabled;      /**< 0: motors off (configuration or argument error) */
} fw_motors;

/** What the controller exposes for logging (a log/param framework would read these). */
typedef struct fw_telemetry {
  int32_t init_result; /**< quadctl_init()'s return code */
  quadctl_validation validation;
  uint32_t status;       /**< QUADCTL_STATUS_* of the last step */
  uint32_t status_seen;  /**< every status bit since init (sticky) */
  uint32_t steps;        /**< steps since init */
  uint32_t missed_ticks; /**< ticks that did not follow the previous one */
  uint32_t esc_status;   /**< quadctl_set_measured_rotor_speed() of the last ESC speeds used */
  uint32_t esc_refused;  /**< ESC speed sets refused (NaN, Inf or negative) */
  quadctl_output last;   /**< the last step's full output */
} fw_telemetry;

/** Builds the controller (vehicle parameters, gains, control period 1/FIRMWARE_CONTROL_RATE_HZ)
 * in static storage. Safe to call again: the controller starts afresh. */
void controller_init(void);

/** Self-test: the configuration validated, and one hover step (at the origin, level, at rest)
 * gives thrust m g, four equal rotor speeds and status 0. Leaves the controller reset.
 * Returns 1 when it passes, 0 otherwise. */
int controller_test(void);

/** One control step (tick: the caller's 500 Hz counter). Writes the motor commands. */
void controller_step(uint32_t tick, const fw_sensors* sensors, const fw_setpoint* setpoint,
                     fw_motors* motors);

/** Rotor speeds measured by the ESCs [rad/s] (e.g. DShot or UAVCAN telemetry), numbered as
 * FIRMWARE_LAYOUT: kept until the next controller_step(), which takes its gyroscopic terms from
 * them instead of from its last command (quadctl_set_measured_rotor_speed()). Optional: without
 * it the commanded speeds are used. Call it from the same context as controller_step() (it is
 * not interrupt-safe against it). NULL is ignored. */
void controller_esc_speeds(const float speed[4]);

/** The controller's telemetry (static; valid after controller_init()). */
const fw_telemetry* controller_telemetry(void);

/** The vehicle parameters the controller was built with. */
void controller_parameters(quadctl_params* out);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* FIRMWARE_CONTROLLER_H */
