"""The payload-error integral of ``SlungLoad-v1``'s ``error_integral=True`` observation.

AT-DEA has integral action on the payload position (``slung_env.control.dea``: the error
chain's fifth pole, state ``int(P_ref - P_L) dt``), so its command depends on the history
of the error, not only on the present state. A memoryless policy cloned from it cannot
reproduce that part; with this option the observation carries the same integral:

=============================  =====  ======  ===========================================
name                           size   kind    value
=============================  =====  ======  ===========================================
payload_pos_error_integral     3      vector  ``I_k = dt sum_{j<k} (P_L,j - P_ref,j)`` / 1 m s
=============================  =====  ======  ===========================================

appended after the 62 entries of ``TRACKING_OBS`` (``TRACKING_OBS_INTEGRAL``, 65), with
``P_L`` the measured payload position of the observations of the episode so far and
``dt`` the control period: forward Euler from 0 at ``reset``, the rule of the DEA's own
integral state, so ``I_k`` is minus AT-DEA's integral error when both run along the same
episode (tested). It is a world-frame vector: ``uav_1`` sees it mirrored.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from slung_env.envs.config import OBSERVATION_SCALES
from slung_env.envs.layout import FlatLayout
from slung_env.envs.observation import OBS
from slung_env.envs.tracking import TRACKING_OBS

__all__ = ["TRACKING_OBS_INTEGRAL", "ErrorIntegral", "with_integral", "integrate_errors",
           "INTEGRAL_START", "INTEGRAL_SCALE_M_S"]

#: v1 layout with ``error_integral=True``: ``TRACKING_OBS``, then the integral (m s).
TRACKING_OBS_INTEGRAL = FlatLayout([
    *((f.name, f.size, f.kind) for f in TRACKING_OBS.fields),
    ("payload_pos_error_integral", 3, "vector"),
])
#: Scale of the integral entries (m s per unit).
INTEGRAL_SCALE_M_S = 1.0
_POS = OBS.slice("payload_pos_error")
_POS_START = _POS.start
#: The integral's first column in the observation.
INTEGRAL_START = TRACKING_OBS.size
_C_POS = float(OBSERVATION_SCALES.position_m)


@njit(cache=True)
def integrate_errors(obs, skip, first, dt, value, error, column, scale
                     ):  # pragma: no cover - numba
    """One observation of the error integral for every env not in ``skip``, written into
    ``obs[e, column:column + 3]`` (/ ``scale`` m s).

    ``first[e]``: an episode's first observation (``I = 0``); else ``I += dt e_prev``. Then
    ``e`` becomes the observation's payload position error (m; a non-finite entry, a
    terminal state, is not integrated: 0).

    Args:
        obs: (N, size) float32, the v0 layout first; skip, first: (N,) bool.
        dt: control period (s); value, error: (N, 3) the integrals (m s) and the errors of
            the last observations (m), updated in place.
    """
    for e in range(obs.shape[0]):
        if skip[e]:
            continue
        for j in range(3):
            if first[e]:
                value[e, j] = 0.0
            else:
                value[e, j] += dt * error[e, j]
            x = np.float64(obs[e, _POS_START + j]) * _C_POS
            error[e, j] = x if np.isfinite(x) else 0.0
            obs[e, column + j] = value[e, j] / scale


class ErrorIntegral:
    """Forward-Euler integral of the payload position error over an episode's observations.

    Args:
        dt: control period (s).
    """

    def __init__(self, dt: float) -> None:
        self.dt = float(dt)
        #: (2, 1, 3): I_k (m s), then e_k (m, added at the next step)
        self.state = np.zeros((2, 1, 3))
        self.value = self.state[0, 0]
        self._skip = np.zeros(1, dtype=np.bool_)
        self._first = np.zeros(1, dtype=np.bool_)


def with_integral(obs: np.ndarray, integral: np.ndarray) -> np.ndarray:
    """(65,) float32: the (62,) v1 observation ``obs`` followed by ``integral`` / 1 m s."""
    out = np.empty(TRACKING_OBS_INTEGRAL.size, dtype=np.float32)
    out[:TRACKING_OBS.size] = obs
    out[TRACKING_OBS.size:] = integral / INTEGRAL_SCALE_M_S
    return out
