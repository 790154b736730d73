"""Batch command hooks of the native vector env (``slung_env.vector.hooks``): the batched
shield and hard-limit monitor give every sub-env the single env's step, and a sub-env's
step is the same with a per-sub-env hook as with its batched form."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from vector_helpers import assert_same, make_pair

from agents.common import HARD_LIMIT_KINDS, BatchHardLimitMonitor, HardLimitMonitor
from slung_env.safety.batch import BatchedProjector
from slung_env.safety.projection import ProjectionConfig, SafetyProjector
from slung_env.vector.hooks import CommandBatch
from slung_env.vector.safety import VectorSafetyProjection
from slung_env.wrappers import SafetyProjection
from slung_env.wrappers.safety import ProjectionHook


def _vec(n: int = 3, **kwargs):
    return gymnasium.make_vec("SlungLoad-v0", num_envs=n, vectorization_mode="vector_entry_point",
                              num_threads=1, **kwargs)


def test_batched_shield_with_sensor_noise_matches_single_envs_on_both_paths():
    """Noisy measured cable states (the rows the batch reads after each step), commands
    that need a QP and commands left on the fast path, through autoresets."""
    native, sync = make_pair(3, scenario="noise", episode_length_s=0.4,
                             wrappers=(lambda e: SafetyProjection(e, penalty_per_n=0.1),),
                             vector_wrapper=lambda v: VectorSafetyProjection(v, penalty_per_n=0.1))
    actions = np.random.default_rng(3).uniform(-1.0, 1.0, (100, 3, 6)).astype(np.float32)
    actions[::2] *= 0.05  # every other step near hover: feasible as proposed
    o1, i1 = native.reset(seed=21)
    o2, i2 = sync.reset(seed=21)
    assert_same(i1, i2, "reset info")
    projected = fast = 0
    for t, a in enumerate(actions):
        r1, r2 = native.step(a), sync.step(a)
        for name, x, y in zip(("obs", "reward", "terminated", "truncated", "info"), r1, r2,
                              strict=True):
            assert_same(x, y, f"step {t} {name}")
        projected += int(native.projected.sum())
        fast += int((~native.projected).sum())
    assert projected > 20 and fast > 20  # both branches of the batch hook ran


def test_batched_monitor_matches_per_sub_env_monitors():
    per_env, batched = _vec(thrust_scale_n=10.0), _vec(thrust_scale_n=10.0)
    monitors = [HardLimitMonitor(core) for core in per_env.unwrapped.cores]
    for k, mon in enumerate(monitors):
        per_env.unwrapped.add_command_hook(k, mon)
    batch_mon = BatchHardLimitMonitor(batched.unwrapped)
    batched.unwrapped.add_batch_command_hook(batch_mon)
    assert_same(per_env.reset(seed=4)[1], batched.reset(seed=4)[1], "reset info")
    rng = np.random.default_rng(5)
    for t in range(80):
        a = rng.uniform(-1.0, 1.0, (3, 6))
        assert_same(per_env.step(a), batched.step(a), f"step {t}")
    for kind in HARD_LIMIT_KINDS:
        assert batch_mon.counts[kind] == sum(m.counts[kind] for m in monitors)
    assert batch_mon.steps == sum(m.steps for m in monitors)
    assert sum(batch_mon.counts.values()) > 0  # the comparison saw violations


def test_measured_state_rebuilt_on_demand_is_the_kept_one():
    """Without per-sub-env hooks the env keeps no SystemState per step; the one it rebuilds
    for a hook equals the one it keeps when a per-sub-env hook is installed."""
    kept, lazy = _vec(scenario="noise"), _vec(scenario="noise")
    for k, core in enumerate(kept.unwrapped.cores):
        kept.unwrapped.add_command_hook(k, HardLimitMonitor(core))
    lazy.unwrapped.add_batch_command_hook(BatchHardLimitMonitor(lazy.unwrapped))
    kept.reset(seed=2)
    lazy.reset(seed=2)
    for _ in range(7):
        a = np.full((3, 6), 0.05)
        kept.step(a)
        lazy.step(a)
    for k in range(3):
        s_kept = kept.unwrapped._measured[k]
        s_lazy = lazy.unwrapped._measured_state(k)
        assert s_lazy.time_s == s_kept.time_s
        for field in ("payload_pos_w", "cable_dir", "cable_omega_w", "uav_pos_w", "tension_n"):
            np.testing.assert_array_equal(getattr(s_lazy, field), getattr(s_kept, field))
        np.testing.assert_array_equal(lazy.unwrapped._hook_q[k], s_kept.cable_dir)


def test_per_sub_env_hook_after_a_batch_hook_is_refused():
    venv = VectorSafetyProjection(_vec(2))
    core = venv.unwrapped.cores[0]
    with pytest.raises(ValueError, match="before batch hooks"):
        venv.unwrapped.add_command_hook(0, HardLimitMonitor(core))


def test_batched_projector_refuses_projectors_of_different_settings():
    core = _vec(1).unwrapped.cores[0]
    a = SafetyProjector(core.params, ProjectionConfig())
    b = SafetyProjector(core.params, ProjectionConfig(active_tol_n=1e-3))
    with pytest.raises(ValueError, match=r"projectors\[1\]"):
        BatchedProjector([a, b])


def test_batch_hook_reports_what_the_single_env_hook_reports():
    """The batch hook's entries, fast path and QP alike, are ``ProjectionHook``'s for the
    same command and state; projector k's rows are those its own cycle builds."""
    venv = VectorSafetyProjection(_vec(3), penalty_per_n=0.2)
    cores = venv.unwrapped.cores
    solo = ProjectionHook(cores[0], penalty_per_n=0.2)
    p = cores[0].params
    rng = np.random.default_rng(0)
    qs = np.stack([p.hover_cable_dirs] * 3)
    ws = rng.normal(0.0, 0.02, (3, 2, 3))
    u = np.stack([p.hover_thrusts_w()] * 3)
    u[2, 0, 0] += 30.0  # far outside the tilt limit: a QP
    # env 1's command moved onto its closest row, within the active tolerance: still on
    # the fast path, and that row active
    solo.projector.project((qs[1], ws[1]), u[1])
    a, b = solo.projector.A_ineq, solo.projector.b_ineq
    g = a @ u[1].ravel() - b
    r = int(np.argmax(g))
    u[1] += ((-0.5 * solo.projector.config.active_tol_n - g[r]) * a[r] / (a[r] @ a[r])
             ).reshape(2, 3)
    run = np.ones(3, dtype=np.bool_)
    res = venv(CommandBatch(u.copy(), qs, ws, run, lambda k: None))
    np.testing.assert_array_equal(venv.projected, [False, False, True])
    assert res.info["safety_active"][1, r]
    for k in range(3):
        one = solo((qs[k], ws[k]), u[k])
        np.testing.assert_array_equal(res.thrust_w[k], one.thrust_w)
        assert res.reward_terms["projection"][k] == one.reward_terms["projection"]
        for key, value in one.info.items():
            np.testing.assert_array_equal(res.info[key][k], value, err_msg=f"{key}[{k}]")
        np.testing.assert_array_equal(venv.projectors[k].A_ineq, solo.projector.A_ineq)
        np.testing.assert_array_equal(venv.projectors[k].b_ineq, solo.projector.b_ineq)
