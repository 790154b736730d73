"""Argument checks of the native vector env (its own arguments and the env kwargs it takes)."""

from __future__ import annotations

import os
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode

from slung_env.envs.task_config import HoverTaskConfig

__all__ = ["AUTORESET_MODES", "ENV_KWARGS", "check_arguments", "autoreset_mode"]

#: Accepted ``autoreset_mode`` values (an ``AutoresetMode`` or its name, any case).
AUTORESET_MODES = (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP)
#: ``SlungLoadEnv`` keyword arguments the vector env takes: the hover task's options (the
#: leaves of ``HoverTaskConfig``), ``config`` and ``params``.
ENV_KWARGS = frozenset(HoverTaskConfig.keywords()) | {"config", "params"}


def _is_int(x: Any) -> bool:
    return isinstance(x, (int, np.integer)) and not isinstance(x, bool)


def autoreset_mode(value: Any) -> AutoresetMode:
    """The ``AutoresetMode`` named by ``value``; ValueError if not in ``AUTORESET_MODES``."""
    for mode in AUTORESET_MODES:
        if value == mode or value == mode.value or (
                isinstance(value, str) and value.lower().replace("-", "_") ==
                mode.name.lower()):
            return mode
    raise ValueError(f"autoreset_mode must be one of {[m.name.lower() for m in AUTORESET_MODES]}"
                     f"; got {value!r}")


def check_arguments(num_envs: Any, num_threads: Any, mode: Any, max_episode_steps: Any,
                    render_mode: Any) -> tuple[int, int, AutoresetMode]:
    """Validate the vector env's arguments.

    Returns:
        (N, thread count (default: the CPUs this process may use), autoreset mode).

    Raises:
        ValueError: a bad value (the message names it and the allowed range) or a
            ``render_mode`` (the task's options are validated by its config, which also
            refuses unknown keyword arguments).
    """
    if not (_is_int(num_envs) and num_envs >= 1):
        raise ValueError(f"num_envs must be an integer >= 1; got {num_envs!r}")
    if num_threads is None:
        num_threads = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") \
            else (os.cpu_count() or 1)
    if not (_is_int(num_threads) and num_threads >= 1):
        raise ValueError(f"num_threads must be an integer >= 1; got {num_threads!r}")
    if render_mode is not None:
        raise ValueError(f"render_mode must be None for the vector env; got {render_mode!r}"
                         " (render a sub-env through env.cores[k].sim)")
    if max_episode_steps is not None and not (_is_int(max_episode_steps)
                                              and max_episode_steps >= 1):
        raise ValueError(f"max_episode_steps must be an integer >= 1 or None; got "
                         f"{max_episode_steps!r}")
    return int(num_envs), int(num_threads), autoreset_mode(mode)
