"""The observation builder without a simulator equals the env's observation."""

from __future__ import annotations

import numpy as np
import pytest

from slung_env.envs.core import SlungLoadCore
from slung_env.envs.observation import OBS, OBS_SIZE, ObservationBuilder
from slung_env.model.params import SystemParams


@pytest.mark.parametrize("scenario", ["hover", "figure8"])
def test_builder_reproduces_the_env_observation(scenario):
    params = SystemParams()
    core = SlungLoadCore(params=params, scenario=scenario)
    build = ObservationBuilder(params)
    rng = np.random.default_rng(3)
    obs, _ = core.reset(rng)
    np.testing.assert_array_equal(build(core.measured, core.reference.sample(0.0),
                                        np.zeros(6)), obs)
    for _ in range(50):
        a = rng.uniform(-0.2, 0.2, 6)
        r = core.step(a)
        got = build(core.measured, core.reference.sample(core.time_s), a)
        np.testing.assert_array_equal(got, r.obs)


def test_named_blocks_hold_what_they_name():
    params = SystemParams()
    core = SlungLoadCore(params=params)
    core.reset(np.random.default_rng(0))
    s = core.measured
    obs = ObservationBuilder(params)(s, core.reference.sample(0.0), np.arange(6) / 10.0)
    assert obs.shape == (OBS_SIZE,)
    np.testing.assert_allclose(obs[OBS.slice("cable_dir_1")], s.cable_dir[1], rtol=1e-6)
    np.testing.assert_allclose(obs[OBS.slice("uav_x_axis_1")], s.uav_rot_w[1][:, 0], rtol=1e-6)
    np.testing.assert_allclose(obs[OBS.slice("tension_1")],
                               s.tension_n[1] / params.hover_tension_n[1], rtol=1e-6)
    np.testing.assert_allclose(obs[OBS.slice("last_action_1")], [0.3, 0.4, 0.5], rtol=1e-6)
