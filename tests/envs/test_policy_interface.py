"""The tracking task's command interface against its documented definition."""

import math

import numpy as np
import pytest

from slung_env.envs.policy_interface import CommandInterface
from slung_env.envs.task_config import TrackingActionInterface

DT = 0.005


def _interface(**kw):
    return CommandInterface(DT, TrackingActionInterface(**kw), 2.0)


def test_filtered_action_and_its_rate():
    """c_k = c_{k-1} + (1 - exp(-dt / tau)) (clip(a_k) - c_{k-1}); rate = origin + 2 N dc/dt."""
    cmd = _interface(command_rate="filtered", command_filter_s=0.06)
    assert cmd.sets_rate and cmd.needs_origin_rate and cmd.action_size == 6
    alpha = 1.0 - math.exp(-DT / 0.06)
    rng = np.random.default_rng(0)
    c = np.zeros(6)
    for _ in range(20):
        a = rng.uniform(-1.5, 1.5, 6)
        c_new = c + alpha * (np.clip(a, -1, 1) - c)
        origin = rng.normal(size=(2, 3))
        np.testing.assert_allclose(cmd.core_action(a), c_new, rtol=0, atol=1e-15)
        rate = cmd.command_rate_w(np.zeros((2, 3)), None, origin)
        np.testing.assert_allclose(rate, origin + 2.0 * ((c_new - c) / DT).reshape(2, 3),
                                   rtol=1e-12, atol=1e-12)
        c = c_new
    cmd.reset()
    np.testing.assert_allclose(cmd.core_action(np.ones(6)), alpha * np.ones(6), atol=1e-15)


def test_rate_entries_of_the_action():
    """command_rate "action": the core gets a[:6], the rate is origin + rate_scale clip(a[6:])."""
    cmd = _interface(command_rate="action", rate_scale_n_s=30.0)
    assert cmd.action_size == 12
    a = np.linspace(-1.4, 1.4, 12)
    np.testing.assert_array_equal(cmd.core_action(a), a[:6])
    origin = np.full((2, 3), 0.5)
    rate = cmd.command_rate_w(np.zeros((2, 3)), None, origin)
    np.testing.assert_allclose(rate, 0.5 + 30.0 * np.clip(a[6:], -1, 1).reshape(2, 3))


def test_reference_and_finite_difference_rates():
    ref = _interface(command_rate="reference")
    origin = np.arange(6.0).reshape(2, 3)
    assert ref.command_rate_w(np.zeros((2, 3)), None, origin) is origin
    fd = _interface(command_rate="finite_difference")
    assert fd.sets_rate and not fd.needs_origin_rate
    u0, u1 = np.ones((2, 3)), np.full((2, 3), 1.5)
    assert fd.command_rate_w(u0) is None  # no previous command on the first cycle
    np.testing.assert_allclose(fd.command_rate_w(u1), (u1 - u0) / DT)
    fd.reset()
    assert fd.command_rate_w(u1) is None


def test_residual_and_none_keep_the_base_rate():
    for kw in ({"action_mode": "residual", "command_rate": "finite_difference"},
               {"command_rate": "none"}):
        cmd = _interface(**kw)
        assert not cmd.sets_rate and not cmd.needs_origin_rate
        a = np.full(6, 3.0)
        assert cmd.core_action(a) is a  # the core checks and clips it


@pytest.mark.parametrize("rate", ["filtered", "action"])
def test_bad_actions_are_named(rate):
    cmd = _interface(command_rate=rate)
    with pytest.raises(ValueError, match=rf"shape \({cmd.action_size},\)"):
        cmd.core_action(np.zeros(5))
    a = np.zeros(cmd.action_size)
    a[4] = np.nan
    with pytest.raises(ValueError, match=r"action\[4\] must be finite"):
        cmd.core_action(a)
