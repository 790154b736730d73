"""scripts/evaluate.py's JSON carries every key design §12 promises."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

SPEC12 = {
    "controller": None, "scenario": None, "cycles": None,
    "rmse_m": {"x", "y", "z"}, "max_abs_error_m": {"x", "y", "z"},
    "tension_n": {"min", "max"}, "slack_events": None, "swing_deg": {"max", "rms"},
    "timing_us": {"mean", "median", "p99", "max"}, "deadline_misses": None,
    "qp": {"mean_us", "mean_iterations", "max_iterations", "fallbacks"},
}
ROOT = Path(__file__).resolve().parents[1]


def _run(controller, scenario, tmp_path):
    out = tmp_path / f"{controller}.json"
    subprocess.run([sys.executable, str(ROOT / "scripts" / "evaluate.py"), "--controller",
                    controller, "--scenario", scenario, "--json", str(out)], check=True,
                   capture_output=True, cwd=ROOT)
    return json.loads(out.read_text())


def test_evaluate_json_layout(tmp_path):
    s = _run("hover-pd", "hover", tmp_path)
    for key, sub in SPEC12.items():
        assert key in s, key
        if sub:
            assert sub <= set(s[key]), (key, s[key])
    assert s["controller"] == "hover-pd" and s["scenario"] == "hover" and s["cycles"] == 4000
    assert s["qp"]["mean_us"] is None  # no QP in this controller: nulls, as design §12 says
    q = _run("dea", "hover", tmp_path)["qp"]
    assert q["fallbacks"] == 0 and q["max_iterations"] >= 0


def test_comparison_mode_writes_one_table(tmp_path):
    out = tmp_path / "cmp"
    subprocess.run([sys.executable, str(ROOT / "scripts" / "evaluate.py"), "--compare",
                    "hover-pd", "ref=dea", "--scenarios", "hover", "--no-plots", "--out",
                    str(out)], check=True, capture_output=True, cwd=ROOT)
    md = (out / "comparison.md").read_text()
    assert "python scripts/evaluate.py --compare hover-pd ref=dea" in md
    rows = [line for line in md.splitlines() if line.startswith("| hover |")]
    assert [r.split("|")[2].strip() for r in rows] == ["hover-pd", "ref"]
    data = json.loads((out / "comparison.json").read_text())
    # the table's numbers are the single-run evaluation's
    single = _run("dea", "hover", tmp_path)
    ref = next(r for r in data["rows"] if r["policy"] == "ref")
    assert ref["rmse_x_m"] == single["rmse_m"]["x"]


def test_comparison_with_workers_equals_the_serial_one(tmp_path):
    """Two worker processes give the serial rows (timing columns aside), in the same order,
    over two scenarios and two seeds (the gusts draw from the seed)."""
    from agents.comparison import run_comparison

    gusty = tmp_path / "gusty.yaml"
    gusty.write_text("reference: {name: hover, duration_s: 3.0}\n"
                     "disturbances: {wind: {mean_m_s: [1.0, 0.0, 0.0], gust_std_m_s: 1.0}}\n")
    timing = {"ctrl_mean_us", "ctrl_p99_us", "qp_mean_us", "wall_s", "deadline_misses"}
    kw = {"seeds": [0, 1], "verbose": False}
    serial = run_comparison(["hover-pd", "pd"], ["hover", str(gusty)], **kw)
    parallel = run_comparison(["hover-pd", "pd"], ["hover", str(gusty)], workers=2, **kw)
    strip = [[{k: v for k, v in r.items() if k not in timing} for r in rows]
             for rows in (serial, parallel)]
    assert strip[0] == strip[1]
    assert [r["scenario"] for r in serial] == ["hover", "hover", "gusty", "gusty"]
    gust_rmse = [r["rmse_x_m"] for r in run_comparison(["pd"], [str(gusty)], seeds=[0],
                                                       verbose=False)]
    assert gust_rmse[0] != serial[3]["rmse_x_m"]  # the mean over seeds 0, 1 is not seed 0's
    with pytest.raises(ValueError, match="workers must be an integer >= 1"):
        run_comparison(["pd"], ["hover"], workers=0)


def test_update_replaces_and_adds_entries_and_keeps_the_rest(tmp_path):
    """``update=True``: a re-run label replaces its rows (and per-seed runs), a new label is
    added after the old ones, every other row is the old one, and both commands are kept."""
    from agents.comparison import run_comparison

    out = tmp_path / "cmp"
    short = tmp_path / "short.yaml"
    short.write_text("reference: {name: hover, duration_s: 2.0}\n")
    kw = {"seeds": [0], "verbose": False, "plots": False}
    first = run_comparison(["hover-pd", "x=pd"], ["hover", str(short)], out_dir=out,
                           command="first", **kw)
    new = run_comparison(["x=hover-pd", "y=pd"], ["hover", str(short)], out_dir=out,
                         command="second", update=True, **kw)
    data = json.loads((out / "comparison.json").read_text())
    assert [(r["scenario"], r["policy"]) for r in data["rows"]] == [
        ("hover", "hover-pd"), ("hover", "x"), ("hover", "y"),
        ("short", "hover-pd"), ("short", "x"), ("short", "y")]
    by = {(r["scenario"], r["policy"]): r for r in data["rows"]}
    assert by[("hover", "hover-pd")] == json.loads(json.dumps(first[0]))  # kept as it was
    assert by[("hover", "x")]["spec"] == "hover-pd" and by[("hover", "x")]["rmse_x_m"] == \
        new[0]["rmse_x_m"]
    assert by[("hover", "x")]["rmse_x_m"] == by[("hover", "hover-pd")]["rmse_x_m"]
    assert sorted(r["spec"] for r in data["runs"]) == ["hover-pd"] * 4 + ["pd"] * 2
    assert data["command"] == "first" and data["updates"] == ["second"]
    md = (out / "comparison.md").read_text()
    assert "Updated with" in md and "second" in md and "first" in md
    assert "an update draws none" in md  # the plots are said to be the first command's
    with pytest.raises(ValueError, match="seeds"):
        run_comparison(["pd"], ["hover"], out_dir=out, update=True, seeds=[1], verbose=False)


def test_an_update_without_scenarios_adds_distribution_rows_only(tmp_path):
    """``--no-scenarios`` (``scenarios=[]`` with ``update``): the scenario rows and runs stay
    as they were, the entries' distribution rows are added."""
    from agents.comparison import run_comparison

    out = tmp_path / "cmp"
    short = tmp_path / "short.yaml"
    short.write_text("reference: {name: hover, duration_s: 1.0}\n")
    run_comparison(["hover-pd"], [str(short)], out_dir=out, command="first", seeds=[0],
                   verbose=False, plots=False)
    before = json.loads((out / "comparison.json").read_text())
    run_comparison(["at-dea"], [], out_dir=out, command="second", update=True,
                   verbose=False, distribution=2, distribution_seed=5, distribution_duration_s=0.2)
    after = json.loads((out / "comparison.json").read_text())
    assert after["rows"] == before["rows"] and after["runs"] == before["runs"]
    assert [d["policy"] for d in after["distribution"]] == ["at-dea"]
    assert after["distribution"][0]["seeds"] == [5, 6]
    script = [sys.executable, str(ROOT / "scripts" / "evaluate.py")]
    r = subprocess.run(script + ["--compare", "dea", "--no-scenarios"], capture_output=True,
                       text=True, cwd=ROOT)
    assert r.returncode == 2 and "--no-scenarios needs --update and --distribution" in r.stderr


def test_mode_errors_are_named():
    script = [sys.executable, str(ROOT / "scripts" / "evaluate.py")]
    r = subprocess.run(script + ["--controller", "dea"], capture_output=True, text=True,
                       cwd=ROOT)
    assert r.returncode == 2 and "--controller needs --scenario" in r.stderr
    r = subprocess.run(script + ["--compare", "dea", "--scenarios", "nowhere"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and "unknown scenario(s) ['nowhere']" in r.stderr


def test_evaluate_duration_and_label():
    from slung_env.control.registry import make_controller
    from slung_env.evaluation import evaluate
    from slung_env.model.params import SystemParams
    s, log = evaluate("hover-pd", "hover", duration_s=0.5)
    assert s["cycles"] == 100 == log.cycles and s["controller"] == "hover-pd"
    ctrl = make_controller("hover-pd", SystemParams())
    s2, log2 = evaluate(ctrl, "hover", duration_s=0.5, label="mine")
    assert s2["controller"] == "mine" == log2.controller
    assert s2["rmse_m"] == s["rmse_m"]  # a name and the same controller built: one run
    with pytest.raises(ValueError, match="controller_config"):
        evaluate(ctrl, "hover", controller_config={}, duration_s=0.1)
