"""The thrust-rate feed-forward rule on corrected cycles, at every layer that corrects."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import slung_env  # noqa: F401 - registers SlungLoad-v0
from slung_env.safety.feedforward import corrected_thrust_rate
from slung_env.wrappers import SafetyProjection


def test_rule_keeps_the_nominal_rate_on_corrected_cycles():
    rate = np.arange(6.0).reshape(2, 3)
    u_nom = np.ones((2, 3))
    assert corrected_thrust_rate(rate, u_nom, u_nom + 1.0) is rate
    assert corrected_thrust_rate(rate, u_nom, u_nom) is rate
    assert corrected_thrust_rate(None, u_nom, u_nom + 1.0) is None


def test_env_applies_the_rule_on_a_corrected_cycle():
    """A shielded residual env hands the simulator the base controller's rate as the rule
    says, also when the shield corrected the command."""
    env = SafetyProjection(gym.make("SlungLoad-v0", action_mode="residual",
                                    residual_scale_n=15.0), {"cbf_k0_per_s2": 25.0,
                                                             "cbf_k1_per_s": 10.0})
    env.reset(seed=0)
    core = env.unwrapped.core
    sent = []
    step = core.sim.step
    core.sim.step = lambda u, rate=None: (sent.append((u.copy(), rate)), step(u, rate))[1]
    base = core.controller
    rates = []
    compute = base.compute

    def spy(*args):
        out = compute(*args)
        rates.append(out.thrust_rate_w)
        return out
    base.compute = spy
    corrected = 0
    for _ in range(20):
        _, _, term, _, info = env.step(np.full(6, 1.0))
        s = {k[len("safety_"):]: v for k, v in info.items() if k.startswith("safety_")}
        if s["correction_norm_n"] > 0:
            corrected += 1
            expected = corrected_thrust_rate(rates[-1], s["nominal_thrust_w"],
                                             s["safe_thrust_w"])
            assert (sent[-1][1] is None) == (expected is None)
            if expected is not None:
                np.testing.assert_array_equal(sent[-1][1], expected)
        if term:
            break
    assert corrected > 0, "the test needs corrected cycles"
