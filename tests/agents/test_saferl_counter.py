"""The training counter's episode outcomes (agents/training.py ``HardLimitCounter``):
episodes, terminations by reason and the cost sum that the safe-RL table reports."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from agents.common import HARD_LIMIT_KINDS
from agents.training import HardLimitCounter
from slung_env.envs.info import flag
from slung_env.envs.termination import TERMINATION_NAMES


def _info(cost, reason=None, **flags):
    """A step's info as the env and the monitor write it (flat entries, integer codes)."""
    out = {f"hard_limit_{k}": flag(flags.get(k, False)) for k in HARD_LIMIT_KINDS}
    out["hard_limit_any"] = flag(any(flags.values()))
    out["cost"] = np.float64(cost)
    out["termination_code"] = np.int64(0 if reason is None else TERMINATION_NAMES.index(reason))
    return out


def _step(counter, infos, dones):
    counter.locals = {"infos": infos, "dones": np.array(dones)}
    counter.n_calls += 1
    counter.model = SimpleNamespace(logger=SimpleNamespace(record=lambda *a, **k: None))
    counter._on_step()


def test_counter_counts_episodes_terminations_and_cost():
    c = HardLimitCounter()
    _step(c, [_info(0.5, tilt=True), _info(0.0)], [False, False])
    _step(c, [_info(1.25, "out_of_bounds", tension=True, thrust=True), _info(0.0)],
          [True, True])
    _step(c, [_info(0.0, "ground_contact"), _info(2.0, "out_of_bounds")], [True, True])
    assert c.outcomes["episodes"] == 4  # one truncation (reason None) and three crashes
    assert c.outcomes["terminations"] == {"out_of_bounds": 2, "ground_contact": 1}
    assert c.outcomes["cost_sum"] == pytest.approx(3.75)
    assert c.counts["steps"] == 6
    assert (c.counts["tilt"], c.counts["tension"], c.counts["thrust"], c.counts["any"]) == \
        (1, 1, 1, 2)


def test_counter_continues_a_resumed_run():
    c = HardLimitCounter(initial={"any": 3, "steps": 10},
                         initial_outcomes={"episodes": 2, "terminations": {"collision": 1},
                                           "cost_sum": 0.5})
    _step(c, [_info(0.25, "collision")], [True])
    assert c.outcomes == {"episodes": 3, "terminations": {"collision": 2}, "cost_sum": 0.75}
    assert c.counts["steps"] == 11 and c.counts["any"] == 3
