"""Safety projection of the native vector env: one ``ProjectionHook`` (one QP) per sub-env.

``VectorSafetyProjection(vec_env)`` installs on sub-env k the same hook that
``SafetyProjection`` installs on a single env, so sub-env k's shielded step, reward term
``"projection"`` and ``safety_*`` info entries are the single shielded env's (tested). The
QPs are solved one after the other in the step's calling thread: the physics is batched,
the projection is not.
"""

from __future__ import annotations

from typing import Any

from gymnasium.vector import VectorWrapper

from slung_env.safety.projection import ProjectionConfig, SafetyProjector
from slung_env.vector.env import SlungLoadVectorEnv
from slung_env.wrappers.safety import ProjectionHook

__all__ = ["VectorSafetyProjection"]


class VectorSafetyProjection(VectorWrapper):
    """Project every sub-env's command onto the safe set (design §6).

    Args:
        env: a ``SlungLoadVectorEnv`` (possibly wrapped).
        config: ``ProjectionConfig`` or a mapping of its fields (default settings if None).
        penalty_per_n: weight k of the reward term ``"projection" = -k |u* - u_nom|``.

    Raises:
        TypeError: ``env`` is not the native slung-load vector env.
        ValueError: invalid config or penalty (as ``SafetyProjection``).
    """

    def __init__(self, env: Any, config: ProjectionConfig | dict | None = None, *,
                 penalty_per_n: float = 0.0) -> None:
        base = getattr(env, "unwrapped", env)
        if not isinstance(base, SlungLoadVectorEnv):
            raise TypeError("VectorSafetyProjection wraps slung_env's native vector env; got "
                            f"{type(env).__name__}")
        super().__init__(env)
        self._base = base
        self.hooks = [ProjectionHook(core, config, penalty_per_n) for core in base.cores]
        for k, hook in enumerate(self.hooks):
            base.add_command_hook(k, hook)

    @property
    def autoreset_mode(self) -> Any:
        """The wrapped env's ``AutoresetMode`` (clients such as TorchRL's ``GymWrapper`` read
        it from the outermost env)."""
        return self._base.autoreset_mode

    @property
    def projectors(self) -> list[SafetyProjector]:
        """The per-sub-env projectors."""
        return [h.projector for h in self.hooks]

    def close(self, **kwargs: Any) -> None:
        for k, hook in enumerate(self.hooks):
            self._base.remove_command_hook(k, hook)
        super().close(**kwargs)
