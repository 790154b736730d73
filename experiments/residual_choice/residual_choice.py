"""The choice of ``dagger_residual_track`` among DAgger rounds, on training-type draws only.

    python experiments/residual_choice/residual_choice.py --out choice.json \
        --sets experiments/residual_choice/residual_track_disturbance.yaml \
        configs/training/dagger_residual_track.yaml:runs/dagger_residual_track/bc_round_3.zip \
        configs/training/dagger_residual_track.yaml:zero \
        configs/training/dagger_residual_track.yaml:teacher

Each candidate ``CONFIG:MODEL`` flies through its own config's interface (residual scale,
observation, shield) on three sets of episodes, drawn from the tracking references and
domain randomisation of ``--sets`` (default: the candidate's own config), so that every
candidate flies the same episodes:

- **M** (the mix): those references and that randomisation with ``nominal_fraction`` 0,
  12 episodes, env seeds 2000-2011 (the training runs validate on 1000-1003);
- **N** (nominal): the same references with the randomisation off (nominal plant, no wind,
  no noise), 8 episodes, env seeds 3000-3007;
- **N2** (nominal, fast): Lissajous references only, periods 3-6 s, randomisation off,
  8 episodes, env seeds 5000-5007.

``MODEL`` ``zero`` is AT-DEA alone (a zero residual), ``teacher`` the env's privileged
expert (``info["expert_action"]`` with the config's ``expert_model``). Printed per candidate:
the mean of the per-episode RMS payload position errors (m; ``agents.checkpoint_eval.fly``),
the per-episode values and the crashes. The rule ``dagger_residual_track`` was shipped by:
the lowest M mean among candidates with no more crashes on M than AT-DEA and N and N2 means
at most 1.10 x AT-DEA's (the bar on the nominal staircase and figure-eight is +10 %). M and
N were fixed before any candidate was flown; N2 joined after the first pick, which passed M
and N, lost the load on the held-out figure-eight. The held-out scenarios are never flown
here.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

import numpy as np

from agents.checkpoint_eval import fly, load_checkpoint
from agents.common import vecnormalize_for
from agents.config import TrainingConfig, load_config


def choice_sets(cfg: TrainingConfig, sets: TrainingConfig | None = None
                ) -> tuple[TrainingConfig, TrainingConfig, TrainingConfig]:
    """(M, N, N2): ``cfg`` flying ``sets``' references (default: its own) with their
    randomisation at ``nominal_fraction`` 0, with it off, and Lissajous-only with it off."""
    src = (sets or cfg).env
    dr = src.domain_randomization
    dr = {k: v for k, v in dr.items() if k != "nominal_fraction"} if isinstance(dr, dict) else dr
    fast = {**(src.tracking or {}), "weights": {"waypoints": 0.0, "lissajous": 1.0,
                                                "hover": 0.0},
            "lissajous": {**((src.tracking or {}).get("lissajous") or {}),
                          "period_s": [3.0, 6.0]}}

    def flying(tracking, randomization):
        return dataclasses.replace(cfg, env=dataclasses.replace(
            cfg.env, tracking=tracking, domain_randomization=randomization))
    return (flying(src.tracking, dr), flying(src.tracking, False), flying(fast, False))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("candidates", nargs="+", help="CONFIG:MODEL (MODEL: a .zip, zero, teacher)")
    ap.add_argument("--out", type=Path, required=True, help="JSON file (appended to)")
    ap.add_argument("--sets", type=Path, default=None,
                    help="config whose references and randomisation define M, N, N2")
    ap.add_argument("--only", nargs="*", default=None, choices=["M", "N", "N2"],
                    help="fly only these sets (default: all three)")
    args = ap.parse_args()
    sets_cfg = load_config(args.sets) if args.sets else None
    rows = json.loads(args.out.read_text()) if args.out.is_file() else []
    plan = (("M", 12, 2000), ("N", 8, 3000), ("N2", 8, 5000))
    for spec in args.candidates:
        cfg_path, model = spec.rsplit(":", 1)
        cfgs = dict(zip(("M", "N", "N2"), choice_sets(load_config(cfg_path), sets_cfg),
                        strict=True))
        t0 = time.time()
        policy = (None if model in ("zero", "teacher")
                  else load_checkpoint(Path(model), vecnormalize_for(Path(model))))
        row = {"config": cfg_path, "candidate": model}
        for name, episodes, seed0 in plan:
            if args.only and name not in args.only:
                continue
            r = fly(cfgs[name], policy, episodes, seed0, expert=model == "teacher")
            row.update({f"{name}_mean": round(float(np.mean(r["episode_rmse_m"])), 5),
                        f"{name}_crashes": r["crashes"], name: r["episode_rmse_m"]})
        row["wall_s"] = round(time.time() - t0)
        rows.append(row)
        print(json.dumps(rows[-1]), flush=True)
        args.out.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
