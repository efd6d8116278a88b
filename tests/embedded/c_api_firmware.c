/*
 * Bare-metal Cortex-M4F image of the C API: the firmware example (examples/firmware) over
 * src/quadctl_c.cpp, in C99. controller_init() and controller_test() once, then
 * controller_step() forever on volatile sensor and setpoint memory (so that nothing is
 * optimised away), with a minimal vector table and reset handler (no C library start files).
 *
 * Built by cortex_m4_build.sh with arm-none-eabi-gcc -std=c99 -mcpu=cortex-m4 -mthumb
 * -mfpu=fpv4-sp-d16 -mfloat-abi=hard -Os -Wall -Wextra -Wpedantic -Wconversion
 * -Wdouble-promotion -Werror (and src/quadctl_c.cpp with arm-none-eabi-g++ -fno-exceptions
 * -fno-rtti). The script then checks that no double-precision helper, no heap and no exception
 * machinery is linked, and prints the sizes.
 */
#include "firmware_controller.h"

#include <stdint.h>

/* "Sensor", "setpoint" and "motor" memory: written and read by the outside world. */
volatile float g_sensors[13];
volatile float g_setpoint[17];
volatile uint16_t g_motor_ratio[4];
volatile uint32_t g_status;
volatile int g_self_test;

static void read_floats(float* dst, const volatile float* src, int n) {
  int i;
  for (i = 0; i < n; ++i) dst[i] = src[i];
}

/* The application: what main() is on a hosted system (called by Reset_Handler). */
__attribute__((noreturn)) void firmware_c_api_main(void);
void firmware_c_api_main(void) {
  fw_sensors sensors;
  fw_setpoint setpoint;
  fw_motors motors;
  uint32_t tick;
  int i;

  controller_init();
  g_self_test = controller_test();
  for (tick = 0u;; ++tick) {
    read_floats(sensors.quaternion, g_sensors + 0, 4);
    read_floats(sensors.body_rate, g_sensors + 4, 3);
    read_floats(sensors.position, g_sensors + 7, 3);
    read_floats(sensors.velocity, g_sensors + 10, 3);
    read_floats(setpoint.position, g_setpoint + 0, 3);
    read_floats(setpoint.velocity, g_setpoint + 3, 3);
    read_floats(setpoint.acceleration, g_setpoint + 6, 3);
    read_floats(setpoint.jerk, g_setpoint + 9, 3);
    read_floats(setpoint.snap, g_setpoint + 12, 3);
    setpoint.yaw = g_setpoint[15];
    setpoint.yaw_rate = g_setpoint[16];
    controller_step(tick, &sensors, &setpoint, &motors);
    for (i = 0; i < 4; ++i) g_motor_ratio[i] = motors.ratio[i];
    g_status = controller_telemetry()->status;
  }
}

/* ---------------------------------------------------------------------------------------- */
/* Minimal startup: vector table, reset handler (copy .data, zero .bss, enable the FPU, run
 * constructors, enter firmware_c_api_main). */

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])(void);
extern void (*__init_array_end[])(void);

__attribute__((noreturn)) void Reset_Handler(void);
__attribute__((noreturn)) void Default_Handler(void);
__attribute__((noreturn)) void __assert_func(const char* file, int line, const char* function,
                                             const char* expression);

/* A failed assert (Eigen's runtime checks stay enabled: no NDEBUG) traps instead of printing
 * through newlib's stdio. */
void __assert_func(const char* file, int line, const char* function, const char* expression) {
  (void)file;
  (void)line;
  (void)function;
  (void)expression;
  for (;;) {
  }
}

void Default_Handler(void) {
  for (;;) {
  }
}

void Reset_Handler(void) {
  const uint32_t* src = &_sidata;
  uint32_t* dst;
  volatile uint32_t* const cpacr = (volatile uint32_t*)0xE000ED88u;
  void (**f)(void);
  for (dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (dst = &_sbss; dst < &_ebss;) *dst++ = 0u;
  /* CPACR: full access to CP10 and CP11 (the FPU) before any floating-point instruction. */
  *cpacr = *cpacr | (0xFu << 20u);
  __asm volatile("dsb\n\tisb" ::: "memory");
  for (f = __init_array_start; f < __init_array_end; ++f) (*f)();
  firmware_c_api_main();
}

typedef void (*handler_t)(void);
typedef struct vector_table {
  uint32_t* initial_stack;
  handler_t handler[15];
} vector_table;

__attribute__((section(".isr_vector"), used)) const vector_table g_vector_table = {
    &_estack,
    {
        Reset_Handler,               /* reset */
        Default_Handler,             /* NMI */
        Default_Handler,             /* HardFault */
        Default_Handler,             /* MemManage */
        Default_Handler,             /* BusFault */
        Default_Handler,             /* UsageFault */
        0, 0, 0, 0, Default_Handler, /* SVCall */
        Default_Handler,             /* DebugMonitor */
        0, Default_Handler,          /* PendSV */
        Default_Handler,             /* SysTick */
    },
};
