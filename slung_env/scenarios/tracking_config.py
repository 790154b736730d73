"""Configuration of the tracking reference distribution (design §13), from ``configs/tasks``.

``configs/tasks/tracking.yaml`` holds one mapping with the keys of ``TrackingConfig`` (and an
optional ``notes`` string); nested sections are the family dataclasses below and
``FeasibilityEnvelope``. Unknown keys are errors naming the key and where it was found; bad
values raise ``ValueError`` naming the field and the allowed range. Ranges are ``[low, high]``
pairs, drawn uniformly.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from slung_env.config import check_keys, dataclass_from_mapping, read_yaml_file
from slung_env.resources import config_file
from slung_env.scenarios.feasibility import FeasibilityEnvelope

__all__ = [
    "FAMILIES",
    "FamilyWeights",
    "WaypointFamily",
    "LissajousFamily",
    "HoverFamily",
    "TrackingConfig",
    "TRACKING_CONFIG_FILE",
    "load_tracking_config",
]

#: The reference families, in the order of ``FamilyWeights``.
FAMILIES = ("waypoints", "lissajous", "hover")

#: The shipped configuration.
TRACKING_CONFIG_FILE = config_file("tasks/tracking.yaml")


def _num(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _range(owner: str, name: str, value: Any, lower: float = -math.inf,
           upper: float = math.inf, integer: bool = False) -> tuple:
    """Validate a [low, high] pair with lower <= low <= high <= upper; return a tuple."""
    kind = "integers" if integer else "numbers"
    ok = (isinstance(value, (tuple, list)) and len(value) == 2
          and all(_num(v) and (not integer or float(v).is_integer()) for v in value))
    ok = ok and lower <= value[0] <= value[1] <= upper
    if not ok:
        raise ValueError(f"{owner}.{name} must be [low, high], two finite {kind} with "
                         f"{lower:g} <= low <= high <= {upper:g}; got {value!r}")
    return (int(value[0]), int(value[1])) if integer else (float(value[0]), float(value[1]))


def _positive(owner: str, name: str, value: Any, upper: float = math.inf) -> float:
    if not (_num(value) and 0.0 < value <= upper):
        raise ValueError(f"{owner}.{name} must be a finite number in (0, {upper:g}]; "
                         f"got {value!r}")
    return float(value)


def _set_ranges(obj: Any, specs: dict[str, tuple]) -> None:
    o = type(obj).__name__
    for name, (lower, upper, *integer) in specs.items():
        object.__setattr__(obj, name, _range(o, name, getattr(obj, name), lower, upper,
                                             bool(integer)))


@dataclasses.dataclass(frozen=True)
class FamilyWeights:
    """Relative frequency of each family (>= 0, not all 0; normalised when drawing)."""

    waypoints: float = 0.4
    lissajous: float = 0.4
    hover: float = 0.2

    def __post_init__(self) -> None:
        for f in FAMILIES:
            v = getattr(self, f)
            if not (_num(v) and v >= 0.0):
                raise ValueError(f"FamilyWeights.{f} must be a finite number >= 0; got {v!r}")
        if sum(getattr(self, f) for f in FAMILIES) <= 0.0:
            raise ValueError(f"FamilyWeights: at least one of {list(FAMILIES)} must be > 0")

    def probabilities(self) -> tuple[float, float, float]:
        total = sum(getattr(self, f) for f in FAMILIES)
        return tuple(getattr(self, f) / total for f in FAMILIES)  # type: ignore[return-value]


@dataclasses.dataclass(frozen=True)
class WaypointFamily:
    """Rest-to-rest C4 waypoint sequences.

    Attributes:
        count: [low, high] number of waypoints, integers >= 1 (the sequence stops early once
            it fills the episode).
        xy_m: [low, high] of the waypoints' x and y (m).
        z_m: [low, high] of their z (m).
        peak_acceleration_m_s2: [low, high] of each move's peak acceleration (m/s^2), > 0;
            the move duration follows from it and the move length (unless ``min_move_s``).
        min_move_s: shortest move (s): short hops get this duration, and a lower peak.
        hold_s: [low, high] hold at every waypoint, the first included (s), >= 0.
    """

    count: tuple[int, int] = (2, 8)
    xy_m: tuple[float, float] = (-1.5, 1.5)
    z_m: tuple[float, float] = (1.0, 2.5)
    peak_acceleration_m_s2: tuple[float, float] = (1.0, 5.0)
    min_move_s: float = 2.0
    hold_s: tuple[float, float] = (0.0, 4.0)

    def __post_init__(self) -> None:
        _set_ranges(self, {"count": (1, 1000, True), "xy_m": (-100.0, 100.0),
                           "z_m": (-100.0, 100.0), "peak_acceleration_m_s2": (1e-3, 100.0),
                           "hold_s": (0.0, 1e3)})
        object.__setattr__(self, "min_move_s",
                           _positive("WaypointFamily", "min_move_s", self.min_move_s, 1e3))


@dataclasses.dataclass(frozen=True)
class LissajousFamily:
    """Lissajous / figure-eight paths entered from rest through the C4 time warp.

    Attributes:
        amplitude_xy_m: [low, high] of Ax and Ay (m), >= 0.
        amplitude_z_m: [low, high] of Az (m), >= 0.
        period_s: [low, high] period of the x and z motion (s), > 0.
        frequency_ratios: the values of k (y frequency / x frequency), drawn with equal
            probability; 1 draws ellipses, 2 figure-eights.
        center_xy_m: [low, high] of the centre's x and y (m).
        center_z_m: [low, high] of the centre's z (m).
        ramp_s: [low, high] of the time-warp ramp (s), > 0 and below the episode.
        peak_acceleration_m_s2: each amplitude is drawn in [low, min(high, a / W^2)] with W
            the axis's angular frequency, so no axis's steady peak acceleration exceeds
            this (m/s^2). The draw is then checked against the full envelope.
    """

    amplitude_xy_m: tuple[float, float] = (0.0, 1.8)
    amplitude_z_m: tuple[float, float] = (0.0, 0.3)
    period_s: tuple[float, float] = (3.0, 12.0)
    frequency_ratios: tuple[int, ...] = (1, 2)
    center_xy_m: tuple[float, float] = (-0.3, 0.3)
    center_z_m: tuple[float, float] = (1.3, 2.2)
    ramp_s: tuple[float, float] = (3.0, 6.0)
    peak_acceleration_m_s2: float = 7.0

    def __post_init__(self) -> None:
        o = "LissajousFamily"
        _set_ranges(self, {"amplitude_xy_m": (0.0, 100.0), "amplitude_z_m": (0.0, 100.0),
                           "period_s": (1e-2, 1e3), "center_xy_m": (-100.0, 100.0),
                           "center_z_m": (-100.0, 100.0), "ramp_s": (1e-2, 1e3)})
        ks = self.frequency_ratios
        if not (isinstance(ks, (tuple, list)) and ks
                and all(isinstance(k, int) and not isinstance(k, bool) and 1 <= k <= 10
                        for k in ks)):
            raise ValueError(f"{o}.frequency_ratios must be a non-empty list of integers in "
                             f"[1, 10]; got {ks!r}")
        object.__setattr__(self, "frequency_ratios", tuple(ks))
        object.__setattr__(self, "peak_acceleration_m_s2",
                           _positive(o, "peak_acceleration_m_s2", self.peak_acceleration_m_s2,
                                     100.0))


@dataclasses.dataclass(frozen=True)
class HoverFamily:
    """Hovers at a random point, started from a random offset.

    Attributes:
        xy_m: [low, high] of the hover point's x and y (m).
        z_m: [low, high] of its z (m).
        initial_offset_m: the payload starts offset by up to this on each axis (m), >= 0.
    """

    xy_m: tuple[float, float] = (-1.5, 1.5)
    z_m: tuple[float, float] = (1.0, 2.5)
    initial_offset_m: float = 0.3

    def __post_init__(self) -> None:
        _set_ranges(self, {"xy_m": (-100.0, 100.0), "z_m": (-100.0, 100.0)})
        v = self.initial_offset_m
        if not (_num(v) and 0.0 <= v <= 10.0):
            raise ValueError(f"HoverFamily.initial_offset_m must be in [0, 10] m; got {v!r}")
        object.__setattr__(self, "initial_offset_m", float(v))


@dataclasses.dataclass(frozen=True)
class TrackingConfig:
    """The tracking reference distribution.

    Attributes:
        weights: relative frequency of the families.
        duration_s: every draw lasts at least this long (s): the episode length it serves.
        waypoints, lissajous, hover: the families' ranges.
        envelope: the feasibility envelope every draw must satisfy (design §13's by default).
        max_attempts: draws of one family before giving up with an error (a distribution
            that rejects that much is badly shaped).
        held_out_distance_m: a draw whose path stays within this distance (m) of a held-out
            scenario's reference over their common time span is rejected; > 0.
    """

    weights: FamilyWeights = FamilyWeights()
    duration_s: float = 20.0
    waypoints: WaypointFamily = WaypointFamily()
    lissajous: LissajousFamily = LissajousFamily()
    hover: HoverFamily = HoverFamily()
    envelope: FeasibilityEnvelope = FeasibilityEnvelope.tracking()
    max_attempts: int = 200
    held_out_distance_m: float = 0.05

    def __post_init__(self) -> None:
        o = "TrackingConfig"
        for name, cls in (("weights", FamilyWeights), ("waypoints", WaypointFamily),
                          ("lissajous", LissajousFamily), ("hover", HoverFamily),
                          ("envelope", FeasibilityEnvelope)):
            if not isinstance(getattr(self, name), cls):
                raise ValueError(f"{o}.{name} must be a {cls.__name__}; "
                                 f"got {getattr(self, name)!r}")
        object.__setattr__(self, "duration_s", _positive(o, "duration_s", self.duration_s, 1e4))
        if self.lissajous.ramp_s[1] >= self.duration_s:
            raise ValueError(f"{o}.lissajous.ramp_s must stay below duration_s "
                             f"({self.duration_s:g} s); got {self.lissajous.ramp_s!r}")
        n = self.max_attempts
        if not (isinstance(n, int) and not isinstance(n, bool) and n >= 1):
            raise ValueError(f"{o}.max_attempts must be an integer >= 1; got {n!r}")
        object.__setattr__(self, "held_out_distance_m",
                           _positive(o, "held_out_distance_m", self.held_out_distance_m, 10.0))

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], where: str = "tracking config"
                     ) -> TrackingConfig:
        """Parse a mapping (parsed YAML); ``notes`` (a string) is allowed and ignored."""
        fields = {f.name for f in dataclasses.fields(cls)}
        check_keys(data, fields | {"notes"}, where)
        nested = {"weights": FamilyWeights, "waypoints": WaypointFamily,
                  "lissajous": LissajousFamily, "hover": HoverFamily}
        kwargs = {}
        for key, value in data.items():
            if key == "notes":
                continue
            if key == "envelope":  # fields left out keep the tracking envelope's values
                check_keys(value or {}, (f.name for f in dataclasses.fields(FeasibilityEnvelope)),
                           f"{where}: envelope")
                kwargs[key] = dataclasses.replace(FeasibilityEnvelope.tracking(), **(value or {}))
            elif key in nested:
                kwargs[key] = dataclass_from_mapping(nested[key], value or {}, f"{where}: {key}")
            else:
                kwargs[key] = value
        return cls(**kwargs)


def load_tracking_config(path: str | Path = TRACKING_CONFIG_FILE) -> TrackingConfig:
    """Load a tracking-distribution YAML (default: the shipped ``configs/tasks/tracking.yaml``)."""
    return TrackingConfig.from_mapping(read_yaml_file(path, "tracking config"), where=str(path))
