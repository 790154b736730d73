"""scripts/evaluate.py's JSON carries every key SPEC 12 promises."""

import json
import subprocess
import sys
from pathlib import Path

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
    assert s["qp"]["mean_us"] is None  # no QP in this controller: nulls, as SPEC 12 says
    q = _run("dea", "hover", tmp_path)["qp"]
    assert q["fallbacks"] == 0 and q["max_iterations"] >= 0
