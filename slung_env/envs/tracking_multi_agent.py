"""The v1 tracking task in the PettingZoo parallel env (``tracking_parallel_env``).

Same agents, actions, mirror and reward as ``SlungLoadParallelEnv``; the task, action
origin, thrust-rate feed-forward and lookahead observation are ``SlungLoad-v1``'s
(``TrackingAdapter``). The lookahead entries are world-frame vectors, so ``uav_1`` sees them
reflected (``x -> -x``) like every other vector: the observation stays mirror-equivariant.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from slung_env.envs.config import THRUST_SCALE_N
from slung_env.envs.core import mirror_permutation
from slung_env.envs.multi_agent import AGENTS, SlungLoadParallelEnv
from slung_env.envs.tracking import (
    COMMAND_FILTER_S,
    RATE_ACTION_SCALE_N_S,
)
from slung_env.envs.tracking_adapter import TrackingAdapter, core_action_mode
from slung_env.envs.tracking_env import V1_EPISODE_LENGTH_S

__all__ = ["SlungLoadTrackingParallelEnv", "tracking_parallel_env"]


class SlungLoadTrackingParallelEnv(SlungLoadParallelEnv):
    """Two cooperating agents on the v1 tracking task (observation ``(62,)`` per agent,
    ``(65,)`` with ``error_integral``, ``(71,)`` with ``external_force``, ``(74,)`` with both).

    Arguments: those of ``SlungLoadParallelEnv`` plus ``action_mode`` (default
    ``"feedforward"``), ``tracking``, ``domain_randomization``, ``expert``, ``command_rate``,
    ``observation``, ``command_filter_s``, ``error_integral``, ``external_force``,
    ``expert_model`` as in ``SlungLoadTrackingEnv``;
    ``episode_length_s`` defaults to 20 s.

    ## Version history
    - v1: tracking task, lookahead observation, feed-forward action mode.
    """

    metadata = {**SlungLoadParallelEnv.metadata, "name": "slung_load_v1"}

    def __init__(self, *, action_mode: str = "feedforward", tracking: Any = None,
                 domain_randomization: Any = None, expert: bool = False,
                 command_rate: str = "finite_difference",
                 rate_scale_n_s: float = RATE_ACTION_SCALE_N_S, observation: str = "absolute",
                 command_filter_s: float = COMMAND_FILTER_S, error_integral: bool = False,
                 external_force: bool = False, expert_model: str = "nominal",
                 episode_length_s: float | None = V1_EPISODE_LENGTH_S,
                 thrust_scale_n: float = THRUST_SCALE_N, **kwargs: Any) -> None:
        if command_rate == "action":
            raise ValueError("command_rate 'action' is single-agent only (SlungLoad-v1)")
        super().__init__(action_mode=core_action_mode(action_mode),
                         episode_length_s=episode_length_s, thrust_scale_n=thrust_scale_n,
                         **kwargs)
        self.v1 = TrackingAdapter(self.core, action_mode, tracking, domain_randomization,
                                  expert, command_rate, rate_scale_n_s, observation,
                                  command_filter_s, error_integral, expert_model,
                                  external_force)
        size = self.v1.layout.size
        self.observation_spaces = {a: spaces.Box(-np.inf, np.inf, (size,), np.float32)
                                   for a in AGENTS}
        self.state_space = spaces.Box(-np.inf, np.inf, (size,), np.float32)
        self._perm, self._sign = mirror_permutation(self.v1.layout)
        self._obs = np.zeros(size, dtype=np.float32)

    def _core_reset(self, initial_offset_m: Any) -> tuple[np.ndarray, dict[str, Any]]:
        return self.v1.reset(self.np_random, initial_offset_m)

    def _core_step(self, action: np.ndarray) -> Any:
        return self.v1.step(action)


def tracking_parallel_env(**kwargs: Any) -> SlungLoadTrackingParallelEnv:
    """The v1 PettingZoo parallel env."""
    return SlungLoadTrackingParallelEnv(**kwargs)
