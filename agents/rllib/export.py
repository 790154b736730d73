"""Exported RLlib policies: the deterministic actor in a small directory, run with numpy only.

An RLlib checkpoint holds the whole algorithm (learner, optimizer state, every runner's
connectors) and needs Ray to load. For evaluation only the actor matters, so
``export_policy`` writes::

    DIR/policy.npz     actor MLP weights (float32), activation, and the observation
                       normalisation of RLlib's MeanStdFilter per agent (mean, std, clip,
                       epsilon), format version
    DIR/config.yaml    the RLlib training config (env section: observation, action mapping,
                       shield)
    DIR/summary.json   training summary (curve, wall time), if the trainer wrote one

``ExportedPolicy.load(DIR)`` rebuilds the actor's deterministic action (the mean of RLlib's
diagonal Gaussian) exactly as the RLModule computes it: obs -> (obs - mean) / (std + eps),
clipped, cast to float32 -> hidden layers with the activation -> linear mean head.
It has the SB3-like ``predict`` that ``agents.policies.PolicyController`` calls, so
``scripts/evaluate.py --controller rllib:DIR`` needs neither Ray nor torch.
"""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path
from typing import Any

import numpy as np
from gymnasium import spaces

from agents.rllib.config import SHARED_POLICY, RLlibConfig, load_rllib_config, save_rllib_config
from agents.spaces import check_spaces
from slung_env.resources import pretrained_dir

__all__ = ["ExportedPolicy", "export_policy", "load_exported", "resolve_export_dir",
           "POLICY_FILE", "CONFIG_FILE", "SUMMARY_FILE", "FORMAT_VERSION"]

POLICY_FILE = "policy.npz"
CONFIG_FILE = "config.yaml"
SUMMARY_FILE = "summary.json"
FORMAT_VERSION = 1
_ACTIVATIONS = {"tanh": np.tanh, "relu": lambda x: np.maximum(x, 0.0)}


@dataclasses.dataclass(frozen=True)
class ExportedPolicy:
    """The deterministic actor of an RLlib PPO module.

    Attributes:
        weights, biases: per linear layer, (out, in) and (out,) float32; every layer but the
            last is followed by ``activation``.
        activation: ``"tanh"`` or ``"relu"``.
        obs_mean, obs_std: (A, obs_dim) float64 normalisation per agent row (A = 2 for a
            shared multi-agent policy: row k normalises agent ``uav_k``'s observation; 1 for
            single agent); None without normalisation.
        obs_clip: clip of the normalised observation (None: none).
        obs_epsilon: added to the std (RLlib's ``SMALL_NUMBER``).
    """

    weights: tuple[np.ndarray, ...]
    biases: tuple[np.ndarray, ...]
    activation: str
    obs_mean: np.ndarray | None
    obs_std: np.ndarray | None
    obs_clip: float | None
    obs_epsilon: float

    def __post_init__(self) -> None:
        if self.activation not in _ACTIVATIONS:
            raise ValueError(f"activation must be one of {sorted(_ACTIVATIONS)}; got "
                             f"{self.activation!r}")
        if len(self.weights) != len(self.biases) or not self.weights:
            raise ValueError("weights and biases must be non-empty and of equal length")

    @property
    def obs_dim(self) -> int:
        return int(self.weights[0].shape[1])

    @property
    def action_dim(self) -> int:
        return int(self.weights[-1].shape[0])

    @property
    def observation_space(self) -> spaces.Box:
        return spaces.Box(-np.inf, np.inf, (self.obs_dim,), np.float32)

    @property
    def action_space(self) -> spaces.Box:
        return spaces.Box(-1.0, 1.0, (self.action_dim,), np.float32)

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        """(A, obs_dim) or (obs_dim,) observations as the module saw them (float32)."""
        x = np.asarray(obs, dtype=np.float32)
        if self.obs_mean is None:
            return x
        rows = 1 if x.ndim == 1 else x.shape[0]
        if rows != self.obs_mean.shape[0]:
            raise ValueError(f"observation batch of {rows} row(s); this policy normalises "
                             f"{self.obs_mean.shape[0]} agent row(s)")
        mean = self.obs_mean[0] if x.ndim == 1 else self.obs_mean
        std = self.obs_std[0] if x.ndim == 1 else self.obs_std
        y = (x - mean) / (std + self.obs_epsilon)
        if self.obs_clip is not None:
            y = np.clip(y, -self.obs_clip, self.obs_clip)
        return y.astype(np.float32)

    def action_mean(self, obs: np.ndarray) -> np.ndarray:
        """The Gaussian's mean (unclipped) for raw observations, float32."""
        h = self.normalize(obs)
        act = _ACTIVATIONS[self.activation]
        last = len(self.weights) - 1
        for i, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            h = h @ w.T + b
            if i < last:
                h = act(h)
        return h.astype(np.float32)

    def predict(self, obs: np.ndarray, deterministic: bool = True) -> tuple[np.ndarray, None]:
        """SB3's ``predict`` signature: (action in the action bounds, None)."""
        if not deterministic:
            raise ValueError("an exported RLlib policy acts deterministically only")
        return np.clip(self.action_mean(obs), -1.0, 1.0), None

    # ------------------------------------------------------------------ files
    def save(self, path: str | Path) -> Path:
        path = Path(path)
        arrays: dict[str, Any] = {"format_version": FORMAT_VERSION,
                                  "activation": self.activation,
                                  "n_layers": len(self.weights),
                                  "obs_epsilon": self.obs_epsilon,
                                  "obs_clip": np.nan if self.obs_clip is None else self.obs_clip}
        for i, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            arrays[f"w{i}"], arrays[f"b{i}"] = w, b
        if self.obs_mean is not None:
            arrays["obs_mean"], arrays["obs_std"] = self.obs_mean, self.obs_std
        np.savez(path, **arrays)
        return path

    @classmethod
    def load(cls, path: str | Path) -> ExportedPolicy:
        """From ``policy.npz`` (a file or the directory holding it)."""
        path = Path(path)
        if path.is_dir():
            path = path / POLICY_FILE
        if not path.is_file():
            raise FileNotFoundError(f"no exported RLlib policy at {path}")
        with np.load(path) as d:
            version = int(d["format_version"])
            if version != FORMAT_VERSION:
                raise ValueError(f"{path}: format_version {version}; this code reads "
                                 f"{FORMAT_VERSION}")
            n = int(d["n_layers"])
            clip = float(d["obs_clip"])
            return cls(tuple(d[f"w{i}"] for i in range(n)), tuple(d[f"b{i}"] for i in range(n)),
                       str(d["activation"]),
                       d["obs_mean"] if "obs_mean" in d else None,
                       d["obs_std"] if "obs_std" in d else None,
                       None if np.isnan(clip) else clip, float(d["obs_epsilon"]))


# --------------------------------------------------------------------------- from RLlib
def _ordered_linear(state: dict[str, Any], prefix: str) -> list[tuple[np.ndarray, np.ndarray]]:
    """The Linear layers ``PREFIX<i>.weight/bias`` of a TorchMLP state dict, by index."""
    pat = re.compile(re.escape(prefix) + r"(\d+)\.weight$")
    idx = sorted(int(m.group(1)) for k in state if (m := pat.match(k)))
    return [(np.asarray(state[f"{prefix}{i}.weight"], dtype=np.float32),
             np.asarray(state[f"{prefix}{i}.bias"], dtype=np.float32)) for i in idx]


def actor_from_state_dict(state: dict[str, Any], activation: str,
                          obs_mean: np.ndarray | None = None, obs_std: np.ndarray | None = None,
                          obs_clip: float | None = None, obs_epsilon: float = 1e-8
                          ) -> ExportedPolicy:
    """An ``ExportedPolicy`` from the state dict of RLlib's default PPO torch module
    (separate actor encoder, a free-log-std mean head without hidden layers).

    Raises:
        ValueError: a module layout this exporter does not know (shared encoder, a head
            with hidden layers).
    """
    state = {k: (v.detach().cpu().numpy() if hasattr(v, "detach") else v)
             for k, v in state.items()}
    enc = _ordered_linear(state, "encoder.actor_encoder.net.mlp.")
    head = _ordered_linear(state, "pi.net.mlp.")
    if not enc or len(head) != 1 or "pi.log_std" not in state:
        raise ValueError("expected RLlib's default PPO module with vf_share_layers=False, "
                         "free_log_std=True and no head hidden layers; got state keys "
                         f"{sorted(state)}")
    layers = enc + head
    return ExportedPolicy(tuple(w for w, _ in layers), tuple(b for _, b in layers), activation,
                          obs_mean, obs_std, obs_clip, obs_epsilon)


def _filter_stats(env_runner: Any, agent_ids: tuple[Any, ...]) -> tuple[Any, Any, Any]:
    """(mean, std, clip) of the env runner's MeanStdFilter for ``agent_ids`` (rows)."""
    from ray.rllib.connectors.env_to_module import MeanStdFilter
    filters = [c for c in env_runner._env_to_module.connectors if isinstance(c, MeanStdFilter)]
    if not filters:
        return None, None, None
    f = filters[0]
    if f._filters is None:
        f._init_new_filters()
    by_agent = f._filters
    keys = list(by_agent) if agent_ids == (None,) else list(agent_ids)
    mean = np.stack([np.asarray(by_agent[k].running_stats.mean, np.float64) for k in keys])
    std = np.stack([np.asarray(by_agent[k].running_stats.std, np.float64) for k in keys])
    return mean, std, f.clip_by_value


def export_from_algorithm(algo: Any, cfg: RLlibConfig) -> ExportedPolicy:
    """The actor of ``algo``'s (local env runner's) module and its observation filter."""
    from ray.rllib.utils.filter import SMALL_NUMBER

    runner = algo.env_runner
    module = runner.module[SHARED_POLICY] if cfg.multi_agent else runner.module
    agent_ids: tuple[Any, ...] = ("uav_0", "uav_1") if cfg.multi_agent else (None,)
    mean, std, clip = (_filter_stats(runner, agent_ids) if cfg.train.normalize_obs
                       else (None, None, None))
    return actor_from_state_dict(module.state_dict(), cfg.ppo.activation, mean, std, clip,
                                 float(SMALL_NUMBER))


def export_policy(algo: Any, cfg: RLlibConfig, out_dir: str | Path,
                  summary: dict[str, Any] | None = None) -> Path:
    """Write ``policy.npz``, ``config.yaml`` (and ``summary.json``) to ``out_dir``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    export_from_algorithm(algo, cfg).save(out / POLICY_FILE)
    save_rllib_config(cfg, out / CONFIG_FILE)
    if summary is not None:
        (out / SUMMARY_FILE).write_text(json.dumps(summary, indent=1))
    return out


# --------------------------------------------------------------------------- loading
def resolve_export_dir(path: str | Path) -> Path:
    """``path``, or the shipped policy directory it names (a bare name, not a dir here)."""
    p = Path(path)
    if p.is_dir() or len(p.parts) != 1:
        return p
    shipped = pretrained_dir() / p.name
    return shipped if shipped.is_dir() else p


def load_exported(path: str | Path) -> tuple[ExportedPolicy, RLlibConfig]:
    """(policy, training config) of an exported directory (or a shipped policy's name).

    Raises:
        FileNotFoundError: the directory, ``policy.npz`` or ``config.yaml`` is missing.
        ValueError: the policy's spaces do not fit the config's env.
    """
    d = resolve_export_dir(path)
    if not (d / POLICY_FILE).is_file():
        raise FileNotFoundError(f"no exported RLlib policy at {d} (expected {d / POLICY_FILE}; "
                                "train one with scripts/train_rllib.py, which writes OUT/policy)")
    if not (d / CONFIG_FILE).is_file():
        raise FileNotFoundError(f"the exported policy {d} has no {CONFIG_FILE}; it is needed "
                                "to map actions to thrust")
    policy = ExportedPolicy.load(d / POLICY_FILE)
    cfg = load_rllib_config(d / CONFIG_FILE)
    check_spaces(policy, "marl" if cfg.multi_agent else "ppo", str(d))
    return policy, cfg
