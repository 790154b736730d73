"""Benchmark the envs through ``gymnasium.make`` with random actions (design §11, 12).

    python benchmarks/bench_env.py [--steps 4000] [--repeats 5] [--json OUT]

Measures env steps/s (median over repeats) of

- ``raw``: ``gym.make("SlungLoad-v0")`` (thrust mode, hover scenario),
- ``shielded``: the same wrapped in ``SafetyProjection`` (the safety configuration file:
  piqp backend, daqp warm-started first), ``shielded_piqp_refined`` (piqp + daqp
  refinement on every solve, ``daqp_first: false``) and ``shielded_daqp`` (the daqp
  backend), timed in alternating rounds with the unshielded env (``bench_shielded``),
- ``residual``: ``action_mode="residual"`` on each available base controller (hover-pd,
  dea-nominal, at-dea, ...); ``residual_steps_per_s`` is the env's default base (the best
  registered one that can be built), whose own cost is included,
- ``multi_agent``: the PettingZoo parallel env,
- ``vector``: the native vector env (``gymnasium.make_vec(..., vectorization_mode=
  "vector_entry_point")``, N = 16 sub-envs, one ``mujoco.batch`` on all CPUs), raw and
  shielded
  (``VectorSafetyProjection``), in env steps/s summed over the sub-envs;
  ``vector_speedup`` = vector / raw. Raw and vector are timed in alternating rounds of
  the same run (the machine may be shared: a load change then hits both alike); the vector
  figure includes its autoresets (it resets inside ``step``), the raw one does not;
  ``vector_1_thread_*`` is the same N = 16 env on one thread and ``vector_partitioned_*``
  with ``threading="partition"`` (one single-thread batch per thread; same rounds),
  ``vector_scaling`` gives N = 1..64 on 1 thread and on all threads, and
  ``vector_physics_thread_ratio`` the batch physics alone (``Batch.step``, N = 16) on all
  threads over 1 thread,
- ``vector_v1``: the same for ``SlungLoad-v1`` (the tracking task with its defaults:
  per-episode references, domain randomisation, feed-forward actions): ``raw_v1_steps_per_s``
  (one ``gym.make("SlungLoad-v1")``; ``raw_v1_steps_per_s_with_resets`` counts its resets),
  ``vector_v1_steps_per_s`` (N = 16, all CPUs) and ``vector_v1_speedup``, and the
  ``*_no_randomization`` pair with ``domain_randomization=False``, in the same rounds,

plus ``reset()`` times (plain, and with payload-mass / cable-length randomisation, which
edits the compiled model in place). Actions are drawn up front from a seeded generator,
so the figures are env cost only; episodes that end are reset outside the timed steps
(``*_with_resets`` includes them). Never asserted in tests (design §11).

``--only vector`` runs just raw, the vector figures and the scaling table; ``--only
shielded`` just ``bench_shielded``.

``--only tracking`` (``bench_tracking``): the tracking task exactly as the shipped
``configs/training/ppo_track.yaml`` builds it (its ``env`` section read through
``agents.config``, so the options are the shipped ones; unshielded): the single env
(``gym.make``; ``tracking_single_steps_per_s``, resets untimed, and ``..._with_resets``) and
the native vector env at N = 16 and 64 on ``TRACKING_THREADS`` = 2 threads
(``tracking_vector_<N>_steps_per_s``, autoresets included), in alternating rounds, with
the targets of ``TRACKING_TARGETS``; ``..._per_cpu_s``: steps per CPU second of the process
(all its threads), a figure a shared machine disturbs less.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

import slung_env  # noqa: F401  (registers SlungLoad-v0)
from agents.config import load_config
from slung_env.control.registry import CONTROLLER_NAMES
from slung_env.envs.core import BASE_CONTROLLER_PREFERENCE, default_base_controller
from slung_env.envs.multi_agent import parallel_env
from slung_env.wrappers import SafetyProjection

TARGETS = {"raw_steps_per_s": 6000.0, "shielded_steps_per_s": 4000.0,
           "residual_steps_per_s": 3000.0}
#: The native vector env's target: vector / raw steps per second on a 2-core machine.
VECTOR_SPEEDUP_TARGET = 2.5
VECTOR_N = 16
#: The shipped config the tracking figures build their env from, and its targets.
TRACKING_CONFIG = "configs/training/ppo_track.yaml"
TRACKING_TARGETS = {"tracking_single_steps_per_s": 5000.0,
                    "tracking_vector_64_steps_per_s": 25000.0}
TRACKING_THREADS = 2
TRACKING_N = (16, 64)
SCALING_N = (1, 2, 4, 8, 16, 32, 64)


def _cpus() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else \
        (os.cpu_count() or 1)


def _make_vector(n: int, threads: int | None = None, shield: bool = False,
                 threading: str = "batch", env_id: str = "SlungLoad-v0",
                 **kwargs: Any) -> Any:
    from slung_env.vector.safety import VectorSafetyProjection
    env = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point",
                       num_threads=threads, threading=threading, **kwargs)
    return VectorSafetyProjection(env) if shield else env


def _timed_steps(env: gym.Env, actions: np.ndarray) -> tuple[float, float, int]:
    """Steps ``env`` through ``actions``, resetting episodes that end; returns (step time s,
    reset time s, episodes ended)."""
    step_time = reset_time = 0.0
    episodes = 0
    for a in actions:
        t0 = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(a)
        t1 = time.perf_counter()
        step_time += t1 - t0
        if terminated or truncated:
            env.reset()
            reset_time += time.perf_counter() - t1
            episodes += 1
    return step_time, reset_time, episodes


class _SingleChunks:
    """A single env timed in chunks of ``steps`` random-action steps (resets untimed)."""

    def __init__(self, env: gym.Env, seed: int = 0) -> None:
        self.env = env
        self.rng = np.random.default_rng(seed)
        self.shape = env.action_space.shape
        env.reset(seed=seed)
        for _ in range(50):  # warm-up: numba dispatch, solver set-up
            env.step(self.rng.uniform(-1, 1, self.shape).astype(np.float32))

    def rate(self, steps: int) -> float:
        """Env steps/s of ``steps`` steps; ``rate_with_resets`` is set to the rate counting
        the resets of the episodes that ended, ``rate_per_cpu_s`` to steps per CPU second
        of this process (resets included: on a shared machine, closer to the idle rate)."""
        actions = self.rng.uniform(-1, 1, (steps, *self.shape)).astype(np.float32)
        cpu0 = time.process_time()
        step_time, reset_time, _ = _timed_steps(self.env, actions)
        self.rate_per_cpu_s = steps / (time.process_time() - cpu0)
        self.rate_with_resets = steps / (step_time + reset_time)
        return steps / step_time


class _VectorChunks:
    """A vector env timed in chunks; env steps/s summed over its sub-envs (autoresets
    included, they happen inside ``step``)."""

    def __init__(self, env: Any, seed: int = 0) -> None:
        self.env = env
        self.rng = np.random.default_rng(seed)
        self.shape = env.action_space.shape
        env.reset(seed=seed)
        for _ in range(20):
            env.step(self.rng.uniform(-1, 1, self.shape).astype(np.float32))

    def rate(self, env_steps: int) -> float:
        n = self.shape[0]
        steps = max(1, env_steps // n)
        actions = self.rng.uniform(-1, 1, (steps, *self.shape)).astype(np.float32)
        cpu0 = time.process_time()
        t0 = time.perf_counter()
        for k in range(steps):
            self.env.step(actions[k])
        wall = time.perf_counter() - t0
        # env steps per CPU second of this process, all its threads (``rate`` is per wall s)
        self.rate_per_cpu_s = steps * n / (time.process_time() - cpu0)
        return steps * n / wall


def _physics_thread_ratio(n: int, repeats: int, calls: int = 200) -> dict[str, float]:
    """``Batch.step`` alone on N sims (hover keyframe): all threads vs 1 thread."""
    import mujoco
    import mujoco.batch

    from slung_env.model.params import SystemParams
    from slung_env.sim.simulator import Simulator
    sim = Simulator(SystemParams())
    row = np.empty(mujoco.mj_stateSize(sim.model, mujoco.mjtState.mjSTATE_INTEGRATION))
    mujoco.mj_getState(sim.model, sim.data, row, mujoco.mjtState.mjSTATE_INTEGRATION)
    batches = {}
    for threads in (1, _cpus()):
        b = mujoco.batch.Batch(sim.model, n, nthread=threads, persistent=True)
        b.state[:] = row
        b.step()
        batches[threads] = b
    rates: dict[int, list[float]] = {t: [] for t in batches}
    for _ in range(repeats):
        for threads, b in batches.items():
            b.state[:] = row
            t0 = time.perf_counter()
            for _ in range(calls):
                b.step()
            rates[threads].append(n * calls / (time.perf_counter() - t0))
    med = {t: statistics.median(r) for t, r in rates.items()}
    return {"mj_steps_per_s_1_thread": med[1], f"mj_steps_per_s_{_cpus()}_threads": med[_cpus()],
            "ratio": med[_cpus()] / med[1]}


def _sub_env_reset_ms(env: Any, n: int = 30) -> dict[str, float]:
    """Median ms of one sub-env's reset (``reset_mask``) of a v1 vector env, and of the
    reference-window fill inside it."""
    base = env.unwrapped
    mask = np.zeros(base.num_envs, dtype=np.bool_)
    mask[0] = True
    resets, fills = [], []
    for _ in range(n):
        t0 = time.perf_counter()
        env.reset(options={"reset_mask": mask})
        t1 = time.perf_counter()
        base._windows.fill(0, base.cores[0].reference, 0)
        resets.append(t1 - t0)
        fills.append(time.perf_counter() - t1)
    return {"reset_ms": 1e3 * statistics.median(resets),
            "window_fill_ms": 1e3 * statistics.median(fills)}


def bench_vector(steps: int, repeats: int, scaling: bool = True) -> dict[str, Any]:
    """Raw single env and the native vector env (N = 16, all CPUs), alternating rounds."""
    out: dict[str, Any] = {}
    single = _SingleChunks(gym.make("SlungLoad-v0"))
    vec = _VectorChunks(_make_vector(VECTOR_N))
    vec1 = _VectorChunks(_make_vector(VECTOR_N, threads=1))
    vecp = _VectorChunks(_make_vector(VECTOR_N, threading="partition"))
    shielded = _VectorChunks(_make_vector(VECTOR_N, shield=True))
    tracking = {"": {}, "_no_randomization": {"domain_randomization": False}}
    single_v1 = {k: _SingleChunks(gym.make("SlungLoad-v1", **kw)) for k, kw in tracking.items()}
    vec_v1 = {k: _VectorChunks(_make_vector(VECTOR_N, env_id="SlungLoad-v1", **kw))
              for k, kw in tracking.items()}
    raw, vr, v1, vp, vs = [], [], [], [], []
    raw_v1: dict[str, list[float]] = {k: [] for k in tracking}
    raw_v1_resets: dict[str, list[float]] = {k: [] for k in tracking}
    vr_v1: dict[str, list[float]] = {k: [] for k in tracking}
    for _ in range(repeats):
        raw.append(single.rate(steps))
        vr.append(vec.rate(steps))
        v1.append(vec1.rate(steps))
        vp.append(vecp.rate(steps))
        vs.append(shielded.rate(steps // 2))
        for key in tracking:  # v1: a quarter of the steps (its single env is slower)
            raw_v1[key].append(single_v1[key].rate(steps // 4))
            raw_v1_resets[key].append(single_v1[key].rate_with_resets)
            vr_v1[key].append(vec_v1[key].rate(steps))
    out["raw_steps_per_s"] = statistics.median(raw)
    out["vector_steps_per_s"] = statistics.median(vr)
    out["vector_shielded_steps_per_s"] = statistics.median(vs)
    out["vector_speedup"] = out["vector_steps_per_s"] / out["raw_steps_per_s"]
    out["vector_speedup_per_round"] = [v / r for v, r in zip(vr, raw, strict=True)]
    out["vector_1_thread_steps_per_s"] = statistics.median(v1)
    out["vector_1_thread_speedup"] = out["vector_1_thread_steps_per_s"] / out["raw_steps_per_s"]
    out["vector_partitioned_steps_per_s"] = statistics.median(vp)
    out["vector_partitioned_speedup"] = (out["vector_partitioned_steps_per_s"]
                                         / out["raw_steps_per_s"])
    out["vector_num_envs"] = VECTOR_N
    out["vector_threads"] = _cpus()
    out["vector_all_runs"] = {"raw": raw, "vector": vr, "vector_1_thread": v1,
                              "vector_partitioned": vp, "vector_shielded": vs}
    for key in tracking:
        out[f"raw_v1{key}_steps_per_s"] = statistics.median(raw_v1[key])
        out[f"raw_v1{key}_steps_per_s_with_resets"] = statistics.median(raw_v1_resets[key])
        out[f"vector_v1{key}_steps_per_s"] = statistics.median(vr_v1[key])
        out[f"vector_v1{key}_speedup"] = (out[f"vector_v1{key}_steps_per_s"]
                                          / out[f"raw_v1{key}_steps_per_s"])
        out["vector_all_runs"].update({f"raw_v1{key}": raw_v1[key],
                                       f"vector_v1{key}": vr_v1[key]})
    out["vector_v1_sub_env_reset"] = _sub_env_reset_ms(vec_v1[""].env)
    out["vector_physics_thread_ratio"] = _physics_thread_ratio(VECTOR_N, repeats)
    if scaling:
        table: dict[str, dict[str, float]] = {}
        for threads in sorted({1, _cpus()}):
            row = {}
            for n in SCALING_N:
                env = _VectorChunks(_make_vector(n, threads))
                row[str(n)] = statistics.median(env.rate(steps) for _ in range(max(1, repeats
                                                                                   // 2)))
                env.env.close()
            table[f"{threads}_threads"] = row
        out["vector_scaling"] = table
    return out


def tracking_env_spec(path: str = TRACKING_CONFIG) -> tuple[str, dict[str, Any]]:
    """(env id, ``gymnasium.make`` keyword arguments) of the training config at ``path``,
    as ``agents.common.make_env`` builds its env (without the shield)."""
    cfg = load_config(path)
    return cfg.env.env_id, cfg.env.env_kwargs()


def bench_tracking(steps: int, repeats: int, path: str = TRACKING_CONFIG) -> dict[str, Any]:
    """The tracking task of ``path`` (unshielded, random actions): the single env and the
    native vector env at N in ``TRACKING_N`` on ``TRACKING_THREADS`` threads, timed in
    alternating rounds (medians over ``repeats``)."""
    env_id, kwargs = tracking_env_spec(path)
    single = _SingleChunks(gym.make(env_id, **kwargs))
    vectors = {n: _VectorChunks(_make_vector(n, TRACKING_THREADS, env_id=env_id, **kwargs))
               for n in TRACKING_N}
    raw: list[float] = []
    raw_resets: list[float] = []
    raw_cpu: list[float] = []
    vec: dict[int, list[float]] = {n: [] for n in TRACKING_N}
    vec_cpu: dict[int, list[float]] = {n: [] for n in TRACKING_N}
    for _ in range(repeats):
        raw.append(single.rate(steps))
        raw_resets.append(single.rate_with_resets)
        raw_cpu.append(single.rate_per_cpu_s)
        for n in TRACKING_N:
            vec[n].append(vectors[n].rate(4 * steps))
            vec_cpu[n].append(vectors[n].rate_per_cpu_s)
    out: dict[str, Any] = {"tracking_config": path, "tracking_env_id": env_id,
                           "tracking_env_kwargs": {k: repr(v) for k, v in kwargs.items()},
                           "tracking_single_steps_per_s": statistics.median(raw),
                           "tracking_single_steps_per_s_with_resets":
                               statistics.median(raw_resets),
                           "tracking_threads": TRACKING_THREADS,
                           "tracking_all_runs": {"single": raw,
                                                 **{f"vector_{n}": vec[n] for n in TRACKING_N}}}
    out["tracking_single_steps_per_cpu_s"] = statistics.median(raw_cpu)
    for n in TRACKING_N:
        out[f"tracking_vector_{n}_steps_per_s"] = statistics.median(vec[n])
        out[f"tracking_vector_{n}_steps_per_cpu_s"] = statistics.median(vec_cpu[n])
    out["load_average"] = os.getloadavg() if hasattr(os, "getloadavg") else None
    out["tracking_targets"] = TRACKING_TARGETS
    out.update(steps=steps, repeats=repeats, python=platform.python_version(),
               machine=platform.machine())
    single.env.close()
    for v in vectors.values():
        v.env.close()
    return out


def _print_tracking(r: dict[str, Any]) -> None:
    print(f"tracking task of {r['tracking_config']} ({r['tracking_env_id']}, unshielded)")
    rows = [("tracking_single_steps_per_s", "single env"),
            *((f"tracking_vector_{n}_steps_per_s",
               f"vector N={n}, {r['tracking_threads']} threads") for n in TRACKING_N)]
    for key, label in rows:
        target = TRACKING_TARGETS.get(key)
        note = f"  (target >= {target:,.0f})" if target else ""
        cpu = r[key.replace("_per_s", "_per_cpu_s")]
        print(f"  {label:28s} {r[key]:>8,.0f}  per CPU s {cpu:>8,.0f}{note}")
    print(f"  load average {r['load_average']}")
    print(f"  {'single env with resets':28s} {r['tracking_single_steps_per_s_with_resets']:>8,.0f}")


def _time_gym(make: Callable[[], gym.Env], steps: int, repeats: int, seed: int = 0
              ) -> dict[str, Any]:
    env = make()
    rng = np.random.default_rng(seed)
    shape = env.action_space.shape
    rates, rates_resets, resets = [], [], []
    env.reset(seed=seed)
    for _ in range(50):  # warm-up: numba dispatch, solver set-up
        env.step(rng.uniform(-1, 1, shape).astype(np.float32))
    for r in range(repeats):
        actions = rng.uniform(-1, 1, (steps, *shape)).astype(np.float32)
        env.reset(seed=seed + r)
        step_time, reset_time, episodes = _timed_steps(env, actions)
        rates.append(steps / step_time)
        rates_resets.append(steps / (step_time + reset_time))
        if episodes:
            resets.append(reset_time / episodes)
    env.close()
    return {"steps_per_s": statistics.median(rates),
            "steps_per_s_with_resets": statistics.median(rates_resets),
            "all_runs_steps_per_s": rates,
            "reset_ms_median": 1e3 * statistics.median(resets) if resets else None}


#: The shield variants of ``bench_shielded`` (``ProjectionConfig`` overrides of the safety
#: configuration file): the default, piqp + daqp refinement on every solve, daqp alone.
SHIELD_VARIANTS: dict[str, dict[str, Any] | None] = {
    "shielded": None, "shielded_piqp_refined": {"daqp_first": False},
    "shielded_daqp": {"backend": "daqp"}}


def bench_shielded(steps: int, repeats: int, seed: int = 0) -> dict[str, Any]:
    """The hover task under ``SafetyProjection`` with random actions, per shield variant
    (``SHIELD_VARIANTS``), and unshielded, in alternating rounds of the same run.

    Keys ``<variant>_steps_per_s`` (median over repeats of wall-clock steps/s, resets
    untimed), ``<variant>_steps_per_cpu_s`` (the same over this thread's CPU time: robust
    to other jobs taking the cores), ``<variant>_qp_fraction`` (share of steps on which
    the QP was solved, i.e. not the feasible fast path), ``shielded_raw_*`` (the
    unshielded env in the same rounds) and ``shielded_all_runs``.
    """
    def shield(config: dict[str, Any] | None) -> Callable[[], gym.Env]:  # one per variant
        return lambda: SafetyProjection(gym.make("SlungLoad-v0"), config)
    makers = {"shielded_raw": lambda: gym.make("SlungLoad-v0"),
              **{k: shield(c) for k, c in SHIELD_VARIANTS.items()}}
    chunks = {k: _SingleChunks(make(), seed) for k, make in makers.items()}
    wall: dict[str, list[float]] = {k: [] for k in chunks}
    cpu: dict[str, list[float]] = {k: [] for k in chunks}
    for _ in range(repeats):
        for k, c in chunks.items():
            w, t = _wall_and_cpu_rate(c, steps)
            wall[k].append(w)
            cpu[k].append(t)
    out: dict[str, Any] = {}
    for k in chunks:
        out[f"{k}_steps_per_s"] = statistics.median(wall[k])
        out[f"{k}_steps_per_cpu_s"] = statistics.median(cpu[k])
    for k in SHIELD_VARIANTS:  # after the timed rounds: counting costs a call per step
        out[f"{k}_qp_fraction"] = _qp_fraction(chunks[k], steps)
    out["shielded_all_runs"] = {"wall": wall, "cpu": cpu}
    for c in chunks.values():
        c.env.close()
    return out


def _wall_and_cpu_rate(chunks: _SingleChunks, steps: int) -> tuple[float, float]:
    """(steps per wall second, steps per thread-CPU second) of ``steps`` random-action
    steps; episodes that end are reset outside the timed steps."""
    env = chunks.env
    actions = chunks.rng.uniform(-1, 1, (steps, *chunks.shape)).astype(np.float32)
    wall = cpu = 0.0
    for a in actions:
        t0, c0 = time.perf_counter(), time.thread_time()
        _, _, terminated, truncated, _ = env.step(a)
        cpu += time.thread_time() - c0
        wall += time.perf_counter() - t0
        if terminated or truncated:
            env.reset()
    return steps / wall, steps / cpu


def _qp_fraction(chunks: _SingleChunks, steps: int) -> float:
    """Share of ``steps`` further random-action steps whose projection solved the QP (not
    the feasible fast path)."""
    proj = chunks.env.projector
    project, solves = proj.project, [0]

    def counted(*args: Any, **kwargs: Any) -> Any:
        u, info = project(*args, **kwargs)
        solves[0] += info.solver_status != "skipped"
        return u, info
    proj.project = counted
    chunks.rate(steps)
    proj.project = project
    return solves[0] / steps


def _time_parallel(steps: int, repeats: int, seed: int = 0) -> dict[str, Any]:
    env = parallel_env()
    rng = np.random.default_rng(seed)
    rates = []
    env.reset(seed=seed)
    for r in range(repeats):
        actions = rng.uniform(-1, 1, (steps, 2, 3)).astype(np.float32)
        env.reset(seed=seed + r)
        step_time = 0.0
        for k in range(steps):
            act = {"uav_0": actions[k, 0], "uav_1": actions[k, 1]}
            t0 = time.perf_counter()
            _, _, term, trunc, _ = env.step(act)
            step_time += time.perf_counter() - t0
            if term["uav_0"] or trunc["uav_0"]:
                env.reset()
        rates.append(steps / step_time)
    env.close()
    return {"steps_per_s": statistics.median(rates), "all_runs_steps_per_s": rates}


def _time_resets(make: Callable[[], gym.Env], n: int = 2000) -> float:
    env = make()
    env.reset(seed=0)
    times = []
    for k in range(n):
        t0 = time.perf_counter()
        env.reset(seed=k)
        times.append(time.perf_counter() - t0)
    env.close()
    return 1e3 * statistics.median(times)


def bench(steps: int, repeats: int, only: str | None = None) -> dict[str, Any]:
    out: dict[str, Any] = {}
    out.update(bench_vector(steps, repeats))
    if only == "vector":
        out.update(steps=steps, repeats=repeats, python=platform.python_version(),
                   machine=platform.machine(), targets={"vector_speedup":
                                                        VECTOR_SPEEDUP_TARGET})
        return out
    raw = _time_gym(lambda: gym.make("SlungLoad-v0"), steps, repeats)
    out["raw_steps_per_s_separate_run"] = raw["steps_per_s"]
    shielded = bench_shielded(steps, repeats)
    out.update(shielded)

    residual: dict[str, Any] = {}
    for name in BASE_CONTROLLER_PREFERENCE[::-1]:
        if name not in CONTROLLER_NAMES:
            continue
        # Its YAML config first; if that cannot be built (a controller still under
        # construction), its class defaults, labelled as such.
        for config, label in ((None, name), ({}, f"{name} (class defaults)")):
            try:
                r = _time_gym(lambda n=name, c=config: gym.make(
                    "SlungLoad-v0", action_mode="residual", base_controller=n,
                    base_controller_config=c), steps, repeats)
            except Exception as exc:  # report, do not stop the run
                residual[label] = {"steps_per_s": None, "error": f"{type(exc).__name__}: {exc}"}
                continue
            residual[label] = {"steps_per_s": r["steps_per_s"],
                               "steps_per_s_with_resets": r["steps_per_s_with_resets"]}
            break
    default = default_base_controller()
    out["residual_base"] = default
    out["residual_steps_per_s"] = residual.get(default, {}).get("steps_per_s")
    if out["residual_steps_per_s"] is None:  # the default base does not build right now
        for name in BASE_CONTROLLER_PREFERENCE:
            for label in (name, f"{name} (class defaults)"):
                if residual.get(label, {}).get("steps_per_s") is not None:
                    out["residual_base"] = label
                    out["residual_steps_per_s"] = residual[label]["steps_per_s"]
                    break
            if out["residual_base"] != default:
                break
    out["residual_by_base"] = residual

    out["multi_agent_steps_per_s"] = _time_parallel(steps, repeats)["steps_per_s"]
    out["reset_ms"] = {
        "plain": _time_resets(lambda: gym.make("SlungLoad-v0")),
        "randomized_mass_length_wind": _time_resets(lambda: gym.make(
            "SlungLoad-v0", randomization={"payload_mass_kg": (0.25, 0.45),
                                           "cable_length_m": (0.9, 1.1),
                                           "wind_speed_m_s": (0.0, 2.0),
                                           "initial_offset_m": (0.2, 0.2, 0.2)})),
        "residual_hover_pd": _time_resets(lambda: gym.make(
            "SlungLoad-v0", action_mode="residual", base_controller="hover-pd")),
    }
    out["raw_steps_per_s_with_resets"] = raw["steps_per_s_with_resets"]
    out["all_runs"] = {"raw": raw["all_runs_steps_per_s"]}
    out["targets"] = {**TARGETS, "vector_speedup": VECTOR_SPEEDUP_TARGET}
    out["steps"] = steps
    out["repeats"] = repeats
    out["python"] = platform.python_version()
    out["machine"] = platform.machine()
    return out


def _print_vector(r: dict[str, Any]) -> None:
    print(f"{'raw_steps_per_s':24s} {r['raw_steps_per_s']:>8,.0f}  (alternating with vector)")
    print(f"{'vector_steps_per_s':24s} {r['vector_steps_per_s']:>8,.0f}  "
          f"(N = {r['vector_num_envs']}, {r['vector_threads']} threads)")
    print(f"{'vector_shielded':24s} {r['vector_shielded_steps_per_s']:>8,.0f}")
    print(f"{'vector_speedup':24s} {r['vector_speedup']:>8.2f}  (target >= "
          f"{VECTOR_SPEEDUP_TARGET}; per round "
          + ", ".join(f"{x:.2f}" for x in r["vector_speedup_per_round"]) + ")")
    print(f"{'vector, 1 thread':24s} {r['vector_1_thread_steps_per_s']:>8,.0f}  (speedup "
          f"{r['vector_1_thread_speedup']:.2f})")
    print(f"{'vector, partitioned':24s} {r['vector_partitioned_steps_per_s']:>8,.0f}  (speedup "
          f"{r['vector_partitioned_speedup']:.2f}; threading='partition')")
    for key in ("", "_no_randomization"):
        print(f"{'vector_v1' + key:24s} {r[f'vector_v1{key}_steps_per_s']:>8,.0f}  (raw v1 "
              f"{r[f'raw_v1{key}_steps_per_s']:,.0f}, with resets "
              f"{r[f'raw_v1{key}_steps_per_s_with_resets']:,.0f}; speedup "
              f"{r[f'vector_v1{key}_speedup']:.2f})")
    rs = r["vector_v1_sub_env_reset"]
    print(f"{'vector_v1 sub-env reset':24s} {rs['reset_ms']:>8.2f}  ms (reference window fill "
          f"{rs['window_fill_ms']:.2f} ms of it)")
    p = r["vector_physics_thread_ratio"]
    print(f"{'batch physics threads':24s} {p['ratio']:>8.2f}  (all threads / 1 thread)")
    for threads, row in r.get("vector_scaling", {}).items():
        print(f"  {threads:10s} " + "  ".join(f"N={n}: {v:,.0f}" for n, v in row.items()))


def _print_shielded(r: dict[str, Any]) -> None:
    print(f"  shielded variants, alternating rounds (unshielded "
          f"{r['shielded_raw_steps_per_s']:,.0f}, per CPU s "
          f"{r['shielded_raw_steps_per_cpu_s']:,.0f}, in the same rounds):")
    for k, config in SHIELD_VARIANTS.items():
        print(f"  {k:26s} {r[f'{k}_steps_per_s']:>8,.0f}  (per CPU s "
              f"{r[f'{k}_steps_per_cpu_s']:,.0f}; QP on {100 * r[f'{k}_qp_fraction']:.0f} % "
              f"of steps; {config or 'safety.yaml'})")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--json", type=str, default=None, help="write the figures to this file")
    ap.add_argument("--only", choices=["vector", "tracking", "shielded"], default=None,
                    help="vector: only raw, the vector env and its scaling; tracking: only "
                         "the tracking task of " + TRACKING_CONFIG + "; shielded: only the "
                         "shielded variants (bench_shielded)")
    args = ap.parse_args()
    if args.only == "shielded":
        r = bench_shielded(args.steps, args.repeats)
        r.update(steps=args.steps, repeats=args.repeats, load_average=os.getloadavg())
        _print_shielded(r)
    elif args.only == "tracking":
        r = bench_tracking(args.steps, args.repeats)
        _print_tracking(r)
    if args.only in ("shielded", "tracking"):
        if args.json:
            with open(args.json, "w") as f:
                json.dump(r, f, indent=2)
        return
    r = bench(args.steps, args.repeats, args.only)
    _print_vector(r)
    if args.only == "vector":
        if args.json:
            with open(args.json, "w") as f:
                json.dump(r, f, indent=2)
        return
    for key, target in TARGETS.items():
        v = r[key]
        shown = "n/a" if v is None else f"{v:,.0f}"
        note = f", base {r['residual_base']}" if key == "residual_steps_per_s" else ""
        print(f"{key:24s} {shown:>8s}  (target >= {target:,.0f}{note})")
    _print_shielded(r)
    print(f"{'multi-agent parallel':24s} {r['multi_agent_steps_per_s']:>8,.0f}")
    for name, v in r["residual_by_base"].items():
        s = "error: " + v["error"] if v.get("steps_per_s") is None else f"{v['steps_per_s']:,.0f}"
        print(f"  residual on {name:28s} {s}")
    print("reset (ms, median): " + ", ".join(f"{k} {v:.3f}" for k, v in r["reset_ms"].items()))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(r, f, indent=2)


if __name__ == "__main__":
    main()
