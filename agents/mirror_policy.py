"""A single-agent SB3 policy, mirror-equivariant by construction (``ppo.mirror_equivariant``).

The system is symmetric under the reflection ``x -> -x`` that swaps the two vehicles
(``slung_env.envs.observation.mirror_permutation``: UAV 1's view of a state is
``P o = o[perm] * sign``, its action in that frame ``M a``, ``M = diag(-1, 1, 1)``). The
actor here is one per-vehicle network ``f`` (observation -> 3 actions) applied to both
views:

    a(o) = [f(o), M f(P o)]                                  (6,) world frame

so ``a(P o) = [M a_1(o), M a_0(o)]``: the mirrored state gets the mirrored, swapped command,
whatever the weights. It is the joint action of the shared per-vehicle policy
(``agents.policies.joint_action(kind="marl")``) as one Gymnasium policy with 6 actions: it
trains, saves, loads and evaluates as ``ppo:PATH``. The critic is a plain MLP.

The mirror acts on the *normalised* observation, which commutes with the mirror only when the
normalisation statistics are mirror-symmetric (``m = P m``, ``var = |P| var``);
``agents.imitation`` sets them from the data pooled with its mirror image for such a
policy. Under statistics updated online by ``VecNormalize`` (PPO) the symmetry is approximate.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from stable_baselines3.common.policies import ActorCriticPolicy
from torch import nn

from agents.policies import mirror_of
from slung_env.envs.multi_agent import MIRROR_ACTION

__all__ = ["MirrorEquivariantPolicy", "MirrorExtractor", "MirrorHead", "symmetric_statistics",
           "mlp"]


def mlp(n_in: int, widths: list[int], activation: type[nn.Module]) -> nn.Sequential:
    layers: list[nn.Module] = []
    for w in widths:
        layers += [nn.Linear(n_in, w), activation()]
        n_in = w
    return nn.Sequential(*layers)


class MirrorExtractor(nn.Module):
    """SB3 ``MlpExtractor`` stand-in: the actor latent is ``[g(x), g(P x)]`` (B, 2 w).

    Args:
        feature_dim: input size (the observation, or with ``actor_dim`` the observation
            and the critic's privileged entries after it).
        pi, vf: hidden widths of the shared per-vehicle trunk ``g`` and of the critic.
        activation: activation module class.
        actor_dim: n, the observation's size, the actor's input (its mirror is looked up
            by size; default ``feature_dim``); the critic reads all ``feature_dim``.
    """

    def __init__(self, feature_dim: int, pi: list[int], vf: list[int],
                 activation: type[nn.Module], actor_dim: int | None = None) -> None:
        super().__init__()
        n = feature_dim if actor_dim is None else int(actor_dim)
        self.actor_obs_dim = n
        perm, sign = mirror_of(n)
        self.register_buffer("perm", torch.as_tensor(perm, dtype=torch.long))
        self.register_buffer("sign", torch.as_tensor(sign, dtype=torch.float32))
        self.policy_net = mlp(n, pi, activation)
        self.value_net = mlp(feature_dim, vf, activation)
        self.latent_dim_pi = 2 * (pi[-1] if pi else n)
        self.latent_dim_vf = vf[-1] if vf else feature_dim

    def forward(self, features: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return self.forward_actor(features), self.forward_critic(features)

    def forward_actor(self, features: torch.Tensor) -> torch.Tensor:
        own = features[:, :self.actor_obs_dim]
        mirrored = own[:, self.perm] * self.sign
        return torch.cat([self.policy_net(own), self.policy_net(mirrored)], dim=1)

    def forward_critic(self, features: torch.Tensor) -> torch.Tensor:
        return self.value_net(features)


class MirrorHead(nn.Module):
    """(B, 2 w) latent ``[l0, l1]`` -> (B, 6) action mean ``[W l0 + b, M (W l1 + b)]``."""

    def __init__(self, width: int) -> None:
        super().__init__()
        self.linear = nn.Linear(width, 3)
        self.register_buffer("mirror", torch.as_tensor(MIRROR_ACTION, dtype=torch.float32))

    @property
    def weight(self) -> torch.Tensor:  # what ``ppo.zero_init_action`` zeroes
        return self.linear.weight

    @property
    def bias(self) -> torch.Tensor:
        return self.linear.bias

    def forward(self, latent: torch.Tensor) -> torch.Tensor:
        own, other = latent.chunk(2, dim=1)
        return torch.cat([self.linear(own), self.linear(other) * self.mirror], dim=1)


class MirrorEquivariantPolicy(ActorCriticPolicy):
    """``ActorCriticPolicy`` whose action mean is ``[f(o), M f(P o)]`` (module docstring).

    Takes SB3's ``net_arch={"pi": [...], "vf": [...]}``; the action space must be (6,).
    """

    def __init__(self, observation_space: Any, action_space: Any, *args: Any,
                 **kwargs: Any) -> None:
        if action_space.shape != (6,):
            raise ValueError("MirrorEquivariantPolicy needs the 6-action joint command; got "
                             f"action space {action_space} (the rate-in-action interface "
                             "has no per-vehicle split here)")
        super().__init__(observation_space, action_space, *args, **kwargs)

    def _build_mlp_extractor(self) -> None:
        self.mlp_extractor = MirrorExtractor(self.features_dim, list(self.net_arch["pi"]),
                                             list(self.net_arch["vf"]), self.activation_fn)

    def _build(self, lr_schedule: Any) -> None:
        super()._build(lr_schedule)
        self.action_net = MirrorHead(self.mlp_extractor.latent_dim_pi // 2)
        if self.ortho_init:  # SB3's small output gain for the action mean
            self.action_net.apply(lambda m: self.init_weights(m, gain=0.01))
        # the optimiser SB3 built holds the replaced head's parameters
        self.optimizer = self.optimizer_class(self.parameters(), lr=lr_schedule(1),
                                              **self.optimizer_kwargs)


def symmetric_statistics(obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-entry mean and variance (float64, (n,)) of (N, n) observations pooled with their
    mirror images: the statistics under which normalising commutes with the mirror."""
    perm, sign = mirror_of(obs.shape[-1])
    x = np.asarray(obs, dtype=np.float64)
    mean, square = x.mean(axis=0), np.square(x).mean(axis=0)
    mean = 0.5 * (mean + mean[perm] * sign)
    return mean, 0.5 * (square + square[perm]) - np.square(mean)
