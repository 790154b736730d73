"""The training counter's episode outcomes (agents/training.py ``HardLimitCounter``):
episodes, terminations by reason and the cost sum that the safe-RL table reports."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from agents.common import HARD_LIMIT_KINDS
from agents.training import HardLimitCounter


def _hl(**flags):
    out = dict.fromkeys(HARD_LIMIT_KINDS, False)
    out.update(flags)
    out["any"] = any(out.values())
    return out


def _step(counter, infos, dones):
    counter.locals = {"infos": infos, "dones": np.array(dones)}
    counter.n_calls += 1
    counter.model = SimpleNamespace(logger=SimpleNamespace(record=lambda *a, **k: None))
    counter._on_step()


def test_counter_counts_episodes_terminations_and_cost():
    c = HardLimitCounter()
    _step(c, [{"cost": 0.5, "hard_limit": _hl(tilt=True), "termination_reason": None},
              {"cost": 0.0, "hard_limit": _hl(), "termination_reason": None}], [False, False])
    _step(c, [{"cost": 1.25, "hard_limit": _hl(tension=True, thrust=True),
               "termination_reason": "out_of_bounds"},
              {"cost": 0.0, "hard_limit": _hl(), "termination_reason": None}], [True, True])
    _step(c, [{"cost": 0.0, "hard_limit": _hl(), "termination_reason": "ground_contact"},
              {"cost": 2.0, "hard_limit": _hl(), "termination_reason": "out_of_bounds"}],
          [True, True])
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
    _step(c, [{"cost": 0.25, "hard_limit": _hl(), "termination_reason": "collision"}], [True])
    assert c.outcomes == {"episodes": 3, "terminations": {"collision": 2}, "cost_sum": 0.75}
    assert c.counts["steps"] == 11 and c.counts["any"] == 3
