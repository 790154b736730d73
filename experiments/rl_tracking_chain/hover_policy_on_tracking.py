"""How far a hover policy carries on the tracking task, unchanged (the warm start's question).

    python experiments/rl_tracking_chain/hover_policy_on_tracking.py [--policy ppo_shielded_hover]
        [--observation formation|formation_rates] [--zero-reference-acc] [--zero-action]
        [--scenarios staircase figure8]

Flies a saved single-agent ``SlungLoad-v0`` policy (47 observations, thrust mode) on
``SlungLoad-v1`` in feed-forward mode (zero = the reference's formation thrusts, with the
reference's analytic thrust rate, ``command_rate: reference``) over scripted scenarios,
shielded, no randomisation, seed 0: the policy reads the v0 block of the v1 observation
(``--observation absolute`` or ``formation``, ``slung_env.envs.formation_observation``) and
its action is the residual around the feed-forward, at the thrust scale it was trained
with. ``--zero-reference-acc`` hides the reference acceleration (entries 6-8), which a
hover policy only ever saw at 0: that is what ``ppo.init_from`` does to those inputs
(``agents.warm_start``). ``--zero-action`` flies the feed-forward alone. Prints the true
payload RMSE per axis and how the run ended.
"""

from __future__ import annotations

import argparse

import gymnasium
import numpy as np

import slung_env  # noqa: F401  (registers the envs)
from agents.policies import load_policy
from slung_env.envs.formation_observation import OBSERVATION_KINDS
from slung_env.envs.observation import OBS
from slung_env.envs.termination import termination_name
from slung_env.wrappers import SafetyProjection


def fly(model, norm, scale_n: float, scenario: str, observation: str, zero_acc: bool) -> dict:
    env = SafetyProjection(gymnasium.make(
        "SlungLoad-v1", action_mode="feedforward", thrust_scale_n=scale_n, tracking=False,
        domain_randomization=False, scenario=scenario, command_rate="reference",
        episode_length_s=None, observation=observation))
    obs, _ = env.reset(seed=0)
    core = env.unwrapped.core
    acc = slice(OBS.reference_acc, OBS.reference_acc + 3)
    err, done, info = [], False, {}
    while not done:
        o = obs[:OBS.size].copy()
        if zero_acc:
            o[acc] = 0.0
        a = (np.zeros(6) if model is None
             else model.predict(norm(o) if norm is not None else o, deterministic=True)[0])
        obs, _, term, trunc, info = env.step(a)
        err.append(core.state.payload_pos_w - core.reference.sample(core.time_s)[0])
        done = term or trunc
    rmse = np.sqrt(np.mean(np.square(err), axis=0))
    return {"scenario": scenario, "rmse_m": [round(float(v), 4) for v in rmse],
            "flown_s": round(core.time_s, 2), "ended": termination_name(info["termination_code"])}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", default="ppo_shielded_hover")
    ap.add_argument("--observation", default="formation", choices=OBSERVATION_KINDS)
    ap.add_argument("--zero-reference-acc", action="store_true")
    ap.add_argument("--zero-action", action="store_true", help="no policy: feed-forward only")
    ap.add_argument("--scenarios", nargs="+", default=["staircase", "figure8"])
    args = ap.parse_args()
    import torch
    torch.set_num_threads(1)
    model, cfg, norm = load_policy(args.policy, "ppo")
    if args.zero_action:
        model = None
    for scenario in args.scenarios:
        print(fly(model, norm, cfg.env.thrust_scale_n, scenario, args.observation,
                  args.zero_reference_acc), flush=True)


if __name__ == "__main__":
    main()
