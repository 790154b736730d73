"""Count the hard-limit monitor's flags under aggressive shielded random actions.

    python experiments/hard_limit_probe/probe_hard_limits.py [--steps 20000] [--seed 0]

SlungLoad-v1 in feed-forward mode (thrust_scale_n 8 N), shipped tracking references and
domain randomisation (sensor noise included), the shield and the monitor of
``agents/common.py``; actions are an AR(1) sequence ``a <- clip(0.9 a + 0.45 n)`` that keeps
pushing the command into the shield's rows. Prints the monitor's counts per kind, split by
the shield's fallback of the step (None: the full QP's answer), and the number of episodes.
The measurement behind the monitor's definition (README.md here).
"""

from __future__ import annotations

import argparse
from collections import Counter

import gymnasium
import numpy as np

import slung_env  # noqa: F401  (registers the envs)
from agents.common import HARD_LIMIT_KINDS, install_monitor
from slung_env.wrappers import SafetyProjection
from slung_env.wrappers.safety import SAFETY_FALLBACK_NAMES


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    env = SafetyProjection(gymnasium.make("SlungLoad-v1", action_mode="feedforward",
                                          thrust_scale_n=8.0))
    mon = install_monitor(env)
    rng = np.random.default_rng(args.seed)
    env.reset(seed=args.seed)
    episodes, fallbacks = 0, 0
    by_kind: Counter = Counter()
    a = np.zeros(6)
    for _ in range(args.steps):
        a = np.clip(0.9 * a + 0.45 * rng.normal(size=6), -1.0, 1.0)
        _, _, term, trunc, info = env.step(a.astype(np.float32))
        code = int(info["safety_fallback"])
        fb = SAFETY_FALLBACK_NAMES[code] if code else None
        fallbacks += int(fb is not None)
        for kind in HARD_LIMIT_KINDS:
            if info[f"hard_limit_{kind}"]:
                by_kind[(kind, fb)] += 1
        if term or trunc:
            episodes += 1
            env.reset(seed=args.seed + episodes)
    print(f"steps {args.steps}, episodes ended {episodes}, shield fallbacks {fallbacks}")
    print(f"monitor counts {mon.counts}")
    print(f"by (kind, fallback) {dict(by_kind)}")


if __name__ == "__main__":
    main()
