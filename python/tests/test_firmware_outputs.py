"""The outputs firmware takes besides rotor speeds, each against an independent computation in
numpy: the rate and attitude setpoints of a step (control/output/setpoints.hpp) and the ESC's
normalised motor commands (vehicle/thrust_curve.hpp)."""

import math

import numpy as np
import pytest

import quadctl

# ------------------------------------------------------------------------------------------------
# Rotations, written out here (ZYX Euler angles, body FLU → world ENU).
# ------------------------------------------------------------------------------------------------


def rot(euler):
    """R = Rz(ψ) Ry(θ) Rx(φ)."""
    (cf, sf), (ct, st), (cp, sp) = ((math.cos(a), math.sin(a)) for a in euler)
    rx = np.array([[1, 0, 0], [0, cf, -sf], [0, sf, cf]])
    ry = np.array([[ct, 0, st], [0, 1, 0], [-st, 0, ct]])
    rz = np.array([[cp, -sp, 0], [sp, cp, 0], [0, 0, 1]])
    return rz @ ry @ rx


def body_rate_of(euler, euler_rate):
    """ω = W(Θ) Θ̇: p = φ̇ − sθ ψ̇, q = cφ θ̇ + sφ cθ ψ̇, r = −sφ θ̇ + cφ cθ ψ̇."""
    phi, theta, _ = euler
    w = np.array([[1, 0, -math.sin(theta)],
                  [0, math.cos(phi), math.sin(phi) * math.cos(theta)],
                  [0, -math.sin(phi), math.cos(phi) * math.cos(theta)]])
    return w @ np.asarray(euler_rate)


def vee(s):
    return np.array([s[2, 1], s[0, 2], s[1, 0]])


def rot_of_quaternion(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _tilted_step():
    """A step off the circle2160 reference: tilted, moving, turning."""
    controller = quadctl.StateTransformationController()
    x = quadctl.EulerState(position=[0.1, 0.9, 0.05], velocity=[0.4, -0.2, 0.1],
                           euler=[0.2, -0.15, 0.4], euler_rate=[0.3, -0.2, 0.1])
    ref = quadctl.AscendingCircle.from_degrees(2160.0).sample(1.3)
    return controller, x, controller.step(x, ref)


# ------------------------------------------------------------------------------------------------
# Rate and attitude setpoints.
# ------------------------------------------------------------------------------------------------


def test_rate_setpoint_at_rest_with_a_pure_roll_error_is_minus_k7_e():
    g = quadctl.BacksteppingGains()
    e = 0.1
    # A hand-made step output: only a roll error, no reference rate.
    out = quadctl.ControlOutput(requested_input=[5.0, 0, 0, 0], errors={"attitude": [e, 0, 0]})
    sp = quadctl.rate_setpoint_from_euler_backstepping(g, quadctl.EulerState(), out)
    assert isinstance(sp, quadctl.RateSetpoint)
    assert sp.thrust == 5.0
    np.testing.assert_allclose(sp.body_rate, [-g.k7 * e, 0.0, 0.0], rtol=0, atol=1e-15)
    # A real step: at rest, rolled by e, over the hover point it holds, without reference
    # derivatives: the step's attitude error is that roll alone, and the setpoint rolls back at
    # k7 e (W(Θ) maps φ̇ to p unchanged).
    controller = quadctl.StateTransformationController(config={"derivatives": "none"})
    x = quadctl.EulerState(position=[0.0, 0.0, 1.0], euler=[e, 0.0, 0.0])
    out = controller.step(x, quadctl.Hover(position=[0.0, 0.0, 1.0]).sample(0.0))
    np.testing.assert_allclose(out.errors.attitude, [e, 0, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(out.reference_euler_rate, [0, 0, 0], rtol=0, atol=1e-12)
    sp = quadctl.rate_setpoint_from_euler_backstepping(controller.config.gains, x, out)
    np.testing.assert_allclose(sp.body_rate, [-g.k7 * e, 0.0, 0.0], rtol=0, atol=1e-12)
    assert sp.thrust == out.requested_input[0]


def test_rate_setpoint_of_euler_backstepping_in_general():
    controller, x, out = _tilted_step()
    g = controller.config.gains
    k = np.array([g.k7, g.k9, g.k11])
    expected = body_rate_of(x.euler, out.reference_euler_rate - k * out.errors.attitude)
    for state in (x, x.to_array(), quadctl.to_vehicle_state(x)):
        sp = quadctl.rate_setpoint_from_euler_backstepping(g.to_dict(), state, out)
        np.testing.assert_allclose(sp.body_rate, expected, rtol=1e-12, atol=1e-14)


def test_rate_setpoint_from_reference_attitude():
    _, x, out = _tilted_step()
    k = np.array([12.0, 11.0, 10.0])
    r, rd = rot(x.euler), rot(out.reference_euler)
    omega_d = body_rate_of(out.reference_euler, out.reference_euler_rate)
    e_r = 0.5 * vee(rd.T @ r - r.T @ rd)
    expected = r.T @ rd @ omega_d - k * e_r
    sp = quadctl.rate_setpoint_from_reference_attitude(k, x, out)
    np.testing.assert_allclose(sp.body_rate, expected, rtol=1e-12, atol=1e-14)
    assert sp.thrust == out.requested_input[0]
    # On the reference attitude e_R = 0: the reference's own body rate, whatever the gain.
    on = quadctl.EulerState(euler=out.reference_euler)
    sp = quadctl.rate_setpoint_from_reference_attitude(3.0, on, out)
    np.testing.assert_allclose(sp.body_rate, omega_d, rtol=1e-12, atol=1e-14)


def test_attitude_setpoint():
    _, _, out = _tilted_step()
    sp = quadctl.attitude_setpoint(out)
    assert isinstance(sp, quadctl.AttitudeSetpoint)
    assert math.isclose(np.linalg.norm(sp.attitude), 1.0, abs_tol=1e-15)
    np.testing.assert_allclose(rot_of_quaternion(sp.attitude), rot(out.reference_euler),
                               rtol=0, atol=1e-14)
    assert sp.thrust == out.requested_input[0]
    np.testing.assert_allclose(sp.body_rate,
                               body_rate_of(out.reference_euler, out.reference_euler_rate),
                               rtol=1e-12, atol=1e-14)


def test_setpoint_argument_errors():
    out = quadctl.ControlOutput()
    with pytest.raises(ValueError, match=r"^attitude_gain: expected shape \(3,\)"):
        quadctl.rate_setpoint_from_reference_attitude([1.0, 2.0], quadctl.EulerState(), out)
    with pytest.raises(TypeError, match=r"^out: expected ControlOutput"):
        quadctl.attitude_setpoint([0.0] * 4)
    with pytest.raises(ValueError, match=r"^state: expected"):
        quadctl.rate_setpoint_from_euler_backstepping(quadctl.BacksteppingGains(), [0.0] * 3, out)
    with pytest.raises(TypeError, match=r"^gains\.k7: expected a number"):
        quadctl.rate_setpoint_from_euler_backstepping({"k7": "fast"}, quadctl.EulerState(), out)


# ------------------------------------------------------------------------------------------------
# Thrust curve.
# ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("k", [0.0, 0.3, 0.7, 1.0])
def test_commands_invert_the_blended_model(k):
    curve = quadctl.ThrustCurve(thrust_model_factor=k, max_rotor_thrust=7.5)
    thrust = np.array([0.0, 0.75, 3.75, 7.5])
    cmd = quadctl.normalised_motor_commands(curve, thrust)
    assert isinstance(cmd, quadctl.QuadMotorCommands) and not cmd.clamped
    u = cmd.command
    assert np.all((u >= 0) & (u <= 1))
    np.testing.assert_allclose((1 - k) * u + k * u**2, thrust / 7.5, rtol=0, atol=4e-16)
    # The method gives the same.
    np.testing.assert_array_equal(curve.normalised_motor_commands(thrust).command, u)


def test_battery_compensation_and_six_rotors():
    k, t_max, v_ref, v = 0.4, 8.0, 16.8, 14.0
    curve = quadctl.ThrustCurve(thrust_model_factor=k, max_rotor_thrust=t_max,
                                reference_voltage=v_ref)
    thrust = np.array([0.5, 1.0, 2.0, 3.0, 4.0, 5.0])
    cmd = curve.normalised_motor_commands(thrust, voltage=v)
    assert isinstance(cmd, quadctl.HexMotorCommands) and not cmd.clamped
    u = cmd.command
    # T_max(V) = T_max,ref (V / V_ref)²: a lower voltage asks a larger command.
    np.testing.assert_allclose((1 - k) * u + k * u**2, thrust / (t_max * (v / v_ref) ** 2),
                               rtol=1e-15, atol=4e-16)
    full = curve.normalised_motor_commands(thrust, voltage=v_ref).command
    assert np.all(u > full)
    # A voltage that cannot be used: the uncompensated commands, flagged.
    for bad in (0.0, -3.0, math.nan):
        cmd = curve.normalised_motor_commands(thrust, voltage=bad)
        assert cmd.clamped
        np.testing.assert_array_equal(cmd.command, full)


def test_speed_linear_curve_of_the_parameters():
    p = quadctl.QuadrotorParameters()
    curve = quadctl.ThrustCurve.for_parameters(p)
    assert curve.thrust_model_factor == 1.0 and curve.reference_voltage == 0.0
    assert curve.max_rotor_thrust == pytest.approx(p.thrust_factor * p.max_rotor_speed**2)
    speed = np.array([0.0, 0.25, 0.6, 1.0]) * p.max_rotor_speed
    # k = 1: u = Ω / Ω_max.
    cmd = quadctl.normalised_motor_commands_for_speeds(curve, p, speed)
    np.testing.assert_allclose(cmd.command, speed / p.max_rotor_speed, rtol=1e-15, atol=1e-16)
    assert not cmd.clamped
    np.testing.assert_array_equal(curve.normalised_motor_commands_for_speeds(p, speed).command,
                                  cmd.command)


def test_demands_outside_the_range_are_clamped_and_reported():
    curve = quadctl.ThrustCurve(thrust_model_factor=0.5, max_rotor_thrust=2.0)
    cmd = curve.normalised_motor_commands([1.0, 2.5, -0.1, math.nan])
    assert cmd.clamped
    assert cmd.command[1] == 1.0 and cmd.command[2] == 0.0 and cmd.command[3] == 0.0
    assert 0.0 < cmd.command[0] < 1.0
    assert not curve.normalised_motor_commands([1.0, 2.0, 0.0, 0.5]).clamped


@pytest.mark.parametrize(
    "fields,field",
    [
        (dict(thrust_model_factor=1.5, max_rotor_thrust=1.0), "thrust_model_factor"),
        (dict(thrust_model_factor=-0.1, max_rotor_thrust=1.0), "thrust_model_factor"),
        (dict(), "max_rotor_thrust"),  # the default 0: no curve
        (dict(max_rotor_thrust=math.inf), "max_rotor_thrust"),
        (dict(max_rotor_thrust=1.0, reference_voltage=-12.0), "reference_voltage"),
    ],
)
def test_invalid_curve_names_the_field(fields, field):
    curve = quadctl.ThrustCurve(**fields)
    with pytest.raises(quadctl.ConfigurationError) as e:
        curve.validate()
    assert e.value.field == field and str(e.value).startswith(f"ThrustCurve.{field}: ")
    with pytest.raises(ValueError, match=rf"^curve\.{field}: "):
        quadctl.normalised_motor_commands(fields, [1.0] * 4, voltage=12.0)
    with pytest.raises(ValueError, match=rf"^ThrustCurve\.{field}: "):
        curve.normalised_motor_commands([1.0] * 4, voltage=12.0)


def test_thrust_curve_argument_errors():
    curve = quadctl.ThrustCurve(max_rotor_thrust=2.0)
    with pytest.raises(ValueError,
                       match=r"^thrust: expected shape \(4,\) or \(6,\).*got shape \(5,\)"):
        curve.normalised_motor_commands([1.0] * 5)
    with pytest.raises(ValueError, match=r"^rotor_speed: expected shape \(4,\) or \(6,\)"):
        curve.normalised_motor_commands_for_speeds(quadctl.QuadrotorParameters(), [[1.0] * 4])
    with pytest.raises(TypeError, match=r"^thrust: expected"):
        curve.normalised_motor_commands("1 N")
    with pytest.raises(TypeError, match=r"^voltage: expected a number"):
        curve.normalised_motor_commands([1.0] * 4, voltage="full")
    battery = quadctl.ThrustCurve(max_rotor_thrust=2.0, reference_voltage=16.8)
    with pytest.raises(TypeError, match=r"^voltage: required: the curve compensates the battery"):
        battery.normalised_motor_commands([1.0] * 4)
    with pytest.raises(TypeError, match=r"^ThrustCurve\.thrust_model_factor: expected a number"):
        quadctl.ThrustCurve(thrust_model_factor="quadratic")
