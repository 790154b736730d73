"""Training configuration: typed, validated dataclasses parsed from ``configs/training/*.yaml``.

A training YAML has four sections (all optional except ``algo``)::

    algo: ppo            # "ppo" (single agent, SlungLoad-v0) or "marl" (shared-parameter PPO
                         # on the PettingZoo env)
    env: {...}           # EnvConfig: what the env is built with
    ppo: {...}           # PPOConfig: SB3 PPO hyper-parameters
    train: {...}         # TrainConfig: budget, parallelism, evaluation, checkpoints
    lagrangian: {...}    # LagrangianConfig: PPO with a penalty lambda * info["cost"] (optional)
    notes: "..."         # free text (the learning curve that justifies the defaults)

Unknown keys and ill-typed values raise ``ValueError`` naming the key (``env.thrust_scale_n``);
the env's own dataclasses (``RewardWeights``, ``Randomization``) validate their mappings when
the env is built, and ``validate_env_mappings`` does that at parse time too.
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

from slung_env.envs.config import COMMAND_FILTER_S, RESIDUAL_SCALE_N, THRUST_SCALE_N
from slung_env.envs.core import Randomization, RewardWeights

__all__ = ["EnvConfig", "PPOConfig", "TrainConfig", "BCConfig", "LagrangianConfig",
           "TrainingConfig", "load_config",
           "parse_config", "config_to_dict", "save_config", "apply_overrides"]

ALGOS = ("ppo", "marl")
ENV_IDS = ("SlungLoad-v0", "SlungLoad-v1")


def _positive(name: str, v: float) -> None:
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"{name} must be a finite number > 0; got {v!r}")



@dataclasses.dataclass(frozen=True)
class EnvConfig:
    """How the training env is built (keyword arguments of the env plus the shield).

    Attributes:
        env_id: ``"SlungLoad-v0"`` (hover-centred task) or ``"SlungLoad-v1"`` (tracking task,
            lookahead observation; ``slung_env.envs.tracking_env``).
        scenario: scenario name in ``configs/scenarios`` (v1: only with ``tracking`` off).
        action_mode: ``"thrust"``, ``"residual"`` or (v1) ``"feedforward"``.
        thrust_scale_n: N per unit action (thrust mode); default: the env's
            (``slung_env.envs.config.THRUST_SCALE_N``).
        residual_scale_n: N per unit action (residual mode); default: the env's.
        base_controller: residual base controller name (None: the env's default, AT-DEA).
        episode_length_s: training episode length (s); None = the scenario's duration.
        randomization: mapping of ``slung_env.envs.core.Randomization`` fields.
        reward_weights: mapping of ``RewardWeights`` fields (None: defaults).
        shield: wrap the env in ``SafetyProjection``.
        shield_penalty_per_n: the projection reward term's weight (1/N).
        tracking: v1: mapping of ``TrackingConfig`` fields (None: the shipped distribution).
        domain_randomization: v1: the shipped randomisation config on (true) or off, or a
            mapping of ``DomainRandomization`` fields replacing the shipped ones.
        expert: v1: AT-DEA's action in ``info["expert_action"]``.
        command_rate: v1: thrust-rate feed-forward of the command (``"finite_difference"``:
            backward difference, ``slung_env.envs.tracking.CommandRate``; ``"none"``;
            ``"action"``: six more action entries set it; ``"reference"``: the feed-forward's
            analytic rate alone; ``"filtered"``: the action low-passed, its rate added;
            ``TrackingAdapter``).
        rate_scale_n_s: v1, ``command_rate: action``: N/s per unit of the rate entries.
        command_filter_s: v1, ``command_rate: filtered``: the filter's time constant (s).
        observation: v1: ``"absolute"``, ``"formation"`` (the v0 block relative to the
            reference's formation) or ``"formation_rates"`` (the body rates too;
            ``slung_env.envs.formation_observation``).
        error_integral: v1: append the integral of the payload position error to the
            observation (``slung_env.envs.error_integral``; 65 entries).
        external_force: v1: append the low-passed estimate of the force the nominal model
            does not explain on each body (``slung_env.envs.external_force``; 9 entries).
        expert_model: v1: what the expert of ``expert`` (and of BC/DAgger) knows:
            ``"nominal"``; ``"true"``, AT-DEA with the episode's true payload mass and cable
            lengths (a privileged teacher); ``"true_rotors"``, also told the rotor
            efficiencies; ``"true_wind"``, ``"true"`` cancelling the last step's wind force;
            ``"true_rotors_wind"``, both
            (``slung_env.envs.tracking.ExpertLabeler``). Residual mode needs a privileged
            one.
    """

    env_id: Literal["SlungLoad-v0", "SlungLoad-v1"] = "SlungLoad-v0"
    scenario: str = "hover"
    action_mode: Literal["thrust", "residual", "feedforward"] = "thrust"
    thrust_scale_n: float = THRUST_SCALE_N
    residual_scale_n: float = RESIDUAL_SCALE_N
    base_controller: str | None = None
    episode_length_s: float | None = 5.0
    randomization: dict[str, Any] | None = None
    reward_weights: dict[str, Any] | None = None
    shield: bool = True
    shield_penalty_per_n: float = 0.0
    tracking: dict[str, Any] | None = None
    domain_randomization: bool | dict[str, Any] = True
    expert: bool = False
    command_rate: Literal["finite_difference", "none", "action", "reference", "filtered"] = \
        "finite_difference"
    rate_scale_n_s: float = 40.0
    command_filter_s: float = COMMAND_FILTER_S
    observation: Literal["absolute", "formation", "formation_rates"] = "absolute"
    error_integral: bool = False
    expert_model: Literal["nominal", "true", "true_rotors", "true_wind",
                          "true_rotors_wind"] = "nominal"
    external_force: bool = False

    def __post_init__(self) -> None:
        if self.env_id == "SlungLoad-v0":
            for name, default in (("tracking", None), ("domain_randomization", True),
                                  ("expert", False), ("command_rate", "finite_difference"),
                                  ("rate_scale_n_s", 40.0), ("observation", "absolute"),
                                  ("command_filter_s", COMMAND_FILTER_S),
                                  ("error_integral", False), ("expert_model", "nominal"),
                                  ("external_force", False)):
                if getattr(self, name) != default:
                    raise ValueError(f"env.{name} needs env.env_id SlungLoad-v1; got "
                                     f"{getattr(self, name)!r} with SlungLoad-v0")
            if self.action_mode == "feedforward":
                raise ValueError("env.action_mode 'feedforward' needs env.env_id SlungLoad-v1")
        _positive("env.thrust_scale_n", self.thrust_scale_n)
        _positive("env.residual_scale_n", self.residual_scale_n)
        _positive("env.command_filter_s", self.command_filter_s)
        if self.episode_length_s is not None:
            _positive("env.episode_length_s", self.episode_length_s)
        if not (math.isfinite(self.shield_penalty_per_n) and self.shield_penalty_per_n >= 0):
            raise ValueError("env.shield_penalty_per_n must be a finite number >= 0; got "
                             f"{self.shield_penalty_per_n!r}")

    def env_kwargs(self) -> dict[str, Any]:
        """Keyword arguments for ``gymnasium.make("SlungLoad-v0", ...)`` / ``parallel_env``."""
        kw: dict[str, Any] = {"scenario": self.scenario, "action_mode": self.action_mode,
                              "thrust_scale_n": self.thrust_scale_n,
                              "residual_scale_n": self.residual_scale_n}
        if self.base_controller is not None:
            kw["base_controller"] = self.base_controller
        if self.episode_length_s is not None:
            kw["episode_length_s"] = self.episode_length_s
        if self.randomization is not None:
            kw["randomization"] = self.randomization
        if self.reward_weights is not None:
            kw["reward_weights"] = self.reward_weights
        if self.env_id == "SlungLoad-v1":
            kw["tracking"] = self.tracking
            kw["domain_randomization"] = self.domain_randomization
            kw["expert"] = self.expert
            kw["command_rate"] = self.command_rate
            kw["rate_scale_n_s"] = self.rate_scale_n_s
            kw["observation"] = self.observation
            if self.command_rate == "filtered":
                kw["command_filter_s"] = self.command_filter_s
            if self.error_integral:  # only when on: configs of older runs build as before
                kw["error_integral"] = True
            if self.external_force:
                kw["external_force"] = True
            if self.expert_model != "nominal":
                kw["expert_model"] = self.expert_model
        return kw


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

    def __post_init__(self) -> None:
        _positive("ppo.learning_rate", self.learning_rate)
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
    checkpoint_freq: int = 200_000
    device: str = "cpu"

    def __post_init__(self) -> None:
        if self.total_timesteps < 1:
            raise ValueError(f"train.total_timesteps must be >= 1; got {self.total_timesteps}")
        if self.n_envs < 1:
            raise ValueError(f"train.n_envs must be >= 1; got {self.n_envs}")
        for name in ("eval_freq", "checkpoint_freq"):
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
class TrainingConfig:
    """A whole training YAML (``bc``: optional behaviour-cloning warm start, SlungLoad-v1;
    ``lagrangian``: optional cost penalty with dual ascent, single-agent PPO without ``bc``)."""

    algo: Literal["ppo", "marl"] = "ppo"
    env: EnvConfig = dataclasses.field(default_factory=EnvConfig)
    ppo: PPOConfig = dataclasses.field(default_factory=PPOConfig)
    train: TrainConfig = dataclasses.field(default_factory=TrainConfig)
    bc: BCConfig | None = None
    lagrangian: LagrangianConfig | None = None
    notes: str = ""

    def __post_init__(self) -> None:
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
    """Check the env's own mappings now (their dataclasses name the bad key)."""
    for name, cls in (("randomization", Randomization), ("reward_weights", RewardWeights)):
        data = getattr(env, name)
        if data is None:
            continue
        allowed = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - allowed)
        if unknown:
            raise ValueError(f"unknown key(s) {[f'env.{name}.{k}' for k in unknown]}; "
                             f"allowed: {sorted(allowed)}")
        try:
            cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()})
        except (TypeError, ValueError) as e:
            raise ValueError(f"env.{name}: {e}") from e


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
