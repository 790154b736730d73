"""The info contract (``slung_env.envs.info``) on every env: numbers and numpy arrays only,
the same keys (and dtypes and shapes) at reset and at every step, a valid termination code,
including on a terminating step."""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
import pytest

import slung_env  # noqa: F401  (registers the envs)
from slung_env.envs.info import (
    DOMAIN_INFO_KEYS,
    REWARD_INFO_KEYS,
    VIOLATION_INFO_KEYS,
    flag,
    is_contract_value,
    reward_terms_of,
    violations_of,
)
from slung_env.envs.multi_agent import parallel_env
from slung_env.envs.single_agent import SlungLoadEnv
from slung_env.envs.termination import TERMINATION_NAMES, TerminationReason, termination_name
from slung_env.envs.tracking_env import SlungLoadTrackingEnv
from slung_env.envs.tracking_multi_agent import tracking_parallel_env
from slung_env.scenarios.tracking_config import FAMILIES
from slung_env.vector import VectorSafetyProjection
from slung_env.wrappers import SafetyProjection

#: Every registered slung-load id (ids added elsewhere are covered too).
ENV_IDS = sorted(i for i in gymnasium.registry if i.startswith("SlungLoad"))
VECTOR_IDS = [i for i in ENV_IDS if gymnasium.registry[i].vector_entry_point is not None]
#: Payload offset beyond ``max_position_error_m`` (3 m): the first step terminates.
OUT_OF_BOUNDS_M = [3.5, 0.0, 0.0]
STEPS = 5


def signature(info: dict[str, Any]) -> dict[str, tuple[str, tuple[int, ...]]]:
    """Key -> (dtype, shape) of a contract-abiding info; fails on any other value."""
    bad = {k: type(v).__name__ for k, v in info.items() if not is_contract_value(v)}
    assert not bad, f"non-numeric info entries: {bad}"
    return {k: (np.asarray(v).dtype.str, np.shape(v)) for k, v in info.items()}


def check_code(code: Any) -> None:
    assert isinstance(code, np.integer | np.ndarray)
    assert np.all((np.asarray(code) >= 0) & (np.asarray(code) < len(TerminationReason)))


def run_single(env: gymnasium.Env, steps: int = STEPS) -> None:
    """Reset, random steps, then an out-of-bounds episode: the same signature throughout."""
    _, info = env.reset(seed=0)
    ref = signature(info)
    assert int(info["termination_code"]) == TerminationReason.NONE
    rng = np.random.default_rng(0)
    for _ in range(steps):
        _, reward, term, _, info = env.step(rng.uniform(-1, 1, env.action_space.shape)
                                            .astype(np.float32))
        assert signature(info) == ref
        check_code(info["termination_code"])
        assert reward == pytest.approx(sum(reward_terms_of(info).values()), abs=1e-12)
        if term:
            env.reset()
    _, info = env.reset(seed=1, options={"initial_offset_m": OUT_OF_BOUNDS_M})
    assert signature(info) == ref
    _, _, term, _, info = env.step(np.zeros(env.action_space.shape, np.float32))
    assert term
    assert int(info["termination_code"]) == TerminationReason.OUT_OF_BOUNDS
    assert signature(info) == ref


def test_contract_helpers() -> None:
    assert TERMINATION_NAMES[0] == "none" and termination_name(0) is None
    assert termination_name(TerminationReason.OUT_OF_BOUNDS) == "out_of_bounds"
    with pytest.raises(ValueError, match="termination code"):
        termination_name(len(TERMINATION_NAMES))
    assert is_contract_value(flag(True)) and flag(True).shape == ()
    for value in (1.0, 1, True, "x", None, (1.0, 2.0), {"a": np.float64(1)}, np.array(["a"])):
        assert not is_contract_value(value), value
    assert len(set(REWARD_INFO_KEYS + VIOLATION_INFO_KEYS + DOMAIN_INFO_KEYS)) == (
        len(REWARD_INFO_KEYS) + len(VIOLATION_INFO_KEYS) + len(DOMAIN_INFO_KEYS))


@pytest.mark.parametrize("shield", [False, True], ids=["plain", "shielded"])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_registered_env(env_id: str, shield: bool) -> None:
    env = gymnasium.make(env_id)
    if shield:
        env = SafetyProjection(env, penalty_per_n=0.5)
    run_single(env)
    _, info = env.reset(seed=3)
    assert set(REWARD_INFO_KEYS + VIOLATION_INFO_KEYS + DOMAIN_INFO_KEYS) <= set(info)
    if shield:
        assert "reward_projection" in info and "safety_status" in info
    env.close()


@pytest.mark.parametrize("kwargs", [
    {"action_mode": "residual"},
    {"expert": True, "expert_model": "true", "command_rate": "action"},
    {"expert": True, "action_mode": "residual", "expert_model": "true"},
], ids=["v0-residual", "v1-expert-rate-action", "v1-residual-expert"])
def test_env_options(kwargs: dict[str, Any]) -> None:
    """The entries of the residual base and the expert keep the contract (zeros on the
    terminating step)."""
    cls = SlungLoadTrackingEnv if "expert" in kwargs else SlungLoadEnv
    env = cls(**kwargs)
    run_single(env, steps=3)
    _, info = env.reset(seed=0)
    assert ("expert_action" in info) == ("expert" in kwargs)
    assert ("base_ok" in info) == (kwargs.get("action_mode") == "residual")


def test_tracking_episode_entries() -> None:
    """The tracking task's domain and reference family are numeric, the family a valid
    index of ``FAMILIES``."""
    env = SlungLoadTrackingEnv()
    _, info = env.reset(seed=4)
    assert 0 <= int(info["reference_family"]) < len(FAMILIES)
    assert FAMILIES[int(info["reference_family"])] == env.task.draw.family
    np.testing.assert_array_equal(info["domain_rotor_efficiency"],
                                  env.task.domain.disturbances.rotor_efficiency)
    assert info["domain_payload_mass_kg"] == env.core.sim.params.payload.mass_kg
    _, _, _, _, step_info = env.step(np.zeros(6, np.float32))
    assert step_info["reference_family"] == info["reference_family"]
    assert step_info["domain_cable_length_m"] is not info["domain_cable_length_m"]


def test_violations_and_warning_attributes() -> None:
    """Violations read back by name; strings stay attributes (scenario, warning)."""
    env = gymnasium.make(ENV_IDS[0]).unwrapped
    _, info = env.reset(seed=0)
    _, _, _, _, info = env.step(np.ones(6, np.float32))
    v = violations_of(info)
    assert v["thrust"] == info["violation_thrust_n"] and all(x >= 0 for x in v.values())
    assert isinstance(env.core.scenario.name, str)
    assert env.core.simulator_warning is None and not info["simulator_warning"]


@pytest.mark.parametrize("shield", [False, True], ids=["plain", "shielded"])
@pytest.mark.parametrize("factory", [parallel_env, tracking_parallel_env],
                         ids=["hover", "tracking"])
def test_parallel_env(factory: Any, shield: bool) -> None:
    env = factory()
    if shield:
        env = SafetyProjection(env)
    _, infos = env.reset(seed=0)
    refs = {a: signature(infos[a]) for a in env.possible_agents}
    rng = np.random.default_rng(0)
    for _ in range(STEPS):
        _, _, terms, _, infos = env.step({a: rng.uniform(-1, 1, 3).astype(np.float32)
                                          for a in env.agents})
        for a in env.possible_agents:
            assert signature(infos[a]) == refs[a]
            check_code(infos[a]["termination_code"])
    _, infos = env.reset(seed=1, options={"initial_offset_m": OUT_OF_BOUNDS_M})
    _, _, terms, _, infos = env.step({a: np.zeros(3, np.float32) for a in env.agents})
    assert all(terms.values())
    for a in env.possible_agents:
        assert signature(infos[a]) == refs[a]
        assert int(infos[a]["termination_code"]) == TerminationReason.OUT_OF_BOUNDS
    env.close()


def vector_signature(info: dict[str, Any], n: int) -> dict[str, tuple[str, tuple[int, ...]]]:
    """Key -> (dtype, shape) of a vector info: (N, ...) numeric arrays and their masks."""
    sig = {}
    for k, v in info.items():
        assert isinstance(v, np.ndarray) and v.dtype.kind in "biuf", (k, type(v), v)
        assert v.shape[0] == n, (k, v.shape)
        sig[k] = (v.dtype.str, v.shape)
    return sig


@pytest.mark.parametrize("autoreset", ["next_step", "same_step"])
@pytest.mark.parametrize("shield", [False, True], ids=["plain", "shielded"])
@pytest.mark.parametrize("env_id", VECTOR_IDS)
def test_native_vector_env(env_id: str, shield: bool, autoreset: str) -> None:
    n = 2
    env = gymnasium.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point",
                             num_threads=1, autoreset_mode=autoreset)
    if shield:
        env = VectorSafetyProjection(env)
    _, info = env.reset(seed=0)
    ref = vector_signature(info, n)
    assert all(v.all() for k, v in info.items() if k.startswith("_"))
    rng = np.random.default_rng(0)
    for _ in range(STEPS):
        _, _, _, _, info = env.step(rng.uniform(-1, 1, env.action_space.shape))
        assert vector_signature(info, n) == ref
        check_code(info["termination_code"])
    _, info = env.reset(seed=1, options={"initial_offset_m": OUT_OF_BOUNDS_M})
    _, _, term, _, info = env.step(np.zeros(env.action_space.shape))
    assert term.all()
    if autoreset == "same_step":  # the finished episodes' info; the new episodes' reset info
        final = info.pop("final_info")
        info.pop("_final_info"), info.pop("final_obs"), info.pop("_final_obs")
        assert vector_signature(final, n) == ref
        np.testing.assert_array_equal(final["termination_code"], TerminationReason.OUT_OF_BOUNDS)
        np.testing.assert_array_equal(info["termination_code"], 0)
    else:
        np.testing.assert_array_equal(info["termination_code"], TerminationReason.OUT_OF_BOUNDS)
        assert vector_signature(info, n) == ref
        _, _, _, _, info = env.step(np.zeros(env.action_space.shape))  # the autoreset step
    assert vector_signature(info, n) == ref
    env.close()


def test_tilt_entry_is_the_true_body_tilt() -> None:
    """``uav_tilt_deg`` is the angle between each UAV's body z axis (the third column of
    its true attitude) and the world z axis, at reset and after steps that tilt the
    vehicles; stated here with atan2 of the cross and dot products."""
    env = SlungLoadTrackingEnv()
    _, info = env.reset(seed=3)
    rng = np.random.default_rng(1)
    for _ in range(40):
        rot = env.core.state.uav_rot_w
        body_z = rot[:, :, 2]
        e3 = np.array([0.0, 0.0, 1.0])
        expected = np.degrees(np.arctan2(np.linalg.norm(np.cross(body_z, e3), axis=1),
                                         body_z @ e3))
        np.testing.assert_allclose(info["uav_tilt_deg"], expected, atol=1e-9, rtol=0)
        assert info["uav_tilt_deg"].shape == (2,)
        _, _, term, trunc, info = env.step(rng.uniform(-1, 1, 6).astype(np.float32))
        if term or trunc:
            break
    assert np.max(info["uav_tilt_deg"]) > 1.0  # the random commands did tilt them
