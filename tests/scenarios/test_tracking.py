"""The tracking reference distribution: config, ranges, feasibility, held-out set (design §13)."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from slung_env.model.params import SystemParams
from slung_env.scenarios import Figure8Reference, HoverReference, make_reference
from slung_env.scenarios.feasibility import FeasibilityEnvelope, check_reference
from slung_env.scenarios.path_references import (
    SIGMA_PEAK_ACCELERATION,
    LissajousReference,
    WaypointsReference,
)
from slung_env.scenarios.scenario import load_scenario, scenario_names
from slung_env.scenarios.tracking import TrackingSampler, scripted_references
from slung_env.scenarios.tracking_config import (
    FamilyWeights,
    HoverFamily,
    TrackingConfig,
    load_tracking_config,
)

CONFIG = TrackingConfig()


@functools.lru_cache(maxsize=1)
def sampler() -> TrackingSampler:
    return TrackingSampler(CONFIG)


@functools.lru_cache(maxsize=1)
def draws(n: int = 300, seed: int = 7) -> tuple:
    s = TrackingSampler(CONFIG)
    rng = np.random.default_rng(seed)
    return tuple(s.sample(rng) for _ in range(n)), s


def only(family: str, **kw) -> TrackingConfig:
    weights = FamilyWeights(**{f: float(f == family) for f in ("waypoints", "lissajous",
                                                                "hover")})
    return dataclasses.replace(CONFIG, weights=weights, **kw)


# --------------------------------------------------------------------------- config
def test_shipped_yaml_is_the_documented_default() -> None:
    assert load_tracking_config() == TrackingConfig()
    assert CONFIG.envelope == FeasibilityEnvelope.tracking()
    assert CONFIG.envelope.thrust_fraction == 0.85 and CONFIG.envelope.tilt_max_deg == 35.0
    assert CONFIG.envelope.cable_angle_margin_deg == 3.0
    assert CONFIG.envelope.check_rate_hz >= 50.0


def test_spec_ranges_in_the_default() -> None:
    w, li, h = CONFIG.waypoints, CONFIG.lissajous, CONFIG.hover
    assert w.count == (2, 8) and w.xy_m == (-1.5, 1.5) and w.z_m == (1.0, 2.5)
    assert w.peak_acceleration_m_s2[1] <= 5.0 and w.hold_s == (0.0, 4.0)
    assert li.amplitude_xy_m == (0.0, 1.8) and li.amplitude_z_m == (0.0, 0.3)
    assert li.period_s == (3.0, 12.0) and li.frequency_ratios == (1, 2)
    assert h.initial_offset_m == 0.3


@pytest.mark.parametrize("data, match", [
    ({"weigths": {}}, r"unknown key\(s\) \['weigths'\]"),
    ({"waypoints": {"cnt": [2, 3]}}, r"waypoints: unknown key\(s\) \['cnt'\]"),
    ({"envelope": {"tilt": 3}}, r"envelope: unknown key\(s\) \['tilt'\]"),
    ({"waypoints": {"count": [3, 2]}}, r"WaypointFamily.count must be \[low, high\]"),
    ({"waypoints": {"count": [1.5, 2]}}, "WaypointFamily.count .* integers"),
    ({"lissajous": {"period_s": [0.0, 3.0]}}, "LissajousFamily.period_s"),
    ({"lissajous": {"frequency_ratios": []}}, "LissajousFamily.frequency_ratios"),
    ({"lissajous": {"ramp_s": [3.0, 30.0]}}, "lissajous.ramp_s must stay below duration_s"),
    ({"hover": {"initial_offset_m": -0.1}}, "HoverFamily.initial_offset_m"),
    ({"weights": {"waypoints": 0, "lissajous": 0, "hover": 0}}, "at least one"),
    ({"weights": {"hover": -1}}, "FamilyWeights.hover"),
    ({"envelope": {"check_rate_hz": 10}}, "check_rate_hz"),
    ({"max_attempts": 0}, "max_attempts"),
    ({"held_out_distance_m": 0.0}, "held_out_distance_m"),
    ({"duration_s": -1.0}, "duration_s"),
])
def test_bad_config_names_the_field(data, match) -> None:
    with pytest.raises(ValueError, match=match):
        TrackingConfig.from_mapping(data)


def test_partial_envelope_keeps_the_tracking_margins() -> None:
    cfg = TrackingConfig.from_mapping({"envelope": {"check_rate_hz": 100.0}, "notes": "x"})
    assert cfg.envelope == dataclasses.replace(FeasibilityEnvelope.tracking(),
                                               check_rate_hz=100.0)


# --------------------------------------------------------------------------- draws
def test_same_seed_same_draws_and_different_seeds_differ() -> None:
    a = [TrackingSampler(CONFIG).sample(np.random.default_rng(3)) for _ in range(2)]
    assert a[0].reference == a[1].reference and a[0].initial_offset_m == a[1].initial_offset_m
    s = TrackingSampler(CONFIG)
    rng1, rng2 = np.random.default_rng(1), np.random.default_rng(1)
    seq1 = [s.sample(rng1).reference for _ in range(20)]
    seq2 = [s.sample(rng2).reference for _ in range(20)]
    assert seq1 == seq2
    other = [s.sample(np.random.default_rng(2)).reference for _ in range(1)]
    assert other[0] != seq1[0]


def test_every_draw_is_feasible_with_the_spec_margins_even_at_200_hz() -> None:
    """Accepted at 50 Hz; re-checked at 200 Hz within 0.2 deg / 0.1 N of the envelope (the
    sampling misses no peak that matters)."""
    loose = FeasibilityEnvelope(thrust_fraction=0.85 + 0.1 / 34.0, tilt_max_deg=35.2,
                                cable_angle_margin_deg=2.8, check_rate_hz=200.0)
    params = SystemParams()
    for d in draws()[0][:150]:
        assert d.report.feasible
        assert d.report.samples >= 50 * d.reference.duration_s
        dense = check_reference(d.reference, params, loose)
        assert dense.feasible, (d.family, dense.describe())


def test_every_draw_lasts_the_episode_and_starts_at_rest() -> None:
    for d in draws()[0]:
        assert d.reference.duration_s >= CONFIG.duration_s - 1e-9
        np.testing.assert_allclose(d.reference.sample(0.0)[1:], 0.0, atol=1e-12)


def test_waypoint_draws_respect_their_ranges() -> None:
    fam = CONFIG.waypoints
    seen = [d.reference for d in draws()[0] if d.family == "waypoints"]
    assert len(seen) > 50
    counts = set()
    for ref in seen:
        assert isinstance(ref, WaypointsReference)
        wps = np.array(ref.waypoints_m)
        counts.add(len(wps))
        assert fam.count[0] <= len(wps) <= fam.count[1]
        assert np.all(np.abs(wps[:, :2]) <= 1.5) and np.all((wps[:, 2] >= 1.0)
                                                             & (wps[:, 2] <= 2.5))
        assert all(fam.hold_s[0] <= h <= fam.hold_s[1] for h in ref.hold_s[:-1])
        assert all(m >= fam.min_move_s for m in ref.move_s)
        lengths = np.linalg.norm(np.diff(wps, axis=0), axis=1)
        peaks = lengths * SIGMA_PEAK_ACCELERATION / np.array(ref.move_s) ** 2
        assert peaks.max() <= fam.peak_acceleration_m_s2[1] + 1e-9
        # Moves stop once the timeline fills the episode: no move starts after duration_s.
        starts = np.cumsum(np.array(ref.hold_s[:-1]) + np.array(ref.move_s)) - ref.move_s
        assert np.all(starts < CONFIG.duration_s)
    assert min(counts) == 2 and max(counts) >= 4


def test_lissajous_draws_respect_their_ranges() -> None:
    fam = CONFIG.lissajous
    seen = [d.reference for d in draws()[0] if d.family == "lissajous"]
    assert len(seen) > 50
    for ref in seen:
        assert isinstance(ref, LissajousReference)
        ax, ay, az = ref.amplitude_m
        assert 0 <= ax <= 1.8 and 0 <= ay <= 1.8 and 0 <= az <= 0.3
        assert 3.0 <= ref.period_s <= 12.0 and ref.frequency_ratio in (1, 2)
        w = 2 * math.pi / ref.period_s
        k = ref.frequency_ratio
        for a, om in ((ax, w), (ay, k * w), (az, w)):
            assert a * om**2 <= fam.peak_acceleration_m_s2 + 1e-9
        assert fam.ramp_s[0] <= ref.ramp_s <= fam.ramp_s[1]
        assert ref.duration_s == pytest.approx(CONFIG.duration_s)
        cx, cy, cz = ref.center_m
        assert abs(cx) <= 0.3 and abs(cy) <= 0.3 and 1.3 <= cz <= 2.2
        z = ref.sample_many(np.linspace(0, ref.duration_s, 400))[:, 0, 2]
        assert z.min() >= 1.0 - 1e-9 and z.max() <= 2.5 + 1e-9
    assert {r.frequency_ratio for r in seen} == {1, 2}


def test_hover_draws_respect_their_ranges() -> None:
    seen = [d for d in draws()[0] if d.family == "hover"]
    assert len(seen) > 20
    for d in seen:
        assert isinstance(d.reference, HoverReference)
        x, y, z = d.reference.position_m
        assert abs(x) <= 1.5 and abs(y) <= 1.5 and 1.0 <= z <= 2.5
        assert max(abs(v) for v in d.initial_offset_m) <= 0.3
    others = [d for d in draws()[0] if d.family != "hover"]
    assert all(d.initial_offset_m == (0.0, 0.0, 0.0) for d in others)


def test_family_frequencies_follow_the_weights() -> None:
    """300 draws, weights 0.4 / 0.4 / 0.2: each count within 4 binomial std of its mean."""
    found, _ = draws()
    n = len(found)
    for fam, p in zip(("waypoints", "lissajous", "hover"),
                      CONFIG.weights.probabilities(), strict=True):
        count = sum(d.family == fam for d in found)
        assert abs(count - n * p) <= 4 * math.sqrt(n * p * (1 - p)), (fam, count)


def test_rejections_are_counted_and_a_minority() -> None:
    found, s = draws()
    for fam, st_ in s.stats.items():
        assert st_.accepted == sum(d.family == fam for d in found)
        assert st_.draws == sum(d.attempts for d in found if d.family == fam)
        assert st_.rejection_rate < 0.5, (fam, st_)
        assert sum(st_.limits.values()) >= st_.infeasible
    assert s.stats["waypoints"].infeasible > 0  # the envelope does bite
    s.reset_stats()
    assert all(v.draws == 0 for v in s.stats.values())


def test_an_impossible_envelope_gives_up_naming_the_causes() -> None:
    cfg = only("waypoints", max_attempts=5,
               envelope=dataclasses.replace(FeasibilityEnvelope.tracking(), tilt_max_deg=5.0))
    s = TrackingSampler(cfg, held_out=[])
    with pytest.raises(RuntimeError, match=r"5 draws of the waypoints family were all rejected "
                                           r"\(5 infeasible.*tilt_max_deg"):
        s.sample(np.random.default_rng(0))
    assert s.stats["waypoints"].infeasible == 5


# --------------------------------------------------------------------------- held out
def test_held_out_set_is_the_scripted_references() -> None:
    refs = scripted_references()
    names = {load_scenario(n).make_reference() for n in scenario_names()}
    assert set(refs) == names and len(refs) == len(names)
    assert make_reference("figure8") in refs and make_reference("staircase") in refs


def test_no_draw_comes_close_to_a_scripted_reference() -> None:
    s = sampler()
    held = scripted_references()
    for d in draws()[0]:
        for ref in held:
            n = int(min(ref.duration_s, d.reference.duration_s) / 0.05)
            t = np.arange(n) * 0.05
            gap = np.linalg.norm(d.reference.sample_many(t)[:, 0] - ref.sample_many(t)[:, 0],
                                 axis=1).max()
            assert gap >= CONFIG.held_out_distance_m
        assert not s.is_held_out(d.reference)


@pytest.mark.parametrize("ref", [
    Figure8Reference(),
    Figure8Reference(num_periods=2.0),  # a prefix of the held-out path is held out too
    HoverReference(position_m=(0.01, -0.01, 1.5), duration_s=20.0),
    WaypointsReference(waypoints_m=[(0, 0, 1.5), (1, 0, 1.5), (1, 1, 1.5)], move_s=(2.0, 2.0),
                       hold_s=(4.0, 6.0, 6.0)),  # the staircase's first 20 s
], ids=["figure8", "figure8-prefix", "near-hover", "staircase-start"])
def test_scripted_paths_are_recognised(ref) -> None:
    assert sampler().is_held_out(ref)


def test_a_distribution_collapsed_onto_a_scripted_scenario_never_produces_it() -> None:
    """Hover family squeezed onto (0, 0, 1.5): every draw is the held-out hover."""
    cfg = only("hover", max_attempts=4,
               hover=HoverFamily(xy_m=(0.0, 0.0), z_m=(1.5, 1.5), initial_offset_m=0.2))
    s = TrackingSampler(cfg)
    with pytest.raises(RuntimeError, match="4 too close to a held-out scenario"):
        s.sample(np.random.default_rng(0))
    # The same distribution without a held-out set does produce it.
    d = TrackingSampler(cfg, held_out=[]).sample(np.random.default_rng(0))
    assert d.reference.position_m == (0.0, 0.0, 1.5)


def test_lissajous_family_covers_the_paper_figure8_shape() -> None:
    """The paper's figure-eight (A = 1.5 / 0.7 m, 4 s, k = 2) lies inside the family's ranges
    and its amplitude caps, and passes the tracking envelope: nearby draws are feasible."""
    fam = CONFIG.lissajous
    w = 2 * math.pi / 4.0
    assert 1.5 * w**2 <= fam.peak_acceleration_m_s2 and 0.7 * (2 * w) ** 2 <= \
        fam.peak_acceleration_m_s2
    assert fam.period_s[0] <= 4.0 <= fam.period_s[1] and 2 in fam.frequency_ratios
    assert check_reference(Figure8Reference(), SystemParams(), CONFIG.envelope).feasible


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), family=st.sampled_from(["waypoints", "lissajous",
                                                                "hover"]))
def test_any_seed_gives_a_feasible_draw_of_the_family(seed, family) -> None:
    s = TrackingSampler(only(family), held_out=scripted_references())
    d = s.sample(np.random.default_rng(seed))
    assert d.family == family and d.report.feasible
    assert check_reference(d.reference, SystemParams(), CONFIG.envelope).feasible


def test_rejection_statistics_cli_prints_every_family(capsys) -> None:
    from slung_env.scenarios.tracking import main, rejection_statistics
    table = rejection_statistics(CONFIG, draws=30, seed=1)
    assert sum(row["accepted"] for row in table.values()) == 30
    main(["--draws", "10", "--seed", "2"])
    out = capsys.readouterr().out
    for fam in ("waypoints", "lissajous", "hover"):
        assert fam in out
    assert "ms per accepted draw" in out
