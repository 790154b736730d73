"""Safety projection of the native vector env: one ``ProjectionHook`` (one QP) per sub-env.

``VectorSafetyProjection(vec_env)`` gives sub-env k the same projector that
``SafetyProjection`` installs on a single env, so sub-env k's shielded step, reward term
``"projection"`` and ``safety_*`` info entries are the single shielded env's (tested). It
runs as one batch hook (``slung_env.vector.hooks``): the rows of all N sub-envs are built
and the commands checked against them in one compiled call (``BatchedProjector``); a
command that already satisfies every row is applied as proposed (the projector's feasible
fast path) and only the others are projected, one QP each, in the step's calling thread.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.vector import VectorWrapper

from slung_env.safety.batch import BatchedProjector
from slung_env.safety.projection import ProjectionConfig, SafetyProjector
from slung_env.safety.projection_config import ProjectionStatus
from slung_env.vector.env import SlungLoadVectorEnv
from slung_env.vector.hooks import BatchHookResult, CommandBatch
from slung_env.wrappers.safety import SAFETY_STATUS_NAMES, ProjectionHook

__all__ = ["VectorSafetyProjection"]

_SOLVED = SAFETY_STATUS_NAMES.index(ProjectionStatus.SOLVED.value)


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

    reward_term_names = ProjectionHook.reward_term_names

    def __init__(self, env: Any, config: ProjectionConfig | dict | None = None, *,
                 penalty_per_n: float = 0.0) -> None:
        base = getattr(env, "unwrapped", env)
        if not isinstance(base, SlungLoadVectorEnv):
            raise TypeError("VectorSafetyProjection wraps slung_env's native vector env; got "
                            f"{type(env).__name__}")
        super().__init__(env)
        self._base = base
        #: per sub-env, the single env's hook (its projector, ``last_info`` of its last QP)
        self.hooks = [ProjectionHook(core, config, penalty_per_n) for core in base.cores]
        self.batch = BatchedProjector(self.projectors)
        self.penalty_per_n = self.hooks[0].penalty_per_n
        #: sub-envs whose command was projected by a QP (not the fast path) at the last step
        self.projected = np.zeros(base.num_envs, dtype=np.bool_)
        base.add_batch_command_hook(self)

    @property
    def autoreset_mode(self) -> Any:
        """The wrapped env's ``AutoresetMode`` (clients such as TorchRL's ``GymWrapper`` read
        it from the outermost env)."""
        return self._base.autoreset_mode

    @property
    def projectors(self) -> list[SafetyProjector]:
        """The per-sub-env projectors."""
        return [h.projector for h in self.hooks]

    def reset_info(self) -> dict[str, Any]:
        """The ``safety_*`` entries of a sub-env's reset info (all 0)."""
        return self.hooks[0].reset_info()

    def __call__(self, batch: CommandBatch) -> BatchHookResult:
        """The batch hook: every stepping sub-env's command, projected."""
        u = batch.thrust_w
        n = u.shape[0]
        run = batch.stepping
        qp = self.batch.check(u, batch.cable_dir, batch.cable_omega_w, run)
        self.projected = qp
        # the fast path's report (ProjectionHook's entries for a feasible command)
        safe = u.copy()
        info: dict[str, np.ndarray] = {
            "safety_correction_norm_n": np.zeros(n),
            "safety_status": np.full(n, _SOLVED, dtype=np.int64),
            "safety_solved": run.copy(),
            "safety_fallback": np.zeros(n, dtype=np.int64),
            "safety_slack_n": np.zeros(n),
            "safety_hard_violation_n": np.zeros(n),
            "safety_active": self.batch.active_nom & run[:, None],
            "safety_iterations": np.zeros(n, dtype=np.int64),
            "safety_nominal_thrust_w": u.copy(),
            "safety_safe_thrust_w": safe,
        }
        for k in np.flatnonzero(qp):
            state = batch.measured_state(int(k)) if self.batch.codes[k] else \
                (batch.cable_dir[k], batch.cable_omega_w[k])
            res = self.hooks[k](state, u[k])
            safe[k] = res.thrust_w
            for key, value in res.info.items():
                if key != "safety_safe_thrust_w":
                    info[key][k] = value
        return BatchHookResult(safe, info, {"projection": -self.penalty_per_n
                                            * info["safety_correction_norm_n"]})

    def close(self, **kwargs: Any) -> None:
        self._base.remove_batch_command_hook(self)
        super().close(**kwargs)
