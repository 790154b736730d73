"""agents.expert_flight: the expert flown through an action interface reproduces AT-DEA
when the interface carries its command and rate or filters it, and loses accuracy when it
drops the rate."""

from __future__ import annotations

import agents.expert_flight as ec
from slung_env.scenarios.scenario import load_scenario

KW = {"action_mode": "feedforward", "thrust_scale_n": 8.0, "observation": "formation_rates"}


def test_the_rate_interface_reproduces_at_dea_and_the_reference_rate_loses_accuracy():
    fig8 = ec.scenario_kwargs(KW, "figure8")
    full = ec.fly_expert({**fig8, "command_rate": "action"}, shield=False, seed=0)
    assert full["termination"] is None and full["steps"] == 4000
    assert max(full["rmse_m"].values()) < 0.02          # AT-DEA: 0.007 / 0.013 / 0.007 m
    ref = ec.fly_expert({**fig8, "command_rate": "reference"}, shield=False, seed=0)
    # without the feedback part's thrust rate the same law tracks to ~1 cm for 13 s, then
    # an oscillation grows (0.08 / 0.06 / 0.15 m over the 20 s, 6 % of the steps clipped)
    assert max(ref["rmse_m"].values()) > 4.0 * max(full["rmse_m"].values())
    assert 0.0 < ref["clipped_pct"] < 50.0 and full["clipped_pct"] == 0.0
    # the filtered interface (no rate output) gives the law its accuracy back
    filt = ec.fly_expert({**fig8, "command_rate": "filtered"}, shield=False, seed=0)
    assert filt["termination"] is None and max(filt["rmse_m"].values()) < 0.02


def test_a_scenario_is_flown_whole_with_its_disturbances():
    kw = ec.scenario_kwargs(KW, "gust")
    assert kw["tracking"] is False and kw["domain_randomization"] is False
    assert kw["episode_length_s"] is None
    assert kw["scenario"] == load_scenario("gust")
