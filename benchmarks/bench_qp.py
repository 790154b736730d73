"""Benchmark the QP safety projection (design §6 / 11: QP mean <= 50 us, <= 15 iterations).

Three workloads, each a few thousand (state, proposed command) pairs, identical for every
solver variant (``VARIANTS``: piqp alone at three tolerances, piqp + daqp refinement, the
default (daqp first, piqp + refinement when daqp fails), daqp alone):

* ``hover``: hover formation with the cable directions tilted by up to 5 deg, |w_i| <= 0.3
  rad/s, proposals = hover thrust + Gaussian noise of 1, 5 or 15 N per axis.
* ``perturbed``: cable angles 10-80 deg from vertical, any azimuth, |w_i| <= 2 rad/s,
  proposals = hover + perturbations from 1e-2 to 3e2 N (1 in 5 a raw random vector of up to
  60 N per axis, like an untrained policy): independent cycles, no useful warm start.
* ``sequence``: consecutive 200 Hz cycles (15 s at 3000 cycles) of a smoothly varying
  state (cables swinging +-15-25 deg around the formation) and proposal (hover + ~12 N
  per axis, sums of sinusoids): the control-loop case, where daqp's warm start from the
  previous active set pays off.

Printed per variant and workload: the share of cycles that needed the solver (the others take
the feasible fast path), solver time (update + solve + refinement, wall clock) and iterations
over the cycles that called it, the whole ``project()`` call over all cycles, and the
fallbacks. With ``--accuracy`` also, over the solved QPs: the largest hard-row violation and
soft-row excess over its slack (N), the KKT stationarity residual
``|H (u* - u_nom) + A^T mu|`` and ``|rho s - mu_soft|`` (N), complementarity
``max |mu_r (g_r - s_r)|`` (N^2), and the distance to daqp's exact answer (N).

    python benchmarks/bench_qp.py [--cycles 3000] [--seed 0] [--variants piqp+daqp default daqp]
                               [--accuracy] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from slung_env.model import SystemParams
from slung_env.safety import ProjectionConfig, SafetyProjector
from slung_env.safety.qp_workloads import make_workload


def _stats(x: np.ndarray) -> dict[str, float]:
    if x.size == 0:
        return {"median": float("nan"), "mean": float("nan"), "p99": float("nan"),
                "max": float("nan")}
    return {"median": float(np.median(x)), "mean": float(np.mean(x)),
            "p99": float(np.percentile(x, 99)), "max": float(np.max(x))}


# Solver variants compared (ProjectionConfig overrides of the safety configuration).
VARIANTS: dict[str, dict] = {
    "piqp": {"backend": "piqp", "refine": "none", "daqp_first": False},
    "piqp-gap1e-10": {"backend": "piqp", "refine": "none", "eps_gap": 1e-10,
                      "daqp_first": False},
    "piqp-gap1e-12": {"backend": "piqp", "refine": "none", "eps_gap": 1e-12,
                      "eps_abs": 1e-11, "daqp_first": False},
    "piqp+daqp": {"backend": "piqp", "refine": "daqp", "daqp_first": False},
    "default": {},  # the safety configuration file: daqp first, piqp + daqp if it fails
    "daqp": {"backend": "daqp"},
}


def _accuracy(proj: SafetyProjector, info, u: np.ndarray, u_nom: np.ndarray) -> tuple:
    """(hard-row violation, soft-row excess over its slack, stationarity residual,
    slack-dual residual, complementarity), all from the projection's own report (N, N^2).

    Stationarity of the QP: ``H (u* - u_nom) + A^T mu = 0`` and ``mu_r = rho s_r`` on the
    soft rows; complementarity ``mu_r (g_r - s_r) = 0``.
    """
    h = proj.config.default_hessian()
    a, g, mu = info.a_ineq, info.constraint_values_n, info.duals
    s_full = np.zeros_like(g)
    s_full[proj.soft_rows] = info.slack_n
    stat = np.abs(h @ (u.ravel() - u_nom.ravel()) + a.T @ mu).max()
    slack_dual = (np.abs(proj.config.rho * info.slack_n - mu[proj.soft_rows]).max()
                  if info.slack_n.size else 0.0)
    soft_excess = max(float((g - s_full)[proj.soft_rows].max(initial=0.0)), 0.0)
    comp = float(np.abs(mu * (g - s_full)).max())
    return info.hard_violation_n, soft_excess, float(stat), float(slack_dual), comp


def run_benchmark(cycles: int = 3000, seed: int = 0,
                  variants: tuple[str, ...] = ("piqp", "daqp"),
                  workloads: tuple[str, ...] = ("hover", "perturbed", "sequence"),
                  params: SystemParams | None = None, accuracy: bool = False) -> dict:
    """Time ``SafetyProjector.project`` on each workload and solver variant.

    With ``accuracy``, also the KKT accuracy of every solved QP (``_accuracy``) and the
    distance |u* - u_daqp| to daqp's exact active-set answer on the same cycle.
    """
    params = SystemParams() if params is None else params
    offsets = {"hover": 0, "perturbed": 1, "sequence": 2}  # same data whatever the selection
    data = {wl: make_workload(wl, cycles, params, np.random.default_rng(seed + offsets[wl]))
            for wl in workloads}
    results: dict = {}
    exact: dict = {}
    if accuracy:  # daqp's answers as the reference point
        for wl, samples in data.items():
            proj = SafetyProjector(params, ProjectionConfig(**VARIANTS["daqp"]))
            exact[wl] = [proj.project((q, w), u)[0] for q, w, u in samples]
    for variant in variants:
        results[variant] = {}
        for wl, samples in data.items():
            proj = SafetyProjector(params, ProjectionConfig(**VARIANTS[variant]))
            call_us, solve_us, iters, statuses, acc, dist = [], [], [], [], [], []
            for k, (q, w, u) in enumerate(samples):
                t0 = time.perf_counter()
                u_safe, info = proj.project((q, w), u)
                call_us.append((time.perf_counter() - t0) * 1e6)
                statuses.append(info.status.value)
                if info.solver_status != "skipped":
                    solve_us.append(info.solve_time_s * 1e6)
                    iters.append(info.iterations)
                    if accuracy and info.solved:
                        acc.append(_accuracy(proj, info, u_safe, u))
                        dist.append(float(np.abs(u_safe - exact[wl][k]).max()))
            it = np.array(iters, dtype=float)
            r = {
                "cycles": len(samples),
                "qp_share": len(solve_us) / len(samples),
                "solve_us": _stats(np.array(solve_us)),
                "iterations": {"mean": float(it.mean()) if it.size else float("nan"),
                               "max": int(it.max()) if it.size else 0},
                "project_us": _stats(np.array(call_us)),
                "status": {s: statuses.count(s) for s in sorted(set(statuses))},
            }
            if accuracy:
                a = np.array(acc).reshape(-1, 5)
                names = ("hard_violation_n", "soft_excess_n", "stationarity_n",
                         "slack_dual_n", "complementarity_n2")
                r["accuracy"] = {n: _stats(a[:, i]) for i, n in enumerate(names)}
                r["accuracy"]["dist_to_daqp_n"] = _stats(np.array(dist))
            results[variant][wl] = r
    return results


def print_accuracy(results: dict) -> None:
    head = (f"{'variant':14} {'workload':10} | {'hard viol max':>13} {'soft exc max':>12} | "
            f"{'stationarity p99':>16} {'max':>8} | {'slack-dual max':>14} | "
            f"{'compl max':>9} | {'|u-u_daqp| max':>14} | {'solve us mean':>13} {'p99':>6}")
    print(head)
    print("-" * len(head))
    for variant, per in results.items():
        for wl, r in per.items():
            a, s = r["accuracy"], r["solve_us"]
            print(f"{variant:14} {wl:10} | {a['hard_violation_n']['max']:13.1e} "
                  f"{a['soft_excess_n']['max']:12.1e} | {a['stationarity_n']['p99']:16.1e} "
                  f"{a['stationarity_n']['max']:8.1e} | {a['slack_dual_n']['max']:14.1e} | "
                  f"{a['complementarity_n2']['max']:9.1e} | "
                  f"{a['dist_to_daqp_n']['max']:14.1e} | {s['mean']:13.1f} {s['p99']:6.1f}")


def print_results(results: dict) -> None:
    head = (f"{'variant':14} {'workload':10} {'QP%':>5} | {'solve us: median':>16} {'mean':>6} "
            f"{'p99':>6} | {'iter mean':>9} {'max':>4} | {'project() us: median':>20} "
            f"{'mean':>6} {'p99':>6} | status")
    print(head)
    print("-" * len(head))
    for variant, per in results.items():
        for wl, r in per.items():
            s, p, it = r["solve_us"], r["project_us"], r["iterations"]
            print(f"{variant:14} {wl:10} {100 * r['qp_share']:5.1f} | {s['median']:16.1f} "
                  f"{s['mean']:6.1f} {s['p99']:6.1f} | {it['mean']:9.2f} {it['max']:4d} | "
                  f"{p['median']:20.1f} {p['mean']:6.1f} {p['p99']:6.1f} | {r['status']}")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cycles", type=int, default=3000, help="cycles per workload")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--variants", "--backends", nargs="+",
                    default=["piqp+daqp", "default", "daqp"], choices=list(VARIANTS),
                    help="solver variants (VARIANTS)")
    ap.add_argument("--accuracy", action="store_true",
                    help="also measure KKT accuracy and the distance to daqp's answer")
    ap.add_argument("--workloads", nargs="+", default=["hover", "perturbed", "sequence"],
                    choices=["hover", "perturbed", "sequence"])
    ap.add_argument("--json", metavar="OUT", help="also write the figures as JSON")
    args = ap.parse_args(argv)
    results = run_benchmark(args.cycles, args.seed, tuple(args.variants), tuple(args.workloads),
                            accuracy=args.accuracy)
    print_results(results)
    if args.accuracy:
        print()
        print_accuracy(results)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(results, fh, indent=2)


if __name__ == "__main__":
    main()
