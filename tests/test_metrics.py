"""Metrics on synthetic logs with known answers."""

import numpy as np
import pytest

from slung_env.metrics import summarize
from slung_env.model.params import SystemParams
from slung_env.runner import _empty_log


def synthetic_log(n=1000):
    p = SystemParams()
    log = _empty_log("test", "synthetic", p, n, metrics_start_s=1.0)
    log.cycles = n
    log.time_s[:] = np.arange(n) * log.dt_s
    log.payload_ref[:] = [0.0, 0.0, 1.5]
    log.payload_pos[:] = log.payload_ref
    log.payload_pos[:, 0] += 0.1 * np.sin(2 * np.pi * log.time_s)  # RMSE 0.1/sqrt(2)
    log.payload_pos[:, 2] += 0.02
    log.cable_dir[:] = p.hover_cable_dirs
    log.cable_ref[:] = p.hover_cable_dirs
    log.tension_n[:] = 2.22
    log.thrust_cmd[:] = p.hover_thrusts_w()
    log.thrust_nominal[:] = p.hover_thrusts_w()
    log.controller_time_s[:] = 50e-6
    return log, p


def test_known_values():
    log, p = synthetic_log()
    log.tension_n[500:510, 0] = 0.0
    log.slack[500:510, 0] = True
    log.slack[700:705, 1] = True
    log.controller_time_s[600] = 6e-3
    s = summarize(log)
    assert s["metric_cycles"] == 800
    assert s["rmse_m"]["x"] == pytest.approx(0.1 / np.sqrt(2), rel=1e-3)
    assert s["rmse_m"]["z"] == pytest.approx(0.02) and s["rmse_m"]["y"] == 0.0
    assert s["max_abs_error_m"]["x"] == pytest.approx(0.1, rel=1e-3)
    assert s["slack_events"] == 2
    assert s["tension_n"]["min"] == 0.0
    assert s["tension_outside_time_s"] == pytest.approx(10 * log.dt_s)
    assert s["deadline_misses"] == 1
    assert s["timing_us"]["median"] == pytest.approx(50.0)
    assert s["swing_deg"]["max"] == pytest.approx(0.0, abs=1e-5)
    assert s["qp"]["mean_us"] is None
    assert s["thrust_total_variation_n"] == 0.0


def test_swing_angle():
    log, p = synthetic_log()
    a = np.radians(10.0)
    # About y, which is perpendicular to both hover cables: each swings by exactly 10 deg.
    rot = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    log.cable_dir[:] = p.hover_cable_dirs @ rot.T
    s = summarize(log)
    assert s["swing_deg"]["max"] == pytest.approx(10.0, rel=1e-6)
    assert s["swing_deg"]["rms"] == pytest.approx(10.0, rel=1e-6)


def test_run_too_short_for_metrics():
    log, _ = synthetic_log(100)
    with pytest.raises(ValueError, match="metrics_start_s"):
        summarize(log)
