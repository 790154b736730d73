"""Formation-relative observation of ``SlungLoad-v1`` (``observation="formation"`` and
``"formation_rates"``).

The v0 block of the observation describes the cables, the UAV thrust axes and the tensions
in absolute terms. Along a moving reference the quasi-static formation tilts, so the same
absolute values mean different deviations at different times: a policy has to learn the
formation's geometry before it can learn feedback. This transform re-expresses those
entries as deviations from the reference's formation, placed on the hover values, so
that flying exactly on the formation looks like hovering:

==================  ========================================================
entry               formation-relative value
==================  ========================================================
cable_dir_i         q_i - q*_i + q^h_i
cable_rate_i        (w_i - w*_i) / cable_rate scale,  w*_i = q*_i x dq*_i
uav_z_axis_i        z_i - u*_i / |u*_i| + u^h_i / |u^h_i|
tension_i           T_i / T*  (the absolute entry is T_i / T^h_i)
==================  ========================================================

with ``q*``, ``dq*`` the formation of the reference sample (``formation_reference``),
``u*`` its feed-forward thrusts (``feedforward_thrust_w``), ``T*`` its tension
(``formation_tension_n``) and ``^h`` the hover values of the nominal model.

``"formation_rates"`` also makes the body rates relative: a UAV whose thrust axis follows
the formation's turns at ``w*_i = z*_i x dz*_i`` (``z* = u* / |u*|``, ``dz*`` from the
feed-forward's rate ``du*/dt``, ``feedforward_rate_w``), so

==================  ========================================================
uav_body_rate_i     (omega_i - R_i^T w*_i) / body_rate scale
==================  ========================================================

with ``R_i`` read from the observation's own body axes (x, z and y = z x x). On a figure
eight the formation turns at up to ~1.6 rad/s; a hover policy reads that as a disturbance
to damp. Every other entry is unchanged, and along a hover reference both transforms are
the identity. Both are mirror-equivariant, as the formation is (the PettingZoo agents'
views stay consistent).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from slung_env.envs.config import OBSERVATION_SCALES
from slung_env.envs.observation import OBS
from slung_env.model.kernels import cross3, dot3
from slung_env.model.params import SystemParams
from slung_env.scenarios.formation import formation_reference, formation_tension_n

__all__ = ["FORMATION_KINDS", "OBSERVATION_KINDS", "formation_relative",
           "formation_relative_rows", "FormationConstants", "formation_constants"]

#: Values of the v1 ``observation`` option.
OBSERVATION_KINDS = ("absolute", "formation", "formation_rates")
#: The kinds that ``formation_relative`` rewrites.
FORMATION_KINDS = ("formation", "formation_rates")

def formation_relative(obs_v0: np.ndarray, derivs: np.ndarray, feedforward_w: np.ndarray,
                       params: SystemParams, feedforward_rate_w: np.ndarray | None = None
                       ) -> np.ndarray:
    """Rewrite the v0 block ``obs_v0`` (OBS_SIZE,) in place as formation-relative; returns it.

    Args:
        obs_v0: the absolute v0 observation block (float32 or float64,
            ``slung_env.envs.observation``).
        derivs: (5, 3) reference sample at the observation's time.
        feedforward_w: (2, 3) the feed-forward thrusts of ``derivs`` (N,
            ``slung_env.envs.tracking.feedforward_thrust_w``).
        params: the nominal model (hover values and the observation's tension scale).
        feedforward_rate_w: (2, 3) ``du*/dt`` (N/s, ``feedforward_rate_w``): given, the body
            rates are made relative too (``"formation_rates"``).
    """
    q, dq, _ = formation_reference(derivs, params)
    tension_ratio = np.asarray(params.hover_tension_n, dtype=float) / formation_tension_n(
        derivs, params)
    u = np.asarray(feedforward_w, dtype=float)
    if feedforward_rate_w is not None:  # before _shift, which rewrites the thrust axes
        _shift_body_rates(obs_v0, u, np.asarray(feedforward_rate_w, dtype=float),
                          OBSERVATION_SCALES.body_rate_rad_s)
    _shift(obs_v0, q, dq, params.hover_cable_dirs, params.hover_thrusts_w(), u,
           tension_ratio, OBSERVATION_SCALES.cable_rate_rad_s)
    return obs_v0


class FormationConstants(NamedTuple):
    """The model's hover values and the scales ``formation_relative_rows`` reads.

    Attributes:
        q_hover: (2, 3) hover cable directions; u_hover: (2, 3) hover thrusts (N);
        cable_rate_scale, body_rate_scale: the observation's rad/s per unit.
    """

    q_hover: np.ndarray
    u_hover: np.ndarray
    cable_rate_scale: float
    body_rate_scale: float


def formation_constants(params: SystemParams) -> FormationConstants:
    """``FormationConstants`` of the nominal model ``params``."""
    return FormationConstants(np.ascontiguousarray(params.hover_cable_dirs, dtype=np.float64),
                              np.ascontiguousarray(params.hover_thrusts_w(), dtype=np.float64),
                              float(OBSERVATION_SCALES.cable_rate_rad_s),
                              float(OBSERVATION_SCALES.body_rate_rad_s))


@njit(cache=True)
def formation_relative_rows(obs, rows, skip, q, dq, tension_ratio, u, du, with_rates,
                            q_hover, u_hover, cable_rate_scale, body_rate_scale
                            ):  # pragma: no cover - numba
    """``formation_relative`` of every env not in ``skip``, in place on ``obs[e, :47]``, from
    the reference tables (``reference_windows.ReferenceWindows``) at row ``rows[e]``.

    Args:
        obs: (N, size) float32 observations, the absolute v0 block first.
        rows: (N,) table row of each env's current step; skip: (N,) bool.
        q, dq: (N, R, 2, 3) formation directions and their rates (1/s).
        tension_ratio: (N, R, 2) hover tension / formation tension.
        u, du: (N, R, 2, 3) feed-forward thrusts (N) and their rate (N/s; read only with
            ``with_rates``, the ``"formation_rates"`` kind).
        q_hover, u_hover, cable_rate_scale, body_rate_scale: ``FormationConstants``.
    """
    for e in range(obs.shape[0]):
        if skip[e]:
            continue
        r = rows[e]
        row = obs[e]
        if with_rates:  # before _shift, which rewrites the thrust axes
            _shift_body_rates(row, u[e, r], du[e, r], body_rate_scale)
        _shift(row, q[e, r], dq[e, r], q_hover, u_hover, u[e, r], tension_ratio[e, r],
               cable_rate_scale)


_CABLE_DIR = (OBS.cable_dir_0, OBS.cable_dir_1)  # block starts
_CABLE_RATE = (OBS.cable_rate_0, OBS.cable_rate_1)
_UAV_Z = (OBS.uav_z_axis_0, OBS.uav_z_axis_1)
_TENSION = (OBS.tension_0, OBS.tension_1)
_UAV_X = (OBS.uav_x_axis_0, OBS.uav_x_axis_1)
_BODY_RATE = (OBS.uav_body_rate_0, OBS.uav_body_rate_1)


@njit(cache=True)
def _shift_body_rates(obs, u, du, rate_scale):  # pragma: no cover - numba
    """``uav_body_rate_i -= R_i^T (z*_i x dz*_i) / rate_scale`` (module docstring), R_i from
    the observation's absolute body x and z axes."""
    for i in range(2):
        nu = math.sqrt(dot3(u[i], u[i]))
        z = u[i] / nu
        dz = (du[i] - z * dot3(z, du[i])) / nu
        w = cross3(z, dz)
        bx = obs[_UAV_X[i]:_UAV_X[i] + 3].astype(np.float64)
        bz = obs[_UAV_Z[i]:_UAV_Z[i] + 3].astype(np.float64)
        by = cross3(bz, bx)
        obs[_BODY_RATE[i]] -= dot3(bx, w) / rate_scale
        obs[_BODY_RATE[i] + 1] -= dot3(by, w) / rate_scale
        obs[_BODY_RATE[i] + 2] -= dot3(bz, w) / rate_scale


@njit(cache=True)
def _shift(obs, q, dq, q_hover, u_hover, u, tension_ratio, rate_scale):  # pragma: no cover
    """The table of the module docstring, per UAV i (numba: ~1 us instead of ~0.4 ms of
    small numpy calls)."""
    for i in range(2):
        w = cross3(q[i], dq[i])
        nh = math.sqrt(dot3(u_hover[i], u_hover[i]))
        nu = math.sqrt(dot3(u[i], u[i]))
        for j in range(3):
            obs[_CABLE_DIR[i] + j] += q_hover[i, j] - q[i, j]
            obs[_CABLE_RATE[i] + j] -= w[j] / rate_scale
            obs[_UAV_Z[i] + j] += u_hover[i, j] / nh - u[i, j] / nu
        obs[_TENSION[i]] *= tension_ratio[i]
