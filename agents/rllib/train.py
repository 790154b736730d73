"""The RLlib training loop: Ray start / join, iterations, evaluation, checkpoints, resume.

``train(cfg, out_dir)`` builds RLlib PPO from ``cfg`` (``agents.rllib.algo``) and calls
``Algorithm.train()`` until ``train.total_env_steps`` env steps are sampled. Files written
into ``out_dir``:

| file | content |
|---|---|
| ``config.yaml`` | the run's config |
| ``checkpoints/step_<N>/`` | full RLlib checkpoints (``Algorithm.save_to_path``; resume) |
| ``policy/`` | the final exported actor (``agents.rllib.export``; evaluate with |
|  | ``scripts/evaluate.py --controller rllib:OUT/policy``) |
| ``best_policy/`` | the exported actor of the evaluation with the lowest max-axis RMSE |
| ``curve.json`` | closed-loop evaluations: env steps, wall time, RMSE per axis |
| ``progress.jsonl`` | one line per iteration: steps, return, losses, throughput |
| ``tb/`` | TensorBoard scalars (``tensorboard --logdir OUT/tb``) |

Each evaluation exports the current actor and runs ``slung_env.evaluation.evaluate`` on
``train.eval_scenario`` (the numbers ``scripts/evaluate.py`` prints for the same policy).
Wall time in the curve excludes the evaluations themselves (as the SB3 trainers' notes).

``resume=CHECKPOINT_DIR`` restores the algorithm (module, optimizer, connector statistics,
step counters) and continues to the same total; the earlier curve is kept.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from agents.policies import PolicyController
from agents.rllib.algo import build_ppo_config, module_ids
from agents.rllib.config import RLlibConfig, save_rllib_config
from agents.rllib.envs import register_envs
from agents.rllib.export import export_policy, load_exported
from slung_env.evaluation import evaluate
from slung_env.model.params import SystemParams

__all__ = ["train", "evaluate_exported", "init_ray", "iteration_row", "set_log_std",
           "env_runner_nodes"]


def init_ray(address: str | None = None, num_cpus: int | None = None) -> None:
    """Join the cluster at ``address`` (``"auto"``: the local node's), or start a local Ray.

    A local Ray starts its workers (the env runners) at nice 0 instead of Ray's default 15
    (``RAY_worker_niceness``, unless set): the runners do the sampling, and niced they got
    ~30 % of a core each here next to other jobs. A cluster keeps its own setting.
    """
    import ray
    if ray.is_initialized():
        return
    if address:
        ray.init(address=address, include_dashboard=False)
    else:
        os.environ.setdefault("RAY_worker_niceness", "0")
        ray.init(num_cpus=num_cpus, include_dashboard=False)


def _node_id(runner: Any = None) -> str:
    import ray
    return ray.get_runtime_context().get_node_id()


def env_runner_nodes(algo: Any) -> list[str]:
    """The Ray node id of every remote env runner of ``algo`` (with no remote runners, the
    driver's node, which then samples): on a cluster, where the sampling ran."""
    nodes = algo.env_runner_group.foreach_env_runner(_node_id, local_env_runner=False)
    return list(nodes) or [_node_id()]


def set_log_std(algo: Any, cfg: RLlibConfig) -> None:
    """Set the free log std of every trained module to ``ppo.log_std_init`` (in the
    learner, then synchronised to the env runners)."""
    import torch

    value = cfg.ppo.log_std_init
    ids = module_ids(cfg)

    def fill(learner: Any) -> None:
        with torch.no_grad():
            for mid in ids:
                learner.module[mid].pi.log_std.fill_(value)
    algo.learner_group.foreach_learner(fill)
    algo.env_runner_group.sync_weights(from_worker_or_learner_group=algo.learner_group,
                                       inference_only=True)


def _get(d: Any, *keys: str) -> Any:
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def iteration_row(result: dict[str, Any], cfg: RLlibConfig) -> dict[str, Any]:
    """The scalars of one ``Algorithm.train()`` result worth printing and logging."""
    mid = module_ids(cfg)[0]
    er = result.get("env_runners", {})
    learner = _get(result, "learners", mid) or {}
    row = {
        "iteration": int(result.get("training_iteration", 0)),
        "env_steps": int(result.get("num_env_steps_sampled_lifetime", 0)
                         or er.get("num_env_steps_sampled_lifetime", 0)),
        "iter_env_steps": int(er.get("num_env_steps_sampled", 0) or 0),
        "iter_time_s": float(result.get("time_this_iter_s", 0.0)),
        "episode_return_mean": er.get("episode_return_mean"),
        "episode_len_mean": er.get("episode_len_mean"),
        "policy_loss": learner.get("policy_loss"),
        "vf_loss": learner.get("vf_loss"),
        "mean_kl": learner.get("mean_kl_loss"),
        "entropy": learner.get("entropy"),
    }
    # Throughput from this iteration's wall time (sampling and learning): RLlib's own
    # timers (result["timers"]) are smoothed over iterations, not per iteration.
    if row["iter_time_s"] > 0:
        row["env_steps_per_s"] = row["iter_env_steps"] / row["iter_time_s"]
    return {k: (float(v) if isinstance(v, np.floating) else v) for k, v in row.items()}


def evaluate_exported(policy_dir: Path, scenario: str, seeds: tuple[int, ...]
                      ) -> dict[str, Any]:
    """Closed-loop RMSE (m, mean over ``seeds``) of the exported policy in ``policy_dir``."""
    policy, cfg = load_exported(policy_dir)
    rows = []
    for seed in seeds:
        ctrl = PolicyController(policy, cfg.policy_config(),
                                "marl" if cfg.multi_agent else "ppo", None, SystemParams(),
                                name="rllib")
        rows.append(evaluate(ctrl, scenario, seed=seed)[0])
    rmse = {a: float(np.mean([r["rmse_m"][a] for r in rows])) for a in "xyz"}
    return {"rmse_m": rmse, "rmse_max_axis_m": max(rmse.values()),
            "max_abs_error_m": {a: float(np.max([r["max_abs_error_m"][a] for r in rows]))
                                for a in "xyz"},
            "terminated": [r["terminated"] for r in rows]}


class _TensorBoard:
    """Scalars to ``out/tb`` (torch's SummaryWriter; silently off without tensorboard)."""

    def __init__(self, path: Path, enabled: bool) -> None:
        self.writer = None
        if enabled:
            try:
                from torch.utils.tensorboard import SummaryWriter
            except ImportError:  # pragma: no cover - tensorboard is in the train extra
                return
            self.writer = SummaryWriter(str(path))

    def log(self, prefix: str, row: dict[str, Any], step: int) -> None:
        if self.writer is None:
            return
        for k, v in row.items():
            if isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v):
                self.writer.add_scalar(f"{prefix}/{k}", v, step)
        self.writer.flush()

    def close(self) -> None:
        if self.writer is not None:
            self.writer.close()


def _read_json(path: Path, default: Any) -> Any:
    return json.loads(path.read_text()) if path.is_file() else default


def train(cfg: RLlibConfig, out_dir: str | Path, *, resume: str | Path | None = None,
          address: str | None = None, tb: bool = True,
          progress: Callable[[str], None] | None = print,
          max_iterations: int | None = None,
          on_built: Callable[[Any], None] | None = None) -> dict[str, Any]:
    """Train per ``cfg`` into ``out_dir`` (see the module docstring); returns the summary.

    Args:
        cfg: the RLlib training config.
        out_dir: output directory (created).
        resume: a checkpoint directory (``OUT/checkpoints/step_<N>``) to continue from.
        address: Ray cluster address to join (None: start a local Ray).
        tb: write TensorBoard scalars.
        progress: called with one line per iteration and evaluation (None: quiet).
        max_iterations: stop after this many iterations of this call (tests).
        on_built: called with the built (and restored) algorithm before training (tests).
    """
    import ray
    import torch


    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    save_rllib_config(cfg, out / "config.yaml")
    say = progress or (lambda s: None)
    t = cfg.train
    torch.set_num_threads(t.torch_threads)
    init_ray(address)
    register_envs()
    t_build = time.perf_counter()
    algo = build_ppo_config(cfg).build_algo()
    if resume is not None:
        algo.restore_from_path(str(Path(resume).resolve()))
        say(f"resumed from {resume}")
    else:
        set_log_std(algo, cfg)
    build_s = time.perf_counter() - t_build
    if on_built is not None:
        on_built(algo)
    runner_nodes = env_runner_nodes(algo)
    say(f"algorithm built in {build_s:.0f} s ({t.num_env_runners} env runner(s) x "
        f"{t.num_envs_per_env_runner} env(s) on {len(set(runner_nodes))} node(s)); ray: "
        f"{len(ray.nodes())} node(s), {ray.cluster_resources().get('CPU', 0):.0f} CPU(s)")

    curve: list[dict[str, Any]] = _read_json(out / "curve.json", []) if resume else []
    train_time = float(curve[-1]["train_wall_s"]) if curve else 0.0
    best = min((c["rmse_max_axis_m"] for c in curve), default=np.inf)
    board = _TensorBoard(out / "tb", tb)
    steps = 0
    next_eval = (curve[-1]["env_steps"] if curve else 0) + (t.eval_freq or t.total_env_steps)
    next_ckpt = t.checkpoint_freq or t.total_env_steps
    iters = 0
    last_ckpt: Path | None = None
    rates: list[float] = []

    def evaluate_now(steps: int) -> dict[str, Any]:
        nonlocal best
        policy_dir = export_policy(algo, cfg, out / "policy")
        ev = evaluate_exported(policy_dir, t.eval_scenario, t.eval_seeds)
        point = {"env_steps": steps, "train_wall_s": round(train_time, 1), **ev}
        curve.append(point)
        (out / "curve.json").write_text(json.dumps(curve, indent=1))
        board.log("eval", {f"rmse_{a}_m": ev["rmse_m"][a] for a in "xyz"}, steps)
        r = ev["rmse_m"]
        say(f"eval @ {steps:,} env steps, {train_time:.0f} s: RMSE x {r['x']:.3f} y "
            f"{r['y']:.3f} z {r['z']:.3f} m")
        if ev["rmse_max_axis_m"] < best:
            best = ev["rmse_max_axis_m"]
            export_policy(algo, cfg, out / "best_policy")
        return ev

    with open(out / "progress.jsonl", "a") as log:
        while True:
            t0 = time.perf_counter()
            result = algo.train()
            train_time += time.perf_counter() - t0
            iters += 1
            row = iteration_row(result, cfg)
            steps = row["env_steps"]
            row["train_wall_s"] = round(train_time, 2)
            if iters > 1 and row.get("env_steps_per_s"):
                rates.append(row["env_steps_per_s"])  # the first iteration warms up
            log.write(json.dumps(row) + "\n")
            log.flush()
            board.log("train", row, steps)
            ret = row["episode_return_mean"]  # None / nan: no episode ended this iteration
            ret = None if ret is None or not np.isfinite(ret) else ret
            say(f"iter {row['iteration']:4d}  {steps:>9,} env steps  {train_time:7.0f} s  "
                f"return {'-' if ret is None else f'{ret:8.2f}'}  "
                f"{row.get('env_steps_per_s', 0):6.0f} steps/s")
            done = steps >= t.total_env_steps or (max_iterations is not None
                                                  and iters >= max_iterations)
            if steps >= next_ckpt or done:
                last_ckpt = out / "checkpoints" / f"step_{steps}"
                algo.save_to_path(str(last_ckpt.resolve()))
                while next_ckpt <= steps:
                    next_ckpt += t.checkpoint_freq or t.total_env_steps
            if steps >= next_eval or done:
                evaluate_now(steps)
                while next_eval <= steps:
                    next_eval += t.eval_freq or t.total_env_steps
            if done:
                break
    board.close()
    summary = {"algo": cfg.algo, "env_steps": steps, "train_wall_s": round(train_time, 1),
               "build_s": round(build_s, 1), "final": curve[-1] if curve else None,
               "env_steps_per_s_median": float(np.median(rates)) if rates else None,
               "num_env_runners": t.num_env_runners,
               "num_envs_per_env_runner": t.num_envs_per_env_runner,
               "env_runner_nodes": len(set(runner_nodes)),
               "best_rmse_max_axis_m": None if not np.isfinite(best) else best,
               "checkpoint": str(last_ckpt) if last_ckpt else None, "curve": curve}
    export_policy(algo, cfg, out / "policy", summary)
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    algo.stop()
    return summary
