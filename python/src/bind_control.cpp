// The control step's output, the four controllers (each for the "+" and the X frame), the
// firmware setpoints of a step, the two plants and the "+" rotor map.
#include "common.hpp"
#include "controllers.hpp"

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

/// The rate setpoint gain K [1/s] per body axis: a number (every axis) or 3 numbers.
Vec<3> gain_from(py::handle obj, const std::string& what) {
  if (PyFloat_Check(obj.ptr()) || (PyLong_Check(obj.ptr()) && !PyBool_Check(obj.ptr())))
    return Vec<3>::Constant(from_python<double>(obj, what));
  return to_vec<3>(obj, what);
}

/// One controller kind (both frames) as one Python class.
template <class W>
py::class_<W> bind_controller(py::module_& m, const char* name, const char* doc) {
  using Config = typename W::Config;
  using Plus = typename W::PlusType;
  using X = typename W::XType;
  py::class_<W> cls(m, name, doc);
  cls.def(py::init([](py::object parameters, py::object config, py::object frame) {
            const QuadrotorParametersd p =
                parameters.is_none() ? QuadrotorParametersd{}
                                     : from_python<QuadrotorParametersd>(parameters, "parameters");
            const Config c = config.is_none() ? Config{} : from_python<Config>(config, "config");
            const QuadrotorFrame f = frame_from(frame, "frame");
            check_valid(validate(p), "parameters", py::cast(p));
            check_valid(validate_for(p, c), "config", py::cast(c));
            if (f == QuadrotorFrame::kX) {
              X x(p, c, x_layout(p));
              check_valid(x.validation(), "frame");  // the X mixer of these parameters
              return W(std::move(x));
            }
            return W(Plus(p, c));
          }),
          py::arg("parameters") = py::none(), py::arg("config") = py::none(), py::kw_only(),
          py::arg("frame") = "plus",
          (std::string("Validates both (ConfigurationError naming the field, e.g. "
                       "'config.gains.k1'); defaults: QuadrotorParameters(), ") +
           config_name<Config>() +
           "(). frame: the rotor frame, \"plus\" (the paper's \"+\", the closed-form rotor "
           "map) or \"x\" (PX4's quadrotor X: rotor_speed in x_layout(parameters)'s numbering, "
           "mixed by its allocator); a QuadrotorFrame or its name.")
              .c_str())
      .def(
          "step",
          [](W& w, py::handle state, py::handle reference, py::object out) {
            return w.visit([&](auto& c) { return step_py(c, state, reference, out); });
          },
          py::arg("state"), py::arg("reference"), py::arg("out") = py::none(),
          "One control step. state: EulerState, VehicleState, RigidBodyState, or an array of 12 "
          "(Euler form) or 13 (vehicle state) values; reference: TrajectorySample or 3, 4 or 18 "
          "values. Returns a ControlOutput (written into `out` when given); its .status is a "
          "StatusFlag. Never raises for non-finite inputs: the status says what happened.")
      .def(
          "set_measured_rotor_speed",
          [](W& w, py::handle speed) {
            const Vec<4> s = to_vec<4>(speed, "speed");
            return status_flags(w.visit([&](auto& c) { return c.set_measured_rotor_speed(s); }));
          },
          py::arg("speed"),
          "Rotor speeds measured by the ESCs [rad/s], in the frame's numbering: the next step's "
          "Ωr (the gyroscopic terms) comes from them instead of from the last command (the step "
          "after uses its predecessor's command again). Returns a StatusFlag: 0 when taken; "
          "NON_FINITE_STATE (a NaN or Inf) or INVALID_CONFIGURATION (a negative speed) when "
          "ignored, the last command staying in use.")
      .def(
          "reset", [](W& w) { w.visit([](auto& c) { c.reset(); }); },
          "Forgets the controller's internal state (new flight).")
      .def_property_readonly(
          "control_period",
          [](const W& w) { return w.visit([](const auto& c) { return c.control_period(); }); },
          "the period step() must be called at [s]")
      .def_property_readonly(
          "parameters",
          [](const W& w) {
            return w.visit([](const auto& c) { return QuadrotorParametersd(c.parameters()); });
          },
          "the vehicle parameters (a copy)")
      .def_property_readonly(
          "config",
          [](const W& w) { return w.visit([](const auto& c) { return Config(c.config()); }); },
          "the configuration (a copy)")
      .def_property_readonly(
          "frame", [](const W& w) { return w.frame(); },
          "the rotor frame (QuadrotorFrame): PLUS or X; rotor_speed is in its layout's numbering")
      .def_property_readonly_static(
          "name", [](py::handle) { return Plus::name(); }, "the CLI's controller name")
      .def(
          "copy", [](const W& w) { return W(w); }, "An independent copy, internal state included.")
      .def("__copy__", [](const W& w) { return W(w); })
      .def(
          "__deepcopy__", [](const W& w, py::handle) { return W(w); }, py::arg("memo"))
      .def("__repr__", [name](const W& w) {
        const double period = w.visit([](const auto& c) { return c.control_period(); });
        return std::string(name) +
               "(control_period=" + py::repr(py::cast(period)).template cast<std::string>() +
               ", frame='" + frame_name(w.frame()) + "')";
      });
  return cls;
}

template <class W>
void bind_cascade(py::module_& m, const char* name, const char* doc) {
  using Plus = typename W::PlusType;
  bind_controller<W>(m, name, doc)
      .def_property_readonly_static(
          "attitude_law_name", [](py::handle) { return Plus::attitude_law_name(); },
          "the attitude law's name")
      .def_property_readonly(
          "force_estimate",
          [](const W& w) {
            return w.visit(
                [](const auto& c) { return Vec<3>(c.force_estimator().acceleration()); });
          },
          "d̂, the translational disturbance estimate [m/s²] (zero when off)")
      .def_property_readonly(
          "thrust_scale_estimate",
          [](const W& w) {
            return w.visit(
                [](const auto& c) { return double(c.force_estimator().thrust_scale()); });
          },
          "θ̂, the thrust scale estimate (1 when off)")
      .def_property_readonly(
          "torque_estimate",
          [](const W& w) {
            return w.visit([](const auto& c) { return Vec<3>(c.angular_observer().estimate()); });
          },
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
      .field("rotor_speed", &CO::rotor_speed,
             "rotor speeds to command [rad/s], in the controller's frame (plus_layout or "
             "x_layout numbering)")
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

  // The setpoints firmware takes besides rotor speeds (control/output/setpoints.hpp).
  using RS = RateSetpoint<double>;
  Struct<RS>(m, "RateSetpoint",
             "A rate loop's setpoint: collective thrust and body rates (PX4 offboard, Crazyflie "
             "rate mode). ENU/FLU.")
      .field("thrust", &RS::thrust, "collective thrust u1 [N], along body +z")
      .field("body_rate", &RS::body_rate, "ω_sp = (p, q, r) [rad/s], body FLU")
      .finish();
  using AS = AttitudeSetpoint<double>;
  Struct<AS>(m, "AttitudeSetpoint",
             "An attitude loop's setpoint: the reference attitude, thrust and the reference "
             "attitude's own body rate (a feed-forward). ENU/FLU.")
      .field("attitude", &AS::attitude, "R_d body → world as (w, x, y, z)")
      .field("thrust", &AS::thrust, "u1 [N]")
      .field("body_rate", &AS::body_rate, "Ω_d = W(Θ_d) Θ̇_d [rad/s], body FLU")
      .finish();
  m.def(
      "rate_setpoint_from_euler_backstepping",
      [](py::handle gains, py::handle state, py::handle out) {
        const BacksteppingGains<double> g = from_python<BacksteppingGains<double>>(gains, "gains");
        const EulerStated x = any_state_to_euler(state, "state");
        return rate_setpoint_from_euler_backstepping(g, x, from_python<CO>(out, "out"));
      },
      py::arg("gains"), py::arg("state"), py::arg("out"),
      "The rate setpoint of a cascade step with the Euler backstepping attitude law "
      "(StateTransformationController, SmallAnglePdController): ω_sp = W(Θ)(Θ̇_d − diag(k7, k9, "
      "k11) e), e = out.errors.attitude, Θ̇_d = out.reference_euler_rate (eqs. (28), (33), (34)); "
      "thrust = out.requested_input[0]. gains: the controller's BacksteppingGains (or a dict); "
      "state: the state the step was given (any state form of step()); out: its ControlOutput.");
  m.def(
      "rate_setpoint_from_reference_attitude",
      [](py::handle gain, py::handle state, py::handle out) {
        const Vec<3> k = gain_from(gain, "attitude_gain");
        const EulerStated x = any_state_to_euler(state, "state");
        return rate_setpoint_from_reference_attitude(k, x, from_python<CO>(out, "out"));
      },
      py::arg("attitude_gain"), py::arg("state"), py::arg("out"),
      "The rate setpoint of any step from its reference attitude: ω_sp = Rᵀ R_d Ω_d − K e_R, R of "
      "the state, R_d of out.reference_euler, Ω_d = W(Θ_d) out.reference_euler_rate, e_R = ½ "
      "vee(R_dᵀ R − Rᵀ R_d) (Lee et al. 2010); thrust = out.requested_input[0]. attitude_gain: K "
      "[1/s], a number (every axis) or 3 (per body axis).");
  m.def(
      "attitude_setpoint",
      [](py::handle out) { return attitude_setpoint(from_python<CO>(out, "out")); }, py::arg("out"),
      "The attitude setpoint of a step: R_d of out.reference_euler as a quaternion, thrust = "
      "out.requested_input[0], body_rate = W(Θ_d) out.reference_euler_rate.");

  bind_cascade<StateTransformationPy>(
      m, "StateTransformationController",
      "The paper's controller: backstepping with the exact state transformation, Euler "
      "backstepping attitude (config: ControllerConfig).");
  bind_cascade<SmallAnglePdPy>(
      m, "SmallAnglePdController",
      "The paper's baseline: PD position control with the small-angle assumption, Euler "
      "backstepping attitude (config: ControllerConfig).");
  bind_cascade<StateTransformationSo3Py>(
      m, "StateTransformationSo3Controller",
      "The state transformation's position law with the geometric SO(3) attitude law (config: "
      "ControllerConfig).");
  bind_controller<GeometricPy>(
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
