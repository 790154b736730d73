"""Per-env reference tables of the tracking task, a window of steps at a time.

Each tracking episode has its own reference (``TrackingTask``). What a step of env k (one
of N; N = 1 in the single env, which reads the same tables through ``TrackingAdapter``)
needs from its reference is a function of its step count s only: the feed-forward action
origin and its analytic rate at ``s dt`` (before the step), the reference derivatives, the
lookahead positions and the formation (``q*``, ``dq*``, the tension ratio of the
formation-relative observation) at ``(s + 1) dt`` (after it). ``ReferenceWindows``
samples them for ``WINDOW_STEPS`` steps at a time with the references' compiled
``sample_many`` (one call per quantity), when the episode starts and whenever an env runs
past its window, so a reset costs a window (not the episode) and a step reads rows.

Every value is the direct per-sample call's bit for bit: the times are ``s * dt`` and
``s * dt + h`` as the core forms them, ``sample_many`` runs the same compiled kernel as
``sample``, and ``feedforward_thrust_table`` is ``tracking.feedforward_thrust_w`` over a stack of
samples, on the same compiled formation (tested equal to it, ``tests/vector``).
"""

from __future__ import annotations

import inspect
import math

import numpy as np
from numba import njit

from slung_env.envs.tracking import LOOKAHEAD_S, feedforward_rate_w
from slung_env.model.kernels import FREE_FALL_TOL, formation
from slung_env.model.params import SystemParams
from slung_env.scenarios.formation import formation_reference
from slung_env.scenarios.references import PayloadReference

__all__ = ["WINDOW_STEPS", "ReferenceWindows", "feedforward_thrust_table",
           "feedforward_rate_table", "formation_table"]

#: Steps per window (1.28 s at 200 Hz): a refill samples ~(1 + 4) x 257 reference times.
WINDOW_STEPS = 256
_H = np.array(LOOKAHEAD_S, dtype=np.float64)
#: The central-difference half step of ``feedforward_rate_w`` (s).
_RATE_STEP_S = float(inspect.signature(feedforward_rate_w).parameters["step_s"].default)


@njit(cache=True, error_model="numpy")
def _formations(derivs, q_hover, g, min_force, q, dq, ddq):  # pragma: no cover - numba
    """``formation`` of every sample of ``derivs`` (M, 5, 3) into ``q``, ``dq``, ``ddq``
    (M, 2, 3).

    Returns:
        The index of the first sample whose formation is undefined, or -1.
    """
    for s in range(derivs.shape[0]):
        status, q_s, dq_s, ddq_s = formation(derivs[s, 2], derivs[s, 3], derivs[s, 4],
                                             q_hover, g, min_force)
        if status != 0:
            return s
        q[s] = q_s
        dq[s] = dq_s
        ddq[s] = ddq_s
    return -1


def formation_table(derivs: np.ndarray, params: SystemParams
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The formation of each reference sample of ``derivs`` (M, 5, 3): (q*, dq*, ddq*) each
    (M, 2, 3) (``formation_reference`` per sample, the same compiled kernel) and the (M,)
    tension ``formation_tension_n`` (N, its arithmetic in its order).

    Raises:
        ValueError: a sample whose formation is undefined (``formation_reference``'s
            message for that sample).
    """
    d = np.ascontiguousarray(derivs, dtype=np.float64)
    m_samples = d.shape[0]
    g = params.gravity_m_s2
    q = np.empty((m_samples, 2, 3))
    dq = np.empty((m_samples, 2, 3))
    ddq = np.empty((m_samples, 2, 3))
    bad = _formations(d, np.ascontiguousarray(params.hover_cable_dirs, dtype=np.float64), g,
                      FREE_FALL_TOL * g, q, dq, ddq)
    if bad >= 0:
        formation_reference(d[bad], params)  # raises with the reason
    # formation_tension_n per sample, its arithmetic in its order (~10 us a call otherwise)
    half_angle = math.radians(params.formation_half_angle_deg)
    magnitude = np.array([math.hypot(x, y, z + g) for x, y, z in d[:, 2].tolist()])
    tension = params.payload.mass_kg * magnitude / (2.0 * math.cos(half_angle))
    return q, dq, ddq, tension


def feedforward_thrust_table(derivs: np.ndarray, params: SystemParams) -> np.ndarray:
    """(M, 2, 3) ``feedforward_thrust_w`` of each reference sample of ``derivs`` (M, 5, 3) (N).

    The same operations in the same order, on the same compiled formation (and
    ``formation_tension_n``'s arithmetic), so each row is bit-identical to
    ``feedforward_thrust_w(derivs[s], params)`` (tested).

    Raises:
        ValueError: a sample whose formation is undefined (``formation_reference``'s
            message for that sample).
    """
    return _feedforward_of(np.ascontiguousarray(derivs, dtype=np.float64),
                           *formation_table(derivs, params), params)


def _feedforward_of(d: np.ndarray, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray,
                    tension: np.ndarray, params: SystemParams) -> np.ndarray:
    f = d[:, 2].copy()
    f[:, 2] += params.gravity_m_s2
    m = params.uav_mass_kg[:, None]
    lengths = np.asarray(params.cable_length_m, dtype=float)[:, None]
    return m * (f[:, None, :] + lengths * ddq) + tension[:, None, None] * q


def feedforward_rate_table(reference: PayloadReference, times_s: np.ndarray,
                           params: SystemParams) -> np.ndarray:
    """(M, 2, 3) ``feedforward_rate_w(reference, t, params)`` at each of the times (N/s)."""
    t = np.asarray(times_s, dtype=np.float64)
    lo = np.maximum(t - _RATE_STEP_S, 0.0)
    hi = t + _RATE_STEP_S
    return ((feedforward_thrust_table(reference.sample_many(hi), params)
             - feedforward_thrust_table(reference.sample_many(lo), params))
            / (hi - lo)[:, None, None])


class ReferenceWindows:
    """Rows ``start[k] .. start[k] + WINDOW_STEPS`` of each sub-env's reference quantities.

    Args:
        num_envs: N; dt: control period (s); params: the nominal model (feed-forward).
        window_steps: W, steps per window (>= 1).
        feedforward: keep the feed-forward thrust table (feedforward action mode, the
            formation-relative observation).
        feedforward_rate: keep its analytic rate too (``command_rate="action"``,
            ``"reference"``, ``"filtered"``; ``observation="formation_rates"``).
        formation: keep the formation tables of the formation-relative observation.

    Attributes (row r of sub-env k is step ``start[k] + r``, time ``(start[k] + r) dt``):
        derivs: (N, W + 1, 5, 3) reference samples; lookahead: (N, W + 1, H, 3) reference
        positions at ``t + LOOKAHEAD_S``; feedforward, feedforward_rate: (N, W + 1, 2, 3) or
        None; formation_dir, formation_rate: (N, W + 1, 2, 3) ``q*``, ``dq*`` (1/s) or None;
        tension_ratio: (N, W + 1, 2) hover tension / formation tension, or None; start: (N,)
        int64.
    """

    def __init__(self, num_envs: int, dt: float, params: SystemParams,
                 window_steps: int = WINDOW_STEPS, feedforward: bool = False,
                 feedforward_rate: bool = False, formation: bool = False) -> None:
        if not (isinstance(window_steps, int) and window_steps >= 1):
            raise ValueError(f"window_steps must be an integer >= 1; got {window_steps!r}")
        n, rows = num_envs, window_steps + 1
        self.dt = float(dt)
        self.params = params
        self.window_steps = window_steps
        self.start = np.zeros(n, np.int64)
        self.derivs = np.zeros((n, rows, 5, 3))
        self.lookahead = np.zeros((n, rows, len(LOOKAHEAD_S), 3))
        self.feedforward = np.zeros((n, rows, 2, 3)) if feedforward else None
        self.feedforward_rate = np.zeros((n, rows, 2, 3)) if feedforward_rate else None
        self.formation_dir = np.zeros((n, rows, 2, 3)) if formation else None
        self.formation_rate = np.zeros((n, rows, 2, 3)) if formation else None
        self.tension_ratio = np.zeros((n, rows, 2)) if formation else None
        self._hover_tension = np.asarray(params.hover_tension_n, dtype=float)
        self._envs = np.arange(n)

    def fill(self, k: int, reference: PayloadReference, first_step: int) -> None:
        """Sample sub-env k's window from step ``first_step`` on."""
        rows = self.window_steps + 1
        t = np.arange(first_step, first_step + rows) * self.dt  # s * dt, as the single env
        self.start[k] = first_step
        self.derivs[k] = reference.sample_many(t)
        ahead = reference.sample_many((t[:, None] + _H[None, :]).ravel())
        self.lookahead[k] = ahead[:, 0].reshape(rows, len(LOOKAHEAD_S), 3)
        if self.feedforward is not None or self.formation_dir is not None:
            q, dq, ddq, tension = formation_table(self.derivs[k], self.params)
            if self.feedforward is not None:
                self.feedforward[k] = _feedforward_of(self.derivs[k], q, dq, ddq, tension,
                                                      self.params)
            if self.formation_dir is not None:
                self.formation_dir[k] = q
                self.formation_rate[k] = dq
                # formation_relative's np.asarray(hover_tension_n) / formation_tension_n
                self.tension_ratio[k] = self._hover_tension[None, :] / tension[:, None]
        if self.feedforward_rate is not None:
            self.feedforward_rate[k] = feedforward_rate_table(reference, t, self.params)

    def row(self, k: int, reference: PayloadReference, step: int) -> int:
        """Env k's row of step ``step``; its window is refilled from ``step`` on first when
        the step lies outside it (the single env's path: one env, read a step at a time)."""
        r = step - int(self.start[k])
        if r < 0 or r > self.window_steps:
            self.fill(k, reference, step)
            r = 0
        return r

    def stale(self, steps: np.ndarray, skip: np.ndarray) -> np.ndarray:
        """Sub-envs not in ``skip`` whose next step (``steps + 1``) lies past their window."""
        return np.flatnonzero((steps + 1 - self.start > self.window_steps) & ~skip)

    def rows(self, steps: np.ndarray) -> np.ndarray:
        """(N,) row of each sub-env's step ``steps`` (>= its window start; clipped to the
        window's end: rows of sub-envs that do not step are not read)."""
        return np.minimum(steps - self.start, self.window_steps)

    def gather(self, table: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """(N, ...) ``table[k, rows[k]]`` of every sub-env."""
        return table[self._envs, rows]
