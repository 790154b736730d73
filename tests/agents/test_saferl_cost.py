"""``info["cost"]``, the signal the Lagrangian baseline constrains, against its definition
(slung_env/envs/costs.py): ``sum_k CostWeights_k * violation_k``, each violation the
distance outside its limit, from the true state after the step and the applied command."""

from __future__ import annotations

import dataclasses
import math

import gymnasium
import numpy as np
import pytest

import slung_env  # noqa: F401
from slung_env.envs.config import CostWeights
from slung_env.envs.info import violations_of
from slung_env.model.params import SystemParams


def _outside(x: float, lo: float, hi: float) -> float:
    return max(lo - x, 0.0) + max(x - hi, 0.0)


def _violations_by_definition(core, thrust_w, lim):
    """The five violations from the true state (numpy oracle of costs.py's table)."""
    s = core.state
    tilt = [math.degrees(math.atan2(math.hypot(u[0], u[1]), u[2])) for u in thrust_w]
    mag = [float(np.linalg.norm(u)) for u in thrust_w]
    ang = [math.degrees(math.acos(np.clip(q[2], -1.0, 1.0))) for q in s.cable_dir]
    d = s.uav_pos_w[0, :2] - s.uav_pos_w[1, :2]
    return {
        "tension": sum(_outside(t, lim.tension_min_n, lim.tension_max_n) for t in s.tension_n),
        "tilt": sum(max(t - lim.tilt_max_deg, 0.0) for t in tilt),
        "thrust": sum(_outside(m, lim.thrust_min_n, lim.thrust_max_n) for m in mag),
        "clearance": max(lim.clearance_m - float(np.hypot(*d)), 0.0),
        "cable_angle": sum(_outside(a, lim.cable_angle_min_deg, lim.cable_angle_max_deg)
                           for a in ang),
    }


@pytest.mark.parametrize("w", [(1.0, 0.1, 0.1, 10.0, 0.1),  # the defaults
                               (1.3, 0.7, 2.9, 5.3, 0.11)])  # distinct: order matters
def test_cost_is_the_weighted_sum_of_the_violations(w):
    weights = CostWeights(*w)
    assert dataclasses.astuple(weights) == w  # field order as in the oracle below
    lim = SystemParams().limits
    env = gymnasium.make("SlungLoad-v0", thrust_scale_n=12.0, episode_length_s=1.0,
                         cost_weights=weights)
    env.reset(seed=0)
    env.action_space.seed(0)
    core = env.unwrapped.core
    active = set()
    for k in range(200):
        if k % 25 == 0:  # held for 0.125 s: per-step noise is filtered out by the motor lag
            action = env.action_space.sample()
        _, _, term, trunc, info = env.step(action)
        v = _violations_by_definition(core, info["thrust_w"], lim)
        assert violations_of(info) == pytest.approx(v, rel=1e-6, abs=1e-6)
        expected = sum(wk * v[k] for wk, k in zip(
            w, ("tension", "tilt", "thrust", "clearance", "cable_angle"), strict=True))
        assert info["cost"] == pytest.approx(expected, rel=1e-6, abs=1e-9)
        active |= {k for k, x in v.items() if x > 0}
        if term or trunc:
            env.reset()
    # the held random commands broke several limits (seed 0: these three)
    assert {"tension", "tilt", "cable_angle"} <= active, active
