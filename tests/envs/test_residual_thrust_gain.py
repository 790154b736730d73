"""Residual mode on ``at-dea-robust``: the base controller's thrust gain reaches the inner loop."""
from __future__ import annotations

import gymnasium as gym
import numpy as np

import slung_env  # noqa: F401  (registers SlungLoad-v0)
from slung_env.evaluation import evaluate

ZERO = np.zeros(6, dtype=np.float32)
STEPS = 160


def _residual_env():
    return gym.make("SlungLoad-v0", scenario="rotor-loss", action_mode="residual",
                    base_controller="at-dea-robust").unwrapped


def test_zero_residual_flies_like_the_closed_loop_runner():
    """With a zero residual the env must run the runner's loop: same commands, same thrust
    gain to the inner loop, hence the same payload path (UAV 1 at 85 % rotor efficiency,
    where the inner loop's torque scaling by 1/eta_hat changes the flight)."""
    _, log = evaluate("at-dea-robust", "rotor-loss", duration_s=STEPS * 0.005)
    env = _residual_env()
    env.reset(seed=0, options={"initial_offset_m": [0.0, 0.0, 0.0]})
    path = [env.core.state.payload_pos_w.copy()]
    for _ in range(STEPS - 1):
        env.step(ZERO)
        path.append(env.core.state.payload_pos_w.copy())
    np.testing.assert_allclose(np.array(path), log.payload_pos, rtol=0, atol=1e-12)


def test_the_estimated_gain_is_what_the_simulator_gets(monkeypatch):
    env = _residual_env()
    env.reset(seed=0, options={"initial_offset_m": [0.0, 0.0, 0.0]})
    seen = []
    step = env.core.sim.step

    def recording_step(u, rate=None, gain=None):
        seen.append(None if gain is None else np.array(gain))
        return step(u, rate, gain)

    monkeypatch.setattr(env.core.sim, "step", recording_step)
    for _ in range(60):
        env.step(ZERO)
    assert all(g is not None for g in seen)
    np.testing.assert_allclose(seen[-1], env.core.controller.thrust_gain)
    assert abs(seen[-1][0] - 0.85) < 0.01 and abs(seen[-1][1] - 1.0) < 0.01
