"""The hard-limit monitor of shielded training (agents/common.py): what it counts, and that
it reads the state as the shield does."""

import gymnasium
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import slung_env  # noqa: F401
from agents.common import (
    HARD_LIMIT_INFO_KEYS,
    HARD_LIMIT_KINDS,
    TOLERANCE,
    BatchHardLimitMonitor,
    HardLimitMonitor,
    install_monitor,
)
from slung_env.envs.core import SlungLoadCore
from slung_env.envs.info import is_contract_value
from slung_env.model.payload_dynamics import PayloadLayerModel
from slung_env.safety.projection import SafetyProjector
from slung_env.vector import VectorSafetyProjection
from slung_env.wrappers import SafetyProjection


def _perpendicular(q, w):
    """w_i minus its part along the unit q_i (2, 3): the cable rate the model is defined for."""
    return w - np.einsum("ij,ij->i", w, q)[:, None] * q


def test_monitor_tension_matches_the_model_and_flags_limits():
    core = SlungLoadCore()
    core.reset(np.random.default_rng(0))
    mon = HardLimitMonitor(core)
    model = PayloadLayerModel(core.params)
    rng = np.random.default_rng(1)
    hover = core.params.hover_thrusts_w()
    t_max = core.params.limits.tension_max_n
    for _ in range(50):
        u = hover + rng.normal(0.0, 6.0, (2, 3))
        w = rng.normal(0.0, 1.0, (2, 3))  # noisy: a part along q_i too
        s = core.state._replace(cable_omega_w=w)
        wp = _perpendicular(s.cable_dir, w)
        t = model.tensions(s.cable_dir, wp, u, model.payload_acceleration(s.cable_dir, wp, u))
        v = mon.check(s, u)
        assert v["tension"] == pytest.approx(max(0.0, -t.min()), abs=1e-9)
        assert v["tension_max"] == pytest.approx(max(0.0, t.max() - t_max), abs=1e-9)
    assert mon.check(core.state, hover) == dict.fromkeys(HARD_LIMIT_KINDS, 0.0)
    lim = core.params.limits
    assert mon.check(core.state, hover * (1.1 * lim.thrust_max_n / hover[0, 2]))["thrust"] > 0
    tilted = hover.copy()
    tilted[0, 0] = hover[0, 2] * 5.0
    assert mon.check(core.state, tilted)["tilt"] > 0
    assert mon.check(core.state, hover * 8.0)["tension_max"] > 0


@given(seed=st.integers(0, 2**31 - 1), w_par=st.tuples(st.floats(0.0, 2.0), st.floats(0.0, 2.0)))
@settings(max_examples=60, deadline=None)
def test_monitor_reads_the_state_as_the_shield_does(seed, w_par):
    """A command on the shield's T_i >= 0 row is not a violation, whatever part along q_i the
    measured cable rate carries (sensor noise): a monitor reading the raw w flags such
    commands by 1e-6 .. 1e-4 N (experiments/hard_limit_probe)."""
    core = _MONITOR_CORE
    rows = SafetyProjector(core.params).constraints
    rng = np.random.default_rng(seed)
    q = core.state.cable_dir + rng.normal(0.0, 0.05, (2, 3))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w_perp = _perpendicular(q, rng.normal(0.0, 1.0, (2, 3)))
    noisy = core.state._replace(cable_dir=q, cable_omega_w=w_perp + np.array(w_par)[:, None] * q)
    # Move a command onto cable i's tension_nonneg row of the shield (T_i = 0 exactly).
    i = int(rng.integers(2))
    a, b = rows.build(q, w_perp)
    r = rows.names.index(f"cable{i}/tension_nonneg")
    u = core.params.hover_thrusts_w().ravel() + rng.normal(0.0, 1.0, 6)
    u = u - (a[r] @ u - b[r]) / (a[r] @ a[r]) * a[r]
    assert abs(rows.evaluate(q, w_perp, u)[r]) < 1e-9
    mon = HardLimitMonitor(core)
    v = mon.check(noisy, u.reshape(2, 3))
    assert v == pytest.approx(mon.check(noisy._replace(cable_omega_w=w_perp), u.reshape(2, 3)),
                              abs=1e-9)
    assert v["tension"] <= TOLERANCE["tension"]


_MONITOR_CORE = SlungLoadCore()
_MONITOR_CORE.reset(np.random.default_rng(0))


def test_shield_leaves_no_hard_violation_under_random_actions():
    env = SafetyProjection(gymnasium.make("SlungLoad-v0", thrust_scale_n=10.0,
                                          episode_length_s=1.0))
    raw = gymnasium.make("SlungLoad-v0", thrust_scale_n=10.0, episode_length_s=1.0)
    mon, mon_raw = install_monitor(env), install_monitor(raw)
    for e in (env, raw):
        e.reset(seed=0)
        e.action_space.seed(0)
        for _ in range(200):
            _, _, term, trunc, info = e.step(e.action_space.sample())
            assert "hard_limit_any" in info
            if term or trunc:
                e.reset()
    assert sum(mon_raw.counts.values()) > 0  # the monitor can fail
    assert mon.counts == dict.fromkeys(HARD_LIMIT_KINDS, 0)


def test_monitor_entries_keep_the_info_contract():
    """The monitor's flat entries are in the reset info and in every step's info (single
    shielded env and native vector env), numeric, and ``hard_limit_any`` is the flags' or."""
    env = SafetyProjection(gymnasium.make("SlungLoad-v0", thrust_scale_n=10.0))
    install_monitor(env)
    _, info = env.reset(seed=0)
    keys = set(info)
    assert set(HARD_LIMIT_INFO_KEYS) <= keys and not info["hard_limit_any"]
    env.action_space.seed(0)
    for _ in range(50):
        _, _, term, trunc, info = env.step(env.action_space.sample())
        assert set(info) == keys and all(is_contract_value(v) for v in info.values())
        assert bool(info["hard_limit_any"]) == any(bool(info[f"hard_limit_{k}"])
                                                   for k in HARD_LIMIT_KINDS)
        if term or trunc:
            env.reset()
    venv = VectorSafetyProjection(gymnasium.make_vec(
        "SlungLoad-v0", num_envs=2, vectorization_mode="vector_entry_point", num_threads=1))
    base = venv.unwrapped
    base.add_batch_command_hook(BatchHardLimitMonitor(base))
    _, vinfo = venv.reset(seed=0)
    vkeys = set(vinfo)
    assert {f"_{k}" for k in HARD_LIMIT_INFO_KEYS} <= vkeys
    for _ in range(5):
        _, _, _, _, vinfo = venv.step(np.zeros((2, 6)))
        assert set(vinfo) == vkeys and vinfo["hard_limit_any"].dtype == np.bool_
    venv.close()
