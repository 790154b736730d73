"""agents.saferl_report: rates from the cumulative training counts, the table row of a
run, the held-out cells, and the files it writes (synthetic runs)."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
import yaml

import agents.saferl_report as st


def _point(steps, any_, terms, cost, rmse):
    return {"timesteps": steps, "wall_s": steps / 1000, "rmse_x_m": rmse, "rmse_y_m": rmse,
            "rmse_z_m": rmse, "rmse_max_axis_m": rmse, "ep_rew_mean": 1.0,
            "hard_limit_steps": any_, "episodes": steps // 100, "terminations": terms,
            "cost_sum": cost}


def _write_run(d: Path, shield: bool, counts, terms, cost, lag=None):
    d.mkdir(parents=True)
    curve = [_point(1000, counts["any"] // 2, {}, cost / 4, 0.5),
             _point(4000, counts["any"], terms, cost, 0.1)]
    summary = {"timesteps": 4000, "train_wall_s": 120.0, "hard_limit_counts": counts,
               "training_outcomes": {"episodes": 40, "terminations": terms, "cost_sum": cost},
               "curve": curve}
    (d / "model_summary.json").write_text(json.dumps(summary))
    (d / "config.yaml").write_text(yaml.safe_dump({"algo": "ppo", "env": {"shield": shield}}))
    if lag is not None:
        (d / "lagrangian.json").write_text(json.dumps(
            {"columns": ["timesteps", "mean_cost", "multiplier"], "history": lag}))


def test_interval_rates_difference_the_cumulative_counts():
    curve = [_point(1000, 10, {"a": 1}, 2.0, 1.0), _point(3000, 30, {"a": 2, "b": 3}, 2.0, 1.0)]
    r = st.interval_rates(curve)
    assert r[0] == pytest.approx({"timesteps": 1000, "violations_per_step": 0.01,
                                  "crashes_per_step": 0.001, "cost_per_step": 0.002})
    assert r[1] == pytest.approx({"timesteps": 3000, "violations_per_step": 20 / 2000,
                                  "crashes_per_step": 4 / 2000, "cost_per_step": 0.0})
    with pytest.raises(ValueError, match="increase"):
        st.interval_rates([curve[1], curve[0]])


def test_per_million():
    assert st.per_million(3, 400_000) == pytest.approx(7.5)
    with pytest.raises(ValueError, match="steps"):
        st.per_million(1, 0)


def test_build_writes_table_curves_and_csv(tmp_path):
    counts = {"thrust": 4, "tilt": 6, "tension": 2, "tension_max": 0, "any": 8,
              "steps": 4000, "shield_fallbacks": 0, "shield_corrections": 0}
    _write_run(tmp_path / "a", True, dict.fromkeys(counts, 0) | {"steps": 4000,
                                                                 "shield_corrections": 7}, {}, 0.0)
    _write_run(tmp_path / "c", False, counts, {"out_of_bounds": 2, "ground_contact": 1}, 1.5,
               lag=[[2000, 0.5, 0.4], [4000, 0.25, 0.6]])
    ev = tmp_path / "eval"
    ev.mkdir()
    for seed, x in ((0, 0.1), (1, 0.3)):
        (ev / f"c_hover_s{seed}.json").write_text(json.dumps(
            {"rmse_m": {"x": x, "y": 0.2, "z": 0.05}, "terminated": None}))
    (ev / "c_staircase_s0.json").write_text(json.dumps(
        {"rmse_m": {"x": 1.0, "y": 2.0, "z": 3.0}, "terminated": "out_of_bounds"}))
    out = tmp_path / "out"
    table = st.build({"a": tmp_path / "a", "c": tmp_path / "c"}, ev, out)
    lines = table.strip().splitlines()
    assert len(lines) == 4
    cols = [c.strip() for c in lines[0].strip("|").split("|")]
    row_c = dict(zip(cols, [c.strip() for c in lines[3].strip("|").split("|")], strict=True))
    row_a = dict(zip(cols, [c.strip() for c in lines[2].strip("|").split("|")], strict=True))
    assert (row_a["shield"], row_c["shield"]) == ("yes", "no")
    assert (row_a["shield corrections"], row_c["shield corrections"]) == ("7", "-")
    assert row_c["hard-limit steps (any) / 1M"] == "2,000"  # 8 in 4000 steps
    assert (row_c["thrust steps"], row_c["tilt steps"], row_c["T<0 steps"]) == ("4", "6", "2")
    assert row_c["crashes / 1M"] == "750.0"
    assert row_c["terminations"] == "ground_contact 1, out_of_bounds 2"
    assert row_c["final lambda"] == "0.6" and row_a["final lambda"] == "-"
    assert row_c["hover RMSE x/y/z (m)"] == "0.200 / 0.200 / 0.050 (2 seeds)"
    assert row_c["staircase RMSE x/y/z (m)"] == "1.000 / 2.000 / 3.000 (1 seed, 1 terminated)"
    assert row_a["hover RMSE x/y/z (m)"] == "n/a"
    assert (out / "table.md").read_text() == table
    assert (out / "curves.png").stat().st_size > 10_000
    with (out / "c_curve.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert float(rows[1]["violations_per_step"]) == pytest.approx(4 / 3000)
    with (out / "c_multiplier.csv").open() as fh:
        assert list(csv.reader(fh))[1:] == [["2000", "0.5", "0.4"], ["4000", "0.25", "0.6"]]
    assert not (out / "a_multiplier.csv").exists()
    saved = json.loads((out / "c_summary.json").read_text())
    assert saved["config"]["env"]["shield"] is False


def test_missing_run_names_the_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="model_summary.json"):
        st.load_run(tmp_path)


def test_plotted_points_drop_a_final_evaluation_close_to_the_last():
    curve = [_point(100_000, 1, {}, 0.0, 0.5), _point(200_000, 2, {}, 0.0, 0.5),
             _point(201_408, 3, {}, 0.0, 0.5)]
    kept = st.plotted_points(curve)
    assert [p["timesteps"] for p in kept] == [100_000, 200_000]
    assert st.plotted_points(curve, min_fraction=0.0) == curve


def test_arm_table_pools_seeds_and_reports_true_state_and_distribution(tmp_path):
    """Two seeds of one arm: counts pooled per 1M steps (true-state kinds included), the
    held-out max-axis RMSE and the distribution success as mean (min-max) over seeds."""
    base = {"thrust": 0, "tilt": 0, "tension": 0, "tension_max": 0, "any": 0, "steps": 4000,
            "shield_fallbacks": 0, "true_tension_max": 0}
    _write_run(tmp_path / "a0", True, {**base, "shield_corrections": 40, "true_slack": 2,
                                       "true_tilt": 6, "true_any": 8}, {"out_of_bounds": 1}, 4.0)
    _write_run(tmp_path / "a1", True, {**base, "shield_corrections": 0, "true_slack": 0,
                                       "true_tilt": 0, "true_any": 0}, {"collision": 3}, 12.0)
    ev = tmp_path / "eval"
    ev.mkdir()
    for label, x, rate in (("a0", 0.1, 0.5), ("a1", 0.3, 0.25)):
        (ev / f"{label}_figure8_s0.json").write_text(json.dumps(
            {"rmse_m": {"x": x, "y": 0.05, "z": 0.02}, "terminated": None}))
        (ev / f"{label}_distribution_s1000000.json").write_text(json.dumps(
            {"success_rate": rate, "draws": 4}))
    out = tmp_path / "out"
    st.build({"a0": tmp_path / "a0", "a1": tmp_path / "a1"}, ev, out, scenarios=("figure8",),
             arms={"shield": ["a0", "a1"]})
    lines = (out / "arms.md").read_text().strip().splitlines()
    cols = [c.strip() for c in lines[0].strip("|").split("|")]
    row = dict(zip(cols, [c.strip() for c in lines[2].strip("|").split("|")], strict=True))
    assert row["seeds"] == "2" and row["steps per seed"] == "4,000"
    assert row["true slack / 1M"] == "250"        # 2 in 8000 steps
    assert row["true tilt / 1M"] == "750"
    assert row["shield corrections / 1M"] == "5,000"
    assert row["crashes / 1M (by reason)"] == "500 (collision 3, out_of_bounds 1)"
    assert row["cost / step"] == "0.002 (0.001-0.003)"  # 4 / 4000 and 12 / 4000
    assert row["figure8 max-axis RMSE (m)"] == "0.200 (0.100-0.300)"
    assert row["distribution success (%)"] == "38 (25-50), 4 draws each"
    run_lines = (out / "table.md").read_text().strip().splitlines()
    run_cols = [c.strip() for c in run_lines[0].strip("|").split("|")]
    first = dict(zip(run_cols, [c.strip() for c in run_lines[2].strip("|").split("|")],
                     strict=True))
    assert first["true tilt steps"] == "6" and first["distribution success"] == "50 % (4 draws)"
    with pytest.raises(ValueError, match="not given"):
        st.build({"a0": tmp_path / "a0"}, ev, out, arms={"shield": ["a0", "zz"]})
