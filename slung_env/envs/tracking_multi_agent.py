"""The v1 tracking task in the PettingZoo parallel env (``tracking_parallel_env``).

Same agents, actions, mirror and reward as ``SlungLoadParallelEnv``; the task, action
origin, thrust-rate feed-forward and lookahead observation are ``SlungLoad-v1``'s
(``TrackingAdapter``). The lookahead entries are world-frame vectors, so ``uav_1`` sees them
reflected (``x -> -x``) like every other vector: the observation stays mirror-equivariant.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces

from slung_env.envs.core import mirror_permutation
from slung_env.envs.multi_agent import AGENTS, SlungLoadParallelEnv
from slung_env.envs.task_config import TrackingTaskConfig, tracking_v1_config
from slung_env.envs.tracking_adapter import TrackingAdapter

__all__ = ["SlungLoadTrackingParallelEnv", "tracking_parallel_env"]


class SlungLoadTrackingParallelEnv(SlungLoadParallelEnv):
    """Two cooperating agents on the v1 tracking task (observation ``(62,)`` per agent,
    ``(65,)`` with ``error_integral``, ``(71,)`` with ``external_force``, ``(74,)`` with both).

    Arguments: ``config`` (a ``TrackingTaskConfig``; None: ``default_config()``) and its
    keyword overrides, as ``SlungLoadTrackingEnv``, plus ``params`` and the rendering
    arguments of ``SlungLoadParallelEnv``.

    ## Version history
    - v1: tracking task, lookahead observation, feed-forward action mode.
    """

    metadata = {**SlungLoadParallelEnv.metadata, "name": "slung_load_v1"}

    def __init__(self, config: TrackingTaskConfig | Mapping[str, Any] | str | None = None,
                 **kwargs: Any) -> None:
        super().__init__(config, **kwargs)
        if self.config.action.command_rate == "action":
            raise ValueError("command_rate 'action' is single-agent only (SlungLoad-v1)")
        self.v1 = TrackingAdapter(self.core, self.config)
        size = self.v1.layout.size
        self.observation_spaces = {a: spaces.Box(-np.inf, np.inf, (size,), np.float32)
                                   for a in AGENTS}
        self.state_space = spaces.Box(-np.inf, np.inf, (size,), np.float32)
        self._perm, self._sign = mirror_permutation(self.v1.layout)
        self._obs = np.zeros(size, dtype=np.float32)

    @classmethod
    def default_config(cls) -> TrackingTaskConfig:
        """The tree used without ``config``: the ``SlungLoad-v1`` interface (as
        ``SlungLoadTrackingEnv.default_config``)."""
        return tracking_v1_config()

    @classmethod
    def _resolve_config(cls, config: Any, options: Mapping[str, Any]) -> Any:
        return TrackingTaskConfig.resolve(config, options, cls.default_config())

    def _core_reset(self, initial_offset_m: Any) -> tuple[np.ndarray, dict[str, Any]]:
        return self.v1.reset(self.np_random, initial_offset_m)

    def _core_step(self, action: np.ndarray) -> Any:
        return self.v1.step(action)


def tracking_parallel_env(**kwargs: Any) -> SlungLoadTrackingParallelEnv:
    """The v1 PettingZoo parallel env."""
    return SlungLoadTrackingParallelEnv(**kwargs)
