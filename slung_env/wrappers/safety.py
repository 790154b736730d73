"""Safety projection of learned commands, for the Gymnasium and the PettingZoo env.

``SafetyProjection(env)`` installs a command hook in the env's ``SlungLoadCore``: after the
env has mapped the action(s) to thrust vectors (thrust or residual mode, either API), the
proposed command of **both** vehicles is projected jointly by ``SafetyProjector`` (the
tension constraints couple them through the payload), with the measured state the command
is computed for. The wrapper itself adds no mapping code; it is ``certify(state, proposed)
-> (action, info)`` in safe-control-gym's terms.

Reported every step in flat ``safety_*`` info entries (per agent in the parallel API;
numbers and arrays only, the info contract of ``slung_env.envs.info``; at reset all 0):

| key | meaning |
|---|---|
| ``safety_correction_norm_n`` | ``|u* - u_nom|`` (N) |
| ``safety_status`` | index in ``SAFETY_STATUS_NAMES`` (``"solved"``, ``"relaxed"``, |
|  | ``"clipped"``, ``"invalid_input"``) |
| ``safety_solved`` | flag: the full QP's optimum was applied (incl. the feasible fast path) |
| ``safety_fallback`` | index in ``SAFETY_FALLBACK_NAMES`` (0 ``"none"``, ``"relaxed_qp"``, |
|  | ``"actuator_clip"``, ``"hover_command"``) |
| ``safety_slack_n`` | largest soft-constraint slack (N, thrust-equivalent) |
| ``safety_hard_violation_n`` | largest hard-row violation of the applied command (N), 0 normally |
| ``safety_active`` | (m,) bool, the active constraint rows (names: ``projector.names``) |
| ``safety_iterations`` | solver iterations (0 on the already-feasible fast path) |
| ``safety_nominal_thrust_w``, ``safety_safe_thrust_w`` | (2, 3) proposed and applied (N) |

Wall-clock solve times are left out of ``info`` (it must be deterministic for a given seed,
which Gymnasium's checker tests); the full ``ProjectionInfo`` of the last step, with
``solve_time_s``, duals and constraint values, is ``wrapper.hook.last_info``.

With ``penalty_per_n = k > 0`` the reward gets the named term ``"projection" = -k |u* -
u_nom|`` (always present as ``info["reward_projection"]`` under this wrapper, 0 when k = 0),
so the reward is still the sum of the ``reward_*`` entries.

Note: the hook lives in the wrapped env's core, so ``wrapper.unwrapped.step`` is shielded
too; ``close()`` on the wrapper removes it.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium
import numpy as np
from pettingzoo import ParallelEnv
from pettingzoo.utils.wrappers import BaseParallelWrapper

from slung_env.envs.core import HookResult, SlungLoadCore
from slung_env.envs.info import flag
from slung_env.safety.projection import ProjectionConfig, ProjectionInfo, SafetyProjector
from slung_env.safety.projection_config import ProjectionStatus
from slung_env.sim.state import SystemState

__all__ = ["SafetyProjection", "ParallelSafetyProjection", "ProjectionHook",
           "SAFETY_STATUS_NAMES", "SAFETY_FALLBACK_NAMES"]

#: ``info["safety_status"]`` -> ``ProjectionStatus`` value.
SAFETY_STATUS_NAMES = tuple(s.value for s in ProjectionStatus)
#: ``info["safety_fallback"]`` -> the projector's fallback (index 0: none ran).
SAFETY_FALLBACK_NAMES = ("none", "relaxed_qp", "actuator_clip", "hover_command")
_STATUS_CODE = {name: np.int64(j) for j, name in enumerate(SAFETY_STATUS_NAMES)}
_FALLBACK_CODE = {None: np.int64(0), **{name: np.int64(j) for j, name
                                        in enumerate(SAFETY_FALLBACK_NAMES) if j}}


class ProjectionHook:
    """The command hook: joint QP projection of both UAVs' thrusts.

    Args:
        core: the env core (its nominal ``params`` build the projector).
        config: projection settings or a mapping of fields overriding the safety
            configuration file; None: ``ProjectionConfig()``, i.e. the file
            (``configs/controllers/safety.yaml``) the fusion controllers use too.
        penalty_per_n: k of the reward term ``-k |u* - u_nom|`` (>= 0).
    """

    def __init__(self, core: SlungLoadCore, config: ProjectionConfig | dict | None = None,
                 penalty_per_n: float = 0.0) -> None:
        if isinstance(config, dict):
            config = ProjectionConfig.from_dict(config)
        if not (isinstance(penalty_per_n, (int, float)) and not isinstance(penalty_per_n, bool)
                and math.isfinite(penalty_per_n) and penalty_per_n >= 0):
            raise ValueError(f"penalty_per_n must be a finite number >= 0; got {penalty_per_n!r}")
        self.projector = SafetyProjector(core.params, config)
        self.penalty_per_n = float(penalty_per_n)
        self.last_info: ProjectionInfo | None = None

    #: The reward term this hook adds (``info["reward_projection"]``).
    reward_term_names = ("projection",)

    def reset_info(self) -> dict[str, Any]:
        """The ``safety_*`` entries of the reset info (all 0)."""
        zero = np.float64(0.0)
        return {"safety_correction_norm_n": zero, "safety_status": np.int64(0),
                "safety_solved": flag(False), "safety_fallback": np.int64(0),
                "safety_slack_n": zero, "safety_hard_violation_n": zero,
                "safety_active": np.zeros(len(self.projector.names), dtype=np.bool_),
                "safety_iterations": np.int64(0),
                "safety_nominal_thrust_w": np.zeros((2, 3)),
                "safety_safe_thrust_w": np.zeros((2, 3))}

    def __call__(self, state: SystemState, thrust_w: np.ndarray) -> HookResult:
        u_safe, info = self.projector.project(state, thrust_w)
        corr = info.correction_norm
        # ProjectionInfo's arrays are fresh each cycle, so ``active`` is handed on as it is;
        # the thrusts are copied (the caller may reuse its command buffer). Python floats
        # and lists here: a numpy reduction or conversion costs ~1 us each, per step.
        safety = {
            "safety_correction_norm_n": np.float64(corr),
            "safety_status": _STATUS_CODE[info.status.value],
            "safety_solved": flag(info.solved),
            "safety_fallback": _FALLBACK_CODE[info.fallback],
            "safety_slack_n": np.float64(max(info.slack_n.tolist(), default=0.0)),
            "safety_hard_violation_n": np.float64(info.hard_violation_n),
            "safety_active": info.active,
            "safety_iterations": np.int64(info.iterations),
            "safety_nominal_thrust_w": np.array(thrust_w, dtype=float),
            "safety_safe_thrust_w": np.array(u_safe, dtype=float),
        }
        self.last_info = info
        return HookResult(u_safe, safety, {"projection": -self.penalty_per_n * corr})


def _core_of(env: Any) -> SlungLoadCore:
    core = getattr(getattr(env, "unwrapped", env), "core", None)
    if not isinstance(core, SlungLoadCore):
        raise TypeError("SafetyProjection wraps a slung-env environment (SlungLoad-v0 or "
                        f"slung_env.parallel_env); got {type(env).__name__}")
    return core


class _ProjectionHookOwner:
    """Installs a ``ProjectionHook`` on an env's core and removes it on close."""

    hook: ProjectionHook
    _core: SlungLoadCore

    def _install(self, core: SlungLoadCore, config: ProjectionConfig | dict | None,
                 penalty_per_n: float) -> None:
        self.hook = ProjectionHook(core, config, penalty_per_n)
        self._core = core
        core.add_command_hook(self.hook)

    @property
    def projector(self) -> SafetyProjector:
        return self.hook.projector

    def close(self) -> None:
        self._core.remove_command_hook(self.hook)
        super().close()  # type: ignore[misc]


class SafetyProjection(_ProjectionHookOwner, gymnasium.Wrapper,
                       gymnasium.utils.RecordConstructorArgs):
    """Project the commands of a slung-load env onto the safe set (design §6).

    Wraps a Gymnasium ``SlungLoad-v0`` env (this class) or a PettingZoo parallel env
    (then ``SafetyProjection(env)`` returns a ``ParallelSafetyProjection``).

    Args:
        env: the env to shield.
        config: ``ProjectionConfig`` (or a mapping of fields overriding the safety
            configuration file); None: the safety configuration the fusion
            controllers use (``configs/controllers/safety.yaml``).
        penalty_per_n: weight k of the reward term ``"projection" = -k |u* - u_nom|``.

    Raises:
        TypeError: ``env`` is not a slung-env environment.
        ValueError: invalid config or penalty.
    """

    def __new__(cls, env: Any = None, *args: Any, **kwargs: Any) -> Any:
        # env is None when pickle / copy rebuild an instance (then __setstate__ follows).
        if isinstance(env, ParallelEnv) and not isinstance(env, gymnasium.Env):
            return ParallelSafetyProjection(env, *args, **kwargs)
        return super().__new__(cls)

    def __init__(self, env: gymnasium.Env, config: ProjectionConfig | dict | None = None, *,
                 penalty_per_n: float = 0.0) -> None:
        core = _core_of(env)
        gymnasium.utils.RecordConstructorArgs.__init__(self, config=config,
                                                       penalty_per_n=penalty_per_n)
        gymnasium.Wrapper.__init__(self, env)
        self._install(core, config, penalty_per_n)


class ParallelSafetyProjection(_ProjectionHookOwner, BaseParallelWrapper):
    """``SafetyProjection`` for the PettingZoo parallel env (same arguments and info)."""

    def __init__(self, env: ParallelEnv, config: ProjectionConfig | dict | None = None, *,
                 penalty_per_n: float = 0.0) -> None:
        core = _core_of(env)
        super().__init__(env)
        self._install(core, config, penalty_per_n)
