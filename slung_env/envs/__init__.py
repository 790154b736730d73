"""Gymnasium and PettingZoo environments of the dual-quadrotor slung load.

The named tasks (``slung_env.envs.registry``): ``SlungLoadHover-v0`` (a scripted scenario's
reference) and ``SlungLoadTracking-v0`` (a random feasible reference and domain every
episode), and the aliases ``SlungLoad-v0`` / ``SlungLoad-v1`` kept until 1.0.
``register_envs()`` registers them with Gymnasium (idempotent; called by
``import slung_env``), each with its native vector env as ``vector_entry_point``.
Importing this package is cheap: the env modules (MuJoCo, numba kernels) load only when an
env is made.
"""

from __future__ import annotations

from slung_env.envs.registry import (
    HOVER_TASK_ID,
    MAX_EPISODE_STEPS,
    TRACKING_TASK_ID,
    register_envs,
)

__all__ = ["ENV_ID", "TRACKING_ENV_ID", "HOVER_TASK_ID", "TRACKING_TASK_ID",
           "MAX_EPISODE_STEPS", "register_envs"]

#: The alias of ``SlungLoadHover-v0`` (kept until 1.0).
ENV_ID = "SlungLoad-v0"
#: The alias of the tracking task with the ``SlungLoad-v1`` interface (kept until 1.0).
TRACKING_ENV_ID = "SlungLoad-v1"
