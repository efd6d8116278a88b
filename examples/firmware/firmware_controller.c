/*
 * An out-of-tree firmware controller on the quadctl C API (see firmware_controller.h and
 * README.md in this folder). Everything lives in static storage; nothing here allocates,
 * blocks or uses double precision.
 */
#include "firmware_controller.h"

#include <quadctl/c/quadctl_c.h>

#include <stddef.h>
#include <string.h>

/* The controller and what it was built from: static storage, sized by the C API. */
static quadctl_controller g_controller;
static quadctl_params g_params;
static fw_telemetry g_telemetry;
static uint32_t g_last_tick;
static float g_esc_speed[4]; /* the ESCs' last report, until the next step */
static int g_esc_fresh;

/* The vehicle. A real firmware sets its own values here (or reads them from its parameter
 * store); these are the library's defaults: the paper's 1 kg "+" quadrotor. */
static void vehicle_parameters(quadctl_params* p) {
  quadctl_params_default(p);
  /* p->mass = 0.032f; p->arm_length = 0.046f; ... for a smaller vehicle */
}

void controller_init(void) {
  quadctl_config config;
  memset(&g_telemetry, 0, sizeof g_telemetry);
  g_last_tick = 0u;
  g_esc_fresh = 0;
  vehicle_parameters(&g_params);
  /* The flight preset: rigid-body torque map, integral action, angular disturbance observer. */
  (void)quadctl_config_flight(QUADCTL_KIND_STATE_TRANSFORMATION, &config);
  config.control_period = 1.0f / (float)FIRMWARE_CONTROL_RATE_HZ;
  config.layout = FIRMWARE_LAYOUT; /* the frame: "+" or X (firmware_controller.h) */
  g_telemetry.init_result =
      (int32_t)quadctl_init(&g_controller, &g_params, &config, &g_telemetry.validation);
}

int controller_test(void) {
  quadctl_state state;
  quadctl_reference reference;
  quadctl_output out;
  uint32_t status;
  float weight;
  float thrust_error;
  int i;
  int ok = 1;

  if (g_telemetry.init_result != QUADCTL_OK || !g_telemetry.validation.ok) return 0;
  if (quadctl_control_period(&g_controller) != 1.0f / (float)FIRMWARE_CONTROL_RATE_HZ) return 0;
  if (quadctl_layout(&g_controller) != FIRMWARE_LAYOUT) return 0;

  /* Hover at the origin: level, at rest, on the reference. */
  memset(&state, 0, sizeof state);
  state.attitude[0] = 1.0f;
  memset(&reference, 0, sizeof reference);
  status = quadctl_step(&g_controller, &state, &reference, &out);
  quadctl_reset(&g_controller); /* the test step must not seed the estimates */

  weight = g_params.mass * g_params.gravity;
  thrust_error = out.achieved_input[0] - weight;
  if (thrust_error < 0.0f) thrust_error = -thrust_error;
  if (status != 0u || out.status != 0u) ok = 0;
  if (!(thrust_error <= 1e-4f * weight)) ok = 0;
  for (i = 1; i < 4; ++i) {
    if (out.rotor_speed[i] != out.rotor_speed[0]) ok = 0;
  }
  if (!(out.rotor_speed[0] > g_params.min_rotor_speed &&
        out.rotor_speed[0] < g_params.max_rotor_speed))
    ok = 0;
  return ok;
}

/* Sensors and setpoint to the C API's structs, in quadctl's ENU/FLU. */
static void to_state(const fw_sensors* s, quadctl_state* x) {
  int i;
  for (i = 0; i < 3; ++i) {
    x->position[i] = s->position[i];
    x->velocity[i] = s->velocity[i];
    x->body_rate[i] = s->body_rate[i];
  }
  for (i = 0; i < 4; ++i) x->attitude[i] = s->quaternion[i];
#if FIRMWARE_NED_FRD
  (void)quadctl_state_from_ned_frd(x, x);
#endif
}

static void to_reference(const fw_setpoint* sp, quadctl_reference* r) {
  int i;
  memset(r, 0, sizeof *r); /* yaw acceleration: 0 */
  for (i = 0; i < 3; ++i) {
    r->position[i] = sp->position[i];
    r->velocity[i] = sp->velocity[i];
    r->acceleration[i] = sp->acceleration[i];
    r->jerk[i] = sp->jerk[i];
    r->snap[i] = sp->snap[i];
  }
  r->yaw = sp->yaw;
  r->yaw_rate = sp->yaw_rate;
#if FIRMWARE_NED_FRD
  (void)quadctl_reference_from_ned(r, r);
#endif
}

void controller_step(uint32_t tick, const fw_sensors* sensors, const fw_setpoint* setpoint,
                     fw_motors* motors) {
  quadctl_state state;
  quadctl_reference reference;
  const uint32_t motors_off =
      QUADCTL_STATUS_INVALID_CONFIGURATION | QUADCTL_STATUS_INVALID_ARGUMENT;
  uint32_t status;
  int i;

  if (g_telemetry.steps > 0u && tick != g_last_tick + 1u) ++g_telemetry.missed_ticks;
  g_last_tick = tick;
  if (sensors != NULL) to_state(sensors, &state);
  if (setpoint != NULL) to_reference(setpoint, &reference);
  if (g_esc_fresh) {
    g_esc_fresh = 0;
    g_telemetry.esc_status = quadctl_set_measured_rotor_speed(&g_controller, g_esc_speed);
    if (g_telemetry.esc_status != 0u) ++g_telemetry.esc_refused;
  }
  /* A NULL sensor or setpoint pointer is passed on: the C API reports it and flies its
   * documented fallback. */
  status = quadctl_step(&g_controller, sensors != NULL ? &state : NULL,
                        setpoint != NULL ? &reference : NULL, &g_telemetry.last);
  g_telemetry.status = status;
  g_telemetry.status_seen |= status;
  ++g_telemetry.steps;
  if (motors == NULL) return;

  motors->enabled = (status & motors_off) == 0u ? 1u : 0u;
  for (i = 0; i < 4; ++i) {
    const float speed = motors->enabled ? g_telemetry.last.rotor_speed[i] : 0.0f;
    float ratio = speed / g_params.max_rotor_speed * 65535.0f + 0.5f;
    if (!(ratio >= 0.0f)) ratio = 0.0f;
    if (ratio > 65535.0f) ratio = 65535.0f;
    motors->rotor_speed[i] = speed;
    motors->ratio[i] = (uint16_t)ratio;
  }
}

void controller_esc_speeds(const float speed[4]) {
  int i;
  if (speed == NULL) return;
  for (i = 0; i < 4; ++i) g_esc_speed[i] = speed[i];
  g_esc_fresh = 1;
}

const fw_telemetry* controller_telemetry(void) { return &g_telemetry; }

void controller_parameters(quadctl_params* out) {
  if (out != NULL) *out = g_params;
}
