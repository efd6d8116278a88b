"""Bad arguments raise clear exceptions that name the argument or the field."""

import math

import pytest

import quadctl


@pytest.fixture
def controller():
    return quadctl.StateTransformationController()


@pytest.fixture
def ref():
    return quadctl.AscendingCircle.from_degrees(2160.0).sample(0.0)


@pytest.mark.parametrize("bad", [[1.0, 2.0, 3.0], [0.0] * 11, [[0.0] * 12], [0.0] * 14])
def test_step_state_of_wrong_shape(controller, ref, bad):
    with pytest.raises(ValueError, match=r"^state: expected .*got shape"):
        controller.step(bad, ref)


@pytest.mark.parametrize("bad", ["position", None, {"position": [0, 0, 0]}, object()])
def test_step_state_of_wrong_type(controller, ref, bad):
    with pytest.raises(TypeError, match=r"^state: expected"):
        controller.step(bad, ref)


def test_step_reference_and_out_errors(controller):
    x = quadctl.EulerState()
    with pytest.raises(ValueError, match=r"^reference: expected .*\(18,\).*got shape \(5,\)"):
        controller.step(x, [0.0] * 5)
    with pytest.raises(TypeError, match=r"^reference: expected"):
        controller.step(x, "hover")
    with pytest.raises(TypeError, match=r"^out: expected a ControlOutput"):
        controller.step(x, [0, 0, 1], out=[])


def test_field_of_wrong_shape_or_type():
    with pytest.raises(ValueError, match=r"^AscendingCircle\.center: expected shape \(3,\)"):
        quadctl.AscendingCircle(center=[1.0, 2.0])
    with pytest.raises(TypeError, match=r"^QuadrotorParameters\.mass: expected a number, got str"):
        quadctl.QuadrotorParameters(mass="1 kg")
    with pytest.raises(TypeError, match=r"^ControllerConfig\.gains\.k1: expected a number"):
        quadctl.ControllerConfig(gains={"k1": None})
    with pytest.raises(TypeError, match=r"unexpected keyword argument 'mas'"):
        quadctl.QuadrotorParameters(mas=1.0)
    with pytest.raises(ValueError, match=r"^ControllerConfig\.derivatives: 'exact' is not one of"):
        quadctl.ControllerConfig(derivatives="exact")
    with pytest.raises(TypeError, match=r"^FaultConfig\.latency_periods: expected an integer"):
        quadctl.FaultConfig(latency_periods=1.5)
    with pytest.raises(ValueError, match=r"^SensorNoise\.seed: -1 is out of range"):
        quadctl.SensorNoise(seed=-1)
    c = quadctl.ControllerConfig()
    with pytest.raises(TypeError, match=r"^BacksteppingGains\.k2: expected a number"):
        c.gains.k2 = "fast"


@pytest.mark.parametrize(
    "config,field",
    [
        (dict(gains={"k1": -1.0}), "gains.k1"),
        (dict(gains={"k10": math.inf}), "gains.k10"),
        (dict(pd={"kd": 0.0}), "pd.kd"),
        (dict(limits={"max_reference_tilt": 2.0}), "limits.max_reference_tilt"),
        (dict(control_period=-0.01), "control_period"),
        (dict(estimation={"integral_gain": -1.0}), "estimation.integral_gain"),
        (dict(derivatives=17), "derivatives"),
    ],
)
def test_invalid_config_names_the_field(config, field):
    c = quadctl.ControllerConfig(**config)
    with pytest.raises(quadctl.ConfigurationError) as e:
        c.validate()
    assert isinstance(e.value, ValueError)
    assert e.value.field == field and e.value.owner == "ControllerConfig"
    assert str(e.value).startswith(f"ControllerConfig.{field}: ")
    with pytest.raises(ValueError, match=rf"^config\.{field}: "):
        quadctl.StateTransformationController(config=c)
    with pytest.raises(ValueError, match=rf"^config\.{field}: "):
        quadctl.SmallAnglePdController(config=config)


def test_invalid_parameters_name_the_field():
    with pytest.raises(ValueError, match=r"^parameters\.mass: must be positive.*\(got -1\.0\)"):
        quadctl.StateTransformationController(quadctl.QuadrotorParameters(mass=-1.0))
    with pytest.raises(ValueError, match=r"^QuadrotorParameters\.max_rotor_speed: "):
        quadctl.QuadrotorParameters(max_rotor_speed=10.0).validate()
    with pytest.raises(ValueError, match=r"^parameters\.inertia_xx: "):
        quadctl.RigidBodyModel({"inertia_xx": 0.0})
    with pytest.raises(ValueError, match=r"^config\.gains\.position_kp: "):
        quadctl.GeometricController(config={"gains": {"position_kp": [1, -1, 1]}})
    with pytest.raises(ValueError, match=r"^config\.limits\.min_collective_acceleration: exceeds"):
        quadctl.GeometricController(config={"limits": {"min_collective_acceleration": 1e3}})
    with pytest.raises(ValueError, match=r"^errors\.mass: "):
        quadctl.with_errors(quadctl.QuadrotorParameters(), {"mass": -1.5})


@pytest.mark.parametrize(
    "kwargs,message",
    [
        (dict(duration=-1.0), r"^duration: must be positive and finite \(got -1\.0\)"),
        (dict(duration=math.nan), r"^duration: must be positive and finite"),
        (dict(substeps=0), r"^substeps: must be at least 1"),
        (dict(duration=0.001), r"^control_period: must not exceed duration"),
        (dict(control_period=0.02), r"^control_period: 0\.02 differs from the controller's"),
        (dict(config={"duration": -2.0}), r"^config\.duration: must be positive"),
        (dict(faults={"sensor": {"position_sigma": [0, -1, 0]}}),
         r"^faults\.sensor\.position_sigma: must be finite and non-negative"),
        (dict(faults={"latency_periods": 40}), r"^faults\.latency_periods: must lie in"),
        (dict(faults={"disturbance": {"gust_peak_force": [1, 0, 0]}}),
         r"^faults\.disturbance\.gust_duration: must be positive when a gust is set"),
        (dict(record=["position", "speed"]), r"^record: unknown channel 'speed'"),
        (dict(start=[0.0] * 5), r"^start: expected"),
    ],
)
def test_simulate_value_errors(kwargs, message):
    with pytest.raises(ValueError, match=message):
        quadctl.simulate(quadctl.PaperModel(), quadctl.StateTransformationController(),
                         quadctl.Hover(), **kwargs)


def test_simulate_type_errors():
    plant, controller, hover = quadctl.PaperModel(), quadctl.GeometricController(), quadctl.Hover()
    with pytest.raises(TypeError, match=r"^plant: expected PaperModel or RigidBodyModel, got int"):
        quadctl.simulate(1, controller, hover)
    with pytest.raises(TypeError, match=r"^controller: expected .*got quadctl\.PaperModel"):
        quadctl.simulate(plant, plant, hover)
    with pytest.raises(TypeError, match=r"^trajectory: expected AscendingCircle, Hover or Lissajous"):
        quadctl.simulate(plant, controller, lambda t: t)
    with pytest.raises(TypeError, match=r"^config: give either config or duration"):
        quadctl.simulate(plant, controller, hover, duration=1.0, config=quadctl.SimulationConfig())
    with pytest.raises(TypeError, match=r"^substeps: expected an integer"):
        quadctl.simulate(plant, controller, hover, substeps=2.5)
    with pytest.raises(TypeError, match=r"^record: expected a bool or a sequence"):
        quadctl.simulate(plant, controller, hover, record=3)
    with pytest.raises(TypeError, match=r"^faults: expected FaultConfig or a dict"):
        quadctl.simulate(plant, controller, hover, faults=[1, 2])


def test_monte_carlo_errors():
    args = dict(plant=quadctl.RigidBodyModel(), controller=quadctl.GeometricController(),
                trajectory=quadctl.Hover())
    with pytest.raises(ValueError, match=r"^runs: must be at least 1"):
        quadctl.monte_carlo(0, 1, **args)
    with pytest.raises(ValueError, match=r"^mass_error: the range \[-1\.0, 1\.0\] must .*within"):
        quadctl.monte_carlo(2, 1, mass_error=1.0, **args)
    with pytest.raises(ValueError, match=r"^wind: expected shape \(2,\)"):
        quadctl.monte_carlo(2, 1, wind=[1, 2, 3], **args)
    with pytest.raises(ValueError, match=r"^latency: the range must have integer bounds"):
        quadctl.monte_carlo(2, 1, latency=1.5, **args)
    with pytest.raises(ValueError, match=r"^rotor_lag: the range \[0\.2, 0\.1\] must be ordered"):
        quadctl.monte_carlo(2, 1, rotor_lag=(0.2, 0.1), **args)
    with pytest.raises(ValueError, match=r"^duration: must be positive"):
        quadctl.monte_carlo(2, 1, duration=-1, **args)
    with pytest.raises(TypeError):
        quadctl.monte_carlo(2, 1)  # plant, controller, trajectory are required


def test_trajectory_and_plant_argument_errors():
    circle = quadctl.AscendingCircle()
    with pytest.raises(ValueError, match=r"^t: expected a float or a 1-D array of times"):
        circle.sample([[0.0, 1.0]])
    with pytest.raises(TypeError, match=r"^t: expected"):
        circle.sample("now")
    with pytest.raises(ValueError, match=r"^state: expected a RigidBodyState or shape \(12,\)"):
        quadctl.RigidBodyModel().derivative([0.0] * 13, [0.0] * 4)
    with pytest.raises(ValueError, match=r"^input: expected a PlantInput, shape \(4,\)"):
        quadctl.PaperModel().derivative(quadctl.EulerState(), [0.0] * 3)
    with pytest.raises(ValueError, match=r"^speed: expected shape \(6,\)"):
        quadctl.hexarotor_layout().rotor_speeds_to_input([1.0] * 4)
    with pytest.raises(ValueError, match=r"^QuadRotorLayout\.rotor: expected 4 items, got 3"):
        quadctl.QuadRotorLayout(rotor=[quadctl.RotorGeometry()] * 3)
    with pytest.raises(ValueError, match=r"^QuadRotorLayout\.rotor\.thrust_factor: "):
        quadctl.QuadRotorLayout().validate()
    with pytest.raises(ValueError, match=r"^q: zero or not finite"):
        quadctl.euler_zyx_from_quaternion([0, 0, 0, 0])
