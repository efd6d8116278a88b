"""The Python module gives the C++ library's numbers, bit for bit.

C++ side: python/tests/cpp/reference_run.cpp (the CLI's own run_scenario() of
examples/common/scenario_runner.hpp, every double printed exactly as a hexadecimal float) and the
circle_tracking binary's --summary JSON (9 significant digits).
"""

import json
import math

import numpy as np
import pytest

import quadctl
from conftest import controller_of, plant_of, unhex

METRICS = (
    "rms_error_m",
    "steady_rms_error_m",
    "max_error_m",
    "final_error_m",
    "max_ref_tilt_deg",
    "max_tilt_deg",
    "max_thrust_N",
    "min_thrust_N",
)


def python_run(controller, model, degrees=2160.0, record=False):
    circle = quadctl.AscendingCircle.from_degrees(degrees)
    return quadctl.simulate(plant_of(model), controller_of(controller, model), circle, record=record)


@pytest.mark.parametrize(
    "controller,model",
    [
        ("st-backstepping", "paper"),
        ("saa-pd", "paper"),
        ("st-backstepping", "rigid-body"),
        ("geometric", "rigid-body"),
        ("st-so3", "rigid-body"),
    ],
)
def test_circle2160_metrics_bit_for_bit(reference_run, controller, model):
    cpp = reference_run("metrics", controller, model, 2160)
    for record in (False, True):
        run = python_run(controller, model, record=record)
        assert run.status == quadctl.SimulationStatus.COMPLETED
        assert cpp["status"] == "completed"
        assert run.periods_run == cpp["periods"] == 2000
        for name in METRICS:
            assert getattr(run.summary, name) == unhex(cpp[name]), name
        for name in ("guarded_steps", "error_steps", "samples"):
            assert getattr(run.summary, name) == cpp[name], name


def test_circle720_metrics_bit_for_bit(reference_run):
    cpp = reference_run("metrics", "saa-pd", "paper", 720)
    run = python_run("saa-pd", "paper", degrees=720.0)
    for name in METRICS:
        assert getattr(run.summary, name) == unhex(cpp[name]), name


@pytest.mark.parametrize("controller", ["st-backstepping", "saa-pd"])
def test_circle2160_steady_rms_equals_circle_tracking_summary(circle_tracking, tmp_path, controller):
    summary = tmp_path / "summary.json"
    import subprocess

    subprocess.run(
        [circle_tracking, "--controller", controller, "--summary", str(summary)],
        check=True,
        capture_output=True,
    )
    cli = json.loads(summary.read_text())
    assert cli["degrees"] == 2160 and cli["model"] == "paper" and cli["status"] == "completed"
    run = python_run(controller, "paper")
    for name in METRICS:
        # The CLI writes %.9g: the Python value printed the same way is the same text.
        assert float(f"{getattr(run.summary, name):.9g}") == cli[name], name
    assert run.summary.guarded_steps == cli["guarded_steps"]
    assert run.summary.error_steps == cli["error_steps"]


def _state():
    # The fixed inputs of reference_run.cpp's step_state() and step_json().
    return quadctl.EulerState(
        position=[0.1, 0.9, 0.05],
        velocity=[0.4, -0.2, 0.1],
        euler=[0.05, -0.1, 0.2],
        euler_rate=[0.3, -0.2, 0.1],
    )


def _assert_output_equal(out, cpp):
    for name in (
        "achieved_input",
        "requested_input",
        "rotor_speed",
        "reference_euler",
        "reference_euler_rate",
        "reference_euler_accel",
        "commanded_accel",
    ):
        np.testing.assert_array_equal(getattr(out, name), unhex(cpp[name]), err_msg=name)
    assert out.omega_r == unhex(cpp["omega_r"])
    assert out.collective_accel == unhex(cpp["collective_accel"])
    np.testing.assert_array_equal(out.errors.packed(), unhex(cpp["errors"]))
    assert int(out.status) == cpp["status"]
    assert isinstance(out.status, quadctl.StatusFlag)


@pytest.mark.parametrize("name", ["st-backstepping", "saa-pd", "st-so3", "geometric"])
@pytest.mark.parametrize("form", ["objects", "arrays"])
def test_controller_step_equals_cpp_step(reference_run, name, form):
    cpp = reference_run("step")[name]
    controller = controller_of(name, "rigid-body" if name == "st-so3" else "paper")
    ref = quadctl.AscendingCircle.from_degrees(2160.0, 20.0, 1.0, 0.1, 0.0).sample(1.3)
    x = _state()
    v = quadctl.to_vehicle_state(x)
    if form == "arrays":
        x, v, ref = x.to_array(), v.to_array(), ref.to_array()
    _assert_output_equal(controller.step(x, ref), cpp["euler_step"])
    # The second step sees the first one's Ωr (controller state carries over), from the
    # quaternion form.
    _assert_output_equal(controller.step(v, ref), cpp["vehicle_step"])


def test_step_into_given_output_and_reset(reference_run):
    cpp = reference_run("step")["st-backstepping"]
    controller = quadctl.StateTransformationController()
    ref = quadctl.AscendingCircle.from_degrees(2160.0).sample(1.3)
    out = quadctl.ControlOutput()
    assert controller.step(_state(), ref, out=out) is out
    _assert_output_equal(out, cpp["euler_step"])
    controller.reset()  # forgets Ωr: the same first step again
    _assert_output_equal(controller.step(_state(), ref), cpp["euler_step"])


def test_simulate_records_what_the_steps_give():
    """Re-running the recorded loop step by step in Python gives the same commands."""
    circle = quadctl.AscendingCircle.from_degrees(2160.0)
    run = quadctl.simulate(quadctl.PaperModel(), quadctl.StateTransformationController(), circle,
                           duration=0.5)
    controller = quadctl.StateTransformationController()
    plant = quadctl.PaperModel()
    state = quadctl.EulerState(position=[0.0, 1.0, 0.0])
    out = controller.step(state, circle.sample(0.0))
    np.testing.assert_array_equal(run.rotor_speed[0], out.rotor_speed)
    np.testing.assert_array_equal(run.achieved_input[0], out.achieved_input)
    np.testing.assert_array_equal(run.reference_euler[0], out.reference_euler)
    assert run.step_status[0] == int(out.status)
    # And the plant's derivative at the start, for these inputs, is the eq. (3) acceleration.
    u = quadctl.rotor_speeds_to_input(quadctl.QuadrotorParameters(), out.rotor_speed)
    dx = plant.derivative(state, u)
    assert math.isclose(dx.velocity[2], u.u[0] / 1.0 - 9.806, rel_tol=0, abs_tol=1e-12)


def test_monte_carlo_equals_the_campaign_binary(tmp_path):
    """quadctl.monte_carlo() samples as `monte_carlo` does (docs/monte-carlo.md §4): the same
    runs, the same numbers (its JSONL writes doubles in their shortest round-trip form)."""
    import os
    import subprocess

    binary = os.environ.get("QUADCTL_MONTE_CARLO")
    if not binary or not os.access(binary, os.X_OK):
        pytest.skip("QUADCTL_MONTE_CARLO is not set (the monte_carlo example is not built)")
    jsonl = tmp_path / "runs.jsonl"
    subprocess.run(
        [binary, "--runs", "4", "--seed", "5", "--mass-error", "uniform:-0.2,0.2",
         "--inertia-error", "uniform:-0.3,0.3", "--wind", "uniform:0,0.5", "--noise",
         "uniform:0,1", "--rotor-lag", "uniform:0,0.03", "--latency", "uniform:0,2",
         "--controllers", "st-backstepping,geometric", "--threads", "1", "--jsonl", str(jsonl),
         "--summary", str(tmp_path / "summary.json")],
        check=True, capture_output=True)
    records = [json.loads(line) for line in jsonl.read_text().splitlines()[1:]]
    circle = quadctl.AscendingCircle.from_degrees(2160.0)
    for name in ("st-backstepping", "geometric"):
        r = quadctl.monte_carlo(4, 5, plant=quadctl.RigidBodyModel(),
                                controller=controller_of(name, "rigid-body"), trajectory=circle,
                                mass_error=0.2, inertia_error=0.3, wind=0.5, noise=1.0,
                                rotor_lag=0.03, latency=2)
        mine = [rec for rec in records if rec["controller"] == name]
        assert [rec["run"] for rec in mine] == [0, 1, 2, 3]
        for i, rec in enumerate(mine):
            for key, value in rec["metrics"].items():
                assert value is not None and getattr(r, key)[i] == value, (name, i, key)
            sample = rec["sample"]
            for key in ("mass_error", "inertia_error", "wind", "wind_direction", "noise",
                        "rotor_lag", "latency", "noise_seed"):
                assert getattr(r, key)[i] == sample[key], (name, i, key)
            assert rec["periods"] == r.periods_run[i]
