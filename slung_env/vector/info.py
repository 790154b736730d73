"""Gymnasium vector info of the native vector env (``_key`` masks, as ``SyncVectorEnv``).

A step's entries are built once as full (N, ...) arrays; ``masked_info`` then gives the
vector info of any subset of sub-envs (the stepped ones, or under ``SAME_STEP`` the finished
ones for ``final_info``) exactly as ``VectorEnv._add_info`` would have built it from
per-env dicts: masked-out entries zero, a key present only if some sub-env of the subset
has it. Every entry is a numeric or bool array (the info contract, ``slung_env.envs.info``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.vector import VectorEnv

__all__ = ["masked_info", "step_infos"]


def masked_info(values: dict[str, Any], mask: np.ndarray) -> dict[str, Any]:
    """Vector info of the envs in ``mask`` (Gymnasium's convention: ``_key`` masks, zeros
    elsewhere), from full (N, ...) arrays (and nested dicts of them)."""
    out: dict[str, Any] = {}
    if not mask.any():
        return out
    full = bool(mask.all())
    for key, v in values.items():
        if isinstance(v, dict):
            sub = masked_info(v, mask)
            if sub:
                out[key] = sub
                out[f"_{key}"] = mask.copy()
            continue
        if full:  # the values are fresh arrays of this step: no copy needed
            arr = v
        else:
            arr = v.copy()
            arr[~mask] = 0
        out[key] = arr
        out[f"_{key}"] = mask.copy()
    return out


def step_infos(env: VectorEnv, values: dict[str, Any], mask: np.ndarray,
               hook_infos: list[dict[str, Any] | None]) -> dict[str, Any]:
    """The vector info of the sub-envs in ``mask``.

    Args:
        env: the vector env (its ``_add_info`` merges the per-env hook infos).
        values: full (N, ...) step entries (``masked_info``).
        mask: (N,) bool, the sub-envs to include.
        hook_infos: per sub-env, the info entries of its command hooks (and the tracking
            task's expert labels), or None.
    """
    infos = masked_info(values, mask)
    for k in np.flatnonzero(mask):
        if hook_infos[k]:
            infos = env._add_info(infos, hook_infos[k], int(k))
    return infos
