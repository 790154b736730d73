"""The shared core: kernel against the reference implementations, in-place randomisation."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from slung_env.control.hover_pd import HoverPD
from slung_env.envs.core import (
    OBS_LAYOUT,
    OBS_SIZE,
    SlungLoadCore,
    default_base_controller,
    mirror_permutation,
)
from slung_env.envs.info import reward_terms_of
from slung_env.envs.randomization import PhysicalRandomizer as _PhysicalRandomizer
from slung_env.envs.task import TASK_OUT
from slung_env.envs.task import evaluate as _evaluate
from slung_env.model.mjcf import build_model
from slung_env.model.params import SystemParams
from slung_env.scenarios import formation_reference, make_reference
from slung_env.sim.disturbances import mismatched
from slung_env.sim.simulator import Simulator

M = np.diag([-1.0, 1.0, 1.0])
N_OUT = TASK_OUT.size
O_SWING = TASK_OUT.swing_max_deg


def _random_rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    r = np.zeros(9)
    mujoco.mju_quat2Mat(r, q)
    return r.reshape(3, 3)


def _random_state(rng):
    q = rng.normal(size=(2, 3)) + [[-1, 0, 1], [1, 0, 1]]
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return {
        "pos": rng.normal(size=3), "vel": rng.normal(size=3), "q": q,
        "w": rng.normal(size=(2, 3)), "uav": rng.normal(size=(2, 3)) + [0, 0, 2],
        "rot": np.stack([_random_rotation(rng), _random_rotation(rng)]),
        "omb": rng.normal(size=(2, 3)), "ten": rng.uniform(0, 5, 2),
        "ref": rng.normal(size=(5, 3)), "u": rng.normal(size=(2, 3)) + [0, 0, 15],
        "a": rng.uniform(-1, 1, 6), "a_prev": rng.uniform(-1, 1, 6),
    }


def _mirror(s):
    """The same state reflected through the y-z plane, vehicles swapped."""
    sw = [1, 0]
    a = s["a"].reshape(2, 3)[sw] @ M
    ap = s["a_prev"].reshape(2, 3)[sw] @ M
    return {
        "pos": M @ s["pos"], "vel": M @ s["vel"], "q": s["q"][sw] @ M,
        "w": -(s["w"][sw] @ M), "uav": s["uav"][sw] @ M,
        "rot": np.stack([M @ s["rot"][i] @ M for i in sw]),
        "omb": -(s["omb"][sw] @ M), "ten": s["ten"][sw], "ref": s["ref"] @ M,
        "u": s["u"][sw] @ M, "a": a.ravel(), "a_prev": ap.ravel(),
    }


def _run_kernel(core, s):
    obs = np.zeros(OBS_SIZE, np.float32)
    out = np.zeros(N_OUT)
    code = _evaluate(s["pos"], s["vel"], s["q"], s["w"], s["rot"], s["omb"], s["ten"],
                     s["pos"], s["vel"], s["q"], s["uav"], s["rot"], s["ten"],
                     np.ascontiguousarray(s["ref"]), s["u"], s["a"], s["a_prev"], core._k, obs,
                     out)
    return obs, out, code


@pytest.fixture(scope="module")
def core():
    return SlungLoadCore()


def test_layout_is_contiguous():
    stops = [0]
    for lo, hi, _, _ in OBS_LAYOUT:
        assert lo == stops[-1]
        stops.append(hi)
    assert stops[-1] == OBS_SIZE


def test_mirror_view_of_the_mirrored_state_equals_the_original_view(core):
    perm, sign = mirror_permutation()
    rng = np.random.default_rng(0)
    for _ in range(20):
        s = _random_state(rng)
        obs, out, _ = _run_kernel(core, s)
        obs_m, out_m, _ = _run_kernel(core, _mirror(s))
        # UAV 1 in the mirrored world sees exactly what UAV 0 sees in the original one.
        np.testing.assert_allclose(obs_m[perm] * sign, obs, rtol=1e-5, atol=1e-6)
        # Rewards, violations and cost are mirror invariant.
        np.testing.assert_allclose(out_m, out, rtol=1e-9, atol=1e-9)
    # Applying the view twice is the identity (the reflection is an involution).
    x = rng.normal(size=OBS_SIZE).astype(np.float32)
    np.testing.assert_array_equal((x[perm] * sign)[perm] * sign, x)


@pytest.mark.parametrize("t", [0.5, 4.7, 6.2, 9.9, 13.3])
def test_swing_term_uses_the_quasi_static_formation(core, t):
    params = SystemParams()
    ref = make_reference("figure8").sample(t)
    q_ref = formation_reference(ref, params)[0]
    rng = np.random.default_rng(1)
    s = _random_state(rng)
    s.update(ref=ref, q=q_ref.copy())
    _, out, _ = _run_kernel(core, s)
    assert out[1] == pytest.approx(0.0, abs=1e-6)  # on the formation: no swing penalty
    # Tilt cable 0 by 3 deg about an axis perpendicular to it: the swing term sees 3 deg.
    axis = np.cross(q_ref[0], [0.0, 1.0, 0.0])
    axis /= np.linalg.norm(axis)
    th = math.radians(3)
    s["q"][0] = math.cos(th) * q_ref[0] + math.sin(th) * np.cross(axis, q_ref[0])
    _, out, _ = _run_kernel(core, s)
    assert out[O_SWING] == pytest.approx(3.0, abs=1e-6)
    assert out[1] == pytest.approx(-core.reward_weights.swing_per_rad * math.radians(3), rel=1e-6)


def test_in_place_randomisation_matches_a_fresh_build():
    params = SystemParams()
    sim = Simulator(params)
    target = mismatched(params, 0.41, (1.07, 0.93))
    _PhysicalRandomizer(sim).apply(target)
    fresh = build_model(target)
    mujoco.mj_setConst(fresh, mujoco.MjData(fresh))
    checked = 0
    for name in dir(fresh):
        if name.startswith("_"):
            continue
        a = getattr(fresh, name)
        if not isinstance(a, np.ndarray):
            continue
        b = getattr(sim.model, name)
        # The MJCF text rounds positions to 9 significant digits.
        np.testing.assert_allclose(b, a, rtol=1e-8, atol=1e-8, err_msg=name)
        checked += 1
    assert checked > 100
    for stat in ("meaninertia", "meanmass"):
        assert getattr(sim.model.stat, stat) == pytest.approx(getattr(fresh.stat, stat))
    assert sim.params == target

    # Same closed-loop trajectory as a simulator built from the target parameters.
    ref_sim = Simulator(target)
    ctrl = HoverPD(params)
    s1 = sim.reset(rng=np.random.default_rng(0))
    s2 = ref_sim.reset(rng=np.random.default_rng(0))
    for _ in range(400):
        s1 = sim.step(ctrl.compute(0.0, s1).thrust_w)
        s2 = ref_sim.step(ctrl.compute(0.0, s2).thrust_w)
    np.testing.assert_allclose(s1.payload_pos_w, s2.payload_pos_w, atol=1e-6)
    np.testing.assert_allclose(s1.tension_n, s2.tension_n, rtol=1e-5)


def test_default_base_controller_is_registered():
    from slung_env.control.registry import CONTROLLER_NAMES
    assert default_base_controller() in CONTROLLER_NAMES


def test_command_hook_replaces_the_command_and_adds_terms(core):
    from slung_env.envs.core import HookResult

    u_fixed = SystemParams().hover_thrusts_w() * 1.01

    def hook(state, u):
        return HookResult(u_fixed, {"seen": u.copy()}, {"bonus": 0.25})

    core.add_command_hook(hook)
    try:
        core.reset(np.random.default_rng(0))
        r = core.step(np.full(6, 0.5))
        np.testing.assert_array_equal(r.info["thrust_w"], u_fixed)
        np.testing.assert_allclose(r.info["seen"], SystemParams().hover_thrusts_w() + 5.0)
        assert r.info["reward_bonus"] == 0.25
        assert r.reward == sum(reward_terms_of(r.info).values())
    finally:
        core.remove_command_hook(hook)
    assert core.command_hooks == ()
