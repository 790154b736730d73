"""The RLlib training YAML (``configs/training/rllib_*.yaml``) as typed, validated dataclasses.

Same style and the same ``env`` section as the SB3 trainers' YAML (``agents.config``: its
``EnvConfig`` and its parser, so unknown keys and ill-typed values raise ``ValueError`` naming
the key)::

    algo: rllib-marl      # "rllib-ppo" (single agent, vector env per env runner) or
                          # "rllib-marl" (PettingZoo env, one policy shared by both UAVs)
    env: {...}            # agents.config.EnvConfig (SlungLoad-v0 only)
    ppo: {...}            # RLlibPPOConfig: RLlib PPO hyper-parameters
    train: {...}          # RLlibTrainConfig: budget, env runners, evaluation, checkpoints
    notes: "..."          # free text (the measured learning curve)

Budgets count **env steps** (RLlib's ``num_env_steps_sampled_lifetime``); in the multi-agent
env one env step is two agent-steps, so SB3 MARL's 1.4M agent-steps are 0.7M env steps here.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any, Literal

import yaml

from agents.config import (
    EnvConfig,
    TrainingConfig,
    config_to_dict,
    parse_dataclass,
    validate_env_mappings,
)
from slung_env.config import read_yaml_file

__all__ = ["RLlibPPOConfig", "RLlibTrainConfig", "RLlibConfig", "parse_rllib_config",
           "load_rllib_config", "save_rllib_config", "rllib_config_to_dict", "ALGOS",
           "SHARED_POLICY"]

ALGOS = ("rllib-ppo", "rllib-marl")
#: The RLModule id of the one policy both UAVs share (``rllib-marl``).
SHARED_POLICY = "shared"


def _finite_positive(name: str, v: float) -> None:
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"{name} must be a finite number > 0; got {v!r}")


@dataclasses.dataclass(frozen=True)
class RLlibPPOConfig:
    """RLlib PPO hyper-parameters (new API stack; RLlib's names where they exist).

    Attributes:
        learning_rate: Adam step size.
        lr_schedule: ``"constant"`` or ``"linear"`` (to 0 at ``train.total_env_steps``).
        train_batch_size: env steps per training iteration (summed over env runners).
        minibatch_size: SGD minibatch (samples of the module).
        num_epochs: passes over each batch.
        gamma, gae_lambda: discount and GAE lambda.
        clip_param: PPO ratio clip.
        vf_clip_param: clip of the value loss (in the scaled reward's units).
        vf_loss_coeff, entropy_coeff: loss weights.
        use_kl_loss, kl_coeff, kl_target: RLlib's adaptive KL penalty.
        grad_clip: global gradient-norm clip (None: off).
        net_arch: hidden widths of the separate policy and value MLPs.
        activation: hidden activation.
        log_std_init: initial log standard deviation of the (state-independent) action
            noise; RLlib starts its free log std at 0, this sets it before training.
        reward_scale: the env reward is multiplied by this before learning (RLlib has no
            reward normalisation; returns of O(100) otherwise sit far outside the value
            clip). The advantages are standardised per batch, so the policy gradient does
            not depend on it.
    """

    learning_rate: float = 3e-4
    lr_schedule: Literal["constant", "linear"] = "constant"
    train_batch_size: int = 4096
    minibatch_size: int = 1024
    num_epochs: int = 10
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip_param: float = 0.2
    vf_clip_param: float = 10.0
    vf_loss_coeff: float = 0.5
    entropy_coeff: float = 0.0
    use_kl_loss: bool = False
    kl_coeff: float = 0.2
    kl_target: float = 0.01
    grad_clip: float | None = 0.5
    net_arch: tuple[int, ...] = (64, 64)
    activation: Literal["tanh", "relu"] = "tanh"
    log_std_init: float = -0.5
    reward_scale: float = 1.0

    def __post_init__(self) -> None:
        _finite_positive("ppo.learning_rate", self.learning_rate)
        for name in ("train_batch_size", "minibatch_size", "num_epochs"):
            if getattr(self, name) < 1:
                raise ValueError(f"ppo.{name} must be an integer >= 1; got {getattr(self, name)}")
        if self.minibatch_size > self.train_batch_size:
            raise ValueError(f"ppo.minibatch_size ({self.minibatch_size}) must be <= "
                             f"ppo.train_batch_size ({self.train_batch_size})")
        for name in ("gamma", "gae_lambda"):
            v = getattr(self, name)
            if not 0.0 < v <= 1.0:
                raise ValueError(f"ppo.{name} must be in (0, 1]; got {v}")
        for name in ("clip_param", "vf_clip_param", "reward_scale", "kl_target"):
            _finite_positive(f"ppo.{name}", getattr(self, name))
        for name in ("vf_loss_coeff", "entropy_coeff", "kl_coeff"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"ppo.{name} must be a finite number >= 0; got {v!r}")
        if self.grad_clip is not None:
            _finite_positive("ppo.grad_clip", self.grad_clip)
        if not self.net_arch or min(self.net_arch) < 1:
            raise ValueError(f"ppo.net_arch must be a non-empty list of layer widths >= 1; got "
                             f"{list(self.net_arch)}")
        if not math.isfinite(self.log_std_init):
            raise ValueError(f"ppo.log_std_init must be finite; got {self.log_std_init!r}")


@dataclasses.dataclass(frozen=True)
class RLlibTrainConfig:
    """Budget, parallelism, normalisation, evaluation and checkpointing.

    Attributes:
        total_env_steps: stop after this many sampled env steps.
        num_env_runners: sampling processes (0: sample in the driver).
        num_envs_per_env_runner: envs per runner (single agent: one native vector env of
            this many sub-envs; multi-agent: RLlib's synchronous vector of PettingZoo envs).
        seed: seeds RLlib (env runners, module initialisation).
        normalize_obs: RLlib's ``MeanStdFilter`` connector on the observations.
        clip_obs: that filter's clip (in standard deviations).
        eval_freq: env steps between closed-loop evaluations (0: only at the end).
        eval_scenario: scenario of the closed-loop evaluation.
        eval_seeds: seeds of the evaluation runs.
        checkpoint_freq: env steps between checkpoints (0: only at the end).
        torch_threads: torch intra-op threads of the learner (the env runners use 1).
    """

    total_env_steps: int = 500_000
    num_env_runners: int = 2
    num_envs_per_env_runner: int = 1
    seed: int = 0
    normalize_obs: bool = True
    clip_obs: float = 10.0
    eval_freq: int = 100_000
    eval_scenario: str = "hover"
    eval_seeds: tuple[int, ...] = (0,)
    checkpoint_freq: int = 200_000
    torch_threads: int = 1

    def __post_init__(self) -> None:
        if self.total_env_steps < 1:
            raise ValueError(f"train.total_env_steps must be >= 1; got {self.total_env_steps}")
        if self.num_env_runners < 0:
            raise ValueError(f"train.num_env_runners must be >= 0; got {self.num_env_runners}")
        for name in ("num_envs_per_env_runner", "torch_threads"):
            if getattr(self, name) < 1:
                raise ValueError(f"train.{name} must be >= 1; got {getattr(self, name)}")
        for name in ("eval_freq", "checkpoint_freq"):
            if getattr(self, name) < 0:
                raise ValueError(f"train.{name} must be >= 0; got {getattr(self, name)}")
        _finite_positive("train.clip_obs", self.clip_obs)
        if not self.eval_seeds:
            raise ValueError("train.eval_seeds must hold at least one seed")


@dataclasses.dataclass(frozen=True)
class RLlibConfig:
    """A whole RLlib training YAML."""

    algo: Literal["rllib-ppo", "rllib-marl"] = "rllib-marl"
    env: EnvConfig = dataclasses.field(default_factory=EnvConfig)
    ppo: RLlibPPOConfig = dataclasses.field(default_factory=RLlibPPOConfig)
    train: RLlibTrainConfig = dataclasses.field(default_factory=RLlibTrainConfig)
    notes: str = ""

    def __post_init__(self) -> None:
        if self.env.env_id != "SlungLoad-v0":
            raise ValueError(f"env.env_id must be 'SlungLoad-v0' for RLlib training; got "
                             f"{self.env.env_id!r}")
        if self.algo == "rllib-ppo" and self.env.action_mode != "thrust":
            raise ValueError("env.action_mode must be 'thrust' for algo rllib-ppo (the native "
                             f"vector env has no residual mode); got {self.env.action_mode!r}")

    @property
    def multi_agent(self) -> bool:
        return self.algo == "rllib-marl"

    def policy_config(self) -> TrainingConfig:
        """The SB3-style ``TrainingConfig`` that ``agents.policies.PolicyController`` reads
        (only its ``algo`` and ``env`` matter there: observation, action mapping, shield)."""
        return TrainingConfig(algo="marl" if self.multi_agent else "ppo", env=self.env)


def parse_rllib_config(data: Any) -> RLlibConfig:
    """An ``RLlibConfig`` from a mapping (a loaded YAML); ValueError names a bad key."""
    cfg = parse_dataclass(RLlibConfig, data or {}, "")
    validate_env_mappings(cfg.env)
    return cfg


def load_rllib_config(path: str | Path) -> RLlibConfig:
    """Parse an RLlib training YAML file (``FileNotFoundError`` / ``ValueError`` name it)."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"training config not found: {path}")
    try:
        return parse_rllib_config(read_yaml_file(path, "training config"))
    except ValueError as e:
        raise ValueError(f"{path}: {e}") from e


def rllib_config_to_dict(cfg: RLlibConfig) -> dict[str, Any]:
    """Plain (YAML-safe) dict of ``cfg``; ``parse_rllib_config`` inverts it."""
    return config_to_dict(cfg)  # type: ignore[arg-type]


def save_rllib_config(cfg: RLlibConfig, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(rllib_config_to_dict(cfg), sort_keys=False))
    return path
