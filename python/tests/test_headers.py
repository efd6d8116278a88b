"""The bindings cover the headers: every data member of every bound C++ struct is a field of its
Python class, and every enumerator is a member of its Python enumeration. C++ has no
reflection, so this reads the headers (include/quadctl/...): a field added to, say,
ControllerConfig or EstimationConfig fails here until python/src binds it (one line, docs/python.md
P10)."""

import os
import re

import pytest

import quadctl

INCLUDE = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir,
                       "include", "quadctl")

# C++ struct (header) → Python class.
STRUCTS = {
    "control/controller_config.hpp": {
        "BacksteppingGains": "BacksteppingGains",
        "PdGains": "PdGains",
        "ControllerLimits": "ControllerLimits",
        "EstimationConfig": "EstimationConfig",
        "ControllerConfig": "ControllerConfig",
    },
    "control/geometric_controller.hpp": {
        "GeometricGains": "GeometricGains",
        "GeometricConfig": "GeometricConfig",
    },
    "control/control_output.hpp": {
        "TrackingErrors": "TrackingErrors",
        "ControlOutput": "ControlOutput",
    },
    "control/output/setpoints.hpp": {
        "RateSetpoint": "RateSetpoint",
        "AttitudeSetpoint": "AttitudeSetpoint",
    },
    "vehicle/thrust_curve.hpp": {
        "ThrustCurve": "ThrustCurve",
        "MotorCommands": "QuadMotorCommands",  # HexMotorCommands: the same template, N = 6
    },
    "vehicle/parameters.hpp": {"QuadrotorParameters": "QuadrotorParameters"},
    "vehicle/plant_input.hpp": {"PlantInput": "PlantInput"},
    "vehicle/rotor_layout.hpp": {"RotorGeometry": "RotorGeometry"},
    "vehicle/rotor_map.hpp": {"RotorCommand": "RotorCommand"},
    "geometry/euler_state.hpp": {"EulerState": "EulerState"},
    "geometry/vehicle_state.hpp": {"VehicleState": "VehicleState"},
    "geometry/frames.hpp": {"NedFrdState": "NedFrdState"},
    "model/rigid_body_model.hpp": {"RigidBodyState": "RigidBodyState"},
    "simulation/faults.hpp": {
        "ParameterErrors": "ParameterErrors",
        "ExternalDisturbance": "ExternalDisturbance",
        "MotorDynamics": "MotorDynamics",
        "SensorNoise": "SensorNoise",
        "FaultConfig": "FaultConfig",
    },
    "simulation/closed_loop.hpp": {"SimulationConfig": "SimulationConfig"},
    "simulation/tracking_metrics.hpp": {"TrackingSummary": "TrackingSummary"},
    "trajectory/trajectory_sample.hpp": {"TrajectorySample": "TrajectorySample"},
    "trajectory/ascending_circle.hpp": {"AscendingCircle": "AscendingCircle"},
    "trajectory/hover.hpp": {"Hover": "Hover"},
    "trajectory/lissajous.hpp": {"Lissajous": "Lissajous"},
    "paper/scenarios.hpp": {"PaperScenario": "PaperScenario"},
}

ENUMS = {
    "control/controller_config.hpp": [
        "ReferenceDerivatives", "TorqueMapping", "ForceEstimation", "TorqueEstimation",
    ],
    "simulation/closed_loop.hpp": ["SimulationStatus"],
    "vehicle/rotor_layout.hpp": ["QuadrotorFrame"],
    "simulation/firmware_output.hpp": ["OutputMode"],
    "core/status.hpp": ["StatusFlag"],
}

MEMBER = re.compile(
    r"^  (?!static\b|using\b|return\b|friend\b|template\b|constexpr\b)"
    r"[A-Za-z_][\w:<>, ]*?[\w>]\s+(\w+)\s*(?:=[^;]*|\{[^;]*\})?;")


def _read(header):
    with open(os.path.join(INCLUDE, header), encoding="utf-8") as f:
        return f.read()


def _declarations(body):
    """The lines of a struct body without comments, a declaration whose initialiser continues on
    the next lines (`T name =` then the value) joined into one line."""
    out = []
    pending = None
    for line in body.splitlines():
        line = re.sub(r"//.*$", "", line).rstrip()
        if pending is not None:
            pending += " " + line.strip()
            if pending.endswith(";"):
                out.append(pending)
                pending = None
        elif line.endswith("="):
            pending = line
        else:
            out.append(line)
    return out


def struct_members(text, name):
    match = re.search(r"^struct " + name + r" \{\n(.*?)^\};", text, re.S | re.M)
    assert match, f"struct {name} not found"
    return [m.group(1) for line in _declarations(match.group(1)) if (m := MEMBER.match(line))]


def enumerators(text, name):
    match = re.search(r"^enum class " + name + r"\b[^{]*\{\n(.*?)^\};", text, re.S | re.M)
    assert match, f"enum class {name} not found"
    return re.findall(r"^  (k\w+)\b", match.group(1), re.M)


def python_name(enumerator):
    return re.sub(r"(?<!^)(?=[A-Z])", "_", enumerator[1:]).upper()


pytestmark = pytest.mark.skipif(not os.path.isdir(INCLUDE), reason="the headers are not here")


@pytest.mark.parametrize("header,cpp,py", [(h, c, p) for h, s in STRUCTS.items()
                                           for c, p in s.items()])
def test_every_struct_member_is_bound(header, cpp, py):
    members = struct_members(_read(header), cpp)
    assert members, f"{cpp}: no members parsed"
    assert set(members) == set(getattr(quadctl, py)._fields), (
        f"{header}: {cpp} has {members}; bind the new ones in python/src (and the stub)")


@pytest.mark.parametrize("header,name", [(h, n) for h, names in ENUMS.items() for n in names])
def test_every_enumerator_is_bound(header, name):
    cpp = {python_name(e) for e in enumerators(_read(header), name)}
    assert cpp
    assert cpp == set(getattr(quadctl, name).__members__), f"{header}: {name}"
