"""The info contract of every slung-load env: flat keys, numbers and numpy arrays only.

Every env (single, tracking, both PettingZoo envs per agent, the native vector envs, and
with ``SafetyProjection`` / ``HardLimitMonitor`` installed) returns an ``info`` whose

- values are numpy scalars (``np.float64``, ``np.int64``), 0-d ``bool`` arrays (flags) or
  float64 / bool arrays of fixed shape: nothing else (no str, None, tuple, dict, list,
  Python float), so TorchRL, Tianshou, Minari, skrl and Gymnasium's vector batching read
  it without a wrapper;
- keys are the same at ``reset`` and at every ``step`` of an env (Gymnasium MuJoCo v5
  style). At reset the entries that describe a step (reward terms, cost, violations,
  clipping, applied thrust, expert label) are 0 and the state entries (``tension_n``,
  ``uav_tilt_deg``, ``time_s``, ``position_error_m``) are the initial state's.

The state entries are the true state's: ``tension_n`` (2,) the cable tensions (N),
``uav_tilt_deg`` (2,) each UAV's body tilt, the angle between its body z axis and the world
z axis (deg, ``body_tilt_deg``), ``position_error_m`` the payload's distance from the
reference (m).

Nested records are flattened to prefixed keys: ``reward_<term>`` (``REWARD_TERMS``;
``reward == sum of the reward_* entries``, see ``reward_terms_of``), ``violation_<name>_<unit>``
(``VIOLATION_NAMES``), ``domain_<field>`` (the episode's randomised domain, constant over an
episode), ``safety_<field>`` (the shield), ``hard_limit_<kind>`` (the training monitor).
Enumerations are integer codes with a name table: ``termination_code``
(``slung_env.envs.termination.TerminationReason``, ``TERMINATION_NAMES``),
``reference_family`` (``slung_env.scenarios.tracking_config.FAMILIES``), ``safety_status``
/ ``safety_fallback`` (``slung_env.wrappers.safety``). Strings stay env attributes
(``core.scenario.name``, ``core.simulator_warning``, ``core.base_message``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numba import njit

from slung_env.envs.costs import VIOLATION_NAMES
from slung_env.envs.rewards import REWARD_TERMS

__all__ = ["REWARD_PREFIX", "REWARD_INFO_KEYS", "VIOLATION_UNITS", "VIOLATION_INFO_KEYS",
           "DOMAIN_INFO_KEYS", "body_tilt_deg", "reward_key", "reward_terms_of", "violations_of",
           "flag", "as_entry", "fresh", "is_contract_value"]

REWARD_PREFIX = "reward_"
#: Unit suffix of each violation, in ``VIOLATION_NAMES`` order (``slung_env.envs.costs``).
VIOLATION_UNITS = ("n", "deg", "n", "m", "deg")
VIOLATION_INFO_KEYS = tuple(f"violation_{name}_{unit}"
                            for name, unit in zip(VIOLATION_NAMES, VIOLATION_UNITS, strict=True))
#: The domain entries of every env's info (the tracking task adds ``domain_rotor_efficiency``
#: and ``domain_noise_scale`` when it randomises the domain).
DOMAIN_INFO_KEYS = ("domain_payload_mass_kg", "domain_cable_length_m", "domain_wind_mean_m_s",
                    "domain_gust_std_m_s", "domain_initial_offset_m")


def body_tilt_deg(uav_rot_w: np.ndarray) -> np.ndarray:
    """(..., 2) angle between each UAV's body z axis and the world z axis (deg), from the
    attitudes ``uav_rot_w`` (..., 2, 3, 3) (body -> world): ``acos(R[2, 2])``. One compiled
    call (the single env's info pays it every step)."""
    rot = np.ascontiguousarray(uav_rot_w, dtype=np.float64)
    out = np.empty(rot.shape[:-2])
    _tilt_deg(rot.reshape(-1, 3, 3), out.reshape(-1))
    return out


@njit(cache=True)
def _tilt_deg(rot, out):  # pragma: no cover - numba
    for k in range(rot.shape[0]):
        out[k] = math.degrees(math.acos(min(1.0, max(-1.0, rot[k, 2, 2]))))


def reward_key(term: str) -> str:
    """The info key of reward term ``term`` (``"tracking"`` -> ``"reward_tracking"``)."""
    return REWARD_PREFIX + term


REWARD_INFO_KEYS = tuple(reward_key(t) for t in REWARD_TERMS)


def reward_terms_of(info: Mapping[str, Any]) -> dict[str, float]:
    """The reward terms of a step's info by name (``reward_`` prefix removed), in the order
    the env sums them: the task's terms, then the command hooks' (e.g. ``projection``)."""
    return {k[len(REWARD_PREFIX):]: float(v) for k, v in info.items()
            if k.startswith(REWARD_PREFIX)}


def violations_of(info: Mapping[str, Any]) -> dict[str, float]:
    """The constraint violations of a step's info by name (``VIOLATION_NAMES``)."""
    return {name: float(info[key]) for name, key in zip(VIOLATION_NAMES, VIOLATION_INFO_KEYS,
                                                         strict=True)}


def flag(value: Any) -> np.ndarray:
    """A 0-d bool array: the info form of a yes/no entry (``np.bool_`` would batch to an
    object array in Gymnasium's vector info, a Python bool has no dtype for TorchRL)."""
    return np.array(bool(value))


def as_entry(value: Any) -> Any:
    """``value`` as an info entry: an ``np.float64`` (a scalar) or a float64 array."""
    arr = np.array(value, dtype=np.float64)
    return np.float64(arr) if arr.ndim == 0 else arr


def fresh(entries: Mapping[str, Any]) -> dict[str, Any]:
    """``entries`` with every array copied: each info owns its arrays (Gymnasium's checker
    refuses infos that share objects; users keep infos in buffers)."""
    return {k: v.copy() if type(v) is np.ndarray else v for k, v in entries.items()}


def is_contract_value(value: Any) -> bool:
    """True if ``value`` may appear in an info: a numpy number or a numpy array of a
    numeric or bool dtype (``flag``)."""
    if isinstance(value, np.ndarray):
        return value.dtype.kind in "biuf"
    return isinstance(value, np.number)
