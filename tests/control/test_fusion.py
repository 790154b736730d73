"""AT-DEA / DEA / PD in MuJoCo on the paper's scenarios: the acceptance checks."""

import numpy as np
import pytest

from slung_env.control.registry import make_controller
from slung_env.evaluation import evaluate
from slung_env.model.params import SystemParams
from slung_env.sim.simulator import Simulator

PAPER_AT_DEA_RMSE = {"x": 0.029, "y": 0.021, "z": 0.042}
PAPER_AT_DEA_MAX = {"x": 0.094, "y": 0.071, "z": 0.097}
AXES = ("x", "y", "z")


@pytest.fixture(scope="module")
def runs():
    out = {}
    for scenario, controllers in (("staircase", ("pd", "dea", "at-dea")),
                                  ("figure8", ("at-dea",)),
                                  ("gust-heavy", ("dea", "at-dea"))):
        for c in controllers:
            out[scenario, c] = evaluate(c, scenario, seed=0)
    return out


def test_staircase_at_dea_meets_the_papers_numbers(runs):
    s, _ = runs["staircase", "at-dea"]
    assert s["terminated"] is None and s["cycles"] == 13000
    for a in AXES:
        assert s["rmse_m"][a] <= PAPER_AT_DEA_RMSE[a]
        assert s["max_abs_error_m"][a] <= PAPER_AT_DEA_MAX[a]


def test_staircase_at_dea_no_worse_than_dea_and_pd(runs):
    at = runs["staircase", "at-dea"][0]["rmse_m"]
    for other in ("dea", "pd"):
        o = runs["staircase", other][0]["rmse_m"]
        for a in AXES:
            assert at[a] <= o[a] + 1e-6, (other, a, at[a], o[a])
    # The PD baseline is a real competitor, not a strawman: it stays well inside the paper's
    # own PD figures.
    pd = runs["staircase", "pd"][0]["rmse_m"]
    assert pd["x"] < 0.077 and pd["z"] < 0.061


def test_figure8_within_a_decimetre_after_the_ramp(runs):
    s, log = runs["figure8", "at-dea"]
    after = log.time_s >= log.metrics_start_s
    err = np.abs(log.payload_pos[after] - log.payload_ref[after])
    assert err.max() <= 0.1


@pytest.mark.parametrize("key", [("staircase", "at-dea"), ("figure8", "at-dea"),
                                 ("gust-heavy", "at-dea")])
def test_tensions_stay_positive_and_within_bounds_unless_soft_margin_used(runs, key):
    s, log = runs[key]
    p = SystemParams()
    assert s["slack_events"] == 0 and log.tension_n.min() > 0.0
    outside = ((log.tension_n < p.limits.tension_min_n)
               | (log.tension_n > p.limits.tension_max_n)).any(axis=1)
    soft_used = np.nan_to_num(log.qp_slack_n) > 0
    assert not np.any(outside & ~soft_used)


def test_adaptation_helps_under_gusts_and_payload_mismatch(runs):
    at = runs["gust-heavy", "at-dea"][0]["rmse_m"]
    dea = runs["gust-heavy", "dea"][0]["rmse_m"]
    for a in AXES:
        assert at[a] < 0.85 * dea[a], (a, at[a], dea[a])


def test_fusion_output_respects_hard_limits_when_nominal_violates_them():
    params = SystemParams()
    ctrl = make_controller("at-dea", params)
    sim = Simulator(params)
    state = sim.reset()
    ctrl.reset(state)

    class FarReference:  # a 20 m step: the DEA asks for more tilt than allowed
        @staticmethod
        def sample(t):
            d = np.zeros((5, 3))
            d[0] = [20.0, 0.0, 1.5]
            return d

    corrected = 0
    for k in range(200):
        out = ctrl.compute(k * 0.005, state, FarReference())
        info = out.diagnostics.projection
        assert np.all(np.isfinite(out.thrust_w))
        u = out.thrust_w
        tilt = np.degrees(np.arccos(u[:, 2] / np.linalg.norm(u, axis=1)))
        assert np.all(tilt <= params.limits.tilt_max_deg + 1e-6)
        assert np.all(np.linalg.norm(u, axis=1) <= params.limits.thrust_max_n + 1e-6)
        corrected += info.correction_norm > 1e-6
        state = sim.step(out.thrust_w, out.thrust_rate_w)
    assert corrected > 0
