"""The named tasks: task name -> env entry points and default config tree.

``TASKS`` maps each Gymnasium id to a ``Task``: the single env's entry point, the native
vector env's, the PettingZoo parallel env's factory and the default config tree. Every
registered id is one task at its first revision (``-v0``); ``SlungLoad-v0`` and
``SlungLoad-v1`` are aliases kept until 1.0: ``SlungLoad-v0`` is ``SlungLoadHover-v0``, and
``SlungLoad-v1`` is the tracking task with its own defaults (``tracking_v1_config()``), so
every caller of it builds the env it built before.

The two aliases are different tasks, not two revisions of one: Gymnasium would read them as
versions of a name ``SlungLoad`` and warn on every ``make("SlungLoad-v0")`` that it is out of
date. Their registry entries therefore carry the whole alias as their ``EnvSpec.name`` (the
field Gymnasium groups versions by), so neither is a version of the other and no registered
id warns (tested).

``register_envs()`` registers all of them (idempotent; ``import slung_env`` calls it);
``make_parallel(name, **kw)`` builds a task's PettingZoo parallel env.
"""

from __future__ import annotations

import importlib
from typing import Any, NamedTuple

import gymnasium

__all__ = ["Task", "TASKS", "HOVER_TASK_ID", "TRACKING_TASK_ID", "ALIASES", "register_envs",
           "make_parallel", "task", "load_entry_point", "MAX_EPISODE_STEPS"]

HOVER_TASK_ID = "SlungLoadHover-v0"
TRACKING_TASK_ID = "SlungLoadTracking-v0"
#: TimeLimit applied by ``gymnasium.make``: 65 s at 200 Hz, the longest built-in scenario
#: (staircase). The env truncates itself at ``episode_length_s``; this is a safety net.
MAX_EPISODE_STEPS = 13_000


class Task(NamedTuple):
    """One named task.

    Attributes:
        entry_point: ``"module:Class"`` of the Gymnasium env.
        vector_entry_point: ``"module:Class"`` of the native vector env.
        parallel_entry_point: ``"module:factory"`` of the PettingZoo parallel env.
        config_entry_point: ``"module:function"`` returning the task's default config
            tree (the ``config`` the registration passes to the envs). Named, not imported,
            like the env classes: the config modules load the numba kernels of the
            references, which ``import slung_env`` must not pay for.
    """

    entry_point: str
    vector_entry_point: str
    parallel_entry_point: str
    config_entry_point: str

    def default_config(self) -> Any:
        """The task's default config tree (a new object each call)."""
        return load_entry_point(self.config_entry_point)()


_HOVER = ("slung_env.envs.single_agent:SlungLoadEnv",
          "slung_env.vector.env:SlungLoadVectorEnv",
          "slung_env.envs.multi_agent:parallel_env")
_TRACKING = ("slung_env.envs.tracking_env:SlungLoadTrackingEnv",
             "slung_env.vector.tracking:SlungLoadTrackingVectorEnv",
             "slung_env.envs.tracking_multi_agent:tracking_parallel_env")

TASKS: dict[str, Task] = {
    HOVER_TASK_ID: Task(*_HOVER, "slung_env.envs.task_config:HoverTaskConfig.default"),
    TRACKING_TASK_ID: Task(*_TRACKING, "slung_env.envs.task_config:TrackingTaskConfig.default"),
    # aliases kept until 1.0
    "SlungLoad-v0": Task(*_HOVER, "slung_env.envs.task_config:HoverTaskConfig.default"),
    "SlungLoad-v1": Task(*_TRACKING, "slung_env.envs.task_config:tracking_v1_config"),
}
#: Alias -> the task it names.
ALIASES = {"SlungLoad-v0": HOVER_TASK_ID, "SlungLoad-v1": TRACKING_TASK_ID}


def task(name: str) -> Task:
    """The registered task ``name``.

    Raises:
        ValueError: an unknown name (the message lists the registered ones).
    """
    if name not in TASKS:
        raise ValueError(f"task must be one of {sorted(TASKS)}; got {name!r}")
    return TASKS[name]


def load_entry_point(entry_point: str) -> Any:
    """The object ``"module:attr"`` names (``attr`` may be dotted: ``Class.method``)."""
    module, _, attr = entry_point.partition(":")
    obj = importlib.import_module(module)
    for part in attr.split("."):
        obj = getattr(obj, part)
    return obj


def make_parallel(name: str = HOVER_TASK_ID, **kwargs: Any) -> Any:
    """The PettingZoo parallel env of task ``name`` with its default config (``config=``
    replaces it; other keyword arguments are overrides, as for ``gymnasium.make``)."""
    t = task(name)
    kwargs.setdefault("config", t.default_config())
    return load_entry_point(t.parallel_entry_point)(**kwargs)


def register_envs() -> None:
    """Register every task and alias with Gymnasium (no-op for ids already registered)."""
    for name, t in TASKS.items():
        if name in gymnasium.registry:
            continue
        # the config is resolved when an env is made, so registering costs no YAML parsing
        gymnasium.register(id=name, entry_point=t.entry_point,
                           vector_entry_point=t.vector_entry_point,
                           max_episode_steps=MAX_EPISODE_STEPS,
                           kwargs={"config": name})
        if name in ALIASES:  # not a version of a name "SlungLoad" (module docstring)
            gymnasium.registry[name].name = name
