"""How accurately the env's expert (AT-DEA) flies through a policy's action interface.

    python scripts/expert_ceiling.py --config configs/training/ppo_track.yaml \
        [--scenarios figure8 gust staircase] [--episodes 4] [--seed0 1000] \
        [--thrust-scale 2 8] [--command-rate reference finite_difference] [--json OUT]

The v1 env is built as ``--config`` builds it (action mode, observation, shield), with
``expert=True``, for every combination of ``--thrust-scale`` (N per action unit; default:
the config's) and ``--command-rate`` (default: the config's). Every step sends
``info["expert_action"]``: AT-DEA's command for the current state, as an action of that
interface, clipped to [-1, 1]. AT-DEA with its own analytic thrust rate flies figure8 at
~0.01 m. The loss through the interface is what the interface removes: the command's rate
feed-forward (``command_rate``) and, by clipping, the range ``thrust_scale_n`` allows. It
bounds what imitating the expert through that interface can reach (a policy is not bound to
the expert's law, so it is not a bound on every policy).

Flown on each ``--scenarios`` entry (its reference and disturbances, no randomisation, env
seed 0) and, with ``--episodes N``, on N episodes of the config's training distribution (env
seeds ``seed0 ..``). Printed per case: RMSE per axis of the true payload position error over
the flight (m), steps flown, termination reason and the share of steps with a clipped
action entry (%).
"""

from __future__ import annotations

import argparse
import itertools
import json
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np

import slung_env  # noqa: F401  (registers the envs)
from agents.config import load_config
from slung_env.envs.termination import termination_name
from slung_env.scenarios.scenario import load_scenario
from slung_env.wrappers import SafetyProjection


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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, required=True)
    ap.add_argument("--scenarios", nargs="*", default=["figure8"])
    ap.add_argument("--episodes", type=int, default=0,
                    help="training-distribution episodes (0: none)")
    ap.add_argument("--seed0", type=int, default=1000)
    ap.add_argument("--thrust-scale", type=float, nargs="*", default=None)
    ap.add_argument("--command-rate", nargs="*", default=None)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    cfg = load_config(args.config)
    if cfg.env.env_id != "SlungLoad-v1" or cfg.env.action_mode == "residual":
        raise SystemExit("--config must train on SlungLoad-v1 in action_mode feedforward or "
                         f"thrust (the expert is the residual's base); got {cfg.env.env_id}, "
                         f"{cfg.env.action_mode}")
    base = cfg.env.env_kwargs()
    rows = []
    for scale, rate in itertools.product(args.thrust_scale or [base["thrust_scale_n"]],
                                         args.command_rate or [base["command_rate"]]):
        kw = {**base, "thrust_scale_n": scale, "command_rate": rate}
        cases = [(name, scenario_kwargs(kw, name), 0) for name in args.scenarios]
        cases += [("training", kw, args.seed0 + k) for k in range(args.episodes)]
        for where, kwargs, seed in cases:
            row = {"thrust_scale_n": scale, "command_rate": rate, "where": where, "seed": seed,
                   **fly_expert(kwargs, cfg.env.shield, seed)}
            rows.append(row)
            print(json.dumps(row), flush=True)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
