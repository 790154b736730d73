"""Batched command hooks of the native vector env: one call for all N sub-envs.

A per-sub-env command hook (``slung_env.envs.core.CommandHook``, installed with
``SlungLoadVectorEnv.add_command_hook(k, hook)``) is called once per sub-env with a
``SystemState``. A batch hook (``add_batch_command_hook(hook)``) is called once per step
with the commands and measured cable states of all N sub-envs, so that a check which
passes for most of them (the safety projection's feasible fast path, the hard-limit
monitor) is one compiled call, and only the sub-envs that need more (a QP) are visited in
Python. Batch hooks run after the per-sub-env hooks, in the order they were installed; a
sub-env's step is the same whichever kind of hook it has (tested against single envs).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple, Protocol

import numpy as np

from slung_env.sim.state import SystemState

__all__ = ["BatchCommandHook", "BatchHookResult", "CommandBatch"]


class CommandBatch(NamedTuple):
    """What a batch hook reads (arrays owned by the env: read them, do not keep or edit).

    Attributes:
        thrust_w: (N, 2, 3) proposed commands (N, world frame).
        cable_dir: (N, 2, 3) measured unit cable directions q_i (payload -> UAV i).
        cable_omega_w: (N, 2, 3) measured cable angular velocities (rad/s).
        stepping: (N,) bool, the sub-envs that step (the others reset this step).
        measured_state: sub-env k -> its measured ``SystemState`` (for the few sub-envs a
            hook handles one at a time).
    """

    thrust_w: np.ndarray
    cable_dir: np.ndarray
    cable_omega_w: np.ndarray
    stepping: np.ndarray
    measured_state: Callable[[int], SystemState]


class BatchHookResult(NamedTuple):
    """What a batch hook returns; rows of sub-envs that do not step are ignored.

    Attributes:
        thrust_w: (N, 2, 3) commands to apply (N), finite on the stepping rows.
        info: step info entries as fresh (N, ...) arrays (numbers and bools only).
        reward_terms: named (N,) terms added to the reward (``info["reward_<name>"]``).
    """

    thrust_w: np.ndarray
    info: dict[str, np.ndarray]
    reward_terms: dict[str, np.ndarray] | None = None


class BatchCommandHook(Protocol):
    """A hook called once per step with every sub-env's command."""

    #: Names of the reward terms the hook adds (0 in the reset info).
    reward_term_names: tuple[str, ...]

    def reset_info(self) -> dict[str, Any]:
        """One sub-env's entries of the reset info (the step's keys, zero)."""

    def __call__(self, batch: CommandBatch) -> BatchHookResult:
        """The commands to apply and the step's info entries."""
