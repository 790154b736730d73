"""Can a feed-forward-mode policy hold each draw of the tracking task at all?

    python experiments/tracking_action_authority/authority.py [--draws 48] [--seed 900000]
        [--thrust-scale 2.0] [--controller ppo+shield:agents/pretrained/ppo_track.zip]

In ``action_mode: feedforward`` the command is ``u_i = u_ff,i + thrust_scale_n * a_i`` with
``a`` in [-1, 1] per axis, where ``u_ff`` comes from the model (nominal payload mass, full
rotor efficiency). To hover, UAV i must command its true hover thrust divided by its rotor
efficiency e_i (the simulator delivers ``e_i`` times the command), so it needs an action of
``(u_hover,true,i / e_i - u_hover,model,i) / thrust_scale_n`` per axis; above 1 on any axis
(in practice z) no action holds the draw even at rest. For each draw (seeds ``--seed`` on,
the training side of ``slung_env.distribution``) this prints that action, and with
``--controller`` flies the policy on the same draws and splits its successes by whether
the draw needs more than the action range.
"""

from __future__ import annotations

import argparse
import functools
import json

import numpy as np

from slung_env.distribution import TaskDistribution, check_training_seeds, evaluate_distribution


def required_action(draw, model_hover_w: np.ndarray, thrust_scale_n: float) -> float:
    """The largest |action| per axis over both UAVs that hovers the draw's true plant."""
    true_hover = draw.sim_params.hover_thrusts_w()
    eff = np.asarray(draw.disturbances.rotor_efficiency, dtype=float)[:, None]
    return float(np.abs((true_hover / eff - model_hover_w) / thrust_scale_n).max())


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--draws", type=int, default=48)
    ap.add_argument("--seed", type=int, default=900_000)
    ap.add_argument("--thrust-scale", type=float, default=2.0)
    ap.add_argument("--controller", default=None, help="scripts/evaluate.py's SPEC")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    check_training_seeds(args.seed, args.draws, "--seed")
    dist = TaskDistribution()
    model_hover = dist.params.hover_thrusts_w()
    need = [required_action(dist.draw(args.seed + k), model_hover, args.thrust_scale)
            for k in range(args.draws)]
    out = {"draws": args.draws, "seed": args.seed, "thrust_scale_n": args.thrust_scale,
           "required_action": need,
           "beyond_range": int(sum(x > 1.0 for x in need))}
    print(f"{out['beyond_range']} of {args.draws} draws need |a| > 1 at rest "
          f"(thrust_scale_n {args.thrust_scale} N); required |a|: median "
          f"{np.median(need):.2f}, max {max(need):.2f}")
    if args.controller:
        from agents.policies import make_policy_controller
        report = evaluate_distribution(functools.partial(make_policy_controller,
                                                         args.controller),
                                       args.draws, args.seed)
        ok = [d["success"] for d in report["per_draw"]]
        inside = [s for s, x in zip(ok, need, strict=True) if x <= 1.0]
        beyond = [s for s, x in zip(ok, need, strict=True) if x > 1.0]
        out.update({"controller": args.controller, "success": ok,
                    "success_inside": [sum(inside), len(inside)],
                    "success_beyond": [sum(beyond), len(beyond)]})
        print(f"{args.controller}: {sum(inside)} of {len(inside)} successes on the draws "
              f"within range, {sum(beyond)} of {len(beyond)} beyond it")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
