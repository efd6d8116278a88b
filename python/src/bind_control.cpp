// The control step's output, the four controllers, the two plants and the "+" rotor map.
#include "common.hpp"

#include <string>

namespace quadctl_py {

namespace {

using namespace quadctl;

/// One step of any controller from a Python state (EulerState, VehicleState, RigidBodyState, 12
/// or 13 numbers) and reference (TrajectorySample, 3, 4 or 18 numbers), into `out`.
template <class Controller>
py::object step_py(Controller& c, py::handle state, py::handle reference, py::object out) {
  py::object holder = out;
  if (out.is_none()) {
    holder = py::cast(ControlOutputd{});
  } else if (!py::isinstance<ControlOutputd>(out)) {
    throw py::type_error("out: expected a ControlOutput to write into, got " + type_name(out));
  }
  ControlOutputd& o = holder.cast<ControlOutputd&>();
  const TrajectorySampled ref = reference_from(reference, "reference");
  if (py::isinstance<VehicleStated>(state)) {
    // The controller's own vehicle-state step (conversion flags merged into the status).
    c.step(state.cast<const VehicleStated&>(), ref, o);
  } else if (py::isinstance<EulerStated>(state)) {
    c.step(state.cast<const EulerStated&>(), ref, o);
  } else if (py::isinstance<RigidBodyStated>(state)) {
    c.step(to_euler_state(state.cast<const RigidBodyStated&>()), ref, o);
  } else {
    const DoubleArray a = as_double_array(
        state, "state",
        "an EulerState, VehicleState or RigidBodyState, or an array of 12 or 13 values");
    if (a.ndim() == 1 && a.shape(0) == 13) {
      c.step(vehicle_state_from_flat(a.data()), ref, o);
    } else {
      c.step(any_state_to_euler(state, "state"), ref, o);
    }
  }
  return holder;
}

template <class Config>
const char* config_name();
template <>
const char* config_name<ControllerConfigd>() {
  return "ControllerConfig";
}
template <>
const char* config_name<GeometricConfigd>() {
  return "GeometricConfig";
}

template <class Controller>
py::class_<Controller> bind_controller(py::module_& m, const char* name, const char* doc) {
  using Config = typename Controller::Config;
  py::class_<Controller> cls(m, name, doc);
  cls.def(py::init([](py::object parameters, py::object config) {
            const QuadrotorParametersd p =
                parameters.is_none() ? QuadrotorParametersd{}
                                     : from_python<QuadrotorParametersd>(parameters, "parameters");
            const Config c = config.is_none() ? Config{} : from_python<Config>(config, "config");
            check_valid(validate(p), "parameters", py::cast(p));
            check_valid(validate_for(p, c), "config", py::cast(c));
            return Controller(p, c);
          }),
          py::arg("parameters") = py::none(), py::arg("config") = py::none(),
          (std::string("Validates both (ConfigurationError naming the field, e.g. "
                       "'config.gains.k1'); defaults: QuadrotorParameters(), ") +
           config_name<Config>() + "().")
              .c_str())
      .def("step", &step_py<Controller>, py::arg("state"), py::arg("reference"),
           py::arg("out") = py::none(),
           "One control step. state: EulerState, VehicleState, RigidBodyState, or an array of 12 "
           "(Euler form) or 13 (vehicle state) values; reference: TrajectorySample or 3, 4 or 18 "
           "values. Returns a ControlOutput (written into `out` when given); its .status is a "
           "StatusFlag. Never raises for non-finite inputs: the status says what happened.")
      .def("reset", &Controller::reset, "Forgets the controller's internal state (new flight).")
      .def_property_readonly("control_period", &Controller::control_period,
                             "the period step() must be called at [s]")
      .def_property_readonly(
          "parameters", [](const Controller& c) { return c.parameters(); },
          "the vehicle parameters (a copy)")
      .def_property_readonly(
          "config", [](const Controller& c) { return c.config(); }, "the configuration (a copy)")
      .def_property_readonly_static(
          "name", [](py::handle) { return Controller::name(); }, "the CLI's controller name")
      .def(
          "copy", [](const Controller& c) { return Controller(c); },
          "An independent copy, internal state included.")
      .def("__copy__", [](const Controller& c) { return Controller(c); })
      .def(
          "__deepcopy__", [](const Controller& c, py::handle) { return Controller(c); },
          py::arg("memo"))
      .def("__repr__", [name](const Controller& c) {
        return std::string(name) + "(control_period=" +
               py::repr(py::cast(c.control_period())).template cast<std::string>() + ")";
      });
  return cls;
}

template <class Controller>
void bind_cascade(py::module_& m, const char* name, const char* doc) {
  bind_controller<Controller>(m, name, doc)
      .def_property_readonly_static(
          "attitude_law_name", [](py::handle) { return Controller::attitude_law_name(); },
          "the attitude law's name")
      .def_property_readonly(
          "force_estimate",
          [](const Controller& c) { return Vec<3>(c.force_estimator().acceleration()); },
          "d̂, the translational disturbance estimate [m/s²] (zero when off)")
      .def_property_readonly(
          "thrust_scale_estimate",
          [](const Controller& c) { return c.force_estimator().thrust_scale(); },
          "θ̂, the thrust scale estimate (1 when off)")
      .def_property_readonly(
          "torque_estimate",
          [](const Controller& c) { return Vec<3>(c.angular_observer().estimate()); },
          "δ̂, the angular-acceleration disturbance estimate [rad/s²] (zero when off)");
}

/// A plant state from Python: the model's own state type or 12 numbers.
template <class Plant>
typename Plant::State plant_state_from(py::handle obj, const std::string& what);
template <>
EulerStated plant_state_from<PaperModeld>(py::handle obj, const std::string& what) {
  return euler_state_from(obj, what);
}
template <>
RigidBodyStated plant_state_from<RigidBodyModeld>(py::handle obj, const std::string& what) {
  if (py::isinstance<RigidBodyStated>(obj)) return obj.cast<RigidBodyStated>();
  const DoubleArray a = as_double_array(obj, what, "a RigidBodyState or an array of 12 values");
  if (a.ndim() != 1 || a.shape(0) != 12)
    throw py::value_error(what +
                          ": expected a RigidBodyState or shape (12,): position, euler, "
                          "body_velocity, body_rate, got shape " +
                          shape_string(a));
  return rigid_body_state_from_flat(a.data());
}

PlantInput<double> plant_input_from(py::handle obj, const std::string& what) {
  if (py::isinstance<PlantInput<double>>(obj)) return obj.cast<PlantInput<double>>();
  const DoubleArray a = as_double_array(obj, what, "a PlantInput or 4 or 5 values");
  if (a.ndim() != 1 || (a.shape(0) != 4 && a.shape(0) != 5))
    throw py::value_error(what +
                          ": expected a PlantInput, shape (4,) (u1..u4) or (5,) (u1..u4, "
                          "omega_r), got shape " +
                          shape_string(a));
  PlantInput<double> in;
  const double* p = a.data();
  in.u = Vec<4>(p[0], p[1], p[2], p[3]);
  if (a.shape(0) == 5) in.omega_r = p[4];
  return in;
}

template <class Plant>
void bind_plant(py::module_& m, const char* name, const char* state_name, const char* doc) {
  using State = typename Plant::State;
  py::class_<Plant>(m, name, doc)
      .def(py::init([](py::object parameters) {
             const QuadrotorParametersd p =
                 parameters.is_none() ? QuadrotorParametersd{}
                                      : from_python<QuadrotorParametersd>(parameters, "parameters");
             check_valid(validate(p), "parameters", py::cast(p));
             return Plant(p);
           }),
           py::arg("parameters") = py::none(),
           "The plant for these parameters (validated; ConfigurationError naming the field).")
      .def_property_readonly(
          "parameters", [](const Plant& p) { return p.parameters(); }, "a copy")
      .def(
          "derivative",
          [state_name](const Plant& p, py::handle state, py::handle input) -> py::object {
            const bool as_array = !py::isinstance<State>(state);
            const State x = plant_state_from<Plant>(state, "state");
            const State dx = p.derivative(x, plant_input_from(input, "input"));
            if (!as_array) return py::cast(dx);
            return py::cast(dx).attr("to_array")();
          },
          py::arg("state"), py::arg("input"),
          (std::string("Time derivative of the state for held inputs. state: ") + state_name +
           " or its 12 values (the result has the same form); input: PlantInput or 4 (u1..u4) or "
           "5 (u1..u4, omega_r) values.")
              .c_str())
      .def_static(
          "to_euler_state", [](const State& x) { return Plant::to_euler_state(x); }, py::arg("x"),
          "The controllers' state form of a plant state.")
      .def_static(
          "from_euler_state",
          [](py::handle x) { return Plant::from_euler_state(euler_state_from(x, "x")); },
          py::arg("x"), "The plant state of an Euler state.")
      .def_static(
          "in_domain", [](const State& x) { return Plant::in_domain(x); }, py::arg("x"),
          "Finite, and |φ|, |θ| < π/2.");
}

}  // namespace

void bind_control(py::module_& m) {
  using TE = TrackingErrors<double>;
  Struct<TE> errors(m, "TrackingErrors",
                    "The tracking errors of one step, per loop (outer: the tracked quantity's "
                    "error; inner: its rate against the rate the outer loop asks for).");
  errors.field("altitude", &TE::altitude, "e1 = z − z_d [m]")
      .field("altitude_rate", &TE::altitude_rate, "e2 [m/s]")
      .field("position", &TE::position, "e3 = (x, y) − (x_d, y_d) [m]")
      .field("velocity", &TE::velocity, "e4 [m/s]")
      .field("attitude", &TE::attitude, "(e7, e9, e11) [rad] (geometric: e_R)")
      .field("attitude_rate", &TE::attitude_rate, "(e8, e10, e12) [rad/s] (geometric: e_Ω)")
      .finish()
      .def("packed", &TE::packed,
           "(e1, e2, e3x, e3y, e4x, e4y, e7, e8, e9, e10, e11, e12), the CSV's order");

  using CO = ControlOutputd;
  Struct<CO> out(m, "ControlOutput", "Everything one control step produces.");
  out.field("achieved_input", &CO::achieved_input,
            "(u1..u4) the commanded rotor speeds really give [N, N m]: the achieved wrench")
      .field("requested_input", &CO::requested_input, "(u1..u4) the laws asked for [N, N m]")
      .field("rotor_speed", &CO::rotor_speed, "rotor speeds to command [rad/s] (\"+\" layout)")
      .field("omega_r", &CO::omega_r, "Ωr of those speeds [rad/s]")
      .field("reference_euler", &CO::reference_euler, "(φ_d, θ_d, ψ_d) [rad]")
      .field("reference_euler_rate", &CO::reference_euler_rate, "[rad/s]")
      .field("reference_euler_accel", &CO::reference_euler_accel, "[rad/s²]")
      .field("errors", &CO::errors, "TrackingErrors")
      .field("commanded_accel", &CO::commanded_accel, "(a_x, a_y, a_z) [m/s²]")
      .field("collective_accel", &CO::collective_accel, "ũ1 = g + a_z [m/s²]")
      .field("status", &CO::status, "StatusFlag: every guard that acted and every error")
      .finish()
      .def("is_finite", &CO::is_finite);

  bind_cascade<StateTransformationControllerd>(
      m, "StateTransformationController",
      "The paper's controller: backstepping with the exact state transformation, Euler "
      "backstepping attitude (config: ControllerConfig).");
  bind_cascade<SmallAnglePdControllerd>(
      m, "SmallAnglePdController",
      "The paper's baseline: PD position control with the small-angle assumption, Euler "
      "backstepping attitude (config: ControllerConfig).");
  bind_cascade<StateTransformationSo3Controllerd>(
      m, "StateTransformationSo3Controller",
      "The state transformation's position law with the geometric SO(3) attitude law (config: "
      "ControllerConfig).");
  bind_controller<GeometricControllerd>(
      m, "GeometricController",
      "Geometric SE(3) tracking controller (Lee, Leok & McClamroch 2010) (config: "
      "GeometricConfig).");

  bind_plant<PaperModeld>(m, "PaperModel", "EulerState",
                          "The paper's model, eq. (3), with the physical rotor gyroscopic term. "
                          "State: EulerState.");
  bind_plant<RigidBodyModeld>(m, "RigidBodyModel", "RigidBodyState",
                              "The Newton-Euler rigid body, eqs. (1)–(2). State: RigidBodyState.");

  using RC = RotorCommand<double>;
  Struct<RC>(m, "RotorCommand", "Result of the inverse rotor map.")
      .field("speed", &RC::speed, "rotor speeds within the limits [rad/s]")
      .field("achieved", &RC::achieved, "the PlantInput those speeds give")
      .field("status", &RC::status, "saturation / non-finite flags (StatusFlag)")
      .finish();
  m.def(
      "rotor_speeds_to_input",
      [](py::handle p, py::handle s) {
        return rotor_speeds_to_input(from_python<QuadrotorParametersd>(p, "parameters"),
                                     to_vec<4>(s, "speed"));
      },
      py::arg("parameters"), py::arg("speed"),
      "The \"+\" layout's rotor speeds [rad/s] → PlantInput (the paper's input equations).");
  m.def(
      "input_to_rotor_speeds",
      [](py::handle p, py::handle u) {
        return input_to_rotor_speeds(from_python<QuadrotorParametersd>(p, "parameters"),
                                     to_vec<4>(u, "u"));
      },
      py::arg("parameters"), py::arg("u"),
      "(u1..u4) → \"+\" layout rotor speeds within the limits (attitude first), as a "
      "RotorCommand.");
}

}  // namespace quadctl_py
