"""Asymmetric actor-critic for SB3 PPO: the critic sees the privileged state, the actor not.

``PrivilegedCritic`` (an SB3 ``VecEnvWrapper``) appends each sub-env's privileged state
(``slung_env.envs.privileged``: true payload mass, cable lengths, rotor efficiencies, wind
and gust, episode progress; 12 entries) to its observation, so the rollout buffer and
``VecNormalize`` hold ``[o, s]`` (n + 12,). ``AsymmetricPolicy`` is an ``ActorCriticPolicy``
whose actor reads the first ``actor_obs_dim`` = n entries only and whose critic reads all of
them; with ``mirror=True`` the actor is the mirror-equivariant per-vehicle network of
``agents.mirror_policy`` on the same first n entries. A saved policy therefore flies on the
env's observation alone (``agents.numpy_actor`` takes the actor's first n normalisation
entries; the privileged state is never needed after training).

A finished episode's ``terminal_observation`` (what PPO bootstraps a time-limit end from)
gets the privileged row of the step before it: the sub-env has already drawn its next
episode when the wrapper sees the step. The episode constants are exact there; the gust is
one step old and the progress one step short.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from gymnasium import spaces
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper
from torch import nn

from agents.mirror_policy import MirrorExtractor, MirrorHead, mlp
from slung_env.envs.privileged import PRIVILEGED_SIZE

__all__ = ["PrivilegedCritic", "AsymmetricExtractor", "AsymmetricPolicy", "actor_obs_dim",
           "find_attr"]


def find_attr(venv: Any, name: str) -> Any:
    """The first object down a chain of vec-env wrappers (``.venv``, ``.base``) that has
    attribute ``name`` (e.g. the native vector env's ``privileged_state``), or None."""
    seen = set()
    while venv is not None and id(venv) not in seen:
        seen.add(id(venv))
        if hasattr(type(venv), name) or name in getattr(venv, "__dict__", {}):
            return venv
        # the instance's own links only: SB3 wrappers forward unknown attributes downwards
        links = getattr(venv, "__dict__", {})
        venv = links.get("venv") or links.get("env") or links.get("base")
    return None


class PrivilegedCritic(VecEnvWrapper):
    """Append each sub-env's ``privileged_state()`` to its observation (module docstring).

    Args:
        venv: an SB3 vec env over the tracking task: the native one (``SB3VecEnv``, whose
            vector env has ``privileged_state()`` for all N), or one whose sub-envs have it
            (``env_method``).

    Raises:
        TypeError: nothing below ``venv`` provides a privileged state.
    """

    def __init__(self, venv: VecEnv) -> None:
        n_obs = venv.observation_space.shape[0]
        space = spaces.Box(-np.inf, np.inf, (n_obs + PRIVILEGED_SIZE,), np.float32)
        super().__init__(venv, observation_space=space)
        self.actor_obs_dim = n_obs
        self._batched = find_attr(venv, "privileged_state")
        if self._batched is None and not hasattr(venv, "env_method"):
            raise TypeError("PrivilegedCritic needs a tracking-task vec env with a "
                            f"privileged_state(); got {type(venv).__name__}")
        self._last = np.zeros((venv.num_envs, PRIVILEGED_SIZE), np.float32)

    def _privileged(self) -> np.ndarray:
        if self._batched is not None:
            return np.asarray(self._batched.privileged_state(), dtype=np.float32)
        return np.stack(self.venv.env_method("privileged_state")).astype(np.float32)

    def reset(self) -> np.ndarray:
        obs = self.venv.reset()
        self._last = self._privileged().copy()
        return np.concatenate([obs, self._last], axis=1)

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        obs, rewards, dones, infos = self.venv.step_wait()
        for k in np.flatnonzero(dones):
            terminal = infos[k].get("terminal_observation")
            if terminal is not None:
                infos[k]["terminal_observation"] = np.concatenate([terminal, self._last[k]])
        self._last = self._privileged().copy()
        return np.concatenate([obs, self._last], axis=1), rewards, dones, infos


class AsymmetricExtractor(nn.Module):
    """SB3 ``MlpExtractor`` stand-in: actor on ``features[:, :n]``, critic on all features.

    Args:
        feature_dim: the full input size (observation + privileged state).
        actor_obs_dim: n, the observation's size.
        pi, vf: hidden widths of the actor and the critic.
        activation: activation module class.
    """

    def __init__(self, feature_dim: int, actor_obs_dim: int, pi: list[int], vf: list[int],
                 activation: type[nn.Module]) -> None:
        super().__init__()
        self.actor_obs_dim = int(actor_obs_dim)
        self.policy_net = mlp(self.actor_obs_dim, pi, activation)
        self.value_net = mlp(feature_dim, vf, activation)
        self.latent_dim_pi = pi[-1] if pi else self.actor_obs_dim
        self.latent_dim_vf = vf[-1] if vf else feature_dim

    def forward(self, features: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return self.forward_actor(features), self.forward_critic(features)

    def forward_actor(self, features: torch.Tensor) -> torch.Tensor:
        return self.policy_net(features[:, :self.actor_obs_dim])

    def forward_critic(self, features: torch.Tensor) -> torch.Tensor:
        return self.value_net(features)


class AsymmetricPolicy(ActorCriticPolicy):
    """``ActorCriticPolicy`` with the actor on the first ``actor_obs_dim`` inputs.

    Args:
        actor_obs_dim: n, the env observation's size (the rest is the critic's).
        mirror: the actor is ``agents.mirror_policy``'s mirror-equivariant per-vehicle
            network (6 actions) on those n entries.
        *args, **kwargs: ``ActorCriticPolicy``'s (``net_arch={"pi": [...], "vf": [...]}``).
    """

    def __init__(self, observation_space: Any, action_space: Any, *args: Any,
                 actor_obs_dim: int, mirror: bool = False, **kwargs: Any) -> None:
        n = int(actor_obs_dim)
        if not 0 < n < observation_space.shape[0]:
            raise ValueError(f"actor_obs_dim must be in [1, {observation_space.shape[0] - 1}] "
                             f"(observation plus privileged state); got {actor_obs_dim!r}")
        if mirror and action_space.shape != (6,):
            raise ValueError("AsymmetricPolicy(mirror=True) needs the 6-action joint command; "
                             f"got action space {action_space}")
        self.actor_obs_dim, self.mirror = n, bool(mirror)
        super().__init__(observation_space, action_space, *args, **kwargs)

    def _build_mlp_extractor(self) -> None:
        pi, vf = list(self.net_arch["pi"]), list(self.net_arch["vf"])
        if self.mirror:
            self.mlp_extractor = MirrorExtractor(self.features_dim, pi, vf, self.activation_fn,
                                                 actor_dim=self.actor_obs_dim)
        else:
            self.mlp_extractor = AsymmetricExtractor(self.features_dim, self.actor_obs_dim,
                                                     pi, vf, self.activation_fn)

    def _build(self, lr_schedule: Any) -> None:
        super()._build(lr_schedule)
        if not self.mirror:
            return
        self.action_net = MirrorHead(self.mlp_extractor.latent_dim_pi // 2)
        if self.ortho_init:  # SB3's small output gain for the action mean
            self.action_net.apply(lambda m: self.init_weights(m, gain=0.01))
        self.optimizer = self.optimizer_class(self.parameters(), lr=lr_schedule(1),
                                              **self.optimizer_kwargs)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(actor_obs_dim=self.actor_obs_dim, mirror=self.mirror)
        return data


def actor_obs_dim(model: Any) -> int:
    """The observation size the actor of an SB3 ``model`` reads (its policy's
    ``actor_obs_dim``, else the whole observation space)."""
    n = getattr(getattr(model, "policy", None), "actor_obs_dim", None)
    return int(n) if n is not None else int(model.observation_space.shape[0])
