"""The tracking task of ``SlungLoad-v1`` (design §13): per-episode references, domain
randomisation, the lookahead observation, the feed-forward action origin and the expert.

Pieces (each used by the single-agent env, the PettingZoo env and the policy adapters):

- ``lookahead_features(reference, t, payload_pos_w)``: the (15,) observation extension,
  reference positions minus the payload position at ``t + LOOKAHEAD_S`` (/ 1 m) and the
  reference velocity at ``t`` (/ 2 m/s); the reference acceleration (/ g) is already in the
  v0 observation (entries 6-8).
- ``feedforward_thrust_w(derivs, params)``: the formation thrusts of the reference,
  ``u_i = m_i (a_ref + L_i ddq_i* + g e3) + T q_i*`` with ``q_i*`` the quasi-static formation
  of design §5.4 and ``T = m_L |a_ref + g e3| / (2 cos alpha)`` (so ``sum_i T q_i* = m_L (a_ref +
  g e3)``): the command whose zero residual carries a point-mass payload along the reference
  with each UAV riding its formation direction (``L_i ddq_i*`` is the UAV's acceleration
  relative to the payload).
- ``TrackingTask``: draws one episode's reference (``TrackingSampler``) and domain
  (``DomainRandomization``) from the env's ``np_random`` (``sample_episode_task``) and hands
  them to the core.
- ``ExpertLabeler``: AT-DEA's command for the current measured state, as an action of the
  env's action mode (for behaviour cloning / DAgger).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from slung_env.control.registry import make_controller
from slung_env.envs.config import COMMAND_FILTER_S, OBSERVATION_SCALES, check, is_num
from slung_env.envs.core import OBS_SIZE, SlungLoadCore
from slung_env.envs.curriculum import check_level, randomization_at_level, tracking_at_level
from slung_env.envs.layout import FlatLayout
from slung_env.envs.observation import OBS
from slung_env.envs.task_config import (
    EXPERT_MODELS,
    RATE_ACTION_SCALE_N_S,
    coerce_domain,
    coerce_reference,
)
from slung_env.model.params import SystemParams
from slung_env.scenarios.formation import formation_reference, formation_tension_n
from slung_env.scenarios.randomization import (
    DomainRandomization,
    DomainSample,
)
from slung_env.scenarios.references import PayloadReference
from slung_env.scenarios.tracking import TrackingDraw, TrackingSampler
from slung_env.scenarios.tracking_config import FAMILIES, TrackingConfig

__all__ = ["LOOKAHEAD_S", "TRACKING_OBS", "TRACKING_OBS_LAYOUT", "TRACKING_OBS_SIZE",
           "LOOKAHEAD_SIZE", "lookahead_features", "feedforward_thrust_w", "TrackingTask",
           "ExpertLabeler", "EXPERT_CONTROLLER", "CommandRate",
           "feedforward_rate_w", "RATE_ACTION_SCALE_N_S", "CommandFilter", "COMMAND_FILTER_S",
           "EXPERT_MODELS", "EpisodeTask", "sample_episode_task", "low_pass_rows",
           "WIND_EXPERT_MODELS", "write_lookahead"]

#: Lookahead horizons (s) of the reference positions in the observation.
LOOKAHEAD_S = (0.1, 0.25, 0.5, 1.0)
LOOKAHEAD_SIZE = 3 * len(LOOKAHEAD_S) + 3
#: v1 layout: the v0 layout ``OBS``, then the lookahead (same ``kind`` convention).
TRACKING_OBS = FlatLayout([
    *((f.name, f.size, f.kind) for f in OBS.fields),
    *((f"lookahead_{h:g}s", 3, "vector") for h in LOOKAHEAD_S),
    ("reference_vel", 3, "vector"),
])
TRACKING_OBS_SIZE = TRACKING_OBS.size
#: (start, stop, name, kind) per entry of ``TRACKING_OBS`` (the form of ``OBS_LAYOUT``).
TRACKING_OBS_LAYOUT: tuple[tuple[int, int, str, str], ...] = tuple(
    (f.start, f.stop, f.name, f.kind) for f in TRACKING_OBS.fields)
#: The expert the env can carry (``expert=True``).
EXPERT_CONTROLLER = "at-dea"
#: The models told the rotor efficiencies / the wind force.
_ROTOR_MODELS = ("true_rotors", "true_rotors_wind")
_WIND_MODELS = WIND_EXPERT_MODELS = ("true_wind", "true_rotors_wind")

_TIMES = np.array((0.0, *LOOKAHEAD_S))
_ROW0 = np.zeros(1, np.int64)
_NO_SKIP = np.zeros(1, dtype=np.bool_)
# lookahead block of the observation: positions (H x 3), then the reference velocity
_O_LOOK = OBS_SIZE
_O_VEL = OBS_SIZE + 3 * len(LOOKAHEAD_S)
_C_POS = float(OBSERVATION_SCALES.position_m)
_C_VEL = float(OBSERVATION_SCALES.velocity_m_s)


def lookahead_features(reference: PayloadReference, t: float, payload_pos_w: np.ndarray,
                       out: np.ndarray | None = None) -> np.ndarray:
    """(LOOKAHEAD_SIZE,) float32: ``(P_ref(t + h) - P_L) / 1 m`` per horizon, ``dP_ref(t) / 2 m/s``
    (``write_lookahead`` with N = 1; a non-finite entry, a terminal state, becomes 0).

    Args:
        reference: the episode's payload reference.
        t: current time (s).
        payload_pos_w: (3,) measured payload position (m).
        out: optional (LOOKAHEAD_SIZE,) float32 array to write into.
    """
    d = reference.sample_many(t + _TIMES)
    obs = np.empty((1, OBS_SIZE + LOOKAHEAD_SIZE), dtype=np.float32)
    write_lookahead(d[None, None, 1:, 0], d[None, :1], _ROW0, np.asarray(
        payload_pos_w, dtype=np.float64).reshape(1, 3), _NO_SKIP, obs)
    if out is None:
        out = np.empty(LOOKAHEAD_SIZE, dtype=np.float32)
    out[:] = obs[0, OBS_SIZE:]
    return out


@njit(cache=True)
def write_lookahead(lookahead, derivs, rows, payload_pos_w, skip, obs):  # pragma: no cover
    """The lookahead block of every env not in ``skip`` into ``obs[:, 47:62]`` (N = 1 for
    ``lookahead_features``; the vector env's N sub-envs).

    Args:
        lookahead: (N, W + 1, H, 3) reference positions at ``t + LOOKAHEAD_S`` (m).
        derivs: (N, W + 1, 5, 3) reference samples at ``t`` (the velocity row is read).
        rows: (N,) window row of each sub-env's current time.
        payload_pos_w: (N, 3) measured payload positions (m).
        obs: (N, TRACKING_OBS_SIZE) float32; non-finite entries of the extension become 0
            (a terminal observation stays inside the space).
    """
    for e in range(obs.shape[0]):
        if skip[e]:
            continue
        r = rows[e]
        for h in range(lookahead.shape[2]):
            for j in range(3):
                obs[e, _O_LOOK + 3 * h + j] = ((lookahead[e, r, h, j] - payload_pos_w[e, j])
                                               / _C_POS)
        for j in range(3):
            obs[e, _O_VEL + j] = derivs[e, r, 1, j] / _C_VEL
        for j in range(_O_LOOK, _O_LOOK + LOOKAHEAD_SIZE):
            if not np.isfinite(obs[e, j]):
                obs[e, j] = 0.0


def feedforward_thrust_w(derivs: np.ndarray, params: SystemParams) -> np.ndarray:
    """(2, 3) formation thrusts (N, world) for the reference sample ``derivs`` (5, 3).

    ``u_i = m_i (f + L_i ddq_i*) + T q_i*``, ``f = a_ref + g e3``, ``T = m_L |f| / (2 cos
    alpha)`` (``formation_tension_n``), ``q_i*`` and ``ddq_i*`` from ``formation_reference``
    (both on the compiled ``slung_env.model.kernels.formation``): equal to
    ``params.hover_thrusts_w()`` at rest (tested). The ``L_i ddq_i*`` term matters: on
    figure8 AT-DEA's command differs from the formula without it by up to 7 N (std 4.8 N
    in y), with it by std <= 0.5 N per axis (measured along AT-DEA's own flight).

    Raises:
        ValueError: from ``formation_reference`` (free fall, F pointing down).
    """
    d = np.asarray(derivs, dtype=np.float64)
    form = formation_reference(d, params)
    f = d[2].copy()
    f[2] += params.gravity_m_s2
    tension = formation_tension_n(d, params)
    m = params.uav_mass_kg[:, None]
    lengths = np.asarray(params.cable_length_m, dtype=float)[:, None]
    return m * (f[None, :] + lengths * form[2]) + tension * form[0]


def feedforward_rate_w(reference: PayloadReference, t: float, params: SystemParams,
                       step_s: float = 1e-4) -> np.ndarray:
    """(2, 3) time derivative of ``feedforward_thrust_w`` along ``reference`` at ``t`` (N/s):
    central difference over +-``step_s`` of the analytic reference (one-sided at t < step_s)."""
    lo = max(t - step_s, 0.0)
    hi = t + step_s
    return (feedforward_thrust_w(reference.sample(hi), params)
            - feedforward_thrust_w(reference.sample(lo), params)) / (hi - lo)


def resolve_tracking_config(tracking: TrackingConfig | Mapping[str, Any] | str | Path | None
                            ) -> TrackingConfig:
    """The task's ``tracking`` argument as a ``TrackingConfig``: None the shipped
    ``configs/tasks/tracking.yaml``, a path another YAML, a mapping overrides of the shipped
    file. The task tree's rule, so an env keyword and a ``TrackingTask`` argument mean the
    same. Raises ``ValueError`` for anything else."""
    return coerce_reference(tracking, None, "tracking")


def resolve_randomization(value: DomainRandomization | Mapping[str, Any] | str | Path | bool
                          | None) -> DomainRandomization | None:
    """The task's ``domain_randomization`` argument: None / True the shipped
    ``configs/tasks/randomization.yaml``, False None (off), a path another YAML, a mapping
    overrides of the shipped file. Raises ``ValueError`` for anything else."""
    return coerce_domain(value, None, "domain_randomization")


class EpisodeTask(NamedTuple):
    """One episode's reference and domain (``sample_episode_task``).

    Attributes:
        draw: the reference draw, or None (the core's scenario reference).
        domain: the domain draw, or None (randomisation off).
        true_params: the simulator's parameters, or None (unchanged).
        initial_offset_m: (3,) payload offset from the reference start (m), or None.
    """

    draw: TrackingDraw | None
    domain: DomainSample | None
    true_params: SystemParams | None
    initial_offset_m: np.ndarray | None


def sample_episode_task(sampler: TrackingSampler | None,
                        randomization: DomainRandomization | None, params: SystemParams,
                        base_sim_params: SystemParams, rng: np.random.Generator
                        ) -> EpisodeTask:
    """One episode's draw from ``rng`` in the env's order: the reference, then the domain.

    Args:
        sampler: the reference distribution (None: no reference draw).
        randomization: the domain ranges (None: no domain draw).
        params: the nominal model (what the domain's mass and lengths scale).
        base_sim_params: the scenario's simulator parameters the domain is applied to.
        rng: the env's ``np_random``.
    """
    offset = None
    draw = None
    if sampler is not None:
        draw = sampler.sample(rng)
        offset = np.asarray(draw.initial_offset_m, dtype=float)
    domain = true_params = None
    if randomization is not None:
        domain = randomization.sample(rng, params)
        true_params = domain.sim_params(base_sim_params)
        extra = np.asarray(domain.initial_offset_m, dtype=float)
        offset = extra if offset is None else offset + extra
    return EpisodeTask(draw, domain, true_params, offset)


class TrackingTask:
    """One episode's reference and domain, drawn from the env's ``np_random``.

    Args:
        core: the env core the draws are handed to (``SlungLoadCore.set_episode``).
        tracking: reference distribution (None: ``configs/tasks/tracking.yaml``); ``False``
            keeps the core's scenario reference (a scripted scenario, e.g. for evaluation).
        domain_randomization: ranges (None / True: ``configs/tasks/randomization.yaml``;
            False: off, the scenario's disturbances and model).
    """

    def __init__(self, core: SlungLoadCore,
                 tracking: TrackingConfig | Mapping[str, Any] | str | Path | bool | None = None,
                 domain_randomization: DomainRandomization | Mapping[str, Any] | str | Path
                 | bool | None = None) -> None:
        self.core = core
        self.sampler = (None if tracking is False
                        else TrackingSampler(resolve_tracking_config(tracking), core.params))
        self.randomization = resolve_randomization(domain_randomization)
        self.draw: TrackingDraw | None = None
        self.domain: DomainSample | None = None
        # the task as configured: ``set_level`` scales from these (level 1 restores them)
        self._full = (None if self.sampler is None else self.sampler.config, self.randomization)
        self.level = 1.0

    def set_level(self, level: float) -> None:
        """Draw the next episodes at curriculum ``level`` in [0, 1] (1: the task as
        configured; ``slung_env.envs.curriculum``). Raises ``ValueError`` outside [0, 1]."""
        self.level = check_level(level)
        tracking, randomization = self._full
        if tracking is not None:
            self.sampler.config = tracking_at_level(tracking, self.level)
        if randomization is not None:
            self.randomization = randomization_at_level(
                randomization, self.level, self.core.params.payload.mass_kg)

    def sample(self, rng: np.random.Generator) -> EpisodeTask:
        """The next episode's draw from ``rng``, without installing it (``reset`` installs
        it; ``slung_env.distribution`` flies it in the closed-loop runner)."""
        return sample_episode_task(self.sampler, self.randomization, self.core.params,
                                   self.core.scenario.sim_params(self.core.params), rng)

    def reset(self, rng: np.random.Generator) -> np.ndarray | None:
        """Draw and install the next episode; returns the initial payload offset (m) or None
        (the core's own offset rule)."""
        task = self.sample(rng)
        self.draw, self.domain = task.draw, task.domain
        self.core.set_episode(
            reference=None if task.draw is None else task.draw.reference,
            true_params=task.true_params,
            disturbances=None if task.domain is None else task.domain.disturbances)
        return task.initial_offset_m

    def info(self) -> dict[str, Any]:
        """Episode-constant info entries: ``reference_family`` (the index of the drawn
        family in ``FAMILIES``, with the reference distribution on), ``domain_rotor_efficiency``
        (per UAV) and ``domain_noise_scale`` (sensor noise / its unit), with the domain
        randomisation on."""
        out: dict[str, Any] = {}
        if self.sampler is not None:
            out["reference_family"] = np.int64(FAMILIES.index(self.draw.family))
        if self.randomization is not None:
            out["domain_rotor_efficiency"] = np.array(
                self.domain.disturbances.rotor_efficiency, dtype=np.float64)
            out["domain_noise_scale"] = np.float64(
                self.domain.disturbances.noise.position_m
                / max(self.randomization.noise_unit.position_m, 1e-12))
        return out


class CommandFilter:
    """First-order low-pass of a policy's action with the rate of its output.

    ``c_k = c_{k-1} + alpha (a_k - c_{k-1})``, ``alpha = 1 - exp(-dt / tau)``; the rate is the
    backward difference ``(c_k - c_{k-1}) / dt`` (1/s), so the command's rate feed-forward is
    that of the command actually sent: the filter makes it smooth, and an exploration step of
    size d sends ``alpha d / dt``, not ``d / dt``. Measured through SlungLoad-v1's interface
    (feed-forward mode, 2 N per unit, shielded; experiments/expert_ceiling): AT-DEA's own
    command flies figure8 at 0.14 / 0.11 / 0.09 m with the reference's rate alone (an
    oscillation grows after 13 s), 0.008 / 0.011 / 0.008 m through this filter at tau 0.06 s.

    Args:
        dt: control period (s); tau_s: the time constant (s), > 0; size: action entries.
        num_envs: None (one action of ``size``, ``__call__``) or N (``advance`` of (N,
            size) actions: the vector env's filters, one row per env).

    Attributes:
        value, rate: the filtered action and its rate, (size,) or (N, size).
    """

    def __init__(self, dt: float, tau_s: float, size: int = 6,
                 num_envs: int | None = None) -> None:
        check(is_num(tau_s) and tau_s > 0, "command_filter_s", "a finite number > 0 (s)",
              tau_s)
        self.dt = float(dt)
        self.tau_s = float(tau_s)
        self.alpha = 1.0 - math.exp(-self.dt / self.tau_s)
        self._value = np.zeros((1 if num_envs is None else num_envs, size))
        self._rate = np.zeros_like(self._value)
        self.value = self._value[0] if num_envs is None else self._value
        self.rate = self._rate[0] if num_envs is None else self._rate

    def reset(self, k: int | None = None) -> None:
        """Zero the filter (``k``: only env k's row)."""
        rows = slice(None) if k is None else k
        self._value[rows] = 0.0
        self._rate[rows] = 0.0

    def __call__(self, action: np.ndarray) -> np.ndarray:
        """Advance by one step towards ``action`` (size,); returns the filtered action."""
        a = np.asarray(action, dtype=np.float64).reshape(1, -1)
        low_pass_rows(a, self._value, self._rate, self.alpha, self.dt)
        return self._value[0].copy()

    def advance(self, actions: np.ndarray) -> np.ndarray:
        """Advance every row by one step towards ``actions`` (N, size) float64; returns the
        (N, size) filtered actions (the filter's own array: copy to keep it)."""
        low_pass_rows(actions, self._value, self._rate, self.alpha, self.dt)
        return self._value


@njit(cache=True)
def low_pass_rows(actions, value, rate, alpha, dt):  # pragma: no cover - numba
    """``CommandFilter``'s step for every row: ``step = alpha (a - c)``, ``c += step``,
    ``rate = step / dt`` (all (N, size) float64; ``value`` and ``rate`` in place)."""
    for e in range(value.shape[0]):
        for j in range(value.shape[1]):
            step = alpha * (actions[e, j] - value[e, j])
            value[e, j] += step
            rate[e, j] = step / dt


class CommandRate:
    """Thrust-rate feed-forward of a policy's command: ``(u_t - u_{t-1}) / dt`` (N/s).

    The inner loop turns du/dt into body-rate feed-forward and interpolates u across the
    physics substeps; without it a 200 Hz command lags (measured on figure8, AT-DEA's
    command: 0.007 / 0.012 / 0.007 m RMSE with its analytic rate, 0.61 / 0.19 / 0.29 m with
    none, 0.019 / 0.018 / 0.021 m with this backward difference). None on the first cycle.
    Callable as a ``SlungLoadCore.set_command_rate`` rule.
    """

    def __init__(self, dt: float) -> None:
        self.dt = float(dt)
        self._prev: np.ndarray | None = None

    def reset(self) -> None:
        self._prev = None

    def __call__(self, u_nominal: np.ndarray, base_rate: np.ndarray | None = None
                 ) -> np.ndarray | None:
        u = np.array(u_nominal, dtype=float)
        rate = None if self._prev is None else (u - self._prev) / self.dt
        self._prev = u
        return rate


class ExpertLabeler:
    """AT-DEA's command at the core's current measured state, as an action of the env.

    ``action(base_w, scale)`` is ``clip((u_expert - base_w) / scale, -1, 1)``: what the
    agent would have to output to send the expert's command, for the base command
    ``base_w`` (2, 3) the env adds the action to. The controller keeps its own state
    (adaptation, filters), so it must see every step: call ``reset`` with the episode and
    ``action`` once per control cycle.

    ``model`` is what the expert knows: ``"nominal"``, the env's nominal model (the paper's
    controller as deployed); ``"true"``, a privileged teacher rebuilt at every ``reset``
    from the episode's true parameters (``core.sim_params``: the drawn payload mass and
    cable lengths; wind and gusts stay unknown to it); ``"true_rotors"``, that teacher
    also told each vehicle's rotor efficiency ``e_i``, its command (and rate) divided by
    ``e_i`` so that the vehicle delivers the thrust the law asks for. Its labels are for
    a student that has to infer from its observation (tensions, the error integral) what
    the teacher is told. ``"true_wind"``: the ``"true"`` teacher also told the wind force
    of the last step (``core.sim.wind_force_n``), which it cancels: each vehicle's command
    minus the force on it and half the force on the payload (the cables carry that half
    at the formation's equal tensions). Rates are left as the law gives them: the gusts
    have no rate the teacher could know. ``"true_rotors_wind"``: both, the wind-cancelling
    command divided by ``e_i``.

    Raises:
        ValueError: ``model`` not one of ``EXPERT_MODELS`` (named).
    """

    def __init__(self, params: SystemParams, name: str = EXPERT_CONTROLLER,
                 model: str = "nominal") -> None:
        check(model in EXPERT_MODELS, "expert_model", f"one of {EXPERT_MODELS}", model)
        self.name = name
        self.model = model
        self.controller = make_controller(name, params, None)
        self.thrust_w = np.zeros((2, 3))
        self.thrust_rate_w = np.zeros((2, 3))
        self._gain: np.ndarray | None = None  # (2, 1) rotor efficiencies ("true_rotors")

    def reset(self, core: SlungLoadCore) -> None:
        if self.model != "nominal":
            self.controller = make_controller(self.name, core.sim_params, None)
        self.controller.reset(core.measured)
        self._gain = (np.asarray(core.sim.rotor_efficiency, dtype=float).reshape(2, 1)
                      if self.model in _ROTOR_MODELS else None)

    def action(self, core: SlungLoadCore, base_w: np.ndarray, scale: float) -> np.ndarray:
        out = self.controller.compute(core.time_s, core.measured, core.reference)
        self.thrust_w = np.asarray(out.thrust_w, dtype=float)
        rate = out.thrust_rate_w
        self.thrust_rate_w = np.zeros((2, 3)) if rate is None else np.asarray(rate, dtype=float)
        if self.model in _WIND_MODELS:
            f = core.sim.wind_force_n
            self.thrust_w = self.thrust_w - f[1:] - 0.5 * f[0]
        if self._gain is not None:
            self.thrust_w = self.thrust_w / self._gain
            self.thrust_rate_w = self.thrust_rate_w / self._gain
        a = (self.thrust_w - base_w).ravel() / scale
        return np.clip(a, -1.0, 1.0).astype(np.float32)

    def rate_action(self, base_rate_w: np.ndarray, scale: float) -> np.ndarray:
        """The expert's thrust rate of the last ``action`` call as the rate half of an action:
        ``clip((du_expert - base_rate_w) / scale, -1, 1)``."""
        a = (self.thrust_rate_w - base_rate_w).ravel() / scale
        return np.clip(a, -1.0, 1.0).astype(np.float32)
