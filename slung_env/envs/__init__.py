"""Gymnasium and PettingZoo environments of the dual-quadrotor slung load.

``register_envs()`` registers ``SlungLoad-v0`` with Gymnasium (idempotent; called by
``import slung_env``), with the native vector env (``slung_env.vector``) as its
``vector_entry_point``, and ``SlungLoad-v1`` (the tracking task; its native vector env is
``slung_env.vector.tracking``).
Importing this package is cheap: the env modules (MuJoCo, numba kernels) load only when an
env is made.
"""

from __future__ import annotations

import gymnasium

__all__ = ["ENV_ID", "TRACKING_ENV_ID", "MAX_EPISODE_STEPS", "register_envs"]

ENV_ID = "SlungLoad-v0"
#: The tracking task (SPEC 13): lookahead observation, feed-forward action, randomisation.
TRACKING_ENV_ID = "SlungLoad-v1"
#: TimeLimit applied by ``gymnasium.make``: 65 s at 200 Hz, the longest built-in scenario
#: (staircase). The env truncates itself at ``episode_length_s``; this is a safety net.
MAX_EPISODE_STEPS = 13_000


def register_envs() -> None:
    """Register ``SlungLoad-v0`` and ``SlungLoad-v1`` with Gymnasium (no-op if registered)."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point="slung_env.envs.single_agent:SlungLoadEnv",
                           vector_entry_point="slung_env.vector.env:SlungLoadVectorEnv",
                           max_episode_steps=MAX_EPISODE_STEPS)
    if TRACKING_ENV_ID not in gymnasium.registry:
        gymnasium.register(id=TRACKING_ENV_ID,
                           entry_point="slung_env.envs.tracking_env:SlungLoadTrackingEnv",
                           vector_entry_point="slung_env.vector.tracking:SlungLoadTrackingVectorEnv",
                           max_episode_steps=MAX_EPISODE_STEPS)
