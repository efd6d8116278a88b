"""simulate() and monte_carlo(): channels, recording options, faults, early stops, seeds."""

import numpy as np
import pytest

import quadctl


@pytest.fixture
def circle():
    return quadctl.AscendingCircle.from_degrees(2160.0)


def test_every_channel_has_one_row_per_period(circle):
    run = quadctl.simulate(quadctl.PaperModel(), quadctl.StateTransformationController(), circle)
    assert run.completed and run.periods_run == 2000 and run.end_time == pytest.approx(20.0)
    assert set(run.channels) == set(quadctl.CHANNELS)
    widths = {"t": 0, "reference_yaw": 0, "error": 0, "collective_accel": 0, "step_status": 0,
              "achieved_input": 4, "requested_input": 4, "rotor_speed": 4,
              "applied_rotor_speed": 4, "tracking_errors": 12}
    for name in quadctl.CHANNELS:
        a = getattr(run, name)
        assert a is run[name]
        width = widths.get(name, 3)
        assert a.shape == ((2000,) if width == 0 else (2000, width)), name
    assert run.step_status.dtype == np.uint32
    np.testing.assert_allclose(run.t, 0.01 * np.arange(1, 2001), rtol=1e-12)
    np.testing.assert_allclose(
        run.error, np.linalg.norm(run.position - run.reference_position, axis=1), rtol=0, atol=0
    )
    # The metrics are those of the recorded error.
    steady = run.t >= 10.0 - 1e-5
    assert run.summary.steady_rms_error_m == pytest.approx(np.sqrt(np.mean(run.error[steady] ** 2)))
    assert run.summary.max_error_m == run.error.max()
    np.testing.assert_array_equal(run.rotor_speed, run.applied_rotor_speed)  # ideal motors
    np.testing.assert_array_equal(run.final_state.position, run.position[-1])
    assert quadctl.StatusFlag(int(run.step_status[0])) == quadctl.StatusFlag(0)


def test_recording_options(circle):
    full = quadctl.simulate(quadctl.PaperModel(), quadctl.SmallAnglePdController(), circle)
    none = quadctl.simulate(quadctl.PaperModel(), quadctl.SmallAnglePdController(), circle,
                            record=False)
    some = quadctl.simulate(quadctl.PaperModel(), quadctl.SmallAnglePdController(), circle,
                            record=["position", "error"])
    assert none.channels == () and some.channels == ("position", "error")
    assert none.summary == full.summary == some.summary
    np.testing.assert_array_equal(some.position, full.position)
    with pytest.raises(AttributeError, match="channel 'euler' was not recorded"):
        some.euler
    with pytest.raises(KeyError):
        none["t"]


def test_controller_is_reset_unless_asked_not_to(circle):
    # The command filter's state carries over from one run to the next unless reset.
    controller = quadctl.StateTransformationController(config={"derivatives": "command_filter"})
    plant = quadctl.PaperModel()
    first = quadctl.simulate(plant, controller, circle, record=["reference_euler"])
    again = quadctl.simulate(plant, controller, circle, record=["reference_euler"])
    assert first.summary == again.summary
    np.testing.assert_array_equal(first.reference_euler, again.reference_euler)
    carried = quadctl.simulate(plant, controller, circle, record=["reference_euler"], reset=False)
    assert not np.array_equal(carried.reference_euler[0], first.reference_euler[0])


def test_timing_options(circle):
    c = quadctl.StateTransformationController(config={"control_period": 0.005})
    run = quadctl.simulate(quadctl.PaperModel(), c, circle, duration=2.0, substeps=2,
                           record=["t"])
    assert run.periods_run == 400 and run.t[-1] == pytest.approx(2.0)
    same = quadctl.simulate(quadctl.PaperModel(), c, circle, record=False,
                            config=quadctl.SimulationConfig(duration=2.0, control_period=0.005,
                                                            substeps=2))
    assert same.summary == run.summary


def test_faults_change_the_run_and_are_deterministic(circle):
    plant = quadctl.RigidBodyModel(quadctl.QuadrotorParameters().with_errors({"mass": 0.2}))
    controller = quadctl.StateTransformationController(config={"torque_mapping": "rigid_body"})
    faults = quadctl.FaultConfig(
        disturbance={"wind_force": [0.5, 0.0, 0.0]},
        sensor={"position_sigma": [0.01] * 3, "seed": 7},
        motors={"time_constant_up": 0.03, "time_constant_down": 0.03},
        latency_periods=1,
    )
    nominal = quadctl.simulate(quadctl.RigidBodyModel(), controller, circle, record=False)
    a = quadctl.simulate(plant, controller, circle, faults=faults)
    b = quadctl.simulate(plant, controller, circle, faults=faults)
    assert a.completed and a.summary == b.summary
    np.testing.assert_array_equal(a.position, b.position)
    assert a.summary.steady_rms_error_m > 10 * nominal.summary.steady_rms_error_m
    assert not np.array_equal(a.rotor_speed, a.applied_rotor_speed)  # lag and latency
    faults.sensor.seed = 8
    c = quadctl.simulate(plant, controller, circle, faults=faults, record=False)
    assert c.summary != a.summary


def test_a_run_that_leaves_the_domain_is_a_status_not_an_error(circle):
    start = quadctl.EulerState(position=[0, 1, 0], euler=[0.0, 1.5, 0.0], euler_rate=[0, 50, 0])
    run = quadctl.simulate(quadctl.PaperModel(), quadctl.StateTransformationController(), circle,
                           start)
    assert run.status == quadctl.SimulationStatus.LEFT_DOMAIN and not run.completed
    assert run.periods_run == 0
    assert run.position.shape == (0, 3) and run.t.shape == (0,)


def test_start_forms(circle):
    plant = quadctl.RigidBodyModel()
    controller = quadctl.GeometricController()
    x = quadctl.EulerState(position=[0.0, 1.0, 0.0])
    runs = [
        quadctl.simulate(plant, controller, circle, start, record=False)
        for start in (None, x, x.to_array(), quadctl.to_rigid_body_state(x),
                      quadctl.to_vehicle_state(x))
    ]
    for r in runs[1:]:
        assert r.summary == runs[0].summary


def test_monte_carlo_is_seeded_and_matches_simulate(circle):
    plant = quadctl.RigidBodyModel()
    controller = quadctl.StateTransformationController(config={"torque_mapping": "rigid_body"})
    kwargs = dict(plant=plant, controller=controller, trajectory=circle, duration=5.0,
                  mass_error=0.1, inertia_error=(-0.2, 0.1), wind=0.3, noise=0.5,
                  rotor_lag=(0.0, 0.02), latency=2)
    a = quadctl.monte_carlo(5, 42, **kwargs)
    b = quadctl.monte_carlo(5, 42, **kwargs)
    c = quadctl.monte_carlo(5, 43, **kwargs)
    assert len(a) == 5 and a.completed.all()
    for name, value in a.as_dict().items():
        np.testing.assert_array_equal(value, b.as_dict()[name], err_msg=name)
    assert not np.array_equal(a.mass_error, c.mass_error)
    assert np.all(np.abs(a.mass_error) <= 0.1)
    assert np.all((a.inertia_error >= -0.2) & (a.inertia_error <= 0.1))
    assert np.all((a.wind >= 0) & (a.wind <= 0.3)) and np.all(a.wind_force[:, 2] == 0.0)
    np.testing.assert_allclose(np.hypot(a.wind_force[:, 0], a.wind_force[:, 1]), a.wind)
    assert set(a.latency.tolist()) <= {0, 1, 2}
    # A run's sample depends on (seed, run index) alone.
    three = quadctl.monte_carlo(3, 42, **kwargs)
    np.testing.assert_array_equal(three.steady_rms_error_m, a.steady_rms_error_m[:3])
    # Run 3 again through simulate() with its sampled faults: the same numbers.
    i = 3
    p = plant.parameters.with_errors({"mass": a.mass_error[i], "inertia": [a.inertia_error[i]] * 3})
    s = a.noise[i]
    f = quadctl.FaultConfig(
        disturbance={"wind_force": a.wind_force[i]},
        sensor={"position_sigma": [s * 0.01] * 3, "velocity_sigma": [s * 0.02] * 3,
                "euler_sigma": [s * np.deg2rad(0.5)] * 3, "euler_rate_sigma": [s * 0.05] * 3,
                "seed": int(a.noise_seed[i])},
        motors={"time_constant_up": a.rotor_lag[i], "time_constant_down": a.rotor_lag[i]},
        latency_periods=int(a.latency[i]),
    )
    run = quadctl.simulate(quadctl.RigidBodyModel(p), controller, circle, duration=5.0,
                           faults=f, record=False)
    assert run.summary.steady_rms_error_m == a.steady_rms_error_m[i]
    assert run.summary.max_tilt_deg == a.max_tilt_deg[i]
    assert a.status[i] == int(quadctl.SimulationStatus.COMPLETED)


def test_simulate_releases_the_gil(circle):
    """Two threads run simulate() at once (the loop holds no Python state)."""
    import threading

    results = [None, None]

    def work(k):
        results[k] = quadctl.simulate(quadctl.PaperModel(), quadctl.StateTransformationController(),
                                      circle, record=False).summary

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results[0] == results[1]
