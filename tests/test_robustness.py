"""The robustness sweep (slung_env/robustness.py): scenarios, failure logic, outputs, runs."""

from __future__ import annotations

import json

import pytest

from slung_env.robustness import (
    AXES,
    FAIL_RMSE_M,
    Axis,
    RunResult,
    breaking_points,
    markdown_table,
    scenario_for,
    sweep,
    write_results,
)


def _axis(name):
    return next(a for a in AXES if a.name == name)


def test_axes_start_at_the_nominal_and_span_the_issue_ranges():
    levels = {a.name: a.levels for a in AXES}
    assert levels["rotor_efficiency_uav2"][0] == 1.0 and min(levels["rotor_efficiency_uav2"]) == 0.7
    assert levels["rotor_efficiency_both"][0] == 1.0 and min(levels["rotor_efficiency_both"]) == 0.7
    assert levels["payload_mass_kg"][0] == 0.32
    assert (min(levels["payload_mass_kg"]), max(levels["payload_mass_kg"])) == (0.2, 0.6)
    assert levels["cable_length_mismatch"][0] == 0.0
    assert max(abs(v) for v in levels["cable_length_mismatch"]) == 0.1
    assert levels["wind_mean_m_s"][0] == 0.0 and max(levels["wind_mean_m_s"]) == 3.0


def test_scenarios_carry_the_disturbance():
    s = scenario_for("figure8", _axis("rotor_efficiency_uav2"), 0.8)
    assert s.reference_name == "figure8" and s.disturbances.rotor_efficiency == (1.0, 0.8)
    assert scenario_for("staircase", _axis("rotor_efficiency_both"), 0.7).disturbances \
        .rotor_efficiency == (0.7, 0.7)
    assert scenario_for("staircase", _axis("payload_mass_kg"), 0.6).payload_mass_kg == 0.6
    assert scenario_for("staircase", _axis("cable_length_mismatch"), -0.1).cable_length_m \
        == pytest.approx((0.9, 1.1))
    w = scenario_for("staircase", _axis("wind_mean_m_s"), 2.0).disturbances.wind
    assert w.mean_m_s == (2.0, 0.0, 0.0) and w.gust_std_m_s == 1.0
    nominal = scenario_for("staircase", _axis("wind_mean_m_s"), 0.0)
    assert not nominal.disturbances.wind.active


def _result(level, rmse, slack=0, terminated=None, axis="a"):
    return RunResult("c", "r", axis, level, {"x": rmse, "y": 0.0, "z": 0.0},
                     {"x": rmse, "y": 0.0, "z": 0.0}, slack, terminated, 0.0)


def test_failure_and_breaking_points():
    assert not _result(0.0, FAIL_RMSE_M).failed
    assert _result(0.0, FAIL_RMSE_M + 1e-6).failed
    assert _result(0.0, 0.01, slack=1).failed
    assert _result(0.0, 0.01, terminated="MuJoCo warning").failed
    assert _result(0.0, float("nan")).failed
    ax = Axis("a", "a", (0.0, -0.1, 0.05, 0.1), lambda v: {})
    res = [_result(0.0, 0.01), _result(-0.1, 1.0), _result(0.05, 0.5), _result(0.1, 0.01)]
    assert breaking_points(res, [ax])[("c", "r", "a")] == "fails at 0.05"  # closest failure
    assert breaking_points(res[:1] + res[3:], [ax])[("c", "r", "a")] == "passes all"


def test_sweep_writes_table_json_and_plot(tmp_path):
    axis = Axis("rotor_efficiency_uav2", "UAV 2 rotor efficiency", (1.0, 0.9),
                _axis("rotor_efficiency_uav2").scenario)
    seen = []
    results = sweep(["dea-nominal"], ["hover"], [axis], seen.append)
    assert [r.level for r in results] == [1.0, 0.9] and len(seen) == 2
    assert all(not r.failed for r in results)
    # the lost thrust shows: the 90 % run tracks worse than the nominal one
    assert results[1].worst_rmse_m > results[0].worst_rmse_m
    paths = write_results(results, tmp_path, [axis])
    assert {p.name for p in paths} == {"robustness.md", "robustness.json", "robustness.png"}
    data = json.loads((tmp_path / "robustness.json").read_text())
    assert len(data["runs"]) == 2 and data["runs"][1]["level"] == 0.9
    assert "| dea-nominal |" in markdown_table(results, [axis])


def test_sweep_runs_the_callers_run_and_shares_the_nominal():
    """A saved policy reaches the sweep through ``run`` (the library imports no policies)."""
    axis = Axis("rotor_efficiency_uav2", "UAV 2 rotor efficiency", (1.0, 0.9, 0.8),
                _axis("rotor_efficiency_uav2").scenario)
    calls = []

    def run(controller, spec):
        calls.append((controller, spec.disturbances.rotor_efficiency))
        e = spec.disturbances.rotor_efficiency[1]
        return {"rmse_m": {"x": 1.0 - e, "y": 0.0, "z": 0.0},
                "max_abs_error_m": {"x": 0.0, "y": 0.0, "z": 0.0},
                "slack_events": 0, "terminated": None}

    results = sweep(["ppo:some_policy"], ["hover"], [axis, axis], run=run)
    # the nominal level runs once for both axes
    assert calls == [("ppo:some_policy", (1.0, 1.0)), ("ppo:some_policy", (1.0, 0.9)),
                     ("ppo:some_policy", (1.0, 0.8)), ("ppo:some_policy", (1.0, 0.9)),
                     ("ppo:some_policy", (1.0, 0.8))]
    assert [r.rmse_m["x"] for r in results] == pytest.approx([0.0, 0.1, 0.2] * 2)
    assert [r.failed for r in results] == [False, False, True] * 2  # 0.2 m > FAIL_RMSE_M


def test_the_default_run_knows_registered_controllers_only():
    with pytest.raises(ValueError, match="unknown controller"):
        sweep(["ppo:some_policy"], ["hover"], [_axis("rotor_efficiency_uav2")])
