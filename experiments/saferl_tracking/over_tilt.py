"""Where a shielded policy's vehicles tilt past the limit: the shield's corrections before it.

    python experiments/saferl_tracking/over_tilt.py runs/saferl_track_shield_s0 [--episodes 12]
        [--drop-corrected-rate]

Flies the run's final policy (deterministic, numpy actor) in its shielded training env
(``SafetyProjection`` on the run's env config: the full tracking task) for ``--episodes``
episodes seeded 5000+, and prints the steps whose true body tilt (``info["uav_tilt_deg"]``)
exceeds the limit, whether the shield corrected the command in the 10 steps before each, and
the commanded tilt there. ``--drop-corrected-rate`` sends no thrust-rate feed-forward on the
steps the shield corrected (instead of the nominal rate, ``slung_env.safety.feedforward``),
to test whether the kept rate drives the body away from the corrected command.
"""

from __future__ import annotations

import argparse

import gymnasium
import numpy as np

import slung_env.envs.core as env_core
from agents.policies import load_policy, numpy_actor
from slung_env.model.params import SystemParams
from slung_env.wrappers import SafetyProjection


def _drop_rate_when_corrected(rate, nominal_w, applied_w):
    """The thrust-rate rule of ``--drop-corrected-rate``: None where the command changed."""
    changed = rate is not None and np.abs(np.asarray(applied_w) - nominal_w).max() > 1e-9
    return None if changed else rate


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run")
    ap.add_argument("--episodes", type=int, default=12)
    ap.add_argument("--drop-corrected-rate", action="store_true")
    args = ap.parse_args(argv)
    if args.drop_corrected_rate:
        env_core.corrected_thrust_rate = _drop_rate_when_corrected
    model, cfg, norm = load_policy(f"{args.run}/model.zip")
    actor = numpy_actor(model, norm, "ppo")
    env = SafetyProjection(gymnasium.make(cfg.env.env_id, **cfg.env.env_kwargs()))
    tilt_max = SystemParams().limits.tilt_max_deg
    corrected, body_tilt, command_tilt = [], [], []
    for ep in range(args.episodes):
        obs, _ = env.reset(seed=5000 + ep)
        while True:
            obs, _, term, trunc, info = env.step(np.asarray(actor(obs), dtype=np.float32))
            u = info["thrust_w"]
            cos = u[:, 2] / np.linalg.norm(u, axis=1)
            corrected.append(float(info["safety_correction_norm_n"]) > 1e-9)
            command_tilt.append(float(np.degrees(np.arccos(np.clip(cos, -1, 1))).max()))
            body_tilt.append(float(info["uav_tilt_deg"].max()))
            if term or trunc:
                break
    corrected_a, body = np.array(corrected), np.array(body_tilt)
    over = np.flatnonzero(body > tilt_max)
    after = sum(bool(corrected_a[max(i - 10, 0):i + 1].any()) for i in over)
    print(f"steps {len(body)}, corrected {int(corrected_a.sum())}, body tilt > {tilt_max:g} deg "
          f"on {len(over)} steps, {after} of them within 10 steps of a correction")
    if len(over):
        print(f"commanded tilt on those steps: max {np.max(np.array(command_tilt)[over]):.1f} deg")


if __name__ == "__main__":
    main()
