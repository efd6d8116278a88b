/// @file
/// Bare-metal Cortex-M4F image: a float StateTransformationController and the rotor map,
/// stepped forever on volatile inputs (so that nothing is optimised away), with a minimal
/// vector table and reset handler (no C library start files).
///
/// Built by cortex_m4_build.sh with arm-none-eabi-g++ -mcpu=cortex-m4 -mthumb
/// -mfpu=fpv4-sp-d16 -mfloat-abi=hard -Os -fno-exceptions -fno-rtti -Wdouble-promotion
/// -Werror. The script then checks that no double-precision helper (__aeabi_d*) is linked
/// and prints the size of the controller's code.
#include <quadctl/control/cascade_controller.hpp>
#include <quadctl/vehicle/rotor_map.hpp>

#include <cstdint>
#include <new>

namespace {

// "Sensor" and "actuator" memory: written and read by the outside world (a debugger).
volatile float g_state[12];
volatile float g_reference[18];
volatile float g_params[11];
volatile std::uint32_t g_options;
volatile float g_rotor_speed[4];
volatile float g_input[4];
volatile float g_rotor_request[4];
volatile std::uint32_t g_status;

using Controller = quadctl::StateTransformationController<float>;

}  // namespace

// The controller's own code: named, non-inlined entry points, so that nm can size them.
extern "C" __attribute__((noinline)) std::uint32_t quadctl_fw_step(
    Controller& controller, const quadctl::EulerState<float>& x,
    const quadctl::TrajectorySample<float>& ref, quadctl::ControlOutput<float>& out) {
  return controller.step(x, ref, out).bits();
}

extern "C" __attribute__((noinline)) void quadctl_fw_rotor_forward(
    const quadctl::QuadrotorParameters<float>& p, const quadctl::Vector4<float>& speed,
    quadctl::PlantInput<float>& in) {
  in = quadctl::rotor_speeds_to_input(p, speed);
}

extern "C" __attribute__((noinline)) void quadctl_fw_rotor_inverse(
    const quadctl::QuadrotorParameters<float>& p, const quadctl::Vector4<float>& u,
    quadctl::RotorCommand<float>& cmd) {
  cmd = quadctl::input_to_rotor_speeds(p, u);
}

extern "C" __attribute__((noinline)) void quadctl_fw_construct(
    Controller* storage, const quadctl::QuadrotorParameters<float>& p,
    const quadctl::ControllerConfig<float>& c) {
  new (storage) Controller(p, c);
}

namespace {

quadctl::QuadrotorParameters<float> read_parameters() {
  quadctl::QuadrotorParameters<float> p;
  float* fields[] = {&p.mass,        &p.gravity,         &p.inertia_xx,     &p.inertia_yy,
                     &p.inertia_zz,  &p.rotor_inertia,   &p.arm_length,     &p.thrust_factor,
                     &p.drag_factor, &p.min_rotor_speed, &p.max_rotor_speed};
  for (int i = 0; i < 11; ++i) *fields[i] = g_params[i];
  return p;
}

void read_vector(quadctl::Vector3<float>& v, const volatile float* src) {
  for (int i = 0; i < 3; ++i) v(i) = src[i];
}

}  // namespace

/// The application: what main() is on a hosted system (called by Reset_Handler; C++ does not
/// allow calling main itself).
extern "C" [[noreturn]] void firmware_main() {
  const quadctl::QuadrotorParameters<float> params = read_parameters();
  quadctl::ControllerConfig<float> config;
  // Options from memory: every derivative and torque-mapping path stays in the image.
  config.derivatives = static_cast<quadctl::ReferenceDerivatives>(g_options & 3u);
  config.torque_mapping = static_cast<quadctl::TorqueMapping>((g_options >> 2u) & 1u);
  alignas(Controller) unsigned char storage[sizeof(Controller)];
  Controller* controller = reinterpret_cast<Controller*>(storage);
  quadctl_fw_construct(controller, params, config);

  quadctl::EulerState<float> x;
  quadctl::TrajectorySample<float> ref;
  quadctl::ControlOutput<float> out;
  quadctl::PlantInput<float> in;
  quadctl::RotorCommand<float> cmd;
  for (;;) {
    read_vector(x.position, g_state + 0);
    read_vector(x.velocity, g_state + 3);
    read_vector(x.euler, g_state + 6);
    read_vector(x.euler_rate, g_state + 9);
    read_vector(ref.position, g_reference + 0);
    read_vector(ref.velocity, g_reference + 3);
    read_vector(ref.acceleration, g_reference + 6);
    read_vector(ref.jerk, g_reference + 9);
    read_vector(ref.snap, g_reference + 12);
    ref.yaw = g_reference[15];
    ref.yaw_rate = g_reference[16];
    ref.yaw_acceleration = g_reference[17];

    g_status = quadctl_fw_step(*controller, x, ref, out);
    for (int i = 0; i < 4; ++i) g_rotor_speed[i] = out.rotor_speed(i);

    // The rotor map both ways, on its own.
    quadctl_fw_rotor_forward(params, out.rotor_speed, in);
    for (int i = 0; i < 4; ++i) g_input[i] = in.u(i);
    quadctl::Vector4<float> request;
    for (int i = 0; i < 4; ++i) request(i) = g_rotor_request[i];
    quadctl_fw_rotor_inverse(params, request, cmd);
    g_status = g_status ^ cmd.status.bits();
    for (int i = 0; i < 4; ++i) g_rotor_speed[i] = cmd.speed(i);
  }
}

// ---------------------------------------------------------------------------------------
// Minimal startup: vector table, reset handler (copy .data, zero .bss, enable the FPU,
// run constructors, enter firmware_main).

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();

[[noreturn]] void Reset_Handler();

// A failed assert (Eigen's runtime checks stay enabled: no NDEBUG) traps instead of printing
// through newlib's stdio, which would add ~10 KiB of fiprintf to the image.
[[noreturn]] void __assert_func(const char* /*file*/, int /*line*/, const char* /*function*/,
                                const char* /*expression*/) {
  for (;;) {
  }
}
[[noreturn]] void Default_Handler() {
  for (;;) {
  }
}

void Reset_Handler() {
  const std::uint32_t* src = &_sidata;
  for (std::uint32_t* dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0u;
  // CPACR: full access to CP10 and CP11 (the FPU) before any floating-point instruction.
  volatile std::uint32_t* const cpacr = reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);
  *cpacr = *cpacr | (0xFu << 20u);
  __asm volatile("dsb\n\tisb" ::: "memory");
  for (void (**f)() = __init_array_start; f < __init_array_end; ++f) (*f)();
  firmware_main();
}

using Handler = void (*)();
__attribute__((section(".isr_vector"), used)) const Handler g_vector_table[16] = {
    reinterpret_cast<Handler>(&_estack),  // initial stack pointer
    Reset_Handler,                        // reset
    Default_Handler,                      // NMI
    Default_Handler,                      // HardFault
    Default_Handler,                      // MemManage
    Default_Handler,                      // BusFault
    Default_Handler,                      // UsageFault
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    Default_Handler,  // SVCall
    Default_Handler,  // DebugMonitor
    nullptr,
    Default_Handler,  // PendSV
    Default_Handler,  // SysTick
};
}
