"""Training-distribution tracking error of a run's checkpoints (single-agent or per-vehicle).

    python experiments/rl_tracking_chain/tracking_curve.py \
        --config experiments/rl_tracking_chain/ppo_track_stage3.yaml \
        --run runs/ppo_track_stage3 [--episodes 8] [--seed0 1000] [--json OUT]

Every checkpoint ``RUN/checkpoints/model_<n>_steps.zip`` (and ``RUN/model.zip``, and with
``ppo.init_from`` the warm-started policy before training, as step 0) flies the
same ``--episodes`` episodes of the training env (``cfg.env``: random tracking references
and domain randomisation, shielded; env seeds ``seed0 .. seed0 + episodes - 1``, never a
scripted scenario) with its deterministic action; the base row ("at-dea" in residual mode,
"feedforward" in feed-forward mode, "hover-thrust" in thrust mode) is the same env with a
zero action. ``algo: marl`` runs fly the PettingZoo env with the shared policy acting for
both vehicles (``agents.checkpoint_eval.fly``). Reported per policy: the RMS of the true
payload position error over all steps of all episodes (m, ``info["position_error_m"]``),
the per-episode RMS, and crashes.
This is what checkpoints are chosen on: never a held-out scenario.
The wall time of a checkpoint is its file's modification time minus the run's start
(``RUN/config.yaml``'s modification time).
"""

from __future__ import annotations

import argparse
import json
import re
from pathlib import Path

from agents.checkpoint_eval import fly, load_checkpoint
from agents.config import load_config
from agents.policies import ObsNormalizer


def initial(cfg):
    """The run's policy before its first update: ``ppo.init_from``'s warm start, with the
    observation statistics it starts from (``agents.warm_start``)."""
    import torch

    from agents.common import make_vec_env as single_agent_vec_env
    from agents.training import build_model, wrap_normalize
    torch.set_num_threads(1)
    if cfg.algo == "marl":
        from agents.marl import make_vec_env
    else:
        make_vec_env = single_agent_vec_env
    venv = wrap_normalize(cfg, make_vec_env(cfg), None)
    model = build_model(cfg, venv, None)
    norm = ObsNormalizer.from_vecnormalize(venv)
    venv.close()
    def policy(obs):
        return model.predict(norm(obs) if norm is not None else obs, deterministic=True)[0]
    return policy


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, required=True)
    ap.add_argument("--run", type=Path, required=True)
    ap.add_argument("--episodes", type=int, default=8)
    ap.add_argument("--seed0", type=int, default=1000)
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--skip-base", action="store_true",
                    help="do not fly the zero action (the action origin alone)")
    ap.add_argument("--steps", type=int, nargs="*", default=None,
                    help="only these checkpoints (timesteps); default: all")
    args = ap.parse_args()
    cfg = load_config(args.config)
    t0 = (args.run / "config.yaml").stat().st_mtime
    rows = []
    if not args.skip_base:
        r = fly(cfg, None, args.episodes, args.seed0)
        base = {"residual": "at-dea", "feedforward": "feedforward"}.get(cfg.env.action_mode,
                                                                         "hover-thrust")
        rows.append({"policy": base, "timesteps": 0, "wall_s": 0.0, **r})
        print(json.dumps(rows[-1]), flush=True)
    if cfg.ppo.init_from is not None and (args.steps is None or 0 in args.steps):
        rows.append({"policy": f"init_from {cfg.ppo.init_from}", "timesteps": 0, "wall_s": 0.0,
                     **fly(cfg, initial(cfg), args.episodes, args.seed0)})
        print(json.dumps(rows[-1]), flush=True)
    ckpts = []
    for p in (args.run / "checkpoints").glob("model_*_steps.zip"):
        n = int(re.search(r"model_(\d+)_steps", p.name).group(1))
        ckpts.append((n, p, p.with_name(f"model_vecnormalize_{n}_steps.pkl")))
    final = args.run / "model.zip"
    if final.is_file():
        summ = json.loads((args.run / "model_summary.json").read_text())
        ckpts.append((summ["timesteps"], final, args.run / "model_vecnormalize.pkl"))
    if args.steps is not None:
        ckpts = [c for c in ckpts if c[0] in args.steps]
    for n, p, vn in sorted(ckpts, key=lambda c: c[0]):
        r = fly(cfg, load_checkpoint(p, vn), args.episodes, args.seed0)
        rows.append({"policy": p.name, "timesteps": n,
                     "wall_s": round(p.stat().st_mtime - t0, 1), **r})
        print(json.dumps(rows[-1]), flush=True)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
