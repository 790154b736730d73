"""The tracking task's ``action.thrust_gain_compensation``: each vehicle's command divided by
its own estimate of its thrust gain.

A UAV whose rotors deliver ``eta_i < 1`` of the thrust they are driven to (a worn or damaged
rotor: the tracking task's ``rotor_efficiency`` draws go down to 75 %) falls short of every
command by ``(1 - eta_i) |u_i|``; with the option on, the action interface sends
``u_i / eta_hat_i`` and its thrust rate ``du_i / eta_hat_i`` instead of ``u_i`` and ``du_i``
(after the action mapping and the thrust-rate rule, before the command hooks: the safety
projection sees, and limits, the corrected command), so the vehicle delivers ``(eta_i /
eta_hat_i) u_i``. ``eta_hat_i`` is the vehicle-level estimator of ``at-dea-robust``
(``slung_env.control.thrust_estimation``: least squares with forgetting on the
accelerometer, the measured tension and cable direction, the attitude and the motor
thrust, default ``ThrustEstimationConfig``): only signals the vehicle measures, so it is
part of the action interface, not privileged information. It starts every episode at the
prior (``eta_hat = 1``) and folds in each step's measured state after the step, so the
command of step k uses the measurements up to step k. The inner loop is not told the
estimate (its torque commands are a nominal vehicle's): the native vector env's batched
physics has no per-UAV gain input.

``ThrustCompensation`` keeps N estimators (N = 1 in the single env and a saved policy's
controller, N sub-envs in the vector env) and runs both steps, the update and the
correction, as one kernel over its rows.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from slung_env.control.thrust_estimation import (
    ThrustEstimationConfig,
    ThrustGainEstimator,
    update_gain_rows,
)
from slung_env.model.params import SystemParams
from slung_env.sim.state import SystemState

__all__ = ["ThrustCompensation", "compensate_rows"]


@njit(cache=True)
def compensate_rows(u, du, gain, skip):  # pragma: no cover - numba
    """``u[e, i] /= gain[e, i]`` and ``du[e, i] /= gain[e, i]`` for every row e not in
    ``skip``: commands u (N, 2, 3) N, thrust rates du (N, 2, 3) N/s, gains (N, 2), in
    place."""
    for e in range(u.shape[0]):
        if skip[e]:
            continue
        for i in range(2):
            g = gain[e, i]
            for j in range(3):
                u[e, i, j] /= g
                du[e, i, j] /= g


class ThrustCompensation:
    """N thrust-gain estimators and the command correction that uses them (module doc).

    Args:
        params: the nominal model (UAV masses; hover thrusts for the estimator's prior).
        dt: control period (s).
        n: number of rows (envs).

    Attributes:
        gain: (n, 2) current estimates ``eta_hat`` (updated in place).
    """

    def __init__(self, params: SystemParams, dt: float, n: int = 1) -> None:
        one = ThrustGainEstimator(params, ThrustEstimationConfig(), dt)
        self._consts = one.kernel_constants
        self._prior = one.prior.copy()
        self.num = np.empty((n, 2))
        self.den = np.empty((n, 2))
        self.gain = np.ones((n, 2))
        self._all = np.zeros(n, dtype=np.bool_)  # "skip none"
        self._one = np.zeros(1, dtype=np.bool_)
        self._rate = np.zeros((1, 2, 3))
        self.reset()

    def reset(self, rows: int | np.ndarray | None = None) -> None:
        """Back to the prior (``eta_hat = 1``) for ``rows`` (an index or a mask; None: all)."""
        sel = slice(None) if rows is None else rows
        self.num[sel] = self._prior
        self.den[sel] = self._prior
        self.gain[sel] = 1.0

    def update(self, skip: np.ndarray, accel_b: np.ndarray, rot: np.ndarray, q: np.ndarray,
               tension: np.ndarray, rotor: np.ndarray) -> None:
        """Fold one step's measurements into every row not in ``skip`` (N,) bool: accel_b
        (N, 2, 3) m/s^2 body, rot (N, 2, 3, 3), q (N, 2, 3), tension (N, 2) N, rotor
        (N, 2, 4) N (the motor thrusts)."""
        update_gain_rows(skip, accel_b, rot, q, tension, rotor, self._consts, self.num,
                         self.den, self.gain)

    def update_state(self, state: SystemState) -> None:
        """``update`` of row 0 from a measured ``state`` (N = 1)."""
        s = state
        update_gain_rows(self._one, np.asarray(s.uav_specific_force_b, float)[None],
                         np.asarray(s.uav_rot_w, float)[None],
                         np.asarray(s.cable_dir, float)[None],
                         np.asarray(s.tension_n, float)[None],
                         np.asarray(s.rotor_thrust_n, float)[None], self._consts, self.num,
                         self.den, self.gain)

    def apply(self, u: np.ndarray, du: np.ndarray, skip: np.ndarray | None = None) -> None:
        """Divide the commands u (N, 2, 3) and rates du (N, 2, 3) of the rows not in
        ``skip`` (None: every row) by their UAVs' estimates, in place."""
        compensate_rows(u, du, self.gain, self._all if skip is None else skip)

    def apply_one(self, u: np.ndarray, rate: np.ndarray | None) -> np.ndarray | None:
        """Row 0: ``u`` (2, 3) divided in place; returns the divided copy of ``rate``
        (2, 3), or None for None."""
        du = self._rate
        du[0] = 0.0 if rate is None else rate
        compensate_rows(u[None], du, self.gain, self._one)
        return None if rate is None else du[0].copy()
