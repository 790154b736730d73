"""The measurement noise of ``Simulator.measured_state``, over N states at once.

One implementation for the single simulator (N = 1) and the native vector env (N
sub-envs, ``slung_env.vector.noise``). A state's draws come from its simulator's
generator in this order: the cable directions (6, only when their deviation is > 0), the
payload position (3) and velocity (3), the cable rates (6), the UAV positions (6) and
velocities (6), the body rates (6), the tensions (2); ``noise_draws`` asks for them in one
``standard_normal`` call (a ``Generator`` produces the same numbers whether they are asked
for at once or in pieces, and ``normal(0, s, n)`` is ``0 + s z``). ``add_noise`` applies
them: each entry ``x + (0 + s z)``, the cable directions renormalised
(``q / |q|``), the tensions clipped at 0. The accelerometer has its own stream
(``Simulator``) and is not handled here.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from slung_env.sim.disturbances import NoiseConfig

__all__ = ["NOISE_DRAWS", "noise_sigmas", "noise_draw_count", "noise_draws", "add_noise"]

#: Draws per state: 6 cable directions (when on), then 32.
NOISE_DRAWS = 38
# columns of ``noise_sigmas``
_S_POS, _S_VEL, _S_DIR, _S_RATE, _S_BODY, _S_TEN = range(6)


def noise_sigmas(noise: NoiseConfig) -> np.ndarray:
    """(6,) the deviations ``add_noise`` reads: position (m), velocity (m/s), cable
    direction, cable rate (rad/s), body rate (rad/s), tension (N)."""
    return np.array([noise.position_m, noise.velocity_m_s, noise.cable_dir,
                     noise.cable_rate_rad_s, noise.body_rate_rad_s, noise.tension_n])


def noise_draw_count(noise: NoiseConfig) -> int:
    """The number of standard normal draws one state takes."""
    return NOISE_DRAWS - (0 if noise.cable_dir else 6)


def noise_draws(rng: np.random.Generator, count: int, out: np.ndarray) -> None:
    """``count`` standard normal draws from ``rng`` into ``out[:count]`` (float64)."""
    rng.standard_normal(out=out[:count])


@njit(cache=True)
def add_noise(active, sigma, z, payload_pos, payload_vel, cable_dir, cable_omega, uav_pos,
              uav_vel, uav_omega, tension):  # pragma: no cover - numba
    """Add the noise of every state e with ``active[e]``, in place.

    Args:
        active: (N,) bool; sigma: (N, 6) ``noise_sigmas``; z: (N, >= NOISE_DRAWS) the draws
            in the module's order (the cable directions' only where ``sigma[e, 2] > 0``).
        payload_pos, payload_vel: (N, 3); cable_dir, cable_omega, uav_pos, uav_vel,
            uav_omega: (N, 2, 3); tension: (N, 2): the measured state, a copy of the true
            one on entry (float64; views of a larger buffer are fine).
    """
    for e in range(active.shape[0]):
        if not active[e]:
            continue
        idx = 0
        if sigma[e, _S_DIR] != 0.0:
            for i in range(2):
                for j in range(3):
                    cable_dir[e, i, j] = cable_dir[e, i, j] + (0.0 + sigma[e, _S_DIR]
                                                               * z[e, idx + 3 * i + j])
            idx += 6
        for i in range(2):  # q / |q|, |q| = sqrt(q_x^2 + q_y^2 + q_z^2) as np.linalg.norm
            norm = math.sqrt(cable_dir[e, i, 0] * cable_dir[e, i, 0]
                             + cable_dir[e, i, 1] * cable_dir[e, i, 1]
                             + cable_dir[e, i, 2] * cable_dir[e, i, 2])
            for j in range(3):
                cable_dir[e, i, j] = cable_dir[e, i, j] / norm
        for j in range(3):
            payload_pos[e, j] = payload_pos[e, j] + (0.0 + sigma[e, _S_POS] * z[e, idx + j])
        idx += 3
        for j in range(3):
            payload_vel[e, j] = payload_vel[e, j] + (0.0 + sigma[e, _S_VEL] * z[e, idx + j])
        idx += 3
        idx = _add_pair(cable_omega, e, sigma[e, _S_RATE], z, idx)
        idx = _add_pair(uav_pos, e, sigma[e, _S_POS], z, idx)
        idx = _add_pair(uav_vel, e, sigma[e, _S_VEL], z, idx)
        idx = _add_pair(uav_omega, e, sigma[e, _S_BODY], z, idx)
        for j in range(2):  # np.maximum(t, 0): NaN and -0.0 pass through
            t = tension[e, j] + (0.0 + sigma[e, _S_TEN] * z[e, idx + j])
            tension[e, j] = t if (t >= 0.0 or t != t) else 0.0


@njit(cache=True)
def _add_pair(block, e, s, z, idx):  # pragma: no cover - numba
    """``block[e] += 0 + s z[e, idx:idx + 6]`` for a (N, 2, 3) block; returns idx + 6."""
    for i in range(2):
        for j in range(3):
            block[e, i, j] = block[e, i, j] + (0.0 + s * z[e, idx + 3 * i + j])
    return idx + 6
