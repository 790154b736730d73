"""The formation-relative observation of SlungLoad-v1 against its definition
(slung_env.envs.formation_observation)."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import slung_env  # noqa: F401  (registers the envs)
from slung_env.envs.config import OBSERVATION_SCALES
from slung_env.envs.formation_observation import formation_relative
from slung_env.envs.observation import OBS, mirror_permutation
from slung_env.envs.tracking import feedforward_rate_w, feedforward_thrust_w
from slung_env.model.params import SystemParams
from slung_env.scenarios.formation import formation_reference, formation_tension_n

PARAMS = SystemParams()
F = {f.name: slice(f.start, f.stop) for f in OBS.fields}
MIRROR = np.array([-1.0, 1.0, 1.0])


def _derivs(acc, jerk, snap) -> np.ndarray:
    d = np.zeros((5, 3))
    d[0] = (0.3, -0.2, 1.5)
    d[1] = (0.4, 0.1, -0.2)
    d[2], d[3], d[4] = acc, jerk, snap
    return d


def _on_formation(d: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A v0 block whose cables, rates, thrust axes and tensions are the formation's of d
    (the other entries random)."""
    q, dq, _ = formation_reference(d, PARAMS)
    u = feedforward_thrust_w(d, PARAMS)
    obs = rng.normal(size=OBS.size)
    for i in range(2):
        obs[F[f"cable_dir_{i}"]] = q[i]
        obs[F[f"cable_rate_{i}"]] = np.cross(q[i], dq[i]) / OBSERVATION_SCALES.cable_rate_rad_s
        obs[F[f"uav_z_axis_{i}"]] = u[i] / np.linalg.norm(u[i])
        obs[F[f"tension_{i}"]] = formation_tension_n(d, PARAMS) / PARAMS.hover_tension_n[i]
    return obs


vec3 = st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3).map(np.array)


@settings(max_examples=60, deadline=None)
@given(acc=vec3, jerk=vec3, snap=vec3, seed=st.integers(0, 2**16))
def test_flying_on_the_formation_reads_as_hover_and_deviations_are_kept(acc, jerk, snap, seed):
    d = _derivs(acc, jerk, snap)
    rng = np.random.default_rng(seed)
    obs = _on_formation(d, rng)
    dev = rng.normal(scale=0.05, size=OBS.size)
    out = formation_relative(obs + dev, d, feedforward_thrust_w(d, PARAMS), PARAMS)
    q_h, u_h = PARAMS.hover_cable_dirs, PARAMS.hover_thrusts_w()
    expected = obs + dev  # untouched entries
    for i in range(2):
        expected[F[f"cable_dir_{i}"]] = q_h[i] + dev[F[f"cable_dir_{i}"]]
        expected[F[f"cable_rate_{i}"]] = dev[F[f"cable_rate_{i}"]]
        expected[F[f"uav_z_axis_{i}"]] = u_h[i] / np.linalg.norm(u_h[i]) + dev[F[f"uav_z_axis_{i}"]]
        # the tension entry is a ratio: T / T* (1 on the formation), times the deviation
        t_star = formation_tension_n(d, PARAMS) / PARAMS.hover_tension_n[i]
        expected[F[f"tension_{i}"]] = (t_star + dev[F[f"tension_{i}"]]) / t_star
    np.testing.assert_allclose(out, expected, atol=1e-12)


def _rotation_with_z(z: np.ndarray, yaw: float) -> np.ndarray:
    """(3, 3) body -> world with body z along ``z`` and a body x of heading ``yaw``."""
    x0 = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    x = x0 - z * (z @ x0)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


@settings(max_examples=60, deadline=None)
@given(acc=vec3, jerk=vec3, snap=vec3, yaw=st.floats(-3.0, 3.0), seed=st.integers(0, 2**16))
def test_body_rates_of_a_uav_turning_with_the_formation_read_as_hover(acc, jerk, snap, yaw,
                                                                      seed):
    """``formation_rates``: a UAV whose thrust axis is the formation's and whose body rate
    is the formation's turn rate R^T (z* x dz*) reads body rate 0 plus its deviation (from
    a finite difference of z* = u*/|u*| over the analytic reference's derivatives)."""
    d = _derivs(acc, jerk, snap)
    rng = np.random.default_rng(seed)
    obs = _on_formation(d, rng)
    u = feedforward_thrust_w(d, PARAMS)
    du = rng.normal(size=(2, 3)) * 20.0  # any rate: the transform reads it as given
    h = 1e-6
    dev = rng.normal(scale=0.05, size=OBS.size)
    for i in range(2):
        z = u[i] / np.linalg.norm(u[i])
        z_h = (u[i] + h * du[i]) / np.linalg.norm(u[i] + h * du[i])
        w = np.cross(z, (z_h - z) / h)
        rot = _rotation_with_z(z, yaw + i)
        obs[F[f"uav_x_axis_{i}"]] = rot[:, 0]
        obs[F[f"uav_body_rate_{i}"]] = rot.T @ w / OBSERVATION_SCALES.body_rate_rad_s
        dev[F[f"uav_x_axis_{i}"]] = 0.0  # the axes the transform reads R from are exact
        dev[F[f"uav_z_axis_{i}"]] = 0.0
    plain = formation_relative(obs + dev, d, u, PARAMS)
    out = formation_relative(obs + dev, d, u, PARAMS, du)
    expected = plain.copy()
    for i in range(2):
        expected[F[f"uav_body_rate_{i}"]] = dev[F[f"uav_body_rate_{i}"]]
    np.testing.assert_allclose(out, expected, atol=1e-5)
    # the body rates are the only entries the rate changes
    others = np.ones(OBS.size, dtype=bool)
    others[np.r_[F["uav_body_rate_0"], F["uav_body_rate_1"]]] = False
    np.testing.assert_array_equal(out[others], plain[others])


def test_identity_along_a_hover_reference():
    d = _derivs((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    obs = np.random.default_rng(1).normal(size=OBS.size)
    out = formation_relative(obs.copy(), d, feedforward_thrust_w(d, PARAMS), PARAMS)
    np.testing.assert_allclose(out, obs, atol=1e-12)
    out = formation_relative(obs.copy(), d, feedforward_thrust_w(d, PARAMS), PARAMS,
                             np.zeros((2, 3)))
    np.testing.assert_allclose(out, obs, atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(acc=vec3, jerk=vec3, seed=st.integers(0, 2**16))
def test_mirror_equivariant(acc, jerk, seed):
    """UAV 1's mirrored view of the relative observation is the relative observation of the
    mirrored system (what keeps the PettingZoo agents' views consistent)."""
    perm, sign = mirror_permutation(OBS)
    d = _derivs(acc, jerk, (0.1, -0.2, 0.3))
    d_m = d * MIRROR
    obs = _on_formation(d, np.random.default_rng(seed)) + np.random.default_rng(seed + 1).normal(
        scale=0.05, size=OBS.size)
    du = np.random.default_rng(seed + 2).normal(size=(2, 3)) * 20.0
    # the mirror swaps the UAVs: UAV 0 of the mirrored system is UAV 1 reflected
    for rate, rate_m in ((None, None), (du, du[::-1] * MIRROR)):
        rel = formation_relative(obs.copy(), d, feedforward_thrust_w(d, PARAMS), PARAMS, rate)
        rel_of_mirror = formation_relative(obs[perm] * sign, d_m,
                                           feedforward_thrust_w(d_m, PARAMS), PARAMS, rate_m)
        np.testing.assert_allclose(rel_of_mirror, rel[perm] * sign, atol=1e-12)


@pytest.mark.parametrize("observation", ["formation", "formation_rates"])
def test_env_observation_is_the_transform_of_the_absolute_one(observation):
    kw = dict(tracking=False, domain_randomization=False, scenario="figure8",
              command_rate="reference", episode_length_s=3.0)
    rel = gymnasium.make("SlungLoad-v1", observation=observation, **kw)
    ab = gymnasium.make("SlungLoad-v1", **kw)
    o_r, _ = rel.reset(seed=2)
    o_a, _ = ab.reset(seed=2)
    core = rel.unwrapped.core
    rng = np.random.default_rng(0)
    moved = 0.0
    for _ in range(400):
        a = rng.uniform(-0.2, 0.2, 6)
        o_r, *_ = rel.step(a)
        o_a, *_ = ab.step(a)
        d = core.reference.sample(core.time_s)
        expected = o_a.copy()
        rate = (feedforward_rate_w(core.reference, core.time_s, PARAMS)
                if observation == "formation_rates" else None)
        formation_relative(expected[:OBS.size], d, feedforward_thrust_w(d, PARAMS), PARAMS,
                           rate)
        np.testing.assert_allclose(o_r, expected, atol=1e-6)
        moved = max(moved, float(np.abs(o_r - o_a).max()))
    assert moved > 0.05  # the figure-eight's formation did tilt


def test_bad_option_is_named_and_the_native_vector_env_builds_every_kind():
    """(Equality of the native vector env with the single env: tests/vector.)"""
    with pytest.raises(ValueError, match="observation"):
        gymnasium.make("SlungLoad-v1", observation="relative")
    for observation in ("formation", "formation_rates"):
        venv = gymnasium.make_vec("SlungLoad-v1", num_envs=2,
                                  vectorization_mode="vector_entry_point",
                                  observation=observation)
        assert venv.unwrapped.adapters[0].observation == observation
