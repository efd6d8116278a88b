// Parameters, configurations (a new field is one `.field(...)` line), faults, rotor layouts,
// trajectories and the paper's scenarios.
#include "common.hpp"
#include "controllers.hpp"

#include <string>

namespace quadctl_py {

namespace {

using namespace quadctl;

/// A validate() method: raises ConfigurationError naming `owner.field`.
template <class T>
void def_validate(py::class_<T>& cls, const char* owner) {
  cls.def(
      "validate",
      [owner](py::object self) { check_valid(validate(self.cast<const T&>()), owner, self); },
      (std::string(
           "Raises ConfigurationError (a ValueError) naming the first wrong field of this ") +
       owner + "; returns None when every field is valid.")
          .c_str());
}

/// Every sample of `tr` at the times `t` (a float: one TrajectorySample; an array: arrays).
struct TrajectorySamples {
  py::array_t<double> t, position, velocity, acceleration, jerk, snap, yaw, yaw_rate,
      yaw_acceleration;
};

template <class Trajectory>
py::object sample_py(const Trajectory& tr, py::handle t) {
  if (PyFloat_Check(t.ptr()) || (PyLong_Check(t.ptr()) && !PyBool_Check(t.ptr()))) {
    return py::cast(tr.sample(t.cast<double>()));
  }
  const std::string expected = "a float or a 1-D array of times [s]";
  const DoubleArray a = as_double_array(t, "t", expected);
  if (a.ndim() == 0) return py::cast(tr.sample(*a.data()));
  if (a.ndim() != 1)
    throw py::value_error("t: expected " + expected + ", got shape " + shape_string(a));
  const py::ssize_t n = a.shape(0);
  TrajectorySamples out;
  out.t = py::array_t<double>(n);
  const auto vec3 = [n]() { return py::array_t<double>({n, py::ssize_t{3}}); };
  out.position = vec3();
  out.velocity = vec3();
  out.acceleration = vec3();
  out.jerk = vec3();
  out.snap = vec3();
  out.yaw = py::array_t<double>(n);
  out.yaw_rate = py::array_t<double>(n);
  out.yaw_acceleration = py::array_t<double>(n);
  double* pt = out.t.mutable_data();
  double* p[5] = {out.position.mutable_data(), out.velocity.mutable_data(),
                  out.acceleration.mutable_data(), out.jerk.mutable_data(),
                  out.snap.mutable_data()};
  double* py = out.yaw.mutable_data();
  double* pyr = out.yaw_rate.mutable_data();
  double* pya = out.yaw_acceleration.mutable_data();
  const double* times = a.data();
  for (py::ssize_t i = 0; i < n; ++i) {
    const TrajectorySampled s = tr.sample(times[i]);
    const Vec<3>* v[5] = {&s.position, &s.velocity, &s.acceleration, &s.jerk, &s.snap};
    for (int c = 0; c < 5; ++c) {
      for (int j = 0; j < 3; ++j) p[c][3 * i + j] = (*v[c])(j);
    }
    pt[i] = times[i];
    py[i] = s.yaw;
    pyr[i] = s.yaw_rate;
    pya[i] = s.yaw_acceleration;
  }
  return py::cast(std::move(out));
}

template <class Trajectory>
void def_sample(py::class_<Trajectory>& cls) {
  cls.def("sample", &sample_py<Trajectory>, py::arg("t"),
          "The reference at time t [s]: a TrajectorySample for a float, a TrajectorySamples "
          "(arrays of shape (n,) and (n, 3)) for a 1-D array of n times.");
}

template <int N>
void bind_layout(py::module_& m, const char* name, const char* allocation_name,
                 const char* allocator_name) {
  using Layout = RotorLayout<double, N>;
  using Allocation = RotorAllocation<double, N>;
  using Allocator = RotorAllocator<double, N>;
  Struct<Allocation> allocation(m, allocation_name,
                                "Result of an allocation: rotor speeds within their limits "
                                "[rad/s], the inputs they give and the saturation flags.");
  allocation.field("speed", &Allocation::speed, "rotor speeds [rad/s]")
      .field("achieved", &Allocation::achieved, "E Ω² and Ωr of those speeds (a PlantInput)")
      .field("status", &Allocation::status, "saturation / error flags (StatusFlag)")
      .finish();

  py::class_<Allocator>(m, allocator_name,
                        "(u1..u4) → N rotor speeds within their limits (roll/pitch first, then "
                        "thrust, then yaw). Built by RotorLayout.allocator(hover_thrust).")
      .def(
          "allocate",
          [](const Allocator& a, py::handle u) { return a.allocate(to_vec<4>(u, "u")); },
          py::arg("u"), "(u1, u2, u3, u4) [N, N m] → the allocation.")
      .def(
          "input", [](const Allocator& a, py::handle s) { return a.input(to_vec<N>(s, "speed")); },
          py::arg("speed"), "Forward map: rotor speeds → PlantInput (E Ω², Ωr).")
      .def_property_readonly("effectiveness", &Allocator::effectiveness, "E (4 × N)")
      .def_property_readonly("pseudo_inverse", &Allocator::pseudo_inverse, "E⁺ (N × 4)")
      .def_property_readonly("hover_speed", &Allocator::hover_speed,
                             "the allocation of (hover_thrust, 0, 0, 0) [rad/s]");

  Struct<Layout> layout(m, name,
                        "Rotor geometry in the body frame FLU (x forward, y left, z up): "
                        "positions, spins, factors and speed limits of each rotor.");
  py::class_<Layout>& cls =
      layout.field("rotor", &Layout::rotor, "the rotors, a list of RotorGeometry (a copy)")
          .finish();
  cls.attr("ROTORS") = N;
  def_validate(cls, name);
  cls.def(
         "effectiveness", &Layout::effectiveness,
         "E (4 × N): (u1..u4) = E (Ω1², …, ΩN²); column i = (b_i, y_i b_i, −x_i b_i, −spin_i d_i).")
      .def("spin", &Layout::spin, "spin directions (+1 about body +z, −1 about −z)")
      .def("min_speed", &Layout::min_speed, "lowest rotor speeds [rad/s]")
      .def("max_speed", &Layout::max_speed, "highest rotor speeds [rad/s]")
      .def(
          "rotor_speeds_to_input",
          [](const Layout& l, py::handle s) {
            return rotor_speeds_to_input(l, to_vec<N>(s, "speed"));
          },
          py::arg("speed"), "Rotor speeds [rad/s] → PlantInput (E Ω², Ωr).")
      .def(
          "residual_rotor_speed",
          [](const Layout& l, py::handle s) {
            return residual_rotor_speed(l, to_vec<N>(s, "speed"));
          },
          py::arg("speed"), "Ωr = Σ spin_i Ω_i [rad/s].")
      .def(
          "allocator",
          [name](py::object self, double hover_thrust) {
            Allocator a(self.cast<const Layout&>(), hover_thrust);
            check_valid(a.validation(), name, self);
            return a;
          },
          py::arg("hover_thrust"),
          "A RotorAllocator for this layout; hover_thrust = m g [N]. ConfigurationError when the "
          "layout is unusable.");
}

template <int N>
void bind_motor_commands(py::module_& m, const char* name) {
  using MC = MotorCommands<double, N>;
  Struct<MC>(m, name, "Normalised motor commands of N rotors (normalised_motor_commands).")
      .field("command", &MC::command, "u_i ∈ [0, 1], one per rotor")
      .field("clamped", &MC::clamped,
             "some demand lay outside [0, 1] (or was not finite) and was clamped, or the voltage "
             "could not be used: the rotors do not give the thrust asked for")
      .finish();
}

/// The voltage argument of the commands: required with battery compensation.
double voltage_from(const ThrustCurved& c, py::handle voltage) {
  if (voltage.is_none()) {
    if (c.reference_voltage > 0.0)
      throw py::type_error(
          "voltage: required: the curve compensates the battery (reference_voltage " +
          py::repr(py::cast(c.reference_voltage)).cast<std::string>() + " V)");
    return 0.0;
  }
  return from_python<double>(voltage, "voltage");
}

/// f(the values of `values` as a vector of 4 or 6) — the rotor counts of the layouts; ValueError
/// naming `what` for another shape.
template <class F>
py::object per_rotor(py::handle values, const std::string& what, F&& f) {
  const std::string expected = "one value per rotor: 4 or 6 numbers";
  const DoubleArray a = as_double_array(values, what, expected);
  if (a.ndim() == 1 && a.shape(0) == 4) return py::cast(f(to_vec<4>(a, what)));
  if (a.ndim() == 1 && a.shape(0) == 6) return py::cast(f(to_vec<6>(a, what)));
  throw py::value_error(what + ": expected shape (4,) or (6,) (" + expected + "), got shape " +
                        shape_string(a));
}

/// normalised_motor_commands for per-rotor thrusts [N].
py::object motor_commands(const ThrustCurved& c, const char* owner, py::handle self,
                          py::handle thrust, py::handle voltage) {
  check_valid(validate(c), owner, self);
  const double v = voltage_from(c, voltage);
  return per_rotor(thrust, "thrust", [&](const auto& t) {
    constexpr int n = std::decay_t<decltype(t)>::RowsAtCompileTime;
    return normalised_motor_commands<double, n>(c, t, v);
  });
}

/// normalised_motor_commands_for_speeds for rotor speeds [rad/s] (T_i = b Ω_i²).
py::object motor_commands_for_speeds(const ThrustCurved& c, const char* owner, py::handle self,
                                     const QuadrotorParametersd& p, py::handle speed,
                                     py::handle voltage) {
  check_valid(validate(c), owner, self);
  const double v = voltage_from(c, voltage);
  return per_rotor(speed, "rotor_speed", [&](const auto& w) {
    constexpr int n = std::decay_t<decltype(w)>::RowsAtCompileTime;
    return normalised_motor_commands_for_speeds<double, n>(c, p, w, v);
  });
}

}  // namespace

void bind_types(py::module_& m) {
  // Vehicle parameters.
  using P = QuadrotorParametersd;
  Struct<P> params(m, "QuadrotorParameters",
                   "Physical parameters (paper Table I plus the values it omits); SI units.");
  py::class_<P>& pcls =
      params.field("mass", &P::mass, "[kg]")
          .field("gravity", &P::gravity, "[m/s²]")
          .field("inertia_xx", &P::inertia_xx, "[kg m²]")
          .field("inertia_yy", &P::inertia_yy, "[kg m²]")
          .field("inertia_zz", &P::inertia_zz, "[kg m²]")
          .field("rotor_inertia", &P::rotor_inertia, "rotor inertia about its axis [kg m²]")
          .field("arm_length", &P::arm_length, "centre to rotor axis [m]")
          .field("thrust_factor", &P::thrust_factor, "b, thrust = b Ω² [N s²]")
          .field("drag_factor", &P::drag_factor, "d, yaw torque = d Ω² [N m s²]")
          .field("min_rotor_speed", &P::min_rotor_speed, "idle speed [rad/s]")
          .field("max_rotor_speed", &P::max_rotor_speed, "[rad/s]")
          .finish();
  def_validate(pcls, "QuadrotorParameters");
  pcls.def("inertia", &P::inertia, "diag(I_xx, I_yy, I_zz) [kg m²]")
      .def("hover_rotor_speed", &P::hover_rotor_speed, "[rad/s]")
      .def("max_thrust", &P::max_thrust, "4 b Ω_max² [N]")
      .def("min_thrust", &P::min_thrust, "4 b Ω_min² [N]");

  // Controller configuration. A new field of a C++ struct is one .field(...) line here (and
  // one line in python/quadctl/__init__.pyi; tests/test_stubs.py checks both).
  using G = BacksteppingGains<double>;
  Struct<G>(m, "BacksteppingGains", "Backstepping gains k1..k12 of Section III [1/s].")
      .field("k1", &G::k1, "altitude, outer, eq. (8)")
      .field("k2", &G::k2, "altitude, inner, eq. (10)")
      .field("k3", &G::k3, "position, outer, eq. (20)")
      .field("k4", &G::k4, "position, inner, eq. (22)")
      .field("k7", &G::k7, "roll, outer, eq. (28)")
      .field("k8", &G::k8, "roll, inner, eq. (30)")
      .field("k9", &G::k9, "pitch, outer, eq. (33)")
      .field("k10", &G::k10, "pitch, inner, eq. (31)")
      .field("k11", &G::k11, "yaw, outer, eq. (34)")
      .field("k12", &G::k12, "yaw, inner, eq. (32)")
      .finish();

  using Pd = PdGains<double>;
  Struct<Pd>(m, "PdGains", "Gains of the SAA PD position law a_c = P̈_d − k_p e − k_d ė.")
      .field("kp", &Pd::kp, "[1/s²]")
      .field("kd", &Pd::kd, "[1/s]")
      .finish()
      .def_static(
          "equivalent_to",
          [](py::handle g) { return Pd::equivalent_to(from_python<G>(g, "gains")); },
          py::arg("gains"), "k_p = 1 + k3 k4, k_d = k3 + k4 of backstepping gains.");

  using L = ControllerLimits<double>;
  Struct<L>(m, "ControllerLimits", "The guards of docs/errata.md E7.")
      .field("max_reference_tilt", &L::max_reference_tilt, "largest reference tilt [rad]")
      .field("min_collective_acceleration", &L::min_collective_acceleration, "floor of ũ1 [m/s²]")
      .field("min_tilt_cosine", &L::min_tilt_cosine, "floor of cos φ cos θ in eq. (11)")
      .finish();

  using E = EstimationConfig<double>;
  Struct<E> est(m, "EstimationConfig",
                "Disturbance estimation of the cascades (all off by default).");
  est.field("force", &E::force, "ForceEstimation")
      .field("integral_gain", &E::integral_gain, "k_I of ForceEstimation.INTEGRAL [1/s³]")
      .field("force_observer_bandwidth", &E::force_observer_bandwidth,
             "L of ForceEstimation.OBSERVER [rad/s]")
      .field("thrust_scale", &E::thrust_scale, "read the vertical estimate as a thrust scale")
      .field("max_acceleration_estimate", &E::max_acceleration_estimate,
             "bound on each component of d̂ [m/s²]")
      .field("max_thrust_scale_error", &E::max_thrust_scale_error, "bound on |θ̂ − 1|")
      .field("torque", &E::torque, "TorqueEstimation")
      .field("torque_observer_bandwidth", &E::torque_observer_bandwidth,
             "L of TorqueEstimation.OBSERVER [rad/s]")
      .field("inertia_adaptation_rate", &E::inertia_adaptation_rate,
             "γ of TorqueEstimation.INERTIA_SCALE [1/s]")
      .field("inertia_excitation", &E::inertia_excitation,
             "φ_0 of TorqueEstimation.INERTIA_SCALE [rad/s²]")
      .field("max_inertia_scale_error", &E::max_inertia_scale_error,
             "bound on |I_real/I − 1| of TorqueEstimation.INERTIA_SCALE")
      .field("max_angular_acceleration_estimate", &E::max_angular_acceleration_estimate,
             "bound on each component of δ̂ and ĉ [rad/s²]");
  def_validate(est.finish(), "EstimationConfig");

  using C = ControllerConfigd;
  Struct<C> cfg(m, "ControllerConfig",
                "Everything a cascade controller needs besides the vehicle's parameters.");
  cfg.field("gains", &C::gains, "BacksteppingGains")
      .field("pd", &C::pd, "PdGains of the SAA baseline")
      .field("limits", &C::limits, "ControllerLimits")
      .field("derivatives", &C::derivatives, "ReferenceDerivatives")
      .field("torque_mapping", &C::torque_mapping, "TorqueMapping")
      .field("filter_natural_frequency", &C::filter_natural_frequency, "command filter ω_n [rad/s]")
      .field("control_period", &C::control_period, "[s]")
      .field("estimation", &C::estimation, "EstimationConfig");
  cfg.finish()
      .def(
          "validate",
          [](py::object self, py::object parameters) {
            const C& c = self.cast<const C&>();
            if (parameters.is_none()) {
              check_valid(validate(c), "ControllerConfig", self);
            } else {
              check_valid(validate_for(from_python<P>(parameters, "parameters"), c),
                          "ControllerConfig", self);
            }
          },
          py::arg("parameters") = py::none(),
          "Raises ConfigurationError naming the first wrong field (checked against the vehicle "
          "too when parameters are given).")
      .def_static("for_flight", &C::for_flight,
                  "The flight preset: rigid-body torque map and the disturbance estimates on.");

  using GG = GeometricGains<double>;
  Struct<GG>(m, "GeometricGains",
             "Gains of the geometric SE(3) law, normalised by the mass and the inertia.")
      .field("position_kp", &GG::position_kp, "k_x/m per axis [1/s²]")
      .field("position_kd", &GG::position_kd, "k_v/m per axis [1/s]")
      .field("attitude_kr", &GG::attitude_kr, "k_R J⁻¹ per axis [1/s²]")
      .field("attitude_kw", &GG::attitude_kw, "k_Ω J⁻¹ per axis [1/s]")
      .finish();

  using GC = GeometricConfigd;
  Struct<GC>(m, "GeometricConfig",
             "Everything the geometric controller needs besides the vehicle's parameters.")
      .field("gains", &GC::gains, "GeometricGains")
      .field("limits", &GC::limits, "ControllerLimits (min_tilt_cosine unused)")
      .field("control_period", &GC::control_period, "[s]")
      .finish()
      .def(
          "validate",
          [](py::object self, py::object parameters) {
            const GC& c = self.cast<const GC&>();
            if (parameters.is_none()) {
              check_valid(validate(c), "GeometricConfig", self);
            } else {
              check_valid(validate_for(from_python<P>(parameters, "parameters"), c),
                          "GeometricConfig", self);
            }
          },
          py::arg("parameters") = py::none(),
          "Raises ConfigurationError naming the first wrong field (checked against the vehicle "
          "too when parameters are given).");

  using SC = SimulationConfig<double>;
  Struct<SC> sim(m, "SimulationConfig", "Timing of a simulate() run.");
  py::class_<SC>& scls = sim.field("duration", &SC::duration, "[s]")
                             .field("control_period", &SC::control_period, "dt [s]")
                             .field("substeps", &SC::substeps, "RK4 steps per control period (≥ 1)")
                             .field("rotor_frame", &SC::rotor_frame,
                                    "QuadrotorFrame of the plant's rotors (PLUS or X); "
                                    "simulate() requires the controller's frame")
                             .finish();
  def_validate(scls, "SimulationConfig");
  scls.def("periods", &SC::periods, "round(duration / control_period), at least 1");

  // Faults.
  using PE = ParameterErrors<double>;
  Struct<PE> pe(m, "ParameterErrors",
                "Relative errors of the plant's parameters (each > −1): the plant gets "
                "value·(1 + error).");
  py::class_<PE>& pecls = pe.field("mass", &PE::mass, "(1 + F) m")
                              .field("inertia", &PE::inertia, "per axis: (1 + e_i) I_ii")
                              .field("thrust_factor", &PE::thrust_factor, "(1 + e) b")
                              .field("drag_factor", &PE::drag_factor, "(1 + e) d")
                              .field("arm_length", &PE::arm_length, "(1 + e) l")
                              .finish();
  def_validate(pecls, "ParameterErrors");
  const auto with_errors_py = [](py::handle p, py::handle e) {
    const PE errors = from_python<PE>(e, "errors");
    check_valid(validate(errors), "errors", py::cast(errors));
    return with_errors(from_python<P>(p, "parameters"), errors);
  };
  m.def("with_errors", with_errors_py, py::arg("parameters"), py::arg("errors"),
        "The parameters with the relative errors applied (build the plant from the result, the "
        "controller from the nominal ones).");
  pcls.def("with_errors", with_errors_py, py::arg("errors"),
           "These parameters with the relative errors applied.");

  using D = ExternalDisturbance<double>;
  Struct<D>(m, "ExternalDisturbance", "Constant wind, one \"1 − cos\" gust, constant body torque.")
      .field("wind_force", &D::wind_force, "world frame [N]")
      .field("gust_peak_force", &D::gust_peak_force, "world frame [N] (zero: no gust)")
      .field("gust_start", &D::gust_start, "t0 [s]")
      .field("gust_duration", &D::gust_duration, "T [s]")
      .field("body_torque", &D::body_torque, "body frame [N m]")
      .finish();

  using MD = MotorDynamics<double>;
  Struct<MD>(m, "MotorDynamics", "First-order motor dynamics (0: ideal).")
      .field("time_constant_up", &MD::time_constant_up, "τ_up [s]")
      .field("time_constant_down", &MD::time_constant_down, "τ_down [s]")
      .field("use_initial_speed", &MD::use_initial_speed, "start at initial_speed")
      .field("initial_speed", &MD::initial_speed, "rotor speeds at t = 0 [rad/s]")
      .finish();

  using SN = SensorNoise<double>;
  Struct<SN>(m, "SensorNoise",
             "Gaussian noise (σ) and bias per axis on the Euler state the controller sees.")
      .field("position_sigma", &SN::position_sigma, "[m]")
      .field("velocity_sigma", &SN::velocity_sigma, "[m/s]")
      .field("euler_sigma", &SN::euler_sigma, "[rad]")
      .field("euler_rate_sigma", &SN::euler_rate_sigma, "[rad/s]")
      .field("position_bias", &SN::position_bias, "[m]")
      .field("velocity_bias", &SN::velocity_bias, "[m/s]")
      .field("euler_bias", &SN::euler_bias, "[rad]")
      .field("euler_rate_bias", &SN::euler_rate_bias, "[rad/s]")
      .field("seed", &SN::seed, "seed of the generator (0 .. 2**64 - 1)")
      .finish();

  using F = FaultConfigd;
  Struct<F> faults(m, "FaultConfig", "Every fault simulate() can inject; defaults inject none.");
  py::class_<F>& fcls =
      faults.field("disturbance", &F::disturbance, "ExternalDisturbance")
          .field("linear_drag", &F::linear_drag, "c per world axis [N s/m]")
          .field("motors", &F::motors, "MotorDynamics")
          .field("sensor", &F::sensor, "SensorNoise")
          .field("latency_periods", &F::latency_periods,
                 "controller → rotors delay [control periods], 0..MAX_LATENCY_PERIODS")
          .finish();
  def_validate(fcls, "FaultConfig");
  m.attr("MAX_LATENCY_PERIODS") = kMaxLatencyPeriods;

  // Rotor layouts.
  using RG = RotorGeometry<double>;
  Struct<RG>(m, "RotorGeometry", "One rotor: position, spin, factors and limits (body FLU).")
      .field("x", &RG::x, "along body x (forward) [m]")
      .field("y", &RG::y, "along body y (left) [m]")
      .field("spin", &RG::spin, "+1 about body +z (CCW from above), −1 about −z")
      .field("thrust_factor", &RG::thrust_factor, "b_i [N s²]")
      .field("drag_factor", &RG::drag_factor, "d_i [N m s²]")
      .field("min_speed", &RG::min_speed, "[rad/s]")
      .field("max_speed", &RG::max_speed, "[rad/s]")
      .finish();
  bind_layout<4>(m, "QuadRotorLayout", "QuadRotorAllocation", "QuadRotorAllocator");
  bind_layout<6>(m, "HexRotorLayout", "HexRotorAllocation", "HexRotorAllocator");
  const auto params_arg = [](py::handle p) {
    return p.is_none() ? P{} : from_python<P>(p, "parameters");
  };
  m.def(
      "plus_layout", [params_arg](py::handle p) { return plus_layout(params_arg(p)); },
      py::arg("parameters") = py::none(), "The library's \"+\" layout (vehicle/rotor_map.hpp).");
  m.def(
      "x_layout", [params_arg](py::handle p) { return x_layout(params_arg(p)); },
      py::arg("parameters") = py::none(), "Quadrotor X in PX4's numbering.");
  m.def(
      "hexarotor_layout", [params_arg](py::handle p) { return hexarotor_layout(params_arg(p)); },
      py::arg("parameters") = py::none(), "Hexarotor X in PX4's numbering.");
  m.def(
      "quadrotor_layout",
      [params_arg](py::handle p, py::handle frame) {
        return quadrotor_layout(params_arg(p), frame_from(frame, "frame"));
      },
      py::arg("parameters") = py::none(), py::arg("frame") = "plus",
      "The preset layout of a QuadrotorFrame (or its name): plus_layout or x_layout.");

  // Normalised motor commands (vehicle/thrust_curve.hpp).
  using TC = ThrustCurved;
  Struct<TC> curve(m, "ThrustCurve",
                   "An ESC's thrust curve t = (1 − k) u + k u² (normalised thrust t of the command "
                   "u ∈ [0, 1]; PX4's THR_MDL_FAC) with battery compensation T_max(V) = T_max,ref "
                   "(V/V_ref)².");
  py::class_<TC>& tcls =
      curve
          .field("thrust_model_factor", &TC::thrust_model_factor,
                 "k ∈ [0, 1] (0: thrust linear in the command; 1: quadratic, speed linear)")
          .field("max_rotor_thrust", &TC::max_rotor_thrust,
                 "T_max,ref: one rotor's thrust at command 1 and the reference voltage [N]")
          .field("reference_voltage", &TC::reference_voltage,
                 "V_ref [V] (> 0), or 0: no battery compensation")
          .finish();
  def_validate(tcls, "ThrustCurve");
  tcls.def_static(
      "for_parameters",
      [](py::handle p) { return TC::for_parameters(from_python<P>(p, "parameters")); },
      py::arg("parameters"),
      "The curve whose command 1 is the largest rotor speed: max_rotor_thrust = b Ω_max², k = 1 "
      "(u = Ω/Ω_max), no battery compensation.");
  bind_motor_commands<4>(m, "QuadMotorCommands");
  bind_motor_commands<6>(m, "HexMotorCommands");
  const char* const commands_doc =
      "The normalised commands u_i ∈ [0, 1] that give the rotor thrusts `thrust` [N] (4 or 6 "
      "values: a QuadMotorCommands or HexMotorCommands) at battery voltage `voltage` [V] "
      "(required when the curve's reference_voltage is set, ignored otherwise). A demand outside "
      "[0, 1] of T_max(V), a non-finite one, or a voltage that is not positive and finite (the "
      "uncompensated commands are then given) sets `clamped`. The curve is validated "
      "(ConfigurationError naming the field).";
  const char* const speeds_doc =
      "As normalised_motor_commands for rotor speeds Ω_i [rad/s] (4 or 6), with T_i = b Ω_i² "
      "(b = parameters.thrust_factor).";
  m.def(
      "normalised_motor_commands",
      [](py::handle c, py::handle thrust, py::handle voltage) {
        const TC tc = from_python<TC>(c, "curve");
        return motor_commands(tc, "curve", py::cast(tc), thrust, voltage);
      },
      py::arg("curve"), py::arg("thrust"), py::arg("voltage") = py::none(), commands_doc);
  m.def(
      "normalised_motor_commands_for_speeds",
      [](py::handle c, py::handle p, py::handle speed, py::handle voltage) {
        const TC tc = from_python<TC>(c, "curve");
        return motor_commands_for_speeds(tc, "curve", py::cast(tc), from_python<P>(p, "parameters"),
                                         speed, voltage);
      },
      py::arg("curve"), py::arg("parameters"), py::arg("rotor_speed"),
      py::arg("voltage") = py::none(), speeds_doc);
  tcls.def(
          "normalised_motor_commands",
          [](py::object self, py::handle thrust, py::handle voltage) {
            return motor_commands(self.cast<const TC&>(), "ThrustCurve", self, thrust, voltage);
          },
          py::arg("thrust"), py::arg("voltage") = py::none(), commands_doc)
      .def(
          "normalised_motor_commands_for_speeds",
          [](py::object self, py::handle p, py::handle speed, py::handle voltage) {
            return motor_commands_for_speeds(self.cast<const TC&>(), "ThrustCurve", self,
                                             from_python<P>(p, "parameters"), speed, voltage);
          },
          py::arg("parameters"), py::arg("rotor_speed"), py::arg("voltage") = py::none(),
          speeds_doc);

  // Trajectories.
  py::class_<TrajectorySamples>(m, "TrajectorySamples",
                                "Samples at n times: t (n,), position, velocity, acceleration, "
                                "jerk, snap (n, 3), yaw, yaw_rate, yaw_acceleration (n,).")
      .def_readonly("t", &TrajectorySamples::t)
      .def_readonly("position", &TrajectorySamples::position)
      .def_readonly("velocity", &TrajectorySamples::velocity)
      .def_readonly("acceleration", &TrajectorySamples::acceleration)
      .def_readonly("jerk", &TrajectorySamples::jerk)
      .def_readonly("snap", &TrajectorySamples::snap)
      .def_readonly("yaw", &TrajectorySamples::yaw)
      .def_readonly("yaw_rate", &TrajectorySamples::yaw_rate)
      .def_readonly("yaw_acceleration", &TrajectorySamples::yaw_acceleration)
      .def("__len__", [](const TrajectorySamples& s) { return s.t.shape(0); })
      .def(
          "__getitem__",
          [](const TrajectorySamples& s, py::ssize_t i) {
            const py::ssize_t n = s.t.shape(0);
            if (i < 0) i += n;
            if (i < 0 || i >= n) throw py::index_error("sample index out of range");
            TrajectorySampled r;
            const auto row = [i](const py::array_t<double>& a) {
              return Vec<3>(a.at(i, 0), a.at(i, 1), a.at(i, 2));
            };
            r.position = row(s.position);
            r.velocity = row(s.velocity);
            r.acceleration = row(s.acceleration);
            r.jerk = row(s.jerk);
            r.snap = row(s.snap);
            r.yaw = s.yaw.at(i);
            r.yaw_rate = s.yaw_rate.at(i);
            r.yaw_acceleration = s.yaw_acceleration.at(i);
            return r;
          },
          py::arg("i"));

  using AC = AscendingCircled;
  Struct<AC> circle(m, "AscendingCircle",
                    "x = cx + r sin(ωt), y = cy + r cos(ωt), z = z0 + v_z t, ψ = ψ0 + ψ̇ t.");
  py::class_<AC>& ccls = circle.field("radius", &AC::radius, "r [m]")
                             .field("angular_rate", &AC::angular_rate, "ω [rad/s]")
                             .field("climb_rate", &AC::climb_rate, "v_z [m/s]")
                             .field("yaw_rate", &AC::yaw_rate, "ψ̇_d [rad/s]")
                             .field("initial_yaw", &AC::initial_yaw, "ψ_d(0) [rad]")
                             .field("center", &AC::center, "(cx, cy, z0) [m]")
                             .finish();
  def_sample(ccls);
  ccls.def_static("from_degrees", &AC::from_degrees, py::arg("degrees"), py::arg("duration") = 20.0,
                  py::arg("radius") = 1.0, py::arg("climb_rate") = 0.1, py::arg("yaw_rate") = 0.0,
                  "The circle that turns `degrees` in `duration` seconds (ω = degrees·π/180/T); "
                  "the defaults are the paper's (20 s, r = 1 m, v_z = 0.1 m/s).");

  using H = Hoverd;
  Struct<H> hover(m, "Hover", "A fixed setpoint: position and yaw, every derivative zero.");
  def_sample(hover.field("position", &H::position, "[m]").field("yaw", &H::yaw, "[rad]").finish());

  using LJ = Lissajousd;
  Struct<LJ> lissajous(m, "Lissajous",
                       "p_i = c_i + A_i sin(ω_i t + φ_i), ψ = ψ0 + A_ψ sin(ω_ψ t).");
  def_sample(lissajous.field("center", &LJ::center, "c [m]")
                 .field("amplitude", &LJ::amplitude, "A [m]")
                 .field("frequency", &LJ::frequency, "ω [rad/s]")
                 .field("phase", &LJ::phase, "φ [rad]")
                 .field("yaw_offset", &LJ::yaw_offset, "ψ0 [rad]")
                 .field("yaw_amplitude", &LJ::yaw_amplitude, "A_ψ [rad]")
                 .field("yaw_frequency", &LJ::yaw_frequency, "ω_ψ [rad/s]")
                 .finish());

  // The paper's scenarios.
  using PS = PaperScenario<double>;
  Struct<PS>(m, "PaperScenario", "One of the paper's scenarios: reference, start and timing.")
      .field("trajectory", &PS::trajectory, "AscendingCircle")
      .field("start", &PS::start, "EulerState: at rest, level, at (0, 1, 0), yaw 0")
      .field("duration", &PS::duration, "[s]")
      .field("control_period", &PS::control_period, "[s]")
      .finish();
  m.def("paper_circle", &paper_circle<double>, py::arg("degrees"),
        "The ascending circle of `degrees` over 20 s from the paper's start state.");
  m.def("circle720", &circle720<double>, "circle720: small reference angles (Figs. 2–5).");
  m.def("circle2160", &circle2160<double>, "circle2160: about 20° of tilt (Figs. 6–9).");
}

}  // namespace quadctl_py
