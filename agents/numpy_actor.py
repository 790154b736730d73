"""A saved policy's deterministic actor without torch: one observation in, the action out.

SB3's ``predict`` on one observation costs ~0.4 ms (tensor conversion, the distribution
object, the mode switch) and a direct torch forward pass of a [64, 64] MLP ~0.13 ms
(measured on this 2-core machine), nearly all of it per-call overhead. ``NumpyActor``
copies the actor's weights once (``from_sb3``, ``from_exported``) and computes, per
control cycle, in one compiled call (matrix-vector products through BLAS):

    x = clip((o - mean) / scale, +-clip)            float32 (the training normalisation)
    a = clip(W_L act(... act(W_1 x + b_1) ...) + b_L, -1, 1)

with the mirrored views of the shared per-vehicle policies:

- ``views="single"``: an SB3 ``MlpPolicy`` (``ppo:``): ``a = pi(norm(o))`` (6 or 12).
- ``views="mirror"``: the mirror-equivariant actor (``agents.mirror_policy``):
  ``a = [f(x), M f(P x)]`` with ``x = norm(o)``, ``P`` and ``M`` the network's own buffers.
- ``views="agents"``: a shared MARL policy (``marl:``, SB3 or an RLlib export): both
  agents' views ``[o, P o]`` normalised (per agent row for RLlib) and acted on,
  ``a = [pi(o), M pi(P o)]``.

It equals the torch (or exported) actor's deterministic action to float32 rounding (tested
to 1e-6 per shipped policy, ``tests/agents/test_numpy_actor.py``); the weights are a copy,
so a model trained further needs a new actor.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
from numba import njit

from slung_env.envs.multi_agent import MIRROR_ACTION

__all__ = ["NumpyActor", "ACTIVATIONS", "VIEWS"]

#: Activations the actor knows (after every layer but the last).
ACTIVATIONS = ("tanh", "relu")
#: How the observation becomes the actor's rows (module docstring).
VIEWS = ("single", "mirror", "agents")


@dataclasses.dataclass(frozen=True)
class NumpyActor:
    """The deterministic actor of a policy (module docstring).

    Attributes:
        weights: per linear layer, (out, in) float32 (torch's ``Linear.weight``).
        biases: per linear layer, (out,) float32.
        activation: ``"tanh"`` or ``"relu"``, after every layer but the last.
        views: ``"single"``, ``"mirror"`` or ``"agents"``.
        obs_mean, obs_scale: (n,) or (rows, n) float64: ``x = (o - mean) / scale`` (None:
            no normalisation).
        obs_clip: clip of the normalised observation (None: none).
        perm, sign: (n,) the mirror of the observation layout (``views`` other than
            ``"single"``): the other vehicle's view of ``x`` is ``x[perm] * sign``.
    """

    weights: tuple[np.ndarray, ...]
    biases: tuple[np.ndarray, ...]
    activation: str
    views: str = "single"
    obs_mean: np.ndarray | None = None
    obs_scale: np.ndarray | None = None
    obs_clip: float | None = None
    perm: np.ndarray | None = None
    sign: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.activation not in ACTIVATIONS:
            raise ValueError(f"activation must be one of {sorted(ACTIVATIONS)}; got "
                             f"{self.activation!r}")
        if self.views not in VIEWS:
            raise ValueError(f"views must be one of {VIEWS}; got {self.views!r}")
        if len(self.weights) != len(self.biases) or not self.weights:
            raise ValueError("weights and biases must be non-empty and of equal length")
        if self.views != "single" and (self.perm is None or self.sign is None):
            raise ValueError(f"views {self.views!r} needs the mirror (perm, sign)")
        n = self.obs_dim
        mean = np.zeros((1, n)) if self.obs_mean is None else np.atleast_2d(self.obs_mean)
        scale = np.ones((1, n)) if self.obs_scale is None else np.atleast_2d(self.obs_scale)
        single = self.views == "single"
        perm = np.arange(n) if single else np.asarray(self.perm, dtype=np.int64)
        sign = np.ones(n, np.float32) if single else np.asarray(self.sign, dtype=np.float32)
        size = self.weights[-1].shape[0] * (1 if single else 2)
        # the kernel's arguments, packed once (a frozen dataclass: set through object)
        object.__setattr__(self, "_kernel_args", (
            VIEWS.index(self.views), perm, sign, np.ascontiguousarray(mean, dtype=np.float64),
            np.ascontiguousarray(scale, dtype=np.float64),
            np.inf if self.obs_clip is None else float(self.obs_clip),
            tuple(np.ascontiguousarray(w, dtype=np.float32) for w in self.weights),
            tuple(np.ascontiguousarray(b, dtype=np.float32) for b in self.biases),
            self.activation == "relu", MIRROR_ACTION.astype(np.float64), size))
        self(np.zeros(n, np.float32))  # loads the compiled kernel now, not in a control cycle

    @property
    def obs_dim(self) -> int:
        return int(self.weights[0].shape[1])

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """(A,) float64 action in [-1, 1] for the (n,) observation (A = 6, or 12 for a
        single policy with the rate in its action)."""
        k = self._kernel_args
        out = np.empty(k[-1])
        _act(np.asarray(obs, dtype=np.float32), *k[:-1], out)
        return out

    def vehicle_actors(self) -> tuple[NumpyActor, NumpyActor]:
        """Decentralised execution of a ``"mirror"`` actor: one ``"single"`` actor per
        vehicle on that vehicle's own observation (its PettingZoo observation, in its own
        frame: ``o`` for ``uav_0``, ``P o`` for ``uav_1``), returning its 3 actions in that
        frame. Both share the network; ``uav_1``'s normalisation is the mirror image of
        ``uav_0``'s (``mean_1 = P mean``, ``scale_1 = |P| scale``), which gives the joint
        actor's action exactly: the mirror is a signed permutation, and it commutes with the
        normalisation and the clip.

        Raises:
            ValueError: the actor's views are not ``"mirror"``.
        """
        if self.views != "mirror":
            raise ValueError(f"vehicle_actors needs a mirror-equivariant actor; got views "
                             f"{self.views!r}")
        n = self.obs_dim
        mean = np.zeros(n) if self.obs_mean is None else np.asarray(self.obs_mean).reshape(n)
        scale = np.ones(n) if self.obs_scale is None else np.asarray(self.obs_scale).reshape(n)
        perm, sign = np.asarray(self.perm), np.asarray(self.sign, dtype=np.float64)
        rows = ((mean, scale), (mean[perm] * sign, scale[perm]))
        return tuple(NumpyActor(self.weights, self.biases, self.activation, "single", m, sc,
                                self.obs_clip) for m, sc in rows)

    # ------------------------------------------------------------------ builders
    @classmethod
    def from_exported(cls, policy: Any, agents: bool,
                      mirror: tuple[np.ndarray, np.ndarray] | None = None) -> NumpyActor:
        """The actor of an exported RLlib policy (``agents.rllib.export.ExportedPolicy``);
        ``agents``: a shared multi-agent policy, acting on both views (needs ``mirror``)."""
        scale = None if policy.obs_std is None else policy.obs_std + policy.obs_epsilon
        mean = policy.obs_mean
        if mean is not None and not agents:
            mean, scale = mean[0], scale[0]
        perm, sign = mirror if mirror is not None else (None, None)
        return cls(tuple(np.asarray(w, dtype=np.float32) for w in policy.weights),
                   tuple(np.asarray(b, dtype=np.float32) for b in policy.biases),
                   policy.activation, "agents" if agents else "single", mean, scale,
                   policy.obs_clip, perm, sign)

    @classmethod
    def from_sb3(cls, model: Any, normalizer: Any = None, agents: bool = False,
                 mirror: tuple[np.ndarray, np.ndarray] | None = None) -> NumpyActor | None:
        """The actor of an SB3 PPO ``model`` with its ``ObsNormalizer`` (or None), or None
        if its policy is not one this class computes (a features extractor other than
        flattening, a squashed or non-Gaussian action distribution, a layer other than
        ``Linear`` / ``Tanh`` / ``ReLU``): the caller then keeps ``model.predict``.

        Args:
            model: the SB3 model (``model.policy`` an ``ActorCriticPolicy``, plain or
                mirror-equivariant).
            normalizer: the observation normalisation (``agents.policies.ObsNormalizer``).
            agents: a shared per-vehicle policy (``marl:``), acting on both views.
            mirror: (perm, sign) of the observation layout, needed with ``agents``.
        """
        from stable_baselines3.common.distributions import DiagGaussianDistribution
        from stable_baselines3.common.torch_layers import FlattenExtractor, MlpExtractor
        from torch import nn

        policy = model.policy
        if (not isinstance(policy.pi_features_extractor, FlattenExtractor)
                or not isinstance(policy.action_dist, DiagGaussianDistribution)
                or getattr(policy, "squash_output", False) or getattr(policy, "use_sde", False)):
            return None
        extractor, head = policy.mlp_extractor, policy.action_net
        views = "agents" if agents else "single"
        # a plain MLP actor, or the asymmetric one (``agents.asymmetric``) on the first
        # ``actor_obs_dim`` inputs
        plain = isinstance(extractor, MlpExtractor) or (
            hasattr(extractor, "actor_obs_dim") and not hasattr(extractor, "perm"))
        if plain and isinstance(head, nn.Linear):
            trunk = extractor.policy_net
        elif (not agents and isinstance(getattr(head, "linear", None), nn.Linear)
              and hasattr(head, "mirror") and hasattr(extractor, "perm")):
            # the mirror-equivariant actor: its trunk on both views, its head per vehicle
            trunk, head, views = extractor.policy_net, head.linear, "mirror"
            mirror = (extractor.perm.cpu().numpy(), extractor.sign.cpu().numpy())
            if not np.array_equal(head_mirror := np.asarray(
                    policy.action_net.mirror.cpu().numpy(), dtype=float), MIRROR_ACTION):
                raise ValueError(f"the mirror head's action mirror {head_mirror} is not "
                                 f"MIRROR_ACTION {MIRROR_ACTION}")
        else:
            return None
        layers = list(trunk) + [head]
        linears = [m for m in layers if isinstance(m, nn.Linear)]
        acts = {type(m) for m in layers if not isinstance(m, nn.Linear)}
        names = {nn.Tanh: "tanh", nn.ReLU: "relu"}
        if len(acts) > 1 or not acts <= set(names) or len(layers) != 2 * len(linears) - 1 \
                or any(isinstance(m, nn.Linear) != (i % 2 == 0) for i, m in enumerate(layers)):
            return None
        activation = names[acts.pop()] if acts else "tanh"
        mean = scale = clip = None
        if normalizer is not None:  # an asymmetric actor reads the first n entries
            n_in = linears[0].in_features
            mean = np.asarray(normalizer.mean, dtype=np.float64)[:n_in]
            scale = np.sqrt(np.asarray(normalizer.var)[:n_in] + normalizer.epsilon)
            clip = float(normalizer.clip_obs)
        perm, sign = mirror if mirror is not None else (None, None)
        return cls(tuple(np.ascontiguousarray(m.weight.detach().cpu().numpy(), dtype=np.float32)
                         for m in linears),
                   tuple(m.bias.detach().cpu().numpy().astype(np.float32) for m in linears),
                   activation, views, mean, scale, clip, perm, sign)


@njit(cache=True)
def _act(obs, views, perm, sign, mean, scale, clip, weights, biases, relu, mirror_action,
         out):  # pragma: no cover - numba
    """``NumpyActor.__call__`` in one compiled call (one call instead of ~15 small numpy
    calls: their overhead, not the arithmetic, is most of a small network's time).

    Args:
        obs: (n,) float32 observation; views: index in ``VIEWS``; perm, sign: (n,) mirror.
        mean, scale: (1 or 2, n) float64 normalisation (a row per agent view, or one);
        clip: normalised-observation clip (inf: none); weights, biases: per layer (out,
        in) / (out,) float32; relu: ReLU (else tanh); mirror_action: (3,) ``M``.
        out: (A,) float64, written.
    """
    n = obs.shape[0]
    rows = 1 if views == 0 else 2
    x = np.empty((rows, n), dtype=np.float32)
    for j in range(n):
        x[0, j] = obs[j]
        if views == 2:  # the other agent's raw view, normalised with its own row
            x[1, j] = obs[perm[j]] * sign[j]
    for r in range(1 if views == 1 else rows):
        m = r if mean.shape[0] > 1 else 0
        for j in range(n):
            y = (np.float64(x[r, j]) - mean[m, j]) / scale[m, j]
            if y > clip:
                y = clip
            elif y < -clip:
                y = -clip
            x[r, j] = np.float32(y)
    if views == 1:  # the mirror-equivariant actor mirrors the normalised observation
        for j in range(n):
            x[1, j] = x[0, perm[j]] * sign[j]
    last = len(weights) - 1
    for r in range(rows):
        h = x[r].copy()
        for i in range(len(weights)):
            h = np.dot(weights[i], h) + biases[i]
            if i < last:
                for j in range(h.shape[0]):
                    h[j] = max(h[j], np.float32(0.0)) if relu else math.tanh(h[j])
        size = h.shape[0]
        for j in range(size):
            a = min(max(np.float64(h[j]), -1.0), 1.0)
            out[r * size + j] = a * mirror_action[j] if r == 1 else a
