"""Sensor noise of the native vector env: ``Simulator.measured_state`` for N sub-envs.

Each sub-env's draws come from its own simulator's generator, in the order of
``slung_env.sim.sensor_noise`` (one ``standard_normal`` call per sub-env); the noise is then
applied to the views of the (N, 64) measured-state buffer in one call of the same
``add_noise`` that ``Simulator.measured_state`` calls with N = 1.
"""

from __future__ import annotations

import numpy as np

from slung_env.sim.disturbances import NoiseConfig
from slung_env.sim.sensor_noise import NOISE_DRAWS, add_noise, noise_draw_count, noise_sigmas
from slung_env.vector.buffers import state_views

__all__ = ["NoiseRows"]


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
        self.sigma[k] = noise_sigmas(noise)
        self.draws[k] = noise_draw_count(noise)
        self.ids = np.flatnonzero(self.active)

    def apply(self, mbuf: np.ndarray, rngs: list[np.random.Generator],
              stepped: np.ndarray) -> None:
        """Draw the noise of every active stepped sub-env from ``rngs[k]`` (its simulator's
        generator) and add it to ``mbuf`` (N, 64), a copy of the true state buffer."""
        active = self.active & stepped
        for k in self.ids:
            if active[k]:
                rngs[k].standard_normal(out=self.z[k, :self.draws[k]])
        v = state_views(mbuf)
        uav_vel = mbuf[:, 24:30].reshape(mbuf.shape[0], 2, 3)
        add_noise(active, self.sigma, self.z, v[0], v[1], v[2], v[3], v[4], uav_vel, v[6],
                  v[7])
