"""Physical, rate and limit parameters: the one source of truth.

Every quantity that the MuJoCo builder, the analytic payload-layer model, the
inner loop, the controllers and the safety layer use comes from these frozen
dataclasses. Units are in the field names (``_kg``, ``_m``, ``_n``, ``_s``,
``_hz``, ``_deg``). Construction validates every field and raises
``ValueError`` naming the field and its allowed range.

Defaults follow design §3 (paper Table 1 plus our choices).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from slung_env.config import check_keys, dataclass_from_mapping

__all__ = [
    "QuadrotorParams",
    "PayloadParams",
    "CableParams",
    "RateParams",
    "LimitParams",
    "InnerLoopParams",
    "SystemParams",
    "from_dict",
]


def _check(cond: bool, field: str, allowed: str, value: Any) -> None:
    if not cond:
        raise ValueError(f"{field} must be {allowed}; got {value!r}")


def _finite(x: Any) -> bool:
    try:
        return bool(np.all(np.isfinite(np.asarray(x, dtype=float))))
    except (TypeError, ValueError):
        return False


def _positive(owner: str, name: str, value: Any) -> None:
    _check(_finite(value) and float(value) > 0.0, f"{owner}.{name}", "a finite number > 0", value)


@dataclasses.dataclass(frozen=True)
class QuadrotorParams:
    """One X-configuration quadrotor.

    Attributes:
        mass_kg: total vehicle mass (kg).
        inertia_kg_m2: principal moments (Ixx, Iyy, Izz) about the body frame (kg m^2).
        arm_length_m: rotor distance from the centre (m); rotors at 45 deg to the body axes.
        rotor_thrust_min_n, rotor_thrust_max_n: per-rotor thrust range (N).
        yaw_torque_coef_m: rotor drag torque per unit thrust (N m / N = m).
        motor_time_constant_s: first-order rotor lag (s).
    """

    mass_kg: float = 1.5
    inertia_kg_m2: tuple[float, float, float] = (1.98e-2, 1.98e-2, 3.55e-2)
    arm_length_m: float = 0.25
    rotor_thrust_min_n: float = 0.0
    rotor_thrust_max_n: float = 9.0
    yaw_torque_coef_m: float = 0.016
    motor_time_constant_s: float = 0.02

    def __post_init__(self) -> None:
        o = "QuadrotorParams"
        _positive(o, "mass_kg", self.mass_kg)
        _check(
            len(tuple(self.inertia_kg_m2)) == 3 and _finite(self.inertia_kg_m2)
            and min(self.inertia_kg_m2) > 0,
            f"{o}.inertia_kg_m2", "three finite numbers > 0", self.inertia_kg_m2,
        )
        _positive(o, "arm_length_m", self.arm_length_m)
        _check(_finite(self.rotor_thrust_min_n) and self.rotor_thrust_min_n >= 0.0,
               f"{o}.rotor_thrust_min_n", "a finite number >= 0", self.rotor_thrust_min_n)
        _check(_finite(self.rotor_thrust_max_n)
               and self.rotor_thrust_max_n > self.rotor_thrust_min_n,
               f"{o}.rotor_thrust_max_n", f"> rotor_thrust_min_n ({self.rotor_thrust_min_n})",
               self.rotor_thrust_max_n)
        _check(_finite(self.yaw_torque_coef_m) and self.yaw_torque_coef_m >= 0.0,
               f"{o}.yaw_torque_coef_m", "a finite number >= 0", self.yaw_torque_coef_m)
        _positive(o, "motor_time_constant_s", self.motor_time_constant_s)

    @property
    def thrust_max_n(self) -> float:
        """Collective thrust with all rotors saturated (N)."""
        return 4.0 * self.rotor_thrust_max_n


@dataclasses.dataclass(frozen=True)
class PayloadParams:
    """Point-mass payload.

    Attributes:
        mass_kg: payload mass (kg).
        radius_m: radius of its collision/visual sphere (m); inertia is that of a solid sphere.
    """

    mass_kg: float = 0.32
    radius_m: float = 0.05

    def __post_init__(self) -> None:
        _positive("PayloadParams", "mass_kg", self.mass_kg)
        _positive("PayloadParams", "radius_m", self.radius_m)


@dataclasses.dataclass(frozen=True)
class CableParams:
    """The two cables (MuJoCo spatial tendons with a length limit [0, L_i]).

    Attributes:
        length_m: (L_1, L_2), cable lengths (m).
        solref_limit: MuJoCo solref of the length limit (time constant s, damping ratio).
        solimp_limit: MuJoCo solimp of the length limit (d0, dwidth, width m).
        slack_threshold_n: measured tension at or below which a cable is reported slack (N).
    """

    length_m: tuple[float, float] = (1.0, 1.0)
    solref_limit: tuple[float, float] = (0.003, 1.0)
    solimp_limit: tuple[float, float, float] = (0.99, 0.999, 0.001)
    slack_threshold_n: float = 1e-6

    def __post_init__(self) -> None:
        o = "CableParams"
        _check(len(tuple(self.length_m)) == 2 and _finite(self.length_m)
               and min(self.length_m) > 0, f"{o}.length_m", "two finite numbers > 0",
               self.length_m)
        _check(len(tuple(self.solref_limit)) == 2 and _finite(self.solref_limit)
               and min(self.solref_limit) > 0, f"{o}.solref_limit",
               "(time constant > 0 s, damping ratio > 0)", self.solref_limit)
        _check(len(tuple(self.solimp_limit)) == 3 and _finite(self.solimp_limit)
               and 0 < self.solimp_limit[0] < 1 and 0 < self.solimp_limit[1] < 1
               and self.solimp_limit[2] > 0, f"{o}.solimp_limit",
               "(d0 in (0,1), dwidth in (0,1), width > 0 m)", self.solimp_limit)
        _check(_finite(self.slack_threshold_n) and self.slack_threshold_n >= 0,
               f"{o}.slack_threshold_n", "a finite number >= 0", self.slack_threshold_n)


@dataclasses.dataclass(frozen=True)
class RateParams:
    """Loop rates. The inner attitude loop runs at the physics rate.

    Attributes:
        physics_hz: MuJoCo step rate (Hz).
        control_hz: payload-layer controller / policy rate (Hz); must divide physics_hz.
    """

    physics_hz: int = 1000
    control_hz: int = 200

    def __post_init__(self) -> None:
        o = "RateParams"
        for name in ("physics_hz", "control_hz"):
            v = getattr(self, name)
            _check(isinstance(v, (int, np.integer)) and not isinstance(v, bool) and v > 0,
                   f"{o}.{name}", "an integer > 0", v)
        _check(self.physics_hz % self.control_hz == 0, f"{o}.physics_hz",
               f"a whole multiple of control_hz ({self.control_hz})", self.physics_hz)

    @property
    def physics_dt_s(self) -> float:
        return 1.0 / self.physics_hz

    @property
    def control_dt_s(self) -> float:
        return 1.0 / self.control_hz

    @property
    def substeps(self) -> int:
        """Physics steps per control step."""
        return self.physics_hz // self.control_hz


@dataclasses.dataclass(frozen=True)
class LimitParams:
    """Operating limits used by the safety layer, the metrics and the env cost.

    Attributes:
        thrust_min_n, thrust_max_n: bounds on |u_i| (N).
        tilt_max_deg: max angle between u_i and e3 (deg).
        tension_min_n: soft lower tension margin (N); T_i >= 0 is always hard.
        tension_max_n: upper tension bound (N).
        cable_angle_min_deg, cable_angle_max_deg: soft band for angle(q_i, e3) (deg).
        clearance_m: minimum horizontal UAV-UAV distance (m).
    """

    thrust_min_n: float = 0.5
    thrust_max_n: float = 34.0
    tilt_max_deg: float = 40.0
    tension_min_n: float = 0.5
    tension_max_n: float = 12.0
    cable_angle_min_deg: float = 20.0
    cable_angle_max_deg: float = 70.0
    clearance_m: float = 0.75

    def __post_init__(self) -> None:
        o = "LimitParams"
        _check(_finite(self.thrust_min_n) and self.thrust_min_n >= 0, f"{o}.thrust_min_n",
               "a finite number >= 0", self.thrust_min_n)
        _check(_finite(self.thrust_max_n) and self.thrust_max_n > self.thrust_min_n,
               f"{o}.thrust_max_n", f"> thrust_min_n ({self.thrust_min_n})", self.thrust_max_n)
        _check(_finite(self.tilt_max_deg) and 0 < self.tilt_max_deg < 90, f"{o}.tilt_max_deg",
               "in (0, 90)", self.tilt_max_deg)
        _check(_finite(self.tension_min_n) and self.tension_min_n >= 0, f"{o}.tension_min_n",
               "a finite number >= 0", self.tension_min_n)
        _check(_finite(self.tension_max_n) and self.tension_max_n > self.tension_min_n,
               f"{o}.tension_max_n", f"> tension_min_n ({self.tension_min_n})",
               self.tension_max_n)
        _check(_finite(self.cable_angle_min_deg) and 0 <= self.cable_angle_min_deg < 90,
               f"{o}.cable_angle_min_deg", "in [0, 90)", self.cable_angle_min_deg)
        _check(_finite(self.cable_angle_max_deg)
               and self.cable_angle_min_deg < self.cable_angle_max_deg < 90,
               f"{o}.cable_angle_max_deg", f"in ({self.cable_angle_min_deg}, 90)",
               self.cable_angle_max_deg)
        _check(_finite(self.clearance_m) and self.clearance_m >= 0, f"{o}.clearance_m",
               "a finite number >= 0", self.clearance_m)

    @classmethod
    def paper_band(cls, **kwargs: Any) -> LimitParams:
        """The paper's [30, 60] deg cable-angle band (design §3, config option)."""
        return cls(cable_angle_min_deg=30.0, cable_angle_max_deg=60.0, **kwargs)


@dataclasses.dataclass(frozen=True)
class InnerLoopParams:
    """Geometric SO(3) attitude controller (stands in for PX4), per-axis gains.

    The torque is tau = J (-kR e_R - kOmega e_Omega) + Omega x J Omega, so with
    the inertia factored in, each axis behaves like a second-order system with
    natural frequency sqrt(kR) (rad/s) and damping kOmega / (2 sqrt(kR)) for
    small errors (before motor lag and rotor saturation).

    Attributes:
        k_attitude_per_s2: (roll, pitch, yaw) proportional gains on e_R (1/s^2).
        k_rate_per_s: (roll, pitch, yaw) gains on the body-rate error (1/s).
    """

    k_attitude_per_s2: tuple[float, float, float] = (900.0, 900.0, 100.0)
    k_rate_per_s: tuple[float, float, float] = (48.0, 48.0, 16.0)

    def __post_init__(self) -> None:
        for name in ("k_attitude_per_s2", "k_rate_per_s"):
            v = getattr(self, name)
            _check(len(tuple(v)) == 3 and _finite(v) and min(v) > 0,
                   f"InnerLoopParams.{name}", "three finite numbers > 0", v)


@dataclasses.dataclass(frozen=True)
class SystemParams:
    """The whole dual-quadrotor slung-load system.

    Attributes:
        uavs: parameters of UAV 1 and UAV 2 (index 0 and 1).
        payload: payload parameters.
        cables: cable parameters.
        rates: loop rates.
        limits: operating limits.
        inner_loop: attitude-controller gains.
        gravity_m_s2: gravitational acceleration g (m/s^2), acting along -z.
        formation_half_angle_deg: hover angle of each cable from vertical (deg); cable 1
            leans to -x, cable 2 to +x (design §3).
    """

    uavs: tuple[QuadrotorParams, QuadrotorParams] = (QuadrotorParams(), QuadrotorParams())
    payload: PayloadParams = PayloadParams()
    cables: CableParams = CableParams()
    rates: RateParams = RateParams()
    limits: LimitParams = LimitParams()
    inner_loop: InnerLoopParams = InnerLoopParams()
    gravity_m_s2: float = 9.81
    formation_half_angle_deg: float = 45.0

    def __post_init__(self) -> None:
        o = "SystemParams"
        _check(len(tuple(self.uavs)) == 2
               and all(isinstance(u, QuadrotorParams) for u in self.uavs),
               f"{o}.uavs", "two QuadrotorParams", self.uavs)
        object.__setattr__(self, "uavs", tuple(self.uavs))
        for name, cls in (("payload", PayloadParams), ("cables", CableParams),
                          ("rates", RateParams), ("limits", LimitParams),
                          ("inner_loop", InnerLoopParams)):
            _check(isinstance(getattr(self, name), cls), f"{o}.{name}",
                   f"a {cls.__name__}", getattr(self, name))
        _positive(o, "gravity_m_s2", self.gravity_m_s2)
        _check(_finite(self.formation_half_angle_deg)
               and 0 < self.formation_half_angle_deg < 90,
               f"{o}.formation_half_angle_deg", "in (0, 90)", self.formation_half_angle_deg)

    # Derived, frequently used arrays (computed on the fly; cheap and immutable).
    @property
    def uav_mass_kg(self) -> np.ndarray:
        """(2,) UAV masses (kg)."""
        return np.array([u.mass_kg for u in self.uavs])

    @property
    def cable_length_m(self) -> np.ndarray:
        """(2,) cable lengths (m)."""
        return np.array(self.cables.length_m, dtype=float)

    @property
    def hover_cable_dirs(self) -> np.ndarray:
        """(2, 3) hover cable directions q_i* (unit, payload -> UAV i)."""
        a = math.radians(self.formation_half_angle_deg)
        s, c = math.sin(a), math.cos(a)
        return np.array([[-s, 0.0, c], [s, 0.0, c]])

    @property
    def hover_tension_n(self) -> np.ndarray:
        """(2,) cable tensions at static hover (N): m_L g / (2 cos(half angle))."""
        a = math.radians(self.formation_half_angle_deg)
        t = self.payload.mass_kg * self.gravity_m_s2 / (2.0 * math.cos(a))
        return np.array([t, t])

    def hover_thrusts_w(self) -> np.ndarray:
        """(2, 3) static hover thrust vectors u_i = m_i g e3 + T_i q_i (N, world frame)."""
        q = self.hover_cable_dirs
        t = self.hover_tension_n
        u = t[:, None] * q
        u[:, 2] += self.uav_mass_kg * self.gravity_m_s2
        return u

    def replace(self, **changes: Any) -> SystemParams:
        """A copy with some top-level fields replaced (validated again)."""
        return dataclasses.replace(self, **changes)


_NESTED = {
    "payload": PayloadParams,
    "cables": CableParams,
    "rates": RateParams,
    "limits": LimitParams,
    "inner_loop": InnerLoopParams,
}


def from_dict(data: Mapping[str, Any]) -> SystemParams:
    """Build SystemParams from a nested mapping (e.g. parsed YAML); unknown keys are errors.

    ``uavs`` may be one mapping (applied to both UAVs) or a list of two mappings.
    """
    check_keys(data, (f.name for f in dataclasses.fields(SystemParams)), "system params")
    kwargs: dict[str, Any] = {}
    for k, v in data.items():
        if k in _NESTED:
            kwargs[k] = dataclass_from_mapping(_NESTED[k], v, k)
        elif k == "uavs":
            items = [v, v] if isinstance(v, Mapping) else list(v)
            if len(items) != 2:
                raise ValueError(f"uavs must be one mapping or a list of two; got {v!r}")
            kwargs[k] = tuple(dataclass_from_mapping(QuadrotorParams, it, f"uavs[{i}]")
                              for i, it in enumerate(items))
        else:
            kwargs[k] = v
    return SystemParams(**kwargs)
