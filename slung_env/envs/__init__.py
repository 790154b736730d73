"""Gymnasium and PettingZoo environments of the dual-quadrotor slung load.

``register_envs()`` registers ``SlungLoad-v0`` with Gymnasium (idempotent; called by
``import slung_env``), with the native vector env (``slung_env.vector``) as its
``vector_entry_point``. Importing this package is cheap: the env modules (MuJoCo, numba
kernels) load only when an env is made.
"""

from __future__ import annotations

__all__ = ["ENV_ID", "MAX_EPISODE_STEPS", "register_envs"]

ENV_ID = "SlungLoad-v0"
#: TimeLimit applied by ``gymnasium.make``: 65 s at 200 Hz, the longest built-in scenario
#: (staircase). The env truncates itself at ``episode_length_s``; this is a safety net.
MAX_EPISODE_STEPS = 13_000


def register_envs() -> None:
    """Register ``SlungLoad-v0`` with Gymnasium (no-op if already registered)."""
    import gymnasium

    if ENV_ID in gymnasium.registry:
        return
    gymnasium.register(id=ENV_ID, entry_point="slung_env.envs.single_agent:SlungLoadEnv",
                       vector_entry_point="slung_env.vector.env:SlungLoadVectorEnv",
                       max_episode_steps=MAX_EPISODE_STEPS)
