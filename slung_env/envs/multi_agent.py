"""PettingZoo ``ParallelEnv``: one agent per quadrotor, a shared cooperative reward.

Usage::

    from slung_env.envs.multi_agent import parallel_env
    env = parallel_env(scenario="hover")
    obs, infos = env.reset(seed=0)
    obs, rewards, terminations, truncations, infos = env.step(
        {agent: env.action_space(agent).sample() for agent in env.agents})

Built on the same ``SlungLoadCore`` as ``SlungLoad-v0``: same scenarios, reward terms,
cost, termination and arguments; only the action split and the observation frames differ.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec

from slung_env.envs.core import (
    ACTION_SIZE,
    OBS_SIZE,
    SlungLoadCore,
    mirror_permutation,
    warn_unknown_options,
)
from slung_env.envs.rendering import RENDER_MODES, MujocoRendering
from slung_env.envs.task_config import HoverTaskConfig
from slung_env.model.params import SystemParams

__all__ = ["SlungLoadParallelEnv", "parallel_env", "env", "AGENTS", "MIRROR_ACTION"]

AGENTS = ("uav_0", "uav_1")
# Reflection through the y-z plane, applied to UAV 1's actions (its frame -> world).
MIRROR_ACTION = np.array([-1.0, 1.0, 1.0])


class SlungLoadParallelEnv(ParallelEnv):
    """Two cooperating agents ``"uav_0"``, ``"uav_1"``, each commanding its own thrust vector.

    ## Spaces (identical for both agents, so one policy can be shared)
    - action ``Box(-1, 1, (3,), float32)``: the agent's thrust delta in *its own frame*:
      ``u_0 = u_0,hover + scale * a_0`` and ``u_1 = u_1,hover + scale * M a_1`` with
      ``M = diag(-1, 1, 1)`` (and ``u_base`` instead of ``u_hover`` in residual mode).
    - observation ``Box(-inf, inf, (47,), float32)``: the single-agent layout (see
      ``SlungLoadEnv``) seen from the agent: its own cable, attitude, body rate, tension and
      last action come first (the ``*_0`` slots), the other vehicle's second.

    ## Agent-relative frames (mirror)
    The hover formation is symmetric under the reflection ``M`` through the y-z plane, which
    swaps the two vehicles (cable 1 leans to -x, cable 2 to +x). ``uav_0`` observes in the
    world frame; ``uav_1`` observes the reflected system: vectors ``v -> M v``, axial
    quantities (cable angular velocities, body rates and, because the reflected attitude is
    ``M R M``, the body x axis) ``v -> -M v``, tensions unchanged, and its actions are
    reflected back by ``M``. Hence at any state and its mirror image the two agents receive
    identical observations, and identical actions produce mirror-image commands (tested):
    parameter sharing across the two agents is exact for a symmetric task.

    ## Rewards, cost, termination
    One shared reward (the single-agent reward, same named terms) to both agents; both
    terminate or truncate together; ``infos[agent]`` holds the same entries as the
    single-agent ``info`` (the same dict object for both agents).

    ## Centralised critic
    ``state()`` returns the world-frame observation (the single-agent one), ``state_space``
    its space.

    Arguments: those of ``SlungLoadEnv`` (``config``, its keyword overrides ``scenario``,
    ``action_mode``, ..., and ``params``, ``render_mode``); unknown ones raise ``TypeError``.

    ## Version history
    - v0: initial version.
    """

    metadata = {"name": "slung_load_v0", "render_modes": list(RENDER_MODES), "render_fps": 200,
                "is_parallelizable": True}

    def __init__(self, config: HoverTaskConfig | Mapping[str, Any] | str | None = None, *,
                 params: SystemParams | None = None, base_controller: Any = None,
                 base_controller_config: Mapping[str, Any] | None = None,
                 render_mode: str | None = None, render_width: int = 640,
                 render_height: int = 480, camera: str = "track", **options: Any) -> None:
        self.config = self._resolve_config(config, options)
        self.core = SlungLoadCore(params=params, base_controller=base_controller,
                                  base_controller_config=base_controller_config,
                                  **self.config.core_kwargs())
        self.metadata = {**type(self).metadata,
                         "render_fps": self.core.params.rates.control_hz}
        self.render_mode = render_mode
        self._rendering = MujocoRendering(self.core.sim.model, self.core.sim.data, render_mode,
                                          render_width, render_height, camera)
        self.possible_agents = list(AGENTS)
        self.agents: list[str] = []
        obs_space = spaces.Box(-np.inf, np.inf, (OBS_SIZE,), np.float32)
        act_space = spaces.Box(-1.0, 1.0, (3,), np.float32)
        # One space object per agent (seeded separately), identical in shape and bounds.
        self.observation_spaces = {a: obs_space if i == 0 else
                                   spaces.Box(-np.inf, np.inf, (OBS_SIZE,), np.float32)
                                   for i, a in enumerate(AGENTS)}
        self.action_spaces = {a: act_space if i == 0 else
                              spaces.Box(-1.0, 1.0, (3,), np.float32)
                              for i, a in enumerate(AGENTS)}
        self.state_space = spaces.Box(-np.inf, np.inf, (OBS_SIZE,), np.float32)
        self._perm, self._sign = mirror_permutation()
        self._action = np.zeros(ACTION_SIZE)
        self._obs = np.zeros(OBS_SIZE, dtype=np.float32)
        self.np_random, _ = seeding.np_random()

    @classmethod
    def default_config(cls) -> HoverTaskConfig:
        """The task's defaults (``SlungLoadHover-v0``)."""
        return HoverTaskConfig.default()

    @classmethod
    def _resolve_config(cls, config: Any, options: Mapping[str, Any]) -> Any:
        return HoverTaskConfig.resolve(config, options, cls.default_config())

    def observation_space(self, agent: str) -> spaces.Box:
        return self.observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Box:
        return self.action_spaces[agent]

    @property
    def dt(self) -> float:
        """Control period (s)."""
        return self.core.dt

    def _split(self, obs: np.ndarray) -> dict[str, np.ndarray]:
        self._obs = obs
        return {AGENTS[0]: obs.copy(), AGENTS[1]: obs[self._perm] * self._sign}

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        if seed is not None:
            self.np_random, _ = seeding.np_random(seed)
        options = options or {}
        warn_unknown_options(options)
        obs, info = self._core_reset(options.get("initial_offset_m"))
        self.agents = list(AGENTS)
        if self.render_mode == "human":
            self._rendering.render()
        return self._split(obs), {a: info for a in AGENTS}

    def step(self, actions: Mapping[str, Any]
             ) -> tuple[dict[str, np.ndarray], dict[str, float], dict[str, bool],
                        dict[str, bool], dict[str, dict[str, Any]]]:
        if not self.agents:
            raise RuntimeError("the episode is over (or reset() was not called); call reset()")
        missing = [a for a in AGENTS if a not in actions]
        extra = sorted(set(actions) - set(AGENTS))
        if missing or extra:
            raise ValueError(f"actions must have one entry per agent {list(AGENTS)}; "
                             f"missing {missing}, unknown {extra}")
        act = self._action
        for i, agent in enumerate(AGENTS):
            a = np.asarray(actions[agent], dtype=np.float64)
            if a.shape != (3,):
                raise ValueError(f"actions[{agent!r}] must have shape (3,); got {a.shape}")
            bad = np.flatnonzero(~np.isfinite(a))
            if bad.size:
                raise ValueError(f"actions[{agent!r}][{bad[0]}] must be finite; got {a[bad[0]]}")
            act[3 * i:3 * i + 3] = a if i == 0 else a * MIRROR_ACTION
        r = self._core_step(act)
        if self.render_mode == "human":
            self._rendering.render()
        obs = self._split(r.obs)
        rewards = {a: r.reward for a in AGENTS}
        terminations = {a: r.terminated for a in AGENTS}
        truncations = {a: r.truncated for a in AGENTS}
        infos = {a: r.info for a in AGENTS}
        if r.terminated or r.truncated:
            self.agents = []
        return obs, rewards, terminations, truncations, infos

    # Task hooks (a subclass with another task, e.g. the v1 tracking env, replaces them).
    def _core_reset(self, initial_offset_m: Any) -> tuple[np.ndarray, dict[str, Any]]:
        return self.core.reset(self.np_random, initial_offset_m)

    def _core_step(self, action: np.ndarray) -> Any:
        return self.core.step(action)

    def state(self) -> np.ndarray:
        """World-frame observation (OBS_SIZE,) float32 for a centralised critic."""
        return self._obs.copy()

    def render(self) -> np.ndarray | None:
        return self._rendering.render()

    def close(self) -> None:
        self._rendering.close()


def parallel_env(**kwargs: Any) -> SlungLoadParallelEnv:
    """The PettingZoo parallel env (PettingZoo's module-level factory convention)."""
    return SlungLoadParallelEnv(**kwargs)


def env(**kwargs: Any):
    """The AEC version (``pettingzoo.utils.conversions.parallel_to_aec``)."""
    return parallel_to_aec(parallel_env(**kwargs))
