"""Termination of the slung-load task (true state; crashes are ``terminated``, never
``truncated``).

The task kernel decides the first five reasons; the core adds the two it learns from the
simulator (a MuJoCo warning, any contact when ``TerminationConfig.on_contact``). Every
step's ``info["termination_code"]`` is the ``TerminationReason`` as an ``np.int64`` (0 while
the episode runs); ``TERMINATION_NAMES[code]`` is its name.
"""

from __future__ import annotations

import enum
import math
from typing import Any

import numpy as np
from numba import njit

from slung_env.envs.config import TerminationConfig
from slung_env.envs.layout import FlatLayout

__all__ = ["TerminationReason", "TERMINATION_NAMES", "TERMINATION_CONSTANTS",
           "termination_constants", "termination_code", "termination_name"]


class TerminationReason(enum.IntEnum):
    """Why an episode ended; ``NONE`` (0) while it runs. ``info["termination_code"]``."""

    NONE = 0
    NON_FINITE_STATE = 1  #: observation, error, distance or tilt not finite
    GROUND_CONTACT = 2  #: payload or a UAV below ``floor_height_m``
    UAV_COLLISION = 3  #: UAV-UAV distance below ``min_uav_distance_m``
    EXCESSIVE_TILT = 4  #: a UAV body tilted beyond ``max_tilt_deg``
    OUT_OF_BOUNDS = 5  #: payload farther than ``max_position_error_m`` from the reference
    COLLISION = 6  #: any MuJoCo contact (``on_contact``)
    SIMULATOR_WARNING = 7  #: MuJoCo raised a warning (instability)


#: Lower-case name of each ``info["termination_code"]`` (index 0, ``"none"``: not terminated).
TERMINATION_NAMES = tuple(r.name.lower() for r in TerminationReason)


def termination_name(code: Any) -> str | None:
    """The name of a termination code (``TERMINATION_NAMES``), None for 0 (not terminated).

    Raises:
        ValueError: not a ``TerminationReason`` value.
    """
    value = int(code)
    if not 0 <= value < len(TERMINATION_NAMES):
        raise ValueError(f"termination code must be in [0, {len(TERMINATION_NAMES) - 1}] "
                         f"(TerminationReason); got {code!r}")
    return None if value == 0 else TERMINATION_NAMES[value]

TERMINATION_CONSTANTS = FlatLayout([("floor_height_m", 1), ("min_uav_distance_m", 1),
                                    ("max_tilt_deg", 1), ("max_position_error_m", 1)])
_NONE = int(TerminationReason.NONE)
_NON_FINITE = int(TerminationReason.NON_FINITE_STATE)
_GROUND = int(TerminationReason.GROUND_CONTACT)
_UAV_COLLISION = int(TerminationReason.UAV_COLLISION)
_TILT = int(TerminationReason.EXCESSIVE_TILT)
_BOUNDS = int(TerminationReason.OUT_OF_BOUNDS)


def termination_constants(config: TerminationConfig) -> np.ndarray:
    """(TERMINATION_CONSTANTS.size,) thresholds in layout order."""
    return np.array([getattr(config, name) for name in TERMINATION_CONSTANTS.names()],
                    dtype=float)


@njit(cache=True)
def termination_code(position_error_m, uav_distance_m, body_tilt_max_deg, lowest_z_m,
                     c):  # pragma: no cover - numba
    """``TerminationReason`` (as an int) from the true state's summary numbers and the
    thresholds ``c`` (``TERMINATION_CONSTANTS``), checked in the enum's order."""
    if not (math.isfinite(position_error_m) and math.isfinite(uav_distance_m)
            and math.isfinite(body_tilt_max_deg)):
        return _NON_FINITE
    if lowest_z_m < c[0]:
        return _GROUND
    if uav_distance_m < c[1]:
        return _UAV_COLLISION
    if body_tilt_max_deg > c[2]:
        return _TILT
    if position_error_m > c[3]:
        return _BOUNDS
    return _NONE
