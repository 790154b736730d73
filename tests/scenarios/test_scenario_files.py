"""Scenario YAML files: all load, and bad files are refused with the key named."""

import pytest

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
