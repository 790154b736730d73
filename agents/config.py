"""Training configuration: typed, validated dataclasses parsed from ``configs/training/*.yaml``.

A training YAML has these sections (all optional except ``algo``)::

    algo: ppo            # "ppo" (single agent, SlungLoad-v0) or "marl" (shared-parameter PPO
                         # on the PettingZoo env)
    env: {...}           # EnvConfig: what the env is built with
    ppo: {...}           # PPOConfig: SB3 PPO hyper-parameters
    train: {...}         # TrainConfig: budget, parallelism, evaluation, checkpoints
    lagrangian: {...}    # LagrangianConfig: PPO with a penalty lambda * info["cost"] (optional)
    bc: {...}            # BCConfig: DAgger of the env's expert (optional)
    curriculum: {...}    # CurriculumConfig: the tracking task's level raised on success (optional)
    notes: "..."         # free text (the learning curve that justifies the defaults)

Unknown keys and ill-typed values raise ``ValueError`` naming the key (``env.thrust_scale_n``);
the env section is checked against the task's config tree when it is parsed.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

import yaml

from slung_env.envs.registry import TASKS
from slung_env.envs.task_config import HoverTaskConfig, TrackingTaskConfig
from slung_env.safety.projection_config import ProjectionConfig

__all__ = ["EnvConfig", "PPOConfig", "TrainConfig", "BCConfig", "LagrangianConfig",
           "TrainingConfig", "load_config",
           "parse_config", "config_to_dict", "save_config", "apply_overrides"]

ALGOS = ("ppo", "marl")
#: The env ids the training stack builds (its modules tell the tasks apart by these ids).
ENV_IDS = ("SlungLoad-v0", "SlungLoad-v1")
#: Training episodes are 5 s unless the YAML says otherwise (the envs' own default is the
#: scenario's duration, or 20 s on the tracking task).
TRAINING_EPISODE_LENGTH_S = 5.0


def _positive(name: str, v: float) -> None:
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"{name} must be a finite number > 0; got {v!r}")


class _Unset:
    """The default of an env option left out of the YAML: the task's own default."""

    def __repr__(self) -> str:
        return "<the task's default>"


_UNSET = _Unset()


def _option_names() -> list[str]:
    """Every env option of the training tasks: the hover task's, then the tracking task's
    others (the leaves of the task config trees, ``slung_env.envs.task_config``)."""
    hover = list(HoverTaskConfig.keywords())
    return hover + [k for k in TrackingTaskConfig.keywords() if k not in hover]


def _option_annotation(name: str) -> Any:
    """The YAML type of option ``name``: the tree leaf's, a mapping for a config branch."""
    owner = TrackingTaskConfig if name in TrackingTaskConfig.keywords() else HoverTaskConfig
    field, annotation = owner.keyword_field(name)
    if "coerce" in field.metadata:  # an optional branch: a mapping, true / null or false
        return bool | dict[str, Any] | None
    if "branch" in field.metadata:
        return dict[str, Any] | None
    return str if annotation is Any else annotation


def _task_default(name: str) -> Any:
    """The default config tree of env id ``name`` (``slung_env.envs.registry``)."""
    return TASKS[name].default_config()


def _leaves_default(cfg: Any, name: str, value: Any) -> bool:
    """True if setting option ``name`` to ``value`` leaves the tree ``cfg`` as it is."""
    return cfg.with_options(**{name: value}) == cfg


def _env_post_init(self: Any) -> None:
    task = _task_default(self.env_id)
    own = type(task).keywords()
    for name in _option_names():
        value = getattr(self, name)
        if name not in own:  # a tracking option on the hover task: only its inert value
            inert = _task_default("SlungLoad-v1")
            if value is _UNSET:
                object.__setattr__(self, name, _yaml_value(inert, name))
            elif not _leaves_default(inert, name, value):
                raise ValueError(f"env.{name} needs env.env_id SlungLoad-v1; got {value!r} "
                                 f"with {self.env_id}")
        elif value is _UNSET:
            default = (TRAINING_EPISODE_LENGTH_S if name == "episode_length_s"
                       else _yaml_value(task, name))
            object.__setattr__(self, name, default)
    if not (math.isfinite(self.shield_penalty_per_n) and self.shield_penalty_per_n >= 0):
        raise ValueError("env.shield_penalty_per_n must be a finite number >= 0; got "
                         f"{self.shield_penalty_per_n!r}")
    _env_projection_config(self)  # validates env.shield_config
    self.task_config()  # validates every option, errors named env.<option>


def _env_projection_config(self: Any) -> ProjectionConfig:
    """The shield's ``ProjectionConfig``: the one safety configuration
    (``configs/controllers/safety.yaml``) with ``env.shield_config``'s fields changed.

    Raises:
        ValueError: ``env.shield_config`` is not a mapping, or has an unknown field or a bad
            value (the message names ``env.shield_config`` and the field).
    """
    overrides = self.shield_config
    if overrides is None:
        return ProjectionConfig()
    if not isinstance(overrides, Mapping):
        raise ValueError("env.shield_config must be a mapping of ProjectionConfig fields "
                         f"(configs/controllers/safety.yaml) or null; got {overrides!r}")
    try:
        return ProjectionConfig.from_dict(overrides)
    except (TypeError, ValueError) as e:
        raise ValueError(f"env.shield_config: {e}") from None


def _yaml_value(cfg: Any, name: str) -> Any:
    """Option ``name``'s value in the YAML form of this config: a branch of the tree is
    ``None`` (the task's default); a leaf is the tree's value."""
    field, _ = type(cfg).keyword_field(name)
    if "branch" in field.metadata or "coerce" in field.metadata:
        return None
    return cfg.option(name)


def _env_options(self: Any) -> dict[str, Any]:
    """The options this config sets for its task (None: the task's default)."""
    keywords = type(_task_default(self.env_id)).keywords()
    return {k: getattr(self, k) for k in keywords if getattr(self, k) is not None}


def _env_task_config(self: Any) -> Any:
    """The env's config tree (``HoverTaskConfig`` / ``TrackingTaskConfig``).

    Raises:
        ValueError: a bad option value, named ``env.<option>``.
    """
    return _task_default(self.env_id).with_options(where="env.", **_env_options(self))


def _env_kwargs(self: Any) -> dict[str, Any]:
    """Keyword arguments for ``gymnasium.make(env_id, ...)`` / the PettingZoo env: the
    options that differ from the task's defaults, and ``base_controller``."""
    task = _task_default(self.env_id)
    kw = {k: v for k, v in _env_options(self).items() if not _leaves_default(task, k, v)}
    if self.base_controller is not None:
        kw["base_controller"] = self.base_controller
    return kw


_ENV_DOC = """How the training env is built: the env id, the task's options (the leaves of its
config tree) and the shield.

Attributes:
    env_id: ``"SlungLoad-v0"`` (the hover task) or ``"SlungLoad-v1"`` (the tracking task,
        ``slung_env.envs.tracking_env``); ``slung_env.envs.registry`` gives each its
        default config tree.
    base_controller: residual base controller name (None: the env's default, AT-DEA).
    shield: wrap the env in ``SafetyProjection``.
    shield_penalty_per_n: the projection reward term's weight (1/N).
    shield_config: fields of the shield's ``ProjectionConfig`` that differ from the one
        safety configuration (``configs/controllers/safety.yaml``), e.g. ``{cbf: false}``
        for a shield without the cable-angle band rows; None: that configuration. Training
        and a saved policy's ``PolicyController`` build the shield from it
        (``projection_config()``).
    <option>: every option of the task's config tree by its env keyword
        (``HoverTaskConfig.keywords()``, ``TrackingTaskConfig.keywords()``; their meaning and
        defaults are documented there). Left out, an option takes the task's default, and
        ``episode_length_s`` 5 s (``TRAINING_EPISODE_LENGTH_S``); a config branch
        (``reward_weights``, ``randomization``, ``tracking``, ``domain_randomization``, ...)
        is a mapping of the fields it changes (None: the task's). A tracking option with the
        hover task is an error unless it leaves the tracking defaults unchanged.
"""

EnvConfig = dataclasses.make_dataclass(
    "EnvConfig",
    [("env_id", Literal[ENV_IDS], dataclasses.field(default="SlungLoad-v0")),
     ("base_controller", str | None, dataclasses.field(default=None)),
     ("shield", bool, dataclasses.field(default=True)),
     ("shield_penalty_per_n", float, dataclasses.field(default=0.0)),
     ("shield_config", dict[str, Any] | None, dataclasses.field(default=None)),
     *((name, _option_annotation(name), dataclasses.field(default=_UNSET))
       for name in _option_names())],
    namespace={"__post_init__": _env_post_init, "task_config": _env_task_config,
               "env_kwargs": _env_kwargs, "projection_config": _env_projection_config,
               "__doc__": _ENV_DOC, "__module__": __name__},
    frozen=True)


@dataclasses.dataclass(frozen=True)
class PPOConfig:
    """SB3 ``PPO`` hyper-parameters (names as in SB3; ``net_arch`` for both pi and vf).

    ``use_sde`` / ``sde_sample_freq``: generalised state-dependent exploration, noise redrawn
    every ``sde_sample_freq`` steps (-1: once per rollout). At 200 Hz, independent per-step
    Gaussian noise is low-pass filtered away by the motor lag and the inertia, so the return
    hardly depends on it; temporally correlated noise is what makes exploration visible.

    ``zero_init_action``: start with the action mean's last layer at zero, so the initial
    deterministic policy sends the action origin (in residual mode: the base controller).
    ``lr_schedule``: ``"constant"`` or ``"linear"`` (from ``learning_rate`` down to 0 at
    ``train.total_timesteps``; SB3's progress counter, so a resumed run continues the ramp).
    ``init_from``: start from the weights of a saved policy (a path to ``X.zip`` or a shipped
    policy's name) instead of a random network (``agents.warm_start``).
    ``init_drop_inputs``: observation blocks or entries (``"uav_x_axis_0"``,
    ``"uav_body_rate_0[2]"``) the warm start zeroes and hides (``agents.warm_start``).
    ``critic_warmup_steps``: env steps at the start with the policy frozen, only the value
    function learning (``agents.warm_start.CriticWarmup``; for ``init_from``).
    ``mirror_equivariant``: the actor is one per-vehicle network applied to both vehicles'
    mirrored views, ``a(o) = [f(o), M f(P o)]`` (``agents.mirror_policy``; ``algo: ppo``
    with the 6-action interface only).
    ``privileged_critic``: asymmetric actor-critic (``agents.asymmetric``): the critic also
    sees the episode's true payload mass, cable lengths, rotor efficiencies, wind and
    progress (``slung_env.envs.privileged``), the actor only the observation (tracking
    task, ``algo: ppo``).
    """

    learning_rate: float = 3e-4
    lr_schedule: Literal["constant", "linear"] = "constant"
    n_steps: int = 1024
    batch_size: int = 256
    n_epochs: int = 10
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip_range: float = 0.2
    ent_coef: float = 0.0
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5
    target_kl: float | None = None
    net_arch: tuple[int, ...] = (64, 64)
    activation: Literal["tanh", "relu"] = "tanh"
    log_std_init: float = -0.5
    use_sde: bool = False
    sde_sample_freq: int = -1
    zero_init_action: bool = False
    init_from: str | None = None
    init_drop_inputs: tuple[str, ...] = ()
    critic_warmup_steps: int = 0
    mirror_equivariant: bool = False
    privileged_critic: bool = False

    def __post_init__(self) -> None:
        _positive("ppo.learning_rate", self.learning_rate)
        if not isinstance(self.privileged_critic, bool):
            raise ValueError("ppo.privileged_critic must be true or false; got "
                             f"{self.privileged_critic!r}")
        if not isinstance(self.mirror_equivariant, bool):
            raise ValueError("ppo.mirror_equivariant must be true or false; got "
                             f"{self.mirror_equivariant!r}")
        if self.init_drop_inputs and self.init_from is None:
            raise ValueError("ppo.init_drop_inputs needs ppo.init_from (it edits a warm start)")
        for name in ("n_steps", "batch_size", "n_epochs"):
            if getattr(self, name) < 1:
                raise ValueError(f"ppo.{name} must be an integer >= 1; got {getattr(self, name)}")
        if self.critic_warmup_steps < 0:
            raise ValueError(f"ppo.critic_warmup_steps must be an integer >= 0; got "
                             f"{self.critic_warmup_steps}")
        for name in ("gamma", "gae_lambda"):
            v = getattr(self, name)
            if not 0.0 < v <= 1.0:
                raise ValueError(f"ppo.{name} must be in (0, 1]; got {v}")
        _positive("ppo.clip_range", self.clip_range)
        if not self.net_arch or min(self.net_arch) < 1:
            raise ValueError(f"ppo.net_arch must be a non-empty list of layer widths >= 1; got "
                             f"{list(self.net_arch)}")


@dataclasses.dataclass(frozen=True)
class TrainConfig:
    """Budget, parallelism, normalisation, evaluation and checkpointing.

    Attributes:
        total_timesteps: env steps (summed over envs; per agent-step for MARL).
        n_envs: parallel envs.
        vec_env: ``"subproc"`` (one process per env), ``"dummy"`` (in-process) or
            ``"native"`` (``slung_env.vector``: all envs in one ``mujoco.batch``, thrust
            mode; single-agent only).
        seed: seeds PPO and the envs (env k gets seed + k).
        normalize_obs, normalize_reward: ``VecNormalize`` switches.
        clip_obs: VecNormalize observation clip.
        eval_freq: env steps between closed-loop evaluations (0: none).
        eval_scenario: scenario of the closed-loop evaluation (``run_closed_loop``).
        eval_seeds: seeds of the evaluation runs.
        eval_draws: > 0: validate on this many draws of the tracking task's distribution
            instead of ``eval_scenario`` (``slung_env.distribution``; success rate and RMSE
            quantiles), the draws seeded ``eval_draw_seed`` onwards.
        eval_draw_seed: first validation draw (below the evaluation range, and away from
            the training envs' seeds).
        checkpoint_freq: env steps between checkpoints (0: none).
        device: torch device.
    """

    total_timesteps: int = 1_000_000
    n_envs: int = 2
    vec_env: Literal["subproc", "dummy", "native"] = "subproc"
    seed: int = 0
    normalize_obs: bool = True
    normalize_reward: bool = True
    clip_obs: float = 10.0
    eval_freq: int = 100_000
    eval_scenario: str = "hover"
    eval_seeds: tuple[int, ...] = (0,)
    eval_draws: int = 0
    eval_draw_seed: int = 900_000
    checkpoint_freq: int = 200_000
    device: str = "cpu"

    def __post_init__(self) -> None:
        if self.total_timesteps < 1:
            raise ValueError(f"train.total_timesteps must be >= 1; got {self.total_timesteps}")
        if self.n_envs < 1:
            raise ValueError(f"train.n_envs must be >= 1; got {self.n_envs}")
        for name in ("eval_freq", "checkpoint_freq", "eval_draws", "eval_draw_seed"):
            if getattr(self, name) < 0:
                raise ValueError(f"train.{name} must be >= 0; got {getattr(self, name)}")
        _positive("train.clip_obs", self.clip_obs)


@dataclasses.dataclass(frozen=True)
class BCConfig:
    """Behaviour-cloning warm start from the env's expert (``agents.imitation``), then PPO.

    Round 0 rolls out the expert; round k > 0 (DAgger) rolls out the current policy, taking
    the expert's action instead with probability ``beta ** k``; every round's states are
    labelled with the expert's action and the policy's action mean is fitted to all labels
    so far (mean squared error).

    Attributes:
        rounds: data-collection rounds (1 = plain BC).
        steps_per_round: env steps collected per round (over ``collect_envs`` envs).
        collect_envs: envs stepped side by side while collecting.
        beta: expert-mixing base of DAgger.
        epochs: passes over the aggregated data after each round.
        batch_size: BC minibatch size.
        learning_rate: Adam step size of the BC fit.
        critic_warmup_steps: PPO env steps with the policy frozen (only the value function
            learns) before fine-tuning starts; 0: none.
        hide_last_action: give the last-action observation entries a huge normalisation
            variance, so the cloned policy cannot copy its previous action (the copycat
            failure of BC with action history). VecNormalize keeps updating them in PPO.
        hide_inputs: observation blocks or entries (``agents.warm_start.input_indices``,
            e.g. ``uav_x_axis_0``) hidden the same way: inputs the student must not lean on
            because the task does not depend on them (the vehicles' yaw, to a payload layer
            that commands thrust vectors) and its data cannot cover them.
        cosine_lr: anneal each round's step size from ``learning_rate`` to 0 over its
            epochs (cosine), so every round ends on a settled fit rather than wherever the
            last constant-size steps left it.
    """

    rounds: int = 3
    steps_per_round: int = 60_000
    collect_envs: int = 4
    beta: float = 0.5
    epochs: int = 10
    batch_size: int = 256
    learning_rate: float = 1e-3
    critic_warmup_steps: int = 0
    hide_last_action: bool = False
    hide_inputs: tuple[str, ...] = ()
    cosine_lr: bool = False

    def __post_init__(self) -> None:
        for name in ("rounds", "steps_per_round", "collect_envs", "epochs", "batch_size"):
            if getattr(self, name) < 1:
                raise ValueError(f"bc.{name} must be an integer >= 1; got {getattr(self, name)}")
        if not 0.0 <= self.beta <= 1.0:
            raise ValueError(f"bc.beta must be in [0, 1]; got {self.beta}")
        _positive("bc.learning_rate", self.learning_rate)
        if self.critic_warmup_steps < 0:
            raise ValueError("bc.critic_warmup_steps must be >= 0; got "
                             f"{self.critic_warmup_steps}")
        for name in ("hide_last_action", "cosine_lr"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"bc.{name} must be true or false; got {getattr(self, name)!r}")
        hidden = self.hide_inputs
        if isinstance(hidden, str) or not all(isinstance(n, str) for n in hidden):
            raise ValueError("bc.hide_inputs must be a list of observation blocks or entries "
                             f"(e.g. [uav_x_axis_0, 'uav_body_rate_0[2]']); got {hidden!r}")
        object.__setattr__(self, "hide_inputs", tuple(hidden))


@dataclasses.dataclass(frozen=True)
class LagrangianConfig:
    """Lagrangian penalty on ``info["cost"]`` with dual ascent (``agents.lagrangian``).

    PPO sees ``r - lambda * cost``; after every rollout
    ``lambda <- max(0, lambda + lr_lambda * (mean cost per step - cost_limit))``.

    Attributes:
        cost_limit: allowed mean ``info["cost"]`` per env step (>= 0).
        lr_lambda: dual step size (> 0): lambda per unit of mean-cost excess per rollout.
        initial_multiplier: lambda at the start (>= 0).
    """

    cost_limit: float = 0.0
    lr_lambda: float = 0.05
    initial_multiplier: float = 0.0

    def __post_init__(self) -> None:
        for name in ("cost_limit", "initial_multiplier"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"lagrangian.{name} must be a finite number >= 0; got {v!r}")
        _positive("lagrangian.lr_lambda", self.lr_lambda)


@dataclasses.dataclass(frozen=True)
class CurriculumConfig:
    """Raise the tracking task's difficulty as the policy succeeds (``agents.curriculum``).

    Training starts at ``start_level`` (``slung_env.envs.curriculum``: 0 is slow references
    on the nominal plant, 1 the task as configured); after every ``window`` finished
    episodes at the current level, if at least ``success_rate`` of them were successes (not
    terminated, and the RMS payload position error over the episode at most
    ``success_error_m``), the level rises by ``step`` (capped at 1).

    Attributes:
        start_level: in [0, 1].
        step: in (0, 1].
        window: finished episodes per decision (>= 1).
        success_rate: in (0, 1].
        success_error_m: RMS position error bound of a success (m, > 0).
    """

    start_level: float = 0.0
    step: float = 0.1
    window: int = 32
    success_rate: float = 0.8
    success_error_m: float = 0.2

    def __post_init__(self) -> None:
        if not (math.isfinite(self.start_level) and 0.0 <= self.start_level <= 1.0):
            raise ValueError(f"curriculum.start_level must be in [0, 1]; got {self.start_level!r}")
        for name in ("step", "success_rate"):
            v = getattr(self, name)
            if not (math.isfinite(v) and 0.0 < v <= 1.0):
                raise ValueError(f"curriculum.{name} must be in (0, 1]; got {v!r}")
        if self.window < 1:
            raise ValueError(f"curriculum.window must be an integer >= 1; got {self.window!r}")
        _positive("curriculum.success_error_m", self.success_error_m)


@dataclasses.dataclass(frozen=True)
class TrainingConfig:
    """A whole training YAML (``bc``: optional behaviour-cloning warm start, SlungLoad-v1;
    ``lagrangian``: optional cost penalty with dual ascent, single-agent PPO without ``bc``)."""

    algo: Literal["ppo", "marl"] = "ppo"
    env: EnvConfig = dataclasses.field(default_factory=EnvConfig)
    ppo: PPOConfig = dataclasses.field(default_factory=PPOConfig)
    train: TrainConfig = dataclasses.field(default_factory=TrainConfig)
    bc: BCConfig | None = None
    lagrangian: LagrangianConfig | None = None
    curriculum: CurriculumConfig | None = None
    notes: str = ""

    def __post_init__(self) -> None:
        tracking = self.env.env_id == "SlungLoad-v1"
        for name, on in (("ppo.privileged_critic", self.ppo.privileged_critic),
                         ("curriculum", self.curriculum is not None)):
            if on and not (tracking and self.algo == "ppo"):
                raise ValueError(f"{name} needs algo 'ppo' on the tracking task; got algo "
                                 f"{self.algo!r}, env.env_id {self.env.env_id!r}")
        if self.lagrangian is not None and (self.algo != "ppo" or self.bc is not None):
            raise ValueError("lagrangian needs algo 'ppo' without a bc section; got algo "
                             f"{self.algo!r}" + (" with bc" if self.bc is not None else ""))
        if self.ppo.mirror_equivariant and (self.algo != "ppo"
                                            or self.env.command_rate == "action"):
            raise ValueError("ppo.mirror_equivariant needs algo 'ppo' and the 6-action "
                             f"interface; got algo {self.algo!r}, env.command_rate "
                             f"{self.env.command_rate!r} (algo marl shares its per-vehicle "
                             "network already)")


# --------------------------------------------------------------------------- parsing
def _type_name(tp: Any) -> str:
    return getattr(tp, "__name__", None) or str(tp).replace("typing.", "")


def _convert(value: Any, tp: Any, where: str) -> Any:
    """``value`` checked against / converted to the annotation ``tp`` (ValueError otherwise)."""
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        options = [a for a in args if a is not type(None)]
        if len(options) == 1:  # Optional[X]: X's own error names the bad field
            return _convert(value, options[0], where)
        errors = []
        for a in args:
            if a is type(None):
                continue
            try:
                return _convert(value, a, where)
            except ValueError as e:
                errors.append(str(e))
        raise ValueError(f"{where} must be {' or '.join(_type_name(a) for a in args)}; got "
                         f"{value!r}")
    if origin is Literal:
        if value not in args:
            raise ValueError(f"{where} must be one of {list(args)}; got {value!r}")
        return value
    if dataclasses.is_dataclass(tp):
        return parse_dataclass(tp, value, where)
    if origin is tuple:
        if not isinstance(value, (list, tuple)):
            raise ValueError(f"{where} must be a list; got {value!r}")
        item = args[0]
        return tuple(_convert(v, item, f"{where}[{i}]") for i, v in enumerate(value))
    if origin is dict or tp is dict:
        if not isinstance(value, Mapping):
            raise ValueError(f"{where} must be a mapping; got {value!r}")
        return dict(value)
    if tp is Any:
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise ValueError(f"{where} must be true or false; got {value!r}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"{where} must be an integer; got {value!r}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"{where} must be a number; got {value!r}")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise ValueError(f"{where} must be a string; got {value!r}")
        return value
    raise TypeError(f"unsupported annotation {tp!r} at {where}")  # pragma: no cover


def parse_dataclass(cls: type, data: Any, where: str) -> Any:
    """``cls(**data)`` with each value converted to its field's type; ``data`` may be an
    instance already or None (all defaults). Raises ``ValueError`` naming ``where.key`` for
    an unknown key or an ill-typed value."""
    if isinstance(data, cls):
        return data
    if data is None:
        data = {}
    if not isinstance(data, Mapping):
        raise ValueError(f"{where or 'config'} must be a mapping; got {data!r}")
    hints = typing.get_type_hints(cls)
    names = [f.name for f in dataclasses.fields(cls)]
    unknown = sorted(set(data) - set(names))
    if unknown:
        prefix = f"{where}." if where else ""
        raise ValueError(f"unknown key(s) {[prefix + k for k in unknown]}; allowed in "
                         f"{where or 'the top level'}: {names}")
    kwargs = {k: _convert(v, hints[k], f"{where}.{k}" if where else k) for k, v in data.items()}
    return cls(**kwargs)


def validate_env_mappings(env: EnvConfig) -> None:
    """Check every env option now (``EnvConfig`` does so when it is built; kept for the
    callers that parse configs of their own)."""
    env.task_config()


def parse_config(data: Mapping[str, Any] | None) -> TrainingConfig:
    """A ``TrainingConfig`` from a mapping (a loaded YAML); ValueError names a bad key."""
    cfg = parse_dataclass(TrainingConfig, data or {}, "")
    validate_env_mappings(cfg.env)
    if cfg.train.eval_seeds == ():
        raise ValueError("train.eval_seeds must hold at least one seed")
    return cfg


def load_config(path: str | Path) -> TrainingConfig:
    """Parse a training YAML file."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"training config not found: {path}")
    try:
        return parse_config(yaml.safe_load(path.read_text()))
    except ValueError as e:
        raise ValueError(f"{path}: {e}") from e


def config_to_dict(cfg: TrainingConfig) -> dict[str, Any]:
    """Plain (YAML-safe) dict of ``cfg``; ``parse_config`` inverts it."""
    def plain(v: Any) -> Any:
        if isinstance(v, tuple):
            return [plain(x) for x in v]
        if isinstance(v, dict):
            return {k: plain(x) for k, x in v.items()}
        return v
    return {k: plain(v) for k, v in dataclasses.asdict(cfg).items()}


def save_config(cfg: TrainingConfig, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(config_to_dict(cfg), sort_keys=False))
    return path


def apply_overrides(cfg: TrainingConfig, *, total_timesteps: int | None = None,
                    seed: int | None = None, n_envs: int | None = None,
                    vec_env: str | None = None, shield: bool | None = None) -> TrainingConfig:
    """``cfg`` with command-line overrides (None keeps the config's value), re-validated."""
    train_kw = {k: v for k, v in (("total_timesteps", total_timesteps), ("seed", seed),
                                  ("n_envs", n_envs), ("vec_env", vec_env)) if v is not None}
    env_kw = {} if shield is None else {"shield": shield}
    return parse_config({**config_to_dict(cfg),
                         "train": {**config_to_dict(cfg)["train"], **train_kw},
                         "env": {**config_to_dict(cfg)["env"], **env_kw}})
