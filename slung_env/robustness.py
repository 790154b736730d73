"""Robustness sweep: one disturbance at a time, RMSE against its size (scripts/robustness.py).

Each *axis* varies one mismatch from the nominal (level 0: no disturbance) while everything
else stays nominal; every (controller, reference, axis, level) is one closed-loop run with
seed 0: ``slung_env.evaluation.evaluate`` for a registered controller, or the caller's
``run`` (a saved policy: ``agents.policies.evaluate_any``, which the library does not
import). A run *fails* when it is terminated, slackens a cable, or its RMSE exceeds
``FAIL_RMSE_M`` on some axis; the table reports, per controller, the failing level closest
to the nominal.
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

from slung_env.evaluation import evaluate
from slung_env.scenarios.scenario import ScenarioSpec, scenario_from_dict

__all__ = ["Axis", "AXES", "FAIL_RMSE_M", "RunResult", "sweep", "run_registered",
           "write_results", "scenario_for", "breaking_points", "markdown_table", "plot"]

#: RMSE (m, any axis) above which a run counts as diverged.
FAIL_RMSE_M = 0.15


@dataclasses.dataclass(frozen=True)
class Axis:
    """One swept disturbance.

    Attributes:
        name: key in the results.
        label: axis label of the plot (with unit).
        levels: disturbance sizes, the nominal (no disturbance) first.
        scenario: level -> the scenario mapping's ``disturbances`` / ``mismatch`` entries.
    """

    name: str
    label: str
    levels: tuple[float, ...]
    scenario: Callable[[float], dict[str, Any]]


def _eff_one(level: float) -> dict[str, Any]:
    return {"disturbances": {"rotor_efficiency": [1.0, level]}}


def _eff_both(level: float) -> dict[str, Any]:
    return {"disturbances": {"rotor_efficiency": [level, level]}}


def _mass(level: float) -> dict[str, Any]:
    return {"mismatch": {"payload_mass_kg": level}}


def _cable(level: float) -> dict[str, Any]:
    # true lengths L (1 + d, 1 - d) while the controller models L = 1 m each: the payload
    # then hangs off the formation's symmetry axis as well as lower or higher.
    return {"mismatch": {"cable_length_m": [1.0 + level, 1.0 - level]}}


def _wind(level: float) -> dict[str, Any]:
    # mean along x (across the formation plane's normal: it pushes along the cables' plane)
    # with gusts of half the mean speed, 0.5 s correlation time
    return {"disturbances": {"wind": {"mean_m_s": [level, 0.0, 0.0], "gust_std_m_s": 0.5 * level,
                                      "gust_time_constant_s": 0.5}}}


AXES: tuple[Axis, ...] = (
    Axis("rotor_efficiency_uav2", "UAV 2 rotor efficiency", (1.0, 0.9, 0.85, 0.8, 0.7),
         _eff_one),
    Axis("rotor_efficiency_both", "both UAVs' rotor efficiency", (1.0, 0.9, 0.85, 0.8, 0.7),
         _eff_both),
    Axis("payload_mass_kg", "true payload mass (kg), model 0.32", (0.32, 0.2, 0.45, 0.6), _mass),
    Axis("cable_length_mismatch", "cable lengths (1+d, 1-d) m, model 1 m: d",
         (0.0, -0.1, -0.05, 0.05, 0.1), _cable),
    Axis("wind_mean_m_s", "mean wind along x (m/s), gust std = mean / 2", (0.0, 1.0, 2.0, 3.0),
         _wind),
)


@dataclasses.dataclass(frozen=True)
class RunResult:
    """One run of the sweep (RMSE and max |e| per axis in m)."""

    controller: str
    reference: str
    axis: str
    level: float
    rmse_m: dict[str, float]
    max_abs_error_m: dict[str, float]
    slack_events: int
    terminated: str | None
    wall_s: float

    @property
    def worst_rmse_m(self) -> float:
        return max(self.rmse_m.values())

    @property
    def failed(self) -> bool:
        bad = not all(math.isfinite(v) for v in self.rmse_m.values())
        return (bad or self.terminated is not None or self.slack_events > 0
                or self.worst_rmse_m > FAIL_RMSE_M)


def scenario_for(reference: str, axis: Axis, level: float) -> ScenarioSpec:
    """The scenario of one sweep point."""
    data = {"description": f"{reference}, {axis.name} = {level:g}",
            "reference": {"name": reference}, **axis.scenario(level)}
    return scenario_from_dict(f"{reference}-{axis.name}-{level:g}", data)


def run_registered(controller: str, spec: ScenarioSpec) -> dict[str, Any]:
    """The summary of ``evaluate(controller, spec, seed=0)`` (a registered controller name;
    an unknown name raises ``ValueError`` listing the registered ones)."""
    return evaluate(controller, spec, seed=0)[0]


def sweep(controllers: Sequence[str], references: Sequence[str] = ("staircase", "figure8"),
          axes: Iterable[Axis] = AXES,
          progress: Callable[[RunResult], None] | None = None,
          run: Callable[[str, ScenarioSpec], dict[str, Any]] = run_registered,
          ) -> list[RunResult]:
    """Run every (controller, reference, axis, level); the nominal level runs once per
    (controller, reference) and is shared by all axes.

    Args:
        run: (controller spec, scenario) -> the ``slung_env.evaluation.evaluate`` summary of
            one seed-0 run; the default knows the registered controllers, a caller with
            saved policies passes e.g. ``agents.policies.evaluate_any`` (seed 0) instead.
    """
    axes = tuple(axes)
    out: list[RunResult] = []
    for ref in references:
        for ctrl in controllers:
            nominal: dict[str, Any] | None = None
            for axis in axes:
                for j, level in enumerate(axis.levels):
                    t0 = time.perf_counter()
                    if j == 0 and nominal is not None:
                        s = nominal
                    else:
                        s = run(ctrl, scenario_for(ref, axis, level))
                        if j == 0:
                            nominal = s
                    res = RunResult(ctrl, ref, axis.name, float(level),
                                    {k: float(v) for k, v in s["rmse_m"].items()},
                                    {k: float(v) for k, v in s["max_abs_error_m"].items()},
                                    int(s["slack_events"]), s["terminated"],
                                    time.perf_counter() - t0)
                    out.append(res)
                    if progress is not None:
                        progress(res)
    return out


def _cell(r: RunResult) -> str:
    x, y, z = (r.rmse_m[a] for a in "xyz")
    text = f"{x:.3f} / {y:.3f} / {z:.3f}"
    if r.terminated:
        return text + " (terminated)"
    if r.failed:
        return text + (f" **x** ({r.slack_events} slack)" if r.slack_events else " **x**")
    return text


def breaking_points(results: Sequence[RunResult],
                    axes: Iterable[Axis] = AXES) -> dict[tuple[str, str, str], str]:
    """(controller, reference, axis) -> 'passes all' or the failing level closest to the
    nominal (the axis's first level)."""
    nominal = {a.name: a.levels[0] for a in axes}
    out: dict[tuple[str, str, str], str] = {}
    worst: dict[tuple[str, str, str], float] = {}
    for r in results:
        key = (r.controller, r.reference, r.axis)
        out.setdefault(key, "passes all")
        if r.failed:
            dist = abs(r.level - nominal.get(r.axis, 0.0))
            if dist < worst.get(key, math.inf):
                worst[key] = dist
                out[key] = f"fails at {r.level:g}"
    return out


def markdown_table(results: Sequence[RunResult], axes: Iterable[Axis] = AXES) -> str:
    """Markdown: per reference and axis, RMSE x / y / z (m) per controller and level."""
    axes = tuple(axes)
    ctrls = list(dict.fromkeys(r.controller for r in results))
    refs = list(dict.fromkeys(r.reference for r in results))
    by = {(r.controller, r.reference, r.axis, r.level): r for r in results}
    brk = breaking_points(results, axes)
    lines = ["# Robustness sweep", "",
             "One disturbance at a time (the others nominal), seed 0; cells are payload RMSE "
             f"x / y / z (m); **x** marks a failure (RMSE > {FAIL_RMSE_M} m on an axis, a "
             "slack cable or a terminated run). Regenerate with `python scripts/robustness.py`.",
             ""]
    for ref in refs:
        lines.append(f"## {ref}")
        for axis in axes:
            lines += ["", f"### {axis.label}", "",
                      "| controller | " + " | ".join(f"{lv:g}" for lv in axis.levels)
                      + " | first failure |",
                      "|---|" + "---|" * (len(axis.levels) + 1)]
            for c in ctrls:
                cells = [_cell(by[(c, ref, axis.name, lv)]) if (c, ref, axis.name, lv) in by
                         else "-" for lv in axis.levels]
                lines.append(f"| {c} | " + " | ".join(cells) + f" | "
                             f"{brk.get((c, ref, axis.name), '-')} |")
        lines.append("")
    return "\n".join(lines)


def plot(results: Sequence[RunResult], path: Path, axes: Iterable[Axis] = AXES) -> Path:
    """One PNG: a row per reference, a column per axis, worst-axis RMSE vs level (log y)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    axes = tuple(axes)
    refs = list(dict.fromkeys(r.reference for r in results))
    ctrls = list(dict.fromkeys(r.controller for r in results))
    fig, grid = plt.subplots(len(refs), len(axes), figsize=(4 * len(axes), 3.3 * len(refs)),
                             squeeze=False)
    for i, ref in enumerate(refs):
        for j, axis in enumerate(axes):
            ax = grid[i][j]
            for c in ctrls:
                pts = sorted((r.level, r.worst_rmse_m, r.failed) for r in results
                             if r.controller == c and r.reference == ref and r.axis == axis.name)
                if not pts:
                    continue
                xs = [p[0] for p in pts]
                ys = [min(p[1], 10.0) if math.isfinite(p[1]) else 10.0 for p in pts]
                line, = ax.plot(xs, ys, marker="o", label=c)
                fx = [p[0] for p in pts if p[2]]
                fy = [min(p[1], 10.0) if math.isfinite(p[1]) else 10.0 for p in pts if p[2]]
                ax.plot(fx, fy, "x", color=line.get_color(), markersize=10, mew=2)
            ax.axhline(FAIL_RMSE_M, color="grey", lw=0.8, ls="--")
            ax.set_yscale("log")
            ax.set_xlabel(axis.label, fontsize=8)
            if j == 0:
                ax.set_ylabel(f"{ref}: worst-axis RMSE (m)")
            ax.grid(True, which="both", alpha=0.3)
    grid[0][0].legend(fontsize=8)
    fig.suptitle("RMSE vs disturbance size (x: failed run; dashed: failure threshold)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_results(results: Sequence[RunResult], out_dir: Path,
                  axes: Iterable[Axis] = AXES, with_plot: bool = True) -> list[Path]:
    """Write OUT/robustness.md, OUT/robustness.json and OUT/robustness.png."""
    axes = tuple(axes)
    out_dir.mkdir(parents=True, exist_ok=True)
    md = out_dir / "robustness.md"
    md.write_text(markdown_table(results, axes) + "\n")
    js = out_dir / "robustness.json"
    js.write_text(json.dumps({
        "fail_rmse_m": FAIL_RMSE_M,
        "axes": [{"name": a.name, "label": a.label, "levels": list(a.levels)} for a in axes],
        "runs": [{**dataclasses.asdict(r), "failed": r.failed} for r in results],
    }, indent=1))
    paths = [md, js]
    if with_plot:
        paths.append(plot(results, out_dir / "robustness.png", axes))
    return paths
