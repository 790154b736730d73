"""The training counter (agents/training.py ``HardLimitCounter``): episodes, terminations by
reason, the cost sum, and the true-state violations that the safe-RL tables report."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from agents.common import HARD_LIMIT_KINDS
from agents.training import TRUE_STATE_KINDS, HardLimitCounter, true_state_violations
from slung_env.envs.info import flag
from slung_env.envs.termination import TERMINATION_NAMES
from slung_env.model.params import SystemParams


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


def _true_state(info, tension=(3.0, 3.0), tilt=(5.0, 5.0)):
    """``info`` with the true-state entries the env writes: tensions (N), body tilts (deg)."""
    return {**info, "tension_n": np.array(tension, dtype=float),
            "uav_tilt_deg": np.array(tilt, dtype=float)}


def test_counter_counts_the_true_state_against_the_nominal_limits():
    """Slack at the slack threshold, tension above T_max and body tilt above tilt_max count
    on their own; a step that breaks two counts once in ``true_any``."""
    p = SystemParams()
    slack, t_max, tilt = p.cables.slack_threshold_n, p.limits.tension_max_n, p.limits.tilt_max_deg
    c = HardLimitCounter()
    _step(c, [_true_state(_info(0.0), tension=(slack, 3.0)),          # slack (at the threshold)
              _true_state(_info(0.0), tension=(3.0, t_max + 0.01)),   # too taut
              _true_state(_info(0.0), tilt=(1.0, tilt + 0.01)),        # tilted past the limit
              _true_state(_info(0.0), tension=(2 * slack, t_max), tilt=(tilt, 0.0)),  # at limits
              _true_state(_info(0.0), tension=(0.0, 3.0), tilt=(tilt + 1, 0.0))],  # two kinds
          [False] * 5)
    assert (c.counts["true_slack"], c.counts["true_tension_max"], c.counts["true_tilt"],
            c.counts["true_any"]) == (2, 1, 2, 4)
    assert c.counts["any"] == 0  # the command's view is a separate count
    assert true_state_violations(_true_state(_info(0.0))) == dict.fromkeys(TRUE_STATE_KINDS,
                                                                            False)


def test_counter_skips_the_true_state_where_the_env_does_not_write_it():
    c = HardLimitCounter()
    _step(c, [_info(0.0)], [False])
    assert c.counts["steps"] == 1 and c.counts["true_any"] == 0


@pytest.mark.parametrize("shield", [True, False])
def test_counter_on_the_native_vec_env_counts_what_the_per_env_infos_count(shield):
    """The counter reads the native vec env's step as arrays over all sub-envs
    (``SB3VecEnv.step_rows``); it counts what it counts from the N per-env dicts, through
    autoresets, with crashes, slack cables and shield corrections (shielded) or command
    violations (unshielded) in the run."""
    from agents.common import make_vec_env
    from agents.config import config_to_dict, load_config, parse_config
    from slung_env import resources

    raw = config_to_dict(load_config(resources.config_file("training/ppo_track.yaml")))
    raw["env"]["episode_length_s"] = 1.0
    raw["env"]["shield"] = shield
    raw["env"]["thrust_scale_n"] = 20.0  # past the tilt and thrust limits at |a| = 1
    raw["train"] = {**raw["train"], "n_envs": 4, "seed": 3}
    venv = make_vec_env(parse_config(raw))
    batched, per_env = HardLimitCounter(), HardLimitCounter()
    batched.init_callback(SimpleNamespace(get_env=lambda: venv))
    assert batched._rows_env is not None  # the array path is the one under test
    per_env._rows_env = None
    venv.reset()
    rng = np.random.default_rng(0)
    for _ in range(300):
        # climbing flat out on two sub-envs: off by more than 1 m within the episode
        a = rng.uniform(-1.0, 1.0, (4, 6))
        a[:2] = 1.0
        venv.step_async(a.astype(np.float32))
        _obs, _rew, dones, infos = venv.step_wait()
        for c in (batched, per_env):
            _step(c, infos, dones)
    assert batched.counts == per_env.counts
    assert batched.outcomes == per_env.outcomes
    assert batched.outcomes["terminations"] and batched.counts["true_any"] > 0
    assert batched.counts["shield_corrections" if shield else "any"] > 0
    assert batched.counts["steps"] == 1200
