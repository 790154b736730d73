"""The observation and action spaces a saved policy must have to act in an env.

A policy file carries its spaces; ``check_spaces`` compares them with the env's before the
policy acts, so a policy trained for another env (or env version) fails with a clear error
instead of a shape error deep in the network.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from slung_env.envs.core import ACTION_SIZE, OBS_SIZE
from slung_env.envs.external_force import tracking_layout

__all__ = ["POLICY_KINDS", "expected_spaces", "check_spaces"]

#: ``ppo``: one single-agent policy for both UAVs; ``marl``: one shared per-vehicle policy.
POLICY_KINDS = ("ppo", "marl")


def expected_spaces(kind: str, env_id: str = "SlungLoad-v0", rate_action: bool = False,
                    error_integral: bool = False, external_force: bool = False
                    ) -> tuple[spaces.Box, spaces.Box]:
    """(observation, action) spaces of the env a ``kind`` policy acts in."""
    if kind not in POLICY_KINDS:
        raise ValueError(f"policy kind must be one of {POLICY_KINDS}; got {kind!r}")
    act = (2 * ACTION_SIZE if rate_action else ACTION_SIZE) if kind == "ppo" else 3
    size = OBS_SIZE if env_id != "SlungLoad-v1" else tracking_layout(error_integral,
                                                                      external_force).size
    return (spaces.Box(-np.inf, np.inf, (size,), np.float32),
            spaces.Box(-1.0, 1.0, (act,), np.float32))


def check_spaces(model: Any, kind: str, where: str = "model",
                 env_id: str = "SlungLoad-v0", rate_action: bool = False,
                 error_integral: bool = False, external_force: bool = False) -> None:
    """Raise ``ValueError`` if ``model``'s spaces differ from the env's for ``kind``."""
    obs_space, act_space = expected_spaces(kind, env_id, rate_action, error_integral,
                                           external_force)
    env_name = env_id if kind == "ppo" else f"the PettingZoo env (per agent, {env_id})"
    mo, ma = model.observation_space, model.action_space
    # an asymmetric actor-critic (agents.asymmetric) acts on the first n inputs only
    n_actor = getattr(getattr(model, "policy", None), "actor_obs_dim", None)
    if isinstance(mo, spaces.Box) and n_actor is not None:
        mo = spaces.Box(-np.inf, np.inf, (int(n_actor),), np.float32)
    if not isinstance(mo, spaces.Box) or mo.shape != obs_space.shape:
        raise ValueError(f"{where}: observation space {mo} does not match {env_name}'s "
                         f"{obs_space} (a policy trained for another env or env version?)")
    if not isinstance(ma, spaces.Box) or ma.shape != act_space.shape or not (
            np.allclose(ma.low, act_space.low) and np.allclose(ma.high, act_space.high)):
        hint = ""
        if isinstance(ma, spaces.Box) and ma.shape in ((3,), (6,)):
            hint = (" -- a per-vehicle (marl) model has 3 actions, a single-agent (ppo) one 6; "
                    f"use the {'marl' if ma.shape == (3,) else 'ppo'}: prefix")
        raise ValueError(f"{where}: action space {ma} does not match {env_name}'s "
                         f"{act_space}{hint}")
