"""Policy adapter for SlungLoad-v1: observation, feed-forward command and its rate are the env's."""

import gymnasium
import numpy as np
import pytest
from gymnasium import spaces

import slung_env  # noqa: F401
from agents.config import parse_config
from agents.policies import PolicyController
from slung_env.envs.tracking import TRACKING_OBS_SIZE


class ScriptedModel:
    """Stands in for an SB3 model: v1 spaces, smooth pseudo-random actions."""

    def __init__(self, seed=0, n_act=6, n_obs=TRACKING_OBS_SIZE):
        self.observation_space = spaces.Box(-np.inf, np.inf, (n_obs,), np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (n_act,), np.float32)
        self.rng = np.random.default_rng(seed)
        self.seen = []

    def predict(self, obs, deterministic=True):
        self.seen.append(np.array(obs))
        self.last = self.rng.uniform(-0.2, 0.2, self.action_space.shape[0]).astype(np.float32)
        return self.last.reshape(*np.shape(obs)[:-1], -1), None


@pytest.mark.parametrize("mode,rate,observation,integral", [
    ("feedforward", "finite_difference", "absolute", False),
    ("thrust", "finite_difference", "absolute", False),
    ("feedforward", "action", "absolute", False),
    ("feedforward", "reference", "absolute", False),
    ("feedforward", "reference", "formation", False),
    ("feedforward", "reference", "formation_rates", False),
    ("feedforward", "filtered", "formation_rates", False),
    ("feedforward", "filtered", "formation_rates", True),
    ("thrust", "filtered", "absolute", False)])
def test_v1_observation_command_and_rate_match_the_env(mode, rate, observation, integral):
    cfg = parse_config({"algo": "ppo", "env": {
        "env_id": "SlungLoad-v1", "action_mode": mode, "shield": False, "command_rate": rate,
        "observation": observation, "error_integral": integral,
        "episode_length_s": 1.0, "domain_randomization": False, "thrust_scale_n": 4.0}})
    env = gymnasium.make("SlungLoad-v1", **cfg.env.env_kwargs())
    model = ScriptedModel(n_act=env.action_space.shape[0], n_obs=env.observation_space.shape[0])
    ctrl = PolicyController(model, cfg, "ppo")
    obs, _ = env.reset(seed=4)
    core = env.unwrapped.core
    ctrl.reset(core.measured)
    sent = []
    orig_step = core.sim.step

    def spy(u, rate=None, *args, **kwargs):
        sent.append(None if rate is None else np.array(rate))
        return orig_step(u, rate, *args, **kwargs)

    core.sim.step = spy
    for _ in range(30):
        out = ctrl.compute(core.time_s, core.measured, core.reference)
        np.testing.assert_allclose(model.seen[-1][0], obs, atol=1e-6)
        # the policy's own action: the env filters it / splits the rate entries off itself
        action = model.last if rate in ("action", "filtered") else ctrl._a
        obs, _, term, _, info = env.step(action)
        np.testing.assert_allclose(out.thrust_w, info["thrust_w"], atol=1e-9)
        if out.thrust_rate_w is None:
            assert sent[-1] is None
        else:
            np.testing.assert_allclose(out.thrust_rate_w, sent[-1], atol=1e-6)
        assert not term
    if integral:  # the integral moved: a controller that did not keep it would differ
        assert np.abs(obs[TRACKING_OBS_SIZE:]).max() > 1e-4
    assert (sent[0] is None) == (rate == "finite_difference") and sent[-1] is not None


def test_thrust_gain_compensation_commands_match_the_env():
    """A weak rotor and noisy sensors: the controller's estimate follows the env's, so its
    corrected command and rate are the env's."""
    cfg = parse_config({"algo": "ppo", "env": {
        "env_id": "SlungLoad-v1", "shield": False, "command_rate": "reference",
        "observation": "formation_rates", "error_integral": True, "episode_length_s": 1.0,
        "thrust_gain_compensation": True, "thrust_scale_n": 8.0,
        "domain_randomization": {"rotor_efficiency": [0.75, 0.8], "noise_scale": [1.0, 2.0]}}})
    env = gymnasium.make("SlungLoad-v1", **cfg.env.env_kwargs())
    model = ScriptedModel(n_obs=env.observation_space.shape[0])
    ctrl = PolicyController(model, cfg, "ppo")
    obs, _ = env.reset(seed=7)
    core = env.unwrapped.core
    ctrl.reset(core.measured)
    for _ in range(60):
        out = ctrl.compute(core.time_s, core.measured, core.reference)
        np.testing.assert_allclose(model.seen[-1][0], obs, atol=1e-6)
        obs, _, term, _, info = env.step(ctrl._a)
        np.testing.assert_allclose(out.thrust_w, info["thrust_w"], atol=1e-9)
        assert not term
    ctrl.compute(core.time_s, core.measured, core.reference)  # folds in the last step
    np.testing.assert_array_equal(ctrl._compensation.gain, core._compensation.gain)
    assert ctrl._compensation.gain.min() < 0.85  # the weak UAV was found and made up for


def test_v0_options_rejected_with_v1_keys():
    with pytest.raises(ValueError, match="feedforward"):
        parse_config({"algo": "ppo", "env": {"action_mode": "feedforward"}})
    with pytest.raises(ValueError, match="env.expert"):
        parse_config({"algo": "ppo", "env": {"expert": True}})


# a heavy load, steady wind and a weak rotor set make the external-force entries large
_DISTURBED = {"payload_mass_kg": [0.45, 0.45], "wind_speed_m_s": [1.8, 1.8],
              "gust_std_m_s": [0.0, 0.0], "rotor_efficiency": [0.8, 0.8],
              "noise_scale": [0.0, 0.0], "initial_offset_m": [0.0, 0.0, 0.0]}


@pytest.mark.parametrize("env_extra,appended,least", [
    ({"command_rate": "filtered", "error_integral": True, "domain_randomization": False},
     3, 1e-3),
    ({"action_mode": "residual", "base_controller": "at-dea", "error_integral": True,
      "external_force": True, "domain_randomization": _DISTURBED,
      "tracking": {"weights": {"hover": 1.0}}}, 9, 0.5)])
def test_the_controllers_stateful_inputs_restart_at_every_reset(env_extra, appended, least):
    """The error integral and the external-force estimate of the controller are the env's."""
    cfg = parse_config({"algo": "ppo", "env": {
        "env_id": "SlungLoad-v1", "shield": False, "episode_length_s": 1.0, **env_extra}})
    env = gymnasium.make("SlungLoad-v1", **cfg.env.env_kwargs())
    model = ScriptedModel(n_obs=env.observation_space.shape[0])
    ctrl = PolicyController(model, cfg, "ppo")
    core = env.unwrapped.core
    for seed in (4, 5):
        obs, _ = env.reset(seed=seed)
        ctrl.reset(core.measured)
        for _ in range(40):
            ctrl.compute(core.time_s, core.measured, core.reference)
            np.testing.assert_allclose(model.seen[-1][0], obs, atol=1e-5)
            obs, *_ = env.step(model.last)
        assert np.abs(obs[-appended:]).max() > least


def test_a_tracking_policy_acts_at_the_control_period_steps():
    """The observer reads the step's row of the reference tables: a time off the control
    period's steps is refused with the period in the message; ``k * dt`` is accepted."""
    cfg = parse_config({"algo": "ppo", "env": {
        "env_id": "SlungLoad-v1", "shield": False, "episode_length_s": 1.0,
        "domain_randomization": False}})
    env = gymnasium.make("SlungLoad-v1", **cfg.env.env_kwargs())
    model = ScriptedModel(n_act=env.action_space.shape[0], n_obs=env.observation_space.shape[0])
    ctrl = PolicyController(model, cfg, "ppo")
    env.reset(seed=1)
    core = env.unwrapped.core
    ctrl.reset(core.measured)
    ctrl.compute(3 * core.dt, core.measured, core.reference)
    with pytest.raises(ValueError, match=r"k \* dt of the control period dt = 0\.005"):
        ctrl.compute(3.5 * core.dt, core.measured, core.reference)
