"""Saved SB3 policies as ``Controller``s for ``run_closed_loop`` (and scripts/evaluate.py).

``make_policy_controller("ppo:PATH")`` loads ``PATH`` (an SB3 PPO ``.zip``) with the training
config saved beside it (``PATH`` minus ``.zip`` plus ``.yaml``; a shipped policy's is its
recipe ``configs/training/NAME.yaml``, ``agents.common.config_path``) and its observation
normalisation (``*_obs_norm.npz``), and returns a controller that, every cycle, builds the
env's observation from the measured state (the env's own kernel, so the numbers are the
env's), normalises it, takes the deterministic action and maps it to thrust exactly as the
env does (``u_hover + scale a`` or, in residual mode, ``u_base + scale a``). Specs:

| spec | policy |
|---|---|
| ``ppo:PATH`` | single-agent PPO; shielded if it was trained shielded |
| ``ppo+shield:PATH`` | the same policy with the safety projection forced on |
| ``ppo-shield:PATH`` | ... forced off |
| ``marl:PATH`` | one shared per-vehicle policy (PettingZoo env, mirrored observations) |
| ``marl+shield:PATH``, ``marl-shield:PATH`` | shield forced on / off |
| ``rllib:DIR`` | an exported RLlib policy (``agents.rllib.export``; numpy only) |

A ``PATH`` without a directory and without ``.zip`` that is not a file here names a policy
shipped with the package (``agents/pretrained``, ``slung_env.resources.pretrained_dir``):
``ppo:ppo_shielded_hover``, ``ppo:residual_gust``, ``marl:marl_hover`` work from any directory.

The model's observation and action spaces are checked against the env's; a mismatch
(e.g. a MARL model passed as ``ppo:``) raises ``ValueError`` saying which.
With the shield, ``ControlOutput.diagnostics`` is the ``ProjectionInfo``, so the runner
logs QP time, iterations and activations as for the fusion controllers.
"""

from __future__ import annotations

import dataclasses
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from agents.common import artefact_paths, config_path
from agents.config import TrainingConfig, load_config
from agents.numpy_actor import NumpyActor
from agents.rllib.export import ExportedPolicy, load_exported
from agents.spaces import POLICY_KINDS, check_spaces
from slung_env.control.base import ControlOutput
from slung_env.control.registry import make_controller
from slung_env.envs.actions import map_thrust
from slung_env.envs.core import (
    ACTION_SIZE,
    SlungLoadCore,
    mirror_permutation,
)
from slung_env.envs.external_force import tracking_layout
from slung_env.envs.multi_agent import MIRROR_ACTION
from slung_env.envs.observation import OBS, ObservationBuilder
from slung_env.envs.policy_interface import CommandInterface, TrackingObserver
from slung_env.envs.thrust_compensation import ThrustCompensation
from slung_env.envs.tracking_env import SlungLoadTrackingEnv
from slung_env.evaluation import evaluate
from slung_env.model.params import SystemParams
from slung_env.resources import pretrained_dir, pretrained_file
from slung_env.safety.feedforward import corrected_thrust_rate
from slung_env.safety.projection import SafetyProjector
from slung_env.sim.state import SystemState

__all__ = ["PolicyController", "ObsNormalizer", "agent_views", "joint_action", "load_policy",
           "make_policy_controller", "make_controller_from_spec", "evaluate_any", "POLICY_KINDS",
           "is_policy_spec", "resolve_policy_path", "shipped_policies", "mirror_of",
           "numpy_actor"]

#: Accepted spec prefixes: a kind, optionally forcing the shield on (+) or off (-).
POLICY_HEADS = tuple(k + s for k in POLICY_KINDS for s in ("", "+shield", "-shield"))
#: Exported RLlib policies (``agents.rllib.export``): ``rllib:DIR`` (+shield / -shield too).
RLLIB_HEADS = tuple("rllib" + s for s in ("", "+shield", "-shield"))


@dataclasses.dataclass(frozen=True)
class ObsNormalizer:
    """VecNormalize's observation transform: clip((obs - mean) / sqrt(var + eps), +-clip)."""

    mean: np.ndarray
    var: np.ndarray
    clip_obs: float = 10.0
    epsilon: float = 1e-8

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return np.clip((obs - self.mean) / np.sqrt(self.var + self.epsilon),
                       -self.clip_obs, self.clip_obs).astype(np.float32)

    @classmethod
    def from_vecnormalize(cls, vn: Any) -> ObsNormalizer | None:
        """The observation part of a ``VecNormalize`` (None if it does not normalise obs)."""
        if not vn.norm_obs:
            return None
        return cls(np.array(vn.obs_rms.mean), np.array(vn.obs_rms.var), float(vn.clip_obs),
                   float(vn.epsilon))

    def save(self, path: str | Path) -> None:
        np.savez(path, mean=self.mean, var=self.var, clip_obs=self.clip_obs,
                 epsilon=self.epsilon)

    @classmethod
    def load(cls, path: str | Path) -> ObsNormalizer:
        with np.load(path) as d:
            return cls(d["mean"], d["var"], float(d["clip_obs"]), float(d["epsilon"]))


#: Each layout's mirror (``uav_1``'s view of a state is ``obs[perm] * sign``), by size.
_MIRRORS = {layout.size: mirror_permutation(layout)
            for layout in (OBS, *(tracking_layout(i, f) for i in (False, True)
                                  for f in (False, True)))}


def mirror_of(size: int) -> tuple[np.ndarray, np.ndarray]:
    """(perm, sign) of the observation layout with ``size`` entries (47: SlungLoad-v0,
    62: v1, 65: v1 with ``error_integral``, 71 with ``external_force``, 74 with both):
    ``uav_1``'s view of ``obs`` is ``obs[..., perm] * sign``."""
    if size not in _MIRRORS:
        raise ValueError(f"no observation layout has {size} entries (known: "
                         f"{sorted(_MIRRORS)})")
    return _MIRRORS[size]


def agent_views(obs: np.ndarray, labels: np.ndarray | None = None
                ) -> tuple[np.ndarray, np.ndarray | None]:
    """Both agents' views of single-env states, for the shared per-vehicle policy.

    Args:
        obs: (N, n) world-frame observations (n = 47 for SlungLoad-v0, 62 for v1).
        labels: (N, 6) joint actions (world frame, UAV 0 then UAV 1) or None.

    Returns:
        ((2N, n) observations: ``uav_0``'s N, then ``uav_1``'s mirrored N, as the PettingZoo
        env gives them; (2N, 3) actions: UAV 0's half, then UAV 1's half in its mirrored
        frame, or None).
    """
    perm, sign = mirror_of(obs.shape[-1])
    views = np.concatenate([obs, obs[:, perm] * sign])
    if labels is None:
        return views, None
    return views, np.concatenate([labels[:, :3], labels[:, 3:] * MIRROR_ACTION])


def joint_action(model: Any, normalizer: ObsNormalizer | None, obs: np.ndarray,
                 kind: str = "ppo") -> np.ndarray:
    """Deterministic world-frame actions in [-1, 1] of ``model`` for (N, n) states: the
    single-agent policy's own (N, 6) (or (N, 12) with the rate in the action), or
    (``kind="marl"``) the (N, 6) of the shared policy acting for both agents,
    ``[pi(o), M pi(mirror(o))]``."""
    x = agent_views(obs)[0] if kind == "marl" else obs
    a, _ = model.predict(x if normalizer is None else normalizer(x), deterministic=True)
    a = np.clip(np.asarray(a, dtype=np.float64), -1.0, 1.0)
    if kind == "marl":
        n = obs.shape[0]
        a = np.concatenate([a[:n], a[n:] * MIRROR_ACTION], axis=1)
    return a


class PolicyController:
    """A trained SB3 policy acting as a payload-layer ``Controller``.

    Args:
        model: an SB3 model with ``predict(obs, deterministic=True)`` (or an exported
            RLlib policy, ``agents.rllib.export.ExportedPolicy``).
        config: the training config (action mode and scales, scenario-independent).
        kind: ``"ppo"`` (6 actions, world frame) or ``"marl"`` (3 per vehicle, shared policy,
            agent-relative mirrored observations).
        normalizer: observation normalisation used in training, or None.
        params: the controller's nominal model parameters.
        shield: project the command with ``SafetyProjector`` (None: as in training).
        name: name recorded in the run log.

    Every cycle it builds the env's observation with the env's own pieces (the v0 kernel
    ``ObservationBuilder``, and on the tracking task the env's ``TrackingObserver``: the
    formation-relative transform, the lookahead and ``HistoryInputs``, read from the rows
    of reference tables sampled a window at a time, as ``TrackingAdapter`` does), acts, and
    maps the action to the command with the env's action interface (``CommandInterface``:
    the command filter or the rate entries, the thrust-rate rule; ``map_thrust``: ``u =
    u_base + scale a``). The feed-forward thrusts and their rate come from the same rows, so
    the observation and the command share them, as the env's step does. With
    ``thrust_gain_compensation`` the command and its rate are divided by the UAVs'
    thrust-gain estimates (``ThrustCompensation``, updated from each cycle's state). On the tracking
    task ``t`` must be a step ``k * dt`` of the control period (the runner's times).

    The actor runs in numpy (``agents.numpy_actor.NumpyActor``, weights copied here: a model
    trained further needs a new controller) when the policy is one it computes, else
    through ``model.predict``. Building one also sets torch, if loaded, to one thread in
    this process (``set_num_threads(1)``): the policy acts on one observation per cycle,
    and with torch's default of one thread per core a [256, 256] network took 15 ms per
    forward pass instead of ~0.1 ms whenever other processes kept the cores busy (measured
    on this 2-core machine; the comparison's workers are such processes).
    """

    def __init__(self, model: Any, config: TrainingConfig, kind: str = "ppo",
                 normalizer: ObsNormalizer | None = None, params: SystemParams | None = None,
                 shield: bool | None = None, name: str = "") -> None:
        env = config.env
        self._tracking = env.env_id == "SlungLoad-v1"
        task = env.task_config()
        rate_action = self._tracking and task.action.command_rate == "action"
        check_spaces(model, kind, env_id=env.env_id, rate_action=rate_action,
                     error_integral=env.error_integral, external_force=env.external_force)
        torch = sys.modules.get("torch")  # an SB3 model has loaded it; a numpy export has not
        if torch is not None:
            torch.set_num_threads(1)
        self.model = model
        self.kind = kind
        self.config = config
        self.normalizer = normalizer
        self.params = params or SystemParams()
        # The core gives the observation constants, u_hover and (residual mode) the base
        # controller exactly as the training env had them; its simulator is not stepped.
        kw = env.env_kwargs()
        kw.pop("randomization", None)
        kw.pop("episode_length_s", None)
        self._feedforward = self._tracking and task.action.action_mode == "feedforward"
        self._observer: TrackingObserver | None = None
        self._interface: CommandInterface | None = None
        if self._tracking:
            for key in ("tracking", "domain_randomization", "expert"):
                kw.pop(key, None)
            self._core = SlungLoadTrackingEnv(params=self.params, tracking=False,
                                              domain_randomization=False, **kw).core
            self._interface = CommandInterface(self._core.dt, task.action,
                                               self._core.thrust_scale_n)
            self._observer = TrackingObserver(
                self._core, task.observation, self._feedforward,
                self._feedforward and self._interface.needs_origin_rate)
        else:
            self._core = SlungLoadCore(params=self.params, **kw)
        if self._core.controller is not None:
            self._scale = self._core.residual_scale_n
        else:
            self._scale = self._core.thrust_scale_n
        #: each UAV's thrust-gain estimate and the command correction (the env's
        #: ``action.thrust_gain_compensation``), or None
        self._compensation = (ThrustCompensation(self.params, self._core.dt)
                              if self._tracking and task.action.thrust_gain_compensation
                              else None)
        self.shield = env.shield if shield is None else bool(shield)
        self._projector = None
        if self.shield:
            self._projector = SafetyProjector(self.params, env.projection_config())
        self._observe = ObservationBuilder(self.params)
        #: the numpy actor (``agents.numpy_actor``), or None: ``model.predict`` acts
        self.actor = numpy_actor(model, normalizer, kind)
        self._a = np.zeros(ACTION_SIZE)
        self._a_prev = np.zeros(ACTION_SIZE)
        self._u_prev = self.params.hover_thrusts_w()
        self._zero_rate = np.zeros((2, 3))
        map_thrust(self._zero_rate, 1.0, self._a, np.empty((2, 3)))  # load the kernel now
        self._episode_start = True
        self.name = name or f"{kind}{'+shield' if self.shield else ''}"
        self._load_kernels()

    def _load_kernels(self) -> None:
        """Build one observation of a hover state, so that the env's compiled kernels are
        loaded here and not in the first control cycle (~40 ms on the tracking task). The
        history entries restart at the first cycle of every episode, so nothing carries
        over."""
        state = self._core.sim.reset(rng=np.random.default_rng(0), payload_pos_w=np.zeros(3))
        self.observation(0.0, state, self._core.reference)
        self._episode_start = True

    def reset(self, state: SystemState | None = None) -> None:
        self._a[:] = 0.0
        self._a_prev[:] = 0.0
        self._u_prev = self.params.hover_thrusts_w()
        if self._interface is not None:
            self._interface.reset()
        self._episode_start = True
        if self._core.controller is not None:
            self._core.controller.reset(state)

    def _step_of(self, t: float) -> int:
        """The control step k of time ``t`` (``t == k * dt``, as the closed-loop runner and
        the env form it: the observer's tables are sampled at those times).

        Raises:
            ValueError: ``t`` is not a step of the control period.
        """
        dt = self._core.dt
        k = round(t / dt)
        if k * dt != t:
            raise ValueError(f"t must be a step k * dt of the control period dt = {dt} s "
                             f"(k = 0, 1, ...), as the runner forms it; got {t!r}")
        return k

    def _observation(self, t: float, state: SystemState, reference: Any) -> np.ndarray:
        if self._observer is None:
            obs = self._observe(state, reference.sample(t), self._a)
        else:
            step = self._step_of(t)
            observer = self._observer
            derivs = observer.derivatives(reference, step)
            obs = observer.observe(self._observe(state, derivs, self._a), reference, step,
                                   state, self._episode_start)
        self._episode_start = False
        return obs

    def observation(self, t: float, state: SystemState, reference: Any) -> np.ndarray:
        """The env's world-frame observation of ``state`` at time ``t`` (float32; 47 entries
        for SlungLoad-v0, 62 for v1, 65 with ``error_integral``, 71 with ``external_force``,
        74 with both: then it advances the error integral and the force estimate, so call it
        once per control cycle, as ``compute`` does). On the tracking task ``t`` is a step
        ``k * dt`` of the control period.

        Raises:
            ValueError: on the tracking task, a ``t`` off the control period's steps.
        """
        return self._observation(t, state, reference)

    def _act(self, obs: np.ndarray) -> np.ndarray:
        """World-frame action in [-1, 1] (``action_size``,) for the world-frame observation."""
        if self.actor is not None:
            return self.actor(obs)
        return joint_action(self.model, self.normalizer, obs[None], self.kind)[0]

    def compute(self, t: float, state: SystemState, reference: Any) -> ControlOutput:
        first = self._episode_start
        obs = self._observation(t, state, reference)
        a = self._act(obs)
        cmd = self._interface
        if cmd is not None:  # the filtered action, or the rate entries split off
            a = cmd.core_action(a)
        rate = None
        if self._core.controller is not None:
            base = self._core.controller.compute(t, state, reference)
            u_base, rate = np.asarray(base.thrust_w, dtype=float), base.thrust_rate_w
        elif self._feedforward:
            u_base = self._observer.feedforward_w(reference, self._step_of(t))
        else:
            u_base = self._core.hover_thrust_w
        u_nom = np.empty((2, 3))
        map_thrust(u_base, self._scale, a, u_nom)
        if cmd is not None and cmd.sets_rate:
            origin = None
            if cmd.needs_origin_rate:
                origin = (self._observer.feedforward_rate_w(reference, self._step_of(t)).copy()
                          if self._feedforward else self._zero_rate.copy())
            rate = cmd.command_rate_w(u_nom, rate, origin)
        comp = self._compensation
        if comp is not None:  # the env's rule: the prior at reset, then each step's state
            if first:
                comp.reset()
            else:
                comp.update_state(state)
            rate = comp.apply_one(u_nom, rate)
        diagnostics = None
        u = u_nom
        if self._projector is not None:
            u, diagnostics = self._projector.project(state, u_nom)
            rate = corrected_thrust_rate(rate, u_nom, u)
        self._a_prev[:] = self._a
        self._a[:] = a
        self._u_prev = u
        return ControlOutput(thrust_w=u, nominal_thrust_w=u_nom, ok=True,
                             diagnostics=diagnostics, thrust_rate_w=rate)


def numpy_actor(model: Any, normalizer: ObsNormalizer | None, kind: str) -> NumpyActor | None:
    """The numpy actor of ``model`` (an SB3 model or an exported RLlib policy) with its
    normalisation, or None if it is not one ``NumpyActor`` computes (``model.predict``
    then acts)."""
    agents = kind == "marl"
    mirror = mirror_of(model.observation_space.shape[0]) if agents else None
    if isinstance(model, ExportedPolicy):
        return NumpyActor.from_exported(model, agents, mirror)
    if not hasattr(model, "policy"):
        return None
    return NumpyActor.from_sb3(model, normalizer, agents, mirror)


def shipped_policies() -> tuple[str, ...]:
    """Names of the policies shipped with the package (``ppo:NAME`` / ``marl:NAME``)."""
    return tuple(sorted(p.stem for p in pretrained_dir().glob("*.zip")))


def resolve_policy_path(path: str | Path) -> Path:
    """``path`` itself, or the shipped policy it names (a bare name that is not a file here)."""
    p = Path(path)
    local = artefact_paths(p)["model"]
    if local.is_file() or len(p.parts) != 1 or p.suffix == ".zip":
        return p
    if p.name in shipped_policies():
        return pretrained_file(f"{p.name}.zip")
    return p


def load_policy(path: str | Path, kind: str | None = None) -> tuple[Any, TrainingConfig,
                                                                      ObsNormalizer | None]:
    """(SB3 model, training config, observation normaliser) saved at ``path``.

    ``path`` may name a shipped policy (``resolve_policy_path``).

    Raises:
        FileNotFoundError: the model or its config is missing (the message names the file).
        ValueError: the config's algo differs from ``kind`` or the spaces do not match.
        ImportError: stable-baselines3 is not installed (the ``train`` extra).
    """
    files = artefact_paths(resolve_policy_path(path))
    files["config"] = config_path(files["model"])
    if not files["model"].is_file():
        raise FileNotFoundError(f"no saved policy at {files['model']} (train one with "
                                "scripts/train_ppo.py or scripts/train_marl.py; shipped "
                                f"policies, by name: {', '.join(shipped_policies())})")
    if not files["config"].is_file():
        raise FileNotFoundError(f"the policy {files['model']} has no training config beside it "
                                f"({files['config']}); it is needed to map actions to thrust")
    cfg = load_config(files["config"])
    kind = kind or cfg.algo
    if cfg.algo != kind:
        raise ValueError(f"{files['model']} was trained with algo {cfg.algo!r}; use the "
                         f"'{cfg.algo}:' prefix, not '{kind}:'")
    try:
        from stable_baselines3 import PPO
    except ImportError as e:
        raise ImportError(f"loading the saved policy {files['model']} needs stable-baselines3 "
                          "and torch: pip install 'slung-env[train]'") from e
    model = PPO.load(files["model"], device="cpu")
    check_spaces(model, kind, str(files["model"]), cfg.env.env_id,
                 cfg.env.env_id == "SlungLoad-v1" and cfg.env.command_rate == "action",
                 cfg.env.error_integral, cfg.env.external_force)
    normalizer = ObsNormalizer.load(files["obs_norm"]) if files["obs_norm"].is_file() else None
    if normalizer is None and cfg.train.normalize_obs:
        raise FileNotFoundError(f"{files['model']} was trained with normalize_obs but "
                                f"{files['obs_norm']} is missing")
    return model, cfg, normalizer


def is_policy_spec(spec: str) -> bool:
    """True for ``"ppo:..."``, ``"ppo+shield:..."``, ``"marl:..."`` etc."""
    return ":" in spec and spec.split(":", 1)[0] in POLICY_HEADS + RLLIB_HEADS


def make_policy_controller(spec: str, params: SystemParams | None = None,
                           env_changes: Mapping[str, Any] | None = None) -> PolicyController:
    """A ``Controller`` from ``"ppo:PATH"``, ``"ppo+shield:PATH"``, ``"marl:PATH"``, ...

    ``env_changes``: fields of the policy's ``EnvConfig`` flown differently from its
    training config, e.g. ``{"shield_config": {"cbf": False}}`` or
    ``{"thrust_gain_compensation": False}`` (studies of what an option does at flight).

    Raises:
        ValueError: unknown prefix, model/env space mismatch, or a bad ``env_changes``.
        FileNotFoundError: missing model, config or normalisation file.
    """
    if ":" not in spec:
        raise ValueError(f"policy spec must be KIND:PATH with KIND in {POLICY_KINDS} "
                         f"(optionally +shield / -shield); got {spec!r}")
    head, path = spec.split(":", 1)
    shield: bool | None = None
    kind = head
    for suffix, value in (("+shield", True), ("-shield", False)):
        if head.endswith(suffix):
            kind, shield = head[: -len(suffix)], value
    if kind == "rllib":
        policy, rllib_cfg = load_exported(path)
        return PolicyController(policy, _with_env_changes(rllib_cfg.policy_config(), env_changes),
                                "marl" if rllib_cfg.multi_agent else "ppo", None, params,
                                shield, name=head)
    if kind not in POLICY_KINDS:
        raise ValueError(f"unknown policy kind {kind!r} in {spec!r}; use one of "
                         f"{list(POLICY_HEADS + RLLIB_HEADS)}")
    model, cfg, normalizer = load_policy(path, kind)
    return PolicyController(model, _with_env_changes(cfg, env_changes), kind, normalizer, params,
                            shield, name=head)


def _with_env_changes(cfg: TrainingConfig, env_changes: Mapping[str, Any] | None
                      ) -> TrainingConfig:
    """``cfg`` with ``env_changes`` applied to its ``env`` (validated as a config is)."""
    if not env_changes:
        return cfg
    try:
        env = dataclasses.replace(cfg.env, **env_changes)
    except TypeError as e:  # an unknown field
        raise ValueError(f"env_changes: {e}") from None
    return dataclasses.replace(cfg, env=env)


def make_controller_from_spec(spec: str, params: SystemParams | None = None) -> Any:
    """A fresh ``Controller`` for a registered name (``at-dea``, ...) or a policy spec."""
    params = params or SystemParams()
    if is_policy_spec(spec):
        return make_policy_controller(spec, params)
    return make_controller(spec, params, None)


def evaluate_any(controller: str, scenario: str, seed: int = 0,
                 params: SystemParams | None = None) -> tuple[dict[str, Any], Any]:
    """``slung_env.evaluation.evaluate`` that also takes policy specs (``ppo:PATH``, ...).

    Registered names go to ``evaluate`` unchanged; a policy spec runs the same closed loop
    (same simulator, initial offset, seed and ``summarize``) with ``make_policy_controller``,
    and the summary names the spec.
    """
    if not is_policy_spec(controller):
        return evaluate(controller, scenario, seed=seed, params=params)
    summary, log = evaluate(make_policy_controller(controller, params or SystemParams()),
                            scenario, seed=seed, params=params)
    summary["controller"] = controller
    return summary, log
