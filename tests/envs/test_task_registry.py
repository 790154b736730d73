"""The named tasks: one registry, no Gymnasium warning on any id, PettingZoo by name."""

import warnings

import gymnasium
import numpy as np
import pytest

import slung_env
from slung_env.envs.registry import (
    ALIASES,
    HOVER_TASK_ID,
    TASKS,
    TRACKING_TASK_ID,
    make_parallel,
    task,
)
from slung_env.envs.task_config import (
    HoverTaskConfig,
    TrackingTaskConfig,
    tracking_v1_config,
)

IDS = sorted(TASKS)


def test_every_task_is_registered_from_the_registry():
    assert {HOVER_TASK_ID, TRACKING_TASK_ID, "SlungLoad-v0", "SlungLoad-v1"} <= set(TASKS)
    for name, t in TASKS.items():
        spec = gymnasium.spec(name)
        assert spec.entry_point == t.entry_point
        assert spec.vector_entry_point == t.vector_entry_point
    assert ALIASES == {"SlungLoad-v0": HOVER_TASK_ID, "SlungLoad-v1": TRACKING_TASK_ID}
    with pytest.raises(ValueError, match="SlungLoadTracking-v0"):
        task("SlungLoadTrack-v0")


@pytest.mark.parametrize("name", IDS)
def test_make_warns_about_nothing(name):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env = gymnasium.make(name)
        env.reset(seed=0)
        env.step(env.action_space.sample())
        env.close()


@pytest.mark.parametrize("name", IDS)
def test_make_vec_warns_about_nothing(name):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        venv = gymnasium.make_vec(name, num_envs=2, vectorization_mode="vector_entry_point")
        obs, _ = venv.reset(seed=0)
        assert obs.shape == (2, *gymnasium.make(name).observation_space.shape)
        assert venv.unwrapped.config == TASKS[name].default_config()
        venv.step(venv.action_space.sample())
        venv.close()
        sync = gymnasium.make_vec(name, num_envs=2, vectorization_mode="sync")
        sync.reset(seed=0)
        sync.close()


def test_the_native_vector_env_builds_every_option():
    envs = gymnasium.make_vec(TRACKING_TASK_ID, num_envs=2,
                              vectorization_mode="vector_entry_point", external_force=True,
                              action_mode="residual", command_rate="finite_difference")
    assert envs.single_observation_space.shape == (74,)  # + integral + force estimate


def test_each_id_builds_its_default_config():
    hover = gymnasium.make(HOVER_TASK_ID).unwrapped
    assert hover.config == HoverTaskConfig.default()
    assert gymnasium.make("SlungLoad-v0").unwrapped.config == hover.config
    tracking = gymnasium.make(TRACKING_TASK_ID).unwrapped
    assert tracking.config == TrackingTaskConfig.default()
    assert tracking.observation_space.shape == (65,)  # + the error integral
    assert tracking.v1.filter is not None and tracking.v1.observation == "formation_rates"
    legacy = gymnasium.make("SlungLoad-v1").unwrapped
    assert legacy.config == tracking_v1_config()
    assert legacy.observation_space.shape == (62,)
    assert legacy.v1.filter is None and legacy.v1.observation == "absolute"


def test_the_tracking_defaults_are_the_shipped_policys_interface():
    """``SlungLoadTracking-v0`` without arguments observes and acts as ``dagger_track`` trains."""
    from agents.config import load_config
    from slung_env.resources import config_dir

    env = load_config(config_dir("training") / "dagger_track.yaml").env
    cfg = TrackingTaskConfig.default()
    for name in ("action_mode", "thrust_scale_n", "command_rate", "command_filter_s",
                 "observation", "error_integral", "external_force"):
        assert cfg.option(name) == getattr(env, name), name


def test_config_and_overrides_reach_gym_make():
    env = gymnasium.make(TRACKING_TASK_ID, observation="absolute", error_integral=False)
    assert env.observation_space.shape == (62,)
    env = gymnasium.make("SlungLoad-v1", config=TrackingTaskConfig.default())
    assert env.unwrapped.config == TrackingTaskConfig.default()
    # a mapping states what differs from the task's defaults
    env = gymnasium.make(TRACKING_TASK_ID, config={"observation": {"kind": "formation"}})
    assert env.unwrapped.config == TrackingTaskConfig.default().with_options(
        observation="formation")
    with pytest.raises(TypeError, match="wrong_name.*allowed"):
        gymnasium.make(HOVER_TASK_ID, wrong_name=1)
    with pytest.raises(ValueError, match="registered task's name"):
        gymnasium.make(HOVER_TASK_ID, config=3)


@pytest.mark.parametrize("name", IDS)
def test_parallel_env_by_name(name):
    from pettingzoo.test import parallel_api_test

    env = make_parallel(name)
    assert env.config == TASKS[name].default_config()
    size = gymnasium.make(name).observation_space.shape[0]
    assert env.observation_space("uav_0").shape == (size,)
    parallel_api_test(env, num_cycles=5)
    assert slung_env.make_parallel is make_parallel


def test_existing_parallel_factories_keep_their_defaults():
    from slung_env.envs.tracking_multi_agent import tracking_parallel_env

    assert slung_env.parallel_env().config == HoverTaskConfig.default()
    env = tracking_parallel_env()
    assert env.config == tracking_v1_config()
    obs, _ = env.reset(seed=0)
    assert obs["uav_0"].shape == (62,)


def test_named_parallel_env_matches_the_single_env():
    """The tracking task's PettingZoo env and single env see the same world-frame state."""
    single = gymnasium.make(TRACKING_TASK_ID)
    parallel = make_parallel(TRACKING_TASK_ID)
    obs, _ = single.reset(seed=3)
    pobs, _ = parallel.reset(seed=3)
    np.testing.assert_array_equal(obs, parallel.state())
    np.testing.assert_array_equal(obs, pobs["uav_0"])
