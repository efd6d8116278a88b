/*
 * The quadctl C API used from C (C99, -Wall -Wextra -Wpedantic -Werror), linked with the C
 * linker against src/quadctl_c.cpp compiled with -fno-exceptions -fno-rtti.
 *
 * Checks, for every controller kind: init with the defaults, a hover step (thrust m g, equal
 * rotor speeds, status 0), a NaN state (non-finite-state bit, finite outputs); invalid
 * parameters and configurations (init fails naming the field; steps then report an invalid
 * configuration with the motors off); NULL pointers everywhere (an error, never a crash); the
 * status names; the NED/FRD conversions. Exit status 0 when every check passes.
 */
#include <quadctl/c/quadctl_c.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

static int g_failures = 0;
static int g_checks = 0;

static void check(int ok, const char* what, const char* context) {
  ++g_checks;
  if (!ok) {
    ++g_failures;
    printf("FAIL [%s] %s\n", context, what);
  }
}

static const char* kind_name(int32_t kind) {
  switch (kind) {
    case QUADCTL_KIND_STATE_TRANSFORMATION:
      return "state-transformation";
    case QUADCTL_KIND_SAA_PD:
      return "saa-pd";
    case QUADCTL_KIND_GEOMETRIC:
      return "geometric";
    case QUADCTL_KIND_STATE_TRANSFORMATION_SO3:
      return "state-transformation-so3";
    default:
      return "unknown";
  }
}

static int all_finite(const float* v, int n) {
  int i;
  for (i = 0; i < n; ++i) {
    if (!isfinite(v[i])) return 0;
  }
  return 1;
}

static int output_finite(const quadctl_output* o) {
  return all_finite(o->achieved_input, 4) && all_finite(o->requested_input, 4) &&
         all_finite(o->rotor_speed, 4) && all_finite(&o->omega_r, 1) &&
         all_finite(o->reference_euler, 3) && all_finite(o->reference_euler_rate, 3) &&
         all_finite(o->reference_euler_accel, 3) && all_finite(&o->errors.altitude, 1) &&
         all_finite(&o->errors.altitude_rate, 1) && all_finite(o->errors.position, 2) &&
         all_finite(o->errors.velocity, 2) && all_finite(o->errors.attitude, 3) &&
         all_finite(o->errors.attitude_rate, 3) && all_finite(o->commanded_accel, 3) &&
         all_finite(&o->collective_accel, 1);
}

static int all_zero(const float* v, int n) {
  int i;
  for (i = 0; i < n; ++i) {
    if (v[i] != 0.0f) return 0;
  }
  return 1;
}

static void level_at_rest(quadctl_state* s) {
  memset(s, 0, sizeof *s);
  s->attitude[0] = 1.0f;
}

static int near(float a, float b, float tol) { return fabsf(a - b) <= tol; }

static void test_kind(int32_t kind) {
  const char* ctx = kind_name(kind);
  quadctl_params params;
  quadctl_config config;
  quadctl_validation validation;
  quadctl_controller controller;
  quadctl_state state;
  quadctl_reference reference;
  quadctl_output out;
  uint32_t status;
  float weight;
  int i;

  quadctl_params_default(&params);
  check(quadctl_config_default(kind, &config) == QUADCTL_OK, "config_default returns OK", ctx);
  check(config.kind == kind, "config_default sets the kind", ctx);
  memset(&validation, 0x55, sizeof validation);
  check(quadctl_init(&controller, &params, &config, &validation) == QUADCTL_OK, "init OK", ctx);
  check(validation.ok == 1 && validation.field[0] == '\0' && validation.problem[0] == '\0',
        "validation ok, empty field and problem", ctx);
  check(quadctl_kind(&controller) == kind, "quadctl_kind", ctx);
  check(quadctl_control_period(&controller) == config.control_period, "control period", ctx);

  /* Hover: level, at rest, on the reference. */
  level_at_rest(&state);
  memset(&reference, 0, sizeof reference);
  status = quadctl_step(&controller, &state, &reference, &out);
  weight = params.mass * params.gravity;
  check(status == 0u && out.status == 0u, "hover: status 0", ctx);
  check(near(out.achieved_input[0], weight, 1e-4f * weight), "hover: thrust = m g", ctx);
  check(near(out.requested_input[0], weight, 1e-4f * weight), "hover: requested thrust", ctx);
  for (i = 1; i < 4; ++i) {
    check(near(out.rotor_speed[i], out.rotor_speed[0], 1e-4f * out.rotor_speed[0]),
          "hover: equal rotor speeds", ctx);
    check(fabsf(out.achieved_input[i]) <= 1e-6f, "hover: zero torques", ctx);
  }
  check(out.rotor_speed[0] > params.min_rotor_speed && out.rotor_speed[0] < params.max_rotor_speed,
        "hover: rotor speed within the limits", ctx);
  check(output_finite(&out), "hover: finite output", ctx);

  /* The same hover expressed in NED/FRD (level, nose north) gives the same thrust. */
  {
    quadctl_state ned;
    memset(&ned, 0, sizeof ned);
    ned.attitude[0] = 1.0f; /* level, nose north */
    check(quadctl_state_from_ned_frd(&ned, &state) == QUADCTL_OK, "from NED/FRD", ctx);
    reference.yaw = 1.5707963f; /* facing north in ENU */
    quadctl_reset(&controller);
    status = quadctl_step(&controller, &state, &reference, &out);
    check(!QUADCTL_STATUS_IS_ERROR(status), "NED hover: no error", ctx);
    check(near(out.achieved_input[0], weight, 1e-3f * weight), "NED hover: thrust = m g", ctx);
    reference.yaw = 0.0f;
  }

  /* A NaN in the state: the error bit, the hover fallback, every output finite. */
  level_at_rest(&state);
  state.velocity[1] = nanf("");
  status = quadctl_step(&controller, &state, &reference, &out);
  check((status & QUADCTL_STATUS_NON_FINITE_STATE) != 0u, "NaN state: non-finite-state bit", ctx);
  check(QUADCTL_STATUS_IS_ERROR(status), "NaN state: an error", ctx);
  check(out.status == status, "NaN state: output status = return value", ctx);
  check(output_finite(&out), "NaN state: finite output", ctx);
  check(near(out.achieved_input[0], weight, 1e-3f * weight), "NaN state: hover fallback", ctx);
  /* An infinite reference. */
  level_at_rest(&state);
  reference.snap[2] = INFINITY;
  status = quadctl_step(&controller, &state, &reference, &out);
  check((status & QUADCTL_STATUS_NON_FINITE_REFERENCE) != 0u, "Inf reference: its bit", ctx);
  check(output_finite(&out), "Inf reference: finite output", ctx);
  reference.snap[2] = 0.0f;
  /* A zero quaternion is unusable state. */
  memset(&state, 0, sizeof state);
  status = quadctl_step(&controller, &state, &reference, &out);
  check((status & QUADCTL_STATUS_NON_FINITE_STATE) != 0u, "zero quaternion: non-finite state", ctx);
  check(output_finite(&out), "zero quaternion: finite output", ctx);

  /* NULL state / reference: the fallback, flagged; NULL output: nothing written. */
  status = quadctl_step(&controller, NULL, &reference, &out);
  check((status & QUADCTL_STATUS_INVALID_ARGUMENT) != 0u &&
            (status & QUADCTL_STATUS_NON_FINITE_STATE) != 0u,
        "NULL state: invalid argument + non-finite state", ctx);
  check(output_finite(&out), "NULL state: finite output", ctx);
  level_at_rest(&state);
  status = quadctl_step(&controller, &state, NULL, &out);
  check((status & QUADCTL_STATUS_INVALID_ARGUMENT) != 0u &&
            (status & QUADCTL_STATUS_NON_FINITE_REFERENCE) != 0u,
        "NULL reference: invalid argument + non-finite reference", ctx);
  status = quadctl_step(&controller, &state, &reference, NULL);
  check(status == QUADCTL_STATUS_INVALID_ARGUMENT, "NULL output: invalid argument only", ctx);

  /* After a reset the hover step is as before. */
  quadctl_reset(&controller);
  status = quadctl_step(&controller, &state, &reference, &out);
  check(status == 0u && near(out.achieved_input[0], weight, 1e-4f * weight), "reset: hover again",
        ctx);
}

/* Init must fail with `code`, naming `field`; every step then has the motors off. */
static void expect_invalid(const quadctl_params* params, const quadctl_config* config, int code,
                           const char* field, const char* ctx) {
  quadctl_controller controller;
  quadctl_validation validation;
  quadctl_state state;
  quadctl_reference reference;
  quadctl_output out;
  uint32_t status;
  char what[160];

  memset(&validation, 0, sizeof validation);
  check(quadctl_init(&controller, params, config, &validation) == code, "init fails with the code",
        ctx);
  check(validation.ok == 0, "validation not ok", ctx);
  sprintf(what, "names the field '%s' (got '%s')", field, validation.field);
  check(strcmp(validation.field, field) == 0, what, ctx);
  check(validation.problem[0] != '\0', "says what is wrong", ctx);
  check(quadctl_init(&controller, params, config, NULL) == code, "NULL validation is fine", ctx);
  level_at_rest(&state);
  memset(&reference, 0, sizeof reference);
  status = quadctl_step(&controller, &state, &reference, &out);
  check((status & QUADCTL_STATUS_INVALID_CONFIGURATION) != 0u,
        "step reports an invalid configuration", ctx);
  check(all_zero(out.rotor_speed, 4) && all_zero(out.achieved_input, 4), "motors off", ctx);
  check(output_finite(&out), "finite output", ctx);
}

static void test_invalid(void) {
  quadctl_params params;
  quadctl_config config;
  quadctl_params_default(&params);

  params.mass = 0.0f;
  quadctl_config_default(QUADCTL_KIND_STATE_TRANSFORMATION, &config);
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_PARAMS, "mass", "mass 0");
  params.mass = nanf("");
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_PARAMS, "mass", "mass NaN");
  quadctl_params_default(&params);
  params.max_rotor_speed = 10.0f;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_PARAMS, "max_rotor_speed",
                 "rotors cannot lift");
  quadctl_params_default(&params);

  config.gains.k1 = -1.0f;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_CONFIG, "gains.k1", "k1 < 0");
  quadctl_config_default(QUADCTL_KIND_SAA_PD, &config);
  config.pd.kd = 0.0f;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_CONFIG, "pd.kd", "kd 0");
  quadctl_config_default(QUADCTL_KIND_STATE_TRANSFORMATION_SO3, &config);
  config.limits.max_reference_tilt = 2.0f;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_CONFIG, "limits.max_reference_tilt",
                 "tilt limit 2 rad");
  quadctl_config_default(QUADCTL_KIND_STATE_TRANSFORMATION, &config);
  config.derivatives = 17;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_CONFIG, "derivatives",
                 "unknown derivatives option");
  quadctl_config_default(QUADCTL_KIND_STATE_TRANSFORMATION, &config);
  config.control_period = 0.0f;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_CONFIG, "control_period", "period 0");
  quadctl_config_default(QUADCTL_KIND_GEOMETRIC, &config);
  config.geometric_gains.position_kp[1] = -5.0f;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_CONFIG, "geometric_gains.position_kp",
                 "geometric kp < 0");
  quadctl_config_default(QUADCTL_KIND_STATE_TRANSFORMATION, &config);
  config.kind = 42;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_CONFIG, "kind", "unknown kind");
  check(quadctl_config_default(-1, &config) == QUADCTL_ERROR_INVALID_CONFIG,
        "config_default of an unknown kind", "config_default");
  /* Parameters are checked before the configuration. */
  params.mass = 0.0f;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_CONFIG, "kind", "kind before params");
  quadctl_config_default(QUADCTL_KIND_STATE_TRANSFORMATION, &config);
  config.gains.k2 = 0.0f;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_PARAMS, "mass", "params before config");
  /* NULL parameters or configuration. */
  quadctl_params_default(&params);
  expect_invalid(NULL, &config, QUADCTL_ERROR_NULL_ARGUMENT, "params", "NULL params");
  expect_invalid(&params, NULL, QUADCTL_ERROR_NULL_ARGUMENT, "config", "NULL config");
}

static void test_null_and_uninitialised(void) {
  static quadctl_controller never_initialised; /* zero: as a firmware's static storage */
  quadctl_params params;
  quadctl_config config;
  quadctl_validation validation;
  quadctl_state state;
  quadctl_reference reference;
  quadctl_output out;
  uint32_t status;
  const char* ctx = "NULL";

  quadctl_params_default(&params);
  quadctl_config_default(QUADCTL_KIND_STATE_TRANSFORMATION, &config);
  check(quadctl_init(NULL, &params, &config, &validation) == QUADCTL_ERROR_NULL_ARGUMENT,
        "init(NULL controller)", ctx);
  check(strcmp(validation.field, "controller") == 0, "init(NULL) names the controller", ctx);
  level_at_rest(&state);
  memset(&reference, 0, sizeof reference);
  memset(&out, 0x7f, sizeof out);
  status = quadctl_step(NULL, &state, &reference, &out);
  check(status == QUADCTL_STATUS_INVALID_ARGUMENT && out.status == status,
        "step(NULL controller): invalid argument", ctx);
  check(all_zero(out.rotor_speed, 4) && output_finite(&out), "step(NULL): motors off", ctx);
  check((quadctl_step(NULL, NULL, NULL, NULL) & QUADCTL_STATUS_INVALID_ARGUMENT) != 0u,
        "step(NULL, NULL, NULL, NULL)", ctx);
  status = quadctl_step(&never_initialised, &state, &reference, &out);
  check(status == QUADCTL_STATUS_INVALID_ARGUMENT, "uninitialised controller", ctx);
  check(all_zero(out.rotor_speed, 4), "uninitialised: motors off", ctx);
  quadctl_reset(NULL);
  quadctl_reset(&never_initialised);
  check(quadctl_control_period(NULL) == 0.0f, "control_period(NULL) = 0", ctx);
  check(quadctl_control_period(&never_initialised) == 0.0f, "control_period(uninit) = 0", ctx);
  check(quadctl_kind(NULL) == -1 && quadctl_kind(&never_initialised) == -1, "kind(NULL) = -1", ctx);
  quadctl_params_default(NULL);
  check(quadctl_config_default(QUADCTL_KIND_GEOMETRIC, NULL) == QUADCTL_ERROR_NULL_ARGUMENT,
        "config_default(NULL)", ctx);
  check(quadctl_config_flight(QUADCTL_KIND_GEOMETRIC, NULL) == QUADCTL_ERROR_NULL_ARGUMENT,
        "config_flight(NULL)", ctx);
  check(quadctl_state_from_ned_frd(NULL, &state) == QUADCTL_ERROR_NULL_ARGUMENT &&
            quadctl_state_from_ned_frd(&state, NULL) == QUADCTL_ERROR_NULL_ARGUMENT,
        "state_from_ned_frd(NULL)", ctx);
  check(quadctl_reference_from_ned(NULL, &reference) == QUADCTL_ERROR_NULL_ARGUMENT &&
            quadctl_reference_from_ned(&reference, NULL) == QUADCTL_ERROR_NULL_ARGUMENT,
        "reference_from_ned(NULL)", ctx);
}

static void test_status_names(void) {
  static const uint32_t bits[] = {
      QUADCTL_STATUS_REFERENCE_TILT_LIMITED,      QUADCTL_STATUS_COLLECTIVE_ACCELERATION_FLOOR,
      QUADCTL_STATUS_TILT_COMPENSATION_LIMITED,   QUADCTL_STATUS_THRUST_SATURATED,
      QUADCTL_STATUS_ROLL_PITCH_TORQUE_SATURATED, QUADCTL_STATUS_YAW_TORQUE_SATURATED,
      QUADCTL_STATUS_ATTITUDE_OUT_OF_DOMAIN,      QUADCTL_STATUS_NON_FINITE_STATE,
      QUADCTL_STATUS_NON_FINITE_REFERENCE,        QUADCTL_STATUS_NON_FINITE_COMMAND,
      QUADCTL_STATUS_INVALID_CONFIGURATION,       QUADCTL_STATUS_INVALID_ARGUMENT};
  static const char* names[] = {"reference_tilt_limited",      "collective_acceleration_floor",
                                "tilt_compensation_limited",   "thrust_saturated",
                                "roll_pitch_torque_saturated", "yaw_torque_saturated",
                                "attitude_out_of_domain",      "non_finite_state",
                                "non_finite_reference",        "non_finite_command",
                                "invalid_configuration",       "invalid_argument"};
  size_t i;
  for (i = 0; i < sizeof bits / sizeof bits[0]; ++i) {
    check(strcmp(quadctl_status_name(bits[i]), names[i]) == 0, names[i], "status name");
    check(QUADCTL_STATUS_IS_ERROR(bits[i]) == (bits[i] >= 0x10000u), "error mask", names[i]);
  }
  check(strcmp(quadctl_status_name(0u), "ok") == 0, "0 is ok", "status name");
  check(strcmp(quadctl_status_name(3u), "unknown") == 0, "two bits", "status name");
  check(strcmp(quadctl_status_name(1u << 12), "unknown") == 0, "unused bit", "status name");
}

static void test_frames(void) {
  quadctl_state s;
  quadctl_reference r;
  const float k = 0.70710678f;
  const char* ctx = "frames";

  /* Level, nose north in NED/FRD: +90 degrees of yaw in ENU/FLU. NED (1, 2, -3) is ENU (2, 1, 3);
   * an FRD rate (p, q, r) is (p, -q, -r) in FLU. In place (in == out). */
  memset(&s, 0, sizeof s);
  s.attitude[0] = 1.0f;
  s.position[0] = 1.0f;
  s.position[1] = 2.0f;
  s.position[2] = -3.0f;
  s.velocity[2] = 0.5f;
  s.body_rate[0] = 0.1f;
  s.body_rate[1] = 0.2f;
  s.body_rate[2] = 0.3f;
  check(quadctl_state_from_ned_frd(&s, &s) == QUADCTL_OK, "in place", ctx);
  check(near(s.attitude[0], k, 1e-6f) && s.attitude[1] == 0.0f && s.attitude[2] == 0.0f &&
            near(s.attitude[3], k, 1e-6f),
        "level north = (1, 0, 0, 1)/sqrt 2", ctx);
  check(s.position[0] == 2.0f && s.position[1] == 1.0f && s.position[2] == 3.0f, "position", ctx);
  check(s.velocity[2] == -0.5f, "velocity", ctx);
  check(s.body_rate[0] == 0.1f && s.body_rate[1] == -0.2f && s.body_rate[2] == -0.3f, "rate", ctx);

  memset(&r, 0, sizeof r);
  r.position[0] = 1.0f;
  r.acceleration[2] = -2.0f;
  r.yaw = 0.0f; /* north */
  r.yaw_rate = 0.25f;
  check(quadctl_reference_from_ned(&r, &r) == QUADCTL_OK, "reference in place", ctx);
  check(r.position[1] == 1.0f && r.position[0] == 0.0f && r.acceleration[2] == 2.0f,
        "reference vectors", ctx);
  check(near(r.yaw, 1.5707963f, 1e-6f) && r.yaw_rate == -0.25f, "reference yaw", ctx);
}

int main(void) {
  int32_t kind;
  for (kind = 0; kind < QUADCTL_KIND_COUNT; ++kind) test_kind(kind);
  test_invalid();
  test_null_and_uninitialised();
  test_status_names();
  test_frames();
  printf("%d checks, %d failures; sizeof(quadctl_controller) = %u bytes\n", g_checks, g_failures,
         (unsigned)sizeof(quadctl_controller));
  return g_failures == 0 ? 0 : 1;
}
