"""Benchmark SB3 PPO end to end on the shipped training configs, shielded (SPEC 11).

    python benchmarks/bench_training.py [--tasks tracking hover] [--n-envs 16]
        [--repeats 3] [--variants default piqp_refined] [--counter-from-infos] [--json OUT]

For each task, the shipped config (``tracking``: ``configs/training/ppo_track.yaml``, its
``ppo`` section and env; ``hover``: ``configs/training/ppo_shielded_hover.yaml``) is trained
as ``scripts/train_ppo.py`` would train it with ``train.vec_env: native``: the native
vector env with ``--n-envs`` sub-envs (one ``mujoco.batch`` on all CPUs), each shielded by
the safety projection and followed by the hard-limit monitor, ``VecMonitor`` and
``VecNormalize``, and SB3's PPO from ``agents.training.build_model`` (the config's network,
n_steps, batch size, n_epochs, target_kl; torch on 1 thread). A repeat is one ``learn`` call
of one rollout (``n_steps x n_envs`` env steps) and its update; the first call of each
variant (env reset, first rollout) is a warm-up reported apart.

Reported per task and shield variant (medians over repeats), in env steps/s end to end and
as microseconds per env step:

- ``collection``: ``PPO.collect_rollouts`` (env steps, policy inference, buffer,
  normalisation), of which
  - ``env``: the SB3 vec env's ``step_wait`` (physics, observation, reward, shield, monitor),
    of which ``shield``: the ``VectorSafetyProjection`` batch hook (the rows and fast-path
    check of all sub-envs in one call, then a QP for each infeasible command;
    ``qp_fraction``: the share of the checked commands that solved the QP, the others took
    the feasible fast path),
  - ``inference``: the policy's forward passes during collection,
  - ``counter``: the trainer's ``HardLimitCounter`` callback after every vec env step
    (from the step's arrays; ``--counter-from-infos``: from the N per-env info dicts),
- ``updates``: ``PPO.train`` (the gradient steps of all epochs; ``target_kl`` may stop the
  epochs early, as in training: ``epochs_run`` says how many ran).

Shield variants (``ProjectionConfig`` overrides of ``configs/controllers/safety.yaml``),
timed in alternating rounds of the same run: ``default`` (the file: daqp warm-started first,
piqp + daqp refinement when daqp fails) and ``piqp_refined`` (``daqp_first: false``: piqp
then the daqp refinement on every solve). Never asserted in tests.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import json
import os
import platform
import statistics
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import torch
from stable_baselines3.common.vec_env import VecMonitor

from agents.asymmetric import PrivilegedCritic
from agents.common import KEPT_INFO, BatchHardLimitMonitor, slim_info
from agents.config import TrainingConfig, apply_overrides, load_config
from agents.training import HardLimitCounter, build_model, wrap_normalize
from slung_env import resources
from slung_env.vector.safety import VectorSafetyProjection
from slung_env.vector.sb3 import make_sb3_vec_env

TASKS = {"tracking": "training/ppo_track.yaml", "hover": "training/ppo_shielded_hover.yaml"}
VARIANTS: dict[str, dict[str, Any]] = {"default": {}, "piqp_refined": {"daqp_first": False}}
TARGET_STEPS_PER_S = 8000.0
PHASES = ("collection", "env", "shield", "inference", "counter", "updates")


class _Clock:
    """Accumulated wall time (s) per phase; ``timed`` wraps a callable into a phase."""

    def __init__(self) -> None:
        self.total = dict.fromkeys(PHASES, 0.0)
        self.calls = dict.fromkeys(PHASES, 0)
        self.checks = 0  # sub-env commands the shield checked
        self.qp_solves = 0  # of them, those that solved the QP (not the feasible fast path)

    def reset(self) -> None:
        for k in PHASES:
            self.total[k] = 0.0
            self.calls[k] = 0
        self.checks = 0
        self.qp_solves = 0

    def timed_shield(self, call: Callable[..., Any]) -> Callable[..., Any]:
        """``VectorSafetyProjection.__call__`` (the batch hook) timed as ``shield``,
        counting the sub-env commands it checked and the QPs it solved."""
        timed = self.timed("shield", call)

        @functools.wraps(call)
        def wrapper(hook: Any, batch: Any) -> Any:
            res = timed(hook, batch)
            self.checks += int(batch.stepping.sum())
            self.qp_solves += int((res.info["safety_iterations"] > 0).sum())
            return res
        return wrapper

    def timed(self, phase: str, fn: Callable[..., Any]) -> Callable[..., Any]:
        @functools.wraps(fn)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            t = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                self.total[phase] += time.perf_counter() - t
                self.calls[phase] += 1
        return wrapper


def _cpus() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else \
        (os.cpu_count() or 1)


def shipped_config(task: str, n_envs: int, n_steps: int | None = None) -> TrainingConfig:
    """The task's shipped training config with ``vec_env: native`` and ``n_envs`` envs
    (``n_steps``: a shorter rollout for a quick check; None keeps the config's)."""
    cfg = load_config(resources.config_file(TASKS[task]))
    if not cfg.env.shield:
        raise ValueError(f"{TASKS[task]} does not train shielded")
    cfg = apply_overrides(cfg, n_envs=n_envs, vec_env="native")
    if n_steps is not None:
        cfg = dataclasses.replace(cfg, ppo=dataclasses.replace(cfg.ppo, n_steps=n_steps))
    return cfg


def native_vec_env(cfg: TrainingConfig, shield_config: dict[str, Any]) -> Any:
    """``agents.common.make_vec_env``'s native branch, with the shield's ``ProjectionConfig``
    overrides ``shield_config``: ``VectorSafetyProjection``, then the
    ``BatchHardLimitMonitor``."""
    venv = make_sb3_vec_env(cfg.env.env_kwargs(), cfg.train.n_envs, cfg.train.seed,
                            env_id=cfg.env.env_id, shield=True,
                            shield_config=dict(shield_config) or None,
                            shield_penalty_per_n=cfg.env.shield_penalty_per_n,
                            batch_hook_factories=(BatchHardLimitMonitor,),
                            info_keys=KEPT_INFO, info_filter=slim_info)
    return venv, VecMonitor(venv)


class _Run:
    """One task x shield variant: its env, model and clocks."""

    def __init__(self, cfg: TrainingConfig, shield_config: dict[str, Any],
                 clock: _Clock, counter_from_infos: bool = False) -> None:
        self.cfg = cfg
        self.clock = clock
        self.sb3_env, venv = native_vec_env(cfg, shield_config)
        if cfg.ppo.privileged_critic:  # as agents.ppo: below VecNormalize
            venv = PrivilegedCritic(venv)
        venv = wrap_normalize(cfg, venv, None)
        self.model = build_model(cfg, venv, None)  # sets torch to 1 thread
        m = self.model
        self.sb3_env.step_wait = clock.timed("env", self.sb3_env.step_wait)
        m.collect_rollouts = clock.timed("collection", m.collect_rollouts)
        m.train = clock.timed("updates", m.train)
        m.policy.forward = clock.timed("inference", m.policy.forward)
        self.gradient_steps = 0
        step = m.policy.optimizer.step

        def counted_step(*args: Any, **kwargs: Any) -> Any:
            self.gradient_steps += 1
            return step(*args, **kwargs)
        m.policy.optimizer.step = counted_step
        self.rollout = cfg.ppo.n_steps * cfg.train.n_envs
        self.first = True
        self.counter = HardLimitCounter()
        self.counter._on_step = clock.timed("counter", self.counter._on_step)
        if counter_from_infos:  # the counter's per-dict path
            init = self.counter._init_callback

            def infos_only() -> None:
                init()
                self.counter._rows_env = None
            self.counter._init_callback = infos_only

    def learn(self) -> dict[str, Any]:
        """One rollout and its update; figures of this call."""
        self.clock.reset()
        self.gradient_steps = 0
        t = time.perf_counter()
        self.model.learn(total_timesteps=self.rollout, reset_num_timesteps=self.first,
                         callback=self.counter)
        wall = time.perf_counter() - t
        self.first = False
        tot = self.clock.total
        n = self.rollout
        out: dict[str, Any] = {"env_steps": n, "wall_s": wall, "steps_per_s": n / wall}
        us = {k: 1e6 * tot[k] / n for k in PHASES}
        us["env_excluding_shield"] = us["env"] - us["shield"]
        us["collection_other"] = (us["collection"] - us["env"] - us["inference"]
                                  - us["counter"])
        us["other"] = 1e6 * wall / n - us["collection"] - us["updates"]
        out["us_per_env_step"] = us
        out["share"] = {k: tot[k] / wall for k in PHASES}
        out["collection_steps_per_s"] = n / tot["collection"]
        out["update_s"] = tot["updates"]
        out["shield_checks"] = self.clock.checks
        out["qp_fraction"] = self.clock.qp_solves / max(self.clock.checks, 1)
        out["gradient_steps"] = self.gradient_steps
        batches = -(-n // self.cfg.ppo.batch_size)  # per epoch
        out["epochs_run"] = self.gradient_steps / batches
        out["ms_per_gradient_step"] = (1e3 * tot["updates"] / self.gradient_steps
                                       if self.gradient_steps else None)
        return out


def _median_figures(runs: list[dict[str, Any]]) -> dict[str, Any]:
    med: dict[str, Any] = {"steps_per_s": statistics.median(r["steps_per_s"] for r in runs),
                           "collection_steps_per_s": statistics.median(
                               r["collection_steps_per_s"] for r in runs)}
    med["us_per_env_step"] = {k: statistics.median(r["us_per_env_step"][k] for r in runs)
                              for k in runs[0]["us_per_env_step"]}
    med["shield_checks_per_env_step"] = statistics.median(
        r["shield_checks"] / r["env_steps"] for r in runs)
    med["epochs_run"] = statistics.median(r["epochs_run"] for r in runs)
    med["qp_fraction"] = statistics.median(r["qp_fraction"] for r in runs)
    med["ms_per_gradient_step"] = statistics.median(
        r["ms_per_gradient_step"] or 0.0 for r in runs)
    return med


def bench(tasks: list[str], n_envs: int, repeats: int, variants: list[str],
          n_steps: int | None = None, counter_from_infos: bool = False) -> dict[str, Any]:
    clock = _Clock()
    VectorSafetyProjection.__call__ = clock.timed_shield(VectorSafetyProjection.__call__)
    out: dict[str, Any] = {"n_envs": n_envs, "repeats": repeats, "threads": _cpus(),
                           "torch_threads": None, "target_steps_per_s": TARGET_STEPS_PER_S,
                           "counter_from_infos": counter_from_infos,
                           "python": platform.python_version(),
                           "machine": platform.machine(), "tasks": {}}
    for task in tasks:
        cfg = shipped_config(task, n_envs, n_steps)
        runs = {v: _Run(cfg, VARIANTS[v], clock, counter_from_infos) for v in variants}
        out["torch_threads"] = torch.get_num_threads()
        warmup = {v: r.learn() for v, r in runs.items()}
        timed: dict[str, list[dict[str, Any]]] = {v: [] for v in variants}
        for _ in range(repeats):  # alternating rounds: a load change hits every variant
            for v, r in runs.items():
                timed[v].append(r.learn())
        p = cfg.ppo
        out["tasks"][task] = {
            "config": TASKS[task], "env_id": cfg.env.env_id, "net_arch": list(p.net_arch),
            "mirror_equivariant": p.mirror_equivariant, "n_steps": p.n_steps,
            "batch_size": p.batch_size, "n_epochs": p.n_epochs, "target_kl": p.target_kl,
            "rollout_env_steps": p.n_steps * n_envs,
            "variants": {v: {"median": _median_figures(timed[v]), "runs": timed[v],
                             "warmup": warmup[v]} for v in variants}}
        for r in runs.values():
            r.model.get_env().close()
    out["load_average"] = os.getloadavg()
    return out


def _print(r: dict[str, Any]) -> None:
    print(f"N = {r['n_envs']} sub-envs, {r['threads']} batch threads, torch "
          f"{r['torch_threads']} thread(s), {r['repeats']} repeats; load "
          + ", ".join(f"{x:.1f}" for x in r["load_average"]))
    for task, t in r["tasks"].items():
        print(f"\n{task}: {t['config']} ({t['env_id']}, net {t['net_arch']}"
              f"{', mirror' if t['mirror_equivariant'] else ''}, n_steps {t['n_steps']}, "
              f"batch {t['batch_size']}, {t['n_epochs']} epochs, target_kl {t['target_kl']})")
        print(f"  {'variant':14s} {'steps/s':>8s} {'collect/s':>9s}   us per env step: "
              f"{'env':>6s} {'shield':>6s} {'infer':>6s} {'count':>6s} {'c.other':>7s} "
              f"{'update':>6s} "
              f"{'other':>6s}  epochs  ms/grad step  QP share")
        for v, fig in t["variants"].items():
            m = fig["median"]
            us = m["us_per_env_step"]
            print(f"  {v:14s} {m['steps_per_s']:>8,.0f} {m['collection_steps_per_s']:>9,.0f}"
                  f"   {'':16s}{us['env_excluding_shield']:>6.1f} {us['shield']:>6.1f} "
                  f"{us['inference']:>6.1f} {us['counter']:>6.1f} "
                  f"{us['collection_other']:>7.1f} "
                  f"{us['updates']:>6.1f} {us['other']:>6.1f}  "
                  f"{m['epochs_run']:>6.2f}  {m['ms_per_gradient_step']:>12.2f}  "
                  f"{100 * m['qp_fraction']:.1f} %")
        print(f"  (target >= {r['target_steps_per_s']:,.0f} env steps/s end to end; 'env' "
              "excludes the shield)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--tasks", nargs="+", choices=sorted(TASKS), default=list(TASKS))
    ap.add_argument("--n-envs", type=int, default=16)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--variants", nargs="+", choices=list(VARIANTS), default=list(VARIANTS))
    ap.add_argument("--n-steps", type=int, default=None,
                    help="rollout length per env for a quick check (default: the config's)")
    ap.add_argument("--counter-from-infos", action="store_true",
                    help="time the training counter reading the N per-env info dicts")
    ap.add_argument("--json", type=str, default=None, help="write the figures to this file")
    args = ap.parse_args()
    np.seterr(all="ignore")
    r = bench(args.tasks, args.n_envs, args.repeats, args.variants, args.n_steps,
              args.counter_from_infos)
    _print(r)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(r, f, indent=2)


if __name__ == "__main__":
    main()
