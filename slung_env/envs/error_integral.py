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

from slung_env.envs.config import OBSERVATION_SCALES
from slung_env.envs.layout import FlatLayout
from slung_env.envs.observation import OBS
from slung_env.envs.tracking import TRACKING_OBS

__all__ = ["TRACKING_OBS_INTEGRAL", "ErrorIntegral", "with_integral"]

#: v1 layout with ``error_integral=True``: ``TRACKING_OBS``, then the integral (m s).
TRACKING_OBS_INTEGRAL = FlatLayout([
    *((f.name, f.size, f.kind) for f in TRACKING_OBS.fields),
    ("payload_pos_error_integral", 3, "vector"),
])
#: Scale of the integral entries (m s per unit).
INTEGRAL_SCALE_M_S = 1.0
_POS = OBS.slice("payload_pos_error")


class ErrorIntegral:
    """Forward-Euler integral of the payload position error over an episode's observations.

    Args:
        dt: control period (s).
    """

    def __init__(self, dt: float) -> None:
        self.dt = float(dt)
        self.value = np.zeros(3)       # I_k (m s)
        self._error = np.zeros(3)      # e_k, added at the next step

    def reset(self, obs: np.ndarray) -> np.ndarray:
        """Start an episode at the observation ``obs`` (v0 layout first); returns I_0 = 0."""
        self.value[:] = 0.0
        self._error[:] = self._position_error(obs)
        return self.value

    def advance(self, obs: np.ndarray) -> np.ndarray:
        """One control step to the observation ``obs``: ``I += dt e_prev``; returns I (3,)."""
        self.value += self.dt * self._error
        self._error[:] = self._position_error(obs)
        return self.value

    def extend(self, obs: np.ndarray, first: bool) -> np.ndarray:
        """(65,) ``obs`` (62,) followed by the integral: ``reset`` on an episode's ``first``
        observation, else ``advance``; call it once per observation."""
        return with_integral(obs, self.reset(obs) if first else self.advance(obs))

    @staticmethod
    def _position_error(obs: np.ndarray) -> np.ndarray:
        e = np.asarray(obs[_POS], dtype=np.float64) * OBSERVATION_SCALES.position_m
        return np.where(np.isfinite(e), e, 0.0)  # a terminal observation is not integrated


def with_integral(obs: np.ndarray, integral: np.ndarray) -> np.ndarray:
    """(65,) float32: the (62,) v1 observation ``obs`` followed by ``integral`` / 1 m s."""
    out = np.empty(TRACKING_OBS_INTEGRAL.size, dtype=np.float32)
    out[:TRACKING_OBS.size] = obs
    out[TRACKING_OBS.size:] = integral / INTEGRAL_SCALE_M_S
    return out
