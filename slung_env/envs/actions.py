"""Action mapping of the slung-load envs: the world-frame action a (6,) in [-1, 1] becomes
the thrust command ``u = u_base + scale a`` (``u_base``: hover thrust in ``"thrust"`` mode,
the base controller's command in ``"residual"`` mode).
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["ACTION_MODES", "ACTION_SIZE", "clip_action", "map_thrust"]

ACTION_MODES = ("thrust", "residual")
#: Action dimension of the single-agent env: (u_1 delta, u_2 delta), world frame.
ACTION_SIZE = 6


@njit(cache=True)
def clip_action(a_in, a_out):  # pragma: no cover - numba
    """Clip a (6,) action into [-1, 1] (into ``a_out``).

    Returns (index of the first non-finite entry or -1, max |a - clip(a)|); ``a_out`` is
    left untouched when an entry is non-finite.
    """
    for k in range(6):
        if not math.isfinite(a_in[k]):
            return k, 0.0
    clip = 0.0
    for k in range(6):
        x = a_in[k]
        y = x
        if y > 1.0:
            y = 1.0
        elif y < -1.0:
            y = -1.0
        d = abs(x - y)
        if d > clip:
            clip = d
        a_out[k] = y
    return -1, clip


@njit(cache=True)
def map_thrust(u_base, scale, a, u_out):  # pragma: no cover - numba
    """u = u_base + scale * a, with a (6,) stacked per UAV."""
    for i in range(2):
        for j in range(3):
            u_out[i, j] = u_base[i, j] + scale * a[3 * i + j]
