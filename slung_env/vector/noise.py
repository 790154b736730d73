"""Sensor noise of the native vector env: ``Simulator.measured_state`` for N sub-envs.

Each sub-env's noise draws come from its own simulator's generator, in
``measured_state``'s order (cable directions when their deviation is > 0, payload
position, payload velocity, cable rates, UAV positions, UAV velocities, body rates,
tensions), drawn in one ``standard_normal`` call per sub-env: a ``Generator`` produces
the same numbers whether they are asked for at once or in pieces, and
``normal(0, s, n)`` is ``0 + s z``. ``add_noise_rows`` then applies them to the (N, 64)
state buffer in one kernel call, with ``measured_state``'s arithmetic (tested equal to it,
``tests/vector``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from slung_env.sim.disturbances import NoiseConfig

__all__ = ["NOISE_DRAWS", "NoiseRows", "add_noise_rows"]

#: Draws per sub-env and step: 6 cable directions (when on), then 32.
NOISE_DRAWS = 38
# the buffer's column of each noisy block (``buffers.state_views``) and its draw count
_PAYLOAD_POS, _PAYLOAD_VEL, _CABLE_DIR, _CABLE_RATE = 0, 3, 6, 12
_UAV_POS, _UAV_VEL, _BODY_RATE, _TENSION = 18, 24, 48, 54
# sigma columns
_S_POS, _S_VEL, _S_DIR, _S_RATE, _S_BODY, _S_TEN = range(6)


@njit(cache=True)
def _add(buf_row, col, count, z, idx, sigma):  # pragma: no cover - numba
    for j in range(count):
        buf_row[col + j] = buf_row[col + j] + (0.0 + sigma * z[idx + j])
    return idx + count


@njit(cache=True)
def add_noise_rows(mbuf, active, sigma, z):  # pragma: no cover - numba
    """Add each active sub-env's noise to its row of ``mbuf`` (N, 64), a copy of the true
    state, in place.

    Args:
        active: (N,) bool, the sub-envs whose noise is on this episode.
        sigma: (N, 6) deviations (position m, velocity m/s, cable direction, cable rate
            rad/s, body rate rad/s, tension N).
        z: (N, NOISE_DRAWS) standard normal draws in ``measured_state``'s order (the
            cable-direction draws first only where ``sigma[e, 2] > 0``).
    """
    for e in range(mbuf.shape[0]):
        if not active[e]:
            continue
        row = mbuf[e]
        idx = 0
        if sigma[e, _S_DIR] != 0.0:
            idx = _add(row, _CABLE_DIR, 6, z[e], idx, sigma[e, _S_DIR])
        for i in range(2):  # q / |q|, |q| = sqrt(q_x^2 + q_y^2 + q_z^2) as np.linalg.norm
            c = _CABLE_DIR + 3 * i
            norm = math.sqrt(row[c] * row[c] + row[c + 1] * row[c + 1]
                             + row[c + 2] * row[c + 2])
            for j in range(3):
                row[c + j] = row[c + j] / norm
        idx = _add(row, _PAYLOAD_POS, 3, z[e], idx, sigma[e, _S_POS])
        idx = _add(row, _PAYLOAD_VEL, 3, z[e], idx, sigma[e, _S_VEL])
        idx = _add(row, _CABLE_RATE, 6, z[e], idx, sigma[e, _S_RATE])
        idx = _add(row, _UAV_POS, 6, z[e], idx, sigma[e, _S_POS])
        idx = _add(row, _UAV_VEL, 6, z[e], idx, sigma[e, _S_VEL])
        idx = _add(row, _BODY_RATE, 6, z[e], idx, sigma[e, _S_BODY])
        for j in range(2):
            t = row[_TENSION + j] + (0.0 + sigma[e, _S_TEN] * z[e, idx + j])
            row[_TENSION + j] = t if t > 0.0 else 0.0


class NoiseRows:
    """The per-episode noise settings of N sub-envs and their per-step draws.

    Args:
        num_envs: N.
    """

    def __init__(self, num_envs: int) -> None:
        self.active = np.zeros(num_envs, dtype=np.bool_)
        self.sigma = np.zeros((num_envs, 6))
        self.draws = np.zeros(num_envs, np.int64)
        self.z = np.zeros((num_envs, NOISE_DRAWS))
        self.ids = np.zeros(0, np.int64)

    def set_episode(self, k: int, noise: NoiseConfig) -> None:
        """Sub-env k's noise for its new episode."""
        self.active[k] = noise.active
        self.sigma[k] = (noise.position_m, noise.velocity_m_s, noise.cable_dir,
                         noise.cable_rate_rad_s, noise.body_rate_rad_s, noise.tension_n)
        self.draws[k] = NOISE_DRAWS - (0 if noise.cable_dir else 6)
        self.ids = np.flatnonzero(self.active)

    def apply(self, mbuf: np.ndarray, rngs: list[np.random.Generator],
              stepped: np.ndarray) -> None:
        """Draw the noise of every active stepped sub-env from ``rngs[k]`` (its simulator's
        generator) and add it to ``mbuf`` (a copy of the true state buffer)."""
        active = self.active & stepped
        for k in self.ids:
            if active[k]:
                rngs[k].standard_normal(out=self.z[k, :self.draws[k]])
        add_noise_rows(mbuf, active, self.sigma, self.z)
