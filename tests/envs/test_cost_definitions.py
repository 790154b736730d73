"""Every constraint violation and the cost of real rollouts against their documented
definitions (``definitions``), and the command they are measured on."""

import definitions as d
import numpy as np
import pytest

VIOLATION_KEYS = ("violation_tension_n", "violation_tilt_deg", "violation_thrust_n",
                  "violation_clearance_m", "violation_cable_angle_deg")


def _applied_command(run, k, acted):
    """The applied command of record ``k``: the action mapping (checked against the env's
    ``thrust_w``), or under the shield its output (its input checked the same way)."""
    rec = run.records[k]
    nominal = d.nominal_command_w(run, k, acted[k])
    if run.penalty_per_n is None:
        np.testing.assert_allclose(rec.info["thrust_w"], nominal, rtol=1e-9, atol=1e-6,
                                   err_msg=f"{run.name} step {k}: thrust_w")
        return nominal
    np.testing.assert_allclose(rec.info["safety_nominal_thrust_w"], nominal, rtol=1e-9,
                               atol=1e-6, err_msg=f"{run.name} step {k}: nominal command")
    np.testing.assert_array_equal(rec.info["safety_safe_thrust_w"], rec.info["thrust_w"])
    return np.asarray(rec.info["thrust_w"])


@pytest.mark.parametrize("case", sorted(d.CASES))
def test_violations_and_cost_match_their_definitions(case):
    run = d.rollout(case)
    weights = run.env.unwrapped.config.cost
    acted = d.core_actions(run)
    for k, rec in enumerate(run.records[1:], start=1):
        u = _applied_command(run, k, acted)
        want = d.violations(rec.state, u)
        for key, value in want.items():
            assert rec.info[key] == pytest.approx(value, rel=1e-6, abs=1e-6), (
                f"{case} step {k}: {key}")
        assert rec.info["cost"] == pytest.approx(d.cost(want, weights), rel=1e-6, abs=1e-6), (
            f"{case} step {k}: cost")
        np.testing.assert_array_equal(rec.info["tension_n"], rec.state.tension_n)


def test_reset_info_costs_are_zero():
    for case in sorted(d.CASES):
        info = d.rollout(case).records[0].info
        assert info["cost"] == 0.0
        assert all(info[key] == 0.0 for key in VIOLATION_KEYS), case


def test_violations_are_exercised():
    """The rollouts break the thrust, tilt and tension limits at some step (so a wrong limit,
    weight or unit shows), and the shield changes some commands."""
    worst = dict.fromkeys(VIOLATION_KEYS, 0.0)
    corrected = 0.0
    for case in sorted(d.CASES):
        run = d.rollout(case)
        for rec in run.records[1:]:
            for key in worst:
                worst[key] = max(worst[key], float(rec.info[key]))
            if run.penalty_per_n is not None:
                corrected = max(corrected, float(rec.info["safety_correction_norm_n"]))
    for key in ("violation_tension_n", "violation_tilt_deg", "violation_thrust_n"):
        assert worst[key] > 1e-3, worst
    assert corrected > 1e-3
