"""The X frame (frame="x": the controllers' layout mixer with x_layout, the plant's rotors through
the same layout), measured rotor speeds, and simulate()'s firmware output modes, each against an
independent computation: the X layout's effectiveness written out by hand, the C++ library's
figures and the CLI's runs bit for bit (python/tests/cpp/reference_run.cpp), the gyroscopic
term J_r Ω_r (ω × e_z) and the firmware rate loop τ = J K_ω (ω_sp − ω) + ω × J ω in numpy."""

import math

import numpy as np
import pytest

import quadctl
from conftest import controller_of, plant_of, unhex

P = quadctl.QuadrotorParameters()
CIRCLE = quadctl.AscendingCircle.from_degrees(2160.0)
RIGID = quadctl.ControllerConfig(torque_mapping="rigid_body")
WEAK_BATTERY = 0.64  # V / V_ref of test_normalised_motor_output_goes_through_the_escs


def x_effectiveness(p=P):
    """E of the X frame by hand, PX4 numbering in FLU: 1 front right CCW, 2 rear left CCW,
    3 front left CW, 4 rear right CW, at (±l/√2, ±l/√2); column i = (b, y_i b, −x_i b,
    −spin_i d)."""
    a = p.arm_length / math.sqrt(2.0)
    rotors = [(a, -a, 1.0), (-a, a, 1.0), (a, a, -1.0), (-a, -a, -1.0)]
    b, d = p.thrust_factor, p.drag_factor
    return np.array([[b, y * b, -x * b, -s * d] for x, y, s in rotors]).T


def fly(controller, plant=None, **kwargs):
    return quadctl.simulate(plant or quadctl.RigidBodyModel(), controller, CIRCLE, **kwargs)


def test_frame_keyword_and_property():
    for cls in (quadctl.StateTransformationController, quadctl.SmallAnglePdController,
                quadctl.StateTransformationSo3Controller, quadctl.GeometricController):
        plus, x = cls(), cls(frame="x")
        assert plus.frame == quadctl.QuadrotorFrame.PLUS and x.frame == quadctl.QuadrotorFrame.X
        assert cls(frame=quadctl.QuadrotorFrame.X).frame == quadctl.QuadrotorFrame.X
        assert x.copy().frame == quadctl.QuadrotorFrame.X
        assert repr(x).endswith("frame='x')") and repr(plus).endswith("frame='plus')")
    assert quadctl.quadrotor_layout(P, "x") == quadctl.x_layout(P)
    assert quadctl.quadrotor_layout(P) == quadctl.plus_layout(P)
    np.testing.assert_allclose(quadctl.x_layout(P).effectiveness(), x_effectiveness(), rtol=1e-15)


def test_x_frame_flies_circle2160_as_the_cpp_library():
    """tests/unit/test_rotor_mixer.cpp: the state transformation with the rigid-body torque
    mapping on the rigid body, X mixer on an X plant, 0.1110 mm; geometric on X 0.1298 mm."""
    x = fly(quadctl.StateTransformationController(config=RIGID, frame="x"), record=True)
    plus = fly(quadctl.StateTransformationController(config=RIGID), record=["rotor_speed"])
    geo = fly(quadctl.GeometricController(frame="x"), record=False)
    for run in (x, plus, geo):
        assert run.status == quadctl.SimulationStatus.COMPLETED
    assert x.summary.error_steps == 0
    assert round(x.summary.steady_rms_error_m * 1e3, 4) == 0.1110
    assert round(geo.summary.steady_rms_error_m * 1e3, 4) == 0.1298
    assert x.summary.steady_rms_error_m <= 0.5e-3 and geo.summary.steady_rms_error_m <= 0.5e-3
    assert x.summary.steady_rms_error_m == pytest.approx(plus.summary.steady_rms_error_m, rel=0.05)
    # The X controller's rotor speeds are the X layout's: E_X Ω² is the wrench it reports.
    e = x_effectiveness()
    np.testing.assert_allclose(x.achieved_input, (x.rotor_speed**2) @ e.T, rtol=1e-12,
                               atol=1e-12)
    np.testing.assert_array_equal(x.applied_rotor_speed, x.rotor_speed)
    assert np.abs(x.rotor_speed - plus.rotor_speed).max() > 1.0  # other rotors, other speeds


@pytest.mark.parametrize(
    "controller,model,layout,output",
    [
        ("st-backstepping", "rigid-body", "x", "rotor-speeds"),
        ("geometric", "rigid-body", "x", "rotor-speeds"),
        ("saa-pd", "paper", "x", "rotor-speeds"),
        ("st-backstepping", "rigid-body", "x", "wrench"),
        ("st-so3", "rigid-body", "x", "rates"),
        ("st-backstepping", "paper", "plus", "rates"),
        ("geometric", "rigid-body", "plus", "wrench"),
        ("st-backstepping", "rigid-body", "x", "attitude"),
        ("geometric", "rigid-body", "x", "normalised-motors"),
    ],
)
def test_frames_and_outputs_equal_the_cli_bit_for_bit(reference_run, controller, model, layout,
                                                      output):
    cpp = reference_run("metrics", controller, model, 2160, layout, output)
    run = quadctl.simulate(plant_of(model), controller_of(controller, model, frame=layout), CIRCLE,
                           record=False, output=output)
    assert cpp["status"] == "completed" and run.completed
    assert run.periods_run == cpp["periods"]
    for name in ("rms_error_m", "steady_rms_error_m", "max_error_m", "final_error_m",
                 "max_tilt_deg", "max_thrust_N", "min_thrust_N"):
        assert getattr(run.summary, name) == unhex(cpp[name]), name
    for name in ("guarded_steps", "error_steps", "samples"):
        assert getattr(run.summary, name) == cpp[name], name


def test_plant_frame_is_the_controllers_and_must_agree():
    c = quadctl.StateTransformationController(config=RIGID, frame="x")
    default = fly(c, record=False)
    explicit = fly(c, record=False, config=quadctl.SimulationConfig(rotor_frame="x"))
    assert default.summary == explicit.summary
    with pytest.raises(ValueError, match=r"^config\.rotor_frame: QuadrotorFrame\.PLUS differs from "
                                         r"the controller's frame QuadrotorFrame\.X"):
        fly(c, config=quadctl.SimulationConfig())
    with pytest.raises(ValueError, match=r"^config\.rotor_frame: QuadrotorFrame\.X differs"):
        fly(quadctl.GeometricController(), config={"rotor_frame": "x"})
    with pytest.raises(quadctl.ConfigurationError) as e:
        quadctl.SimulationConfig(rotor_frame=7).validate()
    assert e.value.field == "rotor_frame"
    with pytest.raises(ValueError, match=r"^SimulationConfig\.rotor_frame: 'hexa' is not one of"):
        quadctl.SimulationConfig(rotor_frame="hexa")


def test_frame_argument_errors():
    with pytest.raises(ValueError, match=r"^frame: 'h' is not one of PLUS, X"):
        quadctl.StateTransformationController(frame="h")
    with pytest.raises(ValueError, match=r"^frame: 2 is not a QuadrotorFrame"):
        quadctl.GeometricController(frame=2)
    with pytest.raises(TypeError, match=r"^frame: expected QuadrotorFrame"):
        quadctl.SmallAnglePdController(frame=None)
    with pytest.raises(TypeError):
        quadctl.StateTransformationController(None, None, "x")  # frame is keyword-only
    with pytest.raises(ValueError, match=r"^frame: 'y' is not one of PLUS, X"):
        quadctl.quadrotor_layout(P, "y")


def test_measured_rotor_speed_feeds_the_gyroscopic_term():
    """The geometric moment holds ω × (J ω + J_r Ω_r e_z): between Ω_r = 0 (a fresh controller)
    and measured speeds it changes by J_r Ω_r (ω_y, −ω_x, 0), Ω_r = Ω1 + Ω2 − Ω3 − Ω4 on X."""
    x = quadctl.EulerState(euler=[0.05, -0.03, 0.2], euler_rate=[0.4, -0.7, 0.1])
    ref = quadctl.TrajectorySample(position=[0.01, 0.0, 0.0])
    fresh = quadctl.GeometricController(frame="x")
    a = fresh.copy().step(x, ref)
    c = fresh.copy()
    assert c.set_measured_rotor_speed([500, 510, 480, 470]) == quadctl.StatusFlag(0)
    b = c.step(x, ref)
    assert not a.status and not b.status
    phi, theta, _ = x.euler
    dphi, dtheta, dpsi = x.euler_rate
    omega = np.array([dphi - math.sin(theta) * dpsi,
                      math.cos(phi) * dtheta + math.sin(phi) * math.cos(theta) * dpsi,
                      -math.sin(phi) * dtheta + math.cos(phi) * math.cos(theta) * dpsi])
    omega_r = 500 + 510 - 480 - 470
    expected = P.rotor_inertia * omega_r * np.array([omega[1], -omega[0], 0.0])
    np.testing.assert_allclose(b.requested_input[1:] - a.requested_input[1:], expected, rtol=0,
                               atol=1e-12)
    assert np.linalg.norm(expected) > 1e-3
    # Bad measurements are refused (the status says why) and change nothing.
    d = fresh.copy()
    flags = quadctl.StatusFlag
    assert d.set_measured_rotor_speed([500, math.nan, 480, 470]) == flags.NON_FINITE_STATE
    assert d.set_measured_rotor_speed([500, -1, 480, 470]) == flags.INVALID_CONFIGURATION
    np.testing.assert_array_equal(d.step(x, ref).requested_input, a.requested_input)
    with pytest.raises(ValueError, match=r"^speed: expected shape \(4,\)"):
        d.set_measured_rotor_speed([500, 510, 480])
    # The cascades take them too ("+" spins: Ω_r = −Ω1 + Ω2 − Ω3 + Ω4).
    s0 = quadctl.StateTransformationController(config=RIGID)
    s1 = quadctl.StateTransformationController(config=RIGID)
    assert s1.set_measured_rotor_speed([450, 520, 480, 530]) == quadctl.StatusFlag(0)
    assert np.linalg.norm(s1.step(x, ref).requested_input - s0.step(x, ref).requested_input) > 1e-4


@pytest.mark.parametrize("frame", ["plus", "x"])
@pytest.mark.parametrize("output", ["rotor-speeds", "wrench", "rates", "attitude",
                                    "normalised-motors"])
def test_every_output_mode_flies_circle2160(frame, output):
    """tests/unit/test_output_modes.cpp: 0.111 mm (state transformation) without a rate loop,
    3.59 mm with it (its lag 1/K_ω, K_ω = 40/s), on both frames."""
    rate_loop = output in ("rates", "attitude")
    run = fly(quadctl.StateTransformationController(config=RIGID, frame=frame), record=False,
              output=output)
    assert run.completed and run.summary.error_steps == 0
    e = run.summary.steady_rms_error_m
    if output == "rates":
        assert round(e * 1e3, 2) == 3.59
    if not rate_loop:
        assert round(e * 1e3, 3) == 0.111
    assert e < (6e-3 if rate_loop else 0.5e-3)
    assert fly(quadctl.GeometricController(frame=frame), record=False,
               output=output).summary.steady_rms_error_m < (6e-3 if rate_loop else 0.5e-3)


def test_rate_output_is_the_firmware_rate_loop_on_the_setpoint():
    """The first period at rest (ω = 0): the firmware asks τ = J K_ω ω_sp for the controller's
    rate setpoint ω_sp, with its thrust; the channels hold that wrench and its rotor speeds."""
    gain = np.array([40.0, 30.0, 20.0])
    c = quadctl.StateTransformationController(config=RIGID, frame="x")
    run = fly(c, output="rates", rate_gain=gain, duration=0.05)
    start = quadctl.EulerState(position=CIRCLE.sample(0.0).position)
    out = quadctl.StateTransformationController(config=RIGID, frame="x").step(start,
                                                                              CIRCLE.sample(0.0))
    sp = quadctl.rate_setpoint_from_euler_backstepping(RIGID.gains, start, out)
    j = np.array([P.inertia_xx, P.inertia_yy, P.inertia_zz])
    np.testing.assert_allclose(run.requested_input[0], [sp.thrust, *(j * gain * sp.body_rate)],
                               rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(run.achieved_input[0], run.rotor_speed[0] ** 2 @ x_effectiveness().T,
                               rtol=1e-12)
    # The attitude-independent parts are the controller's own.
    np.testing.assert_array_equal(run.reference_euler[0], out.reference_euler)


def test_attitude_output_is_an_attitude_loop_on_the_attitude_setpoint():
    """The first period, level at rest (R = I, ω = 0): ω_sp = R_d Ω_d − K e_R with e_R = ½
    vee(R_dᵀ − R_d), R_d of the attitude setpoint's quaternion, K = (k7, k9, k11); the firmware
    then asks τ = J K_ω ω_sp."""
    c = quadctl.StateTransformationController(config=RIGID, frame="x")
    run = fly(c, output="attitude", duration=0.05)
    start = quadctl.EulerState(position=CIRCLE.sample(0.0).position)
    out = quadctl.StateTransformationController(config=RIGID, frame="x").step(start,
                                                                              CIRCLE.sample(0.0))
    sp = quadctl.attitude_setpoint(out)
    w, qx, qy, qz = sp.attitude
    rd = np.array([[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - w * qz), 2 * (qx * qz + w * qy)],
                   [2 * (qx * qy + w * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - w * qx)],
                   [2 * (qx * qz - w * qy), 2 * (qy * qz + w * qx), 1 - 2 * (qx * qx + qy * qy)]])
    s_r = 0.5 * (rd.T - rd)
    e_r = np.array([s_r[2, 1], s_r[0, 2], s_r[1, 0]])
    g = RIGID.gains
    omega_sp = rd @ sp.body_rate - np.array([g.k7, g.k9, g.k11]) * e_r
    j = np.array([P.inertia_xx, P.inertia_yy, P.inertia_zz])
    np.testing.assert_allclose(run.requested_input[0], [sp.thrust, *(j * 40.0 * omega_sp)],
                               rtol=1e-12, atol=1e-15)


def test_normalised_motor_output_goes_through_the_escs():
    """The ESCs turn the commands back into thrust with the same curve: a full battery (or none)
    flies the controller's own speeds, to rounding; a weak one caps every rotor at
    Ω_max V/V_ref (k = 1: speed linear in the command, T_max(V) ∝ V²) and says so."""
    c = quadctl.StateTransformationController(config=RIGID, frame="x")
    speeds = fly(c, record=["rotor_speed"])
    escs = fly(c, output="normalised-motors", record=["rotor_speed", "step_status"])
    np.testing.assert_allclose(escs.rotor_speed, speeds.rotor_speed, rtol=1e-12)
    assert not np.any(escs.step_status & int(quadctl.StatusFlag.THRUST_SATURATED))
    curve = quadctl.ThrustCurve.for_parameters(P)
    curve.reference_voltage = 16.8
    full = fly(c, output="normalised-motors", thrust_curve=curve, battery_voltage=16.8,
               record=False)
    assert full.summary == escs.summary
    weak = 16.8 * WEAK_BATTERY
    low = fly(c, output="normalised-motors", thrust_curve=curve, battery_voltage=weak,
              record=["rotor_speed", "step_status"])
    assert low.completed
    assert low.rotor_speed.max() <= P.max_rotor_speed * WEAK_BATTERY * (1 + 1e-12)
    saturated = (low.step_status & int(quadctl.StatusFlag.THRUST_SATURATED)) != 0
    assert saturated.any() and not saturated.all()


def test_wrench_output_is_mixed_for_the_frame():
    run = fly(quadctl.GeometricController(frame="x"), output="wrench", duration=2.0)
    np.testing.assert_allclose(run.achieved_input, (run.rotor_speed**2) @ x_effectiveness().T,
                               rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(run.achieved_input, run.requested_input, rtol=1e-9, atol=1e-9)


def test_output_stage_keeps_the_controllers_state():
    """With reset=False the next run starts from where the last one left the controller, also
    when the firmware stage flew a copy of it (the command filter's state here)."""
    c = quadctl.StateTransformationController(config={"derivatives": "command_filter"}, frame="x")
    plant = quadctl.PaperModel()
    first = fly(c, plant, output="wrench", record=["reference_euler"])
    again = fly(c, plant, output="wrench", record=["reference_euler"])
    np.testing.assert_array_equal(first.reference_euler, again.reference_euler)
    carried = fly(c, plant, output="wrench", record=["reference_euler"], reset=False)
    assert not np.array_equal(carried.reference_euler[0], first.reference_euler[0])


def test_output_argument_errors():
    c = quadctl.StateTransformationController()
    with pytest.raises(ValueError, match=r"^output: 'speeds' is not one of rotor-speeds, wrench, "
                                         r"rates"):
        fly(c, output="speeds")
    with pytest.raises(ValueError, match=r"^output: 9 is not one of"):
        fly(c, output=9)
    with pytest.raises(ValueError, match=r"^rate_gain: must be positive and finite on every axis"):
        fly(c, output="rates", rate_gain=[40.0, 0.0, 40.0])
    with pytest.raises(ValueError, match=r"^rate_gain: expected shape \(3,\)"):
        fly(c, output="rates", rate_gain=[40.0, 40.0])
    with pytest.raises(TypeError, match=r'^rate_gain: applies only to output="rates" or '
                                        r'"attitude" \(got output="wrench"\)'):
        fly(c, output="wrench", rate_gain=40.0)
    curve = quadctl.ThrustCurve(max_rotor_thrust=8.0, reference_voltage=16.8)
    with pytest.raises(TypeError, match=r'^thrust_curve: applies only to output="normalised-'):
        fly(c, output="rates", thrust_curve=curve)
    with pytest.raises(TypeError, match=r'^battery_voltage: applies only to output="normalised-'):
        fly(c, battery_voltage=12.0)
    with pytest.raises(TypeError, match=r"^battery_voltage: required: thrust_curve compensates"):
        fly(c, output="normalised-motors", thrust_curve=curve)
    with pytest.raises(ValueError, match=r"^battery_voltage: must be positive and finite"):
        fly(c, output="normalised-motors", thrust_curve=curve, battery_voltage=-1.0)
    with pytest.raises(ValueError, match=r"^thrust_curve\.max_rotor_thrust: must be positive"):
        fly(c, output="normalised-motors", thrust_curve={"reference_voltage": 12.0},
            battery_voltage=12.0)
    assert fly(c, output=quadctl.OutputMode.BODY_RATES, duration=0.1, record=False).completed
    assert fly(c, output="body_rates", duration=0.1, record=False).completed


def test_monte_carlo_flies_the_controllers_frame():
    c = quadctl.StateTransformationController(config=RIGID, frame="x")
    mc = quadctl.monte_carlo(2, 3, plant=quadctl.RigidBodyModel(), controller=c, trajectory=CIRCLE)
    run = fly(c, record=False)
    assert list(mc.status) == [int(quadctl.SimulationStatus.COMPLETED)] * 2
    assert mc.steady_rms_error_m[0] == run.summary.steady_rms_error_m
