"""Sub-env k of the native vector env reproduces SlungLoad-v0 seeded seed + k (design §14).

The reference is Gymnasium's own ``SyncVectorEnv`` of ``gymnasium.make`` single envs (the
same seeding, autoreset and info conventions), compared on every returned value to 1e-9
(``vector_helpers.assert_same``): observations, rewards, terminations, truncations and the
whole info, masks included, through terminations, truncations and autoresets.
"""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from vector_helpers import assert_same, make_pair, run_both

from slung_env.vector.safety import VectorSafetyProjection
from slung_env.wrappers import SafetyProjection

RANDOMIZATION = {"payload_mass_kg": (0.25, 0.5), "cable_length_m": (0.94, 1.06),
                 "wind_speed_m_s": (0.0, 2.0), "gust_std_m_s": (0.0, 1.5),
                 "initial_offset_m": (0.2, 0.2, 0.2)}


def _crash_actions(steps: int, n: int, seed: int) -> np.ndarray:
    """Random actions; env 0 cuts its thrust (falls), env 1 pulls the UAVs apart."""
    a = np.random.default_rng(seed).uniform(-1.0, 1.0, (steps, n, 6)).astype(np.float32)
    a[:, 0, 2] = a[:, 0, 5] = -1.0
    a[:, 1, 0], a[:, 1, 3] = 1.0, -1.0
    return a


@pytest.mark.parametrize("mode", ["next_step", "same_step"])
def test_terminations_and_autoreset_match_single_envs(mode):
    native, sync = make_pair(4, autoreset_mode=mode, episode_length_s=2.0)
    seen = run_both(native, sync, _crash_actions(450, 4, seed=2), seed=3)
    assert seen["terminated"] >= 2 and seen["truncated"] >= 2  # both kinds of episode end


@pytest.mark.parametrize("mode", ["next_step", "same_step"])
@pytest.mark.parametrize("scenario", ["gust-heavy", "noise"])
def test_randomized_wind_and_noise_match_single_envs(mode, scenario):
    """Per-env domain draws, gusts and sensor noise come from each sub-env's generator."""
    native, sync = make_pair(3, autoreset_mode=mode, scenario=scenario, episode_length_s=0.3,
                             randomization=RANDOMIZATION)
    actions = np.random.default_rng(1).uniform(-1.5, 1.5, (140, 3, 6)).astype(np.float32)
    seen = run_both(native, sync, actions, seed=11)
    assert seen["truncated"] == 6
    # the domains really differ between sub-envs (else this test could not see a mix-up)
    masses = [c.sim.params.payload.mass_kg for c in native.unwrapped.cores]
    assert len(set(masses)) == 3


def test_shielded_matches_shielded_single_envs():
    kwargs = {"episode_length_s": 0.5}
    native = VectorSafetyProjection(
        gymnasium.make_vec("SlungLoad-v0", num_envs=3, vectorization_mode="vector_entry_point",
                           num_threads=2, **kwargs), penalty_per_n=0.1)
    sync = gymnasium.make_vec("SlungLoad-v0", num_envs=3, vectorization_mode="sync",
                              wrappers=[lambda e: SafetyProjection(e, penalty_per_n=0.1)],
                              **kwargs)
    actions = np.random.default_rng(4).uniform(-1, 1, (120, 3, 6)).astype(np.float32)
    run_both(native, sync, actions, seed=9)
    _, _, _, _, info = native.step(actions[0])
    assert info["_safety_status"].all() and "reward_projection" in info


def test_sub_env_k_is_the_single_env_seeded_seed_plus_k():
    """The same claim without SyncVectorEnv: sub-env 2 against gymnasium.make, seed 5 + 2."""
    native = gymnasium.make_vec("SlungLoad-v0", num_envs=3,
                                vectorization_mode="vector_entry_point", num_threads=1,
                                randomization=RANDOMIZATION)
    single = gymnasium.make("SlungLoad-v0", randomization=RANDOMIZATION)
    obs, info = native.reset(seed=5)
    o, i = single.reset(seed=7)
    assert_same(obs[2], o, "reset obs")
    assert info["domain_payload_mass_kg"][2] == i["domain_payload_mass_kg"]
    rng = np.random.default_rng(0)
    for t in range(60):
        a = rng.uniform(-1, 1, (3, 6)).astype(np.float32)
        obs, rew, term, trunc, info = native.step(a)
        o, r, te, tr, i = single.step(a[2])
        assert_same(obs[2], o, f"obs {t}")
        assert abs(rew[2] - r) <= 1e-9 and term[2] == te and trunc[2] == tr
        assert_same(info["thrust_w"][2], i["thrust_w"], f"thrust {t}")
        assert_same(info["tension_n"][2], i["tension_n"], f"tension {t}")
        assert_same(info["uav_tilt_deg"][2], i["uav_tilt_deg"], f"tilt {t}")


def test_threads_and_threading_mode_do_not_change_results():
    """mujoco.batch is bit-identical at any thread count; so is the env, partitioned into
    per-thread batches or in one multi-thread batch."""
    outs = []
    actions = np.random.default_rng(3).uniform(-1, 1, (40, 5, 6)).astype(np.float32)
    for threads, mode in ((1, "partition"), (2, "partition"), (3, "partition"),
                          (2, "batch")):
        env = gymnasium.make_vec("SlungLoad-v0", num_envs=5,
                                 vectorization_mode="vector_entry_point", num_threads=threads,
                                 threading=mode)
        assert len(env.unwrapped.physics.parts) == (threads if mode == "partition" else 1)
        env.reset(seed=1)
        outs.append([env.step(a)[0] for a in actions])
    for out in outs[1:]:
        assert np.array_equal(np.array(outs[0]), np.array(out))


@pytest.mark.parametrize("on_contact", [True, False])
def test_floor_contact_matches_single_envs(on_contact):
    """Env 0 falls onto the floor (ground termination moved out of the way): a contact ends
    the episode (``"collision"``) or, with ``on_contact`` off, the sub-env keeps running in
    contact, where its tensions come from ``efc_force`` instead of the joint forces."""
    termination = {"floor_height_m": -5.0, "on_contact": on_contact,
                   "max_position_error_m": 50.0}
    native, sync = make_pair(2, episode_length_s=2.0, termination=termination)
    a = np.zeros((260, 2, 6), np.float32)
    a[:, 0, 2] = a[:, 0, 5] = -1.0
    contact_steps = 0
    native.reset(seed=0)
    for t in range(260):
        native.step(a[t])
        contact_steps += int(native.unwrapped.physics.ncon[0] > 0)
    assert contact_steps >= (1 if on_contact else 20)
    seen = run_both(native, sync, a, seed=0)
    assert (seen["terminated"] >= 1) == on_contact


@pytest.mark.parametrize("base", ["hover-pd", "at-dea"])
def test_residual_mode_matches_single_envs(base):
    """Residual mode on the hover task: each sub-env's base controller at the batch's
    measured state (sensor noise on, so the base sees the noisy state)."""
    native, sync = make_pair(2, episode_length_s=0.5, action_mode="residual",
                             base_controller=base, scenario="noise")
    rng = np.random.default_rng(4)
    seen = run_both(native, sync, rng.uniform(-0.5, 0.5, (120, 2, 6)).astype(np.float32),
                    seed=6)
    assert seen["truncated"] >= 2
