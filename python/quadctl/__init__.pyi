# Type stubs of the quadctl module (the compiled quadctl._quadctl re-exported by quadctl).
# python/tests/test_stubs.py checks that they name every public name of the module, every field
# of every struct (as an attribute and as a keyword of __init__) and every public method.
#
# Arrays: fields that are vectors read as float64 numpy arrays (views into the object, writable
# in place) and accept any sequence of the right length when assigned.
import enum
from typing import Any, ClassVar, Iterable, Mapping, Sequence, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

__version__: str

_Vector = NDArray[np.float64]
_IntVector = NDArray[np.int64]

CHANNELS: tuple[str, ...]
MAX_LATENCY_PERIODS: int
STATUS_ERROR_MASK: int

class ConfigurationError(ValueError):
    owner: str
    field: str
    problem: str

class StatusFlag(enum.IntFlag):
    REFERENCE_TILT_LIMITED = 1
    COLLECTIVE_ACCELERATION_FLOOR = 2
    TILT_COMPENSATION_LIMITED = 4
    THRUST_SATURATED = 8
    ROLL_PITCH_TORQUE_SATURATED = 16
    YAW_TORQUE_SATURATED = 32
    ATTITUDE_OUT_OF_DOMAIN = 64
    NON_FINITE_STATE = 65536
    NON_FINITE_REFERENCE = 131072
    NON_FINITE_COMMAND = 262144
    INVALID_CONFIGURATION = 524288
    def is_error(self) -> bool: ...
    def guard_acted(self) -> bool: ...
    def names(self) -> list[str]: ...

class _NativeEnum:
    def __init__(self, value: int) -> None: ...
    def __int__(self) -> int: ...
    def __index__(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def value(self) -> int: ...
    __members__: ClassVar[dict[str, Any]]

class ReferenceDerivatives(_NativeEnum):
    ANALYTIC: ClassVar[ReferenceDerivatives]
    COMMAND_FILTER: ClassVar[ReferenceDerivatives]
    NONE: ClassVar[ReferenceDerivatives]
    FLATNESS: ClassVar[ReferenceDerivatives]

class TorqueMapping(_NativeEnum):
    PAPER_MODEL: ClassVar[TorqueMapping]
    RIGID_BODY: ClassVar[TorqueMapping]

class ForceEstimation(_NativeEnum):
    OFF: ClassVar[ForceEstimation]
    INTEGRAL: ClassVar[ForceEstimation]
    OBSERVER: ClassVar[ForceEstimation]

class TorqueEstimation(_NativeEnum):
    OFF: ClassVar[TorqueEstimation]
    OBSERVER: ClassVar[TorqueEstimation]
    INERTIA_SCALE: ClassVar[TorqueEstimation]

class SimulationStatus(_NativeEnum):
    COMPLETED: ClassVar[SimulationStatus]
    INVALID_CONFIG: ClassVar[SimulationStatus]
    NON_FINITE_STATE: ClassVar[SimulationStatus]
    LEFT_DOMAIN: ClassVar[SimulationStatus]
    STOPPED_BY_OBSERVER: ClassVar[SimulationStatus]
    CONTROL_PERIOD_MISMATCH: ClassVar[SimulationStatus]
    INVALID_FAULTS: ClassVar[SimulationStatus]

class QuadrotorFrame(_NativeEnum):
    PLUS: ClassVar[QuadrotorFrame]
    X: ClassVar[QuadrotorFrame]

class OutputMode(_NativeEnum):
    ROTOR_SPEEDS: ClassVar[OutputMode]
    WRENCH: ClassVar[OutputMode]
    BODY_RATES: ClassVar[OutputMode]
    ATTITUDE: ClassVar[OutputMode]
    NORMALISED_MOTORS: ClassVar[OutputMode]

_Frame = QuadrotorFrame | str

class _Struct:
    """A bound C++ struct: keyword construction, to_dict(), copy(), ==, pickle."""

    _fields: ClassVar[tuple[str, ...]]
    def to_dict(self) -> dict[str, Any]: ...
    def copy(self) -> Any: ...
    def __eq__(self, other: object) -> bool: ...

_Struct_or_dict = Mapping[str, Any]

# ----------------------------------------------------------------------------------------------
# States, references, inputs.
# ----------------------------------------------------------------------------------------------

class EulerState(_Struct):
    position: _Vector
    velocity: _Vector
    euler: _Vector
    euler_rate: _Vector
    def __init__(
        self,
        *,
        position: ArrayLike = ...,
        velocity: ArrayLike = ...,
        euler: ArrayLike = ...,
        euler_rate: ArrayLike = ...,
    ) -> None: ...
    def to_array(self) -> _Vector: ...
    @staticmethod
    def from_array(array: ArrayLike) -> EulerState: ...
    def is_finite(self) -> bool: ...

class VehicleState(_Struct):
    position: _Vector
    velocity: _Vector
    attitude: _Vector
    body_rate: _Vector
    def __init__(
        self,
        *,
        position: ArrayLike = ...,
        velocity: ArrayLike = ...,
        attitude: ArrayLike = ...,
        body_rate: ArrayLike = ...,
    ) -> None: ...
    def to_array(self) -> _Vector: ...
    @staticmethod
    def from_array(array: ArrayLike) -> VehicleState: ...
    def is_finite(self) -> bool: ...

class RigidBodyState(_Struct):
    position: _Vector
    euler: _Vector
    body_velocity: _Vector
    body_rate: _Vector
    def __init__(
        self,
        *,
        position: ArrayLike = ...,
        euler: ArrayLike = ...,
        body_velocity: ArrayLike = ...,
        body_rate: ArrayLike = ...,
    ) -> None: ...
    def to_array(self) -> _Vector: ...
    @staticmethod
    def from_array(array: ArrayLike) -> RigidBodyState: ...
    def is_finite(self) -> bool: ...

class NedFrdState(_Struct):
    position_ned: _Vector
    velocity_ned: _Vector
    attitude: _Vector
    body_rate_frd: _Vector
    def __init__(
        self,
        *,
        position_ned: ArrayLike = ...,
        velocity_ned: ArrayLike = ...,
        attitude: ArrayLike = ...,
        body_rate_frd: ArrayLike = ...,
    ) -> None: ...

class TrajectorySample(_Struct):
    position: _Vector
    velocity: _Vector
    acceleration: _Vector
    jerk: _Vector
    snap: _Vector
    yaw: float
    yaw_rate: float
    yaw_acceleration: float
    def __init__(
        self,
        *,
        position: ArrayLike = ...,
        velocity: ArrayLike = ...,
        acceleration: ArrayLike = ...,
        jerk: ArrayLike = ...,
        snap: ArrayLike = ...,
        yaw: float = ...,
        yaw_rate: float = ...,
        yaw_acceleration: float = ...,
    ) -> None: ...
    def to_array(self) -> _Vector: ...
    @staticmethod
    def from_array(array: ArrayLike) -> TrajectorySample: ...
    def is_finite(self) -> bool: ...

class PlantInput(_Struct):
    u: _Vector
    omega_r: float
    external_force: _Vector
    external_torque: _Vector
    def __init__(
        self,
        *,
        u: ArrayLike = ...,
        omega_r: float = ...,
        external_force: ArrayLike = ...,
        external_torque: ArrayLike = ...,
    ) -> None: ...

_State = EulerState | VehicleState | RigidBodyState | ArrayLike
_Reference = TrajectorySample | ArrayLike

def to_euler_state(x: _State) -> EulerState: ...
def to_vehicle_state(x: EulerState | RigidBodyState | ArrayLike) -> VehicleState: ...
def to_rigid_body_state(x: EulerState | VehicleState | ArrayLike) -> RigidBodyState: ...
def quaternion_from_euler_zyx(euler: ArrayLike) -> _Vector: ...
def euler_zyx_from_quaternion(q: ArrayLike) -> _Vector: ...
def from_ned_frd(x: NedFrdState | _Struct_or_dict) -> VehicleState: ...
def to_ned_frd(x: VehicleState | _Struct_or_dict) -> NedFrdState: ...

# ----------------------------------------------------------------------------------------------
# Parameters and configurations.
# ----------------------------------------------------------------------------------------------

class QuadrotorParameters(_Struct):
    mass: float
    gravity: float
    inertia_xx: float
    inertia_yy: float
    inertia_zz: float
    rotor_inertia: float
    arm_length: float
    thrust_factor: float
    drag_factor: float
    min_rotor_speed: float
    max_rotor_speed: float
    def __init__(
        self,
        *,
        mass: float = ...,
        gravity: float = ...,
        inertia_xx: float = ...,
        inertia_yy: float = ...,
        inertia_zz: float = ...,
        rotor_inertia: float = ...,
        arm_length: float = ...,
        thrust_factor: float = ...,
        drag_factor: float = ...,
        min_rotor_speed: float = ...,
        max_rotor_speed: float = ...,
    ) -> None: ...
    def validate(self) -> None: ...
    def inertia(self) -> NDArray[np.float64]: ...
    def hover_rotor_speed(self) -> float: ...
    def max_thrust(self) -> float: ...
    def min_thrust(self) -> float: ...
    def with_errors(self, errors: ParameterErrors | _Struct_or_dict) -> QuadrotorParameters: ...

class BacksteppingGains(_Struct):
    k1: float
    k2: float
    k3: float
    k4: float
    k7: float
    k8: float
    k9: float
    k10: float
    k11: float
    k12: float
    def __init__(
        self,
        *,
        k1: float = ...,
        k2: float = ...,
        k3: float = ...,
        k4: float = ...,
        k7: float = ...,
        k8: float = ...,
        k9: float = ...,
        k10: float = ...,
        k11: float = ...,
        k12: float = ...,
    ) -> None: ...

class PdGains(_Struct):
    kp: float
    kd: float
    def __init__(self, *, kp: float = ..., kd: float = ...) -> None: ...
    @staticmethod
    def equivalent_to(gains: BacksteppingGains | _Struct_or_dict) -> PdGains: ...

class ControllerLimits(_Struct):
    max_reference_tilt: float
    min_collective_acceleration: float
    min_tilt_cosine: float
    def __init__(
        self,
        *,
        max_reference_tilt: float = ...,
        min_collective_acceleration: float = ...,
        min_tilt_cosine: float = ...,
    ) -> None: ...

class EstimationConfig(_Struct):
    force: ForceEstimation
    integral_gain: float
    force_observer_bandwidth: float
    thrust_scale: bool
    max_acceleration_estimate: float
    max_thrust_scale_error: float
    torque: TorqueEstimation
    torque_observer_bandwidth: float
    inertia_adaptation_rate: float
    inertia_excitation: float
    max_inertia_scale_error: float
    max_angular_acceleration_estimate: float
    def __init__(
        self,
        *,
        force: ForceEstimation | str = ...,
        integral_gain: float = ...,
        force_observer_bandwidth: float = ...,
        thrust_scale: bool = ...,
        max_acceleration_estimate: float = ...,
        max_thrust_scale_error: float = ...,
        torque: TorqueEstimation | str = ...,
        torque_observer_bandwidth: float = ...,
        inertia_adaptation_rate: float = ...,
        inertia_excitation: float = ...,
        max_inertia_scale_error: float = ...,
        max_angular_acceleration_estimate: float = ...,
    ) -> None: ...
    def validate(self) -> None: ...

class ControllerConfig(_Struct):
    gains: BacksteppingGains
    pd: PdGains
    limits: ControllerLimits
    derivatives: ReferenceDerivatives
    torque_mapping: TorqueMapping
    filter_natural_frequency: float
    control_period: float
    estimation: EstimationConfig
    def __init__(
        self,
        *,
        gains: BacksteppingGains | _Struct_or_dict = ...,
        pd: PdGains | _Struct_or_dict = ...,
        limits: ControllerLimits | _Struct_or_dict = ...,
        derivatives: ReferenceDerivatives | str = ...,
        torque_mapping: TorqueMapping | str = ...,
        filter_natural_frequency: float = ...,
        control_period: float = ...,
        estimation: EstimationConfig | _Struct_or_dict = ...,
    ) -> None: ...
    def validate(self, parameters: QuadrotorParameters | _Struct_or_dict | None = None) -> None: ...
    @staticmethod
    def for_flight() -> ControllerConfig: ...

class GeometricGains(_Struct):
    position_kp: _Vector
    position_kd: _Vector
    attitude_kr: _Vector
    attitude_kw: _Vector
    def __init__(
        self,
        *,
        position_kp: ArrayLike = ...,
        position_kd: ArrayLike = ...,
        attitude_kr: ArrayLike = ...,
        attitude_kw: ArrayLike = ...,
    ) -> None: ...

class GeometricConfig(_Struct):
    gains: GeometricGains
    limits: ControllerLimits
    control_period: float
    def __init__(
        self,
        *,
        gains: GeometricGains | _Struct_or_dict = ...,
        limits: ControllerLimits | _Struct_or_dict = ...,
        control_period: float = ...,
    ) -> None: ...
    def validate(self, parameters: QuadrotorParameters | _Struct_or_dict | None = None) -> None: ...

class SimulationConfig(_Struct):
    duration: float
    control_period: float
    substeps: int
    rotor_frame: QuadrotorFrame
    def __init__(
        self,
        *,
        duration: float = ...,
        control_period: float = ...,
        substeps: int = ...,
        rotor_frame: _Frame = ...,
    ) -> None: ...
    def validate(self) -> None: ...
    def periods(self) -> int: ...

# ----------------------------------------------------------------------------------------------
# Faults.
# ----------------------------------------------------------------------------------------------

class ParameterErrors(_Struct):
    mass: float
    inertia: _Vector
    thrust_factor: float
    drag_factor: float
    arm_length: float
    def __init__(
        self,
        *,
        mass: float = ...,
        inertia: ArrayLike = ...,
        thrust_factor: float = ...,
        drag_factor: float = ...,
        arm_length: float = ...,
    ) -> None: ...
    def validate(self) -> None: ...

def with_errors(
    parameters: QuadrotorParameters | _Struct_or_dict, errors: ParameterErrors | _Struct_or_dict
) -> QuadrotorParameters: ...

class ExternalDisturbance(_Struct):
    wind_force: _Vector
    gust_peak_force: _Vector
    gust_start: float
    gust_duration: float
    body_torque: _Vector
    def __init__(
        self,
        *,
        wind_force: ArrayLike = ...,
        gust_peak_force: ArrayLike = ...,
        gust_start: float = ...,
        gust_duration: float = ...,
        body_torque: ArrayLike = ...,
    ) -> None: ...

class MotorDynamics(_Struct):
    time_constant_up: float
    time_constant_down: float
    use_initial_speed: bool
    initial_speed: _Vector
    def __init__(
        self,
        *,
        time_constant_up: float = ...,
        time_constant_down: float = ...,
        use_initial_speed: bool = ...,
        initial_speed: ArrayLike = ...,
    ) -> None: ...

class SensorNoise(_Struct):
    position_sigma: _Vector
    velocity_sigma: _Vector
    euler_sigma: _Vector
    euler_rate_sigma: _Vector
    position_bias: _Vector
    velocity_bias: _Vector
    euler_bias: _Vector
    euler_rate_bias: _Vector
    seed: int
    def __init__(
        self,
        *,
        position_sigma: ArrayLike = ...,
        velocity_sigma: ArrayLike = ...,
        euler_sigma: ArrayLike = ...,
        euler_rate_sigma: ArrayLike = ...,
        position_bias: ArrayLike = ...,
        velocity_bias: ArrayLike = ...,
        euler_bias: ArrayLike = ...,
        euler_rate_bias: ArrayLike = ...,
        seed: int = ...,
    ) -> None: ...

class FaultConfig(_Struct):
    disturbance: ExternalDisturbance
    linear_drag: _Vector
    motors: MotorDynamics
    sensor: SensorNoise
    latency_periods: int
    def __init__(
        self,
        *,
        disturbance: ExternalDisturbance | _Struct_or_dict = ...,
        linear_drag: ArrayLike = ...,
        motors: MotorDynamics | _Struct_or_dict = ...,
        sensor: SensorNoise | _Struct_or_dict = ...,
        latency_periods: int = ...,
    ) -> None: ...
    def validate(self) -> None: ...

# ----------------------------------------------------------------------------------------------
# Rotor layouts.
# ----------------------------------------------------------------------------------------------

class RotorGeometry(_Struct):
    x: float
    y: float
    spin: float
    thrust_factor: float
    drag_factor: float
    min_speed: float
    max_speed: float
    def __init__(
        self,
        *,
        x: float = ...,
        y: float = ...,
        spin: float = ...,
        thrust_factor: float = ...,
        drag_factor: float = ...,
        min_speed: float = ...,
        max_speed: float = ...,
    ) -> None: ...

class QuadRotorAllocation(_Struct):
    speed: _Vector
    achieved: PlantInput
    status: StatusFlag
    def __init__(
        self,
        *,
        speed: ArrayLike = ...,
        achieved: PlantInput | _Struct_or_dict = ...,
        status: int = ...,
    ) -> None: ...

class HexRotorAllocation(_Struct):
    speed: _Vector
    achieved: PlantInput
    status: StatusFlag
    def __init__(
        self,
        *,
        speed: ArrayLike = ...,
        achieved: PlantInput | _Struct_or_dict = ...,
        status: int = ...,
    ) -> None: ...

class QuadRotorAllocator:
    def allocate(self, u: ArrayLike) -> QuadRotorAllocation: ...
    def input(self, speed: ArrayLike) -> PlantInput: ...
    @property
    def effectiveness(self) -> NDArray[np.float64]: ...
    @property
    def pseudo_inverse(self) -> NDArray[np.float64]: ...
    @property
    def hover_speed(self) -> _Vector: ...

class HexRotorAllocator:
    def allocate(self, u: ArrayLike) -> HexRotorAllocation: ...
    def input(self, speed: ArrayLike) -> PlantInput: ...
    @property
    def effectiveness(self) -> NDArray[np.float64]: ...
    @property
    def pseudo_inverse(self) -> NDArray[np.float64]: ...
    @property
    def hover_speed(self) -> _Vector: ...

class QuadRotorLayout(_Struct):
    ROTORS: ClassVar[int]
    rotor: list[RotorGeometry]
    def __init__(self, *, rotor: Sequence[RotorGeometry | _Struct_or_dict] = ...) -> None: ...
    def validate(self) -> None: ...
    def effectiveness(self) -> NDArray[np.float64]: ...
    def spin(self) -> _Vector: ...
    def min_speed(self) -> _Vector: ...
    def max_speed(self) -> _Vector: ...
    def rotor_speeds_to_input(self, speed: ArrayLike) -> PlantInput: ...
    def residual_rotor_speed(self, speed: ArrayLike) -> float: ...
    def allocator(self, hover_thrust: float) -> QuadRotorAllocator: ...

class HexRotorLayout(_Struct):
    ROTORS: ClassVar[int]
    rotor: list[RotorGeometry]
    def __init__(self, *, rotor: Sequence[RotorGeometry | _Struct_or_dict] = ...) -> None: ...
    def validate(self) -> None: ...
    def effectiveness(self) -> NDArray[np.float64]: ...
    def spin(self) -> _Vector: ...
    def min_speed(self) -> _Vector: ...
    def max_speed(self) -> _Vector: ...
    def rotor_speeds_to_input(self, speed: ArrayLike) -> PlantInput: ...
    def residual_rotor_speed(self, speed: ArrayLike) -> float: ...
    def allocator(self, hover_thrust: float) -> HexRotorAllocator: ...

def plus_layout(parameters: QuadrotorParameters | _Struct_or_dict | None = None) -> QuadRotorLayout: ...
def x_layout(parameters: QuadrotorParameters | _Struct_or_dict | None = None) -> QuadRotorLayout: ...
def hexarotor_layout(
    parameters: QuadrotorParameters | _Struct_or_dict | None = None,
) -> HexRotorLayout: ...
def quadrotor_layout(
    parameters: QuadrotorParameters | _Struct_or_dict | None = None, frame: _Frame = "plus"
) -> QuadRotorLayout: ...

# Normalised motor commands (vehicle/thrust_curve.hpp).

class QuadMotorCommands(_Struct):
    command: _Vector
    clamped: bool
    def __init__(self, *, command: ArrayLike = ..., clamped: bool = ...) -> None: ...

class HexMotorCommands(_Struct):
    command: _Vector
    clamped: bool
    def __init__(self, *, command: ArrayLike = ..., clamped: bool = ...) -> None: ...

class ThrustCurve(_Struct):
    thrust_model_factor: float
    max_rotor_thrust: float
    reference_voltage: float
    def __init__(
        self,
        *,
        thrust_model_factor: float = ...,
        max_rotor_thrust: float = ...,
        reference_voltage: float = ...,
    ) -> None: ...
    def validate(self) -> None: ...
    @staticmethod
    def for_parameters(parameters: QuadrotorParameters | _Struct_or_dict) -> ThrustCurve: ...
    def normalised_motor_commands(
        self, thrust: ArrayLike, voltage: float | None = None
    ) -> QuadMotorCommands | HexMotorCommands: ...
    def normalised_motor_commands_for_speeds(
        self,
        parameters: QuadrotorParameters | _Struct_or_dict,
        rotor_speed: ArrayLike,
        voltage: float | None = None,
    ) -> QuadMotorCommands | HexMotorCommands: ...

def normalised_motor_commands(
    curve: ThrustCurve | _Struct_or_dict, thrust: ArrayLike, voltage: float | None = None
) -> QuadMotorCommands | HexMotorCommands: ...
def normalised_motor_commands_for_speeds(
    curve: ThrustCurve | _Struct_or_dict,
    parameters: QuadrotorParameters | _Struct_or_dict,
    rotor_speed: ArrayLike,
    voltage: float | None = None,
) -> QuadMotorCommands | HexMotorCommands: ...

class RotorCommand(_Struct):
    speed: _Vector
    achieved: PlantInput
    status: StatusFlag
    def __init__(
        self,
        *,
        speed: ArrayLike = ...,
        achieved: PlantInput | _Struct_or_dict = ...,
        status: int = ...,
    ) -> None: ...

def rotor_speeds_to_input(
    parameters: QuadrotorParameters | _Struct_or_dict, speed: ArrayLike
) -> PlantInput: ...
def input_to_rotor_speeds(
    parameters: QuadrotorParameters | _Struct_or_dict, u: ArrayLike
) -> RotorCommand: ...

# ----------------------------------------------------------------------------------------------
# Controllers.
# ----------------------------------------------------------------------------------------------

class TrackingErrors(_Struct):
    altitude: float
    altitude_rate: float
    position: _Vector
    velocity: _Vector
    attitude: _Vector
    attitude_rate: _Vector
    def __init__(
        self,
        *,
        altitude: float = ...,
        altitude_rate: float = ...,
        position: ArrayLike = ...,
        velocity: ArrayLike = ...,
        attitude: ArrayLike = ...,
        attitude_rate: ArrayLike = ...,
    ) -> None: ...
    def packed(self) -> _Vector: ...

class ControlOutput(_Struct):
    achieved_input: _Vector
    requested_input: _Vector
    rotor_speed: _Vector
    omega_r: float
    reference_euler: _Vector
    reference_euler_rate: _Vector
    reference_euler_accel: _Vector
    errors: TrackingErrors
    commanded_accel: _Vector
    collective_accel: float
    status: StatusFlag
    def __init__(
        self,
        *,
        achieved_input: ArrayLike = ...,
        requested_input: ArrayLike = ...,
        rotor_speed: ArrayLike = ...,
        omega_r: float = ...,
        reference_euler: ArrayLike = ...,
        reference_euler_rate: ArrayLike = ...,
        reference_euler_accel: ArrayLike = ...,
        errors: TrackingErrors | _Struct_or_dict = ...,
        commanded_accel: ArrayLike = ...,
        collective_accel: float = ...,
        status: int = ...,
    ) -> None: ...
    def is_finite(self) -> bool: ...

# The setpoints firmware takes besides rotor speeds (control/output/setpoints.hpp).

class RateSetpoint(_Struct):
    thrust: float
    body_rate: _Vector
    def __init__(self, *, thrust: float = ..., body_rate: ArrayLike = ...) -> None: ...

class AttitudeSetpoint(_Struct):
    attitude: _Vector
    thrust: float
    body_rate: _Vector
    def __init__(
        self, *, attitude: ArrayLike = ..., thrust: float = ..., body_rate: ArrayLike = ...
    ) -> None: ...

def rate_setpoint_from_euler_backstepping(
    gains: BacksteppingGains | _Struct_or_dict, state: _State, out: ControlOutput | _Struct_or_dict
) -> RateSetpoint: ...
def rate_setpoint_from_reference_attitude(
    attitude_gain: float | ArrayLike, state: _State, out: ControlOutput | _Struct_or_dict
) -> RateSetpoint: ...
def attitude_setpoint(out: ControlOutput | _Struct_or_dict) -> AttitudeSetpoint: ...

class _Controller:
    name: ClassVar[str]
    def step(self, state: _State, reference: _Reference, out: ControlOutput | None = None) -> ControlOutput: ...
    def set_measured_rotor_speed(self, speed: ArrayLike) -> StatusFlag: ...
    def reset(self) -> None: ...
    @property
    def control_period(self) -> float: ...
    @property
    def parameters(self) -> QuadrotorParameters: ...
    @property
    def frame(self) -> QuadrotorFrame: ...
    def copy(self) -> Any: ...

class _Cascade(_Controller):
    attitude_law_name: ClassVar[str]
    def __init__(
        self,
        parameters: QuadrotorParameters | _Struct_or_dict | None = None,
        config: ControllerConfig | _Struct_or_dict | None = None,
        *,
        frame: _Frame = "plus",
    ) -> None: ...
    @property
    def config(self) -> ControllerConfig: ...
    @property
    def force_estimate(self) -> _Vector: ...
    @property
    def thrust_scale_estimate(self) -> float: ...
    @property
    def torque_estimate(self) -> _Vector: ...

class StateTransformationController(_Cascade): ...
class SmallAnglePdController(_Cascade): ...
class StateTransformationSo3Controller(_Cascade): ...

class GeometricController(_Controller):
    def __init__(
        self,
        parameters: QuadrotorParameters | _Struct_or_dict | None = None,
        config: GeometricConfig | _Struct_or_dict | None = None,
        *,
        frame: _Frame = "plus",
    ) -> None: ...
    @property
    def config(self) -> GeometricConfig: ...

_AnyController = (
    StateTransformationController
    | SmallAnglePdController
    | StateTransformationSo3Controller
    | GeometricController
)

# ----------------------------------------------------------------------------------------------
# Plants.
# ----------------------------------------------------------------------------------------------

class PaperModel:
    def __init__(self, parameters: QuadrotorParameters | _Struct_or_dict | None = None) -> None: ...
    @property
    def parameters(self) -> QuadrotorParameters: ...
    @overload
    def derivative(self, state: EulerState, input: PlantInput | ArrayLike) -> EulerState: ...
    @overload
    def derivative(self, state: ArrayLike, input: PlantInput | ArrayLike) -> _Vector: ...
    @staticmethod
    def to_euler_state(x: EulerState) -> EulerState: ...
    @staticmethod
    def from_euler_state(x: EulerState | ArrayLike) -> EulerState: ...
    @staticmethod
    def in_domain(x: EulerState) -> bool: ...

class RigidBodyModel:
    def __init__(self, parameters: QuadrotorParameters | _Struct_or_dict | None = None) -> None: ...
    @property
    def parameters(self) -> QuadrotorParameters: ...
    @overload
    def derivative(self, state: RigidBodyState, input: PlantInput | ArrayLike) -> RigidBodyState: ...
    @overload
    def derivative(self, state: ArrayLike, input: PlantInput | ArrayLike) -> _Vector: ...
    @staticmethod
    def to_euler_state(x: RigidBodyState) -> EulerState: ...
    @staticmethod
    def from_euler_state(x: EulerState | ArrayLike) -> RigidBodyState: ...
    @staticmethod
    def in_domain(x: RigidBodyState) -> bool: ...

_Plant = PaperModel | RigidBodyModel

# ----------------------------------------------------------------------------------------------
# Trajectories and scenarios.
# ----------------------------------------------------------------------------------------------

class TrajectorySamples:
    t: _Vector
    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    acceleration: NDArray[np.float64]
    jerk: NDArray[np.float64]
    snap: NDArray[np.float64]
    yaw: _Vector
    yaw_rate: _Vector
    yaw_acceleration: _Vector
    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> TrajectorySample: ...

class _Trajectory:
    @overload
    def sample(self, t: float) -> TrajectorySample: ...
    @overload
    def sample(self, t: ArrayLike) -> TrajectorySamples: ...

class AscendingCircle(_Struct, _Trajectory):
    radius: float
    angular_rate: float
    climb_rate: float
    yaw_rate: float
    initial_yaw: float
    center: _Vector
    def __init__(
        self,
        *,
        radius: float = ...,
        angular_rate: float = ...,
        climb_rate: float = ...,
        yaw_rate: float = ...,
        initial_yaw: float = ...,
        center: ArrayLike = ...,
    ) -> None: ...
    @staticmethod
    def from_degrees(
        degrees: float,
        duration: float = 20.0,
        radius: float = 1.0,
        climb_rate: float = 0.1,
        yaw_rate: float = 0.0,
    ) -> AscendingCircle: ...

class Hover(_Struct, _Trajectory):
    position: _Vector
    yaw: float
    def __init__(self, *, position: ArrayLike = ..., yaw: float = ...) -> None: ...

class Lissajous(_Struct, _Trajectory):
    center: _Vector
    amplitude: _Vector
    frequency: _Vector
    phase: _Vector
    yaw_offset: float
    yaw_amplitude: float
    yaw_frequency: float
    def __init__(
        self,
        *,
        center: ArrayLike = ...,
        amplitude: ArrayLike = ...,
        frequency: ArrayLike = ...,
        phase: ArrayLike = ...,
        yaw_offset: float = ...,
        yaw_amplitude: float = ...,
        yaw_frequency: float = ...,
    ) -> None: ...

_AnyTrajectory = AscendingCircle | Hover | Lissajous

class PaperScenario(_Struct):
    trajectory: AscendingCircle
    start: EulerState
    duration: float
    control_period: float
    def __init__(
        self,
        *,
        trajectory: AscendingCircle | _Struct_or_dict = ...,
        start: EulerState | _Struct_or_dict = ...,
        duration: float = ...,
        control_period: float = ...,
    ) -> None: ...

def paper_circle(degrees: float) -> PaperScenario: ...
def circle720() -> PaperScenario: ...
def circle2160() -> PaperScenario: ...

# ----------------------------------------------------------------------------------------------
# Simulation.
# ----------------------------------------------------------------------------------------------

class TrackingSummary(_Struct):
    rms_error_m: float
    steady_rms_error_m: float
    max_error_m: float
    final_error_m: float
    max_ref_tilt_deg: float
    max_tilt_deg: float
    max_thrust_N: float
    min_thrust_N: float
    guarded_steps: int
    error_steps: int
    samples: int
    def __init__(
        self,
        *,
        rms_error_m: float = ...,
        steady_rms_error_m: float = ...,
        max_error_m: float = ...,
        final_error_m: float = ...,
        max_ref_tilt_deg: float = ...,
        max_tilt_deg: float = ...,
        max_thrust_N: float = ...,
        min_thrust_N: float = ...,
        guarded_steps: int = ...,
        error_steps: int = ...,
        samples: int = ...,
    ) -> None: ...

class SimulationRun:
    status: SimulationStatus
    periods_run: int
    end_time: float
    summary: TrackingSummary
    final_state: EulerState
    @property
    def completed(self) -> bool: ...
    @property
    def channels(self) -> tuple[str, ...]: ...
    def __getitem__(self, name: str) -> NDArray[Any]: ...
    def as_dict(self) -> dict[str, NDArray[Any]]: ...
    # The channels (AttributeError when not recorded): shape (n,) or (n, k), row k − 1 = period k;
    # step_status holds the StatusFlag bits of each period's step.
    t: _Vector
    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    euler: NDArray[np.float64]
    euler_rate: NDArray[np.float64]
    reference_position: NDArray[np.float64]
    reference_velocity: NDArray[np.float64]
    reference_yaw: _Vector
    reference_euler: NDArray[np.float64]
    achieved_input: NDArray[np.float64]
    requested_input: NDArray[np.float64]
    rotor_speed: NDArray[np.float64]
    applied_rotor_speed: NDArray[np.float64]
    error: _Vector
    tracking_errors: NDArray[np.float64]
    commanded_accel: NDArray[np.float64]
    collective_accel: _Vector
    step_status: NDArray[np.uint32]

def simulate(
    plant: _Plant,
    controller: _AnyController,
    trajectory: _AnyTrajectory,
    start: _State | None = None,
    *,
    duration: float | None = None,
    control_period: float | None = None,
    substeps: int | None = None,
    config: SimulationConfig | _Struct_or_dict | None = None,
    faults: FaultConfig | _Struct_or_dict | None = None,
    record: bool | str | Iterable[str] = True,
    reset: bool = True,
    output: OutputMode | str = "rotor-speeds",
    rate_gain: float | ArrayLike | None = None,
    thrust_curve: ThrustCurve | _Struct_or_dict | None = None,
    battery_voltage: float | None = None,
) -> SimulationRun: ...

class MonteCarloResult:
    status: NDArray[np.int32]
    periods_run: _IntVector
    rms_error_m: _Vector
    steady_rms_error_m: _Vector
    max_error_m: _Vector
    final_error_m: _Vector
    max_ref_tilt_deg: _Vector
    max_tilt_deg: _Vector
    max_thrust_N: _Vector
    min_thrust_N: _Vector
    guarded_steps: _IntVector
    error_steps: _IntVector
    mass_error: _Vector
    inertia_error: _Vector
    wind: _Vector
    wind_direction: _Vector
    wind_force: NDArray[np.float64]
    noise: _Vector
    rotor_lag: _Vector
    latency: _IntVector
    noise_seed: NDArray[np.uint64]
    @property
    def completed(self) -> NDArray[np.bool_]: ...
    def __len__(self) -> int: ...
    def as_dict(self) -> dict[str, NDArray[Any]]: ...

_Range = float | tuple[float, float] | Sequence[float] | None

def monte_carlo(
    runs: int,
    seed: int,
    *,
    plant: _Plant,
    controller: _AnyController,
    trajectory: _AnyTrajectory,
    start: _State | None = None,
    duration: float | None = None,
    substeps: int | None = None,
    mass_error: _Range = None,
    inertia_error: _Range = None,
    wind: _Range = None,
    wind_direction: _Range = (0.0, 360.0),
    noise: _Range = None,
    rotor_lag: _Range = None,
    latency: _Range = None,
    faults: FaultConfig | _Struct_or_dict | None = None,
) -> MonteCarloResult: ...
