"""Evaluation on the tracking task's distribution: any controller on N seeded draws.

Draw ``k`` of seed ``S`` is the episode ``SlungLoad-v1``'s ``reset(seed=S + k)`` would
start (sub-env k of a vector env reset with ``seed=S`` starts it too): the reference of the
tracking distribution (``configs/tasks/tracking.yaml``), the full domain randomisation
(``configs/tasks/randomization.yaml``), both drawn by the env's own code
(``slung_env.envs.tracking.sample_episode_task``) from ``default_rng(S + k)`` (equal to
Gymnasium's ``np_random(S + k)``, tested). ``TaskDistribution.draw(seed)`` returns it as a
``TaskDraw``; ``fly_draw`` flies a controller on it through the one closed-loop runner
(``slung_env.runner.run_closed_loop``) on a simulator built from the drawn true parameters
and disturbances, started from the generator state the env's simulator reset starts from,
and stopped by the env's termination test (``EnvTermination``: the task kernel every env
step runs, and MuJoCo contacts). What differs from stepping the env: the runner measures the
initial state once more than the env does, so with sensor noise on, the noise and gust
samples after the first cycle are other samples of the same processes.

A draw is a success when the episode neither terminates nor has a slack event (over the
whole episode). Metrics are ``slung_env.metrics.summarize`` over the whole episode (from
t = 0; the scripted-scenario tables skip a Lissajous path's entry ramp instead).

Seeds: evaluation uses seeds >= ``EVALUATION_SEED_START`` (1,000,000); training and its
validation never reset an env with one (``check_training_seeds``, called by
``agents.common.make_env`` / ``make_vec_env``). ``slung-evaluate --controller SPEC
--distribution N --seed S`` defaults ``S`` to ``EVALUATION_SEED_START``.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
import multiprocessing
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from slung_env.control.base import Controller
from slung_env.control.registry import make_controller
from slung_env.envs.config import CostWeights, RewardWeights, TerminationConfig
from slung_env.envs.core import OBS_SIZE
from slung_env.envs.task import TASK_OUT, pack_task_constants
from slung_env.envs.task import evaluate as task_evaluate
from slung_env.envs.termination import TerminationReason, termination_name
from slung_env.envs.tracking import (
    resolve_randomization,
    resolve_tracking_config,
    sample_episode_task,
)
from slung_env.envs.tracking_env import V1_EPISODE_LENGTH_S
from slung_env.metrics import summarize
from slung_env.model.params import SystemParams
from slung_env.runner import RunLog, run_closed_loop
from slung_env.scenarios.randomization import DomainRandomization, DomainSample
from slung_env.scenarios.references import PayloadReference
from slung_env.scenarios.scenario import load_scenario
from slung_env.scenarios.tracking import TrackingSampler
from slung_env.scenarios.tracking_config import TrackingConfig
from slung_env.sim.disturbances import DisturbanceConfig
from slung_env.sim.simulator import Simulator
from slung_env.sim.state import SystemState

__all__ = ["EVALUATION_SEED_START", "is_evaluation_seed", "check_training_seeds", "TaskDraw",
           "TaskDistribution", "EnvTermination", "fly_draw", "draw_quantiles",
           "evaluate_distribution", "format_distribution", "write_report", "QUANTILES"]

#: First seed of the evaluation range: seeds >= this are for evaluation only.
EVALUATION_SEED_START = 1_000_000
#: The quantiles of per-draw RMSE reported over the draws (name: percentile).
QUANTILES = {"median": 50.0, "p90": 90.0}


def is_evaluation_seed(seed: int) -> bool:
    """True if ``seed`` lies in the evaluation range (>= ``EVALUATION_SEED_START``)."""
    return int(seed) >= EVALUATION_SEED_START


def check_training_seeds(first: int, count: int = 1, where: str = "seed") -> None:
    """Refuse training seeds that reach into the evaluation range.

    Args:
        first: the first seed (env k of a vector env is seeded ``first + k``).
        count: how many consecutive seeds are used.
        where: the field named in the error.

    Raises:
        ValueError: ``first + count - 1 >= EVALUATION_SEED_START`` (or ``first`` < 0).
    """
    last = int(first) + max(int(count), 1) - 1
    if int(first) < 0 or last >= EVALUATION_SEED_START:
        raise ValueError(
            f"{where} must keep every env seed in [0, {EVALUATION_SEED_START - 1}] (seeds >= "
            f"{EVALUATION_SEED_START:,} are reserved for evaluation on the task distribution);"
            f" got seeds {first}..{last}")


@dataclasses.dataclass(frozen=True)
class TaskDraw:
    """One episode of the tracking task, as ``SlungLoad-v1``'s ``reset(seed=seed)`` draws it.

    Attributes:
        seed: the env seed.
        family: ``waypoints``, ``lissajous`` or ``hover``.
        reference: the payload reference.
        sim_params: the simulator's true parameters (drawn payload mass, cable lengths).
        disturbances: the drawn wind, gusts, sensor noise and rotor efficiencies.
        initial_offset_m: (3,) payload offset from the reference start (m).
        domain: the domain draw (None with randomisation off).
        episode_length_s: the env's episode length (s).
        rng_state: the generator's state after the draws: where the env's simulator reset
            (initial state, wind and noise streams) starts.
    """

    seed: int
    family: str
    reference: PayloadReference
    sim_params: SystemParams
    disturbances: DisturbanceConfig
    initial_offset_m: np.ndarray
    domain: DomainSample | None
    episode_length_s: float
    rng_state: dict[str, Any]

    @property
    def name(self) -> str:
        """``"tracking:<seed>"``, the scenario name recorded in a run log."""
        return f"tracking:{self.seed}"

    def generator(self) -> np.random.Generator:
        """A new generator at ``rng_state`` (the simulator's reset stream) on the seed's
        ``SeedSequence``, as the env's is: the streams the simulator spawns from it (the
        accelerometer noise) are then the env's too, and the same on every call."""
        bit = np.random.PCG64(self.seed)
        bit.state = self.rng_state
        return np.random.Generator(bit)

    def describe(self) -> dict[str, Any]:
        """The drawn domain as plain numbers (JSON)."""
        d = self.disturbances
        return {"family": self.family,
                "payload_mass_kg": float(self.sim_params.payload.mass_kg),
                "cable_length_m": [float(x) for x in self.sim_params.cable_length_m],
                "wind_mean_m_s": [float(x) for x in d.wind.mean_m_s],
                "gust_std_m_s": float(d.wind.gust_std_m_s),
                "noise_position_m": float(d.noise.position_m),
                "rotor_efficiency": [float(x) for x in d.rotor_efficiency],
                "initial_offset_m": [float(x) for x in self.initial_offset_m]}


class TaskDistribution:
    """The tracking task's draws by seed (``SlungLoad-v1``'s defaults unless overridden).

    Args:
        tracking: reference distribution in any form ``SlungLoad-v1`` takes (None: the
            shipped ``configs/tasks/tracking.yaml``).
        domain_randomization: randomisation in any form the env takes (None / True: the
            shipped ``configs/tasks/randomization.yaml``; False: the nominal plant).
        params: the nominal model (``SystemParams()`` if None).
        scenario: the env's ``scenario`` (supplies the base plant; default ``"hover"``).
        episode_length_s: the env's episode length (s).
    """

    def __init__(self, tracking: TrackingConfig | Any = None,
                 domain_randomization: DomainRandomization | Any = None,
                 params: SystemParams | None = None, scenario: str = "hover",
                 episode_length_s: float = V1_EPISODE_LENGTH_S) -> None:
        if tracking is False:
            raise ValueError("tracking must describe a reference distribution (a "
                             "TrackingConfig, a mapping, a YAML path or None); got False")
        self.params = params or SystemParams()
        self.sampler = TrackingSampler(resolve_tracking_config(tracking), self.params)
        self.randomization = resolve_randomization(domain_randomization)
        spec = load_scenario(scenario)
        self._base_params = spec.sim_params(self.params)
        self._base_disturbances = spec.disturbances
        self.episode_length_s = float(episode_length_s)

    def draw(self, seed: int) -> TaskDraw:
        """The episode of ``reset(seed=seed)``.

        Raises:
            ValueError: ``seed`` is not an integer >= 0.
        """
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError(f"seed must be an integer >= 0; got {seed!r}")
        rng = np.random.default_rng(int(seed))
        task = sample_episode_task(self.sampler, self.randomization, self.params,
                                   self._base_params, rng)
        return TaskDraw(
            seed=int(seed), family=task.draw.family, reference=task.draw.reference,
            sim_params=self._base_params if task.true_params is None else task.true_params,
            disturbances=(self._base_disturbances if task.domain is None
                          else task.domain.disturbances),
            initial_offset_m=np.asarray(task.initial_offset_m, dtype=float),
            domain=task.domain, episode_length_s=self.episode_length_s,
            rng_state=rng.bit_generator.state)


class EnvTermination:
    """The env's termination test on the runner's true state (a ``run_closed_loop`` ``stop``).

    Calls the task kernel every env step runs (``slung_env.envs.task.evaluate``) with the
    env's termination thresholds, then, as the env core does, ends on any MuJoCo contact
    (``TerminationConfig.on_contact``); the runner itself stops on simulator warnings.

    Args:
        reference: the payload reference of the run.
        params: the nominal model (what the env's task constants are packed from).
        termination: the thresholds (default: ``TerminationConfig()``, the env's).
    """

    def __init__(self, reference: PayloadReference, params: SystemParams,
                 termination: TerminationConfig | None = None) -> None:
        self.reference = reference
        self.termination = termination or TerminationConfig()
        self._k = pack_task_constants(params, RewardWeights(), CostWeights(), self.termination)
        self._u = params.hover_thrusts_w()  # only the cost terms read it
        self._a = np.zeros(6)
        self._obs = np.empty(OBS_SIZE, dtype=np.float32)
        self._out = np.zeros(TASK_OUT.size)

    def __call__(self, t: float, s: SystemState, sim: Simulator) -> str | None:
        code = task_evaluate(s.payload_pos_w, s.payload_vel_w, s.cable_dir, s.cable_omega_w,
                             s.uav_rot_w, s.uav_omega_b, s.tension_n, s.payload_pos_w,
                             s.payload_vel_w, s.cable_dir, s.uav_pos_w, s.uav_rot_w,
                             s.tension_n, self.reference.sample(t), self._u, self._a, self._a,
                             self._k, self._obs, self._out)
        if code == TerminationReason.NONE and self.termination.on_contact \
                and sim.data.ncon > 0:
            code = TerminationReason.COLLISION
        return termination_name(code)


def fly_draw(controller: Controller, draw: TaskDraw, params: SystemParams | None = None, *,
             duration_s: float | None = None, label: str | None = None
             ) -> tuple[dict[str, Any], RunLog]:
    """Fly ``controller`` (reset at the start) on ``draw``; summarise the episode.

    Args:
        controller: any ``Controller`` built on the nominal model ``params``.
        draw: the episode (``TaskDistribution.draw``).
        params: the controller's nominal model (default ``SystemParams()``).
        duration_s: episode length (s; default ``draw.episode_length_s``); shorter runs
            for tests.
        label: ``summary["controller"]`` (default: the controller's ``name``).

    Returns:
        (summary: ``slung_env.metrics.summarize`` over the whole episode plus ``seed``,
        ``success``, ``termination_reason`` and ``domain``; the run's log).
    """
    model = params or SystemParams()
    sim = Simulator(draw.sim_params, draw.disturbances)
    log = run_closed_loop(controller, draw.reference, sim, model, scenario=draw.name,
                          seed=draw.generator(),
                          duration_s=draw.episode_length_s if duration_s is None
                          else duration_s, initial_offset_m=draw.initial_offset_m,
                          stop=EnvTermination(draw.reference, model))
    if label is not None:
        log.controller = label
    summary = summarize(dataclasses.replace(log, metrics_start_s=0.0), model)
    summary.update(seed=draw.seed, success=summary["terminated"] is None
                   and summary["slack_events"] == 0,
                   termination_reason=summary["terminated"], domain=draw.describe())
    return summary, log


def draw_quantiles(values: Sequence[float]) -> dict[str, float]:
    """Mean, ``QUANTILES`` (numpy's linear percentiles) and max of per-draw values.

    Raises:
        ValueError: no values.
    """
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        raise ValueError("draw_quantiles needs at least one value")
    out = {"mean": float(x.mean())}
    out.update({name: float(np.percentile(x, q)) for name, q in QUANTILES.items()})
    out["max"] = float(x.max())
    return out


def _fly_job(job: tuple[Callable[[], Controller], TaskDistribution, int, float | None,
                        str | None]) -> dict[str, Any]:
    """One draw's summary with its wall time (module-level, so a process pool can run it)."""
    factory, distribution, seed, duration_s, label = job
    t0 = time.perf_counter()
    summary, _ = fly_draw(factory(), distribution.draw(seed), distribution.params,
                          duration_s=duration_s, label=label)
    summary["wall_s"] = round(time.perf_counter() - t0, 3)
    return summary


def _draw_row(s: dict[str, Any]) -> dict[str, Any]:
    """The per-draw entry of the report."""
    return {"seed": s["seed"], "family": s["domain"]["family"], "success": s["success"],
            "termination_reason": s["termination_reason"], "slack_events": s["slack_events"],
            "cycles": s["cycles"], "rmse_m": s["rmse_m"],
            "max_abs_error_m": s["max_abs_error_m"], "domain": s["domain"],
            "wall_s": s["wall_s"]}


def evaluate_distribution(controller: str | Callable[[], Controller], draws: int,
                          seed: int = EVALUATION_SEED_START, *,
                          distribution: TaskDistribution | None = None,
                          duration_s: float | None = None, label: str | None = None,
                          workers: int = 1) -> dict[str, Any]:
    """Fly a controller on draws ``seed .. seed + draws - 1`` of the tracking task.

    Args:
        controller: a registered controller name, or a picklable zero-argument factory of
            a fresh ``Controller`` (one per draw; e.g. ``functools.partial``).
        draws: N >= 1.
        seed: the first draw's seed (default: the start of the evaluation range).
        distribution: the task (default ``TaskDistribution()``, the shipped configs).
        duration_s: episode length (s; default the env's); shorter runs for tests.
        label: the report's ``controller`` (default: the name, or the factory's product's).
        workers: processes flying the draws (spawned; results do not depend on it).

    Returns:
        ``{"controller", "draws", "seeds": [first, last], "success_rate", "successes",
        "rmse_m": {axis: {"mean", "median", "p90", "max"}}, "termination_reasons":
        {reason: count}, "slack_events", "draws_with_slack", "families": {family: count},
        "per_draw": [...], "episode_length_s", "wall_s"}``.

    Raises:
        ValueError: ``draws`` < 1, ``workers`` < 1, or a negative seed.
    """
    if isinstance(draws, bool) or not isinstance(draws, int) or draws < 1:
        raise ValueError(f"draws must be an integer >= 1; got {draws!r}")
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers must be an integer >= 1; got {workers!r}")
    dist = distribution or TaskDistribution()
    if isinstance(controller, str):
        name = controller
        factory: Callable[[], Controller] = functools.partial(make_controller, controller,
                                                              dist.params, None)
    else:
        factory, name = controller, None
    jobs = [(factory, dist, seed + k, duration_s, label or name) for k in range(draws)]
    t0 = time.perf_counter()
    if workers == 1:
        runs = [_fly_job(j) for j in jobs]
    else:
        ctx = multiprocessing.get_context("spawn")  # torch / numba threads and fork do not mix
        with ProcessPoolExecutor(workers, mp_context=ctx) as pool:
            runs = list(pool.map(_fly_job, jobs))
    reasons: dict[str, int] = {}
    families: dict[str, int] = {}
    for s in runs:
        if s["termination_reason"] is not None:
            reasons[s["termination_reason"]] = reasons.get(s["termination_reason"], 0) + 1
        families[s["domain"]["family"]] = families.get(s["domain"]["family"], 0) + 1
    successes = sum(bool(s["success"]) for s in runs)
    return {
        "controller": label or name or runs[0]["controller"],
        "draws": draws,
        "seeds": [seed, seed + draws - 1],
        "success_rate": successes / draws,
        "successes": successes,
        "rmse_m": {a: draw_quantiles([s["rmse_m"][a] for s in runs]) for a in "xyz"},
        "termination_reasons": reasons,
        "slack_events": int(sum(s["slack_events"] for s in runs)),
        "draws_with_slack": int(sum(s["slack_events"] > 0 for s in runs)),
        "families": families,
        "episode_length_s": dist.episode_length_s if duration_s is None else duration_s,
        "wall_s": round(time.perf_counter() - t0, 2),
        "per_draw": [_draw_row(s) for s in runs],
    }


def format_distribution(report: dict[str, Any]) -> str:
    """The human-readable summary of an ``evaluate_distribution`` report."""
    r = report
    lines = [f"{r['controller']} on {r['draws']} tracking draws (seeds {r['seeds'][0]}.."
             f"{r['seeds'][1]}, {r['episode_length_s']:g} s each): success "
             f"{r['successes']}/{r['draws']} ({100 * r['success_rate']:.1f} %)",
             "| axis | RMSE mean (m) | median | p90 | max |", "|---|---|---|---|---|"]
    lines += [f"| {a} | {q['mean']:.4f} | {q['median']:.4f} | {q['p90']:.4f} | {q['max']:.4f} |"
              for a, q in r["rmse_m"].items()]
    lines.append(f"terminations: {r['termination_reasons'] or 'none'}; slack events "
                 f"{r['slack_events']} in {r['draws_with_slack']} draws; {r['wall_s']:.0f} s")
    for d in r["per_draw"]:
        if not d["success"]:
            why = d["termination_reason"] or f"{d['slack_events']} slack events"
            dom = d["domain"]
            lines.append(f"  failed: seed {d['seed']} ({d['family']}): {why}; rotor efficiency "
                         f"{dom['rotor_efficiency']}, payload {dom['payload_mass_kg']:.3f} kg, "
                         f"wind {math.hypot(*dom['wind_mean_m_s'][:2]):.2f} m/s, gust std "
                         f"{dom['gust_std_m_s']:.2f} m/s")
    return "\n".join(lines)


def write_report(report: dict[str, Any], path: str | Path) -> Path:
    """Write ``report`` as JSON to ``path`` (parents created)."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(json.dumps(report, indent=1))
    return p
