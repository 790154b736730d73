"""The env's expert (AT-DEA) flown through a policy's action interface.

``SlungLoad-v1(expert=True)`` puts AT-DEA's command for the current state, written as an
action of the env's interface and clipped to [-1, 1], in ``info["expert_action"]``.
``fly_expert`` sends exactly that action every step: the error it leaves is what the
interface removes (the command's rate feed-forward, ``command_rate``, and by clipping the
range ``thrust_scale_n`` allows), so it bounds what imitating the expert through that
interface can reach. ``scenario_kwargs`` turns env arguments into a flight of one scripted
scenario.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np

import slung_env  # noqa: F401  (registers the envs)
from slung_env.envs.termination import termination_name
from slung_env.scenarios.scenario import load_scenario
from slung_env.wrappers import SafetyProjection

__all__ = ["fly_expert", "scenario_kwargs"]


def fly_expert(env_kwargs: dict[str, Any], shield: bool, seed: int) -> dict[str, Any]:
    """One episode of ``SlungLoad-v1(**env_kwargs, expert=True)`` flown by the expert's actions.

    Returns:
        ``{"rmse_m": {"x", "y", "z"} (m), "steps", "termination" (reason or None),
        "clipped_pct"}``.
    """
    env = gymnasium.make("SlungLoad-v1", **{**env_kwargs, "expert": True})
    if shield:
        env = SafetyProjection(env)
    _, info = env.reset(seed=seed)
    core = env.unwrapped.core
    sq, clipped, done, reason = [], 0, False, None
    while not done:
        a = info["expert_action"]
        clipped += int(np.any(np.abs(a) >= 1.0))
        _, _, term, trunc, info = env.step(a)
        sq.append(np.square(core.state.payload_pos_w - core.reference.sample(core.time_s)[0]))
        done = term or trunc
        if term:
            reason = termination_name(info["termination_code"])
    env.close()
    rmse = np.sqrt(np.mean(sq, axis=0))
    return {"rmse_m": {a: round(float(v), 4) for a, v in zip("xyz", rmse, strict=True)},
            "steps": len(sq), "termination": reason,
            "clipped_pct": round(100.0 * clipped / len(sq), 1)}


def scenario_kwargs(env_kwargs: dict[str, Any], name: str) -> dict[str, Any]:
    """``env_kwargs`` flying the scripted scenario ``name`` whole (no tracking draws, no
    randomisation: the scenario's own disturbances)."""
    return {**env_kwargs, "scenario": load_scenario(name), "tracking": False,
            "domain_randomization": False, "episode_length_s": None}
