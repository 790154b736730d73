"""Command lines of the installed package (console scripts) and of scripts/*.py.

| console script | script | function |
|---|---|---|
| ``slung-evaluate`` | ``scripts/evaluate.py`` | ``evaluate_main`` |
| ``slung-train-ppo`` | ``scripts/train_ppo.py`` | ``train_ppo_main`` |
| ``slung-train-marl`` | ``scripts/train_marl.py`` | ``train_marl_main`` |
| ``slung-train-rllib`` | ``scripts/train_rllib.py`` | ``agents.rllib.cli.train_rllib_main`` |
| ``slung-reproduce`` | ``scripts/reproduce_paper.py`` | ``slung_env.reproduce.main`` |
| ``slung-robustness`` | ``scripts/robustness.py`` | ``agents.robustness_cli.main`` |

``python scripts/NAME.py`` and the console script take the same arguments (the RLlib one
needs the ``rllib`` extra and imports Ray only when it trains); the default training configs
and the shipped policies are the package's data files (``slung_env.resources``), so they work
from any directory.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import json
import shlex
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from agents.comparison import parse_entry, run_comparison
from agents.config import apply_overrides, load_config
from agents.policies import evaluate_any, make_controller_from_spec
from slung_env import resources
from slung_env.control.registry import CONTROLLER_NAMES
from slung_env.distribution import (
    EVALUATION_SEED_START,
    TaskDistribution,
    evaluate_distribution,
    format_distribution,
    write_report,
)
from slung_env.scenarios.scenario import scenario_names
from slung_env.viz.video import write_video

__all__ = ["evaluate_main", "train_ppo_main", "train_marl_main", "format_summary",
           "EVALUATE_DOC", "TRAIN_PPO_DOC", "TRAIN_MARL_DOC"]

EVALUATE_DOC = """\
Evaluate a controller on a scenario, or compare several over scenarios (design §10 metrics).

One run:

    slung-evaluate --controller dea-nominal --scenario figure8 [--seed 0]
        [--json OUT] [--plots DIR] [--video OUT.mp4]

On the tracking task's distribution (SlungLoad-v1's reference draws with full domain
randomisation; draw k is the env's reset(seed=S + k); success = no termination and no slack
event; slung_env.distribution):

    slung-evaluate --controller at-dea --distribution 24 [--seed 1000000] [--json OUT]
        [--workers 2] [--duration 20]

Seeds >= 1,000,000 are the evaluation range (the default S); training never uses them.

Comparison mode (one table for all entries x scenarios x seeds):

    slung-evaluate --compare at-dea dea pd \\
        ppo=ppo:agents/pretrained/ppo_shielded_hover.zip \\
        marl=marl:agents/pretrained/marl_hover.zip \\
        [--scenarios hover staircase ...] [--seeds 0 1] [--out results/comparison] [--no-plots]
        [--videos] [--workers 2] [--update] [--distribution N [--seed S]]

(``python scripts/evaluate.py`` takes the same arguments.)

Controllers: see ``slung_env.control.registry``, or saved policies (``ppo:PATH``,
``ppo+shield:PATH``, ``ppo-shield:PATH``, ``marl:PATH``, ``rllib:DIR``, see
``agents.policies``); a PATH
that is a bare name (``ppo:ppo_shielded_hover``, ``marl:marl_hover``) is a policy shipped
with the package. Comparison entries may be labelled ``LABEL=SPEC``. Scenarios:
configs/scenarios/*.yaml (comparison default: all). The comparison writes
OUT/comparison.{md,csv,json}, OUT/plots/ and, with ``--videos``,
OUT/videos/<scenario>_<label>.mp4 of the first seed (``agents.comparison``). --update re-runs
only the given entries and merges them into the table already in --out (no plots).
--distribution N adds each entry's success rate on N task draws (seeds S .. S + N - 1).
Videos render offscreen: set ``MUJOCO_GL=egl`` on a machine without a display.
"""

TRAIN_PPO_DOC = """\
Train shielded single-agent PPO on SlungLoad-v0 or SlungLoad-v1.

    slung-train-ppo [--config configs/training/ppo_shielded_hover.yaml]
        [--out runs/ppo_hover] [--timesteps N] [--seed N] [--n-envs N] [--vec-env dummy]
        [--no-shield] [--resume runs/ppo_hover/checkpoints/model_250000_steps.zip]
        [--no-progress] [--no-bc]

A config with a ``bc`` section (e.g. configs/training/dagger_track.yaml) first clones the env's
expert (AT-DEA) by BC / DAgger, then fine-tunes with PPO (agents/imitation.py); --no-bc
trains the same config by PPO alone. A ``lagrangian`` section (e.g.
experiments/saferl_hover/saferl_lagrangian.yaml) trains on r - lambda * info["cost"] with lambda
updated by dual ascent after each rollout (agents/lagrangian.py; lagrangian.json in --out).

(``python scripts/train_ppo.py`` takes the same arguments; the default --config is the
shipped configs/training/ppo_shielded_hover.yaml.)

Writes the model (model.zip + model.yaml + model_obs_norm.npz + model_vecnormalize.pkl),
best_model.zip, checkpoints/, TensorBoard logs (tb/; `tensorboard --logdir OUT/tb`), the
closed-loop learning curve (curve.json) and the hard-limit counts (model_summary.json) to
--out; see agents/training.py. --resume continues the same run (same --out) from a checkpoint.
"""

TRAIN_MARL_DOC = """\
Train one shared per-vehicle PPO policy on the PettingZoo env (SuperSuit parameter sharing).

    slung-train-marl [--config configs/training/marl_hover.yaml]
        [--out runs/marl_hover] [--timesteps N] [--seed N] [--n-envs N] [--no-shield]
        [--resume runs/marl_hover/checkpoints/model_200000_steps.zip] [--no-progress]
        [--no-bc]

(``python scripts/train_marl.py`` takes the same arguments.) A config with a ``bc`` section
(e.g. configs/training/dagger_marl_track.yaml) clones the env's expert (AT-DEA) into the shared
policy by DAgger first (agents/imitation.py); --no-bc trains it by PPO alone.

Timesteps count agent-steps (2 per env step); outputs as slung-train-ppo (agents/marl.py).
"""


# --------------------------------------------------------------------------- evaluate
def format_summary(s: dict[str, Any]) -> str:
    """The human-readable report of one ``slung_env.evaluation.evaluate`` summary."""
    r, m = s["rmse_m"], s["max_abs_error_m"]
    lines = [
        f"{s['controller']} on {s['scenario']} (seed {s['seed']}, {s['cycles']} cycles"
        + (f", TERMINATED: {s['terminated']}" if s["terminated"] else "") + ")",
        "| axis | RMSE (m) | max abs error (m) |",
        "|---|---|---|",
        *(f"| {a} | {r[a]:.4f} | {m[a]:.4f} |" for a in ("x", "y", "z")),
        f"tension (N): min {s['tension_n']['min']:.3f}, max {s['tension_n']['max']:.3f}; "
        f"slack events {s['slack_events']}; outside [T_min, T_max] "
        f"{s['tension_outside_time_s']:.2f} s",
        f"swing from hover formation (deg): max {s['swing_deg']['max']:.2f}, rms "
        f"{s['swing_deg']['rms']:.2f}; from reference formation: max "
        f"{s['swing_from_reference_deg']['max']:.2f}",
        f"thrust max {s['thrust_n']['max']:.2f} N, tilt max {s['tilt_deg']['max']:.1f} deg, "
        f"saturation {100 * s['saturation_fraction']:.2f} %",
        "controller time (us): mean {mean:.1f}, median {median:.1f}, p99 {p99:.1f}, "
        "max {max:.1f}".format(**s["timing_us"]) + f"; 5 ms misses {s['deadline_misses']}",
    ]
    q = s["qp"]
    if q["mean_us"] is not None:
        lines.append(f"QP: mean {q['mean_us']:.1f} us, {q['mean_iterations']:.1f} iterations "
                     f"mean, {q['max_iterations']} max, fallbacks {q['fallbacks']}, "
                     f"active {100 * q['activation_rate']:.1f} % of cycles")
    return "\n".join(lines)


def _evaluate_one(args: argparse.Namespace) -> None:
    summary, log = evaluate_any(args.controller, args.scenario, seed=args.seed)
    print(format_summary(summary))
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(summary, indent=2))
    if args.plots:
        from slung_env.viz.plots import plot_all
        for p in plot_all([log], args.plots, prefix=f"{args.scenario}_{args.controller}"):
            print(f"wrote {p}")
    if args.video:
        print(f"wrote {write_video(log, args.video)}")


def _evaluate_distribution(args: argparse.Namespace) -> None:
    dist = TaskDistribution()
    factory = functools.partial(make_controller_from_spec, args.controller, dist.params)
    report = evaluate_distribution(factory, args.distribution, args.seed, distribution=dist,
                                   duration_s=args.duration, label=args.controller,
                                   workers=args.workers)
    print(format_distribution(report))
    if args.json:
        print(f"wrote {write_report(report, args.json)}")


def _compare(args: argparse.Namespace, ap: argparse.ArgumentParser, command: str) -> None:
    if args.no_scenarios and not (args.update and args.distribution is not None):
        ap.error("--no-scenarios needs --update and --distribution N (it only adds the "
                 "entries' distribution rows to the table in --out)")
    scenarios = [] if args.no_scenarios else (args.scenarios or list(scenario_names()))
    unknown = sorted(set(scenarios) - set(scenario_names()))
    if unknown:
        ap.error(f"unknown scenario(s) {unknown}; available: {', '.join(scenario_names())}")
    t0 = time.perf_counter()
    entries = [parse_entry(p) for p in args.compare]
    if args.update and args.videos:
        ap.error("--update writes no plots or videos (they would show only these entries)")
    run_comparison(entries, scenarios, args.seeds, args.out, plots=not args.no_plots,
                   videos=args.videos, command=command, workers=args.workers,
                   update=args.update, distribution=args.distribution,
                   distribution_seed=args.seed, distribution_duration_s=args.duration)
    print(f"wrote {args.out}/comparison.{{md,csv,json}} in {time.perf_counter() - t0:.0f} s")


def evaluate_main(argv: Sequence[str] | None = None, command_name: str = "slung-evaluate"
                  ) -> None:
    """``slung-evaluate`` / scripts/evaluate.py.

    Args:
        argv: the arguments (default ``sys.argv[1:]``).
        command_name: how the command was called, recorded in the comparison's
            "Regenerate with" line.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = argparse.ArgumentParser(description=EVALUATE_DOC,
                                 formatter_class=argparse.RawTextHelpFormatter)
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--controller",
                      help=", ".join(CONTROLLER_NAMES) + ", or a saved policy: ppo:PATH, "
                      "ppo+shield:PATH, ppo-shield:PATH (without the shield), marl:PATH, "
                      "rllib:DIR (an exported RLlib policy)")
    mode.add_argument("--compare", nargs="+", metavar="[LABEL=]SPEC",
                      help="comparison mode: controllers / policy specs to compare")
    one = ap.add_argument_group("one run (--controller)")
    one.add_argument("--scenario", help=", ".join(scenario_names()))
    one.add_argument("--seed", type=int, default=None,
                     help="the run's seed (default 0); with --distribution the first draw's "
                          f"(default {EVALUATION_SEED_START}, the evaluation range's start)")
    one.add_argument("--json", type=Path, default=None, help="write the summary here")
    one.add_argument("--plots", type=Path, default=None, help="write figures to this folder")
    one.add_argument("--video", type=Path, default=None, help="write an MP4 of the run here")
    task = ap.add_argument_group("task distribution (with --controller or --compare)")
    task.add_argument("--distribution", type=int, default=None, metavar="N",
                      help="fly N draws of the tracking task, seeds --seed .. --seed + N - 1 "
                           "(with --compare: add each entry's success rate on them)")
    task.add_argument("--duration", type=float, default=None, metavar="S",
                      help="episode length in s (default: the env's, 20 s)")
    many = ap.add_argument_group("comparison mode (--compare)")
    many.add_argument("--scenarios", nargs="+", default=None, help="default: all")
    many.add_argument("--seeds", nargs="+", type=int, default=[0])
    many.add_argument("--out", type=Path, default=Path("results/comparison"))
    many.add_argument("--no-scenarios", action="store_true",
                      help="with --update --distribution N: fly only the distribution, "
                           "keep the scenario rows")
    many.add_argument("--no-plots", action="store_true")
    many.add_argument("--videos", action="store_true", help="one MP4 per scenario and entry")
    many.add_argument("--update", action="store_true",
                      help="merge into the table in --out: these entries' rows replaced or "
                           "added, the others kept (no plots)")
    ap.add_argument("--workers", type=int, default=1,
                    help="processes for the runs (results do not depend on it; the "
                         "wall-clock timing columns do when they share cores)")
    args = ap.parse_args(argv)
    if args.workers < 1:
        ap.error(f"--workers must be >= 1; got {args.workers}")
    if args.distribution is not None:
        if args.distribution < 1:
            ap.error(f"--distribution must be >= 1 (draws); got {args.distribution}")
        if args.seed is None:
            args.seed = EVALUATION_SEED_START
        elif args.seed < 0:
            ap.error(f"--seed must be >= 0; got {args.seed}")
        if args.duration is not None and not args.duration > 0:
            ap.error(f"--duration must be > 0 (s); got {args.duration}")
    else:
        if args.duration is not None:
            ap.error("--duration sets the episode length of --distribution")
        if args.seed is None:
            args.seed = 0
    if args.controller is not None and args.distribution is not None:
        if args.scenario is not None or args.plots or args.video:
            ap.error("--distribution flies the task's draws: it takes no --scenario, --plots "
                     "or --video")
        _evaluate_distribution(args)
    elif args.controller is not None:
        if args.scenario is None:
            ap.error("--controller needs --scenario (or --distribution N)")
        _evaluate_one(args)
    else:
        if args.scenario is not None:
            ap.error("--compare takes --scenarios (plural), not --scenario")
        _compare(args, ap, f"{command_name} " + " ".join(shlex.quote(a) for a in argv))


# --------------------------------------------------------------------------- train
#: Top-level modules of the ``train`` extra the trainers import.
_TRAIN_EXTRA = ("stable_baselines3", "torch", "supersuit", "tensorboard", "tqdm", "rich")


def _train_main(algo: str, doc: str, default_config: str, default_out: Path,
                argv: Sequence[str] | None) -> None:
    """The shared command line of the two trainers."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--config", type=Path, default=None,
                    help=f"training YAML (default: the shipped configs/{default_config})")
    ap.add_argument("--out", type=Path, default=default_out)
    ap.add_argument("--timesteps", type=int, default=None, help="total (agent-)steps")
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--n-envs", type=int, default=None)
    ap.add_argument("--vec-env", choices=("subproc", "dummy", "native"), default=None)
    ap.add_argument("--no-shield", action="store_true", help="train without SafetyProjection")
    ap.add_argument("--resume", type=Path, default=None, help="checkpoint .zip to continue")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    ap.add_argument("--no-bc", action="store_true",
                    help="ignore the config's behaviour-cloning warm start (pure RL)")
    args = ap.parse_args(argv)
    config = args.config if args.config is not None else resources.config_file(default_config)
    cfg = apply_overrides(load_config(config), total_timesteps=args.timesteps,
                          seed=args.seed, n_envs=args.n_envs, vec_env=args.vec_env,
                          shield=False if args.no_shield else None)
    if cfg.algo != algo:
        ap.error(f"{config} is an algo {cfg.algo!r} config; this script trains {algo!r}")
    if cfg.bc is not None and args.no_bc:
        cfg = dataclasses.replace(cfg, bc=None)
    use_bc = cfg.bc is not None and args.resume is None
    try:
        if use_bc:
            from agents.imitation import train_with_bc
        elif algo == "ppo":
            from agents.ppo import train
        else:
            from agents.marl import train
    except ImportError as e:
        missing = (e.name or "").split(".")[0]
        if missing not in _TRAIN_EXTRA:
            raise
        ap.error(f"training needs the train extra ({missing} is missing): "
                 "pip install 'slung-env[train]'")
    if use_bc:
        vec_env = None
        if algo == "marl":
            from agents.marl import make_vec_env as vec_env
        summary = train_with_bc(cfg, args.out, progress_bar=not args.no_progress,
                                make_vec_env=vec_env)
        summary.pop("curve", None)
        print(json.dumps(summary, indent=1))
        return
    summary = train(cfg, args.out, resume=args.resume, progress_bar=not args.no_progress)
    summary.pop("curve", None)
    print(json.dumps(summary, indent=1))


def train_ppo_main(argv: Sequence[str] | None = None) -> None:
    """``slung-train-ppo`` / scripts/train_ppo.py."""
    _train_main("ppo", TRAIN_PPO_DOC, "training/ppo_shielded_hover.yaml",
                Path("runs/ppo_hover"), argv)


def train_marl_main(argv: Sequence[str] | None = None) -> None:
    """``slung-train-marl`` / scripts/train_marl.py."""
    _train_main("marl", TRAIN_MARL_DOC, "training/marl_hover.yaml", Path("runs/marl_hover"),
                argv)
