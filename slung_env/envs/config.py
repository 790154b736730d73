"""Configuration dataclasses of the slung-load environments (reward, cost, termination,
domain randomisation, observation scales). Each accepts an instance, a mapping (parsed
YAML; unknown keys are errors) or None (defaults) through ``from_mapping``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from slung_env.config import dataclass_from_mapping

__all__ = ["RewardWeights", "CostWeights", "TerminationConfig", "Randomization",
           "ObservationScales", "OBSERVATION_SCALES", "THRUST_SCALE_N", "RESIDUAL_SCALE_N",
           "from_mapping", "check", "is_num"]

# Action scales (N per unit action, per axis): the one default of ``thrust_scale_n`` /
# ``residual_scale_n`` for the envs (``SlungLoad-v0``, ``parallel_env``) and the training
# configs (``agents.config.EnvConfig``). A training YAML that sets them states its own choice.
THRUST_SCALE_N = 10.0    # thrust mode: u = u_hover + THRUST_SCALE_N a
RESIDUAL_SCALE_N = 2.0   # residual mode: u = u_base + RESIDUAL_SCALE_N a
#: Default time constant (s) of SlungLoad-v1's ``command_rate="filtered"`` (``CommandFilter``).
COMMAND_FILTER_S = 0.06


def check(cond: bool, field: str, allowed: str, value: Any) -> None:
    if not cond:
        raise ValueError(f"{field} must be {allowed}; got {value!r}")


def is_num(x: Any) -> bool:
    return (isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool)
            and math.isfinite(float(x)))


def from_mapping(cls: type, data: Any, where: str) -> Any:
    """An instance of the frozen dataclass ``cls`` from an instance, a mapping or None."""
    if data is None:
        return cls()
    if isinstance(data, cls):
        return data
    if not isinstance(data, Mapping):
        raise ValueError(f"{where} must be a {cls.__name__} or a mapping; got {data!r}")
    return dataclass_from_mapping(cls, data, where)


# --------------------------------------------------------------------------- configuration
@dataclasses.dataclass(frozen=True)
class RewardWeights:
    """Weights of the named reward terms (all >= 0; a term is ``-weight * penalty``).

    Attributes:
        tracking_per_m: per metre of payload position error |P_L - P_ref|.
        tracking_per_m_s: per m/s of payload velocity error |dP_L - dP_ref| (same term).
        swing_per_rad: per rad of cable deviation from the reference formation, summed
            over both cables.
        effort: times mean(a^2) over the 6 action components (a in [-1, 1]).
        smoothness: times mean(((a - a_prev) / 2)^2) (in [0, 1]).
        alive: bonus per step that does not terminate.
    """

    tracking_per_m: float = 2.0
    tracking_per_m_s: float = 0.2
    swing_per_rad: float = 1.0
    effort: float = 0.05
    smoothness: float = 0.1
    alive: float = 1.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            check(is_num(v) and v >= 0, f"RewardWeights.{f.name}", "a finite number >= 0", v)


@dataclasses.dataclass(frozen=True)
class CostWeights:
    """``info["cost"] = sum_k weight_k * violation_k`` (violations in their own units).

    Attributes:
        tension_per_n: per N outside [tension_min_n, tension_max_n], summed over cables.
        tilt_per_deg: per deg of commanded tilt above tilt_max_deg, summed over UAVs.
        thrust_per_n: per N of |u_i| outside [thrust_min_n, thrust_max_n], summed.
        clearance_per_m: per m of horizontal UAV distance below clearance_m.
        cable_angle_per_deg: per deg of angle(q_i, e3) outside the cable-angle band, summed.
    """

    tension_per_n: float = 1.0
    tilt_per_deg: float = 0.1
    thrust_per_n: float = 0.1
    clearance_per_m: float = 10.0
    cable_angle_per_deg: float = 0.1

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            check(is_num(v) and v >= 0, f"CostWeights.{f.name}", "a finite number >= 0", v)


@dataclasses.dataclass(frozen=True)
class TerminationConfig:
    """When an episode terminates (crash / failure; the time limit is a truncation).

    Attributes:
        floor_height_m: payload or a UAV below this height -> ``"ground_contact"``.
        min_uav_distance_m: 3-D UAV-UAV distance below this -> ``"uav_collision"``.
        max_tilt_deg: a UAV's body z axis further than this from vertical ->
            ``"excessive_tilt"``.
        max_position_error_m: payload further than this from the reference ->
            ``"out_of_bounds"``.
        on_contact: any MuJoCo contact (floor, UAV-UAV, UAV-payload) -> ``"collision"``.
    """

    floor_height_m: float = 0.1
    min_uav_distance_m: float = 0.5
    max_tilt_deg: float = 75.0
    max_position_error_m: float = 3.0
    on_contact: bool = True

    def __post_init__(self) -> None:
        o = "TerminationConfig"
        check(is_num(self.floor_height_m), f"{o}.floor_height_m", "a finite number",
               self.floor_height_m)
        check(is_num(self.min_uav_distance_m) and self.min_uav_distance_m >= 0,
               f"{o}.min_uav_distance_m", "a finite number >= 0", self.min_uav_distance_m)
        check(is_num(self.max_tilt_deg) and 0 < self.max_tilt_deg <= 180,
               f"{o}.max_tilt_deg", "in (0, 180]", self.max_tilt_deg)
        check(is_num(self.max_position_error_m) and self.max_position_error_m > 0,
               f"{o}.max_position_error_m", "a finite number > 0", self.max_position_error_m)
        check(isinstance(self.on_contact, bool), f"{o}.on_contact", "a bool", self.on_contact)


def _range(owner: str, name: str, value: Any, low: float, strict: bool) -> None:
    if value is None:
        return
    ok = (isinstance(value, tuple) and len(value) == 2 and all(is_num(v) for v in value)
          and value[0] <= value[1] and (value[0] > low if strict else value[0] >= low))
    check(ok, f"{owner}.{name}",
           f"None or (low, high) with {'' if strict else '0 <= '}low <= high"
           f"{' and low > 0' if strict else ''}", value)


@dataclasses.dataclass(frozen=True)
class Randomization:
    """Domain randomisation, drawn at every ``reset`` from the env's ``np_random``.

    The *simulator* gets the drawn values; the task, the observation scales, the residual
    base controller and the safety projection keep the nominal model (``params``), as in the
    scenarios' model-mismatch variants. ``None`` keeps the scenario's value.

    Attributes:
        payload_mass_kg: (low, high) uniform true payload mass (kg).
        cable_length_m: (low, high) uniform true length of each cable, drawn independently (m).
        wind_speed_m_s: (low, high) uniform mean wind speed, horizontal, uniform heading (m/s);
            replaces the scenario's mean wind.
        gust_std_m_s: (low, high) uniform gust standard deviation (m/s).
        initial_offset_m: (3,) half-widths of a uniform box added to the scenario's initial
            payload offset (m).

    Changing masses or lengths edits the compiled MuJoCo model in place (body mass and
    inertia, tendon range, hover keyframe, then ``mj_setConst``: ~20 us), no rebuild.
    """

    payload_mass_kg: tuple[float, float] | None = None
    cable_length_m: tuple[float, float] | None = None
    wind_speed_m_s: tuple[float, float] | None = None
    gust_std_m_s: tuple[float, float] | None = None
    initial_offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        o = "Randomization"
        for name in ("payload_mass_kg", "cable_length_m", "wind_speed_m_s", "gust_std_m_s"):
            v = getattr(self, name)
            if isinstance(v, list):
                v = tuple(v)
                object.__setattr__(self, name, v)
            _range(o, name, v, 0.0, strict=name in ("payload_mass_kg", "cable_length_m"))
        off = tuple(self.initial_offset_m)
        check(len(off) == 3 and all(is_num(v) and v >= 0 for v in off),
               f"{o}.initial_offset_m", "three finite numbers >= 0 (m)", self.initial_offset_m)
        object.__setattr__(self, "initial_offset_m", tuple(float(v) for v in off))

    @property
    def physical(self) -> bool:
        """True if masses or lengths are randomised (the model is edited at reset)."""
        return self.payload_mass_kg is not None or self.cable_length_m is not None


@dataclasses.dataclass(frozen=True)
class ObservationScales:
    """Normalisation of the observation: each entry is divided by its scale.

    Attributes:
        position_m: payload position error (m).
        velocity_m_s: payload velocity error (m/s).
        acceleration_m_s2: reference acceleration; ``None`` = g (so hover reads 0).
        cable_rate_rad_s: cable angular velocities w_i (rad/s).
        body_rate_rad_s: UAV body rates (rad/s).
        tension: measured tensions are divided by the model's hover tension (1 at hover).

    Unit vectors (cable directions, body axes) and actions ([-1, 1]) are not scaled.
    """

    position_m: float = 1.0
    velocity_m_s: float = 2.0
    acceleration_m_s2: float | None = None
    cable_rate_rad_s: float = 5.0
    body_rate_rad_s: float = 10.0


OBSERVATION_SCALES = ObservationScales()
