/*
 * The quadctl C API used from C (C99, -Wall -Wextra -Wpedantic -Werror), linked with the C
 * linker against src/quadctl_c.cpp compiled with -fno-exceptions -fno-rtti.
 *
 * Checks, for every controller kind in both rotor layouts ("+" and X): init with the defaults,
 * a hover step (thrust m g, equal rotor speeds, status 0), a tilted, turning step whose rotor
 * speeds give the achieved wrench through the layout's own numbering (the header's convention
 * block, computed here), a NaN state (non-finite-state bit, finite outputs); a 3 s flight of
 * the X layout against a rigid body written here from the X table (its rotor speeds mapped to
 * thrust and torques by that table), from an offset to within 5 mm; measured rotor speeds (their
 * status bits, and that the next step uses them); invalid parameters and configurations (init
 * fails naming the field, e.g. an unknown layout; steps then report an invalid configuration
 * with the motors off); NULL pointers everywhere (an error, never a crash); the status names;
 * the NED/FRD conversions. Exit status 0 when every check passes.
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

/* The rotors of a layout as the header's convention block gives them: position (x, y) in units
 * of the arm length, spin (+1 counter-clockwise seen from above). */
typedef struct rotor_geometry {
  float x, y, spin;
} rotor_geometry;

static void layout_rotors(int32_t layout, rotor_geometry r[4]) {
  const float a = 0.70710678f; /* 1/sqrt 2 */
  if (layout == QUADCTL_LAYOUT_X) {
    /* 1 front right CCW, 2 rear left CCW, 3 front left CW, 4 rear right CW */
    r[0].x = a, r[0].y = -a, r[0].spin = 1.0f;
    r[1].x = -a, r[1].y = a, r[1].spin = 1.0f;
    r[2].x = a, r[2].y = a, r[2].spin = -1.0f;
    r[3].x = -a, r[3].y = -a, r[3].spin = -1.0f;
  } else {
    /* 1 left CW, 2 rear CCW, 3 right CW, 4 front CCW */
    r[0].x = 0.0f, r[0].y = 1.0f, r[0].spin = -1.0f;
    r[1].x = -1.0f, r[1].y = 0.0f, r[1].spin = 1.0f;
    r[2].x = 0.0f, r[2].y = -1.0f, r[2].spin = -1.0f;
    r[3].x = 1.0f, r[3].y = 0.0f, r[3].spin = 1.0f;
  }
}

/* (u1..u4) and Omega_r of rotor speeds in a layout's numbering: thrust b O^2 along +z at
 * (x, y) l gives the torque (y, -x, 0) l b O^2, the drag -spin d O^2 about +z. */
static void wrench_of(const quadctl_params* p, int32_t layout, const float speed[4], float u[4],
                      float* omega_r) {
  rotor_geometry r[4];
  int i;
  layout_rotors(layout, r);
  u[0] = u[1] = u[2] = u[3] = 0.0f;
  *omega_r = 0.0f;
  for (i = 0; i < 4; ++i) {
    const float f = p->thrust_factor * speed[i] * speed[i];
    u[0] += f;
    u[1] += r[i].y * p->arm_length * f;
    u[2] -= r[i].x * p->arm_length * f;
    u[3] -= r[i].spin * p->drag_factor * speed[i] * speed[i];
    *omega_r += r[i].spin * speed[i];
  }
}

static const char* layout_name(int32_t layout) {
  return layout == QUADCTL_LAYOUT_X ? "x" : (layout == QUADCTL_LAYOUT_PLUS ? "plus" : "unknown");
}

static void test_kind(int32_t kind, int32_t layout) {
  char ctx[64];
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

  sprintf(ctx, "%s, %s", kind_name(kind), layout_name(layout));
  quadctl_params_default(&params);
  check(quadctl_config_default(kind, &config) == QUADCTL_OK, "config_default returns OK", ctx);
  check(config.kind == kind, "config_default sets the kind", ctx);
  check(config.layout == QUADCTL_LAYOUT_PLUS, "config_default: the + layout", ctx);
  config.layout = layout;
  memset(&validation, 0x55, sizeof validation);
  check(quadctl_init(&controller, &params, &config, &validation) == QUADCTL_OK, "init OK", ctx);
  check(validation.ok == 1 && validation.field[0] == '\0' && validation.problem[0] == '\0',
        "validation ok, empty field and problem", ctx);
  check(quadctl_kind(&controller) == kind, "quadctl_kind", ctx);
  check(quadctl_layout(&controller) == layout, "quadctl_layout", ctx);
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

  /* Tilted and turning, off the reference: the rotor speeds give the achieved wrench and Omega_r
   * through the layout's numbering (each torque axis exercised). */
  {
    float u[4];
    float omega_r;
    level_at_rest(&state);
    state.attitude[0] = 0.99875f; /* about 5 degrees about (1, -1, 0.5)/|.| */
    state.attitude[1] = 0.033f;
    state.attitude[2] = -0.033f;
    state.attitude[3] = 0.0165f;
    state.body_rate[0] = 0.3f;
    state.body_rate[1] = -0.2f;
    state.body_rate[2] = 0.4f;
    state.position[0] = 0.05f;
    state.position[1] = -0.04f;
    reference.yaw = 0.2f;
    quadctl_reset(&controller);
    status = quadctl_step(&controller, &state, &reference, &out);
    check(!QUADCTL_STATUS_IS_ERROR(status), "tilted: no error", ctx);
    wrench_of(&params, layout, out.rotor_speed, u, &omega_r);
    check(near(u[0], out.achieved_input[0], 1e-4f * weight), "tilted: thrust of the numbering",
          ctx);
    for (i = 1; i < 4; ++i) {
      check(fabsf(out.achieved_input[i]) > 1e-5f, "tilted: a torque about every axis", ctx);
      check(near(u[i], out.achieved_input[i], 1e-3f * fabsf(out.achieved_input[i]) + 1e-7f),
            "tilted: torque of the numbering", ctx);
    }
    check(near(omega_r, out.omega_r, 1e-4f * out.rotor_speed[0]),
          "tilted: Omega_r of the numbering", ctx);
    reference.yaw = 0.0f;
  }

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

  /* Measured rotor speeds: the status bits of each case. */
  {
    float speed[4];
    for (i = 0; i < 4; ++i) speed[i] = out.rotor_speed[i];
    check(quadctl_set_measured_rotor_speed(&controller, speed) == 0u, "measured: taken", ctx);
    speed[2] = nanf("");
    check(quadctl_set_measured_rotor_speed(&controller, speed) == QUADCTL_STATUS_NON_FINITE_STATE,
          "measured NaN: non-finite state", ctx);
    speed[2] = INFINITY;
    check(quadctl_set_measured_rotor_speed(&controller, speed) == QUADCTL_STATUS_NON_FINITE_STATE,
          "measured Inf: non-finite state", ctx);
    speed[2] = -1.0f;
    check(quadctl_set_measured_rotor_speed(&controller, speed) ==
              QUADCTL_STATUS_INVALID_CONFIGURATION,
          "measured negative: invalid configuration", ctx);
    check(quadctl_set_measured_rotor_speed(&controller, NULL) == QUADCTL_STATUS_INVALID_ARGUMENT,
          "measured NULL speeds: invalid argument", ctx);
    status = quadctl_step(&controller, &state, &reference, &out);
    check(status == 0u, "a step after measured speeds", ctx);
  }
}

/* The measured rotor speeds reach the next step: equal controllers step the same turning
 * state; one told of speeds far from its command gives other torques (the gyroscopic term), one
 * told of exactly its last command the same output as one told nothing. */
static void test_measured_speed(int32_t kind, int32_t layout) {
  char ctx[64];
  quadctl_params params;
  quadctl_config config;
  quadctl_controller a;
  quadctl_controller b;
  quadctl_controller c;
  quadctl_state state;
  quadctl_reference reference;
  quadctl_output out_a;
  quadctl_output out_b;
  quadctl_output out_c;
  float speed[4];
  int i;
  int differ = 0;

  sprintf(ctx, "measured speeds, %s, %s", kind_name(kind), layout_name(layout));
  quadctl_params_default(&params);
  params.rotor_inertia = 1e-4f; /* a gyroscopic term large enough to see */
  quadctl_config_default(kind, &config);
  config.layout = layout;
  check(quadctl_init(&a, &params, &config, NULL) == QUADCTL_OK &&
            quadctl_init(&b, &params, &config, NULL) == QUADCTL_OK &&
            quadctl_init(&c, &params, &config, NULL) == QUADCTL_OK,
        "init", ctx);
  level_at_rest(&state);
  state.body_rate[0] = 1.0f;
  state.body_rate[1] = -0.8f;
  memset(&reference, 0, sizeof reference);
  quadctl_step(&a, &state, &reference, &out_a);
  quadctl_step(&b, &state, &reference, &out_b);
  quadctl_step(&c, &state, &reference, &out_c);
  check(quadctl_set_measured_rotor_speed(&c, out_c.rotor_speed) == 0u, "own command taken", ctx);
  /* Rotors 1 and 2 fast, 3 and 4 slow: a large Omega_r of either sign convention. */
  speed[0] = speed[1] = 0.9f * params.max_rotor_speed;
  speed[2] = speed[3] = 1.1f * params.min_rotor_speed;
  check(quadctl_set_measured_rotor_speed(&b, speed) == 0u, "measured speeds taken", ctx);
  quadctl_step(&a, &state, &reference, &out_a);
  quadctl_step(&b, &state, &reference, &out_b);
  quadctl_step(&c, &state, &reference, &out_c);
  for (i = 1; i < 4; ++i) differ = differ || out_a.requested_input[i] != out_b.requested_input[i];
  check(differ, "the measured speeds change the next step's torques", ctx);
  check(memcmp(&out_a, &out_c, sizeof out_a) == 0,
        "measured = the last command: the same step as without", ctx);
}

/* A rigid body with the X table of the header (not the library's model): thrust and torques
 * from the rotor speeds in the X numbering, Newton-Euler, semi-implicit Euler steps of 0.5 ms
 * with the speeds held over each 2 ms control period. The X layout, from 5 cm off and 5 degrees
 * of roll, must hover on the reference within 5 mm after 3 s, level and facing east. */
typedef struct body {
  float p[3], v[3], q[4], w[3];
} body;

static void body_step(body* s, const quadctl_params* prm, const float u[4], float dt) {
  /* thrust direction R e_z, R from q = (w, x, y, z) */
  const float qw = s->q[0], qx = s->q[1], qy = s->q[2], qz = s->q[3];
  const float ez[3] = {2.0f * (qx * qz + qw * qy), 2.0f * (qy * qz - qw * qx),
                       1.0f - 2.0f * (qx * qx + qy * qy)};
  const float inertia[3] = {prm->inertia_xx, prm->inertia_yy, prm->inertia_zz};
  float jw[3];
  float dq[4];
  float n;
  int i;
  for (i = 0; i < 3; ++i) {
    s->v[i] += dt * (ez[i] * u[0] / prm->mass - (i == 2 ? prm->gravity : 0.0f));
    s->p[i] += dt * s->v[i];
    jw[i] = inertia[i] * s->w[i];
  }
  /* J w' = tau - w x J w */
  s->w[0] += dt * (u[1] - (s->w[1] * jw[2] - s->w[2] * jw[1])) / inertia[0];
  s->w[1] += dt * (u[2] - (s->w[2] * jw[0] - s->w[0] * jw[2])) / inertia[1];
  s->w[2] += dt * (u[3] - (s->w[0] * jw[1] - s->w[1] * jw[0])) / inertia[2];
  /* q' = q (0, w) / 2 */
  dq[0] = -0.5f * (qx * s->w[0] + qy * s->w[1] + qz * s->w[2]);
  dq[1] = 0.5f * (qw * s->w[0] + qy * s->w[2] - qz * s->w[1]);
  dq[2] = 0.5f * (qw * s->w[1] + qz * s->w[0] - qx * s->w[2]);
  dq[3] = 0.5f * (qw * s->w[2] + qx * s->w[1] - qy * s->w[0]);
  n = 0.0f;
  for (i = 0; i < 4; ++i) {
    s->q[i] += dt * dq[i];
    n += s->q[i] * s->q[i];
  }
  n = sqrtf(n);
  for (i = 0; i < 4; ++i) s->q[i] /= n;
}

static void test_x_flight(int32_t kind) {
  char ctx[64];
  quadctl_params params;
  quadctl_config config;
  quadctl_controller controller;
  quadctl_state state;
  quadctl_reference reference;
  quadctl_output out;
  body s;
  uint32_t seen = 0u;
  int k;
  int j;
  int i;
  float u[4];
  float omega_r;

  sprintf(ctx, "X flight, %s", kind_name(kind));
  quadctl_params_default(&params);
  quadctl_config_default(kind, &config);
  config.layout = QUADCTL_LAYOUT_X;
  check(quadctl_init(&controller, &params, &config, NULL) == QUADCTL_OK, "init", ctx);
  memset(&s, 0, sizeof s);
  s.p[0] = 0.05f;
  s.p[1] = -0.05f;
  s.p[2] = -0.05f;
  s.q[0] = 0.99905f; /* 5 degrees of roll */
  s.q[1] = 0.04362f;
  memset(&reference, 0, sizeof reference);
  for (k = 0; k < 1500; ++k) { /* 3 s at 500 Hz */
    for (i = 0; i < 3; ++i) {
      state.position[i] = s.p[i];
      state.velocity[i] = s.v[i];
      state.body_rate[i] = s.w[i];
    }
    for (i = 0; i < 4; ++i) state.attitude[i] = s.q[i];
    seen |= quadctl_step(&controller, &state, &reference, &out);
    /* The ESCs report the speeds they run at: the commanded ones. */
    seen |= quadctl_set_measured_rotor_speed(&controller, out.rotor_speed);
    wrench_of(&params, QUADCTL_LAYOUT_X, out.rotor_speed, u, &omega_r);
    for (j = 0; j < 4; ++j) body_step(&s, &params, u, config.control_period / 4.0f);
  }
  check(!QUADCTL_STATUS_IS_ERROR(seen), "no error in flight", ctx);
  check(fabsf(s.p[0]) < 5e-3f && fabsf(s.p[1]) < 5e-3f && fabsf(s.p[2]) < 5e-3f,
        "on the reference within 5 mm", ctx);
  check(fabsf(s.q[1]) < 5e-3f && fabsf(s.q[2]) < 5e-3f && fabsf(s.q[3]) < 5e-3f,
        "level, facing east", ctx);
  check(fabsf(s.v[0]) + fabsf(s.v[1]) + fabsf(s.v[2]) < 1e-2f, "at rest", ctx);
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
  config.layout = 2;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_CONFIG, "layout", "layout 2");
  config.layout = -1;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_CONFIG, "layout", "layout -1");
  quadctl_config_default(QUADCTL_KIND_GEOMETRIC, &config);
  config.layout = 0x7fffffff;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_CONFIG, "layout", "geometric, layout max");
  /* The layout is checked before the parameters (it decides what is constructed), after the
   * kind. */
  params.mass = 0.0f;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_CONFIG, "layout", "layout before params");
  config.kind = 42;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_CONFIG, "kind", "kind before layout");
  quadctl_params_default(&params);
  /* Parameters are checked first for the X layout too. */
  quadctl_config_default(QUADCTL_KIND_STATE_TRANSFORMATION_SO3, &config);
  config.layout = QUADCTL_LAYOUT_X;
  params.max_rotor_speed = 10.0f;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_PARAMS, "max_rotor_speed",
                 "X: rotors cannot lift");
  quadctl_params_default(&params);
  config.gains.k9 = -1.0f;
  expect_invalid(&params, &config, QUADCTL_ERROR_INVALID_CONFIG, "gains.k9", "X: k9 < 0");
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
  check(quadctl_layout(NULL) == -1 && quadctl_layout(&never_initialised) == -1, "layout(NULL) = -1",
        ctx);
  {
    float speed[4] = {400.0f, 400.0f, 400.0f, 400.0f};
    quadctl_controller failed;
    check(quadctl_set_measured_rotor_speed(NULL, speed) == QUADCTL_STATUS_INVALID_ARGUMENT,
          "set_measured_rotor_speed(NULL controller)", ctx);
    check(quadctl_set_measured_rotor_speed(NULL, NULL) == QUADCTL_STATUS_INVALID_ARGUMENT,
          "set_measured_rotor_speed(NULL, NULL)", ctx);
    check(quadctl_set_measured_rotor_speed(&never_initialised, speed) ==
              QUADCTL_STATUS_INVALID_ARGUMENT,
          "set_measured_rotor_speed(uninitialised)", ctx);
    check(quadctl_init(&failed, NULL, &config, NULL) == QUADCTL_ERROR_NULL_ARGUMENT,
          "init(NULL params)", ctx);
    check(quadctl_kind(&failed) == -1 && quadctl_layout(&failed) == -1, "failed: kind, layout -1",
          ctx);
    check(quadctl_set_measured_rotor_speed(&failed, speed) == QUADCTL_STATUS_INVALID_CONFIGURATION,
          "set_measured_rotor_speed(failed init)", ctx);
    check(quadctl_set_measured_rotor_speed(&failed, NULL) ==
              (QUADCTL_STATUS_INVALID_CONFIGURATION | QUADCTL_STATUS_INVALID_ARGUMENT),
          "set_measured_rotor_speed(failed init, NULL)", ctx);
  }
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
  int32_t layout;
  for (kind = 0; kind < QUADCTL_KIND_COUNT; ++kind) {
    for (layout = 0; layout < QUADCTL_LAYOUT_COUNT; ++layout) {
      test_kind(kind, layout);
      test_measured_speed(kind, layout);
    }
    test_x_flight(kind);
  }
  test_invalid();
  test_null_and_uninitialised();
  test_status_names();
  test_frames();
  printf("%d checks, %d failures; sizeof(quadctl_controller) = %u bytes\n", g_checks, g_failures,
         (unsigned)sizeof(quadctl_controller));
  return g_failures == 0 ? 0 : 1;
}
