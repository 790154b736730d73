"""``SlungLoad-v1``: the tracking task (SPEC 13) on the ``SlungLoad-v0`` machinery."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from slung_env.envs.config import THRUST_SCALE_N
from slung_env.envs.core import _warn_unknown_options
from slung_env.envs.single_agent import SlungLoadEnv
from slung_env.envs.tracking import (
    TRACKING_OBS_SIZE,
    CommandRate,
    ExpertLabeler,
    TrackingTask,
    feedforward_thrust_w,
    tracking_observation,
)
from slung_env.scenarios.scenario import ScenarioSpec

__all__ = ["SlungLoadTrackingEnv", "V1_ACTION_MODES", "V1_EPISODE_LENGTH_S"]

V1_ACTION_MODES = ("feedforward", "thrust", "residual")
COMMAND_RATES = ("finite_difference", "none")
#: Default episode length (s): the tracking distribution's reference duration.
V1_EPISODE_LENGTH_S = 20.0


class SlungLoadTrackingEnv(SlungLoadEnv):
    """Payload trajectory tracking: a random feasible reference and domain every episode.

    Everything of ``SlungLoad-v0`` (reward terms, cost, termination, shield compatibility)
    holds; what differs:

    ## Task
    Each ``reset`` draws, from the env's ``np_random``, a reference of the tracking
    distribution (``configs/tasks/tracking.yaml``: waypoint sequences, Lissajous / figure-
    eight paths, offset hovers; feasibility-checked, never a scripted scenario's path) and a
    domain (``configs/tasks/randomization.yaml``: payload mass, cable lengths, wind, gusts,
    sensor noise, one UAV's rotor efficiency, initial offset). ``tracking=False`` keeps the
    ``scenario``'s reference; ``domain_randomization=False`` keeps its disturbances.

    ## Action space
    ``Box(-1, 1, (6,))`` as in v0. Modes:

    | action_mode | command (N) |
    |---|---|
    | ``"feedforward"`` (default) | ``u_i = u_i,ff(t) + thrust_scale_n a_i``, ``u_ff`` the |
    |  | reference's quasi-static formation thrusts (``tracking.feedforward_thrust_w``) |
    | ``"thrust"`` | ``u_i = u_i,hover + thrust_scale_n a_i`` (v0) |
    | ``"residual"`` | ``u_i = u_i,base + residual_scale_n a_i`` (v0) |

    ## Observation space
    ``Box(-inf, inf, (62,))``: the 47 entries of v0, then (``tracking.TRACKING_OBS_LAYOUT``)

    | index | quantity | scale |
    |---|---|---|
    | 47-58 | ``P_ref(t + h) - P_L`` for h = 0.1, 0.25, 0.5, 1.0 s | / 1 m |
    | 59-61 | reference velocity ``dP_ref(t)`` | / 2 m/s |

    (the reference acceleration is v0's entries 6-8, / g).

    ## Expert
    ``expert=True``: ``info["expert_action"]`` (6,) is AT-DEA's command for the state of the
    returned observation, expressed as an action of this mode (clipped to [-1, 1]), and
    ``info["expert_thrust_w"]`` the command itself (also in the reset info).

    ## Arguments
    Those of ``SlungLoadEnv`` (``scenario`` default ``"hover"`` only supplies the model
    mismatch-free base when ``tracking`` is on), plus ``tracking`` (TrackingConfig, mapping,
    YAML path, None = shipped, False = off), ``domain_randomization`` (same forms, False =
    off), ``expert`` (bool). ``episode_length_s`` defaults to 20 s.

    ## Version history
    - v1: tracking task, lookahead observation, feed-forward action mode, expert labels.
    - v0: hover-centred task (``SlungLoadEnv``).
    """

    def __init__(self, *, scenario: str | ScenarioSpec = "hover", action_mode: str = "feedforward",
                 thrust_scale_n: float = THRUST_SCALE_N,
                 tracking: Any = None, domain_randomization: Any = None,
                 expert: bool = False, episode_length_s: float | None = V1_EPISODE_LENGTH_S,
                 command_rate: str = "finite_difference", **kwargs: Any) -> None:
        if action_mode not in V1_ACTION_MODES:
            raise ValueError(f"action_mode must be one of {V1_ACTION_MODES}; got "
                             f"{action_mode!r}")
        if command_rate not in COMMAND_RATES:
            raise ValueError(f"command_rate must be one of {COMMAND_RATES}; got "
                             f"{command_rate!r}")
        if not isinstance(expert, bool):
            raise ValueError(f"expert must be a bool; got {expert!r}")
        super().__init__(scenario=scenario, thrust_scale_n=thrust_scale_n,
                         action_mode="thrust" if action_mode == "feedforward" else action_mode,
                         episode_length_s=episode_length_s, **kwargs)
        core = self.core
        self.action_mode = action_mode
        self.task = TrackingTask(core, tracking, domain_randomization)
        if action_mode == "feedforward":
            core.set_base_command(self._feedforward_command)
        self._u_ff = core.hover_thrust_w
        self._rate = CommandRate(core.dt)
        if command_rate == "finite_difference" and action_mode != "residual":
            core.set_command_rate(self._rate)
        self.expert = ExpertLabeler(core.params) if expert else None
        self.observation_space = spaces.Box(-np.inf, np.inf, (TRACKING_OBS_SIZE,), np.float32)

    def _feedforward_command(self) -> tuple[np.ndarray, None, None]:
        core = self.core
        self._u_ff = feedforward_thrust_w(core.reference.sample(core.time_s), core.params)
        return self._u_ff, None, None

    def base_command_w(self) -> np.ndarray:
        """(2, 3) the command a zero action sends at the current state and time (N)."""
        core = self.core
        if self.action_mode == "feedforward":
            return feedforward_thrust_w(core.reference.sample(core.time_s), core.params)
        if self.action_mode == "thrust":
            return core.hover_thrust_w
        out = core.controller.compute(core.time_s, core.measured, core.reference)
        return np.asarray(out.thrust_w, dtype=float)

    @property
    def action_scale_n(self) -> float:
        """N per unit action of this mode."""
        core = self.core
        return core.residual_scale_n if self.action_mode == "residual" else core.thrust_scale_n

    def _observation(self, obs_v0: np.ndarray) -> np.ndarray:
        core = self.core
        return tracking_observation(core, obs_v0, core.reference, core.time_s,
                                    core.measured.payload_pos_w)

    def _label(self, info: dict[str, Any]) -> None:
        if self.expert is None:
            return
        if self.action_mode == "residual":
            raise ValueError("expert labels need action_mode 'feedforward' or 'thrust' (in "
                             "residual mode the base controller is the expert)")
        info["expert_action"] = self.expert.action(self.core, self.base_command_w(),
                                                   self.action_scale_n)
        info["expert_thrust_w"] = self.expert.thrust_w.copy()

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        super(SlungLoadEnv, self).reset(seed=seed)
        options = options or {}
        _warn_unknown_options(options)
        offset = self.task.reset(self.np_random)
        if options.get("initial_offset_m") is not None:
            offset = options["initial_offset_m"]
        obs, info = self.core.reset(self.np_random, offset)
        self._rate.reset()
        info.update(self.task.info())
        if self.expert is not None:
            self.expert.reset(self.core)
            self._label(info)
        if self.render_mode == "human":
            self._rendering.render()
        return self._observation(obs), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        r = self.core.step(action)
        info = r.info
        if not r.terminated:
            self._label(info)
        if self.render_mode == "human":
            self._rendering.render()
        return self._observation(r.obs), r.reward, r.terminated, r.truncated, info

