"""Scenario YAML files: all load, and bad files are refused with the key named."""

import re

import pytest

from slung_env.model.params import LimitParams, SystemParams
from slung_env.scenarios.feasibility import InfeasibleReferenceError
from slung_env.scenarios.scenario import load_scenario, scenario_from_dict, scenario_names


def test_all_shipped_scenarios_load():
    names = scenario_names()
    for required in ("hover", "staircase", "figure8", "gust", "heavy", "cable-mismatch",
                     "noise", "rotor-loss"):
        assert required in names
    for n in names:
        spec = load_scenario(n)
        assert spec.make_reference().duration_s > 0
    assert load_scenario("heavy").payload_mass_kg == 0.45
    assert load_scenario("staircase").make_reference().duration_s == pytest.approx(65.0)


@pytest.mark.parametrize("data, match", [
    ({"referense": {"name": "hover"}}, r"unknown key\(s\) \['referense'\]"),
    ({"reference": {"name": "hover"}, "disturbances": {"wind": {"speed": 3}}}, "wind"),
    ({"reference": {"name": "circle"}}, "circle"),
    ({"reference": {"name": "hover"}, "mismatch": {"payload_mass": 1}}, "payload_mass"),
])
def test_bad_scenario_names_the_key(data, match):
    with pytest.raises(ValueError, match=match):
        scenario_from_dict("bad", data)


def test_unknown_scenario_lists_available():
    with pytest.raises(ValueError, match="available: .*staircase"):
        load_scenario("nope")


# --------------------------------------------------------------------------- feasibility
@pytest.mark.parametrize("options, limit", [
    ({"amplitude_x_m": 9.0}, "cable_angle_max_deg"),
    ({"period_s": 1.0}, "thrust_max_n"),
])
def test_infeasible_reference_is_refused_naming_limit_peak_and_time(options, limit):
    data = {"reference": {"name": "figure8", **options}}
    with pytest.raises(InfeasibleReferenceError,
                       match=rf"^bad: the figure8 reference is infeasible.*{limit}: .* reaches "
                             r"[0-9.e+]+ (N|deg) at t = [0-9.]+ s \(allowed .*allow_infeasible"):
        scenario_from_dict("bad", data)
    spec = scenario_from_dict("stress", {**data, "allow_infeasible": True})
    assert spec.allow_infeasible and not spec.feasibility().feasible


def test_infeasible_file_is_refused_with_its_path(tmp_path):
    path = tmp_path / "fast8.yaml"
    path.write_text("reference: {name: figure8, period_s: 1.0}\n")
    with pytest.raises(ValueError, match=re.escape(str(path)) + ": the figure8 reference"):
        load_scenario(path)
    path.write_text("reference: {name: figure8, period_s: 1.0}\nallow_infeasible: true\n")
    assert load_scenario(path).reference_options == {"period_s": 1.0}


def test_feasibility_uses_the_true_mismatched_system():
    """The true payload, not the 0.32 kg model, is checked: 2.5 kg hangs 17.3 N on each
    cable at rest (T_max 12 N), 1.2 kg 8.3 N (inside)."""
    heavy = {"reference": {"name": "hover"}, "mismatch": {"payload_mass_kg": 2.5}}
    with pytest.raises(InfeasibleReferenceError, match="tension_max_n: tension of the cables "
                                                       r"reaches 17.34 N"):
        scenario_from_dict("heavy", heavy)
    scenario_from_dict("ok", {"reference": {"name": "hover"},
                              "mismatch": {"payload_mass_kg": 1.2}})


def test_feasibility_uses_the_model_limits_given():
    tight = SystemParams().replace(limits=LimitParams(tilt_max_deg=10.0))
    with pytest.raises(InfeasibleReferenceError, match="tilt_max_deg"):
        load_scenario("staircase", model_params=tight)
    load_scenario("hover", model_params=tight)


def test_shipped_scenarios_use_the_configured_limits_only():
    for n in scenario_names():
        report = load_scenario(n).feasibility()
        assert report.feasible and not load_scenario(n).allow_infeasible
        assert report.samples >= 50 * load_scenario(n).make_reference().duration_s


@pytest.mark.parametrize("value", ["yes", 1, None])
def test_allow_infeasible_must_be_a_bool(value):
    with pytest.raises(ValueError, match="allow_infeasible must be true or false"):
        scenario_from_dict("bad", {"reference": {"name": "hover"}, "allow_infeasible": value})
