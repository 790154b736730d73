"""Formation-relative observation of ``SlungLoad-v1`` (``observation="formation"``).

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
(``formation_tension_n``) and ``^h`` the hover values of the nominal model. Every other
entry is unchanged, and along a hover reference the transform is the identity. It is
mirror-equivariant, as the formation is (the PettingZoo agents' views stay consistent).
"""

from __future__ import annotations

import numpy as np

from slung_env.envs.config import OBSERVATION_SCALES
from slung_env.envs.observation import OBS
from slung_env.model.params import SystemParams
from slung_env.scenarios.formation import formation_reference, formation_tension_n

__all__ = ["OBSERVATION_KINDS", "formation_relative"]

#: Values of the v1 ``observation`` option.
OBSERVATION_KINDS = ("absolute", "formation")

_FIELDS = {f.name: slice(f.start, f.stop) for f in OBS.fields}


def formation_relative(obs_v0: np.ndarray, derivs: np.ndarray, feedforward_w: np.ndarray,
                       params: SystemParams) -> np.ndarray:
    """Rewrite the v0 block ``obs_v0`` (OBS_SIZE,) in place as formation-relative; returns it.

    Args:
        obs_v0: the absolute v0 observation block (float32, ``slung_env.envs.observation``).
        derivs: (5, 3) reference sample at the observation's time.
        feedforward_w: (2, 3) the feed-forward thrusts of ``derivs`` (N,
            ``slung_env.envs.tracking.feedforward_thrust_w``).
        params: the nominal model (hover values and the observation's tension scale).
    """
    q, dq, _ = formation_reference(derivs, params)
    q_hover = params.hover_cable_dirs
    u_hover = params.hover_thrusts_w()
    tension_ratio = np.asarray(params.hover_tension_n, dtype=float) / formation_tension_n(
        derivs, params)
    for i in range(2):
        obs_v0[_FIELDS[f"cable_dir_{i}"]] += q_hover[i] - q[i]
        obs_v0[_FIELDS[f"cable_rate_{i}"]] -= (np.cross(q[i], dq[i])
                                              / OBSERVATION_SCALES.cable_rate_rad_s)
        obs_v0[_FIELDS[f"uav_z_axis_{i}"]] += (u_hover[i] / np.linalg.norm(u_hover[i])
                                               - feedforward_w[i]
                                               / np.linalg.norm(feedforward_w[i]))
        obs_v0[_FIELDS[f"tension_{i}"]] *= tension_ratio[i]
    return obs_v0
