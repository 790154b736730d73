"""Domain randomisation: ranges, coverage of the disturbed scenarios, determinism, statistics."""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

from slung_env.model.params import SystemParams
from slung_env.scenarios.randomization import (
    NOISE_SCENARIO_UNIT,
    DomainRandomization,
    DomainSample,
    load_randomization_config,
)
from slung_env.scenarios.scenario import ScenarioSpec, load_scenario, scenario_names
from slung_env.sim.disturbances import DisturbanceConfig, NoiseConfig, WindConfig

DR = DomainRandomization()
PARAMS = SystemParams()
N = 4000


@pytest.fixture(scope="module")
def many() -> list[DomainSample]:
    rng = np.random.default_rng(12345)
    return [DR.sample(rng) for _ in range(N)]


def test_shipped_yaml_is_the_spec_ranges() -> None:
    assert load_randomization_config() == DR
    assert DR.payload_mass_kg == (0.25, 0.50)
    assert DR.cable_length_scale == (0.94, 1.06)
    assert DR.wind_speed_m_s == (0.0, 2.0) and DR.gust_std_m_s == (0.0, 1.5)
    assert DR.gust_time_constant_s == (0.3, 1.0) and DR.noise_scale == (0.0, 1.5)
    assert DR.rotor_efficiency == (0.75, 1.0)


def test_noise_unit_is_the_noise_scenario() -> None:
    assert load_scenario("noise").disturbances.noise == NOISE_SCENARIO_UNIT


@pytest.mark.parametrize("name", scenario_names())
def test_every_scripted_scenario_lies_inside_the_ranges(name: str) -> None:
    assert DR.violations(load_scenario(name), PARAMS) == []


@pytest.mark.parametrize("change, match", [
    ({"payload_mass_kg": 0.6}, r"payload_mass_kg = 0.6 outside \[0.25, 0.5\]"),
    ({"cable_length_m": (1.0, 1.07)}, r"cable_length_scale \(cable 2\) = 1.07 outside"),
    ({"disturbances": DisturbanceConfig(wind=WindConfig(mean_m_s=(2.0, 1.0, 0.0)))},
     "wind_speed_m_s = 2.23607 outside"),
    ({"disturbances": DisturbanceConfig(wind=WindConfig(mean_m_s=(1.0, 0.0, 0.5)))},
     "the mean wind is horizontal"),
    ({"disturbances": DisturbanceConfig(wind=WindConfig(gust_std_m_s=1.0,
                                                        gust_time_constant_s=2.0))},
     "gust_time_constant_s = 2 outside"),
    ({"disturbances": DisturbanceConfig(wind=WindConfig(gust_std_m_s=1.6))}, "gust_std_m_s"),
    ({"disturbances": DisturbanceConfig(noise=NoiseConfig(position_m=0.01))},
     "not a multiple of noise_unit"),
    ({"disturbances": DisturbanceConfig(noise=NoiseConfig(
        **{f.name: 2.0 * getattr(NOISE_SCENARIO_UNIT, f.name)
           for f in dataclasses.fields(NoiseConfig)}))}, r"noise_scale = 2 outside \[0, 1.5\]"),
    ({"disturbances": DisturbanceConfig(rotor_efficiency=(0.9, 0.9))}, "only one UAV"),
    ({"disturbances": DisturbanceConfig(rotor_efficiency=(1.0, 0.7))},
     "rotor_efficiency = 0.7 outside"),
    ({"initial_offset_m": (0.0, 0.0, -0.35)}, r"initial_offset_m\[2\] = -0.35 outside"),
])
def test_scenarios_outside_are_reported(change, match) -> None:
    spec = dataclasses.replace(ScenarioSpec(name="x"), **change)
    found = DR.violations(spec, PARAMS)
    assert len(found) == 1 and re.search(match, found[0]), found


def test_nominal_only_randomisation_is_nominal() -> None:
    off = DomainRandomization(payload_mass_kg=None, cable_length_scale=None,
                              wind_speed_m_s=None, gust_std_m_s=None, gust_time_constant_s=None,
                              noise_scale=None, rotor_efficiency=None,
                              initial_offset_m=(0.0, 0.0, 0.0))
    s = off.sample(np.random.default_rng(0), PARAMS)
    assert s.payload_mass_kg == PARAMS.payload.mass_kg
    assert s.cable_length_m == tuple(PARAMS.cable_length_m)
    assert s.disturbances == DisturbanceConfig()
    assert s.initial_offset_m == (0.0, 0.0, 0.0)
    assert off.violations(ScenarioSpec(name="x")) == []
    assert off.violations(load_scenario("heavy")) == ["payload_mass_kg = 0.45 outside "
                                                      "[0.32, 0.32]"]


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_samples_lie_inside_their_own_ranges(seed: int) -> None:
    s = DR.sample(np.random.default_rng(seed), PARAMS)
    assert DR.violations(s, PARAMS) == []
    assert isinstance(s.disturbances, DisturbanceConfig)
    assert isinstance(s.disturbances.wind, WindConfig)
    assert isinstance(s.disturbances.noise, NoiseConfig)


def test_cable_lengths_scale_the_model_lengths() -> None:
    model = PARAMS.replace(cables=dataclasses.replace(PARAMS.cables, length_m=(2.0, 0.5)))
    rng = np.random.default_rng(0)
    for _ in range(200):
        s = DR.sample(rng, model)
        assert 1.88 <= s.cable_length_m[0] <= 2.12 and 0.47 <= s.cable_length_m[1] <= 0.53
        assert DR.violations(s, model) == []


def test_same_seed_same_sample() -> None:
    a = [DR.sample(np.random.default_rng(9)) for _ in range(2)]
    assert a[0] == a[1]
    r1, r2 = np.random.default_rng(5), np.random.default_rng(5)
    assert [DR.sample(r1) for _ in range(30)] == [DR.sample(r2) for _ in range(30)]
    assert DR.sample(np.random.default_rng(6)) != a[0]


def _ks_uniform(values: list[float], lo: float, hi: float) -> float:
    return stats.kstest(values, stats.uniform(loc=lo, scale=hi - lo).cdf).pvalue


def test_distribution_statistics(many: list[DomainSample]) -> None:
    """Every quantity uniform on its range (Kolmogorov-Smirnov, p > 1e-3 for N = 4000; a
    wrong range or law gives p ~ 0), the weak UAV either one with probability 1/2."""
    mass = [s.payload_mass_kg for s in many]
    assert _ks_uniform(mass, 0.25, 0.50) > 1e-3
    for i in range(2):
        assert _ks_uniform([s.cable_length_m[i] for s in many], 0.94, 1.06) > 1e-3
    wind = np.array([s.disturbances.wind.mean_m_s for s in many])
    assert np.all(wind[:, 2] == 0.0)
    assert _ks_uniform(np.hypot(wind[:, 0], wind[:, 1]).tolist(), 0.0, 2.0) > 1e-3
    heading = np.arctan2(wind[:, 1], wind[:, 0]) % (2 * math.pi)
    assert _ks_uniform(heading.tolist(), 0.0, 2 * math.pi) > 1e-3
    assert _ks_uniform([s.disturbances.wind.gust_std_m_s for s in many], 0.0, 1.5) > 1e-3
    assert _ks_uniform([s.disturbances.wind.gust_time_constant_s for s in many],
                       0.3, 1.0) > 1e-3
    scale = [s.disturbances.noise.position_m / NOISE_SCENARIO_UNIT.position_m for s in many]
    assert _ks_uniform(scale, 0.0, 1.5) > 1e-3
    eff = np.array([s.disturbances.rotor_efficiency for s in many])
    assert np.all(eff.max(axis=1) == 1.0)
    weak = np.argmin(eff, axis=1)
    assert abs(weak.mean() - 0.5) < 4 * 0.5 / math.sqrt(N)
    assert _ks_uniform(eff.min(axis=1).tolist(), 0.75, 1.0) > 1e-3
    offsets = np.array([s.initial_offset_m for s in many])
    for j in range(3):
        assert _ks_uniform(offsets[:, j].tolist(), -0.3, 0.3) > 1e-3
    # Independent draws: no strong correlation between any two scalar quantities.
    table = np.column_stack([mass, wind[:, 0], scale, eff.min(axis=1), offsets])
    corr = np.corrcoef(table.T)
    assert np.abs(corr - np.eye(corr.shape[0])).max() < 4 / math.sqrt(N)


def test_sample_feeds_the_simulator_types() -> None:
    s = DR.sample(np.random.default_rng(1), PARAMS)
    sim = s.sim_params(PARAMS)
    assert sim.payload.mass_kg == s.payload_mass_kg
    assert tuple(sim.cable_length_m) == s.cable_length_m
    assert sim.uavs == PARAMS.uavs and sim.limits == PARAMS.limits
    spec = s.apply_to(load_scenario("figure8"))
    assert spec.reference_name == "figure8" and spec.disturbances is s.disturbances
    assert spec.payload_mass_kg == s.payload_mass_kg
    assert spec.initial_offset_m == s.initial_offset_m
    assert DR.violations(spec, PARAMS) == []


@pytest.mark.parametrize("data, match", [
    ({"payload_mas_kg": [0.2, 0.3]}, r"unknown key\(s\) \['payload_mas_kg'\]"),
    ({"payload_mass_kg": [0.5, 0.25]}, "DomainRandomization.payload_mass_kg"),
    ({"rotor_efficiency": [0.5, 1.2]}, "DomainRandomization.rotor_efficiency"),
    ({"gust_std_m_s": [-1.0, 1.0]}, "DomainRandomization.gust_std_m_s"),
    ({"wind_speed_m_s": 2.0}, "DomainRandomization.wind_speed_m_s"),
    ({"initial_offset_m": [0.3, 0.3]}, "DomainRandomization.initial_offset_m"),
    ({"noise_unit": {"position": 0.1}}, r"noise_unit: unknown key\(s\) \['position'\]"),
    ({"nominal_fraction": 1.5}, r"DomainRandomization.nominal_fraction .* \[0, 1\]"),
    ({"nominal_fraction": "half"}, "DomainRandomization.nominal_fraction"),
])
def test_bad_config_names_the_field(data, match) -> None:
    with pytest.raises(ValueError, match=match):
        DomainRandomization.from_mapping(data)


def _is_nominal(s: DomainSample) -> bool:
    return (s.payload_mass_kg == PARAMS.payload.mass_kg
            and s.cable_length_m == tuple(PARAMS.cable_length_m)
            and s.disturbances == DisturbanceConfig())


def test_nominal_fraction_draws_that_share_of_nominal_episodes() -> None:
    rng = np.random.default_rng(7)
    always = dataclasses.replace(DR, nominal_fraction=1.0)
    draws = [always.sample(rng, PARAMS) for _ in range(200)]
    assert all(_is_nominal(s) for s in draws)
    offsets = np.array([s.initial_offset_m for s in draws])  # the offset is still drawn
    assert np.all(np.abs(offsets) <= 0.3) and offsets.std(axis=0).min() > 0.1
    share = dataclasses.replace(DR, nominal_fraction=0.3)
    n = 2000
    k = sum(_is_nominal(share.sample(rng, PARAMS)) for _ in range(n))
    assert stats.binomtest(k, n, 0.3).pvalue > 1e-3  # k = 600 +- 20
    assert not any(_is_nominal(DR.sample(rng, PARAMS)) for _ in range(200))  # 0: never
