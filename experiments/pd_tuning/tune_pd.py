"""Grid-search the cascaded PD baseline's gains on a tuning set (not the evaluation scenarios).

    python experiments/pd_tuning/tune_pd.py [--out configs/controllers/pd.yaml]

The tuning set is a staircase over other waypoints and a slower, smaller figure-eight,
so the gains are not fitted to the evaluation scenarios. The score is the sum over both
runs of the per-axis RMSE, with runs that slacken a cable or terminate ruled out. Prints
the ranking and writes the best gains.
"""

from __future__ import annotations

import argparse
import itertools
import math
from pathlib import Path

import yaml

from slung_env.control.pd import CascadedPD, PDGains
from slung_env.metrics import summarize
from slung_env.model.params import SystemParams
from slung_env.runner import run_closed_loop
from slung_env.scenarios import make_reference
from slung_env.sim.simulator import Simulator

TUNING_REFERENCES = (
    ("staircase", {"waypoints_m": ((0, 0, 1.5), (0.8, 0.4, 1.5), (0.2, 1.0, 1.8),
                                   (-0.6, 0.3, 1.6)),
                   "initial_hold_s": 2.0, "hold_s": 4.0, "final_hold_s": 2.0}),
    ("figure8", {"amplitude_x_m": 1.2, "amplitude_y_m": 0.5, "period_s": 5.0,
                 "num_periods": 2}),
)


def score(gains: PDGains, params: SystemParams) -> tuple[float, list[dict]]:
    total, summaries = 0.0, []
    for name, opts in TUNING_REFERENCES:
        log = run_closed_loop(CascadedPD(params, gains), make_reference(name, **opts),
                              Simulator(params), params, scenario=f"tune-{name}")
        s = summarize(log)
        summaries.append(s)
        if s["terminated"] or s["slack_events"]:
            return math.inf, summaries
        total += sum(s["rmse_m"].values())
    return total, summaries


def candidates():
    for wn, zeta, z_scale, kp_u, kd_u in itertools.product(
            (1.5, 2.5, 3.5), (0.8, 1.1), (1.0, 1.3), (20.0, 40.0, 60.0), (8.0, 14.0, 20.0)):
        kp = (wn**2, wn**2, (z_scale * wn)**2)
        kd = (2 * zeta * wn, 2 * zeta * wn, 2 * zeta * z_scale * wn)
        yield PDGains(payload_kp_per_s2=kp, payload_kd_per_s=kd, uav_kp_n_m=kp_u,
                      uav_kd_n_s_m=kd_u)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--out", type=Path, default=None, help="write the best gains as YAML")
    args = ap.parse_args()
    params = SystemParams()
    results = []
    for gains in candidates():
        s, _ = score(gains, params)
        results.append((s, gains))
        print(f"{s:8.4f}  {gains}", flush=True)
    results.sort(key=lambda r: r[0])
    print("\nbest 5:")
    for s, g in results[:5]:
        print(f"{s:8.4f}  {g}")
    best = results[0][1]
    if args.out:
        data = {"payload_kp_per_s2": [round(x, 4) for x in best.payload_kp_per_s2],
                "payload_kd_per_s": [round(x, 4) for x in best.payload_kd_per_s],
                "uav_kp_n_m": best.uav_kp_n_m, "uav_kd_n_s_m": best.uav_kd_n_s_m}
        header = ("# Cascaded PD baseline (slung_env/control/pd.py), chosen by\n"
                  "# `python experiments/pd_tuning/tune_pd.py --out configs/controllers/pd.yaml`:"
                  " best of a\n"
                  f"# {len(results)}-point grid on a tuning set that is not an evaluation "
                  f"scenario (score {results[0][0]:.4f} m).\n")
        args.out.write_text(header + yaml.safe_dump(data, sort_keys=False))
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
