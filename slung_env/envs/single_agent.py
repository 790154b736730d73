"""``SlungLoad-v0``: one Gymnasium agent commanding both quadrotors of the slung load."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from slung_env.control.base import Controller
from slung_env.envs.core import (
    ACTION_SIZE,
    OBS_SIZE,
    SlungLoadCore,
    warn_unknown_options,
)
from slung_env.envs.rendering import RENDER_MODES, MujocoRendering
from slung_env.envs.task_config import HoverTaskConfig
from slung_env.model.params import SystemParams

__all__ = ["SlungLoadEnv"]



class SlungLoadEnv(gymnasium.Env):
    """Two quadrotors carrying one cable-suspended payload, commanded by one agent.

    The agent sets the world-frame thrust vectors ``u_i`` (N) of both UAVs at the control
    rate (200 Hz by default); an inner attitude loop at the physics rate (1 kHz) tracks
    them (design §4). The task is to make the payload follow the scenario's reference.

    ## Action space
    ``Box(-1, 1, (6,), float32)``: ``a = [a_1 (3); a_2 (3)]``, world frame (x, y, z; z up).

    | action_mode | command sent to the inner loop (N) |
    |---|---|
    | ``"thrust"`` (default) | ``u_i = u_i,hover + thrust_scale_n * a_i`` (10 N per unit) |
    | ``"residual"`` | ``u_i = u_i,base + residual_scale_n * a_i`` (2 N per unit) |

    ``u_base`` is the base controller's command for the measured state (its thrust-rate
    feed-forward is passed on unless a command hook changes the command).

    Out-of-range actions are clipped to [-1, 1] and reported (``info["action_clipped"]``,
    ``info["action_clip_amount"]`` = max |a - clip(a)|); a NaN/inf element raises
    ``ValueError`` naming it. ``u_hover`` is the model's static hover thrust (design §3).

    ## Observation space
    ``Box(-inf, inf, (47,), float32)``, from the *measured* state (sensor noise of the
    scenario), world frame, errors are state minus reference:

    | index | quantity | scale |
    |---|---|---|
    | 0-2 | payload position error P_L - P_ref | / 1 m |
    | 3-5 | payload velocity error | / 2 m/s |
    | 6-8 | reference acceleration (feed-forward) | / g |
    | 9-11, 12-14 | cable directions q_1, q_2 (unit, payload -> UAV) | 1 |
    | 15-17, 18-20 | cable angular velocities w_i = q_i x dq_i | / 5 rad/s |
    | 21-23, 24-26 | UAV 1 body z axis, body x axis (R e3, R e1: continuous attitude) | 1 |
    | 27-29, 30-32 | UAV 2 body z axis, body x axis | 1 |
    | 33-35, 36-38 | UAV 1, UAV 2 body rates | / 10 rad/s |
    | 39, 40 | measured tensions T_1, T_2 | / model hover tension (2.22 N) |
    | 41-46 | last (clipped) action | 1 |

    The layout is ``slung_env.envs.observation.OBS`` (named blocks; ``OBS_LAYOUT`` is its
    tuple form); scales ``ObservationScales``.

    ## Rewards
    ``reward`` is the sum of the ``info["reward_<term>"]`` entries (tested;
    ``slung_env.envs.info.reward_terms_of``), terms from the *true* state:

    | term | value per step |
    |---|---|
    | ``tracking`` | ``-(tracking_per_m |P_L - P_ref| + tracking_per_m_s |dP_L - dP_ref|)`` |
    | ``swing`` | ``-swing_per_rad * sum_i angle(q_i, q_ref,i)`` (rad) |
    | ``effort`` | ``-effort * mean(a^2)`` |
    | ``smoothness`` | ``-smoothness * mean(((a - a_prev) / 2)^2)`` |
    | ``alive`` | ``+alive`` on every step that does not terminate |
    | ``projection`` | only under ``SafetyProjection``: ``-penalty_per_n |u* - u_nom|`` |

    ``q_ref`` is the quasi-static formation of the reference (design §5.4). Defaults:
    ``RewardWeights()`` = 2.0 /m, 0.2 /(m/s), 1.0 /rad, 0.05, 0.1, 1.0.

    ## Cost (safe RL)
    ``info["violation_<name>_<unit>"]``: violation magnitudes, 0 when satisfied (true
    state, applied command, limits from ``params.limits``):

    | key | magnitude |
    |---|---|
    | ``violation_tension_n`` | N outside [tension_min_n, tension_max_n], summed over cables |
    | ``violation_tilt_deg`` | deg of angle(u_i, e3) above tilt_max_deg, summed over UAVs |
    | ``violation_thrust_n`` | N of |u_i| outside [thrust_min_n, thrust_max_n], summed |
    | ``violation_clearance_m`` | m of horizontal UAV-UAV distance below clearance_m |
    | ``violation_cable_angle_deg`` | deg of angle(q_i, e3) outside [cable_angle_min_deg, |
    |  | cable_angle_max_deg] |

    ``info["cost"] = sum_k CostWeights_k * violation_k >= 0`` (defaults 1/N, 0.1/deg,
    0.1/N, 10/m, 0.1/deg).

    ## Info
    Numbers and numpy arrays only, the same keys at ``reset`` and at every ``step`` (the
    info contract, ``slung_env.envs.info``; at reset the step entries are 0): the
    ``reward_*``, ``cost`` and ``violation_*`` entries above; ``tension_n`` (true, (2,) N),
    ``thrust_w`` (applied, (2, 3) N), ``termination_code`` (``TerminationReason`` as an
    int, 0 while running; names ``TERMINATION_NAMES``), ``action_clipped`` (flag, a 0-d bool
    array), ``action_clip_amount``, ``time_s``, ``position_error_m`` (m),
    ``simulator_warning`` (flag; the message is ``env.unwrapped.core.simulator_warning``) and
    the episode's domain: ``domain_payload_mass_kg``, ``domain_cable_length_m`` (2,),
    ``domain_wind_mean_m_s`` (3,), ``domain_gust_std_m_s``, ``domain_initial_offset_m``
    (3,). Residual mode adds ``base_thrust_w`` (2, 3) and ``base_ok`` (flag; the message is
    ``core.base_message``). The scenario's name is ``env.unwrapped.core.scenario.name``.

    ## Episode end
    ``terminated`` (``info["termination_code"]``) on, in this order of precedence:
    ``"non_finite_state"``, ``"ground_contact"`` (payload or a UAV below
    ``floor_height_m`` = 0.1 m), ``"uav_collision"`` (UAV-UAV distance < 0.5 m),
    ``"excessive_tilt"`` (a body z axis > 75 deg from vertical), ``"out_of_bounds"``
    (payload > 3 m from the reference), ``"simulator_warning"`` (MuJoCo instability),
    ``"collision"`` (any MuJoCo contact). Thresholds: ``TerminationConfig``. ``truncated``
    only when ``episode_length_s`` is reached without termination; a crash is never
    reported as truncated. A non-finite terminal observation has its entries set to 0.

    ``gymnasium.make`` adds a ``TimeLimit`` of 13,000 steps (65 s, the longest built-in
    scenario) as a safety net; the env's own ``episode_length_s`` is what normally ends an
    episode. For longer episodes pass ``max_episode_steps`` to ``make`` as well.

    ## Arguments
    ``config``: the task's tree (``HoverTaskConfig``; a task name; a mapping or YAML path of
    what differs from the defaults; None: ``default_config()``); the options below are
    keyword overrides of its leaves
    (``slung_env.envs.task_config``), the rest are construction arguments.

    | argument | default | meaning |
    |---|---|---|
    | ``scenario`` | ``"hover"`` | name in ``configs/scenarios`` or a ``ScenarioSpec`` |
    | ``params`` | ``SystemParams()`` | nominal model (limits, rates, masses) |
    | ``action_mode`` | ``"thrust"`` | ``"thrust"`` or ``"residual"`` |
    | ``thrust_scale_n`` | 10.0 | N per unit action, thrust mode |
    | ``residual_scale_n`` | 2.0 | N per unit action, residual mode |
    | ``base_controller`` | best registered | residual base: a name or a ``Controller`` |
    | ``base_controller_config`` | None | config mapping for ``make_controller`` |
    | ``reward_weights`` | ``RewardWeights()`` | dataclass or mapping |
    | ``cost_weights`` | ``CostWeights()`` | dataclass or mapping |
    | ``termination`` | ``TerminationConfig()`` | dataclass or mapping |
    | ``randomization`` | off | ``Randomization``: mass, lengths, wind, offset ranges |
    | ``episode_length_s`` | scenario duration | whole multiple of the control period |
    | ``render_mode`` | None | ``"rgb_array"`` or ``"human"`` |
    | ``render_width``, ``render_height``, ``camera`` | 640, 480, ``"track"`` | image size, camera |

    The default base controller is the first registered of ``"at-dea"``, ``"dea"``,
    ``"dea-nominal"``, ``"pd"``, ``"hover-pd"`` (``core.BASE_CONTROLLER_PREFERENCE``).
    Unknown keyword arguments raise ``TypeError`` naming them; unknown keys in the mapping
    forms raise ``ValueError``. ``reset(options={"initial_offset_m": (3,)})`` overrides the
    initial payload offset for one episode (unknown option keys are ignored with a warning).

    ``reset`` is a keyframe reset, no model rebuild; randomised masses/lengths are written
    into the compiled model in place (timings: ``docs/benchmarks.md``).

    ## Version history
    - v0: initial version (this one).
    """

    metadata = {"render_modes": list(RENDER_MODES), "render_fps": 200}

    def __init__(self, config: HoverTaskConfig | Mapping[str, Any] | str | None = None, *,
                 params: SystemParams | None = None,
                 base_controller: str | Controller | None = None,
                 base_controller_config: Mapping[str, Any] | None = None,
                 render_mode: str | None = None, render_width: int = 640,
                 render_height: int = 480, camera: str = "track", **options: Any) -> None:
        self.config = HoverTaskConfig.resolve(config, options, type(self).default_config())
        self._build(self.config.core_kwargs(), params, base_controller, base_controller_config,
                    render_mode, render_width, render_height, camera)
        self.action_space = spaces.Box(-1.0, 1.0, (ACTION_SIZE,), np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (OBS_SIZE,), np.float32)

    @classmethod
    def default_config(cls) -> HoverTaskConfig:
        """The task's defaults (``SlungLoadHover-v0``)."""
        return HoverTaskConfig.default()

    def _build(self, core_kwargs: dict[str, Any], params: SystemParams | None,
               base_controller: Any, base_controller_config: Any, render_mode: str | None,
               render_width: int, render_height: int, camera: str) -> None:
        self.core = SlungLoadCore(params=params, base_controller=base_controller,
                                  base_controller_config=base_controller_config, **core_kwargs)
        self.metadata = {**type(self).metadata,
                         "render_fps": self.core.params.rates.control_hz}
        self.render_mode = render_mode
        self._rendering = MujocoRendering(self.core.sim.model, self.core.sim.data, render_mode,
                                          render_width, render_height, camera)

    @property
    def dt(self) -> float:
        """Control period (s) = physics timestep x substeps."""
        return self.core.dt

    @property
    def params(self) -> SystemParams:
        """Nominal model parameters."""
        return self.core.params

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        options = options or {}
        warn_unknown_options(options)
        obs, info = self.core.reset(self.np_random, options.get("initial_offset_m"))
        if self.render_mode == "human":
            self._rendering.render()
        return obs, info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        r = self.core.step(action)
        if self.render_mode == "human":
            self._rendering.render()
        return r.obs, r.reward, r.terminated, r.truncated, r.info

    def render(self) -> np.ndarray | None:
        return self._rendering.render()

    def close(self) -> None:
        self._rendering.close()
