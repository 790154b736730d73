"""Every reward term of real rollouts against its documented definition (``definitions``),
and the termination code against its documented thresholds."""

import definitions as d
import gymnasium as gym
import numpy as np
import pytest

REWARD_TERMS = ("tracking", "swing", "effort", "smoothness", "alive")


@pytest.mark.parametrize("case", sorted(d.CASES))
def test_reward_terms_match_their_definitions(case):
    run = d.rollout(case)
    core = run.env.unwrapped.core
    weights = run.env.unwrapped.config.reward
    acted = d.core_actions(run)
    expected_keys = {f"reward_{t}" for t in REWARD_TERMS}
    if run.penalty_per_n is not None:
        expected_keys.add("reward_projection")
    for k, rec in enumerate(run.records[1:], start=1):
        keys = {key for key in rec.info if key.startswith("reward_")}
        assert keys == expected_keys, f"{case} step {k}"
        want = d.reward_terms(rec.state, core.reference.sample(rec.time_s), acted[k],
                              acted[k - 1], weights, core.params, rec.terminated)
        if run.penalty_per_n is not None:
            nominal = d.nominal_command_w(run, k, acted[k])
            want["projection"] = d.projection_term(rec.info["thrust_w"], nominal,
                                                   run.penalty_per_n)
        for term, value in want.items():
            assert rec.info[f"reward_{term}"] == pytest.approx(value, rel=1e-6, abs=1e-6), (
                f"{case} step {k}: reward_{term}")
        assert rec.reward == pytest.approx(sum(float(rec.info[key]) for key in keys),
                                           rel=1e-12, abs=1e-12)
        assert rec.reward == pytest.approx(sum(want.values()), rel=1e-6, abs=1e-6)
        code = d.termination_code(rec.state, core.reference.sample(rec.time_s), rec.contacts)
        assert (int(rec.info["termination_code"]), rec.terminated) == (code, code != 0), (
            f"{case} step {k}")
        error = np.linalg.norm(rec.state.payload_pos_w - core.reference.sample(rec.time_s)[0])
        assert rec.info["position_error_m"] == pytest.approx(error, rel=1e-9, abs=1e-12)


def test_reset_info_reward_terms_are_zero():
    for case in sorted(d.CASES):
        info = d.rollout(case).records[0].info
        for key, value in info.items():
            if key.startswith("reward_"):
                assert value == 0.0, f"{case}: {key}"


def test_every_reward_term_is_exercised():
    """The comparisons above can fail: every term is nonzero somewhere, and the swing term
    sees a moving formation (a formation test on a hover reference would prove little)."""
    seen = {t: 0.0 for t in (*REWARD_TERMS, "projection")}
    max_acc = 0.0
    for case in sorted(d.CASES):
        run = d.rollout(case)
        for rec in run.records[1:]:
            for t in seen:
                seen[t] = max(seen[t], abs(float(rec.info.get(f"reward_{t}", 0.0))))
            acc = run.env.unwrapped.core.reference.sample(rec.time_s)[2]
            max_acc = max(max_acc, float(np.linalg.norm(acc)))
    assert all(v > 1e-4 for v in seen.values()), seen
    assert max_acc > 0.5


def _drive(env_id, action, steps, **kwargs):
    """Hold ``action`` and return, per step, the env's termination code and the one the
    documented thresholds give for the true state."""
    env = gym.make(env_id, **kwargs)
    core = env.unwrapped.core
    env.reset(seed=0)
    codes = []
    for _ in range(steps):
        _, reward, terminated, truncated, info = env.step(action)
        want = d.termination_code(core.state, core.reference.sample(core.time_s),
                                  int(core.sim.data.ncon))
        codes.append((int(info["termination_code"]), want, terminated, truncated,
                      float(info["reward_alive"])))
        if terminated or truncated:
            break
    env.close()
    return codes


@pytest.mark.parametrize(("vertical", "reason"), [(1.0, "out_of_bounds"),
                                                  (-1.0, "ground_contact")])
def test_termination_code_on_the_documented_step(vertical, reason):
    """Full thrust up leaves the 3 m bound, full thrust down reaches the floor: the code is
    the documented one on the first step the true state crosses the threshold, 0 before."""
    action = np.array([0.0, 0.0, vertical] * 2, dtype=np.float32)
    codes = _drive("SlungLoadHover-v0", action, 600)
    for code, want, terminated, truncated, alive in codes[:-1]:
        assert (code, want, terminated, truncated, alive) == (0, 0, False, False, 1.0)
    code, want, terminated, truncated, alive = codes[-1]
    assert (code, want, terminated, truncated, alive) == (d.CODES[reason], d.CODES[reason],
                                                          True, False, 0.0)
