"""Native vector env of the slung load on MuJoCo's threaded batch (``mujoco.batch``).

``gymnasium.make_vec("SlungLoad-v0", num_envs=N, vectorization_mode="vector_entry_point")``
returns a ``SlungLoadVectorEnv`` (``"SlungLoad-v1"``: its tracking-task subclass
``SlungLoadTrackingVectorEnv``); ``VectorSafetyProjection`` shields either, ``SB3VecEnv``
adapts them to stable-baselines3; ``slung_env.vector.hooks`` defines the batch command
hooks (``CommandBatch``, ``BatchHookResult``). The modules load MuJoCo and numba only when used.
"""

from __future__ import annotations

from typing import Any

__all__ = ["SlungLoadVectorEnv", "SlungLoadTrackingVectorEnv", "VectorSafetyProjection",
           "SB3VecEnv", "CommandBatch", "BatchHookResult"]


def __getattr__(name: str) -> Any:
    if name == "SlungLoadVectorEnv":
        from slung_env.vector.env import SlungLoadVectorEnv
        return SlungLoadVectorEnv
    if name == "SlungLoadTrackingVectorEnv":
        from slung_env.vector.tracking import SlungLoadTrackingVectorEnv
        return SlungLoadTrackingVectorEnv
    if name == "VectorSafetyProjection":
        from slung_env.vector.safety import VectorSafetyProjection
        return VectorSafetyProjection
    if name == "SB3VecEnv":
        from slung_env.vector.sb3 import SB3VecEnv
        return SB3VecEnv
    if name in ("CommandBatch", "BatchHookResult"):
        from slung_env.vector import hooks
        return getattr(hooks, name)
    raise AttributeError(f"module 'slung_env.vector' has no attribute {name!r}")
