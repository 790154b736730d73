"""SlungLoad-v1: feed-forward, lookahead, per-episode task, expert labels, command rate."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

import slung_env  # noqa: F401  (registers the envs)
from slung_env.envs.core import OBS_SIZE, mirror_permutation
from slung_env.envs.tracking import (
    LOOKAHEAD_S,
    TRACKING_OBS_LAYOUT,
    TRACKING_OBS_SIZE,
    CommandFilter,
    CommandRate,
    feedforward_rate_w,
    feedforward_thrust_w,
    lookahead_features,
)
from slung_env.model.params import SystemParams
from slung_env.scenarios.formation import formation_reference
from slung_env.scenarios.path_references import LissajousReference
from slung_env.scenarios.references import HoverReference
from slung_env.scenarios.tracking_config import FAMILIES


def _lissajous() -> LissajousReference:
    return LissajousReference(amplitude_m=(1.0, 0.8, 0.2), phase_rad=(0.0, 0.5, 1.0),
                              center_m=(0.1, -0.2, 1.6), period_s=6.0, frequency_ratio=2,
                              num_periods=3.0, ramp_s=3.0)


def test_feedforward_is_hover_thrust_at_rest() -> None:
    p = SystemParams()
    d = HoverReference(position_m=(0.3, -0.2, 1.7)).sample(0.0)
    np.testing.assert_allclose(feedforward_thrust_w(d, p), p.hover_thrusts_w(), atol=1e-12)


@pytest.mark.parametrize("t", [0.5, 3.7, 6.2, 9.9])
def test_feedforward_balances_payload_and_uavs(t: float) -> None:
    """sum_i (u_i - m_i (a + L_i ddq_i + g e3)) = m_L (a + g e3): the cables carry the payload,
    each along its formation direction with equal tension."""
    p = SystemParams()
    d = _lissajous().sample(t)
    u = feedforward_thrust_w(d, p)
    form = formation_reference(d, p)
    f = d[2] + np.array([0.0, 0.0, p.gravity_m_s2])
    cable = u - p.uav_mass_kg[:, None] * (f + np.asarray(p.cable_length_m)[:, None] * form[2])
    np.testing.assert_allclose(cable.sum(axis=0), p.payload.mass_kg * f, atol=1e-9)
    tensions = np.linalg.norm(cable, axis=1)
    np.testing.assert_allclose(cable / tensions[:, None], form[0], atol=1e-12)
    assert tensions[0] == pytest.approx(tensions[1])


def test_lookahead_matches_reference_definition() -> None:
    ref = _lissajous()
    pos = np.array([0.2, -0.1, 1.5])
    t = 4.3
    out = lookahead_features(ref, t, pos)
    assert out.shape == (3 * len(LOOKAHEAD_S) + 3,) and out.dtype == np.float32
    for k, h in enumerate(LOOKAHEAD_S):
        np.testing.assert_allclose(out[3 * k:3 * k + 3], ref.sample(t + h)[0] - pos, atol=1e-6)
    np.testing.assert_allclose(out[-3:], ref.sample(t)[1] / 2.0, atol=1e-6)


def test_mirror_permutation_of_v1_layout_is_an_involution() -> None:
    perm, sign = mirror_permutation(TRACKING_OBS_LAYOUT)
    assert perm.shape == (TRACKING_OBS_SIZE,)
    np.testing.assert_array_equal(perm[perm], np.arange(TRACKING_OBS_SIZE))
    np.testing.assert_array_equal(sign * sign[perm], np.ones(TRACKING_OBS_SIZE))
    v0_perm, v0_sign = mirror_permutation()
    np.testing.assert_array_equal(perm[:OBS_SIZE], v0_perm)
    # lookahead entries are vectors: x flips, y and z keep their sign
    np.testing.assert_array_equal(sign[OBS_SIZE:OBS_SIZE + 3], [-1.0, 1.0, 1.0])


def test_command_rate_is_backward_difference() -> None:
    rate = CommandRate(0.005)
    u0 = np.arange(6.0).reshape(2, 3)
    assert rate(u0) is None
    np.testing.assert_allclose(rate(u0 + 0.01), np.full((2, 3), 2.0))
    rate.reset()
    assert rate(u0) is None


def test_command_filter_is_a_first_order_lag_with_the_rate_of_its_output() -> None:
    dt, tau = 0.005, 0.06
    filt = CommandFilter(dt, tau, size=2)
    alpha = 1.0 - np.exp(-dt / tau)
    prev = np.zeros(2)
    for k in range(1, 40):  # a unit step on entry 0: c_k = 1 - (1 - alpha)^k
        out = filt(np.array([1.0, 0.0]))
        np.testing.assert_allclose(out, [1.0 - (1.0 - alpha) ** k, 0.0], rtol=1e-12)
        np.testing.assert_allclose(filt.rate, (out - prev) / dt, rtol=1e-9, atol=1e-12)
        prev = out
    filt.reset()
    np.testing.assert_array_equal(filt.value, 0.0)
    np.testing.assert_array_equal(filt.rate, 0.0)
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="command_filter_s"):
            CommandFilter(dt, bad)


def test_filtered_rate_steps_the_core_with_the_filtered_action_and_its_rate() -> None:
    """command_rate='filtered': the core gets the low-passed action (and observes it as the
    last action); the rate sent is the feed-forward's analytic rate plus scale dc/dt."""
    env = gymnasium.make("SlungLoad-v1", tracking=False, domain_randomization=False,
                         scenario="figure8", command_rate="filtered", command_filter_s=0.03,
                         thrust_scale_n=2.0, episode_length_s=1.0)
    env.reset(seed=0)
    core = env.unwrapped.core
    sent = []
    orig = core.sim.step
    core.sim.step = lambda u, rate=None, *a, **k: (sent.append((u, rate)),
                                                   orig(u, rate, *a, **k))[1]
    ref = CommandFilter(core.dt, 0.03)
    rng = np.random.default_rng(3)
    for _ in range(60):
        t = core.time_s
        a = rng.uniform(-0.3, 0.3, 6)
        obs, *_ = env.step(a)
        c = ref(a)
        u, rate = sent[-1]
        ff = feedforward_thrust_w(core.reference.sample(t), core.params)
        np.testing.assert_allclose(u, ff + 2.0 * c.reshape(2, 3), atol=1e-9)
        np.testing.assert_allclose(rate, feedforward_rate_w(core.reference, t, core.params)
                                   + 2.0 * ref.rate.reshape(2, 3), atol=1e-9)
        np.testing.assert_allclose(obs[41:47], c, atol=1e-6)  # last_action_0, _1
    with pytest.raises(ValueError, match=r"action\[2\] must be finite"):
        env.step(np.array([0.0, 0.0, np.nan, 0.0, 0.0, 0.0]))
    with pytest.raises(ValueError, match="needs action_mode"):
        gymnasium.make("SlungLoad-v1", action_mode="residual", command_rate="filtered")
    with pytest.raises(ValueError, match="command_filter_s"):
        gymnasium.make("SlungLoad-v1", command_rate="filtered", command_filter_s=0.0)


def test_v1_spaces_and_v0_unchanged() -> None:
    v1 = gymnasium.make("SlungLoad-v1", domain_randomization=False)
    v0 = gymnasium.make("SlungLoad-v0")
    assert v1.observation_space.shape == (TRACKING_OBS_SIZE,)
    assert v0.observation_space.shape == (OBS_SIZE,)
    obs, info = v1.reset(seed=3)
    assert obs.shape == (TRACKING_OBS_SIZE,) and FAMILIES[info["reference_family"]] in (
        "waypoints", "lissajous", "hover")


def test_same_seed_same_task_and_observations() -> None:
    a = gymnasium.make("SlungLoad-v1")
    b = gymnasium.make("SlungLoad-v1")
    oa, ia = a.reset(seed=11)
    ob, ib = b.reset(seed=11)
    np.testing.assert_array_equal(oa, ob)
    assert ia.keys() == ib.keys()
    assert all(np.array_equal(ia[k], ib[k]) for k in ia if k.startswith("domain_"))
    assert ia["reference_family"] == ib["reference_family"]
    for _ in range(5):
        ra = a.step(np.full(6, 0.1))
        rb = b.step(np.full(6, 0.1))
        np.testing.assert_array_equal(ra[0], rb[0])
        assert ra[1] == rb[1]
    oc, _ = a.reset(seed=12)
    assert not np.array_equal(oc, oa)


def test_zero_action_sends_the_feedforward() -> None:
    env = gymnasium.make("SlungLoad-v1", domain_randomization=False)
    env.reset(seed=5)
    core = env.unwrapped.core
    for _ in range(3):
        expected = feedforward_thrust_w(core.reference.sample(core.time_s), core.params)
        _, _, _, _, info = env.step(np.zeros(6))
        np.testing.assert_allclose(info["thrust_w"], expected, atol=1e-12)


def test_expert_action_sends_the_expert_command() -> None:
    env = gymnasium.make("SlungLoad-v1", expert=True, thrust_scale_n=50.0,
                         domain_randomization=False)
    _, info = env.reset(seed=2)
    for _ in range(4):
        expert = info["expert_thrust_w"]
        _, _, _, _, info = env.step(info["expert_action"])
        np.testing.assert_allclose(info["thrust_w"], expert, atol=1e-5)


def test_domain_randomisation_reaches_the_simulator() -> None:
    env = gymnasium.make("SlungLoad-v1")
    masses, effs = set(), set()
    for seed in range(4):
        _, info = env.reset(seed=seed)
        sim = env.unwrapped.core.sim
        assert sim.params.payload.mass_kg == pytest.approx(info["domain_payload_mass_kg"])
        assert 0.25 <= info["domain_payload_mass_kg"] <= 0.50
        masses.add(round(float(info["domain_payload_mass_kg"]), 6))
        effs.add(tuple(np.round(sim.rotor_efficiency, 6)))
    assert len(masses) == 4 and len(effs) == 4


def test_bad_arguments_are_named() -> None:
    with pytest.raises(ValueError, match="action_mode"):
        gymnasium.make("SlungLoad-v1", action_mode="hover")
    with pytest.raises(ValueError, match="command_rate"):
        gymnasium.make("SlungLoad-v1", command_rate="central")
    with pytest.raises(ValueError, match="domain_randomization"):
        gymnasium.make("SlungLoad-v1", domain_randomization=3)


@pytest.mark.parametrize("action_mode", ["feedforward", "thrust"])
def test_reference_rate_sends_the_feedforward_rate_whatever_the_action(action_mode):
    """command_rate='reference': the rate sent is the feed-forward's analytic rate
    (``feedforward_rate_w``; 0 in thrust mode), not a difference of the noisy actions."""
    env = gymnasium.make("SlungLoad-v1", tracking=False, domain_randomization=False,
                         scenario="figure8", command_rate="reference",
                         action_mode=action_mode, episode_length_s=1.0)
    assert env.action_space.shape == (6,)
    env.reset(seed=0)
    core = env.unwrapped.core
    sent = []
    orig = core.sim.step
    core.sim.step = lambda u, rate=None, *a, **k: (sent.append(rate), orig(u, rate, *a, **k))[1]
    rng = np.random.default_rng(3)
    for _ in range(60):
        t = core.time_s
        env.step(rng.uniform(-0.3, 0.3, 6))
        expected = (feedforward_rate_w(core.reference, t, core.params)
                    if action_mode == "feedforward" else np.zeros((2, 3)))
        np.testing.assert_allclose(sent[-1], expected, atol=1e-9)
    if action_mode == "feedforward":  # the figure-eight's entry ramp: a rate that is not 0
        assert np.abs(sent[-1]).max() > 0.1


def test_rate_action_sends_the_expert_rate_and_reproduces_at_dea():
    """command_rate='action': the expert's 12-entry label sends AT-DEA's command and thrust
    rate; flown on figure8 it tracks like AT-DEA (docs/design.md's 0.007 / 0.013 / 0.007 m)."""
    env = gymnasium.make("SlungLoad-v1", expert=True, thrust_scale_n=8.0, tracking=False,
                         domain_randomization=False, scenario="figure8", command_rate="action",
                         episode_length_s=12.0)
    assert env.action_space.shape == (12,)
    _, info = env.reset(seed=0)
    core = env.unwrapped.core
    sent = []
    orig = core.sim.step
    core.sim.step = lambda u, rate=None, *a, **k: (sent.append(rate), orig(u, rate, *a, **k))[1]
    err = []
    for k in range(2400):
        rate = info["expert_thrust_rate_w"]
        _, _, term, trunc, info = env.step(info["expert_action"])
        if k < 50:
            np.testing.assert_allclose(sent[-1], rate, atol=1e-4)
        err.append(core.state.payload_pos_w - core.reference.sample(core.time_s)[0])
        assert not term
    rmse = np.sqrt(np.mean(np.square(err[400:]), axis=0))
    assert rmse.max() < 0.02
