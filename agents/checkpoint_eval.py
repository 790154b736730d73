"""A policy's tracking error on its own training distribution (never a scripted scenario).

``fly`` flies ``episodes`` episodes of the env a training config builds (its tracking
references and domain randomisation, shielded as it trains; env seeds ``seed0 ..
seed0 + episodes - 1``) with a policy and reports the RMS of the true payload position
error (``info["position_error_m"]``, m). ``load_checkpoint`` turns a saved model or a
training checkpoint into the ``policy(obs) -> action`` it takes. This is what checkpoints
are chosen on; the held-out scenarios are flown by ``slung_env.evaluation`` instead.
"""

from __future__ import annotations

import dataclasses
import pickle
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np

import slung_env  # noqa: F401  (registers the envs)
from agents.common import artefact_paths
from agents.config import TrainingConfig
from agents.policies import ObsNormalizer, numpy_actor
from slung_env.envs.multi_agent import parallel_env
from slung_env.envs.tracking_multi_agent import tracking_parallel_env
from slung_env.wrappers import SafetyProjection

__all__ = ["Policy", "fly", "load_checkpoint", "training_env"]

#: ``obs -> action``: single agent (n,) -> (6,); per vehicle (2, n) -> (2, 3).
Policy = Callable[[np.ndarray], np.ndarray]


def training_env(cfg: TrainingConfig) -> Any:
    """The env ``cfg`` trains on (Gymnasium, or PettingZoo for ``algo: marl``), shielded
    when ``cfg.env.shield``."""
    kwargs = cfg.env.env_kwargs()
    if cfg.algo == "marl":
        make = tracking_parallel_env if cfg.env.env_id == "SlungLoad-v1" else parallel_env
        env = make(**kwargs)
    else:
        env = gymnasium.make(cfg.env.env_id, **kwargs)
    return SafetyProjection(env, cfg.env.projection_config()) if cfg.env.shield else env


def fly(cfg: TrainingConfig, policy: Policy | None, episodes: int, seed0: int,
        expert: bool = False) -> dict[str, Any]:
    """Fly ``policy`` (None: the zero action) on ``episodes`` draws of ``cfg``'s env.

    ``algo: marl``: ``policy`` maps the stacked (2, n) per-agent observations to (2, 3)
    actions, one per vehicle. ``expert`` (single agent): fly the env's expert instead
    (``info["expert_action"]``).

    Returns:
        ``{"rmse_m": RMS over all steps of all episodes (m), "episode_rmse_m": per episode
        (m), "crashes": episodes that terminated}``.
    """
    marl = cfg.algo == "marl"
    if expert:
        cfg = dataclasses.replace(cfg, env=dataclasses.replace(cfg.env, expert=True))
    env = training_env(cfg)
    sq, per_ep, crashes = [], [], 0
    for k in range(episodes):
        obs, info = env.reset(seed=seed0 + k)
        errs, done = [], False
        while not done:
            if marl:
                agents = list(obs)
                if policy is None:
                    acts = {a: np.zeros(3, np.float32) for a in agents}
                else:
                    out = policy(np.stack([obs[a] for a in agents]))
                    acts = dict(zip(agents, np.asarray(out).reshape(len(agents), 3), strict=True))
                obs, _, terms, truncs, infos = env.step(acts)
                info = infos[agents[0]]
                term, trunc = any(terms.values()), any(truncs.values())
            else:
                a = (info["expert_action"] if expert
                     else np.zeros(env.action_space.shape, np.float32) if policy is None
                     else policy(obs))
                obs, _, term, trunc, info = env.step(a)
            errs.append(info["position_error_m"])
            done = term or trunc
        crashes += int(term)
        e = np.square(errs)
        sq.append(e)
        per_ep.append(round(float(np.sqrt(e.mean())), 4))
    env.close()
    return {"rmse_m": round(float(np.sqrt(np.concatenate(sq).mean())), 4),
            "episode_rmse_m": per_ep, "crashes": crashes}


def load_checkpoint(path: Path, vecnorm: Path | None = None) -> Policy:
    """The deterministic policy saved at ``path`` (a model or checkpoint ``.zip``).

    Observations are normalised with the ``vecnorm`` VecNormalize pickle when it exists,
    else with the ``MODEL_obs_norm.npz`` beside the model (all a shipped policy keeps). The
    actor runs as a saved policy's controller runs it (``agents.policies.numpy_actor``),
    so a privileged-critic model, whose normalisation also covers the critic's privileged
    entries, acts on the observation alone.

    Raises:
        ImportError: stable-baselines3 / torch are not installed (the ``train`` extra).
    """
    import torch
    from stable_baselines3 import PPO
    torch.set_num_threads(1)  # one small MLP per step: more threads only contend
    model = PPO.load(path, device="cpu")
    norm = None
    npz = artefact_paths(path)["obs_norm"]
    if vecnorm is not None and vecnorm.is_file():
        with open(vecnorm, "rb") as f:
            norm = ObsNormalizer.from_vecnormalize(pickle.load(f))
    elif npz.is_file():
        norm = ObsNormalizer.load(npz)

    actor = numpy_actor(model, norm, "ppo")
    if actor is not None:
        return actor

    def policy(obs: np.ndarray) -> np.ndarray:
        return model.predict(norm(obs) if norm is not None else obs, deterministic=True)[0]
    return policy
