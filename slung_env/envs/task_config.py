"""The task configuration trees: one frozen, validated dataclass tree per task.

A task is its config tree (``HoverTaskConfig``, ``TrackingTaskConfig``): the action
interface, the observation spec, the reward and cost weights, termination, randomisation,
the reference distribution and the expert. The branches are the package's existing config
dataclasses (``RewardWeights``, ``TrackingConfig``, ``DomainRandomization``, ...); the
option groups (``TrackingActionInterface``, ``ObservationSpec``, ``ExpertConfig``) are
defined here.

The option list is the tree: every env keyword argument of a task is one leaf, named by the
leaf's field (or its ``metadata["keyword"]``), and ``keywords()`` derives the list from the
dataclass fields. The envs, the PettingZoo envs, the vector envs and the training config
(``agents.config.EnvConfig``) all take their option names and defaults from it.

- ``cfg.with_options(**kw)``: the tree with env keyword arguments applied (the envs'
  ``config=`` plus overrides); unknown names raise ``UnknownOptionError`` (a ``TypeError``).
- ``cfg.to_dict()`` / ``Cls.from_dict(data)`` and ``to_yaml`` / ``from_yaml``: YAML
  round-trip; a mapping may give only some keys (the rest keep the task's defaults); unknown
  keys raise ``UnknownKeyError`` (a ``ValueError``) naming the key and the allowed keys; bad
  values raise ``ValueError`` naming the field and the allowed range.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

import yaml

from slung_env.config import read_yaml_file
from slung_env.envs.config import (
    COMMAND_FILTER_S,
    RESIDUAL_SCALE_N,
    THRUST_SCALE_N,
    CostWeights,
    Randomization,
    RewardWeights,
    TerminationConfig,
)
from slung_env.envs.registry import TASKS
from slung_env.scenarios.randomization import DomainRandomization, load_randomization_config
from slung_env.scenarios.scenario import ScenarioSpec
from slung_env.scenarios.tracking_config import TrackingConfig, load_tracking_config

__all__ = ["UnknownKeyError", "UnknownOptionError", "HoverActionInterface",
           "TrackingActionInterface", "ObservationSpec", "ExpertConfig", "HoverTaskConfig",
           "TrackingTaskConfig", "tracking_v1_config", "merge", "to_plain",
           "HOVER_ACTION_MODES", "TRACKING_ACTION_MODES", "COMMAND_RATES",
           "OBSERVATION_KINDS", "EXPERT_MODELS", "RATE_ACTION_SCALE_N_S", "coerce_reference",
           "coerce_domain"]

HOVER_ACTION_MODES = ("thrust", "residual")
TRACKING_ACTION_MODES = ("feedforward", "thrust", "residual")
COMMAND_RATES = ("finite_difference", "none", "action", "reference", "filtered")
OBSERVATION_KINDS = ("absolute", "formation", "formation_rates")
EXPERT_MODELS = ("nominal", "true", "true_rotors", "true_wind", "true_rotors_wind")
#: N/s per unit of the rate half of the action (``command_rate="action"``).
RATE_ACTION_SCALE_N_S = 40.0

# Keys a config file may carry beside the fields (free text), per branch class.
_NOTES = (TrackingConfig, DomainRandomization)


class UnknownKeyError(ValueError):
    """A config mapping holds a key its dataclass does not have (the message names it and
    the allowed keys)."""


class UnknownOptionError(TypeError):
    """An env got a keyword argument that is not an option of its task (named, with the
    allowed ones)."""


def _num(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _check(cond: bool, field: str, allowed: str, value: Any) -> None:
    if not cond:
        raise ValueError(f"{field} must be {allowed}; got {value!r}")


# --------------------------------------------------------------------------- tree helpers
def merge(base: Any, data: Any, where: str) -> Any:
    """``base`` (a frozen dataclass) with the keys of ``data`` (a mapping) replaced; nested
    dataclass fields given a mapping are merged the same way, YAML lists become tuples.
    The dataclasses validate the result.

    Raises:
        UnknownKeyError: a key ``base`` does not have (named ``where.key``).
        ValueError: ``data`` is not a mapping, or a bad value (from the dataclass).
    """
    if not isinstance(data, Mapping):
        raise ValueError(f"{where} must be a mapping; got {data!r}")
    names = [f.name for f in dataclasses.fields(base)]
    ignored = {"notes"} if isinstance(base, _NOTES) else set()
    unknown = sorted(set(data) - set(names) - ignored)
    if unknown:
        raise UnknownKeyError(f"unknown key(s) {[f'{where}.{k}' for k in unknown]}; allowed "
                              f"in {where}: {names}")
    fields = {f.name: f for f in dataclasses.fields(base)}
    changes = {}
    for key, value in data.items():
        if key in ignored:
            continue
        current = getattr(base, key)
        factory = fields[key].metadata.get("factory")
        if isinstance(value, Mapping) and current is None and factory is not None:
            current = factory()  # an optional branch that was off, switched on
        if isinstance(value, Mapping) and dataclasses.is_dataclass(current):
            changes[key] = merge(current, value, f"{where}.{key}")
        elif factory is not None and value is False:
            changes[key] = None  # ``false`` in YAML: the optional branch off
        else:
            changes[key] = tuple(value) if isinstance(value, list) else value
    return dataclasses.replace(base, **changes)


def to_plain(obj: Any) -> Any:
    """``obj`` as YAML-safe data (dataclasses -> dicts, tuples -> lists).

    Raises:
        TypeError: a value without a YAML form (a ``ScenarioSpec``: give scenarios by name).
    """
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        if isinstance(obj, ScenarioSpec):
            raise TypeError("a ScenarioSpec has no YAML form in a task config; give the "
                            "scenario by name")
        return {f.name: to_plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, (tuple, list)):
        return [to_plain(v) for v in obj]
    if obj is None or isinstance(obj, (bool, int, float, str)):
        return obj
    raise TypeError(f"{obj!r} has no YAML form")


def _group(cls: type, **metadata: Any) -> Any:
    """A field holding an option group: its leaves are env keyword arguments."""
    return dataclasses.field(default_factory=cls, metadata={"group": True, **metadata})


def _branch(cls: type, keyword: str, factory: Any = None, optional: bool = False) -> Any:
    """A field holding a config dataclass of its own, set through the env keyword
    ``keyword`` (an instance, a mapping merged onto the current value, or None: defaults)."""
    make = factory or cls
    return dataclasses.field(default_factory=make, metadata={
        "keyword": keyword, "branch": cls, "factory": make if optional else None})


# --------------------------------------------------------------------------- option groups
@dataclasses.dataclass(frozen=True)
class HoverActionInterface:
    """How an action becomes a command on the hover task (``SlungLoadEnv``).

    Attributes:
        action_mode: ``"thrust"``: ``u_i = u_i,hover + thrust_scale_n a_i``; ``"residual"``:
            ``u_i = u_i,base + residual_scale_n a_i`` (N).
        thrust_scale_n: N per unit action in thrust mode, > 0.
        residual_scale_n: N per unit action in residual mode, > 0.
    """

    action_mode: Literal[HOVER_ACTION_MODES] = "thrust"
    thrust_scale_n: float = THRUST_SCALE_N
    residual_scale_n: float = RESIDUAL_SCALE_N

    def __post_init__(self) -> None:
        _check(self.action_mode in HOVER_ACTION_MODES, "action_mode",
               f"one of {HOVER_ACTION_MODES}", self.action_mode)
        _scales(self)


def _scales(obj: Any) -> None:
    for name in ("thrust_scale_n", "residual_scale_n"):
        v = getattr(obj, name)
        _check(_num(v) and v > 0, name, "a finite number > 0 (N)", v)
        object.__setattr__(obj, name, float(v))


@dataclasses.dataclass(frozen=True)
class TrackingActionInterface:
    """How an action becomes a command on the tracking task (``TrackingAdapter``).

    Attributes:
        action_mode: ``"feedforward"`` (the origin is the reference's formation thrusts),
            ``"thrust"`` or ``"residual"`` (as the hover task).
        thrust_scale_n, residual_scale_n: N per unit action, > 0.
        command_rate: the thrust-rate feed-forward sent with the command:
            ``"finite_difference"``, ``"none"``, ``"action"`` (six more action entries),
            ``"reference"`` (the feed-forward's analytic rate) or ``"filtered"`` (the action
            low-passed with time constant ``command_filter_s``, its rate sent).
        rate_scale_n_s: N/s per unit of the rate entries (``"action"``), > 0.
        command_filter_s: time constant (s) of ``"filtered"``, > 0.
        thrust_gain_compensation: divide each UAV's command (and its rate) by the vehicle's
            own estimate of its thrust gain (``slung_env.envs.thrust_compensation``), so a
            weak rotor is made up for; off by default, so that a policy trained without
            it flies the interface it learnt.
    """

    action_mode: Literal[TRACKING_ACTION_MODES] = "feedforward"
    thrust_scale_n: float = 2.0
    residual_scale_n: float = RESIDUAL_SCALE_N
    command_rate: Literal[COMMAND_RATES] = "filtered"
    rate_scale_n_s: float = RATE_ACTION_SCALE_N_S
    command_filter_s: float = COMMAND_FILTER_S
    thrust_gain_compensation: bool = False

    def __post_init__(self) -> None:
        _check(isinstance(self.thrust_gain_compensation, bool), "thrust_gain_compensation",
               "true or false", self.thrust_gain_compensation)
        _check(self.action_mode in TRACKING_ACTION_MODES, "action_mode",
               f"one of {TRACKING_ACTION_MODES}", self.action_mode)
        _check(self.command_rate in COMMAND_RATES, "command_rate", f"one of {COMMAND_RATES}",
               self.command_rate)
        _scales(self)
        for name, unit in (("rate_scale_n_s", "N/s"), ("command_filter_s", "s")):
            v = getattr(self, name)
            _check(_num(v) and v > 0, name, f"a finite number > 0 ({unit})", v)
            object.__setattr__(self, name, float(v))
        if self.command_rate in ("action", "filtered") and self.action_mode == "residual":
            raise ValueError(f"command_rate {self.command_rate!r} needs action_mode "
                             "'feedforward' or 'thrust'; got action_mode 'residual'")


@dataclasses.dataclass(frozen=True)
class ObservationSpec:
    """What the tracking task observes (``tracking.TRACKING_OBS``, then the history entries).

    Attributes:
        kind: ``"absolute"``, ``"formation"`` (the v0 block relative to the reference's
            formation) or ``"formation_rates"`` (the body rates too); env keyword
            ``observation``.
        error_integral: append the integral of the payload position error (3 entries).
        external_force: append the external-force estimate (9 entries, N).
    """

    kind: Literal[OBSERVATION_KINDS] = dataclasses.field(
        default="formation_rates", metadata={"keyword": "observation"})
    error_integral: bool = True
    external_force: bool = False

    def __post_init__(self) -> None:
        _check(self.kind in OBSERVATION_KINDS, "observation", f"one of {OBSERVATION_KINDS}",
               self.kind)
        for name in ("error_integral", "external_force"):
            _check(isinstance(getattr(self, name), bool), name, "a bool", getattr(self, name))


@dataclasses.dataclass(frozen=True)
class ExpertConfig:
    """The expert labels of the tracking task (``ExpertLabeler``).

    Attributes:
        enabled: label every observation with AT-DEA's action (env keyword ``expert``).
        model: what the expert knows (env keyword ``expert_model``): ``"nominal"``,
            ``"true"``, ``"true_rotors"``, ``"true_wind"``, ``"true_rotors_wind"``.
    """

    enabled: bool = dataclasses.field(default=False, metadata={"keyword": "expert"})
    model: Literal[EXPERT_MODELS] = dataclasses.field(default="nominal",
                                                      metadata={"keyword": "expert_model"})

    def __post_init__(self) -> None:
        _check(isinstance(self.enabled, bool), "expert", "a bool", self.enabled)
        _check(self.model in EXPERT_MODELS, "expert_model", f"one of {EXPERT_MODELS}",
               self.model)


# --------------------------------------------------------------------------- the shared base
@functools.cache
def _shipped_reference() -> TrackingConfig:
    return load_tracking_config()


@functools.cache
def _shipped_domain() -> DomainRandomization:
    return load_randomization_config()


def coerce_reference(value: Any, current: Any, where: str) -> TrackingConfig | None:
    """A reference-distribution value as a ``TrackingConfig``: None the shipped file,
    False off (None), a path another YAML, a mapping overrides of ``current`` (or the
    shipped file). ``where`` names the field in errors."""
    if value is None:
        return _shipped_reference()
    if value is False:
        return None
    if isinstance(value, TrackingConfig):
        return value
    if isinstance(value, (str, Path)):
        return load_tracking_config(value)
    if isinstance(value, Mapping):
        return merge(current or _shipped_reference(), value, where)
    raise ValueError(f"{where} must be a TrackingConfig, a mapping, a YAML path, None (the "
                     f"shipped distribution) or False (off); got {value!r}")


def coerce_domain(value: Any, current: Any, where: str) -> DomainRandomization | None:
    """A randomisation value as a ``DomainRandomization``: None / True the shipped file,
    False off (None), a path another YAML, a mapping overrides of ``current`` (or the
    shipped file). ``where`` names the field in errors."""
    if value is None or value is True:
        return _shipped_domain()
    if value is False:
        return None
    if isinstance(value, DomainRandomization):
        return value
    if isinstance(value, (str, Path)):
        return load_randomization_config(value)
    if isinstance(value, Mapping):
        return merge(current or _shipped_domain(), value, where)
    raise ValueError(f"{where} must be a DomainRandomization, a mapping, a YAML path, "
                     f"True/None (the shipped config) or False (off); got {value!r}")


def _coerce_branch(cls: type, value: Any, current: Any, where: str) -> Any:
    if value is None:
        return cls()
    if isinstance(value, cls):
        return value
    if isinstance(value, Mapping):
        return merge(current, value, where)
    raise ValueError(f"{where} must be a {cls.__name__} or a mapping; got {value!r}")


class _TaskConfig:
    """What both task trees share: the keyword view, overrides and the YAML round-trip."""

    @classmethod
    @functools.cache
    def keywords(cls) -> dict[str, tuple[str, ...]]:
        """Env keyword argument -> its path in the tree (derived from the fields)."""
        out: dict[str, tuple[str, ...]] = {}

        def walk(owner: type, path: tuple[str, ...]) -> None:
            hints = typing.get_type_hints(owner)
            for f in dataclasses.fields(owner):
                if f.metadata.get("group"):
                    walk(hints[f.name], (*path, f.name))
                else:
                    out[f.metadata.get("keyword", f.name)] = (*path, f.name)
        walk(cls, ())
        return out

    @classmethod
    def keyword_field(cls, keyword: str) -> tuple[dataclasses.Field, Any]:
        """The dataclass field of ``keyword`` and its resolved annotation."""
        path = cls.keywords()[keyword]
        owner: Any = cls
        for name in path[:-1]:
            owner = typing.get_type_hints(owner)[name]
        field = {f.name: f for f in dataclasses.fields(owner)}[path[-1]]
        return field, typing.get_type_hints(owner)[path[-1]]

    def option(self, keyword: str) -> Any:
        """The tree's value of the env keyword ``keyword``."""
        value: Any = self
        for name in type(self).keywords()[keyword]:
            value = getattr(value, name)
        return value

    def with_options(self, where: str = "", **options: Any) -> Any:
        """The tree with env keyword arguments applied (``where`` prefixes error messages).

        Raises:
            UnknownOptionError: a name that is not an option of this task.
            ValueError: a bad value (named).
        """
        keywords = type(self).keywords()
        unknown = sorted(set(options) - set(keywords))
        if unknown:
            # Python's own wording ("unexpected keyword argument 'x'"), which wrappers such
            # as TorchRL's GymEnv match to drop an optional argument (its frameskip)
            named = ", ".join(f"unexpected keyword argument {k!r}" for k in unknown)
            raise UnknownOptionError(f"{type(self).__name__} got an {named}; allowed: "
                                     f"{sorted(keywords)}")
        if not options:
            return self
        leaves: dict[tuple[str, ...], Any] = {}
        for keyword, value in options.items():
            path = keywords[keyword]
            field, _ = type(self).keyword_field(keyword)
            coerce = field.metadata.get("coerce")
            branch = field.metadata.get("branch")
            current = self.option(keyword)
            try:
                if coerce is not None:
                    value = coerce(value, current, f"{where}{keyword}")
                elif branch is not None:
                    value = _coerce_branch(branch, value, current, f"{where}{keyword}")
            except UnknownKeyError:
                raise
            except (TypeError, ValueError) as e:
                raise type(e)(f"{where}{keyword}: {e}") from e
            leaves[path] = value
        try:
            return _replace_paths(self, leaves)
        except ValueError as e:
            raise ValueError(f"{where}{e}") from e

    def to_dict(self) -> dict[str, Any]:
        """The tree as YAML-safe data; ``from_dict`` inverts it."""
        return to_plain(self)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any] | None, base: Any = None,
                  where: str = "task config") -> Any:
        """A tree from a mapping (a loaded YAML): keys left out keep ``base``'s values
        (default: this task's ``default()``).

        Raises:
            UnknownKeyError: a key that is not in the tree (named, with the allowed keys).
            ValueError: a bad value (named).
        """
        return merge(cls.default() if base is None else base, data or {}, where)

    def to_yaml(self, path: str | Path) -> Path:
        """Write the tree to a YAML file."""

        path = Path(path)
        path.write_text(yaml.safe_dump(self.to_dict(), sort_keys=False))
        return path

    @classmethod
    def from_yaml(cls, path: str | Path, base: Any = None) -> Any:
        """A tree from a YAML file (``from_dict`` of its mapping)."""
        return cls.from_dict(read_yaml_file(path, "task config"), base, where=str(path))

    @classmethod
    def resolve(cls, config: Any, options: Mapping[str, Any], base: Any = None) -> Any:
        """An env's tree: ``config`` with the keyword ``options`` applied.

        ``config`` is None (``base``, default ``default()``), a tree, a registered task's
        name (its default tree), or a mapping / YAML path of the keys that differ from this
        task's ``default()``.

        Raises:
            UnknownOptionError: an option that is not this task's.
            UnknownKeyError, ValueError: from ``from_dict`` / ``with_options``.
        """
        if isinstance(config, str) and config in TASKS:
            config = TASKS[config].default_config()
        if config is None:
            config = cls.default() if base is None else base
        elif isinstance(config, (str, Path)):
            config = cls.from_yaml(config)
        elif isinstance(config, Mapping):
            config = cls.from_dict(config)
        elif not isinstance(config, cls):
            raise ValueError(f"config must be a {cls.__name__}, a registered task's name, a "
                             f"mapping, a YAML path or None; got {config!r}")
        return config.with_options(**options)


def _replace_paths(obj: Any, leaves: Mapping[tuple[str, ...], Any]) -> Any:
    direct = {p[0]: v for p, v in leaves.items() if len(p) == 1}
    nested: dict[str, dict[tuple[str, ...], Any]] = {}
    for p, v in leaves.items():
        if len(p) > 1:
            nested.setdefault(p[0], {})[p[1:]] = v
    for name, sub in nested.items():
        direct[name] = _replace_paths(getattr(obj, name), sub)
    return dataclasses.replace(obj, **direct)


def _check_common(cfg: Any, name: str) -> None:
    s = cfg.scenario
    _check(isinstance(s, (str, ScenarioSpec)), "scenario", "a scenario name or a ScenarioSpec",
           s)
    v = cfg.episode_length_s
    _check(v is None or (_num(v) and v > 0), "episode_length_s",
           "None (the scenario's duration) or a finite number > 0 (s)", v)
    for field, cls in (("reward", RewardWeights), ("cost", CostWeights),
                       ("termination", TerminationConfig), ("randomization", Randomization)):
        _check(isinstance(getattr(cfg, field), cls), f"{name}.{field}", f"a {cls.__name__}",
               getattr(cfg, field))


# --------------------------------------------------------------------------- the two tasks
@dataclasses.dataclass(frozen=True)
class HoverTaskConfig(_TaskConfig):
    """``SlungLoadHover-v0``: the payload follows a scripted scenario's reference.

    Attributes:
        scenario: name in ``configs/scenarios`` (or a ``ScenarioSpec``, which has no YAML form).
        episode_length_s: None (the scenario's duration) or seconds, a whole multiple of the
            control period (checked by the env).
        action: the action interface.
        reward, cost, termination: ``RewardWeights`` / ``CostWeights`` /
            ``TerminationConfig`` (env keywords ``reward_weights``, ``cost_weights``,
            ``termination``).
        randomization: ``Randomization`` (mass, lengths, wind, offset ranges; off by default).
    """

    scenario: Any = "hover"
    episode_length_s: float | None = None
    action: HoverActionInterface = _group(HoverActionInterface)
    reward: RewardWeights = _branch(RewardWeights, "reward_weights")
    cost: CostWeights = _branch(CostWeights, "cost_weights")
    termination: TerminationConfig = _branch(TerminationConfig, "termination")
    randomization: Randomization = _branch(Randomization, "randomization")

    def __post_init__(self) -> None:
        _check_common(self, "HoverTaskConfig")
        _check(isinstance(self.action, HoverActionInterface), "HoverTaskConfig.action",
               "a HoverActionInterface", self.action)

    @classmethod
    def default(cls) -> HoverTaskConfig:
        """The hover task's defaults (those of ``gym.make("SlungLoadHover-v0")``)."""
        return cls()

    def core_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of ``SlungLoadCore`` for this task."""
        return _core_kwargs(self, self.action.action_mode)


def _core_kwargs(cfg: Any, core_mode: str) -> dict[str, Any]:
    return {"scenario": cfg.scenario, "action_mode": core_mode,
            "thrust_scale_n": cfg.action.thrust_scale_n,
            "residual_scale_n": cfg.action.residual_scale_n, "reward_weights": cfg.reward,
            "cost_weights": cfg.cost, "termination": cfg.termination,
            "randomization": cfg.randomization, "episode_length_s": cfg.episode_length_s}


@dataclasses.dataclass(frozen=True)
class TrackingTaskConfig(_TaskConfig):
    """``SlungLoadTracking-v0``: a random feasible reference and domain every episode.

    The defaults are the interface the shipped tracking policy (``dagger_track``) flies:
    feed-forward actions at 2 N per unit through the 60 ms command filter, the
    formation-relative observation with body rates and the error integral.
    ``tracking_v1_config()`` is the ``SlungLoad-v1`` interface.

    Attributes:
        scenario: the base scenario (its reference is used only with ``reference`` off).
        episode_length_s: seconds (default 20 s, the distribution's reference duration).
        action: the action interface.
        observation: the observation spec.
        reward, cost, termination, randomization: as ``HoverTaskConfig``.
        reference: the reference distribution (``TrackingConfig``; env keyword ``tracking``;
            None = off: the scenario's reference). Default: ``configs/tasks/tracking.yaml``.
        domain: the per-episode domain randomisation (``DomainRandomization``; env keyword
            ``domain_randomization``; None = off). Default: ``configs/tasks/randomization.yaml``.
        expert: the expert labels.
    """

    scenario: Any = "hover"
    episode_length_s: float | None = 20.0
    action: TrackingActionInterface = _group(TrackingActionInterface)
    observation: ObservationSpec = _group(ObservationSpec)
    reward: RewardWeights = _branch(RewardWeights, "reward_weights")
    cost: CostWeights = _branch(CostWeights, "cost_weights")
    termination: TerminationConfig = _branch(TerminationConfig, "termination")
    randomization: Randomization = _branch(Randomization, "randomization")
    reference: TrackingConfig | None = dataclasses.field(
        default_factory=_shipped_reference,
        metadata={"keyword": "tracking", "coerce": coerce_reference,
                  "factory": _shipped_reference})
    domain: DomainRandomization | None = dataclasses.field(
        default_factory=_shipped_domain,
        metadata={"keyword": "domain_randomization", "coerce": coerce_domain,
                  "factory": _shipped_domain})
    expert: ExpertConfig = _group(ExpertConfig)

    def __post_init__(self) -> None:
        o = "TrackingTaskConfig"
        _check_common(self, o)
        for name, cls in (("action", TrackingActionInterface),
                          ("observation", ObservationSpec), ("expert", ExpertConfig)):
            _check(isinstance(getattr(self, name), cls), f"{o}.{name}", f"a {cls.__name__}",
                   getattr(self, name))
        _check(self.reference is None or isinstance(self.reference, TrackingConfig),
               f"{o}.reference", "a TrackingConfig or None (off)", self.reference)
        _check(self.domain is None or isinstance(self.domain, DomainRandomization),
               f"{o}.domain", "a DomainRandomization or None (off)", self.domain)
        if (self.expert.enabled and self.action.action_mode == "residual"
                and self.expert.model == "nominal"):
            raise ValueError("expert labels in action_mode 'residual' need expert_model "
                             "'true', 'true_rotors', 'true_wind' or 'true_rotors_wind' (the "
                             "nominal expert is the base itself); got 'nominal'")

    @classmethod
    def default(cls) -> TrackingTaskConfig:
        """The tracking task's defaults (those of ``gym.make("SlungLoadTracking-v0")``)."""
        return cls()

    def core_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of ``SlungLoadCore`` (feed-forward is thrust mode on the core,
        with another action origin)."""
        mode = self.action.action_mode
        return _core_kwargs(self, "thrust" if mode == "feedforward" else mode)


def tracking_v1_config() -> TrackingTaskConfig:
    """The ``SlungLoad-v1`` interface: the tracking task with the absolute observation, the
    finite-difference command rate, 10 N per unit action and no history entries (the
    interface the ``SlungLoad-v1`` callers and policies were built on)."""
    return TrackingTaskConfig(
        action=TrackingActionInterface(thrust_scale_n=THRUST_SCALE_N,
                                       command_rate="finite_difference"),
        observation=ObservationSpec(kind="absolute", error_integral=False))
