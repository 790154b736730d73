"""Disturbances applied by the simulator (design §4), all seeded.

- Wind: a uniform wind velocity ``v_w(t) = mean + gust(t)``, where each gust axis is an
  Ornstein-Uhlenbeck process (first-order filtered white noise, i.e. the low-order
  Dryden form) with standard deviation ``gust_std_m_s`` and correlation time
  ``gust_time_constant_s``. Body j feels the force ``c_j v_w(t)`` (N), ``c_j`` its
  lumped drag gain (N s/m); the bodies' own airspeed is neglected (slow flight).
- Measurement noise: zero-mean Gaussian on the measured payload position/velocity,
  cable directions (re-normalised) and cable rates, UAV positions/velocities and body
  rates, measured tensions and the UAVs' accelerometers (specific force, body frame).
- Rotor efficiency: per-UAV thrust factor in (0, 1] on all four rotors (1 = healthy);
  the inner loop does not know it.
- Model mismatch (payload mass, cable length) is not a simulator disturbance: build the
  simulator from ``mismatched(params, ...)`` while the controller keeps ``params``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numba import njit

from slung_env.model.params import CableParams, PayloadParams, SystemParams

__all__ = ["WindConfig", "NoiseConfig", "DisturbanceConfig", "WindProcess", "mismatched",
           "advance_gusts"]


def _nonneg(owner: str, name: str, value: float) -> None:
    if not (math.isfinite(value) and value >= 0):
        raise ValueError(f"{owner}.{name} must be a finite number >= 0; got {value!r}")


@dataclasses.dataclass(frozen=True)
class WindConfig:
    """Wind disturbance.

    Attributes:
        mean_m_s: (3,) mean wind velocity, world frame (m/s).
        gust_std_m_s: standard deviation of each gust component (m/s).
        gust_time_constant_s: correlation time of the gusts (s).
        drag_n_s_m: (payload, uav0, uav1) force per unit wind speed (N s/m).
    """

    mean_m_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gust_std_m_s: float = 0.0
    gust_time_constant_s: float = 1.0
    drag_n_s_m: tuple[float, float, float] = (0.05, 0.15, 0.15)

    def __post_init__(self) -> None:
        o = "WindConfig"
        if len(tuple(self.mean_m_s)) != 3 or not np.all(np.isfinite(self.mean_m_s)):
            raise ValueError(f"{o}.mean_m_s must be three finite numbers; got {self.mean_m_s!r}")
        _nonneg(o, "gust_std_m_s", self.gust_std_m_s)
        if not (math.isfinite(self.gust_time_constant_s) and self.gust_time_constant_s > 0):
            raise ValueError(f"{o}.gust_time_constant_s must be a finite number > 0; "
                             f"got {self.gust_time_constant_s!r}")
        if len(tuple(self.drag_n_s_m)) != 3 or min(self.drag_n_s_m) < 0:
            raise ValueError(f"{o}.drag_n_s_m must be three numbers >= 0; got {self.drag_n_s_m!r}")

    @property
    def active(self) -> bool:
        return bool(np.any(self.mean_m_s)) or self.gust_std_m_s > 0


@dataclasses.dataclass(frozen=True)
class NoiseConfig:
    """Standard deviations of the measurement noise (0 disables each).

    Attributes:
        position_m, velocity_m_s: payload and UAV positions (m) and velocities (m/s).
        cable_dir: cable direction components (unit vector, re-normalised after).
        cable_rate_rad_s, body_rate_rad_s: cable and UAV body rates (rad/s).
        tension_n: measured tensions (N), clipped at 0 after.
        accelerometer_m_s2: each axis of each UAV's accelerometer (m/s^2).
    """

    position_m: float = 0.0
    velocity_m_s: float = 0.0
    cable_dir: float = 0.0
    cable_rate_rad_s: float = 0.0
    body_rate_rad_s: float = 0.0
    tension_n: float = 0.0
    accelerometer_m_s2: float = 0.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            _nonneg("NoiseConfig", f.name, getattr(self, f.name))
        # read every control step: computed once (not a field: not in eq, repr or asdict)
        object.__setattr__(self, "_active",
                           any(getattr(self, f.name) > 0 for f in dataclasses.fields(self)))

    @property
    def active(self) -> bool:
        return self._active


@dataclasses.dataclass(frozen=True)
class DisturbanceConfig:
    """All simulator-side disturbances.

    Attributes:
        wind: wind model.
        noise: measurement noise.
        rotor_efficiency: (uav0, uav1) thrust factor in (0, 1].
    """

    wind: WindConfig = WindConfig()
    noise: NoiseConfig = NoiseConfig()
    rotor_efficiency: tuple[float, float] = (1.0, 1.0)

    def __post_init__(self) -> None:
        eff = tuple(self.rotor_efficiency)
        if len(eff) != 2 or not all(math.isfinite(e) and 0 < e <= 1 for e in eff):
            raise ValueError("DisturbanceConfig.rotor_efficiency must be two numbers in (0, 1]; "
                             f"got {self.rotor_efficiency!r}")


class WindProcess:
    """Wind velocity with Ornstein-Uhlenbeck gusts, advanced at a fixed step.

    Args:
        config: wind configuration.
        dt_s: update period (s).
        rng: random generator (the env's ``np_random``).
    """

    def __init__(self, config: WindConfig, dt_s: float, rng: np.random.Generator) -> None:
        self.config = config
        self.rng = rng
        # Exact discretisation of the OU process keeps the variance independent of dt.
        self.phi = math.exp(-dt_s / config.gust_time_constant_s)
        self.noise_std = config.gust_std_m_s * math.sqrt(1.0 - self.phi**2)
        self.mean = np.asarray(config.mean_m_s, dtype=float)
        self.drag = np.asarray(config.drag_n_s_m, dtype=float)
        gust = rng.normal(0.0, config.gust_std_m_s, 3) if config.gust_std_m_s else np.zeros(3)
        # the N = 1 rows of ``advance_gusts``
        self._gust = gust.reshape(1, 3)
        self._rows = (np.ones(1, dtype=np.bool_), np.array([self.phi]),
                      np.array([self.noise_std]), self.mean.reshape(1, 3),
                      self.drag.reshape(1, 3))
        self._z = np.zeros((1, 3))

    @property
    def gust_m_s(self) -> np.ndarray:
        """(3,) the gust velocity (m/s, world)."""
        return self._gust[0]

    def step(self) -> np.ndarray:
        """Advance one step; returns the (3 bodies, 3) wind forces (N), world frame."""
        if self.noise_std > 0:
            self.rng.standard_normal(out=self._z[0])
        active, phi, std, mean, drag = self._rows
        out = np.empty((1, 3, 3))
        advance_gusts(active, phi, std, self._z, mean, drag, self._gust, out)
        return out[0]


@njit(cache=True)
def advance_gusts(active, phi, noise_std, z, mean, drag, gust, force):  # pragma: no cover
    """``WindProcess.step`` for every row e with ``active[e]``: ``g = phi g + (0 + s z)``
    (where ``s > 0``; ``z`` (N, 3) standard normal draws), then ``force[e, b] = drag_b
    (mean + g)`` for the bodies b = payload, uav0, uav1.

    Args:
        active: (N,) bool; phi, noise_std: (N,); z, mean, drag: (N, 3) (drag in N s/m per
            body); gust: (N, 3) m/s, updated in place; force: (N, 3, 3) N, written.
    """
    for e in range(active.shape[0]):
        if not active[e]:
            continue
        if noise_std[e] > 0:
            for j in range(3):
                gust[e, j] = phi[e] * gust[e, j] + (0.0 + noise_std[e] * z[e, j])
        for b in range(3):
            for j in range(3):
                force[e, b, j] = drag[e, b] * (mean[e, j] + gust[e, j])


def mismatched(params: SystemParams, payload_mass_kg: float | None = None,
               cable_length_m: tuple[float, float] | None = None) -> SystemParams:
    """Simulator parameters that differ from the controller's model ``params``."""
    out = params
    if payload_mass_kg is not None:
        out = out.replace(payload=dataclasses.replace(out.payload, mass_kg=payload_mass_kg))
    if cable_length_m is not None:
        out = out.replace(cables=dataclasses.replace(out.cables, length_m=tuple(cable_length_m)))
    assert isinstance(out.payload, PayloadParams) and isinstance(out.cables, CableParams)
    return out
