"""Shared step logic of the slung-load environments (Gymnasium and PettingZoo).

``SlungLoadCore`` owns the simulator, the scenario reference, the optional residual base
controller and the command hooks, and runs the task each step. The task is split by
concern: ``actions`` (action -> thrust), ``observation`` (layout, builder, mirror),
``rewards``, ``costs`` (constraint violations), ``termination`` (``TerminationReason``),
``randomization`` (domain draws, in-place model edit) and ``task`` (the one-pass kernel
that calls them). The single-agent and the multi-agent envs are thin API adapters over
the core (dm_control's Physics / Task / Environment split).

Hot path. One ``step`` is the simulator step (5 physics steps with the inner loop) plus
three numba kernels (``actions.clip_action``: finiteness check and clip;
``actions.map_thrust``: u = u_base + scale a; ``task.evaluate``: observation, reward
terms, violations, cost and termination in one pass), one reference sample and the info
dict. Mode differences (thrust vs residual) are bound once at construction, not branched
on in ``step``. ``benchmarks/bench_env.py`` measures the envs (``docs/benchmarks.md``).

Command hooks. After the action -> thrust mapping each installed hook may replace the
command (``hook(measured_state, thrust_w) -> HookResult``); the safety projection wrapper
is one. A hook can add named reward terms (summed into the reward, ``info["reward_<name>"]``)
and info entries; a hook with info entries gives their reset values through an optional
``reset_info() -> dict`` (the info contract, ``slung_env.envs.info``: same keys at reset and
at every step, numbers and numpy arrays only).
What happens to the base controller's thrust-rate feed-forward when a hook changes the
command is decided by ``slung_env.safety.feedforward.corrected_thrust_rate``.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from typing import Any, NamedTuple, Protocol

import numpy as np

from slung_env.control.base import Controller
from slung_env.control.registry import CONTROLLER_NAMES, make_controller
from slung_env.envs.actions import ACTION_MODES, ACTION_SIZE
from slung_env.envs.actions import clip_action as _clip_action
from slung_env.envs.actions import map_thrust as _map_thrust
from slung_env.envs.config import (  # re-exported here
    OBSERVATION_SCALES,
    RESIDUAL_SCALE_N,
    THRUST_SCALE_N,
    CostWeights,
    ObservationScales,
    Randomization,
    RewardWeights,
    TerminationConfig,
    check,
    from_mapping,
    is_num,
)
from slung_env.envs.costs import VIOLATION_NAMES
from slung_env.envs.info import (
    DOMAIN_INFO_KEYS,
    REWARD_INFO_KEYS,
    VIOLATION_INFO_KEYS,
    as_entry,
    body_tilt_deg,
    flag,
    fresh,
    reward_key,
)
from slung_env.envs.observation import (
    OBS_LAYOUT,
    OBS_SIZE,
    ObservationBuilder,
    mirror_permutation,
)
from slung_env.envs.randomization import PhysicalRandomizer, draw_episode
from slung_env.envs.rewards import REWARD_TERMS
from slung_env.envs.task import (
    N_OUT,
    O_ALIVE,
    O_COST,
    O_POS_ERR,
    O_TERMS,
    O_VIOL,
    TASK_CONSTANTS,
    pack_task_constants,
)
from slung_env.envs.task import evaluate as _evaluate
from slung_env.envs.termination import TERMINATION_NAMES, TerminationReason
from slung_env.model.params import SystemParams
from slung_env.safety.feedforward import corrected_thrust_rate
from slung_env.scenarios.references import PayloadReference
from slung_env.scenarios.scenario import ScenarioSpec, load_scenario
from slung_env.sim.simulator import Simulator
from slung_env.sim.state import SystemState

__all__ = [
    "ACTION_MODES",
    "ACTION_SIZE",
    "OBS_SIZE",
    "OBS_LAYOUT",
    "REWARD_TERMS",
    "VIOLATION_NAMES",
    "TERMINATION_NAMES",
    "TerminationReason",
    "BASE_CONTROLLER_PREFERENCE",
    "RewardWeights",
    "CostWeights",
    "TerminationConfig",
    "Randomization",
    "ObservationScales",
    "OBSERVATION_SCALES",
    "HookResult",
    "CommandHook",
    "StepResult",
    "SlungLoadCore",
    "default_base_controller",
    "mirror_permutation",
    "RESET_OPTIONS",
]

#: Residual-mode default base controller: the first of these that is registered.
BASE_CONTROLLER_PREFERENCE = ("at-dea", "dea", "dea-nominal", "pd", "hover-pd")

_N_K = TASK_CONSTANTS.size
_T_NONE = int(TerminationReason.NONE)
_T_WARNING = int(TerminationReason.SIMULATOR_WARNING)
_T_COLLISION = int(TerminationReason.COLLISION)
#: ``info["termination_code"]`` values (immutable numpy scalars, shared by all infos).
_CODES = tuple(np.int64(r) for r in TerminationReason)
#: Historical name of the in-place model editor (``randomization.PhysicalRandomizer``).
_PhysicalRandomizer = PhysicalRandomizer


# --------------------------------------------------------------------------- hooks
class HookResult(NamedTuple):
    """What a command hook returns.

    Attributes:
        thrust_w: (2, 3) command to apply instead (N, world frame), finite.
        info: flat entries merged into the step's info (numbers / numpy arrays, e.g.
            ``{"safety_correction_norm_n": ...}``), or None.
        reward_terms: named terms added to the reward and to the info as ``reward_<name>``.
    """

    thrust_w: np.ndarray
    info: dict[str, Any] | None = None
    reward_terms: dict[str, float] | None = None


class CommandHook(Protocol):
    """Transforms the command after the action -> thrust mapping (e.g. a safety filter).

    Optional members the env reads for the reset info (the same keys at reset and at every
    step): ``reset_info() -> dict`` (the hook's info entries with their reset values) and
    ``reward_term_names`` (the names of the reward terms it adds, 0 at reset).
    """

    def __call__(self, state: SystemState, thrust_w: np.ndarray) -> HookResult:
        """``state`` is the measured state the command is computed for; ``thrust_w`` (2, 3)."""
        ...


class StepResult(NamedTuple):
    """One core step: observation (OBS_SIZE,) float32 (world frame), reward, flags, info."""

    obs: np.ndarray
    reward: float
    terminated: bool
    truncated: bool
    info: dict[str, Any]


# --------------------------------------------------------------------------- helpers
def default_base_controller() -> str:
    """The best registered controller for the residual mode (``BASE_CONTROLLER_PREFERENCE``)."""
    for name in BASE_CONTROLLER_PREFERENCE:
        if name in CONTROLLER_NAMES:
            return name
    raise RuntimeError(f"no residual base controller registered; have {CONTROLLER_NAMES}")


#: Keys of ``reset(options=...)`` the envs understand.
RESET_OPTIONS = ("initial_offset_m",)


def warn_unknown_options(options: Mapping[str, Any]) -> None:
    """Warn about unknown reset options (PettingZoo's API test requires accepting them)."""
    unknown = sorted(set(options) - set(RESET_OPTIONS))
    if unknown:
        warnings.warn(f"ignoring unknown reset option(s) {unknown}; known: {list(RESET_OPTIONS)}",
                      stacklevel=3)


# --------------------------------------------------------------------------- the core
class SlungLoadCore:
    """Task and step logic shared by ``SlungLoadEnv`` and the PettingZoo parallel env.

    Args:
        params: nominal model parameters (task, observation scales, base controller,
            safety projection); ``SystemParams()`` if None.
        scenario: a scenario name (``configs/scenarios``) or a ``ScenarioSpec``; its
            reference, disturbances, model mismatch and initial offset are used.
        action_mode: ``"thrust"`` (u = u_hover + thrust_scale_n a) or ``"residual"``
            (u = u_base + residual_scale_n a).
        thrust_scale_n: N per unit action in thrust mode, per axis.
        residual_scale_n: N per unit action in residual mode, per axis.
        base_controller: residual base: a registered name or a ``Controller``; None picks
            ``default_base_controller()``. Ignored in thrust mode.
        base_controller_config: config mapping for ``make_controller`` (None: its YAML).
        reward_weights, cost_weights, termination, randomization: dataclass instances or
            mappings of their fields (unknown keys raise ValueError).
        episode_length_s: episode length (s), a whole number of control periods; None = the
            scenario reference's duration.
    """

    def __init__(self, *, params: SystemParams | None = None,
                 scenario: str | ScenarioSpec = "hover", action_mode: str = "thrust",
                 thrust_scale_n: float = THRUST_SCALE_N,
                 residual_scale_n: float = RESIDUAL_SCALE_N,
                 base_controller: str | Controller | None = None,
                 base_controller_config: Mapping[str, Any] | None = None,
                 reward_weights: RewardWeights | Mapping[str, Any] | None = None,
                 cost_weights: CostWeights | Mapping[str, Any] | None = None,
                 termination: TerminationConfig | Mapping[str, Any] | None = None,
                 randomization: Randomization | Mapping[str, Any] | None = None,
                 episode_length_s: float | None = None) -> None:
        params = SystemParams() if params is None else params
        check(isinstance(params, SystemParams), "params", "a SystemParams", params)
        if isinstance(scenario, str):
            scenario = load_scenario(scenario)
        check(isinstance(scenario, ScenarioSpec), "scenario",
               "a scenario name or a ScenarioSpec", scenario)
        check(action_mode in ACTION_MODES, "action_mode", f"one of {ACTION_MODES}",
               action_mode)
        check(is_num(thrust_scale_n) and thrust_scale_n > 0, "thrust_scale_n",
               "a finite number > 0 (N)", thrust_scale_n)
        check(is_num(residual_scale_n) and residual_scale_n > 0, "residual_scale_n",
               "a finite number > 0 (N)", residual_scale_n)
        self.params = params
        self.scenario = scenario
        self.action_mode = action_mode
        self.thrust_scale_n = float(thrust_scale_n)
        self.residual_scale_n = float(residual_scale_n)
        self.reward_weights = from_mapping(RewardWeights, reward_weights, "reward_weights")
        self.cost_weights = from_mapping(CostWeights, cost_weights, "cost_weights")
        self.termination = from_mapping(TerminationConfig, termination, "termination")
        self.randomization = from_mapping(Randomization, randomization, "randomization")
        self.reference: PayloadReference = scenario.make_reference()

        self.dt = params.rates.control_dt_s
        length = self.reference.duration_s if episode_length_s is None else episode_length_s
        check(is_num(length) and length > 0, "episode_length_s", "a finite number > 0 (s)",
               episode_length_s)
        steps = round(float(length) / self.dt)
        check(steps >= 1 and abs(steps * self.dt - float(length)) <= 1e-9 * max(1.0, length),
               "episode_length_s", f"a whole multiple of the control period {self.dt} s",
               episode_length_s)
        self.max_steps = int(steps)
        self.episode_length_s = steps * self.dt

        self._sim_params = scenario.sim_params(params)
        self.sim = Simulator(self._sim_params, disturbances=scenario.disturbances)
        self._base_disturbances = scenario.disturbances
        self._randomizer = PhysicalRandomizer(self.sim)
        self._noise = scenario.disturbances.noise.active

        self._u_hover = params.hover_thrusts_w()
        self._thrust_gain: np.ndarray | None = None  # base controller's, for the inner loop
        if action_mode == "thrust":
            self.controller: Controller | None = None
            self._base_spec: tuple[Any, Any] | None = None  # what base_twin rebuilds
            self._scale = self.thrust_scale_n
            self._base_command = self._hover_command
        else:
            self.controller = self._make_base(base_controller, base_controller_config)
            self._base_spec = (base_controller, base_controller_config)
            self._scale = self.residual_scale_n
            self._base_command = self._residual_command
        self._k = self._pack_constants()
        self._observation = ObservationBuilder(params)
        self._hooks: list[CommandHook] = []
        self._rate_rule: Any = None
        self._compensation: Any = None  # ThrustCompensation (N = 1), or None

        self._a = np.zeros(ACTION_SIZE)
        self._a_prev = np.zeros(ACTION_SIZE)
        self._eval_out = np.zeros(N_OUT)
        self._steps = 0
        self.state: SystemState | None = None
        self.measured: SystemState | None = None
        self.domain: dict[str, Any] = {}
        #: Episode-constant info entries (``domain_*``; tasks add theirs at reset), copied
        #: into every step's info.
        self.episode_info: dict[str, Any] = {}
        #: The last step's MuJoCo warning message (None if it raised none).
        self.simulator_warning: str | None = None
        #: The residual base controller's last message ("" when it succeeded).
        self.base_message = ""

    # ------------------------------------------------------------------ construction
    def _make_base(self, base: str | Controller | None,
                   config: Mapping[str, Any] | None) -> Controller:
        if base is None:
            base = default_base_controller()
        if isinstance(base, str):
            return make_controller(base, self.params, config)
        check(callable(getattr(base, "compute", None)) and callable(getattr(base, "reset",
                                                                             None)),
               "base_controller", "a controller name or an object with reset() and compute()",
               base)
        return base

    def base_twin(self) -> Controller:
        """A new controller built like the residual base (same name and config): fed the same
        measured states, it computes the base command of the next step without touching the
        base's own state (adaptation, extension, filters).

        Raises:
            ValueError: not residual mode, or the base was given as an object (no recipe).
        """
        spec = self._base_spec
        if spec is None:
            raise ValueError("base_twin needs action_mode 'residual'")
        base, config = spec
        if base is not None and not isinstance(base, str):
            raise ValueError("base_twin needs base_controller given by name (an object "
                             f"cannot be rebuilt); got {type(base).__name__}")
        return self._make_base(base, config)

    @property
    def hover_thrust_w(self) -> np.ndarray:
        """(2, 3) hover thrust vectors (N): the thrust-mode action origin (copy)."""
        return self._u_hover.copy()

    def observe(self, measured: SystemState, derivs: np.ndarray, last_thrust_w: np.ndarray,
                action: np.ndarray, prev_action: np.ndarray) -> np.ndarray:
        """The (47,) float32 observation the env would emit for ``measured``.

        The observation depends only on ``measured``, ``derivs`` (5, 3) and this step's
        ``action`` (6,); ``last_thrust_w`` and ``prev_action`` are accepted for the callers
        of the earlier signature. ``ObservationBuilder`` does the same without a core.
        """
        return self._observation(measured, derivs, action)

    def _pack_constants(self) -> np.ndarray:
        return pack_task_constants(self.params, self.reward_weights, self.cost_weights,
                                   self.termination)

    # ------------------------------------------------------------------ task hooks
    def set_episode(self, reference: PayloadReference | None = None,
                    true_params: SystemParams | None = None,
                    disturbances: Any = None) -> None:
        """Replace, for the episodes from the next ``reset`` on, the reference, the simulator's
        true parameters (payload mass, cable lengths) and its disturbances; None keeps one.

        Used by per-episode tasks (``slung_env.envs.tracking``); call it before ``reset``.
        """
        if reference is not None:
            self.reference = reference
        if true_params is not None:
            self._randomizer.apply(true_params)
        if disturbances is not None:
            self.sim.disturbances = disturbances

    def set_base_command(self, command: Any) -> None:
        """Replace the action origin: ``command()`` -> (u_base (2, 3) N, thrust rate or None,
        info entries or None), called once per step at the current time and state."""
        check(callable(command), "command", "a callable", command)
        self._base_command = command
        self._thrust_gain = None

    def set_command_rate(self, rule: Any) -> None:
        """Replace the thrust-rate feed-forward sent with the command:
        ``rule(u_nominal (2, 3) N, base_rate or None) -> rate (2, 3) N/s or None``, called once
        per step after the action mapping (before the command hooks); None: the base
        command's rate (the default)."""
        check(rule is None or callable(rule), "rule", "None or a callable", rule)
        self._rate_rule = rule

    def set_thrust_compensation(self, compensation: Any) -> None:
        """Divide every command (and its rate) by the UAVs' thrust-gain estimates after the
        action mapping and the rate rule, before the command hooks: ``compensation`` is a
        ``slung_env.envs.thrust_compensation.ThrustCompensation`` with one row, reset at
        every ``reset`` and updated with the measured state after every step; None: off."""
        self._compensation = compensation

    # ------------------------------------------------------------------ hooks
    def add_command_hook(self, hook: CommandHook) -> None:
        """Install ``hook`` after the action mapping (hooks run in installation order)."""
        if not callable(hook):
            raise TypeError(f"hook must be callable; got {type(hook).__name__}")
        self._hooks.append(hook)

    def remove_command_hook(self, hook: CommandHook) -> None:
        """Remove a hook installed with ``add_command_hook`` (no error if absent)."""
        if hook in self._hooks:
            self._hooks.remove(hook)

    @property
    def command_hooks(self) -> tuple[CommandHook, ...]:
        return tuple(self._hooks)

    # ------------------------------------------------------------------ properties
    @property
    def time_s(self) -> float:
        """Episode time of the current state (s)."""
        return self._steps * self.dt

    @property
    def steps(self) -> int:
        return self._steps

    @property
    def sim_params(self) -> SystemParams:
        """The simulator's (true) parameters of the current episode."""
        return self.sim.params

    # ------------------------------------------------------------------ reset
    def reset(self, rng: np.random.Generator, initial_offset_m: Any = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode: draw the randomisation, reset simulator and base controller.

        Args:
            rng: the env's ``np_random`` (all randomness of the episode comes from it).
            initial_offset_m: optional (3,) payload offset from the reference start (m),
                replacing the scenario's offset and its randomisation.

        Returns:
            (observation (OBS_SIZE,) float32, info).
        """
        draw = draw_episode(self.randomization, self._sim_params, self._base_disturbances,
                            self.scenario.initial_offset_m, rng, initial_offset_m)
        if draw.params is not None:
            self._randomizer.apply(draw.params)
        if draw.disturbances is not None:
            self.sim.disturbances = draw.disturbances
        offset = draw.initial_offset_m
        start = self.reference.sample(0.0)[0] + offset
        self._steps = 0
        self._noise = self.sim.disturbances.noise.active  # set_episode may change the noise
        self.state = self.sim.reset(rng=rng, payload_pos_w=start)
        self.measured = self.sim.measured_state(self.state) if self._noise else self.state
        if self._compensation is not None:
            self._compensation.reset()
        if self.controller is not None:
            self.controller.reset(self.measured)
        self._a[:] = 0.0
        self._a_prev[:] = 0.0
        obs = np.empty(OBS_SIZE, dtype=np.float32)
        s, ms = self.state, self.measured
        _evaluate(ms.payload_pos_w, ms.payload_vel_w, ms.cable_dir, ms.cable_omega_w,
                  ms.uav_rot_w, ms.uav_omega_b, ms.tension_n,
                  s.payload_pos_w, s.payload_vel_w, s.cable_dir, s.uav_pos_w, s.uav_rot_w,
                  s.tension_n, self.reference.sample(0.0), self._u_hover, self._a,
                  self._a_prev, self._k, obs, self._eval_out)
        self.domain = {
            "payload_mass_kg": float(self.sim.params.payload.mass_kg),
            "cable_length_m": tuple(float(x) for x in self.sim.params.cable_length_m),
            "wind_mean_m_s": tuple(self.sim.disturbances.wind.mean_m_s),
            "gust_std_m_s": float(self.sim.disturbances.wind.gust_std_m_s),
            "initial_offset_m": tuple(float(x) for x in offset),
        }
        self.episode_info = {key: as_entry(self.domain[key[len("domain_"):]])
                             for key in DOMAIN_INFO_KEYS}
        self.simulator_warning = None
        self.base_message = ""
        return obs, self.reset_info()

    def reset_info(self) -> dict[str, Any]:
        """The info of the episode's start (the keys of every step's info, the step entries
        0, see ``slung_env.envs.info``); the installed hooks add their ``reset_info()``."""
        zero = np.float64(0.0)
        info: dict[str, Any] = {}
        for hook in self._hooks:
            entries = getattr(hook, "reset_info", None)
            if entries is not None:
                info.update(entries())
        info.update(dict.fromkeys(REWARD_INFO_KEYS, zero))
        for hook in self._hooks:
            for name in getattr(hook, "reward_term_names", ()):
                info[reward_key(name)] = zero
        info["cost"] = zero
        info.update(dict.fromkeys(VIOLATION_INFO_KEYS, zero))
        info["tension_n"] = self.state.tension_n.copy()
        info["uav_tilt_deg"] = body_tilt_deg(self.state.uav_rot_w)
        info["termination_code"] = _CODES[_T_NONE]
        info["action_clipped"] = flag(False)
        info["action_clip_amount"] = zero
        info["thrust_w"] = np.zeros((2, 3))
        info["time_s"] = np.float64(self.time_s)
        info["position_error_m"] = self._eval_out[O_POS_ERR]
        info["simulator_warning"] = flag(False)
        if self.controller is not None:
            info["base_thrust_w"] = np.zeros((2, 3))
            info["base_ok"] = flag(True)
        info.update(fresh(self.episode_info))
        return info

    def add_episode_info(self, entries: Mapping[str, Any]) -> None:
        """Add episode-constant entries (numbers or arrays) to the info of this episode's
        steps; call after ``reset``, which clears them."""
        self.episode_info.update({k: v if isinstance(v, np.integer) else as_entry(v)
                                  for k, v in entries.items()})

    # ------------------------------------------------------------------ step
    def _hover_command(self) -> tuple[np.ndarray, np.ndarray | None, dict[str, Any] | None]:
        return self._u_hover, None, None

    def _residual_command(self) -> tuple[np.ndarray, np.ndarray | None, dict[str, Any] | None]:
        out = self.controller.compute(self.time_s, self.measured, self.reference)
        self._thrust_gain = getattr(out, "thrust_gain", None)  # at-dea-robust's, as the runner
        extra = {"base_thrust_w": np.array(out.thrust_w, dtype=float), "base_ok": flag(out.ok)}
        self.base_message = "" if out.ok else str(out.message)
        return out.thrust_w, out.thrust_rate_w, extra

    def step(self, action: Any) -> StepResult:
        """Advance one control period.

        Args:
            action: (6,) world-frame action in [-1, 1] (values outside are clipped and
                reported in ``info["action_clipped"]`` / ``info["action_clip_amount"]``).

        Raises:
            ValueError: wrong shape, or a non-finite element (the message names it).
            RuntimeError: ``step`` before ``reset``.
        """
        if self.state is None:
            raise RuntimeError("call reset() before step()")
        a_in = np.asarray(action, dtype=np.float64)
        if a_in.shape != (ACTION_SIZE,):
            raise ValueError(f"action must have shape ({ACTION_SIZE},); got {a_in.shape}")
        self._a_prev[:] = self._a
        bad, clip = _clip_action(a_in, self._a)
        if bad >= 0:
            raise ValueError(f"action[{bad}] must be finite; got {a_in[bad]}")
        u_base, rate, extra = self._base_command()
        u = np.empty((2, 3))
        _map_thrust(np.asarray(u_base, dtype=np.float64), self._scale, self._a, u)
        if self._rate_rule is not None:
            rate = self._rate_rule(u, rate)
        if self._compensation is not None:
            rate = self._compensation.apply_one(u, rate)

        info: dict[str, Any] = {}
        hook_terms: dict[str, float] = {}
        for hook in self._hooks:
            res = hook(self.measured, u)
            u_new = np.asarray(res.thrust_w, dtype=np.float64).reshape(2, 3)
            rate = corrected_thrust_rate(rate, u, u_new)
            u = u_new
            if res.info:
                info.update(res.info)
            if res.reward_terms:
                hook_terms.update(res.reward_terms)

        gain = self._thrust_gain
        state = self.sim.step(u, rate) if gain is None else self.sim.step(u, rate, gain)
        self._steps += 1
        self.state = state
        self.measured = measured = self.sim.measured_state(state) if self._noise else state
        if self._compensation is not None:
            self._compensation.update_state(measured)
        t = self._steps * self.dt
        obs = np.empty(OBS_SIZE, dtype=np.float32)
        out = self._eval_out
        code = _evaluate(measured.payload_pos_w, measured.payload_vel_w, measured.cable_dir,
                         measured.cable_omega_w, measured.uav_rot_w, measured.uav_omega_b,
                         measured.tension_n, state.payload_pos_w, state.payload_vel_w,
                         state.cable_dir, state.uav_pos_w, state.uav_rot_w, state.tension_n,
                         self.reference.sample(t), u, self._a, self._a_prev, self._k, obs, out)
        warning = self.sim.warning
        if code == _T_NONE:
            if warning is not None:
                code = _T_WARNING
            elif self.termination.on_contact and self.sim.data.ncon > 0:
                code = _T_COLLISION
        terminated = code != _T_NONE
        if terminated:  # the alive bonus is for surviving steps only
            out[O_ALIVE] = 0.0
        vals = out.copy()  # its elements are the info's np.float64 entries
        terms = vals[O_TERMS:O_TERMS + len(REWARD_TERMS)].tolist()
        terms.extend(float(v) for v in hook_terms.values())
        reward = sum(terms)  # the order of the reward_* keys
        truncated = (not terminated) and self._steps >= self.max_steps

        info.update(zip(REWARD_INFO_KEYS, vals[O_TERMS:O_TERMS + len(REWARD_TERMS)],
                        strict=True))
        for name, value in hook_terms.items():
            info[reward_key(name)] = np.float64(value)
        info["cost"] = vals[O_COST]
        info.update(zip(VIOLATION_INFO_KEYS, vals[O_VIOL:O_VIOL + len(VIOLATION_NAMES)],
                        strict=True))
        info["tension_n"] = state.tension_n.copy()
        info["uav_tilt_deg"] = body_tilt_deg(state.uav_rot_w)
        info["termination_code"] = _CODES[code]
        info["action_clipped"] = flag(clip > 0.0)
        info["action_clip_amount"] = np.float64(clip)
        info["thrust_w"] = u.copy()
        info["time_s"] = np.float64(t)
        info["position_error_m"] = vals[O_POS_ERR]
        info["simulator_warning"] = flag(warning is not None)
        self.simulator_warning = warning
        if extra is not None:
            info.update(extra)
        info.update(fresh(self.episode_info))
        return StepResult(obs, float(reward), terminated, truncated, info)
