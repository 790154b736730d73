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
from numba import njit

from slung_env.arrays import float_array
from slung_env.config import dataclass_from_mapping
from slung_env.model.params import SystemParams
from slung_env.sim.state import SystemState

__all__ = ["ThrustEstimationConfig", "ThrustGainEstimator", "MissingSensorError",
           "update_gain_rows"]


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
        attitude_compensation: pass eta to the inner loop (``ControlOutput.thrust_gain``),
            which divides its torque commands by it.
        tuner_bandwidth_max: cap of the AT-DEA tuner's bandwidth scale while estimating
            (AT-DEA's own cap is 1.2). On the figure-eight a scale above 1 diverged under
            several persistent disturbances once the tuner reached it (one UAV at 70 %,
            1 m/s wind with gusts, 0.45 kg payload; docs/robustness.md), and a weakened
            vehicle has no actuator headroom for more loop gain; H still adapts.
        reference_smoothing_s: half-width h (s) of the centred moving average the
            reference passes through before the DEA sees it (0: off; at most 1 s). It
            makes a C4 move onset C5, so the thrust-rate feed-forward ramps over 2h instead
            of stepping, and the inner loop's torque burst no longer saturates a weakened
            vehicle's rotors (``slung_env.scenarios.reference_smoothing``;
            docs/robustness.md).
    """

    enabled: bool = False
    time_constant_s: float = 0.1
    prior_weight_s: float = 0.05
    min_thrust_n: float = 2.0
    gain_min: float = 0.3
    gain_max: float = 1.2
    follow_thrust_limit: bool = True
    attitude_compensation: bool = True
    tuner_bandwidth_max: float = 1.0
    reference_smoothing_s: float = 0.075

    def __post_init__(self) -> None:
        o = "ThrustEstimationConfig"
        for name in ("enabled", "follow_thrust_limit", "attitude_compensation"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{o}.{name} must be true or false; got {getattr(self, name)!r}")
        for name in ("time_constant_s", "prior_weight_s", "min_thrust_n", "gain_min", "gain_max"):
            _positive(o, name, getattr(self, name))
        h = self.tuner_bandwidth_max
        if not (isinstance(h, (int, float)) and math.isfinite(h) and h >= 1.0):
            raise ValueError(f"{o}.tuner_bandwidth_max must be a finite number >= 1; "
                             f"got {h!r}")
        h = self.reference_smoothing_s
        if not (isinstance(h, (int, float)) and math.isfinite(h) and 0.0 <= h <= 1.0):
            raise ValueError(f"{o}.reference_smoothing_s must be a number in [0, 1] s; "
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
        c = self.config
        # One constant vector for the kernel (each argument costs dispatch time per cycle).
        self._consts = np.array([self._mass[0], self._mass[1], self._lambda, c.min_thrust_n,
                                 c.gain_min, c.gain_max])
        f_hover = np.linalg.norm(params.hover_thrusts_w(), axis=1)
        # Prior: prior_weight_s / dt samples of hover-level data at eta = 1 (it is forgotten
        # like any sample, so it only steadies the first cycles).
        self._prior = f_hover**2 * (self.config.prior_weight_s / self.dt_s)
        self._num = np.empty(2)
        self._den = np.empty(2)
        self.gain = np.ones(2)  # updated in place
        # Load the compiled update now (numba's cache costs ms on a first call, which would
        # otherwise land in the first control cycle); on scratch state.
        rot = np.broadcast_to(np.eye(3), (2, 3, 3)).copy()
        _update_delivered(np.zeros((2, 3)), rot, np.zeros((2, 3)), np.zeros(2),
                          np.ones((2, 4)), self._consts, np.ones(2), np.ones(2), np.ones(2))
        self.reset()

    @property
    def kernel_constants(self) -> np.ndarray:
        """(6,) the compiled update's constants: both UAV masses (kg), the forgetting factor
        lambda, ``min_thrust_n`` (N), ``gain_min`` and ``gain_max`` (for ``update_gain_rows``)."""
        return self._consts

    @property
    def prior(self) -> np.ndarray:
        """(2,) the prior's weight per UAV (N^2): the sums ``num`` and ``den`` at eta = 1."""
        return self._prior

    def reset(self, state: SystemState | None = None) -> None:
        """Back to the prior: eta = 1, or, given the episode's first measured ``state``, the
        gain that state measures (``delivered_thrust / f`` per UAV, clipped), with the same
        weight ``prior_weight_s``.

        A vehicle that is weak from the start is then corrected from the first cycle instead
        of after the forgetting time: starting from eta = 1 leaves it short of thrust for
        ~0.2 s, which on the staircase with one UAV at 85 % sags the payload ~3 cm and winds
        up the DEA's payload integrators (docs/robustness.md). A UAV whose motor thrust is
        below ``min_thrust_n``, or a non-finite reading, keeps eta = 1.
        """
        self._num[:] = self._prior
        self._den[:] = self._prior
        self.gain[:] = 1.0
        if state is None or state.uav_specific_force_b is None:
            return
        c = self.config
        y = self.delivered_thrust(state, self._mass)
        f = np.asarray(state.rotor_thrust_n, dtype=float).sum(axis=1)
        for i in range(2):
            if np.isfinite(y[i]) and np.isfinite(f[i]) and f[i] >= c.min_thrust_n:
                eta = min(max(y[i] / f[i], c.gain_min), c.gain_max)
                self._num[i] = self._prior[i] * eta
                self.gain[i] = eta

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
        """Fold in one cycle's measurements; returns the gain estimate (2,) (a copy).

        A non-finite sample leaves the estimate unchanged (held through a bad sample).
        """
        if state.uav_specific_force_b is None:
            raise MissingSensorError("state.uav_specific_force_b is None: thrust estimation needs "
                                     "each UAV's accelerometer")
        _update(float_array(state.uav_specific_force_b), float_array(state.uav_rot_w),
                float_array(state.cable_dir), float_array(state.tension_n),
                float_array(state.rotor_thrust_n), self._consts, self._num, self._den, self.gain)
        return self.gain.copy()

    def update_delivered(self, state: SystemState) -> tuple[np.ndarray, np.ndarray]:
        """``update``, and the rotor thrusts the vehicles deliver by the new estimate.

        Returns:
            (gain (2,) copy, delivered (2, 4) N: ``state.rotor_thrust_n`` row i times
            gain[i]), new arrays, from one compiled call (the robust controller's per-cycle
            path).
        """
        if state.uav_specific_force_b is None:
            raise MissingSensorError("state.uav_specific_force_b is None: thrust estimation needs "
                                     "each UAV's accelerometer")
        s = state
        return _update_delivered(float_array(s.uav_specific_force_b), float_array(s.uav_rot_w),
                                 float_array(s.cable_dir), float_array(s.tension_n),
                                 float_array(s.rotor_thrust_n), self._consts, self._num,
                                 self._den, self.gain)


@njit(cache=True)
def _update(accel_b, rot, q, tension, rotor, consts, num, den, gain):  # pragma: no cover - numba
    """One least-squares step per UAV, in place (the per-cycle path: ~1 us vs ~15 us numpy).

    ``consts`` = (m_1 kg, m_2 kg, lambda, min_thrust_n, gain_min, gain_max).
    """
    lam, min_f, g_lo, g_hi = consts[2], consts[3], consts[4], consts[5]
    for i in range(2):
        mass_i = consts[i]
        f = rotor[i, 0] + rotor[i, 1] + rotor[i, 2] + rotor[i, 3]
        qb3 = q[i, 0] * rot[i, 0, 2] + q[i, 1] * rot[i, 1, 2] + q[i, 2] * rot[i, 2, 2]
        y = mass_i * accel_b[i, 2] + tension[i] * qb3
        if not (np.isfinite(y) and np.isfinite(f)) or f < min_f:
            continue
        num[i] = lam * num[i] + y * f
        den[i] = lam * den[i] + f * f
        g = num[i] / den[i]
        gain[i] = g_lo if g < g_lo else (g_hi if g > g_hi else g)


@njit(cache=True)
def update_gain_rows(skip, accel_b, rot, q, tension, rotor, consts, num, den,
                     gain):  # pragma: no cover - numba
    """``_update`` for each of N estimators not in ``skip`` (N,) bool: the rows of
    accel_b (N, 2, 3), rot (N, 2, 3, 3), q (N, 2, 3), tension (N, 2), rotor (N, 2, 4) and of
    the estimator state num, den, gain (N, 2), updated in place (the vector env's path; the
    single env's is row 0 of N = 1)."""
    for e in range(accel_b.shape[0]):
        if not skip[e]:
            _update(accel_b[e], rot[e], q[e], tension[e], rotor[e], consts, num[e], den[e],
                    gain[e])


@njit(cache=True)
def _update_delivered(accel_b, rot, q, tension, rotor, consts, num, den,
                      gain):  # pragma: no cover - numba
    """``_update``, then (gain copy, rotor thrusts times the gain of their UAV)."""
    _update(accel_b, rot, q, tension, rotor, consts, num, den, gain)
    delivered = np.empty((2, rotor.shape[1]))
    for i in range(2):
        for k in range(rotor.shape[1]):
            delivered[i, k] = rotor[i, k] * gain[i]
    return gain.copy(), delivered
