// The module-wide objects (ConfigurationError, StatusFlag), the enumerations, the argument
// helpers, the states (Euler form, vehicle state, rigid body, NED/FRD), the trajectory sample,
// the plant input and the state conversions.
#include "common.hpp"

#include <string>

namespace quadctl_py {

namespace {

py::object* g_configuration_error = nullptr;
py::object* g_status_flag = nullptr;

std::string upper(const char* s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

/// Copies `n` values from `src` into `dst` (raw numpy buffer).
void put(double*& dst, const double* src, int n) {
  for (int i = 0; i < n; ++i) *dst++ = src[i];
}

py::array_t<double> euler_state_array(const quadctl::EulerStated& x) {
  py::array_t<double> a(12);
  double* p = a.mutable_data();
  put(p, x.position.data(), 3);
  put(p, x.velocity.data(), 3);
  put(p, x.euler.data(), 3);
  put(p, x.euler_rate.data(), 3);
  return a;
}

py::array_t<double> vehicle_state_array(const quadctl::VehicleStated& x) {
  py::array_t<double> a(13);
  double* p = a.mutable_data();
  put(p, x.position.data(), 3);
  put(p, x.velocity.data(), 3);
  const double q[4] = {x.attitude.w(), x.attitude.x(), x.attitude.y(), x.attitude.z()};
  put(p, q, 4);
  put(p, x.body_rate.data(), 3);
  return a;
}

py::array_t<double> rigid_body_state_array(const quadctl::RigidBodyStated& x) {
  py::array_t<double> a(12);
  double* p = a.mutable_data();
  put(p, x.position.data(), 3);
  put(p, x.euler.data(), 3);
  put(p, x.body_velocity.data(), 3);
  put(p, x.body_rate.data(), 3);
  return a;
}

py::array_t<double> reference_array(const quadctl::TrajectorySampled& r) {
  py::array_t<double> a(18);
  double* p = a.mutable_data();
  put(p, r.position.data(), 3);
  put(p, r.velocity.data(), 3);
  put(p, r.acceleration.data(), 3);
  put(p, r.jerk.data(), 3);
  put(p, r.snap.data(), 3);
  *p++ = r.yaw;
  *p++ = r.yaw_rate;
  *p++ = r.yaw_acceleration;
  return a;
}

/// A 1-D array of one of the sizes in `sizes`; ValueError naming `what` otherwise.
DoubleArray flat_array(py::handle obj, const std::string& what, const std::string& expected,
                       std::initializer_list<py::ssize_t> sizes) {
  DoubleArray a = as_double_array(obj, what, expected);
  bool ok = a.ndim() == 1;
  if (ok) {
    ok = false;
    for (const py::ssize_t s : sizes) ok = ok || a.shape(0) == s;
  }
  if (!ok)
    throw py::value_error(what + ": expected " + expected + ", got shape " + shape_string(a));
  return a;
}

Vec<3> vec3_at(const double* p) { return Vec<3>(p[0], p[1], p[2]); }

quadctl::EulerStated euler_from_flat(const double* p) {
  quadctl::EulerStated x;
  x.position = vec3_at(p);
  x.velocity = vec3_at(p + 3);
  x.euler = vec3_at(p + 6);
  x.euler_rate = vec3_at(p + 9);
  return x;
}

quadctl::VehicleStated vehicle_from_flat(const double* p) {
  quadctl::VehicleStated x;
  x.position = vec3_at(p);
  x.velocity = vec3_at(p + 3);
  x.attitude = Quaternion(p[6], p[7], p[8], p[9]);
  x.body_rate = vec3_at(p + 10);
  return x;
}

quadctl::RigidBodyStated rigid_from_flat(const double* p) {
  quadctl::RigidBodyStated x;
  x.position = vec3_at(p);
  x.euler = vec3_at(p + 3);
  x.body_velocity = vec3_at(p + 6);
  x.body_rate = vec3_at(p + 9);
  return x;
}

const char* const kEulerLayout =
    "shape (12,): position, velocity, euler, euler_rate (3 each; an EulerState)";
const char* const kVehicleLayout =
    "shape (13,): position, velocity, quaternion (w, x, y, z), body_rate (a VehicleState)";
const char* const kRigidLayout =
    "shape (12,): position, euler, body_velocity, body_rate (3 each; a RigidBodyState)";
const char* const kReferenceLayout =
    "a TrajectorySample, or shape (3,) position, (4,) position and yaw, or (18,) position, "
    "velocity, acceleration, jerk, snap (3 each), yaw, yaw_rate, yaw_acceleration";

quadctl::EulerStated vehicle_to_euler(const quadctl::VehicleStated& v, const std::string& what) {
  quadctl::EulerStated x;
  const quadctl::ConversionStatus s = quadctl::to_euler_state(v, x);
  if (!s.valid) {
    throw py::value_error(what +
                          ": the vehicle state cannot be converted to the Euler form (a NaN or "
                          "Inf, a zero quaternion, or an overflow)");
  }
  return x;
}

}  // namespace

quadctl::EulerStated euler_state_from_flat(const double* p) { return euler_from_flat(p); }
quadctl::VehicleStated vehicle_state_from_flat(const double* p) { return vehicle_from_flat(p); }
quadctl::RigidBodyStated rigid_body_state_from_flat(const double* p) { return rigid_from_flat(p); }

py::handle configuration_error_type() { return *g_configuration_error; }
py::handle status_flag_type() { return *g_status_flag; }

std::string type_name(py::handle obj) {
  const py::handle type = reinterpret_cast<PyObject*>(Py_TYPE(obj.ptr()));
  const std::string module = py::str(type.attr("__module__")).cast<std::string>();
  const std::string name = py::str(type.attr("__qualname__")).cast<std::string>();
  return module == "builtins" ? name : module + "." + name;
}

void raise_configuration_error(const std::string& owner, const quadctl::Validation& v,
                               py::handle self) {
  std::string message = owner.empty() ? std::string(v.field) : owner + "." + v.field;
  message += ": ";
  message += v.problem;
  if (self && !self.is_none()) {
    // The offending value, when the field names an attribute path of `self`.
    py::object value = py::reinterpret_borrow<py::object>(self);
    std::string path = v.field;
    bool found = !path.empty();
    std::size_t begin = 0;
    while (found) {
      const std::size_t dot = path.find('.', begin);
      const std::string part = path.substr(begin, dot == std::string::npos ? dot : dot - begin);
      if (!py::hasattr(value, part.c_str())) {
        found = false;
        break;
      }
      value = value.attr(part.c_str());
      if (dot == std::string::npos) break;
      begin = dot + 1;
    }
    if (found) message += " (got " + py::repr(value).cast<std::string>() + ")";
  }
  py::object error = py::reinterpret_borrow<py::object>(configuration_error_type())(message);
  error.attr("owner") = owner;
  error.attr("field") = v.field;
  error.attr("problem") = v.problem;
  PyErr_SetObject(configuration_error_type().ptr(), error.ptr());
  throw py::error_already_set();
}

DoubleArray as_double_array(py::handle obj, const std::string& what, const std::string& expected) {
  if (!obj || obj.is_none() || py::isinstance<py::str>(obj) || py::isinstance<py::bytes>(obj) ||
      py::isinstance<py::dict>(obj)) {
    throw py::type_error(what + ": expected " + expected + ", got " +
                         (obj ? type_name(obj) : std::string("nothing")));
  }
  DoubleArray a = DoubleArray::ensure(obj);
  if (!a) throw py::type_error(what + ": expected " + expected + ", got " + type_name(obj));
  return a;
}

std::string shape_string(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    s += std::to_string(a.shape(i));
    if (a.ndim() == 1 || i + 1 < a.ndim()) s += i + 1 < a.ndim() ? ", " : ",";
  }
  return s + ")";
}

quadctl::EulerStated euler_state_from(py::handle obj, const std::string& what) {
  if (py::isinstance<quadctl::EulerStated>(obj)) return obj.cast<quadctl::EulerStated>();
  const DoubleArray a =
      flat_array(obj, what, std::string("an EulerState or an array of ") + kEulerLayout, {12});
  return euler_from_flat(a.data());
}

quadctl::EulerStated any_state_to_euler(py::handle obj, const std::string& what) {
  if (py::isinstance<quadctl::EulerStated>(obj)) return obj.cast<quadctl::EulerStated>();
  if (py::isinstance<quadctl::VehicleStated>(obj))
    return vehicle_to_euler(obj.cast<const quadctl::VehicleStated&>(), what);
  if (py::isinstance<quadctl::RigidBodyStated>(obj))
    return quadctl::to_euler_state(obj.cast<const quadctl::RigidBodyStated&>());
  const DoubleArray a = flat_array(obj, what,
                                   std::string("an EulerState, a VehicleState, a RigidBodyState, "
                                               "or an array of ") +
                                       kEulerLayout + " or " + kVehicleLayout,
                                   {12, 13});
  if (a.shape(0) == 12) return euler_from_flat(a.data());
  return vehicle_to_euler(vehicle_from_flat(a.data()), what);
}

quadctl::TrajectorySampled reference_from(py::handle obj, const std::string& what) {
  if (py::isinstance<quadctl::TrajectorySampled>(obj))
    return obj.cast<quadctl::TrajectorySampled>();
  const DoubleArray a = flat_array(obj, what, kReferenceLayout, {3, 4, 18});
  const double* p = a.data();
  quadctl::TrajectorySampled r;
  r.position = vec3_at(p);
  if (a.shape(0) == 4) r.yaw = p[3];
  if (a.shape(0) == 18) {
    r.velocity = vec3_at(p + 3);
    r.acceleration = vec3_at(p + 6);
    r.jerk = vec3_at(p + 9);
    r.snap = vec3_at(p + 12);
    r.yaw = p[15];
    r.yaw_rate = p[16];
    r.yaw_acceleration = p[17];
  }
  return r;
}

void bind_core(py::module_& m) {
  using namespace quadctl;

  // ConfigurationError: what every validate() failure raises.
  g_configuration_error =
      new py::object(py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
          "quadctl.ConfigurationError",
          "A parameter or configuration failed validation. A ValueError; .owner names the object "
          "(\"ControllerConfig\", \"config\", ...), .field the offending field (\"gains.k1\"), "
          ".problem what is wrong with it.",
          PyExc_ValueError, nullptr)));
  m.attr("ConfigurationError") = *g_configuration_error;

  // StatusFlag: an enum.IntFlag with the C++ flags' names and bits.
  {
    py::list members;
    for (const StatusFlag f : kAllStatusFlags) {
      members.append(py::make_tuple(upper(to_string(f)), static_cast<std::uint32_t>(f)));
    }
    py::dict scope;
    scope["enum"] = py::module_::import("enum");
    scope["_members"] = members;
    scope["_error_mask"] = Status::kErrorMask;
    py::exec(R"(
StatusFlag = enum.IntFlag("StatusFlag", _members, module="quadctl")
StatusFlag.__qualname__ = "StatusFlag"
StatusFlag.__doc__ = (
    "The status bits of a control step (quadctl::StatusFlag): guard flags (the low 16 bits) say "
    "that a documented limit acted, error flags (the high 16 bits) that the output is the safe "
    "fallback. StatusFlag(0) is nominal operation.")

def _is_error(self):
    """True when some error flag is set: the output was the safe fallback."""
    return (int(self) & _error_mask) != 0

def _guard_acted(self):
    """True when some guard (non-error) flag is set."""
    return (int(self) & ~_error_mask & 0xFFFFFFFF) != 0

def _names(self):
    """The names of the flags set, in bit order (the C++ to_string spelling)."""
    return [m.name.lower() for m in StatusFlag if m.value & int(self)]

StatusFlag.is_error = _is_error
StatusFlag.guard_acted = _guard_acted
StatusFlag.names = _names
)",
             scope);
    g_status_flag = new py::object(scope["StatusFlag"]);
    m.attr("StatusFlag") = *g_status_flag;
    m.attr("STATUS_ERROR_MASK") = Status::kErrorMask;
  }

  py::enum_<ReferenceDerivatives>(m, "ReferenceDerivatives",
                                  "How the attitude loop gets the reference angles' derivatives "
                                  "(docs/errata.md E6.2).")
      .value("ANALYTIC", ReferenceDerivatives::kAnalytic)
      .value("COMMAND_FILTER", ReferenceDerivatives::kCommandFilter)
      .value("NONE", ReferenceDerivatives::kNone)
      .value("FLATNESS", ReferenceDerivatives::kFlatness);
  py::enum_<TorqueMapping>(m, "TorqueMapping",
                           "How the attitude loop turns Euler-angle accelerations into torques.")
      .value("PAPER_MODEL", TorqueMapping::kPaperModel)
      .value("RIGID_BODY", TorqueMapping::kRigidBody);
  py::enum_<ForceEstimation>(m, "ForceEstimation",
                             "Translational disturbance estimation of the cascades.")
      .value("OFF", ForceEstimation::kOff)
      .value("INTEGRAL", ForceEstimation::kIntegral)
      .value("OBSERVER", ForceEstimation::kObserver);
  py::enum_<TorqueEstimation>(m, "TorqueEstimation",
                              "Angular-acceleration disturbance estimation of the cascades.")
      .value("OFF", TorqueEstimation::kOff)
      .value("OBSERVER", TorqueEstimation::kObserver)
      .value("INERTIA_SCALE", TorqueEstimation::kInertiaScale);
  py::enum_<SimulationStatus>(m, "SimulationStatus", "How a simulate() run ended.")
      .value("COMPLETED", SimulationStatus::kCompleted)
      .value("INVALID_CONFIG", SimulationStatus::kInvalidConfig)
      .value("NON_FINITE_STATE", SimulationStatus::kNonFiniteState)
      .value("LEFT_DOMAIN", SimulationStatus::kLeftDomain)
      .value("STOPPED_BY_OBSERVER", SimulationStatus::kStoppedByObserver)
      .value("CONTROL_PERIOD_MISMATCH", SimulationStatus::kControlPeriodMismatch)
      .value("INVALID_FAULTS", SimulationStatus::kInvalidFaults);
  py::enum_<QuadrotorFrame>(m, "QuadrotorFrame",
                            "The quadrotor frames with a preset layout: PLUS (plus_layout, the "
                            "paper's \"+\") and X (x_layout, PX4's numbering).")
      .value("PLUS", QuadrotorFrame::kPlus)
      .value("X", QuadrotorFrame::kX);
  py::enum_<OutputMode>(m, "OutputMode",
                        "What the simulated firmware takes from the controller "
                        "(simulation/firmware_output.hpp); simulate(output=...) also takes the "
                        "CLI's names \"rotor-speeds\", \"wrench\", \"rates\", \"attitude\", "
                        "\"normalised-motors\".")
      .value("ROTOR_SPEEDS", OutputMode::kRotorSpeeds)
      .value("WRENCH", OutputMode::kWrench)
      .value("BODY_RATES", OutputMode::kBodyRates)
      .value("ATTITUDE", OutputMode::kAttitude)
      .value("NORMALISED_MOTORS", OutputMode::kNormalisedMotors);

  // States.
  Struct<EulerStated> euler(m, "EulerState",
                            "The Euler state form the controllers consume (x1..x12): world "
                            "position [m] and velocity [m/s] (z up), ZYX Euler angles (roll, "
                            "pitch, yaw) [rad] and their rates [rad/s].");
  euler.field("position", &EulerStated::position, "(X, Y, Z) [m]")
      .field("velocity", &EulerStated::velocity, "(Ẋ, Ẏ, Ż) [m/s]")
      .field("euler", &EulerStated::euler, "(φ, θ, ψ) [rad]")
      .field("euler_rate", &EulerStated::euler_rate, "(φ̇, θ̇, ψ̇) [rad/s]")
      .finish()
      .def("to_array", &euler_state_array, "The 12 values: position, velocity, euler, euler_rate.")
      .def_static(
          "from_array", [](py::handle a) { return euler_state_from(a, "array"); }, py::arg("array"),
          "From 12 values (the layout of to_array()).")
      .def("is_finite", &EulerStated::is_finite);

  Struct<VehicleStated> vehicle(m, "VehicleState",
                                "The vehicle state as estimators give it: world ENU position [m] "
                                "and velocity [m/s], the body FLU → world quaternion (w, x, y, z; "
                                "need not be normalised) and the body rate (p, q, r) [rad/s].");
  vehicle.field("position", &VehicleStated::position, "p^W, ENU [m]")
      .field("velocity", &VehicleStated::velocity, "ṗ^W, ENU [m/s]")
      .field("attitude", &VehicleStated::attitude,
             "q body → world as (w, x, y, z) (a copy: assign all four to change it)")
      .field("body_rate", &VehicleStated::body_rate, "ω^B = (p, q, r), FLU [rad/s]")
      .finish()
      .def("to_array", &vehicle_state_array,
           "The 13 values: position, velocity, quaternion (w, x, y, z), body_rate.")
      .def_static(
          "from_array",
          [](py::handle obj) {
            const DoubleArray a = flat_array(obj, "array", kVehicleLayout, {13});
            return vehicle_from_flat(a.data());
          },
          py::arg("array"), "From 13 values (the layout of to_array()).")
      .def("is_finite", &VehicleStated::is_finite);

  Struct<RigidBodyStated> rigid(m, "RigidBodyState",
                                "The rigid-body model's state: world position [m], ZYX Euler "
                                "angles [rad], body-frame velocity [m/s] and body rate [rad/s].");
  rigid.field("position", &RigidBodyStated::position, "(X, Y, Z) in E [m]")
      .field("euler", &RigidBodyStated::euler, "(φ, θ, ψ) [rad]")
      .field("body_velocity", &RigidBodyStated::body_velocity, "V^B = (u, v, w) [m/s]")
      .field("body_rate", &RigidBodyStated::body_rate, "ω^B = (p, q, r) [rad/s]")
      .finish()
      .def("to_array", &rigid_body_state_array,
           "The 12 values: position, euler, body_velocity, body_rate.")
      .def_static(
          "from_array",
          [](py::handle obj) {
            const DoubleArray a = flat_array(obj, "array", kRigidLayout, {12});
            return rigid_from_flat(a.data());
          },
          py::arg("array"), "From 12 values (the layout of to_array()).")
      .def("is_finite", &RigidBodyStated::is_finite);

  Struct<NedFrdStated> ned(m, "NedFrdState",
                           "A PX4-style state: NED position and velocity, the body FRD → world "
                           "NED quaternion (w, x, y, z), the FRD body rate.");
  ned.field("position_ned", &NedFrdStated::position_ned, "(north, east, down) [m]")
      .field("velocity_ned", &NedFrdStated::velocity_ned, "(north, east, down) [m/s]")
      .field("attitude", &NedFrdStated::attitude, "q_ned_frd as (w, x, y, z)")
      .field("body_rate_frd", &NedFrdStated::body_rate_frd, "(p, q, r) about FRD [rad/s]")
      .finish();

  Struct<TrajectorySampled> sample(m, "TrajectorySample",
                                   "One reference sample: position with its derivatives up to "
                                   "the 4th, yaw with two (world frame, z up, SI units).");
  sample.field("position", &TrajectorySampled::position, "P_d [m]")
      .field("velocity", &TrajectorySampled::velocity, "Ṗ_d [m/s]")
      .field("acceleration", &TrajectorySampled::acceleration, "P̈_d [m/s²]")
      .field("jerk", &TrajectorySampled::jerk, "P⃛_d [m/s³]")
      .field("snap", &TrajectorySampled::snap, "P⁗_d [m/s⁴]")
      .field("yaw", &TrajectorySampled::yaw, "ψ_d [rad]")
      .field("yaw_rate", &TrajectorySampled::yaw_rate, "ψ̇_d [rad/s]")
      .field("yaw_acceleration", &TrajectorySampled::yaw_acceleration, "ψ̈_d [rad/s²]")
      .finish()
      .def("to_array", &reference_array,
           "The 18 values: position, velocity, acceleration, jerk, snap, yaw, yaw_rate, "
           "yaw_acceleration.")
      .def_static(
          "from_array", [](py::handle a) { return reference_from(a, "array"); }, py::arg("array"),
          "From 3 (position), 4 (position, yaw) or 18 values (the layout of to_array()).")
      .def("is_finite", &TrajectorySampled::is_finite);

  Struct<PlantInput<double>> input(
      m, "PlantInput",
      "What drives a plant over a period: (u1..u4) [N, N m], Ωr "
      "[rad/s], an external force (world) [N] and torque (body) [N m].");
  input.field("u", &PlantInput<double>::u, "(u1, u2, u3, u4): thrust [N], torques [N m]")
      .field("omega_r", &PlantInput<double>::omega_r, "Ωr, signed sum of rotor speeds [rad/s]")
      .field("external_force", &PlantInput<double>::external_force, "world frame [N]")
      .field("external_torque", &PlantInput<double>::external_torque, "body frame [N m]")
      .finish();

  // Conversions.
  m.def(
      "to_euler_state", [](py::handle x) { return any_state_to_euler(x, "x"); }, py::arg("x"),
      "The Euler state form of a VehicleState (Θ from the quaternion, Θ̇ = T(Θ) ω; ValueError "
      "when it cannot be converted), a RigidBodyState, an EulerState (a copy) or an array of 12 "
      "(Euler form) or 13 (vehicle state) values.");
  m.def(
      "to_vehicle_state",
      [](py::handle x) {
        VehicleStated out;
        ConversionStatus s;
        if (py::isinstance<RigidBodyStated>(x)) {
          s = from_rigid_body_state(x.cast<const RigidBodyStated&>(), out);
        } else {
          s = to_vehicle_state(euler_state_from(x, "x"), out);
        }
        if (!s.valid) throw py::value_error("x: not finite (or the conversion overflowed)");
        return out;
      },
      py::arg("x"), "The VehicleState of an EulerState (or 12 values) or a RigidBodyState.");
  m.def(
      "to_rigid_body_state",
      [](py::handle x) {
        if (py::isinstance<VehicleStated>(x)) {
          RigidBodyStated out;
          if (!to_rigid_body_state(x.cast<const VehicleStated&>(), out).valid)
            throw py::value_error(
                "x: the vehicle state cannot be converted (a NaN or Inf, a zero "
                "quaternion, or an overflow)");
          return out;
        }
        return to_rigid_body_state(euler_state_from(x, "x"));
      },
      py::arg("x"), "The RigidBodyState of an EulerState (or 12 values) or a VehicleState.");
  m.def(
      "quaternion_from_euler_zyx",
      [](py::handle euler) {
        return quaternion_array(quaternion_from_euler_zyx(to_vec<3>(euler, "euler")));
      },
      py::arg("euler"), "The unit quaternion (w, x, y, z) of R = Rz(ψ) Ry(θ) Rx(φ).");
  m.def(
      "euler_zyx_from_quaternion",
      [](py::handle q) {
        Vec<3> euler;
        if (!euler_zyx_from_quaternion(to_quaternion(q, "q"), euler).valid)
          throw py::value_error("q: zero or not finite");
        return euler;
      },
      py::arg("q"), "ZYX Euler angles (φ, θ, ψ) [rad] of a quaternion (w, x, y, z).");
  m.def(
      "from_ned_frd", [](py::handle x) { return from_ned_frd(from_python<NedFrdStated>(x, "x")); },
      py::arg("x"), "The VehicleState (ENU/FLU) of a PX4-style NedFrdState.");
  m.def(
      "to_ned_frd", [](py::handle x) { return to_ned_frd(from_python<VehicleStated>(x, "x")); },
      py::arg("x"), "The PX4-style NedFrdState of a VehicleState.");
}

}  // namespace quadctl_py
