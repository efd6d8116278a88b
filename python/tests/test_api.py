"""The Python API: construction, fields, conversions, layouts, plants, trajectories."""

import copy
import math
import pickle

import numpy as np
import pytest

import quadctl


def test_keyword_construction_sets_every_field_and_keeps_the_rest():
    p = quadctl.QuadrotorParameters(mass=1.25, max_rotor_speed=600.0)
    assert p.mass == 1.25 and p.max_rotor_speed == 600.0
    assert p.gravity == 9.806 and p.arm_length == 0.23  # defaults of parameters.hpp
    every = {name: float(i + 1) for i, name in enumerate(quadctl.BacksteppingGains._fields)}
    g = quadctl.BacksteppingGains(**every)
    assert g.to_dict() == every


def test_nested_structs_are_views_and_accept_dicts():
    c = quadctl.ControllerConfig(gains={"k1": 3.0}, limits={"max_reference_tilt": 0.5})
    assert c.gains.k1 == 3.0 and c.gains.k2 == 2.0 and c.limits.max_reference_tilt == 0.5
    c.gains.k3 = 4.0  # in place
    assert c.gains.k3 == 4.0
    c.estimation.integral_gain = 1.5
    assert c.to_dict()["estimation"]["integral_gain"] == 1.5
    circle = quadctl.AscendingCircle()
    circle.center[2] = 2.0  # a vector field is a writable view
    assert circle.center.tolist() == [0.0, 0.0, 2.0]
    circle.center = (1, 2, 3)
    assert circle.center.tolist() == [1.0, 2.0, 3.0]


def test_enums_from_names():
    c = quadctl.ControllerConfig(derivatives="command-filter", torque_mapping="RIGID_BODY")
    assert c.derivatives == quadctl.ReferenceDerivatives.COMMAND_FILTER
    assert c.torque_mapping == quadctl.TorqueMapping.RIGID_BODY
    c.estimation.force = "integral"
    assert c.estimation.force == quadctl.ForceEstimation.INTEGRAL


def test_copy_equality_repr_pickle():
    c = quadctl.ControllerConfig.for_flight()
    d = c.copy()
    assert d == c and d is not c
    d.gains.k1 = 7.0
    assert d != c
    assert copy.deepcopy(c) == c and copy.copy(c) == c
    assert pickle.loads(pickle.dumps(c)) == c
    assert quadctl.ControllerConfig(**c.to_dict()) == c
    assert repr(quadctl.PdGains()) == "PdGains(kp=5.0, kd=4.0)"
    s = quadctl.SensorNoise(seed=2**64 - 1)
    assert pickle.loads(pickle.dumps(s)).seed == 2**64 - 1


def test_validate_passes_on_defaults():
    for obj in (
        quadctl.QuadrotorParameters(),
        quadctl.ControllerConfig(),
        quadctl.ControllerConfig.for_flight(),
        quadctl.EstimationConfig(),
        quadctl.SimulationConfig(),
        quadctl.FaultConfig(),
        quadctl.ParameterErrors(),
        quadctl.plus_layout(),
    ):
        assert obj.validate() is None
    assert quadctl.ControllerConfig().validate(quadctl.QuadrotorParameters()) is None
    assert quadctl.GeometricConfig().validate(quadctl.QuadrotorParameters()) is None


def test_status_flag_is_an_intflag():
    import enum

    assert issubclass(quadctl.StatusFlag, enum.IntFlag)
    f = quadctl.StatusFlag.THRUST_SATURATED | quadctl.StatusFlag.NON_FINITE_STATE
    assert f.is_error() and f.guard_acted()
    assert f.names() == ["thrust_saturated", "non_finite_state"]
    assert not quadctl.StatusFlag(0).is_error()
    assert quadctl.STATUS_ERROR_MASK == 0xFFFF0000


def test_step_reports_flags_for_non_finite_input(circle):
    out = quadctl.StateTransformationController().step([math.nan] * 12, circle.sample(0.0))
    assert out.status & quadctl.StatusFlag.NON_FINITE_STATE
    assert out.status.is_error() and out.is_finite()
    # A zero quaternion is an unusable state, not an exception.
    v = quadctl.VehicleState(attitude=[0, 0, 0, 0])
    assert quadctl.GeometricController().step(v, circle.sample(0.0)).status.is_error()


def test_step_output_fields(circle):
    out = quadctl.StateTransformationController().step(
        quadctl.EulerState(position=[0, 1, 0]), circle.sample(0.0)
    )
    assert out.rotor_speed.shape == (4,) and out.achieved_input.shape == (4,)
    assert out.requested_input.shape == (4,) and out.reference_euler.shape == (3,)
    assert out.errors.position.shape == (2,) and out.errors.packed().shape == (12,)
    assert out.commanded_accel.shape == (3,)
    assert set(out.to_dict()) == set(quadctl.ControlOutput._fields)


def test_state_conversions_round_trip():
    x = quadctl.EulerState(euler=[0.1, -0.2, 0.3], euler_rate=[0.2, 0.1, -0.3], velocity=[1, 2, 3])
    v = quadctl.to_vehicle_state(x)
    back = quadctl.to_euler_state(v)
    np.testing.assert_allclose(back.euler, x.euler, atol=1e-14)
    np.testing.assert_allclose(back.euler_rate, x.euler_rate, atol=1e-14)
    rb = quadctl.to_rigid_body_state(x)
    np.testing.assert_allclose(quadctl.to_euler_state(rb).velocity, x.velocity, atol=1e-14)
    q = quadctl.quaternion_from_euler_zyx([0.1, -0.2, 0.3])
    np.testing.assert_allclose(quadctl.euler_zyx_from_quaternion(q), [0.1, -0.2, 0.3], atol=1e-14)
    np.testing.assert_array_equal(quadctl.EulerState.from_array(x.to_array()).to_array(), x.to_array())
    ned = quadctl.to_ned_frd(v)
    np.testing.assert_allclose(quadctl.from_ned_frd(ned).position, v.position, atol=1e-15)


def test_layouts_and_effectiveness():
    p = quadctl.QuadrotorParameters()
    plus = quadctl.plus_layout(p)
    e = plus.effectiveness()
    assert e.shape == (4, 4)
    speeds = np.array([300.0, 310.0, 290.0, 305.0])
    via_layout = plus.rotor_speeds_to_input(speeds)
    via_map = quadctl.rotor_speeds_to_input(p, speeds)
    np.testing.assert_allclose(via_layout.u, via_map.u, rtol=1e-14)
    np.testing.assert_allclose(e @ speeds**2, via_map.u, rtol=1e-14)
    assert via_layout.omega_r == via_map.omega_r
    hexa = quadctl.hexarotor_layout(p)
    assert hexa.effectiveness().shape == (4, 6) and len(hexa.rotor) == 6 == hexa.ROTORS
    assert quadctl.x_layout(p).spin().tolist() == [1.0, 1.0, -1.0, -1.0]
    allocation = hexa.allocator(p.mass * p.gravity).allocate([p.mass * p.gravity, 0, 0, 0])
    assert allocation.speed.shape == (6,) and not allocation.status
    np.testing.assert_allclose(allocation.achieved.u, [p.mass * p.gravity, 0, 0, 0], atol=1e-9)
    command = quadctl.input_to_rotor_speeds(p, [100.0, 0, 0, 0])  # more than the rotors give
    assert command.status & quadctl.StatusFlag.THRUST_SATURATED


def test_plants_derivative_objects_and_arrays():
    p = quadctl.QuadrotorParameters()
    hover = [p.mass * p.gravity, 0.0, 0.0, 0.0]
    for plant, state in (
        (quadctl.PaperModel(p), quadctl.EulerState()),
        (quadctl.RigidBodyModel(p), quadctl.RigidBodyState()),
    ):
        dx = plant.derivative(state, quadctl.PlantInput(u=hover))
        assert type(dx) is type(state)
        np.testing.assert_allclose(dx.to_array(), 0.0, atol=1e-12)  # hover is an equilibrium
        da = plant.derivative(state.to_array(), hover)
        np.testing.assert_array_equal(da, dx.to_array())
        assert plant.in_domain(state)
    wind = quadctl.PlantInput(u=hover, external_force=[0.5, 0, 0])
    assert quadctl.PaperModel(p).derivative(quadctl.EulerState(), wind).velocity[0] == 0.5


def test_trajectory_sampling_scalar_and_vectorised():
    for trajectory in (
        quadctl.AscendingCircle.from_degrees(2160.0),
        quadctl.Hover(position=[1, 2, 3], yaw=0.5),
        quadctl.Lissajous(amplitude=[1, 2, 0.5], frequency=[1, 2, 3], yaw_amplitude=0.3,
                          yaw_frequency=0.7),
    ):
        times = np.linspace(0.0, 20.0, 101)
        batch = trajectory.sample(times)
        assert len(batch) == 101 and batch.position.shape == (101, 3) and batch.yaw.shape == (101,)
        for i in (0, 37, 100):
            one = trajectory.sample(float(times[i]))
            assert batch[i] == one
            np.testing.assert_array_equal(batch.snap[i], one.snap)
        assert trajectory.sample(np.float32(1.0)) == trajectory.sample(1.0)
        assert trajectory.sample(2) == trajectory.sample(2.0)
    circle = quadctl.AscendingCircle.from_degrees(2160.0)
    assert math.isclose(circle.angular_rate, math.radians(2160.0) / 20.0)
    assert circle.sample(0.0).position.tolist() == [0.0, 1.0, 0.0]


def test_paper_scenarios():
    s = quadctl.circle2160()
    assert s.duration == 20.0 and s.control_period == 0.01
    assert s.start.position.tolist() == [0.0, 1.0, 0.0]
    assert s.trajectory == quadctl.AscendingCircle.from_degrees(2160.0)
    assert quadctl.paper_circle(720.0) == quadctl.circle720()


def test_with_errors():
    p = quadctl.QuadrotorParameters()
    e = quadctl.ParameterErrors(mass=0.2, inertia=[0.1, 0.0, -0.1])
    q = quadctl.with_errors(p, e)
    assert q == p.with_errors(e)
    assert math.isclose(q.mass, 1.2) and math.isclose(q.inertia_zz, 0.9 * p.inertia_zz)
    assert q.gravity == p.gravity


def test_controllers_share_one_interface(circle):
    for cls in (
        quadctl.StateTransformationController,
        quadctl.SmallAnglePdController,
        quadctl.StateTransformationSo3Controller,
        quadctl.GeometricController,
    ):
        c = cls()
        assert c.control_period == 0.01 and c.parameters == quadctl.QuadrotorParameters()
        assert isinstance(cls.name, str)
        out = c.step(quadctl.EulerState(position=[0, 1, 0]), circle.sample(0.0))
        assert out.is_finite()
        twin = c.copy()
        assert twin.step([0, 1, 0] + [0] * 9, circle.sample(0.01)) == c.step(
            [0, 1, 0] + [0] * 9, circle.sample(0.01)
        )
    assert quadctl.StateTransformationController.name == "st-backstepping"
    assert quadctl.StateTransformationSo3Controller.attitude_law_name != \
        quadctl.StateTransformationController.attitude_law_name
    flight = quadctl.StateTransformationController(config=quadctl.ControllerConfig.for_flight())
    assert flight.force_estimate.shape == (3,) and flight.thrust_scale_estimate == 1.0
