"""Shared fixtures of the quadctl Python tests.

The C++ side of the equivalence and timing tests is found through environment variables that
ctest sets (python/CMakeLists.txt): QUADCTL_REFERENCE_RUN (python/tests/cpp/reference_run.cpp)
and QUADCTL_CIRCLE_TRACKING (the CLI). Tests that need them are skipped when they are not set
(e.g. pytest run against a pip-installed module).
"""

import json
import os
import subprocess

import pytest

import quadctl


def _binary(variable):
    path = os.environ.get(variable)
    if not path or not os.access(path, os.X_OK):
        pytest.skip(f"{variable} is not set to an executable (run the suite through ctest)")
    return path


@pytest.fixture(scope="session")
def reference_run():
    """Runs the C++ reference program and parses its JSON output."""
    path = _binary("QUADCTL_REFERENCE_RUN")

    def run(*args):
        out = subprocess.run([path, *map(str, args)], check=True, capture_output=True, text=True)
        return json.loads(out.stdout)

    return run


@pytest.fixture(scope="session")
def circle_tracking():
    return _binary("QUADCTL_CIRCLE_TRACKING")


def unhex(value):
    """A C99 hexadecimal float string (or a list of them) as float(s), exactly."""
    if isinstance(value, list):
        return [unhex(v) for v in value]
    return float.fromhex(value)


@pytest.fixture
def circle():
    return quadctl.AscendingCircle.from_degrees(2160.0)


def controller_of(name, model="paper", frame="plus"):
    """The controller the CLI builds for `name` on `model` (its torque map follows the model) for
    the rotor frame `frame` (the CLI's --layout)."""
    mapping = "paper_model" if model == "paper" else "rigid_body"
    if name == "geometric":
        return quadctl.GeometricController(frame=frame)
    cls = {
        "st-backstepping": quadctl.StateTransformationController,
        "saa-pd": quadctl.SmallAnglePdController,
        "st-so3": quadctl.StateTransformationSo3Controller,
    }[name]
    return cls(config=quadctl.ControllerConfig(torque_mapping=mapping), frame=frame)


def plant_of(model):
    return quadctl.PaperModel() if model == "paper" else quadctl.RigidBodyModel()
