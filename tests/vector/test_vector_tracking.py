"""The native vector env of ``SlungLoad-v1``: sub-env k reproduces ``gymnasium.make(
"SlungLoad-v1")`` seeded seed + k (Gymnasium's ``SyncVectorEnv`` of single envs, compared on
every returned value to 1e-9 by ``vector_helpers.run_both``), through per-episode references
and domains, crashes, truncations, both autoreset modes, both action modes, every command-rate
mode, the shield and expert labels; its reference windows; its API and bad input.
"""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.utils import env_checker
from gymnasium.vector import AutoresetMode
from vector_helpers import make_pair, run_both

import slung_env.vector.tracking as vector_tracking
from slung_env.envs.reference_windows import feedforward_rate_table, feedforward_thrust_table
from slung_env.envs.task_config import TrackingTaskConfig
from slung_env.envs.tracking import feedforward_rate_w, feedforward_thrust_w
from slung_env.model.params import SystemParams
from slung_env.scenarios.references import Figure8Reference, HoverReference
from slung_env.vector.safety import VectorSafetyProjection
from slung_env.vector.tracking import SlungLoadTrackingVectorEnv
from slung_env.wrappers import SafetyProjection

V1 = "SlungLoad-v1"


def _actions(steps: int, n: int, size: int = 6, seed: int = 0, crash: bool = True
             ) -> np.ndarray:
    """Small random actions (episodes that fly); env 0 cuts its thrust and pushes its UAVs
    together (crashes) if ``crash``; a rate half (size 12) gets full-range random values."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(-0.25, 0.25, (steps, n, size)).astype(np.float32)
    if size > 6:
        a[:, :, 6:] = rng.uniform(-1.5, 1.5, (steps, n, size - 6))
    if crash:
        a[:, 0, :6] = (1.0, 0.0, -1.0, -1.0, 0.0, -1.0)
    return a


@pytest.fixture
def small_windows(monkeypatch):
    """Windows of 7 steps: every episode runs through many refills."""
    monkeypatch.setattr(vector_tracking, "WINDOW_STEPS", 7)


@pytest.mark.parametrize("mode", ["next_step", "same_step"])
def test_randomised_episodes_crashes_and_truncations_match_single_envs(mode, small_windows):
    native, sync = make_pair(3, autoreset_mode=mode, env_id=V1, episode_length_s=0.6)
    seen = run_both(native, sync, _actions(300, 3, seed=1), seed=4)
    assert seen["terminated"] >= 1 and seen["truncated"] >= 2
    cores = native.unwrapped.cores
    # per-episode draws really differ between sub-envs (a mix-up could not hide)
    assert len({c.sim.params.payload.mass_kg for c in cores}) == 3
    assert len({id(c.reference) for c in cores}) == 3
    assert native.unwrapped._windows.start.max() > 0  # windows were refilled


@pytest.mark.parametrize(("action_mode", "command_rate"),
                         [("feedforward", "action"), ("thrust", "finite_difference"),
                          ("thrust", "action"), ("feedforward", "none"),
                          ("feedforward", "reference"), ("thrust", "reference")])
def test_action_and_command_rate_modes_match_single_envs(action_mode, command_rate,
                                                         small_windows):
    native, sync = make_pair(2, env_id=V1, episode_length_s=0.4, action_mode=action_mode,
                             command_rate=command_rate)
    size = native.single_action_space.shape[0]
    assert size == (12 if command_rate == "action" else 6)
    run_both(native, sync, _actions(120, 2, size, seed=2, crash=False), seed=8)


def test_default_window_and_a_long_episode_match_single_envs():
    """The shipped window (256 steps) refilled inside a 400-step episode (the figure-eight
    flown on its feed-forward, no randomisation)."""
    native, sync = make_pair(2, env_id=V1, episode_length_s=2.5, scenario="figure8",
                             tracking=False, domain_randomization=False)
    seen = run_both(native, sync, _actions(420, 2, seed=3, crash=False) * 0.2, seed=0)
    assert seen["terminated"] == seen["truncated"] == 0
    assert native.unwrapped._windows.start.min() > 0


@pytest.mark.parametrize("mode", ["next_step", "same_step"])
@pytest.mark.parametrize("options", [
    {}, {"thrust_gain_compensation": True, "domain_randomization": {
        "rotor_efficiency": [0.75, 0.8], "noise_scale": [1.0, 2.0]}}],
    ids=["plain", "thrust_gain_compensation"])
def test_shielded_matches_shielded_single_envs(mode, options, small_windows):
    """The shield sees the command the action interface sends (the compensated one)."""
    native, sync = make_pair(
        2, autoreset_mode=mode, env_id=V1, episode_length_s=0.3, **options,
        wrappers=(lambda e: SafetyProjection(e, penalty_per_n=0.1),),
        vector_wrapper=lambda v: VectorSafetyProjection(v, penalty_per_n=0.1))
    seen = run_both(native, sync, _actions(90, 2, seed=5), seed=2)
    assert seen["terminated"] + seen["truncated"] >= 2
    _, _, _, _, info = native.step(np.zeros((2, 6), np.float32))
    assert info["_safety_status"].all() and "reward_projection" in info


def test_expert_labels_match_single_envs(small_windows):
    native, sync = make_pair(2, env_id=V1, episode_length_s=0.1, expert=True,
                             command_rate="action")
    run_both(native, sync, _actions(45, 2, 12, seed=6), seed=1)
    _, info = native.reset(seed=0)
    assert info["expert_action"].shape == (2, 12)


# --------------------------------------------------------------------------- tables
def test_feedforward_table_is_the_feedforward_bit_for_bit():
    params = SystemParams()
    ref = Figure8Reference()
    times = np.linspace(0.0, ref.duration_s, 1201)
    table = feedforward_thrust_table(ref.sample_many(times), params)
    single = np.stack([feedforward_thrust_w(ref.sample(float(t)), params) for t in times])
    assert np.array_equal(table, single)
    rate = feedforward_rate_table(ref, times, params)
    assert np.array_equal(rate, np.stack([feedforward_rate_w(ref, float(t), params)
                                          for t in times]))
    assert np.abs(rate).max() > 1.0  # a moving reference: the comparison sees the rate


def test_feedforward_table_names_an_undefined_formation():
    params = SystemParams()
    derivs = np.repeat(HoverReference().sample(0.0)[None], 3, axis=0)
    derivs[1, 2, 2] = -params.gravity_m_s2  # free fall at sample 1
    with pytest.raises(ValueError, match="free fall"):
        feedforward_thrust_table(derivs, params)


# --------------------------------------------------------------------------- API
def _make(n: int = 2, **kwargs):
    return gymnasium.make_vec(V1, num_envs=n, vectorization_mode="vector_entry_point",
                              num_threads=1, **kwargs)


def test_make_vec_returns_the_tracking_vector_env_with_batched_spaces():
    env = _make(3, command_rate="action")
    assert isinstance(env.unwrapped, SlungLoadTrackingVectorEnv)
    assert env.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert env.single_observation_space.shape == (62,)
    assert env.single_action_space.shape == (12,)
    assert env.observation_space.shape == (3, 62) and env.action_space.shape == (3, 12)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (3, 62) and obs in env.observation_space


@pytest.mark.parametrize(("name", "n"), [("check_reset_seed_determinism", 2),
                                         ("check_reset_options", 2),
                                         ("check_reset_return_type", 2),
                                         ("check_returned_data_not_reused", 1)])
def test_gymnasium_checker_functions_pass(name, n):
    check = getattr(env_checker, name, None)
    if check is None:  # not in every Gymnasium 1.x
        pytest.skip(f"gymnasium {gymnasium.__version__} has no env_checker.{name}")
    check(_make(n))


def test_bad_actions_raise_naming_env_and_element():
    env = _make(3, command_rate="action")
    env.reset(seed=0)
    a = np.zeros((3, 12), np.float32)
    a[1, 9] = np.nan
    with pytest.raises(ValueError, match=r"actions\[1, 9\] \(env 1, element 9\) must be finite"):
        env.step(a)
    with pytest.raises(ValueError, match=r"shape \(3, 12\).*got \(3, 6\)"):
        env.step(np.zeros((3, 6)))


def test_bad_arguments_raise():
    with pytest.raises(ValueError, match="action_mode"):
        SlungLoadTrackingVectorEnv(2, action_mode="hover")
    with pytest.raises(ValueError, match="command_rate"):
        SlungLoadTrackingVectorEnv(2, command_rate="spline")
    with pytest.raises(ValueError, match="command_filter_s"):
        SlungLoadTrackingVectorEnv(2, command_rate="filtered", command_filter_s=0.0)
    with pytest.raises(ValueError, match="rate_scale_n_s"):
        SlungLoadTrackingVectorEnv(1, rate_scale_n_s=0.0)
    with pytest.raises(TypeError, match="wrong_name"):
        SlungLoadTrackingVectorEnv(1, wrong_name=1)


OPTIONS = [
    {},  # SlungLoadTracking-v0's defaults: filtered rate, formation_rates, error integral
    {"observation": "formation", "command_rate": "reference", "error_integral": False},
    {"action_mode": "thrust", "observation": "absolute", "error_integral": True},
    {"expert": True},
    {"external_force": True},
    {"external_force": True, "error_integral": False, "observation": "absolute",
     "domain_randomization": {"noise_scale": [1.0, 2.0]}},
    {"action_mode": "residual", "command_rate": "finite_difference"},
    # the shipped residual policy's interface: privileged expert, force estimate, noise
    {"action_mode": "residual", "command_rate": "finite_difference",
     "observation": "formation", "external_force": True,
     "expert": True, "expert_model": "true_rotors_wind",
     "domain_randomization": {"noise_scale": [0.5, 1.0]}},
    {"tracking": False, "domain_randomization": False, "scenario": "figure8",
     "command_rate": "finite_difference"},
    # the numeric leaves and the hover task's branches, changed from their defaults
    {"command_filter_s": 0.03, "thrust_scale_n": 3.0, "reward_weights": {"alive": 4.0},
     "cost_weights": {"tension_per_n": 2.0}, "termination": {"max_tilt_deg": 60.0},
     "randomization": {"payload_mass_kg": [0.3, 0.4]}},
    {"command_rate": "action", "rate_scale_n_s": 20.0},
    {"action_mode": "residual", "command_rate": "none", "residual_scale_n": 1.0},
    # weak rotors and noisy accelerometers: the estimate of every sub-env moves
    {"thrust_gain_compensation": True, "command_rate": "reference",
     "domain_randomization": {"rotor_efficiency": [0.75, 0.8], "noise_scale": [1.0, 2.0]}},
    # with the force estimate, the two readers of one accelerometer draw, on a residual
    {"thrust_gain_compensation": True, "external_force": True, "action_mode": "residual",
     "command_rate": "finite_difference",
     "domain_randomization": {"rotor_efficiency": [0.75, 0.8], "noise_scale": [0.5, 1.0]}},
]
OPTION_IDS = ["defaults", "formation", "thrust_integral", "expert", "external_force",
              "external_force_noisy", "residual", "residual_expert_force", "scripted_scenario",
              "numeric_leaves", "rate_scale", "residual_scale", "thrust_gain_compensation",
              "thrust_gain_compensation_force_residual"]


@pytest.mark.parametrize("options", OPTIONS, ids=OPTION_IDS)
def test_tracking_task_options_match_single_envs(options, small_windows):
    """Every option of the named tracking task is batched: sub-env k equals the single env
    (the observation pieces, the command filter, the sensor noise, the accelerometers, the
    residual base controllers)."""
    native, sync = make_pair(2, env_id="SlungLoadTracking-v0", episode_length_s=0.6,
                             **options)
    assert native.single_observation_space == sync.single_observation_space
    size = native.single_action_space.shape[0]
    run_both(native, sync, _actions(150, 2, size, seed=5), seed=2)


def test_every_option_of_the_tracking_task_is_in_the_equivalence_cases():
    """A new option of the task's config tree needs a case above (or it may be refused or
    mis-batched unseen)."""
    covered = {key for options in OPTIONS for key in options}
    covered |= {"episode_length_s", "action_mode", "command_rate"}  # every test sets them
    assert covered == set(TrackingTaskConfig.keywords())
