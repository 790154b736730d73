"""The tracking task's privileged state: what a critic may see and a policy may not.

An asymmetric actor-critic (``agents.asymmetric``) trains its value function on the
observation plus these entries, which the simulator knows and the vehicles do not; the
actor, the part that flies, sees the observation only. ``(PRIVILEGED_SIZE,)`` = 12 entries:

======================  =====  =======================================================
entry                   size   value
======================  =====  =======================================================
payload_mass_ratio      1      true payload mass / model mass - 1
cable_length_ratio      2      true cable length / model length - 1, per cable
rotor_efficiency_loss   2      1 - rotor efficiency, per UAV
wind_mean               3      mean wind velocity (m/s) / 2 m/s
wind_gust               3      gust velocity now (m/s) / 2 m/s
episode_progress        1      env steps taken / episode length in steps
======================  =====  =======================================================

The first five are constant over an episode (``episode_constants``); the wind and the
progress change every step. ``SlungLoadTrackingEnv.privileged_state()`` returns the row of
its current step, ``SlungLoadTrackingVectorEnv.privileged_state()`` the (N, 12) rows of
its sub-envs (the same values: tested).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from slung_env.model.params import SystemParams

__all__ = ["PRIVILEGED_FIELDS", "PRIVILEGED_SIZE", "CONSTANT_SIZE", "WIND_SCALE_M_S",
           "episode_constants", "privileged_rows"]

PRIVILEGED_FIELDS = (("payload_mass_ratio", 1), ("cable_length_ratio", 2),
                     ("rotor_efficiency_loss", 2), ("wind_mean", 3), ("wind_gust", 3),
                     ("episode_progress", 1))
PRIVILEGED_SIZE = sum(n for _, n in PRIVILEGED_FIELDS)
#: Entries constant over an episode (the first three fields).
CONSTANT_SIZE = 5
#: Scale of both wind entries (m/s).
WIND_SCALE_M_S = 2.0


def episode_constants(domain: Any, params: SystemParams, out: np.ndarray | None = None
                      ) -> np.ndarray:
    """(5,) the episode-constant entries for a ``DomainSample`` (None: the nominal plant,
    all zeros), relative to the model ``params``."""
    out = np.zeros(CONSTANT_SIZE) if out is None else out
    if domain is None:
        out[:] = 0.0
        return out
    out[0] = domain.payload_mass_kg / params.payload.mass_kg - 1.0
    out[1:3] = (np.asarray(domain.cable_length_m, dtype=float)
                / np.asarray(params.cables.length_m, dtype=float) - 1.0)
    out[3:5] = 1.0 - np.asarray(domain.disturbances.rotor_efficiency, dtype=float)
    return out


def privileged_rows(constants: np.ndarray, wind_mean_m_s: np.ndarray, gust_m_s: np.ndarray,
                    progress: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """(N, 12) privileged rows from their parts.

    Args:
        constants: (N, 5) ``episode_constants`` rows.
        wind_mean_m_s, gust_m_s: (N, 3) mean wind and gust velocity (m/s; 0 without wind).
        progress: (N,) steps taken / episode steps.
        out: optional (N, 12) output.
    """
    n = constants.shape[0]
    out = np.empty((n, PRIVILEGED_SIZE), np.float32) if out is None else out
    out[:, :CONSTANT_SIZE] = constants
    out[:, 5:8] = wind_mean_m_s / WIND_SCALE_M_S
    out[:, 8:11] = gust_m_s / WIND_SCALE_M_S
    out[:, 11] = progress
    return out
