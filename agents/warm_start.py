"""Start a PPO run from a saved policy's weights (``ppo.init_from``).

The typical use: a hover policy (``SlungLoad-v0``, 47 observations) as the start of a
tracking run (``SlungLoad-v1``, 62 observations, ``observation: formation``, where flying
on the reference's formation reads like hovering). The v1 observation begins with the v0
layout, so an input the source had keeps its weights; the rest start at zero:

- the first layer's columns for inputs the source lacks (v1's lookahead);
- the columns of inputs the source never saw vary (variance below ``STATIC_VAR`` in its
  observation normaliser: the reference acceleration of a hover run). Their weights were
  never trained; normalised with a ~0 variance, any new value would hit the clip at +-10;
- the columns of inputs named in ``drop_inputs`` (``ppo.init_drop_inputs``): inputs whose
  source statistics or learnt meaning mislead on the new task. A hover policy never saw
  its UAVs' yaw move (body x axes, body yaw rate), so on a moving formation those inputs,
  normalised by the hover statistics, sit at the +-10 clip, and with thrust-vector actions
  yaw does not enter the payload dynamics; trained at one payload mass, it reads a high
  tension as climbing (experiments/rl_tracking_chain/README.md). Dropped inputs are also
  hidden in the normaliser (mean 0, variance ``HIDDEN_VAR``), so they stay ~0;
- every other tensor (hidden layers, action and value heads, ``log_std``) is copied and
  must match in shape (same ``net_arch``, activation and action size), or a ``ValueError``
  names the tensor.

A source trained with another action scale (``env.thrust_scale_n``: N per unit action)
is carried over in Newtons: ``action_scale`` = source scale / new scale multiplies the
action head's weights and bias, and its log adds to ``log_std``, so the copied policy
commands the same thrust offsets with the same exploration noise in N (up to the [-1, 1]
clip, which the wider range reaches later).

The new run's ``VecNormalize`` takes the source's observation statistics for the shared
inputs (zero-variance ones, and the inputs the source lacks, get mean 0 and variance 1)
with the count ``prior_count``. The default, 1e12, keeps them fixed in effect: the copied
weights expect the source's input scaling, and letting the statistics adapt to the new
task rescales every input under them (measured: with a count of 1e4 a hover policy's
tracking reward fell by a third within 100k steps while its weights were frozen). The
copied policy is the same function of the shared inputs as the source.
"""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import Any

import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback

from agents.common import artefact_paths, vecnormalize_for
from agents.policies import ObsNormalizer, resolve_policy_path
from slung_env.envs.tracking import TRACKING_OBS

__all__ = ["HIDDEN_VAR", "STATIC_VAR", "CriticWarmup", "input_indices", "warm_start"]

#: Variance of a raw observation entry in the source's normaliser below which the input
#: counts as never varying in the source run.
STATIC_VAR = 1e-6
#: Normaliser variance of a dropped input: a raw value of order 1 normalises to ~1e-4.
HIDDEN_VAR = 1e8


def input_indices(names: tuple[str, ...] | list[str], size: int,
                  option: str = "ppo.init_drop_inputs") -> np.ndarray:
    """Observation indices of ``names``: a block of ``SlungLoad-v1``'s layout
    (``slung_env.envs.tracking.TRACKING_OBS``, e.g. ``"uav_x_axis_0"``) or one entry of it
    (``"uav_body_rate_0[2]"``), for an observation of ``size`` entries; ``option`` is the
    config entry the names come from (in the errors).

    Raises:
        ValueError: an unknown block (the known ones are listed), an entry index outside
            its block, or an index beyond ``size``.
    """
    out = []
    for name in names:
        block, _, rest = str(name).partition("[")
        try:
            field = TRACKING_OBS[block]
        except KeyError:
            raise ValueError(f"{option}: unknown observation block {block!r}; "
                             f"known: {list(TRACKING_OBS.names())}") from None
        if rest:
            k = rest.rstrip("]")
            if not k.isdigit() or int(k) >= field.stop - field.start:
                raise ValueError(f"{option}: {name!r}: the entry index must be "
                                 f"in [0, {field.stop - field.start - 1}]")
            idx = [field.start + int(k)]
        else:
            idx = list(range(field.start, field.stop))
        if max(idx) >= size:
            raise ValueError(f"{option}: {name!r} is beyond the model's {size} "
                             "observations")
        out.extend(idx)
    return np.array(sorted(set(out)), dtype=int)


#: Tensors of a mirror-equivariant actor (``agents.mirror_policy``) and their name in a
#: per-vehicle source policy.
_PER_VEHICLE_NAMES = {"action_net.linear.weight": "action_net.weight",
                      "action_net.linear.bias": "action_net.bias"}


#: The action head's tensors (plain and mirror-equivariant actors): the mean action.
_ACTION_HEAD = {"action_net.weight", "action_net.bias", *_PER_VEHICLE_NAMES}


def _first_layers(names: list[str]) -> set[str]:
    """The weight names that read the observation (the first layer of each MLP)."""
    return {n for n in names if n.endswith(".0.weight") and ("policy_net" in n
                                                             or "value_net" in n)}


def _source_normalizer(files: dict[str, Path]) -> Any:
    """The source's observation normaliser: ``X_obs_norm.npz`` of a saved policy, else the
    ``VecNormalize`` pickle of a training checkpoint (``model_vecnormalize_<n>_steps.pkl``
    beside ``model_<n>_steps.zip``), else None."""
    if files["obs_norm"].is_file():
        return ObsNormalizer.load(files["obs_norm"])
    pkl = vecnormalize_for(files["model"])
    if pkl is None:
        return None
    with open(pkl, "rb") as f:
        return ObsNormalizer.from_vecnormalize(pickle.load(f))


def warm_start(model: Any, venv: Any, source: str | Path, prior_count: float = 1e12,
               drop_inputs: tuple[str, ...] = (), action_scale: float = 1.0
               ) -> dict[str, Any]:
    """Copy the policy saved at ``source`` into ``model`` and seed ``venv``'s statistics.

    Args:
        model: a freshly built SB3 ``PPO`` (``agents.training.build_model``).
        venv: its ``VecNormalize`` (or any vec env; then only the weights are copied). A
            source saved without a normaliser is copied as is: train it without one too.
        source: a saved model ``X.zip`` (with ``X_obs_norm.npz`` beside it, if it used one),
            a training checkpoint ``model_<n>_steps.zip`` (its VecNormalize pickle beside
            it) or the bare name of a shipped policy.
        prior_count: the sample count the copied statistics are given (default: fixed).
        drop_inputs: observation blocks or entries (``input_indices``) whose weights start
            at zero and which the normaliser hides.
        action_scale: the source's N per unit action over the model's (> 0; module
            docstring).

    Returns:
        ``{"source", "shared_inputs", "zeroed_inputs"}`` (counts of observation entries)
        and the ``action_scale`` applied.

    Raises:
        FileNotFoundError: no model at ``source``.
        ValueError: a tensor whose shape cannot be carried over (named), a source with
            more observation entries than the model, or ``action_scale`` <= 0.
    """
    if not (np.isfinite(action_scale) and action_scale > 0):
        raise ValueError(f"action_scale must be a finite number > 0; got {action_scale!r}")
    files = artefact_paths(resolve_policy_path(source))
    if not files["model"].is_file():
        raise FileNotFoundError(f"ppo.init_from: no saved policy at {files['model']}")
    src = PPO.load(files["model"], device="cpu")
    n_src = int(src.observation_space.shape[0])
    n_new = int(model.observation_space.shape[0])
    if n_src > n_new:
        raise ValueError(f"ppo.init_from: the source reads {n_src} observations, more than "
                         f"the model's {n_new}")
    norm = _source_normalizer(files)
    static = (np.zeros(n_src, dtype=bool) if norm is None
              else np.asarray(norm.var) < STATIC_VAR)
    dropped = input_indices(drop_inputs, n_new)
    keep = torch.zeros(n_new)
    keep[:n_src] = torch.as_tensor(~static, dtype=torch.float32)
    keep[dropped] = 0.0
    src_state = src.policy.state_dict()
    new_state = model.policy.state_dict()
    first = _first_layers(list(new_state))
    buffers = {name for name, _ in model.policy.named_buffers()}
    with torch.no_grad():
        for name, value in new_state.items():
            # a per-vehicle (marl) source into a mirror-equivariant actor: its head is the
            # per-vehicle head, its log std that of each vehicle's half
            src_name = name if name in src_state else _PER_VEHICLE_NAMES.get(name)
            if src_name not in src_state:
                if name in buffers:  # the mirror's fixed permutations: the model's own
                    continue
                raise ValueError(f"ppo.init_from: the source has no tensor {name!r}")
            s = src_state[src_name]
            if name == "log_std" and value.shape[0] == 2 * s.shape[0]:
                value.copy_(torch.cat([s, s]))
            elif name in first and s.shape[0] == value.shape[0] and s.shape[1] == n_src:
                value.zero_()
                value[:, :n_src] = s
                # columns of missing and never-varying inputs start at 0 (an asymmetric
                # actor reads the first entries only, its critic all of them)
                value.mul_(keep[:value.shape[1]])
            elif s.shape == value.shape:
                value.copy_(s)
            else:
                raise ValueError(f"ppo.init_from: tensor {name!r} has shape "
                                 f"{tuple(s.shape)} in the source, {tuple(value.shape)} "
                                 "here (same ppo.net_arch, activation and action size "
                                 "needed)")
            if name in _ACTION_HEAD:
                value.mul_(action_scale)
            elif name == "log_std":
                value.add_(float(np.log(action_scale)))
    model.policy.load_state_dict(new_state)
    rms = getattr(venv, "obs_rms", None)
    if norm is not None and rms is not None:
        rms.mean[:] = 0.0
        rms.var[:] = 1.0
        rms.mean[:n_src] = np.where(static, 0.0, norm.mean)
        rms.var[:n_src] = np.where(static, 1.0, norm.var)
        rms.mean[dropped] = 0.0
        rms.var[dropped] = HIDDEN_VAR
        rms.count = float(prior_count)
    zeroed = int((keep == 0).sum())
    return {"source": str(files["model"]), "shared_inputs": n_new - zeroed,
            "zeroed_inputs": zeroed, "action_scale": float(action_scale)}


class CriticWarmup(BaseCallback):
    """Freezes the policy (actor and log-std) for the first ``steps`` env steps of PPO, so a
    value function that does not fit the new task yet (a warm start's, or a fresh one after
    behaviour cloning) cannot steer the copied policy with wrong advantages."""

    def __init__(self, steps: int) -> None:
        super().__init__()
        self.steps = steps
        self.frozen = False

    def _actor_params(self) -> list[Any]:
        p = self.model.policy
        return [*p.mlp_extractor.policy_net.parameters(), *p.action_net.parameters(), p.log_std]

    def _set(self, trainable: bool) -> None:
        for param in self._actor_params():
            param.requires_grad_(trainable)
        self.frozen = not trainable

    def _on_training_start(self) -> None:
        if self.steps > 0:
            self._set(False)

    def _on_step(self) -> bool:
        if self.frozen and self.num_timesteps >= self.steps:
            self._set(True)
        return True
