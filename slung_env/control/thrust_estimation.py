"""Vehicle-level estimate of the delivered thrust from measurable signals.

Each UAV i obeys ``m_i ddP_i = eta_i f_i b3_i - T_i q_i - m_i g e3 + d_i`` with ``f_i``
the collective thrust its motors are driven to (``SystemState.rotor_thrust_n`` summed:
the motor state after the lag) and ``eta_i`` the unknown thrust gain (rotor
efficiency; 1 = as modelled). The accelerometer measures the specific force
``s_i = R_i^T (ddP_i + g e3)``, so its body-z component gives

    y_i := m_i s_i,z + T_i (q_i . b3_i) = eta_i f_i + d_i . b3_i

from the accelerometer, the measured tension and cable direction, and the attitude. The
gain is estimated by least squares with exponential forgetting (time constant ``tau``):

    eta_i = sum_k lambda^(n-k) y_i,k f_i,k / sum_k lambda^(n-k) f_i,k^2,
    lambda = exp(-dt / tau),

started from a prior of weight ``prior_weight_s`` seconds of hover-level data at eta = 1.
After a step in the true gain the estimate's error decays like ``lambda^k`` (for a
roughly constant f), i.e. with time constant ``tau``; white measurement noise of std
``sigma_y`` leaves ``~ sigma_y / f sqrt((1 - lambda) / (1 + lambda))``. Cycles with
``f_i`` below ``min_thrust_n`` carry little information and are skipped. The external
force ``d_i . b3_i`` (wind) is not separated from the gain: with horizontal wind it
enters through the tilt only.

The command correction that uses it lives in ``slung_env.control.robust``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from slung_env.config import dataclass_from_mapping
from slung_env.model.params import SystemParams
from slung_env.sim.state import SystemState

__all__ = ["ThrustEstimationConfig", "ThrustGainEstimator", "MissingSensorError"]


class MissingSensorError(ValueError):
    """The state lacks a signal the estimator needs (names the field)."""


def _positive(owner: str, name: str, value: Any) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise ValueError(f"{owner}.{name} must be a finite number > 0; got {value!r}")


@dataclasses.dataclass(frozen=True)
class ThrustEstimationConfig:
    """Thrust-gain estimation and command correction (``thrust_estimation:`` in fusion.yaml).

    Attributes:
        enabled: run the estimator and correct the commands (``at-dea-robust`` forces it on).
        time_constant_s: forgetting time constant tau of the least squares (s).
        prior_weight_s: weight of the eta = 1 prior, in seconds of hover-level data (s).
        min_thrust_n: skip the update of a UAV whose motor thrust is below this (N).
        gain_min, gain_max: the estimate is clipped to [gain_min, gain_max].
        follow_thrust_limit: scale each UAV's QP thrust limit by min(eta_i, 1), so the
            projection only asks for thrust the vehicle can deliver.
    """

    enabled: bool = False
    time_constant_s: float = 0.1
    prior_weight_s: float = 0.05
    min_thrust_n: float = 2.0
    gain_min: float = 0.3
    gain_max: float = 1.2
    follow_thrust_limit: bool = True
    attitude_compensation: bool = True
    hold_bandwidth_below_gain: float = 0.9

    def __post_init__(self) -> None:
        o = "ThrustEstimationConfig"
        for name in ("enabled", "follow_thrust_limit", "attitude_compensation"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{o}.{name} must be true or false; got {getattr(self, name)!r}")
        for name in ("time_constant_s", "prior_weight_s", "min_thrust_n", "gain_min", "gain_max"):
            _positive(o, name, getattr(self, name))
        h = self.hold_bandwidth_below_gain
        if not (isinstance(h, (int, float)) and 0.0 <= h <= 1.0):
            raise ValueError(f"{o}.hold_bandwidth_below_gain must be a number in [0, 1]; "
                             f"got {h!r}")
        if not self.gain_min < 1.0 < self.gain_max:
            raise ValueError(f"{o}.gain_min, gain_max must satisfy 0 < gain_min < 1 < gain_max; "
                             f"got {self.gain_min!r}, {self.gain_max!r}")

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> ThrustEstimationConfig:
        return dataclass_from_mapping(cls, data, "thrust_estimation")


class ThrustGainEstimator:
    """Per-UAV thrust gain eta_i (delivered / commanded collective thrust), see module doc.

    Args:
        params: model parameters (UAV masses, hover thrusts for the prior).
        config: estimator settings.
        dt_s: update period (s); default the control period.
    """

    def __init__(self, params: SystemParams, config: ThrustEstimationConfig | None = None,
                 dt_s: float | None = None) -> None:
        self.config = ThrustEstimationConfig() if config is None else config
        self.dt_s = params.rates.control_dt_s if dt_s is None else float(dt_s)
        _positive("ThrustGainEstimator", "dt_s", self.dt_s)
        self._mass = params.uav_mass_kg.astype(float)
        self._lambda = math.exp(-self.dt_s / self.config.time_constant_s)
        f_hover = np.linalg.norm(params.hover_thrusts_w(), axis=1)
        # Prior: prior_weight_s / dt samples of hover-level data at eta = 1 (it is forgotten
        # like any sample, so it only steadies the first cycles).
        self._prior = f_hover**2 * (self.config.prior_weight_s / self.dt_s)
        self._num = np.empty(2)
        self._den = np.empty(2)
        self.gain = np.ones(2)
        self.reset()

    def reset(self) -> None:
        """Back to the prior (eta = 1)."""
        self._num[:] = self._prior
        self._den[:] = self._prior
        self.gain = np.ones(2)

    @staticmethod
    def delivered_thrust(state: SystemState, uav_mass_kg: np.ndarray) -> np.ndarray:
        """(2,) y_i = m_i s_i,z + T_i (q_i . b3_i) (N): the thrust the UAVs deliver, from the
        accelerometer, measured tension and cable direction, and attitude."""
        if state.uav_specific_force_b is None:
            raise MissingSensorError("state.uav_specific_force_b is None: thrust estimation needs "
                                     "each UAV's accelerometer")
        b3 = np.asarray(state.uav_rot_w)[:, :, 2]
        q_dot_b3 = np.sum(np.asarray(state.cable_dir) * b3, axis=1)
        return (uav_mass_kg * np.asarray(state.uav_specific_force_b)[:, 2]
                + np.asarray(state.tension_n) * q_dot_b3)

    def update(self, state: SystemState) -> np.ndarray:
        """Fold in one cycle's measurements; returns the gain estimate (2,) (a copy)."""
        y = self.delivered_thrust(state, self._mass)
        f = np.asarray(state.rotor_thrust_n).sum(axis=1)
        if not (np.all(np.isfinite(y)) and np.all(np.isfinite(f))):
            return self.gain.copy()  # hold through a bad sample
        use = f >= self.config.min_thrust_n
        lam = self._lambda
        self._num = np.where(use, lam * self._num + y * f, self._num)
        self._den = np.where(use, lam * self._den + f * f, self._den)
        c = self.config
        self.gain = np.clip(self._num / self._den, c.gain_min, c.gain_max)
        return self.gain.copy()
