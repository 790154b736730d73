"""The curriculum's levels (slung_env.envs.curriculum) against their definition."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import slung_env  # noqa: F401
from slung_env.envs.curriculum import (
    AMPLITUDE_FLOOR,
    randomization_at_level,
    tracking_at_level,
)
from slung_env.scenarios.randomization import DomainRandomization
from slung_env.scenarios.tracking_config import TrackingConfig

FULL_T, FULL_R = TrackingConfig(), DomainRandomization()


def test_level_one_is_the_task_itself():
    assert tracking_at_level(FULL_T, 1.0) == FULL_T
    assert randomization_at_level(FULL_R, 1.0, 0.32) == FULL_R


@given(st.floats(0.0, 1.0))
@settings(max_examples=30, deadline=None)
def test_reference_ranges_follow_the_definition(level):
    t = tracking_at_level(FULL_T, level)
    lo, hi = FULL_T.lissajous.period_s
    assert t.lissajous.period_s == pytest.approx((hi - level * (hi - lo), hi))
    a_lo, a_hi = FULL_T.lissajous.amplitude_xy_m
    share = AMPLITUDE_FLOOR + (1 - AMPLITUDE_FLOOR) * level
    assert t.lissajous.amplitude_xy_m == pytest.approx((a_lo, a_lo + share * (a_hi - a_lo)))
    w_lo, w_hi = FULL_T.waypoints.peak_acceleration_m_s2
    assert t.waypoints.peak_acceleration_m_s2 == pytest.approx((w_lo, w_lo + level * (w_hi - w_lo)))
    assert (t.weights, t.envelope, t.hover) == (FULL_T.weights, FULL_T.envelope, FULL_T.hover)


@given(st.floats(0.0, 1.0))
@settings(max_examples=30, deadline=None)
def test_randomization_ranges_follow_the_definition(level):
    r = randomization_at_level(FULL_R, level, 0.32)
    nominal = {"payload_mass_kg": 0.32, "cable_length_scale": 1.0, "wind_speed_m_s": 0.0,
               "gust_std_m_s": 0.0, "noise_scale": 0.0, "rotor_efficiency": 1.0}
    for name, n in nominal.items():
        lo, hi = getattr(FULL_R, name)
        assert getattr(r, name) == pytest.approx((n + level * (lo - n), n + level * (hi - n)))
    assert r.gust_time_constant_s == FULL_R.gust_time_constant_s
    assert r.initial_offset_m == FULL_R.initial_offset_m


@pytest.mark.parametrize("bad", [-0.1, 1.5, float("nan"), True, "0.5"])
def test_a_level_outside_the_unit_interval_is_an_error(bad):
    with pytest.raises(ValueError, match="curriculum level"):
        tracking_at_level(FULL_T, bad)
    env = gym.make("SlungLoadTracking-v0").unwrapped
    with pytest.raises(ValueError, match="curriculum level"):
        env.set_curriculum_level(bad)


def _episode_draws(env, seeds):
    out = []
    for s in seeds:
        env.reset(seed=s)
        d = env.task.domain
        out.append((env.task.draw.family, d.payload_mass_kg, d.disturbances.rotor_efficiency,
                    float(np.linalg.norm(d.disturbances.wind.mean_m_s))))
    return out


def test_env_draws_at_level_zero_are_nominal_and_slow():
    env = gym.make("SlungLoadTracking-v0").unwrapped
    env.set_curriculum_level(0.0)
    for s in range(12):
        env.reset(seed=s)
        d = env.task.domain
        assert d.payload_mass_kg == pytest.approx(0.32)
        assert d.disturbances.rotor_efficiency == (1.0, 1.0)
        assert np.allclose(d.disturbances.wind.mean_m_s, 0.0)
        assert d.disturbances.wind.gust_std_m_s == 0.0
        assert env.task.sampler.config.lissajous.period_s == (12.0, 12.0)
    env.set_curriculum_level(1.0)
    assert env.task.sampler.config == dataclasses.replace(FULL_T)
    full = gym.make("SlungLoadTracking-v0").unwrapped
    assert _episode_draws(env, range(5)) == _episode_draws(full, range(5))


def test_vector_env_sets_every_sub_env():
    venv = gym.make_vec("SlungLoadTracking-v0", num_envs=3,
                        vectorization_mode="vector_entry_point").unwrapped
    venv.set_curriculum_level(0.3)
    assert all(a.task.level == 0.3 for a in venv.adapters)
    venv.reset(seed=5)
    for a in venv.adapters:
        lo, hi = a.task.randomization.payload_mass_kg
        assert hi == pytest.approx(0.32 + 0.3 * 0.18)
        assert lo - 1e-12 <= a.task.domain.payload_mass_kg <= hi + 1e-12
    venv.close()
