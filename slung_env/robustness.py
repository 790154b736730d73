"""Robustness sweep: one disturbance at a time, RMSE against its size (scripts/robustness.py).

Each *axis* varies one mismatch from the nominal (level 0: no disturbance) while everything
else stays nominal; every (controller, reference, axis, level) is one closed-loop run of
``slung_env.evaluation.evaluate`` with seed 0 (saved policies through
``agents.policies.evaluate_any``). A run *fails* when it is terminated, slackens a cable,
or its RMSE exceeds ``FAIL_RMSE_M`` on some axis; the table reports, per controller, the
failing level closest to the nominal.
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

from slung_env.scenarios.scenario import ScenarioSpec, scenario_from_dict

__all__ = ["Axis", "AXES", "BARS", "Bar", "FAIL_RMSE_M", "RunResult", "check_bars", "sweep",
           "write_results", "scenario_for"]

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


def _run(controller: str, spec: ScenarioSpec) -> dict[str, Any]:
    if ":" in controller:  # a saved policy (agents.policies spec)
        from agents.policies import evaluate_any
        return evaluate_any(controller, spec, seed=0)[0]  # type: ignore[arg-type]
    from slung_env.evaluation import evaluate
    return evaluate(controller, spec, seed=0)[0]


def sweep(controllers: Sequence[str], references: Sequence[str] = ("staircase", "figure8"),
          axes: Iterable[Axis] = AXES,
          progress: Callable[[RunResult], None] | None = None) -> list[RunResult]:
    """Run every (controller, reference, axis, level); the nominal level runs once per
    (controller, reference) and is shared by all axes."""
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
                        s = _run(ctrl, scenario_for(ref, axis, level))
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


@dataclasses.dataclass(frozen=True)
class Bar:
    """One of issue 13's acceptance bars for ``at-dea-robust``.

    Attributes:
        reference: ``staircase`` or ``figure8``.
        efficiency: (UAV 1, UAV 2) rotor efficiency in the simulator.
        rmse_max_m: RMSE bound on every axis (m); None: relative to ``relative_to``.
        relative_to: reference whose nominal AT-DEA RMSE, times 1.1, is the bound per axis.
        no_slack: the run must not slacken a cable.
    """

    reference: str
    efficiency: tuple[float, float]
    rmse_max_m: float | None = None
    relative_to: str | None = None
    no_slack: bool = False


#: The bars of issue 13: figure-eight under rotor loss, and nominal / rotor-loss staircase
#: and nominal figure-eight within 10 % of nominal AT-DEA (the rotor-loss scenario is the
#: staircase with UAV 1 at 85 %).
BARS: tuple[Bar, ...] = (
    Bar("figure8", (1.0, 0.8), 0.05, no_slack=True),
    Bar("figure8", (1.0, 0.7), 0.15),
    Bar("figure8", (0.85, 0.85), 0.03),
    Bar("figure8", (1.0, 1.0), relative_to="figure8"),
    Bar("staircase", (1.0, 1.0), relative_to="staircase"),
    Bar("staircase", (0.85, 1.0), relative_to="staircase"),
    Bar("staircase", (1.0, 0.8), relative_to="staircase"),
    Bar("staircase", (0.85, 0.85), relative_to="staircase"),
    Bar("staircase", (1.0, 0.7), relative_to="staircase"),
)


def check_bars(controller: str = "at-dea-robust", bars: Sequence[Bar] = BARS,
               ) -> list[dict[str, Any]]:
    """Run every bar (seed 0) and compare; AT-DEA's nominal runs give the relative bounds.

    Returns one dict per bar: reference, efficiency, rmse_m, bound_m (per axis), slack
    events, met.
    """
    from slung_env.evaluation import evaluate
    nominal = {ref: evaluate("at-dea", scenario_for(ref, AXES[0], 1.0), seed=0)[0]["rmse_m"]
               for ref in sorted({b.relative_to for b in bars if b.relative_to})}
    out = []
    for bar in bars:
        data = {"description": f"{bar.reference}, rotor efficiency {bar.efficiency}",
                "reference": {"name": bar.reference},
                "disturbances": {"rotor_efficiency": list(bar.efficiency)}}
        s = evaluate(controller, scenario_from_dict(f"{bar.reference}-bar", data), seed=0)[0]
        bound = ({a: 1.1 * nominal[bar.relative_to][a] for a in "xyz"} if bar.relative_to
                 else {a: bar.rmse_max_m for a in "xyz"})
        met = all(s["rmse_m"][a] <= bound[a] for a in "xyz") and not (
            bar.no_slack and s["slack_events"]) and not s["terminated"]
        out.append({"reference": bar.reference, "efficiency": bar.efficiency,
                    "rmse_m": dict(s["rmse_m"]), "bound_m": bound,
                    "slack_events": int(s["slack_events"]), "met": bool(met)})
    return out
