"""Gains and configuration of the DEA controller (``configs/controllers/dea.yaml``).

``DEAGains`` holds the error-dynamics coefficients (from closed-loop poles), ``DEAConfig``
the poles, the structural options and the singularity thresholds of ``DEAController``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from slung_env.config import dataclass_from_mapping

__all__ = ["DEAConfig", "DEAGains", "load_dea_config", "poles_to_coefficients"]

_SIXTH_OUTPUTS = ("q1x", "none")
_EXTENSION_INITS = ("static", "thrust")
_RATE_FLOWS = ("measured", "commanded")


def poles_to_coefficients(poles: Sequence[complex | float | str]) -> np.ndarray:
    """Coefficients [k_0, ..., k_{r-1}] of ``prod_j (s - p_j) = s^r + k_{r-1} s^{r-1} + ...``.

    Raises:
        ValueError: a pole is not in the open left half plane, or complex poles do not
            come in conjugate pairs.
    """
    p = np.array([complex(x) for x in poles])
    if p.size == 0 or not np.all(np.isfinite(p)):
        raise ValueError(f"poles must be a non-empty list of finite numbers; got {poles!r}")
    if not np.all(p.real < 0.0):
        raise ValueError(f"poles must have negative real parts (Hurwitz); got {poles!r}")
    c = np.poly(p)
    if np.max(np.abs(c.imag)) > 1e-9 * max(1.0, np.max(np.abs(c.real))):
        raise ValueError(f"complex poles must come in conjugate pairs; got {poles!r}")
    return np.ascontiguousarray(c.real[1:][::-1])


def _pole_table(value: Any, orders: tuple[int, ...],
                field: str) -> tuple[tuple[float | str, ...], ...]:
    """Normalise a pole spec: one list of poles (all channels) or three such lists."""
    allowed = " or ".join(str(o) for o in orders)
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise ValueError(f"{field} must be a list of {allowed} poles or 3 such lists; "
                         f"got {value!r}")
    rows = list(value)
    if rows and all(isinstance(r, Sequence) and not isinstance(r, str) for r in rows):
        table = [list(r) for r in rows]
        if len(table) != 3:
            raise ValueError(f"{field} must hold 3 lists (one per channel); got {value!r}")
    else:
        table = [rows] * 3
    if len({len(r) for r in table}) != 1:
        raise ValueError(f"{field}: all channels need the same number of poles; got {value!r}")
    out = []
    for r in table:
        if len(r) not in orders:
            raise ValueError(f"{field} needs {allowed} poles per channel; got {r!r}")
        poles_to_coefficients(r)
        # real poles as floats, complex ones as strings (YAML has no complex numbers)
        out.append(tuple(float(c.real) if c.imag == 0.0 else str(c)
                         for c in (complex(x) for x in r)))
    return tuple(out)


def _hurwitz(coeffs: np.ndarray) -> bool:
    return bool(np.all(np.roots(np.concatenate([[1.0], coeffs[::-1]])).real < 0.0))


@dataclasses.dataclass(frozen=True)
class DEAGains:
    """Error-dynamics coefficients.

    Attributes:
        payload: (3, 5) [k_I, k_0, k_1, k_2, k_3] per payload axis x, y, z:
            ``e'''' + k_3 e''' + k_2 e'' + k_1 e' + k_0 e + k_I int(e) = 0``. k_I = 0 for all
            axes is the plain DEA (4th-order error dynamics); k_I > 0 adds integral action
            (5th order), which removes the steady offset a payload-mass or thrust mismatch
            leaves in the model-based error chain. A (3, 4) array means k_I = 0.
        cable: (3, 2) [c_0, c_1] for the outputs q_2x, q_2y, q_1x
            (``e'' + c_1 e' + c_0 e = 0``).
    """

    payload: np.ndarray
    cable: np.ndarray

    def __post_init__(self) -> None:
        p = np.array(self.payload, dtype=float)
        c = np.array(self.cable, dtype=float)
        if p.shape == (3, 4):
            p = np.hstack([np.zeros((3, 1)), p])
        if p.shape != (3, 5) or not np.all(np.isfinite(p)):
            raise ValueError(f"DEAGains.payload must be a finite (3, 5) or (3, 4) array; "
                             f"got {p!r}")
        if c.shape != (3, 2) or not np.all(np.isfinite(c)):
            raise ValueError(f"DEAGains.cable must be a finite (3, 2) array; got {c!r}")
        ki = p[:, 0]
        if not (np.all(ki == 0.0) or np.all(ki > 0.0)):
            raise ValueError(f"DEAGains.payload: k_I must be 0 on all axes or > 0 on all; "
                             f"got {ki}")
        for name, rows in (("payload", p if np.all(ki > 0) else p[:, 1:]), ("cable", c)):
            for row in rows:
                if not _hurwitz(row):
                    raise ValueError(f"DEAGains.{name} row {row} is not Hurwitz")
        p.setflags(write=False)
        c.setflags(write=False)
        object.__setattr__(self, "payload", p)
        object.__setattr__(self, "cable", c)

    @property
    def has_integral(self) -> bool:
        """True when the payload channels have integral action (k_I > 0)."""
        return bool(self.payload[0, 0] > 0.0)

    @classmethod
    def from_poles(cls, payload_poles: Sequence[Sequence[Any]],
                   cable_poles: Sequence[Sequence[Any]]) -> DEAGains:
        """From per-channel pole lists: 3 lists of 4 (or 5, with integral action) for the
        payload axes and 3 lists of 2 for the cable outputs."""
        pay = np.array([poles_to_coefficients(r) for r in payload_poles])
        if pay.shape[1] not in (4, 5):
            raise ValueError(f"payload channels need 4 or 5 poles; got {payload_poles!r}")
        return cls(pay, np.array([poles_to_coefficients(r) for r in cable_poles]))

    def scaled(self, factor: float) -> DEAGains:
        """All poles multiplied by ``factor`` > 0 (bandwidth scaling, stays Hurwitz)."""
        if not (math.isfinite(factor) and factor > 0):
            raise ValueError(f"factor must be a finite number > 0; got {factor!r}")
        sp = factor ** (5 - np.arange(5))
        sc = factor ** (2 - np.arange(2))
        # Scaling every root by factor > 0 keeps a Hurwitz polynomial Hurwitz, so the
        # validation (np.roots per row) is skipped: this runs inside the AT-DEA loop.
        out = object.__new__(DEAGains)
        for name, value in (("payload", self.payload * sp), ("cable", self.cable * sc)):
            value.setflags(write=False)
            object.__setattr__(out, name, value)
        return out

    def poles(self) -> tuple[np.ndarray, np.ndarray]:
        """Closed-loop poles: (3, 4) or (3, 5) payload and (3, 2) cable, complex."""
        rows = self.payload if self.has_integral else self.payload[:, 1:]
        pp = np.array([np.roots(np.concatenate([[1.0], r[::-1]])) for r in rows])
        pc = np.array([np.roots(np.concatenate([[1.0], r[::-1]])) for r in self.cable])
        return pp, pc

    @property
    def chain_size(self) -> int:
        """Length of the error chain z: 18, or 21 with integral action."""
        return 21 if self.has_integral else 18

    def closed_loop_matrix(self) -> np.ndarray:
        """A_c - B_c K_e for the error chain z of ``DEADiagnostics.error_chain``: (18, 18), or
        (21, 21) with integral action (z then ends with the three integral errors)."""
        n = self.chain_size
        a = np.zeros((n, n))
        for ax in range(3):
            k = self.payload[ax]
            s = 4 * ax
            for j in range(3):
                a[s + j, s + j + 1] = 1.0
            a[s + 3, s:s + 4] = -k[1:]
            if self.has_integral:
                a[s + 3, 18 + ax] = -k[0]
                a[18 + ax, s] = 1.0
        for kk in range(3):
            s = 12 + 2 * kk
            a[s, s + 1] = 1.0
            a[s + 1, s:s + 2] = -self.cable[kk]
        return a


@dataclasses.dataclass(frozen=True)
class DEAConfig:
    """DEA controller configuration (``configs/controllers/dea.yaml``).

    Attributes:
        payload_poles_per_s: closed-loop poles (1/s) of each payload axis: one list (all axes)
            or 3 lists (x, y, z) of 4 poles, or of 5 for integral action on the position error
            (see ``DEAGains``). Complex poles as strings, e.g. "-3+1j".
        cable_poles_per_s: poles of the cable outputs q_2x, q_2y, q_1x: one list of 2 or 3 lists.
        sixth_output: "q1x" (square decoupling, default) or "none" (the paper's plain 5x6
            pseudo-inverse; unstable internal mode, for ablation only).
        extension_init: how ``reset(state)`` initialises (mu, dmu): "static" (mu such that the
            model acceleration is zero at the measured cables, dmu = 0) or "thrust" (mu from the
            measured thrust vectors R_i e3 sum(rotor thrusts), dmu = 0).
        min_cable_elevation_deg: a cable closer than this to the horizontal is singular (deg).
        min_cable_separation_deg: cables closer than this angle are collinear (deg).
        min_decoupling_det: minimum |det[q_1, q_2, n_1]| (unit vectors; 1 at hover).
        min_model_tension_n: minimum model tension of cable 1 (N) for the q_1x decoupling.
        min_reference_accel_m_s2: minimum |a_ref + g e3| for the formation to exist (m/s^2).
        thrust_rate_step_s: step (s) of the thrust-rate feed-forward ``thrust_rate_w``: the law
            is re-evaluated at the model-predicted state and reference this far ahead
            (a directional derivative along the model flow); 0 disables it.
        thrust_rate_flow: thrust driving that model flow: "measured" (``R_i e3 sum(rotor
            thrusts)`` from the state, falling back to the command when the state has no
            rotor data) or "commanded" (the ideal closed loop). The measured flow predicts
            how the command will actually move when the inner loop lags (near rotor
            saturation at low collective thrust on the figure-eight); why it is the
            default: ``docs/controllers.md``.
    """

    payload_poles_per_s: Any = (-0.5, -2.0, -2.4, -2.8, -3.2)
    cable_poles_per_s: Any = (-2.0, -2.6)
    sixth_output: str = "q1x"
    extension_init: str = "static"
    min_cable_elevation_deg: float = 5.0
    min_cable_separation_deg: float = 5.0
    min_decoupling_det: float = 0.05
    min_model_tension_n: float = 0.05
    min_reference_accel_m_s2: float = 0.5
    thrust_rate_step_s: float = 1e-5
    thrust_rate_flow: str = "measured"

    def __post_init__(self) -> None:
        o = "DEAConfig"
        object.__setattr__(self, "payload_poles_per_s",
                           _pole_table(self.payload_poles_per_s, (4, 5),
                                       f"{o}.payload_poles_per_s"))
        object.__setattr__(self, "cable_poles_per_s",
                           _pole_table(self.cable_poles_per_s, (2,), f"{o}.cable_poles_per_s"))
        if self.sixth_output not in _SIXTH_OUTPUTS:
            raise ValueError(f"{o}.sixth_output must be one of {_SIXTH_OUTPUTS}; "
                             f"got {self.sixth_output!r}")
        if self.thrust_rate_flow not in _RATE_FLOWS:
            raise ValueError(f"{o}.thrust_rate_flow must be one of {_RATE_FLOWS}; "
                             f"got {self.thrust_rate_flow!r}")
        if self.extension_init not in _EXTENSION_INITS:
            raise ValueError(f"{o}.extension_init must be one of {_EXTENSION_INITS}; "
                             f"got {self.extension_init!r}")
        for name, lo, hi in (("min_cable_elevation_deg", 0.0, 90.0),
                             ("min_cable_separation_deg", 0.0, 180.0),
                             ("min_decoupling_det", 0.0, 1.0),
                             ("min_model_tension_n", 0.0, math.inf),
                             ("min_reference_accel_m_s2", 0.0, math.inf),
                             ("thrust_rate_step_s", 0.0, 0.1)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (lo <= v < hi):
                raise ValueError(f"{o}.{name} must be a number in [{lo}, {hi}); got {v!r}")

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> DEAConfig:
        """From a mapping (parsed YAML); unknown keys are errors."""
        return dataclass_from_mapping(cls, data, "DEA config")

    def gains(self) -> DEAGains:
        return DEAGains.from_poles(self.payload_poles_per_s, self.cable_poles_per_s)

    def limits_array(self) -> np.ndarray:
        return np.array([
            math.sin(math.radians(self.min_cable_elevation_deg)),
            math.sin(math.radians(self.min_cable_separation_deg)),
            self.min_decoupling_det,
            self.min_model_tension_n,
            self.min_reference_accel_m_s2,
        ])


def load_dea_config(path: str | Path) -> DEAConfig:
    """Parse a DEA YAML file (e.g. ``configs/controllers/dea.yaml``) into a ``DEAConfig``."""
    with open(path, encoding="utf-8") as fh:
        data = yaml.safe_load(fh) or {}
    return DEAConfig.from_dict(data)
